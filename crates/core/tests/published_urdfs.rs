//! URDFs that no one here wrote: the Franka Panda as shipped with pybullet and the iCub as its
//! maintainers publish it (`tests/data/published/`, licences and sources in its README). They load;
//! every link's world pose at four configurations equals the one `yourdfpy` (an independent
//! kinematics library) computed (1e-6 m, 1e-4°); and their `package://` meshes are found with no
//! package path (the URDF's directories), with `--package-path`, with `ROS_PACKAGE_PATH` and with
//! `AMENT_PREFIX_PATH`, and a mesh found nowhere is an error listing every place tried.

mod common;

use common::temp_dir;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use posegrasp_core::math::Pose;
use posegrasp_core::report::Chained;
use posegrasp_core::robot::{MeshSearch, RobotModel, ShapeSpec};
use std::path::{Path, PathBuf};

fn data(rel: &str) -> PathBuf {
    Path::new(posegrasp_core::ROOT).join("tests/data/published").join(rel)
}

/// Every mesh URI of a URDF, as written.
fn mesh_uris(text: &str) -> Vec<String> {
    let mut out: Vec<String> = text
        .split("filename=\"")
        .skip(1)
        .filter_map(|s| s.split('"').next())
        .filter(|u| u.starts_with("package://"))
        .map(str::to_string)
        .collect();
    out.sort();
    out.dedup();
    out
}

/// A small closed STL (a tetrahedron), standing in for the iCub's 14 MB of meshes.
fn write_tetra_stl(path: &Path) {
    let s = "solid t\n\
        facet normal 0 0 -1\n outer loop\n vertex 0 0 0\n vertex 0 1 0\n vertex 1 0 0\n endloop\nendfacet\n\
        facet normal 0 -1 0\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 0 0 1\n endloop\nendfacet\n\
        facet normal -1 0 0\n outer loop\n vertex 0 0 0\n vertex 0 0 1\n vertex 0 1 0\n endloop\nendfacet\n\
        facet normal 1 1 1\n outer loop\n vertex 1 0 0\n vertex 0 1 0\n vertex 0 0 1\n endloop\nendfacet\n\
        endsolid t\n";
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, s).unwrap();
}

/// Puts every `package://PKG/REL` mesh of `text` at `root/PKG/REL` (`root/REL` with `flat`): the
/// real Panda collision OBJ where one exists, a copy of it for the visual meshes, a tetrahedron STL
/// for the iCub.
fn populate(text: &str, root: &Path, flat: bool) {
    for uri in mesh_uris(text) {
        let rest = uri.strip_prefix("package://").unwrap();
        let (pkg, rel) = rest.split_once('/').unwrap();
        let dst = if flat { root.join(rel) } else { root.join(pkg).join(rel) };
        std::fs::create_dir_all(dst.parent().unwrap()).unwrap();
        if rel.ends_with(".obj") {
            let name = Path::new(rel).file_name().unwrap();
            let real = data("franka_panda/meshes/collision").join(name);
            std::fs::copy(real, &dst).unwrap();
        } else {
            write_tetra_stl(&dst);
        }
    }
}

/// Every mesh path of the loaded robot.
fn mesh_paths(r: &RobotModel) -> Vec<PathBuf> {
    r.links
        .iter()
        .flat_map(|l| l.visuals.iter().chain(&l.collisions))
        .filter_map(|g| match &g.shape {
            ShapeSpec::Mesh { path, .. } => Some(path.clone()),
            _ => None,
        })
        .collect()
}

fn check_against_reference(r: &RobotModel, reference: &Path) {
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(reference).unwrap()).unwrap();
    let root = v["root"].as_str().unwrap();
    assert_eq!(r.links[r.root].name, root);
    let configs = v["configurations"].as_array().unwrap();
    assert_eq!(configs.len(), 4);
    let (mut worst_m, mut worst_deg, mut compared) = (0.0f64, 0.0f64, 0);
    for c in configs {
        let named: Vec<(String, f64)> =
            c["joints"].as_object().unwrap().iter().map(|(k, x)| (k.clone(), x.as_f64().unwrap())).collect();
        let q = r.configuration(&named).unwrap();
        let poses = r.forward(&Pose::identity(), &q);
        let links = c["links"].as_object().unwrap();
        assert_eq!(links.len(), r.links.len(), "every link is in the reference");
        for (name, p) in links {
            let p: Vec<f64> = p.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
            let ours = poses[r.link_index(name).unwrap()];
            let dp = (ours.translation.vector - Vector3::new(p[0], p[1], p[2])).norm();
            let theirs = UnitQuaternion::from_quaternion(Quaternion::new(p[3], p[4], p[5], p[6]));
            let da = ours.rotation.angle_to(&theirs).to_degrees();
            worst_m = worst_m.max(dp);
            worst_deg = worst_deg.max(da);
            compared += 1;
            assert!(dp < 1e-6 && da < 1e-4, "{name}: position off by {dp:e} m, rotation by {da:e}°");
        }
    }
    eprintln!("{}: {compared} link poses, worst {worst_m:e} m, {worst_deg:e}°", reference.display());
}

