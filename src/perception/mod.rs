//! Perception: pinhole cameras, the stereo rig, triangulation and the simulated stereo sensor.
//!
//! Until features are matched in rendered images, [`stereo_sim`] stands in for the paper's §5.1
//! chain: it picks feature points on the textured, visible part of the object, projects them into
//! both cameras, perturbs the pixels and triangulates them back, so the cloud carries the error
//! structure of a real stereo rig (depth error ≫ lateral error).

pub mod camera;
pub mod stereo_sim;

pub use camera::{Camera, Intrinsics, StereoRig};
pub use stereo_sim::{simulate_stereo_cloud, SensorParams, SimulatedCloud};
