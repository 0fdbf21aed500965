//! Scene files (`scenes/*.toml`): the object (shape or mesh, true pose, symmetries), the table,
//! the stereo cameras, and every stage's parameters, plus the seed that fixes every result.
//!
//! Parsing is strict (`deny_unknown_fields`: a misspelt key is an error, not a silent default) and
//! every value is validated; errors name the file, the field and the allowed range. Lengths are in
//! metres, angles in degrees. The world frame has z up. Relative paths (mesh, cloud) are resolved
//! against the scene file's directory.

use crate::analysis::AnalysisParams;
use crate::estimation::{IcpParams, ScalingSeriesParams};
use crate::geometry::{mesh_io, ObjectModel, Shape, Symmetry};
use crate::math::{pose, rotation_from_rpy_deg, Pose};
use crate::params::{finite_vec, in_range, in_range_open_low, ParamError};
use crate::perception::{Intrinsics, SensorParams, StereoRig};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub mod docs;
mod render;
mod views;
pub use render::{Backend, ParticleStyle, RenderSpec};
pub use views::{check_rig_position, moved_rig, resolve_view, SceneView, ViewSpec};

/// A scene file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Display name (default: the file stem).
    #[serde(default)]
    pub name: Option<String>,
    /// Seed of every random draw of the run.
    pub seed: u64,
    /// `[object]`: the object — its shape or mesh, size and true pose.
    pub object: ObjectSpec,
    /// `[table]`: the table the object stands on.
    #[serde(default)]
    pub table: TableSpec,
    /// `[cameras]`: the simulated stereo rig.
    #[serde(default)]
    pub cameras: CameraSpec,
    /// `[sensor]`: how the point cloud is made (simulated stereo, rendered images or a file).
    #[serde(default)]
    pub sensor: SensorParams,
    /// `[[views]]`: further measurement sets beside the `[cameras]` view — the rig moved to
    /// another pose, or a recorded cloud — all weighed in one distribution.
    #[serde(default)]
    pub views: Vec<ViewSpec>,
    /// `[filter]`: the Scaling Series particle filter (paper Alg. 1).
    #[serde(default)]
    pub filter: ScalingSeriesParams,
    /// `[analysis]`: the verdict (grasp, observe again, no fit) from the distribution.
    #[serde(default)]
    pub analysis: AnalysisParams,
    /// `[icp]`: the ICP baselines.
    #[serde(default)]
    pub icp: IcpParams,
    /// `[robot]`: the robot and the chain that places the hand.
    #[serde(default)]
    pub robot: RobotSpec,
    /// `[hand]`: the hand that closes on the object.
    #[serde(default)]
    pub hand: HandSpec,
    /// `[grasp]`: the grasp candidates, the closing simulation and Eq. 7's ranking.
    #[serde(default)]
    pub grasp: crate::grasp::GraspParams,
    /// `[planning]`: the reach (T-RRT on the Eq. 10 cost, and the RRT-Connect baseline).
    #[serde(default)]
    pub planning: crate::planning::PlanningParams,
    /// `[nbv]`: the candidate views and how the next best view is scored.
    #[serde(default)]
    pub nbv: crate::nbv::NbvParams,
    /// `[render]`: the figures `run` writes and the graphics backend.
    #[serde(default)]
    pub render: RenderSpec,
}

impl SceneFile {
    /// The smallest scene file the format accepts: a seed and an object; every other field at
    /// its default.
    pub const MINIMAL: &'static str =
        "seed = 0\n[object]\nshape = \"box\"\nsize = [0.04, 0.05, 0.1]\nposition = [0.3, 0.0, 0.05]\n";

    /// The defaults of every section that has them, as the file writes them (the object has
    /// none: it is the scene's; nor have the name and seed).
    pub fn section_defaults() -> serde_json::Value {
        let file: SceneFile = toml::from_str(Self::MINIMAL).expect("the minimal scene parses");
        let mut v = serde_json::to_value(&file).expect("a scene file is JSON");
        if let Some(m) = v.as_object_mut() {
            for k in ["name", "seed", "object"] {
                m.remove(k);
            }
        }
        v
    }
}

