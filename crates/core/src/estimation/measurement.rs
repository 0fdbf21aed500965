//! The proximity measurement model with the visible-surface constraint (paper Eq. 4–6).
//!
//! For a pose hypothesis X and a measured point dᵢ (world frame), x₀ᵢ is the surface point of the
//! model at X closest to dᵢ among those whose normal faces the viewpoint (Eq. 4; switchable off for
//! tactile data). Each measurement contributes eᵢᵀ C⁻¹ eᵢ with eᵢ = dᵢ − x₀ᵢ and C = diag(σ²) the
//! sensor noise covariance (σ = 5 mm per axis by default: the paper writes C = 0.005·I₃ and calls it
//! "5 mm", which we read as the standard deviation), expressed in the world frame (with C = σ²I,
//! the default, the term is |eᵢ|²/σ², computed in the model frame: rotations keep lengths). The *data
//! potential* (Eq. 6) is their sum; the trimmed potential keeps only the best `inlier_fraction`
//! (80 %) of the terms, the paper's outlier ("median") filter; with `filter.outlier_cap_sigma`
//! = c every term counts, capped at c² (a truncated quadratic: an outlier costs c² under every
//! hypothesis, while evidence in fewer than a fifth of the points, which the trimming drops for
//! free, still weighs); with an [`OutlierMixture`] (the evidence likelihood's default) each
//! measurement is a surface point moved by its noise or, with probability ε, a false match
//! spread uniformly over the cloud's region, and ε is estimated with the pose (the profile
//! likelihood, ε ≤ 0.5). The likelihood is
//! exp(−½·potential/T) with the annealing temperature T (Eq. 5); the constant of Eq. 4 cancels on
//! normalisation.
//!
//! With each measurement's own covariance Cᵢ ([`MeasurementModel::with_point_noise`]: stereo
//! points, long along their viewing ray) the term is |eᵢ|²/(êᵢᵀCᵢêᵢ): the residual in units of
//! the noise along its own direction, which inside a face is the model normal — Eq. 5 projected
//! on the normal, the only component a closest-point residual measures (the noise across the
//! surface moves the closest point with it). Near an edge the Euclidean closest point can be far
//! from the Mahalanobis-closest one: a stereo point displaced along its ray past a silhouette is
//! closest, Euclidean, to a face across the edge, in a direction where its noise is small. With a
//! viewpoint, the surface point on the ray from the viewpoint through the measurement is a second
//! candidate (meshes; the primitives' shapes cast no rays), its full term (d − y)ᵀCᵢ⁻¹(d − y) — an
//! upper bound of the exact Mahalanobis distance to the surface, since y lies on it; the smaller
//! of the two counts. (On the tuning set's stereo clouds, at the true pose, the closest-point term
//! alone exceeded the exact distance to the visible surface by more than 4 on 5–10 % of the
//! points; with the ray candidate on none.)
//!
//! *Occlusion* (the same points). Eq. 4's visible surface is the part that faces the sensor; a
//! non-convex object also hides faces that face it — a mug turned upside down shows its inner
//! wall to a camera above as much as the upright one does, so on facing alone the two explain a
//! cloud of the inside equally well. So where the ray from the viewpoint through a measurement
//! meets the model *before* the measurement, and the closest facing point x₀ is hidden by another
//! part of the object (the ray to x₀ meets the surface more than 10σ⊥ from it, σ⊥ the noise across
//! the ray, and so do the rays to x₀ moved by 2σ⊥ to either side in both directions across the
//! ray — a point seen just past an occluding contour, which the lateral noise moves behind it, is
//! not taken for hidden), the sensor cannot have seen x₀: the surface the ray meets first is what
//! it saw there, and its term (d − y)ᵀCᵢ⁻¹(d − y) counts (measured on the tuning set:
//! `docs/heldout.md`).
//!
//! The filter evaluates the poses of a δ-neighbourhood together ([`MeasurementModel::potentials_within`]):
//! small meshes pose by pose (one facing list per pose serves every point), large ones point by
//! point across the poses, so that one point's tree queries for nearby poses follow each other and
//! find the same nodes in cache; both orders give the values of pose-by-pose evaluation bit for bit.

use crate::geometry::{MeshQuery, ObjectModel, Shape};
use crate::math::Pose;
use nalgebra::{Matrix3, Vector3};

/// A measurement's own noise (world frame): its covariance Cᵢ, and 1/σᵢ² when Cᵢ = σᵢ²I.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointNoise {
    pub covariance: Matrix3<f64>,
    isotropic: Option<f64>,
    /// C⁻¹, for the full Mahalanobis term of the viewing-ray candidate.
    inverse: Matrix3<f64>,
    /// √ of Cᵢ's smallest eigenvalue: the noise across the viewing ray (m).
    lateral_sigma: f64,
}

impl PointNoise {
    pub fn new(covariance: Matrix3<f64>) -> Self {
        let d = covariance.diagonal();
        let off = covariance.m12.abs() + covariance.m13.abs() + covariance.m23.abs();
        let isotropic = (off == 0.0 && d.x == d.y && d.y == d.z).then(|| 1.0 / d.x);
        let inverse = covariance.try_inverse().unwrap_or_else(|| Matrix3::identity() / d.max().max(1e-30));
        let lateral_sigma = covariance.symmetric_eigenvalues().min().max(0.0).sqrt();
        Self { covariance, isotropic, inverse, lateral_sigma }
    }

    /// The full Mahalanobis term eᵀC⁻¹e of residual `e` (world frame).
    #[inline]
    fn mahalanobis(&self, e_world: &Vector3<f64>) -> f64 {
        (e_world.transpose() * self.inverse * e_world)[0]
    }

    /// The term eᵀC⁻¹e of residual `e` along its own direction: |e|²/(êᵀCê), the squared
    /// residual in units of the noise along it (the model normal inside a face, where the
    /// closest-point residual lies).
    #[inline]
    fn term(&self, e_world: &Vector3<f64>) -> f64 {
        let n2 = e_world.norm_squared();
        match self.isotropic {
            Some(w) => n2 * w,
            None if n2 > 0.0 => n2 * n2 / (e_world.transpose() * self.covariance * e_world)[0],
            None => 0.0,
        }
    }

    /// The noise variance along unit direction `n` (m²).
    pub fn variance_along(&self, n: &Vector3<f64>) -> f64 {
        (n.transpose() * self.covariance * n)[0]
    }
}

/// Evaluates the (trimmed) data potential of pose hypotheses for one cloud.
#[derive(Debug, Clone)]
pub struct MeasurementModel<'a> {
    model: &'a ObjectModel,
    points: &'a [Vector3<f64>],
    /// The sensor position of each run of consecutive measurements: (end of the run, viewpoint),
    /// the runs in order and covering every point (one run for one sensor; a point's run
    /// is its measurement set's, see [`Self::with_viewpoints`]).
    views: Vec<(usize, Option<Vector3<f64>>)>,
    inv_var: Vector3<f64>,
    /// 1/σ² when C = σ²I (the default), so that eᵀC⁻¹e = |dl − x|²/σ² in the model frame.
    isotropic: Option<f64>,
    keep: usize,
    /// The cap of each term (σ units squared) instead of the trimming, when set.
    cap: Option<f64>,
    /// Each measurement's own noise, replacing `inv_var` when given.
    noise: Option<&'a [PointNoise]>,
    /// The Gaussian + uniform-outlier mixture instead of the trimming or the cap, when set.
    mixture: Option<OutlierMixture>,
}

