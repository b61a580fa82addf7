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

**The guarantee.** Let a pair be ``d0`` and ``d1`` apart at the two ends of such a
segment (robot against the scene). At ``t`` every point is within ``δ t`` of where it
was at the start and ``δ (1 - t)`` of where it is at the end, so the pair stays at
least ``max(d0 - δ t, d1 - δ (1 - t)) >= (d0 + d1 - δ) / 2`` apart: at least ``c``
when the slacks ``e = d - c`` satisfy ``e0 + e1 >= δ``. Between two robot bodies
(both move: ``2 δ``) the slack is half the gap less ``c``. :func:`certify_path` takes
each point's slack from the collision kernel's lower bound of the distance (the
separating-axis gap, never more than the true distance; FCL's exact distance where
that is not enough) and halves every interval whose ends do not satisfy it, until
they do or ``δ`` is below ``min_bound`` (then the path is rejected, naming the pair).
A certified path therefore means "every non-allowed pair at least ``c`` apart at
every point of the joint-space motion", not only at the samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robarch.geometry.collision import Attached, CollisionChecker, Hit
from robarch.geometry.robot import RobotModel


#: the contact tolerance of the box models (mm of penetration that is not a collision; CollisionChecker's
#: default): the clearance a request of 0 means (touching allowed, nothing deeper, anywhere along a motion)
CONTACT_TOLERANCE = 1.0


def effective_clearance(clearance: float) -> float:
    """The gap (mm) certification requires for a requested clearance: the clearance itself when positive,
    else minus the contact tolerance (pairs may touch, as the collision checker has always allowed)."""
    return float(clearance) if clearance > 0 else -CONTACT_TOLERANCE


