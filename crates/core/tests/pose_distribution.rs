//! The paper's §3 / §5.3 pose-distribution results on the bundled scenes, measured over seeded
//! runs against the true pose each scene constructs.

mod common;

use common::{load, run_seed};
use nalgebra::Vector3;
use posegrasp_core::estimation::measurement::PointNoise;
use posegrasp_core::estimation::Estimate;
use posegrasp_core::pipeline::RunReport;
use posegrasp_core::scene::Scene;

const SEEDS: std::ops::Range<u64> = 100..120;

/// Whether the filter found a hypothesis at least as good as the truth (within 1 unit of
/// potential), the truth's potential measured on the measurements the run used with the noise
/// the filter weighed them with (each point's own covariance, or the common σ).
fn found_optimum(scene: &Scene, rep: &RunReport, est: &Estimate) -> bool {
    let mut s = scene.clone();
    s.file.seed = rep.seed;
    let mut state = posegrasp_core::pipeline::RunState::new(s);
    state.run_until(posegrasp_core::pipeline::Stage::Cloud, &Default::default()).unwrap();
    let set = state.cloud.as_ref().unwrap().first();
    let noise: Option<Vec<PointNoise>> = match (&est.noise, &set.covariance) {
        (posegrasp_core::estimation::scaling_series::NoiseModel::PerPoint { .. }, Some(c)) => Some(
            est.points_used
                .iter()
                .map(|p| PointNoise::new(c[set.points.iter().position(|q| q == p).expect("a used point is measured")]))
                .collect(),
        ),
        _ => None,
    };
    let mm = posegrasp_core::estimation::MeasurementModel::new(
        &scene.model,
        &est.points_used,
        Some(scene.rig.viewpoint()),
        scene.file.filter.noise_sigma_m,
        scene.file.filter.inlier_fraction,
    )
    .with_point_noise(noise.as_deref());
    let truth_u = mm.potential(&scene.true_pose, &mut Default::default());
    est.particles[est.most_likely].potential <= truth_u + 1.0
}

/// `scene` with the paper's common noise (σ = 5 mm for every point), for the claims and
/// mechanisms measured under it.
fn with_common_noise(mut scene: Scene) -> Scene {
    scene.file.filter.noise_model = posegrasp_core::estimation::scaling_series::NoiseChoice::Common;
    scene
}

#[test]
fn box_front_mean_is_accurate_and_spread_lies_in_the_front_face() {
    let scene = load("box_front");
    let view_centre = scene.rig.viewpoint();
    let (mut pos_ok, mut rot_ok, mut support, mut aniso, mut optimum) = (0, 0, 0, 0, 0);
    for seed in SEEDS {
        let (rep, est, an) = run_seed(&scene, seed);
        let e = &rep.evaluation;
        pos_ok += (e.mean_position_error_m < 0.01) as u32;
        rot_ok += (e.mean_rotation_error_deg < 15.0) as u32;
        // The truth lies inside the support of the particle set: some particle is within 5 mm and
        // 10° of it (modulo the box's symmetries).
        support += (e.nearest_particle_position_m < 0.005 && e.nearest_particle_rotation_deg < 10.0) as u32;
        // Fig. 2: the particles spread in the plane of the front face, so the axis of least
        // positional spread is close to the viewing direction.
        let view = (scene.true_pose.translation.vector - view_centre).normalize();
        let smallest = an.principal_axes.position.axes[2];
        aniso += (smallest.dot(&view).abs().acos().to_degrees() < 30.0) as u32;
        assert!(
            an.principal_axes.position.std[0] > 2.0 * an.principal_axes.position.std[2],
            "seed {seed}: no anisotropy"
        );
        // The filter finds a hypothesis at least as good as the truth (within 1 unit of potential).
        optimum += found_optimum(&scene, &rep, &est) as u32;
        let wsum: f64 = est.particles.iter().map(|p| p.weight).sum();
        assert!((wsum - 1.0).abs() < 1e-9);
    }
    eprintln!("box_front over 20 seeds: mean within 1 cm {pos_ok}, rotation within 15° {rot_ok}, truth in support {support}, small axis within 30° of view {aniso}, optimum found {optimum}");
    assert!(pos_ok >= 14, "mean within 1 cm in only {pos_ok}/20 runs");
    assert!(rot_ok >= 11, "rotation within 15° in only {rot_ok}/20 runs");
    assert!(support >= 12, "truth inside the support in only {support}/20 runs");
    assert!(aniso >= 18, "smallest axis near the viewing direction in only {aniso}/20 runs");
    assert!(optimum >= 18, "optimum found in only {optimum}/20 runs");
}

