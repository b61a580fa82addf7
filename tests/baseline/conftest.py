"""Designs for the baseline tests: small ones built as values (no geometry
needed to plan a flowchart), the CantiBox fixtures, and an independent plan
replayer (unified-planning's validator) used as an oracle on generated PDDL."""

from __future__ import annotations

from pathlib import Path

import pytest

from robarch.design.model import Beam, Design, Frame, Joint, Robot, Tool, ToolType

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "fixtures"
BOXES = ("CantiBoxLeft", "CantiBoxMid", "CantiBoxRight")
_F = Frame((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
_TYPES = (
    ToolType("PG1000", "gripper"),
    ToolType("PG1500", "gripper"),
    ToolType("CL3", "clamp", (25.0, 90.0)),
    ToolType("CL3M", "clamp", (90.0, 155.0)),
)


def make_design(beams, joints, tools, order=None, name="T") -> Design:
    """beams: (id, method, gripper type); joints: (earlier, later, clamp type); tools: (id, type)."""
    return Design(
        name=name,
        beams=tuple(Beam(b, _F, 1000.0, (100.0, 100.0), m, g) for b, m, g in beams),
        joints=tuple(Joint(e, lt, c) for e, lt, c in joints),
        tool_types=_TYPES,
        tools=tuple(Tool(i, t, _F) for i, t in tools),
        robot=Robot(),
        pickup_station=_F,
        assembly_order=tuple(order) if order is not None else None,
    )


@pytest.fixture
def chain():
    """Two ground beams, three clamped beams that each need one CL3, one clamp only, a screwed key."""
    return make_design(
        beams=[("a", "ground_connection", "PG1500"), ("b", "ground_connection", "PG1500"),
               ("c", "clamped", "PG1500"), ("d", "clamped", "PG1500"), ("e", "clamped", "PG1000"),
               ("k", "screwed", "PG1000")],
        joints=[("a", "c", "CL3"), ("b", "d", "CL3"), ("c", "e", "CL3"), ("d", "k", None), ("e", "k", None)],
        tools=[("g1", "PG1000"), ("g2", "PG1500"), ("c1", "CL3"), ("c2", "CL3M")],
        order=None,
    )


def cantibox_path(name: str) -> Path:
    return FIXTURES / "designs" / f"{name}.json"


@pytest.fixture(scope="session")
def cantibox():
    """The three CantiBox designs, by name (fixtures/designs)."""
    from robarch.design import load_design

    missing = [n for n in BOXES if not cantibox_path(n).is_file()]
    if missing:
        pytest.skip(f"design fixtures not built yet: {', '.join(missing)}")
    return {n: load_design(cantibox_path(n)) for n in BOXES}


@pytest.fixture(scope="session")
def measured():
    from robarch.baseline import load_durations

    return {n: load_durations(FIXTURES / "durations" / f"{n}.json") for n in BOXES}


def up_replay(domain: str, problem: str, plan) -> tuple[bool, str]:
    """Replay ``plan`` with unified-planning's validator: (valid, its log)."""
    import tempfile

    from unified_planning.engines import SequentialPlanValidator
    from unified_planning.io import PDDLReader
    from unified_planning.plans import ActionInstance, SequentialPlan
    from unified_planning.shortcuts import get_environment

    get_environment().credits_stream = None
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "d.pddl").write_text(domain)
        (Path(tmp) / "p.pddl").write_text(problem)
        task = PDDLReader().parse_problem(str(Path(tmp) / "d.pddl"), str(Path(tmp) / "p.pddl"))
    steps = [ActionInstance(task.action(a.name), [task.object(x) for x in a.args]) for a in plan.actions]
    result = SequentialPlanValidator().validate(task, SequentialPlan(steps))
    return result.status.name == "VALID", "; ".join(m.message for m in result.log_messages or ())
