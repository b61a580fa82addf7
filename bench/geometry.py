"""Geometry benchmark: collision-kernel checks/s and IK solves/s, next to pybullet in the same run.

    .venv/bin/python bench/geometry.py [--design fixtures/designs/CantiBoxLeft.json] [--n 20000] [--table]

Scene: every beam of the design assembled (20 beams for a CantiBox), the
tools stored on the rack, platform, rack posts and pickup table; the robot
carries a PG1500 gripper. Configurations: gantry over the structure, arm
joints uniform within limits (a hard mix: about a third collide).

pybullet reference: the same URDF and the same boxes, one
``resetJointState`` × 9 + ``performCollisionDetection`` + ``getContactPoints``
per waypoint (environment contacts only, as pybullet does not check this
URDF's self-collision by default). ``--table`` also prints the docs table of
assembly approaches and clamp motions for the three CantiBox fixtures.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robarch.design import load_design  # noqa: E402
from robarch.geometry import CollisionChecker, Workcell, attach_tool  # noqa: E402
from robarch.geometry.motions import assembly_approach, clamp_attach, clamp_detach  # noqa: E402
from robarch.geometry.render import _quat  # noqa: E402


def configs(model, rng, n):
    Q = rng.uniform(model.lower, model.upper, size=(n, model.dof))
    Q[:, 0] = rng.uniform(0, 6000, n)
    Q[:, 1] = rng.uniform(0, 5500, n)
    Q[:, 2] = rng.uniform(2500, 7000, n)
    return Q


def rate(fn, n, repeat=3):
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return n / best, best


def bench_collision(cell, n, rng):
    gid = cell.tools_of_type("PG1500")[0]
    scene = cell.scene(assembled=cell.order, on_robot=[gid])
    att = [attach_tool(gid, cell.tool_model(gid))]
    full = CollisionChecker(cell.model, scene, attached=att)
    env = CollisionChecker(cell.model, scene, attached=att, self_collision=False)
    Q = configs(cell.model, rng, n)
    r_full, _ = rate(lambda: full.colliding(Q), n)
    r_env, _ = rate(lambda: env.colliding(Q), n)
    share = float(full.colliding(Q).mean())
    bare = CollisionChecker(cell.model, scene, self_collision=False)  # what pybullet sees: robot links only
    return full, env, bare, Q, r_full, r_env, share


def bench_pybullet(cell, env_checker, Q, n_pb):
    import pybullet as pb

    cid = pb.connect(pb.DIRECT)
    try:
        robot = pb.loadURDF(cell.model.source, useFixedBase=True, physicsClientId=cid)
        jmap = {pb.getJointInfo(robot, i, physicsClientId=cid)[1].decode(): i for i in range(pb.getNumJoints(robot, physicsClientId=cid))}
        idx = [jmap[n] for n in cell.model.joint_names]
        for _, _, ext, T in env_checker.scene.world_boxes():
            cs = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=(np.asarray(ext) / 2000.0).tolist(), physicsClientId=cid)
            pb.createMultiBody(0, cs, -1, (T[:3, 3] / 1000.0).tolist(), _quat(T[:3, :3]), physicsClientId=cid)
        scale = np.where(cell.model.joint_prismatic, 1e-3, 1.0)
        Qm = Q[:n_pb] * scale
        hits = np.zeros(n_pb, dtype=bool)

        def run():
            for k, q in enumerate(Qm):
                for j, v in zip(idx, q):
                    pb.resetJointState(robot, j, float(v), physicsClientId=cid)
                pb.performCollisionDetection(physicsClientId=cid)
                hits[k] = any(c[8] < -0.001 for c in pb.getContactPoints(bodyA=robot, physicsClientId=cid))

        r, _ = rate(run, n_pb, repeat=2)
    finally:
        pb.disconnect(cid)
    return r, hits


def bench_ik(cell, rng, n):
    kin = cell.kin
    Q = rng.uniform(cell.model.lower, cell.model.upper, size=(n, cell.model.dof))
    T = kin.flange_pose(Q)
    B = kin.base_pose(Q[:, :3])
    r_batch, _ = rate(lambda: kin.ik_arm(T, B), n)
    m = min(n, 2000)
    r_single, _ = rate(lambda: [kin.ik(T[i], Q[i, :3]) for i in range(m)], m, repeat=1)
    q6, ok = kin.ik_arm(T, B)
    good = 0
    for i in range(n):
        c = q6[i, ok[i]]
        d = np.abs((c - Q[i, 3:] + np.pi) % (2 * np.pi) - np.pi)
        good += bool(c.size) and d.max(axis=1).min() < 1e-6
    return r_batch, r_single, good / n, float(ok.sum(axis=1).mean())


def pybullet_ik(cell, rng, n):
    """pybullet's numerical IK on the same URDF (one solution per call), for reference."""
    import pybullet as pb

    cid = pb.connect(pb.DIRECT)
    try:
        robot = pb.loadURDF(cell.model.source, useFixedBase=True, physicsClientId=cid)
        names = {pb.getJointInfo(robot, i, physicsClientId=cid)[12].decode(): i for i in range(pb.getNumJoints(robot, physicsClientId=cid))}
        ee = names[cell.model.flange]
        Q = rng.uniform(cell.model.lower, cell.model.upper, size=(n, cell.model.dof))
        T = cell.kin.flange_pose(Q)
        t = time.perf_counter()
        for i in range(n):
            pb.calculateInverseKinematics(robot, ee, (T[i, :3, 3] / 1000.0).tolist(), _quat(T[i, :3, :3]), physicsClientId=cid)
        return n / (time.perf_counter() - t)
    finally:
        pb.disconnect(cid)


