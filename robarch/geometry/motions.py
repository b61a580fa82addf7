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
from collections import Counter
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from robarch.geometry.collision import Attached, CollisionChecker, Hit, attach_beam, attach_tool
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

    ok = False

    def __str__(self) -> str:
        return f"{self.label}: {self.reason.value}: {self.message}" if self.label else f"{self.reason.value}: {self.message}"


MotionResult = Trajectory | MotionFailure
_RANK = {FailureReason.INVALID: 0, FailureReason.UNREACHABLE: 1, FailureReason.IK_LIMITS: 2, FailureReason.COLLISION: 3, FailureReason.NO_PATH: 3}


def _interface_in_flange(kin: Kinematics) -> np.ndarray:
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
) -> MotionResult:
    """Move the flange in a straight line ``distance`` mm along ``direction`` from ``start_flange``.

    ``gantry`` (K, G) are gantry positions to try in order (the gantry stays
    still during the segment); for each, all eight IK branches are tried. The
    first continuous, in-limits, collision-free branch wins.
    """
    return polyline_motion(kin, checker, start_flange, ((direction, distance),), gantry=gantry, step=step, max_joint_step=max_joint_step, label=label)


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
) -> MotionResult:
    """Like :func:`linear_motion` through consecutive straight ``segments`` ``(direction, mm)``.

    One gantry position and one IK branch for the whole path (no branch flip at
    a corner); the result's kind is ``linear``.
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
    ends_reachable = 0
    continuous = 0
    hits: Counter = Counter()
    first_hit_at: dict = {}
    checks = 0
    for k in range(K):
        for b in range(8):
            if not (ok[k, 0, b] and ok[k, -1, b]):
                continue
            ends_reachable += 1
            if not ok[k, :, b].all():
                continue
            path = q6[k, :, b].copy()
            good = True
            for i in range(1, n):
                path[i] = nearest_equivalent(path[i], path[i - 1], lo, hi)
                if np.max(np.abs(path[i] - path[i - 1])) > max_joint_step:
                    good = False
                    break
            if not good or not np.all((path >= lo - 1e-9) & (path <= hi + 1e-9)):
                continue
            continuous += 1
            Q = kin.full_q(G[k], path)
            checks += n
            c = checker.colliding(Q)
            if not c.any():
                return Trajectory("linear", label, kin.model.joint_names, Q, b, tuple(a.id for a in checker.attached), {"gantry": G[k].copy()}, checks)
            i = int(np.flatnonzero(c)[0])
            for h in checker.check(Q[i])[:1]:
                key = (h.robot, h.obstacle, h.self_collision)
                hits[key] += 1
                first_hit_at.setdefault(key, i / (n - 1))
    tried = f"{K} gantry positions × 8 branches"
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
    rb, ra = (_RANK[b.reason], _FREE_END in b.message), (_RANK[a.reason], _FREE_END in a.message)
    return b if rb > ra else a


_FREE_END = "still in collision"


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


def _clamp_motion(cell, joint_key, rng, *, detach, clamp_id, placement, assembled, other_clamps, distance, step, n_gantry, obstacles, extra_gantry) -> MotionResult:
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
    worst: MotionFailure | None = None
    for n in _rounds(n_gantry, extra_gantry):
        for pl in placements:
            A = pl.jaw @ tm.attach_in_jaw
            on = flange_for_interface(cell.kin, A)
            retreat = cell.clamp_retreat(pl, tool_model=tm, distance=distance)
            G = cell.kin.sample_gantry(on, rng, n)
            r = polyline_motion(cell.kin, checker, on, retreat, gantry=G, step=step, label=label)
            if r.ok:
                q = r.q if detach else r.q[::-1].copy()
                free_end = q[-1] if detach else q[0]
                hits = _strict_hits(cell, scene, [attach_tool(cid, tm)], free_end)
                if not hits:
                    legs = [round(float(d), 1) for _, d in retreat]
                    details = {**r.details, "clamp": cid, "side": pl.side, "joint": list(joint.key), "retreat_mm": legs}
                    return Trajectory(r.kind, label, r.joint_names, q, r.branch, r.attached, details, r.checks)
                h = hits[0]
                r = MotionFailure(FailureReason.COLLISION, f"free end of the clamp's retreat still in collision: {h}", label, h.robot, h.obstacle)
            worst = _worse(worst, _tagged(r, f"side {pl.side:+d}"))
    assert worst is not None
    return MotionFailure(worst.reason, worst.message, label, worst.robot_part, worst.obstacle, worst.attempts)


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
) -> MotionResult:
    """Bring a clamp onto a joint's earlier beam: the reverse of :func:`clamp_detach`'s retreat.

    The trajectory ends on the joint; its first waypoint (where the free move
    ends) is checked with no contact allowed. Default scene: the beams before the joint's later beam in the assembly order.
    Both placements are tried (in the order of :meth:`Workcell.clamp_placements`)
    unless ``placement`` is given, ``n_gantry`` gantry samples each; when all
    fail, each once more with ``extra_gantry`` fresh samples (0: no second round).
    """
    return _clamp_motion(cell, joint_key, rng, detach=False, clamp_id=clamp_id, placement=placement, assembled=tuple(assembled) if assembled is not None else None, other_clamps=other_clamps, distance=distance, step=step, n_gantry=n_gantry, obstacles=obstacles, extra_gantry=extra_gantry)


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
) -> MotionResult:
    """Take a clamp off a finished joint: the path of :meth:`Workcell.clamp_retreat`.

    Two straight moves with the gantry still: along the later beam off the
    earlier beam (``distance`` mm or more), then away from the later beam until
    the clamp is below it. The clamp touches neither beam on the way (no
    allowed contacts); the last waypoint, where the free move starts, is
    checked again on its own. Default scene: the beams up to and including the
    joint's later beam.
    """
    return _clamp_motion(cell, joint_key, rng, detach=True, clamp_id=clamp_id, placement=placement, assembled=tuple(assembled) if assembled is not None else None, other_clamps=other_clamps, distance=distance, step=step, n_gantry=n_gantry, obstacles=obstacles, extra_gantry=extra_gantry)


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
    res = rrt_connect(q_start, q_goal, distance_fn=distance_fn, sample_fn=sample_fn, extend_fn=extend_fn, collision_fn=collision_fn, max_iterations=max_iterations)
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
            )
        return MotionFailure(FailureReason.NO_PATH, f"RRT-Connect: {res.status.value} ({res.iterations} iterations)", label, attempts=res.iterations)
    path = shortcut(res.path, extend_fn=extend_fn, collision_fn=collision_fn, rng=rng, iterations=smooth_iterations)
    return Trajectory("transit", label, m.joint_names, np.asarray(path), attached=tuple(a.id for a in checker.attached), details={"iterations": res.iterations}, checks=res.checks)
