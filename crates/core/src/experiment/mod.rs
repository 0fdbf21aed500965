//! Monte-Carlo grasp trials (SPEC claim 5): does the grasp chosen over the pose distribution
//! succeed more often on the object's *true* pose than a grasp chosen from one estimate?
//!
//! How it works. Trial `k` of an experiment on a scene is a pure function of the scene, the
//! [`ExperimentParams`] and `k`: its seed is `derive_seed(scene seed, EXPERIMENT, k)`, and it
//!
//! 1. draws, always in the same order (so that varying one quantity does not reshuffle the
//!    others), the true pose — the scene's, moved uniformly within ±`position_box_m` and turned
//!    about the vertical through its centre by a yaw uniform in ±`yaw_range_deg` (the object stays
//!    on the table) —, the sensor's pixel noise, point count and outlier fraction, and the two
//!    errors the paper blames its failures on: a camera extrinsic error *E* (a rigid motion about
//!    the cameras' midpoint, Gaussian translation and rotation vector) that moves the measured
//!    cloud, and a robot base error *B* (a rigid motion about the robot's root) that moves every
//!    hand pose the robot executes. Each is applied only when its `vary` entry is on;
//! 2. runs the stage graph on that scene (cloud, Scaling Series, analysis, ICP, Eq. 7 ranking,
//!    the reach to the distribution's grasp with T-RRT and RRT-Connect);
//! 3. lets each [`Strategy`] choose a grasp: the candidates are built around the strategy's pose
//!    and scored by Eq. 7 over its hypotheses — the particle set (`distribution`: the grasp the
//!    reach was planned to, the best-ranked one with a feasible straight approach), or one pose
//!    with weight 1 (the most likely particle, either ICP pose, or the truth for the `oracle`),
//!    whose binary scores are ties broken at random (a seeded stream of the trial), not by the
//!    candidates' order: the first grasp in that order that is kept and has a feasible approach
//!    ([`crate::grasp::first_single_pose_grasp`], which solves IK only until it finds one);
//! 4. **executes** it: the hand is closed at *B*·T on the object at its true pose, with the
//!    finger-closing simulation and the force-closure test (Eq. 8), giving success or the reason
//!    of the failure;
//! 5. checks both planned paths, from the start to the pre-grasp, against the true object (the
//!    smallest distance from the arm and open hand, sampled so that no robot point moves more
//!    than 2 mm between samples);
//! 6. records where the truth falls in the particle set — the weight of the particles closer to
//!    the weighted mean than the truth is (Mahalanobis distance of positions under their weighted
//!    covariance; rotation angle to the analysis mean modulo the object's symmetries) — so that
//!    the truth lies in the α credible region iff that level ≤ α;
//! 7. runs ICP alone on clouds of `icp_points` sizes drawn like the trial's (paper Fig. 11–12).
//!
//! Trials share nothing, so a slice `A..B` of `N` trials gives the same records as the whole run
//! ([`run_trials`]), whatever the thread count; [`summary`] reduces records to rates with Wilson
//! intervals, [`files`] writes and merges them, [`plots`] draws them.

pub mod files;
mod params;
pub mod plots;
pub mod summary;

pub use params::{ExperimentParams, Strategy, Vary};

