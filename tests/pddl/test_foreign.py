"""Standard PDDL written elsewhere: one small domain per construct that robarch
once rejected or mishandled (types used as predicates, derived predicates,
conditional effects that split an action into thousands of operators, a
static 'when' condition under a forall, ADL with either types and costs).
Every plan is replayed by both validators: the grounded one and the lifted
one (first-order semantics, independent of the grounder)."""

from collections import deque
from pathlib import Path

import pytest

from robarch.errors import InputError, InternalError
from robarch.pddl import GroundingBug, ground, parse_domain, parse_domain_file, parse_problem, parse_problem_file, write_domain
from robarch.search import Status, solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.search.heuristics import LMCut, Relaxed

DATA = Path(__file__).parent / "data" / "foreign"
NAMES = ("typepred", "axioms", "condeff", "staticwhen", "adl")


def _load(name):
    d = parse_domain_file(DATA / f"{name}_domain.pddl")
    p = parse_problem_file(DATA / f"{name}_problem.pddl", domain=d)
    return d, p, ground(d, p)


def _bfs_cost(c: Compiled) -> int | None:
    """Optimal plan length by breadth-first search on the compiled task."""
    seen = {c.init}
    layer = deque([(c.init, 0)])
    while layer:
        s, n = layer.popleft()
        if c.is_goal(s):
            return n
        for o in c.applicable(s):
            t = c.apply(s, o)
            if t not in seen:
                seen.add(t)
                layer.append((t, n + 1))
    return None


@pytest.mark.parametrize("name", NAMES)
def test_foreign_domain_solved_and_validated_twice(name):
    d, p, t = _load(name)
    assert not [w for w in d.warnings + p.warnings]
    r = solve(t)
    assert r.status.solved
    assert validate_plan(t, r.plan).valid
    lifted = validate_plan((d, p), r.plan)
    assert lifted.valid, lifted
    if p.metric is not None:
        assert lifted.cost == pytest.approx(r.plan.cost)


@pytest.mark.parametrize("name", NAMES)
def test_foreign_domain_optimal_matches_breadth_first(name):
    d, p, t = _load(name)
    if p.metric is not None:
        pytest.skip("action costs: breadth-first counts steps")
    best = _bfs_cost(Compiled(t))
    r = solve(t, optimal=True)
    assert r.status is Status.SOLVED_OPTIMALLY
    assert len(r.plan) == best
    assert validate_plan((d, p), r.plan).valid


def test_type_names_are_unary_static_predicates():
    d, p, t = _load("typepred")
    board = [o for o in t.operators if o.name == "board"]
    # (person ?p) and (aircraft ?a) hold of the objects of those types only, folded away
    assert {o.args[:2] for o in board} == {("p1", "a1"), ("p2", "a1")}
    assert not any(f.startswith("(person") or f.startswith("(aircraft") for f in t.facts)


def test_type_predicate_false_for_objects_of_other_types():
    text = """(define (domain q) (:requirements :typing) (:types a b)
      (:predicates (done ?x - object))
      (:action go :parameters (?x - object) :precondition (a ?x) :effect (done ?x)))"""
    d = parse_domain(text)
    p = parse_problem("(define (problem r) (:domain q) (:objects x - a y - b) (:init) (:goal (done y)))", domain=d)
    t = ground(d, p)
    assert [str(o) for o in t.operators] == ["(go x)"]
    assert solve(t).status is Status.UNSOLVABLE


def test_axioms_grounded_in_layers_and_never_initial():
    d, p, t = _load("axioms")
    layers = {t.facts[a.head].split()[0][1:]: a.layer for a in t.axioms}
    assert layers == {"reachable": 0, "isolated": 1}
    assert not t.derived & t.init
    c = Compiled(t)
    reach = {t.facts[i] for i in t.derived if (c.init >> i) & 1}
    assert reach == {"(reachable r1)", "(reachable r2)", "(isolated r3)", "(isolated r4)"}


