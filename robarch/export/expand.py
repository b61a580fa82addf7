"""Expansion: plan actions → robot actions → movements, formatted for the writers.

The robot's motions come from the geometry layer's robot process
(:mod:`robarch.geometry.process`): tool pick and place at the rack, beam
pick-up at the station, placements, clamp moves, retracts and the free moves
between them (:mod:`robarch.geometry.transit`). A plan written by ``robarch
plan`` carries every one of them (``actions[i].robot_motions``, certified with
the plan): the process then replays them and nothing is planned here. A plan
without them (sas_plan text, or a plan of the symbolic experiments) has its
motions computed here, the task motions from the plan's trajectories where it
has them.

The process tracks the construction state (assembled beams, clamps on joints,
the tool on the changer, the held beam) and refuses a plan that does not fit
it, naming the plan step (:class:`~robarch.export.model.ExportError`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from robarch.export.blend import BlendOptions
from robarch.export.model import SPEEDS, ZONES, ExportError, IOEvent, Movement, Program, RobotAction
from robarch.plans import Plan

#: timber density for the workpiece mass (kg/m³, glulam GL24h) — the geometry's process uses the same
TIMBER_DENSITY = 460.0


@dataclass(frozen=True, slots=True)
class ExpandOptions:
    seed: int = 0
    n_gantry: int = 12
    transit_iterations: int = 1500
    transit_retries: int = 4
    return_home: bool = True
    #: clamp detaches computed here (plans without trajectories) get the geometry's way out, as the TAMP streams'
    escape: bool = True
    #: replay the plan's recorded robot motions (``robot_motions``) where it has them
    replay: bool = True
    #: mm every motion computed here keeps between non-allowed pairs, along the whole motion (docs/geometry.md)
    clearance: float = 0.0
    #: which corners keep their blend zone (:mod:`robarch.export.blend`): the others are fine points
    blend: BlendOptions = field(default_factory=BlendOptions)


@dataclass(frozen=True, slots=True, eq=False)
class PlanInput:
    """A plan with optional per-action trajectories (``Trajectory.to_dict()`` layout), the robot
    motions ``plan`` recorded per action (``robot_motions``; empty: none) and its metadata."""

    plan: Plan
    trajectories: tuple[Mapping | None, ...] = ()
    source: Mapping[str, object] = field(default_factory=dict)
    robot_motions: tuple[Sequence[Mapping], ...] = ()


def _io(signals) -> tuple[IOEvent, ...]:
    return tuple(IOEvent(s.kind, s.signal, s.value) for s in signals)


def _movement(model, ti: int, m, fine: Mapping[int, tuple[int, ...]]) -> Movement:
    if m.q is None:
        return Movement("", m.kind, m.tag, io=_io(m.io), prompt=m.prompt, attached=m.attached, payload_kg=m.payload_kg)
    q = np.asarray(m.q, dtype=float)
    return Movement("", m.kind, m.tag, q, model.fk(q[-1])[ti], m.speed, ZONES[m.speed], _io(m.io), _io(m.io_after),
                    attached=m.attached, fine=fine.get(id(m), ()))


def _assign_ids_and_beams(actions: list[RobotAction], order: Sequence[str]) -> tuple[RobotAction, ...]:
    """Movement ids A{action}_M{movement}; each action belongs to the next beam assembled at or after it."""
    owner: list[str] = [""] * len(actions)
    nxt = ""
    for i in range(len(actions) - 1, -1, -1):
        a = actions[i]
        if a.name in ("BeamPlacementWithClamps", "BeamPlacementWithoutClamps", "AssembleBeamWithScrewdrivers"):
            nxt = _beam_in(a)
        owner[i] = nxt
    last = next((o for o in reversed(owner) if o), "")
    # trailing actions (after the last placement): the last beam; retract/removal after a placement: that beam
    cur = ""
    out = []
    for i, a in enumerate(actions):
        if a.name in ("BeamPlacementWithClamps", "BeamPlacementWithoutClamps", "AssembleBeamWithScrewdrivers"):
            cur = _beam_in(a)
            b = cur
        elif a.name in ("RetractGripperFromBeam", "OperatorRemoveScrewdriver"):
            b = cur
        else:
            b = owner[i] or last
        mvs = tuple(_with_id(m, f"A{a.index}_M{k}") for k, m in enumerate(a.movements))
        out.append(RobotAction(a.index, a.name, a.tag, b, a.plan_index, a.plan_action, mvs))
    return tuple(out)


def _beam_in(a: RobotAction) -> str:
    tag = a.tag
    s = tag.index("Beam ('") + len("Beam ('")
    return tag[s: tag.index("')", s)]


def _with_id(m: Movement, mid: str) -> Movement:
    return Movement(mid, m.kind, m.tag, m.q, m.target, m.speed, m.zone, m.io, m.io_after, m.prompt, m.attached, m.payload_kg, m.end_fine,
                    m.fine)


def expand(cell, plan_input: PlanInput, *, options: ExpandOptions | None = None) -> Program:
    """Expand a plan on a :class:`~robarch.geometry.Workcell` into a :class:`Program`.

    Raises :class:`ExportError` naming the plan step when the plan does not fit
    the construction state or a motion cannot be found.
    """
    from robarch.export.blend import blend_process
    from robarch.geometry.process import ProcessError, ProcessOptions
    from robarch.geometry.transit import TransitOptions

    opt = options or ExpandOptions()
    popt = ProcessOptions(seed=opt.seed, n_gantry=opt.n_gantry, return_home=opt.return_home, escape=opt.escape,
                          clearance=opt.clearance,
                          transit=TransitOptions(iterations=opt.transit_iterations, retries=opt.transit_retries,
                                                 clearance=opt.clearance))
    plan = plan_input.plan
    recorded = None
    if opt.replay and plan_input.robot_motions:
        recorded = tuple(plan_input.robot_motions) + ((),) * (len(plan.actions) - len(plan_input.robot_motions))
    try:
        proc, fine = blend_process(cell, plan.actions, plan_input.trajectories, options=popt, recorded=recorded,
                                   clearance=opt.clearance, blend=opt.blend)
    except ProcessError as exc:
        raise ExportError(list(exc.problems)) from None
    model = cell.model
    ti = model.link_index(model.tool_interface)
    actions = [RobotAction(k, a.name, a.tag, "", a.plan_index, a.plan_action, tuple(_movement(model, ti, m, fine) for m in a.movements))
               for k, a in enumerate(proc.actions)]
    order = tuple(proc.assembled)
    progs = _assign_ids_and_beams(actions, order)
    home = proc.home if proc.home is not None else np.clip(np.zeros(model.dof), model.lower, model.upper)
    return Program(
        design=cell.design.name,
        robot=model.name,
        model=model,
        kin=cell.kin,
        home=home,
        actions=progs,
        beams=order,
        source={**dict(plan_input.source), "seed": opt.seed},
        payloads={b: round(proc.beam_mass(b), 3) for b in order},
    )


__all__ = ["ExpandOptions", "PlanInput", "SPEEDS", "expand"]
