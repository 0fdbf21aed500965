//! Closed-loop inverse kinematics by damped least squares (Buss 2004; the paper's §4.1.1 uses
//! closed-loop IK [8] to discard unreachable hand poses).
//!
//! How it works: the task error is e = [p* − p; L·log(R* Rᵀ)] (position in m, orientation as a
//! rotation vector scaled by the length `orientation_scale_m`, so that one metre and one radian are
//! weighed sensibly); each step is Δq = Jᵀ(JJᵀ + λ²I)⁻¹e with J the chain's geometric Jacobian
//! (same row scaling), limited to `max_step_rad` per joint and clamped to the joint limits. From
//! the given start configuration and then from random restarts inside the limits (seeded), it
//! stops at the first configuration within both tolerances; otherwise it fails and reports the
//! best errors it reached, so an unreachable pose fails honestly.

use super::model::{Chain, JointKind, RobotModel};
use crate::math::{rotation_log, Pose};
use crate::params::{count_in_range, in_range_open_low, ParamError};
use nalgebra::{Matrix6, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// IK parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IkParams {
    /// Iterations per attempt.
    pub max_iterations: usize,
    /// Random restarts after the first attempt.
    pub restarts: usize,
    /// Damping λ of the least squares (unitless: λ² is added to JJᵀ).
    pub damping: f64,
    /// Position tolerance (m).
    pub position_tolerance_m: f64,
    /// Orientation tolerance (degrees).
    pub rotation_tolerance_deg: f64,
    /// Largest joint change per step (rad or m).
    pub max_step_rad: f64,
    /// Length that weighs orientation errors against position errors (m per rad).
    pub orientation_scale_m: f64,
}

impl Default for IkParams {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            restarts: 30,
            damping: 0.02,
            position_tolerance_m: 1e-3,
            rotation_tolerance_deg: 1.0,
            max_step_rad: 0.2,
            orientation_scale_m: 0.1,
        }
    }
}

impl IkParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        count_in_range("ik.max_iterations", self.max_iterations, 1, 100_000)?;
        count_in_range("ik.restarts", self.restarts, 0, 100_000)?;
        in_range_open_low("ik.damping", self.damping, 0.0, 10.0)?;
        in_range_open_low("ik.position_tolerance_m", self.position_tolerance_m, 0.0, 1.0)?;
        in_range_open_low("ik.rotation_tolerance_deg", self.rotation_tolerance_deg, 0.0, 180.0)?;
        in_range_open_low("ik.max_step_rad", self.max_step_rad, 0.0, 10.0)?;
        in_range_open_low("ik.orientation_scale_m", self.orientation_scale_m, 0.0, 10.0)?;
        Ok(())
    }
}

/// The outcome of an IK request.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IkResult {
    pub success: bool,
    /// Full configuration (one value per robot joint) of the best attempt.
    pub q: Vec<f64>,
    pub position_error_m: f64,
    pub rotation_error_deg: f64,
    /// Attempts made (1 + restarts used).
    pub attempts: usize,
    /// Why it failed.
    pub reason: Option<String>,
}

fn errors(target: &Pose, cur: &Pose, scale: f64) -> (Vector6<f64>, f64, f64) {
    let dp = target.translation.vector - cur.translation.vector;
    let dr = rotation_log(&cur.rotation, &target.rotation);
    (Vector6::new(dp.x, dp.y, dp.z, scale * dr.x, scale * dr.y, scale * dr.z), dp.norm(), dr.norm())
}

/// Solves for a configuration placing `tool` (a frame fixed to the chain's tip) at `target`.
/// Joints not on the chain keep their values from `q_start`.
#[allow(clippy::too_many_arguments)]
pub fn solve_ik(
    robot: &RobotModel,
    chain: &Chain,
    base: &Pose,
    tool: &Pose,
    target: &Pose,
    q_start: &[f64],
    params: &IkParams,
    seed: u64,
) -> Result<IkResult, ParamError> {
    params.validate()?;
    if q_start.len() != robot.joints.len() {
        return Err(ParamError::new("q_start", q_start.len(), format!("one value per joint ({})", robot.joints.len())));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let lam2 = params.damping * params.damping;
    let tol_rot = params.rotation_tolerance_deg.to_radians();
    let mut best: Option<IkResult> = None;
    for attempt in 0..=params.restarts {
        let mut q = q_start.to_vec();
        if attempt > 0 {
            for &d in &chain.dofs {
                let j = &robot.joints[d];
                let (lo, hi) = if j.kind == JointKind::Continuous {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                } else {
                    (j.lower, j.upper)
                };
                q[d] = if hi > lo { rng.random_range(lo..=hi) } else { lo };
            }
        }
        robot.apply_mimic(&mut q);
        let (mut ep, mut er) = (f64::INFINITY, f64::INFINITY);
        // An attempt that has not reduced its error by 1 % in the last 25 iterations has stalled
        // (a joint limit or a local minimum): the next restart is a better use of the time.
        let (mut best_err, mut best_it) = (f64::INFINITY, 0);
        for it in 0..=params.max_iterations {
            let (mut jac, cur) = chain.jacobian(robot, base, &q, tool);
            let (e, p_err, r_err) = errors(target, &cur, params.orientation_scale_m);
            (ep, er) = (p_err, r_err);
            let err = ep + params.orientation_scale_m * er;
            if err < 0.99 * best_err {
                (best_err, best_it) = (err, it);
            } else if it - best_it >= 25 && !(ep <= params.position_tolerance_m && er <= tol_rot) {
                break;
            }
            if ep <= params.position_tolerance_m && er <= tol_rot {
                return Ok(IkResult {
                    success: true,
                    q,
                    position_error_m: ep,
                    rotation_error_deg: er.to_degrees(),
                    attempts: attempt + 1,
                    reason: None,
                });
            }
            if it == params.max_iterations {
                break;
            }
            for r in 3..6 {
                for c in 0..jac.ncols() {
                    jac[(r, c)] *= params.orientation_scale_m;
                }
            }
            let jjt: Matrix6<f64> = &jac * jac.transpose() + Matrix6::identity() * lam2;
            let Some(chol) = jjt.cholesky() else { break };
            let dq = jac.transpose() * chol.solve(&e);
            let biggest = dq.amax();
            let scale = if biggest > params.max_step_rad { params.max_step_rad / biggest } else { 1.0 };
            for (c, &d) in chain.dofs.iter().enumerate() {
                let j = &robot.joints[d];
                q[d] = (q[d] + dq[c] * scale).clamp(j.lower, j.upper);
            }
            robot.apply_mimic(&mut q);
        }
        let score = ep + params.orientation_scale_m * er;
        if best
            .as_ref()
            .is_none_or(|b| score < b.position_error_m + params.orientation_scale_m * b.rotation_error_deg.to_radians())
        {
            best = Some(IkResult {
                success: false,
                q,
                position_error_m: ep,
                rotation_error_deg: er.to_degrees(),
                attempts: attempt + 1,
                reason: None,
            });
        }
    }
    let mut b = best.expect("at least one attempt");
    b.attempts = params.restarts + 1;
    b.reason = Some(format!(
        "no configuration within {:.1} mm and {:.1}° after {} attempts (best: {:.1} mm, {:.1}°): the pose is out of reach or at the joint limits",
        params.position_tolerance_m * 1e3,
        params.rotation_tolerance_deg,
        b.attempts,
        b.position_error_m * 1e3,
        b.rotation_error_deg
    ));
    Ok(b)
}
