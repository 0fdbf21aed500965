//! The interactive workbench (`posegrasp gui`): an egui application on the stage graph.
//!
//! How it works: the window holds a [`RunState`] — the artifacts on screen — and a draft of the
//! scene file being edited. Editing a parameter re-validates the draft with the stages' own
//! `validate()` (an error is shown beside its field and nothing runs); a valid edit is applied to
//! the state with [`RunState::set_scene_file`], which invalidates what it changes, and — with
//! auto-run, 250 ms after the last edit, or on "Run from here" — the state is handed to the
//! worker thread ([`worker`]), which runs the missing stages and sends the state back after
//! each one, so that every artifact appears as soon as it exists. The UI thread only draws: the
//! 3-D view (`view`) is painted by the project's renderer into a texture on eframe's own wgpu
//! device (no read-back), re-painted only when the camera, the size, the layers or the artifacts
//! change, at half resolution while the camera moves or a stage runs; the stereo pictures are
//! painted on their own thread ([`stereo`]) when the estimate, the cloud or the scene change.
//! Both are shown through the workbench's blit ([`blit`]). The panels (`panels`,
//! [`params_ui`], [`layers_ui`]) draw no background of their own: the window is cleared to
//! their colour. The same drawing code renders the whole window offscreen ([`headless`]) for
//! `--screenshot`, the README and the tests.

pub mod blit;
pub mod headless;
pub mod layers_ui;
mod panels;
pub mod params_ui;
pub mod stereo;
mod view;
pub mod worker;

pub use panels::grasp_order;
pub use view::{Orbit, PLAYBACK_S};
use view::{StereoInputs, View3d};

use crate::control::Control;
use crate::pipeline::{RunState, Stage};
use crate::render::camera::look_at;
use crate::render::views::{frame_3d, Figures, RunView, View};
use crate::render::RenderContext;
use crate::scene::{Scene, SceneFile};
use eframe::egui;
use eframe::egui_wgpu;
use nalgebra::Vector3;
use params_ui::FieldError;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The GPU the workbench draws with: a render context on the window's device and the egui
/// renderer that shows its textures.
#[derive(Clone)]
pub struct Gpu {
    pub ctx: &'static RenderContext,
    pub egui: Arc<egui::mutex::RwLock<egui_wgpu::Renderer>>,
    /// The format egui draws the window in.
    pub target_format: wgpu::TextureFormat,
}

impl Gpu {
    /// The GPU of an eframe window (its device, shared with the project's renderer).
    pub fn from_eframe(rs: &egui_wgpu::RenderState) -> Self {
        let ctx = RenderContext {
            instance: rs.instance.clone(),
            adapter: rs.adapter.clone(),
            device: rs.device.clone(),
            queue: rs.queue.clone(),
        };
        // The context lives as long as the application.
        Self { ctx: Box::leak(Box::new(ctx)), egui: rs.renderer.clone(), target_format: rs.target_format }
    }
}

/// The workbench's theme, in the window and in its headless screenshots alike (light: the
/// figures it shows are drawn on white).
pub const THEME: egui::Theme = egui::Theme::Light;

/// The central view.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Tab {
    #[value(name = "3d")]
    Scene3d,
    Stereo,
    Both,
}

/// What a click in the 3-D view hit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Picked {
    Grasp(usize),
    Particle(usize),
}

pub use crate::render::layers::{GraspSet, Layers, ParticleStyle};

/// A run in progress on the worker.
struct Running {
    id: u64,
    control: Control,
    started: Instant,
}

