"""Motions: linear Cartesian segments, free transit (RRT-Connect), and the task motions
the planner needs — a beam's assembly approach, a clamp's attach and detach.

Every function returns either a :class:`Trajectory` or a :class:`MotionFailure`
with a precise reason (unreachable, IK branch limits, collision naming the robot
part and the obstacle, no path). Nothing here raises for a geometric failure.

Linear segments keep the gantry still and move the arm: IK at fixed steps
along the direction, one IK branch for the whole segment (no branch flips),
whole-turn unwrapping of J1/J4/J6 towards the previous waypoint and a bound on
the joint change between waypoints. Gantry positions are sampled around the
segment's key pose with the caller's seeded generator, so results are
deterministic.
"""

from __future__ import annotations

import enum
import itertools
from collections import Counter
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from robarch.geometry.collision import CollisionChecker, Hit, attach_beam, attach_tool
from robarch.geometry.kinematics import Kinematics, nearest_equivalent
from robarch.geometry.planners import PlanStatus, rrt_connect, shortcut
from robarch.geometry.scene import ClampPlacement, Scene, SceneObject, Workcell
from robarch.geometry.transforms import inverse, translation


class FailureReason(enum.Enum):
    UNREACHABLE = "unreachable"
    IK_LIMITS = "IK branch limits"
    COLLISION = "collision"
    NO_PATH = "no path"
    INVALID = "invalid request"


@dataclass(frozen=True, slots=True, eq=False)
class Trajectory:
    """Joint waypoints (K, dof), mm and rad, in the order of ``joint_names``."""

    kind: str  # linear | transit
    label: str
    joint_names: tuple[str, ...]
    q: np.ndarray
    branch: int = -1
    attached: tuple[str, ...] = ()
    details: Mapping[str, object] = field(default_factory=dict)
    checks: int = 0

    ok = True

    def __len__(self) -> int:
        return int(self.q.shape[0])

    @property
    def start(self) -> np.ndarray:
        return self.q[0]

    @property
    def end(self) -> np.ndarray:
        return self.q[-1]

    def reversed(self, label: str | None = None) -> "Trajectory":
        return Trajectory(self.kind, label or self.label, self.joint_names, self.q[::-1].copy(), self.branch, self.attached, dict(self.details), self.checks)

    def to_dict(self) -> dict:
        return {
            "kind": self.kind,
            "label": self.label,
            "joint_names": list(self.joint_names),
            "units": "mm (prismatic), rad (revolute)",
            "branch": self.branch,
            "attached": list(self.attached),
            "details": {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in self.details.items()},
            "q": [[round(float(x), 6) for x in row] for row in self.q],
        }


@dataclass(frozen=True, slots=True)
class MotionFailure:
    reason: FailureReason
    message: str
    label: str = ""
    robot_part: str | None = None
    obstacle: str | None = None
    attempts: int = 0
    #: where a motion between two given configurations failed: "start" or "goal" in collision, else None
    at: str | None = None

    ok = False

    def __str__(self) -> str:
        return f"{self.label}: {self.reason.value}: {self.message}" if self.label else f"{self.reason.value}: {self.message}"


MotionResult = Trajectory | MotionFailure
_RANK = {FailureReason.INVALID: 0, FailureReason.UNREACHABLE: 1, FailureReason.IK_LIMITS: 2, FailureReason.COLLISION: 3, FailureReason.NO_PATH: 3}


def _interface_in_flange(kin: Kinematics) -> np.ndarray:
    if kin.interface_in_flange is not None:  # computed once, as below
        return kin.interface_in_flange
    m = kin.model
    q0 = np.clip(np.zeros(m.dof), m.lower, m.upper)
    T = m.fk(q0)
    return inverse(T[kin.flange_link]) @ T[m.link_index(m.tool_interface)]


def flange_for_interface(kin: Kinematics, interface_pose: np.ndarray) -> np.ndarray:
    """Flange pose that puts the robot's ``tool_interface`` frame at ``interface_pose``."""
    return interface_pose @ inverse(_interface_in_flange(kin))


# ---------------------------------------------------------------------------------------------
# linear segments


def linear_motion(
    kin: Kinematics,
    checker: CollisionChecker,
    start_flange: np.ndarray,
    direction: np.ndarray,
    distance: float,
    *,
    gantry: np.ndarray,
    step: float = 25.0,
    max_joint_step: float = 0.15,
    label: str = "",
    accept: Callable[[np.ndarray], MotionResult] | None = None,
) -> MotionResult:
    """Move the flange in a straight line ``distance`` mm along ``direction`` from ``start_flange``.

    ``gantry`` (K, G) are gantry positions to try in order (the gantry stays
    still during the segment); for each, all eight IK branches are tried. The
    first continuous, in-limits, collision-free branch wins.
    """
    return polyline_motion(kin, checker, start_flange, ((direction, distance),), gantry=gantry, step=step, max_joint_step=max_joint_step, label=label, accept=accept)


#: a path's collision-free branches are checked 1, then 1 × growth, then growth² ... at a time (1: one per call)
PATH_BATCH_GROWTH = 2


