import fcl
import numpy as np
import pybullet as pb
import pytest

from robarch.geometry import CollisionChecker, Scene, SceneObject, attach_beam, attach_tool, builtin_robot
from robarch.geometry.collision import obb_overlap, obb_penetration
from robarch.geometry.render import _quat
from robarch.geometry.tools import box
from robarch.geometry.transforms import pose


def _random_rotations(rng, n):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], 1)


def test_obb_test_agrees_with_fcl_on_random_box_pairs():
    rng = np.random.default_rng(0)
    n = 3000
    ca, cb = rng.uniform(-400, 400, (n, 3)), rng.uniform(-400, 400, (n, 3))
    Ra, Rb = _random_rotations(rng, n), _random_rotations(rng, n)
    ha, hb = rng.uniform(20, 300, (n, 3)), rng.uniform(20, 300, (n, 3))
    ours = obb_overlap(ca, Ra, ha, cb, Rb, hb, 0.0)
    disagree = 0
    for i in range(n):
        oa = fcl.CollisionObject(fcl.Box(*(2 * ha[i])), fcl.Transform(Ra[i], ca[i]))
        ob = fcl.CollisionObject(fcl.Box(*(2 * hb[i])), fcl.Transform(Rb[i], cb[i]))
        theirs = fcl.collide(oa, ob, fcl.CollisionRequest(), fcl.CollisionResult()) > 0
        disagree += theirs != ours[i]
    assert 0.2 < ours.mean() < 0.8  # both outcomes well represented
    assert disagree == 0


def test_penetration_depth_is_exact_for_axis_aligned_boxes():
    I = np.eye(3)[None]
    d = obb_penetration(np.zeros((1, 3)), I, np.full((1, 3), 50.0), np.array([[95.0, 0, 0]]), I, np.full((1, 3), 50.0))
    assert d[0] == pytest.approx(5.0)
    touching = obb_overlap(np.zeros((1, 3)), I, np.full((1, 3), 50.0), np.array([[100.0, 0, 0]]), I, np.full((1, 3), 50.0), 1.0)
    assert not touching[0]


def _random_scene(rng, n_beams=20):
    objs = []
    for i in range(n_beams):
        R = _random_rotations(rng, 1)[0]
        c = rng.uniform([1000, 500, 500], [5000, 4500, 3500])
        objs.append(SceneObject(f"b{i}", "beam", "assembled", pose(R, c), (box("box", (0, 0, 0), (rng.uniform(2000, 4500), 100, 100)),)))
    return Scene(tuple(objs))


def _random_configs(m, rng, n):
    Q = rng.uniform(m.lower, m.upper, size=(n, m.dof))
    Q[:, 0] = rng.uniform(1000, 5000, n)
    Q[:, 1] = rng.uniform(500, 4500, n)
    Q[:, 2] = rng.uniform(2500, 6000, n)
    return Q


def _pybullet_env_collides(cid, boxes_robot, boxes_scene, tol_m):
    """Any robot box penetrating any scene box by more than tol, by pybullet's narrow phase."""
    ids_r, ids_s = [], []
    for ids, boxes in ((ids_r, boxes_robot), (ids_s, boxes_scene)):
        for ext, T in boxes:
            cs = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=(np.asarray(ext) / 2000.0).tolist(), physicsClientId=cid)
            ids.append(pb.createMultiBody(0, cs, -1, (T[:3, 3] / 1000.0).tolist(), _quat(T[:3, :3]), physicsClientId=cid))
    pb.performCollisionDetection(physicsClientId=cid)
    hit = False
    for a in ids_r:
        for b in ids_s:
            if any(c[8] < -tol_m for c in pb.getClosestPoints(a, b, 0.0, physicsClientId=cid)):
                hit = True
    for i in ids_r + ids_s:
        pb.removeBody(i, physicsClientId=cid)
    return hit


