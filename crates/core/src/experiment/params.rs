//! What an experiment varies, the strategies it compares, and its parameters (`--config`, `--set experiment.…`).

use crate::params::{count_in_range, in_range, ParamError};
use serde::{Deserialize, Serialize};

/// What a trial draws at random beyond the sensor's own noise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Vary {
    /// The true pose within the box and yaw range.
    Pose,
    /// The sensor's pixel noise within `pixel_noise_px`.
    Noise,
    /// The number of points among `points`.
    Points,
    /// The outlier fraction within `outlier_fraction`.
    Outliers,
    /// Camera extrinsic and robot base errors with `camera_error` and `base_error`.
    Calibration,
}

impl Vary {
    pub const ALL: [Vary; 5] = [Vary::Pose, Vary::Noise, Vary::Points, Vary::Outliers, Vary::Calibration];

    pub fn name(self) -> &'static str {
        match self {
            Vary::Pose => "pose",
            Vary::Noise => "noise",
            Vary::Points => "points",
            Vary::Outliers => "outliers",
            Vary::Calibration => "calibration",
        }
    }

    /// Parses `pose,noise,…` (empty: nothing varies).
    pub fn parse_list(s: &str) -> Result<Vec<Vary>, ParamError> {
        let mut out = Vec::new();
        for t in s.split(',').map(str::trim).filter(|t| !t.is_empty()) {
            let v = Vary::ALL
                .into_iter()
                .find(|v| v.name() == t)
                .ok_or_else(|| ParamError::new("experiment.vary", t, "pose, noise, points, outliers or calibration"))?;
            if !out.contains(&v) {
                out.push(v);
            }
        }
        out.sort();
        Ok(out)
    }
}

/// How a grasp is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    /// Eq. 7 over the particle set (posegrasp's choice).
    Distribution,
    /// The most likely particle alone.
    MostLikely,
    /// The point-to-plane ICP pose.
    IcpPointToPlane,
    /// The point-to-point ICP pose.
    IcpPointToPoint,
    /// The true pose (the ceiling).
    Oracle,
    /// `distribution`, but when the verdict is "observe again" the best-scored next view is
    /// taken first (the rig moved, simulated at the truth), the distribution refined, the grasps
    /// re-ranked.
    DistributionNbv,
    /// The control of `distribution_nbv`: a view drawn at random from the same scored candidates
    /// (among the usable ones) instead of the best.
    DistributionRandomView,
    /// Point-to-plane ICP on both clouds: the first view and `distribution_nbv`'s best view
    /// (taken whatever the verdict), the fair single-estimate peer.
    IcpTwoViews,
    /// `distribution`, and after a failed grasp the contacts it made join the distribution as a
    /// touch measurement (`grasp.hand.touch_noise_m`), which is refined and re-ranked, and the
    /// new best grasp is executed.
    TouchRegrasp,
    /// The control of `touch_regrasp`: after a failed grasp, the next grasp of the same ranking,
    /// without re-estimating.
    BlindRegrasp,
}

impl Strategy {
    pub const ALL: [Strategy; 10] = [
        Strategy::Distribution,
        Strategy::MostLikely,
        Strategy::IcpPointToPlane,
        Strategy::IcpPointToPoint,
        Strategy::Oracle,
        Strategy::DistributionNbv,
        Strategy::DistributionRandomView,
        Strategy::IcpTwoViews,
        Strategy::TouchRegrasp,
        Strategy::BlindRegrasp,
    ];

    /// The strategies of one view (every trial runs them).
    pub const ONE_VIEW: [Strategy; 5] = [
        Strategy::Distribution,
        Strategy::MostLikely,
        Strategy::IcpPointToPlane,
        Strategy::IcpPointToPoint,
        Strategy::Oracle,
    ];

    /// The strategies that take a second view (with `experiment.views`).
    pub const TWO_VIEWS: [Strategy; 3] =
        [Strategy::DistributionNbv, Strategy::DistributionRandomView, Strategy::IcpTwoViews];

    pub fn name(self) -> &'static str {
        match self {
            Strategy::Distribution => "distribution",
            Strategy::MostLikely => "most_likely",
            Strategy::IcpPointToPlane => "icp_point_to_plane",
            Strategy::IcpPointToPoint => "icp_point_to_point",
            Strategy::Oracle => "oracle",
            Strategy::DistributionNbv => "distribution_nbv",
            Strategy::DistributionRandomView => "distribution_random_view",
            Strategy::IcpTwoViews => "icp_two_views",
            Strategy::TouchRegrasp => "touch_regrasp",
            Strategy::BlindRegrasp => "blind_regrasp",
        }
    }
}

