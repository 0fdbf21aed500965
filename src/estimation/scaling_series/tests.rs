use super::*;

#[test]
fn schedule_runs_from_initial_to_terminal_radius() {
    let p = ScalingSeriesParams::default();
    let d0 = p.delta(0);
    let dn = p.delta(p.iterations);
    assert!((d0.pos - p.initial_radius_m).abs() < 1e-12);
    assert!((d0.rot - std::f64::consts::PI).abs() < 1e-12);
    assert!((dn.pos - p.final_radius_m).abs() < 1e-12);
    assert!((dn.rot.to_degrees() - 0.1).abs() < 1e-9);
}

#[test]
fn systematic_prune_keeps_heavy_particles() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let w = [0.0, 0.5, 0.0, 0.5, 0.0];
    assert_eq!(prune(&w, 5, &mut rng), vec![1, 3]);
    let flat = [0.25; 4];
    assert_eq!(prune(&flat, 4, &mut rng), vec![0, 1, 2, 3]);
    assert_eq!(prune(&flat, 2, &mut rng).len(), 2);
}

#[test]
fn even_density_cover_is_even_over_overlaps() {
    // Two identical centres: the union is one ball, so about M particles survive, not 2M.
    let c = Pose::identity();
    let delta = Delta { pos: 0.01, rot: 0.1 };
    let n: usize = (0..200).map(|it| even_density_cover(&[c, c], delta, 20, 3, it).concat().len()).sum();
    let mean = n as f64 / 200.0;
    assert!((mean - 20.0).abs() < 1.5, "mean {mean}");
}

#[test]
fn isolation_counts_orientations_without_a_neighbour_in_angle() {
    // Orientations 10° apart about z (positions far apart: only the angle counts).
    let poses: Vec<Pose> = (0..5)
        .map(|i| {
            let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), (10.0 * i as f64).to_radians());
            pose(Vector3::new(i as f64, 0.0, 0.0), q)
        })
        .collect();
    assert_eq!(isolated_fraction(&poses, 5f64.to_radians()), 1.0);
    assert_eq!(isolated_fraction(&poses, 10.5f64.to_radians()), 0.0);
    let mut pair = poses[..2].to_vec();
    pair.push(pose(Vector3::zeros(), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 1.0)));
    assert!((isolated_fraction(&pair, 10.5f64.to_radians()) - 1.0 / 3.0).abs() < 1e-12);
    assert_eq!(isolated_fraction(&poses[..1], 1.0), 0.0);
}

#[test]
fn farthest_point_subset_spreads() {
    let cloud: Vec<_> = (0..100).map(|i| Vector3::new(i as f64 * 0.001, 0.0, 0.0)).collect();
    let s = farthest_point_subset(&cloud, 3);
    assert_eq!(s.len(), 3);
    assert!(s.contains(&cloud[0]) && s.contains(&cloud[99]));
}

#[test]
fn the_search_weighs_a_prefix_and_leaves_small_clouds_alone() {
    assert_eq!(search_count(64, 20), 20);
    assert_eq!(search_count(15, 20), 15);
    assert_eq!(search_count(64, 0), 64);
    // A cloud of at most k₀ points gives the same estimate bit for bit with k₀ = 0.
    let model = ObjectModel::new(crate::geometry::Shape::Box { half: Vector3::new(0.02, 0.03, 0.04) });
    let cloud: Vec<_> =
        (0..20).map(|i| Vector3::new(0.28, -0.025 + 0.0025 * i as f64, 0.01 + 0.003 * (i % 7) as f64)).collect();
    let view = Some(Vector3::new(0.0, 0.0, 0.2));
    let on = ScalingSeriesParams { iterations: 12, ..Default::default() };
    let off = ScalingSeriesParams { search_points: 0, ..on.clone() };
    let a = scaling_series(&cloud, &model, view, &on, 3, None).unwrap();
    let b = scaling_series(&cloud, &model, view, &off, 3, None).unwrap();
    assert_eq!(a.particles, b.particles);
    assert!(a.iterations.iter().all(|it| it.points == 20));
    // Impossible values name the field and the allowed values.
    let bad = ScalingSeriesParams { search_points: 2, ..Default::default() };
    let err = bad.validate().unwrap_err().to_string();
    assert!(err.contains("filter.search_points") && err.contains("0 (off)"), "{err}");
}

#[test]
fn bad_clouds_are_rejected() {
    let model = ObjectModel::new(crate::geometry::Shape::Sphere { radius: 0.02 });
    let p = ScalingSeriesParams::default();
    let run = |c: &[Vector3<f64>]| scaling_series(c, &model, None, &p, 1, None).map(|_| ());
    assert_eq!(run(&[]), Err(EstimationError::EmptyCloud));
    assert_eq!(run(&[Vector3::zeros(), Vector3::x()]), Err(EstimationError::TooFewPoints { count: 2 }));
    assert_eq!(
        run(&[Vector3::zeros(), Vector3::new(f64::NAN, 0.0, 0.0), Vector3::x()]),
        Err(EstimationError::NonFinite { index: 1 })
    );
    assert!(matches!(run(&[Vector3::x(); 5]), Err(EstimationError::Degenerate { .. })));
    let bad = ScalingSeriesParams { iterations: 0, ..Default::default() };
    let err = scaling_series(&[Vector3::zeros(), Vector3::x(), Vector3::y()], &model, None, &bad, 1, None).unwrap_err();
    assert!(err.to_string().contains("filter.iterations"), "{err}");
}