/// The Gaussian + uniform-outlier mixture of the evidence likelihood: a measurement is a point
/// of the visible surface moved by its noise, or with probability ε a false match spread
/// uniformly over the region the cloud occupies. Per measurement, relative to the inlier
/// density's peak, the likelihood is (1 − ε)·e^{−tᵢ/2} + ε·κ, with tᵢ = eᵢᵀCᵢ⁻¹eᵢ and
/// κ = √(2π)·s·A / V: s the noise along the normal, A the area the sensor sees (half the
/// model's for one view, all of it for touch), V the outlier region's volume. The potential is
/// −2 Σᵢ ln((1 − ε)e^{−tᵢ/2} + εκ), with ε the value in [0, `max_weight`] that minimises it at
/// the pose (the profile likelihood: the outlier weight is estimated with the pose; it is 0 for
/// a clean cloud, where the potential is Σ tᵢ, every point weighing fully).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutlierMixture {
    /// κ: the outlier density over the inlier density's peak.
    pub kappa: f64,
    /// The largest outlier weight ε the estimate may take.
    pub max_weight: f64,
}

impl OutlierMixture {
    /// The mixture for a cloud `points` of `model` with the noise `sigma_m` along the normal
    /// (one value for every point), a share `seen` of them seen from a viewpoint (half the
    /// surface faces it) and the others touched (the whole surface). V is the cloud's axis-aligned bounding box, each side at
    /// least the model's diameter (a uniform density over the region the points span, never
    /// thinner than the object).
    pub fn for_cloud(model: &ObjectModel, points: &[Vector3<f64>], sigma_m: f64, seen: f64, max_weight: f64) -> Self {
        let diameter = 2.0 * model.shape.extent_radius();
        let (lo, hi) = crate::math::bounds(points);
        let side = |k: usize| if points.is_empty() { diameter } else { (hi[k] - lo[k]).max(diameter) };
        let volume = (side(0) * side(1) * side(2)).max(1e-30);
        let area = model.shape.area() * (1.0 - 0.5 * seen.clamp(0.0, 1.0));
        let kappa = (std::f64::consts::TAU.sqrt() * sigma_m * area / volume).clamp(1e-300, 1.0);
        Self { kappa, max_weight }
    }

    /// The outlier weight ε ∈ [0, `max_weight`] that minimises the potential of `terms`, and
    /// the potential there. The log-likelihood is concave in ε, so its derivative
    /// Σ (κ − aᵢ)/((1 − ε)aᵢ + εκ), aᵢ = e^{−tᵢ/2}, decreases: ε = 0 when it is ≤ 0 there,
    /// `max_weight` when it is ≥ 0 there, else its root by safeguarded Newton steps.
    pub fn profile(&self, terms: &[f64]) -> (f64, f64) {
        let eps = self.weight(terms);
        (eps, self.potential(terms, eps))
    }

    /// The estimated outlier weight of [`Self::profile`].
    pub fn weight(&self, terms: &[f64]) -> f64 {
        let k = self.kappa;
        let slope = |e: f64| -> (f64, f64) {
            terms.iter().fold((0.0, 0.0), |(g, h), &t| {
                let a = (-0.5 * t).exp();
                let d = (1.0 - e) * a + e * k;
                let q = (k - a) / d;
                (g + q, h - q * q)
            })
        };
        if terms.is_empty() || self.max_weight <= 0.0 {
            return 0.0;
        }
        let (g0, _) = slope(0.0);
        if g0 <= 0.0 {
            return 0.0;
        }
        let (gm, _) = slope(self.max_weight);
        if gm >= 0.0 {
            return self.max_weight;
        }
        let (mut lo, mut hi) = (0.0, self.max_weight);
        let mut e = 0.5 * self.max_weight;
        for _ in 0..100 {
            let (g, h) = slope(e);
            if g > 0.0 {
                lo = e;
            } else {
                hi = e;
            }
            let newton = if h < 0.0 { e - g / h } else { f64::NAN };
            let next = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
            if (next - e).abs() <= 1e-12 * self.max_weight || hi - lo <= 1e-12 * self.max_weight {
                return next;
            }
            e = next;
        }
        e
    }

    /// −2 Σᵢ ln((1 − ε)e^{−tᵢ/2} + εκ) (exactly Σ tᵢ for ε = 0).
    pub fn potential(&self, terms: &[f64], eps: f64) -> f64 {
        let (li, lo) = ((1.0 - eps).ln(), (eps * self.kappa).ln());
        terms.iter().map(|&t| -2.0 * crate::math::ln_add_exp(li - 0.5 * t, lo)).sum()
    }

    /// The share of measurement `t`'s likelihood that its inlier part holds at weight `eps`
    /// (its weight in a Gauss–Newton step on the mixture).
    pub fn inlier_share(&self, t: f64, eps: f64) -> f64 {
        if eps <= 0.0 {
            return 1.0;
        }
        let a = (1.0 - eps) * (-0.5 * t).exp();
        a / (a + eps * self.kappa)
    }
}

impl<'a> MeasurementModel<'a> {
    /// `viewpoint`: the sensor position (world) for the visibility constraint, `None` to switch it
    /// off. `sigma`: per-axis noise standard deviation (m). `inlier_fraction` in (0, 1].
    pub fn new(
        model: &'a ObjectModel,
        points: &'a [Vector3<f64>],
        viewpoint: Option<Vector3<f64>>,
        sigma: [f64; 3],
        inlier_fraction: f64,
    ) -> Self {
        let keep = ((points.len() as f64 * inlier_fraction).ceil() as usize).clamp(1, points.len().max(1));
        let inv_var =
            Vector3::new(1.0 / (sigma[0] * sigma[0]), 1.0 / (sigma[1] * sigma[1]), 1.0 / (sigma[2] * sigma[2]));
        let isotropic = (inv_var.x == inv_var.y && inv_var.y == inv_var.z).then_some(inv_var.x);
        let views = vec![(points.len(), viewpoint)];
        Self { model, points, views, inv_var, isotropic, keep, cap: None, noise: None, mixture: None }
    }

    /// Each measurement with its own sensor position (`viewpoints[i]` for `points[i]`; `None`
    /// for touch): measurements fused from several views. Consecutive measurements of one
    /// viewpoint form a run, evaluated together (one facing list per pose and run), so sets
    /// should be kept contiguous.
    pub fn with_viewpoints(mut self, viewpoints: &[Option<Vector3<f64>>]) -> Self {
        debug_assert_eq!(viewpoints.len(), self.points.len());
        self.views.clear();
        for (i, v) in viewpoints.iter().enumerate() {
            match self.views.last_mut() {
                Some((end, last)) if last == v => *end = i + 1,
                _ => self.views.push((i + 1, *v)),
            }
        }
        if self.views.is_empty() {
            self.views.push((0, None));
        }
        self
    }

