//! Analysis of the particle set (paper §3.3): clusters, symmetry-consistent merge, weighted mean
//! pose, principal axes of positions and orientations, and the "confident enough to grasp?"
//! verdict.
//!
//! How it works:
//! 1. *Clusters* are the connected components of a neighbourhood graph on SE(3): two particles are
//!    linked when their positions are within `cluster_radius_m` and their orientations within
//!    `cluster_radius_deg` (union–find over all pairs), orientations compared modulo a continuous
//!    symmetry (a cylinder's twist about its axis cannot separate clusters).
//! 2. *Symmetry merge*: clusters are visited heaviest first; one whose weighted mean pose lies
//!    within `merge_radius_m` / `merge_radius_deg` of a heavier cluster's mean **modulo the object's
//!    symmetries** is merged into it — the paper keeps "only the most populated" of clusters that are
//!    consistent with the symmetries. We keep the most populated as the representative and map the
//!    others' orientations onto it by the symmetry element that relates them, so that their weight
//!    still counts in the statistics below.
//! 3. The *main group* is the heaviest merged group. Its weighted mean position and its weighted
//!    quaternion mean (Markley's eigenvector method) give the mean pose.
//! 4. *PCA*: of the positions (metres) and of the orientations in the tangent space at the mean
//!    (rotation vectors log(qᵢ q̄⁻¹), world frame, radians). An orientation axis within
//!    `symmetry_axis_tolerance_deg` of a continuous symmetry axis of the object (the cylinder's
//!    axis; every axis for a sphere) is flagged: that spread is intrinsic to the shape, not
//!    uncertainty, and is left out of the verdict.
//! 5. *Verdict*: grasp when the largest position standard deviation is ≤ 1 cm, the largest
//!    remaining orientation standard deviation ≤ 20° and the second ≤ 5° (the paper's empirical
//!    thresholds for the iCub), and no other, non-symmetric cluster carries more than
//!    `ambiguity_weight` of the weight; otherwise observe again, with the reasons.

use crate::estimation::Particle;
use crate::geometry::Symmetry;
use crate::math::{rotation_angle, rotation_log, weighted_mean, weighted_pca, weighted_quaternion_mean, Pca, Pose};
use crate::params::{in_range, in_range_open_low, ParamError};
use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Analysis parameters (`[analysis]` in a scene).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AnalysisParams {
    /// Neighbourhood-graph link distance on positions (m).
    pub cluster_radius_m: f64,
    /// Neighbourhood-graph link distance on orientations (degrees).
    pub cluster_radius_deg: f64,
    /// Clusters whose means are this close (m) modulo a symmetry are merged…
    pub merge_radius_m: f64,
    /// …and this close in orientation modulo a symmetry (degrees).
    pub merge_radius_deg: f64,
    /// Verdict: largest position standard deviation allowed (m). Paper: 1 cm.
    pub max_position_std_m: f64,
    /// Verdict: largest orientation standard deviation allowed on the first axis (degrees). Paper: 20°.
    pub max_rotation_std_1_deg: f64,
    /// Verdict: on the second axis (degrees). Paper: 5°.
    pub max_rotation_std_2_deg: f64,
    /// Orientation axes within this angle of a continuous symmetry axis are flagged (degrees).
    pub symmetry_axis_tolerance_deg: f64,
    /// A second, non-symmetric cluster heavier than this share makes the estimate ambiguous.
    pub ambiguity_weight: f64,
}

impl Default for AnalysisParams {
    fn default() -> Self {
        Self {
            cluster_radius_m: 0.01,
            cluster_radius_deg: 10.0,
            merge_radius_m: 0.02,
            merge_radius_deg: 20.0,
            max_position_std_m: 0.01,
            max_rotation_std_1_deg: 20.0,
            max_rotation_std_2_deg: 5.0,
            symmetry_axis_tolerance_deg: 20.0,
            ambiguity_weight: 0.1,
        }
    }
}

impl AnalysisParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        in_range_open_low("analysis.cluster_radius_m", self.cluster_radius_m, 0.0, 1.0)?;
        in_range_open_low("analysis.cluster_radius_deg", self.cluster_radius_deg, 0.0, 180.0)?;
        in_range_open_low("analysis.merge_radius_m", self.merge_radius_m, 0.0, 1.0)?;
        in_range_open_low("analysis.merge_radius_deg", self.merge_radius_deg, 0.0, 180.0)?;
        in_range_open_low("analysis.max_position_std_m", self.max_position_std_m, 0.0, 1.0)?;
        in_range_open_low("analysis.max_rotation_std_1_deg", self.max_rotation_std_1_deg, 0.0, 180.0)?;
        in_range_open_low("analysis.max_rotation_std_2_deg", self.max_rotation_std_2_deg, 0.0, 180.0)?;
        in_range("analysis.symmetry_axis_tolerance_deg", self.symmetry_axis_tolerance_deg, 0.0, 90.0)?;
        in_range("analysis.ambiguity_weight", self.ambiguity_weight, 0.0, 1.0)?;
        Ok(())
    }
}

