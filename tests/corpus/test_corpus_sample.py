"""A small sample of the generated corpus, planned and exported as users run robarch: a fresh
process per command (bench/corpus.py runs the full corpus and reports times)."""

from __future__ import annotations

import pytest

from robarch.design.synth import synthesize
from tests.corpus.support import plan_and_export

SAMPLE = [("portal", 5, 3), ("wall", 5, 7), ("frame", 8, 2)]


@pytest.mark.slow
@pytest.mark.parametrize("kind,size,seed", SAMPLE, ids=[f"{k}-{n}-s{s}" for k, n, s in SAMPLE])
def test_generated_design_plans_and_exports(kind, size, seed, tmp_path):
    d = synthesize(kind, size, seed)
    doc = plan_and_export(d, tmp_path)
    assert doc["status"] == "solved"
    assembled = [a["args"][0] for a in doc["actions"] if a["name"].startswith("assemble_beam")]
    assert assembled == d.document["assembly_order"]  # the fixed order, every beam once


@pytest.mark.slow
def test_generated_design_plans_in_free_order(tmp_path):
    plan_and_export(synthesize("portal", 5, 3), tmp_path, "--free-order")
