#!/usr/bin/env python3
"""Cross-check posegrasp's grasp success test (`posegrasp grasp --palm … --object …`) against a
rigid-body simulation in pybullet, on the Panda-and-box scene (scenes/panda_box.toml).

For a grid of box poses (offset along the hand's closing direction, turned about the vertical) with
the palm top-down over the box's nominal centre, fingers closing across the box's 4 cm side, it
1. asks posegrasp for its verdict (subprocess, `--out` JSON), with the scene's push bound and again
   with `--set grasp.hand.max_push_m=<--wide-push>` (default 0.03 m), and
2. simulates the grasp in pybullet (DIRECT mode): the whole Panda arm, fixed at the origin and
   driven by joint position control along an IK trajectory (pre-grasp 10 cm above, descend, close
   the coupled fingers with a bounded force, lift 10 cm, hold), a static table (top at z = 0) and
   the box as a dynamic body; a lift succeeds when the box rose by at least --min-rise (8 cm) and
   is still held between both fingers.
It prints a table and writes it as CSV (--out).

    pip install pybullet==3.2.7 numpy
    cargo build --release
    python3 tools/physics_check.py --out /tmp/physics_check.csv
    python3 tools/physics_check.py --offsets-mm 0 --yaws-deg 0 -v     # the centred case only

Run it from anywhere; posegrasp is run from the repository root (the scene's paths are relative).
pybullet ships franka_panda/panda.urdf in pybullet_data, the same file as
tests/data/published/franka_panda/panda.urdf. The Rust crate does not need this script.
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
import tomllib
from dataclasses import asdict, dataclass

import numpy as np
import pybullet as pb
import pybullet_data

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The palm (link `panda_hand`) top-down with its closing axis (hand y) along world +x:
# roll 180° turns the approach axis (hand z) down, yaw 90° turns hand y onto world x.
PALM_RPY_DEG = (180.0, 0.0, 90.0)
# The Panda's "ready" pose (as in the scene), the seed of the IK.
READY = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
FINGER_OPEN = 0.04


@dataclass
class Scene:
    """What the check needs from the scene file."""
    size: np.ndarray        # box size (m)
    position: np.ndarray    # box centre, resting on the table (m)
    table_xy: np.ndarray
    table_size: np.ndarray
    friction: float         # posegrasp's Coulomb μ (grasp.hand.force_closure.friction)


@dataclass
class SimParams:
    mass: float             # box mass (kg)
    mu: float               # finger–box friction
    table_mu: float         # table–box friction
    finger_force: float     # per finger motor force (N)
    finger_speed: float     # finger closing speed (m/s)
    dt: float               # time step (s)
    solver_iterations: int
    min_rise: float         # the box must rise this much (m)
    lift: float             # lift height (m)


@dataclass
class SimResult:
    success: bool
    reason: str
    rise_mm: float          # the box's rise from its resting pose after the lift and hold
    slide_mm: float         # its horizontal displacement from rest until the fingers stopped on it
    slide_touch_mm: float   # … until both fingers first pressed on it (less when it tipped while pushed)
    turn_deg: float         # its turn about the vertical from rest until the fingers stopped
    descent_mm: float       # its horizontal displacement during the descent (a finger hit it)
    tilt_deg: float         # its tilt from upright once the fingers stopped
    fingers_mm: str         # finger joint positions once they stopped (mm)
    palm_err_mm: float      # palm position error at the grasp pose (the arm was blocked)


def load_scene(path):
    with open(path, "rb") as f:
        t = tomllib.load(f)
    fc = t.get("grasp", {}).get("hand", {}).get("force_closure", {})
    return Scene(
        size=np.array(t["object"]["size"], float),
        position=np.array(t["object"]["position"], float),
        table_xy=np.array(t["table"]["centre_xy"], float),
        table_size=np.array(t["table"]["size"], float),
        # posegrasp's default (crates/core/src/grasp/force_closure.rs: ForceClosureParams::default).
        friction=float(fc.get("friction", 0.5)),
    )


def case_pose(scene, offset, yaw_deg):
    """The box pose of one case: shifted along the closing direction (world x), turned about z."""
    pos = scene.position + np.array([offset, 0.0, 0.0])
    return pos, (0.0, 0.0, yaw_deg)


def palm_position(scene, depth):
    """The palm over the box's nominal centre, the grasp target `depth` below the box's top."""
    top = scene.position[2] + scene.size[2] / 2
    return np.array([scene.position[0], scene.position[1], top - depth + 0.105])


# --- posegrasp ------------------------------------------------------------------------------------

def fmt_pose(pos, rpy):
    return ",".join(f"{v:.6g}" for v in (*pos, *rpy))


def posegrasp_verdict(binary, scene_path, palm, box_pos, box_rpy, extra_sets=()):
    """Run `posegrasp grasp` on one case and return its record (the first closing of --out)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "g.json")
        cmd = [binary, "grasp", scene_path, "--threads", "1",
               "--palm", fmt_pose(palm, PALM_RPY_DEG), "--object", fmt_pose(box_pos, box_rpy), "--out", out]
        for s in extra_sets:
            cmd += ["--set", s]
        proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stderr}")
        with open(out) as f:
            rec = json.load(f)[0]
    return rec