/// The workbench's state.
pub struct Workbench {
    gpu: Option<Gpu>,
    figures: Option<Figures<'static>>,
    pub state: RunState,
    /// The scene file being edited, as JSON, and the defaults of every section.
    draft: Value,
    defaults: Value,
    /// Enum variants and validated ranges of the fields (probed from the scene format).
    meta: params_ui::FieldMeta,
    pub edit_error: Option<FieldError>,
    pub dirty_since: Option<Instant>,
    pub auto_run: bool,
    worker: worker::Worker,
    running: Option<Running>,
    next_id: u64,
    /// Bumped whenever the artifacts change (the views redraw).
    generation: u64,
    pub last_error: Option<String>,
    pub message: Option<String>,
    /// The message a cancel wrote (it goes when a later run starts, like the run's error).
    cancel_message: Option<String>,
    pub tab: Tab,
    pub layers: Layers,
    /// Whether the path playback moves the robot (`layers.robot_at`), and when it last did.
    pub playing: bool,
    play_last: Option<Instant>,
    pub orbit: Orbit,
    /// The 3-D view at full resolution, and at half while the camera is being moved.
    view3d: [Option<View3d>; 2],
    /// Whether the camera moved in the last frame (the next one is drawn at half resolution).
    pub orbiting: bool,
    /// The stereo view's pictures, the painter that makes them, what was last asked of it and
    /// the request in flight.
    stereo: Option<(blit::Picture, blit::Picture)>,
    painter: Option<stereo::StereoPainter>,
    stereo_asked: Option<StereoInputs>,
    stereo_pending: Option<u64>,
    pub selected_grasp: Option<usize>,
    /// The grasp table's sort: column (0 #, 1 approach, 2 roll, 3 offset, 4 score, 5 status) and
    /// whether descending.
    pub grasp_sort: (usize, bool),
    /// The particle last clicked in the 3-D view.
    pub picked_particle: Option<usize>,
    pub path_field: String,
    save_field: String,
    pub recent: Vec<PathBuf>,
    /// Where the recent files are kept between sessions (the window's; none in tests).
    pub recent_file: Option<PathBuf>,
    pub stage_ms: [Option<f64>; 6],
    /// The time the last frame spent building and encoding the 3-D view (ms; 0 if not re-painted).
    pub view3d_ms: f64,
    /// The painter's time for the last stereo pictures (ms).
    pub stereo_ms: f64,
    /// The time of the 3-D view's last re-paint (ms).
    pub view3d_last_ms: f64,
    /// The window's time for its last frame (eframe's count: UI, tessellation, drawing; ms).
    pub window_frame_ms: Option<f64>,
    wake: Arc<dyn Fn() + Send + Sync>,
    /// The candidate views last scored, and the artifacts' generation they were scored for.
    nbv: Option<(u64, crate::nbv::NbvReport)>,
    /// The artifacts' generation the scoring job on the worker scores.
    scoring: Option<u64>,
    /// The scene with a view taken ([`Self::take_view`]) while the worker measures it: its
    /// updates are taken although their scene is not the one shown yet.
    pending_scene: Option<Arc<Scene>>,
}

/// The fields' enum variants and validated ranges (see [`params_ui::FieldMeta::probe`]).
pub fn probe_fields(draft: &Value) -> params_ui::FieldMeta {
    use params_ui::Refusal;
    let sections: Vec<&str> = panel_sections().map(|s| s.1).collect();
    params_ui::FieldMeta::probe(draft, &sections, |v| {
        let file: SceneFile = serde_json::from_value(v.clone()).map_err(|e| Refusal::Format(e.to_string()))?;
        crate::scene::validate_stage_parameters(&file).map_err(|e| Refusal::Param {
            field: e.field,
            allowed: e.allowed,
            range: e.range,
        })
    })
}

/// The sections of the panel, in the stage graph's order: (title, scene-file key, first stage
/// an edit re-runs), from the graph's table.
fn panel_sections() -> impl Iterator<Item = (&'static str, &'static str, Stage)> {
    crate::pipeline::SECTIONS.iter().filter_map(|s| Some((s.title?, s.key, s.first_stage?)))
}

impl Drop for Workbench {
    /// Cancels the running job, so that dropping the worker (which waits for it) is quick.
    fn drop(&mut self) {
        self.cancel();
    }
}

impl Workbench {
    /// A state with nothing computed that renders its captures on the GPU, when there is one
    /// (for `[sensor] source = "images"`).
    fn fresh_state(scene: Scene, gpu: Option<&Gpu>) -> RunState {
        let mut state = RunState::new(scene);
        state.captures = gpu.map(|g| crate::render::views::RenderedCaptures::shared(g.ctx));
        state
    }

