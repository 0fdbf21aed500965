//! Grasp ranking (stage 5), Eq. 10's cost and the reach (T-RRT), on the bundled scenes and on the
//! Panda with the mug's mesh.

use super::{plan_seeds, scene_cloud, time, Bench, Row};
use anyhow::Result;
use nalgebra::Vector3;
use posegrasp::estimation::scaling_series;
use posegrasp::scene::Scene;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// Grasp ranking over the estimate's hypotheses (150 and 50).
pub(super) fn grasp_ranking(b: &mut Bench) -> Result<()> {
    // Grasp ranking (stage 5) on the bundled box: IK + table checks + Eq. 7 over the hypotheses.
    if !b.want("grasp ranking") {
        return Ok(());
    }
    for name in ["box_front", "cylinder_front", "panda_box"] {
        let sc = Scene::load(&b.scenes.join(format!("{name}.toml")))?;
        let cloud = scene_cloud(&sc, sc.file.sensor.points, 1);
        let est = scaling_series(&cloud, &sc.model, Some(sc.rig.viewpoint()), &b.params, 1, None)?;
        let ml = est.particles[est.most_likely].pose;
        for (label, share, max) in [("grasp ranking", 0.99, 150usize), ("grasp ranking, 50 hypotheses", 0.99, 50)] {
            let gp =
                posegrasp::grasp::GraspParams { weight_share: share, max_hypotheses: max, ..sc.file.grasp.clone() };
            let mut kept = 0;
            let (median, min, n) = time(b.reps.min(3), || {
                let r = posegrasp::grasp::rank_grasps(&sc.grasp_setup, &sc.model, &est.particles, &ml, &gp, 1)
                    .expect("valid");
                kept = r.candidates.iter().filter(|c| c.status.is_ok()).count();
                r.hypotheses
            });
            eprintln!("{label} {name:<20} 144 candidates ({kept} kept) × {n} hypotheses  median {median:>8.1} ms  min {min:>8.1} ms");
            b.rows.push(Row {
                case: format!("{label} {name}"),
                points: n,
                triangles: 0,
                median_ms: median,
                min_ms: min,
                p90_ms: None,
                particles: kept,
            });
        }
    }
    Ok(())
}

/// Eq. 10 at random configurations of the chain.
pub(super) fn planning_cost(b: &mut Bench) -> Result<()> {
    // Eq. 10 cost evaluations (planning's inner loop) at random configurations of the chain.
    if b.want("planning cost") {
        use rand::Rng;
        let sc = Scene::load(&b.scenes.join("box_front.toml"))?;
        let cloud = scene_cloud(&sc, sc.file.sensor.points, 1);
        let est = scaling_series(&cloud, &sc.model, Some(sc.rig.viewpoint()), &b.params, 1, None)?;
        let field =
            posegrasp::planning::CostField::new(&sc.grasp_setup, &sc.model, &est.particles, &Default::default())?;
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let robot = &sc.grasp_setup.robot;
        let configs: Vec<Vec<f64>> = (0..1000)
            .map(|_| {
                let mut q = sc.grasp_setup.start.clone();
                for &d in &sc.grasp_setup.chain.dofs {
                    q[d] = rng.random_range(robot.joints[d].lower..=robot.joints[d].upper);
                }
                q
            })
            .collect();
        let (median, min, valid) = time(b.reps.min(3), || configs.iter().filter(|q| field.cost(q).is_some()).count());
        eprintln!(
            "planning cost (Eq. 10), {} hypotheses: {:.1} µs per configuration ({valid}/1000 collision-free)",
            field.hypotheses.len(),
            median * 1e3 / 1000.0
        );
        b.rows.push(Row {
            case: "planning cost per 1000 configurations".into(),
            points: field.hypotheses.len(),
            triangles: 0,
            median_ms: median,
            min_ms: min,
            p90_ms: None,
            particles: valid,
        });
    }
    Ok(())
}

