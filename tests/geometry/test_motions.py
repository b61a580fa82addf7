import numpy as np
import pytest

from robarch.geometry import CollisionChecker, SceneObject, attach_tool
from robarch.geometry.motions import (
    FailureReason,
    assembly_approach,
    clamp_attach,
    clamp_detach,
    flange_for_interface,
    linear_motion,
    transit_motion,
)
from robarch.geometry.tools import box
from robarch.geometry.transforms import pose


def _assert_linear(cell, traj, direction):
    kin = cell.kin
    T = kin.flange_pose(traj.q)
    steps = np.diff(T[:, :3, 3], axis=0)
    d = steps / np.linalg.norm(steps, axis=1, keepdims=True)
    np.testing.assert_allclose(d, np.repeat(np.asarray(direction)[None], len(d), 0), atol=1e-6)
    # orientation constant, gantry still, joints continuous and in limits
    np.testing.assert_allclose(T[:, :3, :3], np.repeat(T[:1, :3, :3], len(T), 0), atol=1e-6)
    assert np.ptp(traj.q[:, :3], axis=0).max() == 0
    assert np.abs(np.diff(traj.q, axis=0)).max() <= 0.15 + 1e-9
    assert cell.model.within_limits(traj.q).all()


@pytest.mark.parametrize("beam", ["a", "b", "c", "d"])
def test_assembly_approach_found_linear_free(small_cell, beam):
    cell = small_cell
    r = assembly_approach(cell, beam, np.random.default_rng(0))
    assert r.ok, str(r)
    _assert_linear(cell, r, cell.assembly_direction(beam))
    assert r.attached == (r.details["gripper"], beam)
    assert cell.tool(r.details["gripper"]).type == cell.design.beam(beam).gripper_type
    # the end pose holds the beam at its final pose: re-check the whole trajectory
    TB = cell.beam_pose(beam)
    g = next(g for g in cell.grasps(beam) if g.name == r.details["grasp"])
    end = cell.model.fk(r.q[-1])[cell.model.link_index("tool_interface")] @ g.beam_in_tool
    np.testing.assert_allclose(end, TB, atol=1e-6)


def test_assembly_is_deterministic(small_cell):
    a = assembly_approach(small_cell, "c", np.random.default_rng(3))
    b = assembly_approach(small_cell, "c", np.random.default_rng(3))
    assert a.to_dict() == b.to_dict()


def test_blocked_approach_names_the_obstacle_and_part(small_cell):
    cell = small_cell
    # a slab right above beam c's final pose, across the approach path
    slab = SceneObject("blocker", "env", "static", pose(None, (1500, 2000, 330)), (box("slab", (0, 0, 0), (600, 3000, 40)),))
    r = assembly_approach(cell, "c", np.random.default_rng(0), obstacles=[slab])
    assert not r.ok
    assert r.reason is FailureReason.COLLISION
    assert r.obstacle == "blocker"
    assert r.robot_part in {"c", "g3"} or r.robot_part.startswith("link")
    assert "blocker" in str(r) and r.robot_part in str(r)


def test_approach_starting_inside_an_allowed_neighbour_is_reported(small_cell, design_file):
    """The held beam may touch the platform at its final pose, but an approach whose start (where
    the free move ends) is inside the platform is not a motion: declared slightly upwards, ground
    beam a would rise out of the ground (its start 300 mm back is 15 mm deep in the platform)."""
    from robarch.design import build_design
    from robarch.geometry import Workcell

    from tests.geometry.conftest import frame_doc

    doc = frame_doc()
    doc["beams"][0]["assembly_direction"] = [0.99875, 0, 0.05]
    cell = Workcell.from_design(build_design(doc, "up.json"))
    r = assembly_approach(cell, "a", np.random.default_rng(0), extra_gantry=0)
    assert not r.ok and r.reason is FailureReason.COLLISION
    assert "start of the 300 mm approach" in r.message
    assert r.robot_part == "a" and r.obstacle == "platform"


def test_unreachable_is_reported(small_cell):
    cell = small_cell
    far = flange_for_interface(cell.kin, pose(np.diag([1.0, -1.0, -1.0]), (0, 0, -3000)))
    ch = CollisionChecker(cell.model, cell.scene())
    r = linear_motion(cell.kin, ch, far, (0, 0, -1), 100, gantry=np.array([[5000.0, 3000.0, 7000.0]]))
    assert not r.ok and r.reason is FailureReason.UNREACHABLE


def test_ik_limits_reported_when_path_leaves_the_workspace(small_cell):
    cell = small_cell
    kin = cell.kin
    g = np.array([[3000.0, 2000.0, 3000.0]])
    # start close to full stretch and move straight out: the end is out of reach for all branches,
    # a segment ending within reach but crossing J5's limits gives IK branch limits
    start = kin.flange_pose(kin.full_q(g[0], np.array([0, 0.3, 0, 0, 2.0, 0])))
    ch = CollisionChecker(cell.model, cell.scene(), self_collision=False)
    r = linear_motion(kin, ch, start, start[:3, 0], 3000, gantry=g)
    assert not r.ok and r.reason in (FailureReason.UNREACHABLE, FailureReason.IK_LIMITS)


