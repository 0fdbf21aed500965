//! Inputs as users bring them, with ground truth the tests construct: tactile clouds (no
//! visibility constraint, points on every side, the model's origin off-centre) must reach the best
//! fit a brute-force search finds; 20 % false matches in clouds of 20 to 2,000 points must not move
//! the estimate; clouds the model cannot explain must not get "grasp".

mod common;

use nalgebra::{UnitQuaternion, Vector3};
use posegrasp_core::analysis::{pose_error, AnalysisParams, Decision};
use posegrasp_core::estimation::refine::refine_mode;
use posegrasp_core::estimation::{icp, IcpParams, IcpVariant, MeasurementModel, ScalingSeriesParams};
use posegrasp_core::geometry::mesh::{blob_mesh, box_mesh, TriMesh};
use posegrasp_core::geometry::{mesh_io, ObjectModel, Shape};
use posegrasp_core::math::{pose, Pose};
use posegrasp_core::pipeline::{acquire_cloud, estimate_and_analyse};
use posegrasp_core::report::Chained;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

fn uniform_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    // Uniform on SO(3): a normalised 4-D Gaussian.
    let q = nalgebra::Quaternion::new(
        rng.sample::<f64, _>(rand_distr::StandardNormal),
        rng.sample::<f64, _>(rand_distr::StandardNormal),
        rng.sample::<f64, _>(rand_distr::StandardNormal),
        rng.sample::<f64, _>(rand_distr::StandardNormal),
    );
    UnitQuaternion::from_quaternion(q)
}

/// A mesh moved so that its frame's origin lies at a corner of its bounding box (or elsewhere off
/// the centre), as exported meshes often are.
fn off_centre(m: TriMesh, scale: f64, offset: Vector3<f64>) -> TriMesh {
    let vertices = m.vertices.iter().map(|v| v * scale + offset).collect();
    TriMesh::new(vertices, m.triangles.clone()).unwrap()
}

fn brick() -> TriMesh {
    let p = std::path::Path::new(posegrasp_core::ROOT).join("assets/objects/brick.obj");
    mesh_io::load_mesh(&p, 1.0).unwrap()
}

/// One tactile case: an object of random size, a random pose, 30–60 points on all its sides with
/// 2–5 mm noise.
fn tactile_case(seed: u64) -> (ObjectModel, Vec<Vector3<f64>>, Pose, String) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let s = rng.random_range(0.8..1.5);
    let (shape, name) = match seed % 4 {
        0 => {
            let m = brick();
            let (lo, _) = m.bounds();
            (Shape::Mesh(std::sync::Arc::new(off_centre(m, s, -lo * s))), format!("brick ×{s:.2}, origin at a corner"))
        }
        1 => {
            let h = Vector3::new(0.03 * s, rng.random_range(0.015..0.03), rng.random_range(0.04..0.07));
            (
                Shape::Mesh(std::sync::Arc::new(off_centre(box_mesh(h), 1.0, h))),
                format!("box mesh {:.0}×{:.0}×{:.0} mm, origin at a corner", h.x * 2e3, h.y * 2e3, h.z * 2e3),
            )
        }
        2 => {
            let r = 0.035 * s;
            let o = Vector3::new(r, 0.3 * r, -0.5 * r);
            (
                Shape::Mesh(std::sync::Arc::new(off_centre(blob_mesh(r, 10, 16), 1.0, o))),
                format!("blob r {:.0} mm, origin off-centre", r * 1e3),
            )
        }
        _ => {
            let (r, hh) = (rng.random_range(0.02..0.04), rng.random_range(0.04..0.08));
            (
                Shape::Cylinder { radius: r, half_height: hh },
                format!("cylinder r {:.0} mm h {:.0} mm", r * 1e3, hh * 2e3),
            )
        }
    };
    let model = ObjectModel::new(shape);
    let truth = pose(
        Vector3::new(rng.random_range(0.2..0.4), rng.random_range(-0.1..0.1), rng.random_range(0.0..0.1)),
        uniform_rotation(&mut rng),
    );
    let n = rng.random_range(30..=60);
    let sigma = rng.random_range(0.002..0.005);
    let noise = Normal::new(0.0, sigma).unwrap();
    let cloud = (0..n)
        .map(|_| {
            let sp = model.shape.sample_surface(&mut rng);
            truth * nalgebra::Point3::from(sp.point)
                + Vector3::new(noise.sample(&mut rng), noise.sample(&mut rng), noise.sample(&mut rng))
        })
        .map(|p| p.coords)
        .collect();
    (model, cloud, truth, format!("{name}, {n} points, σ {:.1} mm", sigma * 1e3))
}