/// The experiment's parameters (written into every output, compared when slices are merged).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExperimentParams {
    /// Number of trials N of the whole experiment.
    pub trials: usize,
    /// What varies from trial to trial (besides the sensor noise itself).
    pub vary: Vec<Vary>,
    /// Half sides of the box the true position moves in (world, m).
    pub position_box_m: [f64; 3],
    /// The yaw about the vertical is uniform in ± this (degrees).
    pub yaw_range_deg: f64,
    /// Range of the sensor's pixel noise σ (pixels) when `noise` varies.
    pub pixel_noise_px: [f64; 2],
    /// Point counts drawn from when `points` varies.
    pub points: Vec<usize>,
    /// Range of the outlier fraction when `outliers` varies.
    pub outlier_fraction: [f64; 2],
    /// Camera extrinsic error: σ of each translation component (m) and of each rotation-vector
    /// component (degrees), when `calibration` varies.
    pub camera_error: [f64; 2],
    /// Robot base (encoder / hand–eye) error, likewise.
    pub base_error: [f64; 2],
    /// Cloud sizes of the ICP sweep.
    pub icp_points: Vec<usize>,
    /// An ICP pose farther than these from the truth is a failure (m, degrees).
    pub icp_failure_m: f64,
    pub icp_failure_deg: f64,
    /// Plan the reach (T-RRT and RRT-Connect) and check both paths against the true object.
    pub planning: bool,
    /// Also run the strategies that take a second view (`distribution_nbv`,
    /// `distribution_random_view`, `icp_two_views`; the scene's `[nbv]` candidates).
    pub views: bool,
    /// Also run the strategies that grasp again after a failure (`touch_regrasp`,
    /// `blind_regrasp`).
    pub touch: bool,
}

impl Default for ExperimentParams {
    fn default() -> Self {
        Self {
            trials: 100,
            vary: vec![Vary::Pose],
            position_box_m: [0.02, 0.02, 0.0],
            yaw_range_deg: 20.0,
            pixel_noise_px: [0.25, 1.5],
            points: vec![8, 20, 40, 100],
            outlier_fraction: [0.0, 0.2],
            camera_error: [0.003, 0.5],
            base_error: [0.005, 1.0],
            icp_points: vec![8, 20, 40, 100],
            icp_failure_m: 0.01,
            icp_failure_deg: 10.0,
            planning: true,
            views: false,
            touch: false,
        }
    }
}

impl ExperimentParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        count_in_range("experiment.trials", self.trials, 1, 10_000_000)?;
        for (k, v) in self.position_box_m.iter().enumerate() {
            in_range(&format!("experiment.position_box_m[{k}]"), *v, 0.0, 1.0)?;
        }
        in_range("experiment.yaw_range_deg", self.yaw_range_deg, 0.0, 180.0)?;
        in_range("experiment.pixel_noise_px[0]", self.pixel_noise_px[0], 0.0, 20.0)?;
        in_range("experiment.pixel_noise_px[1]", self.pixel_noise_px[1], self.pixel_noise_px[0], 20.0)?;
        in_range("experiment.outlier_fraction[0]", self.outlier_fraction[0], 0.0, 0.5)?;
        in_range("experiment.outlier_fraction[1]", self.outlier_fraction[1], self.outlier_fraction[0], 0.5)?;
        if self.points.is_empty() {
            return Err(ParamError::new("experiment.points", "[]", "at least one point count"));
        }
        for &n in self.points.iter().chain(&self.icp_points) {
            count_in_range("experiment.points", n, 3, 1_000_000)?;
        }
        in_range("experiment.camera_error[0]", self.camera_error[0], 0.0, 0.1)?;
        in_range("experiment.camera_error[1]", self.camera_error[1], 0.0, 20.0)?;
        in_range("experiment.base_error[0]", self.base_error[0], 0.0, 0.1)?;
        in_range("experiment.base_error[1]", self.base_error[1], 0.0, 20.0)?;
        in_range("experiment.icp_failure_m", self.icp_failure_m, 0.0, 1.0)?;
        in_range("experiment.icp_failure_deg", self.icp_failure_deg, 0.0, 180.0)?;
        Ok(())
    }

    pub(super) fn varies(&self, v: Vary) -> bool {
        self.vary.contains(&v)
    }
}
