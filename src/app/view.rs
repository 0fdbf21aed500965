//! The central views of the workbench: the orbiting camera, the 3-D view painted into a picture
//! when what it shows changes (half resolution while the camera moves or a stage runs), the
//! stereo pictures asked of their painter thread, click-picking, the path playback (the robot
//! moved along its planned path, `Layers::robot_at`), and the current view exported.

use super::*;

/// The path playback's time from the start configuration to the grasp (s).
pub const PLAYBACK_S: f64 = 4.0;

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

/// The 3-D view: the picture the interactive renderer draws into, and what it was drawn from.
pub(super) struct View3d {
    pub(super) shown: blit::Picture,
    pub(super) size: [u32; 2],
    /// The inputs it was drawn from (redrawn when they change).
    pub(super) key: Option<(Orbit, Layers, u64, Option<usize>)>,
}

/// What the stereo view shows of a run (the artifacts held, compared by identity).
#[derive(Clone)]
pub(super) struct StereoInputs {
    pub(super) id: u64,
    pub(super) scene: Arc<Scene>,
    pub(super) cloud: Option<Arc<crate::pipeline::CloudArtifact>>,
    pub(super) estimate: Option<Arc<crate::estimation::Estimate>>,
    /// The layers the stereo view takes from the 3-D view's (its sizes are its own).
    pub(super) layers: (bool, Option<ParticleStyle>),
}

