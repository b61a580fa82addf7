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


def _lowest_z(scene, object_id):
    o = scene.get(object_id)
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    return min(float(((signs * b.extents / 2) @ (o.pose @ b.pose)[:3, :3].T + (o.pose @ b.pose)[:3, 3])[:, 2].min()) for b in o.boxes)


def test_clamp_at_ground_beam_joint_stays_above_platform():
    """A post standing beside a ground beam: the contact normal is horizontal, so one side puts the
    clamp body under the beam; the placement offered first (and used by attach) keeps it above z = 0."""
    from robarch.design import build_design
    from robarch.geometry import Workcell
    from robarch.geometry.motions import clamp_attach

    from tests.geometry.conftest import frame_doc

    post = {"id": "p", "start": [2500, 1100, 0], "end": [2500, 1100, 2000], "section": [100, 100], "method": "clamped", "gripper_type": "PG1500"}
    cell = Workcell.from_design(build_design(frame_doc([post], [{"earlier": "a", "later": "p", "clamp_type": "CL3"}]), "post.json"))
    pls = cell.clamp_placements(("a", "p"))
    np.testing.assert_allclose(cell.joint_frame(("a", "p"))[:3, 2], [0, 1, 0], atol=1e-9)  # horizontal normal
    lows = [_lowest_z(cell.scene(clamps={"c1": pl}), "c1") for pl in pls]
    assert lows[0] >= -1.0  # first placement: every clamp solid above the platform top
    assert lows[1] < -1.0  # the other side really is under the beam (so the ordering matters)
    r = clamp_attach(cell, ("a", "p"), np.random.default_rng(0))
    assert r.ok, str(r)
    assert r.details["side"] == pls[0].side


def test_clamp_fits_the_joint_and_its_retreat_clears_both_beams(small_cell):
    """At a 90° lap joint the clamp on the joint touches neither beam (no allowed contact needed);
    after the first leg of the retreat no solid is over the earlier beam, after the second none
    is level with the later beam."""
    from robarch.geometry.collision import obb_penetration
    from robarch.geometry.scene import _box_corners, beam_pose
    from robarch.geometry.transforms import inverse, translation

    cell = small_cell
    joint = ("a", "c")
    tm = cell.tool_model("c1")
    e, l = cell.design.beam("a"), cell.design.beam("c")
    for pl in cell.clamp_placements(joint):
        A = pl.jaw @ tm.attach_in_jaw
        for bm in (e, l):
            TB = beam_pose(bm)
            for b in tm.boxes:
                W = A @ b.pose
                d = obb_penetration(W[None, :3, 3], W[None, :3, :3], b.extents[None] / 2, TB[None, :3, 3], TB[None, :3, :3], np.asarray(bm.extents, float)[None] / 2)
                assert d[0] <= 1.0, (pl.side, bm.id, b.name)
        (u, d1), (v, d2) = cell.clamp_retreat(pl, tool_model=tm)
        Ji = inverse(pl.jaw)
        uj, vj = Ji[:3, :3] @ u, Ji[:3, :3] @ v
        np.testing.assert_allclose(vj, [0, 0, -1], atol=1e-9)  # second leg: straight away from the later beam
        assert abs(uj[2]) < 1e-9 and uj[1] > 0  # first leg: in the contact plane, towards the body's side
        axis = Ji[:3, :3] @ (np.asarray(l.end, float) - np.asarray(l.start, float))
        assert abs(abs(uj @ axis) - np.linalg.norm(axis)) < 1e-6  # ... along the later beam
        ey = _box_corners(Ji @ beam_pose(e), e.extents)[:, 1].max()
        lz = _box_corners(Ji @ beam_pose(l), l.extents)[:, 2].min()
        after1 = np.concatenate([_box_corners(Ji @ translation(d1 * u) @ A @ b.pose, b.extents) for b in tm.boxes])
        assert after1[:, 1].min() >= ey + 9.999  # nothing left over the earlier beam
        after2 = np.concatenate([_box_corners(Ji @ translation(d2 * v) @ translation(d1 * u) @ A @ b.pose, b.extents) for b in tm.boxes])
        assert after2[:, 2].max() <= lz - 9.999  # everything below the later beam
