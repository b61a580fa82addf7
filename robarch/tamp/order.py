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
from collections.abc import Callable, Mapping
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


def _order_streams(design: Design, cell: Workcell, rng: np.random.Generator, stream_options=None) -> GeometryStreams:
    """Streams whose samplers see only the beams every plan builds before (the joints' partial order)."""
    return GeometryStreams(cell, rng, required=required_before(design, fixed_order=False), **dict(stream_options or {}))


def blocking_graph(design: Design, cell: Workcell, rng: np.random.Generator, *, stream_options=None,
                   motions: int = ORDER_MOTIONS, geo: GeometryStreams | None = None) -> dict[str, list[frozenset[str]]]:
    """Beam id -> for each sampled assembly motion (sampled among the beams every plan builds before
    the beam), the other beams of the finished structure it collides with."""
    geo = geo or _order_streams(design, cell, rng, stream_options)
    required = geo.required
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


def clamp_blockers(design: Design, cell: Workcell, rng: np.random.Generator, *, stream_options=None,
                   geo: GeometryStreams | None = None) -> dict[str, frozenset[str]]:
    """Beam id -> the other beams of the finished structure that the clamps of its joints run into: for
    each clamped joint whose later beam is that beam, the first attach and the first detach motion
    (sampled among the beams every plan builds before the joint's later beam; the clamp's pose on the
    joint is their end and start) tested against every beam that is not built before it. The clamp sits
    on the joint while its later beam goes in, so those beams must come after the joint's later beam.
    A joint without a motion adds nothing (the loop's samplers decide)."""
    geo = geo or _order_streams(design, cell, rng, stream_options)
    required = geo.required
    ids = [b.id for b in design.beams]
    out: dict[str, set[str]] = {b: set() for b in ids}
    for j in design.clamped_joints():
        if not cell.tools_of_type(j.clamp_type):
            continue
        others = [(x,) for x in ids if x not in (j.earlier, j.later) and x not in required[j.later]]
        if not others:
            continue
        args = (geo.pddl(j.clamp_type), geo.pddl(j.earlier), geo.pddl(j.later))
        for gen in (geo.sample_attach(*args), geo.sample_detach(*args)):
            m = next(gen, None)
            if m is None:
                continue
            geo.prefetch(m.name, others)
            out[j.later] |= {x for (x,) in others if geo.test_beam(m.name, geo.pddl(x))}
    return {b: frozenset(v) for b, v in out.items()}


def geometric_order(design: Design, cell: Workcell, rng: np.random.Generator, *, stream_options=None,
                    rank: dict[str, int] | None = None, clamp_motions: bool = True) -> tuple[str, ...]:
    """A beam order from the blocking graph (see the module docstring); ``rank`` breaks ties (default: the
    design's beam order); ``clamp_motions``: the clamps' motions are in the graph too (:func:`clamp_blockers`)."""
    order = order_from_blocks(design, order_blocks(design, cell, rng, stream_options=stream_options,
                                                   clamp_motions=clamp_motions), rank=rank)
    return order if order is not None else tuple(b.id for b in design.beams)


def order_blocks(design: Design, cell: Workcell, rng: np.random.Generator, *, stream_options=None,
                 clamp_motions: bool = True) -> dict[str, frozenset[str]]:
    """Beam id -> the beams that must come after it by the geometry: those its assembly motion with the
    fewest blockers hits (:func:`blocking_graph`), and those its joints' clamps run into (:func:`clamp_blockers`)."""
    geo = _order_streams(design, cell, rng, stream_options)
    graph = blocking_graph(design, cell, rng, geo=geo)
    clamps = clamp_blockers(design, cell, rng, geo=geo) if clamp_motions else {}
    return {b.id: min(graph.get(b.id) or [frozenset()], key=len) | clamps.get(b.id, frozenset()) for b in design.beams}


def order_from_blocks(design: Design, block: Mapping[str, frozenset[str]], *, rank: dict[str, int] | None = None,
                      must: Mapping[str, frozenset[str]] | None = None) -> tuple[str, ...] | None:
    """A topological order of the joints, ``block`` (beam -> beams after it; in a cycle, the constraints of
    its beam with the most blockers are dropped) and ``must`` (beam -> beams after it, never dropped: what
    the samplers found under an earlier order); None when the joints and ``must`` alone are cyclic."""
    ids = [b.id for b in design.beams]
    rank = rank or {b: i for i, b in enumerate(ids)}
    must = must or {}
    dropped: set[str] = set()
    while True:
        before: dict[str, set[str]] = {b: set() for b in ids}  # b -> beams that must come before b
        for j in design.joints:
            before[j.later].add(j.earlier)
        for b, xs in must.items():
            for x in xs:
                before[x].add(b)
        for b in ids:
            if b not in dropped:
                for x in block.get(b, ()):
                    before[x].add(b)
        order, cycle = _topological(ids, before, rank, {b.id: b.gripper_type for b in design.beams})
        if order is not None:
            return tuple(order)
        # a cycle: drop the blocking constraints of its beam with the most blockers
        worst = max((b for b in cycle if b not in dropped and block.get(b)), key=lambda b: (len(block[b]), -rank[b]),
                    default=None)
        if worst is None:  # the joints and the samplers' findings alone are cyclic
            return None
        dropped.add(worst)


