//! The held-out set: pose-estimation cases that no default is tuned on, with their ground truth,
//! and the measures of how the filter does on them (`posegrasp heldout`).
//!
//! A case is fixed by (set seed, case index): its own ChaCha stream draws
//! - an **object**: a generated mug, bottle, blob or prism ([`shapes`]: random proportions, origin
//!   off the centre), or a published mesh — the procedurally generated objects that PyPI
//!   `pybullet` 3.2.7 ships in `pybullet_data/random_urdfs/` (16 of them, copied unmodified into
//!   `tests/data/heldout/`, at their URDFs' scale 0.015 times 0.7–1.4) or a Franka Panda collision
//!   mesh (`tests/data/published/franka_panda/`) — each under its licence beside it;
//!   the *tuning* set ([`Set::Tuning`]) draws from the same generators with another seed and
//!   from other published meshes (`tests/data/tuning/`);
//! - a **cloud**: `depth` (points drawn on the surface that faces a camera 0.4–0.9 m away and is
//!   not hidden by the object, noise isotropic with σ 0.3–5 mm or along the viewing ray growing
//!   with z² as a depth camera's, 20–2,000 points), `stereo` (the simulated stereo sensor: a rig
//!   with a 6–12 cm baseline 0.4–0.8 m away, 0.3–1 px of pixel noise triangulated, 20–400
//!   points) or `tactile` (30–60 points on every side a finger can reach, 1–3 mm, no viewpoint);
//! - **false matches**: 0, 5, 10 or 20 % of the points (tactile: 0 or 5 %) replaced by points
//!   drawn uniformly in a cube about the object;
//! - the **true pose**: resting on a table (z = 0, a random turn about the vertical; the resting
//!   face unseen) or any orientation in free space.
//!
//! **The reference model** (fixed: the same before and after any change to the filter) is the
//! generator's own: a measured point dᵢ is a point of the visible surface (the triangles facing
//! the sensor, Eq. 4, no occlusion test; every triangle for touch) plus noise of covariance Cᵢ,
//! or a false match with probability ε spread uniformly over the outlier cube of volume V:
//! log L(X) = Σᵢ log[(1 − ε)·exp(−mᵢ²/2)/(√(2π)·sᵢ·A) + ε/V], with mᵢ² the smallest Mahalanobis
//! distance² (dᵢ − y)ᵀCᵢ⁻¹(dᵢ − y) over the visible surface at X (by brute force over its
//! triangles, in the frame whitened by Cᵢ), sᵢ² = nᵀCᵢn the noise variance along the normal n
//! where it is reached, and A the area (half the model's for one view). This is the density of a
//! surface point drawn uniformly and moved by the noise, to first order in the noise over the
//! surface's curvature. A **search miss** is a case where log L(truth) − log L(most likely) > 3:
//! the truth explains the cloud e³ ≈ 20 times better than what the filter reported.
//!
//! Errors are measured modulo the object's declared symmetry (the bottle's axis).

pub mod shapes;

use crate::analysis::{pose_error, AnalysisParams, Decision};
use crate::estimation::measurement::{PointNoise, Scratch};
use crate::estimation::{MeasurementModel, ScalingSeriesParams};
use crate::geometry::{ObjectModel, Shape, Symmetry, TriMesh};
use crate::math::{derive_seed, pose, sample_rotation_in_ball, sample_unit_vector, Pose};
use crate::perception::{Intrinsics, StereoRig};
use nalgebra::{Matrix3, Point2, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Cases in the whole held-out set (`posegrasp heldout` without `--cases`).
pub const SET_SIZE: usize = 320;
/// The held-out set's seed.
pub const SET_SEED: u64 = 20261222;
/// The tuning set's seed.
pub const TUNING_SEED: u64 = 1;
/// A search miss: the truth's reference log-likelihood exceeds the estimate's by more than this.
pub const MISS_MARGIN: f64 = 3.0;

/// How a case's cloud was measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CloudKind {
    Depth,
    Stereo,
    Tactile,
}

