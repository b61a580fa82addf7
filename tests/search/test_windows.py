import random
from pathlib import Path

import pytest

from robarch.pddl import ground, parse_domain_file, parse_problem_file
from robarch.plans import Action, Plan
from robarch.search import Status, solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.search.engine import Budget, plan_cost, replay
from robarch.search.heuristics import RedBlack
from robarch.search.invariants import black_variable
from robarch.search.symmetry import find_symmetries
from robarch.search.windows import OperatorImages, improve_visit_windows, improve_windows, regress, visit_windows

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def gripper():
    d = parse_domain_file(DATA / "gripper_domain.pddl")
    p = parse_problem_file(DATA / "gripper_problem.pddl", domain=d)
    return d, p, ground(d, p)


def _op(t, text):
    return next(o for o, op in enumerate(t.operators) if str(op) == text)


def _one_ball_at_a_time(t):
    """A valid but wasteful plan: each ball carried alone, in the left hand."""
    ops = []
    for b in ("b1", "b2", "b3", "b4"):
        ops += [_op(t, f"(pick {b} rooma left)"), _op(t, "(move rooma roomb)"), _op(t, f"(drop {b} roomb left)")]
        if b != "b4":
            ops.append(_op(t, "(move roomb rooma)"))
    return ops


def test_regression_of_a_whole_plan_holds_initially_and_of_nothing_is_the_goal(gripper):
    _, _, t = gripper
    c = Compiled(t)
    ops = _one_ball_at_a_time(t)
    assert replay(c, ops)[0]
    pos, neg = regress(c, ops)
    assert c.init & pos == pos and not c.init & neg
    assert regress(c, []) == (c.goal_mask, c.goal_neg_mask)
    # the regression of a suffix holds in the state the plan reaches before it
    s = c.init
    for o in ops[:5]:
        s = c.apply(s, o)
    pos, neg = regress(c, ops[5:])
    assert s & pos == pos and not s & neg
    assert pos != c.goal_mask


@pytest.mark.parametrize("use_symmetry", [False, True])
def test_window_replanning_returns_a_cheaper_valid_plan(gripper, use_symmetry):
    d, p, t = gripper
    c = Compiled(t)
    var = black_variable(c)
    sym = find_symmetries(t, c) if use_symmetry else None
    ops = _one_ball_at_a_time(t)
    new = improve_windows(c, ops, lambda sub: RedBlack(sub, variable=var), var=var, budget=Budget(None, None),
                          rng=random.Random(3), attempts=30, sym=sym, images=OperatorImages(c, sym) if sym else None)
    assert replay(c, new)[0]
    assert plan_cost(c, new) < plan_cost(c, ops)
    plan = Plan(tuple(Action(t.operators[o].name, t.operators[o].args) for o in new), plan_cost(c, new))
    assert validate_plan((d, p), plan).valid


def test_operator_images_follow_the_object_permutation(gripper):
    _, _, t = gripper
    c = Compiled(t)
    sym = find_symmetries(t, c)
    images = OperatorImages(c, sym)
    o = _op(t, "(pick b1 rooma left)")
    names = {str(t.operators[images.image(p, o)]) for p in sym.elements}
    assert "(pick b2 rooma right)" in names and "(pick b4 rooma left)" in names
    assert all(n.startswith("(pick ") and " rooma " in n for n in names)


def test_anytime_improves_monotonically_and_validates(gripper):
    d, p, t = gripper
    r = solve(t, anytime=True, timeout=3)
    assert r.status.solved
    assert validate_plan((d, p), r.plan).valid
    costs = [cost for _, cost, _ in r.statistics.improvements]
    assert costs == sorted(costs, reverse=True) and len(set(costs)) == len(costs)
    assert r.plan.cost == costs[-1]
    assert "windows" in r.configuration
    optimum = solve(t, optimal=True).plan.cost
    assert r.plan.cost >= optimum
    if r.status is Status.SOLVED_OPTIMALLY:
        assert r.plan.cost == optimum


@pytest.mark.parametrize("costs", [None, {"pick_gripper_from_storage": 115.7, "place_gripper_to_storage": 184.6,
                                          "attach_clamp_to_joint": 185.5, "detach_clamp_from_joint": 276.8}])
