//! Robot models from URDF: forward kinematics against hand-computed poses, the Jacobian against
//! finite differences, IK round trips on the default arm, and every bad-URDF case.

#[path = "../crates/core/tests/common/mod.rs"]
mod common;

use common::temp_dir;
use nalgebra::{UnitQuaternion, Vector3};
use posegrasp::math::{pose, Pose};
use posegrasp::report::Chained;
use posegrasp::robot::{solve_ik, IkParams, RobotModel};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};

fn icub() -> RobotModel {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/robots/icub_upper_body.urdf");
    RobotModel::load(&p, &[]).expect("default robot loads")
}

const PLANAR: &str = r#"<robot name="planar">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tool"/>
  <joint name="j1" type="revolute"><origin xyz="0 0 0.1" rpy="0 0 0"/><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><origin xyz="0.3 0 0" rpy="0 0 0"/><parent link="l1"/><child link="l2"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><origin xyz="0.2 0 0" rpy="0 0 0"/><parent link="l2"/><child link="tool"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
</robot>"#;

#[test]
fn forward_kinematics_matches_hand_computation() {
    let r = RobotModel::from_str(PLANAR, Path::new("planar.urdf"), &[]).unwrap();
    let (a, b, s) = (0.4, -0.9, 0.05);
    let q = r.configuration(&[("j1".into(), a), ("j2".into(), b), ("slide".into(), s)]).unwrap();
    let poses = r.forward(&Pose::identity(), &q);
    let tool = poses[r.link_index("tool").unwrap()];
    // Planar two-link arm at height 0.1 with a slide along the second link.
    let expect =
        Vector3::new(0.3 * a.cos() + (0.2 + s) * (a + b).cos(), 0.3 * a.sin() + (0.2 + s) * (a + b).sin(), 0.1);
    assert!((tool.translation.vector - expect).norm() < 1e-12, "{:?} vs {expect:?}", tool.translation.vector);
    assert!((tool.rotation.angle() - (a + b).abs()).abs() < 1e-12);
    // A base pose moves everything rigidly.
    let base = pose(Vector3::new(1.0, 2.0, 3.0), UnitQuaternion::from_euler_angles(0.0, 0.0, 0.5));
    let moved = r.forward(&base, &q)[r.link_index("tool").unwrap()];
    assert!((moved.translation.vector - (base * tool).translation.vector).norm() < 1e-12);
}

#[test]
fn jacobian_matches_finite_differences() {
    let r = icub();
    let chain = r.chain("base_link", "r_hand").unwrap();
    assert_eq!(chain.dofs.len(), 10, "torso 3 + arm 7");
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut q = vec![0.0; r.joints.len()];
    for &d in &chain.dofs {
        let j = &r.joints[d];
        q[d] = rng.random_range(j.lower..=j.upper);
    }
    let tool = Pose::identity();
    let (jac, p0) = chain.jacobian(&r, &Pose::identity(), &q, &tool);
    let h = 1e-6;
    for (c, &d) in chain.dofs.iter().enumerate() {
        let mut q2 = q.clone();
        q2[d] += h;
        let p1 = chain.tip_pose(&r, &Pose::identity(), &q2, &tool);
        let v = (p1.translation.vector - p0.translation.vector) / h;
        let w = posegrasp::math::rotation_log(&p0.rotation, &p1.rotation) / h;
        for k in 0..3 {
            assert!((jac[(k, c)] - v[k]).abs() < 1e-5, "linear column {c}");
            assert!((jac[(k + 3, c)] - w[k]).abs() < 1e-5, "angular column {c}");
        }
    }
}

#[test]
fn ik_round_trips_forward_kinematics_on_the_default_arm() {
    let r = icub();
    let chain = r.chain("base_link", "r_hand").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let params = IkParams::default();
    let start = r.configuration(&[("r_elbow".into(), 0.5), ("r_shoulder_roll".into(), 0.3)]).unwrap();
    let n = 100;
    let mut ok = 0;
    for i in 0..n {
        let mut q = vec![0.0; r.joints.len()];
        for &d in &chain.dofs {
            let j = &r.joints[d];
            q[d] = rng.random_range(j.lower..=j.upper);
        }
        let target = chain.tip_pose(&r, &Pose::identity(), &q, &Pose::identity());
        let res = solve_ik(&r, &chain, &Pose::identity(), &Pose::identity(), &target, &start, &params, i).unwrap();
        if res.success {
            let got = chain.tip_pose(&r, &Pose::identity(), &res.q, &Pose::identity());
            assert!((got.translation.vector - target.translation.vector).norm() <= 1e-3 + 1e-12);
            for &d in &chain.dofs {
                let j = &r.joints[d];
                assert!(res.q[d] >= j.lower - 1e-12 && res.q[d] <= j.upper + 1e-12, "joint limit violated");
            }
            ok += 1;
        }
    }
    eprintln!("IK round trip: {ok}/{n}");
    assert!(ok >= 95, "IK solved only {ok}/{n} reachable poses");
}