/// One cluster of the neighbourhood graph.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cluster {
    /// Indices of its particles.
    #[serde(skip)]
    pub members: Vec<usize>,
    /// Number of particles.
    pub size: usize,
    /// Total weight.
    pub weight: f64,
    /// Weighted mean pose.
    #[serde(serialize_with = "crate::report::serialize_pose")]
    pub mean: Pose,
    /// Index (in `clusters`) of the representative it was merged into (itself if representative).
    pub merged_into: usize,
}

/// Principal axes of the main group.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PrincipalAxes {
    /// Position PCA (axes world frame, standard deviations in m), largest first.
    pub position: Pca,
    /// Orientation PCA in the tangent space at the mean (axes world frame, std in radians).
    pub orientation: Pca,
    /// Orientation standard deviations in degrees.
    pub orientation_std_deg: [f64; 3],
    /// Whether each orientation axis coincides with a continuous symmetry axis.
    pub orientation_is_symmetry_axis: [bool; 3],
}

/// The decision of §3.3.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// `true`: confident enough to grasp; `false`: observe again.
    pub confident: bool,
    /// `"grasp"` or `"observe_again"`.
    pub decision: &'static str,
    /// Largest position standard deviation (m).
    pub position_std_m: f64,
    /// Largest orientation standard deviation not along a symmetry axis (degrees).
    pub rotation_std_1_deg: f64,
    /// Second largest (degrees).
    pub rotation_std_2_deg: f64,
    /// Weight share of the heaviest group not related to the main one by a symmetry.
    pub ambiguous_weight: f64,
    /// Why it is not confident (empty when confident).
    pub reasons: Vec<String>,
}

/// Result of the analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    pub clusters: Vec<Cluster>,
    /// Index of the representative cluster of the main group.
    pub main_cluster: usize,
    /// Particles of the main group with their orientations mapped onto the representative.
    pub main_particles: Vec<(usize, Pose)>,
    /// Weighted mean pose of the main group.
    pub mean: Pose,
    pub principal_axes: PrincipalAxes,
    pub verdict: Verdict,
    pub wall_ms: f64,
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Connected components of the neighbourhood graph, as lists of particle indices, in order of
/// their smallest index. Orientations are compared modulo the *continuous* part of the symmetry
/// only (for a cylinder, the direction of its axis; nothing for a sphere): turns about a
/// continuous axis leave the object where it was, so they cannot separate clusters, while
/// discrete symmetries are handled by the merge step.
pub fn neighbourhood_clusters(poses: &[Pose], symmetry: &Symmetry, radius_m: f64, radius_rad: f64) -> Vec<Vec<usize>> {
    let n = poses.len();
    let mut parent: Vec<usize> = (0..n).collect();
    let r2 = radius_m * radius_m;
    let cos_half = (radius_rad.min(std::f64::consts::PI) / 2.0).cos();
    let cos_full = radius_rad.min(std::f64::consts::PI).cos();
    let axes: Option<Vec<Vector3<f64>>> =
        symmetry.continuous_axis.map(|a| poses.iter().map(|p| p.rotation * a).collect());
    let close_rot = |i: usize, j: usize| {
        if symmetry.all_rotations {
            true
        } else if let Some(ax) = &axes {
            ax[i].dot(&ax[j]) >= cos_full
        } else {
            poses[i].rotation.coords.dot(&poses[j].rotation.coords).abs() >= cos_half
        }
    };
    for i in 0..n {
        for j in i + 1..n {
            if (poses[i].translation.vector - poses[j].translation.vector).norm_squared() <= r2 && close_rot(i, j) {
                let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                if ri != rj {
                    parent[ri.max(rj)] = ri.min(rj);
                }
            }
        }
    }
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for i in 0..n {
        let r = find(&mut parent, i);
        groups.entry(r).or_default().push(i);
    }
    groups.into_values().collect()
}

fn mean_pose(particles: &[Particle], members: &[usize]) -> Pose {
    let pos: Vec<Vector3<f64>> = members.iter().map(|&i| particles[i].pose.translation.vector).collect();
    let rot: Vec<UnitQuaternion<f64>> = members.iter().map(|&i| particles[i].pose.rotation).collect();
    let w: Vec<f64> = members.iter().map(|&i| particles[i].weight.max(1e-300)).collect();
    crate::math::pose(weighted_mean(&pos, &w), weighted_quaternion_mean(&rot, &w))
}

