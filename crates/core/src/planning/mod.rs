//! Reaching motion (paper §4.2): the configuration-space cost of Eq. 10 over exact robot–shape
//! distances, the bidirectional T-RRT that explores it, the RRT-Connect baseline, path
//! post-processing and the planning stage that joins them to the chosen grasp.

pub mod bi_trrt;
pub mod cost;
pub mod path;
pub mod reach;
pub mod self_collision;

pub use bi_trrt::{Algorithm, Search, SearchParams, SearchResult};
pub use cost::{CostField, CostParams, Distances};
pub use reach::{
    check_approach, choose_grasp, choose_in_order, plan_ranked, plan_ranked_ctl, plan_reach, ranked, PassedOver,
    PathReport, PlanningParams, PlanningReport,
};
