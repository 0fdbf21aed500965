//! Triangle-mesh object model with a bounding-volume hierarchy.
//!
//! The BVH is a binary tree of axis-aligned boxes built by splitting the triangles at the median
//! of their centroids along the longest axis, with at most [`LEAF_SIZE`] triangles per leaf, stored
//! flat with 32-byte nodes (f32 boxes rounded outwards). For queries it is collapsed into
//! eight-wide nodes (see `wide`) whose children's boxes, discs (the slab of the child's triangles
//! along its normal-cone axis cut by a cylinder about it: thin on smooth dense surfaces, where an
//! axis-aligned box of a tilted patch is loose) and normal cones are tested eight at a time in
//! single precision. A closest-point query descends depth-first, nearer children first, and
//! skips every child whose box or disc is farther than the best distance so far; inside a leaf, a
//! triangle's bounding sphere and plane give cheap lower bounds (first in single precision from a
//! compact 32-byte record, then in double) before the exact point–triangle test. The
//! single-precision tests only pre-select, with a margin of 10⁻⁵ of the query's scale (100 times
//! their rounding), so the answers are those of double-precision tests; points or viewpoints
//! farther than 10⁶ m from the mesh take the binary tree. The visible-surface query (paper Eq. 4) also skips
//! triangles whose outward normal does not face the viewpoint (`n · (v − a) ≤ 0`: exact for convex
//! meshes, the paper's approximation for the others), and whole subtrees whose normal cone faces
//! away. For small meshes, [`TriMesh::facing_set`] lists the facing triangles once per pose, in
//! blocks of eight single-precision bounds, and [`TriMesh::closest_point_in`] scans them a block
//! at a time, which beats the tree when one pose serves many points; before scanning, it walks
//! the list of the point's cell in a grid of candidate cells (see `cells`), triangles sorted by a
//! lower bound of their distance from the cell, which usually ends the search after a few. The
//! exact test of the tree queries is Ericson's region test; that of the facing-list queries (and
//! of the cells' distances) projects the point onto the triangle's plane and keeps the projection
//! when three precomputed edge planes put it inside, else takes the nearest of the three edges'
//! clamped projections — the three edges are evaluated together, as the lanes of one vector,
//! and the choice between projection and edges is a select, not a chain of branches on where the
//! point falls (a quarter of the brick's tests fall inside, in no predictable pattern). Both
//! queries accept a hint (the answer for a nearby pose) that only tightens the initial bound;
//! ties are broken by index and near-ties are never pruned, so answers do not depend on the hint
//! or the traversal order. The `_within` variants take a relative tolerance τ and prune
//! whatever cannot be closer than best/(1 + τ), so their distance is within a factor (1 + τ) of
//! exact (the filter's high-temperature iterations use them). Ray casts (self-occlusion in the
//! simulated sensor) use slab tests and Möller–Trumbore. Triangles must be wound
//! counter-clockwise seen from outside.

use super::cells::CandidateGrid;
use super::wide::{down, lane_box_dist2, up, Child, ChildBounds, WideNode, WIDTH};
use super::SurfacePoint;
use nalgebra::Vector3;
use rand::Rng;
use wide::{f64x4, CmpGt};

/// Maximum triangles in a BVH leaf.
pub const LEAF_SIZE: usize = 4;

/// Stack entries of a wide-tree query. A descent keeps at most WIDTH − 1 siblings per level
/// besides the entry it pops, so this serves a wide tree up to (WIDE_STACK − 1) / (WIDTH − 1) = 9
/// levels deep (8⁹ leaves of up to four triangles, ≈ 5·10⁸ triangles for a balanced tree); deeper
/// ones use the binary tree.
const WIDE_STACK: usize = 64;

#[derive(Debug, Clone, Copy)]
struct Aabb {
    min: Vector3<f64>,
    max: Vector3<f64>,
}

impl Aabb {
    fn empty() -> Self {
        Self { min: Vector3::repeat(f64::INFINITY), max: Vector3::repeat(f64::NEG_INFINITY) }
    }
    fn grow(&mut self, p: &Vector3<f64>) {
        self.min = self.min.inf(p);
        self.max = self.max.sup(p);
    }
    fn ray_hit(&self, o: &Vector3<f64>, inv_d: &Vector3<f64>, tmax: f64) -> bool {
        let mut t0 = 0.0f64;
        let mut t1 = tmax;
        for k in 0..3 {
            let a = (self.min[k] - o[k]) * inv_d[k];
            let b = (self.max[k] - o[k]) * inv_d[k];
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            t0 = t0.max(lo);
            t1 = t1.min(hi);
            if t0 > t1 {
                return false;
            }
        }
        true
    }
}

/// A BVH node, packed in 32 bytes so that a descent touches few cache lines: its box in f32
/// (rounded outwards, so it still contains the triangles) and its children or triangles.
#[derive(Debug, Clone, Copy)]
struct Node {
    min: [f32; 3],
    max: [f32; 3],
    /// Leaf: first triangle index into `leaf_tris`; inner: index of the right child (left is next).
    start_or_right: u32,
    /// Leaf: number of triangles (> 0); inner: 0.
    count: u32,
}

impl Node {
    fn new(b: &Aabb, start_or_right: u32, count: u32) -> Self {
        Self {
            min: [down(b.min.x), down(b.min.y), down(b.min.z)],
            max: [up(b.max.x), up(b.max.y), up(b.max.z)],
            start_or_right,
            count,
        }
    }

    fn aabb(&self) -> Aabb {
        Aabb { min: self.min.map(|c| c as f64).into(), max: self.max.map(|c| c as f64).into() }
    }

    /// Squared distance from `p` to the box (0 inside).
    #[inline]
    fn dist2(&self, p: &Vector3<f64>) -> f64 {
        let mut d2 = 0.0;
        for k in 0..3 {
            let lo = self.min[k] as f64 - p[k];
            let hi = p[k] - self.max[k] as f64;
            let d = lo.max(hi).max(0.0);
            d2 += d * d;
        }
        d2
    }
}

/// Normal cone and bounding sphere of a node's triangles, for back-face culling of whole
/// subtrees (only read by visible-surface queries).
#[derive(Debug, Clone, Copy)]
struct Cone {
    /// Unit axis, and the cosine and sine of the half angle (cos = −1: never culled).
    axis: Vector3<f64>,
    cos: f64,
    sin: f64,
    centre: Vector3<f64>,
    radius: f64,
    /// Largest distance of a corner from the plane through `centre` normal to `axis`, and from
    /// the line through `centre` along `axis`: the node's triangles lie in that disc-shaped
    /// cylinder (the wide tree's disc bound).
    thick: f64,
    lateral: f64,
}

impl Cone {
    /// True when every triangle of the node faces away from `v` (back-face cone test: for all
    /// normals n in the cone and points x in the bounding sphere, n·(v − x) ≤ 0).
    #[inline]
    fn all_back_facing(&self, v: &Vector3<f64>) -> bool {
        if self.cos <= -1.0 {
            return false;
        }
        let d = v - self.centre;
        // With β = angle(axis, d) and α the cone's half angle, every normal faces away from
        // every point of the bounding sphere iff |d|·(−cos(β − α)) ≥ ρ, i.e.
        // −(a·d)·cos α − |a × d|·sin α ≥ ρ, which needs a·d < 0.
        let ad = self.axis.dot(&d);
        if ad >= 0.0 {
            return false;
        }
        let cross = (d.norm_squared() - ad * ad).max(0.0).sqrt();
        -ad * self.cos - cross * self.sin >= self.radius
    }
}

/// A triangle mesh with per-face normals, a surface-sampling table and a BVH.
#[derive(Debug, Clone)]
pub struct TriMesh {
    /// Vertex positions (model frame, metres).
    pub vertices: Vec<Vector3<f64>>,
    /// Triangles as vertex indices, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Outward unit normal of each triangle.
    pub normals: Vec<Vector3<f64>>,
    area_cdf: Vec<f64>,
    nodes: Vec<Node>,
    cones: Vec<Cone>,
    order: Vec<u32>,
    /// Triangle corners and bounding spheres in BVH leaf order (contiguous per leaf).
    leaf_tris: Vec<LeafTri>,
    /// The exact tests' records, in the same order.
    leaf_exact: Vec<ExactTri>,
    /// Per leaf triangle, its bounds in single precision relative to `centre` (bounding sphere
    /// centre and radius, unit normal, plane offset): the pre-selection of the facing scan and of
    /// the wide tree's leaves.
    leaf_bounds: Vec<[f32; 8]>,
    /// Centre of the bounding box and its half diagonal (m).
    centre: Vector3<f64>,
    extent: f64,
    /// `leaf_bounds` in blocks of eight (leaf order; the facing scan's lanes) and the blocks'
    /// bounding spheres and boxes in groups of eight.
    scan_blocks: Vec<BoundBlock>,
    scan_groups: Vec<SphereGroup>,
    /// Per block of eight leaf triangles, their normals and first corners (for the back-face
    /// tests of `facing_set`, eight at a time).
    face_blocks: Vec<FaceBlock>,
    /// The tree collapsed to eight-wide nodes (root first) and its depth.
    wide: Vec<WideNode>,
    wide_depth: usize,
    /// Candidate cells of the facing scan (see `cells`), built on first use for meshes of at
    /// most [`GRID_MAX_TRIANGLES`] triangles.
    grid: std::sync::OnceLock<Option<CandidateGrid>>,
}

