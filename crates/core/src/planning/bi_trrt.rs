//! Bidirectional T-RRT (Jaillet, Cortés & Siméon 2010; bidirectional as in Devaurs, Siméon &
//! Cortés 2013) on the cost of Eq. 10, and plain RRT-Connect (Kuffner & LaValle 2000) on the same
//! collision checker as the cost-blind baseline (paper §4.2).
//!
//! How it works: one tree grows from the start configuration and one from the goal, taking turns.
//! An *extension* draws a configuration uniformly within the joint limits, finds the nearest node
//! of the growing tree and steps from it towards the draw by at most `step_rad` (Euclidean, in
//! joint space). The new node must be collision-free and so must the segment to it. T-RRT adds two
//! filters:
//!
//! * the **transition test**: a move downhill in cost is always taken; uphill, with slope
//!   s = (c_new − c_near)/‖q_new − q_near‖, it is taken with probability exp(−s / (K·T)), where K
//!   is the mean cost of the start and goal (so the test does not depend on the cost's unit) and T
//!   the tree's temperature. The improved temperature tuning leaves one parameter, `n_fail_max`:
//!   T starts at 10⁻⁶; each accepted uphill move cools it by 2^((c_new − c_near)/(0.1·range)),
//!   range being the spread of costs met so far; after `n_fail_max` rejected moves in a row it
//!   doubles;
//! * **minimal expansion control**: a step shorter than `step_rad` (a refinement of the explored
//!   region rather than an expansion) is refused while refinements exceed `refinement_ratio` of the
//!   tree's nodes.
//!
//! After each successful extension, the other tree is *connected*: it is extended greedily towards
//! the new node, step after step (each step through the same tests), until it reaches it (the trees
//! meet: success) or is trapped. RRT-Connect is the same loop without the two filters.
//!
//! Collision checking of a segment is certified, not sampled: with clearances c_a and c_b at its
//! ends and B a bound on how far any robot point moves along it ([`CostField::motion_bound`]),
//! every configuration between is collision-free when B < c_a + c_b; otherwise the segment is
//! split in half and each half checked, down to `certify_resolution_rad`, below which a segment
//! that cannot be certified counts as colliding. So a reported path is collision-free at every
//! joint step, not only at the checked ones.

