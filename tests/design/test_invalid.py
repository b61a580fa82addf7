"""Every invalid design in fixtures/invalid/ is answered with its documented error.

fixtures/invalid/expected.json maps each file to the JSON path (or file:line:col)
and a fragment of the message of the error it must raise; docs/design-format.md
quotes the same messages.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from robarch.design import load_design
from robarch.errors import InputError

INVALID = Path(__file__).resolve().parents[2] / "fixtures" / "invalid"
EXPECTED = json.loads((INVALID / "expected.json").read_text(encoding="utf-8"))


def test_every_invalid_file_has_an_expectation_and_back():
    files = {p.name for p in INVALID.glob("*.json")} - {"expected.json"}
    assert files == set(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_invalid_design_is_answered_as_expected(name):
    want = EXPECTED[name]
    with pytest.raises(InputError) as info:
        load_design(INVALID / name)
    errors = [p for p in info.value.problems if p.severity == "error"]
    assert errors, "an invalid design must raise at least one error"
    hits = [p for p in errors if (p.where == want["path"] or p.where.endswith("/" + want["path"])) and want["error"] in p.message]
    assert hits, f"expected {want['path']}: ...{want['error']}..., got:\n" + "\n".join(map(str, info.value.problems))
    # the exception text carries the same one-line problems the CLI prints
    assert str(hits[0]) in str(info.value)


#: files whose defect is in the JSON text itself (no object with a description to read)
UNREADABLE = {"invalid_json.json", "not_an_object.json", "json_nested_too_deep.json", "integer_literal_5000_digits.json"}


@pytest.mark.parametrize("name", sorted(n for n in EXPECTED if n not in UNREADABLE))
def test_invalid_fixture_says_what_its_defect_is(name):
    data = json.loads((INVALID / name).read_text(encoding="utf-8"))
    assert isinstance(data.get("description"), str) and data["description"].strip()


def test_docs_quote_every_expected_error():
    """docs/design-format.md's rule table shows each of these messages as it is printed."""
    docs = (INVALID.parents[1] / "docs" / "design-format.md").read_text(encoding="utf-8")
    missing = [f"{w['path']}: ...{w['error']}" for w in EXPECTED.values() if w["error"] not in docs]
    assert missing == []