/// The best triangle of a facing-scan query so far: squared distance and token (its closest
/// point is computed once, for the answer).
#[derive(Debug, Clone, Copy)]
struct Best {
    d2: f64,
    token: u32,
}

impl Best {
    const NONE: Self = Self { d2: f64::INFINITY, token: u32::MAX };

    /// Takes triangle `token` at squared distance `d2` if it is nearer (ties to the smaller
    /// token); the comparisons combined without short-circuit branches.
    #[inline(always)]
    fn offer(&mut self, d2: f64, token: u32) {
        let take = (d2 < self.d2) | ((d2 == self.d2) & (token < self.token));
        self.d2 = if take { d2 } else { self.d2 };
        self.token = if take { token } else { self.token };
    }
}

/// Meshes with more triangles take the facing scan without candidate cells (the build, ≈ 50 ms
/// on two cores at 1,000 triangles, grows with the triangle count).
pub const GRID_MAX_TRIANGLES: usize = 1024;

/// Triangles with 2·area ≤ `NEEDLE`·(longest edge)² are needles: their normalised cross product
/// may be off by more than ≈ 10⁻⁷ rad (its rounding is ≈ 10⁻¹⁶·longest²/(2·area)); meshes drop
/// them.
const NEEDLE: f64 = 1e-9;

/// The area and the cross product (b − a) × (c − a) of triangle `abc`, unless it is degenerate:
/// (almost) no area, or a needle.
fn proper(a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>) -> Option<(f64, Vector3<f64>)> {
    let n = (b - a).cross(&(c - a));
    let area = 0.5 * n.norm();
    let longest2 = [b - a, c - b, a - c].iter().map(|e| e.norm_squared()).fold(0.0, f64::max);
    (area > 1e-18 && 2.0 * area > NEEDLE * longest2).then_some((area, n))
}

/// Lanes of a [`BoundBlock`].
const LANES: usize = 8;

/// The distance bounds of up to eight facing triangles in single precision, relative to the
/// mesh's centre, as a structure of arrays: the bound tests of a whole block compile to a few
/// vector instructions. They only pre-select; every triangle they pass is re-tested in double
/// precision, so a margin (see [`TriMesh::closest_point_in_within`]) keeps them conservative.
#[derive(Debug, Clone, Copy)]
struct BoundBlock {
    cx: [f32; LANES],
    cy: [f32; LANES],
    cz: [f32; LANES],
    radius: [f32; LANES],
    nx: [f32; LANES],
    ny: [f32; LANES],
    nz: [f32; LANES],
    offset: [f32; LANES],
}

impl BoundBlock {
    const EMPTY: Self = Self {
        cx: [0.0; LANES],
        cy: [0.0; LANES],
        cz: [0.0; LANES],
        radius: [0.0; LANES],
        nx: [0.0; LANES],
        ny: [0.0; LANES],
        nz: [0.0; LANES],
        offset: [0.0; LANES],
    };

    /// Bit l set when lane l may be within `reach` of `q` by its bounding sphere (grown by
    /// `reach`) and its plane.
    #[inline]
    fn candidates(&self, q: [f32; 3], reach: f32) -> u32 {
        // A lane passes when both slacks are negative: the sign bit of the larger one (lanes are
        // computed independently and packed from sign bits, which compiles to vector compares
        // and a move-mask).
        let mut slack = [0f32; LANES];
        for (l, s) in slack.iter_mut().enumerate() {
            let (dx, dy, dz) = (q[0] - self.cx[l], q[1] - self.cy[l], q[2] - self.cz[l]);
            let r = self.radius[l] + reach;
            let sphere = dx * dx + dy * dy + dz * dz - r * r;
            let plane = (self.nx[l] * q[0] + self.ny[l] * q[1] + self.nz[l] * q[2] - self.offset[l]).abs() - reach;
            *s = if sphere > plane { sphere } else { plane };
        }
        negative_lanes(&slack)
    }
}

/// Bit l set where `slack[l]` is negative (its sign bit: compiles to a move-mask). The
/// pre-selections' margins keep every lane that must pass strictly below zero.
#[inline]
pub(super) fn negative_lanes(slack: &[f32; LANES]) -> u32 {
    // A move-mask (two on SSE2), which plain Rust cannot express.
    wide::f32x8::from(*slack).move_mask() as u32
}

/// Normals and first corners of eight leaf triangles (structure of arrays), in double precision
/// and in single precision relative to the mesh centre.
#[derive(Debug, Clone, Copy)]
struct FaceBlock {
    n: [[f64; LANES]; 3],
    a: [[f64; LANES]; 3],
    nf: [[f32; LANES]; 3],
    af: [[f32; LANES]; 3],
}

/// Bounding spheres and boxes of eight consecutive [`BoundBlock`]s (single precision, relative to
/// the mesh centre; boxes rounded outwards): one test skips a whole block of triangles.
#[derive(Debug, Clone, Copy)]
struct SphereGroup {
    cx: [f32; LANES],
    cy: [f32; LANES],
    cz: [f32; LANES],
    radius: [f32; LANES],
    lo: [[f32; LANES]; 3],
    hi: [[f32; LANES]; 3],
}

impl SphereGroup {
    /// Bit l set when block l may hold a triangle within `reach` of `q`: both its sphere and its
    /// box, grown by `reach`, contain `q`.
    #[inline]
    fn candidates(&self, q: [f32; 3], reach: f32) -> u32 {
        let mut slack = [0f32; LANES];
        for (l, s) in slack.iter_mut().enumerate() {
            let (dx, dy, dz) = (q[0] - self.cx[l], q[1] - self.cy[l], q[2] - self.cz[l]);
            let r = self.radius[l] + reach;
            let sphere = dx * dx + dy * dy + dz * dz - r * r;
            let bx = lane_box_dist2(&self.lo, &self.hi, l, q) - reach * reach;
            *s = if sphere > bx { sphere } else { bx };
        }
        negative_lanes(&slack)
    }
}

/// The triangles of a mesh that face one viewpoint (see [`TriMesh::facing_set`]): one bit per
/// triangle in leaf order, eight per block.
#[derive(Debug, Clone, Default)]
pub struct FacingSet {
    /// Per block of eight leaf triangles, the bits of those that face the viewpoint.
    facing: Vec<u8>,
    /// Per group of eight blocks, the bits of the blocks with a facing triangle.
    groups: Vec<u8>,
}

impl FacingSet {
    /// Whether no triangle faces the viewpoint.
    pub fn is_empty(&self) -> bool {
        self.groups.iter().all(|&g| g == 0)
    }

    /// Whether leaf triangle `token` faces the viewpoint.
    fn has(&self, token: u32) -> bool {
        let t = token as usize;
        self.facing.get(t / LANES).is_some_and(|&m| m >> (t % LANES) & 1 == 1)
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
    start: [f64x4; 3],
    edge: [f64x4; 3],
    outward: [f64x4; 3],
    inv_edge2: f64x4,
    normal: Vector3<f64>,
}

/// The per-edge values of [`ExactTri::lanes`] for a point p.
struct EdgeLanes {
    /// Whether the projection of p onto the plane lies inside the triangle (every edge-plane
    /// value ≤ 0), and the signed plane distance n·(p − a).
    inside: bool,
    s: f64,
    /// Per edge, the clamped parameter of the nearest point on it and the squared distance.
    t: [f64; 4],
    d2: [f64; 4],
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
    fn lanes(&self, p: &Vector3<f64>) -> EdgeLanes {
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
    fn pick(l: &EdgeLanes) -> f64 {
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
    fn closest_general(&self, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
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
    fn faces(&self, v: &Vector3<f64>) -> bool {
        facing_value(self.normal.into(), self.corners[0].into(), v) > 0.0
    }
}

/// Why a triangle list cannot make a mesh.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    #[error("the mesh has no triangles")]
    Empty,
    #[error("vertex {index} has a non-finite coordinate")]
    NonFinite { index: usize },
    #[error("triangle {triangle} refers to vertex {vertex}, but there are only {count} vertices")]
    BadIndex { triangle: usize, vertex: u32, count: usize },
    #[error("all triangles are degenerate (no area, or narrower than 1e-9 of their longest edge)")]
    ZeroArea,
}

impl TriMesh {
    /// Builds the mesh and its BVH. Degenerate triangles are dropped: those of (almost) no area
    /// and needles narrower than 10⁻⁹ of their longest edge (2·area ≤ 10⁻⁹·longest²), whose
    /// normal — a normalised cross product — could not be trusted to orient the surface or to
    /// bound distances by its plane (dropping one moves the surface by less than its width).
    pub fn new(vertices: Vec<Vector3<f64>>, triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        if triangles.is_empty() {
            return Err(MeshError::Empty);
        }
        if let Some(index) = vertices.iter().position(|v| !v.iter().all(|c| c.is_finite())) {
            return Err(MeshError::NonFinite { index });
        }
        for (t, tri) in triangles.iter().enumerate() {
            if let Some(&vertex) = tri.iter().find(|&&i| i as usize >= vertices.len()) {
                return Err(MeshError::BadIndex { triangle: t, vertex, count: vertices.len() });
            }
        }
        let mut tris = Vec::with_capacity(triangles.len());
        let mut normals = Vec::with_capacity(triangles.len());
        let mut area_cdf = Vec::with_capacity(triangles.len());
        let mut total = 0.0;
        for tri in triangles {
            let [a, b, c] = tri.map(|i| vertices[i as usize]);
            let Some((area, n)) = proper(&a, &b, &c) else { continue };
            total += area;
            tris.push(tri);
            normals.push(n.normalize());
            area_cdf.push(total);
        }
        if tris.is_empty() {
            return Err(MeshError::ZeroArea);
        }
        let mut mesh = Self {
            vertices,
            triangles: tris,
            normals,
            area_cdf,
            nodes: Vec::new(),
            cones: Vec::new(),
            order: Vec::new(),
            leaf_tris: Vec::new(),
            leaf_exact: Vec::new(),
            leaf_bounds: Vec::new(),
            centre: Vector3::zeros(),
            extent: 0.0,
            scan_blocks: Vec::new(),
            scan_groups: Vec::new(),
            face_blocks: Vec::new(),
            wide: Vec::new(),
            wide_depth: 0,
            grid: std::sync::OnceLock::new(),
        };
        mesh.build_bvh();
        Ok(mesh)
    }

    /// Total surface area (m²).
    pub fn area(&self) -> f64 {
        *self.area_cdf.last().unwrap_or(&0.0)
    }

    /// The three corners of triangle `t`.
    pub fn corners(&self, t: usize) -> [Vector3<f64>; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize])
    }

