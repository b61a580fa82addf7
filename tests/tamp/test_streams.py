import numpy as np
import pytest

from robarch.errors import InputError
from robarch.generate import generate
from robarch.geometry import Workcell
from robarch.pddl import parse_domain, parse_problem, parse_stream_file
from robarch.pddl.ast import StreamFile
from robarch.tamp.certify import densify
from robarch.tamp.loop import required_before
from robarch.tamp.streams import SAMPLER, TEST, GeometryStreams, build_registry, certified_facts, instances


def _files(design, experiment="E04"):
    f = generate(design, experiment)
    d = parse_domain(f.domain)
    return d, parse_problem(f.problem, domain=d), parse_stream_file(f.stream, domain=d)


def test_instances_follow_the_stream_domain(blocked_design):
    _, problem, streams = _files(blocked_design)
    facts = {}
    for a in problem.init:
        facts.setdefault(a.predicate, set()).add(a.args)
    s = next(s for s in streams.streams if s.name == "sample_assembly_motion")
    assert instances(s, facts) == [("b0", "pg1500"), ("b1", "pg1500"), ("top", "pg1500"), ("under", "pg1500")]
    assert certified_facts(s, ("b0", "pg1500"), ("t1",)) == [("traj", ("t1",)), ("assembly_traj", ("b0", "pg1500", "t1"))]


def test_registry_binds_every_stream_and_rejects_unknown(blocked_design, rng):
    _, _, streams = _files(blocked_design)
    geo = GeometryStreams(Workcell.from_design(blocked_design), rng)
    reg = build_registry(streams, geo)
    assert {n: b.kind for n, b in reg.items()} == {"sample_assembly_motion": SAMPLER, "test_traj_collides_beam": TEST}
    bogus = StreamFile("x", (streams.streams[0].__class__("sample_magic", (), streams.streams[0].domain, (), streams.streams[0].certified),))
    with pytest.raises(InputError, match="sample_magic"):
        build_registry(bogus, geo)


def test_sampler_yields_a_different_motion_per_call_and_is_seeded(blocked_design):
    cell = Workcell.from_design(blocked_design)
    runs = []
    for _ in range(2):
        geo = GeometryStreams(cell, np.random.default_rng(7))
        gen = geo.sample_assembly("b0", "pg1500")
        runs.append([next(gen) for _ in range(3)])
    a, b, c = runs[0]
    def same(x, y):
        return x.trajectory.q.shape == y.trajectory.q.shape and np.allclose(x.trajectory.q, y.trajectory.q)

    assert not same(a, b) and not same(b, c)
    for m1, m2 in zip(*runs):
        assert np.array_equal(m1.trajectory.q, m2.trajectory.q)


def test_collision_test_is_real_geometry(blocked_design, rng):
    geo = GeometryStreams(Workcell.from_design(blocked_design), rng)
    m = next(geo.sample_assembly("under", "pg1500"))
    assert geo.test_beam(m.name, "top") is True  # the cross beam sits in the way
    assert geo.test_beam(m.name, "b0") is False
    assert geo.robot_part_of(m.name, ("top",)) is not None


def test_required_before_is_the_transitive_joint_order(blocked_design):
    req = required_before(blocked_design, fixed_order=False)
    assert req["top"] == {"b0", "b1"} and req["under"] == frozenset()


def test_densify_keeps_the_waypoints():
    q = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 2.0]])
    d = densify(q, 4)
    assert len(d) == 9 and np.allclose(d[::4], q) and np.allclose(d[1], [0.25, 0.5])


def test_a_clamp_sampler_starts_with_the_motion_the_placement_probe_found():
    from tests.tamp.conftest import trapped_clamp_dict
    from robarch.design import build_design

    d = trapped_clamp_dict()
    d["beams"][3]["start"], d["beams"][3]["end"] = [600, 2000, 430], [1400, 2000, 430]
    cell = Workcell.from_design(build_design(d, "trapped.json"))
    geo = GeometryStreams(cell, np.random.default_rng(0))
    pl = geo.placement(("b0", "x"))
    calls = geo.counters.sampler_calls
    assert calls >= 2  # the probe sampled an attach and a detach motion
    attach = next(geo.sample_attach("cl3", "b0", "x"))
    detach = next(geo.sample_detach("cl3", "b0", "x"))
    assert geo.counters.sampler_calls == calls  # no new sampling for the first motions
    assert attach.kind == "attach" and detach.kind == "detach" and attach.joint == ("b0", "x")
    assert attach.trajectory.details["side"] == detach.trajectory.details["side"] == pl.side
    # and the next ones are sampled
    gen = geo.sample_attach("cl3", "b0", "x")
    next(gen)
    second = next(gen, None)
    assert second is None or geo.counters.sampler_calls > calls


def _trapped_cell():
    from tests.tamp.conftest import trapped_clamp_dict
    from robarch.design import build_design

    d = trapped_clamp_dict()
    d["beams"][3]["start"], d["beams"][3]["end"] = [600, 2000, 430], [1400, 2000, 430]
    return Workcell.from_design(build_design(d, "trapped.json"))


def _without_escape(m, rows):
    """The rows of a motion's waypoints without its way out / in (``details['escape_waypoints']``
    at the end or the start), when the sampler adds one."""
    n = int(m.trajectory.details.get("escape_waypoints", 0) or 0)
    at = m.trajectory.details.get("escape_at")
    if not n or at not in ("start", "end"):
        return rows
    return rows[n:] if at == "start" else rows[: len(rows) - n]


