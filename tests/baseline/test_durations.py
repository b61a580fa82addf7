import json

import pytest

from robarch.baseline import load_durations, parse_durations
from robarch.baseline.actionmap import PRIMITIVES
from robarch.errors import InputError

from .conftest import BOXES, FIXTURES


def test_measured_fixtures_carry_every_table2_action(measured):
    for name in BOXES:
        d = measured[name]
        assert d.design == name
        assert sorted(d.as_dict()) == sorted(PRIMITIVES)
        assert dict(d.robot_actions)["PickClampFromStructureAction"] == d.seconds("detach_clamp_from_joint")


def test_measured_figures_spot_check(measured):
    # the published averages, seconds
    assert measured["CantiBoxLeft"].seconds("assemble_beam_by_clamping_method") == pytest.approx(465.811229, abs=1e-6)
    assert measured["CantiBoxMid"].seconds("pick_clamp_from_storage") == pytest.approx(77.786059, abs=1e-6)
    assert measured["CantiBoxRight"].seconds("detach_clamp_from_joint") > 0


def test_round_trip_to_json(measured):
    d = measured["CantiBoxLeft"]
    again = parse_durations(json.loads(json.dumps(d.to_json())))
    assert again == d


def test_every_problem_is_reported_with_its_path(tmp_path):
    path = tmp_path / "d.json"
    path.write_text(json.dumps({"format": "robarch.durations/2", "units": "min", "extra": 1,
                                "durations_s": {"pick_gripper_from_storage": -1, "x": "fast"}}))
    with pytest.raises(InputError) as exc:
        load_durations(path)
    got = [str(p) for p in exc.value.problems]
    assert got == [
        f"{path}: format: expected 'robarch.durations/1', found \"robarch.durations/2\"",
        f"{path}: extra: unknown key (expected one of description, design, durations_s, format, robot_actions_s, units)",
        f"{path}: units: expected 's', found \"min\"",
        f"{path}: durations_s.pick_gripper_from_storage: expected a number of seconds >= 0, found -1",
        f"{path}: durations_s.x: expected a number of seconds >= 0, found \"fast\"",
    ]


def test_json_syntax_error_is_located(tmp_path):
    path = tmp_path / "d.json"
    path.write_text('{"format": \n  oops}')
    with pytest.raises(InputError, match=r"d.json:2:3: invalid JSON"):
        load_durations(path)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="expected a durations file, found no such file"):
        load_durations(tmp_path / "none.json")


def test_fixture_files_are_in_the_project_format():
    for name in BOXES:
        data = json.loads((FIXTURES / "durations" / f"{name}.json").read_text())
        assert data["format"] == "robarch.durations/1" and data["units"] == "s"
        assert "average_duration_by_plan_action" not in data
