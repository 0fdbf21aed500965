//! The reaching stage (SPEC stage 6): from the robot's start configuration to the chosen grasp.
//!
//! How it works: the grasp configuration (the candidate's IK solution) puts the open hand around
//! the object, where Eq. 10's cost is at its highest and the hypotheses may even touch the hand, so
//! the final approach is handled explicitly. Walking back from the grasp along −approach in steps
//! of `approach_step_m`, each hand pose solved by IK from the previous configuration, gives the
//! *pre-grasp* configuration `pregrasp_distance_m` back and a straight Cartesian approach. The
//! approach is checked against the known obstacles only (certified like any segment; the object's
//! hypotheses are what the hand is meant to reach). Bidirectional T-RRT then plans from the start
//! to the pre-grasp on the cost of Eq. 10 with every obstacle and hypothesis as a collision; the
//! path is shortcut without raising its maximum or integral cost, re-sampled at `output_step_rad`
//! and followed by the approach. RRT-Connect on the same problem, shortcut for length, is the
//! cost-blind baseline reported beside it.
//!
//! Which grasp: [`choose_grasp`] takes the kept candidates in rank order (Eq. 7 score, highest
//! first) and returns the first whose grasp configuration, straight approach and pre-grasp are
//! free of obstacles and of self-collision — the checks made before any search — so that a
//! top-scored grasp whose approach sweeps the arm through the table or the chest gives way to the
//! next one instead of failing the stage. The candidates passed over are reported with the reason.

use super::bi_trrt::{Algorithm, Search, SearchParams};
use super::cost::{CostField, CostParams};
use super::path::{length, profile, resample, shortcut};
use crate::control::{Control, StageFailure};
use crate::grasp::ranking::{CandidateReport, GraspReport};
use crate::math::{derive_seed, stage_seed};
use crate::params::{count_in_range, in_range_open_low, ParamError};
use crate::robot::{solve_ik, IkParams};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// `[planning]` of a scene (nested: `[planning.cost]`, `[planning.search]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanningParams {
    /// Plan at all (the stage is skipped when false).
    pub enabled: bool,
    /// The Eq. 10 cost field over the pose hypotheses.
    pub cost: CostParams,
    /// The T-RRT search and its time limits.
    pub search: SearchParams,
    /// Distance of the pre-grasp pose back along the approach (m).
    pub pregrasp_distance_m: f64,
    /// Cartesian step of the straight approach (m).
    pub approach_step_m: f64,
    /// Shortcut attempts.
    pub shortcut_iterations: usize,
    /// Joint step of the points the shortcutting compares costs on (rad).
    pub shortcut_step_rad: f64,
    /// Joint step of the reported path (rad).
    pub output_step_rad: f64,
    /// Also run the RRT-Connect baseline.
    pub baseline: bool,
}

impl Default for PlanningParams {
    fn default() -> Self {
        Self {
            enabled: true,
            cost: CostParams::default(),
            search: SearchParams::default(),
            pregrasp_distance_m: 0.08,
            approach_step_m: 0.005,
            shortcut_iterations: 60,
            shortcut_step_rad: 0.05,
            output_step_rad: 0.02,
            baseline: true,
        }
    }
}

impl PlanningParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        self.cost.validate()?;
        self.search.validate()?;
        in_range_open_low("planning.pregrasp_distance_m", self.pregrasp_distance_m, 0.0, 1.0)?;
        in_range_open_low("planning.approach_step_m", self.approach_step_m, 0.0, 0.1)?;
        count_in_range("planning.shortcut_iterations", self.shortcut_iterations, 0, 1_000_000)?;
        in_range_open_low("planning.shortcut_step_rad", self.shortcut_step_rad, 0.0, 1.0)?;
        in_range_open_low("planning.output_step_rad", self.output_step_rad, 0.0, 1.0)?;
        Ok(())
    }
}

