//! The triangle records of a mesh's leaves and the exact tests: the compact record the bound
//! tests read ([`LeafTri`]: corners, bounding sphere, plane), the exact point–triangle test of the
//! facing scan and the candidate cells ([`ExactTri`]: three edge planes evaluated as the lanes of
//! one vector, a select between projection and edges), Ericson's region test of the tree queries
//! ([`closest_on_triangle`]), Möller–Trumbore for ray casts, and the rules every search shares:
//! the best so far with ties to the smaller token ([`Best`]) and the pruning bound ([`Pruning`]).

use nalgebra::Vector3;
use wide::{f64x4, CmpGt};

/// Triangles with 2·area ≤ `NEEDLE`·(longest edge)² are needles: their normalised cross product
/// may be off by more than ≈ 10⁻⁷ rad (its rounding is ≈ 10⁻¹⁶·longest²/(2·area)); meshes drop
/// them.
pub(super) const NEEDLE: f64 = 1e-9;

/// The area and the cross product (b − a) × (c − a) of triangle `abc`, unless it is degenerate:
/// (almost) no area, or a needle.
pub(super) fn proper(a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>) -> Option<(f64, Vector3<f64>)> {
    let n = (b - a).cross(&(c - a));
    let area = 0.5 * n.norm();
    let longest2 = [b - a, c - b, a - c].iter().map(|e| e.norm_squared()).fold(0.0, f64::max);
    (area > 1e-18 && 2.0 * area > NEEDLE * longest2).then_some((area, n))
}

/// The best triangle of a search so far: squared distance and token. Ties go to the smaller
/// token, so the answer is the lexicographic minimum of (distance, token) whatever the order.
#[derive(Debug, Clone, Copy)]
pub(super) struct Best {
    pub(super) d2: f64,
    pub(super) token: u32,
}

impl Best {
    pub(super) const NONE: Self = Self { d2: f64::INFINITY, token: u32::MAX };

    /// The best, if a triangle was taken.
    pub(super) fn found(self) -> Option<Self> {
        (self.token != Self::NONE.token).then_some(self)
    }

    /// Takes triangle `token` at squared distance `d2` if it is nearer (ties to the smaller
    /// token); the comparisons combined without short-circuit branches. True if it was taken.
    #[inline(always)]
    pub(super) fn offer(&mut self, d2: f64, token: u32) -> bool {
        let take = (d2 < self.d2) | ((d2 == self.d2) & (token < self.token));
        self.d2 = if take { d2 } else { self.d2 };
        self.token = if take { token } else { self.token };
        take
    }
}

/// A triangle as stored in the leaves: corners, a bounding sphere for a quick distance lower
/// bound, and its plane (the triangle index is `order` at the same position).
#[derive(Debug, Clone)]
pub(super) struct LeafTri {
    pub(super) corners: [Vector3<f64>; 3],
    pub(super) centre: Vector3<f64>,
    pub(super) radius: f64,
    /// Unit normal and plane offset n·a: |n·p − offset| is a lower bound of the distance.
    pub(super) normal: Vector3<f64>,
    pub(super) offset: f64,
}

/// What the exact point–triangle test of a leaf triangle reads ([`ExactTri::dist2`]), kept
/// apart from the [`LeafTri`] records that the bound tests read, so that those stay compact.
/// The three edges are the lanes of four-wide vectors (lane 3 repeats edge 0), evaluated
/// together rather than edge by edge behind branches on where the point falls.
#[derive(Debug, Clone)]
pub(super) struct ExactTri {
    /// Per lane k, edge k (ab, bc, ca): its first corner, its vector, its outward in-plane normal
    /// (edge × normal) and its inverse squared length.
    pub(super) start: [f64x4; 3],
    pub(super) edge: [f64x4; 3],
    pub(super) outward: [f64x4; 3],
    pub(super) inv_edge2: f64x4,
    pub(super) normal: Vector3<f64>,
}

/// The per-edge values of [`ExactTri::lanes`] for a point p.
pub(super) struct EdgeLanes {
    /// Whether the projection of p onto the plane lies inside the triangle (every edge-plane
    /// value ≤ 0), and the signed plane distance n·(p − a).
    pub(super) inside: bool,
    pub(super) s: f64,
    /// Per edge, the clamped parameter of the nearest point on it and the squared distance.
    pub(super) t: [f64; 4],
    pub(super) d2: [f64; 4],
}