def unwrap_paths(paths: np.ndarray, lo: np.ndarray, hi: np.ndarray, max_joint_step: float) -> tuple[np.ndarray, np.ndarray]:
    """IK paths (P, n, 6), each waypoint moved by whole turns towards the one before
    (:func:`~robarch.geometry.kinematics.nearest_equivalent`), all paths at once; and (P,) which
    of them stay within [lo, hi] and never change a joint by more than ``max_joint_step``."""
    paths = np.array(paths, dtype=float)
    steady = np.ones(paths.shape[0], dtype=bool)
    for i in range(1, paths.shape[1]):
        paths[:, i] = nearest_equivalent(paths[:, i], paths[:, i - 1], lo, hi)
        steady &= np.max(np.abs(paths[:, i] - paths[:, i - 1]), axis=1) <= max_joint_step
    steady &= np.all((paths >= lo - 1e-9) & (paths <= hi + 1e-9), axis=(1, 2))
    return paths, steady


def polyline_waypoints(start_flange: np.ndarray, segments, *, step: float = 25.0) -> np.ndarray:
    """Flange poses (N, 4, 4) along straight ``segments`` ``(direction, mm)`` from ``start_flange``, orientation fixed.

    Each segment is cut into steps of at most ``step`` mm; the corner between
    two segments is one waypoint.
    """
    T0 = np.asarray(start_flange, float)
    pts = [T0[:3, 3]]
    p = T0[:3, 3].copy()
    for direction, distance in segments:
        d = np.asarray(direction, float)
        d = d / np.linalg.norm(d)
        k = max(1, int(np.ceil(float(distance) / step)))
        pts.extend(p + np.linspace(0.0, float(distance), k + 1)[1:, None] * d[None])
        p = p + float(distance) * d
    poses = np.repeat(T0[None], len(pts), axis=0)
    poses[:, :3, 3] = np.asarray(pts)
    return poses


def polyline_motion(
    kin: Kinematics,
    checker: CollisionChecker,
    start_flange: np.ndarray,
    segments,
    *,
    gantry: np.ndarray,
    step: float = 25.0,
    max_joint_step: float = 0.15,
    label: str = "",
    accept: Callable[[np.ndarray], MotionResult] | None = None,
) -> MotionResult:
    """Like :func:`linear_motion` through consecutive straight ``segments`` ``(direction, mm)``.

    One gantry position and one IK branch for the whole path (no branch flip at
    a corner); the result's kind is ``linear``. ``accept(Q)``, if given, is asked
    about each collision-free path in turn: a :class:`Trajectory` (its ``q`` and
    ``details`` replace the path's) takes it, a :class:`MotionFailure` rejects it
    and the search goes on; when every free path is rejected, the most
    informative rejection is returned.
    """
    poses = polyline_waypoints(start_flange, segments, step=step)
    n = poses.shape[0]
    G = np.atleast_2d(np.asarray(gantry, float))
    if G.shape[0] == 0:
        return MotionFailure(FailureReason.UNREACHABLE, "no gantry position within the gantry's limits reaches the pose", label)
    K = G.shape[0]
    base = kin.base_pose(G)
    q6, ok = kin.ik_arm(np.tile(poses, (K, 1, 1)), np.repeat(base, n, axis=0))
    q6 = q6.reshape(K, n, 8, 6)
    ok = ok.reshape(K, n, 8)
    lo = kin.model.lower[list(kin.arm_joints)]
    hi = kin.model.upper[list(kin.arm_joints)]
    hits: Counter = Counter()
    first_hit_at: dict = {}
    collided: list[tuple[int, np.ndarray]] = []  # (first colliding waypoint, its configuration) per colliding path
    checks = 0
    rejected: MotionFailure | None = None
    n_rejected = 0

    # the branches that reach every waypoint, unwrapped (all at once), in the joint limits and without jumps
    ends = ok[:, 0, :] & ok[:, -1, :]  # (K, 8)
    ends_reachable = int(ends.sum())
    kk, bb = np.nonzero(ends & ok.all(axis=1))
    paths, steady = unwrap_paths(q6[kk, :, bb], lo, hi, max_joint_step)
    continuous = int(steady.sum())

    def branches():
        """The continuous, in-limits paths (gantry sample, branch, Q) in the order they are tried."""
        for p in np.flatnonzero(steady):
            k = int(kk[p])
            yield k, int(bb[p]), kin.full_q(G[k], paths[p])

    # The paths are taken in order, as one at a time would; their collision checks are batched,
    # 1, 2, 4, ... paths per call (PATH_BATCH_GROWTH; the same answers; at most the paths of one batch
    # after the one taken are checked in vain). ``checks`` counts the waypoints of the paths tried up to
    # the one taken, as one path at a time would.
    todo = branches()
    size = 1
    while batch := list(itertools.islice(todo, size)):
        size *= PATH_BATCH_GROWTH
        cb = checker.colliding(np.concatenate([Q for _, _, Q in batch])).reshape(len(batch), n)
        for (k, b, Q), c in zip(batch, cb):
            checks += n
            if not c.any():
                att = tuple(a.id for a in checker.attached)
                if accept is None:
                    return Trajectory("linear", label, kin.model.joint_names, Q, b, att, {"gantry": G[k].copy()}, checks)
                a = accept(Q)
                checks += getattr(a, "checks", 0) or 0
                if a.ok:
                    return Trajectory("linear", label, kin.model.joint_names, np.asarray(a.q, float), b, att, {"gantry": G[k].copy(), **a.details}, checks)
                rejected = _worse(rejected, a)
                n_rejected += 1
                continue
            i = int(np.flatnonzero(c)[0])
            collided.append((i, Q[i]))
    tried = f"{K} gantry positions × 8 branches"
    if rejected is None and collided:  # the failure message: what each colliding path hits first, named in one call
        for (i, _), named in zip(collided, checker.check_many(np.stack([q for _, q in collided]), limit=1)):
            for h in named:
                key = (h.robot, h.obstacle, h.self_collision)
                hits[key] += 1
                first_hit_at.setdefault(key, i / (n - 1))
    if rejected is not None:
        return MotionFailure(rejected.reason, f"{rejected.message} (all {n_rejected} collision-free branch(es) of {tried})",
                             label, rejected.robot_part, rejected.obstacle, n_rejected)
    if ends_reachable == 0:
        return MotionFailure(FailureReason.UNREACHABLE, f"no IK solution at both ends of the segment ({tried})", label, attempts=K * 8)
    if continuous == 0:
        return MotionFailure(
            FailureReason.IK_LIMITS,
            f"{ends_reachable} branch(es) reach both ends but leave the joint limits or flip along the segment ({tried})",
            label,
            attempts=ends_reachable,
        )
    if not hits:  # collisions the named check did not confirm (should not happen)
        return MotionFailure(FailureReason.COLLISION, f"every continuous branch collides ({tried})", label, attempts=continuous)
    (part, obstacle, selfc), count = hits.most_common(1)[0]
    where = first_hit_at[(part, obstacle, selfc)]
    kind = "self-collision" if selfc else "collision"
    return MotionFailure(
        FailureReason.COLLISION,
        f"{kind} of {part} with {obstacle} at {where:.0%} of the segment in {count} of {continuous} continuous branches ({tried})",
        label,
        part,
        obstacle,
        continuous,
    )


