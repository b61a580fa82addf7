"""Every trajectory of an exported CantiBox E06 program loads in compas_fab 2.x as it is."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from robarch_cli.main import main
from tests.export.compas_fab_support import load_every_trajectory

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"


@pytest.mark.slow
def test_cantibox_left_program_trajectories_load_in_compas_fab(tmp_path):
    compas = pytest.importorskip("compas", reason="compas_fab is a test extra")
    fab = pytest.importorskip("compas_fab.robots", reason="compas_fab is a test extra")
    plan = tmp_path / "L.json"
    r = CliRunner().invoke(main, ["plan", str(FIXTURES / "designs" / "CantiBoxLeft.json"), "-e", "E06", "-q",
                                  "--costs", str(FIXTURES / "durations" / "CantiBoxLeft.json"), "--out", str(plan)])
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(main, ["export", str(plan), "--format", "json", "-q", "--out", str(tmp_path / "prog")])
    assert r.exit_code == 0, r.output
    program = json.loads((tmp_path / "prog" / "CantiBoxLeft.program.json").read_text())
    names = program["robot"]["joint_names"] if "joint_names" in program["robot"] else None
    loaded = load_every_trajectory(program, compas, fab, joint_names=names)
    assert loaded > 300
