//! The workbench driven headlessly: a parameter edited as the panel does re-runs from its stage
//! and gives what `posegrasp run` gives; an invalid value is shown and starts nothing; Cancel
//! during planning keeps the estimate and the ranking and a re-run completes; the saved scene
//! reproduces the run bit for bit; a bad file names itself and changes nothing; the whole window
//! renders offscreen (GL pinned) and selecting a grasp changes its pixels; the recent files are
//! kept between windows.

#[path = "../crates/core/tests/common/mod.rs"]
mod common;

use posegrasp::app::headless::{headless_gpu, Offscreen};
use posegrasp::app::{save_scene, Tab, Workbench};
use posegrasp::pipeline::Stage;
use serde_json::json;
use std::time::Duration;

const LONG: Duration = Duration::from_secs(600);

fn canonical<T: serde::Serialize>(r: &T) -> serde_json::Value {
    common::without_wall_times(r)
}

#[test]
fn a_filter_edit_reruns_from_the_filter_and_equals_posegrasp_run() {
    let scene = common::load("box_front");
    let mut wb = Workbench::new(scene.clone(), None, || {});
    wb.start();
    assert!(wb.wait_idle(LONG) && wb.last_error.is_none(), "{:?}", wb.last_error);
    assert_eq!(wb.state.executions, [1; 6]);
    wb.set_param("filter.iterations", json!(20)).unwrap();
    // The cloud and ICP are kept; the rest re-runs (auto-run starts it after the debounce).
    assert!(wb.state.has(Stage::Cloud) && wb.state.has(Stage::Icp) && !wb.state.has(Stage::Estimation));
    wb.start();
    assert!(wb.wait_idle(LONG) && wb.last_error.is_none(), "{:?}", wb.last_error);
    assert_eq!(wb.state.executions, [1, 2, 2, 1, 2, 2]);
    let ui = wb.state.report().expect("complete");
    let mut edited = scene.clone();
    edited.file.filter.iterations = 20;
    let (cli, _, _) = posegrasp::pipeline::run_scene(&edited, &Default::default()).unwrap();
    assert_eq!(canonical(&ui.estimation), canonical(&cli.estimation), "the estimate and verdict");
    assert_eq!(canonical(&ui.grasp), canonical(&cli.grasp), "the ranking");
    // Saved as a scene file, the edited parameters reproduce the run bit for bit.
    let dir = common::temp_dir("workbench_save");
    let path = dir.join("edited.toml");
    save_scene(&wb.state.scene, &path).unwrap();
    let reloaded = posegrasp::scene::Scene::load(&path).unwrap();
    let (again, _, _) = posegrasp::pipeline::run_scene(&reloaded, &Default::default()).unwrap();
    let (mut a, mut b) = (canonical(&again), canonical(&ui));
    for v in [&mut a, &mut b] {
        v.as_object_mut().unwrap().retain(|k, _| k != "scene_file" && k != "scene");
    }
    assert!(a == b, "the saved scene reproduces the run");
}

#[test]
fn an_invalid_value_is_shown_and_starts_nothing() {
    let mut wb = Workbench::new(common::load("ball"), None, || {});
    let before = wb.state.scene.file.clone();
    let e = wb.set_param("filter.inlier_fraction", json!(1.5)).unwrap_err();
    assert!(e.contains("filter.inlier_fraction") && e.contains("(0, 1]"), "{e}");
    assert_eq!(wb.edit_error.as_ref().unwrap().field, "filter.inlier_fraction");
    wb.start();
    assert!(!wb.is_running(), "nothing runs with an invalid value");
    assert_eq!(wb.state.scene.file, before);
    assert!(wb.set_param("filter.no_such_field", json!(1)).is_err());
    // Fixing it clears the error.
    wb.set_param("filter.inlier_fraction", json!(0.8)).unwrap();
    assert!(wb.edit_error.is_none());
}

