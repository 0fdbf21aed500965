//! The held-out set (`posegrasp::heldout`): what it holds, its ground truth and reference model
//! checked against what the tests construct, and a seeded sample run through `posegrasp heldout`.

use nalgebra::{Matrix3, Point2, Vector3};
use posegrasp::heldout::{self, CloudKind};
use posegrasp::math::pose;
use posegrasp::perception::{Intrinsics, StereoRig};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use std::process::Command;

#[path = "../crates/core/tests/common/mod.rs"]
mod common;

#[test]
fn the_set_holds_what_its_documentation_promises() {
    let cases: Vec<heldout::Case> =
        (0..heldout::SET_SIZE).map(|i| heldout::case(heldout::Set::Heldout, i).expect("case")).collect();
    assert!(cases.len() >= 300);
    let count = |f: &dyn Fn(&heldout::Case) -> bool| cases.iter().filter(|c| f(c)).count();
    for k in [CloudKind::Depth, CloudKind::Stereo, CloudKind::Tactile] {
        assert!(count(&|c| c.kind == k) >= 50, "{k:?}: {}", count(&|c| c.kind == k));
    }
    for prefix in ["generated mug", "generated bottle", "generated blob", "generated prism", "random_urdfs/", "panda "]
    {
        assert!(
            count(&|c| c.object.starts_with(prefix)) >= 8,
            "{prefix}: {}",
            count(&|c| c.object.starts_with(prefix))
        );
    }
    // Sizes, outliers and noise over the documented ranges.
    assert!(count(&|c| c.cloud.len() < 40) >= 10 && count(&|c| c.cloud.len() > 1000) >= 10);
    assert!(cases.iter().all(|c| (3..=2000).contains(&c.cloud.len())), "cloud sizes");
    assert!(count(&|c| c.outlier_rate == 0.2) >= 30 && count(&|c| c.outlier_rate == 0.0) >= 50);
    assert!(count(&|c| c.noise_sigma_m < 5e-4) >= 10 && count(&|c| c.noise_sigma_m > 3e-3) >= 10);
    assert!(count(&|c| c.resting) >= 50 && count(&|c| !c.resting) >= 50);
    assert!(cases.iter().all(|c| (c.kind == CloudKind::Tactile) == c.viewpoint.is_none()));
    // The bottle declares its axis; nothing else claims a symmetry.
    assert!(cases.iter().all(|c| c.model.symmetry.continuous_axis.is_some() == (c.object == "generated bottle")));
}

#[test]
fn each_case_is_the_same_every_time_it_is_made() {
    for i in [0, 7, 101] {
        let (a, b) =
            (heldout::case(heldout::Set::Heldout, i).unwrap(), heldout::case(heldout::Set::Heldout, i).unwrap());
        assert_eq!(a.cloud, b.cloud, "case {i}");
        assert_eq!(a.truth, b.truth, "case {i}");
    }
    let other = heldout::case(heldout::Set::Tuning, 0).unwrap();
    assert_ne!(other.cloud, heldout::case(heldout::Set::Heldout, 0).unwrap().cloud, "another seed, another set");
}

/// The clouds are measured as the reference model says: each inlier's offset from the surface
/// point it was drawn at, in units of its covariance, is χ²₃ (mean 3); the reference model's
/// distance to the visible surface is never more than that offset's; and the truth explains each
/// clean cloud far better than the truth moved by 1 cm or turned by 10°.
#[test]
fn the_reference_model_is_the_generator_s_own() {
    let mut checked = 0;
    let (mut sum, mut count) = (0.0, 0usize);
    for i in 0..60 {
        let c = heldout::case(heldout::Set::Heldout, i).unwrap();
        let terms = heldout::reference_terms(&c, &c.truth);
        for (k, (m2, s)) in terms.iter().enumerate() {
            let Some(t) = c.true_points[k] else { continue };
            let e = c.cloud[k] - t;
            let offset = (e.transpose() * c.covariance[k].try_inverse().unwrap() * e)[0];
            assert!(*m2 <= offset * (1.0 + 1e-9) + 1e-12, "case {i} point {k}: surface {m2} > its own offset {offset}");
            assert!(*s > 0.0 && s.is_finite());
            sum += offset;
            count += 1;
        }
        if c.outlier_rate > 0.0 || c.cloud.len() < 30 {
            continue;
        }
        checked += 1;
        let ll = heldout::reference_log_likelihood(&c, &c.truth);
        let moved = pose(c.truth.translation.vector + Vector3::new(0.01, 0.0, 0.0), c.truth.rotation);
        let turned = pose(
            c.truth.translation.vector,
            nalgebra::UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 10f64.to_radians()) * c.truth.rotation,
        );
        for (what, x) in [("moved 1 cm", moved), ("turned 10°", turned)] {
            let other = heldout::reference_log_likelihood(&c, &x);
            assert!(ll > other + 10.0, "case {i} ({}): truth {ll:.1}, {what} {other:.1}", c.object);
        }
    }
    assert!(checked >= 15, "{checked} clean cases checked");
    // χ²₃ over `count` draws: 3 ± √(6/count).
    let mean = sum / count as f64;
    assert!((mean - 3.0).abs() < 4.0 * (6.0 / count as f64).sqrt(), "mean offset term {mean} over {count}");
}