    /// A workbench on `scene`; `wake` asks the UI to repaint (from the worker thread).
    pub fn new(scene: Scene, gpu: Option<Gpu>, wake: impl Fn() + Send + Sync + Clone + 'static) -> Self {
        let draft = serde_json::to_value(&scene.file).unwrap_or(Value::Null);
        let meta = probe_fields(&draft);
        let figures = gpu.as_ref().and_then(|g| Figures::new(g.ctx, &scene).ok());
        if let Some(g) = &gpu {
            blit::BlitPipeline::install(&mut g.egui.write(), &g.ctx.device, g.target_format);
        }
        let orbit = Orbit::overview(&scene);
        let wake: Arc<dyn Fn() + Send + Sync> = Arc::new(wake);
        let painter = gpu.as_ref().map(|g| stereo::StereoPainter::start(g.ctx, wake.clone()));
        let path_field = scene.path.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
        let recent = scene.path.iter().cloned().collect();
        let state_style = scene.file.render.particles;
        let state = Self::fresh_state(scene, gpu.as_ref());
        Self {
            gpu,
            figures,
            state,
            draft,
            defaults: SceneFile::section_defaults(),
            meta,
            edit_error: None,
            dirty_since: None,
            auto_run: true,
            worker: worker::Worker::start({
                let wake = wake.clone();
                move || wake()
            }),
            wake,
            running: None,
            next_id: 1,
            generation: 0,
            last_error: None,
            message: None,
            cancel_message: None,
            tab: Tab::Both,
            // The overview, the true object see-through so that the particles inside it show.
            layers: Layers { true_see_through: true, ..Layers::of_view(View::Overview, state_style) },
            playing: false,
            play_last: None,
            orbit,
            view3d: [None, None],
            orbiting: false,
            stereo: None,
            painter,
            stereo_asked: None,
            stereo_pending: None,
            selected_grasp: None,
            grasp_sort: (4, true),
            picked_particle: None,
            save_field: String::new(),
            path_field,
            recent,
            recent_file: None,
            stage_ms: [None; 6],
            view3d_ms: 0.0,
            stereo_ms: 0.0,
            window_frame_ms: None,
            view3d_last_ms: 0.0,
            nbv: None,
            scoring: None,
            pending_scene: None,
        }
    }

    /// Starts scoring the candidate views for the current distribution and grasps
    /// ([`crate::nbv`]) on the worker: the progress shows as a run's, Cancel stops it, and
    /// [`Self::nbv_report`] holds the scores when it is done — unless the artifacts changed
    /// meanwhile (an edit cancels it).
    pub fn score_views(&mut self) -> Result<(), String> {
        if self.running.is_some() {
            return Err("scoring views: wait for the run to finish (or cancel it)".into());
        }
        if !(self.state.has(Stage::Analysis) && self.state.has(Stage::Grasp)) {
            return Err("scoring views: the distribution and the grasps are not computed yet".into());
        }
        self.submit(self.state.clone(), worker::Task::ScoreViews);
        self.scoring = Some(self.generation);
        Ok(())
    }

    /// Sends `task` on `state` (a copy of the state, or the state to adopt) to the worker as the
    /// running job.
    fn submit(&mut self, state: RunState, task: worker::Task) {
        let id = self.next_id;
        self.next_id += 1;
        let wake = self.worker_wake();
        let control = self.worker.control(wake);
        self.worker.submit(state, id, &control, task);
        self.running = Some(Running { id, control, started: Instant::now() });
        self.last_error = None;
        if self.cancel_message.take().is_some_and(|m| self.message.as_ref() == Some(&m)) {
            self.message = None;
        }
    }

    /// The views scored for the artifacts shown now, if any (none while a view taken is being
    /// measured: the scores were for the distribution before it).
    pub fn nbv_report(&self) -> Option<&crate::nbv::NbvReport> {
        let shown = self.pending_scene.is_none();
        self.nbv.as_ref().filter(|(g, _)| shown && *g == self.generation).map(|(_, r)| r)
    }

