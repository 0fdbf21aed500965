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
//! frame) stands `standoff_m` off the object's extent along the approach; a hand with a tool centre
//! point is held back further if that point would otherwise pass the object's centre. The
//! directions are those of the hand's grasp frame ([`HandFrame`]: z the approach, y the closing
//! direction), which the palm frame follows turned by `grasp_in_palm`.

use crate::math::Pose;
use nalgebra::{Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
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

/// Where a hand grasps. The *grasp frame* shares the palm frame's origin; its z axis is the
/// hand's approach direction and its y axis the closing direction (for the bundled gripper and
/// most hands drawn along z, the palm frame itself).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandFrame {
    /// x, y of the grasp centre line in the grasp frame (m).
    pub centre_xy: [f64; 2],
    /// z of the palm's front face in the grasp frame (m).
    pub palm_face_m: f64,
    /// z of the tool centre point in the grasp frame (m), if the hand names one: it is brought
    /// no deeper than the object's centre.
    pub tcp_z: Option<f64>,
    /// Orientation of the grasp frame in the palm frame.
    pub grasp_in_palm: UnitQuaternion<f64>,
}

impl Default for HandFrame {
    fn default() -> Self {
        Self { centre_xy: [0.0; 2], palm_face_m: 0.0, tcp_z: None, grasp_in_palm: UnitQuaternion::identity() }
    }
}

impl HandFrame {
    /// The frame of `hand`: `approach` and `closing` are palm-frame unit axes (perpendicular);
    /// the centre line from `centre_xy`, else through the origin of `tcp_link` (open hand), else
    /// the palm axis; the palm face from `palm_face_m`, else the farthest point along the approach
    /// of the palm's own collision shapes (its links outside the fingers).
    pub fn from_hand(
        hand: &super::HandModel,
        approach: Vector3<f64>,
        closing: Vector3<f64>,
        tcp_link: Option<&str>,
        centre_xy: Option<[f64; 2]>,
        palm_face_m: Option<f64>,
    ) -> Result<Self, crate::robot::RobotError> {
        let x = closing.cross(&approach);
        let m = Matrix3::from_columns(&[x, closing, approach]);
        let grasp_in_palm = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
        let to_grasp = grasp_in_palm.inverse();
        let open = hand.robot.forward_from(hand.palm, &Pose::identity(), &hand.q_open);
        let tcp = match tcp_link {
            Some(name) => {
                let l = hand.robot.link_index(name)?;
                let p = open[l].ok_or_else(|| crate::robot::RobotError::NotAChain {
                    base: hand.robot.links[hand.palm].name.clone(),
                    tip: name.to_string(),
                })?;
                Some(to_grasp * p.translation.vector)
            }
            None => None,
        };
        let centre_xy = centre_xy.or(tcp.map(|t| [t.x, t.y])).unwrap_or([0.0; 2]);
        let palm_face_m = palm_face_m.unwrap_or_else(|| {
            let finger_links: Vec<usize> = hand.fingers.iter().flat_map(|f| f.links.iter().copied()).collect();
            let face = hand
                .links()
                .iter()
                .filter(|l| !finger_links.contains(l))
                .filter_map(|&l| open[l].map(|p| (l, p)))
                .flat_map(|(l, p)| hand.link_samples(l).iter().map(move |s| (to_grasp * (p * Point3::from(*s))).z))
                .fold(f64::NEG_INFINITY, f64::max);
            if face.is_finite() {
                face
            } else {
                0.0
            }
        });
        Ok(Self { centre_xy, palm_face_m, tcp_z: tcp.map(|t| t.z), grasp_in_palm })
    }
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
                // The palm frame, turned from the grasp frame.
                let palm_rot = rot * hand.grasp_in_palm.inverse();
                let offsets =
                    [Vector3::zeros(), u * offset_m, -u * offset_m, v * offset_m, -v * offset_m, -approach * offset_m];
                let local = Vector3::new(hand.centre_xy[0], hand.centre_xy[1], hand.palm_face_m);
                // The palm face `standoff_m` off the extent, the tool centre point (if any) no
                // deeper than the centre.
                let back =
                    (half[axis] + standoff_m).max(hand.tcp_z.map_or(f64::NEG_INFINITY, |z| z - hand.palm_face_m));
                for (k, off) in offsets.iter().enumerate() {
                    let p = c + off - approach * back - rot * local;
                    out.push(Candidate {
                        pose: Pose::from_parts(Translation3::from(p), palm_rot),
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
        let hand = HandFrame { palm_face_m: 0.02, ..Default::default() };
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
                let face = (c.pose * Point3::new(0.0, 0.0, 0.02)).coords;
                let along = (obj.translation.vector - face).dot(&z);
                assert!((along - (half[c.axis] + 0.005)).abs() < 1e-12);
                assert!(((obj.translation.vector - face) - z * along).norm() < 1e-12);
            }
        }
        // The top approach (moving down, −z) is among them.
        assert!(cands.iter().any(|c| c.approach[2] < -0.999));
    }
}