    /// The runs of measurements sharing a viewpoint: (index range, viewpoint).
    fn runs(&self) -> impl Iterator<Item = (std::ops::Range<usize>, Option<Vector3<f64>>)> + '_ {
        let mut start = 0;
        self.views.iter().map(move |&(end, v)| {
            let r = start..end;
            start = end;
            (r, v)
        })
    }

    /// The sensor position of measurement `i` (world), `None` without the visibility constraint.
    pub fn viewpoint_of(&self, i: usize) -> Option<Vector3<f64>> {
        self.views.iter().find(|(end, _)| i < *end).and_then(|v| v.1)
    }

    /// The object model.
    pub fn model(&self) -> &'a ObjectModel {
        self.model
    }

    /// The measurements (world frame).
    pub fn points(&self) -> &'a [Vector3<f64>] {
        self.points
    }

    /// Each measurement with its own noise (`noise[i]` for `points[i]`) instead of the common
    /// per-axis σ: the term of measurement i is |eᵢ|²/(êᵢᵀCᵢêᵢ), its residual in units of its
    /// own noise along the residual.
    pub fn with_point_noise(mut self, noise: Option<&'a [PointNoise]>) -> Self {
        if let Some(n) = noise {
            debug_assert_eq!(n.len(), self.points.len());
            self.isotropic = None;
            // The common variance (for the cap's distance): the median of each point's mean.
            let mut v: Vec<f64> = n.iter().map(|p| p.covariance.trace() / 3.0).collect();
            v.sort_by(f64::total_cmp);
            let m = v.get(v.len() / 2).copied().unwrap_or(1.0);
            self.inv_var = Vector3::repeat(1.0 / m);
        }
        self.noise = noise;
        self
    }

    /// The noise of measurement `i`, when each has its own.
    pub fn point_noise(&self, i: usize) -> Option<&PointNoise> {
        self.noise.map(|n| &n[i])
    }

    /// Caps each term at `cap_sigma`² instead of trimming (`filter.outlier_cap_sigma`): the
    /// potential is Σᵢ min(eᵢᵀC⁻¹eᵢ, c²) over every measurement, a truncated quadratic — a point
    /// farther than c σ from the surface costs c² under every hypothesis, and none is dropped for
    /// free. `None` keeps the trimmed potential.
    pub fn with_cap(mut self, cap_sigma: Option<f64>) -> Self {
        self.cap = cap_sigma.map(|c| c * c);
        if self.cap.is_some() {
            self.keep = self.points.len().max(1);
        }
        self
    }

    /// Weighs every measurement by the Gaussian + uniform-outlier mixture `mixture` (its outlier
    /// weight estimated at each pose, see [`OutlierMixture`]) instead of trimming or capping.
    pub fn with_mixture(mut self, mixture: Option<OutlierMixture>) -> Self {
        if mixture.is_some() {
            self.cap = None;
            self.keep = self.points.len().max(1);
        }
        self.mixture = mixture;
        self
    }

    /// The model weighing its measurements as the evidence likelihood `evidence` says (call it
    /// after [`Self::with_point_noise`]: the mixture's σ is the model's common one, the median
    /// of the points' own). The mixture's area is the visible half of the model for the points
    /// seen from a viewpoint and all of it for touch, in their shares.
    pub fn with_evidence(self, evidence: crate::estimation::scaling_series::Evidence) -> Self {
        use crate::estimation::scaling_series::Evidence;
        match evidence {
            Evidence::Trimmed => self.with_cap(None),
            Evidence::Capped(c) => self.with_cap(Some(c)),
            Evidence::Mixture { max_weight } => {
                let n = self.points.len().max(1) as f64;
                let seen = self.runs().filter(|(_, v)| v.is_some()).map(|(r, _)| r.len()).sum::<usize>() as f64 / n;
                let sigma = (1.0 / self.mean_inverse_variance()).sqrt();
                let mix = OutlierMixture::for_cloud(self.model, self.points, sigma, seen, max_weight);
                self.with_mixture(Some(mix))
            }
        }
    }

    /// The outlier mixture, when it replaces the trimming.
    pub fn mixture(&self) -> Option<&OutlierMixture> {
        self.mixture.as_ref()
    }

    /// The model with its cap (when it has one) raised to a distance of at least `radius_m`:
    /// the search's coarse iterations weigh neighbourhoods `radius_m` wide, where a cap of a few
    /// σ would make every far-off hypothesis cost the same and leave the search no slope to
    /// follow; as the radius shrinks to the terminal one the cap returns to `outlier_cap_sigma`.
    pub fn widen_cap(&self, radius_m: f64) -> Self {
        let mut m = self.clone();
        if let (Some(c), Some(d2)) = (m.cap, self.cap_distance_sq()) {
            m.cap = Some(c * (radius_m * radius_m / d2).max(1.0));
        }
        m
    }

    /// The cap of each term (σ units squared), when capping replaces the trimming.
    pub fn cap(&self) -> Option<f64> {
        self.cap
    }

    /// The squared distance (m²) at which a term reaches the cap, with the mean of the noise
    /// variances per axis; `None` without a cap.
    pub fn cap_distance_sq(&self) -> Option<f64> {
        let mean_var = (1.0 / self.inv_var.x + 1.0 / self.inv_var.y + 1.0 / self.inv_var.z) / 3.0;
        self.cap.map(|c| c * mean_var)
    }

    /// The mean over the axes of 1/σ² of the common noise (m⁻²).
    pub fn mean_inverse_variance(&self) -> f64 {
        self.inv_var.sum() / 3.0
    }

    /// Number of measurements kept by the trimmed potential (all of them with a cap).
    pub fn kept(&self) -> usize {
        self.keep
    }

    /// The potential from the terms of one pose: the trimmed sum, the capped sum, or the
    /// mixture's profile potential.
    fn combine(&self, terms: &mut [f64]) -> f64 {
        if let Some(m) = &self.mixture {
            return m.profile(terms).1;
        }
        match self.cap {
            Some(c) => terms.iter().map(|t| t.min(c)).sum(),
            None => trimmed_sum(terms, self.keep),
        }
    }

    /// Per-measurement terms eᵢᵀC⁻¹eᵢ for pose `x`, written into `scratch.terms`.
    pub fn terms(&self, x: &Pose, scratch: &mut Scratch) {
        self.terms_within(x, scratch, 0.0);
    }

    /// [`Self::terms`] with mesh distances allowed (1 + `tolerance`) times the exact ones, so each
    /// term lies within [1, (1 + `tolerance`)²] times its exact value (analytic shapes stay
    /// exact). With `tolerance` > 0 the answer may depend on the hints `scratch` kept from the pose
    /// it evaluated before: for results independent of evaluation order, give each independent
    /// unit of work its own `Scratch` (the filter uses one per δ-neighbourhood).
    pub fn terms_within(&self, x: &Pose, scratch: &mut Scratch, tolerance: f64) {
        scratch.terms.clear();
        // World → model: dl = Rᵀ(d − t); one rotation matrix per pose instead of a quaternion
        // product per point.
        let r = x.rotation.to_rotation_matrix().into_inner();
        let rt = r.transpose();
        let t = x.translation.vector;
        for (run, viewpoint) in self.runs() {
            let view = viewpoint.map(|v| rt * (v - t));
            self.run_terms(run, &r, &rt, &t, view, scratch, tolerance);
        }
    }

    /// The terms of the measurements `run` (one viewpoint, `view` in the model frame) at the
    /// pose whose rotation is `r` (`rt` its transpose) and translation `t`, appended to
    /// `scratch.terms`.
    #[allow(clippy::too_many_arguments)]
    fn run_terms(
        &self,
        run: std::ops::Range<usize>,
        r: &nalgebra::Matrix3<f64>,
        rt: &nalgebra::Matrix3<f64>,
        t: &Vector3<f64>,
        view: Option<Vector3<f64>>,
        scratch: &mut Scratch,
        tolerance: f64,
    ) {
        let points = &self.points[run.clone()];
        let first = run.start;
        match (&self.model.shape, self.isotropic) {
            (Shape::Mesh(m), _) => {
                // Small meshes: list the triangles facing the sensor once per pose and scan that
                // list for every point; large ones descend the tree. Each point's previous answer
                // (from the pose this thread evaluated just before, usually in the same
                // δ-neighbourhood) seeds the search; it changes the speed, never the answer.
                let use_list = match (&view, self.uses_facing_list(m)) {
                    (Some(v), true) => {
                        m.facing_set(v, &mut scratch.facing);
                        !scratch.facing.is_empty()
                    }
                    // No visibility constraint: every triangle counts.
                    (None, true) => {
                        m.all_facing(&mut scratch.facing);
                        !scratch.facing.is_empty()
                    }
                    _ => false,
                };
                scratch.hints.resize(self.points.len(), u32::MAX);
                // The query only for the facing list: making it builds the mesh's candidate grid on
                // first use, which the tree path never reads.
                if !use_list {
                    for (i, d) in points.iter().enumerate() {
                        let i = first + i;
                        let dl = rt * (d - t);
                        let term = self.tree_term(i, m, r, &dl, view.as_ref(), &mut scratch.hints[i], tolerance);
                        scratch.terms.push(term);
                    }
                } else {
                    let query = MeshQuery { facing: Some(&scratch.facing), tolerance, ..MeshQuery::default() };
                    for (i, d) in points.iter().enumerate() {
                        let i = first + i;
                        let dl = rt * (d - t);
                        let found = m.closest(&dl, &MeshQuery { hint: seed(scratch.hints[i]), ..query });
                        // C = σ²I: the squared distance alone (the same value as below).
                        if let (Some(w), Some(c)) = (self.isotropic, &found) {
                            scratch.hints[i] = c.token;
                            scratch.terms.push(c.dist2 * w);
                            continue;
                        }
                        let term = self.answer_term(i, m, r, &dl, view.as_ref(), found, &mut scratch.hints[i]);
                        scratch.terms.push(term);
                    }
                }
            }
            // Boxes with C = σ²I (the default): the squared distance without building the point
            // (the same value as the general path below).
            (Shape::Box { half }, Some(w)) => {
                use crate::geometry::primitives::{box_visible_dist2, box_visible_sides};
                // No viewpoint, or one inside the box: the plain closest point (both sides).
                let sides = view.map(|v| box_visible_sides(half, &v)).filter(|s| s.iter().any(|&x| x != 0.0));
                for d in points {
                    let dl = rt * (d - t);
                    let d2 = sides.as_ref().and_then(|s| box_visible_dist2(half, &dl, s)).unwrap_or_else(|| {
                        let x = crate::geometry::primitives::box_closest(half, &dl, None).expect("a box has a surface");
                        (dl - x.point).norm_squared()
                    });
                    scratch.terms.push(d2 * w);
                }
            }
            _ => {
                for (i, d) in points.iter().enumerate() {
                    let i = first + i;
                    let dl = rt * (d - t);
                    let sp = self.model.closest_visible_point(&dl, view.as_ref());
                    scratch.terms.push(self.term(i, r, &dl, &(dl - sp.point), view.as_ref()));
                }
            }
        }
    }

    /// Whether poses of mesh `m` are evaluated by a facing list (small meshes: at most
    /// `MASK_TRIANGLES_PER_POINT` triangles a measured point; every triangle when there is no
    /// viewpoint) rather than by the tree.
    fn uses_facing_list(&self, m: &crate::geometry::TriMesh) -> bool {
        m.triangles.len() <= MASK_TRIANGLES_PER_POINT * self.points.len()
    }

    /// The term of the model-frame point `dl` by the tree query among the triangles facing
    /// `view` (all when `None`), seeded by and updating the point's `hint`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn tree_term(
        &self,
        i: usize,
        m: &crate::geometry::TriMesh,
        r: &nalgebra::Matrix3<f64>,
        dl: &Vector3<f64>,
        view: Option<&Vector3<f64>>,
        hint: &mut u32,
        tolerance: f64,
    ) -> f64 {
        let found = m.closest(dl, &MeshQuery { view, hint: seed(*hint), tolerance, facing: None, within: None });
        self.answer_term(i, m, r, dl, view, found, hint)
    }

    /// The term of the model-frame point `dl` from a mesh query's answer (which becomes the
    /// point's `hint`); when nothing faces the viewpoint, from the plain closest point.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn answer_term(
        &self,
        i: usize,
        m: &crate::geometry::TriMesh,
        r: &nalgebra::Matrix3<f64>,
        dl: &Vector3<f64>,
        view: Option<&Vector3<f64>>,
        found: Option<crate::geometry::Closest>,
        hint: &mut u32,
    ) -> f64 {
        let sp = match found {
            Some(c) => {
                *hint = c.token;
                c.surface_point()
            }
            None => m.closest(dl, &MeshQuery::default()).expect("a mesh has triangles").surface_point(),
        };
        self.term(i, r, dl, &(dl - sp.point), view)
    }

    /// Trimmed potentials of a sequence of poses, as [`Self::potential_within`] on each in
    /// order with the same `scratch` — the same values bit for bit. Meshes queried by the tree
    /// are evaluated point by point across the poses (each point's queries for nearby poses
    /// visit the same nodes, which then stay in the first-level cache), the hint of point i for
    /// pose j being its answer for pose j − 1 as in the pose-by-pose order.
    pub fn potentials_within(&self, poses: &[Pose], scratch: &mut Scratch, tolerance: f64) -> Vec<f64> {
        let m = match &self.model.shape {
            Shape::Mesh(m) if !self.uses_facing_list(m) => m,
            _ => return poses.iter().map(|x| self.potential_within(x, scratch, tolerance)).collect(),
        };
        let frames: Vec<_> = poses
            .iter()
            .map(|x| {
                let r = x.rotation.to_rotation_matrix().into_inner();
                let rt = r.transpose();
                let t = x.translation.vector;
                (r, rt, t)
            })
            .collect();
        let n = self.points.len();
        scratch.hints.resize(n, u32::MAX);
        scratch.terms.clear();
        scratch.terms.resize(n * poses.len(), 0.0);
        for (run, viewpoint) in self.runs() {
            let views: Vec<Option<Vector3<f64>>> =
                frames.iter().map(|(_, rt, t)| viewpoint.map(|v| rt * (v - t))).collect();
            for i in run {
                let d = &self.points[i];
                for (j, ((r, rt, t), view)) in frames.iter().zip(&views).enumerate() {
                    let dl = rt * (d - t);
                    scratch.terms[j * n + i] =
                        self.tree_term(i, m, r, &dl, view.as_ref(), &mut scratch.hints[i], tolerance);
                }
            }
        }
        (0..poses.len()).map(|j| self.combine(&mut scratch.terms[j * n..(j + 1) * n])).collect()
    }

    /// eᵀC⁻¹e for measurement `i`'s residual `e_model` = dl − x₀ in the model frame (`r`:
    /// model → world).
    #[inline]
    fn term(
        &self,
        i: usize,
        r: &nalgebra::Matrix3<f64>,
        dl: &Vector3<f64>,
        e_model: &Vector3<f64>,
        view: Option<&Vector3<f64>>,
    ) -> f64 {
        if let Some(n) = self.noise {
            let n = &n[i];
            let term = n.term(&(r * e_model));
            // A sensor's point long along its viewing ray: the surface point on that ray (the
            // ray from the viewpoint through the measurement) is a second candidate for the
            // Mahalanobis-closest surface point, and the better of the two counts.
            return match (view, n.isotropic) {
                (Some(v), None) => {
                    let ray = dl - v;
                    let len = ray.norm();
                    match self.model.shape.ray_cast(v, &(ray / len), 2.0 * len) {
                        // The model at this pose hides the measurement behind the surface the ray
                        // meets first: that surface is what the sensor saw along this ray.
                        Some(t) if t < len && self.hidden(&(dl - e_model), v, n.lateral_sigma) => {
                            n.mahalanobis(&(r * (ray * (1.0 - t / len))))
                        }
                        Some(t) => term.min(n.mahalanobis(&(r * (ray * (1.0 - t / len))))),
                        None => term,
                    }
                }
                _ => term,
            };
        }
        match self.isotropic {
            // A rotation keeps lengths: no need to turn the residual back into the world frame.
            Some(w) => e_model.norm_squared() * w,
            None => {
                let e = r * e_model;
                e.component_mul(&e).dot(&self.inv_var)
            }
        }
    }

    /// Whether model-frame surface point `x` is hidden from model-frame `view` by another part
    /// of the object, also when moved by 2σ (`sigma`: the noise across the viewing ray) to
    /// either side in both directions across the ray — so that a point seen just past an
    /// occluding contour, whose closest surface point the lateral noise put behind it, is not
    /// taken for hidden. A ray counts as blocked when it meets the surface before its target and
    /// more than 10σ from it (not the target's own face, met early at a grazing angle).
    fn hidden(&self, x: &Vector3<f64>, view: &Vector3<f64>, sigma: f64) -> bool {
        let blocked = |target: &Vector3<f64>| {
            let d = target - view;
            let len = d.norm();
            let u = d / len;
            len > 0.0
                && self
                    .model
                    .shape
                    .ray_cast(view, &u, len)
                    .is_some_and(|t| (view + u * t - target).norm() > 10.0 * sigma)
        };
        if !blocked(x) {
            return false;
        }
        let u = (x - view).normalize();
        let a = u.cross(&if u.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() }).normalize();
        let b = u.cross(&a);
        let step = 2.0 * sigma;
        [a, -a, b, -b].iter().all(|o| blocked(&(x + o * step)))
    }

    /// The potential at `x` (as [`Self::potential`]) and, with the outlier mixture, the outlier
    /// weight estimated there, from one evaluation of the terms.
    pub fn potential_and_outlier_weight(&self, x: &Pose, scratch: &mut Scratch) -> (f64, Option<f64>) {
        self.terms(x, scratch);
        let mut terms = std::mem::take(&mut scratch.terms);
        let out = match &self.mixture {
            Some(m) => {
                let (w, u) = m.profile(&terms);
                (u, Some(w))
            }
            None => (self.combine(&mut terms), None),
        };
        scratch.terms = terms;
        out
    }

    /// Trimmed data potential (Eq. 6 over the best `inlier_fraction` of the measurements).
    pub fn potential(&self, x: &Pose, scratch: &mut Scratch) -> f64 {
        self.potential_within(x, scratch, 0.0)
    }

    /// Trimmed (or capped) data potential with mesh distances within (1 + `tolerance`) of exact
    /// (see [`Self::terms_within`]): the result lies within [1, (1 + `tolerance`)²] times the
    /// exact potential, since the sum of the k smallest terms is monotone and homogeneous in the
    /// terms (a capped term min(t, c) also lies between min(t, c) and (1 + tolerance)² of it).
    pub fn potential_within(&self, x: &Pose, scratch: &mut Scratch, tolerance: f64) -> f64 {
        self.terms_within(x, scratch, tolerance);
        let mut terms = std::mem::take(&mut scratch.terms);
        let u = self.combine(&mut terms);
        scratch.terms = terms;
        u
    }
}