impl CloudKind {
    pub fn as_str(self) -> &'static str {
        match self {
            CloudKind::Depth => "depth",
            CloudKind::Stereo => "stereo",
            CloudKind::Tactile => "tactile",
        }
    }
}

/// One held-out case and its ground truth.
#[derive(Debug, Clone)]
pub struct Case {
    pub index: usize,
    /// The object's name (`generated mug`, `random_urdfs/042`, `panda link3`, …).
    pub object: String,
    pub kind: CloudKind,
    pub model: ObjectModel,
    pub truth: Pose,
    /// The measured points (world frame, m).
    pub cloud: Vec<Vector3<f64>>,
    /// The sensor position (none for tactile clouds).
    pub viewpoint: Option<Vector3<f64>>,
    /// Each point's noise covariance (world frame, m²): the reference model's Cᵢ.
    pub covariance: Vec<Matrix3<f64>>,
    /// The surface point (world) each measurement was drawn at before the noise; `None` for the
    /// false matches.
    pub true_points: Vec<Option<Vector3<f64>>>,
    /// The share ε of false matches and the volume V (m³) they are spread over.
    pub outlier_rate: f64,
    pub outlier_volume_m3: f64,
    /// The noise the sensor's maker would quote: √(mean trace(Cᵢ)/3) (m).
    pub noise_sigma_m: f64,
    /// Whether the object rests on a table.
    pub resting: bool,
}

/// Where the published meshes of the sets live (relative to the crate root).
pub fn data_dir() -> PathBuf {
    Path::new(crate::ROOT).join("tests/data")
}

/// Which set of cases: the held-out set, on which nothing is tuned, or the tuning set (the same
/// generators with another seed, and other published meshes: the issue's own mug, duck and
/// bunny from `pybullet_data`), on which defaults may be chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Set {
    Heldout,
    Tuning,
}

impl Set {
    /// The set's seed: fixed, so that the set is the same for everyone.
    pub fn seed(self) -> u64 {
        match self {
            Set::Heldout => SET_SEED,
            Set::Tuning => TUNING_SEED,
        }
    }

    /// The published meshes: (name, file, scale).
    fn published_meshes(self) -> Vec<(String, PathBuf, f64)> {
        let d = data_dir();
        let mut out = Vec::new();
        match self {
            Set::Heldout => {
                for i in [
                    "000", "013", "027", "042", "058", "071", "085", "099", "145", "160", "175", "190", "301", "404",
                    "505", "909",
                ] {
                    out.push((
                        format!("random_urdfs/{i}"),
                        d.join(format!("heldout/pybullet_random_urdfs/{i}.obj")),
                        0.015,
                    ));
                }
                for l in ["hand", "link0", "link1", "link2", "link3", "link4", "link5", "link6", "link7"] {
                    out.push((
                        format!("panda {l}"),
                        d.join(format!("published/franka_panda/meshes/collision/{l}.obj")),
                        1.0,
                    ));
                }
            }
            Set::Tuning => {
                out.push(("pybullet mug".into(), d.join("tuning/mug.obj"), 1.0));
                out.push(("pybullet duck".into(), d.join("tuning/duck.obj"), 0.08));
                out.push(("pybullet bunny".into(), d.join("tuning/bunny.obj"), 0.07));
            }
        }
        out
    }
}

/// Why the set cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum HeldoutError {
    #[error("{path}: {message}")]
    Mesh { path: String, message: String },
}

/// Draws the object of a case.
fn object<R: Rng + ?Sized>(set: Set, rng: &mut R) -> Result<(String, ObjectModel), HeldoutError> {
    if rng.random::<f64>() < 0.5 {
        let (name, m) = match rng.random_range(0..4) {
            0 => ("generated mug", shapes::mug(rng)),
            1 => ("generated bottle", shapes::bottle(rng)),
            2 => ("generated blob", shapes::blob(rng)),
            _ => ("generated prism", shapes::prism(rng)),
        };
        let mut model = ObjectModel::new(Shape::Mesh(Arc::new(m)));
        if name == "generated bottle" {
            model.symmetry = Symmetry::custom(&[], Some(Vector3::z()));
        }
        return Ok((name.to_string(), model));
    }
    let list = set.published_meshes();
    let (name, path, scale) = &list[rng.random_range(0..list.len())];
    let factor = if name.starts_with("panda") { 1.0 } else { rng.random_range(0.7..1.4) };
    let mesh = crate::geometry::mesh_io::load_mesh(path, scale * factor)
        .map_err(|e| HeldoutError::Mesh { path: path.display().to_string(), message: crate::report::chain(&e) })?;
    Ok((name.clone(), ObjectModel::new(Shape::Mesh(Arc::new(mesh)))))
}

