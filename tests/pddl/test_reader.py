from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robarch.errors import InputError
from robarch.pddl import (
    parse_domain,
    parse_domain_file,
    parse_problem,
    parse_problem_file,
    parse_stream_file,
    write_domain,
    write_problem,
    write_stream_file,
)
from robarch.pddl.ast import And, Atom, Exists, Forall, Imply, Not, Or

DATA = Path(__file__).parent / "data"
ROOT = Path(__file__).parents[2]
PAIRS = [
    ("clamps_domain.pddl", "cantibox_left_e05.pddl"),
    ("blocks_domain.pddl", "blocks_problem.pddl"),
    ("briefcase_domain.pddl", "briefcase_problem.pddl"),
]
GOLDEN = sorted((ROOT / "tests" / "generate" / "golden").glob("*/*/domain.pddl"))




@pytest.mark.parametrize("domain_file,problem_file", PAIRS)
def test_round_trip_hand_written(domain_file, problem_file):
    d = parse_domain_file(DATA / domain_file)
    p = parse_problem_file(DATA / problem_file, domain=d)
    d2 = parse_domain(write_domain(d), "again.pddl")
    p2 = parse_problem(write_problem(p), "again.pddl", domain=d2)
    assert d2 == d
    assert p2 == p
    # writing is a fixed point
    assert write_domain(d2) == write_domain(d)


@pytest.mark.parametrize("domain_path", GOLDEN, ids=lambda p: p.parent.name)
def test_round_trip_generated(domain_path):
    d = parse_domain_file(domain_path)
    p = parse_problem_file(domain_path.parent / "problem.pddl", domain=d)
    assert parse_domain(write_domain(d)) == d
    assert parse_problem(write_problem(p), domain=d) == p
    assert d.warnings == () and p.warnings == ()
    stream = domain_path.parent / "stream.pddl"
    if stream.exists():
        s = parse_stream_file(stream.read_text(), str(stream), domain=d)
        assert s.streams
        assert parse_stream_file(write_stream_file(s), domain=d) == s


def test_reads_third_party_quirks_with_warnings():
    d = parse_domain_file(DATA / "blocks_domain.pddl")
    assert d.name == "blocks"  # case folded
    assert [a.name for a in d.actions] == ["pick-up", "put-down", "stack", "unstack"]
    messages = [w.message for w in d.warnings]
    assert any("'exists' used but :existential-preconditions" in m for m in messages)
    assert any("'not' used but :negative-preconditions" in m for m in messages)
    assert all(w.severity == "warning" for w in d.warnings)
    assert d.warnings[0].where.startswith(str(DATA / "blocks_domain.pddl") + ":16:")
    p = parse_problem_file(DATA / "blocks_problem.pddl", domain=d)
    assert any("names domain 'blocksworld'" in w.message for w in p.warnings)
    assert p.objects[0].name == "d"


def test_unstack_precondition_structure():
    d = parse_domain_file(DATA / "blocks_domain.pddl")
    pre = d.action("unstack").precondition
    assert isinstance(pre, And)
    assert pre.parts[-1] == Not(Exists(pre.parts[-1].part.variables, Atom("holding", ("?z",))))


def test_features_and_costs():
    d = parse_domain_file(DATA / "briefcase_domain.pddl")
    assert d.warnings == ()
    assert [c.name for c in d.constants] == ["briefcase-keys"]
    p = parse_problem_file(DATA / "briefcase_problem.pddl", domain=d)
    assert p.metric is not None and p.metric[1].name == "total-cost"
    assert len(p.numeric_init) == 7


def test_stream_file():
    s = parse_stream_file((DATA / "stream.pddl").read_text(), "stream.pddl")
    assert [x.name for x in s.streams] == ["plan_beam_assembly", "test_traj_collision"]
    first = s.streams[0]
    assert [v.name for v in first.inputs] == ["?beam"] and [v.name for v in first.outputs] == ["?traj"]
    assert first.certified == And((Atom("traj", ("?traj",)), Atom("beam_traj", ("?beam", "?traj"))))
    assert s.streams[1].outputs == ()
    assert first.where == "stream.pddl:3:3"


