//! The cost of Eq. 10 over the robot's configuration space:
//! cost(q) = max( max over known obstacles of 1/d(robot(q), obstacle),
//!                Σᵢ p(Xᵢ)/d(robot(q), object(Xᵢ)) ),
//! where Xᵢ are the object's pose hypotheses with their probabilities.
//!
//! How it works: the collision shapes of the links moved by the arm chain and of the hand are
//! sampled into surface points once; for a configuration q, forward kinematics places them, and
//! the distance from the robot to a shape is the smallest signed distance of those points to it
//! (exact for the analytic shapes, up to the sample spacing for the robot's surfaces). A negative
//! distance is a collision: the configuration is invalid and has no cost. The hypotheses are the
//! particles merged into weighted representatives, heaviest first, until `weight_share` of the
//! weight is covered (at most `max_hypotheses`), as for grasp ranking. Distances are floored at
//! `min_distance_m` so the cost stays finite at contact.

use crate::estimation::Particle;
use crate::geometry::ObjectModel;
use crate::grasp::hand::sample_shape;
use crate::grasp::ranking::{representative_hypotheses, Hypothesis};
use crate::grasp::GraspSetup;
use crate::math::Pose;
use crate::params::{count_in_range, in_range_open_low, ParamError};
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// Parameters of the cost field (`[planning]` in a scene, later).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CostParams {
    /// Share of the particle weight the object hypotheses must cover.
    pub weight_share: f64,
    /// Most object hypotheses in the cost.
    pub max_hypotheses: usize,
    /// Spacing of the robot's surface samples (m).
    pub sample_spacing_m: f64,
    /// Distances below this count as this (m).
    pub min_distance_m: f64,
}

impl Default for CostParams {
    fn default() -> Self {
        Self { weight_share: 0.9, max_hypotheses: 30, sample_spacing_m: 0.01, min_distance_m: 1e-3 }
    }
}

impl CostParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        in_range_open_low("planning.weight_share", self.weight_share, 0.0, 1.0)?;
        count_in_range("planning.max_hypotheses", self.max_hypotheses, 1, 100_000)?;
        in_range_open_low("planning.sample_spacing_m", self.sample_spacing_m, 1e-4, 0.5)?;
        in_range_open_low("planning.min_distance_m", self.min_distance_m, 0.0, 1.0)?;
        Ok(())
    }
}

/// The distances behind one cost evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Distances {
    /// Smallest distance to each known obstacle (m; negative: collision).
    pub obstacles: Vec<f64>,
    /// Smallest distance to the object at each hypothesis (m; negative: collision).
    pub hypotheses: Vec<f64>,
}

/// Surface samples of one robot part with a sphere around them.
#[derive(Debug, Clone)]
struct SampleGroup {
    points: Vec<Vector3<f64>>,
    centre: Vector3<f64>,
    radius: f64,
}

impl SampleGroup {
    fn new(points: Vec<Vector3<f64>>) -> Self {
        let (centre, radius) = crate::math::bounding_sphere(&points);
        Self { points, centre, radius }
    }

    fn moved(&self, pose: &Pose) -> Self {
        Self {
            points: self.points.iter().map(|p| (pose * Point3::from(*p)).coords).collect(),
            centre: (pose * Point3::from(self.centre)).coords,
            radius: self.radius,
        }
    }
}

/// Eq. 10 for one robot, its hand, the obstacles and the object's hypotheses.
#[derive(Debug, Clone)]
pub struct CostField {
    setup: GraspSetup,
    /// Links moved by the chain with their samples (link frame).
    arm: Vec<(usize, SampleGroup)>,
    obstacles: Vec<(ObjectModel, Pose)>,
    object: ObjectModel,
    pub hypotheses: Vec<Hypothesis>,
    params: CostParams,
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
        let mut arm = Vec::new();
        for &j in &setup.chain.joints {
            let l = robot.joints[j].child;
            let pts: Vec<Vector3<f64>> = robot.links[l]
                .collisions
                .iter()
                .flat_map(|g| sample_shape(&g.shape, &g.origin, params.sample_spacing_m))
                .collect();
            if !pts.is_empty() {
                arm.push((l, SampleGroup::new(pts)));
            }
        }
        let (hypotheses, _) =
            representative_hypotheses(particles, params.weight_share, params.max_hypotheses, 0.003, 1f64.to_radians());
        Ok(Self {
            setup: setup.clone(),
            arm,
            obstacles: setup.table.iter().cloned().collect(),
            object: object.clone(),
            hypotheses,
            params: params.clone(),
        })
    }

    /// Adds a known obstacle.
    pub fn add_obstacle(&mut self, model: ObjectModel, pose: Pose) {
        self.obstacles.push((model, pose));
    }

    /// The robot's samples at configuration `q`, in groups (one per arm link, one for the open
    /// hand), each with a bounding sphere (world centre, radius).
    fn robot_groups(&self, q: &[f64]) -> Vec<SampleGroup> {
        let s = &self.setup;
        let poses = s.robot.forward(&s.base, q);
        let mut groups: Vec<SampleGroup> = self.arm.iter().map(|(l, g)| g.moved(&poses[*l])).collect();
        let palm = poses[s.chain.tip] * s.mount;
        let hand_poses = s.hand.robot.forward_from(s.hand.palm, &palm, &s.hand.q_open);
        let hand: Vec<Vector3<f64>> = s.hand.sample_points(&hand_poses).collect();
        if !hand.is_empty() {
            groups.push(SampleGroup::new(hand));
        }
        groups
    }

    /// World positions of the robot's samples (arm links and the open hand) at configuration `q`.
    pub fn robot_points(&self, q: &[f64]) -> Vec<Vector3<f64>> {
        self.robot_groups(q).into_iter().flat_map(|g| g.points).collect()
    }

    /// Smallest signed distance of the groups' samples to a shape, nearest sphere first; once a
    /// group's sphere is farther than the best so far, none of the rest can be nearer.
    fn min_distance(groups: &[SampleGroup], model: &ObjectModel, pose: &Pose) -> f64 {
        let reach = model.shape.bounding_radius();
        let mut order: Vec<(f64, usize)> = groups
            .iter()
            .enumerate()
            .map(|(i, g)| ((g.centre - pose.translation.vector).norm() - reach - g.radius, i))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut best = f64::INFINITY;
        for (gap, i) in order {
            if gap >= best {
                break;
            }
            let pts = &groups[i].points;
            for w in pts {
                best = best.min(model.signed_distance(&pose.inverse_transform_point(&Point3::from(*w)).coords).0);
            }
        }
        best
    }

    /// The distances at configuration `q`.
    pub fn distances(&self, q: &[f64]) -> Distances {
        let groups = self.robot_groups(q);
        Distances {
            obstacles: self.obstacles.iter().map(|(m, p)| Self::min_distance(&groups, m, p)).collect(),
            hypotheses: self.hypotheses.iter().map(|h| Self::min_distance(&groups, &self.object, &h.pose)).collect(),
        }
    }

    /// Eq. 10 from distances; `None` when any distance is negative (collision).
    pub fn cost_of(&self, d: &Distances) -> Option<f64> {
        if d.obstacles.iter().chain(&d.hypotheses).any(|&x| x < 0.0) {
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