/// A value drawn log-uniformly in [lo, hi].
fn log_uniform<R: Rng + ?Sized>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    (rng.random_range(lo.ln()..hi.ln())).exp()
}

/// The true pose: resting on the table z = 0 (a turn about the vertical) or free.
fn true_pose<R: Rng + ?Sized>(rng: &mut R, mesh: &TriMesh, resting: bool) -> Pose {
    let rotation = if resting {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rng.random_range(0.0..std::f64::consts::TAU))
    } else {
        sample_rotation_in_ball(rng, std::f64::consts::PI)
    };
    let xy = Vector3::new(rng.random_range(-0.05..0.05), rng.random_range(-0.05..0.05), 0.0);
    let (lo, hi) = mesh.bounds();
    let centre = (lo + hi) / 2.0;
    if resting {
        let low = mesh.vertices.iter().map(|v| (rotation * v).z).fold(f64::INFINITY, f64::min);
        let c = rotation * centre;
        pose(xy - Vector3::new(c.x, c.y, low), rotation)
    } else {
        pose(xy + Vector3::new(0.0, 0.0, 0.15) - rotation * centre, rotation)
    }
}

/// A viewpoint `distance` from `target`, above the table when `resting` (elevation 15–75°).
fn viewpoint_around<R: Rng + ?Sized>(rng: &mut R, target: &Vector3<f64>, distance: f64, resting: bool) -> Vector3<f64> {
    let dir = if resting {
        let (az, el) = (rng.random_range(0.0..std::f64::consts::TAU), rng.random_range(15f64..75.0).to_radians());
        Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin())
    } else {
        sample_unit_vector(rng)
    };
    target + dir * distance
}

/// Whether model-frame surface point `p` (normal `n`) is seen from model-frame `eye`: facing it
/// and not hidden by the object.
fn seen(model: &ObjectModel, p: &Vector3<f64>, n: &Vector3<f64>, eye: &Vector3<f64>) -> bool {
    let d = p - eye;
    let len = d.norm();
    n.dot(&d) < 0.0 && model.shape.ray_cast(eye, &(d / len), len * (1.0 - 1e-6) - 1e-7).is_none()
}

/// Whether a finger could touch model-frame surface point `p` (normal `n`): one of eight random
/// directions into the half space `n` points to leaves the object without meeting it — not a face
/// inside the solid (published meshes are often unions of overlapping parts) nor one closed in.
fn reachable<R: Rng + ?Sized>(model: &ObjectModel, p: &Vector3<f64>, n: &Vector3<f64>, rng: &mut R) -> bool {
    (0..8).any(|_| {
        let mut d = sample_unit_vector(rng);
        if d.dot(n) < 0.0 {
            d = -d;
        }
        model.shape.ray_cast(&(p + n * 1e-6), &d, 10.0).is_none()
    })
}

