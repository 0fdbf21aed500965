//! Pose estimation: the measurement model (paper Eq. 4–6), the Scaling Series annealed particle
//! filter (Alg. 2, Appendix A) and the ICP baseline (§5.2).

pub mod icp;
pub mod measurement;
pub mod refine;
pub mod scaling_series;
pub mod sets;

pub use icp::{icp, IcpParams, IcpResult, IcpVariant};
pub use measurement::MeasurementModel;
pub use scaling_series::{scaling_series, Estimate, EstimationError, IterationStats, Particle, ScalingSeriesParams};
pub use sets::{MeasurementSet, SensorNoise};
