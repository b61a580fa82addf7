"""Search loops over a :class:`Compiled` task.

One eager best-first loop serves A* (``g + h``), weighted A* (``g + w·h``)
and greedy best-first (``h``), by the key it gives each open-list entry.
A lazy greedy loop evaluates states when they are expanded, not when they
are generated, and keeps a second open list of successors reached by
preferred operators (boosted whenever the heuristic improves), as LAMA does.
Loops return the operator sequence or the reason they stopped; they never
return ``None`` for "gave up".
"""

from __future__ import annotations

import heapq
import math
import random
import time
from dataclasses import dataclass

from robarch.search.compiled import Compiled

INF = math.inf


class Limit(Exception):
    """Raised inside a loop when its deadline or state budget is reached."""

    def __init__(self, kind: str):
        super().__init__(kind)
        self.kind = kind  # "time" or "memory"
        self.lower_bound = None


@dataclass(slots=True)
class Counters:
    """Expanded, generated and evaluated states of a search."""

    expanded: int = 0
    generated: int = 0
    evaluated: int = 0


@dataclass(slots=True)
class Outcome:
    """What a search loop returns: operators (or None), whether the space was exhausted, a bound."""

    ops: list[int] | None  # None: the open list ran empty (no plan within the bound)
    exhausted: bool  # True when the whole (bounded) space was searched
    lower_bound: float | None = None


class Budget:
    def __init__(self, deadline: float | None, max_states: int | None):
        self.deadline = deadline
        self.max_states = max_states

    def check(self, n_states: int) -> None:
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise Limit("time")
        if self.max_states is not None and n_states > self.max_states:
            raise Limit("memory")


def _successors(c: Compiled, s: int, rng: random.Random | None) -> list[int]:
    ops = c.applicable(s)
    if rng is not None:
        rng.shuffle(ops)
    return ops


def _trace(parent: list[int], via: list[int], sid: int) -> list[int]:
    out = []
    while parent[sid] >= 0:
        out.append(via[sid])
        sid = parent[sid]
    out.reverse()
    return out


def eager(
    c: Compiled,
    h,
    *,
    weight: float = 1.0,
    greedy: bool = False,
    bound: float = INF,
    budget: Budget,
    counters: Counters,
    rng: random.Random | None = None,
    sym=None,
) -> Outcome:
    """Best-first search with duplicate detection (reopening unless greedy).

    Key: ``h`` (greedy), else ``g + weight·h``; ties prefer lower ``h``, then
    the earlier generated. Paths with ``g >= bound`` are pruned, and with an
    admissible ``h`` (A*, weight 1) also those with ``g + h >= bound``.
    With weight 1 and an admissible ``h`` the first goal popped is optimal
    and ``lower_bound`` is the largest ``f`` expanded. With ``sym``
    (:class:`~robarch.search.symmetry.Symmetries`) states are identified by
    their canonical form, so each orbit is expanded once; the plan is then
    retraced in real states.
    """
    cost = c.cost
    keep, addm = c.keep_mask, c.add_mask
    general = c.general  # read once, not per successor
    astar = not greedy and weight == 1.0
    s0 = c.init
    canon = sym.canon if sym else None
    ids = {canon(s0) if canon else s0: 0}
    states = [s0]
    g = [0]
    parent = [-1]
    via = [-1]
    h0, _ = h(s0)
    counters.evaluated += 1
    hval = [h0]
    closed = [False]
    if h0 == INF:
        return Outcome(None, True)
    open_ = [((h0 if greedy else weight * h0), h0, 0, 0, 0)]
    tick = 1
    best_f = 0.0
    push, pop = heapq.heappush, heapq.heappop
    while open_:
        key, hh, _, gpush, sid = pop(open_)
        if closed[sid] or gpush > g[sid]:
            continue
        s = states[sid]
        gs = g[sid]
        if astar and key > best_f:
            best_f = key
        if c.is_goal(s):
            if canon is None:
                return Outcome(_trace(parent, via, sid), False, lower_bound=gs if astar else None)
            from robarch.search.symmetry import retrace

            chain = [sid]
            while parent[chain[-1]] >= 0:
                chain.append(parent[chain[-1]])
            path = [canon(states[i]) for i in reversed(chain)]
            return Outcome(retrace(c, sym, path), False, lower_bound=gs if astar else None)
        closed[sid] = True
        counters.expanded += 1
        if counters.expanded & 15 == 0:
            try:
                budget.check(len(states))
            except Limit as exc:
                exc.lower_bound = best_f if astar else None
                raise
        for o in _successors(c, s, rng):
            t = (c.apply(s, o) if general else (s & keep[o]) | addm[o])
            counters.generated += 1
            g2 = gs + cost[o]
            if g2 >= bound:
                continue
            key_t = canon(t) if canon else t
            tid = ids.get(key_t)
            if tid is None:
                tid = len(states)
                ids[key_t] = tid
                states.append(t)
                g.append(g2)
                parent.append(sid)
                via.append(o)
                ht, _ = h(t)
                counters.evaluated += 1
                hval.append(ht)
                closed.append(ht == INF)
                if ht == INF or (astar and g2 + ht >= bound):
                    continue
            elif g2 < g[tid]:
                ht = hval[tid]
                if ht == INF or (greedy and closed[tid]):
                    continue
                g[tid] = g2
                parent[tid] = sid
                via[tid] = o
                states[tid] = t
                closed[tid] = False
            else:
                continue
            push(open_, ((ht if greedy else g2 + weight * ht), ht, tick, g2, tid))
            tick += 1
    return Outcome(None, True, lower_bound=None)


