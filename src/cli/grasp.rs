//! `posegrasp grasp`: the hand closed on the object at one grasp, or at every candidate around
//! the object's pose, said on the terminal and written as replayable records.

use super::GraspCheck;
use crate::{apply_sets, load_scene};
use anyhow::{bail, Context, Result};
use posegrasp::grasp::ranking::{candidates_around, failure_counts};
use posegrasp::grasp::GraspReplay;
use posegrasp::math::{pose, rotation_from_rpy_deg, Pose};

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

pub(crate) fn grasp_check(a: GraspCheck) -> Result<()> {
    if let Some(out) = &a.out {
        crate::check_output_file(out, &["json"])?;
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
