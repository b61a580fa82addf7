"""Fuzzing the PDDL reader, the grounder and ``plan DOMAIN PROBLEM`` with damaged PDDL (issue 14)."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from robarch.errors import InputError
from tests.fuzz.harness import ROOT, budget, run_cli
from tests.fuzz.mutate import text_mutated

DATA = ROOT / "tests" / "pddl" / "data"
PAIRS = [(DATA / "blocks_domain.pddl", DATA / "blocks_problem.pddl"),
         (DATA / "briefcase_domain.pddl", DATA / "briefcase_problem.pddl")]
TEXTS = [(d.read_text(encoding="utf-8"), p.read_text(encoding="utf-8")) for d, p in PAIRS]


def _frame3_e05() -> tuple[str, str]:
    from robarch.design import load_design
    from robarch.generate import generate

    g = generate(load_design(ROOT / "fixtures" / "designs" / "frame3.json"), "E05")
    return g.domain, g.problem


TEXTS.append(_frame3_e05())


def _expected_errors():
    from robarch.pddl.ground import GroundingError

    return (InputError, GroundingError)


@st.composite
def damaged_pair(draw):
    domain, problem = draw(st.sampled_from(TEXTS))
    which = draw(st.sampled_from(["domain", "problem", "both"]))
    if which in ("domain", "both"):
        domain = draw(text_mutated(domain))
    if which in ("problem", "both"):
        problem = draw(text_mutated(problem))
    return domain, problem


@budget(80)
@given(pair=damaged_pair())
def test_reader_and_grounder_raise_only_input_errors(pair):
    from robarch.pddl import ground, parse_domain, parse_problem

    domain_text, problem_text = pair
    try:
        domain = parse_domain(domain_text, "domain.pddl")
        problem = parse_problem(problem_text, "problem.pddl", domain=domain)
        ground(domain, problem)
    except _expected_errors() as exc:
        assert str(exc)


@budget(30)
@given(pair=damaged_pair())
def test_plan_on_damaged_pddl_keeps_the_invariants(tmp_path_factory, pair):
    tmp = tmp_path_factory.mktemp("pddl")
    d, p = tmp / "domain.pddl", tmp / "problem.pddl"
    d.write_text(pair[0], encoding="utf-8", errors="surrogatepass")
    p.write_text(pair[1], encoding="utf-8", errors="surrogatepass")
    out = tmp / "out.plan"
    run_cli(["plan", d, p, "--timeout", "3", "--out", out], outputs=(out,))


def _nested(op: str, depth: int, leaf: str) -> str:
    s = leaf
    for _ in range(depth):
        s = f"({op} {s})"
    return s


def _deep_pair(depth: int, where: str) -> tuple[str, str]:
    pre = _nested("and", depth, "(p)") if where == "precondition" else "(p)"
    goal = _nested("and", depth, "(q)") if where == "goal" else "(q)"
    domain = ("(define (domain d) (:requirements :strips) (:predicates (p) (q))\n"
              f"  (:action a :parameters () :precondition {pre} :effect (q)))\n")
    return domain, f"(define (problem x) (:domain d) (:init (p)) (:goal {goal}))\n"


@given(depth=st.sampled_from([500, 1000, 5000]), where=st.sampled_from(["goal", "precondition"]))
@budget(6)
def test_deep_goal_or_precondition_is_a_located_input_error(tmp_path_factory, depth, where):
    """Finding 2: a goal or precondition nested >= 500 deep was a RecursionError after the reader."""
    tmp = tmp_path_factory.mktemp("deep")
    d, p = tmp / "domain.pddl", tmp / "problem.pddl"
    d.write_text(_deep_pair(depth, where)[0])
    p.write_text(_deep_pair(depth, where)[1])
    r = run_cli(["plan", d, p])
    assert r.code == 2
    file = "domain.pddl" if where == "precondition" else "problem.pddl"
    assert f"{file}:1:" in r.output or f"{file}:2:" in r.output, r.output
    assert "expected lists nested at most 100 deep, found deeper nesting" in r.output


def test_nesting_just_under_the_limit_still_plans(tmp_path: Path):
    d, p = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    dom, prob = _deep_pair(90, "goal")
    d.write_text(dom)
    p.write_text(prob)
    assert run_cli(["plan", d, p]).code == 0
