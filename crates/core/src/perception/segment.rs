//! Object segmentation from a rectangle on a uniformly coloured table (paper §5.1, after
//! GrabCut's iterated colour models).
//!
//! How it works: each pixel is described by its colour and its chromaticity,
//! (R, G, B, w_c·R/Σ, w_c·G/Σ) with Σ = R + G + B (+1), so that two colours are close only when
//! both agree: the shading across a curved surface scales R, G and B together and leaves the
//! chromaticity of a warm surface away from a grey table's, while a dark saturated colour keeps
//! its distance in RGB from a dark background of a similar hue. The pixels outside the rectangle
//! (table and background) train a background colour model, a Gaussian mixture with `colours`
//! components (k-means centres, then each component's diagonal variance, floored, and weight);
//! the pixels inside start as object and train an object model the same way. Each model is fitted
//! to about 4,000 pixels on a regular grid. Each iteration labels the grid's pixels inside the
//! rectangle by the model of higher likelihood (the object's favoured by `bias` nats), then refits
//! the object model on those labelled object and the background model on the outside and those
//! labelled background; the last labels every pixel of the rectangle. The mask is then cleaned,
//! in the rectangle padded with background: a morphological close and open of radius
//! `smooth_px`, the object regions connected to the rectangle's border removed (as the paper
//! does: what touches the rectangle is table or background), and the holes filled. No graph cut:
//! on a uniform table the colour models alone separate object and table, and the morphology gives
//! the smoothness a cut would.

use image::{GrayImage, Luma, RgbImage};
use imageproc::distance_transform::Norm;
use imageproc::region_labelling::{connected_components, Connectivity};
use rayon::prelude::*;

/// A rectangle in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Roi {
    pub x: u32,
    pub y: u32,
    pub w: u32,
    pub h: u32,
}

impl Roi {
    /// Parses `x,y,w,h`.
    pub fn parse(s: &str) -> Result<Self, String> {
        let v: Vec<u32> = s
            .split(',')
            .map(|t| t.trim().parse::<u32>())
            .collect::<Result<_, _>>()
            .map_err(|_| format!("{s:?}: expected x,y,w,h in whole pixels"))?;
        match v[..] {
            [x, y, w, h] if w > 0 && h > 0 => Ok(Roi { x, y, w, h }),
            _ => Err(format!("{s:?}: expected x,y,w,h with w, h > 0")),
        }
    }

    /// Whether the rectangle lies inside a `width × height` image.
    pub fn fits(&self, width: u32, height: u32) -> bool {
        self.x.saturating_add(self.w) <= width && self.y.saturating_add(self.h) <= height
    }

    fn contains(&self, x: u32, y: u32) -> bool {
        x >= self.x && y >= self.y && x < self.x + self.w && y < self.y + self.h
    }
}

/// Segmentation parameters.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SegmentParams {
    /// k-means centres per colour model.
    pub colours: usize,
    /// Label iterations.
    pub iterations: usize,
    /// Log-likelihood added to the object model (nats; > 0 favours the object).
    pub bias: f64,
    /// Radius of the close / open (pixels).
    pub smooth_px: u8,
    /// Weight of the chromaticity beside RGB in the colour distance (unitless).
    pub chroma_weight: f64,
}

impl Default for SegmentParams {
    fn default() -> Self {
        Self { colours: 5, iterations: 4, bias: 0.0, smooth_px: 2, chroma_weight: 300.0 }
    }
}

impl SegmentParams {
    /// Checks the ranges (field names as in a scene's `[sensor.segmentation]`).
    pub fn validate(&self) -> Result<(), crate::params::ParamError> {
        use crate::params::{count_in_range, in_range};
        count_in_range("sensor.segmentation.colours", self.colours, 1, 32)?;
        count_in_range("sensor.segmentation.iterations", self.iterations, 1, 50)?;
        in_range("sensor.segmentation.bias", self.bias, -50.0, 50.0)?;
        count_in_range("sensor.segmentation.smooth_px", self.smooth_px as usize, 0, 32)?;
        in_range("sensor.segmentation.chroma_weight", self.chroma_weight, 0.0, 10_000.0)
    }
}

type Rgb = [f64; 5];

fn d2(a: &Rgb, b: &Rgb) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}

/// k-means with a deterministic farthest-point start; empty input gives no centres.
fn kmeans(samples: &[Rgb], k: usize) -> Vec<Rgb> {
    if samples.is_empty() {
        return vec![];
    }
    let mut centres = vec![samples[0]];
    let mut near: Vec<f64> = samples.iter().map(|s| d2(s, &centres[0])).collect();
    while centres.len() < k {
        let (i, &d) = near.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).expect("non-empty");
        if d <= 1e-6 {
            break;
        }
        centres.push(samples[i]);
        for (n, s) in near.iter_mut().zip(samples) {
            *n = n.min(d2(s, &samples[i]));
        }
    }
    for _ in 0..8 {
        let mut sum = vec![[0.0; 5]; centres.len()];
        let mut count = vec![0usize; centres.len()];
        for s in samples {
            let j = nearest(&centres, s).0;
            for (acc, v) in sum[j].iter_mut().zip(s) {
                *acc += v;
            }
            count[j] += 1;
        }
        for j in 0..centres.len() {
            if count[j] > 0 {
                centres[j] = sum[j].map(|v| v / count[j] as f64);
            }
        }
    }
    centres
}

