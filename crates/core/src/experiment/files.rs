//! An experiment's files: `trials.json` (the header and every record: what merging reads),
//! `trials.csv` (one row per trial and strategy), `summary.json` and the plots, all computed from
//! the records, so that slices merged ([`merge`]) write the same bytes as one run. Floats are
//! written by `serde_json` in their shortest round-trip form and read back exactly.

use super::summary::{summarise, Summary};
use super::{ExperimentParams, TrialRecord};
use crate::scene::SceneFile;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Why an experiment's files cannot be written or merged.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    #[error("{path}")]
    Io { path: String, source: std::io::Error },
    #[error("{path}: not an experiment's trials.json: {message}")]
    Parse { path: String, message: String },
    #[error("{path}: its `{field}` differs from {first}'s: slices of different experiments cannot be merged")]
    Mismatch { path: String, first: String, field: &'static str },
    #[error("{path}: trial {index} is also in {other}")]
    Duplicate { path: String, other: String, index: usize },
    #[error("the slices hold {have} of the {want} trials; missing: {missing}")]
    Incomplete { have: usize, want: usize, missing: String },
    #[error("merge: no directories given")]
    Empty,
    #[error(transparent)]
    Plot(#[from] super::plots::PlotError),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ExperimentError + '_ {
    move |source| ExperimentError::Io { path: path.display().to_string(), source }
}

/// `trials.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialsFile {
    /// The scene's name and its parameters (the trials' base).
    pub scene: String,
    pub object: String,
    pub parameters: SceneFile,
    pub params: ExperimentParams,
    /// The trials held, `[first, end)` of `params.trials`.
    pub slice: [usize; 2],
    pub records: Vec<TrialRecord>,
}

impl TrialsFile {
    pub fn summary(&self) -> Summary {
        summarise(&self.scene, self.parameters.seed, &self.object, &self.params, &self.records)
    }
}

/// Reads a `trials.json` (a file, or a directory holding one).
pub fn read_trials(path: &Path) -> Result<TrialsFile, ExperimentError> {
    let file = if path.is_dir() { path.join("trials.json") } else { path.to_path_buf() };
    let text = std::fs::read_to_string(&file).map_err(io(&file))?;
    serde_json::from_str(&text)
        .map_err(|e| ExperimentError::Parse { path: file.display().to_string(), message: e.to_string() })
}

