//! Symmetries of an object model and the pose distance modulo those symmetries (paper §3.3).
//!
//! A symmetry group is a finite set of rotations (always containing the identity), optionally an
//! axis of continuous rotational symmetry (any turn about it leaves the shape unchanged), or the
//! full rotation group (a sphere). Two orientations `qa`, `qb` of the object are equivalent when
//! `qb = qa · s` for a symmetry `s`; their distance modulo the symmetry is the smallest geodesic
//! angle over the equivalents. With a continuous axis `a`, only the direction of `a` in the world
//! matters, so the distance is the angle between `qa·s·a` and `qb·a`. Symmetry axes are in the
//! model frame and pass through its origin.

use crate::math::rotation_angle;
use nalgebra::{Unit, UnitQuaternion, Vector3};
use serde::Serialize;

/// The rotational symmetries of a shape, in its own frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Symmetry {
    /// Discrete symmetry rotations, the identity first.
    pub discrete: Vec<UnitQuaternion<f64>>,
    /// Axis of continuous rotational symmetry (unit, model frame).
    pub continuous_axis: Option<Vector3<f64>>,
    /// Every rotation is a symmetry (sphere).
    pub all_rotations: bool,
}

impl Symmetry {
    /// No symmetry but the identity.
    pub fn none() -> Self {
        Self { discrete: vec![UnitQuaternion::identity()], continuous_axis: None, all_rotations: false }
    }

    /// Box: the 180° turns about each of its axes.
    pub fn box_like() -> Self {
        let mut discrete = vec![UnitQuaternion::identity()];
        for axis in [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()] {
            discrete.push(UnitQuaternion::from_axis_angle(&axis, std::f64::consts::PI));
        }
        Self { discrete, continuous_axis: None, all_rotations: false }
    }

    /// Cylinder about z: any turn about z and the flip (180° about x).
    pub fn cylinder_like() -> Self {
        Self {
            discrete: vec![
                UnitQuaternion::identity(),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
            ],
            continuous_axis: Some(Vector3::z()),
            all_rotations: false,
        }
    }

    /// Sphere: every rotation.
    pub fn sphere_like() -> Self {
        Self { discrete: vec![UnitQuaternion::identity()], continuous_axis: None, all_rotations: true }
    }

    /// A user-declared symmetry: discrete rotations (axis, angle in radians) and an optional
    /// continuous axis. The identity is added.
    pub fn custom(turns: &[(Vector3<f64>, f64)], continuous_axis: Option<Vector3<f64>>) -> Self {
        let mut discrete = vec![UnitQuaternion::identity()];
        for (axis, angle) in turns {
            discrete.push(UnitQuaternion::from_axis_angle(&Unit::new_normalize(*axis), *angle));
        }
        Self { discrete, continuous_axis: continuous_axis.map(|a| a.normalize()), all_rotations: false }
    }

    /// Whether the shape has a continuous rotational symmetry.
    pub fn is_continuous(&self) -> bool {
        self.all_rotations || self.continuous_axis.is_some()
    }

    /// Distance of the orientation `qa·s` to `qb` for one group element.
    fn element_distance(&self, qa: &UnitQuaternion<f64>, s: &UnitQuaternion<f64>, qb: &UnitQuaternion<f64>) -> f64 {
        let qs = qa * s;
        match self.continuous_axis {
            Some(a) => {
                let c = (qs * a).dot(&(qb * a)).clamp(-1.0, 1.0);
                c.acos()
            }
            None => rotation_angle(&qs, qb),
        }
    }

    /// Smallest geodesic angle (radians) between `qa` and `qb` modulo the symmetry.
    pub fn rotation_distance(&self, qa: &UnitQuaternion<f64>, qb: &UnitQuaternion<f64>) -> f64 {
        if self.all_rotations {
            return 0.0;
        }
        self.discrete.iter().map(|s| self.element_distance(qa, s, qb)).fold(f64::INFINITY, f64::min)
    }

    /// The discrete equivalent `q·s` of `q` closest to `reference` (continuous turns are left
    /// alone, so spread about a continuous axis stays visible to the analysis).
    pub fn nearest_discrete_equivalent(
        &self,
        q: &UnitQuaternion<f64>,
        reference: &UnitQuaternion<f64>,
    ) -> UnitQuaternion<f64> {
        if self.all_rotations {
            return *q;
        }
        let mut best = (f64::INFINITY, *q);
        for s in &self.discrete {
            let d = self.element_distance(q, s, reference);
            if d < best.0 - 1e-12 {
                best = (d, q * s);
            }
        }
        best.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::rotation_from_rpy_deg;

    #[test]
    fn box_turns_are_equivalent_and_quarter_turn_is_not() {
        let s = Symmetry::box_like();
        let q = rotation_from_rpy_deg([10.0, 5.0, 30.0]);
        let flipped = q * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI);
        assert!(s.rotation_distance(&q, &flipped) < 1e-9);
        let quarter = q * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
        assert!((s.rotation_distance(&q, &quarter) - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    }

    #[test]
    fn cylinder_ignores_twist_and_flip_but_not_tilt() {
        let s = Symmetry::cylinder_like();
        let q = rotation_from_rpy_deg([0.0, 0.0, 0.0]);
        let twisted = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.3);
        let flipped = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI) * twisted;
        assert!(s.rotation_distance(&q, &twisted) < 1e-9);
        assert!(s.rotation_distance(&q, &flipped) < 1e-9);
        let tilted = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.3);
        assert!((s.rotation_distance(&q, &tilted) - 0.3).abs() < 1e-9);
    }

    #[test]
    fn sphere_is_symmetric_under_everything() {
        let s = Symmetry::sphere_like();
        assert_eq!(s.rotation_distance(&rotation_from_rpy_deg([90.0, 0.0, 0.0]), &UnitQuaternion::identity()), 0.0);
    }
}
