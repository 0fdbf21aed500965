//! The `[render]` section of a scene: the figures' size, framing, backend and particle style.

use crate::params::ParamError;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// `[render]`: how figures are made (framing defaults fit what each view shows).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RenderSpec {
    /// Write the figure set with `posegrasp run`.
    pub figures: bool,
    /// Width of the 3-D figures (pixels).
    pub width: u32,
    /// Height of the 3-D figures (pixels).
    pub height: u32,
    /// Vertical field of view of the 3-D views (degrees).
    pub fov_y_deg: f64,
    /// Direction from the framed centre towards the eye (world); default front-right, above.
    pub view_from: Option<[f64; 3]>,
    /// A fixed eye instead of the automatic framing (world, m; with `look_at`, or neither).
    pub eye: Option<[f64; 3]>,
    /// The point the fixed eye looks at (world, m; with `eye`).
    pub look_at: Option<[f64; 3]>,
    /// `gl`, `vulkan` or `all`; default `WGPU_BACKEND`, else all.
    pub backend: Option<Backend>,
    /// How particles are drawn: `frames`, `ghosts` (translucent copies of the object),
    /// `wireframe` (the object's edges) or `points` (their positions).
    pub particles: ParticleStyle,
}

/// The graphics API to render with: a scene's `[render] backend` (`gl`, `vulkan`, `all`) or
/// `--backend` (which also takes `gles`, `opengl` and `vk`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// OpenGL (ES) through EGL: Mesa's llvmpipe on a machine without a GPU.
    Gl,
    /// Vulkan: lavapipe on a machine without a GPU.
    Vulkan,
    /// Whichever adapter either offers.
    All,
}

impl std::str::FromStr for Backend {
    type Err = ParamError;

    fn from_str(s: &str) -> Result<Self, ParamError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "gl" | "gles" | "opengl" => Ok(Backend::Gl),
            "vulkan" | "vk" => Ok(Backend::Vulkan),
            "all" => Ok(Backend::All),
            _ => Err(ParamError::new("backend", s, "gl, vulkan or all")),
        }
    }
}

/// How the views draw each particle, coloured by its likelihood.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ParticleStyle {
    /// Its frame: three short axes.
    #[default]
    Frames,
    /// A translucent copy of the object.
    Ghosts,
    /// The object's feature edges.
    Wireframe,
    /// A dot at its position.
    Points,
}

impl ParticleStyle {
    pub const ALL: [ParticleStyle; 4] = [Self::Frames, Self::Ghosts, Self::Wireframe, Self::Points];

    /// The name the scene file uses.
    pub fn name(self) -> &'static str {
        match self {
            Self::Frames => "frames",
            Self::Ghosts => "ghosts",
            Self::Wireframe => "wireframe",
            Self::Points => "points",
        }
    }
}

impl Default for RenderSpec {
    fn default() -> Self {
        Self {
            figures: true,
            width: 1280,
            height: 720,
            fov_y_deg: 35.0,
            view_from: None,
            eye: None,
            look_at: None,
            backend: None,
            particles: ParticleStyle::Frames,
        }
    }
}

impl RenderSpec {
    pub fn validate(&self) -> Result<(), ParamError> {
        crate::params::count_in_range("render.width", self.width as usize, 16, 8192)?;
        crate::params::count_in_range("render.height", self.height as usize, 16, 8192)?;
        crate::params::in_range_open_low("render.fov_y_deg", self.fov_y_deg, 1.0, 170.0)?;
        for (name, v) in
            [("render.view_from", &self.view_from), ("render.eye", &self.eye), ("render.look_at", &self.look_at)]
        {
            if let Some(v) = v {
                crate::params::finite_vec(name, v)?;
            }
        }
        if let Some(v) = self.view_from {
            if Vector3::from(v).norm() < 1e-9 {
                return Err(ParamError::new("render.view_from", format!("{v:?}"), "a non-zero direction"));
            }
        }
        if self.eye.is_some() != self.look_at.is_some() {
            return Err(ParamError::new("render.eye", format!("{:?}", self.eye), "given together with render.look_at"));
        }
        if let (Some(e), Some(t)) = (self.eye, self.look_at) {
            if (Vector3::from(e) - Vector3::from(t)).norm() < 1e-9 {
                return Err(ParamError::new("render.look_at", format!("{t:?}"), "a point other than render.eye"));
            }
        }
        Ok(())
    }
}
