"""Fuzzing the plan readers (sas_plan text and robarch plan JSON), durations, costs and action maps,
in-process and through ``compare`` and ``plan --costs`` (issue 14)."""

from __future__ import annotations

import json

from hypothesis import given
from hypothesis import strategies as st

from robarch.errors import InputError
from tests.fuzz.harness import ROOT, budget, run_cli
from tests.fuzz.mutate import dumps, mutated, text_mutated

DESIGN = ROOT / "fixtures" / "designs" / "CantiBoxLeft.json"
DURATIONS = ROOT / "fixtures" / "durations" / "CantiBoxLeft.json"
PLAN_TEXT = (ROOT / "fixtures" / "plans" / "CantiBoxLeft.E06.plan").read_text(encoding="utf-8")
STEPS = [ln.strip() for ln in PLAN_TEXT.splitlines() if ln.startswith("(")]
DURATIONS_DOC = json.loads(DURATIONS.read_text(encoding="utf-8"))
PLAN_DOC = {"format": "robarch.plan/1", "design": "CantiBoxLeft", "experiment": "E05", "status": "solved",
            "actions": [{"name": s[1:-1].split()[0], "args": s[1:-1].split()[1:]} for s in STEPS[:12]]}
ACTION_MAP = {"format": "robarch.action-map/1",
              "actions": {"MoveClampFromJointToJoint": ["detach_clamp_from_joint", "attach_clamp_to_joint"]}}


@st.composite
def step_edits(draw):
    """The plan with steps dropped, repeated, swapped or given other arguments."""
    steps = list(STEPS)
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, len(steps) - 1))
        op = draw(st.sampled_from(["drop", "repeat", "swap", "args"]))
        if op == "drop":
            del steps[i]
        elif op == "repeat":
            steps.insert(i, steps[i])
        elif op == "swap":
            j = draw(st.integers(0, len(steps) - 1))
            steps[i], steps[j] = steps[j], steps[i]
        else:
            name = steps[i][1:-1].split()[0]
            args = draw(st.lists(st.sampled_from(["b0", "b1", "g3", "c1", "cl3", "zz", "B0", "pg1500"]), max_size=5))
            steps[i] = f"({name} {' '.join(args)})"
        if not steps:
            break
    return "\n".join(steps) + "\n"


def _read(text: str):
    from robarch.plans import read_plan_text

    try:
        return read_plan_text(text, "fuzz.plan")
    except InputError as exc:
        assert exc.problems
        return None


@budget(60)
@given(text=text_mutated(PLAN_TEXT))
def test_sas_plan_reader_raises_only_input_errors(text):
    _read(text)


@budget(60)
@given(doc=mutated(PLAN_DOC))
def test_plan_json_reader_raises_only_input_errors(doc):
    _read(dumps(doc))


@budget(20)
@given(text=st.one_of(step_edits(), text_mutated(PLAN_TEXT, max_edits=2)))
def test_compare_on_damaged_plans_keeps_the_invariants(tmp_path_factory, text):
    tmp = tmp_path_factory.mktemp("cmp")
    plan = tmp / "fuzz.plan"
    plan.write_text(text, encoding="utf-8", errors="surrogatepass")
    run_cli(["compare", DESIGN, "--durations", DURATIONS, "--plan", plan])


@budget(15)
@given(doc=mutated(PLAN_DOC))
def test_compare_on_mutated_plan_documents_keeps_the_invariants(tmp_path_factory, doc):
    tmp = tmp_path_factory.mktemp("cmpj")
    plan = tmp / "fuzz.json"
    plan.write_text(dumps(doc), encoding="utf-8")
    run_cli(["compare", DESIGN, "--durations", DURATIONS, "--plan", plan, "--no-validate"])


@budget(60)
@given(doc=mutated(DURATIONS_DOC))
def test_durations_reader_raises_only_input_errors(doc):
    from robarch.baseline.durations import parse_durations
    from robarch.io import parse_json

    try:
        parse_durations(parse_json(dumps(doc), "d.json"), "d.json")
    except InputError as exc:
        assert exc.problems


@budget(15)
@given(doc=mutated(DURATIONS_DOC))
def test_compare_with_mutated_durations_keeps_the_invariants(tmp_path_factory, doc):
    tmp = tmp_path_factory.mktemp("dur")
    f = tmp / "durations.json"
    f.write_text(dumps(doc), encoding="utf-8")
    run_cli(["compare", DESIGN, "--durations", f, "--plan", ROOT / "fixtures" / "plans" / "CantiBoxLeft.E06.plan"])


@budget(60)
@given(doc=st.one_of(mutated(DURATIONS_DOC), mutated(DURATIONS_DOC["durations_s"])))
def test_costs_reader_raises_only_input_errors(doc):
    from robarch.search.costs import parse_costs

    try:
        parse_costs(dumps(doc), "costs.json")
    except InputError as exc:
        assert exc.problems


@budget(10)
@given(doc=mutated(DURATIONS_DOC["durations_s"]))
def test_plan_with_mutated_costs_keeps_the_invariants(tmp_path_factory, doc):
    tmp = tmp_path_factory.mktemp("cost")
    f = tmp / "costs.json"
    f.write_text(dumps(doc), encoding="utf-8")
    out = tmp / "out.plan"
    run_cli(["plan", ROOT / "fixtures" / "designs" / "frame3.json", "-e", "E05", "--costs", f, "--timeout", "5",
             "--out", out], outputs=(out,))


@budget(40)
@given(doc=mutated(ACTION_MAP))
def test_action_map_reader_raises_only_input_errors(doc):
    from robarch.baseline.actionmap import parse_action_map
    from robarch.io import parse_json

    try:
        parse_action_map(parse_json(dumps(doc), "map.json"), "map.json")
    except InputError as exc:
        assert exc.problems
