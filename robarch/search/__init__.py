"""Heuristic search on grounded tasks: ``solve`` and ``validate_plan``.

Configurations (``search`` × ``heuristic``):

* ``lazy-gbfs`` — lazy greedy best-first with preferred operators (default,
  with ``rb``, the red-black heuristic over the task's exactly-one invariant;
  ``ff`` when there is none) and YAHSP-style lookahead along the heuristic's
  plan: fast first plans, then greedy action elimination and block
  relocation along that invariant;
* ``lama`` — LAMA's first search: lazy greedy best-first over h_FF and the
  landmark count in alternating open lists with preferred operators of both
  (:mod:`robarch.search.lama`); the default ``lazy-gbfs`` without an explicit
  heuristic runs it on tasks the red-black heuristic has no black variable
  for, and hands over to it when the red-black search passes
  ``SearchOptions.lama_switch_states`` states;
* ``gbfs`` — eager greedy best-first;
* ``wastar`` / ``lazy-wastar`` — weighted A* (``weight``, default 2);
* ``astar`` — A*; optimal with an admissible heuristic (``max``, ``lmcut``,
  ``blind``); ``optimal=True`` selects ``astar`` with ``lmcut``.

``anytime=True`` keeps improving the first plan until ``timeout`` in
rounds: a bounded restart of lazy weighted A*, windows of the plan aligned
to the visits of the black variable's values planned again (the lever that
merges two tool periods into one), random windows, and plan neighbourhood
graph search; every new plan goes through action elimination and block
relocation (see docs/planner.md). Satisficing searches run the same improvement with a small fixed
budget (``improve=True``, deterministic).
"""

from __future__ import annotations

import random
import time
from typing import Callable, Mapping

from robarch.errors import InternalError
from robarch.pddl.ground import Task
from robarch.plans import Action, Plan
from robarch.search.compiled import Compiled
from robarch.search.engine import (
    INF,
    Budget,
    Counters,
    Limit,
    Outcome,
    eager,
    eliminate_actions,
    lazy_greedy,
    neighbourhood_search,
    plan_cost,
    relocate_blocks,
)
from robarch.search.heuristics import HEURISTICS
from robarch.search.options import SearchOptions
from robarch.search.result import SearchResult, Statistics, Status
from robarch.search.validate import ValidationResult, validate_plan

SEARCHES = ("lazy-gbfs", "lama", "gbfs", "wastar", "lazy-wastar", "astar")
#: how solve() finds the lower bound it reports (see solve's ``bound``)
BOUNDS = ("auto", "lmcut", "lp", "ip")
DEFAULT_SEARCH = "lazy-gbfs"
DEFAULT_HEURISTIC = "rb"
__all__ = [
    "solve",
    "validate_plan",
    "ValidationResult",
    "SearchResult",
    "Statistics",
    "Status",
    "SEARCHES",
    "HEURISTICS",
    "InvalidPlanError",
    "SearchOptions",
]


class InvalidPlanError(InternalError):
    """A plan the planner produced failed validation: a bug, never bad input."""


def _to_plan(task: Task, c: Compiled, ops: list[int], unit: bool) -> Plan:
    actions = tuple(Action(task.operators[o].name, task.operators[o].args) for o in ops if not task.operators[o].artificial)
    return Plan(actions, None if unit else plan_cost(c, ops))


def _incumbent(c: Compiled, deadline: float | None, opts: SearchOptions, counters: Counters) -> list[int] | None:
    """A first plan for ``--optimal``: lazy GBFS with the red-black heuristic and lookahead (h_FF
    on tasks without a black variable), within ``opts.lama_switch_states`` states, polished by
    action elimination and block relocation; None when it finds none within that budget."""
    from robarch.search.heuristics import RedBlack

    h = RedBlack(c, unit=True)
    try:
        out = lazy_greedy(c, h, budget=Budget(deadline, opts.lama_switch_states), counters=counters, look=True)
    except Limit as exc:
        if exc.kind == "time":
            raise
        return None
    if out.ops is None:
        return None
    ops = eliminate_actions(c, out.ops)
    var = getattr(h, "var", None)
    return relocate_blocks(c, ops, var, budget=Budget(deadline, None)) if var is not None else ops


