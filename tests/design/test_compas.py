"""compas_timber models as designs: models built with the library's own API, saved with compas.json_dump."""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from robarch_cli.main import main as cli
from robarch.design import load_design
from robarch.design.compas import MODEL_DTYPE, build_from_model, is_model, to_design
from robarch.errors import InputError

compas = pytest.importorskip("compas", reason="compas_timber is a test extra (pip install -e '.[test]')")
pytest.importorskip("compas_timber", reason="compas_timber is a test extra (pip install -e '.[test]')")

from compas.geometry import Line, Point, Vector  # noqa: E402
from compas_timber.connections import LLapJoint, TButtJoint, XLapJoint  # noqa: E402
from compas_timber.elements import Beam  # noqa: E402
from compas_timber.model import TimberModel  # noqa: E402


def _beam(a, b, w=100.0, h=100.0, name=None, up=(0, 0, 1)):
    beam = Beam.from_centerline(Line(Point(*a), Point(*b)), width=w, height=h, z_vector=Vector(*up))
    if name:
        beam.name = name
    return beam


def lap_frame() -> TimberModel:
    """Two sills on the platform and a cross beam let into both by 20 mm laps; an L-lapped corner piece."""
    m = TimberModel()
    s0 = _beam((1000, 2000, 50), (4000, 2000, 50), name="sill_a")
    s1 = _beam((1000, 3500, 50), (4000, 3500, 50), name="sill_b")
    cross = _beam((2500, 1700, 130), (2500, 3800, 130), name="cross")
    for b in (s0, s1, cross):
        m.add_element(b)
    XLapJoint.create(m, s0, cross)
    XLapJoint.create(m, s1, cross)
    return m


def stud_wall(n_studs: int = 10) -> TimberModel:
    """A wall framed flat on the platform: bottom and top plates, studs butted (screwed) between them."""
    m = TimberModel()
    x0, y0, z, length, height, w = 1000.0, 2000.0, 50.0, 4000.0, 2400.0, 100.0
    bottom = _beam((x0, y0, z), (x0 + length, y0, z), name="bottom_plate")
    top = _beam((x0, y0 + height, z), (x0 + length, y0 + height, z), name="top_plate")
    m.add_element(bottom)
    m.add_element(top)
    for k in range(n_studs):
        x = x0 + w / 2 + k * (length - w) / (n_studs - 1)
        stud = _beam((x, y0 + w / 2, z), (x, y0 + height - w / 2, z), name=f"stud{k}")
        m.add_element(stud)
        TButtJoint.create(m, stud, bottom)
        TButtJoint.create(m, stud, top)
    return m


def _dump(model: TimberModel, path) -> str:
    compas.json_dump(model, str(path))
    return str(path)


def _data(model: TimberModel) -> dict:
    return json.loads(compas.json_dumps(model))


# ----------------------------------------------------------------------------- conversion


def test_beam_frames_equal_the_model_frames(tmp_path):
    model = lap_frame()
    design = load_design(_dump(model, tmp_path / "frame.json"))
    by_name = {b.name: b for b in model.beams}
    for b in design.beams:
        src = by_name[b.id]
        f = b.frame
        np.testing.assert_allclose(f.origin, list(src.frame.point), atol=1e-6)
        np.testing.assert_allclose(f.xaxis, list(src.frame.xaxis), atol=1e-9)
        np.testing.assert_allclose(f.yaxis, list(src.frame.yaxis), atol=1e-9)
        assert b.length == pytest.approx(src.length, abs=1e-6)
        assert tuple(b.section) == (src.width, src.height)
        # the box is centred on the centerline in both libraries
        np.testing.assert_allclose(b.center, list(src.shape.frame.point), atol=1e-6)


def test_laps_are_clamped_the_lowest_beams_are_ground_connections(tmp_path):
    design = load_design(_dump(lap_frame(), tmp_path / "frame.json"))
    methods = {b.id: b.method for b in design.beams}
    assert methods == {"sill_a": "ground_connection", "sill_b": "ground_connection", "cross": "clamped"}
    assert {(j.earlier, j.later) for j in design.joints} == {("sill_a", "cross"), ("sill_b", "cross")}
    assert {j.clamp_type for j in design.joints} == {"CL3"}  # 90 deg crossings
    assert design.assembly_order[-1] == "cross"
    # a lap: the cross beam comes down onto the sills along the common normal
    np.testing.assert_allclose(design.beam("cross").assembly_direction, (0.0, 0.0, -1.0), atol=1e-9)


