//! `posegrasp heldout`: the filter on the held-out set (see `posegrasp::heldout`), each case
//! measured against its truth: search misses, errors, verdicts, confident wrong answers.

use anyhow::{bail, Context, Result};
use posegrasp::heldout::{self, NoiseTold};
use std::path::PathBuf;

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

pub(crate) fn run(a: HeldoutCli) -> Result<()> {
    let total = a.cases.unwrap_or(heldout::SET_SIZE);
    let set = a.set;
    if total == 0 || total > 100_000 {
        bail!("--cases {total}: an integer in [1, 100000]");
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("{}: cannot create", a.out.display()))?;
    let probe = a.out.join(".posegrasp-write-test");
    std::fs::write(&probe, b"").with_context(|| format!("{}: cannot write into it", a.out.display()))?;
    let _ = std::fs::remove_file(&probe);
    let pf = super::common::read_params(a.params.as_deref())?;
    pf.filter.validate().with_context(|| "--params")?;
    pf.analysis.validate().with_context(|| "--params")?;
    let told = match (a.told_noise, a.point_noise) {
        (_, true) => NoiseTold::PerPoint,
        (true, false) => NoiseTold::CaseSigma,
        _ => NoiseTold::AsGiven,
    };
    if a.export {
        std::fs::create_dir_all(a.out.join("cases"))?;
    }
    let pb = super::common::progress_bar(total as u64);
    pb.set_message(format!("{set:?} cases"));
    let mut results = Vec::with_capacity(total);
    for i in 0..total {
        let case = heldout::case(set, i)?;
        if a.export {
            export_case(&a.out.join("cases"), &case)?;
        }
        results.push(heldout::evaluate(&case, &pf.filter, &pf.analysis, told, a.seed));
        pb.set_position(i as u64 + 1);
    }
    pb.finish_and_clear();
    let csv = a.out.join("cases.csv");
    std::fs::write(&csv, heldout::results_csv(&results)).with_context(|| format!("{}: cannot write", csv.display()))?;
    let sums = heldout::summaries(&results);
    let json = a.out.join("summary.json");
    posegrasp::pipeline::write_json(&json, &sums)?;
    println!(
        "{:<8} {:>5} {:>7} {:>13} {:>6} {:>7} {:>6} {:>9} {:>14} {:>9} {:>9} {:>8}",
        "clouds",
        "cases",
        "misses",
        "miss 95 % CI",
        "grasp",
        "observe",
        "no_fit",
        "grasp>1cm",
        "accurate→grasp",
        "med mm",
        "med deg",
        "med ms"
    );
    for s in &sums {
        println!(
            "{:<8} {:>5} {:>7} {:>13} {:>6} {:>7} {:>6} {:>9} {:>14} {:>9.2} {:>9.2} {:>8.0}",
            s.label,
            s.cases,
            s.search_misses,
            format!("{:.1}–{:.1} %", 100.0 * s.miss_rate_interval[0], 100.0 * s.miss_rate_interval[1]),
            s.grasp,
            s.observe_again,
            s.no_fit,
            s.confident_wrong,
            format!("{}/{}", s.accurate_grasp, s.accurate),
            s.median_error_mm,
            s.median_error_deg,
            s.median_wall_ms
        );
    }
    if sums[0].failed > 0 {
        eprintln!("{} cases could not be estimated (see the error column of {})", sums[0].failed, csv.display());
    }
    eprintln!("wrote {} and {}", csv.display(), json.display());
    Ok(())
}

/// A case's cloud (PLY, world frame, with each point's covariance), mesh (OBJ, model frame) and
/// truth (JSON), for other tools and for `posegrasp estimate`.
fn export_case(dir: &std::path::Path, c: &heldout::Case) -> Result<()> {
    use posegrasp::geometry::Shape;
    let stem = dir.join(format!("{:03}", c.index));
    posegrasp::geometry::cloud_io::write_ply_with_covariance(&stem.with_extension("ply"), &c.cloud, &c.covariance)?;
    if let Shape::Mesh(m) = &c.model.shape {
        posegrasp::geometry::mesh_io::write_obj(&stem.with_extension("obj"), m)?;
    }
    let t = &c.truth;
    let truth = serde_json::json!({
        "object": c.object,
        "kind": c.kind.as_str(),
        "position": [t.translation.vector.x, t.translation.vector.y, t.translation.vector.z],
        "quaternion_wxyz": [t.rotation.w, t.rotation.i, t.rotation.j, t.rotation.k],
        "viewpoint": c.viewpoint.map(|v| [v.x, v.y, v.z]),
        "noise_sigma_m": c.noise_sigma_m,
        "outlier_rate": c.outlier_rate,
        "symmetry_axis": c.model.symmetry.continuous_axis.map(|v| [v.x, v.y, v.z]),
    });
    let path = stem.with_extension("json");
    std::fs::write(&path, serde_json::to_string_pretty(&truth)?)
        .with_context(|| format!("{}: cannot write", path.display()))?;
    Ok(())
}
