"""Plan improvement by moving work between the periods of the black variable."""

import random
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robarch.design import load_design
from robarch.generate import generate
from robarch.pddl import ground, parse_domain, parse_problem
from robarch.plans import Action, Plan, read_sas_plan
from robarch.search import validate_plan
from robarch.search.compiled import Compiled
from robarch.search.engine import Budget, Counters, plan_cost, replay
from robarch.search.invariants import black_variable
from robarch.search.periods import GapMemo, _build, _from_plan, _Gaps, improve_periods, skeleton
from robarch.search.symmetry import find_symmetries
from tests.search.test_redblack import D1, D3, EMPTY, HA, HB, _tools_task

ROOT = Path(__file__).parents[2]
DATA = Path(__file__).parent / "data"


def _ops(t, *names):
    return [next(o for o, op in enumerate(t.operators) if str(op) == n) for n in names]


def _wasteful(t):
    """Tool A twice: job 1, then B for job 2, then A again for job 3."""
    return _ops(t, "(pick a)", "(job 1)", "(put a)", "(pick b)", "(job 2)", "(put b)", "(pick a)", "(job 3)", "(put a)")


def test_skeleton_lists_the_periods_with_their_work():
    t = _tools_task(False)
    c = Compiled(t)
    var = black_variable(c)
    ops = _wasteful(t)
    periods = skeleton(c, ops, var)
    assert [p.value for p in periods] == [HA, HB, HA]
    assert [[str(t.operators[o]) for o in p.items] for p in periods] == [["(job 1)"], ["(job 2)"], ["(job 3)"]]
    assert all(str(t.operators[p.entry]).startswith("(pick") and str(t.operators[p.exit]).startswith("(put")
               for p in periods)
    assert [o for p in periods for o in p.ops] == ops
    # a visit without work (pick and put back) is not a period
    idle = _ops(t, "(pick b)", "(put b)") + ops
    assert skeleton(c, idle, var) == periods
    assert EMPTY not in {p.value for p in periods}


def test_independent_work_of_one_tool_is_gathered_into_one_period():
    t = _tools_task(False)
    c = Compiled(t)
    var = black_variable(c)
    ops = _wasteful(t)
    kept = []
    new = improve_periods(c, ops, var, budget=Budget(None, None), rng=random.Random(0), moves=200, record=kept.append)
    assert replay(c, new)[0]
    assert len(new) == 7 and plan_cost(c, new) == 7  # one pick and put of A less
    assert kept and kept[-1] == new
    assert len(skeleton(c, new, var)) == 2


def test_periods_of_one_tool_merge_into_one_and_the_walk_goes_on():
    t = _tools_task(False)
    ops = _ops(t, "(pick a)", "(job 1)", "(put a)", "(pick a)", "(job 3)", "(put a)")
    # a task whose goal only needs jobs 1 and 3: the two periods of tool A become one
    t1 = replace(t, goal=(D1, D3, EMPTY))
    c1 = Compiled(t1)
    new = improve_periods(c1, ops, black_variable(c1), budget=Budget(None, None), rng=random.Random(0), moves=50)
    assert replay(c1, new)[0] and len(new) == 4
    assert len(skeleton(c1, new, black_variable(c1))) == 1


def test_work_that_must_wait_for_another_tool_stays_in_its_own_period():
    t = _tools_task(True)  # job 3 needs job 2 (tool B) done, job 2 needs job 1 (tool A)
    c = Compiled(t)
    var = black_variable(c)
    ops = _wasteful(t)
    kept = []
    new = improve_periods(c, ops, var, budget=Budget(None, None), rng=random.Random(0), moves=200, record=kept.append)
    assert new == ops and not kept


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), moves=st.integers(0, 60), chained=st.booleans())
def test_period_moves_never_return_an_invalid_or_worse_plan(seed, moves, chained):
    t = _tools_task(chained)
    c = Compiled(t)
    var = black_variable(c)
    ops = _wasteful(t)
    new = improve_periods(c, ops, var, budget=Budget(None, None), rng=random.Random(seed), moves=moves)
    assert replay(c, new)[0]
    assert plan_cost(c, new) <= plan_cost(c, ops)
    # the same seed gives the same plan
    assert improve_periods(c, ops, var, budget=Budget(None, None), rng=random.Random(seed), moves=moves) == new


