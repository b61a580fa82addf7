"""``--timeout`` inside the TAMP loop (issue 14, finding 5): the loop's own phases that grow with the design —
listing the sampler instances, the static reach and clamp-placement proofs, grounding — look at the deadline
(robarch/deadline.py) and the run ends with TIME_LIMIT (exit 11), not after the phase is through.
No wall-clock asserts beyond a generous bound: the tests stop the loop in a named phase."""

from __future__ import annotations

import json

import numpy as np
import pytest

from robarch.deadline import Deadline, TimeLimitReached
from robarch.design import build_design
from robarch.tamp.loop import TampLoop, TampOptions, TampStatus
from tests.fuzz.designs import big_design
from tests.fuzz.harness import run_subprocess


@pytest.fixture(scope="module")
def grid():
    return build_design(big_design(4))  # 8 beams, 4 clamped joints


class _Stop(Deadline):
    """A deadline that passes the first time ``phase`` looks at it (and records every phase that looked)."""

    __slots__ = ()
    seen: list = []
    phase = ""

    def check(self, where: str) -> None:
        type(self).seen.append(where)
        if where.startswith(type(self).phase):
            raise TimeLimitReached(where, 1.0)


@pytest.mark.parametrize("phase", ["generating the PDDL", "listing the sampler instances", "proving reach",
                                   "proving the stations' reach", "proving clamp placements"])
def test_the_loop_stops_in_each_phase_that_grows_with_the_design(grid, monkeypatch, phase):
    _Stop.seen, _Stop.phase = [], phase
    monkeypatch.setattr(TampLoop, "time_limit", lambda self: _Stop(1.0, 1.0))
    r = TampLoop(grid, "E06", rng=np.random.default_rng(0), options=TampOptions(timeout=600.0)).run()
    assert any(w.startswith(phase) for w in _Stop.seen), sorted(set(_Stop.seen))
    assert r.status is TampStatus.TIME_LIMIT and r.plan is None
    assert r.statistics.searches == 0


def test_grounding_in_the_loop_stops_at_the_deadline(grid, monkeypatch):
    loop = TampLoop(grid, "E06", rng=np.random.default_rng(0), options=TampOptions(timeout=600.0))
    loop.setup()
    _Stop.seen, _Stop.phase = [], "grounding"
    monkeypatch.setattr(TampLoop, "time_limit", lambda self: _Stop(1.0, 1.0))
    with pytest.raises(TimeLimitReached, match="while grounding"):
        loop.ground()


def test_a_tiny_timeout_ends_the_loop_with_time_limit(grid):
    r = TampLoop(grid, "E06", rng=np.random.default_rng(0), options=TampOptions(timeout=1e-3)).run()
    assert r.status is TampStatus.TIME_LIMIT and r.plan is None and r.statistics.searches == 0


@pytest.mark.slow
def test_plan_e06_on_a_large_design_honours_a_tiny_timeout(tmp_path):
    """The command as users run it: exit 11 and nothing written; the bound is generous (a loaded machine)."""
    import time

    f = tmp_path / "grid400.json"
    f.write_text(json.dumps(big_design(200)))
    out = tmp_path / "out.json"
    t = time.monotonic()
    r = run_subprocess(["plan", f, "-e", "E06", "--timeout", "1", "--out", out])
    assert r.returncode == 11, r.stderr
    assert not out.exists()
    assert time.monotonic() - t < 60.0
