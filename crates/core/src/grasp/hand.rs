//! The hand model and the finger-closing simulation of the paper's §4.1.2.
//!
//! How it works: a hand is the subtree of a robot below its palm link. Each joint leaving the palm
//! starts a *finger* (its whole subtree) if some joint in it moves between `q_open` and
//! `q_closed`; the other links belong to the palm. Fingers whose joints are tied by `<mimic>` to
//! a joint of another finger form a *coupled group* (they move together, like a parallel jaw on
//! one motor); the others close independently. The collision shapes of the hand's links are
//! sampled into surface points once (boxes on a grid of each face, cylinders on rings, spheres on
//! a Fibonacci lattice, meshes along every triangle's edges and over its area), so contacts,
//! normals and closing parameters come from the fingers' real collision geometry.
//!
//! To evaluate a grasp on one object pose: (a) with the hand open, no sample may be inside the
//! object (signed distance < 0). (b) Each finger moves along the straight line from `q_open` to
//! `q_closed` (parameter t ∈ [0, 1], mimic joints included), advanced conservatively: with d the
//! smallest signed distance of the moving samples and v a bound on their speed (|Δq| for slides,
//! |Δq| × the reach below the joint for turns), t advances by d / v, which cannot step over a
//! contact, until d falls below `contact_precision_m`.
//! - An *independent* finger closes on its own until it touches the object, then stops there
//!   (the paper's model). Its samples within `contact_tolerance_m` of the surface are its
//!   contacts (point on the surface, inward normal). The independent fingers (and a coupled
//!   group, at the parameter where it clamps) must touch within `max_contact_spread` (0.05) of
//!   each other — the paper's simultaneity test.
//! - A *coupled group* closes with one t. The first finger to touch pushes the object: from then
//!   on the object translates with that finger's touching point (the other fingers' distances
//!   are bounded with the object's speed added), until a second finger touches and the object is
//!   clamped; the whole group stops there. A finger that cannot stop on its own cannot be early
//!   or late, so the simultaneity test reads physically for it: the object may be pushed at most
//!   `max_push_m` (default a tenth of the group's stroke) before the last finger touches. The
//!   contacts are taken at the clamp, on the pushed object, which is where force closure is
//!   tested and where the outcome says the object ended.
//!
//! (c) The contacts of all fingers must be force-closed ([`super::force_closure`]).
//!
//! Fingers also stop on each other: groups close one after the other, each against the fingers
//! already closed (at their stopping parameter) and the ones still open, and the advancement step
//! is also bounded by the exact distance (parry3d, the links' collision shapes) from a closing
//! finger to every other finger. A finger that reaches another finger before the object stops
//! there without object contact, and the grasp fails saying which finger it touched. Pairs of
//! fingers that already touch in the open hand (side-by-side fingers) are not counted.

use super::force_closure::{force_closure_with, Contact, ForceClosure, ForceClosureParams};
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
    /// Largest allowed difference between the contact parameters (fractions of the closing
    /// motion) of fingers that close independently (paper: 0.05).
    pub max_contact_spread: f64,
    /// Largest distance (m) the first of a group of coupled fingers (joints tied by `<mimic>`)
    /// may push the object before the last of them touches it; `None`: a tenth of the group's
    /// stroke (the largest travel of a finger point from open to closed: 4.5 mm for the bundled
    /// gripper, 4 mm for the Panda hand).
    pub max_push_m: Option<f64>,
    /// Most contacts kept per finger (the nearest to the surface).
    pub max_contacts_per_finger: usize,
    /// Sample spacing on the collision shapes (m).
    pub sample_spacing_m: f64,
    /// The force-closure test of the contacts (friction, cone edges).
    pub force_closure: ForceClosureParams,
    /// Standard deviation (m) of a contact point the hand reports when a grasp attempt's
    /// contacts become a measurement (touch: the hand's contact sensing, or its fingers'
    /// sampled geometry).
    pub touch_noise_m: f64,
}

impl Default for HandParams {
    fn default() -> Self {
        Self {
            closing_steps: 200,
            contact_precision_m: 1e-4,
            contact_tolerance_m: 0.001,
            max_contact_spread: 0.05,
            max_push_m: None,
            max_contacts_per_finger: 6,
            sample_spacing_m: 0.004,
            force_closure: ForceClosureParams { epsilon: false, ..Default::default() },
            touch_noise_m: 0.002,
        }
    }
}

impl HandParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        count_in_range("grasp.hand.closing_steps", self.closing_steps, 2, 100_000)?;
        in_range_open_low("grasp.hand.contact_precision_m", self.contact_precision_m, 0.0, self.contact_tolerance_m)?;
        in_range_open_low("grasp.hand.contact_tolerance_m", self.contact_tolerance_m, 0.0, 0.1)?;
        in_range("grasp.hand.max_contact_spread", self.max_contact_spread, 0.0, 1.0)?;
        if let Some(m) = self.max_push_m {
            in_range("grasp.hand.max_push_m", m, 0.0, 1.0)?;
        }
        count_in_range("grasp.hand.max_contacts_per_finger", self.max_contacts_per_finger, 1, 1000)?;
        in_range_open_low("grasp.hand.sample_spacing_m", self.sample_spacing_m, 1e-4, 0.1)?;
        in_range("grasp.hand.touch_noise_m", self.touch_noise_m, crate::estimation::scaling_series::MIN_SIGMA_M, 0.1)?;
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
    /// Fingers that move together (tied by `<mimic>`), in finger order; singletons are
    /// independent fingers.
    groups: Vec<Vec<usize>>,
    /// Per group, the largest travel of a finger point from open to closed (m).
    stroke: Vec<f64>,
    /// The widest gap between two fingers of the open hand (m; ∞ with one finger).
    opening: f64,
    /// Per finger, whether its closing is one rigid translation: its root joint slides and no
    /// other joint of it moves, so every sample moves by the same vector.
    translates: Vec<bool>,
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

