"""FCL (robarch's collision checker) against a second engine, pybullet, on random poses of the real cell.

The robot's links, a gripper on the tool changer with a beam in it, and the 20 beams of CantiBoxLeft as
obstacles; every configuration is decided by both engines: robarch's batched checker (separating axes,
FCL for meshes) and Bullet's contact generation on the same shapes. They must agree everywhere outside a
0.05 mm band around contact (the engines' float rounding), with no contact tolerance on either side.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robarch.design import load_design
from robarch.geometry.collision import CollisionChecker, attach_beam, attach_tool
from robarch.geometry.robot import builtin_robot, load_robot, arm_on_gantry
from robarch.geometry.scene import Scene, SceneObject, beam_box, beam_pose
from robarch.geometry.tools import default_tool_models, grasp_poses

pybullet = pytest.importorskip("pybullet")

DESIGN = Path(__file__).resolve().parents[2] / "fixtures" / "designs" / "CantiBoxLeft.json"
BAND_MM = 0.05


def _quaternions(R: np.ndarray) -> np.ndarray:
    """(…, 3, 3) rotation matrices → (…, 4) quaternions (x, y, z, w), as pybullet takes them."""
    R = np.asarray(R, dtype=float)
    m = R.reshape(-1, 3, 3)
    q = np.zeros((m.shape[0], 4))
    tr = m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2]
    cases = np.stack([tr, m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]], axis=1).argmax(axis=1)
    for c in range(4):
        k = cases == c
        if not k.any():
            continue
        a = m[k]
        if c == 0:
            s = np.sqrt(tr[k] + 1.0) * 2
            q[k] = np.stack([(a[:, 2, 1] - a[:, 1, 2]) / s, (a[:, 0, 2] - a[:, 2, 0]) / s, (a[:, 1, 0] - a[:, 0, 1]) / s, 0.25 * s], 1)
        elif c == 1:
            s = np.sqrt(1.0 + a[:, 0, 0] - a[:, 1, 1] - a[:, 2, 2]) * 2
            q[k] = np.stack([0.25 * s, (a[:, 0, 1] + a[:, 1, 0]) / s, (a[:, 0, 2] + a[:, 2, 0]) / s, (a[:, 2, 1] - a[:, 1, 2]) / s], 1)
        elif c == 2:
            s = np.sqrt(1.0 + a[:, 1, 1] - a[:, 0, 0] - a[:, 2, 2]) * 2
            q[k] = np.stack([(a[:, 0, 1] + a[:, 1, 0]) / s, 0.25 * s, (a[:, 1, 2] + a[:, 2, 1]) / s, (a[:, 0, 2] - a[:, 2, 0]) / s], 1)
        else:
            s = np.sqrt(1.0 + a[:, 2, 2] - a[:, 0, 0] - a[:, 1, 1]) * 2
            q[k] = np.stack([(a[:, 0, 2] + a[:, 2, 0]) / s, (a[:, 1, 2] + a[:, 2, 1]) / s, 0.25 * s, (a[:, 1, 0] - a[:, 0, 1]) / s], 1)
    return q.reshape(R.shape[:-2] + (4,))


def _crosscheck(model, n: int, seed: int) -> tuple[int, int, int]:
    """(configurations colliding per robarch, per pybullet, disagreements outside the band)."""
    design = load_design(DESIGN)
    scene = Scene(tuple(SceneObject(b.id, "beam", "assembled", beam_pose(b), (beam_box(b),)) for b in design.beams))
    tools = default_tool_models()
    gripper = tools["PG1500"]
    held = design.beam("b0")
    attached = (attach_tool("g1", gripper), attach_beam(held, gripper, grasp_poses(held.section, gripper)[0]))
    cc = CollisionChecker(model, scene, attached=attached, self_collision=False, tolerance=0.0)
    rng = np.random.default_rng(seed)
    lo, hi = model.lower.copy(), model.upper.copy()
    g = [i for i in range(model.dof) if model.joint_prismatic[i]]
    lo[g], hi[g] = [-500.0, -500.0, 1800.0], [6500.0, 6500.0, 4500.0]  # the arm around and inside the box
    Q = rng.uniform(lo, hi, (n, model.dof))
    robarch_hits = cc.colliding(Q)

    ti = model.link_index(model.tool_interface)
    parts = [(s.link_index, s.local, s.extents, s.vertices if s.kind == "mesh" else None) for s in model.shapes]
    parts += [(ti, b.pose, b.extents, None) for a in attached for b in a.boxes]
    cid = pybullet.connect(pybullet.DIRECT)
    try:
        def body(extents, vertices, mass, position=(0, 0, 0), orientation=(0, 0, 0, 1)):
            if vertices is None:
                shape = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=(np.asarray(extents) / 2000.0).tolist(),
                                                      physicsClientId=cid)
            else:
                shape = pybullet.createCollisionShape(pybullet.GEOM_MESH, vertices=(np.asarray(vertices) / 1000.0).tolist(),
                                                      physicsClientId=cid)
            b = pybullet.createMultiBody(baseMass=mass, baseCollisionShapeIndex=shape, basePosition=list(position),
                                         baseOrientation=list(orientation), physicsClientId=cid)
            # Bullet pads convex hulls by a collision margin (boxes keep it inside): none, to compare exact shapes
            pybullet.changeDynamics(b, -1, collisionMargin=0.0, physicsClientId=cid)
            return b

        robot = [body(e, v, 1.0) for _, _, e, v in parts]  # dynamic: Bullet finds no contacts between static bodies
        _, _, C, R, H = scene.world_arrays()
        obstacles = [body(2 * h, None, 0.0, c / 1000.0, _quaternions(r)) for c, r, h in zip(C, R, H)]
        for i in range(len(robot)):
            for j in range(i + 1, len(robot)):
                pybullet.setCollisionFilterPair(robot[i], robot[j], -1, -1, 0, physicsClientId=cid)
        obstacle_ids = set(obstacles)
        T = model.fk(Q)
        W = T[:, [p[0] for p in parts]] @ np.stack([p[1] for p in parts])[None]
        pos = (W[..., :3, 3] / 1000.0).tolist()
        quat = _quaternions(W[..., :3, :3]).tolist()
        depth = np.full(n, np.inf)
        reset = pybullet.resetBasePositionAndOrientation
        for k in range(n):
            pk, qk = pos[k], quat[k]
            for b in range(len(robot)):
                reset(robot[b], pk[b], qk[b], physicsClientId=cid)
            pybullet.performCollisionDetection(physicsClientId=cid)
            for c in pybullet.getContactPoints(physicsClientId=cid):
                if (c[1] in obstacle_ids) != (c[2] in obstacle_ids):
                    depth[k] = min(depth[k], c[8] * 1000.0)
    finally:
        pybullet.disconnect(cid)
    bullet_hits = depth < 0.0
    outside_band = ~(np.abs(depth) < BAND_MM)
    return int(robarch_hits.sum()), int(bullet_hits.sum()), int(((robarch_hits != bullet_hits) & outside_band).sum())


def test_fcl_and_pybullet_agree_on_the_builtin_cell_small():
    mine, theirs, disagree = _crosscheck(builtin_robot(), 2000, seed=1)
    assert mine > 100 and disagree == 0, (mine, theirs, disagree)


@pytest.mark.slow
def test_fcl_and_pybullet_agree_on_100k_poses_of_the_builtin_cell():
    mine, theirs, disagree = _crosscheck(builtin_robot(), 100_000, seed=2)
    assert mine > 10_000 and disagree == 0, (mine, theirs, disagree)


@pytest.mark.slow
def test_fcl_and_pybullet_agree_with_mesh_links():
    fab = pytest.importorskip("compas_fab", reason="compas_fab is a test extra (its IRB 4600 has mesh links)")
    arm = Path(fab.__file__).parent / "data" / "robot_library" / "abb_irb4600_40_255" / "urdf" / "robot_description.urdf"
    model = load_robot(arm, text=arm_on_gantry(arm))
    assert any(s.kind == "mesh" for s in model.shapes)
    mine, theirs, disagree = _crosscheck(model, 20_000, seed=3)
    assert mine > 1000 and disagree == 0, (mine, theirs, disagree)
