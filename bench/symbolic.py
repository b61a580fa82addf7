"""Benchmark: robarch's symbolic planner against Fast Downward, same files, same run.

Not a test. For each box and experiment (E01, E02, E03, E05) it writes the
generated PDDL to a temporary folder and runs, end to end as subprocesses
(so parsing, translation and interpreter start-up count for both):

* ``robarch plan D P`` (default configuration), ``--anytime --timeout A``, and
  the same with ``--costs`` (the box's measured durations) on E05;
* Fast Downward ``lama-first`` and ``eager_wastar([ff], preferred=[ff], w=2)``.

It prints wall time, plan length, gripper and clamp action counts, the cost
in minutes under the box's measured durations, and robarch/FD time ratios.

Before timing it byte-compiles robarch's own modules (``robarch/``, ``cli/``)
into their ``__pycache__`` folders, as ``pip install`` does for an installed
package and did for FD's Python translator: in an editable checkout under
``PYTHONDONTWRITEBYTECODE=1`` Python would otherwise compile robarch's
sources again on every run (about 45 ms of each run here).
``--no-precompile`` measures without it.

    .venv/bin/python bench/symbolic.py [--boxes Left,Mid,Right] [--experiments E01,E02,E03,E05]
        [--fd-timeout 120] [--anytime 30] [--markdown] [--no-precompile]
        [--repeat N] [--skip-wastar]
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robarch.plans import read_sas_plan  # noqa: E402

PY = sys.executable


def fd_driver() -> Path | None:
    try:
        import up_fast_downward
    except ImportError:
        return None
    p = Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"
    return p if p.exists() else None


def generated_files(box: str, experiment: str, out: Path) -> tuple[Path, Path, str] | None:
    """Domain and problem for (box, experiment) and where they came from."""
    design_path = ROOT / "fixtures" / "designs" / f"CantiBox{box}.json"
    if design_path.exists():
        from robarch.design import load_design
        from robarch.generate import generate

        design = load_design(design_path)
        origin = "generated"
        files = generate(design, experiment)
        d, p = out / "domain.pddl", out / "problem.pddl"
        d.write_text(files.domain)
        p.write_text(files.problem)
        return d, p, origin
    if experiment == "E05":
        data = ROOT / "tests" / "pddl" / "data"
        return data / "clamps_domain.pddl", data / f"cantibox_{box.lower()}_e05.pddl", "tests/pddl/data"
    return None


def durations(box: str) -> dict[str, float] | None:
    f = ROOT / "fixtures" / "durations" / f"CantiBox{box}.json"
    if not f.exists():
        return None
    data = json.loads(f.read_text())
    return data.get("durations_s", data)


def summarise(plan_text: str | None, costs) -> dict:
    if plan_text is None:
        return {"length": None, "gripper": None, "clamp": None, "minutes": None}
    plan = read_sas_plan(plan_text)
    c = plan.counts()
    minutes = sum(costs.get(a.name, 0.0) for a in plan.actions) / 60 if costs else None
    return {"length": len(plan), "gripper": c["gripper"], "clamp": c["clamp"], "minutes": minutes}


def run(cmd: list[str], timeout: float, cwd: Path) -> tuple[float, int | None]:
    """Wall time and exit code (None: timed out). On a timeout the whole
    process group is killed: FD's driver would otherwise leave its search
    binary running, loading the machine for every later measurement."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    # a blocking wait with a timer that kills the group: Popen.wait(timeout=...)
    # polls with sleeps of up to 50 ms, which rounded every wall time up to
    # the next poll (0.11, 0.16, 0.21 s ...)
    fired = threading.Event()

    def kill() -> None:
        fired.set()
        os.killpg(proc.pid, signal.SIGKILL)

    timer = threading.Timer(timeout, kill)
    timer.start()
    rc = proc.wait()
    wall = time.perf_counter() - t0
    timer.cancel()
    return wall, (None if fired.is_set() else rc)


def robarch(d: Path, p: Path, work: Path, extra: list[str], timeout: float) -> tuple[float, str | None]:
    out = work / "robarch.plan"
    out.unlink(missing_ok=True)
    wall, rc = run([PY, "-c", "from cli.main import main; main()", "plan", str(d), str(p), "--out", str(out), *extra], timeout, ROOT)
    return wall, (out.read_text() if rc == 0 and out.exists() else None)


def fast_downward(d: Path, p: Path, work: Path, config: str, timeout: float) -> tuple[float, str | None]:
    driver = fd_driver()
    plan = work / "sas_plan"
    plan.unlink(missing_ok=True)
    if config == "lama-first":
        args = ["--alias", "lama-first"]
        cmd = [PY, str(driver), *args, "--plan-file", str(plan), str(d), str(p)]
    else:
        cmd = [PY, str(driver), "--plan-file", str(plan), str(d), str(p),
               "--evaluator", "h=ff()", "--search", "eager_wastar([h],preferred=[h],w=2)"]
    wall, rc = run(cmd, timeout, work)
    return wall, (plan.read_text() if rc == 0 and plan.exists() else None)


