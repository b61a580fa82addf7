"""Robot models users already have: an arm URDF on robarch's gantry, one arm of a multi-arm cell, mesh links."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from robarch.design import build_design
from robarch.errors import InputError
from tests.geometry.conftest import compas_fab_urdf
from robarch.geometry.kinematics import Kinematics
from robarch.geometry.robot import arm_on_gantry, builtin_robot, load_robot, robot_for_design

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "designs"


def _yourdfpy_fk(text_or_path, cfg: dict, link: str, base: str | None = None) -> np.ndarray:
    import io

    import yourdfpy

    src = io.StringIO(text_or_path) if isinstance(text_or_path, str) and text_or_path.lstrip().startswith("<") else str(text_or_path)
    urdf = yourdfpy.URDF.load(src, load_meshes=False, build_collision_scene_graph=False)
    urdf.update_cfg(cfg)
    T = np.array(urdf.get_transform(link, base or urdf.base_link), dtype=float)
    T[:3, 3] *= 1000.0
    return T


def test_an_arm_urdf_hangs_under_the_builtin_gantry():
    arm = compas_fab_urdf("abb_irb4600_40_255")
    text = arm_on_gantry(arm)
    model = load_robot(arm, text=text)
    builtin = builtin_robot()
    assert model.joint_names[:3] == ("gantry_x", "gantry_y", "gantry_z") and model.dof == 9
    assert model.flange == "tool0" and model.tool_interface == "tool_interface"
    np.testing.assert_array_equal(model.lower[:3], builtin.lower[:3])
    rng = np.random.default_rng(0)
    for q in rng.uniform(model.lower, model.upper, (20, model.dof)):
        T = model.fk(q)[model.link_index("tool_interface")]
        T_ref = _yourdfpy_fk(text, dict(zip(model.joint_names, q / np.where(model.joint_prismatic, 1000.0, 1.0))),
                             "tool_interface")
        np.testing.assert_allclose(T[:3, 3], T_ref[:3, 3], atol=1e-6)
        np.testing.assert_allclose(T[:3, :3], T_ref[:3, :3], atol=1e-9)
    # the same arm as robarch's own model: the flange poses agree where the kinematics do (published data sheet)
    q = np.zeros(9)
    q[:3] = [3000.0, 2000.0, 4000.0]
    np.testing.assert_allclose(model.fk(q)[model.link_index("tool0")][:3, 3],
                               builtin.fk(q)[builtin.link_index("tool0")][:3, 3], atol=1e-6)
    kin = Kinematics.from_model(model)
    assert kin.gantry_joints == (0, 1, 2)


def test_mesh_links_take_the_srdf_disabled_pairs():
    arm = compas_fab_urdf("abb_irb4600_40_255")
    model = load_robot(arm)
    pairs = {frozenset((model.shapes[a].link, model.shapes[b].link)) for a, b in model.self_pairs}
    # the ROS-Industrial SRDF disables link_4-link_6 (their convex hulls overlap at the wrist by design)
    assert frozenset(("link_4", "link_6")) not in pairs
    assert frozenset(("base_link", "link_3")) not in pairs
    assert any(s.kind == "mesh" for s in model.shapes)


def test_one_arm_of_a_multi_arm_cell():
    rfl = compas_fab_urdf("rfl")
    model = load_robot(rfl, arm="robot11")
    assert model.joint_names == ("bridge1_joint_EA_X", "robot11_joint_EA_Y", "robot11_joint_EA_Z",
                                 *(f"robot11_joint_{k}" for k in range(1, 7)))
    assert model.flange == "robot11_tool0"
    # a limit the URDF leaves out is 0 (URDF spec): the bridge travels 0 .. 37.206 m
    assert (model.lower[0], model.upper[0]) == (0.0, pytest.approx(37206.0))
    # the hall (links fixed to the root) has no shapes; the other arms stay as obstacles
    links = {s.link for s in model.shapes}
    assert "world" not in links and "x_rail" not in links
    assert any(n.startswith("robot12_") for n in links) and any(n.startswith("robot21_") for n in links)
    kin = Kinematics.from_model(model)
    rng = np.random.default_rng(5)
    q = rng.uniform(model.lower, model.upper, (200, model.dof))
    F = model.fk(q)[:, kin.flange_link]
    q6, ok = kin.ik_arm(F, kin.base_pose(q[:, :3]), seed=q[:, 3:])
    full = kin.full_q(q[:, :3][:, None].repeat(8, 1), q6)
    T = model.fk(full[ok])[:, kin.flange_link]
    rows = np.argwhere(ok)[:, 0]
    assert np.abs(T[:, :3, 3] - F[rows, :3, 3]).max() < 1e-6
    assert len(set(rows.tolist())) == 200


def test_parked_arms_follow_their_parking_values_in_yourdfpy():
    rfl = compas_fab_urdf("rfl")
    model = load_robot(rfl, arm="robot11")
    q = np.zeros(model.dof)
    q[:3] = [5000.0, -3000.0, -2000.0]
    T = model.fk(q)[model.link_index("robot22_tool0")]
    import yourdfpy

    urdf = yourdfpy.URDF.load(str(rfl), load_meshes=False, build_collision_scene_graph=False)
    # robarch parks robot22's carriage at the end of its travels away from robot11 and its Z at the top
    cfg = {n: 0.0 for n in urdf.actuated_joint_names}
    cfg.update({n: v / (1000.0 if p else 1.0) for n, v, p in zip(model.joint_names, q, model.joint_prismatic)})
    free = [n for n in urdf.actuated_joint_names if n not in model.joint_names and urdf.joint_map[n].type == "prismatic"]
    best = None
    for corner in range(1 << len(free)):  # one of the travel ends must reproduce robarch's parked pose
        for k, n in enumerate(free):
            lim = urdf.joint_map[n].limit
            cfg[n] = (lim.upper or 0.0) if corner >> k & 1 else (lim.lower or 0.0)
        urdf.update_cfg(cfg)
        T_ref = urdf.get_transform("robot22_tool0", urdf.base_link)
        d = np.abs(T[:3, 3] - T_ref[:3, 3] * 1000.0).max()
        best = d if best is None else min(best, d)
    assert best < 1e-6


def test_a_missing_arm_is_named_with_the_arms_there_are():
    rfl = compas_fab_urdf("rfl")
    with pytest.raises(InputError, match=r"robot\.arm: expected the arm's flange link 'robot99_tool0'.*robot11, robot12"):
        load_robot(rfl, arm="robot99")


def test_mesh_pieces_get_one_hull_each(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    a = trimesh.creation.box((0.1, 0.1, 0.1))
    b = trimesh.creation.box((0.1, 0.1, 0.1))
    b.apply_translation((1.0, 0.0, 0.0))
    (tmp_path / "two.stl").write_bytes(trimesh.util.concatenate([a, b]).export(file_type="stl"))
    urdf = tmp_path / "r.urdf"
    urdf.write_text("""<robot name="r"><link name="base"><collision><geometry><mesh filename="two.stl"/></geometry>
      </collision></link><joint name="j" type="revolute"><parent link="base"/><child link="tool0"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint><link name="tool0"/></robot>""")
    model = load_robot(urdf)
    boxes = [s for s in model.shapes if s.link == "base"]
    assert len(boxes) == 2  # not one hull spanning the gap
    assert all(np.allclose(s.extents, 100.0, atol=1e-6) for s in boxes)


def _design(robot: dict) -> dict:
    doc = json.loads((FIXTURES / "frame3.json").read_text())
    doc["robot"] = robot
    return doc


def test_design_robot_fields_are_checked():
    with pytest.raises(InputError):
        build_design(_design({"builtin": "gantry-irb4600", "mount": "gantry-irb4600"}))
    with pytest.raises(InputError):
        build_design(_design({"urdf": "x.urdf", "mount": "gantry-irb4600", "arm": "robot11"}))
    with pytest.raises(InputError):
        build_design(_design({"urdf": "x.urdf", "arm": "robot11\n"}))


def test_a_design_names_an_arm_on_the_gantry(tmp_path):
    arm = compas_fab_urdf("abb_irb4600_40_255")
    d = build_design(_design({"urdf": str(arm), "mount": "gantry-irb4600"}), str(tmp_path / "d.json"))
    model = robot_for_design(d)
    assert model.dof == 9 and "link_6" in model.link_names


@pytest.mark.slow
def test_cantibox_left_plans_and_exports_with_the_compas_fab_arm_on_the_gantry(tmp_path):
    """The mesh arm end to end (issue 17): its links' bounding boxes overlap, so certification takes FCL's
    distances for them where the boxes are loose (CollisionChecker.slack(refine=True)); ~20 s of CPU."""
    from click.testing import CliRunner

    from robarch_cli.main import main

    arm = compas_fab_urdf("abb_irb4600_40_255")
    doc = json.loads((FIXTURES / "CantiBoxLeft.json").read_text())
    doc["robot"] = {"urdf": str(arm), "mount": "gantry-irb4600"}
    design = tmp_path / "CantiBoxLeft_irb4600.json"
    design.write_text(json.dumps(doc))
    plan = tmp_path / "plan.json"
    r = CliRunner().invoke(main, ["plan", str(design), "-e", "E06", "--out", str(plan)])
    assert r.exit_code == 0, r.output
    cert = json.loads(plan.read_text())["certificate"]
    assert cert["process"]["certified"]
    r = CliRunner().invoke(main, ["export", str(plan), "--format", "rapid", "--out", str(tmp_path / "rapid")])
    assert r.exit_code == 0, r.output
