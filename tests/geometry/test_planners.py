"""RRT-Connect and shortcutting on a 2-D toy: a wall with a gap between start and goal."""

import numpy as np

from robarch.geometry.planners import PlanStatus, rrt_connect, shortcut

STEP = 0.05


def _toy(gap=True):
    def collision_fn(Q):
        Q = np.atleast_2d(Q)
        wall = (np.abs(Q[:, 0] - 0.5) < 0.05) & ~((Q[:, 1] > 0.8) & (Q[:, 1] < 0.9) if gap else False)
        outside = np.any((Q < 0) | (Q > 1), axis=1)
        return wall | outside

    def distance_fn(a, b):
        return float(np.linalg.norm(b - a))

    def extend_fn(a, b):
        k = max(1, int(np.ceil(distance_fn(a, b) / STEP)))
        return [a + (b - a) * t for t in np.linspace(0, 1, k + 1)[1:]]

    return collision_fn, distance_fn, extend_fn


def _solve(seed, gap=True, iters=3000):
    collision_fn, distance_fn, extend_fn = _toy(gap)
    rng = np.random.default_rng(seed)
    res = rrt_connect(np.array([0.1, 0.1]), np.array([0.9, 0.1]), distance_fn=distance_fn, sample_fn=lambda: rng.uniform(0, 1, 2), extend_fn=extend_fn, collision_fn=collision_fn, max_iterations=iters)
    return res, rng, (collision_fn, distance_fn, extend_fn)


def _valid(path, collision_fn):
    P = np.asarray(path)
    return not collision_fn(P).any() and np.all(np.linalg.norm(np.diff(P, axis=0), axis=1) <= STEP + 1e-9)


def test_rrt_connect_finds_continuous_free_path_through_the_gap():
    res, rng, (collision_fn, distance_fn, extend_fn) = _solve(0)
    assert res.status is PlanStatus.SOLVED and res.solved
    assert np.allclose(res.path[0], [0.1, 0.1]) and np.allclose(res.path[-1], [0.9, 0.1])
    assert _valid(res.path, collision_fn)
    assert max(p[1] for p in res.path) > 0.75  # it went through the gap


def test_shortcut_keeps_validity_and_shortens():
    res, rng, (collision_fn, distance_fn, extend_fn) = _solve(1)
    smooth = shortcut(res.path, extend_fn=extend_fn, collision_fn=collision_fn, rng=rng, iterations=200)
    length = lambda p: float(np.sum(np.linalg.norm(np.diff(np.asarray(p), axis=0), axis=1)))
    assert _valid(smooth, collision_fn)
    assert np.allclose(smooth[0], res.path[0]) and np.allclose(smooth[-1], res.path[-1])
    assert length(smooth) <= length(res.path) + 1e-9
    assert len(smooth) < len(res.path)


def test_deterministic_under_seed():
    a, _, _ = _solve(5)
    b, _, _ = _solve(5)
    assert len(a.path) == len(b.path) and all(np.array_equal(x, y) for x, y in zip(a.path, b.path))


def test_blocked_goal_reaches_the_limit_and_bad_endpoints_are_named():
    res, _, _ = _solve(2, gap=False, iters=200)
    assert res.status is PlanStatus.LIMIT_REACHED and res.path == ()
    collision_fn, distance_fn, extend_fn = _toy()
    rng = np.random.default_rng(0)
    r = rrt_connect(np.array([0.5, 0.1]), np.array([0.9, 0.1]), distance_fn=distance_fn, sample_fn=lambda: rng.uniform(0, 1, 2), extend_fn=extend_fn, collision_fn=collision_fn)
    assert r.status is PlanStatus.START_IN_COLLISION
    r = rrt_connect(np.array([0.1, 0.1]), np.array([0.5, 0.5]), distance_fn=distance_fn, sample_fn=lambda: rng.uniform(0, 1, 2), extend_fn=extend_fn, collision_fn=collision_fn)
    assert r.status is PlanStatus.GOAL_IN_COLLISION


def test_direct_connection_when_free():
    collision_fn, distance_fn, extend_fn = _toy()
    r = rrt_connect(np.array([0.1, 0.1]), np.array([0.3, 0.3]), distance_fn=distance_fn, sample_fn=lambda: np.zeros(2), extend_fn=extend_fn, collision_fn=collision_fn)
    assert r.solved and r.iterations == 0 and _valid(r.path, collision_fn)


def test_vectorised_nearest_gives_the_same_tree_and_path():
    """``distances_fn`` (one array operation per nearest-node search) finds the same nodes as the loop
    over ``distance_fn``: same path, same iterations, same checks, for the same seed."""
    collision_fn, distance_fn, extend_fn = _toy()

    def distances_fn(N, q):
        return np.linalg.norm(q[None] - N, axis=1)

    out = []
    for batched in (None, distances_fn):
        rng = np.random.default_rng(3)
        out.append(rrt_connect(np.array([0.1, 0.1]), np.array([0.9, 0.1]), distance_fn=distance_fn,
                               sample_fn=lambda: rng.uniform(0, 1, 2), extend_fn=extend_fn, collision_fn=collision_fn,
                               max_iterations=3000, distances_fn=batched))
    a, b = out
    assert a.solved and b.solved and (a.iterations, a.checks) == (b.iterations, b.checks)
    assert len(a.path) == len(b.path) and all(np.array_equal(x, y) for x, y in zip(a.path, b.path))


def test_tree_grows_past_its_first_capacity():
    from robarch.geometry.planners import _Tree

    t = _Tree(np.zeros(2), capacity=2)
    last = t.add_chain(np.arange(20, dtype=float).reshape(10, 2), 0)
    last = t.add(np.array([99.0, 99.0]), last)
    assert t.n == 12 and t.nodes.shape == (12, 2)
    path = t.path_to(last)
    assert len(path) == 12 and np.array_equal(path[0], [0, 0]) and np.array_equal(path[-1], [99, 99])
    assert t.nearest(np.array([4.1, 5.2]), lambda a, b: float(np.linalg.norm(b - a))) == 3
