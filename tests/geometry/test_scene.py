import numpy as np

from robarch.geometry import joint_frame
from robarch.geometry.tools import default_tool_models
from robarch.geometry.transforms import inverse


def test_scene_states(small_cell):
    cell = small_cell
    pl = cell.clamp_placements(("a", "c"))[0]
    s = cell.scene(assembled=["a", "b"], clamps={"c1": pl}, on_robot=["g3"], at_pickup="c")
    states = {o.id: o.state for o in s.objects}
    assert states["a"] == states["b"] == "assembled"
    assert states["c"] == "pickup"
    assert states["c1"] == "at_joint" and s.get("c1").joint == ("a", "c")
    assert states["c2"] == "stored" and "g3" not in s
    assert states["platform"] == "static"
    # stored tools sit with their attachment frame on the storage frame
    np.testing.assert_allclose(s.get("g1").pose[:3, 3], [300, -1500, 900])
    assert s.without("a").ids.count("a") == 0
    assert len(s.with_object(s.get("a")).objects) == len(s.objects)


def test_joint_frame_on_contact_plane(small_design):
    a, c = small_design.beam("a"), small_design.beam("c")
    J = joint_frame(a, c)
    np.testing.assert_allclose(J[:3, 3], [1500, 1000, 100], atol=1e-9)  # top face of a, under c
    np.testing.assert_allclose(J[:3, 2], [0, 0, 1], atol=1e-12)  # normal from a towards c
    np.testing.assert_allclose(J[:3, 0], a.axis, atol=1e-12)
    np.testing.assert_allclose(J[:3, :3].T @ J[:3, :3], np.eye(3), atol=1e-12)


def test_clamp_placements_both_sides_short_overhang_first(small_cell):
    pls = small_cell.clamp_placements(("a", "c"))
    assert [p.side for p in pls] == [-1, 1]  # c overhangs a by 200 mm towards -y, 2200 towards +y
    for p in pls:
        np.testing.assert_allclose(p.jaw[:3, 3], [1500, 1000, 100], atol=1e-9)
    cl = default_tool_models()["CL3"]
    A = pls[0].jaw @ cl.attach_in_jaw
    # the clamp slides on horizontally, towards the joint
    np.testing.assert_allclose(A[:3, 2], [0, 1, 0], atol=1e-12)


def test_grasp_puts_gripper_face_on_beam_face(small_cell):
    cell = small_cell
    gm = default_tool_models()["PG1500"]
    TB = cell.beam_pose("c")
    g = cell.grasps("c")[0]
    assert g.face == "+z"  # top face first for a hanging robot
    A = TB @ inverse(g.beam_in_tool)  # gripper attachment frame in the world
    np.testing.assert_allclose(A[:3, 2], [0, 0, -1], atol=1e-12)  # gripper z points down into the beam
    face_z = TB[2, 3] + 50
    np.testing.assert_allclose(A[2, 3], face_z + gm.grasp_depth, atol=1e-9)
    assert len(cell.grasps("c")) == 8


def test_assembly_direction_declared_or_derived(small_cell):
    np.testing.assert_allclose(small_cell.assembly_direction("a"), [0, 0, -1])
    np.testing.assert_allclose(small_cell.assembly_direction("c"), [0, 0, -1], atol=1e-12)  # onto a and b
