//! The command line's arguments (clap) and the commands that need more than a few lines:
//! `experiment` and `stereo`.

use clap::{Parser, Subcommand};
use nalgebra::Vector3;
use std::path::PathBuf;

mod experiment;
mod grasp;
mod heldout;
mod stereo;

pub(crate) use experiment::experiment;
pub(crate) use grasp::grasp_check;
pub(crate) use heldout::heldout_run;
pub(crate) use stereo::{stereo, StereoArgs};

#[derive(Parser)]
#[command(
    name = "posegrasp",
    version,
    about = "Grasping objects localized from uncertain point clouds (Saut et al. 2014)"
)]
pub(crate) struct Cli {
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, global = true)]
    pub(crate) threads: Option<usize>,
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand)]
pub(crate) enum Command {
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
        /// Roots searched for the robot's and hand's `package://name/…` meshes, before the
        /// scene's `robot.package_path` (repeatable).
        #[arg(long = "package-path")]
        package_path: Vec<PathBuf>,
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
        /// Set a parameter before running, `section.field=value` (TOML value), repeatable.
        #[arg(long = "set")]
        set: Vec<String>,
        /// Roots searched for the robot's and hand's `package://name/…` meshes, before the
        /// scene's `robot.package_path` (repeatable).
        #[arg(long = "package-path")]
        package_path: Vec<PathBuf>,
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
        /// 3-D views: the robot drawn this fraction of the way along its planned path (0 the
        /// start, 1 the grasp; joint-space arc length), its palm marked.
        #[arg(long, conflicts_with = "frames")]
        robot_at: Option<f64>,
        /// 3-D views: N images of the robot moving along its path (0 to 1), written as
        /// <out stem>_000.png … beside <out>.
        #[arg(long)]
        frames: Option<usize>,
        /// With --robot-at or --frames: follow the RRT-Connect baseline's path instead of T-RRT's.
        #[arg(long)]
        baseline: bool,
        /// Roots searched for the robot's and hand's `package://name/…` meshes, before the
        /// scene's `robot.package_path` (repeatable).
        #[arg(long = "package-path")]
        package_path: Vec<PathBuf>,

