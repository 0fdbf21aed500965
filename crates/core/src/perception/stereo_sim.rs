//! Simulated stereo sensor (stands in for the paper's §5.1 feature matching).
//!
//! How it works: candidate feature points are drawn uniformly on the object's surface (model
//! frame), moved to the world by the true pose, and kept only if (1) they lie in the textured
//! region (`texture_min`/`texture_max`, a box in the model frame; features need texture), (2) they
//! face both cameras and are not hidden by the object itself (facing test for convex primitives,
//! plus a ray cast for meshes), (3) they are above the table top (a resting face is hidden), and
//! (4) they pass a *facing bias*: accepted with probability `cos^k θ`, θ the angle between the
//! normal and the direction to the rig, since surfaces seen head-on give more matched features than
//! grazing ones — this is why most points fall on the face that faces the cameras (paper §5.3.1).
//! Each kept point is projected into both cameras, each pixel coordinate is perturbed by Gaussian
//! noise of `pixel_noise_px`, points leaving an image are dropped, and the pair is triangulated
//! (midpoint of the rays). Depth error is then ≈ Z²/(f·b)·σ_px, far larger than the lateral
//! Z/f·σ_px. Optionally a fraction of the points is replaced by outliers drawn uniformly in a cube
//! of half side `outlier_spread_m` about the object's centre.

use super::segment::SegmentParams;
use super::stereo::MatchParams;
use super::StereoRig;
use crate::geometry::ObjectModel;
use crate::math::Pose;
use crate::params::{count_in_range, in_range, in_range_open_low, ParamError};
use nalgebra::{Point2, Vector3};
use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

/// Parameters of the simulated stereo sensor (`[sensor]` in a scene).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorParams {
    /// Number of matched points to produce (the paper had 8–20; a depth camera 10,000).
    pub points: usize,
    /// Standard deviation of the pixel noise on each image coordinate (pixels): the simulated
    /// sensor's noise, and for a stereo pair of images (`source = "images"`) the matches' assumed
    /// noise; either way each point's covariance is this noise through the triangulation.
    pub pixel_noise_px: f64,
    /// Exponent k of the facing bias cos^k θ (0 = no bias).
    pub facing_exponent: f64,
    /// Fraction of the points replaced by outliers, in [0, 0.5].
    pub outlier_fraction: f64,
    /// Half side of the cube (m) about the object centre where outliers are drawn.
    pub outlier_spread_m: f64,
    /// Lower corner of the textured region (model frame, m); none = the whole object.
    pub texture_min: Option<[f64; 3]>,
    /// Upper corner of the textured region (model frame, m).
    pub texture_max: Option<[f64; 3]>,
    /// Read the cloud from this file (world frame, metres) instead of simulating it; relative to
    /// the scene file.
    pub cloud: Option<String>,
    /// The unit of `cloud`'s coordinates, in metres (e.g. 0.001 for a cloud in millimetres), as
    /// `estimate --cloud-scale`; 1: metres. Used only with `cloud`.
    pub cloud_scale: f64,
    /// Where the cloud comes from: `simulated` (the model of a stereo sensor above) or `images`
    /// (features matched in a stereo pair, paper §5.1: the recorded pair `left`/`right`, or
    /// without them the scene's rendered captures). The simulated sensor's fields are unused with
    /// `images`.
    pub source: SensorSource,
    /// `images`: the recorded left image (PNG, JPEG, …), relative to the scene file.
    pub left: Option<String>,
    /// `images`: the recorded right image.
    pub right: Option<String>,
    /// `images`: calibration of the recorded pair — our TOML or OpenCV's stereo YAML, or the left
    /// ROS camera_info YAML with `calibration_right`. None: the scene's `[cameras]`. A
    /// calibration without the left camera's world pose takes it from `[cameras]`.
    pub calibration: Option<String>,
    /// `images`: the right ROS camera_info YAML.
    pub calibration_right: Option<String>,
    /// `images`: the object's rectangle in the left image, [x, y, w, h] pixels. None with rendered
    /// captures: the bounding box of the object's projection grown by 10 % (and 4 px) on each side.
    pub roi: Option<[u32; 4]>,
    /// `images`: the left image's object mask (white = object) instead of the rectangle.
    pub left_mask: Option<String>,
    /// `images`: the right image's object mask (with `left_mask`).
    pub right_mask: Option<String>,
    /// `images`: the segmentation's colour models.
    pub segmentation: SegmentParams,
    /// `images`: features and matching along the epipolar lines.
    pub matching: MatchParams,
}

/// Where a scene's cloud comes from (`[sensor] source`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorSource {
    /// The simulated stereo sensor.
    #[default]
    Simulated,
    /// Features matched in a stereo pair of images.
    Images,
}

