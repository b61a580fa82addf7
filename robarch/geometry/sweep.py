"""What happens between checked waypoints: a swept-distance bound and certification that densifies until it holds.

**The bound.** Between two configurations ``a`` and ``b`` joined in joint space
(``q(t) = a + t (b - a)``, what ``MoveAbsJ``/``PTP``/``movej`` execute), a point of
a body moved by joints ``j1 … jn`` moves at most

    δ = Σ_prismatic |Δq_j|  +  Σ_revolute ρ_j |Δq_j|

where ``ρ_j`` bounds the distance from joint ``j``'s axis to any point of the body
for every configuration: the sum of the joint-origin offsets from ``j`` down the
chain to the body's link plus the farthest corner of the body's box in its link
frame (triangle inequality; a turn by ``Δq`` moves a point at distance ``r`` from
the axis along an arc of ``r |Δq|``). :class:`SweepBound` computes ``ρ`` once per
robot and carried objects (robot links, tool, held beam) and ``δ`` as the largest
over all bodies.

**The guarantee.** If at both ends of such a segment every non-allowed pair is at
least ``c + δ/2`` apart (robot against the scene) and ``c + δ`` apart (two robot
bodies: both move), then every configuration in between is within ``δ/2`` of one
end, so the pair stays at least ``c`` apart along the whole segment.
:func:`certify_path` checks the waypoints of a path at those margins with the
collision kernel's lower bound of the distance (the separating-axis gap, never
more than the true distance; FCL's exact distance where that is not enough) and
splits every segment whose ends do not keep them, halving ``δ``, until they do or
``δ`` is below ``min_bound`` (then the path is rejected, naming the pair).
A certified path therefore means "every non-allowed pair at least ``c`` apart at
every point of the joint-space motion", not only at the samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robarch.geometry.collision import Attached, CollisionChecker, Hit
from robarch.geometry.robot import RobotModel


class SweepBound:
    """Swept-distance bound of a robot with carried objects: ``rho`` (B, dof) per body and joint."""

    def __init__(self, model: RobotModel, attached: tuple[Attached, ...] | list = ()) -> None:
        self.model = model
        ti = model.link_index(model.tool_interface)
        bodies = [(s.link_index, np.asarray(s.local, float), np.asarray(s.extents, float) / 2) for s in model.shapes]
        bodies += [(ti, np.asarray(b.pose, float), np.asarray(b.extents, float) / 2) for a in attached for b in a.boxes]
        L = len(model.link_parent)
        off = np.array([float(np.linalg.norm(model.link_origin[i][:3, 3])) for i in range(L)])
        travel = np.zeros(L)
        for i in range(L):
            j = model.link_joint[i]
            if j >= 0 and model.link_prismatic[i]:
                travel[i] = max(abs(float(model.lower[j])), abs(float(model.upper[j])))
        rho = np.zeros((len(bodies), model.dof))
        for k, (link, local, half) in enumerate(bodies):
            reach = float(np.linalg.norm(local[:3, 3])) + float(np.linalg.norm(half))  # farthest corner from the link origin
            chain = []  # links from the body's up to the root
            i = link
            while i >= 0:
                chain.append(i)
                i = model.link_parent[i]
            below = reach  # distance bound from the current link's origin to the body
            for i in chain:  # i's joint moves every link below it, the body included
                j = model.link_joint[i]
                if j >= 0:
                    rho[k, j] = 1.0 if model.link_prismatic[i] else below
                below += off[i] + travel[i]
        self.rho = rho

    def delta(self, dq: np.ndarray) -> np.ndarray:
        """Largest displacement (mm) of any body point for joint changes ``dq`` (..., dof)."""
        return (np.abs(np.asarray(dq, float)) @ self.rho.T).max(axis=-1)


@dataclass(frozen=True, slots=True)
class PathCheck:
    """The outcome of :func:`certify_path`: ``ok``; the clearance asked for; the largest bound ``δ``
    between consecutive checked waypoints; how many waypoints were checked; the smallest margin
    kept at a checked waypoint beyond what its segments needed (mm, by the distance lower bound);
    where it failed (``index`` into the path's segments, ``t`` along it) and the pair."""

    ok: bool
    clearance: float
    bound: float
    waypoints: int
    index: int = -1
    t: float = 0.0
    hit: Hit | None = None
    distance: float | None = None


def certify_path(checker: CollisionChecker, sweep: SweepBound, Q: np.ndarray, *, clearance: float = 0.0,
                 start_bound: float = 40.0, min_bound: float = 0.5, max_waypoints: int = 200_000) -> PathCheck:
    """Certify the joint-space path through the waypoints ``Q`` (K, dof) at ``clearance`` mm (see the
    module docstring): True when every point of every segment keeps every non-allowed pair at least
    ``clearance`` apart. Segments start split so that ``δ <= start_bound`` and are halved where a
    waypoint does not keep its margin, down to ``min_bound``."""
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    c = float(clearance)
    if len(Q) == 1:
        bad = checker.colliding(Q, margin=c, self_margin=c)
        if bad[0]:
            d, h = checker.closest(Q[0], margin=c)
            if d < 0:
                return PathCheck(False, c, 0.0, 1, 0, 0.0, h, c + d)
        return PathCheck(True, c, 0.0, 1)
    dq = np.diff(Q, axis=0)
    full = sweep.delta(dq)  # (K-1,)
    k = np.maximum(1, np.ceil(full / start_bound)).astype(int)
    # intervals (segment, t0, t1) and their bound δ = full[segment] * (t1 - t0)
    seg = np.repeat(np.arange(len(dq)), k)
    t0 = np.concatenate([np.arange(n) / n for n in k])
    t1 = np.concatenate([np.arange(1, n + 1) / n for n in k])
    passed: dict[tuple[int, float], float] = {}  # point -> the largest (env) margin it kept
    checked = 0
    while True:
        b = full[seg] * (t1 - t0)
        need: dict[tuple[int, float], float] = {}
        for s_, a_, z_, bb in zip(seg.tolist(), t0.tolist(), t1.tolist(), b.tolist()):
            for key in ((s_, a_), (s_, z_)):
                key = _canon(key, len(dq))
                if need.get(key, -1.0) < bb:
                    need[key] = bb
        todo = [(key, bb) for key, bb in need.items() if passed.get(key, -np.inf) < c + bb / 2 - 1e-9]
        if not todo:
            return PathCheck(True, c, float(b.max(initial=0.0)), max(checked, len(need)))
        if len(need) > max_waypoints:
            key, _ = todo[0]
            return PathCheck(False, c, float(b.max()), checked, key[0], key[1], None, None)
        failed: set[tuple[int, float]] = set()
        # one batched check per margin level (bounds repeat: segments are split in halves)
        levels: dict[float, list[tuple[int, float]]] = {}
        for key, bb in todo:
            levels.setdefault(round(bb, 9), []).append(key)
        for bb, keys in levels.items():
            P = np.stack([Q[s_] + t_ * dq[s_] if s_ < len(dq) else Q[-1] for s_, t_ in keys])
            bad = checker.colliding(P, margin=c + bb / 2, self_margin=c + bb)
            checked += len(keys)
            for key, is_bad in zip(keys, bad.tolist()):
                if not is_bad:
                    passed[key] = c + bb / 2
                    continue
                if bb <= min_bound:  # the finest level: FCL's exact distance decides
                    q = Q[key[0]] + key[1] * dq[key[0]] if key[0] < len(dq) else Q[-1]
                    d, h = checker.closest(q, margin=c + bb / 2, self_margin=c + bb)
                    if d < 0:
                        return PathCheck(False, c, float(bb), checked, min(key[0], len(dq) - 1), key[1] if key[0] < len(dq) else 1.0,
                                         h, c + bb / 2 + d)
                    passed[key] = c + bb / 2
                    continue
                failed.add(key)
        if not failed:
            continue
        # halve every interval that ends at a failed point
        ends0 = [_canon((s_, a_), len(dq)) in failed for s_, a_ in zip(seg.tolist(), t0.tolist())]
        ends1 = [_canon((s_, z_), len(dq)) in failed for s_, z_ in zip(seg.tolist(), t1.tolist())]
        split = np.asarray(ends0) | np.asarray(ends1)
        mid = (t0 + t1) / 2
        seg = np.concatenate([seg[~split], seg[split], seg[split]])
        t0, t1 = np.concatenate([t0[~split], t0[split], mid[split]]), np.concatenate([t1[~split], mid[split], t1[split]])


def _canon(key: tuple[int, float], n: int) -> tuple[int, float]:
    """One name per point: the end of segment ``s`` is the start of segment ``s + 1``."""
    s_, t_ = key
    if t_ >= 1.0 - 1e-12:
        return (s_ + 1, 0.0) if s_ + 1 < n else (n, 0.0)
    return (s_, round(t_, 12))


__all__ = ["PathCheck", "SweepBound", "certify_path"]