/// Distances of the points to the model's surface at `x` (both sides: tactile), smallest first.
fn residuals(model: &ObjectModel, cloud: &[Vector3<f64>], x: &Pose) -> Vec<f64> {
    let inv = x.inverse();
    let mut r: Vec<f64> = cloud
        .iter()
        .map(|d| {
            let dl = inv * nalgebra::Point3::from(*d);
            (dl.coords - model.closest_point(&dl.coords).point).norm()
        })
        .collect();
    r.sort_by(f64::total_cmp);
    r
}

/// Mean of the best 80 % of the residuals (the measurements the trimmed likelihood keeps), and the
/// mean of all.
fn mean_residuals(model: &ObjectModel, cloud: &[Vector3<f64>], x: &Pose) -> (f64, f64) {
    let r = residuals(model, cloud, x);
    let keep = ((r.len() as f64 * 0.8).ceil() as usize).max(1);
    (r[..keep].iter().sum::<f64>() / keep as f64, r.iter().sum::<f64>() / r.len() as f64)
}

/// The best fit by brute force: from the truth and from 120 random starts (uniform orientations,
/// the model's bounding-box centre on the cloud's barycentre), point-to-plane ICP and then a
/// descent on the filter's evidence likelihood (every point, terms capped at 5σ; σ = 5 mm); the
/// smallest mean residual over every point, and the trimmed mean residual there.
fn brute_force_best(model: &ObjectModel, cloud: &[Vector3<f64>], truth: &Pose, seed: u64) -> (f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xb007);
    let centre = match &model.shape {
        Shape::Mesh(m) => {
            let (lo, hi) = m.bounds();
            (lo + hi) / 2.0
        }
        _ => Vector3::zeros(),
    };
    let bary = cloud.iter().sum::<Vector3<f64>>() / cloud.len() as f64;
    let params = IcpParams { max_iterations: 60, ..Default::default() };
    let mm = MeasurementModel::new(model, cloud, None, [0.005; 3], 0.8).with_cap(Some(5.0));
    let mut starts = vec![*truth];
    for _ in 0..120 {
        let q = uniform_rotation(&mut rng);
        starts.push(pose(bary - q * centre, q));
    }
    starts
        .iter()
        .filter_map(|s| icp(cloud, model, s, IcpVariant::PointToPlane, &params).ok())
        .map(|r| {
            let u = mm.potential(&r.pose, &mut Default::default());
            let (x, _) = refine_mode(&mm, &r.pose, u);
            mean_residuals(model, cloud, &x)
        })
        .fold((f64::INFINITY, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a })
}

