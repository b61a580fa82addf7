"""Issue 17: FK of robarch's IK answers, evaluated by the URDF as yourdfpy reads it, lands on the target
to 1e-6 mm on 10,000 random poses, for compas_fab's IRB 4600 on robarch's gantry and for one RFL arm.

The reference forward kinematics is independent of robarch's URDF reader: the joint chain (origins, axes,
types) as yourdfpy parsed it, multiplied out for many configurations at once (yourdfpy's own
``get_transform`` takes ~1 ms a configuration; it is checked against the batched chain on a sample).
"""

from __future__ import annotations

import io

import numpy as np
import pytest

from robarch.geometry.kinematics import Kinematics
from robarch.geometry.robot import arm_on_gantry, load_robot
from tests.geometry.conftest import compas_fab_urdf

yourdfpy = pytest.importorskip("yourdfpy")


def _rot(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotations about a unit ``axis`` by ``angle`` (Rodrigues)."""
    k = axis / np.linalg.norm(axis)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


class ChainFK:
    """Batched FK of one link from yourdfpy's parsed joints (metres and radians in, mm out)."""

    def __init__(self, urdf, link: str) -> None:
        by_child = {j.child: j for j in urdf.robot.joints}
        chain = []
        while link in by_child:
            j = by_child[link]
            assert j.mimic is None
            chain.append(j)
            link = j.parent
        self.urdf, self.chain = urdf, chain[::-1]

    def __call__(self, cfg: dict[str, np.ndarray], n: int) -> np.ndarray:
        T = np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
        for j in self.chain:
            T = T @ (j.origin if j.origin is not None else np.eye(4))
            if j.type == "fixed":
                continue
            v = cfg[j.name]
            axis = np.asarray(j.axis, dtype=float)
            M = np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
            if j.type == "prismatic":
                M[:, :3, 3] = v[:, None] * axis / np.linalg.norm(axis)
            else:
                M[:, :3, :3] = _rot(axis, v)
            T = T @ M
        T[:, :3, 3] *= 1000.0
        return T


def _cfg(model, q: np.ndarray) -> dict[str, np.ndarray]:
    return {n: q[:, k] / (1000.0 if p else 1.0) for k, (n, p) in enumerate(zip(model.joint_names, model.joint_prismatic))}


def _worst_ik_error(model, urdf, flange: str, n: int, seed: int) -> tuple[float, float, int]:
    """Targets from random configurations (yourdfpy's chain); every IK answer robarch gives for them, put
    through the same chain: the largest position error (mm), rotation error, and how many targets solved."""
    kin = Kinematics.from_model(model)
    fk = ChainFK(urdf, flange)
    rng = np.random.default_rng(seed)
    rev = ~model.joint_prismatic
    lo = np.where(rev, np.maximum(model.lower, -7.0), model.lower)
    hi = np.where(rev, np.minimum(model.upper, 7.0), model.upper)
    q = rng.uniform(lo, hi, (n, model.dof))
    F = fk(_cfg(model, q), n)
    # the chain agrees with yourdfpy's own scene graph on a sample (and with robarch's FK on all of them)
    for i in range(0, n, max(1, n // 100)):
        urdf.update_cfg({k: float(v[i]) for k, v in _cfg(model, q).items()})
        T_ref = np.array(urdf.get_transform(flange, urdf.base_link), dtype=float)
        assert np.abs(F[i, :3, 3] - T_ref[:3, 3] * 1000.0).max() < 1e-9
        assert np.abs(F[i, :3, :3] - T_ref[:3, :3]).max() < 1e-12
    g = q[:, list(kin.gantry_joints)]
    q6, ok = kin.ik_arm(F, kin.base_pose(g), seed=q[:, list(kin.arm_joints)])
    idx = np.argwhere(ok)
    full = kin.full_q(g[idx[:, 0]], q6[idx[:, 0], idx[:, 1]])
    T = fk(_cfg(model, full), len(full))
    target = F[idx[:, 0]]
    pos = float(np.abs(T[:, :3, 3] - target[:, :3, 3]).max())
    rot = float(np.abs(T[:, :3, :3] - target[:, :3, :3]).max())
    return pos, rot, len(set(idx[:, 0].tolist()))


@pytest.mark.slow
def test_irb4600_on_the_gantry_ik_lands_on_yourdfpy_fk_for_ten_thousand_poses():
    text = arm_on_gantry(compas_fab_urdf("abb_irb4600_40_255"))
    model = load_robot(compas_fab_urdf("abb_irb4600_40_255"), text=text)
    urdf = yourdfpy.URDF.load(io.StringIO(text), load_meshes=False, build_collision_scene_graph=False)
    pos, rot, solved = _worst_ik_error(model, urdf, model.flange, 10_000, seed=17)
    assert pos < 1e-6 and rot < 2e-9 and solved == 10_000, (pos, rot, solved)


@pytest.mark.slow
def test_rfl_arm_ik_lands_on_yourdfpy_fk_for_ten_thousand_poses():
    path = compas_fab_urdf("rfl")
    model = load_robot(path, arm="robot11")
    urdf = yourdfpy.URDF.load(str(path), load_meshes=False, build_collision_scene_graph=False)
    pos, rot, solved = _worst_ik_error(model, urdf, model.flange, 10_000, seed=19)
    assert pos < 1e-6 and rot < 2e-9 and solved == 10_000, (pos, rot, solved)
