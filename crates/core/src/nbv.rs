//! The next best view: where to look again when the verdict is "observe again".
//!
//! How it works. The grasp stage scores every kept grasp g on each pose hypothesis hⱼ (the
//! representatives of the particle set, weights wⱼ; Eq. 7): sⱼ(g) ∈ {0, 1}, and the best grasp's
//! expected success is max_g Σⱼ wⱼ·sⱼ(g). A view v is worth what it is expected to add to that
//! (the value of information of the grasp decision):
//!
//!   V(v) = Σᵢ wᵢ · sᵢ(g*ᵢ),  g*ᵢ = argmax_g Σⱼ wⱼ|ᵢ · sⱼ(g),  wⱼ|ᵢ ∝ wⱼ · exp(−½ Uⱼ(Dᵢᵛ)),
//!
//! where Dᵢᵛ is what the view would measure were hᵢ the truth, and Uⱼ its potential under hⱼ —
//! the filter's own measurement model (Eq. 4–6: the visible surface, each point's stereo
//! covariance from the moved rig's triangulation of `sensor.pixel_noise_px`, the trimming or the
//! cap). The truth hᵢ then gets the grasp the updated distribution would choose, and succeeds
//! or not on hᵢ itself. Dᵢᵛ is the noise-free prediction: the model's surface samples at hᵢ that
//! face both cameras, project into both images, lie above the table and are not hidden by the
//! object itself, `sensor.points` of them (3 to 20) spread by farthest-point order (the
//! prediction ignores `sensor.texture_min/max`). Its potential under a
//! wrong hypothesis is the expected potential difference a noisy measurement would show (the
//! noise adds the same expected term under every hypothesis), so wⱼ|ᵢ is the posterior at the
//! expected evidence — optimistic about how much one view says (it does not average over
//! the noise), used to rank views, not as a promise.
//!
//! Ties — expected successes in the same whole percentage point, e.g. when every hypothesis
//! already agrees on a grasp or none succeeds anywhere — are broken by the expected spread of the
//! updated distribution, Σᵢ wᵢ·(Σⱼ wⱼ|ᵢ·|tⱼ − tᵢ|²)^½ (m), the smaller first. The truths hᵢ
//! are the heaviest hypotheses up to `nbv.truths` (their weights renormalised); the posterior
//! runs over every hypothesis.
//!
//! Candidates: `nbv.candidates` (positions, optional look-at points), or a view sphere about the
//! distribution's mean position — `nbv.sphere_views` views on rings between
//! `nbv.min_elevation_deg` and `nbv.max_elevation_deg`, at the `[cameras]` rig's distance from
//! its look-at point — the rig moved there, looking at the mean. A candidate below the table,
//! inside the object (at the most likely pose) or looking at its own position is refused with
//! its reason; one that sees fewer
//! than `nbv.min_points` surface samples at the most likely pose is scored but not usable.

use crate::analysis::Analysis;
use crate::control::Control;
use crate::estimation::measurement::{PointNoise, Scratch};
use crate::estimation::{MeasurementModel, Particle};
use crate::grasp::ranking::Hypothesis;
use crate::grasp::GraspReport;
use crate::math::Pose;
use crate::params::{count_in_range, in_range, ParamError};
use crate::perception::StereoRig;
use crate::scene::Scene;
use nalgebra::{Point2, Point3, Vector3};
use rand::SeedableRng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// A candidate view: where the rig's midpoint goes and what it looks at.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CandidateView {
    /// The rig's midpoint (world, m).
    pub position: [f64; 3],
    /// The point it looks at (world, m); default: the distribution's mean position.
    #[serde(default)]
    pub look_at: Option<[f64; 3]>,
}

/// `[nbv]`: how candidate views are made and scored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NbvParams {
    /// Candidate views; when empty, a view sphere about the distribution's mean.
    pub candidates: Vec<CandidateView>,
    /// Views on the sphere (spread over rings of elevation).
    pub sphere_views: usize,
    /// Lowest elevation of the sphere's views above the horizontal (degrees).
    pub min_elevation_deg: f64,
    /// Highest elevation of the sphere's views (degrees).
    pub max_elevation_deg: f64,
    /// The sphere's radius (m); default: the `[cameras]` rig's distance from its look-at point.
    pub sphere_radius_m: Option<f64>,
    /// Fewest surface samples a usable view sees of the object at the most likely pose.
    pub min_points: usize,
    /// Most hypotheses taken as the truth (the heaviest), each predicted from every view.
    pub truths: usize,
}

