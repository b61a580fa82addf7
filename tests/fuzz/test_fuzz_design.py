"""Fuzzing the design loader and ``generate``/``plan`` on mutated designs (issue 14)."""

from __future__ import annotations

import json

from hypothesis import given
from hypothesis import strategies as st

from robarch.design import build_design, load_design
from robarch.errors import InputError
from tests.fuzz.designs import FRAME3, frame3
from tests.fuzz.harness import budget, run_cli
from tests.fuzz.mutate import dumps, mutated, text_mutated

SEED = frame3()
SEED_TEXT = FRAME3.read_text(encoding="utf-8")


@budget(60)
@given(doc=mutated(SEED))
def test_build_design_raises_only_input_errors(doc):
    try:
        build_design(doc, "fuzz.json")
    except InputError as exc:
        assert exc.problems and all(p.where and p.message for p in exc.problems)


@budget(40)
@given(doc=mutated(SEED))
def test_load_design_from_text_raises_only_input_errors(tmp_path_factory, doc):
    f = tmp_path_factory.mktemp("d") / "fuzz.json"
    f.write_text(dumps(doc), encoding="utf-8")
    try:
        load_design(f)
    except InputError as exc:
        assert exc.problems


@budget(40)
@given(text=text_mutated(SEED_TEXT))
def test_load_design_from_damaged_text_raises_only_input_errors(tmp_path_factory, text):
    f = tmp_path_factory.mktemp("d") / "fuzz.json"
    f.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        load_design(f)
    except InputError as exc:
        assert exc.problems


@budget(25)
@given(doc=mutated(SEED), experiment=st.sampled_from(["E02", "E05", "E06", "all"]))
def test_generate_on_mutated_designs_keeps_the_invariants(tmp_path_factory, doc, experiment):
    tmp = tmp_path_factory.mktemp("g")
    f = tmp / "fuzz.json"
    f.write_text(dumps(doc), encoding="utf-8")
    out = tmp / "out"
    run_cli(["generate", f, "--experiment", experiment, "--out", out], outputs=(out,))


@budget(15)
@given(doc=mutated(SEED, max_mutations=2))
def test_plan_e05_on_mutated_designs_keeps_the_invariants(tmp_path_factory, doc):
    tmp = tmp_path_factory.mktemp("p")
    f = tmp / "fuzz.json"
    f.write_text(dumps(doc), encoding="utf-8")
    out = tmp / "out.plan"
    run_cli(["plan", f, "--experiment", "E05", "--timeout", "5", "--out", out], outputs=(out,))


def test_seed_design_is_valid():
    """The mutations start from a design that loads (else every case would be a trivial exit 2)."""
    assert build_design(json.loads(SEED_TEXT)).name == "frame3"
