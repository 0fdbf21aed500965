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
//! 5. *Verdict* (§3.3): grasp when the largest position standard deviation is ≤ 1 cm and the
//!    second orientation standard deviation (of those not along a symmetry axis) ≤ 5° — the
//!    paper's empirical thresholds for the iCub: "while a standard deviation greater than 20° is
//!    acceptable for the main axis, … an acceptable value for the second axis is less than 5°", so
//!    the main axis's spread is reported and only limited when `max_rotation_std_1_deg` is set —
//!    and no other, non-symmetric cluster carries more than `ambiguity_weight` of the weight;
//!    otherwise observe again, with the reasons.
//! 6. *Fit* (beyond the paper, [`apply_fit`]): a particle set is only as good as the model's
//!    explanation of the cloud. At the most likely pose the kept (trimmed) terms eᵢᵀC⁻¹eᵢ are
//!    compared with what the noise model predicts for them: a residual along the surface normal
//!    is N(0, σ²), so a term is χ²₁ and the mean of its smallest fraction f is
//!    m_f = (f − 2zφ(z))/f with z = Φ⁻¹((1 + f)/2) (0.438 for f = 0.8). The fit ratio
//!    ρ = √(mean kept term / m_f) is ≈ 1 (a little less: the pose is fitted) when the model
//!    explains the cloud; above `max_fit_ratio` (3) the verdict is `no_fit` — a cloud in other
//!    units, of another object, or scattered — with the ratio of the cloud's extent to the
//!    model's when that suggests a unit mistake.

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
    /// Verdict: largest orientation standard deviation allowed on the first (main) axis (degrees).
    /// Off by default: the paper reports the main axis's spread and finds more than 20°
    /// acceptable; set it to require a limit.
    pub max_rotation_std_1_deg: Option<f64>,
    /// Verdict: on the second axis (degrees). Paper: 5°.
    pub max_rotation_std_2_deg: f64,
    /// Orientation axes within this angle of a continuous symmetry axis are flagged (degrees).
    pub symmetry_axis_tolerance_deg: f64,
    /// A second, non-symmetric cluster heavier than this share makes the estimate ambiguous.
    pub ambiguity_weight: f64,
    /// Fit test: the largest ratio of the kept residuals at the most likely pose to those the
    /// noise model predicts (RMS, in units of the expected RMS); beyond it the verdict is `no_fit`.
    pub max_fit_ratio: f64,
    /// Competing modes: a mode the search reached that no symmetry relates to the most likely
    /// pose, whose potential exceeds the most likely pose's by less than this (ΔU = 2·Δ ln L; the
    /// default 2·ln 100 is a likelihood ratio of 1 : 100), makes the estimate ambiguous. At most
    /// 2·ln 1000 (13.8): modes farther than that are not listed.
    pub competing_mode_margin: f64,
}

