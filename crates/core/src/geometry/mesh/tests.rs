use super::facing::FacingQuery;
use super::tree::WIDE_STACK;
use super::triangle::ExactTri;
use super::wide::{Child, WIDTH};
use super::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The facing scan of `set` through the query entry: point and token.
fn scan(
    mesh: &TriMesh,
    p: &Vector3<f64>,
    set: &FacingSet,
    hint: Option<u32>,
    tolerance: f64,
) -> Option<(SurfacePoint, u32)> {
    let q = MeshQuery { facing: Some(set), hint, tolerance, ..MeshQuery::default() };
    mesh.closest(p, &q).map(|c| (c.surface_point(), c.token))
}

/// The tree search through the query entry: point and token.
fn tree(
    mesh: &TriMesh,
    p: &Vector3<f64>,
    view: Option<&Vector3<f64>>,
    hint: Option<u32>,
    tolerance: f64,
) -> Option<(SurfacePoint, u32)> {
    mesh.closest(p, &MeshQuery { view, hint, tolerance, facing: None, within: None })
        .map(|c| (c.surface_point(), c.token))
}

fn brute(mesh: &TriMesh, p: &Vector3<f64>, view: Option<&Vector3<f64>>) -> Option<f64> {
    (0..mesh.triangles.len())
        .filter(|&t| view.is_none_or(|v| mesh.normals[t].dot(&(v - mesh.corners(t)[0])) > 0.0))
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            (closest_on_triangle(p, &a, &b, &c) - p).norm()
        })
        .reduce(f64::min)
}

#[test]
fn bvh_query_equals_brute_force() {
    let mesh = blob_mesh(0.04, 20, 30);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..300 {
        let p = crate::math::sample_unit_ball(&mut rng) * 0.1;
        let v = crate::math::sample_unit_vector(&mut rng) * 0.4;
        for view in [None, Some(&v)] {
            let got = tree(&mesh, &p, view, None, 0.0).map(|s| (s.0.point - p).norm());
            let want = brute(&mesh, &p, view);
            match (got, want) {
                (Some(g), Some(w)) => assert!((g - w).abs() < 1e-12, "{g} vs {w}"),
                (g, w) => assert_eq!(g.is_some(), w.is_some()),
            }
        }
    }
}

#[test]
fn a_bounded_query_answers_exactly_within_its_bound_and_nothing_beyond() {
    let mesh = blob_mesh(0.04, 20, 30);
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let (mut near, mut far) = (0, 0);
    for _ in 0..400 {
        let p = crate::math::sample_unit_ball(&mut rng) * 0.1;
        let want = brute(&mesh, &p, None).unwrap();
        let hint = Some(rng.random_range(0..mesh.triangles.len() as u32));
        let within = rng.random_range(0.0..0.05);
        let got = mesh.closest(&p, &MeshQuery { within: Some(within), hint, ..MeshQuery::default() });
        match got {
            Some(c) => {
                near += 1;
                assert!(want <= within && (c.dist2.sqrt() - want).abs() < 1e-12, "{} vs {want}", c.dist2.sqrt());
                assert!(((c.surface_point().point - p).norm() - want).abs() < 1e-12);
            }
            None => {
                far += 1;
                assert!(want > within, "nothing found within {within}, but the surface is {want} away");
            }
        }
    }
    assert!(near > 50 && far > 50, "both cases met: {near} near, {far} far");
}

