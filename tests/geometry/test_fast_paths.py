"""The geometry's fast paths give the answers of the plain ones: batched collision checks against
checking one configuration at a time and against testing every pair, the batched named check,
the all-at-once unwrapping of IK paths, and the batched branch checks of a path."""

from __future__ import annotations

import numpy as np
import pytest

from robarch.geometry import CollisionChecker, Scene, SceneObject, attach_beam, attach_tool
from robarch.geometry import motions
from robarch.geometry.collision import _fcl_penetrates, obb_overlap
from robarch.geometry.kinematics import nearest_equivalent
from robarch.geometry.motions import assembly_approach, clamp_detach, flange_for_interface, unwrap_paths
from robarch.geometry.tools import box
from robarch.geometry.transforms import inverse, pose


def _scene_and_checker(cell, rng):
    """The small frame with random extra beams, a held beam touching its neighbours (allowed pairs)."""
    objs = list(cell.scene(assembled=["a", "b"], on_robot=["g3"]).objects)
    for i in range(12):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        w, x, y, z = q
        R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        c = rng.uniform([800, 600, 300], [4200, 3400, 2500])
        objs.append(SceneObject(f"x{i}", "beam", "assembled", pose(R, c), (box("box", (0, 0, 0), (rng.uniform(800, 3000), 100, 100)),)))
    scene = Scene(tuple(objs))
    beam = cell.design.beam("c")
    gm = cell.tool_model("g3")
    g = cell.grasps("c")[0]
    held = [attach_tool("g3", gm), attach_beam(beam, gm, g)]
    allowed = [("c", "a"), ("c", "b"), ("c", "x0")]
    return scene, CollisionChecker(cell.model, scene, attached=held, allowed=allowed), g