def short_reason(rec):
    r = rec.get("reason")
    if not r:
        return ""
    if "pushed the object" in r:
        return "push"
    if "not force-closed" in r:
        return "no force closure"
    if "interpenetrates" in r:
        return "open hand hits box"
    return r[:40]


# --- pybullet -------------------------------------------------------------------------------------

class Panda:
    """Joint and link indices of pybullet's panda.urdf, by name."""

    def __init__(self, client, body):
        self.client, self.body = client, body
        self.joint, self.link = {}, {}
        for j in range(pb.getNumJoints(body, physicsClientId=client)):
            info = pb.getJointInfo(body, j, physicsClientId=client)
            self.joint[info[1].decode()] = j
            self.link[info[12].decode()] = j
        self.arm = [self.joint[f"panda_joint{i}"] for i in range(1, 8)]
        self.fingers = [self.joint["panda_finger_joint1"], self.joint["panda_finger_joint2"]]
        self.hand = self.link["panda_hand"]
        self.movable = [j for j in range(pb.getNumJoints(body, physicsClientId=client))
                        if pb.getJointInfo(body, j, physicsClientId=client)[2] != pb.JOINT_FIXED]
        lim = [pb.getJointInfo(body, j, physicsClientId=client)[8:10] for j in self.movable]
        self.lower = [a for a, _ in lim]
        self.upper = [b for _, b in lim]
        self.max_force = [pb.getJointInfo(body, j, physicsClientId=client)[10] for j in self.arm]

    def hand_pose(self):
        s = pb.getLinkState(self.body, self.hand, computeForwardKinematics=True, physicsClientId=self.client)
        return np.array(s[4]), np.array(s[5])

    def finger_q(self):
        return [pb.getJointState(self.body, j, physicsClientId=self.client)[0] for j in self.fingers]


class IkSolver:
    """Accurate IK for the palm: pybullet's damped least squares, iterated from the last solution on
    a kinematic copy of the arm in its own physics client (so the simulated arm is never teleported)."""

    def __init__(self):
        self.client = pb.connect(pb.DIRECT)
        body = pb.loadURDF(os.path.join(pybullet_data.getDataPath(), "franka_panda/panda.urdf"),
                           useFixedBase=True, physicsClientId=self.client)
        self.robot = Panda(self.client, body)
        self.seed(READY)

    def seed(self, q_arm):
        for j, q in zip(self.robot.arm, q_arm):
            pb.resetJointState(self.robot.body, j, q, physicsClientId=self.client)

    def solve(self, pos, orn, tol=1e-5, rounds=20):
        r = self.robot
        for _ in range(rounds):
            # No null-space terms: they bias the solution off the target. The seed (the ready pose,
            # then the previous waypoint) keeps the arm in its elbow-up branch.
            q = pb.calculateInverseKinematics(r.body, r.hand, pos, orn, maxNumIterations=200,
                                              residualThreshold=1e-6, physicsClientId=self.client)
            self.seed(q[:7])
            p, o = r.hand_pose()
            err = np.linalg.norm(p - pos)
            ang = 2 * math.acos(min(1.0, abs(float(np.dot(o, orn)))))
            if err < tol and ang < 1e-3:
                break
        return list(q[:7]), err, ang

    def path(self, start, end, orn, n):
        """Joint waypoints along the straight palm path from start to end."""
        out = []
        for s in np.linspace(0.0, 1.0, n):
            q, err, ang = self.solve(start + s * (end - start), orn)
            if err > 1e-3 or ang > 1e-2:
                raise RuntimeError(f"IK did not converge: {err * 1e3:.2f} mm, {math.degrees(ang):.2f}°")
            if any(not lo - 1e-6 <= v <= hi + 1e-6 for v, lo, hi in zip(q, self.robot.lower, self.robot.upper)):
                raise RuntimeError(f"IK left the joint limits: {np.round(q, 3)}")
            out.append(q)
        return out

    def close(self):
        pb.disconnect(self.client)


