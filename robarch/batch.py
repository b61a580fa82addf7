"""Batch runs: many designs × experiments × option variants × seeds, resumable.

A batch is a list of :class:`RunSpec` values (frozen: what to plan) and a
folder. Each run is keyed by a content hash of everything that decides its
result — the design file's bytes, the experiment, the plan options (with the
bytes of any file they name), the seed and the robarch version — so a rerun
over the same folder skips every run whose key already has a record and
recomputes only what is missing or changed.

Layout of a batch folder::

    DIR/CantiBoxLeft-E06-s0.json       the plan document, as a single run writes it
    DIR/.robarch-batch/<key>.json      one record per finished run (exit code, status,
                                       diagnosis, seconds, document hash)
    DIR/summary.json, DIR/summary.csv  the table of every run of the last batch

A run's document is written first and its record second, each atomically
(temporary name + ``os.replace``), so a record always points at a complete
document and a batch killed at any moment loses only the runs in flight.

The engine does not plan: a *runner* (``RunSpec -> RunOutcome``, a picklable
module-level function) does, in a fresh planning call per run. The command
line passes one that runs ``robarch plan`` in a subprocess, so a batch
document is exactly what the single command writes. Backends decide where
runners execute: :class:`LocalBackend` (a ``concurrent.futures`` process pool)
and :class:`DaskBackend` (a ``dask.distributed`` client on an existing
scheduler); both only submit and collect, the scheduling is the engine's own.
"""

from __future__ import annotations

import csv
import glob
import hashlib
import io
import json
import re
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10: JSON manifests only
    tomllib = None  # type: ignore[assignment]
_TOMLDecodeError = tomllib.TOMLDecodeError if tomllib is not None else type("_NoToml", (Exception,), {})

from robarch import __version__
from robarch.errors import InputError, Problem
from robarch.io import write_file

BATCH_FORMAT = "robarch.batch/1"
RECORD_FORMAT = "robarch.batch-run/1"
RECORDS = ".robarch-batch"

#: plan options a batch may vary: name -> accepted Python types (booleans are flags)
PLAN_OPTIONS: dict[str, tuple[type, ...]] = {
    "search": (str,),
    "heuristic": (str,),
    "weight": (int, float),
    "optimal": (bool,),
    "anytime": (bool,),
    "costs": (str,),
    "timeout": (int, float),
    "free_order": (bool,),
}
#: options naming a file whose bytes go into the run's key and travel with the run
FILE_OPTIONS = ("costs",)



