//! The filter's parameters (`[filter]`): the paper's defaults (Appendix A) and their ranges.

use crate::math::Delta;
use crate::params::{count_in_range, in_range_open_low, ParamError};
use serde::{Deserialize, Serialize};

/// Scaling Series parameters (`[filter]` in a scene). Defaults are the paper's (Appendix A).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScalingSeriesParams {
    /// Number of iterations N.
    pub iterations: usize,
    /// Particles sampled per δ-neighbourhood M.
    pub particles_per_neighbourhood: usize,
    /// Position radius of V₀ (m): √3 × 0.1 m.
    pub initial_radius_m: f64,
    /// Orientation radius of V₀ (degrees): 180 = every orientation.
    pub initial_radius_deg: f64,
    /// Terminal position radius δ*,pos (m): √3 × 1 mm.
    pub final_radius_m: f64,
    /// Terminal orientation radius δ*,rot (degrees): 0.1°.
    pub final_radius_deg: f64,
    /// Sensor noise standard deviation per world axis (m), the diagonal of C^{1/2}: the noise of
    /// every point with `noise_model = "common"`, and of the points whose sensor gives no
    /// covariance (plain cloud files, touch) otherwise.
    pub noise_sigma_m: [f64; 3],
    /// Which noise Eq. 5 weighs each point with: `sensor` — its own covariance where the
    /// measurement set gives one (a stereo point's pixel noise through the triangulation, long
    /// along its viewing ray; a PLY's `cov_*`), `noise_sigma_m` where it gives none; `common` —
    /// `noise_sigma_m` for every point, whatever the sensor (the paper's single C).
    pub noise_model: NoiseChoice,
    /// Fraction of the measurements kept by the trimmed likelihood (the paper's 80 %).
    pub inlier_fraction: f64,
    /// Instead of the trimming: every measurement's term eᵀC⁻¹e capped at this many σ, squared
    /// (a truncated quadratic; `inlier_fraction` is then not used). An outlier costs the same
    /// under every hypothesis while no measurement is dropped for free, so evidence held by
    /// fewer points than the trimming drops (a fifth) still weighs — e.g. a clean dense cloud
    /// whose few points on a second face tell the object's depth. `None`: the paper's trimming.
    pub outlier_cap_sigma: Option<f64>,
    /// Visible-surface constraint of Eq. 4 (off e.g. for tactile data).
    pub visibility: bool,
    /// Most neighbourhoods kept by pruning at each iteration (bounds the cost).
    pub max_neighbourhoods: usize,
    /// Clouds larger than this are reduced by farthest-point sampling.
    pub max_points: usize,
    /// Keep the orientation radius for the next iteration when pruning saturates at
    /// `max_neighbourhoods` and most kept centres have no other within the next orientation
    /// radius, so that a posterior wider than the cap can tile keeps its width instead of
    /// collapsing (see the module docs).
    pub hold_when_scattered: bool,
    /// η of the mesh distance tolerance: iteration n computes mesh distances within a factor
    /// (1 + τₙ) of exact, τₙ = min(0.5, η·Tₙ / U_ref) with U_ref the best potential of the
    /// previous iteration (at least 1), exact below τ = 0.002 and in the first and final
    /// weighting. A particle's log-weight then moves by at most about η·U/U_ref. 0: always
    /// exact. Analytic shapes are always exact.
    pub distance_tolerance: f64,
    /// k₀: the iterations weigh only the first k₀ of the N measurements (farthest-point order),
    /// the number the temperature schedule is made for; all N weigh the final particle set at
    /// T = 1. 0: all N in every iteration (see the module docs).
    pub search_points: usize,
    /// Mode search before the final cover and polish of the most likely particle (see
    /// [`super::refine`]). Default (`None`): on without the visibility constraint — tactile
    /// points on every side determine the pose, so the likelihood's mode is well defined — and
    /// off with it, where a partial view leaves the likelihood flat along the face (the paper's
    /// Fig. 2) and its mode means little.
    pub refine_mode: Option<bool>,
    /// Centre of V₀ (world, m); default: the cloud's barycentre.
    pub initial_position: Option<[f64; 3]>,
    /// Tie the schedule to the noise: with σ (the smallest of `noise_sigma_m`) below the paper's
    /// 5 mm, the terminal radii are scaled by σ / 5 mm and iterations are added at the same
    /// shrink rate, so that the annealed likelihood keeps the width the paper's schedule gives it
    /// at every radius and reaches T = 1 at the resolution σ asks for (see the module docs).
    /// Off: the paper's fixed schedule whatever σ.
    pub noise_schedule: bool,
    /// Polish the most likely particle on every measurement of the cloud (up to
    /// [`EVIDENCE_POINTS`], farthest-point reduced beyond): Gauss–Newton descent on the evidence
    /// likelihood (`evidence_mixture`, or `evidence_cap_sigma`) over those points (not only the `max_points` the
    /// particles are weighed with), from the best particles of distinct basins of the final set
    /// and from the best modes the search reached; the best result becomes the most likely pose
    /// when it explains the cloud better. A dense cloud's mode is then as precise as its points
    /// allow, while the particle set keeps the conservative spread of the reduced cloud.
    pub polish_all_points: bool,
    /// The evidence likelihood that chooses the most likely pose among the modes reached and
    /// polishes it (with `polish_all_points`): every measurement counts, its term capped at this
    /// many σ, squared — a truncated quadratic. The search itself keeps the trimming, whose
    /// landscape it can follow from far off; the trimming drops a fifth of the points for free
    /// under every hypothesis, so a wrong basin that explains four fifths of the cloud can beat
    /// the truth on it, which the capped terms do not allow. Chosen on the tuning set (2.5, 3.5,
    /// 5 and 8: 38, 37, 36 and 45 search misses of 160). 0: the search's own likelihood.
    /// Ignored with `outlier_cap_sigma`, whose cap then serves both, and with
    /// `evidence_mixture`, whose mixture replaces the cap.
    pub evidence_cap_sigma: f64,
    /// The evidence likelihood as a Gaussian + uniform-outlier mixture instead of capped terms:
    /// a measurement is a visible-surface point moved by its noise, or with probability ε a
    /// false match spread uniformly over the region the cloud spans; ε is estimated with each
    /// pose (at most `max_outlier_weight`) and reported with the estimate. A clean cloud's every
    /// point then weighs fully, and a cloud with false matches pays for them what their rate
    /// says, not a fixed cap. Chosen on the tuning set (`docs/heldout.md`, fifth round: 21
    /// search misses of 160 against the cap's 23, 3 confident wrong answers against 5). Off:
    /// terms capped at `evidence_cap_sigma`. Not used when
    /// `evidence_cap_sigma` is 0 (the search's own likelihood) or `outlier_cap_sigma` is set.
    pub evidence_mixture: bool,
    /// The largest outlier weight ε the evidence mixture may estimate (a share of the
    /// measurements), in (0, 0.5]: beyond half, "outliers" would be the cloud's main part.
    pub max_outlier_weight: f64,
    /// Weigh the final particle set at T = ρ² instead of 1, ρ the fit ratio at the most likely
    /// pose (the kept residuals' RMS over the noise model's, as the fit test computes it),
    /// clamped to [1, 3]: when the residuals say the noise is larger than the sensor's model
    /// claims, the distribution widens by that factor (σ → ρσ; a plug-in estimate of an unknown
    /// noise scale); it never narrows. Beyond 3 the verdict is `no_fit` anyway.
    pub scale_noise_to_fit: bool,
    /// Starts of the global check before the final cover: the search's best centre turned by
    /// the 24 rotations of a cube (flips and quarter turns) about the object's own centre and,
    /// from the 25th start, about the cloud's barycentre, then (beyond 48) by rotations spread
    /// evenly over SO(3) about the object's centre (a super-Fibonacci spiral); each is descended
    /// to a mode of the final likelihood, and the modes that can carry weight join the final
    /// cover, so that a basin the search never visited still gets its weight at T = 1 and a
    /// chance to be the most likely pose. Refining a finished estimate with a further view uses
    /// the first 48 only. Chosen on the tuning set (`docs/heldout.md`, fourth round: 48, 100, 200
    /// and 400 starts gave 32, 28, 23 and 27 search misses of 160). 0: off.
    pub global_starts: usize,
}

