//! The 3-D view's frame: what each [`Layers`] switch draws — table, robot, true and most likely
//! poses, cloud, particles in their style, the analysis (mean pose, principal axes, ellipsoid),
//! the grasp ghosts and the chosen grasp, the palm trails and arm ghosts — framed for a view.

use super::*;
use crate::analysis::Analysis;
use crate::estimation::Particle;
use crate::math::Pose;
use crate::perception::Camera;
use crate::planning::{PathReport, PlanningReport};
use crate::render::camera::{framing, look_at, model_matrix};
use crate::render::context::RenderError;
use crate::render::geometry::polyline;
use crate::render::gpu::{LineInstance, MeshInstance, PointInstance, IDENTITY};
use crate::render::layers::{GraspSet, Layers, ParticleStyle};
use crate::render::renderer::{Frame, LineBatch, MeshBatch};
use crate::render::{red_to_blue, srgb};
use crate::scene::Scene;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use std::sync::Arc;

/// Likelihood of each particle relative to the likeliest (weight / largest weight, in [0, 1]).
pub fn likelihood_levels(particles: &[Particle]) -> Vec<f64> {
    let max = particles.iter().map(|p| p.weight).fold(0.0, f64::max);
    particles.iter().map(|p| if max > 0.0 { (p.weight / max).clamp(0.0, 1.0) } else { 1.0 }).collect()
}

/// Particle indices, least likely first (so that the likeliest are drawn last, on top).
pub(super) fn by_likelihood(levels: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..levels.len()).collect();
    order.sort_by(|&a, &b| levels[a].total_cmp(&levels[b]).then(a.cmp(&b)));
    order
}

/// Particle frames (one instanced draw), `size` m long, coloured by likelihood.
pub(super) fn particle_frames(g: &SceneGraphics, particles: &[Particle], size: f64, on_top: bool) -> LineBatch {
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
pub(super) fn add_particles(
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

pub(super) fn points_batch(cloud: &[Vector3<f64>], size_px: f32, colour: [f32; 4]) -> Vec<PointInstance> {
    cloud.iter().map(|p| PointInstance { position: [p.x as f32, p.y as f32, p.z as f32], size_px, colour }).collect()
}

/// A unit cube instance stretched into a bar from `a` to `b`, `thick` wide.
pub(super) fn bar(a: Vector3<f64>, b: Vector3<f64>, thick: f64, colour: [f32; 4]) -> MeshInstance {
    let d = b - a;
    let len = d.norm().max(1e-9);
    let rot = UnitQuaternion::rotation_between(&Vector3::x(), &d)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI));
    let pose = Pose::from_parts(((a + b) / 2.0).into(), rot);
    scaled_inst(&pose, Vector3::new(len, thick, thick), colour)
}

/// Beads (small spheres) at the points of a trail.
pub(super) fn beads(points: &[Vector3<f64>], radius: f64, colour: [f32; 4]) -> Vec<MeshInstance> {
    points
        .iter()
        .map(|p| {
            scaled_inst(&Pose::from_parts((*p).into(), UnitQuaternion::identity()), Vector3::repeat(radius), colour)
        })
        .collect()
}