@pytest.fixture(scope="module")
def clamp_cell():
    """The small frame plus a post beside ground beam a and a raised lap joint (e under f)."""
    from robarch.design import build_design
    from robarch.geometry import Workcell

    from tests.geometry.conftest import frame_doc

    extra = [
        {"id": "p", "start": [2500, 1100, 0], "end": [2500, 1100, 2000], "section": [100, 100], "method": "clamped", "gripper_type": "PG1500"},
        {"id": "e", "start": [1000, 2000, 1050], "end": [4000, 2000, 1050], "section": [100, 100], "method": "screwed", "gripper_type": "PG1500"},
        {"id": "f", "start": [2500, 1500, 1150], "end": [2500, 2700, 1150], "section": [100, 100], "method": "clamped", "gripper_type": "PG1500"},
        # across e at 60°, ending 300 mm past it on one side (a brace-like lap joint)
        {"id": "g", "start": [3000.0, 2000 - 300 * 3**0.5, 1150], "end": [3600.0, 2000 + 300 * 3**0.5, 1150], "section": [100, 100], "method": "clamped", "gripper_type": "PG1500"},
    ]
    joints = [
        {"earlier": "a", "later": "p", "clamp_type": "CL3"},
        {"earlier": "e", "later": "f", "clamp_type": "CL3"},
        {"earlier": "e", "later": "g", "clamp_type": "CL3"},
    ]
    return Workcell.from_design(build_design(frame_doc(extra, joints), "clamps.json"))


def test_clamp_on_a_sill_lying_on_the_platform_is_diagnosed(small_cell):
    """The clamp's robot interface sits 150 mm below the contact plane (clear of the later beam):
    on a 100 mm beam lying on the platform with the later beam on top it would be under the
    platform, and the failure says so."""
    r = clamp_attach(small_cell, ("a", "c"), np.random.default_rng(0))
    assert not r.ok and r.reason is FailureReason.COLLISION
    assert r.obstacle == "platform" and r.robot_part is not None


def _clamp_penetration(cell, joint, clamp_id, Q):
    """Deepest penetration (mm) of any clamp solid into the joint's two beams over waypoints ``Q``,
    measured box by box with the separating-axis depth (independent of the collision checker)."""
    from robarch.geometry.collision import obb_penetration
    from robarch.geometry.scene import beam_pose

    cm = cell.tool_model(clamp_id)
    ti = cell.model.link_index("tool_interface")
    T = cell.model.fk(np.atleast_2d(Q))[:, ti]
    worst = -np.inf
    for bid in joint:
        B = cell.design.beam(bid)
        TB = beam_pose(B)
        for b in cm.boxes:
            W = T @ b.pose
            k = W.shape[0]
            d = obb_penetration(W[:, :3, 3], W[:, :3, :3], np.repeat(b.extents[None] / 2, k, 0),
                                np.repeat(TB[None, :3, 3], k, 0), np.repeat(TB[None, :3, :3], k, 0),
                                np.repeat(np.asarray(B.extents, float)[None] / 2, k, 0))
            worst = max(worst, float(d.max()))
    return worst


@pytest.mark.parametrize("joint", [("a", "p"), ("e", "f"), ("e", "g")])
def test_clamp_attach_and_detach(clamp_cell, joint):
    from robarch.geometry.motions import polyline_waypoints

    cell = clamp_cell
    at = clamp_attach(cell, joint, np.random.default_rng(0))
    assert at.ok, str(at)
    cid = at.details["clamp"]
    cm = cell.tool_model(cid)
    pl = next(p for p in cell.clamp_placements(joint) if p.side == at.details["side"])
    A = pl.jaw @ cm.attach_in_jaw
    end = cell.model.fk(at.q[-1])[cell.model.link_index("tool_interface")]
    np.testing.assert_allclose(end, A, atol=1e-6)
    de = clamp_detach(cell, joint, np.random.default_rng(0), placement=pl, clamp_id=cid)
    assert de.ok, str(de)
    # detach follows the retreat (off along the later beam, then away from it); attach is its reverse
    retreat = cell.clamp_retreat(pl, tool_model=cm)
    assert len(retreat) == 2
    on = flange_for_interface(cell.kin, A)
    want = polyline_waypoints(on, retreat)
    for traj, poses in ((de, want), (at, want[::-1])):
        np.testing.assert_allclose(cell.kin.flange_pose(traj.q), poses, atol=1e-6)
        assert np.ptp(traj.q[:, :3], axis=0).max() == 0
        assert np.abs(np.diff(traj.q, axis=0)).max() <= 0.15 + 1e-9
    assert de.details["retreat_mm"] == [round(float(d), 1) for _, d in retreat]