#[test]
fn tactile_clouds_reach_the_brute_force_best_fit() {
    let params = ScalingSeriesParams { visibility: false, ..Default::default() };
    let (mut ok, mut times, mut ratios) = (0, Vec::new(), Vec::new());
    for seed in 0..12u64 {
        let (model, cloud, truth, what) = tactile_case(seed);
        let t = std::time::Instant::now();
        let (est, an) =
            estimate_and_analyse(&cloud, &model, None, &params, &AnalysisParams::default(), seed, None).unwrap();
        times.push(t.elapsed().as_secs_f64() * 1e3);
        let cloud_used = &est.points_used;
        let (ours, ours_all) = mean_residuals(&model, cloud_used, &est.particles[est.most_likely].pose);
        let (best, best_all) = brute_force_best(&model, cloud_used, &truth, seed);
        let ratio = ours_all / best_all;
        ratios.push(ratio);
        ok += (ratio <= 1.1) as u32;
        eprintln!(
            "seed {seed}: {what}: mean residual {:.2} mm, brute force {:.2} mm, ratio {ratio:.3} (kept residuals {:.2} / {:.2} mm), {:.0} ms, verdict {}",
            ours_all * 1e3,
            best_all * 1e3,
            ours * 1e3,
            best * 1e3,
            times.last().unwrap(),
            an.verdict.decision
        );
        assert_ne!(an.verdict.decision, Decision::NoFit, "seed {seed}: the right model must fit: {:?}", an.verdict);
    }
    times.sort_by(f64::total_cmp);
    eprintln!("tactile: {ok}/12 within 1.1× of the brute-force best; median {:.0} ms", times[6]);
    assert!(ok >= 11, "only {ok}/12 tactile estimates within 1.1× of the best fit: {ratios:?}");
}

/// Runs a bundled scene's simulated stereo sensor with `points` points and the given outlier
/// fraction, then the filter; the mean pose's position error (m).
fn stereo_error(name: &str, points: usize, outliers: f64, seed: u64) -> f64 {
    stereo_error_with(name, points, outliers, seed, None)
}

/// [`stereo_error`] with the filter's terms capped at `cap` σ instead of trimmed, when given.
fn stereo_error_with(name: &str, points: usize, outliers: f64, seed: u64, cap: Option<f64>) -> f64 {
    let mut scene = common::load(name);
    scene.file.filter.outlier_cap_sigma = cap;
    scene.file.seed = seed;
    scene.file.sensor.points = points;
    scene.file.sensor.outlier_fraction = outliers;
    let sensor = acquire_cloud(&scene).unwrap();
    let cloud = sensor.cloud();
    let f = &scene.file;
    let (_, an) =
        estimate_and_analyse(&cloud, &scene.model, Some(scene.rig.viewpoint()), &f.filter, &f.analysis, seed, None)
            .unwrap();
    pose_error(&an.mean, &scene.true_pose, &scene.model.symmetry).0
}

#[test]
fn twenty_percent_false_matches_do_not_move_the_estimate_at_any_cloud_size() {
    for name in ["box_front", "mesh_object"] {
        for points in [20, 200, 2000] {
            let (mut clean, mut dirty) = (0, 0);
            for seed in 0..10 {
                clean += (stereo_error(name, points, 0.0, seed) < 0.01) as u32;
                dirty += (stereo_error(name, points, 0.2, seed) < 0.01) as u32;
            }
            eprintln!("{name}, {points} points: mean within 1 cm in {clean}/10 without outliers, {dirty}/10 with 20 %");
            assert!(dirty >= 9, "{name}, {points} points, 20 % outliers: mean within 1 cm in only {dirty}/10");
        }
    }
}

fn verdict_for(cloud: &[Vector3<f64>], model: &ObjectModel) -> posegrasp_core::analysis::Verdict {
    let params = ScalingSeriesParams { visibility: false, ..Default::default() };
    let (_, an) = estimate_and_analyse(cloud, model, None, &params, &AnalysisParams::default(), 1, None).unwrap();
    an.verdict
}

