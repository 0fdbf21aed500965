//! The summary of an experiment, computed from its trial records alone (so that merged slices
//! give the summary of the whole run): success rates with Wilson 95 % intervals per strategy,
//! success split by the verdict, the calibration of the credible regions, ICP failures against
//! the number of points, and the paths' contacts with the true object.
//!
//! The Wilson score interval for k successes in n trials is
//! (p̂ + z²/2n ± z·√(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n) with p̂ = k/n and z = 1.96. The comparison of
//! two strategies over the same trials is paired, so besides whether their intervals overlap the
//! summary gives McNemar's exact test: under the null hypothesis each trial where exactly one of
//! the two succeeds is a fair coin, and the two-sided p-value is that of the binomial tail.

use super::{ExperimentParams, Strategy, TrialRecord};
use crate::analysis::Decision;
use crate::estimation::IcpVariant;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// z of a two-sided 95 % interval.
const Z95: f64 = 1.959_963_984_540_054;

/// A proportion with its Wilson 95 % interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rate {
    pub successes: usize,
    pub trials: usize,
    /// successes / trials (0 when there are none).
    pub rate: f64,
    pub ci95: [f64; 2],
}

impl Rate {
    pub fn new(successes: usize, trials: usize) -> Self {
        let ci95 = wilson(successes, trials);
        Rate { successes, trials, rate: if trials == 0 { 0.0 } else { successes as f64 / trials as f64 }, ci95 }
    }
}

/// The Wilson score interval (see the module docs); `[0, 1]` for no trials.
pub fn wilson(k: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let (n, p) = (n as f64, k as f64 / n as f64);
    let z2 = Z95 * Z95;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    [(centre - half).max(0.0), (centre + half).min(1.0)]
}

/// McNemar's exact two-sided p-value for `b` and `c` discordant pairs.
pub fn mcnemar_exact(b: usize, c: usize) -> f64 {
    let n = b + c;
    if n == 0 {
        return 1.0;
    }
    let k = b.min(c);
    // P(X ≤ k) for X ~ Binomial(n, ½), summed in logs.
    let ln_half_n = -(n as f64) * std::f64::consts::LN_2;
    let mut ln_choose = 0.0;
    let mut tail = 0.0;
    for i in 0..=k {
        if i > 0 {
            ln_choose += ((n - i + 1) as f64).ln() - (i as f64).ln();
        }
        tail += (ln_choose + ln_half_n).exp();
    }
    (2.0 * tail).min(1.0)
}

/// One strategy's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrategySummary {
    pub strategy: Strategy,
    #[serde(flatten)]
    pub success: Rate,
    /// Mean of the success each chosen grasp predicted (its Eq. 7 score).
    pub mean_predicted: f64,
    /// Failures by kind (the closing simulation's reasons, numbers removed).
    pub failures: BTreeMap<String, usize>,
    /// Views taken beyond the first, over all trials.
    #[serde(default)]
    pub extra_views: usize,
    /// Grasp attempts before the scored one, over all trials (the regrasp strategies).
    #[serde(default)]
    pub extra_attempts: usize,
    /// The verdicts on the distributions the grasps were chosen over (after the extra view for
    /// the two-view strategies), by decision; empty for the single-pose strategies.
    #[serde(default)]
    pub decisions: BTreeMap<String, usize>,
}

/// Success of each strategy among the trials with one verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerdictSummary {
    pub decision: Decision,
    pub trials: usize,
    pub strategies: BTreeMap<String, Rate>,
}

/// How often the truth fell inside the α credible region.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coverage {
    pub level: f64,
    pub position: Rate,
    pub orientation: Rate,
}

/// ICP alone at one cloud size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IcpPoints {
    pub points: usize,
    pub variant: IcpVariant,
    /// Failures (farther than the thresholds from the truth) among the trials.
    pub failure: Rate,
    /// Median position and rotation error (m, degrees).
    pub median_position_error_m: Option<f64>,
    pub median_rotation_error_deg: Option<f64>,
}

