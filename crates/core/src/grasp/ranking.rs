//! Robust grasp ranking (paper §4.1, Eq. 7–8).
//!
//! How it works: candidate hand poses ([`super::candidates`]) are built around the most likely
//! object pose (its twist about a continuous symmetry axis chosen along the world axes). A candidate is dropped, with the reason, when the open hand at that pose reaches
//! into the table, when damped-least-squares IK of the arm chain cannot place the hand there, or
//! when the arm at the IK configuration reaches into the table (collision shapes sampled into
//! points, tested against the table box). Each kept candidate is scored by Eq. 7,
//! p(S | T) = Σᵢ p(Xᵢ) p(S | T, Xᵢ), with the binary success of Eq. 8 from the finger-closing
//! simulation ([`super::hand`]) on each pose hypothesis Xᵢ. The hypotheses are the particles
//! merged into representatives (poses within `merge_radius_m` / `merge_radius_deg` of a heavier
//! one add their weight to it — the final particle set comes in tight clumps of M around each
//! neighbourhood centre), heaviest first until `weight_share` of the weight is covered or
//! `max_hypotheses` are taken; their weights are renormalised. Candidates are evaluated in
//! parallel (rayon); each IK draws from its own seeded stream, so results do not depend on the
//! thread count.

use super::candidates::{candidate_poses, Candidate, HandFrame};
use super::hand::{sample_shape, HandModel, HandParams};
use crate::control::{Control, StageFailure};
use crate::estimation::Particle;
use crate::geometry::{ObjectModel, Shape};
use crate::math::{derive_seed, rotation_angle, stage_seed, Pose};
use crate::params::{count_in_range, in_range, in_range_open_low, ParamError};
use crate::robot::{solve_ik, Chain, IkParams, RobotModel};
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Grasp-ranking parameters (`[grasp]` in a scene).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GraspParams {
    /// Hand orientations about each approach direction.
    pub rolls: usize,
    /// Offset of the candidate poses along the object's main axes (m).
    pub offset_m: f64,
    /// Gap between the palm face and the object's extent along the approach (m).
    pub standoff_m: f64,
    /// Share of the particle weight the hypotheses must cover.
    pub weight_share: f64,
    /// Most pose hypotheses scored.
    pub max_hypotheses: usize,
    /// Particles this close to a heavier one are merged into it: position (m) …
    pub merge_radius_m: f64,
    /// … and orientation (degrees).
    pub merge_radius_deg: f64,
    /// Closing simulation and success test.
    pub hand: HandParams,
    /// Inverse kinematics.
    pub ik: IkParams,
}

impl Default for GraspParams {
    fn default() -> Self {
        Self {
            rolls: 4,
            offset_m: 0.01,
            standoff_m: 0.005,
            weight_share: 0.99,
            max_hypotheses: 150,
            merge_radius_m: MERGE_RADIUS_M,
            merge_radius_deg: MERGE_RADIUS_DEG,
            hand: HandParams { closing_steps: 20, ..Default::default() },
            ik: IkParams { restarts: 8, ..Default::default() },
        }
    }
}

impl GraspParams {
    /// The weighted hypotheses Eq. 7 scores over (the candidates' `outcomes` are on these, in
    /// this order), and the particle weight they cover.
    pub fn hypotheses(&self, particles: &[Particle]) -> (Vec<Hypothesis>, f64) {
        representative_hypotheses(
            particles,
            self.weight_share,
            self.max_hypotheses,
            self.merge_radius_m,
            self.merge_radius_deg.to_radians(),
        )
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        count_in_range("grasp.rolls", self.rolls, 1, 64)?;
        in_range("grasp.offset_m", self.offset_m, 0.0, 1.0)?;
        in_range("grasp.standoff_m", self.standoff_m, 0.0, 1.0)?;
        in_range_open_low("grasp.weight_share", self.weight_share, 0.0, 1.0)?;
        count_in_range("grasp.max_hypotheses", self.max_hypotheses, 1, 1_000_000)?;
        in_range("grasp.merge_radius_m", self.merge_radius_m, 0.0, 1.0)?;
        in_range("grasp.merge_radius_deg", self.merge_radius_deg, 0.0, 180.0)?;
        self.hand.validate()?;
        self.ik.validate()
    }
}

