"""Writing outputs all-or-nothing: every text is produced before anything is
written, files land through a temporary name and ``os.replace``, and a new
output folder appears only once complete."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from robarch.errors import InputError, Problem


def write_tree(out: str | Path, files: dict[str, str | bytes]) -> list[Path]:
    """Write ``files`` (relative path → text or bytes) under ``out`` atomically.

    If ``out`` does not exist, the whole folder is built beside it and renamed
    into place; if it exists, each file is replaced atomically.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError([Problem(str(out), "expected an output folder, found a file")])
    parent = out.parent if str(out.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError([Problem(str(out), f"cannot create output folder: {exc.strerror}")]) from None
    fresh = not out.exists()
    stage = _fresh_name(parent, out.name)
    os.mkdir(stage)  # mode 0o777 less the umask, like any folder the user makes
    try:
        for rel, data in files.items():
            path = stage / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            if isinstance(data, bytes):
                path.write_bytes(data)
            else:
                path.write_text(data, encoding="utf-8", newline="\n")
        if fresh:
            os.replace(stage, out)
        else:
            for rel in files:
                target = out / rel
                target.parent.mkdir(parents=True, exist_ok=True)
                os.replace(stage / rel, target)
    except OSError as exc:
        raise InputError([Problem(str(out), f"cannot write output: {exc.strerror}")]) from None
    finally:
        if stage.exists():
            shutil.rmtree(stage, ignore_errors=True)
    return [out / rel for rel in files]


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
