//! Triangle meshes for drawing: primitives tessellated (box, cylinder, sphere, capsule), object
//! models and URDF visuals turned into flat vertex lists with normals, and line sets (coordinate
//! frames, a mesh's silhouette-free wire edges).

use super::gpu::{LineVertex, MeshVertex};
use crate::geometry::{mesh_io, Shape, TriMesh};
use crate::math::Pose;
use crate::robot::shape::ShapeSpec;
use nalgebra::{Point3, Vector3};
use std::f64::consts::{PI, TAU};

/// A non-indexed triangle list (three vertices per triangle).
#[derive(Debug, Clone, Default)]
pub struct MeshData {
    pub vertices: Vec<MeshVertex>,
}

fn v(p: Vector3<f64>, n: Vector3<f64>) -> MeshVertex {
    MeshVertex { position: [p.x as f32, p.y as f32, p.z as f32], normal: [n.x as f32, n.y as f32, n.z as f32] }
}

impl MeshData {
    fn tri(&mut self, a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) {
        let n = (b - a).cross(&(c - a)).try_normalize(1e-18).unwrap_or(Vector3::z());
        self.vertices.extend([v(a, n), v(b, n), v(c, n)]);
    }

    fn smooth(&mut self, p: [Vector3<f64>; 3], n: [Vector3<f64>; 3]) {
        self.vertices.extend([v(p[0], n[0]), v(p[1], n[1]), v(p[2], n[2])]);
    }

    /// Appends another mesh placed by `pose`.
    pub fn append(&mut self, other: &MeshData, pose: &Pose) {
        for m in &other.vertices {
            let p = pose * Point3::from(Vector3::from(m.position).cast::<f64>());
            let n = pose.rotation * Vector3::from(m.normal).cast::<f64>();
            self.vertices.push(v(p.coords, n));
        }
    }

    /// A box centred on the origin with half extents `h`.
    pub fn cuboid(h: Vector3<f64>) -> Self {
        let mut m = Self::default();
        for k in 0..3 {
            let (a, b) = ((k + 1) % 3, (k + 2) % 3);
            for s in [-1.0, 1.0] {
                let corner = |u: f64, w: f64| {
                    let mut p = Vector3::zeros();
                    p[k] = s * h[k];
                    p[a] = u * h[a];
                    p[b] = w * h[b];
                    p
                };
                let (p0, p1, p2, p3) = (corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0));
                if s > 0.0 {
                    m.tri(p0, p1, p2);
                    m.tri(p0, p2, p3);
                } else {
                    m.tri(p0, p2, p1);
                    m.tri(p0, p3, p2);
                }
            }
        }
        m
    }

    /// A closed cylinder about z, centred on the origin.
    pub fn cylinder(radius: f64, half_height: f64, segments: usize) -> Self {
        let mut m = Self::default();
        let ring = |i: usize| {
            let a = TAU * i as f64 / segments as f64;
            Vector3::new(a.cos(), a.sin(), 0.0)
        };
        for i in 0..segments {
            let (d0, d1) = (ring(i), ring(i + 1));
            let (b0, b1) = (d0 * radius - Vector3::z() * half_height, d1 * radius - Vector3::z() * half_height);
            let (t0, t1) = (d0 * radius + Vector3::z() * half_height, d1 * radius + Vector3::z() * half_height);
            m.smooth([b0, b1, t1], [d0, d1, d1]);
            m.smooth([b0, t1, t0], [d0, d1, d0]);
            m.tri(Vector3::z() * half_height, t0, t1);
            m.tri(-Vector3::z() * half_height, b1, b0);
        }
        m
    }

    /// A sphere (UV tessellation); `stretch` moves the upper half up and the lower half down by
    /// that much (a capsule).
    pub fn sphere(radius: f64, stretch: f64, segments: usize) -> Self {
        let rings = segments / 2;
        let mut m = Self::default();
        let dir = |i: usize, j: usize| {
            let th = PI * j as f64 / rings as f64;
            let ph = TAU * i as f64 / segments as f64;
            Vector3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos())
        };
        let pos = |d: Vector3<f64>, upper: bool| d * radius + Vector3::z() * if upper { stretch } else { -stretch };
        for j in 0..rings {
            let upper = j < rings / 2;
            for i in 0..segments {
                let (a, b, c, d) = (dir(i, j), dir(i + 1, j), dir(i + 1, j + 1), dir(i, j + 1));
                m.smooth([pos(a, upper), pos(d, upper), pos(c, upper)], [a, d, c]);
                m.smooth([pos(a, upper), pos(c, upper), pos(b, upper)], [a, c, b]);
            }
        }
        if stretch > 0.0 {
            let side = Self::cylinder(radius, stretch, segments);
            // Only the side wall: drop the caps (every fourth triangle pair is a cap pair).
            for (k, t) in side.vertices.chunks(3).enumerate() {
                if k % 4 < 2 {
                    m.vertices.extend_from_slice(t);
                }
            }
        }
        m
    }

    /// A triangle mesh with flat normals.
    pub fn from_trimesh(mesh: &TriMesh) -> Self {
        let mut m = Self::default();
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            m.tri(a, b, c);
        }
        m
    }

    /// An object model's surface.
    pub fn from_shape(shape: &Shape) -> Self {
        match shape {
            Shape::Box { half } => Self::cuboid(*half),
            Shape::Cylinder { radius, half_height } => Self::cylinder(*radius, *half_height, 48),
            Shape::Sphere { radius } => Self::sphere(*radius, 0.0, 32),
            Shape::Mesh(m) => Self::from_trimesh(m),
        }
    }

    /// A URDF visual or collision element in its link's frame (meshes are read from their file).
    pub fn from_spec(spec: &ShapeSpec, origin: &Pose) -> Result<Self, String> {
        let local = match spec {
            ShapeSpec::Box { size } => Self::cuboid(Vector3::from(*size) / 2.0),
            ShapeSpec::Cylinder { radius, length } => Self::cylinder(*radius, length / 2.0, 24),
            ShapeSpec::Capsule { radius, length } => Self::sphere(*radius, length / 2.0, 24),
            ShapeSpec::Sphere { radius } => Self::sphere(*radius, 0.0, 24),
            ShapeSpec::Mesh { path, scale } => {
                let mut mesh = mesh_io::load_mesh(path, 1.0).map_err(|e| crate::report::chain(&e))?;
                for p in &mut mesh.vertices {
                    *p = p.component_mul(&Vector3::from(*scale));
                }
                Self::from_trimesh(&mesh)
            }
        };
        let mut out = Self::default();
        out.append(&local, origin);
        Ok(out)
    }
}