use crate::analysis::{pose_error, Decision};
use crate::control::Control;
use crate::estimation::{icp, IcpVariant, Particle};
use crate::estimation::{MeasurementSet, SensorNoise};
use crate::geometry::Symmetry;
use crate::grasp::first_single_pose_grasp;
use crate::math::{derive_seed, Pose};
use crate::perception::stereo_sim::simulate_stereo_cloud;
use crate::pipeline::{CloudArtifact, RunState, Stage};
use crate::planning::reach::{check_approach, choose_in_order, ranked};
use crate::planning::{CostField, PathReport};
use crate::scene::Scene;
use nalgebra::{Matrix3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Stage seed of the trials (beside the pipeline's, see [`crate::math::stage_seed`]).
const EXPERIMENT_SEED: u64 = 9;
/// Sub-streams of a trial.
const STRATEGY_SEED: u64 = 10;
const ICP_SWEEP_SEED: u64 = 11;
/// Largest robot motion between two clearance samples of a path (m).
const CLEARANCE_STEP_M: f64 = 0.002;

/// A pose as `[x, y, z, qw, qx, qy, qz]` (m).
pub type PoseArray = [f64; 7];

fn pose_array(p: &Pose) -> PoseArray {
    let (t, q) = (p.translation.vector, p.rotation);
    [t.x, t.y, t.z, q.w, q.i, q.j, q.k]
}

/// A rigid error as `[tx, ty, tz, rx, ry, rz]` (m, rotation vector in radians).
pub type ErrorArray = [f64; 6];

/// What one strategy's grasp did on the true pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrategyOutcome {
    pub strategy: Strategy,
    /// The candidate executed (index into that strategy's candidates), if one was feasible.
    pub candidate: Option<usize>,
    /// Its Eq. 7 score over the strategy's own hypotheses (the success it predicted).
    pub predicted: f64,
    /// The approach direction of the executed grasp (world).
    pub approach: Option<[f64; 3]>,
    pub success: bool,
    /// Why it failed (the closing simulation's reason, or that no grasp was feasible).
    pub reason: Option<String>,
    /// Error of the pose the strategy planned on (for `distribution`, the mean), against the
    /// truth (m, degrees; modulo symmetry).
    pub position_error_m: f64,
    pub rotation_error_deg: f64,
    /// The executed grasp as closed on the true pose (palm pose, joints, contacts, the object
    /// before and after), to replay it in another simulator; `null` when none was feasible.
    #[serde(default)]
    pub replay: Option<crate::grasp::GraspReplay>,
    /// Views taken beyond the first (the two-view strategies: 1 when they took one).
    #[serde(default)]
    pub views: usize,
    /// Grasp attempts before the one scored (the regrasp strategies: 1 after a failed first).
    #[serde(default)]
    pub touches: usize,
    /// The verdict on the distribution the grasp was chosen over (after the extra view, for the
    /// strategies that took one); `null` for the single-pose strategies.
    #[serde(default)]
    pub decision: Option<Decision>,
}

/// A planned path checked against the true object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathOutcome {
    /// `"trrt"` or `"rrt_connect"`.
    pub planner: String,
    pub planned: bool,
    /// Smallest distance of the arm and open hand to the true object from the start to the
    /// pre-grasp (m; 0 when it touches).
    pub clearance_m: Option<f64>,
    pub touches: Option<bool>,
}

/// ICP alone on a cloud of `points` points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IcpSweepOutcome {
    pub points: usize,
    pub variant: IcpVariant,
    /// Errors against the truth (m, degrees); `None` when no cloud or no ICP result came.
    pub position_error_m: Option<f64>,
    pub rotation_error_deg: Option<f64>,
    pub failed: bool,
}

/// Everything recorded about one trial (the summary is computed from these alone).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    pub index: usize,
    pub seed: u64,
    pub true_pose: PoseArray,
    pub points: usize,
    pub pixel_noise_px: f64,
    pub outlier_fraction: f64,
    pub camera_error: ErrorArray,
    pub base_error: ErrorArray,
    /// Why the pipeline stopped (then no strategy ran), e.g. too few visible points.
    pub error: Option<String>,
    /// The verdict's decision (written `grasp`, `observe_again`, `no_fit`).
    pub decision: Option<Decision>,
    pub position_std_m: Option<f64>,
    pub rotation_std_2_deg: Option<f64>,
    /// Credible level of the truth in the particle set (position, orientation): the truth is in
    /// the α credible region iff the level ≤ α.
    pub credible_position: Option<f64>,
    pub credible_orientation: Option<f64>,
    pub strategies: Vec<StrategyOutcome>,
    pub paths: Vec<PathOutcome>,
    pub icp_sweep: Vec<IcpSweepOutcome>,
}

