"""Ways out of a free end (``escape_motion``): a clamp detach that ends under the structure, an approach
that starts inside it. The gantry alone moves (sideways if needed, then up to safe height)."""

from __future__ import annotations

import numpy as np
import pytest

from robarch.geometry import CollisionChecker, SceneObject, attach_tool
from robarch.geometry.motions import (
    ESCAPE_CLEARANCE, FailureReason, clamp_detach, escape_motion, escape_top, structure_top,
)
from robarch.geometry.tools import box
from robarch.geometry.transforms import pose


BUILT = ["a", "b", "c", "d", "e", "f"]


@pytest.fixture(scope="module")
def lap_cell():
    """The small frame plus a raised lap joint: e at 1 m, f across on top of it, clamped."""
    from robarch.design import build_design
    from robarch.geometry import Workcell

    from tests.geometry.conftest import frame_doc

    extra = [
        {"id": "e", "start": [1000, 2000, 1050], "end": [4000, 2000, 1050], "section": [100, 100], "method": "screwed", "gripper_type": "PG1500"},
        {"id": "f", "start": [2500, 1500, 1150], "end": [2500, 2700, 1150], "section": [100, 100], "method": "clamped", "gripper_type": "PG1500"},
    ]
    return Workcell.from_design(build_design(frame_doc(extra, [{"earlier": "e", "later": "f", "clamp_type": "CL3"}]), "lap.json"))


def _detach(cell, obstacles=(), escape=True):
    joint = ("e", "f")
    pl = cell.clamp_placements(joint)[0]
    return clamp_detach(cell, joint, np.random.default_rng(0), placement=pl, clamp_id="c1",
                        assembled=BUILT, obstacles=obstacles, escape=escape)


def _strict(cell, obstacles=()):
    scene = cell.scene(assembled=BUILT, on_robot=["c1"])
    for o in obstacles:
        scene = scene.with_object(o)
    return CollisionChecker(cell.model, scene, attached=[attach_tool("c1", cell.tool_model("c1"))])


def _arm_still(cell, Q):
    arm = list(cell.kin.arm_joints)
    return np.allclose(Q[:, arm], Q[0, arm])


def test_detach_goes_on_up_to_safe_height_with_the_gantry_alone(lap_cell):
    cell = lap_cell
    bare, de = _detach(cell, escape=False), _detach(cell)
    assert bare.ok and de.ok, (str(bare), str(de))
    n = de.details["escape_waypoints"]
    assert de.details["escape_at"] == "end" and n > 0 and len(de.q) == len(bare.q) + n
    assert np.allclose(de.q[: len(bare.q)], bare.q)  # the retreat first, unchanged
    esc = de.q[len(bare.q) - 1:]
    assert _arm_still(cell, esc)
    strict = _strict(cell)
    assert not strict.colliding(de.q).any()
    # the end is above the whole structure (or at the top of the gantry's travel)
    # lowest point of any robot or clamp box: its centre's z less its half extent along world z
    low = min(float(T[2, 3] - np.abs(T[2, :3]) @ (ext / 2)) for _, _, ext, T in strict.robot_world_boxes(de.q[-1]))
    base_z = float(cell.kin.base_pose(de.q[-1][list(cell.kin.gantry_joints)][None])[0, 2, 3])
    assert low >= structure_top(cell) + ESCAPE_CLEARANCE - 1e-6 or base_z >= escape_top(cell.kin) - 1e-6
    assert de.details["escape_mm"][1] > 0


def test_a_roof_over_the_joint_sends_the_escape_sideways(lap_cell):
    cell = lap_cell
    de = _detach(cell)
    end = de.q[len(de.q) - de.details["escape_waypoints"] - 1]  # the retreat's end
    T = cell.model.fk(end)[cell.model.link_index(cell.model.tool_interface)]
    # a 1.2 m wide roof 600 mm above the retreat's end, across the whole cell in y
    roof = SceneObject("roof", "beam", "assembled", pose(None, (T[0, 3], T[1, 3], T[2, 3] + 1200.0)),
                       (box("box", (0, 0, 0), (1200, 12000, 100)),))
    r = _detach(cell, obstacles=[roof])
    assert r.ok, str(r)
    assert r.details["escape_mm"][0] > 0  # sideways first
    assert not _strict(cell, [roof]).colliding(r.q).any()
    plain = escape_motion(cell.kin, _strict(cell, [roof]), end, directions=())
    assert not plain.ok and plain.reason is FailureReason.NO_PATH and plain.obstacle == "roof"


