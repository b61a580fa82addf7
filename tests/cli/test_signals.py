"""SIGINT and SIGTERM on real processes (the installed console script, as users run it).

* a signal while a plan is in hand: that plan is on disk, replays on its design, the
  document says ``stopped_early`` and the exit code is 3;
* a signal before any plan: nothing written, exit 130 (143 for SIGTERM);
* at start-up (from the moment robarch's handler is installed): never a traceback.

The tests wait for events (the handler installed, the plan file replaced), not for
wall-clock times, so they hold on a loaded machine.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from tests.cli.console import console_script

from robarch.baseline.validation import replay_on_design
from robarch.design import load_design
from robarch.plans import read_plan

ROOT = Path(__file__).parents[2]
LEFT = ROOT / "fixtures" / "designs" / "CantiBoxLeft.json"
DURATIONS = ROOT / "fixtures" / "durations" / "CantiBoxLeft.json"

pytestmark = pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs /proc to see signal handlers")


def robarch(*args: str, **kw) -> subprocess.Popen:
    env = {**os.environ, "NO_COLOR": "1"}
    return subprocess.Popen([*console_script(), *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT, env=env,
                            **kw)


def handler_installed(p: subprocess.Popen, timeout: float = 60.0) -> None:
    """Wait until the process catches SIGTERM: robarch's handler is in place (Python's own leaves SIGTERM alone)."""
    bit = 1 << (signal.SIGTERM - 1)
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            status = Path(f"/proc/{p.pid}/status").read_text()
        except FileNotFoundError:
            break
        caught = int(next(line for line in status.splitlines() if line.startswith("SigCgt:")).split()[1], 16)
        if caught & bit:
            return
        time.sleep(0.002)
    raise AssertionError("robarch never installed its signal handler")


def wait_for(path: Path, p: subprocess.Popen, timeout: float = 240.0, *, changes: int = 1) -> None:
    """Wait until ``path`` has been written ``changes`` times (new inode each atomic replace)."""
    seen: set[int] = set()
    end = time.monotonic() + timeout
    while time.monotonic() < end and p.poll() is None:
        try:
            seen.add(path.stat().st_ino)
        except FileNotFoundError:
            pass
        if len(seen) >= changes:
            return
        time.sleep(0.01)
    raise AssertionError(f"{path} not written {changes} time(s) (exit {p.poll()})")


def finish(p: subprocess.Popen, timeout: float = 120.0) -> tuple[int, str, str]:
    out, err = p.communicate(timeout=timeout)
    return p.returncode, out, err


def assert_best_plan_kept(path: Path, rc: int, err: str, signame: str) -> None:
    assert rc == 3, err
    assert "Traceback" not in err
    doc = read_plan(path)
    assert doc.status == "stopped_early" and doc.stopped == signame
    data = json.loads(path.read_text())
    assert data["stopped"] == signame
    replay_on_design(doc.plan, load_design(doc.design_file), doc.experiment, plan_source=str(path),
                     free_order=doc.free_order)


def e06_interrupted(out: Path, after: float) -> tuple[int, str]:
    """``plan CantiBoxLeft -e E06 --out OUT``, SIGINT ``after`` s once robarch's handler is in place."""
    p = robarch("plan", str(LEFT), "-e", "E06", "--out", str(out))
    handler_installed(p)
    time.sleep(after)
    p.send_signal(signal.SIGINT)
    rc, _, err = finish(p)
    return rc, err


@pytest.mark.parametrize("after", [0.0, 0.05, 0.3])
def test_sigint_at_start_up_ends_with_130_and_no_traceback(tmp_path, after):
    out = tmp_path / "e06.json"
    rc, err = e06_interrupted(out, after)
    assert rc == 130, err
    assert "Traceback" not in err and "interrupted" in err
    assert not out.exists() and list(tmp_path.iterdir()) == []