impl ExactTri {
    /// The record of triangle `corners` with unit normal `normal`. The triangle must not be
    /// degenerate (see [`proper`]; a mesh's never are): then the normal, a normalised cross product, is
    /// accurate to ≈ 10⁻⁷ rad and so is the inside test.
    pub(super) fn new(corners: [Vector3<f64>; 3], normal: Vector3<f64>) -> Self {
        debug_assert!(proper(&corners[0], &corners[1], &corners[2]).is_some(), "degenerate triangle {corners:?}");
        let edges = [corners[1] - corners[0], corners[2] - corners[1], corners[0] - corners[2]];
        let outward = edges.map(|e| e.cross(&normal));
        let lanes = |v: [Vector3<f64>; 3]| [0, 1, 2].map(|c| f64x4::from([v[0][c], v[1][c], v[2][c], v[0][c]]));
        let inv = edges.map(|e| 1.0 / e.norm_squared());
        Self {
            start: lanes(corners),
            edge: lanes(edges),
            outward: lanes(outward),
            inv_edge2: f64x4::from([inv[0], inv[1], inv[2], inv[0]]),
            normal,
        }
    }

    /// The projection onto the plane is kept where three edge planes put it inside the triangle;
    /// otherwise the nearest point is on the boundary (the projection's nearest point on a convex
    /// polygon it lies outside of), the nearest of the three edges' clamped projections. Every
    /// value is computed relative to an edge's own first corner, so that rounding scales with the
    /// triangle, not with the coordinates. All three edges are always evaluated (four lanes).
    #[inline(always)]
    pub(super) fn lanes(&self, p: &Vector3<f64>) -> EdgeLanes {
        let [sx, sy, sz] = &self.start;
        let (dx, dy, dz) = (f64x4::splat(p.x) - *sx, f64x4::splat(p.y) - *sy, f64x4::splat(p.z) - *sz);
        let [mx, my, mz] = &self.outward;
        let outside = dx * *mx + dy * *my + dz * *mz;
        let [ex, ey, ez] = &self.edge;
        let t = ((dx * *ex + dy * *ey + dz * *ez) * self.inv_edge2).fast_max(f64x4::ZERO).fast_min(f64x4::ONE);
        let (rx, ry, rz) = (dx - *ex * t, dy - *ey * t, dz - *ez * t);
        let d2 = rx * rx + ry * ry + rz * rz;
        let (ax, ay, az) = (dx.as_array_ref()[0], dy.as_array_ref()[0], dz.as_array_ref()[0]);
        let n = &self.normal;
        EdgeLanes {
            inside: outside.cmp_gt(f64x4::ZERO).move_mask() == 0,
            s: n.x * ax + n.y * ay + n.z * az,
            t: t.to_array(),
            d2: d2.to_array(),
        }
    }

    /// Squared distance from `p` to the triangle (see [`Self::lanes`]): the facing-list queries'
    /// and the candidate cells' exact test (the tree queries take [`LeafTri::closest_general`]).
    #[inline(always)]
    pub(super) fn dist2(&self, p: &Vector3<f64>) -> f64 {
        Self::pick(&self.lanes(p))
    }

    /// The squared distance of [`Self::lanes`]: s² inside, else the nearest edge's.
    #[inline(always)]
    pub(super) fn pick(l: &EdgeLanes) -> f64 {
        let boundary = l.d2[0].min(l.d2[1]).min(l.d2[2]);
        // A branch-free select on the bit patterns (docs/performance.md: the fastest form here).
        let keep = (l.inside as u64).wrapping_neg();
        f64::from_bits(((l.s * l.s).to_bits() & keep) | (boundary.to_bits() & !keep))
    }

    /// The closest point to `p` on the triangle and its squared distance, [`Self::dist2`] (bit
    /// for bit) with the point: the projection, or the clamped point of the nearest edge (the
    /// first of equally near ones).
    pub(super) fn closest(&self, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let l = self.lanes(p);
        let d2 = Self::pick(&l);
        if l.inside {
            return (d2, p - self.normal * l.s);
        }
        let k = (0..3).find(|&k| l.d2[k] == d2).unwrap_or(0);
        let lane =
            |v: &[f64x4; 3]| Vector3::new(v[0].as_array_ref()[k], v[1].as_array_ref()[k], v[2].as_array_ref()[k]);
        (d2, lane(&self.start) + lane(&self.edge) * l.t[k])
    }
}

