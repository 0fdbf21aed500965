//! Reaching motion (paper §4.2). So far: the configuration-space cost field of Eq. 10 and the
//! collision test it implies; the bidirectional T-RRT that explores it is the next step.

pub mod cost;

pub use cost::{CostField, CostParams, Distances};
