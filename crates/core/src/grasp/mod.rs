//! Grasp analysis (paper §4.1.2): the hand model and its finger-closing simulation, contacts and
//! the force-closure test — the per-pose success p(S | T_grasp, X) of Eq. 8. The candidate hand
//! poses ([`candidates`]) and their Eq. 7 ranking over a particle set ([`ranking`]) build on it.

pub mod candidates;
pub mod force_closure;
pub mod hand;
pub mod ranking;
pub mod replay;

pub use candidates::{candidate_poses, Candidate, HandFrame};
pub use force_closure::{
    contact_wrenches, force_closure, force_closure_with, Contact, ForceClosure, ForceClosureParams,
};
pub use hand::{Finger, FingerContact, GraspOutcome, HandModel, HandParams};
pub use ranking::{first_single_pose_grasp, rank_grasps, rank_grasps_ctl, GraspParams, GraspReport, GraspSetup};
pub use replay::GraspReplay;