#[test]
fn single_precision_preselection_misses_nothing_on_the_surface_or_far_from_the_origin() {
    // The wide tree and the facing scan pre-select in f32 relative to the mesh centre; on a
    // mesh 130 m from the origin (f32 spacing there: 8 µm) and for points on or within
    // millimetres of the surface (where a rounding error would pick the wrong triangle),
    // both must still agree with brute force in f64, as must far points and viewpoints
    // (which take the double-precision binary tree).
    let blob = blob_mesh(0.03, 14, 20);
    let offset = Vector3::new(120.0, -45.0, 30.0);
    let mesh = TriMesh::new(blob.vertices.iter().map(|v| v + offset).collect(), blob.triangles.clone()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut set = FacingSet::default();
    for i in 0..600 {
        let s = mesh.sample_surface(&mut rng);
        let p = match i % 4 {
            0 => s.point,
            1 | 2 => s.point + s.normal * rng.random_range(-0.003..0.003),
            _ => offset + crate::math::sample_unit_vector(&mut rng) * 1e7,
        };
        let v = if i % 7 == 0 {
            offset + crate::math::sample_unit_vector(&mut rng) * 1e7
        } else {
            offset + crate::math::sample_unit_vector(&mut rng) * 0.4
        };
        mesh.facing_set(&v, &mut set);
        let hint = Some(rng.random_range(0..mesh.triangles.len() as u32));
        for view in [None, Some(&v)] {
            let want = brute(&mesh, &p, view).unwrap();
            let tree = tree(&mesh, &p, view, hint, 0.0).unwrap().0;
            let got = (tree.point - p).norm();
            assert!((got - want).abs() <= 1e-12 * (1.0 + want), "tree {got} vs {want} at {p:?}");
        }
        if !set.is_empty() {
            let want = brute(&mesh, &p, Some(&v)).unwrap();
            let got = (scan(&mesh, &p, &set, hint, 0.0).unwrap().0.point - p).norm();
            assert!((got - want).abs() <= 1e-12 * (1.0 + want), "scan {got} vs {want} at {p:?}");
        }
    }
}

#[test]
fn edge_plane_closest_point_equals_the_general_routine() {
    // Random triangles (obtuse, thin, and needles, which meshes drop) far from and near the
    // origin, and points around them: the exact test's closest point (projection or edge
    // clamp) agrees with Ericson's routine, and lies on the triangle.
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let (mut interior, mut boundary, mut slivers) = (0, 0, 0);
    for i in 0..4000 {
        let base = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 0.0) * 100.0 * (i % 2) as f64;
        let a = base + crate::math::sample_unit_ball(&mut rng) * 0.02;
        let b = base + crate::math::sample_unit_ball(&mut rng) * 0.02;
        let thin = [1.0, 1e-3, 1e-12][i % 3];
        let c = a + (b - a) * rng.random::<f64>() + crate::math::sample_unit_ball(&mut rng) * 0.02 * thin;
        let n = (b - a).cross(&(c - a));
        let Some(normal) = n.try_normalize(0.0) else { continue };
        if proper(&a, &b, &c).is_none() {
            // A mesh of it alone has nothing left.
            assert_eq!(TriMesh::new(vec![a, b, c], vec![[0, 1, 2]]).unwrap_err(), MeshError::ZeroArea);
            slivers += 1;
            continue;
        }
        let ex = ExactTri::new([a, b, c], normal);
        for k in 0..4 {
            // Half of the points above the triangle's interior, half anywhere around it.
            let (u, v) = (rng.random::<f64>(), rng.random::<f64>());
            let (u, v) = if u + v > 1.0 { (1.0 - u, 1.0 - v) } else { (u, v) };
            let p = if k % 2 == 0 {
                a + (b - a) * u + (c - a) * v + normal * rng.random_range(-0.01..0.01)
            } else {
                (a + b + c) / 3.0 + crate::math::sample_unit_ball(&mut rng) * 0.04
            };
            let (d2, x) = ex.closest(&p);
            let want = (closest_on_triangle(&p, &a, &b, &c) - p).norm();
            assert!((d2.sqrt() - want).abs() <= 1e-12 * (1.0 + base.norm()), "{} vs {want}", d2.sqrt());
            assert!((d2.sqrt() - (p - x).norm()).abs() <= 1e-12 * (1.0 + base.norm()), "{d2} vs the point's");
            assert_eq!(d2, ex.dist2(&p));
            // On the triangle: in its plane and inside its edges (to rounding).
            let tol = 1e-12 * (1.0 + base.norm());
            assert!(normal.dot(&(x - a)).abs() <= tol, "off the plane");
            for (u, v) in [(a, b), (b, c), (c, a)] {
                assert!(normal.dot(&(v - u).cross(&(x - u))) >= -tol * (v - u).norm(), "outside an edge");
            }
            let inside = (d2 - normal.dot(&(p - a)).powi(2)).abs() <= 1e-9 * d2;
            interior += inside as usize;
            boundary += !inside as usize;
        }
    }
    assert!(interior > 1000 && boundary > 1000 && slivers > 500, "{interior} {boundary} {slivers}");
}