#[test]
fn unreachable_pose_fails_with_a_reason() {
    let r = icub();
    let chain = r.chain("base_link", "r_hand").unwrap();
    let target = pose(Vector3::new(1.5, 0.0, 0.2), UnitQuaternion::identity());
    let q0 = vec![0.0; r.joints.len()];
    let p = IkParams { restarts: 5, ..Default::default() };
    let res = solve_ik(&r, &chain, &Pose::identity(), &Pose::identity(), &target, &q0, &p, 1).unwrap();
    assert!(!res.success);
    assert!(res.position_error_m > 0.5);
    assert!(res.reason.unwrap().contains("out of reach"));
}

#[test]
fn mimic_joints_follow_their_masters() {
    let r = icub();
    let q = r.configuration(&[("r_index_proximal".into(), 0.7)]).unwrap();
    assert_eq!(q[r.joint_index("r_index_distal").unwrap()], 0.7);
    // The hand's closing chain: the fingertip Jacobian has one column for the coupled finger.
    let c = r.chain("r_hand", "r_index_tip").unwrap();
    assert_eq!(c.dofs.len(), 1);
}

fn load_err(dir: &Path, name: &str, text: &str, pkg: &[PathBuf]) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    let e = RobotModel::load(&p, pkg).expect_err(name).chained();
    assert!(e.contains(name), "error does not name the file: {e}");
    e
}

#[test]
fn bad_urdfs_are_rejected_naming_file_and_element() {
    let d = temp_dir("bad_urdf");
    let e = load_err(&d, "xml.urdf", "<robot name=\"x\"><link name=\"a\">", &[]);
    assert!(!e.is_empty());
    let e = load_err(
        &d,
        "unknown.urdf",
        r#"<robot name="x"><link name="a"/><joint name="j" type="fixed"><parent link="a"/><child link="zz"/></joint></robot>"#,
        &[],
    );
    assert!(e.contains("`j`") && e.contains("`zz`"), "{e}");
    let two = r#"<robot name="x"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j1" type="fixed"><parent link="a"/><child link="c"/></joint>
      <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#;
    let e = load_err(&d, "two.urdf", two, &[]);
    assert!(e.contains("`c`") && e.contains("j1") && e.contains("j2"), "{e}");
    let lp = r#"<robot name="x"><link name="a"/><link name="b"/>
      <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
      <joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint></robot>"#;
    let e = load_err(&d, "loop.urdf", lp, &[]);
    assert!(e.contains("loop"), "{e}");
    let planar = r#"<robot name="x"><link name="a"/><link name="b"/>
      <joint name="p" type="planar"><parent link="a"/><child link="b"/></joint></robot>"#;
    let e = load_err(&d, "planar.urdf", planar, &[]);
    assert!(e.contains("`p`") && e.contains("planar"), "{e}");
    let mesh = |uri: &str| {
        format!(
            r#"<robot name="x"><link name="hand"><visual><geometry><mesh filename="{uri}"/></geometry></visual></link></robot>"#
        )
    };
    let e = load_err(&d, "missing.urdf", &mesh("meshes/nothing.stl"), &[]);
    assert!(e.contains("`hand`") && e.contains("nothing.stl"), "{e}");
    let e = load_err(&d, "pkg.urdf", &mesh("package://my_robot/meshes/palm.stl"), &[]);
    assert!(e.contains("my_robot") && e.contains("tried") && e.contains("--package-path"), "{e}");
    let limits = r#"<robot name="x"><link name="a"/><link name="b"/>
      <joint name="r" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="1" upper="-1" effort="1" velocity="1"/></joint></robot>"#;
    let e = load_err(&d, "limits.urdf", limits, &[]);
    assert!(e.contains("`r`") && e.contains("lower"), "{e}");
    assert!(RobotModel::load(&d.join("absent.urdf"), &[]).unwrap_err().chained().contains("absent.urdf"));
}

#[test]
fn package_meshes_resolve_against_the_package_path() {
    let d = temp_dir("pkg_urdf");
    let meshes = d.join("share").join("my_robot").join("meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    posegrasp::geometry::mesh_io::write_obj(
        &meshes.join("palm.obj"),
        &posegrasp::geometry::mesh::box_mesh(Vector3::new(0.01, 0.02, 0.03)),
    )
    .unwrap();
    std::fs::create_dir_all(d.join("urdf/meshes")).unwrap();
    std::fs::copy(meshes.join("palm.obj"), d.join("urdf/meshes/rel.obj")).unwrap();
    let text = r#"<robot name="x"><link name="hand">
      <visual><geometry><mesh filename="package://my_robot/meshes/palm.obj" scale="0.001 0.001 0.001"/></geometry></visual>
      <collision><geometry><mesh filename="meshes/rel.obj"/></geometry></collision></link></robot>"#;
    let p = d.join("urdf/robot.urdf");
    std::fs::write(&p, text).unwrap();
    let r = RobotModel::load(&p, &[d.join("elsewhere"), d.join("share")]).unwrap();
    match &r.links[0].visuals[0].shape {
        posegrasp::robot::ShapeSpec::Mesh { path, scale } => {
            assert!(path.ends_with("share/my_robot/meshes/palm.obj"));
            assert_eq!(*scale, [0.001; 3]);
        }
        other => panic!("{other:?}"),
    }
    assert!(
        matches!(&r.links[0].collisions[0].shape, posegrasp::robot::ShapeSpec::Mesh { path, .. } if path.ends_with("urdf/meshes/rel.obj"))
    );
}

