//! The stage graph: every front end (`run`, `estimate`, `render`, `bench`, the workbench, the
//! tests) runs the pipeline through a [`RunState`].
//!
//! How it works: a [`Stage`] is a pure function from typed input artifacts to one output artifact
//! (the cloud, the filter's estimate, the analysis, the ICP baseline, the grasp ranking, the reach
//! plan); the dependencies are
//!
//! ```text
//! scene ─▶ Cloud ─┬─▶ Estimation ─┬─▶ Analysis
//!                 │               ├─▶ Grasp ──▶ Planning
//!                 └─▶ Icp         │
//! ```
//! (Analysis also reads the cloud, for its fit test; Planning reads the estimate's particles.)
//! A `RunState` holds each stage's artifact behind an `Arc`, so that a UI can read one while the
//! next is computed on a copy of the state (cloning a `RunState` copies pointers only). Editing the
//! scene ([`RunState::set_scene_file`]) invalidates by section, as the one table [`SECTIONS`]
//! says (the workbench's panel and the generated scene-format page read it too): a section's
//! first stage and everything downstream of it; the sections a scene is built from (`seed`,
//! `[object]`, `[table]`, `[cameras]`, `[sensor]`) rebuild the scene, `[robot]` and `[hand]` the
//! grasp set-up. [`RunState::run_until`] then runs the invalid stages a target needs, in order,
//! reusing the rest. Each stage's seed is derived from the scene seed
//! and the stage, so re-running one stage reproduces a whole run bit for bit.

use super::{
    acquire_cloud_with, analyse_estimate, estimation_report, evaluate, run_icp, IcpReport, PipelineError, RunReport,
    SensorReport,
};
use crate::analysis::Analysis;
use crate::control::Control;
use crate::estimation::scaling_series::{refine_with_sets, scaling_series_sets};
use crate::estimation::Estimate;
use crate::estimation::{EstimationError, MeasurementSet};
use crate::grasp::GraspReport;
use crate::math::derive_seed;
use crate::planning::PlanningReport;
use crate::report::ms_since;
use crate::scene::{Scene, SceneError, SceneFile};
use nalgebra::Vector3;
use std::sync::Arc;
use std::time::Instant;

/// A stage of the pipeline, in execution order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// The measured cloud: simulated stereo, a stereo pair of images, or the scene's cloud file.
    Cloud,
    /// The Scaling Series particle set.
    Estimation,
    /// Clusters, principal axes, the verdict and its fit test.
    Analysis,
    /// The ICP baseline (both variants).
    Icp,
    /// Candidate grasps scored by Eq. 7.
    Grasp,
    /// The reach to the best reachable grasp (T-RRT on Eq. 10, RRT-Connect baseline).
    Planning,
}

impl Stage {
    /// Every stage, in execution order.
    pub const ALL: [Stage; 6] =
        [Stage::Cloud, Stage::Estimation, Stage::Analysis, Stage::Icp, Stage::Grasp, Stage::Planning];

