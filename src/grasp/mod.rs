//! Grasp analysis (paper §4.1.2): the hand model and its finger-closing simulation, contacts and
//! the force-closure test — the per-pose success p(S | T_grasp, X) of Eq. 8. Candidate hand poses
//! and the Eq. 7 score build on this (see the open issue on grasp ranking).

pub mod candidates;
pub mod force_closure;
pub mod hand;
pub mod ranking;

pub use candidates::{candidate_poses, Candidate, HandFrame};
pub use force_closure::{contact_wrenches, force_closure, Contact, ForceClosure, ForceClosureParams};
pub use hand::{Finger, FingerContact, GraspOutcome, HandModel, HandParams};
pub use ranking::{rank_grasps, rank_grasps_ctl, GraspParams, GraspReport, GraspSetup};
