//! `posegrasp robot URDF --joints …`: a URDF's joints and every link's world pose, as JSON.

use anyhow::{bail, Context, Result};
use std::path::PathBuf;

/// Load a URDF and print its joints and every link's world pose at a configuration (JSON).
#[derive(clap::Args)]
pub(crate) struct RobotArgs {
    urdf: PathBuf,
    /// Roots searched for `package://name/…` meshes (repeatable).
    #[arg(long = "package-path")]
    package_path: Vec<PathBuf>,
    /// Joint values, `name=value,…` (rad or m); unspecified joints are 0.
    #[arg(long, default_value = "")]
    joints: String,
}

/// `posegrasp robot …`.
pub(crate) fn run(a: RobotArgs) -> Result<()> {
    let robot = posegrasp::robot::RobotModel::load(&a.urdf, &a.package_path)?;
    let mut named = Vec::new();
    for item in a.joints.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (n, v) = item.split_once('=').with_context(|| format!("--joints: `{item}` is not name=value"))?;
        let v: f64 = v.trim().parse().with_context(|| format!("--joints: `{item}`: the value is not a number"))?;
        if !v.is_finite() {
            bail!("--joints: `{item}`: the value must be finite");
        }
        named.push((n.trim().to_string(), v));
    }
    let q = robot.configuration(&named)?;
    let poses = robot.forward(&posegrasp::math::Pose::identity(), &q);
    let report = posegrasp::robot::report::describe(&robot, &q, &poses);
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}
