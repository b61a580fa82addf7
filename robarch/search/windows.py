"""Plan improvement by re-planning windows of a plan (large neighbourhood search).

A window ``[i, j)`` of a valid plan is cut out and planned again from the
state before step ``i`` to the *regression* of the rest of the plan: the
facts the suffix ``ops[j:]`` needs true (and false) when it starts. Any
cheaper path to that partial state can replace the window, since the suffix
then runs unchanged. The sub-search is a weighted A* with the search's own
heuristic, bounded by the window's cost (only strictly cheaper paths count)
and by a small state budget, so each attempt is cheap; windows are chosen by
a seeded random generator, so the same seed gives the same plans.

Short windows repair local detours; windows that end at the goal let the
sub-search re-route the whole tail of the plan (e.g. which clamp goes where).
"""

from __future__ import annotations

import random

from robarch.search.compiled import Compiled, bits
from robarch.search.engine import Budget, Counters, Limit, eager, plan_cost


def regress(c: Compiled, suffix: list[int]) -> tuple[int, int]:
    """Facts that must hold (mask) and must not hold (mask) for ``suffix`` to
    be applicable and reach the goal."""
    pos, neg = c.goal_mask, c.goal_neg_mask
    for o in reversed(suffix):
        add, keep = c.add_mask[o], c.keep_mask[o]
        deleted = ~keep & ~add
        pos = (pos & ~add) | c.pre_mask[o]
        neg = (neg & ~deleted) | c.neg_mask[o]
    return pos, neg


def subtask(c: Compiled, init: int, goal: int, goal_neg: int) -> Compiled:
    """``c`` with another initial state and goal (operators shared, not copied)."""
    sub = object.__new__(Compiled)
    for name in Compiled.__slots__:
        setattr(sub, name, getattr(c, name))
    sub.init = init
    sub.goal = tuple(bits(goal))
    sub.goal_mask = goal
    sub.goal_neg_mask = goal_neg
    return sub


def improve_windows(
    c: Compiled,
    ops: list[int],
    make_h,
    *,
    budget: Budget,
    rng: random.Random,
    attempts: int,
    max_states: int = 3000,
    weight: float = 1.5,
    counters: Counters | None = None,
) -> list[int]:
    """Up to ``attempts`` window re-plans on ``ops``; returns the cheapest valid
    plan found (``ops`` itself when none is cheaper). Raises :class:`Limit`
    only for the deadline of ``budget``."""
    counters = counters if counters is not None else Counters()
    keep, addm = c.keep_mask, c.add_mask
    ops = list(ops)
    for _ in range(attempts):
        n = len(ops)
        if n < 2:
            break
        states = [c.init]
        for o in ops:
            states.append((states[-1] & keep[o]) | addm[o])
        length = min(n, rng.choice((8, 16, 24, 32, 48, n)))
        i = rng.randrange(0, n - length + 1)
        j = i + length
        window_cost = plan_cost(c, ops[i:j])
        pos, neg = regress(c, ops[j:])
        sub = subtask(c, states[i], pos, neg)
        h = make_h(sub)
        local = Budget(budget.deadline, max_states)
        try:
            out = eager(sub, h, weight=weight, bound=window_cost - 1e-9, budget=local, counters=counters)
        except Limit as exc:
            if exc.kind == "time":
                raise
            continue
        if out.ops is None:
            continue
        new = ops[:i] + out.ops + ops[j:]
        if plan_cost(c, new) < plan_cost(c, ops) - 1e-9:
            ops = new
    return ops
