//! Point clouds and meshes read back from every supported format, written by the test itself.

mod common;

use common::temp_dir;
use nalgebra::Vector3;
use posegrasp_core::geometry::{
    cloud_io::load_cloud,
    mesh::box_mesh,
    mesh_io::{load_mesh, write_obj},
};
use posegrasp_core::report::Chained;

fn pts() -> Vec<Vector3<f64>> {
    (0..7).map(|i| Vector3::new(0.3 + 0.01 * i as f64, -0.02 * i as f64, 0.05 + 0.001 * (i * i) as f64)).collect()
}

fn assert_same(a: &[Vector3<f64>], b: &[Vector3<f64>], tol: f64) {
    assert_eq!(a.len(), b.len());
    for (p, q) in a.iter().zip(b) {
        assert!((p - q).norm() < tol, "{p:?} vs {q:?}");
    }
}

fn f32_le(v: &[Vector3<f64>]) -> Vec<u8> {
    v.iter().flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]).flat_map(|c| c.to_le_bytes()).collect()
}

#[test]
fn clouds_read_from_every_format() {
    let d = temp_dir("clouds");
    let p = pts();
    let n = p.len();
    let text: String = p.iter().map(|q| format!("{} {} {}\n", q.x, q.y, q.z)).collect();
    std::fs::write(d.join("a.xyz"), format!("# a comment\n{text}")).unwrap();
    let csv: String = p.iter().map(|q| format!("{},{},{},255\n", q.x, q.y, q.z)).collect();
    std::fs::write(d.join("a.csv"), format!("x,y,z,intensity\n{csv}")).unwrap();
    std::fs::write(d.join("a.ply"), format!("ply\nformat ascii 1.0\nelement vertex {n}\nproperty double x\nproperty double y\nproperty double z\nend_header\n{text}")).unwrap();
    let mut bin = format!("ply\nformat binary_little_endian 1.0\nelement vertex {n}\nproperty float x\nproperty float y\nproperty float z\nend_header\n").into_bytes();
    bin.extend(f32_le(&p));
    std::fs::write(d.join("b.ply"), bin).unwrap();
    let pcd_head = |kind: &str| {
        format!("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {kind}\n")
    };
    std::fs::write(d.join("a.pcd"), format!("{}{text}", pcd_head("ascii"))).unwrap();
    let mut pcdb = pcd_head("binary").into_bytes();
    pcdb.extend(f32_le(&p));
    std::fs::write(d.join("b.pcd"), pcdb).unwrap();
    std::fs::write(d.join("a.off"), format!("OFF\n{n} 0 0\n{text}")).unwrap();
    for (name, tol) in [
        ("a.xyz", 1e-12),
        ("a.csv", 1e-12),
        ("a.ply", 1e-12),
        ("b.ply", 1e-6),
        ("a.pcd", 1e-6),
        ("b.pcd", 1e-6),
        ("a.off", 1e-12),
    ] {
        let got = load_cloud(&d.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_same(&got, &p, tol);
    }
}

#[test]
fn meshes_read_from_every_format_with_the_same_geometry() {
    let d = temp_dir("meshes");
    let m = box_mesh(Vector3::new(0.01, 0.02, 0.03));
    write_obj(&d.join("box.obj"), &m).unwrap();
    let verts: String = m.vertices.iter().map(|v| format!("{} {} {}\n", v.x, v.y, v.z)).collect();
    let faces: String = m.triangles.iter().map(|t| format!("3 {} {} {}\n", t[0], t[1], t[2])).collect();
    let (nv, nf) = (m.vertices.len(), m.triangles.len());
    std::fs::write(d.join("box.off"), format!("OFF\n{nv} {nf} 0\n{verts}{faces}")).unwrap();
    std::fs::write(
        d.join("box.ply"),
        format!("ply\nformat ascii 1.0\nelement vertex {nv}\nproperty float x\nproperty float y\nproperty float z\nelement face {nf}\nproperty list uchar int vertex_indices\nend_header\n{verts}{faces}"),
    )
    .unwrap();
    // Binary STL: 80-byte header, count, then normal + 3 vertices + attribute per triangle.
    let mut stl = vec![0u8; 80];
    stl.extend((nf as u32).to_le_bytes());
    for (t, n) in m.triangles.iter().zip(&m.normals) {
        let corners: Vec<Vector3<f64>> = t.iter().map(|&i| m.vertices[i as usize]).collect();
        stl.extend(f32_le(&[*n]));
        stl.extend(f32_le(&corners));
        stl.extend([0u8, 0u8]);
    }
    std::fs::write(d.join("box.stl"), stl).unwrap();
    for name in ["box.obj", "box.off", "box.ply", "box.stl"] {
        let got = load_mesh(&d.join(name), 1.0).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(got.triangles.len(), 12, "{name}");
        assert!((got.area() - m.area()).abs() < 1e-9, "{name}: area {} vs {}", got.area(), m.area());
        let q = Vector3::new(0.05, 0.0, 0.0);
        let a = got.closest(&q, &Default::default()).unwrap().surface_point().point;
        assert!((a - Vector3::new(0.01, 0.0, 0.0)).norm() < 1e-6, "{name}: {a:?}");
    }
    // Scale: a file in millimetres.
    let mm = load_mesh(&d.join("box.obj"), 1000.0).unwrap();
    assert!((mm.area() - m.area() * 1e6).abs() < 1e-3);
}

#[test]
fn bundled_brick_mesh_is_outward_wound_with_about_150_triangles() {
    let path = std::path::Path::new(posegrasp_core::ROOT).join("assets/objects/brick.obj");
    let m = load_mesh(&path, 1.0).unwrap();
    assert_eq!(m.triangles.len(), 148);
    // Outward winding: the signed volume (divergence theorem) is body + studs; the studs are open
    // at their base, where they stand on the body's top face, which adds hz·A/3 per stud.
    let vol: f64 = m
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| m.vertices[i as usize]);
            a.dot(&b.cross(&c)) / 6.0
        })
        .sum();
    let stud_area = 0.5 * 12.0 * 0.0048f64.powi(2) * (std::f64::consts::TAU / 12.0).sin();
    let expected = 0.032 * 0.032 * 0.019 + 4.0 * 0.0034 * stud_area + 4.0 * 0.0095 * stud_area / 3.0;
    assert!((vol - expected).abs() < 0.02 * expected, "volume {vol} vs {expected}");
}

