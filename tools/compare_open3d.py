#!/usr/bin/env python3
"""posegrasp's `estimate` beside Open3D's global registration, on the same clouds.

The peer is Open3D's tutorial pipeline (``pipelines/global_registration``): both clouds voxel
down-sampled, normals and FPFH features, RANSAC on feature matches, then point-to-plane ICP on
the full clouds. posegrasp runs as a user would: ``posegrasp estimate`` as a process, its most
likely pose read from the file it writes. Both are timed as whole processes' work on one case
(Open3D: model sampling, features, RANSAC and ICP; posegrasp: the process's wall time, mesh
loading included), on the same machine, one after the other.

Cases:

* **sparse** — the held-out set's own cases (``posegrasp heldout --export``: its generated and
  published meshes, depth, stereo and tactile clouds, false matches; no default is tuned on it),
  those with 30–200 points;
* **dense** — depth-camera clouds that Open3D's own ray caster renders here (not posegrasp's
  generator): a 1280 × 960 camera 0.5–0.8 m away looking at a held-out mesh in a random pose,
  every pixel that meets the mesh a point, noise 1 mm along the ray (each point's covariance is
  written beside it, as a depth camera's driver would give it), 10,000 points drawn from them.

posegrasp runs with its defaults (it is not told a case's outlier rate); Open3D's RANSAC runs in
parallel and is not repeatable run to run, whatever its seed; Open3D's time includes reading the
PLY with a small Python parser.

Errors are those of ``posegrasp heldout``: the model origin's distance and the rotation angle
(modulo the declared symmetry axis, if any) between the estimate and the truth.

Needs the Python packages ``open3d`` and ``numpy``. Usage::

    cargo build --release
    python3 tools/compare_open3d.py --posegrasp target/release/posegrasp --out out/open3d

It writes ``cases.csv`` (one row per case and method) and prints a summary table.
"""

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

try:
    import open3d as o3d
except ImportError as e:  # pragma: no cover - depends on the machine
    sys.exit(f"compare_open3d.py needs the Python package open3d (pip install open3d): {e}")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HELDOUT_MESHES = os.path.join(ROOT, "tests", "data", "heldout", "pybullet_random_urdfs")
# The held-out meshes for the dense clouds (270–1,100 triangles) and the scale the held-out set
# uses for pybullet's random objects (0.015: objects 5–15 cm across).
DENSE_MESHES = ["505", "042", "301", "190", "145", "000", "909", "027"]
DENSE_SCALE = 0.015


def quat_wxyz_to_matrix(q):
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def rotation_angle_deg(ra, rb, axis=None):
    """Geodesic angle between two rotations, modulo a continuous symmetry about `axis` (model
    frame) when one is declared: then the angle between the turned axes."""
    if axis is not None:
        a = np.asarray(axis, dtype=float)
        a /= np.linalg.norm(a)
        c = np.clip(np.dot(ra @ a, rb @ a), -1.0, 1.0)
        return math.degrees(math.acos(c))
    r = ra.T @ rb
    c = np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0)
    return math.degrees(math.acos(c))


def write_ply(path, points, covariances):
    """ASCII PLY with each point's covariance (the properties `posegrasp estimate` reads)."""
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\n")
        f.write(f"element vertex {len(points)}\n")
        for p in ["x", "y", "z", "cov_xx", "cov_xy", "cov_xz", "cov_yy", "cov_yz", "cov_zz"]:
            f.write(f"property double {p}\n")
        f.write("end_header\n")
        for p, c in zip(points, covariances):
            f.write(
                f"{p[0]:.9g} {p[1]:.9g} {p[2]:.9g} {c[0, 0]:.9g} {c[0, 1]:.9g} {c[0, 2]:.9g} "
                f"{c[1, 1]:.9g} {c[1, 2]:.9g} {c[2, 2]:.9g}\n"
            )


def read_ply_points(path):
    pts = []
    with open(path) as f:
        header = True
        for line in f:
            if header:
                if line.startswith("end_header"):
                    header = False
                continue
            v = line.split()
            if len(v) >= 3:
                pts.append([float(v[0]), float(v[1]), float(v[2])])
    return np.array(pts)


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return quat_wxyz_to_matrix(q)


