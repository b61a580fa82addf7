import pytest

from robarch.baseline import flowchart_plan, transfer_plan
from robarch.baseline.validation import InvalidPlanError, replay, replay_on_design, skeleton
from robarch.design import build_design
from robarch.generate import generate
from robarch.plans import Action, Plan

from ..generate.conftest import tiny_design_dict

pytest.importorskip("robarch.search.validate")


@pytest.fixture
def tiny():
    return build_design(tiny_design_dict(), "tiny.json")


@pytest.mark.parametrize("planner", [flowchart_plan, transfer_plan])
def test_baselines_replay_on_e05_and_e06(tiny, planner):
    plan = planner(tiny)
    assert replay_on_design(plan, tiny, "E05").steps == len(plan)
    assert replay_on_design(plan, tiny, "e06").steps == len(plan)


def test_first_failing_step_is_named(tiny):
    plan = transfer_plan(tiny)
    broken = Plan(plan.actions[:4] + plan.actions[5:])  # drop the first clamp pick
    with pytest.raises(InvalidPlanError) as exc:
        replay_on_design(broken, tiny, "E05", plan_source="x.plan")
    assert exc.value.step == 5
    assert str(exc.value).startswith("x.plan: step 5 (attach_clamp_to_joint c1 b0 b2 cl3): precondition")
    assert "clamp_at_robot c1" in exc.value.reason


def test_unreached_goal_is_step_0(tiny):
    plan = transfer_plan(tiny)
    with pytest.raises(InvalidPlanError) as exc:
        replay_on_design(Plan(plan.actions[:-1]), tiny, "E05", plan_source="x.plan")
    assert exc.value.step == 0
    assert str(exc.value) == "x.plan: after the last step: goal not reached: (clamp_at_storage c3)"


def test_e06_checks_the_fixed_order(tiny):
    data = tiny_design_dict()
    data["assembly_order"] = ["b1", "b0", "b2", "b3", "b4"]
    other = build_design(data)
    plan = transfer_plan(other)
    assert replay_on_design(plan, tiny, "E05")  # any order is fine without the fixed order
    with pytest.raises(InvalidPlanError) as exc:
        replay_on_design(plan, tiny, "E06", plan_source="p")
    assert str(exc.value) == "p: step 2 (assemble_beam_by_ground_connection b1 g2 pg1500): " \
                             "the fixed assembly order needs 'b0' next"


def test_e06_trajectory_arguments_are_dropped_for_the_skeleton(tiny):
    traj = {"assemble_beam_by_clamping_method", "assemble_beam_by_screwing_method",
            "assemble_beam_by_ground_connection", "attach_clamp_to_joint"}
    plan = transfer_plan(tiny)
    with_traj = Plan(tuple(Action(a.name, (*a.args, f"t{i}")) if a.name in traj else
                           Action(a.name, (*a.args, "cl3m", f"t{i}")) if a.name == "detach_clamp_from_joint" else a
                           for i, a in enumerate(plan.actions)))
    assert skeleton(with_traj, "E06").actions == plan.actions
    assert replay_on_design(with_traj, tiny, "E06")
    with pytest.raises(InvalidPlanError, match="expected 3 argument"):
        replay_on_design(with_traj, tiny, "E05")


def test_replay_on_given_files(tiny):
    files = generate(tiny, "E05")
    plan = flowchart_plan(tiny)
    assert replay(plan, files.domain, files.problem).steps == len(plan)
    with pytest.raises(InvalidPlanError, match="step 1"):
        replay(Plan(plan.actions[1:]), files.domain, files.problem)
