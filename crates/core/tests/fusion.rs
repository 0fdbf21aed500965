//! One distribution from several measurement sets: a second view fused with the first, added to
//! a finished estimate, and bad further views.

mod common;

use posegrasp_core::analysis::{analyse, credible_region_volumes};
use posegrasp_core::control::Control;
use posegrasp_core::estimation::measurement::{PointNoise, Scratch};
use posegrasp_core::estimation::scaling_series::scaling_series_sets;
use posegrasp_core::estimation::MeasurementModel;
use posegrasp_core::pipeline::{RunState, Stage};
use posegrasp_core::scene::{Scene, ViewSpec};

/// box_front with its planning off and the seed `seed`.
fn box_front(seed: u64) -> Scene {
    let mut s = common::load("box_front");
    s.file.seed = seed;
    s.file.planning.enabled = false;
    s
}

/// A view of box_front from its right side, above the table.
fn side_view() -> ViewSpec {
    ViewSpec { position: Some([0.30, -0.32, 0.22]), ..Default::default() }
}

/// The estimate's analysis mean, its 90 % region volumes and its verdict's spread.
struct Summary {
    mean: posegrasp_core::math::Pose,
    volumes: (f64, f64),
    position_std_m: f64,
}

fn summary(state: &mut RunState) -> Summary {
    state.run_until(Stage::Analysis, &Control::default()).expect("runs");
    let an = state.analysis.as_ref().unwrap();
    let est = state.estimate.as_ref().unwrap();
    let sym = &state.scene.model.symmetry;
    Summary {
        mean: an.mean,
        volumes: credible_region_volumes(&est.particles, &an.mean, sym, 0.9),
        position_std_m: an.verdict.position_std_m,
    }
}

fn with_views(scene: &Scene, views: Vec<ViewSpec>) -> RunState {
    let mut file = scene.file.clone();
    file.views = views;
    let mut s = Scene::from_file(file, &scene.dir).expect("valid views");
    s.path = scene.path.clone();
    RunState::new(s)
}

/// The median of `v`.
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// ln(a/b), the volumes floored at 1e-30.
fn log_ratio(a: f64, b: f64) -> f64 {
    (a.max(1e-30) / b.max(1e-30)).ln()
}

#[test]
fn a_second_view_sharpens_the_distribution_and_adding_it_later_gives_the_same() {
    let (mut single_std, mut fused_std) = (Vec::new(), Vec::new());
    // Added vs at once, and at once vs at once with another filter seed (the filter's own
    // run-to-run spread): position (m), rotation (deg), |ln| of the two volume ratios.
    let (mut added, mut own) = (vec![Vec::new(); 4], vec![Vec::new(); 4]);
    // Means more than 1 cm from the truth (one of 20 at once, a search miss, on this seed range).
    let (mut far_at_once, mut far_added) = (0, 0);
    for seed in 0..20 {
        let scene = box_front(seed);
        let sym = &scene.model.symmetry;
        let mut one = RunState::new(scene.clone());
        let s1 = summary(&mut one);
        // Both views at once.
        let mut both = with_views(&scene, vec![side_view()]);
        let s2 = summary(&mut both);
        assert_eq!(both.cloud.as_ref().unwrap().sets.len(), 2);
        // The view added to the finished single-view estimate.
        let mut later = one.clone();
        later.add_view(side_view(), &Control::default()).expect("the view is valid");
        assert!(later.analysis.is_none(), "the analysis is invalidated");
        let s3 = summary(&mut later);
        assert_eq!(later.scene.file.views, vec![side_view()]);
        assert_eq!(later.cloud.as_ref().unwrap().points(), both.cloud.as_ref().unwrap().points(), "the same sets");
        // The same sets at once with another filter seed.
        let c = both.cloud.clone().unwrap();
        let f = &scene.file;
        let est = scaling_series_sets(&c.sets, &scene.model, &f.filter, 1000 + seed, &|_, _| {}, &Control::default())
            .expect("runs");
        let an = analyse(&est.particles, sym, &f.analysis).expect("valid parameters");
        let s4 = Summary {
            mean: an.mean,
            volumes: credible_region_volumes(&est.particles, &an.mean, sym, 0.9),
            position_std_m: an.verdict.position_std_m,
        };
        let truth = scene.true_pose;
        for (s, far) in [(&s2, &mut far_at_once), (&s3, &mut far_added)] {
            *far += ((s.mean.translation.vector - truth.translation.vector).norm() > 0.01) as usize;
        }
        single_std.push(s1.position_std_m);
        fused_std.push(s2.position_std_m);
        for (out, s) in [(&mut added, &s3), (&mut own, &s4)] {
            out[0].push((s.mean.translation.vector - s2.mean.translation.vector).norm());
            out[1].push(sym.rotation_distance(&s.mean.rotation, &s2.mean.rotation).to_degrees());
            out[2].push(log_ratio(s.volumes.0, s2.volumes.0));
            out[3].push(log_ratio(s.volumes.1, s2.volumes.1));
        }
    }
    assert!(far_at_once <= 2 && far_added <= 1, "means 1 cm off: {far_at_once} at once, {far_added} added");
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(mean(&fused_std) < 0.7 * mean(&single_std), "{fused_std:?} vs {single_std:?}");
    // Within the filter's own run-to-run spread: the medians over seeds of the differences
    // at most 1.5 times those between two runs at once (or the 1 mm, 1°, 20 %). The
    // orientation region is the exception: the refinement keeps the prior's orientation radius,
    // coarser than two views reach at once, and its 90 % region is larger (median ×1.6 on these
    // seeds); bounded here at ×2.
    for (k, floor) in [(0, 1e-3), (1, 1.0), (2, 1.2f64.ln()), (3, 2f64.ln())] {
        let abs = |v: &Vec<f64>| v.iter().map(|x| x.abs()).collect::<Vec<f64>>();
        let (a, o) = (median(abs(&added[k])), median(abs(&own[k])));
        eprintln!("measure {k}: added vs at once {a:.4}, own spread {o:.4}");
        assert!(a <= floor.max(1.5 * o), "measure {k}: {:?} vs own {:?}", added[k], own[k]);
    }
}

