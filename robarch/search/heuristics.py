"""Delete-relaxation heuristics over a :class:`Compiled` task.

``h_max``, ``h_add`` and ``h_FF`` share one relaxed exploration: a
generalised Dijkstra over facts with a counter of unsatisfied preconditions
per operator, stopped as soon as every goal fact is settled. ``h_FF``
extracts a relaxed plan from the ``h_add`` best supporters and reports its
applicable operators as *preferred*. LM-cut repeatedly computes ``h_max``,
cuts the justification graph in front of the goal zone and discounts the
cut's cheapest operator; it is admissible.

On tasks with conditional effects or axioms the relaxed explorations run
over the task's relaxed operators (:class:`~robarch.search.compiled.Compiled`
``rx_*``): one per operator, one more per conditional effect (the
operator's precondition and the effect's condition, the operator's cost)
and one per axiom (cost 0); h_FF counts each real operator of its relaxed
plan once. h_max stays admissible that way; LM-cut is computed on it only
when there are no conditional effects (axioms are zero-cost operators, which
keeps it admissible) and is h_max otherwise (a conditional effect split off
as its own operator could be cut, and paid for, twice).

Every heuristic is a callable ``h(state) -> (value, preferred)`` where value
is ``math.inf`` for a recognised dead end and preferred is a list of
operator ids (empty when the heuristic has none).
"""

from __future__ import annotations

import heapq
import math

from robarch.search.compiled import Compiled, bits

INF = math.inf
#: red-black heuristic: black-variable paths kept per heuristic instance before the cache is cleared
PATH_CACHE = 200_000