def test_anytime_rounds_on_the_clamp_domain_never_return_worse_than_the_default(costs):
    pddl = Path(__file__).parents[1] / "pddl" / "data"
    d = parse_domain_file(pddl / "clamps_domain.pddl")
    p = parse_problem_file(pddl / "cantibox_mid_e05.pddl", domain=d)
    t = ground(d, p)
    default = solve(t, costs=costs)
    r = solve(t, anytime=True, timeout=2.5, costs=costs)
    assert r.status.solved
    check = validate_plan((d, p), r.plan)
    assert check.valid
    cost = r.plan.cost if r.plan.cost is not None else len(r.plan)
    base = default.plan.cost if default.plan.cost is not None else len(default.plan)
    assert cost <= base + 1e-6
    assert r.statistics.improvements[-1][1] == pytest.approx(cost)


def _visits(c, ops, var):
    """(value, start, end) of every maximal stretch where ``var`` keeps one value."""
    post = {o: t for o, _, t in var.transitions}
    cur = next(f for f in var.facts if (c.init >> f) & 1)
    out, start = [], 0
    for k, o in enumerate(ops):
        if o in post and post[o] != cur:
            out.append((cur, start, k + 1))
            cur, start = post[o], k + 1
    return out


def _picked_twice(t):
    """A valid plan that picks b1, puts it back and picks it again (two visits
    of "carry b1 left"), then carries the balls one at a time."""
    return [_op(t, "(pick b1 rooma left)"), _op(t, "(drop b1 rooma left)")] + _one_ball_at_a_time(t)


def test_visit_windows_start_and_end_where_the_variable_has_its_initial_value(gripper):
    _, _, t = gripper
    c = Compiled(t)
    var = black_variable(c)
    ops = _picked_twice(t)
    home = next(f for f in var.facts if (c.init >> f) & 1)
    states = [c.init]
    for o in ops:
        states.append(c.apply(states[-1], o))
    wins = visit_windows(c, ops, var)
    assert wins and len(set(wins)) == len(wins)
    assert [j - i for i, j in wins] == sorted(j - i for i, j in wins)
    for i, j in wins:
        assert 0 <= i < j <= len(ops)
        assert (states[i] >> home) & 1
        assert j == len(ops) or (states[j] >> home) & 1
    # every window spans (at least) two visits of one value other than the initial one
    visits = _visits(c, ops, var)
    for i, j in wins:
        inside = [v for v, a, b in visits if v != home and i <= a and b <= j]
        assert any(inside.count(v) >= 2 for v in set(inside))
    # more visits per window give more (longer) windows
    assert set(visit_windows(c, ops, var, visits=(2,))) <= set(wins)


@pytest.mark.parametrize("use_symmetry", [False, True])
def test_visit_window_passes_return_a_cheaper_valid_plan_and_cache_failures(gripper, use_symmetry):
    d, p, t = gripper
    c = Compiled(t)
    var = black_variable(c)
    sym = find_symmetries(t, c) if use_symmetry else None
    ops = _picked_twice(t)
    kept = []

    def record(new):
        assert replay(c, new)[0]
        kept.append(new)
        return new

    failed = {}
    new = improve_visit_windows(c, ops, var, budget=Budget(None, None), max_states=5000, rb_states=500,
                                record=record, failed=failed, sym=sym,
                                make_rb=lambda sub: RedBlack(sub, variable=var))
    assert kept and new == kept[-1]
    assert plan_cost(c, new) < plan_cost(c, ops)
    assert [plan_cost(c, k) for k in kept] == sorted((plan_cost(c, k) for k in kept), reverse=True)
    plan = Plan(tuple(Action(t.operators[o].name, t.operators[o].args) for o in new), plan_cost(c, new))
    assert validate_plan((d, p), plan).valid
    # a second call with the same cache and budgets finds nothing more
    n = len(kept)
    again = improve_visit_windows(c, new, var, budget=Budget(None, None), max_states=5000, rb_states=500,
                                  record=record, failed=failed, sym=sym,
                                  make_rb=lambda sub: RedBlack(sub, variable=var))
    assert again == new and len(kept) == n


def test_visit_window_passes_are_deterministic(gripper):
    _, _, t = gripper
    c = Compiled(t)
    var = black_variable(c)
    runs = [improve_visit_windows(c, _picked_twice(t), var, budget=Budget(None, None), max_states=2000,
                                  record=lambda o: o, failed={}, make_rb=None) for _ in range(2)]
    assert runs[0] == runs[1]
    assert replay(c, runs[0])[0] and plan_cost(c, runs[0]) < plan_cost(c, _picked_twice(t))