impl Default for NbvParams {
    fn default() -> Self {
        Self {
            candidates: Vec::new(),
            sphere_views: 48,
            min_elevation_deg: 10.0,
            max_elevation_deg: 80.0,
            sphere_radius_m: None,
            min_points: 20,
            truths: 40,
        }
    }
}

impl NbvParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        count_in_range("nbv.sphere_views", self.sphere_views, 1, 10_000)?;
        in_range("nbv.min_elevation_deg", self.min_elevation_deg, -89.0, 89.0)?;
        in_range("nbv.max_elevation_deg", self.max_elevation_deg, self.min_elevation_deg, 89.0)?;
        if let Some(r) = self.sphere_radius_m {
            crate::params::in_range_open_low("nbv.sphere_radius_m", r, 0.0, 100.0)?;
        }
        count_in_range("nbv.min_points", self.min_points, 1, 100_000)?;
        count_in_range("nbv.truths", self.truths, 1, 10_000)?;
        for (k, c) in self.candidates.iter().enumerate() {
            let ok = c.position.iter().chain(c.look_at.iter().flatten()).all(|x| x.is_finite());
            if !ok {
                return Err(ParamError::new(
                    format!("nbv.candidates[{k}]"),
                    format!("{c:?}"),
                    "finite coordinates (m)",
                ));
            }
        }
        Ok(())
    }
}

/// One scored candidate.
#[derive(Debug, Clone, Serialize)]
pub struct ScoredView {
    /// The rig's midpoint and the point it looks at (world, m).
    pub position: [f64; 3],
    pub look_at: [f64; 3],
    /// Expected success of the best grasp after this view (V above), in [0, 1].
    pub expected_success: f64,
    /// `expected_success` minus today's best grasp's success on the same truths.
    pub gain: f64,
    /// Expected position spread of the updated distribution (m; the tie-break).
    pub expected_spread_m: f64,
    /// Surface samples the view sees at the most likely pose.
    pub visible_points: usize,
    /// Whether it sees at least `nbv.min_points` of them.
    pub usable: bool,
}

/// A candidate refused before scoring, and why.
#[derive(Debug, Clone, Serialize)]
pub struct RefusedView {
    pub position: [f64; 3],
    pub reason: String,
}

/// The scored views, best first.
#[derive(Debug, Clone, Serialize)]
pub struct NbvReport {
    /// The best grasp's expected success over today's distribution (its Eq. 7 score).
    pub current_success: f64,
    /// Hypotheses the posterior runs over, and those taken as the truth.
    pub hypotheses: usize,
    pub truths: usize,
    /// Usable views first, then by expected success (higher first, in whole points), then by
    /// expected spread (smaller first).
    pub views: Vec<ScoredView>,
    /// Index into `views` of the best usable view.
    pub best: Option<usize>,
    pub refused: Vec<RefusedView>,
    pub wall_ms: f64,
}

/// The model's surface samples (model frame, with normals) a view's prediction picks from.
const SURFACE_SAMPLES: usize = 600;

/// Most measurements predicted per view and hypothesis.
const PREDICTED_POINTS: usize = 20;

