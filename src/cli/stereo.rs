//! `posegrasp stereo …`: a cloud from a stereo pair, with its figure and JSON.

use anyhow::{bail, Context, Result};
use posegrasp::geometry::cloud_io;
use posegrasp::pipeline;
use posegrasp::scene::Scene;
use std::path::{Path, PathBuf};

/// Perceive a stereo pair (paper §5.1): segment the object, match features along epipolar
/// lines, triangulate; writes the cloud (PLY, XYZ by extension) for `posegrasp estimate`.
#[derive(clap::Args)]
pub(crate) struct StereoArgs {
    #[arg(long)]
    pub(crate) left: PathBuf,
    #[arg(long)]
    pub(crate) right: PathBuf,
    /// Calibration: our TOML, OpenCV's stereo YAML, the left ROS camera_info YAML (with
    /// --calibration-right), or a scene file (its [cameras]).
    #[arg(long)]
    pub(crate) calibration: PathBuf,
    /// The right camera's ROS camera_info YAML (then --calibration is the left one's).
    #[arg(long)]
    pub(crate) calibration_right: Option<PathBuf>,
    /// The object's rectangle in the left image, x,y,w,h (pixels).
    #[arg(long, conflicts_with = "mask")]
    pub(crate) roi: Option<String>,
    /// Object masks instead of a rectangle: the left mask PNG (non-zero = object); the right
    /// one with --mask-right.
    #[arg(long, requires = "mask_right")]
    pub(crate) mask: Option<PathBuf>,
    #[arg(long)]
    pub(crate) mask_right: Option<PathBuf>,
    #[arg(long)]
    pub(crate) out: PathBuf,
    /// Both images with the mask outlines, the matches as lines and the rejected candidates in grey.
    #[arg(long)]
    pub(crate) figure: Option<PathBuf>,
    /// Counts and matches as JSON.
    #[arg(long)]
    pub(crate) json: Option<PathBuf>,
    /// Standard deviation of the matched features' pixel coordinates (pixels): a `.ply` --out
    /// gets each point's noise covariance through the triangulation (vertex properties
    /// cov_xx … cov_zz, m²), which `estimate` uses.
    #[arg(long, default_value_t = 0.5)]
    pub(crate) pixel_noise: f64,
}