#[test]
fn a_view_that_sees_nothing_is_left_out_with_a_warning_and_a_touch_set_joins_the_cameras() {
    let scene = box_front(3);
    // Looking away from the box: the view is left out, view 0 and the good view are used.
    let away = ViewSpec { position: Some([0.3, 0.0, 0.3]), look_at: Some([1.0, 0.0, 0.3]), ..Default::default() };
    let mut state = with_views(&scene, vec![away, side_view()]);
    state.run_until(Stage::Analysis, &Control::default()).expect("the other views are used");
    let c = state.cloud.as_ref().unwrap();
    assert_eq!(c.sets.len(), 2);
    assert_eq!(c.report.sets.len(), 2);
    assert!(
        c.report.warnings.iter().any(|w| w.contains("views[0]") && w.contains("too little")),
        "{:?}",
        c.report.warnings
    );
    // A tactile set (a file, no viewpoint, its own σ) beside the stereo view.
    let dir = std::env::temp_dir().join("posegrasp_fusion_touch");
    std::fs::create_dir_all(&dir).unwrap();
    let truth = scene.true_pose;
    // Five contacts on the box's back and sides (faces the cameras do not see), exact.
    let local = [[0.02, 0.0, 0.0], [0.02, 0.02, 0.03], [0.0, 0.0325, 0.0], [0.0, -0.0325, -0.03], [0.01, 0.0325, 0.04]];
    let text: String = local
        .iter()
        .map(|p| {
            let w = truth * nalgebra::Point3::from(nalgebra::Vector3::from(*p));
            format!("{} {} {}\n", w.x, w.y, w.z)
        })
        .collect();
    std::fs::write(dir.join("touch.xyz"), text).unwrap();
    let touch = ViewSpec {
        cloud: Some(dir.join("touch.xyz").display().to_string()),
        noise_sigma_m: Some(0.001),
        ..Default::default()
    };
    let mut state = with_views(&scene, vec![touch]);
    state.run_until(Stage::Estimation, &Control::default()).expect("runs");
    let c = state.cloud.as_ref().unwrap();
    assert_eq!(c.sets[1].viewpoint, None);
    assert_eq!(c.sets[1].noise, posegrasp_core::estimation::SensorNoise::Isotropic { sigma_m: 0.001 });
    assert_eq!(c.points().len(), 25);
}