def dense_case(index, mesh_name, rng, out_dir, points=10_000, sigma=0.001):
    """A depth camera's cloud of a held-out mesh, rendered by Open3D's ray caster."""
    mesh = o3d.io.read_triangle_mesh(os.path.join(HELDOUT_MESHES, mesh_name + ".obj"))
    mesh.scale(DENSE_SCALE, center=np.zeros(3))
    verts = np.asarray(mesh.vertices)
    centre = (verts.min(0) + verts.max(0)) / 2.0
    rot = random_rotation(rng)
    pos = rng.uniform(-0.05, 0.05, size=3) - rot @ centre
    world = o3d.geometry.TriangleMesh(mesh)
    world.rotate(rot, center=np.zeros(3))
    world.translate(pos)
    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(o3d.t.geometry.TriangleMesh.from_legacy(world))
    target = rot @ centre + pos
    d = rng.normal(size=3)
    d /= np.linalg.norm(d)
    eye = target + d * rng.uniform(0.5, 0.8)
    width, height, fov = 1280, 960, 45.0
    rays = o3d.t.geometry.RaycastingScene.create_rays_pinhole(
        fov_deg=fov,
        center=target.tolist(),
        eye=eye.tolist(),
        up=[0.0, 0.0, 1.0] if abs(d[2]) < 0.95 else [1.0, 0.0, 0.0],
        width_px=width,
        height_px=height,
    )
    hit = scene.cast_rays(rays)
    t = hit["t_hit"].numpy().reshape(-1)
    r = rays.numpy().reshape(-1, 6)
    ok = np.isfinite(t)
    surf = r[ok, :3] + r[ok, 3:] * t[ok, None]
    if len(surf) < points:
        return None
    pick = rng.choice(len(surf), size=points, replace=False)
    surf = surf[pick]
    ray = surf - eye
    ray /= np.linalg.norm(ray, axis=1, keepdims=True)
    noisy = surf + ray * rng.normal(scale=sigma, size=(points, 1))
    # The noise along the ray, a small floor across it (a depth camera's pixel footprint).
    lateral = sigma / 10.0
    covs = [np.eye(3) * lateral**2 + np.outer(u, u) * (sigma**2 - lateral**2) for u in ray]
    stem = os.path.join(out_dir, f"dense_{index:02d}")
    write_ply(stem + ".ply", noisy, covs)
    o3d.io.write_triangle_mesh(stem + ".obj", mesh, write_vertex_normals=False)
    quat = rotation_matrix_to_wxyz(rot)
    truth = {
        "object": f"pybullet random_urdfs {mesh_name} (scale {DENSE_SCALE})",
        "kind": "dense_depth",
        "position": pos.tolist(),
        "quaternion_wxyz": quat,
        "viewpoint": eye.tolist(),
        "noise_sigma_m": sigma,
        "outlier_rate": 0.0,
        "symmetry_axis": None,
        "triangles": len(mesh.triangles),
    }
    with open(stem + ".json", "w") as f:
        json.dump(truth, f, indent=1)
    return stem


def rotation_matrix_to_wxyz(m):
    tr = np.trace(m)
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = math.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k]) * 2
        v = [0.0, 0.0, 0.0]
        v[i] = 0.25 * s
        v[j] = (m[j, i] + m[i, j]) / s
        v[k] = (m[k, i] + m[i, k]) / s
        q = [(m[k, j] - m[j, k]) / s] + v
    q = np.array(q)
    return (q / np.linalg.norm(q)).tolist()


def run_posegrasp(exe, stem, truth, threads, seed):
    cloud = stem + ".ply"
    if truth.get("viewpoint"):
        cloud += ";viewpoint=" + ",".join(f"{v:.9g}" for v in truth["viewpoint"])
    else:
        cloud += ";touch"
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "estimate.json")
        cmd = [exe, "estimate", "--model", stem + ".obj", "--cloud", cloud, "--out", out, "--seed", str(seed)]
        if threads:
            cmd += ["--threads", str(threads)]
        if truth.get("symmetry_axis"):
            cmd += ["--symmetry-axis", ",".join(str(v) for v in truth["symmetry_axis"])]
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if p.returncode != 0:
            return None, wall, p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "failed"
        with open(out) as f:
            rep = json.load(f)
    ml = rep["most_likely"]
    r = ml["rotation"]
    m = np.eye(4)
    m[:3, :3] = quat_wxyz_to_matrix([r["w"], r["x"], r["y"], r["z"]])
    m[:3, 3] = ml["position"]
    return (m, rep["verdict"]["decision"]), wall, ""