/// The candidates of `params` about `centre` (world), each with its look-at point.
pub fn candidate_views(scene: &Scene, params: &NbvParams, centre: &Vector3<f64>) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    if !params.candidates.is_empty() {
        return params
            .candidates
            .iter()
            .map(|c| (Vector3::from(c.position), c.look_at.map(Vector3::from).unwrap_or(*centre)))
            .collect();
    }
    let cams = &scene.file.cameras;
    let radius =
        params.sphere_radius_m.unwrap_or_else(|| (Vector3::from(cams.position) - Vector3::from(cams.look_at)).norm());
    let rings = ((params.sphere_views as f64 / 8.0).sqrt().round() as usize).clamp(1, params.sphere_views);
    let per_ring = params.sphere_views.div_ceil(rings);
    let mut out = Vec::with_capacity(params.sphere_views);
    for r in 0..rings {
        let el = if rings == 1 {
            (params.min_elevation_deg + params.max_elevation_deg) / 2.0
        } else {
            params.min_elevation_deg
                + (params.max_elevation_deg - params.min_elevation_deg) * r as f64 / (rings - 1) as f64
        }
        .to_radians();
        for a in 0..per_ring {
            if out.len() == params.sphere_views {
                break;
            }
            // Rings staggered by half a step so that views do not line up across elevations.
            let az = std::f64::consts::TAU * (a as f64 + 0.5 * (r % 2) as f64) / per_ring as f64;
            let d = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
            out.push((centre + d * radius, *centre));
        }
    }
    out
}

/// What a view would measure of the object at `pose`: the surface samples that face both
/// cameras, project into both images, lie above the table and are not hidden by the object,
/// in farthest-point order (at most `n`), with each one's stereo covariance (`None` without
/// pixel noise), and how many samples are visible (counted in full only when `count`; else a
/// lower bound, the occlusion test stopping once `n` are found).
fn predict(
    scene: &Scene,
    samples: &[crate::geometry::SurfacePoint],
    rig: &StereoRig,
    pose: &Pose,
    n: usize,
    count: bool,
) -> (Vec<Vector3<f64>>, Vec<nalgebra::Matrix3<f64>>, usize) {
    let model = &scene.model;
    let cams = [rig.left, rig.right];
    let table = scene.table_top();
    let inv = pose.inverse();
    let local_cams: Vec<Vector3<f64>> = cams.iter().map(|c| (inv * Point3::from(c.centre())).coords).collect();
    // The cheap tests first (table, facing, both images), then the ray casts of the occlusion
    // test in farthest-point order until `n` visible samples are found.
    // (world point, model-frame point, left and right pixels) of each candidate sample.
    type Seen = (Vector3<f64>, Vector3<f64>, Point2<f64>, Point2<f64>);
    let mut facing: Vec<Seen> = Vec::new();
    for sp in samples {
        let p = (pose * Point3::from(sp.point)).coords;
        if table.is_some_and(|z| p.z <= z + 1e-4) {
            continue;
        }
        if !local_cams.iter().all(|c| sp.normal.dot(&(c - sp.point)) > 0.0) {
            continue;
        }
        let (Some(pl), Some(pr)) = (cams[0].project(&p), cams[1].project(&p)) else { continue };
        facing.push((p, sp.point, pl, pr));
    }
    let pts: Vec<Vector3<f64>> = facing.iter().map(|f| f.0).collect();
    // Farthest-point order over the first 4n candidates (enough unless most are hidden), then the
    // others in sample order.
    let spread = crate::math::farthest_point_order(&pts, 0, (4 * n).min(pts.len()), |_| true);
    let mut taken = vec![false; pts.len()];
    spread.iter().for_each(|&i| taken[i] = true);
    let order = spread.into_iter().chain((0..pts.len()).filter(|&i| !taken[i]));
    let hidden = |local: &Vector3<f64>| {
        !model.shape.is_convex()
            && local_cams.iter().any(|o| {
                let d = local - o;
                let len = d.norm();
                model.shape.ray_cast(o, &(d / len), len * (1.0 - 1e-6) - 1e-7).is_some()
            })
    };
    let sigma_px = scene.file.sensor.pixel_noise_px;
    let (mut out, mut cov, mut visible) = (Vec::new(), Vec::new(), 0);
    for i in order {
        if out.len() >= n && !count {
            break;
        }
        let (p, local, pl, pr) = &facing[i];
        if hidden(local) {
            continue;
        }
        visible += 1;
        if out.len() < n {
            out.push(*p);
            cov.push(if sigma_px > 0.0 {
                rig.triangulation_covariance(pl, pr, sigma_px)
            } else {
                nalgebra::Matrix3::zeros()
            });
        }
    }
    (out, cov, visible)
}

