//! The simulated stereo sensor has a stereo rig's error structure; every result is fixed by the
//! seed whatever the number of threads; the CLI writes the documented report.

#[path = "../crates/core/tests/common/mod.rs"]
mod common;

use common::{load, scene_path, temp_dir};
use nalgebra::Vector3;
use posegrasp::perception::simulate_stereo_cloud;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn stereo_depth_error_exceeds_lateral_error_and_front_face_dominates() {
    let scene = load("box_front");
    let mut params = scene.file.sensor.clone();
    params.points = 2000;
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let sim = simulate_stereo_cloud(&scene.model, &scene.true_pose, &scene.rig, scene.table_top(), &params, &mut rng)
        .unwrap();
    assert_eq!(sim.points.len(), 2000);
    let eye = scene.rig.viewpoint();
    let (mut depth2, mut lat2) = (0.0, 0.0);
    let mut front = 0;
    for (m, t) in sim.points.iter().zip(&sim.true_points) {
        let ray = (t - eye).normalize();
        let e = m - t;
        let along = e.dot(&ray);
        depth2 += along * along;
        lat2 += (e - ray * along).norm_squared() / 2.0;
        // Front face: x = 0.30 − 0.02 in the world.
        front += ((t.x - 0.28).abs() < 1e-6) as usize;
        assert!(t.z > 0.0, "a point below the table top was produced");
    }
    let (sd, sl) = ((depth2 / 2000.0).sqrt(), (lat2 / 2000.0).sqrt());
    eprintln!("depth σ {:.2} mm, lateral σ {:.2} mm, front face {front}/2000", sd * 1e3, sl * 1e3);
    assert!(sd > 3.0 * sl, "depth error {sd} not ≫ lateral {sl}");
    assert!(front > 1400, "only {front}/2000 points on the front face");
}

#[test]
fn outliers_and_texture_region_are_honoured() {
    let scene = load("cylinder_front");
    let mut params = scene.file.sensor.clone();
    params.points = 500;
    params.outlier_fraction = 0.2;
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let sim = simulate_stereo_cloud(&scene.model, &scene.true_pose, &scene.rig, scene.table_top(), &params, &mut rng)
        .unwrap();
    assert_eq!(sim.outlier.iter().filter(|&&o| o).count(), 100);
    for (t, o) in sim.true_points.iter().zip(&sim.outlier) {
        if !o {
            let local = scene.true_pose.inverse_transform_point(&(*t).into());
            assert!(local.z.abs() <= 0.025 + 1e-9, "feature outside the textured band: {local:?}");
        }
    }
}

type RunDigest = (Vec<(Vector3<f64>, [f64; 4], f64)>, Vec<(String, f64, Vec<bool>)>);

fn run_with_threads(threads: usize) -> RunDigest {
    let scene = load("box_front");
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let (rep, est, _) = posegrasp::pipeline::run_scene(&scene, &Default::default()).unwrap();
        let particles = est
            .particles
            .iter()
            .map(|p| (p.pose.translation.vector, p.pose.rotation.coords.into(), p.weight))
            .collect();
        let grasps = rep.grasp.candidates.iter().map(|c| (c.status.to_string(), c.score, c.outcomes.clone())).collect();
        (particles, grasps)
    })
}

#[test]
fn same_seed_same_particles_and_grasp_scores_whatever_the_thread_count() {
    let one = run_with_threads(1);
    let two = run_with_threads(2);
    let four = run_with_threads(4);
    assert_eq!(one, two);
    assert_eq!(one, four);
    let scene = load("box_front");
    let mut other = scene.clone();
    other.file.seed += 1;
    let (_, est, _) = posegrasp::pipeline::run_scene(&other, &Default::default()).unwrap();
    assert_ne!(
        est.particles.len() as f64 + est.particles[0].weight,
        one.0.len() as f64 + one.0[0].2,
        "another seed gives another result"
    );
}

#[test]
fn mesh_filter_with_tolerant_distances_is_the_same_whatever_the_thread_count() {
    // The brick: its high-temperature iterations use tolerant mesh queries, whose answers depend
    // on the per-point hints; hints are kept per neighbourhood, so threads must not matter.
    use posegrasp::estimation::scaling_series::{scaling_series, ScalingSeriesParams};
    let scene = load("mesh_object");
    let cloud = simulate_stereo_cloud(
        &scene.model,
        &scene.true_pose,
        &scene.rig,
        scene.table_top(),
        &scene.file.sensor,
        &mut ChaCha8Rng::seed_from_u64(5),
    )
    .unwrap()
    .points;
    let params = ScalingSeriesParams::default();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let est = pool
            .install(|| scaling_series(&cloud, &scene.model, Some(scene.rig.viewpoint()), &params, 7, None))
            .unwrap();
        assert!(est.iterations.iter().any(|it| it.distance_tolerance > 0.0), "no tolerant iteration");
        est.particles.iter().map(|p| (p.pose.translation.vector, p.pose.rotation.coords, p.weight)).collect::<Vec<_>>()
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}