    /// The stages whose artifacts this one reads.
    pub fn inputs(self) -> &'static [Stage] {
        match self {
            Stage::Cloud => &[],
            Stage::Estimation => &[Stage::Cloud],
            Stage::Analysis => &[Stage::Cloud, Stage::Estimation],
            Stage::Icp => &[Stage::Cloud],
            Stage::Grasp => &[Stage::Estimation],
            Stage::Planning => &[Stage::Estimation, Stage::Grasp],
        }
    }

    /// This stage and every stage that depends on it, directly or not.
    pub fn downstream(self) -> Vec<Stage> {
        let mut out = vec![self];
        for s in Stage::ALL {
            if !out.contains(&s) && s.inputs().iter().any(|i| out.contains(i)) {
                out.push(s);
            }
        }
        out
    }

    /// Short name (as in reports and the workbench).
    pub fn name(self) -> &'static str {
        match self {
            Stage::Cloud => "cloud",
            Stage::Estimation => "estimation",
            Stage::Analysis => "analysis",
            Stage::Icp => "icp",
            Stage::Grasp => "grasp",
            Stage::Planning => "planning",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What an edit of a scene section rebuilds before its stages run again.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Rebuild {
    /// The scene itself: model, rig, true pose, grasp set-up (and every stage runs again).
    Scene,
    /// The robot and hand models (the grasp set-up).
    GraspSetup,
    /// Nothing: the parameters are read when their stage runs.
    Parameters,
}

/// A section of the scene file (or a top-level field) and the stages an edit of it invalidates.
#[derive(Debug, Clone, Copy)]
pub struct Section {
    /// The key in the scene file (`filter`, `seed`, …).
    pub key: &'static str,
    /// Its title in the workbench's panel; `None` for what the panel does not edit.
    pub title: Option<&'static str>,
    /// The first stage an edit invalidates (with everything downstream); `None`: no stage
    /// (the name, the figures' settings).
    pub first_stage: Option<Stage>,
    pub rebuild: Rebuild,
}

/// Every section of the scene file and the stages its edit invalidates: the one table the stage
/// graph, the workbench's panel (in this order) and the generated scene-format page read.
pub const SECTIONS: [Section; 16] = {
    const fn s(key: &'static str, title: Option<&'static str>, first: Option<Stage>, rebuild: Rebuild) -> Section {
        Section { key, title, first_stage: first, rebuild }
    }
    use Rebuild::{GraspSetup, Parameters, Scene};
    [
        s("name", None, None, Parameters),
        s("seed", None, Some(Stage::Cloud), Scene),
        s("sensor", Some("Sensor / cloud"), Some(Stage::Cloud), Scene),
        s("object", Some("Object"), Some(Stage::Cloud), Scene),
        s("cameras", Some("Cameras"), Some(Stage::Cloud), Scene),
        s("table", Some("Table"), Some(Stage::Cloud), Scene),
        s("views", Some("Further views"), Some(Stage::Cloud), Scene),
        s("filter", Some("Filter (Scaling Series)"), Some(Stage::Estimation), Parameters),
        s("analysis", Some("Analysis"), Some(Stage::Analysis), Parameters),
        s("icp", Some("ICP baseline"), Some(Stage::Icp), Parameters),
        s("robot", Some("Robot"), Some(Stage::Grasp), GraspSetup),
        s("hand", Some("Hand"), Some(Stage::Grasp), GraspSetup),
        s("grasp", Some("Grasp ranking"), Some(Stage::Grasp), Parameters),
        s("planning", Some("Planning"), Some(Stage::Planning), Parameters),
        s("nbv", Some("Next best view"), None, Parameters),
        s("render", None, None, Parameters),
    ]
};

/// The entry of [`SECTIONS`] for `key`.
pub fn section(key: &str) -> Option<&'static Section> {
    SECTIONS.iter().find(|s| s.key == key)
}

/// One round of [`RunState::observe_until_confident`]: the verdict that asked for a view, the
/// views scored, and the one taken (none when no candidate was usable).
#[derive(Debug, Clone, serde::Serialize)]
pub struct ViewRound {
    pub verdict: crate::analysis::Decision,
    pub nbv: crate::nbv::NbvReport,
    pub taken: Option<crate::nbv::ScoredView>,
    /// Why no view was taken, when none was.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warning: Option<String>,
}

/// The cloud stage's artifact.
#[derive(Debug, Clone)]
pub struct CloudArtifact {
    /// As reported (source, points, outlier flags, error against the truth).
    pub report: SensorReport,
    /// The measurement sets: view 0, then each further view — their points (world frame) with
    /// their noise model and viewpoint.
    pub sets: Vec<MeasurementSet>,
    /// `source = "images"`: view 0's pair, its masks and matches.
    pub images: Option<Arc<super::images::ImageCloud>>,
    /// Every set's points in order.
    points: Vec<Vector3<f64>>,
    /// Their covariances, when every set gives them.
    covariance: Option<Vec<nalgebra::Matrix3<f64>>>,
}

/// Every stage's artifact of one run, the scene they were computed from, and how often and how
/// long each stage ran.
#[derive(Debug, Clone)]
pub struct RunState {
    pub scene: Arc<Scene>,
    pub cloud: Option<Arc<CloudArtifact>>,
    pub estimate: Option<Arc<Estimate>>,
    pub analysis: Option<Arc<Analysis>>,
    pub icp: Option<Arc<Vec<IcpReport>>>,
    pub grasp: Option<Arc<GraspReport>>,
    /// `None` inside when planning is disabled.
    pub planning: Option<Arc<Option<PlanningReport>>>,
    /// Wall time of each stage's last execution (ms), indexed like [`Stage::ALL`].
    pub wall_ms: [f64; 6],
    /// How many times each stage was executed on this state (and the states it was cloned from).
    pub executions: [usize; 6],
    /// Renders the scene's captures for `[sensor] source = "images"` without recorded files (the
    /// front end's renderer; the core has none).
    pub captures: Option<super::images::Captures>,
}

