"""Running generated designs through the CLI as users do (a fresh process per command)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path


def robarch(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    exe = Path(sys.executable).with_name("robarch")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "robarch_cli.main"]
    return subprocess.run([*cmd, *args], cwd=cwd, capture_output=True, text=True, timeout=600)


def plan_and_export(d, tmp_path: Path, *plan_args: str) -> dict:
    """Write the synthesized design ``d``'s files into ``tmp_path``, plan E06 (exit 0), export RAPID
    (exit 0: plan exit 0 => export exit 0) and return the plan document."""
    for name, text in d.files().items():
        (tmp_path / name).write_text(text)
    plan = tmp_path / "plan.json"
    r = robarch("plan", f"{d.name}.json", "-e", "E06", *plan_args, "--timeout", "300", "-o", str(plan), cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    e = robarch("export", str(plan), "--format", "rapid", "-o", str(tmp_path / "rapid"), cwd=tmp_path)
    assert e.returncode == 0, e.stderr[-2000:]
    assert any((tmp_path / "rapid").iterdir())
    return json.loads(plan.read_text())
