"""Delete-relaxation heuristics over a :class:`Compiled` task.

``h_max``, ``h_add`` and ``h_FF`` share one relaxed exploration: a
generalised Dijkstra over facts with a counter of unsatisfied preconditions
per operator, stopped as soon as every goal fact is settled. ``h_FF``
extracts a relaxed plan from the ``h_add`` best supporters and reports its
applicable operators as *preferred*. LM-cut repeatedly computes ``h_max``,
cuts the justification graph in front of the goal zone and discounts the
cut's cheapest operator; it is admissible.

Every heuristic is a callable ``h(state) -> (value, preferred)`` where value
is ``math.inf`` for a recognised dead end and preferred is a list of
operator ids (empty when the heuristic has none).
"""

from __future__ import annotations

import heapq
import math

from robarch.search.compiled import Compiled, bits

INF = math.inf


class Relaxed:
    """h_max / h_add / h_FF. ``unit=True`` prices every operator at 1."""

    name = "relaxed"

    def __init__(self, c: Compiled, mode: str = "ff", *, unit: bool = False):
        if mode not in ("max", "add", "ff"):
            raise ValueError(mode)
        self.c = c
        self.mode = mode
        self.name = mode
        self.cost = [1.0] * c.n_ops if unit else list(c.cost)
        self.int_costs = all(float(x).is_integer() for x in self.cost)
        if self.int_costs:
            self.cost = [int(x) for x in self.cost]
        self.pre_count = [len(p) for p in c.pre]
        self.inf = [INF] * c.n_facts
        self.is_goal = [False] * c.n_facts
        for g in c.goal:
            self.is_goal[g] = True
        self.n_goals = len(c.goal)
        self.pre_of = c.pre_of
        self.add = c.add
        self.pre = c.pre
        self.neg_mask = c.neg_mask
        self.pre_mask = c.pre_mask

    def explore(self, s: int):
        """Fact costs and best supporters from state ``s`` (settled goals exact)."""
        cost = self.inf[:]
        supp = [-1] * self.c.n_facts
        unsat = self.pre_count[:]
        acc = [0] * self.c.n_ops if self.mode != "max" else None
        ocost = self.cost
        add = self.add
        pre_of = self.pre_of
        is_goal = self.is_goal
        left = self.n_goals
        heap = []
        for f in bits(s):
            cost[f] = 0
            heap.append((0, f))
        for o in self.c.no_pre:
            v = ocost[o]
            for e in add[o]:
                if v < cost[e]:
                    cost[e] = v
                    supp[e] = o
                    heapq.heappush(heap, (v, e))
        heapq.heapify(heap)
        pop, push = heapq.heappop, heapq.heappush
        maxmode = acc is None
        while heap:
            c, f = pop(heap)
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
                    if u == 0:
                        v = c + ocost[o]
                        for e in add[o]:
                            if v < cost[e]:
                                cost[e] = v
                                supp[e] = o
                                push(heap, (v, e))
                else:
                    a = acc[o] + c
                    acc[o] = a
                    if u == 0:
                        v = a + ocost[o]
                        for e in add[o]:
                            if v < cost[e]:
                                cost[e] = v
                                supp[e] = o
                                push(heap, (v, e))
        return cost, supp

    def __call__(self, s: int):
        cost, supp = self.explore(s)
        goal = self.c.goal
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
        h = sum(self.cost[o] for o in marked)
        pm, nm = self.pre_mask, self.neg_mask
        preferred = [o for o in marked if s & pm[o] == pm[o] and not s & nm[o]]
        preferred.sort()
        return h, preferred


class LMCut:
    """The LM-cut heuristic (Helmert & Domshlak 2009): admissible, action costs."""

    name = "lmcut"

    def __init__(self, c: Compiled, *, unit: bool = False):
        self.c = c
        n, m = c.n_facts, c.n_ops
        self.T = n  # artificial fact true in every state
        self.G = n + 1  # artificial goal fact
        self.nf = n + 2
        self.gop = m  # artificial goal operator
        self.no = m + 1
        self.pre = [tuple(p) if p else (self.T,) for p in c.pre] + [tuple(c.goal) if c.goal else (self.T,)]
        self.add = [tuple(a) for a in c.add] + [(self.G,)]
        base = [1.0] * m if unit else list(c.cost)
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

    def _hmax(self, s_facts, cost):
        hm = [INF] * self.nf
        pcf = [-1] * self.no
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
                    v = c + cost[o]
                    for e in add[o]:
                        if v < hm[e]:
                            hm[e] = v
                            push(heap, (v, e))
        return hm, pcf

    def __call__(self, s: int):
        s_facts = bits(s) + [self.T]
        cost = self.base_cost[:]
        h = 0.0
        G = self.G
        while True:
            hm, pcf = self._hmax(s_facts, cost)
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
            # forward from the state, not entering the zone
            by_pcf: dict[int, list[int]] = {}
            for o in range(self.no):
                p = pcf[o]
                if p >= 0:
                    by_pcf.setdefault(p, []).append(o)
            reached = set(s_facts)
            stack = list(s_facts)
            cut = set()
            while stack:
                f = stack.pop()
                for o in by_pcf.get(f, ()):
                    for e in self.add[o]:
                        if e in zone:
                            cut.add(o)
                        elif e not in reached:
                            reached.add(e)
                            stack.append(e)
            m = min(cost[o] for o in cut)
            h += m
            for o in cut:
                cost[o] -= m
        if all(float(x).is_integer() for x in self.base_cost):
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


#: heuristic name -> (constructor, admissible)
HEURISTICS = {
    "ff": (lambda c, unit=False: Relaxed(c, "ff", unit=unit), False),
    "add": (lambda c, unit=False: Relaxed(c, "add", unit=unit), False),
    "max": (lambda c, unit=False: Relaxed(c, "max", unit=unit), True),
    "lmcut": (lambda c, unit=False: LMCut(c, unit=unit), True),
    "blind": (lambda c, unit=False: Blind(c, unit=unit), True),
}
