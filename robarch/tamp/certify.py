"""Certification: replay a plan geometrically and re-check every motion densely.

For each action with a trajectory the scene is rebuilt as it stands at that
step — beams assembled so far, clamps sitting on joints, tools in storage,
the static cell — and every waypoint of the trajectory, subdivided
``density`` times, is checked against it (self-collision included), with the
contacts the motion may make allowed; the waypoint where the free move joins
it (:attr:`Motion.free_end`) is checked again with none allowed. The
result is either a :class:`Certificate` (every checked pair with its
clearance, the minimum clearance, the number of waypoints) or the first
collision found, which the loop turns into a blocked fact and searches again.

Clearances are lower bounds from the separating-axis test (the largest
separation along any of the 15 box axes, which never exceeds the true
distance), taken at the motion's waypoints over every robot box that may
not touch the object (the dense pass decides collision, the clearance is
reported at the sampled waypoints).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

from robarch.deadline import NO_DEADLINE, Deadline
from robarch.geometry import Attached, CollisionChecker, Scene
from robarch.geometry.collision import allowed_mask, hash_carried, obb_penetration
from robarch.geometry.contacts import certify_motion, clamp_contacts, clearance_checker, gripper_contacts
from robarch.geometry.sweep import SweepBound, effective_clearance
from robarch.pddl.ast import Domain
from robarch.plans import Plan
from robarch.tamp.streams import GeometryStreams, Motion


#: the default clearance (mm) every non-allowed pair keeps along every certified motion (``--clearance``);
#: see docs/geometry.md for why
CLEARANCE_MM = 0.0


@dataclass(frozen=True, slots=True)
class CheckedPair:
    step: int  # 0-based index in the plan
    action: str
    trajectory: str
    object: str
    kind: str  # beam | clamp | tool | env
    clearance_mm: float
    contact_allowed: bool
    #: a designed contact (geometry/contacts.py): certified at the contact tolerance, not at the clearance
    designed_contact: bool = False

    def to_dict(self) -> dict:
        out = {
            "step": self.step,
            "action": self.action,
            "trajectory": self.trajectory,
            "object": self.object,
            "kind": self.kind,
            "free": True,
            "contact_allowed": self.contact_allowed,
            "clearance_mm": round(self.clearance_mm, 1),
        }
        if self.designed_contact:
            out["designed_contact"] = True
        return out


@dataclass(frozen=True, slots=True)
class Certificate:
    pairs: tuple[CheckedPair, ...]
    min_clearance_mm: float | None
    waypoints_checked: int
    density: int
    #: the robot process (:mod:`robarch.geometry.process`), per plan step and one more for the return home:
    #: every motion it computed ({"kind", "q"}); empty when the process was not certified
    process: tuple[tuple[dict, ...], ...] = ()
    process_motions: int = 0
    process_waypoints: int = 0
    #: the clearance every non-allowed pair keeps along every motion (asked for; mm), and the largest
    #: swept-distance bound between consecutive checked points (mm) of the task motions and of the process
    clearance_mm: float = 0.0
    bound_mm: float = 0.0
    process_bound_mm: float = 0.0

    def to_dict(self) -> dict:
        out = {
            "pairs": [p.to_dict() for p in self.pairs],
            "min_clearance_mm": None if self.min_clearance_mm is None else round(self.min_clearance_mm, 1),
            "waypoints_checked": self.waypoints_checked,
            "guarantee": {
                "clearance_mm": self.clearance_mm,
                "bound_mm": round(self.bound_mm, 2),
                "meaning": "every non-allowed pair is at least clearance_mm apart (clearance 0: touching, at most "
                           "the 1 mm contact tolerance of penetration) at every point of every motion, "
                           "interpolated in joint space between its waypoints (checked points at most bound_mm of "
                           "swept displacement apart, densified until the slack covers it); designed contacts (a "
                           "clamp motion's clamp with its joint's beams, the robot's own links with each other) are "
                           "held to the 1 mm contact tolerance instead (docs/geometry.md)",
            },
        }
        if self.process:
            per = _process_motions(self.process)
            got = [m["achieved_mm"] for m in per if m["achieved_mm"] is not None]
            out["process"] = {"certified": True, "motions": self.process_motions, "waypoints": self.process_waypoints,
                              "bound_mm": round(self.process_bound_mm, 2), "clearance_mm": self.clearance_mm,
                              "achieved_min_mm": round(min(got), 1) if got else None, "per_motion": per}
        return out

    def robot_motions(self) -> tuple[list[dict], ...]:
        """JSON-ready robot motions per plan step (the last entry: the return home)."""
        return tuple([_motion_json(m) for m in step] for step in self.process)


def _process_motions(process) -> list[dict]:
    """Per process motion (plan step, index in its step, kind): the clearance asked for, the clearance achieved
    (the smallest distance kept at its waypoints, geometry/contacts.py ``achieved_clearance``; capped at 200 mm),
    the largest bound between checked points and how many points were checked."""
    out = []
    for i, step in enumerate(process):
        for k, m in enumerate(step):
            if m.get("q") is None:
                continue
            a = m.get("achieved")
            out.append({"step": i, "motion": k, "kind": m["kind"], "clearance_mm": m.get("clearance"),
                        "achieved_mm": None if a is None else round(float(a), 1),
                        "bound_mm": round(float(m.get("bound", 0.0)), 2), "checked": int(m.get("checked", len(m["q"])))})
    return out


def _motion_json(m: dict) -> dict:
    q = m.get("q")
    out = {"kind": m["kind"], "q": None if q is None else [[round(float(x), 6) for x in row] for row in np.asarray(q)]}
    if "detail" in m:
        out["detail"] = m["detail"]
    return out


@dataclass(frozen=True, slots=True)
class Collision:
    """A dense check that failed: the motion hits ``key`` (a movable object) or the static cell (``key`` None)."""

    step: int
    trajectory: str | None
    obstacle: str
    robot_part: str
    key: tuple[str, ...] | None
    #: "task": a plan trajectory hits something; "process": a motion of the robot process (pick-up, storage,
    #: retract, free move) was not found — ``trajectory`` the one a repair would replace (None: none would help)
    phase: str = "task"
    message: str = ""


def densify(q: np.ndarray, density: int) -> np.ndarray:
    """``density`` - 1 evenly spaced configurations between consecutive waypoints."""
    if density <= 1 or len(q) < 2:
        return q
    t = np.linspace(0.0, 1.0, density, endpoint=False)[None, :, None]
    seg = q[:-1, None, :] + t * (q[1:] - q[:-1])[:, None, :]
    return np.concatenate([seg.reshape(-1, q.shape[1]), q[-1:]], axis=0)


def _bind(domain: Domain, name: str, args: tuple[str, ...]) -> dict[str, str]:
    a = domain.action(name)
    return {p.name: v for p, v in zip(a.parameters, args)}


def _rename(m: Motion, mapping: dict[str, str]) -> tuple[tuple[Attached, ...], tuple[tuple[str, str], ...]]:
    att = tuple(Attached(mapping.get(a.id, a.id), a.boxes, a.kind) for a in m.attached)
    allowed = tuple((mapping.get(x, x), mapping.get(y, y)) for x, y in m.allowed)
    return att, allowed


def _robot_boxes(model, attached: tuple[Attached, ...], Q: np.ndarray):
    """Parts, half extents and world poses (N, M, 4, 4) of every robot and carried box over ``Q``."""
    ti = model.link_index(model.tool_interface)
    parts = [s.link for s in model.shapes] + [a.id for a in attached for _ in a.boxes]
    links = [s.link_index for s in model.shapes] + [ti for a in attached for _ in a.boxes]
    local = np.asarray([s.local for s in model.shapes] + [b.pose for a in attached for b in a.boxes], float)
    half = np.asarray([s.extents / 2 for s in model.shapes] + [b.extents / 2 for a in attached for b in a.boxes], float)
    T = model.fk(Q)
    return parts, half, T[:, links] @ local[None]


def _pair_inputs(model, attached, Q: np.ndarray, scene: Scene, allowed):
    """What the clearance computations pair up, or None for an empty scene: the robot's box
    parts, half extents and world poses (N, M, 4, 4); each scene box's object, centre,
    rotation and half extents; and the (M, S) mask of allowed (robot part, object) contacts."""
    objs, _, sc, sr, sh = scene.world_arrays()
    if not objs:
        return None
    parts, half, W = _robot_boxes(model, attached, Q)
    mask = allowed_mask(parts, objs, {frozenset(p) for p in allowed})  # (M, S)
    return parts, half, W, list(objs), sc, sr, sh, mask


#: fractions of the way from an object's lowest pair bound to its best gap so far: the pairs below are
#: evaluated in a round of their own, before the rest (fewer pairs in full: 336k → 197k on CantiBoxLeft E06)
CLEARANCE_ROUNDS = (0.1, 0.3)


def _clearance(model, attached, Q: np.ndarray, scene: Scene, allowed) -> dict[str, float]:
    """Lower bound of the clearance to each scene object over the configurations ``Q``
    (robot boxes allowed to touch an object are left out for that object).

    Per object: the smallest separating-axis gap (:func:`obb_penetration`) over every
    (configuration, robot box, object box) pair, clipped at 0. Computed with exact pruning:
    the separation of the robot box's world bounding box along the object box's face
    axis ``i`` bounds the pair's separation along that axis, hence its gap, from below; the pair with the smallest bound gives an upper bound of the
    object's minimum, and only pairs whose bound is below it are evaluated in full.
    The pairs are evaluated in rounds, lowest bounds first (:data:`CLEARANCE_ROUNDS`), so that
    the bar drops before most pairs are looked at. The values are those of evaluating every
    pair (:func:`_clearance_reference`).
    """
    boxes = _pair_inputs(model, attached, Q, scene, allowed)
    if boxes is None:
        return {}
    parts, half, W, objs, sc, sr, sh, mask = boxes
    pos: dict[str, int] = {}
    obj_of = np.array([pos.setdefault(o, len(pos)) for o in objs])
    uniq = list(pos)
    N, M = W.shape[:2]
    S = len(objs)
    Wf = W.reshape(-1, 4, 4)  # pair index k = n * M + m
    c = Wf[:, :3, 3]
    haw = np.einsum("kij,kj->ki", np.abs(Wf[:, :3, :3]), np.tile(half, (N, 1)))  # world AABB half extents (N*M, 3)
    # along each object box axis (column i * S + s: axis i of box s): the robot box centre's offset, less the
    # object box's half extent and the robot box AABB's half extent along that axis; the largest over i bounds the gap
    axes = sr.transpose(1, 2, 0).reshape(3, 3 * S)
    t = c @ axes - np.einsum("sj,sji->is", sc, sr).reshape(1, -1)  # (N*M, 3S)
    sep = np.abs(t) - haw @ np.abs(axes) - sh.T.reshape(1, -1)
    lb = np.ascontiguousarray(sep.reshape(N * M, 3, S).max(axis=1).T)  # (S, N*M)
    lb[np.tile(mask.T, (1, N))] = np.inf  # allowed contacts: not a pair
    hm = np.tile(half, (N, 1))

    def gaps(si, ki):
        return -obb_penetration(c[ki], Wf[ki, :3, :3], hm[ki], sc[si], sr[si], sh[si])

    # per object: the pair with the smallest bound, evaluated in full, bounds its minimum from above
    U = len(uniq)
    lb_box = lb.min(axis=1)  # (S,)
    k_box = lb.argmin(axis=1)
    live = np.isfinite(lb_box)
    first = np.full(U, -1)
    ls = np.flatnonzero(live)  # per object, its live box of the smallest bound (the first of equal ones)
    ls = ls[np.lexsort((ls, lb_box[ls], obj_of[ls]))]
    if ls.size:
        lead = np.r_[True, obj_of[ls][1:] != obj_of[ls][:-1]]
        first[obj_of[ls][lead]] = ls[lead]
    has = first >= 0
    best = np.full(U, np.inf)
    fs = first[has]
    best[has] = gaps(fs, k_box[fs])
    low = np.zeros(U)  # per object, the smallest bound (objects without pairs have no candidates)
    low[has] = lb_box[fs]
    si, ki = np.nonzero(lb < best[obj_of][:, None])
    bound, ou = lb[si, ki], obj_of[si]
    # the pairs whose bounds are lowest first (per object, below CLEARANCE_ROUNDS of the way from its lowest
    # bound to its best gap so far): their gaps lower the bar, and the pairs left with a bound above it drop out
    for f in CLEARANCE_ROUNDS:
        now = bound < (low + f * (best - low))[ou]
        if now.any():
            np.minimum.at(best, ou[now], gaps(si[now], ki[now]))
        rest = ~now & (bound < best[ou])
        si, ki, bound, ou = si[rest], ki[rest], bound[rest], ou[rest]
    if si.size:
        np.minimum.at(best, ou, gaps(si, ki))
    return {o: max(float(best[u]), 0.0) for u, o in enumerate(uniq) if has[u]}


def _clearance_memo(geo: GeometryStreams, name: str, attached, Q: np.ndarray, scene: Scene, allowed) -> dict[str, float]:
    """:func:`_clearance`, remembered on ``geo`` by everything it depends on (the motion's joint path, the
    carried objects' boxes, the allowed pairs and the scene's boxes): the loop certifies the first plan and
    each better one, which share most motions in the same scenes."""
    h = hashlib.blake2b(digest_size=20)
    h.update(np.ascontiguousarray(Q, dtype=float).tobytes())
    h.update(repr(np.shape(Q)).encode())
    hash_carried(h, attached, allowed)
    key = (name, h.digest(), scene.digest())
    memo = geo.clearance_memo
    hit = memo.get(key)
    if hit is None:
        hit = memo[key] = _clearance(geo.cell.model, attached, Q, scene, allowed)
    return dict(hit)


def _clearance_reference(model, attached, Q: np.ndarray, scene: Scene, allowed) -> dict[str, float]:
    """Every pair over all 15 axes (the definition :func:`_clearance` computes faster; kept for tests)."""
    boxes = _pair_inputs(model, attached, Q, scene, allowed)
    if boxes is None:
        return {}
    parts, half, W, objs, sc, sr, sh, mask = boxes
    S, (N, M) = len(objs), W.shape[:2]
    ii = np.arange(N * M).repeat(S)
    jj = np.tile(np.arange(S), N * M)
    Wf = W.reshape(-1, 4, 4)
    pen = obb_penetration(Wf[ii, :3, 3], Wf[ii, :3, :3], np.tile(half, (N, 1))[ii], sc[jj], sr[jj], sh[jj]).reshape(N, M, S)
    pen = np.where(mask[None], -np.inf, pen).max(axis=(0, 1))  # (S,)
    out: dict[str, float] = {}
    for k, o in enumerate(objs):
        if np.isfinite(pen[k]):
            out[o] = min(out.get(o, np.inf), max(float(-pen[k]), 0.0))
    return out


@dataclass(frozen=True, slots=True, eq=False)
class Step:
    """One plan action with a motion, and the scene it runs in."""

    index: int
    action: str
    motion: Motion
    scene: Scene
    attached: tuple[Attached, ...]
    allowed: tuple[tuple[str, str], ...]
    assembled: tuple[str, ...]
    clamps: tuple[tuple[str, str], ...]


def replay(geo: GeometryStreams, domain: Domain, plan: Plan):
    """Yield a :class:`Step` for every action of ``plan`` that has a motion, in order."""
    cell = geo.cell
    assembled: list[str] = []
    clamp_on: dict[tuple[str, str], str] = {}  # joint -> clamp id
    on_robot: str | None = None
    for i, a in enumerate(plan.actions):
        bound = _bind(domain, a.name, a.args)
        b = {k: geo.did(v) for k, v in bound.items()}
        traj = bound.get("?traj")
        if a.name.startswith("detach_clamp"):
            clamp_on.pop((b["?beam1"], b["?beam2"]), None)
        if traj is not None and traj in geo.motions:
            m = geo.motions[traj]
            mapping = {}
            for att in m.attached:
                actual = b.get("?clamp") or b.get("?gripper")
                if att.kind == "tool" and actual:
                    mapping[att.id] = actual
            att, allowed = _rename(m, mapping)
            carried = [*(clamp_on.values()), *([on_robot] if on_robot else []), *mapping.values()]
            scene = cell.scene(assembled=list(assembled), clamps={}, on_robot=carried)
            for joint in clamp_on:
                scene = scene.with_object(geo.obstacle(joint))
            yield Step(i, str(a), m, scene, att, allowed, tuple(assembled), tuple(clamp_on))
        if a.name.startswith("assemble_beam"):
            assembled.append(b["?beam"])
        elif a.name.startswith("attach_clamp"):
            clamp_on[(b["?beam1"], b["?beam2"])] = b["?clamp"]
            on_robot = None
        elif a.name.startswith("detach_clamp"):
            on_robot = b["?clamp"]
        elif a.name.startswith("pick_"):
            on_robot = b.get("?gripper") or b.get("?clamp")
        elif a.name.startswith("place_"):
            on_robot = None


def _contacts(st: Step, design) -> tuple[tuple[str, str], ...]:
    """The designed contacts of a step's motion (geometry/contacts.py): a clamp motion's clamp with its joint's
    beams (and the platform a joint beam rests on); an approach's gripper with the platform its beam rests on."""
    m = st.motion
    tool = next((a.id for a in st.attached if a.kind == "tool"), None)
    if tool is None:
        return ()
    if m.joint is not None and m.kind in ("attach", "detach"):
        return clamp_contacts(tool, m.joint, design)
    if m.beam is not None and m.kind == "assemble":
        return gripper_contacts(tool, m.beam, design)
    return ()


