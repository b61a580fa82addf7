"""Landmarks, the landmark-count heuristic and LAMA's first search."""

import random
import sys
from pathlib import Path

import pytest

from robarch.pddl import ground, parse_domain_file, parse_problem, parse_problem_file
from robarch.pddl.ground import Operator, Task
from robarch.search import Status, solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.search.engine import Budget, Counters
from robarch.search.lama import Lama
from robarch.search.landmarks import LandmarkCount, LandmarkGraph

ROOT = Path(__file__).parents[2]
FOREIGN = ROOT / "tests" / "pddl" / "data" / "foreign"
sys.path.insert(0, str(ROOT / "bench" / "domains"))
from generate import FAMILIES  # noqa: E402


def _chain() -> Task:
    # a -> b -> c (goal); 'x' is a detour that also gives b
    facts = ("(a)", "(b)", "(c)", "(x)", "(s)")
    ops = (
        Operator("ab", (), (0,), (), (1,), ()),
        Operator("sx", (), (4,), (), (3,), ()),
        Operator("xb", (), (3, 0), (), (1,), ()),
        Operator("bc", (), (1,), (), (2,), ()),
        Operator("sa", (), (4,), (), (0,), (4,)),
    )
    return Task("chain", facts, ops, frozenset({4}), (2,))


def test_landmarks_of_a_chain_with_orderings():
    c = Compiled(_chain())
    g = LandmarkGraph(c)
    facts = {lm.facts: i for i, lm in enumerate(g.landmarks)}
    assert set(facts) >= {(2,), (1,), (0,)}
    assert facts[(1,)] in g.parents[facts[(2,)]]  # b before c
    assert facts[(0,)] in g.parents[facts[(1,)]]  # a before b (both achievers need it)
    assert (3,) not in facts  # x is not needed


def test_landmark_count_is_path_dependent():
    c = Compiled(_chain())
    h = LandmarkCount(c)
    acc0 = h.initial(c.init)
    v0, pref = h(c.init, acc0)
    assert v0 == 3 and pref == [4]  # a, b, c missing; 'sa' achieves a
    s1 = c.apply(c.init, 4)
    acc1 = h.progress(acc0, s1)
    assert h(s1, acc1)[0] == 2


def _plan_states(c, t, plan):
    ops = {(o.name, o.args): i for i, o in enumerate(t.operators)}
    s = c.init
    out = [s]
    for a in plan.actions:
        s = c.apply(s, ops[(a.name, tuple(a.args))])
        out.append(s)
    return out


def _tasks():
    for name in ("typepred", "axioms", "condeff", "staticwhen", "adl"):
        d = parse_domain_file(FOREIGN / f"{name}_domain.pddl")
        yield name, ground(d, parse_problem_file(FOREIGN / f"{name}_problem.pddl", domain=d))
    for fam in sorted(FAMILIES):
        d = parse_domain_file(ROOT / "bench" / "domains" / fam / "domain.pddl")
        yield fam, ground(d, parse_problem(FAMILIES[fam](1, random.Random(f"{fam}/1/0")), domain=d))


@pytest.mark.parametrize("name,task", list(_tasks()), ids=lambda x: x if isinstance(x, str) else "")
def test_every_landmark_is_true_somewhere_on_every_plan_found(name, task):
    c = Compiled(task)
    g = LandmarkGraph(c)
    for search in ("lama", "lazy-gbfs", "gbfs"):
        r = solve(task, search=search, heuristic=None if search != "gbfs" else "ff", timeout=60)
        assert r.solved
        assert validate_plan(task, r.plan).valid
        visited = 0
        for s in _plan_states(c, task, r.plan):
            visited |= c.relaxed_state(s)  # complements of facts read negated (axiom tasks) too
        for lm in g.landmarks:
            assert visited & lm.mask, (search, [task.facts[f] if f < len(task.facts) else f"~{f}" for f in lm.facts])


