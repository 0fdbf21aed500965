//! Perception from images (paper §5.1) against the renderer's ground truth: the rendered stereo
//! captures of the bundled scenes, the object's true silhouette and its true pose. Calibration
//! readers round-trip; bad input is a clear error. The GPU parts run on the GL backend.

use image::{GrayImage, Luma, RgbImage};
use nalgebra::{Point2, Vector2, Vector3};
use posegrasp::perception::calibration::{ros_pair_yaml, CameraModel, StereoCalibration};
use posegrasp::perception::segment::{iou, segment, Roi, SegmentParams};
use posegrasp::perception::stereo::{perceive, Masking, MatchParams, PerceptionError};
use posegrasp::pipeline::{RunState, Stage};
use posegrasp::render::views::{Eye, Figures};
use posegrasp::render::RenderContext;
use posegrasp::report::Chained;
use posegrasp::scene::Scene;
use std::path::Path;

fn scene(name: &str) -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name)).unwrap()
}

fn context() -> RenderContext {
    RenderContext::headless(Some(posegrasp::render::Backend::Gl))
        .unwrap_or_else(|e| panic!("the perception tests need a GL adapter: {e}"))
}

struct Pair {
    left: RgbImage,
    right: RgbImage,
    truth_left: GrayImage,
    truth_right: GrayImage,
}

fn render_pair(figs: &Figures, sc: &Scene) -> Pair {
    let rgb = |eye| image::DynamicImage::ImageRgba8(figs.capture(sc, eye).unwrap().image).to_rgb8();
    let (left, right) = (rgb(Eye::Left), rgb(Eye::Right));
    let mask = |cam| {
        let m = figs.silhouette(cam, &sc.true_pose).unwrap();
        GrayImage::from_fn(left.width(), left.height(), |x, y| {
            Luma([if m[(y * left.width() + x) as usize] { 255 } else { 0 }])
        })
    };
    Pair { truth_left: mask(&sc.rig.left), truth_right: mask(&sc.rig.right), left, right }
}

/// The bounding box of a mask grown by `margin` pixels.
fn bbox(m: &GrayImage, margin: u32) -> Roi {
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    for (x, y, v) in m.enumerate_pixels() {
        if v[0] > 0 {
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
        }
    }
    let x = x0.saturating_sub(margin);
    let y = y0.saturating_sub(margin);
    Roi { x, y, w: (x1 + margin + 1).min(m.width()) - x, h: (y1 + margin + 1).min(m.height()) - y }
}

/// Distance of a world point to the object's surface at its true pose.
fn surface_distance(sc: &Scene, p: &Vector3<f64>) -> f64 {
    let local = sc.true_pose.inverse_transform_point(&nalgebra::Point3::from(*p)).coords;
    sc.model.signed_distance_value(&local).abs()
}

