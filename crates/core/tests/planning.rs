//! Reaching (paper §4.2): bidirectional T-RRT on Eq. 10 against RRT-Connect, over many seeded
//! runs on the bundled scenes; certified collision checks; a path that must go through a known
//! gap; clean failures.
//!
//! `POSEGRASP_PLANNING_RUNS` sets the number of seeded runs per scene (default 100).

mod common;

use common::{load, run_seed, slider_setup};
use nalgebra::{UnitQuaternion, Vector3};
use posegrasp_core::estimation::Particle;
use posegrasp_core::geometry::{ObjectModel, Shape};
use posegrasp_core::grasp::ranking::CandidateReport;
use posegrasp_core::math::pose;
use posegrasp_core::planning::{plan_reach, Algorithm, CostField, PlanningParams, PlanningReport, Search};
use posegrasp_core::scene::Scene;
use rand::SeedableRng;
use rayon::prelude::*;

fn runs() -> u64 {
    std::env::var("POSEGRASP_PLANNING_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(100)
}

/// The bundled scene's particles (its own seed), cost field and the grasp planning reaches for
/// (the best-ranked one whose straight approach is free).
fn problem(name: &str) -> (Scene, CostField, CandidateReport) {
    let scene = load(name);
    let (rep, est, _) = run_seed(&scene, scene.file.seed);
    let field = CostField::new(&scene.grasp_setup, &scene.model, &est.particles, &scene.file.planning.cost).unwrap();
    let (chosen, _) = posegrasp_core::planning::choose_grasp(&field, &rep.grasp, &scene.file.planning);
    let best = rep.grasp.candidates[chosen.expect("a kept grasp has a free approach")].clone();
    (scene, field, best)
}

/// Checks a successful plan: starts at the start, ends at the grasp, and is collision-free at a
/// joint step of 2 mrad (everything before the pre-grasp; the obstacles on the approach).
fn check_path(field: &CostField, params: &PlanningParams, grasp: &CandidateReport, r: &PlanningReport) {
    let s = field.setup();
    let search = Search::new(field, &params.search, Algorithm::BiTrrt);
    let p = &r.result.path;
    assert!(r.result.min_self_distance_m > 0.0, "the robot touches itself");
    let start = s.chain.values(&s.start);
    assert_eq!(p[0], start, "the path starts at the start");
    assert_eq!(p.last().unwrap(), grasp.ik.as_ref().unwrap(), "the path ends at the grasp");
    for (k, w) in p.windows(2).enumerate() {
        let n = (w[0].iter().zip(&w[1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / 0.002).ceil() as usize;
        for i in 0..=n.max(1) {
            let t = i as f64 / n.max(1) as f64;
            let x: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + t * (b - a)).collect();
            if k < r.result.approach_start {
                assert!(search.evaluate(&x).is_some(), "collision at segment {k}, t = {t}");
            } else {
                assert!(field.obstacle_clearance(&search.full(&x)) > 0.0, "approach hits an obstacle at {k}");
            }
        }
    }
}

fn hundred_runs(name: &str) {
    let (_, field, best) = problem(name);
    let params = PlanningParams { baseline: false, ..load(name).file.planning };
    let results: Vec<PlanningReport> =
        (0..runs()).into_par_iter().map(|seed| plan_reach(&field, &best, &params, seed).unwrap()).collect();
    let ok: Vec<&PlanningReport> = results.iter().filter(|r| r.result.success).collect();
    let mut times: Vec<f64> = results.iter().map(|r| r.result.wall_ms).collect();
    times.sort_by(f64::total_cmp);
    eprintln!(
        "{name}: {}/{} succeeded; median {:.0} ms, 90th percentile {:.0} ms; failures: {:?}",
        ok.len(),
        results.len(),
        times[times.len() / 2],
        times[times.len() * 9 / 10],
        results.iter().filter_map(|r| r.result.reason.clone()).collect::<Vec<_>>()
    );
    assert!(ok.len() as f64 >= 0.97 * results.len() as f64, "{name}: {} of {} runs succeeded", ok.len(), results.len());
    for r in ok {
        check_path(&field, &params, &best, r);
    }
}

#[test]
fn box_scene_plans_in_97_of_100_runs_collision_free() {
    hundred_runs("box_front");
}

#[test]
fn cylinder_scene_plans_in_97_of_100_runs_collision_free() {
    hundred_runs("cylinder_front");
}

#[test]
fn trrt_keeps_farther_from_the_object_and_costs_less_than_rrt_connect() {
    for name in ["box_front", "cylinder_front"] {
        let (_, field, best) = problem(name);
        let params = load(name).file.planning;
        let n = runs().min(30);
        let rs: Vec<PlanningReport> =
            (0..n).into_par_iter().map(|seed| plan_reach(&field, &best, &params, 1000 + seed).unwrap()).collect();
        let pairs: Vec<(&_, &_)> = rs
            .iter()
            .filter_map(|r| r.baseline.as_ref().filter(|b| b.success && r.result.success).map(|b| (&r.result, b)))
            .collect();
        assert!(pairs.len() as u64 >= n - 2, "{name}: both planners succeed");
        let mean =
            |f: &dyn Fn(&(&posegrasp_core::planning::PathReport, &posegrasp_core::planning::PathReport)) -> f64| {
                pairs.iter().map(f).sum::<f64>() / pairs.len() as f64
            };
        let (ct, cb) = (mean(&|p| p.0.min_object_clearance_m), mean(&|p| p.1.min_object_clearance_m));
        let (it, ib) = (mean(&|p| p.0.integral_cost), mean(&|p| p.1.integral_cost));
        let (mt, mb) = (mean(&|p| p.0.max_cost), mean(&|p| p.1.max_cost));
        eprintln!(
            "{name}: mean min clearance to the hypotheses T-RRT {:.1} mm vs RRT-Connect {:.1} mm; \
             integral cost {it:.1} vs {ib:.1}; max cost {mt:.1} vs {mb:.1}",
            ct * 1e3,
            cb * 1e3
        );
        assert!(ct > cb, "{name}: T-RRT keeps farther from the object");
        assert!(it < ib, "{name}: T-RRT has the lower integral cost");
    }
}

#[test]
fn a_grasp_whose_approach_rises_through_the_table_is_passed_over() {
    use posegrasp_core::planning::{choose_grasp, plan_ranked, ranked};
    let scene = load("box_front");
    let (rep, est, _) = run_seed(&scene, scene.file.seed);
    let params = PlanningParams { baseline: false, ..scene.file.planning.clone() };
    let field = CostField::new(&scene.grasp_setup, &scene.model, &est.particles, &params.cost).unwrap();
    let mut grasp = rep.grasp.clone();
    let order = ranked(&grasp);
    assert_eq!(order.first().copied(), grasp.best, "the ranking starts with the best-scored grasp");
    assert!(order.windows(2).all(|w| grasp.candidates[w[0]].score >= grasp.candidates[w[1]].score));
    let top = order[0];
    // Approaching upwards puts the pre-grasp 10 cm under the grasp, below the table top.
    grasp.candidates[top].candidate.approach = [0.0, 0.0, 1.0];
    let (chosen, passed) = choose_grasp(&field, &grasp, &params);
    let chosen = chosen.expect("another grasp has a free approach");
    assert_eq!(passed.first().map(|p| p.candidate), Some(top), "the broken grasp is passed over first");
    assert!(!passed.iter().any(|p| p.candidate == chosen));
    let rank = |k: usize| order.iter().position(|&o| o == k).unwrap();
    assert!(passed.iter().all(|p| rank(p.candidate) < rank(chosen)), "only better-ranked grasps are passed over");
    let r = plan_ranked(&field, &grasp, &params, 1).unwrap();
    assert_eq!(r.grasp_candidate, Some(chosen));
    assert!(r.result.success, "{:?}", r.result.reason);
    assert_eq!(r.result.path.last(), grasp.candidates[chosen].ik.as_ref(), "the path ends at the chosen grasp");
    // Unbroken, the grasps passed over are exactly those ranked before the one planned to (none
    // when the best-scored grasp can be approached).
    let plain = plan_ranked(&field, &rep.grasp, &params, 1).unwrap();
    let planned = plain.grasp_candidate.expect("the unbroken scene has a reachable grasp");
    let skipped: Vec<usize> = plain.passed_over.iter().map(|p| p.candidate).collect();
    assert_eq!(skipped, order[..rank(planned)].to_vec());
    assert!(plain.result.success, "{:?}", plain.result.reason);
}

#[test]
fn same_seed_same_path() {
    let (_, field, best) = problem("box_front");
    let params = load("box_front").file.planning;
    let a = plan_reach(&field, &best, &params, 3).unwrap();
    let b = plan_reach(&field, &best, &params, 3).unwrap();
    assert_eq!(a.result.path, b.result.path);
    // One `wall_ms` per path (T-RRT, flattened, and the baseline), the stage's own under another key.
    let json = serde_json::to_string(&a).unwrap();
    assert_eq!(json.matches("\"wall_ms\"").count(), 2, "duplicate keys in the planning report");
    assert_eq!(json.matches("\"stage_wall_ms\"").count(), 1);
    assert_eq!(a.baseline.unwrap().path, b.baseline.unwrap().path);
}

/// The slider's gripper hangs 10 cm above the table: the configuration is its position.
fn wall_field() -> CostField {
    let setup = slider_setup();
    let ball = ObjectModel::new(Shape::Sphere { radius: 0.02 });
    let far =
        Particle { pose: pose(Vector3::new(1.5, 1.5, 0.02), UnitQuaternion::identity()), weight: 1.0, potential: 0.0 };
    let mut field = CostField::new(&setup, &ball, &[far], &Default::default()).unwrap();
    // A wall 2 mm thick across x = 0, from y = −2 to y = 0.3 and from the table up to z = 2.
    let wall = ObjectModel::new(Shape::Box { half: Vector3::new(0.001, 1.15, 1.0) });
    field.add_obstacle(wall, pose(Vector3::new(0.0, -0.85, 1.0), UnitQuaternion::identity()));
    field
}

#[test]
fn certified_segments_never_cross_a_thin_wall() {
    let field = wall_field();
    let params = PlanningParams::default();
    let search = Search::new(&field, &params.search, Algorithm::BiTrrt);
    let (a, b) = (vec![-0.3, 0.0, 0.3], vec![0.3, 0.0, 0.3]);
    let (ca, cb) = (field.clearance(&search.full(&a), f64::INFINITY), field.clearance(&search.full(&b), f64::INFINITY));
    assert!(ca > 0.1 && cb > 0.1, "both ends are free ({ca}, {cb})");
    assert!(!search.segment_free(&a, ca, &b, cb), "the segment through the wall is not certified");
    let (c, d) = (vec![-0.3, 0.6, 0.3], vec![0.3, 0.6, 0.3]);
    let (cc, cd) = (field.clearance(&search.full(&c), f64::INFINITY), field.clearance(&search.full(&d), f64::INFINITY));
    assert!(search.segment_free(&c, cc, &d, cd), "past the wall's end the segment is free");
}

#[test]
fn both_planners_go_around_a_wall_through_the_known_gap() {
    let field = wall_field();
    let params = PlanningParams::default();
    for algorithm in [Algorithm::BiTrrt, Algorithm::RrtConnect] {
        for seed in 0..10 {
            let mut search = Search::new(&field, &params.search, algorithm);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let r = search.run(&[-0.3, 0.0, 0.3], &[0.3, 0.0, 0.3], &mut rng);
            assert!(r.success, "{algorithm:?} seed {seed}: {:?}", r.reason);
            // Where the path crosses x = 0 it must be past the wall's end (y > 0.3 + the hand).
            let crossing = r.path.windows(2).find(|w| w[0][0] < 0.0 && w[1][0] >= 0.0).expect("it crosses");
            let t = -crossing[0][0] / (crossing[1][0] - crossing[0][0]);
            let y = crossing[0][1] + t * (crossing[1][1] - crossing[0][1]);
            assert!(y > 0.3, "{algorithm:?} seed {seed}: crosses the wall plane at y = {y}");
        }
    }
}

#[test]
fn unreachable_or_colliding_goals_fail_with_the_reason() {
    let (_, field, best) = problem("box_front");
    let params = load("box_front").file.planning;
    // A candidate that IK could not reach.
    let mut dropped = best.clone();
    dropped.status = posegrasp_core::grasp::ranking::GraspStatus::Dropped("unreachable: no configuration".into());
    dropped.ik = None;
    let r = plan_reach(&field, &dropped, &params, 1).unwrap();
    assert!(!r.result.success);
    assert!(r.result.reason.as_deref().unwrap().contains("cannot be reached"), "{:?}", r.result.reason);
    // A hand pose half a metre from the arm's configuration: the approach cannot be built.
    let mut far = best.clone();
    far.candidate.pose.translation.vector += Vector3::new(0.5, 0.0, 0.5);
    let r = plan_reach(&field, &far, &params, 1).unwrap();
    assert!(!r.result.success);
    assert!(r.result.reason.as_deref().unwrap().contains("IK fails"), "{:?}", r.result.reason);
    // An obstacle where the pre-grasp is: the approach or the goal collides.
    let mut blocked = field.clone();
    let dir = Vector3::from(best.candidate.approach);
    let pre = best.candidate.pose.translation.vector - dir * params.pregrasp_distance_m;
    blocked.add_obstacle(ObjectModel::new(Shape::Sphere { radius: 0.03 }), pose(pre, UnitQuaternion::identity()));
    let r = plan_reach(&blocked, &best, &params, 1).unwrap();
    assert!(!r.result.success);
    assert!(r.result.reason.as_deref().unwrap().contains("collides"), "{:?}", r.result.reason);
    // A search whose goal is in collision says so.
    let search_params = params.search.clone();
    let mut search = Search::new(&blocked, &search_params, Algorithm::BiTrrt);
    let s = blocked.setup();
    let start = s.chain.values(&s.start);
    let pregrasp = plan_reach(&field, &best, &params, 1).unwrap().pregrasp.unwrap();
    let r = search.run(&start, &pregrasp, &mut rand_chacha::ChaCha8Rng::seed_from_u64(0));
    assert!(!r.success);
    assert_eq!(r.reason.as_deref(), Some("the goal configuration is in collision"));
}

#[test]
fn the_hand_driven_into_the_chest_is_a_self_collision() {
    use nalgebra::Point3;
    use posegrasp_core::robot::{solve_ik, IkParams};
    let (_, field, _) = problem("box_front");
    let s = field.setup();
    assert!(field.self_collision_pairs() > 0);
    let d = field.distances(&s.start);
    assert!(d.own > 0.01 && d.own.is_finite(), "start self-distance {}", d.own);
    // The palm driven (position only, the arm alone so that the chest stays put) to a point
    // 1 cm inside the front of the chest's collision box (0.11 × 0.2 × 0.18 m about (0, 0, 0.09)
    // in the chest frame). The gripper's base box holds the palm origin (on its face), so it
    // then overlaps the chest.
    let robot = &s.robot;
    let chest = robot.link_index("chest").unwrap();
    let arm = robot.chain("chest", &robot.links[s.chain.tip].name).unwrap();
    let ik = IkParams { restarts: 30, orientation_scale_m: 1e-4, rotation_tolerance_deg: 180.0, ..Default::default() };
    let chest_pose = robot.forward(&s.base, &s.start)[chest];
    let r = [Point3::new(0.045, -0.05, 0.09), Point3::new(0.045, -0.08, 0.12), Point3::new(0.045, -0.02, 0.05)]
        .into_iter()
        .map(|p| {
            let goal = pose((chest_pose * p).coords, UnitQuaternion::identity());
            solve_ik(robot, &arm, &s.base, &s.mount, &goal, &s.start, &ik, 3).unwrap()
        })
        .find(|r| r.success)
        .expect("IK puts the palm on the chest");
    let poses = robot.forward(&s.base, &r.q);
    let palm = (poses[s.chain.tip] * s.mount).translation.vector;
    let local = poses[chest].inverse_transform_point(&Point3::from(palm));
    let depth = (0.055 - local.x.abs()).min(0.1 - local.y.abs()).min(0.09 - (local.z - 0.09).abs());
    assert!(depth > 0.009, "palm {local:?} only {depth} m inside the chest");
    let d = field.distances(&r.q);
    assert_eq!(d.own, 0.0, "hand inside the chest, yet {} m apart", d.own);
    assert!(field.cost(&r.q).is_none(), "a self-colliding configuration has no cost");
    assert_eq!(field.clearance(&r.q, f64::INFINITY), 0.0);
}
