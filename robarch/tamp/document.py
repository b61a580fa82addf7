"""The plan document (``robarch.plan/1``) shared with compare and export."""

from __future__ import annotations

from robarch.tamp.loop import TampResult

PLAN_FORMAT = "robarch.plan/1"


def plan_document(result: TampResult, *, seed: int) -> dict:
    """The JSON document of a solved run (keys fixed by the plan format)."""
    if result.plan is None:
        raise ValueError("only a solved run has a plan document")
    plan = result.plan
    actions = []
    for i, a in enumerate(plan.actions):
        m = result.trajectory_of(i)
        actions.append({"name": a.name, "args": list(a.args), "trajectory": m.trajectory.to_dict() if m else None})
    counts = plan.counts()
    return {
        "format": PLAN_FORMAT,
        "design": result.design,
        "experiment": result.experiment,
        "free_order": result.free_order,
        "seed": seed,
        "status": result.status.value,
        "cost": plan.cost,
        "actions": actions,
        "counts": {k: counts.get(k, 0) for k in ("assemble", "gripper", "clamp")},
        "statistics": result.statistics.as_dict(),
        "certificate": result.certificate.to_dict() if result.certificate else None,
    }