#[test]
fn rendered_pairs_give_masks_matches_and_points_on_the_true_surface() {
    let ctx = context();
    for name in ["box_front.toml", "cylinder_front.toml"] {
        let sc = scene(name);
        let figs = Figures::new(&ctx, &sc).unwrap();
        let pair = render_pair(&figs, &sc);
        let roi = bbox(&pair.truth_left, 15);
        let calib = StereoCalibration::from_rig(&sc.rig);
        let t = std::time::Instant::now();
        let p = perceive(
            &pair.left,
            &pair.right,
            &calib,
            &Masking::Roi(roi),
            &SegmentParams::default(),
            &MatchParams::default(),
        )
        .unwrap();
        let ms = t.elapsed().as_secs_f64() * 1e3;
        let (il, ir) = (iou(&p.left_mask, &pair.truth_left), iou(&p.right_mask, &pair.truth_right));
        let d: Vec<f64> = p.cloud.points().iter().map(|q| surface_distance(&sc, q)).collect();
        let mut sorted = d.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted.get(sorted.len() / 2).copied().unwrap_or(f64::INFINITY);
        let within = d.iter().filter(|&&x| x <= 0.01).count();
        eprintln!(
            "{name}: IoU {il:.3} / {ir:.3}; {:?}; median {:.2} mm, {within}/{} within 1 cm, false {}; {ms:.0} ms (test profile)",
            p.cloud.counts,
            median * 1e3,
            d.len(),
            d.len() - within
        );
        if std::env::var_os("POSEGRASP_DUMP").is_some() {
            let d = std::env::temp_dir();
            pair.left.save(d.join(format!("{name}.left.png"))).unwrap();
            p.left_mask.save(d.join(format!("{name}.mask.png"))).unwrap();
            pair.truth_left.save(d.join(format!("{name}.truth.png"))).unwrap();
        }
        assert!(il >= 0.9 && ir >= 0.9, "{name}: mask IoU {il} / {ir}");
        assert!(p.cloud.matches.len() >= 20, "{name}: {} matches", p.cloud.matches.len());
        assert!(median <= 0.003, "{name}: median distance to the surface {median}");
        assert!(within as f64 >= 0.8 * d.len() as f64, "{name}: {within} of {} within 1 cm", d.len());
        // The points concentrate on what faces the cameras: closer to the rig than the object's
        // centre, for most of them.
        let toward = (sc.rig.viewpoint() - sc.true_pose.translation.vector).normalize();
        let front =
            p.cloud.points().iter().filter(|q| (*q - sc.true_pose.translation.vector).dot(&toward) > 0.0).count();
        assert!(front as f64 >= 0.8 * d.len() as f64, "{name}: {front} of {} on the side towards the cameras", d.len());
    }
}

/// Masks given instead of a rectangle; the rig's calibration without its world pose leaves the
/// points in the left optical frame (z forward).
#[test]
fn given_masks_and_a_calibration_without_world_pose_give_points_in_the_camera_frame() {
    let ctx = context();
    let sc = scene("box_front.toml");
    let figs = Figures::new(&ctx, &sc).unwrap();
    let pair = render_pair(&figs, &sc);
    let mut calib = StereoCalibration::from_rig(&sc.rig);
    let world = calib.world_from_left.take().unwrap();
    let masks = Masking::Masks(pair.truth_left.clone(), pair.truth_right.clone());
    let p =
        perceive(&pair.left, &pair.right, &calib, &masks, &SegmentParams::default(), &MatchParams::default()).unwrap();
    assert!(!p.cloud.world_frame && p.cloud.matches.len() >= 20);
    let mut near = 0;
    for q in p.cloud.points() {
        assert!(q.z > 0.05 && q.z < 3.0, "{q:?} is not in front of the left camera within the depth range");
        let w = (world * nalgebra::Point3::from(q)).coords;
        near += (surface_distance(&sc, &w) < 0.01) as usize;
    }
    assert!(near as f64 >= 0.9 * p.cloud.matches.len() as f64, "{near} of {} within 1 cm", p.cloud.matches.len());
}

