//! The experiment's plots: success per strategy with Wilson 95 % intervals, the credible regions'
//! calibration curve, ICP failure against the number of points, and the paths' clearance to the
//! true object (not written when no path was planned: a plot without data says nothing).
//!
//! Each is drawn and written as [`crate::plots`] says (PNG at any resolution, SVG or PDF).

use super::summary::{Rate, Summary};
use super::TrialRecord;
use crate::plots::{chart, legend, write_plot, Area, DrawResult, Plot, BLUE, GREY, ORANGE};
pub use crate::plots::{PlotError, PlotFormat, PlotOptions};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Which of a coverage row's two rates a series shows.
type CoverageOf = fn(&super::summary::Coverage) -> &Rate;

fn whisker<DB: DrawingBackend>(
    chart: &mut ChartContext<
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    x: f64,
    r: &Rate,
    half_width: f64,
    colour: RGBColor,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let style = colour.stroke_width(2);
    chart.draw_series(std::iter::once(PathElement::new(vec![(x, r.ci95[0]), (x, r.ci95[1])], style)))?;
    for y in r.ci95 {
        chart.draw_series(std::iter::once(PathElement::new(vec![(x - half_width, y), (x + half_width, y)], style)))?;
    }
    Ok(())
}

/// The label of a category axis at `x`: the category's name at whole positions, else nothing.
fn category_label(labels: &[String], x: f64) -> String {
    let i = x.round();
    if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
        labels[i as usize].clone()
    } else {
        String::new()
    }
}

/// The four plots, each drawn by its function.
struct Success<'a>(&'a Summary);
struct Calibration<'a>(&'a Summary);
struct IcpPoints<'a>(&'a Summary);
struct Clearance<'a>(&'a [TrialRecord]);

macro_rules! plot_by {
    ($ty:ident, $f:ident) => {
        impl Plot for $ty<'_> {
            fn draw<DB: DrawingBackend>(&self, root: &Area<DB>) -> DrawResult
            where
                DB::ErrorType: 'static,
            {
                $f(root, self.0)
            }
        }
    };
}
plot_by!(Success, success);
plot_by!(Calibration, calibration);
plot_by!(IcpPoints, icp_points);
plot_by!(Clearance, clearance);

/// Writes the plots into `dir` in `options`' format: the files written, and for each plot left
/// out, why (a plot without data is not written).
pub fn write_plots(
    dir: &Path,
    s: &Summary,
    records: &[TrialRecord],
    options: &PlotOptions,
) -> Result<(Vec<PathBuf>, Vec<String>), PlotError> {
    crate::plots::remove_old(dir, &["success", "calibration", "icp_points", "clearance"])?;
    let mut written = vec![
        write_plot(&dir.join("success"), options, &Success(s))?,
        write_plot(&dir.join("calibration"), options, &Calibration(s))?,
    ];
    let mut skipped = Vec::new();
    if s.icp_vs_points.is_empty() {
        skipped.push("icp_points: no ICP sweep in these trials".to_string());
    } else {
        written.push(write_plot(&dir.join("icp_points"), options, &IcpPoints(s))?);
    }
    if records.iter().any(|r| r.paths.iter().any(|o| o.clearance_m.is_some())) {
        written.push(write_plot(&dir.join("clearance"), options, &Clearance(records))?);
    } else {
        skipped.push("clearance: no path was planned (--no-planning, or every plan failed)".to_string());
    }
    Ok((written, skipped))
}

fn success<DB: DrawingBackend>(root: &Area<DB>, s: &Summary) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let n = s.strategies.len();
    let caption = format!("{}: grasp success on the true pose ({} trials)", s.scene, s.trials);
    let mut chart = chart(root, &caption, 40, -0.5..(n as f64 - 0.5), 0.0..1.0)?;
    let names: Vec<String> = s.strategies.iter().map(|st| st.strategy.name().to_string()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n)
        .x_label_formatter(&|x| category_label(&names, *x))
        .y_desc("success rate (bars: 95 % Wilson interval)")
        .label_style(("sans-serif", 16))
        .draw()?;
    for (i, st) in s.strategies.iter().enumerate() {
        let x = i as f64;
        let colour = if i == 0 { BLUE } else { GREY };
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x - 0.3, 0.0), (x + 0.3, st.success.rate)],
            colour.filled(),
        )))?;
        whisker(&mut chart, x, &st.success, 0.08, BLACK)?;
    }
    Ok(())
}

