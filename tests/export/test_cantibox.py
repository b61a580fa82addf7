"""CantiBoxLeft's E06 plan, planned with geometry (seed 0), exports as JSON and RAPID.

Slow: the plan and the expansion run the motion planners on the 20-beam box.
The plan is made once per session with the CLI runner (``robarch plan …
--out L.json``, as a user would) and expanded once; both writers validate the
program before they return text.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from cli.main import main

ROOT = Path(__file__).resolve().parents[2]
DESIGN = ROOT / "fixtures" / "designs" / "CantiBoxLeft.json"

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def left(tmp_path_factory):
    """(plan document, program) of CantiBoxLeft E06, seed 0."""
    from robarch.design import load_design
    from robarch.export import ExpandOptions, expand
    from robarch.export.planfile import read_plan_input
    from robarch.geometry import Workcell

    out = tmp_path_factory.mktemp("cantibox") / "Left.json"
    r = CliRunner().invoke(main, ["plan", str(DESIGN), "-e", "E06", "--seed", "0", "--out", str(out)], catch_exceptions=False)
    assert r.exit_code == 0, r.output
    plan_input, doc = read_plan_input(str(out))
    cell = Workcell.from_design(load_design(DESIGN))
    return doc, expand(cell, plan_input, options=ExpandOptions(seed=0))


def test_every_beam_of_the_plan_is_exported_with_movements(left):
    doc, program = left
    placed = [a["args"][0] for a in doc["actions"] if a["name"].startswith("assemble_beam")]
    assert [b.lower() for b in program.beams] == placed
    assert len(program.beams) == 20
    for b in program.beams:
        assert sum(len(a.movements) for a in program.actions_of(b)) > 0, b


def test_json_and_rapid_pass_validation_and_agree_with_the_report(left):
    from robarch.export.jsonfmt import write_json
    from robarch.export.rapid import write_rapid
    from robarch.export.report import beam_rows, write_report

    _, program = left
    rows = {r.beam: r for r in beam_rows(program)}
    files = write_json(program)  # validates first: raises ExportError on any problem
    doc = json.loads(files["CantiBoxLeft.program.json"])
    per_beam = {b["beam"]: sum(len(a["movements"]) for a in b["actions"]) for b in doc["beams"]}
    assert per_beam == {b: r.movements for b, r in rows.items()}
    assert all(n > 0 for n in per_beam.values())
    for b, r in rows.items():
        assert r.free + r.linear + r.io_steps + r.operator_stops == r.movements, b
        assert r.free > 0 and r.linear > 0 and r.operator_stops >= 1, b
    rapid = write_rapid(program)
    main_mod = rapid["CantiBoxLeft_main.mod"]
    assert main_mod.startswith("MODULE CantiBoxLeft_main")
    text = "".join(rapid.values())
    n_motion = sum(1 for _, m in program.movements() if m.is_motion)
    assert text.count("MoveAbsJ") >= n_motion
    report = write_report(program)["CantiBoxLeft.report.csv"].splitlines()
    total = report[-1].split(",")
    assert total[0] == "total" and int(total[2]) == sum(per_beam.values())
