//! Perception: pinhole cameras, the stereo rig, its calibration ([`calibration`]), and two ways to
//! a cloud — the paper's §5.1 chain on a pair of images ([`segment`]: the object's mask from a
//! rectangle; [`stereo`]: features matched along epipolar lines and triangulated), and the
//! simulated sensor ([`stereo_sim`]), which picks feature points on the textured, visible part of
//! the object, projects them into both cameras, perturbs the pixels and triangulates them back,
//! so that its cloud has the error structure of a real stereo rig (depth error ≫ lateral error).

pub mod calibration;
pub mod camera;
pub mod segment;
pub mod stereo;
pub mod stereo_sim;

pub use camera::{Camera, Intrinsics, StereoRig};
pub use stereo_sim::{simulate_stereo_cloud, SensorParams, SensorSource, SimulatedCloud};