/// Runs the whole analysis on a weighted particle set.
pub fn analyse(particles: &[Particle], symmetry: &Symmetry, params: &AnalysisParams) -> Result<Analysis, ParamError> {
    let start = std::time::Instant::now();
    params.validate()?;
    if particles.is_empty() {
        return Err(ParamError::new("particles", 0, "a non-empty particle set"));
    }
    let poses: Vec<Pose> = particles.iter().map(|p| p.pose).collect();
    let comps =
        neighbourhood_clusters(&poses, symmetry, params.cluster_radius_m, params.cluster_radius_deg.to_radians());
    let mut clusters: Vec<Cluster> = comps
        .into_iter()
        .map(|members| {
            let weight = members.iter().map(|&i| particles[i].weight).sum();
            let mean = mean_pose(particles, &members);
            Cluster { size: members.len(), members, weight, mean, merged_into: 0 }
        })
        .collect();
    clusters.sort_by(|a, b| b.weight.total_cmp(&a.weight).then(a.members[0].cmp(&b.members[0])));
    // Symmetry-consistent merge, heaviest first.
    let mut reps: Vec<usize> = Vec::new();
    for c in 0..clusters.len() {
        let m = clusters[c].mean;
        let rep = reps.iter().copied().find(|&r| {
            let rm = clusters[r].mean;
            (rm.translation.vector - m.translation.vector).norm() <= params.merge_radius_m
                && symmetry.rotation_distance(&rm.rotation, &m.rotation) <= params.merge_radius_deg.to_radians()
        });
        match rep {
            Some(r) => clusters[c].merged_into = r,
            None => {
                clusters[c].merged_into = c;
                reps.push(c);
            }
        }
    }
    let group_weight = |r: usize| clusters.iter().filter(|c| c.merged_into == r).map(|c| c.weight).sum::<f64>();
    let mut rep_weights: Vec<(usize, f64)> = reps.iter().map(|&r| (r, group_weight(r))).collect();
    rep_weights.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let main = rep_weights[0].0;
    let ambiguous_weight = rep_weights.get(1).map(|x| x.1).unwrap_or(0.0);
    let reference = clusters[main].mean.rotation;
    let main_particles: Vec<(usize, Pose)> = clusters
        .iter()
        .filter(|c| c.merged_into == main)
        .flat_map(|c| c.members.iter().copied())
        .map(|i| {
            let p = particles[i].pose;
            let q = symmetry.nearest_discrete_equivalent(&p.rotation, &reference);
            (i, crate::math::pose(p.translation.vector, q))
        })
        .collect();
    let w: Vec<f64> = main_particles.iter().map(|(i, _)| particles[*i].weight.max(1e-300)).collect();
    let pos: Vec<Vector3<f64>> = main_particles.iter().map(|(_, p)| p.translation.vector).collect();
    let rot: Vec<UnitQuaternion<f64>> = main_particles.iter().map(|(_, p)| p.rotation).collect();
    let qbar = weighted_quaternion_mean(&rot, &w);
    let mean = crate::math::pose(weighted_mean(&pos, &w), qbar);
    let position = weighted_pca(&pos, &w);
    let tangent: Vec<Vector3<f64>> = rot.iter().map(|q| rotation_log(&qbar, q)).collect();
    let orientation = weighted_pca(&tangent, &w);
    let tol = params.symmetry_axis_tolerance_deg.to_radians().cos();
    let axis_world = symmetry.continuous_axis.map(|a| qbar * a);
    let flags = orientation.axes.map(|e| symmetry.all_rotations || axis_world.is_some_and(|a| e.dot(&a).abs() >= tol));
    let orientation_std_deg = orientation.std.map(f64::to_degrees);
    let free: Vec<f64> = (0..3).filter(|&k| !flags[k]).map(|k| orientation_std_deg[k]).collect();
    let rot1 = free.first().copied().unwrap_or(0.0);
    let rot2 = free.get(1).copied().unwrap_or(0.0);
    let mut reasons = Vec::new();
    if position.std[0] > params.max_position_std_m {
        reasons.push(format!(
            "position std {:.1} mm > {:.1} mm",
            position.std[0] * 1e3,
            params.max_position_std_m * 1e3
        ));
    }
    if rot1 > params.max_rotation_std_1_deg {
        reasons.push(format!("orientation std (1st axis) {rot1:.1}° > {:.1}°", params.max_rotation_std_1_deg));
    }
    if rot2 > params.max_rotation_std_2_deg {
        reasons.push(format!("orientation std (2nd axis) {rot2:.1}° > {:.1}°", params.max_rotation_std_2_deg));
    }
    if ambiguous_weight > params.ambiguity_weight {
        reasons.push(format!(
            "a second cluster not explained by the object's symmetries carries {:.0} % of the weight",
            ambiguous_weight * 100.0
        ));
    }
    let confident = reasons.is_empty();
    let verdict = Verdict {
        confident,
        decision: if confident { "grasp" } else { "observe_again" },
        position_std_m: position.std[0],
        rotation_std_1_deg: rot1,
        rotation_std_2_deg: rot2,
        ambiguous_weight,
        reasons,
    };
    Ok(Analysis {
        clusters,
        main_cluster: main,
        main_particles,
        mean,
        principal_axes: PrincipalAxes {
            position,
            orientation,
            orientation_std_deg,
            orientation_is_symmetry_axis: flags,
        },
        verdict,
        wall_ms: start.elapsed().as_secs_f64() * 1e3,
    })
}