def test_derived_predicates_round_trip_through_the_writer():
    d, _, _ = _load("axioms")
    again = parse_domain(write_domain(d))
    assert again.derived == d.derived


def test_derived_predicate_must_be_declared_and_not_changed_by_actions():
    with pytest.raises(InputError, match=r"expected a predicate declared in :predicates, found 'r'"):
        parse_domain("(define (domain x) (:requirements :derived-predicates) (:predicates (p)) (:derived (r) (p)))")
    with pytest.raises(InputError, match=r"found derived predicate 'r' changed by action 'a'"):
        parse_domain("(define (domain x) (:requirements :derived-predicates) (:predicates (p) (r)) (:derived (r) (p))"
                     " (:action a :parameters () :precondition (p) :effect (r)))")


def test_unstratified_axioms_are_a_located_input_error():
    d = parse_domain("(define (domain x) (:requirements :derived-predicates :negative-preconditions)\n"
                     " (:predicates (p) (r)) (:derived (r) (not (r)))\n"
                     " (:action a :parameters () :precondition (r) :effect (p)))")
    pr = parse_problem("(define (problem y) (:domain x) (:init) (:goal (p)))", domain=d)
    with pytest.raises(InputError, match=r"domain.pddl:2:24: expected stratified derived predicates, found 'r' depending on its own negation"):
        ground(d, pr)


def test_conditional_effects_stay_in_one_operator_per_action():
    _, _, t = _load("condeff")
    rows = [o for o in t.operators if o.name == "flip-row"]
    assert len(rows) == 1 and len(rows[0].conditional) == 24
    flips = [o for o in t.operators if o.name == "flip"]
    assert len(flips) == 12 and all(len(o.conditional) == 2 for o in flips)


def test_conditions_read_before_the_action():
    _, _, t = _load("condeff")
    c = Compiled(t)
    row = next(i for i, o in enumerate(t.operators) if o.name == "flip-row")
    on = {t.facts[i] for i in range(len(t.facts)) if t.facts[i].startswith("(on ")}
    s = c.apply(c.init, row)
    now_on = {t.facts[i] for i in range(len(t.facts)) if (s >> i) & 1 and t.facts[i].startswith("(on ")}
    assert now_on == on - {"(on l0)", "(on l1)", "(on l2)"}
    assert c.apply(s, row) == c.init


def test_static_when_condition_under_forall_grounds():
    # was "internal: unreachable add effect" reported as bad input
    _, _, t = _load("staticwhen")
    move = next(o for o in t.operators if o.name == "move" and o.args == ("p1", "s1", "s2"))
    assert [t.facts[i] for i in move.add] == ["(at p1 s2)", "(blocked s1)"]


def test_grounder_bugs_are_internal_errors():
    assert issubclass(GroundingBug, InternalError)
    assert not issubclass(GroundingBug, InputError)


def test_relaxed_heuristics_see_conditional_effects_and_axioms():
    for name in ("condeff", "axioms", "adl"):
        _, _, t = _load(name)
        c = Compiled(t)
        best = _bfs_cost(c) if t.unit_cost else None
        for mode in ("max", "add", "ff"):
            h, pref = Relaxed(c, mode)(c.init)
            assert 0 < h < float("inf")
            assert all(0 <= o < c.n_ops for o in pref)
        hmax, _ = Relaxed(c, "max")(c.init)
        lm, _ = LMCut(c)(c.init)
        assert hmax <= lm or c.has_cond
        if best is not None:
            assert lm <= best and hmax <= best


def test_goal_state_has_heuristic_zero_with_axioms():
    d, p, t = _load("axioms")
    c = Compiled(t)
    r = solve(t)
    s = c.init
    ops = {(o.name, o.args): i for i, o in enumerate(t.operators)}
    for a in r.plan.actions:
        s = c.apply(s, ops[(a.name, tuple(a.args))])
    assert c.is_goal(s)
    for mode in ("max", "add", "ff"):
        assert Relaxed(c, mode)(s)[0] == 0
