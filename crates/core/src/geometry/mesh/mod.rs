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
//! blocks of eight single-precision bounds, and the query scans them (`MeshQuery::facing`) a block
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
//! or the traversal order. A relative tolerance τ prunes whatever cannot be closer than
//! best/(1 + τ), so the distance is within a factor (1 + τ) of exact (the filter's
//! high-temperature iterations use it). Every query goes through one entry, [`TriMesh::closest`],
//! whose [`MeshQuery`] names the viewpoint or facing set, the hint and the tolerance. Ray casts
//! (self-occlusion in the simulated sensor) use slab tests and Möller–Trumbore. Triangles must be
//! wound counter-clockwise seen from outside.
//!
//! Files: `lanes` (single-precision lane helpers), `triangle` (the leaf records, the exact tests,
//! the tie and pruning rules), `wide` (eight-wide nodes), `cells` (candidate cells) — each uses
//! only those before it and none knows the mesh; `tree` (the binary tree, its collapse, the tree
//! search, ray casts) and `facing` (facing sets and their scan) build and search the mesh's
//! records, neither using the other; `fixtures` (box and blob meshes); this file holds the mesh,
//! its construction and the query entry.

mod cells;
mod facing;
mod fixtures;
mod lanes;
#[cfg(test)]
mod tests;
mod tree;
mod triangle;
mod wide;

use super::SurfacePoint;
use cells::CandidateGrid;
pub use facing::FacingSet;
use facing::{BoundBlock, FaceBlock, SphereGroup};
pub use fixtures::{blob_mesh, box_mesh};
use nalgebra::Vector3;
use rand::Rng;
use tree::{Cone, Node};
pub use triangle::closest_on_triangle;
use triangle::{facing_value, proper, ExactTri, LeafTri};
use wide::WideNode;

/// Maximum triangles in a BVH leaf.
pub const LEAF_SIZE: usize = 4;

/// Meshes with more triangles take the facing scan without candidate cells (the build, ≈ 50 ms
/// on two cores at 1,000 triangles, grows with the triangle count).
pub const GRID_MAX_TRIANGLES: usize = 1024;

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
    /// The smallest and largest coordinates over every vertex (exact, in double precision).
    vertex_extremes: (Vector3<f64>, Vector3<f64>),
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

/// What a closest-point query ([`TriMesh::closest`]) searches and how: every field has a
/// default (all triangles, no hint, exact).
#[derive(Debug, Clone, Copy, Default)]
pub struct MeshQuery<'a> {
    /// Only the triangles facing this viewpoint (the visible surface of Eq. 4); `None`: all.
    pub view: Option<&'a Vector3<f64>>,
    /// The triangles of one pose listed once ([`TriMesh::facing_set`], [`TriMesh::all_facing`]):
    /// scanned instead of the tree — faster for small meshes, where one set serves every point
    /// of a pose. With a set, `view` is not read (the set already is the visible part).
    pub facing: Option<&'a FacingSet>,
    /// A token likely to be the answer (the answer for a nearby pose): it only seeds the search
    /// bound, so exact answers do not depend on it.
    pub hint: Option<u32>,
    /// Relative tolerance τ ≥ 0: the distance returned is at most (1 + τ) times the exact one;
    /// whatever cannot be closer than best/(1 + τ) is skipped. With τ > 0 the answer may depend
    /// on the hint: pass none where results must not depend on evaluation order.
    pub tolerance: f64,
    /// Only triangles within this distance (m, a negative one counts as 0): a point farther from
    /// every triangle gets no answer, found sooner (the search starts with this bound instead of
    /// ∞). `None`: no bound. With `tolerance` τ > 0 a triangle within the bound but not within
    /// bound/(1 + τ) may be missed.
    pub within: Option<f64>,
}

/// The answer of [`TriMesh::closest`]: the squared distance, the triangle's token (its position
/// in the tree's leaf order, a hint for the next query) and, on demand, the surface point.
#[derive(Debug, Clone, Copy)]
pub struct Closest<'a> {
    pub dist2: f64,
    pub token: u32,
    mesh: &'a TriMesh,
    p: Vector3<f64>,
    /// Known when the tree found it; a facing scan computes it on demand.
    point: Option<SurfacePoint>,
}

impl Closest<'_> {
    /// The closest surface point and its triangle's outward normal.
    pub fn surface_point(&self) -> SurfacePoint {
        self.point.unwrap_or_else(|| self.mesh.leaf_point(&self.p, self.token))
    }
}

impl TriMesh {
    /// The closest point to `p` (model frame) among the triangles `query` names: the tree
    /// search, or the facing scan when `query.facing` is given. `None` only when no triangle
    /// faces the viewpoint or none lies within `query.within`. Ties go to the smaller token and pruning keeps near-ties, so an exact
    /// answer is the lexicographic minimum of (distance, token) whatever the traversal.
    pub fn closest(&self, p: &Vector3<f64>, query: &MeshQuery) -> Option<Closest<'_>> {
        let (best, point) = match query.facing {
            Some(set) => {
                let best = facing::FacingQuery::new(self, set, query.tolerance).search(p, query.hint).found()?;
                (best, None)
            }
            None => {
                let within = query.within.map(|w| w.max(0.0));
                let (best, sp) = self.tree_closest(p, query.view, query.hint, query.tolerance, within)?;
                (best, Some(sp))
            }
        };
        if query.within.is_some_and(|w| best.d2 > w * w) {
            return None;
        }
        Some(Closest { dist2: best.d2, token: best.token, mesh: self, p: *p, point })
    }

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
            vertex_extremes: (Vector3::zeros(), Vector3::zeros()),
        };
        mesh.vertex_extremes = crate::math::bounds(&mesh.vertices);
        mesh.build_bvh();
        mesh.build_scan_blocks();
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

    /// The smallest and largest coordinates over every vertex, unreferenced ones included
    /// (exact; [`Self::bounds`] is the tree's single-precision box).
    pub fn vertex_extremes(&self) -> (Vector3<f64>, Vector3<f64>) {
        self.vertex_extremes
    }

    /// Axis-aligned bounds (min, max) of the vertices.
    pub fn bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        let b = self.nodes[0].aabb();
        (b.min, b.max)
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
