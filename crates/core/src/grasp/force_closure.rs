//! Force closure under Coulomb friction (Nguyen 1986; Ferrari & Canny 1992), as the paper's
//! success test (b) of §4.1.2.
//!
//! How it works: each contact's friction cone (half-angle atan μ) is linearised by `cone_edges`
//! forces fⱼ = n + μ(cos φⱼ t₁ + sin φⱼ t₂) (unit normal component, n pointing into the object);
//! each gives the wrench wⱼ = [fⱼ; (p − c) × fⱼ / ρ] about the object centre c, torques scaled by
//! the length ρ (default: the largest contact distance to c) so forces and torques are comparable.
//! The grasp is force-closed when the origin lies *strictly inside* the convex hull of the wrenches.
//! That is decided exactly by a linear program: the origin is an interior point iff the wrenches
//! affinely span R⁶ and 0 = Σλᵢwᵢ with Σλᵢ = 1 and every λᵢ ≥ t for some t > 0 (maximise t).
//! The Ferrari–Canny quality ε (radius of the largest origin-centred ball in the hull, L¹ grasp) is
//! min over unit directions u of maxᵢ u·wᵢ; it is estimated by minimising that support function
//! from 2,048 fixed pseudo-random directions refined by a local search, which converges to ε from
//! above (report it as an estimate; it is 0 when the grasp is not closed).
//!
//! Where only the verdict counts (the grasp ranking's closings), [`force_closure_with`] first
//! looks for a certificate — strictly positive weights in the wrenches' null space, by
//! alternating projections from the uniform weights — and leaves to the LP only the grasps it
//! cannot certify; its verdict is the LP's.

use crate::params::{count_in_range, in_range, ParamError};
use nalgebra::{Unit, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// A frictional point contact on the object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Contact point (world frame).
    pub point: Vector3<f64>,
    /// Unit normal pointing *into* the object (the direction the finger pushes).
    pub normal: Unit<Vector3<f64>>,
}

/// Force-closure parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForceClosureParams {
    /// Coulomb friction coefficient μ (unitless).
    pub friction: f64,
    /// Edges of the linearised friction cone.
    pub cone_edges: usize,
    /// Torque scale ρ (m); `None`: the largest distance from a contact to the centre.
    pub torque_scale_m: Option<f64>,
    /// Also estimate the Ferrari–Canny ε (costly; the closure test does not need it).
    pub epsilon: bool,
}

impl Default for ForceClosureParams {
    fn default() -> Self {
        Self { friction: 0.5, cone_edges: 8, torque_scale_m: None, epsilon: true }
    }
}

impl ForceClosureParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        in_range("grasp.friction", self.friction, 0.0, 10.0)?;
        count_in_range("grasp.cone_edges", self.cone_edges, 3, 64)?;
        if let Some(r) = self.torque_scale_m {
            crate::params::in_range_open_low("grasp.torque_scale_m", r, 0.0, 100.0)?;
        }
        Ok(())
    }
}

/// The verdict on one set of contacts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceClosure {
    /// Origin strictly inside the hull of the contact wrenches.
    pub closed: bool,
    /// Ferrari–Canny ε estimate (0 when not closed or not requested).
    pub epsilon: f64,
    /// The LP's margin t* (smallest convex weight of a wrench; > 0 iff closed, given full rank).
    pub margin: f64,
}

/// The primitive contact wrenches of a grasp about `centre`.
pub fn contact_wrenches(
    contacts: &[Contact],
    centre: &Vector3<f64>,
    friction: f64,
    edges: usize,
    rho: f64,
) -> Vec<Vector6<f64>> {
    let mut out = Vec::with_capacity(contacts.len() * edges);
    for c in contacts {
        let n = c.normal.into_inner();
        let helper = if n.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let t1 = n.cross(&helper).normalize();
        let t2 = n.cross(&t1);
        let r = c.point - centre;
        for j in 0..edges {
            let phi = std::f64::consts::TAU * j as f64 / edges as f64;
            let f = n + (t1 * phi.cos() + t2 * phi.sin()) * friction;
            let tau = r.cross(&f) / rho;
            out.push(Vector6::new(f.x, f.y, f.z, tau.x, tau.y, tau.z));
        }
    }
    out
}

/// Decides force closure of `contacts` on an object whose centre (of mass) is `centre`, with the
/// LP's margin t* (and ε when `params.epsilon`).
pub fn force_closure(
    contacts: &[Contact],
    centre: &Vector3<f64>,
    params: &ForceClosureParams,
) -> Result<ForceClosure, ParamError> {
    force_closure_with(contacts, centre, params, false)
}