def test_a_period_that_cannot_run_makes_the_candidate_fail_not_the_plan():
    t = _tools_task(True)
    c = Compiled(t)
    var = black_variable(c)
    periods = skeleton(c, _wasteful(t), var)
    # job 3 before job 2: the gap before it cannot reach "job 2 done" without tool B
    banned = {o for o, _, to in var.transitions if to in (HA, HB)}
    gaps = _Gaps(c, banned, max_states=100, budget=Budget(None, None), counters=Counters())
    base = _from_plan(c, _wasteful(t), periods)
    assert base.ops == _wasteful(t) and base.cost == 9
    assert _build(c, gaps, [periods[0], periods[2], periods[1]], base, 1) is None
    built = _build(c, gaps, periods, base, 0)
    assert built.ops == _wasteful(t) and built.cost == 9


def _e05(box):
    files = generate(load_design(ROOT / "fixtures" / "designs" / f"{box}.json"), "E05")
    d = parse_domain(files.domain)
    p = parse_problem(files.problem, domain=d)
    return d, p, ground(d, p)


@pytest.mark.slow
def test_period_moves_merge_the_single_beam_periods_of_a_cantibox_plan():
    """The 20-gripper-action CantiBoxMid plan has two periods of one beam; no
    window re-plan found the 18-action plan within 30 s, period moves do."""
    d, p, t = _e05("CantiBoxMid")
    c = Compiled(t)
    var = black_variable(c)
    sym = find_symmetries(t, c)
    names = {(op.name, op.args): o for o, op in enumerate(t.operators)}
    plan = read_sas_plan((DATA / "cantibox_mid_e05_20_grippers.plan").read_text())
    ops = [names[(a.name, a.args)] for a in plan.actions]
    assert replay(c, ops)[0] and len(ops) == 96
    assert sorted(len(x.items) for x in skeleton(c, ops, var)) == [1, 1, 2, 2, 2, 2, 2, 2, 2, 4]
    new = improve_periods(c, ops, var, budget=Budget(None, None), rng=random.Random(1), moves=600, sym=sym,
                          gap_states=300)
    assert replay(c, new)[0]
    out = Plan(tuple(Action(t.operators[o].name, t.operators[o].args) for o in new), None)
    assert validate_plan((d, p), out).valid
    assert len(new) == 94 and out.counts() == {"assemble": 20, "gripper": 18, "clamp": 56}


def _gripper():
    from robarch.pddl import parse_domain_file, parse_problem_file
    from tests.search.test_windows import DATA as WDATA

    d = parse_domain_file(WDATA / "gripper_domain.pddl")
    p = parse_problem_file(WDATA / "gripper_problem.pddl", domain=d)
    return ground(d, p)


def test_gaps_use_orbits_only_towards_symmetric_targets():
    """Gripper's balls and hands are interchangeable: towards "carry b3 left"
    an orbit search would detour (it finds the state after picking b3 equal
    to the one after picking b1); towards "every ball in room B" it is exact."""
    t = _gripper()
    c = Compiled(t)
    sym = find_symmetries(t, c)
    gaps = _Gaps(c, set(), max_states=1000, budget=Budget(None, None), counters=Counters(), sym=sym)
    fact = 1 << t.facts.index("(carry b3 left)")
    ops, s = gaps.plan(c.init, fact, 0)
    assert [str(t.operators[o]) for o in ops] == ["(pick b3 rooma left)"] and s & fact
    assert gaps._sym_for(fact, 0) is None and gaps._sym_for(c.goal_mask, c.goal_neg_mask) is sym
    ops, s = gaps.plan(c.init, c.goal_mask, c.goal_neg_mask)
    assert c.is_goal(s) and len(ops) == 11  # the optimum: two trips of pick, pick, move, drop, drop, one move back


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_period_moves_with_symmetries_return_valid_plans_on_gripper(seed):
    """Gripper's black variable is a hand; its periods carry one ball each and
    the gap targets name balls and hands (not symmetric)."""
    from tests.search.test_windows import _one_ball_at_a_time

    t = _gripper()
    c = Compiled(t)
    var = black_variable(c)
    sym = find_symmetries(t, c)
    ops = _one_ball_at_a_time(t)
    new = improve_periods(c, ops, var, budget=Budget(None, None), rng=random.Random(seed), moves=40, sym=sym)
    assert replay(c, new)[0] and plan_cost(c, new) <= plan_cost(c, ops)


