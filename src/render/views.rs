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
//! measured points. The 3-D view draws the table, the robot at its start configuration, the
//! object at its true pose and (translucent) at its most likely pose, the cloud, the particles as
//! frames, the principal axes of positions (3σ) and orientations, the 3σ position ellipsoid, the
//! grasp candidates as hand ghosts coloured by score (the best one opaque), and the reaching
//! path: palm trail and robot ghosts along it. A colour bar (red → blue) is painted in a corner.

use super::camera::{framing, look_at, model_matrix};
use super::context::{RenderContext, RenderError};
use super::geometry::{frame_lines, polyline, MeshData};
use super::gpu::{LineInstance, MeshInstance, PointInstance, IDENTITY};
use super::layers::{GraspSet, Layers, ParticleStyle};
use super::renderer::{Frame, LineBatch, MeshBatch, Rendered, Renderer};
use super::{red_to_blue, srgb};
use crate::analysis::Analysis;
use crate::estimation::Particle;
use crate::grasp::GraspReport;
use crate::math::Pose;
use crate::perception::Camera;
use crate::planning::PlanningReport;
use crate::scene::Scene;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use std::sync::Arc;

/// Which camera of the rig.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Eye {
    Left,
    Right,
}

/// Which picture of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// Left and right images side by side, with the overlays.
    Stereo,
    Left,
    Right,
    /// The whole scene.
    Overview,
    /// Close-up of the particles, principal axes and ellipsoid.
    Particles,
    /// Close-up of the grasp candidates.
    Grasps,
    /// The robot and its reaching path.
    Path,
}

impl View {
    pub fn parse(s: &str) -> Result<Self, RenderError> {
        Ok(match s {
            "stereo" => View::Stereo,
            "left" => View::Left,
            "right" => View::Right,
            "3d" | "overview" => View::Overview,
            "particles" => View::Particles,
            "grasps" => View::Grasps,
            "path" => View::Path,
            _ => {
                return Err(RenderError::Invalid(format!(
                    "view '{s}': allowed stereo, left, right, 3d (overview), particles, grasps, path"
                )))
            }
        })
    }
}

/// What a run produced, as the views need it (any part may be missing).
#[derive(Debug, Clone, Copy, Default)]
pub struct RunView<'a> {
    pub particles: &'a [Particle],
    pub most_likely: Option<usize>,
    pub cloud: &'a [Vector3<f64>],
    pub analysis: Option<&'a Analysis>,
    pub grasp: Option<&'a GraspReport>,
    pub planning: Option<&'a PlanningReport>,
    /// The grasp drawn solid when given (a selection), instead of the one planning reached for.
    pub selected_grasp: Option<usize>,
    /// `source = "images"`: the pair and its matches (the stereo view shows them).
    pub images: Option<&'a crate::pipeline::images::ImageCloud>,
}

/// A scene's drawable geometry, tessellated once.
pub struct SceneGraphics {
    object: Arc<MeshData>,
    /// The object's feature edges (white; tinted per instance).
    wire: Arc<Vec<super::gpu::LineVertex>>,
    table: Option<(Arc<MeshData>, Pose)>,
    /// Per robot link, its visuals (link frame).
    links: Vec<Option<Arc<MeshData>>>,
    /// The open hand in the palm frame.
    hand: Arc<MeshData>,
    texture: Option<([f64; 3], [f64; 3])>,
    object_radius: f64,
    /// Unit shapes drawn scaled: a cube of side 1 (axis bars), spheres for the ellipsoid and the
    /// path's beads, and a white frame (particles).
    cube: Arc<MeshData>,
    sphere: Arc<MeshData>,
    bead: Arc<MeshData>,
    frame: Arc<Vec<super::gpu::LineVertex>>,
}

const TABLE: (u8, u8, u8) = (170, 170, 166);
const ROBOT: (u8, u8, u8) = (200, 204, 212);
const OBJECT: (u8, u8, u8) = (226, 214, 190);