/// Scores the candidate views of `params` for the distribution `particles` (analysed as
/// `analysis`) and the grasps `grasp` ranked over it (see the module docs).
pub fn score_views(
    scene: &Scene,
    particles: &[Particle],
    analysis: &Analysis,
    grasp: &GraspReport,
    params: &NbvParams,
) -> Result<NbvReport, ParamError> {
    let r = score_views_with(scene, particles, analysis, grasp, params, &Control::default())?;
    Ok(r.expect("a control nobody holds is never cancelled"))
}

/// [`score_views`] under a [`Control`]: the fraction of the candidate views scored goes to its
/// progress, and a cancellation, checked before each view, gives `Ok(None)`.
pub fn score_views_with(
    scene: &Scene,
    particles: &[Particle],
    analysis: &Analysis,
    grasp: &GraspReport,
    params: &NbvParams,
    ctl: &Control,
) -> Result<Option<NbvReport>, ParamError> {
    let start = std::time::Instant::now();
    params.validate()?;
    let (hyps, _) = scene.file.grasp.hypotheses(particles);
    if hyps.is_empty() {
        return Err(ParamError::new("nbv", "an empty distribution", "a distribution with particles"));
    }
    // Success of each kept grasp on each hypothesis (the grasp stage's outcomes).
    let kept: Vec<&Vec<bool>> = grasp
        .candidates
        .iter()
        .filter(|c| c.status.is_ok() && c.outcomes.len() == hyps.len())
        .map(|c| &c.outcomes)
        .collect();
    let value = |w: &[f64]| -> (f64, Option<usize>) {
        let mut best = (0.0, None);
        for (k, o) in kept.iter().enumerate() {
            let v: f64 = o.iter().zip(w).filter(|(s, _)| **s).map(|(_, w)| w).sum();
            if v > best.0 + 1e-12 {
                best = (v, Some(k));
            }
        }
        best
    };
    let weights: Vec<f64> = hyps.iter().map(|h| h.weight).collect();
    let (current, today) = value(&weights);
    // The heaviest hypotheses are the truths (merging may have reordered the weights).
    let mut truths: Vec<usize> = (0..hyps.len()).collect();
    truths.sort_by(|&a, &b| weights[b].total_cmp(&weights[a]).then(a.cmp(&b)));
    truths.truncate(params.truths);
    let heaviest = truths[0];
    let truth_weight: f64 = truths.iter().map(|&i| weights[i]).sum::<f64>().max(1e-300);
    // Today's best grasp on the same truths: the baseline of each view's gain.
    let today_on_truths: f64 =
        truths.iter().map(|&i| weights[i] * today.map_or(0.0, |k| kept[k][i] as u8 as f64)).sum::<f64>() / truth_weight;
    let centre = analysis.mean.translation.vector;
    let most_likely = hyps[heaviest].pose;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(crate::math::derive_seed(
        scene.file.seed,
        crate::math::stage_seed::NBV,
        0,
    ));
    let samples: Vec<crate::geometry::SurfacePoint> =
        (0..SURFACE_SAMPLES).map(|_| scene.model.shape.sample_surface(&mut rng)).collect();
    // The view's predicted measurements: as many as the sensor gives, at most the search's
    // PREDICTED_POINTS (spread by farthest-point order, they carry most of what more would say).
    let n = scene.file.sensor.points.clamp(3, PREDICTED_POINTS);
    let f = &scene.file.filter;
    let poses: Vec<Pose> = hyps.iter().map(|h| h.pose).collect();
    let mut refused = Vec::new();
    let mut rigs = Vec::new();
    for (k, (position, look)) in candidate_views(scene, params, &centre).into_iter().enumerate() {
        let field = format!("nbv.candidates[{k}]");
        let checked =
            crate::scene::check_rig_position(&field, &position, scene.table_top(), &scene.model, &most_likely)
                .and_then(|_| {
                    crate::scene::moved_rig(
                        &scene.file.cameras,
                        &field,
                        position,
                        look,
                        Vector3::from(scene.file.cameras.up),
                    )
                });
        match checked {
            Ok(rig) => rigs.push((position, look, rig)),
            Err(e) => refused
                .push(RefusedView { position: position.into(), reason: format!("{}: must be {}", e.field, e.allowed) }),
        }
    }
    // Views scored so far; counted and reported under the lock so that the reports rise.
    let done = std::sync::Mutex::new(0usize);
    let scored: Option<Vec<ScoredView>> = rigs
        .par_iter()
        .map(|(position, look, rig)| {
            if ctl.cancelled() {
                return None;
            }
            let mut scratch = Scratch::default();
            let (mut success, mut spread, mut visible) = (0.0, 0.0, 0);
            for &i in &truths {
                let (pts, cov, seen) = predict(scene, &samples, rig, &poses[i], n, i == heaviest);
                if i == heaviest {
                    visible = seen;
                }
                let wi = weights[i] / truth_weight;
                if pts.len() < 3 {
                    // Nothing seen: the distribution stays as it is.
                    success += wi * today.map_or(0.0, |k| kept[k][i] as u8 as f64);
                    spread += wi * spread_about(&hyps, &weights, i);
                    continue;
                }
                let noise: Option<Vec<PointNoise>> = (scene.file.sensor.pixel_noise_px > 0.0
                    && f.noise_model == crate::estimation::scaling_series::NoiseChoice::Sensor)
                    .then(|| cov.iter().map(|c| PointNoise::new(*c)).collect());
                let mm = MeasurementModel::new(
                    &scene.model,
                    &pts,
                    Some(rig.viewpoint()),
                    f.noise_sigma_m,
                    f.inlier_fraction,
                )
                .with_cap(f.outlier_cap_sigma)
                .with_point_noise(noise.as_deref());
                let u = mm.potentials_within(&poses, &mut scratch, 0.0);
                let umin = u.iter().copied().fold(f64::INFINITY, f64::min);
                let mut post: Vec<f64> = weights.iter().zip(&u).map(|(w, u)| w * (-(u - umin) / 2.0).exp()).collect();
                let s: f64 = post.iter().sum::<f64>().max(1e-300);
                post.iter_mut().for_each(|p| *p /= s);
                success += wi * value(&post).1.map_or(0.0, |k| kept[k][i] as u8 as f64);
                spread += wi * spread_about(&hyps, &post, i);
            }
            if let Ok(mut k) = done.lock() {
                *k += 1;
                ctl.progress(*k as f64 / rigs.len() as f64, &format!("view {k} of {}", rigs.len()));
            }
            Some(ScoredView {
                position: (*position).into(),
                look_at: (*look).into(),
                expected_success: success,
                gain: success - today_on_truths,
                expected_spread_m: spread,
                visible_points: visible,
                usable: visible >= params.min_points,
            })
        })
        .collect();
    let Some(mut views) = scored.filter(|_| !ctl.cancelled()) else { return Ok(None) };
    // Expected successes in the same whole percentage point are a tie (the prediction is not
    // that precise), which the expected spread breaks.
    let points = |v: &ScoredView| (v.expected_success * 100.0).floor() as i64;
    views.sort_by(|a, b| {
        b.usable
            .cmp(&a.usable)
            .then(points(b).cmp(&points(a)))
            .then(a.expected_spread_m.total_cmp(&b.expected_spread_m))
    });
    let best = views.first().filter(|v| v.usable).map(|_| 0);
    Ok(Some(NbvReport {
        current_success: current,
        hypotheses: hyps.len(),
        truths: truths.len(),
        views,
        best,
        refused,
        wall_ms: start.elapsed().as_secs_f64() * 1e3,
    }))
}

/// (Σⱼ wⱼ·|tⱼ − tᵢ|²)^½: the spread of the distribution `w` about hypothesis `i` (m).
fn spread_about(hyps: &[Hypothesis], w: &[f64], i: usize) -> f64 {
    let ti = hyps[i].pose.translation.vector;
    hyps.iter().zip(w).map(|(h, w)| w * (h.pose.translation.vector - ti).norm_squared()).sum::<f64>().sqrt()
}