@dataclass(frozen=True, slots=True)
class InputFile:
    """A file a run reads: where it is on the submitting machine, its hash and bytes."""

    role: str  # "design" or an option name ("costs")
    path: str  # absolute path on the machine that built the batch
    sha256: str
    data: bytes = field(repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class RunSpec:
    """One planning run: a design, an experiment, plan options and a seed."""

    design: str  # the design's name (its JSON "name", else the file stem)
    experiment: str
    seed: int
    options: tuple[tuple[str, Any], ...] = ()  # sorted (name, value); values as given
    variant: str | None = None  # a manifest variant's name, part of the run's name
    inputs: tuple[InputFile, ...] = ()
    version: str = __version__

    @property
    def design_file(self) -> InputFile:
        return next(f for f in self.inputs if f.role == "design")

    @property
    def name(self) -> str:
        """Stable file stem: ``<design>-<experiment>[-<variant>]-s<seed>``."""
        return "-".join([self.design, self.experiment, *([self.variant] if self.variant else []), f"s{self.seed}"])

    @property
    def key(self) -> str:
        """Content hash of everything that decides the run's result (not where the files are)."""
        what = {"inputs": {f.role: f.sha256 for f in self.inputs}, "experiment": self.experiment,
                "options": [[k, v] for k, v in self.options if k not in FILE_OPTIONS],
                "seed": self.seed, "version": self.version}
        return hashlib.sha256(json.dumps(what, sort_keys=True).encode()).hexdigest()

    def option(self, name: str, default: Any = None) -> Any:
        return dict(self.options).get(name, default)


@dataclass(frozen=True, slots=True)
class RunOutcome:
    """What a runner returns: the exit code of the planning call and what it wrote."""

    key: str
    name: str
    exit_code: int  # as a single run would exit; negative: killed by that signal
    status: str  # the document's status, or a word for failures without one
    document: bytes | None = field(default=None, repr=False)  # the plan document's bytes (solved runs)
    diagnosis: Any = None  # the failure document's diagnosis (dict), or None
    message: str = ""  # the last lines of the run's error output, for failures
    elapsed_s: float = 0.0
    worker: str = ""
    cached: bool = False

    @property
    def solved(self) -> bool:
        return self.exit_code == 0 and self.document is not None


Runner = Callable[[RunSpec], RunOutcome]


# ---------------------------------------------------------------------------------------------- specs


def parse_seeds(text: str | int | Sequence[int], where: str = "--seeds") -> tuple[int, ...]:
    """``"0-9"``, ``"0,3,5-7"``, ``7`` or ``[0, 1]`` -> sorted unique seeds."""
    if isinstance(text, bool):
        raise InputError([Problem(where, f"expected seeds like 0-9 or 0,2,5, found {text!r}")])
    if isinstance(text, int):
        return (text,)
    if isinstance(text, (list, tuple)):
        if not all(isinstance(s, int) and not isinstance(s, bool) for s in text) or not text:
            raise InputError([Problem(where, f"expected a non-empty list of integers, found {text!r}")])
        return tuple(sorted(set(text)))
    seeds: set[int] = set()
    for part in str(text).split(","):
        m = re.fullmatch(r"\s*(-?\d+)\s*(?:-\s*(-?\d+)\s*)?", part)
        if not m:
            raise InputError([Problem(where, f"expected seeds like 0-9 or 0,2,5, found '{text}'")])
        lo, hi = int(m.group(1)), int(m.group(2) if m.group(2) is not None else m.group(1))
        if hi < lo:
            raise InputError([Problem(where, f"expected a range low-high with low <= high, found '{part.strip()}'")])
        if hi - lo >= 100_000:
            raise InputError([Problem(where, f"expected at most 100000 seeds in a range, found '{part.strip()}'")])
        seeds.update(range(lo, hi + 1))
    return tuple(sorted(seeds))


def read_input(path: str | Path, role: str, where: str | None = None) -> InputFile:
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise InputError([Problem(where or str(path), f"expected a readable file, found {exc.strerror.lower()}")]) from None
    return InputFile(role, str(p.resolve()), hashlib.sha256(data).hexdigest(), data)


def design_name(f: InputFile) -> str:
    """The design's ``name`` (top-level JSON key), else the file stem."""
    try:
        from robarch.io import parse_json

        name = parse_json(f.data.decode("utf-8") if isinstance(f.data, bytes) else f.data, f.path).get("name")
    except (InputError, ValueError, AttributeError, UnicodeDecodeError):
        name = None
    if isinstance(name, str) and re.fullmatch(r"[A-Za-z0-9_.+-]{1,100}", name):
        return name
    return Path(f.path).stem


def _check_options(options: Mapping[str, Any], where: str) -> None:
    problems = []
    for k, v in options.items():
        types = PLAN_OPTIONS.get(k)
        if types is None:
            problems.append(Problem(f"{where}.{k}", f"expected one of {', '.join(PLAN_OPTIONS)}, found '{k}'"))
        elif not isinstance(v, types) or (bool not in types and isinstance(v, bool)):
            want = " or ".join("true/false" if t is bool else t.__name__ for t in types)
            problems.append(Problem(f"{where}.{k}", f"expected {want}, found {v!r}"))
    if problems:
        raise InputError(problems)


def build_specs(designs: Sequence[str | Path], experiments: Sequence[str], seeds: Sequence[int], *,
                variants: Sequence[tuple[str | None, Mapping[str, Any]]] = ((None, {}),),
                base: Path | None = None) -> list[RunSpec]:
    """designs × experiments × variants × seeds, in that order; file options resolved against ``base``."""
    files = [read_input(d, "design") for d in designs]
    seen: dict[str, str] = {}
    problems = []
    for f in files:
        n = design_name(f)
        if seen.get(n, f.path) != f.path:
            problems.append(Problem(f.path, f"expected design names unique in a batch, found '{n}' also in {seen[n]}"))
        seen.setdefault(n, f.path)
    if problems:
        raise InputError(problems)
    specs = []
    for vname, opts in variants:
        _check_options(opts, f"variants.{vname}" if vname else "options")
    for f in files:
        for e in experiments:
            for vname, opts in variants:
                extra = []
                for k in FILE_OPTIONS:
                    if k in opts:
                        p = Path(opts[k]) if base is None or Path(opts[k]).is_absolute() else base / opts[k]
                        extra.append(read_input(p, k, f"{vname or 'options'}.{k}"))
                options = tuple(sorted((k, v) for k, v in opts.items() if v is not None and v is not False))
                for s in seeds:
                    specs.append(RunSpec(design_name(f), e.upper(), s, options, vname, (f, *extra)))
    names = [s.name for s in specs]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputError([Problem("batch", f"expected one run per name, found {', '.join(dup)} more than once "
                                           "(give each option variant a name)")])
    return specs


def read_manifest(path: str | Path, *, experiments: Iterable[str]) -> tuple[list[RunSpec], dict]:
    """Runs listed by a TOML (``.toml``) or JSON manifest; returns (specs, the manifest as read).

    Keys: ``designs`` (paths or globs, relative to the manifest), ``experiments``,
    ``seeds`` (``"0-9"`` or a list), ``options`` (plan options for every run) and
    ``variants`` (a list of tables with a ``name`` and options over ``options``).
    """
    p = Path(path)
    src = str(p)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError([Problem(src, f"expected a readable manifest, found {getattr(exc, 'strerror', None) or exc}")]) from None
    if p.suffix.lower() == ".toml" and tomllib is None:
        raise InputError([Problem(src, "expected a JSON manifest on Python 3.10 (TOML manifests need Python "
                                       "3.11 or later)")])
    try:
        if p.suffix.lower() == ".toml":
            data = tomllib.loads(text)
        else:
            from robarch.io import parse_json

            data = parse_json(text, src)  # depth, size and number limits, located (docs/fuzzing.md)
    except _TOMLDecodeError as exc:
        raise InputError([Problem(src, f"expected TOML, found a syntax error: {exc}")]) from None
    except RecursionError:  # tomllib recurses once per nested array or inline table
        raise InputError([Problem(src, "expected TOML nested at most a few hundred deep, found deeper nesting")]) from None
    except ValueError as exc:
        raise InputError([Problem(f"{src}:{getattr(exc, 'lineno', '?')}:{getattr(exc, 'colno', '?')}",
                                  f"expected JSON, found a syntax error: {getattr(exc, 'msg', exc)}")]) from None
    if not isinstance(data, dict):
        raise InputError([Problem(src, f"expected a table of keys, found {type(data).__name__}")])
    known = {"format", "designs", "experiments", "seeds", "options", "variants", "out"}
    problems = [Problem(f"{src}: {k}", f"expected one of {', '.join(sorted(known))}, found '{k}'") for k in data if k not in known]
    fmt = data.get("format", BATCH_FORMAT)
    if fmt != BATCH_FORMAT:
        problems.append(Problem(f"{src}: format", f"expected '{BATCH_FORMAT}', found {fmt!r}"))
    base = p.parent
    designs: list[str] = []
    raw = data.get("designs")
    if not isinstance(raw, list) or not raw or not all(isinstance(d, str) for d in raw):
        problems.append(Problem(f"{src}: designs", f"expected a non-empty list of design files, found {raw!r}"))
        raw = []
    for i, d in enumerate(raw):
        full = d if Path(d).is_absolute() else str(base / d)
        hits = sorted(glob.glob(full)) if glob.has_magic(d) else [full]
        if not hits or not all(Path(h).is_file() for h in hits):
            problems.append(Problem(f"{src}: designs[{i}]", f"expected a design file, found nothing at '{d}'"))
        designs.extend(hits)
    exps = data.get("experiments", list(experiments))
    if isinstance(exps, str):
        exps = [exps]
    if not isinstance(exps, list) or not exps or not all(isinstance(e, str) for e in exps):
        problems.append(Problem(f"{src}: experiments", f"expected a list like [\"E06\"], found {exps!r}"))
        exps = []
    try:
        seeds = parse_seeds(data.get("seeds", 0), f"{src}: seeds")
    except InputError as exc:
        problems.extend(exc.problems)
        seeds = ()
    common = data.get("options", {})
    if not isinstance(common, dict):
        problems.append(Problem(f"{src}: options", f"expected a table of plan options, found {common!r}"))
        common = {}
    variants: list[tuple[str | None, dict]] = [(None, dict(common))]
    raw_v = data.get("variants")
    if raw_v is not None:
        variants = []
        if not isinstance(raw_v, list) or not raw_v:
            problems.append(Problem(f"{src}: variants", f"expected a list of tables, found {raw_v!r}"))
            raw_v = []
        for i, v in enumerate(raw_v):
            name = v.get("name") if isinstance(v, dict) else None
            if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_.+]{1,40}", name):
                problems.append(Problem(f"{src}: variants[{i}].name",
                                        f"expected a name of letters, digits, '_', '.', '+', found {name!r}"))
                continue
            variants.append((name, {**common, **{k: x for k, x in v.items() if k != "name"}}))
    if problems:
        raise InputError(problems)
    try:
        specs = build_specs(designs, exps, seeds, variants=variants, base=base)
    except InputError as exc:
        raise InputError([Problem(f"{src}: {q.where}", q.message, q.severity) for q in exc.problems]) from None
    return specs, data


