//! `posegrasp` command line: run a scene headless, estimate a pose on user data, benchmark.

mod bench;
mod cli;

use anyhow::{bail, Context, Result};
use clap::Parser;
use cli::{experiment, grasp_check, heldout_run, stereo, Cli, Command, StereoArgs};
use nalgebra::Vector3;
use posegrasp::estimation::ScalingSeriesParams;
use posegrasp::geometry::{cloud_io, mesh_io, ObjectModel, Shape, Symmetry};
use posegrasp::pipeline;
use posegrasp::render::layers::Layers;
use posegrasp::render::views::RunView;
use posegrasp::scene::Scene;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Sets `section.field` (dotted) of `v` to a TOML value written as text (else a string).
fn set_toml_field(v: &mut toml::Value, setting: &str) -> Result<()> {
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
fn apply_sets(scene: &mut Scene, sets: &[String]) -> Result<()> {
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
    let mut state = posegrasp::pipeline::RunState::new(scene.clone());
    state.set_scene_file(file).map_err(|e| anyhow::anyhow!("--set: {e}"))?;
    *scene = (*state.scene).clone();
    Ok(())
}

/// Runs every stage of a scene, rendering its stereo captures when `[sensor] source = "images"`
/// has no recorded pair.
fn run_state(
    sc: &Scene,
    ctl: &posegrasp::control::Control,
    backend: Option<posegrasp::render::Backend>,
) -> Result<(pipeline::RunState, pipeline::RunReport)> {
    let captures = if pipeline::images::needs_captures(sc) {
        Some(posegrasp::render::views::RenderedCaptures::shared(&render_context(sc, backend)?))
    } else {
        None
    };
    let state = pipeline::run_scene_state(sc, ctl, captures)?;
    let report = state.report().context("the run left a stage uncomputed")?;
    Ok((state, report))
}

/// An offscreen context on the backend asked for, else the scene's, else `WGPU_BACKEND`'s.
/// Where along its path `render` draws the robot: one fraction (`--robot-at`), `--frames` of
/// them from 0 to 1, or none; checked before anything runs.
fn robot_path_fractions(
    robot_at: Option<f64>,
    frames: Option<usize>,
    baseline: bool,
    raw: bool,
    view: posegrasp::render::views::View,
) -> Result<Option<Vec<f64>>> {
    use posegrasp::render::views::View;
    let ts = match (robot_at, frames) {
        (Some(t), _) if !(0.0..=1.0).contains(&t) => bail!("--robot-at {t}: a fraction of the path in [0, 1]"),
        (Some(t), _) => vec![t],
        (None, Some(n)) if !(2..=1000).contains(&n) => bail!("--frames {n}: an image count in [2, 1000]"),
        (None, Some(n)) => (0..n).map(|k| k as f64 / (n - 1) as f64).collect(),
        (None, None) if baseline => bail!("--baseline: follows a path with --robot-at or --frames"),
        (None, None) => return Ok(None),
    };
    if raw || matches!(view, View::Stereo | View::Left | View::Right) {
        bail!("--robot-at / --frames: the robot is drawn in the 3-D views (3d, particles, grasps, path)");
    }
    Ok(Some(ts))
}

fn render_context(sc: &Scene, backend: Option<posegrasp::render::Backend>) -> Result<posegrasp::render::RenderContext> {
    Ok(posegrasp::render::RenderContext::headless(backend.or(sc.file.render.backend))?)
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

/// A progress bar for the stages of a run (per-mille of the running stage).
fn stage_bar() -> indicatif::ProgressBar {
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

fn load_model(spec: &str, scale: f64, axis: Option<Vector3<f64>>) -> Result<ObjectModel> {
    let mut model = if Path::new(spec).exists() || !spec.contains(':') {
        let mesh = mesh_io::load_mesh(Path::new(spec), scale)?;
        ObjectModel::new(Shape::Mesh(Arc::new(mesh)))
    } else {
        posegrasp::scene::parse_primitive(spec)?
    };
    if let Some(a) = axis {
        if a.norm() < 1e-9 {
            bail!("--symmetry-axis must be a non-zero vector");
        }
        model.symmetry = Symmetry::custom(&[], Some(a));
    }
    Ok(model)
}

/// An error and its causes, each said once: a cause whose text the message before it already
/// holds (an error that writes its source into its own message) is not repeated.
fn said_once(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1).map(|c| c.to_string()) {
        if !text.contains(&cause) {
            text = format!("{text}: {cause}");
        }
    }
    text
}

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", said_once(&e));
            std::process::ExitCode::from(1)
        }
    }
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if n == 0 {
            bail!("--threads must be ≥ 1");
        }
        rayon::ThreadPoolBuilder::new().num_threads(n).build_global().context("setting up the thread pool")?;
    }
    match cli.command {
        Command::Run { scene, out, seed, no_figures, backend, set, package_path } => {
            let mut sc = load_scene(&scene, &package_path)?;
            if let Some(s) = seed {
                sc.file.seed = s;
            }
            apply_sets(&mut sc, &set)?;
            std::fs::create_dir_all(&out)
                .with_context(|| format!("{}: cannot create the output folder", out.display()))?;
            let (pb, ctl) = stage_progress(&sc);
            let (state, report) = run_state(&sc, &ctl, backend)?;
            let (est, an) = (state.estimate.clone().context("estimate")?, state.analysis.clone().context("analysis")?);
            let images = state.cloud.as_ref().and_then(|c| c.images.clone());
            pb.finish_and_clear();
            if let Some(p) = &report.sensor.perception {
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
            let g = &report.grasp;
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
            if let Some(p) = &report.planning {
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
            eprintln!("wrote {}", out.join("report.json").display());
            if !no_figures && sc.file.render.figures {
                let t = std::time::Instant::now();
                let written = figures(&sc, &report, &est, &an, images.as_deref(), backend, &out);
                match written {
                    Ok(files) => eprintln!(
                        "wrote {} figures into {} ({:.0} ms)",
                        files.len(),
                        out.display(),
                        t.elapsed().as_secs_f64() * 1e3
                    ),
                    Err(e) => eprintln!("warning: no figures: {}", said_once(&e)),
                }
            }
        }
        Command::Render { scene, view, size, raw, seed, backend, robot_at, frames, baseline, package_path, out } => {
            check_output_file(&out, &["png"])?;
            let mut sc = load_scene(&scene, &package_path)?;
            if let Some(s) = seed {
                sc.file.seed = s;
            }
            let view = posegrasp::render::views::View::parse(&view)?;
            let along = robot_path_fractions(robot_at, frames, baseline, raw, view)?;
            let ctx = render_context(&sc, backend)?;
            let figs = posegrasp::render::views::Figures::new(&ctx, &sc)?;
            use posegrasp::render::views::{Eye, View};
            let img = if raw {
                let eye = match view {
                    View::Left => Eye::Left,
                    View::Right => Eye::Right,
                    _ => bail!("--raw renders a camera capture: use --view left or --view right"),
                };
                let r = figs.capture(&sc, eye)?;
                let depth = out.with_extension("depth.png");
                posegrasp::render::views::write_depth_png(&depth, &r)?;
                eprintln!("wrote {}", depth.display());
                r.image
            } else {
                let (pb, ctl) = stage_progress(&sc);
                let (state, report) = run_state(&sc, &ctl, backend)?;
                pb.finish_and_clear();
                let (est, an) =
                    (state.estimate.clone().context("estimate")?, state.analysis.clone().context("analysis")?);
                let images = state.cloud.as_ref().and_then(|c| c.images.clone());
                let (w, h) = size.unwrap_or((sc.file.render.width, sc.file.render.height));
                let cloud = report.sensor.cloud();
                let run = RunView { images: images.as_deref(), ..RunView::of_run(&report, &est, &an, &cloud) };
                if let Some(ts) = along {
                    let followed =
                        report.planning.as_ref().map(|p| if baseline { p.baseline.as_ref() } else { Some(&p.result) });
                    match followed {
                        None => bail!("{}: no path to follow: planning.enabled = false", scene.display()),
                        Some(None) => bail!("{}: no path to follow: planning.baseline = false", scene.display()),
                        Some(Some(p)) if !p.success => bail!(
                            "{}: no path to follow: planning failed ({})",
                            scene.display(),
                            p.reason.as_deref().unwrap_or("no reason given")
                        ),
                        _ => {}
                    }
                    let base = Layers::of_view(view, sc.file.render.particles);
                    let layers = |t: f64| Layers { robot: true, robot_at: t, robot_on_baseline: baseline, ..base };
                    if let [t] = ts[..] {
                        figs.view_3d_with(&sc, &run, view, &layers(t), w, h)?
                    } else {
                        let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("frame").to_string();
                        for (k, &t) in ts.iter().enumerate() {
                            let img = figs.view_3d_with(&sc, &run, view, &layers(t), w, h)?;
                            let path = out.with_file_name(format!("{stem}_{k:03}.png"));
                            img.save(&path).with_context(|| format!("{}: cannot write the image", path.display()))?;
                        }
                        eprintln!(
                            "wrote {} frames {}_000.png … {}_{:03}.png ({w}×{h}, {})",
                            ts.len(),
                            stem,
                            stem,
                            ts.len() - 1,
                            ctx.describe()
                        );
                        return Ok(());
                    }
                } else {
                    figs.view(&sc, &run, view, w, h)?
                }
            };
            img.save(&out).with_context(|| format!("{}: cannot write the image", out.display()))?;
            eprintln!("wrote {} ({}×{}, {})", out.display(), img.width(), img.height(), ctx.describe());
        }
        Command::Estimate {
            model,
            cloud,
            viewpoint,
            no_visibility,
            seed,
            scale,
            cloud_scale,
            symmetry_axis,
            params,
            out,
        } => {
            let m = load_model(&model, scale, symmetry_axis)?;
            if !(cloud_scale.is_finite() && cloud_scale > 0.0 && cloud_scale <= 1e6) {
                bail!("--cloud-scale {cloud_scale}: a finite number in (0, 1000000]");
            }
            let (pts, cov) = cloud_io::load_cloud_with_covariance(&cloud)?;
            let pts: Vec<Vector3<f64>> = pts.into_iter().map(|p| p * cloud_scale).collect();
            let cov: Option<Vec<nalgebra::Matrix3<f64>>> =
                cov.map(|c| c.into_iter().map(|m| m * (cloud_scale * cloud_scale)).collect());
            let pf = read_params(params.as_deref())?;
            let mut filter = pf.filter;
            if no_visibility {
                filter.visibility = false;
            } else if viewpoint.is_none() {
                bail!("give --viewpoint x,y,z (the sensor position, for the visible-surface constraint) or --no-visibility");
            }
            let pb = progress_bar(filter.tied_to_noise().iterations as u64);
            pb.set_message("scaling series");
            let tick = |n: usize, total: usize| {
                pb.set_length(total as u64);
                pb.set_position(n as u64)
            };
            let (est, an) = pipeline::estimate_and_analyse_with_noise(
                &pts,
                cov.as_deref(),
                &m,
                viewpoint,
                &filter,
                &pf.analysis,
                seed,
                Some(&tick),
            )
            .with_context(|| format!("{} with model {model}", cloud.display()))?;
            pb.finish_and_clear();
            let rep = pipeline::estimation_report(&est, &an, viewpoint, &filter, &pf.analysis, seed);
            if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
            }
            pipeline::write_json(&out, &rep)?;
            let noise = match &est.noise {
                posegrasp::estimation::scaling_series::NoiseModel::PerPoint { schedule_sigma_m, .. } => format!(
                    "each point's own covariance (from the PLY; median σ along the rays {:.2} mm)",
                    schedule_sigma_m * 1e3
                ),
                posegrasp::estimation::scaling_series::NoiseModel::Common { sigma_m } => match &cov {
                    Some(_) => format!("σ = {sigma_m:?} m for every point (filter.noise_model = \"common\"; the PLY's covariances not used)"),
                    None => format!("σ = {sigma_m:?} m"),
                },
            };
            eprintln!(
                "{} particles, {} clusters, {:.0} ms; noise: {noise}; verdict: {}{}; wrote {}",
                est.particles.len(),
                an.clusters.len(),
                rep.wall_ms,
                rep.verdict.decision,
                if rep.verdict.reasons.is_empty() {
                    String::new()
                } else {
                    format!(" — {}", rep.verdict.reasons.join("; "))
                },
                out.display()
            );
        }
        Command::Experiment(e) => experiment(e)?,
        Command::Grasp(g) => grasp_check(g)?,
        Command::Heldout(h) => heldout_run(h)?,
        Command::Stereo {
            left,
            right,
            calibration,
            calibration_right,
            roi,
            mask,
            mask_right,
            out,
            figure,
            json,
            pixel_noise,
        } => stereo(StereoArgs {
            pixel_noise,
            left,
            right,
            calibration,
            calibration_right,
            roi,
            mask,
            mask_right,
            out,
            figure,
            json,
        })?,
        Command::Bench { quick, out, only } => bench::run(quick, out.as_deref(), only.as_deref())?,
        Command::Gui { scene, screenshot, size, set, package_path, tab, backend } => {
            let path = scene.unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/box_front.toml"));
            if let Some(out) = &screenshot {
                check_output_file(out, &["png"])?;
            }
            let mut sc = load_scene(&path, &package_path)?;
            apply_sets(&mut sc, &set)?;
            match screenshot {
                None => posegrasp::app::run_window(sc, size).map_err(anyhow::Error::msg)?,
                Some(out) => {
                    let gpu = posegrasp::app::headless::headless_gpu(backend)?;
                    let off = posegrasp::app::headless::Offscreen::new(gpu.clone(), size.0, size.1);
                    let mut bench = posegrasp::app::Workbench::new(sc, Some(gpu), || {});
                    bench.tab = match tab.as_str() {
                        "3d" => posegrasp::app::Tab::Scene3d,
                        "stereo" => posegrasp::app::Tab::Stereo,
                        "both" => posegrasp::app::Tab::Both,
                        other => bail!("--tab {other}: allowed 3d, stereo, both"),
                    };
                    bench.start();
                    // The run's stages on the terminal while it goes (the window shows them in its
                    // status bar).
                    let pb = stage_bar();
                    let t = std::time::Instant::now();
                    let mut stage = String::new();
                    while !bench.wait_idle(std::time::Duration::from_millis(100)) {
                        if t.elapsed() > std::time::Duration::from_secs(600) {
                            pb.abandon();
                            bail!("the run did not finish in 10 minutes");
                        }
                        if let Some(p) = bench.progress() {
                            if p.stage != stage {
                                stage.clone_from(&p.stage);
                                pb.reset();
                            }
                            pb.set_message(format!("{} {}: {}", bench.state.scene.name, p.stage, p.label));
                            pb.set_position((p.fraction * 1000.0) as u64);
                        }
                    }
                    pb.finish_and_clear();
                    if let Some(e) = &bench.last_error {
                        eprintln!("warning: {e}");
                    }
                    // Two frames: the first lays the window out, the second draws it settled.
                    let t = std::time::Instant::now();
                    off.frame(&mut bench, vec![]).map_err(anyhow::Error::msg)?;
                    let first = t.elapsed().as_secs_f64() * 1e3;
                    let t = std::time::Instant::now();
                    let img = off.frame(&mut bench, vec![]).map_err(anyhow::Error::msg)?;
                    let settled = t.elapsed().as_secs_f64() * 1e3;
                    eprintln!(
                        "first frame {first:.0} ms (views drawn), settled frame {settled:.0} ms (egui + read-back)"
                    );
                    img.save(&out).with_context(|| format!("{}: cannot write the image", out.display()))?;
                    eprintln!("wrote {} ({}×{})", out.display(), img.width(), img.height());
                }
            }
        }
        Command::Robot { urdf, package_path, joints } => {
            let robot = posegrasp::robot::RobotModel::load(&urdf, &package_path)?;
            let mut named = Vec::new();
            for item in joints.split(',').map(str::trim).filter(|s| !s.is_empty()) {
                let (n, v) = item.split_once('=').with_context(|| format!("--joints: `{item}` is not name=value"))?;
                let v: f64 =
                    v.trim().parse().with_context(|| format!("--joints: `{item}`: the value is not a number"))?;
                if !v.is_finite() {
                    bail!("--joints: `{item}`: the value must be finite");
                }
                named.push((n.trim().to_string(), v));
            }
            let q = robot.configuration(&named)?;
            let poses = robot.forward(&posegrasp::math::Pose::identity(), &q);
            let report = posegrasp::robot::report::describe(&robot, &q, &poses);
            println!("{}", serde_json::to_string_pretty(&report)?);
        }
    }
    Ok(())
}
