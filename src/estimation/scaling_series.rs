//! The Scaling Series annealed particle filter (Petrovskaya & Khatib 2011; paper Alg. 2 and
//! Appendix A).
//!
//! How it works. The uncertainty region starts as V₀, one δ₀-neighbourhood centred on the cloud's
//! barycentre and the identity orientation, with δ₀ = (√3·0.1 m, π). Over N iterations the radius
//! shrinks geometrically from δ₀ to the terminal δ* = (√3·1 mm, 0.1°), each component on its own:
//! δₙ = δ₀·(δ*/δ₀)^(n/N). At iteration n:
//! 1. *even density cover*: M poses are drawn uniformly in each δₙ₋₁-neighbourhood of the current
//!    centres; a draw lying in k neighbourhoods is kept with probability 1/k, so the union Vₙ₋₁ is
//!    covered with even density (≈ M per neighbourhood volume) whatever the overlap;
//! 2. *weights*: wᵢ ∝ exp(−½·Uᵢ/Tₙ) with Uᵢ the trimmed data potential (Eq. 6, see
//!    [`super::measurement`]) and the annealing temperature Tₙ = (δₙ,pos/δ*,pos)², which makes the
//!    likelihood as flat as the sampling resolution requires and reaches 1 at the last iteration;
//!    weights are normalised (log-sum-exp);
//! 3. *prune*: systematic importance resampling of min(count, `max_neighbourhoods`) draws keeps the
//!    heavy particles (each at most once) as the next centres — "keep the best particles" of Alg. 2;
//!    the cap bounds the work when the posterior is wide compared with δ (a 0.1° terminal radius on a
//!    face-normal rotation that is uncertain by tens of degrees would otherwise need 10⁵ centres);
//! 4. Vₙ is the union of the δₙ-neighbourhoods of the kept centres.
//!
//! *Held orientation radius* (our addition, `hold_when_scattered`, on by default). The cap makes
//! the paper's "keep every heavy particle" impossible when the posterior is wider than the cap can
//! tile: with ≤ 150 centres and a terminal 0.1°, an orientation that 20 points leave uncertain by
//! tens of degrees (the brick of `mesh_object`) was covered by specks, and resampling at falling
//! temperature drifted onto one of them — the final set claimed a few degrees of spread around an
//! orientation 16–95° off, with the truth outside its support in 9 of 10 runs. So when pruning
//! saturates (≥ 90 % of the cap distinct) and most kept centres have no other kept centre within
//! the next orientation radius, the orientation radius is not shrunk for the next iteration; the
//! position radius keeps its schedule, and the temperature follows the finer of the two as above
//! (it pauses while the held rotation radius is the finer one). The final set then tiles the
//! orientations it cannot resolve at the resolution the cap affords (a few degrees on the brick)
//! and its weights at T = 1 are the posterior there. Measured over seeds: brick truth in support
//! 9/10 vs 2/10 without, box 18/20 vs 16/20, cylinder flipped cluster merged 20/20 vs 13/20.
//!
//! *Tolerant mesh distances at high temperature* (our addition, `distance_tolerance` η = 0.05).
//! At temperature T a particle's log-weight is −U/(2T), so early iterations cannot tell apart
//! potentials that differ by a few percent — yet exact closest points far from a dense mesh are
//! the filter's most expensive queries (5–10 µs on 50k triangles). Iteration n therefore asks
//! the mesh for distances within a factor (1 + τₙ) of exact, τₙ = min(0.5, η·Tₙ/U_ref) with
//! U_ref ≥ 1 the previous iteration's best potential (τ < 0.002 is rounded to exact; the first
//! iteration and the final weighting are exact). Each term then lies in [1, (1 + τ)²] times its
//! exact value, hence so does the trimmed potential, and a particle's log-weight moves by at most
//! ((1 + τ)² − 1)·U/(2T) ≈ η·U/U_ref: ≈ η for the best particles. Analytic shapes are exact.
//!
//! *The search weighs the paper's number of measurements* (our addition, `search_points`
//! k₀ = 20). The temperature schedule Tₙ = (δₙ/δ*)² is matched to the paper's 8–20 points: the
//! annealed likelihood of N points is about σ·√(Tₙ/N) wide, ≈ 0.65 δₙ for N = 20. With N = 64
//! it is ≈ 0.36 δₙ, narrower than the M draws per δ-neighbourhood can resolve, and the search
//! commits to whichever basin its draws happen to hit: on the brick with 300 stereo points (64
//! used) the filter found a hypothesis as good as the truth in 0 of 10 runs and held the truth
//! in none. So every iteration weighs only the first k₀ of the N measurements (farthest-point
//! order: the prefix is spread over the whole cloud) at the schedule's temperature, and all N
//! measurements weigh the final particle set at T = 1: the search's set (wider than the N-point
//! posterior) is the proposal, the final weights the N-point likelihood. Same brick: optimum
//! found 8/10, truth held 9/10; each iteration costs k₀/N of the queries. Clouds of at most k₀
//! points are unaffected (bit for bit); 0 weighs all N in every iteration.
//!
//! *Mode search* (our addition, `refine_mode`; by default on without the visibility constraint).
//! Tactile points on every side pin the pose down, but with the paper's σ = 5 mm the annealed
//! likelihood cannot tell neighbouring basins apart until the last iterations, when δ is too small
//! to move between them: the search settles in whichever basin it is in. So the best draws of
//! three distinct basins of every iteration are each descended to a mode of the final trimmed
//! likelihood ([`super::refine`]); the modes within 2·ln 1000 of the best potential join the last
//! centres, so that the final cover holds every basin the search visited, weighed at T = 1.
//!
//! Finally VN is covered once more and weighted at T = 1 with all measurements: the result is
//! the weighted particle set (with the mode search, its heaviest particle is then replaced by the
//! best of the descents from the best draws of four distinct basins of the set, and the weights
//! recomputed). Clouds larger than `max_points` are first reduced by farthest-point sampling that
//! passes over isolated points ([`reduce_cloud`]; documented cost control for depth cameras: fewer
//! measurements give a wider, conservative posterior).
//!
//! Determinism: each neighbourhood draws from its own ChaCha stream seeded by (seed, iteration,
//! centre index); its draws are evaluated in order, right after they are drawn, in a per-thread
//! scratch whose hints are forgotten first (so the mesh queries' hints, which may change a
//! tolerant answer, come from the same neighbourhood); weights are computed in parallel (rayon)
//! over neighbourhoods but summed in a fixed order, and the resampling stream is sequential, so
//! the result does not depend on the number of threads.

