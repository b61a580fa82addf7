"""``plan --keep-plans``: each better plan also goes to a numbered copy OUT.1, OUT.2, …
(Fast Downward's ``sas_plan.N``): every copy replays on its design, costs never
increase along the numbers, the last copy is the plan ``--out`` holds; no --out: exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import robarch.tamp as tamp
from robarch.baseline.validation import replay_on_design
from robarch.design import load_design
from robarch.plans import read_plan
from robarch_cli.main import main

ROOT = Path(__file__).parents[2]
LEFT = str(ROOT / "fixtures" / "designs" / "CantiBoxLeft.json")


def copies(out: Path) -> list[Path]:
    found, n = [], 1
    while Path(f"{out}.{n}").exists():
        found.append(Path(f"{out}.{n}"))
        n += 1
    assert not list(out.parent.glob(f"{out.name}.{n + 1}*")), "numbered copies with a gap"
    return found


def check_copies(out: Path, experiment: str, *, free_order: bool = False) -> list[float]:
    """Every copy replays by the validator, costs never increase, the last is --out's plan."""
    design = load_design(LEFT)
    docs = [read_plan(p) for p in copies(out)]
    assert docs, "no numbered copy written"
    for path, doc in zip(copies(out), docs):
        replay_on_design(doc.plan, design, experiment, plan_source=str(path), free_order=free_order)
    costs = [d.cost for d in docs]
    assert costs == sorted(costs, reverse=True) and len(set(costs)) == len(costs), costs
    final = read_plan(out)
    assert docs[-1].plan.actions == final.plan.actions and docs[-1].cost == final.cost
    return costs


def test_keep_plans_needs_out(runner):
    r = runner.invoke(main, ["plan", LEFT, "-e", "E05", "--keep-plans"])
    assert r.exit_code == 2, r.output
    assert "--keep-plans: expected --out FILE with --keep-plans" in r.stderr


def test_keep_plans_refused_for_a_batch(runner, tmp_path):
    r = runner.invoke(main, ["plan", LEFT, "-e", "E05", "--seeds", "0-1", "--keep-plans", "--out", str(tmp_path / "b")])
    assert r.exit_code == 2, r.output
    assert "expected a single run with --keep-plans, found a batch" in r.stderr
    assert not (tmp_path / "b").exists()


@pytest.mark.parametrize("name", ["any.json", "any.plan"])
def test_anytime_writes_a_numbered_copy_per_better_plan(runner, tmp_path, name):
    out = tmp_path / name
    for n in range(1, 10):  # an earlier run's copies: gone, the numbers never mix two runs
        Path(f"{out}.{n}").write_text("(stale)\n")
    r = runner.invoke(main, ["plan", LEFT, "-e", "E05", "--anytime", "--timeout", "4", "--keep-plans", "--out", str(out)])
    assert r.exit_code in (0, 3), r.output
    check_copies(out, "E05")
    for p in copies(out):
        assert "(stale)" not in p.read_text()
    if name.endswith(".json"):
        first = json.loads(copies(out)[0].read_text())
        assert first["status"] == "stopped_early" and first["stopped"] is None  # as --out was when it was found


def test_stale_copies_with_a_gap_are_removed_too(runner, tmp_path):
    """An earlier run's OUT.2 and OUT.7 without an OUT.1: none survives beside this run's copies."""
    out = tmp_path / "p.plan"
    for n in (2, 7):
        Path(f"{out}.{n}").write_text("(stale)\n")
    Path(f"{out}.notes").write_text("kept\n")  # not a numbered copy
    r = runner.invoke(main, ["plan", LEFT, "-e", "E05", "--keep-plans", "--out", str(out)])
    assert r.exit_code == 0, r.output
    found = sorted(p.name for p in tmp_path.glob("p.plan.*"))
    assert all("(stale)" not in (tmp_path / f).read_text() for f in found), found
    assert "p.plan.notes" in found and "p.plan.7" not in found
    check_copies(out, "E05")


def test_an_unwritable_copy_path_is_refused_before_planning(runner, tmp_path):
    out = tmp_path / "p.json"
    Path(f"{out}.1").mkdir()  # the first copy's path is a folder
    r = runner.invoke(main, ["plan", LEFT, "-e", "E05", "--keep-plans", "--out", str(out)])
    assert r.exit_code == 2, r.output
    assert "cannot write --keep-plans" in r.stderr and "it is a folder" in r.stderr
    assert not out.exists()


def test_without_keep_plans_no_copies(runner, tmp_path):
    out = tmp_path / "e05.json"
    r = runner.invoke(main, ["plan", LEFT, "-e", "E05", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert copies(out) == []


# -- TAMP: the CLI's rules with the loop replaced by a stand-in (tests/cli/test_tamp_outcomes.py)

def _tamp_stand_in(monkeypatch, plans, final_status, *, final_plan="last"):
    from robarch.plans import Action, Plan
    from robarch.tamp import TampStatistics, TampStatus
    from robarch.tamp.loop import TampResult

    def result(status, plan):
        return TampResult(status, plan, {}, None, None, TampStatistics(), "CantiBoxLeft", "E06", False)

    made = [Plan(tuple(Action(a[0], tuple(a[1:])) for a in p)) for p in plans]

    def plan_tamp(design, experiment, *, on_plan=None, **kw):
        for p in made:
            on_plan(result(TampStatus.SOLVED, p))
        last = made[-1] if final_plan == "last" else final_plan
        return result(getattr(TampStatus, final_status), last)

    monkeypatch.setattr(tamp, "plan_tamp", plan_tamp)


LONG = [("pick_gripper_from_storage", "g1"), ("place_gripper_to_storage", "g1"), ("assemble_beam", "b0", "g1")]
SHORT = [("assemble_beam", "b0", "g1")]


def test_tamp_improvements_each_get_a_copy(runner, monkeypatch, tmp_path, stop_reset):
    out = tmp_path / "e06.json"
    _tamp_stand_in(monkeypatch, [LONG, SHORT], "SOLVED")
    r = runner.invoke(main, ["plan", LEFT, "-e", "E06", "--keep-plans", "--out", str(out)])
    assert r.exit_code == 0, r.output
    got = [read_plan(p) for p in copies(out)]
    assert [d.cost for d in got] == [3.0, 1.0]
    assert read_plan(out).status == "solved" and got[-1].plan.actions == read_plan(out).plan.actions


def test_tamp_final_rejection_removes_the_copies(runner, monkeypatch, tmp_path, stop_reset):
    """A run that ends without a plan (its final certification rejected the one it wrote) leaves no file saying otherwise."""
    out = tmp_path / "e06.json"
    _tamp_stand_in(monkeypatch, [LONG], "UNSOLVABLE_INCOMPLETE", final_plan=None)
    r = runner.invoke(main, ["plan", LEFT, "-e", "E06", "--keep-plans", "--out", str(out)])
    assert r.exit_code == 11, r.output
    assert not out.exists() and copies(out) == []


@pytest.mark.slow
def test_tamp_e06_copies_replay(runner, tmp_path):
    """The real loop: each certified plan of the improvement is a copy that replays on E06."""
    out = tmp_path / "e06.json"
    r = runner.invoke(main, ["plan", LEFT, "-e", "E06", "--keep-plans", "--out", str(out)])
    assert r.exit_code == 0, r.output
    check_copies(out, "E06")