/// Merges slices (directories or `trials.json` files) of one experiment into one file, the
/// records in index order; refuses slices of different experiments, overlapping slices, and —
/// unless `partial` — a set that does not cover every trial.
pub fn merge(paths: &[PathBuf], partial: bool) -> Result<TrialsFile, ExperimentError> {
    let (first_path, rest) = paths.split_first().ok_or(ExperimentError::Empty)?;
    let mut out = read_trials(first_path)?;
    let mut owner: Vec<Option<usize>> = vec![None; out.params.trials];
    let mut mark = |records: &[TrialRecord], k: usize, path: &Path| -> Result<(), ExperimentError> {
        for r in records {
            let slot = owner.get_mut(r.index).ok_or_else(|| ExperimentError::Parse {
                path: path.display().to_string(),
                message: format!("trial {} is outside the experiment's {} trials", r.index, paths.len()),
            })?;
            if let Some(o) = slot {
                return Err(ExperimentError::Duplicate {
                    path: path.display().to_string(),
                    other: paths[*o].display().to_string(),
                    index: r.index,
                });
            }
            *slot = Some(k);
        }
        Ok(())
    };
    mark(&out.records, 0, first_path)?;
    for (k, p) in rest.iter().enumerate() {
        let f = read_trials(p)?;
        let mismatch = |field| ExperimentError::Mismatch {
            path: p.display().to_string(),
            first: first_path.display().to_string(),
            field,
        };
        if f.scene != out.scene || f.object != out.object {
            return Err(mismatch("scene"));
        }
        if f.parameters != out.parameters {
            return Err(mismatch("parameters"));
        }
        if f.params != out.params {
            return Err(mismatch("params"));
        }
        mark(&f.records, k + 1, p)?;
        out.records.extend(f.records);
    }
    out.records.sort_by_key(|r| r.index);
    let missing: Vec<usize> = (0..out.params.trials).filter(|&i| owner[i].is_none()).collect();
    if !missing.is_empty() && !partial {
        let shown: Vec<String> = missing.iter().take(10).map(|i| i.to_string()).collect();
        let more = if missing.len() > 10 { format!(" … ({} in all)", missing.len()) } else { String::new() };
        return Err(ExperimentError::Incomplete {
            have: out.records.len(),
            want: out.params.trials,
            missing: shown.join(", ") + &more,
        });
    }
    out.slice = [out.records.first().map_or(0, |r| r.index), out.records.last().map_or(0, |r| r.index + 1)];
    Ok(out)
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

/// `trials.csv`: one row per trial and strategy (a trial whose pipeline failed: one row with the
/// error).
pub fn trials_csv(records: &[TrialRecord]) -> String {
    let mut s = String::from(
        "trial,seed,strategy,success,reason,candidate,predicted,approach_x,approach_y,approach_z,\
         position_error_m,rotation_error_deg,decision,points,pixel_noise_px,outlier_fraction,\
         credible_position,credible_orientation,trrt_clearance_m,rrt_connect_clearance_m,error\n",
    );
    for r in records {
        let clearance = |p: &str| opt(r.paths.iter().find(|o| o.planner == p).and_then(|o| o.clearance_m));
        let common_tail = format!(
            "{},{},{},{},{},{},{},{}",
            r.decision.map_or("", |d| d.as_str()),
            r.points,
            r.pixel_noise_px,
            r.outlier_fraction,
            opt(r.credible_position),
            opt(r.credible_orientation),
            clearance("trrt"),
            clearance("rrt_connect"),
        );
        if r.strategies.is_empty() {
            let _ = writeln!(
                s,
                "{},{},,,,,,,,,,,{common_tail},{}",
                r.index,
                r.seed,
                csv_field(r.error.as_deref().unwrap_or(""))
            );
        }
        for o in &r.strategies {
            let a = o.approach.map_or([String::new(), String::new(), String::new()], |a| a.map(|c| c.to_string()));
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{},{common_tail},",
                r.index,
                r.seed,
                o.strategy.name(),
                o.success as u8,
                csv_field(o.reason.as_deref().unwrap_or("")),
                o.candidate.map_or(String::new(), |c| c.to_string()),
                o.predicted,
                a[0],
                a[1],
                a[2],
                o.position_error_m,
                o.rotation_error_deg,
            );
        }
    }
    s
}

fn write(path: &Path, text: &str) -> Result<PathBuf, ExperimentError> {
    std::fs::write(path, text).map_err(io(path))?;
    Ok(path.to_path_buf())
}

/// Writes `trials.json`, `trials.csv`, `summary.json` and (when `plots` are asked for) the plots
/// into `dir`; returns the summary, the files written and why a plot was left out.
pub fn write_outputs(
    dir: &Path,
    file: &TrialsFile,
    plots: Option<&super::plots::PlotOptions>,
) -> Result<(Summary, Vec<PathBuf>, Vec<String>), ExperimentError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let mut written = vec![
        write(&dir.join("trials.json"), &pretty(file))?,
        write(&dir.join("trials.csv"), &trials_csv(&file.records))?,
    ];
    let summary = file.summary();
    written.push(write(&dir.join("summary.json"), &pretty(&summary))?);
    let mut skipped = Vec::new();
    if let Some(options) = plots {
        let (plotted, left_out) = super::plots::write_plots(dir, &summary, &file.records, options)?;
        written.extend(plotted);
        skipped = left_out;
    }
    Ok((summary, written, skipped))
}

/// Pretty JSON with a final newline.
pub fn pretty<T: Serialize>(v: &T) -> String {
    serde_json::to_string_pretty(v).expect("experiment files serialise") + "\n"
}
