//! Object models: analytic primitives and triangle meshes, their visible-surface closest point
//! (paper Eq. 4), surface sampling, symmetries, and the mesh / point-cloud file formats.
//!
//! Every model lives in its own frame (the model file's frame for meshes, the centre for
//! primitives); queries take points in that frame. [`ObjectModel::closest_visible_point`] is the
//! `x₀ᵢ` of Eq. 4: the surface point closest to a measurement among those whose normal faces the
//! sensor. When nothing faces the viewpoint (it lies inside the object), the plain closest point is
//! used, so the likelihood stays defined.

pub mod cloud_io;
pub mod mesh;
pub mod mesh_io;
pub mod primitives;
pub mod symmetry;

pub use mesh::{Closest, MeshQuery, TriMesh};
pub use symmetry::Symmetry;

/// Largest coordinate magnitude accepted in a cloud or by the filter (m).
pub const MAX_COORDINATE_M: f64 = 1e6;

use nalgebra::Vector3;
use rand::Rng;
use std::sync::Arc;

/// A surface point with its outward unit normal (model frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    pub point: Vector3<f64>,
    pub normal: Vector3<f64>,
}

/// The geometry of an object model.
#[derive(Debug, Clone)]
pub enum Shape {
    /// Box centred on the origin with the given half extents (m).
    Box { half: Vector3<f64> },
    /// Closed cylinder about the z axis, centred on the origin.
    Cylinder { radius: f64, half_height: f64 },
    /// Sphere centred on the origin.
    Sphere { radius: f64 },
    /// Triangle mesh in its file's frame.
    Mesh(Arc<TriMesh>),
}

impl Shape {
    /// Closest surface point, optionally only among the points visible from `view`.
    #[inline]
    pub fn closest(&self, p: &Vector3<f64>, view: Option<&Vector3<f64>>) -> Option<SurfacePoint> {
        match self {
            Shape::Box { half } => primitives::box_closest(half, p, view),
            Shape::Cylinder { radius, half_height } => primitives::cylinder_closest(*radius, *half_height, p, view),
            Shape::Sphere { radius } => primitives::sphere_closest(*radius, p, view),
            Shape::Mesh(m) => m.closest(p, &mesh::MeshQuery { view, ..Default::default() }).map(|c| c.surface_point()),
        }
    }

    /// Surface area (m²).
    pub fn area(&self) -> f64 {
        use std::f64::consts::PI;
        match self {
            Shape::Box { half: h } => 8.0 * (h.x * h.y + h.y * h.z + h.x * h.z),
            Shape::Cylinder { radius: r, half_height: hh } => 2.0 * PI * r * r + 4.0 * PI * r * hh,
            Shape::Sphere { radius: r } => 4.0 * PI * r * r,
            Shape::Mesh(m) => m.area(),
        }
    }

    /// A point drawn uniformly (by area) on the surface, with its normal.
    pub fn sample_surface<R: Rng + ?Sized>(&self, rng: &mut R) -> SurfacePoint {
        match self {
            Shape::Box { half: h } => {
                let areas = [h.y * h.z, h.x * h.z, h.x * h.y];
                let total: f64 = areas.iter().sum();
                let u = rng.random_range(0.0..total);
                let k = if u < areas[0] {
                    0
                } else if u < areas[0] + areas[1] {
                    1
                } else {
                    2
                };
                let s = if rng.random::<bool>() { 1.0 } else { -1.0 };
                let mut p = Vector3::new(
                    rng.random_range(-h.x..=h.x),
                    rng.random_range(-h.y..=h.y),
                    rng.random_range(-h.z..=h.z),
                );
                p[k] = s * h[k];
                let mut n = Vector3::zeros();
                n[k] = s;
                SurfacePoint { point: p, normal: n }
            }
            Shape::Cylinder { radius: r, half_height: hh } => {
                let side = 2.0 * r * hh * 2.0;
                let cap = r * r;
                let u = rng.random_range(0.0..side + 2.0 * cap);
                let phi = rng.random_range(0.0..std::f64::consts::TAU);
                if u < side {
                    let n = Vector3::new(phi.cos(), phi.sin(), 0.0);
                    SurfacePoint { point: Vector3::new(r * n.x, r * n.y, rng.random_range(-hh..=*hh)), normal: n }
                } else {
                    let s = if u < side + cap { 1.0 } else { -1.0 };
                    let rad = r * rng.random::<f64>().sqrt();
                    SurfacePoint {
                        point: Vector3::new(rad * phi.cos(), rad * phi.sin(), s * hh),
                        normal: Vector3::new(0.0, 0.0, s),
                    }
                }
            }
            Shape::Sphere { radius } => {
                let n = crate::math::sample_unit_vector(rng);
                SurfacePoint { point: n * *radius, normal: n }
            }
            Shape::Mesh(m) => m.sample_surface(rng),
        }
    }

