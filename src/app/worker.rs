//! The workbench's worker thread: runs the stage graph off the UI thread.
//!
//! How it works: the UI sends a [`Job`] — a copy of its [`RunState`] (pointers only) with the
//! stages to recompute already invalidated — and the worker runs the missing stages in order on
//! that copy, sending the whole state back after each stage ([`Update::Stage`]) so that an
//! artifact appears as soon as it exists while later stages continue. Progress goes to a shared
//! [`Progress`] and the UI is woken to repaint it. A cancel (the job's [`Control`]) or a failed
//! stage ends the job; the artifacts already sent stay valid. The stages run on the worker's own
//! thread pool at a lower scheduling priority than the UI ([`lower_priority`]): on a machine
//! with few cores the window keeps drawing while a stage uses them all (results do not depend
//! on the pool). Scoring the candidate views ([`Task::ScoreViews`]) runs there the same way, one
//! job at a time with the stages, and can be cancelled likewise; so does measuring a view the UI
//! has added to the scene ([`Task::MeasureView`]), whose state the UI adopts with its first
//! update.

use crate::control::Control;
use crate::pipeline::{RunState, Stage};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Lowers the calling thread's scheduling priority (nice +10 on Linux; elsewhere nothing).
pub fn lower_priority() {
    #[cfg(target_os = "linux")]
    // SAFETY: setpriority takes plain integers and touches no memory of ours; on Linux, who = 0
    // with PRIO_PROCESS names the calling thread. A failure leaves the priority as it was.
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, 10);
    }
}

/// What the running stage reported last.
#[derive(Debug, Clone, Default)]
pub struct Progress {
    pub stage: String,
    pub fraction: f64,
    pub label: String,
}

/// What a job computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Task {
    /// The stages the state is missing, in order.
    Stages,
    /// The candidate views of the state's distribution and grasps ([`crate::nbv`]).
    ScoreViews,
    /// The scene's last view, already pushed ([`RunState::push_view`]), measured and added to
    /// the cloud and the estimate ([`RunState::measure_view`]); then the missing stages.
    MeasureView,
}

/// A run to do.
pub struct Job {
    pub state: RunState,
    pub control: Control,
    /// Identifies the job in its updates.
    pub id: u64,
    pub task: Task,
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
    /// The candidate views are scored.
    Views { id: u64, report: Box<crate::nbv::NbvReport> },
    /// Scoring the views stopped: cancelled, or failed with `message`.
    ViewsStopped { id: u64, cancelled: bool, message: String },
}

/// A thread that takes its work from a channel, joined when dropped: the channel is closed
/// (the thread's receiving loop ends) and the work in hand is waited for, so that nothing the
/// thread does — rendering on the GL driver, for one — is still under way when the process
/// exits and the driver tears down. The workbench's worker and its stereo painter are two.
pub struct Fed<T> {
    /// `None` once dropping.
    tx: Option<Sender<T>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl<T: Send + 'static> Fed<T> {
    /// Starts thread `name` on `body`, which receives the work; `what` names it in the message
    /// printed if it cannot start (then the work sent is dropped).
    pub fn spawn(name: &str, what: &str, body: impl FnOnce(Receiver<T>) + Send + 'static) -> Self {
        let (tx, rx) = channel::<T>();
        let thread = std::thread::Builder::new()
            .name(name.into())
            .spawn(move || body(rx))
            .map_err(|e| eprintln!("{what} could not start: {e}"))
            .ok();
        Self { tx: Some(tx), thread }
    }

    /// Sends `work`; false if the thread is gone.
    pub fn send(&self, work: T) -> bool {
        self.tx.as_ref().is_some_and(|tx| tx.send(work).is_ok())
    }
}

