//! Grasp analysis (paper §4.1.2): contacts and the force-closure test of a grasp.
//!
//! The hand model, finger closing, candidate hand poses and the Eq. 7 score build on this (see the
//! open issue on grasp ranking).

pub mod force_closure;

pub use force_closure::{contact_wrenches, force_closure, Contact, ForceClosure, ForceClosureParams};
