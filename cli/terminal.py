"""One object owns terminal output: rich consoles for stdout and stderr,
honouring ``NO_COLOR`` and non-TTY streams, and the mapping from library
errors to one clear message and a documented exit code."""

from __future__ import annotations

import functools
import json
import os
import sys
from typing import Any, Callable

import click

from cli import exitcodes
from robarch.errors import InputError, RobarchError


class Terminal:
    """stdout and stderr consoles, created on first use (rich costs ~80 ms to import)."""

    @functools.cached_property
    def out(self):
        from rich.console import Console

        return Console(soft_wrap=True, highlight=False)

    @functools.cached_property
    def err(self):
        from rich.console import Console

        return Console(stderr=True, soft_wrap=True, highlight=False)

    def json(self, data: Any) -> None:
        click.echo(json.dumps(data, indent=2, sort_keys=False))

    def error(self, message: str) -> None:
        self.err.print(f"[bold red]error[/]: {message}", markup=True, highlight=False)

    def warning(self, message: str) -> None:
        self.err.print(f"[yellow]warning[/]: {message}", markup=True, highlight=False)


def guarded(fn: Callable[..., int | None]) -> Callable[..., None]:
    """Run a command body; turn robarch errors into messages and exit codes.

    The body returns an exit code (or None for 0). ``InputError`` prints one
    line per problem and exits 2; other ``RobarchError`` exit 2 as well with
    their message. Anything else is a bug: exit 1 with a short note.
    """

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> None:
        term = Terminal()
        try:
            code = fn(term, *args, **kwargs)
        except InputError as exc:
            for problem in exc.problems:
                if problem.severity == "warning":
                    term.warning(f"{problem.where}: {problem.message}")
                else:
                    term.error(f"{problem.where}: {problem.message}")
            sys.exit(exitcodes.BAD_INPUT)
        except RobarchError as exc:
            term.error(str(exc))
            sys.exit(getattr(exc, "exit_code", exitcodes.BAD_INPUT))
        except click.exceptions.Exit:
            raise
        except click.ClickException:
            raise
        except KeyboardInterrupt:
            term.error("interrupted")
            sys.exit(130)
        except Exception as exc:  # a bug: say so briefly; ROBARCH_DEBUG=1 shows the traceback
            if os.environ.get("ROBARCH_DEBUG"):
                raise
            term.error(f"internal error ({type(exc).__name__}: {exc}); please report it "
                       "(ROBARCH_DEBUG=1 shows the traceback)")
            sys.exit(exitcodes.INTERNAL)
        sys.exit(code or exitcodes.OK)

    return wrapper
