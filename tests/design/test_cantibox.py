"""The three CantiBox designs: facts as published, geometry physically coherent.

The tables below are this project's own record of the case study's facts
(lengths, methods, fixed order, tools); the tests never read ../shared. The
geometry checks are the ones the design brief asks for: every declared joint a
real contact between the two 100 x 100 beams, no other pair touching, lengths
within 5 %, joint angles agreeing with the declared clamp types (with the
disagreements the designs keep listed explicitly, none at present), the
structure inside the cell, and an assembly direction along which each beam can
actually be brought into place.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from robarch.design import Frame, load_design
from robarch.design.contacts import TOUCH_TOLERANCE, pair_contact

ROOT = Path(__file__).resolve().parents[2]
BOXES = ("CantiBoxLeft", "CantiBoxMid", "CantiBoxRight")

# reference lengths (mm), b0 ... b19
LENGTHS = {
    "CantiBoxLeft": [3522, 3522, 3751, 3750, 3700, 4581, 4178, 3884, 4178, 4255,
                     4255, 3668, 3701, 3700, 3747, 3838, 4579, 3999, 4339, 3987],
    "CantiBoxMid": [4489, 4489, 2181, 2181, 4188, 2998, 2998, 3701, 4595, 4595,
                    4188, 3701, 3701, 2400, 5023, 2442, 5023, 2442, 3701, 1901],
    "CantiBoxRight": [3522, 3522, 3751, 3751, 3000, 3538, 3884, 4178, 4581, 4178,
                      3538, 3573, 3000, 3000, 3036, 3785, 4339, 3884, 4579, 3997],
}
SCREWED = {"CantiBoxLeft": {"b11", "b15", "b17", "b19"}, "CantiBoxMid": {"b13", "b15", "b17", "b19"},
           "CantiBoxRight": {"b11", "b15", "b17", "b19"}}
ORDER = {
    "CantiBoxLeft": "b1 b0 b2 b3 b4 b9 b5 b6 b7 b12 b13 b8 b10 b11 b14 b15 b16 b17 b18 b19",
    "CantiBoxMid": " ".join(f"b{i}" for i in range(20)),
    "CantiBoxRight": "b0 b1 b2 b3 b4 b5 b6 b8 b12 b13 b7 b9 b10 b11 b14 b15 b16 b17 b18 b19",
}
TOOLS = {
    "CantiBoxLeft": "g1:PG500 g2:PG1000 g3:PG1500 c1:CL3 c2:CL3 c3:CL3M c4:CL3M s1:SL1 s2:SL1 s3:SL1",
    "CantiBoxMid": "g1:PG500 g2:PG1000 g3:PG1500 s4:SL1_G200 c1:CL3 c2:CL3 c3:CL3M c4:CL3M s1:SL1 s2:SL1",
    "CantiBoxRight": "g1:PG500 g2:PG1000 g3:PG1500 c1:CL3 c2:CL3 c3:CL3M c4:CL3M s1:SL1 s2:SL1 s3:SL1",
}
CLAMPED_JOINTS = {"CantiBoxLeft": 24, "CantiBoxMid": 24, "CantiBoxRight": 24}

#: clamped joints whose angle disagrees with the declared clamp type, kept on purpose
#: (see docs/cantibox.md): none — every clamped joint agrees in all three boxes.
KNOWN_DISAGREEMENTS: dict[str, set[tuple[str, str]]] = {name: set() for name in BOXES}
#: agreeing joints stay at least this far (deg) inside their clamp's range, not on the 90 deg boundary
MIN_ANGLE_MARGIN = 5.0

CELL = {"x": (0.0, 6000.0), "y": (0.0, 6000.0), "z": (0.0, 4200.0)}


@pytest.fixture(scope="module", params=BOXES)
def box(request):
    return request.param, load_design(ROOT / "fixtures" / "designs" / f"{request.param}.json")


def corners(beam) -> np.ndarray:
    f = beam.box_frame
    rot = np.column_stack([f.xaxis, f.yaxis, f.zaxis])
    ext = np.asarray(beam.extents) / 2
    signs = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)], dtype=float)
    return (signs * ext) @ rot.T + np.asarray(f.origin)


def moved(beam, v):
    f = beam.frame
    return dataclasses.replace(beam, frame=Frame(tuple(o + x for o, x in zip(f.origin, v)), f.xaxis, f.yaxis))


# -- facts -----------------------------------------------------------------------

def test_loads_without_errors_or_warnings(box):
    name, d = box
    assert d.name == name
    assert [str(w) for w in d.warnings] == []


def test_lengths_within_5_percent_of_the_reference(box):
    name, d = box
    ref = dict(zip((f"b{i}" for i in range(20)), LENGTHS[name]))
    assert [b.id for b in d.beams] == list(ref)
    worst = max(abs(b.length - ref[b.id]) / ref[b.id] for b in d.beams)
    print(f"{name}: worst length deviation {100 * worst:.3f} %")
    assert worst <= 0.05


def test_methods_sections_order_and_tools_are_the_case_studys(box):
    name, d = box
    methods = {b.id: b.method for b in d.beams}
    assert {i for i, m in methods.items() if m == "ground_connection"} == {"b0", "b1"}
    assert {i for i, m in methods.items() if m == "screwed"} == SCREWED[name]
    assert sum(m == "clamped" for m in methods.values()) == 14
    assert {b.section for b in d.beams} == {(100.0, 100.0)}
    assert " ".join(d.assembly_order) == ORDER[name]
    assert " ".join(f"{t.id}:{t.type}" for t in d.tools) == TOOLS[name]
    assert len(d.clamped_joints()) == CLAMPED_JOINTS[name]
    assert all(not j.clamp_type_derived for j in d.clamped_joints())  # declared, from the case study


# -- geometry --------------------------------------------------------------------

def test_every_declared_joint_is_a_real_contact(box):
    name, d = box
    far = [(j.earlier, j.later, round(pair_contact(d.beam(j.earlier), d.beam(j.later)).distance, 2))
           for j in d.joints if pair_contact(d.beam(j.earlier), d.beam(j.later)).distance > TOUCH_TOLERANCE]
    assert far == []


def test_no_other_pair_touches(box):
    name, d = box
    joined = {frozenset(j.key) for j in d.joints}
    closest = math.inf
    for i, a in enumerate(d.beams):
        for b in d.beams[i + 1:]:
            if frozenset((a.id, b.id)) not in joined:
                closest = min(closest, pair_contact(a, b).distance)
    print(f"{name}: closest pair without a joint {closest:.1f} mm apart")
    assert closest > TOUCH_TOLERANCE


def test_joint_angles_agree_with_the_clamp_types(box):
    name, d = box
    ranges = {t.id: t.angle_range_deg for t in d.tool_types if t.kind == "clamp"}
    disagree, margins = set(), []
    for j in d.clamped_joints():
        lo, hi = ranges[j.clamp_type]
        margin = min(j.angle_deg - lo, hi - j.angle_deg)
        if margin < 0:
            disagree.add((j.earlier, j.later))
        else:
            margins.append(margin)
    print(f"{name}: {len(disagree)} disagreements, smallest margin {min(margins):.1f} deg")
    assert disagree == KNOWN_DISAGREEMENTS[name]
    assert min(margins) >= MIN_ANGLE_MARGIN


def test_structure_stays_inside_the_cell(box):
    name, d = box
    pts = np.vstack([corners(b) for b in d.beams])
    for k, axis in enumerate("xyz"):
        lo, hi = CELL[axis]
        assert lo - 1e-6 <= pts[:, k].min() and pts[:, k].max() <= hi + 1e-6, (axis, pts[:, k].min(), pts[:, k].max())


def test_sills_lie_on_the_platform_and_posts_stand_on_them(box):
    name, d = box
    for sill in ("b0", "b1"):
        b = d.beam(sill)
        c = corners(b)
        assert abs(b.axis[2]) < 1e-9 and c[:, 2].min() == pytest.approx(0.0, abs=1e-6)
        posts = [j.later for j in d.joints if j.earlier == sill and j.clamp_type]
        assert len(posts) == 2
        for p in posts:
            pb = d.beam(p)
            assert abs(pb.axis[2]) > 0.8, f"{p} is a corner post: mostly upright"
            assert 0.0 <= corners(pb)[:, 2].min() <= 1.0, f"{p} stands on the platform beside its sill"
    # the four corner posts carry the face members
    posts = {j.later for j in d.joints if j.earlier in ("b0", "b1") and j.clamp_type}
    for b in d.beams:
        if b.method == "clamped" and b.id not in posts:
            assert {j.earlier for j in d.joints_into(b.id)} <= posts and len(d.joints_into(b.id)) == 2


def test_keys_interlock_three_members_each(box):
    name, d = box
    for k in SCREWED[name]:
        partners = {j.earlier for j in d.joints_into(k)}
        assert len(partners) == 3 and not any(j.earlier == k for j in d.joints)
        for p in partners:
            assert pair_contact(d.beam(k), d.beam(p)).distance <= TOUCH_TOLERANCE


def test_each_beam_can_be_brought_in_along_its_assembly_direction(box):
    """In the fixed order, sliding a beam back along its assembly direction (up to
    500 mm) never brings it within 1 mm of an earlier beam it has no joint with, and
    150 mm back it is clear of the earlier beams it is joined to: the direction
    leads into its laps; and backed off it never sinks into the platform (the
    geometry layer checks the start of the approach with no contact allowed)."""
    name, d = box
    joined = {frozenset(j.key) for j in d.joints}
    placed, blocked = [], []
    for bid in d.assembly_order:
        b = d.beam(bid)
        v = b.assembly_direction
        assert v is not None and math.isclose(math.hypot(*v), 1.0, abs_tol=1e-6)
        for s in (25.0, 50.0, 100.0, 150.0, 250.0, 500.0):
            m = moved(b, tuple(-s * x for x in v))
            if corners(m)[:, 2].min() < corners(b)[:, 2].min() - 1e-6 and corners(m)[:, 2].min() < -TOUCH_TOLERANCE:
                blocked.append((bid, "platform", s, "sinks"))
            for p in placed:
                dist = pair_contact(m, p).distance
                if frozenset((bid, p.id)) in joined:
                    if s >= 150.0 and dist <= TOUCH_TOLERANCE:
                        blocked.append((bid, p.id, s, "still joined"))
                elif dist <= TOUCH_TOLERANCE:
                    blocked.append((bid, p.id, s, "hits"))
        placed.append(b)
    assert blocked == []


#: tool rack (docs/cantibox.md): two rows of storage frames in front of the boxes
RACK_ROWS_Y = (-1500.0, -2700.0)
#: storage frames of one row at least this far apart (the clamp model reaches 400 mm along -x)
RACK_MIN_PITCH = 1100.0
#: a tool held at its storage frame keeps the robot and itself this far from every other stored tool
RACK_MIN_CLEARANCE = 300.0


def test_tool_rack_and_pickup_station_follow_the_cell_layout(box):
    name, d = box
    rows: dict[float, list[float]] = {}
    for t in d.tools:
        f = t.storage
        assert f.origin[1] in RACK_ROWS_Y and f.origin[2] == 900.0 and 0.0 <= f.origin[0] <= 10000.0
        assert f.xaxis == pytest.approx((1.0, 0.0, 0.0)) and f.zaxis == pytest.approx((0.0, 0.0, -1.0))
        rows.setdefault(f.origin[1], []).append(f.origin[0])
    for xs in rows.values():
        xs.sort()
        assert min((b - a for a, b in zip(xs, xs[1:])), default=math.inf) >= RACK_MIN_PITCH
    assert abs(RACK_ROWS_Y[0] - RACK_ROWS_Y[1]) >= RACK_MIN_PITCH
    p = d.pickup_station
    assert math.dist(p.origin, (8500.0, 3000.0, 900.0)) < 1.0 and p.zaxis == pytest.approx((0.0, 0.0, -1.0))


def test_every_tool_docks_at_its_storage_frame_clear_of_its_neighbours(box):
    """The robot carrying a tool moves the last 200 mm down onto its storage frame
    (as the exporter's rack motion does: robarch/export/expand.py) without collision,
    every other tool stored; at the docked pose the robot and the tool stay
    RACK_MIN_CLEARANCE from the other stored tools."""
    import fcl

    from robarch.geometry import CollisionChecker, Workcell, attach_tool
    from robarch.geometry.motions import flange_for_interface, linear_motion
    from robarch.geometry.transforms import frame_matrix, translation

    def obj(ext, T):
        return fcl.CollisionObject(fcl.Box(*ext), fcl.Transform(T[:3, :3], T[:3, 3]))

    name, d = box
    cell = Workcell.from_design(d)
    failed, closest = [], (math.inf, None)
    for t in d.tools:
        scene = cell.scene(assembled=(), on_robot=[t.id])
        checker = CollisionChecker(cell.model, scene, attached=[attach_tool(t.id, cell.tool_model(t.id))])
        S = frame_matrix(t.storage)
        on, z = flange_for_interface(cell.kin, S), S[:3, 2]
        G = cell.kin.sample_gantry(on, np.random.default_rng(0), 12)
        r = linear_motion(cell.kin, checker, translation(-200.0 * z) @ on, z, 200.0, gantry=G, label=f"dock {t.id}")
        if not r.ok:
            failed.append((t.id, r.message))
            continue
        others = [(oid, ext, T) for oid, _, ext, T in scene.world_boxes() if scene.get(oid).kind == "tool"]
        for part, _, ext, T in checker.robot_world_boxes(r.q[-1]):
            for oid, ext2, T2 in others:
                dist = fcl.distance(obj(ext, T), obj(ext2, T2), fcl.DistanceRequest(), fcl.DistanceResult())
                closest = min(closest, (dist, f"{t.id} docked: {part} - {oid}"))
    print(f"{name}: every tool docks; closest to a neighbour {closest[0]:.0f} mm ({closest[1]})")
    assert failed == []
    assert closest[0] >= RACK_MIN_CLEARANCE, closest


def builder():
    spec = importlib.util.spec_from_file_location("build_cantibox", ROOT / "tools" / "build_cantibox.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_fixtures_are_the_builders_output_byte_for_byte():
    mod = builder()
    for name in BOXES:
        text = mod.dumps(mod.design_dict(name))
        assert text == (ROOT / "fixtures" / "designs" / f"{name}.json").read_text(encoding="utf-8"), name
        assert mod.dumps(mod.design_dict(name)) == text  # and the builder is deterministic


@pytest.mark.parametrize("name, forced", [("CantiBoxLeft", 4), ("CantiBoxMid", 3), ("CantiBoxRight", 4)])
def test_parallel_posts_would_force_disagreements_the_flared_boxes_avoid(name, forced):
    """Why the boxes flare (docs/cantibox.md): with the four posts parallel (a sheared
    box) the best choice of beam senses still leaves this many clamped joints
    disagreeing; the designed geometry leaves none."""
    mod = builder()
    facts, lines = mod.build_geometry(name)
    assert mod.orient(facts, lines) == len(KNOWN_DISAGREEMENTS[name]) == 0
    layout = mod.LAYOUT[name]
    saved = layout["lean"]
    try:
        layout["lean"] = {corner: (0.15, 0.10) for corner in saved}
        facts, lines = mod.build_geometry(name)
        assert mod.orient(facts, lines) == forced
    finally:
        layout["lean"] = saved