/// [`force_closure`]; with `verdict_only`, sooner: a grasp whose wrenches have a strictly
/// positive null-space combination ([`projected_weights`]) is closed without the LP, which
/// decides the others — the same verdict, but the reported `margin` is then that combination's
/// smallest weight, a lower bound on the LP's t*, and ε is not estimated.
pub fn force_closure_with(
    contacts: &[Contact],
    centre: &Vector3<f64>,
    params: &ForceClosureParams,
    verdict_only: bool,
) -> Result<ForceClosure, ParamError> {
    let open = ForceClosure { closed: false, epsilon: 0.0, margin: 0.0 };
    let Some(w) = spanning_wrenches(contacts, centre, params)? else { return Ok(open) };
    if verdict_only {
        if let Some(margin) = projected_weights(&w) {
            return Ok(ForceClosure { closed: true, epsilon: 0.0, margin });
        }
    }
    let margin = interior_margin(&w);
    if margin <= MIN_MARGIN {
        return Ok(ForceClosure { closed: false, epsilon: 0.0, margin: margin.max(0.0) });
    }
    let epsilon = if params.epsilon && !verdict_only { ferrari_canny(&w) } else { 0.0 };
    Ok(ForceClosure { closed: true, epsilon, margin })
}

/// The LP margin above which the origin counts as strictly inside the wrenches' hull.
const MIN_MARGIN: f64 = 1e-9;

/// The contact wrenches when they affinely span R⁶ (`None`: fewer than two contacts, or rank
/// deficient — not closed).
fn spanning_wrenches(
    contacts: &[Contact],
    centre: &Vector3<f64>,
    params: &ForceClosureParams,
) -> Result<Option<Vec<Vector6<f64>>>, ParamError> {
    params.validate()?;
    if contacts.len() < 2 {
        return Ok(None);
    }
    let rho = params
        .torque_scale_m
        .unwrap_or_else(|| contacts.iter().map(|c| (c.point - centre).norm()).fold(0.0, f64::max))
        .max(1e-9);
    let w = contact_wrenches(contacts, centre, params.friction, params.cone_edges, rho);
    // Full affine rank: the wrenches minus their mean span R⁶.
    let mean = w.iter().sum::<Vector6<f64>>() / w.len() as f64;
    // Rank of the centred wrenches from the eigenvalues of their 6 × 6 scatter matrix (the squared
    // singular values).
    let scatter: nalgebra::Matrix6<f64> = w.iter().map(|x| (x - mean) * (x - mean).transpose()).sum();
    let ev = scatter.symmetric_eigenvalues();
    let scale = ev.max().max(1e-24);
    Ok((ev.iter().filter(|&&e| e > 1e-18 * scale).count() == 6).then_some(w))
}

/// A certificate of closure: weights λ in the null space of the 6 × n wrench matrix W with every
/// λᵢ > 0, so that 0 = Σ(λᵢ/Σλ)wᵢ with strictly positive convex weights and (the wrenches spanning
/// R⁶) the origin is interior, the LP's t* being at least min λᵢ/Σλ. They are sought by
/// alternating projections: the uniform weights 1/n projected onto the null space,
/// λ ← λ − Wᵀ(WWᵀ)⁻¹Wλ, then, while some weight is below 1/(20n), those raised to it and the
/// result projected again, at most [`CERTIFICATE_ROUNDS`] times. Returns the bound when it is at
/// least 10⁻⁶ (a thousand times the LP's threshold) and the residual |Wλ| is at rounding level;
/// `None` leaves the verdict to the LP.
fn projected_weights(w: &[Vector6<f64>]) -> Option<f64> {
    let n = w.len() as f64;
    let gram: nalgebra::Matrix6<f64> = w.iter().map(|x| x * x.transpose()).sum();
    let chol = gram.cholesky()?;
    let project = |lambda: &mut [f64]| {
        let wl: Vector6<f64> = w.iter().zip(lambda.iter()).map(|(x, l)| x * *l).sum();
        let y = chol.solve(&wl);
        lambda.iter_mut().zip(w).for_each(|(l, x)| *l -= x.dot(&y));
    };
    let floor = 0.05 / n;
    let mut lambda = vec![1.0 / n; w.len()];
    project(&mut lambda);
    for _ in 0..CERTIFICATE_ROUNDS {
        if lambda.iter().all(|&l| l >= floor) {
            break;
        }
        lambda.iter_mut().for_each(|l| *l = l.max(floor));
        project(&mut lambda);
    }
    let total: f64 = lambda.iter().sum();
    let smallest = lambda.iter().copied().fold(f64::INFINITY, f64::min);
    if total.is_nan() || total <= 0.0 || smallest / total < 1e-6 {
        return None;
    }
    let residual: Vector6<f64> = w.iter().zip(&lambda).map(|(x, l)| x * (*l / total)).sum();
    let scale = w.iter().map(|x| x.norm()).fold(0.0, f64::max);
    (residual.norm() <= 1e-9 * scale).then_some(smallest / total)
}