class SweepBound:
    """Swept-distance bound of a robot with carried objects: ``rho`` (B, dof) per body and joint."""

    def __init__(self, model: RobotModel, attached: tuple[Attached, ...] | list = ()) -> None:
        self.model = model
        if not model.sweep_cache:  # the model's part: its links' offsets and travels, its own shapes' rows
            L = len(model.link_parent)
            off = np.array([float(np.linalg.norm(model.link_origin[i][:3, 3])) for i in range(L)])
            travel = np.zeros(L)
            for i in range(L):
                j = model.link_joint[i]
                if j >= 0 and model.link_prismatic[i]:
                    travel[i] = max(abs(float(model.lower[j])), abs(float(model.upper[j])))
            own = [(s.link_index, np.asarray(s.local, float), np.asarray(s.extents, float) / 2) for s in model.shapes]
            model.sweep_cache.append((off, travel, _rho(model, own, off, travel)))
        off, travel, own_rho = model.sweep_cache[0]
        ti = model.link_index(model.tool_interface)
        carried = [(ti, np.asarray(b.pose, float), np.asarray(b.extents, float) / 2) for a in attached for b in a.boxes]
        self.rho = np.concatenate([own_rho, _rho(model, carried, off, travel)]) if carried else own_rho.copy()

    def pair_rho(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(P, dof) relative-motion radii of body pairs: only joints that move one body and not the
        other change their distance (a joint above both moves them rigidly together)."""
        moves = self.rho > 0
        diff = moves[a] ^ moves[b]
        return (self.rho[a] + self.rho[b]) * diff

    def delta(self, dq: np.ndarray) -> np.ndarray:
        """Largest displacement (mm) of any body point for joint changes ``dq`` (..., dof)."""
        return (np.abs(np.asarray(dq, float)) @ self.rho.T).max(axis=-1)


def _rho(model: RobotModel, bodies: list, off: np.ndarray, travel: np.ndarray) -> np.ndarray:
    """(len(bodies), dof): per body (link, local pose, half extents) and joint, how far a point of the body
    moves per unit of the joint (1 for a prismatic joint; for a revolute one, a bound of the distance from
    the joint's axis to the body's farthest corner)."""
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
    return rho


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
                 start_bound: float = 200.0, min_bound: float = 0.5, max_waypoints: int = 100_000) -> PathCheck:
    """Certify the joint-space path through the waypoints ``Q`` (K, dof) at ``clearance`` mm: ok when every
    point of every segment keeps every non-allowed pair at least ``clearance`` apart.

    Each checked point gets its slack ``e`` (:meth:`CollisionChecker.slack`: gap less the clearance, half
    of it between two robot parts; a lower bound). An interval between two points with swept-distance
    bound ``δ`` is certified when ``e0 + e1 >= δ`` (along it every configuration is within ``δ t`` of one
    end and ``δ (1 - t)`` of the other). Segments start split so that ``δ <= start_bound``; an interval
    that is not certified is halved (its midpoint checked), down to ``min_bound``, where FCL's exact
    distance has the last word; then the path is rejected, naming the pair."""
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    c = float(clearance)
    cap = float(start_bound)
    if len(Q) == 1 or not np.any(np.diff(Q, axis=0)):
        Q = Q[:1]
        e = checker.slack(Q, clearance=c, cap=cap)[0]
        if e < 0:
            e, h = checker.exact_slack(Q[0], clearance=c, cap=cap)
            if e < 0:
                return PathCheck(False, c, 0.0, 1, 0, 0.0, h, c + e)
        return PathCheck(True, c, 0.0, 1)
    dq = np.diff(Q, axis=0)
    full = sweep.delta(dq)  # (K-1,) bound of each whole segment
    # short segments (a linear motion's 25 mm steps, near the structure) start at their own length: the slack cap
    # sets the broad phase's reach, and a small one is cheaper per point where points are close anyway
    cap = start_bound = float(min(start_bound, max(min_bound * 50, float(np.max(full, initial=0.0)))))
    k = np.maximum(1, np.ceil(full / start_bound)).astype(int)
    # points (segment, t), every segment from t = 0 to t = 1 (a waypoint between two segments appears twice)
    seg = np.repeat(np.arange(len(dq)), k + 1)
    t = np.concatenate([np.arange(n + 1) / n for n in k])
    # per segment, how fast each body and each self pair closes relative to the fastest body (the bound δ):
    # a pair's slack counts in units of δ (see CollisionChecker.slack's weights)
    sa, sb = checker.self_pairs
    body_rate = np.abs(dq) @ sweep.rho.T  # (K-1, M)
    pair_rate = np.abs(dq) @ sweep.pair_rho(sa, sb).T  # (K-1, P)
    top = np.maximum(full, 1e-12)[:, None]
    w_body, w_pair = body_rate / top, pair_rate / top

    def slack(s_, t_, refine=False):
        return checker.slack(Q[s_] + t_[:, None] * dq[s_], clearance=c, cap=cap, weights=(w_body[s_], w_pair[s_]),
                             refine=refine)

    # a segment's end is checked with its own weights: the next segment's start is the same point, other weights
    e = slack(seg, t)
    checked = len(t)
    # robots with shapes that are not boxes (mesh hulls): their bounding boxes make the first bound loose (two
    # neighbouring links' boxes may overlap for good); the ends of an interval that fails take FCL's distances
    # for those shapes (CollisionChecker.slack(refine=True)) before the interval is halved
    refine = checker.inexact
    refined = np.zeros(len(t), dtype=bool)

    def sharpen(idx: np.ndarray) -> None:
        idx = idx[~refined[idx]]
        if idx.size:
            e[idx] = np.maximum(e[idx], slack(seg[idx], t[idx], refine=True))
            refined[idx] = True

    if refine:
        sharpen(np.flatnonzero(e < 0))

    def violated(new: np.ndarray):
        """A point closer than the clearance (by FCL's exact distance too): the path cannot be certified."""
        for i in new[np.argsort(e[new])]:
            p = Q[seg[i]] + t[i] * dq[seg[i]]
            ex, h = checker.exact_slack(p, clearance=c, cap=cap)
            if ex < 0:
                return PathCheck(False, c, 0.0, checked, int(seg[i]), float(t[i]), h, c + ex)
            e[i] = max(e[i], ex)
            break  # one exact look per round: the others are refined as usual
        return None

    bad0 = np.flatnonzero(e < 0)
    if bad0.size and (r := violated(bad0)) is not None:
        return r
    while True:
        # intervals between consecutive points (the order is by segment, then t)
        s0, s1 = seg[:-1], seg[1:]
        t_end = t[1:]
        b = np.where(s1 == s0, full[s0] * (t_end - t[:-1]), 0.0)  # no interval across two segments
        bad = (e[:-1] + e[1:] < b - 1e-9) & (s1 == s0)
        if refine and bad.any():
            ends = np.flatnonzero(bad)
            ends = np.union1d(ends, ends + 1)
            if not refined[ends].all():
                sharpen(ends)
                continue
        if not bad.any():
            return PathCheck(True, c, float(b.max(initial=0.0)), checked)
        fine = bad & (b <= min_bound)
        for i in np.flatnonzero(fine):  # the finest level: FCL's exact distances at both ends decide
            pts = (Q[seg[i]] + t[i] * dq[seg[i]], Q[s0[i]] + t_end[i] * dq[s0[i]])
            # exact slacks are unweighted (every pair at the fastest body's rate, self pairs halved): smaller
            (ea, ha), (eb, hb) = (checker.exact_slack(p, clearance=c, cap=cap) for p in pts)
            e[i], e[i + 1] = max(e[i], ea), max(e[i + 1], eb)
            if ea + eb < b[i] - 1e-9:
                worse, h = (ea, ha) if ea <= eb else (eb, hb)
                return PathCheck(False, c, float(b[i]), checked, int(s0[i]), float(t[i] if ea <= eb else t_end[i]),
                                 h, c + worse)
            bad[i] = False
        if not bad.any():
            continue
        if checked > max_waypoints:
            i = int(np.flatnonzero(bad)[0])
            return PathCheck(False, c, float(b[i]), checked, int(s0[i]), float(t[i]), None, None)
        idx = np.flatnonzero(bad)
        ms, mt = s0[idx], (t[idx] + t_end[idx]) / 2
        me = slack(ms, mt)
        checked += len(idx)
        # insert each midpoint after its interval's first point
        seg = np.insert(seg, idx + 1, ms)
        t = np.insert(t, idx + 1, mt)
        e = np.insert(e, idx + 1, me)
        refined = np.insert(refined, idx + 1, False)
        new = idx + 1 + np.arange(len(idx))  # where the midpoints landed
        if refine:
            sharpen(new[me < 0])
        neg = new[e[new] < 0]
        if neg.size and (r := violated(neg)) is not None:
            return r


__all__ = ["CONTACT_TOLERANCE", "PathCheck", "SweepBound", "certify_path", "effective_clearance"]