fn calibration<DB: DrawingBackend>(root: &Area<DB>, s: &Summary) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut chart = chart(root, "Calibration: truth inside the α credible region", 45, 0.0..1.0, 0.0..1.0)?;
    chart
        .configure_mesh()
        .x_desc("nominal level α")
        .y_desc("observed frequency")
        .label_style(("sans-serif", 16))
        .draw()?;
    chart.draw_series(std::iter::once(PathElement::new(vec![(0.0, 0.0), (1.0, 1.0)], GREY.stroke_width(1))))?;
    let series: [(&str, RGBColor, CoverageOf); 2] =
        [("position", BLUE, |c| &c.position), ("orientation", ORANGE, |c| &c.orientation)];
    for (k, (name, colour, get)) in series.into_iter().enumerate() {
        let dx = (k as f64 - 0.5) * 0.008;
        let pts: Vec<(f64, f64)> = s.calibration.iter().map(|c| (c.level + dx, get(c).rate)).collect();
        chart
            .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
        for c in &s.calibration {
            whisker(&mut chart, c.level + dx, get(c), 0.006, colour)?;
        }
    }
    legend(&mut chart, SeriesLabelPosition::UpperLeft)
}

fn icp_points<DB: DrawingBackend>(root: &Area<DB>, s: &Summary) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut sizes: Vec<usize> = s.icp_vs_points.iter().map(|i| i.points).collect();
    sizes.dedup();
    let n = sizes.len().max(1);
    let mut chart =
        chart(root, "ICP alone: failure rate against the number of points", 45, -0.5..(n as f64 - 0.5), 0.0..1.0)?;
    let labels: Vec<String> = sizes.iter().map(|n| n.to_string()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n)
        .x_label_formatter(&|x| category_label(&labels, *x))
        .x_desc(format!(
            "points (failure: farther than {:.0} mm or {:.0}° from the truth)",
            s.params.icp_failure_m * 1e3,
            s.params.icp_failure_deg
        ))
        .y_desc("failure rate")
        .label_style(("sans-serif", 16))
        .draw()?;
    for (k, (variant, colour)) in
        [(crate::estimation::IcpVariant::PointToPlane, BLUE), (crate::estimation::IcpVariant::PointToPoint, ORANGE)]
            .into_iter()
            .enumerate()
    {
        let dx = (k as f64 - 0.5) * 0.06;
        let these: Vec<(f64, &Rate)> = s
            .icp_vs_points
            .iter()
            .filter(|i| i.variant == variant)
            .filter_map(|i| sizes.iter().position(|&n| n == i.points).map(|x| (x as f64 + dx, &i.failure)))
            .collect();
        chart
            .draw_series(LineSeries::new(these.iter().map(|(x, r)| (*x, r.rate)), colour.stroke_width(2)))?
            .label(format!("{variant:?}"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        for (x, r) in &these {
            chart.draw_series(std::iter::once(Circle::new((*x, r.rate), 4, colour.filled())))?;
            whisker(&mut chart, *x, r, 0.04, colour)?;
        }
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)
}

fn clearance<DB: DrawingBackend>(root: &Area<DB>, records: &[TrialRecord]) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let planners = [("trrt", "T-RRT (Eq. 10)", BLUE), ("rrt_connect", "RRT-Connect", ORANGE)];
    let values: Vec<Vec<f64>> = planners
        .iter()
        .map(|(p, _, _)| {
            records
                .iter()
                .flat_map(|r| r.paths.iter().filter(|o| o.planner == *p).filter_map(|o| o.clearance_m))
                .map(|c| c * 1e3)
                .collect()
        })
        .collect();
    let top = values.iter().flatten().copied().fold(10.0_f64, f64::max).min(200.0);
    let bins = 20usize;
    let width = top / bins as f64;
    let counts: Vec<Vec<usize>> = values
        .iter()
        .map(|v| {
            let mut c = vec![0usize; bins];
            for &x in v {
                c[((x / width) as usize).min(bins - 1)] += 1;
            }
            c
        })
        .collect();
    let ymax = counts.iter().flatten().copied().max().unwrap_or(1).max(1) as f64 * 1.1;
    let mut chart = chart(root, "Clearance of the paths to the true object", 45, 0.0..top, 0.0..ymax)?;
    chart
        .configure_mesh()
        .x_desc("smallest distance from the start to the pre-grasp (mm; 0 = touches)")
        .y_desc("paths")
        .label_style(("sans-serif", 16))
        .draw()?;
    for (k, ((_, label, colour), c)) in planners.iter().zip(&counts).enumerate() {
        let colour = *colour;
        let off = k as f64 * width / 2.0;
        chart
            .draw_series(c.iter().enumerate().map(|(b, &n)| {
                let x0 = b as f64 * width + off;
                Rectangle::new([(x0, 0.0), (x0 + width / 2.0, n as f64)], colour.filled())
            }))?
            .label(*label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], colour.filled()));
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)
}
