"""Benchmark of batch runs (not a test).

    .venv/bin/python bench/batch.py [--seeds 10] [--boxes Left,Mid,Right] [--experiment E06]
                                    [--overhead-tasks 500] [--overhead-only] [--no-dask] [--json]

1. Throughput and parallel efficiency: ``robarch plan CantiBox{Left,Mid,Right}.json
   -e E06 --seeds 0-(N-1) --out DIR --jobs J`` as a fresh process (as users run it),
   J = 1 and 2, each into a new folder. Efficiency at 2 workers = T1 / (2 T2) on wall
   time; the CPU seconds of all the batch's processes are given beside it, since the
   machine is shared (load averages before and after each run are printed). The two
   batches' documents are compared apart from times.
2. The same runs through a bare ``concurrent.futures.ProcessPoolExecutor`` with 2
   workers calling the same runner (``robarch_cli.batch.run_plan``) and writing nothing: the
   engine's cost per real run (hashing, records, atomic documents).
3. Scheduler overhead per task on a no-op runner (``--overhead-tasks`` tasks): the
   engine on the local pool vs the bare pool; the engine on a dask LocalCluster (2
   worker processes, 1 thread each) vs bare ``client.map`` + ``gather`` on it.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import json
import multiprocessing
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robarch_cli.batch import _robarch_argv, run_plan  # noqa: E402
from robarch.batch import Batch, DaskBackend, LocalBackend, RunOutcome, build_specs  # noqa: E402


def noop_runner(spec) -> RunOutcome:
    """A run that plans nothing: a small document, at once."""
    doc = json.dumps({"format": "robarch.plan/1", "design": spec.design, "seed": spec.seed, "actions": []})
    return RunOutcome(spec.key, spec.name, 0, "solved", (doc + "\n").encode())


def load() -> str:
    return "/".join(f"{x:.2f}" for x in os.getloadavg())


def children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in ("times_s", "time_s", "elapsed_s", "out")}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def cli_batch(designs, experiment, seeds, jobs, out) -> dict:
    argv = [*_robarch_argv(), "plan", *map(str, designs), "-e", experiment, "--seeds", f"0-{seeds - 1}",
            "--out", str(out), "--jobs", str(jobs), "--json"]
    before, cpu0, t0 = load(), children_cpu(), time.perf_counter()
    proc = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - t0, children_cpu() - cpu0
    if proc.returncode not in (0, 13):  # 13: some runs did not solve (they count as runs, not as plans)
        raise SystemExit(f"batch --jobs {jobs} exited {proc.returncode}: {proc.stderr[-2000:]}")
    data = json.loads(proc.stdout)
    return {"jobs": jobs, "runs": data["runs"], "solved": data["solved"], "wall_s": wall, "cpu_s": cpu,
            "not_solved": [f"{r['name']} (exit {r['exit_code']})" for r in data["rows"] if r["exit_code"] != 0],
            "plans_per_hour": data["solved"] / wall * 3600, "load_before": before, "load_after": load(),
            "command": " ".join(["robarch", *argv[3:]])}


class Serial:
    """A backend that calls the runner in this process, one run after the other: the
    engine's own cost per task (key, record, atomic document) with no scheduler at all."""

    def run(self, runner, specs):
        for s in specs:
            yield runner(s)

    def close(self, *, terminate=False):
        pass


def bare_pool(specs, runner, workers=2) -> float:
    t0 = time.perf_counter()
    with cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as ex:
        list(ex.map(runner, specs))
    return time.perf_counter() - t0