/// Makes case `index` of `set`.
pub fn case(set: Set, index: usize) -> Result<Case, HeldoutError> {
    let mut rng = ChaCha8Rng::seed_from_u64(derive_seed(set.seed(), index as u64, 0x4845_4c44));
    let (object, model) = object(set, &mut rng)?;
    let Shape::Mesh(mesh) = &model.shape else { unreachable!("the set's objects are meshes") };
    let mesh = mesh.clone();
    let u: f64 = rng.random();
    let kind = if u < 0.4 {
        CloudKind::Depth
    } else if u < 0.75 {
        CloudKind::Stereo
    } else {
        CloudKind::Tactile
    };
    let resting = kind != CloudKind::Tactile && rng.random::<bool>();
    let truth = true_pose(&mut rng, &mesh, resting);
    let outlier_rate = match kind {
        CloudKind::Tactile => [0.0, 0.05][rng.random_range(0..2)],
        _ => [0.0, 0.05, 0.1, 0.2][rng.random_range(0..4)],
    };
    let (lo, hi) = mesh.bounds();
    let centre_world = truth * nalgebra::Point3::from((lo + hi) / 2.0);
    let spread = 0.5 * (hi - lo).max() + 0.03;
    let n = match kind {
        CloudKind::Depth => log_uniform(&mut rng, 20.0, 2000.0).round() as usize,
        CloudKind::Stereo => log_uniform(&mut rng, 20.0, 400.0).round() as usize,
        CloudKind::Tactile => rng.random_range(30..=60),
    };
    let n_out = (n as f64 * outlier_rate).round() as usize;
    let mut cloud = Vec::with_capacity(n);
    let mut covariance = Vec::with_capacity(n);
    let mut true_points = Vec::with_capacity(n);
    let viewpoint;
    let on_table = |p: &Vector3<f64>| !resting || p.z > 1e-3;
    match kind {
        CloudKind::Depth | CloudKind::Tactile => {
            let eye = (kind == CloudKind::Depth).then(|| {
                let distance = rng.random_range(0.4..0.9);
                viewpoint_around(&mut rng, &centre_world.coords, distance, resting)
            });
            viewpoint = eye;
            let eye_model = eye.map(|e| truth.inverse_transform_point(&nalgebra::Point3::from(e)).coords);
            let (sigma, along_ray) = match kind {
                CloudKind::Depth => (log_uniform(&mut rng, 3e-4, 5e-3), rng.random::<bool>()),
                _ => (rng.random_range(1e-3..3e-3), false),
            };
            let mut tries = 0;
            while cloud.len() < n - n_out && tries < 200_000 {
                tries += 1;
                let sp = mesh.sample_surface(&mut rng);
                let visible = match &eye_model {
                    Some(e) => seen(&model, &sp.point, &sp.normal, e),
                    None => reachable(&model, &sp.point, &sp.normal, &mut rng),
                };
                if !visible {
                    continue;
                }
                let p = (truth * nalgebra::Point3::from(sp.point)).coords;
                if !on_table(&p) {
                    continue;
                }
                let c = match (eye, along_ray) {
                    // A depth camera's error: along the ray, σ(z) = σ₀·(z / 0.5 m)², a third
                    // of it across.
                    (Some(e), true) => {
                        let v = (p - e).normalize();
                        let z = (p - e).norm();
                        let s_ray = sigma * (z / 0.5).powi(2);
                        let s_lat = s_ray / 3.0;
                        Matrix3::identity() * s_lat * s_lat + v * v.transpose() * (s_ray * s_ray - s_lat * s_lat)
                    }
                    _ => Matrix3::identity() * sigma * sigma,
                };
                let noise = gaussian(&mut rng, &c);
                cloud.push(p + noise);
                covariance.push(c);
                true_points.push(Some(p));
            }
        }
        CloudKind::Stereo => {
            let k = Intrinsics { width: 640, height: 480, fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5 };
            let distance = rng.random_range(0.4..0.8);
            let eye = viewpoint_around(&mut rng, &centre_world.coords, distance, resting);
            let up = if (eye - centre_world.coords).normalize().z.abs() > 0.95 { Vector3::x() } else { Vector3::z() };
            let rig = StereoRig::looking_at(k, eye, centre_world.coords, up, rng.random_range(0.06..0.12))
                .expect("a rig looking at the object");
            let px = rng.random_range(0.3..1.0);
            let sensor = crate::perception::SensorParams {
                points: n - n_out,
                pixel_noise_px: px,
                facing_exponent: 2.0,
                ..Default::default()
            };
            viewpoint = Some(rig.viewpoint());
            if let Ok(sim) = crate::perception::simulate_stereo_cloud(
                &model,
                &truth,
                &rig,
                resting.then_some(0.0),
                &sensor,
                &mut rng,
            ) {
                for ((p, t), (l, r)) in sim.points.iter().zip(&sim.true_points).zip(&sim.pixels) {
                    cloud.push(*p);
                    true_points.push(Some(*t));
                    covariance.push(rig.triangulation_covariance(
                        &Point2::new(l[0], l[1]),
                        &Point2::new(r[0], r[1]),
                        px,
                    ));
                }
            }
        }
    }
    // False matches, uniform in the cube of half side `spread` about the object's centre.
    let c = centre_world.coords;
    let typical = covariance.first().copied().unwrap_or_else(|| Matrix3::identity() * 1e-6);
    for _ in 0..n_out {
        let o = c + Vector3::new(
            rng.random_range(-spread..spread),
            rng.random_range(-spread..spread),
            rng.random_range(-spread..spread),
        );
        cloud.push(o);
        covariance.push(typical);
        true_points.push(None);
    }
    let noise_sigma_m =
        (covariance.iter().map(|c| c.trace() / 3.0).sum::<f64>() / covariance.len().max(1) as f64).sqrt();
    Ok(Case {
        index,
        object,
        kind,
        model,
        truth,
        cloud,
        viewpoint,
        covariance,
        true_points,
        outlier_rate,
        outlier_volume_m3: (2.0 * spread).powi(3),
        noise_sigma_m,
        resting,
    })
}