#[test]
fn bundled_mug_is_closed_consistently_wound_and_every_part_outward() {
    let path = std::path::Path::new(posegrasp_core::ROOT).join("assets/objects/mug.obj");
    let m = load_mesh(&path, 1.0).unwrap();
    assert_eq!(m.triangles.len(), 4512);
    // Closed and consistently wound: every directed edge once, and its reverse once.
    let mut edges = std::collections::HashMap::new();
    for (k, t) in m.triangles.iter().enumerate() {
        for i in 0..3 {
            let e = (t[i], t[(i + 1) % 3]);
            assert!(edges.insert(e, k).is_none(), "edge {e:?} twice in the same direction");
        }
    }
    assert!(edges.keys().all(|&(a, b)| edges.contains_key(&(b, a))), "an edge without its reverse");
    // Each connected part (the cup, the handle sunk into its wall) is wound outward: positive
    // signed volume. The handle alone is a torus section of tube radius 5 mm along half a circle
    // of radius 28 mm: π·r²·(π·R) ≈ 6.9 cm³, 2.6 % less as a 16-sided tube.
    let mut part: Vec<usize> = (0..m.triangles.len()).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for (&(a, b), &k) in &edges {
        let (r1, r2) = (root(&mut part, k), root(&mut part, edges[&(b, a)]));
        part[r1] = r2;
    }
    let mut volumes = std::collections::BTreeMap::new();
    for (k, t) in m.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|i| m.vertices[i as usize]);
        *volumes.entry(root(&mut part, k)).or_insert(0.0) += a.dot(&b.cross(&c)) / 6.0;
    }
    let mut v: Vec<f64> = volumes.into_values().collect();
    v.sort_by(f64::total_cmp);
    assert_eq!(v.len(), 2, "the cup and the handle: {v:?}");
    let handle = std::f64::consts::PI * 0.005f64.powi(2) * std::f64::consts::PI * 0.028;
    assert!((v[0] - 0.974 * handle).abs() < 0.02 * handle, "handle volume {} (expected ≈ {handle})", v[0]);
    assert!(v[1] > 0.0, "cup volume {}", v[1]);
}

/// A tetrahedron in centimetres, as COLLADA (what many ROS URDFs reference).
const TET_DAE: &str = r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tet" name="tet"><mesh>
      <source id="tet-pos">
        <float_array id="tet-pos-array" count="12">0 0 0 10 0 0 0 10 0 0 0 10</float_array>
        <technique_common><accessor source="#tet-pos-array" count="4" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="tet-vtx"><input semantic="POSITION" source="#tet-pos"/></vertices>
      <triangles count="4"><input semantic="VERTEX" source="#tet-vtx" offset="0"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="Scene"><node id="tet-node"><instance_geometry url="#tet"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>"##;

