"""Exactly-one invariants, the red-black heuristic and block relocation."""

from pathlib import Path

import pytest

from robarch.pddl import ground, parse_domain_file, parse_problem_file
from robarch.pddl.ground import Operator, Task
from robarch.search import Status, solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.search.engine import Budget, eliminate_actions, relocate_blocks, replay
from robarch.search.heuristics import RedBlack, Relaxed
from robarch.search.invariants import black_variable, exactly_one_groups

DATA = Path(__file__).parents[1] / "pddl" / "data"

# one hand holding nothing, tool A or tool B; jobs need a tool
FACTS = ("(empty)", "(ha)", "(hb)", "(d1)", "(d2)", "(d3)")
EMPTY, HA, HB, D1, D2, D3 = range(6)


def _tools_task(chained: bool) -> Task:
    ops = [
        Operator("pick", ("a",), (EMPTY,), (), (HA,), (EMPTY,)),
        Operator("put", ("a",), (HA,), (), (EMPTY,), (HA,)),
        Operator("pick", ("b",), (EMPTY,), (), (HB,), (EMPTY,)),
        Operator("put", ("b",), (HB,), (), (EMPTY,), (HB,)),
        # chained: job 1 (tool A), then job 2 (B), then job 3 (A); else all independent
        Operator("job", ("1",), (HA,), (), (D1,), ()),
        Operator("job", ("2",), (HB, D1) if chained else (HB,), (), (D2,), ()),
        Operator("job", ("3",), (HA, D2) if chained else (HA,), (), (D3,), ()),
    ]
    return Task("tools", FACTS, tuple(ops), frozenset({EMPTY}), (D1, D2, D3, EMPTY))


def test_exactly_one_group_of_the_hand_is_found():
    c = Compiled(_tools_task(True))
    assert frozenset({EMPTY, HA, HB}) in exactly_one_groups(c)
    v = black_variable(c)
    assert set(v.facts) == {EMPTY, HA, HB}
    assert sorted((f, t) for _, f, t in v.transitions) == [(EMPTY, HA), (EMPTY, HB), (HA, EMPTY), (HB, EMPTY)]
    assert len(v.prevails) == 3


def test_a_fact_added_without_consuming_the_group_breaks_it():
    t = _tools_task(True)
    # a second way to hold A without giving up the empty hand: no longer exactly one
    bad = t.operators + (Operator("conjure", (), (D1,), (), (HA,), ()),)
    c = Compiled(Task("tools", FACTS, bad, frozenset({EMPTY}), t.goal))
    assert all(HA not in g for g in exactly_one_groups(c))
    assert black_variable(c) is None


def test_blocks_hand_is_an_invariant():
    dom = parse_domain_file(DATA / "blocks_domain.pddl")
    t = ground(dom, parse_problem_file(DATA / "blocks_problem.pddl", domain=dom))
    v = black_variable(Compiled(t))
    assert sorted(t.facts[f] for f in v.facts) == ["(handempty)", "(holding a)", "(holding b)", "(holding c)", "(holding d)"]


def test_red_black_counts_every_tool_change():
    c = Compiled(_tools_task(True))
    # the only plan: pick a, job 1, put a, pick b, job 2, put b, pick a, job 3, put a
    ff, _ = Relaxed(c, "ff", unit=True)(c.init)
    rb, preferred = RedBlack(c, unit=True)(c.init)
    assert ff == 5  # pick a, pick b, three jobs: the hand is never emptied again
    assert rb == 9
    assert preferred == [0]
    r = solve(c.task)
    assert r.status.solved and len(r.plan) == 9
    assert validate_plan(c.task, r.plan).valid


def test_red_black_without_an_invariant_is_ff():
    t = Task("t", ("(a)", "(b)"), (Operator("x", (), (0,), (), (1,), ()),), frozenset({0}), (1,))
    c = Compiled(t)
    assert RedBlack(c).var is None
    assert RedBlack(c)(c.init) == Relaxed(c, "ff")(c.init)


def test_red_black_dead_end_is_infinite():
    c = Compiled(_tools_task(True))
    # without job 1 the goal (d1) is unreachable
    t = Task("t", FACTS, tuple(o for o in c.task.operators if o.args != ("1",)), frozenset({EMPTY}), c.task.goal)
    c2 = Compiled(t)
    assert RedBlack(c2)(c2.init)[0] == float("inf")


def test_relocation_merges_two_visits_of_a_tool():
    t = _tools_task(False)
    c = Compiled(t)
    pick_a, put_a, pick_b, put_b, j1, j2, j3 = range(7)
    plan = [pick_a, j1, put_a, pick_b, j2, put_b, pick_a, j3, put_a]
    assert replay(c, plan)[0]
    assert eliminate_actions(c, plan) == plan  # nothing to drop without reordering
    better = relocate_blocks(c, plan, black_variable(c), budget=Budget(None, None))
    assert len(better) == 7 and replay(c, better)[0]
    assert better.count(pick_a) == 1 and better.count(put_a) == 1


@pytest.mark.slow
@pytest.mark.parametrize("box", ["left", "mid", "right"])
def test_clamp_domain_default_plans(box):
    dom = parse_domain_file(DATA / "clamps_domain.pddl")
    prob = parse_problem_file(DATA / f"cantibox_{box}_e05.pddl", domain=dom)
    t = ground(dom, prob)
    r = solve(t)
    assert r.status is Status.SOLVED
    assert validate_plan((dom, prob), r.plan).valid
    counts = r.plan.counts()
    assert counts["assemble"] == 20 and counts["clamp"] == 56
    assert counts["gripper"] <= 28
    # about 50-120 evaluations with lookahead (300-1100 before it)
    assert r.statistics.evaluated < 300


def test_cached_black_paths_give_the_same_values_and_preferred_operators():
    """The red-black heuristic caches black-variable paths by (value, targets,
    the red facts transitions need); a heuristic that searches every path
    anew must agree on every state of a CantiBox search."""
    dom = parse_domain_file(DATA / "clamps_domain.pddl")
    prob = parse_problem_file(DATA / "cantibox_mid_e05.pddl", domain=dom)
    c = Compiled(ground(dom, prob))
    cached = RedBlack(c)
    plain = RedBlack(c)
    plain._path = lambda R, b, targets: plain._search_path(R, b, targets)
    s = c.init
    seen = 0
    for _ in range(60):  # a greedy walk with every successor evaluated
        succ = [c.apply(s, o) for o in c.applicable(s)]
        for t in [s, *succ]:
            h1, p1 = cached(t)
            h2, p2 = plain(t)
            assert (h1, p1, cached.last_plan) == (h2, p2, list(plain.last_plan))
            seen += 1
        if not succ:
            break
        s = min(succ, key=lambda t: (cached(t)[0], t))
    assert seen > 200 and cached.paths
