//! `posegrasp grasp`: the hand closed on the object at one grasp, or at every candidate around
//! the object's pose, said on the terminal and written as replayable records.

use super::common::{apply_sets, check_output_file, load_scene};
use anyhow::{bail, Context, Result};
use posegrasp::grasp::ranking::{candidates_around, failure_counts};
use posegrasp::grasp::GraspReplay;
use posegrasp::math::{pose, rotation_from_rpy_deg, Pose};
use std::path::PathBuf;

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

fn pose6(v: &[f64; 6]) -> Pose {
    pose(nalgebra::Vector3::new(v[0], v[1], v[2]), rotation_from_rpy_deg([v[3], v[4], v[5]]))
}

/// One closing on the terminal: the verdict, each finger's parameter, the push.
fn say(label: &str, r: &GraspReplay) {
    let fingers: Vec<String> = r
        .finger_t
        .iter()
        .map(|(f, t)| match t {
            Some(t) => format!("{f} t = {t:.3}"),
            None => format!("{f} no contact"),
        })
        .collect();
    let verdict =
        if r.success { "success".to_string() } else { format!("fails: {}", r.reason.as_deref().unwrap_or("?")) };
    println!(
        "{label}: {verdict}; {}; {} contacts; object pushed {:.1} mm",
        fingers.join(", "),
        r.contacts.len(),
        r.push_m * 1e3
    );
}

pub(crate) fn run(a: GraspCheck) -> Result<()> {
    if let Some(out) = &a.out {
        check_output_file(out, &["json"])?;
    }
    let mut sc = load_scene(&a.scene, &a.package_path)?;
    apply_sets(&mut sc, &a.set)?;
    let object = a.object.as_ref().map_or(sc.true_pose, pose6);
    let setup = &sc.grasp_setup;
    let hand = &setup.hand;
    if let Some(w) = hand.opening_warning(&sc.model) {
        eprintln!("warning: {w}");
    }
    let params = &sc.file.grasp;
    let close = |palm: &Pose| -> Result<GraspReplay> {
        let o = hand.close(palm, &sc.model, &object, &params.hand).context("closing the hand")?;
        Ok(GraspReplay::new(hand, palm, &object, &o))
    };
    let cands = candidates_around(setup, &sc.model, &object, params);
    let records: Vec<GraspReplay> = match (a.candidate, a.palm) {
        (_, Some(p)) => {
            let r = close(&pose6(&p))?;
            say("palm pose", &r);
            vec![r]
        }
        (Some(k), None) => {
            let Some(c) = cands.get(k) else {
                bail!("--candidate {k}: the scene has {} candidates (0 to {})", cands.len(), cands.len() - 1)
            };
            let r = close(&c.pose)?;
            say(&format!("candidate #{k}"), &r);
            vec![r]
        }
        (None, None) => {
            let all: Vec<GraspReplay> = cands.iter().map(|c| close(&c.pose)).collect::<Result<_>>()?;
            let ok: Vec<usize> = (0..all.len()).filter(|&i| all[i].success).collect();
            println!(
                "{}: {} of {} candidates close successfully on the object's pose{}",
                sc.name,
                ok.len(),
                all.len(),
                if ok.is_empty() {
                    String::new()
                } else {
                    format!(" (#{})", ok.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", #"))
                }
            );
            for (reason, n) in
                failure_counts(all.iter().filter(|r| !r.success).map(|r| r.reason.as_deref().unwrap_or("?")))
            {
                println!("  {n:>4} fail: {reason}");
            }
            if let Some(&k) = ok.first() {
                say(&format!("  e.g. candidate #{k}"), &all[k]);
            }
            all
        }
    };
    if let Some(out) = &a.out {
        let text = serde_json::to_string_pretty(&records)?;
        std::fs::write(out, text).with_context(|| format!("{}: cannot write", out.display()))?;
        eprintln!("wrote {}", out.display());
    }
    Ok(())
}
