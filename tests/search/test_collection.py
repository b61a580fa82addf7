"""The classic-domain collection of bench/domains (our own encodings of the
usual benchmark families): the smallest generated task of every family is
read, grounded, solved, and the plan replayed by the lifted validator; the
generator is deterministic."""

import random
import sys
from pathlib import Path

import pytest

from robarch.pddl import ground, parse_domain_file, parse_problem
from robarch.search import solve, validate_plan

BENCH = Path(__file__).parents[2] / "bench" / "domains"
sys.path.insert(0, str(BENCH))
from generate import FAMILIES  # noqa: E402


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_smallest_task_of_each_family_solves_and_validates(family):
    d = parse_domain_file(BENCH / family / "domain.pddl")
    text = FAMILIES[family](1, random.Random(f"{family}/1/0"))
    p = parse_problem(text, f"{family}-p01.pddl", domain=d)
    assert not d.warnings and not p.warnings
    r = solve(ground(d, p), timeout=60)
    assert r.solved, r.status
    check = validate_plan((d, p), r.plan)
    assert check.valid, check
    if p.metric is not None:
        assert check.cost == pytest.approx(r.plan.cost)


def test_generator_is_deterministic(tmp_path):
    from generate import instances

    a = instances(tmp_path / "a", sizes=(2,))
    b = instances(tmp_path / "b", sizes=(2,))
    assert [p.read_bytes() for *_, p in a] == [p.read_bytes() for *_, p in b]