/// A Gaussian mixture with diagonal covariances: per component its mean, inverse variances and
/// the constant of its negative log-likelihood (½ Σ ln σ² − ln weight).
struct Mixture(Vec<(Rgb, Rgb, f64)>);

/// Variance floors: RGB and chromaticity (a uniform table is one colour).
const VAR_FLOOR: Rgb = [4.0, 4.0, 4.0, 1.0, 1.0];

impl Mixture {
    fn fit(samples: &[Rgb], k: usize) -> Self {
        let centres = kmeans(samples, k);
        let mut acc = vec![([0.0; 5], 0usize); centres.len()];
        for s in samples {
            let j = nearest(&centres, s).0;
            for (a, (x, m)) in acc[j].0.iter_mut().zip(s.iter().zip(&centres[j])) {
                *a += (x - m).powi(2);
            }
            acc[j].1 += 1;
        }
        let n = samples.len().max(1) as f64;
        Mixture(
            centres
                .iter()
                .zip(acc)
                .filter(|(_, a)| a.1 > 0)
                .map(|(c, (sq, count))| {
                    let var: Rgb = std::array::from_fn(|d| (sq[d] / count as f64).max(VAR_FLOOR[d]));
                    let constant = 0.5 * var.iter().map(|v| v.ln()).sum::<f64>() - (count as f64 / n).ln();
                    (*c, var.map(|v| 1.0 / v), constant)
                })
                .collect(),
        )
    }

    /// Negative log-likelihood (up to a constant) of a feature: the best component's.
    fn nll(&self, x: &Rgb) -> f64 {
        self.0
            .iter()
            .map(|(m, iv, c)| 0.5 * (0..5).map(|d| (x[d] - m[d]).powi(2) * iv[d]).sum::<f64>() + c)
            .fold(f64::INFINITY, f64::min)
    }
}

fn nearest(centres: &[Rgb], s: &Rgb) -> (usize, f64) {
    centres
        .iter()
        .enumerate()
        .map(|(j, c)| (j, d2(c, s)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, f64::INFINITY))
}

/// The colour feature of a pixel (see the module docs).
fn feature(p: [u8; 3], params: &SegmentParams) -> Rgb {
    let (r, g, b) = (p[0] as f64, p[1] as f64, p[2] as f64);
    let sum = r + g + b + 1.0;
    [r, g, b, params.chroma_weight * r / sum, params.chroma_weight * g / sum]
}

/// Every `step`-th pixel's colour feature where `keep` holds.
fn sample(img: &RgbImage, step: u32, params: &SegmentParams, keep: impl Fn(u32, u32) -> bool) -> Vec<Rgb> {
    let mut out = Vec::new();
    for y in (0..img.height()).step_by(step as usize) {
        for x in (0..img.width()).step_by(step as usize) {
            if keep(x, y) {
                out.push(feature(img.get_pixel(x, y).0, params));
            }
        }
    }
    out
}

/// The object mask (255 = object) from the rectangle `roi` (which must fit the image).
pub fn segment(img: &RgbImage, roi: &Roi, params: &SegmentParams) -> GrayImage {
    segment_guided(img, roi, params, None)
}

