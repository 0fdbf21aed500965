//! The filter's cases: the bundled scenes' estimation stage, how its time grows with points and
//! triangles, a 10,000-point cloud, tactile clouds.

use super::{scene_cloud, time, Bench, Row};
use anyhow::Result;
use nalgebra::{Point3, Vector3};
use posegrasp::estimation::ScalingSeriesParams;
use posegrasp::geometry::{mesh::blob_mesh, ObjectModel, Shape};
use posegrasp::math::pose;
use posegrasp::pipeline::{RunState, Stage};
use posegrasp::scene::Scene;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;
use std::sync::Arc;

/// The Scaling Series on the bundled scenes, on growing clouds and meshes, and on tactile clouds.
pub(super) fn filter(b: &mut Bench) -> Result<()> {
    // The bundled scenes: the estimation stage as `posegrasp run` runs it (the scene's own cloud,
    // parameters and stage seed, through the stage graph).
    for name in ["box_front", "cylinder_front", "ball", "mesh_object"] {
        let case = format!("scaling_series {name}");
        if !b.want(&case) {
            continue;
        }
        let sc = Scene::load(&b.scenes.join(format!("{name}.toml")))?;
        let ctl = posegrasp::control::Control::default();
        let mut state = RunState::new(sc.clone());
        state.run_until(Stage::Cloud, &ctl)?;
        let (median, min, n) = time(b.reps, || {
            let mut s = state.clone();
            s.run_stage(Stage::Estimation, &ctl).expect("bundled scene runs");
            s.estimate.as_ref().map_or(0, |e| e.particles.len())
        });
        let points = state.cloud.as_ref().map_or(0, |c| c.points().len());
        let tris = match &sc.model.shape {
            Shape::Mesh(m) => m.triangles.len(),
            _ => 0,
        };
        eprintln!(
            "{case:<40} {points:>6} pts {tris:>6} tris  median {median:>8.1} ms  min {min:>8.1} ms  {n} particles"
        );
        b.rows.push(Row { case, points, triangles: tris, median_ms: median, min_ms: min, p90_ms: None, particles: n });
    }
    let params = b.params.clone();
    let boxs = Scene::load(&b.scenes.join("box_front.toml"))?;
    for n in [10, 20, 40, 80] {
        let cloud = scene_cloud(&boxs, n, 2);
        let p = ScalingSeriesParams { max_points: n, ..b.params.clone() };
        b.filter_case("points scaling (box)", &boxs.model, &cloud, boxs.rig.viewpoint(), &p);
    }
    // Dense meshes: the same blob at growing resolution, 20 points and 10,000 points.
    let view = boxs.rig.viewpoint();
    let truth = pose(Vector3::new(0.3, 0.0, 0.05), nalgebra::UnitQuaternion::identity());
    for (rings, segs) in [(10, 8), (25, 30), (50, 100), (100, 250)] {
        let mesh = Arc::new(blob_mesh(0.04, rings, segs));
        let model = ObjectModel::new(Shape::Mesh(mesh.clone()));
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let sampled: Vec<Vector3<f64>> = (0..20_000)
            .map(|_| model.shape.sample_surface(&mut rng))
            .filter(|s| (truth.rotation * s.normal).dot(&(view - truth.translation.vector)) > 0.0)
            .map(|s| (truth * Point3::from(s.point)).coords)
            .collect();
        b.filter_case("triangles scaling (20 points)", &model, &sampled[..20], view, &params);
        if rings == 100 {
            let big = &sampled[..10_000.min(sampled.len())];
            b.filter_case("10k-point cloud, dense mesh", &model, big, view, &params);
        }
    }
    // Tactile clouds (no visibility constraint): 45 points on every side, 3 mm noise, the model's
    // origin off-centre (the brick moved to a corner; a bumpy blob; a cylinder).
    let tactile = ScalingSeriesParams { visibility: false, ..b.params.clone() };
    let brick = posegrasp::geometry::mesh_io::load_mesh(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/objects/brick.obj"),
        1.3,
    )?;
    let (lo, _) = brick.bounds();
    let corner = |m: &posegrasp::geometry::mesh::TriMesh, o: Vector3<f64>| {
        posegrasp::geometry::mesh::TriMesh::new(m.vertices.iter().map(|v| v + o).collect(), m.triangles.clone())
    };
    let tactile_models = [
        ("tactile brick (origin at a corner)", ObjectModel::new(Shape::Mesh(Arc::new(corner(&brick, -lo)?)))),
        (
            "tactile blob",
            ObjectModel::new(Shape::Mesh(Arc::new(corner(&blob_mesh(0.04, 10, 16), Vector3::new(0.04, 0.01, 0.0))?))),
        ),
        ("tactile cylinder", ObjectModel::new(Shape::Cylinder { radius: 0.025, half_height: 0.06 })),
    ];
    for (case, model) in &tactile_models {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let noise = rand_distr::Normal::new(0.0, 0.003).expect("valid");
        let at = pose(Vector3::new(0.3, 0.05, 0.04), nalgebra::UnitQuaternion::from_euler_angles(0.4, -0.7, 1.1));
        use rand_distr::Distribution;
        let cloud: Vec<Vector3<f64>> = (0..45)
            .map(|_| {
                let p = (at * Point3::from(model.shape.sample_surface(&mut rng).point)).coords;
                p + Vector3::new(noise.sample(&mut rng), noise.sample(&mut rng), noise.sample(&mut rng))
            })
            .collect();
        b.filter_case(case, model, &cloud, view, &tactile);
    }
    Ok(())
}
