use super::*;
use crate::report::Chained;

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
    let err = bad.validate().unwrap_err().chained();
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

#[test]
fn the_schedule_follows_the_noise_below_the_papers_five_millimetres() {
    let paper = ScalingSeriesParams::default();
    assert_eq!(paper.tied_to_noise(), paper, "σ = 5 mm: the paper's schedule");
    let coarse = ScalingSeriesParams { noise_sigma_m: [0.01; 3], ..Default::default() };
    assert_eq!(coarse.tied_to_noise(), coarse, "above 5 mm: unchanged");
    let fine = ScalingSeriesParams { noise_sigma_m: [0.002, 0.0005, 0.001], ..Default::default() };
    let t = fine.tied_to_noise();
    // s = 0.0005 / 0.005 = 0.1: radii × 0.1, and 35·ln 10 / ln 100 = 17.5 → 18 iterations more.
    assert!((t.final_radius_m - paper.final_radius_m * 0.1).abs() < 1e-15);
    assert!((t.final_radius_deg - 0.01).abs() < 1e-12);
    assert_eq!(t.iterations, 35 + 18);
    // The shrink rate per iteration is the paper's.
    let rate = |p: &ScalingSeriesParams| (p.delta(1).pos / p.delta(0).pos).ln();
    assert!((rate(&t) - rate(&paper)).abs() < 0.01 * rate(&paper).abs());
    let off = ScalingSeriesParams { noise_schedule: false, ..fine.clone() };
    assert_eq!(off.tied_to_noise(), off);
}

#[test]
fn point_noise_is_checked_point_by_point() {
    let model = ObjectModel::new(crate::geometry::Shape::Sphere { radius: 0.03 });
    let cloud: Vec<Vector3<f64>> =
        (0..10).map(|i| Vector3::new(0.03 * (i as f64).cos(), 0.03 * (i as f64).sin(), 0.0)).collect();
    let p = ScalingSeriesParams { visibility: false, iterations: 3, ..Default::default() };
    let ok = vec![nalgebra::Matrix3::identity() * 1e-6; 10];
    let run = |c: &[nalgebra::Matrix3<f64>]| {
        scaling_series_with_noise(&cloud, Some(c), &model, None, &p, 1, None).map(|_| ())
    };
    assert!(run(&ok).is_ok());
    let mut bad = ok.clone();
    bad[4][(0, 1)] = 1e-7;
    let e = run(&bad).unwrap_err().chained();
    assert!(e.contains("point 4") && e.contains("not symmetric"), "{e}");
    let mut bad = ok.clone();
    bad[7] = -bad[7];
    assert!(run(&bad).unwrap_err().chained().contains("point 7 is not positive definite"));
    let mut bad = ok.clone();
    bad[2][(2, 2)] = f64::NAN;
    assert!(run(&bad).unwrap_err().chained().contains("point 2 has a non-finite entry"));
    let mut bad = ok.clone();
    bad[3] = nalgebra::Matrix3::identity() * 1e-14;
    let e = run(&bad).unwrap_err().chained();
    assert!(e.contains("point 3") && e.contains("[1e-6, 1] m"), "{e}");
    let e = run(&ok[..9]).unwrap_err().chained();
    assert!(e.contains("9 noise covariances for a cloud of 10 points"), "{e}");
    let tiny = ScalingSeriesParams { noise_sigma_m: [1e-7; 3], ..p.clone() };
    let e = scaling_series(&cloud, &model, None, &tiny, 1, None).unwrap_err().chained();
    assert!(e.contains("filter.noise_sigma_m[0]") && e.contains("[0.000001, 1]"), "{e}");
}

