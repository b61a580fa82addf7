"""robarch.io.parse_json: the one JSON reader of every input. It reads what json reads, within
its limits, and answers everything else with a located InputError."""

from __future__ import annotations

import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robarch.errors import InputError
from robarch.io import JsonLimits, parse_json, read_json
from tests.fuzz.harness import budget

values = st.recursive(
    st.none() | st.booleans() | st.integers(-(2**53), 2**53) | st.floats(-1e15, 1e15, allow_nan=False) | st.text(max_size=20),
    lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=8), kids, max_size=4),
    max_leaves=30,
)


@budget(100)
@given(v=values)
def test_round_trip_of_valid_documents(v):
    assert parse_json(json.dumps(v), "x.json") == v


@budget(150)
@given(text=st.text(alphabet=st.sampled_from(list('[]{}",:0123456789.eE-+ NaInfity\\u\nabtrue')), max_size=120))
def test_any_text_is_a_value_or_a_located_input_error(text):
    try:
        parse_json(text, "x.json")
    except InputError as exc:
        assert exc.problems and all(p.where.startswith("x.json") for p in exc.problems)


@pytest.mark.parametrize("text, where, message", [
    ('{"a": [1, NaN]}', "x.json: a[1]", "expected a finite number, found NaN"),
    ('[Infinity]', "x.json: [0]", "expected a finite number, found Infinity"),
    ('{"a": -Infinity}', "x.json: a", "expected a finite number, found -Infinity"),
    ('{"a": 1e400}', "x.json: a", "expected a number within ±9.0072e+15, found 1e400"),
    ('{"a": 1e308}', "x.json: a", "expected a number within ±9.0072e+15, found 1e308"),
    ('{"a": 9007199254740993}', "x.json: a", "expected a number within ±9.0072e+15, found 9007199254740993"),
    ('{"a": ' + "1" * 5000 + "}", "x.json: a", "found a number literal of 5000 characters"),
    ('{"a": "\\ud800"}', "x.json: a", "expected a string of valid Unicode, found a lone surrogate"),
    ("[" * 65 + "]" * 65, "x.json:1:65", "expected JSON nested at most 64 deep, found deeper nesting"),
    ('{\n  "a": [1,\n', "x.json:3:1", "invalid JSON"),
])
def test_hostile_documents_are_located(text, where, message):
    with pytest.raises(InputError) as info:
        parse_json(text, "x.json")
    assert any(p.where == where and message in p.message for p in info.value.problems), info.value


def test_nesting_within_the_limit_and_brackets_inside_strings_are_fine():
    assert parse_json("[" * 64 + "]" * 64, "x") == parse_json("[" * 64 + "]" * 64, "x")
    assert parse_json(json.dumps({"s": "[" * 5000}), "x") == {"s": "[" * 5000}


def test_limits_are_keyword_options(tmp_path):
    with pytest.raises(InputError, match="nested at most 2 deep"):
        parse_json("[[[1]]]", "x", limits=JsonLimits(max_depth=2))
    f = tmp_path / "big.json"
    f.write_text("[" + "1," * 100 + "1]")
    with pytest.raises(InputError, match="expected a plan file of at most 50 bytes, found 203"):
        read_json(f, what="plan file", limits=JsonLimits(max_bytes=50))
    with pytest.raises(InputError, match="expected a plan file, found no such file"):
        read_json(tmp_path / "none.json", what="plan file")


def test_many_bad_values_are_counted_not_listed():
    with pytest.raises(InputError) as info:
        parse_json("[" + ",".join(["NaN"] * 100) + "]", "x")
    assert len(info.value.problems) == 21 and info.value.problems[-1].message == "... and 80 more such values"
    assert info.value.problems[0].where == "x: [0]" and info.value.problems[19].where == "x: [19]"
