//! `posegrasp` command line: run a scene headless, estimate a pose on user data, benchmark.

mod bench;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use nalgebra::Vector3;
use posegrasp::estimation::ScalingSeriesParams;
use posegrasp::geometry::{cloud_io, mesh_io, ObjectModel, Shape, Symmetry};
use posegrasp::pipeline;
use posegrasp::render::views::RunView;
use posegrasp::scene::Scene;
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Parser)]
#[command(
    name = "posegrasp",
    version,
    about = "Grasping objects localized from uncertain point clouds (Saut et al. 2014)"
)]
struct Cli {
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Open the interactive workbench on a scene (default: the bundled box_front).
    Gui {
        /// Scene file (TOML).
        scene: Option<PathBuf>,
        /// Draw the whole window once offscreen into this PNG and exit (no display needed).
        #[arg(long)]
        screenshot: Option<PathBuf>,
        /// Window size, WxH.
        #[arg(long, value_parser = parse_size, default_value = "1600x1000")]
        size: (u32, u32),
        /// Set a parameter before running, `section.field=value` (TOML value), repeatable.
        #[arg(long = "set")]
        set: Vec<String>,
        /// Central view of the screenshot: 3d, stereo or both.
        #[arg(long, default_value = "both")]
        tab: String,
        /// gl, vulkan or all (the screenshot's device; default: WGPU_BACKEND, all).
        #[arg(long)]
        backend: Option<posegrasp::render::Backend>,
    },
    /// Run every stage on a scene and write report.json and particles.csv into --out.
    Run {
        scene: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Override the scene's seed.
        #[arg(long)]
        seed: Option<u64>,
        /// Do not write the figures (stereo.png, overview.png, …).
        #[arg(long)]
        no_figures: bool,
        /// Graphics backend for the figures: gl, vulkan or all (default: the scene's, WGPU_BACKEND, all).
        #[arg(long)]
        backend: Option<posegrasp::render::Backend>,
    },
    /// Run a scene and render one view of it offscreen into a PNG.
    Render {
        scene: PathBuf,
        /// stereo | left | right | 3d | particles | grasps | path
        #[arg(long, default_value = "3d")]
        view: String,
        /// Image size WxH of the 3-D views (the stereo views use the cameras' size).
        #[arg(long, value_parser = parse_size)]
        size: Option<(u32, u32)>,
        /// Only the raw camera capture (left/right), and its depth as <out>.depth.png (16-bit mm).
        #[arg(long)]
        raw: bool,
        #[arg(long)]
        seed: Option<u64>,
        /// gl, vulkan or all (default: the scene's, WGPU_BACKEND, all).
        #[arg(long)]
        backend: Option<posegrasp::render::Backend>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Estimate the pose distribution of a model from a point cloud file (stages 3–4).
    Estimate {
        /// Mesh file (obj, stl, ply, off) or primitive: box:X,Y,Z | cylinder:R,H | sphere:R (metres).
        #[arg(long)]
        model: String,
        /// Point cloud (ply, pcd, xyz, csv, txt, off), same frame and unit (metres) as the model's pose.
        #[arg(long)]
        cloud: PathBuf,
        /// Sensor position for the visible-surface constraint.
        #[arg(long, value_parser = parse_vec3, conflicts_with = "no_visibility")]
        viewpoint: Option<Vector3<f64>>,
        /// Switch the visibility constraint off (e.g. tactile data).
        #[arg(long)]
        no_visibility: bool,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Mesh scale (e.g. 0.001 for millimetres).
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
        /// Cloud scale (e.g. 0.001 for a cloud in millimetres); the viewpoint stays in metres.
        #[arg(long, default_value_t = 1.0)]
        cloud_scale: f64,
        /// Declare a continuous symmetry axis of a mesh (model frame), e.g. 0,0,1.
        #[arg(long, value_parser = parse_vec3)]
        symmetry_axis: Option<Vector3<f64>>,
        /// TOML file with [filter] and/or [analysis] tables overriding the defaults.
        #[arg(long)]
        params: Option<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Load a URDF and print its joints and every link's world pose at a configuration (JSON).
    Robot {
        urdf: PathBuf,
        /// Roots searched for `package://name/…` meshes (repeatable).
        #[arg(long = "package-path")]
        package_path: Vec<PathBuf>,
        /// Joint values, `name=value,…` (rad or m); unspecified joints are 0.
        #[arg(long, default_value = "")]
        joints: String,
    },
    /// Monte-Carlo grasp trials: execute each strategy's grasp on the true pose and write
    /// trials.csv, summary.json and plots into --out; `experiment merge DIR… --out DIR` merges
    /// slices.
    Experiment(ExperimentCli),
    /// Perceive a stereo pair (paper §5.1): segment the object, match features along epipolar
    /// lines, triangulate; writes the cloud (PLY, XYZ by extension) for `posegrasp estimate`.
    Stereo {
        #[arg(long)]
        left: PathBuf,
        #[arg(long)]
        right: PathBuf,
        /// Calibration: our TOML, OpenCV's stereo YAML, the left ROS camera_info YAML (with
        /// --calibration-right), or a scene file (its [cameras]).
        #[arg(long)]
        calibration: PathBuf,
        /// The right camera's ROS camera_info YAML (then --calibration is the left one's).
        #[arg(long)]
        calibration_right: Option<PathBuf>,
        /// The object's rectangle in the left image, x,y,w,h (pixels).
        #[arg(long, conflicts_with = "mask")]
        roi: Option<String>,
        /// Object masks instead of a rectangle: the left mask PNG (non-zero = object); the right
        /// one with --mask-right.
        #[arg(long, requires = "mask_right")]
        mask: Option<PathBuf>,
        #[arg(long)]
        mask_right: Option<PathBuf>,
        #[arg(long)]
        out: PathBuf,
        /// Both images with the mask outlines, the matches as lines and the rejected candidates in grey.
        #[arg(long)]
        figure: Option<PathBuf>,
        /// Counts and matches as JSON.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Time the hot stages and print how they scale.
    Bench {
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
    },
}

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
struct ExperimentCli {
    #[command(subcommand)]
    merge: Option<ExperimentSub>,
    #[command(flatten)]
    run: ExperimentRun,
}

#[derive(Subcommand)]
enum ExperimentSub {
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
    },
}

#[derive(clap::Args)]
struct ExperimentRun {
    /// Scene file (TOML): the trials' base.
    #[arg(required = true)]
    scene: Option<PathBuf>,
    /// Number of trials N (default 100).
    #[arg(long)]
    trials: Option<usize>,
    #[arg(long, required = true)]
    out: Option<PathBuf>,
    /// What varies besides the sensor noise: pose, noise, points, outliers, calibration
    /// (comma-separated; default pose).
    #[arg(long)]
    vary: Option<String>,
    /// Run trials A to B−1 of the N only (a job-array task), `A..B`.
    #[arg(long)]
    slice: Option<String>,
    /// Trials run in parallel (results identical to a sequential run).
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// TOML file of experiment parameters (position_box_m, yaw_range_deg, camera_error, …).
    #[arg(long)]
    config: Option<PathBuf>,
    /// `section.field=value`: a scene parameter, or `experiment.field=value` (repeatable).
    #[arg(long = "set")]
    set: Vec<String>,
    /// Skip the reach planning (and the path checks).
    #[arg(long)]
    no_planning: bool,
    #[arg(long)]
    no_plots: bool,
}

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

/// Applies `section.field=value` settings (TOML values) to a scene, validating the result.
fn apply_sets(scene: &mut Scene, sets: &[String]) -> Result<()> {
    if sets.is_empty() {
        return Ok(());
    }
    let mut v: toml::Value = toml::Value::try_from(&scene.file).context("the scene as TOML")?;
    for s in sets {
        set_toml_field(&mut v, s)?;
    }
    let file: posegrasp::scene::SceneFile =
        v.try_into().map_err(|e: toml::de::Error| anyhow::anyhow!("--set: {}", e.message()))?;
    let mut state = posegrasp::pipeline::RunState::new(scene.clone());
    state.set_scene_file(file).map_err(|e| anyhow::anyhow!("--set: {e}"))?;
    *scene = (*state.scene).clone();
    Ok(())
}

fn parse_vec3(s: &str) -> Result<Vector3<f64>, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("{s:?}: expected x,y,z"))?;
    if v.len() != 3 || !v.iter().all(|c| c.is_finite()) {
        return Err(format!("{s:?}: expected three finite numbers x,y,z"));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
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

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("{s:?}: expected WIDTHxHEIGHT, e.g. 1280x720"))?;
    let w: u32 = w.trim().parse().map_err(|_| format!("{s:?}: the width is not a whole number"))?;
    let h: u32 = h.trim().parse().map_err(|_| format!("{s:?}: the height is not a whole number"))?;
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        return Err(format!("{s:?}: width and height must be 16 to 8192 pixels"));
    }
    Ok((w, h))
}

