//! The whole workbench window drawn offscreen: `posegrasp gui --screenshot`, the README's picture
//! and the UI tests.
//!
//! How it works: an [`egui::Context`] runs the workbench's UI on synthetic input (the window's
//! size, optional pointer events), the shapes are tessellated and drawn by egui-wgpu's renderer
//! into a texture on a headless device (GL through EGL, or Vulkan — llvmpipe / lavapipe without a
//! GPU), and the texture is read back. The 3-D view is painted by the project's renderer on the
//! same device, exactly as in the window.

use super::{Gpu, Workbench};
use crate::render::renderer::{begin_pass, Readback, Renderer};
use crate::render::{RenderContext, RenderError};
use eframe::egui;
use eframe::egui_wgpu;
use std::sync::Arc;

/// The format the window is drawn in (gamma space, as egui prefers).
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// A headless GPU for the workbench on `backend` (see [`crate::render::backends_for`]).
pub fn headless_gpu(backend: Option<crate::render::Backend>) -> Result<Gpu, RenderError> {
    let ctx: &'static RenderContext = Box::leak(Box::new(RenderContext::headless(backend)?));
    let renderer = egui_wgpu::Renderer::new(
        &ctx.device,
        FORMAT,
        egui_wgpu::RendererOptions { dithering: false, ..Default::default() },
    );
    Ok(Gpu { ctx, egui: Arc::new(egui::mutex::RwLock::new(renderer)), target_format: FORMAT })
}

/// Where one offscreen frame's time went (ms).
#[derive(Debug, Clone, Copy, Default)]
pub struct FrameTimes {
    /// The UI pass: egui's layout of every panel, including the 3-D view when it is re-painted.
    pub ui_ms: f64,
    /// Of `ui_ms`: building and encoding the 3-D view's frame (0 when it was not re-painted).
    pub view3d_ms: f64,
    /// egui's tessellation of the shapes into meshes.
    pub tessellate_ms: f64,
    /// egui-wgpu: texture and buffer upload and the draw.
    pub egui_draw_ms: f64,
    /// Copying the window back to the CPU (a real window presents instead).
    pub readback_ms: f64,
    /// When the UI asked to be drawn again (`Duration::MAX`: not until an event or a wake).
    pub repaint_after: std::time::Duration,
}