/// A draw of N(0, C).
fn gaussian<R: Rng + ?Sized>(rng: &mut R, c: &Matrix3<f64>) -> Vector3<f64> {
    let l = c.cholesky().map(|ch| ch.l()).unwrap_or_else(|| Matrix3::from_diagonal(&c.diagonal().map(f64::sqrt)));
    let z = Vector3::from_fn(|_, _| rand_distr::Distribution::sample(&rand_distr::StandardNormal, rng));
    l * z
}

/// The reference log-likelihood of pose `x` for the case's cloud (see the module docs).
pub fn reference_log_likelihood(case: &Case, x: &Pose) -> f64 {
    let area = case.model.shape.area() * if case.viewpoint.is_some() { 0.5 } else { 1.0 };
    let eps = case.outlier_rate;
    let log_out = if eps > 0.0 { (eps / case.outlier_volume_m3).ln() } else { f64::NEG_INFINITY };
    reference_terms(case, x)
        .into_iter()
        .map(|(m2, s)| {
            let log_in = (1.0 - eps).ln() - 0.5 * m2 - s.ln() - 0.5 * std::f64::consts::TAU.ln() - area.ln();
            crate::math::ln_add_exp(log_in, log_out)
        })
        .sum()
}

/// Each measurement's (mᵢ², sᵢ) at pose `x`: its smallest Mahalanobis distance² to the visible
/// surface and the noise's standard deviation (m) along the normal where it is reached.
pub fn reference_terms(case: &Case, x: &Pose) -> Vec<(f64, f64)> {
    let Shape::Mesh(mesh) = &case.model.shape else { unreachable!("the set's objects are meshes") };
    let view = case.viewpoint.map(|v| x.inverse_transform_point(&nalgebra::Point3::from(v)).coords);
    // Eq. 4's visible surface: the triangles facing the sensor (all without one).
    let facing: Vec<usize> = (0..mesh.triangles.len()).filter(|&t| view.is_none_or(|v| mesh.faces(t, &v))).collect();
    let facing = if facing.is_empty() { (0..mesh.triangles.len()).collect() } else { facing };
    let r = x.rotation.to_rotation_matrix().into_inner();
    case.cloud
        .iter()
        .zip(&case.covariance)
        .map(|(d, c)| {
            let dl = x.inverse_transform_point(&nalgebra::Point3::from(*d)).coords;
            let cl = r.transpose() * c * r;
            let (m2, normal) = mahalanobis_to_surface(mesh, &facing, &dl, &cl);
            (m2, (normal.transpose() * cl * normal)[0].sqrt())
        })
        .collect()
}

