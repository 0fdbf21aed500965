//! `posegrasp nbv SCENE --out views.json`: the candidate views scored for the scene's pose
//! distribution (or an `estimate` output's), best first.

use super::common::{apply_sets, check_output_file, load_scene, run_state};
use anyhow::{bail, Context, Result};
use posegrasp::nbv::{score_views, CandidateView, NbvReport};
use posegrasp::pipeline::{self, ParticleJson, Stage};
use posegrasp::report::PoseJson;
use std::path::PathBuf;

/// Score candidate views by how much each is expected to raise the best grasp's success, and
/// write them, best first, to --out (JSON).
#[derive(clap::Args)]
pub(crate) struct NbvArgs {
    /// The scene: its object, robot, hand, cameras and `[nbv]` candidates.
    scene: PathBuf,
    /// An `estimate` output whose particles are the distribution (a real robot's estimate),
    /// instead of the scene's own run; the grasps are ranked over it.
    #[arg(long)]
    estimate: Option<PathBuf>,
    /// A TOML file of candidate views, replacing the scene's `nbv.candidates`:
    /// `[[candidates]]` tables with `position = [x, y, z]` (m) and optional `look_at`.
    #[arg(long)]
    candidates: Option<PathBuf>,
    #[arg(long)]
    out: PathBuf,
    /// Override the scene's seed.
    #[arg(long)]
    seed: Option<u64>,
    /// Set a parameter before running, `section.field=value` (TOML value), repeatable.
    #[arg(long = "set")]
    set: Vec<String>,
    /// Roots searched for the robot's and hand's `package://name/…` meshes (repeatable).
    #[arg(long = "package-path")]
    package_path: Vec<PathBuf>,
}

/// The part of an `estimate` output the command reads.
#[derive(serde::Deserialize)]
struct EstimateFile {
    particles: Vec<ParticleJson>,
    most_likely: PoseJson,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct CandidatesFile {
    candidates: Vec<CandidateView>,
}

/// `posegrasp nbv …`.
pub(crate) fn run(a: NbvArgs) -> Result<()> {
    check_output_file(&a.out, &["json"])?;
    let mut sc = load_scene(&a.scene, &a.package_path)?;
    if let Some(s) = a.seed {
        sc.file.seed = s;
    }
    apply_sets(&mut sc, &a.set)?;
    if let Some(path) = &a.candidates {
        let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
        let file: CandidatesFile =
            toml::from_str(&text).with_context(|| format!("{}: candidate views", path.display()))?;
        if file.candidates.is_empty() {
            bail!("{}: no [[candidates]]", path.display());
        }
        sc.file.nbv.candidates = file.candidates;
    }
    let source = a.candidates.as_ref().unwrap_or(&a.scene);
    sc.file.nbv.validate().with_context(|| format!("{}: [nbv]", source.display()))?;
    let report: NbvReport = match &a.estimate {
        Some(path) => {
            let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
            let e: EstimateFile = serde_json::from_str(&text)
                .with_context(|| format!("{}: not an `estimate` output (particles, most_likely)", path.display()))?;
            let particles: Vec<posegrasp::estimation::Particle> = e
                .particles
                .iter()
                .map(|p| posegrasp::estimation::Particle { pose: p.pose.to_pose(), weight: p.weight, potential: 0.0 })
                .collect();
            let total: f64 = particles.iter().map(|p| p.weight).sum();
            if particles.is_empty()
                || !particles.iter().all(|p| p.weight.is_finite() && p.weight >= 0.0)
                || total <= 0.0
            {
                bail!(
                    "{}: particles must be non-empty with finite, non-negative weights summing above 0",
                    path.display()
                );
            }
            let f = &sc.file;
            let an = posegrasp::analysis::analyse(&particles, &sc.model.symmetry, &f.analysis)?;
            let seed = posegrasp::math::derive_seed(f.seed, pipeline::stage_seed::GRASP, 0);
            let grasp = posegrasp::grasp::rank_grasps(
                &sc.grasp_setup,
                &sc.model,
                &particles,
                &e.most_likely.to_pose(),
                &f.grasp,
                seed,
            )?;
            score_views(&sc, &particles, &an, &grasp, &f.nbv)?
        }
        None => {
            let mut s = sc.clone();
            s.file.planning.enabled = false;
            let (state, _) = run_state(&s, None)?;
            if !state.has(Stage::Grasp) {
                bail!("the run left the grasps uncomputed");
            }
            state.next_best_views()?
        }
    };
    pipeline::write_json(&a.out, &report)?;
    say(&report);
    eprintln!("wrote {}", a.out.display());
    Ok(())
}

/// The chosen view and the runner-ups on the terminal.
pub(crate) fn say(r: &NbvReport) {
    let p = |v: [f64; 3]| format!("[{:.3}, {:.3}, {:.3}]", v[0], v[1], v[2]);
    eprintln!(
        "{} views scored over {} hypotheses ({} as the truth), {} refused, {:.0} ms; the best grasp succeeds with {:.3} today",
        r.views.len(),
        r.hypotheses,
        r.truths,
        r.refused.len(),
        r.wall_ms,
        r.current_success
    );
    match r.best {
        Some(b) => {
            let v = &r.views[b];
            eprintln!(
                "  best view: rig at {} looking at {}: expected success {:.3} ({:+.3}), {} surface samples seen",
                p(v.position),
                p(v.look_at),
                v.expected_success,
                v.gain,
                v.visible_points
            );
            for v in r.views.iter().skip(b + 1).take(3) {
                eprintln!("  runner-up: rig at {}: expected success {:.3}", p(v.position), v.expected_success);
            }
        }
        None => eprintln!("  no usable view (each sees too little of the object at the most likely pose)"),
    }
}
