import json

import pytest

from robarch.baseline import read_plan_file, read_plan_text
from robarch.errors import InputError
from robarch.plans import Action


def test_sas_plan_text_any_case_with_comments():
    plan = read_plan_text("; hello\n(PICK_Gripper_From_Storage G1)\n\n(assemble_beam b0 g1 pg1500) ; ok\n; cost = 2\n")
    assert plan.actions == (Action("pick_gripper_from_storage", ("g1",)), Action("assemble_beam", ("b0", "g1", "pg1500")))
    assert plan.cost == 2


def test_json_objects_and_strings():
    text = json.dumps({"format": "robarch.plan/1", "cost": 3,
                       "actions": [{"name": "Pick_Gripper_From_Storage", "args": ["G1"]}, "(place_gripper_to_storage g1)"]})
    plan = read_plan_text(text)
    assert plan.actions == (Action("pick_gripper_from_storage", ("g1",)), Action("place_gripper_to_storage", ("g1",)))
    assert plan.cost == 3.0
    assert read_plan_text('["(a x)"]').actions == (Action("a", ("x",)),)


def test_json_problems_are_located():
    with pytest.raises(InputError) as exc:
        read_plan_text(json.dumps({"actions": [{"name": "a", "args": [1]}, 7, "(a b) (c d)"]}), "p.json")
    got = [str(p) for p in exc.value.problems]
    assert got[0] == "p.json: actions[0].args: expected a list of object names, found [1]"
    assert got[1].startswith("p.json: actions[1]: expected {\"name\": ..., \"args\": [...]} or '(name arg ...)'")
    assert got[2].startswith("p.json: actions[2]")


def test_json_syntax_error_located():
    with pytest.raises(InputError, match=r"p.json:1:2: invalid JSON"):
        read_plan_text("{x", "p.json")


def test_text_syntax_error_located(tmp_path):
    path = tmp_path / "x.plan"
    path.write_text("(a b)\n  a b\n")
    with pytest.raises(InputError, match=r"x.plan:2:3: expected '\(action arg \.\.\.\)', found 'a b'"):
        read_plan_file(path)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="expected a plan file, found no such file"):
        read_plan_file(tmp_path / "none.plan")


def test_robarch_plan_json_output_is_read():
    plan = read_plan_text(json.dumps({"status": "solved", "plan": ["(pick_gripper_from_storage g1)", "(x)"]}))
    assert plan.actions == (Action("pick_gripper_from_storage", ("g1",)), Action("x", ()))
    with pytest.raises(InputError, match=r"p.json: plan\[0\]"):
        read_plan_text(json.dumps({"plan": [3]}), "p.json")
    with pytest.raises(InputError, match="p.json: status: expected one of solved, .*found null"):
        read_plan_text(json.dumps({"plan": None}), "p.json")
    # a document without a plan has nothing to price
    with pytest.raises(InputError, match=r"p.json: actions: expected a plan, found none \(status time_limit\)"):
        read_plan_text(json.dumps({"status": "time_limit", "actions": None}), "p.json")


def test_one_reader_with_robarch_plans(tmp_path):
    """The pricing reader is robarch.plans.read_plan's plan: the same actions and cost for every form."""
    from robarch.plans import read_plan

    forms = {"a.plan": "(pick_gripper_from_storage g1)\n(x)\n; cost = 2 (general cost)\n",
             "b.json": json.dumps({"format": "robarch.plan/1", "status": "solved", "cost": 5, "unit_cost": False,
                                   "actions": [{"name": "x", "args": []}]}),
             "c.json": json.dumps(["(a x)", {"name": "B", "args": ["Y"]}])}
    for name, text in forms.items():
        (tmp_path / name).write_text(text)
        assert read_plan_file(tmp_path / name) == read_plan(tmp_path / name).plan
