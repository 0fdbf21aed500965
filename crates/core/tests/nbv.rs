//! The next best view: candidates, scores against what each view then shows, bad candidates,
//! and the `--views` policy.

mod common;

use posegrasp_core::control::Control;
use posegrasp_core::nbv::{candidate_views, CandidateView, NbvParams};
use posegrasp_core::pipeline::{RunState, Stage};
use posegrasp_core::scene::{Scene, ViewSpec};

fn box_front(seed: u64) -> Scene {
    let mut s = common::load("box_front");
    s.file.seed = seed;
    s.file.planning.enabled = false;
    s
}

fn ready(scene: &Scene) -> RunState {
    let mut state = RunState::new(scene.clone());
    state.run_until(Stage::Analysis, &Control::default()).expect("runs");
    state.run_until(Stage::Grasp, &Control::default()).expect("runs");
    state
}

#[test]
fn the_view_sphere_surrounds_the_centre_at_the_rigs_distance() {
    let scene = box_front(0);
    let centre = nalgebra::Vector3::new(0.3, 0.0, 0.06);
    let p = NbvParams::default();
    let views = candidate_views(&scene, &p, &centre);
    assert_eq!(views.len(), p.sphere_views);
    let c = &scene.file.cameras;
    let r = (nalgebra::Vector3::from(c.position) - nalgebra::Vector3::from(c.look_at)).norm();
    for (pos, look) in &views {
        let d = pos - centre;
        assert!((d.norm() - r).abs() < 1e-9 && *look == centre);
        let el = (d.z / d.norm()).asin().to_degrees();
        assert!(el >= p.min_elevation_deg - 1e-9 && el <= p.max_elevation_deg + 1e-9, "{el}");
    }
    // Every azimuth quadrant has views.
    for q in 0..4 {
        assert!(views.iter().any(|(pos, _)| {
            let a = (pos.y - centre.y).atan2(pos.x - centre.x).rem_euclid(std::f64::consts::TAU);
            (a / std::f64::consts::FRAC_PI_2) as usize == q
        }));
    }
}

/// Over seeds, the view the scores rank best sharpens the distribution more than the one they
/// rank worst (among the usable), measured by what each view then shows: the updated
/// distribution's position spread (mean) and the error of its mean (median: one seed's search
/// misses after the best view, 27 mm off with σ 0.3 mm — the filter's search problem, not the
/// view's).
#[test]
fn the_best_scored_view_teaches_more_than_the_worst() {
    let (mut best_std, mut worst_std, mut before) = (0.0, 0.0, 0.0);
    let (mut best_err, mut worst_err) = (Vec::new(), Vec::new());
    let seeds = 0..8u64;
    for seed in seeds.clone() {
        let scene = box_front(seed);
        let state = ready(&scene);
        let r = state.next_best_views().expect("scores");
        assert_eq!(r.views.len() + r.refused.len(), scene.file.nbv.sphere_views);
        let usable: Vec<_> = r.views.iter().filter(|v| v.usable).collect();
        assert!(usable.len() >= 10, "seed {seed}: {} usable", usable.len());
        assert_eq!(r.best, Some(0));
        // Ranked: expected success in whole points, then spread.
        for w in usable.windows(2) {
            let pts = |v: &posegrasp_core::nbv::ScoredView| (v.expected_success * 100.0).floor();
            assert!(
                pts(w[0]) > pts(w[1]) || (pts(w[0]) == pts(w[1]) && w[0].expected_spread_m <= w[1].expected_spread_m)
            );
        }
        before += state.analysis.as_ref().unwrap().verdict.position_std_m;
        for (v, std, err) in
            [(usable[0], &mut best_std, &mut best_err), (usable[usable.len() - 1], &mut worst_std, &mut worst_err)]
        {
            let mut s = state.clone();
            let spec = ViewSpec { position: Some(v.position), look_at: Some(v.look_at), ..Default::default() };
            s.add_view(spec, &Control::default()).expect("a usable view");
            s.run_until(Stage::Analysis, &Control::default()).unwrap();
            let an = s.analysis.as_ref().unwrap();
            *std += an.verdict.position_std_m;
            err.push((an.mean.translation.vector - scene.true_pose.translation.vector).norm());
        }
    }
    let n = (seeds.end - seeds.start) as f64;
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[v.len() / 2 - 1] + v[v.len() / 2]) / 2.0
    };
    let (best_err, worst_err) = (median(best_err), median(worst_err));
    eprintln!(
        "position std: before {:.2} mm, best view {:.2}, worst {:.2}; median error best {:.2} mm, worst {:.2}",
        before / n * 1e3,
        best_std / n * 1e3,
        worst_std / n * 1e3,
        best_err * 1e3,
        worst_err * 1e3
    );
    assert!(best_std < worst_std && best_std < 0.6 * before, "{best_std} vs {worst_std}, before {before}");
    assert!(best_err < worst_err, "{best_err} vs {worst_err}");
}

