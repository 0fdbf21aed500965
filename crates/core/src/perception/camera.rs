//! Pinhole cameras (OpenCV convention: x right, y down, z forward), a rectified stereo rig, and
//! midpoint triangulation of two viewing rays.

use crate::math::Pose;
use nalgebra::{Matrix3, Point2, Rotation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Intrinsic parameters of a pinhole camera without distortion (images are undistorted).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Intrinsics {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Focal length along x, in pixels.
    pub fx: f64,
    /// Focal length along y, in pixels.
    pub fy: f64,
    /// Principal point x, in pixels.
    pub cx: f64,
    /// Principal point y, in pixels.
    pub cy: f64,
}

/// A camera: intrinsics and its pose (camera frame → world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub intrinsics: Intrinsics,
    pub pose: Pose,
}

impl Camera {
    /// Optical centre in the world frame.
    pub fn centre(&self) -> Vector3<f64> {
        self.pose.translation.vector
    }

    /// Pixel coordinates of a world point; `None` behind the camera or outside the image.
    pub fn project(&self, p: &Vector3<f64>) -> Option<Point2<f64>> {
        let c = self.pose.inverse_transform_vector(&(p - self.centre()));
        if c.z <= 1e-6 {
            return None;
        }
        let k = &self.intrinsics;
        let u = k.fx * c.x / c.z + k.cx;
        let v = k.fy * c.y / c.z + k.cy;
        (u >= 0.0 && v >= 0.0 && u < k.width as f64 && v < k.height as f64).then_some(Point2::new(u, v))
    }

    /// Unit direction (world frame) of the viewing ray through a pixel.
    pub fn ray(&self, px: &Point2<f64>) -> Vector3<f64> {
        let k = &self.intrinsics;
        let d = Vector3::new((px.x - k.cx) / k.fx, (px.y - k.cy) / k.fy, 1.0);
        self.pose.transform_vector(&d).normalize()
    }
}

/// Two cameras with parallel optical axes, separated by `baseline` along their x axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StereoRig {
    pub left: Camera,
    pub right: Camera,
}

impl StereoRig {
    /// A rig centred at `centre`, looking at `target`, with `up` the world direction that appears
    /// up in the images. Fails when the view direction is degenerate or parallel to `up`.
    pub fn looking_at(
        intrinsics: Intrinsics,
        centre: Vector3<f64>,
        target: Vector3<f64>,
        up: Vector3<f64>,
        baseline: f64,
    ) -> Option<Self> {
        let z = (target - centre).try_normalize(1e-9)?;
        let x = z.cross(&up).try_normalize(1e-9)?;
        let y = z.cross(&x);
        let rot =
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z])));
        let cam = |offset: f64| Camera { intrinsics, pose: crate::math::pose(centre + x * offset, rot) };
        Some(Self { left: cam(-baseline / 2.0), right: cam(baseline / 2.0) })
    }

    /// Midpoint between the optical centres: the viewpoint of the visibility constraint.
    pub fn viewpoint(&self) -> Vector3<f64> {
        (self.left.centre() + self.right.centre()) / 2.0
    }

    /// Distance between the optical centres.
    pub fn baseline(&self) -> f64 {
        (self.right.centre() - self.left.centre()).norm()
    }

    /// Triangulates a left/right pixel pair: the midpoint of the shortest segment between the two
    /// viewing rays. `None` for (near-)parallel rays or a point behind the rig.
    pub fn triangulate(&self, pl: &Point2<f64>, pr: &Point2<f64>) -> Option<Vector3<f64>> {
        ray_midpoint(&self.left.centre(), &self.left.ray(pl), &self.right.centre(), &self.right.ray(pr))
    }

    /// The covariance (world frame, m²) of the point triangulated from the pixel pair (`pl`,
    /// `pr`) when each of the four pixel coordinates carries independent noise of `sigma_px`:
    /// J·Jᵀ·σ² with J the triangulation's Jacobian by central differences (0.01 px). Long along
    /// the viewing ray: the depth's σ ≈ z²·√2·σ/(f·b), the lateral one ≈ z·σ/(√2·f).
    pub fn triangulation_covariance(&self, pl: &Point2<f64>, pr: &Point2<f64>, sigma_px: f64) -> Matrix3<f64> {
        pixel_noise_covariance(pl, pr, sigma_px, |a, b| self.triangulate(a, b))
    }
}