# ---------------------------------------------------------------------------------------------- backends


class LocalBackend:
    """Runs on this machine: a ``concurrent.futures.ProcessPoolExecutor`` with ``jobs`` workers."""

    name = "local"

    def __init__(self, jobs: int = 1):
        self.jobs = max(1, int(jobs))
        self._pool = None

    def run(self, runner: Runner, specs: Sequence[RunSpec]) -> Iterator[RunOutcome]:
        import concurrent.futures as cf
        import multiprocessing

        if not specs:
            return
        # spawn, not fork: the pool starts from a clean interpreter whatever threads the caller has
        self._pool = cf.ProcessPoolExecutor(max_workers=min(self.jobs, len(specs)),
                                            mp_context=multiprocessing.get_context("spawn"))
        try:
            futures = {self._pool.submit(runner, s): s for s in specs}
            for fut in cf.as_completed(futures):
                yield _collect(fut.result, futures[fut])
        finally:
            self.close()

    def close(self, *, terminate: bool = False) -> None:
        """Shut the pool down; ``terminate``: also stop the runs in flight (SIGTERM to each worker)."""
        if self._pool is not None:
            pool, self._pool = self._pool, None
            workers = list((getattr(pool, "_processes", None) or {}).values())  # no public accessor
            pool.shutdown(wait=False, cancel_futures=True)
            if terminate:
                for p in workers:
                    if p.is_alive():
                        p.terminate()