def test_lama_is_deterministic_and_default_without_a_black_variable():
    d = parse_domain_file(ROOT / "bench" / "domains" / "snacks" / "domain.pddl")
    p = parse_problem(FAMILIES["snacks"](2, random.Random("snacks/2/0")), domain=d)
    t = ground(d, p)
    a = Lama(Compiled(t), budget=Budget(None, 200_000), counters=Counters()).run()
    b = Lama(Compiled(t), budget=Budget(None, 200_000), counters=Counters()).run()
    assert a.ops is not None and a.ops == b.ops
    r = solve(t)
    assert r.status.solved and "lama" in r.configuration
    assert validate_plan((d, p), r.plan).valid


def test_lama_exhausts_an_unsolvable_task():
    t = Task("u", ("(a)", "(b)"), (Operator("x", (), (0,), (), (0,), ()),), frozenset({0}), (1,))
    assert solve(t, search="lama").status is Status.UNSOLVABLE


@pytest.mark.parametrize("family", ["logistics", "parking", "snacks", "grid-axioms", "elevator-ce"])
def test_layered_ff_guides_lama_to_valid_plans(family):
    from robarch.search.heuristics import LayeredFF, Relaxed

    d = parse_domain_file(ROOT / "bench" / "domains" / family / "domain.pddl")
    p = parse_problem(FAMILIES[family](1, random.Random(f"{family}/1/0")), domain=d)
    t = ground(d, p)
    c = Compiled(t)
    ff = LayeredFF(c)
    h0, pref = ff(c.init)
    assert 0 < h0 < float("inf") and pref
    assert (h0 == 0) == (Relaxed(c, "ff", unit=True)(c.init)[0] == 0)
    out = Lama(c, budget=Budget(None, 500_000), counters=Counters(), ff=ff).run()
    assert out.ops is not None
    from robarch.plans import Action, Plan

    plan = Plan(tuple(Action(t.operators[o].name, t.operators[o].args) for o in out.ops), None)
    assert validate_plan((d, p), plan).valid
    s = c.init
    for o in out.ops:
        s = c.apply(s, o)
    assert ff(s)[0] == 0


def test_ties_by_arrival_keep_lama_on_course_in_parking():
    """Issue 15: with h_FF's ties broken by the lower fact id, LAMA's boosted preferred lists wandered on
    parking-3 (17,830 expansions; FD's lama-first: 398); with ties by arrival, 251. Counts, not times."""
    from robarch.search.heuristics import Relaxed

    d = parse_domain_file(ROOT / "bench" / "domains" / "parking" / "domain.pddl")
    p = parse_problem(FAMILIES["parking"](3, random.Random("parking/3/0")), domain=d)
    t = ground(d, p)
    c = Compiled(t)
    counts = {}
    for fifo in (True, False):
        cnt = Counters()
        out = Lama(c, budget=Budget(None, 500_000), counters=cnt, ff=Relaxed(c, "ff", unit=True, fifo=fifo)).run()
        assert out.ops is not None
        counts[fifo] = cnt.expanded
    assert counts[True] * 10 < counts[False]
    # the default LAMA takes the arrival order on this task
    cnt = Counters()
    assert Lama(c, budget=Budget(None, 500_000), counters=cnt).run().ops is not None and cnt.expanded == counts[True]


@pytest.mark.parametrize("family", ["logistics", "parking", "snacks", "tiles", "delivery-adl"])
def test_ties_by_arrival_change_supporters_not_costs(family):
    """h_add and h_max with ties by arrival equal those without on every state of a short random walk
    (only the best supporters, so h_FF's relaxed plan, may differ)."""
    from robarch.search.heuristics import Relaxed

    d = parse_domain_file(ROOT / "bench" / "domains" / family / "domain.pddl")
    p = parse_problem(FAMILIES[family](2, random.Random(f"{family}/2/0")), domain=d)
    c = Compiled(ground(d, p))
    rng = random.Random(0)
    s = c.init
    for _ in range(30):
        for mode in ("add", "max"):
            assert Relaxed(c, mode, fifo=True)(s)[0] == Relaxed(c, mode)(s)[0]
        ops = list(c.applicable(s))
        if not ops:
            break
        s = c.apply(s, rng.choice(ops))
