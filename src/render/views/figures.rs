//! Frames to images: the captures (one sample, with depth), the silhouettes, the stereo view
//! (capture or perceived image under the particles, the points, the true contour and the
//! matches) and the 3-D views with their colour bars; the captures as the stage graph's
//! capture source.

use super::*;
use crate::math::Pose;
use crate::perception::Camera;
use crate::render::context::{RenderContext, RenderError};
use crate::render::layers::Layers;
use crate::render::renderer::{Frame, MeshBatch, Rendered, Renderer};
use crate::render::srgb;
use crate::scene::Scene;
use nalgebra::Vector3;
use std::sync::Arc;

/// Renders the scene's captures for `[sensor] source = "images"` (the stage graph's
/// [`CaptureSource`](crate::pipeline::images::CaptureSource)).
pub struct RenderedCaptures {
    ctx: RenderContext,
}

impl RenderedCaptures {
    /// Captures drawn on `ctx`'s device.
    pub fn new(ctx: &RenderContext) -> Self {
        Self { ctx: ctx.clone() }
    }

    /// As the stage graph takes it.
    pub fn shared(ctx: &RenderContext) -> crate::pipeline::images::Captures {
        crate::pipeline::images::Captures(Arc::new(Self::new(ctx)))
    }
}

impl crate::pipeline::images::CaptureSource for RenderedCaptures {
    fn capture(&self, scene: &Scene) -> Result<(image::RgbImage, image::RgbImage), String> {
        let figs = Figures::new(&self.ctx, scene).map_err(|e| crate::report::chain(&e))?;
        let rgb = |eye| {
            figs.capture(scene, eye)
                .map(|r| image::DynamicImage::ImageRgba8(r.image).to_rgb8())
                .map_err(|e| crate::report::chain(&e))
        };
        Ok((rgb(Eye::Left)?, rgb(Eye::Right)?))
    }
}

/// The scene camera of one eye.
pub(super) fn eye_camera(scene: &Scene, eye: Eye) -> Camera {
    match eye {
        Eye::Left => scene.rig.left,
        Eye::Right => scene.rig.right,
    }
}

/// The capture of one camera: the textured object on the table (render it with depth).
pub(super) fn capture_frame(g: &SceneGraphics, scene: &Scene, eye: Eye) -> Frame {
    let mut f = Frame::new(eye_camera(scene, eye));
    let c = srgb(60, 64, 72, 1.0);
    f.clear = [c[0] as f64, c[1] as f64, c[2] as f64, 1.0];
    f.light_dir = Vector3::new(-0.4, 0.2, 1.0);
    f.ambient = 0.45;
    f.meshes.extend(g.table_batch());
    f.meshes.push(MeshBatch {
        mesh: g.object.clone(),
        instances: vec![g.object_instance(&scene.true_pose, true, 1.0)],
        translucent: false,
    });
    f
}

/// One eye's stereo view under the overlays (see [`Figures::stereo_base`]).
#[derive(Debug, Clone)]
pub struct StereoBase {
    pub camera: Camera,
    pub image: image::RgbaImage,
    /// The object's silhouette at its true pose, row-major (none for a photograph).
    pub silhouette: Option<Vec<bool>>,
}

/// Renderers for captures (one sample) and figures (multisampled) on one context, with a scene's
/// graphics: what turns a run into images.
pub struct Figures<'a> {
    pub ctx: &'a RenderContext,
    /// One sample per pixel: captures (with depth) and silhouettes.
    pub single: Renderer,
    /// Multisampled: the figures.
    pub multi: Renderer,
    /// One sample, sRGB bytes in a linear format: the workbench's pictures (built when first
    /// asked for).
    interactive: std::sync::OnceLock<Renderer>,
    pub graphics: SceneGraphics,
}