/// A rigid motion about `centre`: rotation vector `r`, then translation `t`.
fn rigid_about(centre: &Vector3<f64>, e: &ErrorArray) -> Pose {
    let rot = UnitQuaternion::from_scaled_axis(Vector3::new(e[3], e[4], e[5]));
    let t = centre + Vector3::new(e[0], e[1], e[2]) - rot * centre;
    Pose::from_parts(Translation3::from(t), rot)
}

fn draw_error(rng: &mut ChaCha8Rng, sigma: [f64; 2]) -> ErrorArray {
    let n = Normal::new(0.0, 1.0).expect("unit normal");
    let mut e = [0.0; 6];
    for (k, v) in e.iter_mut().enumerate() {
        let s = if k < 3 { sigma[0] } else { sigma[1].to_radians() };
        *v = s * n.sample(rng);
    }
    e
}

/// The trial's scene and its calibration errors, drawn from its seed.
struct Draw {
    scene: Scene,
    camera_error: ErrorArray,
    base_error: ErrorArray,
}

fn draw_trial(base: &Scene, params: &ExperimentParams, seed: u64) -> Draw {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut u = |lo: f64, hi: f64| if hi > lo { rng.random_range(lo..=hi) } else { lo };
    let b = params.position_box_m;
    let shift = Vector3::new(u(-b[0], b[0]), u(-b[1], b[1]), u(-b[2], b[2]));
    let yaw = u(-params.yaw_range_deg, params.yaw_range_deg).to_radians();
    let noise = u(params.pixel_noise_px[0], params.pixel_noise_px[1]);
    let outliers = u(params.outlier_fraction[0], params.outlier_fraction[1]);
    let points = params.points[rng.random_range(0..params.points.len())];
    let camera = draw_error(&mut rng, params.camera_error);
    let robot = draw_error(&mut rng, params.base_error);

    let mut scene = base.clone();
    scene.file.seed = seed;
    if params.varies(Vary::Pose) {
        let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * base.true_pose.rotation;
        scene.true_pose = Pose::from_parts(Translation3::from(base.true_pose.translation.vector + shift), rot);
        let t = scene.true_pose.translation.vector;
        let (r, p, y) = rot.euler_angles();
        scene.file.object.position = [t.x, t.y, t.z];
        scene.file.object.rotation_rpy_deg = [r.to_degrees(), p.to_degrees(), y.to_degrees()];
    }
    if params.varies(Vary::Noise) {
        scene.file.sensor.pixel_noise_px = noise;
    }
    if params.varies(Vary::Outliers) {
        scene.file.sensor.outlier_fraction = outliers;
    }
    if params.varies(Vary::Points) {
        scene.file.sensor.points = points;
    }
    scene.file.planning.enabled = params.planning;
    let calibrated = params.varies(Vary::Calibration);
    Draw {
        scene,
        camera_error: if calibrated { camera } else { [0.0; 6] },
        base_error: if calibrated { robot } else { [0.0; 6] },
    }
}

/// The seed of trial `index` of an experiment on a scene of seed `scene_seed`.
pub fn trial_seed(scene_seed: u64, index: usize) -> u64 {
    derive_seed(scene_seed, EXPERIMENT_SEED, index as u64)
}

/// Runs trial `index` (see the module docs); a pipeline failure is recorded, not returned.
pub fn run_trial(
    base: &Scene,
    params: &ExperimentParams,
    index: usize,
    captures: Option<&crate::pipeline::images::Captures>,
) -> TrialRecord {
    let seed = trial_seed(base.file.seed, index);
    let d = draw_trial(base, params, seed);
    let scene = &d.scene;
    let mut record = TrialRecord {
        index,
        seed,
        true_pose: pose_array(&scene.true_pose),
        points: scene.file.sensor.points,
        pixel_noise_px: scene.file.sensor.pixel_noise_px,
        outlier_fraction: scene.file.sensor.outlier_fraction,
        camera_error: d.camera_error,
        base_error: d.base_error,
        error: None,
        decision: None,
        position_std_m: None,
        rotation_std_2_deg: None,
        credible_position: None,
        credible_orientation: None,
        strategies: vec![],
        paths: vec![],
        icp_sweep: vec![],
    };
    let camera = rigid_about(&scene.rig.viewpoint(), &d.camera_error);
    let base_err = rigid_about(&scene.grasp_setup.base.translation.vector, &d.base_error);
    record.icp_sweep = icp_sweep(scene, params, &camera, seed);
    // The filter is told the scene's pixel noise, not the trial's (`--vary noise`).
    let told = base.file.sensor.pixel_noise_px;
    if let Err(e) =
        trial_pipeline(scene, &camera, &base_err, told, seed, captures, params.views, params.touch, &mut record)
    {
        record.error = Some(e);
        record.strategies.clear();
        record.paths.clear();
    }
    record
}

