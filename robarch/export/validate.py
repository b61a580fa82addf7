"""Checks every writer runs before it returns any text.

* finite numbers (waypoints, targets, payloads, waits);
* joint limits of the robot model at every waypoint;
* continuity: each motion starts where the previous one ended (the first at home);
* forward kinematics of each motion's last waypoint ≈ its target frame;
* a fine point (exact stop) before every output, wait and operator step;
* the writer's identifier rules for every name it declares.

All problems are collected and raised together as one
:class:`~robarch.export.model.ExportError`, each located by movement id.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from robarch.errors import Problem
from robarch.export.fmt import IdentifierRule
from robarch.export.model import KINDS, MOTION_KINDS, ExportError, Program

LIMIT_TOL = 1e-6  # mm / rad
CONTINUITY_TOL = 1e-4  # mm / rad
TARGET_POS_TOL = 0.5  # mm
TARGET_ROT_TOL = 1e-3  # rad


def program_problems(program: Program) -> list[Problem]:
    model = program.model
    names = model.joint_names
    ti = model.link_index(model.tool_interface)
    problems: list[Problem] = []
    prev = np.asarray(program.home, dtype=float)
    prev_where = "home"
    prev_fine = True
    if prev.shape != (model.dof,) or not np.all(np.isfinite(prev)):
        problems.append(Problem("home", f"expected {model.dof} finite joint values, found {prev.tolist()}"))
        prev = None
    for action, m in program.movements():
        where = m.id or f"{action.id}_M?"
        if m.kind not in KINDS:
            problems.append(Problem(where, f"expected a movement kind ({', '.join(KINDS)}), found '{m.kind}'"))
        events = (*m.io, *m.io_after)
        for e in events:
            if not np.isfinite(e.value):
                problems.append(Problem(where, f"expected a finite I/O value, found {e.value} for '{e.signal}'"))
        if m.payload_kg is not None and not (np.isfinite(m.payload_kg) and m.payload_kg >= 0):
            problems.append(Problem(where, f"expected a finite payload >= 0 kg, found {m.payload_kg}"))
        if (m.io or m.prompt or (m.kind not in MOTION_KINDS and events)) and not prev_fine:
            problems.append(Problem(where, f"expected a fine point before the output, wait or operator step; {prev_where} ends in a blend zone"))
        if m.kind in MOTION_KINDS and m.q is None:
            problems.append(Problem(where, f"expected joint waypoints for a '{m.kind}' movement, found none"))
            continue
        if m.q is None:
            continue
        q = np.asarray(m.q, dtype=float)
        if q.ndim != 2 or q.shape[1] != model.dof or q.shape[0] < 1:
            problems.append(Problem(where, f"expected waypoints of shape (K, {model.dof}), found {q.shape}"))
            continue
        if not np.all(np.isfinite(q)):
            problems.append(Problem(where, "expected finite joint values, found NaN or infinity"))
            continue
        lo_bad = q < model.lower - LIMIT_TOL
        hi_bad = q > model.upper + LIMIT_TOL
        if lo_bad.any() or hi_bad.any():
            k, j = np.argwhere(lo_bad | hi_bad)[0]
            unit = "mm" if model.joint_prismatic[j] else "rad"
            problems.append(Problem(
                f"{where} waypoint {k}",
                f"expected {names[j]} within [{model.lower[j]:.4f}, {model.upper[j]:.4f}] {unit}, found {q[k, j]:.4f} {unit}"))
        if prev is not None:
            gap = np.abs(q[0] - prev)
            if gap.max() > CONTINUITY_TOL:
                j = int(np.argmax(gap))
                problems.append(Problem(where, f"expected to start where {prev_where} ends, found {names[j]} {gap[j]:.4f} away"))
        if m.target is None or not np.all(np.isfinite(m.target)):
            problems.append(Problem(where, "expected a finite target frame, found none"))
        else:
            T = model.fk(q[-1])[ti]
            dp = float(np.linalg.norm(T[:3, 3] - m.target[:3, 3]))
            c = np.clip((np.trace(T[:3, :3].T @ m.target[:3, :3]) - 1) / 2, -1.0, 1.0)
            da = float(np.arccos(c))
            if dp > TARGET_POS_TOL or da > TARGET_ROT_TOL:
                problems.append(Problem(where, f"expected the last waypoint to reach the target frame (FK), found it {dp:.2f} mm and {np.degrees(da):.3f} deg away"))
        prev = q[-1]
        prev_where = where
        prev_fine = m.end_fine
    return problems


def identifier_problems(names: Iterable[tuple[str, str]], rule: IdentifierRule) -> list[Problem]:
    """``names``: (where, identifier) pairs."""
    out = []
    seen: set[str] = set()
    for where, name in names:
        if name in seen:
            continue
        seen.add(name)
        p = rule.problem(name)
        if p:
            out.append(Problem(where, p))
    return out


def validate(program: Program, *, identifiers: Iterable[tuple[str, str]] = (), rule: IdentifierRule | None = None) -> None:
    problems = program_problems(program)
    if rule is not None:
        problems += identifier_problems(identifiers, rule)
    if problems:
        raise ExportError(problems)
