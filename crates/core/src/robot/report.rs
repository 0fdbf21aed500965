//! The robot as `posegrasp robot` prints it: joints, limits and link poses at a configuration.

use super::model::{JointKind, RobotModel};
use super::shape::ShapeSpec;
use crate::math::Pose;
use serde::Serialize;

/// A joint as printed by `posegrasp robot`.
#[derive(Debug, Clone, Serialize)]
pub struct JointReport {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: JointKind,
    pub parent: String,
    pub child: String,
    pub axis: [f64; 3],
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub value: f64,
    pub mimic: Option<String>,
}

/// A link as printed by `posegrasp robot`.
#[derive(Debug, Clone, Serialize)]
pub struct LinkReport {
    pub name: String,
    pub pose: crate::report::PoseJson,
    pub visuals: Vec<ShapeSpec>,
    pub collisions: Vec<ShapeSpec>,
}

/// Robot description at a configuration.
#[derive(Debug, Clone, Serialize)]
pub struct RobotReport {
    pub name: String,
    pub root: String,
    pub dof: usize,
    pub joints: Vec<JointReport>,
    pub links: Vec<LinkReport>,
}

/// Describes `robot` at configuration `q` with link poses `poses` (from [`RobotModel::forward`]).
pub fn describe(robot: &RobotModel, q: &[f64], poses: &[Pose]) -> RobotReport {
    let finite = |x: f64| x.is_finite().then_some(x);
    RobotReport {
        name: robot.name.clone(),
        root: robot.links[robot.root].name.clone(),
        dof: robot.joints.iter().filter(|j| j.kind != JointKind::Fixed && j.mimic.is_none()).count(),
        joints: robot
            .joints
            .iter()
            .zip(q)
            .map(|(j, &v)| JointReport {
                name: j.name.clone(),
                kind: j.kind,
                parent: robot.links[j.parent].name.clone(),
                child: robot.links[j.child].name.clone(),
                axis: j.axis.into_inner().into(),
                lower: if j.kind == JointKind::Fixed { None } else { finite(j.lower) },
                upper: if j.kind == JointKind::Fixed { None } else { finite(j.upper) },
                value: v,
                mimic: j.mimic.map(|(m, _, _)| robot.joints[m].name.clone()),
            })
            .collect(),
        links: robot
            .links
            .iter()
            .zip(poses)
            .map(|(l, p)| LinkReport {
                name: l.name.clone(),
                pose: crate::report::PoseJson::from(p),
                visuals: l.visuals.iter().map(|g| g.shape.clone()).collect(),
                collisions: l.collisions.iter().map(|g| g.shape.clone()).collect(),
            })
            .collect(),
    }
}