/// Steps 2–6 of a trial, filling `record`.
#[allow(clippy::too_many_arguments)]
fn trial_pipeline(
    scene: &Scene,
    camera: &Pose,
    base_err: &Pose,
    told_pixel_noise_px: f64,
    seed: u64,
    captures: Option<&crate::pipeline::images::Captures>,
    views: bool,
    touch: bool,
    record: &mut TrialRecord,
) -> Result<(), String> {
    let ctl = Control::default();
    let mut state = RunState::new(scene.clone());
    state.captures = captures.cloned();
    state.run_until(Stage::Cloud, &ctl).map_err(|e| crate::report::chain(&e))?;
    if let Some(c) = state.cloud.as_ref().filter(|c| c.images.is_some()) {
        // Perceived from images: the cloud has as many points as were matched.
        record.points = c.points().len();
    }
    let c = state.cloud.as_ref().expect("computed above");
    // The covariances the filter is given follow the pixel noise it is told: J·Jᵀ·σ².
    let told = |set: &MeasurementSet| match (&set.noise, &set.covariance) {
        (SensorNoise::Stereo { pixel_noise_px }, Some(cov))
            if *pixel_noise_px != told_pixel_noise_px && *pixel_noise_px > 0.0 && told_pixel_noise_px > 0.0 =>
        {
            let k = (told_pixel_noise_px / pixel_noise_px).powi(2);
            let mut set = set.clone();
            set.covariance = Some(cov.iter().map(|m| m * k).collect());
            set.noise = SensorNoise::Stereo { pixel_noise_px: told_pixel_noise_px };
            set
        }
        _ => set.clone(),
    };
    // A camera's calibration error moves every set it measured.
    let measured = |set: &MeasurementSet| {
        let set = told(set);
        if *camera != Pose::identity() {
            set.transformed(camera)
        } else {
            set
        }
    };
    let sets: Vec<MeasurementSet> = c.sets.iter().map(measured).collect();
    if sets != c.sets {
        let mut report = c.report.clone();
        report.sets = sets.iter().map(MeasurementSet::summary).collect();
        report.points = sets.iter().flat_map(|s| s.points.iter().map(|p| [p.x, p.y, p.z])).collect();
        state.cloud = Some(Arc::new(CloudArtifact::new(report, sets, c.images.clone())));
    }
    state.run_all(&ctl).map_err(|e| crate::report::chain(&e))?;
    let (est, an, grasp, icps) = (
        state.estimate.clone().expect("run"),
        state.analysis.clone().expect("run"),
        state.grasp.clone().expect("run"),
        state.icp.clone().expect("run"),
    );
    let model = &scene.model;
    let truth = scene.true_pose;
    record.decision = Some(an.verdict.decision);
    record.position_std_m = Some(an.verdict.position_std_m);
    record.rotation_std_2_deg = Some(an.verdict.rotation_std_2_deg);
    let (cp, co) = credible_levels(&est.particles, &an.mean, &truth, &model.symmetry);
    record.credible_position = Some(cp);
    record.credible_orientation = Some(co);

    // The true object where the robot, with its base error, meets it: executing T puts the hand
    // at B·T, so the robot's own frame sees the object at B⁻¹·X.
    let truth_for_robot = base_err.inverse() * truth;
    let f = &scene.file;
    let true_field = CostField::new(
        &scene.grasp_setup,
        model,
        &[Particle { pose: truth_for_robot, weight: 1.0, potential: 0.0 }],
        &f.planning.cost,
    )
    .map_err(|e| crate::report::chain(&e))?;
    let planned = state.planning.as_ref().and_then(|p| (**p).as_ref());
    let ml = est.particles[est.most_likely].pose;
    // A grasp chosen by `s` on a single pose (the first of its candidates with a feasible
    // approach at the true object).
    let single_pose = |s: Strategy, pose: &Pose| -> Result<Option<Chosen>, String> {
        let gseed = derive_seed(seed, STRATEGY_SEED, s as u64);
        let ties = derive_seed(gseed, 1, 0);
        Ok(first_single_pose_grasp(
            &scene.grasp_setup,
            model,
            pose,
            &f.grasp,
            gseed,
            |i| derive_seed(ties, i as u64, 0),
            |c| check_approach(&true_field, c, &f.planning).is_ok(),
        )
        .map_err(|e| format!("{}: {e:?}", s.name()))?
        .map(|(k, r)| (k, r.score, r.candidate.approach, r.candidate.pose)))
    };
    // The chosen grasp closed on the true pose; `planned_on` is the pose the strategy planned on.
    let execute_with = |s: Strategy,
                        chosen: Option<Chosen>,
                        planned_on: &Pose|
     -> Result<(StrategyOutcome, Option<crate::grasp::GraspOutcome>), String> {
        let (ep, er) = pose_error(planned_on, &truth, &model.symmetry);
        let mut out = StrategyOutcome {
            strategy: s,
            candidate: chosen.map(|c| c.0),
            predicted: chosen.map_or(0.0, |c| c.1),
            approach: chosen.map(|c| c.2),
            success: false,
            reason: Some("no candidate has a feasible approach".into()),
            position_error_m: ep,
            rotation_error_deg: er.to_degrees(),
            replay: None,
            views: 0,
            touches: 0,
            decision: None,
        };
        let mut closed = None;
        if let Some((_, _, _, hand)) = chosen {
            let palm = base_err * hand;
            let h = &scene.grasp_setup.hand;
            let o = h.close(&palm, model, &truth, &f.grasp.hand).map_err(|e| crate::report::chain(&e))?;
            out.replay = Some(crate::grasp::GraspReplay::new(h, &palm, &truth, &o));
            out.success = o.success;
            out.reason = o.reason.clone();
            closed = Some(o);
        }
        Ok((out, closed))
    };
    let execute =
        |s: Strategy, chosen: Option<Chosen>, planned_on: &Pose| execute_with(s, chosen, planned_on).map(|r| r.0);
    // The grasp over a distribution's ranking: the first in rank order with a feasible approach.
    let over_but = |grasp: &crate::grasp::GraspReport, skip: Option<usize>| -> Option<Chosen> {
        let order: Vec<usize> = ranked(grasp).into_iter().filter(|&c| Some(c) != skip).collect();
        choose_in_order(&true_field, grasp, &order, &f.planning).0.map(|c| {
            let r = &grasp.candidates[c];
            (c, r.score, r.candidate.approach, r.candidate.pose)
        })
    };
    let over = |grasp: &crate::grasp::GraspReport| over_but(grasp, None);
    for s in Strategy::ONE_VIEW {
        let pose = match s {
            Strategy::IcpPointToPlane => icp_pose(&icps, IcpVariant::PointToPlane),
            Strategy::IcpPointToPoint => icp_pose(&icps, IcpVariant::PointToPoint),
            Strategy::Oracle => truth_for_robot,
            _ => ml,
        };
        let chosen = if s == Strategy::Distribution {
            match planned.and_then(|p| p.grasp_candidate) {
                Some(c) => {
                    let r = &grasp.candidates[c];
                    Some((c, r.score, r.candidate.approach, r.candidate.pose))
                }
                None => over(&grasp),
            }
        } else {
            single_pose(s, &pose)?
        };
        // The distribution's pose error is its mean's.
        let planned_on = if s == Strategy::Distribution { an.mean } else { pose };
        let mut out = execute(s, chosen, &planned_on)?;
        if s == Strategy::Distribution {
            out.decision = Some(an.verdict.decision);
        }
        record.strategies.push(out);
    }
    if views {
        // The candidates scored once for the first view's distribution: the best for
        // `distribution_nbv` and `icp_two_views`, one drawn among the usable for the control.
        let nbv = state.next_best_views().map_err(|e| crate::report::chain(&e))?;
        let best = nbv.best.map(|b| nbv.views[b].clone());
        let usable: Vec<&crate::nbv::ScoredView> = nbv.views.iter().filter(|v| v.usable).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(derive_seed(seed, STRATEGY_SEED, 100));
        let random = (!usable.is_empty()).then(|| usable[rng.random_range(0..usable.len())].clone());
        let spec = |v: &crate::nbv::ScoredView| crate::scene::ViewSpec {
            position: Some(v.position),
            look_at: Some(v.look_at),
            ..Default::default()
        };
        let first = record.strategies.iter().find(|o| o.strategy == Strategy::Distribution).cloned();
        for (s, view) in [(Strategy::DistributionNbv, &best), (Strategy::DistributionRandomView, &random)] {
            let out = match view {
                Some(v) if an.verdict.decision == Decision::ObserveAgain => 'view: {
                    let mut two = state.clone();
                    match two.add_view_measured(spec(v), &ctl, &measured) {
                        // The view sees nothing of the true object: no view taken.
                        Err(crate::pipeline::PipelineError::Sensor(_)) => {
                            let o = first.clone().map_or_else(|| execute(s, None, &an.mean), Ok)?;
                            break 'view StrategyOutcome { strategy: s, ..o };
                        }
                        r => r.map_err(|e| crate::report::chain(&e))?,
                    }
                    two.run_until(Stage::Analysis, &ctl).map_err(|e| crate::report::chain(&e))?;
                    two.run_until(Stage::Grasp, &ctl).map_err(|e| crate::report::chain(&e))?;
                    let (an2, grasp2) = (two.analysis.clone().expect("run"), two.grasp.clone().expect("run"));
                    let mut out = execute(s, over(&grasp2), &an2.mean)?;
                    out.views = 1;
                    out.decision = Some(an2.verdict.decision);
                    out
                }
                // No view asked for (or none usable): the first view's grasp.
                _ => match &first {
                    Some(o) => StrategyOutcome { strategy: s, ..o.clone() },
                    None => execute(s, None, &an.mean)?,
                },
            };
            record.strategies.push(out);
        }
        // ICP on both clouds, the second from the best view (whatever the verdict).
        let mut cloud: Vec<Vector3<f64>> = state.cloud.as_ref().expect("computed").points().to_vec();
        let mut taken = 0;
        if let Some(v) = &best {
            let k = scene.views.len() + 1;
            let view = crate::scene::resolve_view(&scene.file, k - 1, &spec(v), &scene.dir, model, &truth)
                .map_err(|e| e.to_string())?;
            match crate::pipeline::acquire_view(scene, k, &view) {
                Ok((set, _)) => {
                    cloud.extend(measured(&set).points);
                    taken = 1;
                }
                // The view sees nothing of the true object: ICP on the first cloud.
                Err(crate::pipeline::PipelineError::Sensor(_)) => {}
                Err(e) => return Err(crate::report::chain(&e)),
            }
        }
        let init = crate::estimation::icp::barycentre_guess(&cloud);
        let r = icp(&cloud, model, &init, IcpVariant::PointToPlane, &f.icp).map_err(|e| e.to_string())?;
        let mut out = execute(Strategy::IcpTwoViews, single_pose(Strategy::IcpTwoViews, &r.pose)?, &r.pose)?;
        out.views = taken;
        record.strategies.push(out);
    }
    if touch {
        // The first attempt is the distribution's grasp; after a failure, the blind control tries
        // the next of the same ranking, the touch strategy re-estimates with the contacts the
        // attempt made and tries the new best.
        let first_choice = match planned.and_then(|p| p.grasp_candidate) {
            Some(c) => {
                let r = &grasp.candidates[c];
                Some((c, r.score, r.candidate.approach, r.candidate.pose))
            }
            None => over(&grasp),
        };
        let (first, closed) = execute_with(Strategy::Distribution, first_choice, &an.mean)?;
        if first.success || first_choice.is_none() {
            for s in [Strategy::TouchRegrasp, Strategy::BlindRegrasp] {
                record.strategies.push(StrategyOutcome {
                    strategy: s,
                    decision: Some(an.verdict.decision),
                    ..first.clone()
                });
            }
        } else {
            let mut blind = execute(Strategy::BlindRegrasp, over_but(&grasp, first_choice.map(|c| c.0)), &an.mean)?;
            blind.touches = 1;
            blind.decision = Some(an.verdict.decision);
            // The contacts where the robot believes its hand was: its base error moves them back.
            let touched = closed
                .as_ref()
                .and_then(|o| o.touch_set(f.grasp.hand.touch_noise_m))
                .map(|t| t.transformed(&base_err.inverse()));
            let mut out = match touched {
                Some(set) => {
                    let mut again = state.clone();
                    let n = set.points.len();
                    again.add_measurement(set, vec![false; n], &ctl).map_err(|e| crate::report::chain(&e))?;
                    again.run_until(Stage::Analysis, &ctl).map_err(|e| crate::report::chain(&e))?;
                    again.run_until(Stage::Grasp, &ctl).map_err(|e| crate::report::chain(&e))?;
                    let (an2, grasp2) = (again.analysis.clone().expect("run"), again.grasp.clone().expect("run"));
                    let mut out = execute(Strategy::TouchRegrasp, over(&grasp2), &an2.mean)?;
                    out.decision = Some(an2.verdict.decision);
                    out
                }
                // Nothing touched: nothing to learn; the next grasp, as the control.
                None => StrategyOutcome { strategy: Strategy::TouchRegrasp, ..blind.clone() },
            };
            out.touches = 1;
            record.strategies.push(out);
            record.strategies.push(blind);
        }
    }
    if let Some(p) = planned {
        record.paths.push(path_outcome("trrt", Some(&p.result), &true_field));
        record.paths.push(path_outcome("rrt_connect", p.baseline.as_ref(), &true_field));
    }
    Ok(())
}

