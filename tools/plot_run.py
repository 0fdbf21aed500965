#!/usr/bin/env python3
"""Plot a `posegrasp run` report: particle positions (colour = weight, red low → blue high, as in
the paper), the measured points, the true pose's outline and the principal axes of the positions,
seen from the front (y–z) and from the side (x–z).

    python3 tools/plot_run.py out/report.json docs/figure.png

Needs matplotlib and numpy (pip install matplotlib numpy); the Rust crate does not.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def quat_to_matrix(q):
    w, x, y, z = q["w"], q["x"], q["y"], q["z"]
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def outline(report):
    """Edges of the true object's bounding box (primitives) in the world frame."""
    obj = report["parameters"]["object"]
    if obj["shape"] == "box":
        h = np.array(obj["size"]) / 2
    elif obj["shape"] == "cylinder":
        h = np.array([obj["radius"], obj["radius"], obj["height"] / 2])
    elif obj["shape"] == "sphere":
        h = np.array([obj["radius"]] * 3)
    else:
        return []
    pose = report["true_pose"]
    r, t = quat_to_matrix(pose["rotation"]), np.array(pose["position"])
    corners = [np.array([sx, sy, sz]) * h for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    edges = [(i, j) for i in range(8) for j in range(i + 1, 8) if bin(i ^ j).count("1") == 1]
    return [(r @ corners[i] + t, r @ corners[j] + t) for i, j in edges]


def main(path, out):
    rep = json.load(open(path))
    est = rep["estimation"]
    pos = np.array([p["pose"]["position"] for p in est["particles"]])
    w = np.array([p["weight"] for p in est["particles"]])
    order = np.argsort(w)
    cloud = np.array(rep["sensor"]["points"])
    axes = np.array(est["principal_axes"]["position"]["axes"])
    std = np.array(est["principal_axes"]["position"]["std_m"])
    mean = np.array(est["mean"]["position"])
    fig, panels = plt.subplots(1, 2, figsize=(10, 5))
    for ax, (i, j, name) in zip(panels, [(1, 2, "front view (y, z)"), (0, 2, "side view (x, z)")]):
        for a, b in outline(rep):
            ax.plot([a[i], b[i]], [a[j], b[j]], color="red", lw=1)
        sc = ax.scatter(pos[order, i], pos[order, j], c=w[order] / w.max(), cmap="jet_r", s=4, vmin=0, vmax=1)
        ax.scatter(cloud[:, i], cloud[:, j], marker="x", color="black", s=25, label="measured points")
        for k, colour in enumerate(["tab:green", "tab:orange", "tab:purple"]):
            d = axes[k] * std[k] * 2
            ax.plot([mean[i] - d[i], mean[i] + d[i]], [mean[j] - d[j], mean[j] + d[j]], color=colour, lw=2,
                    label=f"PCA axis {k + 1}: σ = {std[k] * 1e3:.1f} mm")
        ax.set_aspect("equal")
        ax.set_title(name)
        ax.set_xlabel("yx"[i == 0] + " (m)")
        ax.set_ylabel("z (m)")
    panels[1].legend(loc="lower right", fontsize=7)
    fig.colorbar(sc, ax=panels, label="particle weight / max (red low, blue high)", shrink=0.8)
    v = est["verdict"]
    fig.suptitle(f"{rep['scene']}: {len(w)} particles, {len(cloud)} points, verdict: {v['decision']}")
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