/// How the evidence likelihood treats the measurements (see [`ScalingSeriesParams::evidence`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Evidence {
    /// The search's trimmed likelihood (`inlier_fraction`).
    Trimmed,
    /// Every term capped at this many σ, squared.
    Capped(f64),
    /// The Gaussian + uniform-outlier mixture, its weight estimated up to `max_weight`.
    Mixture { max_weight: f64 },
}

/// Which noise the filter weighs each point with (`filter.noise_model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseChoice {
    /// Each point's own covariance where its measurement set gives one, `noise_sigma_m` elsewhere.
    #[default]
    Sensor,
    /// `noise_sigma_m` for every point (the paper).
    Common,
}

/// The most measurements the polish on every point and the evidence likelihood weigh; larger
/// clouds are reduced to these by farthest-point sampling.
pub const EVIDENCE_POINTS: usize = 10_000;

/// The smallest noise standard deviation accepted (m): 1 µm.
pub const MIN_SIGMA_M: f64 = 1e-6;

/// The noise the paper's schedule is made for (m): σ = 5 mm with δ* = √3 mm.
pub const SCHEDULE_SIGMA_M: f64 = 0.005;

impl Default for ScalingSeriesParams {
    fn default() -> Self {
        Self {
            iterations: 35,
            particles_per_neighbourhood: 15,
            initial_radius_m: 3f64.sqrt() * 0.1,
            initial_radius_deg: 180.0,
            final_radius_m: 3f64.sqrt() * 0.001,
            final_radius_deg: 0.1,
            noise_sigma_m: [0.005; 3],
            noise_model: NoiseChoice::Sensor,
            inlier_fraction: 0.8,
            outlier_cap_sigma: None,
            visibility: true,
            max_neighbourhoods: 150,
            max_points: 64,
            hold_when_scattered: true,
            distance_tolerance: 0.05,
            search_points: 20,
            refine_mode: None,
            initial_position: None,
            noise_schedule: true,
            polish_all_points: true,
            evidence_cap_sigma: 5.0,
            evidence_mixture: true,
            max_outlier_weight: 0.5,
            scale_noise_to_fit: true,
            global_starts: 200,
        }
    }
}

