//! The experiment harness: its statistics against constructed ground truth, trials independent of
//! slicing and threads, the oracle as a ceiling, perfect data, and bad input.

use nalgebra::{UnitQuaternion, Vector3};
use posegrasp::estimation::Particle;
use posegrasp::experiment::summary::{mcnemar_exact, wilson};
use posegrasp::experiment::{credible_levels, run_trials, ExperimentParams, Strategy, Vary};
use posegrasp::geometry::Symmetry;
use posegrasp::math::pose;
use posegrasp::scene::Scene;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::path::{Path, PathBuf};
use std::process::Command;

fn scene(name: &str) -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name)).unwrap()
}

#[test]
fn wilson_and_mcnemar_match_published_values() {
    // Wilson intervals (Newcombe 1998, Table I: 0/10 → [0, 0.2775]; 5/10 → [0.2366, 0.7634]).
    let w = wilson(0, 10);
    assert!(w[0] == 0.0 && (w[1] - 0.2775).abs() < 5e-5, "{w:?}");
    let w = wilson(5, 10);
    assert!((w[0] - 0.2366).abs() < 5e-5 && (w[1] - 0.7634).abs() < 5e-5, "{w:?}");
    let w = wilson(81, 263);
    assert!((w[0] - 0.2553).abs() < 5e-4 && (w[1] - 0.3662).abs() < 5e-4, "{w:?}");
    // McNemar exact: 0 vs 6 discordant pairs → 2 · 2⁻⁶; 5 vs 5 → 1.
    assert!((mcnemar_exact(0, 6) - 0.03125).abs() < 1e-12);
    assert!((mcnemar_exact(5, 5) - 1.0).abs() < 1e-12);
    assert!((mcnemar_exact(2, 10) - 0.038_574_2).abs() < 1e-6, "{}", mcnemar_exact(2, 10));
}

/// When the truth is drawn from the very distribution the particles sample, its credible level is
/// uniform: the truth falls in the α region in a fraction α of the draws.
#[test]
fn credible_regions_are_calibrated_when_the_truth_comes_from_the_particles_distribution() {
    let draws = 400;
    let levels = [0.5, 0.9, 0.95];
    let mut hits = [[0usize; 3]; 2];
    let n = Normal::new(0.0, 1.0).unwrap();
    for seed in 0..draws {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // An anisotropic position spread (1 cm, 4 mm, 1 mm along a random frame) and a rotation
        // spread of 5° about a random axis direction mix.
        let frame = UnitQuaternion::from_scaled_axis(Vector3::new(n.sample(&mut rng), n.sample(&mut rng), 0.3));
        let sigma = Vector3::new(0.01, 0.004, 0.001);
        let draw = |rng: &mut ChaCha8Rng| {
            let local = Vector3::new(sigma.x * n.sample(rng), sigma.y * n.sample(rng), sigma.z * n.sample(rng));
            let rv = Vector3::new(n.sample(rng), n.sample(rng), n.sample(rng)) * 5f64.to_radians();
            pose(Vector3::new(0.3, 0.0, 0.06) + frame * local, UnitQuaternion::from_scaled_axis(rv))
        };
        let particles: Vec<Particle> =
            (0..600).map(|_| Particle { pose: draw(&mut rng), weight: 1.0 / 600.0, potential: 0.0 }).collect();
        let truth = draw(&mut rng);
        let mean = pose(Vector3::new(0.3, 0.0, 0.06), UnitQuaternion::identity());
        let (lp, lo) = credible_levels(&particles, &mean, &truth, &Symmetry::none());
        for (k, &a) in levels.iter().enumerate() {
            hits[0][k] += (lp <= a) as usize;
            hits[1][k] += (lo <= a) as usize;
        }
    }
    for (what, h) in ["position", "orientation"].iter().zip(hits) {
        for (k, &a) in levels.iter().enumerate() {
            let rate = h[k] as f64 / draws as f64;
            // Four binomial standard deviations (plus the sampling error of a 600-particle set).
            let tol = 4.0 * (a * (1.0 - a) / draws as f64).sqrt() + 0.01;
            assert!((rate - a).abs() <= tol, "{what}: truth in the {a} region {rate} of the time (±{tol})");
        }
    }
}

