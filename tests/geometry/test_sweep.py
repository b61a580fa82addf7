"""The bound between checked waypoints: a path that is free at its waypoints but clips an obstacle
between them is caught, the bound is an upper bound of the displacement, and clearance is honoured."""

from __future__ import annotations

import numpy as np
import pytest

from robarch.geometry import CollisionChecker, Scene, SceneObject, builtin_robot
from robarch.geometry.sweep import SweepBound, certify_path
from robarch.geometry.tools import Box
from tests.geometry.conftest import gantry_q




def _obstacle_on_the_sweep(m, q_mid, size=60.0):
    """A small box where the tool changer is at ``q_mid``."""
    p = m.fk(q_mid)[m.link_index("tool_changer")][:3, 3]
    T = np.eye(4)
    T[:3, 3] = p
    return Scene((SceneObject("post", "env", "static", T, (Box("post", np.full(3, size), np.eye(4)),)),))


def test_bound_is_an_upper_bound_of_every_point_displacement():
    m = builtin_robot()
    sweep = SweepBound(m)
    rng = np.random.default_rng(1)
    for _ in range(200):
        a = rng.uniform(m.lower, m.upper)
        b = a + rng.normal(scale=[50, 50, 50, .2, .2, .2, .3, .3, .3])
        b = np.clip(b, m.lower, m.upper)
        bound = float(sweep.delta(b - a))
        for t in np.linspace(0, 1, 11):
            Ta, Tt = m.fk(a), m.fk(a + t * (b - a))
            for s in m.shapes:
                corners = np.array([[x, y, z, 1.0] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * np.r_[s.extents / 2, 1]
                pa = (Ta[s.link_index] @ s.local @ corners.T)[:3]
                pt = (Tt[s.link_index] @ s.local @ corners.T)[:3]
                assert np.linalg.norm(pt - pa, axis=0).max() <= bound * t + 1e-6


def test_a_motion_free_at_its_waypoints_that_clips_an_obstacle_between_them_is_caught():
    m = builtin_robot()
    a, b = gantry_q(m, joint_1=-0.6, joint_3=-0.6), gantry_q(m, joint_1=0.6, joint_3=-0.6)
    scene = _obstacle_on_the_sweep(m, (a + b) / 2)
    checker = CollisionChecker(m, scene)
    Q = np.stack([a, b])
    assert not checker.colliding(Q).any()  # both waypoints are free ...
    assert checker.colliding(((a + b) / 2)[None])[0]  # ... the middle is not
    r = certify_path(checker, SweepBound(m), Q, clearance=0.0)
    assert not r.ok and r.hit is not None and r.hit.obstacle == "post" and 0.0 < r.t < 1.0


def test_a_clear_motion_is_certified_with_its_bound_and_clearance():
    m = builtin_robot()
    a, b = gantry_q(m, joint_1=-0.6, joint_3=-0.6), gantry_q(m, joint_1=0.6, joint_3=-0.6)
    far = _obstacle_on_the_sweep(m, gantry_q(m, joint_1=3.0, joint_3=-0.6))  # behind the start, out of the sweep
    checker = CollisionChecker(m, far)
    for c in (0.0, 10.0):
        r = certify_path(checker, SweepBound(m), np.stack([a, b]), clearance=c)
        assert r.ok and r.clearance == c and 0 < r.bound <= 200.0 and r.waypoints >= 2


@pytest.mark.parametrize("gap", [5.0, 15.0])
def test_clearance_is_a_distance_not_a_contact(gap):
    """A waypoint ``gap`` mm from an obstacle passes at clearance < gap and fails above it."""
    m = builtin_robot()
    q = gantry_q(m, joint_1=0.3)
    W = CollisionChecker(m, Scene(())).robot_world_boxes(q)
    part, name, ext, T = next(x for x in W if x[0] == "link_1")
    # an obstacle box beside link_1's box, along its x axis, gap mm away
    P = T.copy()
    P[:3, 3] = T[:3, 3] + T[:3, 0] * (ext[0] / 2 + gap + 50.0)
    scene = Scene((SceneObject("wall", "env", "static", P, (Box("wall", np.full(3, 100.0), np.eye(4)),)),))
    checker = CollisionChecker(m, scene)
    assert certify_path(checker, SweepBound(m), q[None], clearance=gap - 1.0).ok
    r = certify_path(checker, SweepBound(m), q[None], clearance=gap + 1.0)
    assert not r.ok and r.hit.obstacle == "wall" and abs(r.distance - gap) < 1.0
