//! Stereo calibration: each camera's intrinsics with plumb-bob distortion (k1 k2 p1 p2 k3, the
//! Brown–Conrady model OpenCV and ROS use), the right camera's pose in the left camera's optical
//! frame (OpenCV's `R`, `T`: x_right = R·x_left + T), and optionally the left camera's pose in the
//! world (robot) frame. Without it, triangulated points stay in the left optical frame (x right,
//! y down, z forward).
//!
//! Read from a scene's `[cameras]` ([`StereoCalibration::from_rig`]), from our own TOML, from
//! OpenCV's stereo calibration YAML (`%YAML:1.0`, `!!opencv-matrix` entries `K1`/`M1`, `D1`,
//! `K2`/`M2`, `D2`, `R`, `T`, with `image_width`/`image_height` or the images' size) and from a
//! pair of ROS `camera_info` YAML files (`camera_matrix`, `distortion_coefficients`,
//! `rectification_matrix`, `projection_matrix`: the right camera's pose follows from the two
//! rectifications and the baseline in its projection matrix, P₂[0][3] = −f′·B).
//!
//! Distortion maps normalised coordinates (x, y) with r² = x² + y² to
//! x′ = x(1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2x²),
//! y′ = y(1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2y²) + 2 p2 x y; undistortion inverts it by
//! fixed-point iteration.

use super::camera::{Intrinsics, StereoRig};
use crate::math::Pose;
use nalgebra::{Matrix3, Point2, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Why a calibration cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum CalibrationError {
    #[error("{path}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: `{field}` {problem}")]
    Field { path: PathBuf, field: String, problem: String },
}

/// One camera: pinhole intrinsics and plumb-bob distortion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraModel {
    pub width: u32,
    pub height: u32,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    /// k1, k2, p1, p2, k3.
    #[serde(default)]
    pub distortion: [f64; 5],
}

impl CameraModel {
    pub fn from_intrinsics(k: &Intrinsics) -> Self {
        Self { width: k.width, height: k.height, fx: k.fx, fy: k.fy, cx: k.cx, cy: k.cy, distortion: [0.0; 5] }
    }

    /// The pinhole part (distortion dropped).
    pub fn intrinsics(&self) -> Intrinsics {
        Intrinsics { width: self.width, height: self.height, fx: self.fx, fy: self.fy, cx: self.cx, cy: self.cy }
    }

    /// The intrinsic matrix K, row-major.
    fn k_matrix(&self) -> [f64; 9] {
        [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0]
    }

    fn check(&self, path: &Path, name: &str) -> Result<(), CalibrationError> {
        let bad = |field: &str, problem: String| CalibrationError::Field {
            path: path.to_path_buf(),
            field: format!("{name}.{field}"),
            problem,
        };
        if !(1..=100_000).contains(&self.width) || !(1..=100_000).contains(&self.height) {
            return Err(bad(
                "width",
                format!("{}×{} is not an image size (1 to 100000 pixels)", self.width, self.height),
            ));
        }
        for (f, v) in [("fx", self.fx), ("fy", self.fy)] {
            if !(v.is_finite() && v > 0.0 && v < 1e6) {
                return Err(bad(f, format!("is {v}; must be a focal length in pixels in (0, 1e6)")));
            }
        }
        for (f, v) in [("cx", self.cx), ("cy", self.cy)] {
            if !v.is_finite() || v.abs() > 1e6 {
                return Err(bad(f, format!("is {v}; must be finite and within ±1e6 pixels")));
            }
        }
        if let Some(v) = self.distortion.iter().find(|d| !d.is_finite() || d.abs() > 1e3) {
            return Err(bad("distortion", format!("has {v}; coefficients must be finite and within ±1000")));
        }
        Ok(())
    }

