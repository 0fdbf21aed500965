//! Exact distances between the robot's collision shapes and the scene's shapes (parry3d).
//!
//! How it works: every `<collision>` element of a link becomes a parry shape once — boxes,
//! cylinders (parry's axis is y, the URDF's is z: a fixed quarter turn about x is folded into the
//! element's origin), capsules, spheres and meshes (their convex hull, see [`reduced_hull`]) —
//! with a bounding sphere. Object models become parry shapes too; a mesh object becomes convex
//! parts (see [`mesh_parts`]). The distance from a
//! set of placed robot bodies to one placed shape is the smallest GJK/EPA distance over the bodies,
//! visited nearest bounding sphere first: once a body's sphere gap is no smaller than the best
//! distance so far, none of the remaining bodies can be nearer, so most pairs are never tested.
//! Touching or overlapping bodies have distance 0 (a collision); convex parts are solid, so a
//! body wholly inside one overlaps it (a mesh kept as triangles catches a body inside by the
//! mesh's signed distance at the body's centre). A mesh body is centred on its bounding box so
//! its sphere is tight. Certifying a segment needs only to know that the clearance exceeds some
//! amount: [`min_distance_up_to`] stops at the bounding spheres once they show that.
//!
//! This is the only place that speaks parry3d; poses cross as nalgebra 0.35 `Isometry3`, turned
//! into parry's own nalgebra type component by component.

use crate::geometry::{mesh_io, ObjectModel, Shape};
use crate::math::Pose;
use crate::robot::shape::{GeometrySpec, ShapeSpec};
use nalgebra::{Point3, Vector3};
use parry3d_f64::math::{Isometry as PIso, Point as PPoint, Vector as PVec};
use parry3d_f64::na::{Quaternion as PQuat, Translation3 as PTrans, UnitQuaternion as PUQuat};
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{ConvexPolyhedron, RoundShape, SharedShape};
use std::sync::Arc;

/// parry's isometry for one of ours.
pub(crate) fn to_parry(p: &Pose) -> PIso<f64> {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    PIso::from_parts(PTrans::new(t.x, t.y, t.z), PUQuat::new_unchecked(PQuat::new(q.w, q.i, q.j, q.k)))
}

fn pvec(v: &Vector3<f64>) -> PVec<f64> {
    PVec::new(v.x, v.y, v.z)
}

/// One collision shape in the frame of the link that carries it.
#[derive(Clone)]
pub struct Body {
    pub shape: SharedShape,
    /// Pose of the shape in the link frame (parry's axis convention folded in).
    pub local: Pose,
    /// Radius of a sphere about `local`'s origin that holds the shape.
    pub radius: f64,
}

impl std::fmt::Debug for Body {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Body").field("local", &self.local).field("radius", &self.radius).finish()
    }
}

/// Quarter turn that takes parry's y axis onto our z axis.
fn y_to_z() -> nalgebra::UnitQuaternion<f64> {
    nalgebra::UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2)
}

impl Body {
    /// The parry body for a URDF collision element; a mesh becomes its convex hull.
    pub fn from_spec(spec: &ShapeSpec, origin: &Pose) -> Result<Self, String> {
        Ok(match spec {
            ShapeSpec::Box { size } => {
                let h = Vector3::from(*size) / 2.0;
                Self { shape: SharedShape::cuboid(h.x, h.y, h.z), local: *origin, radius: h.norm() }
            }
            ShapeSpec::Cylinder { radius, length } => Self {
                shape: SharedShape::cylinder(length / 2.0, *radius),
                local: origin * Pose::from_parts(Default::default(), y_to_z()),
                radius: radius.hypot(length / 2.0),
            },
            ShapeSpec::Capsule { radius, length } => Self {
                shape: SharedShape::capsule_z(length / 2.0, *radius),
                local: *origin,
                radius: length / 2.0 + radius,
            },
            ShapeSpec::Sphere { radius } => Self { shape: SharedShape::ball(*radius), local: *origin, radius: *radius },
            ShapeSpec::Mesh { path, scale } => {
                let mesh = mesh_io::load_mesh(path, 1.0).map_err(|e| crate::report::chain(&e))?;
                let pts: Vec<PPoint<f64>> =
                    mesh.vertices.iter().map(|v| PPoint::new(v.x * scale[0], v.y * scale[1], v.z * scale[2])).collect();
                // The shape is centred on its bounding box, so the sphere about `local` is tight
                // (a link's mesh is drawn about the joint, often far from its middle).
                let (lo, hi) =
                    pts.iter().fold((PVec::repeat(f64::INFINITY), PVec::repeat(f64::NEG_INFINITY)), |(lo, hi), p| {
                        (lo.inf(&p.coords), hi.sup(&p.coords))
                    });
                let c = 0.5 * (lo + hi);
                let pts: Vec<PPoint<f64>> = pts.iter().map(|p| PPoint::from(p.coords - c)).collect();
                let radius = pts.iter().map(|p| p.coords.norm()).fold(0.0, f64::max);
                let hull = ConvexPolyhedron::from_convex_hull(&pts)
                    .ok_or_else(|| format!("{}: the mesh has no convex hull (flat or empty)", path.display()))?;
                let (shape, border) = reduced_hull(hull);
                Self { shape, local: origin * Pose::translation(c.x, c.y, c.z), radius: radius + border }
            }
        })
    }
}

