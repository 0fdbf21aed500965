//! Every bad input gets a clear error that names the file, field or range — never a panic.

#[path = "../crates/core/tests/common/mod.rs"]
mod common;

use common::temp_dir;
use nalgebra::Vector3;
use posegrasp::estimation::{scaling_series, EstimationError, ScalingSeriesParams};
use posegrasp::geometry::{cloud_io::load_cloud, mesh_io::load_mesh, ObjectModel, Shape};
use posegrasp::report::Chained;
use posegrasp::scene::Scene;
use std::path::Path;
use std::process::Command;

fn scene_err(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    let e = Scene::load(&p).expect_err("scene must be rejected").chained();
    assert!(e.contains(name), "error does not name the file: {e}");
    e
}

const BASE: &str = "seed = 1\n[object]\nshape = \"box\"\nsize = [0.04, 0.06, 0.1]\nposition = [0.3, 0.0, 0.05]\n";

#[test]
fn scene_errors_name_the_field_and_range() {
    let d = temp_dir("bad_scenes");
    let e = scene_err(&d, "unknown.toml", &format!("{BASE}[filter]\niteratons = 3\n"));
    assert!(e.contains("iteratons"), "{e}");
    let e = scene_err(&d, "iters.toml", &format!("{BASE}[filter]\niterations = 0\n"));
    assert!(e.contains("filter.iterations") && e.contains("[1, 1000]"), "{e}");
    let e = scene_err(&d, "nan.toml", &format!("{BASE}[filter]\nnoise_sigma_m = [0.005, nan, 0.005]\n"));
    assert!(e.contains("filter.noise_sigma_m[1]"), "{e}");
    let e = scene_err(
        &d,
        "neg.toml",
        "seed = 1\n[object]\nshape = \"box\"\nsize = [0.04, -0.06, 0.1]\nposition = [0.3, 0.0, 0.05]\n",
    );
    assert!(e.contains("object.size[1]"), "{e}");
    let e = scene_err(
        &d,
        "nosize.toml",
        "seed = 1\n[object]\nshape = \"cylinder\"\nradius = 0.01\nposition = [0.3, 0.0, 0.05]\n",
    );
    assert!(e.contains("object.height"), "{e}");
    let e = scene_err(&d, "inlier.toml", &format!("{BASE}[filter]\ninlier_fraction = 1.5\n"));
    assert!(e.contains("filter.inlier_fraction") && e.contains("(0, 1]"), "{e}");
    for bad in ["0.0", "-1.0", "1e6", "nan"] {
        let e = scene_err(&d, "cap.toml", &format!("{BASE}[filter]\noutlier_cap_sigma = {bad}\n"));
        assert!(e.contains("filter.outlier_cap_sigma") && e.contains("(0, 100]"), "{bad}: {e}");
    }
    let e = scene_err(&d, "final.toml", &format!("{BASE}[filter]\nfinal_radius_m = 1.0\n"));
    assert!(e.contains("filter.final_radius_m"), "{e}");
    let e = scene_err(
        &d,
        "cam.toml",
        &format!("{BASE}[cameras]\nlook_at = [0.0, 0.0, 0.25]\nposition = [0.0, 0.0, 0.25]\n"),
    );
    assert!(e.contains("cameras.look_at"), "{e}");
    let e = scene_err(
        &d,
        "fx.toml",
        &format!(
            "{BASE}[cameras.intrinsics]\nwidth = 640\nheight = 480\nfx = -1.0\nfy = 470.0\ncx = 320.0\ncy = 240.0\n"
        ),
    );
    assert!(e.contains("cameras.intrinsics.fx"), "{e}");
    let e = scene_err(&d, "outl.toml", &format!("{BASE}[sensor]\noutlier_fraction = 0.9\n"));
    assert!(e.contains("sensor.outlier_fraction") && e.contains("0.5"), "{e}");
    let e = scene_err(
        &d,
        "mesh.toml",
        "seed = 1\n[object]\nshape = \"mesh\"\nmesh = \"nowhere.obj\"\nposition = [0.3, 0.0, 0.05]\n",
    );
    assert!(e.contains("nowhere.obj"), "{e}");
    let e = scene_err(&d, "syntax.toml", "seed = [\n");
    assert!(!e.is_empty());
    let e = scene_err(&d, "noseed.toml", "[object]\nshape = \"sphere\"\nradius = 0.02\nposition = [0.3, 0.0, 0.05]\n");
    assert!(e.contains("seed"), "{e}");
    let e = scene_err(&d, "joint.toml", &format!("{BASE}[robot]\nstart = {{ nope = 1.0 }}\n"));
    assert!(e.contains("nope"), "{e}");
    let e = scene_err(&d, "urdf.toml", &format!("{BASE}[robot]\nurdf = \"absent.urdf\"\n"));
    assert!(e.contains("absent.urdf"), "{e}");
    let e = scene_err(&d, "hand.toml", &format!("{BASE}[hand]\nclosed = {{ left_finger_joint = 0.045 }}\n"));
    assert!(e.contains("hand.closed"), "{e}");
    let e = scene_err(&d, "rolls.toml", &format!("{BASE}[grasp]\nrolls = 0\n"));
    assert!(e.contains("grasp.rolls"), "{e}");
    assert!(Scene::load(&d.join("missing.toml")).unwrap_err().chained().contains("missing.toml"));
}

