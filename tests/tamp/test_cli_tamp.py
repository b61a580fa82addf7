import json

from robarch_cli.terminal import Terminal
from robarch_cli.tamp import run_tamp
from robarch.plans import read_sas_plan
from tests.tamp.conftest import blocked_approach_dict, unreachable_dict


def _write(tmp_path, d):
    p = tmp_path / f"{d['name']}.json"
    p.write_text(json.dumps(d))
    return str(p)


def test_run_tamp_writes_the_plan_document(tmp_path, capsys):
    design = _write(tmp_path, blocked_approach_dict())
    out = tmp_path / "plan.json"
    code = run_tamp(Terminal(), design, experiment="E04", seed=0, out=str(out))
    assert code == 0
    doc = json.loads(out.read_text())
    assert doc["design"] == "BlockedApproach" and doc["experiment"] == "E04" and doc["free_order"] is False
    assert doc["counts"] == {"assemble": 4, "gripper": 2, "clamp": 0}
    assert "level" in capsys.readouterr().err


def test_run_tamp_plan_suffix_writes_sas_plan(tmp_path):
    design = _write(tmp_path, blocked_approach_dict())
    out = tmp_path / "plan.plan"
    assert run_tamp(Terminal(), design, experiment="E04", out=str(out)) == 0
    plan = read_sas_plan(out.read_text())
    assert [a.name for a in plan.actions].count("assemble_beam") == 4


def test_run_tamp_unsolvable_exits_10_with_the_diagnosis(tmp_path, capsys):
    design = _write(tmp_path, unreachable_dict())
    code = run_tamp(Terminal(), design, experiment="E04", as_json=True)
    assert code == 10
    doc = json.loads(capsys.readouterr().out)
    assert doc["status"] == "unsolvable_proven"  # an analytic proof (robarch.tamp.proofs)
    assert doc["diagnosis"]["missing_motions"][0]["element"] == "far"
