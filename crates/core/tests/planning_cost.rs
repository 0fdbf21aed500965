//! The Eq. 10 cost field: values against distances the test controls, collisions as invalid
//! configurations, and the bundled scene's start versus grasp configurations.

mod common;

use common::{load, run_seed};
use nalgebra::{UnitQuaternion, Vector3};
use posegrasp_core::estimation::Particle;
use posegrasp_core::geometry::{ObjectModel, Shape};
use posegrasp_core::grasp::GraspSetup;
use posegrasp_core::math::pose;
use posegrasp_core::planning::{CostField, CostParams};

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
    use posegrasp_core::robot::collision::shape_distance;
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

/// A closed cup (outer radius `R`, inner `RI`, height `H`, floor `B` thick) of `N`-gon walls,
/// triangles counter-clockwise from outside.
fn cup(n: u32) -> posegrasp_core::geometry::TriMesh {
    const R: f64 = 0.04;
    const RI: f64 = 0.035;
    const H: f64 = 0.09;
    const B: f64 = 0.005;
    let mut v = Vec::new();
    // Rings: outer bottom, outer top, inner top, inner floor; then two centres.
    for (r, z) in [(R, 0.0), (R, H), (RI, H), (RI, B)] {
        for k in 0..n {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            v.push(Vector3::new(r * a.cos(), r * a.sin(), z));
        }
    }
    v.push(Vector3::new(0.0, 0.0, 0.0));
    v.push(Vector3::new(0.0, 0.0, B));
    let (bottom, floor) = (4 * n, 4 * n + 1);
    let mut t = Vec::new();
    let ring = |i: u32, k: u32| i * n + (k % n);
    for k in 0..n {
        // Outer wall, rim, inner wall: quads between consecutive rings, facing outward, up, inward.
        for i in 0..3 {
            let (a, b, c, d) = (ring(i, k), ring(i, k + 1), ring(i + 1, k + 1), ring(i + 1, k));
            t.push([a, b, c]);
            t.push([a, c, d]);
        }
        t.push([bottom, ring(0, k + 1), ring(0, k)]);
        t.push([floor, ring(3, k), ring(3, k + 1)]);
    }
    posegrasp_core::geometry::TriMesh::new(v, t).expect("a valid cup")
}

/// Distance from a point to the cup's solid: the cross-section in (r, z) is the wall
/// [RI, R] × [0, H] and the floor [0, R] × [0, B].
fn cup_distance(p: &Vector3<f64>) -> f64 {
    let r = p.xy().norm();
    let rect = |r0: f64, r1: f64, z0: f64, z1: f64| {
        let dr = (r0 - r).max(r - r1).max(0.0);
        let dz = (z0 - p.z).max(p.z - z1).max(0.0);
        dr.hypot(dz)
    };
    rect(0.035, 0.04, 0.0, 0.09).min(rect(0.0, 0.04, 0.0, 0.005))
}

#[test]
fn a_mesh_object_is_convex_parts_that_bound_the_distance_to_its_surface_from_below() {
    // Ground truth: the cup's distance in closed form. The parts cover the surface, so distances
    // to them are never larger than the cup's; they are smaller where a part bridges a concave
    // corner (3.9 mm at worst, in the cavity's floor–wall corner); the cavity stays open (a probe
    // inside the cup is not in collision).
    use parry3d_f64::math::Isometry;
    use parry3d_f64::shape::SharedShape;
    use posegrasp_core::robot::collision::{mesh_parts, shape_distance};
    use rand::{Rng, SeedableRng};
    let mesh = cup(96);
    let mesh = std::sync::Arc::new(mesh);
    let parts = mesh_parts(&mesh);
    let n = parts.as_compound().expect("convex parts").shapes().len();
    assert!((2..200).contains(&n), "{n} parts");
    let probe = SharedShape::ball(1e-4);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let (mut worst, mut over) = (0.0f64, 0.0f64);
    for _ in 0..3000 {
        let p =
            Vector3::new(rng.random_range(-0.07..0.07), rng.random_range(-0.07..0.07), rng.random_range(-0.03..0.12));
        let exact = (cup_distance(&p) - 1e-4).max(0.0);
        if exact <= 0.0 {
            continue;
        }
        let d = shape_distance(&Isometry::translation(p.x, p.y, p.z), &probe, &Isometry::identity(), &parts).unwrap();
        // The 96-gon lies inside the circle by R(1 − cos(π/96)) ≈ 0.02 mm.
        over = over.max(d - exact - 0.03e-3);
        worst = worst.max(exact - d);
    }
    assert!(over <= 1e-9, "a part distance exceeds the surface's by {over} m");
    assert!(worst < 5e-3, "parts stand out of the surface by up to {worst} m");
    // In the middle of the cavity, 2.5 cm from the inner wall and 4 cm above the floor.
    let mid = Isometry::translation(0.0, 0.0, 0.045);
    let d = shape_distance(&mid, &SharedShape::ball(0.01), &Isometry::identity(), &parts).unwrap();
    assert!(d > 0.015, "the cavity is filled: {d} m from a ball 2.5 cm from the wall");
    // The same mesh again is the cached decomposition.
    assert!(std::ptr::eq(
        mesh_parts(&std::sync::Arc::new(cup(96))).as_compound().unwrap(),
        mesh_parts(&mesh).as_compound().unwrap()
    ));
}

#[test]
fn a_reduced_hull_holds_the_full_hull_and_stands_out_by_at_most_its_border() {
    // Ground truth: parry's exact hull of 2,000 points on an ellipsoid (hundreds of vertices).
    use parry3d_f64::math::{Isometry, Point};
    use parry3d_f64::shape::{ConvexPolyhedron, SharedShape};
    use posegrasp_core::robot::collision::{reduced_hull, shape_distance, HULL_MAX_VERTICES};
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let pts: Vec<Point<f64>> = (0..2000)
        .map(|_| {
            let d = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                .normalize();
            Point::new(0.1 * d.x, 0.05 * d.y, 0.03 * d.z)
        })
        .collect();
    let full = ConvexPolyhedron::from_convex_hull(&pts).unwrap();
    assert!(full.points().len() > HULL_MAX_VERTICES);
    let (reduced, border) = reduced_hull(full.clone());
    assert!(border > 0.0 && border < 0.01, "border {border} m");
    for p in full.points() {
        assert!(reduced.contains_point(&Isometry::identity(), p), "a hull vertex is outside");
    }
    let full = SharedShape::new(full);
    let probe = SharedShape::ball(1e-4);
    for _ in 0..500 {
        let c = Vector3::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2));
        let at = Isometry::translation(c.x, c.y, c.z);
        let (df, dr) = (
            shape_distance(&at, &probe, &Isometry::identity(), &full).unwrap(),
            shape_distance(&at, &probe, &Isometry::identity(), &reduced).unwrap(),
        );
        assert!(dr <= df + 1e-9 && dr >= df - border - 1e-9, "{dr} vs {df} (border {border})");
    }
}
