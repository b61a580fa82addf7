"""A small sample of the generated corpus, planned and exported as users run robarch: a fresh
process per command (bench/corpus.py runs the full corpus and reports times)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from robarch.design.synth import synthesize

SAMPLE = [("portal", 5, 3), ("wall", 5, 7), ("frame", 8, 2)]


def _robarch(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    exe = Path(sys.executable).with_name("robarch")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "robarch_cli.main"]
    return subprocess.run([*cmd, *args], cwd=cwd, capture_output=True, text=True, timeout=600)


@pytest.mark.slow
@pytest.mark.parametrize("kind,size,seed", SAMPLE, ids=[f"{k}-{n}-s{s}" for k, n, s in SAMPLE])
def test_generated_design_plans_and_exports(kind, size, seed, tmp_path):
    d = synthesize(kind, size, seed)
    for name, text in d.files().items():
        (tmp_path / name).write_text(text)
    plan = tmp_path / "plan.json"
    r = _robarch("plan", f"{d.name}.json", "-e", "E06", "--timeout", "300", "-o", str(plan), cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    doc = json.loads(plan.read_text())
    assert doc["status"] == "solved"
    assembled = [a["args"][0] for a in doc["actions"] if a["name"].startswith("assemble_beam")]
    assert assembled == d.document["assembly_order"]  # the fixed order, every beam once
    e = _robarch("export", str(plan), "--format", "rapid", "-o", str(tmp_path / "rapid"), cwd=tmp_path)
    assert e.returncode == 0, e.stderr[-2000:]  # plan exit 0 => export exit 0
    assert any((tmp_path / "rapid").iterdir())


@pytest.mark.slow
def test_generated_design_plans_in_free_order(tmp_path):
    d = synthesize("portal", 5, 3)
    for name, text in d.files().items():
        (tmp_path / name).write_text(text)
    plan = tmp_path / "plan.json"
    r = _robarch("plan", f"{d.name}.json", "-e", "E06", "--free-order", "--timeout", "300", "-o", str(plan), cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    e = _robarch("export", str(plan), "--format", "rapid", "-o", str(tmp_path / "rapid"), cwd=tmp_path)
    assert e.returncode == 0, e.stderr[-2000:]
