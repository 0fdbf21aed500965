//! The paper's §5.2 comparison: ICP from the barycentre / identity guess fails on sparse stereo
//! clouds of the box, and needs about 40 perfect points (Fig. 11–12).

mod common;

use common::{load, run_seed};
use nalgebra::{Point3, Vector3};
use posegrasp_core::analysis::pose_error;
use posegrasp_core::estimation::icp::barycentre_guess;
use posegrasp_core::estimation::{icp, IcpParams, IcpVariant};
use posegrasp_core::math::{pose, sample_rotation_in_ball, sample_unit_ball};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn success(pos_err: f64, rot_err: f64) -> bool {
    pos_err < 0.005 && rot_err.to_degrees() < 5.0
}

/// Success rate of ICP with `n` noise-free points drawn uniformly on the whole box surface, the
/// box in a random pose whose orientation is within `max_deg` of the identity guess.
fn perfect_points_rate(n: usize, max_deg: f64, variant: IcpVariant, trials: u64) -> f64 {
    let scene = load("box_front");
    let model = &scene.model;
    let mut ok = 0;
    for t in 0..trials {
        let mut rng = ChaCha8Rng::seed_from_u64(1000 + t);
        let truth = pose(
            Vector3::new(0.3, 0.0, 0.06) + sample_unit_ball(&mut rng) * 0.02,
            sample_rotation_in_ball(&mut rng, max_deg.to_radians()),
        );
        let cloud: Vec<Vector3<f64>> =
            (0..n).map(|_| (truth * Point3::from(model.shape.sample_surface(&mut rng).point)).coords).collect();
        let r = icp(&cloud, model, &barycentre_guess(&cloud), variant, &IcpParams::default()).unwrap();
        let (e, a) = pose_error(&r.pose, &truth, &model.symmetry);
        ok += success(e, a) as u32;
    }
    ok as f64 / trials as f64
}

#[test]
fn icp_on_twenty_stereo_points_often_fails() {
    let scene = load("box_front");
    let mut fails = [0u32; 2];
    let n = 20;
    for seed in 200..200 + n {
        let (rep, _, _) = run_seed(&scene, seed);
        for (k, i) in rep.icp.iter().enumerate() {
            fails[k] += !success(i.position_error_m, i.rotation_error_deg.to_radians()) as u32;
        }
    }
    eprintln!(
        "ICP on 20 stereo points of box_front: point-to-point fails {}/{n}, point-to-plane fails {}/{n}",
        fails[0], fails[1]
    );
    assert!(fails[0] >= 5, "point-to-point ICP failed only {}/{n}", fails[0]);
    assert!(fails[1] >= 5, "point-to-plane ICP failed only {}/{n}", fails[1]);
}

#[test]
fn icp_needs_about_forty_perfect_points() {
    for variant in [IcpVariant::PointToPoint, IcpVariant::PointToPlane] {
        let r8 = perfect_points_rate(8, 45.0, variant, 40);
        let r20 = perfect_points_rate(20, 45.0, variant, 40);
        let r40 = perfect_points_rate(40, 45.0, variant, 40);
        let r40_any = perfect_points_rate(40, 180.0, variant, 40);
        eprintln!("{variant:?}, perfect points, orientation within 45°: 8 points {:.0} %, 20 points {:.0} %, 40 points {:.0} %; any orientation, 40 points {:.0} %", r8 * 100.0, r20 * 100.0, r40 * 100.0, r40_any * 100.0);
        assert!(r40 >= 0.6, "{variant:?}: 40 perfect points succeed in only {:.0} %", r40 * 100.0);
        assert!(r8 < r40, "{variant:?}: fewer points should not help");
    }
}
