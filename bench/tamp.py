"""Benchmark of the TAMP loop on the CantiBox boxes (not a test).

    .venv/bin/python bench/tamp.py [--boxes Left,Mid,Right] [--timeout 60] [--json] [--reuse] [--no-free]
        [--no-cli] [--no-inprocess] [--robarch 'CMD']

Two measurements per box and configuration (E04; E06 fixed order; E06 free
order with the box's measured durations as costs):

* **end to end, as users run it**: ``robarch plan fixtures/designs/<box>.json
  -e E06 [--free-order] --costs fixtures/durations/<box>.json --timeout T -o
  PLAN.json`` in a fresh process; wall time, CPU time (user + system) and peak
  RSS of that child alone (``os.wait4``), exit code. This includes interpreter
  start-up, imports, reading the design, building the robot model and writing
  the plan.
* **in process**: ``load_design`` + ``Workcell.from_design`` + ``plan_tamp``
  timed together in this process (imports already done), with the CPU time of
  the process over it. Every configuration samples its motions afresh;
  ``--reuse`` lets the free-order run take the fixed-order run's motions and
  test results (``plan_tamp(reuse=...)``: same seed and sampler scenes, so the
  same motions) as the loop allows, which is not how a user's second command runs.

The machine load (``os.getloadavg``) is printed before and after. In process,
per run: levels, sampler calls, collision
tests, searches, improved plans accepted, seconds per phase, plan counts
(assemble / gripper / clamp) and robot minutes priced with
fixtures/durations/<box>.json, next to the paper's Table 3 and its E06
figures, and as a ratio to the flowchart baseline (robarch.baseline) priced
with the same durations in the same run.
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from robarch.baseline.flowchart import flowchart_plan  # noqa: E402
from robarch.design import load_design  # noqa: E402
from robarch.geometry import Workcell  # noqa: E402
from robarch.search.costs import load_costs  # noqa: E402
from robarch.tamp import plan_tamp  # noqa: E402

from corpus import robarch_command, run_child  # noqa: E402  (bench/corpus.py)

PAPER = {  # Table 3: gripper, clamp counts; E06 minutes from the counts (reference/README.md)
    "E04": {"CantiBoxLeft": (4, 0), "CantiBoxMid": (8, 0), "CantiBoxRight": (4, 0)},
    "E06": {"CantiBoxLeft": (34, 56), "CantiBoxMid": (38, 56), "CantiBoxRight": (32, 56)},
}
PAPER_E06_MIN = {"CantiBoxLeft": 465.4, "CantiBoxMid": 494.8, "CantiBoxRight": 480.9}


def minutes(plan, durations) -> float:
    return sum(durations.get(a.name, 0.0) for a in plan.actions) / 60.0


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--boxes", default="Left,Mid,Right")
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--reuse", action="store_true",
                    help="in process: free order takes the fixed-order run's motions and tests (one cell per box)")
    ap.add_argument("--no-free", action="store_true", help="E04 and E06 fixed order only (quicker)")
    ap.add_argument("--no-cli", action="store_true", help="skip the end-to-end CLI runs")
    ap.add_argument("--no-inprocess", action="store_true", help="only the end-to-end CLI runs")
    ap.add_argument("--robarch", help="the command that runs robarch (default: the robarch script beside this Python)")
    args = ap.parse_args()
    robarch = shlex.split(args.robarch) if args.robarch else robarch_command()
    load0 = os.getloadavg()
    print(f"# load {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}; {os.cpu_count()} CPUs; seed {args.seed}; timeout {args.timeout:g} s", flush=True)
    configs = (("E04", "E04", False), ("E06 fixed", "E06", False), ("E06 free+dur", "E06", True))
    configs = configs[:2] if args.no_free else configs
    cli_rows = []
    if not args.no_cli:
        tmp = Path(tempfile.mkdtemp(prefix="robarch-bench-"))
        for box in args.boxes.split(","):
            name = f"CantiBox{box}"
            for label, exp, free in configs:
                cmd = [*robarch, "plan", str(ROOT / "fixtures" / "designs" / f"{name}.json"), "-e", exp,
                       *(["--free-order", "--costs", str(ROOT / "fixtures" / "durations" / f"{name}.json")] if free else []),
                       "--seed", str(args.seed), "--timeout", f"{args.timeout:g}", "-o", str(tmp / f"{name}-{exp}-{free}.json")]
                r = run_child(cmd, args.timeout + 30.0)
                cli_rows.append({"box": name, "config": label, "command": " ".join(cmd[len(robarch):]), **r})
                print(f"CLI {name:14s} {label:13s} exit {r['rc']:3d}  wall {r['wall_s']:7.2f} s  cpu {r['cpu_s']:7.2f} s  "
                      f"peak {r['rss_mb']:5.0f} MB" + ("" if r["rc"] == 0 else f"  | {r['message']}"), flush=True)
    rows = []
    for box in [] if args.no_inprocess else args.boxes.split(","):
        name = f"CantiBox{box}"
        durations = load_costs(ROOT / "fixtures" / "durations" / f"{name}.json")
        flow = minutes(flowchart_plan(load_design(ROOT / "fixtures" / "designs" / f"{name}.json")), durations)
        reuse: dict | None = {} if args.reuse else None
        shared_cell = None
        for label, exp, free in configs:
            costs = durations if free else None
            t, cpu = time.perf_counter(), time.process_time()
            design = load_design(ROOT / "fixtures" / "designs" / f"{name}.json")
            if shared_cell is None or not args.reuse:
                shared_cell = Workcell.from_design(design)
            r = plan_tamp(design, exp, rng=np.random.default_rng(args.seed), free_order=free, costs=costs,
                          timeout=args.timeout, cell=shared_cell, reuse=reuse)
            wall, cpu = time.perf_counter() - t, time.process_time() - cpu
            s = r.statistics
            c = r.plan.counts() if r.plan else {}
            rows.append({
                "box": name, "config": label, "status": r.status.value, "time_s": round(wall, 2), "cpu_s": round(cpu, 2), "levels": s.levels,
                "sampler_calls": s.sampler_calls, "collision_tests": s.collision_tests, "collisions": s.collisions_found,
                "searches": s.searches, "assemble": c.get("assemble"), "gripper": c.get("gripper"), "clamp": c.get("clamp"),
                "paper_gripper_clamp": PAPER[exp][name],
                "minutes": round(minutes(r.plan, durations), 1) if r.plan else None,
                "paper_e06_min": PAPER_E06_MIN[name] if exp == "E06" else None,
                "flowchart_min": round(flow, 1), "improvements": s.improvements,
                "phases_s": {k: round(v, 2) for k, v in s.times},
                "diagnosis": r.diagnosis.text if r.diagnosis else None,
            })
            print(f"{name:14s} {label:13s} {r.status.value:33s} {wall:7.2f} s (cpu {cpu:6.2f} s)  levels {s.levels}  sampler calls {s.sampler_calls:4d}  "
                  f"tests {s.collision_tests:4d} ({s.collisions_found} hits)  searches {s.searches:3d}  "
                  f"counts {c.get('assemble')}/{c.get('gripper')}/{c.get('clamp')} (paper g/c {PAPER[exp][name]})  "
                  f"minutes {rows[-1]['minutes']}"
                  + (f" ({rows[-1]['minutes'] / flow:.3f} x flowchart {flow:.1f})" if r.plan and exp == "E06" else "")
                  + f"  improved {s.improvements}", flush=True)
            print("    phases: " + ", ".join(f"{k} {v:.2f}" for k, v in s.times), flush=True)
            if r.diagnosis:
                print("    " + r.diagnosis.text[:400], flush=True)
    if cli_rows:
        print("\n| box | config | exit | CLI wall s | CLI cpu s | peak MB | in-process wall s | in-process cpu s |")
        print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
        for c in cli_rows:
            ip = next((x for x in rows if x["box"] == c["box"] and x["config"] == c["config"]), None)
            print(f"| {c['box']} | {c['config']} | {c['rc']} | {c['wall_s']:.2f} | {c['cpu_s']:.2f} | {c['rss_mb']:.0f} | "
                  + (f"{ip['time_s']:.2f} | {ip['cpu_s']:.2f} |" if ip else "- | - |"))
    load1 = os.getloadavg()
    print(f"load average before {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}, after {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")
    for cfg in ("E06 fixed", "E06 free+dur"):
        tot = [x["minutes"] for x in rows if x["config"] == cfg]
        if tot and all(m is not None for m in tot):
            flow = sum(x["flowchart_min"] for x in rows if x["config"] == cfg)
            print(f"{cfg}: {sum(tot):.1f} min over {len(tot)} boxes (paper E06: 1441.1 min over three; "
                  f"flowchart baseline {flow:.1f} min, ratio {sum(tot) / flow:.3f})")
    if args.json:
        print(json.dumps({"cli": cli_rows, "in_process": rows}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
