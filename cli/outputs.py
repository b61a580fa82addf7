"""Output paths checked before any work: a run that cannot write its result
fails within a second (exit 2, ``cannot write --out X: permission denied``)
instead of after minutes of planning.

A check creates and removes a probe file in the folder the output will land
in (or its nearest existing ancestor, which the writers create folders in):
that answers for permissions, read-only file systems and privileges alike,
where ``os.access`` is wrong for root and for read-only mounts.
"""

from __future__ import annotations

import errno
import os
from pathlib import Path

from robarch.errors import UnwritableOutput

_REASONS = {errno.EACCES: "permission denied", errno.EPERM: "permission denied", errno.EROFS: "read-only file system",
            errno.ENOTDIR: "a path component is a file, not a folder", errno.ENOSPC: "no space left on device",
            errno.ENAMETOOLONG: "file name too long"}


def _reason(exc: OSError) -> str:
    return _REASONS.get(exc.errno or 0, exc.strerror or str(exc)).lower()


def _existing_ancestor(path: Path, option: str, shown: str) -> Path:
    """The nearest existing ancestor of ``path``; it must be a folder."""
    p = path.parent
    while True:
        if p.exists():
            if not p.is_dir():
                raise UnwritableOutput(option, shown, f"{p} is a file, not a folder")
            return p
        if p.parent == p:
            return p
        p = p.parent


def _probe(folder: Path, option: str, shown: str) -> None:
    probe = folder / f".robarch-probe-{os.getpid()}"
    try:
        fd = os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except FileExistsError:
        return
    except OSError as exc:
        raise UnwritableOutput(option, shown, _reason(exc)) from None
    os.close(fd)
    os.unlink(probe)


def check_file(option: str, path: str | os.PathLike[str]) -> None:
    """``path`` can be written as a file (replacing one that exists)."""
    shown = str(path)
    p = Path(path).absolute()
    if p.is_dir():
        raise UnwritableOutput(option, shown, "it is a folder")
    if p.exists() and not os.access(p, os.W_OK) and os.geteuid() != 0:
        raise UnwritableOutput(option, shown, "permission denied")
    _probe(p.parent if p.parent.is_dir() else _existing_ancestor(p, option, shown), option, shown)


def check_dir(option: str, path: str | os.PathLike[str]) -> None:
    """``path`` can be made (or filled, when it exists) as an output folder."""
    shown = str(path)
    p = Path(path).absolute()
    if p.exists():
        if not p.is_dir():
            raise UnwritableOutput(option, shown, "it is a file, not a folder")
        _probe(p, option, shown)
        return
    # the writers build the folder beside its final place, then rename it
    _probe(_existing_ancestor(p, option, shown), option, shown)
