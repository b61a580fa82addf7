"""Files in and out.

Writing is all-or-nothing: every text is produced before anything is written,
files land through a temporary name and ``os.replace``, and a new output folder
appears only once complete. Reading JSON goes through :func:`parse_json` /
:func:`read_json`, which turn every hostile document into a located input error."""

from __future__ import annotations

import json
import math
import os
import re
import shutil
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robarch.errors import InputError, Problem


def write_tree(out: str | Path, files: dict[str, str | bytes]) -> list[Path]:
    """Write ``files`` (relative path → text or bytes) under ``out`` atomically.

    If ``out`` does not exist, the whole folder is built beside it and renamed
    into place; if it exists, each file is replaced atomically.
    """
    return write_trees({out: files})


def write_trees(trees: Mapping[str | Path, Mapping[str, str | bytes]]) -> list[Path]:
    """Several output folders (``--out`` and ``--render``), all or none: every tree is
    built beside its folder first, so a folder that cannot be written leaves every
    folder as it was; then each is moved into place as :func:`write_tree` does
    (renames, which do not fail for want of space). A folder inside another (or the
    same one twice) is written as part of the outer one."""
    merged: dict[Path, dict[str, str | bytes]] = {}
    for out in sorted(trees, key=lambda p: len(Path(p).resolve().parts)):  # outer folders first
        path = Path(out)
        outer = next((m for m in merged if _inside(path, m)), None)
        if outer is None:
            merged[path] = dict(trees[out])
        else:
            rel = path.resolve().relative_to(outer.resolve())
            merged[outer].update({str(rel / k): v for k, v in trees[out].items()})
    stages: list[tuple[Path, Path, bool, Mapping[str, str | bytes]]] = []
    try:
        for out, files in merged.items():
            stages.append(_stage(out, files))
        for out, stage, fresh, files in stages:
            try:
                if fresh:
                    os.replace(stage, out)
                else:
                    for rel in files:
                        target = out / rel
                        target.parent.mkdir(parents=True, exist_ok=True)
                        os.replace(stage / rel, target)
            except OSError as exc:
                raise InputError([Problem(str(out), f"cannot write output: {exc.strerror}")]) from None
        return [Path(out) / rel for out, files in trees.items() for rel in files]
    finally:
        for _, stage, _, _ in stages:
            if stage.exists():
                shutil.rmtree(stage, ignore_errors=True)


def _inside(a: Path, b: Path) -> bool:
    """``a`` is ``b`` or a folder below it."""
    try:
        a.resolve().relative_to(b.resolve())
    except ValueError:
        return False
    return True