#[test]
fn bad_candidates_are_refused_with_their_reason_and_blind_ones_are_not_usable() {
    let mut scene = box_front(1);
    scene.file.nbv.candidates = vec![
        CandidateView { position: [0.3, 0.3, 0.25], look_at: None },
        CandidateView { position: [0.3, 0.0, -0.2], look_at: None },
        CandidateView { position: [0.3, 0.0, 0.06], look_at: None },
        // Looking away from the object.
        CandidateView { position: [0.3, -0.3, 0.25], look_at: Some([0.3, -1.0, 0.25]) },
    ];
    let state = ready(&scene);
    let r = state.next_best_views().expect("scores");
    assert_eq!(r.refused.len(), 2, "{:?}", r.refused);
    assert!(r.refused[0].reason.contains("above the table"), "{}", r.refused[0].reason);
    assert!(r.refused[1].reason.contains("outside the object"), "{}", r.refused[1].reason);
    assert_eq!(r.views.len(), 2);
    assert!(r.views[0].usable && r.views[0].position == [0.3, 0.3, 0.25]);
    assert!(!r.views[1].usable && r.views[1].visible_points == 0);
    // Under a control: the reports rise to the last view, and a cancelled control scores nothing.
    let seen = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let sink = seen.clone();
    let ctl = Control::with_progress(move |_, f, label| sink.lock().unwrap().push((f, label.to_string())));
    let again = state.next_best_views_with(&ctl).expect("scores");
    let key = |r: &posegrasp_core::nbv::NbvReport| -> Vec<([f64; 3], f64)> {
        r.views.iter().map(|v| (v.position, v.expected_success)).collect()
    };
    assert_eq!(key(&again), key(&r), "the same scores under a control");
    let seen = seen.lock().unwrap().clone();
    assert!(seen.windows(2).all(|w| w[0].0 <= w[1].0), "{seen:?}");
    assert_eq!(seen.last().map(|s| s.1.as_str()), Some("view 2 of 2"), "{seen:?}");
    let cancelled = Control::default();
    cancelled.cancel();
    let e = state.next_best_views_with(&cancelled).expect_err("cancelled");
    assert!(e.is_cancelled(), "{e}");
}

#[test]
fn the_views_policy_looks_again_until_the_verdict_is_confident() {
    // Seeds whose first verdict is observe_again.
    let mut tried = 0;
    for seed in 0..20 {
        let scene = box_front(seed);
        let first = ready(&scene);
        if first.analysis.as_ref().unwrap().verdict.decision != posegrasp_core::analysis::Decision::ObserveAgain {
            continue;
        }
        let mut state = RunState::new(scene.clone());
        let rounds = state.observe_until_confident(2, &Control::default()).expect("runs");
        assert!(!rounds.is_empty() && rounds.len() <= 2);
        assert_eq!(state.scene.file.views.len(), rounds.iter().filter(|r| r.taken.is_some()).count());
        assert_eq!(state.cloud.as_ref().unwrap().sets.len(), 1 + state.scene.file.views.len());
        assert!(state.has(Stage::Grasp) && state.has(Stage::Icp), "every stage re-run");
        let last = state.analysis.as_ref().unwrap().verdict.decision;
        if rounds.len() < 2 {
            assert_ne!(last, posegrasp_core::analysis::Decision::ObserveAgain, "stopped early only when confident");
        }
        tried += 1;
        if tried == 2 {
            break;
        }
    }
    assert!(tried > 0, "no seed asked to observe again");
}

#[test]
fn the_scores_and_an_added_view_do_not_depend_on_the_thread_count() {
    let scene = box_front(4);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut state = ready(&scene);
            let r = state.next_best_views().unwrap();
            let v = &r.views[0];
            let spec = ViewSpec { position: Some(v.position), look_at: Some(v.look_at), ..Default::default() };
            state.add_view(spec, &Control::default()).unwrap();
            let est = state.estimate.clone().unwrap();
            (
                serde_json::to_string(&r.views).unwrap(),
                est.particles.iter().map(|p| p.weight.to_bits()).collect::<Vec<_>>(),
            )
        })
    };
    assert_eq!(run(1), run(2));
}