def run_open3d(stem, truth, seed, voxel_fraction):
    """Open3D's global registration tutorial pipeline: FPFH + RANSAC, then point-to-plane ICP,
    with the voxel size `voxel_fraction` of the object's diameter."""
    o3d.utility.random.seed(seed)
    t0 = time.perf_counter()
    mesh = o3d.io.read_triangle_mesh(stem + ".obj")
    scene_pts = read_ply_points(stem + ".ply")
    target = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(scene_pts))
    # The model as a cloud: as many points as the scene's, at least 2,000.
    source = mesh.sample_points_uniformly(number_of_points=max(2000, len(scene_pts)))
    verts = np.asarray(mesh.vertices)
    diameter = float(np.linalg.norm(verts.max(0) - verts.min(0)))
    voxel = diameter * voxel_fraction

    def prep(pcd):
        down = pcd.voxel_down_sample(voxel)
        down.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2 * voxel, max_nn=30))
        fpfh = o3d.pipelines.registration.compute_fpfh_feature(
            down, o3d.geometry.KDTreeSearchParamHybrid(radius=5 * voxel, max_nn=100)
        )
        return down, fpfh

    src_down, src_fpfh = prep(source)
    tgt_down, tgt_fpfh = prep(target)
    dist = 1.5 * voxel
    reg = o3d.pipelines.registration
    result = reg.registration_ransac_based_on_feature_matching(
        src_down,
        tgt_down,
        src_fpfh,
        tgt_fpfh,
        True,
        dist,
        reg.TransformationEstimationPointToPoint(False),
        3,
        [reg.CorrespondenceCheckerBasedOnEdgeLength(0.9), reg.CorrespondenceCheckerBasedOnDistance(dist)],
        reg.RANSACConvergenceCriteria(100000, 0.999),
    )
    source.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2 * voxel, max_nn=30))
    target.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2 * voxel, max_nn=30))
    icp = reg.registration_icp(
        source, target, 0.4 * voxel, result.transformation, reg.TransformationEstimationPointToPlane()
    )
    wall = time.perf_counter() - t0
    return icp.transformation, wall


def errors(m, truth):
    t = np.eye(4)
    t[:3, :3] = quat_wxyz_to_matrix(truth["quaternion_wxyz"])
    t[:3, 3] = truth["position"]
    pos = float(np.linalg.norm(m[:3, 3] - t[:3, 3]))
    ang = rotation_angle_deg(m[:3, :3], t[:3, :3], truth.get("symmetry_axis"))
    return pos, ang


