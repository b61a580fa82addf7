"""Plans as values, their text form (Fast Downward's ``sas_plan``) and the
plan document (``robarch.plan/1``).

A plan is a sequence of ground actions; every planner in robarch (A*, the
TAMP loop, the flowchart baseline) returns this type. :class:`PlanDocument`
is the one file format of a planning run, symbolic or TAMP alike: status,
the configuration that produced it, the plan with optional trajectories, the
certificate and statistics. Every writer builds one and every consumer
(compare, export, batch runs) reads files with :func:`read_plan`.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any, Mapping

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




#: what ``--seed`` means for each kind of run (recorded in every document)
SEED_MEANINGS = {
    "search": "tie-breaking of the symbolic search: 0 keeps the operator order, other values shuffle "
              "successors reproducibly",
    "tamp": "the motion samplers' random generator (the task searches inside the loop use seed 0)",
    "export": "the sampling of the movements the plan does not carry (free moves)",
}

#: statuses written by robarch 0.1.0, read as today's
_LEGACY_STATUSES = {"unsolvable": "unsolvable_proven", "time limit reached": "time_limit",
                    "unsolvable at the sampling budget": "unsolvable_incomplete", "proven unsolvable": "unsolvable_proven",
                    "solved optimally": "solved_optimally", "memory limit reached": "memory_limit"}


@dataclass(frozen=True, slots=True)
class Configuration:
    """How a plan was produced.

    ``planner``: "search" (robarch.search.solve) or "tamp" (the TAMP loop);
    ``description``: the planner's own one-line summary (e.g.
    ``lazy-gbfs(rb, preferred)+ae+reloc+pngs(250)``); ``options``: every other
    option of the run (costs file, timeout, free order, …), JSON values."""

    planner: str
    search: str | None = None
    heuristic: str | None = None
    weight: float | None = None
    optimal: bool = False
    anytime: bool = False
    seed: int = 0
    seed_meaning: str = ""
    description: str = ""
    options: Mapping[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict:
        return {f.name: (dict(getattr(self, f.name)) if f.name == "options" else getattr(self, f.name))
                for f in fields(self)}


@dataclass(frozen=True, slots=True)
class PlannedAction:
    """One step of a plan document: the ground action, its trajectory
    (``Trajectory.to_dict()``, TAMP plans) and any further per-action data
    (``extra``, e.g. the robot process motions of a certified plan)."""

    name: str
    args: tuple[str, ...] = ()
    trajectory: Mapping[str, Any] | None = None
    extra: Mapping[str, Any] = field(default_factory=dict)

    @property
    def action(self) -> Action:
        return Action(self.name, self.args)


#: keys a document always has, in the order they are written
DOCUMENT_KEYS = ("format", "status", "stopped", "design", "design_file", "experiment", "free_order", "domain", "problem",
                 "configuration", "cost", "unit_cost", "length", "counts", "actions", "certificate", "diagnosis", "statistics")


@dataclass(frozen=True, slots=True)
class PlanDocument:
    """A planning run as a file (``robarch.plan/1``); ``actions`` is None when
    the run found no plan (its ``diagnosis`` says why, for TAMP). ``cost`` is
    the plan's cost (its length when ``unit_cost``).

    ``stopped`` says what ended a ``stopped_early`` run ("SIGINT", "SIGTERM",
    "timeout"); ``extra`` keeps keys this version does not know, so a
    document written by a newer robarch (or with fields another tool added)
    survives a read and a write."""

    status: str
    configuration: Configuration
    actions: tuple[PlannedAction, ...] | None = None
    cost: float | None = None
    unit_cost: bool = False
    design: str | None = None
    design_file: str | None = None
    experiment: str | None = None
    free_order: bool = False
    domain: str | None = None
    problem: str | None = None
    stopped: str | None = None
    certificate: Mapping[str, Any] | None = None
    diagnosis: Mapping[str, Any] | None = None
    statistics: Mapping[str, Any] = field(default_factory=dict)
    extra: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"unknown status {self.status!r}; expected one of {', '.join(STATUSES)}")
        if (self.actions is not None) != (self.status in PLAN_STATUSES):
            raise ValueError(f"status {self.status!r} {'needs' if self.actions is None else 'has no'} plan")
        if self.actions is not None and self.cost is None:
            raise ValueError("a plan document needs the plan's cost")

    # -- values ---------------------------------------------------------------------------------
    @property
    def plan(self) -> Plan | None:
        if self.actions is None:
            return None
        return Plan(tuple(a.action for a in self.actions), None if self.unit_cost else self.cost)

    @property
    def trajectories(self) -> tuple[Mapping[str, Any] | None, ...]:
        return tuple(a.trajectory for a in self.actions or ())

    @property
    def seed(self) -> int:
        return self.configuration.seed

    def with_status(self, status: str, *, stopped: str | None = None) -> "PlanDocument":
        return replace(self, status=status, stopped=stopped)

    @classmethod
    def of_plan(cls, plan: Plan, *, status: str, configuration: Configuration,
                trajectories: list | tuple | None = None, action_extra: list | tuple | None = None,
                **fields_: Any) -> "PlanDocument":
        """A document for ``plan``; ``trajectories``/``action_extra``: one entry (or None) per action."""
        acts = tuple(PlannedAction(a.name, a.args, trajectories[i] if trajectories else None,
                                   dict(action_extra[i] or {}) if action_extra else {})
                     for i, a in enumerate(plan.actions))
        cost = float(plan.cost) if plan.cost is not None else float(len(plan))
        return cls(status=status, configuration=configuration, actions=acts, cost=cost, unit_cost=plan.cost is None,
                   **fields_)

    # -- JSON ----------------------------------------------------------------------------------
    def to_json(self) -> dict:
        """The JSON-ready document; keys in :data:`DOCUMENT_KEYS` order, then ``extra``."""
        plan = self.plan
        doc = {
            "format": PLAN_FORMAT,
            "status": self.status,
            "stopped": self.stopped,
            "design": self.design,
            "design_file": self.design_file,
            "experiment": self.experiment,
            "free_order": self.free_order,
            "domain": self.domain,
            "problem": self.problem,
            "configuration": self.configuration.to_json(),
            "cost": self.cost,
            "unit_cost": self.unit_cost,
            "length": None if plan is None else len(plan),
            "counts": None if plan is None else plan.counts(),
            "actions": None if self.actions is None else [
                {"name": a.name, "args": list(a.args), "trajectory": a.trajectory, **a.extra} for a in self.actions],
            "certificate": self.certificate,
            "diagnosis": self.diagnosis,
            "statistics": dict(self.statistics),
        }
        for k, v in self.extra.items():
            doc.setdefault(k, v)
        return doc

    def dumps(self, indent: int | None = 1) -> str:
        return json.dumps(self.to_json(), indent=indent) + "\n"

    @classmethod
    def from_json(cls, data: Any, source: str = "<plan>") -> "PlanDocument":
        """Read a document (the parsed JSON of a ``robarch.plan/1`` file); every
        problem is located as ``source: json.path`` (an :class:`InputError`)."""
        return _document_from_json(data, source)


def _document_from_json(data: Any, source: str) -> PlanDocument:
    from robarch.generate.domains import EXPERIMENTS

    problems: list[Problem] = []

    def bad(path: str, expected: str, found: Any) -> None:
        problems.append(Problem(f"{source}: {path}", f"expected {expected}, found {json.dumps(found)[:80]}"))

    if not isinstance(data, dict):
        raise InputError([Problem(f"{source}: $", f"expected a robarch.plan/1 object, found {type(data).__name__}")], source)
    fmt = data.get("format", PLAN_FORMAT)
    if fmt != PLAN_FORMAT:
        bad("format", f"'{PLAN_FORMAT}'", fmt)
    raw_actions = data.get("actions")
    key = "actions"  # where the list stands: problems name that key
    if raw_actions is None and isinstance(data.get("plan"), list):  # robarch 0.1.0 `plan --json` without a plan list
        raw_actions, key = data["plan"], "plan"
    actions: list[PlannedAction] | None = None
    if raw_actions is not None:
        actions = []
        if not isinstance(raw_actions, list):
            bad("actions", "a list of actions or null", raw_actions)
            raw_actions = []
        for i, item in enumerate(raw_actions):
            where = f"{key}[{i}]"
            if isinstance(item, str):
                try:
                    one = read_sas_plan(item, f"{source}: {where}")
                except InputError as exc:
                    problems.extend(exc.problems)
                    continue
                if len(one.actions) != 1:
                    bad(where, "one '(name arg ...)'", item)
                    continue
                actions.append(PlannedAction(one.actions[0].name, one.actions[0].args))
                continue
            if not isinstance(item, dict) or not isinstance(item.get("name"), str) or not item["name"].strip():
                bad(where, "{\"name\": ..., \"args\": [...]} or '(name arg ...)'", item)
                continue
            args = item.get("args", [])
            if not isinstance(args, list) or not all(isinstance(a, str) for a in args):
                bad(f"{where}.args", "a list of object names", args)
                continue
            traj = item.get("trajectory")
            if traj is not None and not isinstance(traj, dict):
                bad(f"{where}.trajectory", "an object (Trajectory.to_dict()) or null", traj)
                continue
            extra = {k: v for k, v in item.items() if k not in ("name", "args", "trajectory")}
            actions.append(PlannedAction(item["name"].strip().lower(), tuple(a.lower() for a in args), traj, extra))
    status = data.get("status", "solved" if actions is not None else None)
    status = _LEGACY_STATUSES.get(status, status) if isinstance(status, str) else status
    if status not in STATUSES:
        bad("status", f"one of {', '.join(STATUSES)}", status)
    elif (actions is not None) != (status in PLAN_STATUSES):
        bad("status", "a status with a plan" if actions is not None else "a status without a plan (or a list of actions)",
            status)
    experiment = data.get("experiment")
    if experiment is not None:
        if not isinstance(experiment, str) or experiment.upper() not in EXPERIMENTS:
            bad("experiment", f"one of {', '.join(EXPERIMENTS)} or null", experiment)
        else:
            experiment = experiment.upper()
    free_order = data.get("free_order", False)
    if not isinstance(free_order, bool):
        bad("free_order", "true or false", free_order)
    elif free_order and experiment not in (None, "E06"):
        bad("free_order", f"false for {experiment} (only E06 has a free order)", free_order)
    cost = data.get("cost")
    if cost is not None and (isinstance(cost, bool) or not isinstance(cost, (int, float))):
        bad("cost", "a number or null", cost)
        cost = None
    unit_cost = data.get("unit_cost", cost is None)
    if not isinstance(unit_cost, bool):
        bad("unit_cost", "true or false", unit_cost)
        unit_cost = False
    if actions is not None and cost is None:  # robarch 0.1.0 wrote null for unit costs
        cost, unit_cost = len(actions), True
    text: dict[str, str | None] = {}
    for key in ("design", "design_file", "domain", "problem", "stopped"):
        v = data.get(key)
        if v is not None and not isinstance(v, str):
            bad(key, "a string or null", v)
        text[key] = v if isinstance(v, str) else None
    for key in ("certificate", "diagnosis"):
        v = data.get(key)
        if v is not None and not isinstance(v, dict):
            bad(key, "an object or null", v)
    stats = data.get("statistics", {})
    if not isinstance(stats, dict):
        bad("statistics", "an object", stats)
    config = _configuration_from_json(data, bad)
    if problems:
        raise InputError(problems, source)
    known = set(DOCUMENT_KEYS) | {"plan", "seed"}
    return PlanDocument(
        status=status, configuration=config, actions=None if actions is None else tuple(actions),
        cost=None if cost is None else float(cost), unit_cost=unit_cost, experiment=experiment, free_order=free_order,
        certificate=data.get("certificate"), diagnosis=data.get("diagnosis"), statistics=stats,
        extra={k: v for k, v in data.items() if k not in known}, **text)


def _configuration_from_json(data: dict, bad) -> Configuration:
    raw = data.get("configuration")
    seed = data.get("seed", 0)
    if isinstance(raw, str) or raw is None:  # robarch 0.1.0: a description string (symbolic) or nothing (TAMP)
        if isinstance(seed, bool) or not isinstance(seed, int):
            bad("seed", "an integer", seed)
            seed = 0
        planner = "tamp" if data.get("experiment") in ("E04", "E06") else "search"
        return Configuration(planner=planner, seed=seed, seed_meaning=SEED_MEANINGS[planner], description=raw or "")
    if not isinstance(raw, dict):
        bad("configuration", "an object", raw)
        return Configuration(planner="search")
    kinds = {"planner": str, "search": (str, type(None)), "heuristic": (str, type(None)),
             "weight": (int, float, type(None)), "optimal": bool, "anytime": bool, "seed": int, "seed_meaning": str,
             "description": str, "options": dict}
    values: dict[str, Any] = {}
    for key, kind in kinds.items():
        if key not in raw:
            continue
        v = raw[key]
        if not isinstance(v, kind) or (kind in (int, (int, float, type(None))) and isinstance(v, bool)):
            bad(f"configuration.{key}", kind.__name__ if isinstance(kind, type) else "a value of the right type", v)
            continue
        values[key] = v
    if values.get("planner") not in ("search", "tamp"):
        bad("configuration.planner", "'search' or 'tamp'", raw.get("planner"))
        values["planner"] = "search"
    return Configuration(**values)


def read_plan_text(text: str, source: str = "<plan>") -> PlanDocument:
    """Any plan file robarch reads: a ``robarch.plan/1`` document, a bare JSON
    list of actions, or sas_plan text (read as a solved plan with no metadata)."""
    stripped = text.lstrip()
    if stripped.startswith(("{", "[")):
        from robarch.io import parse_json

        data = parse_json(text, source)
        if isinstance(data, list):
            data = {"actions": data}
        return PlanDocument.from_json(data, source)
    plan = read_sas_plan(text, source)
    config = Configuration(planner="search", description="sas_plan text")
    return PlanDocument.of_plan(plan, status="solved", configuration=config)


def read_plan(path: str | Path) -> PlanDocument:
    """The one reader of plan files (compare, export, batch runs): :func:`read_plan_text` on the file."""
    from robarch.io import read_text

    return read_plan_text(read_text(path, what="plan file"), str(path))
