"""Plan improvement: the one pipeline that ``solve()`` and the TAMP loop share.

A round takes the incumbent plan (operator indices on a compiled task) and
returns a candidate:

1. ``polish`` (optional first step): greedy action elimination, then block
   relocation along the black variable (what the robot holds), when there is one;
2. period moves (:func:`robarch.search.periods.improve_periods`), when asked:
   beams moved between the periods of one gripper, stopping at the first
   cheaper plan;
3. plan neighbourhood graph search within ``size`` states;
4. ``polish`` again.

:func:`improve_plan` runs rounds on a schedule: the neighbourhood starts at
``first_states`` and doubles whenever a round finds nothing cheaper, up to
``max_states`` (a count, not a time, so the result is deterministic). Every
cheaper candidate is *offered* to the caller, which answers with a
:class:`Verdict`: ``solve()`` accepts every cheaper plan; the TAMP loop first
checks it against the geometry (a collision found changes the task, and the
round is repeated on the new task; a motion that hits the static cell stops
the improvement). The caller's :class:`Incumbent` says what the current task
and plan are, so a task that changes under the improvement is no special case.
"""

from __future__ import annotations

import enum
import random
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

from robarch.search.compiled import Compiled, op_names
from robarch.search.engine import Budget, Limit, eliminate_actions, neighbourhood_search, plan_cost, relocate_blocks


class Verdict(enum.Enum):
    """The caller's answer to a cheaper candidate."""

    BETTER = "better"  # accepted: it is the incumbent now
    WORSE = "worse"  # not accepted, nothing changed: the next round looks further
    RETRY = "retry"  # not accepted, the task changed, keeping only plans it had (e.g. a collision fact): the round again
    STOP = "stop"  # stop improving, keep the incumbent


#: the heuristics a period walk may plan its gaps with (:attr:`ImproveOptions.gap_heuristic`)
GAP_HEURISTICS = ("add", "goalcount")