def _worse(a: MotionFailure | None, b: MotionFailure) -> MotionFailure:
    """Keep the most informative failure (the one that got furthest).

    A path that was free but whose free end is not (``_FREE_END`` in the
    message) got further than any path that collided on the way.
    """
    if a is None:
        return b
    rb, ra = (_RANK[b.reason], _stage(b.message)), (_RANK[a.reason], _stage(a.message))
    return b if rb > ra else a


_FREE_END = "still in collision"
#: a free path and a free end with no way out of it got further still
_NO_WAY_OUT = "no way out"


def _stage(message: str) -> int:
    return 2 if _NO_WAY_OUT in message else 1 if _FREE_END in message else 0


# ---------------------------------------------------------------------------------------------
# ways out of a free end

#: lengths (mm) of the sideways leg of an escape, shortest first (0: straight up)
ESCAPE_SIDEWAYS = (0.0, 300.0, 600.0, 1000.0, 1500.0)
#: waypoint spacing of an escape (mm of gantry travel); checked at ESCAPE_DENSITY points per step
ESCAPE_STEP = 100.0
#: an escape rises until the robot and what it carries are this far (mm) above the highest beam of the design
ESCAPE_CLEARANCE = 100.0
#: the escape that wins is checked once more at this many points per waypoint step (the TAMP certificate's
#: default density: the certificate checks the same points)
ESCAPE_DENSITY = 5
#: waypoints of each escape candidate checked first, all candidates at once (most collide there)
ESCAPE_HEAD = 8


def gantry_translation(kin: Kinematics) -> np.ndarray | None:
    """(G, 3): gantry joint change per mm of world translation of the arm base (None without a gantry)."""
    if not kin.gantry_joints:
        return None
    J = np.asarray(kin.base_jacobian, float)  # (3, G): base position change per gantry unit
    if J.shape != (3, len(kin.gantry_joints)) or abs(np.linalg.det(J)) < 1e-9:
        return None
    return np.linalg.inv(J)


def escape_top(kin: Kinematics) -> float | None:
    """World z of the arm base at the top of the gantry's travel less 1 mm (the export's home height), or None."""
    Ginv = gantry_translation(kin)
    if Ginv is None:
        return None
    m = kin.model
    g = np.array([m.upper[j] - 1.0 if Ginv[k, 2] > 0 else m.lower[j] + 1.0 for k, j in enumerate(kin.gantry_joints)])
    return float(kin.base_pose(g[None])[0, 2, 3])


def structure_top(cell: Workcell, beams: Iterable[str] | None = None) -> float:
    """World z of the highest corner of ``beams`` (default: every beam of the design, its finished structure)."""
    ids = [b.id for b in cell.design.beams] if beams is None else list(beams)
    zs = [_box_corners(cell.beam_pose(i), np.asarray(cell.design.beam(i).extents, float))[:, 2].max() for i in ids]
    return float(max(zs)) if zs else 0.0