/// One planner's paths against the true object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathSummary {
    pub planner: String,
    /// Trials where the planner found a path.
    pub planned: usize,
    /// Paths that touch the true object, among those planned.
    pub touches: Rate,
    /// Clearance quantiles over the planned paths: min, 10 %, 50 % (m).
    pub clearance_m: [Option<f64>; 3],
}

/// A paired comparison of two strategies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    pub better: Strategy,
    pub than: Strategy,
    /// Success rate difference (better − than).
    pub difference: f64,
    /// Trials where only `better` succeeded, and where only `than` did.
    pub only_better: usize,
    pub only_than: usize,
    pub mcnemar_p: f64,
    /// Whether the two Wilson intervals are disjoint.
    pub intervals_disjoint: bool,
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub scene: String,
    pub scene_seed: u64,
    pub object: String,
    pub params: ExperimentParams,
    /// Trials summarised, and those whose pipeline failed before any grasp was chosen (listed
    /// with their errors; they count in no rate).
    pub trials: usize,
    pub failed_trials: Vec<(usize, String)>,
    pub strategies: Vec<StrategySummary>,
    pub by_verdict: Vec<VerdictSummary>,
    pub comparisons: Vec<Comparison>,
    pub calibration: Vec<Coverage>,
    pub icp_vs_points: Vec<IcpPoints>,
    pub paths: Vec<PathSummary>,
}

/// A failure reason without its numbers (`contact parameters differ by 0.073 > 0.05` →
/// `contact parameters differ`), and finger names kept.
pub fn failure_kind(reason: &str) -> String {
    let cut = reason.find(|c: char| c.is_ascii_digit()).unwrap_or(reason.len());
    let s = reason[..cut].trim_end();
    s.trim_end_matches(" by").trim_end().to_string()
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) })
}

fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    Some(sorted[i])
}

/// Nominal levels of the calibration table (the 50, 90 and 95 % regions asked for, and a curve).
pub const LEVELS: [f64; 11] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99];

