"""``robarch plan`` over many designs and seeds, ``compare DIR`` and ``export DIR``, with the real planner."""

from __future__ import annotations

import json

import pytest

from tests.batch.conftest import DESIGNS, load_doc, robarch

FRAMES = [DESIGNS / "frame3.json", DESIGNS / "frame8.json"]


@pytest.fixture(scope="module")
def batch_dir(tmp_path_factory):
    """frame3 and frame8, E05, seeds 0-1, two local workers."""
    out = tmp_path_factory.mktemp("batch") / "runs"
    proc = robarch("plan", *FRAMES, "-e", "E05", "--seeds", "0-1", "--out", out, "--jobs", "2", check=True)
    return out, proc


def test_batch_documents_equal_single_runs(batch_dir, tmp_path):
    out, proc = batch_dir
    names = sorted(p.name for p in out.glob("*.json") if not p.name.startswith("summary"))
    assert names == ["frame3-E05-s0.json", "frame3-E05-s1.json", "frame8-E05-s0.json", "frame8-E05-s1.json"]
    for design in FRAMES:
        for seed in (0, 1):
            single = tmp_path / f"{design.stem}-{seed}.json"
            robarch("plan", design, "-e", "E05", "--seed", seed, "--out", single, check=True)
            assert load_doc(out / f"{design.stem}-E05-s{seed}.json") == load_doc(single)
    assert "4 runs: 4 solved, 0 not solved (4 planned now, 0 from earlier batches)" in proc.stdout


def test_rerun_recomputes_nothing(batch_dir):
    out, _ = batch_dir
    before = {p.name: p.stat().st_mtime_ns for p in out.glob("*-E05-*.json")}
    proc = robarch("plan", *FRAMES, "-e", "E05", "--seeds", "0-1", "--out", out, "--json", check=True)
    data = json.loads(proc.stdout)
    assert (data["runs"], data["solved"], data["computed"], data["cached"]) == (4, 4, 0, 4)
    assert {p.name: p.stat().st_mtime_ns for p in out.glob("*-E05-*.json")} == before


def test_summary_csv_and_json(batch_dir):
    out, _ = batch_dir
    rows = (out / "summary.csv").read_text().splitlines()
    assert rows[0].startswith("name,design,experiment,variant,seed,exit_code,status,steps")
    assert [r.split(",")[0] for r in rows[1:]] == ["frame3-E05-s0", "frame3-E05-s1", "frame8-E05-s0", "frame8-E05-s1"]
    assert json.loads((out / "summary.json").read_text())["solved"] == 4


def test_failed_run_recorded_batch_goes_on(tmp_path):
    bad = tmp_path / "broken.json"
    bad.write_text('{"name": "broken", "beams": 3}')
    out = tmp_path / "runs"
    proc = robarch("plan", FRAMES[0], bad, "-e", "E05", "--out", out, "--jobs", "1", "--json")
    assert proc.returncode == 13, proc.stderr
    data = json.loads(proc.stdout)
    rows = {r["name"]: r for r in data["rows"]}
    assert rows["frame3-E05-s0"]["exit_code"] == 0
    assert rows["broken-E05-s0"]["exit_code"] == 2 and "beams" in rows["broken-E05-s0"]["message"]
    assert (out / "frame3-E05-s0.json").is_file() and not (out / "broken-E05-s0.json").exists()


def test_manifest(tmp_path):
    m = tmp_path / "runs.toml"
    m.write_text(f'designs = ["{FRAMES[0]}"]\nexperiments = ["E05"]\nseeds = [0]\nout = "runs"\n'
                 '[[variants]]\nname = "gbfs"\nsearch = "gbfs"\n[[variants]]\nname = "astar"\noptimal = true\n')
    proc = robarch("plan", m, check=True)
    assert sorted(p.name for p in (tmp_path / "runs").glob("frame3*.json")) == ["frame3-E05-astar-s0.json",
                                                                              "frame3-E05-gbfs-s0.json"]
    single = tmp_path / "single.json"
    robarch("plan", FRAMES[0], "-e", "E05", "--optimal", "--out", single, check=True)
    assert load_doc(tmp_path / "runs" / "frame3-E05-astar-s0.json") == load_doc(single)
    assert "2 runs: 2 solved" in proc.stdout