/// A progress bar for the stages of a run (per-mille of the running stage).
fn stage_bar() -> indicatif::ProgressBar {
    let pb = indicatif::ProgressBar::new(1000);
    pb.set_draw_target(indicatif::ProgressDrawTarget::stderr());
    pb.set_style(indicatif::ProgressStyle::with_template("[{bar:30}] {msg}").unwrap().progress_chars("=> "));
    pb
}

fn progress_bar(total: u64) -> indicatif::ProgressBar {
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
struct ParamsFile {
    #[serde(default)]
    filter: ScalingSeriesParams,
    #[serde(default)]
    analysis: posegrasp::analysis::AnalysisParams,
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

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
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
        Command::Run { scene, out, seed, no_figures, backend } => {
            let mut sc = Scene::load(&scene)?;
            if let Some(s) = seed {
                sc.file.seed = s;
            }
            std::fs::create_dir_all(&out)
                .with_context(|| format!("{}: cannot create the output folder", out.display()))?;
            let pb = stage_bar();
            let name = sc.name.clone();
            let bar = pb.clone();
            let ctl = posegrasp::control::Control::with_progress(move |stage, f, label| {
                bar.set_message(format!("{name} {stage}: {label}"));
                bar.set_position((f * 1000.0) as u64);
            });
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
                None => eprintln!("  grasp: no candidate kept of {} ({:.0} ms)", g.candidates.len(), g.wall_ms),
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
                    Err(e) => eprintln!("warning: no figures: {e:#}"),
                }
            }
        }
        Command::Render { scene, view, size, raw, seed, backend, out } => {
            let mut sc = Scene::load(&scene)?;
            if let Some(s) = seed {
                sc.file.seed = s;
            }
            let view = posegrasp::render::views::View::parse(&view)?;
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
                let (state, report) = run_state(&sc, &Default::default(), backend)?;
                let (est, an) =
                    (state.estimate.clone().context("estimate")?, state.analysis.clone().context("analysis")?);
                let images = state.cloud.as_ref().and_then(|c| c.images.clone());
                let (w, h) = size.unwrap_or((sc.file.render.width, sc.file.render.height));
                let cloud = report.sensor.cloud();
                let run = RunView { images: images.as_deref(), ..RunView::of_run(&report, &est, &an, &cloud) };
                figs.view(&sc, &run, view, w, h)?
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
            let pts: Vec<Vector3<f64>> = cloud_io::load_cloud(&cloud)?.into_iter().map(|p| p * cloud_scale).collect();
            let pf: ParamsFile = match &params {
                Some(p) => {
                    let text = std::fs::read_to_string(p).with_context(|| format!("{}: cannot read", p.display()))?;
                    toml::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?
                }
                None => ParamsFile::default(),
            };
            let mut filter = pf.filter;
            if no_visibility {
                filter.visibility = false;
            } else if viewpoint.is_none() {
                bail!("give --viewpoint x,y,z (the sensor position, for the visible-surface constraint) or --no-visibility");
            }
            let pb = progress_bar(filter.iterations as u64);
            pb.set_message("scaling series");
            let tick = |n: usize, _| pb.set_position(n as u64);
            let (est, an) =
                pipeline::estimate_and_analyse(&pts, &m, viewpoint, &filter, &pf.analysis, seed, Some(&tick))
                    .with_context(|| format!("{} with model {model}", cloud.display()))?;
            pb.finish_and_clear();
            let rep = pipeline::estimation_report(&est, &an, viewpoint, &filter, &pf.analysis, seed);
            if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
            }
            pipeline::write_json(&out, &rep)?;
            eprintln!(
                "{} particles, {} clusters, {:.0} ms; verdict: {}; wrote {}",
                est.particles.len(),
                an.clusters.len(),
                rep.wall_ms,
                rep.verdict.decision,
                out.display()
            );
        }
        Command::Experiment(e) => experiment(e)?,
        Command::Stereo { left, right, calibration, calibration_right, roi, mask, mask_right, out, figure, json } => {
            stereo(StereoArgs {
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
            })?
        }
        Command::Bench { quick, out, only } => bench::run(quick, out.as_deref(), only.as_deref())?,
        Command::Gui { scene, screenshot, size, set, tab, backend } => {
            let path = scene.unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/box_front.toml"));
            let mut sc = Scene::load(&path)?;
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
                    if !bench.wait_idle(std::time::Duration::from_secs(600)) {
                        bail!("the run did not finish in 10 minutes");
                    }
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
            let report = posegrasp::robot::model::describe(&robot, &q, &poses);
            println!("{}", serde_json::to_string_pretty(&report)?);
        }
    }
    Ok(())
}

