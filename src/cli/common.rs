//! What several commands share: loading a scene with `--set` and `--package-path`, checking an
//! output path before anything runs, the `--params` file, the offscreen context, and the progress
//! bars on the terminal.

use anyhow::{bail, Context, Result};
use posegrasp::estimation::ScalingSeriesParams;
use posegrasp::pipeline;
use posegrasp::scene::Scene;
use std::path::{Path, PathBuf};

/// Sets `section.field` (dotted) of `v` to a TOML value written as text (else a string).
pub(crate) fn set_toml_field(v: &mut toml::Value, setting: &str) -> Result<()> {
    let (key, value) =
        setting.split_once('=').with_context(|| format!("--set {setting}: expected section.field=value"))?;
    let parsed: toml::Value = toml::from_str::<toml::Table>(&format!("x = {value}"))
        .ok()
        .and_then(|t| t.get("x").cloned())
        .unwrap_or_else(|| toml::Value::String(value.to_string()));
    let parts: Vec<&str> = key.split('.').collect();
    let (last, sections) = parts.split_last().with_context(|| format!("--set {setting}: empty name"))?;
    let mut node = v;
    for p in sections {
        node = node
            .as_table_mut()
            .and_then(|t| t.get_mut(*p))
            .with_context(|| format!("--set {setting}: no section `{p}`"))?;
    }
    // Unknown fields are refused when the value is read back (deny_unknown_fields).
    node.as_table_mut()
        .with_context(|| format!("--set {setting}: `{key}` is not in a table"))?
        .insert(last.to_string(), parsed);
    Ok(())
}

/// Checks before any stage runs that `out` can be written: not a folder, its folder exists, its
/// extension one of `exts`.
pub(crate) fn check_output_file(out: &Path, exts: &[&str]) -> Result<()> {
    if out.is_dir() {
        bail!("{}: is a folder; give a file name", out.display());
    }
    let ext = out.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if !exts.contains(&ext.as_str()) {
        bail!("{}: cannot write a {:?} file here (allowed: {})", out.display(), ext, exts.join(", "));
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        if !dir.is_dir() {
            bail!("{}: the folder {} does not exist", out.display(), dir.display());
        }
    }
    Ok(())
}

/// Loads a scene with the `--package-path` roots and prints what loading its robot and hand read
/// differently from their files (once each).
pub(crate) fn load_scene(path: &Path, package_path: &[PathBuf]) -> Result<Scene> {
    let scene = Scene::load_with_packages(path, package_path)?;
    let s = &scene.grasp_setup;
    let all: std::collections::BTreeSet<&String> = s.robot.warnings.iter().chain(&s.hand.robot.warnings).collect();
    for w in all {
        eprintln!("warning: {w}");
    }
    Ok(scene)
}

/// Applies `section.field=value` settings (TOML values) to a scene, validating the result.
pub(crate) fn apply_sets(scene: &mut Scene, sets: &[String]) -> Result<()> {
    if sets.is_empty() {
        return Ok(());
    }
    let mut v: toml::Value = toml::Value::try_from(&scene.file).context("the scene as TOML")?;
    // Each assignment read back on its own, so that a value of the wrong type names its `--set`.
    let mut file = scene.file.clone();
    for s in sets {
        set_toml_field(&mut v, s)?;
        file = v.clone().try_into().map_err(|e: toml::de::Error| anyhow::anyhow!("--set {s}: {}", e.message()))?;
    }
    let mut state = pipeline::RunState::new(scene.clone());
    state.set_scene_file(file).context("--set")?;
    *scene = (*state.scene).clone();
    Ok(())
}

/// Runs every stage of a scene with its progress on the terminal, rendering its stereo captures
/// when `[sensor] source = "images"` has no recorded pair.
pub(crate) fn run_state(
    sc: &Scene,
    backend: Option<posegrasp::render::Backend>,
) -> Result<(pipeline::RunState, pipeline::RunReport)> {
    run_state_with_views(sc, backend, 0).map(|(s, r, _)| (s, r))
}