impl GraspOutcome {
    /// The attempt's contacts as a touch measurement: every finger's contact points (world), no
    /// viewpoint, each with σ = `sigma_m`; `None` when no finger touched the object.
    pub fn touch_set(&self, sigma_m: f64) -> Option<crate::estimation::MeasurementSet> {
        let points: Vec<Vector3<f64>> =
            self.fingers.iter().flatten().flat_map(|f| f.contacts.iter().map(|c| c.point)).collect();
        if points.is_empty() {
            return None;
        }
        Some(crate::estimation::MeasurementSet::isotropic("touch", points, sigma_m, None))
    }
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
    /// Where the object is when the hand has closed (the pose given, moved by any push of
    /// coupled fingers).
    pub object_pose: Pose,
    /// How far coupled fingers pushed the object before they all touched (m).
    pub push_m: f64,
    /// The hand's joint values where the closing stopped (every joint of the hand's robot).
    pub q_final: Vec<f64>,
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
        ShapeSpec::Mesh { path, scale } => {
            // Each triangle: its edges at `spacing`, its interior at one point per spacing² of
            // area (the R2 low-discrepancy sequence folded into the triangle). A mesh that cannot
            // be read has no samples here; its collision body reports the error
            // (`RobotModel::collision_bodies`).
            if let Ok(mesh) = crate::geometry::mesh_io::load_mesh(path, 1.0) {
                let s = Vector3::from(*scale);
                let v: Vec<Vector3<f64>> = mesh.vertices.iter().map(|p| p.component_mul(&s)).collect();
                // The plastic number, for the R2 sequence.
                const G: f64 = 1.324_717_957_244_746;
                // Each edge once, however many triangles share it.
                let mut edges = std::collections::BTreeSet::new();
                for t in &mesh.triangles {
                    for (i, j) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                        edges.insert((i.min(j), i.max(j)));
                    }
                }
                for (i, j) in edges {
                    let (p, q) = (v[i as usize], v[j as usize]);
                    let n = (((q - p).norm() / spacing).ceil() as usize).max(1);
                    local.extend((0..=n).map(|k| p + (q - p) * (k as f64 / n as f64)));
                }
                for t in &mesh.triangles {
                    let [a, b, c] = t.map(|i| v[i as usize]);
                    let area = 0.5 * (b - a).cross(&(c - a)).norm();
                    for i in 1..=(area / (spacing * spacing)) as usize {
                        let (mut x, mut y) = ((0.5 + i as f64 / G).fract(), (0.5 + i as f64 / (G * G)).fract());
                        if x + y > 1.0 {
                            (x, y) = (1.0 - x, 1.0 - y);
                        }
                        local.push(a + (b - a) * x + (c - a) * y);
                    }
                }
            }
        }
    }
    local.into_iter().map(|p| (origin * Point3::from(p)).coords).collect()
}

/// A lower bound on the distance from `p` (object frame) to a mesh object's surface: its distance
/// to the mesh's bounding box (0 inside the box); 0 for the primitives, whose exact distance is as
/// cheap.
#[inline]
fn box_gap(bounds: &Option<(Vector3<f64>, Vector3<f64>)>, p: &Vector3<f64>) -> f64 {
    let Some((lo, hi)) = bounds else { return 0.0 };
    // The bounds are single-precision: 1 µm of slack.
    ((lo - p).sup(&(p - hi)).sup(&Vector3::zeros()).norm() - 1e-6).max(0.0)
}

/// Link frame → object frame (the link at `lp`) as a matrix and a translation: one multiply-add
/// per sample.
fn link_to_object(lp: &Pose, object_pose: &Pose) -> (nalgebra::Matrix3<f64>, Vector3<f64>) {
    let to_object = object_pose.inv_mul(lp);
    (to_object.rotation.to_rotation_matrix().into_inner(), to_object.translation.vector)
}

/// The signed distance of sample `p` (object frame) if it is nearer than `best` (with the closest
/// triangle's token, the next sample's hint), `None` otherwise. When `bounded`, a mesh's search
/// is bounded by `best`, so a far sample is rejected near the top of its tree. That bound is on
/// the unsigned distance, which equals the signed one while every sample is outside the object:
/// in a closing, the open hand was tested ([`HandModel::any_inside`]) and no step moves a sample
/// farther than the smallest distance, so none crosses the surface — unless an earlier group's
/// push moved the object onto the fingers still open (then `bounded` is false).
fn nearer_than(
    object: &ObjectModel,
    p: &Vector3<f64>,
    best: f64,
    hint: Option<u32>,
    bounded: bool,
) -> Option<(f64, Option<u32>)> {
    if !bounded || !matches!(object.shape, crate::geometry::Shape::Mesh(_)) {
        let d = object.signed_distance_value(p);
        return (d < best).then_some((d, hint));
    }
    let (d, _, token) = object.signed_distance_within(p, best, hint)?;
    (d < best).then_some((d, token.or(hint)))
}