/// Most vertices a robot mesh's hull keeps (see [`reduced_hull`]).
pub const HULL_MAX_VERTICES: usize = 48;
/// A reduced hull stops growing once every vertex of the full hull lies within this of it (m).
pub const HULL_TOLERANCE_M: f64 = 0.5e-3;

/// A convex hull with at most [`HULL_MAX_VERTICES`] vertices that contains `hull`: the hull of a
/// subset of its vertices, grown greedily by the vertex farthest outside, dilated by the largest
/// distance of any left-out vertex (a rounded polyhedron). Distances to it are lower bounds on
/// the distances to `hull`, smaller by at most the returned border. GJK's support function scans
/// a polyhedron's vertices, so the hull's size sets the cost of every distance.
pub fn reduced_hull(hull: ConvexPolyhedron) -> (SharedShape, f64) {
    let all: Vec<PPoint<f64>> = hull.points().to_vec();
    if all.len() <= HULL_MAX_VERTICES {
        return (SharedShape::new(hull), 0.0);
    }
    let coords: Vec<Vector3<f64>> = all.iter().map(|p| Vector3::new(p.x, p.y, p.z)).collect();
    let mut kept: Vec<usize> = crate::math::farthest_point_order(&coords, 0, 8, |_| true);
    let mut best = (SharedShape::new(hull), 0.0);
    loop {
        let pts: Vec<PPoint<f64>> = kept.iter().map(|&i| all[i]).collect();
        let Some(part) = ConvexPolyhedron::from_convex_hull(&pts) else { return best };
        let (far, outside) = all
            .iter()
            .enumerate()
            .map(|(i, p)| (i, part.distance_to_local_point(p, true)))
            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        if outside <= HULL_TOLERANCE_M || kept.len() >= HULL_MAX_VERTICES {
            best = (SharedShape(Arc::new(RoundShape { inner_shape: part, border_radius: outside })), outside);
            return best;
        }
        kept.push(far);
    }
}

/// The bodies of a link's `<collision>` elements; on failure, the element and why (a robot's
/// are built once: [`crate::robot::RobotModel::collision_bodies`]).
pub fn link_bodies(collisions: &[GeometrySpec]) -> Result<Vec<Body>, (&GeometrySpec, String)> {
    collisions.iter().map(|g| Body::from_spec(&g.shape, &g.origin).map_err(|e| (g, e))).collect()
}

/// An object model as a parry shape.
pub fn object_shape(model: &ObjectModel) -> SharedShape {
    match &model.shape {
        Shape::Box { half } => SharedShape::cuboid(half.x, half.y, half.z),
        // Our cylinder's axis is z; the quarter turn is applied in `Target::new`.
        Shape::Cylinder { radius, half_height } => SharedShape::cylinder(*half_height, *radius),
        Shape::Sphere { radius } => SharedShape::ball(*radius),
        Shape::Mesh(m) => mesh_parts(m),
    }
}

/// How far the convex parts of a mesh object may stand out from its surface, as V-HACD's
/// concavity (its default; a share of the bounding box's diagonal).
pub const MESH_PART_CONCAVITY: f64 = 0.01;