#[test]
fn near_ties_across_an_edge_survive_the_single_precision_preselection() {
    // A point 1 mm above a triangle, 0.5 µm inside one of its edges: the neighbour across the
    // edge is farther by ~10⁻¹⁰ m, less than f32 rounding of the bounds (~10⁻⁹ m). With the
    // neighbour as the hint, a pre-selection without its margin rejects the true triangle.
    let blob = blob_mesh(0.03, 14, 20);
    let offset = Vector3::new(120.0, -45.0, 30.0);
    let mesh = TriMesh::new(blob.vertices.iter().map(|v| v + offset).collect(), blob.triangles.clone()).unwrap();
    let mut set = FacingSet::default();
    for t in (0..mesh.triangles.len()).step_by(3) {
        let [a, b, c] = mesh.corners(t);
        let edge_mid = (a + b) / 2.0;
        let inward = ((a + b + c) / 3.0 - edge_mid).normalize();
        let p = edge_mid + inward * 5e-7 + mesh.normals[t] * 1e-3;
        let v = p + mesh.normals[t] * 0.4;
        let mut ranked: Vec<(f64, u32)> = (0..mesh.triangles.len())
            .filter(|&u| mesh.faces(u, &v))
            .map(|u| {
                let [a, b, c] = mesh.corners(u);
                ((closest_on_triangle(&p, &a, &b, &c) - p).norm(), u as u32)
            })
            .collect();
        ranked.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        let (want, second) = (ranked[0].0, ranked[1].1);
        mesh.facing_set(&v, &mut set);
        let token = mesh.order.iter().position(|&t| t == second).unwrap() as u32;
        let scan = (scan(&mesh, &p, &set, Some(token), 0.0).unwrap().0.point - p).norm();
        let tree = (tree(&mesh, &p, Some(&v), Some(token), 0.0).unwrap().0.point - p).norm();
        // Within a few roundings of coordinates ≈ 130 m (ulp 2.8·10⁻¹⁴ m), far below the gap
        // to the neighbour (~10⁻¹⁰ m): the queries compute the closest point by their own
        // formula, not by `closest_on_triangle`.
        for got in [scan, tree] {
            assert!((got - want).abs() <= 1e-13, "{got} vs {want} (gap {:.1e})", ranked[1].0 - want);
        }
    }
}

#[test]
fn a_facing_set_never_filled_or_made_for_another_mesh_does_not_panic() {
    let small = box_mesh(Vector3::new(0.01, 0.02, 0.03));
    let big = blob_mesh(0.03, 12, 16);
    let p = Vector3::new(0.0, 0.0, 0.1);
    assert!(scan(&small, &p, &FacingSet::default(), Some(3), 0.0).is_none());
    let mut set = FacingSet::default();
    big.facing_set(&Vector3::new(0.0, 0.0, 0.5), &mut set);
    // Answers from a foreign set are meaningless but must stay inside the mesh.
    let got = scan(&small, &p, &set, Some(500), 0.0);
    assert!(got.is_none_or(|(_, token)| (token as usize) < small.triangles.len()));
}

#[test]
fn wide_nodes_hold_every_leaf_once() {
    // Collapsing the binary tree keeps each of its leaves exactly once, so every triangle is
    // reachable from the wide root.
    for mesh in [blob_mesh(0.03, 3, 3), blob_mesh(0.03, 12, 16), box_mesh(Vector3::new(0.01, 0.02, 0.03))] {
        let mut seen = vec![0u32; mesh.triangles.len()];
        for node in &mesh.wide {
            for child in node.child {
                if let Child::Leaf { start, count } = child {
                    for &t in &mesh.order[start as usize..(start + count) as usize] {
                        seen[t as usize] += 1;
                    }
                }
            }
        }
        assert!(seen.iter().all(|&n| n == 1), "{seen:?}");
        assert!((WIDTH - 1) * mesh.wide_depth < WIDE_STACK);
    }
}

