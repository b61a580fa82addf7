"""What every fuzz test asserts about one run of the command line.

Invariants (issue 14): the exit code is one of the documented outcomes, never 1 (an internal
error), never a signal; no traceback; nothing written when the exit code is not 0.
Runs are in-process through click's CliRunner (fast); :func:`run_subprocess` runs the real
console script for the few checks that need a process of their own (signals, segfaults).

Budgets: ``ROBARCH_FUZZ=1`` (``make fuzz``) multiplies the examples of every fuzz test by
``ROBARCH_FUZZ_SCALE`` (default 40); ``make test`` runs the small default.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from click.testing import CliRunner
from hypothesis import HealthCheck, settings

ROOT = Path(__file__).resolve().parents[2]
#: 0 solved/written · 2 bad input · 3 stopped early with a plan · 10 proven unsolvable · 11 limit · 12 plan does not replay
ALLOWED = {0, 2, 3, 10, 11, 12}
FUZZING = os.environ.get("ROBARCH_FUZZ") == "1"
SCALE = int(os.environ.get("ROBARCH_FUZZ_SCALE", "40")) if FUZZING else 1


def budget(examples: int) -> settings:
    """Hypothesis settings for a fuzz test with ``examples`` cases in ``make test``."""
    return settings(max_examples=examples * SCALE, deadline=None, derandomize=not FUZZING, database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.filter_too_much, HealthCheck.function_scoped_fixture])


class Outcome:
    def __init__(self, code: int, output: str, exception: BaseException | None):
        self.code, self.output, self.exception = code, output, exception

    def __repr__(self) -> str:
        return f"exit {self.code}: {self.output[-1500:]}"


def run_cli(args: list[str], *, outputs: tuple[Path, ...] = ()) -> Outcome:
    """Run ``robarch ARGS`` in-process and assert the invariants; ``outputs`` must not exist
    after a non-zero exit (pass paths that did not exist before)."""
    from robarch_cli.main import main

    env = {"NO_COLOR": "1", "COLUMNS": "120", "ROBARCH_DEBUG": ""}
    r = CliRunner().invoke(main, [str(a) for a in args], env=env, catch_exceptions=True)
    out = Outcome(r.exit_code, r.output, r.exception)
    check(out, outputs=outputs)
    return out


def check(out: Outcome, *, outputs: tuple[Path, ...] = ()) -> None:
    assert out.code in ALLOWED, f"exit code not documented for bad input: {out!r}"
    if out.exception is not None and not isinstance(out.exception, SystemExit):
        raise AssertionError(f"uncaught {type(out.exception).__name__}: {out.exception}") from out.exception
    assert "Traceback (most recent call last)" not in out.output, out
    assert "internal error" not in out.output, out
    if out.code != 0:
        left = [str(p) for p in outputs if Path(p).exists()]
        assert not left, f"exit {out.code} but wrote {left}: {out!r}"


def run_subprocess(args: list[str], *, timeout: float = 120, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """The console script as users run it; asserts no signal, a documented code, no traceback."""
    code = "import sys; from robarch_cli.entry import run; run(sys.argv[1:])"
    env = {**os.environ, "NO_COLOR": "1", "COLUMNS": "120"}
    env.pop("ROBARCH_DEBUG", None)
    r = subprocess.run([sys.executable, "-c", code, *map(str, args)], capture_output=True, text=True,
                       timeout=timeout, cwd=cwd or ROOT, env=env)
    assert r.returncode >= 0, f"killed by signal {-r.returncode}: {r.stderr[-2000:]}"
    assert r.returncode in ALLOWED, f"exit {r.returncode}: {r.stderr[-2000:]}"
    assert "Traceback" not in r.stderr, r.stderr[-2000:]
    return r