/// The bundled robot.
pub const DEFAULT_ROBOT: &str = concat!(env!("POSEGRASP_ROOT"), "/assets/robots/icub_upper_body.urdf");
/// The bundled parallel-jaw gripper.
pub const DEFAULT_GRIPPER: &str = concat!(env!("POSEGRASP_ROOT"), "/assets/robots/parallel_gripper.urdf");

/// `[robot]`: the robot, where it stands, and the chain that places the hand.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotSpec {
    /// URDF file (relative to the scene); default: the bundled iCub-like upper body.
    pub urdf: Option<String>,
    /// Roots searched for `package://` meshes.
    pub package_path: Vec<String>,
    /// Position of the robot's root link in the world (m).
    pub base_position: [f64; 3],
    /// Orientation of the robot's root link in the world (roll, pitch, yaw about the fixed x, y,
    /// z axes; degrees).
    pub base_rpy_deg: [f64; 3],
    /// First link of the chain moved by IK (torso + arm: 10 DoF by default).
    pub chain_base: String,
    /// Last link of that chain (the hand is mounted on it).
    pub chain_tip: String,
    /// Start configuration (joint name → value, rad or m); other joints 0.
    pub start: std::collections::BTreeMap<String, f64>,
}

impl Default for RobotSpec {
    fn default() -> Self {
        Self {
            urdf: None,
            package_path: vec![],
            // The waist 3 cm below the table top, 10 cm behind its front edge: the shoulders are
            // 14.5 cm above the table. (The robot's eye cameras are not the scene's [cameras].)
            base_position: [0.0, 0.0, -0.03],
            base_rpy_deg: [0.0; 3],
            chain_base: "base_link".into(),
            chain_tip: "r_hand".into(),
            start: [("r_shoulder_pitch", -0.8), ("r_shoulder_roll", 0.3), ("r_elbow", 1.2)]
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect(),
        }
    }
}

/// `[hand]`: which hand closes on the object and how.
///
/// The hand's *grasp frame* has its z axis along the approach (the direction in which the hand
/// moves towards the object) and its y axis along the closing direction; `approach_axis` and
/// `closing_axis` say which palm-frame axes those are. `centre_xy` and `palm_face_m` are given in
/// the grasp frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HandSpec {
    /// URDF of the hand (relative to the scene), `"robot"` for the robot's own hand below
    /// `palm_link`; default: the bundled parallel-jaw gripper mounted on the chain tip.
    pub urdf: Option<String>,
    /// Palm link of the hand (the root of its subtree).
    pub palm_link: String,
    /// Position of the palm frame in the chain tip frame (m).
    pub mount_xyz: [f64; 3],
    /// Orientation of the palm frame in the chain tip frame (roll, pitch, yaw about the tip's
    /// fixed x, y, z axes; degrees).
    pub mount_rpy_deg: [f64; 3],
    /// Finger joint values when open (joint name → rad or m); other joints 0, mimic joints follow.
    pub open: std::collections::BTreeMap<String, f64>,
    /// Finger joint values when closed (joint name → rad or m); other joints 0, mimic joints follow.
    pub closed: std::collections::BTreeMap<String, f64>,
    /// Palm-frame axis along which the hand approaches the object: "x", "y", "z", "-x", "-y" or
    /// "-z".
    pub approach_axis: String,
    /// Palm-frame axis along which the fingers close, perpendicular to the approach: "x", "y",
    /// "z", "-x", "-y" or "-z".
    pub closing_axis: String,
    /// Tool-centre-point link of the hand (e.g. the Panda's `panda_grasptarget`): the grasp centre
    /// line passes through it, and it is brought no deeper than the object's centre. Instead of
    /// `centre_xy`.
    pub tcp_link: Option<String>,
    /// Grasp centre line across the approach (x, y in the grasp frame, m); default [0, 0], or
    /// through `tcp_link`.
    pub centre_xy: Option<[f64; 2]>,
    /// Position of the palm's front face along the approach (z in the grasp frame, m); default:
    /// the farthest point of the palm's own collision shapes (not the fingers') along the approach.
    pub palm_face_m: Option<f64>,
}