    /// Axis-aligned bounds (min, max) of the vertices.
    pub fn bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        let b = self.nodes[0].aabb();
        (b.min, b.max)
    }

    fn build_bvh(&mut self) {
        let n = self.triangles.len();
        let centroids: Vec<Vector3<f64>> = (0..n)
            .map(|t| {
                let [a, b, c] = self.corners(t);
                (a + b + c) / 3.0
            })
            .collect();
        self.order = (0..n as u32).collect();
        self.nodes = Vec::with_capacity(2 * n / LEAF_SIZE + 2);
        self.build_node(&centroids, 0, n);
        self.leaf_tris =
            self.order.iter().map(|&t| LeafTri::new(self.corners(t as usize), self.normals[t as usize])).collect();
        self.leaf_exact = self.leaf_tris.iter().map(|lt| ExactTri::new(lt.corners, lt.normal)).collect();
        let (lo, hi) = self.bounds();
        self.centre = (lo + hi) / 2.0;
        self.extent = (hi - lo).norm() / 2.0;
        let o = self.centre;
        self.leaf_bounds = self
            .leaf_tris
            .iter()
            .map(|lt| {
                let (c, n) = (lt.centre - o, lt.normal);
                let offset = n.dot(&(lt.corners[0] - o));
                [c.x, c.y, c.z, lt.radius, n.x, n.y, n.z, offset].map(|x| x as f32)
            })
            .collect();
        self.build_scan_blocks();
        self.wide.clear();
        self.wide_depth = self.collapse(0, 1);
    }

    /// Packs `leaf_bounds` eight to a block (leaf order keeps a block's triangles close together)
    /// and bounds each block by a sphere around its triangles' spheres (rounded up) and by the box
    /// of their corners.
    fn build_scan_blocks(&mut self) {
        let centre = self.centre;
        self.face_blocks = self
            .leaf_tris
            .chunks(LANES)
            .map(|chunk| {
                // Padding lanes (zero normal) never face anything.
                let mut f = FaceBlock {
                    n: [[0.0; LANES]; 3],
                    a: [[0.0; LANES]; 3],
                    nf: [[0.0; LANES]; 3],
                    af: [[0.0; LANES]; 3],
                };
                for (l, lt) in chunk.iter().enumerate() {
                    for k in 0..3 {
                        f.n[k][l] = lt.normal[k];
                        f.a[k][l] = lt.corners[0][k];
                        f.nf[k][l] = lt.normal[k] as f32;
                        f.af[k][l] = (lt.corners[0][k] - centre[k]) as f32;
                    }
                }
                f
            })
            .collect();
        self.scan_blocks = self
            .leaf_bounds
            .chunks(LANES)
            .map(|chunk| {
                let mut block = BoundBlock::EMPTY;
                for (l, b) in chunk.iter().enumerate() {
                    block.cx[l] = b[0];
                    block.cy[l] = b[1];
                    block.cz[l] = b[2];
                    block.radius[l] = b[3];
                    block.nx[l] = b[4];
                    block.ny[l] = b[5];
                    block.nz[l] = b[6];
                    block.offset[l] = b[7];
                }
                block
            })
            .collect();
        let o = self.centre;
        // Per block: sphere centre and radius, box corners (relative to the mesh centre).
        type Bounds = (Vector3<f64>, f64, Vector3<f64>, Vector3<f64>);
        let spheres: Vec<Bounds> = self
            .leaf_tris
            .chunks(LANES)
            .map(|chunk| {
                let c = chunk.iter().map(|t| t.centre).sum::<Vector3<f64>>() / chunk.len() as f64;
                let r = chunk.iter().map(|t| (t.centre - c).norm() + t.radius).fold(0.0, f64::max);
                let mut lo = Vector3::repeat(f64::INFINITY);
                let mut hi = -lo;
                for t in chunk {
                    for x in &t.corners {
                        lo = lo.inf(x);
                        hi = hi.sup(x);
                    }
                }
                (c - o, r * (1.0 + 1e-6) + 1e-12, lo - o, hi - o)
            })
            .collect();
        self.scan_groups = spheres
            .chunks(LANES)
            .map(|chunk| {
                let mut g = SphereGroup {
                    cx: [0.0; LANES],
                    cy: [0.0; LANES],
                    cz: [0.0; LANES],
                    radius: [0.0; LANES],
                    lo: [[0.0; LANES]; 3],
                    hi: [[0.0; LANES]; 3],
                };
                for (l, (c, r, lo, hi)) in chunk.iter().enumerate() {
                    g.cx[l] = c.x as f32;
                    g.cy[l] = c.y as f32;
                    g.cz[l] = c.z as f32;
                    g.radius[l] = *r as f32;
                    for k in 0..3 {
                        g.lo[k][l] = down(lo[k]);
                        g.hi[k][l] = up(hi[k]);
                    }
                }
                g
            })
            .collect();
    }

    /// Bounds of binary node `ni` relative to the mesh centre.
    fn child_bounds(&self, ni: usize) -> ChildBounds {
        let (n, c, o) = (&self.nodes[ni], &self.cones[ni], self.centre);
        ChildBounds {
            lo: [0, 1, 2].map(|k| n.min[k] as f64 - o[k]),
            hi: [0, 1, 2].map(|k| n.max[k] as f64 - o[k]),
            axis: c.axis.into(),
            cos: c.cos,
            sin: c.sin,
            centre: (c.centre - o).into(),
            radius: c.radius,
            thick: c.thick,
            lateral: c.lateral,
        }
    }

    /// Appends the wide node made of binary node `ni`'s descendants (the inner one with the
    /// largest box is opened until [`WIDTH`] remain) and, recursively, those below; returns the
    /// depth of the wide subtree below `depth`.
    fn collapse(&mut self, ni: usize, depth: usize) -> usize {
        let inner = |m: &Self, k: usize| m.nodes[k].count == 0;
        let area = |m: &Self, k: usize| {
            let e = [0, 1, 2].map(|a| (m.nodes[k].max[a] - m.nodes[k].min[a]) as f64);
            e[0] * e[1] + e[1] * e[2] + e[2] * e[0]
        };
        let mut kids = vec![ni];
        while kids.len() < WIDTH {
            let Some(i) = (0..kids.len())
                .filter(|&i| inner(self, kids[i]))
                .max_by(|&a, &b| area(self, kids[a]).total_cmp(&area(self, kids[b])).then(b.cmp(&a)))
            else {
                break;
            };
            let k = kids[i];
            kids[i] = k + 1;
            kids.insert(i + 1, self.nodes[k].start_or_right as usize);
        }
        let index = self.wide.len();
        self.wide.push(WideNode::empty());
        let mut deepest = depth;
        for (l, &k) in kids.iter().enumerate() {
            let child = if inner(self, k) {
                let at = self.wide.len() as u32;
                deepest = deepest.max(self.collapse(k, depth + 1));
                Child::Inner(at)
            } else {
                Child::Leaf { start: self.nodes[k].start_or_right, count: self.nodes[k].count }
            };
            let b = self.child_bounds(k);
            self.wide[index].set(l, &b, child);
        }
        deepest
    }