#[test]
fn cli_run_and_estimate_write_the_documented_json() {
    let d = temp_dir("cli_run");
    let exe = env!("CARGO_BIN_EXE_posegrasp");
    let st = std::process::Command::new(exe)
        .args(["run", scene_path("box_front").to_str().unwrap(), "--out", d.to_str().unwrap()])
        .status()
        .unwrap();
    assert!(st.success());
    let rep: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("report.json")).unwrap()).unwrap();
    let est = &rep["estimation"];
    for key in ["most_likely", "mean", "particles", "clusters", "principal_axes", "verdict", "wall_ms"] {
        assert!(!est[key].is_null(), "estimation.{key} missing");
    }
    for key in ["sensor", "icp", "evaluation", "parameters", "true_pose", "wall_ms"] {
        assert!(!rep[key].is_null(), "{key} missing");
    }
    let q = &est["mean"]["rotation"];
    let norm: f64 = ["w", "x", "y", "z"].iter().map(|k| q[k].as_f64().unwrap().powi(2)).sum();
    assert!((norm - 1.0).abs() < 1e-9);
    let wsum: f64 = est["particles"].as_array().unwrap().iter().map(|p| p["weight"].as_f64().unwrap()).sum();
    assert!((wsum - 1.0).abs() < 1e-9);
    let csv = std::fs::read_to_string(d.join("particles.csv")).unwrap();
    assert_eq!(csv.lines().count(), est["particles"].as_array().unwrap().len() + 1);
    // estimate on the cloud the run wrote, with the box as a primitive.
    let out = d.join("est.json");
    let st = std::process::Command::new(exe)
        .args([
            "estimate",
            "--model",
            "box:0.04,0.065,0.12",
            "--cloud",
            d.join("cloud.xyz").to_str().unwrap(),
            "--viewpoint",
            "0,0,0.2",
            "--seed",
            "3",
            "--out",
            out.to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(st.success());
    let e: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let p = e["mean"]["position"].as_array().unwrap();
    let pos = Vector3::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap(), p[2].as_f64().unwrap());
    assert!((pos - Vector3::new(0.30, 0.0, 0.06)).norm() < 0.02, "estimate far from the box: {pos:?}");
    // Two sets: the stereo cloud and four contacts on the box's back face (no viewpoint, σ 1 mm).
    let touch = d.join("touch.xyz");
    std::fs::write(&touch, "0.32 0.02 0.03\n0.32 -0.02 0.03\n0.32 0.02 0.09\n0.32 -0.025 0.1\n").unwrap();
    let out2 = d.join("est2.json");
    let touch_arg = format!("{};touch;sigma=0.001", touch.display());
    let st = std::process::Command::new(exe)
        .args(["estimate", "--model", "box:0.04,0.065,0.12", "--cloud", d.join("cloud.xyz").to_str().unwrap()])
        .args(["--cloud", &touch_arg, "--viewpoint", "0,0,0.2", "--seed", "3", "--out", out2.to_str().unwrap()])
        .status()
        .unwrap();
    assert!(st.success());
    let e: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out2).unwrap()).unwrap();
    let sets = e["sets"].as_array().unwrap();
    assert_eq!(sets.len(), 2);
    assert_eq!(sets[1]["points"], 4);
    assert!(sets[1]["viewpoint"].is_null());
    assert_eq!(sets[1]["noise"]["kind"], "isotropic");
    let p = e["mean"]["position"].as_array().unwrap();
    let pos = Vector3::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap(), p[2].as_f64().unwrap());
    assert!((pos - Vector3::new(0.30, 0.0, 0.06)).norm() < 0.02, "two-set estimate far from the box: {pos:?}");
    // Views scored for that estimate (a real robot's distribution), from a candidate list.
    let cands = d.join("cands.toml");
    std::fs::write(
        &cands,
        "[[candidates]]\nposition = [0.3, -0.3, 0.25]\n[[candidates]]\nposition = [0.3, 0.0, -0.2]\n",
    )
    .unwrap();
    let views = d.join("views.json");
    let st = std::process::Command::new(exe)
        .args(["nbv", scene_path("box_front").to_str().unwrap(), "--estimate", out2.to_str().unwrap()])
        .args(["--candidates", cands.to_str().unwrap(), "--out", views.to_str().unwrap()])
        .status()
        .unwrap();
    assert!(st.success());
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&views).unwrap()).unwrap();
    assert_eq!(v["views"].as_array().unwrap().len(), 1);
    assert_eq!(v["refused"].as_array().unwrap().len(), 1, "the camera below the table");
    assert_eq!(v["best"], 0);
    // run --views: box_front's own verdict asks to observe again; one view is taken.
    let dv = d.join("with_views");
    let st = std::process::Command::new(exe)
        .args(["run", scene_path("box_front").to_str().unwrap(), "--views", "1", "--no-figures"])
        .args(["--set", "planning.enabled=false", "--out", dv.to_str().unwrap()])
        .status()
        .unwrap();
    assert!(st.success());
    let rounds: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dv.join("views.json")).unwrap()).unwrap();
    assert_eq!(rounds.as_array().unwrap().len(), 1);
    assert_eq!(rounds[0]["verdict"], "observe_again");
    let rep: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dv.join("report.json")).unwrap()).unwrap();
    assert_eq!(rep["sensor"]["sets"].as_array().unwrap().len(), 2);
    assert_eq!(rep["parameters"]["views"].as_array().unwrap().len(), 1);
}

