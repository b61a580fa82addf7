"""How cli/tamp.py turns the TAMP loop's outcomes into files and exit codes
(the loop replaced by a stand-in: these are the CLI's rules, not the planner's)."""

import json
import signal
from pathlib import Path


import robarch.tamp as tamp
from robarch_cli.interrupt import STOP
from robarch_cli.main import main
from robarch.plans import Action, Plan
from robarch.tamp import TampStatistics, TampStatus
from robarch.tamp.loop import TampResult

DESIGN = str(Path(__file__).parents[2] / "fixtures" / "designs" / "CantiBoxLeft.json")
PLAN = Plan((Action("pick_gripper_from_storage", ("g1",)), Action("assemble_beam", ("b0", "g1"))))
BETTER = Plan((Action("assemble_beam", ("b0", "g1")),))


def _result(status, plan=PLAN):
    return TampResult(status, plan, {}, None, None, TampStatistics(), "CantiBoxLeft", "E06", False)


def _fake(monkeypatch, behaviour):
    def plan_tamp(design, experiment, *, on_plan=None, **kw):
        return behaviour(on_plan)
    monkeypatch.setattr(tamp, "plan_tamp", plan_tamp)


def test_each_better_plan_is_on_disk_while_the_loop_runs(runner, monkeypatch, tmp_path, stop_reset):
    out = tmp_path / "e06.json"
    seen = []

    def behaviour(on_plan):
        on_plan(_result(TampStatus.SOLVED, PLAN))
        seen.append(json.loads(out.read_text()))
        on_plan(_result(TampStatus.SOLVED, BETTER))
        seen.append(json.loads(out.read_text()))
        return _result(TampStatus.SOLVED, BETTER)

    _fake(monkeypatch, behaviour)
    r = runner.invoke(main, ["plan", DESIGN, "-e", "E06", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert [d["length"] for d in seen] == [2, 1] and all(d["status"] == "stopped_early" for d in seen)
    assert all(d["stopped"] is None for d in seen)
    final = json.loads(out.read_text())
    assert final["status"] == "solved" and final["length"] == 1


def test_a_timeout_with_a_plan_is_stopped_early_exit_3(runner, monkeypatch, tmp_path, stop_reset):
    out = tmp_path / "e06.json"
    _fake(monkeypatch, lambda on_plan: (on_plan(_result(TampStatus.SOLVED)), _result(TampStatus.TIME_LIMIT))[1])
    r = runner.invoke(main, ["plan", DESIGN, "-e", "E06", "--out", str(out), "--timeout", "5"])
    assert r.exit_code == 3, r.output
    doc = json.loads(out.read_text())
    assert doc["status"] == "stopped_early" and doc["stopped"] == "timeout"


def test_an_interrupt_after_a_plan_keeps_it(runner, monkeypatch, tmp_path, stop_reset):
    out = tmp_path / "e06.json"

    def behaviour(on_plan):
        on_plan(_result(TampStatus.SOLVED))
        STOP.signum = signal.SIGTERM
        raise KeyboardInterrupt

    _fake(monkeypatch, behaviour)
    r = runner.invoke(main, ["plan", DESIGN, "-e", "E06", "--out", str(out)])
    assert r.exit_code == 3, r.output
    doc = json.loads(out.read_text())
    assert doc["status"] == "stopped_early" and doc["stopped"] == "SIGTERM" and doc["length"] == 2


def test_the_loop_returning_interrupted_with_its_best(runner, monkeypatch, tmp_path, stop_reset):
    out = tmp_path / "e06.plan"

    def behaviour(on_plan):
        on_plan(_result(TampStatus.SOLVED))
        STOP.signum = signal.SIGINT
        return _result(TampStatus.INTERRUPTED)

    _fake(monkeypatch, behaviour)
    r = runner.invoke(main, ["plan", DESIGN, "-e", "E06", "--out", str(out)])
    assert r.exit_code == 3 and "stopped early (SIGINT)" in r.output
    assert out.read_text().splitlines()[0] == "(pick_gripper_from_storage g1)"


def test_an_interrupt_before_any_plan_writes_nothing(runner, monkeypatch, tmp_path, stop_reset):
    out = tmp_path / "e06.json"

    def behaviour(on_plan):
        STOP.signum = signal.SIGINT
        return _result(TampStatus.INTERRUPTED, None)

    _fake(monkeypatch, behaviour)
    r = runner.invoke(main, ["plan", DESIGN, "-e", "E06", "--out", str(out)])
    assert r.exit_code == 130 and "nothing written" in r.stderr and not out.exists()


def test_a_run_that_ends_without_a_plan_removes_the_one_it_wrote(runner, monkeypatch, tmp_path, stop_reset):
    out = tmp_path / "e06.json"
    _fake(monkeypatch, lambda on_plan: (on_plan(_result(TampStatus.SOLVED)),
                                        _result(TampStatus.UNSOLVABLE_INCOMPLETE, None))[1])
    r = runner.invoke(main, ["plan", DESIGN, "-e", "E06", "--out", str(out)])
    assert r.exit_code == 11 and not out.exists()
