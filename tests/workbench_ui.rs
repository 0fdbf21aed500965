//! The workbench driven through its widgets, found by their labels as a user sees them
//! (egui_kittest on the accessibility tree): a parameter typed into the panel, "Run from", Cancel,
//! a layer toggle and a grasp row. The window's pictures are tested in `workbench.rs`.

#[path = "../crates/core/tests/common/mod.rs"]
mod common;

use eframe::egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use posegrasp::app::Workbench;
use posegrasp::pipeline::Stage;
use std::time::{Duration, Instant};

fn harness(wb: Workbench) -> Harness<'static, Workbench> {
    Harness::builder()
        .with_size(eframe::egui::vec2(1600.0, 1000.0))
        .build_ui_state(|ui, wb: &mut Workbench| wb.ui(ui), wb)
}

/// Types `text` into the field labelled `label` (focusing it selects what it held) and presses
/// Enter, as a user edits a value.
fn enter_value(h: &mut Harness<'_, Workbench>, label: &str, text: &str) {
    h.get_by_label(label).focus();
    h.run_steps(1);
    h.get_by_label(label).type_text(text);
    h.run_steps(1);
    h.key_press(eframe::egui::Key::Enter);
    h.run_steps(2);
}

/// Frames, in real time, until `done` holds (the worker runs meanwhile).
fn step_until(h: &mut Harness<'_, Workbench>, what: &str, done: impl Fn(&Workbench) -> bool) {
    let end = Instant::now() + Duration::from_secs(600);
    while !done(h.state()) {
        assert!(Instant::now() < end, "timed out waiting for {what}");
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    h.step();
}

fn idle(wb: &Workbench) -> bool {
    !wb.is_running() && wb.dirty_since.is_none()
}

#[test]
fn iterations_typed_into_the_filter_section_rerun_it_and_equal_posegrasp_run() {
    let scene = common::load("box_front");
    let mut h = harness(Workbench::new(scene.clone(), None, || {}));
    h.state_mut().auto_run = false;
    h.get_by_label("▶ Run").click();
    step_until(&mut h, "the first run", |wb| !wb.is_running() && wb.state.has(Stage::Planning));
    assert_eq!(h.state().state.executions, [1; 6]);
    h.get_by_label("Filter (Scaling Series)").click();
    h.run_steps(2);
    enter_value(&mut h, "iterations, N", "20");
    assert_eq!(h.state().state.scene.file.filter.iterations, 20, "the typed value is the scene's");
    h.get_by_label("Run from estimation").click();
    step_until(&mut h, "the re-run", |wb| idle(wb) && wb.state.has(Stage::Planning));
    assert_eq!(h.state().state.executions, [1, 2, 2, 1, 2, 2], "the cloud and ICP are kept");
    let ui = h.state().state.report().expect("complete");
    let mut edited = scene;
    edited.file.filter.iterations = 20;
    let (cli, _, _) = posegrasp::pipeline::run_scene(&edited, &Default::default()).unwrap();
    let canonical = |v: &dyn erased::Ser| v.json();
    assert_eq!(canonical(&ui.estimation), canonical(&cli.estimation), "the estimate and verdict");
    assert_eq!(canonical(&ui.grasp), canonical(&cli.grasp), "the ranking");
}

#[test]
fn cancel_clicked_during_planning_keeps_the_results_and_run_completes_afterwards() {
    let mut h = harness(Workbench::new(common::load("box_front"), None, || {}));
    h.get_by_label("▶ Run").click();
    step_until(&mut h, "planning to start", |wb| wb.is_running() && wb.state.has(Stage::Grasp));
    let t = Instant::now();
    h.get_by_label("■ Cancel").click();
    step_until(&mut h, "the cancel", |wb| !wb.is_running());
    assert!(t.elapsed() < Duration::from_secs(2), "cancelled in {:?}", t.elapsed());
    let wb = h.state();
    assert!(wb.state.estimate.is_some() && wb.state.grasp.is_some() && !wb.state.has(Stage::Planning));
    assert!(wb.message.as_deref().is_some_and(|m| m.contains("planning: cancelled")), "{:?}", wb.message);
    assert!(h.query_by_label("■ Cancel").is_none(), "no Cancel button when nothing runs");
    h.get_by_label("▶ Run").click();
    step_until(&mut h, "the re-run", |wb| !wb.is_running() && wb.state.has(Stage::Planning));
    assert!(h.state().last_error.is_none(), "{:?}", h.state().last_error);
    let stale = h.state().message.as_deref().is_some_and(|m| m.contains("cancelled"));
    assert!(!stale, "the cancel notice outlives the run that completed: {:?}", h.state().message);
}

#[test]
fn the_toolbar_switches_layers_and_a_click_on_a_grasp_row_selects_it() {
    let mut h = harness(Workbench::new(common::load("box_front"), None, || {}));
    h.get_by_label("▶ Run").click();
    step_until(&mut h, "the run", |wb| !wb.is_running() && wb.state.has(Stage::Planning));
    assert!(h.state().layers.cloud);
    h.get_by_role_and_label(Role::CheckBox, "cloud").click();
    h.run_steps(1);
    assert!(!h.state().layers.cloud, "the cloud checkbox switches the cloud layer off");
    h.get_by_role_and_label(Role::CheckBox, "paths").click();
    h.run_steps(1);
    assert!(!h.state().layers.trrt && !h.state().layers.rrt_connect, "the paths checkbox switches both paths");
    // The best grasp is the table's first row (sorted by score).
    let best = h.state().state.grasp.as_ref().and_then(|g| g.best).expect("a best grasp");
    h.get_by_role_and_label(Role::Button, &best.to_string()).click();
    h.run_steps(1);
    assert_eq!(h.state().selected_grasp, Some(best));
    assert!(h.query_by_label_contains("selected: succeeds on").is_some(), "its outcomes are shown");
}

#[test]
fn a_path_typed_into_the_field_says_what_is_wrong_and_enter_opens_it() {
    let mut h = harness(Workbench::new(common::load("box_front"), None, || {}));
    h.state_mut().auto_run = false;
    let field = "scene, cloud, mesh or URDF";
    let dir = common::temp_dir("workbench_ui_path");
    let odd = dir.join("notes.docx");
    std::fs::write(&odd, "x").unwrap();
    // The field, found by its hint text, emptied, then typed into.
    let type_path = |h: &mut Harness<'_, Workbench>, path: &std::path::Path| {
        h.state_mut().path_field.clear();
        h.run_steps(1);
        h.get_by(|n| n.placeholder() == Some(field)).focus();
        h.run_steps(1);
        h.get_by(|n| n.placeholder() == Some(field)).type_text(path.to_str().unwrap());
        h.run_steps(2);
    };
    for (typed, says) in [(dir.join("missing.toml"), "no such file"), (odd, "cannot open a .docx file")] {
        type_path(&mut h, &typed);
        assert_eq!(h.state().path_field, typed.to_str().unwrap());
        assert!(h.query_by_label_contains(says).is_some(), "{typed:?}: no \"{says}\" shown");
        assert_eq!(h.state().state.scene.name, "box_front");
    }
    let ball = common::scene_path("ball");
    type_path(&mut h, &ball);
    assert!(h.query_by_label_contains("no such file").is_none() && h.query_by_label_contains("cannot open").is_none());
    h.key_press(eframe::egui::Key::Enter);
    h.run_steps(2);
    assert_eq!(h.state().state.scene.name, "ball", "Enter opened the typed scene");
}