def count_points(stem):
    with open(stem + ".ply") as f:
        for line in f:
            if line.startswith("element vertex"):
                return int(line.split()[2])
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--posegrasp", default=os.path.join(ROOT, "target", "release", "posegrasp"))
    ap.add_argument("--out", required=True, help="folder for the cases and cases.csv")
    ap.add_argument("--sparse-cases", type=int, default=60, help="held-out cases to export (those with 30–200 points run)")
    ap.add_argument("--dense-cases", type=int, default=8, help="dense depth clouds to render (at most %d)" % len(DENSE_MESHES))
    ap.add_argument("--threads", type=int, default=0, help="posegrasp's worker threads (0: all cores)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--voxel-fractions",
        default="0.05,0.025",
        help="Open3D's voxel size as fractions of the object's diameter, comma-separated: one peer run per value",
    )
    a = ap.parse_args()
    if not os.access(a.posegrasp, os.X_OK):
        sys.exit(f"--posegrasp {a.posegrasp}: not an executable (cargo build --release first)")
    if not (0 <= a.dense_cases <= len(DENSE_MESHES)):
        sys.exit(f"--dense-cases {a.dense_cases}: an integer in [0, {len(DENSE_MESHES)}]")
    if a.sparse_cases < 0:
        sys.exit(f"--sparse-cases {a.sparse_cases}: a non-negative integer")
    try:
        fractions = [float(v) for v in a.voxel_fractions.split(",")]
    except ValueError:
        sys.exit(f"--voxel-fractions {a.voxel_fractions}: comma-separated numbers in (0, 0.5]")
    if not all(0 < f <= 0.5 for f in fractions):
        sys.exit(f"--voxel-fractions {a.voxel_fractions}: each must lie in (0, 0.5]")
    methods = ["posegrasp"] + [f"open3d_{f:g}" for f in fractions]
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    try:
        os.makedirs(a.out, exist_ok=True)
        probe = os.path.join(a.out, ".compare_open3d-write-test")
        open(probe, "w").close()
        os.remove(probe)
    except OSError as e:
        sys.exit(f"--out {a.out}: cannot write into it ({e.strerror})")
    stems = []
    if a.sparse_cases > 0:
        hd = os.path.join(a.out, "heldout")
        subprocess.run(
            [a.posegrasp, "heldout", "--export", "--point-noise", "--cases", str(a.sparse_cases), "--out", hd],
            check=True,
            capture_output=True,
        )
        cdir = os.path.join(hd, "cases")
        for name in sorted(os.listdir(cdir)):
            if name.endswith(".json"):
                stem = os.path.join(cdir, name[:-5])
                if 30 <= count_points(stem) <= 200:
                    stems.append(("sparse", stem))
    ddir = os.path.join(a.out, "dense")
    os.makedirs(ddir, exist_ok=True)
    rng = np.random.default_rng(20261225 + a.seed)
    for i, name in enumerate(DENSE_MESHES[: a.dense_cases]):
        stem = dense_case(i, name, rng, ddir)
        if stem:
            stems.append(("dense", stem))
    rows = []
    for family, stem in stems:
        with open(stem + ".json") as f:
            truth = json.load(f)
        n = count_points(stem)
        res, wall, err = run_posegrasp(a.posegrasp, stem, truth, a.threads, a.seed)
        row = {"case": os.path.basename(stem), "family": family, "kind": truth["kind"], "points": n}
        if res is None:
            rows.append({**row, "method": "posegrasp", "error_mm": "", "error_deg": "", "wall_s": wall, "note": err})
        else:
            e, d = errors(res[0], truth)
            rows.append({**row, "method": "posegrasp", "error_mm": e * 1e3, "error_deg": d, "wall_s": wall, "note": res[1]})
        line = f"{row['case']:>9} {family:6} {truth['kind']:11} {n:6}"
        for method, fraction in zip(methods[1:], fractions):
            m, wall = run_open3d(stem, truth, a.seed, fraction)
            e, d = errors(m, truth)
            rows.append({**row, "method": method, "error_mm": e * 1e3, "error_deg": d, "wall_s": wall, "note": ""})
        for r in rows[-len(methods) :]:
            if r["error_mm"] == "":
                line += f" | {r['method']} failed ({r['note']})"
            else:
                line += f" | {r['method']} {r['error_mm']:7.2f} mm {r['error_deg']:6.2f}° {r['wall_s']:6.2f} s"
        print(line, flush=True)
    with open(os.path.join(a.out, "cases.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["case", "family", "kind", "points", "method", "error_mm", "error_deg", "wall_s", "note"])
        w.writeheader()
        w.writerows(rows)
    print()
    print(f"{'family':8} {'method':12} {'cases':>5} {'within 1 cm & 10°':>18} {'within 5 mm & 5°':>17} {'median mm':>10} {'median °':>9} {'median s':>9} {'total s':>8}")
    for family in ["sparse", "dense"]:
        for method in methods:
            rs = [r for r in rows if r["family"] == family and r["method"] == method]
            if not rs:
                continue
            good = [r for r in rs if r["error_mm"] != ""]
            ok10 = sum(1 for r in good if r["error_mm"] <= 10 and r["error_deg"] <= 10)
            ok5 = sum(1 for r in good if r["error_mm"] <= 5 and r["error_deg"] <= 5)
            med = lambda k: float(np.median([r[k] for r in good])) if good else float("nan")
            print(
                f"{family:8} {method:12} {len(rs):5} {ok10:>12}/{len(rs):<5} {ok5:>11}/{len(rs):<5} {med('error_mm'):10.2f} "
                f"{med('error_deg'):9.2f} {med('wall_s'):9.2f} {sum(r['wall_s'] for r in rs):8.1f}"
            )
    for family in ["sparse", "dense"]:
        rs = [r for r in rows if r["family"] == family and r["method"] == "posegrasp" and r["error_mm"] != ""]
        said = [r for r in rs if r["note"] == "grasp"]
        wrong = [r for r in said if r["error_mm"] > 10 or r["error_deg"] > 10]
        if rs:
            print(f"{family}: posegrasp's verdict `grasp` in {len(said)} of {len(rs)}, of which {len(wrong)} more than 1 cm or 10° off")
    print(f"\nwrote {os.path.join(a.out, 'cases.csv')}")


if __name__ == "__main__":
    main()