/// An untextured instance at `pose`, scaled per axis.
fn scaled_inst(pose: &Pose, scale: Vector3<f64>, colour: [f32; 4]) -> MeshInstance {
    MeshInstance { model: model_matrix(pose, scale), colour, tex_min: [0.0; 4], tex_max: [0.0; 4] }
}

fn inst(pose: &Pose, colour: [f32; 4]) -> MeshInstance {
    scaled_inst(pose, Vector3::repeat(1.0), colour)
}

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
        let figs = Figures::new(&self.ctx, scene).map_err(|e| e.to_string())?;
        let rgb = |eye| {
            figs.capture(scene, eye)
                .map(|r| image::DynamicImage::ImageRgba8(r.image).to_rgb8())
                .map_err(|e| e.to_string())
        };
        Ok((rgb(Eye::Left)?, rgb(Eye::Right)?))
    }
}

/// The scene camera of one eye.
fn eye_camera(scene: &Scene, eye: Eye) -> Camera {
    match eye {
        Eye::Left => scene.rig.left,
        Eye::Right => scene.rig.right,
    }
}

impl SceneGraphics {
    pub fn new(scene: &Scene) -> Result<Self, RenderError> {
        let setup = &scene.grasp_setup;
        let links = setup
            .robot
            .links
            .iter()
            .map(|l| {
                let mut m = MeshData::default();
                for v in &l.visuals {
                    let part = MeshData::from_spec(&v.shape, &Pose::identity()).map_err(RenderError::Invalid)?;
                    m.append(&part, &v.origin);
                }
                Ok((!m.vertices.is_empty()).then(|| Arc::new(m)))
            })
            .collect::<Result<Vec<_>, RenderError>>()?;
        let hand_robot = &setup.hand.robot;
        let poses = hand_robot.forward_from(setup.hand.palm, &Pose::identity(), &setup.hand.q_open);
        let mut hand = MeshData::default();
        for &l in setup.hand.links() {
            if let Some(p) = poses[l] {
                for v in &hand_robot.links[l].visuals {
                    let part = MeshData::from_spec(&v.shape, &Pose::identity()).map_err(RenderError::Invalid)?;
                    hand.append(&part, &(p * v.origin));
                }
            }
        }
        let table = setup.table.as_ref().map(|(m, p)| (Arc::new(MeshData::from_shape(&m.shape)), *p));
        let s = &scene.file.sensor;
        let texture = match (s.texture_min, s.texture_max) {
            (Some(a), Some(b)) => Some((a, b)),
            _ => None,
        };
        let object = MeshData::from_shape(&scene.model.shape);
        Ok(Self {
            wire: Arc::new(super::geometry::feature_edges(&object, 20.0)),
            object: Arc::new(object),
            table,
            links,
            hand: Arc::new(hand),
            texture,
            object_radius: scene.model.shape.bounding_radius(),
            cube: Arc::new(MeshData::cuboid(Vector3::repeat(0.5))),
            sphere: Arc::new(MeshData::sphere(1.0, 0.0, 32)),
            bead: Arc::new(MeshData::sphere(1.0, 0.0, 6)),
            frame: Arc::new(frame_lines().iter().map(|v| super::gpu::LineVertex { colour: [1.0; 4], ..*v }).collect()),
        })
    }

    fn object_instance(&self, pose: &Pose, textured: bool, alpha: f32) -> MeshInstance {
        let (a, b) = self.texture.unwrap_or(([-1e3; 3], [1e3; 3]));
        let mut i = inst(pose, srgb(OBJECT.0, OBJECT.1, OBJECT.2, alpha));
        if textured {
            // One 8 × 8-patch texture tile per 12 cm: 1.5 cm patches on the object.
            i.tex_min = [a[0] as f32, a[1] as f32, a[2] as f32, 1.0];
            i.tex_max = [b[0] as f32, b[1] as f32, b[2] as f32, 1.0 / 0.12];
        }
        i
    }