/// One planner's result.
#[derive(Debug, Clone, Serialize)]
pub struct PathReport {
    pub success: bool,
    pub reason: Option<String>,
    /// Chain configurations (rad), start first, grasp last, `output_step_rad` apart up to the
    /// pre-grasp, then the approach.
    pub path: Vec<Vec<f64>>,
    /// Index in `path` of the pre-grasp configuration, where the straight approach begins.
    pub approach_start: usize,
    /// Palm position at each path point (world, m).
    pub end_effector: Vec<[f64; 3]>,
    /// Eq. 10 cost at each path point (`null` on the approach where the open hand touches a
    /// hypothesis of the object, as it is meant to).
    pub cost: Vec<Option<f64>>,
    /// Smallest distance to any object hypothesis or obstacle from the start to the pre-grasp (m).
    pub min_clearance_m: f64,
    /// Smallest distance to an object hypothesis over the same stretch (m).
    pub min_object_clearance_m: f64,
    /// Smallest distance between the robot's own checked bodies over the whole path, approach
    /// included (m; see `self_collision_pairs`).
    pub min_self_distance_m: f64,
    /// Largest and integral cost (over joint arc length) from the start to the pre-grasp.
    pub max_cost: f64,
    pub integral_cost: f64,
    /// Joint-space length from the start to the pre-grasp (rad).
    pub length_rad: f64,
    /// Nodes of the start and goal trees.
    pub tree_sizes: [usize; 2],
    pub iterations: usize,
    pub wall_ms: f64,
}

impl PathReport {
    fn failed(reason: String, tree_sizes: [usize; 2], iterations: usize, wall_ms: f64) -> Self {
        Self {
            success: false,
            reason: Some(reason),
            path: vec![],
            approach_start: 0,
            end_effector: vec![],
            cost: vec![],
            min_clearance_m: f64::NAN,
            min_object_clearance_m: f64::NAN,
            min_self_distance_m: f64::NAN,
            max_cost: f64::NAN,
            integral_cost: f64::NAN,
            length_rad: f64::NAN,
            tree_sizes,
            iterations,
            wall_ms,
        }
    }
}

/// The `planning` object of the report.
#[derive(Debug, Clone, Serialize)]
pub struct PlanningReport {
    #[serde(flatten)]
    pub result: PathReport,
    pub joint_names: Vec<String>,
    /// Object hypotheses in the cost.
    pub hypotheses: usize,
    /// Pairs of robot body groups tested for self-collision.
    pub self_collision_pairs: usize,
    /// Pre-grasp configuration (chain values), when the approach could be built.
    pub pregrasp: Option<Vec<f64>>,
    /// Index of the grasp candidate planned to (see [`choose_grasp`]).
    pub grasp_candidate: Option<usize>,
    /// Better-ranked candidates passed over because their approach is not feasible.
    pub passed_over: Vec<PassedOver>,
    /// The RRT-Connect baseline on the same problem.
    pub baseline: Option<PathReport>,
    /// The whole stage: choosing the grasp, the approach, T-RRT and the baseline (the flattened
    /// `wall_ms` is the T-RRT search's own).
    #[serde(rename = "stage_wall_ms")]
    pub wall_ms: f64,
}

/// The straight approach, pre-grasp first and grasp last (chain values), or why there is none.
fn approach(
    search: &Search,
    field: &CostField,
    grasp: &CandidateReport,
    grasp_q: &[f64],
    params: &PlanningParams,
) -> Result<Vec<Vec<f64>>, String> {
    let s = field.setup();
    let ik = IkParams { restarts: 0, max_iterations: 100, ..Default::default() };
    let dir = nalgebra::Vector3::from(grasp.candidate.approach);
    let n = (params.pregrasp_distance_m / params.approach_step_m).ceil().max(1.0) as usize;
    let mut walk = vec![grasp_q.to_vec()];
    for k in 1..=n {
        let back = params.pregrasp_distance_m * k as f64 / n as f64;
        let mut hand = grasp.candidate.pose;
        hand.translation.vector -= dir * back;
        let target = hand * s.mount.inverse();
        let prev = search.full(walk.last().expect("non-empty"));
        let r = solve_ik(&s.robot, &s.chain, &s.base, &nalgebra::Isometry3::identity(), &target, &prev, &ik, 0)
            .map_err(|e| crate::report::chain(&e))?;
        if !r.success {
            return Err(format!("no straight approach: IK fails {:.0} mm back from the grasp", back * 1e3));
        }
        walk.push(s.chain.values(&r.q));
    }
    let clear = |x: &[f64], _enough: f64| field.obstacle_clearance(&search.full(x));
    let cl: Vec<f64> = walk.iter().map(|x| clear(x, f64::INFINITY)).collect();
    if cl[0] <= 0.0 {
        return Err("the grasp configuration collides with an obstacle or the robot itself".into());
    }
    for (w, c) in walk.windows(2).zip(cl.windows(2)) {
        if !search.segment_free_with(&w[0], c[0], &w[1], c[1], &clear) {
            return Err("the straight approach collides with an obstacle or the robot itself".into());
        }
    }
    walk.reverse();
    Ok(walk)
}

