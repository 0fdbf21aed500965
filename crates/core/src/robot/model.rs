//! The kinematic tree of a URDF robot (read with urdf-rs).
//!
//! How it works: links and joints are indexed; every link but the root has exactly one parent
//! joint (a URDF with a link reached twice, a loop, or no root is rejected, naming the element).
//! Joints are kept in topological order, so forward kinematics is one pass: the pose of a child
//! link is `parent · origin · motion(q)`, with motion a rotation about the joint axis (revolute,
//! continuous) or a translation along it (prismatic). Mimic joints (coupled finger phalanges)
//! follow `q = multiplier · q_master + offset`. A [`Chain`] is the joint path from a base link to a
//! tip link; its geometric Jacobian stacks, per actuated joint, `[z × (p_tip − p_j); z]` for a
//! revolute joint and `[z; 0]` for a prismatic one (world frame), with mimic joints folded into
//! their master's column. An axis is read only for revolute, continuous and prismatic joints
//! (published URDFs often write `<axis xyz="0 0 0"/>` on fixed joints). Mesh URIs are resolved by
//! [`MeshSearch`] (`search`).

use super::collision::{link_bodies, Body};
pub use super::search::MeshSearch;
pub use super::shape::{GeometrySpec, ShapeSpec};
use crate::math::Pose;
use nalgebra::{Isometry3, Matrix6xX, Translation3, Unit, UnitQuaternion, Vector3};
use serde::Serialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The motion a joint allows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

/// A joint of the tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    /// Parent and child link indices.
    pub parent: usize,
    pub child: usize,
    /// Pose of the joint frame in the parent link frame.
    pub origin: Pose,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Limits (rad or m); ±∞ for continuous joints.
    pub lower: f64,
    pub upper: f64,
    /// Master joint index, multiplier and offset of a mimic joint.
    pub mimic: Option<(usize, f64, f64)>,
}

/// A link with its geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    pub name: String,
    pub visuals: Vec<GeometrySpec>,
    pub collisions: Vec<GeometrySpec>,
}

/// Why a URDF cannot be used. Every variant names the file and the element.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    #[error("{path}: cannot read the URDF: {detail}")]
    Read { path: PathBuf, detail: String },
    #[error("{path}: joint `{joint}` refers to the unknown link `{link}`")]
    UnknownLink { path: PathBuf, joint: String, link: String },
    #[error("{path}: link `{link}` is the child of two joints (`{first}` and `{second}`): a URDF must be a tree")]
    TwoParents { path: PathBuf, link: String, first: String, second: String },
    #[error("{path}: the joints form a loop through link `{link}`")]
    Loop { path: PathBuf, link: String },
    #[error("{path}: links `{first}` and `{second}` both have no parent joint: a robot is one tree")]
    SeveralRoots { path: PathBuf, first: String, second: String },
    #[error("{path}: the robot has no links")]
    Empty { path: PathBuf },
    #[error("{path}: joint `{joint}` has type {kind}, which posegrasp does not support (revolute, continuous, prismatic, fixed)")]
    UnsupportedJoint { path: PathBuf, joint: String, kind: String },
    #[error("{path}: joint `{joint}`: {detail}")]
    BadJoint { path: PathBuf, joint: String, detail: String },
    #[error("{path}: link `{link}`: mesh `{uri}` {detail}")]
    Mesh { path: PathBuf, link: String, uri: String, detail: String },
    #[error("no link named `{0}`")]
    NoSuchLink(String),
    #[error("no joint named `{0}`")]
    NoSuchJoint(String),
    #[error("link `{tip}` is not below link `{base}`")]
    NotAChain { base: String, tip: String },
}

/// A robot: links, joints in topological order, and the actuated degrees of freedom.
#[derive(Debug, Clone)]
pub struct RobotModel {
    pub name: String,
    pub links: Vec<Link>,
    /// Joints in topological order (a parent's joint before its children's).
    pub joints: Vec<Joint>,
    pub root: usize,
    /// Source file.
    pub path: PathBuf,
    /// What was read differently from the file (e.g. a link drawn with its collision meshes
    /// because its visual meshes were not found).
    pub warnings: Vec<String>,
    /// Every link's collision bodies, built on first use and shared by clones.
    bodies: std::sync::Arc<std::sync::OnceLock<Result<Vec<Vec<Body>>, BodyError>>>,
}

/// Why a link's collision element has no body: the link, the element and why.
#[derive(Debug, Clone)]
struct BodyError {
    link: usize,
    element: String,
    detail: String,
}

fn iso(p: &urdf_rs::Pose) -> Pose {
    let [x, y, z] = p.xyz.0;
    let [r, pi, yw] = p.rpy.0;
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(r, pi, yw))
}

