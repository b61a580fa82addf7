"""The plan document (``robarch.plan/1``) of a TAMP run: a
:class:`robarch.plans.PlanDocument` with trajectories and the certificate,
the same keys as a symbolic run's document."""

from __future__ import annotations

from typing import Any, Mapping

from robarch.plans import PLAN_FORMAT, SEED_MEANINGS, Configuration, PlanDocument, status_of
from robarch.tamp.loop import TampResult

__all__ = ["PLAN_FORMAT", "plan_document", "tamp_configuration", "tamp_document"]


def tamp_configuration(*, seed: int, search: str = "lazy-gbfs", heuristic: str | None = None,
                       options: Mapping[str, Any] | None = None) -> Configuration:
    """The configuration of a TAMP run: the task search inside the loop, what the seed drives, other options."""
    h = heuristic or "rb"
    return Configuration(planner="tamp", search=search, heuristic=h, seed=seed, seed_meaning=SEED_MEANINGS["tamp"],
                         description=f"tamp[{search}({h}) on sampled motions, lazy collision checks, dense certification, "
                                     f"improvement]", options=dict(options or {}))


def tamp_document(result: TampResult, *, seed: int, design_file: str | None = None, status: str | None = None,
                  stopped: str | None = None, configuration: Configuration | None = None) -> PlanDocument:
    """The document of a TAMP run, solved or not; ``status`` overrides the result's
    (e.g. ``stopped_early`` for the best plan of an interrupted run)."""
    config = configuration or tamp_configuration(seed=seed)
    has_plan = result.plan is not None
    status = status or status_of(result.status, has_plan=has_plan)
    fields = dict(design=result.design, design_file=design_file, experiment=result.experiment,
                  free_order=result.free_order, statistics=result.statistics.as_dict(), stopped=stopped)
    if not has_plan:
        return PlanDocument(status=status, configuration=config,
                            diagnosis=result.diagnosis.to_dict() if result.diagnosis else None, **fields)
    trajectories = []
    for i in range(len(result.plan.actions)):
        m = result.trajectory_of(i)
        trajectories.append(m.trajectory.to_dict() if m else None)
    # the robot process `plan` certified (geometry/process.py), replayed by export: per action (the last one's ends at home)
    motions = result.certificate.robot_motions() if result.certificate is not None and result.certificate.process else ()
    action_extra = [{"robot_motions": m} for m in motions] if motions else None
    return PlanDocument.of_plan(result.plan, status=status, configuration=config, trajectories=trajectories,
                                action_extra=action_extra,
                                certificate=result.certificate.to_dict() if result.certificate else None, **fields)


def plan_document(result: TampResult, *, seed: int, design_file: str | None = None) -> dict:
    """The JSON document of a solved run (:meth:`PlanDocument.to_json`)."""
    if result.plan is None:
        raise ValueError("only a solved run has a plan document")
    return tamp_document(result, seed=seed, design_file=design_file).to_json()