impl<T> Drop for Fed<T> {
    fn drop(&mut self) {
        self.tx = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The worker thread and its channels.
pub struct Worker {
    /// Joined when dropped, after the job in hand (the workbench cancels it first).
    jobs: Fed<Job>,
    pub updates: Receiver<Update>,
    pub progress: Arc<Mutex<Progress>>,
}

impl Worker {
    /// Starts the thread; `wake` is called after each update and progress report (the UI's
    /// repaint request).
    pub fn start(wake: impl Fn() + Send + Sync + 'static) -> Self {
        let (tx, updates) = channel();
        let progress = Arc::new(Mutex::new(Progress::default()));
        let wake = Arc::new(wake);
        let jobs = Fed::spawn("posegrasp-worker", "the workbench's worker thread", move |rx: Receiver<Job>| {
            lower_priority();
            let pool = rayon::ThreadPoolBuilder::new()
                .thread_name(|i| format!("posegrasp-stage-{i}"))
                .start_handler(|_| lower_priority())
                .build();
            while let Ok(job) = rx.recv() {
                match &pool {
                    Ok(pool) => pool.install(|| run_job(job, &tx, &*wake)),
                    Err(_) => run_job(job, &tx, &*wake),
                }
            }
        });
        Self { jobs, updates, progress }
    }

    /// Starts `task` on `state` under `control`; its progress goes to [`Worker::progress`].
    pub fn submit(&self, state: RunState, id: u64, control: &Control, task: Task) {
        // Until the worker's first report, the progress is the new run's, not the last one's.
        let first = match task {
            Task::Stages => Stage::ALL.into_iter().find(|s| !state.has(*s)).map(|s| s.name()),
            Task::ScoreViews => Some(NBV_STAGE),
            Task::MeasureView => Some(Stage::Cloud.name()),
        };
        if let (Ok(mut p), Some(first)) = (self.progress.lock(), first) {
            *p = Progress { stage: first.to_string(), fraction: 0.0, label: "queued".into() };
        }
        self.jobs.send(Job { state, control: control.clone(), id, task });
    }

    /// A control whose reports go to this worker's progress and wake the UI.
    pub fn control(&self, wake: impl Fn() + Send + Sync + 'static) -> Control {
        let progress = self.progress.clone();
        let last = Mutex::new(Instant::now());
        Control::with_progress(move |stage, fraction, label| {
            if let Ok(mut p) = progress.lock() {
                *p = Progress { stage: stage.to_string(), fraction, label: label.to_string() };
            }
            // At most ten repaints a second from progress alone, as the UI's own pace while a run
            // goes on: every frame drawn is CPU time the stages (sharing the cores) do not get.
            if let Ok(mut t) = last.lock() {
                if t.elapsed().as_millis() >= 100 || fraction == 0.0 {
                    *t = Instant::now();
                    wake();
                }
            }
        })
    }
}

/// The name the scoring of the candidate views reports its progress under.
pub const NBV_STAGE: &str = "next best view";

fn run_job(job: Job, tx: &Sender<Update>, wake: &(dyn Fn() + Send + Sync)) {
    let Job { mut state, control, id, task } = job;
    if task == Task::ScoreViews {
        control.enter(NBV_STAGE);
        let _ = tx.send(match state.next_best_views_with(&control) {
            Ok(r) => Update::Views { id, report: Box::new(r) },
            Err(e) => Update::ViewsStopped { id, cancelled: e.is_cancelled(), message: crate::report::chain(&e) },
        });
        wake();
        return;
    }
    if task == Task::MeasureView {
        control.enter(Stage::Cloud.name());
        let t = Instant::now();
        match state.measure_view(&control, &|s| s.clone()) {
            Ok(()) => {
                let ms = t.elapsed().as_secs_f64() * 1e3;
                let _ = tx.send(Update::Stage { id, stage: Stage::Estimation, state: Box::new(state.clone()), ms });
            }
            Err(e) => {
                // Only the refinement of the estimate checks for a cancel.
                let _ = tx.send(match e.is_cancelled() {
                    true => Update::Cancelled { id, stage: Stage::Estimation },
                    false => Update::Failed { id, stage: Stage::Cloud, message: crate::report::chain(&e) },
                });
                wake();
                return;
            }
        }
        wake();
    }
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
                let _ = tx.send(Update::Failed { id, stage, message: crate::report::chain(&e) });
                wake();
                return;
            }
        }
        wake();
    }
    let _ = tx.send(Update::Done { id });
    wake();
}
