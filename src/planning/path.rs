//! Path post-processing: re-sampling at a fixed joint step, cost profiles, and shortcutting.
//!
//! How it works: a path is a polyline in the chain's joint space. [`resample`] places points at a
//! fixed Euclidean joint step along it (the ends kept). Shortcutting repeatedly picks two points of
//! the densely re-sampled path and tries the straight segment between them; the segment must be
//! certified collision-free ([`Search::segment_free`]). With `cost_aware`, it replaces the stretch
//! between the two points only when neither the largest cost nor the integral of the cost along
//! the segment exceeds that of the stretch it replaces — so shortcutting never raises the path's
//! maximum or integral cost (both measured on the same step, the integral by the trapezoid rule over
//! joint-space arc length). Without it (the cost-blind baseline), any shorter collision-free
//! segment is taken.

use super::bi_trrt::Search;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// Points along the polyline at most `step` apart (rad), its vertices kept.
pub fn resample(path: &[Vec<f64>], step: f64) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::new();
    for w in path.windows(2) {
        let n = (dist(&w[0], &w[1]) / step).ceil().max(1.0) as usize;
        for k in 0..n {
            let t = k as f64 / n as f64;
            out.push(w[0].iter().zip(&w[1]).map(|(a, b)| a + t * (b - a)).collect());
        }
    }
    if let Some(last) = path.last() {
        out.push(last.clone());
    }
    out
}

/// Joint-space length of a polyline.
pub fn length(path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| dist(&w[0], &w[1])).sum()
}

/// Largest cost and trapezoid integral of the cost over arc length, for points with costs.
pub fn profile(points: &[Vec<f64>], costs: &[f64]) -> (f64, f64) {
    let max = costs.iter().copied().fold(0.0, f64::max);
    let integral = points.windows(2).zip(costs.windows(2)).map(|(p, c)| 0.5 * (c[0] + c[1]) * dist(&p[0], &p[1])).sum();
    (max, integral)
}

/// A path being shortened: dense points with their cost and clearance.
struct Dense {
    points: Vec<Vec<f64>>,
    cost: Vec<f64>,
    clearance: Vec<f64>,
}

/// Shortcuts `path` (`iterations` attempts) on the search's field, with points every `step`.
/// Returns the dense shortened path. `None` if a point of the input path is in collision.
pub fn shortcut(
    search: &Search,
    path: &[Vec<f64>],
    step: f64,
    iterations: usize,
    cost_aware: bool,
    rng: &mut ChaCha8Rng,
) -> Option<Vec<Vec<f64>>> {
    let points = resample(path, step);
    let mut cost = Vec::with_capacity(points.len());
    let mut clearance = Vec::with_capacity(points.len());
    for p in &points {
        let (c, l) = search.evaluate(p)?;
        cost.push(c);
        clearance.push(l);
    }
    let mut d = Dense { points, cost, clearance };
    for _ in 0..iterations {
        let n = d.points.len();
        if n < 3 {
            break;
        }
        let i = rng.random_range(0..n - 2);
        let j = rng.random_range(i + 2..n);
        let seg = resample(&[d.points[i].clone(), d.points[j].clone()], step);
        let old_len = length(&d.points[i..=j]);
        if length(&seg) >= old_len - 1e-9 && !cost_aware {
            continue;
        }
        let mut seg_cost = vec![d.cost[i]];
        let mut seg_clear = vec![d.clearance[i]];
        let mut ok = true;
        for p in &seg[1..seg.len() - 1] {
            match search.evaluate(p) {
                Some((c, l)) => {
                    seg_cost.push(c);
                    seg_clear.push(l);
                }
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok {
            continue;
        }
        seg_cost.push(d.cost[j]);
        seg_clear.push(d.clearance[j]);
        if cost_aware {
            let (old_max, old_int) = profile(&d.points[i..=j], &d.cost[i..=j]);
            let (new_max, new_int) = profile(&seg, &seg_cost);
            if new_max > old_max || new_int > old_int {
                continue;
            }
        }
        if !seg.windows(2).zip(seg_clear.windows(2)).all(|(p, c)| search.segment_free(&p[0], c[0], &p[1], c[1])) {
            continue;
        }
        d.points.splice(i..=j, seg);
        d.cost.splice(i..=j, seg_cost);
        d.clearance.splice(i..=j, seg_clear);
    }
    Some(d.points)
}