#[test]
fn cylinder_front_spreads_along_its_axis_and_merges_the_flipped_cluster() {
    let scene = load("cylinder_front");
    let true_axis = scene.true_pose.rotation * Vector3::z();
    let (mut along_axis, mut flip_merged, mut sym_flagged) = (0, 0, 0);
    for seed in SEEDS {
        let (_, _, an) = run_seed(&scene, seed);
        let pa = &an.principal_axes;
        along_axis += (pa.position.axes[0].dot(&true_axis).abs() > 30f64.to_radians().cos()) as u32;
        // A cluster whose axis points the other way was merged into the representative.
        let rep = &an.clusters[an.main_cluster];
        let rep_axis = rep.mean.rotation * Vector3::z();
        flip_merged += an
            .clusters
            .iter()
            .any(|c| c.merged_into == an.main_cluster && (c.mean.rotation * Vector3::z()).dot(&rep_axis) < -0.9)
            as u32;
        // The largest orientation spread is the twist about the axis, flagged as a symmetry.
        sym_flagged +=
            (pa.orientation_is_symmetry_axis[0] && pa.orientation.axes[0].dot(&true_axis).abs() > 0.9) as u32;
    }
    eprintln!("cylinder_front over 20 seeds: largest spread along the axis {along_axis}, flipped cluster merged {flip_merged}, twist flagged {sym_flagged}");
    assert!(along_axis >= 18, "largest spread along the axis in only {along_axis}/20 runs");
    assert!(flip_merged >= 10, "flipped cluster merged in only {flip_merged}/20 runs");
    assert!(sym_flagged >= 18, "twist flagged as symmetry in only {sym_flagged}/20 runs");
}

#[test]
fn ball_has_no_dominant_axis_unlike_the_box() {
    // The paper's claim, under its noise: the same σ along every axis. (Each stereo point's own
    // noise, long along its ray, makes the ball's spread longer along the viewing direction.)
    let ball = with_common_noise(load("ball"));
    let boxs = with_common_noise(load("box_front"));
    let (mut ball_iso, mut box_aniso) = (0, 0);
    for seed in SEEDS {
        let (rep, _, an) = run_seed(&ball, seed);
        let s = an.principal_axes.position.std;
        ball_iso += (s[0] < 2.5 * s[2]) as u32;
        assert!(
            an.principal_axes.orientation_is_symmetry_axis.iter().all(|&f| f),
            "every rotation of a sphere is a symmetry"
        );
        assert!(
            rep.evaluation.mean_position_error_m < 0.01,
            "seed {seed}: ball centre off by {} m",
            rep.evaluation.mean_position_error_m
        );
        let (_, _, an) = run_seed(&boxs, seed);
        let s = an.principal_axes.position.std;
        box_aniso += (s[0] > 3.0 * s[2]) as u32;
    }
    eprintln!("over 20 seeds: ball σ1/σ3 < 2.5 in {ball_iso}, box σ1/σ3 > 3 in {box_aniso}");
    assert!(ball_iso >= 17, "ball isotropic in only {ball_iso}/20 runs");
    assert!(box_aniso >= 17, "box anisotropic in only {box_aniso}/20 runs");
}

