//! The headless pipeline: sensor (or cloud file) → Scaling Series → analysis → ICP baseline →
//! grasp ranking → reach planning, run stage by stage through the stage graph ([`graph`]), and the
//! report objects that `posegrasp run` and `posegrasp estimate` write, built from the artifacts.
//!
//! Each stage is a pure function of its inputs, its parameters and the scene seed; stage seeds are
//! derived from the scene seed so that changing one stage's parameters does not reshuffle another's
//! random draws.

pub mod graph;
pub mod images;
pub mod plots;

pub use graph::{section, CloudArtifact, Rebuild, RunState, Section, Stage, ViewRound, SECTIONS};

use crate::analysis::{analyse, pose_error, Analysis, AnalysisParams, Cluster, Verdict};
use crate::estimation::icp::barycentre_guess;
use crate::estimation::sets::SetSummary;
use crate::estimation::{
    icp, Estimate, EstimationError, IcpParams, IcpResult, IcpVariant, IterationStats, MeasurementSet,
    ScalingSeriesParams, SensorNoise,
};
use crate::geometry::{mesh_io::FileError, ObjectModel};
use crate::math::{derive_seed, Pose};
use crate::params::ParamError;
use crate::perception::stereo_sim::{simulate_stereo_cloud, SensorError};
use crate::report::{ms_since, serialize_pose, PoseJson};
use crate::scene::Scene;
use nalgebra::{Matrix3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

pub use crate::math::stage_seed;

/// Why a pipeline run failed.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    #[error("sensor")]
    Sensor(#[from] SensorError),
    #[error("point cloud")]
    Cloud(#[from] FileError),
    #[error("sensor")]
    Images(#[source] images::ImageError),
    #[error("estimation")]
    Estimation(#[from] EstimationError),
    /// A measurement set the filter cannot read (e.g. a covariance that is not positive definite).
    #[error("{set}")]
    Set {
        set: String,
        #[source]
        error: EstimationError,
    },
    /// A parameter of `stage` out of its range.
    #[error("{stage}")]
    Param {
        stage: Stage,
        #[source]
        source: ParamError,
    },
    #[error("{path}")]
    Write { path: String, source: std::io::Error },
    #[error("{0}: cancelled")]
    Cancelled(Stage),
    #[error("{stage}: its input {input} is not computed")]
    MissingInput { stage: Stage, input: Stage },
}

impl PipelineError {
    /// An estimation error of `stage`, a cancellation as [`PipelineError::Cancelled`].
    pub fn from_estimation(e: EstimationError, stage: Stage) -> Self {
        match e {
            EstimationError::Cancelled => PipelineError::Cancelled(stage),
            other => PipelineError::Estimation(other),
        }
    }

    /// A parameter error of `stage`.
    pub fn param(stage: Stage) -> impl Fn(ParamError) -> Self {
        move |source| PipelineError::Param { stage, source }
    }

    /// A stage failure of `stage` (a parameter, or a cancellation).
    pub fn from_failure(e: crate::control::StageFailure, stage: Stage) -> Self {
        match e {
            crate::control::StageFailure::Param(source) => PipelineError::Param { stage, source },
            crate::control::StageFailure::Cancelled => PipelineError::Cancelled(stage),
        }
    }

    /// Whether the run stopped because it was cancelled.
    pub fn is_cancelled(&self) -> bool {
        matches!(self, PipelineError::Cancelled(_))
    }
}

/// A particle as reported.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct ParticleJson {
    pub pose: PoseJson,
    pub weight: f64,
}

/// Position principal axes as reported.
#[derive(Debug, Clone, Serialize)]
pub struct PositionAxesJson {
    /// Unit axes (world), largest spread first.
    pub axes: [[f64; 3]; 3],
    /// Standard deviation along each (m).
    pub std_m: [f64; 3],
}

/// Orientation principal axes as reported.
#[derive(Debug, Clone, Serialize)]
pub struct OrientationAxesJson {
    /// Unit rotation axes (world, tangent space at the mean), largest spread first.
    pub axes: [[f64; 3]; 3],
    /// Standard deviation of the rotation angle about each (degrees).
    pub std_deg: [f64; 3],
    /// Whether the axis is a continuous symmetry axis of the object (left out of the verdict).
    pub symmetry_axis: [bool; 3],
}

/// Both PCAs.
#[derive(Debug, Clone, Serialize)]
pub struct PrincipalAxesJson {
    pub position: PositionAxesJson,
    pub orientation: OrientationAxesJson,
}

/// The estimation object: top level of `estimate`'s file, `estimation` in `report.json`.
#[derive(Debug, Clone, Serialize)]
pub struct EstimationReport {
    /// The measurement noise the filter used.
    pub noise: crate::estimation::scaling_series::NoiseModel,
    /// The share of false matches the evidence likelihood estimates at the most likely pose
    /// (`filter.evidence_mixture`; at most `filter.max_outlier_weight`); null with another
    /// evidence likelihood.
    pub outlier_weight: Option<f64>,
    /// The factor ρ ≥ 1 by which the residuals at the most likely pose exceed the noise model,
    /// the final weights taken at T = ρ² (`filter.scale_noise_to_fit`; 1 without it).
    pub noise_scale: f64,
    pub most_likely: PoseJson,
    pub mean: PoseJson,
    pub particles: Vec<ParticleJson>,
    pub clusters: Vec<Cluster>,
    /// Index into `clusters` of the main group's representative.
    pub main_cluster: usize,
    pub principal_axes: PrincipalAxesJson,
    pub verdict: Verdict,
    /// Filter + analysis wall time (ms).
    pub wall_ms: f64,
    pub filter_wall_ms: f64,
    pub analysis_wall_ms: f64,
    /// Measurements used by the filter (after reduction), world frame.
    pub points_used: Vec<[f64; 3]>,
    /// Viewpoint of the visibility constraint, if on.
    pub viewpoint: Option<[f64; 3]>,
    pub seed: u64,
    pub filter_params: ScalingSeriesParams,
    pub analysis_params: AnalysisParams,
    pub iterations: Vec<IterationStats>,
    /// The measurement sets estimated from (`estimate`; `run` lists them under `sensor.sets`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub sets: Vec<SetSummary>,
}

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Runs stages 3–4 (filter and analysis) on a cloud.
pub fn estimate_and_analyse(
    cloud: &[Vector3<f64>],
    model: &ObjectModel,
    viewpoint: Option<Vector3<f64>>,
    filter: &ScalingSeriesParams,
    analysis: &AnalysisParams,
    seed: u64,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<(Estimate, Analysis), PipelineError> {
    estimate_and_analyse_with_noise(cloud, None, model, viewpoint, filter, analysis, seed, progress)
}

/// [`estimate_and_analyse`] with each point's own noise covariance (world frame, m²).
#[allow(clippy::too_many_arguments)]
pub fn estimate_and_analyse_with_noise(
    cloud: &[Vector3<f64>],
    covariance: Option<&[nalgebra::Matrix3<f64>]>,
    model: &ObjectModel,
    viewpoint: Option<Vector3<f64>>,
    filter: &ScalingSeriesParams,
    analysis: &AnalysisParams,
    seed: u64,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<(Estimate, Analysis), PipelineError> {
    analysis.validate().map_err(PipelineError::param(Stage::Analysis))?;
    let est = crate::estimation::scaling_series::scaling_series_with_noise(
        cloud,
        covariance,
        model,
        viewpoint,
        filter,
        derive_seed(seed, stage_seed::FILTER, 0),
        progress,
    )?;
    let an = analyse_estimate(&est, cloud, model, filter, analysis).map_err(PipelineError::param(Stage::Analysis))?;
    Ok((est, an))
}

/// Runs stages 3–4 (filter and analysis) on several measurement sets weighed together (each
/// point with its own set's noise and viewpoint); a set's bad data names its source.
pub fn estimate_and_analyse_sets(
    sets: &[MeasurementSet],
    model: &ObjectModel,
    filter: &ScalingSeriesParams,
    analysis: &AnalysisParams,
    seed: u64,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Estimate, Analysis), PipelineError> {
    analysis.validate().map_err(PipelineError::param(Stage::Analysis))?;
    let seed = derive_seed(seed, stage_seed::FILTER, 0);
    let ctl = crate::control::Control::default();
    let est = crate::estimation::scaling_series::scaling_series_sets(sets, model, filter, seed, progress, &ctl)
        .map_err(|e| graph::set_error(e, sets, Stage::Estimation))?;
    let cloud: Vec<Vector3<f64>> = sets.iter().flat_map(|s| s.points.iter().copied()).collect();
    let an = analyse_estimate(&est, &cloud, model, filter, analysis).map_err(PipelineError::param(Stage::Analysis))?;
    Ok((est, an))
}

/// Stage 4: the analysis of an estimate (§3.3) with the fit test of the verdict on its cloud.
pub fn analyse_estimate(
    est: &Estimate,
    cloud: &[Vector3<f64>],
    model: &ObjectModel,
    filter: &ScalingSeriesParams,
    analysis: &AnalysisParams,
) -> Result<Analysis, ParamError> {
    let mut an = analyse(&est.particles, &model.symmetry, analysis)?;
    let (fraction, kept) =
        crate::estimation::scaling_series::fit_trimming(filter, est.most_likely_terms.len(), est.kept_terms);
    let fit = crate::analysis::fit_check(
        &est.most_likely_terms,
        kept,
        fraction,
        filter.noise_sigma_m,
        crate::estimation::scaling_series::cloud_radius(cloud),
        model.shape.extent_radius(),
    );
    crate::analysis::apply_fit(&mut an.verdict, fit, analysis);
    if let Some((first, rest)) = est.modes.split_first() {
        let others: Vec<(Pose, f64)> = rest.iter().map(|m| (m.pose, m.potential)).collect();
        crate::analysis::apply_competing_modes(
            &mut an.verdict,
            &first.pose,
            first.potential,
            &others,
            &model.symmetry,
            analysis,
        );
    }
    Ok(an)
}

/// Builds the estimation report object.
pub fn estimation_report(
    est: &Estimate,
    an: &Analysis,
    viewpoint: Option<Vector3<f64>>,
    filter: &ScalingSeriesParams,
    analysis: &AnalysisParams,
    seed: u64,
) -> EstimationReport {
    let pa = &an.principal_axes;
    EstimationReport {
        noise: est.noise.clone(),
        outlier_weight: est.outlier_weight,
        noise_scale: est.noise_scale,
        most_likely: PoseJson::from(&est.particles[est.most_likely].pose),
        mean: PoseJson::from(&an.mean),
        particles: est
            .particles
            .iter()
            .map(|p| ParticleJson { pose: PoseJson::from(&p.pose), weight: p.weight })
            .collect(),
        clusters: an.clusters.clone(),
        main_cluster: an.main_cluster,
        principal_axes: PrincipalAxesJson {
            position: PositionAxesJson { axes: pa.position.axes.map(|a| v3(&a)), std_m: pa.position.std },
            orientation: OrientationAxesJson {
                axes: pa.orientation.axes.map(|a| v3(&a)),
                std_deg: pa.orientation_std_deg,
                symmetry_axis: pa.orientation_is_symmetry_axis,
            },
        },
        verdict: an.verdict.clone(),
        wall_ms: est.wall_ms + an.wall_ms,
        filter_wall_ms: est.wall_ms,
        analysis_wall_ms: an.wall_ms,
        points_used: est.points_used.iter().map(v3).collect(),
        viewpoint: viewpoint.filter(|_| filter.visibility).map(|v| v3(&v)),
        seed,
        filter_params: filter.clone(),
        analysis_params: analysis.clone(),
        iterations: est.iterations.clone(),
        sets: Vec::new(),
    }
}

/// Stage 2 output as reported.
#[derive(Debug, Clone, Serialize)]
pub struct SensorReport {
    /// `"simulated_stereo"` or the cloud file.
    pub source: String,
    pub points: Vec<[f64; 3]>,
    pub outlier: Vec<bool>,
    /// RMS distance of the measurements to the true surface points behind them (m), simulated only.
    pub rms_error_m: Option<f64>,
    pub wall_ms: f64,
    /// `source = "images"`: the segmentation and matching counts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub perception: Option<images::PerceptionReport>,
    /// The measurement sets the cloud is made of (view 0, then each further view), each with
    /// its noise model and viewpoint; `points` and `outlier` list every set's points in order.
    pub sets: Vec<SetSummary>,
    /// Further views left out (e.g. one that sees nothing of the object), and why.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

impl SensorReport {
    /// Lists one more measurement set: its points, their outlier flags and its summary.
    pub fn push_set(&mut self, set: &MeasurementSet, outlier: Vec<bool>) {
        self.points.extend(set.points.iter().map(v3));
        self.outlier.extend(outlier);
        self.sets.push(set.summary());
    }

    /// The measured points as vectors.
    pub fn cloud(&self) -> Vec<Vector3<f64>> {
        self.points.iter().map(|p| Vector3::from(*p)).collect()
    }
}

/// One ICP variant as reported, with its error against the truth.
#[derive(Debug, Clone, Serialize)]
pub struct IcpReport {
    #[serde(flatten)]
    pub result: IcpResult,
    pub position_error_m: f64,
    pub rotation_error_deg: f64,
}

/// The errors of the estimates against the true pose (modulo the object's symmetries).
#[derive(Debug, Clone, Serialize)]
pub struct Evaluation {
    pub mean_position_error_m: f64,
    pub mean_rotation_error_deg: f64,
    pub most_likely_position_error_m: f64,
    pub most_likely_rotation_error_deg: f64,
    /// Distance from the truth to the nearest particle (position m, rotation degrees, modulo
    /// symmetry, nearest by the sum of position/1 cm and rotation/10°).
    pub nearest_particle_position_m: f64,
    pub nearest_particle_rotation_deg: f64,
}

/// Everything `posegrasp run` writes to `report.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RunReport {
    pub scene: String,
    pub scene_file: Option<String>,
    pub seed: u64,
    pub object: String,
    #[serde(serialize_with = "serialize_pose")]
    pub true_pose: Pose,
    pub parameters: crate::scene::SceneFile,
    pub sensor: SensorReport,
    pub estimation: EstimationReport,
    pub icp: Vec<IcpReport>,
    pub evaluation: Evaluation,
    /// Stage 5: candidates, scores (Eq. 7), the best one.
    pub grasp: crate::grasp::GraspReport,
    /// Stage 6: the reach to the best grasp (T-RRT on Eq. 10) and the RRT-Connect baseline;
    /// `null` when planning is disabled.
    pub planning: Option<crate::planning::PlanningReport>,
    /// The grasp reached for (the planned one, else the best-scored) closed on the true pose: the
    /// palm's pose, the hand's joints open and at contact, the contacts — to replay it in another
    /// simulator. `null` when there is none.
    pub chosen_grasp: Option<crate::grasp::GraspReplay>,
    pub wall_ms: f64,
}

/// Errors of `est` against the truth.
pub fn evaluate(est: &Estimate, an: &Analysis, truth: &Pose, model: &ObjectModel) -> Evaluation {
    let sym = &model.symmetry;
    let (mp, mr) = pose_error(&an.mean, truth, sym);
    let (lp, lr) = pose_error(&est.particles[est.most_likely].pose, truth, sym);
    let (np, nr) = est
        .particles
        .iter()
        .map(|p| pose_error(&p.pose, truth, sym))
        .min_by(|a, b| (a.0 / 0.01 + a.1.to_degrees() / 10.0).total_cmp(&(b.0 / 0.01 + b.1.to_degrees() / 10.0)))
        .unwrap_or((f64::INFINITY, f64::INFINITY));
    Evaluation {
        mean_position_error_m: mp,
        mean_rotation_error_deg: mr.to_degrees(),
        most_likely_position_error_m: lp,
        most_likely_rotation_error_deg: lr.to_degrees(),
        nearest_particle_position_m: np,
        nearest_particle_rotation_deg: nr.to_degrees(),
    }
}

/// Runs ICP (both variants) from the paper's initial guess.
pub fn run_icp(
    cloud: &[Vector3<f64>],
    model: &ObjectModel,
    params: &IcpParams,
    truth: &Pose,
) -> Result<Vec<IcpReport>, PipelineError> {
    let init = barycentre_guess(cloud);
    [IcpVariant::PointToPoint, IcpVariant::PointToPlane]
        .into_iter()
        .map(|v| {
            let result = icp(cloud, model, &init, v, params)?;
            let (e, r) = pose_error(&result.pose, truth, &model.symmetry);
            Ok(IcpReport { result, position_error_m: e, rotation_error_deg: r.to_degrees() })
        })
        .collect()
}

/// Acquires the scene's cloud: from its file, or from the simulated stereo sensor (a scene with
/// `source = "images"` needs [`acquire_cloud_with`] and, for rendered captures, a renderer).
pub fn acquire_cloud(scene: &Scene) -> Result<SensorReport, PipelineError> {
    acquire_cloud_with(scene, None).map(|(r, _, _)| r)
}

/// Acquires the scene's measurement sets: view 0 ([`acquire_first_view`]) and each further
/// view of `[[views]]` ([`acquire_view`]), returned with their report (every set's points in
/// order) and view 0's perceived images. A further view that sees nothing of the object is left
/// out with a warning in the report; the others are used.
pub fn acquire_cloud_with(
    scene: &Scene,
    captures: Option<&images::Captures>,
) -> Result<(SensorReport, Vec<MeasurementSet>, Option<images::ImageCloud>), PipelineError> {
    let t = Instant::now();
    let (mut report, first, images) = acquire_first_view(scene, captures)?;
    let mut sets = vec![first];
    for (k, view) in scene.views.iter().enumerate() {
        match acquire_view(scene, k + 1, view) {
            Ok((set, outlier)) => {
                report.push_set(&set, outlier);
                sets.push(set);
            }
            Err(PipelineError::Sensor(e)) => report.warnings.push(format!("views[{k}] is left out: {e}")),
            Err(e) => return Err(e),
        }
    }
    report.wall_ms = ms_since(t);
    Ok((report, sets, images))
}

/// The measurement set of further view `index` (≥ 1) of the scene, with its outlier flags: the
/// scene's rig moved (simulated as view 0 is, from its own random stream) or a recorded cloud.
pub fn acquire_view(
    scene: &Scene,
    index: usize,
    view: &crate::scene::SceneView,
) -> Result<(MeasurementSet, Vec<bool>), PipelineError> {
    match view {
        crate::scene::SceneView::Simulated { rig } => simulate_view(scene, rig, index),
        crate::scene::SceneView::Cloud { path, viewpoint, scale, sigma_m } => {
            let set = MeasurementSet::from_cloud_file(path, *scale, *sigma_m, *viewpoint)?;
            let n = set.points.len();
            Ok((set, vec![false; n]))
        }
    }
}

/// The scene's simulated stereo sensor seen through `rig` (the object at its true pose), from
/// the random stream of view `index` (view 0 is the scene's `[cameras]`): a measurement set with
/// the rig's triangulation of `sensor.pixel_noise_px`, and the outlier flags.
pub fn simulate_view(
    scene: &Scene,
    rig: &crate::perception::StereoRig,
    index: usize,
) -> Result<(MeasurementSet, Vec<bool>), PipelineError> {
    let sensor = &scene.file.sensor;
    let mut rng = ChaCha8Rng::seed_from_u64(derive_seed(scene.file.seed, stage_seed::SENSOR, index as u64));
    let sim = simulate_stereo_cloud(&scene.model, &scene.true_pose, rig, scene.table_top(), sensor, &mut rng)?;
    let view = Some(rig.viewpoint());
    let source = format!("simulated_stereo_view_{index}");
    let set = if sensor.pixel_noise_px > 0.0 {
        let cov = sim.covariances(rig, sensor.pixel_noise_px);
        let noise = SensorNoise::Stereo { pixel_noise_px: sensor.pixel_noise_px };
        MeasurementSet::with_covariance(source, sim.points, cov, noise, view)
    } else {
        MeasurementSet::common(source, sim.points, view)
    };
    Ok((set, sim.outlier))
}

/// Acquires the scene's first view (`[cameras]` and `[sensor]`) as a measurement set — from its
/// file (with the covariances a PLY carries), from the simulated stereo sensor or from a stereo
/// pair of images (recorded, or rendered by `captures`), the stereo points with the rig's
/// triangulation of `sensor.pixel_noise_px` — returned with its report and the perceived images.
pub fn acquire_first_view(
    scene: &Scene,
    captures: Option<&images::Captures>,
) -> Result<(SensorReport, MeasurementSet, Option<images::ImageCloud>), PipelineError> {
    let t = Instant::now();
    let view = Some(scene.rig.viewpoint());
    let sensor = &scene.file.sensor;
    let stereo = SensorNoise::Stereo { pixel_noise_px: sensor.pixel_noise_px };
    let with_stereo_noise = |source: String, points: Vec<Vector3<f64>>, cov: Vec<Matrix3<f64>>| {
        if sensor.pixel_noise_px > 0.0 {
            MeasurementSet::with_covariance(source, points, cov, stereo.clone(), view)
        } else {
            MeasurementSet::common(source, points, view)
        }
    };
    if let Some(path) = &scene.cloud_path {
        let set = MeasurementSet::from_cloud_file(path, sensor.cloud_scale, None, view)?;
        let report = SensorReport {
            source: set.source.clone(),
            outlier: vec![false; set.points.len()],
            points: set.points.iter().map(v3).collect(),
            rms_error_m: None,
            wall_ms: ms_since(t),
            perception: None,
            sets: vec![set.summary()],
            warnings: Vec::new(),
        };
        return Ok((report, set, None));
    }
    if sensor.source == crate::perception::stereo_sim::SensorSource::Images {
        let ic = images::perceive_scene(scene, captures)?;
        let points = ic.perceived.cloud.points();
        // Rendered captures have a truth: distances to the true surface, false matches beyond 1 cm.
        let rendered = ic.rendered();
        let dist: Vec<f64> = if rendered { images::surface_distances(scene, &points) } else { vec![] };
        let outlier: Vec<bool> =
            if rendered { dist.iter().map(|d| *d > 0.01).collect() } else { vec![false; points.len()] };
        let rms = rms(dist.iter().filter(|d| **d <= 0.01).map(|d| d * d));
        let source = if rendered { "rendered_stereo_images".to_string() } else { ic.source.clone() };
        let set = with_stereo_noise(source.clone(), points, ic.covariances(sensor.pixel_noise_px));
        let report = SensorReport {
            source,
            points: set.points.iter().map(v3).collect(),
            perception: Some(ic.report(rendered.then(|| outlier.iter().filter(|o| **o).count()))),
            outlier,
            rms_error_m: rms,
            wall_ms: ms_since(t),
            sets: vec![set.summary()],
            warnings: Vec::new(),
        };
        return Ok((report, set, Some(ic)));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(derive_seed(scene.file.seed, stage_seed::SENSOR, 0));
    let sim = simulate_stereo_cloud(&scene.model, &scene.true_pose, &scene.rig, scene.table_top(), sensor, &mut rng)?;
    let rms = rms(sim
        .points
        .iter()
        .zip(&sim.true_points)
        .zip(&sim.outlier)
        .filter(|(_, o)| !**o)
        .map(|((p, q), _)| (p - q).norm_squared()));
    let cov = sim.covariances(&scene.rig, sensor.pixel_noise_px);
    let set = with_stereo_noise("simulated_stereo".into(), sim.points, cov);
    let report = SensorReport {
        source: "simulated_stereo".into(),
        points: set.points.iter().map(v3).collect(),
        outlier: sim.outlier,
        rms_error_m: rms,
        wall_ms: ms_since(t),
        perception: None,
        sets: vec![set.summary()],
        warnings: Vec::new(),
    };
    Ok((report, set, None))
}

/// The root of the mean of squared distances; `None` for none.
fn rms(squares: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = squares.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| (sum / n as f64).sqrt())
}

/// Runs every stage on a scene through the stage graph ([`RunState::run_all`]); `ctl` carries
/// progress and cancellation.
pub fn run_scene(
    scene: &Scene,
    ctl: &crate::control::Control,
) -> Result<(RunReport, Estimate, Analysis), PipelineError> {
    let state = run_scene_state(scene, ctl, None)?;
    let report = state.report().ok_or(PipelineError::MissingInput { stage: Stage::Planning, input: Stage::Grasp })?;
    let (Some(est), Some(an)) = (&state.estimate, &state.analysis) else {
        return Err(PipelineError::MissingInput { stage: Stage::Analysis, input: Stage::Estimation });
    };
    Ok((report, (**est).clone(), (**an).clone()))
}

/// Runs every stage on a scene and returns the state; `captures` renders the scene's stereo pair
/// for `[sensor] source = "images"` without recorded files.
pub fn run_scene_state(
    scene: &Scene,
    ctl: &crate::control::Control,
    captures: Option<images::Captures>,
) -> Result<RunState, PipelineError> {
    let mut state = RunState::new(scene.clone());
    state.captures = captures;
    state.run_all(ctl)?;
    Ok(state)
}

/// Plans the reach to the best grasp, when planning is enabled (a report saying why when there is
/// no grasp to reach).
pub fn plan_best(
    scene: &Scene,
    est: &Estimate,
    grasp: &crate::grasp::GraspReport,
) -> Result<Option<crate::planning::PlanningReport>, PipelineError> {
    plan_best_ctl(scene, est, grasp, &crate::control::Control::default())
}

/// [`plan_best`] under a [`crate::control::Control`].
pub fn plan_best_ctl(
    scene: &Scene,
    est: &Estimate,
    grasp: &crate::grasp::GraspReport,
    ctl: &crate::control::Control,
) -> Result<Option<crate::planning::PlanningReport>, PipelineError> {
    let f = &scene.file;
    if !f.planning.enabled {
        return Ok(None);
    }
    let field = crate::planning::CostField::new(&scene.grasp_setup, &scene.model, &est.particles, &f.planning.cost)
        .map_err(PipelineError::param(Stage::Planning))?;
    let seed = derive_seed(f.seed, stage_seed::PLANNING, 0);
    crate::planning::plan_ranked_ctl(&field, grasp, &f.planning, seed, ctl)
        .map(Some)
        .map_err(|e| PipelineError::from_failure(e, Stage::Planning))
}

/// Writes the particles as CSV: index, pose, weight, potential, cluster, main-group flag.
pub fn write_particles_csv(path: &Path, est: &Estimate, an: &Analysis) -> Result<(), PipelineError> {
    use std::fmt::Write;
    let mut cluster_of = vec![0usize; est.particles.len()];
    for (c, cl) in an.clusters.iter().enumerate() {
        for &i in &cl.members {
            cluster_of[i] = c;
        }
    }
    let mut s = String::from("index,x,y,z,qw,qx,qy,qz,weight,potential,cluster,main_group\n");
    for (i, p) in est.particles.iter().enumerate() {
        let t = p.pose.translation.vector;
        let q = p.pose.rotation;
        let main = an.clusters[cluster_of[i]].merged_into == an.main_cluster;
        let _ = writeln!(
            s,
            "{i},{},{},{},{},{},{},{},{:e},{},{},{}",
            t.x, t.y, t.z, q.w, q.i, q.j, q.k, p.weight, p.potential, cluster_of[i], main as u8
        );
    }
    std::fs::write(path, s).map_err(|source| PipelineError::Write { path: path.display().to_string(), source })
}

/// Writes a JSON value pretty-printed.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), PipelineError> {
    let text = serde_json::to_string_pretty(value).expect("reports serialise");
    std::fs::write(path, text).map_err(|source| PipelineError::Write { path: path.display().to_string(), source })
}
