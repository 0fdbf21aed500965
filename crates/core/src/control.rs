//! Progress and cancellation of a running stage.
//!
//! How it works: a [`Control`] is a cheap handle (two `Arc`s) shared by whoever starts a stage and
//! the stage itself. The stage reports a fraction of its work done and a short label through
//! [`Control::progress`], and polls [`Control::cancelled`] — an atomic load — at its natural
//! steps: each Scaling Series neighbourhood and iteration, each grasp candidate, each T-RRT
//! iteration. A cancelled stage returns [`Cancelled`] (wrapped in its module's error) without an
//! artifact; the caller keeps whatever earlier stages produced.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A progress report: the stage running, the fraction of its work done, in [0, 1], and a short
/// label.
pub type ProgressFn = dyn Fn(&str, f64, &str) + Send + Sync;

/// Progress sink and cancellation flag of one run.
#[derive(Clone, Default)]
pub struct Control {
    cancel: Arc<AtomicBool>,
    progress: Option<Arc<ProgressFn>>,
    stage: Arc<std::sync::Mutex<&'static str>>,
}

impl std::fmt::Debug for Control {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Control").field("cancelled", &self.cancelled()).finish()
    }
}

impl Control {
    /// A control that reports progress to `f` (stage name, fraction, label).
    pub fn with_progress(f: impl Fn(&str, f64, &str) + Send + Sync + 'static) -> Self {
        Self { progress: Some(Arc::new(f)), ..Default::default() }
    }

    /// Marks the start of stage `name`: later reports are that stage's.
    pub fn enter(&self, name: &'static str) {
        if let Ok(mut s) = self.stage.lock() {
            *s = name;
        }
        self.progress(0.0, "started");
    }

    /// Asks the running stage to stop.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Clears a cancellation (before the next run).
    pub fn reset(&self) {
        self.cancel.store(false, Ordering::Relaxed);
    }

    /// Whether a cancellation was asked for.
    #[inline]
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// `Err(Cancelled)` once a cancellation was asked for.
    #[inline]
    pub fn check(&self) -> Result<(), Cancelled> {
        if self.cancelled() {
            Err(Cancelled)
        } else {
            Ok(())
        }
    }

    /// Reports progress (a no-op without a sink).
    pub fn progress(&self, fraction: f64, label: &str) {
        if let Some(p) = &self.progress {
            let stage = self.stage.lock().map(|s| *s).unwrap_or("");
            p(stage, fraction.clamp(0.0, 1.0), label);
        }
    }
}

/// The stage stopped because it was asked to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("cancelled")]
pub struct Cancelled;

/// Why a stage that takes parameters and can be cancelled did not finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StageFailure {
    #[error(transparent)]
    Param(#[from] crate::params::ParamError),
    #[error("cancelled")]
    Cancelled,
}

impl From<Cancelled> for StageFailure {
    fn from(_: Cancelled) -> Self {
        StageFailure::Cancelled
    }
}