/// A thin, coarse search (2 iterations of 4 draws) rarely lands in the right basin of a box seen
/// on two faces; the global check's descents from the cube's turns of its best centre find it
/// in most runs (not all: a descent converges only from within its basin).
#[test]
fn the_global_check_finds_basins_the_search_never_visited() {
    let model = ObjectModel::new(crate::geometry::Shape::Box { half: Vector3::new(0.02, 0.03, 0.05) });
    let truth = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4));
    let view = Vector3::new(0.0, 0.0, 0.4);
    let thin = ScalingSeriesParams {
        iterations: 2,
        particles_per_neighbourhood: 4,
        noise_sigma_m: [0.001; 3],
        noise_schedule: false,
        global_starts: 0,
        polish_all_points: false,
        evidence_cap_sigma: 0.0,
        ..Default::default()
    };
    let with =
        ScalingSeriesParams { global_starts: 48, polish_all_points: true, evidence_cap_sigma: 5.0, ..thin.clone() };
    let (mut found, mut found_without) = (0, 0);
    for seed in 0..20u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let eye = truth.inverse_transform_point(&nalgebra::Point3::from(view)).coords;
        let mut cloud = Vec::new();
        while cloud.len() < 60 {
            let sp = model.shape.sample_surface(&mut rng);
            if sp.normal.dot(&(eye - sp.point)) > 0.0 {
                cloud.push((truth * nalgebra::Point3::from(sp.point)).coords);
            }
        }
        let right = |p: &ScalingSeriesParams| {
            let est = scaling_series(&cloud, &model, Some(view), p, seed, None).unwrap();
            let x = est.particles[est.most_likely].pose;
            let (e, a) = crate::analysis::pose_error(&x, &truth, &model.symmetry);
            e < 0.002 && a.to_degrees() < 2.0
        };
        found += right(&with) as usize;
        found_without += right(&thin) as usize;
    }
    assert!(found >= 14, "with the global check: {found}/20 (without: {found_without}/20)");
    assert!(found >= found_without + 10, "with {found}/20, without {found_without}/20");
}

#[test]
fn the_cube_has_24_distinct_rotations() {
    let r = cube_rotations();
    assert_eq!(r.len(), 24);
    for (i, a) in r.iter().enumerate() {
        for b in &r[i + 1..] {
            assert!(a.angle_to(b) > 1.0, "two turns coincide");
        }
        // Each maps the axes onto axes.
        let m = a.to_rotation_matrix().into_inner();
        assert!(m.iter().all(|v| v.abs() < 1e-12 || (v.abs() - 1.0).abs() < 1e-12));
    }
}

/// The largest angle (degrees) from any of `probes` to its nearest rotation of `set`: the set's
/// covering radius, estimated.
fn covering_radius_deg(set: &[UnitQuaternion<f64>], probes: &[UnitQuaternion<f64>]) -> f64 {
    probes
        .iter()
        .map(|p| set.iter().map(|q| p.angle_to(q)).fold(f64::INFINITY, f64::min))
        .fold(0.0, f64::max)
        .to_degrees()
}

#[test]
fn super_fibonacci_rotations_cover_so3_more_evenly_than_random_ones() {
    // The global check's turns beyond the cube's: n rotations whose largest gap is smaller than
    // that of n uniformly random rotations, over seeds (ground truth: a dense random probe set).
    let n = 152;
    let set = super_fibonacci(n);
    assert_eq!(set.len(), n);
    assert!(set.iter().all(|q| (q.coords.norm() - 1.0).abs() < 1e-12));
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let probes: Vec<UnitQuaternion<f64>> =
        (0..4000).map(|_| crate::math::sample_rotation_in_ball(&mut rng, std::f64::consts::PI)).collect();
    let fib = covering_radius_deg(&set, &probes);
    let random: Vec<f64> = (0..10)
        .map(|seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(100 + seed);
            let r: Vec<UnitQuaternion<f64>> =
                (0..n).map(|_| crate::math::sample_rotation_in_ball(&mut rng, std::f64::consts::PI)).collect();
            covering_radius_deg(&r, &probes)
        })
        .collect();
    let best_random = random.iter().copied().fold(f64::INFINITY, f64::min);
    eprintln!("covering radius: super-Fibonacci {fib:.1}°, random {random:.1?}");
    assert!(fib < best_random, "super-Fibonacci {fib:.1}° vs the best of 10 random sets {best_random:.1}°");
    // n balls of radius θ cover SO(3) only if n·(θ − sin θ)/π ≥ 1: θ ≥ 28.6° for n = 152.
    assert!(fib < 45.0, "covering radius {fib:.1}°");
    // Distinct: no two closer than a tenth of the mean spacing.
    let min_gap = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .map(|(i, j)| set[i].angle_to(&set[j]))
        .fold(f64::INFINITY, f64::min)
        .to_degrees();
    assert!(min_gap > 3.0, "two rotations {min_gap:.2}° apart");
}

