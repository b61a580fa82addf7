"""Free order without an order: a beam order derived from the geometry as the warm start.

Searching the free-order task directly stalls once clamp/beam collisions are
known (docs/tamp.md): the relaxed heuristics do not see the orderings those
collisions impose. With an order, the same loop finds plans in seconds — the
samplers then shape each motion around the beams built before it, and the
search only orders the tools. So :func:`plan_free_order` runs the loop under
an order first and improves the certified plan over free orders:

1. the order given (``TampOptions.warm_order``), else the design's
   ``assembly_order``;
2. else, or when that order yields no certified plan within
   ``warm_levels`` sampling levels, an order from the **blocking graph**
   (:func:`geometric_order`): one assembly motion per beam sampled among the
   beams every plan builds before it (the joints' partial order), then
   tested against every other beam of the finished structure. A beam whose
   motion hits beam ``x`` goes in before ``x``; joints put the earlier beam
   first; a topological order of these constraints is the warm start (among
   the beams ready, one of the last beam's gripper type first — fewer tool
   changes — then the design's beam order). Each beam takes the one of its (up to
   :data:`ORDER_MOTIONS`) motions with the fewest blockers; where the
   constraints form a cycle, the blocking constraints of the cycle's beam
   with the most blockers are dropped (the loop's lazy checks still decide);
3. else the free-order task without a warm start.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from robarch.design.model import Design
from robarch.geometry import Workcell
from robarch.tamp.loop import MotionMemo, Progress, TampLoop, TampOptions, TampResult, TampStatus, required_before
from robarch.tamp.streams import GeometryStreams

#: motions sampled per beam for the blocking graph
ORDER_MOTIONS = 3


def _valid_order(design: Design, order) -> bool:
    """A permutation of the beams that puts every joint's earlier beam first."""
    if not order or sorted(order) != sorted(b.id for b in design.beams):
        return False
    pos = {b: i for i, b in enumerate(order)}
    return all(pos[j.earlier] < pos[j.later] for j in design.joints)


def blocking_graph(design: Design, cell: Workcell, rng: np.random.Generator, *, stream_options=None,
                   motions: int = ORDER_MOTIONS) -> dict[str, list[frozenset[str]]]:
    """Beam id -> for each sampled assembly motion (sampled among the beams every plan builds before
    the beam), the other beams of the finished structure it collides with."""
    required = required_before(design, fixed_order=False)
    geo = GeometryStreams(cell, rng, required=required, **dict(stream_options or {}))
    ids = [b.id for b in design.beams]
    out: dict[str, list[frozenset[str]]] = {}
    for b in design.beams:
        gen = geo.sample_assembly(geo.pddl(b.id), geo.pddl(b.gripper_type))
        found = []
        for _ in range(motions):
            m = next(gen, None)
            if m is None:
                break
            others = [(x,) for x in ids if x != b.id and x not in required[b.id]]
            geo.prefetch(m.name, others)
            hit = frozenset(x for (x,) in others if geo.test_beam(m.name, geo.pddl(x)))
            found.append(hit)
            if not hit:
                break
        out[b.id] = found
    return out


def symbolic_rank(design: Design, *, costs=None, timeout: float | None = None) -> dict[str, int] | None:
    """Beam id -> its position in a symbolic E05 plan (free order, tools and clamps, no geometry; with
    ``costs``), a good order for the tools; None when there is none within ``timeout``."""
    from robarch.generate import generate
    from robarch.pddl import Grounder, parse_domain, parse_problem
    from robarch.search import solve

    files = generate(design, "E05")
    domain = parse_domain(files.domain, f"{design.name}-E05-domain.pddl")
    task = Grounder(domain, parse_problem(files.problem, f"{design.name}-E05-problem.pddl", domain=domain)).ground()
    res = solve(task, costs=costs, timeout=timeout)
    if res.plan is None:
        return None
    ids = {b.id.lower(): b.id for b in design.beams}
    order = [ids[a.args[0]] for a in res.plan.actions if a.name.startswith("assemble") and a.args and a.args[0] in ids]
    if sorted(order) != sorted(ids.values()):
        return None
    return {b: i for i, b in enumerate(order)}


