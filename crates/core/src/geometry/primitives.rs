//! Analytic object models: box, cylinder (axis z), sphere, all centred on their frame's origin.
//!
//! Each gives the exact closest surface point to a query (`closest_point`) and the exact closest
//! point among the surface points *visible* from a viewpoint (`closest_visible_point`, paper Eq. 4:
//! the surface normal must face the viewer, `n · (v − x) > 0`). For these convex shapes the
//! facing test is an exact visibility test:
//! - box: a face is visible iff the viewpoint lies beyond its plane; the answer is the best
//!   clamp of the query onto the visible faces (at most three);
//! - cylinder: the visible lateral surface is an arc of half-angle `acos(r/ρ)` about the viewpoint's
//!   azimuth (ρ its distance to the axis), independent of height; the query's azimuth is clamped to
//!   that arc and its height to the side; a cap is visible iff the viewpoint is beyond its plane;
//! - sphere: the visible surface is the cap of half-angle `acos(r/|v|)` about the viewpoint's
//!   direction; the query's direction is clamped to it along the great circle through both.

use super::SurfacePoint;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Closest point on an axis-aligned box of half extents `h`, optionally only on faces visible
/// from `view`. `None` when no face is visible (viewpoint inside the box).
pub fn box_closest(h: &Vector3<f64>, p: &Vector3<f64>, view: Option<&Vector3<f64>>) -> Option<SurfacePoint> {
    let sides = view.map(|v| box_visible_sides(h, v));
    let (x, k, s) = box_closest_face(h, p, sides.as_ref())?;
    let mut n = Vector3::zeros();
    n[k] = s;
    Some(SurfacePoint { point: x, normal: n })
}

/// The side of each axis whose box face faces `view` (−1 or +1; 0 where neither does): at most
/// one per axis, and none when the viewpoint is inside the box. Depends on the viewpoint only, so
/// the measurement model computes it once per pose for [`box_visible_dist2`].
pub fn box_visible_sides(h: &Vector3<f64>, view: &Vector3<f64>) -> [f64; 3] {
    [0, 1, 2].map(|k| {
        if view[k] < -h[k] {
            -1.0
        } else if view[k] > h[k] {
            1.0
        } else {
            0.0
        }
    })
}

/// |p − x|² for the point x that [`box_closest`] returns for a viewpoint with these visible
/// `sides` (the same point, the same rounding), without building it; `None` when no side is
/// visible.
#[inline]
pub fn box_visible_dist2(h: &Vector3<f64>, p: &Vector3<f64>, sides: &[f64; 3]) -> Option<f64> {
    box_closest_face(h, p, Some(sides)).map(|(x, _, _)| (p - x).norm_squared())
}

/// The closest point on the box faces allowed by `sides` (see [`box_visible_sides`]; `None`: both
/// faces of every axis) with its face: axis k and side s = ±1.
#[inline]
fn box_closest_face(
    h: &Vector3<f64>,
    p: &Vector3<f64>,
    sides: Option<&[f64; 3]>,
) -> Option<(Vector3<f64>, usize, f64)> {
    // Clamp once; the closest point on face (k, s) is the clamp with coordinate k set to s·h_k, at
    // squared distance |c − p|² − (c_k − p_k)² + (s·h_k − p_k)².
    let c = Vector3::new(p.x.clamp(-h.x, h.x), p.y.clamp(-h.y, h.y), p.z.clamp(-h.z, h.z));
    let base = (c - p).norm_squared();
    let mut best = (f64::INFINITY, 0usize, 0.0f64);
    let mut consider = |d: f64, k: usize, s: f64| {
        if d < best.0 {
            best = (d, k, s);
        }
    };
    for k in 0..3 {
        let rest = base - (c[k] - p[k]).powi(2);
        match sides {
            Some(s) if s[k] != 0.0 => consider(rest + (s[k] * h[k] - p[k]).powi(2), k, s[k]),
            Some(_) => {}
            None => {
                consider(rest + (-h[k] - p[k]).powi(2), k, -1.0);
                consider(rest + (h[k] - p[k]).powi(2), k, 1.0);
            }
        }
    }
    if best.0 == f64::INFINITY {
        return None;
    }
    let (_, k, s) = best;
    let mut x = c;
    x[k] = s * h[k];
    Some((x, k, s))
}

