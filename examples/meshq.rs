use nalgebra::Vector3;
use posegrasp::geometry::{mesh_io, mesh::blob_mesh};
use rand::SeedableRng;
fn main() {
    tri_bench();
    let m = mesh_io::load_mesh(std::path::Path::new("assets/objects/brick.obj"), 1.0).unwrap();
    let b = blob_mesh(0.04, 100, 250);
    for (name, m) in [("brick", &m), ("blob", &b)] {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let pts: Vec<Vector3<f64>> = (0..100000).map(|_| { let s = m.sample_surface(&mut rng); s.point + posegrasp::math::sample_unit_ball(&mut rng) * 0.005 }).collect();
        let v = Vector3::new(-0.3, 0.0, 0.2);
        let mut mask = vec![]; m.facing_mask(&v, &mut mask);
        let t = std::time::Instant::now();
        let mut acc = 0.0;
        for p in &pts { acc += m.closest_point_masked(p, &v, &mask).unwrap().point.x; }
        let t1 = t.elapsed().as_secs_f64() * 1e9 / pts.len() as f64;
        let t = std::time::Instant::now();
        for p in &pts { acc += m.closest_point(p, None).unwrap().point.x; }
        let t2 = t.elapsed().as_secs_f64() * 1e9 / pts.len() as f64;
        println!("{name} {} tris: masked {t1:.0} ns/query, plain {t2:.0} ns/query ({acc:.1})", m.triangles.len());
    }
}
#[allow(dead_code)]
fn tri_bench() {
    use posegrasp::geometry::mesh::closest_on_triangle;
    let a = Vector3::new(0.0, 0.0, 0.0); let b = Vector3::new(0.01, 0.0, 0.0); let c = Vector3::new(0.0, 0.01, 0.0);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let pts: Vec<Vector3<f64>> = (0..1000000).map(|_| posegrasp::math::sample_unit_ball(&mut rng) * 0.02).collect();
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for p in &pts { acc += closest_on_triangle(p, &a, &b, &c).x; }
    println!("closest_on_triangle {:.1} ns ({acc:.2})", t.elapsed().as_secs_f64() * 1e9 / pts.len() as f64);
}
