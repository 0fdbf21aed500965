//! Single-precision lane helpers shared by the wide tree, the facing scan and the candidate
//! cells: eight lanes evaluated together, rounding towards ±∞ so that single-precision bounds
//! stay conservative, and the sign-bit mask that packs a lane test into bits.

/// Lanes of a block (a wide node's children, a facing scan's triangles).
pub(super) const LANES: usize = 8;

/// Bit l set where `slack[l]` is negative (its sign bit: compiles to a move-mask). The
/// pre-selections' margins keep every lane that must pass strictly below zero.
#[inline]
pub(super) fn negative_lanes(slack: &[f32; LANES]) -> u32 {
    // A move-mask (two on SSE2), which plain Rust cannot express.
    wide::f32x8::from(*slack).move_mask() as u32
}

/// `x` rounded to single precision towards −∞.
pub(super) fn down(x: f64) -> f32 {
    let f = x as f32;
    if f as f64 > x {
        f.next_down()
    } else {
        f
    }
}

/// `x` rounded to single precision towards +∞.
pub(super) fn up(x: f64) -> f32 {
    let f = x as f32;
    if (f as f64) < x {
        f.next_up()
    } else {
        f
    }
}

/// Squared distance from `q` to the box of lane `l` of boxes stored as `lo`/`hi` arrays per axis
/// (0 inside; infinite for an empty box of +∞ lows and −∞ highs).
#[inline]
pub(super) fn lane_box_dist2(lo: &[[f32; LANES]; 3], hi: &[[f32; LANES]; 3], l: usize, q: [f32; 3]) -> f32 {
    let mut s = 0f32;
    for (k, &qk) in q.iter().enumerate() {
        let (a, b) = (lo[k][l] - qk, qk - hi[k][l]);
        let d = if a > b { a } else { b };
        let d = if d > 0.0 { d } else { 0.0 };
        s += d * d;
    }
    s
}
