"""Robot-agnostic motion planners over closures: RRT-Connect and shortcut smoothing.

The planners know nothing about robots: configurations are numpy vectors and
the caller supplies

* ``distance_fn(a, b) -> float``
* ``sample_fn() -> q`` (draws from a seeded generator the caller owns)
* ``extend_fn(a, b) -> sequence of q`` from ``a`` towards ``b`` in small steps,
  excluding ``a`` and ending at ``b``
* ``collision_fn(Q) -> bool array``: which of the configurations ``Q`` (K, d)
  collide (batched so a robot checker tests a whole edge at once)
* optionally ``distances_fn(N, q) -> float array``: ``distance_fn`` from every
  row of ``N`` (n, d) to ``q`` at once, the same values; RRT-Connect's
  nearest-node search then is one array operation instead of a Python loop

so they are tested on 2-D toys as well as on the gantry robot.
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

DistanceFn = Callable[[np.ndarray, np.ndarray], float]
SampleFn = Callable[[], np.ndarray]
ExtendFn = Callable[[np.ndarray, np.ndarray], Sequence[np.ndarray]]
CollisionFn = Callable[[np.ndarray], np.ndarray]
DistancesFn = Callable[[np.ndarray, np.ndarray], np.ndarray]


class PlanStatus(enum.Enum):
    SOLVED = "solved"
    START_IN_COLLISION = "start in collision"
    GOAL_IN_COLLISION = "goal in collision"
    LIMIT_REACHED = "iteration limit reached"


@dataclass(frozen=True, slots=True, eq=False)
class PlannerResult:
    status: PlanStatus
    path: tuple[np.ndarray, ...] = ()
    iterations: int = 0
    checks: int = 0

    @property
    def solved(self) -> bool:
        return self.status is PlanStatus.SOLVED


class _Tree:
    """Nodes in one (capacity, d) array grown by doubling; the nearest-node search is one
    vectorised distance over the filled rows (``distances_fn``), else a loop over ``distance_fn``."""

    __slots__ = ("_nodes", "_parents", "n")

    def __init__(self, root: np.ndarray, capacity: int = 64) -> None:
        root = np.asarray(root, float)
        self._nodes = np.empty((max(1, capacity), root.shape[0]), dtype=float)
        self._parents = np.empty(max(1, capacity), dtype=np.int64)
        self._nodes[0] = root
        self._parents[0] = -1
        self.n = 1

    @property
    def nodes(self) -> np.ndarray:
        """The filled rows (a view)."""
        return self._nodes[: self.n]

    def node(self, i: int) -> np.ndarray:
        return self._nodes[i]

    def nearest(self, q: np.ndarray, distance_fn: DistanceFn, distances_fn: DistancesFn | None = None) -> int:
        if distances_fn is not None:
            return int(np.argmin(distances_fn(self._nodes[: self.n], q)))
        return int(np.argmin([distance_fn(self._nodes[i], q) for i in range(self.n)]))

    def add(self, q: np.ndarray, parent: int) -> int:
        if self.n == self._nodes.shape[0]:
            self._nodes = np.concatenate([self._nodes, np.empty_like(self._nodes)])
            self._parents = np.concatenate([self._parents, np.empty_like(self._parents)])
        self._nodes[self.n] = q
        self._parents[self.n] = parent
        self.n += 1
        return self.n - 1

    def add_chain(self, Q: np.ndarray, parent: int) -> int:
        """Append the rows of ``Q`` as a chain below ``parent``; the index of the last one."""
        k = len(Q)
        if k == 0:
            return parent
        while self.n + k > self._nodes.shape[0]:
            self._nodes = np.concatenate([self._nodes, np.empty_like(self._nodes)])
            self._parents = np.concatenate([self._parents, np.empty_like(self._parents)])
        self._nodes[self.n: self.n + k] = Q
        self._parents[self.n] = parent
        self._parents[self.n + 1: self.n + k] = np.arange(self.n, self.n + k - 1)
        self.n += k
        return self.n - 1

    def path_to(self, i: int) -> list[np.ndarray]:
        out = []
        while i >= 0:
            out.append(self._nodes[i].copy())
            i = int(self._parents[i])
        return out[::-1]


def _free_prefix(steps: Sequence[np.ndarray], collision_fn: CollisionFn, first_block: int = 8) -> int:
    """How many leading configurations of ``steps`` are free: checked in blocks from the start, each twice
    the last (``first_block`` first), up to the block with the first collision. The same count as checking
    them all (a configuration's answer does not depend on the others checked with it); an extension towards
    a far sample in a cluttered cell usually stops early, and its later configurations are not checked. (R)"""
    n = len(steps)
    if not n:
        return 0
    Q = np.asarray(steps)
    k, size = 0, max(1, int(first_block))
    while k < n:
        hits = np.flatnonzero(collision_fn(Q[k : k + size]))
        if hits.size:
            return k + int(hits[0])
        k += size
        size *= 2
    return n


def rrt_connect(
    start: np.ndarray,
    goal: np.ndarray,
    *,
    distance_fn: DistanceFn,
    sample_fn: SampleFn,
    extend_fn: ExtendFn,
    collision_fn: CollisionFn,
    max_iterations: int = 2000,
    distances_fn: DistancesFn | None = None,
) -> PlannerResult:
    """Bidirectional RRT: grow one tree towards a sample, connect the other greedily, swap.

    The trees keep their nodes in arrays; with ``distances_fn`` the nearest-node
    search is vectorised (same result as with ``distance_fn``, faster).
    """
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    ends = collision_fn(np.stack([start, goal]))
    if ends[0]:
        return PlannerResult(PlanStatus.START_IN_COLLISION, checks=2)
    if ends[1]:
        return PlannerResult(PlanStatus.GOAL_IN_COLLISION, checks=2)
    checks = 2
    direct = list(extend_fn(start, goal))
    checks += len(direct)
    if _free_prefix(direct, collision_fn) == len(direct):
        return PlannerResult(PlanStatus.SOLVED, (start, *direct), 0, checks)
    ta, tb = _Tree(start), _Tree(goal)
    for it in range(1, max_iterations + 1):
        s = sample_fn()
        # extend tree a one edge towards the sample (as far as free)
        i = ta.nearest(s, distance_fn, distances_fn)
        steps = list(extend_fn(ta.node(i).copy(), s))
        k = _free_prefix(steps, collision_fn)
        checks += min(k + 1, len(steps))
        if k == 0:
            ta, tb = tb, ta
            continue
        i = ta.add_chain(np.asarray(steps[:k], float), i)
        qn = ta.node(i).copy()
        # connect tree b towards the new node
        j = tb.nearest(qn, distance_fn, distances_fn)
        steps = list(extend_fn(tb.node(j).copy(), qn))
        k = _free_prefix(steps, collision_fn)
        checks += min(k + 1, len(steps))
        j = tb.add_chain(np.asarray(steps[:k], float), j) if k else j
        if k == len(steps):
            pa, pb = ta.path_to(i), tb.path_to(j)
            path = pa + pb[::-1][1:]
            if not np.array_equal(path[0], start):
                path = path[::-1]
            return PlannerResult(PlanStatus.SOLVED, tuple(path), it, checks)
        ta, tb = tb, ta
    return PlannerResult(PlanStatus.LIMIT_REACHED, (), max_iterations, checks)


def shortcut(
    path: Sequence[np.ndarray],
    *,
    extend_fn: ExtendFn,
    collision_fn: CollisionFn,
    rng: np.random.Generator,
    iterations: int = 100,
) -> tuple[np.ndarray, ...]:
    """Random shortcutting: replace the stretch between two waypoints by a direct free edge.

    The result is re-densified with ``extend_fn`` so consecutive waypoints stay
    one step apart.
    """
    pts = [np.asarray(p, float) for p in path]
    if len(pts) < 3:
        return tuple(pts)
    for _ in range(iterations):
        if len(pts) < 3:
            break
        i, j = sorted(rng.choice(len(pts), size=2, replace=False))
        if j - i < 2:
            continue
        steps = list(extend_fn(pts[i], pts[j]))
        if len(steps) >= j - i:
            continue  # not shorter in steps
        if _free_prefix(steps, collision_fn) == len(steps):
            pts = pts[: i + 1] + steps[:-1] + pts[j:]
    return tuple(pts)