    /// Takes scored view `k`: the view joins the scene's `[[views]]` and the cloud, the estimate
    /// is refined from its particles, and the stages after it re-run.
    /// The view is measured and the estimate refined on the worker (progress, Cancel); the
    /// workbench shows the state before it until the refined estimate arrives, then adopts the
    /// scene with the view.
    pub fn take_view(&mut self, k: usize) -> Result<(), String> {
        let v = self.nbv_report().and_then(|r| r.views.get(k)).cloned().ok_or("no scored view to take")?;
        let spec =
            crate::scene::ViewSpec { position: Some(v.position), look_at: Some(v.look_at), ..Default::default() };
        let mut next = self.state.clone();
        next.push_view(spec).map_err(|e| crate::report::chain(&e))?;
        self.cancel();
        self.pending_scene = Some(next.scene.clone());
        self.submit(next, worker::Task::MeasureView);
        self.dirty_since = None;
        Ok(())
    }

    /// Whether a run is in progress.
    pub fn is_running(&self) -> bool {
        self.running.is_some()
    }

    /// Sets one parameter by its dotted path (`filter.iterations`) to a JSON value, as the panel's
    /// widget does; the edit is validated and applied (an error is kept in `edit_error`).
    pub fn set_param(&mut self, path: &str, value: Value) -> Result<(), String> {
        let mut node = &mut self.draft;
        for key in path.split('.') {
            node = node.get_mut(key).ok_or_else(|| format!("no parameter `{path}`"))?;
        }
        *node = value;
        self.apply_draft();
        match &self.edit_error {
            Some(e) => Err(format!("{}: {}", e.field, e.message)),
            None => Ok(()),
        }
    }

    /// Validates the draft and, when valid, applies it to the state (invalidating what changed).
    fn apply_draft(&mut self) {
        let file: SceneFile = match serde_json::from_value(self.draft.clone()) {
            Ok(f) => f,
            Err(e) => {
                self.edit_error = Some(FieldError { field: String::new(), message: crate::report::chain(&e) });
                return;
            }
        };
        let mut next = self.state.clone();
        match next.set_scene_file(file) {
            Ok(()) => {
                // The drawable geometry depends on the object, the table, the robot and the hand.
                let (a, b) = (&next.scene.file, &self.state.scene.file);
                let rebuilt = a.object != b.object || a.robot != b.robot || a.hand != b.hand || a.table != b.table;
                self.edit_error = None;
                self.cancel();
                self.state = next;
                if rebuilt {
                    self.figures = self.gpu.as_ref().and_then(|g| Figures::new(g.ctx, &self.state.scene).ok());
                }
                self.generation += 1;
                self.dirty_since = Some(Instant::now());
            }
            Err(e) => {
                let (field, message) = match &e {
                    crate::scene::SceneError::Invalid { source, .. } => {
                        (source.field.clone(), format!("{}: must be {}", source.value, source.allowed))
                    }
                    other => (String::new(), crate::report::chain(other)),
                };
                self.edit_error = Some(FieldError { field, message });
            }
        }
    }

    /// Re-runs from `stage` (it and everything downstream are recomputed).
    pub fn run_from(&mut self, stage: Stage) {
        if self.edit_error.is_some() {
            return;
        }
        self.cancel();
        self.state.invalidate(stage);
        self.start();
    }

    /// Runs whatever is not computed yet.
    pub fn start(&mut self) {
        if self.edit_error.is_some() || Stage::ALL.iter().all(|&s| self.state.has(s)) {
            return;
        }
        self.cancel();
        self.submit(self.state.clone(), worker::Task::Stages);
        self.dirty_since = None;
    }

    /// Whether an edit waits out the auto-run's debounce (the run starts when it has).
    pub(super) fn auto_run_waiting(&self) -> bool {
        self.dirty_since.is_some() && self.auto_run && self.edit_error.is_none() && self.running.is_none()
    }

    /// Shows `message` for a cancelled run, until the next run starts.
    pub(super) fn cancelled(&mut self, message: String) {
        self.cancel_message = Some(message.clone());
        self.message = Some(message);
    }

