//! The renderer: shaders validated by naga, captures checked
//! against the pinhole model and the object's texture, and snapshot images of the bundled scenes.
//!
//! The GPU tests run on the GL backend (Mesa's llvmpipe on a machine without a GPU), pinned so
//! that the snapshots do not depend on what else is installed. `POSEGRASP_UPDATE_SNAPSHOTS=1`
//! rewrites the references in `tests/snapshots/`; on a mismatch the new image and a difference
//! image are written next to the test binary's temporary folder.

#[path = "../crates/core/tests/common/mod.rs"]
mod common;

use common::{load, run_seed};
use nalgebra::{Point2, Vector3};
use posegrasp::render::views::{likelihood_levels, Eye, Figures, RunView, View};
use posegrasp::render::RenderContext;
use posegrasp::report::Chained;
use std::path::{Path, PathBuf};

const BACKEND: posegrasp::render::Backend = posegrasp::render::Backend::Gl;

fn context() -> RenderContext {
    RenderContext::headless(Some(BACKEND)).unwrap_or_else(|e| panic!("the render tests need a GL adapter: {e}"))
}

#[test]
fn every_shader_is_valid_wgsl() {
    use posegrasp::render::common::{source, SHADERS};
    // Every file in shaders/ is bundled, and every bundled shader, as compiled, validates.
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut files = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) == Some("wgsl") {
            let name = path.file_name().unwrap().to_str().unwrap().to_string();
            let bundled = SHADERS.iter().find(|(n, _)| *n == name).unwrap_or_else(|| panic!("{name} is not bundled"));
            assert_eq!(std::fs::read_to_string(&path).unwrap(), bundled.1, "{name}: bundled text is the file's");
            files.push(name);
        }
    }
    assert_eq!(files.len(), SHADERS.len(), "every bundled shader is in shaders/");
    for (name, _) in SHADERS {
        let src = source(name);
        let module =
            naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&src)));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}: {e:?}"));
    }
}

/// Pixels where two images differ.
fn differs(a: &image::RgbaImage, b: &image::RgbaImage) -> Vec<bool> {
    a.pixels().zip(b.pixels()).map(|(p, q)| (0..3).any(|k| p[k].abs_diff(q[k]) > 2)).collect()
}

fn chroma(p: &image::Rgba<u8>) -> u8 {
    p[0].max(p[1]).max(p[2]) - p[0].min(p[1]).min(p[2])
}

#[test]
fn a_particle_at_the_true_pose_lands_on_the_captured_silhouette() {
    let ctx = context();
    let scene = load("box_front");
    let figs = Figures::new(&ctx, &scene).unwrap();
    let cap = figs.capture(&scene, Eye::Left).unwrap();
    // The object's pixels: where the capture differs from the same capture without the object
    // (the object moved 10 m away).
    let mut empty = scene.clone();
    empty.true_pose.translation.vector += Vector3::new(0.0, 0.0, -10.0);
    let bare = figs.capture(&empty, Eye::Left).unwrap();
    let object = differs(&cap.image, &bare.image);
    let cam = scene.rig.left;
    let particle = figs.silhouette(&cam, &scene.true_pose).unwrap();
    let inter = object.iter().zip(&particle).filter(|(a, b)| **a && **b).count();
    let union = object.iter().zip(&particle).filter(|(a, b)| **a || **b).count();
    assert!(union > 2000, "the box covers a good part of the image ({union} px)");
    let iou = inter as f64 / union as f64;
    assert!(iou > 0.98, "silhouette of the particle at the true pose vs the captured object: IoU {iou:.3}");
    // Independently of the GPU: the box's corners projected by the pinhole model lie on (within
    // 1.5 px of) the captured object.
    let (w, h) = (cam.intrinsics.width as i64, cam.intrinsics.height as i64);
    let posegrasp::geometry::Shape::Box { half } = scene.model.shape else { panic!("a box") };
    for corner in 0..8 {
        let s = Vector3::new([-1.0, 1.0][corner & 1], [-1.0, 1.0][(corner >> 1) & 1], [-1.0, 1.0][(corner >> 2) & 1]);
        let world = scene.true_pose * nalgebra::Point3::from(half.component_mul(&s));
        let Some(px) = cam.project(&world.coords) else { continue };
        let near = (-2..=2).any(|dy: i64| {
            (-2..=2).any(|dx: i64| {
                let (x, y) = (px.x.round() as i64 + dx, px.y.round() as i64 + dy);
                x >= 0 && y >= 0 && x < w && y < h && object[(y * w + x) as usize]
            })
        });
        assert!(near, "corner {corner} projects to {px:?}, off the captured box");
    }
    // Depth: at the pixel of the front face's centre, the depth is its distance along the view.
    let front = scene.true_pose * nalgebra::Point3::new(-half.x, 0.0, 0.0);
    let px: Point2<f64> = cam.project(&front.coords).unwrap();
    let z_true = cam.pose.inverse_transform_point(&front).z;
    let depth =
        cap.depth.as_ref().unwrap()[(px.y.round() as u32 * cam.intrinsics.width + px.x.round() as u32) as usize];
    assert!((depth as f64 - z_true).abs() < 0.002, "depth {depth} m vs {z_true} m at the front face's centre");
    // Nothing drawn above the horizon: infinite depth in the top-left corner.
    assert!(cap.depth.as_ref().unwrap()[0].is_infinite());
}

