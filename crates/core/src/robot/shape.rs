//! The geometry of a URDF link's `<visual>` and `<collision>` elements, as read: a primitive's
//! dimensions or a mesh's resolved path and scale, placed in the link frame. The renderer
//! tessellates them, `collision` turns them into parry shapes, the hand samples their surfaces.

use crate::math::Pose;
use serde::Serialize;
use std::path::PathBuf;

/// Shape of a visual or collision element.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ShapeSpec {
    Box { size: [f64; 3] },
    Cylinder { radius: f64, length: f64 },
    Capsule { radius: f64, length: f64 },
    Sphere { radius: f64 },
    Mesh { path: PathBuf, scale: [f64; 3] },
}

/// A visual or collision element of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometrySpec {
    /// Pose in the link frame.
    pub origin: Pose,
    pub shape: ShapeSpec,
}