/// The mesh's bounding box, for [`box_gap`].
fn mesh_bounds(object: &ObjectModel) -> Option<(Vector3<f64>, Vector3<f64>)> {
    match &object.shape {
        crate::geometry::Shape::Mesh(m) => Some(m.bounds()),
        _ => None,
    }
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
        // The finger–finger distances read the robot's collision bodies: built here, once (this
        // also reports a collision mesh that cannot be read).
        robot.collision_bodies()?;
        let samples: Vec<Vec<Vector3<f64>>> = robot
            .links
            .iter()
            .map(|l| l.collisions.iter().flat_map(|g| sample_shape(&g.shape, &g.origin, spacing)).collect())
            .collect();
        let speed = fingers.iter().map(|f| Self::speed_bound(&robot, f, &q_open, &q_closed, &samples)).collect();
        let bounds = samples.iter().map(|ss| crate::math::bounding_sphere(ss)).collect();
        let groups = Self::coupled_groups(&robot, &fingers);
        let translates = fingers
            .iter()
            .map(|f| {
                let (root, rest) = f.joints.split_first().expect("a finger has its root joint");
                robot.joints[*root].kind == crate::robot::JointKind::Prismatic
                    && rest.iter().all(|&k| q_open[k] == q_closed[k])
            })
            .collect();
        let (open, shut) = (
            robot.forward_from(palm, &Pose::identity(), &q_open),
            robot.forward_from(palm, &Pose::identity(), &q_closed),
        );
        let stroke = groups
            .iter()
            .map(|g| {
                g.iter()
                    .flat_map(|&f| fingers[f].links.iter())
                    .filter_map(|&l| Some((l, open[l]?, shut[l]?)))
                    .flat_map(|(l, a, b)| {
                        samples[l].iter().map(move |s| ((a * Point3::from(*s)) - (b * Point3::from(*s))).norm())
                    })
                    .fold(0.0, f64::max)
            })
            .collect();
        let mut hand = Self {
            robot,
            palm,
            fingers,
            q_open,
            q_closed,
            samples,
            hand_links,
            speed,
            bounds,
            open_touching: vec![],
            groups,
            stroke,
            opening: f64::INFINITY,
            translates,
        };
        let mut gaps = Vec::new();
        for f in 0..hand.fingers.len() {
            for g in f + 1..hand.fingers.len() {
                let d = hand.finger_distance(f, g, &open, &open);
                if d <= 1e-4 {
                    hand.open_touching.push((f, g));
                }
                gaps.push(d);
            }
        }
        hand.opening = gaps.into_iter().reduce(f64::max).unwrap_or(f64::INFINITY);
        Ok(hand)
    }

    /// Fingers joined when a joint of one mimics a joint of another (transitively), each group in
    /// finger order, the groups ordered by their first finger.
    fn coupled_groups(robot: &RobotModel, fingers: &[Finger]) -> Vec<Vec<usize>> {
        let owner = |j: usize| fingers.iter().position(|f| f.joints.contains(&j));
        let mut root: Vec<usize> = (0..fingers.len()).collect();
        fn find(root: &mut [usize], mut i: usize) -> usize {
            while root[i] != i {
                root[i] = root[root[i]];
                i = root[i];
            }
            i
        }
        for (f, finger) in fingers.iter().enumerate() {
            for &j in &finger.joints {
                if let Some(g) = robot.joints[j].mimic.and_then(|(m, _, _)| owner(m)) {
                    let (a, b) = (find(&mut root, f), find(&mut root, g));
                    root[a.max(b)] = a.min(b);
                }
            }
        }
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for f in 0..fingers.len() {
            let r = find(&mut root, f);
            match groups.iter_mut().find(|g| find(&mut root, g[0]) == r) {
                Some(g) => g.push(f),
                None => groups.push(vec![f]),
            }
        }
        groups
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

    /// Surface samples of link `l`'s collision shapes (link frame).
    pub fn link_samples(&self, l: usize) -> &[Vector3<f64>] {
        &self.samples[l]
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
    /// `within` of the object's surface (or inside it). `outside`: no sample is deeper inside
    /// than `within` (see [`Self::contacts_of`]), so a mesh's search is bounded by `within` and a
    /// far sample is rejected near the top of its tree.
    fn signed_samples(
        &self,
        links: &[usize],
        poses: &[Option<Pose>],
        object: &ObjectModel,
        object_pose: &Pose,
        within: f64,
        outside: bool,
    ) -> Vec<(f64, Vector3<f64>, Vector3<f64>)> {
        let mut out = Vec::new();
        let bounds = mesh_bounds(object);
        for &l in links {
            let Some(lp) = poses[l] else { continue };
            let (rot, t) = link_to_object(&lp, object_pose);
            let mut hint = None;
            for s in &self.samples[l] {
                let local = rot * s + t;
                // The closest point (and its normal) only for the samples near enough to count
                // (one query for a mesh; the closed form first for the primitives). Unless
                // `outside`, a sample deep inside counts too (a pusher turning into the object),
                // so a mesh's search is not bounded.
                if box_gap(&bounds, &local) > within {
                    continue;
                }
                let (d, sp) = match &object.shape {
                    crate::geometry::Shape::Mesh(_) if outside => {
                        let Some((d, sp, token)) = object.signed_distance_within(&local, within, hint) else {
                            continue;
                        };
                        hint = token.or(hint);
                        (d, sp)
                    }
                    crate::geometry::Shape::Mesh(_) => object.signed_distance(&local),
                    _ if object.signed_distance_value(&local) > within => continue,
                    _ => object.signed_distance(&local),
                };
                if d > within {
                    continue;
                }
                out.push((d, (object_pose * Point3::from(sp.point)).coords, object_pose.rotation * sp.normal));
            }
        }
        out
    }

    /// The gap between the bounding sphere of link `l`'s samples (the link at `lp`) and the
    /// object's bounding sphere: no sample of the link is nearer the object than that.
    fn sphere_gap(&self, l: usize, lp: &Pose, object: &ObjectModel, object_pose: &Pose) -> f64 {
        let (c, r) = self.bounds[l];
        ((lp * Point3::from(c)).coords - object_pose.translation.vector).norm() - object.shape.bounding_radius() - r
    }

    /// The object's convex parts placed at `object_pose`, for a mesh object
    /// ([`crate::robot::collision::mesh_parts`]); `None` for the primitives.
    fn parts_target(object: &ObjectModel, object_pose: &Pose) -> Option<crate::robot::collision::Target> {
        use crate::robot::collision::{object_shape, Target};
        mesh_bounds(object)?;
        let shape = object_shape(object);
        shape.as_compound().is_some().then(|| Target::new(object, &shape, object_pose))
    }

    /// A lower bound on the signed distance of link `l`'s samples (at `lp`) when it exceeds
    /// `margin`: the distance from the link's collision shapes to the object's convex parts,
    /// provided the centre of its samples is outside the object. The samples lie in the shapes
    /// and the parts contain the object's surface, so a sample outside is no nearer; a sample
    /// inside would put the link across the surface (touching the parts) or wholly inside (its
    /// centre inside). `None`: the samples must be visited.
    fn parts_bound(
        &self,
        l: usize,
        lp: &Pose,
        object: &ObjectModel,
        object_pose: &Pose,
        parts: &crate::robot::collision::Target,
        margin: f64,
    ) -> Option<f64> {
        use crate::robot::collision::{min_distance, Placed};
        let placed: Vec<Placed> = self.link_bodies(l).iter().map(|b| Placed::new(b, lp)).collect();
        let lower = min_distance(&placed, parts, 0.0);
        if lower <= margin {
            return None;
        }
        let centre = object_pose.inverse_transform_point(&(lp * Point3::from(self.bounds[l].0))).coords;
        // Outside the mesh's bounding box is outside the object, without a search.
        (box_gap(&mesh_bounds(object), &centre) > 0.0 || object.signed_distance_value(&centre) > 0.0).then_some(lower)
    }

    /// Whether a sample of `links` is inside the object; a link whose samples' bounding sphere
    /// does not reach the object's, or which is clear of a mesh object's convex parts, is
    /// skipped, and the first sample inside ends the search.
    fn any_inside(&self, links: &[usize], poses: &[Option<Pose>], object: &ObjectModel, object_pose: &Pose) -> bool {
        let bounds = mesh_bounds(object);
        let parts = Self::parts_target(object, object_pose);
        links.iter().filter_map(|&l| poses[l].map(|p| (l, p))).any(|(l, lp)| {
            if self.sphere_gap(l, &lp, object, object_pose) > 0.0 {
                return false;
            }
            // A link clear of a mesh object's convex parts, its centre outside, has no sample
            // inside (the reasoning of `parts_bound`).
            if parts.as_ref().is_some_and(|p| self.parts_bound(l, &lp, object, object_pose, p, 0.0).is_some()) {
                return false;
            }
            let (rot, t) = link_to_object(&lp, object_pose);
            self.samples[l].iter().any(|s| {
                let p = rot * s + t;
                box_gap(&bounds, &p) == 0.0 && object.signed_distance_value(&p) < 0.0
            })
        })
    }

    /// Smallest signed distance of the samples of `links`, exact up to `exact_below`; a link whose
    /// samples' bounding sphere is farther from the object's bounding sphere than the best so far
    /// is skipped (its samples cannot be nearer). For a mesh object, a link farther than
    /// `exact_below` from the object's convex parts counts at that lower bound
    /// ([`Self::parts_bound`]) and its samples are not visited.
    fn min_signed_distance(
        &self,
        links: &[usize],
        poses: &[Option<Pose>],
        object: &ObjectModel,
        object_pose: &Pose,
        exact_below: f64,
        bounded: bool,
    ) -> f64 {
        let bounds = mesh_bounds(object);
        let parts = Self::parts_target(object, object_pose);
        let mut best = f64::INFINITY;
        for &l in links {
            let Some(lp) = poses[l] else { continue };
            if self.sphere_gap(l, &lp, object, object_pose) >= best {
                continue;
            }
            let (rot, t) = link_to_object(&lp, object_pose);
            if bounds.is_none() {
                best = best.min(min_over(&self.samples[l], |s| object.signed_distance_value(&(rot * s + t))));
                continue;
            }
            if let Some(lower) =
                parts.as_ref().and_then(|p| self.parts_bound(l, &lp, object, object_pose, p, exact_below))
            {
                best = best.min(lower);
                continue;
            }
            // A mesh: the exact distance only where the bounding box could make it the smallest,
            // searched within the best so far (see `nearer_than`).
            let mut hint = None;
            for s in &self.samples[l] {
                let p = rot * s + t;
                if box_gap(&bounds, &p) < best {
                    if let Some((d, token)) = nearer_than(object, &p, best, hint, bounded) {
                        best = best.min(d);
                        hint = token;
                    }
                }
            }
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

    /// Configuration with the fingers of `moving` at `t`, the others at their stopping
    /// parameters `stops`.
    fn config_group(&self, moving: &[usize], t: f64, stops: &[f64]) -> Vec<f64> {
        let mut q = self.q_open.clone();
        for (g, finger) in self.fingers.iter().enumerate() {
            let tg = if moving.contains(&g) { t } else { stops[g] };
            for &j in &finger.joints {
                q[j] = self.q_open[j] + tg * (self.q_closed[j] - self.q_open[j]);
            }
        }
        q
    }

    /// The groups of fingers that move together (joints tied by `<mimic>` across fingers); a
    /// finger alone in its group closes independently.
    pub fn groups(&self) -> &[Vec<usize>] {
        &self.groups
    }

    /// The stroke of group `g`: the largest travel of a point of its fingers from open to closed
    /// (m).
    pub fn stroke(&self, g: usize) -> f64 {
        self.stroke[g]
    }

    /// The widest gap between two fingers of the open hand (exact distance between their
    /// collision shapes, m; ∞ for a one-finger hand).
    pub fn opening(&self) -> f64 {
        self.opening
    }

    /// A warning when even the object's narrowest width (twice its smallest half extent along
    /// its main axes) does not fit between the open fingers. Definite for sliding (prismatic)
    /// fingers; fingers that curl reach beyond the gap between their open shapes (often measured
    /// at their bases), so for them it says the object may not fit.
    pub fn opening_warning(&self, object: &ObjectModel) -> Option<String> {
        use crate::robot::JointKind;
        let width = 2.0 * object.shape.half_extents().min();
        let sliding =
            self.fingers.iter().flat_map(|f| &f.joints).all(|&j| {
                self.q_open[j] == self.q_closed[j] || matches!(self.robot.joints[j].kind, JointKind::Prismatic)
            });
        (width >= self.opening).then(|| {
            let (w, o) = (width * 1e3, self.opening * 1e3);
            if sliding {
                format!("the object's narrowest width ({w:.1} mm) does not fit the hand's opening ({o:.1} mm): no grasp can close on it")
            } else {
                format!(
                    "the object's narrowest width ({w:.1} mm) is wider than the gap between the open fingers ({o:.1} mm): it may not fit (curling fingers can close on an object beyond that gap)"
                )
            }
        })
    }

    /// The contacts of finger `f` at link poses `poses` with the object at `object_pose`.
    /// `outside`: every sample of the finger is outside the object, or within the contact
    /// tolerance of its surface — true where the finger was advanced conservatively onto an
    /// object that no earlier group moved, and for a pusher that translates rigidly with the
    /// object it pushes (their relative placement is the one at its touch); a pusher that turns
    /// may reach into the object.
    fn contacts_of(
        &self,
        f: usize,
        poses: &[Option<Pose>],
        object: &ObjectModel,
        object_pose: &Pose,
        params: &HandParams,
        outside: bool,
    ) -> Vec<Contact> {
        let tolerance = params.contact_tolerance_m;
        let mut near = self.signed_samples(&self.fingers[f].links, poses, object, object_pose, tolerance, outside);
        near.retain(|s| s.0 <= tolerance);
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        spread_out(&near, params.max_contacts_per_finger)
            .iter()
            .filter_map(|(_, p, n)| Unit::try_new(-*n, 1e-9).map(|normal| Contact { point: *p, normal }))
            .collect()
    }

    /// The sample of finger `f`'s links nearest the object (link index, sample in the link frame);
    /// `bounded` as in [`nearer_than`].
    fn deepest_sample(
        &self,
        f: usize,
        poses: &[Option<Pose>],
        object: &ObjectModel,
        object_pose: &Pose,
        bounded: bool,
    ) -> Option<(usize, Vector3<f64>)> {
        let mut best: Option<(f64, usize, Vector3<f64>)> = None;
        let bounds = mesh_bounds(object);
        for &l in &self.fingers[f].links {
            let Some(lp) = poses[l] else { continue };
            let mut hint = None;
            for s in &self.samples[l] {
                let local = object_pose.inverse_transform_point(&(lp * Point3::from(*s))).coords;
                let bound = best.map_or(f64::INFINITY, |b| b.0);
                if box_gap(&bounds, &local) >= bound {
                    continue;
                }
                if let Some((d, token)) = nearer_than(object, &local, bound, hint, bounded) {
                    best = Some((d, l, *s));
                    hint = token;
                }
            }
        }
        best.map(|(_, l, s)| (l, s))
    }

    /// Closes one finger that moves on its own (the other fingers stand at `stops`) until it
    /// touches the object or another finger: its stopping parameter and what it touched
    /// (`Some(None)` the object, `Some(Some(g))` finger g, `None` nothing). `bounded`: no earlier
    /// group pushed the object (see [`nearer_than`]).
    #[allow(clippy::too_many_arguments)]
    fn close_alone(
        &self,
        f: usize,
        hand_pose: &Pose,
        object: &ObjectModel,
        object_pose: &Pose,
        stops: &[f64],
        params: &HandParams,
        bounded: bool,
    ) -> Option<(f64, Option<usize>)> {
        // Conservative advancement: no sample moves faster than `speed` (m per unit of t), so
        // with the smallest signed distance d nothing can reach the surface before t + d/speed.
        let speed = self.speed[f].max(1e-12);
        let mut t = 0.0;
        // The other fingers stand still while this one closes, so the gap to them shrinks at
        // most at `speed`: the exact distance is recomputed only when that bound could limit
        // the step.
        let mut finger_gap: Option<(f64, f64, Option<usize>)> = None;
        for _ in 0..params.closing_steps {
            let poses = self.robot.forward_from(self.palm, hand_pose, &self.config_group(&[f], t, stops));
            let d_obj = self.min_signed_distance(
                &self.fingers[f].links,
                &poses,
                object,
                object_pose,
                params.contact_precision_m,
                bounded,
            );
            let bound = finger_gap.map_or(f64::NEG_INFINITY, |(t0, d0, _)| d0 - speed * (t - t0));
            if bound < d_obj {
                let (d, g) = self.nearest_finger(f, &poses);
                finger_gap = Some((t, d, g));
            }
            let (t0, d0, g) = finger_gap.expect("set above");
            let d_ff = d0 - speed * (t - t0);
            let (d, other) = if d_ff < d_obj { (d_ff, g) } else { (d_obj, None) };
            if d <= params.contact_precision_m {
                return Some((t, other));
            }
            if t >= 1.0 {
                return None;
            }
            t = (t + d / speed).min(1.0);
        }
        None
    }

    /// Closes a group of coupled fingers together (one parameter t for all): the first to touch
    /// pushes the object — which then translates with that finger's touching point — until a
    /// second touches and the object is clamped, the whole group stopping there. Fills the
    /// group's entries of `fingers` and `stops`; returns where the object ended and how far it
    /// was pushed.
    #[allow(clippy::too_many_arguments)]
    fn close_coupled(
        &self,
        group: &[usize],
        hand_pose: &Pose,
        object: &ObjectModel,
        object_pose: &Pose,
        stops: &mut [f64],
        fingers: &mut [Option<FingerContact>],
        params: &HandParams,
        max_push: f64,
        bounded: bool,
    ) -> (Pose, f64) {
        let speed_of = |f: usize| self.speed[f].max(1e-12);
        let mut touched: Vec<Option<(f64, Option<usize>)>> = vec![None; group.len()];
        // The pushing finger: its member index, link, sample (link frame) and that point's world
        // position when it touched.
        let mut pusher: Option<(usize, usize, Vector3<f64>, Vector3<f64>)> = None;
        let mut obj = *object_pose;
        let mut push = 0.0;
        let mut t = 0.0;
        // Per member, lower bounds on its distance to the object and to the other fingers, each
        // as (t0, d0): exact at t0, shrinking at most at `obj_rate` / `ff_rate` per unit of t. Only
        // the bound that limits the step is made exact, so a finger far from everything is not
        // measured at every step.
        let mut obj_gap: Vec<Option<(f64, f64)>> = vec![None; group.len()];
        let mut finger_gap: Vec<Option<(f64, f64, Option<usize>)>> = vec![None; group.len()];
        let fastest = group.iter().map(|&f| speed_of(f)).fold(0.0, f64::max);
        let steps = params.closing_steps * (group.len() + 1);
        for _ in 0..steps {
            let poses = self.robot.forward_from(self.palm, hand_pose, &self.config_group(group, t, stops));
            if let Some((_, l, s, at)) = pusher {
                let now = (poses[l].expect("a finger link") * Point3::from(s)).coords;
                push = (now - at).norm();
                obj = Pose::from_parts((now - at + object_pose.translation.vector).into(), object_pose.rotation);
                if push > max_push {
                    break;
                }
            }
            // The object moves at most at the pusher's speed towards a finger; fingers approach
            // each other at most at the sum of their speeds.
            let pushing = pusher.map_or(0.0, |p| speed_of(group[p.0]));
            let obj_rate = |f: usize| speed_of(f) + pushing;
            let ff_rate = |f: usize| speed_of(f) + fastest;
            // The member whose bound allows the smallest step, with that bound exact at t.
            let limiting = loop {
                let mut best: Option<(f64, usize, bool)> = None;
                for (m, &f) in group.iter().enumerate().filter(|(m, _)| touched[*m].is_none()) {
                    let bo = obj_gap[m].map_or(f64::NEG_INFINITY, |(t0, d0)| d0 - obj_rate(f) * (t - t0));
                    let bf = finger_gap[m].map_or(f64::NEG_INFINITY, |(t0, d0, _)| d0 - ff_rate(f) * (t - t0));
                    for (time, to_finger) in [(bo / obj_rate(f), false), (bf / ff_rate(f), true)] {
                        if best.is_none_or(|b| time < b.0) {
                            best = Some((time, m, to_finger));
                        }
                    }
                }
                let Some((_, m, to_finger)) = best else { break None };
                let f = group[m];
                if to_finger {
                    if finger_gap[m].is_some_and(|g| g.0 == t) {
                        let (_, d, g) = finger_gap[m].expect("checked");
                        break Some((m, d, g, ff_rate(f)));
                    }
                    let (d, g) = self.nearest_finger(f, &poses);
                    finger_gap[m] = Some((t, d, g));
                } else {
                    if obj_gap[m].is_some_and(|g| g.0 == t) {
                        break Some((m, obj_gap[m].expect("checked").1, None, obj_rate(f)));
                    }
                    let d = self.min_signed_distance(
                        &self.fingers[f].links,
                        &poses,
                        object,
                        &obj,
                        params.contact_precision_m,
                        bounded,
                    );
                    obj_gap[m] = Some((t, d));
                }
            };
            let Some((m, d, other, rate)) = limiting else { break };
            if d <= params.contact_precision_m {
                touched[m] = Some((t, other));
                // Two fingers of the group meeting stop each other.
                if let Some(k) = other.and_then(|g| group.iter().position(|&f| f == g)) {
                    touched[k] = touched[k].or(Some((t, Some(group[m]))));
                }
                if other.is_none() && pusher.is_none() {
                    if let Some((l, s)) = self.deepest_sample(group[m], &poses, object, &obj, bounded) {
                        let at = (poses[l].expect("a finger link") * Point3::from(s)).coords;
                        pusher = Some((m, l, s, at));
                        // The object starts moving: the object bounds no longer hold.
                        obj_gap.iter_mut().for_each(|g| *g = None);
                    }
                }
                let on_object = touched.iter().flatten().filter(|h| h.1.is_none()).count();
                let stopped = touched.iter().flatten().any(|h| h.1.is_some());
                if on_object >= 2 || stopped || touched.iter().all(|h| h.is_some()) {
                    break;
                }
                continue;
            }
            if t >= 1.0 {
                break;
            }
            t = (t + d / rate).min(1.0);
        }
        for &f in group {
            stops[f] = t;
        }
        let poses = self.robot.forward_from(self.palm, hand_pose, &self.config_group(group, t, stops));
        for (m, &f) in group.iter().enumerate() {
            fingers[f] = touched[m].map(|(tm, other)| FingerContact {
                t: tm,
                contacts: if other.is_none() {
                    let outside = bounded && pusher.is_none_or(|p| p.0 != m || self.translates[f]);
                    self.contacts_of(f, &poses, object, &obj, params, outside)
                } else {
                    vec![]
                },
                touched_finger: other,
            });
        }
        (obj, push)
    }

    /// Closes the hand placed at `hand_pose` (pose of the palm link) on `object` at `object_pose`.
    pub fn close(
        &self,
        hand_pose: &Pose,
        object: &ObjectModel,
        object_pose: &Pose,
        params: &HandParams,
    ) -> Result<GraspOutcome, ParamError> {
        self.close_with(hand_pose, object, object_pose, params, false)
    }

    /// [`Self::close`]; with `verdict_only`, the same success and reason, the force-closure test
    /// stopped at its first certificate ([`force_closure_with`]), so the outcome's margin is a
    /// lower bound. The grasp ranking's closings, which keep only the verdicts, use it.
    pub fn close_with(
        &self,
        hand_pose: &Pose,
        object: &ObjectModel,
        object_pose: &Pose,
        params: &HandParams,
        verdict_only: bool,
    ) -> Result<GraspOutcome, ParamError> {
        params.validate()?;
        let n = self.fingers.len();
        let fail =
            |reason: String, fingers: Vec<Option<FingerContact>>, obj: Pose, push: f64, stops: &[f64]| GraspOutcome {
                success: false,
                reason: Some(reason),
                fingers,
                force_closure: None,
                object_pose: obj,
                push_m: push,
                q_final: self.config_group(&[], 0.0, stops),
            };
        let open_poses = self.robot.forward_from(self.palm, hand_pose, &self.q_open);
        if self.any_inside(&self.hand_links, &open_poses, object, object_pose) {
            return Ok(fail(
                "the open hand interpenetrates the object".into(),
                vec![None; n],
                *object_pose,
                0.0,
                &vec![0.0; n],
            ));
        }
        let mut fingers: Vec<Option<FingerContact>> = vec![None; n];
        let mut stops = vec![0.0; n];
        let mut obj = *object_pose;
        let mut push = 0.0;
        // One contact parameter per unit that moves on its own (a finger alone; a coupled group, at
        // its clamp): the paper's simultaneity test compares them.
        let mut unit_ts = Vec::new();
        for (g, group) in self.groups.iter().enumerate() {
            if let [f] = group[..] {
                let hit = self.close_alone(f, hand_pose, object, &obj, &stops, params, push == 0.0);
                stops[f] = hit.map_or(1.0, |h| h.0);
                fingers[f] = hit.map(|(t, other)| {
                    let contacts = if other.is_none() {
                        let poses = self.robot.forward_from(self.palm, hand_pose, &self.config_group(&[f], t, &stops));
                        self.contacts_of(f, &poses, object, &obj, params, push == 0.0)
                    } else {
                        vec![]
                    };
                    FingerContact { t, contacts, touched_finger: other }
                });
                if let Some(c) = &fingers[f] {
                    unit_ts.push(c.t);
                }
                continue;
            }
            let max_push = params.max_push_m.unwrap_or(0.1 * self.stroke[g]);
            let (moved, p) = self.close_coupled(
                group,
                hand_pose,
                object,
                &obj,
                &mut stops,
                &mut fingers,
                params,
                max_push,
                push == 0.0,
            );
            if p > max_push {
                let names: Vec<String> = group.iter().map(|&f| format!("`{}`", self.fingers[f].name)).collect();
                return Ok(fail(
                    format!(
                        "the coupled fingers {} pushed the object {:.1} mm (> max_push_m {:.1} mm) before all touched",
                        names.join(" and "),
                        p * 1e3,
                        max_push * 1e3
                    ),
                    fingers,
                    moved,
                    push + p,
                    &stops,
                ));
            }
            obj = moved;
            push += p;
            if let Some(t) = group.iter().filter_map(|&f| fingers[f].as_ref()).map(|c| c.t).reduce(f64::max) {
                unit_ts.push(t);
            }
        }
        let spread = unit_ts.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - unit_ts.iter().copied().fold(f64::INFINITY, f64::min);
        let met =
            fingers.iter().enumerate().find_map(|(f, c)| c.as_ref().and_then(|c| c.touched_finger).map(|g| (f, g)));
        let failure = if let Some(f) = fingers.iter().position(|c| c.is_none()) {
            Some(format!("finger `{}` closed without touching the object", self.fingers[f].name))
        } else if let Some((f, g)) = met {
            let (a, b) = (&self.fingers[f].name, &self.fingers[g].name);
            Some(format!("finger `{a}` closed without touching the object: it met finger `{b}` first"))
        } else if spread > params.max_contact_spread {
            Some(format!("contact parameters differ by {spread:.3} > {}", params.max_contact_spread))
        } else {
            None
        };
        if let Some(reason) = failure {
            return Ok(fail(reason, fingers, obj, push, &stops));
        }
        let contacts: Vec<Contact> = fingers.iter().flatten().flat_map(|c| c.contacts.iter().copied()).collect();
        let fc = force_closure_with(&contacts, &obj.translation.vector, &params.force_closure, verdict_only)?;
        let closed = fc.closed;
        Ok(GraspOutcome {
            success: closed,
            reason: (!closed).then(|| "the contacts are not force-closed".into()),
            fingers,
            force_closure: Some(fc),
            object_pose: obj,
            push_m: push,
            q_final: self.config_group(&[], 0.0, &stops),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pose;
    use nalgebra::UnitQuaternion;
    use rand::{Rng, SeedableRng};

    /// The contacts' search bounded by the tolerance ([`HandModel::contacts_of`] with `outside`)
    /// finds what the unbounded one finds where its premise holds: the Panda's coupled, sliding
    /// fingers closing on the bundled mug (a closed mesh, normals outward) from the ranking's 144
    /// candidates, the mug moved up to 1 cm and 10° from where they were built.
    #[test]
    fn the_bounded_contact_search_finds_the_unbounded_ones_contacts() {
        let scene =
            crate::scene::Scene::load(&std::path::Path::new(crate::ROOT).join("scenes/panda_mug.toml")).unwrap();
        let (setup, object, params) = (&scene.grasp_setup, &scene.model, &scene.file.grasp);
        let hand = &setup.hand;
        assert!(hand.translates.iter().all(|&t| t), "the Panda's fingers slide");
        let candidates = crate::grasp::ranking::candidates_around(setup, object, &scene.true_pose, params);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (mut fingers, mut contacts) = (0, 0);
        for c in &candidates {
            for _ in 0..3 {
                let dt = Vector3::from_fn(|_, _| rng.random_range(-0.01..0.01));
                let axis = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                let turn =
                    UnitQuaternion::from_scaled_axis(axis.normalize() * rng.random_range(0.0..10f64.to_radians()));
                let truth = scene.true_pose;
                let object_pose = pose(truth.translation.vector + dt, turn * truth.rotation);
                let out = hand.close(&c.pose, object, &object_pose, &params.hand).unwrap();
                let poses = hand.robot.forward_from(hand.palm, &c.pose, &out.q_final);
                for (f, fc) in out.fingers.iter().enumerate() {
                    let Some(fc) = fc.as_ref().filter(|fc| fc.touched_finger.is_none()) else { continue };
                    let bounded = hand.contacts_of(f, &poses, object, &out.object_pose, &params.hand, true);
                    let full = hand.contacts_of(f, &poses, object, &out.object_pose, &params.hand, false);
                    assert_eq!(bounded, full, "candidate {c:?}, finger {f}");
                    assert_eq!(bounded, fc.contacts);
                    fingers += 1;
                    contacts += bounded.len();
                }
            }
        }
        assert!(fingers > 100 && contacts > 300, "{fingers} fingers touched, {contacts} contacts");
    }
}