/// Most rounds of [`projected_weights`]'s alternating projections.
const CERTIFICATE_ROUNDS: usize = 100;

/// max t s.t. Σλᵢwᵢ = 0, Σλᵢ = 1, λᵢ ≥ t (t ≤ 1/n); −1 when infeasible. Solved with
/// λᵢ = t + μᵢ, μᵢ ≥ 0, so that the lower bounds are variable bounds and the program has only the
/// seven equality rows t·Σwᵢ + Σμᵢwᵢ = 0 and n·t + Σμᵢ = 1.
fn interior_margin(w: &[Vector6<f64>]) -> f64 {
    use microlp::{ComparisonOp, OptimizationDirection, Problem};
    let n = w.len();
    let total: Vector6<f64> = w.iter().sum();
    let mut lp = Problem::new(OptimizationDirection::Maximize);
    let t = lp.add_var(1.0, (-1.0, 1.0 / n as f64));
    let mu: Vec<_> = (0..n).map(|_| lp.add_var(0.0, (0.0, 2.0))).collect();
    for r in 0..6 {
        let mut row: Vec<_> = mu.iter().zip(w).map(|(&m, wi)| (m, wi[r])).collect();
        row.push((t, total[r]));
        lp.add_constraint(row.as_slice(), ComparisonOp::Eq, 0.0);
    }
    let mut sum: Vec<_> = mu.iter().map(|&m| (m, 1.0)).collect();
    sum.push((t, n as f64));
    lp.add_constraint(sum.as_slice(), ComparisonOp::Eq, 1.0);
    match lp.solve().ok().and_then(|o| o.into_solution().ok()) {
        Some(s) => s.var_value(t),
        None => -1.0,
    }
}