impl ScalingSeriesParams {
    /// The paper's filter (`preset = "paper"`): σ = 5 mm for every point (the common noise,
    /// whatever the sensor says), 80 % trimming and the fixed schedule
    /// of Appendix A, without the noise-tied schedule, the evidence likelihood, the polish on
    /// every point, the global check and the noise scaled to the fit. The cost controls that the bundled scenes' claims were
    /// measured with stay (`max_points`, `search_points`, `distance_tolerance`,
    /// `hold_when_scattered`).
    pub fn paper() -> Self {
        Self {
            noise_model: NoiseChoice::Common,
            noise_schedule: false,
            polish_all_points: false,
            evidence_cap_sigma: 0.0,
            global_starts: 0,
            scale_noise_to_fit: false,
            ..Self::default()
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        count_in_range("filter.iterations", self.iterations, 1, 1000)?;
        count_in_range("filter.particles_per_neighbourhood", self.particles_per_neighbourhood, 1, 10_000)?;
        in_range_open_low("filter.initial_radius_m", self.initial_radius_m, 0.0, 10.0)?;
        in_range_open_low("filter.initial_radius_deg", self.initial_radius_deg, 0.0, 180.0)?;
        in_range_open_low("filter.final_radius_m", self.final_radius_m, 0.0, self.initial_radius_m)?;
        in_range_open_low("filter.final_radius_deg", self.final_radius_deg, 0.0, self.initial_radius_deg)?;
        for (k, s) in self.noise_sigma_m.iter().enumerate() {
            crate::params::in_range(&format!("filter.noise_sigma_m[{k}]"), *s, MIN_SIGMA_M, 1.0)?;
        }
        in_range_open_low("filter.inlier_fraction", self.inlier_fraction, 0.0, 1.0)?;
        if let Some(c) = self.outlier_cap_sigma {
            in_range_open_low("filter.outlier_cap_sigma", c, 0.0, 100.0)?;
        }
        if self.evidence_cap_sigma != 0.0 {
            crate::params::in_range("filter.evidence_cap_sigma", self.evidence_cap_sigma, 1.0, 100.0).map_err(
                |_| {
                    ParamError::new(
                        "filter.evidence_cap_sigma",
                        crate::params::number(self.evidence_cap_sigma),
                        "0 (the search's own likelihood) or a number in [1, 100]",
                    )
                },
            )?;
        }
        in_range_open_low("filter.max_outlier_weight", self.max_outlier_weight, 0.0, 0.5)?;
        crate::params::in_range("filter.distance_tolerance", self.distance_tolerance, 0.0, 1.0)?;
        count_in_range("filter.max_neighbourhoods", self.max_neighbourhoods, 1, 1_000_000)?;
        count_in_range("filter.max_points", self.max_points, 3, 10_000_000)?;
        if self.global_starts > 10_000 {
            return Err(ParamError::new("filter.global_starts", self.global_starts, "an integer in [0, 10000]")
                .with_range(0.0, 10000.0));
        }
        if self.search_points != 0 && !(3..=10_000_000).contains(&self.search_points) {
            return Err(ParamError::new(
                "filter.search_points",
                self.search_points,
                "0 (off) or an integer in [3, 10000000]",
            ));
        }
        if let Some(p) = self.initial_position {
            crate::params::finite_vec("filter.initial_position", &p)?;
        }
        Ok(())
    }

    /// The search's own likelihood: terms capped at `outlier_cap_sigma` when set, else trimmed.
    pub fn search_likelihood(&self) -> Evidence {
        self.outlier_cap_sigma.map_or(Evidence::Trimmed, Evidence::Capped)
    }

    /// The evidence likelihood: `outlier_cap_sigma`'s cap when set (it then serves the search
    /// and the evidence), the search's own trimmed likelihood when `evidence_cap_sigma` is 0,
    /// else the outlier mixture (`evidence_mixture`) or the terms capped at
    /// `evidence_cap_sigma`.
    pub fn evidence(&self) -> Evidence {
        if self.outlier_cap_sigma.is_some() || self.evidence_cap_sigma <= 0.0 {
            self.search_likelihood()
        } else if self.evidence_mixture {
            Evidence::Mixture { max_weight: self.max_outlier_weight }
        } else {
            Evidence::Capped(self.evidence_cap_sigma)
        }
    }

    /// Whether the mode search and polish run (`refine_mode`, or its default).
    pub fn refines(&self) -> bool {
        self.refine_mode.unwrap_or(!self.visibility)
    }

    /// The schedule the filter runs (see `noise_schedule`): these parameters with the terminal
    /// radii scaled by s = σ / 5 mm and N·ln(1/s)/ln(δ₀/δ*) iterations added when s < 1; the
    /// parameters themselves otherwise.
    pub fn tied_to_noise(&self) -> Self {
        let sigma = self.noise_sigma_m.iter().copied().fold(f64::INFINITY, f64::min);
        let s = sigma / SCHEDULE_SIGMA_M;
        if !self.noise_schedule || s.is_nan() || s >= 1.0 || s <= 0.0 {
            return self.clone();
        }
        let mut p = self.clone();
        let span = (self.initial_radius_m / self.final_radius_m).ln().max(1e-9);
        p.iterations = self.iterations + (self.iterations as f64 * (1.0 / s).ln() / span).ceil() as usize;
        p.final_radius_m = self.final_radius_m * s;
        p.final_radius_deg = self.final_radius_deg * s;
        p
    }

    /// The schedule level whose orientation radius is closest to `rot` (radians), in [0, N].
    pub(super) fn rotation_level(&self, rot: f64) -> usize {
        self.level(rot, self.initial_radius_deg.to_radians(), self.final_radius_deg.to_radians())
    }

    /// The schedule level whose position radius is closest to `pos` (m), in [0, N].
    pub(super) fn position_level(&self, pos: f64) -> usize {
        self.level(pos, self.initial_radius_m, self.final_radius_m)
    }

    /// The level n in [0, N] where r₀·(r₁/r₀)^(n/N) is closest to `r` (logarithmically).
    fn level(&self, r: f64, r0: f64, r1: f64) -> usize {
        let level = self.iterations as f64 * (r / r0).ln() / (r1 / r0).ln();
        if level.is_finite() {
            (level.round().max(0.0) as usize).min(self.iterations)
        } else {
            self.iterations
        }
    }

    pub(super) fn delta(&self, n: usize) -> Delta {
        let s = n as f64 / self.iterations as f64;
        let d0 = Delta { pos: self.initial_radius_m, rot: self.initial_radius_deg.to_radians() };
        let d1 = Delta { pos: self.final_radius_m, rot: self.final_radius_deg.to_radians() };
        Delta { pos: d0.pos * (d1.pos / d0.pos).powf(s), rot: d0.rot * (d1.rot / d0.rot).powf(s) }
    }
}