/// T-RRT over seeds, and how it grows with the number of hypotheses.
pub(super) fn planning(b: &mut Bench) -> Result<()> {
    // Reaching: T-RRT from the start to the best grasp over seeded runs, and how it grows with the
    // number of pose hypotheses in the cost.
    for name in ["box_front", "cylinder_front", "panda_box"] {
        if !b.want(&format!("planning {name}")) {
            continue;
        }
        let mut sc = Scene::load(&b.scenes.join(format!("{name}.toml")))?;
        sc.file.planning.enabled = false;
        let (rep, est, _) = posegrasp::pipeline::run_scene(&sc, &Default::default())?;
        if rep.grasp.best.is_none() {
            continue;
        }
        let runs = if b.reps <= 3 { 10 } else { 100 };
        for hyps in [1usize, 10, 30, 100] {
            if hyps != 30 && name != "box_front" {
                continue;
            }
            let mut params = sc.file.planning.clone();
            params.baseline = false;
            params.cost.max_hypotheses = hyps;
            params.cost.weight_share = if hyps == 30 { params.cost.weight_share } else { 1.0 };
            let field = posegrasp::planning::CostField::new(&sc.grasp_setup, &sc.model, &est.particles, &params.cost)?;
            b.rows.push(plan_seeds(name, &field, &rep.grasp, &params, runs)?);
        }
    }
    Ok(())
}

/// The Panda and the mug's mesh: ranking and T-RRT about the true pose.
pub(super) fn panda_mug(b: &mut Bench) -> Result<()> {
    // Reaching with real meshes: the Panda (its published collision meshes) and the 4,512-triangle
    // mug. The distribution is drawn about the true pose (200 particles, σ 5 mm and 5°), so the
    // case times the planner, not the estimate.
    if b.want("planning panda_mug") {
        use rand_distr::Distribution;
        let mut sc = Scene::load(&b.scenes.join("panda_mug.toml"))?;
        sc.file.planning.baseline = false;
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let n = rand_distr::Normal::new(0.0, 1.0).expect("valid");
        let particles: Vec<posegrasp::estimation::Particle> = (0..200)
            .map(|_| {
                let dt = Vector3::from_fn(|_, _| 0.005 * n.sample(&mut rng));
                let dr = Vector3::from_fn(|_, _| 5f64.to_radians() * n.sample(&mut rng));
                let jitter = nalgebra::Isometry3::new(dt, dr);
                let mut p = sc.true_pose;
                p.translation.vector += jitter.translation.vector;
                p.rotation = jitter.rotation * p.rotation;
                posegrasp::estimation::Particle { pose: p, weight: 1.0 / 200.0, potential: 0.0 }
            })
            .collect();
        // The mug's convex parts are computed once per mesh (in a run, while the filter works):
        // timed apart from the ranking.
        let t = Instant::now();
        if let posegrasp::geometry::Shape::Mesh(m) = &sc.model.shape {
            posegrasp::robot::collision::mesh_parts(m);
        }
        eprintln!("convex parts of the panda_mug mesh (once per mesh): {:.0} ms", t.elapsed().as_secs_f64() * 1e3);
        let t = Instant::now();
        let grasp =
            posegrasp::grasp::rank_grasps(&sc.grasp_setup, &sc.model, &particles, &sc.true_pose, &sc.file.grasp, 1)?;
        let rank_ms = t.elapsed().as_secs_f64() * 1e3;
        eprintln!("grasp ranking panda_mug (distribution about the truth): {rank_ms:.0} ms");
        b.rows.push(Row {
            case: "grasp ranking panda_mug (distribution about the truth)".into(),
            points: grasp.hypotheses,
            median_ms: rank_ms,
            min_ms: rank_ms,
            particles: grasp.candidates.iter().filter(|c| c.status.is_ok()).count(),
            ..Default::default()
        });
        let params = sc.file.planning.clone();
        let t = Instant::now();
        let field = posegrasp::planning::CostField::new(&sc.grasp_setup, &sc.model, &particles, &params.cost)?;
        eprintln!(
            "cost field panda_mug: {} hypotheses, built in {:.0} ms",
            field.hypotheses.len(),
            t.elapsed().as_secs_f64() * 1e3
        );
        let runs = if b.reps <= 3 { 10 } else { 100 };
        b.rows.push(plan_seeds("panda_mug", &field, &grasp, &params, runs)?);
    }
    Ok(())
}
