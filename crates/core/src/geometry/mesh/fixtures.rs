//! Meshes made in code, for tests, benchmarks and generators: a box and a bumpy blob.

use super::TriMesh;
use nalgebra::Vector3;

/// A closed axis-aligned box as 12 outward-wound triangles (used by tests and generators).
pub fn box_mesh(half: Vector3<f64>) -> TriMesh {
    let mut v = Vec::new();
    for i in 0..8 {
        v.push(Vector3::new(
            if i & 1 == 0 { -half.x } else { half.x },
            if i & 2 == 0 { -half.y } else { half.y },
            if i & 4 == 0 { -half.z } else { half.z },
        ));
    }
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let mut t = Vec::new();
    for q in quads {
        t.push([q[0], q[1], q[2]]);
        t.push([q[0], q[2], q[3]]);
    }
    TriMesh::new(v, t).expect("box mesh is valid")
}

/// A closed, star-shaped bumpy blob (a latitude–longitude grid of `2·rings·segments` triangles
/// around the poles) — a dense non-convex mesh for benchmarks and tests.
pub fn blob_mesh(radius: f64, rings: usize, segments: usize) -> TriMesh {
    let rings = rings.max(2);
    let segments = segments.max(3);
    let r_at = |th: f64, ph: f64| radius * (1.0 + 0.15 * (3.0 * th).sin() * (4.0 * ph).cos() + 0.05 * (7.0 * ph).sin());
    let mut v = vec![Vector3::new(0.0, 0.0, r_at(0.0, 0.0))];
    for i in 1..rings {
        let th = std::f64::consts::PI * i as f64 / rings as f64;
        for j in 0..segments {
            let ph = 2.0 * std::f64::consts::PI * j as f64 / segments as f64;
            let r = r_at(th, ph);
            v.push(Vector3::new(r * th.sin() * ph.cos(), r * th.sin() * ph.sin(), r * th.cos()));
        }
    }
    v.push(Vector3::new(0.0, 0.0, -r_at(std::f64::consts::PI, 0.0)));
    let south = (v.len() - 1) as u32;
    let idx = |i: usize, j: usize| (1 + (i - 1) * segments + j % segments) as u32;
    let mut t = Vec::new();
    for j in 0..segments {
        t.push([0, idx(1, j), idx(1, j + 1)]);
        t.push([south, idx(rings - 1, j + 1), idx(rings - 1, j)]);
    }
    for i in 1..rings - 1 {
        for j in 0..segments {
            t.push([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)]);
            t.push([idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]);
        }
    }
    TriMesh::new(v, t).expect("blob mesh is valid")
}