/// The three axes of a coordinate frame as red, green, blue unit segments.
pub fn frame_lines() -> Vec<LineVertex> {
    let o = [0.0f32; 3];
    let mut out = Vec::new();
    for k in 0..3 {
        let mut tip = [0.0f32; 3];
        tip[k] = 1.0;
        let mut c = [0.0f32, 0.0, 0.0, 1.0];
        c[k] = 1.0;
        out.push(LineVertex { position: o, colour: c });
        out.push(LineVertex { position: tip, colour: c });
    }
    out
}

/// A polyline as line-list vertices.
pub fn polyline(points: &[Vector3<f64>], colour: [f32; 4]) -> Vec<LineVertex> {
    points
        .windows(2)
        .flat_map(|w| [w[0], w[1]].map(|p| LineVertex { position: [p.x as f32, p.y as f32, p.z as f32], colour }))
        .collect()
}

/// The feature edges of a mesh: edges between triangles whose normals differ by more than
/// `angle_deg` (or with one triangle only), as white line-list vertices.
pub fn feature_edges(mesh: &MeshData, angle_deg: f64) -> Vec<LineVertex> {
    use std::collections::HashMap;
    let key = |p: [f32; 3]| p.map(|c| (c * 1e5).round() as i64);
    /// An edge by its rounded end points; its triangles' normals and its end points.
    type Edges = HashMap<([i64; 3], [i64; 3]), (Vec<Vector3<f64>>, [f32; 3], [f32; 3])>;
    let mut edges = Edges::new();
    for t in mesh.vertices.chunks_exact(3) {
        let (a, b, c) = (
            Vector3::from(t[0].position).cast::<f64>(),
            Vector3::from(t[1].position).cast::<f64>(),
            Vector3::from(t[2].position).cast::<f64>(),
        );
        let n = (b - a).cross(&(c - a)).try_normalize(1e-18).unwrap_or(Vector3::z());
        for (p, q) in [(t[0].position, t[1].position), (t[1].position, t[2].position), (t[2].position, t[0].position)] {
            let (kp, kq) = (key(p), key(q));
            let k = if kp <= kq { (kp, kq) } else { (kq, kp) };
            edges.entry(k).or_insert_with(|| (vec![], p, q)).0.push(n);
        }
    }
    let cos = angle_deg.to_radians().cos();
    let mut keys: Vec<_> = edges.keys().copied().collect();
    keys.sort();
    let mut out = Vec::new();
    for k in keys {
        let (normals, p, q) = &edges[&k];
        let sharp = normals.len() < 2 || normals.iter().any(|n| n.dot(&normals[0]) < cos);
        if sharp {
            out.push(LineVertex { position: *p, colour: [1.0; 4] });
            out.push(LineVertex { position: *q, colour: [1.0; 4] });
        }
    }
    out
}
