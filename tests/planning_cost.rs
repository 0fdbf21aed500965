//! The Eq. 10 cost field: values against distances the test controls, collisions as invalid
//! configurations, and the bundled scene's start versus grasp configurations.

mod common;

use common::{load, run_seed};
use nalgebra::{UnitQuaternion, Vector3};
use posegrasp::estimation::Particle;
use posegrasp::geometry::{ObjectModel, Shape};
use posegrasp::grasp::GraspSetup;
use posegrasp::math::pose;
use posegrasp::planning::{CostField, CostParams};

fn setup() -> GraspSetup {
    common::slider_setup()
}

fn at(x: f64, y: f64, z: f64) -> Vec<f64> {
    vec![x, y, z]
}

#[test]
fn cost_follows_equation_10_and_collisions_are_invalid() {
    let ball = ObjectModel::new(Shape::Sphere { radius: 0.03 });
    let particles = vec![
        Particle { pose: pose(Vector3::new(0.3, 0.0, 0.03), UnitQuaternion::identity()), weight: 0.25, potential: 0.0 },
        Particle { pose: pose(Vector3::new(0.3, 0.2, 0.03), UnitQuaternion::identity()), weight: 0.75, potential: 0.0 },
    ];
    let params = CostParams { weight_share: 1.0, ..Default::default() };
    let field = CostField::new(&setup(), &ball, &particles, &params).unwrap();
    assert_eq!(field.hypotheses.len(), 2);
    // High above the table, far from both hypotheses.
    let far = at(-0.3, 0.0, 0.4);
    let d = field.distances(&far);
    let c = field.cost_of(&d).unwrap();
    // Hypotheses come heaviest first.
    assert!((field.hypotheses[0].weight - 0.75).abs() < 1e-12);
    let by_hand = (0.75 / d.hypotheses[0] + 0.25 / d.hypotheses[1]).max(1.0 / d.obstacles[0]);
    assert!((c - by_hand).abs() < 1e-12);
    // Closer to the heavier hypothesis: the cost grows.
    let near = at(0.3, 0.2, 0.2);
    assert!(field.cost(&near).unwrap() > c);
    // The gripper's lowest points are 6.5 cm below its frame (pads): at z = 0.03 they are inside
    // the table. Over the ball, the open jaws straddle it at z = 0.1, but at z = 0.07 the palm
    // (2 cm thick) dips into the ball's top.
    assert!(field.cost(&at(-0.5, 0.5, 0.03)).is_none(), "hand in the table must be invalid");
    assert!(field.cost(&at(0.3, 0.0, 0.1)).is_some(), "open jaws around the ball are free");
    assert!(field.cost(&at(0.3, 0.0, 0.07)).is_none(), "palm in the object must be invalid");
    // Over the lighter hypothesis only.
    let over_light = field.distances(&at(0.3, 0.0, 0.2));
    let over_heavy = field.distances(&at(0.3, 0.2, 0.2));
    assert!(over_light.hypotheses[1] < over_light.hypotheses[0]);
    assert!(
        field.cost_of(&over_heavy).unwrap() > field.cost_of(&over_light).unwrap(),
        "the heavier hypothesis weighs more"
    );
}

#[test]
fn bundled_scene_start_is_free_and_the_grasp_is_costlier() {
    let scene = load("box_front");
    let (rep, est, _) = run_seed(&scene, 1);
    let field = CostField::new(&scene.grasp_setup, &scene.model, &est.particles, &CostParams::default()).unwrap();
    let start_cost = field.cost(&scene.grasp_setup.start).expect("the start configuration is collision-free");
    let best = &rep.grasp.candidates[rep.grasp.best.unwrap()];
    let s = &scene.grasp_setup;
    let q = s.chain.configuration(&s.robot, &s.start, best.ik.as_ref().unwrap());
    let d = field.distances(&q);
    let nearest = d.hypotheses.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(nearest < 0.02, "at the grasp the hand is near the object ({nearest} m)");
    if let Some(c) = field.cost_of(&d) {
        assert!(c > start_cost, "grasp cost {c} vs start {start_cost}");
    }
}

#[test]
fn exact_distances_between_boxes_with_parallel_axes() {
    // Ground truth: for axis-aligned boxes the distance is the norm of the per-axis gaps.
    use parry3d_f64::math::Isometry;
    use parry3d_f64::shape::{Cuboid, SharedShape};
    use posegrasp::robot::collision::shape_distance;
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut v = |lo: f64, hi: f64| -> [f64; 3] { std::array::from_fn(|_| rng.random_range(lo..hi)) };
    for _ in 0..2000 {
        let (h1, h2, c1, c2) = (v(0.001, 0.5), v(0.001, 0.5), v(-1.0, 1.0), v(-1.0, 1.0));
        let exact = (0..3).map(|k| ((c1[k] - c2[k]).abs() - h1[k] - h2[k]).max(0.0).powi(2)).sum::<f64>().sqrt();
        let (s1, s2) = (SharedShape::new(Cuboid::new(h1.into())), SharedShape::new(Cuboid::new(h2.into())));
        let at = |c: [f64; 3]| Isometry::translation(c[0], c[1], c[2]);
        let d = shape_distance(&at(c1), &s1, &at(c2), &s2).unwrap();
        assert!((d - exact).abs() < 1e-9, "{d} vs {exact}");
    }
}
