//! The hand model and the finger-closing simulation of the paper's §4.1.2.
//!
//! How it works: a hand is the subtree of a robot below its palm link. Each joint leaving the palm
//! starts a *finger* (its whole subtree) if some joint in it moves between `q_open` and
//! `q_closed`; the other links belong to the palm. The collision shapes of the hand's links are
//! sampled into surface points once (boxes on a grid of each face, cylinders on rings, spheres on a
//! Fibonacci lattice; mesh collision shapes are not sampled yet). To evaluate a grasp on one object
//! pose: (a) with the hand open, no sample may be inside the object (signed distance < 0); then
//! every finger closes *independently* along the straight line from `q_open` to `q_closed`
//! (parameter t ∈ [0, 1], mimic joints included) until one of its samples reaches the object
//! surface, found by conservative advancement: with d the smallest signed distance of the
//! finger's samples and v a bound on their speed (|Δq| for slides, |Δq| × the reach below the
//! joint for turns), t advances by d / v, which cannot step over a contact, until d falls below
//! `contact_precision_m`. Its samples within `contact_tolerance_m` of the surface at that t are its contacts
//! (point on the surface, inward normal). (b) The contacts of all fingers must be force-closed
//! ([`super::force_closure`]), and (c) every finger must touch, at parameters within
//! `max_contact_spread` (0.05) of each other.
//!
//! Fingers also stop on each other: they close one after the other, each against the fingers
//! already closed (at their stopping parameter) and the ones still open, and the advancement step
//! is also bounded by the exact distance (parry3d, the links' collision shapes) from the closing
//! finger to every other finger. A finger that reaches another finger before the object stops
//! there without object contact, and the grasp fails saying which finger it touched. Pairs of
//! fingers that already touch in the open hand (side-by-side fingers) are not counted.

use super::force_closure::{force_closure, Contact, ForceClosure, ForceClosureParams};
use crate::geometry::ObjectModel;
use crate::math::Pose;
use crate::params::{count_in_range, in_range, in_range_open_low, ParamError};
use crate::robot::{RobotError, RobotModel, ShapeSpec};
use nalgebra::{Point3, Unit, Vector3};
use serde::{Deserialize, Serialize};

/// Parameters of the closing simulation and success test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HandParams {
    /// Most conservative-advancement steps of one finger's closing.
    pub closing_steps: usize,
    /// A finger has touched when its samples are this close to the surface (m).
    pub contact_precision_m: f64,
    /// Samples this close to the surface at the contact parameter are contacts (m).
    pub contact_tolerance_m: f64,
    /// Largest allowed difference between the fingers' contact parameters (paper: 0.05).
    pub max_contact_spread: f64,
    /// Most contacts kept per finger (the nearest to the surface).
    pub max_contacts_per_finger: usize,
    /// Sample spacing on the collision shapes (m).
    pub sample_spacing_m: f64,
    pub force_closure: ForceClosureParams,
}

impl Default for HandParams {
    fn default() -> Self {
        Self {
            closing_steps: 200,
            contact_precision_m: 1e-4,
            contact_tolerance_m: 0.001,
            max_contact_spread: 0.05,
            max_contacts_per_finger: 6,
            sample_spacing_m: 0.004,
            force_closure: ForceClosureParams { epsilon: false, ..Default::default() },
        }
    }
}

impl HandParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        count_in_range("hand.closing_steps", self.closing_steps, 2, 100_000)?;
        in_range_open_low("hand.contact_precision_m", self.contact_precision_m, 0.0, self.contact_tolerance_m)?;
        in_range_open_low("hand.contact_tolerance_m", self.contact_tolerance_m, 0.0, 0.1)?;
        in_range("hand.max_contact_spread", self.max_contact_spread, 0.0, 1.0)?;
        count_in_range("hand.max_contacts_per_finger", self.max_contacts_per_finger, 1, 1000)?;
        in_range_open_low("hand.sample_spacing_m", self.sample_spacing_m, 1e-4, 0.1)?;
        self.force_closure.validate()
    }
}

/// A finger: the joints and links of one subtree leaving the palm.
#[derive(Debug, Clone, PartialEq)]
pub struct Finger {
    pub name: String,
    pub joints: Vec<usize>,
    pub links: Vec<usize>,
}

