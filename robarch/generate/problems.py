"""PDDL problems and stream files from a design."""

from __future__ import annotations

import re

from robarch.design.model import Design
from robarch.errors import InputError, Problem
from robarch.generate.domains import EXPERIMENTS, TITLES, domain_name

_NAME = re.compile(r"^[a-z][a-z0-9_-]*$")


def _since(experiment: str, first: str) -> bool:
    """Whether ``experiment`` includes what ``first`` introduced (the experiments are incremental)."""
    return EXPERIMENTS.index(experiment) >= EXPERIMENTS.index(first)


def pddl_name(ident: str) -> str:
    """PDDL is case-insensitive: robarch writes every name in lower case."""
    return ident.lower()


def check_names(design: Design) -> None:
    """Every object name must be a PDDL name and unique after lower-casing."""
    seen: dict[str, str] = {}
    problems = []
    groups = [("beams", [b.id for b in design.beams]), ("tools", [t.id for t in design.tools]),
              ("tool_types", [t.id for t in design.tool_types])]
    for where, ids in groups:
        for i, ident in enumerate(ids):
            name = pddl_name(ident)
            path = f"{where}.{ident}" if where == "tool_types" else f"{where}[{i}].id"
            if not _NAME.match(name):
                problems.append(Problem(path, f"expected a PDDL name (letter, then letters, digits, _ or -), found '{ident}'"))
            elif name in seen:
                problems.append(Problem(path, f"'{ident}' is the same PDDL name as {seen[name]} (names ignore case)"))
            else:
                seen[name] = path
    if problems:
        raise InputError(problems, design.source)


def _objects(design: Design, experiment: str) -> list[tuple[list[str], str]]:
    n = pddl_name
    groups = [([n(b.id) for b in design.beams], "element")]
    if _since(experiment, "E03"):
        used = sorted({b.gripper_type for b in design.beams} | {t.type for t in design.grippers})
        groups.append(([n(g.id) for g in design.grippers], "gripper"))
        groups.append(([n(t) for t in used], "gripper_type"))
    if _since(experiment, "E05"):
        ctypes = [t.id for t in design.tool_types if t.kind == "clamp"]
        groups.append(([n(c.id) for c in design.clamps], "clamp"))
        groups.append(([n(t) for t in ctypes], "clamp_type"))
    return [(names, typ) for names, typ in groups if names]


def _init(design: Design, experiment: str, *, free_order: bool) -> list[str]:
    n = pddl_name
    facts: list[str] = []
    facts += [f"(beam_at_storage {n(b.id)})" for b in design.beams]
    if experiment in ("E04", "E06"):
        facts += [f"(beam {n(b.id)})" for b in design.beams]
    if _since(experiment, "E02"):
        facts += [f"(joint {n(j.earlier)} {n(j.later)})" for j in design.joints]
    if _since(experiment, "E03"):
        facts += [f"(beam_needs_gripper {n(b.id)} {n(b.gripper_type)})" for b in design.beams]
        facts += [f"(gripper_of_type {n(g.id)} {n(g.type)})" for g in design.grippers]
        facts += [f"(gripper_at_storage {n(g.id)})" for g in design.grippers]
        facts.append("(robot_empty)")
    if _since(experiment, "E05"):
        method = {"clamped": "method_clamped", "screwed": "method_screwed", "ground_connection": "method_ground"}
        facts += [f"({method[b.method]} {n(b.id)})" for b in design.beams]
        for j in design.clamped_joints():
            facts.append(f"(clamped_joint {n(j.earlier)} {n(j.later)})")
            facts.append(f"(joint_needs_clamp {n(j.earlier)} {n(j.later)} {n(j.clamp_type)})")
        facts += [f"(clamp_of_type {n(c.id)} {n(c.type)})" for c in design.clamps]
        facts += [f"(clamp_at_storage {n(c.id)})" for c in design.clamps]
    if experiment == "E06" and not free_order:
        order = design.assembly_order
        facts += [f"(sequence {n(a)} {n(b)})" for a, b in zip(order, order[1:])]
    return facts