#[test]
fn captured_object_pixels_come_from_its_texture_and_only_inside_the_textured_region() {
    let ctx = context();
    for name in ["box_front", "cylinder_front"] {
        let scene = load(name);
        let figs = Figures::new(&ctx, &scene).unwrap();
        let cam = scene.rig.left;
        let cap = figs.capture(&scene, Eye::Left).unwrap();
        let mask = figs.silhouette(&cam, &scene.true_pose).unwrap();
        let depth = cap.depth.as_ref().unwrap();
        let w = cam.intrinsics.width;
        let (lo, hi) = (scene.file.sensor.texture_min, scene.file.sensor.texture_max);
        let (mut tex, mut tex_sat, mut plain, mut plain_sat, mut table, mut table_sat) = (0, 0, 0, 0, 0, 0);
        for (i, p) in cap.image.pixels().enumerate() {
            let (x, y) = ((i as u32 % w) as f64, (i as u32 / w) as f64);
            let d = depth[i] as f64;
            if !d.is_finite() {
                continue;
            }
            // Back-project the pixel to the surface point it shows, in the model frame.
            let ray = cam.ray(&Point2::new(x, y));
            let along = ray.dot(&cam.pose.transform_vector(&Vector3::z()));
            let world = cam.centre() + ray * (d / along);
            let local = scene.true_pose.inverse_transform_point(&world.into()).coords;
            let in_band = match (lo, hi) {
                (Some(a), Some(b)) => (0..3).all(|k| local[k] >= a[k] + 0.002 && local[k] <= b[k] - 0.002),
                _ => true,
            };
            let sat = chroma(p) > 60;
            if mask[i] && in_band {
                tex += 1;
                tex_sat += sat as usize;
            } else if mask[i] {
                let near_edge = match (lo, hi) {
                    (Some(a), Some(b)) => {
                        (0..3).any(|k| (local[k] - a[k]).abs() < 0.003 || (local[k] - b[k]).abs() < 0.003)
                    }
                    _ => false,
                };
                if !near_edge {
                    plain += 1;
                    plain_sat += sat as usize;
                }
            } else {
                table += 1;
                table_sat += (chroma(p) > 15) as usize;
            }
        }
        eprintln!("{name}: textured {tex_sat}/{tex} saturated, plain {plain_sat}/{plain}, table {table_sat}/{table}");
        assert!(tex > 1000, "{name}: the textured region is in view");
        assert!(tex_sat as f64 > 0.8 * tex as f64, "{name}: the textured region shows the texture");
        assert!((table_sat as f64) < 0.01 * table as f64, "{name}: the table is uniform grey");
        if plain > 0 {
            assert!(
                (plain_sat as f64) < 0.02 * plain as f64,
                "{name}: outside the textured region the object is plain"
            );
        }
    }
}