/// A hand: a robot subtree, its open and closed configurations and sampled collision surfaces.
#[derive(Debug, Clone)]
pub struct HandModel {
    pub robot: RobotModel,
    pub palm: usize,
    pub fingers: Vec<Finger>,
    pub q_open: Vec<f64>,
    pub q_closed: Vec<f64>,
    /// Surface samples of each link's collision shapes (link frame).
    samples: Vec<Vec<Vector3<f64>>>,
    /// Links of the hand (palm and fingers).
    hand_links: Vec<usize>,
    /// Per finger, a bound on how fast any of its samples moves (m per unit of t).
    speed: Vec<f64>,
    /// Per link, a sphere (centre, radius; link frame) around its samples.
    bounds: Vec<(Vector3<f64>, f64)>,
    /// Finger pairs that already touch in the open hand (ignored as finger–finger contacts).
    open_touching: Vec<(usize, usize)>,
}

/// One finger's contact.
#[derive(Debug, Clone, PartialEq)]
pub struct FingerContact {
    /// Interpolation parameter at contact.
    pub t: f64,
    pub contacts: Vec<Contact>,
    /// The other finger this one stopped on, instead of the object (then `contacts` is empty).
    pub touched_finger: Option<usize>,
}

/// The outcome of closing the hand on one object pose.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspOutcome {
    pub success: bool,
    /// Why it failed.
    pub reason: Option<String>,
    /// Per finger: its contact, or `None` if it closed without touching.
    pub fingers: Vec<Option<FingerContact>>,
    pub force_closure: Option<ForceClosure>,
}

fn grid(n: f64, spacing: f64) -> usize {
    ((n / spacing).ceil() as usize).max(1) + 1
}

/// Surface samples of one collision shape, in its link frame.
pub(crate) fn sample_shape(shape: &ShapeSpec, origin: &Pose, spacing: f64) -> Vec<Vector3<f64>> {
    let mut local = Vec::new();
    match shape {
        ShapeSpec::Box { size } => {
            let h = Vector3::from(*size) / 2.0;
            for k in 0..3 {
                let (a, b) = ((k + 1) % 3, (k + 2) % 3);
                let (na, nb) = (grid(size[a], spacing), grid(size[b], spacing));
                for s in [-1.0, 1.0] {
                    for i in 0..na {
                        for j in 0..nb {
                            let mut p = Vector3::zeros();
                            p[k] = s * h[k];
                            p[a] = -h[a] + size[a] * i as f64 / (na - 1) as f64;
                            p[b] = -h[b] + size[b] * j as f64 / (nb - 1) as f64;
                            local.push(p);
                        }
                    }
                }
            }
        }
        ShapeSpec::Cylinder { radius, length } | ShapeSpec::Capsule { radius, length } => {
            let rings = grid(*length, spacing);
            let around = grid(std::f64::consts::TAU * radius, spacing).max(6);
            for i in 0..rings {
                let z = -length / 2.0 + length * i as f64 / (rings - 1) as f64;
                for j in 0..around {
                    let a = std::f64::consts::TAU * j as f64 / around as f64;
                    local.push(Vector3::new(radius * a.cos(), radius * a.sin(), z));
                }
            }
            let capsule = matches!(shape, ShapeSpec::Capsule { .. });
            for s in [-1.0, 1.0] {
                if capsule {
                    local.push(Vector3::new(0.0, 0.0, s * (length / 2.0 + radius)));
                } else {
                    local.push(Vector3::new(0.0, 0.0, s * length / 2.0));
                    for j in 0..around {
                        let a = std::f64::consts::TAU * j as f64 / around as f64;
                        local.push(Vector3::new(0.5 * radius * a.cos(), 0.5 * radius * a.sin(), s * length / 2.0));
                    }
                }
            }
        }
        ShapeSpec::Sphere { radius } => {
            let n = ((4.0 * std::f64::consts::PI * radius * radius) / (spacing * spacing)).ceil().max(12.0) as usize;
            let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
            for i in 0..n {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                let a = golden * i as f64;
                local.push(Vector3::new(r * a.cos(), r * a.sin(), z) * *radius);
            }
        }
        ShapeSpec::Mesh { .. } => {}
    }
    local.into_iter().map(|p| (origin * Point3::from(p)).coords).collect()
}

/// The smallest value of `f` over the samples (a monomorphic loop the compiler can unswitch).
#[inline]
fn min_over(samples: &[Vector3<f64>], f: impl Fn(&Vector3<f64>) -> f64) -> f64 {
    samples.iter().map(f).fold(f64::INFINITY, f64::min)
}