/// The default merge of particles into hypotheses (ranking's `grasp.merge_radius_*`; the planning
/// cost field merges with these): poses within 3 mm and 1° of a heavier representative join it.
pub const MERGE_RADIUS_M: f64 = 0.003;
pub const MERGE_RADIUS_DEG: f64 = 1.0;

/// A weighted pose hypothesis scored by Eq. 7.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hypothesis {
    pub pose: Pose,
    pub weight: f64,
}

/// Merges particles into weighted representatives (heaviest first) covering `share` of the weight.
pub fn representative_hypotheses(
    particles: &[Particle],
    share: f64,
    max: usize,
    radius_m: f64,
    radius_rad: f64,
) -> (Vec<Hypothesis>, f64) {
    let mut order: Vec<usize> = (0..particles.len()).collect();
    order.sort_by(|&a, &b| particles[b].weight.total_cmp(&particles[a].weight).then(a.cmp(&b)));
    let mut reps: Vec<Hypothesis> = Vec::new();
    let mut covered = 0.0;
    for i in order {
        if covered >= share {
            break;
        }
        let p = &particles[i];
        let near = reps.iter().position(|r| {
            (r.pose.translation.vector - p.pose.translation.vector).norm() <= radius_m
                && rotation_angle(&r.pose.rotation, &p.pose.rotation) <= radius_rad
        });
        match near {
            Some(r) => reps[r].weight += p.weight,
            None if reps.len() < max => reps.push(Hypothesis { pose: p.pose, weight: p.weight }),
            None => continue,
        }
        covered += p.weight;
    }
    let total: f64 = reps.iter().map(|r| r.weight).sum();
    reps.iter_mut().for_each(|r| r.weight /= total.max(1e-300));
    (reps, covered)
}

/// The robot, its arm chain and its hand, placed in the world.
#[derive(Debug, Clone)]
pub struct GraspSetup {
    pub robot: RobotModel,
    /// Pose of the robot's root link in the world.
    pub base: Pose,
    pub chain: Chain,
    /// Start configuration of the robot (IK starts here; other joints stay).
    pub start: Vec<f64>,
    pub hand: HandModel,
    /// Pose of the hand's palm frame in the chain's tip frame.
    pub mount: Pose,
    pub frame: HandFrame,
    /// The table (a box, world frame), if any.
    pub table: Option<(ObjectModel, Pose)>,
}

/// Whether a candidate is kept, or why it was dropped. In the report it is the string `"ok"` or
/// the reason.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub enum GraspStatus {
    Ok,
    Dropped(String),
}

impl GraspStatus {
    pub fn is_ok(&self) -> bool {
        *self == Self::Ok
    }

    /// As the report writes it.
    pub fn as_str(&self) -> &str {
        match self {
            Self::Ok => "ok",
            Self::Dropped(why) => why,
        }
    }
}

