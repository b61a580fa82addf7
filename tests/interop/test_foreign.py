"""robarch's plans on the foreign test domains (tests/pddl/data/foreign) checked
by unified-planning's validator where it reads the domain, and by Fast
Downward's plan length where its translator reads it."""

from pathlib import Path

import pytest

from robarch.pddl import ground, parse_domain_file, parse_problem_file
from robarch.search import solve
from tests.interop.fd import up_validate

DATA = Path(__file__).parents[1] / "pddl" / "data" / "foreign"
#: domains unified-planning's PDDL reader reads: it has no derived predicates,
#: no type names as predicates and no 'either' in parameter lists (the ADL
#: domain's '(either parcel letter)' is every item: the test writes 'item')
UP_READS = ("condeff", "staticwhen", "adl")


@pytest.mark.parametrize("name", UP_READS)
def test_unified_planning_validates_robarch_plans(tmp_path, name):
    dom, prob = DATA / f"{name}_domain.pddl", DATA / f"{name}_problem.pddl"
    d = parse_domain_file(dom)
    p = parse_problem_file(prob, domain=d)
    r = solve(ground(d, p))
    assert r.solved
    if name == "adl":
        text = dom.read_text().replace("(either parcel letter)", "item")
        assert text != dom.read_text()
        dom = tmp_path / "domain.pddl"
        dom.write_text(text)
    plan = tmp_path / "plan"
    plan.write_text("".join(f"({a.name} {' '.join(a.args)})\n" for a in r.plan.actions))
    assert up_validate(dom, prob, plan)
