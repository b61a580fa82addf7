"""Number options refuse nan and inf (float() reads both) with exit 2 before any work."""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from robarch_cli.main import main

DESIGN = "fixtures/designs/frame3.json"


@pytest.mark.parametrize("args", [
    ["plan", DESIGN, "-e", "E05", "--timeout", "nan"],
    ["plan", DESIGN, "-e", "E05", "--timeout", "inf"],
    ["plan", DESIGN, "-e", "E05", "--timeout", "-1"],
    ["plan", DESIGN, "-e", "E05", "--search", "wastar", "--weight", "nan"],
    ["plan", DESIGN, "-e", "E05", "--search", "wastar", "--weight", "Infinity"],
    ["plan", DESIGN, "-e", "E06", "--clearance", "nan"],
    ["plan", DESIGN, "-e", "E06", "--clearance", "-inf"],
    ["export", "x.json", "--format", "json", "--out", "o", "--clearance", "inf"],
])
def test_non_finite_numbers_are_bad_input(args):
    """Refused by the option itself (before the files are read: export's x.json does not exist), naming it."""
    r = CliRunner().invoke(main, args)
    assert r.exit_code == 2, r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)
    option = next(a for a in args if a in ("--timeout", "--weight", "--clearance"))
    assert f"Invalid value for '{option}'" in r.output
    assert "expected a finite number" in r.output or "is not in the range" in r.output