    fn table_batch(&self) -> Option<MeshBatch> {
        self.table.as_ref().map(|(m, p)| MeshBatch {
            mesh: m.clone(),
            instances: vec![inst(p, srgb(TABLE.0, TABLE.1, TABLE.2, 1.0))],
            translucent: false,
        })
    }

    /// The robot's links at configuration `q` (one batch per link); with `arm_only`, only the
    /// links along the chain (for ghosts along a path).
    fn robot_batches(
        &self,
        scene: &Scene,
        q: &[f64],
        colour: [f32; 4],
        translucent: bool,
        arm_only: bool,
    ) -> Vec<MeshBatch> {
        let s = &scene.grasp_setup;
        let poses = s.robot.forward(&s.base, q);
        let chain_links: Vec<usize> = s.chain.joints.iter().map(|&j| s.robot.joints[j].child).collect();
        let mut out: Vec<MeshBatch> = self
            .links
            .iter()
            .zip(&poses)
            .enumerate()
            .filter(|(l, _)| !arm_only || chain_links.contains(l))
            .filter_map(|(_, (m, p))| {
                m.as_ref().map(|m| MeshBatch { mesh: m.clone(), instances: vec![inst(p, colour)], translucent })
            })
            .collect();
        out.push(MeshBatch {
            mesh: self.hand.clone(),
            instances: vec![inst(&(poses[s.chain.tip] * s.mount), colour)],
            translucent,
        });
        out
    }
}

/// Likelihood of each particle relative to the likeliest (weight / largest weight, in [0, 1]).
pub fn likelihood_levels(particles: &[Particle]) -> Vec<f64> {
    let max = particles.iter().map(|p| p.weight).fold(0.0, f64::max);
    particles.iter().map(|p| if max > 0.0 { (p.weight / max).clamp(0.0, 1.0) } else { 1.0 }).collect()
}

/// Particle indices, least likely first (so that the likeliest are drawn last, on top).
fn by_likelihood(levels: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..levels.len()).collect();
    order.sort_by(|&a, &b| levels[a].total_cmp(&levels[b]).then(a.cmp(&b)));
    order
}

/// Particle frames (one instanced draw), `size` m long, coloured by likelihood.
fn particle_frames(g: &SceneGraphics, particles: &[Particle], size: f64, on_top: bool) -> LineBatch {
    let levels = likelihood_levels(particles);
    LineBatch {
        vertices: g.frame.clone(),
        instances: by_likelihood(&levels)
            .into_iter()
            .map(|i| LineInstance {
                model: model_matrix(&particles[i].pose, Vector3::repeat(size)),
                colour: red_to_blue(levels[i]),
            })
            .collect(),
        on_top,
    }
}

/// The particles drawn as `style` — frames, translucent ghosts of the object, the object's
/// wireframe (its feature edges) or dots — coloured by likelihood; one instanced draw.
fn add_particles(
    f: &mut Frame,
    g: &SceneGraphics,
    particles: &[Particle],
    style: ParticleStyle,
    size: f64,
    on_top: bool,
) {
    let levels = likelihood_levels(particles);
    match style {
        ParticleStyle::Ghosts => {
            let alpha = (30.0 / particles.len().max(1) as f32).clamp(0.03, 0.3);
            f.meshes.push(MeshBatch {
                mesh: g.object.clone(),
                instances: by_likelihood(&levels)
                    .into_iter()
                    .map(|i| {
                        let mut c = red_to_blue(levels[i]);
                        c[3] = alpha;
                        inst(&particles[i].pose, c)
                    })
                    .collect(),
                translucent: true,
            });
        }
        ParticleStyle::Wireframe => f.lines.push(LineBatch {
            vertices: g.wire.clone(),
            instances: by_likelihood(&levels)
                .into_iter()
                .map(|i| LineInstance {
                    model: model_matrix(&particles[i].pose, Vector3::repeat(1.0)),
                    colour: red_to_blue(levels[i]),
                })
                .collect(),
            on_top,
        }),
        ParticleStyle::Points => f.points.extend(by_likelihood(&levels).into_iter().map(|i| {
            let p = particles[i].pose.translation.vector;
            PointInstance {
                position: [p.x as f32, p.y as f32, p.z as f32],
                size_px: 4.0,
                colour: red_to_blue(levels[i]),
            }
        })),
        ParticleStyle::Frames => f.lines.push(particle_frames(g, particles, size, on_top)),
    }
}

