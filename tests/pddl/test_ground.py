from pathlib import Path

import pytest

from robarch.errors import InputError
from robarch.pddl import Grounder, ground, parse_domain, parse_domain_file, parse_problem, parse_problem_file
from robarch.pddl.ast import Atom

DATA = Path(__file__).parent / "data"


def _task(domain_text, problem_text, **kw):
    d = parse_domain(domain_text)
    p = parse_problem(problem_text, domain=d)
    return ground(d, p, **kw)


def _ops(task):
    return sorted(str(o) for o in task.operators)


def _pre(task, op):
    return sorted(task.facts[i] for i in op.pre), sorted(task.facts[i] for i in op.pre_neg)


MOVE = """(define (domain m) (:requirements :typing)
  (:types place robot)
  (:predicates (at ?r - robot ?p - place) (road ?a ?b - place) (visited ?p - place))
  (:action go :parameters (?r - robot ?a ?b - place)
    :precondition (and (at ?r ?a) (road ?a ?b))
    :effect (and (not (at ?r ?a)) (at ?r ?b) (visited ?b))))"""


def test_statics_prune_and_fold():
    t = _task(MOVE, """(define (problem p) (:domain m) (:objects a b c d - place r - robot)
      (:init (at r a) (road a b) (road b c) (road d a)) (:goal (visited c)))""")
    # only roads that exist, and only from reachable places: d is never reached
    assert _ops(t) == ["(go r a b)", "(go r b c)"]
    # the static road facts are folded away
    assert all("road" not in f for f in t.facts)
    assert sorted(t.facts) == ["(at r a)", "(at r b)", "(at r c)", "(visited b)", "(visited c)"]
    op = t.operators[0]
    assert _pre(t, op) == (["(at r a)"], [])
    assert sorted(t.facts[i] for i in op.add) == ["(at r b)", "(visited b)"]
    assert sorted(t.facts[i] for i in op.delete) == ["(at r a)"]
    assert [t.facts[i] for i in t.goal] == ["(visited c)"]
    assert {t.facts[i] for i in t.init} == {"(at r a)"}


def test_extra_init_regrounds_cheaply():
    d = parse_domain(MOVE)
    p = parse_problem("""(define (problem p) (:domain m) (:objects a b c - place r - robot)
      (:init (at r a)) (:goal (visited c)))""", domain=d)
    g = Grounder(d, p)
    assert g.ground().operators == ()
    assert g.ground().unsolvable
    t = g.ground([Atom("road", ("a", "b")), ("road", ("b", "c"))])
    assert _ops(t) == ["(go r a b)", "(go r b c)"]
    assert not t.unsolvable


QUANT = """(define (domain q) (:requirements :adl)
  (:types element)
  (:predicates (joint ?a ?b - element) (done ?b - element) (ready))
  (:action build :parameters (?b - element)
    :precondition (and (not (done ?b)) (forall (?e - element) (imply (joint ?e ?b) (done ?e))))
    :effect (done ?b))
  (:action finish :parameters ()
    :precondition (or (ready) (exists (?e - element) (and (done ?e) (not (joint ?e ?e)))))
    :effect (ready)))"""


def test_quantifiers_expand_over_objects_and_statics():
    t = _task(QUANT, """(define (problem p) (:domain q) (:objects x y z - element)
      (:init (joint x y) (joint y z) (joint x z)) (:goal (ready)))""")
    build = {o.args: o for o in t.operators if o.name == "build"}
    assert _pre(t, build[("x",)]) == ([], ["(done x)"])
    assert _pre(t, build[("y",)]) == (["(done x)"], ["(done y)"])
    assert _pre(t, build[("z",)]) == (["(done x)", "(done y)"], ["(done z)"])
    # the disjunction splits finish into one operator per disjunct
    finish = sorted(_pre(t, o)[0] for o in t.operators if o.name == "finish")
    assert finish == [["(done x)"], ["(done y)"], ["(done z)"], ["(ready)"]]


def test_equality_and_negated_statics():
    t = _task("""(define (domain e) (:requirements :equality :negative-preconditions)
      (:predicates (blocked ?a ?b) (link ?a ?b))
      (:action connect :parameters (?a ?b) :precondition (and (not (= ?a ?b)) (not (blocked ?a ?b)))
        :effect (link ?a ?b)))""",
        """(define (problem p) (:domain e) (:objects a b c) (:init (blocked a b)) (:goal (link c a)))""")
    assert _ops(t) == ["(connect a c)", "(connect b a)", "(connect b c)", "(connect c a)", "(connect c b)"]


