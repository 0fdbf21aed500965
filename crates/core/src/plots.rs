//! Plots for papers, shared by the experiment's plots and a run's stage plots: one drawing per
//! plot with `plotters` on a 900 × 600 canvas, text in egui's bundled Ubuntu Light face, written
//! as PNG (the canvas drawn into a pixel buffer, 900 × 600 px; with a `dpi`, the SVG below
//! rasterised by `resvg` at that resolution, text scaling with it), SVG (`plotters`' SVG backend:
//! labels stay text in a generic `sans-serif` family; printed 7 × 4.67 in, axis labels 7 pt,
//! titles 11 pt) or PDF (that SVG through `svg2pdf` with the bundled face as its sans-serif,
//! embedded, so the labels are real text even on a machine with no fonts).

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

pub const SIZE: (u32, u32) = (900, 600);
/// The printed size of the vector plots (inches): 900 canvas units over 7 in.
pub const PAGE_IN: (f64, f64) = (7.0, 7.0 * 600.0 / 900.0);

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
pub const BLUE: RGBColor = RGBColor(46, 103, 178);
pub const ORANGE: RGBColor = RGBColor(224, 123, 32);
pub const GREY: RGBColor = RGBColor(150, 150, 150);

pub fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType face bundled with egui.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
    });
}

pub type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// One plot, drawn on any backend.
pub trait Plot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, plotters::coord::Shift>) -> DrawResult
    where
        DB::ErrorType: 'static;
}

/// Draws `plot` and writes it to `path` (its extension chosen by `options`).
pub fn write_plot(path: &Path, options: &PlotOptions, plot: &impl Plot) -> Result<PathBuf, PlotError> {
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
pub fn pdf_of(svg: &str) -> Result<Vec<u8>, String> {
    let tree = svg_tree(svg)?;
    // usvg reads the page size in CSS pixels (96 per inch).
    svg2pdf::to_pdf(&tree, svg2pdf::ConversionOptions::default(), svg2pdf::PageOptions { dpi: 96.0 })
        .map_err(|e| e.to_string())
}

pub type Area<DB> = DrawingArea<DB, plotters::coord::Shift>;
pub type Chart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>;

/// A chart on `root` with the plots' caption, margin and label areas.
pub fn chart<'a, DB: DrawingBackend>(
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
pub fn legend<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>, position: SeriesLabelPosition) -> DrawResult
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

/// Removes the plots named `names` of every format from `dir`: a plot of another format, or one
/// left out this time, from an earlier run in the folder would read as this run's.
pub fn remove_old(dir: &Path, names: &[&str]) -> Result<(), PlotError> {
    for name in names {
        for format in [PlotFormat::Png, PlotFormat::Svg, PlotFormat::Pdf] {
            let old = dir.join(name).with_extension(format.extension());
            if old.exists() {
                std::fs::remove_file(&old)
                    .map_err(|e| PlotError { path: old.display().to_string(), message: e.to_string() })?;
            }
        }
    }
    Ok(())
}