impl Default for HandSpec {
    fn default() -> Self {
        Self {
            urdf: None,
            palm_link: "gripper_base".into(),
            mount_xyz: [0.0; 3],
            mount_rpy_deg: [0.0, 0.0, 90.0],
            open: [("left_finger_joint".to_string(), 0.045)].into_iter().collect(),
            closed: [("left_finger_joint".to_string(), 0.0)].into_iter().collect(),
            approach_axis: "z".into(),
            closing_axis: "y".into(),
            tcp_link: None,
            centre_xy: None,
            palm_face_m: None,
        }
    }
}

/// A palm-frame axis named `"x"`, `"-y"`, …; `field` names it in the error.
fn named_axis(field: &str, name: &str) -> Result<Vector3<f64>, ParamError> {
    let (sign, axis) = match name.strip_prefix('-') {
        Some(rest) => (-1.0, rest),
        None => (1.0, name.strip_prefix('+').unwrap_or(name)),
    };
    let k = match axis {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        _ => return Err(ParamError::new(field, format!("{name:?}"), "one of x, y, z, -x, -y, -z")),
    };
    Ok(Vector3::ith(k, sign))
}

/// Kind of object model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    Box,
    Cylinder,
    Sphere,
    Mesh,
}

/// `[object]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// `box`, `cylinder` (axis = model z), `sphere` or `mesh`.
    pub shape: ShapeKind,
    /// Box: full extents along x, y, z (m).
    #[serde(default)]
    pub size: Option<[f64; 3]>,
    /// Cylinder or sphere radius (m).
    #[serde(default)]
    pub radius: Option<f64>,
    /// Cylinder height (m).
    #[serde(default)]
    pub height: Option<f64>,
    /// Mesh file (obj, stl, ply, off), relative to the scene file.
    #[serde(default)]
    pub mesh: Option<String>,
    /// Scale applied to the mesh's coordinates (e.g. 0.001 for a file in millimetres).
    #[serde(default = "one")]
    pub scale: f64,
    /// True position of the model frame's origin (world, m).
    pub position: [f64; 3],
    /// True orientation as roll, pitch, yaw (degrees, extrinsic x-y-z).
    #[serde(default)]
    pub rotation_rpy_deg: [f64; 3],
    /// Symmetries to declare for a mesh (primitives know theirs).
    #[serde(default)]
    pub symmetry: Option<SymmetrySpec>,
}

fn one() -> f64 {
    1.0
}

/// `[object.symmetry]`: discrete turns and an optional continuous axis (model frame, through the
/// origin).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SymmetrySpec {
    /// Discrete turns that map the object onto itself.
    #[serde(default)]
    pub turns: Vec<TurnSpec>,
    /// An axis of continuous symmetry, a direction (model frame, through the origin; any length but zero).
    #[serde(default)]
    pub continuous_axis: Option<[f64; 3]>,
}

/// A symmetry turn: `angle_deg` about `axis`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurnSpec {
    /// The turn's axis, a direction (model frame, through the origin; any length but zero).
    pub axis: [f64; 3],
    /// The turn's angle (degrees).
    pub angle_deg: f64,
}

/// `[table]`: a box whose top face is at `top_z`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TableSpec {
    /// Whether there is a table (it hides the object's resting face).
    pub enabled: bool,
    /// Height of the table top (world z, m).
    pub top_z: f64,
    /// Centre of the top face in x, y (m).
    pub centre_xy: [f64; 2],
    /// Extents in x, y and thickness (m).
    pub size: [f64; 3],
}

impl Default for TableSpec {
    fn default() -> Self {
        Self { enabled: true, top_z: 0.0, centre_xy: [0.35, 0.0], size: [0.5, 0.8, 0.03] }
    }
}

/// `[cameras]`: the stereo rig (the iCub's eyes by default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraSpec {
    /// Both cameras' intrinsics (pinhole, pixels).
    pub intrinsics: Intrinsics,
    /// Midpoint between the optical centres (world, m).
    pub position: [f64; 3],
    /// Point the rig looks at (world, m).
    pub look_at: [f64; 3],
    /// World direction that appears up in the images.
    pub up: [f64; 3],
    /// Distance between the optical centres (m).
    pub baseline: f64,
}

