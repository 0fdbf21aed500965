//! The cloud stage from images (`[sensor] source = "images"`, paper §5.1).
//!
//! How it works: the stereo pair is either read from the files `sensor.left` / `sensor.right`
//! (a recorded pair) or, without them, rendered from the scene — the left and right captures of
//! the textured object on the table, drawn by a [`CaptureSource`] that the front end provides
//! (the core has no GPU; `posegrasp run`, `render`, the workbench and the tests pass the
//! renderer's). The calibration is `sensor.calibration` (our TOML, OpenCV's stereo YAML, or a ROS
//! camera_info pair with `sensor.calibration_right`) or the scene's `[cameras]`; a calibration
//! without the left camera's world pose takes it from `[cameras]`, so the cloud is always in the
//! world frame the rest of the pipeline works in. The object is segmented from the rectangle
//! `sensor.roi` (for rendered captures by default the bounding box of the object's projection at
//! its true pose, grown by 10 % and 4 px on each side — what a user drawing the rectangle would
//! give) or taken from `sensor.left_mask` / `sensor.right_mask`; features are matched along the
//! epipolar lines and triangulated ([`crate::perception::stereo::perceive`]).

use super::PipelineError;
use crate::perception::calibration::StereoCalibration;
use crate::perception::segment::Roi;
use crate::perception::stereo::{perceive, Masking, MatchCounts, Perceived};
use crate::scene::Scene;
use image::RgbImage;
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Renders a scene's stereo captures (implemented by the GPU edge).
pub trait CaptureSource: Send + Sync {
    /// The left and right captures of `scene` at its true pose, RGB, the cameras' size.
    fn capture(&self, scene: &Scene) -> Result<(RgbImage, RgbImage), String>;
}

/// A shared [`CaptureSource`].
#[derive(Clone)]
pub struct Captures(pub Arc<dyn CaptureSource>);

impl std::fmt::Debug for Captures {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Captures")
    }
}