    fn build_node(&mut self, centroids: &[Vector3<f64>], start: usize, end: usize) -> usize {
        let mut bounds = Aabb::empty();
        let mut cb = Aabb::empty();
        for &t in &self.order[start..end] {
            for c in self.corners(t as usize) {
                bounds.grow(&c);
            }
            cb.grow(&centroids[t as usize]);
        }
        let index = self.nodes.len();
        let (cone_axis, cone_cos, cone_sin) = self.normal_cone(start, end);
        let centre = (bounds.min + bounds.max) / 2.0;
        let (mut radius, mut thick, mut lateral) = (0f64, 0f64, 0f64);
        for c in self.order[start..end].iter().flat_map(|&t| self.corners(t as usize)) {
            let d = c - centre;
            radius = radius.max(d.norm());
            thick = thick.max(cone_axis.dot(&d).abs());
            lateral = lateral.max(cone_axis.cross(&d).norm());
        }
        self.nodes.push(Node::new(&bounds, start as u32, (end - start) as u32));
        self.cones.push(Cone { axis: cone_axis, cos: cone_cos, sin: cone_sin, centre, radius, thick, lateral });
        if end - start <= LEAF_SIZE {
            return index;
        }
        let ext = cb.max - cb.min;
        let axis = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        let mid = (start + end) / 2;
        self.order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
            centroids[a as usize][axis].total_cmp(&centroids[b as usize][axis])
        });
        self.build_node(centroids, start, mid);
        let right = self.build_node(centroids, mid, end);
        self.nodes[index].start_or_right = right as u32;
        self.nodes[index].count = 0;
        index
    }

    fn normal_cone(&self, start: usize, end: usize) -> (Vector3<f64>, f64, f64) {
        let sum: Vector3<f64> = self.order[start..end].iter().map(|&t| self.normals[t as usize]).sum();
        let Some(axis) = sum.try_normalize(1e-9) else { return (Vector3::z(), -1.0, 0.0) };
        let c = self.order[start..end].iter().map(|&t| self.normals[t as usize].dot(&axis)).fold(1.0, f64::min);
        if c <= 1e-6 {
            return (axis, -1.0, 0.0);
        }
        (axis, c, (1.0 - c * c).max(0.0).sqrt())
    }

    /// Marks the triangles facing `v` (one bit per triangle in leaf order, which is spatially
    /// coherent), for [`Self::closest_point_in`].
    pub fn facing_set(&self, v: &Vector3<f64>, out: &mut FacingSet) {
        out.facing.clear();
        out.groups.clear();
        // Eight lanes at a time in single precision relative to the mesh centre, where the value
        // is farther from zero than the margin (100 times its rounding); the lanes within it
        // take the back-face test of `faces` (same expression), so the bits are those of `faces`.
        let q = v - self.centre;
        let margin = self.single_precision_margin(&q);
        let (qf, m) = ([q.x as f32, q.y as f32, q.z as f32], margin.unwrap_or(0.0) as f32);
        for f in &self.face_blocks {
            let exact =
                |l: usize| facing_value([f.n[0][l], f.n[1][l], f.n[2][l]], [f.a[0][l], f.a[1][l], f.a[2][l]], v);
            let (mut bits, mut unsure) = (0u32, (1u32 << LANES) - 1);
            if margin.is_some() {
                let (mut above, mut near) = ([0f32; LANES], [0f32; LANES]);
                for l in 0..LANES {
                    let value = f.nf[0][l] * (qf[0] - f.af[0][l])
                        + f.nf[1][l] * (qf[1] - f.af[1][l])
                        + f.nf[2][l] * (qf[2] - f.af[2][l]);
                    above[l] = m - value;
                    near[l] = value.abs() - m;
                }
                bits = negative_lanes(&above);
                unsure = negative_lanes(&near);
            }
            while unsure != 0 {
                let l = unsure.trailing_zeros() as usize;
                unsure &= unsure - 1;
                bits = (bits & !(1 << l)) | (((exact(l) > 0.0) as u32) << l);
            }
            out.facing.push(bits as u8);
        }
        for chunk in out.facing.chunks(LANES) {
            out.groups.push(chunk.iter().enumerate().fold(0u8, |m, (b, &bits)| m | (((bits != 0) as u8) << b)));
        }
    }

    /// Every triangle as facing (no visibility constraint: tactile data), for the facing-list
    /// queries.
    pub fn all_facing(&self, out: &mut FacingSet) {
        out.facing.clear();
        out.groups.clear();
        let n = self.leaf_tris.len();
        for b in 0..self.face_blocks.len() {
            let lanes = (n - b * LANES).min(LANES);
            out.facing.push(if lanes == LANES { u8::MAX } else { ((1u16 << lanes) - 1) as u8 });
        }
        for chunk in out.facing.chunks(LANES) {
            out.groups.push(chunk.iter().enumerate().fold(0u8, |m, (b, &bits)| m | (((bits != 0) as u8) << b)));
        }
    }

    /// Closest point to `p` among the triangles of `set` (from [`Self::facing_set`]) — faster than
    /// the tree for small meshes, where one set serves every point of a pose. Meshes of at most
    /// [`GRID_MAX_TRIANGLES`] triangles first walk the candidate list of the grid cell holding
    /// `p` (see `cells`), which settles most queries after a few triangles; the others, and larger
    /// meshes, scan the set with bounding-sphere and plane lower bounds, `hint` (a token returned
    /// earlier) seeding the bound. Ties go to the smaller token, so the answer does not depend on
    /// the hint or the path.
    pub fn closest_point_in(
        &self,
        p: &Vector3<f64>,
        set: &FacingSet,
        hint: Option<u32>,
    ) -> Option<(SurfacePoint, u32)> {
        self.closest_point_in_within(p, set, hint, 0.0)
    }

    /// [`Self::closest_point_in`] allowed to stop early: the distance returned is at most
    /// (1 + `tolerance`) times the exact one (`tolerance` = 0: exact). Triangles whose lower bound
    /// exceeds the best distance so far divided by (1 + `tolerance`) are skipped, so every
    /// skipped triangle is at least that far. With `tolerance` > 0 the answer may depend on the
    /// hint: pass `None` where results must not depend on evaluation order.
    pub fn closest_point_in_within(
        &self,
        p: &Vector3<f64>,
        set: &FacingSet,
        hint: Option<u32>,
        tolerance: f64,
    ) -> Option<(SurfacePoint, u32)> {
        self.facing_query(set, tolerance).closest(p, hint)
    }

    /// [`Self::closest_point_in_within`]'s squared distance and token only (the same values,
    /// without building the surface point).
    pub fn closest_dist2_in_within(
        &self,
        p: &Vector3<f64>,
        set: &FacingSet,
        hint: Option<u32>,
        tolerance: f64,
    ) -> Option<(f64, u32)> {
        self.facing_query(set, tolerance).dist2(p, hint)
    }

    /// The queries of [`Self::closest_point_in_within`] for one facing set and tolerance, with
    /// what they share (the candidate grid, the pruning rule) looked up once: for the many
    /// points of one pose.
    pub fn facing_query<'a>(&'a self, set: &'a FacingSet, tolerance: f64) -> FacingQuery<'a> {
        FacingQuery { mesh: self, set, grid: self.candidate_grid(), bound: Pruning::new(tolerance) }
    }

    /// The surface point and token of `best` (`None` if nothing was found).
    fn answer(&self, p: &Vector3<f64>, best: Best) -> Option<(SurfacePoint, u32)> {
        let (lt, ex) = (self.leaf_tris.get(best.token as usize)?, self.leaf_exact.get(best.token as usize)?);
        Some((SurfacePoint { point: ex.closest(p).1, normal: lt.normal }, best.token))
    }

    /// Tests leaf triangle `token` against `best` (ties to the smaller token).
    #[inline]
    fn test_leaf(&self, p: &Vector3<f64>, token: u32, best: &mut Best) {
        let Some(ex) = self.leaf_exact.get(token as usize) else { return };
        best.offer(ex.dist2(p), token);
    }

    /// Closest surface point to `p`; with `view`, only among triangles facing `view`.
    /// `None` when no triangle faces the viewpoint.
    pub fn closest_point(&self, p: &Vector3<f64>, view: Option<&Vector3<f64>>) -> Option<SurfacePoint> {
        self.closest_point_hinted(p, view, None).map(|(sp, _)| sp)
    }

    /// The candidate cells of the facing scan, built on first use; `None` for meshes of more than
    /// [`GRID_MAX_TRIANGLES`] triangles.
    fn candidate_grid(&self) -> Option<&CandidateGrid> {
        self.grid
            .get_or_init(|| {
                (self.leaf_tris.len() <= GRID_MAX_TRIANGLES).then(|| {
                    let (lo, hi) = self.bounds();
                    CandidateGrid::build(lo, hi, 0.5, 8192.0, &self.leaf_tris, &self.leaf_exact)
                })
            })
            .as_ref()
    }

    /// Whether the candidate grid has been built (for the tests: the tree path must not build it).
    #[cfg(test)]
    pub(crate) fn candidate_grid_built(&self) -> bool {
        self.grid.get().is_some()
    }

    /// The margin of the single-precision pre-selections for a point `q` relative to the mesh
    /// centre: f32 rounding is ≈ 10⁻⁷ of the coordinates, the margin 10⁻⁵ of |q| plus the mesh's
    /// half diagonal. `None` beyond 10⁶ m, where the double-precision paths serve instead.
    fn single_precision_margin(&self, q: &Vector3<f64>) -> Option<f64> {
        let n = q.norm();
        (n < 1e6).then_some(1e-5 * (n + self.extent))
    }

    /// Whether triangle `t` faces the viewpoint `v` (back-face test).
    #[inline]
    pub fn faces(&self, t: usize, v: &Vector3<f64>) -> bool {
        let (n, a) = (&self.normals[t], &self.vertices[self.triangles[t][0] as usize]);
        facing_value([n.x, n.y, n.z], [a.x, a.y, a.z], v) > 0.0
    }

    /// The full query: closest point to `p` and a token of its triangle (its position in the
    /// tree's leaf order, the tokens of [`Self::closest_point_in`]), among the triangles facing
    /// `view` when given. `hint` is a token likely to be the answer (e.g. the answer for a nearby
    /// pose): it only seeds the search bound, so the answer does not depend on it. Ties are
    /// broken by the smaller token and pruning keeps near-ties, so the answer is the
    /// lexicographic minimum of (distance, token) whatever the traversal order.
    pub fn closest_point_hinted(
        &self,
        p: &Vector3<f64>,
        view: Option<&Vector3<f64>>,
        hint: Option<u32>,
    ) -> Option<(SurfacePoint, u32)> {
        self.closest_point_within(p, view, hint, 0.0)
    }

    /// [`Self::closest_point_hinted`] allowed to stop early: the distance returned is at most
    /// (1 + `tolerance`) times the exact one (`tolerance` = 0: exact). A subtree or triangle is
    /// skipped when its lower bound exceeds the best distance so far divided by
    /// (1 + `tolerance`). With `tolerance` > 0 the answer may depend on the hint: pass `None`
    /// where results must not depend on evaluation order.
    pub fn closest_point_within(
        &self,
        p: &Vector3<f64>,
        view: Option<&Vector3<f64>>,
        hint: Option<u32>,
        tolerance: f64,
    ) -> Option<(SurfacePoint, u32)> {
        let mut best_d2 = f64::INFINITY;
        let mut best: Option<(SurfacePoint, u32)> = None;
        let consider = |t: usize,
                        normal: &Vector3<f64>,
                        (d2, x): (f64, Vector3<f64>),
                        best_d2: &mut f64,
                        best: &mut Option<(SurfacePoint, u32)>| {
            if d2 < *best_d2 || (d2 == *best_d2 && best.as_ref().is_some_and(|b| (t as u32) < b.1)) {
                *best_d2 = d2;
                *best = Some((SurfacePoint { point: x, normal: *normal }, t as u32));
            }
        };
        // The hint's own leaf record (corners and normal in one place, no lookups in the mesh's
        // arrays).
        if let Some((h, lt)) = hint.and_then(|h| Some((h as usize, self.leaf_tris.get(h as usize)?))) {
            if view.is_none_or(|v| lt.faces(v)) {
                consider(h, &lt.normal, lt.closest_general(p), &mut best_d2, &mut best);
            }
        }
        let pruning = Pruning::new(tolerance);
        let bound = |d2: f64| pruning.lim(d2);
        // The triangles of one leaf (contiguous in `leaf_tris`): sphere and plane lower bounds,
        // then the facing test, then the exact distance.
        let leaf = |s: usize, count: usize, best_d2: &mut f64, best: &mut Option<(SurfacePoint, u32)>| {
            for (t, lt) in self.leaf_tris[s..s + count].iter().enumerate().map(|(i, lt)| (s + i, lt)) {
                let dc = (p - lt.centre).norm() - lt.radius;
                let lim = bound(*best_d2);
                if dc > 0.0 && dc * dc > lim {
                    continue;
                }
                let plane = lt.normal.dot(p) - lt.offset;
                if plane * plane > lim {
                    continue;
                }
                if !view.is_none_or(|v| lt.faces(v)) {
                    continue;
                }
                consider(t, &lt.normal, lt.closest_general(p), best_d2, best);
            }
        };
        let q = p - self.centre;
        let vq = view.map(|v| v - self.centre);
        // The wide tree's single-precision tests need coordinates well inside f32's range; far
        // points (or viewpoints) take the binary tree, with the same answers.
        let margin = self.single_precision_margin(&q);
        let view_margin = vq.map(|v| self.single_precision_margin(&v));
        if margin.is_some() && view_margin.is_none_or(|m| m.is_some()) && (WIDTH - 1) * self.wide_depth < WIDE_STACK {
            let margin = margin.unwrap_or_default();
            let reach2 = |best_d2: f64| {
                let r = bound(best_d2).sqrt() + margin;
                r * r
            };
            let qf = [q.x as f32, q.y as f32, q.z as f32];
            let vf = vq.zip(view_margin.flatten()).map(|(v, m)| ([v.x as f32, v.y as f32, v.z as f32], m as f32));
            // The pruning bound, and its single-precision value rounded up (a superset: the
            // single-precision tests only pre-select), updated when a leaf improves the best.
            let mut lim = reach2(best_d2);
            let mut limf = up(lim).next_up();
            // Entries: a child and its box distance. Each level pops one entry and pushes at most
            // WIDTH, so the depth test above keeps the stack within its 64 entries (1 KB; the
            // 4 KB array of a 256-entry stack cost ≈ 5 % of a dense-mesh run to zero).
            let mut stack = [(Child::Empty, 0f32); WIDE_STACK];
            stack[0] = (Child::Inner(0), 0f32);
            let mut top = 1usize;
            while top > 0 {
                top -= 1;
                let (child, box_d2) = stack[top];
                if box_d2 > limf {
                    continue;
                }
                match child {
                    Child::Leaf { start, count } => {
                        // Single-precision bounds first (32 contiguous bytes per triangle): the
                        // full triangle records are read only for triangles that pass.
                        let (start, count) = (start as usize, count as usize);
                        let reach = (bound(best_d2).sqrt() + margin) as f32;
                        for (i, b) in self.leaf_bounds[start..start + count].iter().enumerate() {
                            let (dx, dy, dz) = (qf[0] - b[0], qf[1] - b[1], qf[2] - b[2]);
                            let r = b[3] + reach;
                            let plane = (b[4] * qf[0] + b[5] * qf[1] + b[6] * qf[2] - b[7]).abs();
                            if dx * dx + dy * dy + dz * dz <= r * r && plane <= reach {
                                leaf(start + i, 1, &mut best_d2, &mut best);
                            }
                        }
                        lim = reach2(best_d2);
                        limf = up(lim).next_up();
                    }
                    Child::Inner(ni) => {
                        let node = &self.wide[ni as usize];
                        let d2 = node.lower_dist2(qf);
                        let near = negative_lanes(&d2.map(|d| d - limf));
                        let mut mask = near & node.occupied;
                        // The cone tests (which depend on the viewpoint only) where a box is near.
                        if let (Some((v, m)), true) = (vf, mask != 0) {
                            mask &= node.may_face(v, m);
                        }
                        // Near children are pushed by insertion in decreasing distance: the
                        // nearest is popped first.
                        let base = top;
                        while mask != 0 {
                            let l = mask.trailing_zeros() as usize;
                            mask &= mask - 1;
                            let mut k = top;
                            while k > base && stack[k - 1].1 < d2[l] {
                                stack[k] = stack[k - 1];
                                k -= 1;
                            }
                            stack[k] = (node.child[l], d2[l]);
                            top += 1;
                        }
                    }
                    Child::Empty => {}
                }
            }
            return best;
        }
        // The tree is balanced (median splits), so its depth is ≤ log2(n) + 1 < 64. Each stack
        // entry carries its box distance, computed when its parent was expanded.
        let mut stack = [(0u32, 0.0f64); 64];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let (ni, box_d2) = stack[top];
            if box_d2 > bound(best_d2) {
                continue;
            }
            let node = &self.nodes[ni as usize];
            if view.is_some_and(|v| self.cones[ni as usize].all_back_facing(v)) {
                continue;
            }
            if node.count > 0 {
                leaf(node.start_or_right as usize, node.count as usize, &mut best_d2, &mut best);
            } else {
                let left = ni + 1;
                let right = node.start_or_right;
                let dl = self.nodes[left as usize].dist2(p);
                let dr = self.nodes[right as usize].dist2(p);
                let lim = bound(best_d2);
                let (near, far) = if dl < dr { ((left, dl), (right, dr)) } else { ((right, dr), (left, dl)) };
                if far.1 <= lim {
                    stack[top] = far;
                    top += 1;
                }
                if near.1 <= lim {
                    stack[top] = near;
                    top += 1;
                }
            }
        }
        best
    }

    /// Smallest ray parameter t in (ε, tmax) where `origin + t·dir` hits a triangle.
    pub fn ray_cast(&self, origin: &Vector3<f64>, dir: &Vector3<f64>, tmax: f64) -> Option<f64> {
        let inv_d = dir.map(|c| if c.abs() > 1e-300 { 1.0 / c } else { 1e300_f64.copysign(c) });
        let mut best = tmax;
        let mut hit = false;
        let mut stack: Vec<u32> = vec![0];
        while let Some(ni) = stack.pop() {
            let node = &self.nodes[ni as usize];
            if !node.aabb().ray_hit(origin, &inv_d, best) {
                continue;
            }
            if node.count > 0 {
                let s = node.start_or_right as usize;
                for &t in &self.order[s..s + node.count as usize] {
                    let [a, b, c] = self.corners(t as usize);
                    if let Some(tt) = ray_triangle(origin, dir, &a, &b, &c) {
                        if tt > 1e-9 && tt < best {
                            best = tt;
                            hit = true;
                        }
                    }
                }
            } else {
                stack.push(ni + 1);
                stack.push(node.start_or_right);
            }
        }
        hit.then_some(best)
    }

    /// A point drawn uniformly (by area) on the surface.
    pub fn sample_surface<R: Rng + ?Sized>(&self, rng: &mut R) -> SurfacePoint {
        let u = rng.random_range(0.0..self.area());
        let t = self.area_cdf.partition_point(|&c| c < u).min(self.triangles.len() - 1);
        let [a, b, c] = self.corners(t);
        let (mut r1, mut r2): (f64, f64) = (rng.random(), rng.random());
        if r1 + r2 > 1.0 {
            r1 = 1.0 - r1;
            r2 = 1.0 - r2;
        }
        SurfacePoint { point: a + (b - a) * r1 + (c - a) * r2, normal: self.normals[t] }
    }
}

