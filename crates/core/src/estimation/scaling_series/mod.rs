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
//! *The schedule follows the noise* (our addition, `noise_schedule`, on by default). The
//! annealed likelihood of N points at temperature T is about σ·√(T/N) wide; the paper's
//! Tₙ = (δₙ/δ*)² keeps that width a fixed share of δₙ for σ = 5 mm. For a smaller σ the same
//! temperatures make the likelihood narrower than the draws can resolve (with σ = 0.5 mm the
//! set collapsed onto a few dozen particles off the truth), so the terminal radii are scaled by
//! s = σ/5 mm and N·ln(1/s)/ln(δ₀/δ*) iterations are added at the paper's shrink rate: the
//! temperature Tₙ = (δₙ/δ*)²  then gives σ√Tₙ = 5 mm·δₙ/δ*,paper — the paper's annealed width at
//! every radius — and reaches T = 1 when δ* = s·δ*,paper. With each point's own noise
//! ([`scaling_series_with_noise`]) σ is the median of the points' σ along their viewing rays.
//!
//! *Each point's own noise* (Eq. 5 with Cᵢ). A stereo point's covariance is long along its
//! viewing ray; its term is |eᵢ|²/(êᵢᵀCᵢêᵢ), the residual in units of the noise along itself
//! (inside a face the closest-point residual lies along the model normal: Eq. 5 projected on
//! the normal, see [`super::measurement`]).
//!
//! *Each point's noise along its viewing ray.* A sensor's point is long along the ray from the
//! viewpoint through it; where its Euclidean closest surface point lies across an edge, the
//! surface point on that ray explains it better, and the smaller of the two Mahalanobis terms
//! counts (see [`super::measurement`]; meshes only: the primitives' faces are handled exactly
//! by the closest-point term's plane inside a face, and their ray casts are not implemented).
//!
//! *Global check* (our addition, `global_starts`, 200 by default). Before the final cover, the
//! best centre is turned by the 24 rotations of a cube about the object's own centre (a one-sided
//! cloud's turned object stays behind the seen surface) and about the cloud's barycentre, and
//! beyond 48 by rotations spread evenly over SO(3) about the object's centre (a super-Fibonacci
//! spiral on the unit quaternions, Alexa 2022: a low-discrepancy set whose k-th element does not
//! depend on the seed — a mug turned about its own axis so that the handle lies elsewhere is
//! not a cube rotation); each start is descended to a mode of the final likelihood
//! ([`super::refine`]), and the modes within 2·ln 1000 of the best centre's potential join the
//! centres: a flipped or turned basin the search never visited is weighed at T = 1 like the
//! others. The count was chosen on the tuning set (`docs/heldout.md`, fourth round).
//!
//! *Evidence and polish on every point* (our additions, `evidence_mixture`,
//! `polish_all_points`, on by default). The trimmed likelihood drops a fifth of the points for
//! free under every hypothesis, so a wrong basin that explains four fifths of the cloud can beat
//! the truth on it. The modes the search reached (the global check's, each iteration's best
//! basins', the final set's best of distinct basins) are therefore weighed on the *evidence*: every
//! measurement (up to 10,000) under a Gaussian + uniform-outlier mixture
//! ([`super::measurement::OutlierMixture`], `evidence_mixture`): a measurement is a visible-surface
//! point moved by its noise, or with probability ε a false match uniform over the cloud's box;
//! ε ∈ [0, `max_outlier_weight`] is estimated at each pose (the profile likelihood; reported as
//! [`Estimate::outlier_weight`]). A clean cloud gets ε = 0 and every point's full quadratic term;
//! a false match costs −2 ln(εκ), what the estimated rate says. (Without the mixture: each term
//! capped at c² = `evidence_cap_sigma`², a truncated quadratic.) The best modes are
//! descended on it, and the best result is the most likely pose. The search itself keeps the
//! trimmed likelihood, which a far-off hypothesis can follow; the particle weights stay those of
//! the reduced cloud at T = 1, a conservative spread. [`Estimate::modes`] lists the distinct
//! modes with their evidence, for the analysis's competing-mode test.
//!
//! Finally VN is covered once more and weighted at T = 1 with all measurements (at T = ρ² when
//! the residuals at the most likely pose exceed the noise model by ρ > 1, `scale_noise_to_fit`:
//! the fit test's ratio, at most 3 — a plug-in estimate of a noise scale the sensor's model
//! understates, which widens the set and never narrows it): the result is the weighted particle
//! set (with the mode search, its heaviest particle is then replaced by the
//! best of the descents from the best draws of four distinct basins of the set, and the weights
//! recomputed). Clouds larger than `max_points` are first reduced by farthest-point sampling that
//! passes over isolated points ([`reduce_cloud`]; documented cost control for depth cameras: fewer
//! measurements give a wider, conservative posterior).
//!
//! *Several measurement sets* ([`scaling_series_sets`]). The sets are independent given the
//! pose, so the likelihood is the product of theirs: the potential is the sum of every point's
//! term, each with its own set's noise (Cᵢ, or the set's σ) and viewpoint (Eq. 4's facing and
//! occlusion from its own sensor; none for touch). The farthest-point order (the reduction, and
//! with several sets always) runs over the union, so the search's first k₀ points come from
//! every set; the points of a set are then kept together
//! (the measurement model evaluates a run of one viewpoint at once). The schedule follows the
//! median σ of the union.
//!
//! *Adding a view to a finished estimate* ([`refine_with_sets`]). The fused posterior
//! p(x | D₁, D₂) ∝ p(D₂ | x)·p(x | D₁) is negligible wherever p(x | D₁) is, and the prior's
//! final particles are an even cover of the region where p(x | D₁) holds its weight (the last
//! cover of its search, and the modes its global check and mode search kept). So the search
//! starts there instead of V₀: the prior's particles are weighed by the fused likelihood of
//! the first k₀ points at T = 1 and `max_neighbourhoods` of them resampled as the first
//! centres; the position radius restarts at three times the prior's position spread (largest
//! standard deviation) and shrinks on the schedule's rate to the terminal radius (at least
//! three iterations), annealing as the schedule does, so that a basin a few σ outside the
//! prior's cover is still reached; the orientation radius stays at the prior's last one. The
//! global check (its first 48 starts only, the cube's 24 rotations about both centres: the
//! prior's particles already hold the modes its own check kept), the mode search, the final
//! cover and the polish then run as in a fresh estimate, on every set. What is reused: the
//! prior's particles (where to search) — never its weights, which the fused likelihood
//! recomputes. Measured on box_front with a side view
//! (20 seeds, `tests/fusion.rs`): the mean pose of the refined and of the at-once estimate
//! differ by a median of 0.1 mm and 0.27°, two at-once runs with different seeds by 0.1 mm and
//! 0.35°; the 90 % position regions by a median factor of e^0.18 (at once vs at once: e^0.17),
//! the orientation regions by e^0.45 — larger, since the refinement keeps the prior's
//! orientation radius (e^0.18 between two at-once runs; shrinking it instead moved the mean
//! orientation by 1.3°). The refinement takes 15–29 iterations instead of 42.
//!
//! Determinism: each neighbourhood draws from its own ChaCha stream seeded by (seed, iteration,
//! centre index); its draws are evaluated in order, right after they are drawn, in a per-thread
//! scratch whose hints are forgotten first (so the mesh queries' hints, which may change a
//! tolerant answer, come from the same neighbourhood); weights are computed in parallel (rayon)
//! over neighbourhoods but summed in a fixed order, and the resampling stream is sequential, so
//! the result does not depend on the number of threads.