/// Compares with `tests/snapshots/<name>.png` (or writes it when asked to).
fn snapshot(name: &str, img: &image::RgbaImage) {
    let refs = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots");
    let path = refs.join(format!("{name}.png"));
    if std::env::var("POSEGRASP_UPDATE_SNAPSHOTS").is_ok_and(|v| v == "1")
        || !path.exists() && std::env::var("CI").is_err()
    {
        std::fs::create_dir_all(&refs).unwrap();
        img.save(&path).unwrap();
        eprintln!("wrote the reference {}", path.display());
        return;
    }
    let reference = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (regenerate with POSEGRASP_UPDATE_SNAPSHOTS=1)", path.display()))
        .to_rgba8();
    assert_eq!(reference.dimensions(), img.dimensions(), "{name}: size");
    let tolerance = 24u8;
    let mut diff = image::RgbaImage::new(img.width(), img.height());
    let mut bad = 0usize;
    for (x, y, p) in img.enumerate_pixels() {
        let q = reference.get_pixel(x, y);
        let d = (0..3).map(|k| p[k].abs_diff(q[k])).max().unwrap();
        if d > tolerance {
            bad += 1;
        }
        diff.put_pixel(x, y, image::Rgba([d.saturating_mul(4), if d > tolerance { 255 } else { 0 }, 0, 255]));
    }
    let allowed = (img.width() * img.height()) as usize / 200;
    if bad > allowed {
        let out = Path::new(env!("CARGO_TARGET_TMPDIR"));
        img.save(out.join(format!("{name}.new.png"))).unwrap();
        diff.save(out.join(format!("{name}.diff.png"))).unwrap();
        panic!(
            "{name}: {bad} pixels differ by more than {tolerance} (allowed {allowed}); see {}/{name}.new.png and .diff.png",
            out.display()
        );
    }
}

#[test]
fn snapshots_of_the_bundled_scenes() {
    let ctx = context();
    for name in ["box_front", "cylinder_front"] {
        let scene = load(name);
        let (rep, est, an) = {
            let mut s = scene.clone();
            s.file.seed = scene.file.seed;
            posegrasp::pipeline::run_scene(&s, &Default::default()).unwrap()
        };
        let cloud = rep.sensor.cloud();
        let run = RunView::of_run(&rep, &est, &an, &cloud);
        let figs = Figures::new(&ctx, &scene).unwrap();
        snapshot(&format!("{name}_left"), &figs.view(&scene, &run, View::Left, 0, 0).unwrap());
        snapshot(&format!("{name}_overview"), &figs.view(&scene, &run, View::Overview, 480, 270).unwrap());
        // The same scene renders to the same image.
        let again = figs.view(&scene, &run, View::Overview, 480, 270).unwrap();
        assert_eq!(again, figs.view(&scene, &run, View::Overview, 480, 270).unwrap(), "{name}: deterministic");
    }
}

#[test]
fn likelihood_colours_run_from_red_to_blue() {
    let scene = load("ball");
    let (_, est, _) = run_seed(&scene, 1);
    let levels = likelihood_levels(&est.particles);
    // The colours are the particle weights: the heaviest particle is at the blue end (the most
    // likely pose, chosen on every point of the cloud, need not be the heaviest on the reduced one).
    let heaviest =
        (0..est.particles.len()).max_by(|&a, &b| est.particles[a].weight.total_cmp(&est.particles[b].weight)).unwrap();
    assert!((levels[heaviest] - 1.0).abs() < 1e-12, "the heaviest particle is at the blue end");
    assert!(levels.iter().all(|l| (0.0..=1.0).contains(l)));
    let red = posegrasp::render::red_to_blue(0.0);
    let blue = posegrasp::render::red_to_blue(1.0);
    assert!(red[0] > 0.9 && red[2] < 0.01 && blue[2] > 0.9 && blue[0] < 0.01);
}

#[test]
fn unknown_backend_and_bad_view_are_clear_errors() {
    let e = "metal3000".parse::<posegrasp::render::Backend>().unwrap_err().chained();
    assert!(e.contains("metal3000") && e.contains("gl, vulkan or all"), "{e}");
    assert_eq!("GLES".parse::<posegrasp::render::Backend>().unwrap(), posegrasp::render::Backend::Gl);
    let e = View::parse("side").unwrap_err().chained();
    assert!(e.contains("side") && e.contains("stereo"), "{e}");
    // A scene whose [render] section is out of range names the field.
    let text = std::fs::read_to_string(common::scene_path("ball")).unwrap() + "\n[render]\nfov_y_deg = 500.0\n";
    let dir = common::temp_dir("bad_render");
    let p = dir.join("bad.toml");
    std::fs::write(&p, text).unwrap();
    let e = posegrasp::scene::Scene::load(&p).unwrap_err().chained();
    assert!(e.contains("render.fov_y_deg"), "{e}");
}

