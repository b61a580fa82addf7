"""The fast paths of certification give the answers of the plain computation: batched FK against a link-by-link
composition, model copies without their caches, mesh links bounded by FCL where their bounding boxes are loose."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from robarch.geometry import CollisionChecker, Scene, SceneObject, builtin_robot
from robarch.geometry.robot import _axis_rotations, arm_on_gantry, load_robot
from robarch.geometry.sweep import SweepBound, certify_path
from robarch.geometry.tools import Box
from tests.geometry.conftest import compas_fab_urdf


def _fk_link_by_link(m, Q):
    """Forward kinematics one link and one joint matrix at a time (the plain composition)."""
    n, L = Q.shape[0], len(m.link_names)
    T = np.empty((n, L, 4, 4))
    for i in range(L):
        p = m.link_parent[i]
        base = m.link_origin[i] if p < 0 else T[:, p] @ m.link_origin[i]
        j = m.link_joint[i]
        if j < 0:
            T[:, i] = base
            continue
        M = np.zeros((n, 4, 4))
        M[:, 3, 3] = 1.0
        if m.link_prismatic[i]:
            M[:, 0, 0] = M[:, 1, 1] = M[:, 2, 2] = 1.0
            M[:, :3, 3] = Q[:, j, None] * m.link_axis[i][None]
        else:
            M[:, :3, :3] = _axis_rotations(m.link_axis[i], Q[:, j], m.axis_code[i])
        T[:, i] = base @ M
    return T


def _mesh_arm():
    arm = compas_fab_urdf("abb_irb4600_40_255")
    return load_robot(arm, text=arm_on_gantry(arm))


@pytest.mark.parametrize("which", ["builtin", "mesh"])
def test_batched_fk_is_the_link_by_link_composition_to_the_bit(which):
    m = builtin_robot() if which == "builtin" else _mesh_arm()
    rng = np.random.default_rng(3)
    for n in (1, 5, 64):
        Q = rng.uniform(m.lower, m.upper, (n, m.dof))
        assert np.array_equal(m.fk(Q), _fk_link_by_link(m, Q))
    assert np.array_equal(m.fk(Q[0]), _fk_link_by_link(m, Q[:1])[0])


def test_a_model_copies_without_its_caches():
    m = builtin_robot()
    q = np.clip(np.ones(m.dof), m.lower, m.upper)
    m.fk(q)
    assert m.fk_cache
    c = pickle.loads(pickle.dumps(m))
    assert not c.fk_cache and not c.fcl_cache
    assert np.array_equal(c.fk(q), m.fk(q)) and c.joint_names == m.joint_names


def _platform(z_top=0.0):
    T = np.eye(4)
    T[:3, 3] = [4000.0, 2000.0, z_top - 50.0]
    return Scene((SceneObject("platform", "env", "static", T, (Box("platform", np.array([8000.0, 6000.0, 100.0]), np.eye(4)),)),))


def test_refined_slack_lies_between_the_box_bound_and_fcl():
    m = _mesh_arm()
    checker = CollisionChecker(m, _platform())
    assert checker.inexact and not CollisionChecker(builtin_robot(), _platform()).inexact
    rng = np.random.default_rng(5)
    lo, hi = m.lower.copy(), m.upper.copy()
    lo[2], hi[2] = 1800.0, 3000.0  # low enough for the arm to come near the platform
    Q = rng.uniform(lo, hi, (60, m.dof))
    cap = 200.0
    fast = checker.slack(Q, clearance=-1.0, cap=cap)
    sharp = checker.slack(Q, clearance=-1.0, cap=cap, refine=True)
    assert np.all(sharp >= fast)
    assert np.any(sharp > fast + 1.0)  # the mesh links' boxes are loose somewhere
    looked = 0
    for q, s in zip(Q, sharp):
        exact, _ = checker.exact_slack(q, clearance=-1.0, cap=cap)  # FCL for every pair near the bound
        if exact >= 0:  # separated (for penetrating pairs FCL's contact depth is not the smallest one)
            assert s <= exact + 1e-6
            looked += 1
    assert looked > 10


def test_a_mesh_arm_motion_is_certified_without_halving_to_the_floor_and_a_clipping_one_is_caught():
    m = _mesh_arm()
    q0 = np.clip(np.zeros(m.dof), m.lower, m.upper)
    q0[:3] = [3000.0, 2000.0, 4000.0]
    a, b = q0.copy(), q0.copy()
    a[3], b[3] = -0.8, 0.8  # joint_1 swings the arm
    a[4] = b[4] = 0.4
    sweep = SweepBound(m)
    free = CollisionChecker(m, _platform())
    pc = certify_path(free, sweep, np.stack([a, b]), clearance=-1.0)
    assert pc.ok and pc.waypoints < 400
    Qd = a[None] + np.linspace(0, 1, 201)[:, None] * (b - a)[None]
    assert not free.colliding(Qd).any()
    # a post where the flange passes half way
    p = m.fk((a + b) / 2)[m.link_index("tool0")][:3, 3]
    T = np.eye(4)
    T[:3, 3] = p
    post = Scene((SceneObject("post", "env", "static", T, (Box("post", np.full(3, 80.0), np.eye(4)),)),))
    r = certify_path(CollisionChecker(m, post), sweep, np.stack([a, b]), clearance=-1.0)
    assert not r.ok and r.hit is not None and r.hit.obstacle == "post"


def test_the_builtin_cell_read_without_yourdfpy_is_the_model_yourdfpy_reads():
    from robarch.geometry.robot import builtin_urdf_path

    own = builtin_robot()
    ref = load_robot(builtin_urdf_path("gantry-irb4600"), name="gantry-irb4600")  # through yourdfpy
    for f in ("link_names", "joint_names", "flange", "tool_interface", "self_pairs", "name"):
        assert getattr(own, f) == getattr(ref, f), f
    for f in ("link_parent", "link_origin", "link_joint", "link_axis", "link_prismatic", "joint_prismatic", "lower", "upper"):
        assert np.array_equal(getattr(own, f), getattr(ref, f)), f
    assert len(own.shapes) == len(ref.shapes)
    for a, b in zip(own.shapes, ref.shapes):
        assert (a.link, a.link_index, a.kind) == (b.link, b.link_index, b.kind)
        assert np.array_equal(a.extents, b.extents) and np.array_equal(a.local, b.local)


def test_checkers_of_the_same_content_share_a_key_and_free_move_results(monkeypatch):
    from robarch.geometry.kinematics import Kinematics
    from robarch.geometry.transit import TransitPlanner

    m = builtin_robot()
    a = np.clip(np.zeros(m.dof), m.lower, m.upper)
    a[:3] = [2000.0, 1000.0, 4000.0]
    b = a.copy()
    b[:3] = [6000.0, 3000.0, 5000.0]
    c1, c2 = CollisionChecker(m, _platform()), CollisionChecker(m, _platform())
    assert c1.key == c2.key
    assert CollisionChecker(m, _platform(z_top=10.0)).key != c1.key
    assert CollisionChecker(m, _platform(), allowed=[("link_6", "platform")]).key != c1.key
    tp = TransitPlanner(Kinematics.from_model(m), np.random.default_rng(0))
    assert tp.segment_free(a, b, c1) and tp.certify_segment(a, b, c1)
    calls = []
    plain = CollisionChecker.colliding

    def counted(self, *x, **k):
        calls.append(1)
        return plain(self, *x, **k)

    monkeypatch.setattr(CollisionChecker, "colliding", counted)
    tp2 = TransitPlanner(Kinematics.from_model(m), np.random.default_rng(1))  # a later process, a new checker
    assert tp2.segment_free(a, b, c2) and tp2.certify_segment(a, b, c2) and not calls
    tp2.segment_free(a, b, CollisionChecker(m, _platform(z_top=10.0)))  # other content: computed
    assert calls


def test_segments_proven_free_by_the_slack_give_the_answers_of_checking_every_point():
    from robarch.geometry.kinematics import Kinematics
    from robarch.geometry.transit import TransitOptions, TransitPlanner

    m = builtin_robot()
    rng = np.random.default_rng(11)
    objs = []
    for i in range(12):  # posts and beams in the gantry's working space
        T = np.eye(4)
        T[:3, 3] = rng.uniform([0, -1000, 0], [8000, 5000, 3000])
        objs.append(SceneObject(f"o{i}", "env", "static", T, (Box("b", rng.uniform(100, 1500, 3), np.eye(4)),)))
    checker = CollisionChecker(m, Scene(tuple(objs)))
    lo, hi = m.lower.copy(), m.upper.copy()
    lo[2] = 3000.0
    kin = Kinematics.from_model(m)
    answers = {}
    for prove in (True, False):
        m.segment_memo.clear()
        tp = TransitPlanner(kin, np.random.default_rng(0), TransitOptions(prove=prove))
        r = np.random.default_rng(2)
        out = []
        for _ in range(120):
            a = r.uniform(lo, hi)
            b = a.copy()
            if r.random() < 0.5:  # the gantry alone, as most staged free-move segments
                b[:3] = r.uniform(lo[:3], hi[:3])
            else:
                b = np.clip(a + r.normal(scale=[300, 300, 300, .4, .4, .4, .4, .4, .4]), lo, hi)
            out.append(tp.segment_free(a, b, checker))
        answers[prove] = out
    assert answers[True] == answers[False]
    assert 10 < sum(answers[True]) < 110  # both kinds of answer occur