impl CloudArtifact {
    /// The measured points, world frame.
    pub fn points(&self) -> &[Vector3<f64>] {
        &self.points
    }

    /// The artifact of `sets` (at least one) with their report and view 0's images.
    pub fn new(
        report: SensorReport,
        sets: Vec<MeasurementSet>,
        images: Option<Arc<super::images::ImageCloud>>,
    ) -> Self {
        let points = sets.iter().flat_map(|s| s.points.iter().copied()).collect();
        let covariance = sets.iter().map(|s| s.covariance.clone()).collect::<Option<Vec<_>>>().map(|c| c.concat());
        Self { report, sets, images, points, covariance }
    }

    /// The first view's set (the scene's `[cameras]`, or its cloud file).
    pub fn first(&self) -> &MeasurementSet {
        &self.sets[0]
    }

    /// Each point's noise covariance, in the order of [`Self::points`], when every set gives them.
    pub fn covariance(&self) -> Option<&[nalgebra::Matrix3<f64>]> {
        self.covariance.as_deref()
    }

    /// The artifact with one more set (its points flagged by `outlier`).
    pub fn with_set(&self, set: MeasurementSet, outlier: Vec<bool>) -> Self {
        let mut report = self.report.clone();
        report.push_set(&set, outlier);
        let mut sets = self.sets.clone();
        sets.push(set);
        Self::new(report, sets, self.images.clone())
    }
}

impl RunState {
    /// A state with nothing computed.
    pub fn new(scene: Scene) -> Self {
        Self {
            scene: Arc::new(scene),
            cloud: None,
            estimate: None,
            analysis: None,
            icp: None,
            grasp: None,
            planning: None,
            wall_ms: [0.0; 6],
            executions: [0; 6],
            captures: None,
        }
    }

    /// Whether `stage`'s artifact is present.
    pub fn has(&self, stage: Stage) -> bool {
        match stage {
            Stage::Cloud => self.cloud.is_some(),
            Stage::Estimation => self.estimate.is_some(),
            Stage::Analysis => self.analysis.is_some(),
            Stage::Icp => self.icp.is_some(),
            Stage::Grasp => self.grasp.is_some(),
            Stage::Planning => self.planning.is_some(),
        }
    }

    /// Drops `stage`'s artifact and those of every stage downstream of it.
    pub fn invalidate(&mut self, stage: Stage) {
        for s in stage.downstream() {
            match s {
                Stage::Cloud => self.cloud = None,
                Stage::Estimation => self.estimate = None,
                Stage::Analysis => self.analysis = None,
                Stage::Icp => self.icp = None,
                Stage::Grasp => self.grasp = None,
                Stage::Planning => self.planning = None,
            }
        }
    }

    /// Adds a further view to the scene (appended to `[[views]]`, validated as the file's are)
    /// and its measurement set to the cloud, and — when the estimate is computed — refines it
    /// with every set from its own particles ([`refine_with_sets`]) instead of starting again;
    /// the stages after the estimate are invalidated. The cloud must be computed.
    pub fn add_view(&mut self, spec: crate::scene::ViewSpec, ctl: &Control) -> Result<(), PipelineError> {
        self.add_view_measured(spec, ctl, &|s: &MeasurementSet| s.clone())
    }

    /// [`Self::add_view`] with the acquired set passed through `measured` first (an
    /// experiment's camera error and told noise).
    pub fn add_view_measured(
        &mut self,
        spec: crate::scene::ViewSpec,
        ctl: &Control,
        measured: &dyn Fn(&MeasurementSet) -> MeasurementSet,
    ) -> Result<(), PipelineError> {
        self.push_view(spec)?;
        self.measure_view(ctl, measured)
    }

