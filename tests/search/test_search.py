import heapq
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robarch.pddl import ground, parse_domain_file, parse_problem_file
from robarch.pddl.ground import Operator, Task
from robarch.plans import Action, Plan
from robarch.search import HEURISTICS, SEARCHES, Status, solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.search.heuristics import LMCut, Relaxed

DATA = Path(__file__).parents[1] / "pddl" / "data"


def _load(d, p):
    dom = parse_domain_file(DATA / d)
    prob = parse_problem_file(DATA / p, domain=dom)
    return dom, prob, ground(dom, prob)


@pytest.fixture(scope="module")
def blocks():
    return _load("blocks_domain.pddl", "blocks_problem.pddl")


@pytest.fixture(scope="module")
def briefcase():
    return _load("briefcase_domain.pddl", "briefcase_problem.pddl")


@pytest.mark.parametrize("search", SEARCHES)
@pytest.mark.parametrize("heuristic", sorted(HEURISTICS))
def test_every_configuration_solves_and_validates(blocks, search, heuristic):
    d, p, t = blocks
    r = solve(t, search=search, heuristic=heuristic)
    assert r.status.solved
    assert validate_plan((d, p), r.plan).valid
    assert validate_plan(t, r.plan).valid
    assert r.statistics.expanded > 0 and r.statistics.evaluated > 0


def test_optimal_with_costs(briefcase):
    d, p, t = briefcase
    r = solve(t, optimal=True)
    assert r.status is Status.SOLVED_OPTIMALLY
    assert r.plan.cost == 12
    v = validate_plan((d, p), r.plan)
    assert v.valid and v.cost == 12
    assert r.statistics.lower_bound == 12


def test_costs_override_by_action_name(briefcase):
    d, p, t = briefcase
    # moving is now free: the direct road is as good as the detour
    r = solve(t, optimal=True, costs={"move": 0.0, "put-in": 1.0, "take-out": 1.0})
    assert r.plan.cost == 4


def test_unsolvable_is_proven():
    t = Task("t", ("(a)", "(b)"), (Operator("x", (), (0,), (), (0,), ()),), frozenset({0}), (1,))
    for search in SEARCHES:
        assert solve(t, search=search).status is Status.UNSOLVABLE
    assert solve(t, optimal=True).plan is None


def test_trivially_unsolvable_task_from_grounding():
    t = Task("t", (), (), frozenset(), (), unsolvable=True)
    assert solve(t).status is Status.UNSOLVABLE


def test_time_limit_is_a_status():
    # 20 independent switches, all to be on: blind A* faces about 2**20 states
    n = 20
    ops = [Operator("set", (str(i),), (), (), (i,), ()) for i in range(n)]
    ops += [Operator("unset", (str(i),), (i,), (), (), (i,)) for i in range(n)]
    t = Task("switches", tuple(f"(on {i})" for i in range(n)), tuple(ops), frozenset(), tuple(range(n)))
    r = solve(t, search="astar", heuristic="blind", timeout=0.05)
    assert r.status is Status.TIME_LIMIT and r.plan is None
    # h_max sees the goal directly
    assert len(solve(t, search="astar", heuristic="lmcut").plan) == n


def test_anytime_improves_and_keeps_the_best(blocks):
    d, p, t = blocks
    r = solve(t, anytime=True, timeout=2.0)
    # the 6-step plan meets LM-cut's bound at the initial state: proven optimal
    assert r.status is Status.SOLVED_OPTIMALLY
    assert r.statistics.lower_bound == 6
    costs = [c for _, c, _ in r.statistics.improvements]
    assert costs == sorted(costs, reverse=True)
    assert len(r.plan) == costs[-1] == 6


def test_seeds_are_deterministic(blocks):
    d, p, t = blocks
    a = solve(t, seed=7)
    b = solve(t, seed=7)
    assert a.plan == b.plan
    assert validate_plan((d, p), a.plan).valid


@pytest.mark.slow
def test_clamp_domain_improvement_shortens_the_greedy_plan():
    d, p, t = _load("clamps_domain.pddl", "cantibox_left_e05.pddl")
    greedy = solve(t, improve=False)
    r = solve(t)
    assert r.status is Status.SOLVED
    assert validate_plan((d, p), r.plan).valid
    assert validate_plan((d, p), greedy.plan).valid
    counts = r.plan.counts()
    assert counts["assemble"] == 20
    # four clamps each leave storage once: 4 picks + 24 attaches + 24 detaches + 4 places
    assert counts["clamp"] == 56
    assert len(r.plan) < len(greedy.plan)
    costs = [c for _, c, _ in r.statistics.improvements]
    assert costs == sorted(costs, reverse=True) and costs[-1] == len(r.plan)


# ------------------------------------------------------------------ validator messages