#[test]
fn collision_meshes_are_hulled_once_per_load_and_an_unreadable_one_names_its_link() {
    // A box mesh as the collision of one link: its hull is built on first use, and every later
    // call (the grasp set-up's, each planning run's) and every clone of the model gets the same
    // shape; a mesh that cannot be read is an error naming the URDF, the link and the mesh.
    let d = temp_dir("hull_once");
    let brick = posegrasp::geometry::mesh::box_mesh(Vector3::new(0.01, 0.02, 0.03));
    posegrasp::geometry::mesh_io::write_obj(&d.join("brick.obj"), &brick).unwrap();
    std::fs::write(d.join("broken.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap();
    let urdf = |mesh: &str| {
        format!(
            r#"<robot name="x"><link name="base"/><link name="paddle">
      <collision><geometry><mesh filename="{mesh}"/></geometry></collision></link>
      <joint name="j" type="revolute"><parent link="base"/><child link="paddle"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#
        )
    };
    std::fs::write(d.join("brick.urdf"), urdf("brick.obj")).unwrap();
    let r = RobotModel::load(&d.join("brick.urdf"), &[]).unwrap();
    let paddle = r.link_index("paddle").unwrap();
    let first = r.collision_bodies().unwrap()[paddle][0].shape.clone();
    let again = r.collision_bodies().unwrap()[paddle][0].shape.clone();
    let cloned = r.clone();
    let of_clone = cloned.collision_bodies().unwrap()[paddle][0].shape.clone();
    assert!(std::sync::Arc::ptr_eq(&first.0, &again.0) && std::sync::Arc::ptr_eq(&first.0, &of_clone.0));
    assert!(r.collision_bodies().unwrap()[r.link_index("base").unwrap()].is_empty());
    // The hull holds the brick: its bounding radius is the half diagonal (the OBJ keeps 9 digits).
    let radius: f64 = r.collision_bodies().unwrap()[paddle][0].radius;
    let half_diagonal: f64 = Vector3::new(0.01, 0.02, 0.03).norm();
    assert!((radius - half_diagonal).abs() < 1e-8, "{radius}");

    std::fs::write(d.join("broken.urdf"), urdf("broken.obj")).unwrap();
    let r = RobotModel::load(&d.join("broken.urdf"), &[]).unwrap();
    let e = r.collision_bodies().unwrap_err().chained();
    assert!(e.contains("broken.urdf") && e.contains("`paddle`") && e.contains("broken.obj"), "{e}");
}

#[test]
fn robot_command_prints_joints_and_link_poses() {
    let exe = env!("CARGO_BIN_EXE_posegrasp");
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/robots/icub_upper_body.urdf");
    let out = std::process::Command::new(exe)
        .args(["robot", urdf.to_str().unwrap(), "--joints", "r_elbow=1.25"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let elbow = v["joints"].as_array().unwrap().iter().find(|j| j["name"] == "r_elbow").unwrap();
    assert_eq!(elbow["type"], "revolute");
    assert!((elbow["value"].as_f64().unwrap() - 1.25).abs() < 1e-12);
    let links = v["links"].as_array().unwrap();
    assert!(links.iter().any(|l| l["name"] == "left_eye_camera"));
    // Elbow at 72°: the forearm points forward, so the wrist is in front of the shoulder.
    let pos = |n: &str| links.iter().find(|l| l["name"] == n).unwrap()["pose"]["position"][0].as_f64().unwrap();
    assert!(pos("r_wrist") > pos("r_shoulder_1") + 0.1);
    let bad =
        std::process::Command::new(exe).args(["robot", urdf.to_str().unwrap(), "--joints", "nope=1"]).output().unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("nope"));
}

#[test]
fn parallel_gripper_jaws_open_symmetrically() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/robots/parallel_gripper.urdf");
    let g = RobotModel::load(&p, &[]).unwrap();
    let q = g.configuration(&[("left_finger_joint".into(), 0.03)]).unwrap();
    let poses = g.forward(&Pose::identity(), &q);
    let l = poses[g.link_index("left_finger").unwrap()].translation.vector;
    let r = poses[g.link_index("right_finger").unwrap()].translation.vector;
    assert!((l.y - 0.03).abs() < 1e-12 && (r.y + 0.03).abs() < 1e-12, "{l:?} {r:?}");
    let chain = g.chain("gripper_base", "right_finger").unwrap();
    assert_eq!(
        chain.dofs,
        vec![g.joint_index("left_finger_joint").unwrap()],
        "the right jaw is driven by the left joint"
    );
    let j = &g.joints[g.joint_index("left_finger_joint").unwrap()];
    assert_eq!((j.lower, j.upper), (0.0, 0.045));
}
