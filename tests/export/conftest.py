"""A small design and a hand-made plan for the export tests: two sills on
supports and one clamped cross beam held by two CL3 clamps while it is placed."""

from __future__ import annotations

import json

import pytest

from robarch.design import build_design

PLAN = """\
(pick_gripper_from_storage g3)
(assemble_beam_by_ground_connection a g3 pg1500)
(assemble_beam_by_ground_connection b g3 pg1500)
(place_gripper_to_storage g3)
(pick_clamp_from_storage c1)
(attach_clamp_to_joint c1 a c cl3)
(pick_clamp_from_storage c2)
(attach_clamp_to_joint c2 b c cl3)
(pick_gripper_from_storage g3)
(assemble_beam_by_clamping_method c g3 pg1500)
(place_gripper_to_storage g3)
(detach_clamp_from_joint a c c1)
(place_clamp_to_storage c1)
(detach_clamp_from_joint b c c2)
(place_clamp_to_storage c2)
; cost = 15 (unit cost)
"""


def _rack(types):
    return [{"id": tid, "type": tt, "storage": {"origin": [300.0 + 1200.0 * i, -1500.0, 900.0], "xaxis": [1, 0, 0], "yaxis": [0, -1, 0]}}
            for i, (tid, tt) in enumerate(types)]


def mini_doc() -> dict:
    return {
        "format": "robarch.design/1",
        "name": "Mini",
        "units": "mm",
        "robot": {"builtin": "gantry-irb4600"},
        "pickup_station": {"origin": [6500, 2000, 900], "xaxis": [0, 1, 0], "yaxis": [1, 0, 0]},
        "tool_types": {
            "PG1500": {"kind": "gripper"},
            "CL3": {"kind": "clamp", "angle_range_deg": [25, 90]},
        },
        "tools": _rack([("g3", "PG1500"), ("c1", "CL3"), ("c2", "CL3")]),
        "beams": [
            {"id": "a", "start": [1000, 1000, 650], "end": [3000, 1000, 650], "section": [100, 100],
             "method": "ground_connection", "gripper_type": "PG1500", "assembly_direction": [0, 0, -1]},
            {"id": "b", "start": [1000, 2600, 650], "end": [3000, 2600, 650], "section": [100, 100],
             "method": "ground_connection", "gripper_type": "PG1500", "assembly_direction": [0, 0, -1]},
            {"id": "c", "start": [2000, 800, 750], "end": [2000, 2800, 750], "section": [100, 100],
             "method": "clamped", "gripper_type": "PG1500"},
        ],
        "joints": [{"earlier": "a", "later": "c"}, {"earlier": "b", "later": "c"}],
        "assembly_order": ["a", "b", "c"],
    }


@pytest.fixture(scope="session")
def mini_design():
    return build_design(mini_doc(), "mini.json")


@pytest.fixture(scope="session")
def mini_cell(mini_design):
    from robarch.geometry import Workcell

    return Workcell.from_design(mini_design)


@pytest.fixture(scope="session")
def mini_program(mini_cell):
    from robarch.export import PlanInput, expand
    from robarch.plans import read_sas_plan

    return expand(mini_cell, PlanInput(read_sas_plan(PLAN, "mini.plan"), source={"plan": "mini.plan"}))


@pytest.fixture
def mini_files(tmp_path):
    """Write the mini design and plan into tmp_path: returns (design path, plan path)."""
    d = tmp_path / "mini.json"
    d.write_text(json.dumps(mini_doc()))
    p = tmp_path / "mini.plan"
    p.write_text(PLAN)
    return d, p
