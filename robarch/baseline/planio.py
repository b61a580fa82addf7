"""Reading plan files for pricing: sas_plan text or robarch plan JSON."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from robarch.errors import InputError, Problem, located
from robarch.io import parse_json
from robarch.plans import Action, Plan, read_sas_plan


def parse_plan_json(data: Any, source: str = "<plan>") -> Plan:
    """A plan from JSON: ``{"actions": [...]}``, ``robarch plan --json`` output (``{"plan": [...]}``)
    or the bare list, each action either
    ``{"name": ..., "args": [...]}`` or the text ``"(name arg ...)"``; optional ``cost``.
    Names and arguments are lower-cased like sas_plan text."""
    cost = None
    prefix = "actions"
    if isinstance(data, dict):
        if "actions" not in data and isinstance(data.get("plan"), list):  # `robarch plan --json` output
            data = {**data, "actions": data["plan"]}
            prefix = "plan"
        if "actions" not in data:
            raise InputError([located(f"{source}: $", "an object with 'actions' (or 'plan')", "none")], source)
        raw_cost = data.get("cost")
        if raw_cost is not None:
            if isinstance(raw_cost, bool) or not isinstance(raw_cost, (int, float)):
                raise InputError([located(f"{source}: cost", "a number", json.dumps(raw_cost))], source)
            cost = float(raw_cost)
        data = data["actions"]
    else:
        prefix = "$"
    if not isinstance(data, list):
        raise InputError([located(f"{source}: {prefix}", "a list of actions", type(data).__name__)], source)
    actions: list[Action] = []
    problems: list[Problem] = []
    for i, item in enumerate(data):
        where = f"{source}: {prefix}[{i}]"
        if isinstance(item, str):
            try:
                one = read_sas_plan(item, where)
            except InputError as exc:
                problems.extend(Problem(where, p.message) for p in exc.problems)
                continue
            if len(one.actions) != 1:
                problems.append(located(where, "one '(name arg ...)'", repr(item)))
                continue
            actions.append(one.actions[0])
        elif isinstance(item, dict) and isinstance(item.get("name"), str) and item["name"].strip():
            args = item.get("args", [])
            if not isinstance(args, list) or not all(isinstance(a, str) for a in args):
                problems.append(located(f"{where}.args", "a list of object names", json.dumps(args)))
                continue
            actions.append(Action(item["name"].strip().lower(), tuple(a.lower() for a in args)))
        else:
            problems.append(located(where, "'(name arg ...)' or {\"name\": ..., \"args\": [...]}", json.dumps(item)))
    if problems:
        raise InputError(problems, source)
    return Plan(tuple(actions), cost)


def read_plan_text(text: str, source: str = "<plan>") -> Plan:
    """sas_plan text, or JSON when the text starts with ``{`` or ``[``."""
    stripped = text.lstrip()
    if stripped.startswith(("{", "[")):
        return parse_plan_json(parse_json(text, source), source)
    return read_sas_plan(text, source)


def read_plan_source(path: str | Path) -> str:
    """The text of a plan file; a missing or unreadable file is an input error naming it."""
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError([located(str(path), "a plan file", "no such file")]) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError([Problem(str(path), f"cannot read plan file: {exc}")]) from None


def read_plan_file(path: str | Path) -> Plan:
    return read_plan_text(read_plan_source(path), str(path))


def plan_experiment(path: str | Path) -> str | None:
    """The experiment a robarch plan document names (``"experiment": "E06"``), else None."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return None
    if not text.lstrip().startswith("{"):
        return None
    try:
        data = parse_json(text, str(path))
    except InputError:
        return None
    exp = data.get("experiment") if isinstance(data, dict) else None
    return exp.upper() if isinstance(exp, str) and exp.upper() in {"E01", "E02", "E03", "E04", "E05", "E06"} else None
