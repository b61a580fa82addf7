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


# ---------------------------------------------------------------------------
# Before anything is expanded: the plan replays on its design, its trajectories are finite
# ---------------------------------------------------------------------------

_STREAM_OF = {"E03": "E04", "E05": "E06"}


def plan_experiment(plan, declared: str | None = None) -> str:
    """The experiment a plan is replayed on: the one its document declares, else told by its
    actions (E05 names; E03 names with ``assemble_beam``), E04/E06 when an action carries more
    arguments than its symbolic skeleton (the trajectory argument)."""
    from robarch.generate.domains import domain_spec

    if isinstance(declared, str) and declared.upper() in ("E01", "E02", "E03", "E04", "E05", "E06"):
        return declared.upper()
    names = {a.name for a in plan.actions}
    symbolic = "E03" if names and not any(n.startswith("assemble_beam_by_") for n in names) and "assemble_beam" in names else "E05"
    arity = {a.name: len(a.parameters) for a in domain_spec(symbolic).actions}
    if symbolic == "E03" and all(len(a.args) <= 1 for a in plan.actions if a.name == "assemble_beam") \
            and names <= {"assemble_beam"}:
        return "E02"
    if any(a.name in arity and len(a.args) > arity[a.name] for a in plan.actions):
        return _STREAM_OF[symbolic]
    return symbolic


def replay_plan(plan, design, *, declared: str | None = None, free_order: bool = False, source: str = "plan") -> str:
    """Replay ``plan`` on ``design``'s generated domain (its symbolic skeleton for E04/E06, and the
    fixed order for E06 unless ``free_order``) before anything is expanded or written;
    :class:`ExportError` (exit 12) naming the first failing step. Returns the experiment replayed."""
    from robarch.baseline.validation import InvalidPlanError, replay_on_design

    experiment = plan_experiment(plan, declared)
    try:
        replay_on_design(plan, design, experiment, plan_source=source, free_order=free_order)
    except InvalidPlanError as exc:
        where = f"{source}: step {exc.step} {exc.action}" if exc.step else f"{source}: after the last step"
        raise ExportError([Problem(where, f"the plan does not replay on the design's {experiment} problem: {exc.reason}")]) from None
    return experiment


def trajectory_problems(trajectories, *, source: str = "plan") -> list[Problem]:
    """Every non-finite number in the plan's stored trajectories (waypoints, escapes, anything numeric),
    by JSON path; they would otherwise be silently dropped or reach numpy and FCL."""
    from robarch.io import nonfinite_problems

    problems: list[Problem] = []
    for i, t in enumerate(trajectories):
        if t is not None:
            problems.extend(nonfinite_problems(t, prefix=f"{source}: ", root=("actions", i, "trajectory")))
    problems.sort(key=lambda p: p.where)
    return problems
