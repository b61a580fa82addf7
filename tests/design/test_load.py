"""Loader and validator: the design format's rules, one behaviour per test."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robarch.design import Frame, build_design, load_design
from robarch.design.load import json_path
from robarch.design.model import Beam, ToolType, derive_clamp_type, joint_angle_deg
from robarch.errors import InputError

DESIGNS = Path(__file__).resolve().parents[2] / "fixtures" / "designs"


def raw(name: str) -> dict:
    return json.loads((DESIGNS / f"{name}.json").read_text(encoding="utf-8"))


def problems_of(data: dict) -> list:
    with pytest.raises(InputError) as info:
        build_design(data)
    return list(info.value.problems)


def messages(problems) -> list[str]:
    return [str(p) for p in problems]


# -- the small designs -------------------------------------------------------

def test_frame3_loads_and_derives_its_clamp_type_from_the_angle():
    d = load_design(DESIGNS / "frame3.json")
    assert [b.id for b in d.beams] == ["b0", "b1", "b2"]
    j = d.joints[0]
    assert (j.earlier, j.later) == ("b0", "b1")
    assert j.angle_deg == pytest.approx(60.0, abs=1e-3)
    assert j.clamp_type == "CL3" and j.clamp_type_derived
    assert d.joints[1].clamp_type is None  # the later beam is screwed: no clamp
    assert d.warnings == ()
    assert d.assembly_order == ("b0", "b1", "b2")


def test_frame8_needs_two_clamps_of_each_type_at_once():
    d = load_design(DESIGNS / "frame8.json")
    assert len(d.beams) == 8
    assert [t.type for t in d.clamps].count("CL3") == 2 and [t.type for t in d.clamps].count("CL3M") == 2
    need = {}
    for j in d.clamped_joints():
        need.setdefault(j.later, []).append(j.clamp_type)
    assert sorted(need["b2"]) == ["CL3", "CL3"]
    assert sorted(need["b3"]) == ["CL3M", "CL3M"]
    assert sorted(need["b4"]) == ["CL3", "CL3M"]
    declared = [j for j in d.joints if not j.clamp_type_derived and j.clamp_type]
    assert {(j.earlier, j.later) for j in declared} == {("b0", "b2"), ("b0", "b3")}
    assert {b.method for b in d.beams} == {"ground_connection", "clamped", "screwed"}
    assert d.warnings == ()


def test_build_design_from_a_dict_equals_load_design_from_the_file():
    assert build_design(raw("frame8")) == load_design(DESIGNS / "frame8.json")


# -- clamp types and angles ----------------------------------------------------

TYPES = (ToolType("CL3", "clamp", (25.0, 90.0)), ToolType("CL3M", "clamp", (90.0, 155.0)), ToolType("SL1", "screwdriver"))


@pytest.mark.parametrize(
    "angle, expected",
    [(24.9, None), (25.0, "CL3"), (60.0, "CL3"), (90.0, "CL3"), (90.1, "CL3M"), (155.0, "CL3M"), (155.1, None), (0.0, None)],
)
def test_derived_clamp_type_follows_the_ranges_first_declared_wins_at_90(angle, expected):
    assert derive_clamp_type(angle, TYPES) == expected


def test_declared_clamp_type_contradicting_the_angle_is_a_warning_not_an_error():
    data = raw("frame3")
    data["joints"][0]["clamp_type"] = "CL3M"  # the joint angle is 60 deg
    d = build_design(data)
    assert d.joints[0].clamp_type == "CL3M" and not d.joints[0].clamp_type_derived
    assert messages(d.warnings) == ["joints[0].clamp_type: warning: 'CL3M' covers 90-155 deg, the joint angle is 60.0 deg"]


def test_reversing_a_beam_turns_its_joint_angle_into_the_supplement():
    data = raw("frame3")
    b1 = data["beams"][1]
    b1["start"], b1["end"] = b1["end"], b1["start"]
    d = build_design(data)
    assert d.joints[0].angle_deg == pytest.approx(120.0, abs=1e-3)
    assert d.joints[0].clamp_type == "CL3M"


unit_vectors = st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 3).filter(lambda v: 0.1 < math.sqrt(sum(x * x for x in v)))


def _beam(axis) -> Beam:
    return Beam("a", Frame.from_axes((0.0, 0.0, 0.0), axis, (0.0, 0.0, 1.0) if abs(axis[2]) < 0.9 * math.dist(axis, (0, 0, 0)) else (1.0, 0.0, 0.0)),
                1000.0, (100.0, 100.0), "clamped", "PG500")


@settings(max_examples=60, deadline=None)
@given(unit_vectors, unit_vectors)
def test_joint_angle_is_symmetric_in_0_180_and_flips_to_its_supplement(u, v):
    a, b = _beam(u), _beam(v)
    ang = joint_angle_deg(a, b)
    assert 0.0 <= ang <= 180.0
    assert ang == pytest.approx(joint_angle_deg(b, a), abs=1e-9)
    flipped = _beam(tuple(-x for x in v))
    assert joint_angle_deg(a, flipped) == pytest.approx(180.0 - ang, abs=1e-6)


# -- geometry forms and contacts ---------------------------------------------

def test_frame_and_length_form_gives_the_same_beam_as_start_and_end():
    data = raw("frame3")
    b = data["beams"][2]  # along +x, up +z: frame y = up x x = +y
    start, end = b.pop("start"), b.pop("end")
    b["frame"] = {"origin": start, "xaxis": [1.0, 0.0, 0.0], "yaxis": [0.0, 1.0, 0.0]}
    b["length"] = math.dist(start, end)
    assert build_design(data).beam("b2") == load_design(DESIGNS / "frame3.json").beam("b2")


def test_up_sets_the_section_height_direction():
    d = load_design(DESIGNS / "frame3.json")
    b = d.beam("b0")  # along +x, default up +z
    assert b.frame.zaxis == pytest.approx((0.0, 0.0, 1.0))
    assert b.frame.yaxis == pytest.approx((0.0, 1.0, 0.0))
    assert b.extents == (2000.0, 100.0, 100.0)


def test_assembly_direction_is_normalised():
    data = raw("frame3")
    data["beams"][1]["assembly_direction"] = [0.0, 0.0, -5.0]
    assert build_design(data).beam("b1").assembly_direction == pytest.approx((0.0, 0.0, -1.0))


def test_beams_touching_without_a_joint_is_a_warning():
    data = raw("frame3")
    # a fourth, screwed beam resting on the ground beam next to b1, joined to nothing
    data["beams"].append({"id": "b3", "start": [2600.0, 1800.0, 150.0], "end": [2600.0, 2200.0, 150.0],
                          "section": [100, 100], "method": "screwed", "gripper_type": "PG1000"})
    data["assembly_order"].append("b3")
    d = build_design(data)
    assert messages(d.warnings) == ["beams[3]: warning: beam 'b3' touches beam 'b0' (within 1 mm) without a joint"]


def test_a_joint_gap_of_half_a_millimetre_still_touches_but_two_do_not():
    for dz, touches in ((0.5, True), (2.0, False)):
        data = raw("frame3")
        for k in ("start", "end"):
            data["beams"][2][k][2] += dz
        if touches:
            build_design(data)
        else:
            assert "joints[1]: beams 'b1' and 'b2' do not touch" in messages(problems_of(data))


def test_notched_lap_overlap_counts_as_contact_for_a_joint():
    data = raw("frame3")
    for k in ("start", "end"):
        data["beams"][2][k][2] -= 40.0  # 40 mm into b1: a notch, still 60 mm clear of b0
    assert build_design(data).warnings == ()


# -- reporting -----------------------------------------------------------------

def test_every_problem_is_reported_not_just_the_first():
    data = raw("frame8")
    data["beams"][7]["gripper_type"] = "PG900"
    data["joints"][11]["later"] = "b99"
    data["tools"][0]["type"] = "XX"
    got = messages(problems_of(data))
    assert "beams[7].gripper_type: 'PG900' is not a gripper type in tools" in got
    assert "joints[11].later: 'b99' is not a beam id" in got
    assert "tools[0].type: 'XX' is not a tool type in tool_types" in got


def test_schema_errors_are_all_listed_with_paths_before_semantics():
    data = raw("frame3")
    data["beams"][0]["method"] = "nailed"
    data["beams"][1]["section"] = [100]
    data["joints"][0]["earlier"] = 7
    got = messages(problems_of(data))
    assert got[0].startswith("beams[0].method: 'nailed' is not one of")
    assert any(g.startswith("beams[1].section: ") for g in got)
    assert any(g.startswith("joints[0].earlier: 7 is not of type 'string'") for g in got)


def test_missing_design_file_is_one_clear_problem(tmp_path):
    with pytest.raises(InputError) as info:
        load_design(tmp_path / "nope.json")
    assert messages(info.value.problems) == [f"{tmp_path / 'nope.json'}: expected a design file, found no such file"]


def test_robot_urdf_path_is_resolved_against_the_design_folder(tmp_path):
    data = raw("frame3")
    data["robot"] = {"urdf": "robots/arm.urdf"}
    path = tmp_path / "d.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    with pytest.raises(InputError, match=r"robot.urdf: expected a URDF file, found no file"):
        load_design(path)
    (tmp_path / "robots").mkdir()
    (tmp_path / "robots" / "arm.urdf").write_text("<robot name='arm'/>")
    d = load_design(path)
    assert d.robot.builtin is None and d.robot.urdf == str((tmp_path / "robots" / "arm.urdf").resolve())


def test_loading_does_not_change_the_input_document():
    data = raw("frame8")
    before = copy.deepcopy(data)
    build_design(data)
    assert data == before


@pytest.mark.parametrize("parts, text", [([], "$"), (["beams", 7, "gripper_type"], "beams[7].gripper_type"),
                                          (["tool_types", "CL3", "angle_range_deg"], "tool_types.CL3.angle_range_deg")])
def test_json_paths_read_like_the_documented_examples(parts, text):
    assert json_path(parts) == text
