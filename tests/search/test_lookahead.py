"""YAHSP-style lookahead along red-black / relaxed plans, and the lazy search
that inserts the states it reaches."""

from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from robarch.pddl import ground, parse_domain_file, parse_problem_file
from robarch.search import Status, solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.search.engine import Budget, Counters, lazy_greedy, lookahead, replay
from robarch.search.heuristics import RedBlack, Relaxed

from tests.search.test_redblack import _tools_task
from tests.search.test_search import _dijkstra, random_tasks

DATA = Path(__file__).parents[1] / "pddl" / "data"


def _walk(c: Compiled, s: int, ops: list[int]) -> int | None:
    for o in ops:
        if s & c.pre_mask[o] != c.pre_mask[o] or s & c.neg_mask[o]:
            return None
        s = c.apply(s, o)
    return s


def _is_subsequence(small: list[int], big: list[int]) -> bool:
    it = iter(big)
    return all(any(x == y for y in it) for x in small)


@settings(max_examples=200, deadline=None)
@given(random_tasks(), st.data())
def test_lookahead_returns_a_real_path_along_the_plan(task, data):
    c = Compiled(task)
    plan = data.draw(st.lists(st.integers(0, c.n_ops - 1), max_size=12))
    changes = data.draw(st.lists(st.booleans(), min_size=c.n_ops, max_size=c.n_ops))
    for flags in (None, changes):
        t, path = lookahead(c, c.init, plan, flags)
        # applicable in order from the state, and it ends where it says
        assert _walk(c, c.init, path) == t
        # every operator comes from the plan, at most as often as there
        for o in set(path):
            assert path.count(o) <= plan.count(o)
        # no operator is applied without changing the state
        s = c.init
        for o in path:
            assert c.apply(s, o) != s
            s = c.apply(s, o)
        if flags is not None:
            # operators flagged as changing the black variable keep the plan's order
            assert _is_subsequence([o for o in path if flags[o]], [o for o in plan if flags[o]])


@settings(max_examples=100, deadline=None)
@given(random_tasks(), st.sampled_from(["rb", "ff"]))
def test_lazy_search_with_lookahead_is_complete_and_sound(task, heuristic):
    best = _dijkstra(task)
    for look in (True, False):
        r = solve(task, heuristic=heuristic, lookahead=look)
        assert (best is None) == (r.status is Status.UNSOLVABLE)
        if best is not None:
            assert validate_plan(task, r.plan).valid
            assert r.plan.cost >= best - 1e-9


@settings(max_examples=100, deadline=None)
@given(random_tasks(), st.booleans(), st.booleans())
def test_lazy_loop_variants_are_complete_and_sound(task, look, strict):
    best = _dijkstra(task)
    c = Compiled(task)
    out = lazy_greedy(c, RedBlack(c, unit=True), budget=Budget(None, None), counters=Counters(), look=look,
                      strict_pref=strict)
    assert (best is None) == (out.ops is None)
    if out.ops is not None:
        assert replay(c, out.ops)[0]


def test_lookahead_follows_the_red_black_plan_to_the_goal():
    c = Compiled(_tools_task(True))
    h = RedBlack(c, unit=True)
    value, _ = h(c.init)
    assert value == 9 and len(h.last_plan) == 9
    t, path = lookahead(c, c.init, h.last_plan, [False] * c.n_ops)
    # here the red-black plan is a real plan: one evaluation, then the goal
    assert c.is_goal(t) and replay(c, path)[0]
    counters = Counters()
    out = lazy_greedy(c, h, budget=Budget(None, None), counters=counters, look=True)
    assert replay(c, out.ops)[0] and len(out.ops) == 9
    assert counters.evaluated == 1
    counters = Counters()
    lazy_greedy(c, RedBlack(c, unit=True), budget=Budget(None, None), counters=counters, look=False)
    assert counters.evaluated == 9


def test_relaxed_plan_is_left_for_lookahead():
    c = Compiled(_tools_task(False))
    ff = Relaxed(c, "ff", unit=True)
    value, _ = ff(c.init)
    assert sorted(ff.last_plan) == sorted(set(ff.last_plan)) and len(ff.last_plan) == value
    add = Relaxed(c, "add", unit=True)
    add(c.init)
    assert add.last_plan == []


def test_lookahead_is_deterministic_and_optional():
    dom = parse_domain_file(DATA / "blocks_domain.pddl")
    prob = parse_problem_file(DATA / "blocks_problem.pddl", domain=dom)
    t = ground(dom, prob)
    a, b = solve(t), solve(t)
    assert a.plan == b.plan and validate_plan((dom, prob), a.plan).valid
    off = solve(t, lookahead=False)
    assert validate_plan((dom, prob), off.plan).valid
