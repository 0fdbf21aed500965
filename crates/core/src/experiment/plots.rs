//! The experiment's plots: success per strategy with Wilson 95 % intervals, the credible regions'
//! calibration curve, ICP failure against the number of points, and the paths' clearance to the
//! true object (not written when no path was planned: a plot without data says nothing).
//!
//! Each is drawn once with `plotters` on a 900 × 600 canvas, text in egui's bundled Ubuntu Light
//! face, and written as PNG (the canvas drawn into a pixel buffer, 900 × 600 px; with a `dpi`,
//! the SVG below rasterised by `resvg` at that resolution, text scaling with it), SVG
//! (`plotters`' SVG backend: labels stay text in a generic `sans-serif` family; printed 7 × 4.67
//! in, axis labels 7 pt, titles 11 pt) or PDF (that SVG through `svg2pdf` with the bundled face
//! as its sans-serif, embedded, so the labels are real text even on a machine with no fonts).

use super::summary::{Rate, Summary};
use super::TrialRecord;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::{Path, PathBuf};

/// A plot that could not be drawn or written.
#[derive(Debug, thiserror::Error)]
#[error("plot {path}: {message}")]
pub struct PlotError {
    pub path: String,
    pub message: String,
}

const SIZE: (u32, u32) = (900, 600);
/// The printed size of the vector plots (inches): 900 canvas units over 7 in.
const PAGE_IN: (f64, f64) = (7.0, 7.0 * 600.0 / 900.0);

/// The plots' file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum PlotFormat {
    #[default]
    Png,
    Svg,
    Pdf,
}

impl PlotFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            PlotFormat::Png => "png",
            PlotFormat::Svg => "svg",
            PlotFormat::Pdf => "pdf",
        }
    }
}

/// How the plots are written: the format and, for PNG, the resolution (dots per inch of the
/// 7-inch-wide figure; none: the 900-pixel canvas).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlotOptions {
    pub format: PlotFormat,
    pub dpi: Option<f64>,
}

impl PlotOptions {
    /// `dpi`, when given, in [10, 2400] (a 70–16,800-pixel-wide PNG).
    pub fn validate(&self) -> Result<(), crate::params::ParamError> {
        if let Some(d) = self.dpi {
            crate::params::in_range("--dpi", d, 10.0, 2400.0)?;
        }
        Ok(())
    }
}
const BLUE: RGBColor = RGBColor(46, 103, 178);
const ORANGE: RGBColor = RGBColor(224, 123, 32);
const GREY: RGBColor = RGBColor(150, 150, 150);

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType face bundled with egui.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
    });
}

/// Which of a coverage row's two rates a series shows.
type CoverageOf = fn(&super::summary::Coverage) -> &Rate;

type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// One plot, drawn on any backend.
trait Plot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, plotters::coord::Shift>) -> DrawResult
    where
        DB::ErrorType: 'static;
}

