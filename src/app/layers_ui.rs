//! The layer toggles of the 3-D view: the common ones in the toolbar (cloud, particle style,
//! which grasps, paths) and every layer in the "Layers" menu.

use super::{GraspSet, Layers, ParticleStyle};
use eframe::egui;

/// The particle style combo: off or one of the styles.
fn particles_combo(ui: &mut egui::Ui, layers: &mut Layers) {
    let label = ui.label("particles").id;
    let name = layers.particles.map_or("off", ParticleStyle::name);
    egui::ComboBox::from_id_salt("particle style")
        .selected_text(name)
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut layers.particles, None, "off");
            for s in ParticleStyle::ALL {
                ui.selectable_value(&mut layers.particles, Some(s), s.name());
            }
        })
        .response
        .labelled_by(label);
}

/// The grasp set combo (off, all, feasible, top N) and N.
fn grasps_combo(ui: &mut egui::Ui, layers: &mut Layers, candidates: usize) {
    let name = match layers.grasps {
        None => "off".to_string(),
        Some(GraspSet::All) => "all".into(),
        Some(GraspSet::Feasible) => "feasible".into(),
        Some(GraspSet::Top(n)) => format!("top {n}"),
    };
    let top = match layers.grasps {
        Some(GraspSet::Top(n)) => n,
        _ => 6,
    };
    let label = ui.label("grasps").id;
    egui::ComboBox::from_id_salt("grasp set")
        .selected_text(name)
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut layers.grasps, None, "off");
            ui.selectable_value(&mut layers.grasps, Some(GraspSet::All), "all (rejected ones faint)");
            ui.selectable_value(&mut layers.grasps, Some(GraspSet::Feasible), "feasible");
            ui.selectable_value(&mut layers.grasps, Some(GraspSet::Top(top)), "top N");
        })
        .response
        .labelled_by(label)
        .on_hover_text("the chosen grasp (selected, else the one planned for, else the best) is always drawn solid");
    if let Some(GraspSet::Top(n)) = &mut layers.grasps {
        ui.add(egui::DragValue::new(n).range(1..=candidates.max(1))).labelled_by(label);
    }
}

/// The toolbar's toggles and the full menu; `candidates` bounds N.
pub fn toolbar(ui: &mut egui::Ui, layers: &mut Layers, candidates: usize) {
    ui.checkbox(&mut layers.cloud, "cloud");
    particles_combo(ui, layers);
    grasps_combo(ui, layers, candidates);
    let mut paths = layers.trrt || layers.rrt_connect;
    if ui.checkbox(&mut paths, "paths").on_hover_text("T-RRT (blue) and RRT-Connect (orange)").changed() {
        layers.trrt = paths;
        layers.rrt_connect = paths;
    }
    ui.menu_button("Layers", |ui| menu(ui, layers));
}

/// Every layer.
fn menu(ui: &mut egui::Ui, l: &mut Layers) {
    ui.checkbox(&mut l.table, "table");
    ui.checkbox(&mut l.robot, "robot (at the start, or along the path: see ▶ play path)");
    ui.checkbox(&mut l.true_pose, "true pose");
    ui.add_enabled(l.true_pose, egui::Checkbox::new(&mut l.true_see_through, "  see-through"));
    ui.separator();
    ui.checkbox(&mut l.cloud, "cloud");
    ui.add_enabled(l.cloud, egui::Slider::new(&mut l.cloud_px, 1.0..=12.0).text("point size (px)"));
    ui.checkbox(&mut l.noise_ellipsoids, "points' 2σ noise ellipsoids (each point's own covariance)");
    ui.horizontal(|ui| particles_combo(ui, l));
    ui.add_enabled(
        l.particles == Some(ParticleStyle::Frames),
        egui::Slider::new(&mut l.particle_size, 0.05..=1.0).text("frame length (object radii)"),
    );
    ui.checkbox(&mut l.most_likely, "most likely pose (green ghost)");
    ui.checkbox(&mut l.mean_pose, "mean pose (violet ghost)");
    ui.separator();
    ui.checkbox(&mut l.ellipsoid, "3σ position ellipsoid");
    ui.checkbox(&mut l.position_axes, "position principal axes (±3σ)");
    ui.checkbox(&mut l.orientation_axes, "orientation axes");
    ui.separator();
    ui.checkbox(&mut l.approach, "approach line of the chosen grasp");
    ui.checkbox(&mut l.trrt, "T-RRT path (blue)");
    ui.checkbox(&mut l.rrt_connect, "RRT-Connect path (orange)");
    ui.checkbox(&mut l.arm_ghosts, "arm ghosts along the T-RRT path");
}