fn points_batch(cloud: &[Vector3<f64>], size_px: f32, colour: [f32; 4]) -> Vec<PointInstance> {
    cloud.iter().map(|p| PointInstance { position: [p.x as f32, p.y as f32, p.z as f32], size_px, colour }).collect()
}

/// A unit cube instance stretched into a bar from `a` to `b`, `thick` wide.
fn bar(a: Vector3<f64>, b: Vector3<f64>, thick: f64, colour: [f32; 4]) -> MeshInstance {
    let d = b - a;
    let len = d.norm().max(1e-9);
    let rot = UnitQuaternion::rotation_between(&Vector3::x(), &d)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI));
    let pose = Pose::from_parts(((a + b) / 2.0).into(), rot);
    scaled_inst(&pose, Vector3::new(len, thick, thick), colour)
}

/// Beads (small spheres) at the points of a trail.
fn beads(points: &[Vector3<f64>], radius: f64, colour: [f32; 4]) -> Vec<MeshInstance> {
    points
        .iter()
        .map(|p| {
            scaled_inst(&Pose::from_parts((*p).into(), UnitQuaternion::identity()), Vector3::repeat(radius), colour)
        })
        .collect()
}

fn lines(vertices: Vec<super::gpu::LineVertex>, on_top: bool) -> LineBatch {
    LineBatch {
        vertices: Arc::new(vertices),
        instances: vec![LineInstance { model: IDENTITY, colour: [1.0; 4] }],
        on_top,
    }
}

