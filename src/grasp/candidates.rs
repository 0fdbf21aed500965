//! Candidate hand poses (paper §4.1.1, after Miller et al. 2003).
//!
//! How it works: the hand's approach direction (the palm frame's z axis, along which it moves
//! towards the object) is aligned with each of the six directions ±e₁, ±e₂, ±e₃ of the object's
//! main axes at its most likely pose; about each approach the hand takes `rolls` orientations
//! (its x axis turned in steps of 360°/rolls from a reference main axis); and each of those is
//! offset by 0, ±`offset_m` along the two main axes across the approach, and by +`offset_m`
//! backwards along it: 6 × 4 × 6 = 144 poses with the defaults. Before offsets, the hand's grasp
//! centre line (the palm-frame z axis through `centre_xy`, e.g. midway between a gripper's pads)
//! passes through the object's centre, and the palm's front face (at z = `palm_face_m` in the palm
//! frame) stands `standoff_m` off the object's extent along the approach.

use crate::math::Pose;
use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;

/// One candidate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    /// Pose of the hand's palm frame (world).
    #[serde(serialize_with = "crate::report::serialize_pose")]
    pub pose: Pose,
    /// World unit vector along which the hand moves towards the object.
    pub approach: [f64; 3],
    /// Which main axis of the object (0, 1, 2) and sign the approach follows.
    pub axis: usize,
    pub sign: f64,
    /// Roll step and offset index.
    pub roll: usize,
    pub offset: usize,
}

/// The frame whose axes the candidates follow: the most likely pose, with the orientation about
/// a continuous symmetry axis (a cylinder's twist), which the estimate cannot know, chosen so that
/// the other axes point along the world's x and y as far as possible; a sphere (every rotation a
/// symmetry) uses the world axes.
pub fn candidate_frame(most_likely: &Pose, symmetry: &crate::geometry::Symmetry) -> Pose {
    if symmetry.all_rotations {
        return Pose::from_parts(most_likely.translation, UnitQuaternion::identity());
    }
    let Some(axis) = symmetry.continuous_axis else { return *most_likely };
    let Some(k) = (0..3).find(|&k| (axis[k].abs() - 1.0).abs() < 1e-9) else { return *most_likely };
    let a = most_likely.rotation * Vector3::ith(k, 1.0) * axis[k].signum();
    let reference = if a.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let u = (reference - a * reference.dot(&a)).normalize();
    let mut cols = [Vector3::zeros(); 3];
    cols[k] = a * axis[k].signum();
    cols[(k + 1) % 3] = u;
    cols[(k + 2) % 3] = cols[k].cross(&u);
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(&cols)));
    Pose::from_parts(most_likely.translation, rot)
}

/// Where a hand grasps, in its palm frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandFrame {
    /// x, y of the grasp centre line in the palm frame (m).
    pub centre_xy: [f64; 2],
    /// z of the palm's front face in the palm frame (m).
    pub palm_face_m: f64,
}

/// The candidate set around `object_pose` for an object of half extents `half` (model frame).
pub fn candidate_poses(
    object_pose: &Pose,
    half: &Vector3<f64>,
    hand: &HandFrame,
    standoff_m: f64,
    rolls: usize,
    offset_m: f64,
) -> Vec<Candidate> {
    let r = object_pose.rotation.to_rotation_matrix().into_inner();
    let c = object_pose.translation.vector;
    let mut out = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            // The hand moves along `approach`: it comes from the side of −approach.
            let approach: Vector3<f64> = r.column(axis).into_owned() * -sign;
            let u: Vector3<f64> = r.column((axis + 1) % 3).into_owned();
            let v: Vector3<f64> = r.column((axis + 2) % 3).into_owned();
            for roll in 0..rolls {
                let a = std::f64::consts::TAU * roll as f64 / rolls as f64;
                let x = u * a.cos() + v * a.sin();
                let y = approach.cross(&x);
                let rot =
                    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
                        x, y, approach,
                    ])));
                let offsets =
                    [Vector3::zeros(), u * offset_m, -u * offset_m, v * offset_m, -v * offset_m, -approach * offset_m];
                for (k, off) in offsets.iter().enumerate() {
                    let local = Vector3::new(hand.centre_xy[0], hand.centre_xy[1], hand.palm_face_m);
                    let p = c + off - approach * (half[axis] + standoff_m) - rot * local;
                    out.push(Candidate {
                        pose: Pose::from_parts(Translation3::from(p), rot),
                        approach: [approach.x, approach.y, approach.z],
                        axis,
                        sign,
                        roll,
                        offset: k,
                    });
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{pose, rotation_from_rpy_deg};

    #[test]
    fn symmetric_frames_are_aligned_with_the_world() {
        use crate::geometry::Symmetry;
        let tilted = pose(Vector3::new(0.3, 0.0, 0.06), rotation_from_rpy_deg([5.0, 0.0, 73.0]));
        let f = candidate_frame(&tilted, &Symmetry::cylinder_like());
        let z = f.rotation * Vector3::z();
        assert!((z - tilted.rotation * Vector3::z()).norm() < 1e-12, "the cylinder axis is kept");
        let x = f.rotation * Vector3::x();
        assert!(x.dot(&Vector3::x()) > 0.99, "twist chosen towards world x: {x:?}");
        let ball = candidate_frame(&tilted, &Symmetry::sphere_like());
        assert_eq!(ball.rotation, UnitQuaternion::identity());
        let boxed = candidate_frame(&tilted, &Symmetry::box_like());
        assert_eq!(boxed, tilted);
    }

    #[test]
    fn box_gets_144_candidates_aligned_with_its_axes() {
        let obj = pose(Vector3::new(0.3, 0.0, 0.06), rotation_from_rpy_deg([0.0, 0.0, 30.0]));
        let half = Vector3::new(0.02, 0.0325, 0.06);
        let hand = HandFrame { centre_xy: [0.0, 0.0], palm_face_m: 0.02 };
        let cands = candidate_poses(&obj, &half, &hand, 0.005, 4, 0.01);
        assert_eq!(cands.len(), 144);
        for c in &cands {
            let z = c.pose.rotation * Vector3::z();
            assert!((z - Vector3::from(c.approach)).norm() < 1e-12, "palm z is the approach");
            let local = obj.rotation.inverse() * z;
            assert!(local.iter().filter(|x| x.abs() > 1.0 - 1e-9).count() == 1, "approach along a main axis");
            if c.offset == 0 {
                // The palm face centre lies on the approach line through the object centre, 5 mm
                // off the object's extent.
                let face = (c.pose * nalgebra::Point3::new(0.0, 0.0, 0.02)).coords;
                let along = (obj.translation.vector - face).dot(&z);
                assert!((along - (half[c.axis] + 0.005)).abs() < 1e-12);
                assert!(((obj.translation.vector - face) - z * along).norm() < 1e-12);
            }
        }
        // The top approach (moving down, −z) is among them.
        assert!(cands.iter().any(|c| c.approach[2] < -0.999));
    }
}
