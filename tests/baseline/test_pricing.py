import pytest

from robarch.baseline import Row, compare, flowchart_plan, parse_action_map, price, transfer_plan
from robarch.baseline.durations import Durations
from robarch.errors import InputError
from robarch.plans import Action, Plan

from .conftest import BOXES, make_design

E06_GRIPPER = {"CantiBoxLeft": 34, "CantiBoxMid": 38, "CantiBoxRight": 32}


def _counted(counts: dict[str, int]) -> Plan:
    return Plan(tuple(Action(k, ()) for k, n in counts.items() for _ in range(n)))


def _box_counts(gripper: int, *, flowchart: bool) -> dict[str, int]:
    """A CantiBox's primitive counts: 2 ground, 14 clamped and 4 screwed beams, 24 clamped joints."""
    clamp = {"pick_clamp_from_storage": 24, "place_clamp_to_storage": 24} if flowchart else \
        {"pick_clamp_from_storage": 4, "place_clamp_to_storage": 4}
    return {"assemble_beam_by_ground_connection": 2, "assemble_beam_by_clamping_method": 14,
            "assemble_beam_by_screwing_method": 4,
            "pick_gripper_from_storage": gripper // 2, "place_gripper_to_storage": gripper // 2,
            **clamp, "attach_clamp_to_joint": 24, "detach_clamp_from_joint": 24}


def _any_design():
    return make_design([("a", "ground_connection", "PG1500")], [], [("g", "PG1500")])


def test_timing_arithmetic_from_counts_and_measured_durations(measured):
    d = _any_design()
    flow = Row("Flowchart", tuple(price(_counted(_box_counts(40, flowchart=True)), d, measured[n]) for n in BOXES))
    e06 = Row("E06", tuple(price(_counted(_box_counts(E06_GRIPPER[n], flowchart=False)), d, measured[n])
                           for n in BOXES))
    assert [p.minutes() for p in flow.parts] == [563.4, 557.7, 607.9]
    assert flow.minutes() == 1729.0
    assert [p.minutes() for p in e06.parts] == [465.4, 494.8, 480.9]
    assert e06.minutes() == 1441.1
    assert round(e06.difference_percent(flow), 2) == -16.65
    assert [flow.count(g) for g in ("assemble", "gripper", "clamp")] == [60, 120, 288]
    assert [e06.count(g) for g in ("assemble", "gripper", "clamp")] == [60, 104, 168]


def test_the_papers_1446_is_clamp_picks_booked_as_gripper_picks(measured):
    """Table 4 prints 179+194+185, 93+114+107, 194+189+191 = 1446 for E06: the same counts,
    but each of the 4 clamp picks from storage timed as a gripper pick."""
    d = _any_design()
    groups = []
    for n in BOXES:
        counts = _box_counts(E06_GRIPPER[n], flowchart=False)
        counts["pick_gripper_from_storage"] += counts.pop("pick_clamp_from_storage")
        p = price(_counted(counts), d, measured[n])
        groups.append([round(p.seconds(g) / 60) for g in ("assemble", "gripper", "clamp")])
    assert groups == [[179, 93, 194], [194, 114, 189], [185, 107, 191]]
    assert sum(map(sum, groups)) == 1446


def test_flowchart_group_minutes_match_table4(measured):
    # Table 4 prints 111 for the Mid box gripper group; the measured averages give 111.5 min (112)
    d = _any_design()
    parts = [price(_counted(_box_counts(40, flowchart=True)), d, measured[n]) for n in BOXES]
    assert [[round(p.seconds(g) / 60) for g in ("assemble", "gripper", "clamp")] for p in parts] == \
        [[179, 100, 284], [194, 112, 252], [185, 119, 303]]