impl<'a> Figures<'a> {
    pub fn new(ctx: &'a RenderContext, scene: &Scene) -> Result<Self, RenderError> {
        Ok(Self {
            ctx,
            single: Renderer::new(ctx, 1),
            multi: Renderer::new(ctx, 4),
            interactive: std::sync::OnceLock::new(),
            graphics: SceneGraphics::new(scene)?,
        })
    }

    /// The renderer of the workbench's pictures ([`Renderer::interactive`]).
    pub fn interactive(&self) -> &Renderer {
        self.interactive.get_or_init(|| Renderer::interactive(self.ctx))
    }

    /// The capture of one camera, with depth.
    pub fn capture(&self, scene: &Scene, eye: Eye) -> Result<Rendered, RenderError> {
        self.single.render(self.ctx, &capture_frame(&self.graphics, scene, eye), true)
    }

    /// The object's silhouette at `pose` seen by `cam` (true where the object is drawn).
    pub fn silhouette(&self, cam: &Camera, pose: &Pose) -> Result<Vec<bool>, RenderError> {
        let mut f = Frame::new(*cam);
        f.clear = [0.0, 0.0, 0.0, 1.0];
        f.ambient = 1.0;
        let object = self.graphics.object.clone();
        f.meshes.push(MeshBatch { mesh: object, instances: vec![inst(pose, [1.0; 4])], translucent: false });
        let r = self.single.render(self.ctx, &f, false)?;
        Ok(r.image.pixels().map(|p| p[0] > 127).collect())
    }

    /// One camera's image with the overlays of the stereo view. With images perceived
    /// (`run.images`) it is that image, seen by the pair's calibrated camera, with the mask's
    /// outline (green), the matched features (yellow) and the rejected candidates (grey), as the
    /// paper's Fig. 2a.
    pub fn stereo_image(&self, scene: &Scene, run: &RunView, eye: Eye) -> Result<image::RgbaImage, RenderError> {
        let base = self.stereo_base(scene, run, eye)?;
        let layers = Layers::of_view(View::Stereo, scene.file.render.particles);
        self.stereo_overlay(run, eye, &base, &layers, true)
    }

    /// What one eye's stereo view draws its overlays on: the camera, the image (the capture, or
    /// the perceived pair's image) and the object's silhouette at its true pose (none for a
    /// photograph). It depends on the scene alone, not on the run's estimate.
    pub fn stereo_base(&self, scene: &Scene, run: &RunView, eye: Eye) -> Result<StereoBase, RenderError> {
        let (camera, image) = match run.images {
            Some(ic) => {
                let (l, r) = ic.cameras();
                let (cam, img) = match eye {
                    Eye::Left => (l, &ic.left),
                    Eye::Right => (r, &ic.right),
                };
                (cam, image::DynamicImage::ImageRgb8(img.clone()).to_rgba8())
            }
            None => (eye_camera(scene, eye), self.capture(scene, eye)?.image),
        };
        let silhouette = match run.images.is_none_or(|ic| ic.rendered()) {
            true => Some(self.silhouette(&camera, &scene.true_pose)?),
            false => None,
        };
        Ok(StereoBase { camera, image, silhouette })
    }

