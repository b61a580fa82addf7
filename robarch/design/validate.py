"""Semantic checks of a design, each reported with its JSON path."""

from __future__ import annotations

from collections import Counter
from typing import Any

from robarch.deadline import NO_DEADLINE, Deadline
from robarch.design.contacts import TOUCH_TOLERANCE, all_contacts
from robarch.design.model import Design
from robarch.errors import Problem


def _dupes(ids: list[str]) -> set[str]:
    return {i for i, n in Counter(ids).items() if n > 1}


def check_design(design: Design, data: dict[str, Any], *, deadline: Deadline = NO_DEADLINE) -> list[Problem]:
    """Every semantic problem of the design (errors and warnings); :class:`TimeLimitReached` at the deadline."""
    p: list[Problem] = []
    beams = {b.id: b for b in design.beams}
    types = {t.id: t for t in design.tool_types}
    deadline.check("validating the design")

    # ids
    beam_dupes = _dupes([b["id"] for b in data["beams"]])
    for i in (i for i, b in enumerate(data["beams"]) if b["id"] in beam_dupes):
        p.append(Problem(f"beams[{i}].id", f"duplicate beam id '{data['beams'][i]['id']}'"))
    tool_dupes = _dupes([t["id"] for t in data["tools"]])
    for i, t in enumerate(data["tools"]):
        if t["id"] in tool_dupes:
            p.append(Problem(f"tools[{i}].id", f"duplicate tool id '{t['id']}'"))
        if t["id"] in beams:
            p.append(Problem(f"tools[{i}].id", f"tool id '{t['id']}' is also a beam id"))
        if t["type"] not in types:
            p.append(Problem(f"tools[{i}].type", f"'{t['type']}' is not a tool type in tool_types"))

    # tool types
    for tid, t in data["tool_types"].items():
        rng = t.get("angle_range_deg")
        if t["kind"] == "clamp" and rng is None:
            p.append(Problem(f"tool_types.{tid}", "expected angle_range_deg for a clamp type"))
        if rng is not None and rng[0] > rng[1]:
            p.append(Problem(f"tool_types.{tid}.angle_range_deg", f"expected low <= high, found {rng}"))
        if rng is not None and t["kind"] != "clamp":
            p.append(Problem(f"tool_types.{tid}.angle_range_deg", "only clamp types have an angle range", "warning"))

    tools_by_type = Counter(t.type for t in design.tools)

    # beams
    for i, b in enumerate(data["beams"]):
        gt = b["gripper_type"]
        if gt not in types or types[gt].kind != "gripper":
            p.append(Problem(f"beams[{i}].gripper_type", f"'{gt}' is not a gripper type in tools"))
        elif tools_by_type[gt] == 0:
            p.append(Problem(f"beams[{i}].gripper_type", f"no tool of gripper type '{gt}' in tools"))

    # joints
    seen: dict[tuple[str, str], int] = {}
    declared_ids = {b["id"] for b in data["beams"]}
    for i, j in enumerate(data["joints"]):
        for end in ("earlier", "later"):
            if j[end] not in declared_ids:
                p.append(Problem(f"joints[{i}].{end}", f"'{j[end]}' is not a beam id"))
        if j["earlier"] == j["later"]:
            p.append(Problem(f"joints[{i}]", f"a joint needs two different beams, found '{j['earlier']}' twice"))
        pair = tuple(sorted((j["earlier"], j["later"])))
        if pair in seen:
            p.append(Problem(f"joints[{i}]", f"duplicate joint between '{pair[0]}' and '{pair[1]}' (see joints[{seen[pair]}])"))
        seen.setdefault(pair, i)
    if any(x.severity == "error" and x.where.startswith("joints") for x in p) or set(beams) != declared_ids:
        return p  # the checks below need well-formed joints and every beam built

    for i, j in enumerate(design.joints):
        later = beams[j.later]
        declared = "clamp_type" in data["joints"][i]
        if j.clamp_type is not None:
            ct = types.get(j.clamp_type)
            if ct is None or ct.kind != "clamp":
                p.append(Problem(f"joints[{i}].clamp_type", f"'{j.clamp_type}' is not a clamp type in tool_types"))
                continue
            if later.method != "clamped":
                p.append(Problem(f"joints[{i}].clamp_type",
                                 f"later beam '{later.id}' is {later.method}, the clamp type is ignored", "warning"))
            elif declared and ct.angle_range_deg is not None:
                lo, hi = ct.angle_range_deg
                if not lo - 1e-6 <= j.angle_deg <= hi + 1e-6:
                    p.append(Problem(f"joints[{i}].clamp_type",
                                     f"'{j.clamp_type}' covers {lo:g}-{hi:g} deg, the joint angle is {j.angle_deg:.1f} deg",
                                     "warning"))
        elif later.method == "clamped":
            why = "is null" if declared else f"cannot be derived: no clamp type covers the joint angle {j.angle_deg:.1f} deg"
            p.append(Problem(f"joints[{i}].clamp_type",
                             f"clamped beam '{later.id}' needs a clamp type at its joint with '{j.earlier}'; it {why}"))

    # clamps needed at once by one beam
    joints_into: dict[str, list] = {}
    for j in design.joints:
        joints_into.setdefault(j.later, []).append(j)
    for i, b in enumerate(design.beams):
        if b.method != "clamped":
            continue
        into = joints_into.get(b.id, [])
        if not into:
            p.append(Problem(f"beams[{i}].method", f"clamped beam '{b.id}' has no joint to an earlier beam to clamp"))
        need = Counter(j.clamp_type for j in into if j.clamp_type)
        for ct, n in sorted(need.items()):
            if tools_by_type[ct] < n:
                p.append(Problem(f"beams[{i}]",
                                 f"beam '{b.id}' needs {n} {ct} clamps at once, tools have {tools_by_type[ct]}"))

    # order: cycles, and the fixed order
    deadline.check("validating the design")
    p.extend(_cycle_problems(design))
    if design.assembly_order is not None:
        order = list(design.assembly_order)
        for k, bid in enumerate(order):
            if bid not in beams:
                p.append(Problem(f"assembly_order[{k}]", f"'{bid}' is not a beam id"))
        for bid in sorted(_dupes(order)):
            p.append(Problem("assembly_order", f"beam '{bid}' appears more than once"))
        in_order = set(order)
        missing = [b.id for b in design.beams if b.id not in in_order]
        if missing:
            p.append(Problem("assembly_order", f"expected every beam, missing {', '.join(missing)}"))
        pos: dict[str, int] = {}
        for k, b in enumerate(order):
            pos.setdefault(b, k)  # a repeated beam counts where it first appears
        for i, j in enumerate(design.joints):
            if j.earlier in pos and j.later in pos and pos[j.earlier] > pos[j.later]:
                p.append(Problem(f"assembly_order[{pos[j.later]}]",
                                 f"'{j.later}' comes before '{j.earlier}', but joints[{i}] needs '{j.earlier}' first"))

    # geometry: joints are contacts, nothing else touches (needs unique ids)
    if len(beams) != len(design.beams):
        return p
    contacts = all_contacts(design.beams, deadline=deadline)
    index = {b.id: k for k, b in enumerate(design.beams)}
    for i, j in enumerate(design.joints):
        key = tuple(sorted((j.earlier, j.later), key=index.__getitem__))
        if key not in contacts:
            p.append(Problem(f"joints[{i}]", f"beams '{j.earlier}' and '{j.later}' do not touch"))
    joined = {tuple(sorted(j.key, key=index.__getitem__)) for j in design.joints}
    for (a, b), c in sorted(contacts.items(), key=lambda kv: (index[kv[0][0]], index[kv[0][1]])):
        if (a, b) in joined:
            continue
        if c.overlap:
            p.append(Problem(f"beams[{index[b]}]", f"beam '{b}' intersects beam '{a}' without a joint"))
        else:
            p.append(Problem(f"beams[{index[b]}]",
                             f"beam '{b}' touches beam '{a}' (within {TOUCH_TOLERANCE:g} mm) without a joint", "warning"))
    return p


def _cycle_problems(design: Design) -> list[Problem]:
    """The first joint cycle met by a depth-first search; iterative, so a chain of any length is fine."""
    succ: dict[str, list[str]] = {b.id: [] for b in design.beams}
    for j in design.joints:
        succ[j.earlier].append(j.later)
    state: dict[str, int] = {}
    found: list[list[str]] = []
    for b in design.beams:
        if b.id in state or found:
            continue
        state[b.id] = 1
        path = [b.id]
        todo = [iter(succ[b.id])]
        while todo and not found:
            m = next(todo[-1], None)
            if m is None:
                todo.pop()
                state[path.pop()] = 2
            elif state.get(m) == 1:
                found.append(path[path.index(m):] + [m])
            elif m not in state:
                state[m] = 1
                path.append(m)
                todo.append(iter(succ[m]))
    if found:
        return [Problem("joints", f"joint order has a cycle: {' -> '.join(found[0])}")]
    return []
