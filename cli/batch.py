"""Batch mode of ``plan``, ``compare`` and ``export`` (the engine is :mod:`robarch.batch`).

``robarch plan D1.json D2.json … -e E06 [--seeds 0-9] --out DIR [--jobs N]``
(or ``robarch plan runs.toml``, a manifest) plans every design × seed into DIR, one
document per run (``CantiBoxLeft-E06-s0.json``), skipping runs an earlier
batch over DIR already finished; ``compare DIR`` prices every seed's plans
against the flowchart (one row per experiment and seed, the designs added up);
``export DIR -f FMT --out OUT`` writes each solved plan's programs into
``OUT/<run>/``. See docs/batch.md.

Each run is one ``robarch plan DESIGN -e E --seed S [options] --out TMP.json
--json`` in a fresh process (:func:`run_plan`), so a batch document is
exactly what the single command writes, whatever the backend and worker count.

Exit codes of a batch: 0 every run solved (or exported); :data:`exitcodes.SOME_FAILED` (13)
every run finished and was recorded but at least one did not solve (the
summary gives each run's own code and diagnosis); 2 bad input before any run
(inputs, manifest, --out); 130/143 interrupted (finished runs are kept: the
same command resumes).
"""

from __future__ import annotations

import functools
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import click

from robarch_cli import exitcodes
from robarch_cli.terminal import Terminal

BACKENDS = ("local", "dask")
#: plan options a batch passes through: click parameter name -> robarch.batch option name
PLAN_PASSTHROUGH = {"search": "search", "heuristic": "heuristic", "weight": "weight", "optimal": "optimal",
                    "anytime": "anytime", "costs_file": "costs", "timeout": "timeout", "free_order": "free_order"}
#: robarch.batch option -> command-line flag of ``robarch plan``
FLAGS = {"search": "--search", "heuristic": "--heuristic", "weight": "--weight", "optimal": "--optimal",
         "anytime": "--anytime", "costs": "--costs", "timeout": "--timeout", "free_order": "--free-order"}


# ---------------------------------------------------------------------------------------------- the runner


def _robarch_argv() -> list[str]:
    """How this installation starts ``robarch``: its console-script entry point, run by this Python."""
    from importlib.metadata import entry_points

    eps = entry_points(group="console_scripts", name="robarch")
    value = next(iter(eps)).value if eps else "robarch_cli.main:main"
    module, _, attr = value.partition(":")
    return [sys.executable, "-c", f"import sys; sys.argv[0] = 'robarch'; from {module} import {attr} as f; sys.exit(f())"]


_CHILD: list[subprocess.Popen] = []


def _stop_child(signum, frame) -> None:  # SIGTERM in a pool worker: take the planning process along
    for p in _CHILD:
        p.kill()
    raise SystemExit(128 + signum)


def run_plan(spec) -> Any:
    """Run one :class:`robarch.batch.RunSpec` as ``robarch plan`` in a fresh process; a :class:`RunOutcome`.

    Input files are used where they are when this machine has them with the
    same bytes, else copied into a temporary folder (a worker without the
    submitting machine's files).
    """
    import hashlib
    import socket

    import robarch
    from robarch.batch import RunOutcome

    t0 = time.perf_counter()
    worker = f"{socket.gethostname()}:{os.getpid()}"
    if robarch.__version__ != spec.version:
        return RunOutcome(spec.key, spec.name, exitcodes.INTERNAL, "worker_version", worker=worker,
                          message=f"worker has robarch {robarch.__version__}, the batch needs {spec.version}")
    if threading_main():
        signal.signal(signal.SIGTERM, _stop_child)
    with tempfile.TemporaryDirectory(prefix="robarch-run-") as tmp:
        paths = {}
        for f in spec.inputs:
            p = Path(f.path)
            try:
                same = p.is_file() and hashlib.sha256(p.read_bytes()).hexdigest() == f.sha256
            except OSError:
                same = False
            if not same:
                p = Path(tmp) / f.role / p.name
                p.parent.mkdir(parents=True, exist_ok=True)
                p.write_bytes(f.data)
            paths[f.role] = str(p)
        out = Path(tmp) / "out" / f"{spec.name}.json"
        argv = [*_robarch_argv(), "plan", paths["design"], "--experiment", spec.experiment, "--seed", str(spec.seed)]
        for k, v in spec.options:
            if isinstance(v, bool):
                argv.append(FLAGS[k])
            else:
                argv += [FLAGS[k], paths.get(k, str(v))]
        argv += ["--out", str(out), "--json"]
        env = {**os.environ, "NO_COLOR": "1", "TERM": "dumb"}
        proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
        _CHILD.append(proc)
        try:
            stdout, stderr = proc.communicate()
        finally:
            _CHILD.remove(proc)
        code = proc.returncode
        # a plan written on the way by a run that was then killed is not its result
        document = out.read_bytes() if code in (exitcodes.OK, exitcodes.STOPPED_EARLY) and out.is_file() else None
    status, diagnosis = _status(code, document, stdout)
    message = "" if code == 0 else "\n".join(stderr.decode("utf-8", "replace").strip().splitlines()[-20:])
    return RunOutcome(spec.key, spec.name, code, status, document, diagnosis, message,
                      time.perf_counter() - t0, worker)