/// Up to `k` of the touching samples, spread over the contact patch (farthest-point order from the
/// deepest), so that a pad's contacts are not all on one line.
fn spread_out(near: &[(f64, Vector3<f64>, Vector3<f64>)], k: usize) -> Vec<(f64, Vector3<f64>, Vector3<f64>)> {
    if near.len() <= k {
        return near.to_vec();
    }
    let points: Vec<Vector3<f64>> = near.iter().map(|s| s.1).collect();
    crate::math::farthest_point_order(&points, 0, k, |_| true).into_iter().map(|i| near[i]).collect()
}

impl HandModel {
    /// Builds the hand below link `palm` of `robot`; `open` and `closed` give finger joint values
    /// (others 0), mimic joints following.
    pub fn new(
        robot: RobotModel,
        palm: &str,
        open: &[(String, f64)],
        closed: &[(String, f64)],
        spacing: f64,
    ) -> Result<Self, RobotError> {
        let palm = robot.link_index(palm)?;
        let q_open = robot.configuration(open)?;
        let q_closed = robot.configuration(closed)?;
        let subtree = robot.subtree_joints(palm);
        let mut hand_links = vec![palm];
        hand_links.extend(subtree.iter().map(|&j| robot.joints[j].child));
        let mut fingers = Vec::new();
        for &j in subtree.iter().filter(|&&j| robot.joints[j].parent == palm) {
            let top = robot.joints[j].child;
            let mut joints = vec![j];
            joints.extend(robot.subtree_joints(top));
            if joints.iter().all(|&k| q_open[k] == q_closed[k]) {
                continue;
            }
            let mut links = vec![top];
            links.extend(robot.subtree_joints(top).iter().map(|&k| robot.joints[k].child));
            fingers.push(Finger { name: robot.joints[j].name.clone(), joints, links });
        }
        let samples: Vec<Vec<Vector3<f64>>> = robot
            .links
            .iter()
            .map(|l| l.collisions.iter().flat_map(|g| sample_shape(&g.shape, &g.origin, spacing)).collect())
            .collect();
        let speed = fingers.iter().map(|f| Self::speed_bound(&robot, f, &q_open, &q_closed, &samples)).collect();
        let bounds = samples.iter().map(|ss| crate::math::bounding_sphere(ss)).collect();
        // The finger–finger distances read the robot's collision bodies: built here, once.
        robot.collision_bodies()?;
        let mut hand =
            Self { robot, palm, fingers, q_open, q_closed, samples, hand_links, speed, bounds, open_touching: vec![] };
        let open = hand.robot.forward_from(hand.palm, &Pose::identity(), &hand.q_open);
        for f in 0..hand.fingers.len() {
            for g in f + 1..hand.fingers.len() {
                if hand.finger_distance(f, g, &open, &open) <= 1e-4 {
                    hand.open_touching.push((f, g));
                }
            }
        }
        Ok(hand)
    }

    /// Σ over the finger's joints of |Δq| × (1 for a slide; for a turn, a bound on the distance from
    /// the joint to any sample below it: the joint offsets down the path plus the sample's radius
    /// in its link — true in every configuration).
    fn speed_bound(robot: &RobotModel, f: &Finger, open: &[f64], closed: &[f64], samples: &[Vec<Vector3<f64>>]) -> f64 {
        f.joints
            .iter()
            .map(|&j| {
                let dq = (closed[j] - open[j]).abs();
                if dq == 0.0 {
                    return 0.0;
                }
                if robot.joints[j].kind == crate::robot::JointKind::Prismatic {
                    return dq;
                }
                dq * robot.reach_below(j, |l| samples[l].iter().map(|s| s.norm()).fold(0.0, f64::max))
            })
            .sum::<f64>()
    }

    /// The collision bodies of link `l` of the hand's robot (link frame).
    pub fn link_bodies(&self, l: usize) -> &[crate::robot::collision::Body] {
        // Built (and checked) when the hand was made; the robot keeps them.
        self.robot.collision_bodies().ok().and_then(|b| b.get(l)).map_or(&[], |b| b.as_slice())
    }

    /// The hand's links (palm first, then the fingers' links).
    pub fn links(&self) -> &[usize] {
        &self.hand_links
    }

    pub fn sample_points<'a>(&'a self, poses: &'a [Option<Pose>]) -> impl Iterator<Item = Vector3<f64>> + 'a {
        self.hand_links
            .iter()
            .filter_map(move |&l| poses[l].map(|p| (l, p)))
            .flat_map(move |(l, p)| self.samples[l].iter().map(move |s| (p * Point3::from(*s)).coords))
    }

