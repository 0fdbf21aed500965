//! `posegrasp bench`: wall-clock medians of the hot stages on the bundled scenes and on a dense
//! mesh, and how the filter's time grows with the number of points and of triangles.

use anyhow::Result;
use nalgebra::Vector3;
use posegrasp::estimation::{scaling_series, ScalingSeriesParams};
use posegrasp::geometry::{ObjectModel, Shape};
use posegrasp::perception::simulate_stereo_cloud;
use posegrasp::scene::Scene;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

mod filter;
mod gpu;
mod stages;

/// Time the hot stages and print how they scale.
#[derive(clap::Args)]
pub(crate) struct BenchArgs {
    /// Fewer repetitions (for a smoke test).
    #[arg(long)]
    quick: bool,
    /// Also write the numbers as JSON.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Run only the cases whose name contains this text (e.g. `mesh`, `grasp`, `planning`,
    /// `render`).
    #[arg(long)]
    only: Option<String>,
}

#[derive(Serialize, Default)]
pub(super) struct Row {
    case: String,
    points: usize,
    triangles: usize,
    median_ms: f64,
    min_ms: f64,
    /// 90th percentile over seeded runs (planning).
    #[serde(skip_serializing_if = "Option::is_none")]
    p90_ms: Option<f64>,
    particles: usize,
}

pub(super) fn time<F: FnMut() -> usize>(reps: usize, mut f: F) -> (f64, f64, usize) {
    let mut ts = Vec::new();
    let mut n = 0;
    for _ in 0..reps {
        let t = Instant::now();
        n = f();
        ts.push(t.elapsed().as_secs_f64() * 1e3);
    }
    ts.sort_by(f64::total_cmp);
    (ts[ts.len() / 2], ts[0], n)
}

pub(super) fn scene_cloud(scene: &Scene, points: usize, seed: u64) -> Vec<Vector3<f64>> {
    let mut s = scene.file.sensor.clone();
    s.points = points;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    simulate_stereo_cloud(&scene.model, &scene.true_pose, &scene.rig, scene.table_top(), &s, &mut rng)
        .expect("bundled scene is visible")
        .points
}

/// T-RRT from the start to the ranked grasps over seeds `0..runs`: the bench row (median, 90th
/// percentile and fastest wall time; hypotheses in `points`, successes in `particles`), printed.
pub(super) fn plan_seeds(
    name: &str,
    field: &posegrasp::planning::CostField,
    grasp: &posegrasp::grasp::GraspReport,
    params: &posegrasp::planning::PlanningParams,
    runs: u64,
) -> Result<Row> {
    let mut ts = Vec::new();
    let mut ok = 0;
    for seed in 0..runs {
        let r = posegrasp::planning::plan_ranked(field, grasp, params, seed)?;
        ok += r.result.success as usize;
        ts.push(r.result.wall_ms);
    }
    ts.sort_by(f64::total_cmp);
    let (median, p90) = (ts[ts.len() / 2], ts[ts.len() * 9 / 10]);
    eprintln!(
        "planning {name} (T-RRT, {} hypotheses): median {median:.0} ms, 90th percentile {p90:.0} ms, {ok}/{runs} succeeded",
        field.hypotheses.len()
    );
    Ok(Row {
        case: format!("planning {name} (T-RRT), hypotheses in `points`, successes in `particles`"),
        points: field.hypotheses.len(),
        median_ms: median,
        min_ms: ts[0],
        p90_ms: Some(p90),
        particles: ok,
        ..Default::default()
    })
}

/// The cases asked for, their repetitions and the rows measured so far.
pub(super) struct Bench {
    only: Option<String>,
    pub(super) reps: usize,
    pub(super) rows: Vec<Row>,
    /// The bundled scenes' folder.
    pub(super) scenes: PathBuf,
    /// The filter's default parameters.
    pub(super) params: ScalingSeriesParams,
}

impl Bench {
    /// Whether `case` is among those asked for (`--only`).
    pub(super) fn want(&self, case: &str) -> bool {
        self.only.as_deref().is_none_or(|o| case.contains(o))
    }

    /// The Scaling Series on `cloud` timed over the repetitions, printed and added as a row.
    pub(super) fn filter_case(
        &mut self,
        case: &str,
        model: &ObjectModel,
        cloud: &[Vector3<f64>],
        view: Vector3<f64>,
        p: &ScalingSeriesParams,
    ) {
        if !self.want(case) {
            return;
        }
        let (median, min, n) = time(self.reps, || {
            scaling_series(cloud, model, Some(view), p, 1, None).expect("bench input is valid").particles.len()
        });
        let tris = match &model.shape {
            Shape::Mesh(m) => m.triangles.len(),
            _ => 0,
        };
        eprintln!(
            "{case:<40} {:>6} pts {:>6} tris  median {median:>8.1} ms  min {min:>8.1} ms  {n} particles",
            cloud.len(),
            tris
        );
        self.rows.push(Row {
            case: case.into(),
            points: cloud.len(),
            triangles: tris,
            median_ms: median,
            min_ms: min,
            p90_ms: None,
            particles: n,
        });
    }
}

/// `posegrasp bench …`.
pub(crate) fn run(a: BenchArgs) -> Result<()> {
    if let Some(out) = &a.out {
        super::common::check_output_file(out, &["json"])?;
    }
    let mut b = Bench {
        only: a.only,
        reps: if a.quick { 3 } else { 9 },
        rows: Vec::new(),
        scenes: Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes"),
        params: ScalingSeriesParams::default(),
    };
    filter::filter(&mut b)?;
    stages::grasp_ranking(&mut b)?;
    stages::planning_cost(&mut b)?;
    stages::planning(&mut b)?;
    stages::panda_mug(&mut b)?;
    gpu::render(&mut b)?;
    gpu::perception(&mut b)?;
    gpu::workbench(&mut b)?;
    if let Some(path) = &a.out {
        std::fs::write(path, serde_json::to_string_pretty(&b.rows)?)?;
    }
    Ok(())
}