/// Summarises `records` (in index order).
pub fn summarise(
    scene: &str,
    scene_seed: u64,
    object: &str,
    params: &ExperimentParams,
    records: &[TrialRecord],
) -> Summary {
    let ok: Vec<&TrialRecord> = records.iter().filter(|r| r.error.is_none()).collect();
    let failed_trials = records.iter().filter_map(|r| r.error.clone().map(|e| (r.index, e))).collect();
    let outcome = |r: &TrialRecord, s: Strategy| r.strategies.iter().find(|o| o.strategy == s).map(|o| o.success);
    // The strategies the trials ran (the two-view ones with `experiment.views`).
    let ran: Vec<Strategy> = Strategy::ALL
        .into_iter()
        .filter(|s| ok.iter().any(|r| r.strategies.iter().any(|o| o.strategy == *s)))
        .collect();
    let ran = if ran.is_empty() { Strategy::ONE_VIEW.to_vec() } else { ran };
    let strategies = ran
        .iter()
        .copied()
        .map(|s| {
            let outs: Vec<_> = ok.iter().filter_map(|r| r.strategies.iter().find(|o| o.strategy == s)).collect();
            let mut failures = BTreeMap::new();
            for o in outs.iter().filter(|o| !o.success) {
                let kind = failure_kind(o.reason.as_deref().unwrap_or("unknown"));
                *failures.entry(kind).or_insert(0) += 1;
            }
            let mean_predicted =
                if outs.is_empty() { 0.0 } else { outs.iter().map(|o| o.predicted).sum::<f64>() / outs.len() as f64 };
            let mut decisions = BTreeMap::new();
            for d in outs.iter().filter_map(|o| o.decision) {
                *decisions.entry(d.as_str().to_string()).or_insert(0) += 1;
            }
            StrategySummary {
                strategy: s,
                success: Rate::new(outs.iter().filter(|o| o.success).count(), outs.len()),
                mean_predicted,
                failures,
                extra_views: outs.iter().map(|o| o.views).sum(),
                extra_attempts: outs.iter().map(|o| o.touches).sum(),
                decisions,
            }
        })
        .collect::<Vec<_>>();
    // In the order of their names, as the summary has always listed them.
    let mut decisions: Vec<Decision> = ok.iter().filter_map(|r| r.decision).collect();
    decisions.sort_by_key(|d| d.as_str());
    decisions.dedup();
    let by_verdict = decisions
        .into_iter()
        .map(|d| {
            let these: Vec<&&TrialRecord> = ok.iter().filter(|r| r.decision == Some(d)).collect();
            let strategies = ran
                .iter()
                .copied()
                .map(|s| {
                    let o: Vec<bool> = these.iter().filter_map(|r| outcome(r, s)).collect();
                    (s.name().to_string(), Rate::new(o.iter().filter(|&&b| b).count(), o.len()))
                })
                .collect();
            VerdictSummary { decision: d, trials: these.len(), strategies }
        })
        .collect();
    let compare = |a: Strategy, b: Strategy| {
        let (mut only_a, mut only_b) = (0, 0);
        for r in &ok {
            match (outcome(r, a), outcome(r, b)) {
                (Some(true), Some(false)) => only_a += 1,
                (Some(false), Some(true)) => only_b += 1,
                _ => {}
            }
        }
        let rate = |s: Strategy| strategies.iter().find(|x| x.strategy == s).map(|x| x.success.clone());
        let (ra, rb) = (rate(a).unwrap_or_else(|| Rate::new(0, 0)), rate(b).unwrap_or_else(|| Rate::new(0, 0)));
        Comparison {
            better: a,
            than: b,
            difference: ra.rate - rb.rate,
            only_better: only_a,
            only_than: only_b,
            mcnemar_p: mcnemar_exact(only_a, only_b),
            intervals_disjoint: ra.ci95[0] > rb.ci95[1] || rb.ci95[0] > ra.ci95[1],
        }
    };
    let mut pairs: Vec<(Strategy, Strategy)> =
        [Strategy::MostLikely, Strategy::IcpPointToPlane, Strategy::IcpPointToPoint]
            .into_iter()
            .map(|s| (Strategy::Distribution, s))
            .collect();
    if ran.contains(&Strategy::TouchRegrasp) {
        pairs.push((Strategy::TouchRegrasp, Strategy::BlindRegrasp));
    }
    if ran.contains(&Strategy::DistributionNbv) {
        // The next best view against one view, its random control and ICP on the same two views.
        pairs.extend(
            [Strategy::Distribution, Strategy::DistributionRandomView, Strategy::IcpTwoViews]
                .map(|s| (Strategy::DistributionNbv, s)),
        );
    }
    let comparisons = pairs.into_iter().map(|(a, b)| compare(a, b)).collect();
    let calibration = LEVELS
        .iter()
        .map(|&level| {
            let hits = |f: fn(&TrialRecord) -> Option<f64>| {
                let v: Vec<f64> = ok.iter().filter_map(|r| f(r)).collect();
                Rate::new(v.iter().filter(|&&x| x <= level).count(), v.len())
            };
            Coverage { level, position: hits(|r| r.credible_position), orientation: hits(|r| r.credible_orientation) }
        })
        .collect();
    let mut sizes: Vec<(usize, IcpVariant)> =
        records.iter().flat_map(|r| r.icp_sweep.iter().map(|s| (s.points, s.variant))).collect();
    sizes.sort_by_key(|&(n, v)| (n, v as u8));
    sizes.dedup();
    let icp_vs_points = sizes
        .into_iter()
        .map(|(n, v)| {
            let these: Vec<_> =
                records.iter().flat_map(|r| r.icp_sweep.iter().filter(|s| s.points == n && s.variant == v)).collect();
            IcpPoints {
                points: n,
                variant: v,
                failure: Rate::new(these.iter().filter(|s| s.failed).count(), these.len()),
                median_position_error_m: median(these.iter().filter_map(|s| s.position_error_m).collect()),
                median_rotation_error_deg: median(these.iter().filter_map(|s| s.rotation_error_deg).collect()),
            }
        })
        .collect();
    let paths = ["trrt", "rrt_connect"]
        .into_iter()
        .map(|planner| {
            let these: Vec<_> =
                ok.iter().flat_map(|r| r.paths.iter().filter(|p| p.planner == planner && p.planned)).collect();
            let mut cl: Vec<f64> = these.iter().filter_map(|p| p.clearance_m).collect();
            cl.sort_by(f64::total_cmp);
            PathSummary {
                planner: planner.to_string(),
                planned: these.len(),
                touches: Rate::new(these.iter().filter(|p| p.touches == Some(true)).count(), these.len()),
                clearance_m: [quantile(&cl, 0.0), quantile(&cl, 0.1), quantile(&cl, 0.5)],
            }
        })
        .collect();
    Summary {
        scene: scene.to_string(),
        scene_seed,
        object: object.to_string(),
        params: params.clone(),
        trials: records.len(),
        failed_trials,
        strategies,
        by_verdict,
        comparisons,
        calibration,
        icp_vs_points,
        paths,
    }
}