/// Sum of the `keep` smallest values of `terms` (which it may reorder). When few are dropped (at
/// most 16 of at most 64, the usual case) the `drop`-th largest value v is found by a
/// compare-exchange chain (each step keeps the larger value and passes on the smaller), every
/// value above v is dropped, and of
/// those equal to v the earliest as many as are still to drop; the others are summed in order.
/// Otherwise by selection.
fn trimmed_sum(terms: &mut [f64], keep: usize) -> f64 {
    let drop = terms.len().saturating_sub(keep);
    if drop == 0 {
        return terms.iter().sum();
    }
    if drop > 16 || terms.len() > 64 {
        terms.select_nth_unstable_by(keep - 1, |a, b| a.total_cmp(b));
        return terms[..keep].iter().sum();
    }
    // The `drop` largest values, decreasing: each value passes down the list, the larger of
    // each pair staying (the terms are finite, so plain comparisons order them).
    let mut top = [f64::NEG_INFINITY; 16];
    for &x in terms.iter() {
        let mut x = x;
        for t in top[..drop].iter_mut() {
            let (hi, lo) = if x > *t { (x, *t) } else { (*t, x) };
            *t = hi;
            x = lo;
        }
    }
    let v = top[drop - 1];
    let equal_to_drop = drop - top[..drop].iter().filter(|&&t| t > v).count();
    // Kept: below v, or equal to v once the earliest `equal_to_drop` of those are dropped. A
    // dropped value adds +0, which leaves the (non-negative) sum as it is: the same sum, in the
    // same order, without a branch per term.
    let (mut sum, mut equal_seen) = (0.0, 0);
    for &x in terms.iter() {
        let equal = x == v;
        let keep = (x < v) | (equal & (equal_seen >= equal_to_drop));
        equal_seen += equal as usize;
        sum += f64::from_bits(x.to_bits() & (keep as u64).wrapping_neg());
    }
    sum
}

