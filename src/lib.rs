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
//!              grasp        (§4.1, Eq. 7–8: candidates, finger closing, force closure, scores)
//!                    │ best grasp + its IK configuration
//!                    ▼
//!              planning     (§4.2, Eq. 9–10: bidirectional T-RRT, RRT-Connect baseline)
//!                    │
//!                    ▼
//!              report (JSON / CSV)    render (wgpu: captures, stereo and 3-D figures)
//! ```
//!
//! The example of the pose distribution of a ball from eight points is in `posegrasp_core`'s
//! documentation.
//!
//! Everything but [`render`] and [`app`] is the pure, deterministic core, the `posegrasp-core`
//! crate (in `crates/core`), re-exported here: it has no GPU or UI code and does not depend on
//! wgpu, winit or egui. A scene's seed
//! fixes every random draw, and parallel work derives its random streams from that seed per task,
//! so results do not depend on the number of threads.

pub use posegrasp_core::*;

pub mod app;
pub mod render;