    /// The plumb-bob model's radial factor and tangential offset at normalised coordinates `n`
    /// (see the module docs): distorted = n · radial + tangential.
    fn distortion_terms(&self, n: &Vector2<f64>) -> (f64, Vector2<f64>) {
        let [k1, k2, p1, p2, k3] = self.distortion;
        let (x, y) = (n.x, n.y);
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
        (radial, Vector2::new(2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x), p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y))
    }

    /// Distorts normalised coordinates (see the module docs).
    pub fn distort(&self, n: &Vector2<f64>) -> Vector2<f64> {
        let (radial, tangential) = self.distortion_terms(n);
        Vector2::new(n.x * radial + tangential.x, n.y * radial + tangential.y)
    }

    /// Pixel of the normalised (undistorted) coordinates `n`.
    pub fn to_pixel(&self, n: &Vector2<f64>) -> Point2<f64> {
        let d = self.distort(n);
        Point2::new(self.fx * d.x + self.cx, self.fy * d.y + self.cy)
    }

    /// Undistorted normalised coordinates of a pixel (20 fixed-point iterations).
    pub fn normalise(&self, px: &Point2<f64>) -> Vector2<f64> {
        let d = Vector2::new((px.x - self.cx) / self.fx, (px.y - self.cy) / self.fy);
        if self.distortion == [0.0; 5] {
            return d;
        }
        let mut n = d;
        for _ in 0..20 {
            let (radial, tangential) = self.distortion_terms(&n);
            n = Vector2::new((d.x - tangential.x) / radial, (d.y - tangential.y) / radial);
        }
        n
    }

    /// Pixel of a point in this camera's optical frame (`None` behind it).
    pub fn project(&self, p: &Vector3<f64>) -> Option<Point2<f64>> {
        (p.z > 1e-9).then(|| self.to_pixel(&Vector2::new(p.x / p.z, p.y / p.z)))
    }
}

/// A calibrated stereo pair (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StereoCalibration {
    pub left: CameraModel,
    pub right: CameraModel,
    /// x_right = right_from_left · x_left (OpenCV's R, T).
    pub right_from_left: Pose,
    /// The left optical frame in the world, when known.
    pub world_from_left: Option<Pose>,
}

/// Our calibration TOML.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CalibrationFile {
    left: CameraModel,
    right: CameraModel,
    /// OpenCV's R (row-major) and T (m).
    rotation: [[f64; 3]; 3],
    translation: [f64; 3],
    /// Left camera in the world: position (m) and rotation (row-major matrix, optical frame axes
    /// as columns).
    #[serde(default)]
    world_position: Option<[f64; 3]>,
    #[serde(default)]
    world_rotation: Option<[[f64; 3]; 3]>,
}

fn rotation_from_rows(path: &Path, field: &str, r: &[[f64; 3]; 3]) -> Result<UnitQuaternion<f64>, CalibrationError> {
    let m = Matrix3::from_fn(|i, j| r[i][j]);
    let err = (m.transpose() * m - Matrix3::identity()).abs().max();
    if !err.is_finite() || err > 1e-4 || (m.determinant() - 1.0).abs() > 1e-4 {
        return Err(CalibrationError::Field {
            path: path.to_path_buf(),
            field: field.into(),
            problem: "is not a rotation matrix (orthonormal, determinant 1, to 1e-4)".into(),
        });
    }
    Ok(UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&m)))
}

/// A row-major 3×3 matrix from its 9 numbers.
fn rows_of(v: &[f64]) -> [[f64; 3]; 3] {
    [[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]]
}

fn rows(q: &UnitQuaternion<f64>) -> [[f64; 3]; 3] {
    let m = q.to_rotation_matrix().into_inner();
    [[m[(0, 0)], m[(0, 1)], m[(0, 2)]], [m[(1, 0)], m[(1, 1)], m[(1, 2)]], [m[(2, 0)], m[(2, 1)], m[(2, 2)]]]
}

fn finite3(path: &Path, field: &str, v: &[f64; 3], limit: f64) -> Result<Vector3<f64>, CalibrationError> {
    if v.iter().any(|c| !c.is_finite() || c.abs() > limit) {
        return Err(CalibrationError::Field {
            path: path.to_path_buf(),
            field: field.into(),
            problem: format!("is {v:?}; components must be finite and within ±{limit} m"),
        });
    }
    Ok(Vector3::from(*v))
}