#[test]
fn every_layer_changes_the_picture_and_each_particle_style_draws_differently() {
    use posegrasp::render::layers::{GraspSet, Layers, ParticleStyle};
    let ctx = context();
    let scene = load("box_front");
    let (rep, est, an) = posegrasp::pipeline::run_scene(&scene, &Default::default()).unwrap();
    let cloud = rep.sensor.cloud();
    let plan = rep.planning.as_ref().unwrap();
    assert!(plan.result.success && plan.baseline.as_ref().is_some_and(|b| b.success), "box_front plans both paths");
    let run = RunView::of_run(&rep, &est, &an, &cloud);
    let figs = Figures::new(&ctx, &scene).unwrap();
    // Each layer alone against nothing at all, framed on the robot and its path and on the
    // particles (a close-up): every layer draws something of its own.
    let none = Layers { cloud_px: 4.0, ..Layers::NONE };
    let draw_in = |v: View, l: &Layers| figs.view_3d_with(&scene, &run, v, l, 640, 400).unwrap();
    let draw = |l: &Layers| draw_in(View::Path, l);
    let differing = |a: &image::RgbaImage, b: &image::RgbaImage| {
        a.pixels().zip(b.pixels()).filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 8)).count()
    };
    let (empty, empty_close) = (draw(&none), draw_in(View::Particles, &none));
    type Toggle = fn(&mut Layers);
    let frames = |l: &mut Layers| l.particles = Some(ParticleStyle::Frames);
    let layers: [(&str, Toggle, Toggle); 20] = [
        ("table", |_| {}, |l| l.table = true),
        ("robot", |_| {}, |l| l.robot = true),
        ("true pose", |_| {}, |l| l.true_pose = true),
        ("true pose see-through", |l| l.true_pose = true, |l| l.true_see_through = true),
        ("cloud", |_| {}, |l| l.cloud = true),
        ("cloud point size", |l| l.cloud = true, |l| l.cloud_px = 12.0),
        ("particles", |_| {}, frames),
        ("particle frame length", frames, |l| l.particle_size = 1.0),
        ("most likely", |_| {}, |l| l.most_likely = true),
        ("mean pose", |_| {}, |l| l.mean_pose = true),
        ("ellipsoid", |_| {}, |l| l.ellipsoid = true),
        ("position axes", |_| {}, |l| l.position_axes = true),
        ("orientation axes", |_| {}, |l| l.orientation_axes = true),
        ("grasps", |_| {}, |l| l.grasps = Some(GraspSet::Top(6))),
        ("approach line", |l| l.grasps = Some(GraspSet::Top(1)), |l| l.approach = true),
        ("T-RRT path", |_| {}, |l| l.trrt = true),
        ("RRT-Connect path", |_| {}, |l| l.rrt_connect = true),
        ("arm ghosts", |_| {}, |l| l.arm_ghosts = true),
        ("robot along T-RRT", |l| l.robot = true, |l| l.robot_at = 0.6),
        ("robot along RRT-Connect", |l| (l.robot, l.robot_at) = (true, 0.6), |l| l.robot_on_baseline = true),
    ];
    for (name, before, toggle) in layers {
        let mut off = none;
        before(&mut off);
        let mut on = off;
        toggle(&mut on);
        let (base, base_close) = if off == none {
            (empty.clone(), empty_close.clone())
        } else {
            (draw(&off), draw_in(View::Particles, &off))
        };
        let n = differing(&base, &draw(&on)).max(differing(&base_close, &draw_in(View::Particles, &on)));
        assert!(n >= 10, "switching the {name} layer on changed only {n} pixels");
    }
    let all = Layers { grasps: Some(GraspSet::All), ..none };
    let full = draw(&all);
    // The grasp sets: all > feasible (the rejected ones' faint ghosts) > top 1.
    let set = |g| draw(&Layers { grasps: Some(g), ..all });
    let (feasible, top1) = (set(GraspSet::Feasible), set(GraspSet::Top(1)));
    assert!(differing(&full, &feasible) >= 10, "all vs feasible");
    assert!(differing(&feasible, &top1) >= 10, "feasible vs top 1");
    robot_along_the_path_is_where_the_planner_put_it(&scene, &run, &figs);
    // Each particle style draws its own picture.
    let styles: Vec<image::RgbaImage> =
        ParticleStyle::ALL.iter().map(|&s| draw_in(View::Particles, &Layers { particles: Some(s), ..none })).collect();
    for i in 0..styles.len() {
        for j in i + 1..styles.len() {
            let n = differing(&styles[i], &styles[j]);
            assert!(n >= 10, "{:?} and {:?} differ in {n} pixels", ParticleStyle::ALL[i], ParticleStyle::ALL[j]);
        }
    }
}