    /// The first half of [`Self::add_view`]: the view appended to the scene (`[[views]]`,
    /// validated as the file's are), not yet measured — the cloud lacks its set until
    /// [`Self::measure_view`]. Quick: the workbench takes it on the UI thread, so that a bad view
    /// is refused at once, and leaves the measurement to its worker.
    pub fn push_view(&mut self, spec: crate::scene::ViewSpec) -> Result<(), PipelineError> {
        if self.cloud.is_none() {
            return Err(PipelineError::MissingInput { stage: Stage::Cloud, input: Stage::Cloud });
        }
        let scene = self.scene.clone();
        let k = scene.views.len();
        let view = crate::scene::resolve_view(&scene.file, k, &spec, &scene.dir, &scene.model, &scene.true_pose)
            .map_err(PipelineError::param(Stage::Cloud))?;
        let mut next = (*scene).clone();
        next.file.views.push(spec);
        next.views.push(view);
        self.scene = Arc::new(next);
        Ok(())
    }

    /// The second half of [`Self::add_view`]: the scene's last view, pushed by
    /// [`Self::push_view`], measured (its set passed through `measured`) and added to the cloud
    /// and the estimate ([`Self::add_measurement`]).
    pub fn measure_view(
        &mut self,
        ctl: &Control,
        measured: &dyn Fn(&MeasurementSet) -> MeasurementSet,
    ) -> Result<(), PipelineError> {
        let missing = PipelineError::MissingInput { stage: Stage::Cloud, input: Stage::Cloud };
        if self.cloud.is_none() {
            return Err(missing);
        }
        let scene = self.scene.clone();
        let view = scene.views.last().ok_or(missing)?;
        let t = Instant::now();
        let (set, outlier) = super::acquire_view(&scene, scene.views.len(), view)?;
        let set = measured(&set);
        self.wall_ms[Stage::Cloud.index()] += ms_since(t);
        self.add_measurement(set, outlier, ctl)
    }

    /// Adds a measurement set to the cloud (e.g. a grasp attempt's contacts, which the scene file
    /// does not hold) and, when the estimate is computed, refines it with every set from its own
    /// particles ([`refine_with_sets`]); the stages after the estimate are invalidated.
    pub fn add_measurement(
        &mut self,
        set: MeasurementSet,
        outlier: Vec<bool>,
        ctl: &Control,
    ) -> Result<(), PipelineError> {
        let cloud =
            self.cloud.clone().ok_or(PipelineError::MissingInput { stage: Stage::Cloud, input: Stage::Cloud })?;
        let cloud = Arc::new(cloud.with_set(set, outlier));
        let k = cloud.sets.len() - 1;
        let prior = self.estimate.clone();
        self.invalidate(Stage::Cloud);
        self.cloud = Some(cloud.clone());
        if let Some(prior) = prior {
            let t = Instant::now();
            let f = &self.scene.file;
            let seed = derive_seed(f.seed, super::stage_seed::FILTER, k as u64);
            let progress =
                |n: usize, total: usize| ctl.progress(n as f64 / total.max(1) as f64, "adding a measurement set");
            ctl.enter(Stage::Estimation.name());
            let est = refine_with_sets(&prior, &cloud.sets, &self.scene.model, &f.filter, seed, &progress, ctl)
                .map_err(|e| set_error(e, &cloud.sets, Stage::Estimation))?;
            self.estimate = Some(Arc::new(est));
            self.wall_ms[Stage::Estimation.index()] = ms_since(t);
            self.executions[Stage::Estimation.index()] += 1;
        }
        Ok(())
    }

    /// The candidate views scored for today's distribution and grasps ([`crate::nbv`]); the
    /// estimate, its analysis and the grasps must be computed.
    pub fn next_best_views(&self) -> Result<crate::nbv::NbvReport, PipelineError> {
        self.next_best_views_with(&Control::default())
    }

    /// [`Self::next_best_views`] under `ctl` (progress per view; a cancellation is
    /// `PipelineError::Cancelled(Stage::Grasp)`, the stage whose artifacts the scores are of).
    pub fn next_best_views_with(&self, ctl: &Control) -> Result<crate::nbv::NbvReport, PipelineError> {
        let need = |input| PipelineError::MissingInput { stage: Stage::Grasp, input };
        let est = self.estimate.as_ref().ok_or(need(Stage::Estimation))?;
        let an = self.analysis.as_ref().ok_or(need(Stage::Analysis))?;
        let grasp = self.grasp.as_ref().ok_or(need(Stage::Grasp))?;
        crate::nbv::score_views_with(&self.scene, &est.particles, an, grasp, &self.scene.file.nbv, ctl)
            .map_err(PipelineError::param(Stage::Grasp))?
            .ok_or(PipelineError::Cancelled(Stage::Grasp))
    }

