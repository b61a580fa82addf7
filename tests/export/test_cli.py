"""``robarch export`` end to end: files, exit codes, nothing half-written."""

from __future__ import annotations

import json

from click.testing import CliRunner

from robarch_cli.main import main


def _run(*args):
    return CliRunner().invoke(main, ["export", *map(str, args)], catch_exceptions=False)


def test_export_rapid_writes_the_module(mini_files, tmp_path):
    design, plan = mini_files
    out = tmp_path / "out"
    r = _run(plan, "--design", design, "--format", "rapid", "--out", out)
    assert r.exit_code == 0, r.output
    assert "Mini: 3 beams, 23 robot actions, 101 movements; rapid written to" in r.output
    assert (out / "Mini_main.mod").read_text().startswith("MODULE Mini_main")


def test_export_json_finds_the_design_named_by_the_plan(mini_files, tmp_path):
    design, plan = mini_files
    doc = {"format": "robarch.plan/1", "design": "Mini", "design_file": design.name, "experiment": "E05",
           "actions": [{"name": ln.strip("()").split()[0], "args": ln.strip("()").split()[1:], "trajectory": None}
                       for ln in plan.read_text().splitlines() if ln.startswith("(")]}
    pj = tmp_path / "mini.plan.json"
    pj.write_text(json.dumps(doc))
    r = _run(pj, "--format", "json", "--out", tmp_path / "j", "--json")
    assert r.exit_code == 0, r.output
    assert json.loads(r.output)["movements"] == 101
    prog = json.loads((tmp_path / "j" / "Mini.program.json").read_text())
    assert prog["plan"]["experiment"] == "E05"


def test_urscript_on_a_gantry_robot_exits_2_and_writes_nothing(mini_files, tmp_path):
    design, plan = mini_files
    r = _run(plan, "--design", design, "--format", "urscript", "--out", tmp_path / "u")
    assert r.exit_code == 2
    assert "URScript drives a six-axis arm only" in r.output
    assert not (tmp_path / "u").exists()


def test_plan_without_design_exits_2(mini_files, tmp_path):
    _, plan = mini_files
    r = _run(plan, "--format", "json", "--out", tmp_path / "x")
    assert r.exit_code == 2 and "expected --design DESIGN.json" in r.output


def test_plan_that_does_not_fit_exits_12(mini_files, tmp_path):
    design, _ = mini_files
    bad = tmp_path / "bad.plan"
    bad.write_text("(place_gripper_to_storage g3)\n")
    r = _run(bad, "--design", design, "--format", "rapid", "--out", tmp_path / "r")
    assert r.exit_code == 12
    # replayed on the design's problem before anything is expanded (issue 14)
    assert ("step 1 (place_gripper_to_storage g3): the plan does not replay on the design's E05 problem: "
            "precondition (gripper_at_robot g3) does not hold") in r.output
    assert not (tmp_path / "r").exists()
