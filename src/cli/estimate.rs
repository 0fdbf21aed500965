//! `posegrasp estimate --model M --cloud C --out FILE`: the pose distribution of a model from a
//! point cloud file (stages 3–4), its clusters and verdict as JSON.

use super::common::{progress_bar, read_params};
use super::parse_vec3;
use anyhow::{bail, Context, Result};
use nalgebra::Vector3;
use posegrasp::estimation::scaling_series::NoiseModel;
use posegrasp::geometry::{cloud_io, mesh_io, ObjectModel, Shape, Symmetry};
use posegrasp::pipeline;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Estimate the pose distribution of a model from a point cloud file (stages 3–4).
#[derive(clap::Args)]
pub(crate) struct EstimateArgs {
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
}

/// A mesh file or a primitive (`box:X,Y,Z`, …), with its declared symmetry axis.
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

/// `posegrasp estimate …`.
pub(crate) fn run(a: EstimateArgs) -> Result<()> {
    let m = load_model(&a.model, a.scale, a.symmetry_axis)?;
    let cloud_scale = a.cloud_scale;
    if !(cloud_scale.is_finite() && cloud_scale > 0.0 && cloud_scale <= 1e6) {
        bail!("--cloud-scale {cloud_scale}: a finite number in (0, 1000000]");
    }
    let (pts, cov) = cloud_io::load_cloud_with_covariance(&a.cloud)?;
    let pts: Vec<Vector3<f64>> = pts.into_iter().map(|p| p * cloud_scale).collect();
    let cov: Option<Vec<nalgebra::Matrix3<f64>>> =
        cov.map(|c| c.into_iter().map(|m| m * (cloud_scale * cloud_scale)).collect());
    let pf = read_params(a.params.as_deref())?;
    let mut filter = pf.filter;
    if a.no_visibility {
        filter.visibility = false;
    } else if a.viewpoint.is_none() {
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
        a.viewpoint,
        &filter,
        &pf.analysis,
        a.seed,
        Some(&tick),
    )
    .with_context(|| format!("{} with model {}", a.cloud.display(), a.model))?;
    pb.finish_and_clear();
    let rep = pipeline::estimation_report(&est, &an, a.viewpoint, &filter, &pf.analysis, a.seed);
    let out = &a.out;
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    }
    pipeline::write_json(out, &rep)?;
    let noise = match &est.noise {
        NoiseModel::PerPoint { schedule_sigma_m, .. } => format!(
            "each point's own covariance (from the PLY; median σ along the rays {:.2} mm)",
            schedule_sigma_m * 1e3
        ),
        NoiseModel::Common { sigma_m } => match &cov {
            Some(_) => format!(
                "σ = {sigma_m:?} m for every point (filter.noise_model = \"common\"; the PLY's covariances not used)"
            ),
            None => format!("σ = {sigma_m:?} m"),
        },
    };
    eprintln!(
        "{} particles, {} clusters, {:.0} ms; noise: {noise}; verdict: {}{}; wrote {}",
        est.particles.len(),
        an.clusters.len(),
        rep.wall_ms,
        rep.verdict.decision,
        if rep.verdict.reasons.is_empty() { String::new() } else { format!(" — {}", rep.verdict.reasons.join("; ")) },
        out.display()
    );
    Ok(())
}
