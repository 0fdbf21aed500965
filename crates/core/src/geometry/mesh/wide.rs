//! Eight-wide BVH nodes for the mesh's closest-point queries (the visible-surface closest point of
//! the paper's Eq. 4, and the plain one).
//!
//! The binary tree of [`super`] is collapsed into nodes of up to [`WIDTH`] children (each
//! inner binary node with the largest box is replaced by its two children until eight remain),
//! stored as a structure of single-precision arrays relative to the mesh centre: the distance
//! bounds (box, and disc: (|h| − thickness)₊² + (ℓ − radius)₊² for offsets h along and ℓ across
//! the child's normal-cone axis) and back-facing cone tests of all eight children of a node then
//! compile to a handful of vector instructions, and a descent touches a few hundred contiguous
//! bytes per level instead of a 32-byte node and a 64-byte cone per binary level. The single-precision tests only pre-select:
//! they are made conservative by a margin (boxes rounded outwards, distances compared against the
//! bound plus 10⁻⁵ of the query's scale, cones culled only with that much room), so they never
//! reject what the double-precision triangle tests would accept: exact answers are the binary
//! tree's (answers with a tolerance, which depend on the visiting order, may differ within it).

use super::lanes::{down, lane_box_dist2, negative_lanes, up};
/// Children per wide node.
pub(super) const WIDTH: usize = super::lanes::LANES;

/// A lane's child: an inner wide node or a leaf of the binary tree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Child {
    /// No child (lanes past the node's last).
    Empty,
    /// Index of a wide node.
    Inner(u32),
    /// First triangle in the mesh's leaf order and number of triangles.
    Leaf { start: u32, count: u32 },
}

/// Up to eight children's boxes and normal cones (relative to the mesh centre, single precision)
/// and what they are.
#[derive(Debug, Clone)]
pub(super) struct WideNode {
    pub(super) lo: [[f32; WIDTH]; 3],
    pub(super) hi: [[f32; WIDTH]; 3],
    pub(super) axis: [[f32; WIDTH]; 3],
    /// Cosine and sine of the cone's half angle; a cosine ≤ 0 is never culled.
    pub(super) cos: [f32; WIDTH],
    pub(super) sin: [f32; WIDTH],
    pub(super) centre: [[f32; WIDTH]; 3],
    pub(super) radius: [f32; WIDTH],
    /// Half thickness along `axis` and radius about it of the disc-shaped cylinder around
    /// `centre` that holds the child's triangles (rounded up to cover the single-precision axis
    /// and centre).
    pub(super) thick: [f32; WIDTH],
    pub(super) lateral: [f32; WIDTH],
    pub(super) child: [Child; WIDTH],
    /// Bit l set for the lanes that hold a child.
    pub(super) occupied: u32,
}

/// A child's bounds in double precision, relative to the mesh centre (what [`WideNode::set`]
/// rounds).
pub(super) struct ChildBounds {
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// Unit cone axis and the cosine and sine of its half angle (cos ≤ −1: no cone).
    pub axis: [f64; 3],
    pub cos: f64,
    pub sin: f64,
    /// Bounding sphere of the child's triangles.
    pub centre: [f64; 3],
    pub radius: f64,
    /// Largest distance of a corner from the plane through `centre` normal to `axis` and from
    /// the line through `centre` along `axis`.
    pub thick: f64,
    pub lateral: f64,
}

