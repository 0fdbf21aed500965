//! `posegrasp bench`: wall-clock medians of the hot stages on the bundled scenes and on a dense
//! mesh, and how the filter's time grows with the number of points and of triangles.

use anyhow::{Context, Result};
use nalgebra::{Point3, Vector3};
use posegrasp::estimation::{scaling_series, ScalingSeriesParams};
use posegrasp::geometry::{mesh::blob_mesh, ObjectModel, Shape};
use posegrasp::math::pose;
use posegrasp::perception::simulate_stereo_cloud;
use posegrasp::pipeline::{RunState, Stage};
use posegrasp::scene::Scene;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

#[derive(Serialize, Default)]
struct Row {
    case: String,
    points: usize,
    triangles: usize,
    median_ms: f64,
    min_ms: f64,
    /// 90th percentile over seeded runs (planning).
    #[serde(skip_serializing_if = "Option::is_none")]
    p90_ms: Option<f64>,
    particles: usize,
}

fn time<F: FnMut() -> usize>(reps: usize, mut f: F) -> (f64, f64, usize) {
    let mut ts = Vec::new();
    let mut n = 0;
    for _ in 0..reps {
        let t = Instant::now();
        n = f();
        ts.push(t.elapsed().as_secs_f64() * 1e3);
    }
    ts.sort_by(f64::total_cmp);
    (ts[ts.len() / 2], ts[0], n)
}

fn scene_cloud(scene: &Scene, points: usize, seed: u64) -> Vec<Vector3<f64>> {
    let mut s = scene.file.sensor.clone();
    s.points = points;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    simulate_stereo_cloud(&scene.model, &scene.true_pose, &scene.rig, scene.table_top(), &s, &mut rng)
        .expect("bundled scene is visible")
        .points
}

/// T-RRT from the start to the ranked grasps over seeds `0..runs`: the bench row (median, 90th
/// percentile and fastest wall time; hypotheses in `points`, successes in `particles`), printed.
fn plan_seeds(
    name: &str,
    field: &posegrasp::planning::CostField,
    grasp: &posegrasp::grasp::GraspReport,
    params: &posegrasp::planning::PlanningParams,
    runs: u64,
) -> Result<Row> {
    let mut ts = Vec::new();
    let mut ok = 0;
    for seed in 0..runs {
        let r = posegrasp::planning::plan_ranked(field, grasp, params, seed)?;
        ok += r.result.success as usize;
        ts.push(r.result.wall_ms);
    }
    ts.sort_by(f64::total_cmp);
    let (median, p90) = (ts[ts.len() / 2], ts[ts.len() * 9 / 10]);
    eprintln!(
        "planning {name} (T-RRT, {} hypotheses): median {median:.0} ms, 90th percentile {p90:.0} ms, {ok}/{runs} succeeded",
        field.hypotheses.len()
    );
    Ok(Row {
        case: format!("planning {name} (T-RRT), hypotheses in `points`, successes in `particles`"),
        points: field.hypotheses.len(),
        median_ms: median,
        min_ms: ts[0],
        p90_ms: Some(p90),
        particles: ok,
        ..Default::default()
    })
}