/// A chosen grasp: its candidate index, predicted success, approach direction and palm pose.
type Chosen = (usize, f64, [f64; 3], Pose);

fn icp_pose(icps: &[crate::pipeline::IcpReport], v: IcpVariant) -> Pose {
    icps.iter().find(|r| r.result.variant == v).map(|r| r.result.pose).expect("both variants run")
}

/// The path from the start to the pre-grasp checked against the true object.
fn path_outcome(planner: &str, path: Option<&PathReport>, field: &CostField) -> PathOutcome {
    let Some(p) = path.filter(|p| p.success && !p.path.is_empty()) else {
        return PathOutcome { planner: planner.into(), planned: false, clearance_m: None, touches: None };
    };
    let s = field.setup();
    let at = |x: &[f64]| {
        let q = s.chain.configuration(&s.robot, &s.start, x);
        field.distances(&q).hypotheses.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let stretch = &p.path[..=p.approach_start.min(p.path.len() - 1)];
    let mut clearance = at(&stretch[0]);
    for w in stretch.windows(2) {
        let n = (field.motion_bound(&w[0], &w[1]) / CLEARANCE_STEP_M).ceil().max(1.0) as usize;
        for k in 1..=n {
            let t = k as f64 / n as f64;
            let x: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + t * (b - a)).collect();
            clearance = clearance.min(at(&x));
        }
    }
    PathOutcome {
        planner: planner.into(),
        planned: true,
        clearance_m: Some(clearance),
        touches: Some(clearance <= 0.0),
    }
}

