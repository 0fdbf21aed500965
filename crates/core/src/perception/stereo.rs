//! From two images to a point cloud (paper §5.1): features in the segmented images, each left
//! feature matched to the right feature of smallest descriptor distance among those within
//! `epipolar_px` of its epipolar line, then triangulated.
//!
//! How it works: FAST-9 corners (`imageproc`) inside each mask, eroded so that a descriptor's
//! 31-pixel patch stays on the object, thinned to the strongest per `nms_px` cell and capped at
//! `max_features`; 256-bit BRIEF descriptors with one seeded set of test pairs shared by both
//! images (the viewpoint change between the eyes is a few degrees, so an unoriented descriptor
//! serves). The epipolar line of a left feature is E·x̂ in the right camera's undistorted
//! normalised coordinates (E = [T]ₓR); a right feature is a candidate when its undistorted pixel
//! lies within `epipolar_px` of the line (distance scaled by the right focal length) and the pair
//! triangulates in front of both cameras within `depth_range_m`. The match is the candidate of
//! smallest Hamming distance; optional filters (each reports how many it removed): a maximum
//! distance, Lowe's ratio test against the second-best candidate, and a left–right check (the
//! left feature must be the best among the right feature's own candidates). The right point is
//! refined to sub-pixel precision along the line by a parabola through the normalised
//! cross-correlation of 9×9 patches at −1, 0, +1 pixel. Triangulation is the midpoint of the two
//! rays ([`super::calibration::StereoCalibration::triangulate`]), kept with its reprojection
//! error, and moved to the world with the left camera's pose when the calibration has it.

use super::calibration::StereoCalibration;
use super::segment::{segment, segment_guided, Roi, SegmentParams};
use image::{GrayImage, RgbImage};
use imageproc::binary_descriptors::brief::{brief, BriefDescriptor, TestPair};
use imageproc::binary_descriptors::BinaryDescriptor;
use imageproc::distance_transform::Norm;
use nalgebra::{Point2, Vector2, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Matching parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MatchParams {
    /// FAST intensity threshold.
    pub fast_threshold: u8,
    /// One corner per cell of this side (pixels).
    pub nms_px: u32,
    /// Most corners kept per image (the strongest).
    pub max_features: usize,
    /// Largest distance of a candidate to the epipolar line (pixels; the paper: 1.5).
    pub epipolar_px: f64,
    /// Largest Hamming distance of a match (of 256 bits).
    pub max_hamming: u32,
    /// Lowe's ratio test (best / second best < ratio); none: off.
    pub ratio: Option<f64>,
    /// Keep a match only if the right feature's best match back in the left image is the same.
    pub left_right_check: bool,
    /// Refine each match along the epipolar line to a fraction of a pixel (a parabola through the
    /// image correlation at −1, 0 and +1 px).
    pub subpixel: bool,
    /// Depth range of the matched points in the left camera (m).
    pub depth_range_m: [f64; 2],
    /// Seed of the BRIEF test pairs.
    pub seed: u64,
}

impl Default for MatchParams {
    fn default() -> Self {
        Self {
            fast_threshold: 20,
            nms_px: 4,
            max_features: 600,
            epipolar_px: 1.5,
            max_hamming: 60,
            ratio: Some(0.9),
            left_right_check: true,
            subpixel: true,
            depth_range_m: [0.05, 3.0],
            seed: 0,
        }
    }
}

impl MatchParams {
    /// Checks the ranges (field names as in a scene's `[sensor.matching]`).
    pub fn validate(&self) -> Result<(), crate::params::ParamError> {
        use crate::params::{count_in_range, in_range_open_low, ParamError};
        count_in_range("sensor.matching.fast_threshold", self.fast_threshold as usize, 1, 254)?;
        count_in_range("sensor.matching.nms_px", self.nms_px as usize, 1, 256)?;
        count_in_range("sensor.matching.max_features", self.max_features, 1, 1_000_000)?;
        in_range_open_low("sensor.matching.epipolar_px", self.epipolar_px, 0.0, 100.0)?;
        count_in_range("sensor.matching.max_hamming", self.max_hamming as usize, 0, 256)?;
        if let Some(r) = self.ratio {
            in_range_open_low("sensor.matching.ratio", r, 0.0, 1.0)?;
        }
        let [near, far] = self.depth_range_m;
        in_range_open_low("sensor.matching.depth_range_m[0]", near, 0.0, 1e4)?;
        if !(far.is_finite() && far > near && far <= 1e4) {
            return Err(ParamError::new(
                "sensor.matching.depth_range_m[1]",
                crate::params::number(far),
                format!("a finite number in ({near}, 10000]"),
            )
            .with_range(near, 10000.0));
        }
        Ok(())
    }
}

/// One matched feature pair and its point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StereoMatch {
    pub left: [f64; 2],
    pub right: [f64; 2],
    pub hamming: u32,
    /// World frame when the calibration has the left camera's pose, else the left optical frame.
    pub point: [f64; 3],
    pub reprojection_px: f64,
}

