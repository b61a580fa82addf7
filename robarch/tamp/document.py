"""The plan document (``robarch.plan/1``) shared with compare and export."""

from __future__ import annotations

from robarch.plans import PLAN_FORMAT, plan_document as _document, status_of
from robarch.tamp.loop import TampResult

__all__ = ["PLAN_FORMAT", "plan_document"]


def plan_document(result: TampResult, *, seed: int, design_file: str | None = None) -> dict:
    """The JSON document of a solved run (keys fixed by the plan format)."""
    if result.plan is None:
        raise ValueError("only a solved run has a plan document")
    trajectories = []
    for i in range(len(result.plan.actions)):
        m = result.trajectory_of(i)
        trajectories.append(m.trajectory.to_dict() if m else None)
    return _document(
        result.plan, design=result.design, design_file=design_file, experiment=result.experiment,
        free_order=result.free_order, seed=seed, status=status_of(result.status, has_plan=True),
        statistics=result.statistics.as_dict(), trajectories=trajectories,
        certificate=result.certificate.to_dict() if result.certificate else None,
    )
