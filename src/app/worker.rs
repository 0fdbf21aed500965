//! The workbench's worker thread: runs the stage graph off the UI thread.
//!
//! How it works: the UI sends a [`Job`] — a copy of its [`RunState`] (pointers only) with the
//! stages to recompute already invalidated — and the worker runs the missing stages in order on
//! that copy, sending the whole state back after each stage ([`Update::Stage`]) so that an
//! artifact appears as soon as it exists while later stages continue. Progress goes to a shared
//! [`Progress`] and the UI is woken to repaint it. A cancel (the job's [`Control`]) or a failed
//! stage ends the job; the artifacts already sent stay valid.

use crate::control::Control;
use crate::pipeline::{RunState, Stage};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// What the running stage reported last.
#[derive(Debug, Clone, Default)]
pub struct Progress {
    pub stage: String,
    pub fraction: f64,
    pub label: String,
}

/// A run to do.
pub struct Job {
    pub state: RunState,
    pub control: Control,
    /// Identifies the job in its updates.
    pub id: u64,
}

/// What the worker sends back.
pub enum Update {
    /// `stage` finished; the state holds its artifact and those before it.
    Stage { id: u64, stage: Stage, state: Box<RunState>, ms: f64 },
    /// Every stage is computed.
    Done { id: u64 },
    /// The job was cancelled during `stage`.
    Cancelled { id: u64, stage: Stage },
    /// `stage` failed with `message`.
    Failed { id: u64, stage: Stage, message: String },
}

/// The worker thread and its channels.
pub struct Worker {
    jobs: Sender<Job>,
    pub updates: Receiver<Update>,
    pub progress: Arc<Mutex<Progress>>,
}

impl Worker {
    /// Starts the thread; `wake` is called after each update and progress report (the UI's
    /// repaint request).
    pub fn start(wake: impl Fn() + Send + Sync + 'static) -> Self {
        let (jobs, rx) = channel::<Job>();
        let (tx, updates) = channel();
        let progress = Arc::new(Mutex::new(Progress::default()));
        let wake = Arc::new(wake);
        std::thread::Builder::new()
            .name("posegrasp-worker".into())
            .spawn(move || {
                while let Ok(job) = rx.recv() {
                    run_job(job, &tx, &*wake);
                }
            })
            .expect("the worker thread starts");
        Self { jobs, updates, progress }
    }

    /// Starts `state`'s missing stages under `control`; its progress goes to [`Worker::progress`].
    pub fn submit(&self, state: RunState, id: u64, control: &Control) {
        // Until the worker's first report, the progress is the new run's, not the last one's.
        if let (Ok(mut p), Some(first)) = (self.progress.lock(), Stage::ALL.into_iter().find(|s| !state.has(*s))) {
            *p = Progress { stage: first.name().to_string(), fraction: 0.0, label: "queued".into() };
        }
        let _ = self.jobs.send(Job { state, control: control.clone(), id });
    }

    /// A control whose reports go to this worker's progress and wake the UI.
    pub fn control(&self, wake: impl Fn() + Send + Sync + 'static) -> Control {
        let progress = self.progress.clone();
        let last = Mutex::new(Instant::now());
        Control::with_progress(move |stage, fraction, label| {
            if let Ok(mut p) = progress.lock() {
                *p = Progress { stage: stage.to_string(), fraction, label: label.to_string() };
            }
            // At most ~30 repaints a second from progress alone.
            if let Ok(mut t) = last.lock() {
                if t.elapsed().as_millis() >= 30 || fraction == 0.0 {
                    *t = Instant::now();
                    wake();
                }
            }
        })
    }
}

fn run_job(job: Job, tx: &Sender<Update>, wake: &(dyn Fn() + Send + Sync)) {
    let Job { mut state, control, id } = job;
    for stage in Stage::ALL {
        if state.has(stage) {
            continue;
        }
        let t = Instant::now();
        match state.run_until(stage, &control) {
            Ok(()) => {
                let ms = t.elapsed().as_secs_f64() * 1e3;
                let _ = tx.send(Update::Stage { id, stage, state: Box::new(state.clone()), ms });
            }
            Err(e) if e.is_cancelled() => {
                let _ = tx.send(Update::Cancelled { id, stage });
                wake();
                return;
            }
            Err(e) => {
                let _ = tx.send(Update::Failed { id, stage, message: e.to_string() });
                wake();
                return;
            }
        }
        wake();
    }
    let _ = tx.send(Update::Done { id });
    wake();
}