/// How many features and candidate matches each step kept or removed.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct MatchCounts {
    pub left_features: usize,
    pub right_features: usize,
    /// Left features with at least one candidate on their epipolar band.
    pub with_candidates: usize,
    pub removed_by_distance: usize,
    pub removed_by_ratio: usize,
    pub removed_by_left_right: usize,
    pub matches: usize,
}

/// The matches, the rejected best candidates (left, right pixel) and the counts.
#[derive(Debug, Clone, Serialize)]
pub struct StereoCloud {
    pub matches: Vec<StereoMatch>,
    pub rejected: Vec<([f64; 2], [f64; 2])>,
    pub counts: MatchCounts,
    /// Whether `point`s are in the world frame.
    pub world_frame: bool,
}

impl StereoCloud {
    pub fn points(&self) -> Vec<Vector3<f64>> {
        self.matches.iter().map(|m| Vector3::from(m.point)).collect()
    }

    /// Each match's noise covariance (m², the frame of its point): `sigma_px` on each of its
    /// four pixel coordinates through `calibration`'s triangulation.
    pub fn covariances(
        &self,
        calibration: &super::calibration::StereoCalibration,
        sigma_px: f64,
    ) -> Vec<nalgebra::Matrix3<f64>> {
        self.matches
            .iter()
            .map(|m| {
                let (l, r) = (nalgebra::Point2::from(m.left), nalgebra::Point2::from(m.right));
                calibration.triangulation_covariance(&l, &r, sigma_px)
            })
            .collect()
    }
}

const PATCH: u32 = 16;

fn test_pairs(seed: u64) -> Vec<TestPair> {
    // BRIEF's Gaussian test pairs (σ = 6.6 in a 31×31 patch), from our own seeded stream.
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = rand_distr::Normal::new(15.0_f64 + 1.0, 6.6).expect("valid");
    let mut pairs = Vec::with_capacity(256);
    while pairs.len() < 256 {
        let v: [f64; 4] = std::array::from_fn(|_| rand_distr::Distribution::sample(&n, &mut rng));
        if v.iter().all(|&c| (0.0..31.0).contains(&c)) {
            let p = |a: f64, b: f64| imageproc::point::Point::new(a as u32, b as u32);
            pairs.push(TestPair { p0: p(v[0], v[1]), p1: p(v[2], v[3]) });
        }
    }
    pairs
}

/// FAST corners inside the (eroded) mask, strongest per cell. The detector runs on the mask's
/// bounding box grown by the patch, which gives the corners the whole image would.
fn features(gray: &GrayImage, mask: &GrayImage, p: &MatchParams) -> Vec<imageproc::point::Point<u32>> {
    let (w, h) = gray.dimensions();
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    for (x, y, v) in mask.enumerate_pixels() {
        if v[0] > 0 {
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
        }
    }
    if x0 > x1 {
        return vec![];
    }
    let grow = PATCH + 4;
    let (cx, cy) = (x0.saturating_sub(grow), y0.saturating_sub(grow));
    let (cw, ch) = ((x1 + grow + 1).min(w) - cx, (y1 + grow + 1).min(h) - cy);
    let sub = |img: &GrayImage| image::imageops::crop_imm(img, cx, cy, cw, ch).to_image();
    let inner = imageproc::morphology::erode(&sub(mask), Norm::LInf, 3);
    let mut corners: Vec<_> = imageproc::corners::corners_fast9(&sub(gray), p.fast_threshold)
        .into_iter()
        .filter(|c| inner.get_pixel(c.x, c.y)[0] > 0)
        .map(|mut c| {
            (c.x, c.y) = (c.x + cx, c.y + cy);
            c
        })
        .filter(|c| c.x > PATCH && c.y > PATCH && c.x + PATCH + 1 < w && c.y + PATCH + 1 < h)
        .collect();
    corners.sort_by(|a, b| b.score.total_cmp(&a.score).then((a.y, a.x).cmp(&(b.y, b.x))));
    let cell = p.nms_px.max(1);
    let mut taken = std::collections::HashSet::new();
    let mut out = Vec::new();
    for c in corners {
        if out.len() >= p.max_features {
            break;
        }
        if taken.insert((c.x / cell, c.y / cell)) {
            out.push(imageproc::point::Point::new(c.x, c.y));
        }
    }
    out
}

