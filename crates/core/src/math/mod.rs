//! SE(3) helpers: poses, δ-neighbourhoods, sampling inside them, weighted means and PCA.
//!
//! A pose is an [`nalgebra::Isometry3`] that maps object coordinates to world coordinates.
//! The Scaling Series filter (paper Alg. 2, Appendix A) works on *δ-neighbourhoods*: the set of
//! poses whose position lies within `δ.pos` metres of a centre **and** whose orientation lies within
//! the geodesic angle `δ.rot` (radians) of the centre's orientation. Sampling uniformly in such a
//! neighbourhood draws the position uniformly in a ball and the rotation uniformly (for the Haar
//! measure) in a geodesic ball of SO(3): the rotation angle θ of the perturbation has density
//! ∝ sin²(θ/2) on [0, δ.rot] and its axis is uniform on the sphere. With δ.rot = π this is the uniform
//! distribution over all rotations, which is how V₀ of Appendix A is sampled.
//!
//! The weighted quaternion mean is Markley's eigenvector method (the quaternion that maximises
//! Σ wᵢ (q·qᵢ)², insensitive to the sign of each qᵢ), the mean that the paper's reference [19]
//! approximates; orientation spread is measured in the tangent space at that mean (rotation vectors
//! `log(qᵢ q̄⁻¹)`, world frame).

use nalgebra::{Isometry3, Matrix3, Matrix4, SymmetricEigen, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use serde::{Deserialize, Serialize};

/// A rigid transform mapping object (model-file) coordinates to world coordinates.
pub type Pose = Isometry3<f64>;

/// Radii of a δ-neighbourhood on SE(3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Delta {
    /// Position radius in metres.
    pub pos: f64,
    /// Orientation radius (geodesic angle) in radians.
    pub rot: f64,
}

impl Delta {
    /// Whether `b` lies in the δ-neighbourhood centred on `a`.
    pub fn contains(&self, a: &Pose, b: &Pose) -> bool {
        (a.translation.vector - b.translation.vector).norm_squared() <= self.pos * self.pos
            && rotation_angle(&a.rotation, &b.rotation) <= self.rot
    }
}

/// Builds a pose from a position and a rotation.
pub fn pose(position: Vector3<f64>, rotation: UnitQuaternion<f64>) -> Pose {
    Isometry3::from_parts(Translation3::from(position), rotation)
}

/// Geodesic angle between two rotations, in [0, π] (atan2 form: accurate near 0 and π).
pub fn rotation_angle(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let d = a.inverse() * b;
    2.0 * d.imag().norm().atan2(d.w.abs())
}

/// A point drawn uniformly in the unit ball.
pub fn sample_unit_ball<R: Rng + ?Sized>(rng: &mut R) -> Vector3<f64> {
    loop {
        let v = Vector3::new(rng.random_range(-1.0..=1.0), rng.random_range(-1.0..=1.0), rng.random_range(-1.0..=1.0));
        if v.norm_squared() <= 1.0 {
            return v;
        }
    }
}

/// A unit vector drawn uniformly on the sphere.
pub fn sample_unit_vector<R: Rng + ?Sized>(rng: &mut R) -> Vector3<f64> {
    loop {
        let v = sample_unit_ball(rng);
        let n = v.norm();
        if n > 1e-6 {
            return v / n;
        }
    }
}

/// A rotation drawn uniformly (Haar measure) among the rotations of angle ≤ `radius` (radians).
///
/// In exponential coordinates ω (axis × angle θ = |ω|) the Haar measure has the density
/// 4·sin²(θ/2)/θ² = sinc²(θ/2) ≤ 1, so a vector drawn uniformly in the ball |ω| ≤ radius is
/// accepted with probability sinc²(θ/2): nearly always for the small radii of the late filter
/// iterations, about half the time for the whole group (radius π).
pub fn sample_rotation_in_ball<R: Rng + ?Sized>(rng: &mut R, radius: f64) -> UnitQuaternion<f64> {
    let r = radius.clamp(0.0, std::f64::consts::PI);
    if r == 0.0 {
        return UnitQuaternion::identity();
    }
    loop {
        let w = sample_unit_ball(rng) * r;
        let half = w.norm() / 2.0;
        let (sin, cos) = half.sin_cos();
        let sinc = if half > 1e-9 { sin / half } else { 1.0 };
        if rng.random::<f64>() <= sinc * sinc {
            // q = (cos θ/2, sin θ/2 · ω/θ) and sin(θ/2)/θ = sinc/2.
            return UnitQuaternion::new_normalize(nalgebra::Quaternion::from_parts(cos, w * (sinc / 2.0)));
        }
    }
}