#[test]
fn mesh_object_is_localised() {
    let scene = load("mesh_object");
    let mut pos_ok = 0;
    for seed in 100..106 {
        let (rep, est, _) = run_seed(&scene, seed);
        pos_ok += (rep.evaluation.mean_position_error_m < 0.01) as u32;
        assert!(!est.particles.is_empty());
    }
    assert!(pos_ok >= 5, "brick position within 1 cm in only {pos_ok}/6 runs");
}

#[test]
fn mesh_object_keeps_the_orientation_width_it_cannot_resolve() {
    // The brick seen by 20 stereo points leaves its orientation uncertain by tens of degrees
    // (beyond its declared quarter turns). The particle set must keep that width — contain the
    // truth, find a hypothesis as good as the truth, and never claim confidence while the mean
    // is far off — which the capped set does not do when its radius keeps shrinking (measured
    // with the search alone: the global check's descents also bring the truth's basin back).
    // Under the paper's σ = 5 mm: with each stereo point's own noise the final set is narrower
    // than the orientation's posterior (truth in the support in 3 of these 10 seeds; see
    // docs/results.md) — the schedule does not yet follow that likelihood's sharpness.
    let scene = with_common_noise(load("mesh_object"));
    let count = |hold: bool, global: bool| {
        let mut s = scene.clone();
        s.file.filter.hold_when_scattered = hold;
        if !global {
            s.file.filter.global_starts = 0;
            s.file.filter.polish_all_points = false;
            s.file.filter.evidence_cap_sigma = 0.0;
        }
        let (mut support, mut optimum, mut overconfident) = (0, 0, 0);
        for seed in 100..110 {
            let (rep, est, an) = run_seed(&s, seed);
            let e = &rep.evaluation;
            support += (e.nearest_particle_position_m < 0.005 && e.nearest_particle_rotation_deg < 10.0) as u32;
            optimum += found_optimum(&s, &rep, &est) as u32;
            overconfident += (an.verdict.confident && e.mean_rotation_error_deg > 15.0) as u32;
        }
        (support, optimum, overconfident)
    };
    let (support, optimum, overconfident) = count(true, true);
    let (support_alone, _, _) = count(true, false);
    let (support_off, _, overconfident_off) = count(false, false);
    eprintln!(
        "mesh_object over 10 seeds: truth in support {support} (search alone {support_alone}, radius always shrinking: {support_off}), \
         optimum found {optimum}, confident while > 15° off {overconfident} (always shrinking: {overconfident_off})"
    );
    assert!(support >= 7, "truth inside the support in only {support}/10 runs");
    assert!(optimum >= 9, "optimum found in only {optimum}/10 runs");
    assert!(overconfident <= 1, "confident verdict with the mean > 15° off in {overconfident}/10 runs");
    assert!(
        support_alone > support_off,
        "holding the radius does not widen the search's support ({support_alone} vs {support_off})"
    );
}