def test_clamp_motions_are_the_geometry_retreat_with_no_contact_allowed():
    from robarch.geometry import CollisionChecker, attach_tool
    from robarch.geometry.motions import flange_for_interface, polyline_waypoints

    cell = _trapped_cell()
    geo = GeometryStreams(cell, np.random.default_rng(0))
    pl = geo.placement(("b0", "x"))
    for m in (next(geo.sample_attach("cl3", "b0", "x")), next(geo.sample_detach("cl3", "b0", "x"))):
        assert m.allowed == ()  # the clamp touches neither beam of its joint
        cid = m.trajectory.details["clamp"]
        tm = cell.tool_model(cid)
        retreat = cell.clamp_retreat(pl, tool_model=tm, distance=geo.clamp_distance)
        assert len(retreat) == 2 and m.trajectory.details["retreat_mm"] == [round(float(d), 1) for _, d in retreat]
        # the flange follows the two legs from the on-joint pose (reversed for an attach)
        on = flange_for_interface(cell.kin, pl.jaw @ tm.attach_in_jaw)
        want = polyline_waypoints(on, retreat, step=geo.step)[:, :3, 3]
        got = cell.model.fk(m.trajectory.q)[:, cell.kin.flange_link, :3, 3]
        got = _without_escape(m, got)
        assert np.allclose(got if m.kind == "detach" else got[::-1], want, atol=1e-3)
        assert m.free_end == (-1 if m.kind == "detach" else 0)
        # the free end is clear of both joint beams with no contact allowed
        scene = cell.scene(assembled=["b0", "b1", "x"], clamps={}, on_robot=[cid])
        assert CollisionChecker(cell.model, scene, attached=[attach_tool(cid, tm)]).check(m.free_end_q) == ()


def test_a_clamp_obstacle_is_where_the_attach_motion_left_it():
    cell = _trapped_cell()
    geo = GeometryStreams(cell, np.random.default_rng(0))
    m = next(geo.sample_attach("cl3", "b0", "x"))
    tm = cell.tool_model(m.trajectory.details["clamp"])
    T = cell.model.fk(m.trajectory.q[-1])[cell.model.link_index(cell.model.tool_interface)]
    o = geo.obstacle(("b0", "x"))
    assert np.allclose(T, o.pose, atol=1e-6) and o.boxes == tm.boxes
    assert m.trajectory.details["side"] == geo.placement(("b0", "x")).side


def test_the_free_end_of_an_approach_is_tested_with_no_contact_allowed(blocked_design):
    from robarch.geometry import CollisionChecker, Scene
    from robarch.geometry.motions import Trajectory
    from robarch.tamp.streams import Motion

    geo = GeometryStreams(Workcell.from_design(blocked_design), np.random.default_rng(0))
    m = next(geo.sample_assembly("under", "pg1500"))  # its path runs through 'top' (see above)
    assert m.free_end == 0
    # the same path with every contact with 'top' allowed: only the free end counts
    parts = [*geo.cell.model.link_names, *(a.id for a in m.attached)]
    allowed = m.allowed + tuple((p, "top") for p in parts)
    strict = CollisionChecker(geo.cell.model, Scene((geo.obstacle(("top",)),)), attached=m.attached, self_collision=False)
    assert strict.colliding(_without_escape(m, m.trajectory.q)).all()  # the approach itself, not its way in
    # the path with a first waypoint moved away along the gantry, where 'top' is out of reach
    model = geo.cell.model
    far = m.trajectory.q[0].copy()
    g = int(np.flatnonzero(model.joint_prismatic)[0])
    far[g] = model.upper[g] if far[g] - model.lower[g] < model.upper[g] - far[g] else model.lower[g]
    assert not strict.colliding(far[None]).any()
    t = m.trajectory
    path = Trajectory(t.kind, t.label, t.joint_names, np.vstack([far, t.q]), t.branch, t.attached, dict(t.details), t.checks)
    for name, end in (("t_hit", -1), ("t_free", 0)):
        geo.motions[name] = Motion(name, m.stream, m.inputs, m.kind, path, m.attached, allowed, m.beam, None, end)
    assert geo.test_beam("t_hit", "top") is True and geo.test_beam("t_free", "top") is False


def test_clamp_tests_see_the_clamp_where_the_scene_puts_it():
    """Clamps on neighbouring faces of one beam (CantiBoxLeft b3-b9 and b3-b18, one of four side
    combinations free): the lazy clamp-vs-clamp test agrees with the scene the exporter builds."""
    from pathlib import Path

    from robarch.design import load_design
    from robarch.geometry import CollisionChecker, attach_tool

    design = load_design(Path(__file__).resolve().parents[2] / "fixtures" / "designs" / "CantiBoxLeft.json")
    cell = Workcell.from_design(design)
    geo = GeometryStreams(cell, np.random.default_rng(0))
    hits = 0
    for moving, sitting in ((("b3", "b9"), ("b3", "b18")), (("b3", "b18"), ("b3", "b9"))):
        ctype = cell.joint(moving).clamp_type
        for sample in (geo.sample_attach, geo.sample_detach):
            m = next(sample(ctype.lower(), *moving))
            cid = m.trajectory.details["clamp"]
            other = next(c for c in cell.tools_of_type(cell.joint(sitting).clamp_type) if c != cid)
            scene = cell.scene(clamps={other: geo.placement(sitting)}, on_robot=[cid], environment=False)
            scene = scene.without(*[t.id for t in design.tools if t.id != other])
            direct = bool(CollisionChecker(cell.model, scene, attached=[attach_tool(cid, cell.tool_model(cid))],
                                           self_collision=False).colliding(m.trajectory.q).any())
            assert geo.test_clamp(m.name, *sitting) is direct
            hits += direct
    assert hits >= 1  # with one placement per joint, at least one of these motions hits the other clamp