def geometric_order(design: Design, cell: Workcell, rng: np.random.Generator, *, stream_options=None,
                    rank: dict[str, int] | None = None) -> tuple[str, ...]:
    """A beam order from the blocking graph (see the module docstring); ``rank`` breaks ties (default: the
    design's beam order)."""
    graph = blocking_graph(design, cell, rng, stream_options=stream_options)
    ids = [b.id for b in design.beams]
    rank = rank or {b: i for i, b in enumerate(ids)}
    # each beam's motion with the fewest blockers
    block = {b: min(graph.get(b) or [frozenset()], key=len) for b in ids}
    dropped: set[str] = set()
    while True:
        before: dict[str, set[str]] = {b: set() for b in ids}  # b -> beams that must come before b
        for j in design.joints:
            before[j.later].add(j.earlier)
        for b in ids:
            if b not in dropped:
                for x in block[b]:
                    before[x].add(b)
        order, cycle = _topological(ids, before, rank, {b.id: b.gripper_type for b in design.beams})
        if order is not None:
            return tuple(order)
        # a cycle: drop the blocking constraints of its beam with the most blockers
        worst = max((b for b in cycle if b not in dropped and block[b]), key=lambda b: (len(block[b]), -rank[b]), default=None)
        if worst is None:  # the joints alone are cyclic (the design loader rejects that): the design's beam order
            return tuple(ids)
        dropped.add(worst)


def _topological(ids, before: dict[str, set[str]], rank, kind=None) -> tuple[list[str] | None, set[str]]:
    """Kahn's order of ``ids`` under ``before``; among the beams ready, one of the same ``kind`` (gripper type)
    as the last beam first (fewer tool changes), then by ``rank``. (None, the beams left) on a cycle."""
    kind = kind or {}
    indeg = {b: len(before[b]) for b in ids}
    after: dict[str, list[str]] = {b: [] for b in ids}
    for b, bs in before.items():
        for e in bs:
            after[e].append(b)
    ready = {b for b in ids if indeg[b] == 0}
    out: list[str] = []
    last = None
    while ready:
        b = min(ready, key=lambda x: (kind.get(x) != last, rank[x]))
        ready.discard(b)
        out.append(b)
        last = kind.get(b)
        for x in after[b]:
            indeg[x] -= 1
            if indeg[x] == 0:
                ready.add(x)
    if len(out) == len(ids):
        return out, set()
    return None, {b for b in ids if indeg[b] > 0}


def plan_free_order(design: Design, experiment: str, *, rng: np.random.Generator, options: TampOptions,
                    cell: Workcell | None = None, progress: Callable[[Progress], None] | None = None,
                    on_plan: Callable[[TampResult], None] | None = None, memo: MotionMemo | None = None) -> TampResult:
    """Free-order E06 with warm starts (see the module docstring); the result of the run that ended it."""
    t0 = time.perf_counter()
    cell = cell or Workcell.from_design(design)

    def left() -> float | None:
        return None if options.timeout is None else max(1e-3, options.timeout - (time.perf_counter() - t0))

    tried: list[tuple[str, ...]] = []
    last: TampResult | None = None

    def attempt(order: tuple[str, ...] | None, *, final: bool) -> TampResult:
        opts = replace(options, timeout=left(), warm_order=order, warm_start=order is not None,
                       max_level=options.max_level if final else min(options.warm_levels, options.levels()))
        loop = TampLoop(design, experiment, rng=rng, options=opts, cell=cell, progress=progress, on_plan=on_plan, memo=memo)
        return loop.run()

    def ends(r: TampResult) -> bool:
        return r.solved or r.status in (TampStatus.INTERRUPTED, TampStatus.TIME_LIMIT, TampStatus.UNSOLVABLE_PROVEN)

    given = options.warm_order if options.warm_order is not None else design.assembly_order
    if given and _valid_order(design, given):
        tried.append(tuple(given))
        last = attempt(tuple(given), final=False)
        if ends(last):
            return last
    if left() is not None and left() <= 1e-3:
        # out of time before (or after) the design's order: the run's own time-limit result, never None
        return last if last is not None else attempt(None, final=True)
    ts = time.perf_counter()
    derived = geometric_order(design, cell, np.random.default_rng(rng.integers(0, 2**63)), stream_options=options.stream_options)
    if progress is not None:
        progress(Progress("order", 0, 0, 0, 0, time.perf_counter() - t0,
                          f"order from the blocking graph ({time.perf_counter() - ts:.2f} s): {' '.join(derived)}"))
    if derived not in tried:
        tried.append(derived)
        last = attempt(derived, final=False)
        if ends(last):
            return last
    return attempt(None, final=True)


__all__ = ["ORDER_MOTIONS", "blocking_graph", "geometric_order", "plan_free_order"]
