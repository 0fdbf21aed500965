//! JSON and CSV export. A pose is written `{"position":[x,y,z], "rotation":{"w","x","y","z"}}`
//! (metres, unit quaternion) and maps object (model-file) coordinates to world coordinates.

use crate::math::Pose;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize, Serializer};

/// A unit quaternion as written in reports.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct QuatJson {
    pub w: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// A pose as written in reports.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseJson {
    pub position: [f64; 3],
    pub rotation: QuatJson,
}

impl From<&Pose> for PoseJson {
    fn from(p: &Pose) -> Self {
        let q = p.rotation;
        let t = p.translation.vector;
        PoseJson { position: [t.x, t.y, t.z], rotation: QuatJson { w: q.w, x: q.i, y: q.j, z: q.k } }
    }
}

impl PoseJson {
    /// Back to a pose (the quaternion is normalised).
    pub fn to_pose(&self) -> Pose {
        let r = self.rotation;
        crate::math::pose(
            Vector3::from(self.position),
            UnitQuaternion::from_quaternion(Quaternion::new(r.w, r.x, r.y, r.z)),
        )
    }
}

/// serde helper: serialises a [`Pose`] as a [`PoseJson`].
pub fn serialize_pose<S: Serializer>(p: &Pose, s: S) -> Result<S::Ok, S::Error> {
    PoseJson::from(p).serialize(s)
}

/// Milliseconds since `t`.
pub fn ms_since(t: std::time::Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// An error and its causes, outermost first, joined by ": ". Our errors' messages leave their
/// source out (it is returned by [`std::error::Error::source`]), so each is said once; a foreign
/// error that writes its source into its message as well (the `image` crate's) is not repeated.
/// This is how every front end shows an error.
pub fn chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let said = c.to_string();
        if !text.contains(&said) {
            text.push_str(": ");
            text.push_str(&said);
        }
        cause = c.source();
    }
    text
}

/// [`chain`] as a method of every error: `e.chained()`.
pub trait Chained {
    /// The error and its causes, outermost first, joined by ": ".
    fn chained(&self) -> String;
}

impl<E: std::error::Error + 'static> Chained for E {
    fn chained(&self) -> String {
        chain(self)
    }
}
