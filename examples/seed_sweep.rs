//! Seed sweep: runs a scene over N seeds and prints, per run, the errors of the estimate against
//! the truth, the spread of the particle set and its anisotropy, then the success counts.
//! `cargo run --release --example seed_sweep -- scenes/box_front.toml 20`
use posegrasp::estimation::MeasurementModel;
use posegrasp::scene::Scene;
fn main() {
    let name = std::env::args().nth(1).unwrap();
    let n: u64 = std::env::args().nth(2).map(|s| s.parse().unwrap()).unwrap_or(20);
    let mut sc = Scene::load(std::path::Path::new(&name)).unwrap();
    let (mut ok_pos, mut ok_rot, mut found, mut ms, mut support, mut aniso) = (0, 0, 0, 0.0, 0, 0);
    for seed in 0..n {
        sc.file.seed = seed;
        let (rep, est, an) = posegrasp::pipeline::run_scene(&sc, &Default::default()).unwrap();
        let pts = &est.points_used;
        let mm = MeasurementModel::new(&sc.model, pts, Some(sc.rig.viewpoint()), [0.005; 3], 0.8);
        let tp = mm.potential(&sc.true_pose, &mut Default::default());
        let bp = est.particles[est.most_likely].potential;
        let e = &rep.evaluation;
        let pa = &an.principal_axes;
        let view = (sc.true_pose.translation.vector - sc.rig.viewpoint()).normalize();
        let ang = pa.position.axes[2].dot(&view).abs().acos().to_degrees();
        let dv = an.mean.translation.vector - sc.true_pose.translation.vector;
        let ml = est.particles[est.most_likely].pose.translation.vector - sc.true_pose.translation.vector;
        println!(
            "  err vec mean [{:.1} {:.1} {:.1}] ml [{:.1} {:.1} {:.1}] mm, clusters {} main size {}",
            dv.x * 1e3,
            dv.y * 1e3,
            dv.z * 1e3,
            ml.x * 1e3,
            ml.y * 1e3,
            ml.z * 1e3,
            an.clusters.len(),
            an.main_particles.len()
        );
        println!("seed {seed:2}: mean err {:5.1} mm {:5.1}°  nearest {:4.1} mm {:4.1}°  best U {:5.2} truth U {:5.2}  pos std {:?} mm rot std {:?}°  small-axis∠view {:4.1}°  {:.0} ms {}",
            e.mean_position_error_m*1e3, e.mean_rotation_error_deg, e.nearest_particle_position_m*1e3, e.nearest_particle_rotation_deg, bp, tp,
            pa.position.std.map(|x| (x*1e4).round()/10.0), pa.orientation_std_deg.map(|x| x.round()), ang, est.wall_ms, an.verdict.decision);
        ok_pos += (e.mean_position_error_m < 0.01) as u32;
        ok_rot += (e.mean_rotation_error_deg < 15.0) as u32;
        found += (bp <= tp + 1.0) as u32;
        support += (e.nearest_particle_position_m < 0.005 && e.nearest_particle_rotation_deg < 10.0) as u32;
        aniso += (ang < 30.0) as u32;
        ms += est.wall_ms;
    }
    println!("pos<1cm {ok_pos}/{n} rot<15° {ok_rot}/{n} found-optimum {found}/{n} support {support}/{n} aniso {aniso}/{n} mean {:.0} ms", ms / n as f64);
}
