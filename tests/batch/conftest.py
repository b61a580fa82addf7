"""Helpers shared by the batch tests: the robarch command as users start it, and
plan documents compared apart from times (and the ``out`` path a run wrote to)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DESIGNS = ROOT / "fixtures" / "designs"
#: keys whose values are wall-clock times or where a file was written, not plan content
VOLATILE = {"times_s", "time_s", "elapsed_s", "out"}


def without_times(value):
    if isinstance(value, dict):
        return {k: without_times(v) for k, v in value.items() if k not in VOLATILE}
    if isinstance(value, list):
        return [without_times(v) for v in value]
    return value


def load_doc(path) -> dict:
    return without_times(json.loads(Path(path).read_text(encoding="utf-8")))


def robarch(*args, check: bool = False, **kw) -> subprocess.CompletedProcess:
    """``robarch ARGS`` in a fresh process, started the way the batch runner starts it."""
    from robarch_cli.batch import _robarch_argv

    env = {**os.environ, "NO_COLOR": "1", "COLUMNS": "160"}
    proc = subprocess.run([*_robarch_argv(), *map(str, args)], cwd=ROOT, capture_output=True, text=True, env=env,
                          timeout=kw.pop("timeout", 300), **kw)
    if check and proc.returncode != 0:
        raise AssertionError(f"robarch {' '.join(map(str, args))}: exit {proc.returncode}\n{proc.stderr[-3000:]}")
    return proc


@pytest.fixture(scope="session")
def python() -> str:
    return sys.executable