/// [`segment`] of the second image of a pair, its colour models started from the first image's
/// segmentation (`(image, mask)`): object colours from its mask, background colours from outside
/// it as well as from outside `roi` — so that a wide rectangle, which leaves little outside it,
/// still has a background model.
pub fn segment_guided(
    img: &RgbImage,
    roi: &Roi,
    params: &SegmentParams,
    guide: Option<(&RgbImage, &GrayImage)>,
) -> GrayImage {
    let (w, h) = img.dimensions();
    // Colour models from about SAMPLES pixels each, on grids of whole-image coordinates.
    let step_for = |pixels: u64| ((pixels as f64 / SAMPLES).sqrt().ceil() as u32).max(1);
    let area = roi.w as u64 * roi.h as u64;
    let (step_out, step_in) = (step_for((w as u64 * h as u64).saturating_sub(area)), step_for(area));
    let mut outside = sample(img, step_out, params, |x, y| !roi.contains(x, y));
    let mut inside = sample(img, step_in, params, |x, y| roi.contains(x, y));
    if let Some((gi, gm)) = guide {
        let object = gm.pixels().filter(|v| v[0] > 0).count() as u64;
        let step = step_for((gm.width() as u64 * gm.height() as u64).saturating_sub(object));
        outside.extend(sample(gi, step, params, |x, y| gm.get_pixel(x, y)[0] == 0));
        inside = sample(gi, step_for(object), params, |x, y| gm.get_pixel(x, y)[0] > 0);
    }
    let mut bg = Mixture::fit(&outside, params.colours);
    let mut fg = Mixture::fit(&inside, params.colours);
    // The rectangle's features, row by row.
    let features: Vec<Vec<Rgb>> = (roi.y..roi.y + roi.h)
        .into_par_iter()
        .map(|y| (roi.x..roi.x + roi.w).map(|x| feature(img.get_pixel(x, y).0, params)).collect())
        .collect();
    let label = |fg: &Mixture, bg: &Mixture, s: &Rgb| fg.nll(s) - params.bias < bg.nll(s);
    // The refits read the labels of the sample grid only, so the iterations before the last
    // label that grid; the last labels every pixel of the rectangle.
    let on_grid = |v: u32| v.is_multiple_of(step_in);
    for _ in 1..params.iterations.max(1) {
        let (mut obj, mut back) = (Vec::new(), outside.clone());
        for (dy, row) in features.iter().enumerate() {
            if !on_grid(roi.y + dy as u32) {
                continue;
            }
            for (dx, f) in row.iter().enumerate() {
                if on_grid(roi.x + dx as u32) {
                    if label(&fg, &bg, f) {
                        obj.push(*f);
                    } else {
                        back.push(*f);
                    }
                }
            }
        }
        if !obj.is_empty() {
            fg = Mixture::fit(&obj, params.colours);
        }
        bg = Mixture::fit(&back, params.colours);
    }
    // The cleaning works on the rectangle padded with background, so that the close and open see
    // the rectangle's surroundings as the whole image would.
    let pad = 2 * params.smooth_px as u32 + 2;
    let (cw, ch) = (roi.w + 2 * pad, roi.h + 2 * pad);
    let inner = Roi { x: pad, y: pad, w: roi.w, h: roi.h };
    let labels: Vec<Vec<bool>> =
        features.par_iter().map(|row| row.iter().map(|f| label(&fg, &bg, f)).collect()).collect();
    let mut mask = GrayImage::new(cw, ch);
    for (dy, row) in labels.iter().enumerate() {
        for (dx, &object) in row.iter().enumerate() {
            if object {
                mask.put_pixel(pad + dx as u32, pad + dy as u32, Luma([255]));
            }
        }
    }
    if params.smooth_px > 0 {
        mask = imageproc::morphology::close(&mask, Norm::LInf, params.smooth_px);
        mask = imageproc::morphology::open(&mask, Norm::LInf, params.smooth_px);
    }
    // Object regions touching the rectangle's border are table or background.
    let on_border =
        |x: u32, y: u32| x == inner.x || y == inner.y || x + 1 == inner.x + inner.w || y + 1 == inner.y + inner.h;
    remove_components(&mut mask, &inner, 255, |x, y| !inner.contains(x, y) || on_border(x, y));
    // Holes: background regions that do not reach the rectangle's border.
    let background = GrayImage::from_fn(cw, ch, |x, y| Luma([if mask.get_pixel(x, y)[0] > 0 { 0 } else { 255 }]));
    let comps = connected_components(&background, Connectivity::Four, Luma([0u8]));
    let n = comps.pixels().map(|p| p[0]).max().unwrap_or(0) as usize;
    let mut open_to_border = vec![false; n + 1];
    for (x, y, l) in comps.enumerate_pixels() {
        if l[0] > 0 && (!inner.contains(x, y) || on_border(x, y)) {
            open_to_border[l[0] as usize] = true;
        }
    }
    let mut out = GrayImage::new(w, h);
    for (x, y, l) in comps.enumerate_pixels() {
        if inner.contains(x, y) && (l[0] == 0 || !open_to_border[l[0] as usize]) {
            out.put_pixel(roi.x + x - pad, roi.y + y - pad, Luma([255]));
        }
    }
    out
}

/// About how many pixels each colour model is fitted to.
const SAMPLES: f64 = 4_000.0;

/// Clears the `value` components of `mask` that have a pixel where `touches` holds (keeps the
/// others); only components meeting the rectangle are looked at.
fn remove_components(mask: &mut GrayImage, roi: &Roi, value: u8, touches: impl Fn(u32, u32) -> bool) {
    let labels = connected_components(&*mask, Connectivity::Eight, Luma([0u8]));
    let n = labels.pixels().map(|p| p[0]).max().unwrap_or(0) as usize;
    let mut bad = vec![false; n + 1];
    for (x, y, l) in labels.enumerate_pixels() {
        if l[0] > 0 && touches(x, y) {
            bad[l[0] as usize] = true;
        }
    }
    for (x, y, l) in labels.enumerate_pixels() {
        if l[0] > 0 && bad[l[0] as usize] && mask.get_pixel(x, y)[0] == value && roi.contains(x, y) {
            mask.put_pixel(x, y, Luma([0]));
        }
    }
}

/// Intersection over union of two masks (non-zero = in).
pub fn iou(a: &GrayImage, b: &GrayImage) -> f64 {
    let (mut inter, mut union) = (0usize, 0usize);
    for (p, q) in a.pixels().zip(b.pixels()) {
        let (x, y) = (p[0] > 0, q[0] > 0);
        inter += (x && y) as usize;
        union += (x || y) as usize;
    }
    if union == 0 {
        1.0
    } else {
        inter as f64 / union as f64
    }
}