    fn worker_wake(&self) -> impl Fn() + Send + Sync + 'static {
        let w = self.wake.clone();
        move || w()
    }

    /// Asks the running job to stop (its finished stages stay).
    pub fn cancel(&mut self) {
        if let Some(r) = self.running.take() {
            r.control.cancel();
        }
        self.scoring = None;
        self.pending_scene = None;
    }

    /// Takes the worker's updates; returns whether anything changed.
    pub fn poll(&mut self) -> bool {
        let mut changed = false;
        while let Ok(u) = self.worker.updates.try_recv() {
            let current = self.running.as_ref().map(|r| r.id);
            match u {
                // Keep the scene being edited; take the artifacts.
                worker::Update::Stage { id, stage, state, ms }
                    if Some(id) == current
                        && (Arc::ptr_eq(&state.scene, &self.state.scene)
                            || self.pending_scene.as_ref().is_some_and(|p| Arc::ptr_eq(p, &state.scene))) =>
                {
                    // A view taken on the worker: its scene becomes the one edited.
                    if self.pending_scene.take().is_some() {
                        self.draft = serde_json::to_value(&state.scene.file).unwrap_or(Value::Null);
                    }
                    self.state = *state;
                    self.stage_ms[stage as usize] = Some(ms);
                    self.generation += 1;
                    changed = true;
                }
                worker::Update::Done { id } if Some(id) == current => {
                    self.running = None;
                    self.pending_scene = None;
                    changed = true;
                }
                worker::Update::Cancelled { id, stage } if Some(id) == current => {
                    self.running = None;
                    self.pending_scene = None;
                    self.cancelled(format!("{stage}: cancelled"));
                    changed = true;
                }
                worker::Update::Failed { id, stage, message } if Some(id) == current => {
                    self.running = None;
                    self.pending_scene = None;
                    self.last_error = Some(format!("{stage} failed: {message}"));
                    changed = true;
                }
                worker::Update::Views { id, report } if Some(id) == current => {
                    self.running = None;
                    if let Some(generation) = self.scoring.take() {
                        self.nbv = Some((generation, *report));
                    }
                    changed = true;
                }
                // A cancel from the UI forgets the job first (`cancel`), so only failures — or a
                // cancellation from elsewhere — arrive here.
                worker::Update::ViewsStopped { id, cancelled, message } if Some(id) == current => {
                    self.running = None;
                    self.scoring = None;
                    match cancelled {
                        true => self.cancelled("scoring views: cancelled".into()),
                        false => self.last_error = Some(format!("scoring views failed: {message}")),
                    }
                    changed = true;
                }
                _ => {}
            }
        }
        changed
    }

    /// What the running stage reported last; `None` when no run is in progress.
    pub fn progress(&self) -> Option<worker::Progress> {
        self.running.as_ref()?;
        self.worker.progress.lock().ok().map(|p| p.clone())
    }

    /// Waits (polling) until no run is in progress or `timeout` passes; for tests and headless use.
    pub fn wait_idle(&mut self, timeout: Duration) -> bool {
        let t = Instant::now();
        while self.running.is_some() && t.elapsed() < timeout {
            self.poll();
            std::thread::sleep(Duration::from_millis(5));
        }
        self.poll();
        self.running.is_none()
    }

    /// Opens a file: a scene replaces the workbench's scene; a cloud becomes the scene's cloud; a
    /// mesh its object; a URDF its robot. The error names the file; nothing changes on error.
    pub fn open(&mut self, path: &Path) -> Result<(), String> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        let abs = std::fs::canonicalize(path).map_err(|e| format!("{}: {e}", path.display()))?;
        match ext.as_str() {
            "toml" => {
                let scene = Scene::load(&abs).map_err(|e| crate::report::chain(&e))?;
                self.cancel();
                self.draft = serde_json::to_value(&scene.file).unwrap_or(Value::Null);
                self.meta = probe_fields(&self.draft);
                self.figures = self.gpu.as_ref().and_then(|g| Figures::new(g.ctx, &scene).ok());
                self.stereo = None;
                self.orbit = Orbit::overview(&scene);
                self.state = Self::fresh_state(scene, self.gpu.as_ref());
                self.edit_error = None;
                self.generation += 1;
                self.dirty_since = Some(Instant::now());
            }
            "ply" | "pcd" | "xyz" | "csv" | "txt" | "pts" | "off" if ext != "off" || is_cloud_off(&abs) => {
                crate::geometry::cloud_io::load_cloud(&abs).map_err(|e| crate::report::chain(&e))?;
                self.set_param("sensor.cloud", Value::String(abs.display().to_string()))?;
            }
            "obj" | "stl" | "dae" | "off" => {
                crate::geometry::mesh_io::load_mesh(&abs, 1.0).map_err(|e| crate::report::chain(&e))?;
                let old = self.draft.get("object").cloned();
                if let Some(o) = self.draft.get_mut("object") {
                    o["shape"] = Value::String("mesh".into());
                    o["mesh"] = Value::String(abs.display().to_string());
                }
                self.apply_draft();
                if let Some(e) = self.edit_error.take() {
                    if let (Some(o), Some(old)) = (self.draft.get_mut("object"), old) {
                        *o = old;
                    }
                    return Err(format!("{}: {}", path.display(), e.message));
                }
            }
            "urdf" => {
                crate::robot::RobotModel::load(&abs, &[]).map_err(|e| crate::report::chain(&e))?;
                self.set_param("robot.urdf", Value::String(abs.display().to_string()))?;
            }
            other => return Err(format!("{}: cannot open a .{other} file ({OPENABLE})", path.display())),
        }
        self.remember(abs);
        Ok(())
    }

    /// Puts `path` first in the recent files (eight kept), and saves them when they are kept.
    fn remember(&mut self, path: PathBuf) {
        self.recent.retain(|p| p != &path);
        self.recent.insert(0, path);
        self.recent.truncate(8);
        self.save_recent_list();
    }

    /// Writes the recent files into their list, when they are kept; a failure is said.
    fn save_recent_list(&mut self) {
        if let Some(Err(e)) = self.recent_file.as_deref().map(|f| save_recent(f, &self.recent)) {
            self.message = Some(format!("recent files not saved: {e}"));
        }
    }

    /// Keeps the recent files in `file` from now on: those listed there (still existing) follow
    /// the ones already known.
    pub fn keep_recent_in(&mut self, file: PathBuf) {
        for p in load_recent(&file) {
            if !self.recent.contains(&p) && self.recent.len() < 8 {
                self.recent.push(p);
            }
        }
        self.recent_file = Some(file);
        self.save_recent_list();
    }
}

