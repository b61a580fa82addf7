"""Rule-based plans over a design's build order: the paper's flowchart (Fig. 5a)
and the same flowchart with direct clamp transfer (Fig. 5c).

Both return a :class:`robarch.plans.Plan` of the paper's Table 2 actions
(snake case), with PDDL object names (lower case) as arguments, so they can be
written with :func:`robarch.plans.write_sas_plan` and replayed on the E05
domain like any planner's output.
"""

from __future__ import annotations

from robarch.baseline.order import build_order
from robarch.design.model import Beam, Design, Joint, Tool
from robarch.errors import InputError, Problem
from robarch.plans import Action, Plan

#: design assembly method -> Table 2 assemble action
ASSEMBLE_ACTION = {
    "ground_connection": "assemble_beam_by_ground_connection",
    "clamped": "assemble_beam_by_clamping_method",
    "screwed": "assemble_beam_by_screwing_method",
}


def _n(ident: str) -> str:
    return ident.lower()


def _gripper_for(design: Design, beam: Beam) -> Tool:
    for g in design.grippers:
        if g.type == beam.gripper_type:
            return g
    k = [b.id for b in design.beams].index(beam.id)
    raise InputError([Problem(f"beams[{k}].gripper_type",
                              f"expected a gripper of type '{beam.gripper_type}' in tools, found none")], design.source)


def _clamped_joints_into(design: Design, beam: Beam) -> tuple[Joint, ...]:
    if beam.method != "clamped":
        return ()
    return tuple(j for j in design.joints_into(beam.id) if j.clamp_type)


def _pick_gripper(g: Tool) -> Action:
    return Action("pick_gripper_from_storage", (_n(g.id),))


def _place_gripper(g: Tool) -> Action:
    return Action("place_gripper_to_storage", (_n(g.id),))


def _assemble(beam: Beam, g: Tool) -> Action:
    return Action(ASSEMBLE_ACTION[beam.method], (_n(beam.id), _n(g.id), _n(g.type)))


def _attach(c: Tool, j: Joint) -> Action:
    return Action("attach_clamp_to_joint", (_n(c.id), _n(j.earlier), _n(j.later), _n(j.clamp_type or "")))


def _detach(c: Tool, j: Joint) -> Action:
    return Action("detach_clamp_from_joint", (_n(j.earlier), _n(j.later), _n(c.id)))


def _no_clamp(design: Design, beam: Beam, j: Joint) -> InputError:
    return InputError([Problem(f"joints[{list(design.joints).index(j)}].clamp_type",
                               f"expected a free '{j.clamp_type}' clamp for beam '{beam.id}', found none "
                               f"({sum(c.type == j.clamp_type for c in design.clamps)} in tools)")], design.source)


def flowchart_plan(design: Design) -> Plan:
    """The Fig. 5a flowchart, beam by beam in :func:`build_order`.

    Ground connection and screwed beams: pick gripper, assemble, place gripper.
    Clamped beams: for each joint to an earlier beam, pick a clamp of the
    joint's type and attach it; pick gripper, assemble, place gripper; then
    for each joint, detach the clamp and place it to storage.
    """
    beams = {b.id: b for b in design.beams}
    actions: list[Action] = []
    for bid in build_order(design):
        beam = beams[bid]
        g = _gripper_for(design, beam)
        used: list[tuple[Tool, Joint]] = []
        for j in _clamped_joints_into(design, beam):
            free = [c for c in design.clamps if c.type == j.clamp_type and all(c is not u for u, _ in used)]
            if not free:
                raise _no_clamp(design, beam, j)
            used.append((free[0], j))
            actions += [Action("pick_clamp_from_storage", (_n(free[0].id),)), _attach(free[0], j)]
        actions += [_pick_gripper(g), _assemble(beam, g), _place_gripper(g)]
        for c, j in used:
            actions += [_detach(c, j), Action("place_clamp_to_storage", (_n(c.id),))]
    return Plan(tuple(actions))


def transfer_plan(design: Design) -> Plan:
    """The flowchart with direct clamp transfer (Fig. 5c), beam by beam in :func:`build_order`.

    A clamp stays on its joint after the beam is built and moves straight to
    the next joint that needs its type (detach + attach) when no clamp of that
    type is left in storage; clamps go back to storage only at the end. The
    gripper stays on the robot between consecutive beams of the same gripper
    type when no clamp has to move in between. Every clamp used is picked
    from storage once and placed back once.
    """
    beams = {b.id: b for b in design.beams}
    storage = list(design.clamps)  # declaration order
    on_joint: list[tuple[Tool, Joint, bool]] = []  # attach order; bool: its beam is built (clamp free to move)
    held: Tool | None = None
    actions: list[Action] = []
    for bid in build_order(design):
        beam = beams[bid]
        needs = _clamped_joints_into(design, beam)
        if needs and held is not None:
            actions.append(_place_gripper(held))
            held = None
        for j in needs:
            c = next((c for c in storage if c.type == j.clamp_type), None)
            if c is not None:
                storage.remove(c)
                actions += [Action("pick_clamp_from_storage", (_n(c.id),)), _attach(c, j)]
            else:
                k = next((k for k, (c2, _, free) in enumerate(on_joint) if free and c2.type == j.clamp_type), None)
                if k is None:
                    raise _no_clamp(design, beam, j)
                c, old, _ = on_joint.pop(k)
                actions += [_detach(c, old), _attach(c, j)]
            on_joint.append((c, j, False))
        g = _gripper_for(design, beam)
        if held is not None and held.type != beam.gripper_type:
            actions.append(_place_gripper(held))
            held = None
        if held is None:
            actions.append(_pick_gripper(g))
            held = g
        actions.append(_assemble(beam, held))
        on_joint = [(c, j, free or j.later == bid) for c, j, free in on_joint]
    if held is not None:
        actions.append(_place_gripper(held))
    for c, j, _ in on_joint:
        actions += [_detach(c, j), Action("place_clamp_to_storage", (_n(c.id),))]
    return Plan(tuple(actions))