/// A mesh object as a compound of convex parts (V-HACD, parry3d; each part is the hull of the
/// mesh's triangles clipped to a voxel part, so together they cover the surface), computed once
/// per mesh and cached. GJK on a few dozen small hulls replaces a per-triangle search of the
/// triangle mesh (17 parts and 45× faster on the 4,512-triangle mug). The parts contain the
/// surface, so a distance to them is a lower bound on the distance to the mesh (conservative for
/// clearance); it is smaller where a part bridges a concave corner: by up to 3.9 mm in a cup's
/// inner floor–wall corner (`tests/planning_cost.rs`), 1.0 mm about the mug's outside. Parts with more
/// than [`HULL_MAX_VERTICES`] vertices are reduced as robot hulls are. A mesh whose decomposition
/// yields nothing stays a triangle mesh.
pub fn mesh_parts(m: &Arc<crate::geometry::TriMesh>) -> SharedShape {
    use std::collections::HashMap;
    use std::hash::{Hash, Hasher};
    use std::sync::{Mutex, OnceLock, Weak};
    type ByAddress = HashMap<usize, (Weak<crate::geometry::TriMesh>, SharedShape)>;
    // By the mesh's address (checked against a weak reference, so a freed mesh's address
    // reused by another is not mistaken for it), then by its content. A content entry is made
    // before its decomposition runs, so a second caller waits for the first one's result
    // instead of computing it again.
    static BY_ADDRESS: OnceLock<Mutex<ByAddress>> = OnceLock::new();
    static BY_CONTENT: OnceLock<Mutex<HashMap<u64, Arc<OnceLock<SharedShape>>>>> = OnceLock::new();
    let address = Arc::as_ptr(m) as usize;
    let by_address = BY_ADDRESS.get_or_init(Default::default);
    if let Some((w, s)) = by_address.lock().unwrap_or_else(|e| e.into_inner()).get(&address) {
        if w.upgrade().is_some_and(|a| Arc::ptr_eq(&a, m)) {
            return s.clone();
        }
    }
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for v in &m.vertices {
        v.iter().for_each(|x| x.to_bits().hash(&mut h));
    }
    m.triangles.hash(&mut h);
    let key = h.finish();
    let cache = BY_CONTENT.get_or_init(Default::default);
    let entry = cache.lock().unwrap_or_else(|e| e.into_inner()).entry(key).or_default().clone();
    let shape = entry.get_or_init(|| decompose(m)).clone();
    let mut by_address = by_address.lock().unwrap_or_else(|e| e.into_inner());
    by_address.retain(|_, (w, _)| w.strong_count() > 0);
    by_address.insert(address, (Arc::downgrade(m), shape.clone()));
    shape
}

/// Starts computing a mesh object's convex parts ([`mesh_parts`]) on a thread of its own, so
/// that the grasp and planning stages, which need them, find them ready; the pipeline calls it
/// when the estimate starts. Nothing for the primitives.
pub fn prepare_parts(model: &ObjectModel) {
    if let Shape::Mesh(m) = &model.shape {
        let m = m.clone();
        // The parts are cached by content: a thread that cannot start leaves the work to the
        // first stage that asks.
        let _ = std::thread::Builder::new().name("mesh parts".into()).spawn(move || {
            mesh_parts(&m);
        });
    }
}

/// V-HACD's parts of a mesh, reduced (see [`mesh_parts`]).
fn decompose(m: &crate::geometry::TriMesh) -> SharedShape {
    let v: Vec<PPoint<f64>> = m.vertices.iter().map(|p| PPoint::from(pvec(p))).collect();
    let params =
        parry3d_f64::transformation::vhacd::VHACDParameters { concavity: MESH_PART_CONCAVITY, ..Default::default() };
    let parts = SharedShape::convex_decomposition_with_params(&v, &m.triangles, &params);
    let parts: Vec<(PIso<f64>, SharedShape)> = parts
        .as_compound()
        .map(|c| {
            c.shapes()
                .iter()
                .map(|(iso, part)| match part.as_convex_polyhedron() {
                    Some(hull) => (*iso, reduced_hull(hull.clone()).0),
                    None => (*iso, part.clone()),
                })
                .collect()
        })
        .unwrap_or_default();
    if !parts.is_empty() {
        SharedShape::compound(parts)
    } else {
        // Our meshes are validated on load (finite, indexed, non-empty), which is all parry asks.
        SharedShape::trimesh(v, m.triangles.clone()).unwrap_or_else(|_| SharedShape::ball(m_radius(m)))
    }
}

fn m_radius(m: &crate::geometry::TriMesh) -> f64 {
    m.vertices.iter().map(|v| v.norm()).fold(0.0, f64::max)
}

/// A shape of the scene (an obstacle or the object at one hypothesis) ready for queries.
#[derive(Clone)]
pub struct Target {
    placed: Placed,
    /// For mesh objects: the model and its pose, to catch bodies wholly inside.
    inside: Option<(Arc<ObjectModel>, Pose)>,
}