def lookahead(c: Compiled, s: int, plan: list[int], changes=None) -> tuple[int, list[int]]:
    """YAHSP-style lookahead (Vidal 2004): from ``s``, repeatedly apply the
    first operator of ``plan`` (a relaxed or red-black plan, in its order)
    that is applicable in the current state, dropping it from the plan, until
    none is. With ``changes`` (a per-operator flag: the operator changes the
    value of the red-black heuristic's black variable, e.g. picks or puts
    down a tool) those operators keep the plan's order: only the first of
    them still pending may be applied, so the tool changes happen in the
    order the plan counted them (other operators may run out of order).
    Returns the state reached and the operators applied, a real path from
    ``s``; empty when no operator of the plan is applicable."""
    pm, nm, keep, addm = c.pre_mask, c.neg_mask, c.keep_mask, c.add_mask
    general = c.general  # read once, not per successor
    todo = list(plan)
    path: list[int] = []
    i = 0
    blocked = False
    while i < len(todo):
        o = todo[i]
        ch = changes is not None and changes[o]
        if ch and blocked:
            i += 1
            continue
        p = pm[o]
        if s & p == p and not s & nm[o]:
            t = (c.apply(s, o) if general else (s & keep[o]) | addm[o])
            del todo[i]
            if t != s:
                s = t
                path.append(o)
                i = 0
                blocked = False
            continue
        if ch:
            blocked = True
        i += 1
    return s, path