def threading_main() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def _status(code: int, document: bytes | None, stdout: bytes) -> tuple[str, Any]:
    """The run's status word and diagnosis: from the document, else the failure document on stdout."""
    for text in (document, stdout):
        if not text:
            continue
        try:
            doc = json.loads(text)
        except ValueError:
            continue
        if isinstance(doc, dict) and isinstance(doc.get("status"), str):
            return doc["status"], doc.get("diagnosis")
    if code < 0:
        return f"killed_by_signal_{-code}", None
    return (exitcodes.CODES[code][0].replace("-", "_") if code in exitcodes.CODES else f"exit_{code}"), None


# ---------------------------------------------------------------------------------------------- inputs


def classify(path: str) -> str:
    """'pddl', 'design', 'manifest' or 'unknown' (missing, unreadable, other) by content, not by name."""
    p = Path(path)
    if p.suffix.lower() == ".toml":
        return "manifest"
    try:
        with open(p, "rb") as fh:
            head = fh.read(4096)
    except OSError:
        return "unknown"
    text = head.lstrip(b"\xef\xbb\xbf \t\r\n")
    if text.startswith((b"(", b";")):
        return "pddl"
    if text.startswith(b"{"):
        return "manifest" if b'"robarch.batch/1"' in head and b'"designs"' in head else "design"
    return "unknown"


def _plan_mode(inputs: tuple[str, ...], batch: dict) -> str:
    from robarch.errors import InputError, Problem

    kinds = {p: classify(p) for p in inputs}
    wanted = [k for k in ("seeds", "jobs", "backend", "address", "retry_failed", "dry_run") if batch.get(k)]
    pddl = [p for p, k in kinds.items() if k == "pddl"]
    json_like = [p for p, k in kinds.items() if k in ("design", "manifest")]
    if pddl and json_like:
        raise InputError([Problem("INPUTS", f"expected PDDL files (DOMAIN PROBLEM) or design files (a batch), "
                                            f"found a mixture: {pddl[0]} is PDDL, {json_like[0]} is JSON")])
    if pddl and wanted:
        raise InputError([Problem("--" + wanted[0].replace("_", "-"),
                                  "expected design files with batch options, found PDDL files")])
    if pddl:
        return "single"
    if any(k == "manifest" for k in kinds.values()):
        return "batch"
    if len(inputs) > 1 and any(k == "design" for k in kinds.values()):
        return "batch"  # files that are not designs fail as runs, each recorded with its message
    if wanted and inputs:
        return "batch"
    return "single"


def _backend(batch: dict):
    from robarch.batch import DaskBackend, LocalBackend
    from robarch.errors import InputError, Problem

    name = batch.get("backend") or ("dask" if batch.get("address") else "local")
    if name == "local":
        if batch.get("address"):
            raise InputError([Problem("--address", "expected --backend dask with --address, found --backend local")])
        return LocalBackend(batch.get("jobs") or _cpus())
    if batch.get("jobs"):
        raise InputError([Problem("--jobs", "expected --jobs with the local backend only; a Dask cluster's workers "
                                            "decide its parallelism")])
    return DaskBackend(batch.get("address"))


def _cpus() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


# ---------------------------------------------------------------------------------------------- plan