/// End to end: perceived clouds of the box at ten true poses, estimated with the scene's filter:
/// the mean pose within 1 cm in at least 8.
#[test]
fn source_images_end_to_end_finds_the_box_and_chooses_as_the_simulated_sensor() {
    // Ten true poses of the box (shifted and turned on the table): the cloud stage renders the
    // captures and perceives them; the estimate, the verdict and the grasp choice are compared
    // with the truth and with the simulated sensor's run of the same scene.
    let ctx = context();
    let captures = posegrasp::render::views::RenderedCaptures::shared(&ctx);
    let base = scene("box_images.toml");
    let (mut good, mut same_verdict, mut same_grasp, mut success, mut success_sim) = (0, 0, 0, 0, 0);
    let n = 10;
    for k in 0..n {
        let mut file = base.file.clone();
        let yaw = (k as f64 - 4.5) * 4.0;
        file.object.position[0] += 0.004 * (k % 3) as f64 - 0.004;
        file.object.position[1] += 0.006 * (k % 4) as f64 - 0.009;
        file.object.rotation_rpy_deg[2] += yaw;
        file.seed = 100 + k as u64;
        file.planning.enabled = false;
        let run = |file: posegrasp::scene::SceneFile| {
            let sc = posegrasp::scene::Scene::from_file(file, &base.dir).unwrap();
            let mut st = RunState::new(sc);
            st.captures = Some(captures.clone());
            st.run_until(Stage::Grasp, &Default::default()).unwrap();
            st.run_until(Stage::Analysis, &Default::default()).unwrap();
            st
        };
        let img = run(file.clone());
        // The simulated sensor with as many points as the images gave.
        let mut simulated = file.clone();
        simulated.sensor = posegrasp::perception::SensorParams {
            points: img.cloud.as_ref().unwrap().points().len(),
            ..Default::default()
        };
        let sim = run(simulated);
        let sc = &img.scene;
        let cloud = img.cloud.as_ref().unwrap();
        let perception = cloud.report.perception.as_ref().unwrap();
        let an = img.analysis.as_ref().unwrap();
        let (e, r) = posegrasp::analysis::pose_error(&an.mean, &sc.true_pose, &sc.model.symmetry);
        let (gi, gs) = (img.grasp.as_ref().unwrap(), sim.grasp.as_ref().unwrap());
        let decision = |s: &RunState| s.analysis.as_ref().unwrap().verdict.decision;
        // The chosen grasps, executed on the true pose.
        let executes = |g: &posegrasp::grasp::GraspReport| {
            g.best.is_some_and(|b| {
                let c = &g.candidates[b];
                sc.grasp_setup
                    .hand
                    .close(&c.candidate.pose, &sc.model, &sc.true_pose, &sc.file.grasp.hand)
                    .is_ok_and(|o| o.success)
            })
        };
        let (executes, executes_sim) = (executes(gi), executes(gs));
        eprintln!(
            "pose {k}: {} points ({} false), mean {:.1} mm / {:.1}°; verdict {:?} / simulated {:?}; grasp {:?} / simulated {:?}; executes {executes} / simulated {executes_sim}",
            cloud.points().len(),
            perception.false_matches.unwrap(),
            e * 1e3,
            r.to_degrees(),
            decision(&img),
            decision(&sim),
            gi.best,
            gs.best
        );
        good += (e <= 0.01) as usize;
        same_verdict += (decision(&img) == decision(&sim)) as usize;
        same_grasp += (gi.best == gs.best) as usize;
        success += executes as usize;
        success_sim += executes_sim as usize;
    }
    eprintln!(
        "within 1 cm {good}/{n}, same verdict {same_verdict}/{n}, same grasp {same_grasp}/{n}, executes {success}/{n} (simulated {success_sim}/{n})"
    );
    assert!(good >= 8, "the mean was within 1 cm for {good} of {n} poses");
    assert!(same_verdict >= 8, "the verdict agreed with the simulated sensor's in {same_verdict} of {n}");
    // Many candidates on the box tie within a few hundredths of a score, so the same index is not
    // asked; the choice must be as good: it grasps the true pose as often as the simulated one's.
    assert!(
        success + 1 >= success_sim && success >= 8,
        "the chosen grasp held the true box {success}/{n} (simulated {success_sim}/{n})"
    );
}

fn distorted_rig() -> StereoCalibration {
    let sc = scene("box_front.toml");
    let mut c = StereoCalibration::from_rig(&sc.rig);
    c.left.distortion = [-0.21, 0.09, 0.0012, -0.0007, -0.02];
    c.right.distortion = [-0.19, 0.07, -0.0009, 0.0011, -0.01];
    c
}

fn close(a: &StereoCalibration, b: &StereoCalibration, tol: f64) -> bool {
    let cam = |x: &CameraModel, y: &CameraModel| {
        x.width == y.width
            && x.height == y.height
            && [x.fx - y.fx, x.fy - y.fy, x.cx - y.cx, x.cy - y.cy].iter().all(|d| d.abs() < tol)
            && x.distortion.iter().zip(&y.distortion).all(|(p, q)| (p - q).abs() < tol)
    };
    cam(&a.left, &b.left)
        && cam(&a.right, &b.right)
        && (a.right_from_left.translation.vector - b.right_from_left.translation.vector).norm() < tol
        && a.right_from_left.rotation.angle_to(&b.right_from_left.rotation) < tol
}

