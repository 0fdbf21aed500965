//! Polishing the most likely particle to the mode of the trimmed likelihood (our addition,
//! `filter.refine_mode`).
//!
//! How it works: the Scaling Series stops at the terminal radius δ* and its heaviest particle is a
//! draw of the last cover, so it lies up to δ* (1.7 mm, 0.1°) from the mode of the likelihood —
//! and on clouds that constrain the pose well (tactile points on every side) the last covers are
//! too coarse to reach the bottom of the basin at all. From that particle, Gauss–Newton steps on
//! the trimmed potential of Eq. 6 descend to the mode: each step pairs every measurement with its
//! closest (visible, Eq. 4) surface point at the current pose, keeps the `inlier_fraction` best
//! pairs (the same trimming as the likelihood; with `outlier_cap_sigma`, the pairs within the
//! cap; with the outlier mixture, every pair weighed by the share of its likelihood the inlier
//! part holds at the outlier weight estimated from the pairs — iteratively reweighted least
//! squares), and solves the linearised point-to-plane least
//! squares for a rigid update (6×6 normal equations). A step is taken only when the exact trimmed
//! potential decreases (else it is halved, at most four times); the descent stops when no step
//! helps or the update is below 1 µm and 1e-4°. The result is a local optimum no worse than the
//! particle it started from; it never leaves the basin the filter chose.

use super::measurement::{MeasurementModel, Scratch};
use crate::math::{pose, Pose};
use nalgebra::{Matrix6, Point3, UnitQuaternion, Vector3, Vector6};

/// Most Gauss–Newton steps of one refinement.
const MAX_STEPS: usize = 40;

/// Descends from `start` to a local minimum of `mm`'s trimmed potential; returns the pose and its
/// potential (exact distances), on `mm`'s measurements, viewpoints and noise.
pub fn refine_mode(mm: &MeasurementModel, start: &Pose, start_potential: f64) -> (Pose, f64) {
    let mut scratch = Scratch::default();
    let (mut x, mut u) = (*start, start_potential);
    let (keep, within) = (mm.kept(), mm.cap_distance_sq());
    for _ in 0..MAX_STEPS {
        let Some(step) = gauss_newton_step(mm, &x, keep, within) else { break };
        let (mut improved, mut scale) = (false, 1.0);
        for _ in 0..5 {
            let s = pose(
                step.translation.vector * scale,
                UnitQuaternion::from_scaled_axis(step.rotation.scaled_axis() * scale),
            );
            let candidate = s * x;
            let uc = mm.potential(&candidate, &mut scratch);
            if uc < u {
                x = candidate;
                u = uc;
                improved = true;
                break;
            }
            scale *= 0.5;
        }
        let small = step.translation.vector.norm() * scale < 1e-6 && step.rotation.angle().to_degrees() * scale < 1e-4;
        if !improved || small {
            break;
        }
    }
    (x, u)
}

/// A measurement paired with its closest surface point: (squared distance in noise units,
/// surface point, normal, measurement, weight 1/σ² along the normal).
type Pair = (f64, Vector3<f64>, Vector3<f64>, Vector3<f64>, f64);

/// One linearised point-to-plane step on the `keep` closest pairs at pose `x` — with a capped
/// potential, on the pairs closer than the cap (`within`, m²; at least six), the only ones whose
/// terms a small step changes.
fn gauss_newton_step(mm: &MeasurementModel, x: &Pose, keep: usize, within: Option<f64>) -> Option<Pose> {
    let (mut a, b, centre) = normal_equations(mm, x, keep, within)?;
    a += Matrix6::identity() * (1e-9 * (a.trace() + 1e-12));
    let sol = a.cholesky()?.solve(&b);
    let omega = Vector3::new(sol[0], sol[1], sol[2]);
    let t = Vector3::new(sol[3], sol[4], sol[5]);
    let rot = UnitQuaternion::from_scaled_axis(omega);
    // Rotate about `centre`: p ↦ R(p − c) + c + t.
    Some(pose(centre + t - rot * centre, rot))
}

