"""Shared by the glTF, HTML and picture tests: a certified E06 plan of the mini design, exported once."""

from __future__ import annotations

import functools
import json
import shutil
import tempfile
from pathlib import Path

from click.testing import CliRunner

from robarch_cli.main import main

ROOT = Path(__file__).resolve().parents[2]
DURATIONS = ROOT / "fixtures" / "durations" / "CantiBoxLeft.json"


def run(*args):
    return CliRunner().invoke(main, [*map(str, args)], catch_exceptions=False)


@functools.lru_cache(maxsize=None)
def mini_plan() -> tuple[Path, Path]:
    """(design file, certified plan document) of the mini design (tests/export/conftest.py), E06."""
    from tests.export.conftest import mini_doc

    d = Path(tempfile.mkdtemp(prefix="robarch-viz-"))
    design = d / "Mini.json"
    design.write_text(json.dumps(mini_doc()))
    plan = d / "Mini.E06.json"
    r = run("plan", design, "-e", "E06", "--costs", DURATIONS, "--out", plan)
    assert r.exit_code == 0, r.output
    return design, plan


@functools.lru_cache(maxsize=None)
def mini_replay():
    """(replay, cell, plan input, plan document) of the mini plan, timed with the CantiBoxLeft durations."""
    from robarch.baseline import load_durations
    from robarch.design import load_design
    from robarch.export import expand
    from robarch.export.planfile import read_plan_input
    from robarch.export.timeline import build_replay
    from robarch.geometry import Workcell

    design, plan = mini_plan()
    pi, doc = read_plan_input(plan)
    cell = Workcell.from_design(load_design(design))
    prog = expand(cell, pi)
    return build_replay(prog, cell, plan=pi.plan, durations=load_durations(DURATIONS), certificate=doc["certificate"]), cell, pi, doc


def export(fmt: str, out: Path, *extra) -> Path:
    design, plan = mini_plan()
    r = run("export", plan, "--format", fmt, "--out", out, "--durations", DURATIONS, *extra)
    assert r.exit_code == 0, r.output
    return out


def cleanup() -> None:  # pragma: no cover - tmp folders are left to the OS otherwise
    if mini_plan.cache_info().currsize:
        shutil.rmtree(mini_plan()[0].parent, ignore_errors=True)
