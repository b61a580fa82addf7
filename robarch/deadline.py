"""A wall-clock deadline passed down, as a keyword option, to every phase whose work grows with
the input (loading and validating a design, contacts, grounding), so ``--timeout`` holds before
the search starts as well as during it.

``Deadline.check(phase)`` raises :class:`TimeLimitReached` once the time is up; phases call it
every few hundred items, so it costs nothing measurable. ``Deadline.none()`` never expires.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from robarch.errors import RobarchError


class TimeLimitReached(RobarchError):
    """The deadline passed during ``phase``: no result, not a proof (exit code 11 on the CLI)."""

    def __init__(self, phase: str, seconds: float | None = None):
        self.phase = phase
        self.seconds = seconds
        limit = f" of {seconds:g} s" if seconds is not None else ""
        super().__init__(f"time limit{limit} reached while {phase}")


@dataclass(frozen=True, slots=True)
class Deadline:
    """``at``: a ``time.monotonic()`` instant, or None for no limit; ``seconds``: the limit as asked."""

    at: float | None = None
    seconds: float | None = None

    @classmethod
    def after(cls, seconds: float | None) -> Deadline:
        """The deadline ``seconds`` from now (None: no deadline)."""
        if seconds is None:
            return cls()
        return cls(time.monotonic() + float(seconds), float(seconds))

    @classmethod
    def for_command(cls, seconds: float | None) -> Deadline:
        """A command-line ``--timeout``: counted from the start of the process (interpreter start-up
        and imports included, as ``time`` measures the command) when the process is young, else
        from now (the command runs inside a longer-lived process: tests, a batch worker)."""
        if seconds is None:
            return cls()
        age = _process_age()
        lead = age if age is not None and age < YOUNG_PROCESS_S else 0.0
        return cls(time.monotonic() - lead + float(seconds), float(seconds))

    @classmethod
    def none(cls) -> Deadline:
        return cls()

    def remaining(self) -> float | None:
        """Seconds left (may be negative), None without a deadline."""
        return None if self.at is None else self.at - time.monotonic()

    def expired(self) -> bool:
        return self.at is not None and time.monotonic() >= self.at

    def check(self, phase: str) -> None:
        """Raise :class:`TimeLimitReached` naming ``phase`` if the deadline has passed."""
        if self.at is not None and time.monotonic() >= self.at:
            raise TimeLimitReached(phase, self.seconds)


NO_DEADLINE = Deadline()

#: a process younger than this (s) when a command starts is that command's own process
YOUNG_PROCESS_S = 5.0


def _process_age() -> float | None:
    """Seconds since this process started (Linux /proc), else None."""
    import os

    try:
        with open("/proc/self/stat", encoding="ascii") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        start = int(fields[19]) / os.sysconf("SC_CLK_TCK")  # field 22: start time, ticks since boot
        with open("/proc/uptime", encoding="ascii") as f:
            up = float(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return None
    return max(0.0, up - start)