/// The credible levels of `truth` in the particle set (see the module docs, 6).
pub fn credible_levels(particles: &[Particle], mean: &Pose, truth: &Pose, symmetry: &Symmetry) -> (f64, f64) {
    let w: f64 = particles.iter().map(|p| p.weight).sum::<f64>().max(1e-300);
    let m: Vector3<f64> = particles.iter().map(|p| p.pose.translation.vector * p.weight).sum::<Vector3<f64>>() / w;
    let mut cov = Matrix3::identity() * 1e-8;
    for p in particles {
        let d = p.pose.translation.vector - m;
        cov += d * d.transpose() * (p.weight / w);
    }
    let inv = cov.try_inverse().unwrap_or_else(|| Matrix3::identity() * 1e8);
    let maha = |x: &Vector3<f64>| (x - m).dot(&(inv * (x - m)));
    let level = |values: &mut dyn Iterator<Item = (f64, f64)>, of_truth: f64| {
        let mut below = 0.0;
        for (v, wt) in values {
            if v < of_truth {
                below += wt;
            } else if v == of_truth {
                below += 0.5 * wt;
            }
        }
        below / w
    };
    let pt = maha(&truth.translation.vector);
    let lp = level(&mut particles.iter().map(|p| (maha(&p.pose.translation.vector), p.weight)), pt);
    let rt = symmetry.rotation_distance(&truth.rotation, &mean.rotation);
    let lo = level(
        &mut particles.iter().map(|p| (symmetry.rotation_distance(&p.pose.rotation, &mean.rotation), p.weight)),
        rt,
    );
    (lp, lo)
}