def plan_trajectories(geo: GeometryStreams, domain: Domain, plan: Plan) -> list[dict | None]:
    """Per plan action, its motion's trajectory as the plan document holds it (``Trajectory.to_dict()``), or None."""
    out: list[dict | None] = []
    for a in plan.actions:
        traj = _bind(domain, a.name, a.args).get("?traj")
        m = geo.motions.get(traj) if traj is not None else None
        out.append(m.trajectory.to_dict() if m is not None else None)
    return out


def certify_process(geo: GeometryStreams, domain: Domain, plan: Plan, *, seed: int = 0, clearance_mm: float = 0.0,
                    deadline: Deadline | None = None, memo=None):
    """The robot process of ``plan`` (:func:`robarch.geometry.process.run_process`: pick-ups, tool storage,
    retracts and free moves, each checked in its step's scene), from the plan's trajectories as the plan
    document stores them; the :class:`~robarch.geometry.process.RobotProcess`, or a :class:`Collision`
    (phase "process") naming the step and what was not found. Past ``deadline`` (checked before each plan
    step) it raises :class:`robarch.deadline.TimeLimitReached`. ``memo``: a
    :class:`~robarch.geometry.process.ProcessMemo` of earlier plans on these motions (same result)."""
    from robarch.geometry.process import ProcessError, ProcessOptions, run_process
    from robarch.geometry.transit import TransitOptions

    try:
        opt = ProcessOptions(seed=seed, clearance=clearance_mm, transit=TransitOptions(clearance=clearance_mm),
                             deadline=deadline or NO_DEADLINE)
        return run_process(geo.cell, plan.actions, plan_trajectories(geo, domain, plan), options=opt,
                           pickups=geo.pickups, storage=geo.storage, memo=memo)
    except ProcessError as exc:
        f = exc.failure
        key = None
        if f is not None and f.obstacle:
            key = exc.keys.get(f.obstacle)
        return Collision(exc.step, geo.pddl(exc.trajectory) if exc.trajectory else None, (f.obstacle if f else None) or "?",
                         (f.robot_part if f else None) or "?", key, "process", str(exc))