/// A point's stored hint as a query seed (`u32::MAX`: none yet).
#[inline]
fn seed(hint: u32) -> Option<u32> {
    Some(hint).filter(|&h| h != u32::MAX)
}

/// A mesh's facing list is made per pose when it has at most this many triangles per measured
/// point; larger meshes test facing during the tree descent.
const MASK_TRIANGLES_PER_POINT: usize = 16;

/// Per-thread buffers of the measurement model.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    pub terms: Vec<f64>,
    facing: crate::geometry::mesh::FacingSet,
    hints: Vec<u32>,
}

impl Scratch {
    /// Forgets the hints (the buffers stay allocated): evaluations from here on give what a
    /// fresh `Scratch` would, bit for bit.
    pub fn reset(&mut self) {
        self.hints.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;
    use crate::math::pose;
    use nalgebra::UnitQuaternion;
    use rand::SeedableRng;

    /// Exact Mahalanobis distance² from `d` to the triangles of `m` facing `v` (brute force in
    /// the frame whitened by C^{-1/2}), and the surface point where it is reached.
    fn exact_mahalanobis(
        m: &crate::geometry::TriMesh,
        v: &Vector3<f64>,
        d: &Vector3<f64>,
        c: &Matrix3<f64>,
    ) -> (f64, Vector3<f64>) {
        let w = c.cholesky().unwrap().l().try_inverse().unwrap();
        let back = w.try_inverse().unwrap();
        (0..m.triangles.len())
            .filter(|&t| m.faces(t, v))
            .map(|t| {
                let [a, b, cc] = m.corners(t).map(|p| w * p);
                let y = crate::geometry::mesh::closest_on_triangle(&(w * d), &a, &b, &cc);
                ((w * d - y).norm_squared(), back * y)
            })
            .fold((f64::INFINITY, Vector3::zeros()), |a, b| if b.0 < a.0 { b } else { a })
    }

    #[test]
    fn a_point_long_along_its_ray_takes_the_surface_point_on_that_ray_when_it_explains_it_better() {
        use rand::Rng;
        // A bumpy blob seen from one side; surface points seen from the viewpoint, moved along
        // their viewing ray by N(0, σ_ray²) and across it by N(0, σ_lat²), with that covariance.
        let mesh = crate::geometry::mesh::blob_mesh(0.05, 16, 24);
        let model = ObjectModel::new(Shape::Mesh(std::sync::Arc::new(mesh.clone())));
        let view = Vector3::new(-0.6, 0.1, 0.05);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (sigma_ray, sigma_lat) = (0.008f64, 0.0004f64);
        let (mut pts, mut noise) = (Vec::new(), Vec::new());
        while pts.len() < 400 {
            let sp = model.shape.sample_surface(&mut rng);
            let u = (sp.point - view).normalize();
            let len = (sp.point - view).norm();
            if sp.normal.dot(&u) >= 0.0 || model.shape.ray_cast(&view, &u, len * (1.0 - 1e-6)).is_some() {
                continue;
            }
            let c =
                Matrix3::identity() * sigma_lat.powi(2) + u * u.transpose() * (sigma_ray.powi(2) - sigma_lat.powi(2));
            let lat = Vector3::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5);
            let lat = (lat - u * u.dot(&lat)).normalize()
                * sigma_lat
                * rand_distr::Distribution::<f64>::sample(&rand_distr::StandardNormal, &mut rng);
            let along: f64 = rand_distr::Distribution::sample(&rand_distr::StandardNormal, &mut rng);
            pts.push(sp.point + u * sigma_ray * along + lat);
            noise.push(PointNoise::new(c));
        }
        let mm = MeasurementModel::new(&model, &pts, Some(view), [0.005; 3], 1.0).with_point_noise(Some(&noise));
        let mut s = Scratch::default();
        mm.terms(&Pose::identity(), &mut s);
        let (mut far_ray, mut far_closest) = (0, 0);
        for (i, d) in pts.iter().enumerate() {
            let (exact, y) = exact_mahalanobis(&mesh, &view, d, &noise[i].covariance);
            assert!(s.terms[i].is_finite(), "point {i}");
            // Where the facing point nearest in noise units is hidden by a bump, the facing
            // surface is not what the sensor saw (the occlusion rule): no reference here.
            let (u, len) = ((y - view).normalize(), (y - view).norm());
            if model.shape.ray_cast(&view, &u, len).is_some_and(|t| t < len - 1e-4) {
                continue;
            }
            far_ray += usize::from(s.terms[i] > exact + 4.0);
            // The closest-point term alone, for comparison.
            let c = mesh.closest(d, &crate::geometry::MeshQuery { view: Some(&view), ..Default::default() }).unwrap();
            far_closest += usize::from(noise[i].term(&(d - c.surface_point().point)) > exact + 4.0);
        }
        assert!(far_closest >= 8, "the construction should have points across an edge: {far_closest}");
        assert!(far_ray * 20 <= far_closest, "with the ray {far_ray}, closest point alone {far_closest}");
    }

