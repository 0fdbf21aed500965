//! `posegrasp experiment …` and `posegrasp experiment merge …`.

use super::common::{apply_sets, load_scene, render_context, set_toml_field, PlotArgs};
use anyhow::{bail, Context, Result};
use clap::Subcommand;
use posegrasp::pipeline;
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub(crate) struct ExperimentCli {
    #[command(subcommand)]
    pub(crate) merge: Option<ExperimentSub>,
    #[command(flatten)]
    pub(crate) run: ExperimentRun,
}

#[derive(Subcommand)]
pub(crate) enum ExperimentSub {
    /// Merge slices (their --out directories) into the summary one run of all trials gives.
    Merge {
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
        /// Summarise even when some trials are missing.
        #[arg(long)]
        partial: bool,
        #[arg(long)]
        no_plots: bool,
        #[command(flatten)]
        plots: PlotArgs,
    },
}

#[derive(clap::Args)]
pub(crate) struct ExperimentRun {
    /// Scene file (TOML): the trials' base.
    #[arg(required = true)]
    pub(crate) scene: Option<PathBuf>,
    /// Number of trials N (default 100).
    #[arg(long)]
    pub(crate) trials: Option<usize>,
    #[arg(long, required = true)]
    pub(crate) out: Option<PathBuf>,
    /// What varies besides the sensor noise: pose, noise, points, outliers, calibration
    /// (comma-separated; default pose).
    #[arg(long)]
    pub(crate) vary: Option<String>,
    /// Run trials A to B−1 of the N only (a job-array task), `A..B`.
    #[arg(long)]
    pub(crate) slice: Option<String>,
    /// Trials run in parallel (results identical to a sequential run).
    #[arg(long, default_value_t = 1)]
    pub(crate) jobs: usize,
    /// TOML file of experiment parameters (position_box_m, yaw_range_deg, camera_error, …).
    #[arg(long)]
    pub(crate) config: Option<PathBuf>,
    /// `section.field=value`: a scene parameter, or `experiment.field=value` (repeatable).
    #[arg(long = "set")]
    pub(crate) set: Vec<String>,
    /// Skip the reach planning (and the path checks).
    #[arg(long)]
    pub(crate) no_planning: bool,
    /// Also run the strategies that take a second view: distribution_nbv (the next best view
    /// when the verdict is observe_again), distribution_random_view (its control) and
    /// icp_two_views (experiment.views).
    #[arg(long)]
    pub(crate) views: bool,
    /// Also run the strategies that grasp again after a failed grasp: touch_regrasp (the
    /// attempt's contacts re-estimate the pose) and blind_regrasp (the next grasp of the same
    /// ranking) (experiment.touch).
    #[arg(long)]
    pub(crate) touch: bool,
    /// Roots searched for the robot's and hand's `package://name/…` meshes, before the scene's
    /// `robot.package_path` (repeatable).
    #[arg(long = "package-path")]
    pub(crate) package_path: Vec<PathBuf>,
    #[arg(long)]
    pub(crate) no_plots: bool,
    #[command(flatten)]
    pub(crate) plots: PlotArgs,
}

