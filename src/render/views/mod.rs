//! From a scene and a run's outputs to frames: the stereo captures (stage 1), the stereo view
//! with the particles reprojected, and the 3-D views (the paper's Fig. 2–7, 13–20).
//!
//! How it works: [`SceneGraphics`] tessellates once what a scene draws — the object model, the
//! table, every robot link's `<visual>` elements and the open hand. A capture renders the table
//! and the textured object (textured only inside the scene's `texture_min`/`texture_max` box, as
//! the simulated sensor assumes) from one of the scene's cameras with its exact intrinsics, one
//! sample per pixel, and keeps the depth. The stereo view draws a capture as background, the
//! object's contour at its true pose in red (the boundary of its silhouette mask, found on the
//! CPU), each particle's frame coloured by likelihood from red (low) to blue (high), and the
//! measured points. The 3-D view draws the table, the robot (at its start configuration, or a
//! fraction of the way along a planned path by joint-space arc length, its palm marked), the
//! object at its true pose and (translucent) at its most likely pose, the cloud, the particles as
//! frames, the principal axes of positions (3σ) and orientations, the 3σ position ellipsoid, the
//! grasp candidates as hand ghosts coloured by score (the best one opaque), and the reaching
//! path: palm trail and robot ghosts along it — each a switch of [`Layers`](super::layers::Layers),
//! each view with its own defaults. A colour bar (red → blue) is painted in a corner.
//!
//! Files: `graphics` (the tessellated scene), `frame3d` (the 3-D frame and its layers), `figures`
//! (captures, silhouettes, the stereo view, images), `paint` (what is painted on images after).

use crate::analysis::Analysis;
use crate::estimation::Particle;
use crate::grasp::GraspReport;
use crate::planning::PlanningReport;
use nalgebra::Vector3;

mod figures;
mod frame3d;
mod graphics;
mod paint;

pub use crate::render::layers::View;
pub use figures::{write_depth_png, Figure3d, Figures, RenderedCaptures, StereoBase};
use frame3d::*;
pub use frame3d::{
    drawn_grasps, followed_path, frame_3d, likelihood_levels, robot_along_path, view_camera, PALM_BEAD_M,
};
pub use graphics::SceneGraphics;
use graphics::*;
use paint::*;
pub use paint::{colour_bar_svg, paint_colour_bar, paint_mask_outline, side_by_side};

/// Which camera of the rig.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Eye {
    Left,
    Right,
}

/// What a run produced, as the views need it (any part may be missing).
#[derive(Debug, Clone, Copy, Default)]
pub struct RunView<'a> {
    pub particles: &'a [Particle],
    pub most_likely: Option<usize>,
    pub cloud: &'a [Vector3<f64>],
    /// Each measured point's noise covariance (world frame, m²), where the sensor gives one.
    pub cloud_covariance: Option<&'a [nalgebra::Matrix3<f64>]>,
    pub analysis: Option<&'a Analysis>,
    pub grasp: Option<&'a GraspReport>,
    pub planning: Option<&'a PlanningReport>,
    /// The grasp drawn solid when given (a selection), instead of the one planning reached for.
    pub selected_grasp: Option<usize>,
    /// `source = "images"`: the pair and its matches (the stereo view shows them).
    pub images: Option<&'a crate::pipeline::images::ImageCloud>,
}

impl<'a> RunView<'a> {
    /// A whole run (report, estimate, analysis, measured cloud), nothing selected, no images.
    pub fn of_run(
        report: &'a crate::pipeline::RunReport,
        est: &'a crate::estimation::Estimate,
        an: &'a Analysis,
        cloud: &'a [Vector3<f64>],
    ) -> Self {
        Self {
            particles: &est.particles,
            most_likely: Some(est.most_likely),
            cloud,
            cloud_covariance: None,
            analysis: Some(an),
            grasp: Some(&report.grasp),
            planning: report.planning.as_ref(),
            selected_grasp: None,
            images: None,
        }
    }
}
