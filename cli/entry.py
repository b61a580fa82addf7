"""The ``robarch`` console script: signal handlers first, then everything else.

This module imports only the standard library's ``sys`` and :mod:`robarch_cli.interrupt`
before installing the SIGINT/SIGTERM handler, so a Ctrl-C at start-up ends
with ``error: interrupted`` and exit 130, never a traceback.
"""

from __future__ import annotations

import sys

#: True once :func:`run` started: the command has a process of its own (the console script,
#: ``python -m cli.main``), so ``--timeout`` may count from the process start
OWN_PROCESS = False


def run(argv: list[str] | None = None) -> None:
    global OWN_PROCESS
    from robarch_cli.interrupt import STOP

    STOP.install()
    OWN_PROCESS = True
    try:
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
        sys.stderr.write(f"error: interrupted ({STOP.name}); nothing written\n")
        sys.exit(STOP.nothing_written_code())