@pytest.mark.parametrize("joint", [("a", "p"), ("e", "f"), ("e", "g")])
def test_clamp_detach_never_penetrates_the_joint_beams(clamp_cell, joint):
    """Both beams present: the free end of the detach is collision-free with no contact allowed,
    and no waypoint has a clamp solid inside either beam by more than the tolerance."""
    cell = clamp_cell
    de = clamp_detach(cell, joint, np.random.default_rng(0))
    assert de.ok, str(de)
    cid = de.details["clamp"]
    scene = cell.scene(assembled=cell.earlier_in_order(joint[1]) + (joint[1],), on_robot=[cid])
    strict = CollisionChecker(cell.model, scene, attached=[attach_tool(cid, cell.tool_model(cid))])
    assert strict.check(de.q[-1]) == ()
    assert not strict.colliding(de.q).any()
    assert _clamp_penetration(cell, joint, cid, de.q) <= strict.tolerance
    # at the free end the clamp is clear of both beams by a margin, not just touching
    assert _clamp_penetration(cell, joint, cid, de.q[-1:]) < -5.0


def test_straight_slide_off_an_angled_lap_joint_would_cut_through_the_later_beam(clamp_cell):
    """What the retreat avoids: sliding the clamp straight back along its attachment z at a 60°
    lap joint drives the guide plates through the later beam (the measure above catches it)."""
    from robarch.geometry.motions import polyline_waypoints

    cell = clamp_cell
    joint = ("e", "g")
    de = clamp_detach(cell, joint, np.random.default_rng(0))
    assert de.ok, str(de)
    cid = de.details["clamp"]
    cm = cell.tool_model(cid)
    pl = next(p for p in cell.clamp_placements(joint) if p.side == de.details["side"])
    A = pl.jaw @ cm.attach_in_jaw
    # the clamp's frame moved directly (no robot): penetration of its solids along the straight slide
    straight = polyline_waypoints(A, ((-A[:3, 2], 200.0),))
    from robarch.geometry.collision import obb_penetration
    from robarch.geometry.scene import beam_pose

    B = cell.design.beam("g")
    TB = beam_pose(B)
    depth = max(
        float(obb_penetration((W := T @ b.pose)[None, :3, 3], W[None, :3, :3], b.extents[None] / 2, TB[None, :3, 3], TB[None, :3, :3], np.asarray(B.extents, float)[None] / 2)[0])
        for T in straight for b in cm.boxes
    )
    assert depth > 10.0


def test_trapped_clamp_is_diagnosed(clamp_cell):
    cell = clamp_cell
    joint = ("e", "f")
    pl = cell.clamp_placements(joint)[0]
    cm = cell.tool_model("c1")
    A = pl.jaw @ cm.attach_in_jaw
    # a later element right behind the clamp, across its retreat direction
    behind = A @ pose(None, (0, 0, -150))
    wall = SceneObject("b_late", "beam", "assembled", behind, (box("box", (0, 0, 0), (100, 600, 2000)),))
    r = clamp_detach(cell, joint, np.random.default_rng(0), placement=pl, clamp_id="c1", obstacles=[wall])
    assert not r.ok and r.reason is FailureReason.COLLISION
    assert r.obstacle == "b_late" and r.robot_part is not None


def test_transit_motion_collision_free_and_continuous(small_cell):
    cell = small_cell
    gm = cell.tool_model("g3")
    scene = cell.scene(assembled=["a", "b", "c", "d"], on_robot=["g3"])
    ch = CollisionChecker(cell.model, scene, attached=[attach_tool("g3", gm)])
    q0 = np.array([500, 500, 4000, 0, 0.3, 0.2, 0, 0.6, 0])
    q1 = np.array([4500, 3500, 3000, 2.0, 0.5, 0.0, 0.3, 0.9, -0.5])
    r = transit_motion(cell.kin, ch, q0, q1, np.random.default_rng(0))
    assert r.ok, str(r)
    np.testing.assert_allclose(r.q[0], q0)
    np.testing.assert_allclose(r.q[-1], q1)
    assert not ch.colliding(r.q).any()
    dq = np.abs(np.diff(r.q, axis=0))
    assert dq[:, :3].max() <= 40.0 + 1e-6 and dq[:, 3:].max() <= 0.05 + 1e-9
    # goal in collision is named
    bad = q1.copy()
    bad[2] = 1800.0
    bad[4] = 1.5
    hits = ch.check(bad)
    if hits:
        f = transit_motion(cell.kin, ch, q0, bad, np.random.default_rng(0))
        assert not f.ok and f.reason is FailureReason.COLLISION and f.obstacle is not None