fn ms(t: std::time::Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// A texture egui draws a window into and that is read back.
fn window_texture(ctx: &RenderContext, size: wgpu::Extent3d, label: &str) -> wgpu::Texture {
    let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
    Renderer::texture(ctx, size, label, FORMAT, 1, usage)
}

/// An offscreen window: the egui context and the GPU it draws with.
pub struct Offscreen {
    pub ctx: egui::Context,
    pub gpu: Gpu,
    pub size: [u32; 2],
    /// The window's texture and its size, drawn into every frame (as a window's surface is).
    target: std::sync::Mutex<Option<([u32; 2], wgpu::Texture)>>,
}

impl Offscreen {
    pub fn new(gpu: Gpu, width: u32, height: u32) -> Self {
        let ctx = egui::Context::default();
        ctx.set_theme(super::THEME);
        Self { ctx, gpu, size: [width.clamp(64, 8192), height.clamp(64, 8192)], target: Default::default() }
    }

    /// One frame of `bench` with `events` (pointer, keys), settled: when the frame asked for
    /// pictures painted off the UI thread (the stereo view), they are waited for and the frame
    /// is drawn again without events. Returns the window's pixels.
    pub fn frame(&self, bench: &mut Workbench, events: Vec<egui::Event>) -> Result<image::RgbaImage, String> {
        let mut img = self.frame_timed(bench, events, false)?.0;
        for _ in 0..4 {
            if !bench.views_pending() {
                break;
            }
            bench.wait_views(std::time::Duration::from_secs(60));
            img = self.frame_timed(bench, vec![], false)?.0;
        }
        Ok(img)
    }

    /// [`Self::frame`], timed by phase; with `sync`, the GPU is waited for after each phase so that
    /// its work is charged to the phase that queued it (a benchmark's breakdown).
    pub fn frame_timed(
        &self,
        bench: &mut Workbench,
        events: Vec<egui::Event>,
        sync: bool,
    ) -> Result<(image::RgbaImage, FrameTimes), String> {
        let wait = || {
            if sync {
                let _ = self.gpu.ctx.device.poll(wgpu::PollType::wait_indefinitely());
            }
        };
        let mut times = FrameTimes::default();
        let t = std::time::Instant::now();
        let [w, h] = self.size;
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(w as f32, h as f32))),
            events,
            ..Default::default()
        };
        let mut full = self.ctx.run_ui(input, |ui| bench.ui(ui));
        times.repaint_after =
            full.viewport_output.get(&egui::ViewportId::ROOT).map_or(std::time::Duration::MAX, |v| v.repaint_delay);
        wait();
        times.ui_ms = ms(t);
        times.view3d_ms = bench.view3d_ms;
        let t = std::time::Instant::now();
        let mut textures = std::mem::take(&mut full.textures_delta);
        let device = &self.gpu.ctx.device;
        let queue = &self.gpu.ctx.queue;
        let prims = self.ctx.tessellate(full.shapes, full.pixels_per_point);
        times.tessellate_ms = ms(t);
        let t = std::time::Instant::now();
        let screen = egui_wgpu::ScreenDescriptor { size_in_pixels: [w, h], pixels_per_point: full.pixels_per_point };
        let size = wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 };
        let mut kept = self.target.lock().unwrap_or_else(|e| e.into_inner());
        if kept.as_ref().is_none_or(|(s, _)| *s != self.size) {
            *kept = Some((self.size, window_texture(self.gpu.ctx, size, "workbench window")));
        }
        let target = kept.as_ref().map(|(_, t)| t.clone()).ok_or("no window target")?;
        drop(kept);
        let view = target.create_view(&Default::default());
        let [r, g, b, a] = super::clear_colour(&self.ctx.global_style().visuals).to_normalized_gamma_f32();
        let clear = wgpu::Color { r: r as f64, g: g as f64, b: b as f64, a: a as f64 };
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut r = self.gpu.egui.write();
            for (id, deltas) in &textures.set {
                for delta in deltas {
                    r.update_texture(device, queue, *id, delta);
                }
            }
            let extra = r.update_buffers(device, queue, &mut encoder, &prims, &screen);
            let mut pass = begin_pass(&mut encoder, "egui", (&view, None), clear, None).forget_lifetime();
            r.render(&mut pass, &prims, &screen);
            drop(pass);
            queue.submit(extra);
            for id in &textures.free {
                r.free_texture(id);
            }
            textures.clear();
        }
        queue.submit([encoder.finish()]);
        wait();
        times.egui_draw_ms = ms(t);
        let t = std::time::Instant::now();
        let mut encoder = device.create_command_encoder(&Default::default());
        let readback = Readback::queue(device, &mut encoder, &target, size, "workbench read-back");
        queue.submit([encoder.finish()]);
        let data = readback.read(self.gpu.ctx).map_err(|e| crate::report::chain(&e))?;
        let img = image::RgbaImage::from_raw(w, h, data).ok_or("the window read back is short")?;
        times.readback_ms = ms(t);
        Ok((img, times))
    }

    /// A click at `pos` (two frames: press, release).
    pub fn click(&self, bench: &mut Workbench, pos: egui::Pos2) -> Result<image::RgbaImage, String> {
        let press = |pressed| egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: Default::default(),
        };
        self.frame(bench, vec![egui::Event::PointerMoved(pos), press(true)])?;
        self.frame(bench, vec![press(false)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::Backend;

    /// A 256×4 horizontal grey ramp drawn by an egui-wgpu renderer made with `options`, read back.
    fn ramp(ctx: &RenderContext, options: egui_wgpu::RendererOptions) -> Vec<u8> {
        let (w, h) = (256u32, 4u32);
        let (device, queue) = (&ctx.device, &ctx.queue);
        let mut renderer = egui_wgpu::Renderer::new(device, FORMAT, options);
        let white = egui::ColorImage::new([1, 1], vec![egui::Color32::WHITE]);
        let delta = egui::epaint::ImageDelta::full(white, egui::TextureOptions::LINEAR);
        renderer.update_texture(device, queue, egui::TextureId::default(), &delta);
        let mut mesh = egui::Mesh::default();
        let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(w as f32, h as f32));
        let (dark, light) = (egui::Color32::from_gray(20), egui::Color32::from_gray(120));
        mesh.colored_vertex(rect.left_top(), dark);
        mesh.colored_vertex(rect.right_top(), light);
        mesh.colored_vertex(rect.right_bottom(), light);
        mesh.colored_vertex(rect.left_bottom(), dark);
        mesh.add_triangle(0, 1, 2);
        mesh.add_triangle(0, 2, 3);
        let prims = [egui::ClippedPrimitive { clip_rect: rect, primitive: egui::epaint::Primitive::Mesh(mesh) }];
        let screen = egui_wgpu::ScreenDescriptor { size_in_pixels: [w, h], pixels_per_point: 1.0 };
        let size = wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 };
        let target = window_texture(ctx, size, "ramp");
        let view = target.create_view(&Default::default());
        let mut encoder = device.create_command_encoder(&Default::default());
        let extra = renderer.update_buffers(device, queue, &mut encoder, &prims, &screen);
        {
            let mut pass = begin_pass(&mut encoder, "ramp", (&view, None), wgpu::Color::BLACK, None).forget_lifetime();
            renderer.render(&mut pass, &prims, &screen);
        }
        let readback = Readback::queue(device, &mut encoder, &target, size, "ramp read-back");
        queue.submit(extra.into_iter().chain([encoder.finish()]));
        readback.read(ctx).expect("the ramp reads back")
    }

    /// egui-wgpu is carried patched (`vendor/egui-wgpu`): its dithering and texture-filtering
    /// options became pipeline constants. Each renderer still draws as its options say: without
    /// dithering the ramp is smooth and monotone, with it a good share of the pixels move by one
    /// code (never more), as the interleaved-gradient noise of ±0.475 of a code does.
    #[test]
    fn the_patched_egui_renderer_still_honours_its_options() {
        let ctx = RenderContext::headless(Some(Backend::Gl)).expect("a GL adapter (Mesa's llvmpipe)");
        let options = |dithering, predictable_texture_filtering| egui_wgpu::RendererOptions {
            dithering,
            predictable_texture_filtering,
            ..Default::default()
        };
        let plain = ramp(&ctx, options(false, false));
        let dithered = ramp(&ctx, options(true, false));
        let predictable = ramp(&ctx, options(false, true));
        let row = |img: &[u8]| img[..256 * 4].chunks(4).map(|p| p[0] as i32).collect::<Vec<_>>();
        let (p, d) = (row(&plain), row(&dithered));
        assert!(p.windows(2).all(|w| w[1] >= w[0]) && p[0] <= 21 && p[255] >= 119, "smooth ramp: {p:?}");
        let moved = p.iter().zip(&d).filter(|(a, b)| a != b).count();
        assert!(p.iter().zip(&d).all(|(a, b)| (a - b).abs() <= 1), "dithering moves a pixel by one code at most");
        assert!(moved >= 40, "dithering moved {moved} of 256 pixels");
        // A one-texel white texture filtered by hand (the snapshot tests' option) or by the
        // sampler gives the same ramp.
        assert_eq!(plain, predictable);
    }
}