/// The smallest Mahalanobis distance² (d − y)ᵀC⁻¹(d − y) from `d` to a point y of the
/// `triangles` of `mesh` (model frame), and the normal of the triangle where it is reached:
/// the Euclidean closest point in the frame whitened by C^{-1/2}.
fn mahalanobis_to_surface(
    mesh: &TriMesh,
    triangles: &[usize],
    d: &Vector3<f64>,
    c: &Matrix3<f64>,
) -> (f64, Vector3<f64>) {
    let w = match c.cholesky() {
        Some(ch) => ch.l().try_inverse().unwrap_or_else(Matrix3::identity),
        None => Matrix3::identity() / c.trace().max(1e-30).sqrt(),
    };
    let wd = w * d;
    let mut best = (f64::INFINITY, Vector3::z());
    for &t in triangles {
        let [a, b, cc] = mesh.corners(t).map(|p| w * p);
        let y = crate::geometry::mesh::closest_on_triangle(&wd, &a, &b, &cc);
        let m2 = (wd - y).norm_squared();
        if m2 < best.0 {
            best = (m2, mesh.normals[t]);
        }
    }
    best
}

/// What the filter did on one case.
#[derive(Debug, Clone, Serialize)]
pub struct CaseResult {
    pub index: usize,
    pub object: String,
    pub kind: CloudKind,
    pub points: usize,
    pub outlier_rate: f64,
    pub noise_sigma_m: f64,
    pub resting: bool,
    /// Position (m) and rotation (degrees) error of the most likely pose, modulo the symmetry.
    pub error_m: f64,
    pub error_deg: f64,
    /// The same for the main group's mean pose.
    pub mean_error_m: f64,
    pub mean_error_deg: f64,
    /// Reference log-likelihood of the truth and of the most likely pose.
    pub ll_truth: f64,
    pub ll_estimate: f64,
    /// ll_truth − ll_estimate > [`MISS_MARGIN`].
    pub search_miss: bool,
    pub decision: Decision,
    /// `grasp` on a most likely pose more than 1 cm or 10° from the truth.
    pub confident_wrong: bool,
    /// The fit test's ratio at the most likely pose.
    pub fit_ratio: f64,
    /// The best competing mode's potential gap, and its distance (m) and angle (degrees) from
    /// the truth (NaN when none was listed).
    pub competing_gap: f64,
    pub competing_error_m: f64,
    pub competing_error_deg: f64,
    /// The filter's own potential at the truth minus at the most likely pose, on the likelihood
    /// it chose that pose on (the evidence with `polish_all_points`, else the search's own; the
    /// whole cloud): negative when the search missed the filter's own best fit, positive when
    /// the filter's likelihood prefers a pose the reference model does not.
    pub own_potential_gap: f64,
    /// The verdict's spreads: the largest position standard deviation (m) and the first and
    /// second orientation ones (degrees), and the estimated share of false matches.
    pub position_std_m: f64,
    pub rotation_std_1_deg: f64,
    pub rotation_std_2_deg: f64,
    pub outlier_weight: f64,
    pub wall_ms: f64,
    /// Why the filter could not run, if it could not.
    pub error: Option<String>,
}

/// How the filter is told the noise in a held-out run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoiseTold {
    /// The parameters as given (the default σ whatever the sensor).
    AsGiven,
    /// `filter.noise_sigma_m` set to each case's quoted σ.
    CaseSigma,
    /// Each point's own covariance, as the sensor gives it.
    PerPoint,
}

