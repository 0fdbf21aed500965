//! The interactive workbench (`posegrasp gui`): an egui application on the stage graph.
//!
//! How it works: the window holds a [`RunState`] — the artifacts on screen — and a draft of the
//! scene file being edited. Editing a parameter re-validates the draft with the stages' own
//! `validate()` (an error is shown beside its field and nothing runs); a valid edit is applied to
//! the state with [`RunState::set_scene_file`], which invalidates what it changes, and — with
//! auto-run, 250 ms after the last edit, or on "Run from here" — the state is handed to the
//! worker thread ([`worker`]), which runs the missing stages and sends the state back after
//! each one, so that every artifact appears as soon as it exists. The UI thread only draws: the
//! 3-D view is painted by the project's renderer into a texture on eframe's own wgpu device
//! (registered with egui-wgpu, no read-back), re-painted only when the camera, the size, the
//! layers or the artifacts change; the stereo captures with their overlays are rendered when a
//! run's estimate changes. The same drawing code renders the whole window offscreen
//! ([`headless`]) for `--screenshot`, the README and the tests.

pub mod blit;
pub mod headless;
pub mod layers_ui;
pub mod params_ui;
pub mod stereo;
pub mod worker;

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

/// The central view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tab {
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

/// An orbiting camera about a target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    pub target: Vector3<f64>,
    pub distance: f64,
    /// Azimuth and elevation of the eye seen from the target (radians).
    pub yaw: f64,
    pub pitch: f64,
    pub fov_y_deg: f64,
}

impl Orbit {
    /// The overview preset: the object from the front-right, above, the robot in view.
    pub fn overview(scene: &Scene) -> Self {
        let from = Vector3::new(0.9, -0.8, 0.65);
        Self::from_direction(scene, from, 1.4)
    }

    /// Looking at the object from `from` (a direction) at `distance`.
    pub fn from_direction(scene: &Scene, from: Vector3<f64>, distance: f64) -> Self {
        let f = from.normalize();
        Self {
            target: scene.true_pose.translation.vector,
            distance,
            yaw: f.y.atan2(f.x),
            pitch: f.z.asin(),
            fov_y_deg: scene.file.render.fov_y_deg,
        }
    }

    /// From the cameras (the paper's stereo viewpoint).
    pub fn from_cameras(scene: &Scene) -> Self {
        let eye = scene.rig.viewpoint();
        let d = eye - scene.true_pose.translation.vector;
        Self::from_direction(scene, d, d.norm())
    }

    pub fn eye(&self) -> Vector3<f64> {
        let (cp, sp) = (self.pitch.cos(), self.pitch.sin());
        self.target + self.distance * Vector3::new(cp * self.yaw.cos(), cp * self.yaw.sin(), sp)
    }

    pub fn camera(&self, width: u32, height: u32) -> crate::perception::camera::Camera {
        look_at(self.eye(), self.target, Vector3::z(), self.fov_y_deg, width, height)
    }
}

/// A run in progress on the worker.
struct Running {
    id: u64,
    control: Control,
    started: Instant,
}

/// The 3-D view's render target and the picture it is copied into.
struct View3d {
    texture: wgpu::Texture,
    shown: blit::Picture,
    size: [u32; 2],
    /// The inputs it was drawn from (redrawn when they change).
    key: Option<(Orbit, Layers, u64, Option<usize>)>,
}

/// What the stereo view shows of a run (the artifacts held, compared by identity).
#[derive(Clone)]
struct StereoInputs {
    id: u64,
    scene: Arc<Scene>,
    cloud: Option<Arc<crate::pipeline::CloudArtifact>>,
    estimate: Option<Arc<crate::estimation::Estimate>>,
    layers: (bool, u32, Option<ParticleStyle>),
}

impl StereoInputs {
    fn of(state: &RunState, layers: &Layers, id: u64) -> Self {
        Self {
            id,
            scene: state.scene.clone(),
            cloud: state.cloud.clone(),
            estimate: state.estimate.clone(),
            layers: (layers.cloud, layers.cloud_px.to_bits(), layers.particles),
        }
    }

    fn same(&self, other: &Self) -> bool {
        fn eq<T>(a: &Option<Arc<T>>, b: &Option<Arc<T>>) -> bool {
            match (a, b) {
                (None, None) => true,
                (Some(x), Some(y)) => Arc::ptr_eq(x, y),
                _ => false,
            }
        }
        Arc::ptr_eq(&self.scene, &other.scene)
            && eq(&self.cloud, &other.cloud)
            && eq(&self.estimate, &other.estimate)
            && self.layers == other.layers
    }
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
    pub tab: Tab,
    pub layers: Layers,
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
    path_field: String,
    save_field: String,
    pub recent: Vec<PathBuf>,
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
}