impl StereoCalibration {
    /// The scene rig's calibration (no distortion; the left camera's world pose known).
    pub fn from_rig(rig: &StereoRig) -> Self {
        Self {
            left: CameraModel::from_intrinsics(&rig.left.intrinsics),
            right: CameraModel::from_intrinsics(&rig.right.intrinsics),
            right_from_left: rig.right.pose.inverse() * rig.left.pose,
            world_from_left: Some(rig.left.pose),
        }
    }

    /// The right camera's optical centre in the left frame.
    pub fn right_centre(&self) -> Vector3<f64> {
        self.right_from_left.inverse().translation.vector
    }

    /// Reads our TOML (`.toml`) or OpenCV's stereo YAML; `image_size` fills an OpenCV file's
    /// missing size.
    pub fn load(path: &Path, image_size: Option<(u32, u32)>) -> Result<Self, CalibrationError> {
        let text =
            std::fs::read_to_string(path).map_err(|source| CalibrationError::Io { path: path.into(), source })?;
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml")) {
            return Self::from_toml(path, &text);
        }
        opencv::parse(path, &text, image_size)
    }

    /// Reads a pair of ROS `camera_info` YAML files.
    pub fn load_ros(left: &Path, right: &Path) -> Result<Self, CalibrationError> {
        let read =
            |p: &Path| std::fs::read_to_string(p).map_err(|source| CalibrationError::Io { path: p.into(), source });
        ros::parse_pair(left, &read(left)?, right, &read(right)?)
    }

    fn from_toml(path: &Path, text: &str) -> Result<Self, CalibrationError> {
        let f: CalibrationFile = toml::from_str(text)
            .map_err(|e| CalibrationError::Parse { path: path.into(), message: e.message().into() })?;
        f.left.check(path, "left")?;
        f.right.check(path, "right")?;
        let r = rotation_from_rows(path, "rotation", &f.rotation)?;
        let t = finite3(path, "translation", &f.translation, 100.0)?;
        let world_from_left = match (f.world_position, f.world_rotation) {
            (None, None) => None,
            (Some(p), Some(rw)) => Some(Pose::from_parts(
                Translation3::from(finite3(path, "world_position", &p, 1e4)?),
                rotation_from_rows(path, "world_rotation", &rw)?,
            )),
            _ => {
                return Err(CalibrationError::Field {
                    path: path.into(),
                    field: "world_position".into(),
                    problem: "must be given together with world_rotation".into(),
                })
            }
        };
        Ok(Self {
            left: f.left,
            right: f.right,
            right_from_left: Pose::from_parts(Translation3::from(t), r),
            world_from_left,
        })
    }

    /// Our TOML form.
    pub fn to_toml(&self) -> String {
        let f = CalibrationFile {
            left: self.left,
            right: self.right,
            rotation: rows(&self.right_from_left.rotation),
            translation: self.right_from_left.translation.vector.into(),
            world_position: self.world_from_left.map(|p| p.translation.vector.into()),
            world_rotation: self.world_from_left.map(|p| rows(&p.rotation)),
        };
        toml::to_string(&f).expect("a calibration serialises")
    }

    /// OpenCV's stereo calibration YAML (`FileStorage` form).
    pub fn to_opencv_yaml(&self) -> String {
        let m = |name: &str, r: usize, c: usize, data: &[f64]| {
            let d: Vec<String> = data.iter().map(|v| format!("{v:e}")).collect();
            format!("{name}: !!opencv-matrix\n   rows: {r}\n   cols: {c}\n   dt: d\n   data: [ {} ]\n", d.join(", "))
        };
        let r = rows(&self.right_from_left.rotation);
        let t = self.right_from_left.translation.vector;
        let mut s = format!("%YAML:1.0\n---\nimage_width: {}\nimage_height: {}\n", self.left.width, self.left.height);
        s += &m("K1", 3, 3, &self.left.k_matrix());
        s += &m("D1", 1, 5, &self.left.distortion);
        s += &m("K2", 3, 3, &self.right.k_matrix());
        s += &m("D2", 1, 5, &self.right.distortion);
        s += &m("R", 3, 3, &r.concat());
        s += &m("T", 3, 1, &[t.x, t.y, t.z]);
        s
    }

    /// Triangulates a pixel pair (distorted pixels as observed): the midpoint of the two viewing
    /// rays, in the left optical frame, with the RMS reprojection error over both images (pixels).
    /// `None` for near-parallel rays or a point behind either camera.
    pub fn triangulate(&self, pl: &Point2<f64>, pr: &Point2<f64>) -> Option<(Vector3<f64>, f64)> {
        let nl = self.left.normalise(pl);
        let nr = self.right.normalise(pr);
        let d1 = Vector3::new(nl.x, nl.y, 1.0).normalize();
        let left_from_right = self.right_from_left.inverse();
        let o2 = left_from_right.translation.vector;
        let d2 = (left_from_right.rotation * Vector3::new(nr.x, nr.y, 1.0)).normalize();
        let p = super::camera::ray_midpoint(&Vector3::zeros(), &d1, &o2, &d2)?;
        let ql = self.left.project(&p)?;
        let qr = self.right.project(&(self.right_from_left * nalgebra::Point3::from(p)).coords)?;
        let err = (((ql - pl).norm_squared() + (qr - pr).norm_squared()) / 2.0).sqrt();
        Some((p, err))
    }

    /// The noise covariance (m²) of the point triangulated from (`pl`, `pr`) when each pixel
    /// coordinate carries independent noise of `sigma_px`: J·Jᵀ·σ² with J the Jacobian of
    /// [`Self::triangulate`] by central differences (0.01 px), in the frame of the matches'
    /// points (the world when the calibration has the left camera's pose, else the left optical
    /// frame). Long along the viewing ray: the depth's σ grows as z²·σ/(f·b).
    pub fn triangulation_covariance(&self, pl: &Point2<f64>, pr: &Point2<f64>, sigma_px: f64) -> Matrix3<f64> {
        let c = super::camera::pixel_noise_covariance(pl, pr, sigma_px, |a, b| self.triangulate(a, b).map(|t| t.0));
        match &self.world_from_left {
            Some(w) => {
                let r = w.rotation.to_rotation_matrix().into_inner();
                r * c * r.transpose()
            }
            None => c,
        }
    }

    /// The epipolar line in the right image's undistorted normalised coordinates of a left pixel:
    /// (a, b, c) with a·x + b·y + c = 0 (E = [T]ₓ R).
    pub fn epipolar_line(&self, pl: &Point2<f64>) -> Vector3<f64> {
        let n = self.left.normalise(pl);
        let t = self.right_from_left.translation.vector;
        let tx = Matrix3::new(0.0, -t.z, t.y, t.z, 0.0, -t.x, -t.y, t.x, 0.0);
        let e = tx * self.right_from_left.rotation.to_rotation_matrix().into_inner();
        e * Vector3::new(n.x, n.y, 1.0)
    }
}