def test_butt_joints_are_screwed_studs_after_both_plates(tmp_path):
    design = load_design(_dump(stud_wall(), tmp_path / "wall.json"))
    assert len(design.beams) == 12 and len(design.joints) == 20
    for b in design.beams:
        assert b.method == ("ground_connection" if b.id.endswith("plate") else "screwed")
    order = design.assembly_order
    assert set(order[:2]) == {"bottom_plate", "top_plate"}
    # two butt joints in opposite directions cancel: the stud comes straight down
    np.testing.assert_allclose(design.beam("stud3").assembly_direction, (0.0, 0.0, -1.0), atol=1e-9)
    kinds = {t.id: t.type for t in design.tools}
    assert sorted(kinds.values()).count("SL1") == 2  # a stud has two screwed joints


def test_a_mapping_file_changes_methods_grippers_and_order():
    data = _data(stud_wall(4))
    doc = to_design(data, source="wall.json", mapping={
        "joint_methods": {"TButtJoint": "clamped"},
        "gripper_by_length": [[None, "PG1500"]],
        "assembly_order": None,
        "name": "wall_clamped",
    })
    assert doc["name"] == "wall_clamped" and "assembly_order" not in doc
    assert {b["gripper_type"] for b in doc["beams"]} == {"PG1500"}
    assert {b["method"] for b in doc["beams"]} == {"ground_connection", "clamped"}
    design = build_from_model(data, source="wall.json", mapping={"joint_methods": {"TButtJoint": "clamped"}})
    assert sum(1 for t in design.tools if t.type == "CL3") == 2


def test_an_l_lap_corner_plans_symbolically(tmp_path):
    m = TimberModel()
    a = _beam((1000, 2000, 50), (3000, 2000, 50), name="a")
    b = _beam((1050, 1950, 130), (1050, 3500, 130), name="b")
    m.add_element(a)
    m.add_element(b)
    LLapJoint.create(m, a, b)
    path = _dump(m, tmp_path / "corner.json")
    r = CliRunner().invoke(cli, ["plan", path, "-e", "E05", "--json"])
    assert r.exit_code == 0, r.output
    assert json.loads(r.output)["counts"]["assemble"] == 2


# ----------------------------------------------------------------------------- located problems

def _first_beam_guid(data):
    return next(iter(data["data"]["elements"]))


@pytest.mark.parametrize("mutate, where, message", [
    (lambda d, g: d["data"]["elements"][g]["data"]["frame"]["data"].__setitem__("point", [0.0, math.nan, 0.0]),
     "data.elements.{g}.data.frame.data.point", "expected 3 finite numbers"),
    (lambda d, g: d["data"]["elements"][g]["data"].__setitem__("length", -5),
     "data.elements.{g}.data.length", "expected a positive finite number"),
    (lambda d, g: d["data"]["elements"][g]["data"].__setitem__("width", "wide"),
     "data.elements.{g}.data.width", "expected a positive finite number"),
    (lambda d, g: d["data"]["elements"][g]["data"]["frame"]["data"].__setitem__("yaxis", [2.0, 0.0, 0.0]),
     "data.elements.{g}.data.frame", "non-parallel frame axes"),
    (lambda d, g: d["data"]["elements"][g].__setitem__("dtype", "compas_timber.elements/Plate"),
     "data.elements.{g}.dtype", "robarch assembles beams"),
    (lambda d, g: next(iter(d["data"]["joints"].values())).__setitem__("dtype", "compas_timber.connections/BallNodeJoint"),
     "data.joints.", "expected a supported joint type"),
    (lambda d, g: next(iter(d["data"]["joints"].values()))["data"].__setitem__("element_guids", [g, "nope"]),
     "data.joints.", "expected beam guids, found nope"),
    (lambda d, g: d["data"].__setitem__("elements", []), "data.elements", "expected an object of elements"),
])
def test_conversion_problems_name_the_element(mutate, where, message):
    data = _data(lap_frame())
    g = _first_beam_guid(data)
    mutate(data, g)
    with pytest.raises(InputError) as exc:
        to_design(data, source="frame.json")
    wheres = [p.where for p in exc.value.problems]
    assert any(w.startswith(where.format(g=g)) for w in wheres), wheres
    assert any(message in p.message for p in exc.value.problems), [p.message for p in exc.value.problems]