#[test]
fn a_bad_covariance_in_a_further_set_names_that_set() {
    let scene = box_front(1);
    let dir = std::env::temp_dir().join("posegrasp_fusion_badcov");
    std::fs::create_dir_all(&dir).unwrap();
    let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float cov_xx\nproperty float cov_xy\nproperty float cov_xz\nproperty float cov_yy\nproperty float cov_yz\nproperty float cov_zz\nend_header\n0.28 0 0.05 1e-6 0 0 1e-6 0 1e-6\n0.28 0.01 0.06 -1e-6 0 0 1e-6 0 1e-6\n0.28 -0.01 0.07 1e-6 0 0 1e-6 0 1e-6\n";
    let path = dir.join("bad.ply");
    std::fs::write(&path, ply).unwrap();
    let view =
        ViewSpec { cloud: Some(path.display().to_string()), viewpoint: Some([0.0, 0.0, 0.2]), ..Default::default() };
    let mut state = with_views(&scene, vec![view]);
    let e = state.run_until(Stage::Estimation, &Control::default()).unwrap_err();
    let text = posegrasp_core::report::chain(&e);
    assert!(text.contains("bad.ply") && text.contains("point 1") && text.contains("positive definite"), "{text}");
}

/// A grasp attempt's contacts lie on the true surface and, as a touch measurement with the
/// hand's `touch_noise_m`, the truth explains them as the noise model says (mean term ≤ 1 per
/// point); the set joins the cloud's and the estimate is refined with it.
#[test]
fn a_grasp_attempts_contacts_are_a_measurement_the_truth_explains() {
    let mut tried = 0;
    for seed in 0..6 {
        let mut scene = box_front(seed);
        scene.file.sensor.points = 8;
        let mut state = RunState::new(scene.clone());
        state.run_until(Stage::Analysis, &Control::default()).unwrap();
        state.run_until(Stage::Grasp, &Control::default()).unwrap();
        let grasp = state.grasp.clone().unwrap();
        let Some(best) = grasp.best else { continue };
        let f = &scene.file;
        let palm = grasp.candidates[best].candidate.pose;
        let o = scene.grasp_setup.hand.close(&palm, &scene.model, &scene.true_pose, &f.grasp.hand).unwrap();
        let Some(touch) = o.touch_set(f.grasp.hand.touch_noise_m) else { continue };
        assert_eq!(touch.viewpoint, None);
        // On the surface where the object is once the hand has closed.
        for p in &touch.points {
            let local = o.object_pose.inverse_transform_point(&nalgebra::Point3::from(*p)).coords;
            let d = scene.model.signed_distance_value(&local).abs();
            assert!(d <= f.grasp.hand.contact_tolerance_m + 1e-6, "seed {seed}: a contact {d} m off the surface");
        }
        // The truth's terms: each contact's squared distance in units of its σ (the push moves the
        // object by less than a millimetre here).
        let noise: Vec<PointNoise> = touch.covariance.as_ref().unwrap().iter().map(|c| PointNoise::new(*c)).collect();
        let mm = MeasurementModel::new(&scene.model, &touch.points, None, f.filter.noise_sigma_m, 1.0)
            .with_point_noise(Some(&noise));
        let u = mm.potential(&scene.true_pose, &mut Scratch::default());
        assert!(u / touch.points.len() as f64 <= 1.0, "seed {seed}: mean term {}", u / touch.points.len() as f64);
        let n = touch.points.len();
        let runs = state.executions;
        state.add_measurement(touch, vec![false; n], &Control::default()).unwrap();
        let c = state.cloud.as_ref().unwrap();
        assert_eq!((c.sets.len(), c.report.sets.len(), c.points().len()), (2, 2, 8 + n));
        assert_eq!(state.executions[1], runs[1] + 1, "the estimate refined");
        assert!(state.analysis.is_none() && state.grasp.is_none());
        tried += 1;
    }
    assert!(tried >= 4, "{tried} seeds gave contacts");
}

/// The search weighs its first k₀ measurements: with two views of 20 points each (fewer than
/// `max_points`, so nothing is reduced) they come from both views.
#[test]
fn the_searchs_first_points_come_from_every_set() {
    let scene = box_front(2);
    let mut state = with_views(&scene, vec![side_view()]);
    state.run_until(Stage::Estimation, &Control::default()).unwrap();
    let c = state.cloud.as_ref().unwrap();
    let est = state.estimate.as_ref().unwrap();
    let k0 = scene.file.filter.search_points;
    assert_eq!(est.iterations[0].points, k0);
    let first: Vec<_> = est.points_used[..k0].to_vec();
    for (k, set) in c.sets.iter().enumerate() {
        let from = first.iter().filter(|p| set.points.contains(p)).count();
        assert!(from >= k0 / 4, "set {k}: {from} of the first {k0}");
    }
}
