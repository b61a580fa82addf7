"""The order the baseline builds a design in."""

from __future__ import annotations

from robarch.design.model import Design
from robarch.errors import InputError, Problem


def build_order(design: Design) -> tuple[str, ...]:
    """The design's fixed ``assembly_order`` if it has one, else a topological order.

    The topological order is deterministic: among the beams whose earlier
    beams are all built, the one declared first in the design comes next.
    Raises :class:`InputError` if the fixed order breaks a joint or the joints
    form a cycle.
    """
    ids = [b.id for b in design.beams]
    if design.assembly_order is not None:
        order = tuple(design.assembly_order)
        _check_fixed(design, order)
        return order
    index = {b: k for k, b in enumerate(ids)}
    preds: dict[str, set[str]] = {b: set() for b in ids}
    for j in design.joints:
        if j.earlier in preds and j.later in preds:
            preds[j.later].add(j.earlier)
    done: set[str] = set()
    out: list[str] = []
    while len(out) < len(ids):
        ready = [b for b in ids if b not in done and preds[b] <= done]
        if not ready:
            left = sorted((b for b in ids if b not in done), key=index.__getitem__)
            raise InputError([Problem("joints", f"expected joints without a cycle, found none of {', '.join(left)} buildable")],
                             design.source)
        out.append(ready[0])
        done.add(ready[0])
    return tuple(out)


def _check_fixed(design: Design, order: tuple[str, ...]) -> None:
    ids = {b.id for b in design.beams}
    problems = []
    if sorted(order) != sorted(ids):
        missing = sorted(ids - set(order))
        extra = sorted(set(order) - ids)
        found = []
        if missing:
            found.append("missing " + ", ".join(missing))
        if extra:
            found.append("unknown " + ", ".join(extra))
        if len(set(order)) != len(order):
            found.append("repeated beams")
        problems.append(Problem("assembly_order", f"expected every beam exactly once, found {'; '.join(found)}"))
    pos = {b: k for k, b in enumerate(order)}
    for i, j in enumerate(design.joints):
        if j.earlier in pos and j.later in pos and pos[j.earlier] > pos[j.later]:
            problems.append(Problem(f"assembly_order[{pos[j.later]}]",
                                    f"expected '{j.earlier}' before '{j.later}' (joints[{i}]), found it later"))
    if problems:
        raise InputError(problems, design.source)