class GraspSim:
    """One pybullet world: the arm, the table, the box."""

    def __init__(self, scene, params, box_pos, box_rpy):
        self.p = params
        c = self.client = pb.connect(pb.DIRECT)
        pb.setGravity(0, 0, -9.81, physicsClientId=c)
        pb.setPhysicsEngineParameter(fixedTimeStep=params.dt, numSolverIterations=params.solver_iterations,
                                     physicsClientId=c)
        body = pb.loadURDF(os.path.join(pybullet_data.getDataPath(), "franka_panda/panda.urdf"),
                           useFixedBase=True, flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c)
        self.robot = Panda(c, body)
        # Friction is combined as the product of the two bodies' coefficients: fingers 1 × box μ
        # gives finger–box μ; table (table_mu / μ) × box μ gives table–box table_mu. Coulomb only:
        # no rolling or spinning friction (the URDF gives the fingers spinning friction 0.1).
        for j in self.robot.fingers:
            pb.changeDynamics(body, j, lateralFriction=1.0, spinningFriction=0.0, rollingFriction=0.0,
                              physicsClientId=c)
        half = scene.table_size / 2
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half.tolist(), physicsClientId=c)
        self.table = pb.createMultiBody(0.0, shape, basePosition=[*scene.table_xy, -half[2]], physicsClientId=c)
        pb.changeDynamics(self.table, -1, lateralFriction=params.table_mu / params.mu, physicsClientId=c)
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=(scene.size / 2).tolist(), physicsClientId=c)
        self.box = pb.createMultiBody(params.mass, shape, basePosition=box_pos.tolist(),
                                      baseOrientation=pb.getQuaternionFromEuler(np.radians(box_rpy)),
                                      physicsClientId=c)
        pb.changeDynamics(self.box, -1, lateralFriction=params.mu, spinningFriction=0.0, rollingFriction=0.0,
                          activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=c)
        pb.changeDynamics(body, -1, activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=c)
        # The fingers move together, like the Panda's one-motor hand (<mimic> is not read by pybullet).
        f1, f2 = self.robot.fingers
        gear = pb.createConstraint(body, f1, body, f2, jointType=pb.JOINT_GEAR, jointAxis=[1, 0, 0],
                                   parentFramePosition=[0, 0, 0], childFramePosition=[0, 0, 0], physicsClientId=c)
        pb.changeConstraint(gear, gearRatio=-1, erp=0.1, maxForce=200, physicsClientId=c)
        self.finger_target = FINGER_OPEN

    def set_arm(self, q):
        """Teleport the arm (only before the box can be touched) and hold it there."""
        for j, v in zip(self.robot.arm, q):
            pb.resetJointState(self.robot.body, j, v, physicsClientId=self.client)
        for j in self.robot.fingers:
            pb.resetJointState(self.robot.body, j, FINGER_OPEN, physicsClientId=self.client)
        self.command(q)

    def command(self, q):
        r = self.robot
        pb.setJointMotorControlArray(r.body, r.arm, pb.POSITION_CONTROL, targetPositions=q,
                                     forces=r.max_force, physicsClientId=self.client)
        # setJointMotorControlArray takes no maxVelocity: the fingers one by one.
        for j in r.fingers:
            pb.setJointMotorControl2(r.body, j, pb.POSITION_CONTROL, targetPosition=self.finger_target,
                                     force=self.p.finger_force, maxVelocity=self.p.finger_speed,
                                     physicsClientId=self.client)

    def step(self, seconds, q=None, watch=None):
        for _ in range(max(1, round(seconds / self.p.dt))):
            if q is not None:
                self.command(q)
            pb.stepSimulation(physicsClientId=self.client)
            if watch:
                watch()

    def follow(self, waypoints, seconds, watch=None):
        """Track the joint waypoints, linearly interpolated in time, over `seconds`."""
        n = max(1, round(seconds / self.p.dt))
        w = np.array(waypoints)
        for i in range(n):
            s = (i + 1) / n * (len(w) - 1)
            k = min(int(s), len(w) - 2)
            q = w[k] + (s - k) * (w[k + 1] - w[k])
            self.command(q.tolist())
            pb.stepSimulation(physicsClientId=self.client)
            if watch:
                watch()

    def box_pose(self):
        pos, orn = pb.getBasePositionAndOrientation(self.box, physicsClientId=self.client)
        return np.array(pos), np.array(orn)

    def finger_contacts(self, min_force=0.01):
        """Which fingers press on the box (pybullet also lists points a little apart: keep those
        carrying a normal force)."""
        return [any(c[9] > min_force for c in pb.getContactPoints(self.robot.body, self.box, linkIndexA=j,
                                                                   physicsClientId=self.client))
                for j in self.robot.fingers]

    def close_fingers(self, q_hold, timeout=3.0, settle=0.3):
        """Close until the fingers stop (speed below 1 mm/s for `settle` seconds). Returns the box
        pose at the first instant both fingers touch it (None if they never do)."""
        self.finger_target = 0.0
        still, t, clamp = 0.0, 0.0, None
        while t < timeout:
            self.step(0.01, q_hold)
            t += 0.01
            if clamp is None and all(self.finger_contacts()):
                clamp = self.box_pose()
            v = max(abs(pb.getJointState(self.robot.body, j, physicsClientId=self.client)[1])
                    for j in self.robot.fingers)
            still = still + 0.01 if v < 1e-3 and t > 0.1 else 0.0
            if still >= settle:
                break
        return clamp

    def close(self):
        pb.disconnect(self.client)


