"""SIGINT and SIGTERM, from the first instruction of ``robarch`` to the last.

:func:`robarch_cli.entry.run` installs :data:`STOP`'s handler before anything heavy is
imported. The handler records the signal and raises ``KeyboardInterrupt``;
because some dependencies swallow it (trimesh wraps its optional imports in
``except BaseException``), the record stays and :meth:`Stop.check` raises
again at the next checkpoint (after imports, in every progress callback and
before outputs are written). Inside :meth:`Stop.deferred` (an atomic write in
progress) the handler only records; the caller checks afterwards.

Signal handlers are process-wide, so this is one object per process.
"""

from __future__ import annotations

import signal
from contextlib import contextmanager
from typing import Iterator


class Stop:
    def __init__(self) -> None:
        self.signum: int | None = None
        self._defer = 0

    def install(self) -> None:
        signal.signal(signal.SIGINT, self._handle)
        signal.signal(signal.SIGTERM, self._handle)

    def _handle(self, signum: int, frame: object) -> None:
        if self.signum is None:
            self.signum = signum
        if self._defer == 0:
            raise KeyboardInterrupt

    @property
    def requested(self) -> bool:
        return self.signum is not None

    def check(self) -> None:
        """Raise ``KeyboardInterrupt`` if a signal arrived (and was perhaps swallowed)."""
        if self.signum is not None and self._defer == 0:
            raise KeyboardInterrupt

    @contextmanager
    def deferred(self) -> Iterator[None]:
        """Signals only recorded while the block runs (call :meth:`check` after it)."""
        self._defer += 1
        try:
            yield
        finally:
            self._defer -= 1

    def commit(self) -> None:
        """The command's outputs are written: from now on a signal is only recorded
        and no longer changes the outcome (exit code, files)."""
        self._defer += 1

    @property
    def name(self) -> str:
        return "SIGTERM" if self.signum == signal.SIGTERM else "SIGINT"

    def nothing_written_code(self) -> int:
        from robarch_cli import exitcodes

        return exitcodes.TERMINATED if self.signum == signal.SIGTERM else exitcodes.INTERRUPTED


STOP = Stop()
