import pytest

from robarch.baseline import flowchart_plan, transfer_plan
from robarch.design import build_design
from robarch.errors import InputError
from robarch.generate import generate
from robarch.plans import read_sas_plan, write_sas_plan

from ..generate.conftest import tiny_design_dict
from .conftest import BOXES, make_design, up_replay


def _lines(plan):
    return [str(a) for a in plan.actions]


def test_flowchart_fig5a_per_beam(chain):
    assert _lines(flowchart_plan(chain)) == [
        "(pick_gripper_from_storage g2)", "(assemble_beam_by_ground_connection a g2 pg1500)",
        "(place_gripper_to_storage g2)",
        "(pick_gripper_from_storage g2)", "(assemble_beam_by_ground_connection b g2 pg1500)",
        "(place_gripper_to_storage g2)",
        "(pick_clamp_from_storage c1)", "(attach_clamp_to_joint c1 a c cl3)",
        "(pick_gripper_from_storage g2)", "(assemble_beam_by_clamping_method c g2 pg1500)",
        "(place_gripper_to_storage g2)",
        "(detach_clamp_from_joint a c c1)", "(place_clamp_to_storage c1)",
        "(pick_clamp_from_storage c1)", "(attach_clamp_to_joint c1 b d cl3)",
        "(pick_gripper_from_storage g2)", "(assemble_beam_by_clamping_method d g2 pg1500)",
        "(place_gripper_to_storage g2)",
        "(detach_clamp_from_joint b d c1)", "(place_clamp_to_storage c1)",
        "(pick_clamp_from_storage c1)", "(attach_clamp_to_joint c1 c e cl3)",
        "(pick_gripper_from_storage g1)", "(assemble_beam_by_clamping_method e g1 pg1000)",
        "(place_gripper_to_storage g1)",
        "(detach_clamp_from_joint c e c1)", "(place_clamp_to_storage c1)",
        "(pick_gripper_from_storage g1)", "(assemble_beam_by_screwing_method k g1 pg1000)",
        "(place_gripper_to_storage g1)",
    ]


def test_transfer_moves_clamps_joint_to_joint_and_keeps_the_gripper(chain):
    assert _lines(transfer_plan(chain)) == [
        "(pick_gripper_from_storage g2)", "(assemble_beam_by_ground_connection a g2 pg1500)",
        "(assemble_beam_by_ground_connection b g2 pg1500)",
        "(place_gripper_to_storage g2)",
        "(pick_clamp_from_storage c1)", "(attach_clamp_to_joint c1 a c cl3)",
        "(pick_gripper_from_storage g2)", "(assemble_beam_by_clamping_method c g2 pg1500)",
        "(place_gripper_to_storage g2)",
        "(detach_clamp_from_joint a c c1)", "(attach_clamp_to_joint c1 b d cl3)",
        "(pick_gripper_from_storage g2)", "(assemble_beam_by_clamping_method d g2 pg1500)",
        "(place_gripper_to_storage g2)",
        "(detach_clamp_from_joint b d c1)", "(attach_clamp_to_joint c1 c e cl3)",
        "(pick_gripper_from_storage g1)", "(assemble_beam_by_clamping_method e g1 pg1000)",
        "(assemble_beam_by_screwing_method k g1 pg1000)",
        "(place_gripper_to_storage g1)",
        "(detach_clamp_from_joint c e c1)", "(place_clamp_to_storage c1)",
    ]


def test_counts_of_both_baselines(chain):
    assert flowchart_plan(chain).counts() == {"assemble": 6, "gripper": 12, "clamp": 12}
    assert transfer_plan(chain).counts() == {"assemble": 6, "gripper": 8, "clamp": 8}


def test_a_beam_needing_more_clamps_than_exist_is_located():
    d = make_design([("a", "ground_connection", "PG1500"), ("b", "ground_connection", "PG1500"),
                     ("c", "clamped", "PG1500")],
                    [("a", "c", "CL3M"), ("b", "c", "CL3M")], [("g", "PG1500"), ("m1", "CL3M")])
    for planner in (flowchart_plan, transfer_plan):
        with pytest.raises(InputError) as exc:
            planner(d)
        assert str(exc.value.problems[0]) == ("joints[1].clamp_type: expected a free 'CL3M' clamp for beam 'c', "
                                              "found none (1 in tools)")


def test_missing_gripper_type_is_located():
    d = make_design([("a", "ground_connection", "PG1500"), ("b", "screwed", "PG1000")], [],
                    [("g", "PG1500")])
    with pytest.raises(InputError, match=r"beams\[1\].gripper_type: expected a gripper of type 'PG1000'"):
        flowchart_plan(d)


def test_plans_round_trip_through_sas_plan_text(chain):
    for plan in (flowchart_plan(chain), transfer_plan(chain)):
        assert read_sas_plan(write_sas_plan(plan)).actions == plan.actions


@pytest.mark.parametrize("planner", [flowchart_plan, transfer_plan])
def test_tiny_design_plans_replay_on_e05(planner):
    design = build_design(tiny_design_dict(), "tiny.json")
    files = generate(design, "E05")
    ok, log = up_replay(files.domain, files.problem, planner(design))
    assert ok, log


def test_the_oracle_rejects_a_broken_plan():
    design = build_design(tiny_design_dict(), "tiny.json")
    files = generate(design, "E05")
    plan = flowchart_plan(design)
    broken = type(plan)(plan.actions[1:])
    ok, log = up_replay(files.domain, files.problem, broken)
    assert not ok and "gripper_at_robot" in log


def test_cantibox_flowchart_counts_20_40_96(cantibox):
    for name in BOXES:
        assert flowchart_plan(cantibox[name]).counts() == {"assemble": 20, "gripper": 40, "clamp": 96}, name


def test_cantibox_transfer_counts_match_the_papers_e06(cantibox):
    gripper = {"CantiBoxLeft": 34, "CantiBoxMid": 38, "CantiBoxRight": 32}
    for name in BOXES:
        plan = transfer_plan(cantibox[name])
        assert plan.counts() == {"assemble": 20, "gripper": gripper[name], "clamp": 56}, name
        kinds = [a.name for a in plan.actions]
        assert [kinds.count(k) for k in ("pick_clamp_from_storage", "place_clamp_to_storage",
                                         "attach_clamp_to_joint", "detach_clamp_from_joint")] == [4, 4, 24, 24]


@pytest.mark.parametrize("name", BOXES)
def test_cantibox_baselines_replay_on_e05(cantibox, name):
    design = cantibox[name]
    files = generate(design, "E05")
    for planner in (flowchart_plan, transfer_plan):
        ok, log = up_replay(files.domain, files.problem, planner(design))
        assert ok, (planner.__name__, log)
