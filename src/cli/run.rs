//! `posegrasp run SCENE --out DIR`: every stage headless; report.json, particles.csv, cloud.xyz
//! and the figures into the folder, a summary on the terminal.

use super::common::{apply_sets, load_scene, render_context, run_state_with_views, PlotArgs};
use anyhow::{Context, Result};
use posegrasp::geometry::cloud_io;
use posegrasp::pipeline;
use posegrasp::render::views::RunView;
use posegrasp::scene::Scene;
use std::path::{Path, PathBuf};

/// Run every stage on a scene and write report.json, particles.csv, the figures and the stage
/// plots into --out.
#[derive(clap::Args)]
pub(crate) struct RunArgs {
    scene: PathBuf,
    #[arg(long)]
    out: PathBuf,
    /// Override the scene's seed.
    #[arg(long)]
    seed: Option<u64>,
    /// Do not write the figures (stereo.png, overview.png, …) nor the stage plots
    /// (filter_iterations, particle_weights, grasp_scores, path_cost).
    #[arg(long)]
    no_figures: bool,
    #[command(flatten)]
    plots: PlotArgs,
    /// Graphics backend for the figures: gl, vulkan or all (default: the scene's, WGPU_BACKEND, all).
    #[arg(long)]
    backend: Option<posegrasp::render::Backend>,
    /// Set a parameter before running, `section.field=value` (TOML value), repeatable.
    #[arg(long = "set")]
    set: Vec<String>,
    /// Roots searched for the robot's and hand's `package://name/…` meshes, before the
    /// scene's `robot.package_path` (repeatable).
    #[arg(long = "package-path")]
    package_path: Vec<PathBuf>,
    /// Take up to N next best views while the verdict says "observe again": the rig moved to
    /// the best-scored candidate of `[nbv]`, simulated, added to the estimate; each round is
    /// written to views.json.
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u64).range(0..=20))]
    views: u64,
}

/// The standard figure set of a run.
fn figures(
    sc: &Scene,
    report: &pipeline::RunReport,
    est: &posegrasp::estimation::Estimate,
    an: &posegrasp::analysis::Analysis,
    images: Option<&pipeline::images::ImageCloud>,
    backend: Option<posegrasp::render::Backend>,
    out: &Path,
) -> Result<Vec<PathBuf>> {
    let ctx = render_context(sc, backend)?;
    let figs = posegrasp::render::views::Figures::new(&ctx, sc)?;
    let cloud = report.sensor.cloud();
    Ok(figs.write_set(sc, &RunView { images, ..RunView::of_run(report, est, an, &cloud) }, out)?)
}

/// What perception from images found (counts, time), on the terminal.
fn say_perception(p: &pipeline::images::PerceptionReport) {
    let c = &p.counts;
    eprintln!(
        "  images ({}): {} left / {} right features, {} matches (removed {} by distance, {} by ratio, {} by the left-right check){}; segmentation {:.0} ms, matching {:.0} ms",
        p.images,
        c.left_features,
        c.right_features,
        c.matches,
        c.removed_by_distance,
        c.removed_by_ratio,
        c.removed_by_left_right,
        p.false_matches.map(|f| format!(", {f} farther than 1 cm from the true surface")).unwrap_or_default(),
        p.segment_ms,
        p.match_ms
    );
}

/// The grasp ranking's outcome on the terminal.
fn say_grasp(g: &posegrasp::grasp::GraspReport) {
    let kept = g.candidates.iter().filter(|c| c.status.is_ok()).count();
    match g.best {
        Some(b) => {
            let c = &g.candidates[b];
            let a = c.candidate.approach;
            eprintln!(
                "  grasp: {kept}/{} candidates kept, best #{b} approaching along [{:.2}, {:.2}, {:.2}] with score {:.3} over {} hypotheses ({:.0} ms)",
                g.candidates.len(), a[0], a[1], a[2], c.score, g.hypotheses, g.wall_ms
            );
        }
        None if kept > 0 => eprintln!(
            "  grasp: {kept}/{} candidates kept, none succeeds on any hypothesis ({:.0} ms)",
            g.candidates.len(),
            g.wall_ms
        ),
        None => eprintln!("  grasp: no candidate kept of {} ({:.0} ms)", g.candidates.len(), g.wall_ms),
    }
    for w in &g.warnings {
        eprintln!("  grasp: warning: {w}");
    }
}