/// The capture of one camera: the textured object on the table (render it with depth).
fn capture_frame(g: &SceneGraphics, scene: &Scene, eye: Eye) -> Frame {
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

/// The grasps drawn of `run` with `layers`: the solid one — the selected one, else the grasp
/// planning reached for (the best-scored one whose approach is free), else the best-scored —
/// and those drawn as ghosts
/// (kept ones; [`GraspSet`] says which), the solid one left out.
pub fn drawn_grasps(run: &RunView, layers: &Layers) -> (Option<usize>, Vec<usize>) {
    let (Some(gr), Some(set)) = (run.grasp, layers.grasps) else { return (None, vec![]) };
    let valid = |k: &usize| *k < gr.candidates.len();
    let chosen = run.selected_grasp.filter(valid).or(run.planning.and_then(|p| p.grasp_candidate)).or(gr.best);
    let mut shown = crate::planning::ranked(gr);
    if let GraspSet::Top(n) = set {
        shown.truncate(n);
    }
    shown.retain(|&k| Some(k) != chosen);
    (chosen, shown)
}

/// Paints the outline of `mask` (non-zero = in; the image's size, else nothing is painted) one
/// pixel wide: the pixels inside with a 4-neighbour outside.
pub fn paint_mask_outline(img: &mut image::RgbaImage, mask: &image::GrayImage, colour: [u8; 3]) {
    if mask.dimensions() == img.dimensions() {
        let m: Vec<bool> = mask.pixels().map(|v| v[0] > 0).collect();
        paint_contour(img, &m, colour, 1);
    }
}

/// The perception's overlay on one eye's image: the mask's outline (green), the rejected best
/// candidates (grey) and the matched features (yellow circles).
fn paint_matches(img: &mut image::RgbaImage, ic: &crate::pipeline::images::ImageCloud, eye: Eye) {
    use imageproc::drawing::{draw_filled_circle_mut, draw_hollow_circle_mut};
    let p = &ic.perceived;
    let mask = match eye {
        Eye::Left => &p.left_mask,
        Eye::Right => &p.right_mask,
    };
    paint_mask_outline(img, mask, [40, 220, 60]);
    let px = |pair: (&[f64; 2], &[f64; 2])| match eye {
        Eye::Left => (pair.0[0].round() as i32, pair.0[1].round() as i32),
        Eye::Right => (pair.1[0].round() as i32, pair.1[1].round() as i32),
    };
    for (l, r) in &p.cloud.rejected {
        draw_filled_circle_mut(img, px((l, r)), 1, image::Rgba([160, 160, 160, 255]));
    }
    for m in &p.cloud.matches {
        draw_hollow_circle_mut(img, px((&m.left, &m.right)), 2, image::Rgba([255, 220, 0, 255]));
    }
}

/// Paints the boundary of `mask` (pixels inside with a neighbour outside), `width` pixels thick.
fn paint_contour(img: &mut image::RgbaImage, mask: &[bool], colour: [u8; 3], width: i32) {
    let (w, h) = (img.width() as i32, img.height() as i32);
    let at = |x: i32, y: i32| x >= 0 && y >= 0 && x < w && y < h && mask[(y * w + x) as usize];
    for y in 0..h {
        for x in 0..w {
            if !at(x, y) {
                continue;
            }
            let edge = (-width..=width).any(|d| !at(x + d, y) || !at(x, y + d));
            if edge {
                img.put_pixel(x as u32, y as u32, image::Rgba([colour[0], colour[1], colour[2], 255]));
            }
        }
    }
}

/// Writes `text` with the 8 × 8 bitmap font at `scale`, top-left corner (x, y).
fn paint_text(img: &mut image::RgbaImage, x: i64, y: i64, text: &str, scale: i64, colour: [u8; 3]) {
    use font8x8::UnicodeFonts;
    for (k, ch) in text.chars().enumerate() {
        let Some(rows) = font8x8::BASIC_FONTS.get(ch) else { continue };
        for (r, bits) in rows.iter().enumerate() {
            for c in 0..8 {
                if bits & (1 << c) == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let (px, py) = (x + (k as i64 * 8 + c) * scale + dx, y + r as i64 * scale + dy);
                        if px >= 0 && py >= 0 && px < img.width() as i64 && py < img.height() as i64 {
                            img.put_pixel(px as u32, py as u32, image::Rgba([colour[0], colour[1], colour[2], 255]));
                        }
                    }
                }
            }
        }
    }
}

/// A red → blue colour bar in the lower right corner (low values red, high blue), labelled.
pub fn paint_colour_bar(img: &mut image::RgbaImage, title: &str, text: [u8; 3]) {
    let (w, h) = (img.width(), img.height());
    let (bw, bh) = ((w / 5).max(20), (h / 40).max(6));
    let text_w = 8 * if h >= 600 { 2 } else { 1 } * 5;
    let (x0, y0) = (w.saturating_sub(bw + 12 + text_w), h.saturating_sub(bh + 12));
    for x in 0..bw {
        let c = red_to_blue(x as f64 / (bw - 1).max(1) as f64);
        let to =
            |v: f32| (if v <= 0.0031308 { v * 12.92 } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 } * 255.0).round() as u8;
        for y in 0..bh {
            img.put_pixel(x0 + x, y0 + y, image::Rgba([to(c[0]), to(c[1]), to(c[2]), 255]));
        }
    }
    for x in 0..bw + 2 {
        for y in [y0 - 1, y0 + bh] {
            img.put_pixel(x0 + x - 1, y, image::Rgba([20, 20, 20, 255]));
        }
    }
    let scale = if h >= 600 { 2 } else { 1 };
    let line = 10 * scale;
    let (x0, y0, bw) = (x0 as i64, y0 as i64, bw as i64);
    paint_text(img, x0, y0 - line - 2, title, scale, text);
    paint_text(img, x0 - 8 * scale * 4, y0 + (bh as i64 - 8 * scale) / 2, "low", scale, text);
    paint_text(img, x0 + bw + 4, y0 + (bh as i64 - 8 * scale) / 2, "high", scale, text);
}