/// With perfect data (no pixel noise, 200 points) the distribution's grasp and the point-to-point
/// ICP pose's grasp succeed on the true pose; the oracle is at least as good as every strategy.
#[test]
fn perfect_data_grasps_succeed_and_the_oracle_is_the_ceiling() {
    let mut sc = scene("box_front.toml");
    sc.file.sensor.pixel_noise_px = 0.0;
    sc.file.sensor.points = 200;
    let params = ExperimentParams {
        trials: 20,
        vary: vec![Vary::Pose],
        planning: false,
        icp_points: vec![],
        ..Default::default()
    };
    let records: Vec<_> = run_trials(&sc, &params, 0..20, true, None, &|_| {}).into_iter().map(|r| r.0).collect();
    let s = posegrasp::experiment::summary::summarise("box_front", sc.file.seed, "box", &params, &records);
    assert!(s.failed_trials.is_empty(), "{:?}", s.failed_trials);
    let rate = |st: Strategy| s.strategies[st as usize].success.rate;
    eprintln!("{}", posegrasp::experiment::summary::table(&s));
    assert!(rate(Strategy::Distribution) >= 0.95, "distribution {}", rate(Strategy::Distribution));
    assert!(rate(Strategy::IcpPointToPoint) >= 0.95, "ICP point-to-point {}", rate(Strategy::IcpPointToPoint));
    for st in Strategy::ONE_VIEW {
        assert!(rate(Strategy::Oracle) >= rate(st), "oracle {} < {} {}", rate(Strategy::Oracle), st.name(), rate(st));
    }
    // The true pose varied: every trial has its own.
    let mut poses: Vec<[u64; 2]> =
        records.iter().map(|r| [r.true_pose[0].to_bits(), r.true_pose[1].to_bits()]).collect();
    poses.dedup();
    assert_eq!(poses.len(), records.len());
}

/// Under every kind of variation, calibration errors included, the oracle (given the true pose in
/// the robot's own frame) does exactly what it predicts, and so is a ceiling.
#[test]
fn the_oracle_executes_what_it_predicts_under_calibration_errors() {
    let sc = scene("box_front.toml");
    let params = ExperimentParams {
        trials: 8,
        vary: Vary::ALL.to_vec(),
        planning: false,
        icp_points: vec![20],
        ..Default::default()
    };
    let records: Vec<_> = run_trials(&sc, &params, 0..8, true, None, &|_| {}).into_iter().map(|r| r.0).collect();
    let mut ran = 0;
    for r in &records {
        assert!(r.base_error.iter().any(|&e| e != 0.0) && r.camera_error.iter().any(|&e| e != 0.0));
        assert!(params.points.contains(&r.points));
        assert!((0.25..=1.5).contains(&r.pixel_noise_px) && (0.0..=0.2).contains(&r.outlier_fraction));
        if r.error.is_some() {
            continue;
        }
        ran += 1;
        let o = r.strategies.iter().find(|o| o.strategy == Strategy::Oracle).unwrap();
        assert_eq!(
            o.success,
            o.predicted == 1.0,
            "trial {}: oracle predicted {} but {:?}",
            r.index,
            o.predicted,
            o.reason
        );
        for other in &r.strategies {
            assert!(o.success || !other.success || o.candidate.is_none(), "trial {}", r.index);
        }
    }
    assert!(ran >= 6, "only {ran} of 8 trials ran");
}