    /// The `--views` policy: while the verdict is "observe again" and fewer than `max_views`
    /// views were added, score the candidate views, add the best usable one ([`Self::add_view`])
    /// and re-run up to the grasps; then every stage. Returns each round.
    pub fn observe_until_confident(
        &mut self,
        max_views: usize,
        ctl: &Control,
    ) -> Result<Vec<ViewRound>, PipelineError> {
        let mut rounds = Vec::new();
        for _ in 0..max_views {
            self.run_until(Stage::Analysis, ctl)?;
            self.run_until(Stage::Grasp, ctl)?;
            let verdict = self.analysis.as_ref().map(|a| a.verdict.decision).expect("run above");
            if verdict != crate::analysis::Decision::ObserveAgain {
                break;
            }
            let nbv = self.next_best_views()?;
            let taken = nbv.best.map(|b| nbv.views[b].clone());
            let Some(view) = &taken else {
                rounds.push(ViewRound { verdict, nbv, taken: None, warning: Some("no usable candidate view".into()) });
                break;
            };
            let spec = crate::scene::ViewSpec {
                position: Some(view.position),
                look_at: Some(view.look_at),
                ..Default::default()
            };
            match self.add_view(spec, ctl) {
                Ok(()) => rounds.push(ViewRound { verdict, nbv, taken, warning: None }),
                // The view sees nothing of the object (the prediction was wrong): the round is
                // recorded with why, and the policy stops.
                Err(PipelineError::Sensor(e)) => {
                    rounds.push(ViewRound {
                        verdict,
                        nbv,
                        taken: None,
                        warning: Some(format!("the best view was not taken: {e}")),
                    });
                    break;
                }
                Err(e) => return Err(e),
            }
        }
        self.run_all(ctl)?;
        Ok(rounds)
    }

    /// Replaces the scene's parameters and invalidates what they change (see the module docs).
    /// A file that does not validate changes nothing and is returned as the error.
    pub fn set_scene_file(&mut self, file: SceneFile) -> Result<(), SceneError> {
        let old = &self.scene.file;
        if *old == file {
            return Ok(());
        }
        // Each section compared as the file writes it.
        let (a, b) = (serde_json::to_value(old).ok(), serde_json::to_value(&file).ok());
        let changed: Vec<&Section> = match (&a, &b) {
            (Some(a), Some(b)) => SECTIONS.iter().filter(|s| a.get(s.key) != b.get(s.key)).collect(),
            _ => SECTIONS.iter().collect(),
        };
        let rebuild_all = changed.iter().any(|s| s.rebuild == Rebuild::Scene);
        let rebuild_robot = changed.iter().any(|s| s.rebuild == Rebuild::GraspSetup);
        let invalid: Vec<Stage> = changed.iter().filter_map(|s| s.first_stage).collect();
        let dir = self.scene.path.as_ref().and_then(|p| p.parent()).unwrap_or(std::path::Path::new("."));
        let mut scene = if rebuild_all || rebuild_robot {
            Scene::from_file(file, dir)?
        } else {
            let mut s = (*self.scene).clone();
            s.file = file;
            s.validate_parameters()?;
            s
        };
        scene.path.clone_from(&self.scene.path);
        if scene.file.name.is_none() {
            scene.name.clone_from(&self.scene.name);
        }
        self.scene = Arc::new(scene);
        for s in invalid {
            self.invalidate(s);
        }
        Ok(())
    }

    /// Runs the stages `target` needs that are not computed yet, then `target` itself.
    pub fn run_until(&mut self, target: Stage, ctl: &Control) -> Result<(), PipelineError> {
        for &input in target.inputs() {
            if !self.has(input) {
                self.run_until(input, ctl)?;
            }
        }
        if !self.has(target) {
            self.run_stage(target, ctl)?;
        }
        Ok(())
    }

    /// Runs every stage that is not computed yet.
    pub fn run_all(&mut self, ctl: &Control) -> Result<(), PipelineError> {
        for s in Stage::ALL {
            self.run_until(s, ctl)?;
        }
        Ok(())
    }

