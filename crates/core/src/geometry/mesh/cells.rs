//! Candidate cells for the closest-point queries of small meshes (the visible-surface closest point
//! of the paper's Eq. 4, evaluated for every measurement of every particle).
//!
//! How it works. A uniform grid of cubic cells (8,192 or so for the mesh's facing scan) covers
//! the mesh's bounding box padded by half its longest side, where the points of every plausible
//! pose lie. For each cell, the exact distance d(c, t) from its centre c to each of the triangles
//! nearest it is computed (the 40 of smallest bounding-sphere or plane bound, and any other that
//! bound admits). A cell lists, sorted by d(c, t), the triangles within four half diagonals of the
//! farthest any point of the cell can be from its nearest triangle (at most [`MAX_LIST`]), and
//! keeps a lower bound of d(c, t) for every triangle it leaves out (its *cutoff*). A query at p,
//! r = |p − c| from its cell's centre, has d(p, t) ≥ d(c, t) − r for every triangle (triangle
//! inequality); it walks the list in order and stops at the first entry whose bound exceeds the
//! pruning bound: every later entry, and every triangle not listed, is at least as far, so the
//! answer is that of a full scan (triangles that do not face the viewpoint are skipped entry by
//! entry). Only when the list runs out before the cutoff's bound exceeds the pruning bound (the
//! nearest facing triangles lie beyond the list, e.g. for a point behind the object) does the
//! query fall back to the scan; points outside the grid take the scan too.
//!
//! The distances are stored in single precision, rounded down after subtracting 10⁻⁶ of the half
//! diagonal and 10⁻⁷ of the mesh size; r is rounded up, and the build and the query compute the
//! cell centre by one expression. So the bounds never exceed the true distances and exact
//! answers are unchanged. The grid is built once per mesh, on first use, in parallel over cells
//! (the result does not depend on the thread count).

use super::lanes::down;
use super::triangle::{ExactTri, LeafTri};
use nalgebra::Vector3;
use rayon::prelude::*;

/// Most triangles a cell lists.
pub(super) const MAX_LIST: usize = 32;
/// Triangles per cell whose exact distance is computed (those of smallest cheap bound).
const HEAD: usize = MAX_LIST + 8;
/// Cells along an axis at most.
const MAX_DIM: usize = 64;

/// One listed triangle: its distance from the cell centre (m, single precision, rounded down
/// after subtracting the rounding margin) and its token (index in the mesh's leaf order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Entry {
    pub dist: f32,
    pub token: u32,
}

/// Where a cell's list lies in the entries (`start..end`) and its cutoff: a lower bound of the
/// centre's distance to every triangle it does not list (∞ if none). One record per cell, so
/// that a lookup reads one place.
#[derive(Debug, Clone, Copy)]
struct Head {
    start: u32,
    end: u32,
    cutoff: f32,
}

/// Centre of cell `ijk` (one expression for the build and the queries).
#[inline]
fn cell_centre(origin: Vector3<f64>, size: f64, ijk: [usize; 3]) -> Vector3<f64> {
    origin + Vector3::new(ijk[0] as f64 + 0.5, ijk[1] as f64 + 0.5, ijk[2] as f64 + 0.5) * size
}

/// The grid: cells in x-fastest order, each a slice of `entries` and a cutoff (`heads`).
#[derive(Debug, Clone)]
pub(super) struct CandidateGrid {
    origin: Vector3<f64>,
    size: f64,
    inv_size: f64,
    dims: [usize; 3],
    dims_f: [f64; 3],
    heads: Vec<Head>,
    entries: Vec<Entry>,
}

