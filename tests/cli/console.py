"""How the CLI tests start robarch as users do: the installed console script beside this interpreter,
or ``python -m robarch_cli.main`` where the package is not installed with its scripts."""

from __future__ import annotations

import sys
from pathlib import Path


def console_script() -> list[str]:
    """The command line that runs ``robarch`` (the arguments follow it)."""
    script = Path(sys.executable).parent / "robarch"
    return [str(script)] if script.exists() else [sys.executable, "-m", "robarch_cli.main"]
