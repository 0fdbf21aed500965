//! The command line: its arguments (clap) and one file per command, each with its own `run()`.
//! `common` holds what several commands share.

use clap::{Parser, Subcommand};
use nalgebra::Vector3;

mod bench;
mod common;
mod estimate;
mod experiment;
mod grasp;
mod gui;
mod heldout;
mod nbv;
mod render;
mod robot;
mod run;
mod stereo;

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
    Gui(gui::GuiArgs),
    /// Run every stage on a scene and write report.json, particles.csv, the figures and the stage
    /// plots into --out.
    Run(run::RunArgs),
    /// Run a scene and render one view of it offscreen into a PNG, or a 3-D view into SVG or PDF
    /// (the rendered image with its colour bar as text and shapes over it).
    Render(render::RenderArgs),
    /// Estimate the pose distribution of a model from a point cloud file (stages 3–4).
    Estimate(estimate::EstimateArgs),
    /// Load a URDF and print its joints and every link's world pose at a configuration (JSON).
    Robot(robot::RobotArgs),
    /// Close the scene's hand on its object at one grasp (a candidate or a palm pose) and say what
    /// happens: the contacts, the push, force closure, why it fails; with neither, every candidate
    /// around the true pose. How to check a new hand. --out writes the replayable record (JSON).
    Grasp(grasp::GraspCheck),
    /// Monte-Carlo grasp trials: execute each strategy's grasp on the true pose and write
    /// trials.csv, summary.json and plots into --out; `experiment merge DIR… --out DIR` merges
    /// slices.
    Experiment(experiment::ExperimentCli),
    /// The filter on the held-out set (320 generated cases no default is tuned on: generated and
    /// published meshes, depth, stereo and tactile clouds, 0–20 % false matches): search misses,
    /// errors and verdicts against each case's truth, into --out (cases.csv, summary.json).
    Heldout(heldout::HeldoutCli),
    /// Score candidate views by how much each is expected to raise the best grasp's success
    /// (the next best view when the verdict is "observe again"), best first, into --out (JSON).
    Nbv(nbv::NbvArgs),
    /// Perceive a stereo pair (paper §5.1): segment the object, match features along epipolar
    /// lines, triangulate; writes the cloud (PLY, XYZ by extension) for `posegrasp estimate`.
    Stereo(stereo::StereoArgs),
    /// Time the hot stages and print how they scale.
    Bench(bench::BenchArgs),
}

impl Command {
    /// Runs the command.
    pub(crate) fn run(self) -> anyhow::Result<()> {
        match self {
            Command::Gui(a) => gui::run(a),
            Command::Run(a) => run::run(a),
            Command::Render(a) => render::run(a),
            Command::Estimate(a) => estimate::run(a),
            Command::Robot(a) => robot::run(a),
            Command::Grasp(a) => grasp::run(a),
            Command::Experiment(a) => experiment::run(a),
            Command::Heldout(a) => heldout::run(a),
            Command::Nbv(a) => nbv::run(a),
            Command::Stereo(a) => stereo::run(a),
            Command::Bench(a) => bench::run(a),
        }
    }
}

/// An error and its causes, outermost first, joined by ": " ([`posegrasp::report::chain`]).
pub(crate) fn chain(e: &anyhow::Error) -> String {
    let e: &(dyn std::error::Error + 'static) = e.as_ref();
    posegrasp::report::chain(e)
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
        let header = "<!-- Generated from src/cli/ by clap-markdown: do not edit; \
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
