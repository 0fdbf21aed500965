//! The facing scan of small meshes: the triangles that face one viewpoint listed once per pose
//! ([`FacingSet`], eight bits a block), scanned a block at a time by single-precision sphere and
//! plane bounds ([`BoundBlock`], [`SphereGroup`]) after a walk of the candidate cell holding the
//! point (`cells`).

use super::cells::CandidateGrid;
use super::lanes::{down, lane_box_dist2, negative_lanes, up, LANES};
use super::triangle::{facing_value, Best, Pruning};
use super::{SurfacePoint, TriMesh, GRID_MAX_TRIANGLES};
use nalgebra::Vector3;

/// The distance bounds of up to eight facing triangles in single precision, relative to the
/// mesh's centre, as a structure of arrays: the bound tests of a whole block compile to a few
/// vector instructions. They only pre-select; every triangle they pass is re-tested in double
/// precision, so a margin (see [`TriMesh::single_precision_margin`]) keeps them conservative.
#[derive(Debug, Clone, Copy)]
pub(super) struct BoundBlock {
    pub(super) cx: [f32; LANES],
    pub(super) cy: [f32; LANES],
    pub(super) cz: [f32; LANES],
    pub(super) radius: [f32; LANES],
    pub(super) nx: [f32; LANES],
    pub(super) ny: [f32; LANES],
    pub(super) nz: [f32; LANES],
    pub(super) offset: [f32; LANES],
}

impl BoundBlock {
    pub(super) const EMPTY: Self = Self {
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
    pub(super) fn candidates(&self, q: [f32; 3], reach: f32) -> u32 {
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

/// Normals and first corners of eight leaf triangles (structure of arrays), in double precision
/// and in single precision relative to the mesh centre.
#[derive(Debug, Clone, Copy)]
pub(super) struct FaceBlock {
    pub(super) n: [[f64; LANES]; 3],
    pub(super) a: [[f64; LANES]; 3],
    pub(super) nf: [[f32; LANES]; 3],
    pub(super) af: [[f32; LANES]; 3],
}

/// Bounding spheres and boxes of eight consecutive [`BoundBlock`]s (single precision, relative to
/// the mesh centre; boxes rounded outwards): one test skips a whole block of triangles.
#[derive(Debug, Clone, Copy)]
pub(super) struct SphereGroup {
    pub(super) cx: [f32; LANES],
    pub(super) cy: [f32; LANES],
    pub(super) cz: [f32; LANES],
    pub(super) radius: [f32; LANES],
    pub(super) lo: [[f32; LANES]; 3],
    pub(super) hi: [[f32; LANES]; 3],
}

impl SphereGroup {
    /// Bit l set when block l may hold a triangle within `reach` of `q`: both its sphere and its
    /// box, grown by `reach`, contain `q`.
    #[inline]
    pub(super) fn candidates(&self, q: [f32; 3], reach: f32) -> u32 {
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
    pub(super) facing: Vec<u8>,
    /// Per group of eight blocks, the bits of the blocks with a facing triangle.
    pub(super) groups: Vec<u8>,
}

impl FacingSet {
    /// Whether no triangle faces the viewpoint.
    pub fn is_empty(&self) -> bool {
        self.groups.iter().all(|&g| g == 0)
    }

    /// Whether leaf triangle `token` faces the viewpoint.
    pub(super) fn has(&self, token: u32) -> bool {
        let t = token as usize;
        self.facing.get(t / LANES).is_some_and(|&m| m >> (t % LANES) & 1 == 1)
    }
}

impl TriMesh {
    /// Packs `leaf_bounds` eight to a block (leaf order keeps a block's triangles close together)
    /// and bounds each block by a sphere around its triangles' spheres (rounded up) and by the box
    /// of their corners.
    pub(super) fn build_scan_blocks(&mut self) {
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

    /// Marks the triangles facing `v` (one bit per triangle in leaf order, which is spatially
    /// coherent), for the facing scan of [`TriMesh::closest`] (`MeshQuery::facing`).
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

    /// The closest point to `p` on leaf triangle `token` by the facing scan's exact test (the
    /// point of the distance it found), with the triangle's normal.
    pub(super) fn leaf_point(&self, p: &Vector3<f64>, token: u32) -> SurfacePoint {
        let t = token as usize;
        SurfacePoint { point: self.leaf_exact[t].closest(p).1, normal: self.leaf_tris[t].normal }
    }

    /// Tests leaf triangle `token` against `best` (ties to the smaller token).
    #[inline]
    pub(super) fn test_leaf(&self, p: &Vector3<f64>, token: u32, best: &mut Best) {
        let Some(ex) = self.leaf_exact.get(token as usize) else { return };
        best.offer(ex.dist2(p), token);
    }

    /// The candidate cells of the facing scan, built on first use; `None` for meshes of more than
    /// [`GRID_MAX_TRIANGLES`] triangles.
    pub(super) fn candidate_grid(&self) -> Option<&CandidateGrid> {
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
}

/// A facing-set search of one set and tolerance.
#[derive(Debug, Clone, Copy)]
pub(super) struct FacingQuery<'a> {
    pub(super) mesh: &'a TriMesh,
    pub(super) set: &'a FacingSet,
    pub(super) grid: Option<&'a CandidateGrid>,
    pub(super) bound: Pruning,
}

impl<'a> FacingQuery<'a> {
    /// The scan of `set` on `mesh` with relative `tolerance`, the candidate grid and the pruning
    /// rule looked up once.
    pub(super) fn new(mesh: &'a TriMesh, set: &'a FacingSet, tolerance: f64) -> Self {
        Self { mesh, set, grid: mesh.candidate_grid(), bound: Pruning::new(tolerance) }
    }

    /// The facing-set search of [`TriMesh::closest`] (`Best::NONE` when no triangle of the set
    /// was found).
    pub(super) fn search(&self, p: &Vector3<f64>, hint: Option<u32>) -> Best {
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
    pub(super) fn walk(&self, p: &Vector3<f64>) -> (Best, bool) {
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