pub(super) fn lines(vertices: Vec<crate::render::gpu::LineVertex>, on_top: bool) -> LineBatch {
    LineBatch {
        vertices: Arc::new(vertices),
        instances: vec![LineInstance { model: IDENTITY, colour: [1.0; 4] }],
        on_top,
    }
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

/// Radius of the bead marking the palm of a robot drawn along its path (m).
pub const PALM_BEAD_M: f64 = 0.008;

/// The colour of a planned path: T-RRT blue, the RRT-Connect baseline orange.
fn path_colour(baseline: bool) -> [f32; 4] {
    if baseline {
        srgb(240, 120, 20, 1.0)
    } else {
        srgb(20, 80, 240, 1.0)
    }
}

/// The successful path the robot follows: the baseline's, else T-RRT's; `None` if that planner
/// did not run or failed.
pub fn followed_path(planning: &PlanningReport, baseline: bool) -> Option<&PathReport> {
    let path = if baseline { planning.baseline.as_ref()? } else { &planning.result };
    path.success.then_some(path)
}

/// The chain values `layers.robot_at` of the way along the path the robot follows (T-RRT's, or
/// the baseline's), by joint-space arc length; `None` at the start (`robot_at` 0) or without a
/// successful path.
pub fn robot_along_path(run: &RunView, layers: &Layers) -> Option<Vec<f64>> {
    let path = followed_path(run.planning?, layers.robot_on_baseline)?;
    (layers.robot_at > 0.0).then(|| crate::planning::path::at_fraction(&path.path, layers.robot_at))?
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
        let along = robot_along_path(run, layers);
        let q = along
            .as_ref()
            .map_or_else(|| setup.start.clone(), |x| setup.chain.configuration(&setup.robot, &setup.start, x));
        f.meshes.extend(g.robot_batches(scene, &q, srgb(ROBOT.0, ROBOT.1, ROBOT.2, 1.0), false, false));
        if along.is_some() {
            // The palm, marked in its path's colour.
            let palm = setup.chain.tip_pose(&setup.robot, &setup.base, &q, &setup.mount).translation.vector;
            f.meshes.push(MeshBatch {
                mesh: g.bead.clone(),
                instances: beads(&[palm], PALM_BEAD_M, path_colour(layers.robot_on_baseline)),
                translucent: false,
            });
        }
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
    if let Some(cov) = run.cloud_covariance.filter(|c| layers.noise_ellipsoids && c.len() == run.cloud.len()) {
        let instances = run.cloud.iter().zip(cov).map(|(p, c)| noise_ellipsoid(p, c)).collect();
        f.meshes.push(MeshBatch { mesh: g.sphere.clone(), instances, translucent: true });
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
            } else if layers.grasps == Some(GraspSet::All) && !c.status.is_ok() {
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
                instances: beads(&path_pts, 0.003, path_colour(false)),
                translucent: false,
            });
            f.lines.push(lines(polyline(&path_pts, path_colour(false)), false));
        }
        if let Some(b) = pl.baseline.as_ref().filter(|b| b.success && layers.rrt_connect) {
            let pts: Vec<Vector3<f64>> = b.end_effector.iter().map(|e| Vector3::from(*e)).collect();
            f.meshes.push(MeshBatch {
                mesh: g.bead.clone(),
                instances: beads(&pts, 0.002, path_colour(true)),
                translucent: false,
            });
            f.lines.push(lines(polyline(&pts, path_colour(true)), false));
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

/// The 2σ ellipsoid of covariance `c` (m²) about point `p`: the unit sphere scaled by twice the
/// square roots of its eigenvalues along its eigenvectors.
fn noise_ellipsoid(p: &Vector3<f64>, c: &Matrix3<f64>) -> MeshInstance {
    let eig = c.symmetric_eigen();
    let mut axes = eig.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.set_column(2, &-axes.column(2));
    }
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(axes));
    let scale = eig.eigenvalues.map(|v| 2.0 * v.max(0.0).sqrt().max(1e-5));
    scaled_inst(&Pose::from_parts((*p).into(), rot), scale, srgb(250, 190, 30, 0.25))
}

/// The analysis layers: the mean pose (a violet ghost of the object), the position axes as bars of ±3σ
/// (magenta, violet, cyan: largest first), the orientation axes as dark bars from the mean (1 cm
/// per 10° of 3σ; grey along a symmetry axis) and the 3σ position ellipsoid; bars are as thick
/// as suits a view of `radius`.
pub(super) fn add_analysis(f: &mut Frame, g: &SceneGraphics, an: &Analysis, layers: &Layers, radius: f64) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_noise_ellipsoid_is_the_unit_sphere_stretched_to_twice_the_covariances_sigmas() {
        // Long (3 mm) along a slanted ray, 0.4 mm across it.
        let u = Vector3::new(1.0, 2.0, -0.5).normalize();
        let c = Matrix3::identity() * 0.0004f64.powi(2) + u * u.transpose() * (0.003f64.powi(2) - 0.0004f64.powi(2));
        let p = Vector3::new(0.3, -0.1, 0.05);
        let m = noise_ellipsoid(&p, &c).model;
        // Columns 0–2: the linear part A (column-major); A·Aᵀ = (2σ)²-scaled covariance = 4C.
        let a = Matrix3::from_fn(|r, k| m[k][r] as f64);
        let aat = a * a.transpose();
        assert!((aat - c * 4.0).amax() < 1e-9, "{aat} vs {}", c * 4.0);
        assert!(a.determinant() > 0.0, "a proper rotation");
        let centre = Vector3::new(m[3][0] as f64, m[3][1] as f64, m[3][2] as f64);
        assert!((centre - p).norm() < 1e-6);
    }
}