/// Runs one planner from `start` to the pre-grasp and appends the approach.
fn plan_one(
    field: &CostField,
    params: &PlanningParams,
    algorithm: Algorithm,
    start: &[f64],
    approach: &[Vec<f64>],
    seed: u64,
    ctl: &Control,
) -> PathReport {
    let t0 = Instant::now();
    let mut search = Search::new(field, &params.search, algorithm).with_control(ctl);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let res = search.run(start, &approach[0], &mut rng);
    let ms = |t: Instant| t.elapsed().as_secs_f64() * 1e3;
    if !res.success {
        return PathReport::failed(res.reason.unwrap_or_default(), res.tree_sizes, res.iterations, ms(t0));
    }
    let cost_aware = algorithm == Algorithm::BiTrrt;
    let Some(short) =
        shortcut(&search, &res.path, params.shortcut_step_rad, params.shortcut_iterations, cost_aware, &mut rng)
    else {
        return PathReport::failed("a path point is in collision".into(), res.tree_sizes, res.iterations, ms(t0));
    };
    let free = resample(&short, params.output_step_rad);
    let s = field.setup();
    let mut cost = Vec::new();
    let (mut min_clear, mut min_obj, mut min_own) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    for x in &free {
        let d = field.distances(&search.full(x));
        cost.push(field.cost_of(&d));
        min_clear = d.obstacles.iter().chain(&d.hypotheses).copied().fold(min_clear, f64::min);
        min_obj = min_obj.min(d.hypotheses.iter().copied().fold(f64::INFINITY, f64::min));
        min_own = min_own.min(d.own);
    }
    let free_costs: Vec<f64> = cost.iter().map(|c| c.unwrap_or(f64::INFINITY)).collect();
    let (max_cost, integral_cost) = profile(&free, &free_costs);
    let approach_start = free.len() - 1;
    let mut path = free.clone();
    path.extend(approach.iter().skip(1).cloned());
    for x in &approach[1..] {
        let d = field.distances(&search.full(x));
        cost.push(field.cost_of(&d));
        min_own = min_own.min(d.own);
    }
    let end_effector = path
        .iter()
        .map(|x| {
            let p = (s.robot.forward(&s.base, &search.full(x))[s.chain.tip] * s.mount).translation.vector;
            [p.x, p.y, p.z]
        })
        .collect();
    PathReport {
        success: true,
        reason: None,
        length_rad: length(&free),
        path,
        approach_start,
        end_effector,
        cost,
        min_clearance_m: min_clear,
        min_object_clearance_m: min_obj,
        min_self_distance_m: min_own,
        max_cost,
        integral_cost,
        tree_sizes: res.tree_sizes,
        iterations: res.iterations,
        wall_ms: ms(t0),
    }
}

/// The report when no grasp was kept: nothing to reach.
pub fn no_grasp(field: &CostField, grasp: &GraspReport) -> PlanningReport {
    let s = field.setup();
    let why = if grasp.candidates.iter().any(|c| c.status.is_ok()) {
        "no kept grasp candidate succeeds on any pose hypothesis (every score is 0): nothing worth reaching"
    } else {
        "no grasp candidate was kept: nothing to reach"
    };
    PlanningReport {
        result: PathReport::failed(why.into(), [0, 0], 0, 0.0),
        joint_names: s.chain.dofs.iter().map(|&d| s.robot.joints[d].name.clone()).collect(),
        hypotheses: field.hypotheses.len(),
        self_collision_pairs: field.self_collision_pairs(),
        pregrasp: None,
        grasp_candidate: None,
        passed_over: Vec::new(),
        baseline: None,
        wall_ms: 0.0,
    }
}