def test_conditional_effects_stay_in_one_operator():
    d = parse_domain_file(DATA / "briefcase_domain.pddl")
    p = parse_problem_file(DATA / "briefcase_problem.pddl", domain=d)
    t = ground(d, p)
    assert not t.unit_cost and t.general
    moves = [o for o in t.operators if o.name == "move" and o.args == ("home", "office")]
    # three portables whose (in ?p) is fluent: one operator with three conditional effects
    assert len(moves) == 1
    (move,) = moves
    assert move.cost == 7
    assert [t.facts[i] for i in move.add] == ["(at-bc office)"]
    assert sorted((t.facts[e.pre[0]], t.facts[e.add[0]], t.facts[e.delete[0]]) for e in move.conditional) == [
        ("(in briefcase-keys)", "(at briefcase-keys office)", "(at briefcase-keys home)"),
        ("(in dictionary)", "(at dictionary office)", "(at dictionary home)"),
        ("(in paycheck)", "(at paycheck office)", "(at paycheck home)"),
    ]
    takeout = [o for o in t.operators if o.name == "take-out"]
    assert {o.cost for o in takeout} == {1.0}


def test_negative_goal_and_unit_costs_without_metric():
    t = ground(parse_domain_file(DATA / "blocks_domain.pddl"), parse_problem_file(DATA / "blocks_problem.pddl"))
    assert t.unit_cost and {o.cost for o in t.operators} == {1.0}
    assert any("names domain" in w.message for w in t.warnings)
    # unstack's (not (exists (?z) (holding ?z))) became four negative preconditions
    op = next(o for o in t.operators if o.name == "unstack")
    assert len(op.pre_neg) == 4


def test_clamp_domain_grounds_small():
    d = parse_domain_file(DATA / "clamps_domain.pddl")
    p = parse_problem_file(DATA / "cantibox_left_e05.pddl", domain=d)
    t = ground(d, p)
    names = [o.name for o in t.operators]
    # one attach per clamp of the matching type per clamped joint: 4 clamps, 2 types, 24 joints
    assert names.count("attach_clamp_to_joint") == 48
    assert names.count("detach_clamp_from_joint") == 48
    assert names.count("assemble_beam_by_clamping_method") == 14
    assert len(t.operators) == 130


def test_missing_function_value_is_reported():
    d = parse_domain_file(DATA / "briefcase_domain.pddl")
    p = parse_problem("""(define (problem x) (:domain briefcase) (:objects home office - location)
      (:init (at-bc home) (road home office)) (:goal (at-bc office)) (:metric minimize (total-cost)))""", domain=d)
    with pytest.raises(InputError, match=r"expected a value for \(distance home office\) in :init"):
        ground(d, p)


def test_grounding_is_deterministic():
    d = parse_domain_file(DATA / "clamps_domain.pddl")
    p = parse_problem_file(DATA / "cantibox_mid_e05.pddl", domain=d)
    assert ground(d, p) == ground(d, p)


# ------------------------------------------- forall with a static antecedent

GUARD = """(define (domain g) (:requirements :typing :universal-preconditions :negative-preconditions)
  (:types thing box - thing)
  (:predicates (link ?a ?b - thing) (done ?x - thing) (free ?x - thing))
  (:action finish :parameters (?b - box)
    :precondition (and (free ?b)
      (forall (?e - box) (imply (link ?e ?b) (done ?e)))
      (forall (?b - thing) (or (not (link ?b ?b)) (free ?b))))
    :effect (and (done ?b) (not (free ?b)))))"""

GUARD_PROBLEM = """(define (problem p) (:domain g) (:objects b1 b2 b3 - box t1 - thing)
  (:init (free b1) (free b2) (free b3) (free t1) (link b1 b2) (link t1 b3) (link t1 t1))
  (:goal (and (done b1) (done b2) (done b3))))"""


def _unguarded(monkeypatch, d, p):
    monkeypatch.setattr(Grounder, "_guard", lambda self, f: None)
    return Grounder(d, p).ground()


def test_forall_with_static_antecedent_ranges_over_its_facts_only(monkeypatch):
    d = parse_domain(GUARD)
    p = parse_problem(GUARD_PROBLEM, domain=d)
    t = ground(d, p)
    # (link t1 b3): t1 is no box, so finishing b3 waits for no box; b2 waits
    # for b1, the box linked to it; the second forall re-binds ?b over all
    # things: (link t1 t1) asks every action for (free t1)
    pres = {op.args: _pre(t, op) for op in t.operators}
    assert pres == {
        ("b1",): (["(free b1)", "(free t1)"], []),
        ("b2",): (["(done b1)", "(free b2)", "(free t1)"], []),
        ("b3",): (["(free b3)", "(free t1)"], []),
    }
    assert t == _unguarded(monkeypatch, d, p)


@pytest.mark.parametrize("domain, problem", [
    ("clamps_domain.pddl", "cantibox_left_e05.pddl"),
    ("clamps_domain.pddl", "cantibox_mid_e05.pddl"),
    ("blocks_domain.pddl", "blocks_problem.pddl"),
    ("briefcase_domain.pddl", "briefcase_problem.pddl"),
])
def test_guarded_grounding_equals_plain_expansion(monkeypatch, domain, problem):
    d = parse_domain_file(DATA / domain)
    p = parse_problem_file(DATA / problem, domain=d)
    fast = ground(d, p)
    assert fast == _unguarded(monkeypatch, d, p)
