"""The exit-code table: cli/exitcodes.py and docs/cli.md agree; every error class maps."""

import importlib
import pkgutil
import re
from pathlib import Path

import pytest

import robarch
from robarch_cli import exitcodes
from robarch.errors import InputError, InternalError, Problem, RobarchError
from robarch.plans import STATUSES

DOC = Path(__file__).parents[2] / "docs" / "cli.md"


def _doc_table() -> dict[int, str]:
    text = DOC.read_text(encoding="utf-8")
    section = text[text.index("## Exit codes"):text.index("### Beside Fast Downward")]
    rows = re.findall(r"^\| (\d+) \| ([a-z-]+) \|", section, flags=re.M)
    return {int(code): name for code, name in rows}


def test_docs_list_exactly_the_codes_of_the_table():
    assert _doc_table() == {code: name for code, (name, _) in exitcodes.CODES.items()}


def test_every_status_has_a_documented_code():
    assert set(exitcodes.STATUSES) == set(STATUSES)
    assert set(exitcodes.STATUSES.values()) <= set(exitcodes.CODES)
    text = DOC.read_text(encoding="utf-8")
    for status in STATUSES:
        assert f"`{status}`" in text


def _all_error_classes():
    for mod in pkgutil.walk_packages(robarch.__path__, "robarch."):
        try:
            importlib.import_module(mod.name)
        except ImportError:  # an optional extra that is not installed
            continue
    seen, todo = set(), [RobarchError]
    while todo:
        cls = todo.pop()
        for sub in cls.__subclasses__():
            if sub not in seen:
                seen.add(sub)
                todo.append(sub)
    return seen


def test_every_library_error_class_is_in_the_table_and_carries_no_number():
    classes = _all_error_classes()
    names = {f"{c.__module__}.{c.__qualname__}" for c in classes}
    assert set(exitcodes.ERRORS) - {"robarch.errors.RobarchError"} <= names
    for cls in classes:
        listed = [b for b in cls.__mro__ if f"{b.__module__}.{b.__qualname__}" in exitcodes.ERRORS]
        assert listed[0] is not RobarchError or cls is RobarchError, f"{cls} falls back to the base class"


@pytest.mark.parametrize("exc,code", [
    (InputError([Problem("x", "y")]), 2),
    (InternalError("bug"), 1),
    (RuntimeError("bug"), 1),
])
def test_code_for_error(exc, code):
    assert exitcodes.code_for_error(exc) == code


def test_tamp_internal_errors_and_budget_exhaustion():
    from robarch.plans import status_of
    from robarch.tamp import TampError, TampStatus

    assert exitcodes.code_for_error(TampError("internal error: ...")) == exitcodes.INTERNAL
    assert exitcodes.code_for_status(status_of(TampStatus.UNSOLVABLE, has_plan=False)) == exitcodes.LIMIT
    assert exitcodes.code_for_status(status_of(TampStatus.TIME_LIMIT, has_plan=True)) == exitcodes.STOPPED_EARLY


def test_the_cli_never_reads_codes_from_error_classes():
    for path in (Path(__file__).parents[2] / "cli").glob("*.py"):
        assert not re.search(r"getattr\(\s*\w+\s*,\s*[\"']exit_code", path.read_text(encoding="utf-8")), path


def test_final_codes_are_outcomes_of_the_inputs():
    """A batch reuses the record of these codes (robarch.batch.Batch final_codes): never a bug or an interrupt."""
    assert exitcodes.FINAL <= set(exitcodes.CODES)
    assert exitcodes.OK in exitcodes.FINAL and set(exitcodes.STATUSES.values()) <= exitcodes.FINAL
    assert not exitcodes.FINAL & {exitcodes.INTERNAL, exitcodes.INTERRUPTED, exitcodes.TERMINATED, exitcodes.SOME_FAILED}