class DaskBackend:
    """Runs on a ``dask.distributed`` cluster: submits one task per run to ``address``
    (a scheduler such as ``tcp://host:8786``) or to a given ``client``."""

    name = "dask"

    def __init__(self, address: str | None = None, *, client: Any = None):
        if client is None and not address:
            raise InputError([Problem("--address", "expected the scheduler's address (tcp://host:8786) with --backend dask")])
        self.address = address
        self._client = client
        self._own = client is None
        self._futures: list = []

    def client(self):
        if self._client is None:
            try:
                from dask.distributed import Client
            except ImportError:
                raise InputError([Problem("--backend", "expected dask.distributed installed for --backend dask "
                                                       "(pip install 'robarch[dask]'), found it missing")]) from None
            try:
                self._client = Client(self.address, timeout="10s")
            except (OSError, TimeoutError) as exc:
                raise InputError([Problem("--address", f"expected a Dask scheduler at {self.address}, found none ({exc})")]) from None
        return self._client

    def run(self, runner: Runner, specs: Sequence[RunSpec]) -> Iterator[RunOutcome]:
        if not specs:
            return
        from dask.distributed import as_completed

        client = self.client()
        # pure=False: every run is submitted even when two specs are equal; keys name the run
        self._futures = client.map(runner, list(specs), key=[f"robarch-{s.name}-{s.key[:12]}" for s in specs], pure=False)
        by_key = {f.key: s for f, s in zip(self._futures, specs)}
        try:
            # with_results: results arrive with their futures (one result() round trip each costs ~10 ms)
            for fut, result in as_completed(self._futures, with_results=True, raise_errors=False):
                yield _collect(lambda: _dask_result(fut, result), by_key[fut.key])
        finally:
            self.close()

    def close(self, *, terminate: bool = False) -> None:
        """Cancel what is still queued (a task already running on a worker finishes there, unrecorded)."""
        futures, self._futures = self._futures, []
        if futures and self._client is not None:
            try:
                self._client.cancel(futures)
            except Exception:  # the client may already be closing; nothing is left to cancel then
                pass
        if self._own and self._client is not None:
            client, self._client = self._client, None
            client.close()


