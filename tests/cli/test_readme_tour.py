"""The README's tour, run as a user runs it (the console script, fresh processes),
and every plan it writes accepted by compare and export without --no-validate
(symbolic E05 plans have no geometry: export may find one of their steps
impossible and say which, exit 12).

Two budgets are cut so the test stays short: the anytime run gets --timeout 8
instead of 30, and the free-order run --timeout 60 instead of 120 (with a plan in hand it then
ends 'stopped early', exit 3, which is still a plan document the tour must accept).
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
from pathlib import Path

import pytest

from tests.cli.console import console_script

from robarch.plans import read_plan

ROOT = Path(__file__).parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")
DESIGN = "fixtures/designs/CantiBoxLeft.json"

pytestmark = pytest.mark.slow


def readme_commands() -> list[list[str]]:
    """Every ``$ robarch …`` line of the README's tour section, continuation lines joined."""
    tour = README[README.index("## A two-minute tour"):README.index("* `generate` writes")]
    text = re.sub(r"\\\n\s*", " ", tour)
    return [shlex.split(line[2:]) for line in text.splitlines() if line.startswith("$ robarch ")]


def _run(args: list[str], out: Path) -> subprocess.CompletedProcess:
    args = [a.replace("out/left", str(out)) for a in args]
    if "--anytime" in args:
        args[args.index("--timeout") + 1] = "8"
    elif "--free-order" in args and "plan" == args[1]:
        args[args.index("--timeout") + 1] = "60"
    return subprocess.run([*console_script(), *args[1:]], capture_output=True, text=True, cwd=ROOT, timeout=600,
                          env={**os.environ, "NO_COLOR": "1"})


@pytest.fixture(scope="module")
def tour(tmp_path_factory):
    out = tmp_path_factory.mktemp("tour") / "left"
    results = [(cmd, _run(cmd, out)) for cmd in readme_commands()]
    return out, results


def test_the_tour_has_the_runs_the_issue_names():
    cmds = [" ".join(c) for c in readme_commands()]
    assert any("--experiment E05 --out" in c for c in cmds)
    assert any("--experiment E06 --costs" in c for c in cmds)
    assert any("--anytime" in c for c in cmds) and any("--free-order" in c for c in cmds)


def test_every_tour_command_succeeds(tour):
    _, results = tour
    for cmd, r in results:
        ok = (0, 3) if cmd[1] == "plan" else (0,)
        assert r.returncode in ok, (cmd, r.returncode, r.stderr[-2000:])
        assert "Traceback" not in r.stderr


PLANS = ["E05.plan", "E06.json", "E05-anytime.json", "E06-free.json"]


@pytest.mark.parametrize("name", PLANS)
def test_compare_and_export_accept_every_plan_the_tour_writes(tour, name):
    out, _ = tour
    plan = out / name
    assert plan.is_file(), name
    doc = read_plan(plan)
    assert doc.plan is not None
    if name.endswith(".json"):
        assert doc.experiment == name[:3] and doc.free_order == ("free" in name)
    r = _run(["robarch", "compare", DESIGN, "--plan", str(plan)], out)
    assert r.returncode == 0, r.stderr
    assert "replayed on" in r.stdout
    args = ["robarch", "export", str(plan), "--format", "json", "--out", str(out / f"export-{name}")]
    if name.endswith(".plan"):
        args += ["--design", DESIGN]
    r = _run(args, out)
    if doc.experiment in (None, "E05"):
        # a symbolic plan carries no geometry: export plans its motions and may find one
        # impossible (a clamp that cannot be attached next to a placed beam) — then exit 12
        # naming the plan step, never a crash or a refusal of the document itself
        assert r.returncode in (0, 12), r.stderr
        if r.returncode == 12:
            assert re.search(r"error: plan step \d+ \(", r.stderr), r.stderr
            return
    assert r.returncode == 0, r.stderr
    assert "written to" in r.stdout