/// Numbers of a YAML node: a sequence of numbers (or integers).
fn numbers(y: &yaml_rust2::Yaml) -> Option<Vec<f64>> {
    y.as_vec()?.iter().map(|v| v.as_f64().or_else(|| v.as_i64().map(|i| i as f64))).collect()
}

fn yaml_doc(path: &Path, text: &str) -> Result<yaml_rust2::Yaml, CalibrationError> {
    // OpenCV writes a non-standard `%YAML:1.0` directive and `!!opencv-matrix` tags.
    let cleaned: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with("%YAML"))
        .map(|l| l.replace("!!opencv-matrix", ""))
        .collect::<Vec<_>>()
        .join("\n");
    let docs = yaml_rust2::YamlLoader::load_from_str(&cleaned)
        .map_err(|e| CalibrationError::Parse { path: path.into(), message: format!("not YAML: {e}") })?;
    docs.into_iter().next().ok_or_else(|| CalibrationError::Parse { path: path.into(), message: "empty".into() })
}

fn missing(path: &Path, field: &str, what: &str) -> CalibrationError {
    CalibrationError::Field { path: path.into(), field: field.into(), problem: format!("is missing or not {what}") }
}

/// A 3×3 intrinsic matrix and 5 distortion coefficients (fewer are zero-padded, as OpenCV allows
/// 4; more than 5 are refused).
fn camera(
    path: &Path,
    names: (&str, &str),
    k: &[f64],
    d: &[f64],
    size: (u32, u32),
) -> Result<CameraModel, CalibrationError> {
    if k.len() != 9 {
        return Err(missing(path, names.0, "a 3×3 matrix"));
    }
    if d.len() > 5 || d.len() < 4 {
        return Err(CalibrationError::Field {
            path: path.into(),
            field: names.1.into(),
            problem: format!("has {} coefficients; the plumb-bob model has 4 or 5 (k1 k2 p1 p2 [k3])", d.len()),
        });
    }
    let mut dist = [0.0; 5];
    dist[..d.len()].copy_from_slice(d);
    let c = CameraModel { width: size.0, height: size.1, fx: k[0], fy: k[4], cx: k[2], cy: k[5], distortion: dist };
    c.check(path, names.0)?;
    Ok(c)
}