    /// Signed distance, surface point and normal (world) of the samples of `links` within
    /// `within` of the object's surface (or inside it).
    fn signed_samples(
        &self,
        links: &[usize],
        poses: &[Option<Pose>],
        object: &ObjectModel,
        object_pose: &Pose,
        within: f64,
    ) -> Vec<(f64, Vector3<f64>, Vector3<f64>)> {
        let mut out = Vec::new();
        for &l in links {
            let Some(lp) = poses[l] else { continue };
            let to_object = object_pose.inv_mul(&lp);
            let (rot, t) = (to_object.rotation.to_rotation_matrix().into_inner(), to_object.translation.vector);
            for s in &self.samples[l] {
                let local = rot * s + t;
                // The closest point (and its normal) only for the samples near enough to count.
                if object.signed_distance_value(&local) > within {
                    continue;
                }
                let (d, sp) = object.signed_distance(&local);
                out.push((d, (object_pose * Point3::from(sp.point)).coords, object_pose.rotation * sp.normal));
            }
        }
        out
    }

    /// Smallest signed distance of the samples of `links`; a link whose samples' bounding sphere
    /// is farther from the object's bounding sphere than the best so far is skipped (its samples
    /// cannot be nearer).
    fn min_signed_distance(
        &self,
        links: &[usize],
        poses: &[Option<Pose>],
        object: &ObjectModel,
        object_pose: &Pose,
    ) -> f64 {
        let reach = object.shape.bounding_radius();
        let mut best = f64::INFINITY;
        for &l in links {
            let Some(lp) = poses[l] else { continue };
            let (c, r) = self.bounds[l];
            let gap = ((lp * Point3::from(c)).coords - object_pose.translation.vector).norm() - reach - r;
            if gap >= best {
                continue;
            }
            // Link frame → object frame once, as a matrix: one multiply-add per sample.
            let to_object = object_pose.inv_mul(&lp);
            let (rot, t) = (to_object.rotation.to_rotation_matrix().into_inner(), to_object.translation.vector);
            best = best.min(min_over(&self.samples[l], |s| object.signed_distance_value(&(rot * s + t))));
        }
        best
    }

    /// Exact distance between finger `f`'s shapes (at `pf`) and finger `g`'s (at `pg`).
    fn finger_distance(&self, f: usize, g: usize, pf: &[Option<Pose>], pg: &[Option<Pose>]) -> f64 {
        use crate::robot::collision::{placed_distance, Placed};
        let place = |links: &[usize], poses: &[Option<Pose>]| -> Vec<Placed> {
            links
                .iter()
                .filter_map(|&l| poses[l].map(|p| (l, p)))
                .flat_map(|(l, p)| self.link_bodies(l).iter().map(move |b| Placed::new(b, &p)))
                .collect()
        };
        let (a, b) = (place(&self.fingers[f].links, pf), place(&self.fingers[g].links, pg));
        placed_distance(&a, &b)
    }

    /// Configuration with finger `f` at `t`, the fingers before it at their stopping parameters
    /// `stops`, the others open.
    fn config_with(&self, f: usize, t: f64, stops: &[f64]) -> Vec<f64> {
        let mut q = self.q_open.clone();
        for (g, finger) in self.fingers.iter().enumerate() {
            let tg = if g == f { t } else { stops[g] };
            for &j in &finger.joints {
                q[j] = self.q_open[j] + tg * (self.q_closed[j] - self.q_open[j]);
            }
        }
        q
    }

    /// Distance from finger `f` (at its link poses `poses`) to the nearest other finger, with
    /// that finger's index (pairs touching in the open hand are skipped).
    fn nearest_finger(&self, f: usize, poses: &[Option<Pose>]) -> (f64, Option<usize>) {
        let mut best = (f64::INFINITY, None);
        for g in (0..self.fingers.len()).filter(|&g| g != f) {
            if self.open_touching.contains(&(f.min(g), f.max(g))) {
                continue;
            }
            let d = self.finger_distance(f, g, poses, poses);
            if d < best.0 {
                best = (d, Some(g));
            }
        }
        best
    }

