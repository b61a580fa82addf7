"""Closed-form IK for arms in any URDF convention: rotated joint frames, flipped axes, rounded angles."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from robarch.errors import InputError
from tests.geometry.conftest import compas_fab_urdf
from robarch.geometry.kinematics import Kinematics
from robarch.geometry.robot import builtin_urdf_path, load_robot

ARM = [f"joint_{k}" for k in range(1, 7)]


# ----------------------------------------------------------------------------- URDFs re-expressed in other frames


def _rot(rpy) -> np.ndarray:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _rpy(R: np.ndarray) -> tuple[float, float, float]:
    p = -math.asin(max(-1.0, min(1.0, R[2, 0])))
    if abs(math.cos(p)) > 1e-9:
        return math.atan2(R[2, 1], R[2, 2]), p, math.atan2(R[1, 0], R[0, 0])
    return math.atan2(-R[1, 2], R[1, 1]), p, 0.0


def _origin(el) -> np.ndarray:
    T = np.eye(4)
    o = el.find("origin")
    if o is not None:
        T[:3, :3] = _rot([float(v) for v in o.get("rpy", "0 0 0").split()])
        T[:3, 3] = [float(v) for v in o.get("xyz", "0 0 0").split()]
    return T


def _set_origin(el, T: np.ndarray) -> None:
    o = el.find("origin")
    if o is None:
        o = ET.SubElement(el, "origin")
    o.set("xyz", " ".join(repr(float(v)) for v in T[:3, 3]))
    o.set("rpy", " ".join(repr(float(v)) for v in _rpy(T[:3, :3])))


def reframed_urdf(src: Path, out: Path, frames: dict[str, np.ndarray], flips: set[str]) -> Path:
    """The same robot with each named joint's child frame rotated by ``frames[joint]`` and the axes of ``flips``
    reversed (limits mirrored): identical kinematics, other numbers — what another exporter might write."""
    tree = ET.parse(src)
    root = tree.getroot()
    for link in root.findall("link"):  # shapes are not needed for kinematics
        for tag in ("visual", "collision"):
            for e in link.findall(tag):
                link.remove(e)
    by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
    by_parent: dict[str, list] = {}
    for j in root.findall("joint"):
        by_parent.setdefault(j.find("parent").get("link"), []).append(j)
    Q = {name: np.eye(4) for name in (lk.get("name") for lk in root.findall("link"))}
    for j in root.findall("joint"):
        if j.get("name") in frames:
            R = np.eye(4)
            R[:3, :3] = frames[j.get("name")]
            Q[j.find("child").get("link")] = R
    for j in root.findall("joint"):
        parent, child = j.find("parent").get("link"), j.find("child").get("link")
        _set_origin(j, np.linalg.inv(Q[parent]) @ _origin(j) @ Q[child])
        ax = j.find("axis")
        if ax is not None:
            a = Q[child][:3, :3].T @ np.array([float(v) for v in ax.get("xyz").split()])
            if j.get("name") in flips:
                a = -a
                lim = j.find("limit")
                lo, hi = float(lim.get("lower")), float(lim.get("upper"))
                lim.set("lower", repr(-hi))
                lim.set("upper", repr(-lo))
            ax.set("xyz", " ".join(repr(float(v)) for v in a))
    del by_child, by_parent
    tree.write(out)
    return out


def _check_ik(model, kin: Kinematics, n: int, rng) -> tuple[float, int]:
    """Largest flange position error (mm) of every IK answer (rotations checked to 2e-9) for ``n`` random reachable poses, and how
    often the configuration that made the pose is among the answers."""
    rev = ~model.joint_prismatic
    lo = np.where(rev, np.maximum(model.lower, -7.0), model.lower)
    hi = np.where(rev, np.minimum(model.upper, 7.0), model.upper)
    q = rng.uniform(lo, hi, (n, model.dof))
    F = model.fk(q)[:, kin.flange_link]
    g = q[:, list(kin.gantry_joints)] if kin.gantry_joints else np.zeros((n, 0))
    q6, ok = kin.ik_arm(F, kin.base_pose(g), seed=q[:, list(kin.arm_joints)])
    worst = 0.0
    found = 0
    idx = np.argwhere(ok)
    full = kin.full_q(g[idx[:, 0]], q6[idx[:, 0], idx[:, 1]])
    T = model.fk(full)[:, kin.flange_link]
    worst = float(np.abs(T[:, :3, 3] - F[idx[:, 0], :3, 3]).max())
    assert float(np.abs(T[:, :3, :3] - F[idx[:, 0], :3, :3]).max()) < 2e-9  # < 2e-6 mm at 1 m from the flange
    for i in range(n):
        d = np.abs((q6[i] - q[i, list(kin.arm_joints)] + np.pi) % (2 * np.pi) - np.pi).max(axis=1)
        found += bool(np.any(ok[i] & (d < 1e-6)))
    return worst, found


def test_builtin_arm_is_exact_and_unchanged():
    kin = Kinematics.from_model(load_robot(builtin_urdf_path("gantry-irb4600")))
    assert kin.exact and np.array_equal(kin.signs, np.ones(6))
    assert kin.shoulder == (175.0, 495.0) and kin.wrist_to_6 == pytest.approx(135.0)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_reframed_and_flipped_urdfs_solve_exactly(tmp_path, seed):
    rng = np.random.default_rng(seed)
    # random frame rotations on every arm joint and on the flange; random axis flips
    def rand_rot():
        a, b, c = rng.uniform(-math.pi, math.pi, 3)
        return _rot((a, b / 2, c))
    frames = {j: rand_rot() for j in ARM}
    flips = {j for j in ARM if rng.random() < 0.5}
    path = reframed_urdf(builtin_urdf_path("gantry-irb4600"), tmp_path / "arm.urdf", frames, flips)
    model = load_robot(path)
    kin = Kinematics.from_model(model)
    # J1's direction is free (the canonical frame follows it), so flips show up as sign changes relative to J1
    assert kin.signs[0] == 1.0
    worst, found = _check_ik(model, kin, 300, rng)
    assert worst < 1e-6
    assert found == 300


def test_a_tilted_wrist_axis_is_refused_naming_the_joint(tmp_path):
    tilt = _rot((0.0, 0.0, math.radians(5.0)))  # J5's axis 5 degrees off y
    path = tmp_path / "bent.urdf"
    tree = ET.parse(builtin_urdf_path("gantry-irb4600"))
    for j in tree.getroot().findall("joint"):
        if j.get("name") == "joint_5":
            ax = j.find("axis")
            ax.set("xyz", " ".join(repr(float(v)) for v in tilt @ np.array([0.0, 1.0, 0.0])))
    tree.write(path)
    with pytest.raises(InputError, match=r"joint_5: expected the axis along ±y .* 5\.000 deg off"):
        Kinematics.from_model(load_robot(path))


def test_compas_fab_irb4600_urdf_solves_to_the_urdf_fk():
    """The ROS-Industrial IRB 4600-40/2.55 model compas_fab ships: J6 about its own z with pi/2 rounded to 1.57076."""
    path = compas_fab_urdf("abb_irb4600_40_255")
    model = load_robot(path)
    kin = Kinematics.from_model(model)
    assert not kin.exact  # within tolerance of the layout: closed form, then polished
    worst, found = _check_ik(model, kin, 200, np.random.default_rng(7))
    assert worst < 1e-6 and found == 200


def test_robarch_fk_agrees_with_yourdfpy_on_the_compas_fab_model():
    yourdfpy = pytest.importorskip("yourdfpy")
    path = compas_fab_urdf("abb_irb4600_40_255")
    model = load_robot(path)
    urdf = yourdfpy.URDF.load(str(path), load_meshes=False, build_collision_scene_graph=False)
    rng = np.random.default_rng(3)
    for q in rng.uniform(model.lower, model.upper, (50, model.dof)):
        urdf.update_cfg(dict(zip(model.joint_names, q)))
        T_ref = urdf.get_transform("tool0", urdf.base_link)
        T = model.fk(q)[model.link_index("tool0")]
        np.testing.assert_allclose(T[:3, 3], T_ref[:3, 3] * 1000.0, atol=1e-6)
        np.testing.assert_allclose(T[:3, :3], T_ref[:3, :3], atol=1e-9)


@pytest.mark.slow
def test_compas_fab_irb4600_ten_thousand_poses():
    path = compas_fab_urdf("abb_irb4600_40_255")
    model = load_robot(path)
    kin = Kinematics.from_model(model)
    worst, found = _check_ik(model, kin, 10_000, np.random.default_rng(11))
    assert worst < 1e-6 and found == 10_000