impl CandidateGrid {
    /// Builds the grid over the mesh's leaf triangles `tris` (in token order) whose vertices lie in
    /// the box `lo`–`hi`, padded by `pad_factor` times its longest side, with about `target_cells`
    /// cells.
    pub(super) fn build(
        lo: Vector3<f64>,
        hi: Vector3<f64>,
        pad_factor: f64,
        target_cells: f64,
        tris: &[LeafTri],
        exact_tris: &[ExactTri],
    ) -> Self {
        let side = (hi - lo).max();
        let pad = pad_factor * side;
        let origin = lo - Vector3::repeat(pad);
        let span = (hi - lo) + Vector3::repeat(2.0 * pad);
        let size = (span.x * span.y * span.z / target_cells).cbrt();
        let dims = [0, 1, 2].map(|k| ((span[k] / size).ceil() as usize).clamp(1, MAX_DIM));
        // The cells are cubes of the largest size the clamped dimensions need.
        let size = (0..3).map(|k| span[k] / dims[k] as f64).fold(size, f64::max);
        let half_diagonal = size * 3f64.sqrt() / 2.0;
        // Covers the rounding of the cell lookup and of the distances (see the module docs).
        let margin = half_diagonal * 1e-6 + 1e-7 * side;
        let slack = 4.0 * half_diagonal;
        let lower = |d: f64| down(d - margin);
        // The cheap lower bounds' inputs as structure of arrays (the per-cell loop vectorises).
        let col = |f: &dyn Fn(&LeafTri) -> f64| tris.iter().map(f).collect::<Vec<f64>>();
        let (cx, cy, cz, radius) =
            (col(&|t| t.centre.x), col(&|t| t.centre.y), col(&|t| t.centre.z), col(&|t| t.radius));
        let (nx, ny, nz, offset) =
            (col(&|t| t.normal.x), col(&|t| t.normal.y), col(&|t| t.normal.z), col(&|t| t.offset));
        let n = tris.len();
        let head = HEAD.min(n);
        let cells: Vec<(Vec<Entry>, f32)> = (0..dims[0] * dims[1] * dims[2])
            .into_par_iter()
            .map_init(
                || (vec![0.0; n], Vec::with_capacity(n), Vec::with_capacity(2 * HEAD)),
                |(cheap, scratch, near): &mut (Vec<f64>, Vec<u64>, Vec<(u64, u32)>), c| {
                    let (i, j, k) = (c % dims[0], (c / dims[0]) % dims[1], c / (dims[0] * dims[1]));
                    let centre = cell_centre(origin, size, [i, j, k]);
                    // Cheap lower bounds first (bounding sphere and plane); exact distances only
                    // for the triangles that can be listed.
                    let (px, py, pz) = (centre.x, centre.y, centre.z);
                    let n = cheap.len();
                    let (cx, cy, cz, radius) = (&cx[..n], &cy[..n], &cz[..n], &radius[..n]);
                    let (nx, ny, nz, offset) = (&nx[..n], &ny[..n], &nz[..n], &offset[..n]);
                    for t in 0..n {
                        let (dx, dy, dz) = (px - cx[t], py - cy[t], pz - cz[t]);
                        let sphere = (dx * dx + dy * dy + dz * dz).sqrt() - radius[t];
                        let plane = (nx[t] * px + ny[t] * py + nz[t] * pz - offset[t]).abs();
                        cheap[t] = if sphere > plane { sphere } else { plane };
                    }
                    // Distances are ≥ 0 (so are the cheap bounds: the plane term is), whose bit
                    // patterns sort as the values do: the sorts and the selection compare integers.
                    let exact = |t: usize| (exact_tris[t].dist2(&centre).sqrt().to_bits(), t as u32);
                    let value = |a: &(u64, u32)| f64::from_bits(a.0);
                    // Exact distances for the triangles of the HEAD smallest cheap bounds (ties
                    // included), then for the others whose cheap bound admits them to the list
                    // (usually none).
                    let theta = if head < n {
                        scratch.clear();
                        scratch.extend(cheap.iter().map(|c| c.to_bits()));
                        f64::from_bits(*scratch.select_nth_unstable(head - 1).1)
                    } else {
                        f64::INFINITY
                    };
                    near.clear();
                    near.extend((0..n).filter(|&t| cheap[t] <= theta).map(exact));
                    near.sort_unstable();
                    // Every point of the cell lies within `nearest + half_diagonal` of a triangle.
                    let keep_below = near.first().map_or(f64::INFINITY, value) + half_diagonal + slack;
                    // The others whose cheap bound admits them to the list get their exact
                    // distance too; `rest` bounds the remaining ones.
                    let admit = near.get(MAX_LIST - 1).map_or(f64::INFINITY, value).min(keep_below);
                    let mut rest = f64::INFINITY;
                    let before = near.len();
                    for (t, &bound) in cheap.iter().enumerate() {
                        if bound > theta {
                            if bound <= admit {
                                near.push(exact(t));
                            } else {
                                rest = rest.min(bound.max(0.0));
                            }
                        }
                    }
                    if near.len() > before {
                        near.sort_unstable();
                    }
                    // Listed: in order, while below both `keep_below` and every unlisted distance.
                    let listed =
                        near.iter().take(MAX_LIST).take_while(|a| value(a) <= keep_below && value(a) <= rest).count();
                    let entries = near[..listed].iter().map(|a| Entry { dist: lower(value(a)), token: a.1 }).collect();
                    let unlisted = near.get(listed).map_or(rest, |a| value(a).min(rest));
                    (entries, if unlisted.is_finite() { lower(unlisted) } else { f32::INFINITY })
                },
            )
            .collect();
        let mut heads = Vec::with_capacity(cells.len());
        let mut entries = Vec::new();
        for (list, cutoff) in cells {
            let start = entries.len() as u32;
            entries.extend(list);
            heads.push(Head { start, end: entries.len() as u32, cutoff });
        }
        Self { origin, size, inv_size: 1.0 / size, dims, dims_f: dims.map(|n| n as f64), heads, entries }
    }

    /// The list and cutoff of the cell holding `p`, and the distance r from `p` to the cell centre
    /// (rounded up): d(p, t) ≥ `dist` − r for every entry, and ≥ cutoff − r for every triangle
    /// not listed. `None` outside the grid (or for NaN).
    #[inline]
    pub(super) fn cell(&self, p: &Vector3<f64>) -> Option<(&[Entry], f64, f64)> {
        let q = (p - self.origin) * self.inv_size;
        let [nx, ny, nz] = self.dims_f;
        // Written so that NaN fails.
        if !(q.x >= 0.0 && q.y >= 0.0 && q.z >= 0.0 && q.x < nx && q.y < ny && q.z < nz) {
            return None;
        }
        // In range (checked above, and at most MAX_DIM): the i32 conversion is the cheaper one.
        let ijk = [q.x as i32 as usize, q.y as i32 as usize, q.z as i32 as usize];
        let index = ijk[0] + self.dims[0] * (ijk[1] + self.dims[1] * ijk[2]);
        let head = *self.heads.get(index)?;
        // The same centre as the build's, bit for bit.
        let r = (p - cell_centre(self.origin, self.size, ijk)).norm() * (1.0 + 1e-9);
        Some((self.entries.get(head.start as usize..head.end as usize)?, head.cutoff as f64, r))
    }

    /// The grid's first corner, cell size and cells per axis.
    #[cfg(test)]
    pub(super) fn layout(&self) -> (Vector3<f64>, f64, [usize; 3]) {
        (self.origin, self.size, self.dims)
    }
}
