//! Self-collision of the moving robot: the smallest distance between its own bodies.
//!
//! How it works. The robot's bodies come in groups, one per link (the mounted hand is one more
//! group riding on the chain's tip; links the chain does not move, such as the hips, are groups
//! too). A pair of groups is checked when
//! 1. their links are not adjacent in the tree, counting links without bodies as absent (shapes
//!    overlap at joints by design; the forearm and the hand meet at the wrist whose links carry
//!    no shape),
//! 2. some chain dof lies between them (else their relative pose never changes), and
//! 3. they are farther apart than [`TOUCH_M`] at the start configuration — pairs that touch there
//!    are taken to touch by design, as a collision-matrix generator (e.g. MoveIt's setup
//!    assistant's "default" rule) would disable them.
//!
//! The distance of a pair is the exact parry distance between its nearest bodies (bounding
//! spheres first, see [`crate::robot::collision`]); 0 means the robot collides with itself. Since any
//! robot point moves at most B along a joint segment ([`super::CostField::motion_bound`]), two of
//! its points approach each other by at most 2B: the planner certifies a segment against
//! self-collision with half the self-distance (see [`super::cost`]).

use crate::robot::collision::{placed_distance, Placed};
use crate::robot::model::{JointKind, RobotModel};
use std::ops::Range;

/// Pairs closer than this at the start configuration are not checked (m).
pub const TOUCH_M: f64 = 1e-3;

/// The pairs of body groups to check, as ranges of a flat list of placed bodies.
#[derive(Debug, Clone)]
pub struct SelfCollision {
    pairs: Vec<(Range<usize>, Range<usize>)>,
}

impl SelfCollision {
    /// `groups[g]` is the robot link group `g` rides on (its frame and place in the tree) and
    /// the range of its bodies in `placed_start`, the bodies placed at the start configuration;
    /// `dofs` are the joints that move (the chain's).
    pub fn new(robot: &RobotModel, groups: &[(usize, Range<usize>)], placed_start: &[Placed], dofs: &[usize]) -> Self {
        let links: Vec<usize> = groups.iter().map(|g| g.0).collect();
        let parent = |l: usize| robot.parent_joint(l).map(|j| (j, &robot.joints[j]));
        // Moving joints above each link.
        let moving_above = |mut l: usize| {
            let mut out = Vec::new();
            while let Some((j, joint)) = parent(l) {
                if dofs.contains(&j) && joint.kind != JointKind::Fixed {
                    out.push(j);
                }
                l = joint.parent;
            }
            out
        };
        let above: Vec<Vec<usize>> = links.iter().map(|&l| moving_above(l)).collect();
        // The nearest proper ancestor of a link that carries bodies (a group's link).
        let bodied_parent = |l: usize| {
            let mut p = parent(l).map(|(_, j)| j.parent);
            while let Some(x) = p.filter(|x| !links.contains(x)) {
                p = parent(x).map(|(_, j)| j.parent);
            }
            p
        };
        let joined = |a: usize, b: usize| bodied_parent(a) == Some(b) || bodied_parent(b) == Some(a);
        let mut pairs = Vec::new();
        for (a, (la, ra)) in groups.iter().enumerate() {
            for (b, (lb, rb)) in groups.iter().enumerate().skip(a + 1) {
                // Dofs in one ancestry but not the other move the pair relative to each other.
                let relative =
                    above[a].iter().any(|j| !above[b].contains(j)) || above[b].iter().any(|j| !above[a].contains(j));
                if la == lb || joined(*la, *lb) || !relative {
                    continue;
                }
                if placed_distance(&placed_start[ra.clone()], &placed_start[rb.clone()]) <= TOUCH_M {
                    continue;
                }
                pairs.push((ra.clone(), rb.clone()));
            }
        }
        Self { pairs }
    }

    /// Number of checked pairs of groups.
    pub fn pairs(&self) -> usize {
        self.pairs.len()
    }