pub fn run(quick: bool, out: Option<&Path>, only: Option<&str>) -> Result<()> {
    let want = |case: &str| only.is_none_or(|o| case.contains(o));
    let reps = if quick { 3 } else { 9 };
    let params = ScalingSeriesParams::default();
    let mut rows = Vec::new();
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let push = |rows: &mut Vec<Row>,
                case: &str,
                model: &ObjectModel,
                cloud: &[Vector3<f64>],
                view: Vector3<f64>,
                p: &ScalingSeriesParams| {
        if !want(case) {
            return;
        }
        let (median, min, n) = time(reps, || {
            scaling_series(cloud, model, Some(view), p, 1, None).expect("bench input is valid").particles.len()
        });
        let tris = match &model.shape {
            Shape::Mesh(m) => m.triangles.len(),
            _ => 0,
        };
        eprintln!(
            "{case:<40} {:>6} pts {:>6} tris  median {median:>8.1} ms  min {min:>8.1} ms  {n} particles",
            cloud.len(),
            tris
        );
        rows.push(Row {
            case: case.into(),
            points: cloud.len(),
            triangles: tris,
            median_ms: median,
            min_ms: min,
            p90_ms: None,
            particles: n,
        });
    };
    // The bundled scenes: the estimation stage as `posegrasp run` runs it (the scene's own cloud,
    // parameters and stage seed, through the stage graph).
    for name in ["box_front", "cylinder_front", "ball", "mesh_object"] {
        let case = format!("scaling_series {name}");
        if !want(&case) {
            continue;
        }
        let sc = Scene::load(&scenes.join(format!("{name}.toml")))?;
        let ctl = posegrasp::control::Control::default();
        let mut state = RunState::new(sc.clone());
        state.run_until(Stage::Cloud, &ctl)?;
        let (median, min, n) = time(reps, || {
            let mut s = state.clone();
            s.run_stage(Stage::Estimation, &ctl).expect("bundled scene runs");
            s.estimate.as_ref().map_or(0, |e| e.particles.len())
        });
        let points = state.cloud.as_ref().map_or(0, |c| c.points().len());
        let tris = match &sc.model.shape {
            Shape::Mesh(m) => m.triangles.len(),
            _ => 0,
        };
        eprintln!(
            "{case:<40} {points:>6} pts {tris:>6} tris  median {median:>8.1} ms  min {min:>8.1} ms  {n} particles"
        );
        rows.push(Row { case, points, triangles: tris, median_ms: median, min_ms: min, p90_ms: None, particles: n });
    }
    let boxs = Scene::load(&scenes.join("box_front.toml"))?;
    for n in [10, 20, 40, 80] {
        let cloud = scene_cloud(&boxs, n, 2);
        let p = ScalingSeriesParams { max_points: n, ..params.clone() };
        push(&mut rows, "points scaling (box)", &boxs.model, &cloud, boxs.rig.viewpoint(), &p);
    }
    // Dense meshes: the same blob at growing resolution, 20 points and 10,000 points.
    let view = boxs.rig.viewpoint();
    let truth = pose(Vector3::new(0.3, 0.0, 0.05), nalgebra::UnitQuaternion::identity());
    for (rings, segs) in [(10, 8), (25, 30), (50, 100), (100, 250)] {
        let mesh = Arc::new(blob_mesh(0.04, rings, segs));
        let model = ObjectModel::new(Shape::Mesh(mesh.clone()));
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let sampled: Vec<Vector3<f64>> = (0..20_000)
            .map(|_| model.shape.sample_surface(&mut rng))
            .filter(|s| (truth.rotation * s.normal).dot(&(view - truth.translation.vector)) > 0.0)
            .map(|s| (truth * Point3::from(s.point)).coords)
            .collect();
        push(&mut rows, "triangles scaling (20 points)", &model, &sampled[..20], view, &params);
        if rings == 100 {
            let big = &sampled[..10_000.min(sampled.len())];
            push(&mut rows, "10k-point cloud, dense mesh", &model, big, view, &params);
        }
    }
    // Tactile clouds (no visibility constraint): 45 points on every side, 3 mm noise, the model's
    // origin off-centre (the brick moved to a corner; a bumpy blob; a cylinder).
    let tactile = ScalingSeriesParams { visibility: false, ..params.clone() };
    let brick = posegrasp::geometry::mesh_io::load_mesh(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/objects/brick.obj"),
        1.3,
    )?;
    let (lo, _) = brick.bounds();
    let corner = |m: &posegrasp::geometry::mesh::TriMesh, o: Vector3<f64>| {
        posegrasp::geometry::mesh::TriMesh::new(m.vertices.iter().map(|v| v + o).collect(), m.triangles.clone())
    };
    let tactile_models = [
        ("tactile brick (origin at a corner)", ObjectModel::new(Shape::Mesh(Arc::new(corner(&brick, -lo)?)))),
        (
            "tactile blob",
            ObjectModel::new(Shape::Mesh(Arc::new(corner(&blob_mesh(0.04, 10, 16), Vector3::new(0.04, 0.01, 0.0))?))),
        ),
        ("tactile cylinder", ObjectModel::new(Shape::Cylinder { radius: 0.025, half_height: 0.06 })),
    ];
    for (case, model) in &tactile_models {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let noise = rand_distr::Normal::new(0.0, 0.003).expect("valid");
        let at = pose(Vector3::new(0.3, 0.05, 0.04), nalgebra::UnitQuaternion::from_euler_angles(0.4, -0.7, 1.1));
        use rand_distr::Distribution;
        let cloud: Vec<Vector3<f64>> = (0..45)
            .map(|_| {
                let p = (at * Point3::from(model.shape.sample_surface(&mut rng).point)).coords;
                p + Vector3::new(noise.sample(&mut rng), noise.sample(&mut rng), noise.sample(&mut rng))
            })
            .collect();
        push(&mut rows, case, model, &cloud, view, &tactile);
    }
    // Grasp ranking (stage 5) on the bundled box: IK + table checks + Eq. 7 over the hypotheses.
    for name in ["box_front", "cylinder_front", "panda_box"].into_iter().filter(|_| want("grasp ranking")) {
        let sc = Scene::load(&scenes.join(format!("{name}.toml")))?;
        let cloud = scene_cloud(&sc, sc.file.sensor.points, 1);
        let est = scaling_series(&cloud, &sc.model, Some(sc.rig.viewpoint()), &params, 1, None)?;
        let ml = est.particles[est.most_likely].pose;
        for (label, share, max) in [("grasp ranking", 0.99, 150usize), ("grasp ranking, 50 hypotheses", 0.99, 50)] {
            let gp =
                posegrasp::grasp::GraspParams { weight_share: share, max_hypotheses: max, ..sc.file.grasp.clone() };
            let mut kept = 0;
            let (median, min, n) = time(reps.min(3), || {
                let r = posegrasp::grasp::rank_grasps(&sc.grasp_setup, &sc.model, &est.particles, &ml, &gp, 1)
                    .expect("valid");
                kept = r.candidates.iter().filter(|c| c.status.is_ok()).count();
                r.hypotheses
            });
            eprintln!("{label} {name:<20} 144 candidates ({kept} kept) × {n} hypotheses  median {median:>8.1} ms  min {min:>8.1} ms");
            rows.push(Row {
                case: format!("{label} {name}"),
                points: n,
                triangles: 0,
                median_ms: median,
                min_ms: min,
                p90_ms: None,
                particles: kept,
            });
        }
    }
    // Eq. 10 cost evaluations (planning's inner loop) at random configurations of the chain.
    if want("planning cost") {
        use rand::Rng;
        let sc = Scene::load(&scenes.join("box_front.toml"))?;
        let cloud = scene_cloud(&sc, sc.file.sensor.points, 1);
        let est = scaling_series(&cloud, &sc.model, Some(sc.rig.viewpoint()), &params, 1, None)?;
        let field =
            posegrasp::planning::CostField::new(&sc.grasp_setup, &sc.model, &est.particles, &Default::default())?;
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let robot = &sc.grasp_setup.robot;
        let configs: Vec<Vec<f64>> = (0..1000)
            .map(|_| {
                let mut q = sc.grasp_setup.start.clone();
                for &d in &sc.grasp_setup.chain.dofs {
                    q[d] = rng.random_range(robot.joints[d].lower..=robot.joints[d].upper);
                }
                q
            })
            .collect();
        let (median, min, valid) = time(reps.min(3), || configs.iter().filter(|q| field.cost(q).is_some()).count());
        eprintln!(
            "planning cost (Eq. 10), {} hypotheses: {:.1} µs per configuration ({valid}/1000 collision-free)",
            field.hypotheses.len(),
            median * 1e3 / 1000.0
        );
        rows.push(Row {
            case: "planning cost per 1000 configurations".into(),
            points: field.hypotheses.len(),
            triangles: 0,
            median_ms: median,
            min_ms: min,
            p90_ms: None,
            particles: valid,
        });
    }
    // Reaching: T-RRT from the start to the best grasp over seeded runs, and how it grows with the
    // number of pose hypotheses in the cost.
    for name in ["box_front", "cylinder_front", "panda_box"].into_iter().filter(|n| want(&format!("planning {n}"))) {
        let mut sc = Scene::load(&scenes.join(format!("{name}.toml")))?;
        sc.file.planning.enabled = false;
        let (rep, est, _) = posegrasp::pipeline::run_scene(&sc, &Default::default())?;
        if rep.grasp.best.is_none() {
            continue;
        }
        let runs = if reps <= 3 { 10 } else { 100 };
        for hyps in [1usize, 10, 30, 100] {
            if hyps != 30 && name != "box_front" {
                continue;
            }
            let mut params = sc.file.planning.clone();
            params.baseline = false;
            params.cost.max_hypotheses = hyps;
            params.cost.weight_share = if hyps == 30 { params.cost.weight_share } else { 1.0 };
            let field = posegrasp::planning::CostField::new(&sc.grasp_setup, &sc.model, &est.particles, &params.cost)?;
            rows.push(plan_seeds(name, &field, &rep.grasp, &params, runs)?);
        }
    }
    // Reaching with real meshes: the Panda (its published collision meshes) and the 4,512-triangle
    // mug. The distribution is drawn about the true pose (200 particles, σ 5 mm and 5°), so the
    // case times the planner, not the estimate.
    if want("planning panda_mug") {
        use rand_distr::Distribution;
        let mut sc = Scene::load(&scenes.join("panda_mug.toml"))?;
        sc.file.planning.baseline = false;
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let n = rand_distr::Normal::new(0.0, 1.0).expect("valid");
        let particles: Vec<posegrasp::estimation::Particle> = (0..200)
            .map(|_| {
                let dt = Vector3::from_fn(|_, _| 0.005 * n.sample(&mut rng));
                let dr = Vector3::from_fn(|_, _| 5f64.to_radians() * n.sample(&mut rng));
                let jitter = nalgebra::Isometry3::new(dt, dr);
                let mut p = sc.true_pose;
                p.translation.vector += jitter.translation.vector;
                p.rotation = jitter.rotation * p.rotation;
                posegrasp::estimation::Particle { pose: p, weight: 1.0 / 200.0, potential: 0.0 }
            })
            .collect();
        let t = Instant::now();
        let grasp =
            posegrasp::grasp::rank_grasps(&sc.grasp_setup, &sc.model, &particles, &sc.true_pose, &sc.file.grasp, 1)?;
        let rank_ms = t.elapsed().as_secs_f64() * 1e3;
        eprintln!("grasp ranking panda_mug (distribution about the truth): {rank_ms:.0} ms");
        rows.push(Row {
            case: "grasp ranking panda_mug (distribution about the truth)".into(),
            points: grasp.hypotheses,
            median_ms: rank_ms,
            min_ms: rank_ms,
            particles: grasp.candidates.iter().filter(|c| c.status.is_ok()).count(),
            ..Default::default()
        });
        let params = sc.file.planning.clone();
        let t = Instant::now();
        let field = posegrasp::planning::CostField::new(&sc.grasp_setup, &sc.model, &particles, &params.cost)?;
        eprintln!(
            "cost field panda_mug: {} hypotheses, built in {:.0} ms",
            field.hypotheses.len(),
            t.elapsed().as_secs_f64() * 1e3
        );
        let runs = if reps <= 3 { 10 } else { 100 };
        rows.push(plan_seeds("panda_mug", &field, &grasp, &params, runs)?);
    }
    // Rendering (llvmpipe here): one 1280×720 3-D frame with the robot, 5,000 particle frames and
    // 144 grasp ghosts, read back; and the capture of both 640×480 camera images.
    match posegrasp::render::RenderContext::headless(None) {
        _ if !want("render") => {}
        Err(e) => eprintln!("render: skipped ({e})"),
        Ok(ctx) => {
            let mut sc = Scene::load(&scenes.join("box_front.toml"))?;
            sc.file.planning.baseline = false;
            let (mut rep, est, an) = posegrasp::pipeline::run_scene(&sc, &Default::default())?;
            let mut particles = est.particles.clone();
            let mut k = 0;
            while particles.len() < 5000 {
                let mut p = est.particles[k % est.particles.len()].clone();
                p.pose.translation.vector.z += 0.001 * ((k / est.particles.len()) as f64 + 1.0);
                particles.push(p);
                k += 1;
            }
            for (i, c) in rep.grasp.candidates.iter_mut().enumerate() {
                c.status = posegrasp::grasp::ranking::GraspStatus::Ok;
                c.score = (i as f64 * 0.37).fract();
            }
            let cloud = rep.sensor.cloud();
            // 5,000 particles: the estimate's, repeated.
            let run = posegrasp::render::views::RunView {
                particles: &particles,
                ..posegrasp::render::views::RunView::of_run(&rep, &est, &an, &cloud)
            };
            // Every candidate as a ghost.
            let layers = posegrasp::render::layers::Layers {
                grasps: Some(posegrasp::render::layers::GraspSet::Feasible),
                ..posegrasp::render::layers::Layers::of_view(
                    posegrasp::render::views::View::Overview,
                    Default::default(),
                )
            };
            let figs = posegrasp::render::views::Figures::new(&ctx, &sc)?;
            let view = posegrasp::render::views::View::Overview;
            let (median, min, _) = time(reps, || {
                figs.view_3d_with(&sc, &run, view, &layers, 1280, 720).map(|i| i.width() as usize).unwrap_or(0)
            });
            eprintln!(
                "render 3-D frame 1280×720, robot + {} particle frames + {} grasp ghosts ({}, {}× MSAA): median {median:.1} ms, min {min:.1} ms",
                particles.len(),
                rep.grasp.candidates.len(),
                ctx.describe(),
                figs.multi.samples()
            );
            rows.push(Row {
                case: "render 3-D frame 1280x720 (particles, grasp ghosts)".into(),
                points: particles.len(),
                triangles: rep.grasp.candidates.len(),
                median_ms: median,
                min_ms: min,
                p90_ms: None,
                particles: 0,
            });
            let eyes = [posegrasp::render::views::Eye::Left, posegrasp::render::views::Eye::Right];
            let (median, min, _) = time(reps, || eyes.iter().filter(|&&e| figs.capture(&sc, e).is_ok()).count());
            eprintln!(
                "render capture of both 640×480 camera images with depth: median {median:.1} ms, min {min:.1} ms"
            );
            rows.push(Row {
                case: "render capture left+right 640x480 with depth".into(),
                median_ms: median,
                min_ms: min,
                ..Default::default()
            });
        }
    }
    // Perception from images (paper §5.1): the rendered 640×480 pair of box_images and of the
    // cylinder to the triangulated cloud — segmentation from the default rectangle, features,
    // matching and triangulation; the rendering is not timed.
    if want("perception") {
        match posegrasp::render::RenderContext::headless(None) {
            Err(e) => eprintln!("perception: skipped ({e})"),
            Ok(ctx) => {
                for name in ["box_images.toml", "cylinder_front.toml"] {
                    let mut sc = Scene::load(&scenes.join(name))?;
                    sc.file.sensor.source = posegrasp::perception::SensorSource::Images;
                    let captures = posegrasp::render::views::RenderedCaptures::new(&ctx);
                    let (l, r) = posegrasp::pipeline::images::CaptureSource::capture(&captures, &sc)
                        .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
                    let roi = posegrasp::pipeline::images::projected_roi(&sc).context("the object is in view")?;
                    let calib = posegrasp::perception::calibration::StereoCalibration::from_rig(&sc.rig);
                    let masking = posegrasp::perception::stereo::Masking::Roi(roi);
                    let s = &sc.file.sensor;
                    let mut parts = (0.0, 0.0, 0);
                    let (median, min, _) = time(reps, || {
                        let p = posegrasp::perception::stereo::perceive(
                            &l,
                            &r,
                            &calib,
                            &masking,
                            &s.segmentation,
                            &s.matching,
                        )
                        .expect("perceives");
                        parts = (p.segment_ms, p.match_ms, p.cloud.matches.len());
                        p.cloud.matches.len()
                    });
                    eprintln!(
                        "perception {name}: two 640×480 images to {} points: median {median:.1} ms, min {min:.1} ms (last run: segmentation {:.1} ms, features + matching + triangulation {:.1} ms)",
                        parts.2, parts.0, parts.1
                    );
                    rows.push(Row {
                        case: format!("perception {name} 640x480 pair to cloud"),
                        points: parts.2,
                        median_ms: median,
                        min_ms: min,
                        ..Default::default()
                    });
                }
            }
        }
    }
    // The workbench: whole-window frames of box_front at 1600×1000 drawn offscreen. A frame's
    // time is the UI pass, tessellation and egui's draw with the GPU waited for (what a window
    // does before presenting); the read-back, which a window does not do, is timed apart.
    if want("workbench") {
        match posegrasp::app::headless::headless_gpu(None) {
            Err(e) => eprintln!("workbench: skipped ({e})"),
            Ok(gpu) => {
                use posegrasp::app::headless::FrameTimes;
                let sc = Scene::load(&scenes.join("box_front.toml"))?;
                let off = posegrasp::app::headless::Offscreen::new(gpu.clone(), 1600, 1000);
                // Woken by the worker and the painter, as a window's event loop is.
                let woken = Arc::new(std::sync::atomic::AtomicBool::new(false));
                let mut wb = posegrasp::app::Workbench::new(sc, Some(gpu), {
                    let woken = woken.clone();
                    move || woken.store(true, std::sync::atomic::Ordering::SeqCst)
                });
                wb.tab = posegrasp::app::Tab::Scene3d;
                wb.start();
                wb.wait_idle(std::time::Duration::from_secs(600));
                off.frame(&mut wb, vec![]).map_err(anyhow::Error::msg)?;
                let frame_ms = |t: &FrameTimes| t.ui_ms + t.tessellate_ms + t.egui_draw_ms;
                let mut cases: Vec<(&str, Vec<FrameTimes>)> = vec![];
                for (case, kind) in [
                    ("workbench frame 1600x1000, unchanged", 0),
                    ("workbench frame 1600x1000, 3-D re-painted", 1),
                    ("workbench frame 1600x1000, orbiting (half-resolution 3-D)", 2),
                    ("workbench frame 1600x1000, path playback (robot re-posed)", 3),
                ] {
                    let mut v = vec![];
                    for k in 0..reps.max(3) + 1 {
                        if kind == 3 {
                            wb.layers.robot_at = (0.05 * (k + 1) as f64).min(1.0);
                        } else if kind > 0 {
                            wb.orbit.yaw += 0.05;
                        }
                        wb.orbiting = kind == 2;
                        let t = off.frame_timed(&mut wb, vec![], true).map_err(anyhow::Error::msg)?.1;
                        if k > 0 {
                            v.push(t);
                        }
                    }
                    cases.push((case, v));
                }
                wb.orbiting = false;
                wb.layers.robot_at = 0.0;
                let median = |v: &mut Vec<f64>| {
                    v.sort_by(f64::total_cmp);
                    v[v.len() / 2]
                };
                for (case, v) in &cases {
                    let part = |f: &dyn Fn(&FrameTimes) -> f64| median(&mut v.iter().map(f).collect());
                    let (total, min) = (part(&frame_ms), v.iter().map(frame_ms).fold(f64::MAX, f64::min));
                    eprintln!(
                        "{case}: median {total:.1} ms (min {min:.1}) = UI pass {:.1} (of it the 3-D view built, uploaded and drawn {:.1}) + tessellation {:.1} + egui draw {:.1}; read-back {:.1} apart",
                        part(&|t| t.ui_ms),
                        part(&|t| t.view3d_ms),
                        part(&|t| t.tessellate_ms),
                        part(&|t| t.egui_draw_ms),
                        part(&|t| t.readback_ms),
                    );
                    rows.push(Row { case: case.to_string(), median_ms: total, min_ms: min, ..Default::default() });
                }
                // A filter edit to the updated view, the frames drawn meanwhile (the stages run on
                // the worker), and the stereo painter's time for the new estimate.
                wb.tab = posegrasp::app::Tab::Both;
                off.frame(&mut wb, vec![]).map_err(anyhow::Error::msg)?;
                let t = Instant::now();
                wb.set_param("filter.iterations", serde_json::json!(34)).map_err(anyhow::Error::msg)?;
                wb.start();
                let mut est_ms = None;
                let mut during = vec![];
                // Frames as an event loop draws them: when the UI asked for one, or when woken.
                let mut next = Instant::now();
                while wb.is_running() || wb.views_pending() {
                    if Instant::now() < next && !woken.swap(false, std::sync::atomic::Ordering::SeqCst) {
                        std::thread::sleep(std::time::Duration::from_millis(1));
                        continue;
                    }
                    let ft = off.frame_timed(&mut wb, vec![], true).map_err(anyhow::Error::msg)?.1;
                    next = Instant::now() + ft.repaint_after.min(std::time::Duration::from_secs(1));
                    during.push(frame_ms(&ft));
                    if est_ms.is_none() && wb.state.estimate.is_some() {
                        est_ms = Some(t.elapsed().as_secs_f64() * 1e3);
                    }
                }
                if let Some(ms) = est_ms {
                    let n = during.len();
                    let max = during.iter().copied().fold(0.0, f64::max);
                    let med = median(&mut during);
                    // The target is the filter's own time plus a margin: say both.
                    let filter = wb.state.wall_ms[posegrasp::pipeline::Stage::Estimation as usize];
                    eprintln!(
                        "workbench filter edit to the updated 3-D view (estimate shown): {ms:.0} ms = the filter stage {filter:.0} ms + {:.0} ms; {n} frames while the stages ran: median {med:.1} ms, max {max:.1} ms; stereo pictures painted off the UI thread in {:.0} ms",
                        ms - filter,
                        wb.stereo_ms
                    );
                    for (case, v) in [
                        ("workbench filter edit to view", ms),
                        ("workbench frame while stages run (max)", max),
                        ("workbench stereo pictures (painter thread)", wb.stereo_ms),
                    ] {
                        rows.push(Row { case: case.into(), median_ms: v, min_ms: v, ..Default::default() });
                    }
                }
            }
        }
    }
    if let Some(path) = out {
        std::fs::write(path, serde_json::to_string_pretty(&rows)?)?;
    }
    Ok(())
}