use super::measurement::{MeasurementModel, Scratch};
use crate::control::Control;
use crate::geometry::ObjectModel;
use crate::math::{derive_seed, pose, sample_in_neighbourhood, Delta, Pose};
use crate::params::{count_in_range, in_range_open_low, ParamError};
use nalgebra::{UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Scaling Series parameters (`[filter]` in a scene). Defaults are the paper's (Appendix A).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScalingSeriesParams {
    /// Number of iterations N.
    pub iterations: usize,
    /// Particles sampled per δ-neighbourhood M.
    pub particles_per_neighbourhood: usize,
    /// Position radius of V₀ (m): √3 × 0.1 m.
    pub initial_radius_m: f64,
    /// Orientation radius of V₀ (degrees): 180 = every orientation.
    pub initial_radius_deg: f64,
    /// Terminal position radius δ*,pos (m): √3 × 1 mm.
    pub final_radius_m: f64,
    /// Terminal orientation radius δ*,rot (degrees): 0.1°.
    pub final_radius_deg: f64,
    /// Sensor noise standard deviation per world axis (m), the diagonal of C^{1/2}.
    pub noise_sigma_m: [f64; 3],
    /// Fraction of the measurements kept by the trimmed likelihood (the paper's 80 %).
    pub inlier_fraction: f64,
    /// Visible-surface constraint of Eq. 4 (off e.g. for tactile data).
    pub visibility: bool,
    /// Most neighbourhoods kept by pruning at each iteration (bounds the cost).
    pub max_neighbourhoods: usize,
    /// Clouds larger than this are reduced by farthest-point sampling.
    pub max_points: usize,
    /// Keep the orientation radius for the next iteration when pruning saturates at
    /// `max_neighbourhoods` and most kept centres have no other within the next orientation
    /// radius, so that a posterior wider than the cap can tile keeps its width instead of
    /// collapsing (see the module docs).
    pub hold_when_scattered: bool,
    /// η of the mesh distance tolerance: iteration n computes mesh distances within a factor
    /// (1 + τₙ) of exact, τₙ = min(0.5, η·Tₙ / U_ref) with U_ref the best potential of the
    /// previous iteration (at least 1), exact below τ = 0.002 and in the first and final
    /// weighting. A particle's log-weight then moves by at most about η·U/U_ref. 0: always
    /// exact. Analytic shapes are always exact.
    pub distance_tolerance: f64,
    /// k₀: the iterations weigh only the first k₀ of the N measurements (farthest-point order),
    /// the number the temperature schedule is made for; all N weigh the final particle set at
    /// T = 1. 0: all N in every iteration (see the module docs).
    pub search_points: usize,
    /// Mode search before the final cover and polish of the most likely particle (see
    /// [`super::refine`]). Default (`None`): on without the visibility constraint — tactile
    /// points on every side determine the pose, so the likelihood's mode is well defined — and
    /// off with it, where a partial view leaves the likelihood flat along the face (the paper's
    /// Fig. 2) and its mode means little.
    pub refine_mode: Option<bool>,
    /// Centre of V₀ (world, m); default: the cloud's barycentre.
    pub initial_position: Option<[f64; 3]>,
}

impl Default for ScalingSeriesParams {
    fn default() -> Self {
        Self {
            iterations: 35,
            particles_per_neighbourhood: 15,
            initial_radius_m: 3f64.sqrt() * 0.1,
            initial_radius_deg: 180.0,
            final_radius_m: 3f64.sqrt() * 0.001,
            final_radius_deg: 0.1,
            noise_sigma_m: [0.005; 3],
            inlier_fraction: 0.8,
            visibility: true,
            max_neighbourhoods: 150,
            max_points: 64,
            hold_when_scattered: true,
            distance_tolerance: 0.05,
            search_points: 20,
            refine_mode: None,
            initial_position: None,
        }
    }
}

