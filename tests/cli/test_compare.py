import importlib.util
import json
from pathlib import Path

import pytest

from robarch_cli.main import main
from robarch.baseline import transfer_plan
from robarch.design import build_design
from robarch.plans import write_sas_plan

from ..generate.conftest import tiny_design_dict

ROOT = Path(__file__).resolve().parents[2]
BOXES = ("CantiBoxLeft", "CantiBoxMid", "CantiBoxRight")
SECONDS = {"assemble_beam_by_clamping_method": 120, "assemble_beam_by_screwing_method": 120,
           "assemble_beam_by_ground_connection": 120, "pick_gripper_from_storage": 60,
           "place_gripper_to_storage": 60, "pick_clamp_from_storage": 30, "place_clamp_to_storage": 30,
           "attach_clamp_to_joint": 30, "detach_clamp_from_joint": 30}


def _has_validator() -> bool:
    try:
        from robarch.baseline.validation import _api

        _api()
    except Exception:
        return False
    return True


needs_validator = pytest.mark.skipif(not _has_validator(), reason="robarch.search.validate_plan not there yet")


def _setup(tmp_path, name="Tiny"):
    data = tiny_design_dict()
    data["name"] = name
    (tmp_path / "designs").mkdir(exist_ok=True)
    (tmp_path / "durations").mkdir(exist_ok=True)
    design = tmp_path / "designs" / f"{name}.json"
    design.write_text(json.dumps(data))
    durations = tmp_path / "durations" / f"{name}.json"
    durations.write_text(json.dumps({"format": "robarch.durations/1", "design": name, "units": "s",
                                     "durations_s": SECONDS}))
    return design, durations


def _cells(output: str, label: str, marker: str) -> list[str]:
    """The stripped cells of the table line starting with ``label`` and containing ``marker``."""
    line = next(x for x in output.splitlines() if x.startswith(f"│ {label} ") and marker in x)
    return [c.strip() for c in line.strip("│").split("│")]


def _plan_file(tmp_path, name="Tiny", label="transfer"):
    design = build_design({**tiny_design_dict(), "name": name})
    path = tmp_path / f"{name}.{label}.plan"
    path.write_text(write_sas_plan(transfer_plan(design)))
    return path


def test_flowchart_only_table(runner, tmp_path):
    design, durations = _setup(tmp_path)
    result = runner.invoke(main, ["compare", str(design), "--durations", str(durations)])
    assert result.exit_code == 0, result.output
    assert "Planned actions (count): Tiny" in result.output
    assert "Execution time for actions (min): Tiny" in result.output
    line = next(x for x in result.output.splitlines() if "Flowchart" in x and "26.0" in x)
    assert [c.strip() for c in line.strip("│┃| ").split("│")] == ["Flowchart", "10.0", "10.0", "6.0", "26.0", "-"]