/// Runs the filter and the analysis on `case` and measures the result against its truth.
pub fn evaluate(
    case: &Case,
    filter: &ScalingSeriesParams,
    analysis: &AnalysisParams,
    told: NoiseTold,
    seed: u64,
) -> CaseResult {
    let mut filter = filter.clone();
    filter.visibility = case.viewpoint.is_some();
    if told != NoiseTold::AsGiven {
        filter.noise_sigma_m = [case.noise_sigma_m; 3];
    }
    let covariance = (told == NoiseTold::PerPoint).then_some(case.covariance.as_slice());
    let ll_truth = reference_log_likelihood(case, &case.truth);
    let mut r = CaseResult {
        index: case.index,
        object: case.object.clone(),
        kind: case.kind,
        points: case.cloud.len(),
        outlier_rate: case.outlier_rate,
        noise_sigma_m: case.noise_sigma_m,
        resting: case.resting,
        error_m: f64::NAN,
        error_deg: f64::NAN,
        mean_error_m: f64::NAN,
        mean_error_deg: f64::NAN,
        ll_truth,
        ll_estimate: f64::NAN,
        search_miss: false,
        decision: Decision::NoFit,
        confident_wrong: false,
        fit_ratio: f64::NAN,
        competing_gap: f64::NAN,
        competing_error_m: f64::NAN,
        competing_error_deg: f64::NAN,
        own_potential_gap: f64::NAN,
        position_std_m: f64::NAN,
        rotation_std_1_deg: f64::NAN,
        rotation_std_2_deg: f64::NAN,
        outlier_weight: f64::NAN,
        wall_ms: 0.0,
        error: None,
    };
    let start = std::time::Instant::now();
    let out = crate::estimation::scaling_series::scaling_series_with_noise(
        &case.cloud,
        covariance,
        &case.model,
        case.viewpoint,
        &filter,
        derive_seed(seed, case.index as u64, 1),
        None,
    )
    .map_err(crate::pipeline::PipelineError::from)
    .and_then(|est| {
        let an = crate::pipeline::analyse_estimate(&est, &case.cloud, &case.model, &filter, analysis)
            .map_err(crate::pipeline::PipelineError::param(crate::pipeline::Stage::Analysis))?;
        Ok((est, an))
    });
    r.wall_ms = start.elapsed().as_secs_f64() * 1e3;
    match out {
        Err(e) => r.error = Some(crate::report::chain(&e)),
        Ok((est, an)) => {
            let ml = est.particles[est.most_likely].pose;
            let (e, a) = pose_error(&ml, &case.truth, &case.model.symmetry);
            let (me, ma) = pose_error(&an.mean, &case.truth, &case.model.symmetry);
            r.error_m = e;
            r.error_deg = a.to_degrees();
            r.mean_error_m = me;
            r.mean_error_deg = ma.to_degrees();
            r.ll_estimate = reference_log_likelihood(case, &ml);
            r.search_miss = ll_truth - r.ll_estimate > MISS_MARGIN;
            r.decision = an.verdict.decision;
            r.confident_wrong = r.decision == Decision::Grasp && (e > 0.01 || r.error_deg > 10.0);
            r.fit_ratio = an.verdict.fit.map_or(f64::NAN, |f| f.ratio);
            r.position_std_m = an.verdict.position_std_m;
            r.rotation_std_1_deg = an.verdict.rotation_std_1_deg;
            r.rotation_std_2_deg = an.verdict.rotation_std_2_deg;
            r.outlier_weight = est.outlier_weight.unwrap_or(f64::NAN);
            let noise: Option<Vec<PointNoise>> = covariance.map(|c| c.iter().map(|m| PointNoise::new(*m)).collect());
            // The likelihood the filter chose its most likely pose on: the evidence with the
            // polish on every point, else the search's own (on the whole cloud).
            let evidence = if filter.polish_all_points { filter.evidence() } else { filter.search_likelihood() };
            let own = MeasurementModel::new(
                &case.model,
                &case.cloud,
                case.viewpoint,
                filter.noise_sigma_m,
                filter.inlier_fraction,
            )
            .with_point_noise(noise.as_deref())
            .with_evidence(evidence);
            let mut scratch = Scratch::default();
            r.own_potential_gap = own.potential(&case.truth, &mut scratch) - own.potential(&ml, &mut scratch);
            if let Some(c) = an.verdict.competing_modes.first() {
                let (ce, ca) = pose_error(&c.pose, &case.truth, &case.model.symmetry);
                r.competing_gap = c.potential_gap;
                r.competing_error_m = ce;
                r.competing_error_deg = ca.to_degrees();
            }
        }
    }
    r
}

