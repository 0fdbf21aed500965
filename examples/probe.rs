use nalgebra::{UnitQuaternion, Vector3};
use posegrasp::estimation::MeasurementModel;
use posegrasp::scene::Scene;
fn main() {
    let name = std::env::args().nth(1).unwrap();
    let sc = Scene::load(std::path::Path::new(&name)).unwrap();
    let rep = posegrasp::pipeline::acquire_cloud(&sc).unwrap();
    let pts: Vec<Vector3<f64>> = rep.points.iter().map(|p| Vector3::from(*p)).collect();
    let mm = MeasurementModel::new(&sc.model, &pts, Some(sc.rig.viewpoint()), [0.005; 3], 0.8);
    let mut s = posegrasp::estimation::measurement::Scratch::default();
    for ax in [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()] {
        let row: Vec<String> = [-20.0f64, -10.0, -5.0, -2.0, 0.0, 2.0, 5.0, 10.0, 20.0].iter().map(|a| {
            let mut p = sc.true_pose;
            p.rotation = UnitQuaternion::from_axis_angle(&ax, a.to_radians()) * p.rotation;
            format!("{:.1}", mm.potential(&p, &mut s))
        }).collect();
        println!("rot {:?}: {}", ax.into_inner(), row.join(" "));
    }
    for ax in [Vector3::<f64>::x(), Vector3::y(), Vector3::z()] {
        let row: Vec<String> = [-10.0f64, -5.0, -2.0, 0.0, 2.0, 5.0, 10.0].iter().map(|d| {
            let mut p = sc.true_pose;
            p.translation.vector += ax * (*d * 1e-3);
            format!("{:.1}", mm.potential(&p, &mut s))
        }).collect();
        println!("pos {:?}: {}", [ax.x, ax.y, ax.z], row.join(" "));
    }
    let (_, est, _) = posegrasp::pipeline::run_scene(&sc, None).unwrap();
    let best = &est.particles[est.most_likely];
    println!("best potential {:.2}, truth {:.2}", best.potential, mm.potential(&sc.true_pose, &mut s));
    let pf: Vec<String> = pts.iter().map(|p| format!("({:.3},{:.3},{:.3})", p.x, p.y, p.z)).collect();
    println!("{}", pf.join(" "));
}