def test_durations_found_beside_the_design_folder(runner, tmp_path):
    design, _ = _setup(tmp_path)
    result = runner.invoke(main, ["compare", str(design), "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.output)["baseline"]["total_minutes"] == 26.0


def test_missing_durations_is_bad_input(runner, tmp_path):
    design, durations = _setup(tmp_path)
    durations.unlink()
    result = runner.invoke(main, ["compare", str(design)])
    assert result.exit_code == 2
    assert "--durations: expected a durations file for design 'Tiny'" in result.output


def test_no_validate_prices_and_says_so(runner, tmp_path):
    design, durations = _setup(tmp_path)
    plan = _plan_file(tmp_path)
    result = runner.invoke(main, ["compare", str(design), "--durations", str(durations), "--plan", str(plan),
                                  "--no-validate", "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out["validated"] is False
    (row,) = out["rows"]
    assert row["label"] == "transfer"
    assert row["counts"] == {"assemble": 5, "gripper": 8, "clamp": 12}
    assert row["total_minutes"] == 24.0
    assert row["difference_percent"] == round((24 - 26) / 26 * 100, 2)
    assert "without replaying" in result.stderr


@needs_validator
def test_valid_plan_row_with_difference(runner, tmp_path):
    design, durations = _setup(tmp_path)
    plan = _plan_file(tmp_path)
    result = runner.invoke(main, ["compare", str(design), "--durations", str(durations), "--plan", str(plan)])
    assert result.exit_code == 0, result.output
    assert _cells(result.output, "transfer", "%")[-2:] == ["24.0", "-7.69 %"]
    assert "replayed on the designs' E05 domain" in result.output


@needs_validator
def test_invalid_plan_exit_12_names_the_step(runner, tmp_path):
    design, durations = _setup(tmp_path)
    plan = _plan_file(tmp_path)
    lines = plan.read_text().splitlines()
    plan.write_text("\n".join(lines[1:]) + "\n")  # drop the first gripper pick
    result = runner.invoke(main, ["compare", str(design), "--durations", str(durations), "--plan", str(plan)])
    assert result.exit_code == 12
    assert "step 1 (assemble_beam_by_ground_connection b0 g2 pg1500)" in result.output


def test_plan_from_another_domain_needs_domain_and_problem(runner, tmp_path):
    design, durations = _setup(tmp_path)
    plan = tmp_path / "other.plan"
    plan.write_text("(move_clamp_from_storage_to_joint c1 b0 b2)\n")
    result = runner.invoke(main, ["compare", str(design), "--durations", str(durations), "--plan", str(plan)])
    assert result.exit_code == 12
    assert "step 1 (move_clamp_from_storage_to_joint c1 b0 b2)" in result.output
    assert "is not an action of the E05 domain" in result.output and "pass --domain and --problem" in result.output


def test_action_map_file_prices_other_names(runner, tmp_path):
    design, durations = _setup(tmp_path)
    plan = tmp_path / "other.plan"
    plan.write_text("; from another tool\n(Grab_Tool g1)\n(MoveClampStorageToJoint c1 b0 b2)\n")
    amap = tmp_path / "map.json"
    amap.write_text(json.dumps({"grab_tool": ["pick_gripper_from_storage"]}))
    result = runner.invoke(main, ["compare", str(design), "--durations", str(durations), "--plan", str(plan),
                                  "--action-map", str(amap), "--no-validate", "--json"])
    assert result.exit_code == 0, result.output
    row = json.loads(result.stdout)["rows"][0]
    assert row["counts"] == {"assemble": 0, "gripper": 1, "clamp": 2}
    assert row["total_minutes"] == 2.0
    unmapped = runner.invoke(main, ["compare", str(design), "--durations", str(durations), "--plan", str(plan),
                                    "--no-validate"])
    assert unmapped.exit_code == 2
    assert "step 1: expected a Table 2 action" in unmapped.output and "found 'grab_tool'" in unmapped.output


def test_several_designs_are_summed(runner, tmp_path):
    a, da = _setup(tmp_path, "TinyA")
    b, db = _setup(tmp_path, "TinyB")
    pa, pb = _plan_file(tmp_path, "TinyA"), _plan_file(tmp_path, "TinyB")
    args = ["compare", str(a), str(b), "--durations", str(da), "--durations", str(db),
            "--plan", str(pa), "--plan", str(pb), "--no-validate"]
    result = runner.invoke(main, args)
    assert result.exit_code == 0, result.output
    assert "5 + 5" in result.output and "8 + 8" in result.output and "12 + 12" in result.output
    assert _cells(result.output, "transfer", "%")[-2:] == ["24.0+24.0 = 48.0", "-7.69 %"]
    assert _cells(result.output, "Flowchart", "=")[-2:] == ["26.0+26.0 = 52.0", "-"]
    swapped = runner.invoke(main, [*args[:7], "--plan", str(pb), "--plan", str(pa), "--no-validate"])
    assert swapped.exit_code == 2
    assert "expected the plan for design 'TinyA'" in swapped.output
    odd = runner.invoke(main, [*args[:7], "--plan", str(pa), "--no-validate"])
    assert odd.exit_code == 2 and "expected one plan per design" in odd.output


@pytest.mark.parametrize("suffix", ["svg", "png"])
def test_chart_written_deterministically(runner, tmp_path, suffix):
    if importlib.util.find_spec("matplotlib") is None:
        pytest.skip("matplotlib not installed")
    design, durations = _setup(tmp_path)
    plan = _plan_file(tmp_path)
    outs = []
    for k in range(2):
        chart = tmp_path / f"c{k}.{suffix}"
        result = runner.invoke(main, ["compare", str(design), "--durations", str(durations), "--plan", str(plan),
                                      "--no-validate", "--chart", str(chart)])
        assert result.exit_code == 0, result.output
        outs.append(chart.read_bytes())
    assert outs[0] == outs[1]
    assert outs[0].startswith(b"\x89PNG") if suffix == "png" else b"<svg" in outs[0]


def test_bad_chart_name(runner, tmp_path):
    design, durations = _setup(tmp_path)
    result = runner.invoke(main, ["compare", str(design), "--durations", str(durations), "--chart", "x.pdf"])
    assert result.exit_code == 2 and "--chart: expected a .png or .svg file name" in result.output


def _cantibox_args():
    designs = [ROOT / "fixtures" / "designs" / f"{n}.json" for n in BOXES]
    if not all(p.is_file() for p in designs):
        pytest.skip("design fixtures not built yet")
    plans = [ROOT / "fixtures" / "plans" / f"{n}.E06.plan" for n in BOXES]
    return ["compare", *map(str, designs), *(a for p in plans for a in ("--plan", str(p)))]


@needs_validator
def test_cantibox_tables_3_and_4(runner):
    result = runner.invoke(main, [*_cantibox_args(), "--experiment", "E06"])
    assert result.exit_code == 0, result.output
    out = result.output
    assert "20 + 20 + 20" in out and "34 + 38 + 32" in out and "56 + 56 + 56" in out
    assert "40 + 40 + 40" in out and "96 + 96 + 96" in out
    assert _cells(out, "E06", "=") == ["E06", "178.8+194.2+185.0", "85.1+106.0+95.6", "201.5+194.6+200.3",
                                       "465.4+494.8+480.9 = 1441.1", "-16.65 %"]
    assert _cells(out, "Flowchart", "=")[-2:] == ["563.4+557.7+607.9 = 1729.0", "-"]


def test_cantibox_json(runner):
    result = runner.invoke(main, [*_cantibox_args(), "--no-validate", "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert [d["total_minutes"] for d in out["baseline"]["designs"]] == [563.4, 557.7, 607.9]
    assert out["baseline"]["total_minutes"] == 1729.0
    (row,) = out["rows"]
    assert row["label"] == "E06"
    assert [d["total_minutes"] for d in row["designs"]] == [465.4, 494.8, 480.9]
    assert row["total_minutes"] == 1441.1 and row["difference_percent"] == -16.65


@needs_validator
def test_plans_written_by_robarch_plan_are_compared(runner, tmp_path):
    if importlib.util.find_spec("robarch_cli.plan") is None:
        pytest.skip("robarch plan not there yet")
    design, durations = _setup(tmp_path)
    text_plan = tmp_path / "Tiny.planned.plan"
    made = runner.invoke(main, ["plan", str(design), "-e", "E05", "--costs", str(durations), "--out", str(text_plan),
                                "--json"])
    assert made.exit_code == 0, made.output
    json_plan = tmp_path / "Tiny.planned-json.json"
    json_plan.write_text(made.stdout)
    result = runner.invoke(main, ["compare", str(design), "--durations", str(durations), "--plan", str(text_plan),
                                  "--plan", str(json_plan), "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out["validated"] is True
    first, second = out["rows"]
    assert (first["label"], second["label"]) == ("planned", "planned-json")
    assert first["total_seconds"] == second["total_seconds"] <= out["baseline"]["total_seconds"]
    assert first["counts"]["assemble"] == 5