def test_goal_count_gaps_gather_the_work_too():
    """The default run's walk: gaps planned by A* on the goal count."""
    from robarch.search.heuristics import GoalCount

    t = _tools_task(False)
    c = Compiled(t)
    var = black_variable(c)
    new = improve_periods(c, _wasteful(t), var, budget=Budget(None, None), rng=random.Random(0), moves=200,
                          heuristic=GoalCount, gap_states=50)
    assert replay(c, new)[0] and plan_cost(c, new) == 7
    h = GoalCount(c)
    assert h(c.goal_mask)[0] == 0 and h(c.init)[0] == (c.goal_mask & ~c.init).bit_count() + (c.goal_neg_mask & c.init).bit_count()


def test_patience_stops_a_walk_whose_candidates_never_become_plans(monkeypatch):
    import robarch.search.periods as periods

    t = _tools_task(True)  # job 3 needs job 2 (tool B) done, job 2 needs job 1 (tool A)
    c = Compiled(t)
    var = black_variable(c)
    ops = _wasteful(t)
    built = []
    real = periods._build
    monkeypatch.setattr(periods, "_build", lambda *a: built.append(real(*a)) or built[-1])
    new = improve_periods(c, ops, var, budget=Budget(None, None), rng=random.Random(0), moves=500, patience=3)
    assert replay(c, new)[0] and plan_cost(c, new) <= plan_cost(c, ops)
    # it stopped at the first three failures in a row, long before 500 candidates
    assert len(built) < 500
    assert built[-3:] == [None, None, None]


def test_probe_skips_a_walk_whose_gaps_the_heuristic_cannot_plan():
    """A heuristic that sees every state as a dead end: re-planning the incumbent's own
    longest gap (clamp moves on the composite-clamp domain) fails, so the walk does not
    start: one gap search in all, where the walk without the probe tries many."""
    import sys

    sys.path.insert(0, str(ROOT / "bench" / "domains"))
    from generate import FAMILIES

    from robarch.pddl import parse_domain_file

    d = parse_domain_file(ROOT / "bench" / "domains" / "assembly-composite" / "domain.pddl")
    t = ground(d, parse_problem(FAMILIES["assembly-composite"](1, random.Random(0)), domain=d))
    c = Compiled(t)
    var = black_variable(c)
    from robarch.search import SearchOptions, solve

    plan = solve(t, options=SearchOptions(period_moves=0)).plan
    index = {(op.name, op.args): o for o, op in enumerate(t.operators)}
    ops = [index[(a.name, a.args)] for a in plan.actions]
    made = []

    class Never:
        def __init__(self, sub):
            made.append(1)

        def __call__(self, s):
            return float("inf"), []

    for probe in (True, False):
        made.clear()
        out = improve_periods(c, ops, var, budget=Budget(None, None), rng=random.Random(0), moves=50,
                              heuristic=Never, probe=probe)
        assert out == ops
        if probe:
            assert len(made) == 1
        else:
            assert len(made) > 1


def _gripper_walk(t, memo, seed=0):
    from tests.search.test_windows import _one_ball_at_a_time

    c = Compiled(t)
    ops = [next(k for k, op in enumerate(t.operators) if (op.name, op.args) == key)
           for key in ((a.name, a.args) for a in _ops_named(_gripper(), _one_ball_at_a_time(_gripper())))]
    return c, improve_periods(c, ops, black_variable(c), budget=Budget(None, None), rng=random.Random(seed), moves=40,
                              memo=memo)


def _ops_named(t, ops):
    return [t.operators[o] for o in ops]


def test_a_gap_memo_answers_a_repeated_walk_without_searching():
    t = _gripper()
    memo = GapMemo()
    c, first = _gripper_walk(t, memo)
    searched = sum(len(tab) for tab in memo.entries.values())
    assert searched > 0 and memo.hits == 0
    _, again = _gripper_walk(t, memo)
    assert again == first and memo.hits == searched  # every gap of the second walk came from the memo
    _, plain = _gripper_walk(t, None)
    assert plain == first  # the memo changes nothing on the task it was filled on


def _goal_gap(t, memo):
    c = Compiled(t)
    gaps = _Gaps(c, set(), max_states=1000, budget=Budget(None, None), counters=Counters(), memo=memo)
    return c, gaps.plan(c.init, c.goal_mask, c.goal_neg_mask)