#[test]
fn a_dense_mesh_queried_through_the_tree_is_localised() {
    // The bundled brick takes the facing-list path; a mesh with more than 16 triangles per point
    // takes the eight-wide tree (disc and box bounds, cone culling, tolerant queries, the
    // point-by-point order of a neighbourhood). A 2,400-triangle bumpy blob, 20 points on its
    // sensor-facing side with 1 mm noise, true pose 0.35 m in front of the sensor and turned:
    // over 8 seeds the weighted mean must lie within 1 cm and the best hypothesis must be at
    // least as good as the truth (within 1 unit of potential).
    use posegrasp_core::estimation::{scaling_series, MeasurementModel, ScalingSeriesParams};
    use posegrasp_core::geometry::{mesh::blob_mesh, ObjectModel, Shape};
    use rand::SeedableRng;
    let model = ObjectModel::new(Shape::Mesh(std::sync::Arc::new(blob_mesh(0.04, 30, 40))));
    let view = Vector3::new(0.0, 0.0, 0.25);
    let truth = posegrasp_core::math::pose(
        Vector3::new(0.35, 0.02, 0.06),
        nalgebra::UnitQuaternion::from_euler_angles(0.4, -0.3, 1.1),
    );
    let params = ScalingSeriesParams::default();
    let (mut pos_ok, mut optimum) = (0, 0);
    for seed in 0..8u64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut cloud = Vec::new();
        while cloud.len() < 20 {
            let s = model.shape.sample_surface(&mut rng);
            let (p, n) = (truth * nalgebra::Point3::from(s.point), truth.rotation * s.normal);
            if n.dot(&(view - p.coords)) > 0.0 {
                cloud.push(p.coords + posegrasp_core::math::sample_unit_ball(&mut rng) * 0.001);
            }
        }
        let est = scaling_series(&cloud, &model, Some(view), &params, seed, None).expect("valid input");
        let mean: Vector3<f64> = est.particles.iter().map(|p| p.pose.translation.vector * p.weight).sum();
        pos_ok += ((mean - truth.translation.vector).norm() < 0.01) as u32;
        let mm = MeasurementModel::new(&model, &cloud, Some(view), params.noise_sigma_m, params.inlier_fraction);
        let truth_u = mm.potential(&truth, &mut Default::default());
        optimum += (est.particles[est.most_likely].potential <= truth_u + 1.0) as u32;
    }
    eprintln!("dense blob over 8 seeds: mean within 1 cm {pos_ok}, optimum found {optimum}");
    assert!(pos_ok >= 7, "mean within 1 cm in only {pos_ok}/8 runs");
    assert!(optimum >= 7, "optimum found in only {optimum}/8 runs");
}