mod opencv {
    use super::*;

    fn matrix(
        path: &Path,
        doc: &yaml_rust2::Yaml,
        names: &[&str],
        rows: usize,
        cols: usize,
    ) -> Result<Vec<f64>, CalibrationError> {
        let node = names.iter().map(|n| &doc[*n]).find(|n| !n.is_badvalue());
        let node = node.ok_or_else(|| missing(path, names[0], &format!("a {rows}×{cols} opencv-matrix")))?;
        let data =
            numbers(&node["data"]).ok_or_else(|| missing(path, &format!("{}.data", names[0]), "a list of numbers"))?;
        let (r, c) = (node["rows"].as_i64().unwrap_or(0) as usize, node["cols"].as_i64().unwrap_or(0) as usize);
        if data.len() != r * c || (rows * cols != 0 && r * c != rows * cols) {
            return Err(CalibrationError::Field {
                path: path.into(),
                field: names[0].into(),
                problem: format!("is {r}×{c} with {} numbers; expected {rows}×{cols}", data.len()),
            });
        }
        Ok(data)
    }

    pub fn parse(
        path: &Path,
        text: &str,
        image_size: Option<(u32, u32)>,
    ) -> Result<StereoCalibration, CalibrationError> {
        let doc = yaml_doc(path, text)?;
        let size = match (doc["image_width"].as_i64(), doc["image_height"].as_i64()) {
            (Some(w), Some(h)) if w > 0 && h > 0 => (w as u32, h as u32),
            _ => match numbers(&doc["image_size"]).or_else(|| numbers(&doc["imageSize"])) {
                Some(v) if v.len() == 2 => (v[0] as u32, v[1] as u32),
                _ => {
                    image_size.ok_or_else(|| missing(path, "image_width", "given (nor image_size, nor the images)"))?
                }
            },
        };
        let d1 = matrix(path, &doc, &["D1"], 0, 0)?;
        let d2 = matrix(path, &doc, &["D2"], 0, 0)?;
        let left = camera(path, ("K1", "D1"), &matrix(path, &doc, &["K1", "M1"], 3, 3)?, &d1, size)?;
        let right = camera(path, ("K2", "D2"), &matrix(path, &doc, &["K2", "M2"], 3, 3)?, &d2, size)?;
        let r = matrix(path, &doc, &["R"], 3, 3)?;
        let t = matrix(path, &doc, &["T"], 3, 1)?;
        let rot = rotation_from_rows(path, "R", &rows_of(&r))?;
        let t = finite3(path, "T", &[t[0], t[1], t[2]], 100.0)?;
        Ok(StereoCalibration {
            left,
            right,
            right_from_left: Pose::from_parts(Translation3::from(t), rot),
            world_from_left: None,
        })
    }
}