/// A pose drawn uniformly in the δ-neighbourhood of `centre` (the rotation perturbation is applied
/// in the world frame, so its geodesic distance to the centre is the perturbation's angle).
pub fn sample_in_neighbourhood<R: Rng + ?Sized>(rng: &mut R, centre: &Pose, delta: Delta) -> Pose {
    let p = centre.translation.vector + sample_unit_ball(rng) * delta.pos;
    let q = sample_rotation_in_ball(rng, delta.rot) * centre.rotation;
    pose(p, q)
}

/// Weighted mean of positions.
pub fn weighted_mean(points: &[Vector3<f64>], weights: &[f64]) -> Vector3<f64> {
    let total: f64 = weights.iter().sum();
    let mut m = Vector3::zeros();
    for (p, w) in points.iter().zip(weights) {
        m += p * *w;
    }
    if total > 0.0 {
        m / total
    } else {
        m
    }
}

/// Weighted quaternion mean (Markley et al. 2007): the principal eigenvector of Σ wᵢ qᵢ qᵢᵀ.
pub fn weighted_quaternion_mean(quats: &[UnitQuaternion<f64>], weights: &[f64]) -> UnitQuaternion<f64> {
    let mut m = Matrix4::zeros();
    for (q, w) in quats.iter().zip(weights) {
        let v = q.coords;
        m += v * v.transpose() * *w;
    }
    let eig = SymmetricEigen::new(m);
    let (imax, _) =
        eig.eigenvalues
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |acc, (i, &v)| if v > acc.1 { (i, v) } else { acc });
    let v = eig.eigenvectors.column(imax).into_owned();
    let q = nalgebra::Quaternion::new(v[3], v[0], v[1], v[2]);
    let mut u = UnitQuaternion::from_quaternion(q);
    if u.w < 0.0 {
        u = UnitQuaternion::new_unchecked(-u.into_inner());
    }
    u
}

/// Farthest-point order (deterministic): from `first`, repeatedly the point farthest from those
/// taken — the first index on ties — until `k` are taken or every other point coincides with one
/// taken. Points `accept` refuses are passed over (never taken, never measured from). Large sets
/// update their distances in parallel; the order does not depend on the thread count.
pub fn farthest_point_order(
    points: &[Vector3<f64>],
    first: usize,
    k: usize,
    accept: impl Fn(usize) -> bool,
) -> Vec<usize> {
    use rayon::prelude::*;
    if points.is_empty() || k == 0 {
        return Vec::new();
    }
    let mut dist: Vec<f64> = points.iter().map(|p| (p - points[first]).norm_squared()).collect();
    let mut out = vec![first];
    while out.len() < k {
        let (i, d) = dist.iter().enumerate().fold((0, -1.0), |acc, (i, &d)| if d > acc.1 { (i, d) } else { acc });
        if d <= 0.0 {
            break;
        }
        if !accept(i) {
            dist[i] = -1.0;
            continue;
        }
        out.push(i);
        let p = points[i];
        let update = |(d, q): (&mut f64, &Vector3<f64>)| {
            if *d >= 0.0 {
                *d = d.min((q - p).norm_squared())
            }
        };
        if points.len() >= 4096 {
            dist.par_iter_mut().zip(points.par_iter()).for_each(update);
        } else {
            dist.iter_mut().zip(points.iter()).for_each(update);
        }
    }
    out
}

/// ln(eᵃ + eᵇ) without overflow (−∞ when both are).
pub fn ln_add_exp(a: f64, b: f64) -> f64 {
    let m = a.max(b);
    if m == f64::NEG_INFINITY {
        return m;
    }
    m + ((a - m).exp() + (b - m).exp()).ln()
}