fn bilinear(g: &GrayImage, x: f64, y: f64) -> f64 {
    let (x0, y0) = (x.floor().max(0.0) as u32, y.floor().max(0.0) as u32);
    let (x1, y1) = ((x0 + 1).min(g.width() - 1), (y0 + 1).min(g.height() - 1));
    let (fx, fy) = (x - x0 as f64, y - y0 as f64);
    let v = |x, y| g.get_pixel(x, y)[0] as f64;
    (v(x0, y0) * (1.0 - fx) + v(x1, y0) * fx) * (1.0 - fy) + (v(x0, y1) * (1.0 - fx) + v(x1, y1) * fx) * fy
}

fn ncc(l: &GrayImage, pl: (f64, f64), r: &GrayImage, pr: (f64, f64)) -> f64 {
    let mut a = Vec::with_capacity(81);
    let mut b = Vec::with_capacity(81);
    for dy in -4..=4 {
        for dx in -4..=4 {
            a.push(bilinear(l, pl.0 + dx as f64, pl.1 + dy as f64));
            b.push(bilinear(r, pr.0 + dx as f64, pr.1 + dy as f64));
        }
    }
    let (ma, mb) = (a.iter().sum::<f64>() / 81.0, b.iter().sum::<f64>() / 81.0);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(&b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma).powi(2);
        sbb += (y - mb).powi(2);
    }
    sab / (saa * sbb).sqrt().max(1e-9)
}

/// Matches features between two images (with their masks) and triangulates them.
pub fn match_and_triangulate(
    left: &RgbImage,
    right: &RgbImage,
    left_mask: &GrayImage,
    right_mask: &GrayImage,
    calib: &StereoCalibration,
    p: &MatchParams,
) -> StereoCloud {
    let pairs = test_pairs(p.seed);
    let eye = |img: &RgbImage, mask: &GrayImage| {
        let g = image::imageops::grayscale(img);
        let k = features(&g, mask, p);
        let d = if k.is_empty() { vec![] } else { brief(&g, &k, 256, Some(&pairs)).map(|d| d.0).unwrap_or_default() };
        (g, d)
    };
    let ((gl, dl), (gr, dr)) = rayon::join(|| eye(left, left_mask), || eye(right, right_mask));
    let mut counts = MatchCounts { left_features: dl.len(), right_features: dr.len(), ..Default::default() };
    let px = |d: &BriefDescriptor| Point2::new(d.position().x as f64, d.position().y as f64);
    // The right features' undistorted normalised coordinates, and each left feature's epipolar
    // line in them (normalised so that the dot product is the distance).
    let nr: Vec<Vector2<f64>> = dr.iter().map(|d| calib.right.normalise(&px(d))).collect();
    let lines: Vec<Vector3<f64>> = dl
        .iter()
        .map(|d| {
            let line = calib.epipolar_line(&px(d));
            line / (line.x * line.x + line.y * line.y).sqrt().max(1e-12)
        })
        .collect();
    let band = p.epipolar_px / calib.right.fx.min(calib.right.fy);
    let on_band = |i: usize, j: usize| (lines[i].x * nr[j].x + lines[i].y * nr[j].y + lines[i].z).abs() <= band;
    let depth_ok = |a: &Point2<f64>, b: &Point2<f64>| {
        calib.triangulate(a, b).is_some_and(|(q, _)| q.z >= p.depth_range_m[0] && q.z <= p.depth_range_m[1])
    };
    // Candidates of each left feature, by Hamming distance.
    let candidates: Vec<Vec<(u32, usize)>> = (0..dl.len())
        .into_par_iter()
        .map(|i| {
            let pl = px(&dl[i]);
            let mut c: Vec<(u32, usize)> = (0..dr.len())
                .filter(|&j| on_band(i, j))
                .filter(|&j| depth_ok(&pl, &px(&dr[j])))
                .map(|j| (dl[i].hamming_distance(&dr[j]), j))
                .collect();
            c.sort();
            c
        })
        .collect();
    let mut matches = Vec::new();
    let mut rejected = Vec::new();
    for (i, c) in candidates.iter().enumerate() {
        let Some(&(best, j)) = c.first() else { continue };
        counts.with_candidates += 1;
        let pl = px(&dl[i]);
        let pr = px(&dr[j]);
        let reject = |rejected: &mut Vec<_>| rejected.push(([pl.x, pl.y], [pr.x, pr.y]));
        if best > p.max_hamming {
            counts.removed_by_distance += 1;
            reject(&mut rejected);
            continue;
        }
        if let (Some(ratio), Some(&(second, _))) = (p.ratio, c.get(1)) {
            if best as f64 >= ratio * second as f64 {
                counts.removed_by_ratio += 1;
                reject(&mut rejected);
                continue;
            }
        }
        if p.left_right_check {
            // The best left feature for right feature j among those whose band contains it.
            let back = (0..dl.len()).filter(|&k| on_band(k, j)).map(|k| (dl[k].hamming_distance(&dr[j]), k)).min();
            if back.map(|b| b.1) != Some(i) {
                counts.removed_by_left_right += 1;
                reject(&mut rejected);
                continue;
            }
        }
        let pr = if p.subpixel { refine(&gl, &gr, &pl, &pr, calib) } else { pr };
        let Some((q, err)) = calib.triangulate(&pl, &pr) else { continue };
        let point = calib.world_from_left.map_or(q, |w| (w * nalgebra::Point3::from(q)).coords);
        matches.push(StereoMatch {
            left: [pl.x, pl.y],
            right: [pr.x, pr.y],
            hamming: best,
            point: [point.x, point.y, point.z],
            reprojection_px: err,
        });
    }
    counts.matches = matches.len();
    StereoCloud { matches, rejected, counts, world_frame: calib.world_from_left.is_some() }
}