def _stage(out: Path, files: Mapping[str, str | bytes]) -> tuple[Path, Path, bool, Mapping[str, str | bytes]]:
    """Build ``files`` in a hidden folder beside ``out``: (out, that folder, whether out is new, files)."""
    if out.exists() and not out.is_dir():
        raise InputError([Problem(str(out), "expected an output folder, found a file")])
    parent = out.parent if str(out.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError([Problem(str(out), f"cannot create output folder: {exc.strerror}")]) from None
    fresh = not out.exists()
    stage = _fresh_name(parent, out.name)
    try:
        os.mkdir(stage)  # mode 0o777 less the umask, like any folder the user makes
        for rel, data in files.items():
            path = stage / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            if isinstance(data, bytes):
                path.write_bytes(data)
            else:
                path.write_text(data, encoding="utf-8", newline="\n")
    except OSError as exc:
        if stage.exists():
            shutil.rmtree(stage, ignore_errors=True)
        raise InputError([Problem(str(out), f"cannot write output: {exc.strerror}")]) from None
    return out, stage, fresh, files


def _fresh_name(folder: Path, name: str) -> Path:
    """A hidden name beside ``name`` that does not exist yet."""
    for k in range(1000):
        candidate = folder / f".{name}.{os.getpid()}.{k}.tmp"
        if not candidate.exists():
            return candidate
    raise InputError([Problem(str(folder / name), "cannot find a free temporary name")])


def write_file(path: str | Path, data: str | bytes) -> Path:
    """Write one file atomically (temporary name in the same folder, then rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _fresh_name(path.parent, path.name)
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)  # permissions follow the umask
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode("utf-8") if isinstance(data, str) else data)
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise InputError([Problem(str(path), f"cannot write: {exc.strerror}")]) from None
    return path


# ---------------------------------------------------------------------------
# Reading JSON inputs safely
# ---------------------------------------------------------------------------
#
# Python's json module accepts ``NaN``/``Infinity``, reads ``1e400`` as infinity,
# recurses once per nesting level (RecursionError at ~1,000) and refuses integer
# literals over 4,300 digits with a ValueError.  Every JSON input of robarch goes
# through :func:`parse_json` instead, which answers each of those with a located
# :class:`InputError` (docs/fuzzing.md lists the limits and why).


@dataclass(frozen=True, slots=True)
class JsonLimits:
    """Limits of :func:`parse_json`.

    ``max_bytes``: the largest document read (a plan with every trajectory of a
    200-beam cell is ~40 MB); ``max_depth``: the deepest nesting of arrays and
    objects (robarch's own documents stay under 10); ``max_magnitude``: the
    largest absolute value of a number, 2**53, beyond which integers are no longer
    exact as floats (coordinates have their own, tighter range in the design
    schema); ``max_digits``: the longest integer literal read.
    """

    max_bytes: int = 256 * 2**20
    max_depth: int = 64
    max_magnitude: float = float(2**53)
    max_digits: int = 20


DEFAULT_JSON_LIMITS = JsonLimits()

_STRING_OR_BRACKET = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"|[\[\]{}]')
_SURROGATE_ESCAPE = re.compile(r"\\u[dD][89a-fA-F]")
_SURROGATE = re.compile("[\ud800-\udfff]")


class _BadNumber:
    """A number the document may not hold, kept for a located message."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text


def _line_col(text: str, offset: int) -> tuple[int, int]:
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


def _too_deep(text: str, max_depth: int) -> int | None:
    """Offset of the first bracket nested deeper than ``max_depth``, else None (strings skipped)."""
    if text.count("[") + text.count("{") <= max_depth:
        return None
    depth = 0
    for m in _STRING_OR_BRACKET.finditer(text):
        c = m.group()
        if c in "[{":
            depth += 1
            if depth > max_depth:
                return m.start()
        elif c in "]}":
            depth -= 1
    return None


def _describe_number(text: str) -> str:
    if text in ("NaN", "Infinity", "-Infinity"):
        return text
    if len(text) > 24:
        return f"a number literal of {len(text)} characters ({text[:12]}...)"
    return text


def json_path(parts: list[Any] | tuple[Any, ...]) -> str:
    """``beams[3].end[0]`` from ``["beams", 3, "end", 0]``; ``$`` for the root."""
    out = ""
    for p in parts:
        if isinstance(p, int):
            out += f"[{p}]"
        else:
            out += ("." if out else "") + str(p)
    return out or "$"


def nonfinite_problems(data: Any, *, prefix: str = "", root: tuple[Any, ...] = (),
                       max_depth: int | None = None) -> list[Problem]:
    """Every non-finite float (NaN, ±Infinity) in a structure built in code (dicts, lists,
    tuples), by JSON path: ``prefix + json_path(root + path)``; sorted by place.

    :func:`parse_json` refuses such numbers in a file; this walker is for values that did
    not come through it (a design built in Python, a plan's stored trajectories). With
    ``max_depth``, a container nested deeper than that below ``root`` is one problem and
    is not entered."""
    problems: list[Problem] = []
    stack: list[tuple[Any, tuple[Any, ...]]] = [(data, tuple(root))]
    while stack:
        node, path = stack.pop()
        if max_depth is not None and len(path) - len(root) > max_depth and isinstance(node, (dict, list, tuple)):
            problems.append(Problem(prefix + json_path(path), f"expected nesting at most {max_depth} deep, found deeper"))
            continue
        if isinstance(node, dict):
            stack.extend((v, (*path, k)) for k, v in node.items())
        elif isinstance(node, (list, tuple)):
            stack.extend((v, (*path, i)) for i, v in enumerate(node))
        elif isinstance(node, float) and not math.isfinite(node):
            found = "NaN" if node != node else ("Infinity" if node > 0 else "-Infinity")
            problems.append(Problem(prefix + json_path(path), f"expected a finite number, found {found}"))
    problems.sort(key=lambda p: p.where)
    return problems


def _value_problems(data: Any, limits: JsonLimits, prefix: str) -> list[Problem]:
    """Every number the limits refuse and every string with a lone surrogate, by JSON path."""
    problems: list[Problem] = []
    stack: list[tuple[Any, tuple[Any, ...]]] = [(data, ())]
    while stack:
        node, path = stack.pop()
        if isinstance(node, dict):
            for k, v in reversed(list(node.items())):
                if _SURROGATE.search(k):
                    problems.append(Problem(prefix + json_path(path), f"expected a key of valid Unicode, found a lone surrogate in {k!r}"))
                stack.append((v, (*path, k)))
        elif isinstance(node, list):
            for i in range(len(node) - 1, -1, -1):
                stack.append((node[i], (*path, i)))
        elif isinstance(node, _BadNumber):
            t = node.text
            what = "a finite number" if t in ("NaN", "Infinity", "-Infinity") else f"a number within ±{limits.max_magnitude:.6g}"
            problems.append(Problem(prefix + json_path(path), f"expected {what}, found {_describe_number(t)}"))
        elif isinstance(node, str) and _SURROGATE.search(node):
            problems.append(Problem(prefix + json_path(path), "expected a string of valid Unicode, found a lone surrogate"))
    if len(problems) > MAX_REPORTED:  # (in document order)
        rest = len(problems) - MAX_REPORTED
        problems = problems[:MAX_REPORTED] + [Problem(prefix + "$", f"... and {rest} more such values")]
    return problems


#: value problems listed one by one; beyond this, one line counts the rest
MAX_REPORTED = 20


def parse_json(text: str, source: str, *, limits: JsonLimits = DEFAULT_JSON_LIMITS, path_prefix: str | None = None) -> Any:
    """Parse a JSON input or raise a located :class:`InputError`.

    Syntax errors, nesting deeper than ``limits.max_depth`` and oversized input
    are located ``source:line:col``; non-finite numbers (``NaN``, ``Infinity``,
    ``1e400``), numbers beyond ``limits.max_magnitude`` and lone surrogates by
    JSON path, prefixed by ``path_prefix`` (default ``"<source>: "``; the design
    loader passes ``""``, its problems carry the file as ``InputError.source``).
    """
    prefix = f"{source}: " if path_prefix is None else path_prefix
    if len(text) > limits.max_bytes:
        raise InputError([Problem(source, f"expected at most {limits.max_bytes} characters of JSON, found {len(text)}")], source)
    deep = _too_deep(text, limits.max_depth)
    if deep is not None:
        line, col = _line_col(text, deep)
        raise InputError([Problem(f"{source}:{line}:{col}",
                                  f"expected JSON nested at most {limits.max_depth} deep, found deeper nesting")], source)
    flagged = False
    big = limits.max_magnitude

    def on_int(s: str) -> Any:
        nonlocal flagged
        digits = len(s) - (s[0] == "-")
        if digits > limits.max_digits:
            flagged = True
            return _BadNumber(s)
        v = int(s)
        if abs(v) > big:
            flagged = True
            return _BadNumber(s)
        return v

    def on_float(s: str) -> Any:
        nonlocal flagged
        v = float(s)
        if not math.isfinite(v) or abs(v) > big:
            flagged = True
            return _BadNumber(s)
        return v

    def on_constant(s: str) -> Any:
        nonlocal flagged
        flagged = True
        return _BadNumber(s)

    try:
        data = json.loads(text, parse_int=on_int, parse_float=on_float, parse_constant=on_constant)
    except json.JSONDecodeError as exc:
        raise InputError([Problem(f"{source}:{exc.lineno}:{exc.colno}", f"invalid JSON: {exc.msg}")], source) from None
    except (RecursionError, ValueError, MemoryError) as exc:  # guarded above; kept so no input is an internal error
        raise InputError([Problem(source, f"cannot read JSON: {type(exc).__name__}")], source) from None
    if flagged or _SURROGATE_ESCAPE.search(text):
        problems = _value_problems(data, limits, prefix)
        if problems:
            raise InputError(problems, source)
    return data


def read_text(path: str | Path, *, what: str, max_bytes: int | None = None) -> str:
    """The UTF-8 text of an input file; a missing, unreadable, oversized (``max_bytes``) file or a
    folder is an input error naming it: ``expected a <what>, found no such file``."""
    path = Path(path)
    try:
        if max_bytes is not None:
            size = path.stat().st_size
            if size > max_bytes:
                raise InputError([Problem(str(path), f"expected a {what} of at most {max_bytes} bytes, found {size}")], str(path))
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError([Problem(str(path), f"expected a {what}, found no such file")], str(path)) from None
    except IsADirectoryError:
        raise InputError([Problem(str(path), f"expected a {what}, found a folder")], str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError([Problem(str(path), f"cannot read {what}: {exc}")], str(path)) from None


def read_json(path: str | Path, *, what: str = "JSON file", limits: JsonLimits = DEFAULT_JSON_LIMITS,
              path_prefix: str | None = None) -> Any:
    """Read and parse a JSON file with :func:`parse_json`; a missing, unreadable or oversized file
    is an input error naming it."""
    text = read_text(path, what=what, max_bytes=limits.max_bytes)
    return parse_json(text, str(path), limits=limits, path_prefix=path_prefix)