#: robarch's own files: a traceback through any of them (beyond the two module bodies that run
#: before the handler can exist) is robarch's fault; one that stops in the interpreter's start-up
#: (site, the console script's own import line) is outside robarch's reach (docs/cli.md)
OWN = (str(ROOT / "cli"), str(ROOT / "robarch"))
BEFORE_HANDLER = {(str(ROOT / "cli" / "__init__.py"), "<module>"), (str(ROOT / "cli" / "entry.py"), "<module>")}


def robarch_frames(err: str) -> list[tuple[str, str]]:
    import re

    frames = re.findall(r'File "([^"]+)", line \d+, in (\S+)', err)
    return [(f, fn) for f, fn in frames if f.startswith(OWN) and (f, fn) not in BEFORE_HANDLER]


@pytest.mark.slow
def test_sigint_from_spawn_never_a_traceback_through_robarch(tmp_path):
    """SIGINT 0, 5, 10 … 200 ms after the console script is spawned (no waiting for the handler).

    Accepted: exit 130 with robarch's message, or a process that Python's start-up ended
    (killed by SIGINT, or Python's traceback with no robarch frame: the interpreter had not
    reached robarch's first line). Never a traceback through robarch's code, never another
    exit code. Which of the two a delay gives depends on the machine's load, so no delay is
    tied to an outcome. Rarely Python's own start-up swallows the KeyboardInterrupt ("Failed
    checking if argv[0] is an import path entry", then runs on): ``--timeout 2`` ends such a
    run soon, before any plan."""
    seen = {"130": 0, "start-up": 0}
    for ms in range(0, 205, 5):
        p = robarch("plan", str(LEFT), "-e", "E06", "--timeout", "2", "--out", str(tmp_path / "x.json"))
        time.sleep(ms / 1000)
        p.send_signal(signal.SIGINT)
        rc, _, err = finish(p)
        assert robarch_frames(err) == [], f"{ms} ms: {err}"
        if rc == 130 and "Traceback" not in err:
            assert "error: interrupted (SIGINT); nothing written" in err, err
            seen["130"] += 1
        elif rc == 11 and "time limit reached" in err:
            # the rare start-up that swallowed the signal before robarch's handler existed (see the
            # docstring): it ran on as if never interrupted and --timeout ended it, with no plan
            seen["start-up"] += 1
        else:  # the interpreter's own start-up: killed by the signal, or its traceback
            assert rc in (-signal.SIGINT, 1) or "Traceback" in err, f"{ms} ms: exit {rc}: {err}"
            seen["start-up"] += 1
        assert not (tmp_path / "x.json").exists()


def _run_entry(argv):
    """``entry.run`` in process; the signal handlers it installs are put back afterwards."""
    from robarch_cli import entry

    handlers = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    try:
        entry.run(argv)
    finally:
        signal.signal(signal.SIGINT, handlers[0])
        signal.signal(signal.SIGTERM, handlers[1])


@pytest.mark.parametrize("wrapped", [RuntimeError, ImportError])
def test_an_interrupt_python_wrapped_in_another_error_is_the_interruption(monkeypatch, stop_reset, capsys, wrapped):
    """Found by the spawn test above on a fresh clone: SIGINT during a subcommand module's import, inside a
    dataclass's ``__set_name__``, reached ``entry.run`` as ``RuntimeError`` (a traceback). An error after
    a recorded signal is that signal's interruption: exit 130 and one line."""
    from robarch_cli import interrupt
    from robarch_cli import main as cli_main

    def import_interrupted(**kwargs):
        try:
            interrupt.STOP._handle(signal.SIGINT, None)
        except KeyboardInterrupt as exc:
            raise wrapped("Error calling __set_name__") from exc

    interrupt.STOP.signum, interrupt.STOP._defer = None, 0  # an earlier in-process run may have committed
    monkeypatch.setattr(cli_main.main, "main", import_interrupted)
    with pytest.raises(SystemExit) as info:
        _run_entry(["plan", "x"])
    assert info.value.code == 130
    assert capsys.readouterr().err == "error: interrupted (SIGINT); nothing written\n"