#[test]
fn clouds_the_model_cannot_explain_never_get_grasp() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let cube = ObjectModel::new(Shape::Box { half: Vector3::repeat(0.05) });
    // 30 points scattered over 100 m.
    let scattered: Vec<Vector3<f64>> = (0..30)
        .map(|_| {
            Vector3::new(rng.random_range(-50.0..50.0), rng.random_range(-50.0..50.0), rng.random_range(-50.0..50.0))
        })
        .collect();
    let v = verdict_for(&scattered, &cube);
    assert_eq!(v.decision, Decision::NoFit, "{v:?}");
    // The same cube's cloud in millimetres.
    let (_, cloud, _, _) = {
        let truth = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::from_euler_angles(0.3, -0.2, 0.9));
        let noise = Normal::new(0.0, 0.002).unwrap();
        let c: Vec<Vector3<f64>> = (0..40)
            .map(|_| {
                let p = (truth * nalgebra::Point3::from(cube.shape.sample_surface(&mut rng).point)).coords;
                p + Vector3::new(noise.sample(&mut rng), noise.sample(&mut rng), noise.sample(&mut rng))
            })
            .collect();
        ((), c, (), ())
    };
    let right = verdict_for(&cloud, &cube);
    assert_ne!(right.decision, Decision::NoFit, "the cube's own cloud fits: {right:?}");
    let mm: Vec<Vector3<f64>> = cloud.iter().map(|p| p * 1000.0).collect();
    let v = verdict_for(&mm, &cube);
    assert_eq!(v.decision, Decision::NoFit, "{v:?}");
    assert!(
        v.reasons.iter().any(|r| r.contains("× larger than the model") && r.contains("millimetres")),
        "{:?}",
        v.reasons
    );
    // Another object: a 40 cm × 3 cm rod's cloud explained by the 10 cm cube.
    let rod = ObjectModel::new(Shape::Cylinder { radius: 0.015, half_height: 0.2 });
    let rod_cloud: Vec<Vector3<f64>> =
        (0..50).map(|_| rod.shape.sample_surface(&mut rng).point + Vector3::new(0.3, 0.0, 0.2)).collect();
    let v = verdict_for(&rod_cloud, &cube);
    assert_eq!(v.decision, Decision::NoFit, "{v:?}");
    // Coordinates that parse but cannot be positions are errors, not panics.
    let mut huge = cloud.clone();
    huge[3] = Vector3::new(1e308, 0.0, 0.0);
    let params = ScalingSeriesParams { visibility: false, ..Default::default() };
    let e = estimate_and_analyse(&huge, &cube, None, &params, &AnalysisParams::default(), 1, None).unwrap_err();
    assert!(e.chained().contains("point 3"), "{}", e.chained());
    let mut wide = cloud.clone();
    wide[0] = Vector3::new(5000.0, 0.0, 0.0);
    let e = estimate_and_analyse(&wide, &cube, None, &params, &AnalysisParams::default(), 1, None).unwrap_err();
    assert!(e.chained().contains("model's size"), "{}", e.chained());
}

/// A clean dense cloud of a box with three different sides (random sizes, depth 1.4–2× its
/// width), turned about the vertical at random and seen from a random point in front and above:
/// 70 % of the points on its front face, 30 % on its top, 1 mm noise, `outliers` of them
/// replaced by false matches within 3 cm of the box. Only the top's points tell the depth from
/// the width — the third of them beyond the width, a tenth of the cloud.
fn front_and_top_cloud(seed: u64, outliers: f64) -> (ObjectModel, Vec<Vector3<f64>>, Pose, Vector3<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(1000 + seed);
    let w = rng.random_range(0.015..0.03);
    let half = Vector3::new(w * rng.random_range(1.4..2.0), w, rng.random_range(0.04..0.07));
    let model = ObjectModel::new(Shape::Box { half });
    let yaw = rng.random_range(-0.6..0.6);
    let truth = pose(
        Vector3::new(rng.random_range(0.25..0.4), rng.random_range(-0.1..0.1), half.z),
        UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
    );
    let eye_local =
        Vector3::new(-rng.random_range(0.3..0.5), rng.random_range(-0.08..0.08), rng.random_range(0.15..0.3));
    let viewpoint = (truth * nalgebra::Point3::from(eye_local)).coords;
    let noise = Normal::new(0.0, 0.001).unwrap();
    let cloud = (0..400)
        .map(|_| {
            if rng.random_bool(outliers) {
                let c = truth.translation.vector;
                return c + Vector3::new(
                    rng.random_range(-1.0..1.0) * (half.x + 0.03),
                    rng.random_range(-1.0..1.0) * (half.y + 0.03),
                    rng.random_range(-1.0..1.0) * (half.z + 0.03),
                );
            }
            let local = if rng.random_bool(0.7) {
                Vector3::new(-half.x, rng.random_range(-half.y..half.y), rng.random_range(-half.z..half.z))
            } else {
                Vector3::new(rng.random_range(-half.x..half.x), rng.random_range(-half.y..half.y), half.z)
            };
            let p = (truth * nalgebra::Point3::from(local)).coords;
            p + Vector3::new(noise.sample(&mut rng), noise.sample(&mut rng), noise.sample(&mut rng))
        })
        .collect();
    (model, cloud, truth, viewpoint)
}