def escape_motion(
    kin: Kinematics,
    checker: CollisionChecker,
    q: np.ndarray,
    *,
    clear_z: float | None = None,
    prefer: Iterable[CollisionChecker] = (),
    directions: Iterable[np.ndarray] = (),
    lengths: Iterable[float] = ESCAPE_SIDEWAYS,
    step: float = ESCAPE_STEP,
    density: int = ESCAPE_DENSITY,
    label: str = "escape",
) -> MotionResult:
    """A way out of ``q`` with the gantry alone, the arm still: by L mm along one of ``directions`` (world),
    then straight up until every robot and attached box is above ``clear_z`` (safe height: above the
    structure, where free moves between motions cross over it), at most to the top of the gantry's
    vertical travel (the export's home height; the top itself when ``clear_z`` is None).

    Candidates in order of sideways length (``lengths``; 0 = straight up), for each length the
    ``directions`` in order; the first whose waypoints (every ``step`` mm, ``q`` first) are all clear with
    ``checker`` wins; the winner is checked once more at ``density`` points per step (the TAMP certificate
    checks the same points), and a candidate that fails there is passed over. With ``prefer`` (checkers of larger scenes, supersets of ``checker``'s: e.g. the beams
    that may be built when the motion runs), the first candidate clear with one of those, in order, comes
    before any that is only clear with ``checker``. Kind ``linear``; ``details["escape_mm"]`` = [sideways, up].
    """
    q = np.asarray(q, float)
    m = kin.model
    Ginv = gantry_translation(kin)
    if Ginv is None:
        return MotionFailure(FailureReason.INVALID, "no three-axis gantry to escape with", label)
    gj = list(kin.gantry_joints)
    top = escape_top(kin)
    z0 = float(kin.base_pose(q[gj][None])[0, 2, 3])
    up = max(0.0, top - z0)
    if clear_z is not None:
        low = min(float(_box_corners(T, ext)[:, 2].min()) for _, _, ext, T in checker.robot_world_boxes(q))
        up = min(up, max(0.0, clear_z - low))
    dirs: list[np.ndarray] = []
    for d in directions:
        h = np.asarray(d, float).copy()
        n = float(np.linalg.norm(h))
        if n < 1e-6:
            continue
        h /= n
        if not any(np.allclose(h, e, atol=1e-6) for e in dirs):
            dirs.append(h)
    worst: tuple[Hit, float, float] | None = None

    def steps(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The fractions of a leg of gantry travel ``v`` at its waypoints, and its gantry change."""
        L = float(np.linalg.norm(v))
        k = max(1, int(np.ceil(L / step))) if L > 1e-9 else 0
        return np.linspace(0.0, 1.0, k + 1)[1:, None], Ginv @ v

    def leg(start: np.ndarray, v: np.ndarray, at: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
        t, dg = steps(v) if at is None else at
        if len(t) == 0:
            return np.zeros((0, q.shape[0]))
        out = np.repeat(start[None], len(t), axis=0)
        out[:, gj] = start[gj][None] + t * dg[None]
        return out

    up_leg = np.array([0.0, 0.0, up])
    up_at = steps(up_leg)  # the same rise from every candidate's corner
    cands = []
    for L in lengths:
        for h in ([np.zeros(3)] if L <= 0 else dirs):
            side = leg(q, L * h)
            mid = side[-1] if len(side) else q
            rise = leg(mid, up_leg, up_at)
            Q = np.concatenate([q[None], side, rise])
            if all(m.within_limits(x) for x in (Q[-1], mid)):
                cands.append((L, Q))
    checks = 0
    for chk in (*prefer, checker):
        # most candidates collide near their start: the first ESCAPE_HEAD waypoints of a candidate first,
        # the rest only when its head is free (same answers, fewer checks). The heads are checked in two
        # batched calls: the first candidate's (often free), then every other one's; ``q``, where every
        # candidate starts, once.
        heads: list = []
        for ci, (L, Q) in enumerate(cands):
            if ci == len(heads):
                if ci == 0:
                    heads.append(chk.colliding(Q[:ESCAPE_HEAD]))
                else:
                    rest = [Q2[1:ESCAPE_HEAD] for _, Q2 in cands[ci:]]
                    cr = chk.colliding(np.concatenate(rest))
                    at = 0
                    for r in rest:
                        heads.append(np.concatenate([heads[0][:1], cr[at : at + len(r)]]))
                        at += len(r)
            head = heads[ci]
            checks += len(head)
            if head.any() or len(Q) <= ESCAPE_HEAD:
                c = head
            else:
                c = np.concatenate([head, chk.colliding(Q[ESCAPE_HEAD:])])
                checks += len(Q) - ESCAPE_HEAD
            free = not c.any()
            if free and density > 1:
                t = np.linspace(0.0, 1.0, density, endpoint=False)[None, 1:, None]
                fine = (Q[:-1, None, :] + t * (Q[1:] - Q[:-1])[:, None, :]).reshape(-1, Q.shape[1])
                checks += len(fine)
                cf = chk.colliding(fine)
                free = not cf.any()
                if not free and worst is None and chk is checker:
                    i = int(np.flatnonzero(cf)[0])
                    hs = checker.check(fine[i])
                    if hs:
                        worst = (hs[0], L, i / max(1, len(fine) - 1))
            if free:
                return Trajectory("linear", label, m.joint_names, Q, -1, tuple(a.id for a in checker.attached),
                                  {"escape_mm": [round(float(L), 1), round(up, 1)]}, checks)
            if worst is None and chk is checker and c.any():
                i = int(np.flatnonzero(c)[0])
                hs = checker.check(Q[i])
                if hs:
                    worst = (hs[0], L, i / max(1, len(Q) - 1))
    what = f"no straight way up from it, nor {len(dirs)} sideways direction(s) by up to {max(lengths):g} mm then up"
    if worst is None:
        return MotionFailure(FailureReason.NO_PATH, f"{what} within the gantry's limits", label)
    h, L, where = worst
    first = "straight up" if L <= 0 else f"{L:g} mm sideways then up"
    return MotionFailure(FailureReason.NO_PATH, f"{what}; {first}: {h} at {where:.0%}", label, h.robot, h.obstacle)


# ---------------------------------------------------------------------------------------------
# task motions


def _tool_for_type(cell: Workcell, type_id: str, tool_id: str | None) -> str | None:
    if tool_id is not None:
        return tool_id
    ids = cell.tools_of_type(type_id)
    return ids[0] if ids else None


def default_clamps(cell: Workcell, beam_id: str) -> dict[str, ClampPlacement]:
    """One clamp of the right type on every clamped joint into ``beam_id`` (first placement each)."""
    out: dict[str, ClampPlacement] = {}
    used: set[str] = set()
    for j in cell.design.clamped_joints():
        if j.later != beam_id:
            continue
        for cid in cell.tools_of_type(j.clamp_type):
            if cid not in used:
                used.add(cid)
                out[cid] = cell.clamp_placements(j)[0]
                break
    return out


def assembly_approach(
    cell: Workcell,
    beam_id: str,
    rng: np.random.Generator,
    *,
    assembled: Iterable[str] | None = None,
    clamps: Mapping[str, ClampPlacement] | None = None,
    gripper_id: str | None = None,
    distance: float = 300.0,
    step: float = 25.0,
    n_gantry: int = 12,
    max_grasps: int = 8,
    obstacles: Iterable[SceneObject] = (),
    extra_gantry: int = 36,
) -> MotionResult:
    """The beam's final linear approach: held by the right gripper, along its assembly direction.

    Scene: ``assembled`` beams (default: the beams before it in the assembly
    order), ``clamps`` on joints (default for a clamped beam: one per clamped
    joint into it), every other tool stored. The held beam may touch the beams it
    joins and the clamps on its joints; the platform for a ground-connection
    beam. Grasps are tried in the order of :meth:`Workcell.grasps` with
    ``n_gantry`` gantry samples each; when every grasp fails, each is tried once
    more with ``extra_gantry`` fresh samples (0: no second round).
    """
    design = cell.design
    beam = design.beam(beam_id)
    label = f"assemble {beam_id}"
    gid = _tool_for_type(cell, beam.gripper_type, gripper_id)
    if gid is None:
        return MotionFailure(FailureReason.INVALID, f"no tool of gripper type {beam.gripper_type} in the design", label)
    assembled = tuple(cell.earlier_in_order(beam_id) if assembled is None else assembled)
    if clamps is None:
        clamps = default_clamps(cell, beam_id) if beam.method == "clamped" else {}
    scene = _with(cell.scene(assembled=[b for b in assembled if b != beam_id], clamps=clamps, on_robot=[gid]), obstacles)
    neighbours = {j.earlier for j in design.joints_into(beam_id)} | {j.later for j in design.joints if j.earlier == beam_id}
    allowed = [(beam_id, n) for n in neighbours] + [(beam_id, c) for c in clamps]
    corners = _box_corners(cell.beam_pose(beam_id), np.asarray(beam.extents, float))
    if beam.method == "ground_connection" or corners[:, 2].min() <= 1.0:
        allowed.append((beam_id, "platform"))  # rests on (or is let into) the platform by design
    gm = cell.tool_model(gid)
    d = cell.assembly_direction(beam_id)
    TB = cell.beam_pose(beam_id)
    worst: MotionFailure | None = None
    grasps = cell.grasps(beam_id, beam.gripper_type)[:max_grasps]
    for n in _rounds(n_gantry, extra_gantry):
        for g in grasps:
            checker = CollisionChecker(cell.model, scene, attached=[attach_tool(gid, gm), attach_beam(beam, gm, g)], allowed=allowed)
            end = flange_for_interface(cell.kin, TB @ inverse(g.beam_in_tool))
            start = translation(-distance * d) @ end
            G = cell.kin.sample_gantry(end, rng, n)
            r = linear_motion(cell.kin, checker, start, d, distance, gantry=G, step=step, label=label)
            if r.ok:
                # the held beam may touch its neighbours at its final pose, but the
                # start (where the free move ends) must be clear with no contact allowed
                hits = _strict_hits(cell, scene, checker.attached, r.q[0])
                if not hits:
                    return Trajectory(r.kind, label, r.joint_names, r.q, r.branch, r.attached, {**r.details, "grasp": g.name, "gripper": gid, "beam": beam_id}, r.checks)
                h = hits[0]
                r = MotionFailure(FailureReason.COLLISION, f"start of the {distance:g} mm approach still in collision: {h}", label, h.robot, h.obstacle)
            worst = _worse(worst, _tagged(r, f"grasp {g.name}"))
    assert worst is not None
    return MotionFailure(worst.reason, f"every grasp failed; most informative: {worst.message}", label, worst.robot_part, worst.obstacle, worst.attempts)


def _rounds(n_gantry: int, extra_gantry: int) -> tuple[int, ...]:
    return (n_gantry, extra_gantry) if extra_gantry > 0 else (n_gantry,)


def _tagged(r: MotionFailure, what: str) -> MotionFailure:
    """``r`` with ``what`` (the grasp or clamp side it was for) in front of its message."""
    return MotionFailure(r.reason, f"{what}: {r.message}", r.label, r.robot_part, r.obstacle, r.attempts)


def _box_corners(T: np.ndarray, extents: np.ndarray) -> np.ndarray:
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    return (signs * extents / 2) @ T[:3, :3].T + T[:3, 3]


def _with(scene: Scene, obstacles: Iterable[SceneObject]) -> Scene:
    for o in obstacles:
        scene = scene.with_object(o)
    return scene


def _clamp_motion(cell, joint_key, rng, *, detach, clamp_id, placement, assembled, other_clamps, distance, step, n_gantry, obstacles, extra_gantry, escape=False, escape_prefer=None) -> MotionResult:
    joint = cell.joint(tuple(joint_key))
    verb = "detach" if detach else "attach"
    label = f"{verb} clamp {joint.earlier}-{joint.later}"
    if not joint.clamp_type:
        return MotionFailure(FailureReason.INVALID, f"joint {joint.earlier}-{joint.later} needs no clamp", label)
    cid = _tool_for_type(cell, joint.clamp_type, clamp_id)
    if cid is None:
        return MotionFailure(FailureReason.INVALID, f"no clamp of type {joint.clamp_type} in the design", label)
    if assembled is None:
        before = cell.earlier_in_order(joint.later)
        assembled = before + ((joint.later,) if detach else ())
    others = dict(other_clamps or {})
    others.pop(cid, None)
    scene = _with(cell.scene(assembled=assembled, clamps=others, on_robot=[cid]), obstacles)
    tm = cell.tool_model(cid)
    placements = (placement,) if placement is not None else cell.clamp_placements(joint)
    # The clamp model fits a finished joint without penetrating its beams, and the
    # retreat leaves both, so no contact is allowed anywhere along the path.
    checker = CollisionChecker(cell.model, scene, attached=[attach_tool(cid, tm)])
    escape = escape and gantry_translation(cell.kin) is not None  # the escape moves the gantry
    prefer = ()
    clear_z = structure_top(cell) + ESCAPE_CLEARANCE if escape else None
    if escape and escape_prefer is not None:
        more = sorted(set(escape_prefer) | set(assembled))
        prefer = (CollisionChecker(cell.model, _with(cell.scene(assembled=more, clamps=others, on_robot=[cid]), obstacles),
                                   attached=[attach_tool(cid, tm)]),)
    worst: MotionFailure | None = None
    for n in _rounds(n_gantry, extra_gantry):
        for pl in placements:
            A = pl.jaw @ tm.attach_in_jaw
            on = flange_for_interface(cell.kin, A)
            retreat = cell.clamp_retreat(pl, tool_model=tm, distance=distance)
            G = cell.kin.sample_gantry(on, rng, n)
            way_out = _way_out(cell.kin, checker, prefer, [d for d, _ in retreat], label, clear_z) if escape else None
            r = polyline_motion(cell.kin, checker, on, retreat, gantry=G, step=step, label=label, accept=way_out)
            if r.ok:
                q = r.q if detach else r.q[::-1].copy()
                free_end = q[-1] if detach else q[0]
                hits = checker.check(free_end)  # the path's checker allows no contact: it is the strict one
                if not hits:
                    legs = [round(float(d), 1) for _, d in retreat]
                    details = {**r.details, "clamp": cid, "side": pl.side, "joint": list(joint.key), "retreat_mm": legs}
                    if escape:  # the escape is the last waypoints of a detach, the first of an attach
                        details["escape_at"] = "end" if detach else "start"
                    return Trajectory(r.kind, label, r.joint_names, q, r.branch, r.attached, details, r.checks)
                h = hits[0]
                r = MotionFailure(FailureReason.COLLISION, f"free end of the clamp's retreat still in collision: {h}", label, h.robot, h.obstacle)
            worst = _worse(worst, _tagged(r, f"side {pl.side:+d}"))
    assert worst is not None
    return MotionFailure(worst.reason, worst.message, label, worst.robot_part, worst.obstacle, worst.attempts)


def _way_out(kin: Kinematics, checker: CollisionChecker, prefer, retreat_dirs, label: str, clear_z: float | None = None) -> Callable[[np.ndarray], MotionResult]:
    """``accept`` for a clamp's retreat: the retreat (on-joint pose first) with :func:`escape_motion` from its
    free end appended, checked like the retreat; the sideways legs go on along the retreat's legs (last
    first), then along world ±x, ±y."""
    dirs = [_horizontal(d) for d in retreat_dirs[::-1]] + list(_SIDEWAYS)

    def accept(Q: np.ndarray) -> MotionResult:
        e = escape_motion(kin, checker, Q[-1], clear_z=clear_z, prefer=prefer, directions=dirs, label=label)
        if not e.ok:
            return MotionFailure(e.reason, f"{_NO_WAY_OUT} of the free end of the clamp's retreat: {e.message}", label, e.robot_part, e.obstacle)
        return Trajectory("linear", label, kin.model.joint_names, np.concatenate([Q, e.q[1:]]), -1, (),
                          {"escape_mm": e.details["escape_mm"], "escape_waypoints": len(e.q) - 1}, e.checks)

    return accept


_SIDEWAYS = tuple(np.array(v, float) for v in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0)))


def _horizontal(d) -> np.ndarray:
    h = np.asarray(d, float).copy()
    h[2] = 0.0
    return h


def approach_way_in(cell: Workcell, strict: CollisionChecker, direction: np.ndarray, label: str,
                    distance: float = 300.0, built: Iterable[str] | None = None) -> Callable[[np.ndarray], MotionResult]:
    """``accept`` for an assembly approach (start first) along ``direction``: its start clear with no contact
    allowed (``strict``), and a way in to it: :func:`escape_motion` from the start, back along the approach
    line, its horizontal part, or world ±x, ±y, then up to safe height over the beams ``built`` when it runs
    (default: the whole design), reversed and put in front of the approach."""
    d = np.asarray(direction, float)
    dirs = [-d, _horizontal(-d), *_SIDEWAYS]
    kin, clear_z = cell.kin, structure_top(cell, built) + ESCAPE_CLEARANCE
    gantry = gantry_translation(kin) is not None  # without a gantry: the strict start only

    def accept(Q: np.ndarray) -> MotionResult:
        hits = strict.check(Q[0]) if strict.colliding(Q[:1])[0] else ()
        if hits:
            h = hits[0]
            return MotionFailure(FailureReason.COLLISION, f"start of the {distance:g} mm approach {_FREE_END}: {h}", label, h.robot, h.obstacle)
        if not gantry:
            return Trajectory("linear", label, kin.model.joint_names, Q, -1, (), {}, 0)
        e = escape_motion(kin, strict, Q[0], clear_z=clear_z, directions=dirs, label=label)
        if not e.ok:
            return MotionFailure(e.reason, f"{_NO_WAY_OUT} of the start of the approach: {e.message}", label, e.robot_part, e.obstacle)
        return Trajectory("linear", label, kin.model.joint_names, np.concatenate([e.q[::-1][:-1], Q]), -1, (),
                          {"escape_mm": e.details["escape_mm"], "escape_waypoints": len(e.q) - 1, "escape_at": "start"}, e.checks)

    return accept


def _strict_hits(cell: Workcell, scene: Scene, attached, q: np.ndarray) -> tuple[Hit, ...]:
    """Every colliding pair at ``q`` with no contact allowed: where a free move starts or ends."""
    return CollisionChecker(cell.model, scene, attached=attached).check(q)


def clamp_attach(
    cell: Workcell,
    joint_key: tuple[str, str],
    rng: np.random.Generator,
    *,
    clamp_id: str | None = None,
    placement: ClampPlacement | None = None,
    assembled: Iterable[str] | None = None,
    other_clamps: Mapping[str, ClampPlacement] | None = None,
    distance: float = 200.0,
    step: float = 25.0,
    n_gantry: int = 12,
    obstacles: Iterable[SceneObject] = (),
    extra_gantry: int = 36,
    escape: bool = False,
    escape_prefer: Iterable[str] | None = None,
) -> MotionResult:
    """Bring a clamp onto a joint's earlier beam: the reverse of :func:`clamp_detach`'s retreat.

    The trajectory ends on the joint; its first waypoint (where the free move
    ends) is checked with no contact allowed. Default scene: the beams before the joint's later beam in the assembly order.
    Both placements are tried (in the order of :meth:`Workcell.clamp_placements`)
    unless ``placement`` is given, ``n_gantry`` gantry samples each; when all
    fail, each once more with ``extra_gantry`` fresh samples (0: no second round).
    With ``escape`` (robots on a gantry), the trajectory starts with the way in: :func:`escape_motion`
    reversed (down from safe height, the gantry alone) to the retreat's free end; a retreat whose free end
    has no such way in is rejected and the next branch or gantry position tried.
    """
    return _clamp_motion(cell, joint_key, rng, detach=False, clamp_id=clamp_id, placement=placement, assembled=tuple(assembled) if assembled is not None else None, other_clamps=other_clamps, distance=distance, step=step, n_gantry=n_gantry, obstacles=obstacles, extra_gantry=extra_gantry, escape=escape, escape_prefer=escape_prefer)


def clamp_detach(
    cell: Workcell,
    joint_key: tuple[str, str],
    rng: np.random.Generator,
    *,
    clamp_id: str | None = None,
    placement: ClampPlacement | None = None,
    assembled: Iterable[str] | None = None,
    other_clamps: Mapping[str, ClampPlacement] | None = None,
    distance: float = 200.0,
    step: float = 25.0,
    n_gantry: int = 12,
    obstacles: Iterable[SceneObject] = (),
    extra_gantry: int = 36,
    escape: bool = False,
    escape_prefer: Iterable[str] | None = None,
) -> MotionResult:
    """Take a clamp off a finished joint: the path of :meth:`Workcell.clamp_retreat`.

    Two straight moves with the gantry still: along the later beam off the
    earlier beam (``distance`` mm or more), then away from the later beam until
    the clamp is below it. The clamp touches neither beam on the way (no
    allowed contacts); the last waypoint, where the free move starts, is
    checked again on its own. Default scene: the beams up to and including the
    joint's later beam. With ``escape`` (robots on a gantry), the trajectory goes on
    from there with :func:`escape_motion` (the gantry alone: sideways if needed, then
    up to safe height above the structure), so a free end boxed in under the structure is never returned;
    ``details["escape_waypoints"]`` counts its waypoints after the retreat's end.
    ``escape_prefer``: beams that may stand when the clamp comes off (e.g. the whole
    design); an escape clear of them too is taken first.
    """
    return _clamp_motion(cell, joint_key, rng, detach=True, clamp_id=clamp_id, placement=placement, assembled=tuple(assembled) if assembled is not None else None, other_clamps=other_clamps, distance=distance, step=step, n_gantry=n_gantry, obstacles=obstacles, extra_gantry=extra_gantry, escape=escape, escape_prefer=escape_prefer)


# ---------------------------------------------------------------------------------------------
# free transit


def transit_motion(
    kin: Kinematics,
    checker: CollisionChecker,
    q_start: np.ndarray,
    q_goal: np.ndarray,
    rng: np.random.Generator,
    *,
    step_rad: float = 0.05,
    step_mm: float = 40.0,
    gantry_margin: float = 1500.0,
    max_iterations: int = 1500,
    smooth_iterations: int = 80,
    label: str = "transit",
) -> MotionResult:
    """Joint-space RRT-Connect between two configurations, then shortcut smoothing."""
    m = kin.model
    q_start, q_goal = np.asarray(q_start, float), np.asarray(q_goal, float)
    pris = m.joint_prismatic
    scale = np.where(pris, 1.0 / step_mm, 1.0 / step_rad)
    lo = m.lower.copy()
    hi = m.upper.copy()
    lo[pris] = np.maximum(lo[pris], np.minimum(q_start, q_goal)[pris] - gantry_margin)
    hi[pris] = np.minimum(hi[pris], np.maximum(q_start, q_goal)[pris] + gantry_margin)
    # revolute joints with more than a turn of travel: sample within a turn of the endpoints
    wide = ~pris & ((hi - lo) > 2 * np.pi)
    mid = (q_start + q_goal) / 2
    lo[wide] = np.maximum(lo[wide], mid[wide] - np.pi)
    hi[wide] = np.minimum(hi[wide], mid[wide] + np.pi)

    def distance_fn(a, b):
        return float(np.max(np.abs((b - a) * scale)))

    def distances_fn(N, b):  # distance_fn from every row of N, vectorised (the same values)
        return np.max(np.abs((b - N) * scale), axis=1)

    def sample_fn():
        return rng.uniform(lo, hi)

    def extend_fn(a, b):
        k = max(1, int(np.ceil(distance_fn(a, b))))
        t = np.linspace(0.0, 1.0, k + 1)[1:, None]
        return list(a[None] + t * (b - a)[None])

    def collision_fn(Q):
        return checker.colliding(Q)

    if not (m.within_limits(q_start) and m.within_limits(q_goal)):
        return MotionFailure(FailureReason.INVALID, "start or goal outside the joint limits", label)
    res = rrt_connect(q_start, q_goal, distance_fn=distance_fn, sample_fn=sample_fn, extend_fn=extend_fn, collision_fn=collision_fn, max_iterations=max_iterations, distances_fn=distances_fn)
    if res.status is not PlanStatus.SOLVED:
        if res.status in (PlanStatus.START_IN_COLLISION, PlanStatus.GOAL_IN_COLLISION):
            q = q_start if res.status is PlanStatus.START_IN_COLLISION else q_goal
            h: tuple[Hit, ...] = checker.check(q)
            first = h[0] if h else None
            return MotionFailure(
                FailureReason.COLLISION,
                f"{res.status.value}: {first}" if first else res.status.value,
                label,
                first.robot if first else None,
                first.obstacle if first else None,
                at="start" if res.status is PlanStatus.START_IN_COLLISION else "goal",
            )
        return MotionFailure(FailureReason.NO_PATH, f"RRT-Connect: {res.status.value} ({res.iterations} iterations)", label, attempts=res.iterations)
    path = shortcut(res.path, extend_fn=extend_fn, collision_fn=collision_fn, rng=rng, iterations=smooth_iterations)
    return Trajectory("transit", label, m.joint_names, np.asarray(path), attached=tuple(a.id for a in checker.attached), details={"iterations": res.iterations}, checks=res.checks)