#[test]
fn cancel_during_planning_keeps_the_estimate_and_ranking_and_a_rerun_completes() {
    let mut wb = Workbench::new(common::load("box_front"), None, || {});
    wb.start();
    let t = std::time::Instant::now();
    while !wb.state.has(Stage::Grasp) && t.elapsed() < LONG {
        wb.poll();
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(wb.state.has(Stage::Grasp));
    if wb.is_running() {
        wb.cancel();
        std::thread::sleep(Duration::from_millis(100));
        wb.poll();
    }
    assert!(wb.state.has(Stage::Estimation) && wb.state.has(Stage::Analysis) && wb.state.has(Stage::Grasp));
    wb.start();
    assert!(wb.wait_idle(LONG) && wb.last_error.is_none(), "{:?}", wb.last_error);
    assert!(wb.state.has(Stage::Planning));
    let (cli, _, _) = posegrasp::pipeline::run_scene(&wb.state.scene, &Default::default()).unwrap();
    assert_eq!(canonical(&wb.state.report().unwrap().planning), canonical(&cli.planning));
}

#[test]
fn a_bad_file_names_itself_and_changes_nothing() {
    let mut wb = Workbench::new(common::load("ball"), None, || {});
    let dir = common::temp_dir("workbench_bad");
    let bad = dir.join("broken.ply");
    std::fs::write(&bad, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n").unwrap();
    let before = wb.state.scene.file.clone();
    let e = wb.open(&bad).unwrap_err();
    assert!(e.contains("broken.ply"), "{e}");
    let odd = dir.join("notes.docx");
    std::fs::write(&odd, "x").unwrap();
    assert!(wb.open(&odd).unwrap_err().contains("notes.docx"));
    assert_eq!(wb.state.scene.file, before);
}

#[test]
fn the_recent_files_outlive_the_window_and_the_path_field_says_what_it_cannot_open() {
    let dir = common::temp_dir("workbench_recent");
    let list = dir.join("state/posegrasp/recent.txt");
    let cloud = dir.join("c.xyz");
    std::fs::write(&cloud, "0.3 0 0\n0.3 0.01 0\n0.3 0 0.01\n0.31 0.01 0.01\n").unwrap();
    let ball = common::scene_path("ball");
    let mut wb = Workbench::new(common::load("box_front"), None, || {});
    wb.keep_recent_in(list.clone());
    wb.open(&ball).unwrap();
    wb.open(&cloud).unwrap();
    let canon = |p: &std::path::Path| std::fs::canonicalize(p).unwrap();
    let box_front = canon(&common::scene_path("box_front"));
    assert_eq!(wb.recent, vec![canon(&cloud), canon(&ball), box_front.clone()]);
    assert_eq!(posegrasp::app::load_recent(&list), wb.recent, "the list is saved as it changes");
    // The next window lists them after its own scene; a file gone since is left out.
    std::fs::remove_file(&cloud).unwrap();
    let mut next = Workbench::new(common::load("cylinder_front"), None, || {});
    next.keep_recent_in(list.clone());
    let cylinder = canon(&common::scene_path("cylinder_front"));
    assert_eq!(next.recent, vec![cylinder, canon(&ball), box_front]);
    // A list that cannot be written is said, not fatal.
    let blocked = dir.join("blocked");
    std::fs::write(&blocked, "a file where the folder should be").unwrap();
    let mut third = Workbench::new(common::load("ball"), None, || {});
    third.keep_recent_in(blocked.join("recent.txt"));
    assert!(third.message.as_deref().is_some_and(|m| m.contains("recent files not saved")), "{:?}", third.message);
    // What the path field says as a path is typed.
    use posegrasp::app::openable;
    assert_eq!(openable(&dir.join("nothing.toml")).unwrap_err(), "no such file");
    let odd = dir.join("notes.docx");
    std::fs::write(&odd, "x").unwrap();
    let e = openable(&odd).unwrap_err();
    assert!(e.contains("cannot open a .docx file") && e.contains("scenes .toml"), "{e}");
    assert!(openable(&ball).is_ok());
    assert!(openable(&dir).is_err(), "a folder is not a file");
}

/// Compares with `tests/snapshots/<name>.png` as the render tests do (per-pixel tolerance 24,
/// at most 0.5 % of the pixels beyond it), writing the reference when it is missing.
fn snapshot(name: &str, img: &image::RgbaImage) {
    let refs = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots");
    let path = refs.join(format!("{name}.png"));
    if std::env::var("POSEGRASP_UPDATE_SNAPSHOTS").is_ok_and(|v| v == "1")
        || !path.exists() && std::env::var("CI").is_err()
    {
        img.save(&path).unwrap();
        return;
    }
    let reference = image::open(&path).unwrap().to_rgba8();
    assert_eq!(reference.dimensions(), img.dimensions(), "{name}: size");
    let bad = img.pixels().zip(reference.pixels()).filter(|(p, q)| (0..3).any(|k| p[k].abs_diff(q[k]) > 24)).count();
    let allowed = (img.width() * img.height()) as usize / 200;
    if bad > allowed {
        let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
        img.save(out.join(format!("{name}.new.png"))).unwrap();
        panic!("{name}: {bad} pixels differ (allowed {allowed}); see {}/{name}.new.png", out.display());
    }
}

#[test]
fn the_window_renders_offscreen_and_a_selected_grasp_changes_its_pixels() {
    let gpu = match headless_gpu(Some(posegrasp::render::Backend::Gl)) {
        Ok(g) => g,
        Err(e) => panic!("a GL adapter is needed (Mesa's llvmpipe): {e}"),
    };
    let off = Offscreen::new(gpu.clone(), 1280, 800);
    let mut wb = Workbench::new(common::load("box_front"), Some(gpu), || {});
    wb.start();
    assert!(wb.wait_idle(LONG));
    wb.tab = Tab::Scene3d;
    off.frame(&mut wb, vec![]).unwrap();
    let plain = off.frame(&mut wb, vec![]).unwrap();
    snapshot("workbench_box_front_3d", &plain);
    let g = wb.state.grasp.clone().unwrap();
    // The worst kept candidate, drawn as the selected (opaque) one.
    let worst = (0..g.candidates.len())
        .filter(|&i| g.candidates[i].status == "ok")
        .min_by(|&a, &b| g.candidates[a].score.total_cmp(&g.candidates[b].score));
    wb.selected_grasp = worst;
    // The selection is the solid grasp even though planning reached for another one.
    let planned = wb.state.planning.as_deref().and_then(|p| p.as_ref()).and_then(|p| p.grasp_candidate);
    assert!(planned.is_some() && planned != worst, "box_front plans for its best grasp, not the worst");
    let run = posegrasp::render::views::RunView {
        grasp: wb.state.grasp.as_deref(),
        planning: wb.state.planning.as_deref().and_then(|p| p.as_ref()),
        selected_grasp: worst,
        ..Default::default()
    };
    let (solid, ghosts) = posegrasp::render::views::drawn_grasps(&run, &wb.layers);
    assert_eq!(solid, worst);
    assert!(!ghosts.contains(&worst.unwrap()) && ghosts.contains(&planned.unwrap()), "{ghosts:?}");
    let selected = off.frame(&mut wb, vec![]).unwrap();
    let changed = plain.pixels().zip(selected.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 200, "selecting a grasp changed only {changed} pixels");
    wb.selected_grasp = None;
    // Each point's noise ellipsoid: the layer draws one per measured point where they are
    // (seen from the stereo cameras, the long axes point at the eye: the close-up from the side).
    let (orbit, layers) = (wb.orbit, wb.layers);
    wb.orbit = posegrasp::app::Orbit::from_direction(&wb.state.scene, nalgebra::Vector3::new(0.0, -1.0, 0.15), 0.25);
    wb.layers = posegrasp::app::Layers {
        true_pose: false,
        ..posegrasp::app::Layers::of_view(posegrasp::render::views::View::Particles, Default::default())
    };
    off.frame(&mut wb, vec![]).unwrap();
    let before = off.frame(&mut wb, vec![]).unwrap();
    wb.layers.noise_ellipsoids = true;
    off.frame(&mut wb, vec![]).unwrap();
    let ellipsoids = off.frame(&mut wb, vec![]).unwrap();
    let changed = before.pixels().zip(ellipsoids.pixels()).filter(|(a, b)| a != b).count();
    ellipsoids.save(std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("workbench_noise_ellipsoids.png")).unwrap();
    assert!(changed > 500, "the noise ellipsoids changed only {changed} pixels");
    (wb.orbit, wb.layers) = (orbit, layers);
    wb.tab = Tab::Stereo;
    off.frame(&mut wb, vec![]).unwrap();
    let stereo = off.frame(&mut wb, vec![]).unwrap();
    snapshot("workbench_box_front_stereo", &stereo);
}

#[test]
fn the_panel_knows_each_fields_doc_variants_and_validated_range() {
    // Probed from the scene format itself: serde's variants, validate()'s ranges, the doc comments.
    let scene = common::load("box_front");
    let draft = serde_json::to_value(&scene.file).unwrap();
    let meta = posegrasp::app::probe_fields(&draft);
    assert_eq!(
        meta.choices.get("sensor.source").map(Vec::as_slice),
        Some(&["simulated".to_string(), "images".to_string()][..])
    );
    let r = |f: &str| meta.ranges.get(f).map(|r| (r.0, r.1));
    let (lo, hi) = r("filter.inlier_fraction").expect("inlier_fraction has a range");
    assert!(lo >= 0.0 && hi <= 1.0 && hi > lo, "{lo} {hi}");
    // Each probed range is the one validate() enforces: its ends pass, beyond them fails.
    for (field, (lo, hi, allowed)) in &meta.ranges {
        for (x, ok) in [(*hi, true), (hi + (hi.abs() + 1.0), false), (lo - (lo.abs() + 1.0), false)] {
            let mut v = draft.clone();
            let mut at = &mut v;
            let (path, index) = match field.split_once('[') {
                Some((p, i)) => (p, Some(i.trim_end_matches(']').parse::<usize>().unwrap())),
                None => (field.as_str(), None),
            };
            for k in path.split('.') {
                at = at.get_mut(k).unwrap();
            }
            if let Some(i) = index {
                at = at.get_mut(i).unwrap();
            }
            let integer = at.is_u64() || at.is_i64();
            *at = if integer { json!(x.max(0.0).round() as u64) } else { json!(x) };
            if integer && x < 0.0 {
                continue;
            }
            let file: posegrasp::scene::SceneFile = match serde_json::from_value(v) {
                Ok(f) => f,
                Err(e) => {
                    assert!(!ok, "{field} = {x}: {e}");
                    continue;
                }
            };
            match posegrasp::scene::validate_stage_parameters(&file) {
                Ok(()) => assert!(ok, "{field} = {x} passed (allowed {allowed})"),
                // At an end of its own range a field may still break a constraint that couples it
                // to another (the depth range's near end must stay below its far end).
                Err(e) => assert!(!ok || !field.starts_with(&e.field), "{field} = {x}: {e:?} (allowed {allowed})"),
            }
        }
    }
    assert!(meta.ranges.len() >= 30, "only {} ranges probed", meta.ranges.len());
    let doc = posegrasp::app::params_ui::field_doc("sensor.points").unwrap();
    assert!(doc.contains("matched points"), "{doc}");
    assert!(posegrasp::app::params_ui::field_doc("filter.noise_sigma_m[1]").is_some());
}

#[test]
fn the_grasp_table_sorts_by_each_column() {
    let scene = common::load("box_front");
    let (rep, _, _) = posegrasp::pipeline::run_scene(&scene, &Default::default()).unwrap();
    let g = &rep.grasp;
    let n = g.candidates.len();
    for column in 0..6 {
        for descending in [false, true] {
            let order = posegrasp::app::grasp_order(g, (column, descending));
            let mut seen = order.clone();
            seen.sort();
            assert_eq!(seen, (0..n).collect::<Vec<_>>(), "a permutation");
            for w in order.windows(2) {
                let (a, b) = (&g.candidates[w[0]], &g.candidates[w[1]]);
                let ord = match column {
                    2 => a.candidate.roll.cmp(&b.candidate.roll),
                    3 => a.candidate.offset.cmp(&b.candidate.offset),
                    4 => a.score.total_cmp(&b.score),
                    5 => a.status.cmp(&b.status),
                    1 => a.candidate.approach.partial_cmp(&b.candidate.approach).unwrap(),
                    _ => w[0].cmp(&w[1]),
                };
                let ord = if descending { ord.reverse() } else { ord };
                assert!(ord != std::cmp::Ordering::Greater, "column {column}: {} before {}", w[0], w[1]);
            }
        }
    }
    // The default, score descending, puts a grasp of the best's score first.
    let first = posegrasp::app::grasp_order(g, (4, true))[0];
    assert_eq!(g.candidates[first].score, g.candidates[g.best.unwrap()].score);
}

#[test]
fn a_click_in_the_3d_view_picks_the_grasp_or_particle_under_it() {
    use posegrasp::app::Picked;
    let scene = common::load("box_front");
    let mut wb = Workbench::new(scene, None, || {});
    wb.start();
    assert!(wb.wait_idle(LONG) && wb.last_error.is_none(), "{:?}", wb.last_error);
    let (w, h) = (800, 600);
    let cam = wb.orbit.camera(w, h);
    let g = wb.state.grasp.clone().unwrap();
    let best = g.best.unwrap();
    let at = cam.project(&g.candidates[best].candidate.pose.translation.vector).unwrap();
    match wb.pick([at.x, at.y], w, h) {
        // Another grasp with the same palm position (another roll) is as good a hit.
        Some(Picked::Grasp(k)) => {
            let q = cam.project(&g.candidates[k].candidate.pose.translation.vector).unwrap();
            assert!((q - at).norm() < 1e-6, "picked #{k} at {q:?}, clicked {at:?}");
        }
        other => panic!("clicked the best grasp's palm, got {other:?}"),
    }
    wb.click_3d([at.x + 3.0, at.y - 2.0], w, h);
    assert!(wb.selected_grasp.is_some());
    // With the grasps hidden, the most likely particle under the click.
    wb.layers.grasps = None;
    let est = wb.state.estimate.clone().unwrap();
    let p = cam.project(&est.particles[est.most_likely].pose.translation.vector).unwrap();
    match wb.pick([p.x, p.y], w, h) {
        Some(Picked::Particle(k)) => {
            let q = cam.project(&est.particles[k].pose.translation.vector).unwrap();
            assert!((q - p).norm() < 1e-6, "picked particle {k} at {q:?}, clicked {p:?}");
        }
        other => panic!("clicked the most likely particle, got {other:?}"),
    }
    wb.click_3d([p.x, p.y], w, h);
    let text = wb.picked_particle_text().unwrap();
    assert!(text.contains("particle #") && text.contains("weight") && text.contains("cluster"), "{text}");
    // Far from everything: nothing, and the particle read-out goes.
    assert_eq!(wb.pick([1.0, 1.0], w, h), None);
    wb.click_3d([1.0, 1.0], w, h);
    assert!(wb.picked_particle.is_none());
}

#[test]
fn a_new_run_shows_its_own_first_stage_before_the_workers_first_report() {
    use posegrasp::app::worker::{Task, Update, Worker};
    let worker = Worker::start(|| {});
    let mut state = posegrasp::pipeline::RunState::new(common::load("box_front"));
    let control = worker.control(|| {});
    worker.submit(state.clone(), 1, &control, Task::Stages);
    // The whole run: its last report is the planning's.
    loop {
        match worker.updates.recv_timeout(LONG).expect("the run reports") {
            Update::Stage { state: s, .. } => state = *s,
            Update::Done { .. } => break,
            Update::Failed { stage, message, .. } => panic!("{stage}: {message}"),
            Update::Cancelled { stage, .. } => panic!("{stage}: cancelled"),
            Update::Views { .. } | Update::ViewsStopped { .. } => panic!("no views were asked for"),
        }
    }
    assert_eq!(worker.progress.lock().unwrap().stage, "planning");
    state.invalidate(Stage::Estimation);
    worker.submit(state, 2, &control, Task::Stages);
    // At once (the filter takes tens of milliseconds): the new run's stage, not the last one's.
    assert_eq!(worker.progress.lock().unwrap().stage, "estimation");
}

#[test]
fn while_a_run_re_estimates_the_stereo_view_keeps_its_last_pictures() {
    let gpu = headless_gpu(Some(posegrasp::render::Backend::Gl)).expect("a GL adapter (Mesa's llvmpipe)");
    let off = Offscreen::new(gpu.clone(), 960, 600);
    let mut wb = Workbench::new(common::load("box_front"), Some(gpu), || {});
    wb.start();
    assert!(wb.wait_idle(LONG));
    wb.tab = Tab::Stereo;
    off.frame(&mut wb, vec![]).unwrap();
    assert!(!wb.views_pending(), "the stereo pictures of the finished run arrived");
    // A slow re-estimation: frames drawn before its estimate — while the auto-run waits out its
    // debounce, and while the filter runs — ask the painter for nothing.
    wb.set_param("filter.iterations", json!(400)).unwrap();
    assert!(wb.auto_run && wb.dirty_since.is_some() && !wb.is_running());
    off.frame_timed(&mut wb, vec![], false).unwrap();
    assert!(!wb.views_pending(), "asked for stereo pictures without particles before the run");
    wb.start();
    let (mut before, t) = (0, std::time::Instant::now());
    while wb.state.estimate.is_none() && t.elapsed() < LONG {
        off.frame_timed(&mut wb, vec![], false).unwrap();
        if wb.state.estimate.is_none() {
            before += 1;
            assert!(!wb.views_pending(), "asked for stereo pictures without particles");
        }
    }
    assert!(before > 0 && wb.state.estimate.is_some(), "{before} frames before the estimate");
    // With the estimate, the pictures are asked for (and arrive).
    off.frame_timed(&mut wb, vec![], false).unwrap();
    assert!(wb.views_pending(), "the new estimate's pictures are asked for");
    wb.cancel();
    assert!(wb.wait_views(LONG));
}

/// "Score candidate views" then "take this view": the view joins the scene and the cloud, the
/// estimate is refined (not re-run from the cloud) and the later stages re-run.
#[test]
fn taking_a_scored_view_adds_it_and_reruns_after_the_estimate() {
    let mut sc = common::load("box_front");
    sc.file.planning.enabled = false;
    let mut wb = Workbench::new(sc, None, || {});
    wb.start();
    assert!(wb.wait_idle(LONG) && wb.last_error.is_none(), "{:?}", wb.last_error);
    assert!(wb.take_view(0).is_err(), "nothing scored yet");
    // Scoring runs on the worker: a cancel leaves nothing scored, and the window is not held.
    wb.score_views().expect("starts");
    assert!(wb.is_running() && wb.score_views().is_err(), "one job at a time");
    wb.cancel();
    assert!(wb.wait_idle(LONG));
    assert!(wb.nbv_report().is_none(), "a cancelled scoring leaves no scores");
    wb.score_views().expect("starts");
    assert!(wb.wait_idle(LONG) && wb.last_error.is_none(), "{:?}", wb.last_error);
    let r = wb.nbv_report().expect("scored").clone();
    assert!(r.views[0].usable);
    let clouds = wb.state.executions[0];
    // The view is measured on the worker; a cancel before its estimate arrives keeps the state
    // as it was, the scores included.
    wb.take_view(0).expect("a usable view");
    assert!(wb.is_running() && wb.nbv_report().is_none(), "measured on the worker");
    wb.cancel();
    assert!(wb.wait_idle(LONG));
    assert_eq!(wb.state.cloud.as_ref().unwrap().sets.len(), 1);
    assert!(wb.state.scene.file.views.is_empty() && wb.nbv_report().is_some());
    wb.take_view(0).expect("a usable view");
    assert!(wb.nbv_report().is_none(), "the scores were for the distribution before the view");
    assert!(wb.wait_idle(LONG) && wb.last_error.is_none(), "{:?}", wb.last_error);
    assert_eq!(wb.state.executions[0], clouds, "the cloud is not acquired again");
    assert_eq!(wb.state.cloud.as_ref().unwrap().sets.len(), 2);
    assert_eq!(wb.state.scene.file.views[0].position, Some(r.views[0].position));
    assert!(wb.state.has(Stage::Grasp));
}