/// The lazy single-pose choice (IK only until a grasp is found) is the full ranking with that
/// pose as the only hypothesis, walked by score with the same tie order.
#[test]
fn the_single_pose_choice_equals_the_full_ranking_walked_in_order() {
    use posegrasp::grasp::{first_single_pose_grasp, rank_grasps};
    let sc = scene("box_front.toml");
    let params = &sc.file.grasp;
    for k in 0..3u64 {
        let mut p = sc.true_pose;
        p.translation.vector += Vector3::new(0.004 * k as f64, -0.003 * k as f64, 0.0);
        p.rotation = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.1 * k as f64) * p.rotation;
        let key = |i: usize| posegrasp::math::derive_seed(k, i as u64, 0);
        // Accept only every other kept grasp, so that the walk goes past the first one.
        let mut seen = 0;
        let lazy = first_single_pose_grasp(&sc.grasp_setup, &sc.model, &p, params, 40 + k, key, |_| {
            seen += 1;
            seen % 2 == 0
        })
        .unwrap()
        .expect("a grasp");
        let one = [Particle { pose: p, weight: 1.0, potential: 0.0 }];
        let full = rank_grasps(&sc.grasp_setup, &sc.model, &one, &p, params, 40 + k).unwrap();
        let mut order = posegrasp::planning::ranked(&full);
        order.sort_by(|&a, &b| full.candidates[b].score.total_cmp(&full.candidates[a].score).then(key(a).cmp(&key(b))));
        let second = order[1];
        assert_eq!(lazy.0, second, "pose {k}");
        assert_eq!(lazy.1.ik, full.candidates[second].ik, "pose {k}");
        assert_eq!(lazy.1.score, full.candidates[second].score);
    }
}