/// `posegrasp experiment …` and `posegrasp experiment merge …`.
fn experiment(cli: ExperimentCli) -> Result<()> {
    use posegrasp::experiment::{self, files, summary, ExperimentParams, Vary};
    if let Some(ExperimentSub::Merge { dirs, out, partial, no_plots }) = cli.merge {
        let merged = files::merge(&dirs, partial)?;
        let (summary, written) = files::write_outputs(&out, &merged, !no_plots)?;
        print!("{}", summary::table(&summary));
        eprintln!("merged {} trials from {} slices; wrote {}", merged.records.len(), dirs.len(), list(&written));
        return Ok(());
    }
    let a = cli.run;
    let (Some(scene_path), Some(out)) = (a.scene, a.out) else { bail!("experiment: give a scene and --out") };
    let mut sc = Scene::load(&scene_path)?;
    let (exp_sets, scene_sets): (Vec<String>, Vec<String>) =
        a.set.into_iter().partition(|s| s.trim_start().starts_with("experiment."));
    apply_sets(&mut sc, &scene_sets)?;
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
    let (summary, mut written) = files::write_outputs(&out, &file, !a.no_plots)?;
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

struct StereoArgs {
    left: PathBuf,
    right: PathBuf,
    calibration: PathBuf,
    calibration_right: Option<PathBuf>,
    roi: Option<String>,
    mask: Option<PathBuf>,
    mask_right: Option<PathBuf>,
    out: PathBuf,
    figure: Option<PathBuf>,
    json: Option<PathBuf>,
}

/// `posegrasp stereo …`.
fn stereo(a: StereoArgs) -> Result<()> {
    use posegrasp::perception::calibration::StereoCalibration;
    use posegrasp::perception::segment::{Roi, SegmentParams};
    use posegrasp::perception::stereo::{perceive, Masking, MatchParams};
    let t0 = std::time::Instant::now();
    let read = |p: &Path| -> Result<image::RgbImage> {
        Ok(image::open(p).map_err(|e| anyhow::anyhow!("{}: not a readable image: {e}", p.display()))?.to_rgb8())
    };
    let (left, right) = (read(&a.left)?, read(&a.right)?);
    let is_scene = std::fs::read_to_string(&a.calibration)
        .map(|t| t.lines().any(|l| l.trim_start().starts_with("[object]")))
        .unwrap_or(false);
    let calib = match &a.calibration_right {
        Some(r) => StereoCalibration::load_ros(&a.calibration, r)?,
        // A scene file: its [cameras].
        None if is_scene => StereoCalibration::from_rig(&Scene::load(&a.calibration)?.rig),
        None => StereoCalibration::load(&a.calibration, Some(left.dimensions()))?,
    };
    let masking = match (&a.roi, &a.mask, &a.mask_right) {
        (Some(r), None, None) => Masking::Roi(Roi::parse(r).map_err(|e| anyhow::anyhow!("--roi {e}"))?),
        (None, Some(l), Some(r)) => {
            let m = |p: &Path| -> Result<image::GrayImage> {
                Ok(image::open(p)
                    .map_err(|e| anyhow::anyhow!("{}: not a readable mask image: {e}", p.display()))?
                    .to_luma8())
            };
            Masking::Masks(m(l)?, m(r)?)
        }
        _ => bail!("give the object's rectangle (--roi x,y,w,h) or both masks (--mask, --mask-right)"),
    };
    let p = perceive(&left, &right, &calib, &masking, &SegmentParams::default(), &MatchParams::default())
        .map_err(|e| anyhow::anyhow!("{} / {}: {e}", a.left.display(), a.right.display()))?;
    let pts = p.cloud.points();
    if pts.is_empty() {
        bail!(
            "{} / {}: no feature matched between the images ({:?})",
            a.left.display(),
            a.right.display(),
            p.cloud.counts
        );
    }
    let ext = a.out.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if ext == "ply" {
        cloud_io::write_ply(&a.out, &pts)?;
    } else {
        cloud_io::write_xyz(&a.out, &pts)?;
    }
    let c = &p.cloud.counts;
    eprintln!(
        "{} left / {} right features, {} with candidates on their epipolar band; removed: {} by descriptor distance, {} by the ratio test, {} by the left-right check; {} matches ({} frame); segmentation {:.0} ms, matching {:.0} ms, in all {:.0} ms → {}",
        c.left_features,
        c.right_features,
        c.with_candidates,
        c.removed_by_distance,
        c.removed_by_ratio,
        c.removed_by_left_right,
        c.matches,
        if p.cloud.world_frame { "world" } else { "left camera" },
        p.segment_ms,
        p.match_ms,
        t0.elapsed().as_secs_f64() * 1e3,
        a.out.display()
    );
    if let Some(f) = &a.figure {
        stereo_figure(&left, &right, &p)
            .save(f)
            .with_context(|| format!("{}: cannot write the figure", f.display()))?;
    }
    if let Some(j) = &a.json {
        pipeline::write_json(
            j,
            &serde_json::json!({
                "counts": c, "matches": p.cloud.matches, "world_frame": p.cloud.world_frame,
                "segment_ms": p.segment_ms, "match_ms": p.match_ms, "right_roi": p.right_roi,
            }),
        )?;
    }
    Ok(())
}

/// Both images side by side, the masks' outlines (green), the matches (yellow lines between
/// their points) and the rejected best candidates (grey).
fn stereo_figure(
    left: &image::RgbImage,
    right: &image::RgbImage,
    p: &posegrasp::perception::stereo::Perceived,
) -> image::RgbImage {
    use imageproc::drawing::{draw_hollow_circle_mut, draw_line_segment_mut};
    let (w, h) = left.dimensions();
    let outlined = |img: &image::RgbImage, mask: &image::GrayImage| {
        let mut rgba = image::DynamicImage::ImageRgb8(img.clone()).to_rgba8();
        posegrasp::render::views::paint_mask_outline(&mut rgba, mask, [40, 220, 60]);
        image::DynamicImage::ImageRgba8(rgba).to_rgb8()
    };
    let mut img = image::RgbImage::new(2 * w, h);
    image::imageops::replace(&mut img, &outlined(left, &p.left_mask), 0, 0);
    image::imageops::replace(&mut img, &outlined(right, &p.right_mask), w as i64, 0);
    let grey = image::Rgb([150, 150, 150]);
    for (l, r) in &p.cloud.rejected {
        draw_line_segment_mut(&mut img, (l[0] as f32, l[1] as f32), ((r[0] + w as f64) as f32, r[1] as f32), grey);
    }
    let yellow = image::Rgb([255, 220, 0]);
    for m in &p.cloud.matches {
        let (a, b) = ((m.left[0] as f32, m.left[1] as f32), ((m.right[0] + w as f64) as f32, m.right[1] as f32));
        draw_line_segment_mut(&mut img, a, b, yellow);
        draw_hollow_circle_mut(&mut img, (a.0 as i32, a.1 as i32), 3, yellow);
        draw_hollow_circle_mut(&mut img, (b.0 as i32, b.1 as i32), 3, yellow);
    }
    img
}
