"""Reading the plan to export: robarch plan JSON (with optional trajectories) or sas_plan text,
and finding its design file."""

from __future__ import annotations

from pathlib import Path

from robarch.errors import InputError, Problem, located
from robarch.export.expand import PlanInput


def read_plan_input(path: str | Path) -> tuple[PlanInput, dict]:
    """(plan input, the plan document as JSON, or {} for sas_plan text), read with the one
    plan reader :func:`robarch.plans.read_plan`."""
    from robarch.plans import read_plan

    path = Path(path)
    doc = read_plan(path)
    if doc.plan is None:
        raise InputError([Problem(str(path), f"expected a plan, found a plan document without one (status {doc.status})")])
    source: dict[str, object] = {"plan": path.name}
    text = path.read_text(encoding="utf-8")
    if not text.lstrip().startswith(("{", "[")):
        return PlanInput(doc.plan, (), source), {}
    data = doc.to_json()
    for k in ("format", "experiment", "status", "free_order"):
        if data.get(k) is not None:
            source[k] = data[k]
    source["seed"] = doc.seed
    motions = tuple(a.extra.get("robot_motions") or () for a in doc.actions or ())
    return (PlanInput(doc.plan, doc.trajectories, source, motions if any(motions) else ()), data)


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
