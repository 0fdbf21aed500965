//! The workbench's panels: the whole window's layout, the parameters (left: one section per
//! stage, "Run from", Cancel, progress, errors; export), the results (right: verdict, stage
//! timings, plots, the sortable grasp table) and the grasp table's order.

use super::*;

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

impl Workbench {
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
            if self.auto_run_waiting() {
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

    pub(super) fn left_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("posegrasp");
        let verdict = super::openable(Path::new(&self.path_field));
        ui.horizontal(|ui| {
            let r = ui.add(
                egui::TextEdit::singleline(&mut self.path_field)
                    .desired_width(220.0)
                    .hint_text("scene, cloud, mesh or URDF"),
            );
            let entered = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            let clicked = ui
                .add_enabled(verdict.is_ok(), egui::Button::new("Open"))
                .on_hover_text("or press Enter in the field; files can also be dropped on the window")
                .clicked();
            if verdict.is_ok() && (entered || clicked) {
                let p = PathBuf::from(&self.path_field);
                match self.open(&p) {
                    Ok(()) => self.message = Some(format!("opened {}", p.display())),
                    Err(e) => self.last_error = Some(e),
                }
            }
        });
        if let (false, Err(e)) = (self.path_field.is_empty(), &verdict) {
            ui.colored_label(egui::Color32::from_rgb(220, 50, 50), e);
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
                self.cancelled(format!("{stage}: cancelled (the results before it are kept)"));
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
        for (title, key, stage) in super::panel_sections() {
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

    pub(super) fn export_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.save_field).hint_text("folder or file").desired_width(200.0));
        });
        let target = PathBuf::from(&self.save_field);
        // Wrapped: the three buttons are wider than the panel at its default width.
        ui.horizontal_wrapped(|ui| {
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
            if ui
                .button("report.json + particles.csv + plots")
                .on_hover_text(
                    "the run's report, its particles and the stage plots (PNG), as `posegrasp run` writes them",
                )
                .clicked()
            {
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

    pub(super) fn save_report(&self, dir: &Path) -> Result<String, String> {
        let rep = self.state.report().ok_or("the run is not complete")?;
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        crate::pipeline::write_json(&dir.join("report.json"), &rep).map_err(|e| crate::report::chain(&e))?;
        if let (Some(est), Some(an)) = (&self.state.estimate, &self.state.analysis) {
            crate::pipeline::write_particles_csv(&dir.join("particles.csv"), est, an)
                .map_err(|e| crate::report::chain(&e))?;
        }
        let (est, grasp) = (self.state.estimate.as_deref(), self.state.grasp.as_deref());
        let planning = self.state.planning.as_deref().and_then(Option::as_ref);
        let plots = match (est, grasp) {
            (Some(est), Some(grasp)) => {
                crate::pipeline::plots::write_stage_plots(dir, est, grasp, planning, &Default::default())
                    .map_err(|e| crate::report::chain(&e))?
                    .0
                    .len()
            }
            _ => 0,
        };
        Ok(format!("wrote report.json, particles.csv and {plots} stage plots into {}", dir.display()))
    }

    pub(super) fn right_panel(&mut self, ui: &mut egui::Ui) {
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
                if let Some(est) = self.state.estimate.as_deref() {
                    let set = self.state.cloud.as_deref().map(|c| &c.first().noise);
                    ui.label(format!("noise: {}", noise_words(&est.noise, set)));
                    if let Some(w) = est.outlier_weight {
                        ui.label(format!("false matches (estimated): {:.1} %", w * 100.0)).on_hover_text(
                            "the share ε of the evidence mixture at the most likely pose (filter.evidence_mixture)",
                        );
                    }
                }
                if let Some(f) = &v.fit {
                    let widened =
                        self.state.estimate.as_deref().filter(|e| e.noise_scale > 1.0).map_or(String::new(), |e| {
                            format!("; particles weighed at T = {:.2}", e.noise_scale.powi(2))
                        });
                    ui.label(format!("fit ratio {:.2} (kept RMS {:.1} mm{widened})", f.ratio, f.kept_rms_m * 1e3));
                }
                for r in &v.reasons {
                    ui.label(format!("• {r}"));
                }
                if !v.competing_modes.is_empty() {
                    ui.label("competing modes (not related by a symmetry):");
                    for c in &v.competing_modes {
                        ui.label(format!(
                            "  {:.0} mm, {:.0}° away · likelihood 1 : {:.3}",
                            c.distance_m * 1e3,
                            c.angle_deg,
                            1.0 / c.likelihood_ratio
                        ));
                    }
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
        egui::CollapsingHeader::new("Measurements and next best view")
            .id_salt("nbv")
            .default_open(false)
            .show(ui, |ui| self.views_ui(ui));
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
            egui::Grid::new("grasps").show(ui, |ui| {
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
                    ui.label(c.status.as_str().chars().take(18).collect::<String>()).on_hover_text(c.status.as_str());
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

    /// The measurement sets of the cloud, and the candidate views: score them, take one.
    pub(super) fn views_ui(&mut self, ui: &mut egui::Ui) {
        if let Some(c) = self.state.cloud.as_deref() {
            egui::Grid::new("sets").striped(true).show(ui, |ui| {
                ui.strong("set");
                ui.strong("points");
                ui.strong("noise");
                ui.strong("viewpoint");
                ui.end_row();
                for s in &c.sets {
                    ui.label(&s.source);
                    ui.label(s.points.len().to_string());
                    ui.label(match &s.noise {
                        crate::estimation::SensorNoise::Stereo { pixel_noise_px } => {
                            format!("stereo {pixel_noise_px} px")
                        }
                        crate::estimation::SensorNoise::File => "file covariances".into(),
                        crate::estimation::SensorNoise::Isotropic { sigma_m } => format!("σ {:.1} mm", sigma_m * 1e3),
                        crate::estimation::SensorNoise::Common => "filter σ".into(),
                    });
                    ui.label(
                        s.viewpoint.map_or("none (touch)".into(), |v| format!("[{:.2}, {:.2}, {:.2}]", v.x, v.y, v.z)),
                    );
                    ui.end_row();
                }
            });
            for w in &c.report.warnings {
                ui.colored_label(egui::Color32::from_rgb(200, 120, 0), w);
            }
        }
        let ready = self.state.has(Stage::Grasp) && self.state.has(Stage::Analysis) && self.running.is_none();
        if ui
            .add_enabled(ready, egui::Button::new("Score candidate views"))
            .on_hover_text("the [nbv] candidates scored by the best grasp's expected success after each view")
            .clicked()
        {
            if let Err(e) = self.score_views() {
                self.last_error = Some(e);
            }
        }
        let Some(r) = self.nbv_report().cloned() else { return };
        ui.label(format!(
            "{} views over {} hypotheses ({:.0} ms); the best grasp succeeds with {:.3} today",
            r.views.len(),
            r.hypotheses,
            r.wall_ms,
            r.current_success
        ));
        let mut take = None;
        egui::Grid::new("nbv_views").striped(true).show(ui, |ui| {
            ui.strong("rig at");
            ui.strong("expected");
            ui.strong("spread");
            ui.strong("seen");
            ui.end_row();
            for (k, v) in r.views.iter().enumerate().take(8) {
                ui.label(format!("[{:.2}, {:.2}, {:.2}]", v.position[0], v.position[1], v.position[2]));
                ui.label(format!("{:.3} ({:+.3})", v.expected_success, v.gain));
                ui.label(format!("{:.1} mm", v.expected_spread_m * 1e3));
                ui.label(v.visible_points.to_string());
                if ui.add_enabled(v.usable && self.running.is_none(), egui::Button::new("take this view")).clicked() {
                    take = Some(k);
                }
                ui.end_row();
            }
        });
        for f in &r.refused {
            ui.label(format!(
                "refused [{:.2}, {:.2}, {:.2}]: {}",
                f.position[0], f.position[1], f.position[2], f.reason
            ));
        }
        if let Some(k) = take {
            if let Err(e) = self.take_view(k) {
                self.last_error = Some(e);
            }
        }
    }

    /// The filter's per-iteration statistics, the weights' histogram, the sorted grasp scores
    /// and the Eq. 10 cost along both paths.
    pub(super) fn plots(&self, ui: &mut egui::Ui) {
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
            let (lo, width, counts) = crate::pipeline::plots::weight_histogram(est, 30);
            let bars = counts
                .iter()
                .enumerate()
                .map(|(i, &c)| Bar::new(lo + (i as f64 + 0.5) * width, c as f64).width(width))
                .collect();
            Plot::new("weights").height(h).show(ui, |p| p.bar_chart(BarChart::new("particles", bars)));
        }
        if let Some(g) = self.state.grasp.as_deref() {
            ui.label("grasp scores, sorted (green: kept, grey: dropped)");
            let (mut ok, mut dropped) = (Vec::new(), Vec::new());
            for (rank, (score, kept)) in crate::pipeline::plots::sorted_scores(g).into_iter().enumerate() {
                let bar = Bar::new(rank as f64, score.max(0.002)).width(0.8);
                if kept {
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
            let pts = crate::pipeline::plots::path_cost;
            Plot::new("cost").height(h).legend(Legend::default()).show(ui, |p| {
                p.line(Line::new("T-RRT", pts(&plan.result)).color(egui::Color32::from_rgb(30, 80, 220)));
                if let Some(b) = &plan.baseline {
                    p.line(Line::new("RRT-Connect", pts(b)).color(egui::Color32::from_rgb(240, 130, 20)));
                }
            });
        }
    }
}

/// The noise model the filter weighed with, in words (the Verdict panel).
fn noise_words(
    noise: &crate::estimation::scaling_series::NoiseModel,
    sensor: Option<&crate::estimation::SensorNoise>,
) -> String {
    use crate::estimation::scaling_series::NoiseModel;
    use crate::estimation::SensorNoise;
    match noise {
        NoiseModel::Common { sigma_m } => {
            format!("σ {:.1} / {:.1} / {:.1} mm for every point", sigma_m[0] * 1e3, sigma_m[1] * 1e3, sigma_m[2] * 1e3)
        }
        NoiseModel::PerPoint { schedule_sigma_m, .. } => {
            let from = match sensor {
                Some(SensorNoise::Stereo { pixel_noise_px }) => format!("stereo, {pixel_noise_px} px"),
                Some(SensorNoise::File) => "the cloud file's".to_string(),
                _ => "given".to_string(),
            };
            format!("each point's own ({from}; median σ along the rays {:.1} mm)", schedule_sigma_m * 1e3)
        }
    }
}