/// The measures over a run of the set (or of one kind of cloud).
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub label: String,
    pub cases: usize,
    pub search_misses: usize,
    /// Wilson 95 % interval of the miss rate.
    pub miss_rate_interval: [f64; 2],
    pub grasp: usize,
    pub observe_again: usize,
    pub no_fit: usize,
    /// `grasp` more than 1 cm or 10° off.
    pub confident_wrong: usize,
    /// Cases whose most likely pose is within 5 mm and 5° of the truth, and how many of them get
    /// `grasp`.
    pub accurate: usize,
    pub accurate_grasp: usize,
    pub median_error_mm: f64,
    pub median_error_deg: f64,
    pub median_wall_ms: f64,
    pub failed: usize,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Summarises `results`.
pub fn summarise(label: &str, results: &[&CaseResult]) -> Summary {
    let count = |f: &dyn Fn(&CaseResult) -> bool| results.iter().filter(|r| f(r)).count();
    let misses = count(&|r| r.search_miss);
    let accurate = |r: &CaseResult| r.error.is_none() && r.error_m <= 0.005 && r.error_deg <= 5.0;
    Summary {
        label: label.to_string(),
        cases: results.len(),
        search_misses: misses,
        miss_rate_interval: crate::experiment::summary::wilson(misses, results.len()),
        grasp: count(&|r| r.error.is_none() && r.decision == Decision::Grasp),
        observe_again: count(&|r| r.error.is_none() && r.decision == Decision::ObserveAgain),
        no_fit: count(&|r| r.error.is_none() && r.decision == Decision::NoFit),
        confident_wrong: count(&|r| r.confident_wrong),
        accurate: count(&accurate),
        accurate_grasp: count(&|r| accurate(r) && r.decision == Decision::Grasp),
        median_error_mm: median(results.iter().map(|r| r.error_m * 1e3).collect()),
        median_error_deg: median(results.iter().map(|r| r.error_deg).collect()),
        median_wall_ms: median(results.iter().map(|r| r.wall_ms).collect()),
        failed: count(&|r| r.error.is_some()),
    }
}

/// The summary of the whole run and of each kind of cloud.
pub fn summaries(results: &[CaseResult]) -> Vec<Summary> {
    let mut out = vec![summarise("all", &results.iter().collect::<Vec<_>>())];
    for k in [CloudKind::Depth, CloudKind::Stereo, CloudKind::Tactile] {
        let of: Vec<&CaseResult> = results.iter().filter(|r| r.kind == k).collect();
        if !of.is_empty() {
            out.push(summarise(k.as_str(), &of));
        }
    }
    out
}

/// The results as CSV (one row per case).
pub fn results_csv(results: &[CaseResult]) -> String {
    let mut s = String::from(
        "index,object,kind,points,outlier_rate,noise_sigma_m,resting,error_m,error_deg,mean_error_m,mean_error_deg,ll_truth,ll_estimate,search_miss,decision,confident_wrong,fit_ratio,competing_gap,competing_error_m,competing_error_deg,own_potential_gap,position_std_m,rotation_std_1_deg,rotation_std_2_deg,outlier_weight,wall_ms,error\n",
    );
    for r in results {
        s.push_str(&format!(
            "{},{},{},{},{},{:.3e},{},{:.5},{:.3},{:.5},{:.3},{:.3},{:.3},{},{},{},{:.3},{:.3},{:.5},{:.3},{:.3},{:.5},{:.3},{:.3},{:.4},{:.1},{}\n",
            r.index,
            r.object,
            r.kind.as_str(),
            r.points,
            r.outlier_rate,
            r.noise_sigma_m,
            r.resting,
            r.error_m,
            r.error_deg,
            r.mean_error_m,
            r.mean_error_deg,
            r.ll_truth,
            r.ll_estimate,
            r.search_miss,
            r.decision,
            r.confident_wrong,
            r.fit_ratio,
            r.competing_gap,
            r.competing_error_m,
            r.competing_error_deg,
            r.own_potential_gap,
            r.position_std_m,
            r.rotation_std_1_deg,
            r.rotation_std_2_deg,
            r.outlier_weight,
            r.wall_ms,
            r.error.as_deref().unwrap_or("").replace(',', ";"),
        ));
    }
    s
}
