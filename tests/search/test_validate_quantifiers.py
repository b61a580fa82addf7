"""The lifted validator's quantifiers through the state's atoms (robarch.search.validate._exists
with an indexed state) agree with enumerating every binding over the object pools."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from robarch.pddl.reader import parse_domain, parse_problem
from robarch.search.validate import _State, _World

DOMAIN = """
(define (domain q)
  (:requirements :strips :typing :negative-preconditions :existential-preconditions :universal-preconditions)
  (:types element clamp - object)
  (:constants c0 - clamp)
  (:predicates (joint ?a ?b - element) (done ?a - element) (on ?c - clamp ?a ?b - element) (hit ?a ?b - element))
  (:action go :parameters (?x - element)
    :precondition (and
      (forall (?e - element) (imply (joint ?e ?x) (done ?e)))
      (not (exists (?a ?b - element) (and (on c0 ?a ?b) (hit ?x ?a))))
      (exists (?c - clamp) (on ?c ?x ?x))
      (forall (?a ?b - element) (or (not (hit ?a ?b)) (done ?b) (joint ?b ?a))))
    :effect (done ?x)))
"""
PROBLEM = """
(define (problem q1) (:domain q)
  (:objects e0 e1 e2 e3 - element c1 - clamp)
  (:init) (:goal (done e0)))
"""
ELEMENTS = ("e0", "e1", "e2", "e3")
CLAMPS = ("c0", "c1")

atoms = st.one_of(
    st.tuples(st.just("joint"), st.tuples(st.sampled_from(ELEMENTS), st.sampled_from(ELEMENTS))),
    st.tuples(st.just("done"), st.tuples(st.sampled_from(ELEMENTS))),
    st.tuples(st.just("hit"), st.tuples(st.sampled_from(ELEMENTS), st.sampled_from(ELEMENTS))),
    st.tuples(st.just("on"), st.tuples(st.sampled_from(CLAMPS + ELEMENTS), st.sampled_from(ELEMENTS),
                                       st.sampled_from(ELEMENTS))),
)


@settings(max_examples=300, deadline=None)
@given(facts=st.sets(atoms, max_size=14), x=st.sampled_from(ELEMENTS))
def test_indexed_quantifiers_agree_with_enumeration(facts, x):
    domain = parse_domain(DOMAIN, "q.pddl")
    problem = parse_problem(PROBLEM, "q1.pddl", domain=domain)
    w = _World(domain, problem)
    pre = domain.actions[0].precondition
    for part in pre.parts:
        plain = w.holds(part, {"?x": x}, set(facts))  # a plain set: every binding over the pools
        indexed = w.holds(part, {"?x": x}, _State(set(facts)))
        assert plain == indexed, part