class Relaxed:
    """h_max / h_add / h_FF. ``unit=True`` prices every operator at 1."""

    name = "relaxed"

    def __init__(self, c: Compiled, mode: str = "ff", *, unit: bool = False, fifo: bool = False):
        if mode not in ("max", "add", "ff"):
            raise ValueError(mode)
        self.c = c
        #: facts of equal cost settle in the order they were reached (else the lower fact id first): the best
        #: supporters, so h_FF's relaxed plan and preferred operators, follow the exploration's order
        self.fifo = fifo
        self.mode = mode
        self.name = mode
        #: the last evaluation's relaxed plan in relaxed-cost order (FF only), for lookahead
        self.last_plan: list[int] = []
        base = [1.0] * c.n_ops if unit else list(c.cost)
        self.owner = c.rx_owner
        self.cost = base if not c.general else [0.0 if o < 0 else base[o] for o in c.rx_owner]
        self.int_costs = all(float(x).is_integer() for x in self.cost)
        if self.int_costs:
            self.cost = [int(x) for x in self.cost]
        self.pre_count = [len(p) for p in c.rx_pre]
        self.inf = [INF] * c.rx_nf
        self.is_goal = [False] * c.rx_nf
        for g in c.goal:
            self.is_goal[g] = True
        self.n_goals = len(c.goal)
        self.pre_of = c.rx_pre_of
        self.add = c.rx_add
        self.pre = c.rx_pre
        self.no_pre = c.rx_no_pre
        self.general = c.general
        self.neg_mask = c.neg_mask
        self.pre_mask = c.pre_mask

    def explore(self, s: int):
        """Fact costs and best supporters from state ``s`` (settled goals exact). Heap entries are
        (cost, tie, fact): ``tie`` is the fact itself, or with :attr:`fifo` an arrival counter."""
        cost = self.inf[:]
        supp = [-1] * self.c.rx_nf
        unsat = self.pre_count[:]
        acc = [0] * self.c.rx_n if self.mode != "max" else None
        ocost = self.cost
        add = self.add
        pre_of = self.pre_of
        is_goal = self.is_goal
        fifo = self.fifo
        left = self.n_goals
        heap = []
        n = 0
        for f in bits(self.c.relaxed_state(s) if self.c.comp else s):
            cost[f] = 0
            heap.append((0, n if fifo else f, f))
            n += 1
        for o in self.no_pre:
            v = ocost[o]
            for e in add[o]:
                if v < cost[e]:
                    cost[e] = v
                    supp[e] = o
                    heap.append((v, n if fifo else e, e))
                    n += 1
        heapq.heapify(heap)
        pop, push = heapq.heappop, heapq.heappush
        maxmode = acc is None
        while heap:
            c, _, f = pop(heap)
            if c > cost[f]:
                continue
            if is_goal[f]:
                left -= 1
                if left == 0:
                    break
            for o in pre_of[f]:
                u = unsat[o] - 1
                unsat[o] = u
                if maxmode:
                    if u:
                        continue
                    v = c + ocost[o]
                else:
                    a = acc[o] + c
                    acc[o] = a
                    if u:
                        continue
                    v = a + ocost[o]
                for e in add[o]:
                    if v < cost[e]:
                        cost[e] = v
                        supp[e] = o
                        push(heap, (v, n if fifo else e, e))
                        n += 1
        return cost, supp

    def __call__(self, s: int):
        cost, supp = self.explore(s)
        goal = self.c.goal
        self.last_plan = []
        if self.mode == "max":
            h = max((cost[g] for g in goal), default=0)
            return h, []
        if self.mode == "add":
            h = sum(cost[g] for g in goal)
            return h, []
        # FF: relaxed plan from the best supporters
        for g in goal:
            if cost[g] == INF:
                return INF, []
        marked = set()
        s0 = s
        s = self.c.relaxed_state(s) if self.c.comp else s
        todo = [g for g in goal if not (s >> g) & 1]
        seen = set(todo)
        pre = self.pre
        while todo:
            f = todo.pop()
            if (s >> f) & 1:
                continue
            o = supp[f]
            if o in marked:
                continue
            marked.add(o)
            for p in pre[o]:
                if p not in seen and not (s >> p) & 1:
                    seen.add(p)
                    todo.append(p)
        order = sorted(marked, key=lambda o: (max((cost[p] for p in pre[o]), default=0), o))
        if self.general:
            # relaxed operators to the real ones, each counted once; axioms dropped
            owner = self.owner
            order = [o for o in dict.fromkeys(owner[k] for k in order) if o >= 0]
            marked = set(order)
            h = sum(self.cost[o] for o in marked)  # a real operator's first relaxed operator has its cost
        else:
            h = sum(self.cost[o] for o in marked)
        self.last_plan = order
        pm, nm = self.pre_mask, self.neg_mask
        s = s0
        preferred = [o for o in marked if s & pm[o] == pm[o] and not s & nm[o]]
        preferred.sort()
        return h, preferred


