//! The `#[repr(C)]` structures shared with the shaders, all in one place. Field order and
//! alignment match the WGSL declarations in `shaders/`.

use bytemuck::{Pod, Zeroable};

/// Per-frame uniforms (`Globals` in every shader).
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub struct Globals {
    pub view_proj: [[f32; 4]; 4],
    /// Camera centre (w unused).
    pub eye: [f32; 4],
    /// Direction towards the light (w: ambient share).
    pub light_dir: [f32; 4],
    /// Viewport width, height in pixels (z, w unused).
    pub viewport: [f32; 4],
}

/// A mesh vertex (model frame).
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

/// One placed copy of a mesh.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub struct MeshInstance {
    /// Model → world, column-major.
    pub model: [[f32; 4]; 4],
    /// Linear RGB and opacity.
    pub colour: [f32; 4],
    /// Textured region (model frame): lower corner, w = 1 when textured.
    pub tex_min: [f32; 4],
    /// Upper corner, w = texture repeats per metre.
    pub tex_max: [f32; 4],
}

/// A screen-space point sprite.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub struct PointInstance {
    pub position: [f32; 3],
    /// Diameter in pixels.
    pub size_px: f32,
    pub colour: [f32; 4],
}

/// A line vertex (model frame of its instance).
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub struct LineVertex {
    pub position: [f32; 3],
    pub colour: [f32; 4],
}

/// One placed copy of a line set (a coordinate frame, an outline); its colour multiplies the
/// vertices' colours.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub struct LineInstance {
    pub model: [[f32; 4]; 4],
    pub colour: [f32; 4],
}

pub const IDENTITY: [[f32; 4]; 4] =
    [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
