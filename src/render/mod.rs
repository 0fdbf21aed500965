//! The wgpu renderer (SPEC stages 1 and 8): one renderer per primitive — lit meshes
//! ([`mesh`]), point sprites ([`points`]), instanced lines and coordinate frames ([`lines`]), a
//! background image ([`image_quad`]) — with their WGSL in `shaders/`, drawn into an offscreen
//! target with a depth buffer (multisampled for figures) and read back into an
//! [`image::RgbaImage`]. The same [`Renderer`] serves a window's surface and the headless mode
//! used by `posegrasp render`, `posegrasp run`'s figures and the snapshot tests.
//!
//! [`views`] turns a scene and a run's outputs (plain data from the core stages) into
//! [`Frame`]s: the stereo captures with their depth (stage 1's input), the stereo view with the
//! particles reprojected, and the 3-D views, drawing the [`layers`] asked for. [`common`] holds
//! what the renderers share (shader sources, layouts, states, buffers). Only this module and the
//! workbench (`app`) import wgpu; the core does not.

pub mod camera;
pub mod common;
pub mod context;
pub mod geometry;
pub mod gpu;
pub mod image_quad;
pub mod layers;
pub mod lines;
pub mod mesh;
pub mod points;
pub mod renderer;
pub mod texture;
pub mod views;

pub use context::{backends_for, Backend, RenderContext, RenderError};
pub use renderer::{Frame, LineBatch, MeshBatch, Rendered, Renderer};

/// Colour target format (sRGB: shaders write linear colour).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// Depth format (read back for the captures' depth images).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The sRGB encoding (0..1) of a linear value, clamped to 0..1: the inverse of [`srgb`]'s
/// decoding.
pub fn linear_to_srgb(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.0031308 {
        x * 12.92
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// Linear RGBA from sRGB bytes and an opacity.
pub fn srgb(r: u8, g: u8, b: u8, a: f32) -> [f32; 4] {
    let lin = |c: u8| {
        let c = c as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    [lin(r), lin(g), lin(b), a]
}

/// The paper's likelihood colours: red (t = 0, low) through green to blue (t = 1, high), linear.
pub fn red_to_blue(t: f64) -> [f32; 4] {
    let t = t.clamp(0.0, 1.0);
    // Hue from 0° (red) to 240° (blue) at full saturation.
    let h = 240.0 * t / 60.0;
    let x = 1.0 - (h % 2.0 - 1.0).abs();
    let (r, g, b) = match h as u32 {
        0 => (1.0, x, 0.0),
        1 => (x, 1.0, 0.0),
        2 => (0.0, 1.0, x),
        _ => (0.0, x, 1.0),
    };
    let to = |c: f64| (c * 255.0).round() as u8;
    srgb(to(r), to(g), to(b), 1.0)
}
