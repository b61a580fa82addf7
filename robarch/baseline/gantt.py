"""Plan timelines as Gantt charts: each plan action a bar over its measured minutes, coloured by group.

* :func:`plan_timeline_chart` — one plan: a row per action group (assemble,
  gripper, clamp), each action a bar from its start to its end minute, beam
  ids on the assemble bars (``robarch plan --chart``).
* :func:`timeline_rows_chart` — several plans one above the other (the
  flowchart baseline and the plans of ``robarch compare --chart --timeline``),
  each a row of coloured segments, its total minutes and the difference to
  the flowchart at its end.

Times come from :func:`action_seconds` (the timing model: each action priced
with the measured durations, composite actions through the action map).
Output is PNG or SVG bytes, deterministic (no dates in the file).
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import dataclass

from robarch.errors import InputError, Problem
from robarch.plans import ACTION_GROUPS, GROUPS, Plan

FORMATS = ("png", "svg")
COLOURS = {"assemble": "#4c72b0", "gripper": "#dd8452", "clamp": "#55a868", "other": "#999999"}


@dataclass(frozen=True, slots=True)
class Bar:
    """One plan action on the timeline: group, start and length in minutes, a short label."""

    group: str
    start: float
    minutes: float
    label: str = ""


def action_seconds(plan: Plan, design, durations, *, action_map=None) -> list[float]:
    """Seconds of each plan action from the measured durations (the same pricing as ``compare``)."""
    from robarch.baseline.pricing import price

    return [price(Plan((a,)), design, durations, action_map=action_map, source=f"step {i + 1}").seconds()
            for i, a in enumerate(plan.actions)]


def bars(plan: Plan, seconds: Sequence[float]) -> list[Bar]:
    """The plan's actions laid end to end (minutes)."""
    out, t = [], 0.0
    for a, s in zip(plan.actions, seconds):
        g = ACTION_GROUPS.get(a.name, "other")
        label = a.args[0] if g == "assemble" and a.args else ""
        out.append(Bar(g, t / 60.0, s / 60.0, label))
        t += s
    return out


def _figure():
    try:
        import matplotlib

        matplotlib.use("Agg", force=True)
        from matplotlib.figure import Figure
    except ImportError:
        raise InputError([Problem("--chart", "expected matplotlib installed (pip install 'robarch[chart]'), found none")]) from None
    return matplotlib, Figure


def _save(matplotlib, fig, fmt: str) -> bytes:
    buf = io.BytesIO()
    with matplotlib.rc_context({"svg.hashsalt": "robarch", "svg.fonttype": "none"}):
        metadata = {"Date": None, "Creator": None} if fmt == "svg" else {"Software": None}
        fig.savefig(buf, format=fmt, metadata=metadata)
    return buf.getvalue()


def _check(fmt: str) -> None:
    if fmt not in FORMATS:
        raise InputError([Problem("--chart", f"expected a .png or .svg file name, found '.{fmt}'")])


def plan_timeline_chart(plan_bars: Sequence[Bar], fmt: str, *, title: str = "") -> bytes:
    """A Gantt chart of one plan: a row per action group, minutes on the x axis."""
    _check(fmt)
    matplotlib, Figure = _figure()
    groups = [g for g in (*GROUPS, "other") if any(b.group == g for b in plan_bars)]
    total = sum(b.minutes for b in plan_bars)
    fig = Figure(figsize=(11, 1.2 + 0.55 * len(groups)), dpi=100)
    ax = fig.add_subplot(1, 1, 1)
    for y, g in enumerate(reversed(groups)):
        mine = [b for b in plan_bars if b.group == g]
        ax.broken_barh([(b.start, b.minutes) for b in mine], (y - 0.35, 0.7), facecolors=COLOURS[g], edgecolor="white", linewidth=0.4)
        for b in mine:
            if b.label and b.minutes > total / 120:
                ax.text(b.start + b.minutes / 2, y, b.label, ha="center", va="center", fontsize=6, color="white")
        n, m = len(mine), sum(b.minutes for b in mine)
        ax.text(total * 1.005, y, f"{n} actions, {m:.1f} min", va="center", fontsize=8)
    ax.set_yticks(range(len(groups)))
    ax.set_yticklabels(list(reversed(groups)))
    ax.set_xlim(0, total * 1.13 if total > 0 else 1)
    ax.set_ylim(-0.6, len(groups) - 0.4)
    ax.set_xlabel("robot time (min, measured durations per action)")
    ax.set_title(title or f"plan timeline: {len(plan_bars)} actions, {total:.1f} min", fontsize=9)
    ax.grid(axis="x", linewidth=0.3)
    fig.tight_layout()
    return _save(matplotlib, fig, fmt)