impl WideNode {
    /// Offsets of `x` (relative to the mesh centre) from lane `l`'s centre: signed along its
    /// axis, and across it (|axis × d|, from the cross product itself: no cancellation near the
    /// axis). Shared by the disc bound and the cone test.
    #[inline]
    pub(super) fn axis_offsets(&self, l: usize, x: [f32; 3]) -> (f32, f32) {
        let d = [x[0] - self.centre[0][l], x[1] - self.centre[1][l], x[2] - self.centre[2][l]];
        let a = [self.axis[0][l], self.axis[1][l], self.axis[2][l]];
        let along = a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
        let c = [a[1] * d[2] - a[2] * d[1], a[2] * d[0] - a[0] * d[2], a[0] * d[1] - a[1] * d[0]];
        (along, (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt())
    }

    pub(super) fn empty() -> Self {
        Self {
            lo: [[f32::INFINITY; WIDTH]; 3],
            hi: [[f32::NEG_INFINITY; WIDTH]; 3],
            axis: [[0.0; WIDTH]; 3],
            cos: [-2.0; WIDTH],
            sin: [0.0; WIDTH],
            centre: [[0.0; WIDTH]; 3],
            radius: [0.0; WIDTH],
            thick: [0.0; WIDTH],
            lateral: [0.0; WIDTH],
            child: [Child::Empty; WIDTH],
            occupied: 0,
        }
    }

    /// Fills lane `l`: the box rounded outwards, the sphere radius rounded up.
    pub(super) fn set(&mut self, l: usize, b: &ChildBounds, child: Child) {
        for k in 0..3 {
            self.lo[k][l] = down(b.lo[k]);
            self.hi[k][l] = up(b.hi[k]);
            self.axis[k][l] = b.axis[k] as f32;
            self.centre[k][l] = b.centre[k] as f32;
        }
        // Culling needs a proper cone (the tree's cones have cos > 10⁻⁶ or none).
        self.cos[l] = if b.cos > 0.0 { b.cos as f32 } else { -2.0 };
        self.sin[l] = b.sin as f32;
        self.radius[l] = up(b.radius);
        // The axis and centre are rounded to single precision (each coordinate within 2⁻²⁴
        // relatively): distances from the rounded plane and line are within 10⁻⁶ of the
        // radius plus the centre's distance from the mesh centre of the exact ones.
        let c = b.centre.iter().map(|x| x * x).sum::<f64>().sqrt();
        let slack = 1e-6 * (b.radius + c);
        self.thick[l] = up(b.thick + slack);
        self.lateral[l] = up(b.lateral + slack);
        self.child[l] = child;
        self.occupied |= 1 << l;
    }

    /// Lower bounds of the squared distances from `q` (relative to the mesh centre) to the
    /// children's triangles (infinite for empty lanes): the larger of the distance to the box
    /// and to the disc-shaped cylinder, (|h| − thick)₊² + (ℓ − lateral)₊² with h and ℓ the
    /// offsets of `q` along and across the axis. On a smooth dense surface the disc is thin and
    /// its bound is nearly exact; the box of a tilted patch is not.
    #[inline]
    pub(super) fn lower_dist2(&self, q: [f32; 3]) -> [f32; WIDTH] {
        let mut out = [0f32; WIDTH];
        for (l, o) in out.iter_mut().enumerate() {
            let bx = lane_box_dist2(&self.lo, &self.hi, l, q);
            let (along, across) = self.axis_offsets(l, q);
            let h = along.abs() - self.thick[l];
            let across = across - self.lateral[l];
            let h = if h > 0.0 { h } else { 0.0 };
            let across = if across > 0.0 { across } else { 0.0 };
            let disc = h * h + across * across;
            *o = if bx > disc { bx } else { disc };
        }
        out
    }

    /// Bit l set unless every triangle of child l certainly faces away from `v` (the viewpoint
    /// relative to the mesh centre): culled only when the cone test of
    /// [`super`] holds with `margin` to spare.
    #[inline]
    pub(super) fn may_face(&self, v: [f32; 3], margin: f32) -> u32 {
        // Per lane 1 where every triangle certainly faces away, −1 where some may face v.
        let mut away = [0f32; WIDTH];
        for (l, b) in away.iter_mut().enumerate() {
            let (ad, cross) = self.axis_offsets(l, v);
            let slack = -ad * self.cos[l] - cross * self.sin[l] - self.radius[l] - margin;
            *b = if (self.cos[l] > 0.0) & (slack >= 0.0) { 1.0 } else { -1.0 };
        }
        negative_lanes(&away)
    }
}
