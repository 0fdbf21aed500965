//! ICP baseline (paper §5.2; Besl & McKay 1992, Chen & Medioni 1992).
//!
//! How it works: from an initial pose (the cloud's barycentre and the identity orientation, as in
//! the paper), each iteration pairs every measured point with its closest point on the model
//! surface at the current pose — the exact surface, not a sampled reference cloud, which can only
//! help ICP — and solves for the rigid update that best aligns the pairs: in closed form by SVD
//! (Kabsch/Umeyama) for *point-to-point*, or by the linearised least squares of the point-to-plane
//! distances (6×6 normal equations with Levenberg–Marquardt damping) for *point-to-plane*. It stops when the update
//! is below the tolerances or after `max_iterations`. ICP returns one pose: the local minimum its
//! initial guess falls into, which is why it fails on sparse clouds.

use super::scaling_series::{barycentre, validate_cloud, EstimationError};
use crate::geometry::ObjectModel;
use crate::math::{pose, Pose};
use crate::params::{count_in_range, in_range_open_low, ParamError};
use nalgebra::{Matrix3, Matrix6, Point3, UnitQuaternion, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// The error metric minimised by ICP.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IcpVariant {
    PointToPoint,
    PointToPlane,
}

/// ICP parameters (`[icp]` in a scene).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IcpParams {
    /// Most iterations.
    pub max_iterations: usize,
    /// Stop when the translation update is below this (m)…
    pub tolerance_m: f64,
    /// …and the rotation update below this (degrees).
    pub tolerance_deg: f64,
}

impl Default for IcpParams {
    fn default() -> Self {
        Self { max_iterations: 100, tolerance_m: 1e-7, tolerance_deg: 1e-5 }
    }
}

impl IcpParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        count_in_range("icp.max_iterations", self.max_iterations, 1, 100_000)?;
        in_range_open_low("icp.tolerance_m", self.tolerance_m, 0.0, 1.0)?;
        in_range_open_low("icp.tolerance_deg", self.tolerance_deg, 0.0, 90.0)?;
        Ok(())
    }
}

/// One ICP run's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IcpResult {
    pub variant: IcpVariant,
    #[serde(serialize_with = "crate::report::serialize_pose")]
    pub pose: Pose,
    pub iterations: usize,
    pub converged: bool,
    /// RMS distance from the points to the model surface at the final pose (m).
    pub rms_m: f64,
    pub wall_ms: f64,
}

/// The ICP initial guess of the paper: barycentre of the cloud, identity orientation.
pub fn barycentre_guess(cloud: &[Vector3<f64>]) -> Pose {
    pose(barycentre(cloud), UnitQuaternion::identity())
}

/// Runs ICP of `cloud` (world frame) against `model` from `initial`.
pub fn icp(
    cloud: &[Vector3<f64>],
    model: &ObjectModel,
    initial: &Pose,
    variant: IcpVariant,
    params: &IcpParams,
) -> Result<IcpResult, EstimationError> {
    let start = std::time::Instant::now();
    params.validate()?;
    validate_cloud(cloud)?;
    let mut x = *initial;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < params.max_iterations {
        iterations += 1;
        let pairs: Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> = cloud
            .iter()
            .map(|d| {
                let local = x.inverse_transform_point(&Point3::from(*d)).coords;
                let sp = model.closest_point(&local);
                ((x * Point3::from(sp.point)).coords, x.rotation * sp.normal, *d)
            })
            .collect();
        let update = match variant {
            IcpVariant::PointToPoint => kabsch(&pairs),
            IcpVariant::PointToPlane => point_to_plane_step(&pairs),
        };
        x = update * x;
        if update.translation.vector.norm() < params.tolerance_m
            && update.rotation.angle().to_degrees() < params.tolerance_deg
        {
            converged = true;
            break;
        }
    }
    let rms = (cloud
        .iter()
        .map(|d| {
            let local = x.inverse_transform_point(&Point3::from(*d)).coords;
            (model.closest_point(&local).point - local).norm_squared()
        })
        .sum::<f64>()
        / cloud.len() as f64)
        .sqrt();
    Ok(IcpResult { variant, pose: x, iterations, converged, rms_m: rms, wall_ms: start.elapsed().as_secs_f64() * 1e3 })
}

/// Rigid transform T minimising Σ|T·xᵢ − dᵢ|² (model points x, measurements d).
fn kabsch(pairs: &[(Vector3<f64>, Vector3<f64>, Vector3<f64>)]) -> Pose {
    let n = pairs.len() as f64;
    let cx = pairs.iter().map(|p| p.0).sum::<Vector3<f64>>() / n;
    let cd = pairs.iter().map(|p| p.2).sum::<Vector3<f64>>() / n;
    let mut h = Matrix3::zeros();
    for (x, _, d) in pairs {
        h += (x - cx) * (d - cd).transpose();
    }
    let svd = h.svd(true, true);
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else { return Pose::identity() };
    let v = vt.transpose();
    let s = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, (v * u.transpose()).determinant().signum()));
    let r = v * s * u.transpose();
    let rot = UnitQuaternion::from_matrix(&r);
    pose(cd - rot * cx, rot)
}