def test_mixture_of_pddl_and_design_refused(tmp_path):
    pddl = tmp_path / "domain.pddl"
    pddl.write_text("(define (domain d))")
    proc = robarch("plan", pddl, FRAMES[0])
    assert proc.returncode == 2
    assert "expected PDDL files (DOMAIN PROBLEM) or design files (a batch), found a mixture" in proc.stderr
    assert "Traceback" not in proc.stderr


@pytest.mark.parametrize("args,message", [
    (["-e", "E05"], "expected --out DIR for a batch"),
    (["--out", "X"], "expected --experiment E0N for a batch"),
    (["-e", "E05", "--out", "x.json"], "expected a folder for a batch"),
    (["-e", "E05", "--out", "X", "--seeds", "2-1"], "--seeds: expected a range"),
    (["-e", "E05", "--out", "X", "--render", "R"], "expected a single run with --render"),
    (["-e", "E05", "--out", "X", "--backend", "dask"], "expected the scheduler's address"),
])
def test_batch_usage_errors(tmp_path, args, message):
    proc = robarch("plan", *FRAMES, *[str(tmp_path / a) if a in ("X", "x.json", "R") else a for a in args])
    assert proc.returncode == 2 and message in proc.stderr, proc.stderr
    assert not (tmp_path / "X").exists()


def test_compare_over_batch_folder(tmp_path):
    """The paper's "20 + 20 + 20" columns: the three boxes added up, one row per seed."""
    out = tmp_path / "runs"
    boxes = [DESIGNS / f"CantiBox{b}.json" for b in ("Left", "Mid", "Right")]
    robarch("plan", *boxes, "-e", "E05", "--seeds", "0-1", "--out", out, "--jobs", "2", check=True)
    data = json.loads(robarch("compare", out, "--json", check=True).stdout)
    assert data["designs"] == ["CantiBoxLeft", "CantiBoxMid", "CantiBoxRight"]
    assert [r["label"] for r in data["rows"]] == ["E05-s0", "E05-s1"]
    # the same as listing the designs and plans by hand
    plans = [a for s in (0, 1) for b in boxes for a in ("--plan", out / f"{b.stem}-E05-s{s}.json")]
    assert json.loads(robarch("compare", *boxes, *plans, "--json", check=True).stdout) == data


def test_compare_refuses_other_folders(tmp_path):
    proc = robarch("compare", tmp_path)
    assert proc.returncode == 2 and "expected a batch folder" in proc.stderr


@pytest.mark.slow
def test_export_over_batch_folder(tmp_path):
    out = tmp_path / "runs"
    robarch("plan", FRAMES[0], "-e", "E04", "--seeds", "0-1", "--out", out, check=True)
    proc = robarch("export", out, "-f", "json", "--out", tmp_path / "programs", "--json", check=True)
    data = json.loads(proc.stdout)
    assert (data["exported"], data["failed"]) == (2, 0)
    for seed in (0, 1):
        single = tmp_path / f"single{seed}"
        robarch("export", out / f"frame3-E04-s{seed}.json", "-f", "json", "--out", single, check=True)
        got = sorted(p.relative_to(tmp_path / "programs" / f"frame3-E04-s{seed}") for p in
                     (tmp_path / "programs" / f"frame3-E04-s{seed}").rglob("*") if p.is_file())
        assert got == sorted(p.relative_to(single) for p in single.rglob("*") if p.is_file())
        for rel in got:
            assert (tmp_path / "programs" / f"frame3-E04-s{seed}" / rel).read_bytes() == (single / rel).read_bytes()


def test_dry_run_lists_done_and_missing(batch_dir):
    out, _ = batch_dir
    proc = robarch("plan", *FRAMES, "-e", "E05", "--seeds", "0-2", "--out", out, "--dry-run", "--json", check=True)
    rows = {r["name"]: r["cached"] for r in json.loads(proc.stdout)["runs"]}
    assert rows == {"frame3-E05-s0": True, "frame3-E05-s1": True, "frame3-E05-s2": False,
                    "frame8-E05-s0": True, "frame8-E05-s1": True, "frame8-E05-s2": False}
    assert not (out / "frame3-E05-s2.json").exists()


def test_runner_refuses_other_robarch_version(tmp_path):
    from dataclasses import replace

    from robarch_cli.batch import run_plan
    from robarch.batch import build_specs

    spec = replace(build_specs([FRAMES[0]], ["E05"], [0])[0], version="0.0.0")
    out = run_plan(spec)
    assert (out.exit_code, out.status, out.document) == (1, "worker_version", None)
    assert "the batch needs 0.0.0" in out.message
