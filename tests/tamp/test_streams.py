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
    assert not np.allclose(a.trajectory.q, b.trajectory.q) and not np.allclose(b.trajectory.q, c.trajectory.q)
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
