"""Packaging: the explicit package list in pyproject.toml covers every package
folder, and the command line is importable as ``robarch_cli`` (not ``cli``)."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    tomllib = None


def _project() -> dict:
    if tomllib is None:
        pytest.skip("tomllib needs Python 3.11")
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def test_package_list_matches_folders():
    tool = _project()["tool"]["setuptools"]
    listed = set(tool["packages"])
    found = {
        ".".join(p.parent.relative_to(ROOT).parts)
        for p in (ROOT / "robarch").rglob("__init__.py")
        if "__pycache__" not in p.parts
    }
    # data folders (no __init__.py) are listed so their files install
    found |= {".".join(p.relative_to(ROOT).parts) for p in (ROOT / "robarch" / "data").rglob("*") if p.is_dir()}
    found |= {"robarch.data", "robarch_cli"}
    assert listed == found
    assert tool["package-dir"] == {"robarch_cli": "cli"}


def test_console_script_points_at_robarch_cli():
    scripts = _project()["project"]["scripts"]
    module, _, func = scripts["robarch"].partition(":")
    assert module.startswith("robarch_cli.")
    assert callable(getattr(importlib.import_module(module), func))


def test_no_module_imports_the_bare_cli_name():
    offenders = []
    for folder in ("robarch", "cli", "tests", "bench", "tools"):
        for path in (ROOT / folder).rglob("*.py"):
            if path == Path(__file__):
                continue
            text = path.read_text(encoding="utf-8")
            for needle in ("from cli.", "from cli import", "import cli.", '"cli.main"'):
                if needle in text:
                    offenders.append(f"{path.relative_to(ROOT)}: {needle}")
    assert offenders == []
