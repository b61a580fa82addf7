"""What a Ctrl-C at start-up gives (not a test): SIGINT 0, 5, … 200 ms after spawning
``robarch plan fixtures/designs/CantiBoxLeft.json -e E06``.

    python3 bench/sigint_window.py [SCRIPT] [--tries N]

SCRIPT is the console script (default: ``robarch`` beside this Python). Each delay
is tried N times (default 2); a line per delay counts the outcomes:

* ``killed``: the signal ended the process before Python installed its own handler
  (no output; a shell shows exit 130);
* ``traceback``: Python's own traceback (interpreter start-up; with a robarch frame
  in it, ``ROBARCH-TRACEBACK``: a bug);
* ``130``: robarch's ``error: interrupted (SIGINT); nothing written``;
* anything else: the exit code and the last line of stderr.

The machine's load decides where the start-up ends; give ``uptime`` with the figures.
"""

from __future__ import annotations

import argparse
import collections
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).parents[1]
OWN = (str(ROOT / "cli"), str(ROOT / "robarch"))


def outcome(rc: int, err: str) -> str:
    if "Traceback" in err:
        frames = re.findall(r'File "([^"]+)", line \d+, in (\S+)', err)
        own = [f for f, fn in frames if f.startswith(OWN) and fn != "<module>"]
        return "ROBARCH-TRACEBACK" if own else "traceback"
    if rc == -signal.SIGINT:
        return "killed"
    if rc == 130 and "interrupted" in err:
        return "130"
    return f"exit {rc}: {err.strip().splitlines()[-1][:60] if err.strip() else ''}"


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("script", nargs="?", default=str(Path(sys.executable).parent / "robarch"))
    ap.add_argument("--tries", type=int, default=2)
    ap.add_argument("--until", type=int, default=200, help="last delay in ms")
    args = ap.parse_args()
    cmd = [args.script, "plan", "fixtures/designs/CantiBoxLeft.json", "-e", "E06", "--timeout", "5"]
    seen: dict[int, collections.Counter] = collections.defaultdict(collections.Counter)
    for _ in range(args.tries):
        for ms in range(0, args.until + 1, 5):
            p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                                 env={**os.environ, "NO_COLOR": "1"})
            t0 = time.perf_counter()
            while time.perf_counter() - t0 < ms / 1000:  # a busy wait: sleep() overshoots by ms under load
                pass
            p.send_signal(signal.SIGINT)
            _, err = p.communicate(timeout=120)
            seen[ms][outcome(p.returncode, err)] += 1
    with open("/proc/loadavg") as fh:
        load = " ".join(fh.read().split()[:3])
    print(f"{args.script}: {args.tries} tries per delay; load at end {load}")
    for ms in sorted(seen):
        print(f"{ms:4d} ms  " + ", ".join(f"{k} x{v}" for k, v in sorted(seen[ms].items())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
