//! A published robot with its own hand, end to end: the Franka Emika Panda as pybullet ships it
//! (`tests/data/published/franka_panda/`), its two mesh fingers tied by `<mimic>`, on boxes and
//! cylinders the tests construct. Ground truth: the box's faces and width, the symmetric jaws'
//! push (an object off the closing centre by e is pushed by exactly e before the second finger
//! touches), and the true pose itself for the oracle grasp.

#[path = "../crates/core/tests/common/mod.rs"]
mod common;

use nalgebra::{UnitQuaternion, Vector3};
use posegrasp::geometry::{ObjectModel, Shape};
use posegrasp::grasp::HandParams;
use posegrasp::math::{pose, Pose};

/// The palm pose that points the Panda hand straight down (its z = world −z) with its fingers
/// closing along world `closing` (x or y), the finger pads' centre (the TCP, 10.5 cm out) at `at`.
fn top_down(at: Vector3<f64>, closing_along_x: bool) -> Pose {
    let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let turn = if closing_along_x {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2)
    } else {
        UnitQuaternion::identity()
    };
    let rot = down * turn;
    pose(at - rot * Vector3::new(0.0, 0.0, 0.105), rot)
}

fn panda_box() -> (posegrasp::scene::Scene, ObjectModel) {
    let sc = common::load("panda_box");
    let model = sc.model.clone();
    (sc, model)
}

#[test]
fn the_panda_hand_is_one_coupled_pair_with_an_8_cm_opening_and_a_4_cm_stroke() {
    let (sc, _) = panda_box();
    let hand = &sc.grasp_setup.hand;
    assert_eq!(hand.fingers.len(), 2);
    assert_eq!(hand.groups(), &[vec![0, 1]], "panda_finger_joint2 mimics panda_finger_joint1");
    assert!((hand.stroke(0) - 0.04).abs() < 1e-6, "stroke {}", hand.stroke(0));
    assert!((hand.opening() - 0.08).abs() < 0.002, "opening {}", hand.opening());
    // The TCP link places the centre line between the pads; the palm face is the hand body's
    // farthest point along the approach (hand.obj reaches z = 6.6 cm).
    let f = &sc.grasp_setup.frame;
    assert!(f.centre_xy[0].abs() < 1e-9 && f.centre_xy[1].abs() < 1e-9);
    assert!((f.tcp_z.unwrap() - 0.105).abs() < 1e-9);
    assert!((f.palm_face_m - 0.066).abs() < 0.001, "palm face {}", f.palm_face_m);
}

#[test]
fn both_panda_fingers_touch_opposite_faces_of_a_box_at_its_width() {
    let (sc, model) = panda_box();
    let hand = &sc.grasp_setup.hand;
    let object = pose(Vector3::new(0.5, 0.0, 0.05), UnitQuaternion::identity());
    for closing_along_x in [true, false] {
        // Pads 2 cm below the top of the 10 cm box, closing across its 4 cm (x) or 5 cm (y).
        let palm = top_down(Vector3::new(0.5, 0.0, 0.08), closing_along_x);
        let out = hand.close(&palm, &model, &object, &HandParams::default()).unwrap();
        assert!(out.success, "{:?}", out.reason);
        assert!(out.push_m < 1e-3, "centred: no push ({} m)", out.push_m);
        let (k, half) = if closing_along_x { (0, 0.02) } else { (1, 0.025) };
        let mut sides = vec![];
        for f in out.fingers.iter().flatten() {
            assert!(!f.contacts.is_empty());
            for c in &f.contacts {
                let local = out.object_pose.inverse_transform_point(&c.point.into()).coords;
                assert!((local[k].abs() - half).abs() < 1e-3, "contact off the face: {local:?}");
                assert!(c.normal[k] * local[k] < 0.0, "normal into the box");
            }
            sides.push(out.object_pose.inverse_transform_point(&f.contacts[0].point.into())[k].signum());
        }
        assert_eq!(sides.len(), 2);
        assert!(sides[0] != sides[1], "the two fingers touch opposite faces");
        // Each finger travelled (40 mm − half the width) of its 40 mm: the width ± 1 mm.
        let width = 2.0 * 0.04 * (1.0 - out.fingers[0].as_ref().unwrap().t.min(out.fingers[1].as_ref().unwrap().t));
        assert!((width - 2.0 * half).abs() < 0.002, "closed at width {width}");
    }
}