/// The summary as the table `posegrasp experiment` prints.
pub fn table(s: &Summary) -> String {
    use std::fmt::Write;
    let mut t = String::new();
    let pct = |r: &Rate| format!("{:5.1} % [{:4.1}, {:5.1}]", 100.0 * r.rate, 100.0 * r.ci95[0], 100.0 * r.ci95[1]);
    let _ =
        writeln!(t, "{}: {} trials ({} failed before a grasp was chosen)", s.scene, s.trials, s.failed_trials.len());
    let _ = writeln!(t, "{:<24} {:>9}  {:<26} {:>10}", "strategy", "success", "rate [95 % Wilson]", "predicted");
    for st in &s.strategies {
        let _ = writeln!(
            t,
            "{:<24} {:>4}/{:<4}  {:<26} {:>9.1} %",
            st.strategy.name(),
            st.success.successes,
            st.success.trials,
            pct(&st.success),
            100.0 * st.mean_predicted
        );
    }
    if let Some(o) = s.strategies.iter().find(|st| st.strategy.name() == "oracle" && st.success.trials > 0) {
        if o.success.successes == 0 {
            let _ = writeln!(
                t,
                "WARNING: the oracle (the grasp chosen on the true pose) never succeeds: the hand cannot grasp this object as set up (see the failures in summary.json); the other rates say nothing about the pose estimates"
            );
        }
    }
    for c in &s.comparisons {
        let _ = writeln!(
            t,
            "{} vs {}: {:+.1} points, {} vs {} trials won alone, McNemar p = {:.3}{}",
            c.better.name(),
            c.than.name(),
            100.0 * c.difference,
            c.only_better,
            c.only_than,
            c.mcnemar_p,
            if c.intervals_disjoint { ", intervals disjoint" } else { ", intervals overlap" }
        );
    }
    for v in &s.by_verdict {
        let d = v.strategies.get("distribution").map(pct).unwrap_or_default();
        let _ = writeln!(t, "verdict {:<14} {:>4} trials, distribution {}", v.decision, v.trials, d);
    }
    for c in s.calibration.iter().filter(|c| [0.5, 0.9, 0.95].contains(&c.level)) {
        let _ = writeln!(
            t,
            "truth in the {:>2.0} % credible region: position {}, orientation {}",
            100.0 * c.level,
            pct(&c.position),
            pct(&c.orientation)
        );
    }
    for i in &s.icp_vs_points {
        let _ = writeln!(t, "ICP {:?} with {:>3} points fails {}", i.variant, i.points, pct(&i.failure));
    }
    for p in &s.paths {
        let mm = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{:.1}", v * 1e3));
        let _ = writeln!(
            t,
            "{:<11} {:>4} paths, touch the true object {}; clearance min/10 %/median {}/{}/{} mm",
            p.planner,
            p.planned,
            pct(&p.touches),
            mm(p.clearance_m[0]),
            mm(p.clearance_m[1]),
            mm(p.clearance_m[2])
        );
    }
    t
}