/// A grasp candidate that [`choose_grasp`] passed over, and why.
#[derive(Debug, Clone, Serialize)]
pub struct PassedOver {
    pub candidate: usize,
    pub reason: String,
}

/// The kept candidates of `grasp` that score above 0, in rank order
/// ([`crate::grasp::ranking::rank_order`]: the first is `grasp.best`).
pub fn ranked(grasp: &GraspReport) -> Vec<usize> {
    crate::grasp::ranking::rank_order(&grasp.candidates)
}

/// Why a grasp has no usable straight approach, with the pre-grasp when it could be built.
struct NoApproach {
    why: String,
    pregrasp: Option<Vec<f64>>,
}

/// The straight approach to `grasp` (pre-grasp first), or why there is none.
fn checked_approach(
    search: &Search,
    field: &CostField,
    grasp: &CandidateReport,
    params: &PlanningParams,
) -> Result<Vec<Vec<f64>>, NoApproach> {
    let Some(grasp_q) = grasp.ik.as_ref().filter(|_| grasp.status.is_ok()) else {
        return Err(NoApproach { why: format!("the grasp cannot be reached: {}", grasp.status), pregrasp: None });
    };
    let a = approach(search, field, grasp, grasp_q, params).map_err(|why| NoApproach { why, pregrasp: None })?;
    if search.evaluate(&a[0]).is_none() {
        let why = "the pre-grasp configuration (the goal of the search) is in collision".to_string();
        return Err(NoApproach { why, pregrasp: Some(a[0].clone()) });
    }
    Ok(a)
}

/// Whether a kept candidate's grasp configuration, straight approach and pre-grasp are free of
/// obstacles and of self-collision (what [`choose_grasp`] checks), or why not.
pub fn check_approach(field: &CostField, grasp: &CandidateReport, params: &PlanningParams) -> Result<(), String> {
    let search = Search::new(field, &params.search, Algorithm::BiTrrt);
    checked_approach(&search, field, grasp, params).map(|_| ()).map_err(|e| e.why)
}

/// The best-ranked kept candidate whose grasp configuration, straight approach and pre-grasp are
/// free of obstacles and of self-collision — the checks [`plan_reach`] makes before searching —
/// (`None` when none is), and the better-ranked ones passed over.
pub fn choose_grasp(
    field: &CostField,
    grasp: &GraspReport,
    params: &PlanningParams,
) -> (Option<usize>, Vec<PassedOver>) {
    choose_in_order(field, grasp, &ranked(grasp), params)
}

/// [`choose_grasp`] over the kept candidates in a given `order` (e.g. a strategy's own ranking
/// with its ties broken at random).
pub fn choose_in_order(
    field: &CostField,
    grasp: &GraspReport,
    order: &[usize],
    params: &PlanningParams,
) -> (Option<usize>, Vec<PassedOver>) {
    let (chosen, passed) = first_reachable_in(field, grasp, order, params);
    (chosen.map(|(i, _)| i), passed)
}

/// A candidate index and its checked straight approach (pre-grasp first).
type Reachable = (usize, Vec<Vec<f64>>);

/// [`choose_grasp`] with the chosen candidate's approach, so that planning need not build it again.
fn first_reachable(
    field: &CostField,
    grasp: &GraspReport,
    params: &PlanningParams,
) -> (Option<Reachable>, Vec<PassedOver>) {
    first_reachable_in(field, grasp, &ranked(grasp), params)
}

/// [`first_reachable`] over the candidates in `order`.
fn first_reachable_in(
    field: &CostField,
    grasp: &GraspReport,
    order: &[usize],
    params: &PlanningParams,
) -> (Option<Reachable>, Vec<PassedOver>) {
    let search = Search::new(field, &params.search, Algorithm::BiTrrt);
    let mut passed = Vec::new();
    for &i in order {
        match checked_approach(&search, field, &grasp.candidates[i], params) {
            Ok(approach) => return (Some((i, approach)), passed),
            Err(e) => passed.push(PassedOver { candidate: i, reason: e.why }),
        }
    }
    (None, passed)
}

