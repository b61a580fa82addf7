"""Every trajectory of an exported CantiBox E06 program loads in compas_fab 2.x as it is."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robarch_cli.main import main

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
    loaded = 0
    for b in program["beams"]:
        for a in b["actions"]:
            for mv in a["movements"]:
                assert ("trajectory" in mv) == ("target" in mv), mv["id"]  # every robot motion has its trajectory
                if "trajectory" not in mv:
                    continue
                data = mv["trajectory"]
                t = compas.json_loads(json.dumps({"dtype": mv["trajectory_dtype"], "data": data}))
                assert isinstance(t, fab.JointTrajectory)
                if names:
                    assert t.joint_names == names
                q = np.array([p.joint_values for p in t.points])
                np.testing.assert_array_equal(q, np.array([p["joint_values"] for p in data["points"]]))
                times = [p.time_from_start.seconds for p in t.points]
                assert times[0] == 0.0 and all(y > x for x, y in zip(times, times[1:])), mv["id"]
                assert t.time_from_start > 0
                loaded += 1
    assert loaded > 300