    /// Radius of a ball about the origin containing the shape.
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Shape::Box { half } => half.norm(),
            Shape::Cylinder { radius, half_height } => radius.hypot(*half_height),
            Shape::Sphere { radius } => *radius,
            Shape::Mesh(m) => m.vertices.iter().map(|v| v.norm()).fold(0.0, f64::max),
        }
    }

    /// Half the diagonal of the model's bounding box: its size wherever its frame's origin lies.
    pub fn extent_radius(&self) -> f64 {
        match self.vertex_bounds() {
            Some((lo, hi)) => 0.5 * (hi - lo).norm(),
            None => self.bounding_radius(),
        }
    }

    /// Centre of the model's bounding box (model frame; the origin for the primitives).
    pub fn box_centre(&self) -> Vector3<f64> {
        self.vertex_bounds().map_or_else(Vector3::zeros, |(lo, hi)| 0.5 * (hi + lo))
    }

    /// A mesh's smallest and largest vertex coordinates (every vertex); `None` for the primitives.
    fn vertex_bounds(&self) -> Option<(Vector3<f64>, Vector3<f64>)> {
        match self {
            Shape::Mesh(m) if !m.vertices.is_empty() => Some(m.vertex_extremes()),
            _ => None,
        }
    }

    /// Half extents along the model axes (for a mesh: the largest |coordinate| per axis).
    pub fn half_extents(&self) -> Vector3<f64> {
        match self {
            Shape::Box { half } => *half,
            Shape::Cylinder { radius, half_height } => Vector3::new(*radius, *radius, *half_height),
            Shape::Sphere { radius } => Vector3::repeat(*radius),
            Shape::Mesh(m) => m.vertices.iter().fold(Vector3::zeros(), |acc, v| acc.sup(&v.abs())),
        }
    }

    /// Whether the facing test is an exact visibility test (convex shapes).
    pub fn is_convex(&self) -> bool {
        !matches!(self, Shape::Mesh(_))
    }

    /// First hit of a ray (model frame) with the surface, for occlusion tests. Convex primitives
    /// answer only for meshes; for them self-occlusion is the facing test.
    pub fn ray_cast(&self, origin: &Vector3<f64>, dir: &Vector3<f64>, tmax: f64) -> Option<f64> {
        match self {
            Shape::Mesh(m) => m.ray_cast(origin, dir, tmax),
            _ => None,
        }
    }

    /// Short human-readable description.
    pub fn describe(&self) -> String {
        match self {
            Shape::Box { half } => format!("box {:.4}×{:.4}×{:.4} m", 2.0 * half.x, 2.0 * half.y, 2.0 * half.z),
            Shape::Cylinder { radius, half_height } => format!("cylinder r={radius:.4} m h={:.4} m", 2.0 * half_height),
            Shape::Sphere { radius } => format!("sphere r={radius:.4} m"),
            Shape::Mesh(m) => format!("mesh of {} triangles", m.triangles.len()),
        }
    }
}

/// An object model: its shape and its symmetries.
#[derive(Debug, Clone)]
pub struct ObjectModel {
    pub shape: Shape,
    pub symmetry: Symmetry,
}

impl ObjectModel {
    /// A model with the shape's natural symmetry (none for a mesh).
    pub fn new(shape: Shape) -> Self {
        let symmetry = match &shape {
            Shape::Box { .. } => Symmetry::box_like(),
            Shape::Cylinder { .. } => Symmetry::cylinder_like(),
            Shape::Sphere { .. } => Symmetry::sphere_like(),
            Shape::Mesh(_) => Symmetry::none(),
        };
        Self { shape, symmetry }
    }

    /// `x₀` of Eq. 4: the closest surface point among those visible from `view` (model frame);
    /// the plain closest point when `view` is `None` (visibility off) or nothing faces it.
    #[inline]
    pub fn closest_visible_point(&self, p: &Vector3<f64>, view: Option<&Vector3<f64>>) -> SurfacePoint {
        view.and_then(|v| self.shape.closest(p, Some(v)))
            .or_else(|| self.shape.closest(p, None))
            .expect("a validated model always has a closest point")
    }