/// The core crate depends on no GPU or UI crate (so nothing in it can import one) and its
/// sources name none.
#[test]
fn core_is_free_of_gpu_and_ui_imports() {
    let core = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/core");
    let manifest: toml::Table = toml::from_str(&std::fs::read_to_string(core.join("Cargo.toml")).unwrap()).unwrap();
    let banned = ["wgpu", "winit", "egui", "eframe", "egui_plot", "egui-wgpu"];
    for table in ["dependencies", "dev-dependencies", "build-dependencies"] {
        if let Some(deps) = manifest.get(table).and_then(|d| d.as_table()) {
            for b in banned {
                assert!(!deps.contains_key(b), "crates/core depends on {b} ([{table}])");
            }
        }
    }
    let mut stack = vec![core.join("src")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let text = std::fs::read_to_string(&p).unwrap();
                for banned in ["wgpu", "winit", "egui"] {
                    assert!(
                        !text.contains(&format!("use {banned}")) && !text.contains(&format!("{banned}::")),
                        "{} imports {banned}",
                        p.display()
                    );
                }
            }
        }
    }
}

/// Each simulated stereo point's covariance is its pixel noise through the triangulation: the
/// measured errors are distributed as those covariances say (eᵀC⁻¹e ~ χ²₃, mean 3), long along
/// the viewing ray, and the scene's cloud stage hands them to the filter as a stereo measurement
/// set, which `filter.noise_model = "common"` ignores.
#[test]
fn each_stereo_point_carries_its_triangulation_noise_into_the_filter() {
    use posegrasp::estimation::scaling_series::NoiseModel;
    use posegrasp::estimation::SensorNoise;
    use posegrasp::pipeline::{RunState, Stage};
    let scene = load("box_front");
    let mut params = scene.file.sensor.clone();
    params.points = 2000;
    params.pixel_noise_px = 0.8;
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let sim = simulate_stereo_cloud(&scene.model, &scene.true_pose, &scene.rig, scene.table_top(), &params, &mut rng)
        .unwrap();
    let cov = sim.covariances(&scene.rig, params.pixel_noise_px);
    let eye = scene.rig.viewpoint();
    let (f, b) = (scene.rig.left.intrinsics.fx, scene.file.cameras.baseline);
    let mut chi2 = 0.0;
    for ((m, t), c) in sim.points.iter().zip(&sim.true_points).zip(&cov) {
        let e = m - t;
        chi2 += (e.transpose() * c.try_inverse().unwrap() * e)[0];
        let eig = c.symmetric_eigen();
        let k = eig.eigenvalues.imax();
        let long = eig.eigenvectors.column(k).into_owned();
        let ray = (t - eye).normalize();
        assert!(long.dot(&ray).abs() > 0.99, "the long axis lies along the viewing ray");
        // Depth σ ≈ z²·√2·σ_px/(f·b) (z along the optical axis ≈ the range here).
        let z = (t - eye).norm();
        let depth = z * z * 2f64.sqrt() * params.pixel_noise_px / (f * b);
        let s = eig.eigenvalues[k].sqrt();
        assert!((s / depth - 1.0).abs() < 0.3, "depth σ {s:.5} m, z²√2σ/(fb) = {depth:.5} m");
    }
    let mean = chi2 / sim.points.len() as f64;
    assert!((mean - 3.0).abs() < 0.3, "mean eᵀC⁻¹e = {mean:.3}, χ²₃ has 3");

    let mut state = RunState::new(scene.clone());
    state.run_until(Stage::Estimation, &Default::default()).unwrap();
    let set = state.cloud.as_ref().unwrap().first();
    assert_eq!(set.noise, SensorNoise::Stereo { pixel_noise_px: scene.file.sensor.pixel_noise_px });
    assert_eq!(set.covariance.as_ref().map(Vec::len), Some(set.points.len()));
    assert!(matches!(state.estimate.as_ref().unwrap().noise, NoiseModel::PerPoint { .. }));
    let report = state.cloud.as_ref().unwrap().report.clone();
    assert_eq!(report.sets.len(), 1);
    let mut file = scene.file.clone();
    file.filter.noise_model = posegrasp::estimation::scaling_series::NoiseChoice::Common;
    state.set_scene_file(file).unwrap();
    assert!(state.cloud.is_some() && state.estimate.is_none(), "the filter's choice keeps the cloud");
    state.run_until(Stage::Estimation, &Default::default()).unwrap();
    assert!(matches!(state.estimate.as_ref().unwrap().noise, NoiseModel::Common { .. }));
}
