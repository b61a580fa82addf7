import numpy as np
import pytest
import trimesh
import yourdfpy

from robarch.errors import InputError
from robarch.geometry import builtin_robot, load_robot, robot_for_design
from robarch.geometry.robot import resolve_package_path


def test_builtin_cell_dimensions_and_limits():
    m = builtin_robot()
    assert m.joint_names == ("gantry_x", "gantry_y", "gantry_z", "joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6")
    # gantry covers the cell contract (mm): x [-1000, 10000], y [-2500, 7000]
    assert m.lower[0] <= -1000 and m.upper[0] >= 10000
    assert m.lower[1] <= -2500 and m.upper[1] >= 7000
    # IRB 4600-40/2.55 axis limits (deg)
    deg = np.degrees(np.stack([m.lower[3:], m.upper[3:]], axis=1)).round(3)
    assert deg.tolist() == [[-180, 180], [-90, 150], [-180, 75], [-400, 400], [-125, 120], [-400, 400]]
    assert all(s.kind == "box" for s in m.shapes)
    shaped = {s.link for s in m.shapes}
    assert {"gantry_z_link", "base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6", "tool_changer"} <= shaped


def test_fk_matches_yourdfpy_on_random_configurations():
    m = builtin_robot()
    u = yourdfpy.URDF.load(m.source, build_scene_graph=True, load_meshes=False)
    rng = np.random.default_rng(7)
    Q = rng.uniform(m.lower, m.upper, size=(25, m.dof))
    T = m.fk(Q)
    for k in range(len(Q)):
        cfg = Q[k].copy()
        cfg[:3] /= 1000.0
        u.update_cfg(cfg)
        for name in m.link_names:
            Tu = u.get_transform(name).copy()
            Tu[:3, 3] *= 1000.0
            np.testing.assert_allclose(T[k, m.link_index(name)], Tu, atol=1e-6)


def test_fk_single_and_batch_agree():
    m = builtin_robot()
    q = np.clip(np.zeros(m.dof), m.lower, m.upper)
    np.testing.assert_allclose(m.fk(q), m.fk(q[None])[0])


def test_ik_geometry_at_zero_configuration():
    # arm hangs upside down from the mount: J2 is 495 mm below it, wrist centre 1270 mm in front
    m = builtin_robot()
    q = np.array([0, 0, 5000.0, 0, 0, 0, 0, 0, 0])
    T = m.fk(q)
    np.testing.assert_allclose(T[m.link_index("link_2")][:3, 3], [175, 0, 4505], atol=1e-9)
    np.testing.assert_allclose(T[m.link_index("link_5")][:3, 3], [1445, 0, 3235], atol=1e-9)
    np.testing.assert_allclose(T[m.link_index("tool0")][:3, 3], [1580, 0, 3235], atol=1e-9)
    np.testing.assert_allclose(T[m.link_index("tool_interface")][:3, 3], [1680, 0, 3235], atol=1e-9)


def test_self_pairs_exclude_adjacent_and_gantry_structure():
    m = builtin_robot()
    names = {(m.shapes[a].link, m.shapes[b].link) for a, b in m.self_pairs}
    assert ("link_1", "link_2") not in names and ("link_2", "link_3") not in names
    assert ("gantry_y_link", "gantry_z_link") not in names
    assert ("link_2", "link_4") in names and ("gantry_z_link", "link_4") in names


URDF_WITH_PACKAGE = """<?xml version="1.0"?>
<robot name="toy">
  <link name="base"><collision><geometry><cylinder radius="0.1" length="0.2"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="arm"><collision><origin xyz="0.25 0 0"/><geometry><mesh filename="package://toy_support/meshes/arm.stl"/></geometry></collision></link>
  <joint name="j2" type="prismatic"><parent link="arm"/><child link="tip"/>
    <origin xyz="0.5 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.3" effort="1" velocity="1"/></joint>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
</robot>
"""


def _toy(tmp_path):
    pkg = tmp_path / "ws" / "toy_support"
    (pkg / "meshes").mkdir(parents=True)
    (pkg / "urdf").mkdir()
    trimesh.creation.box(extents=(0.5, 0.1, 0.1)).export(pkg / "meshes" / "arm.stl")
    p = pkg / "urdf" / "toy.urdf"
    p.write_text(URDF_WITH_PACKAGE)
    return p


def test_user_urdf_with_package_mesh_cylinder_sphere(tmp_path):
    m = load_robot(_toy(tmp_path))
    assert m.joint_names == ("j1", "j2")
    np.testing.assert_allclose(m.upper, [1.0, 300.0])
    kinds = sorted(s.kind for s in m.shapes)
    assert kinds == ["cylinder", "mesh", "sphere"]
    mesh = next(s for s in m.shapes if s.kind == "mesh")
    np.testing.assert_allclose(mesh.extents, [500, 100, 100], atol=1e-6)
    T = m.fk(np.array([0.5, 100.0]))
    tip = T[m.link_index("tip")][:3, 3]
    np.testing.assert_allclose(tip, [600 * np.cos(0.5), 600 * np.sin(0.5), 200], atol=1e-9)
    # no tool0 / tool_interface: the deepest link serves
    assert m.flange == m.tool_interface == "tip"


def test_package_dirs_mapping(tmp_path):
    p = _toy(tmp_path)
    elsewhere = tmp_path / "other.urdf"
    elsewhere.write_text(URDF_WITH_PACKAGE)
    with pytest.raises(InputError, match="toy_support"):
        load_robot(elsewhere)
    m = load_robot(elsewhere, package_dirs={"toy_support": p.parent.parent})
    assert len(m.shapes) == 3
    assert resolve_package_path("package://toy_support/meshes/arm.stl", urdf_dir=tmp_path, package_dirs=[tmp_path / "ws"]).exists()


def test_bad_urdf_is_an_input_error(tmp_path):
    p = tmp_path / "bad.urdf"
    p.write_text("<robot name='x'><link name='a'/><joint name='j' type='floating'><parent link='a'/><child link='b'/></joint><link name='b'/></robot>")
    with pytest.raises(InputError, match="floating"):
        load_robot(p)
    with pytest.raises(InputError, match="expected a URDF file"):
        load_robot(tmp_path / "missing.urdf")


def test_robot_for_design_builtin(small_design):
    assert robot_for_design(small_design) is builtin_robot()