def precompile() -> None:
    """Write the byte code of robarch's modules (what ``pip install`` does)."""
    import compileall

    for folder in ("robarch", "cli"):
        compileall.compile_dir(str(ROOT / folder), quiet=1)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--boxes", default="Left,Mid,Right")
    ap.add_argument("--experiments", default="E01,E02,E03,E05")
    ap.add_argument("--fd-timeout", type=float, default=120.0)
    ap.add_argument("--anytime", type=float, default=30.0, help="anytime budget in seconds (0: skip)")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--repeat", type=int, default=1,
                    help="run robarch default and FD lama-first this many times, alternating; report the fastest")
    ap.add_argument("--skip-wastar", action="store_true", help="do not run FD wA*(2, FF)")
    ap.add_argument("--no-precompile", action="store_true",
                    help="do not byte-compile robarch first (each run then compiles its sources)")
    args = ap.parse_args(argv)
    if not args.no_precompile:
        precompile()
    if fd_driver() is None:
        print("Fast Downward (up-fast-downward) is not installed", file=sys.stderr)
    rows = []
    for box in args.boxes.split(","):
        costs = durations(box)
        for exp in args.experiments.split(","):
            with tempfile.TemporaryDirectory() as tmp:
                work = Path(tmp)
                files = generated_files(box, exp, work)
                if files is None:
                    print(f"{box} {exp}: no design fixture, skipped", file=sys.stderr)
                    continue
                d, p, origin = files
                results = []
                # the quick configurations run --repeat times, alternating, and
                # keep the fastest run (the plans are deterministic)
                walls = {"robarch": [], "lama": []}
                for _ in range(args.repeat):
                    wall, text = robarch(d, p, work, [], args.fd_timeout)
                    walls["robarch"].append(wall)
                    if fd_driver() is not None and args.repeat > 1:
                        walls["lama"].append(fast_downward(d, p, work, "lama-first", args.fd_timeout))
                results.append(("robarch default", min(walls["robarch"]), text))
                if exp == "E05" and args.anytime > 0:
                    wall, text = robarch(d, p, work, ["--anytime", "--timeout", str(args.anytime)], args.anytime + 30)
                    results.append((f"robarch anytime {args.anytime:g}s", wall, text))
                    cost_file = ROOT / "fixtures" / "durations" / f"CantiBox{box}.json"
                    if cost_file.exists():
                        wall, text = robarch(d, p, work, ["--anytime", "--timeout", str(args.anytime), "--costs", str(cost_file)],
                                             args.anytime + 30)
                        results.append((f"robarch anytime {args.anytime:g}s, durations", wall, text))
                if fd_driver() is not None:
                    for cfg in ("lama-first", "wastar2-ff"):
                        if cfg == "lama-first" and walls["lama"]:
                            solved = [w for w, t in walls["lama"] if t is not None]
                            text = walls["lama"][-1][1]
                            results.append((f"FD {cfg}", min(solved) if solved else walls["lama"][-1][0], text))
                            continue
                        if cfg == "wastar2-ff" and args.skip_wastar:
                            continue
                        wall, text = fast_downward(d, p, work, cfg, args.fd_timeout)
                        results.append((f"FD {cfg}", wall, text))
                fd_lama = next((w for n, w, t in results if n == "FD lama-first" and t is not None), None)
                for name, wall, text in results:
                    s = summarise(text, costs)
                    ratio = wall / fd_lama if fd_lama and name.startswith("robarch") else None
                    rows.append({"box": box, "experiment": exp, "planner": name, "wall_s": wall, "solved": text is not None,
                                 "ratio_vs_lama_first": ratio, "source": origin, **s})
                    print(_fmt(rows[-1]), flush=True)
    if args.markdown:
        print()
        print("| box | exp | planner | wall (s) | length | gripper | clamp | cost (min) | robarch/FD lama-first |")
        print("| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
        for r in rows:
            print("| " + " | ".join([r["box"], r["experiment"], r["planner"], f"{r['wall_s']:.2f}" + ("" if r["solved"] else " (no plan)"),
                                     _n(r["length"]), _n(r["gripper"]), _n(r["clamp"]),
                                     "" if r["minutes"] is None else f"{r['minutes']:.1f}",
                                     "" if r["ratio_vs_lama_first"] is None else f"{r['ratio_vs_lama_first']:.2f}"]) + " |")
    return 0


def _n(x) -> str:
    return "" if x is None else str(x)


def _fmt(r) -> str:
    ratio = "" if r["ratio_vs_lama_first"] is None else f" ratio {r['ratio_vs_lama_first']:.2f}"
    minutes = "" if r["minutes"] is None else f" {r['minutes']:.1f} min"
    return (f"{r['box']:5} {r['experiment']} {r['planner']:22} {r['wall_s']:7.2f} s"
            f"{'' if r['solved'] else ' (no plan)'} len {_n(r['length']):>4} gripper {_n(r['gripper']):>3} clamp {_n(r['clamp']):>3}{minutes}{ratio}")


if __name__ == "__main__":
    os.environ.setdefault("NO_COLOR", "1")
    raise SystemExit(main())