def test_an_error_without_a_signal_is_not_an_interruption(monkeypatch, stop_reset):
    from robarch_cli import main as cli_main

    def broken(**kwargs):
        raise RuntimeError("a bug")

    from robarch_cli import interrupt

    interrupt.STOP.signum, interrupt.STOP._defer = None, 0
    monkeypatch.setattr(cli_main.main, "main", broken)
    with pytest.raises(RuntimeError, match="a bug"):
        _run_entry(["plan", "x"])


@pytest.mark.slow
@pytest.mark.parametrize("after", [0.8, 1.2, 1.6])
def test_sigint_during_the_heavy_imports_is_not_lost(tmp_path, after):
    """trimesh swallows KeyboardInterrupt around its imports; the run still stops."""
    out = tmp_path / "e06.json"
    rc, err = e06_interrupted(out, after)
    if rc == 3:  # the machine was fast: a plan was already certified
        assert_best_plan_kept(out, rc, err, "SIGINT")
    else:
        assert rc == 130, err
        assert "Traceback" not in err and not out.exists()


def test_sigterm_before_any_plan_is_143(tmp_path):
    out = tmp_path / "e06.json"
    p = robarch("plan", str(LEFT), "-e", "E06", "--out", str(out))
    handler_installed(p)
    p.send_signal(signal.SIGTERM)
    rc, _, err = finish(p)
    assert rc == 143 and "SIGTERM" in err and not out.exists()


def test_generate_interrupted_leaves_no_folder(tmp_path):
    for after in (0.0, 0.1):
        out = tmp_path / f"pddl{after}"
        p = robarch("generate", str(LEFT), "--out", str(out))
        handler_installed(p)
        time.sleep(after)
        p.send_signal(signal.SIGINT)
        rc, _, err = finish(p)
        assert "Traceback" not in err
        if rc == 0:  # finished before the signal mattered: complete
            assert sorted(x.name for x in out.iterdir()) == ["E01", "E02", "E03", "E04", "E05", "E06"]
        else:
            assert rc == 130 and not out.exists()
        assert not [x for x in tmp_path.iterdir() if x.name.startswith(".")]  # no staging folder left


@pytest.mark.slow
@pytest.mark.parametrize("signame,changes,extra", [
    ("SIGINT", 1, 0.0),     # at the first plan
    ("SIGINT", 1, 2.0),     # during the improvement
    ("SIGTERM", 1, 1.0),
])
def test_anytime_keeps_the_best_plan(tmp_path, signame, changes, extra):
    out = tmp_path / "any.json"
    p = robarch("plan", str(LEFT), "-e", "E05", "--anytime", "--timeout", "120", "--out", str(out))
    wait_for(out, p, changes=changes)
    time.sleep(extra)
    p.send_signal(getattr(signal, signame))
    rc, _, err = finish(p)
    assert_best_plan_kept(out, rc, err, signame)


@pytest.mark.slow
def test_anytime_sas_plan_output_is_kept(tmp_path):
    out = tmp_path / "any.plan"
    p = robarch("plan", str(LEFT), "-e", "E05", "--anytime", "--timeout", "120", "--out", str(out))
    wait_for(out, p)
    p.send_signal(signal.SIGINT)
    rc, stdout, err = finish(p)
    assert rc == 3 and "stopped early (SIGINT)" in stdout + err
    from robarch.plans import read_plan as read

    replay_on_design(read(out).plan, load_design(LEFT), "E05", plan_source=str(out))


@pytest.mark.slow
@pytest.mark.parametrize("extra", [0.0, 3.0])
def test_e06_free_order_keeps_the_best_certified_plan(tmp_path, extra):
    out = tmp_path / "free.json"
    p = robarch("plan", str(LEFT), "-e", "E06", "--free-order", "--costs", str(DURATIONS), "--out", str(out))
    wait_for(out, p, timeout=400)
    time.sleep(extra)
    p.send_signal(signal.SIGINT)
    rc, _, err = finish(p, timeout=300)
    if rc == 0:  # the run ended between the plan and the signal
        assert read_plan(out).status == "solved"
        return
    assert_best_plan_kept(out, rc, err, "SIGINT")
    doc = read_plan(out)
    assert doc.free_order and doc.experiment == "E06" and doc.certificate and doc.trajectories
