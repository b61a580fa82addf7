"""Assembly domains written elsewhere: nothing in the search depends on
robarch's own action, predicate or object names.

* The E05 test task with every name replaced (order kept, so the grounder
  sorts operators the same way) gives the same plans, first and improved.
* A composite-clamp domain in the style of hand-written assembly domains
  (bench/domains/assembly-composite: a clamp moves from one joint straight to
  the next in one action) has the robot's hold as its black variable, and the
  red-black search, block relocation and period moves work on it."""

import random
import re
import sys
from pathlib import Path

import pytest

from robarch.pddl import ground, parse_domain, parse_domain_file, parse_problem
from robarch.search import SearchOptions, solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.search.engine import Budget, Counters
from robarch.search.invariants import black_variable
from robarch.search.periods import improve_periods

ROOT = Path(__file__).parents[2]
DATA = ROOT / "tests" / "pddl" / "data"
sys.path.insert(0, str(ROOT / "bench" / "domains"))
from generate import FAMILIES  # noqa: E402

KEYWORDS = {"define", "domain", "problem", "and", "or", "not", "imply", "forall", "exists", "when", "either", "object",
            "increase", "minimize", "total-cost", "number"}


def _renamed(domain_text: str, problem_text: str):
    """Both texts with every user name replaced by ``n0000``... in sorted order."""
    words = set()
    for text in (domain_text, problem_text):
        body = re.sub(r";[^\n]*", "", text)
        words |= {w for w in re.findall(r"(?<![?:\w-])[a-z][\w-]*", body) if w not in KEYWORDS}
    mapping = {w: f"n{i:04d}" for i, w in enumerate(sorted(words))}
    variables = sorted({v for text in (domain_text, problem_text) for v in re.findall(r"\?[\w-]+", text)})
    var_names = {v: f"?v{i}" for i, v in enumerate(variables)}

    def sub(text):
        text = re.sub(r";[^\n]*", "", text)
        text = re.sub(r"(?<![?:\w-])[a-z][\w-]*", lambda m: mapping.get(m.group(0), m.group(0)), text)
        return re.sub(r"\?[\w-]+", lambda m: var_names[m.group(0)], text)

    return sub(domain_text), sub(problem_text), mapping


def test_renamed_e05_task_gives_the_same_plans():
    dt = (DATA / "clamps_domain.pddl").read_text()
    pt = (DATA / "cantibox_left_e05.pddl").read_text()
    d2t, p2t, mapping = _renamed(dt, pt)
    assert "clamp" not in d2t and "gripper" not in d2t and "robot" not in d2t
    d1 = parse_domain(dt)
    t1 = ground(d1, parse_problem(pt, domain=d1))
    d2 = parse_domain(d2t)
    t2 = ground(d2, parse_problem(p2t, domain=d2))
    for kw in ({}, {"search": "lama"}, {"optimal": False, "lookahead": False}):
        r1, r2 = solve(t1, **kw), solve(t2, **kw)
        plan1 = [(mapping[a.name], tuple(mapping[x] for x in a.args)) for a in r1.plan.actions]
        plan2 = [(a.name, a.args) for a in r2.plan.actions]
        assert plan1 == plan2
    c1, c2 = Compiled(t1), Compiled(t2)
    v1, v2 = black_variable(c1), black_variable(c2)
    assert v1.facts == v2.facts and v1.transitions == v2.transitions and v1.prevails == v2.prevails


def _composite(n: int):
    d = parse_domain_file(ROOT / "bench" / "domains" / "assembly-composite" / "domain.pddl")
    p = parse_problem(FAMILIES["assembly-composite"](n, random.Random(0)), domain=d)
    return d, p, ground(d, p)


def test_composite_domain_black_variable_is_what_the_arm_holds():
    _, _, t = _composite(3)
    var = black_variable(Compiled(t))
    assert sorted(t.facts[f] for f in var.facts) == ["(arm-free)", "(hand-held g1)", "(hand-held g2)", "(hand-held g3)"]


@pytest.mark.parametrize("n", [1, 2, 3])
def test_composite_domain_default_run_gathers_work_into_few_hand_periods(n):
    """The default run's short period walk (gaps planned on the goal count):
    at most 22 hand actions on each box (FD lama-first: 22 / 26 / 22, bench/symbolic.py
    --foreign); without it the default plans had 28 / 30 / 26."""
    d, p, t = _composite(n)
    r = solve(t)
    assert r.solved and "periods(" in r.configuration
    assert validate_plan((d, p), r.plan).valid
    hands = [a for a in r.plan.actions if a.name in ("take_hand", "return_hand")]
    assert len(hands) % 2 == 0 and len(hands) <= 22
    off = solve(t, options=SearchOptions(period_moves=0))
    assert "periods(" not in off.configuration
    assert len(r.plan) < len(off.plan)
    assert solve(t).plan == r.plan  # deterministic


@pytest.mark.slow
def test_composite_domain_solved_improved_and_validated():
    d, p, t = _composite(3)
    r = solve(t, options=SearchOptions(period_moves=0))
    assert r.solved and "rb" in r.configuration
    assert validate_plan((d, p), r.plan).valid
    hands = [a for a in r.plan.actions if a.name in ("take_hand", "return_hand")]
    assert len(hands) % 2 == 0 and len(hands) <= 26
    # period moves (moving members between the periods of one hand) shorten it, deterministically
    c = Compiled(t)
    ops = {(o.name, o.args): i for i, o in enumerate(t.operators)}
    first = [ops[(a.name, tuple(a.args))] for a in r.plan.actions]
    var = black_variable(c)
    found = []
    for _ in range(2):
        got = []
        improve_periods(c, first, var, budget=Budget(None, None), rng=random.Random(0), moves=60, gap_states=300,
                        counters=Counters(), record=got.append)
        found.append(got)
    assert found[0] == found[1]
    assert found[0] and len(found[0][-1]) < len(first)