def _goal(design: Design, experiment: str) -> list[str]:
    n = pddl_name
    goal = [f"(beam_assembled {n(b.id)})" for b in design.beams]
    if _since(experiment, "E03"):
        goal += [f"(gripper_at_storage {n(g.id)})" for g in design.grippers]
    if _since(experiment, "E05"):
        goal += [f"(clamp_at_storage {n(c.id)})" for c in design.clamps]
    return goal


def problem_counts(design: Design, experiment: str, *, free_order: bool = False) -> dict[str, int]:
    return {
        "objects": sum(len(names) for names, _ in _objects(design, experiment)),
        "init": len(_init(design, experiment, free_order=free_order)),
        "goal": len(_goal(design, experiment)),
    }


def problem_name(design: Design, experiment: str) -> str:
    return f"{pddl_name(design.name)}_{experiment.lower()}"


def render_problem(design: Design, experiment: str, header: str, *, free_order: bool = False) -> str:
    lines = [header, f"(define (problem {problem_name(design, experiment)})",
             f"  (:domain {domain_name(experiment)})", "  (:objects"]
    for names, typ in _objects(design, experiment):
        lines.append(f"    {' '.join(names)} - {typ}")
    lines.append("  )")
    lines.append("  (:init")
    lines.extend(f"    {f}" for f in _init(design, experiment, free_order=free_order))
    lines.append("  )")
    lines.append("  (:goal (and")
    lines.extend(f"    {g}" for g in _goal(design, experiment))
    lines.append("  ))")
    lines.append(")")
    return "\n".join(lines) + "\n"


# -- stream files (PDDLStream syntax) ----------------------------------------

_ASSEMBLY_STREAM = """  (:stream sample_assembly_motion
    :inputs (?beam ?grippertype)
    :domain (and (beam ?beam) (beam_needs_gripper ?beam ?grippertype))
    :outputs (?traj)
    :certified (and (traj ?traj) (assembly_traj ?beam ?grippertype ?traj)))"""

_CLAMP_STREAMS = """  (:stream sample_attach_motion
    :inputs (?clamptype ?beam1 ?beam2)
    :domain (joint_needs_clamp ?beam1 ?beam2 ?clamptype)
    :outputs (?traj)
    :certified (and (traj ?traj) (attach_traj ?clamptype ?beam1 ?beam2 ?traj)))
  (:stream sample_detach_motion
    :inputs (?clamptype ?beam1 ?beam2)
    :domain (joint_needs_clamp ?beam1 ?beam2 ?clamptype)
    :outputs (?traj)
    :certified (and (traj ?traj) (detach_traj ?clamptype ?beam1 ?beam2 ?traj)))"""

_BEAM_TEST = """  (:stream test_traj_collides_beam
    :inputs (?traj ?other)
    :domain (and (traj ?traj) (beam ?other))
    :certified (traj_collides_beam ?traj ?other))"""

_CLAMP_TEST = """  (:stream test_traj_collides_clamp
    :inputs (?traj ?beam1 ?beam2)
    :domain (and (traj ?traj) (clamped_joint ?beam1 ?beam2))
    :certified (traj_collides_clamp ?traj ?beam1 ?beam2))"""


def render_stream(experiment: str, header: str) -> str:
    parts = [_ASSEMBLY_STREAM]
    if experiment == "E06":
        parts.append(_CLAMP_STREAMS)
    parts.append(_BEAM_TEST)
    if experiment == "E06":
        parts.append(_CLAMP_TEST)
    name = f"robarch_{experiment.lower()}_{TITLES[experiment].replace(' ', '_')}_streams"
    return header + "\n" + f"(define (stream {name})\n" + "\n".join(parts) + "\n)\n"