impl ScalingSeriesParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        count_in_range("filter.iterations", self.iterations, 1, 1000)?;
        count_in_range("filter.particles_per_neighbourhood", self.particles_per_neighbourhood, 1, 10_000)?;
        in_range_open_low("filter.initial_radius_m", self.initial_radius_m, 0.0, 10.0)?;
        in_range_open_low("filter.initial_radius_deg", self.initial_radius_deg, 0.0, 180.0)?;
        in_range_open_low("filter.final_radius_m", self.final_radius_m, 0.0, self.initial_radius_m)?;
        in_range_open_low("filter.final_radius_deg", self.final_radius_deg, 0.0, self.initial_radius_deg)?;
        for (k, s) in self.noise_sigma_m.iter().enumerate() {
            in_range_open_low(&format!("filter.noise_sigma_m[{k}]"), *s, 0.0, 1.0)?;
        }
        in_range_open_low("filter.inlier_fraction", self.inlier_fraction, 0.0, 1.0)?;
        crate::params::in_range("filter.distance_tolerance", self.distance_tolerance, 0.0, 1.0)?;
        count_in_range("filter.max_neighbourhoods", self.max_neighbourhoods, 1, 1_000_000)?;
        count_in_range("filter.max_points", self.max_points, 3, 10_000_000)?;
        if self.search_points != 0 && !(3..=10_000_000).contains(&self.search_points) {
            return Err(ParamError::new(
                "filter.search_points",
                self.search_points,
                "0 (off) or an integer in [3, 10000000]",
            ));
        }
        if let Some(p) = self.initial_position {
            crate::params::finite_vec("filter.initial_position", &p)?;
        }
        Ok(())
    }

    /// Whether the mode search and polish run (`refine_mode`, or its default).
    pub fn refines(&self) -> bool {
        self.refine_mode.unwrap_or(!self.visibility)
    }

    fn delta(&self, n: usize) -> Delta {
        let s = n as f64 / self.iterations as f64;
        let d0 = Delta { pos: self.initial_radius_m, rot: self.initial_radius_deg.to_radians() };
        let d1 = Delta { pos: self.final_radius_m, rot: self.final_radius_deg.to_radians() };
        Delta { pos: d0.pos * (d1.pos / d0.pos).powf(s), rot: d0.rot * (d1.rot / d0.rot).powf(s) }
    }
}

/// One weighted pose hypothesis.
#[derive(Debug, Clone, PartialEq)]
pub struct Particle {
    pub pose: Pose,
    /// Normalised weight (the particles' weights sum to 1).
    pub weight: f64,
    /// Trimmed data potential (Eq. 6) of this pose.
    pub potential: f64,
}

/// What one iteration did (for reports and tuning).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IterationStats {
    pub iteration: usize,
    pub delta_pos_m: f64,
    pub delta_rot_deg: f64,
    /// Annealing temperature of this iteration's weights (Eq. 5; see the module docs), ≥ 1.
    pub temperature: f64,
    /// Measurements weighed in this iteration (the first of the farthest-point order; see
    /// `search_points`).
    pub points: usize,
    /// Relative tolerance τ of the mesh distances in this iteration (0: exact).
    pub distance_tolerance: f64,
    pub particles: usize,
    pub neighbourhoods_kept: usize,
    pub best_potential: f64,
    /// Largest standard deviation of the kept centres' positions (m).
    pub centres_position_std_m: f64,
    /// RMS angle of the kept centres to their mean orientation (degrees).
    pub centres_rotation_rms_deg: f64,
    /// Whether the orientation radius was held for the next iteration (`filter.hold_when_scattered`).
    pub held: bool,
    /// Wall time of the iteration (ms).
    pub wall_ms: f64,
}

/// The filter's result.
#[derive(Debug, Clone)]
pub struct Estimate {
    /// Final weighted particle set.
    pub particles: Vec<Particle>,
    /// Index of the heaviest particle.
    pub most_likely: usize,
    /// The measurements actually used (after farthest-point reduction).
    pub points_used: Vec<Vector3<f64>>,
    /// Per-iteration statistics.
    pub iterations: Vec<IterationStats>,
    /// Each used measurement's term eᵢᵀC⁻¹eᵢ at the most likely pose (exact distances), for the
    /// analysis's fit test.
    pub most_likely_terms: Vec<f64>,
    /// How many of them the trimmed likelihood keeps.
    pub kept_terms: usize,
    /// Wall time of the filter (ms).
    pub wall_ms: f64,
}

/// Why the filter cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EstimationError {
    #[error("the point cloud is empty")]
    EmptyCloud,
    #[error("the point cloud has {count} points; at least 3 are needed to constrain a 6-D pose")]
    TooFewPoints { count: usize },
    #[error("point {index} of the cloud has a non-finite coordinate")]
    NonFinite { index: usize },
    #[error("point {index} of the cloud is at {value:e} m: coordinates must lie within ±{MAX_COORDINATE_M:e} m (a wrong unit or a corrupt file?)")]
    OutOfRange { index: usize, value: f64 },
    #[error("the point cloud is {spread_m:.3e} m across, more than {MAX_CLOUD_TO_MODEL:e} × the model's size ({model_m:.3e} m): not a cloud of this object in these units (see --scale)")]
    TooWide { spread_m: f64, model_m: f64 },
    #[error("the point cloud is degenerate: all points lie within {spread_m:.2e} m of each other")]
    Degenerate { spread_m: f64 },
    #[error("viewpoint has a non-finite coordinate")]
    BadViewpoint,
    #[error("cancelled")]
    Cancelled,
    #[error(transparent)]
    Param(#[from] ParamError),
}

/// Checks a cloud for the filter and ICP: enough finite, non-coincident points.
pub fn validate_cloud(cloud: &[Vector3<f64>]) -> Result<(), EstimationError> {
    if cloud.is_empty() {
        return Err(EstimationError::EmptyCloud);
    }
    if let Some(index) = cloud.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(EstimationError::NonFinite { index });
    }
    if let Some(index) = cloud.iter().position(|p| p.amax() > MAX_COORDINATE_M) {
        return Err(EstimationError::OutOfRange { index, value: cloud[index].amax() });
    }
    if cloud.len() < 3 {
        return Err(EstimationError::TooFewPoints { count: cloud.len() });
    }
    let c = barycentre(cloud);
    let spread = cloud.iter().map(|p| (p - c).norm()).fold(0.0, f64::max);
    if spread < 1e-6 {
        return Err(EstimationError::Degenerate { spread_m: spread });
    }
    Ok(())
}