/// [`run_state`] with the `--views` policy: up to `views` next best views taken while the
/// verdict says "observe again" ([`pipeline::RunState::observe_until_confident`]), each round
/// returned.
pub(crate) fn run_state_with_views(
    sc: &Scene,
    backend: Option<posegrasp::render::Backend>,
    views: usize,
) -> Result<(pipeline::RunState, pipeline::RunReport, Vec<pipeline::ViewRound>)> {
    let captures = if pipeline::images::needs_captures(sc) {
        Some(posegrasp::render::views::RenderedCaptures::shared(&render_context(sc, backend)?))
    } else {
        None
    };
    let (pb, ctl) = stage_progress(sc);
    let mut state = pipeline::RunState::new(sc.clone());
    state.captures = captures;
    let rounds = state.observe_until_confident(views, &ctl)?;
    pb.finish_and_clear();
    let report = state.report().context("the run left a stage uncomputed")?;
    Ok((state, report, rounds))
}

/// An offscreen context on the backend asked for, else the scene's, else `WGPU_BACKEND`'s.
pub(crate) fn render_context(
    sc: &Scene,
    backend: Option<posegrasp::render::Backend>,
) -> Result<posegrasp::render::RenderContext> {
    Ok(posegrasp::render::RenderContext::headless(backend.or(sc.file.render.backend))?)
}

/// A progress bar for the stages of a run (per-mille of the running stage).
pub(crate) fn stage_bar() -> indicatif::ProgressBar {
    let pb = indicatif::ProgressBar::new(1000);
    pb.set_draw_target(indicatif::ProgressDrawTarget::stderr());
    pb.set_style(
        indicatif::ProgressStyle::with_template("[{bar:30}] {msg} ({elapsed}, stage ETA {eta})")
            .unwrap()
            .progress_chars("=> "),
    );
    pb
}

/// A bar on the terminal for the stages of a run of `sc` (the stage, its progress and ETA), and
/// the control that feeds it.
fn stage_progress(sc: &Scene) -> (indicatif::ProgressBar, posegrasp::control::Control) {
    let pb = stage_bar();
    let name = sc.name.clone();
    let bar = pb.clone();
    let current = std::sync::Mutex::new(String::new());
    let ctl = posegrasp::control::Control::with_progress(move |stage, f, label| {
        // Each stage starts its bar (and its ETA) afresh.
        if let Ok(mut c) = current.lock() {
            if *c != stage {
                *c = stage.to_string();
                bar.reset();
            }
        }
        bar.set_message(format!("{name} {stage}: {label}"));
        bar.set_position((f * 1000.0) as u64);
    });
    (pb, ctl)
}

/// A bar counting the filter's iterations.
pub(crate) fn progress_bar(total: u64) -> indicatif::ProgressBar {
    let pb = indicatif::ProgressBar::new(total);
    pb.set_draw_target(indicatif::ProgressDrawTarget::stderr());
    pb.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} iterations")
            .unwrap()
            .progress_chars("=> "),
    );
    pb
}

/// A `--params` file: [filter] and [analysis] tables.
#[derive(serde::Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct ParamsFile {
    #[serde(default)]
    pub(crate) filter: ScalingSeriesParams,
    #[serde(default)]
    pub(crate) analysis: posegrasp::analysis::AnalysisParams,
}

/// The `--params` file's [filter] and [analysis] tables (the defaults without one).
pub(crate) fn read_params(path: Option<&Path>) -> Result<ParamsFile> {
    match path {
        Some(p) => {
            let text = std::fs::read_to_string(p).with_context(|| format!("{}: cannot read", p.display()))?;
            posegrasp::params::parse_toml_with_preset(&text).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))
        }
        None => Ok(ParamsFile::default()),
    }
}

/// How plots are written (`experiment`'s and `run`'s).
#[derive(clap::Args)]
pub(crate) struct PlotArgs {
    /// The plots' format: PNG (900 × 600 px), SVG (vector, 7 × 4.67 in, labels as text) or PDF
    /// (the same, its font embedded).
    #[arg(long, value_enum, default_value = "png")]
    pub(crate) format: posegrasp::plots::PlotFormat,
    /// Resolution of PNG plots: dots per inch of the 7-inch-wide figure, in [10, 2400] (default:
    /// the 900-pixel canvas).
    #[arg(long)]
    pub(crate) dpi: Option<f64>,
}

impl PlotArgs {
    /// The plot options, checked (before anything runs).
    pub(crate) fn options(&self) -> anyhow::Result<posegrasp::plots::PlotOptions> {
        use posegrasp::plots::{PlotFormat, PlotOptions};
        if self.dpi.is_some() && self.format != PlotFormat::Png {
            anyhow::bail!("--dpi applies to --format png only (SVG and PDF are vector, 7 in wide)");
        }
        let options = PlotOptions { format: self.format, dpi: self.dpi };
        options.validate()?;
        Ok(options)
    }
}
