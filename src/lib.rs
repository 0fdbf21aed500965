//! # posegrasp
//!
//! Grasp planning for objects localized from uncertain point cloud data, after Saut, Ivaldi,
//! Sahbani and Bidaud, *Robotics and Autonomous Systems* 62(12), 2014.
//!
//! ```text
//!  scene.toml ──► perception (simulated stereo sensor, or a point file)
//!                    │ point cloud (world frame)
//!                    ▼
//!              estimation::scaling_series   (§3, Eq. 1–6, Alg. 2, App. A)
//!                    │ weighted particles on SE(3)
//!                    ▼
//!              analysis                      (§3.3: clusters, symmetry merge, PCA, verdict)
//!              estimation::icp               (§5.2 baseline: one pose)
//!                    │
//!                    ▼
//!              report (JSON / CSV)
//! ```
//!
//! Everything in this crate is the pure, deterministic core: no GPU or UI code. A scene's seed
//! fixes every random draw, and parallel work derives its random streams from that seed per task,
//! so results do not depend on the number of threads.

pub mod analysis;
pub mod estimation;
pub mod geometry;
pub mod grasp;
pub mod math;
pub mod params;
pub mod perception;
pub mod pipeline;
pub mod report;
pub mod robot;
pub mod scene;
