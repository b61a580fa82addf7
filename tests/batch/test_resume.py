"""A batch killed midway (SIGKILL of its process group, or SIGTERM to the batch process):
finished runs stay recorded with intact documents, and the resume plans only the rest."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time

import pytest

from tests.batch.conftest import DESIGNS, ROOT, robarch

SEEDS = "0-4"
RUNS = 2 * 5


def _start(tmp_path, out):
    from robarch_cli.batch import _robarch_argv

    designs = []
    for name in ("frame3", "frame8"):  # copies: their paths mark this test's planning processes
        p = tmp_path / f"{name}.json"
        p.write_bytes((DESIGNS / f"{name}.json").read_bytes())
        designs.append(p)
    args = ["plan", *map(str, designs), "-e", "E05", "--seeds", SEEDS, "--out", str(out), "--jobs", "1"]
    proc = subprocess.Popen([*_robarch_argv(), *args], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env={**os.environ, "NO_COLOR": "1"}, start_new_session=True)
    return proc, args


def _records(out):
    d = out / ".robarch-batch"
    return [json.loads(p.read_text()) for p in d.glob("*.json")] if d.is_dir() else []


def _wait_for_records(proc, out, n, limit=240):
    t0 = time.monotonic()
    while len(_records(out)) < n:
        assert proc.poll() is None, "the batch ended before it could be killed"
        assert time.monotonic() - t0 < limit, "no run finished in time"
        time.sleep(0.05)


def _ours(tmp_path) -> list:
    psutil = pytest.importorskip("psutil")
    found = []
    for p in psutil.process_iter(["cmdline"]):
        try:
            if any(str(tmp_path) in a for a in p.info["cmdline"] or []):
                found.append(p)
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            pass
    return found


def _check_resume(tmp_path, out, args):
    done = {r["name"]: r for r in _records(out)}
    assert 0 < len(done) < RUNS
    for name, rec in done.items():  # every record points at a complete document
        assert rec["exit_code"] == 0
        json.loads((out / rec["document"]).read_text())
    stamps = {n: (out / f"{n}.json").stat().st_mtime_ns for n in done}
    data = json.loads(robarch(*args, "--json", check=True).stdout)
    assert data["runs"] == RUNS and data["solved"] == RUNS
    assert data["cached"] == len(done) and data["computed"] == RUNS - len(done)
    assert {r["name"] for r in data["rows"] if r["cached"]} == set(done)
    assert {n: (out / f"{n}.json").stat().st_mtime_ns for n in done} == stamps
    leftovers = [p.name for p in out.iterdir() if p.name.endswith(".tmp")]
    assert not leftovers


@pytest.mark.slow
def test_sigkill_midway_then_resume(tmp_path):
    out = tmp_path / "runs"
    proc, args = _start(tmp_path, out)
    try:
        _wait_for_records(proc, out, 2)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the batch, its pool and the planning processes in flight
        proc.communicate(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    _check_resume(tmp_path, out, args)


@pytest.mark.slow
def test_sigterm_midway_stops_runs_in_flight_then_resume(tmp_path):
    out = tmp_path / "runs"
    proc, args = _start(tmp_path, out)
    try:
        _wait_for_records(proc, out, 2)
        proc.send_signal(signal.SIGTERM)  # the batch process only
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
    assert proc.returncode == 143, err.decode()
    assert b"run the same command again to resume" in err
    t0 = time.monotonic()
    while _ours(tmp_path) and time.monotonic() - t0 < 10:  # the pool and its planning processes are gone
        time.sleep(0.1)
    assert not _ours(tmp_path)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["solved"] == len(_records(out)) and summary["runs"] == RUNS
    _check_resume(tmp_path, out, args)
