//! Eq. 7 ranking on constructed uncertainty, and the grasp stage of the bundled scenes.

mod common;

use common::{load, run_seed};
use nalgebra::{UnitQuaternion, Vector3};
use posegrasp_core::estimation::Particle;
use posegrasp_core::geometry::{ObjectModel, Shape};
use posegrasp_core::grasp::{rank_grasps, GraspParams, GraspSetup, HandFrame};
use posegrasp_core::math::{pose, Pose};
use posegrasp_core::robot::RobotModel;
use std::path::Path;

/// A free-flying 6-DoF "arm" (three slides, three turns) so that IK reaches every candidate and
/// the test isolates the score.
const FLYER: &str = r#"<robot name="flyer">
  <link name="world"/><link name="px"/><link name="py"/><link name="pz"/><link name="rz"/><link name="ry"/><link name="tip"/>
  <joint name="x" type="prismatic"><parent link="world"/><child link="px"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="y" type="prismatic"><parent link="px"/><child link="py"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="z" type="prismatic"><parent link="py"/><child link="pz"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="a" type="continuous"><parent link="pz"/><child link="rz"/><axis xyz="0 0 1"/></joint>
  <joint name="b" type="continuous"><parent link="rz"/><child link="ry"/><axis xyz="0 1 0"/></joint>
  <joint name="c" type="continuous"><parent link="ry"/><child link="tip"/><axis xyz="1 0 0"/></joint>
</robot>"#;

fn flyer_setup() -> GraspSetup {
    let robot = RobotModel::from_str(FLYER, Path::new("flyer.urdf"), &[]).unwrap();
    let chain = robot.chain("world", "tip").unwrap();
    let start = vec![0.0; robot.joints.len()];
    let hand = common::gripper_hand();
    GraspSetup {
        robot,
        base: Pose::identity(),
        chain,
        start,
        hand,
        mount: Pose::identity(),
        frame: HandFrame { palm_face_m: 0.02, ..Default::default() },
        table: None,
    }
}

#[test]
fn grasp_closing_across_the_certain_axis_wins() {
    // A 4 × 4 × 8 cm box whose position is exactly known along x but uncertain by ±6 mm along y.
    let model = ObjectModel::new(Shape::Box { half: Vector3::new(0.02, 0.02, 0.04) });
    let centre = Vector3::new(0.3, 0.0, 0.1);
    let n = 25;
    let particles: Vec<Particle> = (0..n)
        .map(|i| {
            let dy = -0.006 + 0.012 * i as f64 / (n - 1) as f64;
            Particle {
                pose: pose(centre + Vector3::new(0.0, dy, 0.0), UnitQuaternion::identity()),
                weight: 1.0 / n as f64,
                potential: 0.0,
            }
        })
        .collect();
    let most_likely = pose(centre, UnitQuaternion::identity());
    let params = GraspParams { merge_radius_m: 0.0, ..Default::default() };
    let rep = rank_grasps(&flyer_setup(), &model, &particles, &most_likely, &params, 1).unwrap();
    assert_eq!(rep.candidates.len(), 144);
    assert_eq!(rep.hypotheses, n);
    let jaw_dir = |c: &posegrasp_core::grasp::ranking::CandidateReport| c.candidate.pose.rotation * Vector3::y();
    let best = &rep.candidates[rep.best.unwrap()];
    // The jaws of the best grasp close along x or z, where the pose is certain (the box fits the
    // 90 mm opening both ways): it succeeds on every hypothesis.
    assert!(jaw_dir(best).y.abs() < 1e-6, "best jaws along {:?}", jaw_dir(best));
    assert!((best.score - 1.0).abs() < 1e-9, "best score {}", best.score);
    // Centred grasps closing along y succeed only on the hypotheses whose box the first jaw
    // pushes at most max_push_m (a tenth of the 45 mm stroke) back onto the centre line.
    let max_push = 0.1 * flyer_setup().hand.stroke(0);
    let mut checked = 0;
    for c in rep.candidates.iter().filter(|c| c.status == "ok" && c.candidate.offset == 0 && jaw_dir(c).y.abs() > 0.99)
    {
        assert!(c.score < 0.8, "a y-closing grasp scored {}", c.score);
        for (i, &ok) in c.outcomes.iter().enumerate() {
            let dy: f64 = -0.006 + 0.012 * i as f64 / (n - 1) as f64;
            if (dy.abs() - max_push).abs() > 6e-4 {
                assert_eq!(ok, dy.abs() < max_push, "dy = {dy}: {:?}", c.failures[i]);
                checked += 1;
            }
        }
    }
    assert!(checked > 0);
    // Scores are Eq. 7 sums of the hypotheses' weights where the grasp succeeds.
    for c in rep.candidates.iter().filter(|c| c.status == "ok") {
        let s: f64 = c.outcomes.iter().filter(|&&o| o).count() as f64 / n as f64;
        assert!((c.score - s).abs() < 1e-9);
    }
}

