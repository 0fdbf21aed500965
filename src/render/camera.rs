//! Projection matrices for pinhole cameras in the OpenCV convention (x right, y down, z forward),
//! used both for the scene's stereo cameras (exact intrinsics) and for the 3-D views.
//!
//! clip = P · V · world with V = pose⁻¹ and, for intrinsics (fx, fy, cx, cy, w, h), near n, far f:
//! clip.x = (2fx/w)·X + (2(cx + ½)/w − 1)·Z, clip.y = −(2fy/h)·Y + (1 − 2(cy + ½)/h)·Z,
//! clip.z = f/(f − n)·(Z − n), clip.w = Z — so a point projects to pixel (fx·X/Z + cx, fy·Y/Z + cy)
//! with pixel centres at integer coordinates, exactly as [`Camera::project`] computes.

use crate::math::Pose;
use crate::perception::{Camera, Intrinsics};
use nalgebra::{Matrix3, Matrix4, Rotation3, UnitQuaternion, Vector3};

/// P·V for a camera (f32, column-major for the GPU).
pub fn view_proj(cam: &Camera, near: f64, far: f64) -> Matrix4<f32> {
    let k = &cam.intrinsics;
    let (w, h) = (k.width as f64, k.height as f64);
    let a = far / (far - near);
    #[rustfmt::skip]
    let p = Matrix4::new(
        2.0 * k.fx / w, 0.0, 2.0 * (k.cx + 0.5) / w - 1.0, 0.0,
        0.0, -2.0 * k.fy / h, 1.0 - 2.0 * (k.cy + 0.5) / h, 0.0,
        0.0, 0.0, a, -a * near,
        0.0, 0.0, 1.0, 0.0,
    );
    (p * cam.pose.inverse().to_homogeneous()).cast::<f32>()
}

/// A camera at `eye` looking at `target`, with world `up` appearing up, `fov_y_deg` vertical field
/// of view and a `width` × `height` image.
pub fn look_at(
    eye: Vector3<f64>,
    target: Vector3<f64>,
    up: Vector3<f64>,
    fov_y_deg: f64,
    width: u32,
    height: u32,
) -> Camera {
    let z = (target - eye).try_normalize(1e-12).unwrap_or(Vector3::x());
    let x = z.cross(&up).try_normalize(1e-9).unwrap_or_else(|| z.cross(&Vector3::x()).normalize());
    let y = z.cross(&x);
    let rot =
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z])));
    let f = height as f64 / 2.0 / (fov_y_deg.to_radians() / 2.0).tan();
    Camera {
        intrinsics: Intrinsics {
            width,
            height,
            fx: f,
            fy: f,
            cx: (width as f64 - 1.0) / 2.0,
            cy: (height as f64 - 1.0) / 2.0,
        },
        pose: Pose::from_parts(eye.into(), rot),
    }
}

/// A camera looking at the bounding sphere (`centre`, `radius`) from direction `from` (a vector
/// from the centre towards the eye), at a distance that fits the sphere in the view.
pub fn framing(
    centre: Vector3<f64>,
    radius: f64,
    from: Vector3<f64>,
    fov_y_deg: f64,
    width: u32,
    height: u32,
) -> Camera {
    let half =
        (fov_y_deg.to_radians() / 2.0).min((fov_y_deg.to_radians() / 2.0).tan().atan() * width as f64 / height as f64);
    let dist = radius.max(1e-3) / half.sin() * 1.05;
    let eye = centre + from.try_normalize(1e-12).unwrap_or(Vector3::new(-1.0, -1.0, 1.0).normalize()) * dist;
    look_at(eye, centre, Vector3::z(), fov_y_deg, width, height)
}

/// Columns of a matrix as the GPU's `[[f32; 4]; 4]`.
pub fn to_gpu(m: &Matrix4<f32>) -> [[f32; 4]; 4] {
    let mut out = [[0.0; 4]; 4];
    for (c, col) in out.iter_mut().enumerate() {
        for (r, v) in col.iter_mut().enumerate() {
            *v = m[(r, c)];
        }
    }
    out
}

/// A pose (and per-axis scale) as a GPU model matrix.
pub fn model_matrix(pose: &Pose, scale: Vector3<f64>) -> [[f32; 4]; 4] {
    let m = pose.to_homogeneous() * Matrix4::new_nonuniform_scaling(&scale);
    to_gpu(&m.cast::<f32>())
}
