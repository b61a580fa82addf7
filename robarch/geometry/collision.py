"""Collision checking: robot links + attached tool + held beam against a scene, and self-collision.

Two paths give the same answers:

* :meth:`CollisionChecker.colliding` — the batched fast path for many
  waypoints: batched FK, an axis-aligned bounding-box prefilter over every
  (robot box, scene box) pair, then an exact oriented-box separating-axis test
  in numpy on the survivors. Boxes are exact; other URDF primitives (cylinders,
  spheres, convex meshes) enter through their oriented bounding box and are
  decided by FCL.
* :meth:`CollisionChecker.check` — one configuration, every colliding pair
  named (:class:`Hit`: which robot link or attached object hits which scene
  object), each confirmed with python-fcl.

Contact within ``tolerance`` (mm of penetration, default 1) is not a
collision, so touching faces (a beam resting on the platform, two joined
beams) are free. Pairs in ``allowed`` (names: a link, an attached object id or
a scene object id) are never reported: e.g. the held beam with the beams it
joins at its final pose. Clamp motions need none: the clamp model fits its
joint and its retreat leaves both beams.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable
from dataclasses import dataclass

import fcl
import numpy as np

from robarch.design.model import Beam
from robarch.geometry.robot import LinkShape, RobotModel
from robarch.geometry.scene import Scene
from robarch.geometry.tools import Box, Grasp, ToolModel

CHUNK = 512
#: mm taken off FCL's distance where a bound uses it in place of the separating-axis gap (its solver's tolerance)
FCL_MARGIN = 1e-3


@dataclass(frozen=True, slots=True, eq=False)
class Attached:
    """An object carried by the robot: boxes in the robot's ``tool_interface`` frame."""

    id: str
    boxes: tuple[Box, ...]
    kind: str = "tool"  # tool | beam


def attach_tool(tool_id: str, model: ToolModel) -> Attached:
    return Attached(tool_id, model.boxes, "tool")


def attach_beam(beam: Beam, gripper: ToolModel, grasp: Grasp) -> Attached:
    """The held beam, in the interface frame (the gripper's attachment frame sits there)."""
    return Attached(beam.id, (Box("box", np.asarray(beam.extents, float), grasp.beam_in_tool),), "beam")


@dataclass(frozen=True, slots=True)
class Hit:
    """One colliding pair: ``robot`` (a link or attached object) against ``obstacle``."""

    robot: str
    obstacle: str
    robot_box: str = ""
    obstacle_box: str = ""
    self_collision: bool = False

    def __str__(self) -> str:
        what = "self-collision" if self.self_collision else "collision"
        return f"{what}: {self.robot} ({self.robot_box}) with {self.obstacle} ({self.obstacle_box})"


def allowed_mask(parts, objs, allowed) -> np.ndarray:
    """(len(parts), len(objs)) booleans: True where the (robot part, scene object) pair is in
    ``allowed`` (a set of frozenset pairs), i.e. may touch. Only names in some allowed pair are
    looked at."""
    mask = np.zeros((len(parts), len(objs)), dtype=bool)
    if allowed:
        named = {x for pr in allowed for x in pr}
        cols = [j for j, o in enumerate(objs) if o in named]
        for i, p in enumerate(parts):
            if p in named:
                for j in cols:
                    mask[i, j] = frozenset((p, objs[j])) in allowed
    return mask


def hash_carried(h, attached, allowed) -> None:
    """Feed ``h`` (a hashlib object) the carried objects (ids, kinds, box names, extents, poses, in order) and
    the allowed pairs (in any order): the part of a memo key that :attr:`CollisionChecker.key` and the
    certificate's clearance memo share."""
    for a in attached:
        h.update(f"\x1d{a.id}\x1f{a.kind}".encode())
        for b in a.boxes:
            h.update(f"\x1f{b.name}".encode())
            h.update(np.ascontiguousarray(b.extents, dtype=float).tobytes())
            h.update(np.ascontiguousarray(b.pose, dtype=float).tobytes())
    h.update(repr(sorted(tuple(sorted(p)) for p in allowed)).encode())