use super::measurement::{MeasurementModel, PointNoise, Scratch};
use crate::control::Control;
use crate::geometry::ObjectModel;
use crate::math::{derive_seed, pose, sample_in_neighbourhood, Delta, Pose};
use crate::params::ParamError;
use nalgebra::{UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

mod cloud;
mod params;

pub use cloud::{
    barycentre, cloud_radius, farthest_point_subset, reduce_cloud, reduce_cloud_indices, spread_order, validate_cloud,
};
pub use params::{Evidence, NoiseChoice, ScalingSeriesParams, MIN_SIGMA_M};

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

/// The measurement noise the filter used (reported with the estimate).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum NoiseModel {
    /// One σ per world axis for every point (`filter.noise_sigma_m`).
    Common { sigma_m: [f64; 3] },
    /// Each point's own covariance (a stereo PLY's `cov_*`); σ the schedule followed: the median
    /// along the viewing rays.
    PerPoint { points: usize, schedule_sigma_m: f64 },
}

/// A mode of the likelihood the search reached by descent (the global check's starts, each
/// iteration's best basins, the polish), with its potential on every measurement of the cloud.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    pub pose: Pose,
    /// Trimmed (or capped) potential Σ eᵢᵀC⁻¹eᵢ over the whole cloud: a mode's likelihood
    /// relative to another's is exp(−ΔU/2).
    pub potential: f64,
}

/// The filter's result.
#[derive(Debug, Clone)]
pub struct Estimate {
    /// The noise model of the terms.
    pub noise: NoiseModel,
    /// The distinct modes the search reached (1 mm and 1° apart): the most likely pose first,
    /// then the others, least potential first. Their potentials are on the whole cloud with
    /// `polish_all_points`, else on the used measurements.
    pub modes: Vec<Mode>,
    /// Final weighted particle set.
    pub particles: Vec<Particle>,
    /// Index of the most likely pose: with `polish_all_points`, the best of the polished modes
    /// on the evidence (every point) when it improves on the heaviest particle there — it need
    /// not be the heaviest (the weights are those of the reduced cloud); otherwise the heaviest
    /// particle.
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
    /// The share of false matches the evidence mixture estimates at the most likely pose
    /// (`filter.evidence_mixture`); `None` with another evidence likelihood.
    pub outlier_weight: Option<f64>,
    /// The factor ρ ≥ 1 by which the residuals at the most likely pose exceed the noise model
    /// (`filter.scale_noise_to_fit`; 1 without it): the final weights are taken at T = ρ².
    pub noise_scale: f64,
    /// Wall time of the filter (ms).
    pub wall_ms: f64,
}