/// The reach plans on the terminal.
fn say_planning(p: &posegrasp::planning::PlanningReport) {
    let line = |label: &str, r: &posegrasp::planning::PathReport| {
        if r.success {
            eprintln!(
                "  {label}: {} points, min clearance {:.1} mm, max cost {:.1}, integral {:.1}, trees {}+{} ({:.0} ms)",
                r.path.len(),
                r.min_clearance_m * 1e3,
                r.max_cost,
                r.integral_cost,
                r.tree_sizes[0],
                r.tree_sizes[1],
                r.wall_ms
            );
        } else {
            eprintln!("  {label}: failed: {}", r.reason.as_deref().unwrap_or("?"));
        }
    };
    for po in &p.passed_over {
        eprintln!("  planning: passed over grasp #{}: {}", po.candidate, po.reason);
    }
    line("planning (T-RRT)", &p.result);
    if let Some(b) = &p.baseline {
        line("baseline (RRT-Connect)", b);
    }
}

/// `posegrasp run …`.
pub(crate) fn run(a: RunArgs) -> Result<()> {
    let plot_options = a.plots.options()?;
    let mut sc = load_scene(&a.scene, &a.package_path)?;
    if let Some(s) = a.seed {
        sc.file.seed = s;
    }
    apply_sets(&mut sc, &a.set)?;
    let out = &a.out;
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create the output folder", out.display()))?;
    let (state, report, rounds) = run_state_with_views(&sc, a.backend, a.views as usize)?;
    if a.views > 0 {
        for (k, r) in rounds.iter().enumerate() {
            eprintln!("view round {}: verdict {}", k + 1, r.verdict);
            super::nbv::say(&r.nbv);
        }
        if rounds.is_empty() {
            eprintln!("views: none taken (the verdict did not say observe_again)");
        }
        pipeline::write_json(&out.join("views.json"), &rounds)?;
    }
    let (est, an) = (state.estimate.clone().context("estimate")?, state.analysis.clone().context("analysis")?);
    let images = state.cloud.as_ref().and_then(|c| c.images.clone());
    if let Some(p) = &report.sensor.perception {
        say_perception(p);
    }
    pipeline::write_json(&out.join("report.json"), &report)?;
    pipeline::write_particles_csv(&out.join("particles.csv"), &est, &an)?;
    let pts = report.sensor.cloud();
    cloud_io::write_xyz(&out.join("cloud.xyz"), &pts)?;
    let e = &report.evaluation;
    let v = &report.estimation.verdict;
    eprintln!(
        "{}: {} points, {} particles in {} clusters, filter {:.0} ms; mean pose error {:.1} mm / {:.1}°; verdict: {}{}",
        sc.name,
        pts.len(),
        est.particles.len(),
        an.clusters.len(),
        est.wall_ms,
        e.mean_position_error_m * 1e3,
        e.mean_rotation_error_deg,
        v.decision,
        if v.reasons.is_empty() { String::new() } else { format!(" ({})", v.reasons.join("; ")) }
    );
    for i in &report.icp {
        eprintln!(
            "  ICP {:?}: error {:.1} mm / {:.1}° after {} iterations",
            i.result.variant,
            i.position_error_m * 1e3,
            i.rotation_error_deg,
            i.result.iterations
        );
    }
    say_grasp(&report.grasp);
    if let Some(p) = &report.planning {
        say_planning(p);
    }
    eprintln!("wrote {}", out.join("report.json").display());
    if !a.no_figures && sc.file.render.figures {
        let planning = report.planning.as_ref();
        match pipeline::plots::write_stage_plots(out, &est, &report.grasp, planning, &plot_options) {
            Ok((written, skipped)) => {
                for why in skipped {
                    eprintln!("  plot not written: {why}");
                }
                eprintln!("wrote {} stage plots ({})", written.len(), plot_options.format.extension());
            }
            Err(e) => eprintln!("warning: no stage plots: {}", posegrasp::report::chain(&e)),
        }
        let t = std::time::Instant::now();
        match figures(&sc, &report, &est, &an, images.as_deref(), a.backend, out) {
            Ok(files) => eprintln!(
                "wrote {} figures into {} ({:.0} ms)",
                files.len(),
                out.display(),
                t.elapsed().as_secs_f64() * 1e3
            ),
            Err(e) => eprintln!("warning: no figures: {}", super::chain(&e)),
        }
    }
    Ok(())
}