/// `posegrasp stereo …`.
pub(crate) fn run(a: StereoArgs) -> Result<()> {
    use posegrasp::perception::calibration::StereoCalibration;
    use posegrasp::perception::segment::{Roi, SegmentParams};
    use posegrasp::perception::stereo::{perceive, Masking, MatchParams};
    let t0 = std::time::Instant::now();
    if !(a.pixel_noise.is_finite() && a.pixel_noise > 0.0 && a.pixel_noise <= 20.0) {
        bail!("--pixel-noise {}: a number of pixels in (0, 20]", a.pixel_noise);
    }
    let read = |p: &Path| -> Result<image::RgbImage> {
        Ok(image::open(p).map_err(|e| anyhow::anyhow!("{}: not a readable image: {e}", p.display()))?.to_rgb8())
    };
    let (left, right) = (read(&a.left)?, read(&a.right)?);
    let is_scene = std::fs::read_to_string(&a.calibration)
        .map(|t| t.lines().any(|l| l.trim_start().starts_with("[object]")))
        .unwrap_or(false);
    let calib = match &a.calibration_right {
        Some(r) => StereoCalibration::load_ros(&a.calibration, r)?,
        // A scene file: its [cameras].
        None if is_scene => StereoCalibration::from_rig(&Scene::load(&a.calibration)?.rig),
        None => StereoCalibration::load(&a.calibration, Some(left.dimensions()))?,
    };
    let masking = match (&a.roi, &a.mask, &a.mask_right) {
        (Some(r), None, None) => Masking::Roi(Roi::parse(r).map_err(|e| anyhow::anyhow!("--roi {e}"))?),
        (None, Some(l), Some(r)) => {
            let m = |p: &Path| -> Result<image::GrayImage> {
                Ok(image::open(p)
                    .map_err(|e| anyhow::anyhow!("{}: not a readable mask image: {e}", p.display()))?
                    .to_luma8())
            };
            Masking::Masks(m(l)?, m(r)?)
        }
        _ => bail!("give the object's rectangle (--roi x,y,w,h) or both masks (--mask, --mask-right)"),
    };
    let p = perceive(&left, &right, &calib, &masking, &SegmentParams::default(), &MatchParams::default())
        .map_err(|e| anyhow::anyhow!("{} / {}: {e}", a.left.display(), a.right.display()))?;
    let pts = p.cloud.points();
    if pts.is_empty() {
        bail!(
            "{} / {}: no feature matched between the images ({:?})",
            a.left.display(),
            a.right.display(),
            p.cloud.counts
        );
    }
    let ext = a.out.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if ext == "ply" {
        // Each point's noise: the pixel noise through the triangulation.
        let cov = p.cloud.covariances(&calib, a.pixel_noise);
        cloud_io::write_ply_with_covariance(&a.out, &pts, &cov)?;
    } else {
        cloud_io::write_xyz(&a.out, &pts)?;
    }
    let c = &p.cloud.counts;
    eprintln!(
        "{} left / {} right features, {} with candidates on their epipolar band; removed: {} by descriptor distance, {} by the ratio test, {} by the left-right check; {} matches ({} frame); segmentation {:.0} ms, matching {:.0} ms, in all {:.0} ms → {}",
        c.left_features,
        c.right_features,
        c.with_candidates,
        c.removed_by_distance,
        c.removed_by_ratio,
        c.removed_by_left_right,
        c.matches,
        if p.cloud.world_frame { "world" } else { "left camera" },
        p.segment_ms,
        p.match_ms,
        t0.elapsed().as_secs_f64() * 1e3,
        a.out.display()
    );
    if let Some(f) = &a.figure {
        stereo_figure(&left, &right, &p)
            .save(f)
            .with_context(|| format!("{}: cannot write the figure", f.display()))?;
    }
    if let Some(j) = &a.json {
        pipeline::write_json(
            j,
            &serde_json::json!({
                "counts": c, "matches": p.cloud.matches, "world_frame": p.cloud.world_frame,
                "segment_ms": p.segment_ms, "match_ms": p.match_ms, "right_roi": p.right_roi,
            }),
        )?;
    }
    Ok(())
}

/// Both images side by side, the masks' outlines (green), the matches (yellow lines between
/// their points) and the rejected best candidates (grey).
fn stereo_figure(
    left: &image::RgbImage,
    right: &image::RgbImage,
    p: &posegrasp::perception::stereo::Perceived,
) -> image::RgbImage {
    use imageproc::drawing::{draw_hollow_circle_mut, draw_line_segment_mut};
    let (w, h) = left.dimensions();
    let outlined = |img: &image::RgbImage, mask: &image::GrayImage| {
        let mut rgba = image::DynamicImage::ImageRgb8(img.clone()).to_rgba8();
        posegrasp::render::views::paint_mask_outline(&mut rgba, mask, [40, 220, 60]);
        image::DynamicImage::ImageRgba8(rgba).to_rgb8()
    };
    let mut img = image::RgbImage::new(2 * w, h);
    image::imageops::replace(&mut img, &outlined(left, &p.left_mask), 0, 0);
    image::imageops::replace(&mut img, &outlined(right, &p.right_mask), w as i64, 0);
    let grey = image::Rgb([150, 150, 150]);
    for (l, r) in &p.cloud.rejected {
        draw_line_segment_mut(&mut img, (l[0] as f32, l[1] as f32), ((r[0] + w as f64) as f32, r[1] as f32), grey);
    }
    let yellow = image::Rgb([255, 220, 0]);
    for m in &p.cloud.matches {
        let (a, b) = ((m.left[0] as f32, m.left[1] as f32), ((m.right[0] + w as f64) as f32, m.right[1] as f32));
        draw_line_segment_mut(&mut img, a, b, yellow);
        draw_hollow_circle_mut(&mut img, (a.0 as i32, a.1 as i32), 3, yellow);
        draw_hollow_circle_mut(&mut img, (b.0 as i32, b.1 as i32), 3, yellow);
    }
    img
}