fn exe() -> Command {
    Command::new(env!("CARGO_BIN_EXE_posegrasp"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("posegrasp-exp-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run_ok(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A run split into three slices (as a job array would run it) and merged gives the very bytes
/// of one run of all trials with two jobs in parallel: records, table, summary and plots.
#[test]
fn slices_merged_equal_one_parallel_run_bit_for_bit() {
    let d = tmp("slices");
    let box_front = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/box_front.toml");
    let base = |out: &Path| {
        let mut c = exe();
        c.arg("experiment").arg(&box_front).args(["--trials", "6", "--vary", "pose,noise"]).arg("--out").arg(out);
        c
    };
    let whole = d.join("whole");
    run_ok(base(&whole).args(["--jobs", "2"]));
    let mut slices = Vec::new();
    for (k, s) in ["0..2", "2..4", "4..6"].iter().enumerate() {
        let out = d.join(format!("slice-{k}"));
        run_ok(base(&out).args(["--slice", s, "--no-plots", "--threads", "1"]));
        slices.push(out);
    }
    let merged = d.join("merged");
    // Given out of order: the merge sorts the records.
    run_ok(
        exe().args(["experiment", "merge"]).arg(&slices[2]).arg(&slices[0]).arg(&slices[1]).arg("--out").arg(&merged),
    );
    for f in [
        "trials.json",
        "trials.csv",
        "summary.json",
        "success.png",
        "calibration.png",
        "icp_points.png",
        "clearance.png",
    ] {
        let a = std::fs::read(whole.join(f)).unwrap();
        let b = std::fs::read(merged.join(f)).unwrap();
        assert!(a == b, "{f} differs between the single run and the merged slices");
    }
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(whole.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["trials"], 6);
    // Paths were planned and checked against the true object.
    assert!(summary["paths"][0]["planned"].as_u64().unwrap() >= 4, "{}", summary["paths"]);
    let csv = std::fs::read_to_string(whole.join("trials.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6 * Strategy::ONE_VIEW.len());
    // A missing slice is refused, naming the missing trials; `--partial` summarises what is there.
    let out = exe()
        .args(["experiment", "merge"])
        .arg(&slices[0])
        .arg(&slices[2])
        .arg("--out")
        .arg(d.join("m2"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("4 of the 6 trials") && err.contains("missing: 2, 3"), "{err}");
    run_ok(
        exe()
            .args(["experiment", "merge", "--partial", "--no-plots"])
            .arg(&slices[0])
            .arg(&slices[2])
            .arg("--out")
            .arg(d.join("m3")),
    );
    // The same slice twice is refused.
    let out = exe()
        .args(["experiment", "merge"])
        .arg(&slices[0])
        .arg(&slices[0])
        .arg("--out")
        .arg(d.join("m4"))
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("trial 0 is also in"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_experiment_input_is_a_clear_error() {
    let d = tmp("bad");
    let box_front = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/box_front.toml");
    let fails = |args: &[&str], expect: &str| {
        let out = exe().arg("experiment").arg(&box_front).args(args).arg("--out").arg(d.join("o")).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(expect), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    };
    fails(&["--trials", "4", "--slice", "3..9"], "need 0 ≤ A < B ≤ 4");
    fails(&["--trials", "4", "--slice", "x"], "expected A..B");
    fails(&["--vary", "pose,wind"], "pose, noise, points, outliers or calibration");
    fails(&["--trials", "0"], "experiment.trials");
    fails(&["--set", "experiment.yaw_range_deg=400"], "experiment.yaw_range_deg");
    fails(&["--set", "experiment.nope=1"], "nope");
    fails(&["--jobs", "0"], "--jobs");
    let cfg = d.join("bad.toml");
    std::fs::write(&cfg, "pixel_noise_px = [1.0, 0.5]\n").unwrap();
    fails(&["--config", cfg.to_str().unwrap()], "experiment.pixel_noise_px[1]");
    // Slices of different experiments are not merged.
    let a = d.join("a");
    let b = d.join("b");
    let one = |out: &Path, extra: &[&str]| {
        run_ok(
            exe()
                .arg("experiment")
                .arg(&box_front)
                .args(["--trials", "2", "--no-planning", "--no-plots"])
                .args(extra)
                .arg("--out")
                .arg(out),
        )
    };
    one(&a, &["--slice", "0..1"]);
    one(&b, &["--slice", "1..2", "--set", "sensor.points=30"]);
    let out = exe().args(["experiment", "merge"]).arg(&a).arg(&b).arg("--out").arg(d.join("m")).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("`parameters` differs"), "{err}");
    let out =
        exe().args(["experiment", "merge"]).arg(d.join("nowhere")).arg("--out").arg(d.join("m")).output().unwrap();
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("nowhere"));
    let _ = std::fs::remove_dir_all(&d);
}

/// The text inside every `<text>` element of an SVG document.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| Some(t.split_once('>')?.1.split_once("</text>")?.0.trim().to_string()))
        .collect()
}

/// `dir/name.svg`, checked to parse (usvg) and to hold each of `want` as text; its text.
fn svg_with_texts(dir: &Path, name: &str, want: &[&str]) -> String {
    let text = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
    svg2pdf::usvg::Tree::from_str(&text, &svg2pdf::usvg::Options::default())
        .unwrap_or_else(|e| panic!("{name}.svg does not parse: {e}"));
    let texts = svg_texts(&text);
    for w in want {
        assert!(texts.iter().any(|t| t.contains(w)), "{name}.svg lacks the text {w:?}: {texts:?}");
    }
    text
}

/// Plots for papers: each SVG parses (usvg) and holds its axis labels as text, each PDF opens in
/// lopdf and its extracted text holds them too, a PNG at 300 dpi is 7 in × 300 px wide, and a run
/// without planning writes no (empty) clearance plot and says why.
#[test]
fn plots_are_vector_with_their_labels_as_text_or_png_at_a_chosen_resolution_and_never_empty() {
    let d = tmp("formats");
    let box_front = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/box_front.toml");
    let run = |extra: &[&str], out: &Path| {
        exe()
            .arg("experiment")
            .arg(&box_front)
            .args(["--trials", "4", "--jobs", "2", "--no-planning"])
            .args(extra)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap()
    };
    let labels: [(&str, &[&str]); 3] = [
        ("success", &["success rate (bars: 95 % Wilson interval)", "distribution", "oracle"]),
        ("calibration", &["nominal level α", "observed frequency", "position"]),
        ("icp_points", &["failure rate", "PointToPlane"]),
    ];
    let svg_dir = d.join("svg");
    let out = run(&["--format", "svg"], &svg_dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("plot not written: clearance: no path was planned"), "{err}");
    assert!(!svg_dir.join("clearance.svg").exists() && !svg_dir.join("clearance.png").exists());
    for (name, want) in labels {
        let text = svg_with_texts(&svg_dir, name, want);
        assert!(text.contains(r#"width="7in""#), "{name}.svg is not sized in inches");
    }
    let pdf_dir = d.join("pdf");
    let out = run(&["--format", "pdf"], &pdf_dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for (name, want) in labels {
        let doc = lopdf::Document::load(pdf_dir.join(format!("{name}.pdf"))).expect("the PDF opens");
        // svg2pdf places the glyphs one by one; lopdf returns each on its own line.
        let text = doc.extract_text(&[1]).expect("its text extracts").replace('\n', "");
        for w in want {
            assert!(text.contains(w), "{name}.pdf lacks the text {w:?}: {text:?}");
        }
    }
    let png_dir = d.join("png");
    let out = run(&["--dpi", "300"], &png_dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(image::image_dimensions(png_dir.join("success.png")).unwrap(), (2100, 1400));
    // --dpi is for PNG only, and checked before any trial runs.
    let out = run(&["--format", "svg", "--dpi", "300"], &d.join("bad"));
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("--dpi applies to --format png"));
    let out = run(&["--dpi", "5"], &d.join("bad2"));
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("--dpi"));
    let _ = std::fs::remove_dir_all(&d);
}

/// `run` writes the stage plots the workbench shows beside its figures, in the format asked for:
/// each SVG parses and holds its axis labels as text, the PDF opens with them in its text; with
/// planning off the path-cost plot is not written and the log says why; a `--dpi` the format
/// cannot take is refused before anything runs.
#[test]
fn run_writes_the_stage_plots_as_figures_for_papers_with_their_labels_as_text() {
    let d = tmp("stage_plots");
    let ball = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/ball.toml");
    let run = |extra: &[&str], out: &Path| {
        Command::new(env!("CARGO_BIN_EXE_posegrasp"))
            .arg("run")
            .arg(&ball)
            .args(["--set", "render.width=160", "--set", "render.height=120", "--backend", "gl"])
            .args(extra)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap()
    };
    let labels: [(&str, &[&str]); 4] = [
        ("filter_iterations", &["iteration n", "log₁₀ of the value", "temperature T", "δ position (mm)"]),
        ("particle_weights", &["log₁₀ normalised weight", "particles"]),
        ("grasp_scores", &["score (success probability)", "kept"]),
        ("path_cost", &["cost c(q)", "T-RRT (Eq. 10)", "RRT-Connect"]),
    ];
    let svg_dir = d.join("svg");
    let out = run(&["--format", "svg"], &svg_dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for (name, want) in labels {
        svg_with_texts(&svg_dir, name, want);
    }
    let pdf_dir = d.join("pdf");
    let out = run(&["--format", "pdf"], &pdf_dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc = lopdf::Document::load(pdf_dir.join("grasp_scores.pdf")).expect("the PDF opens");
    let text = doc.extract_text(&[1]).expect("its text extracts").replace('\n', "");
    assert!(text.contains("score (success probability)"), "{text:?}");
    let plain = d.join("no_planning");
    let out = run(&["--set", "planning.enabled=false"], &plain);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("plot not written: path_cost: no path was planned (planning.enabled = false)"), "{err}");
    assert!(plain.join("filter_iterations.png").exists() && !plain.join("path_cost.png").exists());
    let bad = d.join("bad");
    let out = run(&["--format", "svg", "--dpi", "300"], &bad);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("--dpi applies to --format png"));
    assert!(!bad.exists(), "refused before anything ran");
    let _ = std::fs::remove_dir_all(&d);
}

/// With `views`, the two-view strategies run: the next best view taken exactly when the verdict
/// says observe_again (the control likewise), ICP on two clouds whenever a usable view exists,
/// and the summary compares the next best view with one view, its control and two-view ICP.
#[test]
fn the_two_view_strategies_take_a_view_when_the_verdict_asks_for_one() {
    let sc = scene("box_front.toml");
    let params = ExperimentParams { trials: 6, planning: false, icp_points: vec![], views: true, ..Default::default() };
    let records: Vec<_> = run_trials(&sc, &params, 0..6, true, None, &|_| {}).into_iter().map(|r| r.0).collect();
    let s = posegrasp::experiment::summary::summarise("box_front", sc.file.seed, "box", &params, &records);
    assert!(s.failed_trials.is_empty(), "{:?}", s.failed_trials);
    assert_eq!(s.strategies.len(), Strategy::ONE_VIEW.len() + Strategy::TWO_VIEWS.len());
    for r in &records {
        let o = |st: Strategy| r.strategies.iter().find(|o| o.strategy == st).expect("ran");
        let asked = r.decision == Some(posegrasp::analysis::Decision::ObserveAgain);
        for st in [Strategy::DistributionNbv, Strategy::DistributionRandomView] {
            assert_eq!(o(st).views, asked as usize, "trial {} {}", r.index, st.name());
            if !asked {
                assert_eq!(o(st).success, o(Strategy::Distribution).success);
            }
        }
        assert_eq!(o(Strategy::IcpTwoViews).views, 1);
    }
    let pairs: Vec<(Strategy, Strategy)> = s.comparisons.iter().map(|c| (c.better, c.than)).collect();
    for than in [Strategy::Distribution, Strategy::DistributionRandomView, Strategy::IcpTwoViews] {
        assert!(pairs.contains(&(Strategy::DistributionNbv, than)), "{pairs:?}");
    }
    let nbv = s.strategies.iter().find(|x| x.strategy == Strategy::DistributionNbv).unwrap();
    assert_eq!(
        nbv.extra_views,
        records.iter().filter(|r| r.decision == Some(posegrasp::analysis::Decision::ObserveAgain)).count()
    );
}

/// With `touch`, a failed first grasp is followed by a second attempt: the blind control takes the
/// next grasp of the same ranking, the touch strategy re-estimates with the contacts first; a
/// first grasp that succeeds is both strategies' outcome.
#[test]
fn the_regrasp_strategies_grasp_again_only_after_a_failure() {
    let mut sc = scene("box_front.toml");
    sc.file.sensor.points = 8;
    let params = ExperimentParams { trials: 8, planning: false, icp_points: vec![], touch: true, ..Default::default() };
    let records: Vec<_> = run_trials(&sc, &params, 0..8, true, None, &|_| {}).into_iter().map(|r| r.0).collect();
    let s = posegrasp::experiment::summary::summarise("box_front", sc.file.seed, "box", &params, &records);
    assert!(s.failed_trials.is_empty(), "{:?}", s.failed_trials);
    for r in &records {
        let o = |st: Strategy| r.strategies.iter().find(|o| o.strategy == st).expect("ran");
        let first = o(Strategy::Distribution);
        for st in [Strategy::TouchRegrasp, Strategy::BlindRegrasp] {
            if first.success {
                assert!(o(st).success && o(st).touches == 0, "trial {} {}", r.index, st.name());
            } else if first.candidate.is_none() {
                // No feasible first grasp: no attempt, nothing to try again.
                assert!(!o(st).success && o(st).touches == 0, "trial {} {}", r.index, st.name());
            } else {
                assert_eq!(o(st).touches, 1, "trial {} {}", r.index, st.name());
            }
        }
    }
    assert!(s.comparisons.iter().any(|c| c.better == Strategy::TouchRegrasp && c.than == Strategy::BlindRegrasp));
}
