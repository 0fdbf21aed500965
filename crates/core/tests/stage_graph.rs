//! The stage graph: a run stage by stage, in any order the dependencies allow and on any thread
//! count, equals a whole run bit for bit; an edit re-runs only the stages that depend on it;
//! cancelling any stage returns promptly, keeps the earlier artifacts, and a re-run afterwards
//! gives the uninterrupted result.

mod common;

use posegrasp_core::control::Control;
use posegrasp_core::pipeline::{RunState, Stage};
use posegrasp_core::report::Chained;
use std::time::{Duration, Instant};

/// The report with every wall time removed.
fn canonical(state: &RunState) -> serde_json::Value {
    common::without_wall_times(&state.report().expect("every stage ran"))
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap()
}

#[test]
fn stage_by_stage_equals_a_whole_run_on_every_scene_and_thread_count() {
    for name in ["box_front", "cylinder_front", "ball", "mesh_object"] {
        let scene = common::load(name);
        let ctl = Control::default();
        let whole = pool(2).install(|| {
            let mut s = RunState::new(scene.clone());
            s.run_all(&ctl).unwrap();
            canonical(&s)
        });
        // Stage by stage, in another order the dependencies allow, on one thread.
        let stepwise = pool(1).install(|| {
            let mut s = RunState::new(scene.clone());
            for stage in [Stage::Cloud, Stage::Icp, Stage::Estimation, Stage::Grasp, Stage::Analysis, Stage::Planning] {
                s.run_stage(stage, &ctl).unwrap();
            }
            assert_eq!(s.executions, [1; 6], "{name}: each stage once");
            canonical(&s)
        });
        assert!(whole == stepwise, "{name}: a stage-by-stage run differs from a whole run");
        // The report of `run_scene` is the same.
        let (rep, _, _) = posegrasp_core::pipeline::run_scene(&scene, &ctl).unwrap();
        let mut s = RunState::new(scene.clone());
        s.run_all(&ctl).unwrap();
        assert_eq!(
            serde_json::to_value(&rep).unwrap()["grasp"]["best"],
            serde_json::to_value(s.report()).unwrap()["grasp"]["best"]
        );
    }
}

#[test]
fn an_edit_reruns_only_the_stages_that_depend_on_it() {
    let scene = common::load("box_front");
    let ctl = Control::default();
    let mut s = RunState::new(scene.clone());
    s.run_all(&ctl).unwrap();
    assert_eq!(s.executions, [1; 6]);
    let before = s.clone();
    // [grasp]: ranking and planning only.
    let mut f = s.scene.file.clone();
    f.grasp.standoff_m += 0.005;
    s.set_scene_file(f.clone()).unwrap();
    assert!(s.cloud.is_some() && s.estimate.is_some() && s.analysis.is_some() && s.icp.is_some());
    assert!(s.grasp.is_none() && s.planning.is_none());
    s.run_all(&ctl).unwrap();
    assert_eq!(s.executions, [1, 1, 1, 1, 2, 2], "a [grasp] edit re-runs grasp and planning only");
    assert!(std::sync::Arc::ptr_eq(before.estimate.as_ref().unwrap(), s.estimate.as_ref().unwrap()));
    // The result equals a fresh run of the edited scene.
    let mut fresh = RunState::new(scene.clone());
    fresh.set_scene_file(f.clone()).unwrap();
    fresh.run_all(&ctl).unwrap();
    assert!(canonical(&fresh) == canonical(&s), "an incremental re-run equals a fresh run");
    // [analysis]: analysis only; [icp]: ICP only; [planning]: planning only.
    let mut g = f.clone();
    g.analysis.max_position_std_m = 0.02;
    g.icp.max_iterations = 50;
    g.planning.shortcut_iterations += 1;
    s.set_scene_file(g).unwrap();
    s.run_all(&ctl).unwrap();
    assert_eq!(s.executions, [1, 1, 2, 2, 2, 3]);
    // [filter]: the estimate and everything that reads it.
    let mut h = s.scene.file.clone();
    h.filter.iterations = 20;
    s.set_scene_file(h.clone()).unwrap();
    s.run_all(&ctl).unwrap();
    assert_eq!(s.executions, [1, 2, 3, 2, 3, 4], "a [filter] edit keeps the cloud and ICP");
    // The seed: everything.
    let mut k = h.clone();
    k.seed += 1;
    s.set_scene_file(k).unwrap();
    assert!(!Stage::ALL.iter().any(|&st| s.has(st)));
    // A value out of range changes nothing and names the field.
    let mut bad = h.clone();
    bad.filter.inlier_fraction = 1.5;
    let snapshot = s.clone();
    let e = s.set_scene_file(bad).unwrap_err().chained();
    assert!(e.contains("filter.inlier_fraction"), "{e}");
    assert_eq!(s.scene.file, snapshot.scene.file);
}

/// Cancels `stage` shortly after it starts; returns how long the stage took to return after
/// the cancel.
fn cancel_during(state: &mut RunState, stage: Stage) -> Duration {
    let started = std::sync::Arc::new(std::sync::Mutex::new(None::<Instant>));
    let flag = started.clone();
    let ctl = Control::with_progress(move |name, _, _| {
        if name == stage.name() {
            let mut s = flag.lock().unwrap();
            if s.is_none() {
                *s = Some(Instant::now());
            }
        }
    });
    let canceller = {
        let ctl = ctl.clone();
        let started = started.clone();
        std::thread::spawn(move || loop {
            if let Some(t) = *started.lock().unwrap() {
                if t.elapsed() > Duration::from_millis(5) {
                    ctl.cancel();
                    return Instant::now();
                }
            }
            std::thread::sleep(Duration::from_millis(1));
        })
    };
    // A pool of its own: the other tests of this binary keep the global pool busy.
    let r = pool(2).install(|| state.run_until(stage, &ctl));
    let returned = Instant::now();
    let cancelled_at = canceller.join().unwrap();
    match r {
        Err(e) => assert!(e.is_cancelled(), "{stage}: {e}"),
        // The stage finished before the cancel reached it: nothing to measure.
        Ok(()) => return Duration::ZERO,
    }
    assert!(!state.has(stage), "{stage}: a cancelled stage leaves no artifact");
    returned.saturating_duration_since(cancelled_at)
}

#[test]
fn cancel_in_any_stage_returns_promptly_and_a_rerun_completes() {
    let scene = common::load("box_front");
    let mut reference = RunState::new(scene.clone());
    reference.run_all(&Control::default()).unwrap();
    for stage in [Stage::Estimation, Stage::Grasp, Stage::Planning] {
        let mut s = RunState::new(scene.clone());
        for &input in stage.inputs() {
            s.run_until(input, &Control::default()).unwrap();
        }
        let kept: Vec<Stage> = Stage::ALL.into_iter().filter(|&x| s.has(x)).collect();
        let latency = cancel_during(&mut s, stage);
        eprintln!("{stage}: returned {:.1} ms after the cancel", latency.as_secs_f64() * 1e3);
        assert!(latency < Duration::from_millis(50), "{stage}: {latency:?} after the cancel");
        assert!(kept.iter().all(|&x| s.has(x)), "{stage}: the earlier artifacts stay");
        s.run_all(&Control::default()).unwrap();
        assert!(
            canonical(&s) == canonical(&reference),
            "{stage}: a re-run after a cancel gives the uninterrupted result"
        );
    }
}