/// The particle weight on the right depth orientation: within 20° of the truth, modulo the box's
/// symmetries.
fn weight_on_truth(est: &posegrasp_core::estimation::Estimate, model: &ObjectModel, truth: &Pose) -> f64 {
    let total: f64 = est.particles.iter().map(|p| p.weight).sum();
    let right = est
        .particles
        .iter()
        .filter(|p| pose_error(&p.pose, truth, &model.symmetry).1 < 20f64.to_radians())
        .map(|p| p.weight)
        .sum::<f64>();
    right / total
}

#[test]
fn capped_terms_see_the_depth_that_the_trimming_drops_and_still_pass_over_false_matches() {
    let capped = ScalingSeriesParams { outlier_cap_sigma: Some(3.0), ..Default::default() };
    let (mut right, mut within_1cm) = (0, 0);
    for seed in 0..10 {
        let (model, cloud, truth, view) = front_and_top_cloud(seed, 0.0);
        let run = |p: &ScalingSeriesParams| {
            estimate_and_analyse(&cloud, &model, Some(view), p, &AnalysisParams::default(), seed, None).unwrap()
        };
        let (trimmed, an_t) = run(&ScalingSeriesParams::default());
        let (est, an) = run(&capped);
        let (wt, wc) = (weight_on_truth(&trimmed, &model, &truth), weight_on_truth(&est, &model, &truth));
        eprintln!(
            "seed {seed}: weight on the right depth orientation {:.2} trimmed ({:?}), {:.2} capped ({:?})",
            wt, an_t.verdict.decision, wc, an.verdict.decision
        );
        right += (wc >= 0.9) as u32;
        // Never confident on the wrong one.
        assert!(an.verdict.decision != Decision::Grasp || wc >= 0.5, "seed {seed}: grasp with {wc:.2} on the truth");
        // 15 % false matches: the mean stays within 1 cm.
        let (model, cloud, truth, view) = front_and_top_cloud(seed, 0.15);
        let (_, an) =
            estimate_and_analyse(&cloud, &model, Some(view), &capped, &AnalysisParams::default(), seed, None).unwrap();
        within_1cm += (pose_error(&an.mean, &truth, &model.symmetry).0 < 0.01) as u32;
    }
    assert!(right >= 9, "capped: ≥ 90 % of the weight on the right depth orientation in only {right}/10 seeds");
    assert!(within_1cm >= 9, "capped, 15 % false matches: mean within 1 cm in only {within_1cm}/10 seeds");
    // The bundled scenes' simulated stereo clouds with 20 % false matches, as the trimming does.
    for name in ["box_front", "mesh_object"] {
        for points in [20, 200] {
            let dirty = (0..10).filter(|&seed| stereo_error_with(name, points, 0.2, seed, Some(3.0)) < 0.01).count();
            eprintln!("{name}, {points} points, 20 % false matches, capped: mean within 1 cm in {dirty}/10");
            assert!(dirty >= 9, "{name}, {points} points, capped: mean within 1 cm in only {dirty}/10");
        }
    }
}