/// The axis-aligned bounding box of points: its lowest and highest corner (+∞ and −∞ for none).
pub fn bounds<'a>(points: impl IntoIterator<Item = &'a Vector3<f64>>) -> (Vector3<f64>, Vector3<f64>) {
    points.into_iter().fold((Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)), |(lo, hi), p| {
        (lo.inf(p), hi.sup(p))
    })
}

/// A sphere around points: their centroid and the largest distance to it (zero for none).
pub fn bounding_sphere(points: &[Vector3<f64>]) -> (Vector3<f64>, f64) {
    if points.is_empty() {
        return (Vector3::zeros(), 0.0);
    }
    let centre = points.iter().sum::<Vector3<f64>>() / points.len() as f64;
    (centre, points.iter().map(|p| (p - centre).norm()).fold(0.0, f64::max))
}

/// Principal component analysis of weighted 3-vectors: axes sorted by decreasing spread.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pca {
    /// Unit principal axes, largest spread first.
    pub axes: [Vector3<f64>; 3],
    /// Standard deviation along each axis (same unit as the data).
    pub std: [f64; 3],
}

/// Weighted PCA about the weighted mean (weights need not be normalised).
pub fn weighted_pca(vectors: &[Vector3<f64>], weights: &[f64]) -> Pca {
    let mean = weighted_mean(vectors, weights);
    let total: f64 = weights.iter().sum();
    let mut c = Matrix3::zeros();
    for (v, w) in vectors.iter().zip(weights) {
        let d = v - mean;
        c += d * d.transpose() * *w;
    }
    if total > 0.0 {
        c /= total;
    }
    let eig = SymmetricEigen::new(c);
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let axes = idx.map(|i| eig.eigenvectors.column(i).into_owned());
    let std = idx.map(|i| eig.eigenvalues[i].max(0.0).sqrt());
    Pca { axes, std }
}

/// Rotation vector (axis × angle, world frame) of the rotation taking `from` to `to`.
pub fn rotation_log(from: &UnitQuaternion<f64>, to: &UnitQuaternion<f64>) -> Vector3<f64> {
    let mut d = to * from.inverse();
    if d.w < 0.0 {
        d = UnitQuaternion::new_unchecked(-d.into_inner());
    }
    d.scaled_axis()
}

/// Roll, pitch, yaw (degrees, extrinsic x-y-z) to a rotation.
pub fn rotation_from_rpy_deg(rpy: [f64; 3]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(rpy[0].to_radians(), rpy[1].to_radians(), rpy[2].to_radians())
}

/// The seed streams of [`derive_seed`]: each stage's seed is `derive_seed(scene seed, STAGE, 0)`;
/// inside the grasp stage candidate k's IK draws from `derive_seed(stage seed, GRASP, k)`, inside
/// planning the T-RRT from `derive_seed(stage seed, PLANNING, 0)` and RRT-Connect from `…, 1)`.
/// Experiments take 9 and up (`experiment`).
pub mod stage_seed {
    pub const SENSOR: u64 = 1;
    pub const FILTER: u64 = 3;
    pub const GRASP: u64 = 5;
    pub const PLANNING: u64 = 6;
    /// The next best view's surface samples (`nbv`).
    pub const NBV: u64 = 7;
}