/// The defaults of every section that has them (the object has none: it is the scene's).
fn section_defaults() -> Value {
    fn v<T: serde::Serialize>(t: T) -> Value {
        serde_json::to_value(t).unwrap_or(Value::Null)
    }
    serde_json::json!({
        "table": v(crate::scene::TableSpec::default()),
        "cameras": v(crate::scene::CameraSpec::default()),
        "sensor": v(crate::perception::stereo_sim::SensorParams::default()),
        "filter": v(crate::estimation::ScalingSeriesParams::default()),
        "analysis": v(crate::analysis::AnalysisParams::default()),
        "icp": v(crate::estimation::IcpParams::default()),
        "robot": v(crate::scene::RobotSpec::default()),
        "hand": v(crate::scene::HandSpec::default()),
        "grasp": v(crate::grasp::GraspParams::default()),
        "planning": v(crate::planning::PlanningParams::default()),
        "render": v(crate::scene::RenderSpec::default()),
    })
}

/// The grasp table's row order for `sort` (column: 0 #, 1 approach, 2 roll, 3 offset, 4 score,
/// 5 status; descending or not); ties by index.
pub fn grasp_order(g: &crate::grasp::GraspReport, sort: (usize, bool)) -> Vec<usize> {
    let mut order: Vec<usize> = (0..g.candidates.len()).collect();
    let (column, descending) = sort;
    order.sort_by(|&a, &b| {
        let (x, y) = (&g.candidates[a], &g.candidates[b]);
        let by = match column {
            1 => (0..3).fold(std::cmp::Ordering::Equal, |o, k| {
                o.then(x.candidate.approach[k].total_cmp(&y.candidate.approach[k]))
            }),
            2 => x.candidate.roll.cmp(&y.candidate.roll),
            3 => x.candidate.offset.cmp(&y.candidate.offset),
            4 => x.score.total_cmp(&y.score),
            5 => x.status.cmp(&y.status),
            _ => a.cmp(&b),
        };
        (if descending { by.reverse() } else { by }).then(a.cmp(&b))
    });
    order
}

/// The fields' enum variants and validated ranges (see [`params_ui::FieldMeta::probe`]).
pub fn probe_fields(draft: &Value) -> params_ui::FieldMeta {
    use params_ui::Refusal;
    let sections: Vec<&str> = SECTIONS.iter().map(|s| s.1).collect();
    params_ui::FieldMeta::probe(draft, &sections, |v| {
        let file: SceneFile = serde_json::from_value(v.clone()).map_err(|e| Refusal::Format(e.to_string()))?;
        crate::scene::validate_stage_parameters(&file)
            .map_err(|e| Refusal::Param { field: e.field, allowed: e.allowed })
    })
}

