use super::*;
use crate::math::{pose, sample_in_neighbourhood, Delta};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn blob(centre: Pose, n: usize, seed: u64, weight: f64) -> Vec<Particle> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| Particle {
            pose: sample_in_neighbourhood(&mut rng, &centre, Delta { pos: 0.003, rot: 0.05 }),
            weight,
            potential: 0.0,
        })
        .collect()
}

#[test]
fn symmetric_clusters_merge_and_distinct_ones_do_not() {
    let base = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::identity());
    let flip = base * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let mut ps = blob(base, 300, 1, 2.0);
    ps.extend(blob(flip, 200, 2, 2.0));
    let total: f64 = ps.iter().map(|p| p.weight).sum();
    ps.iter_mut().for_each(|p| p.weight /= total);
    let a = analyse(&ps, &Symmetry::cylinder_like(), &AnalysisParams::default()).unwrap();
    assert!(a.clusters.len() >= 2);
    assert_eq!(a.main_particles.len(), 500, "flipped cluster merged");
    assert!(a.verdict.ambiguous_weight < 1e-12);
    // Without symmetry (a general mesh) the two stay apart and the estimate is ambiguous.
    let b = analyse(&ps, &Symmetry::none(), &AnalysisParams::default()).unwrap();
    assert_eq!(b.main_particles.len(), 300);
    assert!(!b.verdict.confident);
    assert!((b.verdict.ambiguous_weight - 0.4).abs() < 1e-9);
}

#[test]
fn tight_set_is_confident_and_wide_one_is_not() {
    let base = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::identity());
    let mut ps = blob(base, 400, 3, 1.0 / 400.0);
    let a = analyse(&ps, &Symmetry::none(), &AnalysisParams::default()).unwrap();
    assert!(a.verdict.confident, "{:?}", a.verdict);
    assert!((a.mean.translation.vector - base.translation.vector).norm() < 1e-3);
    // Stretch positions along y by ×10: std ≈ 10 × 3 mm / √5 ≈ 13 mm > 1 cm.
    for p in &mut ps {
        let v = p.pose.translation.vector - base.translation.vector;
        p.pose.translation.vector = base.translation.vector + Vector3::new(v.x, 10.0 * v.y, v.z);
    }
    let b = analyse(&ps, &Symmetry::none(), &AnalysisParams::default()).unwrap();
    assert!(!b.verdict.confident);
    assert!(b.principal_axes.position.axes[0].y.abs() > 0.99);
}

#[test]
fn loose_main_axis_tight_second_axis_is_a_grasp_as_in_the_paper() {
    // Orientation σ ≈ 30° about z (the face normal, say) and ≈ 3° about x: §3.3's rule.
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    use rand_distr::{Distribution, Normal};
    let (a, b) = (Normal::new(0.0, 30f64.to_radians()).unwrap(), Normal::new(0.0, 3f64.to_radians()).unwrap());
    let centre = Vector3::new(0.3, 0.0, 0.05);
    let ps: Vec<Particle> = (0..2000)
        .map(|_| {
            let q = UnitQuaternion::from_scaled_axis(Vector3::new(b.sample(&mut rng), 0.0, a.sample(&mut rng)));
            let dp = Vector3::new(rng.random_range(-0.004..0.004), rng.random_range(-0.004..0.004), 0.0);
            Particle { pose: pose(centre + dp, q), weight: 1.0 / 2000.0, potential: 0.0 }
        })
        .collect();
    use rand::Rng;
    let an = analyse(&ps, &Symmetry::none(), &AnalysisParams::default()).unwrap();
    let v = &an.verdict;
    assert!((v.rotation_std_1_deg - 30.0).abs() < 3.0 && (v.rotation_std_2_deg - 3.0).abs() < 0.5, "{v:?}");
    assert_eq!(v.decision, Decision::Grasp, "{v:?}");
    // A user-set limit on the main axis still applies.
    let strict = AnalysisParams { max_rotation_std_1_deg: Some(20.0), ..Default::default() };
    let an = analyse(&ps, &Symmetry::none(), &strict).unwrap();
    assert_eq!(an.verdict.decision, Decision::ObserveAgain);
    assert!(an.verdict.reasons[0].contains("1st axis"), "{:?}", an.verdict.reasons);
}

#[test]
fn trimmed_chi2_mean_matches_its_closed_form_values() {
    assert!((trimmed_chi2_1_mean(1.0) - 1.0).abs() < 1e-6);
    assert!((trimmed_chi2_1_mean(0.8) - 0.437725).abs() < 1e-5);
    // Monte Carlo check at f = 0.5.
    use rand_distr::{Distribution, StandardNormal};
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut x: Vec<f64> = (0..200_000)
        .map(|_| {
            let z: f64 = StandardNormal.sample(&mut rng);
            z * z
        })
        .collect();
    x.sort_by(f64::total_cmp);
    let mc = x[..100_000].iter().sum::<f64>() / 100_000.0;
    assert!((trimmed_chi2_1_mean(0.5) - mc).abs() < 0.003, "{mc}");
}

