"""``robarch export --format gltf``: an animated glTF 2.0 binary of the whole plan, checked for structure
(golden-free): a library loads it, accessors and samplers are consistent, node names are the design's
and the robot's, the animation lasts the plan's minutes, and the robot's tool interface is where the
certified trajectories put it."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tests.export import gltf_eval as ge
from tests.export.viz_support import DURATIONS, export, mini_plan, mini_replay

SIZES = {5126: 4, 5125: 4, 5123: 2, 5121: 1}


@pytest.fixture(scope="module")
def glb(tmp_path_factory):
    out = export("gltf", tmp_path_factory.mktemp("gltf") / "out")
    data = (out / "Mini.glb").read_bytes()
    doc, binary = ge.read_glb(data)
    return data, doc, binary


def test_a_library_loads_it(glb):
    pygltflib = pytest.importorskip("pygltflib", reason="pygltflib (extra 'test') is not installed")
    g = pygltflib.GLTF2.load_from_bytes(glb[0])
    assert g.asset.version == "2.0"
    assert len(g.animations) == 1 and g.animations[0].name == "plan"
    assert len(g.binary_blob()) == g.buffers[0].byteLength


def test_accessors_and_samplers_are_consistent(glb):
    _, doc, binary = glb
    assert doc["buffers"][0]["byteLength"] == len(binary)
    for v in doc["bufferViews"]:
        assert v["byteOffset"] % 4 == 0 and v["byteOffset"] + v["byteLength"] <= len(binary)
    for a in doc["accessors"]:
        v = doc["bufferViews"][a["bufferView"]]
        assert a["count"] * ge.COMPONENTS[a["type"]] * SIZES[a["componentType"]] <= v["byteLength"]
        arr = ge.accessor(doc, binary, doc["accessors"].index(a))
        assert np.isfinite(arr).all()
        if "min" in a:
            np.testing.assert_allclose(np.asarray(arr).reshape(a["count"], -1).min(axis=0), a["min"], rtol=1e-6)
            np.testing.assert_allclose(np.asarray(arr).reshape(a["count"], -1).max(axis=0), a["max"], rtol=1e-6)
    for m in doc["meshes"]:
        for p in m["primitives"]:
            n = doc["accessors"][p["attributes"]["POSITION"]]["count"]
            assert doc["accessors"][p["attributes"]["NORMAL"]]["count"] == n
            idx = ge.accessor(doc, binary, p["indices"])
            assert len(idx) % 3 == 0 and idx.max() < n
            assert 0 <= p["material"] < len(doc["materials"])
    an = doc["animations"][0]
    for ch in an["channels"]:
        s = an["samplers"][ch["sampler"]]
        assert 0 <= ch["target"]["node"] < len(doc["nodes"])
        t = ge.accessor(doc, binary, s["input"])
        assert doc["accessors"][s["input"]]["type"] == "SCALAR" and "min" in doc["accessors"][s["input"]]
        assert (np.diff(t) > 0).all(), "sampler input must be strictly increasing"
        out = ge.accessor(doc, binary, s["output"])
        assert len(out) == len(t)
        if ch["target"]["path"] == "rotation":
            np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1.0, atol=1e-6)
        assert s["interpolation"] in ("LINEAR", "STEP")


def test_named_nodes_and_materials(glb):
    _, doc, _ = glb
    names = {n["name"] for n in doc["nodes"]}
    assert {"robarch", "cell", "platform", "rack", "pickup", "pickup_table", "robot", "beams", "tools"} <= names
    assert {"a", "b", "c", "g3", "c1", "c2"} <= names
    assert {"gantry_x", "gantry_y", "gantry_z", "joint_1", "joint_6", "robot/link_3", "robot/tool_interface"} <= names
    assert {m["name"] for m in doc["materials"]} >= {"timber", "robot", "gantry", "gripper", "clamp", "platform"}
    # each beam and tool has its own mesh, in the material of its kind
    mats = [m["name"] for m in doc["materials"]]
    node = {n["name"]: n for n in doc["nodes"]}
    assert mats[doc["meshes"][node["c"]["mesh"]]["primitives"][0]["material"]] == "timber"
    assert mats[doc["meshes"][node["c1"]["mesh"]]["primitives"][0]["material"]] == "clamp"


def test_duration_is_the_plan_minutes(glb):
    from robarch.baseline import load_durations

    _, doc, binary = glb
    ex = doc["animations"][0]["extras"]
    assert ex["time_unit"] == "min" and ex["time_source"] == "measured durations"
    end = max(float(ge.accessor(doc, binary, s["input"]).max()) for s in doc["animations"][0]["samplers"])
    # the plan's minutes from the durations file, independently of the exporter
    table = load_durations(DURATIONS).as_dict()
    plan = json.loads(mini_plan()[1].read_text())
    minutes = sum(table[a["name"]] for a in plan["actions"]) / 60.0
    assert ex["plan_minutes"] == pytest.approx(minutes, abs=1e-6)
    assert end == pytest.approx(minutes, rel=0.01)
    steps = ex["steps"]
    assert [s["step"] for s in steps] == list(range(len(plan["actions"])))
    for s, a in zip(steps, plan["actions"]):
        assert s["minutes"] == pytest.approx(table[a["name"]] / 60.0, abs=1e-3)
        assert s["action"].startswith("(" + a["name"])
    assert all(b["t0"] >= a["t1"] - 1e-4 for a, b in zip(steps, steps[1:]))


def test_tool_interface_follows_the_certified_trajectories(glb):
    _, doc, binary = glb
    replay, cell, pi, _ = mini_replay()
    model = cell.model
    ti = model.link_index(model.tool_interface)
    checked = 0
    for k, traj in enumerate(pi.trajectories):
        if traj is None:
            continue
        for q in (np.asarray(traj["q"][0]), np.asarray(traj["q"][-1])):
            # the moments the program's motions reach this certified waypoint
            ends = [sp.t1 for sp in replay.movements
                    if (m := replay.program.actions[sp.action].movements[sp.movement]).q is not None
                    and np.abs(m.q[-1] - q).max() < 1e-9]
            for te in ends:
                W = ge.world_matrices(doc, binary, float(np.float32(te)), below="robarch")["robot/tool_interface"]
                F = model.fk(q)[ti]
                assert np.abs(W[:3, 3] - F[:3, 3] / 1000.0).max() < 1e-6
                assert np.abs(W[:3, :3] - F[:3, :3]).max() < 1e-6
                checked += 1
    assert checked >= 3


def test_objects_appear_move_with_the_flange_and_stay(glb):
    from robarch.geometry.scene import beam_pose

    _, doc, binary = glb
    replay, cell, _, _ = mini_replay()
    end = replay.duration
    W0 = ge.world_matrices(doc, binary, 0.0, below="robarch")
    W1 = ge.world_matrices(doc, binary, end, below="robarch")
    for b in ("a", "b", "c"):
        assert np.abs(W0[b][:3, :3]).max() < 1e-9  # not loaded yet: scale 0
        P = beam_pose(cell.design.beam(b))
        assert np.abs(W1[b][:3, 3] - P[:3, 3] / 1000.0).max() < 1e-6
        assert np.abs(W1[b][:3, :3] - P[:3, :3]).max() < 1e-6
    # while held, beam c keeps its offset to the tool interface
    seg = next(s for s in replay.tracks["c"].segments if s.mode == "held")
    for t in np.linspace(seg.t0, seg.t1, 7)[1:-1]:
        W = ge.world_matrices(doc, binary, float(t), below="robarch")
        rel = np.linalg.inv(W["robot/tool_interface"]) @ W["c"]
        off = seg.pose.copy()
        off[:3, 3] /= 1000.0
        assert np.abs(rel - off).max() < 2e-3
    # a clamp sits on its joint between attach and detach
    c1 = next(s for s in replay.tracks["c1"].segments if s.where.startswith("joint"))
    Wc = ge.world_matrices(doc, binary, (c1.t0 + c1.t1) / 2, below="robarch")["c1"]
    assert np.abs(Wc[:3, 3] - c1.pose[:3, 3] / 1000.0).max() < 1e-6


def test_same_plan_same_bytes(glb, tmp_path):
    out = export("gltf", tmp_path / "again")
    assert (out / "Mini.glb").read_bytes() == glb[0]


def test_a_bad_durations_file_exits_2_before_any_work(tmp_path):
    from tests.export.viz_support import run

    bad = tmp_path / "d.json"
    bad.write_text('{"format": "robarch.durations/1", "durations_s": {"pick_gripper_from_storage": -1}}')
    r = run("export", mini_plan()[1], "--format", "gltf", "--out", tmp_path / "out", "--durations", bad)
    assert r.exit_code == 2
    assert "durations_s.pick_gripper_from_storage" in r.output and "a number of seconds >= 0" in r.output
    assert not (tmp_path / "out").exists()