/// J·Jᵀ·σ² for the point `triangulate` makes of the pixel pair (`pl`, `pr`) when each of the
/// four pixel coordinates carries independent noise of `sigma_px`, J by central differences
/// (0.01 px); a column stays 0 where a shifted pair does not triangulate.
pub(crate) fn pixel_noise_covariance(
    pl: &Point2<f64>,
    pr: &Point2<f64>,
    sigma_px: f64,
    triangulate: impl Fn(&Point2<f64>, &Point2<f64>) -> Option<Vector3<f64>>,
) -> Matrix3<f64> {
    let h = 0.01;
    let mut j = nalgebra::Matrix3x4::zeros();
    for k in 0..4 {
        let shift = |s: f64| {
            let (mut a, mut b) = (*pl, *pr);
            match k {
                0 => a.x += s,
                1 => a.y += s,
                2 => b.x += s,
                _ => b.y += s,
            }
            triangulate(&a, &b)
        };
        if let (Some(p), Some(m)) = (shift(h), shift(-h)) {
            j.set_column(k, &((p - m) / (2.0 * h)));
        }
    }
    j * j.transpose() * (sigma_px * sigma_px)
}

/// The midpoint of the shortest segment between the rays o₁ + s·d₁ and o₂ + t·d₂ (unit
/// directions). `None` for (near-)parallel rays or a closest point behind either origin.
pub fn ray_midpoint(
    o1: &Vector3<f64>,
    d1: &Vector3<f64>,
    o2: &Vector3<f64>,
    d2: &Vector3<f64>,
) -> Option<Vector3<f64>> {
    let w = o1 - o2;
    let b = d1.dot(d2);
    let d = d1.dot(&w);
    let e = d2.dot(&w);
    let denom = 1.0 - b * b;
    if denom < 1e-12 {
        return None;
    }
    let s = (b * e - d) / denom;
    let t = (e - b * d) / denom;
    if s <= 0.0 || t <= 0.0 {
        return None;
    }
    Some(((o1 + d1 * s) + (o2 + d2 * t)) / 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rig() -> StereoRig {
        let k = Intrinsics { width: 640, height: 480, fx: 470.0, fy: 470.0, cx: 319.5, cy: 239.5 };
        StereoRig::looking_at(k, Vector3::new(0.0, 0.0, 0.25), Vector3::new(0.3, 0.0, 0.05), Vector3::z(), 0.068)
            .unwrap()
    }

    #[test]
    fn projection_and_triangulation_round_trip() {
        let r = rig();
        let p = Vector3::new(0.31, 0.02, 0.06);
        let (pl, pr) = (r.left.project(&p).unwrap(), r.right.project(&p).unwrap());
        let q = r.triangulate(&pl, &pr).unwrap();
        assert!((p - q).norm() < 1e-9);
        // The target projects to the principal point of the (virtual) centre camera: left image
        // sees it right of centre, right image left of centre, same row.
        assert!(pl.x > pr.x);
        assert!((pl.y - pr.y).abs() < 1e-9);
    }

    #[test]
    fn image_axes_follow_opencv_convention() {
        let r = rig();
        let c = r.left.project(&Vector3::new(0.3, 0.0, 0.05)).unwrap();
        let higher = r.left.project(&Vector3::new(0.3, 0.0, 0.10)).unwrap();
        let to_left = r.left.project(&Vector3::new(0.3, 0.05, 0.05)).unwrap();
        assert!(higher.y < c.y, "world up must appear up in the image");
        assert!(to_left.x < c.x, "world +y (robot's left) must appear left");
    }
}