def test_loader_problems_after_conversion_name_the_guid():
    data = _data(lap_frame())
    # move the cross beam off the sills: its joints no longer touch
    guid = [g for g, e in data["data"]["elements"].items() if e.get("name") == "cross"][0]
    data["data"]["elements"][guid]["data"]["frame"]["data"]["point"][2] = 2000.0
    with pytest.raises(InputError) as exc:
        build_from_model(data, source="frame.json")
    problems = [p for p in exc.value.problems if "do not touch" in p.message]
    assert problems, exc.value.problems
    # the joint is named by the model's guid where the loader reports it by its design path
    joint_guids = list(data["data"]["joints"])
    assert all(p.where.startswith("joints[") and "compas_timber joint " in p.where for p in problems), problems
    assert {p.where.split("compas_timber joint ")[1].split(",")[0] for p in problems} == set(joint_guids)


def test_unknown_mapping_keys_are_reported():
    with pytest.raises(InputError, match="unknown key"):
        to_design(_data(lap_frame()), source="f.json", mapping={"joint_method": {}})
    with pytest.raises(InputError, match="expected one of clamped, screwed"):
        to_design(_data(lap_frame()), source="f.json", mapping={"joint_methods": {"TButtJoint": "glued"}})


def test_hostile_model_documents_never_crash():
    base = _data(lap_frame())
    for junk in (None, 3, "x", [], {"dtype": MODEL_DTYPE}, {"dtype": MODEL_DTYPE, "data": []},
                 {"dtype": MODEL_DTYPE, "data": {"elements": {"g": None}}},
                 {"dtype": MODEL_DTYPE, "data": {"elements": {"g": {"dtype": "compas_timber.elements/Beam", "data": {}}}}},
                 {"dtype": MODEL_DTYPE, "data": {"elements": base["data"]["elements"], "joints": {"j": {"dtype": 1}}}}):
        if not is_model(junk):
            continue
        with pytest.raises(InputError):
            to_design(copy.deepcopy(junk), source="junk.json")


def test_generate_design_out_writes_the_converted_design(tmp_path):
    model = _dump(stud_wall(4), tmp_path / "wall.json")
    out = tmp_path / "design.json"
    r = CliRunner().invoke(cli, ["generate", model, "--design-out", str(out)])
    assert r.exit_code == 0, r.output
    doc = json.loads(out.read_text())
    assert doc["format"] == "robarch.design/1" and len(doc["beams"]) == 6
    assert load_design(out).assembly_order == load_design(model).assembly_order


# ----------------------------------------------------------------------------- end to end


@pytest.mark.slow
def test_stud_wall_plans_e05_and_e06_and_exports_trajectories_compas_fab_loads(tmp_path):
    fab = pytest.importorskip("compas_fab.robots", reason="compas_fab is a test extra")
    model = _dump(stud_wall(10), tmp_path / "wall.json")
    runner = CliRunner()
    r = runner.invoke(cli, ["plan", model, "-e", "E05", "--json"])
    assert r.exit_code == 0, r.output
    plan = tmp_path / "wall.E06.json"
    r = runner.invoke(cli, ["plan", model, "-e", "E06", "--out", str(plan)])
    assert r.exit_code == 0, r.output
    r = runner.invoke(cli, ["export", str(plan), "--format", "json", "--out", str(tmp_path / "prog")])
    assert r.exit_code == 0, r.output
    program = json.loads((tmp_path / "prog" / "wall.program.json").read_text())
    n = 0
    for b in program["beams"]:
        for a in b["actions"]:
            for mv in a["movements"]:
                if "trajectory" in mv:
                    t = fab.JointTrajectory.__from_data__(mv["trajectory"])
                    times = [p.time_from_start.seconds for p in t.points]
                    assert all(y > x for x, y in zip(times, times[1:])) and t.time_from_start > 0
                    n += 1
    assert n > 12
    r = runner.invoke(cli, ["export", str(plan), "--format", "rapid", "--out", str(tmp_path / "rapid")])
    assert r.exit_code == 0, r.output