def _configs(cell, rng, n):
    """Random configurations over the frame and short paths (neighbouring configurations in one batch)."""
    m = cell.model
    Q = rng.uniform(m.lower, m.upper, size=(n, m.dof))
    Q[:, 0] = rng.uniform(1000, 4000, n)
    Q[:, 1] = rng.uniform(800, 3200, n)
    Q[:, 2] = rng.uniform(1800, 3500, n)
    near = Q[: n // 2] + rng.normal(0, [30, 30, 30, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05], size=(n // 2, m.dof))
    return np.clip(np.concatenate([Q, near]), m.lower, m.upper)


def _plain_colliding(ch: CollisionChecker, q) -> bool:
    """Every (robot box, scene box) pair that may not touch, and every self pair, by the exact box test."""
    rb = ch.robot_world_boxes(q)
    allowed = {frozenset(p) for p in ch._allowed}
    for part, _, ext, T in rb:
        for obj, _, e2, T2 in ch.scene.world_boxes():
            if frozenset((part, obj)) in allowed:
                continue
            if obb_overlap(T[None, :3, 3], T[None, :3, :3], ext[None] / 2, T2[None, :3, 3], T2[None, :3, :3], e2[None] / 2, ch.tolerance)[0]:
                return True
    for a, b in zip(ch._self_a, ch._self_b):
        (_, _, ea, Ta), (_, _, eb, Tb) = rb[a], rb[b]
        if obb_overlap(Ta[None, :3, 3], Ta[None, :3, :3], ea[None] / 2, Tb[None, :3, 3], Tb[None, :3, :3], eb[None] / 2, ch.tolerance)[0]:
            return True
    return False


def _plain_check(ch: CollisionChecker, q) -> list[tuple]:
    """Every colliding pair, testing every pair (no bounding-box pruning), confirmed with FCL."""
    import fcl

    rb = ch.robot_world_boxes(q)
    allowed = {frozenset(p) for p in ch._allowed}
    out = []
    for part, name, ext, T in rb:
        for obj, oname, e2, T2 in ch.scene.world_boxes():
            if frozenset((part, obj)) in allowed:
                continue
            if obb_overlap(T[None, :3, 3], T[None, :3, :3], ext[None] / 2, T2[None, :3, 3], T2[None, :3, :3], e2[None] / 2, ch.tolerance)[0]:
                oa = fcl.CollisionObject(fcl.Box(*ext), fcl.Transform(T[:3, :3], T[:3, 3]))
                ob = fcl.CollisionObject(fcl.Box(*e2), fcl.Transform(T2[:3, :3], T2[:3, 3]))
                if _fcl_penetrates(oa, ob, ch.tolerance):
                    out.append((part, obj, name, f"{obj}/{oname}", False))
    for a, b in zip(ch._self_a, ch._self_b):
        (pa, na, ea, Ta), (pb, nb, eb, Tb) = rb[a], rb[b]
        if obb_overlap(Ta[None, :3, 3], Ta[None, :3, :3], ea[None] / 2, Tb[None, :3, 3], Tb[None, :3, :3], eb[None] / 2, ch.tolerance)[0]:
            oa = fcl.CollisionObject(fcl.Box(*ea), fcl.Transform(Ta[:3, :3], Ta[:3, 3]))
            ob = fcl.CollisionObject(fcl.Box(*eb), fcl.Transform(Tb[:3, :3], Tb[:3, 3]))
            if _fcl_penetrates(oa, ob, ch.tolerance):
                out.append((pa, pb, na, nb, True))
    return out


def _named(hits) -> list[tuple]:
    return [(h.robot, h.obstacle, h.robot_box, h.obstacle_box, h.self_collision) for h in hits]


def test_batched_collision_answers_like_one_configuration_at_a_time_and_every_pair(small_cell):
    rng = np.random.default_rng(7)
    _, ch, _ = _scene_and_checker(small_cell, rng)
    Q = _configs(small_cell, rng, 240)
    batched = ch.colliding(Q)
    one = np.array([ch.colliding(q[None])[0] for q in Q])
    np.testing.assert_array_equal(batched, one)
    assert 0.05 < batched.mean() < 0.95
    plain = np.array([_plain_colliding(ch, q) for q in Q[::3]])
    np.testing.assert_array_equal(batched[::3], plain)
    # self-collision alone (the scene's boxes do not enter)
    bare = CollisionChecker(small_cell.model, Scene(()), attached=ch.attached)
    np.testing.assert_array_equal(bare.colliding(Q), [bare.colliding(q[None])[0] for q in Q])


def test_named_check_of_many_configurations_is_check_of_each_and_tests_every_pair(small_cell):
    rng = np.random.default_rng(8)
    _, ch, _ = _scene_and_checker(small_cell, rng)
    Q = _configs(small_cell, rng, 60)
    many = ch.check_many(Q)
    first = ch.check_many(Q, limit=1)
    n_hit = 0
    for q, hs, h1 in zip(Q, many, first):
        one = ch.check(q)
        assert _named(hs) == _named(one) == _plain_check(ch, q)
        assert _named(h1) == _named(one)[:1] == _named(ch.check(q, limit=1))
        n_hit += bool(one)
    assert 0 < n_hit < len(Q)


def test_unwrapping_all_paths_at_once_is_the_path_by_path_unwrapping():
    rng = np.random.default_rng(9)
    lo = np.radians([-180, -90, -180, -400, -125, -400])
    hi = np.radians([180, 150, 75, 400, 120, 400])
    P, n = 200, 14
    start = rng.uniform(lo, hi, size=(P, 1, 6)) * 0.8
    steps = rng.normal(0, 0.06, size=(P, n, 6)).cumsum(axis=1)
    raw = (start + steps + np.pi) % (2 * np.pi) - np.pi  # canonical values, as IK gives them
    paths, steady = unwrap_paths(raw, lo, hi, 0.15)
    assert 0 < steady.sum() < P
    for p in range(P):
        path, good = raw[p].copy(), True
        for i in range(1, n):
            path[i] = nearest_equivalent(path[i], path[i - 1], lo, hi)
            if np.max(np.abs(path[i] - path[i - 1])) > 0.15:
                good = False
                break
        good = good and bool(np.all((path >= lo - 1e-9) & (path <= hi + 1e-9)))
        assert steady[p] == good
        if good:
            np.testing.assert_array_equal(paths[p], path)


def _same(a, b):
    assert a.ok == b.ok
    if a.ok:
        np.testing.assert_array_equal(a.q, b.q)
        assert (a.branch, a.checks, a.label) == (b.branch, b.checks, b.label)
        assert {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in a.details.items()} == \
               {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in b.details.items()}
    else:
        assert (a.reason, a.message, a.robot_part, a.obstacle, a.attempts) == (b.reason, b.message, b.robot_part, b.obstacle, b.attempts)


@pytest.mark.parametrize("growth", [1, 3])
def test_batched_branch_checks_take_the_branch_one_at_a_time_would(small_cell, monkeypatch, growth):
    cell = small_cell
    blocker = SceneObject("blk", "beam", "assembled", pose(np.eye(3), (1500, 2000, 700)), (box("box", (0, 0, 0), (600, 600, 600)),))
    runs = {}
    default_growth = motions.PATH_BATCH_GROWTH
    for g in (default_growth, growth):
        monkeypatch.setattr(motions, "PATH_BATCH_GROWTH", g)
        runs[g] = [
            assembly_approach(cell, "c", np.random.default_rng(1)),
            assembly_approach(cell, "c", np.random.default_rng(2), obstacles=[blocker]),
            clamp_detach(cell, ("a", "c"), np.random.default_rng(3), escape=True),
            clamp_detach(cell, ("a", "c"), np.random.default_rng(4), escape=True, obstacles=[blocker]),
        ]
    default, other = runs[default_growth], runs[growth]
    assert any(r.ok for r in default)
    for a, b in zip(default, other):
        _same(a, b)


def test_the_interface_in_flange_is_computed_once_as_before(small_cell):
    kin = small_cell.kin
    m = kin.model
    T = m.fk(np.clip(np.zeros(m.dof), m.lower, m.upper))
    want = inverse(T[kin.flange_link]) @ T[m.link_index(m.tool_interface)]
    np.testing.assert_array_equal(kin.interface_in_flange, want)
    I = pose(np.eye(3), (2000, 1000, 900))
    np.testing.assert_array_equal(flange_for_interface(kin, I), I @ inverse(want))


def test_scenes_share_the_objects_that_depend_on_the_design_only(small_cell):
    cell = small_cell
    a = cell.scene(assembled=["a", "b"], on_robot=["g3"])
    b = cell.scene(assembled=["b"], on_robot=[])
    assert a.ids == ("a", "b") + tuple(t.id for t in cell.design.tools if t.id != "g3") + tuple(o.id for o in cell.environment())
    assert b.get("b") is a.get("b") and "a" not in b and "g3" in b
    for o in (*a.objects, *b.objects):
        fresh = {x.id: x for x in cell.environment()}.get(o.id)
        if fresh is not None:
            np.testing.assert_array_equal(o.pose, fresh.pose)


def test_a_checker_takes_the_scene_boxes_of_world_boxes(small_cell):
    rng = np.random.default_rng(10)
    scene, ch, _ = _scene_and_checker(small_cell, rng)
    wb = scene.world_boxes()
    assert ch._s_obj == tuple(o for o, _, _, _ in wb)
    assert ch._s_name == tuple(f"{o}/{n}" for o, n, _, _ in wb)
    np.testing.assert_array_equal(ch._s_centre, [T[:3, 3] for *_, T in wb])
    np.testing.assert_array_equal(ch._s_rot, [T[:3, :3] for *_, T in wb])
    np.testing.assert_array_equal(ch._s_half, [e / 2 for _, _, e, _ in wb])
    again = CollisionChecker(small_cell.model, scene, attached=ch.attached)  # the cached arrays
    np.testing.assert_array_equal(again._s_centre, ch._s_centre)


def _plain_slack(ch: CollisionChecker, q, c: float, cap: float) -> float:
    """Every non-allowed pair, no bounding-box pruning: min(gap - c) against the scene, (gap - c) / 2 between parts."""
    from robarch.geometry.collision import obb_penetration

    W = ch._robot_boxes(np.asarray(q, float)[None])[0]
    best = cap
    for m in range(len(ch._m_part)):
        for s in range(ch._s_centre.shape[0]):
            if not ch._env_mask[m, s]:
                continue
            gap = -obb_penetration(W[m][None, :3, 3], W[m][None, :3, :3], ch._m_half[m][None], ch._s_centre[s][None],
                                   ch._s_rot[s][None], ch._s_half[s][None])[0]
            best = min(best, gap - c)
    for a, b in zip(*ch.self_pairs):
        gap = -obb_penetration(W[a][None, :3, 3], W[a][None, :3, :3], ch._m_half[a][None], W[b][None, :3, 3],
                               W[b][None, :3, :3], ch._m_half[b][None])[0]
        best = min(best, (gap - c) / 2)
    return best


@pytest.mark.parametrize("c", [-1.0, 5.0])
def test_batched_slack_is_the_slack_of_every_pair(small_cell, c):
    rng = np.random.default_rng(11)
    _, ch, _ = _scene_and_checker(small_cell, rng)
    Q = _configs(small_cell, rng, 60)
    fast = ch.slack(Q, clearance=c, cap=80.0)
    plain = np.array([_plain_slack(ch, q, c, 80.0) for q in Q])
    assert np.allclose(fast, plain, atol=1e-9)
    assert (fast > 0).any() and (fast < 0).any()  # clear and too-close configurations both occur
