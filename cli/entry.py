"""The ``robarch`` console script: signal handlers first, then everything else.

Start-up path, in order: the interpreter (and its ``site``), this package's
empty ``__init__``, this module (``sys`` only) and :mod:`robarch_cli.interrupt`
(the built-in ``_signal`` only); then the SIGINT/SIGTERM handler is installed,
and only then click, rich and robarch are imported. A Ctrl-C from that moment
ends with ``error: interrupted`` and exit 130, never a traceback; one during
the two small imports before it is caught here too. What comes before (the
interpreter's own start) is out of robarch's hands: docs/cli.md gives the
window measured.
"""

from __future__ import annotations

import sys

#: True once :func:`run` started: the command has a process of its own (the console script,
#: ``python -m robarch_cli.main``), so ``--timeout`` may count from the process start
OWN_PROCESS = False


def command_deadline(timeout: float | None):
    """The :class:`robarch.deadline.Deadline` of a command's ``--timeout``: from the process start in a
    process of its own (reading, generating and grounding count against it: exit 11), from now for
    in-process callers (click's test runner, an embedding program)."""
    from robarch.deadline import Deadline

    return Deadline.for_command(timeout) if OWN_PROCESS else Deadline.after(timeout)


def run(argv: list[str] | None = None) -> None:
    global OWN_PROCESS
    STOP = None
    try:  # one block from the first line: a KeyboardInterrupt anywhere in it ends here
        from robarch_cli.interrupt import STOP

        STOP.install()
        OWN_PROCESS = True
        import click

        from robarch_cli.main import main

        STOP.check()
        try:
            code = main.main(args=argv, prog_name="robarch", standalone_mode=False)
        except click.exceptions.Abort as exc:  # click turns KeyboardInterrupt into Abort
            if STOP.requested or isinstance(exc.__cause__, KeyboardInterrupt):
                raise KeyboardInterrupt from None
            raise
        except click.ClickException as exc:
            exc.show()
            sys.exit(exc.exit_code)
        STOP.check()
        sys.exit(code if isinstance(code, int) else 0)
    except KeyboardInterrupt:
        if STOP is None:  # Python's own handler raised it, before robarch's was in place
            sys.stderr.write("error: interrupted (SIGINT); nothing written\n")
            sys.exit(130)
        sys.stderr.write(f"error: interrupted ({STOP.name}); nothing written\n")
        sys.exit(STOP.nothing_written_code())
    except Exception:
        # a signal whose KeyboardInterrupt Python wrapped in another error while a subcommand's modules were
        # imported (a class body's __set_name__ gives RuntimeError, an extension module ImportError): the
        # same interruption, as the commands' own wrapper (robarch_cli.terminal) treats it
        if STOP is None or not STOP.requested:
            raise
        sys.stderr.write(f"error: interrupted ({STOP.name}); nothing written\n")
        sys.exit(STOP.nothing_written_code())