    /// Closes the hand placed at `hand_pose` (pose of the palm link) on `object` at `object_pose`.
    pub fn close(
        &self,
        hand_pose: &Pose,
        object: &ObjectModel,
        object_pose: &Pose,
        params: &HandParams,
    ) -> Result<GraspOutcome, ParamError> {
        params.validate()?;
        let fail = |reason: String, fingers: Vec<Option<FingerContact>>| GraspOutcome {
            success: false,
            reason: Some(reason),
            fingers,
            force_closure: None,
        };
        let open_poses = self.robot.forward_from(self.palm, hand_pose, &self.q_open);
        if self.min_signed_distance(&self.hand_links, &open_poses, object, object_pose) < 0.0 {
            return Ok(fail("the open hand interpenetrates the object".into(), vec![None; self.fingers.len()]));
        }
        let mut fingers = Vec::with_capacity(self.fingers.len());
        let mut stops = vec![0.0; self.fingers.len()];
        for f in 0..self.fingers.len() {
            // Conservative advancement: no sample moves faster than `speed` (m per unit of t), so
            // with the smallest signed distance d nothing can reach the surface before t + d/speed.
            let speed = self.speed[f].max(1e-12);
            let mut t = 0.0;
            let mut hit = None;
            // The other fingers stand still while this one closes, so the gap to them shrinks at
            // most at `speed`: the exact distance is recomputed only when that bound could limit
            // the step.
            let mut finger_gap: Option<(f64, f64, Option<usize>)> = None;
            for _ in 0..params.closing_steps {
                let poses = self.robot.forward_from(self.palm, hand_pose, &self.config_with(f, t, &stops));
                let d_obj = self.min_signed_distance(&self.fingers[f].links, &poses, object, object_pose);
                let bound = finger_gap.map_or(f64::NEG_INFINITY, |(t0, d0, _)| d0 - speed * (t - t0));
                if bound < d_obj {
                    let (d, g) = self.nearest_finger(f, &poses);
                    finger_gap = Some((t, d, g));
                }
                let (t0, d0, g) = finger_gap.expect("set above");
                let d_ff = d0 - speed * (t - t0);
                let (d, other) = if d_ff < d_obj { (d_ff, g) } else { (d_obj, None) };
                if d <= params.contact_precision_m {
                    hit = Some((t, other));
                    break;
                }
                if t >= 1.0 {
                    break;
                }
                t = (t + d / speed).min(1.0);
            }
            stops[f] = hit.map_or(1.0, |h| h.0);
            let Some((hi, other)) = hit else {
                fingers.push(None);
                continue;
            };
            if other.is_some() {
                fingers.push(Some(FingerContact { t: hi, contacts: vec![], touched_finger: other }));
                continue;
            }
            let poses = self.robot.forward_from(self.palm, hand_pose, &self.config_with(f, hi, &stops));
            let mut near =
                self.signed_samples(&self.fingers[f].links, &poses, object, object_pose, params.contact_tolerance_m);
            near.retain(|s| s.0 <= params.contact_tolerance_m);
            near.sort_by(|a, b| a.0.total_cmp(&b.0));
            let near = spread_out(&near, params.max_contacts_per_finger);
            let contacts = near
                .iter()
                .filter_map(|(_, p, n)| Unit::try_new(-*n, 1e-9).map(|normal| Contact { point: *p, normal }))
                .collect();
            fingers.push(Some(FingerContact { t: hi, contacts, touched_finger: None }));
        }
        if let Some(f) = fingers.iter().position(|c| c.is_none()) {
            return Ok(fail(format!("finger `{}` closed without touching the object", self.fingers[f].name), fingers));
        }
        if let Some((f, g)) =
            fingers.iter().enumerate().find_map(|(f, c)| c.as_ref().and_then(|c| c.touched_finger).map(|g| (f, g)))
        {
            let (a, b) = (&self.fingers[f].name, &self.fingers[g].name);
            return Ok(fail(format!("finger `{a}` touched finger `{b}` before the object"), fingers));
        }
        let ts: Vec<f64> = fingers.iter().flatten().map(|c| c.t).collect();
        let spread =
            ts.iter().copied().fold(f64::NEG_INFINITY, f64::max) - ts.iter().copied().fold(f64::INFINITY, f64::min);
        if spread > params.max_contact_spread {
            return Ok(fail(
                format!("contact parameters differ by {spread:.3} > {}", params.max_contact_spread),
                fingers,
            ));
        }
        let contacts: Vec<Contact> = fingers.iter().flatten().flat_map(|c| c.contacts.iter().copied()).collect();
        let fc = force_closure(&contacts, &object_pose.translation.vector, &params.force_closure)?;
        if !fc.closed {
            return Ok(GraspOutcome {
                success: false,
                reason: Some("the contacts are not force-closed".into()),
                fingers,
                force_closure: Some(fc),
            });
        }
        Ok(GraspOutcome { success: true, reason: None, fingers, force_closure: Some(fc) })
    }
}
