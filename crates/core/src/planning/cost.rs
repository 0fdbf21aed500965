//! The cost of Eq. 10 over the robot's configuration space:
//! cost(q) = max( max over known obstacles of 1/d(robot(q), obstacle),
//!                Σᵢ p(Xᵢ)/d(robot(q), object(Xᵢ)) ),
//! where Xᵢ are the object's pose hypotheses with their probabilities.
//!
//! How it works: the robot is every collision shape moved by the chain — the links below the
//! chain's first joint (torso, arm, and what rides on them such as the head), except what hangs
//! below the chain's tip, which the mounted hand replaces — plus the hand's own shapes at its open
//! configuration. For a configuration q, forward kinematics places them and the distance from the
//! robot to a shape is the exact smallest distance over the robot's shapes (parry3d, see
//! [`collision`](crate::robot::collision)). A distance of 0 is a collision: the configuration is invalid
//! and has no cost. The hypotheses are the particles merged into weighted representatives,
//! heaviest first, until `weight_share` of the weight is covered (at most `max_hypotheses`), as for
//! grasp ranking. Distances are floored at `min_distance_m` so the cost stays finite.
//!
//! The robot also must not collide with itself: the links' groups of bodies (and the hand's) are
//! tested pairwise as [`self_collision`](super::self_collision) describes, and a configuration
//! where two of them touch is invalid too (self-collision is not part of Eq. 10's cost). The hand
//! rides open: the planner moves the arm, not the fingers.
//!
//! [`CostField::motion_bound`] gives, for a straight joint-space segment, a bound on how far any
//! robot point can move along it (each joint's lever arm times its change); the planner uses it to
//! certify whole segments collision-free from the clearance at their ends. The clearance is the
//! smallest distance to the obstacles and hypotheses and half the self-distance, since two robot
//! points can approach each other by twice the bound.

use super::self_collision::SelfCollision;
use crate::estimation::Particle;
use crate::geometry::ObjectModel;
use crate::grasp::ranking::{representative_hypotheses, Hypothesis, MERGE_RADIUS_DEG, MERGE_RADIUS_M};
use crate::grasp::GraspSetup;
use crate::math::Pose;
use crate::params::{count_in_range, in_range_open_low, ParamError};
use crate::robot::collision::{min_distance, min_distance_up_to, object_shape, Body, Placed, Target};
use crate::robot::model::JointKind;
use serde::{Deserialize, Serialize};

/// Parameters of the cost field (part of `[planning]` in a scene).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CostParams {
    /// Share of the particle weight the object hypotheses must cover.
    pub weight_share: f64,
    /// Most object hypotheses in the cost.
    pub max_hypotheses: usize,
    /// Distances below this count as this (m).
    pub min_distance_m: f64,
}

impl Default for CostParams {
    fn default() -> Self {
        Self { weight_share: 0.9, max_hypotheses: 30, min_distance_m: 1e-3 }
    }
}

impl CostParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        in_range_open_low("planning.cost.weight_share", self.weight_share, 0.0, 1.0)?;
        count_in_range("planning.cost.max_hypotheses", self.max_hypotheses, 1, 100_000)?;
        in_range_open_low("planning.cost.min_distance_m", self.min_distance_m, 0.0, 1.0)?;
        Ok(())
    }
}

/// The distances behind one cost evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Distances {
    /// Smallest distance to each known obstacle (m; 0: collision).
    pub obstacles: Vec<f64>,
    /// Smallest distance to the object at each hypothesis (m; 0: collision).
    pub hypotheses: Vec<f64>,
    /// Smallest distance between the robot's own checked bodies (m; 0: self-collision; ∞ when
    /// no pair is checked).
    pub own: f64,
}

impl Distances {
    /// The clearance that certifies segments: the smallest distance to an obstacle or hypothesis,
    /// and half the self-distance.
    pub fn clearance(&self) -> f64 {
        self.obstacles.iter().chain(&self.hypotheses).copied().fold(0.5 * self.own, f64::min)
    }
}

/// Eq. 10 for one robot, its hand, the obstacles and the object's hypotheses.
#[derive(Clone)]
pub struct CostField {
    setup: GraspSetup,
    /// Robot links moved by the chain, with their bodies.
    arm: Vec<(usize, Vec<Body>)>,
    /// The open hand's bodies in the palm frame.
    hand: Vec<Body>,
    /// Robot links the chain does not move, with their bodies (self-collision only).
    fixed: Vec<(usize, Vec<Body>)>,
    /// How many of [`Self::placed`]'s bodies move (the arm's and the hand's, placed first).
    moving: usize,
    obstacles: Vec<Target>,
    targets: Vec<Target>,
    pub hypotheses: Vec<Hypothesis>,
    params: CostParams,
    /// Per chain dof, a bound on the distance of any robot point from its axis (m; 1 for slides).
    levers: Vec<f64>,
    /// The pairs of body groups (`arm`'s links, the hand, `fixed`'s links) tested for
    /// self-collision.
    own: SelfCollision,
}

