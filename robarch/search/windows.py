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

:func:`improve_visit_windows` chooses the windows systematically instead:
every stretch of the plan that spans two or three consecutive visits of one
value of the black variable (two periods holding the same tool), shortest
first, planned again by eager weighted A* with the red-black heuristic and
then by A* with h_max, each bounded by the stretch's cost and a state budget.
A cheaper re-plan of such a window merges two tool periods into one, which
random windows rarely hit.
"""

from __future__ import annotations

import random

from robarch.search.compiled import Compiled, bits
from robarch.search.engine import Budget, Counters, Limit, eager, lazy_greedy, plan_cost, plan_states, replay
from robarch.search.heuristics import Relaxed


def regress(c: Compiled, suffix: list[int], goal: tuple[int, int] | None = None) -> tuple[int, int]:
    """Facts that must hold (mask) and must not hold (mask) for ``suffix`` to
    be applicable and reach the goal (or the partial state ``goal``: masks of
    facts true and false)."""
    full = (1 << c.n_facts) - 1
    pos, neg = goal if goal is not None else (c.goal_mask, c.goal_neg_mask)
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


def _subtask(c: Compiled, init: int, targets, *, common: bool = False) -> _Sub:
    """``common``: the heuristics see as goal only the facts every target
    requires (so an admissible heuristic stays admissible for the whole
    orbit); otherwise the first target's."""
    sub = object.__new__(_Sub)
    for name in Compiled.__slots__:
        setattr(sub, name, getattr(c, name))
    pos, neg, _ = targets[0]
    if common:
        for p, q, _ in targets[1:]:
            pos &= p
            neg &= q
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
    home = next((f for f in var.facts if (c.init >> f) & 1), None) if var is not None else None
    if images is None and sym:
        images = OperatorImages(c, sym)
    ops = list(ops)
    for _ in range(attempts):
        n = len(ops)
        states = plan_states(c, ops)
        cuts = [k for k in range(n + 1) if home is None or (states[k] >> home) & 1]
        if len(cuts) < 2:
            break
        a = rng.randrange(len(cuts) - 1)
        span = rng.choice((8, 16, 24, 40, 64))
        ends = [k for k in cuts[a + 1:] if k - cuts[a] <= span] or [cuts[a + 1]]
        i, j = cuts[a], rng.choice(ends)
        window_cost = plan_cost(c, ops[i:j])
        suffix = ops[j:]
        sub = _subtask(c, states[i], _targets(c, suffix, images))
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
        suffix = _renamed(images, sub.reached, suffix)
        if suffix is None:
            continue
        new = ops[:i] + out.ops + suffix
        if not replay(c, new)[0]:
            raise AssertionError("a re-planned window broke the plan")  # a bug, never bad input
        if plan_cost(c, new) < plan_cost(c, ops) - 1e-9:
            ops = new
    return ops


def _renamed(images: OperatorImages | None, p, suffix: list[int]) -> list[int] | None:
    """``suffix`` under the permutation ``p`` the sub-search reached (unchanged for None);
    None when an operator has no image."""
    if p is None:
        return suffix
    out = [images.image(p, o) for o in suffix]
    return None if any(o is None for o in out) else out


def _targets(c: Compiled, suffix: list[int], images: OperatorImages | None):
    pos, neg = regress(c, suffix)
    targets = [(pos, neg, None)]
    if images is not None:
        for p in images.elements:
            t = (p(pos), p(neg), p)
            if t[:2] != (pos, neg):
                targets.append(t)
    return targets


