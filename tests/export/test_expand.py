"""Expansion of plan actions into robot actions and movements."""

from __future__ import annotations

import re

import numpy as np
import pytest

from robarch.design import build_design
from robarch.export import ExportError, PlanInput, expand
from robarch.plans import read_sas_plan
from tests.export.conftest import mini_doc


def _kinds(program, name):
    return [tuple(m.kind for m in a.movements) for a in program.actions if a.name == name]


def test_robot_actions_follow_the_process(mini_program):
    names = [a.name for a in mini_program.actions]
    assert names[:4] == ["PickGripperFromStorage", "LoadBeam", "PickBeamWithGripper", "BeamPlacementWithoutClamps"]
    assert names[-1] == "ReturnHome"
    assert set(_kinds(mini_program, "PickGripperFromStorage")) == {("free", "linear", "digital_output", "linear")}
    assert set(_kinds(mini_program, "PickBeamWithGripper")) == {
        ("free", "digital_output", "linear", "digital_output", "set_payload", "linear")}
    assert _kinds(mini_program, "BeamPlacementWithClamps") == [("free", "linear", "clamp_jaw", "clamp_sync_linear")]
    # with the geometry's way out: down from safe height, dock, ..., retreat, up to safe height
    assert _kinds(mini_program, "PickClampFromStructure")[0] == (
        "free", "linear", "linear", "digital_output", "clamp_jaw", "digital_output", "linear", "linear")
    assert [a.beam for a in mini_program.actions].count("c") == 16


def test_movement_ids_and_payloads(mini_program):
    ids = [m.id for _, m in mini_program.movements()]
    assert len(ids) == len(set(ids)) == 101
    assert all(re.fullmatch(r"A\d+_M\d+", i) for i in ids)
    pl = [m.payload_kg for _, m in mini_program.movements() if m.kind == "set_payload"]
    assert pl == [pytest.approx(9.2), 0.0] * 3  # 2000 × 100 × 100 mm at 460 kg/m³
    held = next(m for a in mini_program.actions if a.name == "BeamPlacementWithClamps" for m in a.movements if m.kind == "clamp_sync_linear")
    assert held.attached == ("g3", "c")


def test_consecutive_motions_meet(mini_program):
    prev = mini_program.home
    for _, m in mini_program.movements():
        if m.q is not None:
            np.testing.assert_allclose(m.q[0], prev, atol=1e-9)
            prev = m.q[-1]
    np.testing.assert_allclose(prev, mini_program.home)


def test_the_placed_beam_ends_at_its_final_pose(mini_cell, mini_program):
    a = next(a for a in mini_program.actions if a.name == "BeamPlacementWithClamps")
    end = a.movements[-1].q[-1]
    model = mini_cell.model
    grasp = next(g for g in mini_cell.grasps("c"))
    # the held beam's box at the end of the sync move is the beam's final pose for one of its grasps
    T = model.fk(end)[model.link_index("tool_interface")]
    poses = [T @ g.beam_in_tool for g in mini_cell.grasps("c")]
    assert min(np.abs(P - mini_cell.beam_pose("c")).max() for P in poses) < 1e-6
    assert grasp is not None


def test_plan_that_does_not_fit_the_state_names_the_step(mini_cell):
    plan = read_sas_plan("(pick_gripper_from_storage g3)\n(place_clamp_to_storage c1)\n")
    with pytest.raises(ExportError, match=r"plan step 2 \(place_clamp_to_storage c1\): expected CL3 \('c1'\) on the robot, found PG1500 \('g3'\)"):
        expand(mini_cell, PlanInput(plan))


def test_unknown_object_is_refused(mini_cell):
    with pytest.raises(ExportError, match=r"plan step 1 .*: expected a tool of design Mini, found 'g9'"):
        expand(mini_cell, PlanInput(read_sas_plan("(pick_gripper_from_storage g9)\n")))


def test_unreachable_beam_names_step_and_beam():
    from robarch.geometry import Workcell

    doc = mini_doc()
    doc["beams"] = doc["beams"][:1]
    doc["beams"][0]["start"], doc["beams"][0]["end"] = [30000, 1000, 650], [32000, 1000, 650]
    doc["joints"], doc["assembly_order"] = [], ["a"]
    cell = Workcell.from_design(build_design(doc, "far.json"))
    plan = read_sas_plan("(pick_gripper_from_storage g3)\n(assemble_beam_by_ground_connection a g3 pg1500)\n")
    with pytest.raises(ExportError, match=r"plan step 2 \(assemble_beam_by_ground_connection a g3 pg1500\): assemble a: unreachable"):
        expand(cell, PlanInput(plan))


def test_plan_trajectory_is_used_when_given(mini_cell, mini_program):
    from tests.export.conftest import PLAN

    plan = read_sas_plan(PLAN)
    # hand the certified approach of beam a back in as the plan's trajectory: same movement
    a = next(a for a in mini_program.actions if a.name == "BeamPlacementWithoutClamps")
    q = a.movements[1].q
    trajs = [None] * len(plan.actions)
    trajs[1] = {"joint_names": list(mini_cell.model.joint_names), "q": q.tolist(), "details": {"grasp": "+z"}}
    p = expand(mini_cell, PlanInput(plan, tuple(trajs)))
    b = next(x for x in p.actions if x.name == "BeamPlacementWithoutClamps")
    np.testing.assert_allclose(b.movements[1].q, q)
    bad = list(trajs)
    bad[1] = {"joint_names": ["x"], "q": q.tolist()}
    with pytest.raises(ExportError, match="plan step 2 .*expected a trajectory over joints gantry_x"):
        expand(mini_cell, PlanInput(plan, tuple(bad)))


def test_a_plan_trajectorys_way_in_or_out_is_split_off_and_reduced_to_its_corners():
    from robarch.geometry.process import RobotProcess as _Expander

    motion = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]])
    # the escape of a detach: 2 steps sideways, then 3 up, after the motion's last waypoint
    esc = np.array([[2.0, 1, 0], [2, 2, 0], [2, 2, 1], [2, 2, 2], [2, 2, 3]])
    path = np.vstack([motion, esc])
    main, out = _Expander.split_escape(path, {"escape_waypoints": 5, "escape_at": "end"})
    assert np.array_equal(main, motion)
    assert np.array_equal(out, [[2, 0, 0], [2, 2, 0], [2, 2, 3]])  # shared waypoint, corner, end
    # an approach's way in: the same escape reversed in front of it
    path = np.vstack([esc[::-1], motion[::-1]])
    main, way_in = _Expander.split_escape(path, {"escape_waypoints": 5, "escape_at": "start"})
    assert np.array_equal(main, motion[::-1])
    assert np.array_equal(way_in, [[2, 2, 3], [2, 2, 0], [2, 0, 0]])
    # no escape (older plans): unchanged
    main, none = _Expander.split_escape(motion, {"side": 1})
    assert none is None and main is motion