/// Draws of distinct basins per iteration from which the mode search descends (`refine_mode`).
const MODE_STARTS_PER_ITERATION: usize = 3;

/// Particles of the final set (the best of distinct basins) from which the most likely pose is
/// polished.
const POLISH_STARTS: usize = 4;

/// Modes of the mode search whose potential exceeds the best one's by more than this (2·ln 1000:
/// a likelihood ratio below 1/1000) are not added to the final cover.
const MODE_POTENTIAL_RANGE: f64 = 13.815510557964274;

pub use crate::geometry::MAX_COORDINATE_M;
/// Largest ratio of a cloud's extent to the model's bounding radius accepted by the filter.
pub const MAX_CLOUD_TO_MODEL: f64 = 1e4;

/// Largest distance of a point from the cloud's barycentre (m).
pub fn cloud_radius(cloud: &[Vector3<f64>]) -> f64 {
    let c = barycentre(cloud);
    cloud.iter().map(|p| (p - c).norm()).fold(0.0, f64::max)
}

/// Mean of the points.
pub fn barycentre(cloud: &[Vector3<f64>]) -> Vector3<f64> {
    cloud.iter().sum::<Vector3<f64>>() / cloud.len().max(1) as f64
}

/// Deterministic farthest-point sampling of `k` points, starting from the point nearest the
/// barycentre.
pub fn farthest_point_subset(cloud: &[Vector3<f64>], k: usize) -> Vec<Vector3<f64>> {
    fps(cloud, k, |_| true)
}

/// Neighbours whose distance measures how isolated a point is.
const ISOLATION_NEIGHBOURS: usize = 4;

/// Reduces a cloud to `k` points by farthest-point sampling that passes over isolated points.
///
/// Farthest-point order puts the points farthest from everything first — and false stereo matches
/// floating off the surface are exactly those. So in a cloud larger than `k`, a point is only
/// taken when the distance to its 4th nearest neighbour is at most max(m + 3·1.4826·MAD, 2.5·m),
/// with m and MAD the median and median absolute deviation of that distance over an even sample
/// of up to 256 points (robust while false matches are fewer than half); the floor of 2.5·m keeps
/// the corners of a sampled surface, whose neighbours all lie on one side (up to 2·m). Clouds of
/// at most `k` points are returned as they are (the trimmed likelihood deals with their false
/// matches).
pub fn reduce_cloud(cloud: &[Vector3<f64>], k: usize) -> Vec<Vector3<f64>> {
    if cloud.len() <= k || cloud.len() <= 2 * ISOLATION_NEIGHBOURS {
        return farthest_point_subset(cloud, k);
    }
    let kth = |p: &Vector3<f64>| {
        let mut best = [f64::INFINITY; ISOLATION_NEIGHBOURS + 1];
        for q in cloud {
            let d = (q - p).norm_squared();
            if d < best[ISOLATION_NEIGHBOURS] {
                let mut i = ISOLATION_NEIGHBOURS;
                while i > 0 && best[i - 1] > d {
                    best[i] = best[i - 1];
                    i -= 1;
                }
                best[i] = d;
            }
        }
        // best[0] is the point itself (distance 0).
        best[ISOLATION_NEIGHBOURS].sqrt()
    };
    let stride = cloud.len().div_ceil(256);
    let mut sample: Vec<f64> = cloud.par_iter().step_by(stride).map(kth).collect();
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let m = median(&mut sample);
    let mut dev: Vec<f64> = sample.iter().map(|d| (d - m).abs()).collect();
    let mad = median(&mut dev);
    let limit = (m + 3.0 * 1.4826 * mad).max(2.5 * m);
    fps(cloud, k, |p| kth(p) <= limit)
}

/// Farthest-point sampling of up to `k` points from the point nearest the barycentre, taking only
/// the points `accept` admits (each candidate is asked once, in farthest-point order).
fn fps(cloud: &[Vector3<f64>], k: usize, accept: impl Fn(&Vector3<f64>) -> bool) -> Vec<Vector3<f64>> {
    if cloud.len() <= k {
        return cloud.to_vec();
    }
    let c = barycentre(cloud);
    let mut order: Vec<usize> = (0..cloud.len()).collect();
    order.sort_by(|&a, &b| (cloud[a] - c).norm_squared().total_cmp(&(cloud[b] - c).norm_squared()).then(a.cmp(&b)));
    let Some(first) = order.into_iter().find(|&i| accept(&cloud[i])) else { return Vec::new() };
    crate::math::farthest_point_order(cloud, first, k, |i| accept(&cloud[i])).into_iter().map(|i| cloud[i]).collect()
}

/// The even density cover alone (for the tests): see [`cover_map`].
#[cfg(test)]
fn even_density_cover(centres: &[Pose], delta: Delta, m: usize, seed: u64, iteration: usize) -> Vec<Vec<Pose>> {
    cover_map(centres, delta, m, seed, iteration, || (), |_, kept| kept)
}