impl Default for CameraSpec {
    fn default() -> Self {
        Self {
            intrinsics: Intrinsics { width: 640, height: 480, fx: 470.0, fy: 470.0, cx: 319.5, cy: 239.5 },
            position: [0.0, 0.0, 0.25],
            look_at: [0.3, 0.0, 0.05],
            up: [0.0, 0.0, 1.0],
            baseline: 0.068,
        }
    }
}

/// A validated scene, ready to run.
#[derive(Debug, Clone)]
pub struct Scene {
    pub name: String,
    /// Where it was read from (for resolving paths and for reports).
    pub path: Option<PathBuf>,
    pub file: SceneFile,
    pub model: ObjectModel,
    pub true_pose: Pose,
    pub rig: StereoRig,
    /// Cloud file to use instead of the simulated sensor, resolved.
    pub cloud_path: Option<PathBuf>,
    /// The further views (`[[views]]`), resolved.
    pub views: Vec<SceneView>,
    /// The directory the scene's relative paths are resolved against.
    pub dir: PathBuf,
    /// Robot, chain and hand for grasp ranking.
    pub grasp_setup: crate::grasp::GraspSetup,
}

/// Why a scene cannot be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{path}: cannot read the scene")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}")]
    Invalid { path: PathBuf, source: ParamError },
    #[error("{path}: object mesh")]
    Mesh { path: PathBuf, source: mesh_io::FileError },
    #[error("{path}: robot or hand")]
    Robot { path: PathBuf, source: Box<crate::robot::RobotError> },
}

/// Validates the stage sections of a scene file (sensor, filter, analysis, ICP, grasp, planning,
/// render): what can change without rebuilding the scene's models.
pub fn validate_stage_parameters(file: &SceneFile) -> Result<(), ParamError> {
    file.sensor.validate()?;
    file.filter.validate()?;
    file.analysis.validate()?;
    file.icp.validate()?;
    file.grasp.validate()?;
    file.planning.validate()?;
    file.nbv.validate()?;
    file.render.validate()
}

impl Scene {
    /// Validates the stage sections of [`Scene::file`] ([`validate_stage_parameters`]), naming the
    /// scene's file in the error.
    pub fn validate_parameters(&self) -> Result<(), SceneError> {
        validate_stage_parameters(&self.file).map_err(|source| SceneError::Invalid {
            path: self.path.clone().unwrap_or_else(|| PathBuf::from("<scene>")),
            source,
        })
    }