impl Target {
    pub fn new(model: &ObjectModel, shape: &SharedShape, pose: &Pose) -> Self {
        let placed = match model.shape {
            Shape::Cylinder { .. } => pose * Pose::from_parts(Default::default(), y_to_z()),
            _ => *pose,
        };
        // Convex parts are solid; a triangle mesh is a surface, so a body inside it is caught by
        // the signed distance.
        let inside = (matches!(model.shape, Shape::Mesh(_)) && shape.as_trimesh().is_some())
            .then(|| (Arc::new(model.clone()), *pose));
        Self {
            placed: Placed {
                shape: shape.clone(),
                iso: to_parry(&placed),
                centre: (pose * Point3::from(model.shape.box_centre())).coords,
                radius: model.shape.extent_radius(),
            },
            inside,
        }
    }
}

/// A shape placed in the world with a sphere around it (a robot body, or a scene shape).
#[derive(Clone)]
pub struct Placed {
    shape: SharedShape,
    iso: PIso<f64>,
    centre: Vector3<f64>,
    radius: f64,
}

impl Placed {
    pub fn new(body: &Body, link_pose: &Pose) -> Self {
        let world = link_pose * body.local;
        Self { shape: body.shape.clone(), iso: to_parry(&world), centre: world.translation.vector, radius: body.radius }
    }

    /// Distance between the two bounding spheres (0 when they overlap): a lower bound.
    pub fn gap(&self, other: &Placed) -> f64 {
        ((self.centre - other.centre).norm() - self.radius - other.radius).max(0.0)
    }

    /// Exact distance between the two shapes (0 when they touch or overlap).
    pub fn distance(&self, other: &Placed) -> f64 {
        shape_distance(&self.iso, &self.shape, &other.iso, &other.shape).unwrap_or_else(|| self.gap(other)).max(0.0)
    }
}

/// parry's distance between two placed shapes. Two cuboids go through GJK: parry 0.25's dedicated
/// cuboid–cuboid routine returns wrong distances for boxes with parallel axes (tested in
/// `tests/planning_cost.rs`).
pub fn shape_distance(iso1: &PIso<f64>, s1: &SharedShape, iso2: &PIso<f64>, s2: &SharedShape) -> Option<f64> {
    if let (Some(c1), Some(c2)) = (s1.as_cuboid(), s2.as_cuboid()) {
        let pos12 = iso1.inv_mul(iso2);
        return Some(parry3d_f64::query::details::distance_support_map_support_map(&pos12, c1, c2));
    }
    parry3d_f64::query::distance(iso1, s1.as_ref(), iso2, s2.as_ref()).ok()
}

/// Smallest distance from the bodies to `target` (0: touching or overlapping), nearest bounding
/// sphere first; stops early once it is known to be below `stop_below`, or once every body left
/// has a sphere gap of at least `enough` (then the result is a lower bound ≥ `enough`). With
/// `inside`, a body whose centre is inside that mesh model counts as touching.
fn nearest(
    bodies: &[Placed],
    target: &Placed,
    inside: Option<&(Arc<ObjectModel>, Pose)>,
    stop_below: f64,
    enough: f64,
) -> f64 {
    let mut order: Vec<(f64, usize)> = bodies.iter().enumerate().map(|(i, b)| (b.gap(target), i)).collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut best = f64::INFINITY;
    for (gap, i) in order {
        if gap >= best || best <= stop_below {
            break;
        }
        if gap >= enough {
            // Every body left is at least `gap` away.
            return best.min(gap);
        }
        let b = &bodies[i];
        best = best.min(b.distance(target));
        if let Some((model, pose)) = inside {
            let c = pose.inverse_transform_point(&Point3::from(b.centre)).coords;
            if model.signed_distance(&c).0 < 0.0 {
                best = 0.0;
            }
        }
    }
    best
}

/// Smallest distance between two sets of placed bodies (0: touching or overlapping).
pub fn placed_distance(a: &[Placed], b: &[Placed]) -> f64 {
    b.iter().map(|y| nearest(a, y, None, 0.0, f64::INFINITY)).fold(f64::INFINITY, f64::min)
}

/// Smallest distance from the placed bodies to the target (0: touching or overlapping), nearest
/// bounding sphere first; stops early once it is known to be below `stop_below`.
pub fn min_distance(bodies: &[Placed], target: &Target, stop_below: f64) -> f64 {
    nearest(bodies, &target.placed, target.inside.as_ref(), stop_below, f64::INFINITY)
}

/// [`min_distance`], exact up to `enough`: once every body is known to be at least `enough` away
/// (bounding spheres), that lower bound is returned instead.
pub fn min_distance_up_to(bodies: &[Placed], target: &Target, enough: f64) -> f64 {
    nearest(bodies, &target.placed, target.inside.as_ref(), 0.0, enough)
}