/// `posegrasp experiment …` and `posegrasp experiment merge …`.
pub(crate) fn run(cli: ExperimentCli) -> Result<()> {
    use posegrasp::experiment::{self, files, summary, ExperimentParams, Vary};
    if let Some(ExperimentSub::Merge { dirs, out, partial, no_plots, plots }) = cli.merge {
        let options = plots.options()?;
        let merged = files::merge(&dirs, partial)?;
        let (summary, written, skipped) = files::write_outputs(&out, &merged, (!no_plots).then_some(&options))?;
        say_skipped(&skipped);
        print!("{}", summary::table(&summary));
        eprintln!("merged {} trials from {} slices; wrote {}", merged.records.len(), dirs.len(), list(&written));
        return Ok(());
    }
    let a = cli.run;
    let plot_options = a.plots.options()?;
    let (Some(scene_path), Some(out)) = (a.scene, a.out) else { bail!("experiment: give a scene and --out") };
    let mut sc = load_scene(&scene_path, &a.package_path)?;
    let (exp_sets, scene_sets): (Vec<String>, Vec<String>) =
        a.set.into_iter().partition(|s| s.trim_start().starts_with("experiment."));
    apply_sets(&mut sc, &scene_sets)?;
    // A hand that cannot grasp the object on its true pose makes every rate meaningless: said
    // before any trial runs.
    if let Some(why) =
        posegrasp::grasp::ranking::cannot_grasp_at(&sc.grasp_setup, &sc.model, &sc.true_pose, &sc.file.grasp)?
    {
        bail!("{}: the hand cannot grasp the object: {why}", scene_path.display());
    }
    let mut params = match &a.config {
        Some(p) => {
            let text = std::fs::read_to_string(p).with_context(|| format!("{}: cannot read", p.display()))?;
            toml::from_str::<ExperimentParams>(&text)
                .map_err(|e| anyhow::anyhow!("{}: {}", p.display(), e.message()))?
        }
        None => ExperimentParams::default(),
    };
    if let Some(n) = a.trials {
        params.trials = n;
    }
    if let Some(v) = &a.vary {
        params.vary = Vary::parse_list(v).map_err(|e| anyhow::anyhow!("--vary: {e}"))?;
    }
    if a.no_planning {
        params.planning = false;
    }
    if a.views {
        params.views = true;
    }
    if a.touch {
        params.touch = true;
    }
    if !exp_sets.is_empty() {
        let mut v = toml::Table::new();
        v.insert("experiment".into(), toml::Value::try_from(&params).context("the experiment parameters as TOML")?);
        let mut v = toml::Value::Table(v);
        for s in &exp_sets {
            set_toml_field(&mut v, s)?;
        }
        let t = v.get("experiment").cloned().context("experiment table")?;
        params = t.try_into().map_err(|e: toml::de::Error| anyhow::anyhow!("--set: {}", e.message()))?;
    }
    params.validate().map_err(|e| anyhow::anyhow!("experiment: {e}"))?;
    let slice = match &a.slice {
        None => 0..params.trials,
        Some(s) => {
            let (lo, hi) = s.split_once("..").with_context(|| format!("--slice {s}: expected A..B"))?;
            let lo: usize = lo.trim().parse().with_context(|| format!("--slice {s}: A is not a whole number"))?;
            let hi: usize = hi.trim().parse().with_context(|| format!("--slice {s}: B is not a whole number"))?;
            if lo >= hi || hi > params.trials {
                bail!("--slice {s}: need 0 ≤ A < B ≤ {} (the number of trials)", params.trials);
            }
            lo..hi
        }
    };
    if a.jobs == 0 {
        bail!("--jobs must be ≥ 1");
    }
    let pb = indicatif::ProgressBar::new(slice.len() as u64);
    pb.set_draw_target(indicatif::ProgressDrawTarget::stderr());
    pb.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} trials, {elapsed} elapsed, ETA {eta}")
            .unwrap()
            .progress_chars("=> "),
    );
    pb.set_message(sc.name.clone());
    let t0 = std::time::Instant::now();
    let bar = pb.clone();
    let done = move |_: &experiment::TrialRecord| bar.inc(1);
    let captures = if pipeline::images::needs_captures(&sc) {
        Some(posegrasp::render::views::RenderedCaptures::shared(&render_context(&sc, None)?))
    } else {
        None
    };
    let captures = captures.as_ref();
    let results = if a.jobs > 1 {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(a.jobs).build().context("the trial thread pool")?;
        pool.install(|| experiment::run_trials(&sc, &params, slice.clone(), true, captures, &done))
    } else {
        experiment::run_trials(&sc, &params, slice.clone(), false, captures, &done)
    };
    pb.finish_and_clear();
    let wall_s = t0.elapsed().as_secs_f64();
    let trials_ms: Vec<f64> = results.iter().map(|r| r.1).collect();
    let file = files::TrialsFile {
        scene: sc.name.clone(),
        object: sc.model.shape.describe(),
        parameters: sc.file.clone(),
        params,
        slice: [slice.start, slice.end],
        records: results.into_iter().map(|r| r.0).collect(),
    };
    let (summary, mut written, skipped) = files::write_outputs(&out, &file, (!a.no_plots).then_some(&plot_options))?;
    say_skipped(&skipped);
    let timing = serde_json::json!({
        "trials": trials_ms.len(), "jobs": a.jobs, "wall_s": wall_s, "trial_ms": trials_ms,
    });
    let tpath = out.join("timing.json");
    std::fs::write(&tpath, files::pretty(&timing)).with_context(|| format!("{}: cannot write", tpath.display()))?;
    written.push(tpath);
    print!("{}", summary::table(&summary));
    eprintln!("{} trials in {:.1} s ({} job(s)); wrote {}", file.records.len(), wall_s, a.jobs, list(&written));
    Ok(())
}

fn list(paths: &[PathBuf]) -> String {
    paths.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
}

/// Says which plots were left out and why.
fn say_skipped(skipped: &[String]) {
    for why in skipped {
        eprintln!("plot not written: {why}");
    }
}