/// The sections of the panel: (title, scene-file key, first stage it changes).
const SECTIONS: [(&str, &str, Stage); 11] = [
    ("Sensor / cloud", "sensor", Stage::Cloud),
    ("Object", "object", Stage::Cloud),
    ("Cameras", "cameras", Stage::Cloud),
    ("Table", "table", Stage::Cloud),
    ("Filter (Scaling Series)", "filter", Stage::Estimation),
    ("Analysis", "analysis", Stage::Analysis),
    ("ICP baseline", "icp", Stage::Icp),
    ("Robot", "robot", Stage::Grasp),
    ("Hand", "hand", Stage::Grasp),
    ("Grasp ranking", "grasp", Stage::Grasp),
    ("Planning", "planning", Stage::Planning),
];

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
            defaults: section_defaults(),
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
            tab: Tab::Both,
            // The overview, the true object see-through so that the particles inside it show.
            layers: Layers { true_see_through: true, ..Layers::of_view(View::Overview, state_style) },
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
            stage_ms: [None; 6],
            view3d_ms: 0.0,
            stereo_ms: 0.0,
            window_frame_ms: None,
            view3d_last_ms: 0.0,
        }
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
                self.edit_error = Some(FieldError { field: String::new(), message: e.to_string() });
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
                    other => (String::new(), other.to_string()),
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
        let id = self.next_id;
        self.next_id += 1;
        let wake = self.worker_wake();
        let control = self.worker.control(wake);
        self.worker.submit(self.state.clone(), id, &control);
        self.running = Some(Running { id, control, started: Instant::now() });
        self.last_error = None;
        self.dirty_since = None;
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
    }

    /// Takes the worker's updates; returns whether anything changed.
    pub fn poll(&mut self) -> bool {
        let mut changed = false;
        while let Ok(u) = self.worker.updates.try_recv() {
            let current = self.running.as_ref().map(|r| r.id);
            match u {
                // Keep the scene being edited; take the artifacts.
                worker::Update::Stage { id, stage, state, ms }
                    if Some(id) == current && Arc::ptr_eq(&state.scene, &self.state.scene) =>
                {
                    self.state = *state;
                    self.stage_ms[stage as usize] = Some(ms);
                    self.generation += 1;
                    changed = true;
                }
                worker::Update::Done { id } if Some(id) == current => {
                    self.running = None;
                    changed = true;
                }
                worker::Update::Cancelled { id, stage } if Some(id) == current => {
                    self.running = None;
                    self.message = Some(format!("{stage}: cancelled"));
                    changed = true;
                }
                worker::Update::Failed { id, stage, message } if Some(id) == current => {
                    self.running = None;
                    self.last_error = Some(format!("{stage} failed: {message}"));
                    changed = true;
                }
                _ => {}
            }
        }
        changed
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
                let scene = Scene::load(&abs).map_err(|e| e.to_string())?;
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
                crate::geometry::cloud_io::load_cloud(&abs).map_err(|e| e.to_string())?;
                self.set_param("sensor.cloud", Value::String(abs.display().to_string()))?;
            }
            "obj" | "stl" | "dae" | "off" => {
                crate::geometry::mesh_io::load_mesh(&abs, 1.0).map_err(|e| e.to_string())?;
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
                crate::robot::RobotModel::load(&abs, &[]).map_err(|e| e.to_string())?;
                self.set_param("robot.urdf", Value::String(abs.display().to_string()))?;
            }
            other => {
                return Err(format!(
                    "{}: cannot open a .{other} file (scenes .toml; clouds .ply .pcd .xyz .csv .txt .off; meshes .obj .stl .dae .off; robots .urdf)",
                    path.display()
                ))
            }
        }
        self.recent.retain(|p| p != &abs);
        self.recent.insert(0, abs);
        self.recent.truncate(8);
        Ok(())
    }

    /// The artifacts as the views take them, `selected` drawn as the chosen grasp.
    fn run_view(state: &RunState, selected: Option<usize>) -> RunView<'_> {
        let est = state.estimate.as_deref();
        RunView {
            particles: est.map(|e| e.particles.as_slice()).unwrap_or(&[]),
            most_likely: est.map(|e| e.most_likely),
            cloud: state.cloud.as_deref().map(|c| c.points.as_slice()).unwrap_or(&[]),
            analysis: state.analysis.as_deref(),
            grasp: state.grasp.as_deref(),
            selected_grasp: selected,
            planning: state.planning.as_deref().and_then(|p| p.as_ref()),
            images: state.cloud.as_deref().and_then(|c| c.images.as_deref()),
        }
    }

    /// Paints the 3-D view into its texture at `size` when its inputs changed.
    fn update_view3d(&mut self, size: [u32; 2]) -> Option<blit::Picture> {
        let gpu = self.gpu.clone()?;
        // Half resolution while the camera moves or the worker runs (it shares the CPU).
        let slot = usize::from(self.orbiting || self.running.is_some());
        let size = [(size[0] >> slot).clamp(16, 4096), (size[1] >> slot).clamp(16, 4096)];
        let key = (self.orbit, self.layers, self.generation, self.selected_grasp);
        let device = &gpu.ctx.device;
        if self.view3d[slot].as_ref().is_none_or(|v| v.size != size) {
            // The renderer draws sRGB; the picture holds the same bytes in a linear format, which
            // egui's gamma-space target takes as they are.
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("workbench 3-D view"),
                size: wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: crate::render::COLOR_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            let shown = blit::Picture::new(device, &gpu.egui.read(), size, "workbench 3-D view (shown)")?;
            self.view3d[slot] = Some(View3d { texture, shown, size, key: None });
        }
        let stale = self.view3d[slot].as_ref().is_some_and(|v| v.key != Some(key));
        let v3 = self.view3d[slot].as_mut()?;
        self.view3d_ms = 0.0;
        if stale {
            let t = Instant::now();
            let figs = self.figures.as_ref()?;
            let run = Self::run_view(&self.state, self.selected_grasp);
            let cam = self.orbit.camera(size[0], size[1]);
            let (scene, layers) = (&self.state.scene, &self.layers);
            let frame = frame_3d(&figs.graphics, scene, &run, View::Overview, layers, size[0], size[1], Some(cam));
            let view = v3.texture.create_view(&Default::default());
            match frame.and_then(|f| figs.single.paint(gpu.ctx, &f, &view)) {
                Ok(()) => {
                    let mut enc = device.create_command_encoder(&Default::default());
                    enc.copy_texture_to_texture(
                        v3.texture.as_image_copy(),
                        v3.shown.texture.as_image_copy(),
                        wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
                    );
                    gpu.ctx.queue.submit([enc.finish()]);
                    v3.key = Some(key);
                    self.view3d_ms = t.elapsed().as_secs_f64() * 1e3;
                    self.view3d_last_ms = self.view3d_ms;
                }
                Err(e) => self.last_error = Some(format!("3-D view: {e}")),
            }
        }
        Some(v3.shown.clone())
    }

    /// The stereo pictures on screen; asks the painter for new ones when what they show changed.
    fn update_stereo(&mut self) -> Option<(blit::Picture, blit::Picture)> {
        let painter = self.painter.as_ref()?;
        let id = self.stereo_asked.as_ref().map_or(1, |a| a.id + 1);
        let want = StereoInputs::of(&self.state, &self.layers, id);
        if self.stereo_asked.as_ref().is_none_or(|a| !a.same(&want)) && painter.request(id, &self.state, self.layers) {
            self.stereo_asked = Some(want);
            self.stereo_pending = Some(id);
        }
        self.stereo.clone()
    }

    /// Takes the painter's finished pictures; true if any arrived.
    fn poll_stereo(&mut self) -> bool {
        let (Some(painter), Some(gpu)) = (&self.painter, &self.gpu) else { return false };
        let mut changed = false;
        while let Ok(p) = painter.painted.try_recv() {
            if Some(p.id) == self.stereo_pending {
                self.stereo_pending = None;
            }
            self.stereo_ms = p.ms;
            match p.images {
                Ok([l, r]) => {
                    let picture = |img: &image::RgbaImage, label: &str| {
                        blit::Picture::from_image(&gpu.ctx.device, &gpu.ctx.queue, &gpu.egui.read(), img, label)
                    };
                    if let (Some(l), Some(r)) = (picture(&l, "stereo left"), picture(&r, "stereo right")) {
                        self.stereo = Some((l, r));
                    }
                }
                Err(e) => self.last_error = Some(format!("stereo view: {e}")),
            }
            changed = true;
        }
        changed
    }

    /// Whether pictures asked of the painter have not arrived yet.
    pub fn views_pending(&self) -> bool {
        self.stereo_pending.is_some()
    }

    /// Waits until the pictures asked for have arrived (false on timeout).
    pub fn wait_views(&mut self, timeout: Duration) -> bool {
        let end = Instant::now() + timeout;
        loop {
            self.poll_stereo();
            if !self.views_pending() {
                return true;
            }
            if Instant::now() >= end {
                return false;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    /// The whole window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        if self.poll() | self.poll_stereo() {
            ctx.request_repaint();
        }
        // Dropped files.
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).filter(|p| !p.as_os_str().is_empty()).collect()
        });
        for p in dropped {
            if let Err(e) = self.open(&p) {
                self.last_error = Some(e);
            }
        }
        // Debounced auto-run.
        if let Some(t) = self.dirty_since {
            if self.auto_run && self.edit_error.is_none() && self.running.is_none() {
                if t.elapsed() >= Duration::from_millis(250) {
                    self.start();
                } else {
                    ctx.request_repaint_after(Duration::from_millis(250) - t.elapsed());
                }
            }
        }
        // The progress bar moves at 10 frames a second; finished stages wake the UI at once.
        if self.running.is_some() {
            ctx.request_repaint_after(Duration::from_millis(100));
        }
        // The panels leave their background to the window's clear colour (the panel colour, see
        // `clear_colour`): a software rasterizer then shades each pixel once less.
        let side = egui::Frame::side_top_panel(ui.style()).fill(egui::Color32::TRANSPARENT);
        let central = egui::Frame::central_panel(ui.style()).fill(egui::Color32::TRANSPARENT);
        egui::Panel::left("parameters").frame(side).resizable(true).default_size(330.0).size_range(240.0..=480.0).show(
            ui,
            |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.left_panel(ui));
            },
        );
        egui::Panel::right("results").frame(side).resizable(true).default_size(400.0).size_range(300.0..=560.0).show(
            ui,
            |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.right_panel(ui));
            },
        );
        egui::CentralPanel::default().frame(central).show(ui, |ui| self.central(ui));
    }

    fn left_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("posegrasp");
        ui.horizontal(|ui| {
            let ok = Path::new(&self.path_field).is_file();
            let r = ui.add(
                egui::TextEdit::singleline(&mut self.path_field)
                    .desired_width(220.0)
                    .hint_text("scene, cloud, mesh or URDF"),
            );
            if !self.path_field.is_empty() && !ok {
                r.on_hover_text("no such file");
            }
            if ui.add_enabled(ok, egui::Button::new("Open")).clicked() {
                let p = PathBuf::from(&self.path_field);
                match self.open(&p) {
                    Ok(()) => self.message = Some(format!("opened {}", p.display())),
                    Err(e) => self.last_error = Some(e),
                }
            }
        });
        if !self.path_field.is_empty() && !Path::new(&self.path_field).is_file() {
            ui.colored_label(egui::Color32::from_rgb(220, 50, 50), "no such file");
        }
        if !self.recent.is_empty() {
            egui::CollapsingHeader::new("Recent").show(ui, |ui| {
                for p in self.recent.clone() {
                    if ui.link(p.display().to_string()).clicked() {
                        if let Err(e) = self.open(&p) {
                            self.last_error = Some(e);
                        }
                    }
                }
            });
        }
        ui.separator();
        ui.horizontal(|ui| {
            if ui.button("▶ Run").on_hover_text("run every stage that is not computed").clicked() {
                self.start();
            }
            ui.checkbox(&mut self.auto_run, "auto-run");
            if self.running.is_some() && ui.button("■ Cancel").clicked() {
                let stage = self.worker.progress.lock().map(|p| p.stage.clone()).unwrap_or_default();
                self.cancel();
                self.message = Some(format!("{stage}: cancelled (the results before it are kept)"));
            }
        });
        if let Some(r) = &self.running {
            let p = self.worker.progress.lock().map(|p| p.clone()).unwrap_or_default();
            ui.label(format!("running {} ({:.1} s)", p.stage, r.started.elapsed().as_secs_f64()));
            ui.add(egui::ProgressBar::new(p.fraction as f32).text(p.label).show_percentage());
        }
        if let Some(e) = &self.edit_error {
            if e.field.is_empty() {
                ui.colored_label(egui::Color32::from_rgb(220, 50, 50), &e.message);
            } else {
                ui.colored_label(egui::Color32::from_rgb(220, 50, 50), format!("{} is invalid: nothing runs", e.field));
            }
        }
        if let Some(e) = &self.last_error {
            ui.colored_label(egui::Color32::from_rgb(220, 50, 50), e);
        }
        if let Some(m) = &self.message {
            ui.label(m);
        }
        ui.separator();
        let mut edited = false;
        let mut run_from = None;
        for (title, key, stage) in SECTIONS {
            let default = self.defaults.get(key).cloned();
            let error = self.edit_error.clone().filter(|e| e.field.starts_with(&format!("{key}.")));
            let open = error.is_some();
            egui::CollapsingHeader::new(title).id_salt(key).open(open.then_some(true)).show(ui, |ui| {
                if ui.small_button(format!("Run from {stage}")).clicked() {
                    run_from = Some(stage);
                }
                if let Some(v) = self.draft.get_mut(key) {
                    edited |= params_ui::edit_object(ui, key, v, default.as_ref(), error.as_ref(), &self.meta);
                }
            });
        }
        ui.horizontal(|ui| {
            let label = ui.label("seed").id;
            if let Some(v) = self.draft.get_mut("seed") {
                let mut s = v.as_u64().unwrap_or(0);
                if ui.add(egui::DragValue::new(&mut s)).labelled_by(label).changed() {
                    *v = Value::from(s);
                    edited = true;
                }
            }
        });
        if edited {
            self.apply_draft();
        }
        if let Some(s) = run_from {
            self.run_from(s);
        }
        ui.separator();
        egui::CollapsingHeader::new("Export").show(ui, |ui| self.export_ui(ui));
    }

    fn export_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.save_field).hint_text("folder or file").desired_width(200.0));
        });
        let target = PathBuf::from(&self.save_field);
        ui.horizontal(|ui| {
            if ui
                .button("Scene TOML")
                .on_hover_text("the edited parameters; `posegrasp run` reproduces this run")
                .clicked()
            {
                let path = if target.extension().is_some() { target.clone() } else { target.join("scene.toml") };
                self.message = Some(match save_scene(&self.state.scene, &path) {
                    Ok(()) => format!("wrote {}", path.display()),
                    Err(e) => e,
                });
            }
            if ui.button("report.json + particles.csv").clicked() {
                self.message = Some(match self.save_report(&target) {
                    Ok(m) => m,
                    Err(e) => e,
                });
            }
            if ui.button("3-D PNG").clicked() {
                let path = if target.extension().is_some() { target.clone() } else { target.join("view.png") };
                self.message = Some(match self.export_png(&path, 1600, 1000) {
                    Ok(()) => format!("wrote {}", path.display()),
                    Err(e) => e,
                });
            }
        });
    }

    fn save_report(&self, dir: &Path) -> Result<String, String> {
        let rep = self.state.report().ok_or("the run is not complete")?;
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        crate::pipeline::write_json(&dir.join("report.json"), &rep).map_err(|e| e.to_string())?;
        if let (Some(est), Some(an)) = (&self.state.estimate, &self.state.analysis) {
            crate::pipeline::write_particles_csv(&dir.join("particles.csv"), est, an).map_err(|e| e.to_string())?;
        }
        Ok(format!("wrote report.json and particles.csv into {}", dir.display()))
    }

    /// The current 3-D view (camera and layers) rendered offscreen at `w` × `h` with its colour bar.
    pub fn export_png(&self, path: &Path, w: u32, h: u32) -> Result<(), String> {
        let (Some(gpu), Some(figs)) = (&self.gpu, &self.figures) else { return Err("no graphics adapter".into()) };
        let run = Self::run_view(&self.state, self.selected_grasp);
        let cam = Some(self.orbit.camera(w, h));
        let f = frame_3d(&figs.graphics, &self.state.scene, &run, View::Overview, &self.layers, w, h, cam)
            .map_err(|e| e.to_string())?;
        let mut img = figs.multi.render(gpu.ctx, &f, false).map_err(|e| e.to_string())?.image;
        crate::render::views::paint_colour_bar(&mut img, "likelihood / score", [20, 20, 20]);
        img.save(path).map_err(|e| format!("{}: {e}", path.display()))
    }

    fn right_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Verdict");
        match self.state.analysis.as_deref() {
            Some(an) => {
                let v = &an.verdict;
                let (text, colour) = match v.decision {
                    crate::analysis::Decision::Grasp => ("GRASP", egui::Color32::from_rgb(40, 160, 70)),
                    crate::analysis::Decision::ObserveAgain => ("OBSERVE AGAIN", egui::Color32::from_rgb(220, 140, 20)),
                    crate::analysis::Decision::NoFit => ("NO FIT", egui::Color32::from_rgb(210, 50, 50)),
                };
                ui.label(egui::RichText::new(text).strong().size(20.0).color(colour));
                ui.label(format!(
                    "position σ {:.1} mm · orientation σ {:.1}° / {:.1}°",
                    v.position_std_m * 1e3,
                    v.rotation_std_1_deg,
                    v.rotation_std_2_deg
                ));
                if let Some(f) = &v.fit {
                    ui.label(format!("fit ratio {:.2} (kept RMS {:.1} mm)", f.ratio, f.kept_rms_m * 1e3));
                }
                for r in &v.reasons {
                    ui.label(format!("• {r}"));
                }
                if let Some(est) = self.state.estimate.as_deref() {
                    ui.label(format!("{} particles, {} clusters", est.particles.len(), an.clusters.len()));
                }
            }
            None => {
                ui.label("—");
            }
        }
        ui.separator();
        ui.heading("Stages");
        egui::Grid::new("timings").striped(true).show(ui, |ui| {
            ui.strong("stage");
            ui.strong("ms");
            ui.strong("runs");
            ui.end_row();
            for s in Stage::ALL {
                ui.label(s.name());
                if self.state.has(s) {
                    ui.label(format!("{:.0}", self.state.wall_ms[s as usize]));
                } else if self.running.is_some() {
                    ui.label("…");
                } else {
                    ui.label("—");
                }
                ui.label(self.state.executions[s as usize].to_string());
                ui.end_row();
            }
        });
        if let Some(ms) = self.window_frame_ms {
            ui.label(format!("window frame {ms:.0} ms · 3-D view {:.0} ms · stereo view {:.0} ms", self.view3d_last_ms, self.stereo_ms))
                .on_hover_text("the last frame's time (UI, tessellation, drawing), the last 3-D repaint within it, and the stereo pictures' time on their own thread");
        }
        ui.separator();
        egui::CollapsingHeader::new("Plots").default_open(false).show(ui, |ui| self.plots(ui));
        ui.separator();
        ui.heading("Grasps");
        let Some(g) = self.state.grasp.clone() else {
            ui.label("—");
            return;
        };
        let order = grasp_order(&g, self.grasp_sort);
        let best = g.best.map_or_else(|| "none kept".to_string(), |b| format!("#{b}"));
        ui.label(format!("{} candidates, {} hypotheses; best {best}", g.candidates.len(), g.hypotheses));
        egui::ScrollArea::vertical().id_salt("grasp table").max_height(320.0).show(ui, |ui| {
            egui::Grid::new("grasps").striped(true).show(ui, |ui| {
                for (k, h) in ["#", "approach", "roll", "offset", "score", "status"].into_iter().enumerate() {
                    let mark = match self.grasp_sort {
                        (c, true) if c == k => " ⬇",
                        (c, false) if c == k => " ⬆",
                        _ => "",
                    };
                    let header = egui::Button::new(egui::RichText::new(format!("{h}{mark}")).strong()).frame(false);
                    if ui.add(header).on_hover_text("sort by this column (again: reverse)").clicked() {
                        self.grasp_sort = if self.grasp_sort.0 == k { (k, !self.grasp_sort.1) } else { (k, k == 4) };
                    }
                }
                ui.end_row();
                for i in order {
                    let c = &g.candidates[i];
                    let sel = self.selected_grasp == Some(i);
                    if ui.selectable_label(sel, i.to_string()).clicked() {
                        self.selected_grasp = if sel { None } else { Some(i) };
                    }
                    let a = c.candidate.approach;
                    ui.label(format!("{:+.1} {:+.1} {:+.1}", a[0], a[1], a[2]));
                    ui.label(c.candidate.roll.to_string());
                    ui.label(c.candidate.offset.to_string());
                    ui.label(format!("{:.3}", c.score));
                    ui.label(if c.status == "ok" { "ok".to_string() } else { c.status.chars().take(18).collect() })
                        .on_hover_text(&c.status);
                    ui.end_row();
                }
            });
        });
        if let Some(s) = self.selected_grasp.and_then(|s| g.candidates.get(s)) {
            let ok = s.outcomes.iter().filter(|&&o| o).count();
            ui.label(format!("selected: succeeds on {ok} of {} hypotheses", s.outcomes.len()));
        }
        if let Some(text) = self.picked_particle_text() {
            ui.separator();
            ui.label(text);
        }
    }

    /// The filter's per-iteration statistics, the weights' histogram, the sorted grasp scores
    /// and the Eq. 10 cost along both paths.
    fn plots(&self, ui: &mut egui::Ui) {
        use egui_plot::{Bar, BarChart, Legend, Line, Plot};
        let h = 140.0;
        if let Some(est) = self.state.estimate.as_deref() {
            ui.label("filter iterations: best potential (log₁₀), kept neighbourhoods / 10, δ_pos (mm)");
            let series = |f: &dyn Fn(&crate::estimation::IterationStats) -> f64| -> Vec<[f64; 2]> {
                est.iterations.iter().map(|it| [it.iteration as f64, f(it)]).collect()
            };
            Plot::new("iterations").height(h).legend(Legend::default()).show(ui, |p| {
                p.line(Line::new("log₁₀ best potential", series(&|it| it.best_potential.max(1e-9).log10())));
                p.line(Line::new("neighbourhoods / 10", series(&|it| it.neighbourhoods_kept as f64 / 10.0)));
                p.line(Line::new("δ_pos (mm)", series(&|it| it.delta_pos_m * 1e3)));
                p.line(Line::new("log₁₀ T", series(&|it| it.temperature.max(1e-9).log10())));
            });
            ui.label("particle weights (log₁₀, histogram)");
            let logs: Vec<f64> = est.particles.iter().map(|p| p.weight.max(1e-300).log10()).collect();
            let lo = logs.iter().copied().fold(f64::INFINITY, f64::min).max(-30.0);
            let hi = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let bins = 30usize;
            let width = ((hi - lo) / bins as f64).max(1e-6);
            let mut counts = vec![0usize; bins];
            for &l in &logs {
                counts[(((l.max(lo) - lo) / width) as usize).min(bins - 1)] += 1;
            }
            let bars = counts
                .iter()
                .enumerate()
                .map(|(i, &c)| Bar::new(lo + (i as f64 + 0.5) * width, c as f64).width(width))
                .collect();
            Plot::new("weights").height(h).show(ui, |p| p.bar_chart(BarChart::new("particles", bars)));
        }
        if let Some(g) = self.state.grasp.as_deref() {
            ui.label("grasp scores, sorted (green: kept, grey: dropped)");
            let mut order: Vec<usize> = (0..g.candidates.len()).collect();
            order.sort_by(|&a, &b| g.candidates[b].score.total_cmp(&g.candidates[a].score).then(a.cmp(&b)));
            let (mut ok, mut dropped) = (Vec::new(), Vec::new());
            for (rank, &i) in order.iter().enumerate() {
                let c = &g.candidates[i];
                let bar = Bar::new(rank as f64, c.score.max(0.002)).width(0.8);
                if c.status == "ok" {
                    ok.push(bar);
                } else {
                    dropped.push(bar);
                }
            }
            Plot::new("scores").height(h).show(ui, |p| {
                p.bar_chart(BarChart::new("kept", ok).color(egui::Color32::from_rgb(40, 160, 70)));
                p.bar_chart(BarChart::new("dropped", dropped).color(egui::Color32::GRAY));
            });
        }
        if let Some(Some(plan)) = self.state.planning.as_deref() {
            ui.label("Eq. 10 cost along the paths (T-RRT blue, RRT-Connect orange)");
            let pts = |r: &crate::planning::PathReport| -> Vec<[f64; 2]> {
                let n = r.cost.len().max(2) as f64 - 1.0;
                r.cost.iter().enumerate().filter_map(|(i, c)| c.map(|c| [i as f64 / n, c])).collect()
            };
            Plot::new("cost").height(h).legend(Legend::default()).show(ui, |p| {
                p.line(Line::new("T-RRT", pts(&plan.result)).color(egui::Color32::from_rgb(30, 80, 220)));
                if let Some(b) = &plan.baseline {
                    p.line(Line::new("RRT-Connect", pts(b)).color(egui::Color32::from_rgb(240, 130, 20)));
                }
            });
        }
    }

    fn central(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.selectable_value(&mut self.tab, Tab::Scene3d, "3-D");
            ui.selectable_value(&mut self.tab, Tab::Stereo, "Stereo");
            ui.selectable_value(&mut self.tab, Tab::Both, "Both");
            ui.separator();
            let candidates = self.state.grasp.as_ref().map_or(144, |g| g.candidates.len());
            layers_ui::toolbar(ui, &mut self.layers, candidates);
            ui.separator();
            let scene = self.state.scene.clone();
            ui.menu_button("Camera", |ui| {
                let presets = [
                    ("overview (reset)", Orbit::overview(&scene)),
                    ("from the stereo cameras", Orbit::from_cameras(&scene)),
                    ("top", Orbit::from_direction(&scene, Vector3::new(0.01, 0.0, 1.0), 0.8)),
                    ("side", Orbit::from_direction(&scene, Vector3::new(0.0, -1.0, 0.15), 0.8)),
                    ("particle close-up", Orbit::from_direction(&scene, Vector3::new(0.9, -0.8, 0.65), 0.35)),
                ];
                for (name, orbit) in presets {
                    if ui.button(name).clicked() {
                        self.orbit = orbit;
                        ui.close();
                    }
                }
            })
            .response
            .on_hover_text("drag: orbit · right/middle drag: pan · scroll: zoom · click: pick a grasp or particle");
        });
        let avail = egui::vec2(ui.max_rect().width().min(ui.available_width()), ui.available_height());
        let ppp = ui.ctx().pixels_per_point();
        match self.tab {
            Tab::Scene3d => self.show_3d(ui, avail, ppp),
            Tab::Stereo => self.show_stereo(ui, avail),
            Tab::Both => {
                let top = egui::vec2(avail.x, avail.y * 0.62);
                self.show_3d(ui, top, ppp);
                self.show_stereo(ui, egui::vec2(avail.x, avail.y * 0.36));
            }
        }
    }

    /// What a click at pixel `at` of the 3-D view (`width`×`height`, the orbit camera) hits: the
    /// nearest drawn grasp (its palm) within 12 px, else the nearest drawn particle within 8 px.
    pub fn pick(&self, at: [f64; 2], width: u32, height: u32) -> Option<Picked> {
        let cam = self.orbit.camera(width, height);
        let near = |p: &Vector3<f64>| cam.project(p).map(|q| ((q.x - at[0]).powi(2) + (q.y - at[1]).powi(2)).sqrt());
        let closest = |items: &mut dyn Iterator<Item = (usize, Vector3<f64>)>, within: f64| {
            items
                .filter_map(|(i, p)| near(&p).map(|d| (d, i)))
                .filter(|(d, _)| *d <= within)
                .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
                .map(|(_, i)| i)
        };
        // The grasps as the 3-D view draws them (the layers and the selection applied).
        let run = Self::run_view(&self.state, self.selected_grasp);
        if let Some(g) = run.grasp {
            let (chosen, ghosts) = crate::render::views::drawn_grasps(&run, &self.layers);
            let mut items =
                chosen.into_iter().chain(ghosts).map(|i| (i, g.candidates[i].candidate.pose.translation.vector));
            if let Some(i) = closest(&mut items, 12.0) {
                return Some(Picked::Grasp(i));
            }
        }
        let drawn = if self.layers.particles.is_some() { run.particles } else { &[] };
        let mut items = drawn.iter().enumerate().map(|(i, p)| (i, p.pose.translation.vector));
        closest(&mut items, 8.0).map(Picked::Particle)
    }

    /// The picked particle's pose, weight and cluster, as the right panel shows it.
    pub fn picked_particle_text(&self) -> Option<String> {
        let i = self.picked_particle?;
        let est = self.state.estimate.as_deref()?;
        let p = est.particles.get(i)?;
        let t = p.pose.translation.vector;
        let (r, pi, y) = p.pose.rotation.euler_angles();
        let total: f64 = est.particles.iter().map(|q| q.weight).sum();
        let cluster = self
            .state
            .analysis
            .as_deref()
            .and_then(|an| an.clusters.iter().position(|c| c.members.contains(&i)))
            .map_or_else(|| "—".to_string(), |c| c.to_string());
        Some(format!(
            "particle #{i}{}: position [{:.1}, {:.1}, {:.1}] mm, rpy [{:.1}, {:.1}, {:.1}]°, weight {:.3e} ({:.2} % of the total), cluster {cluster}",
            if i == est.most_likely { " (most likely)" } else { "" },
            t.x * 1e3,
            t.y * 1e3,
            t.z * 1e3,
            r.to_degrees(),
            pi.to_degrees(),
            y.to_degrees(),
            p.weight,
            100.0 * p.weight / total.max(1e-300)
        ))
    }

    /// Applies a click of the 3-D view: selects the grasp or shows the particle it hit.
    pub fn click_3d(&mut self, at: [f64; 2], width: u32, height: u32) {
        match self.pick(at, width, height) {
            Some(Picked::Grasp(i)) => {
                self.selected_grasp = Some(i);
                self.picked_particle = None;
            }
            Some(Picked::Particle(i)) => self.picked_particle = Some(i),
            None => self.picked_particle = None,
        }
    }

    fn show_3d(&mut self, ui: &mut egui::Ui, size: egui::Vec2, ppp: f32) {
        let px = [(size.x * ppp) as u32, (size.y * ppp) as u32];
        let Some(picture) = self.update_view3d(px) else {
            ui.label(
                "no graphics adapter: the 3-D view needs wgpu (install Mesa's drivers on a machine without a GPU)",
            );
            return;
        };
        let (rect, r) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        picture.paint(ui.painter(), rect);
        let before = self.orbit;
        if r.clicked() {
            if let Some(pos) = r.interact_pointer_pos() {
                let local = (pos - r.rect.min) * ppp;
                self.click_3d([local.x as f64, local.y as f64], px[0].clamp(16, 4096), px[1].clamp(16, 4096));
            }
        }
        if r.dragged_by(egui::PointerButton::Primary) {
            let d = r.drag_delta();
            self.orbit.yaw -= d.x as f64 * 0.01;
            self.orbit.pitch = (self.orbit.pitch + d.y as f64 * 0.01).clamp(-1.5, 1.5);
        }
        if r.dragged_by(egui::PointerButton::Secondary) || r.dragged_by(egui::PointerButton::Middle) {
            let d = r.drag_delta();
            let eye = self.orbit.eye();
            let fwd = (self.orbit.target - eye).normalize();
            let right = fwd.cross(&Vector3::z()).try_normalize(1e-9).unwrap_or(Vector3::x());
            let up = right.cross(&fwd);
            let k = self.orbit.distance * 0.0015;
            self.orbit.target += (-right * d.x as f64 + up * d.y as f64) * k;
        }
        if r.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.orbit.distance = (self.orbit.distance * (1.0 - scroll as f64 * 0.002)).clamp(0.05, 20.0);
            }
        }
        // A moving camera is drawn at half resolution; the frame after it stops, at full.
        let moved = self.orbit != before;
        if moved || self.orbiting {
            ui.ctx().request_repaint();
        }
        self.orbiting = moved;
    }

    fn show_stereo(&mut self, ui: &mut egui::Ui, size: egui::Vec2) {
        let Some((l, r)) = self.update_stereo() else {
            ui.label("stereo view unavailable");
            return;
        };
        let aspect = l.size[1] as f32 / l.size[0].max(1) as f32;
        let width = size.x.min(ui.available_width());
        let w = (width / 2.0 - 6.0).min(size.y / aspect.max(1e-3)).max(16.0);
        let s = egui::vec2(w, w * aspect);
        ui.horizontal(|ui| {
            for p in [l, r] {
                let (rect, _) = ui.allocate_exact_size(s, egui::Sense::hover());
                p.paint(ui.painter(), rect);
            }
        });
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
        ..Default::default()
    };
    eframe::run_native(
        "posegrasp",
        options,
        Box::new(move |cc| {
            let gpu = cc.wgpu_render_state.as_ref().map(Gpu::from_eframe);
            let ctx = cc.egui_ctx.clone();
            let wake = move || ctx.request_repaint();
            let mut bench = Workbench::new(scene, gpu, wake);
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
