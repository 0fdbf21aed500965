//! Robots from URDF: the kinematic tree, forward kinematics of every link, chains with their
//! geometric Jacobian, and damped-least-squares inverse kinematics (paper §4.1.1, Buss 2004).

pub mod collision;
pub mod ik;
pub mod model;
pub mod report;
pub mod search;
pub mod shape;

pub use ik::{solve_ik, IkParams, IkResult};
pub use model::{Chain, JointKind, RobotError, RobotModel};
pub use search::MeshSearch;
pub use shape::{GeometrySpec, ShapeSpec};
