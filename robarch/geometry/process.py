"""The robot process of a plan: every motion the robot makes, computed and checked in order.

Each plan action becomes the robot actions of the real process (see the
reference process log of the case study): tool pick and place at the rack,
beam pick-up at the station, the beam's placement (with clamps: advance into
the jaws, jaws touch, robot and clamps move together), clamp placement on and
removal from joints, the retract after letting go, operator steps, and the
free moves joining one motion to the next
(:class:`~robarch.geometry.transit.TransitPlanner`). Task motions come from
the plan's certified trajectories when it has them (else they are computed
here); everything else is computed here, each segment checked in the scene of
its plan step (beams assembled so far, clamps on joints, tools in storage, the
tool and beam on the robot).

:class:`RobotProcess` tracks the construction state and refuses a plan that
does not fit it, raising :class:`ProcessError` (the plan step, a message, the
:class:`~robarch.geometry.motions.MotionFailure` if a motion was not found, and
the plan trajectory a repair would replace). What it computes is kept in
:attr:`RobotProcess.record` (per plan step, each motion's kind and waypoints);
given such a record (``recorded=``), it replays it instead of computing, so the
exporter formats exactly the motions ``plan`` certified.

Vocabulary: plan actions are the paper's Table 2 actions (E01–E06 domains);
movements are neutral values (:class:`ProcessMove`, :class:`Signal`) that the
exporter turns into robot-program movements.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from robarch.deadline import NO_DEADLINE, Deadline
from robarch.errors import Problem, RobarchError
from robarch.geometry.collision import CollisionChecker, attach_beam, attach_tool
from robarch.geometry.motions import (
    MotionFailure, MotionResult, assembly_approach, clamp_attach, clamp_detach, flange_for_interface, linear_motion,
    polyline_waypoints,
)
from robarch.geometry.contacts import achieved_clearance, certify_motion, gripper_contacts
from robarch.geometry.sweep import SweepBound
from robarch.geometry.transforms import frame_matrix, inverse, pose, rot_x, translation
from robarch.geometry.transit import TransitOptions, TransitPlanner

#: timber density for the workpiece mass (kg/m³, glulam GL24h)
TIMBER_DENSITY = 460.0
#: distances of the linear segments (mm)
STORAGE_DISTANCE = 200.0
PICKUP_DISTANCE = 200.0
#: the last part of a clamped or screwed beam's approach is the synchronous move (mm)
SYNC_DISTANCE = 100.0
#: waits (s) after outputs without a feedback input
GRIPPER_WAIT = 1.0
#: a retract cut short where it would bring the robot into what it just released keeps at least this (mm)
MIN_RETRACT = 50.0

ASSEMBLE = ("assemble_beam", "assemble_beam_by_clamping_method", "assemble_beam_by_screwing_method",
            "assemble_beam_by_ground_connection")
#: the kinds of motion a process computes (what a record holds)
RECORD_KINDS = ("free", "storage", "pickup", "retract", "up", "task")


@dataclass(frozen=True, slots=True)
class ProcessOptions:
    seed: int = 0
    n_gantry: int = 12
    return_home: bool = True
    #: clamp detaches computed here (plans without trajectories) get the geometry's way out, as the TAMP streams'
    escape: bool = True
    transit: TransitOptions = field(default_factory=TransitOptions)
    #: every motion the process computes keeps each non-allowed pair this far apart (mm) along the whole
    #: motion (geometry/sweep.py); the free moves take theirs from ``transit.clearance`` (set alike by callers)
    clearance: float = 0.0
    #: checked before each plan step: past it, :class:`robarch.deadline.TimeLimitReached` (the TAMP loop's --timeout)
    deadline: Deadline = NO_DEADLINE


@dataclass(frozen=True, slots=True)
class Signal:
    """One I/O step: ``set`` an output, ``wait_input`` for an input value, or ``wait_time`` seconds."""

    kind: str  # set | wait_input | wait_time
    signal: str = ""
    value: float = 0.0


@dataclass(frozen=True, slots=True, eq=False)
class ProcessMove:
    """A motion (``q`` waypoints, a speed class) or a step (I/O, payload, operator prompt)."""

    kind: str
    tag: str
    q: np.ndarray | None = None
    speed: str = ""
    io: tuple[Signal, ...] = ()
    io_after: tuple[Signal, ...] = ()
    prompt: str = ""
    attached: tuple[str, ...] = ()
    payload_kg: float | None = None


@dataclass(frozen=True, slots=True, eq=False)
class ProcessAction:
    """One robot action (the process log's vocabulary) of plan step ``plan_index``."""

    name: str
    tag: str
    plan_index: int
    plan_action: str
    movements: tuple[ProcessMove, ...]


class ProcessError(RobarchError):
    """The plan does not fit the construction state, or a motion of its process was not found.

    ``step`` is the 0-based plan step (the number of actions for the return home), ``failure``
    the motion failure (None for a plan that does not fit), ``trajectory`` the plan trajectory
    object a repair would replace (None: none would help, e.g. a tool's storage)."""

    def __init__(self, step: int, where: str, message: str, *, failure: MotionFailure | None = None,
                 trajectory: str | None = None, held: tuple[str, ...] = (), keys: Mapping | None = None) -> None:
        self.step = step
        #: movable obstacles at the time: scene object id -> (beam,) assembled or (earlier, later) a clamp's joint
        self.keys = dict(keys or {})
        self.where = where
        self.message = message
        self.failure = failure
        self.trajectory = trajectory
        self.held = held
        self.problems = (Problem(where, message),)
        super().__init__(f"{where}: {message}")


def tc_lock(locked: bool) -> tuple[Signal, ...]:
    v = 1.0 if locked else 0.0
    return (Signal("set", "doTCLock", v), Signal("wait_input", "diTCLocked", v))


def tool_gripper(close: bool) -> tuple[Signal, ...]:
    return (Signal("set", "doGripper", 1.0 if close else 0.0), Signal("wait_time", "", GRIPPER_WAIT))


def clamp_signal(clamp: str, what: str) -> str:
    return f"doCl_{clamp}_{what}"


def clamp_done(clamp: str) -> str:
    return f"diCl_{clamp}_Done"


# ---------------------------------------------------------------------------------------------
# station segments (also used by the TAMP streams, so that plan and export agree)


def _linear_end(kin, checker, on_flange: np.ndarray, direction: np.ndarray, distance: float, rng, n_gantry: int,
                what: str) -> MotionResult:
    """A linear segment ending at ``on_flange``, arriving along ``direction``."""
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    start = translation(-distance * d) @ on_flange
    G = kin.sample_gantry(on_flange, rng, n_gantry)
    return linear_motion(kin, checker, start, d, distance, gantry=G, label=what)


def storage_frame(cell, tool_id: str) -> np.ndarray:
    """The docked pose of ``tool_id``'s attachment frame (its storage frame, z down into the rack)."""
    return frame_matrix(cell.tool(tool_id).storage)


def storage_segment(cell, tool_id: str, rng: np.random.Generator, checker: CollisionChecker, *, n_gantry: int = 12) -> MotionResult:
    """The :data:`STORAGE_DISTANCE` mm segment from the storage approach frame to the docked pose of
    ``tool_id`` (``checker`` carries the tool)."""
    S = storage_frame(cell, tool_id)
    return _linear_end(cell.kin, checker, flange_for_interface(cell.kin, S), S[:3, 2], STORAGE_DISTANCE, rng, n_gantry,
                       f"storage of {tool_id}")


def pickup_poses(design, beam_id: str, grasp) -> list[np.ndarray]:
    """Pickup poses of the beam (box centre) at the station, the grasped face up first."""
    F = frame_matrix(design.pickup_station)
    faces = {"+z": (0, 0, 1), "-z": (0, 0, -1), "+y": (0, 1, 0), "-y": (0, -1, 0)}
    n = np.asarray(faces[grasp.face], dtype=float)
    cands = [F @ pose(rot_x(k * np.pi / 2)) for k in range(4)]
    return sorted(cands, key=lambda P: -round(float((P[:3, :3] @ n)[2]), 6))


def pickup_interfaces(design, beam_id: str, grasp) -> list[np.ndarray]:
    """The tool-interface poses that grip ``beam_id`` with ``grasp`` at the station, one per pickup pose."""
    return [P @ inverse(grasp.beam_in_tool) for P in pickup_poses(design, beam_id, grasp)]


def pickup_segment(cell, beam_id: str, grasp, rng: np.random.Generator, checker: CollisionChecker, *,
                   n_gantry: int = 12) -> MotionResult:
    """The :data:`PICKUP_DISTANCE` mm segment down onto ``beam_id`` lying at the pickup station and
    gripped with ``grasp`` (``checker`` carries the gripper and the beam, which may touch the
    pickup table): the first pickup pose (:func:`pickup_poses`) that works, else the last failure."""
    last: MotionResult | None = None
    for I in pickup_interfaces(cell.design, beam_id, grasp):
        r = _linear_end(cell.kin, checker, flange_for_interface(cell.kin, I), I[:3, 2], PICKUP_DISTANCE, rng, n_gantry,
                        f"pick up {beam_id}")
        if r.ok:
            return r
        last = r
    assert last is not None
    return last


@dataclass(frozen=True, slots=True)
class _StepState:
    """The process after one plan step: the construction state, the generator's state, and what the step made."""

    assembled: tuple[str, ...]
    clamps: tuple
    tool: str | None
    held: str | None
    grasp: object
    q: np.ndarray | None
    q_dir: np.ndarray | None
    home: np.ndarray | None
    goal_from: str
    q_from: str
    q_traj: str
    goal_traj: str
    rng: dict
    actions: tuple[ProcessAction, ...]
    record: tuple[dict, ...]


class ProcessMemo:
    """The robot process's state after each plan step, for later runs of plans that begin with the same steps.

    The TAMP loop certifies the process of every plan it keeps, and its candidates share long prefixes with
    the plans before them (an improvement reorders part of a plan; a candidate rejected at step k is followed
    by one with the same first k steps). A run that finds its first steps here starts from the state after
    the longest such prefix — construction state, configuration and the generator's state — and computes
    only the rest, with the same result as a run from the start (every motion is a function of that state,
    the step and the geometry). Steps are named by action and arguments, so one memo serves the plans of
    one set of motions (one :class:`~robarch.tamp.streams.GeometryStreams`: a trajectory's name is its
    motion) and one set of options; it is a trie of plan steps."""

    def __init__(self) -> None:
        self._roots: dict = {}
        #: plan steps taken from the memo, and computed, over all runs
        self.resumed = 0
        self.computed = 0

    def root(self, options: ProcessOptions) -> dict:
        return self._roots.setdefault(replace(options, deadline=NO_DEADLINE), {})


class RobotProcess:
    """Builds the robot actions of one plan; holds the construction state while it goes."""

    def __init__(self, cell, actions: Sequence, trajectories: Sequence[Mapping | None] = (), *,
                 options: ProcessOptions | None = None, recorded: Sequence[Sequence[Mapping]] | None = None,
                 pickups: Mapping | None = None, storage: Mapping | None = None) -> None:
        options = options or ProcessOptions()
        self.cell = cell
        self.design = cell.design
        self.kin = cell.kin
        self.model = cell.model
        self.opt = options
        self.rng = np.random.default_rng(options.seed)
        self.plan_actions = tuple(actions)
        self.trajectories = tuple(trajectories) + (None,) * (len(self.plan_actions) - len(trajectories))
        self.transit = TransitPlanner(self.kin, self.rng, options.transit)
        #: recorded motions to replay (one list per plan step, the return home last); None: compute them
        self.recorded = recorded
        self._cursor: dict[int, int] = {}
        #: what this run computed, in the same layout (what `recorded` replays): one list per plan step, the
        #: return home at the end of the last step's
        self.record: list[list[dict]] = [[] for _ in range(max(1, len(self.plan_actions)))]
        self._rec = 0  # the record entry the current step's motions go to
        #: motions found before (the TAMP streams): pick-up segments by (beam, grasp), storage segments by tool
        self.pickups = dict(pickups or {})
        self.storage = dict(storage or {})
        self.ti = self.model.link_index(self.model.tool_interface)
        self.beam_ids = {b.id.lower(): b.id for b in self.design.beams}
        self.tool_ids = {t.id.lower(): t.id for t in self.design.tools}
        # construction state
        self.assembled: list[str] = []
        self.clamps: dict = {}  # clamp id -> ClampPlacement
        self.tool: str | None = None
        self.held: str | None = None
        self.grasp = None
        self.q: np.ndarray | None = None
        self.goal_from = ""  # what starts at the goal of the next free move
        self.q_from = ""  # what ended at self.q (named in free-move failures)
        self.q_dir: np.ndarray | None = None  # unit direction (world) the tool interface moved in at the end of the last motion
        self.home: np.ndarray | None = None
        # output
        self.actions: list[ProcessAction] = []
        self.pending: list[tuple[str, str, list[ProcessMove]]] = []  # name, tag, movements (current plan step)
        self.step = 0
        self.step_text = ""
        self.traj_name = ""  # the PDDL trajectory object of the current plan step, if any
        self.q_traj = ""  # the PDDL trajectory whose motion ended at self.q, if any
        self.goal_traj = ""  # the PDDL trajectory whose motion starts at the goal of the next free move, if any

    # ---------------------------------------------------------------- helpers
    def fail(self, message: str, failure: MotionFailure | None = None, *, blame: str | None = None) -> ProcessError:
        keys = {b: (b,) for b in self.assembled}
        keys.update({c: tuple(p.joint) for c, p in self.clamps.items()})
        return ProcessError(self.step, f"plan step {self.step + 1} {self.step_text}", message, failure=failure,
                            trajectory=blame, held=self.attached_ids(), keys=keys)

    def beam(self, name: str) -> str:
        b = self.beam_ids.get(name.lower())
        if b is None:
            raise self.fail(f"expected a beam of design {self.design.name}, found '{name}'")
        return b

    def tool_id(self, name: str, kind: str | None = None) -> str:
        t = self.tool_ids.get(name.lower())
        if t is None:
            raise self.fail(f"expected a tool of design {self.design.name}, found '{name}'")
        if kind is not None and self.tool_kind(t) != kind:
            raise self.fail(f"expected a {kind}, found {self.tool_kind(t)} '{t}'")
        return t

    def tool_kind(self, tool_id: str) -> str:
        return self.design.tool_type(self.cell.tool(tool_id).type).kind

    def tool_label(self, tool_id: str) -> str:
        return f"{self.cell.tool(tool_id).type} ('{tool_id}')"

    def beam_mass(self, beam_id: str) -> float:
        b = self.design.beam(beam_id)
        return float(b.length * b.section[0] * b.section[1] * 1e-9 * TIMBER_DENSITY)

    def attached(self, *, tool: bool = True, beam: bool = True) -> list:

        out = []
        if tool and self.tool is not None:
            out.append(attach_tool(self.tool, self.cell.tool_model(self.tool)))
        if beam and self.held is not None and self.tool is not None:
            out.append(attach_beam(self.design.beam(self.held), self.cell.tool_model(self.tool), self.grasp))
        return out

    def attached_ids(self) -> tuple[str, ...]:
        return tuple(x for x in (self.tool, self.held) if x is not None)

    def checker(self, *, extra_on_robot: Sequence[str] = (), attached=None, allowed=(), at_pickup: str | None = None):

        on_robot = [t for t in (self.tool, *extra_on_robot) if t is not None]
        scene = self.cell.scene(assembled=list(self.assembled), clamps=dict(self.clamps), on_robot=on_robot, at_pickup=at_pickup)
        att = self.attached() if attached is None else attached
        return CollisionChecker(self.model, scene, attached=att, allowed=list(allowed))

    def target(self, q: np.ndarray) -> np.ndarray:
        return self.model.fk(q)[self.ti]

    def motion(self, kind: str, tag: str, q: np.ndarray, speed: str, *, io=(), io_after=(), attached=None) -> ProcessMove:
        q = np.asarray(q, dtype=float)
        return ProcessMove(kind, tag, q, speed, tuple(io), tuple(io_after),
                           attached=self.attached_ids() if attached is None else tuple(attached))

    def step_mv(self, kind: str, tag: str, *, io=(), prompt: str = "", payload: float | None = None) -> ProcessMove:
        return ProcessMove(kind, tag, io=tuple(io), prompt=prompt, attached=self.attached_ids(), payload_kg=payload)

    def begin(self, name: str, tag: str) -> list[ProcessMove]:
        mv: list[ProcessMove] = []
        self.pending.append((name, tag, mv))
        return mv

    def linear(self, result, what: str) -> np.ndarray:
        if not result.ok:
            where = f" ({result.robot_part} with {result.obstacle})" if getattr(result, "robot_part", None) else ""
            raise self.fail(f"{what}: {result.reason.value}: {result.message}{where}", result)
        return np.asarray(result.q, dtype=float)

    def free_to(self, mv: list[ProcessMove], q_goal: np.ndarray, tag: str, *, goal_dir: np.ndarray | None = None) -> None:
        """Append a free move from the current configuration to ``q_goal``
        (:class:`~robarch.geometry.transit.TransitPlanner`: straight, gantry, top, RRT-Connect)."""
        q_goal = np.asarray(q_goal, dtype=float)
        checker = self.checker()
        if self.q is None:
            self.home = self.transit.home_for(q_goal, checker)
            self.q = self.home
        path = self._computed("free", lambda: self._plan_free(checker, q_goal, tag, goal_dir), checker)
        if np.max(np.abs(path[0] - self.q)) > 1e-5 or np.max(np.abs(path[-1] - q_goal)) > 1e-5:
            raise self.fail(f"free move '{tag}': expected the recorded free move to run from the end of {self.q_from or 'home'} "
                            f"to the start of {self.goal_from or 'the next motion'}, found other ends")
        path = np.asarray(path, dtype=float).copy()
        path[0], path[-1] = self.q, q_goal
        mv.append(self.motion("free", tag, path, "transit"))
        self.q = q_goal
        self.q_from = f"free move '{tag}'"
        self.q_dir = None
        self.q_traj = ""

    def _plan_free(self, checker, q_goal: np.ndarray, tag: str, goal_dir) -> np.ndarray:
        r = self.transit.plan(checker, self.q, q_goal, a_dir=self.q_dir, b_dir=goal_dir, label=tag)
        if r.ok:
            return np.asarray(r.q, dtype=float)
        where = f" ({r.robot_part} with {r.obstacle})" if r.robot_part else ""
        cause = ""
        if r.at == "start" and self.q_from:
            cause = f"; the start is the end of {self.q_from}"
        elif r.at == "goal" and self.goal_from:
            cause = f"; the goal is the start of {self.goal_from}"
        # the plan trajectory a repair would replace: the one the move cannot leave, else the one it cannot reach
        blame = (self.q_traj or None) if r.at == "start" else (self.goal_traj or self.q_traj or None)
        raise self.fail(f"free move '{tag}': {r.reason.value}: {r.message}{where}{cause}", r, blame=blame)

    def _computed(self, kind: str, fn, checker: CollisionChecker | None = None, contacts=()):
        """``fn()`` — a motion this process computes (a path, or None for a motion left out) — or,
        replaying, the next recorded motion of this plan step, which must be of the same ``kind``.
        Computed with a ``checker``, the path is certified along its whole length at the clearance
        (:func:`~robarch.geometry.sweep.certify_path`); free moves are certified by the transit planner."""
        rec = self._rec
        if self.recorded is None:
            out = fn()
            entry = {"kind": kind, "q": None if out is None else np.asarray(out, dtype=float)}
            if out is not None and kind in ("free", "up") and checker is not None:  # certified by the transit planner
                ok, bound, n = self.transit.path_check(np.asarray(out, dtype=float), checker)
                entry.update(bound=bound, checked=n, clearance=float(self.opt.clearance),
                             achieved=achieved_clearance(checker, np.asarray(out, dtype=float), self.opt.clearance))
            elif out is not None and checker is not None and len(out) > 1:
                pc = certify_motion(checker, SweepBound(self.model, checker.attached), np.asarray(out, dtype=float),
                                    clearance=self.opt.clearance, contacts=contacts)
                if not pc.ok:
                    where = f"{pc.hit}, {pc.distance:.1f} mm" if pc.hit is not None and pc.distance is not None else "too many points"
                    raise self.fail(f"{kind} motion: between waypoints {pc.index + 1} and {pc.index + 2} ({pc.t:.0%}) closer than the "
                                    f"clearance of {self.opt.clearance:g} mm: {where}")
                entry.update(bound=pc.bound, checked=pc.waypoints, clearance=float(self.opt.clearance),
                             achieved=achieved_clearance(checker, np.asarray(out, dtype=float), self.opt.clearance,
                                                         contacts=contacts))
            self.record[rec].append(entry)
            return out
        items = self.recorded[rec] if rec < len(self.recorded) else ()
        k = self._cursor.get(rec, 0)
        if k >= len(items):
            raise self.fail(f"robot_motions[{k}]: expected a recorded {kind} motion, found {len(items)} recorded")
        item = items[k]
        self._cursor[rec] = k + 1
        found = item.get("kind") if isinstance(item, Mapping) else type(item).__name__
        if found != kind:
            raise self.fail(f"robot_motions[{k}]: expected a {kind} motion, found {found!r}")
        q = item.get("q")
        if q is None:
            self.record[rec].append({"kind": kind, "q": None})
            return None
        try:
            q = np.asarray(q, dtype=float)
        except (TypeError, ValueError):
            raise self.fail(f"robot_motions[{k}].q: expected waypoints of {self.model.dof} numbers, found other values") from None
        if q.ndim != 2 or q.shape[1] != self.model.dof or q.shape[0] < 1 or not np.isfinite(q).all():
            raise self.fail(f"robot_motions[{k}].q: expected finite waypoints of shape (K, {self.model.dof}), found {q.shape}")
        self.record[rec].append({"kind": kind, "q": q})
        return q

    def _computed_task(self, fn):
        """A task motion computed here (plans without trajectories): ``(path, detail)`` with its detail
        (grasp, side or the details) recorded beside the path."""
        if self.recorded is None:
            path, detail = fn()
            self.record[self._rec].append({"kind": "task", "q": np.asarray(path, dtype=float), "detail": detail})
            return path, detail
        k = self._cursor.get(self._rec, 0)
        q = self._computed("task", lambda: None)
        items = self.recorded[self._rec]
        detail = items[k].get("detail") if isinstance(items[k], Mapping) else None
        self.record[self._rec][-1]["detail"] = detail
        if q is None or len(q) < 2:
            raise self.fail(f"robot_motions[{k}]: expected a task motion of 2 waypoints or more, found none")
        return q, detail

    def run(self, mv: list[ProcessMove], kind: str, tag: str, path: np.ndarray, speed: str, *, source: str = "", **kw) -> None:
        """Append a motion along ``path``, joined to the current configuration by a free move if needed.

        ``source`` names where the path comes from (a plan trajectory, reversed or not), for the
        diagnosis of a free move that cannot start or end there.
        """
        what = f"'{tag}'" + (f" ({source})" if source else "")
        traj = self.traj_name if source.startswith("plan trajectory") else ""
        if self.q is None or np.max(np.abs(path[0] - self.q)) > 1e-6:
            self.goal_from, self.goal_traj = what, traj
            self.free_to(mv, path[0], f"Free move before: {tag}", goal_dir=self.direction(path[0], path[1]))
        mv.append(self.motion(kind, tag, path, speed, **kw))
        self.q = path[-1]
        self.q_from = what
        self.q_traj = traj
        self.q_dir = self.direction(path[-2], path[-1])

    def direction(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray | None:
        """Unit direction (world) the tool interface moves in from ``q0`` to ``q1``; ``None`` if it stays."""
        d = self.target(q1)[:3, 3] - self.target(q0)[:3, 3]
        n = float(np.linalg.norm(d))
        return d / n if n > 1e-6 else None

    def clear_retract(self, path: np.ndarray, *, released: str, what: str) -> np.ndarray:
        """The retract after letting go of ``released``: the advance run backwards, up to the farthest
        waypoint that is clear of everything (where the free move starts) with no collision before it
        other than the tool touching the object it let go of (open fingers sliding off a beam); where
        less than :data:`MIN_RETRACT` mm of that is left, straight back off the object along the tool
        interface's -z with the gantry still (:meth:`axis_retract`), else along the same line with the
        arm still and the gantry's linear axes moving (:meth:`gantry_retract`: the wrist cannot fold into
        the tool changer), under the same rule.

        The advance was checked with the object carried; run backwards without it, a robot link or the
        tool can sweep through the place the object now occupies (a beam slid along its axis into a
        notch leaves the gripper body around it). The free move that follows starts where this stops.
        """
        # where it let go: the gripper on the beam, or the tool changer on the clamp it unlocked
        touching = [self.tool] if self.tool is not None else ["tool_changer", "tool_interface"]
        keep, i = self.usable_prefix(path, released, touching)
        if keep is not None:
            return keep
        for axis in (self.axis_retract, self.gantry_retract):
            back, _ = self.usable_prefix(axis(), released, touching)
            if back is not None:
                return back
        hits = self.checker().check(path[i])
        h = str(hits[0]) if hits else "collision"
        raise self.fail(f"{what}: waypoint {i + 1} of {len(path)} in collision: {h}; the retract is the reverse of "
                        f"the plan's motion, which was checked with {released} carried, not in place, and no straight "
                        f"retract along the tool axis is free either")

    def released_checker(self, released: str) -> CollisionChecker:
        """The checker of a retract from ``released``: the tool (or the changer) may touch it, nothing else may."""
        touching = [self.tool] if self.tool is not None else ["tool_changer", "tool_interface"]
        return self.checker(allowed=[(t, released) for t in touching])

    def usable_prefix(self, path: np.ndarray | None, released: str, touching: Sequence[str]) -> tuple[np.ndarray | None, int]:
        """``(path[:k+1], k)`` for the farthest ``k`` whose waypoint is clear of everything and before which only
        ``touching`` × ``released`` contacts occur, if it is at least :data:`MIN_RETRACT` mm from the start;
        else ``(None, index of the first waypoint that is not clear)``."""
        if path is None or len(path) < 2:
            return None, 0
        loose = self.checker(allowed=[(t, released) for t in touching]).colliding(path)
        strict = self.checker().colliding(path)
        stop = int(np.flatnonzero(loose)[0]) if loose.any() else len(path)
        clear = [k for k in range(1, stop) if not strict[k]]
        first_bad = int(np.flatnonzero(strict)[0]) if strict.any() else len(path) - 1
        if not clear:
            return None, first_bad
        k = clear[-1]
        if float(np.linalg.norm(self.target(path[k])[:3, 3] - self.target(path[0])[:3, 3])) < MIN_RETRACT - 1e-6:
            return None, first_bad
        return path[: k + 1], k

    def axis_retract(self) -> np.ndarray | None:
        """Straight back along the tool interface's -z by :data:`PICKUP_DISTANCE` from the current
        configuration, gantry still, the same IK branch; ``None`` unless reachable and continuous
        (collisions are for :meth:`usable_prefix`)."""

        arm = list(self.kin.arm_joints)
        I = self.target(self.q)
        poses = polyline_waypoints(flange_for_interface(self.kin, I), ((-I[:3, 2], PICKUP_DISTANCE),))
        n = poses.shape[0]
        base = self.kin.base_pose(self.q[list(self.kin.gantry_joints)][None]) if self.kin.gantry_joints else self.kin.base_pose(np.zeros((1, 0)))
        q6, ok = self.kin.ik_arm(poses, np.repeat(base, n, axis=0), seed=np.tile(self.q[arm], (n, 1)))
        for b in range(q6.shape[1]):
            if not ok[:, b].all() or np.max(np.abs(q6[0, b] - self.q[arm])) > 1e-3:
                continue
            path = np.tile(self.q, (n, 1))
            path[:, arm] = q6[:, b]
            path[0] = self.q
            if np.max(np.abs(np.diff(path, axis=0))) > 0.15 or not all(self.model.within_limits(q) for q in path):
                continue
            return path
        return None

    def gantry_retract(self) -> np.ndarray | None:
        """Straight back along the tool interface's -z by :data:`PICKUP_DISTANCE` from the current
        configuration with the arm still, the gantry's linear axes carrying it (the arm base moves by
        the same vector, so the tool does too, its orientation unchanged); ``None`` without gantry axes
        that span that direction or within their limits (collisions are for :meth:`usable_prefix`)."""

        g = list(self.kin.gantry_joints)
        if not g:
            return None
        J = np.asarray(self.kin.base_jacobian, dtype=float)
        step = -self.target(self.q)[:3, 2] * PICKUP_DISTANCE
        dg, *_ = np.linalg.lstsq(J, step, rcond=None)
        if float(np.linalg.norm(J @ dg - step)) > 1e-3:
            return None
        n = int(np.ceil(PICKUP_DISTANCE / self.step_length(self.q[None]))) + 1
        path = np.tile(self.q, (n, 1))
        path[:, g] = self.q[g] + np.linspace(0.0, 1.0, n)[:, None] * dg[None, :]
        if not all(self.model.within_limits(q) for q in path):
            return None
        return path

    # ---------------------------------------------------------------- tool rack
    def storage_segment(self, tool_id: str, *, with_tool: bool) -> np.ndarray:
        """The segment from the storage approach frame to the docked pose (tool attached while checked):
        the one found before (:attr:`storage`) where it is free in this scene, else computed here."""

        carried = [] if self.tool == tool_id else [tool_id]
        checker = self.checker(extra_on_robot=carried, attached=[attach_tool(tool_id, self.cell.tool_model(tool_id))] + self.attached(tool=False))

        def compute() -> np.ndarray:
            known = self.storage.get(tool_id)
            if known is not None and not checker.colliding(np.asarray(known, float)).any():
                return np.asarray(known, float)
            r = storage_segment(self.cell, tool_id, self.rng, checker, n_gantry=self.opt.n_gantry)
            return self.linear(r, f"storage of {tool_id}")

        return self._computed("storage", compute, checker)

    def pick_from_storage(self, tool_id: str, kind: str) -> None:
        if self.tool is not None:
            raise self.fail(f"expected an empty tool changer, found {self.tool_label(self.tool)} on the robot")
        label = self.tool_label(tool_id)
        path = self.storage_segment(tool_id, with_tool=True)
        mv = self.begin("PickClampFromStorage" if kind == "clamp" else "PickGripperFromStorage", f"Pick {label} from storage")
        self.run(mv, "linear", f"Linear advance to storage frame of {label}", path, "approach")
        mv.append(self.step_mv("digital_output", f"Tool changer lock {label}", io=tc_lock(True)))
        self.tool = tool_id
        if kind == "clamp":
            mv.append(self.step_mv("digital_output", f"{label} open gripper to release itself from storage pad", io=tool_gripper(False)))
        self.run(mv, "linear", f"Linear retract from storage with {label}", path[::-1], "approach")

    def place_to_storage(self, tool_id: str, kind: str) -> None:
        if self.tool != tool_id:
            found = self.tool_label(self.tool) if self.tool else "none"
            raise self.fail(f"expected {self.tool_label(tool_id)} on the robot, found {found}")
        if self.held is not None:
            raise self.fail(f"expected no held beam, found '{self.held}'")
        label = self.tool_label(tool_id)
        path = self.storage_segment(tool_id, with_tool=True)
        mv = self.begin("PlaceClampToStorage" if kind == "clamp" else "PlaceGripperToStorage", f"Place {label} to storage")
        self.run(mv, "linear", f"Linear advance to storage frame of {label}", path, "approach")
        if kind == "clamp":
            mv.append(self.step_mv("digital_output", f"Close gripper of {label} before detaching", io=tool_gripper(True)))
        mv.append(self.step_mv("digital_output", f"Tool changer unlock {label}", io=tc_lock(False)))
        self.tool = None
        self.run(mv, "linear", f"Linear retract from storage after placing {label}", path[::-1], "approach")

    # ---------------------------------------------------------------- clamps on joints
    def joint_key(self, b1: str, b2: str):
        key = (self.beam(b1), self.beam(b2))
        try:
            self.cell.joint(key)
        except KeyError:
            raise self.fail(f"expected a joint of the design, found {key[0]}-{key[1]}") from None
        return key

    def attach_clamp(self, clamp: str, key, traj: Mapping | None) -> None:

        if self.tool != clamp:
            found = self.tool_label(self.tool) if self.tool else "none"
            raise self.fail(f"expected clamp '{clamp}' on the robot, found {found}")
        if key[1] in self.assembled:
            raise self.fail(f"expected joint {key[0]}-{key[1]} open (its later beam not yet assembled), found '{key[1]}' assembled")
        if traj is not None:
            path = self.plan_trajectory(traj)
            side = (traj.get("details") or {}).get("side")
        else:
            def compute():
                r = clamp_attach(self.cell, key, self.rng, clamp_id=clamp, assembled=list(self.assembled),
                                 other_clamps=dict(self.clamps), n_gantry=self.opt.n_gantry)
                return self.linear(r, f"attach clamp {clamp} on {key[0]}-{key[1]}"), r.details.get("side")

            path, side = self._computed_task(compute)
        placements = self.cell.clamp_placements(key)
        if traj is not None and side is not None and not any(p.side == side for p in placements):
            raise self.fail(f"expected the trajectory's clamp side to be one of {', '.join(f'{p.side:+d}' for p in placements)}, found {side}")
        # the placement the motion was made for (the plan's trajectory says which side); else the geometry's first
        placement = next((p for p in placements if p.side == side), placements[0])
        label = self.tool_label(clamp)
        j = f"Joint ('{key[0]}-{key[1]}')"
        mv = self.begin("PlaceClampToStructure", f"Place {label} to {j}")
        self.run(mv, "linear", f"Linear approach to attach {label} to structure", path, "approach", source=self.source(traj))
        mv.append(self.step_mv("digital_output", f"{label} close gripper and attach to structure", io=tool_gripper(True)))
        mv.append(self.step_mv("digital_output", f"Tool changer unlock {label}", io=tc_lock(False)))
        self.tool = None
        self.clamps[clamp] = placement
        tag = f"Linear retract after attaching {label} on structure"
        back = self._computed("retract", lambda: self.clear_retract(path[::-1], released=clamp, what=f"'{tag}'"),
                              self.released_checker(clamp))
        self.run(mv, "linear", tag, back, "approach", source=self.source(traj, backwards=True))

    def detach_clamp(self, clamp: str, key, traj: Mapping | None) -> None:

        if self.tool is not None:
            raise self.fail(f"expected an empty tool changer to dock with clamp '{clamp}', found {self.tool_label(self.tool)}")
        placement = self.clamps.get(clamp)
        if placement is None or tuple(placement.joint) != tuple(key):
            raise self.fail(f"expected clamp '{clamp}' on joint {key[0]}-{key[1]}, found it " + (
                f"on {placement.joint[0]}-{placement.joint[1]}" if placement is not None else "not on any joint"))
        if traj is not None:
            path = self.plan_trajectory(traj)
            details = traj.get("details") or {}
            side = details.get("side")
            if side is not None and side != placement.side:
                raise self.fail(f"expected a detach motion for the side clamp '{clamp}' was attached on ({placement.side:+d}), "
                                f"found one for side {side}")
        else:
            others = {c: p for c, p in self.clamps.items() if c != clamp}

            def compute():
                r = None
                # with its way out (the geometry's escape, in this very scene), else the retreat alone
                for escape in ((True, False) if self.opt.escape else (False,)):
                    r = clamp_detach(self.cell, key, self.rng, clamp_id=clamp, placement=placement, assembled=list(self.assembled),
                                     other_clamps=others, n_gantry=self.opt.n_gantry, escape=escape)
                    if r.ok:
                        break
                return self.linear(r, f"detach clamp {clamp} from {key[0]}-{key[1]}"), dict(r.details)

            path, details = self._computed_task(compute)
        path, escape_path = self.split_escape(path, details)
        label = self.tool_label(clamp)
        mv = self.begin("PickClampFromStructure", f"Pick {label} from Joint ('{key[0]}-{key[1]}')")
        if escape_path is not None:  # the way in is the way out run backwards (without the clamp: a subset of the robot)
            self.run(mv, "linear", f"Linear move down from safe height to dock tool changer of {label}", escape_path[::-1], "transit",
                     source=self.source(traj, backwards=True))
        self.run(mv, "linear", f"Linear advance to dock tool changer of {label}", path[::-1], "approach",
                 source=self.source(traj, backwards=True))
        mv.append(self.step_mv("digital_output", f"Tool changer lock {label}", io=tc_lock(True)))
        self.tool = clamp
        del self.clamps[clamp]
        mv.append(self.step_mv("clamp_jaw", f"{label} open clamp jaws to be released",
                               io=(Signal("set", clamp_signal(clamp, "Open"), 1.0), Signal("wait_input", clamp_done(clamp), 1.0))))
        mv.append(self.step_mv("digital_output", f"{label} open gripper to be released from structure", io=tool_gripper(False)))
        self.run(mv, "linear", f"Linear retract after picking up {label} from structure", path, "approach", source=self.source(traj))
        if escape_path is not None:
            self.run(mv, "linear", f"Linear retract to safe height with {label}", escape_path, "transit", source=self.source(traj))

    @staticmethod
    def split_escape(path: np.ndarray, details) -> tuple[np.ndarray, np.ndarray | None]:
        """``(motion, escape)`` of a plan trajectory with the geometry's escape (``details["escape_waypoints"]``
        waypoints after a detach's retreat, ``escape_at`` "end"; before an approach, "start"), the escape in
        the trajectory's direction and reduced to its corners; both include the waypoint they share.
        ``(path, None)`` without one."""
        d = details or {}
        n = int(d.get("escape_waypoints") or 0)
        if n <= 0 or n >= len(path) - 1:
            return path, None
        at_start = d.get("escape_at") == "start"
        esc = path[: n + 1] if at_start else path[len(path) - n - 1:]
        main = path[n:] if at_start else path[: len(path) - n]
        # straight gantry legs (the arm still): a joint-space line is the same straight line, so only the
        # corners are program points (the plan checked the waypoints in between)
        keep = [0]
        for i in range(1, len(esc) - 1):
            a, b = esc[i] - esc[keep[-1]], esc[i + 1] - esc[i]
            na, nb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
            if na < 1e-9 or nb < 1e-9 or float(np.dot(a, b)) < na * nb * (1.0 - 1e-9):
                keep.append(i)
        keep.append(len(esc) - 1)
        return main, esc[keep]

    # ---------------------------------------------------------------- beams
    def source(self, traj: Mapping | None, *, backwards: bool = False) -> str:
        """How a diagnosis names a segment: the plan's trajectory object (e.g. ``t40``) or the geometry layer."""
        if traj is None:
            return "computed by the geometry layer" + (", run backwards" if backwards else "")
        name = self.traj_name or "the plan's trajectory"
        label = traj.get("label")
        return f"plan trajectory {name}" + (f" '{label}'" if label else "") + (", run backwards" if backwards else "")

    def plan_trajectory(self, traj: Mapping) -> np.ndarray:
        names = tuple(traj.get("joint_names") or ())
        if names and names != tuple(self.model.joint_names):
            raise self.fail(f"expected a trajectory over joints {', '.join(self.model.joint_names)}, found {', '.join(names)}")
        try:
            q = np.asarray(traj["q"], dtype=float)
        except (KeyError, TypeError, ValueError):
            raise self.fail("expected a trajectory with 'q' waypoints, found none") from None
        if q.ndim != 2 or q.shape[1] != self.model.dof or q.shape[0] < 2:
            raise self.fail(f"expected trajectory waypoints of shape (K>=2, {self.model.dof}), found {q.shape}")
        return q

    def ensure_gripper(self, beam_id: str, gripper: str | None) -> str:
        """The gripper for the beam on the changer; symbolic plans without tool actions get them inserted."""
        gtype = self.design.beam(beam_id).gripper_type
        if gripper is not None:
            if self.tool != gripper:
                found = self.tool_label(self.tool) if self.tool else "none"
                raise self.fail(f"expected gripper '{gripper}' on the robot, found {found}")
            if self.cell.tool(gripper).type != gtype:
                raise self.fail(f"expected a {gtype} gripper for beam '{beam_id}', found {self.tool_label(gripper)}")
            return gripper
        if self.tool is not None and self.cell.tool(self.tool).type == gtype:
            return self.tool
        if self.tool is not None:
            self.place_to_storage(self.tool, self.tool_kind(self.tool))
        ids = self.cell.tools_of_type(gtype)
        if not ids:
            raise self.fail(f"expected a tool of gripper type {gtype} for beam '{beam_id}', found none in the design")
        self.pick_from_storage(ids[0], "gripper")
        return ids[0]

    def pickup_pose(self, beam_id: str, grasp) -> list[np.ndarray]:
        return pickup_poses(self.design, beam_id, grasp)

    def assemble(self, beam_id: str, gripper: str | None, traj: Mapping | None) -> None:

        if beam_id in self.assembled:
            raise self.fail(f"expected beam '{beam_id}' not yet assembled, found it assembled")
        beam = self.design.beam(beam_id)
        clamps_here = {c: p for c, p in self.clamps.items() if p.joint[1] == beam_id}
        if beam.method == "clamped" and len(self.design.joints_into(beam_id)) and not clamps_here:
            needed = [j for j in self.design.clamped_joints() if j.later == beam_id and j.earlier in self.assembled]
            if needed and any(a.name.startswith("attach_clamp") for a in self.plan_actions):
                raise self.fail(f"expected clamps on the joints of clamped beam '{beam_id}' "
                                f"({', '.join(f'{j.earlier}-{j.later}' for j in needed)}), found none")
        g = self.ensure_gripper(beam_id, gripper)
        gm = self.cell.tool_model(g)
        entry = None
        if traj is not None:
            path = self.plan_trajectory(traj)
            gname = traj.get("details", {}).get("grasp")
            path, entry = self.split_escape(path, traj.get("details"))  # the way in, down from safe height
        else:
            def compute():
                r = assembly_approach(self.cell, beam_id, self.rng, assembled=list(self.assembled), clamps=clamps_here,
                                      gripper_id=g, n_gantry=self.opt.n_gantry)
                return self.linear(r, f"assemble {beam_id}"), r.details.get("grasp")

            path, gname = self._computed_task(compute)
        grasps = self.cell.grasps(beam_id, beam.gripper_type)
        grasp = next((x for x in grasps if x.name == gname), grasps[0])
        blabel = f"Beam ('{beam_id}')"
        glabel = f"Gripper ('{g}')"
        mass = self.beam_mass(beam_id)
        # operator loads the beam; the robot picks it up with the assembly grasp, grasped face up
        held = [attach_tool(g, gm), attach_beam(beam, gm, grasp)]
        checker = self.checker(attached=held, allowed=[(beam_id, "pickup_table")])

        def compute() -> np.ndarray:
            known = self.pickups.get((beam_id, grasp.name))
            if known is not None and not checker.colliding(np.asarray(known, float)).any():
                return np.asarray(known, float)
            return self.linear(pickup_segment(self.cell, beam_id, grasp, self.rng, checker, n_gantry=self.opt.n_gantry), f"pick up {beam_id}")

        pick_path = self._computed("pickup", compute, checker, gripper_contacts(g, beam_id, self.design, at_pickup=True))
        mv = self.begin("LoadBeam", f"Operator load {blabel} for pickup")
        face = grasp.face
        mv.append(self.step_mv("operator", f"Operator load {blabel} to pickup location",
                               prompt=f"Load beam {beam_id} at the pickup station, face {face} up; press PLAY when done"))
        mv = self.begin("PickBeamWithGripper", f"Pick {blabel} from pickup station using {glabel}")
        if self.q is None or np.max(np.abs(pick_path[0] - self.q)) > 1e-6:
            self.free_to(mv, pick_path[0], f"Free move to reach pickup approach frame of {blabel}",
                         goal_dir=self.direction(pick_path[0], pick_path[1]))
        mv.append(self.step_mv("digital_output", f"{glabel} open gripper before gripping {blabel}", io=tool_gripper(False)))
        self.run(mv, "linear", f"Linear advance to pickup frame of {blabel}", pick_path, "approach")
        mv.append(self.step_mv("digital_output", f"{glabel} close gripper to grip {blabel}", io=tool_gripper(True)))
        self.held, self.grasp = beam_id, grasp
        mv.append(self.step_mv("set_payload", f"Set workpiece weight to {mass:.2f} kg for {blabel}", payload=mass))
        self.run(mv, "linear", f"Linear retract after picking up {blabel}", pick_path[::-1], "approach")
        # screwed beams: the operator mounts the screwdrivers on the held beam
        screwed = beam.method == "screwed"
        drivers = self.screwdrivers_for(beam_id) if screwed else []
        for s, j in drivers:
            mv = self.begin("OperatorAttachScrewdriver", f"Operator attach {self.tool_label(s)} to Joint ({j.earlier}-{j.later}) of {blabel}")
            mv.append(self.step_mv("operator", f"Operator attach {self.tool_label(s)} to Joint ({j.earlier}-{j.later})",
                                   prompt=f"Attach screwdriver {s} to joint {j.earlier}-{j.later} of beam {beam_id}; press PLAY"))
        # placement
        n_sync = max(1, int(round(SYNC_DISTANCE / max(1e-9, self.step_length(path)))))
        k = max(1, len(path) - 1 - n_sync)
        down = f"Linear move down from safe height with {blabel}"
        if clamps_here:
            cl = sorted(clamps_here)
            names = ", ".join(f"'{c}'" for c in cl)
            mv = self.begin("BeamPlacementWithClamps", f"Place {blabel} to final location with clamps [{names}]")
            if entry is not None:
                self.run(mv, "linear", down, entry, "transit", source=self.source(traj))
            self.run(mv, "linear", f"Linear advance to bring {blabel} into clamp jaws", path[: k + 1], "approach", source=self.source(traj))
            touch = tuple(e for c in cl for e in (Signal("set", clamp_signal(c, "Touch"), 1.0), Signal("wait_input", clamp_done(c), 1.0)))
            mv.append(self.step_mv("clamp_jaw", f"Clamps [{names}] close slightly to touch {blabel}", io=touch))
            start = tuple(Signal("set", clamp_signal(c, "Sync"), 1.0) for c in cl)
            done = tuple(e for c in cl for e in (Signal("wait_input", clamp_done(c), 1.0), Signal("set", clamp_signal(c, "Sync"), 0.0)))
            self.run(mv, "clamp_sync_linear", f"Robot and clamps [{names}] move synchronously to clamp {blabel}", path[k:], "precise",
                     io=start, io_after=done)
            mv = self.begin("RetractGripperFromBeam", f"Retract {glabel} from {blabel}")
        elif drivers:
            sd = [s for s, _ in drivers]
            names = ", ".join(f"'{s}'" for s in sd)
            mv = self.begin("AssembleBeamWithScrewdrivers", f"Place {blabel} to final location with screwdrivers [{names}]")
            if entry is not None:
                self.run(mv, "linear", down, entry, "transit", source=self.source(traj))
            self.run(mv, "linear", f"Linear advance to bring screwdriver tips to the predrilled holes of {blabel}", path[: k + 1], "approach", source=self.source(traj))
            start = tuple(Signal("set", f"doSd_{s}_Run", 1.0) for s in sd)
            done = tuple(e for s in sd for e in (Signal("wait_input", f"diSd_{s}_Done", 1.0), Signal("set", f"doSd_{s}_Run", 0.0)))
            self.run(mv, "screwdriver_sync_linear", f"Robot and screwdrivers [{names}] move synchronously to screw {blabel}", path[k:], "precise",
                     io=start, io_after=done)
            tighten = tuple(e for s in sd for e in (Signal("set", f"doSd_{s}_Tighten", 1.0), Signal("wait_input", f"diSd_{s}_Done", 1.0)))
            mv.append(self.step_mv("screwdriver", f"Screwdrivers [{names}] tighten screws", io=tighten))
            mv = self.begin("RetractGripperFromBeam", f"Retract {glabel} from {blabel}")
        else:
            mv = self.begin("BeamPlacementWithoutClamps", f"Place {blabel} to final location without clamps")
            if entry is not None:
                self.run(mv, "linear", down, entry, "transit", source=self.source(traj))
            self.run(mv, "linear", f"Linear advance to final frame of {blabel}", path, "precise" if beam.method == "ground_connection" else "approach", source=self.source(traj))
        mv.append(self.step_mv("digital_output", f"Open {glabel} and let go of {blabel}", io=tool_gripper(False)))
        self.held, self.grasp = None, None
        self.assembled.append(beam_id)
        mv.append(self.step_mv("set_payload", "Set workpiece weight to zero", payload=0.0))
        tag = f"Linear retract after placing {blabel}"
        back = self._computed("retract", lambda: self.clear_retract(path[::-1], released=beam_id, what=f"'{tag}'"),
                              self.released_checker(beam_id), gripper_contacts(g, beam_id, self.design))
        self.run(mv, "linear", tag, back, "approach", source=self.source(traj, backwards=True))
        # back up the way in where the whole approach was retracted and that way is clear with the beam in place
        if entry is not None and len(back) == len(path):
            checker = self.checker()
            up = self._computed("up", lambda: entry[::-1] if self.transit.path_certified(entry[::-1], checker) else None,
                                checker)
            if up is not None:
                self.run(mv, "linear", f"Linear retract to safe height after placing {blabel}", up, "transit",
                         source=self.source(traj, backwards=True))
        for s, j in drivers:
            mv = self.begin("OperatorRemoveScrewdriver", f"Operator remove {self.tool_label(s)} from Joint ({j.earlier}-{j.later})")
            mv.append(self.step_mv("operator", f"Operator remove {self.tool_label(s)} from Joint ({j.earlier}-{j.later})",
                                   prompt=f"Remove screwdriver {s} from joint {j.earlier}-{j.later} and return it to storage; press PLAY"))

    def screwdrivers_for(self, beam_id: str):
        joints = [j for j in self.design.joints_into(beam_id) if j.earlier in self.assembled]
        ids = [t.id for t in self.design.screwdrivers]
        return [(ids[i % len(ids)], j) for i, j in enumerate(joints)] if ids else []

    @staticmethod
    def step_length(path: np.ndarray) -> float:
        return 25.0  # linear segments are sampled every 25 mm by the geometry layer

    # ---------------------------------------------------------------- driver
    def _snapshot(self, step_actions: tuple[ProcessAction, ...], i: int) -> _StepState:
        return _StepState(tuple(self.assembled), tuple(self.clamps.items()), self.tool, self.held, self.grasp, self.q,
                          self.q_dir, self.home, self.goal_from, self.q_from, self.q_traj, self.goal_traj,
                          self.rng.bit_generator.state, step_actions, tuple(self.record[i]))

    def _resume(self, states: list[_StepState]) -> None:
        last = states[-1]
        self.assembled, self.clamps = list(last.assembled), dict(last.clamps)
        self.tool, self.held, self.grasp, self.q, self.q_dir, self.home = last.tool, last.held, last.grasp, last.q, last.q_dir, last.home
        self.goal_from, self.q_from, self.q_traj, self.goal_traj = last.goal_from, last.q_from, last.q_traj, last.goal_traj
        self.rng.bit_generator.state = last.rng
        self.actions = [a for st in states for a in st.actions]
        for i, st in enumerate(states):
            self.record[i] = list(st.record)

    def run_plan(self, memo: ProcessMemo | None = None) -> list[ProcessAction]:
        """The robot actions of every plan action (and the return home), computed or replayed; with ``memo``
        (computing only) the steps of a prefix run before are taken from it, and the new ones kept there."""
        node = memo.root(self.opt) if memo is not None and self.recorded is None else None
        start = 0
        if node is not None:
            states: list[_StepState] = []
            for i, a in enumerate(self.plan_actions):
                entry = node.get(self._step_key(i))
                if entry is None:
                    break
                states.append(entry[0])
                node = entry[1]
            if states:
                self._resume(states)
                start = len(states)
                memo.resumed += start  # type: ignore[union-attr]
        for i in range(start, len(self.plan_actions)):
            a = self.plan_actions[i]
            self.opt.deadline.check("certifying the robot process")
            traj = self.trajectories[i]
            self.step, self.step_text, self._rec = i, str(a), i
            self.traj_name = a.args[-1] if traj is not None and a.args else ""
            self.pending = []
            self.dispatch(a, traj)
            made = tuple(ProcessAction(name, tag, i, str(a), tuple(mvs)) for name, tag, mvs in self.pending)
            self.actions.extend(made)
            if node is not None:
                memo.computed += 1  # type: ignore[union-attr]
                entry = node[self._step_key(i)] = (self._snapshot(made, i), {})
                node = entry[1]
        if self.opt.return_home and self.home is not None and self.q is not None:
            n = len(self.plan_actions)
            self.step, self.step_text, self.traj_name = n, "(end of plan)", ""
            self._rec = max(0, n - 1)
            self.pending = []
            mv = self.begin("ReturnHome", "Free move back to the home configuration")
            self.free_to(mv, self.home, "Free move to home")
            for name, tag, mvs in self.pending:
                self.actions.append(ProcessAction(name, tag, n, "(end of plan)", tuple(mvs)))
        return self.actions

    def _step_key(self, i: int) -> tuple:
        a = self.plan_actions[i]
        return (a.name, tuple(a.args), self.trajectories[i] is None)

    def dispatch(self, a, traj: Mapping | None) -> None:
        n, args = a.name, a.args

        def need(k: int) -> None:
            if len(args) < k:
                raise self.fail(f"expected at least {k} arguments, found {len(args)}")

        if n == "pick_gripper_from_storage":
            need(1)
            self.pick_from_storage(self.tool_id(args[0], "gripper"), "gripper")
        elif n == "place_gripper_to_storage":
            need(1)
            self.place_to_storage(self.tool_id(args[0], "gripper"), "gripper")
        elif n == "pick_clamp_from_storage":
            need(1)
            self.pick_from_storage(self.tool_id(args[0], "clamp"), "clamp")
        elif n == "place_clamp_to_storage":
            need(1)
            self.place_to_storage(self.tool_id(args[0], "clamp"), "clamp")
        elif n == "attach_clamp_to_joint":
            need(3)
            self.attach_clamp(self.tool_id(args[0], "clamp"), self.joint_key(args[1], args[2]), traj)
        elif n == "detach_clamp_from_joint":
            need(3)
            self.detach_clamp(self.tool_id(args[2], "clamp"), self.joint_key(args[0], args[1]), traj)
        elif n in ASSEMBLE:
            need(1)
            gripper = self.tool_id(args[1], "gripper") if len(args) >= 2 else None
            self.assemble(self.beam(args[0]), gripper, traj)
        else:
            raise self.fail(f"expected one of the assembly actions (paper Table 2), found '{n}'")


def run_process(cell, actions: Sequence, trajectories: Sequence[Mapping | None] = (), *, options: ProcessOptions | None = None,
                recorded: Sequence[Sequence[Mapping]] | None = None, pickups: Mapping | None = None,
                storage: Mapping | None = None, memo: ProcessMemo | None = None) -> RobotProcess:
    """Run (or replay) the robot process of ``actions`` on ``cell``; the :class:`RobotProcess` with
    its :attr:`~RobotProcess.actions` and :attr:`~RobotProcess.record`. Raises :class:`ProcessError`.
    ``memo``: a :class:`ProcessMemo` of earlier runs on the same motions (the same result, sooner)."""
    p = RobotProcess(cell, actions, trajectories, options=options, recorded=recorded, pickups=pickups, storage=storage)
    p.run_plan(memo)
    return p


__all__ = ["ProcessAction", "ProcessError", "ProcessMemo", "ProcessMove", "ProcessOptions", "RECORD_KINDS", "RobotProcess", "Signal",
           "pickup_interfaces", "pickup_poses", "pickup_segment", "run_process", "storage_frame", "storage_segment"]
