"""SIGINT and SIGTERM, from the first instruction of ``robarch`` to the last.

:func:`robarch_cli.entry.run` installs :data:`STOP`'s handler before anything heavy is
imported. The handler records the signal and raises ``KeyboardInterrupt``;
because some dependencies swallow it (trimesh wraps its optional imports in
``except BaseException``), the record stays and :meth:`Stop.check` raises
again at the next checkpoint (after imports, in every progress callback and
before outputs are written). Inside :meth:`Stop.deferred` (an atomic write in
progress) the handler only records; the caller checks afterwards.

This module is on the start-up path of every run (a signal before its handler
is installed gives Python's own traceback), so it imports nothing but the
interpreter's built-in ``_signal`` (and ``sys``): not ``signal`` (its ``enum`` import costs
milliseconds on a bare interpreter), not ``contextlib`` or ``typing``.

Signal handlers are process-wide, so this is one object per process.
"""

from __future__ import annotations

import sys

try:  # the built-in module behind ``signal`` (always there in CPython)
    import _signal as _sig
except ImportError:  # pragma: no cover - other interpreters
    import signal as _sig  # type: ignore[no-redef]

SIGINT: int = _sig.SIGINT
SIGTERM: int = _sig.SIGTERM


class Stop:
    def __init__(self) -> None:
        self.signum: int | None = None
        self._defer = 0
        self._unraisable_default = sys.__unraisablehook__

    def install(self) -> None:
        _sig.signal(SIGINT, self._handle)
        _sig.signal(SIGTERM, self._handle)
        self._unraisable_default = sys.unraisablehook
        sys.unraisablehook = self._unraisable

    def _unraisable(self, unraisable: object) -> None:
        """Python prints an exception raised where it cannot propagate (a weakref callback, a
        ``__del__``; importlib's module-lock callback is one during every import) as "Exception
        ignored in …" with a traceback. The handler's ``KeyboardInterrupt`` is not lost there:
        the record stays and :meth:`check` raises it again, so it is not printed either."""
        exc_type = getattr(unraisable, "exc_type", None)
        if self.signum is not None and isinstance(exc_type, type) and issubclass(exc_type, KeyboardInterrupt):
            return
        self._unraisable_default(unraisable)  # type: ignore[arg-type]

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

    def deferred(self) -> "_Deferred":
        """Signals only recorded while the ``with`` block runs (call :meth:`check` after it)."""
        return _Deferred(self)

    def commit(self) -> None:
        """The command's outputs are written: from now on a signal is only recorded
        and no longer changes the outcome (exit code, files)."""
        self._defer += 1

    @property
    def name(self) -> str:
        return "SIGTERM" if self.signum == SIGTERM else "SIGINT"

    def nothing_written_code(self) -> int:
        from robarch_cli import exitcodes

        return exitcodes.TERMINATED if self.signum == SIGTERM else exitcodes.INTERRUPTED


class _Deferred:
    """The context manager of :meth:`Stop.deferred` (a class: ``contextlib`` is not imported here)."""

    def __init__(self, stop: Stop) -> None:
        self.stop = stop

    def __enter__(self) -> None:
        self.stop._defer += 1

    def __exit__(self, *exc: object) -> None:
        self.stop._defer -= 1


STOP = Stop()