/// min over unit u of maxᵢ u·wᵢ: fixed random starts, then a shrinking-step local search.
fn ferrari_canny(w: &[Vector6<f64>]) -> f64 {
    let support = |u: &Vector6<f64>| w.iter().map(|x| x.dot(u)).fold(f64::NEG_INFINITY, f64::max);
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed);
    let random_unit = |rng: &mut ChaCha8Rng| loop {
        let v = Vector6::from_fn(|_, _| rng.random_range(-1.0..1.0));
        if v.norm() > 1e-3 && v.norm() <= 1.0 {
            return v.normalize();
        }
    };
    let mut starts: Vec<(f64, Vector6<f64>)> = (0..2048)
        .map(|_| {
            let u = random_unit(&mut rng);
            (support(&u), u)
        })
        .collect();
    starts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best = starts[0].0;
    for &(mut h, mut u) in starts.iter().take(8) {
        let mut step = 0.2;
        while step > 1e-6 {
            let mut improved = false;
            for _ in 0..24 {
                let cand = (u + random_unit(&mut rng) * step).normalize();
                let hc = support(&cand);
                if hc < h {
                    h = hc;
                    u = cand;
                    improved = true;
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
        best = best.min(h);
    }
    best.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(p: [f64; 3], n: [f64; 3]) -> Contact {
        Contact { point: Vector3::from(p), normal: Unit::new_normalize(Vector3::from(n)) }
    }

    /// A finger pad touching a face: three contact points 5 mm apart around `p`.
    fn pad(p: [f64; 3], n: [f64; 3]) -> Vec<Contact> {
        let nv = Vector3::from(n);
        let t1 = nv.cross(&Vector3::z()).try_normalize(1e-9).unwrap_or(Vector3::x());
        let t2 = nv.cross(&t1);
        (0..3)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 3.0;
                let q = Vector3::from(p) + (t1 * a.cos() + t2 * a.sin()) * 0.005;
                Contact { point: q, normal: Unit::new_normalize(nv) }
            })
            .collect()
    }

    #[test]
    fn antipodal_pinch_on_a_box_needs_friction() {
        // Two finger pads pressing the ±y faces of a box, opposite each other.
        let mut contacts = pad([0.0, 0.03, 0.0], [0.0, -1.0, 0.0]);
        contacts.extend(pad([0.0, -0.03, 0.0], [0.0, 1.0, 0.0]));
        let centre = Vector3::zeros();
        let with = force_closure(&contacts, &centre, &ForceClosureParams::default()).unwrap();
        assert!(with.closed, "{with:?}");
        assert!(with.epsilon > 0.0);
        let without =
            force_closure(&contacts, &centre, &ForceClosureParams { friction: 0.0, ..Default::default() }).unwrap();
        assert!(!without.closed);
        // Two single points cannot resist a turn about the line through them (point contacts).
        let points = [c([0.0, 0.03, 0.0], [0.0, -1.0, 0.0]), c([0.0, -0.03, 0.0], [0.0, 1.0, 0.0])];
        assert!(!force_closure(&points, &centre, &ForceClosureParams::default()).unwrap().closed);
        // Pads that are not opposite (offset along x beyond the friction cone) do not close.
        let mut skew = pad([0.05, 0.03, 0.0], [0.0, -1.0, 0.0]);
        skew.extend(pad([-0.05, -0.03, 0.0], [0.0, 1.0, 0.0]));
        assert!(
            !force_closure(&skew, &centre, &ForceClosureParams { friction: 0.3, ..Default::default() }).unwrap().closed
        );
    }

    #[test]
    fn the_verdict_without_the_lp_is_the_lps_verdict() {
        // Random grasps on a 6 × 4 × 10 cm box: two to four pads, each on a random face at a
        // random place, its normal tilted up to 40° off the face's, friction 0.2-1. The verdict
        // must be the LP's on every one, its margin no larger than the LP's t*, and the
        // certificate must decide most closed grasps (else it saves nothing).
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let half = Vector3::new(0.03, 0.02, 0.05);
        let (mut closed, mut certified, mut open) = (0, 0, 0);
        for _ in 0..3000 {
            let mut contacts = Vec::new();
            for _ in 0..rng.random_range(2..=4) {
                let axis = rng.random_range(0..3);
                let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
                let mut p = Vector3::from_fn(|k, _| rng.random_range(-half[k]..half[k]) * 0.8);
                p[axis] = sign * half[axis];
                let mut n = Vector3::zeros();
                n[axis] = -sign;
                let tilt = Vector3::from_fn(|_, _| rng.random_range(-0.6..0.6));
                let n = (n + tilt - n * n.dot(&tilt)).normalize();
                contacts.extend(pad([p.x, p.y, p.z], [n.x, n.y, n.z]));
            }
            let params = ForceClosureParams { friction: rng.random_range(0.2..1.0), ..Default::default() };
            let centre = Vector3::zeros();
            let lp = force_closure(&contacts, &centre, &params).unwrap();
            let fast = force_closure_with(&contacts, &centre, &params, true).unwrap();
            assert_eq!(lp.closed, fast.closed, "{contacts:?} {params:?}");
            assert!(fast.margin <= lp.margin + 1e-9, "{} > {}", fast.margin, lp.margin);
            if lp.closed {
                closed += 1;
                let w = spanning_wrenches(&contacts, &centre, &params).unwrap().unwrap();
                certified += usize::from(projected_weights(&w).is_some());
            } else {
                open += 1;
            }
        }
        assert!(closed > 300 && open > 300, "{closed} closed, {open} open");
        assert!(certified * 2 > closed, "{certified} of {closed} certified");
    }

    #[test]
    fn three_fingers_120_degrees_apart_close_a_sphere() {
        let r = 0.03;
        let contacts: Vec<Contact> = (0..3)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 3.0;
                let p = Vector3::new(a.cos(), a.sin(), 0.0) * r;
                Contact { point: p, normal: Unit::new_normalize(-p) }
            })
            .collect();
        let fc = force_closure(&contacts, &Vector3::zeros(), &ForceClosureParams::default()).unwrap();
        assert!(fc.closed, "{fc:?}");
    }

    #[test]
    fn contacts_on_one_face_only_are_not_closed() {
        let contacts = [
            c([0.01, 0.03, 0.01], [0.0, -1.0, 0.0]),
            c([-0.01, 0.03, 0.01], [0.0, -1.0, 0.0]),
            c([0.0, 0.03, -0.01], [0.0, -1.0, 0.0]),
        ];
        let fc =
            force_closure(&contacts, &Vector3::zeros(), &ForceClosureParams { friction: 1.0, ..Default::default() })
                .unwrap();
        assert!(!fc.closed);
    }

    #[test]
    fn epsilon_grows_with_friction() {
        let contacts = [
            c([0.0, 0.03, 0.0], [0.0, -1.0, 0.0]),
            c([0.0, -0.03, 0.0], [0.0, 1.0, 0.0]),
            c([0.03, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        ];
        let e = |mu: f64| {
            force_closure(&contacts, &Vector3::zeros(), &ForceClosureParams { friction: mu, ..Default::default() })
                .unwrap()
                .epsilon
        };
        assert!(e(0.8) > e(0.3), "{} vs {}", e(0.8), e(0.3));
    }
}
