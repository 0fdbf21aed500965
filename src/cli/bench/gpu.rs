//! What needs a GPU device (llvmpipe here): the 3-D and capture renders, perception from rendered
//! pairs, and the workbench's frames.

use super::{time, Bench, Row};
use anyhow::{Context, Result};
use posegrasp::scene::Scene;
use std::sync::Arc;
use std::time::Instant;

/// One 3-D frame and both camera captures.
pub(super) fn render(b: &mut Bench) -> Result<()> {
    // Rendering (llvmpipe here): one 1280×720 3-D frame with the robot, 5,000 particle frames and
    // 144 grasp ghosts, read back; and the capture of both 640×480 camera images.
    match posegrasp::render::RenderContext::headless(None) {
        _ if !b.want("render") => {}
        Err(e) => eprintln!("render: skipped ({e})"),
        Ok(ctx) => {
            let mut sc = Scene::load(&b.scenes.join("box_front.toml"))?;
            sc.file.planning.baseline = false;
            let (mut rep, est, an) = posegrasp::pipeline::run_scene(&sc, &Default::default())?;
            let mut particles = est.particles.clone();
            let mut k = 0;
            while particles.len() < 5000 {
                let mut p = est.particles[k % est.particles.len()].clone();
                p.pose.translation.vector.z += 0.001 * ((k / est.particles.len()) as f64 + 1.0);
                particles.push(p);
                k += 1;
            }
            for (i, c) in rep.grasp.candidates.iter_mut().enumerate() {
                c.status = posegrasp::grasp::ranking::GraspStatus::Ok;
                c.score = (i as f64 * 0.37).fract();
            }
            let cloud = rep.sensor.cloud();
            // 5,000 particles: the estimate's, repeated.
            let run = posegrasp::render::views::RunView {
                particles: &particles,
                ..posegrasp::render::views::RunView::of_run(&rep, &est, &an, &cloud)
            };
            // Every candidate as a ghost.
            let layers = posegrasp::render::layers::Layers {
                grasps: Some(posegrasp::render::layers::GraspSet::Feasible),
                ..posegrasp::render::layers::Layers::of_view(
                    posegrasp::render::views::View::Overview,
                    Default::default(),
                )
            };
            let figs = posegrasp::render::views::Figures::new(&ctx, &sc)?;
            let view = posegrasp::render::views::View::Overview;
            let (median, min, _) = time(b.reps, || {
                figs.view_3d_with(&sc, &run, view, &layers, 1280, 720).map(|i| i.width() as usize).unwrap_or(0)
            });
            eprintln!(
                "render 3-D frame 1280×720, robot + {} particle frames + {} grasp ghosts ({}, {}× MSAA): median {median:.1} ms, min {min:.1} ms",
                particles.len(),
                rep.grasp.candidates.len(),
                ctx.describe(),
                figs.multi.samples()
            );
            b.rows.push(Row {
                case: "render 3-D frame 1280x720 (particles, grasp ghosts)".into(),
                points: particles.len(),
                triangles: rep.grasp.candidates.len(),
                median_ms: median,
                min_ms: min,
                p90_ms: None,
                particles: 0,
            });
            let eyes = [posegrasp::render::views::Eye::Left, posegrasp::render::views::Eye::Right];
            let (median, min, _) = time(b.reps, || eyes.iter().filter(|&&e| figs.capture(&sc, e).is_ok()).count());
            eprintln!(
                "render capture of both 640×480 camera images with depth: median {median:.1} ms, min {min:.1} ms"
            );
            b.rows.push(Row {
                case: "render capture left+right 640x480 with depth".into(),
                median_ms: median,
                min_ms: min,
                ..Default::default()
            });
        }
    }
    Ok(())
}

