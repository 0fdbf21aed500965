//! A run's stage plots — the ones the workbench shows beside its views, drawn for papers: the
//! filter's iterations (Alg. 2's δ_n and T_n shrinking, the best potential, the neighbourhoods
//! kept), the particle weights' histogram, the grasp candidates' Eq. 7 scores sorted, and the
//! Eq. 10 cost along the planned paths. `posegrasp run` writes them beside its figures and the
//! workbench's Export into its folder, in the formats of [`crate::plots`]; a plot without data
//! (no planning) is not written and the caller is told why.
//!
//! The data of each plot ([`weight_histogram`], [`sorted_scores`], [`path_cost`]) is computed
//! here once, for these files and for the workbench's live plots alike.

use crate::estimation::Estimate;
use crate::grasp::GraspReport;
use crate::planning::{PathReport, PlanningReport};
use crate::plots::{chart, legend, write_plot, Area, DrawResult, Plot, PlotError, PlotOptions, BLUE, GREY, ORANGE};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

const GREEN: RGBColor = RGBColor(40, 160, 70);
const PURPLE: RGBColor = RGBColor(130, 70, 170);

/// The plots' file names (without extension).
pub const NAMES: [&str; 4] = ["filter_iterations", "particle_weights", "grasp_scores", "path_cost"];

/// The particle weights' histogram on a log₁₀ scale: `(lowest bin edge, bin width, counts)`,
/// `bins` bins from the lightest weight (but not below 10⁻³⁰) to the heaviest.
pub fn weight_histogram(est: &Estimate, bins: usize) -> (f64, f64, Vec<usize>) {
    let logs: Vec<f64> = est.particles.iter().map(|p| p.weight.max(1e-300).log10()).collect();
    let lo = logs.iter().copied().fold(f64::INFINITY, f64::min).max(-30.0);
    let hi = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let bins = bins.max(1);
    let width = ((hi - lo) / bins as f64).max(1e-6);
    let mut counts = vec![0usize; bins];
    for &l in &logs {
        counts[(((l.max(lo) - lo) / width) as usize).min(bins - 1)] += 1;
    }
    (lo, width, counts)
}

/// The candidates' scores from the best down, each with whether it was kept (its status ok).
pub fn sorted_scores(g: &GraspReport) -> Vec<(f64, bool)> {
    let mut order: Vec<usize> = (0..g.candidates.len()).collect();
    order.sort_by(|&a, &b| g.candidates[b].score.total_cmp(&g.candidates[a].score).then(a.cmp(&b)));
    order.iter().map(|&i| (g.candidates[i].score, g.candidates[i].status.is_ok())).collect()
}

/// The Eq. 10 cost along a path, against the fraction of its points (0 the start, 1 the goal);
/// points whose cost is unknown are left out.
pub fn path_cost(r: &PathReport) -> Vec<[f64; 2]> {
    let n = r.cost.len().max(2) as f64 - 1.0;
    r.cost.iter().enumerate().filter_map(|(i, c)| c.map(|c| [i as f64 / n, c])).collect()
}

struct Iterations<'a>(&'a Estimate);
/// One of an iteration's quantities.
type Of = fn(&crate::estimation::IterationStats) -> f64;
struct Weights<'a>(&'a Estimate);
struct Scores<'a>(&'a GraspReport);
struct Cost<'a>(&'a PlanningReport);

/// Writes the stage plots of a run into `dir`: the files written and, for each plot left out,
/// why.
pub fn write_stage_plots(
    dir: &Path,
    est: &Estimate,
    grasp: &GraspReport,
    planning: Option<&PlanningReport>,
    options: &PlotOptions,
) -> Result<(Vec<PathBuf>, Vec<String>), PlotError> {
    crate::plots::remove_old(dir, &NAMES)?;
    let mut written = vec![
        write_plot(&dir.join(NAMES[0]), options, &Iterations(est))?,
        write_plot(&dir.join(NAMES[1]), options, &Weights(est))?,
    ];
    let mut skipped = Vec::new();
    if grasp.candidates.is_empty() {
        skipped.push("grasp_scores: no grasp candidate".to_string());
    } else {
        written.push(write_plot(&dir.join(NAMES[2]), options, &Scores(grasp))?);
    }
    let has_cost = |r: &PathReport| r.cost.iter().any(Option::is_some);
    let planned = |p: &PlanningReport| has_cost(&p.result) || p.baseline.as_ref().is_some_and(has_cost);
    match planning {
        Some(p) if planned(p) => {
            written.push(write_plot(&dir.join(NAMES[3]), options, &Cost(p))?);
        }
        Some(_) => skipped.push("path_cost: no path was planned (planning failed)".to_string()),
        None => skipped.push("path_cost: no path was planned (planning.enabled = false)".to_string()),
    }
    Ok((written, skipped))
}