#[test]
fn a_tiny_value_is_shown_and_typed_as_itself_not_as_zero() {
    let mut h = harness(Workbench::new(common::load("box_front"), None, || {}));
    h.state_mut().auto_run = false;
    h.get_by_label("ICP baseline").click();
    h.run_steps(2);
    // icp.tolerance_m = 1e-7 (six decimals showed "0.000000").
    assert!(h.query_by_value("1e-7").is_some(), "tolerance_m is not shown as 1e-7");
    enter_value(&mut h, "tolerance (m)", "2e-7");
    assert!(h.state().edit_error.is_none(), "{:?}", h.state().edit_error);
    assert_eq!(h.state().state.scene.file.icp.tolerance_m, 2e-7, "six decimals would have made it 0, out of range");
}

#[test]
fn play_path_moves_the_robot_along_its_path_and_pause_stops_it() {
    let mut h = harness(Workbench::new(common::load("box_front"), None, || {}));
    assert!(h.query_by_label("▶ play path").is_none(), "no playback before a path exists");
    h.get_by_label("▶ Run").click();
    step_until(&mut h, "the run", |wb| !wb.is_running() && wb.state.has(Stage::Planning));
    h.state_mut().layers.robot = false;
    h.get_by_label("▶ play path").click();
    let t0 = Instant::now();
    h.step();
    assert!(h.state().playing && h.state().layers.robot, "playing shows the robot");
    // Half a second of frames moves it on by about an eighth (the path takes 4 s).
    while t0.elapsed() < Duration::from_millis(500) {
        h.step();
        std::thread::sleep(Duration::from_millis(10));
    }
    let at = h.state().layers.robot_at;
    let bound = t0.elapsed().as_secs_f64() / posegrasp::app::PLAYBACK_S;
    assert!(at > 0.05 && at <= bound + 1e-9, "after {:?}: robot_at {at} (at most {bound})", t0.elapsed());
    h.get_by_label("⏸ pause").click();
    h.step();
    let paused = h.state().layers.robot_at;
    assert!(!h.state().playing && paused >= at);
    std::thread::sleep(Duration::from_millis(100));
    h.run_steps(3);
    assert_eq!(h.state().layers.robot_at, paused, "paused, it stays");
    // Played to the end it stops at the grasp; played again it starts over.
    h.state_mut().layers.robot_at = 0.99;
    h.get_by_label("▶ play path").click();
    h.step();
    assert!(h.state().playing);
    let end = Instant::now() + Duration::from_secs(5);
    while h.state().playing {
        assert!(Instant::now() < end, "the playback did not stop at the end");
        h.step();
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(h.state().layers.robot_at, 1.0);
    h.get_by_label("▶ play path").click();
    h.step();
    assert!(h.state().playing && h.state().layers.robot_at < 0.1, "{}", h.state().layers.robot_at);
}

/// JSON of a report part without its wall times.
mod erased {
    pub trait Ser {
        fn json(&self) -> serde_json::Value;
    }
    impl<T: serde::Serialize> Ser for T {
        fn json(&self) -> serde_json::Value {
            super::common::without_wall_times(self)
        }
    }
}

/// The parameter panel lists a section's fields as the format declares them — the filter's in the
/// paper's order N, M, δ₀, δ* — each with a readable label and its name as the file writes it; an
/// optional field is a checkbox beside what it holds: ticked, it is set to a value its range
/// allows; unticked, it is unset again (never JSON text).
#[test]
fn the_panel_lists_fields_in_the_formats_order_and_an_optional_one_is_a_checkbox() {
    let mut h = harness(Workbench::new(common::load("box_front"), None, || {}));
    h.state_mut().auto_run = false;
    h.get_by_label("Filter (Scaling Series)").click();
    h.run_steps(2);
    let order = ["iterations, N", "particles per neighbourhood, M", "initial radius (m), δ₀", "final radius (m), δ*"];
    let ys: Vec<f32> = order.iter().map(|l| h.get_by_label(l).rect().top()).collect();
    assert!(ys.windows(2).all(|w| w[0] < w[1]), "{order:?} at {ys:?}");
    for name in ["particles_per_neighbourhood", "initial_radius_m", "outlier_cap_sigma"] {
        assert!(h.query_by_label(name).is_some(), "the field's name {name} is not shown");
    }
    assert_eq!(h.state().state.scene.file.filter.outlier_cap_sigma, None);
    h.get_by_role_and_label(Role::CheckBox, "outlier cap sigma").click();
    h.run_steps(3);
    assert!(h.state().edit_error.is_none(), "{:?}", h.state().edit_error);
    assert_eq!(h.state().state.scene.file.filter.outlier_cap_sigma, Some(1.0), "set inside (0, 100]");
    h.get_by_role_and_label(Role::CheckBox, "outlier cap sigma").click();
    h.run_steps(3);
    assert_eq!(h.state().state.scene.file.filter.outlier_cap_sigma, None, "unset again");
}