def certify(geo: GeometryStreams, domain: Domain, plan: Plan, *, density: int = 5, clearance: bool = True,
            process: bool | None = None, clearance_mm: float | None = None, process_of: Certificate | None = None,
            deadline: Deadline | None = None, process_memo=None) -> Certificate | Collision:
    """Replay ``plan`` on the geometry; a :class:`Certificate`, or the first :class:`Collision`.

    ``clearance=False`` decides collision only (the same dense check) and leaves the
    pairs and clearances out of the certificate: the loop uses it for candidate plans
    and computes the full certificate once for the plan it returns. ``process`` (default:
    as ``clearance``) also computes and checks the robot process (:func:`certify_process`)
    and keeps its motions in the certificate, which the plan document then carries.
    ``process_of``: a certificate of the same plan at the same clearance whose process was
    computed (the loop's candidate check): its process is taken, not computed again (the
    process is deterministic: same plan, seed and clearance, same motions). ``deadline``
    bounds the process (:func:`certify_process`), ``process_memo`` shares its steps between plans.
    """
    if process is None:
        process = clearance
    c_mm = getattr(geo, "clearance", CLEARANCE_MM) if clearance_mm is None else float(clearance_mm)
    bound = 0.0
    cell = geo.cell
    pairs: list[CheckedPair] = []
    waypoints = 0
    min_clear: float | None = None
    for st in replay(geo, domain, plan):
        m = st.motion
        Q = m.trajectory.q
        # the same motion in the same scene (same objects in the same states) was certified before
        key = (m.name, c_mm, tuple(a.id for a in st.attached), tuple(sorted(o.id for o in st.scene.objects)))
        hits: tuple = ()
        failed = False
        if key in geo.dense_free:
            n_checked, b_max = geo.dense_free[key]
        else:
            # every point of the joint-space motion, not only its waypoints (geometry/sweep.py): each
            # non-allowed pair at least c_mm apart, the bound between checked points below the slack
            checker = CollisionChecker(cell.model, st.scene, attached=st.attached, allowed=st.allowed)
            pc = certify_motion(checker, SweepBound(cell.model, st.attached), Q, clearance=c_mm, contacts=_contacts(st, cell.design))
            n_checked, b_max = pc.waypoints, pc.bound
            geo.counters.waypoint_checks += pc.waypoints
            if not pc.ok:
                failed = True
                hits = (pc.hit,) if pc.hit is not None else ()
            elif st.allowed:  # the waypoint where the free move joins: no contact allowed
                geo.counters.waypoint_checks += 1
                strict = CollisionChecker(cell.model, st.scene, attached=st.attached)
                if c_mm > 0:  # the robot's own links are designed contacts, held to the tolerance along the path above
                    strict = clearance_checker(strict)
                ce = effective_clearance(c_mm)
                e, h = strict.exact_slack(m.free_end_q, clearance=ce, cap=1.0) if strict.slack(
                    m.free_end_q[None], clearance=ce, cap=1.0)[0] < 0 else (1.0, None)
                if e < 0:
                    failed, hits = True, (h,) if h is not None else ()
            if not failed:
                geo.dense_free[key] = (n_checked, b_max)
        if failed:
            h = hits[0] if hits else None
            key: tuple[str, ...] | None = None
            if h is not None and not h.self_collision:
                if h.obstacle in st.assembled:
                    key = (h.obstacle,)
                else:
                    key = next((j for j in st.clamps if geo.clamp_obstacle_id(j) == h.obstacle), None)
            return Collision(st.index, m.name, h.obstacle if h else "?", h.robot if h else "?", key)
        waypoints += n_checked
        bound = max(bound, b_max)
        if not clearance:
            continue
        contacts = _contacts(st, cell.design)
        # every robot part that may not touch an object, the designed contacts left out (listed on their own below)
        clear = _clearance_memo(geo, m.name, st.attached, m.trajectory.q, st.scene, st.allowed + contacts)
        allowed_objs = {x for p in st.allowed for x in p}
        for o in st.scene.objects:
            if o.id not in clear:
                continue
            kind = "beam" if o.kind == "beam" else ("clamp" if o.state == "at_joint" else ("tool" if o.kind == "tool" else "env"))
            pairs.append(CheckedPair(st.index, st.action, m.name, o.id, kind, clear[o.id], o.id in allowed_objs))
            if o.id not in allowed_objs:  # contacts a motion may make are listed, not counted
                min_clear = clear[o.id] if min_clear is None else min(min_clear, clear[o.id])
        if contacts:  # the designed contacts alone (the carried part with each object): certified at the contact tolerance
            named = {x for p in contacts for x in p}
            others = [(s.link, o) for s in cell.model.shapes for o in named] + [
                (a.id, o) for a in st.attached for o in named if (a.id, o) not in contacts]
            touch = _clearance_memo(geo, m.name, st.attached, m.trajectory.q,
                                    Scene(tuple(o for o in st.scene.objects if o.id in named)), st.allowed + tuple(others))
            for o in st.scene.objects:
                if o.id in touch:
                    pairs.append(CheckedPair(st.index, st.action, m.name, o.id, "beam" if o.kind == "beam" else o.kind,
                                             touch[o.id], False, True))
    if not process:
        return Certificate(tuple(pairs), min_clear, waypoints, density, clearance_mm=c_mm, bound_mm=bound)
    if process_of is not None and process_of.process and process_of.clearance_mm == c_mm:
        return Certificate(tuple(pairs), min_clear, waypoints, density, process_of.process, process_of.process_motions,
                           process_of.process_waypoints, c_mm, bound, process_of.process_bound_mm)
    proc = certify_process(geo, domain, plan, clearance_mm=c_mm, deadline=deadline, memo=process_memo)
    if isinstance(proc, Collision):
        return proc
    record = tuple(tuple(step) for step in proc.record)
    motions = [m for step in record for m in step if m.get("q") is not None]
    return Certificate(tuple(pairs), min_clear, waypoints, density, record, len(motions),
                       sum(int(m.get("checked", len(m["q"]))) for m in motions), c_mm, bound,
                       max((float(m.get("bound", 0.0)) for m in motions), default=0.0))