BAD = [
    ("(define (domain d) (:predicates (p)) (:action a :parameters () :precondition (q) :effect (p)))",
     r"domain.pddl:1:79: expected a declared predicate, found 'q' \(in action 'a'\)"),
    ("(define (domain d)\n  (:predicates (p ?x))\n  (:action a :parameters (?x) :precondition (p ?y) :effect (p ?x)))",
     r"domain.pddl:3:48: expected a declared variable, found '\?y'"),
    ("(define (domain d) (:predicates (p)) (:action a :paramters () :effect (p)))",
     r"domain.pddl:1:49: expected ':parameters', ':precondition' or ':effect', found ':paramters'"),
    ("(define (domain d) (:predicates (p))", r"domain.pddl:1:1: expected '\)' to close the list opened here, found the end of the file"),
    ("(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :effect (p)))",
     r"expected 1 argument\(s\) to 'p', found 0"),
    ("(define (problem p) (:domain d) (:objects a) (:init (p a)))", r"problem.pddl:1:1: expected a '\(:goal \.\.\.\)' section, found none"),
    ("(define (domain d) (:predicates (p)) (:action a :parameters (?x - thing) :effect (p)))",
     r"expected a declared type, found 'thing' for parameter '\?x'"),
    ("(define (domain d)) extra", r"domain.pddl:1:21: expected the end of the file after the first '\(define \.\.\.\)', found 'extra'"),
]


@pytest.mark.parametrize("text,match", BAD)
def test_located_errors(text, match):
    parse = parse_problem if text.startswith("(define (problem") else parse_domain
    with pytest.raises(InputError, match=match):
        parse(text)


def test_unknown_object_in_problem_is_located():
    d = parse_domain("(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :precondition (p ?x) :effect (not (p ?x))))")
    with pytest.raises(InputError, match=r"problem.pddl:2:13: expected a declared object or constant, found 'b'"):
        parse_problem("(define (problem q) (:domain d) (:objects a)\n  (:init (p b)) (:goal (p a)))", domain=d)


def test_unsupported_requirements_listed_up_front():
    text = "(define (domain d) (:requirements :strips :durative-actions :timed-initial-literals) (:predicates (p)))"
    with pytest.raises(InputError) as info:
        parse_domain(text)
    problems = info.value.problems
    assert len(problems) == 2
    assert problems[0].where == "domain.pddl:1:43"
    assert "unsupported requirement :durative-actions" in problems[0].message
    assert "not supported here: :durative-actions, :timed-initial-literals" in problems[0].message


def test_unknown_requirement_is_a_warning():
    d = parse_domain("(define (domain d) (:requirements :strips :fancy) (:predicates (p)))")
    assert [w.message for w in d.warnings] == ["unknown requirement :fancy ignored"]


# -------------------------------------------------------------- property: formulas round trip

PREDS = {"p": 0, "q": 1, "r": 2}
VARS = ["?a", "?b"]


def _atoms():
    return st.one_of(
        st.just(Atom("p")),
        st.sampled_from(VARS).map(lambda v: Atom("q", (v,))),
        st.tuples(st.sampled_from(VARS), st.sampled_from(VARS)).map(lambda t: Atom("r", t)),
    )


formulas = st.recursive(
    _atoms(),
    lambda inner: st.one_of(
        inner.map(Not),
        st.lists(inner, max_size=3).map(lambda xs: And(tuple(xs))),
        st.lists(inner, max_size=3).map(lambda xs: Or(tuple(xs))),
        st.tuples(inner, inner).map(lambda t: Imply(*t)),
        inner.map(lambda f: Forall((), f)),
        inner.map(lambda f: Exists((), f)),
    ),
    max_leaves=8,
)


@settings(max_examples=60, deadline=None)
@given(formulas)
def test_formula_round_trip(f):
    from robarch.pddl.writer import write_formula

    text = (
        "(define (domain t) (:requirements :adl) (:predicates (p) (q ?x) (r ?x ?y))"
        f" (:action a :parameters (?a ?b) :precondition {write_formula(f)} :effect (p)))"
    )
    d = parse_domain(text)
    assert d.actions[0].precondition == f