    /// The stereo view of one eye on `base`: the particles reprojected and the measured points
    /// (as `layers` asks), the true contour, the perception's matches and the colour bar;
    /// `multisampled` as the figures are, or by the interactive renderer (the workbench, which
    /// shows the picture scaled down: one sample per pixel, a quarter of the rasterizer's work).
    pub fn stereo_overlay(
        &self,
        run: &RunView,
        eye: Eye,
        base: &StereoBase,
        layers: &Layers,
        multisampled: bool,
    ) -> Result<image::RgbaImage, RenderError> {
        let g = &self.graphics;
        let mut f = Frame::new(base.camera);
        f.background = Some(base.image.clone());
        if run.images.is_none() && layers.cloud {
            // With images perceived the matched features below are the cloud.
            f.points = points_batch(run.cloud, layers.cloud_px, srgb(255, 235, 59, 1.0));
        }
        if let Some(style) = layers.particles.filter(|_| !run.particles.is_empty()) {
            add_particles(&mut f, g, run.particles, style, layers.particle_size * g.object_radius, true);
        }
        let renderer = if multisampled { &self.multi } else { self.interactive() };
        let mut img = renderer.render(self.ctx, &f, false)?.image;
        if let Some(mask) = &base.silhouette {
            paint_contour(&mut img, mask, [230, 20, 20], 1);
        }
        if let Some(ic) = run.images {
            paint_matches(&mut img, ic, eye);
        }
        paint_colour_bar(&mut img, "particle weight (relative to the heaviest)", 1.0, FIGURE_INK);
        Ok(img)
    }
    /// Everything of a run in 3-D, framed for `view`, rendered with a colour bar.
    pub fn view_3d(
        &self,
        scene: &Scene,
        run: &RunView,
        view: View,
        width: u32,
        height: u32,
    ) -> Result<image::RgbaImage, RenderError> {
        self.view_3d_with(scene, run, view, &Layers::of_view(view, scene.file.render.particles), width, height)
    }

    /// [`Self::view_3d`] drawing `layers` instead of the view's own.
    pub fn view_3d_with(
        &self,
        scene: &Scene,
        run: &RunView,
        view: View,
        layers: &Layers,
        width: u32,
        height: u32,
    ) -> Result<image::RgbaImage, RenderError> {
        Ok(self.view_3d_parts(scene, run, view, layers, width, height)?.png())
    }

    /// [`Self::view_3d_with`] as its parts: the rendered raster and its colour bar, which a
    /// vector figure ([`Figure3d::svg`]) draws as text and shapes over the raster.
    pub fn view_3d_parts(
        &self,
        scene: &Scene,
        run: &RunView,
        view: View,
        layers: &Layers,
        width: u32,
        height: u32,
    ) -> Result<Figure3d, RenderError> {
        let f = frame_3d(&self.graphics, scene, run, view, layers, width, height, None)?;
        Ok(Figure3d::of(self.multi.render(self.ctx, &f, false)?.image, view, run))
    }

    /// One view of a run at `width` × `height` (the stereo views at the cameras' size).
    pub fn view(
        &self,
        scene: &Scene,
        run: &RunView,
        view: View,
        width: u32,
        height: u32,
    ) -> Result<image::RgbaImage, RenderError> {
        match view {
            View::Left => self.stereo_image(scene, run, Eye::Left),
            View::Right => self.stereo_image(scene, run, Eye::Right),
            View::Stereo => Ok(side_by_side(
                &self.stereo_image(scene, run, Eye::Left)?,
                &self.stereo_image(scene, run, Eye::Right)?,
            )),
            _ => self.view_3d(scene, run, view, width, height),
        }
    }

    /// Writes the standard figure set into `dir`: `stereo.png`, `overview.png`, `particles.png`,
    /// `grasps.png`, `path.png`, the raw captures `left.png`, `right.png` and their depth images
    /// `left_depth.png`, `right_depth.png` (16-bit, millimetres, 0 where nothing was hit).
    pub fn write_set(
        &self,
        scene: &Scene,
        run: &RunView,
        dir: &std::path::Path,
    ) -> Result<Vec<std::path::PathBuf>, RenderError> {
        let (w, h) = (scene.file.render.width, scene.file.render.height);
        let mut written = Vec::new();
        let save = |name: &str, img: &image::RgbaImage| -> Result<std::path::PathBuf, RenderError> {
            let p = dir.join(name);
            img.save(&p).map_err(|e| RenderError::Write { path: p.display().to_string(), detail: e.to_string() })?;
            Ok(p)
        };
        written.push(save("stereo.png", &self.view(scene, run, View::Stereo, w, h)?)?);
        for (name, v) in [
            ("overview.png", View::Overview),
            ("particles.png", View::Particles),
            ("grasps.png", View::Grasps),
            ("path.png", View::Path),
        ] {
            written.push(save(name, &self.view(scene, run, v, w, h)?)?);
        }
        for (eye, name) in [(Eye::Left, "left"), (Eye::Right, "right")] {
            let r = self.capture(scene, eye)?;
            written.push(save(&format!("{name}.png"), &r.image)?);
            let p = dir.join(format!("{name}_depth.png"));
            write_depth_png(&p, &r)?;
            written.push(p);
        }
        Ok(written)
    }
}