    /// Reads and validates a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        Self::load_with_packages(path, &[])
    }

    /// [`Scene::load`] with further roots for `package://` meshes (`--package-path`), searched
    /// before the scene's own `robot.package_path`.
    pub fn load_with_packages(path: &Path, package_path: &[PathBuf]) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io { path: path.into(), source })?;
        let mut file: SceneFile = crate::params::parse_toml_with_preset(&text)
            .map_err(|message| SceneError::Parse { path: path.into(), message })?;
        let cwd = std::env::current_dir().unwrap_or_default();
        let extra = package_path.iter().map(|p| cwd.join(p).to_string_lossy().into_owned());
        file.robot.package_path = extra.chain(file.robot.package_path).collect();
        let dir = path.parent().unwrap_or(Path::new("."));
        let mut scene = Scene::from_file(file, dir).map_err(|e| match e {
            SceneError::Invalid { source, .. } => SceneError::Invalid { path: path.into(), source },
            SceneError::Mesh { source, .. } => SceneError::Mesh { path: path.into(), source },
            SceneError::Robot { source, .. } => SceneError::Robot { path: path.into(), source },
            other => other,
        })?;
        if scene.file.name.is_none() {
            scene.name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("scene").to_string();
        }
        scene.path = Some(path.to_path_buf());
        Ok(scene)
    }

    /// Validates a parsed scene; `dir` resolves relative paths.
    pub fn from_file(file: SceneFile, dir: &Path) -> Result<Scene, SceneError> {
        let here = PathBuf::from("<scene>");
        let invalid = |source: ParamError| SceneError::Invalid { path: here.clone(), source };
        let model = build_model(&file.object, dir).map_err(|e| match e {
            ModelError::Param(p) => invalid(p),
            ModelError::File(f) => SceneError::Mesh { path: here.clone(), source: f },
        })?;
        let o = &file.object;
        finite_vec("object.position", &o.position).map_err(invalid)?;
        finite_vec("object.rotation_rpy_deg", &o.rotation_rpy_deg).map_err(invalid)?;
        let true_pose = pose(Vector3::from(o.position), rotation_from_rpy_deg(o.rotation_rpy_deg));
        let t = &file.table;
        finite_vec("table.centre_xy", &t.centre_xy).map_err(invalid)?;
        in_range("table.top_z", t.top_z, -10.0, 10.0).map_err(invalid)?;
        for (k, s) in t.size.iter().enumerate() {
            in_range_open_low(&format!("table.size[{k}]"), *s, 0.0, 20.0).map_err(invalid)?;
        }
        let c = &file.cameras;
        let k = &c.intrinsics;
        crate::params::count_in_range("cameras.intrinsics.width", k.width as usize, 16, 16384).map_err(invalid)?;
        crate::params::count_in_range("cameras.intrinsics.height", k.height as usize, 16, 16384).map_err(invalid)?;
        in_range_open_low("cameras.intrinsics.fx", k.fx, 0.0, 1e6).map_err(invalid)?;
        in_range_open_low("cameras.intrinsics.fy", k.fy, 0.0, 1e6).map_err(invalid)?;
        in_range("cameras.intrinsics.cx", k.cx, 0.0, k.width as f64).map_err(invalid)?;
        in_range("cameras.intrinsics.cy", k.cy, 0.0, k.height as f64).map_err(invalid)?;
        finite_vec("cameras.position", &c.position).map_err(invalid)?;
        finite_vec("cameras.look_at", &c.look_at).map_err(invalid)?;
        finite_vec("cameras.up", &c.up).map_err(invalid)?;
        in_range_open_low("cameras.baseline", c.baseline, 0.0, 5.0).map_err(invalid)?;
        let rig = StereoRig::looking_at(
            *k,
            Vector3::from(c.position),
            Vector3::from(c.look_at),
            Vector3::from(c.up),
            c.baseline,
        )
        .ok_or_else(|| {
            invalid(ParamError::new(
                "cameras.look_at",
                format!("{:?}", c.look_at),
                "distinct from cameras.position and not along cameras.up",
            ))
        })?;
        validate_stage_parameters(&file).map_err(invalid)?;
        let cloud_path = file.sensor.cloud.as_ref().map(|c| dir.join(c));
        let views = views::resolve_views(&file, dir, &model, &true_pose).map_err(invalid)?;
        let grasp_setup = build_grasp_setup(&file, dir).map_err(|e| match e {
            SetupError::Param(p) => invalid(p),
            SetupError::Robot(r) => SceneError::Robot { path: here.clone(), source: Box::new(r) },
        })?;
        Ok(Scene {
            grasp_setup,
            name: file.name.clone().unwrap_or_else(|| "scene".into()),
            path: None,
            file,
            model,
            true_pose,
            rig,
            cloud_path,
            views,
            dir: dir.to_path_buf(),
        })
    }

    /// Table top height, when there is a table.
    pub fn table_top(&self) -> Option<f64> {
        self.file.table.enabled.then_some(self.file.table.top_z)
    }
}

enum SetupError {
    Param(ParamError),
    Robot(crate::robot::RobotError),
}

impl From<ParamError> for SetupError {
    fn from(p: ParamError) -> Self {
        SetupError::Param(p)
    }
}

impl From<crate::robot::RobotError> for SetupError {
    fn from(r: crate::robot::RobotError) -> Self {
        SetupError::Robot(r)
    }
}

fn named(map: &std::collections::BTreeMap<String, f64>, field: &str) -> Result<Vec<(String, f64)>, ParamError> {
    map.iter()
        .map(|(k, v)| {
            if v.is_finite() {
                Ok((k.clone(), *v))
            } else {
                Err(ParamError::new(format!("{field}.{k}"), v, "a finite number"))
            }
        })
        .collect()
}

