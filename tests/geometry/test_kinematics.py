import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robarch.errors import InputError
from robarch.geometry import Kinematics, builtin_robot, load_robot, nearest_equivalent
from robarch.geometry.transforms import rotation_angle

from .test_robot import _toy


@pytest.fixture(scope="module")
def kin():
    return Kinematics.from_model(builtin_robot())


def _random_q(kin, rng, n):
    m = kin.model
    return rng.uniform(m.lower, m.upper, size=(n, m.dof))


def ik_round_trip_rate(kin, rng, n):
    """Share of random reachable poses whose IK contains the original configuration (mod 2π)."""
    Q = _random_q(kin, rng, n)
    T = kin.flange_pose(Q)
    q6, ok = kin.ik_arm(T, kin.base_pose(Q[:, list(kin.gantry_joints)]))
    hits = 0
    for i in range(n):
        cand = q6[i, ok[i]]
        d = np.abs((cand - Q[i, 3:] + np.pi) % (2 * np.pi) - np.pi)
        hits += bool(cand.size) and d.max(axis=1).min() < 1e-6
    return hits / n


def test_ik_round_trip_success_rate(kin):
    rate = ik_round_trip_rate(kin, np.random.default_rng(11), 3000)
    assert rate >= 0.99, rate


def test_every_branch_reproduces_the_pose(kin):
    rng = np.random.default_rng(3)
    Q = _random_q(kin, rng, 200)
    for q in Q:
        T = kin.flange_pose(q)
        sols = kin.ik(T, q[:3])
        assert len(sols) >= 1
        assert len(set(sols.branch.tolist())) == len(sols)
        Ts = kin.flange_pose(sols.q)
        np.testing.assert_allclose(Ts[:, :3, 3], np.repeat(T[None, :3, 3], len(sols), 0), atol=1e-6)
        assert np.all(rotation_angle(Ts[:, :3, :3], T[None, :3, :3]) < 1e-6)
        assert np.all(kin.model.within_limits(sols.q))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=9, max_size=9))
def test_fk_ik_consistency_property(u):
    kin = Kinematics.from_model(builtin_robot())
    m = kin.model
    q = m.lower + np.asarray(u) * (m.upper - m.lower)
    T = kin.flange_pose(q)
    sols = kin.ik(T, q[:3], seed=q)
    assert len(sols) >= 1
    # with the seed, the original configuration itself comes back (whole turns included)
    assert np.min(np.max(np.abs(sols.q - q), axis=1)) < 1e-5


def test_unreachable_pose_has_no_solution(kin):
    T = np.eye(4)
    T[:3, 3] = (0, 0, 0)
    assert len(kin.ik(T, np.array([5000.0, 3000.0, 6000.0]))) == 0


def test_sample_gantry_is_deterministic_within_limits_and_reaches(kin):
    rng = np.random.default_rng(0)
    T = kin.flange_pose(np.array([3000, 2000, 4000, 0.3, 0.4, -0.2, 0.1, 0.8, 0.2]))
    g1 = kin.sample_gantry(T, np.random.default_rng(5), 20)
    g2 = kin.sample_gantry(T, np.random.default_rng(5), 20)
    np.testing.assert_array_equal(g1, g2)
    assert g1.shape == (20, 3)
    m = kin.model
    assert np.all((g1 >= m.lower[:3]) & (g1 <= m.upper[:3]))
    wc = kin.wrist_centre(T)
    reachable = sum(len(kin.ik(T, g)) > 0 for g in g1)
    assert reachable >= 15
    # every sample puts the wrist centre within the arm's reach of the shoulder
    for g in g1:
        b = kin.base_pose(g[None])[0]
        shoulder = b @ kin.T_base_j1 @ np.array([0, 0, kin.shoulder[1], 1.0])
        assert np.linalg.norm(wc - shoulder[:3]) <= kin.reach + kin.shoulder[0] + 1e-6
    assert not np.array_equal(kin.sample_gantry(T, rng, 20), g1)


def test_nearest_equivalent_moves_by_whole_turns_within_limits():
    lo, hi = np.array([-7.0, -3.2]), np.array([7.0, 3.2])
    q = np.array([0.1, 0.1])
    out = nearest_equivalent(q, np.array([6.2, 6.2]), lo, hi)
    np.testing.assert_allclose(out, [0.1 + 2 * np.pi, 0.1])


def test_non_spherical_wrist_is_rejected(tmp_path):
    with pytest.raises(InputError, match="6-axis"):
        Kinematics.from_model(load_robot(_toy(tmp_path)))