/// Left and right side by side.
pub fn side_by_side(a: &image::RgbaImage, b: &image::RgbaImage) -> image::RgbaImage {
    let mut out =
        image::RgbaImage::from_pixel(a.width() + b.width() + 8, a.height().max(b.height()), image::Rgba([255; 4]));
    image::imageops::overlay(&mut out, a, 0, 0);
    image::imageops::overlay(&mut out, b, (a.width() + 8) as i64, 0);
    out
}

/// A camera for a 3-D view: the scene's `[render]` settings when given, else framing `centre`,
/// `radius` from the front-right, above.
pub fn view_camera(scene: &Scene, centre: Vector3<f64>, radius: f64, width: u32, height: u32) -> Camera {
    let r = &scene.file.render;
    match (r.eye, r.look_at) {
        (Some(e), Some(t)) => look_at(Vector3::from(e), Vector3::from(t), Vector3::z(), r.fov_y_deg, width, height),
        _ => {
            let from = r.view_from.map(Vector3::from).unwrap_or(Vector3::new(0.9, -0.8, 0.65));
            framing(centre, radius, from, r.fov_y_deg, width, height)
        }
    }
}

/// The frame of a 3-D view (for an offscreen image or a window) drawing `layers`; `view` frames
/// it, `camera` overrides the framing.
#[allow(clippy::too_many_arguments)]
pub fn frame_3d(
    g: &SceneGraphics,
    scene: &Scene,
    run: &RunView,
    view: View,
    layers: &Layers,
    width: u32,
    height: u32,
    camera: Option<Camera>,
) -> Result<Frame, RenderError> {
    let setup = &scene.grasp_setup;
    let obj = scene.true_pose.translation.vector;
    // Framing.
    let path_pts: Vec<Vector3<f64>> = run
        .planning
        .filter(|p| p.result.success)
        .map(|p| p.result.end_effector.iter().map(|e| Vector3::from(*e)).collect())
        .unwrap_or_default();
    let (centre, radius) = match view {
        View::Particles => {
            let pts: Vec<Vector3<f64>> = run.particles.iter().map(|p| p.pose.translation.vector).collect();
            let (c, r) = if pts.is_empty() { (obj, 0.0) } else { crate::math::bounding_sphere(&pts) };
            (c, r + 1.5 * g.object_radius)
        }
        View::Grasps => (obj, 2.0 * g.object_radius + 0.05),
        View::Path | View::Overview => {
            let mut pts = path_pts.clone();
            pts.push(obj);
            pts.push(setup.base.translation.vector + Vector3::new(0.0, 0.0, 0.25));
            let (c, r) = crate::math::bounding_sphere(&pts);
            (c, r + 0.08)
        }
        View::Stereo | View::Left | View::Right => {
            return Err(RenderError::Invalid("the stereo views are not 3-D views".into()))
        }
    };
    let cam = camera.unwrap_or_else(|| view_camera(scene, centre, radius, width, height));
    let mut f = Frame::new(cam);
    f.far = 50.0;
    if layers.table {
        f.meshes.extend(g.table_batch());
    }
    if layers.robot {
        f.meshes.extend(g.robot_batches(scene, &setup.start, srgb(ROBOT.0, ROBOT.1, ROBOT.2, 1.0), false, false));
    }
    if layers.true_pose {
        let see_through = layers.true_see_through;
        f.meshes.push(MeshBatch {
            mesh: g.object.clone(),
            instances: vec![g.object_instance(&scene.true_pose, !see_through, if see_through { 0.3 } else { 1.0 })],
            translucent: see_through,
        });
    }
    if let Some(ml) = run.most_likely.and_then(|i| run.particles.get(i)).filter(|_| layers.most_likely) {
        let ghost = inst(&ml.pose, srgb(40, 180, 90, 0.35));
        f.meshes.push(MeshBatch { mesh: g.object.clone(), instances: vec![ghost], translucent: true });
    }
    if layers.cloud {
        f.points = points_batch(run.cloud, layers.cloud_px, srgb(250, 210, 30, 1.0));
    }
    if let Some(style) = layers.particles.filter(|_| !run.particles.is_empty()) {
        add_particles(&mut f, g, run.particles, style, layers.particle_size * g.object_radius, false);
    }
    if let Some(an) = run.analysis {
        add_analysis(&mut f, g, an, layers, radius);
    }
    if let Some(gr) = run.grasp.filter(|_| layers.grasps.is_some()) {
        let max = gr.candidates.iter().map(|c| c.score).fold(0.0, f64::max).max(1e-12);
        let mut ghosts = Vec::new();
        let mut dropped = Vec::new();
        let (chosen, shown) = drawn_grasps(run, layers);
        for (k, c) in gr.candidates.iter().enumerate() {
            if Some(k) == chosen {
                continue;
            }
            if shown.contains(&k) {
                let mut col = red_to_blue(c.score / max);
                col[3] = 0.45;
                ghosts.push(inst(&c.candidate.pose, col));
            } else if layers.grasps == Some(GraspSet::All) && c.status != "ok" {
                dropped.push(inst(&c.candidate.pose, srgb(150, 150, 150, 0.05)));
            }
        }
        f.meshes.push(MeshBatch { mesh: g.hand.clone(), instances: dropped, translucent: true });
        f.meshes.push(MeshBatch { mesh: g.hand.clone(), instances: ghosts, translucent: true });
        if let Some(b) = chosen {
            let c = &gr.candidates[b];
            f.meshes.push(MeshBatch {
                mesh: g.hand.clone(),
                instances: vec![inst(&c.candidate.pose, red_to_blue(c.score / max))],
                translucent: false,
            });
            if layers.approach {
                let p = c.candidate.pose.translation.vector;
                let a = Vector3::from(c.candidate.approach);
                f.lines.push(lines(polyline(&[p - a * 0.1, p], [0.05, 0.05, 0.05, 1.0]), true));
            }
        }
    }
    if let Some(pl) = run.planning.filter(|p| p.result.success) {
        // Palm trails: T-RRT in blue, the RRT-Connect baseline in orange.
        if layers.trrt {
            f.meshes.push(MeshBatch {
                mesh: g.bead.clone(),
                instances: beads(&path_pts, 0.003, srgb(20, 80, 240, 1.0)),
                translucent: false,
            });
            f.lines.push(lines(polyline(&path_pts, srgb(20, 80, 240, 1.0)), false));
        }
        if let Some(b) = pl.baseline.as_ref().filter(|b| b.success && layers.rrt_connect) {
            let pts: Vec<Vector3<f64>> = b.end_effector.iter().map(|e| Vector3::from(*e)).collect();
            f.meshes.push(MeshBatch {
                mesh: g.bead.clone(),
                instances: beads(&pts, 0.002, srgb(240, 120, 20, 1.0)),
                translucent: false,
            });
            f.lines.push(lines(polyline(&pts, srgb(240, 120, 20, 1.0)), false));
        }
        if layers.arm_ghosts && pl.result.path.len() > 1 {
            let n = pl.result.path.len();
            for k in 1..=5 {
                let x = &pl.result.path[(k * (n - 1)) / 5];
                let q = setup.chain.configuration(&setup.robot, &setup.start, x);
                f.meshes.extend(g.robot_batches(scene, &q, srgb(90, 140, 230, 0.25), true, true));
            }
        }
    }
    Ok(f)
}

