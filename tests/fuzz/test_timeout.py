"""Finding 5: ``--timeout`` ignored on large designs (a valid 2,000-beam design, ``plan -e E05
--timeout 10`` took 49.7 s, exit 0). Every phase that grows with the design takes the deadline:
reading, schema, validation, contacts (tests/design), grounding; here the command line as a
whole. Tests never assert wall-clock times: they assert where the deadline was noticed and the
exit code, with a limit far below what the phases need."""

from __future__ import annotations

import json

import pytest

from robarch.deadline import Deadline, TimeLimitReached
from tests.fuzz.designs import big_design
from tests.fuzz.harness import run_cli, run_subprocess


@pytest.fixture(scope="module")
def big(tmp_path_factory):
    f = tmp_path_factory.mktemp("big") / "grid2000.json"
    f.write_text(json.dumps(big_design(1000)))
    return f


@pytest.mark.slow
def test_a_2000_beam_design_is_valid(big):
    from robarch.design import load_design

    d = load_design(big)
    assert len(d.beams) == 2000 and len(d.joints) == 1000


@pytest.mark.slow
def test_plan_on_a_2000_beam_design_honours_the_timeout(big, tmp_path):
    out = tmp_path / "out.plan"
    r = run_subprocess(["plan", big, "-e", "E05", "--timeout", "0.5", "--out", out])
    assert r.returncode == 11, r.stderr
    assert "time limit of 0.5 s reached while" in r.stderr
    assert not out.exists()


@pytest.mark.slow
@pytest.mark.parametrize("phase", ["reading the design", "validating the design", "measuring beam contacts"])
def test_loading_stops_in_every_phase(big, monkeypatch, phase):
    """A deadline that expires at the n-th look stops loading in the phase that looks then."""
    from robarch.design import load_design

    class Countdown(Deadline):
        __slots__ = ()

        def check(self, where: str) -> None:
            if where.startswith(phase):
                raise TimeLimitReached(where, 1.0)

    with pytest.raises(TimeLimitReached) as info:
        load_design(big, deadline=Countdown())
    assert info.value.phase.startswith(phase)


@pytest.mark.slow
def test_grounding_stops_at_the_deadline(big):
    from robarch.design import load_design
    from robarch.generate import generate
    from robarch.pddl import ground, parse_domain, parse_problem

    g = generate(load_design(big), "E05")
    domain = parse_domain(g.domain, "d.pddl")
    problem = parse_problem(g.problem, "p.pddl", domain=domain)
    with pytest.raises(TimeLimitReached, match="while grounding"):
        ground(domain, problem, deadline=Deadline.after(0.05))


def test_an_expired_deadline_stops_a_small_design_at_once(tmp_path):
    """The same check on a small design, in make test's fast set."""
    f = tmp_path / "grid20.json"
    f.write_text(json.dumps(big_design(10)))
    from robarch.design import load_design

    with pytest.raises(TimeLimitReached, match="reading the design"):
        load_design(f, deadline=Deadline.after(0.0))
    r = run_cli(["plan", f, "-e", "E05", "--timeout", "30"])
    assert r.code == 0


def test_a_command_deadline_counts_from_a_young_process_start_only():
    """In a long-lived process (this test run) --timeout counts from now; the console script's own
    process counts its start-up too (tested through the subprocess above)."""
    d = Deadline.for_command(10.0)
    assert d.seconds == 10.0 and 9.0 < d.remaining() <= 10.0
    assert Deadline.for_command(None).remaining() is None and not Deadline.for_command(None).expired()
