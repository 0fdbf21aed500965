//! `posegrasp gui [SCENE]`: the interactive workbench, or with `--screenshot` the whole window
//! drawn once offscreen after every stage has run.

use super::common::{apply_sets, check_output_file, load_scene, stage_bar};
use super::parse_size;
use anyhow::{bail, Context, Result};
use posegrasp::app::{headless, Tab, Workbench};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Open the interactive workbench on a scene (default: the bundled box_front).
#[derive(clap::Args)]
pub(crate) struct GuiArgs {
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
    /// Roots searched for the robot's and hand's `package://name/…` meshes, before the
    /// scene's `robot.package_path` (repeatable).
    #[arg(long = "package-path")]
    package_path: Vec<PathBuf>,
    /// Central view of the screenshot.
    #[arg(long, value_enum, default_value = "both")]
    tab: Tab,
    /// gl, vulkan or all (the screenshot's device; default: WGPU_BACKEND, all).
    #[arg(long)]
    backend: Option<posegrasp::render::Backend>,
}

/// `posegrasp gui …`.
pub(crate) fn run(a: GuiArgs) -> Result<()> {
    let path = a.scene.unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/box_front.toml"));
    if let Some(out) = &a.screenshot {
        check_output_file(out, &["png"])?;
    }
    let mut sc = load_scene(&path, &a.package_path)?;
    apply_sets(&mut sc, &a.set)?;
    let Some(out) = a.screenshot else {
        return posegrasp::app::run_window(sc, a.size).map_err(anyhow::Error::msg);
    };
    let gpu = headless::headless_gpu(a.backend)?;
    let off = headless::Offscreen::new(gpu.clone(), a.size.0, a.size.1);
    let mut bench = Workbench::new(sc, Some(gpu), || {});
    bench.tab = a.tab;
    bench.start();
    // The run's stages on the terminal while it goes (the window shows them in its status bar).
    let pb = stage_bar();
    let t = Instant::now();
    let mut stage = String::new();
    while !bench.wait_idle(Duration::from_millis(100)) {
        if t.elapsed() > Duration::from_secs(600) {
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
    let t = Instant::now();
    off.frame(&mut bench, vec![]).map_err(anyhow::Error::msg)?;
    let first = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let img = off.frame(&mut bench, vec![]).map_err(anyhow::Error::msg)?;
    let settled = t.elapsed().as_secs_f64() * 1e3;
    eprintln!("first frame {first:.0} ms (views drawn), settled frame {settled:.0} ms (egui + read-back)");
    img.save(&out).with_context(|| format!("{}: cannot write the image", out.display()))?;
    eprintln!("wrote {} ({}×{})", out.display(), img.width(), img.height());
    Ok(())
}
