"""Free (transit) moves between two configurations: a cascade of planners, cheapest first.

1. **straight** — the joint-space line between the two ends;
2. **gantry** — the end of the previous motion moved on along the direction it ended in
   and the start of the next one moved back along the direction it starts in, by the
   gantry alone (0 … 3000 mm, :attr:`TransitOptions.extend`), joined straight or
3. **top** — up, across and down: the gantry raised above both ends (by
   :attr:`TransitOptions.lifts`, then to the top of its travel), moved across, lowered;
4. **RRT** — joint-space RRT-Connect (:func:`~robarch.geometry.motions.transit_motion`),
   between the farthest free extensions of 2 and between the plain ends, alternately,
   :attr:`TransitOptions.retries` fresh searches; the path is then simplified.

Every straight joint-space segment a planner proposes is decided by one
:meth:`TransitPlanner.segment_free` (remembered per checker: the staged candidates
share most of their segments). :meth:`TransitPlanner.plan` returns a
:class:`~robarch.geometry.motions.Trajectory` (``details["planner"]`` says which
stage found it) or a :class:`~robarch.geometry.motions.MotionFailure` whose ``at``
says whether the start or the goal itself is in collision (None: no path found).

The planner is an object with explicit state (its generator, options and the segment
memo) so that the TAMP certificate and the exporter plan the same free moves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robarch.geometry.collision import CollisionChecker
from robarch.geometry.kinematics import Kinematics
from robarch.geometry.motions import FailureReason, MotionFailure, MotionResult, Trajectory, transit_motion
from robarch.geometry.contacts import certify_motion
from robarch.geometry.sweep import CONTACT_TOLERANCE, SweepBound, effective_clearance


@dataclass(frozen=True, slots=True)
class TransitOptions:
    #: RRT-Connect iterations per search and the number of fresh searches
    iterations: int = 1500
    retries: int = 4
    #: gantry extensions (mm) of the previous motion's end and the next motion's start
    extend: tuple[float, ...] = (300.0, 600.0, 1000.0, 2000.0, 3000.0)
    #: gantry lifts (mm above the higher end; None: the top of travel) before RRT-Connect
    lifts: tuple[float | None, ...] = (0.0, 500.0, 1000.0, None)
    #: a straight segment is checked at every ``coarse``-th point first, then at the others
    coarse: int = 8
    #: resolution of RRT-Connect's extensions: mm of a prismatic joint, rad of a revolute joint between checks
    step_mm: float = 40.0
    step_rad: float = 0.05
    #: every straight segment is certified (:func:`~robarch.geometry.sweep.certify_path`): each non-allowed
    #: pair at least ``clearance`` mm apart along the whole joint-space segment, not only at its samples
    clearance: float = 0.0
    #: points of a straight segment's check that the slack at its coarse points proves free are not checked
    #: (TransitPlanner._proven: the same answer, cheaper far from obstacles; False checks every point)
    prove: bool = True


class TransitPlanner:
    """Plans free moves for one robot; ``rng`` drives RRT-Connect (a seed gives the same moves)."""

    def __init__(self, kin: Kinematics, rng: np.random.Generator, options: TransitOptions | None = None) -> None:
        self.kin = kin
        self.model = kin.model
        self.rng = rng
        self.options = options or TransitOptions()
        self.ti = self.model.link_index(self.model.tool_interface)
        self._gantry_map = None
        self._seg_checker = None  # the checker _seg_cache holds segment results for
        self._seg_cache: dict = {}
        self._sweep: SweepBound | None = None
        self._seg_check: dict = {}

    # ------------------------------------------------------------------ the cascade
    #: a found free move whose segment fails certification is planned again without that segment, this often
    CERTIFY_ROUNDS = 6

    def plan(self, checker: CollisionChecker, a: np.ndarray, b: np.ndarray, *, a_dir: np.ndarray | None = None,
             b_dir: np.ndarray | None = None, label: str = "free move") -> MotionResult:
        """A free move from ``a`` to ``b`` (both included), certified along its whole length
        (:meth:`certify_segment`), or why none was found. The stages propose paths with the quick
        check (:meth:`segment_free`); a proposal with a segment that fails certification is planned again
        with that segment ruled out."""
        r: MotionResult | None = None
        for _ in range(self.CERTIFY_ROUNDS):
            r = self._cascade(checker, np.asarray(a, float), np.asarray(b, float), a_dir, b_dir, label)
            if not r.ok:
                return r
            bad = [k for k in range(len(r.q) - 1) if not self.certify_segment(r.q[k], r.q[k + 1], checker)]
            if not bad:
                return r
        c = self._seg_check.get((np.asarray(r.q[bad[0]], float).tobytes(), np.asarray(r.q[bad[0] + 1], float).tobytes()))
        h = c.hit if c is not None else None
        return MotionFailure(FailureReason.COLLISION, f"no free move keeps the clearance between its points ({h})" if h else
                             "no free move keeps the clearance between its points", label, h.robot if h else None,
                             h.obstacle if h else None)

    def _cascade(self, checker, a, b, a_dir, b_dir, label) -> MotionResult:
        names = self.model.joint_names
        if np.max(np.abs(b - a)) < 1e-9 or self.segment_free(a, b, checker):
            return Trajectory("transit", label, names, np.stack([a, b]), details={"planner": "straight"})
        via = self.via_gantry(a, b, checker, a_dir, b_dir)
        if via is not None:
            return Trajectory("transit", label, names, via, details={"planner": "gantry"})
        last: MotionFailure | None = None
        # RRT-Connect between the farthest free extensions of the retreat and the approach (out of
        # the structure: an easier search), alternating with the plain ends
        s_far, g_far = self.extensions(a, b, checker, a_dir, b_dir)
        far = [a, s_far[-1][1], g_far[-1][1], b] if len(s_far) + len(g_far) > 2 else None
        for k in range(self.options.retries):
            x, y = (far[1], far[2]) if far is not None and k % 2 == 0 else (a, b)
            # fresh searches of the same size: a failed RRT-Connect costs the square of its
            # iterations (the nearest-node search is linear in the tree), a restart only their number
            r = transit_motion(self.kin, checker, x, y, self.rng, max_iterations=self.options.iterations, label=label)
            if r.ok:
                found = np.asarray(r.q, dtype=float)
                if far is not None and k % 2 == 0:  # the straight extensions at both ends
                    found = np.concatenate([a[None], found, b[None]])
                found[0], found[-1] = a, b
                path = self.simplify(found, checker)
                return Trajectory("transit", label, names, path, details={"planner": "rrt", "iterations": r.details.get("iterations")})
            last = r
            if r.at is not None and (x is a or x is b or y is a or y is b):
                break  # an end itself is in collision: no search finds a way
        assert last is not None
        return MotionFailure(last.reason, last.message, label, last.robot_part, last.obstacle, last.attempts, last.at)

    # ------------------------------------------------------------------ segments
    #: checkers' segment results a robot model keeps (the oldest half is dropped beyond this)
    MEMO_CHECKERS = 4096

    def _memo(self, checker: CollisionChecker) -> None:
        """The segment results of checkers with ``checker``'s content (:attr:`CollisionChecker.key`) at these
        options: kept on the robot model, so that free moves in the same scene, in this process or a later
        one (the loop certifies each better plan's process), share what was decided (pure functions of
        the segment, the checker's content and the options; the generator plays no part)."""
        if self._seg_checker is not checker:
            o = self.options
            memo = self.model.segment_memo
            k = (checker.key, o.clearance, o.step_mm, o.step_rad, o.coarse)
            entry = memo.get(k)
            if entry is None:
                if len(memo) >= self.MEMO_CHECKERS:
                    for old in list(memo)[: len(memo) // 2]:
                        del memo[old]
                entry = memo[k] = ({}, {})
            self._seg_checker = checker
            self._seg_cache, self._seg_check = entry
            self._sweep = SweepBound(self.model, checker.attached)

    def segment_free(self, a: np.ndarray, b: np.ndarray, checker: CollisionChecker) -> bool:
        """The quick check of the straight joint-space segment a→b: free at the clearance at points
        :attr:`TransitOptions.step_mm` / :attr:`TransitOptions.step_rad` apart (every ``coarse``-th first),
        and not ruled out by a failed certification. Remembered per checker."""
        a, b = np.asarray(a, float), np.asarray(b, float)
        self._memo(checker)
        key = (a.tobytes(), b.tobytes())
        hit = self._seg_cache.get(key)
        if hit is not None:
            return hit
        o = self.options
        c = effective_clearance(o.clearance)
        res = np.where(self.model.joint_prismatic, 1.0 / o.step_mm, 1.0 / o.step_rad)
        k = max(1, int(np.ceil(np.max(np.abs((b - a) * res)))))
        Q = a[None] + np.linspace(0.0, 1.0, k + 1)[:, None] * (b - a)[None]
        # every coarse-th point first: most candidate segments of a staged free move collide, and a
        # coarse pass finds that at a fraction of the cost
        coarse = np.zeros(len(Q), dtype=bool)
        coarse[:: max(1, o.coarse)] = True
        coarse[-1] = True
        sm = min(c, -CONTACT_TOLERANCE)  # (G) self pairs: the robot's links are designed contacts (contacts.py)
        free = not checker.colliding(Q[coarse], margin=c, self_margin=sm).any()
        if free and not coarse.all():
            rest = ~coarse
            if o.prove and c <= 0 and sm == c and not checker.inexact:
                rest &= ~self._proven(Q, coarse, a, b, checker, c)
            free = not rest.any() or not checker.colliding(Q[rest], margin=c, self_margin=sm).any()
        self._seg_cache[key] = free
        return free

    #: mm beyond the clearance the proof of :meth:`_proven` asks for (rounding in the separating-axis arithmetic)
    PROOF_MARGIN = 1e-4
    #: the largest slack (mm) :meth:`_proven` measures (the broad phase reaches this far)
    PROOF_CAP = 300.0

    def _proven(self, Q: np.ndarray, coarse: np.ndarray, a: np.ndarray, b: np.ndarray, checker: CollisionChecker,
                c: float) -> np.ndarray:
        """(len(Q),) which points of the segment's sampled check are free for sure without checking them: the
        coarse points' slack (:meth:`CollisionChecker.slack`, a lower bound of every pair's distance less
        ``c``, weighed by how fast the pair closes along the segment, as certify_path does) less the swept-distance bound to the point
        (:class:`~robarch.geometry.sweep.SweepBound`) still above :attr:`PROOF_MARGIN`. Such a point keeps
        every pair at least ``c`` apart; at ``c <= 0`` the check calls a point colliding where two boxes
        penetrate deeper than ``-c``, which the separating-axis test measures exactly, so the check would
        find it free: the segment's answer is the same with or without the proof (boxes only: other shapes
        are decided by FCL in the check)."""
        idx = np.flatnonzero(coarse)
        sweep = self._sweep
        assert sweep is not None
        dq = np.abs(b - a)
        full = float(sweep.delta(dq))
        step = full / (len(Q) - 1)  # bound between neighbouring points
        cap = float(min(self.PROOF_CAP, (self.options.coarse / 2 + 1) * step + 1.0))
        if step + self.PROOF_MARGIN >= self.PROOF_CAP:  # no point is that far from trouble: nothing to prove
            return np.zeros(len(Q), dtype=bool)
        # each pair's slack in units of the fastest body's motion (how fast it closes along this segment;
        # 0: it does not, e.g. the arm's own parts while the gantry alone moves), as certify_path weighs them
        sa, sb = checker.self_pairs
        top = max(full, 1e-12)
        w_body = np.broadcast_to((dq @ sweep.rho.T) / top, (len(idx), sweep.rho.shape[0]))
        w_pair = np.broadcast_to((dq @ sweep.pair_rho(sa, sb).T) / top, (len(idx), len(sa)))
        e = checker.slack(Q[idx], clearance=c, cap=cap, weights=(w_body, w_pair))
        pos = np.arange(len(Q))
        j = np.clip(np.searchsorted(idx, pos, side="right") - 1, 0, len(idx) - 2)
        near_a = e[j] >= (pos - idx[j]) * step + self.PROOF_MARGIN
        near_b = e[j + 1] >= (idx[j + 1] - pos) * step + self.PROOF_MARGIN
        return near_a | near_b

    def certify_segment(self, a: np.ndarray, b: np.ndarray, checker: CollisionChecker) -> bool:
        """Whether the segment a→b keeps every non-allowed pair :attr:`TransitOptions.clearance` apart at every
        point (:func:`~robarch.geometry.sweep.certify_path`); a segment that does not is ruled out."""
        a, b = np.asarray(a, float), np.asarray(b, float)
        self._memo(checker)
        key = (a.tobytes(), b.tobytes())
        if key not in self._seg_check:
            # (G) designed contacts (the robot's own links) at the contact tolerance, geometry/contacts.py
            self._seg_check[key] = certify_motion(checker, self._sweep, np.stack([a, b]), clearance=self.options.clearance)
            if not self._seg_check[key].ok:
                self._seg_cache[key] = False
        return self._seg_check[key].ok

    def path_certified(self, path: np.ndarray, checker: CollisionChecker) -> bool:
        return all(self.segment_free(p, q, checker) and self.certify_segment(p, q, checker) for p, q in zip(path[:-1], path[1:]))

    def path_check(self, path: np.ndarray, checker: CollisionChecker) -> tuple[bool, float, int]:
        """``(every segment certified, the largest bound between checked points, points checked)``."""
        ok, bound, n = True, 0.0, 0
        for a, b in zip(path[:-1], path[1:]):
            ok = self.certify_segment(a, b, checker) and ok
            c = self._seg_check[(np.asarray(a, float).tobytes(), np.asarray(b, float).tobytes())]
            bound, n = max(bound, c.bound), n + c.waypoints
        return ok, bound, n

    def path_free(self, path: np.ndarray, checker: CollisionChecker) -> bool:
        """Every segment of ``path`` free (:meth:`segment_free`). The first and the last segment are looked at
        first: the staged candidates of one free move share them (the lift off the start, the descent onto
        the goal), so a blocked one rules out all its siblings before their own segments are checked. The
        answer does not depend on the order."""
        segs = list(zip(path[:-1], path[1:]))
        order = [0, len(segs) - 1, *range(1, len(segs) - 1)] if len(segs) > 2 else list(range(len(segs)))
        return all(self.segment_free(*segs[i], checker) for i in order)

    # ------------------------------------------------------------------ stages
    def target(self, q: np.ndarray) -> np.ndarray:
        return self.model.fk(q)[self.ti]

    def direction(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray | None:
        """Unit direction (world) the tool interface moves in from ``q0`` to ``q1``; ``None`` if it stays."""
        d = self.target(q1)[:3, 3] - self.target(q0)[:3, 3]
        n = float(np.linalg.norm(d))
        return d / n if n > 1e-6 else None

    def gantry_shift(self, q: np.ndarray, v: np.ndarray) -> np.ndarray | None:
        """``q`` with the gantry moved so that the whole arm translates by ``v`` (mm, world); ``None``
        outside the gantry's travel or without three gantry axes."""
        if self._gantry_map is None:
            gj = list(self.kin.gantry_joints)
            if len(gj) != 3:
                self._gantry_map = ((), None)
            else:
                q0 = np.clip(np.zeros(self.model.dof), self.model.lower, self.model.upper)
                p0 = self.target(q0)[:3, 3]
                A = np.stack([self.target(q0 + np.eye(self.model.dof)[j])[:3, 3] - p0 for j in gj], axis=1)
                self._gantry_map = (tuple(gj), np.linalg.inv(A) if abs(np.linalg.det(A)) > 1e-9 else None)
        gj, Ainv = self._gantry_map
        if Ainv is None:
            return None
        out = np.asarray(q, float).copy()
        out[list(gj)] += Ainv @ np.asarray(v, float)
        return out if self.model.within_limits(out) else None

    def extensions(self, a: np.ndarray, b: np.ndarray, checker, a_dir, b_dir):
        """``(starts, goals)``: ``(mm, q)`` of ``a`` moved on along ``a_dir`` and of ``b`` moved back
        along ``b_dir`` by the gantry alone, each reached from its end in a straight free line;
        ``(0, a)`` and ``(0, b)`` first."""
        starts, goals = [(0.0, a)], [(0.0, b)]
        for L in self.options.extend:
            if a_dir is not None and (s := self.gantry_shift(a, L * a_dir)) is not None and self.segment_free(a, s, checker):
                starts.append((L, s))
            if b_dir is not None and (g := self.gantry_shift(b, -L * b_dir)) is not None and self.segment_free(g, b, checker):
                goals.append((L, g))
        return starts, goals

    def via_gantry(self, a: np.ndarray, b: np.ndarray, checker, a_dir, b_dir) -> np.ndarray | None:
        """Straight joint-space segments: the approach and retreat lines extended by the gantry
        (:meth:`extensions`), joined straight or up-across-down (:meth:`via_top`); the shortest
        extensions that work."""
        starts, goals = self.extensions(a, b, checker, a_dir, b_dir)
        for _, s, g in sorted(((ls + lg, s, g) for ls, s in starts for lg, g in goals), key=lambda x: x[0]):
            mid = np.stack([s, g]) if self.segment_free(s, g, checker) else self.via_top(s, g, checker)
            if mid is not None:
                path = np.concatenate([a[None], mid, b[None]])
                keep = [0] + [i for i in range(1, len(path)) if np.max(np.abs(path[i] - path[i - 1])) > 1e-9]
                if keep[-1] != len(path) - 1:
                    keep[-1] = len(path) - 1  # the goal itself, exactly
                return path[keep]
        return None

    def via_top(self, a: np.ndarray, b: np.ndarray, checker) -> np.ndarray | None:
        """Up, across, down: the gantry raised above both ends, moved across (all joints together,
        else the gantry before the arm, else the arm before the gantry) and lowered; the lowest
        lift whose segments are all free; ``None`` if none is."""
        gz = self.kin.lift_joints  # (R) the vertical gantry axes and which way is up (any URDF's names and signs)
        if not gz:
            return None
        top = {j: self.model.upper[j] - 1.0 if up > 0 else self.model.lower[j] + 1.0 for j, up in gz}
        gantry = np.zeros(self.model.dof, dtype=bool)
        gantry[list(self.kin.gantry_joints)] = True
        for lift in self.options.lifts:
            a1, b1 = a.copy(), b.copy()
            for j, up in gz:
                a1[j] = b1[j] = (top[j] if lift is None else min(top[j], max(a[j], b[j]) + lift) if up > 0
                                 else max(top[j], min(a[j], b[j]) - lift))
            for across in ([], [np.where(gantry, b1, a1)], [np.where(gantry, a1, b1)]):
                path = np.stack([a, a1, *across, b1, b])
                if self.path_free(path, checker):
                    keep = [0] + [i for i in range(1, len(path) - 1) if np.max(np.abs(path[i] - path[i - 1])) > 1e-9] + [len(path) - 1]
                    return path[keep]
        return None

    def simplify(self, path: np.ndarray, checker) -> np.ndarray:
        """Keep the fewest waypoints whose straight joint-space segments stay collision-free."""
        keep = [0]
        i = 0
        n = len(path)
        while i < n - 1:
            j = n - 1
            while j > i + 1 and not self.segment_free(path[i], path[j], checker):
                j = (i + 1 + j) // 2 if j - i > 8 else j - 1
            keep.append(j)
            i = j
        return path[keep]

    def home_for(self, q_first: np.ndarray, checker) -> np.ndarray:
        """Home: ``q_first`` with the gantry raised to the top of its travel, if that is free."""
        home = np.asarray(q_first, float).copy()
        gz = self.kin.lift_joints  # (R)
        for j, up in gz:
            home[j] = self.model.upper[j] - 1.0 if up > 0 else self.model.lower[j] + 1.0
        if gz and not checker.colliding(home[None])[0] and self.model.within_limits(home):
            return home
        return np.asarray(q_first, float).copy()


__all__ = ["FailureReason", "TransitOptions", "TransitPlanner"]
