"""The blend rule (robarch/export/blend.py): a corner whose blend could reach an obstacle is a fine point, and
every corner the rule keeps is clear along its blend (sampled as a parabolic blend in joint space)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robarch.export.blend import BlendOptions, fine_corners, segment_reach


class PointObstacle:
    """A ball in the world against the robot's TCP (flange and tool interface points): ``slack`` is the true
    gap less the clearance, a valid lower bound for that scene (the rule bounds every body's motion, the TCP's
    included, so it must hold here too)."""

    def __init__(self, model, centre, radius):
        self.model = model
        self.centre = np.asarray(centre, float)
        self.radius = float(radius)
        self.links = (model.link_index(model.flange), model.link_index(model.tool_interface))

    def gap(self, Q):
        T = self.model.fk(np.atleast_2d(np.asarray(Q, float)))
        d = [np.linalg.norm(T[:, i, :3, 3] - self.centre, axis=1) for i in self.links]
        return np.minimum(*d) - self.radius

    def slack(self, Q, *, clearance=0.0, cap=50.0, weights=None, refine=False):
        return np.minimum(self.gap(Q) - clearance, cap)


@pytest.fixture(scope="module")
def corner(mini_cell):
    """An L of the gantry: 300 mm along x, then 300 mm along y, the arm still; TCP positions of the three points."""
    from robarch.geometry.sweep import SweepBound

    model = mini_cell.model
    q0 = np.clip(np.zeros(model.dof), model.lower, model.upper)
    q0[:3] = [3000.0, 2000.0, 4000.0]
    q1, q2 = q0.copy(), q0.copy()
    q1[0] += 300.0
    q2[0] += 300.0
    q2[1] += 300.0
    Q = np.stack([q0, q1, q2])
    ti = model.link_index(model.tool_interface)
    return model, SweepBound(model), Q, model.fk(Q)[:, ti, :3, 3]


def _polyline_gap(obstacle, Q, n=400):
    t = np.linspace(0.0, 1.0, n)[:, None]
    P = np.concatenate([Q[k][None] + t * (Q[k + 1] - Q[k])[None] for k in range(len(Q) - 1)])
    return float(obstacle.gap(P).min())


def _blend_gap(obstacle, q_prev, q_k, q_next, r_in, r_out, n=400):
    """Quadratic Bézier (a parabolic blend in joint space) from a on the incoming to b on the outgoing segment."""
    a, b = q_k + r_in * (q_prev - q_k), q_k + r_out * (q_next - q_k)
    t = np.linspace(0.0, 1.0, n)[:, None]
    B = (1 - t) ** 2 * a[None] + 2 * t * (1 - t) * q_k[None] + t ** 2 * b[None]
    return float(obstacle.gap(B).min())


def test_a_corner_whose_blend_could_reach_an_obstacle_is_a_fine_point(corner):
    model, sweep, Q, P = corner
    # z50 blends start up to 80 mm (1.6 x 50) before the corner: a parabolic blend from there passes 20 mm from
    # each leg inside the L; a 15 mm ball 25 mm from both legs is clear of the polyline and in the blend's way
    inside = P[1] + 25.0 * (P[0] - P[1]) / np.linalg.norm(P[0] - P[1]) + 25.0 * (P[2] - P[1]) / np.linalg.norm(P[2] - P[1])
    near = PointObstacle(model, inside, 15.0)
    assert _polyline_gap(near, Q) > 9.0
    r = segment_reach(model, sweep, Q[1], Q[0], 50.0, BlendOptions())
    assert 80.0 / 300.0 <= r <= 0.5
    assert _blend_gap(near, Q[0], Q[1], Q[2], r, r) < 0  # the blend the controller may run goes through the ball
    assert fine_corners(near, sweep, Q, 50.0, clearance=0.0) == (1,)
    # the same ball 2 m away: the corner keeps its zone; a 1 mm zone's blend stays clear of the near ball
    far = PointObstacle(model, P[1] + np.array([0.0, 0.0, 2000.0]), 20.0)
    assert fine_corners(far, sweep, Q, 50.0, clearance=0.0) == ()
    assert fine_corners(near, sweep, Q, 1.0, clearance=0.0) == ()
    # and a clearance asked for counts: 10 mm more than the far ball's gap makes it fine
    assert fine_corners(far, sweep, Q, 50.0, clearance=float(far.gap(Q[1:2])[0]) + 10.0) == (1,)


@settings(max_examples=40, deadline=None)
@given(offset=st.tuples(*[st.floats(-150.0, 150.0)] * 3), radius=st.floats(1.0, 60.0), zone=st.sampled_from([1.0, 5.0, 50.0]),
       start=st.floats(0.1, 1.0))
def test_every_kept_corner_is_clear_along_its_blend(corner, offset, radius, zone, start):
    model, sweep, Q, P = corner
    obstacle = PointObstacle(model, P[1] + np.asarray(offset), radius)
    if _polyline_gap(obstacle, Q) <= 0:
        return  # not a certified polyline
    if fine_corners(obstacle, sweep, Q, zone, clearance=0.0):
        return
    opt = BlendOptions()
    r_in = segment_reach(model, sweep, Q[1], Q[0], zone, opt)
    r_out = segment_reach(model, sweep, Q[1], Q[2], zone, opt)
    # a blend may start anywhere up to its reach: the largest and a shorter one
    for f in (1.0, start):
        assert _blend_gap(obstacle, Q[0], Q[1], Q[2], f * r_in, f * r_out) >= -1e-6


def test_the_mini_program_s_corners_follow_the_rule(mini_program):
    """Fine corners are written as fine points / no blend, kept ones with the speed class's zone."""
    from robarch.export.rapid import write_rapid

    motions = [m for _, m in mini_program.movements() if m.q is not None]
    corners = sum(len(m.q) - 2 for m in motions if len(m.q) > 2)
    fine = sum(len(m.fine) for m in motions)
    assert 0 < fine < corners
    text = "".join(write_rapid(mini_program).values())
    for m in motions:
        for k in range(1, len(m.q)):
            line = next(ln for ln in text.splitlines() if f"MoveAbsJ j{m.id}_{k}\\" in ln)
            want = "fine" if k == len(m.q) - 1 or k in m.fine else f"z{int(round(m.zone))}"
            assert f", {want}, " in line, line


def test_urscript_radii_and_krl_stops_follow_the_rule(mini_program, monkeypatch):
    """URScript: r = 0 at fine corners and the last waypoint, the zone (m) elsewhere (the gantry check and the
    validation bypassed: the movements are Mini's); KRL: every point an exact stop."""
    from robarch.export import urscript
    from robarch.export.krl import write_krl

    monkeypatch.setattr(urscript, "check_robot", lambda model, kin: None)
    monkeypatch.setattr(urscript, "validate", lambda program, **kw: None)
    lines = [ln for ln in next(iter(urscript.write_urscript(mini_program).values())).splitlines() if "movej(" in ln][1:]
    want = [m.zone_at(k) / 1000.0 for _, m in mini_program.movements() if m.q is not None for k in range(1, len(m.q))]
    assert len(lines) == len(want)
    assert [float(ln.rsplit("r=", 1)[1].rstrip(")")) for ln in lines] == pytest.approx(want)
    assert 0 < sum(w == 0 for w in want) < len(want)
    src = next(t for n, t in write_krl(mini_program).items() if n.endswith(".src"))
    assert "C_PTP" not in src and "$APO" not in src