fn wrap_angle(a: f64) -> f64 {
    let mut a = (a + PI) % (2.0 * PI);
    if a < 0.0 {
        a += 2.0 * PI;
    }
    a - PI
}

/// Closest point on a closed cylinder (radius `r`, half height `hh`, axis z), optionally only
/// among the points visible from `view`.
pub fn cylinder_closest(r: f64, hh: f64, p: &Vector3<f64>, view: Option<&Vector3<f64>>) -> Option<SurfacePoint> {
    let mut best: Option<(f64, SurfacePoint)> = None;
    let mut consider = |x: Vector3<f64>, n: Vector3<f64>| {
        let d = (x - p).norm_squared();
        if best.as_ref().is_none_or(|b| d < b.0) {
            best = Some((d, SurfacePoint { point: x, normal: n }));
        }
    };
    // Lateral surface.
    let phi_p = if p.x == 0.0 && p.y == 0.0 { 0.0 } else { p.y.atan2(p.x) };
    let side_phi = match view {
        None => Some(phi_p),
        Some(v) => {
            let rho = v.x.hypot(v.y);
            if rho <= r {
                None
            } else {
                let alpha = (r / rho).acos();
                let beta = v.y.atan2(v.x);
                Some(beta + wrap_angle(phi_p - beta).clamp(-alpha, alpha))
            }
        }
    };
    if let Some(phi) = side_phi {
        let n = Vector3::new(phi.cos(), phi.sin(), 0.0);
        consider(Vector3::new(r * n.x, r * n.y, p.z.clamp(-hh, hh)), n);
    }
    // Caps.
    for s in [-1.0, 1.0] {
        if let Some(v) = view {
            if s * v.z <= hh {
                continue;
            }
        }
        let rad = p.x.hypot(p.y);
        let (x, y) = if rad > r { (p.x * r / rad, p.y * r / rad) } else { (p.x, p.y) };
        consider(Vector3::new(x, y, s * hh), Vector3::new(0.0, 0.0, s));
    }
    best.map(|b| b.1)
}