#[test]
fn franka_panda_as_shipped_loads_and_matches_an_independent_forward_kinematics() {
    let text = std::fs::read_to_string(data("franka_panda/panda.urdf")).unwrap();
    // As pybullet_data ships it: `package://meshes/…` beside the URDF, no package path.
    let d = temp_dir("panda_shipped").join("franka_panda");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("panda.urdf"), &text).unwrap();
    populate(&text, &d, false);
    let r = RobotModel::load_with(&d.join("panda.urdf"), &MeshSearch::default()).unwrap();
    let meshes = mesh_paths(&r);
    assert_eq!(meshes.len(), 22, "every visual and collision element is a mesh");
    let dc = d.canonicalize().unwrap();
    assert!(meshes.iter().all(|m| m.starts_with(&dc) && m.is_file()), "{meshes:?}");
    assert_eq!(r.joints.iter().filter(|j| j.mimic.is_some()).count(), 1, "the second finger mimics the first");
    check_against_reference(&r, &data("franka_panda/fk_reference.json"));

    // The URDF moved away from its meshes: found through --package-path (ROOT/NAME/PATH) only.
    let t = temp_dir("panda_package_path");
    std::fs::create_dir_all(t.join("urdf")).unwrap();
    std::fs::write(t.join("urdf/panda.urdf"), &text).unwrap();
    populate(&text, &t.join("pkgs"), false);
    let e = RobotModel::load_with(&t.join("urdf/panda.urdf"), &MeshSearch::default()).unwrap_err().chained();
    assert!(e.contains("panda.urdf") && e.contains("package://meshes/") && e.contains("tried"), "{e}");
    assert!(e.contains(&t.join("urdf/meshes").display().to_string()), "the URDF's directory is listed: {e}");
    let search = MeshSearch { package_path: vec![t.join("nothing_here"), t.join("pkgs")], ..Default::default() };
    let r2 = RobotModel::load_with(&t.join("urdf/panda.urdf"), &search).unwrap();
    assert!(mesh_paths(&r2).iter().all(|m| m.starts_with(t.join("pkgs/meshes"))));
    // The directory given is the package itself (named `meshes`): ROOT/PATH.
    let search = MeshSearch { package_path: vec![t.join("pkgs/meshes")], ..Default::default() };
    assert!(RobotModel::load_with(&t.join("urdf/panda.urdf"), &search).is_ok());
}

#[test]
fn published_icub_loads_and_matches_an_independent_forward_kinematics() {
    let text = std::fs::read_to_string(data("icub/iCubGazeboV2_5/model.urdf")).unwrap();
    assert!(text.contains(r#"<axis xyz="0 0 0"/>"#), "the published file has zero axes on fixed joints");
    // As icub-models installs it: share/iCub/robots/<model>/model.urdf and share/iCub/meshes/….
    let t = temp_dir("icub_installed");
    let share = t.join("share");
    let model_dir = share.join("iCub/robots/iCubGazeboV2_5");
    std::fs::create_dir_all(&model_dir).unwrap();
    std::fs::write(model_dir.join("model.urdf"), &text).unwrap();
    populate(&text, &share, false);
    let uris = mesh_uris(&text);
    assert_eq!(uris.len(), 39);
    // No package path: found in a parent of the URDF's directory.
    let r = RobotModel::load_with(&model_dir.join("model.urdf"), &MeshSearch::default()).unwrap();
    let sc = share.canonicalize().unwrap();
    assert!(mesh_paths(&r).iter().all(|m| m.starts_with(sc.join("iCub/meshes"))));
    assert_eq!(r.joints.iter().filter(|j| j.kind != posegrasp_core::robot::JointKind::Fixed).count(), 32);
    check_against_reference(&r, &data("icub/fk_reference.json"));

    // The URDF alone elsewhere: --package-path, ROS_PACKAGE_PATH and AMENT_PREFIX_PATH each find them.
    let alone = t.join("alone/model.urdf");
    std::fs::create_dir_all(alone.parent().unwrap()).unwrap();
    std::fs::write(&alone, &text).unwrap();
    let e = RobotModel::load_with(&alone, &MeshSearch::default()).unwrap_err().chained();
    assert!(e.contains("model.urdf") && e.contains("package `iCub`") && e.contains("tried"), "{e}");
    for search in [
        MeshSearch { package_path: vec![share.clone()], ..Default::default() },
        MeshSearch { ros_package_path: vec![t.join("empty"), share.clone()], ..Default::default() },
        MeshSearch { ament_prefix_path: vec![t.clone()], ..Default::default() },
    ] {
        let r = RobotModel::load_with(&alone, &search).unwrap_or_else(|e| panic!("{search:?}: {e}"));
        assert!(mesh_paths(&r).iter().all(|m| m.starts_with(share.join("iCub/meshes"))), "{search:?}");
    }
    // file:// and absolute URIs are taken as they are.
    let mesh = share.join("iCub/meshes/simmechanics/sim_sea_2-5_head_prt-binary.stl");
    for uri in [format!("file://{}", mesh.display()), mesh.display().to_string()] {
        let urdf = format!(
            r#"<robot name="x"><link name="head"><visual><geometry><mesh filename="{uri}"/></geometry></visual></link></robot>"#
        );
        let r = RobotModel::from_str(&urdf, &t.join("x.urdf"), &[]).unwrap();
        assert_eq!(mesh_paths(&r), vec![mesh.clone()]);
    }
}

#[test]
fn zero_axis_is_ignored_on_fixed_joints_and_rejected_on_moving_ones() {
    let j = |kind: &str| {
        format!(
            r#"<robot name="x"><link name="a"/><link name="b"/>
      <joint name="j" type="{kind}"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#
        )
    };
    assert!(RobotModel::from_str(&j("fixed"), Path::new("f.urdf"), &[]).is_ok());
    for kind in ["revolute", "continuous", "prismatic"] {
        let e = RobotModel::from_str(&j(kind), Path::new("m.urdf"), &[]).unwrap_err().chained();
        assert!(e.contains("m.urdf") && e.contains("`j`") && e.contains("axis"), "{kind}: {e}");
    }
}