def yaw_of(orn):
    return math.degrees(pb.getEulerFromQuaternion(list(orn))[2])


def tilt_of(orn):
    """Angle between the box's z axis and the vertical (degrees)."""
    z = np.array(pb.getMatrixFromQuaternion(list(orn))).reshape(3, 3)[:, 2]
    return math.degrees(math.acos(min(1.0, abs(z[2]))))


def simulate(scene, params, ik, palm, box_pos, box_rpy, verbose=False):
    """Pre-grasp 10 cm above, descend (2 s), close, lift `params.lift` (3 s), hold (1 s); judge."""
    orn = np.array(pb.getQuaternionFromEuler(np.radians(PALM_RPY_DEG)))
    above = palm + np.array([0.0, 0.0, 0.10])
    lifted = palm + np.array([0.0, 0.0, params.lift])
    ik.seed(READY)
    descend = ik.path(above, palm, orn, 21)
    lift = ik.path(palm, lifted, orn, 21)
    sim = GraspSim(scene, params, box_pos, box_rpy)
    try:
        sim.set_arm(descend[0])
        sim.step(0.5, descend[0])                      # the box settles on the table
        start, start_orn = sim.box_pose()
        touched = []

        def watch():
            if not touched and any(sim.finger_contacts()):
                touched.append(True)

        sim.follow(descend, 2.0, watch)
        sim.step(0.5, descend[-1], watch)
        palm_err = np.linalg.norm(sim.robot.hand_pose()[0] - palm)
        before, before_orn = sim.box_pose()
        clamp = sim.close_fingers(descend[-1])
        settled, settled_orn = sim.box_pose()
        clamp_pos, clamp_orn = clamp if clamp is not None else (settled, settled_orn)
        fingers = sim.robot.finger_q()
        sim.follow(lift, 3.0)
        sim.step(1.0, lift[-1])
        end, end_orn = sim.box_pose()
        rise = end[2] - start[2]
        held = all(sim.finger_contacts())
        if rise >= params.min_rise and held:
            ok, reason = True, ""
        elif rise < params.min_rise:
            ok, reason = False, "not lifted" if rise < 0.01 else f"rose only {rise * 1e3:.0f} mm"
        else:
            ok, reason = False, "not between both fingers"
        notes = []
        if touched:
            notes.append("finger hit box on descent")
        if palm_err > 0.002:
            notes.append(f"arm stopped {palm_err * 1e3:.0f} mm short")
        if clamp is None:
            notes.append("never clamped")
        if verbose:
            print(f"    box start {np.round(start, 4)}, before close {np.round(before, 4)}, clamped "
                  f"{np.round(clamp_pos, 4)}, settled {np.round(settled, 4)} (tilt {tilt_of(settled_orn):.1f}°), "
                  f"end {np.round(end, 4)} (tilt {tilt_of(end_orn):.1f}°); fingers {np.round(fingers, 4)}, "
                  f"end {np.round(sim.robot.finger_q(), 4)}; palm err {palm_err * 1e3:.2f} mm", file=sys.stderr)
        return SimResult(
            success=ok, reason="; ".join([reason] * bool(reason) + notes), rise_mm=rise * 1e3,
            slide_mm=np.linalg.norm((settled - start)[:2]) * 1e3,
            slide_touch_mm=np.linalg.norm((clamp_pos - start)[:2]) * 1e3,
            turn_deg=(yaw_of(settled_orn) - yaw_of(start_orn) + 180) % 360 - 180,
            descent_mm=np.linalg.norm((before - start)[:2]) * 1e3,
            tilt_deg=tilt_of(settled_orn), fingers_mm="/".join(f"{q * 1e3:.1f}" for q in fingers),
            palm_err_mm=palm_err * 1e3)
    finally:
        sim.close()


