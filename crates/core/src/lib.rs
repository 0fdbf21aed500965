//! # posegrasp-core
//!
//! The pure, deterministic core of posegrasp: everything but the renderer and the workbench,
//! which live in the `posegrasp` package beside it (it re-exports this crate, so
//! `posegrasp::estimation` is `posegrasp_core::estimation`).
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
//!              report (JSON / CSV)    (the renderer, in the `posegrasp` package: captures, figures)
//! ```
//!
//! ## Example: the pose distribution of a ball from eight points
//!
//! ```
//! use nalgebra::Vector3;
//! use posegrasp_core::estimation::{scaling_series, ScalingSeriesParams};
//! use posegrasp_core::geometry::{ObjectModel, Shape};
//!
//! let ball = ObjectModel::new(Shape::Sphere { radius: 0.03 });
//! let centre = Vector3::new(0.3, 0.0, 0.03);
//! let eye = Vector3::new(0.0, 0.0, 0.2);
//! // Eight points on the cap of the ball that faces the sensor.
//! let towards_eye = (eye - centre).normalize();
//! let side = towards_eye.cross(&Vector3::z()).normalize();
//! let up = side.cross(&towards_eye);
//! let cloud: Vec<Vector3<f64>> = (0..8)
//!     .map(|k| {
//!         let a = k as f64 * std::f64::consts::TAU / 8.0;
//!         centre + (towards_eye * 0.8 + (side * a.cos() + up * a.sin()) * 0.6).normalize() * 0.03
//!     })
//!     .collect();
//! let est = scaling_series(&cloud, &ball, Some(eye), &ScalingSeriesParams::default(), 7, None).unwrap();
//! let total: f64 = est.particles.iter().map(|p| p.weight).sum();
//! assert!((total - 1.0).abs() < 1e-9);
//! let best = est.particles[est.most_likely].pose.translation.vector;
//! assert!((best - centre).norm() < 0.005, "centre found within 5 mm");
//! ```
//!
//! This crate has no GPU or UI code: it does not depend on wgpu, winit or egui, so its tests
//! build without them. A scene's seed
//! fixes every random draw, and parallel work derives its random streams from that seed per task,
//! so results do not depend on the number of threads.

/// The repository's folder: the bundled `assets/`, `scenes/` and `tests/data/` are under it.
pub const ROOT: &str = env!("POSEGRASP_ROOT");

pub mod analysis;
pub mod control;
pub mod estimation;
pub mod experiment;
pub mod geometry;
pub mod grasp;
pub mod heldout;
pub mod math;
pub mod nbv;
pub mod params;
pub mod perception;
pub mod pipeline;
pub mod planning;
pub mod plots;
pub mod report;
pub mod robot;
pub mod scene;