impl RobotModel {
    /// Reads a URDF file; `package_path` lists the roots searched first for `package://name/…`
    /// meshes, then `ROS_PACKAGE_PATH`, `AMENT_PREFIX_PATH` and the URDF's directories.
    pub fn load(path: &Path, package_path: &[PathBuf]) -> Result<Self, RobotError> {
        Self::load_with(path, &MeshSearch::from_env(package_path))
    }

    /// Reads a URDF file, resolving meshes with `search`.
    pub fn load_with(path: &Path, search: &MeshSearch) -> Result<Self, RobotError> {
        let text =
            std::fs::read_to_string(path).map_err(|e| RobotError::Read { path: path.into(), detail: e.to_string() })?;
        Self::from_str_with(&text, path, search)
    }

    /// Parses URDF text; `path` names it in errors and resolves relative mesh paths (the ROS
    /// environment variables are not read: only `package_path` and the URDF's directories).
    pub fn from_str(text: &str, path: &Path, package_path: &[PathBuf]) -> Result<Self, RobotError> {
        Self::from_str_with(text, path, &MeshSearch { package_path: package_path.to_vec(), ..Default::default() })
    }

    /// Parses URDF text, resolving meshes with `search`; `path` names it in errors.
    pub fn from_str_with(text: &str, path: &Path, search: &MeshSearch) -> Result<Self, RobotError> {
        let urdf = urdf_rs::read_from_string(text)
            .map_err(|e| RobotError::Read { path: path.into(), detail: e.to_string() })?;
        let p = || path.to_path_buf();
        if urdf.links.is_empty() {
            return Err(RobotError::Empty { path: p() });
        }
        let dir = path.parent().unwrap_or(Path::new("."));
        let index: HashMap<&str, usize> = urdf.links.iter().enumerate().map(|(i, l)| (l.name.as_str(), i)).collect();
        let mut links = Vec::with_capacity(urdf.links.len());
        let mut drawn_from_collisions: Vec<(String, String)> = Vec::new();
        for l in &urdf.links {
            let conv = |g: &urdf_rs::Geometry, origin: &urdf_rs::Pose| -> Result<GeometrySpec, RobotError> {
                let shape = match g {
                    urdf_rs::Geometry::Box { size } => ShapeSpec::Box { size: size.0 },
                    urdf_rs::Geometry::Cylinder { radius, length } => {
                        ShapeSpec::Cylinder { radius: *radius, length: *length }
                    }
                    urdf_rs::Geometry::Capsule { radius, length } => {
                        ShapeSpec::Capsule { radius: *radius, length: *length }
                    }
                    urdf_rs::Geometry::Sphere { radius } => ShapeSpec::Sphere { radius: *radius },
                    urdf_rs::Geometry::Mesh { filename, scale } => ShapeSpec::Mesh {
                        path: search.resolve(filename, dir).map_err(|detail| RobotError::Mesh {
                            path: p(),
                            link: l.name.clone(),
                            uri: filename.clone(),
                            detail,
                        })?,
                        scale: scale.as_ref().map(|s| s.0).unwrap_or([1.0; 3]),
                    },
                };
                Ok(GeometrySpec { origin: iso(origin), shape })
            };
            let collisions: Vec<GeometrySpec> =
                l.collision.iter().map(|c| conv(&c.geometry, &c.origin)).collect::<Result<_, _>>()?;
            // A visual mesh that cannot be found is drawn with the link's collision shapes when it
            // has some (published robots often ship only their collision meshes); said as a warning.
            let visuals = match l.visual.iter().map(|v| conv(&v.geometry, &v.origin)).collect::<Result<Vec<_>, _>>() {
                Ok(v) => v,
                Err(RobotError::Mesh { uri, .. }) if !collisions.is_empty() => {
                    drawn_from_collisions.push((l.name.clone(), uri));
                    collisions.clone()
                }
                Err(e) => return Err(e),
            };
            links.push(Link { name: l.name.clone(), visuals, collisions });
        }
        let mut warnings = Vec::new();
        if let Some((link, uri)) = drawn_from_collisions.first() {
            warnings.push(format!(
                "{}: {} link(s) drawn with their collision shapes, their visual meshes not found (link `{link}`: `{uri}`{})",
                path.display(),
                drawn_from_collisions.len(),
                if drawn_from_collisions.len() > 1 { ", …" } else { "" }
            ));
        }
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        let mut joints = Vec::with_capacity(urdf.joints.len());
        for (ji, j) in urdf.joints.iter().enumerate() {
            let find = |name: &str| {
                index.get(name).copied().ok_or_else(|| RobotError::UnknownLink {
                    path: p(),
                    joint: j.name.clone(),
                    link: name.to_string(),
                })
            };
            let (parent, child) = (find(&j.parent.link)?, find(&j.child.link)?);
            if let Some(first) = parent_joint[child] {
                return Err(RobotError::TwoParents {
                    path: p(),
                    link: j.child.link.clone(),
                    first: urdf.joints[first].name.clone(),
                    second: j.name.clone(),
                });
            }
            parent_joint[child] = Some(ji);
            let kind = match j.joint_type {
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                ref other => {
                    return Err(RobotError::UnsupportedJoint {
                        path: p(),
                        joint: j.name.clone(),
                        kind: format!("{other:?}").to_lowercase(),
                    })
                }
            };
            // An axis means nothing for a fixed joint: published files often write a zero one.
            let axis = match kind {
                JointKind::Fixed => Unit::try_new(Vector3::from(j.axis.xyz.0), 1e-9).unwrap_or(Vector3::x_axis()),
                _ => {
                    let a = Vector3::from(j.axis.xyz.0);
                    Unit::try_new(a, 1e-9).filter(|_| a.iter().all(|c| c.is_finite())).ok_or_else(|| {
                        RobotError::BadJoint {
                            path: p(),
                            joint: j.name.clone(),
                            detail: format!(
                                "axis [{} {} {}] is zero or not finite (a revolute, continuous or prismatic joint needs a direction)",
                                a.x, a.y, a.z
                            ),
                        }
                    })?
                }
            };
            let (lower, upper) = match kind {
                JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
                JointKind::Fixed => (0.0, 0.0),
                _ => (j.limit.lower, j.limit.upper),
            };
            if kind != JointKind::Fixed
                && kind != JointKind::Continuous
                && (lower > upper || lower.is_nan() || upper.is_nan())
            {
                return Err(RobotError::BadJoint {
                    path: p(),
                    joint: j.name.clone(),
                    detail: format!("limit lower {lower} > upper {upper}"),
                });
            }
            joints.push(Joint {
                name: j.name.clone(),
                kind,
                parent,
                child,
                origin: iso(&j.origin),
                axis,
                lower,
                upper,
                mimic: None,
            });
        }
        // Mimic references (after all joints are known).
        let jindex: HashMap<&str, usize> = urdf.joints.iter().enumerate().map(|(i, j)| (j.name.as_str(), i)).collect();
        for (ji, j) in urdf.joints.iter().enumerate() {
            if let Some(m) = &j.mimic {
                let master = *jindex.get(m.joint.as_str()).ok_or_else(|| RobotError::BadJoint {
                    path: p(),
                    joint: j.name.clone(),
                    detail: format!("mimics the unknown joint `{}`", m.joint),
                })?;
                if urdf.joints[master].mimic.is_some() || master == ji {
                    return Err(RobotError::BadJoint {
                        path: p(),
                        joint: j.name.clone(),
                        detail: "mimics a mimic joint (chains of mimics are not supported)".into(),
                    });
                }
                joints[ji].mimic = Some((master, m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0)));
            }
        }
        let roots: Vec<usize> = (0..links.len()).filter(|&l| parent_joint[l].is_none()).collect();
        let Some(&root) = roots.first() else {
            return Err(RobotError::Loop { path: p(), link: links[0].name.clone() });
        };
        // Topological order from the root; links not reached are on a loop.
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
        for (ji, j) in joints.iter().enumerate() {
            children[j.parent].push(ji);
        }
        let mut order = Vec::with_capacity(joints.len());
        let mut reached = vec![false; links.len()];
        let mut stack = vec![root];
        reached[root] = true;
        if let Some(&r) = roots.get(1) {
            return Err(RobotError::SeveralRoots {
                path: p(),
                first: links[root].name.clone(),
                second: links[r].name.clone(),
            });
        }
        while let Some(l) = stack.pop() {
            for &ji in children[l].iter().rev() {
                let c = joints[ji].child;
                if reached[c] {
                    return Err(RobotError::Loop { path: p(), link: links[c].name.clone() });
                }
                reached[c] = true;
                order.push(ji);
                stack.push(c);
            }
        }
        if let Some(l) = (0..links.len()).find(|&l| !reached[l]) {
            return Err(RobotError::Loop { path: p(), link: links[l].name.clone() });
        }
        // Re-index joints in topological order.
        let remap: HashMap<usize, usize> = order.iter().enumerate().map(|(new, &old)| (old, new)).collect();
        let mut sorted: Vec<Joint> = order.iter().map(|&i| joints[i].clone()).collect();
        for j in &mut sorted {
            if let Some((m, k, o)) = j.mimic {
                j.mimic = Some((remap[&m], k, o));
            }
        }
        Ok(Self {
            name: urdf.name,
            links,
            joints: sorted,
            root,
            path: path.to_path_buf(),
            warnings,
            bodies: Default::default(),
        })
    }

    /// Every link's collision bodies in its frame (parry shapes; see `collision`), indexed like
    /// `links`. They are built on first use — each `<collision>` mesh read and hulled once per
    /// loaded robot — and shared by the model's clones, so the grasp set-up and every planning
    /// run take the same ones. An element that has no body is an error naming the file, the link
    /// and the element.
    pub fn collision_bodies(&self) -> Result<&[Vec<Body>], RobotError> {
        let built = self.bodies.get_or_init(|| {
            let mut all = Vec::with_capacity(self.links.len());
            for (i, l) in self.links.iter().enumerate() {
                let b = link_bodies(&l.collisions).map_err(|(g, detail)| BodyError {
                    link: i,
                    element: format!("{:?}", g.shape),
                    detail,
                })?;
                all.push(b);
            }
            Ok(all)
        });
        built.as_deref().map_err(|e| RobotError::Mesh {
            path: self.path.clone(),
            link: self.links.get(e.link).map(|l| l.name.clone()).unwrap_or_default(),
            uri: e.element.clone(),
            detail: e.detail.clone(),
        })
    }

    /// Index of a link by name.
    pub fn link_index(&self, name: &str) -> Result<usize, RobotError> {
        self.links.iter().position(|l| l.name == name).ok_or_else(|| RobotError::NoSuchLink(name.into()))
    }

    /// Index of a joint by name.
    pub fn joint_index(&self, name: &str) -> Result<usize, RobotError> {
        self.joints.iter().position(|j| j.name == name).ok_or_else(|| RobotError::NoSuchJoint(name.into()))
    }

    /// A configuration vector (one value per joint, 0 for fixed joints) with the named values set
    /// and mimic joints following their masters.
    pub fn configuration(&self, named: &[(String, f64)]) -> Result<Vec<f64>, RobotError> {
        let mut q = vec![0.0; self.joints.len()];
        for (n, v) in named {
            q[self.joint_index(n)?] = *v;
        }
        self.apply_mimic(&mut q);
        Ok(q)
    }

    /// Sets every mimic joint from its master.
    pub fn apply_mimic(&self, q: &mut [f64]) {
        for (i, j) in self.joints.iter().enumerate() {
            if let Some((m, k, o)) = j.mimic {
                q[i] = k * q[m] + o;
            }
        }
    }

    /// Pose of joint `j`'s motion in its parent frame for value `q`.
    fn motion(j: &Joint, q: f64) -> Pose {
        match j.kind {
            JointKind::Revolute | JointKind::Continuous => {
                Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&j.axis, q))
            }
            JointKind::Prismatic => {
                Isometry3::from_parts(Translation3::from(j.axis.into_inner() * q), UnitQuaternion::identity())
            }
            JointKind::Fixed => Isometry3::identity(),
        }
    }

    /// World pose of every link for configuration `q` (indexed like `joints`), the root at `base`.
    pub fn forward(&self, base: &Pose, q: &[f64]) -> Vec<Pose> {
        let mut poses = vec![Isometry3::identity(); self.links.len()];
        poses[self.root] = *base;
        for (i, j) in self.joints.iter().enumerate() {
            poses[j.child] = poses[j.parent] * j.origin * Self::motion(j, q[i]);
        }
        poses
    }

    /// World poses of the links in the subtree of link `root` (placed at `base`); other links are
    /// `None`.
    pub fn forward_from(&self, root: usize, base: &Pose, q: &[f64]) -> Vec<Option<Pose>> {
        let mut poses: Vec<Option<Pose>> = vec![None; self.links.len()];
        poses[root] = Some(*base);
        for (i, j) in self.joints.iter().enumerate() {
            if let Some(parent) = poses[j.parent] {
                poses[j.child] = Some(parent * j.origin * Self::motion(j, q[i]));
            }
        }
        poses
    }

    /// The joints of the subtree below link `root`, in topological order.
    pub fn subtree_joints(&self, root: usize) -> Vec<usize> {
        let mut inside = vec![false; self.links.len()];
        inside[root] = true;
        let mut out = Vec::new();
        for (i, j) in self.joints.iter().enumerate() {
            if inside[j.parent] {
                inside[j.child] = true;
                out.push(i);
            }
        }
        out
    }

    /// The farthest any point carried below joint `j` can be from the joint's origin, in every
    /// configuration: down each path of the subtree the joint offsets, then the link's own
    /// `radius` (the farthest of its points from its frame's origin). A bound on how far a point
    /// moves per radian of joint `j`.
    pub fn reach_below(&self, j: usize, radius: impl Fn(usize) -> f64) -> f64 {
        let mut reach: HashMap<usize, f64> = [(self.joints[j].child, 0.0)].into_iter().collect();
        for k in self.subtree_joints(self.joints[j].child) {
            let jk = &self.joints[k];
            let r = reach.get(&jk.parent).copied().unwrap_or(0.0) + jk.origin.translation.vector.norm();
            reach.insert(jk.child, r);
        }
        reach.iter().map(|(&l, &r)| r + radius(l)).fold(0.0, f64::max)
    }

    /// The joint whose child is `link` (`None` for the root).
    pub fn parent_joint(&self, link: usize) -> Option<usize> {
        self.joints.iter().position(|j| j.child == link)
    }

    /// The chain of joints from `base` to `tip`.
    pub fn chain(&self, base: &str, tip: &str) -> Result<Chain, RobotError> {
        let (b, t) = (self.link_index(base)?, self.link_index(tip)?);
        let mut path = Vec::new();
        let mut l = t;
        while l != b {
            let Some(ji) = self.parent_joint(l) else {
                return Err(RobotError::NotAChain { base: base.into(), tip: tip.into() });
            };
            path.push(ji);
            l = self.joints[ji].parent;
        }
        path.reverse();
        // Actuated joints: movable, not mimic (a mimic on the chain follows a master; if that
        // master is on the chain too its column includes the mimic's contribution).
        let mut dofs: Vec<usize> = Vec::new();
        for &ji in &path {
            let j = &self.joints[ji];
            if j.kind == JointKind::Fixed {
                continue;
            }
            let master = j.mimic.map(|m| m.0).unwrap_or(ji);
            if !dofs.contains(&master) {
                dofs.push(master);
            }
        }
        Ok(Chain { base: b, tip: t, joints: path, dofs })
    }
}