/// Even density cover of the union of δ-neighbourhoods of `centres` with M draws each, `f`
/// applied to each centre's kept draws inside the same parallel pass (the filter weighs them
/// there, while they are in cache, instead of in a second pass), with a per-thread state made by
/// `init` (buffers: `f` must leave no trace in it that changes a later centre's result).
///
/// A draw from centre j can only lie in the neighbourhoods of centres within 2δ of j (in position
/// and in orientation), so those lists are built once per iteration and the count of covering
/// neighbourhoods only scans them.
fn cover_map<S, T: Send>(
    centres: &[Pose],
    delta: Delta,
    m: usize,
    seed: u64,
    iteration: usize,
    init: impl Fn() -> S + Sync + Send,
    f: impl Fn(&mut S, Vec<Pose>) -> T + Sync,
) -> Vec<T> {
    let cos_half = (delta.rot.min(std::f64::consts::PI) / 2.0).cos();
    let cos_full = delta.rot.min(std::f64::consts::FRAC_PI_2).cos();
    let r2 = delta.pos * delta.pos;
    // Positions as structure of arrays (the near lists' distance loop vectorises) and quaternion
    // coordinates packed contiguously, for the pairwise tests.
    let n = centres.len();
    let axis = |k: usize| centres.iter().map(|c| c.translation.vector[k]).collect::<Vec<f64>>();
    let (xs, ys, zs) = (axis(0), axis(1), axis(2));
    let rot: Vec<[f64; 4]> = centres.iter().map(|c| c.rotation.coords.into()).collect();
    let sq = |x: f64, y: f64, z: f64, p: &[f64; 3]| (x - p[0]).powi(2) + (y - p[1]).powi(2) + (z - p[2]).powi(2);
    let dist2 = |i: usize, p: &[f64; 3]| sq(xs[i], ys[i], zs[i], p);
    let aligned = |i: usize, q: &[f64; 4], cos: f64| {
        let b = &rot[i];
        (b[0] * q[0] + b[1] * q[1] + b[2] * q[2] + b[3] * q[3]).abs() >= cos
    };
    let inside = |i: usize, p: &[f64; 3], q: &[f64; 4], r2: f64, cos: f64| dist2(i, p) <= r2 && aligned(i, q, cos);
    // The squared distances of a row first, then the orientation test where the distance
    // passes: the values of `inside`.
    let near: Vec<Vec<u32>> = (0..n)
        .into_par_iter()
        .map_init(
            || vec![0.0; n],
            |d2: &mut Vec<f64>, j| {
                let p = [xs[j], ys[j], zs[j]];
                for (((d, &x), &y), &z) in d2.iter_mut().zip(&xs).zip(&ys).zip(&zs) {
                    *d = sq(x, y, z, &p);
                }
                (0..n as u32)
                    .filter(|&i| d2[i as usize] <= 4.0 * r2 && aligned(i as usize, &rot[j], cos_full))
                    .collect()
            },
        )
        .collect();
    let per_centre: Vec<T> = centres
        .par_iter()
        .enumerate()
        .map_init(init, |state, (j, c)| {
            let mut rng = ChaCha8Rng::seed_from_u64(derive_seed(seed, iteration as u64 + 1, j as u64));
            let mut kept = Vec::with_capacity(m);
            for _ in 0..m {
                let x = sample_in_neighbourhood(&mut rng, c, delta);
                let (p, q) = (x.translation.vector.into(), x.rotation.coords.into());
                let k = near[j].iter().filter(|&&i| inside(i as usize, &p, &q, r2, cos_half)).count().max(1);
                if k == 1 || rng.random::<f64>() * (k as f64) < 1.0 {
                    kept.push(x);
                }
            }
            f(state, kept)
        })
        .collect();
    per_centre
}

/// Largest relative distance tolerance of an iteration.
const MAX_TOLERANCE: f64 = 0.5;
/// Smaller tolerances are rounded to 0 (exact).
const MIN_TOLERANCE: f64 = 0.002;

/// Measurements the iterations weigh out of `n` (see `search_points` k₀): min(n, k₀), all when
/// k₀ = 0.
fn search_count(n: usize, k0: usize) -> usize {
    if k0 == 0 {
        n
    } else {
        n.min(k0)
    }
}

/// Fraction of `poses` whose orientation is farther than `angle` (radians) from every other's.
fn isolated_fraction(poses: &[Pose], angle: f64) -> f64 {
    if poses.len() < 2 {
        return 0.0;
    }
    let cos_half = (angle.min(std::f64::consts::PI) / 2.0).cos();
    let isolated = (0..poses.len())
        .filter(|&i| {
            !(0..poses.len())
                .any(|j| j != i && poses[i].rotation.coords.dot(&poses[j].rotation.coords).abs() >= cos_half)
        })
        .count();
    isolated as f64 / poses.len() as f64
}

/// Spread of a set of poses: largest positional standard deviation and RMS angle to the mean
/// orientation (degrees).
fn spread(poses: &[Pose]) -> (f64, f64) {
    let w = vec![1.0; poses.len()];
    let pos: Vec<Vector3<f64>> = poses.iter().map(|p| p.translation.vector).collect();
    let rot: Vec<UnitQuaternion<f64>> = poses.iter().map(|p| p.rotation).collect();
    let q = crate::math::weighted_quaternion_mean(&rot, &w);
    let rms =
        (rot.iter().map(|r| crate::math::rotation_angle(r, &q).powi(2)).sum::<f64>() / rot.len().max(1) as f64).sqrt();
    (crate::math::weighted_pca(&pos, &w).std[0], rms.to_degrees())
}

/// Normalised weights exp(−½(U−U_min)/T).
fn normalised_weights(potentials: &[f64], temperature: f64) -> Vec<f64> {
    let umin = potentials.iter().copied().fold(f64::INFINITY, f64::min);
    let mut w: Vec<f64> = potentials.iter().map(|u| (-(u - umin) / (2.0 * temperature)).exp()).collect();
    let s: f64 = w.iter().sum();
    w.iter_mut().for_each(|x| *x /= s);
    w
}