/// A rendered pair to its triangulated cloud.
pub(super) fn perception(b: &mut Bench) -> Result<()> {
    // Perception from images (paper §5.1): the rendered 640×480 pair of box_images and of the
    // cylinder to the triangulated cloud — segmentation from the default rectangle, features,
    // matching and triangulation; the rendering is not timed.
    if b.want("perception") {
        match posegrasp::render::RenderContext::headless(None) {
            Err(e) => eprintln!("perception: skipped ({e})"),
            Ok(ctx) => {
                for name in ["box_images.toml", "cylinder_front.toml"] {
                    let mut sc = Scene::load(&b.scenes.join(name))?;
                    sc.file.sensor.source = posegrasp::perception::SensorSource::Images;
                    let captures = posegrasp::render::views::RenderedCaptures::new(&ctx);
                    let (l, r) = posegrasp::pipeline::images::CaptureSource::capture(&captures, &sc)
                        .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
                    let roi = posegrasp::pipeline::images::projected_roi(&sc).context("the object is in view")?;
                    let calib = posegrasp::perception::calibration::StereoCalibration::from_rig(&sc.rig);
                    let masking = posegrasp::perception::stereo::Masking::Roi(roi);
                    let s = &sc.file.sensor;
                    let mut parts = (0.0, 0.0, 0);
                    let (median, min, _) = time(b.reps, || {
                        let p = posegrasp::perception::stereo::perceive(
                            &l,
                            &r,
                            &calib,
                            &masking,
                            &s.segmentation,
                            &s.matching,
                        )
                        .expect("perceives");
                        parts = (p.segment_ms, p.match_ms, p.cloud.matches.len());
                        p.cloud.matches.len()
                    });
                    eprintln!(
                        "perception {name}: two 640×480 images to {} points: median {median:.1} ms, min {min:.1} ms (last run: segmentation {:.1} ms, features + matching + triangulation {:.1} ms)",
                        parts.2, parts.0, parts.1
                    );
                    b.rows.push(Row {
                        case: format!("perception {name} 640x480 pair to cloud"),
                        points: parts.2,
                        median_ms: median,
                        min_ms: min,
                        ..Default::default()
                    });
                }
            }
        }
    }
    Ok(())
}