/// The trimming of the fit test for `n` terms of which the search's model keeps `kept`: the
/// fraction and the count kept. With capped terms nothing is trimmed; the test then trims as
/// the paper's filter would (80 %).
pub fn fit_trimming(params: &ScalingSeriesParams, n: usize, kept: usize) -> (f64, usize) {
    match params.outlier_cap_sigma {
        Some(_) => (0.8, ((n as f64 * 0.8).ceil() as usize).max(1)),
        None => (params.inlier_fraction, kept),
    }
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
    #[error("the noise covariance of point {index} {reason}")]
    BadCovariance { index: usize, reason: String },
    #[error("{given} noise covariances for a cloud of {points} points: one per point")]
    CovarianceCount { given: usize, points: usize },
    #[error("measurement set {set}")]
    Set {
        set: usize,
        #[source]
        source: Box<EstimationError>,
    },
    #[error("cancelled")]
    Cancelled,
    #[error(transparent)]
    Param(#[from] ParamError),
}

/// Fewest iterations when a view is added to a finished estimate ([`refine_with_sets`]).
const REFINE_ITERATIONS: usize = 3;

/// Starts of the global check that are the cube's turns: its 24 rotations about the object's
/// own centre, then about the cloud's barycentre.
const CUBE_STARTS: usize = 48;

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

/// `n` rotations spread evenly over SO(3): the super-Fibonacci spiral on the unit quaternions
/// (Alexa 2022, "Super-Fibonacci spirals: fast, low-discrepancy sampling of SO(3)").
fn super_fibonacci(n: usize) -> Vec<UnitQuaternion<f64>> {
    let phi = std::f64::consts::SQRT_2;
    let psi = 1.533_751_168_755_204_3;
    (0..n)
        .map(|i| {
            let s = i as f64 + 0.5;
            let (r, big_r) = ((s / n as f64).sqrt(), (1.0 - s / n as f64).sqrt());
            let (a, b) = (std::f64::consts::TAU * s / phi, std::f64::consts::TAU * s / psi);
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                big_r * b.cos(),
                r * a.sin(),
                r * a.cos(),
                big_r * b.sin(),
            ))
        })
        .collect()
}

/// The 24 rotations that map the cube onto itself (signed permutation matrices of determinant 1).
fn cube_rotations() -> Vec<UnitQuaternion<f64>> {
    let perms = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    let mut out = Vec::with_capacity(24);
    for p in perms {
        for signs in 0..8 {
            let mut m = nalgebra::Matrix3::zeros();
            for (row, &col) in p.iter().enumerate() {
                m[(row, col)] = if signs & (1 << row) == 0 { 1.0 } else { -1.0 };
            }
            if m.determinant() > 0.0 {
                out.push(UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m)));
            }
        }
    }
    out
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

/// Each start descended to a mode of `mm`'s likelihood ([`super::refine::refine_mode`]), in
/// parallel, in the starts' order.
fn descend_all(mm: &MeasurementModel, starts: &[Pose]) -> Vec<(Pose, f64)> {
    starts
        .par_iter()
        .map(|x| {
            let u = mm.potential(x, &mut Scratch::default());
            super::refine::refine_mode(mm, x, u)
        })
        .collect()
}

/// The model's bounding-box centre and principal axes (model frame; the primitives' own axes):
/// the frame the global check turns the object in.
fn model_frame(model: &ObjectModel) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let centre = model.shape.box_centre();
    let axes = match &model.shape {
        crate::geometry::Shape::Mesh(m) if m.vertices.len() >= 4 => {
            let pca = crate::math::weighted_pca(&m.vertices, &vec![1.0; m.vertices.len()]);
            let [a, b, _] = pca.axes;
            let c = a.cross(&b);
            UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
                nalgebra::Matrix3::from_columns(&[a, b, c]),
            ))
        }
        _ => UnitQuaternion::identity(),
    };
    (centre, axes)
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
    scaling_series_with_noise(cloud, None, model, viewpoint, params, seed, progress)
}