use super::cost::CostField;
use crate::control::Control;
use crate::params::{count_in_range, in_range_open_low, ParamError};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Tree-search parameters (part of `[planning]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SearchParams {
    /// T-RRT's nFail_max: rejected uphill moves in a row before the temperature doubles.
    pub n_fail_max: usize,
    /// Extension step (rad, Euclidean norm over the chain's joints).
    pub step_rad: f64,
    /// Most refinement nodes as a share of a tree's nodes (minimal expansion control).
    pub refinement_ratio: f64,
    /// Most extension attempts (both trees together).
    pub max_iterations: usize,
    /// Wall-clock limit of one search (s).
    pub time_limit_s: f64,
    /// Shortest segment the certified collision check splits down to (rad, largest joint change).
    pub certify_resolution_rad: f64,
}

impl Default for SearchParams {
    fn default() -> Self {
        Self {
            n_fail_max: 150,
            step_rad: 0.2,
            refinement_ratio: 0.1,
            max_iterations: 20_000,
            time_limit_s: 20.0,
            certify_resolution_rad: 1e-3,
        }
    }
}

impl SearchParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        count_in_range("planning.search.n_fail_max", self.n_fail_max, 1, 1_000_000)?;
        in_range_open_low("planning.search.step_rad", self.step_rad, 0.0, 10.0)?;
        in_range_open_low("planning.search.refinement_ratio", self.refinement_ratio, 0.0, 1.0)?;
        count_in_range("planning.search.max_iterations", self.max_iterations, 1, 100_000_000)?;
        in_range_open_low("planning.search.time_limit_s", self.time_limit_s, 0.0, 1e6)?;
        in_range_open_low("planning.search.certify_resolution_rad", self.certify_resolution_rad, 0.0, 1.0)?;
        Ok(())
    }
}

/// Which planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    /// Bidirectional T-RRT on the cost.
    BiTrrt,
    /// RRT-Connect, cost-blind.
    RrtConnect,
}

/// What one search returns.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchResult {
    pub success: bool,
    pub reason: Option<String>,
    /// Chain configurations from start to goal (tree nodes), empty on failure.
    pub path: Vec<Vec<f64>>,
    /// Nodes of the start and goal trees.
    pub tree_sizes: [usize; 2],
    pub iterations: usize,
    /// Final temperatures of the two trees (T-RRT).
    pub temperatures: [f64; 2],
}

/// Outcome of one extension step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Extend {
    Advanced(usize),
    Reached(usize),
    Trapped,
}

struct Tree {
    nodes: Vec<Vec<f64>>,
    parent: Vec<usize>,
    cost: Vec<f64>,
    clearance: Vec<f64>,
    temperature: f64,
    n_fail: usize,
    refinements: usize,
}

impl Tree {
    fn new(root: Vec<f64>, cost: f64, clearance: f64) -> Self {
        Self {
            nodes: vec![root],
            parent: vec![usize::MAX],
            cost: vec![cost],
            clearance: vec![clearance],
            temperature: 1e-6,
            n_fail: 0,
            refinements: 0,
        }
    }

    fn nearest(&self, q: &[f64]) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, n) in self.nodes.iter().enumerate() {
            let d = sq_dist(n, q);
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    /// Nodes from the root to `i`.
    fn branch(&self, mut i: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.nodes[i].clone()];
        while self.parent[i] != usize::MAX {
            i = self.parent[i];
            out.push(self.nodes[i].clone());
        }
        out.reverse();
        out
    }
}

fn sq_dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// The search over a cost field, in the space of the chain's actuated joints.
pub struct Search<'a> {
    field: &'a CostField,
    params: &'a SearchParams,
    algorithm: Algorithm,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// K of the transition test, and the spread of costs met so far.
    k: f64,
    cost_min: f64,
    cost_max: f64,
    /// Progress and cancellation (checked every iteration).
    control: Control,
}

impl<'a> Search<'a> {
    /// Reports progress to and stops on `ctl` (every iteration).
    pub fn with_control(mut self, ctl: &Control) -> Self {
        self.control = ctl.clone();
        self
    }

    pub fn new(field: &'a CostField, params: &'a SearchParams, algorithm: Algorithm) -> Self {
        let s = field.setup();
        let (lower, upper) = s
            .chain
            .dofs
            .iter()
            .map(|&d| {
                let j = &s.robot.joints[d];
                (j.lower.max(-std::f64::consts::PI), j.upper.min(std::f64::consts::PI))
            })
            .unzip();
        Self {
            field,
            params,
            algorithm,
            lower,
            upper,
            k: 1.0,
            cost_min: f64::INFINITY,
            cost_max: f64::NEG_INFINITY,
            control: Control::default(),
        }
    }

    /// The full joint vector for chain values `x` (mimic joints follow).
    pub fn full(&self, x: &[f64]) -> Vec<f64> {
        let s = self.field.setup();
        s.chain.configuration(&s.robot, &s.start, x)
    }

    /// Cost and clearance at chain values `x`; `None` in collision.
    pub fn evaluate(&self, x: &[f64]) -> Option<(f64, f64)> {
        let d = self.field.distances(&self.full(x));
        self.field.cost_of(&d).map(|c| (c, d.clearance()))
    }

    /// Whether every configuration on the straight segment a → b is collision-free, given the
    /// clearances at the ends (see the module docs).
    pub fn segment_free(&self, a: &[f64], ca: f64, b: &[f64], cb: f64) -> bool {
        self.segment_free_with(a, ca, b, cb, &|x: &[f64], enough| self.field.clearance(&self.full(x), enough))
    }

    /// [`Self::segment_free`] for another clearance function (e.g. the obstacles only);
    /// `clear(x, enough)` may return any lower bound of at least `enough` in place of the exact
    /// clearance at `x`.
    pub fn segment_free_with(
        &self,
        a: &[f64],
        ca: f64,
        b: &[f64],
        cb: f64,
        clear: &dyn Fn(&[f64], f64) -> f64,
    ) -> bool {
        if ca <= 0.0 || cb <= 0.0 {
            return false;
        }
        if self.field.motion_bound(a, b) < ca + cb {
            return true;
        }
        let span = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        if span < self.params.certify_resolution_rad {
            return false;
        }
        let m: Vec<f64> = a.iter().zip(b).map(|(x, y)| 0.5 * (x + y)).collect();
        // A clearance at the midpoint above both halves' needs certifies them at once; only a
        // smaller one must be known exactly to split further.
        let need = (self.field.motion_bound(a, &m) - ca).max(self.field.motion_bound(&m, b) - cb);
        let cm = clear(&m, need * (1.0 + 1e-9) + 1e-12);
        self.segment_free_with(a, ca, &m, cm, clear) && self.segment_free_with(&m, cm, b, cb, clear)
    }

    fn note_cost(&mut self, c: f64) {
        self.cost_min = self.cost_min.min(c);
        self.cost_max = self.cost_max.max(c);
    }

    /// T-RRT's transition test with the improved temperature tuning.
    fn transition(&mut self, tree: &mut Tree, c_near: f64, c_new: f64, dist: f64, rng: &mut ChaCha8Rng) -> bool {
        if self.algorithm == Algorithm::RrtConnect || c_new <= c_near {
            return true;
        }
        let slope = (c_new - c_near) / dist.max(1e-12);
        let p = (-slope / (self.k * tree.temperature)).exp();
        if rng.random::<f64>() < p {
            let range = (self.cost_max - self.cost_min).max(1e-12);
            tree.temperature /= 2f64.powf((c_new - c_near) / (0.1 * range));
            tree.temperature = tree.temperature.max(1e-300);
            tree.n_fail = 0;
            true
        } else {
            if tree.n_fail > self.params.n_fail_max {
                tree.temperature *= 2.0;
                tree.n_fail = 0;
            } else {
                tree.n_fail += 1;
            }
            false
        }
    }

    /// One step of `tree` towards `target`.
    fn extend(&mut self, tree: &mut Tree, target: &[f64], expansion_control: bool, rng: &mut ChaCha8Rng) -> Extend {
        let near = tree.nearest(target);
        let dist = sq_dist(&tree.nodes[near], target).sqrt();
        if dist < 1e-12 {
            return Extend::Reached(near);
        }
        let reach = dist <= self.params.step_rad;
        let new: Vec<f64> = if reach {
            target.to_vec()
        } else {
            let f = self.params.step_rad / dist;
            tree.nodes[near].iter().zip(target).map(|(a, b)| a + f * (b - a)).collect()
        };
        let refinement = reach;
        if self.algorithm == Algorithm::BiTrrt
            && expansion_control
            && refinement
            && tree.refinements as f64 > self.params.refinement_ratio * tree.nodes.len() as f64
        {
            return Extend::Trapped;
        }
        let Some((c_new, cl_new)) = self.evaluate(&new) else {
            return Extend::Trapped;
        };
        self.note_cost(c_new);
        let step = dist.min(self.params.step_rad);
        if !self.transition(tree, tree.cost[near], c_new, step, rng) {
            return Extend::Trapped;
        }
        if !self.segment_free(&tree.nodes[near], tree.clearance[near], &new, cl_new) {
            return Extend::Trapped;
        }
        tree.nodes.push(new);
        tree.parent.push(near);
        tree.cost.push(c_new);
        tree.clearance.push(cl_new);
        if refinement && expansion_control {
            tree.refinements += 1;
        }
        let i = tree.nodes.len() - 1;
        if reach {
            Extend::Reached(i)
        } else {
            Extend::Advanced(i)
        }
    }

    /// Plans from `start` to `goal` (chain values).
    pub fn run(&mut self, start: &[f64], goal: &[f64], rng: &mut ChaCha8Rng) -> SearchResult {
        let t0 = Instant::now();
        let fail = |reason: String, sizes: [usize; 2], it: usize, temps: [f64; 2]| SearchResult {
            success: false,
            reason: Some(reason),
            path: vec![],
            tree_sizes: sizes,
            iterations: it,
            temperatures: temps,
        };
        let Some((cs, ls)) = self.evaluate(start) else {
            return fail("the start configuration is in collision".into(), [0, 0], 0, [0.0; 2]);
        };
        let Some((cg, lg)) = self.evaluate(goal) else {
            return fail("the goal configuration is in collision".into(), [0, 0], 0, [0.0; 2]);
        };
        self.k = 0.5 * (cs + cg);
        self.note_cost(cs);
        self.note_cost(cg);
        let mut trees = [Tree::new(start.to_vec(), cs, ls), Tree::new(goal.to_vec(), cg, lg)];
        if self.segment_free(start, ls, goal, lg) {
            return SearchResult {
                success: true,
                reason: None,
                path: vec![start.to_vec(), goal.to_vec()],
                tree_sizes: [1, 1],
                iterations: 0,
                temperatures: [trees[0].temperature, trees[1].temperature],
            };
        }
        let mut a = 0;
        for it in 0..self.params.max_iterations {
            if self.control.cancelled() {
                let sizes = [trees[0].nodes.len(), trees[1].nodes.len()];
                return fail("cancelled".into(), sizes, it, [trees[0].temperature, trees[1].temperature]);
            }
            if it % 256 == 0 {
                let f = it as f64 / self.params.max_iterations as f64;
                self.control.progress(f, &format!("{:?} iteration {it}", self.algorithm));
            }
            if t0.elapsed().as_secs_f64() > self.params.time_limit_s {
                let sizes = [trees[0].nodes.len(), trees[1].nodes.len()];
                let temps = [trees[0].temperature, trees[1].temperature];
                return fail(format!("time limit of {} s reached", self.params.time_limit_s), sizes, it, temps);
            }
            let draw: Vec<f64> = self
                .lower
                .iter()
                .zip(&self.upper)
                .map(|(&lo, &hi)| if hi > lo { rng.random_range(lo..hi) } else { lo })
                .collect();
            let (ta, tb) = {
                let (x, y) = trees.split_at_mut(1);
                if a == 0 {
                    (&mut x[0], &mut y[0])
                } else {
                    (&mut y[0], &mut x[0])
                }
            };
            let new = match self.extend(ta, &draw, true, rng) {
                Extend::Advanced(i) | Extend::Reached(i) => i,
                Extend::Trapped => {
                    a = 1 - a;
                    continue;
                }
            };
            // Connect the other tree towards the new node.
            let target = ta.nodes[new].clone();
            loop {
                match self.extend(tb, &target, false, rng) {
                    Extend::Advanced(_) => continue,
                    Extend::Reached(j) => {
                        let mut from_a = ta.branch(new);
                        let mut from_b = tb.branch(j);
                        from_b.reverse();
                        from_a.extend(from_b.into_iter().skip(1));
                        if a == 1 {
                            from_a.reverse();
                        }
                        return SearchResult {
                            success: true,
                            reason: None,
                            path: from_a,
                            tree_sizes: [trees[0].nodes.len(), trees[1].nodes.len()],
                            iterations: it + 1,
                            temperatures: [trees[0].temperature, trees[1].temperature],
                        };
                    }
                    Extend::Trapped => break,
                }
            }
            a = 1 - a;
        }
        let sizes = [trees[0].nodes.len(), trees[1].nodes.len()];
        let temps = [trees[0].temperature, trees[1].temperature];
        fail(
            format!("no connection after {} iterations", self.params.max_iterations),
            sizes,
            self.params.max_iterations,
            temps,
        )
    }
}