/// Why a cloud could not be perceived from images.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    #[error("sensor.source = \"images\" without sensor.left/right needs the scene's captures rendered, and this front end has no renderer: give a recorded pair, or use `posegrasp run`, `render` or `gui`")]
    NoRenderer,
    #[error("rendering the captures: {0}")]
    Render(String),
    #[error("{path}: not a readable image (sensor.{field}): {message}")]
    Image { path: PathBuf, field: &'static str, message: String },
    #[error(transparent)]
    Calibration(#[from] crate::perception::calibration::CalibrationError),
    #[error("{images}")]
    Perception { images: String, source: crate::perception::stereo::PerceptionError },
    #[error("{images}: no feature matched between the images ({counts:?}); check sensor.roi, the texture and sensor.matching")]
    NoMatches { images: String, counts: MatchCounts },
    #[error("the object does not project into the left camera at its true pose: give sensor.roi")]
    NotInView,
}

/// The images, the calibration and what the perception made of them.
#[derive(Debug, Clone)]
pub struct ImageCloud {
    pub left: RgbImage,
    pub right: RgbImage,
    pub calibration: StereoCalibration,
    /// The left rectangle the segmentation started from (none with given masks).
    pub roi: Option<Roi>,
    pub perceived: Perceived,
    /// `"rendered"` or the two files.
    pub source: String,
}

/// The image perception as reported (`sensor.perception` in report.json).
#[derive(Debug, Clone, Serialize)]
pub struct PerceptionReport {
    pub images: String,
    pub roi: Option<Roi>,
    pub right_roi: Option<Roi>,
    pub counts: MatchCounts,
    pub median_reprojection_px: f64,
    pub segment_ms: f64,
    pub match_ms: f64,
    /// Rendered captures: matched points farther than 1 cm from the true surface.
    pub false_matches: Option<usize>,
}

impl ImageCloud {
    /// The pinhole cameras of the pair (the calibration's intrinsics without distortion, placed
    /// in the world), for drawing over the images.
    pub fn cameras(&self) -> (crate::perception::Camera, crate::perception::Camera) {
        let c = &self.calibration;
        let wl = c.world_from_left.unwrap_or_else(crate::math::Pose::identity);
        (
            crate::perception::Camera { intrinsics: c.left.intrinsics(), pose: wl },
            crate::perception::Camera { intrinsics: c.right.intrinsics(), pose: wl * c.right_from_left.inverse() },
        )
    }

    /// Each perceived point's noise covariance (world frame, m²) for `sigma_px` of matching noise.
    pub fn covariances(&self, sigma_px: f64) -> Vec<nalgebra::Matrix3<f64>> {
        self.perceived.cloud.covariances(&self.calibration, sigma_px)
    }

    /// Whether the images were rendered from the scene (so that its true pose is their truth).
    pub fn rendered(&self) -> bool {
        self.source == "rendered"
    }

    /// The report; `false_matches` as counted against the truth (rendered captures only).
    pub fn report(&self, false_matches: Option<usize>) -> PerceptionReport {
        let mut rep: Vec<f64> = self.perceived.cloud.matches.iter().map(|m| m.reprojection_px).collect();
        rep.sort_by(f64::total_cmp);
        PerceptionReport {
            images: self.source.clone(),
            roi: self.roi,
            right_roi: self.perceived.right_roi,
            counts: self.perceived.cloud.counts.clone(),
            median_reprojection_px: rep.get(rep.len() / 2).copied().unwrap_or(f64::NAN),
            segment_ms: self.perceived.segment_ms,
            match_ms: self.perceived.match_ms,
            false_matches,
        }
    }
}

/// Reads the image of `sensor.{field}`.
fn read_image(path: &Path, field: &'static str) -> Result<image::DynamicImage, ImageError> {
    image::open(path).map_err(|e| ImageError::Image { path: path.into(), field, message: e.to_string() })
}

/// Whether running `scene` needs its captures rendered: `source = "images"` without a recorded
/// pair.
pub fn needs_captures(scene: &Scene) -> bool {
    let s = &scene.file.sensor;
    s.source == crate::perception::stereo_sim::SensorSource::Images && (s.left.is_none() || s.right.is_none())
}

/// The bounding box of the object's projection into the left camera at its true pose, grown by
/// 10 % and 4 px on each side and clipped to the image.
pub fn projected_roi(scene: &Scene) -> Option<Roi> {
    let cam = &scene.rig.left;
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for _ in 0..4000 {
        let s = scene.model.shape.sample_surface(&mut rng);
        let p = (scene.true_pose * Point3::from(s.point)).coords;
        if let Some(px) = cam.project(&p) {
            (x0, y0, x1, y1) = (x0.min(px.x), y0.min(px.y), x1.max(px.x), y1.max(px.y));
        }
    }
    let (w, h) = (cam.intrinsics.width as f64, cam.intrinsics.height as f64);
    if x0 > x1 || x1 < 0.0 || y1 < 0.0 || x0 >= w || y0 >= h {
        return None;
    }
    let (mx, my) = (0.1 * (x1 - x0) + 4.0, 0.1 * (y1 - y0) + 4.0);
    let (ax, ay) = ((x0 - mx).max(0.0).floor(), (y0 - my).max(0.0).floor());
    let (bx, by) = ((x1 + mx).min(w - 1.0).ceil(), (y1 + my).min(h - 1.0).ceil());
    Some(Roi { x: ax as u32, y: ay as u32, w: (bx - ax) as u32 + 1, h: (by - ay) as u32 + 1 })
        .filter(|r| r.fits(w as u32, h as u32))
}

/// Perceives the scene's stereo pair (see the module docs).
pub fn perceive_scene(scene: &Scene, captures: Option<&Captures>) -> Result<ImageCloud, PipelineError> {
    perceive_scene_inner(scene, captures).map_err(PipelineError::Images)
}

fn perceive_scene_inner(scene: &Scene, captures: Option<&Captures>) -> Result<ImageCloud, ImageError> {
    let s = &scene.file.sensor;
    let resolve = |p: &String| scene.dir.join(p);
    let (left, right, source) = match (&s.left, &s.right) {
        (Some(l), Some(r)) => {
            let (lp, rp) = (resolve(l), resolve(r));
            let pair = (read_image(&lp, "left")?.to_rgb8(), read_image(&rp, "right")?.to_rgb8());
            (pair.0, pair.1, format!("{} / {}", lp.display(), rp.display()))
        }
        _ => {
            let c = captures.ok_or(ImageError::NoRenderer)?;
            let (l, r) = c.0.capture(scene).map_err(ImageError::Render)?;
            (l, r, "rendered".to_string())
        }
    };
    let mut calibration = match (&s.calibration, &s.calibration_right) {
        (Some(l), Some(r)) => StereoCalibration::load_ros(&resolve(l), &resolve(r))?,
        (Some(c), None) => StereoCalibration::load(&resolve(c), Some(left.dimensions()))?,
        _ => StereoCalibration::from_rig(&scene.rig),
    };
    if calibration.world_from_left.is_none() {
        calibration.world_from_left = Some(scene.rig.left.pose);
    }
    let (masking, roi) = match (&s.left_mask, &s.right_mask) {
        (Some(l), Some(r)) => {
            let (l, r) = (read_image(&resolve(l), "left_mask")?, read_image(&resolve(r), "right_mask")?);
            (Masking::Masks(l.to_luma8(), r.to_luma8()), None)
        }
        _ => {
            let roi = match s.roi {
                Some([x, y, w, h]) => Roi { x, y, w, h },
                None => projected_roi(scene).ok_or(ImageError::NotInView)?,
            };
            (Masking::Roi(roi), Some(roi))
        }
    };
    let perceived = perceive(&left, &right, &calibration, &masking, &s.segmentation, &s.matching)
        .map_err(|e| ImageError::Perception { images: source.clone(), source: e })?;
    if perceived.cloud.matches.is_empty() {
        return Err(ImageError::NoMatches { images: source, counts: perceived.cloud.counts.clone() });
    }
    Ok(ImageCloud { left, right, calibration, roi, perceived, source })
}

/// Each point's distance to the object's surface at its true pose.
pub fn surface_distances(scene: &Scene, points: &[Vector3<f64>]) -> Vec<f64> {
    points
        .iter()
        .map(|p| {
            let local = scene.true_pose.inverse_transform_point(&Point3::from(*p)).coords;
            scene.model.signed_distance_value(&local).abs()
        })
        .collect()
}