/// The recent-files list of the window: `$XDG_STATE_HOME/posegrasp/recent.txt`, else
/// `~/.local/state/posegrasp/recent.txt`; `None` without either variable.
pub fn recent_file() -> Option<PathBuf> {
    let state = std::env::var_os("XDG_STATE_HOME").filter(|v| !v.is_empty()).map(PathBuf::from).or_else(|| {
        std::env::var_os("HOME").filter(|v| !v.is_empty()).map(|h| PathBuf::from(h).join(".local/state"))
    })?;
    Some(state.join("posegrasp").join("recent.txt"))
}

/// The files listed in `file` (one path a line) that still exist; nothing if it cannot be read.
pub fn load_recent(file: &Path) -> Vec<PathBuf> {
    std::fs::read_to_string(file)
        .map(|t| {
            t.lines().map(str::trim).filter(|l| !l.is_empty()).map(PathBuf::from).filter(|p| p.is_file()).collect()
        })
        .unwrap_or_default()
}

/// Writes `recent` into `file` (one path a line), its folder made when missing.
pub fn save_recent(file: &Path, recent: &[PathBuf]) -> Result<(), String> {
    if let Some(d) = file.parent() {
        std::fs::create_dir_all(d).map_err(|e| format!("{}: {e}", d.display()))?;
    }
    let text: String = recent.iter().map(|p| format!("{}\n", p.display())).collect();
    std::fs::write(file, text).map_err(|e| format!("{}: {e}", file.display()))
}

