"""Plans as values, and their text form (Fast Downward's ``sas_plan``).

A plan is a sequence of ground actions; every planner in robarch (A*, the
TAMP loop, the flowchart baseline) returns this type, and every consumer
(compare, export) reads it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from robarch.errors import InputError, Problem

#: the paper's action groups (Table 3): name -> group
ACTION_GROUPS = {
    "assemble_beam": "assemble",
    "assemble_beam_by_clamping_method": "assemble",
    "assemble_beam_by_screwing_method": "assemble",
    "assemble_beam_by_ground_connection": "assemble",
    "pick_gripper_from_storage": "gripper",
    "place_gripper_to_storage": "gripper",
    "pick_clamp_from_storage": "clamp",
    "place_clamp_to_storage": "clamp",
    "attach_clamp_to_joint": "clamp",
    "detach_clamp_from_joint": "clamp",
}
GROUPS = ("assemble", "gripper", "clamp")


@dataclass(frozen=True, slots=True)
class Action:
    name: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.name, *self.args)) + ")"


@dataclass(frozen=True, slots=True)
class Plan:
    actions: tuple[Action, ...]
    cost: float | None = None

    def __len__(self) -> int:
        return len(self.actions)

    def counts(self) -> dict[str, int]:
        """Actions per group of the paper's Table 3 (assemble, gripper, clamp, other)."""
        out = {g: 0 for g in GROUPS}
        for a in self.actions:
            g = ACTION_GROUPS.get(a.name, "other")
            out[g] = out.get(g, 0) + 1
        return out


def format_cost(cost: float) -> str:
    return str(int(cost)) if float(cost).is_integer() else f"{cost:.6f}".rstrip("0").rstrip(".")


def write_sas_plan(plan: Plan) -> str:
    """One ``(action arg ...)`` per line, ``; cost = N (unit cost|general cost)`` last."""
    lines = [str(a) for a in plan.actions]
    cost = plan.cost if plan.cost is not None else len(plan.actions)
    kind = "unit cost" if plan.cost is None else "general cost"
    lines.append(f"; cost = {format_cost(cost)} ({kind})")
    return "\n".join(lines) + "\n"


_ACTION = re.compile(r"^\(\s*([^\s()]+)((?:\s+[^\s()]+)*)\s*\)$")


def read_sas_plan(text: str, source: str = "<plan>") -> Plan:
    """Parse a plan in sas_plan form: ``(name args)`` per line, ``;`` comments, any case."""
    actions: list[Action] = []
    problems: list[Problem] = []
    cost: float | None = None
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line, _, comment = raw.partition(";")
        m = re.search(r"cost\s*=\s*([0-9.eE+-]+)", comment)
        if m:
            try:
                cost = float(m.group(1))
            except ValueError:
                pass
        stripped = line.strip()
        if not stripped:
            continue
        col = len(line) - len(line.lstrip()) + 1
        match = _ACTION.match(stripped)
        if not match:
            problems.append(Problem(f"{source}:{lineno}:{col}", f"expected '(action arg ...)', found '{stripped}'"))
            continue
        actions.append(Action(match.group(1).lower(), tuple(a.lower() for a in match.group(2).split())))
    if problems:
        raise InputError(problems, source)
    return Plan(tuple(actions), cost)


PLAN_FORMAT = "robarch.plan/1"

#: the one status vocabulary of plan documents and of the command line's exit codes
#: (cli/exitcodes.py): a plan (solved, solved_optimally, stopped_early) or none
STATUSES = ("solved", "solved_optimally", "stopped_early", "unsolvable_proven", "unsolvable_incomplete",
            "time_limit", "memory_limit")
PLAN_STATUSES = frozenset({"solved", "solved_optimally", "stopped_early"})

#: (enum class name, member name) -> document status; search.Status and tamp.TampStatus
_STATUS_OF = {
    ("Status", "SOLVED"): "solved",
    ("Status", "SOLVED_OPTIMALLY"): "solved_optimally",
    ("Status", "UNSOLVABLE"): "unsolvable_proven",  # the search space was exhausted
    ("Status", "TIME_LIMIT"): "time_limit",
    ("Status", "MEMORY_LIMIT"): "memory_limit",
    ("TampStatus", "SOLVED"): "solved",
    ("TampStatus", "UNSOLVABLE"): "unsolvable_incomplete",  # "unsolvable at the sampling budget"
    ("TampStatus", "UNSOLVABLE_PROVEN"): "unsolvable_proven",
    ("TampStatus", "UNSOLVABLE_INCOMPLETE"): "unsolvable_incomplete",
    ("TampStatus", "TIME_LIMIT"): "time_limit",
    ("TampStatus", "INTERRUPTED"): "stopped_early",
}


def status_of(status: object, *, has_plan: bool) -> str:
    """The document status of a planner's status (``robarch.search.Status`` or
    ``robarch.tamp.TampStatus``); a run that ended on a limit or an interrupt with
    a plan in hand is ``stopped_early``."""
    out = _STATUS_OF[(type(status).__name__, getattr(status, "name", ""))]
    if has_plan and out not in PLAN_STATUSES:
        return "stopped_early"
    if not has_plan and out in PLAN_STATUSES:
        raise ValueError(f"status {out!r} without a plan")
    return out


def plan_document(plan: Plan, *, design: str | None, experiment: str | None, status: str, seed: int = 0,
                  free_order: bool = False, design_file: str | None = None, statistics: dict | None = None,
                  trajectories: list | None = None, certificate: dict | None = None, **extra) -> dict:
    """The plan document (``robarch.plan/1``) read by ``compare`` and ``export``.

    ``trajectories`` holds one JSON-ready trajectory (or None) per action;
    ``extra`` keys (planner configuration, task sizes…) follow the fixed ones.
    """
    actions = [
        {"name": a.name, "args": list(a.args), "trajectory": trajectories[i] if trajectories else None}
        for i, a in enumerate(plan.actions)
    ]
    doc = {
        "format": PLAN_FORMAT,
        "design": design,
        "design_file": design_file,
        "experiment": experiment,
        "free_order": free_order,
        "seed": seed,
        "status": status,
        "cost": plan.cost,
        "actions": actions,
        "counts": plan.counts(),
        "statistics": statistics or {},
        "certificate": certificate,
    }
    doc.update(extra)
    return doc
