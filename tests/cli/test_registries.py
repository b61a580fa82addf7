"""One registry per vocabulary: the CLI's choices come from (or equal) it, and docs/cli.md lists them."""

import re
from pathlib import Path

import click
import pytest

from robarch_cli.main import main

DOC = (Path(__file__).parents[2] / "docs" / "cli.md").read_text(encoding="utf-8")


def _choices(command: str, option: str) -> tuple[str, ...]:
    cmd = main.get_command(click.Context(main), command)
    param = next(p for p in cmd.params if p.name == option)
    assert isinstance(param.type, click.Choice)
    return tuple(param.type.choices)


def _documented(option: str) -> set[str]:
    """The values docs/cli.md gives for ``option`` (``--option a|b|c`` anywhere in the reference)."""
    found: set[str] = set()
    for m in re.finditer(re.escape(option) + r" ([A-Za-z0-9_|\\.-]+)", DOC):
        found |= {v.strip("\\") for v in m.group(1).split("|") if v}
    return found


def test_experiments():
    from robarch.generate.domains import EXPERIMENTS

    assert _choices("plan", "experiment") == EXPERIMENTS
    assert _choices("compare", "experiment") == EXPERIMENTS
    assert _choices("generate", "experiment") == (*EXPERIMENTS, "all")
    assert {f"E0{i}" for i in range(1, 7)} <= set(re.findall(r"E0[0-9]", DOC))


def test_searches_and_heuristics():
    from robarch.search import HEURISTICS, SEARCHES

    assert _choices("plan", "search") == SEARCHES
    assert _choices("plan", "heuristic") == tuple(HEURISTICS)
    assert _documented("--search") >= set(SEARCHES)
    assert _documented("--heuristic") >= set(HEURISTICS)


def test_export_formats():
    from robarch.export.views import VIEW_FORMATS
    from robarch.export.writers import WRITERS

    assert _choices("export", "fmt") == (*WRITERS, *VIEW_FORMATS)
    assert _documented("--format") >= set(_choices("export", "fmt"))


def test_compare_formats_and_action_groups():
    from robarch_cli.compare import GROUP_TITLES
    from robarch.plans import ACTION_GROUPS, GROUPS

    assert tuple(g for g, _ in GROUP_TITLES) == GROUPS == tuple(dict.fromkeys(ACTION_GROUPS.values()))
    assert _documented("--format") >= set(_choices("compare", "out_format"))


@pytest.mark.parametrize("name", ["generate", "plan", "compare", "export"])
def test_every_command_is_documented(name):
    assert f"## `robarch {name}`" in DOC