impl Default for AnalysisParams {
    fn default() -> Self {
        Self {
            cluster_radius_m: 0.01,
            cluster_radius_deg: 10.0,
            merge_radius_m: 0.02,
            merge_radius_deg: 20.0,
            max_position_std_m: 0.01,
            max_rotation_std_1_deg: None,
            max_rotation_std_2_deg: 5.0,
            symmetry_axis_tolerance_deg: 20.0,
            ambiguity_weight: 0.1,
            max_fit_ratio: 3.0,
            competing_mode_margin: COMPETING_MODE_MARGIN,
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
        if let Some(v) = self.max_rotation_std_1_deg {
            in_range_open_low("analysis.max_rotation_std_1_deg", v, 0.0, 180.0)?;
        }
        in_range_open_low("analysis.max_rotation_std_2_deg", self.max_rotation_std_2_deg, 0.0, 180.0)?;
        in_range("analysis.symmetry_axis_tolerance_deg", self.symmetry_axis_tolerance_deg, 0.0, 90.0)?;
        in_range("analysis.ambiguity_weight", self.ambiguity_weight, 0.0, 1.0)?;
        if !(self.max_fit_ratio.is_finite() && self.max_fit_ratio >= 1.0 && self.max_fit_ratio <= 1e6) {
            return Err(ParamError::new(
                "analysis.max_fit_ratio",
                crate::params::number(self.max_fit_ratio),
                "a finite number in [1, 1000000]",
            )
            .with_range(1.0, 1e6));
        }
        in_range("analysis.competing_mode_margin", self.competing_mode_margin, 0.0, LISTED_MODE_RANGE)?;
        Ok(())
    }
}

/// Default [`AnalysisParams::competing_mode_margin`]: 2·ln 100.
pub const COMPETING_MODE_MARGIN: f64 = 9.210340371976184;

/// Modes whose potential exceeds the most likely pose's by more than this (2·ln 1000) are not
/// listed as competing.
const LISTED_MODE_RANGE: f64 = 13.815510557964274;

/// A mode of the likelihood that no symmetry relates to the most likely pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CompetingMode {
    #[serde(serialize_with = "crate::report::serialize_pose")]
    pub pose: Pose,
    /// Its potential minus the most likely pose's (ΔU = 2·Δ ln L, ≥ 0 unless the search left
    /// a better mode than the one it reports).
    pub potential_gap: f64,
    /// Its likelihood relative to the most likely pose's, exp(−ΔU/2).
    pub likelihood_ratio: f64,
    /// Distance (m) and angle (degrees, modulo the symmetry) from the most likely pose.
    pub distance_m: f64,
    pub angle_deg: f64,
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

/// What to do with the estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Decision {
    /// Confident enough to grasp (§3.3).
    Grasp,
    /// Too uncertain or ambiguous: observe the object again.
    ObserveAgain,
    /// The model does not explain the cloud (other units, another object, scattered points).
    NoFit,
}

impl Decision {
    /// The name written in reports.
    pub fn as_str(self) -> &'static str {
        match self {
            Decision::Grasp => "grasp",
            Decision::ObserveAgain => "observe_again",
            Decision::NoFit => "no_fit",
        }
    }
}

impl std::fmt::Display for Decision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// How well the model explains the cloud at the most likely pose (see the module docs, 6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FitCheck {
    /// Measurements kept by the trimmed likelihood.
    pub kept: usize,
    /// Mean kept term eᵢᵀC⁻¹eᵢ.
    pub mean_kept_term: f64,
    /// What the noise model predicts for it (χ²₁ trimmed to the inlier fraction).
    pub expected_mean_term: f64,
    /// ρ = √(mean / expected): ≈ 1 when the model explains the cloud.
    pub ratio: f64,
    /// RMS of the kept residuals (m).
    pub kept_rms_m: f64,
    /// Largest distance of a measurement from the cloud's barycentre (m).
    pub cloud_radius_m: f64,
    /// Bounding radius of the model about its frame origin (m).
    pub model_radius_m: f64,
}

/// The decision of §3.3.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// `true`: confident enough to grasp; `false`: observe again, or no fit.
    pub confident: bool,
    /// `"grasp"`, `"observe_again"` or `"no_fit"`.
    pub decision: Decision,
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
    /// The fit test, when the cloud was available to the analysis.
    pub fit: Option<FitCheck>,
    /// The modes the search reached that no symmetry relates to the most likely pose, within
    /// 2·ln 1000 of its potential, most likely first (at most [`MAX_LISTED_MODES`]).
    pub competing_modes: Vec<CompetingMode>,
}

