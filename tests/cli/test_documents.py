"""The plan document (robarch.plans.PlanDocument): round trip, one vocabulary,
shared keys, and the one reader that compare and export use."""

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robarch_cli.main import main
from robarch.errors import InputError
from robarch.plans import (DOCUMENT_KEYS, PLAN_STATUSES, STATUSES, Action, Configuration, Plan, PlanDocument,
                           read_plan, read_plan_text)

ROOT = Path(__file__).parents[2]
DESIGN = ROOT / "fixtures" / "designs" / "CantiBoxLeft.json"

names = st.text("abcdefghij_-0123456789", min_size=1, max_size=8).filter(lambda s: s.strip("-") == s)
json_scalars = st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(-1e6, 1e6, allow_nan=False) | names
json_values = st.recursive(json_scalars, lambda inner: st.lists(inner, max_size=3) | st.dictionaries(names, inner, max_size=3),
                           max_leaves=8)
configurations = st.builds(
    Configuration, planner=st.sampled_from(["search", "tamp"]), search=st.none() | names, heuristic=st.none() | names,
    weight=st.none() | st.floats(1, 10), optimal=st.booleans(), anytime=st.booleans(), seed=st.integers(0, 2**31),
    seed_meaning=names, description=names, options=st.dictionaries(names, json_values, max_size=3))
planned = st.builds(lambda n, a, t, e: (n, tuple(a), t, e), names, st.lists(names, max_size=3),
                    st.none() | st.dictionaries(names, json_values, min_size=1, max_size=2),
                    st.dictionaries(st.sampled_from(["robot_motions", "note"]), json_values, max_size=1))


@st.composite
def documents(draw):
    status = draw(st.sampled_from(STATUSES))
    actions = None
    if status in PLAN_STATUSES:
        from robarch.plans import PlannedAction

        actions = tuple(PlannedAction(n, a, t, e) for n, a, t, e in draw(st.lists(planned, max_size=4)))
    experiment = draw(st.sampled_from([None, "E01", "E02", "E03", "E04", "E05", "E06"]))
    unit = draw(st.booleans()) and actions is not None
    cost = None if actions is None else (float(len(actions)) if unit else draw(st.floats(0, 1e6)))
    return PlanDocument(
        status=status, configuration=draw(configurations), actions=actions, cost=cost, unit_cost=unit,
        design=draw(st.none() | names), design_file=draw(st.none() | names), experiment=experiment,
        free_order=draw(st.booleans()) if experiment == "E06" else False, domain=draw(st.none() | names),
        problem=draw(st.none() | names), stopped=draw(st.none() | st.sampled_from(["SIGINT", "SIGTERM", "timeout"])),
        certificate=draw(st.none() | st.dictionaries(names, json_values, max_size=2)),
        diagnosis=draw(st.none() | st.dictionaries(names, json_values, max_size=2)),
        statistics=draw(st.dictionaries(names, json_values, max_size=3)),
        extra=draw(st.dictionaries(st.sampled_from(["x_tool", "batch"]), json_values, max_size=1)))


@settings(max_examples=150, deadline=None)
@given(documents())
def test_round_trip(doc):
    text = doc.dumps()
    back = PlanDocument.from_json(json.loads(text), "doc.json")
    assert back == doc
    assert back.dumps() == text
    assert list(json.loads(text))[:len(DOCUMENT_KEYS)] == list(DOCUMENT_KEYS)


def test_one_status_vocabulary():
    with pytest.raises(ValueError):
        PlanDocument(status="time limit reached", configuration=Configuration("search"))
    with pytest.raises(ValueError):  # a plan status needs a plan
        PlanDocument(status="solved", configuration=Configuration("search"))


@pytest.mark.parametrize("patch,where", [
    ({"experiment": "E99"}, "experiment"),
    ({"status": "done"}, "status"),
    ({"free_order": "yes"}, "free_order"),
    ({"actions": [{"name": "a", "args": [1]}]}, "actions[0].args"),
    ({"configuration": {"planner": "x"}}, "configuration.planner"),
])
def test_bad_documents_are_located_in_the_file(patch, where):
    doc = PlanDocument.of_plan(Plan((Action("a", ("x",)),)), status="solved", configuration=Configuration("search"))
    data = {**doc.to_json(), **patch}
    with pytest.raises(InputError) as e:
        PlanDocument.from_json(data, "some/plan.json")
    assert any(p.where == f"some/plan.json: {where}" for p in e.value.problems), e.value.problems


def test_the_reader_takes_sas_plan_text_and_old_documents(tmp_path):
    doc = read_plan_text("(a x)\n(b)\n; cost = 2 (unit cost)\n")
    assert doc.plan.actions == (Action("a", ("x",)), Action("b")) and doc.status == "solved"
    old = {"format": "robarch.plan/1", "status": "time limit reached", "actions": None, "plan": None, "seed": 3}
    assert PlanDocument.from_json(old).status == "time_limit" and PlanDocument.from_json(old).seed == 3
    p = tmp_path / "p.json"
    p.write_text('{"actions": [], "status": "solved", "experiment": "E99"}')
    with pytest.raises(InputError, match="experiment"):
        read_plan(p)


def test_compare_rejects_a_document_with_an_unknown_experiment(runner, tmp_path):
    r = runner.invoke(main, ["plan", str(DESIGN), "-e", "E05", "--json"])
    doc = json.loads(r.stdout)
    doc["experiment"] = "E99"
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    r = runner.invoke(main, ["compare", str(DESIGN), "--plan", str(bad)])
    assert r.exit_code == 2 and f"{bad}: experiment: expected one of E01" in r.stderr


def test_symbolic_document_keys_and_configuration(runner, tmp_path):
    out = tmp_path / "e05.json"
    r = runner.invoke(main, ["plan", str(DESIGN), "-e", "E05", "--seed", "2", "--out", str(out)])
    assert r.exit_code == 0, r.output
    data = json.loads(out.read_text())
    assert list(data) == list(DOCUMENT_KEYS)
    c = data["configuration"]
    assert c["planner"] == "search" and c["search"] == "lazy-gbfs" and c["heuristic"] == "rb" and c["seed"] == 2
    assert "tie-breaking" in c["seed_meaning"]
    assert PlanDocument.from_json(data).to_json() == data


def test_tamp_document_has_the_symbolic_keys():
    from robarch.tamp import TampStatistics, TampStatus
    from robarch.tamp.document import tamp_document
    from robarch.tamp.loop import TampResult

    res = TampResult(TampStatus.SOLVED, Plan((Action("assemble_beam", ("b0",)),)), {}, None, None, TampStatistics(),
                     "D", "E06", True)
    data = tamp_document(res, seed=4).to_json()
    assert list(data) == list(DOCUMENT_KEYS)
    assert data["configuration"]["planner"] == "tamp" and "motion samplers" in data["configuration"]["seed_meaning"]
    assert data["free_order"] is True and data["status"] == "solved"