class CollisionChecker:
    """Collision queries for one robot, one scene and a fixed set of attached objects.

    Build once per (scene, attachments) — cheap: a few arrays — and query many
    configurations.
    """

    __slots__ = (
        "model", "scene", "attached", "tolerance", "self_collision", "_allowed",
        "_m_link", "_m_local", "_m_half", "_m_part", "_m_name", "_m_exact", "_m_geom",
        "_s_centre", "_s_rot", "_s_half", "_s_aabb", "_s_obj", "_s_name",
        "_env_mask", "_self_a", "_self_b", "_groups", "_s_fcl", "_n_links", "_inexact", "_key",
    )

    def __init__(
        self,
        model: RobotModel,
        scene: Scene,
        *,
        attached: Iterable[Attached] = (),
        allowed: Iterable[tuple[str, str]] = (),
        self_collision: bool = True,
        tolerance: float = 1.0,
    ) -> None:
        self.model = model
        self.scene = scene
        self.attached = tuple(attached)
        self.tolerance = float(tolerance)
        self.self_collision = self_collision
        self._allowed = frozenset(frozenset(p) for p in allowed)
        ti = model.link_index(model.tool_interface)
        link, local, half, part, name, exact, geom = [], [], [], [], [], [], []
        for s in model.shapes:
            link.append(s.link_index)
            local.append(s.local)
            half.append(s.extents / 2)
            part.append(s.link)
            name.append(s.link)
            exact.append(s.kind == "box")
            geom.append(s)  # the FCL geometry is built when a pair first needs it (_geom)
        n_links = len(link)
        for a in self.attached:
            for b in a.boxes:
                link.append(ti)
                local.append(b.pose)
                half.append(b.extents / 2)
                part.append(a.id)
                name.append(f"{a.id}/{b.name}")
                exact.append(True)
                geom.append(b)
        self._m_link = np.asarray(link, dtype=int)
        self._m_local = np.asarray(local, dtype=float).reshape(-1, 4, 4)
        self._m_half = np.asarray(half, dtype=float).reshape(-1, 3)
        self._m_part = tuple(part)
        self._m_name = tuple(name)
        self._m_exact = np.asarray(exact, dtype=bool)
        self._m_geom = list(geom)  # LinkShape / Box until _geom builds its FCL geometry
        self._n_links = n_links
        #: some robot shape is not a box (its bounding box stands in for it in the separating-axis bounds)
        self._inexact = bool((~self._m_exact).any())

        # the scene's world boxes (scene.world_boxes()), from arrays cached per object
        self._s_obj, self._s_name, self._s_centre, self._s_rot, self._s_half = scene.world_arrays()
        self._s_aabb = scene.world_aabb()
        self._s_fcl: list = [None] * len(self._s_obj)  # FCL objects of the (static) scene boxes, built on first use
        self._key: bytes | None = None
        self._env_mask = ~allowed_mask(part, self._s_obj, self._allowed)
        of_link = {li: _structural(model, li) for li in set(link)}
        structural = np.array([of_link[li] for li in link], dtype=bool)
        self._groups = tuple(np.flatnonzero(g) for g in (structural, ~structural) if g.any())

        pairs = np.zeros((0, 2), dtype=int)
        if self_collision:
            # the model's link pairs, then attached objects against robot links, except the link they are mounted on
            mount = ti
            with_shape = {s.link_index for s in model.shapes}
            while mount >= 0 and mount not in with_shape:
                mount = model.link_parent[mount]
            links = np.flatnonzero(self._m_link[:n_links] != mount)
            carried = np.arange(n_links, len(part))
            pairs = np.concatenate([np.asarray(model.self_pairs, dtype=int).reshape(-1, 2),
                                    np.stack([carried.repeat(len(links)), np.tile(links, len(carried))], axis=1)])
            if self._allowed:
                keep = [frozenset((part[i], part[j])) not in self._allowed for i, j in pairs]
                pairs = pairs[np.asarray(keep, dtype=bool)]
        self._self_a = pairs[:, 0].copy()
        self._self_b = pairs[:, 1].copy()

    # -- world boxes of the robot
    def _robot_boxes(self, Q: np.ndarray) -> np.ndarray:
        T = self.model.fk(Q)  # (the model remembers its last few small answers)
        return T[:, self._m_link] @ self._m_local[None]

    # -- fast path
    def colliding(self, Q: np.ndarray, *, margin: float | None = None, self_margin: float | None = None) -> np.ndarray:
        """Bool (N,): configuration i collides with the scene or itself.

        With ``margin`` (mm), "collides" means closer than ``margin`` to a scene object (a
        lower bound of the distance decides: the separating-axis gap, and FCL's distance for
        shapes that are not boxes), and closer than ``self_margin`` (default ``margin``) between
        two robot parts; the contact ``tolerance`` no longer applies. Allowed pairs never count."""
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        out = np.zeros(Q.shape[0], dtype=bool)
        if margin is None:
            tol = (self.tolerance, self.tolerance, 0.0, 0.0)
        else:
            sm = margin if self_margin is None else self_margin
            tol = (-float(margin), -float(sm), max(0.0, float(margin)), max(0.0, float(sm)))
        for k in range(0, Q.shape[0], CHUNK):
            out[k : k + CHUNK] = self._colliding_chunk(Q[k : k + CHUNK], tol)
        return out

    def free(self, Q: np.ndarray) -> np.ndarray:
        return ~self.colliding(Q)

    def first_collision(self, Q: np.ndarray) -> int:
        """Index of the first colliding configuration, -1 when all are free."""
        c = self.colliding(Q)
        idx = np.flatnonzero(c)
        return int(idx[0]) if idx.size else -1

    def _colliding_chunk(self, Q: np.ndarray, tol=None) -> np.ndarray:
        # tolerances: (env, self) penetration beyond which a pair collides (negative: a required gap),
        # and (env, self) inflation of the bounding boxes (the gap a pair may still not have)
        t_env, t_self, g_env, g_self = tol if tol is not None else (self.tolerance, self.tolerance, 0.0, 0.0)
        W = self._robot_boxes(Q)
        n = Q.shape[0]
        out = np.zeros(n, dtype=bool)
        c = W[..., :3, 3]
        R = W[..., :3, :3]
        ha = _aabb_half(R, self._m_half)
        if self._s_centre.shape[0]:
            ni, mi, si = self._scene_pairs(c - ha, c + ha, g_env)
            if ni.size:
                hit = obb_overlap(c[ni, mi], R[ni, mi], self._m_half[mi], self._s_centre[si], self._s_rot[si], self._s_half[si], t_env)
                inexact = ~self._m_exact[mi]
                if inexact.any():
                    for k in np.flatnonzero(inexact & hit):
                        hit[k] = self._fcl_pair_env(W[ni[k], mi[k]], mi[k], si[k], t_env)
                out[ni[hit]] = True
        if self._self_a.size:
            a, b = self._self_a, self._self_b
            live = ~out
            if live.any():
                idx = np.flatnonzero(live)
                cl, hl = c[idx], ha[idx]
                # only the pairs whose boxes over all these configurations meet
                blo, bhi = (cl - hl).min(axis=0) - g_self, (cl + hl).max(axis=0)
                near = np.flatnonzero(_all3((blo[a] <= bhi[b]) & (bhi[a] >= blo[b])))
                a, b = a[near], b[near]
                cand = _all3(np.abs(cl[:, a] - cl[:, b]) <= hl[:, a] + hl[:, b] + g_self)
                ni, pi = np.nonzero(cand)
                if ni.size:
                    n_, a_, b_ = idx[ni], a[pi], b[pi]
                    hit = obb_overlap(c[n_, a_], R[n_, a_], self._m_half[a_], c[n_, b_], R[n_, b_], self._m_half[b_], t_self)
                    inexact = ~(self._m_exact[a[pi]] & self._m_exact[b[pi]])
                    for k in np.flatnonzero(inexact & hit):
                        w = W[idx[ni[k]]]
                        hit[k] = self._fcl_pair_self(w, a[pi[k]], b[pi[k]], t_self)
                    out[idx[ni[hit]]] = True
        return out

    # -- named path
    def check(self, q: np.ndarray, *, limit: int | None = None) -> tuple[Hit, ...]:
        """Every colliding pair at one configuration, confirmed with FCL (the first ``limit`` of them:
        scene pairs first, in robot-box then scene-box order, then self-collision pairs)."""
        return self.check_many(np.asarray(q, dtype=float).reshape(1, -1), limit=limit)[0]

    def check_many(self, Q: np.ndarray, *, limit: int | None = None) -> list[tuple[Hit, ...]]:
        """:meth:`check` of every configuration of ``Q`` (N, dof), with one FK and one batched test.

        Only pairs whose world bounding boxes meet are tested (boxes whose bounding boxes are
        apart do not penetrate: the same pairs as testing every one)."""
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        n = Q.shape[0]
        W = self._robot_boxes(Q)
        c, R = W[..., :3, 3], W[..., :3, :3]
        ha = _aabb_half(R, self._m_half)
        env: list[list[int]] = [[] for _ in range(n)]
        if self._s_centre.shape[0]:
            lo, hi = c - ha, c + ha
            slo, shi = self._s_centre - self._s_aabb, self._s_centre + self._s_aabb
            near = _all3((lo[:, :, None] <= shi[None, None]) & (hi[:, :, None] >= slo[None, None])) & self._env_mask[None]
            ni, mi, si = np.nonzero(near)  # per configuration in robot-box, scene-box order
            sat = obb_overlap(c[ni, mi], R[ni, mi], self._m_half[mi], self._s_centre[si], self._s_rot[si], self._s_half[si], self.tolerance)
            for k in np.flatnonzero(sat):
                env[ni[k]].append(k)
        else:
            ni = mi = si = np.zeros(0, dtype=int)
        out: list[list[Hit]] = []
        for i in range(n):
            hits: list[Hit] = []
            for k in env[i]:
                if limit is not None and len(hits) >= limit:
                    break
                m, s_ = mi[k], si[k]
                if self._fcl_pair_env(W[i, m], m, s_):
                    hits.append(Hit(self._m_part[m], self._s_obj[s_], self._m_name[m], self._s_name[s_]))
            out.append(hits)
        more = np.array([limit is None or len(h) < limit for h in out], dtype=bool)  # self pairs: only where needed
        if self._self_a.size and more.any():
            a, b = self._self_a, self._self_b
            idx = np.flatnonzero(more)
            nj, pj = np.nonzero(_all3(np.abs(c[idx][:, a] - c[idx][:, b]) <= ha[idx][:, a] + ha[idx][:, b]))
            nj, aj, bj = idx[nj], a[pj], b[pj]
            sat_s = obb_overlap(c[nj, aj], R[nj, aj], self._m_half[aj], c[nj, bj], R[nj, bj], self._m_half[bj], self.tolerance)
            for k in np.flatnonzero(sat_s):
                i, hits = nj[k], out[nj[k]]
                if (limit is None or len(hits) < limit) and self._fcl_pair_self(W[i], aj[k], bj[k]):
                    hits.append(Hit(self._m_part[aj[k]], self._m_part[bj[k]], self._m_name[aj[k]], self._m_name[bj[k]], True))
        return [tuple(h) for h in out]

    def _geom(self, m: int):
        """The FCL geometry of robot box ``m`` (built on first use; a robot link's once per robot model,
        an attached object's once per checker)."""
        g = self._m_geom[m]
        if isinstance(g, LinkShape):
            cache = self.model.fcl_cache
            k = m if m < self._n_links else None
            if k is not None and k in cache:
                g = cache[k]
            else:
                g = _fcl_geometry(g.kind, g.extents, g.params, g.vertices, g.faces)
                if k is not None:
                    cache[k] = g
            self._m_geom[m] = g
        elif isinstance(g, Box):
            g = self._m_geom[m] = fcl.Box(*g.extents)
        return g

    def _scene_fcl(self, s: int):
        """The FCL object of scene box ``s`` (static: built once per checker, on first use)."""
        o = self._s_fcl[s]
        if o is None:
            o = self._s_fcl[s] = fcl.CollisionObject(fcl.Box(*(2 * self._s_half[s])), fcl.Transform(self._s_rot[s], self._s_centre[s]))
        return o

    def _fcl_pair_env(self, Wm: np.ndarray, m: int, s: int, tol: float | None = None) -> bool:
        oa = fcl.CollisionObject(self._geom(m), fcl.Transform(Wm[:3, :3], Wm[:3, 3]))
        return _fcl_penetrates(oa, self._scene_fcl(s), self.tolerance if tol is None else tol)

    def _fcl_pair_self(self, W: np.ndarray, a: int, b: int, tol: float | None = None) -> bool:
        oa = fcl.CollisionObject(self._geom(a), fcl.Transform(W[a][:3, :3], W[a][:3, 3]))
        ob = fcl.CollisionObject(self._geom(b), fcl.Transform(W[b][:3, :3], W[b][:3, 3]))
        return _fcl_penetrates(oa, ob, self.tolerance if tol is None else tol)

    @property
    def self_pairs(self) -> tuple[np.ndarray, np.ndarray]:
        """The robot-box index pairs checked for self-collision (indices as in :meth:`robot_world_boxes`)."""
        return self._self_a, self._self_b

    @property
    def key(self) -> bytes:
        """A digest of everything the answers depend on besides the robot model: the scene's boxes (ids,
        names, poses, sizes, in order), the attached objects, the allowed pairs, self-collision and the
        tolerance. Two checkers of one model with the same key give the same answers (memo keys)."""
        if self._key is None:
            h = hashlib.blake2b(digest_size=20)
            h.update(self.scene.digest())  # its boxes (the checker's scene arrays), hashed once per scene
            hash_carried(h, self.attached, self._allowed)
            h.update(repr((self.self_collision, self.tolerance)).encode())
            self._key = h.digest()
        return self._key

    @property
    def inexact(self) -> bool:
        """Whether some robot shape is not a box (a mesh hull, cylinder or sphere), so that :meth:`slack`'s
        separating-axis bound uses its bounding box and can be far below the true distance."""
        return self._inexact

    def slack(self, Q: np.ndarray, *, clearance: float = 0.0, cap: float = 50.0, weights=None,
              refine: bool = False) -> np.ndarray:
        """(N,) the clearance slack of each configuration, a lower bound by separating axes: the smallest,
        over non-allowed pairs, of ``gap - clearance`` (robot against the scene) and ``(gap - clearance) / 2``
        (two robot parts, both moving), capped at ``cap``; negative where a pair is closer than
        ``clearance`` (or penetrates). Bounding boxes of non-box shapes stand in for them (a lower bound too).

        ``weights`` ``(w_box (N, M), w_pair (N, P))``: each pair's slack is divided by its weight (how fast
        it closes relative to the fastest body, :func:`~robarch.geometry.sweep.certify_path`), self pairs
        then not halved; a pair of weight 0 (rigidly joined, or not moving) counts only when below 0.

        ``refine``: pairs with a shape that is not a box take FCL's distance where their bounding-box bound
        would set the slack (:meth:`_refine`): still a lower bound, much closer to the truth for mesh links."""
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        out = np.full(Q.shape[0], float(cap))
        refine = refine and self._inexact
        for k in range(0, Q.shape[0], CHUNK):
            w = None if weights is None else (weights[0][k : k + CHUNK], weights[1][k : k + CHUNK])
            out[k : k + CHUNK] = self._slack_chunk(Q[k : k + CHUNK], float(clearance), float(cap), w, refine)
        return out

    def _scene_pairs(self, lo: np.ndarray, hi: np.ndarray, margin: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Broad phase against the scene: the (configuration, robot box, scene box) index triples whose
        axis-aligned boxes meet, the scene's grown by ``margin``, among the pairs the environment mask
        checks. ``lo``/``hi`` (N, B, 3): the robot boxes' bounds. Level 1 takes each group's union box
        (gantry structure / arm and attachments) against the scene boxes near it over all N
        configurations; level 2 every robot box of those configurations against the candidates."""
        n = lo.shape[0]
        slo, shi = self._s_centre - self._s_aabb - margin, self._s_centre + self._s_aabb + margin
        cand_ns = np.zeros((n, slo.shape[0]), dtype=bool)
        for grp in self._groups:
            glo, ghi = lo[:, grp].min(axis=1), hi[:, grp].max(axis=1)
            near = np.flatnonzero(_all3((glo.min(axis=0) <= shi) & (ghi.max(axis=0) >= slo)))
            if near.size:
                cand_ns[:, near] |= _all3((glo[:, None] <= shi[near][None]) & (ghi[:, None] >= slo[near][None]))
        ni, si = np.nonzero(cand_ns)
        if not ni.size:
            return ni, ni, si
        ov = _all3((lo[ni] <= shi[si][:, None]) & (hi[ni] >= slo[si][:, None])) & self._env_mask.T[si]
        k, mi = np.nonzero(ov)
        return ni[k], mi, si[k]

    def _slack_chunk(self, Q: np.ndarray, c: float, cap: float, w=None, refine: bool = False) -> np.ndarray:
        W = self._robot_boxes(Q)
        n = Q.shape[0]
        out = np.full(n, cap)
        terms: list = []  # the pairs' terms, for refine
        cen, R = W[..., :3, 3], W[..., :3, :3]
        ha = _aabb_half(R, self._m_half)
        g = c + cap  # pairs farther apart than this (by bounding boxes) have slack >= cap
        if self._s_centre.shape[0]:
            ni, mi, si = self._scene_pairs(cen - ha, cen + ha, g)
            if ni.size:
                wt = None if w is None else w[0][ni, mi]
                gap = obb_gap(cen[ni, mi], R[ni, mi], self._m_half[mi], self._s_centre[si], self._s_rot[si], self._s_half[si],
                              _capped_at(c + cap if wt is None else c + cap * wt))
                val = gap - c if wt is None else _weighted(gap - c, wt, cap)
                np.minimum.at(out, ni, val)
                if refine:
                    terms.append((ni, mi, si, gap, val, wt, False))
        if self._self_a.size:
            a, b = self._self_a, self._self_b
            gs = c + 2 * cap
            blo, bhi = (cen - ha).min(axis=0) - gs, (cen + ha).max(axis=0)
            near = np.flatnonzero(_all3((blo[a] <= bhi[b]) & (bhi[a] >= blo[b])))
            a, b = a[near], b[near]
            ni, pi = np.nonzero(_all3(np.abs(cen[:, a] - cen[:, b]) <= ha[:, a] + ha[:, b] + gs))
            if ni.size:
                a_, b_ = a[pi], b[pi]
                wt = None if w is None else w[1][ni, near[pi]]
                gap = obb_gap(cen[ni, a_], R[ni, a_], self._m_half[a_], cen[ni, b_], R[ni, b_], self._m_half[b_],
                              _capped_at(c + 2 * cap if wt is None else c + cap * wt))
                val = (gap - c) / 2 if wt is None else _weighted(gap - c, wt, cap)
                np.minimum.at(out, ni, val)
                if refine:
                    terms.append((ni, a_, b_, gap, val, wt, True))
        if refine and terms:
            out = self._refine(W, out, terms, c, cap)
        return np.minimum(out, cap)

    def _refine(self, W: np.ndarray, out: np.ndarray, terms: list, c: float, cap: float) -> np.ndarray:
        """The slacks ``out`` with FCL's distance for the pairs with a shape that is not a box, lazily: per
        configuration, such pairs in increasing order of their bounding-box slack, until the next one cannot
        lower the smallest slack found (its FCL distance is at least its bound). FCL's distance, less
        :data:`FCL_MARGIN`, replaces the separating-axis gap where it is larger (it is never smaller for
        separated shapes); overlapping shapes keep the bound. The result is the slack with every such pair at
        its FCL distance (the pairs left out cannot change it) and is still a lower bound."""
        best = np.full(out.shape[0], cap)  # the smallest slack of the exact (box-box) pairs
        cand = []
        for ni, i1, i2, gap, val, wt, is_self in terms:
            exact = self._m_exact[i1] & (self._m_exact[i2] if is_self else True)
            np.minimum.at(best, ni[exact], val[exact])
            k = np.flatnonzero(~exact & (val < cap))
            cand.extend(zip(ni[k].tolist(), val[k].tolist(), i1[k].tolist(), i2[k].tolist(), gap[k].tolist(),
                            [None] * len(k) if wt is None else wt[k].tolist(), [is_self] * len(k)))
        if not cand:
            return out
        cand.sort(key=lambda x: (x[0], x[1]))
        req, res = fcl.DistanceRequest(), fcl.DistanceResult()
        done = -1  # a configuration whose remaining pairs cannot lower its slack
        for n, val, i1, i2, gap, wt, is_self in cand:
            if n == done or val >= best[n]:
                done = n
                continue
            Wn = W[n]
            oa = fcl.CollisionObject(self._geom(i1), fcl.Transform(Wn[i1][:3, :3], Wn[i1][:3, 3]))
            ob = (fcl.CollisionObject(self._geom(i2), fcl.Transform(Wn[i2][:3, :3], Wn[i2][:3, 3])) if is_self
                  else self._scene_fcl(i2))
            d = float(fcl.distance(oa, ob, req, res)) - FCL_MARGIN
            g = max(gap, d) if d > 0 else gap
            e = g - c
            if wt is None:
                v = e / 2 if is_self else e
            else:
                v = e / wt if wt > 1e-9 else (cap if e >= 0 else e)
            best[n] = min(best[n], v)
        return np.minimum(best, cap)

    def exact_slack(self, q: np.ndarray, *, clearance: float = 0.0, cap: float = 50.0) -> tuple[float, Hit | None]:
        """:meth:`slack` of one configuration with FCL's exact distances (for the pairs the separating-axis
        bound puts below ``cap``), and the pair that sets it (None when it is ``cap``)."""
        d, hit = self.closest(q, margin=clearance + cap, self_margin=clearance + 2 * cap, halve_self=True)
        return (min(cap, cap + d), hit if d < 0 else None)

    def closest(self, q: np.ndarray, *, margin: float, self_margin: float | None = None,
                halve_self: bool = False) -> tuple[float, Hit | None]:
        """FCL's exact distance at one configuration over the pairs closer than the margins by the
        separating-axis bound: ``(smallest distance less its margin, that pair)``; ``(inf, None)``
        when every pair keeps its margin (the same pairs :meth:`colliding` with the margins looks at).
        A negative first value is a pair closer than its margin (or penetrating)."""
        sm = margin if self_margin is None else self_margin
        q = np.asarray(q, dtype=float).reshape(1, -1)
        W = self._robot_boxes(q)[0]
        c, R = W[:, :3, 3], W[:, :3, :3]
        ha = _aabb_half(R[None], self._m_half)[0]
        best, hit = np.inf, None
        if self._s_centre.shape[0]:
            slo, shi = self._s_centre - self._s_aabb - margin, self._s_centre + self._s_aabb + margin
            near = _all3(((c - ha)[:, None] <= shi[None]) & ((c + ha)[:, None] >= slo[None])) & self._env_mask
            mi, si = np.nonzero(near)
            sat = obb_overlap(c[mi], R[mi], self._m_half[mi], self._s_centre[si], self._s_rot[si], self._s_half[si], -margin)
            for k in np.flatnonzero(sat):
                m, s_ = mi[k], si[k]
                oa = fcl.CollisionObject(self._geom(m), fcl.Transform(W[m][:3, :3], W[m][:3, 3]))
                d = _fcl_distance(oa, self._scene_fcl(s_)) - margin
                if d < best:
                    best, hit = d, Hit(self._m_part[m], self._s_obj[s_], self._m_name[m], self._s_name[s_])
        if self._self_a.size:
            a, b = self._self_a, self._self_b
            k = np.flatnonzero(_all3(np.abs(c[a] - c[b]) <= ha[a] + ha[b] + sm))
            a, b = a[k], b[k]
            sat = obb_overlap(c[a], R[a], self._m_half[a], c[b], R[b], self._m_half[b], -sm)
            for k in np.flatnonzero(sat):
                oa = fcl.CollisionObject(self._geom(a[k]), fcl.Transform(W[a[k]][:3, :3], W[a[k]][:3, 3]))
                ob = fcl.CollisionObject(self._geom(b[k]), fcl.Transform(W[b[k]][:3, :3], W[b[k]][:3, 3]))
                d = _fcl_distance(oa, ob) - sm
                if halve_self:
                    d /= 2
                if d < best:
                    best, hit = d, Hit(self._m_part[a[k]], self._m_part[b[k]], self._m_name[a[k]], self._m_name[b[k]], True)
        return best, hit

    # -- introspection for renderers and cross-checks
    def robot_world_boxes(self, q: np.ndarray) -> list[tuple[str, str, np.ndarray, np.ndarray]]:
        """(part, box name, extents, world pose) of every robot and attached box at ``q``."""
        W = self._robot_boxes(np.asarray(q, dtype=float).reshape(1, -1))[0]
        return [(self._m_part[i], self._m_name[i], 2 * self._m_half[i], W[i].copy()) for i in range(len(self._m_part))]

    @property
    def n_robot_boxes(self) -> int:
        return len(self._m_part)

    @property
    def n_scene_boxes(self) -> int:
        return int(self._s_centre.shape[0])


def _structural(model: RobotModel, link: int) -> bool:
    """A link moved by prismatic joints only (gantry structure)."""
    while link >= 0:
        if model.link_joint[link] >= 0 and not model.link_prismatic[link]:
            return False
        link = model.link_parent[link]
    return True


def _fcl_geometry(kind, extents, params, vertices, faces):
    if kind == "cylinder":
        return fcl.Cylinder(params[0], params[1])
    if kind == "sphere":
        return fcl.Sphere(params[0])
    if kind == "mesh" and vertices is not None:
        f = np.hstack([np.full((len(faces), 1), 3), faces]).astype(np.int32).ravel()
        return fcl.Convex(np.asarray(vertices, dtype=float), len(faces), f)
    return fcl.Box(*extents)


def _fcl_distance(oa, ob) -> float:
    """FCL's distance between two objects; minus the penetration depth where they overlap."""
    res = fcl.CollisionResult()
    if fcl.collide(oa, ob, fcl.CollisionRequest(num_max_contacts=4, enable_contact=True), res):
        return -max((c.penetration_depth for c in res.contacts), default=0.0)
    return max(0.0, float(fcl.distance(oa, ob, fcl.DistanceRequest(), fcl.DistanceResult())))


