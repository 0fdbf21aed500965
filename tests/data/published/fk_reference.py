# Computes link world poses with yourdfpy (independent of posegrasp) for the published URDFs.
import json, sys, numpy as np, yourdfpy
from scipy.spatial.transform import Rotation as R

def ref(urdf, root, seed):
    rob = yourdfpy.URDF.load(urdf, load_meshes=False, build_scene_graph=True, build_collision_scene_graph=False, load_collision_meshes=False, filename_handler=lambda f: f)
    rng = np.random.default_rng(seed)
    act = [j for j in rob.actuated_joint_names]
    configs = [{j: 0.0 for j in act}]
    for _ in range(3):
        c = {}
        for jn in act:
            j = rob.joint_map[jn]
            lo, hi = (j.limit.lower, j.limit.upper) if j.limit is not None and j.type != 'continuous' else (-np.pi, np.pi)
            if lo is None or hi is None or lo >= hi: lo, hi = -np.pi, np.pi
            c[jn] = float(rng.uniform(lo, hi))
        configs.append(c)
    out = []
    for c in configs:
        rob.update_cfg(c)
        links = {}
        for l in rob.link_map:
            T = rob.get_transform(frame_to=l, frame_from=root)
            q = R.from_matrix(T[:3, :3]).as_quat()  # x y z w
            links[l] = [*map(float, T[:3, 3]), float(q[3]), float(q[0]), float(q[1]), float(q[2])]
        out.append({"joints": c, "links": links})
    return {"generator": f"yourdfpy {yourdfpy.__version__}", "root": root, "configurations": out}

urdf, root, seed, dst = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
json.dump(ref(urdf, root, seed), open(dst, "w"), indent=1)