impl std::fmt::Debug for CostField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CostField").field("hypotheses", &self.hypotheses).field("params", &self.params).finish()
    }
}

impl CostField {
    /// Builds the field; the table of `setup` is the known obstacle (more can be added).
    pub fn new(
        setup: &GraspSetup,
        object: &ObjectModel,
        particles: &[Particle],
        params: &CostParams,
    ) -> Result<Self, ParamError> {
        params.validate()?;
        let robot = &setup.robot;
        let chain = &setup.chain;
        let below_tip: Vec<usize> = robot.subtree_joints(chain.tip).iter().map(|&j| robot.joints[j].child).collect();
        let first = chain.joints.first().map(|&j| robot.joints[j].child).unwrap_or(chain.tip);
        let mut moved = vec![first];
        moved.extend(robot.subtree_joints(first).iter().map(|&j| robot.joints[j].child));
        let all = robot.collision_bodies().map_err(|e| {
            ParamError::new("robot collision", crate::report::chain(&e), "a readable mesh with a convex hull")
        })?;
        let mut arm = Vec::new();
        for &l in moved.iter().filter(|l| !below_tip.contains(l)) {
            if !all[l].is_empty() {
                arm.push((l, all[l].clone()));
            }
        }
        // The links the chain does not move (e.g. the hips): only the self-collision test sees
        // them.
        let mut fixed = Vec::new();
        for l in (0..robot.links.len()).filter(|l| !moved.contains(l)) {
            if !all[l].is_empty() {
                fixed.push((l, all[l].clone()));
            }
        }
        let hand_poses = setup.hand.robot.forward_from(setup.hand.palm, &Pose::identity(), &setup.hand.q_open);
        let mut hand = Vec::new();
        for &l in setup.hand.links() {
            if let Some(p) = hand_poses[l] {
                for b in setup.hand.link_bodies(l) {
                    hand.push(Body { local: p * b.local, ..b.clone() });
                }
            }
        }
        let (hypotheses, _) = representative_hypotheses(
            particles,
            params.weight_share,
            params.max_hypotheses,
            MERGE_RADIUS_M,
            MERGE_RADIUS_DEG.to_radians(),
        );
        let shape = object_shape(object);
        let targets = hypotheses.iter().map(|h| Target::new(object, &shape, &h.pose)).collect();
        let obstacles = setup.table.iter().map(|(m, p)| Target::new(m, &object_shape(m), p)).collect::<Vec<Target>>();
        let levers = Self::lever_bounds(setup, &arm, &hand);
        // The groups in the order of `placed`: each arm link, the hand (riding on the tip), then
        // the links the chain does not move.
        let sizes = arm.iter().map(|(l, b)| (*l, b.len())).chain([(chain.tip, hand.len())]);
        let mut groups: Vec<(usize, std::ops::Range<usize>)> = Vec::new();
        for (l, n) in sizes.chain(fixed.iter().map(|(l, b)| (*l, b.len()))) {
            let start = groups.last().map_or(0, |g| g.1.end);
            groups.push((l, start..start + n));
        }
        let moving = groups[arm.len()].1.end;
        let placed = Self::place(setup, &arm, &hand, &fixed, &setup.start);
        let own = SelfCollision::new(robot, &groups, &placed, &chain.dofs);
        Ok(Self {
            setup: setup.clone(),
            arm,
            hand,
            fixed,
            moving,
            obstacles,
            targets,
            hypotheses,
            params: params.clone(),
            levers,
            own,
        })
    }

    /// Number of pairs of body groups tested for self-collision.
    pub fn self_collision_pairs(&self) -> usize {
        self.own.pairs()
    }

    /// Per chain dof, the farthest any robot body can be from that joint's origin
    /// ([`crate::robot::RobotModel::reach_below`] over the arm's bodies, and the hand past the chain's tip):
    /// conservative, pose-free. The hand's fingers are bounded the same way
    /// (`HandModel::speed_bound`).
    fn lever_bounds(setup: &GraspSetup, arm: &[(usize, Vec<Body>)], hand: &[Body]) -> Vec<f64> {
        let robot = &setup.robot;
        let chain = &setup.chain;
        let reach = |b: &Body| b.local.translation.vector.norm() + b.radius;
        // The farthest arm body of link l from its frame (the links below the tip are replaced by
        // the hand, which is bounded apart).
        let arm_radius =
            |l: usize| arm.iter().filter(|(al, _)| *al == l).flat_map(|(_, b)| b.iter().map(reach)).fold(0.0, f64::max);
        let hand_reach = setup.mount.translation.vector.norm() + hand.iter().map(reach).fold(0.0, f64::max);
        let mut levers = Vec::new();
        for (i, &j) in chain.joints.iter().enumerate() {
            if !chain.dofs.contains(&j) {
                continue;
            }
            if robot.joints[j].kind == JointKind::Prismatic {
                levers.push(1.0);
                continue;
            }
            // Every link the joint carries (the chain below it and what hangs off it), and the
            // hand at the end of the chain.
            let along: f64 =
                chain.joints.iter().skip(i + 1).map(|&jk| robot.joints[jk].origin.translation.vector.norm()).sum();
            levers.push(robot.reach_below(j, arm_radius).max(along + hand_reach));
        }
        levers
    }