/// [`scaling_series`] with each point's own noise covariance (world frame, m²; `None`: the
/// common `noise_sigma_m`, as with `params.noise_model = "common"`).
pub fn scaling_series_with_noise(
    cloud: &[Vector3<f64>],
    covariance: Option<&[nalgebra::Matrix3<f64>]>,
    model: &ObjectModel,
    viewpoint: Option<Vector3<f64>>,
    params: &ScalingSeriesParams,
    seed: u64,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<Estimate, EstimationError> {
    let report = |n: usize, total: usize| {
        if let Some(p) = progress {
            p(n, total)
        }
    };
    let input = Input::single(cloud, covariance, viewpoint);
    run_with(&input, model, params, seed, &report, &Control::default(), None)
}

/// The filter on one measurement set (its points, its noise model as `params.noise_model`
/// allows, its viewpoint) under a [`Control`]: `progress(n, total)` after each iteration, and a
/// cancellation honoured within one δ-neighbourhood's work (`EstimationError::Cancelled`).
pub fn scaling_series_set(
    set: &super::MeasurementSet,
    model: &ObjectModel,
    params: &ScalingSeriesParams,
    seed: u64,
    progress: &(dyn Fn(usize, usize) + Sync),
    ctl: &Control,
) -> Result<Estimate, EstimationError> {
    scaling_series_sets(std::slice::from_ref(set), model, params, seed, progress, ctl)
}

/// The filter on several measurement sets at once — one likelihood, the product of each set's
/// (the sum of their potentials), each point weighed with its own set's noise and viewpoint.
/// Sets without covariances have the common `noise_sigma_m` (as a covariance σ²I when another
/// set gives covariances).
pub fn scaling_series_sets(
    sets: &[super::MeasurementSet],
    model: &ObjectModel,
    params: &ScalingSeriesParams,
    seed: u64,
    progress: &(dyn Fn(usize, usize) + Sync),
    ctl: &Control,
) -> Result<Estimate, EstimationError> {
    let input = Input::of_sets(sets, params)?;
    run_with(&input, model, params, seed, progress, ctl, None)
}

/// The distribution of a finished estimate refined by more measurement sets: `sets` are all the
/// sets (those `prior` was estimated from and the new ones), weighed together as
/// [`scaling_series_sets`] does; the search starts from `prior`'s final particles instead of the
/// whole initial region (see the module docs, *adding a view*).
pub fn refine_with_sets(
    prior: &Estimate,
    sets: &[super::MeasurementSet],
    model: &ObjectModel,
    params: &ScalingSeriesParams,
    seed: u64,
    progress: &(dyn Fn(usize, usize) + Sync),
    ctl: &Control,
) -> Result<Estimate, EstimationError> {
    let input = Input::of_sets(sets, params)?;
    run_with(&input, model, params, seed, progress, ctl, Some(prior))
}

/// The filter's measurements: every set's points in order, each point's covariance (where a set
/// gives them), viewpoint and set.
struct Input<'a> {
    cloud: std::borrow::Cow<'a, [Vector3<f64>]>,
    covariance: Option<std::borrow::Cow<'a, [nalgebra::Matrix3<f64>]>>,
    viewpoints: Vec<Option<Vector3<f64>>>,
    set_of: Vec<u32>,
}

impl<'a> Input<'a> {
    fn single(
        cloud: &'a [Vector3<f64>],
        covariance: Option<&'a [nalgebra::Matrix3<f64>]>,
        viewpoint: Option<Vector3<f64>>,
    ) -> Self {
        Self {
            cloud: cloud.into(),
            covariance: covariance.map(Into::into),
            viewpoints: vec![viewpoint; cloud.len()],
            set_of: vec![0; cloud.len()],
        }
    }

    fn of_sets(sets: &'a [super::MeasurementSet], params: &ScalingSeriesParams) -> Result<Self, EstimationError> {
        if let [set] = sets {
            let mut one = Self::single(&set.points, set.covariance.as_deref(), set.viewpoint);
            one.covariance = set.covariance.as_deref().map(Into::into);
            return Ok(one);
        }
        if sets.is_empty() {
            return Err(EstimationError::EmptyCloud);
        }
        for (k, s) in sets.iter().enumerate() {
            if let Some(c) = &s.covariance {
                if c.len() != s.points.len() {
                    return Err(EstimationError::Set {
                        set: k,
                        source: Box::new(EstimationError::CovarianceCount { given: c.len(), points: s.points.len() }),
                    });
                }
            }
        }
        let common = nalgebra::Matrix3::from_diagonal(&Vector3::from(params.noise_sigma_m.map(|s| s * s)));
        let any_cov = sets.iter().any(|s| s.covariance.is_some());
        Ok(Self {
            cloud: sets.iter().flat_map(|s| s.points.iter().copied()).collect::<Vec<_>>().into(),
            covariance: any_cov.then(|| {
                sets.iter()
                    .flat_map(|s| match &s.covariance {
                        Some(c) => c.clone(),
                        None => vec![common; s.points.len()],
                    })
                    .collect::<Vec<_>>()
                    .into()
            }),
            viewpoints: sets.iter().flat_map(|s| std::iter::repeat_n(s.viewpoint, s.points.len())).collect(),
            set_of: sets.iter().enumerate().flat_map(|(k, s)| std::iter::repeat_n(k as u32, s.points.len())).collect(),
        })
    }

