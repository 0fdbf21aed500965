//! The mesh's bounding-volume hierarchy and its queries: the binary tree (median splits along
//! the longest axis of the centroids, 32-byte nodes with f32 boxes rounded outwards, a normal
//! cone per node), collapsed into eight-wide nodes (`wide`) for the closest-point search, and
//! the ray cast.

use super::lanes::{down, negative_lanes, up};
use super::triangle::{ray_triangle, Best, ExactTri, LeafTri, Pruning};
use super::wide::{Child, ChildBounds, WideNode, WIDTH};
use super::{SurfacePoint, TriMesh, LEAF_SIZE};
use nalgebra::Vector3;

/// Stack entries of a wide-tree query. A descent keeps at most WIDTH − 1 siblings per level
/// besides the entry it pops, so this serves a wide tree up to (WIDE_STACK − 1) / (WIDTH − 1) = 9
/// levels deep (8⁹ leaves of up to four triangles, ≈ 5·10⁸ triangles for a balanced tree); deeper
/// ones use the binary tree.
pub(super) const WIDE_STACK: usize = 64;

#[derive(Debug, Clone, Copy)]
pub(super) struct Aabb {
    pub(super) min: Vector3<f64>,
    pub(super) max: Vector3<f64>,
}

impl Aabb {
    pub(super) fn empty() -> Self {
        Self { min: Vector3::repeat(f64::INFINITY), max: Vector3::repeat(f64::NEG_INFINITY) }
    }
    pub(super) fn grow(&mut self, p: &Vector3<f64>) {
        self.min = self.min.inf(p);
        self.max = self.max.sup(p);
    }
    pub(super) fn ray_hit(&self, o: &Vector3<f64>, inv_d: &Vector3<f64>, tmax: f64) -> bool {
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
pub(super) struct Node {
    pub(super) min: [f32; 3],
    pub(super) max: [f32; 3],
    /// Leaf: first triangle index into `leaf_tris`; inner: index of the right child (left is next).
    pub(super) start_or_right: u32,
    /// Leaf: number of triangles (> 0); inner: 0.
    pub(super) count: u32,
}

impl Node {
    pub(super) fn new(b: &Aabb, start_or_right: u32, count: u32) -> Self {
        Self {
            min: [down(b.min.x), down(b.min.y), down(b.min.z)],
            max: [up(b.max.x), up(b.max.y), up(b.max.z)],
            start_or_right,
            count,
        }
    }

    pub(super) fn aabb(&self) -> Aabb {
        Aabb { min: self.min.map(|c| c as f64).into(), max: self.max.map(|c| c as f64).into() }
    }

    /// Squared distance from `p` to the box (0 inside).
    #[inline]
    pub(super) fn dist2(&self, p: &Vector3<f64>) -> f64 {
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
pub(super) struct Cone {
    /// Unit axis, and the cosine and sine of the half angle (cos = −1: never culled).
    pub(super) axis: Vector3<f64>,
    pub(super) cos: f64,
    pub(super) sin: f64,
    pub(super) centre: Vector3<f64>,
    pub(super) radius: f64,
    /// Largest distance of a corner from the plane through `centre` normal to `axis`, and from
    /// the line through `centre` along `axis`: the node's triangles lie in that disc-shaped
    /// cylinder (the wide tree's disc bound).
    pub(super) thick: f64,
    pub(super) lateral: f64,
}

impl Cone {
    /// True when every triangle of the node faces away from `v` (back-face cone test: for all
    /// normals n in the cone and points x in the bounding sphere, n·(v − x) ≤ 0).
    #[inline]
    pub(super) fn all_back_facing(&self, v: &Vector3<f64>) -> bool {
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

impl TriMesh {
    pub(super) fn build_bvh(&mut self) {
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
        self.wide.clear();
        self.wide_depth = self.collapse(0, 1);
    }

    /// Bounds of binary node `ni` relative to the mesh centre.
    pub(super) fn child_bounds(&self, ni: usize) -> ChildBounds {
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
    pub(super) fn collapse(&mut self, ni: usize, depth: usize) -> usize {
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

    pub(super) fn build_node(&mut self, centroids: &[Vector3<f64>], start: usize, end: usize) -> usize {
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

    pub(super) fn normal_cone(&self, start: usize, end: usize) -> (Vector3<f64>, f64, f64) {
        let sum: Vector3<f64> = self.order[start..end].iter().map(|&t| self.normals[t as usize]).sum();
        let Some(axis) = sum.try_normalize(1e-9) else { return (Vector3::z(), -1.0, 0.0) };
        let c = self.order[start..end].iter().map(|&t| self.normals[t as usize].dot(&axis)).fold(1.0, f64::min);
        if c <= 1e-6 {
            return (axis, -1.0, 0.0);
        }
        (axis, c, (1.0 - c * c).max(0.0).sqrt())
    }

    /// The tree search of [`TriMesh::closest`]: depth-first through the wide nodes (the binary
    /// tree for points or viewpoints beyond f32's comfortable range), nearer children first,
    /// skipping whatever the pruning rule allows; inside a leaf, sphere and plane bounds, the
    /// facing test, then Ericson's exact test. Returns the best (distance, token) and its point;
    /// with `within`, the search starts from that distance and answers nothing beyond it.
    pub(super) fn tree_closest(
        &self,
        p: &Vector3<f64>,
        view: Option<&Vector3<f64>>,
        hint: Option<u32>,
        tolerance: f64,
        within: Option<f64>,
    ) -> Option<(Best, SurfacePoint)> {
        let mut best = within.map_or(Best::NONE, |w| Best { d2: w * w, token: Best::NONE.token });
        let mut point = SurfacePoint { point: Vector3::zeros(), normal: Vector3::zeros() };
        let consider = |t: usize,
                        normal: &Vector3<f64>,
                        (d2, x): (f64, Vector3<f64>),
                        best: &mut Best,
                        point: &mut SurfacePoint| {
            if best.offer(d2, t as u32) {
                *point = SurfacePoint { point: x, normal: *normal };
            }
        };
        // The hint's own leaf record (corners and normal in one place, no lookups in the mesh's
        // arrays).
        if let Some((h, lt)) = hint.and_then(|h| Some((h as usize, self.leaf_tris.get(h as usize)?))) {
            if view.is_none_or(|v| lt.faces(v)) {
                consider(h, &lt.normal, lt.closest_general(p), &mut best, &mut point);
            }
        }
        let pruning = Pruning::new(tolerance);
        let bound = |d2: f64| pruning.lim(d2);
        // The triangles of one leaf (contiguous in `leaf_tris`): sphere and plane lower bounds,
        // then the facing test, then the exact distance.
        let leaf = |s: usize, count: usize, best: &mut Best, point: &mut SurfacePoint| {
            for (t, lt) in self.leaf_tris[s..s + count].iter().enumerate().map(|(i, lt)| (s + i, lt)) {
                let dc = (p - lt.centre).norm() - lt.radius;
                let lim = bound(best.d2);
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
                consider(t, &lt.normal, lt.closest_general(p), best, point);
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
            let mut lim = reach2(best.d2);
            let mut limf = up(lim).next_up();
            // Entries: a child and its box distance. Each level pops one entry and pushes at most
            // WIDTH, so the depth test above keeps the stack within its 64 entries (1 KB, small
            // enough to set up per query; see docs/performance.md).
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
                        let reach = (bound(best.d2).sqrt() + margin) as f32;
                        for (i, b) in self.leaf_bounds[start..start + count].iter().enumerate() {
                            let (dx, dy, dz) = (qf[0] - b[0], qf[1] - b[1], qf[2] - b[2]);
                            let r = b[3] + reach;
                            let plane = (b[4] * qf[0] + b[5] * qf[1] + b[6] * qf[2] - b[7]).abs();
                            if dx * dx + dy * dy + dz * dz <= r * r && plane <= reach {
                                leaf(start + i, 1, &mut best, &mut point);
                            }
                        }
                        lim = reach2(best.d2);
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
            return best.found().map(|b| (b, point));
        }
        // The tree is balanced (median splits), so its depth is ≤ log2(n) + 1 < 64. Each stack
        // entry carries its box distance, computed when its parent was expanded.
        let mut stack = [(0u32, 0.0f64); 64];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let (ni, box_d2) = stack[top];
            if box_d2 > bound(best.d2) {
                continue;
            }
            let node = &self.nodes[ni as usize];
            if view.is_some_and(|v| self.cones[ni as usize].all_back_facing(v)) {
                continue;
            }
            if node.count > 0 {
                leaf(node.start_or_right as usize, node.count as usize, &mut best, &mut point);
            } else {
                let left = ni + 1;
                let right = node.start_or_right;
                let dl = self.nodes[left as usize].dist2(p);
                let dr = self.nodes[right as usize].dist2(p);
                let lim = bound(best.d2);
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
        best.found().map(|b| (b, point))
    }

    /// Smallest ray parameter t in (ε, tmax) where `origin + t·dir` hits a triangle.
    pub fn ray_cast(&self, origin: &Vector3<f64>, dir: &Vector3<f64>, tmax: f64) -> Option<f64> {
        let inv_d = dir.map(|c| if c.abs() > 1e-300 { 1.0 / c } else { 1e300_f64.copysign(c) });
        let mut best = tmax;
        let mut hit = false;
        // The tree is balanced (median splits): depth ≤ log2(n) + 1, and a depth-first walk
        // holds at most one pending sibling per level.
        let mut stack = [0u32; 64];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let ni = stack[top];
            let node = &self.nodes[ni as usize];
            if !node.aabb().ray_hit(origin, &inv_d, best) {
                continue;
            }
            if node.count > 0 {
                // The leaf's triangles are contiguous in leaf order, with their corners.
                let s = node.start_or_right as usize;
                for lt in &self.leaf_tris[s..s + node.count as usize] {
                    let [a, b, c] = &lt.corners;
                    if let Some(tt) = ray_triangle(origin, dir, a, b, c) {
                        if tt > 1e-9 && tt < best {
                            best = tt;
                            hit = true;
                        }
                    }
                }
            } else {
                stack[top] = ni + 1;
                stack[top + 1] = node.start_or_right;
                top += 2;
            }
        }
        hit.then_some(best)
    }
}