#[test]
fn wide_lane_bounds_never_exceed_the_distance_to_their_triangles() {
    // Each lane's lower bound (box and disc) must stay below the true distance to every
    // triangle under it, up to the single-precision margin, for points on, near and far
    // from a smooth dense surface (where the disc is thin and tight), a box (flat faces,
    // sharp edges) and a blob 130 m from the origin.
    fn under(mesh: &TriMesh, child: Child, out: &mut Vec<usize>) {
        match child {
            Child::Leaf { start, count } => {
                out.extend(mesh.order[start as usize..(start + count) as usize].iter().map(|&t| t as usize))
            }
            Child::Inner(i) => mesh.wide[i as usize].child.iter().for_each(|&c| under(mesh, c, out)),
            Child::Empty => {}
        }
    }
    let far = blob_mesh(0.03, 14, 20);
    let offset = Vector3::new(120.0, -45.0, 30.0);
    let far = TriMesh::new(far.vertices.iter().map(|v| v + offset).collect(), far.triangles.clone()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let (mut tight, mut total) = (0usize, 0usize);
    for mesh in [blob_mesh(0.04, 40, 60), box_mesh(Vector3::new(0.01, 0.02, 0.03)), far] {
        let lists: Vec<Vec<Vec<usize>>> = mesh
            .wide
            .iter()
            .map(|n| {
                n.child
                    .iter()
                    .map(|&c| {
                        let mut v = Vec::new();
                        under(&mesh, c, &mut v);
                        v
                    })
                    .collect()
            })
            .collect();
        for i in 0..300 {
            let s = mesh.sample_surface(&mut rng);
            let p = match i % 3 {
                0 => s.point,
                1 => s.point + s.normal * rng.random_range(-0.01..0.01),
                _ => mesh.centre + crate::math::sample_unit_ball(&mut rng) * 0.2,
            };
            let q = p - mesh.centre;
            let margin = mesh.single_precision_margin(&q).unwrap();
            let lb = |node: &WideNode| node.lower_dist2([q.x as f32, q.y as f32, q.z as f32]);
            for (node, lists) in mesh.wide.iter().zip(&lists) {
                for (l, (bound, tris)) in lb(node).iter().zip(lists).enumerate() {
                    let Some(d) = tris
                        .iter()
                        .map(|&t| {
                            let [a, b, c] = mesh.corners(t);
                            (closest_on_triangle(&p, &a, &b, &c) - p).norm()
                        })
                        .reduce(f64::min)
                    else {
                        assert!(bound.is_infinite(), "empty lane {l}");
                        continue;
                    };
                    let b = (*bound as f64).sqrt();
                    assert!(b <= d + margin, "lane bound {b} above distance {d} (margin {margin})");
                    total += 1;
                    tight += (b >= 0.9 * d) as usize;
                }
            }
        }
    }
    // The bounds are not vacuous: most lanes are bounded within 10 % of their distance.
    assert!(tight * 2 > total, "{tight} of {total} tight");
}

#[test]
fn facing_set_scan_and_hinted_queries_equal_brute_force_whatever_the_hint() {
    let mesh = blob_mesh(0.03, 8, 10);
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut set = FacingSet::default();
    for _ in 0..300 {
        let p = crate::math::sample_unit_ball(&mut rng) * 0.06;
        let v = crate::math::sample_unit_vector(&mut rng) * 0.4;
        mesh.facing_set(&v, &mut set);
        let want = brute(&mesh, &p, Some(&v)).unwrap();
        let plain = scan(&mesh, &p, &set, None, 0.0).unwrap();
        assert!(((plain.0.point - p).norm() - want).abs() < 1e-12);
        // The distance-only query gives the same token, and the distance of its point (to
        // rounding: the exact test computes the distance from the edge offsets, not from
        // the point).
        let (d2, token) = mesh
            .closest(&p, &MeshQuery { facing: Some(&set), ..MeshQuery::default() })
            .map(|c| (c.dist2, c.token))
            .unwrap();
        assert_eq!(token, plain.1);
        assert!((d2.sqrt() - (plain.0.point - p).norm()).abs() < 1e-15, "{d2}");
        let by_tree = tree(&mesh, &p, Some(&v), None, 0.0).unwrap();
        assert!(((by_tree.0.point - p).norm() - want).abs() < 1e-12);
        for _ in 0..3 {
            let h = rng.random_range(0..mesh.triangles.len() as u32);
            assert_eq!(scan(&mesh, &p, &set, Some(h), 0.0).unwrap(), plain, "scan answer depends on the hint");
            assert_eq!(tree(&mesh, &p, Some(&v), Some(h), 0.0).unwrap(), by_tree, "tree answer depends on the hint");
        }
    }
}

#[test]
fn tolerant_queries_stay_within_their_factor_of_the_exact_distance() {
    // 2,400 triangles take the scan alone, 160 the candidate cells first.
    for mesh in [blob_mesh(0.03, 30, 40), blob_mesh(0.03, 8, 10)] {
        tolerant_queries_within_their_factor(&mesh);
    }
}

fn tolerant_queries_within_their_factor(mesh: &TriMesh) {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut set = FacingSet::default();
    let (mut looser, mut total) = (0, 0);
    for _ in 0..300 {
        let p = crate::math::sample_unit_ball(&mut rng) * 0.08;
        let v = crate::math::sample_unit_vector(&mut rng) * 0.4;
        mesh.facing_set(&v, &mut set);
        let want = brute(mesh, &p, Some(&v)).unwrap();
        for tau in [0.05, 0.5] {
            let hint = Some(rng.random_range(0..mesh.triangles.len() as u32));
            let scanned = scan(mesh, &p, &set, hint, tau).unwrap().0;
            let searched = tree(mesh, &p, Some(&v), hint, tau).unwrap().0;
            for got in [(scanned.point - p).norm(), (searched.point - p).norm()] {
                assert!(got >= want - 1e-12 && got <= (1.0 + tau) * want + 1e-12, "{got} vs {want}, τ {tau}");
                looser += (got > want + 1e-12) as u32;
                total += 1;
            }
        }
    }
    // The tolerance is used (some answers are not the exact ones), not only allowed.
    assert!(looser > 0 && looser < total, "{looser} of {total} answers inexact");
}

#[test]
fn candidate_lists_bound_every_triangle_from_below_even_on_cell_boundaries() {
    // For points anywhere in the grid — on cell faces and corners too, where the lookup may
    // round into a neighbour — each listed bound is at most the true distance, the list is
    // sorted, and the cutoff bounds every triangle left out. A flat box mesh lists all its
    // triangles; the 160-triangle blob leaves most out.
    for mesh in [blob_mesh(0.03, 8, 10), box_mesh(Vector3::new(0.01, 0.02, 0.03))] {
        let grid = mesh.candidate_grid().unwrap();
        let (origin, size, dims) = grid.layout();
        let mut rng = ChaCha8Rng::seed_from_u64(14);
        let (mut unlisted, mut checked) = (0, 0);
        for i in 0..2000 {
            let mut q: Vector3<f64> = Vector3::from_fn(|k, _| rng.random_range(0.0..dims[k] as f64));
            // Every other point snapped onto cell faces (one to three coordinates).
            for k in 0..(i % 4).min(3) {
                q[k] = q[k].floor();
            }
            let p = origin + q * size;
            let Some((entries, cutoff, r)) = grid.cell(&p) else { continue };
            assert!(r <= size * 3f64.sqrt() / 2.0 * (1.0 + 1e-6), "{r} from the centre of its cell");
            let exact = |t: u32| {
                let [a, b, c] = mesh.leaf_tris[t as usize].corners;
                (closest_on_triangle(&p, &a, &b, &c) - p).norm()
            };
            assert!(entries.windows(2).all(|w| w[0].dist <= w[1].dist), "list not sorted");
            assert!(entries.last().is_none_or(|e| e.dist as f64 <= cutoff));
            for e in entries {
                let lb = e.dist as f64 - r;
                assert!(lb <= exact(e.token), "bound {lb} above {}", exact(e.token));
            }
            for t in 0..mesh.leaf_tris.len() as u32 {
                if entries.iter().all(|e| e.token != t) {
                    assert!(cutoff - r <= exact(t), "cutoff {cutoff} − {r} above {}", exact(t));
                    unlisted += 1;
                }
            }
            checked += 1;
        }
        assert!(checked > 1900, "{checked} points in the grid");
        if mesh.triangles.len() > super::cells::MAX_LIST {
            assert!(unlisted > 0);
        }
    }
}

#[test]
fn candidate_walk_hands_over_to_the_scan_when_nothing_near_faces_the_sensor() {
    // Seen from far −x, only the −x half of the blob faces the sensor: a point just outside
    // its +x side has no facing triangle in its cell's list, so the walk cannot settle it and
    // the scan must; a point on the −x side is settled by the walk. Both equal brute force.
    let mesh = blob_mesh(0.03, 8, 10);
    let v = Vector3::new(-0.4, 0.01, 0.02);
    let mut set = FacingSet::default();
    mesh.facing_set(&v, &mut set);
    let query = FacingQuery::new(&mesh, &set, 0.0);
    for (p, settled) in [(Vector3::new(0.034, 0.002, -0.001), false), (Vector3::new(-0.033, 0.001, 0.002), true)] {
        assert_eq!(query.walk(&p).1, settled, "at {p:?}");
        let want = brute(&mesh, &p, Some(&v)).unwrap();
        let got = (scan(&mesh, &p, &set, None, 0.0).unwrap().0.point - p).norm();
        assert!((got - want).abs() < 1e-15, "{got} vs {want}");
    }
}

#[test]
fn box_mesh_is_outward_and_ray_cast_hits_it() {
    let m = box_mesh(Vector3::new(0.01, 0.02, 0.03));
    for t in 0..m.triangles.len() {
        let c = m.corners(t).iter().sum::<Vector3<f64>>() / 3.0;
        assert!(m.normals[t].dot(&c) > 0.0, "triangle {t} wound inward");
    }
    let hit = m.ray_cast(&Vector3::new(-1.0, 0.0, 0.0), &Vector3::x(), 10.0).unwrap();
    assert!((hit - 0.99).abs() < 1e-12);
    assert!(m.ray_cast(&Vector3::new(-1.0, 0.5, 0.0), &Vector3::x(), 10.0).is_none());
    assert!((m.area() - 2.0 * (0.02 * 0.04 + 0.02 * 0.06 + 0.04 * 0.06)).abs() < 1e-12);
}

#[test]
fn bad_meshes_are_rejected() {
    assert_eq!(TriMesh::new(vec![], vec![]).unwrap_err(), MeshError::Empty);
    let v = vec![Vector3::zeros(), Vector3::x(), Vector3::y()];
    assert!(matches!(TriMesh::new(v.clone(), vec![[0, 1, 5]]), Err(MeshError::BadIndex { .. })));
    assert_eq!(TriMesh::new(v.clone(), vec![[0, 1, 1]]).unwrap_err(), MeshError::ZeroArea);
    // A needle 1 m long and 10⁻¹⁰ m wide is dropped; beside a regular triangle it does not
    // count, and alone it leaves nothing.
    let needle = vec![Vector3::zeros(), Vector3::x(), Vector3::new(0.5, 1e-10, 0.0), Vector3::new(0.0, 0.0, 1.0)];
    assert_eq!(TriMesh::new(needle.clone(), vec![[0, 1, 2]]).unwrap_err(), MeshError::ZeroArea);
    let m = TriMesh::new(needle, vec![[0, 1, 2], [0, 1, 3]]).unwrap();
    assert_eq!(m.triangles, vec![[0, 1, 3]]);
    let mut bad = v;
    bad[1].x = f64::NAN;
    assert!(matches!(TriMesh::new(bad, vec![[0, 1, 2]]), Err(MeshError::NonFinite { index: 1 })));
}