class LMCut:
    """The LM-cut heuristic (Helmert & Domshlak 2009): admissible, action costs."""

    name = "lmcut"

    def __init__(self, c: Compiled, *, unit: bool = False):
        self.c = c
        #: h_max stands in on tasks with conditional effects (see the module docstring)
        self.fallback = Relaxed(c, "max", unit=unit) if c.has_cond else None
        n, m = c.rx_nf, c.rx_n
        self.T = n  # artificial fact true in every state
        self.G = n + 1  # artificial goal fact
        self.nf = n + 2
        self.gop = m  # artificial goal operator
        self.no = m + 1
        self.pre = [tuple(p) if p else (self.T,) for p in c.rx_pre] + [tuple(c.goal) if c.goal else (self.T,)]
        self.add = [tuple(a) for a in c.rx_add] + [(self.G,)]
        base = [1.0] * c.n_ops if unit else list(c.cost)
        base = [0.0 if o < 0 else base[o] for o in c.rx_owner]
        self.base_cost = base + [0.0]
        self.pre_of = [[] for _ in range(self.nf)]
        for o, p in enumerate(self.pre):
            for f in p:
                self.pre_of[f].append(o)
        self.add_of = [[] for _ in range(self.nf)]
        for o, a in enumerate(self.add):
            for f in a:
                self.add_of[f].append(o)
        self.pre_count = [len(p) for p in self.pre]
        self.int_costs = all(float(x).is_integer() for x in self.base_cost)

    def _hmax(self, s_facts, cost):
        """h_max from the facts ``s_facts``: fact values, each operator's
        precondition choice (its costliest precondition) and that value."""
        hm = [INF] * self.nf
        pcf = [-1] * self.no
        opv = [INF] * self.no
        unsat = self.pre_count[:]
        heap = [(0, f) for f in s_facts]
        for f in s_facts:
            hm[f] = 0
        heapq.heapify(heap)
        pre_of, add = self.pre_of, self.add
        pop, push = heapq.heappop, heapq.heappush
        while heap:
            c, f = pop(heap)
            if c > hm[f]:
                continue
            for o in pre_of[f]:
                unsat[o] -= 1
                if unsat[o] == 0:
                    pcf[o] = f
                    opv[o] = c
                    v = c + cost[o]
                    for e in add[o]:
                        if v < hm[e]:
                            hm[e] = v
                            push(heap, (v, e))
        return hm, pcf, opv

    def _decrease(self, hm, pcf, opv, cost, cut) -> None:
        """h_max again after the costs of ``cut`` went down: values only fall,
        so they are propagated from the cut's effects (incremental h_max, as
        Fast Downward's LM-cut does), re-choosing the precondition of an
        operator whose chosen one fell."""
        heap = []
        add, pre, pre_of = self.add, self.pre, self.pre_of
        push, pop = heapq.heappush, heapq.heappop
        for o in cut:
            if pcf[o] < 0:
                continue
            v = opv[o] + cost[o]
            for e in add[o]:
                if v < hm[e]:
                    hm[e] = v
                    push(heap, (v, e))
        while heap:
            v, f = pop(heap)
            if v > hm[f]:
                continue
            for o in pre_of[f]:
                if pcf[o] != f:
                    continue
                best, bp = -1.0, -1
                for p in pre[o]:
                    x = hm[p]
                    if x > best:
                        best, bp = x, p
                pcf[o] = bp
                if best < opv[o]:
                    opv[o] = best
                    w = best + cost[o]
                    for e in add[o]:
                        if w < hm[e]:
                            hm[e] = w
                            push(heap, (w, e))

    def __call__(self, s: int, cuts: list | None = None):
        """``(h, [])``; with ``cuts`` (a list) each cut's operators are appended
        to it: disjunctive action landmarks (relaxed operator ids)."""
        if self.fallback is not None:
            return self.fallback(s)
        s_facts = bits(self.c.relaxed_state(s) if self.c.comp else s) + [self.T]
        cost = self.base_cost[:]
        h = 0.0
        G = self.G
        hm, pcf, opv = self._hmax(s_facts, cost)
        while True:
            if hm[G] == INF:
                return INF, []
            if hm[G] == 0:
                break
            # goal zone: facts reaching G through zero-cost justification edges
            zone = {G}
            stack = [G]
            while stack:
                f = stack.pop()
                for o in self.add_of[f]:
                    p = pcf[o]
                    if p >= 0 and cost[o] == 0 and p not in zone:
                        zone.add(p)
                        stack.append(p)
            # forward from the state along the justification graph (an operator
            # is entered from its chosen precondition), not entering the zone
            reached = set(s_facts)
            stack = list(s_facts)
            cut = set()
            pre_of, add = self.pre_of, self.add
            while stack:
                f = stack.pop()
                for o in pre_of[f]:
                    if pcf[o] != f:
                        continue
                    for e in add[o]:
                        if e in zone:
                            cut.add(o)
                        elif e not in reached:
                            reached.add(e)
                            stack.append(e)
            m = min(cost[o] for o in cut)
            if cuts is not None:
                cuts.append(sorted(o for o in cut if o != self.gop))
            h += m
            for o in cut:
                cost[o] -= m
            self._decrease(hm, pcf, opv, cost, cut)
        if self.int_costs:
            h = int(round(h))
        return h, []


