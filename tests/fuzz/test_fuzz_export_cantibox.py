"""Fuzzing ``export`` beyond the three-beam design (issue 14): the CantiBoxLeft E06 plan document — 20 beams,
clamps, the recorded robot motions ``export`` replays — damaged structurally (actions dropped, repeated or
swapped with their trajectories; recorded motions dropped, truncated or moved to another step) and by the
generic document mutations. Invariants as everywhere (tests/fuzz/harness.py): a documented exit code, no
traceback, nothing written unless the exit code is 0; and an undamaged document exports.

The seed is planned once per session (``robarch plan … -e E06 --costs …``, seed 0; about a minute): it is
1.3 MB, too large to keep as a fixture. Slow: each case replays up to the whole 20-beam process."""

from __future__ import annotations

import copy
import json

import pytest
from click.testing import CliRunner
from hypothesis import given
from hypothesis import strategies as st

from tests.fuzz.harness import ROOT, budget, run_cli
from tests.fuzz.mutate import dumps, mutated

pytestmark = pytest.mark.slow

DESIGN = ROOT / "fixtures" / "designs" / "CantiBoxLeft.json"
COSTS = ROOT / "fixtures" / "durations" / "CantiBoxLeft.json"


@pytest.fixture(scope="module")
def seed(tmp_path_factory) -> dict:
    from robarch_cli.main import main

    out = tmp_path_factory.mktemp("left") / "left.E06.json"
    r = CliRunner().invoke(main, ["plan", str(DESIGN), "-e", "E06", "--costs", str(COSTS), "--seed", "0", "--out", str(out)],
                           catch_exceptions=False)
    assert r.exit_code == 0, r.output
    return json.loads(out.read_text(encoding="utf-8"))


def _export(tmp, doc: dict, fmt: str):
    plan = tmp / "fuzz.json"
    plan.write_text(dumps(doc), encoding="utf-8")
    out = tmp / "out"
    return run_cli(["export", plan, "--design", DESIGN, "--format", fmt, "--out", out], outputs=(out,))


def test_the_seed_exports(seed, tmp_path):
    assert _export(tmp_path, seed, "krl").code == 0


@st.composite
def damaged(draw, doc: dict) -> dict:
    """The document with 1-2 structural edits of its actions and their recorded robot motions."""
    d = copy.deepcopy(doc)
    acts = d["actions"]
    for _ in range(draw(st.integers(1, 2))):
        i = draw(st.integers(0, len(acts) - 1))
        op = draw(st.sampled_from(["drop", "repeat", "swap", "drop_motion", "truncate_motion", "move_motions"]))
        if op == "drop":
            del acts[i]
        elif op == "repeat":
            acts.insert(i, copy.deepcopy(acts[i]))
        elif op == "swap":
            j = draw(st.integers(0, len(acts) - 1))
            acts[i], acts[j] = acts[j], acts[i]
        else:
            motions = acts[i].get("robot_motions") or []
            if not motions:
                continue
            k = draw(st.integers(0, len(motions) - 1))
            if op == "drop_motion":
                del motions[k]
            elif op == "truncate_motion" and motions[k].get("q"):
                motions[k]["q"] = motions[k]["q"][: draw(st.integers(0, max(0, len(motions[k]["q"]) - 1)))]
            else:
                j = draw(st.integers(0, len(acts) - 1))
                acts[j]["robot_motions"] = (acts[j].get("robot_motions") or []) + motions
                acts[i]["robot_motions"] = []
        if not acts:
            break
    return d


@budget(3)
@given(data=st.data(), fmt=st.sampled_from(["json", "rapid", "krl", "report"]))
def test_export_of_damaged_cantibox_plans_keeps_the_invariants(seed, tmp_path_factory, data, fmt):
    doc = data.draw(damaged(seed))
    _export(tmp_path_factory.mktemp("dmg"), doc, fmt)


@budget(3)
@given(data=st.data(), fmt=st.sampled_from(["json", "krl"]))
def test_export_of_mutated_cantibox_documents_keeps_the_invariants(seed, tmp_path_factory, data, fmt):
    doc = data.draw(mutated(seed, max_depth=6))
    _export(tmp_path_factory.mktemp("mut"), doc, fmt)