impl std::fmt::Display for GraspStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A status reads like its report string (`status == "ok"`).
impl PartialEq<&str> for GraspStatus {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl Serialize for GraspStatus {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for GraspStatus {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        Ok(if s == "ok" { Self::Ok } else { Self::Dropped(s) })
    }
}

/// Everything reported about one candidate.
#[derive(Debug, Clone, Serialize)]
pub struct CandidateReport {
    #[serde(flatten)]
    pub candidate: Candidate,
    /// Eq. 7 score (0 when dropped).
    pub score: f64,
    /// Kept, or why the candidate was dropped (`"ok"` or the reason in the report).
    pub status: GraspStatus,
    /// Success on each hypothesis (empty when dropped).
    pub outcomes: Vec<bool>,
    /// Why the grasp fails on each hypothesis (`None` where it succeeds; empty when dropped).
    pub failures: Vec<Option<String>>,
    /// Joint values of the chain (its actuated joints, in chain order) at the IK solution.
    pub ik: Option<Vec<f64>>,
}

/// The `grasp` object of the report.
#[derive(Debug, Clone, Serialize)]
pub struct GraspReport {
    pub candidates: Vec<CandidateReport>,
    /// Index of the best candidate (highest score; first on ties), if a kept one scores above 0.
    pub best: Option<usize>,
    /// What the user should know before trusting the ranking: every kept candidate at 0 (with
    /// the commonest reason), an object wider than the hand opens.
    pub warnings: Vec<String>,
    pub chain_joints: Vec<String>,
    /// Number of pose hypotheses scored and the particle weight they cover.
    pub hypotheses: usize,
    pub weight_covered: f64,
    pub wall_ms: f64,
}

fn below_table(points: impl Iterator<Item = Vector3<f64>>, table: &Option<(ObjectModel, Pose)>) -> bool {
    let Some((model, pose)) = table else { return false };
    points
        .into_iter()
        .any(|w| model.signed_distance_value(&pose.inverse_transform_point(&Point3::from(w)).coords) < 0.0)
}

/// Surface samples of every robot link's collision shapes (link frame), for the table test.
fn arm_samples(setup: &GraspSetup) -> Vec<Vec<Vector3<f64>>> {
    setup
        .robot
        .links
        .iter()
        .map(|l| l.collisions.iter().flat_map(|g| sample_shape(&g.shape, &g.origin, 0.01)).collect())
        .collect()
}

/// Whether the hand can be put at a candidate: the open hand clear of the table, the arm chain's
/// IK solved (from the stream `seed`), the arm clear of the table. The chain's joint values, or
/// the status that drops the candidate (with the IK solution when there is one).
type Feasibility = Result<Vec<f64>, (String, Option<Vec<f64>>)>;

fn feasibility(
    setup: &GraspSetup,
    robot_samples: &[Vec<Vector3<f64>>],
    cand: &Candidate,
    ik_params: &IkParams,
    seed: u64,
) -> Result<Feasibility, StageFailure> {
    let hand = &setup.hand;
    let open = hand.robot.forward_from(hand.palm, &cand.pose, &hand.q_open);
    if below_table(hand.sample_points(&open), &setup.table) {
        return Ok(Err(("the open hand collides with the table".into(), None)));
    }
    let target = cand.pose * setup.mount.inverse();
    let ik = solve_ik(
        &setup.robot,
        &setup.chain,
        &setup.base,
        &nalgebra::Isometry3::identity(),
        &target,
        &setup.start,
        ik_params,
        seed,
    )?;
    let chain_q = setup.chain.values(&ik.q);
    if !ik.success {
        return Ok(Err((format!("unreachable: {}", ik.reason.unwrap_or_default()), None)));
    }
    let poses = setup.robot.forward(&setup.base, &ik.q);
    let poses = &poses;
    let arm_points = setup
        .chain
        .joints
        .iter()
        .map(|&j| setup.robot.joints[j].child)
        .flat_map(|l| robot_samples[l].iter().map(move |s| (poses[l] * Point3::from(*s)).coords));
    if below_table(arm_points, &setup.table) {
        return Ok(Err(("the arm collides with the table".into(), Some(chain_q))));
    }
    Ok(Ok(chain_q))
}

/// The candidate hand poses around `pose`: [`candidate_poses`] in the frame of
/// [`super::candidates::candidate_frame`].
pub fn candidates_around(
    setup: &GraspSetup,
    object: &ObjectModel,
    pose: &Pose,
    params: &GraspParams,
) -> Vec<Candidate> {
    let frame = super::candidates::candidate_frame(pose, &object.symmetry);
    let half = object.shape.half_extents();
    candidate_poses(&frame, &half, &setup.frame, params.standoff_m, params.rolls, params.offset_m)
}

/// The grasp a planner that trusts one pose estimate would pick: the candidates built around
/// `pose` and scored on it alone (Eq. 8, success or not), taken by score with equal scores in the
/// order of `tie_key`, and the first that is kept (as [`rank_grasps`] would keep it, with the
/// same IK streams) and that `accept` takes. Equal to ranking every candidate with `pose` as the
/// only hypothesis and walking the kept ones in that order, but solves IK only until a grasp is
/// found. Returns its index among the candidates and its report.
pub fn first_single_pose_grasp(
    setup: &GraspSetup,
    object: &ObjectModel,
    pose: &Pose,
    params: &GraspParams,
    seed: u64,
    tie_key: impl Fn(usize) -> u64,
    mut accept: impl FnMut(&CandidateReport) -> bool,
) -> Result<Option<(usize, CandidateReport)>, StageFailure> {
    params.validate()?;
    let candidates = candidates_around(setup, object, pose, params);
    let (outcomes, reasons): (Vec<bool>, Vec<Option<String>>) = candidates
        .par_iter()
        .map(|c| setup.hand.close_with(&c.pose, object, pose, &params.hand, true).map(|o| (o.success, o.reason)))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .unzip();
    let mut order: Vec<usize> = (0..candidates.len()).collect();
    order.sort_by(|&a, &b| outcomes[b].cmp(&outcomes[a]).then(tie_key(a).cmp(&tie_key(b))));
    let robot_samples = arm_samples(setup);
    for k in order {
        let cand = &candidates[k];
        if let Ok(q) =
            feasibility(setup, &robot_samples, cand, &params.ik, derive_seed(seed, stage_seed::GRASP, k as u64))?
        {
            let report = CandidateReport {
                candidate: cand.clone(),
                score: if outcomes[k] { 1.0 } else { 0.0 },
                status: GraspStatus::Ok,
                outcomes: vec![outcomes[k]],
                failures: vec![reasons[k].clone()],
                ik: Some(q),
            };
            if accept(&report) {
                return Ok(Some((k, report)));
            }
        }
    }
    Ok(None)
}

/// Whether any candidate built around `pose` closes successfully on `pose` itself (reachability
/// aside): `None` if one does, else why not (the hand's opening when the object cannot fit, or
/// the commonest failure of the closing simulation).
pub fn cannot_grasp_at(
    setup: &GraspSetup,
    object: &ObjectModel,
    pose: &Pose,
    params: &GraspParams,
) -> Result<Option<String>, ParamError> {
    params.validate()?;
    let candidates = candidates_around(setup, object, pose, params);
    let outcomes: Vec<super::GraspOutcome> = candidates
        .par_iter()
        .map(|c| setup.hand.close_with(&c.pose, object, pose, &params.hand, true))
        .collect::<Result<_, _>>()?;
    if outcomes.iter().any(|o| o.success) {
        return Ok(None);
    }
    if let Some(w) = setup.hand.opening_warning(object) {
        return Ok(Some(w));
    }
    Ok(Some(format!(
        "none of the {} candidates closes successfully even on the true pose; commonest failure: {}",
        outcomes.len(),
        commonest(outcomes.iter().filter_map(|o| o.reason.as_deref())).unwrap_or_default()
    )))
}

/// Ranks the grasps of `object` given its particle set.
pub fn rank_grasps(
    setup: &GraspSetup,
    object: &ObjectModel,
    particles: &[Particle],
    most_likely: &Pose,
    params: &GraspParams,
    seed: u64,
) -> Result<GraspReport, ParamError> {
    rank_grasps_ctl(setup, object, particles, most_likely, params, seed, &Control::default()).map_err(|e| match e {
        StageFailure::Param(p) => p,
        // A default control is never cancelled.
        StageFailure::Cancelled => ParamError::new("grasp", "cancelled", "an uncancelled run"),
    })
}

/// [`rank_grasps`] under a [`Control`]: progress per candidate, cancellation checked before each.
pub fn rank_grasps_ctl(
    setup: &GraspSetup,
    object: &ObjectModel,
    particles: &[Particle],
    most_likely: &Pose,
    params: &GraspParams,
    seed: u64,
    ctl: &Control,
) -> Result<GraspReport, StageFailure> {
    let start = std::time::Instant::now();
    params.validate()?;
    let candidates = candidates_around(setup, object, most_likely, params);
    let (hyps, covered) = params.hypotheses(particles);
    let robot_samples = arm_samples(setup);
    let total = candidates.len();
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let reports: Vec<Result<CandidateReport, StageFailure>> = candidates
        .into_par_iter()
        .enumerate()
        .map(|(k, cand)| {
            if ctl.cancelled() {
                return Err(StageFailure::Cancelled);
            }
            let done = finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            ctl.progress(done as f64 / total as f64, &format!("candidate {done}/{total}"));
            let chain_q = match feasibility(
                setup,
                &robot_samples,
                &cand,
                &params.ik,
                derive_seed(seed, stage_seed::GRASP, k as u64),
            )? {
                Ok(q) => q,
                Err((status, ik)) => {
                    let status = GraspStatus::Dropped(status);
                    return Ok(CandidateReport {
                        candidate: cand,
                        score: 0.0,
                        status,
                        outcomes: vec![],
                        failures: vec![],
                        ik,
                    });
                }
            };
            let mut score = 0.0;
            let mut outcomes = Vec::with_capacity(hyps.len());
            let mut failures = Vec::with_capacity(hyps.len());
            for h in &hyps {
                let out = setup.hand.close_with(&cand.pose, object, &h.pose, &params.hand, true)?;
                if out.success {
                    score += h.weight;
                }
                outcomes.push(out.success);
                failures.push(out.reason);
            }
            Ok(CandidateReport {
                candidate: cand,
                score,
                status: GraspStatus::Ok,
                outcomes,
                failures,
                ik: Some(chain_q),
            })
        })
        .collect();
    let candidates: Vec<CandidateReport> = reports.into_iter().collect::<Result<_, _>>()?;
    let best = rank_order(&candidates).first().copied();
    let mut warnings = setup.hand.opening_warning(object).into_iter().collect::<Vec<_>>();
    if best.is_none() && candidates.iter().any(|c| c.status.is_ok()) {
        warnings.push(format!(
            "no kept candidate succeeds on any pose hypothesis (every score is 0; commonest failure: {})",
            commonest_failure(&candidates).unwrap_or_else(|| "none recorded".into())
        ));
    }
    Ok(GraspReport {
        candidates,
        best,
        warnings,
        chain_joints: setup.chain.dofs.iter().map(|&d| setup.robot.joints[d].name.clone()).collect(),
        hypotheses: hyps.len(),
        weight_covered: covered,
        wall_ms: start.elapsed().as_secs_f64() * 1e3,
    })
}

/// The kept candidates that score above 0, in rank order: Eq. 7 score decreasing, index on ties
/// (the first is the report's `best`). A grasp that fails on every hypothesis is never worth
/// reaching.
pub fn rank_order(candidates: &[CandidateReport]) -> Vec<usize> {
    let mut order: Vec<usize> =
        (0..candidates.len()).filter(|&i| candidates[i].status.is_ok() && candidates[i].score > 0.0).collect();
    order.sort_by(|&a, &b| candidates[b].score.total_cmp(&candidates[a].score).then(a.cmp(&b)));
    order
}

/// A failure reason with its numbers replaced by `…`, so that "pushed 5.1 mm" and "pushed 6.3 mm"
/// count as one kind of failure.
pub fn failure_kind(reason: &str) -> String {
    let mut out = String::with_capacity(reason.len());
    let (mut in_number, mut prev) = (false, ' ');
    for c in reason.chars() {
        // A number starts a word (names such as `joint1` keep their digits).
        let digit = if in_number {
            c.is_ascii_digit() || c == '.'
        } else {
            c.is_ascii_digit() && !prev.is_alphanumeric() && prev != '_'
        };
        if digit && !in_number {
            out.push('…');
        } else if !digit {
            out.push(c);
        }
        (in_number, prev) = (digit, c);
    }
    out
}

/// The commonest kind of per-hypothesis failure over the kept candidates ([`failure_kind`]) and
/// how often it occurs.
pub fn commonest_failure(candidates: &[CandidateReport]) -> Option<String> {
    let reasons = candidates.iter().filter(|c| c.status.is_ok()).flat_map(|c| c.failures.iter().flatten());
    commonest(reasons.map(String::as_str))
}

/// The kinds of `reasons` ([`failure_kind`]) with their counts, commonest first (equal counts
/// in the kinds' order).
pub fn failure_counts<'a>(reasons: impl Iterator<Item = &'a str>) -> Vec<(String, usize)> {
    let mut counts: std::collections::BTreeMap<String, usize> = Default::default();
    for why in reasons {
        *counts.entry(failure_kind(why)).or_default() += 1;
    }
    let mut counts: Vec<(String, usize)> = counts.into_iter().collect();
    counts.sort_by_key(|c| std::cmp::Reverse(c.1));
    counts
}

/// The commonest kind among `reasons` with its count, e.g. "the open hand … (12 of 30)".
fn commonest<'a>(reasons: impl Iterator<Item = &'a str>) -> Option<String> {
    let counts = failure_counts(reasons);
    let total: usize = counts.iter().map(|c| c.1).sum();
    counts.into_iter().next().map(|(k, n)| format!("{k} ({n} of {total})"))
}

/// A table box as an object model and its pose (top face at `top_z`).
pub fn table_box(top_z: f64, centre_xy: [f64; 2], size: [f64; 3]) -> (ObjectModel, Pose) {
    let model = ObjectModel::new(Shape::Box { half: Vector3::from(size) / 2.0 });
    let pose = crate::math::pose(
        Vector3::new(centre_xy[0], centre_xy[1], top_z - size[2] / 2.0),
        nalgebra::UnitQuaternion::identity(),
    );
    (model, pose)
}
