"""Progress as a person sees it: on a terminal (a pty) a live line from the start;
in a pipe plain lines without control characters; -q nothing."""

from __future__ import annotations

import os
import re
import select
import signal
import subprocess
import time
from pathlib import Path

import pytest

from tests.cli.console import console_script

ROOT = Path(__file__).parents[2]
LEFT = ROOT / "fixtures" / "designs" / "CantiBoxLeft.json"
CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f]")  # everything but \t and \n


def _cmd() -> list[str]:
    return console_script()


@pytest.mark.skipif(not hasattr(os, "openpty"), reason="needs a pty")
def test_a_terminal_sees_progress_before_any_work_is_done(tmp_path):
    master, slave = os.openpty()
    env = {k: v for k, v in os.environ.items() if k != "NO_COLOR"} | {"TERM": "xterm", "COLUMNS": "120"}
    t0 = time.monotonic()
    p = subprocess.Popen([*_cmd(), "plan", str(LEFT), "-e", "E06", "--out", str(tmp_path / "e06.json")],
                         stdin=slave, stdout=subprocess.PIPE, stderr=slave, cwd=ROOT, env=env)
    os.close(slave)
    seen = b""
    first = None
    try:
        while b"loading the design" not in seen and time.monotonic() - t0 < 120:
            ready, _, _ = select.select([master], [], [], 0.05)
            if ready:
                chunk = os.read(master, 4096)
                if not chunk:
                    break
                first = first if first is not None else time.monotonic() - t0
                seen += chunk
        # the first thing on the terminal is the live progress line, before the design is even read
        assert b"loading the design" in seen, seen
        assert b"sample" not in seen and b"search" not in seen
        assert b"\x1b[" in seen  # drawn as a live line (rich), not as plain text
    finally:
        p.send_signal(signal.SIGINT)
        p.communicate(timeout=60)
        os.close(master)
    print(f"first progress output after {first:.2f} s")


def test_a_pipe_gets_plain_lines_without_control_characters(tmp_path):
    env = {**os.environ, "TERM": "xterm"}
    env.pop("NO_COLOR", None)
    r = subprocess.run([*_cmd(), "plan", str(LEFT), "-e", "E06", "--timeout", "6",
                        "--out", str(tmp_path / "a.json")], capture_output=True, text=True, cwd=ROOT, env=env, timeout=120)
    assert r.returncode in (0, 3, 11), r.stderr  # solved, stopped at the limit with a plan, or no plan yet
    assert "] loading the design" in r.stderr
    assert len(re.findall(r"^\[ *[0-9.]+ s\] ", r.stderr, flags=re.M)) >= 2, r.stderr
    assert not CONTROL.search(r.stderr) and not CONTROL.search(r.stdout), repr(r.stderr[:300])


def test_quiet_prints_only_the_result(tmp_path):
    r = subprocess.run([*_cmd(), "plan", str(LEFT), "-e", "E05", "-q"], capture_output=True, text=True, cwd=ROOT,
                       timeout=120)
    assert r.returncode == 0 and r.stderr == ""
    assert r.stdout.splitlines()[-1].startswith("; cost = ")