/// n·(v − a) for a triangle with unit normal `n` and corner `a`: positive when it faces `v`. One
/// expression (one rounding order) for [`TriMesh::faces`] and the blocked [`TriMesh::facing_set`].
#[inline]
fn facing_value(n: [f64; 3], a: [f64; 3], v: &Vector3<f64>) -> f64 {
    n[0] * (v.x - a[0]) + n[1] * (v.y - a[1]) + n[2] * (v.z - a[2])
}

/// The pruning rule of a search: the squared pruning distance for a best squared distance.
/// Exact searches prune only what is clearly farther than the best, so near-ties are always
/// compared; with a relative `tolerance` τ > 0, everything farther than best/(1 + τ).
#[derive(Debug, Clone, Copy)]
struct Pruning {
    shrink: f64,
    floor: f64,
}

impl Pruning {
    fn new(tolerance: f64) -> Self {
        if tolerance > 0.0 {
            Self { shrink: 1.0 / ((1.0 + tolerance) * (1.0 + tolerance)), floor: 0.0 }
        } else {
            Self { shrink: 1.0 + 1e-9, floor: 1e-30 }
        }
    }

    #[inline]
    fn lim(&self, d2: f64) -> f64 {
        d2 * self.shrink + self.floor
    }
}

/// The facing-set queries of one pose (see [`TriMesh::facing_query`]).
#[derive(Debug, Clone, Copy)]
pub struct FacingQuery<'a> {
    mesh: &'a TriMesh,
    set: &'a FacingSet,
    grid: Option<&'a CandidateGrid>,
    bound: Pruning,
}

