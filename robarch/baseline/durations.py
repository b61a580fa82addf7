"""Measured action durations: the timing model's input.

A durations file (``robarch.durations/1``) gives the average execution time in
seconds of each plan action kind, measured on the robot, and optionally of
the finer robot actions they are made of::

    {"format": "robarch.durations/1", "design": "CantiBoxLeft", "units": "s",
     "durations_s": {"pick_gripper_from_storage": 115.67, ...},
     "robot_actions_s": {"PickGripperFromStorageAction": 115.67, ...}}
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from robarch.errors import InputError, Problem, located
from robarch.io import read_json

FORMAT = "robarch.durations/1"
_KEYS = {"format", "design", "units", "description", "durations_s", "robot_actions_s"}


@dataclass(frozen=True, slots=True)
class Durations:
    """Seconds per action kind (``per_action``) and per robot action, as sorted pairs."""

    per_action: tuple[tuple[str, float], ...]
    robot_actions: tuple[tuple[str, float], ...] = ()
    design: str | None = None
    source: str | None = field(default=None, compare=False)

    def seconds(self, kind: str) -> float | None:
        for k, v in self.per_action:
            if k == kind:
                return v
        return None

    def as_dict(self) -> dict[str, float]:
        return dict(self.per_action)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"format": FORMAT}
        if self.design is not None:
            out["design"] = self.design
        out["units"] = "s"
        out["durations_s"] = dict(self.per_action)
        if self.robot_actions:
            out["robot_actions_s"] = dict(self.robot_actions)
        return out


def _table(data: Any, key: str, problems: list[Problem]) -> tuple[tuple[str, float], ...]:
    if not isinstance(data, dict):
        problems.append(located(key, "an object of action name -> seconds", type(data).__name__))
        return ()
    out = []
    for name, v in data.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
            problems.append(located(f"{key}.{name}", "a number of seconds >= 0", json.dumps(v)))
            continue
        out.append((str(name), float(v)))
    return tuple(sorted(out))


def parse_durations(data: Any, source: str = "<durations>") -> Durations:
    """Build :class:`Durations` from a parsed document; every problem is reported with its JSON path."""
    if not isinstance(data, dict):
        raise InputError([located("$", "a JSON object", type(data).__name__)], source)
    problems: list[Problem] = []
    if data.get("format") != FORMAT:
        problems.append(located("format", f"'{FORMAT}'", json.dumps(data.get("format"))))
    for k in sorted(set(data) - _KEYS):
        problems.append(Problem(k, f"unknown key (expected one of {', '.join(sorted(_KEYS))})"))
    if data.get("units", "s") != "s":
        problems.append(located("units", "'s'", json.dumps(data.get("units"))))
    design = data.get("design")
    if design is not None and not isinstance(design, str):
        problems.append(located("design", "a design name", json.dumps(design)))
        design = None
    if "durations_s" not in data:
        problems.append(located("durations_s", "an object of action name -> seconds", "nothing"))
        per_action: tuple[tuple[str, float], ...] = ()
    else:
        per_action = _table(data["durations_s"], "durations_s", problems)
    robot = _table(data["robot_actions_s"], "robot_actions_s", problems) if "robot_actions_s" in data else ()
    if problems:
        raise InputError([Problem(f"{source}: {p.where}", p.message, p.severity) for p in problems], source)
    return Durations(per_action, robot, design, source)


def load_durations(path: str | Path) -> Durations:
    """Read and check a durations file."""
    path = Path(path)
    return parse_durations(read_json(path, what="durations file"), str(path))