#[test]
fn collada_meshes_load_in_metres_and_serve_as_robot_collision_shapes() {
    let d = temp_dir("dae");
    let p = d.join("tet.dae");
    std::fs::write(&p, TET_DAE).unwrap();
    let m = load_mesh(&p, 1.0).unwrap();
    assert_eq!(m.triangles.len(), 4);
    let ext = m.vertices.iter().fold(Vector3::zeros(), |a: Vector3<f64>, v| a.sup(v));
    assert!((ext - Vector3::repeat(0.1)).norm() < 1e-6, "10 cm in metres: {ext:?}");
    // As a URDF collision mesh: the convex hull's exact distance to a ball placed above it.
    use nalgebra::UnitQuaternion;
    use posegrasp_core::math::{pose, Pose};
    use posegrasp_core::robot::collision::{object_shape, placed_distance, Body, Placed};
    let spec = posegrasp_core::robot::ShapeSpec::Mesh { path: p.clone(), scale: [1.0; 3] };
    let body = Body::from_spec(&spec, &Pose::identity()).unwrap();
    let ball = posegrasp_core::geometry::ObjectModel::new(posegrasp_core::geometry::Shape::Sphere { radius: 0.01 });
    let ball_body = Body { shape: object_shape(&ball), local: Pose::identity(), radius: 0.01 };
    let at = pose(Vector3::new(0.0, 0.0, 0.15), UnitQuaternion::identity());
    let gap = placed_distance(&[Placed::new(&body, &Pose::identity())], &[Placed::new(&ball_body, &at)]);
    assert!((gap - 0.04).abs() < 1e-6, "apex at 10 cm, ball surface at 14 cm: {gap}");
    // A malformed COLLADA file is an error naming it.
    let bad = d.join("bad.dae");
    std::fs::write(&bad, "<COLLADA><library_geometries>").unwrap();
    let e = load_mesh(&bad, 1.0).unwrap_err().chained();
    assert!(e.contains("bad.dae"), "{e}");
}

#[test]
fn ply_clouds_carry_each_point_s_noise_covariance() {
    use posegrasp_core::geometry::cloud_io::{load_cloud_with_covariance, write_ply_with_covariance};
    let d = temp_dir("ply_covariance");
    let p = pts();
    let cov: Vec<nalgebra::Matrix3<f64>> = (0..p.len())
        .map(|i| {
            let a = nalgebra::Matrix3::new(1.0, 0.2, 0.0, 0.0, 2.0, 0.1 * i as f64, 0.3, 0.0, 1.5) * 1e-3;
            a * a.transpose()
        })
        .collect();
    let f = d.join("c.ply");
    write_ply_with_covariance(&f, &p, &cov).unwrap();
    let (q, c) = load_cloud_with_covariance(&f).unwrap();
    assert_same(&p, &q, 1e-12);
    let c = c.expect("the covariances are read back");
    for (a, b) in cov.iter().zip(&c) {
        assert!((a - b).amax() < 1e-12 * a.amax(), "{a} vs {b}");
    }
    // Without the properties: no covariance; the plain writer's file reads as before.
    let plain = d.join("plain.ply");
    posegrasp_core::geometry::cloud_io::write_ply(&plain, &p).unwrap();
    assert!(load_cloud_with_covariance(&plain).unwrap().1.is_none());
    // A non-finite entry: an error naming the file, the vertex and the property.
    let text = std::fs::read_to_string(&f).unwrap();
    let header_end = text.find("end_header\n").unwrap() + "end_header\n".len();
    let mut lines: Vec<String> = text[header_end..].lines().map(String::from).collect();
    // 1e400 reads as infinity.
    lines[3] = lines[3].split(' ').take(3).collect::<Vec<_>>().join(" ") + " 1e400 0 0 1e-6 0 1e-6";
    let broken = d.join("broken.ply");
    std::fs::write(&broken, format!("{}{}\n", &text[..header_end], lines.join("\n"))).unwrap();
    let e = load_cloud_with_covariance(&broken).unwrap_err().chained();
    assert!(e.contains("broken.ply") && e.contains("vertex 3") && e.contains("cov_xx"), "{e}");
}