/// The right point moved along its epipolar line to the parabola peak of the patch correlation.
fn refine(
    gl: &GrayImage,
    gr: &GrayImage,
    pl: &Point2<f64>,
    pr: &Point2<f64>,
    calib: &StereoCalibration,
) -> Point2<f64> {
    let line = calib.epipolar_line(pl);
    // Direction of the line in the right image (pixels, near the point).
    let dir = Vector2::new(line.y * calib.right.fx, -line.x * calib.right.fy);
    let Some(dir) = dir.try_normalize(1e-12) else { return *pr };
    let inside =
        |q: &Point2<f64>| q.x >= 6.0 && q.y >= 6.0 && q.x + 6.0 < gr.width() as f64 && q.y + 6.0 < gr.height() as f64;
    let at = |s: f64| pr + dir * s;
    if !inside(&at(-1.0)) || !inside(&at(1.0)) {
        return *pr;
    }
    let c = |s: f64| ncc(gl, (pl.x, pl.y), gr, (at(s).x, at(s).y));
    let (a, b, d) = (c(-1.0), c(0.0), c(1.0));
    let denom = a - 2.0 * b + d;
    if denom >= -1e-9 {
        return *pr;
    }
    let s = (0.5 * (a - d) / denom).clamp(-1.0, 1.0);
    at(s)
}

/// Where the object inside the left rectangle can appear in the right image: the bounding box of
/// the rectangle's corners seen at both ends of the depth range, clamped to the image.
pub fn right_roi(calib: &StereoCalibration, roi: &Roi, depth_range_m: [f64; 2]) -> Roi {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for (u, v) in [(roi.x, roi.y), (roi.x + roi.w, roi.y), (roi.x, roi.y + roi.h), (roi.x + roi.w, roi.y + roi.h)] {
        let n = calib.left.normalise(&Point2::new(u as f64, v as f64));
        for z in depth_range_m {
            let q = calib.right_from_left * nalgebra::Point3::new(n.x * z, n.y * z, z);
            if let Some(p) = calib.right.project(&q.coords) {
                x0 = x0.min(p.x);
                y0 = y0.min(p.y);
                x1 = x1.max(p.x);
                y1 = y1.max(p.y);
            }
        }
    }
    let (w, h) = (calib.right.width as f64, calib.right.height as f64);
    let clamp = |v: f64, hi: f64| v.clamp(0.0, hi);
    let (x0, y0, x1, y1) = (clamp(x0, w - 1.0), clamp(y0, h - 1.0), clamp(x1, w), clamp(y1, h));
    Roi { x: x0 as u32, y: y0 as u32, w: ((x1 - x0).max(1.0)) as u32, h: ((y1 - y0).max(1.0)) as u32 }
}