/// SplitMix64 finaliser: derives independent, reproducible seeds for parallel tasks, so results
/// do not depend on the number of threads.
pub fn derive_seed(seed: u64, a: u64, b: u64) -> u64 {
    let mut z = seed ^ a.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ b.wrapping_mul(0xD1B5_4A32_D192_ED03);
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn farthest_point_order_spreads_stops_on_coincident_points_and_skips_refused_ones() {
        // Eleven points on a line, 1 cm apart, and a copy of the last one.
        let mut line: Vec<Vector3<f64>> = (0..=10).map(|i| Vector3::new(i as f64 * 0.01, 0.0, 0.0)).collect();
        line.push(line[10]);
        assert_eq!(farthest_point_order(&line, 0, 3, |_| true), vec![0, 10, 5]);
        // The farthest is refused: the next farthest is taken instead.
        assert_eq!(farthest_point_order(&line, 0, 2, |i| i != 10 && i != 11), vec![0, 9]);
        // Twelve points, eleven distinct: the order stops at eleven.
        let all = farthest_point_order(&line, 0, 12, |_| true);
        assert_eq!(all.len(), 11);
        let mut sorted = all.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), 11, "no point twice: {all:?}");
        // Large sets (parallel update) give the order of the sequential update.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let cloud: Vec<Vector3<f64>> =
            (0..5000).map(|_| Vector3::new(rng.random(), rng.random(), rng.random())).collect();
        let par = farthest_point_order(&cloud, 7, 40, |_| true);
        let seq: Vec<usize> = {
            let small = &cloud[..];
            let mut out = vec![7];
            let mut dist: Vec<f64> = small.iter().map(|p| (p - small[7]).norm_squared()).collect();
            while out.len() < 40 {
                let (i, _) = dist.iter().enumerate().fold((0, -1.0), |a, (i, &d)| if d > a.1 { (i, d) } else { a });
                out.push(i);
                for (d, q) in dist.iter_mut().zip(small) {
                    *d = d.min((q - small[i]).norm_squared());
                }
            }
            out
        };
        assert_eq!(par, seq);
    }
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn rotation_ball_samples_respect_radius_and_haar_density() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let r = 0.5;
        let n = 20000;
        let mut below_half = 0;
        for _ in 0..n {
            let q = sample_rotation_in_ball(&mut rng, r);
            let a = q.angle();
            assert!(a <= r + 1e-12);
            if a <= r / 2.0 {
                below_half += 1;
            }
        }
        // Haar density ∝ sin²(θ/2) ≈ θ²/4: P(θ ≤ r/2) ≈ 1/8 for small r.
        let frac = below_half as f64 / n as f64;
        assert!((frac - 0.125).abs() < 0.015, "fraction {frac}");
    }

    #[test]
    fn uniform_rotations_have_uniform_axis_projection() {
        // For Haar-uniform rotations, the rotated z axis is uniform on the sphere: E[z·z'] = 0
        // and the mean angle is π/2 + 2/π.
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let n = 20000;
        let mut mean_angle = 0.0;
        let mut mean_z = Vector3::zeros();
        for _ in 0..n {
            let q = sample_rotation_in_ball(&mut rng, std::f64::consts::PI);
            mean_angle += q.angle();
            mean_z += q * Vector3::z();
        }
        mean_angle /= n as f64;
        mean_z /= n as f64;
        // The mean of n uniform unit vectors has a standard deviation of 1/√(3n) per axis.
        assert!(mean_z.norm() < 4.0 / (3.0 * n as f64).sqrt(), "rotated z axis not uniform: {mean_z}");
        let expected = std::f64::consts::FRAC_PI_2 + 2.0 / std::f64::consts::PI;
        assert!((mean_angle - expected).abs() < 0.02, "{mean_angle} vs {expected}");
    }

    #[test]
    fn quaternion_mean_ignores_sign_and_recovers_centre() {
        let centre = rotation_from_rpy_deg([10.0, -20.0, 30.0]);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut qs = Vec::new();
        for i in 0..500 {
            let q = sample_rotation_in_ball(&mut rng, 0.2) * centre;
            let q = if i % 2 == 0 { q } else { UnitQuaternion::new_unchecked(-q.into_inner()) };
            qs.push(q);
        }
        let w = vec![1.0; qs.len()];
        let m = weighted_quaternion_mean(&qs, &w);
        assert!(rotation_angle(&m, &centre) < 0.02);
    }

    #[test]
    fn pca_finds_known_axes() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let dir = Vector3::new(1.0, 1.0, 0.0).normalize();
        let pts: Vec<_> =
            (0..5000).map(|_| dir * rng.random_range(-3.0..3.0) + sample_unit_ball(&mut rng) * 0.1).collect();
        let w = vec![1.0; pts.len()];
        let pca = weighted_pca(&pts, &w);
        assert!(pca.axes[0].dot(&dir).abs() > 0.999);
        assert!((pca.std[0] - 3.0 / 3f64.sqrt()).abs() < 0.1);
        assert!(pca.std[2] < 0.1);
    }
}
