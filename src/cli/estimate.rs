//! `posegrasp estimate --model M --cloud C --out FILE`: the pose distribution of a model from a
//! point cloud file (stages 3–4), its clusters and verdict as JSON.

use super::common::{progress_bar, read_params};
use super::parse_vec3;
use anyhow::{bail, Context, Result};
use nalgebra::Vector3;
use posegrasp::estimation::scaling_series::NoiseModel;
use posegrasp::estimation::MeasurementSet;
use posegrasp::geometry::{mesh_io, ObjectModel, Shape, Symmetry};
use posegrasp::pipeline;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Estimate the pose distribution of a model from a point cloud file (stages 3–4).
#[derive(clap::Args)]
pub(crate) struct EstimateArgs {
    /// Mesh file (obj, stl, ply, off) or primitive: box:X,Y,Z | cylinder:R,H | sphere:R (metres).
    #[arg(long)]
    model: String,
    /// A measurement set: a point cloud file (ply, pcd, xyz, csv, txt, off) in the model pose's
    /// frame, optionally followed by `;`-separated settings of this set alone:
    /// `viewpoint=X,Y,Z` (its sensor position, m), `touch` (no viewpoint: contacts),
    /// `scale=F` (its unit to metres), `sigma=S` (σ of each point, m, for a cloud without
    /// covariances). Repeat --cloud for several sets, weighed in one distribution, e.g.
    /// `--cloud left.ply --cloud 'side.ply;viewpoint=0.3,-0.3,0.2' --cloud 'touch.xyz;touch;sigma=0.001'`.
    /// A PLY with the vertex properties cov_xx cov_xy cov_xz cov_yy cov_yz cov_zz (m², as
    /// `posegrasp stereo` writes them) gives each point's own noise; otherwise every point has
    /// the set's sigma or filter.noise_sigma_m (--params; default 5 mm).
    #[arg(long, required = true)]
    cloud: Vec<String>,
    /// Sensor position for the visible-surface constraint of the sets that give none.
    #[arg(long, value_parser = parse_vec3, conflicts_with = "no_visibility")]
    viewpoint: Option<Vector3<f64>>,
    /// Switch the visibility constraint off for every set (e.g. tactile data).
    #[arg(long)]
    no_visibility: bool,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Mesh scale (e.g. 0.001 for millimetres).
    #[arg(long, default_value_t = 1.0)]
    scale: f64,
    /// Cloud scale of the sets that give none (e.g. 0.001 for a cloud in millimetres); the
    /// viewpoint stays in metres.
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

/// One `--cloud` argument: the file and the set's own settings.
#[derive(Debug, Clone, PartialEq)]
struct CloudArg {
    path: PathBuf,
    /// `Some(None)`: touch; `Some(Some(v))`: its viewpoint; `None`: the command's.
    viewpoint: Option<Option<Vector3<f64>>>,
    scale: Option<f64>,
    sigma_m: Option<f64>,
}

/// Parses `FILE[;viewpoint=X,Y,Z][;touch][;scale=F][;sigma=S]`.
fn parse_cloud_arg(s: &str) -> Result<CloudArg> {
    let mut parts = s.split(';');
    let path = PathBuf::from(parts.next().unwrap_or_default().trim());
    if path.as_os_str().is_empty() {
        bail!("--cloud {s:?}: a file name first, then ;-separated settings");
    }
    let mut arg = CloudArg { path, viewpoint: None, scale: None, sigma_m: None };
    let number = |key: &str, v: &str, lo: f64, hi: f64| -> Result<f64> {
        match v.trim().parse::<f64>() {
            Ok(x) if x.is_finite() && x > lo && x <= hi => Ok(x),
            _ => bail!("--cloud {s:?}: {key}={v:?} must be a number in ({lo}, {hi}]"),
        }
    };
    for part in parts.map(str::trim).filter(|p| !p.is_empty()) {
        match part.split_once('=') {
            None if part == "touch" => arg.viewpoint = Some(None),
            Some(("viewpoint", v)) => {
                arg.viewpoint = Some(Some(parse_vec3(v).map_err(|e| anyhow::anyhow!("--cloud {s:?}: viewpoint={e}"))?))
            }
            Some(("scale", v)) => arg.scale = Some(number("scale", v, 0.0, 1e6)?),
            Some(("sigma", v)) => {
                let x = number("sigma", v, 0.0, 1.0)?;
                if x < posegrasp::estimation::scaling_series::MIN_SIGMA_M {
                    bail!("--cloud {s:?}: sigma={v} must be at least 1e-6 m");
                }
                arg.sigma_m = Some(x)
            }
            _ => bail!("--cloud {s:?}: unknown setting {part:?} (viewpoint=X,Y,Z, touch, scale=F, sigma=S)"),
        }
    }
    Ok(arg)
}

/// The measurement set of `arg`, the command's defaults where it gives none.
fn load_set(arg: &CloudArg, a: &EstimateArgs) -> Result<MeasurementSet> {
    let scale = arg.scale.unwrap_or(a.cloud_scale);
    let viewpoint = match arg.viewpoint {
        Some(v) => v,
        None if a.no_visibility => None,
        None => match a.viewpoint {
            Some(v) => Some(v),
            None => bail!(
                "{}: give its sensor position (--viewpoint x,y,z, or ';viewpoint=x,y,z' after the file), ';touch', or --no-visibility",
                arg.path.display()
            ),
        },
    };
    Ok(MeasurementSet::from_cloud_file(&arg.path, scale, arg.sigma_m, viewpoint)?)
}

/// `posegrasp estimate …`.
pub(crate) fn run(a: EstimateArgs) -> Result<()> {
    let m = load_model(&a.model, a.scale, a.symmetry_axis)?;
    let cloud_scale = a.cloud_scale;
    if !(cloud_scale.is_finite() && cloud_scale > 0.0 && cloud_scale <= 1e6) {
        bail!("--cloud-scale {cloud_scale}: a finite number in (0, 1000000]");
    }
    let args: Vec<CloudArg> = a.cloud.iter().map(|c| parse_cloud_arg(c)).collect::<Result<_>>()?;
    let sets: Vec<MeasurementSet> = args.iter().map(|c| load_set(c, &a)).collect::<Result<_>>()?;
    let pf = read_params(a.params.as_deref())?;
    let mut filter = pf.filter;
    if a.no_visibility {
        filter.visibility = false;
    }
    let pb = progress_bar(filter.tied_to_noise().iterations as u64);
    pb.set_message("scaling series");
    let tick = |n: usize, total: usize| {
        pb.set_length(total as u64);
        pb.set_position(n as u64)
    };
    let names = a.cloud.join(", ");
    let (est, an) = pipeline::estimate_and_analyse_sets(&sets, &m, &filter, &pf.analysis, a.seed, &tick)
        .with_context(|| format!("{names} with model {}", a.model))?;
    pb.finish_and_clear();
    let mut rep = pipeline::estimation_report(&est, &an, sets[0].viewpoint, &filter, &pf.analysis, a.seed);
    rep.sets = sets.iter().map(MeasurementSet::summary).collect();
    let cov = sets.iter().any(|s| s.covariance.is_some()).then_some(());
    let out = &a.out;
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    }
    pipeline::write_json(out, &rep)?;
    let noise = match &est.noise {
        NoiseModel::PerPoint { schedule_sigma_m, .. } => format!(
            "each point's own covariance (from the PLY or the set's sigma; median σ along the rays {:.2} mm)",
            schedule_sigma_m * 1e3
        ),
        NoiseModel::Common { sigma_m } => match &cov {
            Some(_) => format!(
                "σ = {sigma_m:?} m for every point (filter.noise_model = \"common\"; the sets' covariances not used)"
            ),
            None => format!("σ = {sigma_m:?} m"),
        },
    };
    let outliers =
        est.outlier_weight.map_or(String::new(), |w| format!("; false matches estimated at {:.1} %", w * 100.0));
    eprintln!(
        "{} set(s), {} points; {} particles, {} clusters, {:.0} ms; noise: {noise}{outliers}; verdict: {}{}; wrote {}",
        sets.len(),
        sets.iter().map(|s| s.points.len()).sum::<usize>(),
        est.particles.len(),
        an.clusters.len(),
        rep.wall_ms,
        rep.verdict.decision,
        if rep.verdict.reasons.is_empty() { String::new() } else { format!(" — {}", rep.verdict.reasons.join("; ")) },
        out.display()
    );
    Ok(())
}