    /// The set of the point at `index` of the concatenated cloud.
    fn set_at(&self, index: usize) -> u32 {
        self.set_of.get(index).copied().unwrap_or(0)
    }
}

/// `indices` with the points of each measurement set together (stably, by set), separately
/// before and after `split`: the measurement model evaluates a run of one viewpoint at once,
/// and the search's first `split` measurements stay the same points.
fn grouped_by_set(mut indices: Vec<usize>, split: usize, input: &Input) -> Vec<usize> {
    let split = split.min(indices.len());
    let (a, b) = indices.split_at_mut(split);
    a.sort_by_key(|&i| input.set_of[i]);
    b.sort_by_key(|&i| input.set_of[i]);
    indices
}

/// Each covariance checked: finite, symmetric and positive definite, with a standard deviation
/// of 1 µm to 1 m along every axis.
fn checked_noise(c: &[nalgebra::Matrix3<f64>], points: usize) -> Result<Vec<PointNoise>, EstimationError> {
    if c.len() != points {
        return Err(EstimationError::CovarianceCount { given: c.len(), points });
    }
    c.iter()
        .enumerate()
        .map(|(index, m)| {
            let bad = |reason: &str| EstimationError::BadCovariance { index, reason: reason.to_string() };
            if !m.iter().all(|v| v.is_finite()) {
                return Err(bad("has a non-finite entry"));
            }
            if (m - m.transpose()).amax() > 1e-9 * m.amax() {
                return Err(bad("is not symmetric"));
            }
            let eig = m.symmetric_eigenvalues();
            let (lo, hi) = (eig.min(), eig.max());
            if lo <= 0.0 {
                return Err(bad("is not positive definite"));
            }
            let (min, max) = (params::MIN_SIGMA_M, 1.0);
            if lo.sqrt() < min || hi.sqrt() > max {
                return Err(bad(&format!(
                    "has standard deviations {:.3e}–{:.3e} m: each must lie in [{min:e}, {max}] m",
                    lo.sqrt(),
                    hi.sqrt()
                )));
            }
            Ok(PointNoise::new(*m))
        })
        .collect()
}

/// The noise σ (m) the schedule is tied to with each point's own noise: the median over the
/// points of the standard deviation along the viewing ray (along which a visible surface's
/// normal mostly lies), or of √(trace/3) without a viewpoint.
fn schedule_sigma(cloud: &[Vector3<f64>], noise: &[PointNoise], views: &[Option<Vector3<f64>>]) -> f64 {
    let mut s: Vec<f64> = cloud
        .iter()
        .zip(noise)
        .zip(views)
        .map(|((p, n), view)| match view.and_then(|v| (p - v).try_normalize(1e-12)) {
            Some(ray) => n.variance_along(&ray).sqrt(),
            None => (n.covariance.trace() / 3.0).sqrt(),
        })
        .collect();
    s.sort_by(f64::total_cmp);
    s[s.len() / 2]
}

