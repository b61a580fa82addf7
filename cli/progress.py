"""Progress a person can read, on stderr.

* On a terminal (and without ``NO_COLOR``/``-q``): a rich spinner line, shown
  from the start, with the phase, counts and the best plan so far; each plan
  found stays as a line above it.
* In a pipe, with ``NO_COLOR`` or ``TERM=dumb``: plain timestamped lines
  without control characters — phase changes, plans found and a line at most
  every :data:`PLAIN_EVERY` seconds otherwise (nothing for runs shorter than
  ``delay``).
* ``-v``: every message of the planner (the detailed log), plain lines.
* ``-q``: nothing.

Every callback first calls :meth:`robarch_cli.interrupt.Stop.check`, so a signal a
dependency swallowed still stops the run at the next report.
"""

from __future__ import annotations

import time
from typing import Any

from robarch_cli.interrupt import STOP
from robarch_cli.terminal import Terminal

PLAIN_EVERY = 5.0


class Reporter:
    def __init__(self, term: Terminal, *, enabled: bool = True, delay: float = 1.0, title: str = "planning") -> None:
        self.term = term
        self.enabled = enabled and term.verbosity >= 0
        self.verbose = term.verbosity > 0
        self.live = self.enabled and not term.plain and not self.verbose
        self.delay = delay
        self.title = title
        self.t0 = time.perf_counter()
        self.last_line = -1e9
        self.phase = ""
        self.counts = ""
        self.text = ""
        self.best_text = ""
        self.plans = 0
        self._status: Any = None

    # -- context ------------------------------------------------------------------------------
    def __enter__(self) -> "Reporter":
        if self.live:
            self._status = self.term.err.status(_LiveText(self), spinner="dots")
            self._status.start()
        return self

    def __exit__(self, *exc: object) -> None:
        if self._status is not None:
            self._status.stop()
            self._status = None

    # -- output -------------------------------------------------------------------------------
    def elapsed(self) -> float:
        return time.perf_counter() - self.t0

    def _render(self) -> str:
        parts = [f"{self.elapsed():5.1f} s", self.phase or self.title]
        if self.counts:
            parts.append(self.counts)
        if self.best_text:
            parts.append(self.best_text)
        line = " · ".join(parts)
        if self.text:
            line += f" — {self.text[:100]}"
        return line

    def _line(self, text: str, *, force: bool = False) -> None:
        now = self.elapsed()
        if self.live:
            if force:
                self.term.err.print(f"{now:6.1f} s  {text}", markup=False, highlight=False)
            return
        if self.verbose or (now >= self.delay and (force or now - self.last_line >= PLAIN_EVERY)):
            self.last_line = now
            self.term.err.print(f"[{now:6.1f} s] {text}", markup=False, highlight=False, soft_wrap=True)

    # -- callbacks ----------------------------------------------------------------------------
    def message(self, text: str) -> None:
        """A symbolic planner's progress message."""
        STOP.check()
        if not self.enabled:
            return
        self.text = text
        self.phase = text.split(":", 1)[0] if text.startswith(("anytime", "symmetry")) else (self.phase or "search")
        self._line(text, force=self.verbose or text.startswith("plan found"))

    def best(self, cost: float, steps: int) -> None:
        self.plans += 1
        self.best_text = f"best cost {cost:g} ({steps} steps, {self.plans} plan{'s' if self.plans != 1 else ''})"

    def tamp(self, p: Any) -> None:
        """A :class:`robarch.tamp.Progress` report."""
        if p.phase != "done":  # the loop's own last report, also after an interrupt
            STOP.check()
        if not self.enabled:
            return
        counts = [f"level {p.level}"]
        total = getattr(p, "instances_total", None)
        if total:
            counts.append(f"samplers {getattr(p, 'instances_done', 0)}/{total}")
        counts += [f"samples {p.samples}", f"checks {p.checks}", f"searches {p.searches}"]
        improvements = getattr(p, "improvements", 0)
        if improvements:
            counts.append(f"improvements {improvements}")
        best = getattr(p, "best_cost", None)
        if best is not None:
            self.best_text = f"best cost {best:g}"
        new_phase = p.phase != self.phase
        self.phase, self.counts, self.text = p.phase, " · ".join(counts), p.message
        line = f"{p.phase}: {self.counts}" + (f" · {self.best_text}" if self.best_text else "") + (f" — {p.message}" if p.message else "")
        important = new_phase or "rejected" in (p.message or "") or p.phase in ("done", "certify")
        self._line(line, force=self.verbose or important)

    def note(self, text: str) -> None:
        """A new phase of a command (one line in a pipe, the spinner's text on a terminal)."""
        STOP.check()
        if not self.enabled:
            return
        self.phase, self.counts, self.text = text, "", ""
        self._line(text, force=True)

    def step(self, what: str, done: int, total: int) -> None:
        """A counted phase (movements exported, scenes rendered)."""
        STOP.check()
        if not self.enabled:
            return
        self.phase, self.counts = what, f"{done}/{total}"
        self._line(f"{what} {done}/{total}", force=self.verbose or done in (0, total))


class _LiveText:
    """The spinner's text, rendered afresh at every refresh (the elapsed time keeps moving
    while the planner is busy between reports)."""

    def __init__(self, reporter: Reporter) -> None:
        self.reporter = reporter

    def __rich__(self):
        from rich.text import Text

        return Text(self.reporter._render(), no_wrap=True, overflow="ellipsis")


def progress_for(term: Terminal, *, enabled: bool = True, delay: float = 1.0, title: str = "planning") -> Reporter:
    return Reporter(term, enabled=enabled, delay=delay, title=title)
