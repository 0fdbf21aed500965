//! `posegrasp render SCENE --view V --out FILE.png`: one view of a run offscreen, a camera's raw
//! capture, or frames of the robot along its path.

use super::common::{check_output_file, load_scene, render_context, run_state};
use super::parse_size;
use anyhow::{bail, Context, Result};
use posegrasp::render::layers::Layers;
use posegrasp::render::views::{Eye, RunView, View};
use std::path::PathBuf;

/// Run a scene and render one view of it offscreen into a PNG, or a 3-D view into SVG or PDF (the
/// rendered image with its colour bar as text and shapes over it).
#[derive(clap::Args)]
pub(crate) struct RenderArgs {
    scene: PathBuf,
    /// Which picture of the run.
    #[arg(long, value_enum, default_value = "3d")]
    view: View,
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
    /// 3-D views: the robot drawn this fraction of the way along its planned path (0 the
    /// start, 1 the grasp; joint-space arc length), its palm marked.
    #[arg(long, conflicts_with = "frames")]
    robot_at: Option<f64>,
    /// 3-D views: N images of the robot moving along its path (0 to 1), written as
    /// <out stem>_000.<ext> … beside <out> (in its format).
    #[arg(long)]
    frames: Option<usize>,
    /// With --robot-at or --frames: follow the RRT-Connect baseline's path instead of T-RRT's.
    #[arg(long)]
    baseline: bool,
    /// Roots searched for the robot's and hand's `package://name/…` meshes, before the
    /// scene's `robot.package_path` (repeatable).
    #[arg(long = "package-path")]
    package_path: Vec<PathBuf>,
    /// The image: `.png`, or for the 3-D views `.svg` / `.pdf` (the rendered image embedded, the
    /// colour bar's labels as text).
    #[arg(long)]
    out: PathBuf,
}

/// The file kind `--out` asks for.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Png,
    Svg,
    Pdf,
}

impl Kind {
    fn of(out: &std::path::Path) -> Kind {
        match out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("svg") => Kind::Svg,
            Some("pdf") => Kind::Pdf,
            _ => Kind::Png,
        }
    }
}

/// Writes a 3-D figure in the kind `path` names.
fn write_figure(path: &std::path::Path, fig: posegrasp::render::views::Figure3d) -> Result<()> {
    let bytes = match Kind::of(path) {
        Kind::Svg => fig.svg()?.into_bytes(),
        Kind::Pdf => fig.pdf()?,
        Kind::Png => {
            fig.png().save(path).with_context(|| format!("{}: cannot write the image", path.display()))?;
            return Ok(());
        }
    };
    std::fs::write(path, bytes).with_context(|| format!("{}: cannot write the figure", path.display()))
}

/// Where along its path `render` draws the robot: one fraction (`--robot-at`), `--frames` of
/// them from 0 to 1, or none; checked before anything runs.
fn robot_path_fractions(a: &RenderArgs) -> Result<Option<Vec<f64>>> {
    let ts = match (a.robot_at, a.frames) {
        (Some(t), _) if !(0.0..=1.0).contains(&t) => bail!("--robot-at {t}: a fraction of the path in [0, 1]"),
        (Some(t), _) => vec![t],
        (None, Some(n)) if !(2..=1000).contains(&n) => bail!("--frames {n}: an image count in [2, 1000]"),
        (None, Some(n)) => (0..n).map(|k| k as f64 / (n - 1) as f64).collect(),
        (None, None) if a.baseline => bail!("--baseline: follows a path with --robot-at or --frames"),
        (None, None) => return Ok(None),
    };
    if a.raw || matches!(a.view, View::Stereo | View::Left | View::Right) {
        bail!("--robot-at / --frames: the robot is drawn in the 3-D views (3d, particles, grasps, path)");
    }
    Ok(Some(ts))
}

/// `posegrasp render …`.
pub(crate) fn run(a: RenderArgs) -> Result<()> {
    let out = &a.out;
    check_output_file(out, &["png", "svg", "pdf"])?;
    let kind = Kind::of(out);
    if kind != Kind::Png && (a.raw || matches!(a.view, View::Stereo | View::Left | View::Right)) {
        bail!(
            "{}: the camera images and stereo views are written as PNG; SVG and PDF hold the 3-D views (3d, particles, grasps, path)",
            out.display()
        );
    }
    let mut sc = load_scene(&a.scene, &a.package_path)?;
    if let Some(s) = a.seed {
        sc.file.seed = s;
    }
    let view = a.view;
    let along = robot_path_fractions(&a)?;
    let ctx = render_context(&sc, a.backend)?;
    let figs = posegrasp::render::views::Figures::new(&ctx, &sc)?;
    let img = if a.raw {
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
        let (state, report) = run_state(&sc, a.backend)?;
        let (est, an) = (state.estimate.clone().context("estimate")?, state.analysis.clone().context("analysis")?);
        let images = state.cloud.as_ref().and_then(|c| c.images.clone());
        let (w, h) = a.size.unwrap_or((sc.file.render.width, sc.file.render.height));
        let cloud = report.sensor.cloud();
        let run = RunView { images: images.as_deref(), ..RunView::of_run(&report, &est, &an, &cloud) };
        let Some(ts) = along else {
            if kind != Kind::Png {
                let layers = Layers::of_view(view, sc.file.render.particles);
                write_figure(out, figs.view_3d_parts(&sc, &run, view, &layers, w, h)?)?;
                eprintln!("wrote {} ({w}×{h}, {})", out.display(), ctx.describe());
                return Ok(());
            }
            let img = figs.view(&sc, &run, view, w, h)?;
            img.save(out).with_context(|| format!("{}: cannot write the image", out.display()))?;
            eprintln!("wrote {} ({}×{}, {})", out.display(), img.width(), img.height(), ctx.describe());
            return Ok(());
        };
        let scene = a.scene.display();
        let followed = report.planning.as_ref().map(|p| if a.baseline { p.baseline.as_ref() } else { Some(&p.result) });
        match followed {
            None => bail!("{scene}: no path to follow: planning.enabled = false"),
            Some(None) => bail!("{scene}: no path to follow: planning.baseline = false"),
            Some(Some(p)) if !p.success => bail!(
                "{scene}: no path to follow: planning failed ({})",
                p.reason.as_deref().unwrap_or("no reason given")
            ),
            _ => {}
        }
        let base = Layers::of_view(view, sc.file.render.particles);
        let layers = |t: f64| Layers { robot: true, robot_at: t, robot_on_baseline: a.baseline, ..base };
        let ext = out.extension().and_then(|e| e.to_str()).unwrap_or("png").to_ascii_lowercase();
        if let [t] = ts[..] {
            write_figure(out, figs.view_3d_parts(&sc, &run, view, &layers(t), w, h)?)?;
            eprintln!("wrote {} ({w}×{h}, {})", out.display(), ctx.describe());
        } else {
            let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("frame").to_string();
            for (k, &t) in ts.iter().enumerate() {
                let path = out.with_file_name(format!("{stem}_{k:03}.{ext}"));
                write_figure(&path, figs.view_3d_parts(&sc, &run, view, &layers(t), w, h)?)?;
            }
            eprintln!(
                "wrote {} frames {stem}_000.{ext} … {stem}_{:03}.{ext} ({w}×{h}, {})",
                ts.len(),
                ts.len() - 1,
                ctx.describe()
            );
        }
        return Ok(());
    };
    img.save(out).with_context(|| format!("{}: cannot write the image", out.display()))?;
    eprintln!("wrote {} ({}×{}, {})", out.display(), img.width(), img.height(), ctx.describe());
    Ok(())
}
