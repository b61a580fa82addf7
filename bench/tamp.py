"""Benchmark of the TAMP loop on the CantiBox boxes (not a test).

    .venv/bin/python bench/tamp.py [--boxes Left,Mid,Right] [--timeout 60] [--json] [--no-reuse] [--no-free]

Per box and configuration (E04; E06 fixed order; E06 free order with the
box's measured durations as costs): wall time of plan_tamp and the CPU time
of the process over it (less affected by other jobs on the shared cores) (robot model
loaded once per box, outside the timing; the free-order run takes the
fixed-order run's motions and test results, ``plan_tamp(reuse=...)``: same
seed and sampler scenes, so the same motions; ``--no-reuse`` samples them
again), levels, sampler calls, collision
tests, searches, improved plans accepted, seconds per phase, plan counts
(assemble / gripper / clamp) and robot minutes priced with
fixtures/durations/<box>.json, next to the paper's Table 3 and its E06
figures, and as a ratio to the flowchart baseline (robarch.baseline) priced
with the same durations in the same run.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robarch.baseline.flowchart import flowchart_plan  # noqa: E402
from robarch.design import load_design  # noqa: E402
from robarch.geometry import Workcell  # noqa: E402
from robarch.search.costs import load_costs  # noqa: E402
from robarch.tamp import plan_tamp  # noqa: E402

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
    ap.add_argument("--no-reuse", action="store_true",
                    help="free order samples and tests anew instead of taking the fixed-order run's motions")
    ap.add_argument("--no-free", action="store_true", help="E04 and E06 fixed order only (quicker)")
    args = ap.parse_args()
    rows = []
    for box in args.boxes.split(","):
        name = f"CantiBox{box}"
        design = load_design(ROOT / "fixtures" / "designs" / f"{name}.json")
        durations = load_costs(ROOT / "fixtures" / "durations" / f"{name}.json")
        cell = Workcell.from_design(design)
        flow = minutes(flowchart_plan(design), durations)
        reuse: dict | None = None if args.no_reuse else {}
        configs = (("E04", "E04", False, None), ("E06 fixed", "E06", False, None), ("E06 free+dur", "E06", True, durations))
        for label, exp, free, costs in configs[:2] if args.no_free else configs:
            t, cpu = time.perf_counter(), time.process_time()
            r = plan_tamp(design, exp, rng=np.random.default_rng(args.seed), free_order=free, costs=costs,
                          timeout=args.timeout, cell=cell, reuse=reuse)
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
    for cfg in ("E06 fixed", "E06 free+dur"):
        tot = [x["minutes"] for x in rows if x["config"] == cfg]
        if tot and all(m is not None for m in tot):
            flow = sum(x["flowchart_min"] for x in rows if x["config"] == cfg)
            print(f"{cfg}: {sum(tot):.1f} min over {len(tot)} boxes (paper E06: 1441.1 min over three; "
                  f"flowchart baseline {flow:.1f} min, ratio {sum(tot) / flow:.3f})")
    if args.json:
        print(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
