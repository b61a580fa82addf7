"""Every command's --help: examples, defaults, -q/-v; compare's tables are never cut."""

import csv
import io
import json
from pathlib import Path

import pytest

from robarch_cli.main import COMMANDS, main

ROOT = Path(__file__).parents[2]
DESIGNS = [str(ROOT / "fixtures" / "designs" / f"CantiBox{b}.json") for b in ("Left", "Mid", "Right")]


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_help_has_examples_defaults_and_verbosity(runner, name):
    r = runner.invoke(main, [name, "--help"])
    assert r.exit_code == 0
    assert "Examples:" in r.output and f"robarch {name} " in r.output
    assert "-q, --quiet" in r.output and "-v, --verbose" in r.output


def test_root_help_has_examples_and_exit_codes(runner):
    r = runner.invoke(main, ["--help"])
    assert "Examples:" in r.output and "3 stopped early" in " ".join(r.output.split())


def test_compare_table_is_not_cut_in_a_pipe(runner, monkeypatch):
    monkeypatch.setenv("COLUMNS", "60")
    r = runner.invoke(main, ["compare", *DESIGNS])
    assert r.exit_code == 0, r.output
    assert "…" not in r.output and "20 + 20 + 20" in r.output and "563.4+557.7+607.9 = 1729.0" in r.output


def test_compare_markdown_csv_json(runner):
    md = runner.invoke(main, ["compare", *DESIGNS, "--format", "markdown"]).output
    assert "| Plan | Assemble actions | Gripper actions | Clamp actions |" in md and "| Flowchart | 20 + 20 + 20 |" in md
    rows = list(csv.reader(io.StringIO(runner.invoke(main, ["compare", *DESIGNS, "--format", "csv"]).output)))
    assert rows[1] == ["Plan", "Assemble actions", "Gripper actions", "Clamp actions"]
    assert rows[2][0] == "Flowchart"
    as_json = json.loads(runner.invoke(main, ["compare", *DESIGNS, "--format", "json"]).output)
    assert as_json == json.loads(runner.invoke(main, ["compare", *DESIGNS, "--json"]).output)


def test_unknown_option_gets_a_did_you_mean(runner):
    r = runner.invoke(main, ["plan", DESIGNS[0], "--tiemout", "3"])
    assert r.exit_code == 2 and "--timeout" in r.output


def test_json_path_errors_name_the_file(runner, tmp_path):
    d = json.loads(Path(DESIGNS[0]).read_text())
    d["beams"][0]["gripper_typ"] = d["beams"][0].pop("gripper_type", "x")
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(d))
    r = runner.invoke(main, ["generate", str(bad), "--out", "-"])
    assert r.exit_code == 2
    lines = [line for line in r.stderr.splitlines() if line.startswith("error:")]
    assert lines and all(str(bad) in line for line in lines), r.stderr