/// Systematic resampling of `k` draws; returns the distinct drawn indices in increasing order.
fn prune(weights: &[f64], k: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
    let step = 1.0 / k as f64;
    let mut u = rng.random::<f64>() * step;
    let mut out = Vec::with_capacity(k);
    let mut acc = 0.0;
    for (i, w) in weights.iter().enumerate() {
        acc += w;
        let mut taken = false;
        while u < acc && out.len() < k {
            if !taken {
                out.push(i);
                taken = true;
            }
            u += step;
        }
    }
    if out.is_empty() {
        out.push(0);
    }
    out
}

/// Runs the Scaling Series filter on `cloud` (world frame) for `model`. `viewpoint` is the sensor
/// position used by the visibility constraint when `params.visibility` is on. `progress` is called
/// after each iteration with (done, total).
pub fn scaling_series(
    cloud: &[Vector3<f64>],
    model: &ObjectModel,
    viewpoint: Option<Vector3<f64>>,
    params: &ScalingSeriesParams,
    seed: u64,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<Estimate, EstimationError> {
    run(
        cloud,
        model,
        viewpoint,
        params,
        seed,
        &|n, total| {
            if let Some(p) = progress {
                p(n, total)
            }
        },
        &Control::default(),
    )
}

/// [`scaling_series`] under a [`Control`]: progress after each iteration ("iteration n/N"), and
/// a cancellation honoured within one δ-neighbourhood's work (`EstimationError::Cancelled`).
pub fn scaling_series_ctl(
    cloud: &[Vector3<f64>],
    model: &ObjectModel,
    viewpoint: Option<Vector3<f64>>,
    params: &ScalingSeriesParams,
    seed: u64,
    ctl: &Control,
) -> Result<Estimate, EstimationError> {
    let total = params.iterations + 1;
    let report =
        |n: usize, _: usize| ctl.progress(n as f64 / total as f64, &format!("iteration {n}/{}", params.iterations));
    run(cloud, model, viewpoint, params, seed, &report, ctl)
}

fn run(
    cloud: &[Vector3<f64>],
    model: &ObjectModel,
    viewpoint: Option<Vector3<f64>>,
    params: &ScalingSeriesParams,
    seed: u64,
    progress: &(dyn Fn(usize, usize) + Sync),
    ctl: &Control,
) -> Result<Estimate, EstimationError> {
    let start = std::time::Instant::now();
    params.validate()?;
    validate_cloud(cloud)?;
    if viewpoint.is_some_and(|v| !v.iter().all(|c| c.is_finite())) {
        return Err(EstimationError::BadViewpoint);
    }
    let model_m = model.shape.extent_radius();
    let spread_m = cloud_radius(cloud);
    if spread_m > MAX_CLOUD_TO_MODEL * model_m {
        return Err(EstimationError::TooWide { spread_m, model_m });
    }
    let points = reduce_cloud(cloud, params.max_points);
    let view = if params.visibility { viewpoint } else { None };
    let model_of =
        |k: usize| MeasurementModel::new(model, &points[..k], view, params.noise_sigma_m, params.inlier_fraction);
    // The search weighs the first k₀ measurements, the final weighting all (`search_points`).
    let used = search_count(points.len(), params.search_points);
    let mm = model_of(used);
    let m = params.particles_per_neighbourhood;
    // The cover of the δ-neighbourhoods of `centres`, each neighbourhood's draws weighed in
    // order with a scratch of its own: each point's previous answer (the hint of the mesh
    // queries) then comes from the same neighbourhood whatever the thread count, so even the
    // tolerant queries, whose answers may depend on the hint, are reproducible.
    let cover_and_weigh = |mm: &MeasurementModel, centres: &[Pose], delta: Delta, iteration: usize, tolerance: f64| {
        // Per-thread buffers, their hints forgotten before each neighbourhood.
        let groups = cover_map(centres, delta, m, seed, iteration, Scratch::default, |scratch, g| {
            if ctl.cancelled() {
                return (Vec::new(), Vec::new());
            }
            scratch.reset();
            let potentials = mm.potentials_within(&g, scratch, tolerance);
            (g, potentials)
        });
        let particles: Vec<Pose> = groups.iter().flat_map(|(g, _)| g.iter().copied()).collect();
        let potentials: Vec<f64> = groups.iter().flat_map(|(_, u)| u.iter().copied()).collect();
        (particles, potentials)
    };
    let centre0 = params.initial_position.map(Vector3::from).unwrap_or_else(|| barycentre(&points));
    let mut centres = vec![pose(centre0, UnitQuaternion::identity())];
    let mut prune_rng = ChaCha8Rng::seed_from_u64(derive_seed(seed, 0, u64::MAX));
    let mut stats = Vec::with_capacity(params.iterations);
    let lever = model.shape.bounding_radius();
    // Schedule positions of the two radii: the cover of iteration n samples δ(level) and weighs
    // at T(δ(level + 1)); the orientation radius may lag behind the position radius.
    let (mut level_pos, mut level_rot) = (0, 0);
    // Each iteration's best draws of distinct basins: the starts of the mode search before the
    // final cover.
    let mut iteration_bests: Vec<Pose> = Vec::with_capacity(params.iterations);
    let at = |lp: usize, lr: usize| Delta { pos: params.delta(lp).pos, rot: params.delta(lr).rot };
    for n in 1..=params.iterations {
        let t_iter = std::time::Instant::now();
        let d_prev = at(level_pos, level_rot);
        let d_n = at(level_pos + 1, level_rot + 1);
        let temperature = (d_n.pos.min(lever * d_n.rot) / params.final_radius_m).powi(2).max(1.0);
        // Relative distance tolerance of this iteration (see `distance_tolerance`): a particle's
        // potential U is overestimated by at most a factor (1 + τ)², which moves its log-weight
        // by at most ((1 + τ)² − 1)·U/(2T) ≈ η·U/U_ref.
        let tolerance = match stats.last().map(|s: &IterationStats| s.best_potential) {
            Some(u_ref) if params.distance_tolerance > 0.0 => {
                let tau = (params.distance_tolerance * temperature / u_ref.max(1.0)).min(MAX_TOLERANCE);
                if tau >= MIN_TOLERANCE {
                    tau
                } else {
                    0.0
                }
            }
            _ => 0.0,
        };
        let (particles, potentials) = cover_and_weigh(&mm, &centres, d_prev, n, tolerance);
        if ctl.cancelled() {
            return Err(EstimationError::Cancelled);
        }
        let best_potential = potentials.iter().copied().fold(f64::INFINITY, f64::min);
        if params.refines() {
            let s = super::refine::distinct_starts(&particles, &potentials, MODE_STARTS_PER_ITERATION);
            iteration_bests.extend(s.into_iter().map(|i| particles[i]));
        }
        let weights = normalised_weights(&potentials, temperature);
        let k = particles.len().min(params.max_neighbourhoods);
        let kept = prune(&weights, k, &mut prune_rng);
        let kept_poses: Vec<Pose> = kept.iter().map(|&i| particles[i]).collect();
        let (pos_std, rot_rms) = spread(&kept_poses);
        // Saturated and scattered: more comparable particles than the cap keeps, and the kept
        // ones mostly farther apart than the next radius. Shrinking would cover only specks of a
        // posterior wider than the cap can tile, and resampling would then drift onto one of
        // them; the next iteration samples at the same orientation radius instead.
        let hold = params.hold_when_scattered
            && kept.len() * 10 >= params.max_neighbourhoods * 9
            && isolated_fraction(&kept_poses, d_n.rot) > 0.5;
        stats.push(IterationStats {
            iteration: n,
            delta_pos_m: d_n.pos,
            delta_rot_deg: d_n.rot.to_degrees(),
            temperature,
            points: used,
            distance_tolerance: tolerance,
            particles: particles.len(),
            neighbourhoods_kept: kept.len(),
            best_potential,
            centres_position_std_m: pos_std,
            centres_rotation_rms_deg: rot_rms,
            held: hold,
            wall_ms: t_iter.elapsed().as_secs_f64() * 1e3,
        });
        centres = kept_poses;
        level_pos += 1;
        if !hold {
            level_rot += 1;
        }
        if ctl.cancelled() {
            return Err(EstimationError::Cancelled);
        }
        progress(n, params.iterations);
    }
    let final_model = model_of(points.len());
    if params.refines() {
        // Modes reached by descent from each iteration's best draws of distinct basins join the
        // last centres, so that the final cover holds every basin the search visited, weighed at
        // T = 1.
        let starts = super::refine::distinct_poses(&iteration_bests, 0.005, 5f64.to_radians());
        let modes: Vec<(Pose, f64)> = starts
            .par_iter()
            .map(|x| {
                let u = final_model.potential(x, &mut Scratch::default());
                super::refine::refine_mode(&final_model, model, &points, view, x, u)
            })
            .collect();
        // Only modes that can carry weight at T = 1: within 2·ln(1000) of the best potential
        // (a likelihood ratio above 1/1000).
        let u_best = modes.iter().map(|m| m.1).fold(f64::INFINITY, f64::min);
        let kept: Vec<Pose> = modes.iter().filter(|m| m.1 <= u_best + MODE_POTENTIAL_RANGE).map(|m| m.0).collect();
        centres.extend(super::refine::distinct_poses(&kept, 1e-3, 1f64.to_radians()));
    }
    let (mut final_poses, mut potentials) =
        cover_and_weigh(&final_model, &centres, at(level_pos, level_rot), params.iterations + 1, 0.0);
    if ctl.cancelled() {
        return Err(EstimationError::Cancelled);
    }
    if params.refines() {
        // The heaviest particle is the one of least potential (ties: the first, as below).
        let best = (0..potentials.len()).min_by(|&a, &b| potentials[a].total_cmp(&potentials[b])).unwrap_or(0);
        // Polished from the best draws of distinct basins of the final set; the best result
        // replaces the heaviest particle.
        let starts = super::refine::distinct_starts(&final_poses, &potentials, POLISH_STARTS);
        let polished: Vec<(Pose, f64)> = starts
            .par_iter()
            .map(|&i| super::refine::refine_mode(&final_model, model, &points, view, &final_poses[i], potentials[i]))
            .collect();
        if let Some(&(x, u)) = polished.iter().min_by(|a, b| a.1.total_cmp(&b.1)) {
            if u <= potentials[best] {
                final_poses[best] = x;
                potentials[best] = u;
            }
        }
    }
    let weights = normalised_weights(&potentials, 1.0);
    let particles: Vec<Particle> = final_poses
        .into_iter()
        .zip(weights)
        .zip(potentials)
        .map(|((pose, weight), potential)| Particle { pose, weight, potential })
        .collect();
    let most_likely = (0..particles.len())
        .max_by(|&a, &b| particles[a].weight.total_cmp(&particles[b].weight).then(b.cmp(&a)))
        .unwrap_or(0);
    let mut scratch = Scratch::default();
    final_model.terms(&particles[most_likely].pose, &mut scratch);
    Ok(Estimate {
        particles,
        most_likely,
        most_likely_terms: scratch.terms,
        kept_terms: final_model.kept(),
        points_used: points,
        iterations: stats,
        wall_ms: start.elapsed().as_secs_f64() * 1e3,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_runs_from_initial_to_terminal_radius() {
        let p = ScalingSeriesParams::default();
        let d0 = p.delta(0);
        let dn = p.delta(p.iterations);
        assert!((d0.pos - p.initial_radius_m).abs() < 1e-12);
        assert!((d0.rot - std::f64::consts::PI).abs() < 1e-12);
        assert!((dn.pos - p.final_radius_m).abs() < 1e-12);
        assert!((dn.rot.to_degrees() - 0.1).abs() < 1e-9);
    }

    #[test]
    fn systematic_prune_keeps_heavy_particles() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let w = [0.0, 0.5, 0.0, 0.5, 0.0];
        assert_eq!(prune(&w, 5, &mut rng), vec![1, 3]);
        let flat = [0.25; 4];
        assert_eq!(prune(&flat, 4, &mut rng), vec![0, 1, 2, 3]);
        assert_eq!(prune(&flat, 2, &mut rng).len(), 2);
    }

    #[test]
    fn even_density_cover_is_even_over_overlaps() {
        // Two identical centres: the union is one ball, so about M particles survive, not 2M.
        let c = Pose::identity();
        let delta = Delta { pos: 0.01, rot: 0.1 };
        let n: usize = (0..200).map(|it| even_density_cover(&[c, c], delta, 20, 3, it).concat().len()).sum();
        let mean = n as f64 / 200.0;
        assert!((mean - 20.0).abs() < 1.5, "mean {mean}");
    }

    #[test]
    fn isolation_counts_orientations_without_a_neighbour_in_angle() {
        // Orientations 10° apart about z (positions far apart: only the angle counts).
        let poses: Vec<Pose> = (0..5)
            .map(|i| {
                let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), (10.0 * i as f64).to_radians());
                pose(Vector3::new(i as f64, 0.0, 0.0), q)
            })
            .collect();
        assert_eq!(isolated_fraction(&poses, 5f64.to_radians()), 1.0);
        assert_eq!(isolated_fraction(&poses, 10.5f64.to_radians()), 0.0);
        let mut pair = poses[..2].to_vec();
        pair.push(pose(Vector3::zeros(), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 1.0)));
        assert!((isolated_fraction(&pair, 10.5f64.to_radians()) - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(isolated_fraction(&poses[..1], 1.0), 0.0);
    }

    #[test]
    fn farthest_point_subset_spreads() {
        let cloud: Vec<_> = (0..100).map(|i| Vector3::new(i as f64 * 0.001, 0.0, 0.0)).collect();
        let s = farthest_point_subset(&cloud, 3);
        assert_eq!(s.len(), 3);
        assert!(s.contains(&cloud[0]) && s.contains(&cloud[99]));
    }

    #[test]
    fn the_search_weighs_a_prefix_and_leaves_small_clouds_alone() {
        assert_eq!(search_count(64, 20), 20);
        assert_eq!(search_count(15, 20), 15);
        assert_eq!(search_count(64, 0), 64);
        // A cloud of at most k₀ points gives the same estimate bit for bit with k₀ = 0.
        let model = ObjectModel::new(crate::geometry::Shape::Box { half: Vector3::new(0.02, 0.03, 0.04) });
        let cloud: Vec<_> =
            (0..20).map(|i| Vector3::new(0.28, -0.025 + 0.0025 * i as f64, 0.01 + 0.003 * (i % 7) as f64)).collect();
        let view = Some(Vector3::new(0.0, 0.0, 0.2));
        let on = ScalingSeriesParams { iterations: 12, ..Default::default() };
        let off = ScalingSeriesParams { search_points: 0, ..on.clone() };
        let a = scaling_series(&cloud, &model, view, &on, 3, None).unwrap();
        let b = scaling_series(&cloud, &model, view, &off, 3, None).unwrap();
        assert_eq!(a.particles, b.particles);
        assert!(a.iterations.iter().all(|it| it.points == 20));
        // Impossible values name the field and the allowed values.
        let bad = ScalingSeriesParams { search_points: 2, ..Default::default() };
        let err = bad.validate().unwrap_err().to_string();
        assert!(err.contains("filter.search_points") && err.contains("0 (off)"), "{err}");
    }

    #[test]
    fn bad_clouds_are_rejected() {
        let model = ObjectModel::new(crate::geometry::Shape::Sphere { radius: 0.02 });
        let p = ScalingSeriesParams::default();
        let run = |c: &[Vector3<f64>]| scaling_series(c, &model, None, &p, 1, None).map(|_| ());
        assert_eq!(run(&[]), Err(EstimationError::EmptyCloud));
        assert_eq!(run(&[Vector3::zeros(), Vector3::x()]), Err(EstimationError::TooFewPoints { count: 2 }));
        assert_eq!(
            run(&[Vector3::zeros(), Vector3::new(f64::NAN, 0.0, 0.0), Vector3::x()]),
            Err(EstimationError::NonFinite { index: 1 })
        );
        assert!(matches!(run(&[Vector3::x(); 5]), Err(EstimationError::Degenerate { .. })));
        let bad = ScalingSeriesParams { iterations: 0, ..Default::default() };
        let err =
            scaling_series(&[Vector3::zeros(), Vector3::x(), Vector3::y()], &model, None, &bad, 1, None).unwrap_err();
        assert!(err.to_string().contains("filter.iterations"), "{err}");
    }
}
