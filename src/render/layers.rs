//! Which picture of a run ([`View`]), what a 3-D view draws — one switch per layer (the
//! workbench's layer toggles) — and the set each of the paper's views draws by default (the
//! figures of `posegrasp render` and `run`).

use super::context::RenderError;
pub use crate::scene::ParticleStyle;

/// Which picture of a run (`render --view`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum View {
    /// Left and right images side by side, with the overlays.
    Stereo,
    /// The left camera's image with the overlays.
    Left,
    /// The right camera's image with the overlays.
    Right,
    /// The whole scene.
    #[value(name = "3d", alias = "overview")]
    Overview,
    /// Close-up of the particles, principal axes and ellipsoid.
    Particles,
    /// Close-up of the grasp candidates.
    Grasps,
    /// The robot and its reaching path.
    Path,
}

impl View {
    /// The view named `s` (as `render --view` takes it).
    pub fn parse(s: &str) -> Result<Self, RenderError> {
        <Self as clap::ValueEnum>::from_str(s, false).map_err(|_| {
            RenderError::Invalid(format!(
                "view '{s}': allowed stereo, left, right, 3d (overview), particles, grasps, path"
            ))
        })
    }
}

/// Which grasp candidates are drawn as ghosts (the chosen one is always drawn, solid).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GraspSet {
    /// Every candidate: the kept ones coloured by score, the rejected ones faint grey.
    All,
    /// The kept candidates (status ok).
    Feasible,
    /// The best `n` kept candidates.
    Top(usize),
}

/// The layers of a 3-D view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layers {
    pub table: bool,
    /// The robot: at its start configuration, or `robot_at` of the way along a planned path.
    pub robot: bool,
    /// Where along the planned path the robot is drawn, by joint-space arc length: 0 the start
    /// configuration, 1 the grasp (the path playback). Above 0 the palm is marked with a bead;
    /// without a successful path the robot stays at the start.
    pub robot_at: f64,
    /// The path `robot_at` follows: the RRT-Connect baseline's instead of T-RRT's.
    pub robot_on_baseline: bool,
    /// The object at its true pose (textured), or see-through so that the particles inside show.
    pub true_pose: bool,
    pub true_see_through: bool,
    /// The measured points, drawn `cloud_px` pixels wide.
    pub cloud: bool,
    pub cloud_px: f32,
    /// Each measured point's 2σ noise ellipsoid, from its own covariance (stereo points: long
    /// along the viewing ray), where the sensor gives one.
    pub noise_ellipsoids: bool,
    /// The particles, coloured by likelihood; their frames are `particle_size` object radii long.
    pub particles: Option<ParticleStyle>,
    pub particle_size: f64,
    /// The most likely particle's pose (a green ghost) and the mean pose (a violet ghost).
    pub most_likely: bool,
    pub mean_pose: bool,
    /// The 3σ position ellipsoid, the ±3σ principal axes of positions and the orientation axes.
    pub ellipsoid: bool,
    pub position_axes: bool,
    pub orientation_axes: bool,
    /// The grasp candidates as hand ghosts coloured by score, and the chosen one's approach line.
    pub grasps: Option<GraspSet>,
    pub approach: bool,
    /// The palm trails of T-RRT (blue) and of the RRT-Connect baseline (orange).
    pub trrt: bool,
    pub rrt_connect: bool,
    /// Translucent arms at five configurations along the T-RRT path.
    pub arm_ghosts: bool,
}

impl Layers {
    /// Every layer off (sizes at their defaults: 7 px points, frames 0.2 object radii).
    pub const NONE: Self = Self {
        table: false,
        robot: false,
        robot_at: 0.0,
        robot_on_baseline: false,
        true_pose: false,
        true_see_through: false,
        cloud: false,
        cloud_px: 7.0,
        noise_ellipsoids: false,
        particles: None,
        particle_size: 0.2,
        most_likely: false,
        mean_pose: false,
        ellipsoid: false,
        position_axes: false,
        orientation_axes: false,
        grasps: None,
        approach: false,
        trrt: false,
        rrt_connect: false,
        arm_ghosts: false,
    };

    /// What `view` draws, particles drawn as `style`.
    pub fn of_view(view: View, style: ParticleStyle) -> Self {
        // Every view: the table, the true pose, the cloud and the most likely pose.
        let base = Self { table: true, true_pose: true, cloud: true, most_likely: true, ..Self::NONE };
        let analysis = Self { ellipsoid: true, position_axes: true, orientation_axes: true, ..base };
        match view {
            View::Overview => Self {
                robot: true,
                cloud_px: 4.0,
                particles: Some(style),
                grasps: Some(GraspSet::Top(6)),
                approach: true,
                trrt: true,
                rrt_connect: true,
                ..analysis
            },
            View::Particles => Self { true_see_through: true, particles: Some(style), particle_size: 0.3, ..analysis },
            View::Grasps => Self { grasps: Some(GraspSet::All), approach: true, ..base },
            View::Path => Self { robot: true, trrt: true, rrt_connect: true, arm_ghosts: true, ..base },
            // The stereo views draw the particles (a quarter radius) and the cloud.
            View::Stereo | View::Left | View::Right => {
                Self { cloud_px: 5.0, particles: Some(style), particle_size: 0.25, ..base }
            }
        }
    }
}
