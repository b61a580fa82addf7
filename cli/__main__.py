"""``python -m robarch_cli``: the console script's start-up path (signal handlers before click)."""

from robarch_cli.entry import run

run()