    /// Executes `stage` now (its inputs must be present), replacing its artifact; stages
    /// downstream are invalidated.
    pub fn run_stage(&mut self, stage: Stage, ctl: &Control) -> Result<(), PipelineError> {
        let t = Instant::now();
        let scene = self.scene.clone();
        let f = &scene.file;
        let need = |s: Stage| PipelineError::MissingInput { stage, input: s };
        ctl.check().map_err(|_| PipelineError::Cancelled(stage))?;
        ctl.enter(stage.name());
        match stage {
            Stage::Cloud => {
                let (report, sets, images) = acquire_cloud_with(&scene, self.captures.as_ref())?;
                self.invalidate(Stage::Cloud);
                self.cloud = Some(Arc::new(CloudArtifact::new(report, sets, images.map(Arc::new))));
            }
            Stage::Estimation => {
                let cloud = self.cloud.clone().ok_or(need(Stage::Cloud))?;
                // The grasp and planning stages read a mesh object's convex parts: they are
                // computed while the filter runs.
                crate::robot::collision::prepare_parts(&scene.model);
                let seed = derive_seed(f.seed, super::stage_seed::FILTER, 0);
                let progress = |n: usize, total: usize| {
                    ctl.progress(n as f64 / total.max(1) as f64, &format!("iteration {n}/{}", total.saturating_sub(1)))
                };
                let est = scaling_series_sets(&cloud.sets, &scene.model, &f.filter, seed, &progress, ctl)
                    .map_err(|e| set_error(e, &cloud.sets, stage))?;
                self.invalidate(Stage::Estimation);
                self.estimate = Some(Arc::new(est));
            }
            Stage::Analysis => {
                let cloud = self.cloud.clone().ok_or(need(Stage::Cloud))?;
                let est = self.estimate.clone().ok_or(need(Stage::Estimation))?;
                let an = analyse_estimate(&est, cloud.points(), &scene.model, &f.filter, &f.analysis)
                    .map_err(PipelineError::param(stage))?;
                self.analysis = Some(Arc::new(an));
            }
            Stage::Icp => {
                let cloud = self.cloud.clone().ok_or(need(Stage::Cloud))?;
                self.icp = Some(Arc::new(run_icp(cloud.points(), &scene.model, &f.icp, &scene.true_pose)?));
            }
            Stage::Grasp => {
                let est = self.estimate.clone().ok_or(need(Stage::Estimation))?;
                let ml = est.particles[est.most_likely].pose;
                let seed = derive_seed(f.seed, super::stage_seed::GRASP, 0);
                let g = crate::grasp::rank_grasps_ctl(
                    &scene.grasp_setup,
                    &scene.model,
                    &est.particles,
                    &ml,
                    &f.grasp,
                    seed,
                    ctl,
                )
                .map_err(|e| PipelineError::from_failure(e, stage))?;
                self.invalidate(Stage::Grasp);
                self.grasp = Some(Arc::new(g));
            }
            Stage::Planning => {
                let est = self.estimate.clone().ok_or(need(Stage::Estimation))?;
                let grasp = self.grasp.clone().ok_or(need(Stage::Grasp))?;
                let plan = super::plan_best_ctl(&scene, &est, &grasp, ctl)?;
                self.planning = Some(Arc::new(plan));
            }
        }
        self.wall_ms[stage.index()] = ms_since(t);
        self.executions[stage.index()] += 1;
        Ok(())
    }

    /// The report of a complete run (every stage computed), built from the artifacts.
    pub fn report(&self) -> Option<RunReport> {
        let scene = &self.scene;
        let f = &scene.file;
        let (cloud, est, an) = (self.cloud.as_ref()?, self.estimate.as_ref()?, self.analysis.as_ref()?);
        let view = Some(scene.rig.viewpoint());
        let mut estimation = estimation_report(est, an, view, &f.filter, &f.analysis, f.seed);
        estimation.wall_ms = est.wall_ms + an.wall_ms;
        let grasp = self.grasp.as_ref()?;
        let planning = self.planning.as_ref()?;
        let chosen = (**planning).as_ref().and_then(|p| p.grasp_candidate).or(grasp.best);
        let hand = &scene.grasp_setup.hand;
        let chosen_grasp = chosen.and_then(|k| {
            let palm = grasp.candidates.get(k)?.candidate.pose;
            let o = hand.close(&palm, &scene.model, &scene.true_pose, &f.grasp.hand).ok()?;
            Some(crate::grasp::GraspReplay::new(hand, &palm, &scene.true_pose, &o))
        });
        Some(RunReport {
            scene: scene.name.clone(),
            scene_file: scene.path.as_ref().map(|p| p.display().to_string()),
            seed: f.seed,
            object: scene.model.shape.describe(),
            true_pose: scene.true_pose,
            parameters: f.clone(),
            sensor: cloud.report.clone(),
            estimation,
            icp: (**self.icp.as_ref()?).clone(),
            evaluation: evaluate(est, an, &scene.true_pose, &scene.model),
            grasp: (**grasp).clone(),
            planning: (**planning).clone(),
            chosen_grasp,
            wall_ms: self.wall_ms.iter().sum(),
        })
    }
}

