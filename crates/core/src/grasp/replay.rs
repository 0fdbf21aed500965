//! A grasp written so that it can be replayed in another simulator (MuJoCo, pybullet, Isaac) and
//! our success test checked against theirs: the palm's world pose, the hand's joint values open
//! and where the closing stopped, every contact, and the object's pose before and after the
//! closing (a coupled hand may push it). Joint values are keyed by the URDF's joint names (rad
//! or m); poses as everywhere in the reports ([`crate::report::PoseJson`]).

use super::hand::{GraspOutcome, HandModel};
use crate::math::Pose;
use crate::report::PoseJson;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One contact: where (world, m) and the direction the finger pushes (world unit vector, into
/// the object).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactJson {
    pub finger: String,
    pub point: [f64; 3],
    pub normal: [f64; 3],
}

/// Everything needed to replay one closing of the hand.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspReplay {
    /// Pose of the hand's palm link (world).
    pub palm_link: String,
    pub palm_pose: PoseJson,
    /// The object's pose the hand closed on, and where it ended (pushed by coupled fingers).
    pub object_pose: PoseJson,
    pub object_pose_after: PoseJson,
    /// The hand's moving joints (mimic joints included) open and where the closing stopped.
    pub joints_open: BTreeMap<String, f64>,
    pub joints_at_contact: BTreeMap<String, f64>,
    /// Per finger (named by its first joint): the closing parameter at its contact, or `None`
    /// when it touched nothing; the finger it stopped on instead of the object.
    pub finger_t: BTreeMap<String, Option<f64>>,
    pub contacts: Vec<ContactJson>,
    /// How far coupled fingers pushed the object (m).
    pub push_m: f64,
    /// The success test's verdict and, on failure, why.
    pub success: bool,
    pub reason: Option<String>,
    pub force_closure: Option<super::ForceClosure>,
}

impl GraspReplay {
    /// The record of `outcome`, the hand closed at `palm` on an object at `object_pose`.
    pub fn new(hand: &HandModel, palm: &Pose, object_pose: &Pose, outcome: &GraspOutcome) -> Self {
        let moving: Vec<usize> = hand.fingers.iter().flat_map(|f| f.joints.iter().copied()).collect();
        let named = |q: &[f64]| -> BTreeMap<String, f64> {
            moving.iter().map(|&j| (hand.robot.joints[j].name.clone(), q[j])).collect()
        };
        let mut contacts = Vec::new();
        let mut finger_t = BTreeMap::new();
        for (f, c) in hand.fingers.iter().zip(&outcome.fingers) {
            finger_t.insert(f.name.clone(), c.as_ref().map(|c| c.t));
            for k in c.iter().flat_map(|c| &c.contacts) {
                contacts.push(ContactJson {
                    finger: f.name.clone(),
                    point: [k.point.x, k.point.y, k.point.z],
                    normal: [k.normal.x, k.normal.y, k.normal.z],
                });
            }
        }
        Self {
            palm_link: hand.robot.links[hand.palm].name.clone(),
            palm_pose: PoseJson::from(palm),
            object_pose: PoseJson::from(object_pose),
            object_pose_after: PoseJson::from(&outcome.object_pose),
            joints_open: named(&hand.q_open),
            joints_at_contact: named(&outcome.q_final),
            finger_t,
            contacts,
            push_m: outcome.push_m,
            success: outcome.success,
            reason: outcome.reason.clone(),
            force_closure: outcome.force_closure,
        }
    }
}