def test_checker_agrees_with_pybullet_on_random_scenes():
    m = builtin_robot()
    rng = np.random.default_rng(42)
    cid = pb.connect(pb.DIRECT)
    try:
        compared = agree = collisions = 0
        for _ in range(4):
            scene = _random_scene(rng)
            ch = CollisionChecker(m, scene, self_collision=False, tolerance=1.0)
            Q = _random_configs(m, rng, 25)
            ours = ch.colliding(Q)
            sb = [(e, T) for _, _, e, T in scene.world_boxes()]
            for q, o in zip(Q, ours):
                rb = [(e, T) for _, _, e, T in ch.robot_world_boxes(q)]
                # skip borderline configurations (a pair within 3 mm of the tolerance)
                pen = [obb_penetration(Tr[None, :3, 3], Tr[None, :3, :3], er[None] / 2, Ts[None, :3, 3], Ts[None, :3, :3], es[None] / 2)[0] for er, Tr in rb for es, Ts in sb]
                if any(abs(p - 1.0) < 3.0 for p in pen):
                    continue
                theirs = _pybullet_env_collides(cid, rb, sb, 0.001)
                compared += 1
                agree += theirs == o
                collisions += o
    finally:
        pb.disconnect(cid)
    assert compared >= 80
    assert 0 < collisions < compared
    assert agree == compared


def test_fast_path_and_named_check_agree(small_cell):
    cell = small_cell
    scene = cell.scene(assembled=["a", "b", "c", "d"])
    ch = CollisionChecker(cell.model, scene, attached=[attach_tool("g3", cell.tool_model("g3"))])
    rng = np.random.default_rng(1)
    Q = _random_configs(cell.model, rng, 400)
    Q[:, 2] = rng.uniform(1800, 3500, 400)
    fast = ch.colliding(Q)
    named = np.array([bool(ch.check(q)) for q in Q])
    assert 0.05 < fast.mean() < 0.95
    np.testing.assert_array_equal(fast, named)
    assert ch.first_collision(Q) == int(np.flatnonzero(fast)[0])


def test_named_hit_and_allowed_pairs(small_cell):
    cell = small_cell
    m = cell.model
    kin = cell.kin
    # put the tool interface inside beam c: the gripper must be reported against c
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # tool z down
    T[:3, 3] = (1500, 2000, 150)
    from robarch.geometry.motions import flange_for_interface

    target = flange_for_interface(kin, T)
    G = kin.sample_gantry(target, np.random.default_rng(0), 10)
    q = next(s.q[0] for g in G if len(s := kin.ik(target, g)))
    scene = cell.scene(assembled=["a", "b", "c"])
    gm = cell.tool_model("g3")
    ch = CollisionChecker(m, scene, attached=[attach_tool("g3", gm)])
    hits = ch.check(q)
    assert any(h.robot == "g3" and h.obstacle == "c" and not h.self_collision for h in hits)
    assert "g3" in str(hits[0]) or "c" in str(hits[0])
    allowed = CollisionChecker(m, scene, attached=[attach_tool("g3", gm)], allowed=[("g3", "c")])
    assert not any(h.obstacle == "c" and h.robot == "g3" for h in allowed.check(q))


def test_touching_faces_are_free_and_held_beam_is_checked(small_cell):
    cell = small_cell
    # beam a rests on the platform (bottom face at z = 0): touching, not colliding
    scene = cell.scene(assembled=["a"])
    ch = CollisionChecker(cell.model, scene, self_collision=False)
    wb = {o: T for o, _, _, T in scene.world_boxes()}
    assert np.isclose(wb["a"][2, 3], 50.0)
    g = cell.grasps("a")[0]
    gm = cell.tool_model("g3")
    held = attach_beam(cell.design.beam("a"), gm, g)
    assert held.kind == "beam"
    ch2 = CollisionChecker(cell.model, cell.scene(assembled=["b"]), attached=[attach_tool("g3", gm), held])
    assert ch2.n_robot_boxes == len(cell.model.shapes) + len(gm.boxes) + 1
    assert ch.n_scene_boxes == len(scene.world_boxes())


def test_self_collision_detected_and_home_is_free(small_cell):
    m = small_cell.model
    empty = Scene(())
    ch = CollisionChecker(m, empty)
    home = np.array([3000, 2000, 4000, 0, 0.3, 0.2, 0, 0.5, 0])
    assert ch.check(home) == ()
    folded = np.array([3000, 2000, 4000, 0, 2.6, -3.1, 0, 0, 0])  # forearm folded back into the arm
    hits = ch.check(folded)
    assert hits and all(h.self_collision for h in hits)
    assert ch.colliding(folded[None])[0]