/// A filter error as the pipeline reports it: a set's own bad data names the set's source.
pub(crate) fn set_error(e: EstimationError, sets: &[MeasurementSet], stage: Stage) -> PipelineError {
    let source = |k: usize| sets.get(k).map_or_else(|| format!("measurement set {k}"), |s| s.source.clone());
    match e {
        EstimationError::BadCovariance { .. } | EstimationError::CovarianceCount { .. } => {
            PipelineError::Set { set: source(0), error: e }
        }
        EstimationError::Set { set, source: inner } => PipelineError::Set { set: source(set), error: *inner },
        e => PipelineError::from_estimation(e, stage),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table names every top-level key of the scene file once, and nothing else.
    #[test]
    fn the_section_table_covers_the_scene_file_exactly() {
        let file: SceneFile = toml::from_str(SceneFile::MINIMAL).unwrap();
        let v = serde_json::to_value(&file).unwrap();
        let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
        let mut table: Vec<&str> = SECTIONS.iter().map(|s| s.key).collect();
        keys.sort();
        table.sort();
        assert_eq!(keys, table);
        // A section that rebuilds the scene re-runs from the cloud.
        for s in SECTIONS.iter().filter(|s| s.rebuild == Rebuild::Scene) {
            assert_eq!(s.first_stage, Some(Stage::Cloud), "{}", s.key);
        }
    }

    /// The section defaults the workbench offers are each section type's own defaults.
    #[test]
    fn section_defaults_are_each_sections_default() {
        let d = SceneFile::section_defaults();
        let want = [
            ("table", serde_json::to_value(crate::scene::TableSpec::default()).unwrap()),
            ("cameras", serde_json::to_value(crate::scene::CameraSpec::default()).unwrap()),
            ("sensor", serde_json::to_value(crate::perception::stereo_sim::SensorParams::default()).unwrap()),
            ("filter", serde_json::to_value(crate::estimation::ScalingSeriesParams::default()).unwrap()),
            ("analysis", serde_json::to_value(crate::analysis::AnalysisParams::default()).unwrap()),
            ("icp", serde_json::to_value(crate::estimation::IcpParams::default()).unwrap()),
            ("robot", serde_json::to_value(crate::scene::RobotSpec::default()).unwrap()),
            ("hand", serde_json::to_value(crate::scene::HandSpec::default()).unwrap()),
            ("grasp", serde_json::to_value(crate::grasp::GraspParams::default()).unwrap()),
            ("planning", serde_json::to_value(crate::planning::PlanningParams::default()).unwrap()),
            ("render", serde_json::to_value(crate::scene::RenderSpec::default()).unwrap()),
        ];
        for (k, w) in want {
            assert_eq!(d.get(k), Some(&w), "[{k}]");
        }
    }

    /// An edit invalidates what the table says, and nothing upstream of it.
    #[test]
    fn an_edit_invalidates_its_sections_first_stage_and_downstream() {
        let file: SceneFile = toml::from_str(SceneFile::MINIMAL).unwrap();
        let scene = Scene::from_file(file.clone(), std::path::Path::new(".")).unwrap();
        let mut state = RunState::new(scene);
        let ctl = Control::default();
        let mut edit = file.clone();
        edit.planning.enabled = false;
        state.set_scene_file(edit.clone()).unwrap();
        state.run_until(Stage::Analysis, &ctl).unwrap();
        let mut next = edit.clone();
        next.analysis.cluster_radius_m *= 2.0;
        state.set_scene_file(next).unwrap();
        assert!(state.has(Stage::Cloud) && state.has(Stage::Estimation) && !state.has(Stage::Analysis));
        let mut next = edit;
        next.seed = 7;
        state.set_scene_file(next).unwrap();
        assert!(!state.has(Stage::Cloud) && !state.has(Stage::Estimation));
    }
}
