"""Plan a corpus of generated designs as users do: the CLI, one fresh process per run (not a test).

    .venv/bin/python bench/corpus.py [--kinds wall,portal,tower,cell,frame] [--sizes 5,10,20,30]
        [--seeds 0,1] [--timeout 120] [--no-free] [--no-fixed] [--no-export] [--keep DIR] [--json]
        [--robarch 'CMD']

Designs come from robarch.design.synth (kind × size × seed), written to a temporary
folder (or ``--keep DIR``). For each design and configuration (E06 with the
design's fixed order; E06 ``--free-order``) it runs

    robarch plan DESIGN.json -e E06 [--free-order] --timeout T -o PLAN.json

and, for every solved plan, ``robarch export PLAN.json --format rapid -o DIR``
(the invariant: plan exit 0 ⇒ export exit 0). Each child's wall time, CPU time
(user + system) and peak resident memory come from ``os.wait4`` on that child
alone. Printed: one line per run, then per configuration the success rate,
the exit-code histogram, seconds per beam (median and worst over solved runs),
peak memory, the export invariant, and the machine load (``os.getloadavg``)
before and after. Exit status 0 (a benchmark, not a test).
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robarch.design.synth import KINDS, synthesize  # noqa: E402


def robarch_command() -> list[str]:
    """The ``robarch`` entry point of this interpreter's environment (as users run it)."""
    exe = Path(sys.executable).with_name("robarch")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "robarch_cli.main"]


def run_child(cmd: list[str], timeout: float) -> dict:
    """Run ``cmd``; wall and CPU seconds, peak RSS (MB) of that child, exit code, last stderr line."""
    t0 = time.perf_counter()
    with tempfile.TemporaryFile() as err:
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        deadline = t0 + timeout
        while True:
            pid, status, ru = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                proc.kill()
                pid, status, ru = os.wait4(proc.pid, 0)
                break
            time.sleep(0.02)
        proc.returncode = os.waitstatus_to_exitcode(status)
        wall = time.perf_counter() - t0
        err.seek(0)
        lines = [ln for ln in err.read().decode(errors="replace").splitlines() if ln.strip()]
    message = next((ln for ln in lines if ln.startswith("error:") or "no plan" in ln or "unsolvable" in ln),
                   lines[-1] if lines else "")
    return {"rc": proc.returncode, "wall_s": wall, "cpu_s": ru.ru_utime + ru.ru_stime,
            "rss_mb": ru.ru_maxrss / 1024.0, "message": message.strip()[:300]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kinds", default=",".join(KINDS))
    ap.add_argument("--sizes", default="5,10,20,30")
    ap.add_argument("--seeds", default="0,1")
    ap.add_argument("--timeout", type=float, default=120.0, help="robarch plan --timeout (s); the child is killed 30 s later")
    ap.add_argument("--no-free", action="store_true", help="fixed order only")
    ap.add_argument("--no-fixed", action="store_true", help="free order only")
    ap.add_argument("--no-export", action="store_true", help="skip the plan => export check")
    ap.add_argument("--keep", type=Path, help="write designs, plans and programs here (default: a temporary folder)")
    ap.add_argument("--json", action="store_true", help="also print every run as JSON")
    ap.add_argument("--robarch", help="the command that runs robarch (default: the robarch script beside this Python)")
    args = ap.parse_args()

    work = args.keep or Path(tempfile.mkdtemp(prefix="robarch-corpus-"))
    work.mkdir(parents=True, exist_ok=True)
    robarch = shlex.split(args.robarch) if args.robarch else robarch_command()
    designs = []
    for kind in args.kinds.split(","):
        for size in (int(s) for s in args.sizes.split(",")):
            for seed in (int(s) for s in args.seeds.split(",")):
                d = synthesize(kind, size, seed)
                for name, text in d.files().items():
                    (work / name).write_text(text)
                designs.append(d)
    configs = [c for c in (("fixed", []), ("free", ["--free-order"]))
               if not (c[0] == "free" and args.no_free) and not (c[0] == "fixed" and args.no_fixed)]
    load0 = os.getloadavg()
    print(f"# {len(designs)} designs in {work}; robarch = {' '.join(robarch)}; timeout {args.timeout:g} s; "
          f"load {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}; {os.cpu_count()} CPUs", flush=True)
    rows = []
    for d in designs:
        for label, extra in configs:
            plan = work / f"{d.name}.{label}.plan.json"
            cmd = [*robarch, "plan", str(work / f"{d.name}.json"), "-e", "E06", *extra,
                   "--timeout", f"{args.timeout:g}", "-o", str(plan)]
            r = run_child(cmd, args.timeout + 30.0)
            row = {"design": d.name, "kind": d.kind, "size": d.size, "seed": d.seed, "beams": d.beam_count,
                   "config": label, **r, "export_rc": None}
            if r["rc"] == 0 and not args.no_export:
                out = work / f"{d.name}.{label}.rapid"
                e = run_child([*robarch, "export", str(plan), "--format", "rapid", "-o", str(out)], 600.0)
                row["export_rc"], row["export_s"] = e["rc"], e["wall_s"]
                if e["rc"] != 0:
                    row["export_message"] = e["message"]
                if not args.keep:
                    shutil.rmtree(out, ignore_errors=True)
            rows.append(row)
            print(f"{d.name:26s} {d.beam_count:4d} beams {label:5s} exit {r['rc']:3d} {r['wall_s']:7.2f} s "
                  f"(cpu {r['cpu_s']:6.2f} s, {r['wall_s'] / d.beam_count:5.2f} s/beam) {r['rss_mb']:6.0f} MB"
                  + (f"  export exit {row['export_rc']}" if row["export_rc"] is not None else "")
                  + ("" if r["rc"] == 0 else f"  | {r['message']}")
                  + (f"  | export: {row.get('export_message')}" if row.get("export_message") else ""), flush=True)
    load1 = os.getloadavg()
    print()
    print("| config | designs | solved | within the timeout | exit codes | s/beam median (max) | peak MB | export exit 0 |")
    print("| --- | ---: | ---: | ---: | --- | --- | ---: | ---: |")
    for label, _ in configs:
        rs = [r for r in rows if r["config"] == label]
        ok = [r for r in rs if r["rc"] == 0]
        hist = ", ".join(f"{k}: {v}" for k, v in sorted(Counter(r["rc"] for r in rs).items()))
        spb = [r["wall_s"] / r["beams"] for r in ok]
        exp = [r for r in ok if r["export_rc"] is not None]
        exp_ok = sum(1 for r in exp if r["export_rc"] == 0)
        within = sum(1 for r in ok if r["wall_s"] <= args.timeout)
        print(f"| E06 {label} | {len(rs)} | {len(ok)} ({100.0 * len(ok) / max(1, len(rs)):.0f} %) | {within} | {hist} | "
              + (f"{statistics.median(spb):.2f} ({max(spb):.2f})" if spb else "-")
              + f" | {max((r['rss_mb'] for r in rs), default=0):.0f} | "
              + (f"{exp_ok}/{len(exp)}" if exp else "-") + " |")
    print(f"\nload average before {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}, after {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")
    fails = [r for r in rows if r["rc"] != 0 or (r["export_rc"] not in (None, 0))]
    if fails:
        print("\nfailures (kind, size, seed, beams, config, exit, message):")
        for r in fails:
            msg = r["message"] if r["rc"] != 0 else f"export exit {r['export_rc']}: {r.get('export_message', '')}"
            print(f"- {r['kind']} {r['size']} seed {r['seed']} ({r['beams']} beams) {r['config']}: exit {r['rc']}: {msg}")
    if args.json:
        print(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