def test_cantibox_flowchart_and_e06_count_plans_price_as_required(cantibox, measured):
    designs = [cantibox[n] for n in BOXES]
    durations = [measured[n] for n in BOXES]
    rows = [("E06", [(transfer_plan(d), f"{d.name}.E06") for d in designs])]
    result = compare(designs, durations, rows)
    assert [p.minutes() for p in result.baseline.parts] == [563.4, 557.7, 607.9]
    assert result.baseline.minutes() == 1729.0
    (e06,) = result.rows
    assert [p.minutes() for p in e06.parts] == [465.4, 494.8, 480.9]
    assert e06.minutes() == 1441.1
    assert round(e06.difference_percent(result.baseline), 2) == -16.65
    assert [[p.count(g) for p in e06.parts] for g in ("assemble", "gripper", "clamp")] == \
        [[20, 20, 20], [34, 38, 32], [56, 56, 56]]


def test_generic_assemble_is_priced_by_the_beams_method(chain):
    t = Durations((("assemble_beam_by_clamping_method", 10.0), ("assemble_beam_by_ground_connection", 1.0),
                   ("assemble_beam_by_screwing_method", 100.0)))
    plan = Plan(tuple(Action("assemble_beam", (b,)) for b in ("a", "c", "k")))
    p = price(plan, chain, t)
    assert p.seconds("assemble") == 111.0 and p.count("assemble") == 3


def test_composites_count_as_two_primitives(chain):
    t = Durations((("pick_clamp_from_storage", 1.0), ("attach_clamp_to_joint", 2.0),
                   ("detach_clamp_from_joint", 4.0), ("place_clamp_to_storage", 8.0)))
    plan = Plan((Action("move_clamp_from_storage_to_joint", ("c1", "a", "c")),
                 Action("move_clamp_joint_to_joint", ("c1", "a", "c", "b", "d")),
                 Action("move_clamp_joint_to_storage", ("c1", "b", "d"))))
    p = price(plan, chain, t)
    assert p.count("clamp") == 6 and p.seconds("clamp") == 1 + 2 + 4 + 2 + 4 + 8


def test_unknown_action_names_the_step(chain):
    plan = Plan((Action("pick_gripper_from_storage", ("g1",)), Action("teleport", ("a",))))
    with pytest.raises(InputError) as exc:
        price(plan, chain, Durations((("pick_gripper_from_storage", 1.0),)), source="x.plan")
    assert str(exc.value.problems[0]) == ("x.plan: step 2: expected a Table 2 action, a built-in composite name "
                                          "or an --action-map entry, found 'teleport'")


def test_user_map_prices_other_names(chain):
    m = parse_action_map({"teleport": ["pick_gripper_from_storage", "place_gripper_to_storage"]})
    t = Durations((("pick_gripper_from_storage", 1.5), ("place_gripper_to_storage", 2.0)))
    assert price(Plan((Action("teleport", ()),)), chain, t, action_map=m).seconds() == 3.5


def test_missing_duration_names_the_kind(chain):
    t = Durations((("pick_gripper_from_storage", 1.0),), source="d.json")
    with pytest.raises(InputError) as exc:
        price(flowchart_plan(chain), chain, t, source="flow")
    assert str(exc.value.problems[0]).startswith(
        "d.json: durations_s: expected seconds for 'assemble_beam_by_clamping_method' (used by flow), found none")


def test_compare_json_is_deterministic(chain):
    t = Durations(tuple((k, 60.0) for k in (
        "assemble_beam_by_clamping_method", "assemble_beam_by_screwing_method", "assemble_beam_by_ground_connection",
        "pick_gripper_from_storage", "place_gripper_to_storage", "pick_clamp_from_storage",
        "place_clamp_to_storage", "attach_clamp_to_joint", "detach_clamp_from_joint")))
    a = compare([chain], [t], [("transfer", [(transfer_plan(chain), "t.plan")])]).to_json()
    b = compare([chain], [t], [("transfer", [(transfer_plan(chain), "t.plan")])]).to_json()
    assert a == b
    assert a["baseline"]["total_minutes"] == 30.0 and a["rows"][0]["total_minutes"] == 22.0
    assert a["rows"][0]["difference_percent"] == round((22 - 30) / 30 * 100, 2)
    assert a["rows"][0]["designs"][0]["plan"] == "t.plan"
