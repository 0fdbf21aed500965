//! The finger-closing simulation and the success test of §4.1.2 on grasps whose outcome the test
//! constructs: a centred parallel-jaw grasp succeeds; an off-centre one is pushed by the first jaw
//! (coupled jaws) or fails on contact timing (independent jaws); a box wider than the opening
//! fails on interpenetration; no object fails on contact; no friction fails force closure; the
//! iCub-like hand's three independent fingers meet a centred rod together.

mod common;

use nalgebra::{UnitQuaternion, Vector3};
use posegrasp_core::geometry::{ObjectModel, Shape};
use posegrasp_core::grasp::{ForceClosureParams, HandModel, HandParams};
use posegrasp_core::math::{pose, Pose};
use posegrasp_core::robot::RobotModel;
use std::path::Path;

fn small_box() -> ObjectModel {
    ObjectModel::new(Shape::Box { half: Vector3::new(0.015, 0.02, 0.025) })
}

fn at(y: f64) -> Pose {
    pose(Vector3::new(0.0, y, 0.048), UnitQuaternion::identity())
}

#[test]
fn centred_parallel_jaw_grasp_succeeds_with_simultaneous_contacts() {
    let hand = common::gripper_hand();
    assert_eq!(hand.fingers.len(), 2, "two jaws, each closing on its own");
    let params =
        HandParams { force_closure: ForceClosureParams { epsilon: true, ..Default::default() }, ..Default::default() };
    let out = hand.close(&Pose::identity(), &small_box(), &at(0.0), &params).unwrap();
    assert!(out.success, "{:?}", out.reason);
    for f in out.fingers.iter().flatten() {
        // Jaw faces start 45 mm from the centre and touch the 20 mm faces at t = 25/45.
        assert!((f.t - 25.0 / 45.0).abs() < 0.01 + 1e-9, "t = {}", f.t);
        assert!(f.contacts.len() >= 3);
        for c in &f.contacts {
            assert!((c.point.y.abs() - 0.02).abs() < 1e-9, "contact off the face: {:?}", c.point);
            assert!(c.normal.y * c.point.y < 0.0, "normal must point into the box");
        }
    }
    assert!(out.force_closure.unwrap().epsilon > 0.0);
}

