import json

from robarch_cli.main import main

from ..generate.conftest import tiny_design_dict


def _design_file(tmp_path, data=None):
    path = tmp_path / "tiny.json"
    path.write_text(json.dumps(data or tiny_design_dict(), indent=1))
    return path


def test_generate_all_writes_six_folders(runner, tmp_path):
    design = _design_file(tmp_path)
    out = tmp_path / "out"
    result = runner.invoke(main, ["generate", str(design), "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    assert [e["experiment"] for e in summary["experiments"]] == ["E01", "E02", "E03", "E04", "E05", "E06"]
    assert sorted(p.name for p in (out / "E04").iterdir()) == ["domain.pddl", "problem.pddl", "stream.pddl"]
    assert sorted(p.name for p in (out / "E05").iterdir()) == ["domain.pddl", "problem.pddl"]


def test_generate_is_byte_identical_across_runs(runner, tmp_path):
    design = _design_file(tmp_path)
    for out in ("a", "b"):
        assert runner.invoke(main, ["generate", str(design), "-e", "E06", "--out", str(tmp_path / out)]).exit_code == 0
    for name in ("domain.pddl", "problem.pddl", "stream.pddl"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_generate_to_stdout(runner, tmp_path):
    result = runner.invoke(main, ["generate", str(_design_file(tmp_path)), "-e", "e01", "--out", "-"])
    assert result.exit_code == 0
    assert ";; ==> domain.pddl <==" in result.output and "(:action assemble_beam" in result.output


def test_free_order_needs_e06(runner, tmp_path):
    result = runner.invoke(main, ["generate", str(_design_file(tmp_path)), "-e", "E05", "--free-order", "-o",
                                  str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "--free-order" in result.output
    assert not (tmp_path / "o").exists()


def test_bad_design_exit_2_every_problem_and_no_output(runner, tmp_path):
    data = tiny_design_dict()
    data["beams"][2]["gripper_type"] = "PG900"
    data["joints"].append({"earlier": "b3", "later": "b9"})
    out = tmp_path / "out"
    result = runner.invoke(main, ["generate", str(_design_file(tmp_path, data)), "--out", str(out)])
    assert result.exit_code == 2
    assert "beams[2].gripper_type: 'PG900' is not a gripper type in tools" in result.output
    assert "joints[5].later: 'b9' is not a beam id" in result.output
    assert "Traceback" not in result.output
    assert not out.exists()


def test_json_syntax_error_located(runner, tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{\n  "format": "robarch.design/1",\n  "name": oops\n}\n')
    result = runner.invoke(main, ["generate", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert f"{path}:3:11: invalid JSON" in result.output


def test_help_lists_commands(runner):
    result = runner.invoke(main, ["--help"])
    assert result.exit_code == 0 and "generate" in result.output


def test_all_skips_e06_for_a_design_without_an_order(runner, tmp_path):
    import json as _json

    from pathlib import Path

    data = _json.loads((Path(__file__).parents[2] / "fixtures" / "designs" / "frame3.json").read_text())
    data.pop("assembly_order", None)
    design = tmp_path / "noorder.json"
    design.write_text(_json.dumps(data))
    r = runner.invoke(main, ["generate", str(design), "--out", str(tmp_path / "pddl")])
    assert r.exit_code == 0, r.output
    assert sorted(p.name for p in (tmp_path / "pddl").iterdir()) == ["E01", "E02", "E03", "E04", "E05"]
    assert "E06 skipped: the design has no assembly_order" in r.stderr