#[test]
fn an_off_centre_box_is_pushed_by_the_first_finger_until_the_second_touches() {
    let (sc, model) = panda_box();
    let hand = &sc.grasp_setup.hand;
    let palm = top_down(Vector3::new(0.5, 0.0, 0.08), true);
    let max_push = 0.1 * hand.stroke(0);
    for e in [0.0, 0.002, 0.0035, 0.0045, 0.008, -0.006] {
        let object = pose(Vector3::new(0.5 + e, 0.0, 0.05), UnitQuaternion::identity());
        let out = hand.close(&palm, &model, &object, &HandParams::default()).unwrap();
        let moved = out.object_pose.translation.vector - object.translation.vector;
        if e.abs() <= max_push {
            // Symmetric jaws: the first pushes the box back onto the centre line.
            assert!(out.success, "e = {e}: {:?}", out.reason);
            assert!((out.push_m - e.abs()).abs() < 5e-4, "e = {e}: pushed {}", out.push_m);
            assert!((moved.x + e).abs() < 5e-4 && moved.y.abs() < 1e-6, "e = {e}: moved {moved:?}");
        } else {
            assert!(!out.success);
            let why = out.reason.unwrap();
            assert!(why.contains("pushed") && why.contains("max_push_m"), "{why}");
        }
    }
    // A larger allowance lets the 8 mm offset through, pushed by 8 mm.
    let object = pose(Vector3::new(0.508, 0.0, 0.05), UnitQuaternion::identity());
    let params = HandParams { max_push_m: Some(0.01), ..Default::default() };
    let out = hand.close(&palm, &model, &object, &params).unwrap();
    assert!(out.success && (out.push_m - 0.008).abs() < 5e-4, "{:?} {}", out.reason, out.push_m);
}

#[test]
fn an_object_wider_than_the_panda_hand_opens_is_reported() {
    let (sc, _) = panda_box();
    let hand = &sc.grasp_setup.hand;
    let mug = ObjectModel::new(Shape::Cylinder { radius: 0.041, half_height: 0.05 });
    let w = hand.opening_warning(&mug).expect("82 mm does not fit 80 mm");
    // The pads' inner faces stand 0.13 mm proud of the finger frames: 79.8 mm between them.
    assert!(w.contains("82.0 mm") && (w.contains("79.7 mm") || w.contains("79.8 mm")), "{w}");
    let can = ObjectModel::new(Shape::Cylinder { radius: 0.03, half_height: 0.05 });
    assert!(hand.opening_warning(&can).is_none());
}

#[test]
fn the_panda_hand_grasps_a_box_and_a_6_cm_cylinder_on_their_true_poses() {
    let (sc, model) = panda_box();
    let rate = common::oracle_rate(&sc, &model, 100);
    assert!(rate >= 0.95, "box: oracle {rate}");
    let mut cyl = sc.clone();
    cyl.model = ObjectModel::new(Shape::Cylinder { radius: 0.03, half_height: 0.05 });
    let rate = common::oracle_rate(&cyl, &cyl.model.clone(), 100);
    assert!(rate >= 0.95, "cylinder: oracle {rate}");
}

#[test]
fn posegrasp_grasp_writes_a_replayable_record_of_the_panda_closing() {
    let dir = common::temp_dir("panda_grasp_cli");
    let out = dir.join("g.json");
    let scene = common::scene_path("panda_box");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_posegrasp"))
        .args(["grasp", scene.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let said = String::from_utf8_lossy(&run.stdout);
    assert!(said.contains("of 144 candidates close successfully"), "{said}");
    let all: Vec<serde_json::Value> = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(all.len(), 144);
    let ok = all.iter().find(|r| r["success"] == true).expect("a candidate succeeds on the true pose");
    assert_eq!(ok["palm_link"], "panda_hand");
    assert_eq!(ok["joints_open"]["panda_finger_joint1"], 0.04);
    assert_eq!(ok["joints_open"]["panda_finger_joint2"], 0.04, "the mimic joint follows");
    // At contact each finger stands half a box width (20 or 25 mm) from the centre line, ± 1 mm.
    let q = ok["joints_at_contact"]["panda_finger_joint1"].as_f64().unwrap();
    assert!((q - 0.02).abs() < 1e-3 || (q - 0.025).abs() < 1e-3, "finger at {q}");
    assert!(ok["contacts"].as_array().unwrap().len() >= 2);
    assert_eq!(ok["object_pose"]["position"], serde_json::json!([0.5, 0.0, 0.05]));
    // The palm pose read back puts the hand where the record says it closed.
    let p = &ok["palm_pose"]["position"];
    assert!(p.as_array().unwrap().iter().all(|v| v.as_f64().unwrap().is_finite()));
}
