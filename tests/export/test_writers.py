"""Golden files for every writer on the mini design, and the writers' own rules."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from robarch.export import UnsupportedRobot
from robarch.export.writers import WRITERS

GOLDEN = Path(__file__).parent / "golden"
UPDATE = os.environ.get("ROBARCH_UPDATE_GOLDEN") == "1"


def _check_golden(files: dict[str, str]) -> None:
    for name, text in files.items():
        path = GOLDEN / name
        if UPDATE:
            path.write_text(text, encoding="utf-8", newline="\n")
        assert path.exists(), f"missing golden file {name} (regenerate with ROBARCH_UPDATE_GOLDEN=1)"
        assert text == path.read_text(encoding="utf-8"), f"{name} differs from its golden file (ROBARCH_UPDATE_GOLDEN=1 to accept)"


@pytest.mark.parametrize("fmt", ["json", "rapid", "krl", "report"])
def test_golden(mini_program, fmt):
    _check_golden(WRITERS[fmt](mini_program))


def test_rapid_split_per_beam_golden(mini_program):
    from robarch.export.rapid import write_rapid

    files = write_rapid(mini_program, split=True, name="Mini_split")
    assert sorted(files) == ["Mini_split_a.mod", "Mini_split_b.mod", "Mini_split_c.mod", "Mini_split_main.mod"]
    main = files["Mini_split_main.mod"]
    assert "A0_PickGripperFromStorage;" in main and "MoveAbsJ jA0" not in main
    _check_golden(files)


def test_rapid_content(mini_program):
    text = WRITERS["rapid"](mini_program)["Mini_main.mod"]
    assert "SetDO doTCLock, 1;" in text and "WaitDI diTCLocked, 1;" in text
    assert "Stop;" in text and 'TPWrite "A1_M0: Load beam a' in text
    assert "GripLoad ld_a;" in text and "GripLoad load0;" in text
    # every movement ends in a fine point, and every output follows one
    lines = [ln.strip() for ln in text.splitlines()]
    for i, ln in enumerate(lines):
        if ln.startswith(("SetDO", "Stop;")):
            prev = next(p for p in reversed(lines[:i]) if p.startswith("MoveAbsJ") or p.startswith("PROC main"))
            assert prev.startswith("PROC main") or ", fine," in prev, (i, ln, prev)
    assert all(len(w) <= 32 for ln in lines if ln.startswith("CONST jointtarget") for w in [ln.split()[2]])


def test_json_layout_is_compas_fab_joint_trajectory(mini_program):
    doc = json.loads(WRITERS["json"](mini_program)["Mini.program.json"])
    assert doc["format"] == "robarch.program/1"
    assert [b["beam"] for b in doc["beams"]] == ["a", "b", "c"]
    mv = doc["beams"][0]["actions"][0]["movements"][1]
    assert mv["id"] == "A0_M1" and mv["kind"] == "linear"
    traj = mv["trajectory"]
    assert mv["trajectory_dtype"] == "compas_fab.robots/JointTrajectory"
    assert set(traj) == {"points", "joint_names", "start_configuration", "start_state", "fraction", "planning_time",
                         "attributes"}
    p = traj["points"][-1]
    assert set(p) == {"joint_values", "joint_types", "joint_names", "velocities", "accelerations", "effort",
                      "time_from_start"}
    assert traj["joint_names"][:3] == ["gantry_x", "gantry_y", "gantry_z"] and p["joint_types"][:4] == [2, 2, 2, 0]
    # SI units in the trajectory: metres for the gantry; the movement's own numbers are mm
    m = mini_program.actions[0].movements[1]
    np.testing.assert_allclose(p["joint_values"][:3], m.q[-1, :3] / 1000.0, atol=1e-6)
    np.testing.assert_allclose(mv["target"]["point"], m.target[:3, 3], atol=1e-3)
    assert p["time_from_start"]["secs"] * 1e9 + p["time_from_start"]["nsecs"] > 0


def _ns(point) -> int:
    return point["time_from_start"]["secs"] * 1_000_000_000 + point["time_from_start"]["nsecs"]


def test_json_trajectories_are_timed_with_velocities(mini_program):
    doc = json.loads(WRITERS["json"](mini_program)["Mini.program.json"])
    moves = [m for b in doc["beams"] for a in b["actions"] for m in a["movements"] if "trajectory" in m]
    assert moves
    for mv in moves:
        pts = mv["trajectory"]["points"]
        times = [_ns(p) for p in pts]
        assert times[0] == 0 and all(b > a for a, b in zip(times, times[1:])), mv["id"]
        assert pts[0]["velocities"] == [0.0] * len(pts[0]["velocities"]) == pts[-1]["velocities"]
        if len(pts) > 2:  # central differences of the joint values inside the motion
            t = np.array(times, dtype=float) / 1e9
            q = np.array([p["joint_values"] for p in pts])
            np.testing.assert_allclose(pts[1]["velocities"], (q[2] - q[0]) / (t[2] - t[0]), atol=2e-6)


def test_json_trajectories_load_in_compas_fab(mini_program):
    compas = pytest.importorskip("compas", reason="compas_fab is a test extra")
    trajectory = pytest.importorskip("compas_fab.robots", reason="compas_fab is a test extra")
    doc = json.loads(WRITERS["json"](mini_program)["Mini.program.json"])
    for b in doc["beams"]:
        for a in b["actions"]:
            for mv in a["movements"]:
                if "trajectory" not in mv:
                    continue
                t = trajectory.JointTrajectory.__from_data__(mv["trajectory"])
                t2 = compas.json_loads(json.dumps({"dtype": mv["trajectory_dtype"], "data": mv["trajectory"]}))
                assert isinstance(t2, trajectory.JointTrajectory)
                assert t.joint_names == mv["trajectory"]["joint_names"] == list(t.points[0].joint_names)
                for p, d in zip(t.points, mv["trajectory"]["points"]):
                    np.testing.assert_allclose(p.joint_values, d["joint_values"], atol=0)
                assert t.time_from_start > 0


def test_krl_uses_external_axes_and_short_names(mini_program):
    files = WRITERS["krl"](mini_program)
    src, dat = files["robarch_Mini.src"], files["robarch_Mini.dat"]
    assert "HALT" in src and "WAIT FOR diTCLocked" in src and "doTCLock = TRUE" in src
    assert "SIGNAL doTCLock $OUT[1]" in src
    assert "E1 " in dat and "E3 " in dat
    for ln in dat.splitlines():
        if ln.startswith("DECL"):
            assert len(ln.split()[2].split("=")[0]) <= 24


def test_urscript_refuses_external_axes(mini_program):
    with pytest.raises(UnsupportedRobot, match=r"3 external axes \(gantry_x, gantry_y, gantry_z\)"):
        WRITERS["urscript"](mini_program)


def test_report_totals_add_up(mini_program):
    csv = WRITERS["report"](mini_program)["Mini.report.csv"].splitlines()
    head = csv[0].split(",")
    rows = [dict(zip(head, r.split(","))) for r in csv[1:]]
    total = rows[-1]
    assert total["beam"] == "total"
    assert sum(int(r["movements"]) for r in rows[:-1]) == int(total["movements"]) == sum(len(a.movements) for a in mini_program.actions)
    assert int(total["tool_changes"]) == 6 and int(total["operator_stops"]) == 3


def test_writers_are_deterministic(mini_cell, mini_program):
    from robarch.export import PlanInput, expand
    from robarch.plans import read_sas_plan
    from tests.export.conftest import PLAN

    again = expand(mini_cell, PlanInput(read_sas_plan(PLAN, "mini.plan"), source={"plan": "mini.plan"}))
    for fmt in ("json", "rapid", "krl"):
        assert WRITERS[fmt](again) == WRITERS[fmt](mini_program)


def test_rapid_procedure_names_fit_32_characters_and_stay_unique():
    from robarch.export.model import RobotAction
    from robarch.export.rapid import proc_name

    acts = [RobotAction(i, "AssembleBeamWithScrewdrivers", "", "b", 0, "", ()) for i in (114, 1140, 11400)]
    names = [proc_name(a) for a in acts]
    assert names[0] == "A114_AssembleBeamWithScrewdriver"
    assert all(len(n) <= 32 for n in names) and len(set(names)) == 3


def test_design_names_with_hyphens_make_valid_controller_names(mini_program):
    import dataclasses

    prog = dataclasses.replace(mini_program, design="synth-wall-5")
    rapid = WRITERS["rapid"](prog)
    assert "MODULE synth_wall_5_main" in next(iter(rapid.values()))
    krl = WRITERS["krl"](prog)
    assert any("DEF robarch_synth_wall_5()" in text for text in krl.values())


def test_long_design_names_and_beam_ids_fit_every_controller(mini_program):
    """Design names and beam ids have no length limit; the identifiers made from them are cut to the
    language's length with a hash, so a plan of a design named like the generator's corpus exports."""
    import dataclasses

    from robarch.export.fmt import KRL_IDS, RAPID_IDS, URSCRIPT_IDS
    from robarch.export.rapid import load_name, module_name

    long = "synth_portal_grid_100_beams_seed_0_variant_b_with_a_name_longer_than_URScript_allows"
    prog = dataclasses.replace(mini_program, design=long)
    krl = WRITERS["krl"](prog)
    assert any(f"DEF {KRL_IDS.fit('robarch_' + long)}()" in text for text in krl.values())
    rapid = WRITERS["rapid"](prog)
    assert f"MODULE {module_name(long, 'main')}" in next(iter(rapid.values()))
    for rule in (KRL_IDS, RAPID_IDS, URSCRIPT_IDS):
        fitted = rule.fit("robarch_" + long)
        assert len(fitted) == rule.max_length and rule.problem(fitted) is None
        assert rule.fit("robarch_" + long + "x") != fitted  # distinct long names stay distinct
        assert rule.fit("short_name") == "short_name"
    beams = [f"beam_{'x' * 40}_{i}" for i in range(3)]
    assert len({load_name(b) for b in beams}) == 3 and all(len(load_name(b)) <= 32 for b in beams)