    /// The plain closest surface point (visibility off).
    pub fn closest_point(&self, p: &Vector3<f64>) -> SurfacePoint {
        self.closest_visible_point(p, None)
    }

    /// Signed distance of `p` (model frame) to the surface, negative inside, without the closest
    /// point: the closed-form distance functions of the primitives (equal to
    /// [`Self::signed_distance`]'s value, at a fraction of the cost); a mesh falls back to it.
    #[inline]
    pub fn signed_distance_value(&self, p: &Vector3<f64>) -> f64 {
        match &self.shape {
            Shape::Box { half } => {
                let q = p.abs() - half;
                q.sup(&Vector3::zeros()).norm() + q.max().min(0.0)
            }
            Shape::Sphere { radius } => p.norm() - radius,
            Shape::Cylinder { radius, half_height } => {
                let (a, b) = ((p.x * p.x + p.y * p.y).sqrt() - radius, p.z.abs() - half_height);
                let (oa, ob) = (a.max(0.0), b.max(0.0));
                (oa * oa + ob * ob).sqrt() + a.max(b).min(0.0)
            }
            Shape::Mesh(_) => self.signed_distance(p).0,
        }
    }

    /// Signed distance of `p` (model frame) to the surface — negative inside — with the closest
    /// surface point. Exact for the primitives; for a mesh the sign is that of `(p − x)·n` at the
    /// closest point x (exact away from edges of non-convex parts).
    pub fn signed_distance(&self, p: &Vector3<f64>) -> (f64, SurfacePoint) {
        let sp = self.closest_point(p);
        (self.signed_at(p, &sp), sp)
    }

    /// [`Self::signed_distance`] where the signed distance is at most `within`, `None` beyond.
    /// A mesh's search starts from that bound on the distance to the surface (a far point is
    /// rejected near the tree's root), so a point deeper inside than `within` is not found
    /// either; it takes `hint` (the token returned for a nearby point) as its first guess, which
    /// only speeds it up, and returns the closest triangle's token for the next query.
    pub fn signed_distance_within(
        &self,
        p: &Vector3<f64>,
        within: f64,
        hint: Option<u32>,
    ) -> Option<(f64, SurfacePoint, Option<u32>)> {
        let Shape::Mesh(m) = &self.shape else {
            if self.signed_distance_value(p) > within {
                return None;
            }
            let (d, sp) = self.signed_distance(p);
            return Some((d, sp, None));
        };
        let c = m.closest(p, &mesh::MeshQuery { hint, within: Some(within), ..Default::default() })?;
        let sp = c.surface_point();
        let d = self.signed_at(p, &sp);
        (d <= within).then_some((d, sp, Some(c.token)))
    }

    /// The signed distance of `p` whose closest surface point is `sp`: negative inside.
    fn signed_at(&self, p: &Vector3<f64>, sp: &SurfacePoint) -> f64 {
        let d = (p - sp.point).norm();
        let inside = match &self.shape {
            Shape::Box { half } => (0..3).all(|k| p[k].abs() < half[k]),
            Shape::Cylinder { radius, half_height } => p.x.hypot(p.y) < *radius && p.z.abs() < *half_height,
            Shape::Sphere { radius } => p.norm() < *radius,
            Shape::Mesh(_) => (p - sp.point).dot(&sp.normal) < 0.0,
        };
        if inside {
            -d
        } else {
            d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn closed_form_signed_distance_equals_the_closest_point_one() {
        let models = [
            ObjectModel::new(Shape::Box { half: Vector3::new(0.02, 0.0325, 0.06) }),
            ObjectModel::new(Shape::Cylinder { radius: 0.015, half_height: 0.06 }),
            ObjectModel::new(Shape::Sphere { radius: 0.03 }),
        ];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for m in &models {
            let (mut inside, mut outside) = (0, 0);
            for _ in 0..5000 {
                let p = Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1));
                let (exact, _) = m.signed_distance(&p);
                let fast = m.signed_distance_value(&p);
                assert!((exact - fast).abs() < 1e-12, "{:?} at {p:?}: {exact} vs {fast}", m.shape);
                if exact < 0.0 {
                    inside += 1;
                } else {
                    outside += 1;
                }
            }
            assert!(inside > 10 && outside > 10, "both signs are exercised");
        }
    }
}