/// How the object is found in the images.
#[derive(Debug, Clone)]
pub enum Masking {
    /// Segment from a rectangle of the left image (the right one follows from the calibration).
    Roi(Roi),
    /// Given masks (non-zero = object), left and right.
    Masks(GrayImage, GrayImage),
}

/// Why a stereo pair cannot be perceived.
#[derive(Debug, thiserror::Error)]
pub enum PerceptionError {
    #[error("the images differ in size: left {left:?}, right {right:?}")]
    SizeMismatch { left: (u32, u32), right: (u32, u32) },
    #[error("the {eye} image is {image:?} but its calibration is for {calibration:?}")]
    CalibrationSize { eye: &'static str, image: (u32, u32), calibration: (u32, u32) },
    #[error("the rectangle {roi:?} does not fit the {width}×{height} image (x + w ≤ width, y + h ≤ height)")]
    RoiOutside { roi: Roi, width: u32, height: u32 },
    #[error("the {eye} mask is {mask:?}, the images {image:?}")]
    MaskSize { eye: &'static str, mask: (u32, u32), image: (u32, u32) },
    #[error("the {eye} mask is empty: nothing was segmented as the object")]
    EmptyMask { eye: &'static str },
    #[error("no features on the object in the {eye} image: it has no texture (FAST threshold {threshold})")]
    NoFeatures { eye: &'static str, threshold: u8 },
}

/// Both masks, the matches and their points.
#[derive(Debug, Clone)]
pub struct Perceived {
    /// Wall time of the segmentation and of the features, matching and triangulation (ms).
    pub segment_ms: f64,
    pub match_ms: f64,
    pub left_mask: GrayImage,
    pub right_mask: GrayImage,
    pub right_roi: Option<Roi>,
    pub cloud: StereoCloud,
}

/// The whole chain on one stereo pair: checks, segmentation (or the given masks), features,
/// matching and triangulation.
pub fn perceive(
    left: &RgbImage,
    right: &RgbImage,
    calib: &StereoCalibration,
    masking: &Masking,
    segment_params: &SegmentParams,
    p: &MatchParams,
) -> Result<Perceived, PerceptionError> {
    let size = left.dimensions();
    if right.dimensions() != size {
        return Err(PerceptionError::SizeMismatch { left: size, right: right.dimensions() });
    }
    for (eye, c) in [("left", &calib.left), ("right", &calib.right)] {
        if (c.width, c.height) != size {
            return Err(PerceptionError::CalibrationSize { eye, image: size, calibration: (c.width, c.height) });
        }
    }
    let t0 = std::time::Instant::now();
    let (lm, rm, rroi) = match masking {
        Masking::Roi(roi) => {
            if !roi.fits(size.0, size.1) {
                return Err(PerceptionError::RoiOutside { roi: *roi, width: size.0, height: size.1 });
            }
            let rr = right_roi(calib, roi, p.depth_range_m);
            let lm = segment(left, roi, segment_params);
            let rm = segment_guided(right, &rr, segment_params, Some((left, &lm)));
            (lm, rm, Some(rr))
        }
        Masking::Masks(l, r) => {
            for (eye, m) in [("left", l), ("right", r)] {
                if m.dimensions() != size {
                    return Err(PerceptionError::MaskSize { eye, mask: m.dimensions(), image: size });
                }
            }
            (l.clone(), r.clone(), None)
        }
    };
    for (eye, m) in [("left", &lm), ("right", &rm)] {
        if m.pixels().all(|v| v[0] == 0) {
            return Err(PerceptionError::EmptyMask { eye });
        }
    }
    let segment_ms = t0.elapsed().as_secs_f64() * 1e3;
    let t1 = std::time::Instant::now();
    let cloud = match_and_triangulate(left, right, &lm, &rm, calib, p);
    let match_ms = t1.elapsed().as_secs_f64() * 1e3;
    if cloud.counts.left_features == 0 {
        return Err(PerceptionError::NoFeatures { eye: "left", threshold: p.fast_threshold });
    }
    if cloud.counts.right_features == 0 {
        return Err(PerceptionError::NoFeatures { eye: "right", threshold: p.fast_threshold });
    }
    Ok(Perceived { segment_ms, match_ms, left_mask: lm, right_mask: rm, right_roi: rroi, cloud })
}