/// One linearised point-to-plane step: minimise Σ((xᵢ − dᵢ)·nᵢ + ω·(xᵢ × nᵢ) + t·nᵢ)².
fn point_to_plane_step(pairs: &[(Vector3<f64>, Vector3<f64>, Vector3<f64>)]) -> Pose {
    let mut a = Matrix6::zeros();
    let mut b = Vector6::zeros();
    for (x, n, d) in pairs {
        let c = x.cross(n);
        let j = Vector6::new(c.x, c.y, c.z, n.x, n.y, n.z);
        let r = (x - d).dot(n);
        a += j * j.transpose();
        b -= j * r;
    }
    // Levenberg–Marquardt damping: a cloud on one face leaves the normal equations nearly
    // singular along the face (sliding, turning about its normal), where an undamped step is
    // unbounded; λ = 10⁻² of the mean eigenvalue bounds it and barely changes the others.
    let damping = 1e-2 * (a.trace() / 6.0) + 1e-12;
    a += Matrix6::identity() * damping;
    let Some(sol) = a.cholesky().map(|c| c.solve(&b)) else { return Pose::identity() };
    let omega = Vector3::new(sol[0], sol[1], sol[2]);
    let t = Vector3::new(sol[3], sol[4], sol[5]);
    pose(t, UnitQuaternion::from_scaled_axis(omega))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;
    use crate::math::rotation_from_rpy_deg;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn kabsch_recovers_a_known_transform() {
        let t = pose(Vector3::new(0.1, -0.2, 0.3), rotation_from_rpy_deg([20.0, -10.0, 45.0]));
        let pts = [Vector3::x(), Vector3::y(), Vector3::z(), Vector3::new(1.0, 1.0, 0.5)];
        let pairs: Vec<_> = pts.iter().map(|p| (*p, Vector3::zeros(), (t * Point3::from(*p)).coords)).collect();
        let k = kabsch(&pairs);
        assert!((k.translation.vector - t.translation.vector).norm() < 1e-9);
        assert!(k.rotation.angle_to(&t.rotation) < 1e-9);
    }

    #[test]
    fn both_variants_converge_from_a_small_offset() {
        let model = ObjectModel::new(Shape::Box { half: Vector3::new(0.02, 0.04, 0.05) });
        let truth = pose(Vector3::new(0.3, 0.01, 0.05), rotation_from_rpy_deg([0.0, 0.0, 10.0]));
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let cloud: Vec<_> =
            (0..60).map(|_| (truth * Point3::from(model.shape.sample_surface(&mut rng).point)).coords).collect();
        let init = pose(
            truth.translation.vector + Vector3::new(0.004, -0.003, 0.002),
            rotation_from_rpy_deg([3.0, -2.0, 14.0]),
        );
        for v in [IcpVariant::PointToPoint, IcpVariant::PointToPlane] {
            let r = icp(&cloud, &model, &init, v, &IcpParams::default()).unwrap();
            assert!((r.pose.translation.vector - truth.translation.vector).norm() < 1e-4, "{v:?}: {r:?}");
            assert!(r.rms_m < 1e-5, "{v:?}: {}", r.rms_m);
        }
    }

    #[test]
    fn point_to_plane_stays_bounded_on_a_cloud_of_one_face() {
        // Points on the front face only: the normal equations are singular along the face. Over
        // seeded clouds and starting offsets, the damped steps stay within the object's size and
        // the fit lands on the face (depth right, the rest as the face leaves it).
        let half = Vector3::new(0.02, 0.0325, 0.06);
        let model = ObjectModel::new(Shape::Box { half });
        for seed in 0..20u64 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let yaw = rand::Rng::random_range(&mut rng, -15.0..15.0);
            let truth = pose(Vector3::new(0.3, 0.0, 0.06), rotation_from_rpy_deg([0.0, 0.0, yaw]));
            let cloud: Vec<_> = (0..40)
                .map(|_| {
                    let y = rand::Rng::random_range(&mut rng, -half.y..half.y);
                    let z = rand::Rng::random_range(&mut rng, -half.z..half.z);
                    let noise = rand::Rng::random_range(&mut rng, -0.001..0.001);
                    (truth * Point3::new(-half.x + noise, y, z)).coords
                })
                .collect();
            let r = icp(&cloud, &model, &barycentre_guess(&cloud), IcpVariant::PointToPlane, &IcpParams::default())
                .unwrap();
            let off = r.pose.translation.vector - truth.translation.vector;
            assert!(off.norm() < 0.1, "seed {seed}: the fit ran {:.3} m away", off.norm());
            assert!(r.rms_m < 0.003, "seed {seed}: rms {:.4} m", r.rms_m);
        }
    }
}