def test_a_free_end_with_no_way_out_is_refused_after_every_free_branch(lap_cell, monkeypatch):
    import robarch.geometry.motions as motions

    calls = []

    def boxed_in(kin, checker, q, **kw):
        calls.append(q)
        return motions.MotionFailure(FailureReason.NO_PATH, "boxed in (test)", "escape", "c1", "lid")

    monkeypatch.setattr(motions, "escape_motion", boxed_in)
    r = _detach(lap_cell)
    assert not r.ok and r.reason is FailureReason.NO_PATH
    assert "no way out" in r.message and "boxed in (test)" in r.message and r.obstacle == "lid"
    assert len(calls) > 1 and r.attempts > 1  # every collision-free branch was asked, not only the first


def test_escape_is_deterministic(lap_cell):
    a, b = _detach(lap_cell), _detach(lap_cell)
    assert np.array_equal(a.q, b.q) and a.details["escape_mm"] == b.details["escape_mm"]


def test_escape_waypoints_are_evenly_spaced_gantry_steps(lap_cell):
    cell = lap_cell
    de = _detach(cell, escape=False)
    sideways = [np.array(v, float) for v in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0))]
    e = escape_motion(cell.kin, _strict(cell), de.q[-1], directions=sideways)
    assert e.ok, str(e)
    g = list(cell.kin.gantry_joints)
    steps = np.linalg.norm(np.diff(e.q[:, g], axis=0), axis=1)
    assert steps.max() <= 100.0 + 1e-6 and _arm_still(cell, e.q)
    assert np.array_equal(e.q[0], de.q[-1])


def _same_result(a, b, *, checks=True):
    assert a.ok == b.ok
    if a.ok:
        assert np.array_equal(a.q, b.q) and a.branch == b.branch and (not checks or a.checks == b.checks)
        assert {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in a.details.items()} == \
               {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in b.details.items()}
    else:
        assert (a.reason, a.message, a.robot_part, a.obstacle) == (b.reason, b.message, b.robot_part, b.obstacle)


def _roof(cell):
    de = _detach(cell)
    end = de.q[len(de.q) - de.details["escape_waypoints"] - 1]
    T = cell.model.fk(end)[cell.model.link_index(cell.model.tool_interface)]
    roof = SceneObject("roof", "beam", "assembled", pose(None, (T[0, 3], T[1, 3], T[2, 3] + 1200.0)),
                       (box("box", (0, 0, 0), (1200, 12000, 100)),))
    lid = SceneObject("lid", "beam", "assembled", pose(None, (T[0, 3], T[1, 3], T[2, 3] + 900.0)),
                      (box("box", (0, 0, 0), (6000, 6000, 100)),))
    return end, roof, lid


@pytest.mark.parametrize("head", [1, 3, 1000])
def test_escape_checks_its_candidates_head_first_with_the_answers_of_checking_each_whole(lap_cell, monkeypatch, head):
    """ESCAPE_HEAD only orders the work (head of every candidate, then the rest of one): any head length
    gives the same escape, or the same failure."""
    import robarch.geometry.motions as motions

    cell = lap_cell
    end, roof, lid = _roof(cell)
    sideways = [np.array(v, float) for v in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0))]
    cases = [((), ()), ((roof,), ()), ((lid,), ()), ((), (roof,)), ((), (lid,))]

    def run():
        out = []
        for obstacles, more in cases:
            prefer = (_strict(cell, more),) if more else ()
            out.append(escape_motion(cell.kin, _strict(cell, obstacles), end, directions=sideways, prefer=prefer,
                                     clear_z=structure_top(cell) + ESCAPE_CLEARANCE))
        return out

    want = run()
    assert want[0].ok and any(not w.ok for w in want) and any(w.ok and w.details["escape_mm"][0] > 0 for w in want)
    monkeypatch.setattr(motions, "ESCAPE_HEAD", head)
    for a, b in zip(want, run()):
        _same_result(a, b, checks=False)  # the counts differ: a head that collides stops the count there


@pytest.mark.parametrize("growth", [1, 3])
def test_a_retreat_takes_the_branch_one_path_at_a_time_would_take(lap_cell, monkeypatch, growth):
    """PATH_BATCH_GROWTH only batches the checks of a path's branches: the same motion, count and failure."""
    import robarch.geometry.motions as motions

    cell = lap_cell
    _, roof, lid = _roof(cell)
    want = [_detach(cell), _detach(cell, obstacles=[roof]), _detach(cell, obstacles=[lid])]
    monkeypatch.setattr(motions, "PATH_BATCH_GROWTH", growth)
    got = [_detach(cell), _detach(cell, obstacles=[roof]), _detach(cell, obstacles=[lid])]
    assert want[0].ok and want[1].ok
    for a, b in zip(want, got):
        _same_result(a, b)