/// The robot drawn along a path (the playback, `--robot-at`): at a waypoint's share of the
/// joint-space length its palm bead sits where the planner's report put the palm (computed there
/// by its own forward kinematics), at 0 the picture is the start configuration's, at 1 the palm
/// is at the grasp planning reached for; both paths.
fn robot_along_the_path_is_where_the_planner_put_it(scene: &posegrasp::scene::Scene, run: &RunView, figs: &Figures) {
    use posegrasp::render::layers::Layers;
    use posegrasp::render::views::{frame_3d, PALM_BEAD_M};
    let plan = run.planning.unwrap();
    let base = Layers { robot: true, ..Layers::NONE };
    let palm_beads = |l: &Layers| -> Vec<Vector3<f64>> {
        let f = frame_3d(&figs.graphics, scene, run, View::Path, l, 320, 240, None).unwrap();
        f.meshes
            .iter()
            .flat_map(|b| &b.instances)
            .filter(|i| {
                (Vector3::new(i.model[0][0], i.model[0][1], i.model[0][2]).norm() as f64 - PALM_BEAD_M).abs() < 1e-6
            })
            .map(|i| Vector3::new(i.model[3][0] as f64, i.model[3][1] as f64, i.model[3][2] as f64))
            .collect()
    };
    assert!(palm_beads(&base).is_empty(), "no palm bead at the start");
    let at_start = figs.view_3d_with(scene, run, View::Path, &base, 320, 240).unwrap();
    let zero = figs.view_3d_with(scene, run, View::Path, &Layers { robot_at: 0.0, ..base }, 320, 240).unwrap();
    assert!(at_start == zero, "robot_at 0 is the start configuration");
    for baseline in [false, true] {
        let path = if baseline { plan.baseline.as_ref().unwrap() } else { &plan.result };
        let joint = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
        let steps: Vec<f64> = path.path.windows(2).map(|w| joint(&w[0], &w[1])).collect();
        let total: f64 = steps.iter().sum();
        let mut walked = 0.0;
        for (k, ee) in path.end_effector.iter().enumerate() {
            if k > 0 {
                walked += steps[k - 1];
            }
            let t = walked / total;
            if t == 0.0 || k % 3 != 0 && k + 1 != path.end_effector.len() {
                continue;
            }
            let beads = palm_beads(&Layers { robot_at: t, robot_on_baseline: baseline, ..base });
            assert_eq!(beads.len(), 1, "one palm bead at t = {t}");
            let miss = (beads[0] - Vector3::from(*ee)).norm();
            assert!(
                miss < 1e-5,
                "baseline {baseline}: waypoint {k} (t = {t:.3}): the bead is {miss} m off the report's palm"
            );
        }
        // At 1 the palm is at the grasp planned for (within the IK's tolerance).
        let grasp = run.grasp.unwrap().candidates[plan.grasp_candidate.unwrap()].candidate.pose.translation.vector;
        let end = palm_beads(&Layers { robot_at: 1.0, robot_on_baseline: baseline, ..base })[0];
        assert!(
            (end - grasp).norm() < 2e-3,
            "baseline {baseline}: the palm ends {} m from the grasp",
            (end - grasp).norm()
        );
    }
}