class Blind:
    """0 on goal states, the cheapest operator cost elsewhere (admissible)."""

    name = "blind"

    def __init__(self, c: Compiled, *, unit: bool = False):
        self.c = c
        self.min_cost = 1 if unit else min((x for x in c.cost), default=0)

    def __call__(self, s: int):
        return (0 if self.c.is_goal(s) else self.min_cost), []


class GoalCount:
    """The number of goal facts not yet right (true ones missing, false ones
    present): no exploration at all, so an evaluation costs one popcount.
    The period walk plans its gaps with it (a gap's target is a handful of
    facts, each usually one action away); not admissible."""

    name = "goalcount"

    def __init__(self, c: Compiled):
        self.pos = c.goal_mask
        self.neg = c.goal_neg_mask

    def __call__(self, s: int):
        return (self.pos & ~s).bit_count() + (self.neg & s).bit_count(), []


#: heuristic name -> (constructor, admissible)
HEURISTICS = {
    "ff": (lambda c, unit=False: Relaxed(c, "ff", unit=unit), False),
    "add": (lambda c, unit=False: Relaxed(c, "add", unit=unit), False),
    "max": (lambda c, unit=False: Relaxed(c, "max", unit=unit), True),
    "lmcut": (lambda c, unit=False: LMCut(c, unit=unit), True),
    "blind": (lambda c, unit=False: Blind(c, unit=unit), True),
    "rb": (lambda c, unit=False: RedBlack(c, unit=unit), False),
}


