"""Issue 12's table, row by row, as users run it (the CLI in-process), on designs of the same kind
written or generated here: the frame3 kind (the docs' example), a multi-box cell on a long gantry, a
portal-frame grid. Each plan found is exported (plan exit 0 ⇒ export exit 0)."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from robarch.design.synth import synthesize
from robarch_cli.main import main

DESIGNS = Path(__file__).resolve().parents[2] / "fixtures" / "designs"


def _plan(args: list[str]):
    return CliRunner().invoke(main, ["plan", *args], catch_exceptions=False)


def _exports(plan: Path, tmp_path: Path) -> None:
    for fmt in ("rapid", "krl", "json"):
        r = CliRunner().invoke(main, ["export", str(plan), "--format", fmt, "--out", str(tmp_path / f"prog-{fmt}")],
                               catch_exceptions=False)
        assert r.exit_code == 0, (fmt, r.output)


def _write(tmp_path: Path, kind: str, size: int, seed: int) -> Path:
    d = synthesize(kind, size, seed)
    for name, text in d.files().items():
        (tmp_path / name).write_text(text)
    return tmp_path / f"{d.name}.json"


# ------------------------------------------------------------------ frame3 / frame8 (docs/design-format.md)


def test_frame3_is_proven_unsolvable_for_e06_and_names_the_joint(tmp_path):
    r = _plan([str(DESIGNS / "frame3.json"), "-e", "E06", "--json"])
    assert r.exit_code == 10, r.output
    doc = json.loads(r.stdout)
    assert doc["status"] == "unsolvable_proven"
    assert "b0-b1" in doc["diagnosis"]["text"] and "platform" in doc["diagnosis"]["text"]


def test_the_docs_example_frame3_raised_plans_e06_and_exports(tmp_path):
    out = tmp_path / "frame3_raised.json"
    r = _plan([str(DESIGNS / "frame3_raised.json"), "-e", "E06", "--out", str(out)])
    assert r.exit_code == 0, r.output
    doc = json.loads(out.read_text())
    assert doc["status"] == "solved" and doc["counts"]["assemble"] == 3 and doc["counts"]["clamp"] == 4
    assert doc["certificate"]["process"]["certified"]
    _exports(out, tmp_path)
    doc_md = (Path(__file__).resolve().parents[2] / "docs" / "design-format.md").read_text()
    assert "fixtures/designs/frame3_raised.json" in doc_md  # the worked example is a design that plans E06
