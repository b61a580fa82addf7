"""Small designs where geometry changes the answer (the geometry layer really
reports each block; nothing is hard-coded in the planner)."""

from __future__ import annotations

import numpy as np
import pytest

from robarch.design import build_design


def _frame(x: float) -> dict:
    # 1500 mm apart: a PG1500 docked 700 mm from a stored clamp overlaps it (the process checks the storage)
    return {"origin": [x * 15 / 7, -1500.0, 900.0], "xaxis": [1.0, 0.0, 0.0], "yaxis": [0.0, -1.0, 0.0]}


def _tools(clamps: bool) -> tuple[dict, list]:
    types = {"PG1000": {"kind": "gripper"}, "PG1500": {"kind": "gripper"}}
    tools = [{"id": "g1", "type": "PG1000", "storage": _frame(0)}, {"id": "g2", "type": "PG1500", "storage": _frame(700)}]
    if clamps:
        types["CL3"] = {"kind": "clamp", "angle_range_deg": [25, 90]}
        types["CL3M"] = {"kind": "clamp", "angle_range_deg": [90, 155]}
        tools += [{"id": "c1", "type": "CL3", "storage": _frame(1400)}, {"id": "c2", "type": "CL3", "storage": _frame(2100)}]
    return types, tools


def _beam(bid, start, end, method="ground_connection", gripper="PG1500", section=(100, 100), **kw) -> dict:
    return {"id": bid, "start": list(start), "end": list(end), "section": list(section), "method": method,
            "gripper_type": gripper, **kw}


def blocked_approach_dict() -> dict:
    """(a) Two tall sills, a cross beam on them, and a beam ('under') on the platform right below
    the cross beam: once the cross beam is built, that beam's gripper cannot come down."""
    types, tools = _tools(False)
    return {
        "format": "robarch.design/1", "name": "BlockedApproach", "units": "mm", "tool_types": types, "tools": tools,
        "beams": [
            _beam("b0", (0, 0, 150), (2000, 0, 150), section=(100, 300)),
            _beam("b1", (0, 1500, 150), (2000, 1500, 150), section=(100, 300)),
            _beam("top", (1000, -200, 350), (1000, 1700, 350), method="screwed", assembly_direction=[0, 0, -1]),
            _beam("under", (600, 750, 50), (1400, 750, 50)),
        ],
        "joints": [{"earlier": "b0", "later": "top"}, {"earlier": "b1", "later": "top"}],
    }


def trapped_clamp_dict() -> dict:
    """(b) A clamped cross beam on two raised sills, and a later beam laid where the clamp on the
    first sill sits: that clamp must come off before the later beam goes in."""
    types, tools = _tools(True)
    return {
        "format": "robarch.design/1", "name": "TrappedClamp", "units": "mm", "tool_types": types, "tools": tools,
        "beams": [
            _beam("b0", (0, 0, 400), (2000, 0, 400)),
            _beam("b1", (0, 1500, 400), (2000, 1500, 400)),
            _beam("x", (1000, -40, 500), (1000, 1540, 500), method="clamped", assembly_direction=[0, 0, -1]),
            _beam("y", "Y_START", "Y_END"),
        ],
        "joints": [{"earlier": "b0", "later": "x", "clamp_type": "CL3"}, {"earlier": "b1", "later": "x", "clamp_type": "CL3"}],
        "assembly_order": ["b0", "b1", "x", "y"],
    }


def unreachable_dict() -> dict:
    """(c) The blocked-approach cell plus a beam far outside the gantry's travel."""
    d = blocked_approach_dict()
    d["name"] = "Unreachable"
    d["beams"] = d["beams"][:3] + [_beam("far", (40000, 750, 50), (40800, 750, 50))]
    return d


@pytest.fixture
def rng():
    return np.random.default_rng(0)


@pytest.fixture
def blocked_design():
    return build_design(blocked_approach_dict(), "blocked.json")


@pytest.fixture
def unreachable_design():
    return build_design(unreachable_dict(), "unreachable.json")
