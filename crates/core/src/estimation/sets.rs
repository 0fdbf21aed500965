//! Measurement sets: what the filter is given to weigh.
//!
//! A set is one sensor's cloud in the world frame (metres, after its unit's scale), the noise
//! model that says how far each point may lie from the surface, and the viewpoint the visible-
//! surface constraint reads (none for touch). A scene's cloud stage builds its measurements as
//! sets: view 0 (the simulated stereo view, a stereo pair of images, or a cloud file with the
//! covariances a PLY may carry) and each further view of `[[views]]` (the rig moved, or a cloud
//! file); `posegrasp estimate` one set per `--cloud`. The filter weighs every set in one
//! likelihood ([`super::scaling_series::scaling_series_sets`]), each point with its own set's
//! noise and viewpoint.
//!
//! Noise models (Eq. 5's Cᵢ): a stereo point's covariance is the pixel noise of its two image
//! coordinates pushed through the triangulation (first order, by finite differences,
//! [`crate::perception::StereoRig::triangulation_covariance`]): long along the viewing ray, its depth
//! σ growing as z²·σ_d/(f·b). A PLY's `cov_*` properties give each point's covariance directly.
//! A set given a σ (`views[k].noise_sigma_m`, `estimate --cloud 'F;sigma=S'`) has σ²I. A set
//! without any (a plain cloud file, touch) has the filter's common `filter.noise_sigma_m`, as
//! has every set when `filter.noise_model = "common"` (the paper).

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// Where a set's per-point noise comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SensorNoise {
    /// Stereo triangulation of `pixel_noise_px` (σ of each image coordinate) through the rig or
    /// the calibration.
    Stereo { pixel_noise_px: f64 },
    /// Each point's covariance as the cloud file gives it (PLY `cov_*`).
    File,
    /// One standard deviation (m) for every point of the set, given with it (a tactile set, a
    /// plain cloud file of a known sensor).
    Isotropic { sigma_m: f64 },
    /// None known: the filter's `noise_sigma_m`.
    Common,
}

/// One sensor's measurements (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct MeasurementSet {
    /// What measured it: `simulated_stereo`, `rendered_stereo_images`, a file's path.
    pub source: String,
    /// The points, world frame (m).
    pub points: Vec<Vector3<f64>>,
    /// Each point's noise covariance (world frame, m²), where the sensor gives one.
    pub covariance: Option<Vec<Matrix3<f64>>>,
    /// Where `covariance` comes from (`Common` exactly when it is `None`).
    pub noise: SensorNoise,
    /// The sensor's position for the visible-surface constraint; `None` for touch.
    pub viewpoint: Option<Vector3<f64>>,
    /// The factor that took the source's coordinates to metres.
    pub scale: f64,
}

impl MeasurementSet {
    /// A set of points with the common noise.
    pub fn common(source: impl Into<String>, points: Vec<Vector3<f64>>, viewpoint: Option<Vector3<f64>>) -> Self {
        Self { source: source.into(), points, covariance: None, noise: SensorNoise::Common, viewpoint, scale: 1.0 }
    }

    /// A set whose points carry their own covariances from `noise`.
    pub fn with_covariance(
        source: impl Into<String>,
        points: Vec<Vector3<f64>>,
        covariance: Vec<Matrix3<f64>>,
        noise: SensorNoise,
        viewpoint: Option<Vector3<f64>>,
    ) -> Self {
        Self { source: source.into(), points, covariance: Some(covariance), noise, viewpoint, scale: 1.0 }
    }

    /// A set whose every point has the standard deviation `sigma_m` (covariance σ²I).
    pub fn isotropic(
        source: impl Into<String>,
        points: Vec<Vector3<f64>>,
        sigma_m: f64,
        viewpoint: Option<Vector3<f64>>,
    ) -> Self {
        let c = vec![Matrix3::identity() * (sigma_m * sigma_m); points.len()];
        Self::with_covariance(source, points, c, SensorNoise::Isotropic { sigma_m }, viewpoint)
    }

    /// A cloud file as a set: its points times `scale` (its unit to metres); a PLY's `cov_*`
    /// (times scale²), else each point with `sigma_m` when given, else the common noise.
    pub fn from_cloud_file(
        path: &std::path::Path,
        scale: f64,
        sigma_m: Option<f64>,
        viewpoint: Option<Vector3<f64>>,
    ) -> Result<Self, crate::geometry::mesh_io::FileError> {
        let (points, cov) = crate::geometry::cloud_io::load_cloud_with_covariance(path)?;
        let points: Vec<Vector3<f64>> = points.into_iter().map(|p| p * scale).collect();
        let source = path.display().to_string();
        let mut set = match (cov, sigma_m) {
            (Some(c), _) => {
                let c = c.into_iter().map(|m| m * (scale * scale)).collect();
                Self::with_covariance(source, points, c, SensorNoise::File, viewpoint)
            }
            (None, Some(s)) => Self::isotropic(source, points, s, viewpoint),
            (None, None) => Self::common(source, points, viewpoint),
        };
        set.scale = scale;
        Ok(set)
    }

    /// The set seen through a rigid change of frame `t` (e.g. a camera's calibration error):
    /// points moved, covariances rotated; the viewpoint stays where the sensor is believed to be.
    pub fn transformed(&self, t: &crate::math::Pose) -> Self {
        let r = t.rotation.to_rotation_matrix();
        let r = r.matrix();
        Self {
            source: self.source.clone(),
            points: self.points.iter().map(|p| (t * nalgebra::Point3::from(*p)).coords).collect(),
            covariance: self.covariance.as_ref().map(|c| c.iter().map(|m| r * m * r.transpose()).collect()),
            noise: self.noise.clone(),
            viewpoint: self.viewpoint,
            scale: self.scale,
        }
    }

    /// What the report says of the set.
    pub fn summary(&self) -> SetSummary {
        SetSummary {
            source: self.source.clone(),
            points: self.points.len(),
            noise: self.noise.clone(),
            viewpoint: self.viewpoint.map(|v| [v.x, v.y, v.z]),
            scale: self.scale,
        }
    }
}

/// A measurement set as reported (`sensor.sets` in report.json).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SetSummary {
    pub source: String,
    pub points: usize,
    pub noise: SensorNoise,
    pub viewpoint: Option<[f64; 3]>,
    pub scale: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Pose;
    use nalgebra::{Translation3, UnitQuaternion};

    #[test]
    fn a_change_of_frame_moves_the_points_and_turns_the_covariances() {
        let long_x = Matrix3::from_diagonal(&Vector3::new(4e-6, 1e-8, 1e-8));
        let set = MeasurementSet::with_covariance(
            "t",
            vec![Vector3::new(1.0, 0.0, 0.0)],
            vec![long_x],
            SensorNoise::Stereo { pixel_noise_px: 0.5 },
            Some(Vector3::zeros()),
        );
        let t = Pose::from_parts(
            Translation3::new(0.0, 0.0, 1.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
        );
        let moved = set.transformed(&t);
        assert!((moved.points[0] - Vector3::new(0.0, 1.0, 1.0)).norm() < 1e-12);
        let c = moved.covariance.as_ref().unwrap()[0];
        // The long axis turned from x to y; the viewpoint is where the sensor is believed to be.
        assert!((c[(1, 1)] - 4e-6).abs() < 1e-15 && (c[(0, 0)] - 1e-8).abs() < 1e-15, "{c}");
        assert_eq!(moved.viewpoint, set.viewpoint);
    }
}