def visit_windows(c: Compiled, ops: list[int], var, *, visits=(2, 3, 4)) -> list[tuple[int, int]]:
    """Windows aligned to the visits of ``var``'s values, shortest first.

    A *visit* of a value is a maximal stretch of the plan during which the
    variable has that value (a period holding one tool). For every value other
    than the initial one and every k in ``visits``, each run of k consecutive
    visits gives the window from the end of the visit before them (the plan's
    start for the first) to the end of the k-th, both moved forward to the
    next moment the variable has its initial value again. Such a window
    contains everything done between and during those visits, so a re-plan can
    merge two of them into one (one tool period less)."""
    home = next((f for f in var.facts if (c.init >> f) & 1), None)
    if home is None:
        return []
    post = {o: t for o, _, t in var.transitions}
    states = plan_states(c, ops)
    n = len(ops)
    runs: dict[int, list[int]] = {}  # value -> end positions of its visits
    cur = home
    for k, o in enumerate(ops):
        t = post.get(o)
        if t is not None and t != cur:
            runs.setdefault(cur, []).append(k + 1)
            cur = t
    out: dict[tuple[int, int], int] = {}
    for kk in visits:
        for v, ends in runs.items():
            if v == home:
                continue
            for a in range(len(ends) - kk + 1):
                i = ends[a - 1] if a > 0 else 0
                j = ends[a + kk - 1]
                while i < n and not (states[i] >> home) & 1:
                    i += 1
                while j < n and not (states[j] >> home) & 1:
                    j += 1
                if i < j:
                    out.setdefault((i, j), kk)
    return sorted(out, key=lambda w: (w[1] - w[0], out[w], w))


def improve_visit_windows(
    c: Compiled,
    ops: list[int],
    var,
    *,
    budget: Budget,
    max_states: int,
    rb_states: int | None = None,
    record,
    failed: dict,
    sym=None,
    images: OperatorImages | None = None,
    counters: Counters | None = None,
    make_rb=None,
    visits=(2, 3, 4),
) -> list[int]:
    """Passes over :func:`visit_windows` of ``ops``: each window is planned
    again, bounded by the window's cost: first a pass by eager weighted A*
    (w = 2) with ``make_rb(sub)`` (the red-black heuristic; skipped when None)
    within ``rb_states`` states per window, then one by A* with h_max of the
    facts every target of the orbit needs (admissible, so it finds any
    cheaper path its budget covers) within ``max_states``; duplicates are
    detected on canonical states with ``sym``. The two find different
    windows: on the E05 plans each found improvements the other missed
    within the same budget, and the first is cheaper per window. A strictly
    cheaper window replaces the old one; the new plan goes to ``record``
    (which may improve it further and returns the plan to continue from), and
    the passes start again on the new plan. ``failed`` maps a window's
    key (start state and target) to the largest budget it failed with, so
    later passes only retry with larger budgets; windows whose bounded space
    was exhausted are never retried. Raises :class:`Limit` only for the
    deadline of ``budget``."""
    counters = counters if counters is not None else Counters()
    if images is None and sym:
        images = OperatorImages(c, sym)
    methods = []
    if make_rb is not None:
        methods.append(("wastar", make_rb, 2.0, False, rb_states or max_states))
    methods.append(("astar", lambda sub: Relaxed(sub, "max"), 1.0, True, max_states))
    m = 0  # a pass with methods[m]; after an improvement the passes start again from the first
    while m < len(methods):
        name, mk, w, common, size = methods[m]
        m += 1
        states = plan_states(c, ops)
        for i, j in visit_windows(c, ops, var, visits=visits):
            budget.check(0)
            suffix = ops[j:]
            targets = _targets(c, suffix, images)
            key = (name, states[i], targets[0][0], targets[0][1])
            if failed.get(key, 0) >= size:
                continue
            sub = _subtask(c, states[i], targets, common=common)
            try:
                out = eager(sub, mk(sub), weight=w, bound=plan_cost(c, ops[i:j]),
                            budget=Budget(budget.deadline, size), counters=counters, sym=sym)
            except Limit as exc:
                if exc.kind == "time":
                    raise
                failed[key] = size
                continue
            if out.ops is None:
                failed[key] = float("inf")  # no cheaper path: the bounded space is exhausted
                continue
            suffix = _renamed(images, sub.reached, suffix)
            if suffix is None:
                failed[key] = float("inf")
                continue
            new = ops[:i] + out.ops + suffix
            if not replay(c, new)[0]:
                raise AssertionError("a re-planned window broke the plan")  # a bug, never bad input
            nxt = record(new) if plan_cost(c, new) < plan_cost(c, ops) - 1e-9 else ops
            if nxt != ops:
                # a new incumbent (``record`` keeps only strictly cheaper plans
                # under its own costs, so this ends)
                ops = nxt
                m = 0
                break
            failed[key] = float("inf")  # cheaper here, but not kept by ``record``
    return ops