impl FacingQuery<'_> {
    /// [`TriMesh::closest_point_in_within`] of the query's set and tolerance.
    pub fn closest(&self, p: &Vector3<f64>, hint: Option<u32>) -> Option<(SurfacePoint, u32)> {
        self.mesh.answer(p, self.search(p, hint))
    }

    /// [`TriMesh::closest_dist2_in_within`] of the query's set and tolerance.
    #[inline]
    pub fn dist2(&self, p: &Vector3<f64>, hint: Option<u32>) -> Option<(f64, u32)> {
        let best = self.search(p, hint);
        (best.token != Best::NONE.token).then_some((best.d2, best.token))
    }

    /// The facing-set search of [`TriMesh::closest_point_in_within`].
    fn search(&self, p: &Vector3<f64>, hint: Option<u32>) -> Best {
        let (mesh, set) = (self.mesh, self.set);
        let bound = |d2: f64| self.bound.lim(d2);
        let (mut best, settled) = self.walk(p);
        if settled {
            return best;
        }
        if let Some(h) = hint.filter(|&h| set.has(h) && (h as usize) < mesh.leaf_tris.len()) {
            mesh.test_leaf(p, h, &mut best);
        }
        // The bound and its square root change only when the best improves.
        let mut lim = bound(best.d2);
        let mut root = lim.sqrt();
        // Single-precision pre-selection relative to the mesh centre: a group of eight blocks (by
        // their spheres and boxes), then a block of eight triangles (by their spheres and planes)
        // at a time; `margin` covers its rounding (≈ 10⁻⁷ relative: the margin is 100 times that,
        // well under a micrometre for a hand-sized object). It skips only triangles farther than
        // the pruning bound, so exact answers are those of a plain scan (tolerant ones may differ,
        // within the tolerance). Far points skip it.
        let q = p - mesh.centre;
        let margin = mesh.single_precision_margin(&q);
        let far = margin.is_none();
        let margin = margin.unwrap_or(0.0);
        let qf = [q.x as f32, q.y as f32, q.z as f32];
        let (px, py, pz) = (p.x, p.y, p.z);
        // A set made for another mesh (or never filled) only yields bits that index this one.
        for (g, group) in mesh.scan_groups.iter().enumerate() {
            let mut blocks = set.groups.get(g).map_or(0, |&b| b as u32);
            if blocks != 0 && !far {
                blocks &= group.candidates(qf, (root + margin) as f32);
            }
            while blocks != 0 {
                let bi = g * LANES + blocks.trailing_zeros() as usize;
                blocks &= blocks - 1;
                let (Some(block), Some(&bits)) = (mesh.scan_blocks.get(bi), set.facing.get(bi)) else { break };
                let mut mask = bits as u32;
                if !far {
                    mask &= block.candidates(qf, (root + margin) as f32);
                }
                while mask != 0 {
                    let k = bi * LANES + mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    let Some(lt) = mesh.leaf_tris.get(k) else { break };
                    // Sphere bound without a square root: |p − c| − r > √lim ⇔ |p − c|² > (r + √lim)².
                    let (dx, dy, dz) = (px - lt.centre.x, py - lt.centre.y, pz - lt.centre.z);
                    let reach = lt.radius + root;
                    if dx * dx + dy * dy + dz * dz > reach * reach {
                        continue;
                    }
                    let plane = lt.plane(p);
                    if plane * plane > lim {
                        continue;
                    }
                    mesh.test_leaf(p, k as u32, &mut best);
                    lim = bound(best.d2);
                    root = lim.sqrt();
                }
            }
        }
        best
    }

    /// The candidate-cell search of the facing scan (see `cells`): walks the list of the cell
    /// holding `p` in order of its lower bounds, testing the facing triangles, and returns the
    /// best found and whether it is the answer — the first entry past the pruning bound ends the
    /// search, and once the list is done its cutoff bounds every triangle it leaves out. `false`
    /// (the scan must go on from the best found) outside the grid or when the cutoff is within
    /// the bound.
    fn walk(&self, p: &Vector3<f64>) -> (Best, bool) {
        let (mesh, set) = (self.mesh, self.set);
        let bound = |d2: f64| self.bound.lim(d2);
        let mut best = Best::NONE;
        let Some((entries, cutoff, r)) = self.grid.and_then(|g| g.cell(p)) else { return (best, false) };
        // Lower bounds from the triangle inequality: d(p, t) ≥ d(centre, t) − |p − centre|
        // (clamped at 0, which is never beyond: `lim` > 0 or, for a point on the surface, = 0).
        let beyond = |dist: f64, lim: f64| {
            let lb = (dist - r).max(0.0);
            lb * lb > lim
        };
        // Until a first triangle is tested the bound is open and no entry can end the walk: skip
        // to the first facing entry, test it, then go on.
        let Some(first) = entries.iter().position(|e| set.has(e.token)) else {
            return (best, beyond(cutoff, bound(best.d2)));
        };
        mesh.test_leaf(p, entries[first].token, &mut best);
        let mut lim = bound(best.d2);
        for e in &entries[first + 1..] {
            if beyond(e.dist as f64, lim) {
                return (best, true);
            }
            if !set.has(e.token) {
                continue;
            }
            let Some(lt) = mesh.leaf_tris.get(e.token as usize) else { continue };
            let plane = lt.plane(p);
            if plane * plane > lim {
                continue;
            }
            mesh.test_leaf(p, e.token, &mut best);
            lim = bound(best.d2);
        }
        (best, beyond(cutoff, lim))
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
fn ray_triangle(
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn brute(mesh: &TriMesh, p: &Vector3<f64>, view: Option<&Vector3<f64>>) -> Option<f64> {
        (0..mesh.triangles.len())
            .filter(|&t| view.is_none_or(|v| mesh.normals[t].dot(&(v - mesh.corners(t)[0])) > 0.0))
            .map(|t| {
                let [a, b, c] = mesh.corners(t);
                (closest_on_triangle(p, &a, &b, &c) - p).norm()
            })
            .reduce(f64::min)
    }

    #[test]
    fn bvh_query_equals_brute_force() {
        let mesh = blob_mesh(0.04, 20, 30);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..300 {
            let p = crate::math::sample_unit_ball(&mut rng) * 0.1;
            let v = crate::math::sample_unit_vector(&mut rng) * 0.4;
            for view in [None, Some(&v)] {
                let got = mesh.closest_point(&p, view).map(|s| (s.point - p).norm());
                let want = brute(&mesh, &p, view);
                match (got, want) {
                    (Some(g), Some(w)) => assert!((g - w).abs() < 1e-12, "{g} vs {w}"),
                    (g, w) => assert_eq!(g.is_some(), w.is_some()),
                }
            }
        }
    }

    #[test]
    fn single_precision_preselection_misses_nothing_on_the_surface_or_far_from_the_origin() {
        // The wide tree and the facing scan pre-select in f32 relative to the mesh centre; on a
        // mesh 130 m from the origin (f32 spacing there: 8 µm) and for points on or within
        // millimetres of the surface (where a rounding error would pick the wrong triangle),
        // both must still agree with brute force in f64, as must far points and viewpoints
        // (which take the double-precision binary tree).
        let blob = blob_mesh(0.03, 14, 20);
        let offset = Vector3::new(120.0, -45.0, 30.0);
        let mesh = TriMesh::new(blob.vertices.iter().map(|v| v + offset).collect(), blob.triangles.clone()).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let mut set = FacingSet::default();
        for i in 0..600 {
            let s = mesh.sample_surface(&mut rng);
            let p = match i % 4 {
                0 => s.point,
                1 | 2 => s.point + s.normal * rng.random_range(-0.003..0.003),
                _ => offset + crate::math::sample_unit_vector(&mut rng) * 1e7,
            };
            let v = if i % 7 == 0 {
                offset + crate::math::sample_unit_vector(&mut rng) * 1e7
            } else {
                offset + crate::math::sample_unit_vector(&mut rng) * 0.4
            };
            mesh.facing_set(&v, &mut set);
            let hint = Some(rng.random_range(0..mesh.triangles.len() as u32));
            for view in [None, Some(&v)] {
                let want = brute(&mesh, &p, view).unwrap();
                let tree = mesh.closest_point_hinted(&p, view, hint).unwrap().0;
                let got = (tree.point - p).norm();
                assert!((got - want).abs() <= 1e-12 * (1.0 + want), "tree {got} vs {want} at {p:?}");
            }
            if !set.is_empty() {
                let want = brute(&mesh, &p, Some(&v)).unwrap();
                let got = (mesh.closest_point_in(&p, &set, hint).unwrap().0.point - p).norm();
                assert!((got - want).abs() <= 1e-12 * (1.0 + want), "scan {got} vs {want} at {p:?}");
            }
        }
    }

    #[test]
    fn edge_plane_closest_point_equals_the_general_routine() {
        // Random triangles (obtuse, thin, and needles, which meshes drop) far from and near the
        // origin, and points around them: the exact test's closest point (projection or edge
        // clamp) agrees with Ericson's routine, and lies on the triangle.
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let (mut interior, mut boundary, mut slivers) = (0, 0, 0);
        for i in 0..4000 {
            let base =
                Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 0.0) * 100.0 * (i % 2) as f64;
            let a = base + crate::math::sample_unit_ball(&mut rng) * 0.02;
            let b = base + crate::math::sample_unit_ball(&mut rng) * 0.02;
            let thin = [1.0, 1e-3, 1e-12][i % 3];
            let c = a + (b - a) * rng.random::<f64>() + crate::math::sample_unit_ball(&mut rng) * 0.02 * thin;
            let n = (b - a).cross(&(c - a));
            let Some(normal) = n.try_normalize(0.0) else { continue };
            if proper(&a, &b, &c).is_none() {
                // A mesh of it alone has nothing left.
                assert_eq!(TriMesh::new(vec![a, b, c], vec![[0, 1, 2]]).unwrap_err(), MeshError::ZeroArea);
                slivers += 1;
                continue;
            }
            let ex = ExactTri::new([a, b, c], normal);
            for k in 0..4 {
                // Half of the points above the triangle's interior, half anywhere around it.
                let (u, v) = (rng.random::<f64>(), rng.random::<f64>());
                let (u, v) = if u + v > 1.0 { (1.0 - u, 1.0 - v) } else { (u, v) };
                let p = if k % 2 == 0 {
                    a + (b - a) * u + (c - a) * v + normal * rng.random_range(-0.01..0.01)
                } else {
                    (a + b + c) / 3.0 + crate::math::sample_unit_ball(&mut rng) * 0.04
                };
                let (d2, x) = ex.closest(&p);
                let want = (closest_on_triangle(&p, &a, &b, &c) - p).norm();
                assert!((d2.sqrt() - want).abs() <= 1e-12 * (1.0 + base.norm()), "{} vs {want}", d2.sqrt());
                assert!((d2.sqrt() - (p - x).norm()).abs() <= 1e-12 * (1.0 + base.norm()), "{d2} vs the point's");
                assert_eq!(d2, ex.dist2(&p));
                // On the triangle: in its plane and inside its edges (to rounding).
                let tol = 1e-12 * (1.0 + base.norm());
                assert!(normal.dot(&(x - a)).abs() <= tol, "off the plane");
                for (u, v) in [(a, b), (b, c), (c, a)] {
                    assert!(normal.dot(&(v - u).cross(&(x - u))) >= -tol * (v - u).norm(), "outside an edge");
                }
                let inside = (d2 - normal.dot(&(p - a)).powi(2)).abs() <= 1e-9 * d2;
                interior += inside as usize;
                boundary += !inside as usize;
            }
        }
        assert!(interior > 1000 && boundary > 1000 && slivers > 500, "{interior} {boundary} {slivers}");
    }

    #[test]
    fn near_ties_across_an_edge_survive_the_single_precision_preselection() {
        // A point 1 mm above a triangle, 0.5 µm inside one of its edges: the neighbour across the
        // edge is farther by ~10⁻¹⁰ m, less than f32 rounding of the bounds (~10⁻⁹ m). With the
        // neighbour as the hint, a pre-selection without its margin rejects the true triangle.
        let blob = blob_mesh(0.03, 14, 20);
        let offset = Vector3::new(120.0, -45.0, 30.0);
        let mesh = TriMesh::new(blob.vertices.iter().map(|v| v + offset).collect(), blob.triangles.clone()).unwrap();
        let mut set = FacingSet::default();
        for t in (0..mesh.triangles.len()).step_by(3) {
            let [a, b, c] = mesh.corners(t);
            let edge_mid = (a + b) / 2.0;
            let inward = ((a + b + c) / 3.0 - edge_mid).normalize();
            let p = edge_mid + inward * 5e-7 + mesh.normals[t] * 1e-3;
            let v = p + mesh.normals[t] * 0.4;
            let mut ranked: Vec<(f64, u32)> = (0..mesh.triangles.len())
                .filter(|&u| mesh.faces(u, &v))
                .map(|u| {
                    let [a, b, c] = mesh.corners(u);
                    ((closest_on_triangle(&p, &a, &b, &c) - p).norm(), u as u32)
                })
                .collect();
            ranked.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            let (want, second) = (ranked[0].0, ranked[1].1);
            mesh.facing_set(&v, &mut set);
            let token = mesh.order.iter().position(|&t| t == second).unwrap() as u32;
            let scan = (mesh.closest_point_in(&p, &set, Some(token)).unwrap().0.point - p).norm();
            let tree = (mesh.closest_point_hinted(&p, Some(&v), Some(token)).unwrap().0.point - p).norm();
            // Within a few roundings of coordinates ≈ 130 m (ulp 2.8·10⁻¹⁴ m), far below the gap
            // to the neighbour (~10⁻¹⁰ m): the queries compute the closest point by their own
            // formula, not by `closest_on_triangle`.
            for got in [scan, tree] {
                assert!((got - want).abs() <= 1e-13, "{got} vs {want} (gap {:.1e})", ranked[1].0 - want);
            }
        }
    }

    #[test]
    fn a_facing_set_never_filled_or_made_for_another_mesh_does_not_panic() {
        let small = box_mesh(Vector3::new(0.01, 0.02, 0.03));
        let big = blob_mesh(0.03, 12, 16);
        let p = Vector3::new(0.0, 0.0, 0.1);
        assert!(small.closest_point_in(&p, &FacingSet::default(), Some(3)).is_none());
        let mut set = FacingSet::default();
        big.facing_set(&Vector3::new(0.0, 0.0, 0.5), &mut set);
        // Answers from a foreign set are meaningless but must stay inside the mesh.
        let got = small.closest_point_in(&p, &set, Some(500));
        assert!(got.is_none_or(|(_, token)| (token as usize) < small.triangles.len()));
    }

    #[test]
    fn wide_nodes_hold_every_leaf_once() {
        // Collapsing the binary tree keeps each of its leaves exactly once, so every triangle is
        // reachable from the wide root.
        for mesh in [blob_mesh(0.03, 3, 3), blob_mesh(0.03, 12, 16), box_mesh(Vector3::new(0.01, 0.02, 0.03))] {
            let mut seen = vec![0u32; mesh.triangles.len()];
            for node in &mesh.wide {
                for child in node.child {
                    if let Child::Leaf { start, count } = child {
                        for &t in &mesh.order[start as usize..(start + count) as usize] {
                            seen[t as usize] += 1;
                        }
                    }
                }
            }
            assert!(seen.iter().all(|&n| n == 1), "{seen:?}");
            assert!((WIDTH - 1) * mesh.wide_depth < WIDE_STACK);
        }
    }

    #[test]
    fn wide_lane_bounds_never_exceed_the_distance_to_their_triangles() {
        // Each lane's lower bound (box and disc) must stay below the true distance to every
        // triangle under it, up to the single-precision margin, for points on, near and far
        // from a smooth dense surface (where the disc is thin and tight), a box (flat faces,
        // sharp edges) and a blob 130 m from the origin.
        fn under(mesh: &TriMesh, child: Child, out: &mut Vec<usize>) {
            match child {
                Child::Leaf { start, count } => {
                    out.extend(mesh.order[start as usize..(start + count) as usize].iter().map(|&t| t as usize))
                }
                Child::Inner(i) => mesh.wide[i as usize].child.iter().for_each(|&c| under(mesh, c, out)),
                Child::Empty => {}
            }
        }
        let far = blob_mesh(0.03, 14, 20);
        let offset = Vector3::new(120.0, -45.0, 30.0);
        let far = TriMesh::new(far.vertices.iter().map(|v| v + offset).collect(), far.triangles.clone()).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(23);
        let (mut tight, mut total) = (0usize, 0usize);
        for mesh in [blob_mesh(0.04, 40, 60), box_mesh(Vector3::new(0.01, 0.02, 0.03)), far] {
            let lists: Vec<Vec<Vec<usize>>> = mesh
                .wide
                .iter()
                .map(|n| {
                    n.child
                        .iter()
                        .map(|&c| {
                            let mut v = Vec::new();
                            under(&mesh, c, &mut v);
                            v
                        })
                        .collect()
                })
                .collect();
            for i in 0..300 {
                let s = mesh.sample_surface(&mut rng);
                let p = match i % 3 {
                    0 => s.point,
                    1 => s.point + s.normal * rng.random_range(-0.01..0.01),
                    _ => mesh.centre + crate::math::sample_unit_ball(&mut rng) * 0.2,
                };
                let q = p - mesh.centre;
                let margin = mesh.single_precision_margin(&q).unwrap();
                let lb = |node: &WideNode| node.lower_dist2([q.x as f32, q.y as f32, q.z as f32]);
                for (node, lists) in mesh.wide.iter().zip(&lists) {
                    for (l, (bound, tris)) in lb(node).iter().zip(lists).enumerate() {
                        let Some(d) = tris
                            .iter()
                            .map(|&t| {
                                let [a, b, c] = mesh.corners(t);
                                (closest_on_triangle(&p, &a, &b, &c) - p).norm()
                            })
                            .reduce(f64::min)
                        else {
                            assert!(bound.is_infinite(), "empty lane {l}");
                            continue;
                        };
                        let b = (*bound as f64).sqrt();
                        assert!(b <= d + margin, "lane bound {b} above distance {d} (margin {margin})");
                        total += 1;
                        tight += (b >= 0.9 * d) as usize;
                    }
                }
            }
        }
        // The bounds are not vacuous: most lanes are bounded within 10 % of their distance.
        assert!(tight * 2 > total, "{tight} of {total} tight");
    }

    #[test]
    fn facing_set_scan_and_hinted_queries_equal_brute_force_whatever_the_hint() {
        let mesh = blob_mesh(0.03, 8, 10);
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let mut set = FacingSet::default();
        for _ in 0..300 {
            let p = crate::math::sample_unit_ball(&mut rng) * 0.06;
            let v = crate::math::sample_unit_vector(&mut rng) * 0.4;
            mesh.facing_set(&v, &mut set);
            let want = brute(&mesh, &p, Some(&v)).unwrap();
            let plain = mesh.closest_point_in(&p, &set, None).unwrap();
            assert!(((plain.0.point - p).norm() - want).abs() < 1e-12);
            // The distance-only query gives the same token, and the distance of its point (to
            // rounding: the exact test computes the distance from the edge offsets, not from
            // the point).
            let (d2, token) = mesh.closest_dist2_in_within(&p, &set, None, 0.0).unwrap();
            assert_eq!(token, plain.1);
            assert!((d2.sqrt() - (plain.0.point - p).norm()).abs() < 1e-15, "{d2}");
            let tree = mesh.closest_point_hinted(&p, Some(&v), None).unwrap();
            assert!(((tree.0.point - p).norm() - want).abs() < 1e-12);
            for _ in 0..3 {
                let h = rng.random_range(0..mesh.triangles.len() as u32);
                assert_eq!(mesh.closest_point_in(&p, &set, Some(h)).unwrap(), plain, "scan answer depends on the hint");
                assert_eq!(
                    mesh.closest_point_hinted(&p, Some(&v), Some(h)).unwrap(),
                    tree,
                    "tree answer depends on the hint"
                );
            }
        }
    }

    #[test]
    fn tolerant_queries_stay_within_their_factor_of_the_exact_distance() {
        // 2,400 triangles take the scan alone, 160 the candidate cells first.
        for mesh in [blob_mesh(0.03, 30, 40), blob_mesh(0.03, 8, 10)] {
            tolerant_queries_within_their_factor(&mesh);
        }
    }

    fn tolerant_queries_within_their_factor(mesh: &TriMesh) {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        let mut set = FacingSet::default();
        let (mut looser, mut total) = (0, 0);
        for _ in 0..300 {
            let p = crate::math::sample_unit_ball(&mut rng) * 0.08;
            let v = crate::math::sample_unit_vector(&mut rng) * 0.4;
            mesh.facing_set(&v, &mut set);
            let want = brute(mesh, &p, Some(&v)).unwrap();
            for tau in [0.05, 0.5] {
                let hint = Some(rng.random_range(0..mesh.triangles.len() as u32));
                let scan = mesh.closest_point_in_within(&p, &set, hint, tau).unwrap().0;
                let tree = mesh.closest_point_within(&p, Some(&v), hint, tau).unwrap().0;
                for got in [(scan.point - p).norm(), (tree.point - p).norm()] {
                    assert!(got >= want - 1e-12 && got <= (1.0 + tau) * want + 1e-12, "{got} vs {want}, τ {tau}");
                    looser += (got > want + 1e-12) as u32;
                    total += 1;
                }
            }
        }
        // The tolerance is used (some answers are not the exact ones), not only allowed.
        assert!(looser > 0 && looser < total, "{looser} of {total} answers inexact");
    }

    #[test]
    fn candidate_lists_bound_every_triangle_from_below_even_on_cell_boundaries() {
        // For points anywhere in the grid — on cell faces and corners too, where the lookup may
        // round into a neighbour — each listed bound is at most the true distance, the list is
        // sorted, and the cutoff bounds every triangle left out. A flat box mesh lists all its
        // triangles; the 160-triangle blob leaves most out.
        for mesh in [blob_mesh(0.03, 8, 10), box_mesh(Vector3::new(0.01, 0.02, 0.03))] {
            let grid = mesh.candidate_grid().unwrap();
            let (origin, size, dims) = grid.layout();
            let mut rng = ChaCha8Rng::seed_from_u64(14);
            let (mut unlisted, mut checked) = (0, 0);
            for i in 0..2000 {
                let mut q: Vector3<f64> = Vector3::from_fn(|k, _| rng.random_range(0.0..dims[k] as f64));
                // Every other point snapped onto cell faces (one to three coordinates).
                for k in 0..(i % 4).min(3) {
                    q[k] = q[k].floor();
                }
                let p = origin + q * size;
                let Some((entries, cutoff, r)) = grid.cell(&p) else { continue };
                assert!(r <= size * 3f64.sqrt() / 2.0 * (1.0 + 1e-6), "{r} from the centre of its cell");
                let exact = |t: u32| {
                    let [a, b, c] = mesh.leaf_tris[t as usize].corners;
                    (closest_on_triangle(&p, &a, &b, &c) - p).norm()
                };
                assert!(entries.windows(2).all(|w| w[0].dist <= w[1].dist), "list not sorted");
                assert!(entries.last().is_none_or(|e| e.dist as f64 <= cutoff));
                for e in entries {
                    let lb = e.dist as f64 - r;
                    assert!(lb <= exact(e.token), "bound {lb} above {}", exact(e.token));
                }
                for t in 0..mesh.leaf_tris.len() as u32 {
                    if entries.iter().all(|e| e.token != t) {
                        assert!(cutoff - r <= exact(t), "cutoff {cutoff} − {r} above {}", exact(t));
                        unlisted += 1;
                    }
                }
                checked += 1;
            }
            assert!(checked > 1900, "{checked} points in the grid");
            if mesh.triangles.len() > super::super::cells::MAX_LIST {
                assert!(unlisted > 0);
            }
        }
    }

    #[test]
    fn candidate_walk_hands_over_to_the_scan_when_nothing_near_faces_the_sensor() {
        // Seen from far −x, only the −x half of the blob faces the sensor: a point just outside
        // its +x side has no facing triangle in its cell's list, so the walk cannot settle it and
        // the scan must; a point on the −x side is settled by the walk. Both equal brute force.
        let mesh = blob_mesh(0.03, 8, 10);
        let v = Vector3::new(-0.4, 0.01, 0.02);
        let mut set = FacingSet::default();
        mesh.facing_set(&v, &mut set);
        let query = mesh.facing_query(&set, 0.0);
        for (p, settled) in [(Vector3::new(0.034, 0.002, -0.001), false), (Vector3::new(-0.033, 0.001, 0.002), true)] {
            assert_eq!(query.walk(&p).1, settled, "at {p:?}");
            let want = brute(&mesh, &p, Some(&v)).unwrap();
            let got = (mesh.closest_point_in(&p, &set, None).unwrap().0.point - p).norm();
            assert!((got - want).abs() < 1e-15, "{got} vs {want}");
        }
    }

    #[test]
    fn box_mesh_is_outward_and_ray_cast_hits_it() {
        let m = box_mesh(Vector3::new(0.01, 0.02, 0.03));
        for t in 0..m.triangles.len() {
            let c = m.corners(t).iter().sum::<Vector3<f64>>() / 3.0;
            assert!(m.normals[t].dot(&c) > 0.0, "triangle {t} wound inward");
        }
        let hit = m.ray_cast(&Vector3::new(-1.0, 0.0, 0.0), &Vector3::x(), 10.0).unwrap();
        assert!((hit - 0.99).abs() < 1e-12);
        assert!(m.ray_cast(&Vector3::new(-1.0, 0.5, 0.0), &Vector3::x(), 10.0).is_none());
        assert!((m.area() - 2.0 * (0.02 * 0.04 + 0.02 * 0.06 + 0.04 * 0.06)).abs() < 1e-12);
    }

    #[test]
    fn bad_meshes_are_rejected() {
        assert_eq!(TriMesh::new(vec![], vec![]).unwrap_err(), MeshError::Empty);
        let v = vec![Vector3::zeros(), Vector3::x(), Vector3::y()];
        assert!(matches!(TriMesh::new(v.clone(), vec![[0, 1, 5]]), Err(MeshError::BadIndex { .. })));
        assert_eq!(TriMesh::new(v.clone(), vec![[0, 1, 1]]).unwrap_err(), MeshError::ZeroArea);
        // A needle 1 m long and 10⁻¹⁰ m wide is dropped; beside a regular triangle it does not
        // count, and alone it leaves nothing.
        let needle = vec![Vector3::zeros(), Vector3::x(), Vector3::new(0.5, 1e-10, 0.0), Vector3::new(0.0, 0.0, 1.0)];
        assert_eq!(TriMesh::new(needle.clone(), vec![[0, 1, 2]]).unwrap_err(), MeshError::ZeroArea);
        let m = TriMesh::new(needle, vec![[0, 1, 2], [0, 1, 3]]).unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 3]]);
        let mut bad = v;
        bad[1].x = f64::NAN;
        assert!(matches!(TriMesh::new(bad, vec![[0, 1, 2]]), Err(MeshError::NonFinite { index: 1 })));
    }
}