def engine(specs, backend, runner, out) -> float:
    t0 = time.perf_counter()
    summary = Batch(specs, out).run(backend, runner)
    assert summary.solved == len(specs), [r.message for r in summary.failed]
    return time.perf_counter() - t0


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10, help="seeds per box (0..N-1)")
    ap.add_argument("--boxes", default="Left,Mid,Right")
    ap.add_argument("--experiment", default="E06")
    ap.add_argument("--overhead-tasks", type=int, default=500)
    ap.add_argument("--no-dask", action="store_true")
    ap.add_argument("--overhead-only", action="store_true", help="skip the planning runs (parts 1 and 2)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    designs = [ROOT / "fixtures" / "designs" / f"CantiBox{b}.json" for b in args.boxes.split(",")]
    tmp = Path(tempfile.mkdtemp(prefix="robarch-bench-batch-"))
    res: dict = {"cpus": len(os.sched_getaffinity(0)), "load_start": load()}
    try:
        if not args.overhead_only:
            plans(args, designs, tmp, res)
        overhead(args, designs, tmp, res)
        res["load_end"] = load()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if args.json:
        print(json.dumps(res, indent=1))
        return 0
    print(f"{res['cpus']} CPUs; load (1/5/15 min) at start {res['load_start']}, at end {res['load_end']}")
    if not args.overhead_only:
        one, two = res["jobs1"], res["jobs2"]
        print(f"{'workers':>7} {'runs':>5} {'solved':>6} {'wall s':>8} {'CPU s':>8} {'plans/h':>8}  load before -> after")
        for r in (one, two):
            print(f"{r['jobs']:>7} {r['runs']:>5} {r['solved']:>6} {r['wall_s']:>8.1f} {r['cpu_s']:>8.1f} {r['plans_per_hour']:>8.0f}"
                  f"  {r['load_before']} -> {r['load_after']}")
        if one["not_solved"]:
            print(f"not solved (counted as runs, not plans): {', '.join(one['not_solved'])}")
        print(f"parallel efficiency at 2 workers: wall {res['efficiency_wall']:.2f}, CPU seconds 1 worker / 2 workers "
              f"{res['cpu_ratio']:.2f}; {res['documents']} documents identical at 1 and 2 workers (apart from times): "
              f"{res['documents_identical']}")
        b = res["bare_pool_real"]
        print(f"bare ProcessPoolExecutor(2), same runner, nothing written: {b['wall_s']:.1f} s "
              f"(engine - bare: {b['engine_minus_bare_per_run_s']:+.2f} s per run; load {b['load_before']} -> {b['load_after']})")
    ov = res["overhead"]
    print(f"no-op tasks ({ov['tasks']}): engine alone (serial, in process) {ov['engine_serial_per_task_ms']:.2f} ms/task; "
          f"bare pool {ov['bare_pool_s']:.2f} s, engine on the pool {ov['engine_local_s']:.2f} s "
          f"({ov['local_overhead_per_task_ms']:+.2f} ms/task); rerun, all cached {ov['engine_rerun_cached_s']:.2f} s")
    if "engine_dask_s" in ov:
        print(f"dask LocalCluster(2x1): bare client.map {ov['dask_bare_s']:.2f} s, engine {ov['engine_dask_s']:.2f} s "
              f"({ov['dask_overhead_per_task_ms']:+.2f} ms/task; bare dask vs bare pool "
              f"{ov['dask_bare_vs_pool_per_task_ms']:+.2f} ms/task)")
    return 0


def plans(args, designs, tmp, res) -> None:
    # 1. the command, one worker then two
    one = cli_batch(designs, args.experiment, args.seeds, 1, tmp / "j1")
    two = cli_batch(designs, args.experiment, args.seeds, 2, tmp / "j2")
    names = sorted(p.name for p in (tmp / "j1").glob("*.json") if not p.name.startswith("summary"))
    same = all(strip(json.loads((tmp / "j1" / n).read_text())) == strip(json.loads((tmp / "j2" / n).read_text()))
               for n in names)
    res.update(jobs1=one, jobs2=two, efficiency_wall=one["wall_s"] / (2 * two["wall_s"]),
               cpu_ratio=one["cpu_s"] / two["cpu_s"], documents_identical=same, documents=len(names))
    # 2. the same runner on a bare pool, nothing written
    specs = build_specs(designs, [args.experiment], range(args.seeds))
    before = load()
    t_bare = bare_pool(specs, run_plan)
    res["bare_pool_real"] = {"wall_s": t_bare, "load_before": before, "load_after": load(),
                             "engine_minus_bare_per_run_s": (two["wall_s"] - t_bare) / len(specs)}


def overhead(args, designs, tmp, res) -> None:
    # 3. overhead per task on a no-op runner
    n = args.overhead_tasks
    many = build_specs(designs, [args.experiment], range(-(-n // len(designs))))[:n]
    t_serial = engine(many, Serial(), noop_runner, tmp / "noop-serial")
    t_pool = bare_pool(many, noop_runner)
    t_eng = engine(many, LocalBackend(2), noop_runner, tmp / "noop-local")
    t_rerun = engine(many, LocalBackend(2), noop_runner, tmp / "noop-local")  # all cached: the scan only
    ov = {"tasks": n, "engine_serial_per_task_ms": t_serial / n * 1e3, "bare_pool_s": t_pool, "engine_local_s": t_eng,
          "engine_rerun_cached_s": t_rerun, "local_overhead_per_task_ms": (t_eng - t_pool) / n * 1e3}
    if not args.no_dask:
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            ov["dask"] = "not installed"
        else:
            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cl, \
                    Client(cl) as client:
                client.submit(noop_runner, many[0], pure=False).result()  # warm: workers import the runner
                t0 = time.perf_counter()
                client.gather(client.map(noop_runner, many, pure=False))
                t_dbare = time.perf_counter() - t0
                t_deng = engine(many, DaskBackend(client=client), noop_runner, tmp / "noop-dask")
            ov.update(dask_bare_s=t_dbare, engine_dask_s=t_deng,
                      dask_overhead_per_task_ms=(t_deng - t_dbare) / n * 1e3,
                      dask_bare_vs_pool_per_task_ms=(t_dbare - t_pool) / n * 1e3)
    res["overhead"] = ov


if __name__ == "__main__":
    sys.exit(main())