/// What the workbench opens, by extension.
const OPENABLE: &str =
    "scenes .toml; clouds .ply .pcd .xyz .csv .txt .pts .off; meshes .obj .stl .dae .off; robots .urdf";

/// Whether `path` names a file the workbench could open (checked as the path is typed); the
/// error says what is wrong with it.
pub fn openable(path: &Path) -> Result<(), String> {
    if !path.is_file() {
        return Err("no such file".into());
    }
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let known = ["toml", "ply", "pcd", "xyz", "csv", "txt", "pts", "off", "obj", "stl", "dae", "urdf"];
    if known.contains(&ext.as_str()) {
        Ok(())
    } else {
        Err(format!("cannot open a .{ext} file ({OPENABLE})"))
    }
}

fn is_cloud_off(path: &Path) -> bool {
    // An OFF file without faces is a cloud.
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| {
            t.lines()
                .map(str::trim)
                .filter(|l| !l.is_empty() && !l.starts_with('#'))
                .nth(1)
                .and_then(|l| l.split_whitespace().nth(1).and_then(|f| f.parse::<usize>().ok()))
        })
        .is_some_and(|faces| faces == 0)
}

/// Writes `scene`'s parameters as a scene TOML that `posegrasp run` reproduces (relative paths
/// made absolute, so that the file works wherever it is saved).
pub fn save_scene(scene: &Scene, path: &Path) -> Result<(), String> {
    let mut f = scene.file.clone();
    let dir = scene.path.as_ref().and_then(|p| p.parent()).map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("."));
    let abs = |p: &mut Option<String>| {
        if let Some(s) = p.as_mut() {
            if Path::new(s.as_str()).is_relative() {
                *s = dir.join(&*s).display().to_string();
            }
        }
    };
    abs(&mut f.object.mesh);
    abs(&mut f.sensor.cloud);
    abs(&mut f.robot.urdf);
    if f.hand.urdf.as_deref() != Some("robot") {
        abs(&mut f.hand.urdf);
    }
    if f.name.is_none() {
        f.name = Some(scene.name.clone());
    }
    let text = toml::to_string(&f).map_err(|e| format!("{}: {e}", path.display()))?;
    if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d).map_err(|e| format!("{}: {e}", d.display()))?;
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// eframe's application around the workbench.
/// The colour the window is cleared to: the panels' (which draw no background of their own).
pub fn clear_colour(visuals: &egui::Visuals) -> egui::Color32 {
    visuals.panel_fill
}

pub struct GuiApp {
    pub bench: Workbench,
}

impl eframe::App for GuiApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.bench.window_frame_ms = frame.info().cpu_usage.map(|s| s as f64 * 1e3);
        self.bench.ui(ui);
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        clear_colour(visuals).to_normalized_gamma_f32()
    }
}

/// Opens the workbench window on `scene` (blocks until it closes).
pub fn run_window(scene: Scene, size: (u32, u32)) -> Result<(), String> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([size.0 as f32, size.1 as f32])
            .with_title(format!("posegrasp — {}", scene.name))
            .with_drag_and_drop(true),
        renderer: eframe::Renderer::Wgpu,
        // As the offscreen window (`headless`): the same pixels, and no noise term per pixel.
        dithering: false,
        ..Default::default()
    };
    eframe::run_native(
        "posegrasp",
        options,
        Box::new(move |cc| {
            let gpu = cc.wgpu_render_state.as_ref().map(Gpu::from_eframe);
            cc.egui_ctx.set_theme(THEME);
            let ctx = cc.egui_ctx.clone();
            let wake = move || ctx.request_repaint();
            let mut bench = Workbench::new(scene, gpu, wake);
            if let Some(f) = recent_file() {
                bench.keep_recent_in(f);
            }
            bench.start();
            Ok(Box::new(GuiApp { bench }))
        }),
    )
    .map_err(|e| {
        format!(
            "the window could not open: {e} (without a display run it under `xvfb-run`; without a graphics adapter install Mesa's drivers: `apt-get install -y libegl1 libgl1-mesa-dri mesa-vulkan-drivers`)"
        )
    })
}