def test_a_remembered_gap_that_no_longer_runs_is_planned_anew():
    """The next task forbids the remembered plan's first pick (as a collision found would): the plan
    fails to run there and another is planned, one that runs in the new task."""
    t = _gripper()
    memo = GapMemo()
    _, (first, _) = _goal_gap(t, memo)
    banned = (t.operators[first[0]].name, t.operators[first[0]].args)
    never = len(t.facts)
    ops = tuple(replace(op, pre=(*op.pre, never)) if (op.name, op.args) == banned else op for op in t.operators)
    t2 = replace(t, facts=(*t.facts, "(blocked)"), atoms=(*t.atoms, ("blocked", ())), operators=ops)
    c2, (again, s) = _goal_gap(t2, memo)
    assert memo.hits == 0 and c2.is_goal(s) and replay(c2, again)[0]
    assert banned not in {(t2.operators[o].name, t2.operators[o].args) for o in again}
    # the new plan is remembered in its place: a third task like the second takes it from the memo
    _, (third, _) = _goal_gap(replace(t2), memo)
    assert memo.hits == 1 and third == again


def test_a_gap_memo_translates_a_task_whose_facts_are_numbered_otherwise():
    t = _gripper()
    memo = GapMemo()
    _, (first, _) = _goal_gap(t, memo)
    perm = list(reversed(range(len(t.facts))))  # fact i of t is fact perm[i] of t2

    def m(ids):
        return tuple(sorted(perm[i] for i in ids))

    ops = tuple(replace(op, pre=m(op.pre), pre_neg=m(op.pre_neg), add=m(op.add), delete=m(op.delete)) for op in t.operators)
    t2 = replace(t, facts=tuple(reversed(t.facts)), atoms=tuple(reversed(t.atoms)), operators=ops,
                 init=frozenset(perm[i] for i in t.init), goal=m(t.goal), goal_neg=m(t.goal_neg))
    c2, (again, s) = _goal_gap(t2, memo)
    assert memo.hits == 1 and c2.is_goal(s)
    assert [str(t2.operators[o]) for o in again] == [str(t.operators[o]) for o in first]


def test_a_small_gap_space_is_searched_to_the_end_and_answers_exactly():
    """Gripper from the start: its whole space (robot room, four balls, two hands) is small, so a gap to
    "every ball in room B" is the cheapest path in it, and a target outside it (a ball carried by a hand that
    the banned operators never fill) has no gap — a proof, not a budget."""
    t = _gripper()
    c = Compiled(t)
    exact = _Gaps(c, set(), max_states=1000, budget=Budget(None, None), counters=Counters(), space_states=10_000)
    ops, s = exact.plan(c.init, c.goal_mask, c.goal_neg_mask)
    assert c.is_goal(s) and replay(c, ops)[0] and plan_cost(c, ops) == 21 and len(ops) == 11 and exact.spaces[c.init] is not None
    astar = _Gaps(c, set(), max_states=1000, budget=Budget(None, None), counters=Counters())
    assert plan_cost(c, astar.plan(c.init, c.goal_mask, c.goal_neg_mask)[0]) >= plan_cost(c, ops)
    picks_left = {o for o, op in enumerate(t.operators) if op.name == "pick" and op.args[2] == "left"}
    banned = _Gaps(c, picks_left, max_states=1000, budget=Budget(None, None), counters=Counters(), space_states=10_000)
    fact = 1 << t.facts.index("(carry b3 left)")
    assert banned.plan(c.init, fact, 0) is None and banned.spaces[c.init] is not None


def test_a_gap_space_larger_than_the_limit_is_left_to_a_star():
    t = _gripper()
    c = Compiled(t)
    small = _Gaps(c, set(), max_states=1000, budget=Budget(None, None), counters=Counters(), space_states=5)
    ops, s = small.plan(c.init, c.goal_mask, c.goal_neg_mask)
    assert c.is_goal(s) and small.spaces[c.init] is None


def test_an_unknown_gap_heuristic_is_refused_when_the_options_are_made():
    from robarch.search.improve import ImproveOptions

    with pytest.raises(ValueError, match="gap_heuristic"):
        ImproveOptions(gap_heuristic="ff")
    assert ImproveOptions(gap_heuristic="goalcount").gap_heuristic == "goalcount"