#[test]
fn a_bad_fit_turns_the_verdict_to_no_fit_with_the_reason() {
    let base = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::identity());
    let ps = blob(base, 400, 3, 1.0 / 400.0);
    let p = AnalysisParams::default();
    let mut an = analyse(&ps, &Symmetry::none(), &p).unwrap();
    assert_eq!(an.verdict.decision, Decision::Grasp);
    // Terms as the noise model predicts: stays a grasp.
    let good = fit_check(&[0.1, 0.3, 0.5, 1.2, 0.02, 0.7, 2.5, 0.4, 0.9, 0.05], 8, 0.8, [0.005; 3], 0.05, 0.06);
    apply_fit(&mut an.verdict, good, &p);
    assert_eq!(an.verdict.decision, Decision::Grasp, "{good:?}");
    // A cloud 1000 times larger than the model, residuals far beyond the noise.
    let bad = fit_check(&[4e4; 10], 8, 0.8, [0.005; 3], 60.0, 0.06);
    apply_fit(&mut an.verdict, bad, &p);
    assert_eq!(an.verdict.decision, Decision::NoFit);
    let r = an.verdict.reasons.last().unwrap();
    assert!(r.contains("1000× larger") && r.contains("millimetres"), "{r}");
}

#[test]
fn twist_about_cylinder_axis_is_flagged() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    use rand::Rng;
    let ps: Vec<Particle> = (0..500)
        .map(|_| {
            let twist = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rng.random_range(-1.0..1.0));
            Particle { pose: pose(Vector3::new(0.3, 0.0, 0.05), twist), weight: 1.0 / 500.0, potential: 0.0 }
        })
        .collect();
    let a = analyse(&ps, &Symmetry::cylinder_like(), &AnalysisParams::default()).unwrap();
    assert!(a.principal_axes.orientation_is_symmetry_axis[0]);
    assert!(a.principal_axes.orientation.axes[0].z.abs() > 0.99);
    assert!(a.verdict.rotation_std_1_deg < 1.0, "twist must not count: {:?}", a.verdict);
    assert!(a.verdict.confident);
}

#[test]
fn a_competing_mode_within_the_margin_makes_the_verdict_observe_again_and_is_listed() {
    let base = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::identity());
    let ps = blob(base, 400, 3, 1.0 / 400.0);
    let params = AnalysisParams::default();
    let grasp = analyse(&ps, &Symmetry::none(), &params).unwrap().verdict;
    assert_eq!(grasp.decision, Decision::Grasp);
    // The object flipped about x, 40 mm off, and a mode 5 mm / 3° off (the same basin).
    let flip =
        pose(Vector3::new(0.3, 0.04, 0.05), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    let near = pose(Vector3::new(0.305, 0.0, 0.05), UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.05));
    let u_ml = 40.0;
    let verdict_with = |gap: f64, sym: &Symmetry| {
        let mut v = grasp.clone();
        apply_competing_modes(&mut v, &base, u_ml, &[(near, u_ml + 0.5), (flip, u_ml + gap)], sym, &params);
        v
    };
    // ΔU = 2: a likelihood ratio of e⁻¹, within 2·ln 100.
    let v = verdict_with(2.0, &Symmetry::none());
    assert_eq!(v.decision, Decision::ObserveAgain);
    assert!(v.reasons.iter().any(|r| r.contains("competing mode 40 mm and 180°")), "{:?}", v.reasons);
    assert_eq!(v.competing_modes.len(), 1, "the near mode belongs to the main basin");
    assert!((v.competing_modes[0].likelihood_ratio - (-1.0f64).exp()).abs() < 1e-12);
    assert!((v.competing_modes[0].distance_m - 0.04).abs() < 1e-12);
    // Beyond the margin it is listed but the verdict stands; beyond 2·ln 1000 it is not listed.
    let v = verdict_with(11.0, &Symmetry::none());
    assert_eq!((v.decision, v.competing_modes.len()), (Decision::Grasp, 1));
    let v = verdict_with(14.0, &Symmetry::none());
    assert_eq!((v.decision, v.competing_modes.len()), (Decision::Grasp, 0));
    // A better mode the search left behind is said as such.
    let v = verdict_with(-3.0, &Symmetry::none());
    assert!(v.reasons.iter().any(|r| r.contains("explains the cloud better")), "{:?}", v.reasons);
    // A mode that a declared symmetry relates to the most likely pose competes with nothing: a
    // cylinder-like object's flip about x, at the same place.
    let same_place = pose(base.translation.vector, flip.rotation);
    let mut v = grasp.clone();
    apply_competing_modes(&mut v, &base, u_ml, &[(same_place, u_ml)], &Symmetry::cylinder_like(), &params);
    assert_eq!((v.decision, v.competing_modes.len()), (Decision::Grasp, 0));
    // A no_fit stays a no_fit.
    let mut v = grasp.clone();
    v.decision = Decision::NoFit;
    apply_competing_modes(&mut v, &base, u_ml, &[(flip, u_ml)], &Symmetry::none(), &params);
    assert_eq!(v.decision, Decision::NoFit);
}
