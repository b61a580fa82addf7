"""Reading the plan to export: robarch plan JSON (with optional trajectories) or sas_plan text,
and finding its design file."""

from __future__ import annotations

from pathlib import Path

from robarch.errors import InputError, Problem, located
from robarch.export.expand import PlanInput
from robarch.plans import read_sas_plan


def read_plan_input(path: str | Path) -> tuple[PlanInput, dict]:
    """(plan input, raw JSON document or {} for sas_plan text)."""
    from robarch.baseline.planio import parse_plan_json, read_plan_source

    path = Path(path)
    text = read_plan_source(path)
    if not text.lstrip().startswith(("{", "[")):
        return PlanInput(read_sas_plan(text, str(path)), (), {"plan": path.name}), {}
    from robarch.io import parse_json

    data = parse_json(text, str(path))
    if isinstance(data, dict) and "actions" not in data and isinstance(data.get("plan"), list):
        data = {**data, "actions": data["plan"]}  # `robarch plan --json` output
    plan = parse_plan_json(data, str(path))
    raw = data.get("actions", []) if isinstance(data, dict) else data
    trajs = []
    for i, item in enumerate(raw):
        t = item.get("trajectory") if isinstance(item, dict) else None
        if t is not None and not isinstance(t, dict):
            raise InputError([located(f"{path}: actions[{i}].trajectory", "an object (Trajectory.to_dict()) or null", type(t).__name__)])
        trajs.append(t)
    source = {"plan": path.name}
    if isinstance(data, dict):
        for k in ("format", "experiment", "seed", "status", "free_order"):
            if k in data and isinstance(data[k], (str, int, float, bool)):
                source[k] = data[k]
    return PlanInput(plan, tuple(trajs), source), data if isinstance(data, dict) else {}


def find_design(plan_path: str | Path, doc: dict, design: str | None) -> Path:
    """``--design`` if given, else the plan's ``design_file`` (relative to the plan), else
    ``<plan folder>/<design name>.json``."""
    if design:
        return Path(design)
    plan_dir = Path(plan_path).parent
    tried = []
    df = doc.get("design_file")
    if isinstance(df, str) and df:
        p = Path(df) if Path(df).is_absolute() else plan_dir / df
        if p.is_file():
            return p
        tried.append(str(p))
    name = doc.get("design")
    if isinstance(name, str) and name:
        p = plan_dir / f"{name}.json"
        if p.is_file():
            return p
        tried.append(str(p))
    found = f"no design file ({', '.join(tried)} not found)" if tried else "a plan that names no design file"
    raise InputError([located(str(plan_path), "--design DESIGN.json", found)])
