"""A small hand-made design for the generator tests: two sills on the
platform, one clamped cross beam resting on both, and a screwed key on top."""

from __future__ import annotations

import pytest

from robarch.design import build_design


def _frame(x: float) -> dict:
    return {"origin": [x, -1500.0, 900.0], "xaxis": [1.0, 0.0, 0.0], "yaxis": [0.0, -1.0, 0.0]}


def tiny_design_dict() -> dict:
    return {
        "format": "robarch.design/1",
        "name": "Tiny",
        "units": "mm",
        "tool_types": {
            "PG1000": {"kind": "gripper"},
            "PG1500": {"kind": "gripper"},
            "CL3": {"kind": "clamp", "angle_range_deg": [25, 90]},
            "CL3M": {"kind": "clamp", "angle_range_deg": [90, 155]},
        },
        "tools": [
            {"id": "g1", "type": "PG1000", "storage": _frame(0)},
            {"id": "g2", "type": "PG1500", "storage": _frame(700)},
            {"id": "c1", "type": "CL3", "storage": _frame(1400)},
            {"id": "c2", "type": "CL3", "storage": _frame(2100)},
            {"id": "c3", "type": "CL3M", "storage": _frame(2800)},
        ],
        "beams": [
            {"id": "b0", "start": [0, 0, 50], "end": [2000, 0, 50], "section": [100, 100],
             "method": "ground_connection", "gripper_type": "PG1500"},
            {"id": "b1", "start": [0, 1500, 50], "end": [2000, 1500, 50], "section": [100, 100],
             "method": "ground_connection", "gripper_type": "PG1500"},
            {"id": "b2", "start": [1000, -200, 150], "end": [1000, 1700, 150], "section": [100, 100],
             "method": "clamped", "gripper_type": "PG1500", "assembly_direction": [0, 0, -1]},
            {"id": "b3", "start": [1500, 1250, 250], "end": [500, 250, 250], "section": [100, 100],
             "method": "clamped", "gripper_type": "PG1500", "assembly_direction": [0, 0, -1]},
            {"id": "b4", "start": [300, 750, 250], "end": [1500, 750, 250], "section": [100, 100],
             "method": "screwed", "gripper_type": "PG1000"},
        ],
        "joints": [
            {"earlier": "b0", "later": "b2"},
            {"earlier": "b1", "later": "b2"},
            {"earlier": "b2", "later": "b3", "clamp_type": "CL3M"},
            {"earlier": "b2", "later": "b4"},
            {"earlier": "b3", "later": "b4"},
        ],
        "assembly_order": ["b0", "b1", "b2", "b3", "b4"],
    }


@pytest.fixture
def tiny_design():
    return build_design(tiny_design_dict(), "tiny.json")