/// The sRGB encoding of a linear value (the exact curve).
fn encode(x: f64) -> f64 {
    if x <= 0.0031308 {
        x * 12.92
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

#[test]
fn the_interactive_renderer_writes_srgb_bytes_opaque_within_a_code_and_blends_translucent_layers_on_them() {
    use posegrasp::render::geometry::MeshData;
    use posegrasp::render::gpu::{LineInstance, LineVertex, MeshInstance, PointInstance, IDENTITY};
    use posegrasp::render::{Frame, LineBatch, MeshBatch, Renderer};
    use std::sync::Arc;
    let ctx = context();
    let cam = posegrasp::render::camera::look_at(
        Vector3::new(0.0, -3.0, 0.0),
        Vector3::zeros(),
        Vector3::z(),
        30.0,
        160,
        120,
    );
    let at = |x: f32, z: f32, s: f32| {
        let mut m = IDENTITY;
        (m[0][0], m[1][1], m[2][2]) = (s, s, s);
        (m[3][0], m[3][2]) = (x, z);
        m
    };
    let cube = Arc::new(MeshData::cuboid(Vector3::repeat(1.0)));
    let (clear, see_through) = ([0.2, 0.3, 0.5, 1.0], [0.8f32, 0.1, 0.05, 0.4]);
    let mesh = |x, colour, translucent| MeshBatch {
        mesh: cube.clone(),
        instances: vec![MeshInstance { model: at(x, 0.0, 0.2), colour, tex_min: [0.0; 4], tex_max: [0.0; 4] }],
        translucent,
    };
    let frame = |with_translucent: bool| {
        let mut f = Frame::new(cam);
        (f.clear, f.ambient) = (clear, 1.0);
        f.meshes.push(mesh(-0.4, [0.1, 0.6, 0.2, 1.0], false));
        if with_translucent {
            f.meshes.push(mesh(0.4, see_through, true));
        }
        f.points.push(PointInstance { position: [0.0, 0.0, 0.35], size_px: 9.0, colour: [0.9, 0.8, 0.1, 1.0] });
        let line = |z: f32| LineVertex { position: [-0.7, -0.5, z], colour: [0.05, 0.1, 0.7, 1.0] };
        f.lines.push(LineBatch {
            vertices: Arc::new(vec![line(-0.35), LineVertex { position: [0.0, -0.5, -0.35], ..line(-0.35) }]),
            instances: vec![LineInstance { model: IDENTITY, colour: [1.0; 4] }],
            on_top: false,
        });
        f
    };
    let figure = Renderer::new(&ctx, 1);
    let interactive = Renderer::interactive(&ctx);
    let srgb = figure.render(&ctx, &frame(true), false).unwrap().image;
    let mine = interactive.render(&ctx, &frame(true), false).unwrap().image;
    let opaque_only = figure.render(&ctx, &frame(false), false).unwrap().image;
    // Where the translucent cube is: it changes the figure's pixels.
    let ghost = differs(&srgb, &opaque_only);
    assert!(ghost.iter().filter(|&&g| g).count() > 500, "the translucent cube is in view");
    // Everything opaque — clear colour, mesh, point, line — within one code of the sRGB target's.
    let mut kinds = std::collections::BTreeSet::new();
    for ((p, q), g) in srgb.pixels().zip(mine.pixels()).zip(&ghost) {
        if !g {
            assert!((0..3).all(|k| p[k].abs_diff(q[k]) <= 1), "opaque pixel {p:?} (sRGB target) vs {q:?}");
            kinds.insert((p[0] / 32, p[1] / 32, p[2] / 32));
        }
    }
    assert!(kinds.len() >= 4, "clear colour, mesh, point and line all drawn: {kinds:?}");
    // The translucent cube's middle, over the clear colour: both faces blended, in linear light on
    // the sRGB target, on the encoded values on the interactive one.
    let (w, h) = srgb.dimensions();
    let xs: Vec<u32> = (0..w * h).filter(|&i| ghost[i as usize]).map(|i| i % w).collect();
    let ys: Vec<u32> = (0..w * h).filter(|&i| ghost[i as usize]).map(|i| i / w).collect();
    let centre = (
        (xs.iter().min().unwrap() + xs.iter().max().unwrap()) / 2,
        (ys.iter().min().unwrap() + ys.iter().max().unwrap()) / 2,
    );
    let a = see_through[3] as f64;
    for k in 0..3 {
        let (c, bg) = (see_through[k] as f64, clear[k]);
        let twice = |c: f64, bg: f64| a * c + (1.0 - a) * (a * c + (1.0 - a) * bg);
        let linear = encode(twice(c, bg)) * 255.0;
        let gamma = twice(encode(c), encode(bg)) * 255.0;
        let (p, q) = (srgb.get_pixel(centre.0, centre.1)[k], mine.get_pixel(centre.0, centre.1)[k]);
        assert!((p as f64 - linear).abs() <= 1.5, "channel {k}: sRGB target {p}, linear blend {linear:.1}");
        assert!((q as f64 - gamma).abs() <= 1.5, "channel {k}: interactive {q}, blend on encoded values {gamma:.1}");
    }
}

#[test]
fn meshes_are_uploaded_indexed_with_each_distinct_vertex_once_and_the_same_triangles() {
    use posegrasp::render::geometry::MeshData;
    use posegrasp::render::mesh::index_triangles;
    let same = |a: &posegrasp::render::gpu::MeshVertex, b: &posegrasp::render::gpu::MeshVertex| {
        a.position == b.position && a.normal == b.normal
    };
    // A flat-shaded box: 6 faces of 4 corners. A smooth sphere: its grid points, each shared by
    // up to six triangles (8 segments × 4 rings: 64 triangles, at most 9 × 5 points).
    for (mesh, fewest, most) in
        [(MeshData::cuboid(Vector3::new(0.3, 0.2, 0.1)), 24, 24), (MeshData::sphere(1.0, 0.0, 8), 26, 45)]
    {
        let (vertices, indices) = index_triangles(&mesh.vertices);
        assert_eq!(indices.len(), mesh.vertices.len());
        assert!((fewest..=most).contains(&vertices.len()), "{} distinct of {}", vertices.len(), indices.len());
        for (v, &i) in mesh.vertices.iter().zip(&indices) {
            assert!(same(v, &vertices[i as usize]));
        }
        for (k, a) in vertices.iter().enumerate() {
            assert!(vertices[k + 1..].iter().all(|b| !same(a, b)), "vertex {k} kept twice");
        }
    }
}

#[test]
fn a_faceted_mesh_is_shaded_per_vertex_exactly_as_per_pixel_and_as_lambert_says() {
    use posegrasp::render::geometry::MeshData;
    use posegrasp::render::gpu::{MeshInstance, IDENTITY};
    use posegrasp::render::mesh::is_faceted;
    use posegrasp::render::{Frame, MeshBatch, Renderer};
    use std::sync::Arc;
    // Which meshes count as faceted: flat-normal ones (a box, a file's triangles), not smooth ones,
    // nor a box with one normal tilted by half a degree.
    let cuboid = MeshData::cuboid(Vector3::new(0.3, 0.25, 0.2));
    let brick = posegrasp::geometry::TriMesh::new(
        vec![Vector3::zeros(), Vector3::x(), Vector3::y(), Vector3::z()],
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    )
    .unwrap();
    assert!(is_faceted(&cuboid.vertices) && is_faceted(&MeshData::from_trimesh(&brick).vertices));
    assert!(!is_faceted(&MeshData::sphere(1.0, 0.0, 16).vertices));
    assert!(!is_faceted(&MeshData::cylinder(1.0, 1.0, 16).vertices));
    let mut tilted = cuboid.clone();
    let a = 0.5f32.to_radians();
    let n = tilted.vertices[4].normal;
    let t = Vector3::new(n[0], n[1], n[2]).cross(&Vector3::new(1.0, 1.0, 1.0)).normalize();
    let m = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(t), a) * Vector3::from(n);
    tilted.vertices[4].normal = m.into();
    assert!(!is_faceted(&tilted.vertices));
    // The box drawn faceted (per-vertex shading) and with a smooth sphere out of view in the same
    // mesh (so per-pixel shading): every box pixel is one of its three visible faces' Lambert
    // colours, on the sRGB target and on the interactive one.
    let mut smooth = cuboid.clone();
    let mut far = MeshData::sphere(0.1, 0.0, 16);
    far.vertices.iter_mut().for_each(|v| v.position[2] += 30.0);
    smooth.vertices.extend(far.vertices);
    assert!(!is_faceted(&smooth.vertices));
    let cam = posegrasp::render::camera::look_at(
        Vector3::new(1.6, -2.2, 1.3),
        Vector3::zeros(),
        Vector3::z(),
        35.0,
        200,
        150,
    );
    let base = [0.7f32, 0.45, 0.2, 1.0];
    let (light, ambient) = (Vector3::new(0.8, -0.3, 0.5), 0.3);
    let frame = |mesh: &MeshData| {
        let mut f = Frame::new(cam);
        (f.clear, f.light_dir, f.ambient) = ([0.0, 0.0, 0.0, 1.0], light, ambient);
        let instance = MeshInstance { model: IDENTITY, colour: base, tex_min: [0.0; 4], tex_max: [0.0; 4] };
        f.meshes.push(MeshBatch { mesh: Arc::new(mesh.clone()), instances: vec![instance], translucent: false });
        f
    };
    let l = light.normalize();
    let faces: Vec<[f64; 3]> = [Vector3::x(), -Vector3::y(), Vector3::z()]
        .iter()
        .map(|n| {
            let shade = ambient + (1.0 - ambient) * n.dot(&l).max(0.0);
            [0, 1, 2].map(|k| encode(base[k] as f64 * shade) * 255.0)
        })
        .collect();
    let ctx = context();
    for renderer in [Renderer::new(&ctx, 1), Renderer::interactive(&ctx)] {
        let flat = renderer.render(&ctx, &frame(&cuboid), false).unwrap().image;
        let per_pixel = renderer.render(&ctx, &frame(&smooth), false).unwrap().image;
        let mut counts = [0usize; 3];
        for (p, q) in flat.pixels().zip(per_pixel.pixels()) {
            assert!((0..3).all(|k| p[k].abs_diff(q[k]) <= 1), "per vertex {p:?}, per pixel {q:?}");
            if p[0] == 0 && p[1] == 0 && p[2] == 0 {
                continue;
            }
            let face = faces.iter().position(|c| (0..3).all(|k| (p[k] as f64 - c[k]).abs() <= 1.0));
            let face = face.unwrap_or_else(|| panic!("box pixel {p:?} is none of the faces' colours {faces:?}"));
            counts[face] += 1;
        }
        assert!(counts.iter().all(|&c| c >= 300), "every visible face drawn: {counts:?}");
    }
}

/// `posegrasp render --frames`: the images of the robot moving along its path, the first one the
/// plain path view (the robot at its start), the last one different; without a path, an error
/// naming the scene and why.
#[test]
fn render_frames_along_the_path_start_at_the_plain_view() {
    let dir = common::temp_dir("render_frames");
    let scene = common::scene_path("box_front");
    let cli = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_posegrasp"))
            .arg("render")
            .arg(&scene)
            .args(["--view", "path", "--size", "200x150", "--backend", "gl"])
            .args(args)
            .output()
            .unwrap();
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    };
    cli(&["--frames", "3", "--out", dir.join("anim.png").to_str().unwrap()]);
    cli(&["--out", dir.join("plain.png").to_str().unwrap()]);
    let open = |name: &str| image::open(dir.join(name)).unwrap().to_rgba8();
    let frames: Vec<image::RgbaImage> = (0..3).map(|k| open(&format!("anim_{k:03}.png"))).collect();
    assert!(!dir.join("anim.png").exists(), "--frames writes the numbered images only");
    assert!(frames[0] == open("plain.png"), "frame 0 is the robot at its start");
    let changed = frames[0].pixels().zip(frames[2].pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 200, "the robot at the grasp changed only {changed} pixels");
    // The ball scene plans no path of its own when planning is switched off.
    let text = std::fs::read_to_string(common::scene_path("ball")).unwrap() + "\n[planning]\nenabled = false\n";
    let p = dir.join("no_plan.toml");
    std::fs::write(&p, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_posegrasp"))
        .arg("render")
        .arg(&p)
        .args(["--view", "path", "--robot-at", "0.5", "--backend", "gl", "--out"])
        .arg(dir.join("x.png"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("no_plan.toml") && err.contains("planning.enabled = false"), "{err}");
}

/// `render --out x.svg` / `x.pdf`: a 3-D view as its rendered raster (embedded) with the colour
/// bar over it as vector shapes and text — the SVG parses and holds the bar's title and ticks as
/// text, the PDF opens and its extracted text holds the title; the stereo views, which have two
/// bars on two images, are refused before anything runs.
#[test]
fn render_writes_3d_views_as_svg_and_pdf_with_the_colour_bar_as_text() {
    let dir = common::temp_dir("render_vector");
    let scene = common::scene_path("ball");
    let cli = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_posegrasp"))
            .arg("render")
            .arg(&scene)
            .args(["--size", "400x300", "--backend", "gl"])
            .args(args)
            .output()
            .unwrap()
    };
    let svg = dir.join("grasps.svg");
    let out = cli(&["--view", "grasps", "--out", svg.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    let tree = svg2pdf::usvg::Tree::from_str(&text, &svg2pdf::usvg::Options::default()).expect("the SVG parses");
    assert_eq!((tree.size().width(), tree.size().height()), (400.0, 300.0));
    assert!(text.contains("data:image/png;base64,"), "the rendered image is embedded");
    for label in [">grasp score (success probability)</text>", ">0</text>"] {
        assert!(text.contains(label), "the SVG lacks {label}");
    }
    let pdf = dir.join("grasps.pdf");
    let out = cli(&["--view", "grasps", "--out", pdf.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc = lopdf::Document::load(&pdf).expect("the PDF opens");
    let extracted = doc.extract_text(&[1]).expect("its text extracts").replace('\n', "");
    assert!(extracted.contains("grasp score (success probability)"), "{extracted:?}");
    let out = cli(&["--view", "stereo", "--out", dir.join("s.svg").to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("written as PNG"), "{err}");
}