/// Angle (radians) between a pose estimate and the truth modulo the symmetry, and the position
/// error (m): the usual way to score an estimate against ground truth.
pub fn pose_error(estimate: &Pose, truth: &Pose, symmetry: &Symmetry) -> (f64, f64) {
    (
        (estimate.translation.vector - truth.translation.vector).norm(),
        symmetry.rotation_distance(&estimate.rotation, &truth.rotation),
    )
}

/// Plain geodesic angle helper re-exported for tests.
pub fn angle(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    rotation_angle(a, b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{pose, sample_in_neighbourhood, Delta};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn blob(centre: Pose, n: usize, seed: u64, weight: f64) -> Vec<Particle> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| Particle {
                pose: sample_in_neighbourhood(&mut rng, &centre, Delta { pos: 0.003, rot: 0.05 }),
                weight,
                potential: 0.0,
            })
            .collect()
    }

    #[test]
    fn symmetric_clusters_merge_and_distinct_ones_do_not() {
        let base = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::identity());
        let flip = base * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let mut ps = blob(base, 300, 1, 2.0);
        ps.extend(blob(flip, 200, 2, 2.0));
        let total: f64 = ps.iter().map(|p| p.weight).sum();
        ps.iter_mut().for_each(|p| p.weight /= total);
        let a = analyse(&ps, &Symmetry::cylinder_like(), &AnalysisParams::default()).unwrap();
        assert!(a.clusters.len() >= 2);
        assert_eq!(a.main_particles.len(), 500, "flipped cluster merged");
        assert!(a.verdict.ambiguous_weight < 1e-12);
        // Without symmetry (a general mesh) the two stay apart and the estimate is ambiguous.
        let b = analyse(&ps, &Symmetry::none(), &AnalysisParams::default()).unwrap();
        assert_eq!(b.main_particles.len(), 300);
        assert!(!b.verdict.confident);
        assert!((b.verdict.ambiguous_weight - 0.4).abs() < 1e-9);
    }

    #[test]
    fn tight_set_is_confident_and_wide_one_is_not() {
        let base = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::identity());
        let mut ps = blob(base, 400, 3, 1.0 / 400.0);
        let a = analyse(&ps, &Symmetry::none(), &AnalysisParams::default()).unwrap();
        assert!(a.verdict.confident, "{:?}", a.verdict);
        assert!((a.mean.translation.vector - base.translation.vector).norm() < 1e-3);
        // Stretch positions along y by ×10: std ≈ 10 × 3 mm / √5 ≈ 13 mm > 1 cm.
        for p in &mut ps {
            let v = p.pose.translation.vector - base.translation.vector;
            p.pose.translation.vector = base.translation.vector + Vector3::new(v.x, 10.0 * v.y, v.z);
        }
        let b = analyse(&ps, &Symmetry::none(), &AnalysisParams::default()).unwrap();
        assert!(!b.verdict.confident);
        assert!(b.principal_axes.position.axes[0].y.abs() > 0.99);
    }

    #[test]
    fn twist_about_cylinder_axis_is_flagged() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        use rand::Rng;
        let ps: Vec<Particle> = (0..500)
            .map(|_| {
                let twist = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rng.random_range(-1.0..1.0));
                Particle { pose: pose(Vector3::new(0.3, 0.0, 0.05), twist), weight: 1.0 / 500.0, potential: 0.0 }
            })
            .collect();
        let a = analyse(&ps, &Symmetry::cylinder_like(), &AnalysisParams::default()).unwrap();
        assert!(a.principal_axes.orientation_is_symmetry_axis[0]);
        assert!(a.principal_axes.orientation.axes[0].z.abs() > 0.99);
        assert!(a.verdict.rotation_std_1_deg < 1.0, "twist must not count: {:?}", a.verdict);
        assert!(a.verdict.confident);
    }
}