/// Loads the robot and the hand and places them.
fn build_grasp_setup(file: &SceneFile, dir: &Path) -> Result<crate::grasp::GraspSetup, SetupError> {
    use crate::robot::RobotModel;
    let r = &file.robot;
    let packages: Vec<PathBuf> = r.package_path.iter().map(|p| dir.join(p)).collect();
    let robot_path = r.urdf.as_ref().map(|u| dir.join(u)).unwrap_or_else(|| PathBuf::from(DEFAULT_ROBOT));
    let robot = RobotModel::load(&robot_path, &packages)?;
    finite_vec("robot.base_position", &r.base_position)?;
    finite_vec("robot.base_rpy_deg", &r.base_rpy_deg)?;
    let base = pose(Vector3::from(r.base_position), rotation_from_rpy_deg(r.base_rpy_deg));
    let chain = robot.chain(&r.chain_base, &r.chain_tip)?;
    let start = robot.configuration(&named(&r.start, "robot.start")?)?;
    // A start outside the joint limits would hand IK and the planner a configuration they never
    // reach again.
    for (name, v) in &r.start {
        let j = &robot.joints[robot.joint_index(name)?];
        if j.kind != crate::robot::JointKind::Fixed && (*v < j.lower - 1e-9 || *v > j.upper + 1e-9) {
            return Err(ParamError::new(
                format!("robot.start.{name}"),
                v,
                format!("a value within the joint's limits [{}, {}] ({})", j.lower, j.upper, robot.path.display()),
            )
            .into());
        }
    }
    let h = &file.hand;
    let hand_robot = match h.urdf.as_deref() {
        Some("robot") => robot.clone(),
        Some(u) => RobotModel::load(&dir.join(u), &packages)?,
        None => RobotModel::load(Path::new(DEFAULT_GRIPPER), &packages)?,
    };
    finite_vec("hand.mount_xyz", &h.mount_xyz)?;
    finite_vec("hand.mount_rpy_deg", &h.mount_rpy_deg)?;
    if let Some(c) = &h.centre_xy {
        finite_vec("hand.centre_xy", c)?;
    }
    if let Some(f) = h.palm_face_m {
        in_range("hand.palm_face_m", f, -1.0, 1.0)?;
    }
    let hand = crate::grasp::HandModel::new(
        hand_robot,
        &h.palm_link,
        &named(&h.open, "hand.open")?,
        &named(&h.closed, "hand.closed")?,
        file.grasp.hand.sample_spacing_m,
    )?;
    if hand.fingers.is_empty() {
        return Err(ParamError::new(
            "hand.closed",
            format!("{:?}", h.closed),
            "joint values that move at least one finger away from hand.open",
        )
        .into());
    }
    let approach = named_axis("hand.approach_axis", &h.approach_axis)?;
    let closing = named_axis("hand.closing_axis", &h.closing_axis)?;
    if approach.dot(&closing) != 0.0 {
        return Err(ParamError::new(
            "hand.closing_axis",
            format!("{:?}", h.closing_axis),
            format!("an axis perpendicular to hand.approach_axis ({:?})", h.approach_axis),
        )
        .into());
    }
    if h.tcp_link.is_some() && h.centre_xy.is_some() {
        return Err(ParamError::new(
            "hand.centre_xy",
            format!("{:?}", h.centre_xy.unwrap_or_default()),
            "no value when hand.tcp_link is given (the centre line passes through the TCP)",
        )
        .into());
    }
    let frame = crate::grasp::HandFrame::from_hand(
        &hand,
        approach,
        closing,
        h.tcp_link.as_deref(),
        h.centre_xy,
        h.palm_face_m,
    )?;
    let t = &file.table;
    let table = t.enabled.then(|| crate::grasp::ranking::table_box(t.top_z, t.centre_xy, t.size));
    Ok(crate::grasp::GraspSetup {
        robot,
        base,
        chain,
        start,
        hand,
        mount: pose(Vector3::from(h.mount_xyz), rotation_from_rpy_deg(h.mount_rpy_deg)),
        frame,
        table,
    })
}

/// Why an object model cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error(transparent)]
    File(#[from] mesh_io::FileError),
}

