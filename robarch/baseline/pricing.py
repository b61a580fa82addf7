"""The timing model: a plan's primitive actions priced with measured durations.

Each plan action is expanded through the action map into primitive kinds (the
paper's Table 2 actions); each primitive costs the measured average duration
of its kind; counts and seconds are summed per Table 3 group (assemble,
gripper, clamp). Minutes are reported to 0.1 min per design; a total over
several designs adds the per-design figures as reported (the paper's
"a + b + c"), and the difference to the baseline is computed from the exact
seconds.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from robarch.baseline.actionmap import BY_METHOD, METHOD_KIND, PRIMITIVES, ActionMap
from robarch.baseline.durations import Durations
from robarch.design.model import Design
from robarch.errors import InputError, Problem, located
from robarch.plans import GROUPS, Plan

MINUTE_DIGITS = 1


def minutes(seconds: float) -> float:
    """Seconds as minutes, rounded as reported (0.1 min)."""
    return round(seconds / 60.0, MINUTE_DIGITS)


def _add(values: list[float]) -> float:
    return round(sum(values), MINUTE_DIGITS)


@dataclass(frozen=True, slots=True)
class Priced:
    """One plan on one design: primitive counts and seconds per kind."""

    design: str
    kinds: tuple[tuple[str, int, float], ...]  # (kind, count, seconds each), Table 2 order

    def count(self, group: str | None = None) -> int:
        return sum(n for k, n, _ in self.kinds if group is None or PRIMITIVES[k] == group)

    def seconds(self, group: str | None = None) -> float:
        return sum(n * s for k, n, s in self.kinds if group is None or PRIMITIVES[k] == group)

    def minutes(self, group: str | None = None) -> float:
        return minutes(self.seconds(group))

    def to_json(self) -> dict[str, Any]:
        return {
            "design": self.design,
            "counts": {g: self.count(g) for g in GROUPS},
            "minutes": {g: self.minutes(g) for g in GROUPS},
            "total_minutes": self.minutes(),
            "seconds": {g: round(self.seconds(g), 3) for g in GROUPS},
            "total_seconds": round(self.seconds(), 3),
            "kinds": {k: {"count": n, "seconds_each": s} for k, n, s in self.kinds},
        }


def expand(plan: Plan, design: Design, action_map: ActionMap, *, source: str = "<plan>") -> tuple[str, ...]:
    """The plan's primitive kinds, in order. Unknown names are errors naming the step."""
    methods = {b.id.lower(): b.method for b in design.beams}
    out: list[str] = []
    problems: list[Problem] = []
    for i, a in enumerate(plan.actions, start=1):
        kinds = action_map.kinds(a.name)
        if kinds is None:
            problems.append(located(f"{source}: step {i}",
                                    "a Table 2 action, a built-in composite name or an --action-map entry",
                                    f"'{a.name}'"))
            continue
        for k in kinds:
            if k == BY_METHOD:
                beam = a.args[0].lower() if a.args else None
                if beam not in methods:
                    problems.append(located(f"{source}: step {i}", f"a beam of design {design.name} as first argument of {a}",
                                            repr(beam) if beam else "no argument"))
                    continue
                k = METHOD_KIND[methods[beam]]
            out.append(k)
    if problems:
        raise InputError(problems, source)
    return tuple(out)


def price(plan: Plan, design: Design, durations: Durations, *, action_map: ActionMap | None = None,
          source: str = "<plan>") -> Priced:
    """Count and price ``plan``'s primitive actions on ``design``."""
    kinds = expand(plan, design, action_map or ActionMap(), source=source)
    rows = []
    missing = []
    for k in PRIMITIVES:
        n = kinds.count(k)
        if n == 0:
            continue
        s = durations.seconds(k)
        if s is None:
            missing.append(k)
            continue
        rows.append((k, n, s))
    if missing:
        where = f"{durations.source or '<durations>'}: durations_s"
        raise InputError([located(where, f"seconds for '{k}' (used by {source})", "none") for k in missing],
                         durations.source)
    return Priced(design.name, tuple(rows))


@dataclass(frozen=True, slots=True)
class Row:
    """One plan per design (design order), added up like the paper's columns."""

    label: str
    parts: tuple[Priced, ...]
    sources: tuple[str, ...] = ()

    def count(self, group: str | None = None) -> int:
        return sum(p.count(group) for p in self.parts)

    def seconds(self, group: str | None = None) -> float:
        return sum(p.seconds(group) for p in self.parts)

    def minutes(self, group: str | None = None) -> float:
        """Sum of the per-design minutes as reported."""
        return _add([p.minutes(group) for p in self.parts])

    def difference_percent(self, baseline: "Row") -> float:
        """Time difference to ``baseline`` in percent of the baseline, from exact seconds."""
        return (self.seconds() - baseline.seconds()) / baseline.seconds() * 100.0

    def to_json(self, baseline: "Row | None" = None) -> dict[str, Any]:
        out: dict[str, Any] = {
            "label": self.label,
            "counts": {g: self.count(g) for g in GROUPS},
            "minutes": {g: self.minutes(g) for g in GROUPS},
            "total_minutes": self.minutes(),
            "total_seconds": round(self.seconds(), 3),
        }
        if baseline is not None and baseline is not self:
            out["difference_percent"] = round(self.difference_percent(baseline), 2)
        out["designs"] = [
            {**p.to_json(), **({"plan": s} if s else {})}
            for p, s in zip(self.parts, self.sources or ("",) * len(self.parts))
        ]
        return out


@dataclass(frozen=True, slots=True)
class Comparison:
    """The flowchart baseline row and the plan rows, over the same designs."""

    designs: tuple[str, ...]
    baseline: Row
    rows: tuple[Row, ...]
    experiment: str | None = None

    @property
    def all_rows(self) -> tuple[Row, ...]:
        return (*self.rows, self.baseline)

    def to_json(self) -> dict[str, Any]:
        return {
            "format": "robarch.compare/1",
            "designs": list(self.designs),
            "experiment": self.experiment,
            "units": {"time": "min", "exact": "s"},
            "rows": [r.to_json(self.baseline) for r in self.rows],
            "baseline": self.baseline.to_json(),
        }