#[test]
fn a_large_cloud_is_searched_on_the_papers_point_count_and_weighed_on_all() {
    // `filter.search_points` = 20: the iterations weigh the first 20 of the measurements
    // (farthest-point order), the number the temperature schedule is made for, and all of them
    // (64 after farthest-point reduction) weigh the final set at T = 1.
    // The default measurement model on the measurements a run used.
    fn used_model<'a>(scene: &'a Scene, est: &'a Estimate) -> posegrasp_core::estimation::MeasurementModel<'a> {
        posegrasp_core::estimation::MeasurementModel::new(
            &scene.model,
            &est.points_used,
            Some(scene.rig.viewpoint()),
            [0.005; 3],
            0.8,
        )
    }
    // Whether the best hypothesis is at least as good as the truth on the measurements used.
    let optimum = |scene: &Scene, est: &Estimate| {
        let truth_u = used_model(scene, est).potential(&scene.true_pose, &mut Default::default());
        est.particles[est.most_likely].potential <= truth_u + 1.0
    };
    let support = |rep: &RunReport| {
        let e = &rep.evaluation;
        (e.nearest_particle_position_m < 0.005 && e.nearest_particle_rotation_deg < 10.0) as u32
    };
    // The brick, 300 stereo points: weighing all 64 in every iteration sharpens the annealed
    // likelihood below the sampling resolution and the search misses the truth's basin; the
    // paper's count finds it.
    // Under the paper's σ = 5 mm, the noise the schedule's temperatures are made for.
    let mut brick = with_common_noise(load("mesh_object"));
    brick.file.sensor.points = 300;
    let mut brick_all = brick.clone();
    brick_all.file.filter.search_points = 0;
    let (mut found, mut held, mut found_all, mut held_all) = (0, 0, 0, 0);
    for seed in 100..110u64 {
        let (rep, est, _) = run_seed(&brick, seed);
        assert_eq!(est.points_used.len(), 64);
        assert!(est.iterations.iter().all(|it| it.points == 20));
        // The final weights are those of all 64 measurements.
        let mm = used_model(&brick, &est);
        let ml = &est.particles[est.most_likely];
        assert!((mm.potential(&ml.pose, &mut Default::default()) - ml.potential).abs() <= 1e-9 * ml.potential.max(1.0));
        found += optimum(&brick, &est) as u32;
        held += support(&rep);
        let (rep_a, est_a, _) = run_seed(&brick_all, seed);
        assert!(est_a.iterations.iter().all(|it| it.points == 64));
        found_all += optimum(&brick_all, &est_a) as u32;
        held_all += support(&rep_a);
    }
    eprintln!("300-point brick over 10 seeds: optimum found {found}, truth in support {held}; weighing all 64 in every iteration: {found_all}, {held_all}");
    assert!(found >= 7 && held >= 7, "brick: optimum found {found}/10, truth in support {held}/10");
    // The box, 200 stereo points: as good as weighing all of them throughout, with a spread of the
    // same size, for well under half the measurement evaluations.
    let mut boxs = with_common_noise(load("box_front"));
    boxs.file.sensor.points = 200;
    let mut box_all = boxs.clone();
    box_all.file.filter.search_points = 0;
    let work = |est: &Estimate| -> usize {
        est.iterations.iter().map(|it| it.particles * it.points).sum::<usize>()
            + est.particles.len() * est.points_used.len()
    };
    let (mut ok, mut ok_all, mut w, mut w_all, mut ratio) = ([0u32; 2], [0u32; 2], 0, 0, Vec::new());
    for seed in 100..110u64 {
        let (rep, est, an) = run_seed(&boxs, seed);
        let (rep_a, est_a, an_a) = run_seed(&box_all, seed);
        ok[0] += (rep.evaluation.mean_position_error_m < 0.01) as u32;
        ok[1] += support(&rep);
        ok_all[0] += (rep_a.evaluation.mean_position_error_m < 0.01) as u32;
        ok_all[1] += support(&rep_a);
        w += work(&est);
        w_all += work(&est_a);
        ratio.push(an.principal_axes.position.std[0] / an_a.principal_axes.position.std[0]);
    }
    ratio.sort_by(f64::total_cmp);
    let (median, share) = (ratio[ratio.len() / 2], w as f64 / w_all as f64);
    eprintln!("200-point box over 10 seeds: mean within 1 cm {}, truth in support {}; all points throughout {}, {}; largest-axis spread ratio median {median:.2}; measurement evaluations {:.0} %", ok[0], ok[1], ok_all[0], ok_all[1], share * 100.0);
    assert!(ok[0] >= 9 && ok[1] >= 8, "box: mean within 1 cm {}/10, truth in support {}/10", ok[0], ok[1]);
    assert!(ok[0] + 1 >= ok_all[0] && ok[1] + 1 >= ok_all[1], "box: {ok:?} worse than all points {ok_all:?}");
    assert!((0.6..1.6).contains(&median), "spread ratio {median}");
    assert!(share < 0.5, "the search weighed {share:.2} of the measurements");
}

/// An upright mug seen from above and in front (its inside, rim and handle in view) is not taken
/// for the mug upside down: turned over, its base would hide the inner wall the cameras saw.
/// Facing alone cannot tell the two apart (the inner wall faces the cameras either way); the
/// occlusion term does.
#[test]
fn an_upright_mug_seen_from_above_is_not_estimated_upside_down() {
    use posegrasp_core::pipeline::{RunState, Stage};
    let scene = load("panda_mug");
    let mut upright = 0;
    for seed in 0..6u64 {
        let mut s = scene.clone();
        s.file.seed = seed;
        let mut state = RunState::new(s);
        state.run_until(Stage::Estimation, &Default::default()).unwrap();
        let est = state.estimate.as_ref().unwrap();
        let ml = est.particles[est.most_likely].pose;
        let up = ml.rotation * Vector3::z();
        let tilt = up.z.clamp(-1.0, 1.0).acos().to_degrees();
        let dz = (ml.translation.vector - scene.true_pose.translation.vector).z;
        upright += (tilt < 15.0 && dz.abs() < 0.01) as u32;
    }
    assert!(upright >= 5, "upright (tilt < 15°, base within 1 cm) in {upright} of 6 seeds");
}