/// The normal equations A·δ = b of the linearised point-to-plane least squares at `x` (see
/// [`gauss_newton_step`]), and the centre the rotation turns about.
fn normal_equations(
    mm: &MeasurementModel,
    x: &Pose,
    keep: usize,
    within: Option<f64>,
) -> Option<(Matrix6<f64>, Vector6<f64>, Vector3<f64>)> {
    let (model, points) = (mm.model(), mm.points());
    let inv = x.inverse();
    // Each measurement's viewpoint in the model frame (one per run of a measurement set).
    // (a viewpoint, world, and the same in the model frame), the last one met.
    type Seen = (Option<Vector3<f64>>, Option<Vector3<f64>>);
    let mut last: Option<Seen> = None;
    let mut view_local = |i: usize| {
        let v = mm.viewpoint_of(i);
        match last {
            Some((w, local)) if w == v => local,
            _ => {
                let local = v.map(|v| (inv * Point3::from(v)).coords);
                last = Some((v, local));
                local
            }
        }
    };
    // (squared distance, surface point, its normal, measurement), world frame.
    // With each measurement's own noise, pairs are ranked and weighed in its units, and the cap
    // is the model's (in those units) rather than the distance `within`.
    let mut pairs: Vec<Pair> = points
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let local = (inv * Point3::from(*d)).coords;
            let sp = model.closest_visible_point(&local, view_local(i).as_ref());
            let p = (x * Point3::from(sp.point)).coords;
            let n = x.rotation * sp.normal;
            match mm.point_noise(i) {
                Some(noise) => {
                    let w = 1.0 / noise.variance_along(&n);
                    ((d - p).norm_squared() * w, p, n, *d, w)
                }
                None => ((d - p).norm_squared(), p, n, *d, 1.0),
            }
        })
        .collect();
    if let Some(mix) = mm.mixture() {
        // The mixture: every pair, weighed by the share of its likelihood its inlier part holds
        // at the outlier weight estimated from the pairs (iteratively reweighted least squares;
        // the weight is the potential's derivative in the pair's term).
        // Terms in noise units (a common σ: the squared distance over σ²).
        let unit = if mm.point_noise(0).is_some() { 1.0 } else { mm.mean_inverse_variance() };
        let terms: Vec<f64> = pairs.iter().map(|p| p.0 * unit).collect();
        let eps = mix.weight(&terms);
        for (p, t) in pairs.iter_mut().zip(&terms) {
            p.4 *= mix.inlier_share(*t, eps);
        }
        pairs.retain(|p| p.4 > 0.0);
        if pairs.len() < 6 {
            return None;
        }
    } else {
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let limit = match (within, mm.point_noise(0).is_some()) {
            (Some(_), true) => mm.cap(),
            (w, _) => w,
        };
        let keep = limit.map_or(keep, |w| pairs.iter().filter(|p| p.0 < w).count());
        pairs.truncate(keep.max(6).min(pairs.len()));
    }
    let centre = pairs.iter().map(|p| p.1).sum::<Vector3<f64>>() / pairs.len() as f64;
    let mut a = Matrix6::zeros();
    let mut b = Vector6::zeros();
    for (_, p, n, d, w) in &pairs {
        // Rotation about the pairs' centre keeps the normal equations well conditioned.
        let c = (p - centre).cross(n);
        let j = Vector6::new(c.x, c.y, c.z, n.x, n.y, n.z);
        let r = (p - d).dot(n);
        a += j * j.transpose() * *w;
        b -= j * (r * w);
    }
    Some((a, b, centre))
}

/// The poses of `poses` that lie more than `pos` (m) or `rot` (radians) from every earlier one
/// kept, in order.
pub fn distinct_poses(poses: &[Pose], pos: f64, rot: f64) -> Vec<Pose> {
    let mut out: Vec<Pose> = Vec::with_capacity(poses.len());
    for p in poses {
        let far = out.iter().all(|q| {
            (p.translation.vector - q.translation.vector).norm() > pos || p.rotation.angle_to(&q.rotation) > rot
        });
        if far {
            out.push(*p);
        }
    }
    out
}

/// Indices of up to `k` particles: the least-potential one, then the next best ones that lie
/// more than 1 cm or 10° from every one chosen so far (distinct basins).
pub fn distinct_starts(poses: &[Pose], potentials: &[f64], k: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..poses.len()).collect();
    order.sort_by(|&a, &b| potentials[a].total_cmp(&potentials[b]).then(a.cmp(&b)));
    let mut out: Vec<usize> = Vec::with_capacity(k);
    for i in order {
        if out.len() == k {
            break;
        }
        let far = out.iter().all(|&j| {
            (poses[i].translation.vector - poses[j].translation.vector).norm() > 0.01
                || poses[i].rotation.angle_to(&poses[j].rotation) > 10f64.to_radians()
        });
        if far {
            out.push(i);
        }
    }
    out
}