/// Closest point on a sphere of radius `r`, optionally only on the cap visible from `view`.
pub fn sphere_closest(r: f64, p: &Vector3<f64>, view: Option<&Vector3<f64>>) -> Option<SurfacePoint> {
    let pn = p.norm();
    let dir = if pn > 1e-15 { p / pn } else { view.map(|v| v.normalize()).unwrap_or(Vector3::z()) };
    let n = match view {
        None => dir,
        Some(v) => {
            let vn = v.norm();
            if vn <= r {
                return None;
            }
            let vh = v / vn;
            let cos_a = r / vn;
            if dir.dot(&vh) >= cos_a {
                dir
            } else {
                let perp = dir - vh * dir.dot(&vh);
                let w = if perp.norm() > 1e-12 {
                    perp.normalize()
                } else {
                    vh.cross(&Vector3::x()).try_normalize(1e-9).unwrap_or(Vector3::y())
                };
                vh * cos_a + w * (1.0 - cos_a * cos_a).sqrt()
            }
        }
    };
    Some(SurfacePoint { point: n * r, normal: n })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn box_distance_from_visible_sides_is_the_closest_points_distance() {
        // The measurement model's shortcut must give exactly (bit for bit) |p − x|² for the x of
        // `box_closest`, for viewpoints outside (one to three sides visible) and inside the box.
        let h = Vector3::new(0.02, 0.035, 0.05);
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut visible_counts = [0; 4];
        for _ in 0..2000 {
            let p = Vector3::from_fn(|k, _| rng.random_range(-3.0..3.0) * h[k]);
            let v = Vector3::from_fn(|k, _| rng.random_range(-4.0..4.0) * h[k]);
            let sides = box_visible_sides(&h, &v);
            let n = sides.iter().filter(|&&s| s != 0.0).count();
            visible_counts[n] += 1;
            match box_closest(&h, &p, Some(&v)) {
                Some(x) => assert_eq!(box_visible_dist2(&h, &p, &sides), Some((p - x.point).norm_squared())),
                None => assert_eq!((n, box_visible_dist2(&h, &p, &sides)), (0, None)),
            }
        }
        assert!(visible_counts.iter().all(|&c| c > 0), "{visible_counts:?}");
    }

    /// Brute force over a dense sampling of the visible surface: the analytic answer is never
    /// farther than the best sample.
    fn check_against_samples(
        samples: &[SurfacePoint],
        f: impl Fn(&Vector3<f64>, Option<&Vector3<f64>>) -> Option<SurfacePoint>,
        tol: f64,
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..300 {
            let p = Vector3::new(rng.random_range(-0.1..0.1), rng.random_range(-0.1..0.1), rng.random_range(-0.1..0.1));
            let v = Vector3::new(rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5));
            let Some(sp) = f(&p, Some(&v)) else { continue };
            assert!(sp.normal.dot(&(v - sp.point)) >= -1e-9, "answer not visible");
            let got = (sp.point - p).norm();
            let brute = samples
                .iter()
                .filter(|s| s.normal.dot(&(v - s.point)) > 0.0)
                .map(|s| (s.point - p).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(got <= brute + 1e-9, "analytic {got} worse than sampled {brute}");
            assert!(got >= brute - tol, "analytic {got} much better than sampled {brute}");
        }
    }

    #[test]
    fn box_visible_closest_matches_dense_sampling() {
        let h = Vector3::new(0.02, 0.04, 0.05);
        let shape = crate::geometry::Shape::Box { half: h };
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let samples: Vec<_> = (0..60000).map(|_| shape.sample_surface(&mut rng)).collect();
        check_against_samples(&samples, |p, v| box_closest(&h, p, v), 0.002);
    }

    #[test]
    fn cylinder_visible_closest_matches_dense_sampling() {
        let shape = crate::geometry::Shape::Cylinder { radius: 0.015, half_height: 0.05 };
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let samples: Vec<_> = (0..60000).map(|_| shape.sample_surface(&mut rng)).collect();
        check_against_samples(&samples, |p, v| cylinder_closest(0.015, 0.05, p, v), 0.002);
    }

    #[test]
    fn sphere_visible_closest_matches_dense_sampling() {
        let shape = crate::geometry::Shape::Sphere { radius: 0.03 };
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let samples: Vec<_> = (0..60000).map(|_| shape.sample_surface(&mut rng)).collect();
        check_against_samples(&samples, |p, v| sphere_closest(0.03, p, v), 0.002);
    }

    #[test]
    fn plain_closest_point_inside_box_goes_to_nearest_face() {
        let h = Vector3::new(0.02, 0.04, 0.05);
        let sp = box_closest(&h, &Vector3::new(0.015, 0.0, 0.0), None).unwrap();
        assert!((sp.point - Vector3::new(0.02, 0.0, 0.0)).norm() < 1e-12);
        assert_eq!(sp.normal, Vector3::x());
    }

    #[test]
    fn viewpoint_inside_sees_nothing() {
        let h = Vector3::new(0.02, 0.04, 0.05);
        assert!(box_closest(&h, &Vector3::new(1.0, 0.0, 0.0), Some(&Vector3::zeros())).is_none());
        assert!(sphere_closest(0.03, &Vector3::x(), Some(&Vector3::zeros())).is_none());
    }
}