    #[test]
    fn potential_is_zero_at_truth_and_grows_with_offset() {
        let model = ObjectModel::new(Shape::Box { half: Vector3::new(0.02, 0.04, 0.05) });
        let truth = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::identity());
        // Points on the front face (normal −x), viewed from the origin side.
        let pts: Vec<_> = (0..10).map(|i| Vector3::new(0.28, -0.03 + 0.006 * i as f64, 0.05)).collect();
        let m = MeasurementModel::new(&model, &pts, Some(Vector3::new(0.0, 0.0, 0.25)), [0.005; 3], 1.0);
        let mut s = Scratch::default();
        assert!(m.potential(&truth, &mut s) < 1e-18);
        let off = pose(Vector3::new(0.305, 0.0, 0.05), UnitQuaternion::identity());
        // 5 mm = 1σ per point → potential = number of points.
        assert!((m.potential(&off, &mut s) - 10.0).abs() < 1e-9);
    }

    #[test]
    fn capped_potential_counts_every_term_up_to_the_cap_and_widens_with_the_radius() {
        let model = ObjectModel::new(Shape::Box { half: Vector3::new(0.02, 0.04, 0.05) });
        let truth = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::identity());
        // Front-face points 0, 1, …, 9 mm in front of the face (terms 0, 0.04, …, 3.24 at σ = 5
        // mm), and one false match 10 cm away.
        let mut pts: Vec<_> = (0..10).map(|i| Vector3::new(0.28 - 0.001 * i as f64, 0.0, 0.05)).collect();
        pts.push(Vector3::new(0.18, 0.0, 0.05));
        let view = Some(Vector3::new(0.0, 0.0, 0.25));
        let trimmed = MeasurementModel::new(&model, &pts, view, [0.005; 3], 0.8);
        let capped = trimmed.clone().with_cap(Some(1.5));
        assert_eq!(capped.kept(), pts.len(), "nothing is trimmed");
        let mut s = Scratch::default();
        capped.terms(&truth, &mut s);
        let terms = s.terms.clone();
        for (i, t) in terms.iter().take(10).enumerate() {
            assert!((t - (i as f64 / 5.0).powi(2)).abs() < 1e-9, "term {i}: {t}");
        }
        let want: f64 = terms.iter().map(|t| t.min(2.25)).sum();
        assert!((capped.potential(&truth, &mut s) - want).abs() < 1e-12);
        // The trimming drops the three largest (ceil(0.8 · 11) = 9 kept), the cap counts them at 2.25.
        let mut sorted = terms.clone();
        sorted.sort_by(f64::total_cmp);
        assert!((trimmed.potential(&truth, &mut s) - sorted[..9].iter().sum::<f64>()).abs() < 1e-12);
        // Widened to a radius inside the cap's distance (7.5 mm) nothing changes; beyond it the cap
        // is that radius in σ units, squared.
        assert_eq!(capped.widen_cap(0.005).cap(), Some(2.25));
        assert!((capped.widen_cap(0.05).cap().unwrap() - 100.0).abs() < 1e-9);
        assert_eq!(trimmed.widen_cap(0.05).cap(), None);
        assert!((capped.cap_distance_sq().unwrap() - 0.0075f64.powi(2)).abs() < 1e-15);
    }

    #[test]
    fn visibility_constraint_rejects_the_back_face_fit() {
        // A thin box: points measured on the front face also lie 4 cm from the back face. Shifting
        // the box forward so the points lie on its *back* face fits perfectly without visibility,
        // but not with it.
        let model = ObjectModel::new(Shape::Box { half: Vector3::new(0.02, 0.04, 0.05) });
        let pts: Vec<_> = (0..10).map(|i| Vector3::new(0.28, -0.03 + 0.006 * i as f64, 0.05)).collect();
        let back = pose(Vector3::new(0.26, 0.0, 0.05), UnitQuaternion::identity());
        let mut s = Scratch::default();
        let blind = MeasurementModel::new(&model, &pts, None, [0.005; 3], 1.0);
        let seeing = MeasurementModel::new(&model, &pts, Some(Vector3::new(0.0, 0.0, 0.25)), [0.005; 3], 1.0);
        assert!(blind.potential(&back, &mut s) < 1e-18);
        assert!(seeing.potential(&back, &mut s) > 100.0);
    }

    #[test]
    fn trimmed_sum_equals_the_sum_of_the_sorted_prefix() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for n in [1usize, 2, 5, 20, 64, 65, 200] {
            for keep in [1, n / 2 + 1, (n * 4).div_ceil(5), n] {
                let mut v: Vec<f64> = (0..n).map(|_| (rng.random_range(0..6) as f64) * rng.random::<f64>()).collect();
                // Ties: repeat a value.
                if n > 3 {
                    v[1] = v[0];
                    v[2] = v[0];
                }
                let mut sorted = v.clone();
                sorted.sort_by(f64::total_cmp);
                let want: f64 = sorted[..keep].iter().sum();
                let got = trimmed_sum(&mut v, keep);
                assert!((got - want).abs() <= 1e-12 * want.max(1.0), "n {n} keep {keep}: {got} vs {want}");
            }
        }
    }

    #[test]
    fn trimmed_sum_drops_the_largest_and_the_earliest_of_equal_ones() {
        // Bit for bit: the sum in index order of all but the `drop` largest, the earliest of equal
        // values dropped first (the order the filter's potentials were always summed in).
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
        for _ in 0..2000 {
            let n = rng.random_range(2..=64usize);
            let keep = rng.random_range((n.saturating_sub(16)).max(1)..=n);
            let v: Vec<f64> = (0..n).map(|_| (rng.random_range(0..4) as f64) * rng.random::<f64>().powi(3)).collect();
            let mut by_size: Vec<usize> = (0..n).collect();
            by_size.sort_by(|&a, &b| v[b].total_cmp(&v[a]).then(a.cmp(&b)));
            let dropped = &by_size[..n - keep];
            let want: f64 = (0..n).filter(|i| !dropped.contains(i)).map(|i| v[i]).sum();
            assert_eq!(trimmed_sum(&mut v.clone(), keep).to_bits(), want.to_bits(), "n {n} keep {keep}");
        }
    }

    #[test]
    fn without_a_viewpoint_small_meshes_use_every_triangle_of_the_facing_list() {
        // Tactile data: a small mesh is evaluated by the facing list with every triangle facing;
        // its terms equal the exact closest distances over all triangles.
        let mesh = std::sync::Arc::new(crate::geometry::mesh::blob_mesh(0.03, 6, 8));
        let model = ObjectModel::new(Shape::Mesh(mesh.clone()));
        let pts: Vec<_> = (0..20).map(|i| Vector3::new(0.3, -0.02 + 0.002 * i as f64, 0.01 * (i % 3) as f64)).collect();
        let x = pose(Vector3::new(0.32, 0.0, 0.0), UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5));
        let mut s = Scratch::default();
        let blind = MeasurementModel::new(&model, &pts, None, [0.005; 3], 1.0);
        assert!(blind.uses_facing_list(&mesh));
        blind.terms(&x, &mut s);
        for (d, t) in pts.iter().zip(&s.terms) {
            let dl = x.inverse_transform_point(&nalgebra::Point3::from(*d)).coords;
            let exact = (dl - model.closest_point(&dl).point).norm_squared() / 0.005f64.powi(2);
            assert!((t - exact).abs() <= 1e-9 * exact.max(1.0), "{t} vs {exact}");
        }
        assert!(mesh.candidate_grid_built());
    }

    #[test]
    fn each_points_own_noise_weighs_its_residual_along_itself() {
        // Points 2 mm in front of the box's front face (normal −x, the world's x): a covariance
        // of σ = 4 mm along x and 1 mm across gives (2/4)² = 0.25; turned so that its long axis
        // lies across the residual, (2/1)² = 4; an isotropic 2 mm, 1.
        let model = ObjectModel::new(Shape::Box { half: Vector3::new(0.02, 0.02, 0.05) });
        let pts = vec![Vector3::new(0.278, 0.0, 0.05)];
        let x = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::identity());
        let long_x = Matrix3::from_diagonal(&Vector3::new(16e-6, 1e-6, 1e-6));
        let long_y = Matrix3::from_diagonal(&Vector3::new(1e-6, 16e-6, 1e-6));
        for (cov, want) in [(long_x, 0.25), (long_y, 4.0), (Matrix3::identity() * 4e-6, 1.0)] {
            let noise = [PointNoise::new(cov)];
            let m = MeasurementModel::new(&model, &pts, None, [0.005; 3], 1.0).with_point_noise(Some(&noise));
            let u = m.potential(&x, &mut Scratch::default());
            assert!((u - want).abs() < 1e-9, "{cov}: {u} vs {want}");
        }
    }

    #[test]
    fn anisotropic_noise_weighs_the_world_axes() {
        // Points 5 mm in front of the box's front face (normal −x): with σx = 10 mm the term is
        // (5/10)² = 0.25 per point; with the box turned 90° about z the same world offset is along
        // the model's y axis and is still weighed by σx.
        let model = ObjectModel::new(Shape::Box { half: Vector3::new(0.02, 0.02, 0.05) });
        let pts = vec![Vector3::new(0.275, 0.0, 0.05)];
        let m = MeasurementModel::new(&model, &pts, None, [0.01, 0.005, 0.005], 1.0);
        let mut s = Scratch::default();
        for yaw in [0.0, 90.0f64] {
            let x = pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::from_euler_angles(0.0, 0.0, yaw.to_radians()));
            assert!((m.potential(&x, &mut s) - 0.25).abs() < 1e-9, "yaw {yaw}");
        }
        let iso = MeasurementModel::new(&model, &pts, None, [0.005; 3], 1.0);
        assert!(
            (iso.potential(&pose(Vector3::new(0.3, 0.0, 0.05), UnitQuaternion::identity()), &mut s) - 1.0).abs() < 1e-9
        );
    }

    #[test]
    fn tolerant_potential_lies_within_its_factor_of_the_exact_one() {
        let mesh = std::sync::Arc::new(crate::geometry::mesh::blob_mesh(0.03, 12, 16));
        let model = ObjectModel::new(Shape::Mesh(mesh));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let points: Vec<Vector3<f64>> = (0..20).map(|_| crate::math::sample_unit_ball(&mut rng) * 0.05).collect();
        let m = MeasurementModel::new(&model, &points, Some(Vector3::new(0.0, -0.4, 0.1)), [0.005; 3], 0.8);
        let tau = 0.3;
        for _ in 0..50 {
            let x = pose(
                crate::math::sample_unit_ball(&mut rng) * 0.02,
                crate::math::sample_rotation_in_ball(&mut rng, std::f64::consts::PI),
            );
            let exact = m.potential(&x, &mut Scratch::default());
            let loose = m.potential_within(&x, &mut Scratch::default(), tau);
            assert!(loose >= exact * (1.0 - 1e-12) && loose <= exact * (1.0 + tau).powi(2) * (1.0 + 1e-12));
        }
    }

    #[test]
    fn potentials_of_a_sequence_equal_pose_by_pose_evaluation_bit_for_bit() {
        // The point-major order of the tree path (and the pose-major one of the facing list)
        // must reproduce pose-by-pose evaluation with one scratch exactly, hints and tolerance
        // included: with or without the visibility constraint, isotropic or not.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        for (rings, segs) in [(30, 40), (6, 8)] {
            let model =
                ObjectModel::new(Shape::Mesh(std::sync::Arc::new(crate::geometry::mesh::blob_mesh(0.03, rings, segs))));
            let points: Vec<Vector3<f64>> = (0..20)
                .map(|_| model.shape.sample_surface(&mut rng).point + crate::math::sample_unit_ball(&mut rng) * 0.004)
                .collect();
            let poses: Vec<Pose> = (0..25)
                .map(|_| {
                    pose(
                        crate::math::sample_unit_ball(&mut rng) * 0.01,
                        crate::math::sample_rotation_in_ball(&mut rng, 0.2),
                    )
                })
                .collect();
            for view in [Some(Vector3::new(0.0, -0.4, 0.1)), None] {
                for sigma in [[0.005; 3], [0.004, 0.005, 0.006]] {
                    let m = MeasurementModel::new(&model, &points, view, sigma, 0.8);
                    for tau in [0.0, 0.1] {
                        let mut s = Scratch::default();
                        let one_by_one: Vec<f64> = poses.iter().map(|x| m.potential_within(x, &mut s, tau)).collect();
                        let batch = m.potentials_within(&poses, &mut Scratch::default(), tau);
                        assert_eq!(batch, one_by_one, "{rings}x{segs} view {view:?} sigma {sigma:?} tau {tau}");
                    }
                }
            }
            // No measurements: one (zero) potential per pose all the same.
            let m = MeasurementModel::new(&model, &[], None, [0.005; 3], 0.8);
            assert_eq!(m.potentials_within(&poses, &mut Scratch::default(), 0.0), vec![0.0; poses.len()]);
        }
    }

    #[test]
    fn trimming_ignores_the_worst_fifth() {
        let model = ObjectModel::new(Shape::Sphere { radius: 0.03 });
        let mut pts: Vec<_> = (0..8)
            .map(|i| {
                let a = i as f64 * 0.3;
                Vector3::new(0.03 * a.cos(), 0.03 * a.sin(), 0.0)
            })
            .collect();
        pts.push(Vector3::new(0.5, 0.0, 0.0));
        pts.push(Vector3::new(0.0, 0.5, 0.0));
        let m = MeasurementModel::new(&model, &pts, None, [0.005; 3], 0.8);
        let mut s = Scratch::default();
        assert_eq!(m.kept(), 8);
        assert!(m.potential(&Pose::identity(), &mut s) < 1e-18);
    }

    /// Terms of `n` residuals in σ units: a share `eps` of false matches uniform over ±L/2
    /// (L = √(2π)/κ, the 1-D density the mixture's κ stands for), the others N(0, 1).
    fn mixture_terms(n: usize, eps: f64, kappa: f64, seed: u64) -> Vec<f64> {
        use rand::Rng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let half = 0.5 * std::f64::consts::TAU.sqrt() / kappa;
        (0..n)
            .map(|_| {
                let r: f64 = if rng.random::<f64>() < eps {
                    rng.random_range(-half..half)
                } else {
                    rand_distr::Distribution::sample(&rand_distr::StandardNormal, &mut rng)
                };
                r * r
            })
            .collect()
    }

    #[test]
    fn the_mixture_estimates_the_share_of_false_matches() {
        let mix = OutlierMixture { kappa: 0.02, max_weight: 0.5 };
        for eps in [0.0, 0.05, 0.2, 0.4] {
            let mut errs = Vec::new();
            for seed in 0..40 {
                let terms = mixture_terms(1000, eps, mix.kappa, seed);
                let (w, u) = mix.profile(&terms);
                assert!((0.0..=0.5).contains(&w));
                // The profile is the potential's minimum over ε.
                for k in 0..=50 {
                    let e = k as f64 / 100.0;
                    assert!(u <= mix.potential(&terms, e) + 1e-9 * u.abs().max(1.0), "eps {eps} seed {seed} e {e}");
                }
                errs.push(w - eps);
            }
            let mean = errs.iter().sum::<f64>() / errs.len() as f64;
            let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
            // The MLE's standard error at N = 1000 is below 0.02 here; a biased estimator fails.
            assert!(mean.abs() < 0.01, "eps {eps}: mean error {mean}");
            assert!(rms < 0.03, "eps {eps}: rms error {rms}");
        }
        // Every point far off: the weight stops at its bound; none: exactly the quadratic.
        let far = vec![1e4; 50];
        assert_eq!(mix.weight(&far), 0.5);
        let near = [0.1, 0.5, 1.0, 0.2];
        assert_eq!(mix.weight(&near), 0.0);
        assert!((mix.profile(&near).1 - near.iter().sum::<f64>()).abs() < 1e-12);
        // Terms beyond exp's range are finite at any positive weight.
        assert!(mix.potential(&[1e6, 1.0], 0.1).is_finite());
        assert_eq!(mix.weight(&[]), 0.0);
    }

    #[test]
    fn the_mixture_charges_a_false_match_what_its_rate_says() {
        // One point 20σ off among 99 on the surface: with the mixture its cost is bounded by
        // −2 ln(εκ) instead of 400, and the estimated weight is about 1 %.
        let model = ObjectModel::new(Shape::Sphere { radius: 0.05 });
        let mut pts: Vec<Vector3<f64>> = (0..99)
            .map(|i| {
                let (a, b) = (i as f64 * 2.4, (i as f64 / 99.0) * std::f64::consts::PI);
                Vector3::new(b.sin() * a.cos(), b.sin() * a.sin(), b.cos()) * 0.05
            })
            .collect();
        pts.push(Vector3::new(0.05 + 0.1, 0.0, 0.0));
        let plain = MeasurementModel::new(&model, &pts, None, [0.005; 3], 1.0);
        let mixed =
            plain.clone().with_evidence(crate::estimation::scaling_series::Evidence::Mixture { max_weight: 0.5 });
        let mut s = Scratch::default();
        let x = Pose::identity();
        assert!((plain.potential(&x, &mut s) - 400.0).abs() < 1e-6);
        let mix = *mixed.mixture().unwrap();
        mixed.terms(&x, &mut s);
        let w = mix.weight(&s.terms);
        assert!((w - 0.01).abs() < 0.005, "weight {w}");
        let u = mixed.potential(&x, &mut s);
        // The false match costs −2 ln(εκ), each inlier −2 ln(1 − ε + εκ).
        let want = -2.0 * (w * mix.kappa).ln() - 2.0 * 99.0 * (1.0 - w + w * mix.kappa).ln();
        assert!((u - want).abs() < 0.1 && u < 20.0, "potential {u} vs {want}");
        // The box of the cloud is 0.2 × 0.1 × 0.1 m (each side at least the model's diameter),
        // the visible area the whole sphere's (no viewpoint).
        let kappa = std::f64::consts::TAU.sqrt() * 0.005 * 4.0 * std::f64::consts::PI * 0.0025 / (0.2 * 0.1 * 0.1);
        assert!((mix.kappa / kappa - 1.0).abs() < 0.02, "{} vs {kappa}", mix.kappa);
    }
}