/// A depth image as 16-bit PNG in millimetres (0 where nothing was drawn).
pub fn write_depth_png(path: &std::path::Path, r: &Rendered) -> Result<(), RenderError> {
    let depth = r.depth.as_ref().ok_or_else(|| RenderError::Invalid("no depth was rendered".into()))?;
    let (w, h) = (r.image.width(), r.image.height());
    let img = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_fn(w, h, |x, y| {
        let d = depth[(y * w + x) as usize];
        image::Luma([if d.is_finite() { (d * 1000.0).round().clamp(0.0, 65535.0) as u16 } else { 0 }])
    });
    img.save(path).map_err(|e| RenderError::Write { path: path.display().to_string(), detail: e.to_string() })
}

/// The colour of a figure's labels.
const FIGURE_INK: [u8; 3] = [20, 20, 20];

/// A 3-D figure before its colour bar is drawn: the rendered raster, and the bar's title (the
/// quantity) and top value.
pub struct Figure3d {
    pub raster: image::RgbaImage,
    pub bar_title: &'static str,
    pub bar_top: f64,
}

impl Figure3d {
    /// `raster`, a rendering of `view` of `run`, with the colour bar that view has: the grasps
    /// coloured by score over the best one's, the particles by weight over the heaviest's.
    pub fn of(raster: image::RgbaImage, view: View, run: &RunView) -> Self {
        let best = run.grasp.map(|g| g.candidates.iter().map(|c| c.score).fold(0.0, f64::max));
        let (bar_title, bar_top) = match view {
            View::Grasps => ("grasp score (success probability)", best.unwrap_or(1.0)),
            View::Particles => ("particle weight (relative to the heaviest)", 1.0),
            _ => ("particle weight / grasp score, relative to the largest", 1.0),
        };
        Figure3d { raster, bar_title, bar_top }
    }

    /// The figure as a raster: the colour bar painted on the image.
    pub fn png(self) -> image::RgbaImage {
        let mut raster = self.raster;
        paint_colour_bar(&mut raster, self.bar_title, self.bar_top, FIGURE_INK);
        raster
    }

    /// The figure as SVG: the raster embedded as PNG (its pixels, `width` × `height` units) and
    /// the colour bar over it as vector shapes and text, at the positions and sizes the PNG
    /// figure paints them.
    pub fn svg(&self) -> Result<String, RenderError> {
        use base64::Engine;
        let (w, h) = self.raster.dimensions();
        let mut png = Vec::new();
        image::DynamicImage::ImageRgba8(self.raster.clone())
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .map_err(|e| RenderError::Invalid(format!("the figure as PNG: {e}")))?;
        let data = base64::engine::general_purpose::STANDARD.encode(&png);
        Ok(format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<image x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" xlink:href=\"data:image/png;base64,{data}\"/>\n{}</svg>\n",
            colour_bar_svg(w, h, self.bar_title, self.bar_top, FIGURE_INK)
        ))
    }

    /// The figure as PDF: [`Self::svg`] through svg2pdf, its text in the bundled face
    /// (embedded), one page of `width` × `height` pixels at 96 per inch.
    pub fn pdf(&self) -> Result<Vec<u8>, RenderError> {
        crate::plots::pdf_of(&self.svg()?).map_err(|e| RenderError::Invalid(format!("the figure as PDF: {e}")))
    }
}