/// How many competing modes a verdict lists.
pub const MAX_LISTED_MODES: usize = 5;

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
    if let Some(limit) = params.max_rotation_std_1_deg.filter(|&l| rot1 > l) {
        reasons.push(format!("orientation std (1st axis) {rot1:.1}° > {limit:.1}°"));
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
        decision: if confident { Decision::Grasp } else { Decision::ObserveAgain },
        position_std_m: position.std[0],
        rotation_std_1_deg: rot1,
        rotation_std_2_deg: rot2,
        ambiguous_weight,
        reasons,
        fit: None,
        competing_modes: Vec::new(),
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

/// Mean of the smallest fraction `f` of χ²₁ draws: (f − 2zφ(z))/f with z = Φ⁻¹((1 + f)/2).
pub fn trimmed_chi2_1_mean(f: f64) -> f64 {
    let f = f.clamp(1e-9, 1.0);
    let phi = |x: f64| (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
    // P(|Z| < z) = 2∫₀^z φ, by Simpson's rule; z by bisection.
    let mass = |z: f64| {
        let n = 400;
        let h = z / n as f64;
        let s: f64 = (0..=n)
            .map(|i| {
                phi(i as f64 * h)
                    * if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    }
            })
            .sum();
        2.0 * s * h / 3.0
    };
    let (mut lo, mut hi) = (0.0, 40.0);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if mass(mid) < f {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let z = 0.5 * (lo + hi);
    ((f - 2.0 * z * phi(z)) / f).max(1e-12)
}

/// The fit check from the sorted-or-not terms of the most likely pose (`terms`: every
/// measurement's eᵢᵀC⁻¹eᵢ, `keep` of them kept), the noise σ per axis and the extents.
pub fn fit_check(
    terms: &[f64],
    keep: usize,
    inlier_fraction: f64,
    sigma: [f64; 3],
    cloud_radius_m: f64,
    model_radius_m: f64,
) -> FitCheck {
    let mut t = terms.to_vec();
    t.sort_by(f64::total_cmp);
    let keep = keep.clamp(1, t.len().max(1)).min(t.len());
    let mean = if keep == 0 { 0.0 } else { t[..keep].iter().sum::<f64>() / keep as f64 };
    let expected = trimmed_chi2_1_mean(inlier_fraction);
    let ratio = (mean / expected).sqrt();
    let s2 = sigma.iter().map(|s| s * s).sum::<f64>() / 3.0;
    FitCheck {
        kept: keep,
        mean_kept_term: mean,
        expected_mean_term: expected,
        ratio: if ratio.is_finite() { ratio } else { f64::MAX },
        kept_rms_m: (mean * s2).sqrt(),
        cloud_radius_m,
        model_radius_m,
    }
}

/// Applies the fit test to a verdict: beyond `max_fit_ratio` the decision becomes `no_fit`, with a
/// reason that says what is wrong (and suggests a unit conversion when the extents differ by
/// about a power of ten).
pub fn apply_fit(verdict: &mut Verdict, fit: FitCheck, params: &AnalysisParams) {
    verdict.fit = Some(fit);
    if fit.ratio <= params.max_fit_ratio {
        return;
    }
    let mut why = format!(
        "the model does not explain the cloud: at the most likely pose the kept residuals are {:.1}× what the noise model predicts (RMS {:.3} m; allowed ≤ {:.1}×, analysis.max_fit_ratio)",
        fit.ratio, fit.kept_rms_m, params.max_fit_ratio
    );
    let size = fit.cloud_radius_m / fit.model_radius_m.max(1e-12);
    if size > 5.0 {
        why.push_str(&format!("; the cloud is about {}× larger than the model", round_factor(size)));
        if (300.0..3000.0).contains(&size) {
            why.push_str(": millimetres? scale the cloud by 0.001 (estimate --cloud-scale 0.001) or the model by 1000");
        } else if (30.0..300.0).contains(&size) {
            why.push_str(": centimetres? scale the cloud by 0.01 (estimate --cloud-scale 0.01)");
        }
    } else if size < 0.2 {
        why.push_str(&format!("; the cloud is about {}× smaller than the model", round_factor(1.0 / size)));
        if (300.0..3000.0).contains(&(1.0 / size)) {
            why.push_str(": a model in millimetres? use --scale 0.001");
        }
    } else {
        why.push_str("; a cloud of another object, or too many outliers?");
    }
    verdict.reasons.push(why);
    verdict.confident = false;
    verdict.decision = Decision::NoFit;
}

/// Lists the modes `modes` (pose, potential; any order) that no symmetry relates to the most
/// likely pose `ml` (of potential `ml_potential`; not within the merge radii of it, modulo the
/// symmetry) and are not within the merge radii of a listed one, and makes the verdict
/// ambiguous when the best is within `competing_mode_margin`. A mode inside the main group's
/// particle spread but beyond the merge radii still counts: on the tuning set, passing over
/// such modes gave 7 instead of 5 confident wrong answers of 160 and no more right ones.
pub fn apply_competing_modes(
    verdict: &mut Verdict,
    ml: &Pose,
    ml_potential: f64,
    modes: &[(Pose, f64)],
    symmetry: &Symmetry,
    params: &AnalysisParams,
) {
    let mut order: Vec<&(Pose, f64)> = modes.iter().filter(|m| m.1.is_finite()).collect();
    order.sort_by(|a, b| a.1.total_cmp(&b.1));
    let related = |a: &Pose, b: &Pose| {
        (a.translation.vector - b.translation.vector).norm() <= params.merge_radius_m
            && symmetry.rotation_distance(&a.rotation, &b.rotation) <= params.merge_radius_deg.to_radians()
    };
    let mut listed: Vec<CompetingMode> = Vec::new();
    for (pose, u) in order {
        let gap = u - ml_potential;
        if gap > LISTED_MODE_RANGE || listed.len() == MAX_LISTED_MODES {
            break;
        }
        if related(pose, ml) || listed.iter().any(|c| related(pose, &c.pose)) {
            continue;
        }
        listed.push(CompetingMode {
            pose: *pose,
            potential_gap: gap,
            likelihood_ratio: (-gap / 2.0).exp(),
            distance_m: (pose.translation.vector - ml.translation.vector).norm(),
            angle_deg: symmetry.rotation_distance(&pose.rotation, &ml.rotation).to_degrees(),
        });
    }
    if let Some(c) = listed.first().filter(|c| c.potential_gap < params.competing_mode_margin) {
        verdict.reasons.push(format!(
            "a competing mode {:.0} mm and {:.0}° away explains the cloud {} (likelihood ratio 1 : {:.3}; analysis.competing_mode_margin)",
            c.distance_m * 1e3,
            c.angle_deg,
            if c.potential_gap < 0.0 { "better" } else { "almost as well" },
            1.0 / c.likelihood_ratio,
        ));
        verdict.confident = false;
        if verdict.decision == Decision::Grasp {
            verdict.decision = Decision::ObserveAgain;
        }
    }
    verdict.competing_modes = listed;
}

/// A size ratio as a round number for messages (two significant digits).
fn round_factor(x: f64) -> String {
    if !x.is_finite() {
        return "∞".into();
    }
    let p = 10f64.powf(x.log10().floor() - 1.0).max(1.0);
    format!("{}", (x / p).round() * p)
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
mod tests;

/// The volumes of a distribution's `level` credible regions about `mean` (e.g. 0.9): of the
/// positions, the ellipsoid of the particles' weighted covariance about the mean position that
/// holds `level` of the weight (4/3·π·r³·√det Σ, r the weighted `level`-quantile of the
/// particles' Mahalanobis distance; m³); of the orientations, the ball about the mean
/// orientation (modulo `symmetry`) holding `level` of the weight, as 4/3·π·θ³ in angle-axis
/// coordinates (rad³). They compare distributions of one object: a sharper one has smaller
/// regions.
pub fn credible_region_volumes(particles: &[Particle], mean: &Pose, symmetry: &Symmetry, level: f64) -> (f64, f64) {
    let w: f64 = particles.iter().map(|p| p.weight).sum::<f64>().max(1e-300);
    let m = mean.translation.vector;
    let mut cov = nalgebra::Matrix3::zeros();
    for p in particles {
        let d = p.pose.translation.vector - m;
        cov += d * d.transpose() * (p.weight / w);
    }
    let cov = cov + nalgebra::Matrix3::identity() * 1e-12;
    let inv = cov.try_inverse().unwrap_or_else(nalgebra::Matrix3::zeros);
    let quantile = |mut v: Vec<(f64, f64)>| {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut acc = 0.0;
        for (x, wt) in &v {
            acc += wt / w;
            if acc >= level {
                return *x;
            }
        }
        v.last().map_or(0.0, |x| x.0)
    };
    let r = quantile(
        particles
            .iter()
            .map(|p| {
                let d = p.pose.translation.vector - m;
                (d.dot(&(inv * d)).max(0.0).sqrt(), p.weight)
            })
            .collect(),
    );
    let theta = quantile(
        particles.iter().map(|p| (symmetry.rotation_distance(&p.pose.rotation, &mean.rotation), p.weight)).collect(),
    );
    let ball = 4.0 / 3.0 * std::f64::consts::PI;
    (ball * r.powi(3) * cov.determinant().max(0.0).sqrt(), ball * theta.powi(3))
}