def _dask_result(fut: Any, result: Any) -> Any:
    if fut.status == "error":  # (type, exception, traceback)
        raise result[1]
    if fut.status != "finished":
        raise RuntimeError(f"task {fut.key} {fut.status}")
    return result


def _collect(result: Callable[[], RunOutcome], spec: RunSpec) -> RunOutcome:
    """A runner's outcome, or one that records why the worker could not return it."""
    try:
        out = result()
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # a worker died or the runner raised: a failed run, never a stopped batch
        return RunOutcome(spec.key, spec.name, 1, "worker_error", message=f"{type(exc).__name__}: {exc}"[-2000:])
    if not isinstance(out, RunOutcome) or out.key != spec.key:
        return RunOutcome(spec.key, spec.name, 1, "worker_error", message="the runner returned an outcome for another run")
    return out


# ---------------------------------------------------------------------------------------------- the batch


class Batch:
    """A batch over one folder. State: the specs, the outcomes recorded so far, and the
    runs still to do. :meth:`scan` reads what earlier batches left, :meth:`record`
    stores one outcome, :meth:`run` does both around a backend."""

    def __init__(self, specs: Sequence[RunSpec], out: str | Path, *, retry_failed: bool = False,
                 final_codes: Iterable[int] = (0,)):
        self.specs = tuple(specs)
        self.out = Path(out)
        self.retry_failed = retry_failed
        #: exit codes whose record a rerun reuses (the outcome of the run's inputs); any other code (a bug,
        #: an interrupt, negative: killed by a signal) is run again. The engine knows no exit codes: the
        #: command line passes its table's (robarch_cli.exitcodes.FINAL); by default only success is final
        self.final_codes = frozenset(final_codes)
        self.outcomes: dict[str, RunOutcome] = {}  # run name -> outcome (cached or new)
        self.todo: list[RunSpec] = list(self.specs)
        self._by_key = {s.key: s for s in self.specs}  # keys hash JSON: computed once
        self._lock = None
        if self.out.exists() and not self.out.is_dir():
            raise InputError([Problem(str(self.out), "expected an output folder for the batch, found a file")])

    # -- steps

    def scan(self) -> list[RunSpec]:
        """Reuse every record whose key matches a spec and whose document is intact; returns what is left to run."""
        self.todo = []
        for spec in self.specs:
            cached = self._cached(spec)
            if cached is None:
                self.todo.append(spec)
            else:
                self.outcomes[spec.name] = cached
        return list(self.todo)

    def record(self, outcome: RunOutcome) -> RunOutcome:
        """Write the document (solved runs), then the record, each atomically."""
        doc_name = f"{outcome.name}.json"
        digest = None
        spec = self._by_key[outcome.key]
        self.outcomes[outcome.name] = outcome
        self.todo = [s for s in self.todo if s is not spec]
        if outcome.exit_code not in self.final_codes:  # run again next time: nothing of it is kept
            return outcome
        if outcome.document is not None:
            write_file(self.out / doc_name, outcome.document)
            digest = hashlib.sha256(outcome.document).hexdigest()
        else:
            (self.out / doc_name).unlink(missing_ok=True)  # an older version's plan is not this run's
        rec = {"format": RECORD_FORMAT, "key": outcome.key, "name": outcome.name, "design": spec.design,
               "design_file": spec.design_file.path, "experiment": spec.experiment, "variant": spec.variant,
               "options": dict(spec.options), "seed": spec.seed, "version": spec.version,
               "exit_code": outcome.exit_code, "status": outcome.status,
               "document": doc_name if digest else None, "document_sha256": digest,
               "diagnosis": outcome.diagnosis, "message": outcome.message,
               "elapsed_s": round(outcome.elapsed_s, 3), "worker": outcome.worker}
        write_file(self.out / RECORDS / f"{outcome.key}.json", json.dumps(rec, indent=1) + "\n")
        return outcome

    def run(self, backend: Any, runner: Runner, *, on_outcome: Callable[[RunOutcome], None] | None = None) -> "Summary":
        """Scan, run what is left on ``backend``, record each outcome as it arrives."""
        self.lock()
        try:
            todo = self.scan()
            if on_outcome:
                for s in self.specs:
                    if s.name in self.outcomes:
                        on_outcome(self.outcomes[s.name])
            try:
                for outcome in backend.run(runner, todo):
                    self.record(outcome)
                    if on_outcome:
                        on_outcome(outcome)
            except BaseException:
                backend.close(terminate=True)
                raise
            return self.summary()
        finally:
            self.unlock()

    def summary(self) -> "Summary":
        rows = []
        for s in self.specs:
            o = self.outcomes.get(s.name)
            rows.append(SummaryRow.of(s, o, self.out))
        return Summary(tuple(rows), str(self.out))

    def write_summary(self) -> list[Path]:
        s = self.summary()
        return [write_file(self.out / "summary.json", json.dumps(s.to_json(), indent=1) + "\n"),
                write_file(self.out / "summary.csv", s.to_csv())]

    # -- one folder, one batch at a time

    def lock(self) -> None:
        try:
            (self.out / RECORDS).mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError([Problem(str(self.out), f"cannot create the batch folder: {exc.strerror}")]) from None
        try:
            import fcntl
        except ImportError:  # no advisory locks on this platform: one batch per folder is then the user's care
            return
        fh = open(self.out / RECORDS / "lock", "a+")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            raise InputError([Problem(str(self.out), "expected a batch folder no other batch is using, found one in use")]) from None
        self._lock = fh

    def unlock(self) -> None:
        if self._lock is not None:
            self._lock.close()
            self._lock = None

    # -- helpers

    def _cached(self, spec: RunSpec) -> RunOutcome | None:
        path = self.out / RECORDS / f"{spec.key}.json"
        rec = _read_record(path)
        if rec is None or rec.get("key") != spec.key:
            return None
        code = rec.get("exit_code")
        if code not in self.final_codes or (code != 0 and self.retry_failed):
            return None
        doc = None
        if rec.get("document"):
            try:
                doc = (self.out / f"{spec.name}.json").read_bytes()
            except OSError:
                return None
            if hashlib.sha256(doc).hexdigest() != rec.get("document_sha256"):
                return None  # the document was edited or replaced since: plan again
        elif code == 0:
            return None
        return RunOutcome(spec.key, spec.name, code, rec.get("status", ""), doc, rec.get("diagnosis"),
                          rec.get("message", ""), float(rec.get("elapsed_s", 0.0)), rec.get("worker", ""), cached=True)