/// The analysis layers: the mean pose (a violet ghost of the object), the position axes as bars of ±3σ
/// (magenta, violet, cyan: largest first), the orientation axes as dark bars from the mean (1 cm
/// per 10° of 3σ; grey along a symmetry axis) and the 3σ position ellipsoid; bars are as thick
/// as suits a view of `radius`.
fn add_analysis(f: &mut Frame, g: &SceneGraphics, an: &Analysis, layers: &Layers, radius: f64) {
    let m = an.mean.translation.vector;
    let pa = &an.principal_axes;
    let thick = 0.0015 * (radius / 0.1).clamp(0.5, 4.0);
    let mut bars = Vec::new();
    for k in 0..3 {
        if layers.position_axes {
            let len = (3.0 * pa.position.std[k]).max(0.004);
            let c = [srgb(230, 30, 160, 1.0), srgb(140, 40, 230, 1.0), srgb(30, 170, 230, 1.0)][k];
            bars.push(bar(m - pa.position.axes[k] * len, m + pa.position.axes[k] * len, thick, c));
        }
        if layers.orientation_axes {
            let olen = (pa.orientation_std_deg[k] * 3.0 / 10.0 * 0.01).max(0.004);
            let oc = if pa.orientation_is_symmetry_axis[k] { srgb(150, 150, 150, 1.0) } else { srgb(30, 30, 30, 1.0) };
            bars.push(bar(m, m + pa.orientation.axes[k] * olen, thick * 0.7, oc));
        }
    }
    f.meshes.push(MeshBatch { mesh: g.cube.clone(), instances: bars, translucent: false });
    if layers.mean_pose {
        let ghost = inst(&an.mean, srgb(150, 70, 220, 0.35));
        f.meshes.push(MeshBatch { mesh: g.object.clone(), instances: vec![ghost], translucent: true });
    }
    if layers.ellipsoid {
        let axes = Matrix3::from_columns(&pa.position.axes);
        let rot =
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(if axes.determinant() < 0.0 {
                Matrix3::from_columns(&[pa.position.axes[0], pa.position.axes[1], -pa.position.axes[2]])
            } else {
                axes
            }));
        let scale = Vector3::from(pa.position.std.map(|s| (3.0 * s).max(1e-4)));
        f.meshes.push(MeshBatch {
            mesh: g.sphere.clone(),
            instances: vec![scaled_inst(&Pose::from_parts(m.into(), rot), scale, srgb(120, 60, 200, 0.18))],
            translucent: true,
        });
    }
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
    pub graphics: SceneGraphics,
}