def test_gap_searches_leave_the_banned_operators_out_of_their_heuristic_too():
    """A target only a banned operator reaches (a ball in the left hand, every left pick banned): h_add
    without those operators sees a dead end at once, where with them it sent A* through its whole budget."""
    t = _gripper()
    c = Compiled(t)
    picks_left = {o for o, op in enumerate(t.operators) if op.name == "pick" and op.args[2] == "left"}
    counters = Counters()
    gaps = _Gaps(c, picks_left, max_states=1000, budget=Budget(None, None), counters=counters)
    fact = 1 << t.facts.index("(carry b3 left)")
    assert gaps.plan(c.init, fact, 0) is None
    assert counters.expanded == 0
    # the right hand is still there: its gaps are planned as before
    right = 1 << t.facts.index("(carry b3 right)")
    ops, s = gaps.plan(c.init, right, 0)
    assert s & right and [str(t.operators[o]) for o in ops] == ["(pick b3 rooma right)"]


def _counting_builds(monkeypatch):
    import robarch.search.periods as periods

    made = []
    real = periods._build

    def build(*a, **kw):
        made.append(a[2])
        return real(*a, **kw)

    monkeypatch.setattr(periods, "_build", build)
    return made


def test_a_paused_walk_goes_on_with_the_moves_it_had_left(monkeypatch):
    """A walk that stopped at a cheaper plan leaves a pause; the next walk from the same plan goes on from
    there (the skeleton before the candidate, the generator's state) and makes only the moves left."""
    from robarch.search.periods import WalkPause

    made = _counting_builds(monkeypatch)
    t = _tools_task(False)
    c = Compiled(t)
    var = black_variable(c)
    ops = _wasteful(t)
    pause: list = []
    first = improve_periods(c, ops, var, budget=Budget(None, None), rng=random.Random(0), moves=200,
                            record=lambda o: True, pause=pause)
    assert plan_cost(c, first) < plan_cost(c, ops) and len(pause) == 1
    p = pause[0]
    assert isinstance(p, WalkPause) and p.moves < 200 and len(made) <= 200 - p.moves
    tried = len(made)
    # the same task grounded again (other indices are fine: the pause is kept by name)
    c2 = Compiled(replace(t))
    again: list = []
    second = improve_periods(c2, ops, black_variable(c2), budget=Budget(None, None), rng=random.Random(0), moves=200,
                             record=lambda o: True, resume=p, pause=again)
    assert replay(c2, second)[0] and len(made) - tried <= p.moves
    assert p.restore(c2) is not None
    # never more moves in all than one walk has
    assert len(made) <= 200


def test_a_pause_whose_skeleton_no_longer_runs_goes_on_from_the_incumbent():
    t = _tools_task(False)
    c = Compiled(t)
    var = black_variable(c)
    ops = _wasteful(t)
    pause: list = []
    improve_periods(c, ops, var, budget=Budget(None, None), rng=random.Random(0), moves=200, record=lambda o: True,
                    pause=pause)
    # a task where putting tool B down is gone: the paused skeleton (it uses B) cannot be rebuilt there
    t2 = replace(t, operators=tuple(op for op in t.operators if str(op) != "(put b)"))
    c2 = Compiled(t2)
    assert pause[0].restore(c2) is None


def test_a_barren_walk_is_not_repeated_from_the_same_plan_on_a_task_grounded_again(monkeypatch):
    """improvement_round keeps the plans (by name) a walk found nothing cheaper from: the round on another
    grounding of the task (what a collision found gives the loop) does not walk from them again."""
    import robarch.search.periods as periods
    from robarch.search.improve import ImproveOptions, View, improvement_round

    walks = []
    real = periods.improve_periods
    monkeypatch.setattr(periods, "improve_periods", lambda *a, **kw: walks.append(1) or real(*a, **kw))
    t = _tools_task(True)  # chained: nothing to gather, the walk finds nothing
    options = ImproveOptions(first_states=100, max_states=100, period_moves=30)
    barren: set = set()
    for _ in range(2):
        c = Compiled(replace(t))
        ops = _ops(t, "(pick a)", "(job 1)", "(put a)", "(pick b)", "(job 2)", "(put b)", "(pick a)", "(job 3)", "(put a)")
        out = improvement_round(View(c, ops, black_variable(c)), 100, options, Budget(None, None), barren=barren)
        assert replay(c, out)[0]
    assert len(walks) == 1 and len(barren) == 1