#[test]
fn scene_grasp_stage_reports_every_candidate_with_a_status() {
    let scene = load("box_front");
    let (rep, _, _) = run_seed(&scene, 3);
    let g = &rep.grasp;
    assert_eq!(g.candidates.len(), 144);
    let ok: Vec<_> = g.candidates.iter().filter(|c| c.status == "ok").collect();
    assert!(!ok.is_empty(), "no reachable grasp");
    for c in &g.candidates {
        assert!((0.0..=1.0 + 1e-9).contains(&c.score));
        if c.status != "ok" {
            assert_eq!(c.score, 0.0);
        }
        // Approaching from below the table is never kept.
        if c.candidate.approach[2] > 0.9 {
            assert_ne!(c.status, "ok");
        }
    }
    let best = g.best.unwrap();
    assert!(ok.iter().all(|c| c.score <= g.candidates[best].score));
}

/// Best score among kept candidates whose approach satisfies `f` (−1 when none is kept).
fn best_where(g: &posegrasp_core::grasp::GraspReport, f: impl Fn(&[f64; 3]) -> bool) -> f64 {
    g.candidates.iter().filter(|c| c.status == "ok" && f(&c.candidate.approach)).map(|c| c.score).fold(-1.0, f64::max)
}

fn top(a: &[f64; 3]) -> bool {
    a[2] < -0.9
}
fn front(a: &[f64; 3]) -> bool {
    a[0] > 0.9
}
fn horizontal(a: &[f64; 3]) -> bool {
    a[2].abs() < 0.3
}

const GRASP_SEEDS: std::ops::Range<u64> = 1..5;

#[test]
fn box_front_top_grasp_outranks_the_front_grasp() {
    let scene = load("box_front");
    let mut wins = 0;
    for seed in GRASP_SEEDS {
        let (rep, _, _) = run_seed(&scene, seed);
        let (t, f) = (best_where(&rep.grasp, top), best_where(&rep.grasp, front));
        eprintln!("box_front seed {seed}: best top {t:.3}, best front {f:.3}");
        wins += (t > f) as u32;
    }
    assert!(wins >= 3, "top beat front in only {wins}/4 runs");
}

#[test]
fn cylinder_front_best_grasp_is_from_the_side() {
    let scene = load("cylinder_front");
    let mut side = 0;
    for seed in GRASP_SEEDS {
        let (rep, _, _) = run_seed(&scene, seed);
        let g = &rep.grasp;
        let best = &g.candidates[g.best.expect("a kept grasp")];
        eprintln!(
            "cylinder_front seed {seed}: best approach {:?} score {:.3}, best top {:.3}",
            best.candidate.approach,
            best.score,
            best_where(g, top)
        );
        side += horizontal(&best.candidate.approach) as u32;
    }
    assert!(side >= 3, "side grasp best in only {side}/4 runs");
}

#[test]
fn ball_reachable_grasps_score_alike() {
    // §5.3: on a ball every direction is as good as any other, so the reachable centred grasps
    // score alike (the box's best top and front grasps differ by a factor of two). Off-centre
    // candidates can fail outright: one jaw touches long before the other (criterion (c)).
    let scene = load("ball");
    for seed in 1..=4 {
        let (rep, _, _) = run_seed(&scene, seed);
        let kept: Vec<_> = rep.grasp.candidates.iter().filter(|c| c.status == "ok").collect();
        let centred: Vec<f64> = kept.iter().filter(|c| c.candidate.offset == 0).map(|c| c.score).collect();
        assert!(!centred.is_empty(), "seed {seed}: a centred grasp is reachable");
        assert!(centred.iter().all(|&s| s > 0.3), "seed {seed}: every centred grasp succeeds often: {centred:?}");
        let scoring: Vec<f64> = kept.iter().map(|c| c.score).filter(|&s| s > 0.0).collect();
        assert!(scoring.len() >= 3, "seed {seed}: several grasps score");
        let spread =
            scoring.iter().copied().fold(f64::MIN, f64::max) - scoring.iter().copied().fold(f64::MAX, f64::min);
        assert!(spread <= 0.05, "seed {seed}: scores {scoring:?} spread by {spread:.3}");
    }
}
