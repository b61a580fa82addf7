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
    r = CliRunner().invoke(main, args)
    assert r.exit_code == 2, r.output
    assert "Traceback" not in r.output