def plan_batch(term: Terminal, kw: dict, batch: dict) -> int:
    """``robarch plan`` over many designs/seeds; returns the exit code."""
    from robarch_cli.outputs import check_dir
    from robarch.batch import Batch, build_specs, parse_seeds, read_manifest
    from robarch.errors import InputError, Problem

    out = kw.get("out")
    inputs = tuple(kw["inputs"])
    manifests = [p for p in inputs if classify(p) == "manifest"]
    if manifests and len(inputs) > 1:
        raise InputError([Problem("INPUTS", f"expected design files or one manifest, found {len(manifests)} "
                                            f"manifest(s) and {len(inputs) - len(manifests)} other file(s)")])
    manifest = manifests[0] if manifests else None
    if kw.get("render_dir"):
        raise InputError([Problem("--render", "expected a single run with --render, found a batch")])
    if kw.get("keep_plans"):
        raise InputError([Problem("--keep-plans", "expected a single run with --keep-plans, found a batch")])
    ctx = click.get_current_context()
    given = {PLAN_PASSTHROUGH[k]: kw[k] for k in PLAN_PASSTHROUGH
             if ctx.get_parameter_source(k) not in (click.core.ParameterSource.DEFAULT, None)}
    if manifest:
        if given or ctx.get_parameter_source("seed") == click.core.ParameterSource.COMMANDLINE or batch.get("seeds"):
            raise InputError([Problem(manifest, "expected plan options and seeds in the manifest, "
                                                    f"found {', '.join('--' + k.replace('_', '-') for k in given) or '--seed(s)'} "
                                                    "on the command line too")])
        specs, data = read_manifest(manifest, experiments=[kw["experiment"].upper()] if kw.get("experiment") else [])
        out = out or (str(Path(manifest).parent / data["out"]) if isinstance(data.get("out"), str) else None)
    else:
        if not kw.get("experiment"):
            raise InputError([Problem("--experiment", "expected --experiment E0N for a batch of designs, found none")])
        seeds = parse_seeds(batch["seeds"]) if batch.get("seeds") else (kw.get("seed") or 0,)
        specs = build_specs(inputs, [kw["experiment"].upper()], seeds, variants=[(None, given)])
    if not out:
        raise InputError([Problem("--out", "expected --out DIR for a batch (one plan document per run), found none")])
    if Path(out).suffix.lower() in (".json", ".plan") and not Path(out).is_dir():
        raise InputError([Problem("--out", f"expected a folder for a batch, found a file name '{out}'")])
    check_dir("--out", out)
    if batch.get("dry_run"):
        return _dry_run(term, specs, out, batch.get("as_json"))
    backend = _backend(batch)
    engine = Batch(specs, out, retry_failed=bool(batch.get("retry_failed")), final_codes=exitcodes.FINAL)
    as_json = kw.get("as_json")
    n = len(specs)
    done = [0]

    def on_outcome(o) -> None:
        done[0] += 1
        if as_json:
            return
        what = "cached" if o.cached else f"{o.elapsed_s:.1f} s"
        term.err.print(f"[{done[0]}/{n}] {o.name}: {o.status} (exit {o.exit_code}, {what})", markup=False, highlight=False)

    previous = signal.getsignal(signal.SIGTERM)
    stopped: list[int] = []

    def on_term(signum, frame):
        stopped.append(signum)
        raise KeyboardInterrupt

    if threading_main():
        signal.signal(signal.SIGTERM, on_term)
    try:
        summary = engine.run(backend, run_plan, on_outcome=on_outcome)
    except KeyboardInterrupt:
        engine.write_summary()
        s = engine.summary()
        term.error(f"interrupted: {sum(r.exit_code is not None for r in s.rows)} of {n} runs recorded in {out}; "
                   "run the same command again to resume")
        return exitcodes.TERMINATED if stopped else exitcodes.INTERRUPTED
    finally:
        if threading_main():
            signal.signal(signal.SIGTERM, previous)
    engine.write_summary()
    if as_json:
        term.json(summary.to_json())
    else:
        _print_summary(term, summary)
    return exitcodes.OK if not summary.failed else exitcodes.SOME_FAILED


