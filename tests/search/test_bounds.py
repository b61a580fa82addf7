"""Lower bounds: the operator-counting program never exceeds the optimal cost,
is at least LM-cut, and solve() reports it with the gap."""

import math
from pathlib import Path

import pytest
from hypothesis import given, settings

from robarch.pddl import ground, parse_domain_file, parse_problem_file
from robarch.search import Status, solve, validate_plan
from robarch.search.bounds import highs_available, operator_counting_bound
from robarch.search.compiled import Compiled
from tests.search.test_search import _dijkstra, random_tasks

DATA = Path(__file__).parents[1] / "pddl" / "data"
needs_highs = pytest.mark.skipif(not highs_available(), reason="highspy (extra 'bounds') not installed")


@needs_highs
@settings(max_examples=150, deadline=None)
@given(random_tasks())
def test_operator_counting_bound_is_admissible(task):
    best = _dijkstra(task)
    c = Compiled(task)
    for integer in (False, True):
        b = operator_counting_bound(c, integer=integer)
        assert b.value >= b.lmcut - 1e-9
        if best is None:
            continue
        assert b.value <= best + 1e-6, (b, best)


@needs_highs
def test_bound_on_the_e05_test_task_beats_lmcut():
    d = parse_domain_file(DATA / "clamps_domain.pddl")
    t = ground(d, parse_problem_file(DATA / "cantibox_left_e05.pddl", domain=d))
    b = operator_counting_bound(Compiled(t))
    assert b.method == "ip" and b.value > b.lmcut
    r = solve(t, bound="ip")
    s = r.statistics
    assert s.lower_bound == b.value and s.bound_method == "ip"
    assert s.plan_cost == len(r.plan) and s.gap == pytest.approx(100 * (len(r.plan) - b.value) / len(r.plan))
    assert s.as_dict()["gap_percent"] == round(s.gap, 3)


def test_default_reports_lmcut_and_a_plan_meeting_its_bound_is_optimal():
    d = parse_domain_file(DATA / "blocks_domain.pddl")
    t = ground(d, parse_problem_file(DATA / "blocks_problem.pddl", domain=d))
    r = solve(t)
    assert r.statistics.bound_method in ("lmcut", "astar")
    assert r.statistics.lower_bound <= len(r.plan)
    if r.statistics.lower_bound == len(r.plan):
        assert r.status is Status.SOLVED_OPTIMALLY
    with pytest.raises(ValueError, match="unknown bound"):
        solve(t, bound="magic")


def test_optimal_time_limit_keeps_the_bound():
    d = parse_domain_file(DATA / "clamps_domain.pddl")
    t = ground(d, parse_problem_file(DATA / "cantibox_left_e05.pddl", domain=d))
    r = solve(t, optimal=True, max_states=300, improve=False)
    assert r.status is Status.MEMORY_LIMIT and r.plan is None
    assert r.statistics.lower_bound is not None and math.isfinite(r.statistics.lower_bound)
    assert r.statistics.bound_method in ("ip", "lmcut", "astar")


def test_optimal_at_a_limit_answers_with_its_incumbent_bound_and_gap():
    """--optimal starts from the default search's plan: at the state limit that plan is
    the answer (solved, not optimal), with the proven bound and the gap to it."""
    d = parse_domain_file(DATA / "clamps_domain.pddl")
    t = ground(d, parse_problem_file(DATA / "cantibox_left_e05.pddl", domain=d))
    r = solve(t, optimal=True, max_states=300)
    assert r.status is Status.SOLVED and r.plan is not None and "+incumbent" in r.configuration
    assert validate_plan((d, parse_problem_file(DATA / "cantibox_left_e05.pddl", domain=d)), r.plan).valid
    s = r.statistics
    assert s.lower_bound is not None and s.lower_bound < len(r.plan)
    assert s.gap == pytest.approx(100 * (len(r.plan) - s.lower_bound) / len(r.plan))


@settings(max_examples=150, deadline=None)
@given(random_tasks())
def test_optimal_below_an_incumbent_is_still_optimal(task):
    """A* pruned by the incumbent's cost: the same optimum as Dijkstra, whether the
    incumbent was optimal (A* exhausts) or not (A* finds a cheaper plan)."""
    best = _dijkstra(task)
    r = solve(task, optimal=True)
    if best is None:
        assert r.plan is None
        return
    assert r.status is Status.SOLVED_OPTIMALLY
    assert validate_plan(task, r.plan).valid
    assert (r.plan.cost if r.plan.cost is not None else len(r.plan)) == pytest.approx(best)


@settings(max_examples=300, deadline=None)
@given(random_tasks())
def test_incremental_lmcut_is_admissible_and_at_least_hmax(task):
    from robarch.search.heuristics import LMCut, Relaxed

    best = _dijkstra(task)
    c = Compiled(task)
    lm, _ = LMCut(c)(c.init)
    hmax, _ = Relaxed(c, "max")(c.init)
    assert lm >= hmax - 1e-9 or (lm == math.inf and hmax == math.inf)
    if best is None:
        return
    assert lm <= best + 1e-9