/// The filter on `input` with each point's covariance where given and `params.noise_model`
/// allows it (checked point by point), the common `noise_sigma_m` otherwise; from the whole
/// initial region, or from `prior`'s final particles.
fn run_with(
    input: &Input,
    model: &ObjectModel,
    params: &ScalingSeriesParams,
    seed: u64,
    progress: &(dyn Fn(usize, usize) + Sync),
    ctl: &Control,
    prior: Option<&Estimate>,
) -> Result<Estimate, EstimationError> {
    let start = std::time::Instant::now();
    params.validate()?;
    let cloud: &[Vector3<f64>] = &input.cloud;
    let several = input.set_of.last().is_some_and(|&k| k > 0);
    // A point's error names its set and its index there when there are several sets.
    let in_set = |e: EstimationError| -> EstimationError {
        let local = |index: usize| {
            let set = input.set_at(index);
            (set as usize, index - input.set_of.iter().position(|&k| k == set).unwrap_or(0))
        };
        match e {
            EstimationError::BadCovariance { index, reason } if several => {
                let (set, index) = local(index);
                EstimationError::Set { set, source: Box::new(EstimationError::BadCovariance { index, reason }) }
            }
            EstimationError::NonFinite { index } if several => {
                let (set, index) = local(index);
                EstimationError::Set { set, source: Box::new(EstimationError::NonFinite { index }) }
            }
            EstimationError::OutOfRange { index, value } if several => {
                let (set, index) = local(index);
                EstimationError::Set { set, source: Box::new(EstimationError::OutOfRange { index, value }) }
            }
            e => e,
        }
    };
    let noise = match &input.covariance {
        Some(c) if params.noise_model == NoiseChoice::Sensor => Some(checked_noise(c, cloud.len()).map_err(in_set)?),
        _ => None,
    };
    let noise = noise.as_deref();
    let no_views = vec![None; cloud.len()];
    let viewpoints: &[Option<Vector3<f64>>] = if params.visibility { &input.viewpoints } else { &no_views };
    // With each point's own noise, the schedule follows its typical σ.
    let mut tied = params.clone();
    if let Some(n) = noise {
        tied.noise_sigma_m = [schedule_sigma(cloud, n, viewpoints).max(params::MIN_SIGMA_M); 3];
    }
    let params = &tied.tied_to_noise();
    validate_cloud(cloud).map_err(in_set)?;
    for (k, v) in input.viewpoints.iter().enumerate() {
        if v.is_some_and(|v| !v.iter().all(|c| c.is_finite())) {
            return Err(match several {
                true => EstimationError::Set {
                    set: input.set_at(k) as usize,
                    source: Box::new(EstimationError::BadViewpoint),
                },
                false => EstimationError::BadViewpoint,
            });
        }
    }
    let model_m = model.shape.extent_radius();
    let spread_m = cloud_radius(cloud);
    if spread_m > MAX_CLOUD_TO_MODEL * model_m {
        return Err(EstimationError::TooWide { spread_m, model_m });
    }
    // The search weighs the first k₀ measurements, the final weighting all (`search_points`).
    // Several sets: the union in farthest-point order even when it is not reduced, so that the
    // search's first k₀ measurements come from every set (one set keeps its input order).
    let reduced = match reduce_cloud_indices(cloud, params.max_points) {
        r if several && r.len() == cloud.len() => spread_order(cloud),
        r => r,
    };
    let used = search_count(reduced.len(), params.search_points);
    let kept_points = grouped_by_set(reduced, used, input);
    let points: Vec<Vector3<f64>> = kept_points.iter().map(|&i| cloud[i]).collect();
    let points_noise: Option<Vec<PointNoise>> = noise.map(|n| kept_points.iter().map(|&i| n[i]).collect());
    let points_views: Vec<Option<Vector3<f64>>> = kept_points.iter().map(|&i| viewpoints[i]).collect();
    let view = points_views.first().copied().flatten();
    let model_of = |k: usize| {
        MeasurementModel::new(model, &points[..k], view, params.noise_sigma_m, params.inlier_fraction)
            .with_viewpoints(&points_views[..k])
            .with_cap(params.outlier_cap_sigma)
            .with_point_noise(points_noise.as_deref().map(|n| &n[..k]))
    };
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
    // at T(δ(level + 1)); the orientation radius may lag behind the position radius. Both stop
    // at the terminal radius (level N).
    let (mut level_pos, mut level_rot) = (0, 0);
    let last = params.iterations;
    // The iterations to run, and the index of the first one's random streams.
    let (mut rounds, mut first_stream, mut refining) = (params.iterations, 1, false);
    if let Some(prior) = prior {
        // Adding a view (see the module docs): the prior's final particles, an even cover of the
        // region holding its posterior, weighed by the fused likelihood at T = 1, are resampled
        // into the first centres; the position radius restarts at three times the prior's spread,
        // the orientation radius stays at the prior's last one.
        let poses: Vec<Pose> = prior.particles.iter().map(|p| p.pose).collect();
        if poses.is_empty() {
            return Err(EstimationError::EmptyCloud);
        }
        let us: Vec<f64> =
            poses.par_chunks(64).flat_map_iter(|c| mm.potentials_within(c, &mut Scratch::default(), 0.0)).collect();
        let k = poses.len().min(params.max_neighbourhoods);
        centres = prune(&normalised_weights(&us, 1.0), k, &mut prune_rng).into_iter().map(|i| poses[i]).collect();
        // Position: from a radius of three times the prior's spread, annealed to the end as the
        // schedule would (a basin the prior's cover left a few σ away is found again);
        // orientation: the prior's last radius, held.
        let w: Vec<f64> = prior.particles.iter().map(|p| p.weight).collect();
        let pos: Vec<Vector3<f64>> = poses.iter().map(|p| p.translation.vector).collect();
        let spread_m = crate::math::weighted_pca(&pos, &w).std[0];
        level_pos = params.position_level(3.0 * spread_m);
        level_rot = prior.iterations.last().map_or(last, |s| params.rotation_level(s.delta_rot_deg.to_radians()));
        rounds = REFINE_ITERATIONS.max(last - level_pos);
        first_stream = last + 2;
        refining = true;
    }
    // Each iteration's best draws of distinct basins: the starts of the mode search before the
    // final cover.
    let mut iteration_bests: Vec<Pose> = Vec::with_capacity(params.iterations);
    let at = |lp: usize, lr: usize| Delta { pos: params.delta(lp.min(last)).pos, rot: params.delta(lr.min(last)).rot };
    for n in 1..=rounds {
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
        // A capped potential resolves no farther than the neighbourhoods it weighs: the cap
        // grows to the iteration's position radius (see `MeasurementModel::widen_cap`).
        let mm_n = mm.widen_cap(d_prev.pos);
        let (particles, potentials) = cover_and_weigh(&mm_n, &centres, d_prev, first_stream + n - 1, tolerance);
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
        level_pos = (level_pos + 1).min(last);
        if !hold && !refining {
            level_rot = (level_rot + 1).min(last);
        }
        if ctl.cancelled() {
            return Err(EstimationError::Cancelled);
        }
        progress(n, rounds);
    }
    let final_model = model_of(points.len());
    // The modes reached by descent, for the report (`Estimate::modes`).
    let mut reached: Vec<Pose> = Vec::new();
    // Refining a prior: its particles already hold the modes its own global check kept, and the
    // fused posterior is negligible where the prior is; the cube's turns (the first 48 starts)
    // alone are checked again.
    let global_starts = if refining { params.global_starts.min(CUBE_STARTS) } else { params.global_starts };
    if global_starts > 0 && !centres.is_empty() {
        // Basins the search may never have visited (`global_starts`): the best centre turned
        // (the turns below), each descended to a mode of the final likelihood; the modes that
        // can carry weight at T = 1 join the last centres.
        let us: Vec<f64> = centres.par_iter().map(|x| final_model.potential(x, &mut Scratch::default())).collect();
        let ib = (0..us.len()).min_by(|&a, &b| us[a].total_cmp(&us[b])).unwrap_or(0);
        // The cube's turns about the object's own principal axes and centre (a one-sided
        // cloud's turned object stays behind the seen surface; an upside-down object is a half
        // turn about one of its own axes), then about the world axes through the cloud's
        // barycentre, then turns spread evenly over SO(3) about the object's centre.
        let best = centres[ib];
        let (centre_m, axes) = model_frame(model);
        let centre_w = best * nalgebra::Point3::from(centre_m);
        let bary = barycentre(&points);
        let cube = cube_rotations();
        debug_assert_eq!(2 * cube.len(), CUBE_STARTS);
        let about_centre = |g: &UnitQuaternion<f64>| {
            let r = best.rotation * axes * g * axes.inverse();
            pose(centre_w.coords - r * centre_m, r)
        };
        let starts: Vec<Pose> = cube
            .iter()
            .map(about_centre)
            .chain(cube.iter().map(|g| pose(bary + g * (best.translation.vector - bary), g * best.rotation)))
            .chain(super_fibonacci(global_starts.saturating_sub(CUBE_STARTS)).iter().map(about_centre))
            .take(global_starts)
            .collect();
        let modes = descend_all(&final_model, &starts);
        let kept: Vec<Pose> = modes.iter().filter(|m| m.1 <= us[ib] + MODE_POTENTIAL_RANGE).map(|m| m.0).collect();
        reached.extend(modes.iter().map(|m| m.0));
        centres.extend(super::refine::distinct_poses(&kept, 1e-3, 1f64.to_radians()));
        if ctl.cancelled() {
            return Err(EstimationError::Cancelled);
        }
    }
    if params.refines() {
        // Modes reached by descent from each iteration's best draws of distinct basins join the
        // last centres, so that the final cover holds every basin the search visited, weighed at
        // T = 1.
        let starts = super::refine::distinct_poses(&iteration_bests, 0.005, 5f64.to_radians());
        let modes = descend_all(&final_model, &starts);
        // Only modes that can carry weight at T = 1: within 2·ln(1000) of the best potential
        // (a likelihood ratio above 1/1000).
        let u_best = modes.iter().map(|m| m.1).fold(f64::INFINITY, f64::min);
        let kept: Vec<Pose> = modes.iter().filter(|m| m.1 <= u_best + MODE_POTENTIAL_RANGE).map(|m| m.0).collect();
        reached.extend(modes.iter().map(|m| m.0));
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
            .map(|&i| super::refine::refine_mode(&final_model, &final_poses[i], potentials[i]))
            .collect();
        if let Some(&(x, u)) = polished.iter().min_by(|a, b| a.1.total_cmp(&b.1)) {
            if u <= potentials[best] {
                final_poses[best] = x;
                potentials[best] = u;
            }
        }
    }
    // The mode on every measurement (`polish_all_points`): descents on the likelihood of the
    // whole cloud from the best particles of distinct basins of the final set and from the best
    // of the modes reached before; the best, when it improves on the heaviest particle there,
    // takes its place (with its potential on the used points).
    let mut polished_best = None;
    let evidence_idx = if params.polish_all_points {
        grouped_by_set(reduce_cloud_indices(cloud, params::EVIDENCE_POINTS), 0, input)
    } else {
        Vec::new()
    };
    let evidence_points: Vec<Vector3<f64>> = evidence_idx.iter().map(|&i| cloud[i]).collect();
    let evidence_noise: Option<Vec<PointNoise>> = noise.map(|n| evidence_idx.iter().map(|&i| n[i]).collect());
    let evidence_views: Vec<Option<Vector3<f64>>> = evidence_idx.iter().map(|&i| viewpoints[i]).collect();
    let all = params.polish_all_points.then(|| {
        MeasurementModel::new(model, &evidence_points, view, params.noise_sigma_m, params.inlier_fraction)
            .with_viewpoints(&evidence_views)
            .with_point_noise(evidence_noise.as_deref())
            .with_evidence(params.evidence())
    });
    let evidence = all.as_ref().unwrap_or(&final_model);
    let mut reached: Vec<Mode> = reached
        .par_iter()
        .map(|x| Mode { pose: *x, potential: evidence.potential(x, &mut Scratch::default()) })
        .collect();
    reached.sort_by(|a, b| a.potential.total_cmp(&b.potential));
    if let (Some(all), false) = (&all, final_poses.is_empty()) {
        let best = (0..potentials.len()).min_by(|&a, &b| potentials[a].total_cmp(&potentials[b])).unwrap_or(0);
        let mut starts: Vec<Pose> = super::refine::distinct_starts(&final_poses, &potentials, POLISH_STARTS)
            .into_iter()
            .map(|i| final_poses[i])
            .collect();
        starts.extend(reached.iter().take(POLISH_STARTS).map(|m| m.pose));
        let starts = super::refine::distinct_poses(&starts, 1e-3, 1f64.to_radians());
        let polished: Vec<Mode> =
            descend_all(all, &starts).into_iter().map(|(pose, potential)| Mode { pose, potential }).collect();
        let u_best = all.potential(&final_poses[best], &mut Scratch::default());
        if let Some(m) = polished.iter().min_by(|a, b| a.potential.total_cmp(&b.potential)) {
            if m.potential < u_best {
                final_poses[best] = m.pose;
                potentials[best] = final_model.potential(&m.pose, &mut Scratch::default());
                polished_best = Some(best);
            }
        }
        reached.extend(polished);
    }
    // The polished mode is the most likely pose (the whole cloud's evidence); else the heaviest
    // particle, the one of least potential (ties: the first).
    let most_likely = polished_best
        .unwrap_or_else(|| (0..potentials.len()).min_by(|&a, &b| potentials[a].total_cmp(&potentials[b])).unwrap_or(0));
    let mut scratch = Scratch::default();
    if let Some(x) = final_poses.get(most_likely) {
        final_model.terms(x, &mut scratch);
    }
    // The noise the residuals show (`scale_noise_to_fit`): the final weights at T = ρ², ρ the
    // fit ratio at the most likely pose, at least 1 and at most the fit test's 3.
    let noise_scale = if params.scale_noise_to_fit && !scratch.terms.is_empty() {
        let (fraction, kept) = fit_trimming(params, scratch.terms.len(), final_model.kept());
        crate::analysis::fit_check(&scratch.terms, kept, fraction, params.noise_sigma_m, 0.0, 0.0).ratio.clamp(1.0, 3.0)
    } else {
        1.0
    };
    let weights = normalised_weights(&potentials, noise_scale * noise_scale);
    let particles: Vec<Particle> = final_poses
        .into_iter()
        .zip(weights)
        .zip(potentials)
        .map(|((pose, weight), potential)| Particle { pose, weight, potential })
        .collect();
    let ml = particles[most_likely].pose;
    let (ml_evidence, outlier_weight) = evidence.potential_and_outlier_weight(&ml, &mut Scratch::default());
    reached.push(Mode { pose: ml, potential: ml_evidence });
    reached.sort_by(|a, b| a.potential.total_cmp(&b.potential));
    // The most likely pose first, then each distinct mode once (1 mm and 1° apart).
    let mut modes: Vec<Mode> = Vec::with_capacity(reached.len());
    for m in std::iter::once(*reached.iter().find(|m| m.pose == ml).unwrap_or(&reached[0])).chain(reached) {
        if modes.iter().all(|q| {
            (m.pose.translation.vector - q.pose.translation.vector).norm() > 1e-3
                || m.pose.rotation.angle_to(&q.pose.rotation) > 1f64.to_radians()
        }) {
            modes.push(m);
        }
    }
    Ok(Estimate {
        noise: match noise {
            Some(n) => NoiseModel::PerPoint { points: n.len(), schedule_sigma_m: params.noise_sigma_m[0] },
            None => NoiseModel::Common { sigma_m: params.noise_sigma_m },
        },
        modes,
        particles,
        most_likely,
        most_likely_terms: scratch.terms,
        kept_terms: final_model.kept(),
        outlier_weight,
        noise_scale,
        points_used: points,
        iterations: stats,
        wall_ms: start.elapsed().as_secs_f64() * 1e3,
    })
}

#[cfg(test)]
mod tests;