/// ICP alone (both variants, from the barycentre guess) on clouds of each `icp_points` size,
/// drawn with the trial's sensor and camera error.
fn icp_sweep(scene: &Scene, params: &ExperimentParams, camera: &Pose, seed: u64) -> Vec<IcpSweepOutcome> {
    let mut out = Vec::new();
    for &n in &params.icp_points {
        let mut sensor = scene.file.sensor.clone();
        sensor.points = n;
        let mut rng = ChaCha8Rng::seed_from_u64(derive_seed(seed, ICP_SWEEP_SEED, n as u64));
        let cloud =
            simulate_stereo_cloud(&scene.model, &scene.true_pose, &scene.rig, scene.table_top(), &sensor, &mut rng)
                .map(|c| c.points.iter().map(|p| (camera * nalgebra::Point3::from(*p)).coords).collect::<Vec<_>>());
        for v in [IcpVariant::PointToPlane, IcpVariant::PointToPoint] {
            let result = cloud.as_ref().ok().and_then(|c| {
                let init = crate::estimation::icp::barycentre_guess(c);
                icp(c, &scene.model, &init, v, &scene.file.icp).ok()
            });
            let err = result.map(|r| pose_error(&r.pose, &scene.true_pose, &scene.model.symmetry));
            let failed =
                err.is_none_or(|(p, r)| !(p <= params.icp_failure_m && r.to_degrees() <= params.icp_failure_deg));
            out.push(IcpSweepOutcome {
                points: n,
                variant: v,
                position_error_m: err.map(|e| e.0),
                rotation_error_deg: err.map(|e| e.1.to_degrees()),
                failed,
            });
        }
    }
    out
}

/// Runs trials `slice` of the experiment, in parallel on the current rayon pool when `parallel`;
/// `done` is called after each trial. The records come back in index order, and each depends on
/// its index only.
pub fn run_trials(
    base: &Scene,
    params: &ExperimentParams,
    slice: std::ops::Range<usize>,
    parallel: bool,
    captures: Option<&crate::pipeline::images::Captures>,
    done: &(dyn Fn(&TrialRecord) + Sync),
) -> Vec<(TrialRecord, f64)> {
    use rayon::prelude::*;
    let one = |k: usize| {
        let t = std::time::Instant::now();
        let r = run_trial(base, params, k, captures);
        done(&r);
        (r, t.elapsed().as_secs_f64() * 1e3)
    };
    if parallel {
        slice.into_par_iter().map(one).collect()
    } else {
        slice.map(one).collect()
    }
}