def _fcl_penetrates(oa, ob, tol: float) -> bool:
    if tol < 0:  # a required gap of -tol: closer than that collides
        return _fcl_distance(oa, ob) < -tol
    req = fcl.CollisionRequest(num_max_contacts=4, enable_contact=True)
    res = fcl.CollisionResult()
    if fcl.collide(oa, ob, req, res) == 0:
        return False
    if tol <= 0:
        return True
    depth = max((c.penetration_depth for c in res.contacts), default=0.0)
    return depth > tol


def _weighted(slack: np.ndarray, w: np.ndarray, cap: float) -> np.ndarray:
    """``slack / w``; where ``w`` is 0 (the pair does not close), ``cap`` if the slack is not negative."""
    moving = w > 1e-9
    return np.where(moving, slack / np.where(moving, w, 1.0), np.where(slack >= 0, cap, slack))


def _aabb_half(R: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Half extents (N, M, 3) of the world bounding boxes of boxes (M,) with rotations R (N, M, 3, 3)."""
    A = np.abs(R)
    return A[..., 0] * half[:, 0, None] + A[..., 1] * half[:, 1, None] + A[..., 2] * half[:, 2, None]


def _all3(x: np.ndarray) -> np.ndarray:
    return x[..., 0] & x[..., 1] & x[..., 2]


def obb_overlap(ca, Ra, ha, cb, Rb, hb, tol: float = 0.0) -> np.ndarray:
    """Exact oriented-box test over K pairs: True where they penetrate by more than ``tol``.

    Staged: the six face axes first, the nine edge axes only for pairs that no
    face axis separates (most separated pairs end at the first stage).
    """
    Rab = np.einsum("kji,kjl->kil", Ra, Rb)
    A = np.abs(Rab) + 1e-12
    t = np.einsum("kji,kj->ki", Ra, cb - ca)
    fa = ha + np.einsum("kij,kj->ki", A, hb) - np.abs(t)
    fb = np.einsum("kij,ki->kj", A, ha) + hb - np.abs(np.einsum("ki,kij->kj", t, Rab))
    out = _all3(fa > tol) & _all3(fb > tol)
    k = np.flatnonzero(out)
    if k.size:
        out[k] = _edge_overlap(ha[k], hb[k], Rab[k], A[k], t[k]) > tol
    return out


_I1, _I2 = np.array([1, 2, 0]), np.array([2, 0, 1])  # (i + 1) % 3, (i + 2) % 3


def _edge_overlap(ha, hb, Rab, A, t) -> np.ndarray:
    """Smallest overlap over the nine edge-edge axes a_i × b_j (normalised; inf for parallel edges)."""
    if ha.shape[0] <= 2048:  # all nine axes at once: fewer calls (the same arithmetic, element by element)
        ra = ha[:, _I1, None] * A[:, _I2, :] + ha[:, _I2, None] * A[:, _I1, :]
        rb = hb[:, None, _I1] * A[:, :, _I2] + hb[:, None, _I2] * A[:, :, _I1]
        dist = np.abs(t[:, _I2, None] * Rab[:, _I1, :] - t[:, _I1, None] * Rab[:, _I2, :])
        ln = np.sqrt(np.maximum(0.0, 1.0 - Rab ** 2))
        o = np.where(ln > 1e-4, (ra + rb - dist) / np.maximum(ln, 1e-4), np.inf)
        return o.reshape(-1, 9).min(axis=1, initial=np.inf)
    best = np.full(ha.shape[0], np.inf)
    for i in range(3):
        i1, i2 = (i + 1) % 3, (i + 2) % 3
        for j in range(3):
            j1, j2 = (j + 1) % 3, (j + 2) % 3
            ra = ha[:, i1] * A[:, i2, j] + ha[:, i2] * A[:, i1, j]
            rb = hb[:, j1] * A[:, i, j2] + hb[:, j2] * A[:, i, j1]
            dist = np.abs(t[:, i2] * Rab[:, i1, j] - t[:, i1] * Rab[:, i2, j])
            ln = np.sqrt(np.maximum(0.0, 1.0 - Rab[:, i, j] ** 2))
            o = np.where(ln > 1e-4, (ra + rb - dist) / np.maximum(ln, 1e-4), np.inf)
            best = np.minimum(best, o)
    return best


def _capped_at(need):
    """The separating-axis gap from which a pair's slack is at the cap for sure: ``need`` and a little more, so
    that rounding in the slack's own arithmetic cannot bring a pair left at its face-axis gap below the cap."""
    return need + np.abs(need) * 1e-9 + 1e-9


def obb_gap(ca, Ra, ha, cb, Rb, hb, enough) -> np.ndarray:
    """``-obb_penetration`` (the separating-axis gap, a lower bound of the distance; minus the penetration
    depth where the boxes overlap), except that a pair whose face axes alone give a gap of at least ``enough``
    (scalar or (K,)) keeps that gap: the nine edge axes can only make it larger. The same values as
    ``-obb_penetration`` wherever either is below ``enough``."""
    Rab = np.einsum("kji,kjl->kil", Ra, Rb)  # a_i · b_j
    A = np.abs(Rab) + 1e-12
    t = np.einsum("kji,kj->ki", Ra, cb - ca)  # centre offset in a's frame
    fa = ha + np.einsum("kij,kj->ki", A, hb) - np.abs(t)
    fb = np.einsum("kij,ki->kj", A, ha) + hb - np.abs(np.einsum("ki,kij->kj", t, Rab))
    face = np.minimum(fa.min(axis=1), fb.min(axis=1))
    gap = -face
    k = np.flatnonzero(gap < enough)
    if k.size:
        gap[k] = -np.minimum(face[k], _edge_overlap(ha[k], hb[k], Rab[k], A[k], t[k]))
    return gap


def obb_penetration(ca, Ra, ha, cb, Rb, hb) -> np.ndarray:
    """Penetration depth (K,) of K box pairs by separating axes; negative: a separating gap.

    ``c*`` (K, 3) centres, ``R*`` (K, 3, 3) rotations (columns = box axes),
    ``h*`` (K, 3) half extents. The penetration is the smallest overlap over the
    15 candidate axes (normalised), in length units. (For separated boxes the
    value bounds the gap from below; only its sign is exact there.)
    """
    Rab = np.einsum("kji,kjl->kil", Ra, Rb)  # a_i · b_j
    A = np.abs(Rab) + 1e-12
    t = np.einsum("kji,kj->ki", Ra, cb - ca)  # centre offset in a's frame
    ov = []
    # a's face axes
    ov.append(ha + np.einsum("kij,kj->ki", A, hb) - np.abs(t))
    # b's face axes
    ov.append(np.einsum("kij,ki->kj", A, ha) + hb - np.abs(np.einsum("ki,kij->kj", t, Rab)))
    ov.append(_edge_overlap(ha, hb, Rab, A, t)[:, None])
    return np.min(np.concatenate(ov, axis=1), axis=1)