mod ros {
    use super::*;

    struct Info {
        camera: CameraModel,
        rect: UnitQuaternion<f64>,
        p: Vec<f64>,
    }

    fn info(path: &Path, text: &str) -> Result<Info, CalibrationError> {
        let doc = yaml_doc(path, text)?;
        let w = doc["image_width"].as_i64().ok_or_else(|| missing(path, "image_width", "a whole number"))?;
        let h = doc["image_height"].as_i64().ok_or_else(|| missing(path, "image_height", "a whole number"))?;
        let data = |field: &str| {
            numbers(&doc[field]["data"]).ok_or_else(|| missing(path, &format!("{field}.data"), "a list of numbers"))
        };
        let model = doc["distortion_model"].as_str().unwrap_or("plumb_bob");
        if model != "plumb_bob" && model != "rational_polynomial" {
            return Err(CalibrationError::Field {
                path: path.into(),
                field: "distortion_model".into(),
                problem: format!("is `{model}`; plumb_bob is supported"),
            });
        }
        let camera = camera(
            path,
            ("camera_matrix", "distortion_coefficients"),
            &data("camera_matrix")?,
            &data("distortion_coefficients")?,
            (w.max(0) as u32, h.max(0) as u32),
        )?;
        let r = data("rectification_matrix")?;
        if r.len() != 9 {
            return Err(missing(path, "rectification_matrix", "a 3×3 matrix"));
        }
        let rect = rotation_from_rows(path, "rectification_matrix", &rows_of(&r))?;
        let p = data("projection_matrix")?;
        if p.len() != 12 || !(p[0].is_finite() && p[0] > 0.0) {
            return Err(missing(path, "projection_matrix", "a 3×4 matrix with a positive focal length"));
        }
        Ok(Info { camera, rect, p })
    }

    pub fn parse_pair(lp: &Path, lt: &str, rp: &Path, rt: &str) -> Result<StereoCalibration, CalibrationError> {
        let (l, r) = (info(lp, lt)?, info(rp, rt)?);
        // Rectified frame: x_rect_left = R₁ x_left, x_rect_right = R₂ x_right, and the rectified
        // right camera sits at (B, 0, 0) in the rectified left frame, with P₂[0][3] = −f′·B.
        let baseline = -(r.p[3] - l.p[3]) / r.p[0];
        let rot = r.rect.inverse() * l.rect;
        let t = r.rect.inverse() * Vector3::new(-baseline, 0.0, 0.0);
        Ok(StereoCalibration {
            left: l.camera,
            right: r.camera,
            right_from_left: Pose::from_parts(Translation3::from(t), rot),
            world_from_left: None,
        })
    }

    /// The ROS `camera_info` pair of a calibration whose cameras are already rectified (no
    /// rotation between them): for tests and for exporting the scene's rig.
    pub fn pair_yaml(c: &StereoCalibration) -> Option<(String, String)> {
        let rot_err = c.right_from_left.rotation.angle();
        let t = c.right_from_left.translation.vector;
        if rot_err > 1e-9 || t.y.abs() > 1e-12 || t.z.abs() > 1e-12 {
            return None;
        }
        let one = |m: &CameraModel, tx: f64| {
            let list = |v: &[f64]| v.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(", ");
            format!(
                "image_width: {}\nimage_height: {}\ncamera_name: cam\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [{}]\n\
                 distortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [{}]\n\
                 rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n\
                 projection_matrix:\n  rows: 3\n  cols: 4\n  data: [{}]\n",
                m.width,
                m.height,
                list(&m.k_matrix()),
                list(&m.distortion),
                list(&[m.fx, 0.0, m.cx, tx, 0.0, m.fy, m.cy, 0.0, 0.0, 0.0, 1.0, 0.0]),
            )
        };
        Some((one(&c.left, 0.0), one(&c.right, c.right.fx * t.x)))
    }
}

pub use ros::pair_yaml as ros_pair_yaml;