@dataclass(frozen=True, slots=True)
class SummaryRow:
    name: str
    key: str
    design: str
    experiment: str
    variant: str | None
    seed: int
    exit_code: int | None  # None: not run (the batch stopped before it)
    status: str
    steps: int | None
    counts: dict | None
    elapsed_s: float | None
    cached: bool
    document: str | None
    diagnosis: Any
    message: str

    @staticmethod
    def of(spec: RunSpec, o: RunOutcome | None, out: Path) -> "SummaryRow":
        steps = counts = None
        if o is not None and o.document is not None:
            try:
                doc = json.loads(o.document)
                steps = len(doc.get("actions") or []) or None
                counts = doc.get("counts")
            except ValueError:
                pass
        return SummaryRow(spec.name, spec.key, spec.design, spec.experiment, spec.variant, spec.seed,
                          None if o is None else o.exit_code, "not_run" if o is None else o.status, steps, counts,
                          None if o is None else round(o.elapsed_s, 3), bool(o and o.cached),
                          f"{spec.name}.json" if o is not None and o.document is not None else None,
                          None if o is None else o.diagnosis, "" if o is None else o.message)


CSV_COLUMNS = ("name", "design", "experiment", "variant", "seed", "exit_code", "status", "steps",
               "assemble", "gripper", "clamp", "elapsed_s", "cached", "document", "message")


