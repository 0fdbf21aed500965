//! Shared helpers for the integration tests.
#![allow(dead_code)]

use nalgebra::{UnitQuaternion, Vector3};
use posegrasp_core::analysis::Analysis;
use posegrasp_core::estimation::Estimate;
use posegrasp_core::grasp::first_single_pose_grasp;
use posegrasp_core::math::pose;
use posegrasp_core::pipeline::{run_scene, RunReport};
use posegrasp_core::scene::Scene;
use rand::{Rng, SeedableRng};
use std::path::PathBuf;

pub fn scene_path(name: &str) -> PathBuf {
    PathBuf::from(posegrasp_core::ROOT).join("scenes").join(format!("{name}.toml"))
}

pub fn load(name: &str) -> Scene {
    Scene::load(&scene_path(name)).expect("bundled scene loads")
}

/// Runs a bundled scene with another seed, up to the grasp (planning off: the planning tests
/// run it themselves).
pub fn run_seed(scene: &Scene, seed: u64) -> (RunReport, Estimate, Analysis) {
    let mut s = scene.clone();
    s.file.seed = seed;
    s.file.planning.enabled = false;
    run_scene(&s, &Default::default()).expect("bundled scene runs")
}

const SLIDER: &str = r#"<robot name="slider">
  <link name="world"/><link name="px"/><link name="py"/><link name="tip"/>
  <joint name="x" type="prismatic"><parent link="world"/><child link="px"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="y" type="prismatic"><parent link="px"/><child link="py"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="z" type="prismatic"><parent link="py"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>"#;

/// A gripper carried by three slides (x, y, z: the configuration is the position), pointing down
/// (+z of the gripper = −z of the world), above a table whose top is at z = 0.
pub fn slider_setup() -> posegrasp_core::grasp::GraspSetup {
    use nalgebra::{UnitQuaternion, Vector3};
    use posegrasp_core::math::{pose, Pose};
    let robot = posegrasp_core::robot::RobotModel::from_str(SLIDER, std::path::Path::new("slider.urdf"), &[]).unwrap();
    let chain = robot.chain("world", "tip").unwrap();
    posegrasp_core::grasp::GraspSetup {
        start: vec![0.0; robot.joints.len()],
        robot,
        base: Pose::identity(),
        chain,
        hand: gripper_hand(),
        mount: pose(Vector3::zeros(), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)),
        frame: posegrasp_core::grasp::HandFrame { palm_face_m: 0.02, ..Default::default() },
        table: Some(posegrasp_core::grasp::ranking::table_box(0.0, [0.0, 0.0], [2.0, 2.0, 0.05])),
    }
}

/// A fresh temporary directory under the target folder.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The bundled parallel-jaw gripper as a hand: jaws 45 mm open, closing to 0, 4 mm samples.
pub fn gripper_hand() -> posegrasp_core::grasp::HandModel {
    let p = PathBuf::from(posegrasp_core::ROOT).join("assets/robots/parallel_gripper.urdf");
    let robot = posegrasp_core::robot::RobotModel::load(&p, &[]).unwrap();
    let open = [("left_finger_joint".to_string(), 0.045)];
    let closed = [("left_finger_joint".to_string(), 0.0)];
    posegrasp_core::grasp::HandModel::new(robot, "gripper_base", &open, &closed, 0.004).unwrap()
}

/// `value` as JSON with every wall time removed (the only fields two equal runs may differ in).
pub fn without_wall_times<T: serde::Serialize>(value: &T) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.retain(|k, _| !k.ends_with("wall_ms"));
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let mut v = serde_json::to_value(value).unwrap();
    strip(&mut v);
    v
}

/// The oracle of `experiment`: the grasp the candidates built around the true pose pick, executed
/// on that pose, for `trials` poses moved within ±2 cm and turned within ±20° about the vertical.
pub fn oracle_rate(sc: &Scene, model: &posegrasp_core::geometry::ObjectModel, trials: usize) -> f64 {
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let mut ok = 0;
    for k in 0..trials {
        let d = Vector3::new(rng.random_range(-0.02..0.02), rng.random_range(-0.02..0.02), 0.0);
        let yaw = rng.random_range(-20f64..20.0).to_radians();
        let truth = pose(
            sc.true_pose.translation.vector + d,
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * sc.true_pose.rotation,
        );
        let chosen =
            first_single_pose_grasp(&sc.grasp_setup, model, &truth, &sc.file.grasp, k as u64, |i| i as u64, |_| true)
                .unwrap();
        if let Some((_, r)) = chosen {
            if sc.grasp_setup.hand.close(&r.candidate.pose, model, &truth, &sc.file.grasp.hand).unwrap().success {
                ok += 1;
            }
        }
    }
    ok as f64 / trials as f64
}