class RedBlack:
    """Red-black relaxed-plan heuristic with one black variable.

    The task's exactly-one group that most operators mention (what the robot
    holds, found by :func:`robarch.search.invariants.black_variable`) keeps
    its real semantics: it has one value at a time. Every other fact is red
    (delete-relaxed). The h_FF relaxed plan is executed in red-black
    semantics: operators run as soon as their red preconditions hold, those
    needing the black value the variable has first; when none can run, the
    shortest path in the black variable's transition graph (over transitions
    whose red preconditions hold) to a value some waiting operator needs is
    inserted. Operators the relaxed plan chose only to reach a black value
    are left to those paths. The value is the cost of the whole sequence, so
    each change of tool (put one down, pick another up) is counted where
    h_FF counts it at most once. Preferred operators are the sequence's
    operators applicable in the state. Without such a group it is h_FF.
    """

    name = "rb"
    #: preferred operators come in a meaningful order (successors follow it)
    ordered = True

    def __init__(self, c: Compiled, *, unit: bool = False, variable=None):
        from robarch.search.invariants import black_variable

        self.c = c
        #: the last evaluation's red-black sequence (operator ids), for lookahead
        self.last_plan: list[int] = []
        self.ff = Relaxed(c, "ff", unit=unit)
        self.cost = self.ff.cost
        self.var = variable if variable is not None else black_variable(c)
        if self.var is None:
            return
        values = self.var.facts
        self.black_mask = 0
        for f in values:
            self.black_mask |= 1 << f
        red_keep = ~self.black_mask
        self.red_pre = [pm & red_keep for pm in c.pre_mask]
        self.red_add = [am & red_keep for am in c.add_mask]
        # black precondition (fact id or -1) and black effect (fact id or -1)
        self.bpre = [-1] * c.n_ops
        self.bpost = [-1] * c.n_ops
        for o, f, t in self.var.transitions:
            self.bpre[o] = f
            self.bpost[o] = t
        for o in self.var.prevails:
            self.bpre[o] = next(f for f in c.pre[o] if (self.black_mask >> f) & 1)
        # transitions by source value and target, cheapest first:
        # {from: [(to, [(cost, operator, red precondition mask), ...]), ...]}
        edges: dict[int, dict[int, list]] = {f: {} for f in values}
        for o, f, t in self.var.transitions:
            edges[f].setdefault(t, []).append((self.cost[o], o, self.red_pre[o]))
        self.out = {f: [(t, sorted(lst)) for t, lst in sorted(d.items())] for f, d in edges.items()}
        tcosts = {self.cost[o] for o, _, _ in self.var.transitions}
        #: the cost every transition has, when they all cost the same (> 0)
        self.uniform = tcosts.pop() if len(tcosts) == 1 and min(tcosts) > 0 else 0
        self.black_goal = [g for g in c.goal if (self.black_mask >> g) & 1]
        #: the red facts any transition requires: all that a path depends on
        self.transition_mask = 0
        for o, _, _ in self.var.transitions:
            self.transition_mask |= self.red_pre[o]
        #: paths found, by (value, targets, the red facts transitions require)
        self.paths: dict = {}

    def _path(self, R: int, b: int, targets):
        """Cheapest transition sequence from value ``b`` to one of ``targets``
        using transitions whose red preconditions hold in ``R`` (cached: the
        answer depends on ``R`` only through :attr:`transition_mask`)."""
        key = (b, frozenset(targets), R & self.transition_mask)
        found = self.paths.get(key)
        if found is None:
            if len(self.paths) >= PATH_CACHE:
                self.paths.clear()
            d, path = self._search_path(R, b, targets)
            found = self.paths[key] = (d, None if path is None else tuple(path))
        return found

    def _search_path(self, R: int, b: int, targets):
        out = self.out
        if self.uniform:
            # all transitions cost the same: breadth-first by layers, nodes in
            # ascending order (the same path Dijkstra's (cost, value) order finds)
            if b in targets:
                return 0, []
            back = {b: None}
            layer = [b]
            d = 0
            while layer:
                d += self.uniform
                nxt = []
                for v in layer:
                    for t, lst in out[v]:
                        if t in back:
                            continue
                        for _, o, rp in lst:
                            if R & rp == rp:
                                back[t] = (o, v)
                                nxt.append(t)
                                break
                hits = [t for t in nxt if t in targets]
                if hits:
                    v = min(hits)
                    return d, _walk_back(back, v, b)
                nxt.sort()
                layer = nxt
            return INF, None
        dist = {b: 0}
        back = {}
        heap = [(0, b)]
        pop, push = heapq.heappop, heapq.heappush
        while heap:
            d, v = pop(heap)
            if d > dist[v]:
                continue
            if v in targets:
                return d, _walk_back(back, v, b)
            for t, lst in out[v]:
                for oc, o, rp in lst:
                    if R & rp == rp:
                        d2 = d + oc
                        if d2 < dist.get(t, INF):
                            dist[t] = d2
                            back[t] = (o, v)
                            push(heap, (d2, t))
                        break
        return INF, None

    def __call__(self, s: int):
        if self.var is None:
            out = self.ff(s)
            self.last_plan = self.ff.last_plan
            return out
        c = self.c
        self.last_plan = []
        fcost, supp = self.ff.explore(s)
        goal = c.goal
        for g in goal:
            if fcost[g] == INF:
                return INF, []
        # relaxed plan, remembering whether an operator supports a red fact
        black = self.black_mask
        marked: dict[int, bool] = {}
        todo = [g for g in goal if not (s >> g) & 1]
        seen = set(todo)
        pre = c.pre
        while todo:
            f = todo.pop()
            o = supp[f]
            red = not (black >> f) & 1
            if o in marked:
                if red:
                    marked[o] = True
                continue
            marked[o] = red
            for p in pre[o]:
                if p not in seen and not (s >> p) & 1:
                    seen.add(p)
                    todo.append(p)
        # operators kept: those supporting a red fact, in relaxed-cost order
        bpre, bpost, red_pre, red_add, cost = self.bpre, self.bpost, self.red_pre, self.red_add, self.cost
        keep = [o for o, red in marked.items() if red]
        keep.sort(key=lambda o: (max((fcost[p] for p in pre[o]), default=0), o))
        R = s
        bv = s & black
        b = (bv & -bv).bit_length() - 1 if bv else -1
        h = 0
        seq: list[int] = []
        free: list[int] = []  # ready, no black precondition
        prev: dict[int, list[int]] = {}  # ready, needing a black value they keep
        chg: dict[int, list[int]] = {}  # ready, changing the black value
        unsat: dict[int, int] = {}
        waiting: dict[int, list[int]] = {}

        def ready(o):
            v = bpre[o]
            if v == -1:
                free.append(o)
            elif bpost[o] == -1:
                prev.setdefault(v, []).append(o)
            else:
                chg.setdefault(v, []).append(o)

        for o in reversed(keep):
            miss = red_pre[o] & ~R
            if miss:
                unsat[o] = miss.bit_count()
                for p in bits(miss):
                    waiting.setdefault(p, []).append(o)
            else:
                ready(o)
        left = len(keep)

        def run(o):
            nonlocal R, h
            new = red_add[o] & ~R
            R |= new
            h += cost[o]
            seq.append(o)
            while new:
                low = new & -new
                new ^= low
                for o2 in waiting.pop(low.bit_length() - 1, ()):
                    u = unsat[o2] - 1
                    unsat[o2] = u
                    if u == 0:
                        ready(o2)

        while left:
            while True:
                if free:
                    run(free.pop())
                    left -= 1
                    continue
                lst = prev.get(b)
                if lst:
                    run(lst.pop())
                    left -= 1
                    continue
                break
            if not left:
                break
            lst = chg.get(b)
            if lst:
                o = lst.pop()
                run(o)
                left -= 1
                b = bpost[o]
                continue
            targets = {v for v, l in prev.items() if l} | {v for v, l in chg.items() if l}
            if not targets:
                # the relaxed plan cannot be followed: count what is left
                h += sum(cost[o] for o in unsat if unsat[o] > 0)
                break
            d, path = self._path(R, b, targets)
            if path is None:
                # no transition sequence whose red preconditions hold yet:
                # count what is left as h_FF would, the relaxed plan's
                # operators not run yet and those it chose only to reach a
                # black value (without them h drops below its neighbours')
                h += sum(cost[o] for o in keep if o not in seq)
                h += sum(cost[o] for o, red in marked.items() if not red)
                break
            for o in path:
                run(o)
            h -= sum(cost[o] for o in path)
            h += d
            b = bpost[path[-1]]
        if self.black_goal and b not in self.black_goal:
            d, path = self._path(R, b, set(self.black_goal))
            if path is not None:
                h += d
                seq.extend(path)
        self.last_plan = seq
        pm, nm = c.pre_mask, c.neg_mask
        # in the order the sequence uses them: work at the current value first;
        # operators needing the black variable only up to its first change
        first = next((i for i, o in enumerate(seq) if bpost[o] != -1), len(seq))
        preferred = list(dict.fromkeys(
            o for i, o in enumerate(seq) if (i <= first or bpre[o] == -1) and s & pm[o] == pm[o] and not s & nm[o]))
        return h, preferred


