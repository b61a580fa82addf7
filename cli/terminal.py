"""One object owns terminal output: rich consoles for stdout and stderr,
honouring ``NO_COLOR`` and non-TTY streams, verbosity (``-q``/``-v``), and the
turning of library errors into one clear message and the exit code of
:mod:`robarch_cli.exitcodes`."""

from __future__ import annotations

import functools
import json
import math
import os
import sys
from typing import Any, Callable

import click

from robarch_cli import exitcodes
from robarch_cli.interrupt import STOP
from robarch.errors import RobarchError


class Terminal:
    """stdout and stderr consoles, created on first use (rich costs ~80 ms to import).

    ``verbosity``: -1 quiet (errors and results only), 0 normal, 1 verbose (the
    detailed log)."""

    def __init__(self, verbosity: int = 0) -> None:
        self.verbosity = verbosity

    @functools.cached_property
    def out(self):
        from rich.console import Console

        return Console(soft_wrap=True, highlight=False)

    @functools.cached_property
    def err(self):
        from rich.console import Console

        return Console(stderr=True, soft_wrap=True, highlight=False)

    @property
    def plain(self) -> bool:
        """Plain lines on stderr: not a terminal, NO_COLOR set, TERM=dumb, or -q."""
        return (self.verbosity < 0 or bool(os.environ.get("NO_COLOR")) or os.environ.get("TERM") == "dumb"
                or not sys.stderr.isatty())

    def json(self, data: Any) -> None:
        click.echo(json.dumps(data, indent=2, sort_keys=False))

    def error(self, message: str) -> None:
        self.err.print(f"[bold red]error[/]: {message}", markup=True, highlight=False)

    def warning(self, message: str) -> None:
        if self.verbosity >= 0:
            self.err.print(f"[yellow]warning[/]: {message}", markup=True, highlight=False)

    def info(self, message: str) -> None:
        """A line on stderr unless -q."""
        if self.verbosity >= 0:
            self.err.print(message, markup=False, highlight=False)


class FiniteFloat(click.FloatRange):
    """A float option within a range that refuses ``nan`` and ``inf`` (``float()`` reads both; click's
    FloatRange lets them through: ``--timeout nan`` would otherwise be a time limit, ``--weight nan`` a weight)."""

    name = "finite float"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        rv = super().convert(value, param, ctx)
        if rv is not None and not math.isfinite(rv):
            self.fail(f"expected a finite number, found {value!r}", param, ctx)
        return rv


def verbosity_options(fn: Callable[..., Any]) -> Callable[..., Any]:
    """``-q/--quiet`` and ``-v/--verbose`` for a command (read by :func:`guarded`)."""
    fn = click.option("--verbose", "-v", count=True, show_default=False,
                       help="More detail on stderr: the full progress log.")(fn)
    fn = click.option("--quiet", "-q", count=True, show_default=False,
                       help="Only errors and results (no progress, no warnings).")(fn)
    return fn


def examples(*lines: str) -> str:
    """An "Examples" block for a command's ``--help`` (click keeps \b blocks as written)."""
    return "\b\nExamples:\n" + "\n".join(f"  {line}" for line in lines)


def _problems(exc: RobarchError):
    return getattr(exc, "problems", None) or ()


def _with_file(where: str, source: str | None) -> str:
    """``where`` with the file in front when it is a bare JSON path (every error line names its file)."""
    if not source or where.startswith(source) or where.startswith("--") or ":" in where.split(" ")[0]:
        return where
    return f"{source}: {where}"


def guarded(fn: Callable[..., int | None]) -> Callable[..., None]:
    """Run a command body; turn robarch errors into messages and exit codes.

    The body gets a :class:`Terminal` (built from the ``verbosity`` keyword,
    popped here) and returns an exit code (or None for 0). Errors with located
    problems print one line per problem; every error's code comes from
    :func:`robarch_cli.exitcodes.code_for_error`. ``KeyboardInterrupt`` that reaches
    here means nothing was written: exit 130 (143 for SIGTERM), and so does any
    other exception raised after a signal arrived (the interrupt surfacing as
    an ImportError in an extension's import). Anything else is a bug: exit 1
    with a short note.
    """

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> None:
        verbosity = kwargs.pop("verbose", 0) - kwargs.pop("quiet", 0)
        term = Terminal(max(-1, min(1, verbosity)))
        try:
            STOP.check()
            code = fn(term, *args, **kwargs)
        except RobarchError as exc:
            problems = _problems(exc)
            source = getattr(exc, "source", None)
            for problem in problems:
                where = _with_file(str(problem.where), source)
                if getattr(problem, "severity", "error") == "warning":
                    term.warning(f"{where}: {problem.message}")
                else:
                    term.error(f"{where}: {problem.message}")
            if not problems:
                term.error(str(exc))
            sys.exit(exitcodes.code_for_error(exc))
        except (click.exceptions.Exit, click.ClickException):
            raise
        except KeyboardInterrupt:
            term.error(f"interrupted ({STOP.name}); nothing written")
            sys.exit(STOP.nothing_written_code())
        except Exception as exc:  # a bug: say so briefly; ROBARCH_DEBUG=1 shows the traceback
            if STOP.requested:
                # a signal arrived and its KeyboardInterrupt surfaced as another error: an extension module's
                # import interrupted half-way raises ImportError (numpy's "multiarray failed to import")
                term.error(f"interrupted ({STOP.name}); nothing written")
                sys.exit(STOP.nothing_written_code())
            if os.environ.get("ROBARCH_DEBUG"):
                raise
            term.error(f"internal error ({type(exc).__name__}: {exc}); please report it "
                       "(ROBARCH_DEBUG=1 shows the traceback)")
            sys.exit(exitcodes.INTERNAL)
        sys.exit(code or exitcodes.OK)

    return wrapper