    /// Smallest distance between the checked pairs of groups (∞ without pairs), `placed` laid
    /// out as at construction: body pairs whose bounding spheres are farther apart than the best
    /// so far are skipped.
    pub fn distance(&self, placed: &[Placed]) -> f64 {
        let mut best = f64::INFINITY;
        for (ra, rb) in &self.pairs {
            for x in &placed[ra.clone()] {
                for y in &placed[rb.clone()] {
                    if x.gap(y) < best {
                        best = best.min(x.distance(y));
                    }
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Pose;
    use crate::robot::collision::Body;
    use std::path::Path;

    /// A fixed base block, a first link swinging about z at the base, and a second link hinged
    /// at its end: bent back (q₂ = π), the second link swings into the base.
    const ARM: &str = r#"<robot name="arm">
      <link name="base"><collision><origin xyz="0 0 0"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
      <link name="l1"><collision><origin xyz="0.2 0 0.1"/><geometry><box size="0.2 0.04 0.04"/></geometry></collision></link>
      <link name="l2"><collision><origin xyz="0.15 0 0"/><geometry><box size="0.2 0.04 0.04"/></geometry></collision></link>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
      <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.35 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
    </robot>"#;

    /// One group per link: the link and the range of its bodies.
    type Groups = Vec<(usize, Range<usize>)>;

    /// The robot of `urdf`, its groups, and its bodies placed at a configuration.
    fn arm(urdf: &str) -> (RobotModel, Groups, impl Fn(&[f64]) -> Vec<Placed>) {
        let robot = RobotModel::from_str(urdf, Path::new("arm.urdf"), &[]).unwrap();
        let bodies: Vec<Vec<Body>> = robot.collision_bodies().unwrap().to_vec();
        let mut groups = Vec::new();
        for (l, b) in bodies.iter().enumerate() {
            let start = groups.last().map_or(0, |g: &(usize, Range<usize>)| g.1.end);
            groups.push((l, start..start + b.len()));
        }
        let r = robot.clone();
        let place = move |q: &[f64]| {
            let poses = r.forward(&Pose::identity(), q);
            bodies
                .iter()
                .enumerate()
                .flat_map(|(l, bs)| bs.iter().map(|b| Placed::new(b, &poses[l])).collect::<Vec<_>>())
                .collect()
        };
        (robot, groups, place)
    }

    #[test]
    fn a_folded_arm_meets_its_base_at_the_distance_the_geometry_gives() {
        let (robot, groups, place) = arm(ARM);
        let dofs: Vec<usize> = (0..robot.joints.len()).collect();
        let check = SelfCollision::new(&robot, &groups, &place(&[0.0, 0.0]), &dofs);
        // base–l1 and l1–l2 are joined by a joint: only base–l2 is checked.
        assert_eq!(check.pairs(), 1);
        // Stretched: l2 spans x ∈ [0.40, 0.60], the base ends at x = 0.05, and l2 sits at
        // z ∈ [0.08, 0.12] above the base's top at 0.05: distance √(0.35² + 0.03²).
        let d = check.distance(&place(&[0.0, 0.0]));
        assert!((d - (0.35f64.powi(2) + 0.03f64.powi(2)).sqrt()).abs() < 1e-9, "{d}");
        // Folded back by q₂: l2 points back along −x from x = 0.35 and spans x ∈ [0.10, 0.30].
        let d = check.distance(&place(&[0.0, std::f64::consts::PI]));
        assert!((d - (0.05f64.powi(2) + 0.03f64.powi(2)).sqrt()).abs() < 1e-9, "{d}");
        // A longer, taller base: folded back, l2 lies inside it.
        let tall = ARM.replace(r#"<box size="0.1 0.1 0.1"/>"#, r#"<box size="0.5 0.1 0.3"/>"#);
        let (robot, groups, place) = arm(&tall);
        // At the start (stretched) l2 spans x ∈ [0.40, 0.60]: clear of the base (x ≤ 0.25) by
        // 0.15 m; folded back it lies inside the base.
        let check = SelfCollision::new(&robot, &groups, &place(&[0.0, 0.0]), &dofs);
        assert_eq!(check.pairs(), 1);
        assert!((check.distance(&place(&[0.0, 0.0])) - 0.15).abs() < 1e-9);
        assert_eq!(check.distance(&place(&[0.0, std::f64::consts::PI])), 0.0);
        // A pair touching at the start is not checked.
        let check = SelfCollision::new(&robot, &groups, &place(&[0.0, std::f64::consts::PI]), &dofs);
        assert_eq!(check.pairs(), 0);
    }
}