# --- the grid -------------------------------------------------------------------------------------

COLUMNS = ["offset_mm", "yaw_deg", "pg_success", "pg_reason", "pg_push_mm", "pg_force_closed",
           "pgwide_success", "pgwide_reason", "pgwide_push_mm", "sim_success", "sim_rise_mm", "sim_slide_mm",
           "sim_slide_touch_mm", "sim_turn_deg", "sim_descent_mm", "sim_tilt_deg", "sim_fingers_mm", "sim_palm_err_mm", "sim_reason",
           "agree", "agree_wide"]


def run_case(args, scene, params, ik, offset_mm, yaw):
    box_pos, box_rpy = case_pose(scene, offset_mm * 1e-3, yaw)
    palm = palm_position(scene, args.depth)
    pg = posegrasp_verdict(args.posegrasp, args.scene, palm, box_pos, box_rpy)
    wide = posegrasp_verdict(args.posegrasp, args.scene, palm, box_pos, box_rpy,
                             [f"grasp.hand.max_push_m={args.wide_push}"])
    sim = simulate(scene, params, ik, palm, box_pos, box_rpy, args.verbose)
    fc = pg.get("force_closure") or {}
    return {
        "offset_mm": offset_mm, "yaw_deg": yaw,
        "pg_success": pg["success"], "pg_reason": short_reason(pg), "pg_push_mm": round(pg["push_m"] * 1e3, 1),
        "pg_force_closed": fc.get("closed", ""),
        "pgwide_success": wide["success"], "pgwide_reason": short_reason(wide),
        "pgwide_push_mm": round(wide["push_m"] * 1e3, 1),
        "sim_success": sim.success, "sim_rise_mm": round(sim.rise_mm, 1), "sim_slide_mm": round(sim.slide_mm, 1),
        "sim_slide_touch_mm": round(sim.slide_touch_mm, 1),
        "sim_turn_deg": round(sim.turn_deg, 1), "sim_descent_mm": round(sim.descent_mm, 1),
        "sim_tilt_deg": round(sim.tilt_deg, 1), "sim_fingers_mm": sim.fingers_mm,
        "sim_palm_err_mm": round(sim.palm_err_mm, 1), "sim_reason": sim.reason,
        "agree": pg["success"] == sim.success, "agree_wide": wide["success"] == sim.success,
    }