def _dry_run(term: Terminal, specs, out: str, as_json: bool) -> int:
    from robarch.batch import Batch

    engine = Batch(specs, out, final_codes=exitcodes.FINAL)
    todo = {s.key for s in engine.scan()} if Path(out).is_dir() else {s.key for s in specs}
    rows = [{"name": s.name, "key": s.key, "cached": s.key not in todo} for s in specs]
    if as_json:
        term.json({"out": out, "runs": rows})
    else:
        for r in rows:
            click.echo(f"{r['name']}\t{'cached' if r['cached'] else 'to run'}\t{r['key'][:12]}")
    return exitcodes.OK


def _print_summary(term: Terminal, summary) -> None:
    from rich.console import Console
    from rich.table import Table

    console = term.out
    if not console.is_terminal:  # a pipe: as wide as the table needs (like compare's tables)
        console = Console(soft_wrap=True, highlight=False, width=10_000, no_color=True)

    t = Table(title=f"Batch {summary.out}")
    t.add_column("Run", no_wrap=True)
    t.add_column("Status", no_wrap=True)
    for col in ("Exit", "Steps", "Assemble", "Gripper", "Clamp", "s"):
        t.add_column(col, justify="right", no_wrap=True)
    t.add_column("", no_wrap=True)
    for r in summary.rows:
        c = r.counts or {}
        t.add_row(r.name, r.status, "" if r.exit_code is None else str(r.exit_code), str(r.steps or ""),
                  str(c.get("assemble", "")), str(c.get("gripper", "")), str(c.get("clamp", "")),
                  "" if r.elapsed_s is None else f"{r.elapsed_s:.1f}", "cached" if r.cached else "")
    console.print(t)
    for r in summary.rows:
        if r.exit_code not in (0, None):
            text = (r.diagnosis.get("text") if isinstance(r.diagnosis, dict) else None) or r.message or r.status
            console.print(f"{r.name}: exit {r.exit_code}: {text.strip().splitlines()[0]}", markup=False, highlight=False)
    cached = sum(r.cached for r in summary.rows)
    console.print(f"{len(summary.rows)} runs: {summary.solved} solved, {len(summary.failed)} not solved "
                   f"({summary.computed} planned now, {cached} from earlier batches); "
                   f"documents and summary.csv in {summary.out}", markup=False, highlight=False)


# ---------------------------------------------------------------------------------------------- compare, export


def _folder_runs(folder: str) -> list[dict]:
    from robarch.batch import read_batch_folder

    return read_batch_folder(folder)


def _solved_runs(folder: str) -> list[dict]:
    """The records of the batch folder's solved runs (with a document); none is bad input."""
    from robarch.errors import InputError, Problem

    recs = [r for r in _folder_runs(folder) if r.get("exit_code") == 0 and r.get("document")]
    if not recs:
        raise InputError([Problem(folder, "expected solved runs in the batch folder, found none")])
    return recs


def compare_batch(term: Terminal, fn, kw: dict) -> int:
    """``compare DIR``: the batch's designs, one plan row per (experiment, variant, seed)."""
    from robarch.errors import InputError, Problem

    folder = kw["designs"][0]
    if kw.get("plans"):
        raise InputError([Problem("--plan", "expected the plans of the batch folder only, found --plan too")])
    recs = _solved_runs(folder)
    designs: list[str] = []
    for r in recs:
        if r["design"] not in designs:
            designs.append(r["design"])
    files = {r["design"]: r["design_file"] for r in recs}
    groups: dict[tuple, dict[str, str]] = {}
    for r in recs:
        groups.setdefault((r["experiment"], r.get("variant") or "", r["seed"]), {})[r["design"]] = \
            str(Path(folder) / r["document"])
    plans: list[str] = []
    for g in sorted(groups):
        row = groups[g]
        missing = [d for d in designs if d not in row]
        if missing:
            term.warning(f"{folder}: {g[0]}{'-' + g[1] if g[1] else ''} seed {g[2]} left out: no solved run for "
                         f"{', '.join(missing)}")
            continue
        plans.extend(row[d] for d in designs)
    if not plans:
        raise InputError([Problem(folder, "expected at least one experiment and seed solved for every design, found none")])
    return fn(term, **{**kw, "designs": tuple(files[d] for d in designs), "plans": tuple(plans)})


