"""Which corners of an exported movement may blend: the rule that keeps blend zones inside the guarantee.

A controller blends the corner at an intermediate waypoint ``q_k`` (RAPID's
zone, URScript's blend radius) by leaving the segment ``q_{k-1} → q_k`` at a
point ``a`` and joining ``q_k → q_{k+1}`` at a point ``b``. The rule rests on two
assumptions about the controller, stated in docs/export.md:

1. the blend starts no earlier than where the TCP (flange or tool interface:
   the smaller distance counts) first comes within ``R = 1.6 · zone`` mm of its
   place at ``q_k`` (ABB's predefined zones: the TCP radius, and external-axis and
   orientation radii at most 1.6 times it; UR: the blend radius) or a linear
   axis within ``R`` mm of its value there (ABB's ``zone_leax``; ABB's
   ``zone_ori``, in degrees, is assumed not to start it earlier), and no earlier than half-way along the segment (the
   controllers shrink zones to half the distance to the neighbouring points);
   likewise it ends on the next segment;
2. in joint space the blended path stays inside the triangle ``(a, q_k, b)``
   (a parabolic blend is the quadratic Bézier with control point ``q_k``).

:func:`segment_reach` bounds from above how far along each segment ``a`` and ``b``
can be (the TCP's distance sampled, with the swept-distance bound between
samples). :func:`fine_corners` then certifies each corner's triangle: cut into equal
pieces, each piece has a vertex whose clearance slack (gap less the clearance,
a lower bound; half of it between two robot parts) is at least the
swept-distance bound (:class:`~robarch.geometry.sweep.SweepBound`, a norm of the
joint change) of that vertex's two edges, so every configuration of the piece
keeps every non-allowed pair at least the clearance apart. A corner whose
triangle is not covered at the finest cut is a fine point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True)
class BlendOptions:
    #: the most of each adjacent segment (by its joint-space parameter) a blend may use: the controllers shrink a
    #: zone to half the distance to the neighbouring points
    half: float = 0.5
    #: the TCP distance (mm) from the corner where a blend may start, as a multiple of the zone: ABB's predefined
    #: zones reach at most 1.6 times their TCP radius with their external-axis and orientation radii (z5: 8 mm)
    zone_factor: float = 1.6
    #: the sampling along a segment: each step moves any point at most this fraction of the zone
    step: float = 0.25
    #: how finely the blend's triangle is cut, in turn, until every piece is covered (:func:`fine_corners`)
    levels: tuple[int, ...] = (1, 2, 4, 8)

    def radius(self, zone: float) -> float:
        """The TCP (and linear axis) distance (mm) from a corner where its blend may start."""
        return float(zone) * self.zone_factor


def segment_reach(model, sweep, corner: np.ndarray, other: np.ndarray, zone: float, options: BlendOptions) -> float:
    """An upper bound of how far (fraction of the segment ``corner → other``, at most ``options.half``) the blend of
    a corner with ``zone`` (mm) reaches into the segment: it starts at the earliest where the TCP (the flange or
    the tool interface, the nearer) first comes within ``zone_factor · zone`` mm of its place at ``corner``, or a
    linear axis within ``zone_factor · zone`` mm of its value there. The TCP's distance is sampled; between two
    samples ``h`` apart it cannot dip more than ``L h / 2`` below the smaller one (``L``: the segment's
    swept-distance bound)."""
    return float(_reaches(model, sweep, corner[None], other[None], zone, options)[0])


def _reaches(model, sweep, corners: np.ndarray, others: np.ndarray, zone: float, options: BlendOptions) -> np.ndarray:
    """:func:`segment_reach` of many segments, with one forward-kinematics call."""
    radius = options.radius(zone)
    dq = np.abs(others - corners)
    prismatic = np.asarray(model.joint_prismatic, dtype=bool)
    spans = np.asarray(sweep.delta(others - corners), dtype=float)
    # a moving linear axis may start blending R mm before its value at the corner (an axis that stays put has none)
    moving = prismatic[None] & (dq > 1e-9)
    axis = np.max(np.where(moving, radius / np.maximum(dq, 1e-9), 0.0), axis=1, initial=0.0)
    out = np.full(len(corners), float(options.half))
    todo = np.flatnonzero((spans > radius) & (axis < options.half))
    if not len(todo):
        return out
    ns = np.ceil(options.half * spans[todo] / (options.step * radius)).astype(int)
    s = [np.linspace(0.0, options.half, n + 1) for n in ns]
    Q = np.concatenate([corners[i][None] + si[:, None] * (others[i] - corners[i])[None] for i, si in zip(todo, s)])
    T = model.fk(Q)
    dist = np.full(len(Q), np.inf)
    starts = np.concatenate([[0], np.cumsum(ns + 1)[:-1]])
    first = np.repeat(starts, ns + 1)
    for link in {model.link_index(model.flange), model.link_index(model.tool_interface)}:
        p = T[:, link, :3, 3]
        dist = np.minimum(dist, np.linalg.norm(p - p[first], axis=1))
    for i, si, st, n in zip(todo, s, starts, ns):
        step = si[1] - si[0]
        d = dist[st: st + n + 1]
        # an interval may hold the start when the TCP may be inside the sphere there
        inside = np.flatnonzero(np.minimum(d[:-1], d[1:]) - spans[i] * step / 2 <= radius)
        out[i] = max(float(si[inside[-1] + 1]) if len(inside) else 0.0, min(float(axis[i]), options.half))
    return out


def _covered_at(e: np.ndarray, n: int, d_u: float, d_v: float, d_w: float) -> bool:
    """Every piece of the triangle cut ``n`` ways covered, ``e`` the slacks at its grid points ``(i, j)``."""
    E = np.full((n + 2, n + 2), -np.inf)
    k = 0
    for i in range(n + 1):
        E[i, : n + 1 - i] = e[k: k + n + 1 - i]
        k += n + 1 - i
    i, j = np.nonzero(np.add.outer(np.arange(n), np.arange(n)) <= n - 1)
    # up pieces (i, j), (i+1, j), (i, j+1); down pieces (i+1, j+1), (i, j+1), (i+1, j): a vertex and its two edges
    up = (E[i, j] >= max(d_u, d_v)) | (E[i + 1, j] >= max(d_u, d_w)) | (E[i, j + 1] >= max(d_v, d_w))
    has_down = i + j <= n - 2
    down = (E[i + 1, j + 1] >= max(d_u, d_v)) | (E[i, j + 1] >= max(d_u, d_w)) | (E[i + 1, j] >= max(d_v, d_w))
    return bool(np.all(up) and np.all(down | ~has_down))


def fine_corners(checker, sweep, q: np.ndarray, zone: float, *, clearance: float,
                 options: BlendOptions | None = None) -> tuple[int, ...]:
    """Waypoint indices ``k`` (1 … K-2) whose blend with ``zone`` (mm) could come closer than ``clearance`` (the
    effective gap, :func:`~robarch.geometry.sweep.effective_clearance`) to a non-allowed pair: they must be fine."""
    opt = options or BlendOptions()
    q = np.asarray(q, dtype=float)
    if len(q) < 3:
        return ()
    if zone <= 0:
        return tuple(range(1, len(q) - 1))
    model = checker.model
    c = q[1:-1]
    r_in = _reaches(model, sweep, c, q[:-2], zone, opt)
    r_out = _reaches(model, sweep, c, q[2:], zone, opt)
    A = c + r_in[:, None] * (q[:-2] - c)
    B = c + r_out[:, None] * (q[2:] - c)
    # the coarsest cut (one piece, its corner vertex) of every corner at once; the others one by one
    need = np.maximum(sweep.delta(A - c), sweep.delta(B - c))
    e = np.asarray(checker.slack(c, clearance=clearance, cap=float(np.max(need)) + 1.0, refine=True), dtype=float)
    todo = np.flatnonzero(e < need)
    for n in opt.levels:  # each cut of every corner still open, with one slack call
        if not len(todo):
            break
        ij = np.array([(i, j) for i in range(n + 1) for j in range(n + 1 - i)], dtype=float)
        U, V = (A[todo] - c[todo]) / n, (B[todo] - c[todo]) / n
        d = np.stack([sweep.delta(U), sweep.delta(V), sweep.delta(V - U)], axis=1)  # (T, 3)
        P = (c[todo][:, None] + ij[None, :, :1] * U[:, None] + ij[None, :, 1:] * V[:, None]).reshape(-1, q.shape[1])
        e = np.asarray(checker.slack(P, clearance=clearance, cap=float(d.max()) + 1.0, refine=True), dtype=float)
        e = e.reshape(len(todo), len(ij))
        todo = todo[[not _covered_at(e[t], n, *d[t]) for t in range(len(todo))]]
    return tuple(int(i) + 1 for i in todo)


def blend_process(cell, actions, trajectories=(), *, options=None, recorded=None, clearance: float = 0.0,
                  blend: BlendOptions | None = None):
    """Run (or replay) the robot process like :func:`~robarch.geometry.process.run_process`, and decide each
    motion's fine corners in the scene of its step: ``(process, {id(move): fine corner indices})``.

    The pairs allowed to touch are the contacts a motion makes by definition: the held beam with the beams it
    joins, the clamps on its joints, the platform and the pickup table; the hand (tool, or the bare changer)
    with what it just let go of or docks onto (the last beam placed and the clamps)."""
    from robarch.export.model import ZONES
    from robarch.geometry.process import RobotProcess
    from robarch.geometry.sweep import SweepBound, effective_clearance

    gap = effective_clearance(clearance)
    found: dict[int, tuple[int, ...]] = {}

    class _Process(RobotProcess):
        def motion(self, kind, tag, q, speed, **kw):
            move = super().motion(kind, tag, q, speed, **kw)
            if move.q is not None and len(move.q) > 2:
                checker = self.checker(allowed=_allowed(self))
                found[id(move)] = fine_corners(checker, SweepBound(self.model, checker.attached), move.q,
                                               ZONES[move.speed], clearance=gap, options=blend)
            return move

    p = _Process(cell, actions, trajectories, options=options, recorded=recorded)
    p.run_plan()
    return p, found


def _allowed(p) -> list[tuple[str, str]]:
    design = p.design
    allowed: list[tuple[str, str]] = []
    if p.held is not None:
        b = p.held
        near = {j.earlier for j in design.joints_into(b)} | {j.later for j in design.joints if j.earlier == b}
        allowed += [(b, n) for n in sorted(near)] + [(b, c) for c, pl in p.clamps.items() if b in pl.joint]
        allowed += [(b, "platform"), (b, "pickup_table")]
    hands = [p.tool] if p.tool is not None else ["tool_changer", "tool_interface"]
    released = [*p.assembled[-1:], *p.clamps]
    allowed += [(h, r) for h in hands for r in released]
    return allowed
__all__ = ["BlendOptions", "blend_process", "fine_corners", "segment_reach"]