/// Builds the object model of an `[object]` section.
pub fn build_model(o: &ObjectSpec, dir: &Path) -> Result<ObjectModel, ModelError> {
    let need = |field: &str, v: Option<f64>| -> Result<f64, ParamError> {
        let v = v.ok_or_else(|| ParamError::new(field, "missing", format!("given for shape {:?}", o.shape)))?;
        in_range_open_low(field, v, 0.0, 10.0)?;
        Ok(v)
    };
    let shape = match o.shape {
        ShapeKind::Box => {
            let s = o.size.ok_or_else(|| ParamError::new("object.size", "missing", "[x, y, z] extents for a box"))?;
            for (k, v) in s.iter().enumerate() {
                in_range_open_low(&format!("object.size[{k}]"), *v, 0.0, 10.0)?;
            }
            Shape::Box { half: Vector3::from(s) / 2.0 }
        }
        ShapeKind::Cylinder => Shape::Cylinder {
            radius: need("object.radius", o.radius)?,
            half_height: need("object.height", o.height)? / 2.0,
        },
        ShapeKind::Sphere => Shape::Sphere { radius: need("object.radius", o.radius)? },
        ShapeKind::Mesh => {
            let m = o
                .mesh
                .as_ref()
                .ok_or_else(|| ParamError::new("object.mesh", "missing", "a mesh file path for shape \"mesh\""))?;
            in_range_open_low("object.scale", o.scale, 0.0, 1e6)?;
            Shape::Mesh(Arc::new(mesh_io::load_mesh(&dir.join(m), o.scale)?))
        }
    };
    let mut model = ObjectModel::new(shape);
    if let Some(s) = &o.symmetry {
        let mut turns = Vec::new();
        for (i, t) in s.turns.iter().enumerate() {
            finite_vec(&format!("object.symmetry.turns[{i}].axis"), &t.axis)?;
            if Vector3::from(t.axis).norm() < 1e-9 {
                return Err(ParamError::new(
                    format!("object.symmetry.turns[{i}].axis"),
                    format!("{:?}", t.axis),
                    "a non-zero vector",
                )
                .into());
            }
            in_range_open_low(&format!("object.symmetry.turns[{i}].angle_deg"), t.angle_deg, 0.0, 360.0)?;
            turns.push((Vector3::from(t.axis), t.angle_deg.to_radians()));
        }
        let axis = match s.continuous_axis {
            Some(a) => {
                finite_vec("object.symmetry.continuous_axis", &a)?;
                if Vector3::from(a).norm() < 1e-9 {
                    return Err(ParamError::new(
                        "object.symmetry.continuous_axis",
                        format!("{a:?}"),
                        "a non-zero vector",
                    )
                    .into());
                }
                Some(Vector3::from(a))
            }
            None => None,
        };
        model.symmetry = Symmetry::custom(&turns, axis);
    }
    Ok(model)
}

/// Parses a primitive spec for the CLI: `box:0.04,0.08,0.1`, `cylinder:R,H`, `sphere:R`.
pub fn parse_primitive(spec: &str) -> Result<ObjectModel, ParamError> {
    let (kind, args) = spec.split_once(':').ok_or_else(|| {
        ParamError::new("--model", spec, "a mesh file or box:X,Y,Z | cylinder:R,H | sphere:R (metres)")
    })?;
    let nums: Vec<f64> = args
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| ParamError::new("--model", spec, "comma-separated numbers after the colon"))?;
    let o = ObjectSpec {
        shape: match kind {
            "box" => ShapeKind::Box,
            "cylinder" => ShapeKind::Cylinder,
            "sphere" => ShapeKind::Sphere,
            _ => return Err(ParamError::new("--model", spec, "box:X,Y,Z | cylinder:R,H | sphere:R")),
        },
        size: (kind == "box" && nums.len() == 3).then(|| [nums[0], nums[1], nums[2]]),
        radius: nums.first().copied().filter(|_| kind != "box"),
        height: nums.get(1).copied().filter(|_| kind == "cylinder"),
        mesh: None,
        scale: 1.0,
        position: [0.0; 3],
        rotation_rpy_deg: [0.0; 3],
        symmetry: None,
    };
    let expected = match kind {
        "box" => 3,
        "cylinder" => 2,
        _ => 1,
    };
    if nums.len() != expected {
        return Err(ParamError::new("--model", spec, format!("exactly {expected} number(s) for {kind}")));
    }
    build_model(&o, Path::new(".")).map_err(|e| match e {
        ModelError::Param(p) => p,
        ModelError::File(f) => ParamError::new("--model", spec, crate::report::chain(&f)),
    })
}