/// Whole-window frames and a filter edit to the updated view.
pub(super) fn workbench(b: &mut Bench) -> Result<()> {
    // The workbench: whole-window frames of box_front at 1600×1000 drawn offscreen. A frame's
    // time is the UI pass, tessellation and egui's draw with the GPU waited for (what a window
    // does before presenting); the read-back, which a window does not do, is timed apart.
    if b.want("workbench") {
        match posegrasp::app::headless::headless_gpu(None) {
            Err(e) => eprintln!("workbench: skipped ({e})"),
            Ok(gpu) => {
                use posegrasp::app::headless::FrameTimes;
                let sc = Scene::load(&b.scenes.join("box_front.toml"))?;
                let off = posegrasp::app::headless::Offscreen::new(gpu.clone(), 1600, 1000);
                // Woken by the worker and the painter, as a window's event loop is.
                let woken = Arc::new(std::sync::atomic::AtomicBool::new(false));
                let mut wb = posegrasp::app::Workbench::new(sc, Some(gpu), {
                    let woken = woken.clone();
                    move || woken.store(true, std::sync::atomic::Ordering::SeqCst)
                });
                wb.tab = posegrasp::app::Tab::Scene3d;
                wb.start();
                wb.wait_idle(std::time::Duration::from_secs(600));
                off.frame(&mut wb, vec![]).map_err(anyhow::Error::msg)?;
                let frame_ms = |t: &FrameTimes| t.ui_ms + t.tessellate_ms + t.egui_draw_ms;
                let mut cases: Vec<(&str, Vec<FrameTimes>)> = vec![];
                for (case, kind) in [
                    ("workbench frame 1600x1000, unchanged", 0),
                    ("workbench frame 1600x1000, 3-D re-painted", 1),
                    ("workbench frame 1600x1000, orbiting (half-resolution 3-D)", 2),
                    ("workbench frame 1600x1000, path playback (robot re-posed)", 3),
                ] {
                    let mut v = vec![];
                    for k in 0..b.reps.max(3) + 1 {
                        if kind == 3 {
                            wb.layers.robot_at = (0.05 * (k + 1) as f64).min(1.0);
                        } else if kind > 0 {
                            wb.orbit.yaw += 0.05;
                        }
                        wb.orbiting = kind == 2;
                        let t = off.frame_timed(&mut wb, vec![], true).map_err(anyhow::Error::msg)?.1;
                        if k > 0 {
                            v.push(t);
                        }
                    }
                    cases.push((case, v));
                }
                wb.orbiting = false;
                wb.layers.robot_at = 0.0;
                let median = |v: &mut Vec<f64>| {
                    v.sort_by(f64::total_cmp);
                    v[v.len() / 2]
                };
                for (case, v) in &cases {
                    let part = |f: &dyn Fn(&FrameTimes) -> f64| median(&mut v.iter().map(f).collect());
                    let (total, min) = (part(&frame_ms), v.iter().map(frame_ms).fold(f64::MAX, f64::min));
                    eprintln!(
                        "{case}: median {total:.1} ms (min {min:.1}) = UI pass {:.1} (of it the 3-D view built, uploaded and drawn {:.1}) + tessellation {:.1} + egui draw {:.1}; read-back {:.1} apart",
                        part(&|t| t.ui_ms),
                        part(&|t| t.view3d_ms),
                        part(&|t| t.tessellate_ms),
                        part(&|t| t.egui_draw_ms),
                        part(&|t| t.readback_ms),
                    );
                    b.rows.push(Row { case: case.to_string(), median_ms: total, min_ms: min, ..Default::default() });
                }
                // A filter edit to the updated view, the frames drawn meanwhile (the stages run on
                // the worker), and the stereo painter's time for the new estimate.
                wb.tab = posegrasp::app::Tab::Both;
                off.frame(&mut wb, vec![]).map_err(anyhow::Error::msg)?;
                let t = Instant::now();
                wb.set_param("filter.iterations", serde_json::json!(34)).map_err(anyhow::Error::msg)?;
                wb.start();
                let mut est_ms = None;
                let mut during = vec![];
                // Frames as an event loop draws them: when the UI asked for one, or when woken.
                let mut next = Instant::now();
                while wb.is_running() || wb.views_pending() {
                    if Instant::now() < next && !woken.swap(false, std::sync::atomic::Ordering::SeqCst) {
                        std::thread::sleep(std::time::Duration::from_millis(1));
                        continue;
                    }
                    let ft = off.frame_timed(&mut wb, vec![], true).map_err(anyhow::Error::msg)?.1;
                    next = Instant::now() + ft.repaint_after.min(std::time::Duration::from_secs(1));
                    during.push(frame_ms(&ft));
                    if est_ms.is_none() && wb.state.estimate.is_some() {
                        est_ms = Some(t.elapsed().as_secs_f64() * 1e3);
                    }
                }
                if let Some(ms) = est_ms {
                    let n = during.len();
                    let max = during.iter().copied().fold(0.0, f64::max);
                    let med = median(&mut during);
                    // The target is the filter's own time plus a margin: say both.
                    let filter = wb.state.wall_ms[posegrasp::pipeline::Stage::Estimation as usize];
                    eprintln!(
                        "workbench filter edit to the updated 3-D view (estimate shown): {ms:.0} ms = the filter stage {filter:.0} ms + {:.0} ms; {n} frames while the stages ran: median {med:.1} ms, max {max:.1} ms; stereo pictures painted off the UI thread in {:.0} ms",
                        ms - filter,
                        wb.stereo_ms
                    );
                    for (case, v) in [
                        ("workbench filter edit to view", ms),
                        ("workbench frame while stages run (max)", max),
                        ("workbench stereo pictures (painter thread)", wb.stereo_ms),
                    ] {
                        b.rows.push(Row { case: case.into(), median_ms: v, min_ms: v, ..Default::default() });
                    }
                }
            }
        }
    }
    Ok(())
}