def _walk_back(back: dict, v: int, b: int) -> list[int]:
    """The operators from ``b`` to ``v`` along ``back`` (value -> (operator, previous value))."""
    path = []
    while v != b:
        o, v = back[v]
        path.append(o)
    path.reverse()
    return path


class LayeredFF:
    """h_FF over relaxed planning graph layers (Hoffmann & Nebel's original
    extraction), vectorised with numpy for large tasks: each layer is one
    product of the precondition matrix with the reached facts. Unit costs
    (what greedy searches use); achievers are chosen by FF's difficulty (the
    sum of their preconditions' levels), ties to the lowest operator id; the
    preferred operators are FF's helpful actions (applicable operators adding
    a goal of the first layer). Used by LAMA when ``rx_n * rx_nf`` is at least
    :data:`LAYERED_MIN` (and at most :data:`LAYERED_MAX`), where the
    generalised Dijkstra of :class:`Relaxed` costs milliseconds per state."""

    name = "ff"

    def __init__(self, c: Compiled):
        import numpy as np

        self.np = np
        self.c = c
        n, nf = c.rx_n, c.rx_nf
        self.pre = np.zeros((n, nf), dtype=np.float32)
        self.addm = np.zeros((n, nf), dtype=bool)
        for k, p in enumerate(c.rx_pre):
            self.pre[k, list(p)] = 1.0
        for k, a in enumerate(c.rx_add):
            self.addm[k, list(a)] = True
        self.need = self.pre.sum(axis=1) - 0.5
        self.goal = np.array(sorted(c.goal), dtype=np.int64)
        self.achievers = [[] for _ in range(nf)]
        for k, a in enumerate(c.rx_add):
            for f in a:
                self.achievers[f].append(k)
        self.owner = c.rx_owner
        self.last_plan: list[int] = []

    def __call__(self, s: int):
        np, c = self.np, self.c
        rs = c.relaxed_state(s) if c.comp else s
        nf = c.rx_nf
        reached = np.zeros(nf, dtype=bool)
        idx = bits(rs)
        reached[idx] = True
        flev = np.full(nf, -1, dtype=np.int64)
        flev[idx] = 0
        olev = np.full(c.rx_n, -1, dtype=np.int64)
        fired = np.zeros(c.rx_n, dtype=bool)
        layer = 0
        goal = self.goal
        while not reached[goal].all():
            sat = self.pre @ reached.astype(np.float32)
            new = (sat >= self.need) & ~fired
            if not new.any():
                self.last_plan = []
                return INF, []
            olev[new] = layer
            fired |= new
            newf = self.addm[new].any(axis=0) & ~reached
            if not newf.any():
                self.last_plan = []
                return INF, []
            layer += 1
            flev[newf] = layer
            reached |= newf
        # extraction, from the last layer down
        flev_l = flev.tolist()
        olev_l = olev.tolist()
        pre = c.rx_pre
        goals: dict[int, set[int]] = {}
        for g in goal.tolist():
            if flev_l[g] > 0:
                goals.setdefault(flev_l[g], set()).add(g)
        true_at: dict[int, set[int]] = {}
        chosen: list[tuple[int, int]] = []
        for i in range(layer, 0, -1):
            for g in sorted(goals.get(i, ())):
                if g in true_at.get(i, ()):
                    continue
                best, best_key = -1, None
                for k in self.achievers[g]:
                    if olev_l[k] == i - 1:
                        key = (sum(flev_l[p] for p in pre[k]), k)
                        if best_key is None or key < best_key:
                            best, best_key = k, key
                chosen.append((i - 1, best))
                for p in pre[best]:
                    lp = flev_l[p]
                    if lp > 0 and p not in true_at.get(i - 1, ()):
                        goals.setdefault(lp, set()).add(p)
                for e in c.rx_add[best]:
                    true_at.setdefault(i, set()).add(e)
                    true_at.setdefault(i - 1, set()).add(e)
        chosen.sort()
        owners = [o for o in dict.fromkeys(self.owner[k] for _, k in chosen) if o >= 0]
        self.last_plan = owners
        first = goals.get(1, set())
        pm, nm = c.pre_mask, c.neg_mask
        helpful = sorted({self.owner[k] for k in np.flatnonzero(olev == 0).tolist()
                          if self.owner[k] >= 0 and any(e in first for e in c.rx_add[k])})
        helpful = [o for o in helpful if s & pm[o] == pm[o] and not s & nm[o]]
        return len(chosen) if c.general else len(owners), helpful


#: LayeredFF is used by LAMA on tasks with at least / at most this many (relaxed operator, fact) pairs; below,
#: h_FF with ties by arrival (4,000,000 since issue 15's fourth session, was 200,000: on bench/domains up to size 5,
#: largest 2,037,420 pairs, the Dijkstra guided better — parking-3 15,674 → 251 expansions, `robarch plan` 7.67 →
#: 0.46 s — and was as fast but on delivery-adl-5, 1.03 → 1.24 s; larger tasks not measured)
LAYERED_MIN = 4_000_000
LAYERED_MAX = 20_000_000