def export_batch(term: Terminal, fn, kw: dict) -> int:
    """``export DIR``: every solved plan of the batch folder into ``OUT/<run>/`` (and ``RENDER/<run>/``)."""
    import io

    from rich.console import Console

    from robarch.errors import InputError, Problem, RobarchError

    folder = kw["plan"]
    if kw.get("design"):
        raise InputError([Problem("--design", "expected each plan's own design in a batch folder, found --design")])
    recs = _solved_runs(folder)
    results = []
    for r in recs:
        name = r["name"]
        inner = Terminal()
        inner.out = Console(file=io.StringIO(), soft_wrap=True, highlight=False)
        inner.err = term.err
        # the record's design_file is the submitting machine's path (a worker may have planned from a copy)
        args = {**kw, "plan": str(Path(folder) / r["document"]), "out": str(Path(kw["out"]) / name),
                "design": r["design_file"],
                "render": str(Path(kw["render"]) / name) if kw.get("render") else None, "as_json": False}
        try:
            code = fn(inner, **args) or 0
            msg = inner.out.file.getvalue().strip()
        except RobarchError as exc:
            code = exitcodes.code_for_error(exc)
            msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        results.append({"run": name, "plan": args["plan"], "out": args["out"], "exit_code": code, "message": msg})
        if not kw.get("as_json"):
            line = msg if code == 0 else f"failed (exit {code}): {msg}"
            term.err.print(f"{name}: {line}", markup=False, highlight=False)
    failed = [x for x in results if x["exit_code"] != 0]
    if kw.get("as_json"):
        term.json({"folder": folder, "format": kw.get("fmt"), "exported": len(results) - len(failed),
                   "failed": len(failed), "runs": results})
    else:
        term.out.print(f"{len(results) - len(failed)} of {len(results)} plans exported to {kw['out']}",
                       markup=False, highlight=False)
    return exitcodes.OK if not failed else exitcodes.SOME_FAILED


# ---------------------------------------------------------------------------------------------- the hook


_PLAN_OPTIONS = [
    click.option("--seeds", metavar="LIST", help="Batch: seeds to run, e.g. 0-9 or 0,2,5 (each a run).",),
    click.option("--jobs", "-j", type=click.IntRange(min=1), default=None,
                 help="Batch, local backend: runs at a time [default: the CPUs this process may use]."),
    click.option("--backend", type=click.Choice(BACKENDS), default=None,
                 help="Batch: where runs execute [default: local processes; dask with --address]."),
    click.option("--address", metavar="URL", help="Batch, dask backend: the scheduler, e.g. tcp://host:8786."),
    click.option("--retry-failed", is_flag=True, help="Batch: run again the runs an earlier batch recorded as not solved."),
    click.option("--dry-run", is_flag=True, help="Batch: list the runs and which are already done; plan nothing."),
]
_BATCH_KEYS = {"plan": ("seeds", "jobs", "backend", "address", "retry_failed", "dry_run"),
               "compare": (), "export": ()}


def batch_hook(kind: str):
    """Decorator (under ``@guarded``) that routes ``kind`` to batch mode when its inputs ask for it.

    ``plan``: several design files, a manifest, or a batch option (--seeds, --jobs…);
    ``compare``/``export``: a batch folder as the first argument. Otherwise the
    command body runs unchanged.
    """

    def deco(fn):
        @functools.wraps(fn)
        def wrapper(term: Terminal, *args, **kw):
            batch = {k: kw.pop(k) for k in _BATCH_KEYS[kind]}
            if kind == "plan":
                if _plan_mode(tuple(kw["inputs"]), batch) == "batch":
                    return plan_batch(term, kw, {**batch, "as_json": kw.get("as_json")})
            elif kind == "compare":
                if len(kw["designs"]) == 1 and Path(kw["designs"][0]).is_dir():
                    return compare_batch(term, fn, kw)
                _no_folders(kw["designs"])
            elif kind == "export":
                if Path(kw["plan"]).is_dir():
                    return export_batch(term, fn, kw)
            return fn(term, *args, **kw)

        if kind == "plan":
            for opt in reversed(_PLAN_OPTIONS):
                wrapper = opt(wrapper)
        return wrapper

    return deco


def _no_folders(paths) -> None:
    from robarch.errors import InputError, Problem

    folders = [p for p in paths if Path(p).is_dir()]
    if folders:
        raise InputError([Problem(folders[0], "expected a design file, or one batch folder alone, found a folder")])