def lazy_greedy(
    c: Compiled,
    h,
    *,
    budget: Budget,
    counters: Counters,
    rng: random.Random | None = None,
    preferred: bool = True,
    boost: int = 1000,
    weight: float | None = None,
    bound: float = INF,
    sym=None,
    look: bool = False,
    strict_pref: bool = True,
) -> Outcome:
    """Lazy greedy best-first search (or lazy weighted A* with ``weight``).

    Successors enter the open lists with their parent's heuristic value and
    are evaluated only when popped; those reached by a preferred operator
    also enter a second list that is preferred ``boost`` times after every
    heuristic improvement (and every other turn otherwise), but only while
    its best entry is no worse than the first list's: a boost does not make
    the search expand preferred successors of worse states first. Paths
    with ``g >= bound`` are pruned. With ``sym`` duplicates are detected on
    canonical states (each orbit is expanded once); paths stay in real
    states.

    ``strict_pref=False`` restores LAMA's unconditional boost.

    With ``look`` and a heuristic that leaves its plan in ``h.last_plan``
    (``rb``, ``ff``), every evaluated state also gets a :func:`lookahead`
    along that plan; the state it reaches (with the path's states in the
    search tree) goes to the front of both open lists, so one evaluation can
    advance many steps.
    """
    cost = c.cost
    canon = sym.canon if sym else None
    s0 = c.init
    seen: dict[int, int] = {}  # state -> g of its expansion
    states = [s0]
    g = [0]
    parent = [-1]
    via = [-1]
    open_all: list = [(0, 0, 0)]  # (key, tick, sid) — sid already registered
    open_pref: list = []
    tick = 1
    best_h = INF
    prio = 0
    turn = 0
    push, pop = heapq.heappush, heapq.heappop
    keep, addm = c.keep_mask, c.add_mask
    general = c.general  # read once, not per successor
    ordered = getattr(h, "ordered", False) and rng is None
    look = look and hasattr(h, "last_plan")
    changes = None
    if look and getattr(h, "var", None) is not None:
        changes = [False] * c.n_ops
        for o, _, _ in h.var.transitions:
            changes[o] = True
    while open_all or open_pref:
        # the preferred list goes first when boosted, else every other turn,
        # but never while its best entry is worse than the other list's
        if open_pref and (not open_all or ((prio > 0 or turn % 2 == 1)
                                          and (weight is not None or not strict_pref
                                               or open_pref[0][0] <= open_all[0][0]))):
            _, _, sid = pop(open_pref)
            if prio > 0:
                prio -= 1
        else:
            _, _, sid = pop(open_all)
        turn += 1
        s = states[sid]
        gs = g[sid]
        ks = canon(s) if canon else s
        old = seen.get(ks)
        if old is not None and (weight is None or old <= gs):
            continue
        seen[ks] = gs
        if c.is_goal(s):
            return Outcome(_trace(parent, via, sid), False)
        hs, pref = h(s)
        counters.evaluated += 1
        if hs == INF:
            continue
        counters.expanded += 1
        if counters.expanded & 127 == 0:
            budget.check(len(states))
        if hs < best_h:
            best_h = hs
            prio += boost
        key = hs if weight is None else gs + weight * hs
        pref_set = set(pref) if preferred else ()
        succ = _successors(c, s, rng)
        if preferred and pref:
            if ordered:
                succ = list(pref) + [o for o in succ if o not in pref_set]
            else:
                succ = [o for o in succ if o in pref_set] + [o for o in succ if o not in pref_set]
        if look and h.last_plan:
            t, path = lookahead(c, s, h.last_plan, changes)
            if len(path) > 1:
                g2 = gs + sum(cost[o] for o in path)
                kt = canon(t) if canon else t
                if g2 < bound and not (kt in seen and (weight is None or seen[kt] <= g2)):
                    # the path's states join the search tree; the state reached
                    # goes first (lowest key, before every sibling)
                    prev, r, g3 = sid, s, gs
                    for o in path:
                        r = (c.apply(r, o) if general else (r & keep[o]) | addm[o])
                        g3 += cost[o]
                        states.append(r)
                        g.append(g3)
                        parent.append(prev)
                        via.append(o)
                        prev = len(states) - 1
                    push(open_all, (-INF, -tick, prev))
                    push(open_pref, (-INF, -tick, prev))
                    tick += 1
        for o in succ:
            t = (c.apply(s, o) if general else (s & keep[o]) | addm[o])
            g2 = gs + cost[o]
            if g2 >= bound:
                continue
            kt = canon(t) if canon else t
            if kt in seen and (weight is None or seen[kt] <= g2):
                continue
            counters.generated += 1
            tid = len(states)
            states.append(t)
            g.append(g2)
            parent.append(sid)
            via.append(o)
            k2 = key if weight is None else g2 + weight * hs
            push(open_all, (k2, tick, tid))
            if o in pref_set:
                push(open_pref, (k2, tick, tid))
            tick += 1
    return Outcome(None, True)


# ---------------------------------------------------------------- plan improvement


def replay(c: Compiled, ops: list[int]) -> tuple[bool, int]:
    """Whether ``ops`` is applicable from init and reaches the goal; and the state."""
    s = c.init
    pm, nm = c.pre_mask, c.neg_mask
    for o in ops:
        p = pm[o]
        if s & p != p or s & nm[o]:
            return False, s
        s = c.apply(s, o)
    return c.is_goal(s), s


def plan_states(c: Compiled, ops: list[int]) -> list[int]:
    """The states along ``ops`` from init (``len(ops) + 1`` of them; no applicability check)."""
    keep, addm = c.keep_mask, c.add_mask
    states = [c.init]
    for o in ops:
        states.append((states[-1] & keep[o]) | addm[o])
    return states


def eliminate_actions(c: Compiled, ops: list[int]) -> list[int]:
    """Greedy action elimination: drop an action and every later one that
    becomes inapplicable whenever the rest still reaches the goal more cheaply."""
    ops = list(ops)
    pm, nm, keep, addm, cost = c.pre_mask, c.neg_mask, c.keep_mask, c.add_mask, c.cost
    general = c.general  # read once, not per successor
    changed = True
    while changed:
        changed = False
        i = 0
        before = c.init  # the state before step i (the prefix never changes)
        while i < len(ops):
            s = before
            kept = []
            removed_cost = cost[ops[i]]
            for o in ops[i + 1 :]:
                p = pm[o]
                if s & p == p and not s & nm[o]:
                    kept.append(o)
                    s = (c.apply(s, o) if general else (s & keep[o]) | addm[o])
                else:
                    removed_cost += cost[o]
            if c.is_goal(s) and (removed_cost > 0 or len(kept) < len(ops) - i - 1):
                ops = ops[:i] + kept
                changed = True
            else:
                before = (c.apply(before, ops[i]) if general else (before & keep[ops[i]]) | addm[ops[i]])
                i += 1
    return ops