        #[arg(long)]
        out: PathBuf,
    },
    /// Estimate the pose distribution of a model from a point cloud file (stages 3–4).
    Estimate {
        /// Mesh file (obj, stl, ply, off) or primitive: box:X,Y,Z | cylinder:R,H | sphere:R (metres).
        #[arg(long)]
        model: String,
        /// Point cloud (ply, pcd, xyz, csv, txt, off), same frame and unit (metres) as the model's
        /// pose. A PLY with the vertex properties cov_xx cov_xy cov_xz cov_yy cov_yz cov_zz (m², as
        /// `posegrasp stereo` writes them) gives each point's own noise; otherwise every point has
        /// filter.noise_sigma_m (--params; default 5 mm).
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
    /// Close the scene's hand on its object at one grasp (a candidate or a palm pose) and say what
    /// happens: the contacts, the push, force closure, why it fails; with neither, every candidate
    /// around the true pose. How to check a new hand. --out writes the replayable record (JSON).
    Grasp(GraspCheck),
    /// Monte-Carlo grasp trials: execute each strategy's grasp on the true pose and write
    /// trials.csv, summary.json and plots into --out; `experiment merge DIR… --out DIR` merges
    /// slices.
    Experiment(ExperimentCli),
    /// The filter on the held-out set (320 generated cases no default is tuned on: generated and
    /// published meshes, depth, stereo and tactile clouds, 0–20 % false matches): search misses,
    /// errors and verdicts against each case's truth, into --out (cases.csv, summary.json).
    Heldout(HeldoutCli),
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
        /// Standard deviation of the matched features' pixel coordinates (pixels): a `.ply` --out
        /// gets each point's noise covariance through the triangulation (vertex properties
        /// cov_xx … cov_zz, m²), which `estimate` uses.
        #[arg(long, default_value_t = 0.5)]
        pixel_noise: f64,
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
pub(crate) struct HeldoutCli {
    /// `heldout` (nothing is tuned on it) or `tuning` (other meshes, another seed: choose
    /// defaults here).
    #[arg(long, value_enum, default_value = "heldout")]
    pub(crate) set: posegrasp::heldout::Set,
    /// Run the first N cases of the set (a seeded sample; default: all of it).
    #[arg(long)]
    pub(crate) cases: Option<usize>,
    /// TOML file with [filter] and/or [analysis] tables overriding the defaults.
    #[arg(long)]
    pub(crate) params: Option<PathBuf>,
    /// Tell the filter each case's sensor noise (filter.noise_sigma_m = the case's quoted σ).
    #[arg(long)]
    pub(crate) told_noise: bool,
    /// Give the filter each point's own noise covariance, as the sensor measured it.
    #[arg(long)]
    pub(crate) point_noise: bool,
    /// Also write each case's cloud (PLY with each point's covariance), mesh (OBJ) and truth
    /// (JSON) under --out/cases.
    #[arg(long)]
    pub(crate) export: bool,
    /// Seed of the filter runs (the cases themselves are fixed).
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    #[arg(long)]
    pub(crate) out: PathBuf,
}

#[derive(clap::Args)]
pub(crate) struct GraspCheck {
    /// Scene file (TOML).
    pub(crate) scene: PathBuf,
    /// Index of the candidate among those built around the object's pose (as in report.json's
    /// grasp.candidates when the estimate is the truth).
    #[arg(long, conflicts_with = "palm")]
    pub(crate) candidate: Option<usize>,
    /// The palm link's world pose instead: x,y,z,roll,pitch,yaw (m, degrees).
    #[arg(long, value_parser = parse_pose6, allow_hyphen_values = true)]
    pub(crate) palm: Option<[f64; 6]>,
    /// The object's pose instead of the scene's true pose: x,y,z,roll,pitch,yaw (m, degrees).
    #[arg(long, value_parser = parse_pose6, allow_hyphen_values = true)]
    pub(crate) object: Option<[f64; 6]>,
    /// `section.field=value`: a scene parameter (repeatable).
    #[arg(long = "set")]
    pub(crate) set: Vec<String>,
    /// Roots searched for `package://name/…` meshes (repeatable).
    #[arg(long = "package-path")]
    pub(crate) package_path: Vec<PathBuf>,
    /// Write the closing(s) as JSON: palm pose, joint values open and at contact, contacts,
    /// object pose before and after.
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
}

/// `x,y,z,roll,pitch,yaw` (m, degrees).
pub(crate) fn parse_pose6(s: &str) -> Result<[f64; 6], String> {
    let v: Vec<f64> =
        s.split(',').map(|x| x.trim().parse::<f64>().map_err(|e| format!("{x:?}: {e}"))).collect::<Result<_, _>>()?;
    let a: [f64; 6] =
        v.try_into().map_err(|v: Vec<f64>| format!("need 6 numbers x,y,z,roll,pitch,yaw; got {}", v.len()))?;
    if a.iter().any(|x| !x.is_finite()) {
        return Err("every number must be finite".into());
    }
    Ok(a)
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
    /// Roots searched for the robot's and hand's `package://name/…` meshes, before the scene's
    /// `robot.package_path` (repeatable).
    #[arg(long = "package-path")]
    pub(crate) package_path: Vec<PathBuf>,
    #[arg(long)]
    pub(crate) no_plots: bool,
    #[command(flatten)]
    pub(crate) plots: PlotArgs,
}

/// How the experiment's plots are written.
#[derive(clap::Args)]
pub(crate) struct PlotArgs {
    /// The plots' format: PNG (900 × 600 px), SVG (vector, 7 × 4.67 in, labels as text) or PDF
    /// (the same, its font embedded).
    #[arg(long, value_enum, default_value = "png")]
    pub(crate) format: posegrasp::experiment::plots::PlotFormat,
    /// Resolution of PNG plots: dots per inch of the 7-inch-wide figure, in [10, 2400] (default:
    /// the 900-pixel canvas).
    #[arg(long)]
    pub(crate) dpi: Option<f64>,
}

impl PlotArgs {
    /// The plot options, checked (before any trial runs).
    pub(crate) fn options(&self) -> anyhow::Result<posegrasp::experiment::plots::PlotOptions> {
        use posegrasp::experiment::plots::{PlotFormat, PlotOptions};
        if self.dpi.is_some() && self.format != PlotFormat::Png {
            anyhow::bail!("--dpi applies to --format png only (SVG and PDF are vector, 7 in wide)");
        }
        let options = PlotOptions { format: self.format, dpi: self.dpi };
        options.validate()?;
        Ok(options)
    }
}

pub(crate) fn parse_vec3(s: &str) -> Result<Vector3<f64>, String> {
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

pub(crate) fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("{s:?}: expected WIDTHxHEIGHT, e.g. 1280x720"))?;
    let w: u32 = w.trim().parse().map_err(|_| format!("{s:?}: the width is not a whole number"))?;
    let h: u32 = h.trim().parse().map_err(|_| format!("{s:?}: the height is not a whole number"))?;
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        return Err(format!("{s:?}: width and height must be 16 to 8192 pixels"));
    }
    Ok((w, h))
}

#[cfg(test)]
mod tests {
    /// `docs/cli.md` is generated from the definitions above (clap-markdown): this fails when the
    /// committed page is stale; `POSEGRASP_UPDATE_DOCS=1 cargo test --bin posegrasp` rewrites it.
    #[test]
    fn the_committed_command_line_reference_is_generated_from_these_definitions() {
        let options = clap_markdown::MarkdownOptions::new().title("Command-line reference".into()).show_footer(false);
        let header = "<!-- Generated from src/cli/mod.rs by clap-markdown: do not edit; \
                      `POSEGRASP_UPDATE_DOCS=1 cargo test --bin posegrasp` rewrites it. -->\n\n\
                      [← README](../README.md) · [user guide](guide.md) (the commands at a glance) · \
                      [scene files](scene-format.md) · [output files](output.md)\n\n";
        let text = format!("{header}{}", clap_markdown::help_markdown_custom::<super::Cli>(&options));
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cli.md");
        if std::env::var_os("POSEGRASP_UPDATE_DOCS").is_some() {
            std::fs::write(&path, &text).unwrap();
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == text,
            "docs/cli.md is stale: run `POSEGRASP_UPDATE_DOCS=1 cargo test --bin posegrasp` and commit it"
        );
    }
}
