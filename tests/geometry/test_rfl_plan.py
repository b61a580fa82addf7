"""Issue 17: CantiBoxLeft plans E06 in compas_fab's RFL cell with one arm (robot11) and exports; every
exported trajectory loads in compas_fab with non-decreasing times and a non-zero duration.

The design is CantiBoxLeft moved by (+2000, +3200) mm into the RFL's Y travel (tools/rfl_design.py),
its robot the RFL URDF read from the installed compas_fab package (nothing of it is in the repository).
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from tests.export.compas_fab_support import load_every_trajectory
from tests.geometry.conftest import compas_fab_urdf

ROOT = Path(__file__).resolve().parents[2]


def _rfl_design(tmp_path: Path) -> Path:
    spec = importlib.util.spec_from_file_location("rfl_design", ROOT / "tools" / "rfl_design.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    doc = json.loads((ROOT / "fixtures" / "designs" / "CantiBoxLeft.json").read_text())
    path = tmp_path / "CantiBoxLeft_rfl.json"
    path.write_text(json.dumps(mod.moved_design(doc, compas_fab_urdf("rfl"), arm="robot11")))
    return path


@pytest.mark.slow
def test_cantibox_left_plans_e06_in_the_rfl_cell_and_exports(tmp_path):
    compas = pytest.importorskip("compas", reason="compas_fab is a test extra")
    fab = pytest.importorskip("compas_fab.robots", reason="compas_fab is a test extra")
    from click.testing import CliRunner

    from robarch_cli.main import main

    design = _rfl_design(tmp_path)
    plan = tmp_path / "plan.json"
    r = CliRunner().invoke(main, ["plan", str(design), "-e", "E06", "-q", "--out", str(plan)])
    assert r.exit_code == 0, r.output
    doc = json.loads(plan.read_text())
    assert doc["certificate"]["process"]["certified"]
    r = CliRunner().invoke(main, ["export", str(plan), "--format", "rapid", "-q", "--out", str(tmp_path / "rapid")])
    assert r.exit_code == 0, r.output
    assert any((tmp_path / "rapid").iterdir())
    r = CliRunner().invoke(main, ["export", str(plan), "--format", "json", "-q", "--out", str(tmp_path / "prog")])
    assert r.exit_code == 0, r.output
    (prog,) = (tmp_path / "prog").glob("*.program.json")
    program = json.loads(prog.read_text())
    loaded = load_every_trajectory(program, compas, fab, first_joint="bridge1_joint_EA_X", n_joints=9)
    assert loaded > 300


def test_the_lift_axis_and_its_sign_come_from_the_urdf():
    """The RFL's Z axes are named ``…_EA_Z`` and rise with a decreasing value (axis -z, limits -4.915 .. -1.005 m):
    free moves' up-across-down and home raise the arm there as on robarch's gantry."""
    from robarch.geometry.kinematics import Kinematics
    from robarch.geometry.robot import builtin_robot, load_robot
    from robarch.geometry.transit import TransitPlanner

    assert Kinematics.from_model(builtin_robot()).lift_joints == ((2, 1.0),)
    kin = Kinematics.from_model(load_robot(compas_fab_urdf("rfl"), arm="robot11"))
    assert kin.lift_joints == ((2, -1.0),)
    m = kin.model

    class Free:
        def colliding(self, Q):
            return np.zeros(len(np.atleast_2d(Q)), dtype=bool)

    q = np.clip(np.zeros(m.dof), m.lower, m.upper)
    q[:3] = [5000.0, -3000.0, -3000.0]
    home = TransitPlanner(kin, np.random.default_rng(0)).home_for(q, Free())
    assert home[2] == m.lower[2] + 1.0
    assert kin.base_pose(home[None, :3])[0, 2, 3] > kin.base_pose(q[None, :3])[0, 2, 3] + 1000.0


@pytest.mark.parametrize("args", [["--dx", "nan"], ["--dy", "inf"], ["--dx", "1e9"], ["--box", "../CantiBoxLeft"]])
def test_the_rfl_tool_refuses_bad_options(tmp_path, args):
    import subprocess
    import sys

    out = tmp_path / "d.json"
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "rfl_design.py"), str(out), *args], capture_output=True, text=True)
    assert r.returncode == 2 and "error: argument" in r.stderr, r.stderr
    assert not out.exists()