#[test]
fn a_dense_depth_cloud_is_used_point_by_point() {
    // 10,000 points drawn on the visible surface of the tuning set's 902-triangle bunny (14 cm
    // tall) about 0.55 m from a depth camera, with its noise: 1 mm along each ray and 0.1 mm
    // across it (each point's covariance given): the cloud is not reduced to the 64 points the particles are weighed on and left
    // there — the most likely pose is polished on every point, and must lie within 0.6 mm and 1°
    // of the truth (the accuracy of Open3D's FPFH + RANSAC + ICP on such a cloud) for each of two
    // seeds.
    use posegrasp_core::estimation::scaling_series::{scaling_series_with_noise, ScalingSeriesParams};
    use posegrasp_core::geometry::{mesh_io::load_mesh, ObjectModel, Shape};
    use rand::{Rng, SeedableRng};
    use rand_distr::{Distribution, StandardNormal};
    let bunny = std::path::Path::new(posegrasp_core::ROOT).join("tests/data/tuning/bunny.obj");
    let model = ObjectModel::new(Shape::Mesh(std::sync::Arc::new(load_mesh(&bunny, 0.07).expect("the bunny"))));
    let Shape::Mesh(mesh) = &model.shape else { unreachable!() };
    assert_eq!(mesh.triangles.len(), 902);
    let view = Vector3::new(0.1, -0.45, 0.3);
    let (sigma, lateral) = (0.001, 0.0001);
    for seed in 0..2u64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let truth = posegrasp_core::math::pose(
            Vector3::new(rng.random_range(-0.02..0.02), rng.random_range(-0.02..0.02), 0.06),
            posegrasp_core::math::sample_rotation_in_ball(&mut rng, std::f64::consts::PI),
        );
        let view_model = truth.inverse_transform_point(&nalgebra::Point3::from(view)).coords;
        let (mut cloud, mut covariance) = (Vec::new(), Vec::new());
        while cloud.len() < 10_000 {
            let s = model.shape.sample_surface(&mut rng);
            // Seen: facing the camera and the first surface its ray meets.
            let d = s.point - view_model;
            let len = d.norm();
            let seen = s.normal.dot(&d) < 0.0
                && model.shape.ray_cast(&view_model, &(d / len), len * (1.0 - 1e-6)).is_none_or(|t| t > len - 1e-6);
            if !seen {
                continue;
            }
            let p = (truth * nalgebra::Point3::from(s.point)).coords;
            let u = (p - view).normalize();
            let a = u.cross(&Vector3::x()).normalize();
            let b = u.cross(&a);
            let n = |rng: &mut rand_chacha::ChaCha8Rng| -> f64 { StandardNormal.sample(rng) };
            cloud.push(p + u * (sigma * n(&mut rng)) + a * (lateral * n(&mut rng)) + b * (lateral * n(&mut rng)));
            covariance.push(
                nalgebra::Matrix3::identity() * lateral * lateral
                    + u * u.transpose() * (sigma * sigma - lateral * lateral),
            );
        }
        let params = ScalingSeriesParams::default();
        let est = scaling_series_with_noise(&cloud, Some(&covariance), &model, Some(view), &params, seed, None)
            .expect("valid input");
        let ml = est.particles[est.most_likely].pose;
        let (e_m, e_deg) = (
            (ml.translation.vector - truth.translation.vector).norm(),
            ml.rotation.angle_to(&truth.rotation).to_degrees(),
        );
        eprintln!("dense depth cloud, seed {seed}: most likely {:.3} mm, {e_deg:.3}°", e_m * 1e3);
        assert!(e_m <= 0.0006 && e_deg <= 1.0, "seed {seed}: {:.3} mm, {e_deg:.3}°", e_m * 1e3);
    }
}