/// The triangulation covariance is the spread of points triangulated from noisy pixels.
#[test]
fn triangulation_covariance_matches_monte_carlo() {
    let k = Intrinsics { width: 640, height: 480, fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5 };
    let rig = StereoRig::looking_at(k, Vector3::new(0.5, 0.1, 0.4), Vector3::zeros(), Vector3::z(), 0.08).unwrap();
    let p = Vector3::new(0.02, -0.01, 0.03);
    let (pl, pr) = (rig.left.project(&p).unwrap(), rig.right.project(&p).unwrap());
    let sigma = 0.7;
    let c = rig.triangulation_covariance(&pl, &pr, sigma);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let noise = Normal::new(0.0, sigma).unwrap();
    let mut j = |x: &Point2<f64>| Point2::new(x.x + noise.sample(&mut rng), x.y + noise.sample(&mut rng));
    let draws: Vec<Vector3<f64>> = (0..20_000).filter_map(|_| rig.triangulate(&j(&pl), &j(&pr))).collect();
    let mean = draws.iter().sum::<Vector3<f64>>() / draws.len() as f64;
    let emp = draws.iter().map(|d| (d - mean) * (d - mean).transpose()).sum::<Matrix3<f64>>() / draws.len() as f64;
    let view = (p - rig.viewpoint()).normalize();
    let along = |m: &Matrix3<f64>, v: &Vector3<f64>| (v.transpose() * m * v)[0];
    let across = view.cross(&Vector3::z()).normalize();
    for (what, v) in [("along the ray", view), ("across", across)] {
        let (a, b) = (along(&c, &v), along(&emp, &v));
        assert!((a / b - 1.0).abs() < 0.05, "{what}: {a:e} vs Monte Carlo {b:e}");
    }
    // Depth σ ≈ z²·√2·σ/(f·b).
    let z = (p - rig.viewpoint()).norm();
    let predicted = z * z * 2f64.sqrt() * sigma / (525.0 * 0.08);
    assert!((along(&c, &view).sqrt() / predicted - 1.0).abs() < 0.1);
    assert!(along(&c, &view) > 20.0 * along(&c, &across), "long along the viewing ray");
}

/// A seeded sample of the set through the command: every case reported, its miss flag the
/// reference log-likelihoods' verdict, its `grasp > 1 cm` flag its verdict and errors.
#[test]
fn posegrasp_heldout_runs_a_sample_and_reports_every_case() {
    let dir = common::temp_dir("heldout_sample");
    let out = Command::new(env!("CARGO_BIN_EXE_posegrasp"))
        .args(["heldout", "--cases", "6", "--export", "--out"])
        .arg(dir.as_path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("all") && stdout.contains("misses"), "{stdout}");
    let csv = std::fs::read_to_string(dir.as_path().join("cases.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 6);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for r in &rows {
        let (t, e): (f64, f64) = (r[col("ll_truth")].parse().unwrap(), r[col("ll_estimate")].parse().unwrap());
        assert_eq!(r[col("search_miss")] == "true", t - e > heldout::MISS_MARGIN, "{r:?}");
        let (m, d): (f64, f64) = (r[col("error_m")].parse().unwrap(), r[col("error_deg")].parse().unwrap());
        assert_eq!(r[col("confident_wrong")] == "true", r[col("decision")] == "grasp" && (m > 0.01 || d > 10.0));
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.as_path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary[0]["cases"], 6);
    for f in ["000.ply", "000.obj", "000.json", "005.ply"] {
        assert!(dir.as_path().join("cases").join(f).exists(), "{f}");
    }
    let bad = Command::new(env!("CARGO_BIN_EXE_posegrasp"))
        .args(["heldout", "--cases", "0", "--out"])
        .arg(dir.as_path())
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--cases 0"));
}

/// The search additions on the tuning set's first 24 cases, each point's own noise: the evidence
/// likelihood, the polish on every point and the global check (the defaults) against the search
/// alone. Measured when they were made the defaults: 6 search misses and 1 confident wrong
/// answer against 15 and 6.
#[test]
fn the_evidence_and_the_global_check_find_fits_the_search_alone_misses() {
    let dir = common::temp_dir("heldout_tuning_sample");
    let before = dir.as_path().join("before.toml");
    std::fs::write(&before, "[filter]\npolish_all_points = false\nevidence_cap_sigma = 0.0\nglobal_starts = 0\n")
        .unwrap();
    let run = |params: Option<&std::path::Path>, sub: &str| {
        let out_dir = dir.as_path().join(sub);
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_posegrasp"));
        cmd.args(["heldout", "--set", "tuning", "--point-noise", "--cases", "24", "--out"]).arg(&out_dir);
        if let Some(p) = params {
            cmd.arg("--params").arg(p);
        }
        let out = cmd.output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap()).unwrap();
        (summary[0]["search_misses"].as_u64().unwrap(), summary[0]["confident_wrong"].as_u64().unwrap())
    };
    let (misses, wrong) = run(None, "defaults");
    let (misses_before, wrong_before) = run(Some(&before), "before");
    eprintln!("tuning 24: misses {misses} (search alone {misses_before}), grasp > 1 cm {wrong} ({wrong_before})");
    assert!(misses <= 8 && misses + 5 <= misses_before, "misses {misses}, search alone {misses_before}");
    assert!(wrong <= 2 && wrong < wrong_before, "confident wrong {wrong}, search alone {wrong_before}");
}