def print_table(rows, wide_push):
    yn = {True: "ok", False: "FAIL"}
    head = (f"{'off':>3} {'yaw':>3} | {'posegrasp':<23} {'push':>5} | {f'max_push {wide_push * 1e3:g} mm':<23} "
            f"{'push':>5} | {'sim':<4} {'rise':>6} {'slide':>5} {'turn':>6} {'desc':>5} {'tilt':>5} "
            f"{'fingers':>9} {'palm':>5} | {'agree':<5} {'wide':<4} | sim notes")
    print(head)
    print("-" * len(head))
    for r in rows:
        pg = f"{yn[r['pg_success']]} {r['pg_reason']}"
        wide = f"{yn[r['pgwide_success']]} {r['pgwide_reason']}"
        print(f"{r['offset_mm']:>3} {r['yaw_deg']:>3} | {pg:<23} {r['pg_push_mm']:>5} | {wide:<23} "
              f"{r['pgwide_push_mm']:>5} | {yn[r['sim_success']]:<4} {r['sim_rise_mm']:>6} {r['sim_slide_mm']:>5} "
              f"{r['sim_turn_deg']:>6} {r['sim_descent_mm']:>5} {r['sim_tilt_deg']:>5} {r['sim_fingers_mm']:>9} "
              f"{r['sim_palm_err_mm']:>5} | {'yes' if r['agree'] else 'NO':<5} "
              f"{'yes' if r['agree_wide'] else 'NO':<4} | {r['sim_reason']}")
    print("columns: offset (mm) and yaw (deg) of the box; posegrasp's verdict and push (mm) with the scene's "
          "push bound and with the wide one; pybullet: verdict, box rise (mm), slide = horizontal travel from "
          "rest until the fingers stopped (mm; the CSV also has it until both first touched), turn about the vertical from rest until the fingers stopped (deg), desc = travel "
          "during the descent (mm), tilt from upright when clamped (deg), finger joints when stopped (mm), "
          "palm = palm position error at the grasp pose (mm; > 0: the arm was blocked)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--posegrasp", default=os.path.join(REPO, "target/release/posegrasp"),
                    help="the posegrasp binary")
    ap.add_argument("--scene", default="scenes/panda_box.toml", help="scene, relative to the repository root")
    ap.add_argument("--offsets-mm", type=float, nargs="+", default=[0, 5, 10, 15, 20, 25, 30])
    ap.add_argument("--yaws-deg", type=float, nargs="+", default=[0, 10, 20, 30])
    ap.add_argument("--depth", type=float, default=0.03,
                    help="grasp target (between the finger pads) this far below the box's top (m)")
    ap.add_argument("--wide-push", type=float, default=0.03, help="the second posegrasp run's max_push_m")
    ap.add_argument("--mass", type=float, default=0.2, help="box mass (kg)")
    ap.add_argument("--mu", type=float, default=None, help="finger–box friction (default: the scene's μ)")
    ap.add_argument("--table-mu", type=float, default=0.5, help="table–box friction")
    ap.add_argument("--finger-force", type=float, default=40.0, help="per finger motor force (N)")
    ap.add_argument("--finger-speed", type=float, default=0.05, help="finger closing speed (m/s)")
    ap.add_argument("--dt", type=float, default=1 / 1000, help="time step (s)")
    ap.add_argument("--solver-iterations", type=int, default=150)
    ap.add_argument("--min-rise", type=float, default=0.08, help="a lift succeeds above this rise (m)")
    ap.add_argument("--lift", type=float, default=0.10, help="lift height (m)")
    ap.add_argument("--out", default="/tmp/physics_check.csv", help="CSV of the table")
    ap.add_argument("-v", "--verbose", action="store_true", help="print each simulation's states")
    args = ap.parse_args()

    scene = load_scene(os.path.join(REPO, args.scene))
    params = SimParams(mass=args.mass, mu=args.mu if args.mu is not None else scene.friction,
                       table_mu=args.table_mu, finger_force=args.finger_force, finger_speed=args.finger_speed,
                       dt=args.dt, solver_iterations=args.solver_iterations, min_rise=args.min_rise, lift=args.lift)
    print(f"pybullet {pb.getAPIVersion()} (API), numpy {np.__version__}; {asdict(params)}; palm "
          f"{np.round(palm_position(scene, args.depth), 4).tolist()} rpy {PALM_RPY_DEG}", file=sys.stderr)
    ik = IkSolver()
    rows, t0 = [], time.time()
    try:
        for off in args.offsets_mm:
            for yaw in args.yaws_deg:
                off_i = int(off) if float(off).is_integer() else off
                yaw_i = int(yaw) if float(yaw).is_integer() else yaw
                if args.verbose:
                    print(f"case offset {off_i} mm, yaw {yaw_i}°", file=sys.stderr)
                rows.append(run_case(args, scene, params, ik, off_i, yaw_i))
    finally:
        ik.close()
    print_table(rows, args.wide_push)
    with open(args.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    print(f"{len(rows)} cases in {time.time() - t0:.0f} s; wrote {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
