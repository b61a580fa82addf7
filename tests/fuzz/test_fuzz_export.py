"""Fuzzing ``export``: damaged plans (steps dropped, repeated, swapped) and damaged plan documents
with trajectories, on a three-beam design (issue 14). The invariants include: nothing written
unless the exit code is 0.

The seed plan ``data/Mini.E06.json`` was made with
``robarch plan tests/fuzz/data/Mini.json -e E06 -o Mini.E06.json`` (design_file made relative).
"""

from __future__ import annotations

import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.fuzz.harness import ROOT, budget, run_cli
from tests.fuzz.mutate import dumps, mutated

DATA = ROOT / "tests" / "fuzz" / "data"
DESIGN = DATA / "Mini.json"
SEED = json.loads((DATA / "Mini.E06.json").read_text(encoding="utf-8"))
STEPS = [f"({a['name']} {' '.join(a['args'])})" for a in SEED["actions"]]
LEFT = ROOT / "fixtures" / "designs" / "CantiBoxLeft.json"
LEFT_E06 = ROOT / "fixtures" / "plans" / "CantiBoxLeft.E06.plan"


def _export(tmp, plan, fmt="rapid"):
    out = tmp / "out"
    return run_cli(["export", plan, "--design", DESIGN, "--format", fmt, "--out", out], outputs=(out,))


@pytest.mark.slow
def test_seed_plan_exports(tmp_path):
    """The fuzz cases start from a plan that exports (regenerate it as the docstring says if not)."""
    plan = tmp_path / "Mini.E06.json"
    plan.write_text(json.dumps(SEED))
    assert _export(tmp_path, plan).code == 0


@budget(6)
@given(doc=st.one_of(mutated(SEED, max_depth=4), mutated(SEED, max_depth=6), mutated(SEED)),
       fmt=st.sampled_from(["json", "rapid", "krl", "report"]))
def test_export_of_mutated_plan_documents_keeps_the_invariants(tmp_path_factory, doc, fmt):
    tmp = tmp_path_factory.mktemp("exp")
    plan = tmp / "fuzz.json"
    plan.write_text(dumps(doc), encoding="utf-8")
    _export(tmp, plan, fmt)


@st.composite
def step_edits(draw):
    steps = list(STEPS)
    for _ in range(draw(st.integers(1, 2))):
        i = draw(st.integers(0, len(steps) - 1))
        op = draw(st.sampled_from(["drop", "repeat", "swap"]))
        if op == "drop":
            del steps[i]
        elif op == "repeat":
            steps.insert(i, steps[i])
        else:
            j = draw(st.integers(0, len(steps) - 1))
            steps[i], steps[j] = steps[j], steps[i]
        if not steps:
            break
    return steps


@budget(8)
@given(steps=step_edits())
def test_export_of_edited_step_lists_keeps_the_invariants(tmp_path_factory, steps):
    tmp = tmp_path_factory.mktemp("steps")
    plan = tmp / "fuzz.plan"
    plan.write_text("\n".join(s.rsplit(" t", 1)[0] + ")" if " t" in s else s for s in steps) + "\n")
    _export(tmp, plan)


def test_finding_4_export_refuses_the_cantibox_plan_without_b0(tmp_path):
    """Finding 4: CantiBoxLeft's E06 plan with the step assembling b0 removed exported with exit 0."""
    text = "".join(ln for ln in LEFT_E06.read_text().splitlines(keepends=True)
                   if not ln.startswith("(assemble_beam_by_ground_connection b0 "))
    plan = tmp_path / "noB0.plan"
    plan.write_text(text)
    out = tmp_path / "out"
    r = run_cli(["export", plan, "--design", LEFT, "--format", "rapid", "--out", out], outputs=(out,))
    assert r.code == 12
    assert f"{plan}: step 5 (attach_clamp_to_joint c3 b0 b2 cl3m): the plan does not replay" in r.output
    assert "precondition (beam_assembled b0) does not hold" in r.output


@pytest.mark.parametrize("where", ["first", "escape", "last"])
def test_finding_4_nan_in_a_trajectory_is_a_located_input_error(tmp_path, where):
    """Finding 4: NaN in a trajectory's first waypoint or an escape exited 1 or was silently exported."""
    doc = json.loads(json.dumps(SEED))
    k = next(i for i, a in enumerate(doc["actions"]) if a.get("trajectory"))
    traj = doc["actions"][k]["trajectory"]
    if where == "first":
        traj["q"][0][3] = float("nan")
        path = f"actions[{k}].trajectory.q[0][3]"
    elif where == "escape":
        traj.setdefault("details", {})["escape_mm"] = [float("nan"), 0.0]
        path = f"actions[{k}].trajectory.details.escape_mm[0]"
    else:
        traj["q"][-1][-1] = float("inf")
        path = f"actions[{k}].trajectory.q[{len(traj['q']) - 1}][{len(traj['q'][-1]) - 1}]"
    plan = tmp_path / "nan.json"
    plan.write_text(json.dumps(doc, allow_nan=True))
    r = _export(tmp_path, plan)
    assert r.code == 2
    assert path in r.output and "expected a finite number, found" in r.output, r.output