/// Draws `plot` and writes it to `path` (its extension chosen by `options`).
fn write_plot(path: &Path, options: &PlotOptions, plot: &impl Plot) -> Result<PathBuf, PlotError> {
    register_font();
    let path = path.with_extension(options.format.extension());
    let err = |message: String| PlotError { path: path.display().to_string(), message };
    match options.format {
        PlotFormat::Png => match options.dpi {
            None => {
                let mut buf = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
                {
                    let root = BitMapBackend::with_buffer(&mut buf, SIZE).into_drawing_area();
                    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
                    plot.draw(&root).map_err(|e| err(e.to_string()))?;
                    root.present().map_err(|e| err(e.to_string()))?;
                }
                let img = image::RgbImage::from_raw(SIZE.0, SIZE.1, buf).ok_or_else(|| err("buffer size".into()))?;
                img.save(&path).map_err(|e| err(e.to_string()))?;
            }
            // At a chosen resolution: the SVG rasterised (resvg), the text scaling with it.
            Some(dpi) => {
                let svg = svg_of(plot).map_err(|e| err(e.to_string()))?;
                let tree = svg_tree(&svg).map_err(err)?;
                // usvg sizes the page in CSS pixels (96 per inch).
                let scale = (dpi / 96.0) as f32;
                let (w, h) = ((PAGE_IN.0 * dpi).round() as u32, (PAGE_IN.1 * dpi).round() as u32);
                let mut pixmap = resvg::tiny_skia::Pixmap::new(w, h).ok_or_else(|| err("image size".into()))?;
                pixmap.fill(resvg::tiny_skia::Color::WHITE);
                resvg::render(&tree, resvg::tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
                let rgba = image::RgbaImage::from_raw(w, h, pixmap.take()).ok_or_else(|| err("buffer size".into()))?;
                image::DynamicImage::ImageRgba8(rgba).to_rgb8().save(&path).map_err(|e| err(e.to_string()))?;
            }
        },
        PlotFormat::Svg | PlotFormat::Pdf => {
            let svg = svg_of(plot).map_err(|e| err(e.to_string()))?;
            let bytes = match options.format {
                PlotFormat::Svg => svg.into_bytes(),
                _ => pdf_of(&svg).map_err(err)?,
            };
            std::fs::write(&path, bytes).map_err(|e| err(e.to_string()))?;
        }
    }
    Ok(path)
}

/// The plot as an SVG document printed 7 inches wide.
fn svg_of(plot: &impl Plot) -> Result<String, Box<dyn std::error::Error>> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        plot.draw(&root)?;
        root.present()?;
    }
    let sized = format!(r#"width="{}in" height="{:.3}in""#, PAGE_IN.0, PAGE_IN.1);
    Ok(svg.replacen(&format!(r#"width="{}" height="{}""#, SIZE.0, SIZE.1), &sized, 1))
}

/// An SVG document parsed with the bundled font as its sans-serif face (a fresh machine has no
/// system fonts, and text without a face would be dropped).
fn svg_tree(svg: &str) -> Result<svg2pdf::usvg::Tree, String> {
    use svg2pdf::usvg;
    let mut fonts = usvg::fontdb::Database::new();
    fonts.load_font_data(epaint_default_fonts::UBUNTU_LIGHT.to_vec());
    let family = fonts.faces().next().and_then(|f| f.families.first()).map(|f| f.0.clone());
    if let Some(family) = family {
        fonts.set_sans_serif_family(family);
    }
    let options = usvg::Options { fontdb: std::sync::Arc::new(fonts), ..Default::default() };
    usvg::Tree::from_str(svg, &options).map_err(|e| crate::report::chain(&e))
}

/// An SVG document as PDF, its text set in the bundled font (embedded).
fn pdf_of(svg: &str) -> Result<Vec<u8>, String> {
    let tree = svg_tree(svg)?;
    // usvg reads the page size in CSS pixels (96 per inch).
    svg2pdf::to_pdf(&tree, svg2pdf::ConversionOptions::default(), svg2pdf::PageOptions { dpi: 96.0 })
        .map_err(|e| e.to_string())
}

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

type Area<DB> = DrawingArea<DB, plotters::coord::Shift>;
type Chart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>;

/// A chart on `root` with the plots' caption, margin and label areas.
fn chart<'a, DB: DrawingBackend>(
    root: &'a Area<DB>,
    caption: &str,
    x_label_area: u32,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> Result<Chart<'a, DB>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    Ok(ChartBuilder::on(root)
        .caption(caption, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(x_label_area)
        .y_label_area_size(60)
        .build_cartesian_2d(x, y)?)
}

/// The series' legend at `position`.
fn legend<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>, position: SeriesLabelPosition) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .border_style(BLACK)
        .background_style(WHITE)
        .label_font(("sans-serif", 16))
        .draw()?;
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
    // A plot of another format, or one left out this time, from an earlier run in `dir` would
    // read as this run's: removed first.
    for name in ["success", "calibration", "icp_points", "clearance"] {
        for format in [PlotFormat::Png, PlotFormat::Svg, PlotFormat::Pdf] {
            let old = dir.join(name).with_extension(format.extension());
            if old.exists() {
                std::fs::remove_file(&old)
                    .map_err(|e| PlotError { path: old.display().to_string(), message: e.to_string() })?;
            }
        }
    }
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