/// A path of joints from a base link to a tip link.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    pub base: usize,
    pub tip: usize,
    /// Joints along the path, base first.
    pub joints: Vec<usize>,
    /// Actuated joints (indices into the robot's joints) that move the tip, in chain order.
    pub dofs: Vec<usize>,
}

impl Chain {
    /// The chain's joint values (its actuated joints, in chain order) in a full configuration.
    pub fn values(&self, q: &[f64]) -> Vec<f64> {
        self.dofs.iter().map(|&d| q[d]).collect()
    }

    /// `base` (a full configuration) with the chain's joints set to `x`, mimic joints following.
    pub fn configuration(&self, robot: &RobotModel, base: &[f64], x: &[f64]) -> Vec<f64> {
        let mut q = base.to_vec();
        for (&d, &v) in self.dofs.iter().zip(x) {
            q[d] = v;
        }
        robot.apply_mimic(&mut q);
        q
    }

    /// World pose of the tip (with an extra `tool` offset in the tip frame).
    pub fn tip_pose(&self, robot: &RobotModel, base: &Pose, q: &[f64], tool: &Pose) -> Pose {
        robot.forward(base, q)[self.tip] * tool
    }

    /// Geometric Jacobian (6 × dofs; rows: linear velocity then angular velocity, world frame) of
    /// the tool point, and its pose.
    pub fn jacobian(&self, robot: &RobotModel, base: &Pose, q: &[f64], tool: &Pose) -> (Matrix6xX<f64>, Pose) {
        let poses = robot.forward(base, q);
        let tip = poses[self.tip] * tool;
        let p_tip = tip.translation.vector;
        let mut jac = Matrix6xX::zeros(self.dofs.len());
        for &ji in &self.joints {
            let j = &robot.joints[ji];
            if j.kind == JointKind::Fixed {
                continue;
            }
            let (master, gain) = match j.mimic {
                Some((m, k, _)) => (m, k),
                None => (ji, 1.0),
            };
            let Some(col) = self.dofs.iter().position(|&d| d == master) else { continue };
            let frame = poses[j.parent] * j.origin;
            let z = frame.rotation * j.axis.into_inner();
            let (lin, ang) = match j.kind {
                JointKind::Prismatic => (z, Vector3::zeros()),
                _ => (z.cross(&(p_tip - frame.translation.vector)), z),
            };
            for r in 0..3 {
                jac[(r, col)] += gain * lin[r];
                jac[(r + 3, col)] += gain * ang[r];
            }
        }
        (jac, tip)
    }
}