def timeline_rows_chart(rows: Sequence[tuple[str, Sequence[Bar]]], fmt: str, *, title: str = "",
                        baseline: str | None = "Flowchart") -> bytes:
    """Several plans as rows of coloured segments (minutes), the baseline's total as reference."""
    _check(fmt)
    matplotlib, Figure = _figure()
    totals = {label: sum(b.minutes for b in bs) for label, bs in rows}
    ref = totals.get(baseline) if baseline else None
    longest = max(totals.values(), default=1.0) or 1.0
    fig = Figure(figsize=(11, 1.4 + 0.6 * len(rows)), dpi=100)
    ax = fig.add_subplot(1, 1, 1)
    for y, (label, bs) in enumerate(reversed(list(rows))):
        for g in (*GROUPS, "other"):
            mine = [b for b in bs if b.group == g]
            if mine:
                ax.broken_barh([(b.start, b.minutes) for b in mine], (y - 0.35, 0.7), facecolors=COLOURS[g], linewidth=0)
        text = f"{totals[label]:.1f} min"
        if ref and label != baseline:
            text += f" ({(totals[label] - ref) / ref * 100:+.1f} % vs {baseline.lower()})"
        ax.text(totals[label] + longest * 0.005, y, text, va="center", fontsize=8)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([label for label, _ in reversed(list(rows))])
    ax.set_xlim(0, longest * 1.28)
    ax.set_ylim(-0.6, len(rows) - 0.4)
    ax.set_xlabel("robot time (min, measured durations per action)")
    from matplotlib.patches import Patch

    handles = [Patch(color=COLOURS[g], label=g) for g in GROUPS]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.35), ncol=3, fontsize=8, frameon=False)
    ax.set_title(title or "plan timelines", fontsize=9)
    ax.grid(axis="x", linewidth=0.3)
    fig.tight_layout()
    return _save(matplotlib, fig, fmt)


def comparison_timeline(designs, durations, rows, fmt: str, *, action_map=None) -> bytes:
    """``compare --chart --timeline``: the plans of each row (designs one after the other) and the
    flowchart baseline as timelines; ``rows`` as for :func:`robarch.baseline.compare`."""
    from robarch.baseline.compare import BASELINE_LABEL
    from robarch.baseline.flowchart import flowchart_plan

    def row(plans) -> list[Bar]:
        out, t0 = [], 0.0
        for p, d, table in plans:
            bs = bars(p, action_seconds(p, d, table, action_map=action_map))
            out.extend(Bar(b.group, b.start + t0, b.minutes, b.label) for b in bs)
            t0 += sum(b.minutes for b in bs)
        return out

    lines = [(label, row([(p, d, t) for (p, _), d, t in zip(plans, designs, durations)])) for label, plans in rows]
    lines.append((BASELINE_LABEL, row([(flowchart_plan(d), d, t) for d, t in zip(designs, durations)])))
    names = " + ".join(d.name for d in designs)
    return timeline_rows_chart(lines, fmt, title=f"{names}: plan timelines vs the flowchart baseline (measured durations)",
                               baseline=BASELINE_LABEL)


def plan_chart(plan: Plan, fmt: str, *, design=None, durations=None, costs: dict | None = None, title: str = "") -> bytes:
    """``plan --chart``: one plan's timeline. Seconds per action from ``durations`` (a
    :class:`~robarch.baseline.durations.Durations`, priced on ``design``), else from ``costs`` (action
    name → seconds, ``--costs``), else one minute per action (then the axis counts actions)."""
    if durations is not None and design is not None:
        seconds = action_seconds(plan, design, durations)
        unit = "measured durations"
    elif costs:
        seconds = [float(costs.get(a.name, 0.0)) for a in plan.actions]
        unit = "--costs"
    else:
        seconds = [60.0] * len(plan.actions)
        unit = "unit cost: one minute per action"
    bs = bars(plan, seconds)
    total = sum(b.minutes for b in bs)
    name = f"{design.name} " if design is not None else ""
    head = title or f"{name}plan timeline: {len(bs)} actions, {total:.1f} min ({unit})"
    return plan_timeline_chart(bs, fmt, title=head)