impl Plot for Iterations<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &Area<DB>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let it = &self.0.iterations;
        // As the workbench's plot: a zero (no neighbourhood kept) at 10⁻⁹, not flattening the rest.
        let log = |x: f64| x.max(1e-9).log10();
        let series: [(&str, RGBColor, Of); 5] = [
            ("δ position (mm)", BLUE, |s| s.delta_pos_m * 1e3),
            ("δ rotation (°)", ORANGE, |s| s.delta_rot_deg),
            ("temperature T", PURPLE, |s| s.temperature),
            ("best potential", GREEN, |s| s.best_potential),
            ("neighbourhoods kept", GREY, |s| s.neighbourhoods_kept as f64),
        ];
        let values: Vec<f64> = series.iter().flat_map(|(_, _, f)| it.iter().map(|s| log(f(s)))).collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min).min(0.0).floor();
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max).max(1.0).ceil();
        let last = it.last().map_or(1, |s| s.iteration.max(1)) as f64;
        let mut c = chart(root, "Scaling Series: the iterations (Alg. 2)", 45, 0.0..last, lo..hi)?;
        c.configure_mesh().x_desc("iteration n").y_desc("log₁₀ of the value").label_style(("sans-serif", 16)).draw()?;
        for (name, colour, f) in series {
            let pts: Vec<(f64, f64)> = it.iter().map(|s| (s.iteration as f64, log(f(s)))).collect();
            c.draw_series(LineSeries::new(pts, colour.stroke_width(2)))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        }
        legend(&mut c, SeriesLabelPosition::UpperRight)
    }
}

impl Plot for Weights<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &Area<DB>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (lo, width, counts) = weight_histogram(self.0, 30);
        let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.1;
        let caption = format!("Particle weights ({} particles)", self.0.particles.len());
        let mut c = chart(root, &caption, 45, lo..lo + width * counts.len() as f64, 0.0..top)?;
        c.configure_mesh()
            .y_label_formatter(&|y| format!("{y:.0}"))
            .x_desc("log₁₀ normalised weight")
            .y_desc("particles")
            .label_style(("sans-serif", 16))
            .draw()?;
        c.draw_series(counts.iter().enumerate().map(|(i, &n)| {
            let x0 = lo + i as f64 * width;
            Rectangle::new([(x0, 0.0), (x0 + width * 0.9, n as f64)], BLUE.filled())
        }))?;
        Ok(())
    }
}

impl Plot for Scores<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &Area<DB>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let scores = sorted_scores(self.0);
        let n = scores.len() as f64;
        let caption = format!("Grasp candidates, Eq. 7 score over {} hypotheses", self.0.hypotheses);
        let mut c = chart(root, &caption, 45, -0.5..n - 0.5, 0.0..1.0)?;
        c.configure_mesh()
            .disable_x_mesh()
            .x_label_formatter(&|x| format!("{x:.0}"))
            .x_desc("candidate, by score")
            .y_desc("score (success probability)")
            .label_style(("sans-serif", 16))
            .draw()?;
        for (kept, colour, name) in [(true, GREEN, "kept"), (false, GREY, "dropped (reach, collision, closing)")] {
            c.draw_series(scores.iter().enumerate().filter(|(_, s)| s.1 == kept).map(|(r, s)| {
                let x = r as f64;
                Rectangle::new([(x - 0.4, 0.0), (x + 0.4, s.0.max(0.002))], colour.filled())
            }))?
            .label(name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], colour.filled()));
        }
        legend(&mut c, SeriesLabelPosition::UpperRight)
    }
}

impl Plot for Cost<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &Area<DB>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let paths: Vec<(&str, RGBColor, Vec<[f64; 2]>)> =
            std::iter::once(("T-RRT (Eq. 10)", BLUE, path_cost(&self.0.result)))
                .chain(self.0.baseline.iter().map(|b| ("RRT-Connect", ORANGE, path_cost(b))))
                .filter(|(_, _, p)| !p.is_empty())
                .collect();
        let top = paths.iter().flat_map(|(_, _, p)| p.iter().map(|q| q[1])).fold(0.0_f64, f64::max).max(1e-6) * 1.1;
        let mut c = chart(root, "Eq. 10 cost along the paths", 45, 0.0..1.0, 0.0..top)?;
        c.configure_mesh()
            .x_desc("fraction of the path (0 the start, 1 the pre-grasp)")
            .y_desc("cost c(q)")
            .label_style(("sans-serif", 16))
            .draw()?;
        for (name, colour, p) in paths {
            c.draw_series(LineSeries::new(p.iter().map(|q| (q[0], q[1])), colour.stroke_width(2)))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        }
        legend(&mut c, SeriesLabelPosition::UpperRight)
    }
}