def plan_cost(c: Compiled, ops: list[int]) -> float:
    return sum(c.cost[o] for o in ops)


#: neighbourhood search: generated-but-unexpanded states whose edges the final
#: uniform-cost search may still generate, per expanded state of the budget
FRONTIER_EDGES = 1


def neighbourhood_search(c: Compiled, ops: list[int], *, max_states: int, budget: Budget, sym=None) -> list[int]:
    """Plan neighbourhood graph search (Nakhost & Müller 2010).

    Explores breadth-first around every state the plan visits, up to
    ``max_states`` expansions, then returns the cheapest path from the initial
    state to a goal inside that neighbourhood (never worse than ``ops``).
    With ``sym`` states are identified by their canonical form, so the same
    budget covers every orbit once (a wider neighbourhood).
    """
    keep, addm, cost = c.keep_mask, c.add_mask, c.cost
    general = c.general  # read once, not per successor
    canon = sym.canon if sym else None
    s = c.init
    plan_states = [s]
    for o in ops:
        s = (c.apply(s, o) if general else (s & keep[o]) | addm[o])
        plan_states.append(s)
    # canonical key -> a real state of that orbit
    visited: dict[int, int] = {}
    for s in plan_states:
        visited.setdefault(canon(s) if canon else s, s)
    frontier = list(visited)
    expanded = 0
    applicable = c.applicable
    # small neighbourhoods keep their edges; large ones regenerate them
    graph: dict[int, list] | None = {} if max_states <= 300_000 else None

    def edges_of(k):
        r = visited[k]
        out = []
        for o in applicable(r):
            t = (c.apply(r, o) if general else (r & keep[o]) | addm[o])
            kt = canon(t) if canon else t
            if kt not in visited:
                visited[kt] = t
                fresh.append(kt)
            out.append((o, kt))
        return out

    while frontier and expanded < max_states:
        fresh: list[int] = []
        for k in frontier:
            if expanded >= max_states:
                break
            expanded += 1
            if expanded & 1023 == 0:
                budget.check(0)
            e = edges_of(k)
            if graph is not None:
                graph[k] = e
        frontier = fresh
    # uniform-cost search restricted to the neighbourhood
    k0 = canon(c.init) if canon else c.init
    dist = {k0: 0.0}
    back: dict[int, tuple[int, int]] = {}
    heap = [(0.0, 0, k0)]
    tick = 1
    goal = None
    popped = 0
    regenerated = 0
    while heap:
        d, _, k = heapq.heappop(heap)
        if d > dist[k]:
            continue
        popped += 1
        if popped & 1023 == 0:
            budget.check(0)
        r = visited[k]
        if c.is_goal(r):
            goal = k
            break
        edges = graph.get(k) if graph is not None else None
        if edges is None and graph is not None:
            # generated but not expanded: its edges are generated here for at most
            # FRONTIER_EDGES x max_states such states (without a cap the search was
            # as slow as the neighbourhood was wide: 24 s on snacks-3)
            if regenerated >= FRONTIER_EDGES * max_states:
                continue
            regenerated += 1
        if edges is None:
            edges = []
            for o in applicable(r):
                t = (c.apply(r, o) if general else (r & keep[o]) | addm[o])
                edges.append((o, canon(t) if canon else t))
        for o, kt in edges:
            if kt not in visited:
                continue
            d2 = d + cost[o]
            if d2 < dist.get(kt, INF):
                dist[kt] = d2
                back[kt] = (k, o)
                heapq.heappush(heap, (d2, tick, kt))
                tick += 1
    if goal is None:
        return ops
    path = [goal]
    out = []
    k = goal
    while k in back:
        k, o = back[k]
        out.append(o)
        path.append(k)
    out.reverse()
    path.reverse()
    if canon is not None:
        from robarch.search.symmetry import retrace

        out = retrace(c, sym, path)
    return out if plan_cost(c, out) < plan_cost(c, ops) else ops


# ------------------------------------------------- block relocation (plan space)


def _valid_from(c: Compiled, ops: list[int], start: int, s: int) -> bool:
    """Whether ``ops[start:]`` runs from ``s`` and reaches the goal."""
    r = _run(c, ops[start:], s)
    return r is not None and c.is_goal(r)


