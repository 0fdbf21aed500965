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

/// The point a fraction `t` of the way along the polyline, by joint-space arc length (`t`
/// clamped to [0, 1], NaN read as 0): constant joint speed when `t` grows at a constant rate —
/// what the workbench's path playback and `posegrasp render --robot-at` pose the robot at.
/// `None` for an empty path.
pub fn at_fraction(path: &[Vec<f64>], t: f64) -> Option<Vec<f64>> {
    let first = path.first()?;
    let total = length(path);
    let t = if t > 0.0 { t.min(1.0) } else { 0.0 };
    if t == 0.0 || total <= 0.0 {
        return Some(first.clone());
    }
    let mut left = t * total;
    for w in path.windows(2) {
        let d = dist(&w[0], &w[1]);
        if left <= d && d > 0.0 {
            let s = left / d;
            return Some(w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect());
        }
        left -= d;
    }
    path.last().cloned()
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
        // The stretch's largest and integral cost: a cost-aware candidate is dropped as soon as
        // a point's cost or the running integral exceeds them (costs are positive, so the
        // integral only grows), before the rest of the segment is evaluated.
        let (old_max, old_int) =
            if cost_aware { profile(&d.points[i..=j], &d.cost[i..=j]) } else { (f64::INFINITY, f64::INFINITY) };
        let mut seg_cost = vec![d.cost[i]];
        let mut seg_clear = vec![d.clearance[i]];
        let mut int = 0.0;
        let mut ok = true;
        for (k, p) in seg.iter().enumerate().skip(1) {
            let (c, l) = if k + 1 == seg.len() {
                (d.cost[j], d.clearance[j])
            } else {
                match search.evaluate(p) {
                    Some(e) => e,
                    None => {
                        ok = false;
                        break;
                    }
                }
            };
            int += 0.5 * (seg_cost[k - 1] + c) * dist(&seg[k - 1], p);
            seg_cost.push(c);
            seg_clear.push(l);
            if c > old_max || int > old_int {
                ok = false;
                break;
            }
        }
        if !ok {
            continue;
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn at_fraction_moves_at_constant_joint_speed_along_the_polyline() {
        // Segments of length 1 and 3 (a right angle), so a quarter of the way is the corner.
        let path = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 3.0]];
        let at = |t| at_fraction(&path, t).unwrap();
        assert_eq!(at(0.0), vec![0.0, 0.0]);
        assert_eq!(at(-2.0), vec![0.0, 0.0]);
        assert_eq!(at(f64::NAN), vec![0.0, 0.0]);
        assert_eq!(at(1.0), vec![1.0, 3.0]);
        assert_eq!(at(7.0), vec![1.0, 3.0]);
        assert!(dist(&at(0.125), &[0.5, 0.0]) < 1e-12);
        assert!(dist(&at(0.25), &[1.0, 0.0]) < 1e-12);
        assert!(dist(&at(0.5), &[1.0, 1.0]) < 1e-12);
        assert_eq!(at_fraction(&[], 0.5), None);
        assert_eq!(at_fraction(&[vec![2.0]], 0.5), Some(vec![2.0]));
        // Repeated points (zero-length segments) are passed over.
        let stutter = vec![vec![0.0], vec![0.0], vec![2.0], vec![2.0]];
        assert!(dist(&at_fraction(&stutter, 0.25).unwrap(), &[0.5]) < 1e-12);

        // Random 7-joint polylines: the point lies on the path, and the arc length walked to it
        // is t of the whole (the path's length up to the point, measured independently).
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..200 {
            let n = rng.random_range(2..12);
            let path: Vec<Vec<f64>> = (0..n).map(|_| (0..7).map(|_| rng.random_range(-2.0..2.0)).collect()).collect();
            let total = length(&path);
            let t: f64 = rng.random_range(0.0..1.0);
            let p = at_fraction(&path, t).unwrap();
            // The segment p lies on, and the arc length up to it.
            let (k, walked) = (0..n - 1)
                .find_map(|k| {
                    let (a, b) = (&path[k], &path[k + 1]);
                    let on = (dist(a, &p) + dist(&p, b) - dist(a, b)).abs() < 1e-9;
                    on.then(|| (k, length(&path[..=k]) + dist(a, &p)))
                })
                .expect("the point lies on a segment of the path");
            assert!((walked - t * total).abs() < 1e-9 * total.max(1.0), "segment {k}: {walked} vs {}", t * total);
        }
    }
}
