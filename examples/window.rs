//! A window showing a run's 3-D overview through the same renderer as the offscreen figures,
//! drawn into the window's surface (winit + wgpu). The camera orbits slowly.
//!
//! ```sh
//! cargo run --release --example window -- scenes/box_front.toml
//! # without a display: xvfb-run -s "-screen 0 1280x720x24" cargo run --release --example window -- scenes/box_front.toml --frames 60
//! ```
//! `--frames N` closes the window after N frames; `--backend gl|vulkan` picks the backend.

use nalgebra::Vector3;
use posegrasp::render::layers::Layers;
use posegrasp::render::views::{frame_3d, RunView, SceneGraphics, View};
use posegrasp::render::{RenderContext, Renderer};
use posegrasp::scene::Scene;
use std::sync::Arc;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop, OwnedDisplayHandle};
use winit::window::{Window, WindowId};

struct Run {
    scene: Scene,
    report: posegrasp::pipeline::RunReport,
    est: posegrasp::estimation::Estimate,
    an: posegrasp::analysis::Analysis,
    cloud: Vec<Vector3<f64>>,
}

struct Gpu {
    window: Arc<Window>,
    ctx: RenderContext,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    graphics: SceneGraphics,
}

struct App {
    run: Run,
    display: OwnedDisplayHandle,
    backend: Option<posegrasp::render::Backend>,
    gpu: Option<Gpu>,
    frames: Option<u64>,
    drawn: u64,
    t0: std::time::Instant,
}

impl ApplicationHandler for App {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.gpu.is_some() {
            return;
        }
        let attrs = Window::default_attributes()
            .with_title(format!("posegrasp — {}", self.run.scene.name))
            .with_inner_size(winit::dpi::PhysicalSize::new(1280, 720));
        let window = Arc::new(el.create_window(attrs).expect("a window"));
        let (ctx, surface) = RenderContext::with_window(self.backend, self.display.clone(), window.clone())
            .unwrap_or_else(|e| panic!("{e}"));
        let size = window.inner_size();
        let mut config =
            surface.get_default_config(&ctx.adapter, size.width.max(1), size.height.max(1)).expect("a surface format");
        let caps = surface.get_capabilities(&ctx.adapter);
        if let Some(f) = caps.formats.iter().find(|f| f.is_srgb()) {
            config.format = *f;
        }
        surface.configure(&ctx.device, &config);
        eprintln!("{}; surface {:?} {}×{}", ctx.describe(), config.format, config.width, config.height);
        let renderer = Renderer::with_format(&ctx, 4, config.format);
        let graphics = SceneGraphics::new(&self.run.scene).expect("scene graphics");
        window.request_redraw();
        self.gpu = Some(Gpu { window, ctx, surface, config, renderer, graphics });
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(gpu) = self.gpu.as_mut() else { return };
        match event {
            WindowEvent::CloseRequested => el.exit(),
            WindowEvent::Resized(size) => {
                gpu.config.width = size.width.max(1);
                gpu.config.height = size.height.max(1);
                gpu.surface.configure(&gpu.ctx.device, &gpu.config);
                gpu.window.request_redraw();
            }
            WindowEvent::RedrawRequested => {
                let texture = match gpu.surface.get_current_texture() {
                    wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
                    _ => {
                        gpu.surface.configure(&gpu.ctx.device, &gpu.config);
                        gpu.window.request_redraw();
                        return;
                    }
                };
                let r = &self.run;
                let run = RunView::of_run(&r.report, &r.est, &r.an, &r.cloud);
                let (w, h) = (gpu.config.width, gpu.config.height);
                // Orbit about the object.
                let a = self.t0.elapsed().as_secs_f64() * 0.3;
                let centre = r.scene.true_pose.translation.vector;
                let from = Vector3::new(a.cos() * 0.9 + 0.3, a.sin() * 0.9 - 0.6, 0.65);
                let cam = posegrasp::render::camera::framing(centre, 0.45, from, 35.0, w, h);
                let layers = Layers::of_view(View::Overview, r.scene.file.render.particles);
                let frame =
                    frame_3d(&gpu.graphics, &r.scene, &run, View::Overview, &layers, w, h, Some(cam)).expect("a frame");
                let view = texture.texture.create_view(&Default::default());
                gpu.renderer.paint(&gpu.ctx, &frame, &view).unwrap_or_else(|e| panic!("{e}"));
                gpu.ctx.queue.present(texture);
                self.drawn += 1;
                if self.frames.is_some_and(|n| self.drawn >= n) {
                    eprintln!("{} frames in {:.1} s", self.drawn, self.t0.elapsed().as_secs_f64());
                    el.exit();
                } else {
                    gpu.window.request_redraw();
                }
            }
            _ => {}
        }
    }
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scene_path = args.first().cloned().unwrap_or_else(|| "scenes/box_front.toml".into());
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1).cloned());
    let frames = value("--frames").map(|v| v.parse()).transpose()?;
    let backend = value("--backend").map(|v| v.parse::<posegrasp::render::Backend>()).transpose()?;
    let scene = Scene::load(std::path::Path::new(&scene_path))?;
    let (report, est, an) = posegrasp::pipeline::run_scene(&scene, &Default::default())?;
    let cloud = report.sensor.cloud();
    let event_loop = EventLoop::new()?;
    let mut app = App {
        run: Run { scene, report, est, an, cloud },
        display: event_loop.owned_display_handle(),
        backend,
        gpu: None,
        frames,
        drawn: 0,
        t0: std::time::Instant::now(),
    };
    event_loop.run_app(&mut app)?;
    Ok(())
}