def test_validator_reports_first_failing_precondition(blocks):
    d, p, t = blocks
    bad = Plan((Action("pick-up", ("b",)), Action("pick-up", ("c",))))
    v = validate_plan((d, p), bad)
    assert not v.valid and v.step == 1 and v.action == Action("pick-up", ("c",))
    assert v.message == "precondition (handempty) does not hold"
    g = validate_plan(t, bad)
    assert g.step == 1 and g.message == "precondition (handempty) does not hold"
    assert str(v) == "step 2 (pick-up c): precondition (handempty) does not hold"


def test_validator_reports_unmet_goal(blocks):
    d, p, t = blocks
    v = validate_plan((d, p), Plan((Action("pick-up", ("b",)), Action("stack", ("b", "a")))))
    assert not v.valid and v.step is None
    assert v.unmet_goals == ("(on d c)", "(on c b)")
    assert validate_plan(t, Plan((Action("pick-up", ("b",)),))).unmet_goals == ("(on b a)", "(on c b)", "(on d c)")


def test_validator_rejects_unknown_actions_and_arguments(blocks):
    d, p, t = blocks
    assert "found 'fly'" in validate_plan((d, p), Plan((Action("fly", ("b",)),))).message
    assert validate_plan((d, p), Plan((Action("stack", ("b",)),))).message == "expected 2 argument(s), found 1"
    assert "no such ground action" in validate_plan(t, Plan((Action("fly", ()),))).message


# ------------------------------------------------------------------ optimality vs brute force


def _dijkstra(t: Task) -> float | None:
    c = Compiled(t)
    dist = {c.init: 0.0}
    heap = [(0.0, 0, c.init)]
    tick = 1
    while heap:
        g, _, s = heapq.heappop(heap)
        if g > dist[s]:
            continue
        if c.is_goal(s):
            return g
        for o in c.applicable(s):
            u = c.apply(s, o)
            g2 = g + c.cost[o]
            if g2 < dist.get(u, float("inf")):
                dist[u] = g2
                heapq.heappush(heap, (g2, tick, u))
                tick += 1
    return None


N_FACTS = 6


@st.composite
def random_tasks(draw):
    facts = tuple(f"(f{i})" for i in range(N_FACTS))
    ids = st.sets(st.integers(0, N_FACTS - 1), max_size=3)
    ops = []
    for k in range(draw(st.integers(1, 9))):
        pre = draw(ids)
        neg = draw(ids) - pre if draw(st.booleans()) else set()
        add = draw(st.sets(st.integers(0, N_FACTS - 1), min_size=1, max_size=2))
        dele = draw(ids) - add
        cost = draw(st.sampled_from([0.0, 1.0, 2.0, 5.0]))
        ops.append(Operator(f"o{k}", (), tuple(sorted(pre)), tuple(sorted(neg)), tuple(sorted(add)), tuple(sorted(dele)), cost))
    init = frozenset(draw(ids))
    goal = tuple(sorted(draw(st.sets(st.integers(0, N_FACTS - 1), min_size=1, max_size=3))))
    return Task("random", facts, tuple(ops), init, goal, unit_cost=False)


@settings(max_examples=150, deadline=None)
@given(random_tasks(), st.sampled_from(["lmcut", "max", "blind"]))
def test_astar_admissible_equals_brute_force(task, heuristic):
    best = _dijkstra(task)
    r = solve(task, search="astar", heuristic=heuristic)
    if best is None:
        assert r.status is Status.UNSOLVABLE
    else:
        assert r.status is Status.SOLVED_OPTIMALLY
        assert r.plan.cost == pytest.approx(best)
        assert validate_plan(task, r.plan).valid


@settings(max_examples=150, deadline=None)
@given(random_tasks())
def test_heuristics_are_admissible_in_init_and_agree_on_dead_ends(task):
    best = _dijkstra(task)
    c = Compiled(task)
    for h in (LMCut(c), Relaxed(c, "max")):
        value, _ = h(c.init)
        if best is not None:
            assert value <= best + 1e-9
    add, _ = Relaxed(c, "add")(c.init)
    ff, _ = Relaxed(c, "ff")(c.init)
    lm, _ = LMCut(c)(c.init)
    hmax, _ = Relaxed(c, "max")(c.init)
    assert (add == float("inf")) == (ff == float("inf")) == (lm == float("inf")) == (hmax == float("inf"))
    if hmax != float("inf"):
        assert hmax <= lm + 1e-9 and ff <= add + 1e-9


@settings(max_examples=100, deadline=None)
@given(random_tasks(), st.sampled_from(["lazy-gbfs", "gbfs", "wastar", "lazy-wastar"]))
def test_satisficing_searches_are_complete_and_sound(task, search):
    best = _dijkstra(task)
    r = solve(task, search=search)
    assert (best is None) == (r.status is Status.UNSOLVABLE)
    if best is not None:
        assert validate_plan(task, r.plan).valid
        assert r.plan.cost >= best - 1e-9
