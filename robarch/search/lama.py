"""LAMA's first search (Richter & Westphal 2010): lazy greedy best-first
search over two heuristics, h_FF and the landmark count, with four open
lists (each heuristic, and each heuristic restricted to successors reached
by a preferred operator of either), chosen in turn by an alternation that
favours the preferred lists ``boost`` times whenever either heuristic
reaches a new best value. Evaluation is deferred: successors enter the
lists with their parent's values and are evaluated when popped. Operators
count 1 each (plan length), as in LAMA's first iteration. h_FF's exploration
breaks ties between facts of equal cost by arrival (``Relaxed(fifo=True)``):
its best supporters, and so the preferred operators the boosted lists follow,
are those reached first (with the lower fact id first instead, parking-3 of
bench/domains took 15,674 expansions instead of 251). On very large tasks h_FF
is computed over relaxed planning graph layers with numpy
(:class:`~robarch.search.heuristics.LayeredFF`).

:class:`Lama` is the search as an object: :meth:`Lama.step` expands one
state; :meth:`Lama.run` steps until a plan, exhaustion or the budget.
"""

from __future__ import annotations

import heapq
import math
import random

from robarch.search.compiled import Compiled
from robarch.search.engine import Budget, Counters, Outcome, _successors, _trace
from robarch.search.heuristics import LAYERED_MAX, LAYERED_MIN, LayeredFF, Relaxed
from robarch.search.landmarks import LandmarkCount

INF = math.inf


class Lama:
    """Lazy GBFS with h_FF and the landmark count in alternating open lists."""

    def __init__(self, c: Compiled, *, budget: Budget, counters: Counters, rng: random.Random | None = None,
                 boost: int = 1000, ff=None, lm: LandmarkCount | None = None):
        self.c = c
        self.budget = budget
        self.counters = counters
        self.rng = rng
        self.boost = boost
        if ff is None:
            size = c.rx_n * c.rx_nf
            ff = LayeredFF(c) if LAYERED_MIN <= size <= LAYERED_MAX else Relaxed(c, "ff", unit=True, fifo=True)
        self.ff = ff
        self.lm = lm if lm is not None else LandmarkCount(c)
        self.states = [c.init]
        self.parent = [-1]
        self.via = [-1]
        self.accepted = [self.lm.initial(c.init)]
        self.closed: set[int] = set()
        # open lists: ff, ff preferred, lm, lm preferred; entries (h, tick, sid)
        self.open: list[list] = [[(0, 0, 0)], [], [(0, 0, 0)], []]
        self.prio = [0, 0, 0, 0]
        self.best = [INF, INF]
        self.tick = 1

    def _pop(self) -> int | None:
        while True:
            live = [i for i in range(4) if self.open[i]]
            if not live:
                return None
            i = min(live, key=lambda k: (self.prio[k], k))
            self.prio[i] += 1
            _, _, sid = heapq.heappop(self.open[i])
            if self.states[sid] not in self.closed:
                return sid

    def step(self) -> Outcome | None:
        """Expand one state: an Outcome when the search ends, else None."""
        sid = self._pop()
        if sid is None:
            return Outcome(None, True)
        c = self.c
        s = self.states[sid]
        self.closed.add(s)
        if c.is_goal(s):
            return Outcome(_trace(self.parent, self.via, sid), False)
        p = self.parent[sid]
        if p >= 0:
            self.accepted[sid] = self.lm.progress(self.accepted[p], s)
        acc = self.accepted[sid]
        hf, pf = self.ff(s)
        self.counters.evaluated += 1
        if hf == INF:
            return None
        hl, pl = self.lm(s, acc)
        self.counters.expanded += 1
        if self.counters.expanded & 127 == 0:
            self.budget.check(len(self.states))
        if hf < self.best[0] or hl < self.best[1]:
            self.best = [min(hf, self.best[0]), min(hl, self.best[1])]
            self.prio[1] -= self.boost
            self.prio[3] -= self.boost
        pref = set(pf) | set(pl)
        push = heapq.heappush
        for o in _successors(c, s, self.rng):
            t = c.apply(s, o)
            if t in self.closed:
                continue
            self.counters.generated += 1
            tid = len(self.states)
            self.states.append(t)
            self.parent.append(sid)
            self.via.append(o)
            self.accepted.append(acc)  # progressed when the state is evaluated
            tick = self.tick
            self.tick += 1
            push(self.open[0], (hf, tick, tid))
            push(self.open[2], (hl, tick, tid))
            if o in pref:
                push(self.open[1], (hf, tick, tid))
                push(self.open[3], (hl, tick, tid))
        return None

    def run(self) -> Outcome:
        while True:
            out = self.step()
            if out is not None:
                return out


def lama(c: Compiled, *, budget: Budget, counters: Counters, rng: random.Random | None = None) -> Outcome:
    """Run :class:`Lama` on ``c`` (raises :class:`~robarch.search.engine.Limit` at the budget)."""
    return Lama(c, budget=budget, counters=counters, rng=rng).run()