    /// Adds a known obstacle.
    pub fn add_obstacle(&mut self, model: ObjectModel, pose: Pose) {
        self.obstacles.push(Target::new(&model, &object_shape(&model), &pose));
    }

    /// The setup the field was built for.
    pub fn setup(&self) -> &GraspSetup {
        &self.setup
    }

    /// Bound on how far any robot point moves along the straight segment between chain vectors
    /// `a` and `b` (m).
    pub fn motion_bound(&self, a: &[f64], b: &[f64]) -> f64 {
        self.levers.iter().zip(a.iter().zip(b)).map(|(r, (x, y))| r * (x - y).abs()).sum()
    }

    /// The robot's bodies placed at configuration `q` (a full joint vector): the arm's, the
    /// hand's, then those of the links the chain does not move.
    fn placed(&self, q: &[f64]) -> Vec<Placed> {
        Self::place(&self.setup, &self.arm, &self.hand, &self.fixed, q)
    }

    fn place(
        s: &GraspSetup,
        arm: &[(usize, Vec<Body>)],
        hand: &[Body],
        fixed: &[(usize, Vec<Body>)],
        q: &[f64],
    ) -> Vec<Placed> {
        let poses = s.robot.forward(&s.base, q);
        let on_links = |groups: &[(usize, Vec<Body>)]| -> Vec<Placed> {
            groups
                .iter()
                .flat_map(|(l, bs)| bs.iter().map(|b| Placed::new(b, &poses[*l])).collect::<Vec<_>>())
                .collect()
        };
        let palm = poses[s.chain.tip] * s.mount;
        let mut out = on_links(arm);
        out.extend(hand.iter().map(|b| Placed::new(b, &palm)));
        out.extend(on_links(fixed));
        out
    }

    /// The distances at configuration `q` (a full joint vector).
    pub fn distances(&self, q: &[f64]) -> Distances {
        let placed = self.placed(q);
        let bodies = &placed[..self.moving];
        Distances {
            obstacles: self.obstacles.iter().map(|t| min_distance(bodies, t, 0.0)).collect(),
            hypotheses: self.targets.iter().map(|t| min_distance(bodies, t, 0.0)).collect(),
            own: self.own.distance(&placed),
        }
    }

    /// The certifying clearance at `q` (see [`Distances::clearance`]; 0 in collision): exact up
    /// to `enough`, and some lower bound of at least `enough` once the bounding spheres show the
    /// clearance is that large (certifying a segment needs no more).
    pub fn clearance(&self, q: &[f64], enough: f64) -> f64 {
        let placed = self.placed(q);
        let mut best = 0.5 * self.own.distance(&placed);
        for t in self.obstacles.iter().chain(&self.targets) {
            if best <= 0.0 {
                break;
            }
            best = best.min(min_distance_up_to(&placed[..self.moving], t, enough.min(best)));
        }
        best
    }

    /// The certifying clearance restricted to the obstacles and the robot itself (the approach
    /// to the grasp ignores the hypotheses).
    pub fn obstacle_clearance(&self, q: &[f64]) -> f64 {
        let placed = self.placed(q);
        let own = 0.5 * self.own.distance(&placed);
        self.obstacles.iter().map(|t| min_distance(&placed[..self.moving], t, 0.0)).fold(own, f64::min)
    }

    /// Eq. 10 from distances; `None` when any distance is 0 (collision, self-collision included).
    pub fn cost_of(&self, d: &Distances) -> Option<f64> {
        if d.own <= 0.0 || d.obstacles.iter().chain(&d.hypotheses).any(|&x| x <= 0.0) {
            return None;
        }
        let floor = |x: f64| x.max(self.params.min_distance_m);
        let obstacle = d.obstacles.iter().map(|&x| 1.0 / floor(x)).fold(0.0, f64::max);
        let object: f64 = self.hypotheses.iter().zip(&d.hypotheses).map(|(h, &x)| h.weight / floor(x)).sum();
        Some(obstacle.max(object))
    }

    /// Eq. 10 at configuration `q`; `None` in collision.
    pub fn cost(&self, q: &[f64]) -> Option<f64> {
        self.cost_of(&self.distances(q))
    }
}