def relocate_blocks(c: Compiled, ops: list[int], var, *, budget: Budget, max_rounds: int = 1000) -> list[int]:
    """Plan-space local search along one finite-domain variable ``var``.

    The plan visits each value of ``var`` (e.g. "the robot holds gripper g")
    several times; between two visits it makes an excursion. For every two
    consecutive visits (and excursions) of a value it tries to swap a prefix or
    suffix of one block's actions across the actions that separate them; a
    valid swap that leaves a round trip of the variable (``v → w`` directly
    followed by ``w → v``) lets that pair be removed. A strictly cheaper valid
    plan is kept and the search restarts; it ends when no move improves.
    """
    if var is None:
        return ops
    bpre = {o: f for o, f, _ in var.transitions}
    bpost = {o: t for o, _, t in var.transitions}
    values = set(var.facts)
    cost = c.cost
    ops = list(ops)
    for _ in range(max_rounds):
        budget.check(0)
        n = len(ops)
        states = plan_states(c, ops)
        # value before each step, and the segments: (value, start, end) interiors
        cur = next((f for f in values if (c.init >> f) & 1), None)
        marks: dict[int, list[int]] = {}  # value -> boundary positions
        marks.setdefault(cur, []).append(0)
        for i, o in enumerate(ops):
            if o in bpost:
                marks.setdefault(bpre[o], []).append(i)
                marks.setdefault(bpost[o], []).append(i + 1)
                cur = bpost[o]
        for v in marks:
            marks[v].append(n)
        cuts = set()
        for v, pos in marks.items():
            pos = sorted(set(pos))
            # blocks between consecutive boundaries of the same value alternate
            # between visits and excursions; swap pieces across one block
            for k in range(len(pos) - 2):
                a, b, e = pos[k], pos[k + 1], pos[k + 2]
                cuts.add((a, b, e))
        best = None
        for a, b, e in sorted(cuts):
            budget.check(0)
            # move a suffix of [a, b) to just after b-block, or a prefix of [b, e) before it
            for x in range(a, b):
                for y in (b + 1, e):
                    if y <= b or y > n:
                        continue
                    cand = _swap_and_trim(c, ops, states, x, b, y, bpre, bpost)
                    if cand is not None and (best is None or _cost(cost, cand) < _cost(cost, best)):
                        best = cand
            for y in range(b + 1, e + 1):
                cand = _swap_and_trim(c, ops, states, a, b, y, bpre, bpost)
                if cand is not None and (best is None or _cost(cost, cand) < _cost(cost, best)):
                    best = cand
            if best is not None:
                break
        if best is None:
            return ops
        ops = eliminate_actions(c, best)
    return ops


def _cost(cost, ops) -> float:
    return sum(cost[o] for o in ops)


def _swap_and_trim(c, ops, states, x, b, y, bpre, bpost):
    """``ops`` with segments [x, b) and [b, y) swapped, then one round trip of
    the variable at a seam removed; None unless valid and cheaper."""
    if x >= b or b >= y:
        return None
    n = len(ops)
    # the seams of the swapped plan and the operator pairs that meet there,
    # read off ``ops`` (the swapped list is built only for a round trip)
    for seam, o1, o2 in ((x + (y - b) - 1, ops[y - 1], ops[x]),
                         (x - 1, ops[x - 1] if x >= 1 else None, ops[b]),
                         (y - 1, ops[b - 1], ops[y] if y < n else None)):
        if seam < 0 or seam + 1 >= n:
            continue
        if o1 in bpost and o2 in bpost and bpost[o1] == bpre[o2] and bpost[o2] == bpre[o1]:
            start = min(x, seam)
            end = max(y, seam + 2)  # from here on the new plan is ops[end:]
            mid = ops[start:x] + ops[b:y] + ops[x:b] + ops[y:end]  # new[start:end]
            k = seam - start
            del mid[k : k + 2]
            r = _run(c, mid, states[start])
            if r is None:
                continue
            # the old suffix runs from the old state; otherwise check it
            if r == states[end] or _valid_from(c, ops, end, r):
                return ops[:start] + mid + ops[end:]
    return None


def _run(c: Compiled, ops: list[int], s: int) -> int | None:
    """The state ``ops`` reach from ``s``, None when one is not applicable on the way."""
    pm, nm, keep, addm = c.pre_mask, c.neg_mask, c.keep_mask, c.add_mask
    general = c.general  # read once, not per successor
    for o in ops:
        p = pm[o]
        if s & p != p or s & nm[o]:
            return None
        s = (c.apply(s, o) if general else (s & keep[o]) | addm[o])
    return s