impl LeafTri {
    /// The record of triangle `corners` with unit normal `normal`.
    pub(super) fn new(corners: [Vector3<f64>; 3], normal: Vector3<f64>) -> Self {
        let centre = (corners[0] + corners[1] + corners[2]) / 3.0;
        let radius = corners.iter().map(|c| (c - centre).norm()).fold(0.0, f64::max);
        Self { corners, centre, radius, normal, offset: normal.dot(&corners[0]) }
    }

    /// Closest point to `p` and its squared distance by [`closest_on_triangle`] on the record's
    /// corners: the tree queries' exact test. Their triangles are small next to the distances
    /// (most points fall in an edge or corner region), where Ericson's region tests cost less
    /// than the edge planes of [`ExactTri::closest`] (docs/performance.md); both are exact to
    /// rounding.
    #[inline]
    pub(super) fn closest_general(&self, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let [a, b, c] = &self.corners;
        let x = closest_on_triangle(p, a, b, c);
        ((x - p).norm_squared(), x)
    }

    /// Signed distance n·p − offset from the triangle's plane (one expression for the facing
    /// scan and the candidate walk).
    #[inline]
    pub(super) fn plane(&self, p: &Vector3<f64>) -> f64 {
        self.normal.x * p.x + self.normal.y * p.y + self.normal.z * p.z - self.offset
    }

    /// [`TriMesh::faces`] on the record's own copies of the normal and first corner (the same
    /// values, without lookups in the mesh's arrays).
    #[inline]
    pub(super) fn faces(&self, v: &Vector3<f64>) -> bool {
        facing_value(self.normal.into(), self.corners[0].into(), v) > 0.0
    }
}

/// n·(v − a) for a triangle with unit normal `n` and corner `a`: positive when it faces `v`. One
/// expression (one rounding order) for [`TriMesh::faces`] and the blocked [`TriMesh::facing_set`].
#[inline]
pub(super) fn facing_value(n: [f64; 3], a: [f64; 3], v: &Vector3<f64>) -> f64 {
    n[0] * (v.x - a[0]) + n[1] * (v.y - a[1]) + n[2] * (v.z - a[2])
}

/// The pruning rule of a search: the squared pruning distance for a best squared distance.
/// Exact searches prune only what is clearly farther than the best, so near-ties are always
/// compared; with a relative `tolerance` τ > 0, everything farther than best/(1 + τ).
#[derive(Debug, Clone, Copy)]
pub(super) struct Pruning {
    pub(super) shrink: f64,
    pub(super) floor: f64,
}

impl Pruning {
    pub(super) fn new(tolerance: f64) -> Self {
        if tolerance > 0.0 {
            Self { shrink: 1.0 / ((1.0 + tolerance) * (1.0 + tolerance)), floor: 0.0 }
        } else {
            Self { shrink: 1.0 + 1e-9, floor: 1e-30 }
        }
    }

    #[inline]
    pub(super) fn lim(&self, d2: f64) -> f64 {
        d2 * self.shrink + self.floor
    }
}

/// Closest point to `p` on triangle `abc` (Ericson, *Real-Time Collision Detection*, §5.1.5).
pub fn closest_on_triangle(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>) -> Vector3<f64> {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Möller–Trumbore ray/triangle intersection: the ray parameter of the hit.
pub(super) fn ray_triangle(
    o: &Vector3<f64>,
    d: &Vector3<f64>,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    c: &Vector3<f64>,
) -> Option<f64> {
    let e1 = b - a;
    let e2 = c - a;
    let pv = d.cross(&e2);
    let det = e1.dot(&pv);
    if det.abs() < 1e-18 {
        return None;
    }
    let inv = 1.0 / det;
    let tv = o - a;
    let u = tv.dot(&pv) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = tv.cross(&e1);
    let v = d.dot(&qv) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some(e2.dot(&qv) * inv)
}