@dataclass(frozen=True, slots=True)
class Summary:
    rows: tuple[SummaryRow, ...]
    out: str

    @property
    def solved(self) -> int:
        return sum(r.exit_code == 0 for r in self.rows)

    @property
    def failed(self) -> list[SummaryRow]:
        return [r for r in self.rows if r.exit_code != 0]

    @property
    def computed(self) -> int:
        return sum(r.exit_code is not None and not r.cached for r in self.rows)

    def to_json(self) -> dict:
        return {"format": BATCH_FORMAT, "out": self.out, "version": __version__, "runs": len(self.rows),
                "solved": self.solved, "failed": len(self.failed), "computed": self.computed,
                "cached": sum(r.cached for r in self.rows),
                "rows": [{k: getattr(r, k) for k in SummaryRow.__slots__} for r in self.rows]}

    def to_csv(self) -> str:
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(CSV_COLUMNS)
        for r in self.rows:
            c = r.counts or {}
            w.writerow([r.name, r.design, r.experiment, r.variant or "", r.seed, "" if r.exit_code is None else r.exit_code,
                        r.status, r.steps or "", c.get("assemble", ""), c.get("gripper", ""), c.get("clamp", ""),
                        "" if r.elapsed_s is None else r.elapsed_s, int(r.cached), r.document or "",
                        r.message.splitlines()[-1] if r.message else ""])
        return buf.getvalue()


def _read_record(path: Path) -> dict | None:
    """A run record, or None when the file is unreadable, not JSON, or not a record (damaged or foreign files in
    the records folder are skipped: the run is planned again)."""
    try:
        rec = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError):
        return None
    if (not isinstance(rec, dict) or rec.get("format") != RECORD_FORMAT or not isinstance(rec.get("key"), str)
            or not isinstance(rec.get("name"), str)):
        return None
    return rec


def read_batch_folder(folder: str | Path) -> list[dict]:
    """The run records of a batch folder (as written by :meth:`Batch.record`), sorted by run name."""
    d = Path(folder)
    recs_dir = d / RECORDS
    if not recs_dir.is_dir():
        raise InputError([Problem(str(d), f"expected a batch folder (with {RECORDS}/ written by 'robarch plan ... --out DIR'), "
                                          "found a folder without one")])
    recs = []
    for p in sorted(recs_dir.glob("*.json")):
        rec = _read_record(p)
        if rec is not None:
            recs.append(rec)
    # several records may name one run (an older design version): the last batch's summary
    # says which keys are current; without one, the document on disk decides
    try:
        current = {r["key"] for r in json.loads((d / "summary.json").read_text(encoding="utf-8"))["rows"]}
    except (OSError, ValueError, KeyError, TypeError):
        current = None
    latest: dict[str, dict] = {}
    for rec in recs:
        if current is not None and rec.get("key") not in current:
            continue
        doc = d / f"{rec['name']}.json"
        if rec.get("document_sha256"):
            try:
                if hashlib.sha256(doc.read_bytes()).hexdigest() != rec["document_sha256"]:
                    continue
            except OSError:
                continue
        latest.setdefault(rec["name"], rec)
    return [latest[k] for k in sorted(latest)]