def table(designs):
    rows = ["| box | element | kind | result | detail | time (ms) |", "| --- | --- | --- | --- | --- | ---: |"]
    totals = {}
    for path in designs:
        d = load_design(path)
        cell = Workcell.from_design(d)
        box = d.name
        ok = n = 0
        for b in cell.order:
            t = time.perf_counter()
            r = assembly_approach(cell, b, np.random.default_rng(0))
            ms = (time.perf_counter() - t) * 1000
            detail = f"grasp {r.details['grasp']}, {r.details['gripper']}, {len(r)} waypoints" if r.ok else f"{r.reason.value}: {r.message}"
            rows.append(f"| {box} | {b} ({d.beam(b).method}) | approach | {'found' if r.ok else 'FAILED'} | {detail} | {ms:.0f} |")
            ok += r.ok
            n += 1
        for j in d.clamped_joints():
            for verb, fn in (("attach", clamp_attach), ("detach", clamp_detach)):
                t = time.perf_counter()
                r = fn(cell, j.key, np.random.default_rng(0))
                ms = (time.perf_counter() - t) * 1000
                detail = f"{r.details['clamp']} side {r.details['side']:+d}, {len(r)} waypoints" if r.ok else f"{r.reason.value}: {r.message}"
                rows.append(f"| {box} | {j.earlier}-{j.later} ({j.clamp_type}) | clamp {verb} | {'found' if r.ok else 'FAILED'} | {detail} | {ms:.0f} |")
                ok += r.ok
                n += 1
        totals[box] = (ok, n)
    return "\n".join(rows), totals


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--design", default=str(ROOT / "fixtures/designs/CantiBoxLeft.json"))
    ap.add_argument("--n", type=int, default=20000)
    ap.add_argument("--n-pybullet", type=int, default=3000)
    ap.add_argument("--table", action="store_true")
    a = ap.parse_args()
    rng = np.random.default_rng(0)
    cell = Workcell.from_design(load_design(a.design))
    full, env, bare, Q, r_full, r_env, share = bench_collision(cell, a.n, rng)
    r_pb, pb_hits = bench_pybullet(cell, bare, Q, a.n_pybullet)
    r_bare, _ = rate(lambda: bare.colliding(Q), len(Q))
    ours_env = bare.colliding(Q[: a.n_pybullet])
    agree = float((pb_hits == ours_env).mean())
    print(f"scene: {len(cell.order)} beams assembled, {full.n_scene_boxes} scene boxes, {full.n_robot_boxes} robot boxes; {share:.0%} of the waypoints collide")
    print(f"collision, robarch fast path (env + self):   {r_full:10.0f} checks/s")
    print(f"collision, robarch fast path (env only):     {r_env:10.0f} checks/s")
    print(f"collision, robarch fast path (bare robot, env only): {r_bare:10.0f} checks/s")
    print(f"collision, pybullet performCollisionDetection (bare robot, env only): {r_pb:9.0f} checks/s")
    print(f"  ratio robarch(env+self) / pybullet: {r_full / r_pb:.2f}x; robarch(env) / pybullet: {r_env / r_pb:.2f}x")
    print(f"  ratio robarch(bare) / pybullet: {r_bare / r_pb:.2f}x")
    print(f"  agreement with pybullet on {a.n_pybullet} waypoints (bare robot, penetration > 1 mm): {agree:.2%}")
    r_batch, r_single, success, branches = bench_ik(cell, rng, 20000)
    r_pbik = pybullet_ik(cell, rng, 2000)
    print(f"IK, robarch closed form, batched:  {r_batch:10.0f} poses/s (all 8 branches each; {branches:.1f} valid on average)")
    print(f"IK, robarch closed form, per call: {r_single:10.0f} poses/s")
    print(f"IK, pybullet calculateInverseKinematics: {r_pbik:6.0f} poses/s (one numerical solution each)")
    print(f"IK round trip on random reachable poses: {success:.2%} recover the sampled configuration")
    if a.table:
        rows, totals = table([ROOT / f"fixtures/designs/CantiBox{b}.json" for b in ("Left", "Mid", "Right")])
        print()
        print(rows)
        print()
        for k, (ok, n) in totals.items():
            print(f"{k}: {ok}/{n} motions found")


if __name__ == "__main__":
    main()
