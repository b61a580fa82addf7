"""Plans against the flowchart baseline, over one or several designs."""

from __future__ import annotations

import re
from collections.abc import Sequence

from robarch.baseline.actionmap import ActionMap
from robarch.baseline.durations import Durations
from robarch.baseline.flowchart import flowchart_plan
from robarch.baseline.pricing import Comparison, Row, price
from robarch.design.model import Design
from robarch.errors import InputError, Problem
from robarch.plans import Plan

BASELINE_LABEL = "Flowchart"


def plan_label(file_name: str, design_name: str, fallback: str) -> str:
    """A row label from a plan file name: the name without its folder, the design's
    name and extensions (``CantiBoxLeft.E06.plan`` -> ``E06``), else ``fallback``."""
    stem = re.split(r"[\\/]", file_name)[-1]
    stem = re.sub(r"\.(plan|sas_plan|json|txt)$", "", stem, flags=re.IGNORECASE)
    stem = re.sub(re.escape(design_name), "", stem, flags=re.IGNORECASE)
    stem = stem.strip("._- ")
    return stem or fallback


def compare(designs: Sequence[Design], durations: Sequence[Durations],
            rows: Sequence[tuple[str, Sequence[tuple[Plan, str]]]] = (), *,
            action_map: ActionMap | None = None, experiment: str | None = None) -> Comparison:
    """Price each row (one plan per design, in design order) and the flowchart baseline.

    ``durations[i]`` prices ``designs[i]``; a row is ``(label, [(plan, source), ...])``.
    """
    if len(durations) != len(designs):
        raise InputError([Problem("--durations", f"expected one durations table per design ({len(designs)}), "
                                                 f"found {len(durations)}")])
    amap = action_map or ActionMap()
    base = Row(BASELINE_LABEL, tuple(price(flowchart_plan(d), d, t, source=f"{d.name} flowchart")
                                     for d, t in zip(designs, durations)))
    out = []
    for label, plans in rows:
        if len(plans) != len(designs):
            raise InputError([Problem("--plan", f"expected one plan per design for row '{label}', found {len(plans)}")])
        parts = tuple(price(p, d, t, action_map=amap, source=s) for (p, s), d, t in zip(plans, designs, durations))
        out.append(Row(label, parts, tuple(s for _, s in plans)))
    return Comparison(tuple(d.name for d in designs), base, tuple(out), experiment)