impl Default for SensorParams {
    fn default() -> Self {
        Self {
            points: 20,
            pixel_noise_px: 0.5,
            facing_exponent: 2.0,
            outlier_fraction: 0.0,
            outlier_spread_m: 0.05,
            texture_min: None,
            texture_max: None,
            cloud: None,
            cloud_scale: 1.0,
            source: SensorSource::Simulated,
            left: None,
            right: None,
            calibration: None,
            calibration_right: None,
            roi: None,
            left_mask: None,
            right_mask: None,
            segmentation: SegmentParams::default(),
            matching: MatchParams::default(),
        }
    }
}

impl SensorParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        count_in_range("sensor.points", self.points, 1, 1_000_000)?;
        in_range("sensor.pixel_noise_px", self.pixel_noise_px, 0.0, 20.0)?;
        in_range("sensor.facing_exponent", self.facing_exponent, 0.0, 50.0)?;
        in_range("sensor.outlier_fraction", self.outlier_fraction, 0.0, 0.5)?;
        in_range_open_low("sensor.outlier_spread_m", self.outlier_spread_m, 0.0, 2.0)?;
        in_range_open_low("sensor.cloud_scale", self.cloud_scale, 0.0, 1e6)?;
        match (self.texture_min, self.texture_max) {
            (None, None) => {}
            (Some(lo), Some(hi)) => {
                crate::params::finite_vec("sensor.texture_min", &lo)?;
                crate::params::finite_vec("sensor.texture_max", &hi)?;
                if (0..3).any(|k| lo[k] > hi[k]) {
                    return Err(ParamError::new(
                        "sensor.texture_max",
                        format!("{hi:?}"),
                        format!("≥ texture_min {lo:?} component-wise"),
                    ));
                }
            }
            _ => {
                return Err(ParamError::new(
                    "sensor.texture_min",
                    "only one corner",
                    "given together with sensor.texture_max",
                ))
            }
        }
        let images = self.source == SensorSource::Images;
        let given = |name: &str, v: &Option<String>| -> Result<(), ParamError> {
            if v.is_some() && !images {
                return Err(ParamError::new(format!("sensor.{name}"), "given", "only with sensor.source = \"images\""));
            }
            Ok(())
        };
        for (name, v) in [
            ("left", &self.left),
            ("right", &self.right),
            ("calibration", &self.calibration),
            ("calibration_right", &self.calibration_right),
            ("left_mask", &self.left_mask),
            ("right_mask", &self.right_mask),
        ] {
            given(name, v)?;
        }
        if images {
            if self.cloud.is_some() {
                return Err(ParamError::new("sensor.cloud", "given", "absent with sensor.source = \"images\""));
            }
            if self.left.is_some() != self.right.is_some() {
                return Err(ParamError::new("sensor.right", "only one image", "given together with sensor.left"));
            }
            if self.left_mask.is_some() != self.right_mask.is_some() {
                return Err(ParamError::new(
                    "sensor.right_mask",
                    "only one mask",
                    "given together with sensor.left_mask",
                ));
            }
            if self.calibration_right.is_some() && self.calibration.is_none() {
                return Err(ParamError::new(
                    "sensor.calibration",
                    "absent",
                    "the left camera_info YAML, given with sensor.calibration_right",
                ));
            }
            if self.left_mask.is_some() && self.roi.is_some() {
                return Err(ParamError::new("sensor.roi", "given with masks", "either sensor.roi or the masks"));
            }
            if self.left.is_some() && self.left_mask.is_none() && self.roi.is_none() {
                return Err(ParamError::new(
                    "sensor.roi",
                    "absent",
                    "the object's rectangle [x, y, w, h] in the left image (or sensor.left_mask/right_mask) for a recorded pair",
                ));
            }
        }
        if let Some(r) = self.roi {
            if r[2] == 0 || r[3] == 0 || r[0].saturating_add(r[2]) > 16384 || r[1].saturating_add(r[3]) > 16384 {
                return Err(ParamError::new(
                    "sensor.roi",
                    format!("{r:?}"),
                    "[x, y, w, h] with w, h ≥ 1 inside the image",
                ));
            }
        }
        self.segmentation.validate()?;
        self.matching.validate()
    }
}

/// A simulated cloud with its ground truth.
#[derive(Debug, Clone, Serialize)]
pub struct SimulatedCloud {
    /// Measured (triangulated) points, world frame.
    pub points: Vec<Vector3<f64>>,
    /// The noise-free surface point behind each measurement (the outlier itself for outliers).
    pub true_points: Vec<Vector3<f64>>,
    /// Whether each point is an outlier.
    pub outlier: Vec<bool>,
    /// Left/right pixel coordinates of each measurement (after noise).
    pub pixels: Vec<([f64; 2], [f64; 2])>,
}