@dataclass(frozen=True, slots=True, kw_only=True)
class ImproveOptions:
    """Tunables of :func:`improve_plan` (counts, never times: deterministic)."""

    #: first and largest neighbourhood (states); ``first_states > max_states`` turns improvement off
    first_states: int = 1000
    max_states: int = 1000
    #: polish the incumbent before the round's other steps (the TAMP loop's first plan is unpolished)
    polish_first: bool = True
    #: candidate skeletons per round for period moves (0: none), and the state budget of one gap
    period_moves: int = 0
    gap_states: int = 1000
    #: the heuristic of the walk's gap searches: "add" (h_add) or "goalcount" (:class:`robarch.search.heuristics.GoalCount`)
    gap_heuristic: str = "add"
    #: gap spaces of at most this many states are enumerated and answered exactly (0: every gap by A*)
    space_states: int = 0
    #: seed of the period walk's generator (one per round, so rounds repeat exactly)
    seed: int = 0

    def __post_init__(self) -> None:
        if self.gap_heuristic not in GAP_HEURISTICS:
            raise ValueError(f"gap_heuristic: expected one of {', '.join(GAP_HEURISTICS)}, found {self.gap_heuristic!r}")
        for name in ("first_states", "max_states", "period_moves", "gap_states", "space_states", "seed"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise ValueError(f"{name}: expected an integer ≥ 0, found {v!r}")


@dataclass(frozen=True, slots=True)
class View:
    """The incumbent as the improvement sees it."""

    compiled: Compiled
    ops: list[int]
    var: object | None = None  # the black variable (robarch.search.invariants.black_variable), if any
    sym: object | None = None  # symmetries for the neighbourhood search and the period walk, if any


class Incumbent(Protocol):
    def view(self) -> View: ...

    def offer(self, candidate: list[int], what: str) -> Verdict: ...


def polish(c: Compiled, ops: list[int], var, budget: Budget) -> list[int]:
    """Action elimination, then block relocation along ``var``; at the deadline the eliminated plan."""
    ops = eliminate_actions(c, ops)
    if var is not None:
        try:
            ops = relocate_blocks(c, ops, var, budget=budget)
        except Limit:
            pass
    return ops


def improvement_round(view: View, size: int, options: ImproveOptions, budget: Budget, *, periods: bool = True,
                      memo=None, barren: set | None = None, pauses: dict | None = None) -> list[int]:
    """One round on ``view``'s incumbent (see the module docstring); raises :class:`Limit` at the deadline.
    ``memo``: a :class:`robarch.search.periods.GapMemo` the period walks of several rounds share.
    ``barren``: the incumbents (by :func:`robarch.search.compiled.op_names`) a period walk found nothing cheaper from; this
    round's walk is skipped for one of them and adds its incumbent when it finds nothing.
    ``pauses``: incumbent (by :func:`robarch.search.compiled.op_names`) -> the :class:`robarch.search.periods.WalkPause` of the
    last walk from it that stopped at a cheaper plan; this round's walk goes on from there."""
    c, var, sym = view.compiled, view.var, view.sym
    cand = list(view.ops)
    if options.polish_first:
        cand = eliminate_actions(c, cand)
        cand = relocate_blocks(c, cand, var, budget=budget) if var is not None else cand
    key = op_names(c, view.ops) if barren is not None or pauses is not None else None
    if periods and options.period_moves and var is not None and key not in (barren or ()):
        from robarch.search.heuristics import GoalCount
        from robarch.search.periods import improve_periods

        before = plan_cost(c, cand)
        pause: list = []
        cand = improve_periods(c, cand, var, budget=budget, rng=random.Random(options.seed), moves=options.period_moves,
                               gap_states=options.gap_states, sym=sym, record=lambda o: True, memo=memo,
                               heuristic=GoalCount if options.gap_heuristic == "goalcount" else None,
                               space_states=options.space_states,
                               resume=pauses.get(key) if pauses is not None else None, pause=pause)
        if pauses is not None:
            if pause:
                pauses[key] = pause[0]
            else:
                pauses.pop(key, None)
        if barren is not None and plan_cost(c, cand) >= before - 1e-9:
            barren.add(key)
    cand = neighbourhood_search(c, cand, max_states=size, budget=budget, sym=sym)
    return polish(c, cand, var, budget)


class PlanIncumbent:
    """An incumbent that every cheaper candidate replaces, no questions asked (``solve()``'s);
    ``on_better(ops)`` hears of each."""

    def __init__(self, c: Compiled, ops: list[int], var=None, sym=None, on_better: Callable[[list[int]], None] | None = None):
        self.compiled, self.ops, self.var, self.sym, self.on_better = c, list(ops), var, sym, on_better

    def view(self) -> View:
        return View(self.compiled, self.ops, self.var, self.sym)

    def offer(self, candidate: list[int], what: str) -> Verdict:
        self.ops = list(candidate)
        if self.on_better is not None:
            self.on_better(self.ops)
        return Verdict.BETTER


def improve_plan(incumbent: Incumbent, *, options: ImproveOptions, deadline: float | None = None,
                 bound: float | None = None, stopped: Callable[[], bool] | None = None,
                 budget: Budget | None = None) -> bool:
    """Improve ``incumbent`` on the schedule of ``options``; True when its cost reached ``bound``
    (an admissible lower bound: the plan is then optimal). Returns at the deadline, after the
    largest neighbourhood found nothing, or when the caller answers :attr:`Verdict.STOP`.

    ``budget``: one budget for every round (default: a fresh one per round with ``deadline`` and no
    state limit). A period walk that found nothing from a plan (its actions by name) is not repeated
    from it, on this task or on the tasks a :attr:`Verdict.RETRY` gives: those only have plans the
    task before had too (collisions found), so the walk, deterministic, would find nothing again
    but by a different route through its gaps."""
    size = options.first_states
    barren: set = set()
    pauses: dict = {}
    memo = None
    if options.period_moves:
        from robarch.search.periods import GapMemo

        memo = GapMemo()  # the rounds' walks share their gap plans, across the tasks a caller's RETRY gives
    while size <= options.max_states:
        if stopped is not None and stopped():
            return False
        view = incumbent.view()
        c = view.compiled
        cost = plan_cost(c, view.ops)
        if bound is not None and cost <= bound + 1e-9:
            return True
        try:
            cand = improvement_round(view, size, options, budget or Budget(deadline, None), memo=memo, barren=barren,
                                     pauses=pauses)
        except Limit:
            return False
        if plan_cost(c, cand) >= cost - 1e-9:
            size *= 2
            continue
        verdict = incumbent.offer(cand, f"neighbourhood {size}")
        if verdict is Verdict.STOP:
            return False
        if verdict is Verdict.WORSE:
            size *= 2
    return False


__all__ = ["GAP_HEURISTICS", "ImproveOptions", "Incumbent", "PlanIncumbent", "Verdict", "View", "improve_plan", "improvement_round", "polish"]
