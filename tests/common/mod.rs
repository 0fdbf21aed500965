//! Shared helpers for the integration tests.
#![allow(dead_code)]

use posegrasp::analysis::Analysis;
use posegrasp::estimation::Estimate;
use posegrasp::pipeline::{run_scene, RunReport};
use posegrasp::scene::Scene;
use std::path::PathBuf;

pub fn scene_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes").join(format!("{name}.toml"))
}

pub fn load(name: &str) -> Scene {
    Scene::load(&scene_path(name)).expect("bundled scene loads")
}

/// Runs a bundled scene with another seed.
pub fn run_seed(scene: &Scene, seed: u64) -> (RunReport, Estimate, Analysis) {
    let mut s = scene.clone();
    s.file.seed = seed;
    run_scene(&s, None).expect("bundled scene runs")
}

/// A fresh temporary directory under the target folder.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The bundled parallel-jaw gripper as a hand: jaws 45 mm open, closing to 0, 4 mm samples.
pub fn gripper_hand() -> posegrasp::grasp::HandModel {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/robots/parallel_gripper.urdf");
    let robot = posegrasp::robot::RobotModel::load(&p, &[]).unwrap();
    let open = [("left_finger_joint".to_string(), 0.045)];
    let closed = [("left_finger_joint".to_string(), 0.0)];
    posegrasp::grasp::HandModel::new(robot, "gripper_base", &open, &closed, 0.004).unwrap()
}