/// Chooses the grasp ([`choose_grasp`]) and plans the reach to it; when no candidate passes the
/// checks, plans to the best-scored one, whose failure the report then explains.
pub fn plan_ranked(
    field: &CostField,
    grasp: &GraspReport,
    params: &PlanningParams,
    seed: u64,
) -> Result<PlanningReport, ParamError> {
    plan_ranked_ctl(field, grasp, params, seed, &Control::default()).map_err(|e| match e {
        StageFailure::Param(p) => p,
        // A default control is never cancelled.
        StageFailure::Cancelled => ParamError::new("planning", "cancelled", "an uncancelled run"),
    })
}

/// [`plan_ranked`] under a [`Control`]: progress every 256 search iterations, cancellation
/// checked every iteration.
pub fn plan_ranked_ctl(
    field: &CostField,
    grasp: &GraspReport,
    params: &PlanningParams,
    seed: u64,
    ctl: &Control,
) -> Result<PlanningReport, StageFailure> {
    params.validate()?;
    let t0 = Instant::now();
    let mut report = match first_reachable(field, grasp, params) {
        (Some((target, approach)), passed_over) => {
            let mut r = plan_from(field, params, Ok(approach), seed, t0, ctl);
            r.grasp_candidate = Some(target);
            r.passed_over = passed_over;
            r
        }
        (None, _) => match grasp.best {
            Some(best) => {
                let search = Search::new(field, &params.search, Algorithm::BiTrrt);
                let mut r = plan_from(
                    field,
                    params,
                    checked_approach(&search, field, &grasp.candidates[best], params),
                    seed,
                    t0,
                    ctl,
                );
                r.grasp_candidate = Some(best);
                r
            }
            None => return Ok(no_grasp(field, grasp)),
        },
    };
    ctl.check()?;
    // The stage's time includes choosing the grasp (the path's own time is `result.wall_ms`).
    report.wall_ms = t0.elapsed().as_secs_f64() * 1e3;
    Ok(report)
}

/// Plans the reach to `grasp` (a kept candidate with its IK solution) on `field`.
pub fn plan_reach(
    field: &CostField,
    grasp: &CandidateReport,
    params: &PlanningParams,
    seed: u64,
) -> Result<PlanningReport, ParamError> {
    params.validate()?;
    let t0 = Instant::now();
    let search = Search::new(field, &params.search, Algorithm::BiTrrt);
    Ok(plan_from(field, params, checked_approach(&search, field, grasp, params), seed, t0, &Control::default()))
}

/// The search from the start to the pre-grasp of a checked `approach` (or the report of why
/// there is none), T-RRT and the optional baseline; `t0` starts the stage's clock.
fn plan_from(
    field: &CostField,
    params: &PlanningParams,
    approach: Result<Vec<Vec<f64>>, NoApproach>,
    seed: u64,
    t0: Instant,
    ctl: &Control,
) -> PlanningReport {
    let s = field.setup();
    let joint_names = s.chain.dofs.iter().map(|&d| s.robot.joints[d].name.clone()).collect();
    let start = s.chain.values(&s.start);
    let report = |result: PathReport, pregrasp: Option<Vec<f64>>, baseline: Option<PathReport>| PlanningReport {
        result,
        joint_names,
        hypotheses: field.hypotheses.len(),
        self_collision_pairs: field.self_collision_pairs(),
        pregrasp,
        grasp_candidate: None,
        passed_over: Vec::new(),
        baseline,
        wall_ms: t0.elapsed().as_secs_f64() * 1e3,
    };
    let approach = match approach {
        Ok(a) => a,
        Err(e) => return report(PathReport::failed(e.why, [0, 0], 0, 0.0), e.pregrasp, None),
    };
    let main =
        plan_one(field, params, Algorithm::BiTrrt, &start, &approach, derive_seed(seed, stage_seed::PLANNING, 0), ctl);
    let baseline = params.baseline.then(|| {
        plan_one(
            field,
            params,
            Algorithm::RrtConnect,
            &start,
            &approach,
            derive_seed(seed, stage_seed::PLANNING, 1),
            ctl,
        )
    });
    report(main, Some(approach[0].clone()), baseline)
}
