"""Small designs for the geometry tests (the CantiBox fixtures are tested separately)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from robarch.design import build_design
from robarch.geometry import Workcell

TOOL_TYPES = {
    "PG500": {"kind": "gripper"},
    "PG1000": {"kind": "gripper"},
    "PG1500": {"kind": "gripper"},
    "CL3": {"kind": "clamp", "angle_range_deg": [25, 90]},
    "CL3M": {"kind": "clamp", "angle_range_deg": [90, 155]},
    "SL1": {"kind": "screwdriver"},
}


def compas_fab_urdf(name: str) -> Path:
    """A URDF of compas_fab's robot library (``abb_irb4600_40_255``, ``rfl``, …); skips without compas_fab."""
    fab = pytest.importorskip("compas_fab", reason="compas_fab is a test extra (its robot library ships the URDFs)")
    path = Path(fab.__file__).parent / "data" / "robot_library" / name / "urdf" / "robot_description.urdf"
    if not path.is_file():
        pytest.skip(f"compas_fab has no {name} model")
    return path


def rack(types: list[tuple[str, str]]) -> list[dict]:
    """Tools in a row at y = -1500, z = 900, z axis down (changer docks from above)."""
    return [
        {"id": tid, "type": tt, "storage": {"origin": [300.0 + 700.0 * i, -1500.0, 900.0], "xaxis": [1, 0, 0], "yaxis": [0, -1, 0]}}
        for i, (tid, tt) in enumerate(types)
    ]


def frame_doc(extra_beams: list[dict] | None = None, extra_joints: list[dict] | None = None) -> dict:
    """Two ground beams along x, two clamped beams across them on top (90° lap joints)."""
    beams = [
        {"id": "a", "start": [1000, 1000, 50], "end": [4000, 1000, 50], "section": [100, 100], "method": "ground_connection", "gripper_type": "PG1500", "assembly_direction": [0, 0, -1]},
        {"id": "b", "start": [1000, 3000, 50], "end": [4000, 3000, 50], "section": [100, 100], "method": "ground_connection", "gripper_type": "PG1500", "assembly_direction": [0, 0, -1]},
        {"id": "c", "start": [1500, 800, 150], "end": [1500, 3200, 150], "section": [100, 100], "method": "clamped", "gripper_type": "PG1500"},
        {"id": "d", "start": [3500, 800, 150], "end": [3500, 3200, 150], "section": [100, 100], "method": "clamped", "gripper_type": "PG1000"},
    ] + (extra_beams or [])
    joints = [
        {"earlier": "a", "later": "c"}, {"earlier": "b", "later": "c"},
        {"earlier": "a", "later": "d"}, {"earlier": "b", "later": "d"},
    ] + (extra_joints or [])
    return {
        "format": "robarch.design/1",
        "name": "SmallFrame",
        "units": "mm",
        "robot": {"builtin": "gantry-irb4600"},
        "pickup_station": {"origin": [8500, 3000, 900], "xaxis": [0, 1, 0], "yaxis": [1, 0, 0]},
        "tool_types": TOOL_TYPES,
        "tools": rack([("g1", "PG500"), ("g2", "PG1000"), ("g3", "PG1500"), ("c1", "CL3"), ("c2", "CL3"), ("c3", "CL3M"), ("c4", "CL3M")]),
        "beams": beams,
        "joints": joints,
        "assembly_order": [b["id"] for b in beams],
    }


@pytest.fixture(scope="session")
def small_design():
    return build_design(frame_doc(), "small.json")


@pytest.fixture(scope="session")
def small_cell(small_design):
    return Workcell.from_design(small_design)


@pytest.fixture
def design_file(tmp_path):
    """Write a design document into tmp_path and return the path."""

    def write(doc: dict, name: str = "design.json"):
        p = tmp_path / name
        p.write_text(json.dumps(doc))
        return p

    return write


def gantry_q(m, **joints):
    """A configuration of the built-in robot ``m``: every joint at 0 (clipped to its limits), the gantry
    lifted to z = 4000 mm, then the named joints set."""
    q = np.clip(np.zeros(m.dof), m.lower, m.upper)
    q[list(m.joint_names).index("gantry_z")] = 4000.0
    for name, v in joints.items():
        q[list(m.joint_names).index(name)] = v
    return q
