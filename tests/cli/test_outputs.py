"""Every output path is checked before any work: exit 2, one line naming the
option and the path, nothing written."""

import os
from pathlib import Path

from robarch_cli.main import main

ROOT = Path(__file__).parents[2]
DATA = ROOT / "tests" / "pddl" / "data"
BLOCKS = [str(DATA / "blocks_domain.pddl"), str(DATA / "blocks_problem.pddl")]
DESIGN = str(ROOT / "fixtures" / "designs" / "CantiBoxLeft.json")


def _bad_paths(tmp_path: Path):
    afile = tmp_path / "afile"
    afile.write_text("x")
    yield "file-as-folder", afile / "x.out", "is a file, not a folder"
    yield "sysfs", Path("/sys/robarch-x"), "cannot write"
    if os.geteuid() != 0:  # root writes into a mode-555 folder anyway
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o555)
        yield "read-only folder", ro / "x.out", "permission denied"


def _commands(bad: Path, tmp_path: Path):
    plan = tmp_path / "some.plan"
    plan.write_text("(noop)\n")
    yield "plan --out", ["plan", *BLOCKS, "--out", str(bad)], "--out"
    yield "plan --render", ["plan", DESIGN, "-e", "E06", "--render", str(bad)], "--render"
    yield "plan --chart", ["plan", *BLOCKS, "--out", str(tmp_path / "ok.plan"), "--chart", str(bad) + ".png"], "--chart"
    yield "plan --keep-plans", ["plan", *BLOCKS, "--keep-plans", "--out", str(bad)], "--out"
    yield "generate --out", ["generate", DESIGN, "--out", str(bad)], "--out"
    yield "compare --chart", ["compare", DESIGN, "--chart", str(bad) + ".png"], "--chart"
    yield "export --out", ["export", str(plan), "--format", "json", "--out", str(bad)], "--out"
    yield "export --render", ["export", str(plan), "--format", "json", "--out", str(tmp_path / "ok"), "--render", str(bad)], "--render"


def test_unwritable_outputs_exit_2_before_work(runner, tmp_path):
    checked = 0
    for kind, bad, reason in _bad_paths(tmp_path):
        for name, args, option in _commands(bad, tmp_path):
            before = sorted(p.name for p in tmp_path.rglob("*"))
            r = runner.invoke(main, args)
            assert r.exit_code == 2, (kind, name, r.output)
            line = f"error: cannot write {option} {bad}"
            assert line in r.stderr, (kind, name, r.stderr)
            assert reason in r.stderr or kind == "sysfs", (kind, name, r.stderr)
            assert "internal error" not in r.stderr and "Traceback" not in r.output
            assert sorted(p.name for p in tmp_path.rglob("*")) == before, (kind, name)
            checked += 1
    assert checked >= 16


def test_an_output_that_is_a_folder_is_refused(runner, tmp_path):
    r = runner.invoke(main, ["plan", *BLOCKS, "--out", str(tmp_path)])
    assert r.exit_code == 2 and "--out" in r.stderr and ("is a directory" in r.stderr or "is a folder" in r.stderr)