def order_hints(design: Design, result: TampResult, order: tuple[str, ...]) -> dict[str, frozenset[str]]:
    """What a run under ``order`` that found no plan says about the order: beam -> beams to put after it.
    A sampler without a motion whose best failure is a collision with a beam built before it under
    ``order`` (an approach hitting an earlier beam, a clamp of a joint running into one), or one each of
    whose motions a collision test found blocked by beams built before it, asks for the element's beam
    (a joint's later beam) before those beams — unless the joints put them first. Where no element is
    that stuck, the beams that blocked some of an element's motions are the (weaker) hint."""
    if result.diagnosis is None:
        return {}
    ids = {b.id.lower(): b.id for b in design.beams}
    pos = {b: i for i, b in enumerate(order)}
    forced = required_before(design, fixed_order=False)
    out: dict[str, set[str]] = {}
    for m in result.diagnosis.missing:
        if m.reason != "collision" or m.obstacle is None:
            continue
        x = ids.get(m.obstacle.lower())
        b = ids.get(m.element.split("-")[-1].lower()) if "-" in m.element else ids.get(m.element.lower())
        if x is None or b is None or x == b or x in forced[b] or pos.get(x, 1 << 30) > pos.get(b, -1):
            continue
        out.setdefault(b, set()).add(x)
    # every motion sampled for an element was found blocked by beams built before it under ``order``
    geo = result.geometry
    some: dict[str, set[str]] = {}
    if geo is not None:
        hit: dict[str, set[str]] = {}
        for traj, key, _ in result.blocked:
            if len(key) == 1 and key[0] in pos:
                hit.setdefault(traj, set()).add(key[0])
        groups: dict[tuple, list[str]] = {}
        for name, m in geo.motions.items():
            groups.setdefault((m.stream, m.inputs), []).append(name)
        for names in groups.values():
            m = geo.motions[names[0]]
            b = m.beam if m.beam is not None else (m.joint[1] if m.joint is not None else None)
            if b not in pos:
                continue
            per = [{x for x in hit.get(n, ()) if pos[x] < pos[b] and x not in forced[b] and x != b} for n in names]
            if per and all(per):
                out.setdefault(b, set()).update(set().union(*per))
            elif per and any(per):
                some.setdefault(b, set()).update(set().union(*per))
    # none of whose motions all are blocked: the beams that blocked some motion (a weaker hint, tried only then)
    return {b: frozenset(v) for b, v in (out or some).items()}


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

    def attempt(order: tuple[str, ...] | None, *, final: bool, derived: bool = False) -> TampResult:
        levels = options.derived_levels if derived else options.warm_levels
        opts = replace(options, timeout=left(), warm_order=order, warm_start=order is not None, derived_order=derived,
                       max_level=options.max_level if final else min(levels, options.levels()))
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
    geo = _order_streams(design, cell, np.random.default_rng(rng.integers(0, 2**63)), options.stream_options)
    approach = blocking_graph(design, cell, rng, geo=geo)
    clamps = clamp_blockers(design, cell, rng, geo=geo)
    # the graph with the clamps' motions first, then the approaches' alone (each a guess the samplers then test)
    graphs = []
    for with_clamps in (True, False):
        graphs.append({b.id: min(approach.get(b.id) or [frozenset()], key=len)
                       | (clamps.get(b.id, frozenset()) if with_clamps else frozenset()) for b in design.beams})
    said = f"({time.perf_counter() - ts:.2f} s)"
    for blocks in graphs:
        must: dict[str, frozenset[str]] = {}
        derived = order_from_blocks(design, blocks) or tuple(b.id for b in design.beams)
        if progress is not None and derived not in tried:
            progress(Progress("order", 0, 0, 0, 0, time.perf_counter() - t0, f"order from the blocking graph {said}: {' '.join(derived)}"))
        for repair in range(options.order_repairs + 1):
            if derived in tried or (left() is not None and left() <= 1e-3):
                break
            tried.append(derived)
            last = attempt(derived, final=False, derived=True)
            if ends(last):
                return last
            # the samplers found beams in the way under this order: those go after, and the order is derived again
            hints = order_hints(design, last, derived)
            if not hints or repair == options.order_repairs:
                break
            merged = {b: must.get(b, frozenset()) | hints.get(b, frozenset()) for b in set(must) | set(hints)}
            again = order_from_blocks(design, blocks, must=merged)
            if again is None:
                break
            must, derived = merged, again
            if progress is not None:
                why = "; ".join(f"{b} before {' '.join(sorted(xs))}" for b, xs in sorted(hints.items()))
                progress(Progress("order", 0, 0, 0, 0, time.perf_counter() - t0, f"order again ({why}): {' '.join(derived)}"))
        said = "(approaches only)"
    if left() is not None and left() <= 1e-3 and last is not None:
        return last
    return attempt(None, final=True)


__all__ = ["ORDER_MOTIONS", "blocking_graph", "clamp_blockers", "geometric_order", "order_blocks", "order_from_blocks",
           "order_hints", "plan_free_order"]