impl SimulatedCloud {
    /// Each point's noise covariance (world frame, m²): `sigma_px` on each of its four pixel
    /// coordinates through `rig`'s triangulation. A false match takes the covariance at its
    /// pixels, as a real one would; one that projects outside an image, the inliers' mean.
    pub fn covariances(&self, rig: &StereoRig, sigma_px: f64) -> Vec<nalgebra::Matrix3<f64>> {
        let mut cov: Vec<Option<nalgebra::Matrix3<f64>>> = self
            .pixels
            .iter()
            .map(|(l, r)| {
                let ok = l.iter().chain(r).all(|c| c.is_finite());
                ok.then(|| rig.triangulation_covariance(&Point2::from(*l), &Point2::from(*r), sigma_px))
            })
            .collect();
        let known: Vec<_> = cov.iter().flatten().copied().collect();
        let mean = known.iter().sum::<nalgebra::Matrix3<f64>>() / known.len().max(1) as f64;
        cov.iter_mut().map(|c| c.take().unwrap_or(mean)).collect()
    }
}

/// Why a cloud could not be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SensorError {
    #[error("the object shows too little textured, visible surface to the cameras: {found} of {wanted} points after {tries} draws (check the camera pose, `sensor.texture_min/max` and the table height)")]
    NotVisible { found: usize, wanted: usize, tries: usize },
}

/// Simulates a stereo point cloud of `model` at `true_pose` seen by `rig` above a table whose top
/// is at height `table_top` (z, world).
pub fn simulate_stereo_cloud<R: Rng + ?Sized>(
    model: &ObjectModel,
    true_pose: &Pose,
    rig: &StereoRig,
    table_top: Option<f64>,
    params: &SensorParams,
    rng: &mut R,
) -> Result<SimulatedCloud, SensorError> {
    let n_out = (params.points as f64 * params.outlier_fraction).round() as usize;
    let n_in = params.points - n_out;
    let noise = Normal::new(0.0, params.pixel_noise_px.max(1e-300)).expect("validated");
    let cams = [rig.left, rig.right];
    let centre = rig.viewpoint();
    let mut out = SimulatedCloud { points: vec![], true_points: vec![], outlier: vec![], pixels: vec![] };
    let max_tries = 2000 * params.points + 100_000;
    let mut tries = 0;
    let in_texture = |p: &Vector3<f64>| match (params.texture_min, params.texture_max) {
        (Some(lo), Some(hi)) => (0..3).all(|k| p[k] >= lo[k] - 1e-12 && p[k] <= hi[k] + 1e-12),
        _ => true,
    };
    while out.points.len() < n_in {
        tries += 1;
        if tries > max_tries {
            return Err(SensorError::NotVisible { found: out.points.len(), wanted: params.points, tries: max_tries });
        }
        let sp = model.shape.sample_surface(rng);
        if !in_texture(&sp.point) {
            continue;
        }
        let p = true_pose * nalgebra::Point3::from(sp.point);
        let p = p.coords;
        let n = true_pose.rotation * sp.normal;
        if table_top.is_some_and(|z| p.z <= z + 1e-4) {
            continue;
        }
        let faces_all = cams.iter().all(|c| n.dot(&(c.centre() - p)) > 0.0);
        if !faces_all {
            continue;
        }
        if !model.shape.is_convex() {
            let hidden = cams.iter().any(|c| {
                let o = true_pose.inverse_transform_point(&nalgebra::Point3::from(c.centre())).coords;
                let d = sp.point - o;
                let len = d.norm();
                model.shape.ray_cast(&o, &(d / len), len * (1.0 - 1e-6) - 1e-7).is_some()
            });
            if hidden {
                continue;
            }
        }
        let cos = n.dot(&(centre - p).normalize()).max(0.0);
        if params.facing_exponent > 0.0 && rng.random::<f64>() > cos.powf(params.facing_exponent) {
            continue;
        }
        let (Some(pl), Some(pr)) = (cams[0].project(&p), cams[1].project(&p)) else { continue };
        let mut jitter = |x: &Point2<f64>| {
            if params.pixel_noise_px > 0.0 {
                Point2::new(x.x + noise.sample(rng), x.y + noise.sample(rng))
            } else {
                *x
            }
        };
        let (ql, qr) = (jitter(&pl), jitter(&pr));
        let Some(m) = rig.triangulate(&ql, &qr) else { continue };
        out.points.push(m);
        out.true_points.push(p);
        out.outlier.push(false);
        out.pixels.push(([ql.x, ql.y], [qr.x, qr.y]));
    }
    let c = true_pose.translation.vector;
    for _ in 0..n_out {
        let s = params.outlier_spread_m;
        let o = c + Vector3::new(rng.random_range(-s..=s), rng.random_range(-s..=s), rng.random_range(-s..=s));
        let px = |cam: &super::Camera| cam.project(&o).map(|p| [p.x, p.y]).unwrap_or([f64::NAN; 2]);
        out.points.push(o);
        out.true_points.push(o);
        out.outlier.push(true);
        out.pixels.push((px(&cams[0]), px(&cams[1])));
    }
    Ok(out)
}