impl<'a> Figures<'a> {
    pub fn new(ctx: &'a RenderContext, scene: &Scene) -> Result<Self, RenderError> {
        Ok(Self {
            ctx,
            single: Renderer::new(ctx, 1),
            multi: Renderer::new(ctx, 4),
            graphics: SceneGraphics::new(scene)?,
        })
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
        self.stereo_overlay(run, eye, &base, &layers)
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
    /// (as `layers` asks), the true contour, the perception's matches and the colour bar.
    pub fn stereo_overlay(
        &self,
        run: &RunView,
        eye: Eye,
        base: &StereoBase,
        layers: &Layers,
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
        let mut img = self.multi.render(self.ctx, &f, false)?.image;
        if let Some(mask) = &base.silhouette {
            paint_contour(&mut img, mask, [230, 20, 20], 1);
        }
        if let Some(ic) = run.images {
            paint_matches(&mut img, ic, eye);
        }
        paint_colour_bar(&mut img, "particle likelihood", [20, 20, 20]);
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
        let f = frame_3d(&self.graphics, scene, run, view, layers, width, height, None)?;
        let mut img = self.multi.render(self.ctx, &f, false)?.image;
        let title = match view {
            View::Grasps => "grasp score",
            View::Particles => "particle likelihood",
            _ => "likelihood / score",
        };
        paint_colour_bar(&mut img, title, [20, 20, 20]);
        Ok(img)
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