#[test]
fn invisible_object_is_a_clear_error() {
    let d = temp_dir("invisible");
    let p = d.join("behind.toml");
    // Cameras looking away from the object.
    std::fs::write(&p, format!("{BASE}[cameras]\nposition = [0.0, 0.0, 0.25]\nlook_at = [-1.0, 0.0, 0.25]\n")).unwrap();
    let scene = Scene::load(&p).unwrap();
    let e = posegrasp::pipeline::run_scene(&scene, &Default::default()).unwrap_err().chained();
    assert!(e.contains("visible"), "{e}");
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

#[test]
fn malformed_meshes_are_rejected_with_the_file_name() {
    let d = temp_dir("bad_meshes");
    let cases: Vec<(&str, &[u8])> = vec![
        ("empty.obj", b""),
        ("badidx.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
        ("nan.off", b"OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"),
        ("short.off", b"OFF\n3 1 0\n0 0 0\n1 0 0\n"),
        ("notoff.off", b"hello\n"),
        ("degenerate.off", b"OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n"),
        ("garbage.stl", b"solid x\nfacet normal 0 0 1\n outer loop\n vertex 0 0\n"),
        ("garbage.ply", b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n"),
        ("mesh.xyz", b"0 0 0\n"),
    ];
    for (name, bytes) in cases {
        let p = write(&d, name, bytes);
        let e = load_mesh(&p, 1.0).expect_err(name).chained();
        assert!(e.contains(name), "{name}: {e}");
    }
    let e = load_mesh(&d.join("absent.stl"), 1.0).unwrap_err().chained();
    assert!(e.contains("absent.stl"), "{e}");
}

#[test]
fn malformed_clouds_are_rejected_with_the_file_and_line() {
    let d = temp_dir("bad_clouds");
    let cases: Vec<(&str, &[u8], &str)> = vec![
        ("empty.xyz", b"# nothing\n", "no points"),
        ("short.xyz", b"0 0 0\n1 2\n", "line 2"),
        ("nan.csv", b"x,y,z\n0,0,0\n1,nan,0\n", "line 3"),
        ("inf.xyz", b"0 0 0\n1 inf 0\n", "line 2"),
        ("words.txt", b"0 0 0\nfoo bar baz\n", "line 2"),
        ("bad.pcd", b"VERSION 0.7\nFIELDS x y\n", "PCD"),
        ("noz.pcd", b"VERSION 0.7\nFIELDS x y w\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n", "x, y, z"),
        ("bad.ply", b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n", "x, y, z"),
        ("cloud.obj", b"v 0 0 0\n", "extension"),
    ];
    for (name, bytes, needle) in cases {
        let p = write(&d, name, bytes);
        let e = load_cloud(&p).expect_err(name).chained();
        assert!(e.contains(name) && e.contains(needle), "{name}: {e}");
    }
}

#[test]
fn degenerate_clouds_and_impossible_parameters_are_errors() {
    let model = ObjectModel::new(Shape::Box { half: Vector3::new(0.02, 0.03, 0.05) });
    let p = ScalingSeriesParams::default();
    let run = |c: &[Vector3<f64>], p: &ScalingSeriesParams| {
        scaling_series(c, &model, Some(Vector3::zeros()), p, 0, None).map(|_| ())
    };
    let good = [Vector3::new(0.3, 0.0, 0.0), Vector3::new(0.3, 0.01, 0.0), Vector3::new(0.3, 0.0, 0.01)];
    assert_eq!(run(&[], &p), Err(EstimationError::EmptyCloud));
    assert!(matches!(run(&[Vector3::new(0.3, 0.0, 0.0); 10], &p), Err(EstimationError::Degenerate { .. })));
    let bad = ScalingSeriesParams { particles_per_neighbourhood: 0, ..p.clone() };
    assert!(run(&good, &bad).unwrap_err().chained().contains("filter.particles_per_neighbourhood"));
    let bad = ScalingSeriesParams { final_radius_deg: f64::NAN, ..p.clone() };
    assert!(run(&good, &bad).unwrap_err().chained().contains("filter.final_radius_deg"));
    let e = scaling_series(&good, &model, Some(Vector3::new(f64::NAN, 0.0, 0.0)), &p, 0, None).unwrap_err();
    assert_eq!(e, EstimationError::BadViewpoint);
}

fn cli(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_posegrasp")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn cli_reports_errors_without_panicking() {
    let d = temp_dir("bad_cli");
    let cloud = write(&d, "c.xyz", b"0.3 0 0\n0.3 0.01 0\n0.3 0 0.01\n0.31 0.01 0.01\n");
    let out = d.join("o.json");
    let (c, o) = (cloud.to_str().unwrap(), out.to_str().unwrap());
    let est = |model: &str, cloud: &str, rest: &[&str]| -> Vec<String> {
        ["estimate", "--model", model, "--cloud", cloud].iter().chain(rest).map(|s| s.to_string()).collect()
    };
    // The workbench's headless screenshot reads its `--set`s before it looks for a GPU.
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/box_front.toml");
    let shot = d.join("shot.png");
    let gui_set = |set: &str| -> Vec<String> {
        ["gui", scene, "--screenshot", shot.to_str().unwrap(), "--set", set].map(String::from).to_vec()
    };
    let render = |rest: &[&str]| -> Vec<String> {
        ["render", scene, "--out", shot.to_str().unwrap()].iter().chain(rest).map(|s| s.to_string()).collect()
    };
    let cases: Vec<(Vec<String>, &str)> = vec![
        (est("box:0.04,0.06", c, &["--no-visibility", "--out", o]), "exactly 3"),
        (est("cone:1", c, &["--no-visibility", "--out", o]), "--model"),
        (est("sphere:0.02", "/nonexistent/c.ply", &["--no-visibility", "--out", o]), "c.ply"),
        (est("sphere:0.02", c, &["--out", o]), "--viewpoint"),
        (est("sphere:0.02", &format!("{c};bogus"), &["--no-visibility", "--out", o]), "unknown setting"),
        (est("sphere:0.02", &format!("{c};sigma=0"), &["--no-visibility", "--out", o]), "sigma"),
        (est("sphere:0.02", &format!("{c};viewpoint=1,2"), &["--out", o]), "viewpoint"),
        (est("sphere:0.02", c, &["--viewpoint", "1,2", "--out", o]), "x,y,z"),
        (est("missing_mesh.stl", c, &["--no-visibility", "--out", o]), "missing_mesh.stl"),
        (["run", "/nonexistent/scene.toml", "--out", o].map(String::from).to_vec(), "scene.toml"),
        (["nbv", scene, "--out", "/nonexistent/dir/v.json"].map(String::from).to_vec(), "does not exist"),
        (["nbv", scene, "--candidates", c, "--out", o].map(String::from).to_vec(), "candidate views"),
        (["nbv", scene, "--estimate", c, "--out", o].map(String::from).to_vec(), "not an `estimate` output"),
        (gui_set("filter.iterations=-3"), "--set filter.iterations=-3: invalid value"),
        (gui_set("filter.iterations=1000000"), "`filter.iterations` = 1000000: must be an integer in"),
        (gui_set("filter.nope=1"), "filter.nope"),
        (
            ["run", scene, "--out", d.to_str().unwrap(), "--set", "filter.outlier_cap_sigma=0.0"]
                .map(String::from)
                .to_vec(),
            "`filter.outlier_cap_sigma` = 0: must be a finite number in (0, 100]",
        ),
        // The robot along its path: checked before anything runs.
        (render(&["--view", "path", "--robot-at", "1.5"]), "--robot-at 1.5: a fraction of the path in [0, 1]"),
        (render(&["--view", "path", "--robot-at", "NaN"]), "--robot-at NaN"),
        (render(&["--view", "path", "--frames", "1"]), "--frames 1: an image count in [2, 1000]"),
        (render(&["--view", "path", "--baseline"]), "--baseline: follows a path with --robot-at or --frames"),
        (render(&["--view", "stereo", "--robot-at", "0.5"]), "the robot is drawn in the 3-D views"),
        // Output paths are checked before any stage runs.
        (["gui", scene, "--screenshot", d.to_str().unwrap()].map(String::from).to_vec(), "is a folder"),
        (["gui", scene, "--screenshot", "/nonexistent/dir/s.png"].map(String::from).to_vec(), "does not exist"),
        (
            render(&["--view", "3d"])
                .into_iter()
                .map(|a| if a.ends_with("shot.png") { a.replace(".png", ".jpg") } else { a })
                .collect(),
            "allowed: png, svg, pdf",
        ),
        (
            ["grasp", scene, "--candidate", "999"].map(String::from).to_vec(),
            "--candidate 999: the scene has 144 candidates",
        ),
        (["grasp", scene, "--palm", "1,2,3"].map(String::from).to_vec(), "need 6 numbers"),
    ];
    for (args, needle) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, err) = cli(&args);
        assert!(code == 1 || code == 2, "{args:?}: exit {code}: {err}");
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        // Each cause said once (a cause written into its error's message is not appended again).
        let parts: Vec<&str> = err.trim().split(": ").filter(|p| p.len() >= 8).collect();
        for (i, p) in parts.iter().enumerate() {
            assert!(!parts[i + 1..].contains(p), "{args:?}: `{p}` said twice: {err}");
        }
    }
}

#[test]
fn robot_and_hand_settings_are_checked_with_the_field_and_range() {
    let d = temp_dir("bad_hands");
    let e = scene_err(&d, "start.toml", &format!("{BASE}[robot]\nstart = {{ r_elbow = 7.0 }}\n"));
    assert!(e.contains("robot.start.r_elbow") && e.contains("limits") && e.contains("7"), "{e}");
    let e = scene_err(&d, "axis.toml", &format!("{BASE}[hand]\napproach_axis = \"w\"\n"));
    assert!(e.contains("hand.approach_axis") && e.contains("x, y, z, -x, -y, -z"), "{e}");
    let e = scene_err(&d, "parallel.toml", &format!("{BASE}[hand]\napproach_axis = \"z\"\nclosing_axis = \"-z\"\n"));
    assert!(e.contains("hand.closing_axis") && e.contains("perpendicular"), "{e}");
    let e = scene_err(&d, "tcp.toml", &format!("{BASE}[hand]\ntcp_link = \"grasp_frame\"\ncentre_xy = [0.0, 0.0]\n"));
    assert!(e.contains("hand.centre_xy") && e.contains("tcp_link"), "{e}");
    let e = scene_err(&d, "tcp2.toml", &format!("{BASE}[hand]\ntcp_link = \"no_such_link\"\n"));
    assert!(e.contains("no_such_link"), "{e}");
    let e = scene_err(&d, "push.toml", &format!("{BASE}[grasp.hand]\nmax_push_m = -0.01\n"));
    assert!(e.contains("grasp.hand.max_push_m") && e.contains("[0, 1]"), "{e}");
}

#[test]
fn a_hand_that_cannot_hold_the_object_is_said_and_never_planned_to() {
    let d = temp_dir("too_wide");
    // The bundled gripper opens 90 mm; a 12 cm cube fits no way round.
    let p = d.join("wide.toml");
    std::fs::write(&p, "seed = 1\n[object]\nshape = \"box\"\nsize = [0.12, 0.12, 0.12]\nposition = [0.3, 0.0, 0.06]\n")
        .unwrap();
    let sc = Scene::load(&p).unwrap();
    let w = sc.grasp_setup.hand.opening_warning(&sc.model).expect("too wide");
    assert!(w.contains("120.0 mm"), "{w}");
    let (rep, _, _) = posegrasp::pipeline::run_scene(&sc, &Default::default()).unwrap();
    assert!(rep.grasp.best.is_none(), "no grasp can succeed: no best");
    assert!(rep.grasp.warnings.iter().any(|w| w.contains("does not fit")), "{:?}", rep.grasp.warnings);
    if rep.grasp.candidates.iter().any(|c| c.status == "ok") {
        assert!(rep.grasp.warnings.iter().any(|w| w.contains("every score is 0")), "{:?}", rep.grasp.warnings);
    }
    let plan = rep.planning.expect("planning on");
    assert!(!plan.result.success && plan.grasp_candidate.is_none(), "planned to a 0-score grasp");
    assert!(rep.chosen_grasp.is_none());
    // `experiment` refuses it before any trial.
    let (code, err) =
        cli(&["experiment", p.to_str().unwrap(), "--trials", "2", "--out", d.join("exp").to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("the hand cannot grasp the object") && err.contains("does not fit"), "{err}");
}

#[test]
fn run_set_changes_the_scene_before_it_runs() {
    let d = temp_dir("run_set");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/ball.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_posegrasp"))
        .args(["run", scene, "--no-figures", "--out"])
        .arg(&d)
        .args(["--set", "planning.enabled=false", "--set", "filter.outlier_cap_sigma=3.0", "--set", "seed=11"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("report.json")).unwrap()).unwrap();
    assert_eq!(
        report["estimation"]["filter_params"]["outlier_cap_sigma"], 3.0,
        "{}",
        report["estimation"]["filter_params"]
    );
    assert_eq!(report["seed"], 11, "the seed set");
    assert!(report["planning"].is_null(), "planning was switched off: {}", report["planning"]);
}

#[test]
fn estimate_uses_the_clouds_own_noise_and_says_its_verdict_with_the_reasons() {
    use posegrasp::geometry::cloud_io::write_ply_with_covariance;
    let d = temp_dir("estimate_noise");
    // A box's front face and top, 1 mm noise, seen from the front and above.
    let model = ObjectModel::new(Shape::Box { half: Vector3::new(0.02, 0.03, 0.05) });
    let centre = Vector3::new(0.3, 0.0, 0.05);
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(3);
    let mut pts = Vec::new();
    while pts.len() < 80 {
        let sp = model.shape.sample_surface(&mut rng);
        if sp.normal.x < -0.5 || sp.normal.z > 0.5 {
            pts.push(centre + sp.point);
        }
    }
    let cov = vec![nalgebra::Matrix3::identity() * 1e-6; pts.len()];
    let cloud = d.join("box.ply");
    write_ply_with_covariance(&cloud, &pts, &cov).unwrap();
    let out = d.join("e.json");
    let (code, err) = cli(&[
        "estimate",
        "--model",
        "box:0.04,0.06,0.10",
        "--cloud",
        cloud.to_str().unwrap(),
        "--viewpoint",
        "0,0,0.4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("noise: each point's own covariance"), "{err}");
    let rep: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(rep["noise"]["kind"], "per_point", "{}", rep["noise"]);
    assert_eq!(rep["noise"]["points"], 80);
    let p = &rep["most_likely"]["position"];
    let got = Vector3::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap(), p[2].as_f64().unwrap());
    assert!((got - centre).norm() < 0.003, "{got}");
    // A cloud in millimetres: the verdict and its reason reach the terminal.
    let mm: Vec<Vector3<f64>> = pts.iter().map(|p| p * 1000.0).collect();
    let cloud_mm = d.join("box_mm.xyz");
    posegrasp::geometry::cloud_io::write_xyz(&cloud_mm, &mm).unwrap();
    let (code, err) = cli(&[
        "estimate",
        "--model",
        "box:0.04,0.06,0.10",
        "--cloud",
        cloud_mm.to_str().unwrap(),
        "--viewpoint",
        "0,0,400",
        "--out",
        out.to_str().unwrap(),
    ]);
    if code == 0 {
        assert!(err.contains("verdict: no_fit —"), "{err}");
    } else {
        assert!(err.contains("--scale") || err.contains("cloud-scale"), "{err}");
    }
    // A covariance that is not positive definite: the point is named.
    let mut bad = cov.clone();
    bad[5] = -bad[5];
    write_ply_with_covariance(&cloud, &pts, &bad).unwrap();
    let (code, err) = cli(&[
        "estimate",
        "--model",
        "box:0.04,0.06,0.10",
        "--cloud",
        cloud.to_str().unwrap(),
        "--viewpoint",
        "0,0,0.4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("box.ply") && err.contains("point 5 is not positive definite"), "{err}");
    // The same file as a scene's cloud: its covariances are read, and the bad one names the file.
    std::fs::write(d.join("box.toml"), format!("{BASE}[sensor]\ncloud = \"box.ply\"\n")).unwrap();
    let sc = Scene::load(&d.join("box.toml")).unwrap();
    let mut state = posegrasp::pipeline::RunState::new(sc);
    state.run_until(posegrasp::pipeline::Stage::Cloud, &Default::default()).unwrap();
    let set = state.cloud.as_ref().unwrap().first();
    assert_eq!(set.noise, posegrasp::estimation::SensorNoise::File);
    assert_eq!(set.covariance.as_ref().map(Vec::len), Some(pts.len()));
    let e = state.run_until(posegrasp::pipeline::Stage::Estimation, &Default::default()).unwrap_err().chained();
    assert!(e.contains("box.ply") && e.contains("point 5 is not positive definite"), "{e}");
}

#[test]
fn a_scene_says_its_cloud_files_unit() {
    let d = temp_dir("cloud_scale");
    let e = scene_err(&d, "scale_zero.toml", &format!("{BASE}[sensor]\ncloud = \"c.xyz\"\ncloud_scale = 0\n"));
    assert!(e.contains("sensor.cloud_scale"), "{e}");
    // A cloud in millimetres with cloud_scale = 0.001 reads as the same cloud in metres.
    let metres = [Vector3::new(0.28, 0.0, 0.05), Vector3::new(0.28, 0.01, 0.06), Vector3::new(0.28, -0.01, 0.04)];
    let mm: Vec<Vector3<f64>> = metres.iter().map(|p| p * 1000.0).collect();
    posegrasp::geometry::cloud_io::write_xyz(&d.join("c.xyz"), &mm).unwrap();
    let p = d.join("mm.toml");
    std::fs::write(&p, format!("{BASE}[sensor]\ncloud = \"c.xyz\"\ncloud_scale = 0.001\n")).unwrap();
    let sc = Scene::load(&p).unwrap();
    let (rep, _, _) = posegrasp::pipeline::acquire_cloud_with(&sc, None).unwrap();
    for (a, b) in rep.points.iter().zip(&metres) {
        assert!((Vector3::from(*a) - b).norm() < 1e-12);
    }
}