/// `n` points drawn on the faces of `model` at `truth` that face `view`, each moved by
/// isotropic noise of σ `sigma`.
fn seen_face_cloud(
    model: &ObjectModel,
    truth: &Pose,
    view: &Vector3<f64>,
    n: usize,
    sigma: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<Vector3<f64>> {
    let eye = truth.inverse_transform_point(&nalgebra::Point3::from(*view)).coords;
    let mut cloud = Vec::with_capacity(n);
    while cloud.len() < n {
        let sp = model.shape.sample_surface(rng);
        if sp.normal.dot(&(eye - sp.point)) > 0.0 {
            let noise = Vector3::from_fn(|_, _| {
                sigma * rand_distr::Distribution::<f64>::sample(&rand_distr::StandardNormal, rng)
            });
            cloud.push((truth * nalgebra::Point3::from(sp.point)).coords + noise);
        }
    }
    cloud
}

/// A box seen on its visible faces with 1 mm of noise, with and without a fifth of the points
/// replaced by false matches spread over a cube about it: the evidence mixture estimates the
/// share of false matches (0 on the clean clouds) and the most likely pose stays on the truth.
#[test]
fn the_evidence_mixture_estimates_the_share_of_false_matches_and_keeps_the_pose() {
    use rand::Rng;
    let model = ObjectModel::new(crate::geometry::Shape::Box { half: Vector3::new(0.02, 0.03, 0.05) });
    let truth = pose(Vector3::new(0.3, 0.05, 0.05), UnitQuaternion::from_euler_angles(0.2, -0.1, 0.7));
    let view = Vector3::new(0.0, 0.0, 0.4);
    let p = ScalingSeriesParams { noise_sigma_m: [0.001; 3], ..Default::default() };
    for (rate, seeds) in [(0.0, 0..4u64), (0.2, 4..10u64)] {
        for seed in seeds {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let n = 120;
            let false_matches = (n as f64 * rate) as usize;
            let mut cloud = seen_face_cloud(&model, &truth, &view, n - false_matches, 0.001, &mut rng);
            let centre = truth.translation.vector;
            for _ in 0..false_matches {
                cloud.push(centre + Vector3::from_fn(|_, _| rng.random_range(-0.08..0.08)));
            }
            let est = scaling_series(&cloud, &model, Some(view), &p, seed, None).unwrap();
            let w = est.outlier_weight.expect("the mixture is the default evidence");
            let x = est.particles[est.most_likely].pose;
            let (e, a) = crate::analysis::pose_error(&x, &truth, &model.symmetry);
            assert!(e < 0.002 && a.to_degrees() < 2.0, "rate {rate} seed {seed}: {e} m, {}°", a.to_degrees());
            // Some false matches fall on or near the box and count as its points.
            let want = if rate == 0.0 { 0.0..=0.02 } else { 0.12..=0.22 };
            assert!(want.contains(&w), "rate {rate} seed {seed}: estimated {w}");
        }
    }
}

/// A cloud noisier than the filter is told: the residuals at the most likely pose say by how
/// much (ρ ≈ 2 for twice the noise), and the final weights at T = ρ² give a wider set than the
/// weights at T = 1; told the true noise, ρ stays 1.
#[test]
fn the_final_weights_follow_the_noise_the_residuals_show() {
    let model = ObjectModel::new(crate::geometry::Shape::Box { half: Vector3::new(0.02, 0.03, 0.05) });
    let truth = pose(Vector3::new(0.3, 0.05, 0.05), UnitQuaternion::from_euler_angles(0.2, -0.1, 0.7));
    let view = Vector3::new(0.0, 0.0, 0.4);
    let told = ScalingSeriesParams { noise_sigma_m: [0.002; 3], ..Default::default() };
    let off = ScalingSeriesParams { scale_noise_to_fit: false, ..told.clone() };
    let spread = |est: &Estimate| {
        let m = est.particles[est.most_likely].pose.translation.vector;
        est.particles.iter().map(|p| p.weight * (p.pose.translation.vector - m).norm_squared()).sum::<f64>().sqrt()
    };
    let (mut wider, mut runs) = (0, 0);
    for seed in 0..6u64 {
        for (sigma, want) in [(0.002, 1.0..=1.3), (0.004, 1.6..=2.5)] {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let cloud = seen_face_cloud(&model, &truth, &view, 60, sigma, &mut rng);
            let est = scaling_series(&cloud, &model, Some(view), &told, seed, None).unwrap();
            assert!(want.contains(&est.noise_scale), "σ {sigma} seed {seed}: ρ = {}", est.noise_scale);
            if sigma > 0.002 {
                let plain = scaling_series(&cloud, &model, Some(view), &off, seed, None).unwrap();
                assert_eq!(plain.noise_scale, 1.0);
                runs += 1;
                wider += usize::from(spread(&est) > 1.2 * spread(&plain));
            }
        }
    }
    assert!(wider >= runs - 1, "the set widened in {wider} of {runs} runs");
}
