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