impl StereoInputs {
    fn of(state: &RunState, layers: &Layers, id: u64) -> Self {
        Self {
            id,
            scene: state.scene.clone(),
            cloud: state.cloud.clone(),
            estimate: state.estimate.clone(),
            layers: (layers.cloud, layers.particles),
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

impl Workbench {
    /// The artifacts as the views take them, `selected` drawn as the chosen grasp.
    pub(super) fn run_view(state: &RunState, selected: Option<usize>) -> RunView<'_> {
        let est = state.estimate.as_deref();
        RunView {
            particles: est.map(|e| e.particles.as_slice()).unwrap_or(&[]),
            most_likely: est.map(|e| e.most_likely),
            cloud: state.cloud.as_deref().map(|c| c.points()).unwrap_or(&[]),
            cloud_covariance: state.cloud.as_deref().and_then(|c| c.covariance()),
            analysis: state.analysis.as_deref(),
            grasp: state.grasp.as_deref(),
            selected_grasp: selected,
            planning: state.planning.as_deref().and_then(|p| p.as_ref()),
            images: state.cloud.as_deref().and_then(|c| c.images.as_deref()),
        }
    }

    /// Paints the 3-D view into its texture at `size` when its inputs changed.
    pub(super) fn update_view3d(&mut self, size: [u32; 2]) -> Option<blit::Picture> {
        let gpu = self.gpu.clone()?;
        // Half resolution while the camera moves or the worker runs (it shares the CPU).
        let slot = usize::from(self.orbiting || self.running.is_some());
        let size = [(size[0] >> slot).clamp(16, 4096), (size[1] >> slot).clamp(16, 4096)];
        let key = (self.orbit, self.layers, self.generation, self.selected_grasp);
        let device = &gpu.ctx.device;
        if self.view3d[slot].as_ref().is_none_or(|v| v.size != size) {
            let shown = blit::Picture::target(device, &gpu.egui.read(), size, "workbench 3-D view")?;
            self.view3d[slot] = Some(View3d { shown, size, key: None });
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
            let view = v3.shown.texture.create_view(&Default::default());
            match frame.and_then(|f| figs.interactive().paint(gpu.ctx, &f, &view)) {
                Ok(()) => {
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
    /// While a run (running, or about to start after an edit) has not yet re-estimated, the last
    /// pictures stay: painting the view without particles would only take the cores from the
    /// filter, and be replaced moments later.
    pub(super) fn update_stereo(&mut self) -> Option<(blit::Picture, blit::Picture)> {
        let painter = self.painter.as_ref()?;
        let run_coming = self.running.is_some() || self.auto_run_waiting();
        if run_coming && self.state.estimate.is_none() && self.stereo.is_some() {
            return self.stereo.clone();
        }
        let id = self.stereo_asked.as_ref().map_or(1, |a| a.id + 1);
        let want = StereoInputs::of(&self.state, &self.layers, id);
        if self.stereo_asked.as_ref().is_none_or(|a| !a.same(&want)) && painter.request(id, &self.state, self.layers) {
            self.stereo_asked = Some(want);
            self.stereo_pending = Some(id);
        }
        self.stereo.clone()
    }

    /// Takes the painter's finished pictures; true if any arrived.
    pub(super) fn poll_stereo(&mut self) -> bool {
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

    /// The current 3-D view (camera and layers) rendered offscreen at `w` × `h` with its colour bar.
    pub fn export_png(&self, path: &Path, w: u32, h: u32) -> Result<(), String> {
        let (Some(gpu), Some(figs)) = (&self.gpu, &self.figures) else { return Err("no graphics adapter".into()) };
        let run = Self::run_view(&self.state, self.selected_grasp);
        let cam = Some(self.orbit.camera(w, h));
        let f = frame_3d(&figs.graphics, &self.state.scene, &run, View::Overview, &self.layers, w, h, cam)
            .map_err(|e| crate::report::chain(&e))?;
        let raster = figs.multi.render(gpu.ctx, &f, false).map_err(|e| crate::report::chain(&e))?.image;
        let fig = crate::render::views::Figure3d::of(raster, View::Overview, &run);
        fig.png().save(path).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// The successful path the robot follows in the playback (T-RRT's, or the baseline's).
    fn playback_path(&self) -> Option<&crate::planning::PathReport> {
        let pl = self.state.planning.as_deref().and_then(|p| p.as_ref())?;
        crate::render::views::followed_path(pl, self.layers.robot_on_baseline)
    }

    /// Moves the playing robot on by the time since the last frame (the whole path in
    /// [`PLAYBACK_S`]); it stops at the grasp, or when there is no path to follow.
    pub fn advance_playback(&mut self, ctx: &egui::Context) {
        if !self.playing || self.playback_path().is_none() {
            self.playing = false;
            self.play_last = None;
            return;
        }
        let now = Instant::now();
        if let Some(last) = self.play_last {
            let step = now.duration_since(last).as_secs_f64() / PLAYBACK_S;
            self.layers.robot_at = (self.layers.robot_at + step).min(1.0);
        }
        self.play_last = Some(now);
        if self.layers.robot_at >= 1.0 {
            self.playing = false;
            self.play_last = None;
        } else {
            ctx.request_repaint();
        }
    }

    /// The playback's controls (when a path was planned): play / pause, the position along the
    /// path, and which path.
    fn playback_controls(&mut self, ui: &mut egui::Ui) {
        let play = if self.playing { "⏸ pause" } else { "▶ play path" };
        let hover =
            format!("moves the robot along the planned path at constant joint speed (end to end in {PLAYBACK_S} s)");
        if ui.button(play).on_hover_text(hover).clicked() {
            self.playing = !self.playing;
            self.play_last = None;
            if self.playing {
                self.layers.robot = true;
                if self.layers.robot_at >= 1.0 {
                    self.layers.robot_at = 0.0;
                }
            }
        }
        // Shown to two decimals without rounding the value (`fixed_decimals` would round it, and the
        // playback's small steps with it).
        let label = ui.label("along path").id;
        ui.spacing_mut().slider_width = 120.0;
        let slider = egui::Slider::new(&mut self.layers.robot_at, 0.0..=1.0).custom_formatter(|v, _| format!("{v:.2}"));
        let moved = ui
            .add(slider)
            .labelled_by(label)
            .on_hover_text("0: start configuration · 1: the grasp (joint-space arc length)");
        if moved.changed() {
            self.layers.robot = true;
            self.playing = false;
        }
        let planning = self.state.planning.as_deref().and_then(|p| p.as_ref());
        if planning.and_then(|p| crate::render::views::followed_path(p, true)).is_some()
            || self.layers.robot_on_baseline
        {
            let label = ui.label("following").id;
            let name = if self.layers.robot_on_baseline { "RRT-Connect" } else { "T-RRT" };
            egui::ComboBox::from_id_salt("followed path")
                .selected_text(name)
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut self.layers.robot_on_baseline, false, "T-RRT");
                    ui.selectable_value(&mut self.layers.robot_on_baseline, true, "RRT-Connect");
                })
                .response
                .labelled_by(label);
        }
    }

    pub(super) fn central(&mut self, ui: &mut egui::Ui) {
        self.advance_playback(ui.ctx());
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
        if self.playback_path().is_some() || self.layers.robot_on_baseline {
            ui.horizontal_wrapped(|ui| self.playback_controls(ui));
        }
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

    pub(super) fn show_3d(&mut self, ui: &mut egui::Ui, size: egui::Vec2, ppp: f32) {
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

    pub(super) fn show_stereo(&mut self, ui: &mut egui::Ui, size: egui::Vec2) {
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
