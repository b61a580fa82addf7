"""Plan improvement by re-planning windows of a plan (large neighbourhood search).

A window ``[i, j)`` of a valid plan is cut out and planned again from the
state before step ``i`` to the *regression* of the rest of the plan: the
facts the suffix ``ops[j:]`` needs true (and false) when it starts. Any
cheaper path to that partial state can replace the window, since the suffix
then runs unchanged. With object symmetries the target is the whole orbit of
that partial state: a path that ends where a renamed suffix (clamp 2 for
clamp 1) runs is as good, and the suffix is renamed accordingly.

Windows start and end where the black variable (the robot's hand) has its
initial value, and are chosen by a seeded generator; the sub-search is lazy
weighted A* with the given heuristic (and lookahead along its plans, see
:func:`robarch.search.engine.lookahead`), pruned at the window's cost and limited
to a state budget, so one attempt is cheap and the result is reproducible.
"""

from __future__ import annotations

import random

from robarch.search.compiled import Compiled, bits
from robarch.search.engine import Budget, Counters, Limit, lazy_greedy, plan_cost, replay


def regress(c: Compiled, suffix: list[int]) -> tuple[int, int]:
    """Facts that must hold (mask) and must not hold (mask) for ``suffix`` to
    be applicable and reach the goal."""
    full = (1 << c.n_facts) - 1
    pos, neg = c.goal_mask, c.goal_neg_mask
    for o in reversed(suffix):
        add = c.add_mask[o]
        deleted = full & ~c.keep_mask[o] & ~add
        pos = (pos & ~add) | c.pre_mask[o]
        neg = (neg & ~deleted) | c.neg_mask[o]
    return pos, neg


class _Sub(Compiled):
    """``c`` with another initial state, and a goal that is any of several
    partial states ``(pos, neg, tag)``; operators are shared, not copied."""

    __slots__ = ("targets", "reached")

    def is_goal(self, s: int) -> bool:
        for pos, neg, tag in self.targets:
            if s & pos == pos and not s & neg:
                self.reached = tag
                return True
        return False


def _subtask(c: Compiled, init: int, targets) -> _Sub:
    sub = object.__new__(_Sub)
    for name in Compiled.__slots__:
        setattr(sub, name, getattr(c, name))
    pos, neg, _ = targets[0]
    sub.init = init
    sub.goal = tuple(bits(pos))
    sub.goal_mask = pos
    sub.goal_neg_mask = neg
    sub.targets = targets
    sub.reached = None
    return sub


class OperatorImages:
    """Operators under the fact permutations of a symmetry group."""

    def __init__(self, c: Compiled, sym):
        full = (1 << c.n_facts) - 1
        self.c = c
        self.elements = tuple(sym.elements) if sym else ()
        self.index = {(c.pre_mask[o], c.neg_mask[o], c.add_mask[o], full & ~c.keep_mask[o]): o for o in range(c.n_ops)}
        self.full = full

    def image(self, p, o: int) -> int | None:
        c = self.c
        return self.index.get((p(c.pre_mask[o]), p(c.neg_mask[o]), p(c.add_mask[o]), p(self.full & ~c.keep_mask[o])))


def improve_windows(
    c: Compiled,
    ops: list[int],
    make_h,
    *,
    var,
    budget: Budget,
    rng: random.Random,
    attempts: int,
    max_states: int = 20_000,
    weight: float = 2.0,
    sym=None,
    images: OperatorImages | None = None,
    counters: Counters | None = None,
) -> list[int]:
    """Up to ``attempts`` window re-plans on ``ops``; returns the cheapest valid
    plan found (``ops`` itself when none is cheaper). Raises :class:`Limit`
    only for the deadline of ``budget``."""
    counters = counters if counters is not None else Counters()
    keep, addm = c.keep_mask, c.add_mask
    home = next((f for f in var.facts if (c.init >> f) & 1), None) if var is not None else None
    if images is None and sym:
        images = OperatorImages(c, sym)
    ops = list(ops)
    for _ in range(attempts):
        n = len(ops)
        states = [c.init]
        for o in ops:
            states.append((states[-1] & keep[o]) | addm[o])
        cuts = [k for k in range(n + 1) if home is None or (states[k] >> home) & 1]
        if len(cuts) < 2:
            break
        a = rng.randrange(len(cuts) - 1)
        span = rng.choice((8, 16, 24, 40, 64))
        ends = [k for k in cuts[a + 1:] if k - cuts[a] <= span] or [cuts[a + 1]]
        i, j = cuts[a], rng.choice(ends)
        window_cost = plan_cost(c, ops[i:j])
        suffix = ops[j:]
        pos, neg = regress(c, suffix)
        targets = [(pos, neg, None)]
        if images is not None:
            for p in images.elements:
                t = (p(pos), p(neg), p)
                if t[:2] != (pos, neg):
                    targets.append(t)
        sub = _subtask(c, states[i], targets)
        h = make_h(sub)
        try:
            out = lazy_greedy(sub, h, budget=Budget(budget.deadline, max_states), counters=counters, weight=weight,
                              bound=window_cost, sym=sym, look=True)
        except Limit as exc:
            if exc.kind == "time":
                raise
            continue
        if out.ops is None:
            continue
        p = sub.reached
        if p is not None:
            renamed = [images.image(p, o) for o in suffix]
            if any(o is None for o in renamed):
                continue
            suffix = renamed
        new = ops[:i] + out.ops + suffix
        if not replay(c, new)[0]:
            raise AssertionError("a re-planned window broke the plan")  # a bug, never bad input
        if plan_cost(c, new) < plan_cost(c, ops) - 1e-9:
            ops = new
    return ops