def _anytime_rounds(c: Compiled, best, record, views, bound: float, *, var, deadline, sym, counters: Counters,
                    note, seed: int, opts: SearchOptions) -> bool:
    """Improve the incumbent (``best()``, updated by ``record``) until the
    deadline; True when it is proven optimal.

    Round r (0, 1, ...): a restart of lazy weighted A* (weight
    ``opts.anytime_weights[r]``, preferred operators, duplicates detected on
    canonical states under ``sym``) that prunes every path not cheaper than
    the incumbent, within a state budget that doubles per round; then
    ``opts.anytime_period_moves`` (doubling) candidate moves of work between the
    periods of the black variable (:mod:`robarch.search.periods`); then passes
    over the windows aligned to the black variable's visits
    (:func:`robarch.search.windows.improve_visit_windows`: every stretch
    spanning two or three visits of one value, planned again by weighted A*
    with the red-black heuristic and then by A* with h_max, bounded by the
    stretch's cost, budgets doubling per round, failures cached); then
    ``opts.anytime_windows`` random window re-plans (:mod:`robarch.search.windows`) whose
    state budget grows every round; then plan neighbourhood graph search
    around the incumbent, doubling too. Restarts find plans far from the
    incumbent, windows re-route stretches of it, the neighbourhood search
    polishes near it. A restart that exhausts its bounded space proves the
    incumbent optimal.

    ``views`` are ``(compiled, h, make_h)`` triples used in turn, one per
    round: the task itself, or under action costs the task with unit costs
    first and then the task with its own costs (plan length is a proxy that
    guides well where most cost is in how many actions there are); the visit
    windows always use ``views[0]``. Plans from any view are kept only when
    they are cheaper under the task's own costs (``record``).
    """
    from robarch.search.periods import improve_periods
    from robarch.search.windows import OperatorImages, improve_visit_windows, improve_windows

    rng = random.Random(seed)
    images = OperatorImages(c, sym) if sym else None
    failed: dict = {}  # visit windows (unit view): window -> budget it failed with

    def keep(ops: list[int]) -> list[int]:
        record(ops)
        return best()

    r = 0
    while True:
        if plan_cost(c, best()) <= bound + 1e-9:
            return True
        cv, h, make_h = views[r % len(views)]
        cost = plan_cost(cv, best())
        w = opts.anytime_weights[min(r, len(opts.anytime_weights) - 1)]
        states = opts.anytime_states << r
        note(f"anytime: restart lazy-wastar(w={w:g}) below cost {cost:g}, up to {states} states")
        try:
            out = lazy_greedy(cv, h, budget=Budget(deadline, states), counters=counters, weight=w, bound=cost, sym=sym)
            if out.ops is not None:
                record(out.ops)
            elif out.exhausted and cv is c:
                return True
        except Limit as exc:
            if exc.kind == "time":
                raise
        if var is not None:
            moves = opts.anytime_period_moves << r
            note(f"anytime: {moves} moves of work between the periods of the black variable, plan of cost {plan_cost(c, best()):g}")
            # in the first view, like the visit windows below: under durations the
            # walk on plan length reached Left's 425.4 min in 1.8 s, the walk on
            # durations stopped at 430.4 min after 1000 moves
            improve_periods(views[0][0], best(), var, budget=Budget(deadline, None), rng=rng, moves=moves,
                            gap_states=opts.anytime_gap_states, counters=counters, record=record, sym=sym)
            size = opts.anytime_visit_states << r
            rb_size = opts.anytime_visit_rb_states << r
            note(f"anytime: windows over visits of the black variable, {rb_size} (rb) and {size} (h_max) states each, plan of cost {plan_cost(c, best()):g}")
            # always in the first view (unit costs under --costs): plan length
            # guides these bounded searches far better than durations, and
            # ``record`` keeps a plan only when it is cheaper in real costs
            uv, _, make_uh = views[0]
            improve_visit_windows(uv, best(), var, budget=Budget(deadline, None), max_states=size,
                                  rb_states=rb_size, record=keep, failed=failed, sym=sym,
                                  images=images, counters=counters, make_rb=make_uh, visits=opts.anytime_visits)
        size = opts.anytime_window_states << (r // 2)
        # windows regress the plan's suffix through STRIPS operators only
        note(f"anytime: {opts.anytime_windows} windows re-planned within {size} states each, plan of cost {plan_cost(c, best()):g}")
        for _ in range(opts.anytime_windows if not c.general else 0):
            new = improve_windows(cv, best(), make_h, var=var, budget=Budget(deadline, None), rng=rng, attempts=1,
                                  max_states=size, sym=sym, images=images, counters=counters)
            record(new)
        size = min(opts.pngs_start << r, opts.pngs_anytime_max)
        note(f"anytime: neighbourhood of {size} states around a plan of cost {plan_cost(c, best()):g}")
        record(neighbourhood_search(c, best(), max_states=size, budget=Budget(deadline, None)))
        r += 1


def solve(
    task: Task,
    *,
    search: str = DEFAULT_SEARCH,
    heuristic: str | None = None,
    weight: float | None = None,
    optimal: bool = False,
    anytime: bool = False,
    timeout: float | None = None,
    seed: int = 0,
    costs: Mapping[str, float] | None = None,
    preferred: bool = True,
    improve: bool = True,
    max_states: int | None = 5_000_000,
    progress: Callable[[str], None] | None = None,
    on_plan: Callable[[Plan], None] | None = None,
    symmetry: bool = True,
    lookahead: bool = True,
    bound: str = "auto",
    options: SearchOptions | None = None,
) -> SearchResult:
    """Search ``task`` for a plan; the result always carries a :class:`Status`.

    ``costs`` maps action names to costs (e.g. measured durations in
    seconds), overriding the task's own. ``seed`` 0 keeps the operator
    order; other seeds shuffle successors reproducibly. ``symmetry`` lets
    optimal A* expand each orbit of interchangeable objects once (see
    :mod:`robarch.search.symmetry`). ``lookahead`` lets ``lazy-gbfs`` follow
    the heuristic's red-black or relaxed plan from every evaluated state
    (:func:`robarch.search.engine.lookahead`). ``bound`` says how the lower
    bound on the optimal cost reported with a plan is found: ``"lmcut"``
    (LM-cut at the initial state), ``"lp"`` / ``"ip"`` (the operator-counting
    program of :mod:`robarch.search.bounds` over LM-cut's landmarks and the
    state equation, needs ``highspy``), ``"auto"``: ``"ip"`` with
    ``anytime`` or ``optimal`` when HiGHS is installed, ``"lmcut"`` otherwise. ``on_plan`` is called with
    each new best plan as it is found (not yet validated; the final plan is),
    so a caller keeps its best plan when the search is interrupted.
    ``options`` (:class:`SearchOptions`) holds the tunables: budgets of
    the improvement phases, the hand-over to LAMA, the bound's time cap.
    """
    opts = options if options is not None else SearchOptions()
    start = time.perf_counter()
    deadline = start + timeout if timeout is not None else None
    if costs is not None:
        task = task.with_costs(costs)
    if optimal:
        search = "astar"
        if heuristic is None or not HEURISTICS.get(heuristic, (None, False))[1]:
            heuristic = "lmcut"
        weight = 1.0
    auto = heuristic is None and search == "lazy-gbfs"
    heuristic = heuristic or DEFAULT_HEURISTIC
    if search not in SEARCHES:
        raise ValueError(f"unknown search {search!r}; expected one of {', '.join(SEARCHES)}")
    if heuristic not in HEURISTICS:
        raise ValueError(f"unknown heuristic {heuristic!r}; expected one of {', '.join(HEURISTICS)}")
    if weight is None:
        weight = 2.0 if search in ("wastar", "lazy-wastar") else 1.0
    if bound not in BOUNDS:
        raise ValueError(f"unknown bound {bound!r}; expected one of {', '.join(BOUNDS)}")
    unit = task.unit_cost and costs is None
    c = Compiled(task)
    make, admissible = HEURISTICS[heuristic]
    # greedy searches guide by plan length (as LAMA's first iteration does);
    # searches that add g use the real costs
    greedy_h = make(c, unit=True)
    # one heuristic when both views are the same (unit costs): building a red-black
    # heuristic finds the task's invariants (10-20 ms on E05)
    h = make(c) if (search in ("astar", "wastar", "lazy-wastar") or unit) and not (unit and c.unit) else greedy_h
    rng = random.Random(seed) if seed else None
    counters = Counters()
    budget = Budget(deadline, max_states)
    config = f"{search}({heuristic}{', w=%g' % weight if search in ('wastar', 'lazy-wastar') else ''}{', preferred' if search == 'lazy-gbfs' and preferred else ''})"
    proven_optimal = search == "astar" and admissible and weight == 1.0
    improvements: list[tuple[float, float, int]] = []
    times: list[tuple[str, float]] = []
    best: list[int] | None = None
    status: Status
    lower_bound = None
    bound_method = None
    bound_choice = bound

    def initial_bound() -> float:
        """The admissible bound at the initial state chosen by ``bound``."""
        nonlocal bound_method
        from robarch.search.bounds import highs_available, operator_counting_bound

        method = bound_choice
        if method == "auto":
            method = "ip" if (anytime or optimal) and highs_available() else "lmcut"
        if method == "lmcut":
            from robarch.search.heuristics import LMCut

            value, _ = LMCut(c)(c.init)
            bound_method = "lmcut" if not c.has_cond else "hmax"
            return value
        # HiGHS stops at its node limit, or at the run's deadline when that comes first
        cap = opts.bound_time_limit
        left = cap if deadline is None else max(0.05, min(cap, deadline - time.perf_counter()))
        b = operator_counting_bound(c, integer=method == "ip", time_limit=left)
        bound_method = b.method if not c.has_cond else "hmax"
        return b.value

    def note(msg: str) -> None:
        if progress is not None:
            progress(msg)

    var = getattr(greedy_h, "var", None) if heuristic == "rb" else None
    if var is None and (improve or anytime) and not proven_optimal:
        from robarch.search.invariants import black_variable

        var = black_variable(c)

    def record(ops: list[int]) -> None:
        nonlocal best
        ops = eliminate_actions(c, ops)
        if var is not None and (improve or anytime):
            try:
                ops = relocate_blocks(c, ops, var, budget=budget)
            except Limit:
                pass  # keep the plan as it was; the caller sees the deadline next
        if best is None or plan_cost(c, ops) < plan_cost(c, best) - 1e-9:
            best = ops
            improvements.append((time.perf_counter() - start, plan_cost(c, ops), len(ops)))
            note(f"plan found: cost {plan_cost(c, ops):g}, {len(ops)} steps, {time.perf_counter() - start:.2f} s")
            if on_plan is not None:
                on_plan(_to_plan(task, c, ops, unit))

    if task.unsolvable:
        status = Status.UNSOLVABLE
    else:
        try:
            if search == "lama" or (auto and getattr(greedy_h, "var", None) is None):
                from robarch.search.lama import lama

                out = lama(c, budget=budget, counters=counters, rng=rng)
                config = "lama(ff, lmcount, preferred)"
            elif search == "lazy-gbfs":
                # --anytime starts from the plain search's plan (LAMA's boost,
                # no lookahead: 0.1-0.5 s on E05), from which its improvement
                # loop got further within 30 s (20 gripper actions per E05 box
                # in two runs, against 22 from the lookahead plan)
                cap = opts.lama_switch_states if auto else None
                first = Budget(deadline, cap if max_states is None else min(cap, max_states)) if cap else budget
                try:
                    out = lazy_greedy(c, h, budget=first, counters=counters, rng=rng, preferred=preferred,
                                      look=lookahead and not anytime, strict_pref=not anytime)
                except Limit as exc:
                    if exc.kind != "memory" or first is budget or (max_states is not None and max_states <= cap):
                        raise
                    out = None
                    if anytime and lookahead:
                        # the plain search is slow here: the lookahead one (the default's) next
                        note(f"lazy-gbfs(rb) passed {cap} states: again with lookahead")
                        try:
                            out = lazy_greedy(c, h, budget=first, counters=counters, rng=rng, preferred=preferred, look=True)
                            config += f", then with lookahead after {cap} states"
                        except Limit as exc2:
                            if exc2.kind != "memory":
                                raise
                    if out is None:
                        from robarch.search.lama import lama

                        note(f"lazy-gbfs(rb) passed {cap} states: LAMA's search takes over")
                        out = lama(c, budget=budget, counters=counters, rng=rng)
                        config += f", then lama(ff, lmcount, preferred) after {cap} states"
            elif search == "lazy-wastar":
                out = lazy_greedy(c, h, budget=budget, counters=counters, rng=rng, preferred=preferred, weight=weight)
            elif search == "gbfs":
                out = eager(c, h, greedy=True, budget=budget, counters=counters, rng=rng)
            else:
                sym = None
                if proven_optimal:
                    # the bound first: a time limit then still reports it
                    lower_bound = initial_bound()
                if proven_optimal and symmetry:
                    from robarch.search.symmetry import find_symmetries

                    sym = find_symmetries(task, c) or None
                    if sym is not None:
                        note(f"symmetry: {' '.join('{' + ','.join(cl) + '}' for cl in sym.group)}; group of order {sym.order}")
                        config += f"+symmetry({sym.order})"
                upper = INF
                out = None
                if optimal and proven_optimal and improve:
                    # an incumbent first (the default greedy search, a fraction of a second on
                    # E05): A* then prunes every path not cheaper than it, an exhausted search
                    # proves it optimal, and at a time or state limit it is the answer, with
                    # the bound and the gap
                    incumbent = _incumbent(c, deadline, opts, counters)
                    if incumbent is not None:
                        best = incumbent
                        improvements.append((time.perf_counter() - start, plan_cost(c, best), len(best)))
                        config += "+incumbent"
                        if on_plan is not None:
                            on_plan(_to_plan(task, c, best, unit))
                        share = opts.optimal_improve_share
                        if deadline is not None and share > 0 and plan_cost(c, best) > lower_bound + 1e-9:
                            # part of the time limit improves the incumbent (the anytime rounds, with
                            # the red-black heuristic): the tighter it is, the more A* prunes, and it
                            # is the answer when A* does not finish
                            from robarch.search.heuristics import RedBlack

                            rbh = RedBlack(c, unit=True)
                            var = rbh.var
                            iviews: list = [(c, rbh if unit else RedBlack(c), lambda sub, u=unit: RedBlack(sub, unit=u, variable=var))]
                            if not unit:
                                cu = Compiled(task, [0.0 if op.artificial else 1.0 for op in task.operators])
                                iviews.insert(0, (cu, rbh, lambda sub: RedBlack(sub, unit=True, variable=var)))
                            until = time.perf_counter() + share * (deadline - time.perf_counter())
                            note(f"incumbent: cost {plan_cost(c, best):g}; improving it for {until - time.perf_counter():.1f} s")
                            try:
                                if _anytime_rounds(c, lambda: best, record, iviews, lower_bound, var=var, deadline=until,
                                                   sym=sym, counters=Counters(), note=note, seed=seed, opts=opts):
                                    out = Outcome(None, True)  # the incumbent met the bound
                            except Limit as exc:
                                if exc.kind == "time" and time.perf_counter() >= deadline:
                                    raise
                            config += f"+improved({share:g} of the time)"
                        upper = plan_cost(c, best)
                        note(f"incumbent: cost {upper:g}, {len(best)} steps; A* below it")
                if out is None:
                    out = eager(c, h, weight=weight, budget=budget, counters=counters, rng=rng, sym=sym, bound=upper)
            if out.ops is None:
                if proven_optimal and best is not None:
                    status = Status.SOLVED_OPTIMALLY  # nothing cheaper than the incumbent exists
                else:
                    status = Status.UNSOLVABLE
            else:
                if proven_optimal:
                    best = out.ops
                    lower_bound, bound_method = plan_cost(c, best), "astar"
                    improvements.append((time.perf_counter() - start, lower_bound, len(best)))
                    status = Status.SOLVED_OPTIMALLY
                    if on_plan is not None:
                        on_plan(_to_plan(task, c, best, unit))
                else:
                    record(out.ops)
                    status = Status.SOLVED
        except Limit as exc:
            status = Status.TIME_LIMIT if exc.kind == "time" else Status.MEMORY_LIMIT
            if exc.lower_bound is not None and (lower_bound is None or exc.lower_bound > lower_bound):
                lower_bound = exc.lower_bound
                bound_method = "astar"
            if proven_optimal and best is not None:
                status = Status.SOLVED  # the incumbent, with the bound proven so far
        if status is Status.SOLVED and (improve or anytime) and not proven_optimal:
            # an admissible bound at the initial state: a plan that meets it is
            # optimal, and the gap to it is reported with the plan
            bound = lower_bound = initial_bound()
            try:
                if anytime:
                    from robarch.search.symmetry import find_symmetries

                    sym = find_symmetries(task, c) or None if symmetry else None
                    if sym is not None:
                        note(f"symmetry: {' '.join('{' + ','.join(cl) + '}' for cl in sym.group)}; group of order {sym.order}")
                    # weighted searches add g: each view's heuristic counts its own costs
                    def sub_h(u: bool):
                        if heuristic == "rb" and var is not None:
                            from robarch.search.heuristics import RedBlack

                            return lambda sub: RedBlack(sub, unit=u, variable=var)
                        return lambda sub: make(sub, unit=u)

                    views = [(c, greedy_h if unit else make(c), sub_h(unit))]
                    if not unit:
                        cu = Compiled(task, [0.0 if op.artificial else 1.0 for op in task.operators])
                        # the unit view first: its restart (w = 5) is the one
                        # that shortens the first plan quickly
                        views.insert(0, (cu, greedy_h, sub_h(True)))
                    if _anytime_rounds(c, lambda: best, record, views, bound, var=var, deadline=deadline, sym=sym,
                                       counters=counters, note=note, seed=seed, opts=opts):
                        status = Status.SOLVED_OPTIMALLY
                else:
                    from robarch.search.improve import ImproveOptions, PlanIncumbent, improve_plan

                    def better(ops: list[int]) -> None:
                        nonlocal best
                        best = ops
                        improvements.append((time.perf_counter() - start, plan_cost(c, ops), len(ops)))
                        note(f"plan found: cost {plan_cost(c, ops):g}, {len(ops)} steps, {time.perf_counter() - start:.2f} s")

                    if var is not None and opts.period_moves and not c.general:
                        # a short period walk (work moved between the visits of the black
                        # variable) with gaps planned on the goal count: each gap is a few
                        # moves to a few target facts, so a candidate costs a fraction of a
                        # millisecond where A* with h_add cost tens (docs/planner.md)
                        from robarch.search.heuristics import GoalCount
                        from robarch.search.periods import improve_periods

                        # the walk's cheapest plan is polished once (action elimination and block
                        # relocation cost as much as a few dozen candidates); its gap searches are not
                        # counted in the statistics, as the neighbourhood search's states are not
                        record(improve_periods(c, best, var, budget=Budget(deadline, None), rng=random.Random(seed),
                                               moves=opts.period_moves, gap_states=opts.period_gap_states,
                                               counters=Counters(), heuristic=GoalCount, patience=opts.period_patience,
                                               probe=True))
                    size = opts.pngs_start if not unit else opts.pngs_unit
                    largest = opts.pngs_default_max if not unit else opts.pngs_unit
                    # the shared improvement pipeline (robarch.search.improve, also the TAMP loop's): neighbourhood
                    # search, then action elimination and block relocation, the neighbourhood doubling when a round
                    # finds nothing cheaper
                    if size > 0 and improve_plan(PlanIncumbent(c, best, var, on_better=better),
                                    options=ImproveOptions(first_states=size, max_states=largest, polish_first=False),
                                    bound=bound, budget=budget):
                        status = Status.SOLVED_OPTIMALLY
            except Limit:
                pass
    search_time = time.perf_counter() - start
    times.append(("search", search_time))
    plan = None
    if best is not None:
        t0 = time.perf_counter()
        plan = _to_plan(task, c, best, unit)
        check = validate_plan(task, plan)
        if not check.valid:
            raise InvalidPlanError(f"internal error: the planner produced an invalid plan: {check}")
        times.append(("validate", time.perf_counter() - t0))
    if status is Status.SOLVED_OPTIMALLY and best is not None:
        lower_bound = plan_cost(c, best)
    if status is Status.SOLVED and best is not None and lower_bound is not None and plan_cost(c, best) <= lower_bound + 1e-9:
        status = Status.SOLVED_OPTIMALLY
    stats = Statistics(counters.expanded, counters.generated, counters.evaluated, tuple(times), tuple(improvements), lower_bound,
                       bound_method, None if best is None else plan_cost(c, best))
    if anytime:
        config = f"anytime[{config}, then restarts lazy-wastar(w={','.join('%g' % w for w in opts.anytime_weights)}, bounded)+periods+visit-windows+windows+pngs+ae+reloc]"
    elif improve and search != "astar":
        walk = f"+periods({opts.period_moves})" if var is not None and opts.period_moves and not c.general else ""
        size = opts.pngs_unit if unit else opts.pngs_default_max
        config = f"{config}+ae+reloc{walk}" + (f"+pngs({size})" if size and (opts.pngs_unit if unit else opts.pngs_start) else "")
    return SearchResult(status, plan, stats, config)