#[test]
fn calibration_formats_give_the_same_rig_and_distortion_round_trips() {
    let dir = std::env::temp_dir().join(format!("posegrasp-calib-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let c = distorted_rig();
    let toml = dir.join("rig.toml");
    std::fs::write(&toml, c.to_toml()).unwrap();
    let from_toml = StereoCalibration::load(&toml, None).unwrap();
    let (w0, w1) = (c.world_from_left.unwrap(), from_toml.world_from_left.unwrap());
    assert!(close(&c, &from_toml, 1e-12));
    assert!(
        (w0.translation.vector - w1.translation.vector).norm() < 1e-12 && w0.rotation.angle_to(&w1.rotation) < 1e-9
    );
    let yaml = dir.join("stereo.yml");
    std::fs::write(&yaml, c.to_opencv_yaml()).unwrap();
    let from_cv = StereoCalibration::load(&yaml, None).unwrap();
    assert!(close(&c, &from_cv, 1e-12) && from_cv.world_from_left.is_none());
    let (l, r) = ros_pair_yaml(&c).expect("the bundled rig is rectified");
    let (lp, rp) = (dir.join("left.yaml"), dir.join("right.yaml"));
    std::fs::write(&lp, l).unwrap();
    std::fs::write(&rp, r).unwrap();
    let from_ros = StereoCalibration::load_ros(&lp, &rp).unwrap();
    assert!(close(&c, &from_ros, 1e-9), "{:?} vs {:?}", from_ros.right_from_left, c.right_from_left);
    // An OpenCV file as its calibration writes it: M1/M2 names, 1×4 distortion, no image size.
    let cv = "%YAML:1.0\n---\nM1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 470., 0., 319.5, 0., 470., 239.5, 0., 0., 1. ]\n\
              D1: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: d\n   data: [ -0.2, 0.1, 0., 0. ]\n\
              M2: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 471., 0., 320., 0., 471., 240., 0., 0., 1. ]\n\
              D2: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: d\n   data: [ -0.2, 0.1, 0., 0. ]\n\
              R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n\
              T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.068, 0., 0. ]\n";
    let p = dir.join("opencv.yml");
    std::fs::write(&p, cv).unwrap();
    let e = StereoCalibration::load(&p, None).unwrap_err().chained();
    assert!(e.contains("image_width"), "{e}");
    let from_cv2 = StereoCalibration::load(&p, Some((640, 480))).unwrap();
    assert_eq!(from_cv2.right.fx, 471.0);
    assert_eq!(from_cv2.left.distortion, [-0.2, 0.1, 0.0, 0.0, 0.0]);
    // Distortion round trip over the image.
    for cam in [&c.left, &c.right] {
        for y in (0..480).step_by(40) {
            for x in (0..640).step_by(40) {
                let px = Point2::new(x as f64, y as f64);
                let back = cam.to_pixel(&cam.normalise(&px));
                assert!((back - px).norm() < 1e-6, "{px:?} → {back:?}");
            }
        }
        let n = Vector2::new(0.2, -0.1);
        assert!((cam.normalise(&cam.to_pixel(&n)) - n).norm() < 1e-9);
    }
    // Triangulation with distortion: project a point through the distorted models and back.
    let q = Vector3::new(0.02, -0.01, 0.31);
    let pl = c.left.project(&q).unwrap();
    let pr = c.right.project(&(c.right_from_left * nalgebra::Point3::from(q)).coords).unwrap();
    let (back, err) = c.triangulate(&pl, &pr).unwrap();
    assert!((back - q).norm() < 1e-9 && err < 1e-6, "{back:?} {err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_stereo_input_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("posegrasp-stereo-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let c = StereoCalibration::from_rig(&scene("box_front.toml").rig);
    let grey = RgbImage::from_pixel(640, 480, image::Rgb([128, 128, 128]));
    let small = RgbImage::new(320, 240);
    let sp = SegmentParams::default();
    let mp = MatchParams::default();
    let roi = Masking::Roi(Roi { x: 250, y: 150, w: 140, h: 200 });
    assert!(matches!(perceive(&grey, &small, &c, &roi, &sp, &mp), Err(PerceptionError::SizeMismatch { .. })));
    assert!(matches!(perceive(&small, &small, &c, &roi, &sp, &mp), Err(PerceptionError::CalibrationSize { .. })));
    let outside = Masking::Roi(Roi { x: 600, y: 100, w: 100, h: 50 });
    let e = perceive(&grey, &grey, &c, &outside, &sp, &mp).unwrap_err().chained();
    assert!(e.contains("does not fit the 640×480 image"), "{e}");
    // A textureless object: a plain square on a plain table.
    let mut plain = grey.clone();
    for y in 200..300 {
        for x in 280..380 {
            plain.put_pixel(x, y, image::Rgb([200, 60, 40]));
        }
    }
    let mask = GrayImage::from_fn(640, 480, |x, y| {
        Luma([if (285..375).contains(&x) && (205..295).contains(&y) { 255 } else { 0 }])
    });
    let e = perceive(&plain, &plain, &c, &Masking::Masks(mask.clone(), mask.clone()), &sp, &mp).unwrap_err();
    assert!(matches!(e, PerceptionError::NoFeatures { .. }), "{e}");
    assert!(e.to_string().contains("no texture"));
    // The segmentation of that square from a rectangle is the square.
    let m = segment(&plain, &Roi { x: 260, y: 180, w: 140, h: 140 }, &sp);
    let truth = GrayImage::from_fn(640, 480, |x, y| {
        Luma([if (280..380).contains(&x) && (200..300).contains(&y) { 255 } else { 0 }])
    });
    assert!(iou(&m, &truth) > 0.98);
    // Calibration files: a missing field is named; a broken rotation too; not YAML at all.
    let p = dir.join("c.toml");
    std::fs::write(&p, c.to_toml().replace("fx = 470.0\n", "")).unwrap();
    let e = StereoCalibration::load(&p, None).unwrap_err().chained();
    assert!(e.contains("c.toml") && e.contains("fx"), "{e}");
    std::fs::write(&p, c.to_toml().replace("rotation = [[1.0", "rotation = [[2.0")).unwrap();
    let e = StereoCalibration::load(&p, None).unwrap_err().chained();
    assert!(e.contains("rotation") && e.contains("not a rotation"), "{e}");
    let y = dir.join("c.yml");
    std::fs::write(&y, c.to_opencv_yaml().replace("D2:", "X2:")).unwrap();
    let e = StereoCalibration::load(&y, None).unwrap_err().chained();
    assert!(e.contains("`D2`"), "{e}");
    std::fs::write(&y, "K1: [1, 2\n  : ]]").unwrap();
    let e = StereoCalibration::load(&y, None).unwrap_err().chained();
    assert!(e.contains("c.yml") && e.contains("not YAML"), "{e}");
    // The CLI: not an image; images of different sizes.
    let exe = env!("CARGO_BIN_EXE_posegrasp");
    let junk = dir.join("junk.png");
    std::fs::write(&junk, "not a png").unwrap();
    let calib = dir.join("rig.toml");
    std::fs::write(&calib, c.to_toml()).unwrap();
    let good = dir.join("grey.png");
    grey.save(&good).unwrap();
    let smallp = dir.join("small.png");
    small.save(&smallp).unwrap();
    let run = |l: &Path, r: &Path| {
        std::process::Command::new(exe)
            .args(["stereo", "--roi", "250,150,140,200", "--out"])
            .arg(dir.join("o.ply"))
            .arg("--left")
            .arg(l)
            .arg("--right")
            .arg(r)
            .arg("--calibration")
            .arg(&calib)
            .output()
            .unwrap()
    };
    let o = run(&junk, &good);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("junk.png") && e.contains("not a readable image"), "{e}");
    let o = run(&good, &smallp);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("differ in size") && !e.contains("panicked"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_recorded_pair_in_a_scene_gives_the_rendered_run_and_bad_sensor_files_are_named() {
    // The rendered captures written as files with an OpenCV calibration (no world pose: the
    // scene's [cameras] place it) give the cloud the rendered run gives.
    let ctx = context();
    let base = scene("box_images.toml");
    let dir = std::env::temp_dir().join(format!("posegrasp-recorded-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut rendered = RunState::new(base.clone());
    rendered.captures = Some(posegrasp::render::views::RenderedCaptures::shared(&ctx));
    rendered.run_until(Stage::Cloud, &Default::default()).unwrap();
    let ic = rendered.cloud.as_ref().unwrap().images.clone().unwrap();
    ic.left.save(dir.join("l.png")).unwrap();
    ic.right.save(dir.join("r.png")).unwrap();
    std::fs::write(dir.join("stereo.yml"), StereoCalibration::from_rig(&base.rig).to_opencv_yaml()).unwrap();
    let roi = ic.roi.unwrap();
    let mut file = base.file.clone();
    file.sensor.left = Some("l.png".into());
    file.sensor.right = Some("r.png".into());
    file.sensor.calibration = Some("stereo.yml".into());
    file.sensor.roi = Some([roi.x, roi.y, roi.w, roi.h]);
    let sc = Scene::from_file(file.clone(), &dir).unwrap();
    let mut recorded = RunState::new(sc);
    recorded.run_until(Stage::Cloud, &Default::default()).unwrap();
    let (a, b) = (rendered.cloud.as_ref().unwrap().points(), recorded.cloud.as_ref().unwrap().points());
    assert_eq!(a.len(), b.len());
    let worst = a.iter().zip(b).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
    assert!(worst < 1e-9, "recorded and rendered clouds differ by {worst} m");
    assert!(recorded.cloud.as_ref().unwrap().report.source.contains("l.png"));

    // Rendered captures without a renderer: the error says what to do.
    let mut no_gpu = RunState::new(base.clone());
    let e = no_gpu.run_until(Stage::Cloud, &Default::default()).unwrap_err().chained();
    assert!(e.contains("no renderer") && e.contains("sensor.left"), "{e}");
    // A missing image, a broken one, a missing calibration field: each named.
    let run_with = |f: posegrasp::scene::SceneFile| {
        let sc = Scene::from_file(f, &dir).unwrap();
        RunState::new(sc).run_until(Stage::Cloud, &Default::default()).unwrap_err().chained()
    };
    let mut f = file.clone();
    f.sensor.left = Some("missing.png".into());
    let e = run_with(f);
    assert!(e.contains("missing.png") && e.contains("sensor.left"), "{e}");
    std::fs::write(dir.join("junk.png"), "not a png").unwrap();
    let mut f = file.clone();
    f.sensor.right = Some("junk.png".into());
    let e = run_with(f);
    assert!(e.contains("junk.png") && e.contains("sensor.right"), "{e}");
    std::fs::write(dir.join("bad.yml"), StereoCalibration::from_rig(&base.rig).to_opencv_yaml().replace("T:", "U:"))
        .unwrap();
    let mut f = file.clone();
    f.sensor.calibration = Some("bad.yml".into());
    let e = run_with(f);
    assert!(e.contains("bad.yml") && e.contains("`T`"), "{e}");
    let mut f = file.clone();
    f.sensor.roi = Some([600, 400, 100, 100]);
    let e = run_with(f);
    assert!(e.contains("does not fit"), "{e}");
    // Inconsistent sensor sections are refused when the scene is read.
    let refused = |f: posegrasp::scene::SceneFile| Scene::from_file(f, &dir).unwrap_err().chained();
    let mut f = file.clone();
    f.sensor.right = None;
    assert!(refused(f).contains("sensor.right"));
    let mut f = file.clone();
    f.sensor.roi = None;
    assert!(refused(f).contains("sensor.roi"));
    let mut f = base.file.clone();
    f.sensor.source = posegrasp::perception::SensorSource::Simulated;
    f.sensor.left = Some("l.png".into());
    assert!(refused(f).contains("sensor.left"));
    let mut f = base.file.clone();
    f.sensor.matching.depth_range_m = [1.0, 0.5];
    assert!(refused(f).contains("sensor.matching.depth_range_m"));
    let _ = std::fs::remove_dir_all(&dir);
}