/// The bundled gripper with its right jaw's `<mimic>` removed: two independent jaws, each
/// closing from 45 mm to 0.
fn independent_jaws() -> HandModel {
    let p = Path::new(posegrasp_core::ROOT).join("assets/robots/parallel_gripper.urdf");
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replace(r#"<mimic joint="left_finger_joint" multiplier="1" offset="0"/>"#, "");
    let robot = RobotModel::from_str(&text, &p, &[]).unwrap();
    let open = [("left_finger_joint".to_string(), 0.045), ("right_finger_joint".to_string(), 0.045)];
    let closed = [("left_finger_joint".to_string(), 0.0), ("right_finger_joint".to_string(), 0.0)];
    let hand = HandModel::new(robot, "gripper_base", &open, &closed, 0.004).unwrap();
    assert_eq!(hand.groups(), &[vec![0], vec![1]]);
    hand
}

#[test]
fn off_centre_box_is_pushed_by_coupled_jaws_and_fails_on_timing_with_independent_ones() {
    let hand = common::gripper_hand();
    assert_eq!(hand.groups(), &[vec![0, 1]], "the right jaw mimics the left");
    assert!((hand.stroke(0) - 0.045).abs() < 1e-9);
    // 3 mm off centre: the first jaw pushes the box 3 mm back onto the centre line (within the
    // default 4.5 mm, a tenth of the stroke); 6 mm is too far a push.
    let out = hand.close(&Pose::identity(), &small_box(), &at(0.003), &HandParams::default()).unwrap();
    assert!(out.success, "{:?}", out.reason);
    assert!((out.push_m - 0.003).abs() < 3e-4, "pushed {}", out.push_m);
    assert!(out.object_pose.translation.vector.y.abs() < 3e-4, "back on the centre line");
    let out = hand.close(&Pose::identity(), &small_box(), &at(0.006), &HandParams::default()).unwrap();
    assert!(!out.success);
    assert!(out.reason.unwrap().contains("pushed the object 6.0 mm"));
    // Independent jaws keep the paper's test: 6 mm off centre, the jaws touch at t = 19/45 and
    // 31/45, 0.27 apart.
    let free = independent_jaws();
    let out = free.close(&Pose::identity(), &small_box(), &at(0.006), &HandParams::default()).unwrap();
    assert!(!out.success);
    assert!(out.reason.unwrap().contains("contact parameters"));
    assert_eq!(out.push_m, 0.0);
    // 0.5 mm off centre is within the 0.05 tolerance (Δt ≈ 0.022).
    assert!(free.close(&Pose::identity(), &small_box(), &at(0.0005), &HandParams::default()).unwrap().success);
}

#[test]
fn too_wide_box_interpenetrates_the_open_hand() {
    let hand = common::gripper_hand();
    let wide = ObjectModel::new(Shape::Box { half: Vector3::new(0.015, 0.05, 0.025) });
    let out = hand.close(&Pose::identity(), &wide, &at(0.0), &HandParams::default()).unwrap();
    assert!(!out.success);
    assert!(out.reason.unwrap().contains("interpenetrates"));
}

#[test]
fn missing_object_and_frictionless_contacts_fail() {
    let hand = common::gripper_hand();
    let far = pose(Vector3::new(1.0, 0.0, 0.0), UnitQuaternion::identity());
    let out = hand.close(&Pose::identity(), &small_box(), &far, &HandParams::default()).unwrap();
    assert!(!out.success && out.reason.unwrap().contains("without touching"));
    let slippery =
        HandParams { force_closure: ForceClosureParams { friction: 0.0, ..Default::default() }, ..Default::default() };
    let out = hand.close(&Pose::identity(), &small_box(), &at(0.0), &slippery).unwrap();
    assert!(!out.success && out.reason.unwrap().contains("force-closed"));
}

/// The bundled iCub-like hand as `scenes/icub_hand.toml` sets it: every finger open at 0.35 rad,
/// closed at 1.5.
fn icub_hand() -> HandModel {
    let p = Path::new(posegrasp_core::ROOT).join("assets/robots/icub_upper_body.urdf");
    let robot = RobotModel::load(&p, &[]).unwrap();
    let fingers = ["r_index_proximal", "r_middle_proximal", "r_thumb_proximal"];
    let open: Vec<(String, f64)> = fingers.iter().map(|n| (n.to_string(), 0.35)).collect();
    let closed: Vec<(String, f64)> = fingers.iter().map(|n| (n.to_string(), 1.5)).collect();
    HandModel::new(robot, "r_hand", &open, &closed, 0.003).unwrap()
}

#[test]
fn icub_hand_pinches_a_centred_cylinder_with_three_simultaneous_fingers() {
    let hand = icub_hand();
    assert_eq!(hand.fingers.len(), 3);
    let names: Vec<&str> = hand.fingers.iter().map(|f| f.name.as_str()).collect();
    assert!(names.contains(&"r_thumb_opposition") && names.contains(&"r_index_proximal"));
    // The thumb mirrors the fingers across the palm centre, so a cylinder lying across the palm
    // (its axis along the palm's y, every finger's plane cutting the same circle) is met by all
    // three at the same fraction of the closing: the paper's test (0.05) passes unrelaxed, every
    // contact lies on the cylinder, and the thumb touches the side opposite the fingers.
    let across = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    for (radius, height) in [(0.015, 0.04), (0.02, 0.042), (0.01, 0.035)] {
        let rod = ObjectModel::new(Shape::Cylinder { radius, half_height: 0.05 });
        let centre = Vector3::new(0.0, 0.0, height);
        let out = hand.close(&Pose::identity(), &rod, &pose(centre, across), &HandParams::default()).unwrap();
        assert!(out.success, "rod r = {radius}: {:?}", out.reason);
        let t: Vec<f64> = out.fingers.iter().map(|f| f.as_ref().unwrap().t).collect();
        let spread = t.iter().cloned().fold(f64::MIN, f64::max) - t.iter().cloned().fold(f64::MAX, f64::min);
        assert!(spread <= 0.05, "rod r = {radius}: contact parameters {t:?}");
        for f in out.fingers.iter().flatten() {
            for c in &f.contacts {
                let d = (c.point - centre).xz().norm();
                assert!((d - radius).abs() < 1e-3, "contact {d} from the axis of a rod of radius {radius}");
            }
        }
        let thumb = out.fingers[names.iter().position(|n| *n == "r_thumb_opposition").unwrap()].as_ref().unwrap();
        assert!(thumb.contacts.iter().all(|c| c.point.x < 0.0), "the thumb touches the rod's −x side");
    }
}

#[test]
fn a_curling_hand_warns_that_a_wide_object_may_not_fit_a_sliding_one_that_it_cannot() {
    // Curling fingers reach beyond the gap between their open shapes, so for them the opening
    // check is a caution, not a verdict; the parallel jaws' is definite.
    let wide = ObjectModel::new(Shape::Box { half: Vector3::new(0.05, 0.05, 0.05) });
    let curl = icub_hand().opening_warning(&wide).expect("10 cm is wider than the open fingers' gap");
    assert!(curl.contains("may not fit") && !curl.contains("no grasp can close"), "{curl}");
    let jaws = common::gripper_hand().opening_warning(&wide).expect("10 cm does not fit 45 mm jaws");
    assert!(jaws.contains("does not fit") && jaws.contains("no grasp can close"), "{jaws}");
}

#[test]
fn icub_hand_grasps_the_3_cm_cylinder_and_a_3_by_3_by_8_cm_box_on_their_true_poses() {
    // The oracle of `experiment` with the paper's simultaneity test, 100 poses each.
    let sc = common::load("icub_hand");
    assert_eq!(sc.grasp_setup.hand.groups().len(), 3, "three independent fingers");
    let rate = common::oracle_rate(&sc, &sc.model.clone(), 100);
    assert!(rate >= 0.95, "cylinder: oracle {rate}");
    let mut boxed = sc.clone();
    boxed.model = ObjectModel::new(Shape::Box { half: Vector3::new(0.015, 0.015, 0.04) });
    boxed.true_pose = pose(Vector3::new(0.3, 0.0, 0.04), UnitQuaternion::identity());
    let rate = common::oracle_rate(&boxed, &boxed.model.clone(), 100);
    assert!(rate >= 0.95, "3 × 3 × 8 cm box: oracle {rate}");
}

#[test]
fn a_finger_stops_where_it_meets_another_finger() {
    // The gripper with jaws allowed to close 5 mm past the centre, and nothing to grasp.
    let p = Path::new(posegrasp_core::ROOT).join("assets/robots/parallel_gripper.urdf");
    let text = std::fs::read_to_string(&p).unwrap().replace("lower=\"0\"", "lower=\"-0.01\"");
    let far = pose(Vector3::new(1.0, 0.0, 0.0), UnitQuaternion::identity());
    // Independent jaws: the left jaw closes fully (past the centre), then the right jaw meets the
    // left jaw's face at y = −5 mm, i.e. at q = 5 mm of its 45 → −5 mm stroke: t = 0.8.
    let free = text.replace(r#"<mimic joint="left_finger_joint" multiplier="1" offset="0"/>"#, "");
    let robot = RobotModel::from_str(&free, &p, &[]).unwrap();
    let open = [("left_finger_joint".to_string(), 0.045), ("right_finger_joint".to_string(), 0.045)];
    let closed = [("left_finger_joint".to_string(), -0.005), ("right_finger_joint".to_string(), -0.005)];
    let hand = HandModel::new(robot, "gripper_base", &open, &closed, 0.004).unwrap();
    assert_eq!(hand.fingers.len(), 2);
    let out = hand.close(&Pose::identity(), &small_box(), &far, &HandParams::default()).unwrap();
    assert!(!out.success);
    assert!(out.fingers[0].is_none(), "the first jaw closes fully without touching anything");
    let second = out.fingers[1].as_ref().expect("the second jaw stops on the first");
    assert_eq!(second.touched_finger, Some(0));
    assert!(second.contacts.is_empty());
    assert!((second.t - 0.8).abs() < 0.01, "stops at t = {} (expected 0.8)", second.t);
    // Coupled jaws (the mimic kept) move together and meet at the centre, q = 0: t = 0.9, each
    // stopped by the other.
    let robot = RobotModel::from_str(&text, &p, &[]).unwrap();
    let hand = HandModel::new(robot, "gripper_base", &open[..1], &closed[..1], 0.004).unwrap();
    let out = hand.close(&Pose::identity(), &small_box(), &far, &HandParams::default()).unwrap();
    assert!(!out.success && out.reason.as_deref().unwrap().contains("met finger"), "{:?}", out.reason);
    let met: Vec<_> = out.fingers.iter().flatten().collect();
    assert!(!met.is_empty() && met.iter().all(|f| f.touched_finger.is_some() && f.contacts.is_empty()));
    assert!(
        met.iter().all(|f| (f.t - 0.9).abs() < 0.01),
        "meet at t = {:?} (expected 0.9)",
        met.iter().map(|f| f.t).collect::<Vec<_>>()
    );
    // With the jaws' normal stroke they only meet at the very end, so a centred box is still
    // grasped by both jaws (no false finger contact).
    let ok = common::gripper_hand().close(&Pose::identity(), &small_box(), &at(0.0), &HandParams::default()).unwrap();
    assert!(ok.success, "{:?}", ok.reason);
    assert!(ok.fingers.iter().flatten().all(|f| f.touched_finger.is_none()));
}
