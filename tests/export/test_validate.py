"""Validation before writing: every writer refuses a program that breaks a rule, naming the movement."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from robarch.export import ExportError, IOEvent
from robarch.export.validate import program_problems
from robarch.export.writers import WRITERS


def _edit(program, movement_id: str, **changes):
    actions = []
    for a in program.actions:
        mvs = tuple(replace(m, **changes) if m.id == movement_id else m for m in a.movements)
        actions.append(replace(a, movements=mvs))
    return replace(program, actions=tuple(actions))


def test_expanded_program_is_valid(mini_program):
    assert program_problems(mini_program) == []


@pytest.mark.parametrize("fmt", ["json", "rapid", "krl", "report"])
def test_joint_limit_violation_is_refused(mini_program, fmt):
    m = mini_program.actions[0].movements[1]
    q = m.q.copy()
    q[3:, 3] = mini_program.model.upper[3] + 0.5  # joint_1 beyond its upper limit
    bad = _edit(mini_program, m.id, q=q, target=mini_program.model.fk(q[-1])[mini_program.model.link_index("tool_interface")])
    with pytest.raises(ExportError, match=r"A0_M1 waypoint 3: expected joint_1 within \[-3\.1416, 3\.1416\] rad, found 3\.6416"):
        WRITERS[fmt](bad)


def test_unreachable_target_is_refused(mini_program):
    m = mini_program.actions[0].movements[1]
    T = m.target.copy()
    T[0, 3] += 5000.0  # the last waypoint no longer reaches it
    bad = _edit(mini_program, m.id, target=T)
    with pytest.raises(ExportError, match=r"A0_M1: expected the last waypoint to reach the target frame \(FK\), found it 5000\.00 mm"):
        WRITERS["rapid"](bad)


def test_discontinuity_is_refused(mini_program):
    m = mini_program.actions[0].movements[3]
    q = m.q.copy()
    q[0, 0] += 10.0
    bad = _edit(mini_program, m.id, q=q)
    with pytest.raises(ExportError, match=r"A0_M3: expected to start where A0_M1 ends, found gantry_x 10\.0000 away"):
        WRITERS["json"](bad)


def test_non_finite_values_are_refused(mini_program):
    m = mini_program.actions[0].movements[1]
    q = m.q.copy()
    q[2, 5] = np.nan
    with pytest.raises(ExportError, match="A0_M1: expected finite joint values"):
        WRITERS["krl"](_edit(mini_program, m.id, q=q))


def test_output_after_a_blend_zone_is_refused(mini_program):
    bad = _edit(mini_program, "A0_M1", end_fine=False)
    with pytest.raises(ExportError, match=r"A0_M2: expected a fine point before the output.*A0_M1 ends in a blend zone"):
        WRITERS["rapid"](bad)


def test_too_long_identifier_is_refused_by_rapid_and_krl_only(mini_program):
    long = "doCl_" + "c" * 30 + "_Touch"
    m = next(m for _, m in mini_program.movements() if m.kind == "clamp_jaw")
    bad = _edit(mini_program, m.id, io=(IOEvent("set", long, 1.0),))
    with pytest.raises(ExportError, match=rf"{m.id}: identifier '{long}' has 41 characters, RAPID allows 32"):
        WRITERS["rapid"](bad)
    with pytest.raises(ExportError, match="KRL allows 24"):
        WRITERS["krl"](bad)
    assert WRITERS["json"](bad)  # JSON has no identifier rule


def test_invalid_identifier_characters_are_refused(mini_program):
    m = next(m for _, m in mini_program.movements() if m.kind == "clamp_jaw")
    bad = _edit(mini_program, m.id, io=(IOEvent("set", "do-clamp", 1.0),))
    with pytest.raises(ExportError, match="'do-clamp' is not a valid RAPID name"):
        WRITERS["rapid"](bad)


def test_all_problems_are_reported_together(mini_program):
    bad = _edit(mini_program, "A0_M1", end_fine=False)
    m = mini_program.actions[2].movements[2]
    T = m.target.copy()
    T[2, 3] += 1.0
    bad = _edit(bad, m.id, target=T)
    with pytest.raises(ExportError) as exc:
        WRITERS["json"](bad)
    assert [p.where for p in exc.value.problems] == ["A0_M2", m.id]
