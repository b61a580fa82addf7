"""Expansion: plan actions → robot actions → movements, with every motion computed.

Each plan action becomes the robot actions of the real process (see the
reference process log of the case study): tool pick and place at the rack,
beam pick-up at the station, the beam's placement (with clamps: advance into
the jaws, jaws touch, robot and clamps move together), clamp placement on and
removal from joints, operator steps. Every linear segment is computed with the
geometry layer (the functions the TAMP streams use) unless the plan carries
the action's certified trajectory; advance and retract of one step share one
segment (run forwards and backwards), and a free move planned with
RRT-Connect joins each segment to the next, so consecutive movements meet at
the same configuration.

The expander tracks the construction state (assembled beams, clamps on joints,
the tool on the changer, the held beam) and refuses a plan that does not fit
it, naming the plan step (:class:`~robarch.export.model.ExportError`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from robarch.errors import Problem
from robarch.export.model import SPEEDS, ZONES, ExportError, IOEvent, Movement, Program, RobotAction
from robarch.plans import Action, Plan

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
#: extensions (mm) of the previous motion's end and the next motion's start, with the gantry, for a free move
EXTEND = (300.0, 600.0, 1000.0, 2000.0, 3000.0)
#: gantry lifts (mm above the higher end; None: the top of travel) tried for a free move before RRT-Connect
LIFTS = (0.0, 500.0, 1000.0, None)
#: a straight free-move segment is checked at every COARSE-th point first, then at the others
COARSE = 8

ASSEMBLE = ("assemble_beam", "assemble_beam_by_clamping_method", "assemble_beam_by_screwing_method",
            "assemble_beam_by_ground_connection")


@dataclass(frozen=True, slots=True)
class ExpandOptions:
    seed: int = 0
    n_gantry: int = 12
    transit_iterations: int = 1500
    transit_retries: int = 4
    return_home: bool = True
    #: clamp detaches computed here (plans without trajectories) get the geometry's way out, as the TAMP streams'
    escape: bool = True


@dataclass(frozen=True, slots=True, eq=False)
class PlanInput:
    """A plan with optional per-action trajectories (``Trajectory.to_dict()`` layout) and its metadata."""

    plan: Plan
    trajectories: tuple[Mapping | None, ...] = ()
    source: Mapping[str, object] = field(default_factory=dict)


# -- signals: names are the writer-independent identifiers of the cell's I/O
def tc_lock(locked: bool) -> tuple[IOEvent, ...]:
    v = 1.0 if locked else 0.0
    return (IOEvent("set", "doTCLock", v), IOEvent("wait_input", "diTCLocked", v))


def tool_gripper(close: bool) -> tuple[IOEvent, ...]:
    return (IOEvent("set", "doGripper", 1.0 if close else 0.0), IOEvent("wait_time", "", GRIPPER_WAIT))


def clamp_signal(clamp: str, what: str) -> str:
    return f"doCl_{clamp}_{what}"


def clamp_done(clamp: str) -> str:
    return f"diCl_{clamp}_Done"


class _Expander:
    """Builds the robot actions of one plan; holds the construction state while it goes."""

    def __init__(self, cell, plan_input: PlanInput, options: ExpandOptions) -> None:
        from robarch.geometry.collision import attach_beam, attach_tool  # noqa: F401  (geometry is heavy)

        self.cell = cell
        self.design = cell.design
        self.kin = cell.kin
        self.model = cell.model
        self.opt = options
        self.rng = np.random.default_rng(options.seed)
        self.input = plan_input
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
        self._gantry_map = None
        self._seg_checker = None  # the checker self._seg_cache holds straight_free results for
        self._seg_cache: dict = {}
        self.home: np.ndarray | None = None
        # output
        self.actions: list[RobotAction] = []
        self.pending: list[tuple[str, str, list[Movement]]] = []  # name, tag, movements (current plan step)
        self.step = 0
        self.step_text = ""
        self.traj_name = ""  # the PDDL trajectory object of the current plan step, if any

    # ---------------------------------------------------------------- helpers
    def fail(self, message: str) -> ExportError:
        return ExportError([Problem(f"plan step {self.step + 1} {self.step_text}", message)])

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
        from robarch.geometry.collision import attach_beam, attach_tool

        out = []
        if tool and self.tool is not None:
            out.append(attach_tool(self.tool, self.cell.tool_model(self.tool)))
        if beam and self.held is not None and self.tool is not None:
            out.append(attach_beam(self.design.beam(self.held), self.cell.tool_model(self.tool), self.grasp))
        return out

    def attached_ids(self) -> tuple[str, ...]:
        return tuple(x for x in (self.tool, self.held) if x is not None)

    def checker(self, *, extra_on_robot: Sequence[str] = (), attached=None, allowed=(), at_pickup: str | None = None):
        from robarch.geometry.collision import CollisionChecker

        on_robot = [t for t in (self.tool, *extra_on_robot) if t is not None]
        scene = self.cell.scene(assembled=list(self.assembled), clamps=dict(self.clamps), on_robot=on_robot, at_pickup=at_pickup)
        att = self.attached() if attached is None else attached
        return CollisionChecker(self.model, scene, attached=att, allowed=list(allowed))

    def target(self, q: np.ndarray) -> np.ndarray:
        return self.model.fk(q)[self.ti]

    def motion(self, kind: str, tag: str, q: np.ndarray, speed: str, *, io=(), io_after=(), attached=None) -> Movement:
        q = np.asarray(q, dtype=float)
        return Movement("", kind, tag, q, self.target(q[-1]), speed, ZONES[speed], tuple(io), tuple(io_after),
                        attached=self.attached_ids() if attached is None else tuple(attached))

    def step_mv(self, kind: str, tag: str, *, io=(), prompt: str = "", payload: float | None = None) -> Movement:
        return Movement("", kind, tag, io=tuple(io), prompt=prompt, attached=self.attached_ids(), payload_kg=payload)

    def begin(self, name: str, tag: str) -> list[Movement]:
        mv: list[Movement] = []
        self.pending.append((name, tag, mv))
        return mv

    def linear(self, result, what: str) -> np.ndarray:
        if not result.ok:
            where = f" ({result.robot_part} with {result.obstacle})" if getattr(result, "robot_part", None) else ""
            raise self.fail(f"{what}: {result.reason.value}: {result.message}{where}")
        return np.asarray(result.q, dtype=float)

    def segment(self, on_flange: np.ndarray, direction: np.ndarray, distance: float, checker, what: str) -> np.ndarray:
        """A linear segment ending at ``on_flange``, arriving along ``direction``."""
        from robarch.geometry.motions import linear_motion
        from robarch.geometry.transforms import translation

        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        start = translation(-distance * d) @ on_flange
        G = self.kin.sample_gantry(on_flange, self.rng, self.opt.n_gantry)
        return self.linear(linear_motion(self.kin, checker, start, d, distance, gantry=G, label=what), what)

    def free_to(self, mv: list[Movement], q_goal: np.ndarray, tag: str, *, goal_dir: np.ndarray | None = None) -> None:
        """Append a free move from the current configuration to ``q_goal``: the straight joint-space
        line where it is collision-free (checked at the transit planner's resolution), else up, across
        and down with the gantry at the top of its travel, else RRT-Connect."""
        from robarch.geometry.motions import transit_motion

        q_goal = np.asarray(q_goal, dtype=float)
        checker = self.checker()
        if self.q is None:
            self.home = self.home_for(q_goal, checker)
            self.q = self.home
        if np.max(np.abs(q_goal - self.q)) < 1e-9 or self.straight_free(self.q, q_goal, checker):
            path = np.stack([self.q, q_goal])
        elif (via := self.via_gantry(self.q, q_goal, checker, self.q_dir, goal_dir)) is not None:
            path = via
        else:
            last = None
            # RRT-Connect between the farthest free extensions of the retreat and the approach (out of
            # the structure: an easier search), alternating with the plain ends
            s_far, g_far = self.extensions(self.q, q_goal, checker, self.q_dir, goal_dir)
            far = [self.q, s_far[-1][1], g_far[-1][1], q_goal] if len(s_far) + len(g_far) > 2 else None
            for k in range(self.opt.transit_retries):
                a, b = (far[1], far[2]) if far is not None and k % 2 == 0 else (self.q, q_goal)
                # fresh searches of the same size: a failed RRT-Connect costs the square of its
                # iterations (the nearest-node search is linear in the tree), a restart only their number
                r = transit_motion(self.kin, checker, a, b, self.rng, max_iterations=self.opt.transit_iterations, label=tag)
                if r.ok:
                    found = np.asarray(r.q, dtype=float)
                    if far is not None and k % 2 == 0:  # the straight extensions at both ends
                        found = np.concatenate([self.q[None], found, q_goal[None]])
                    break
                last = r
            else:
                where = f" ({last.robot_part} with {last.obstacle})" if last.robot_part else ""
                cause = ""
                if "start in collision" in last.message and self.q_from:
                    cause = f"; the start is the end of {self.q_from}"
                elif "goal in collision" in last.message and self.goal_from:
                    cause = f"; the goal is the start of {self.goal_from}"
                raise self.fail(f"free move '{tag}': {last.reason.value}: {last.message}{where}{cause}")
            path = found
            path[0], path[-1] = self.q, q_goal
            path = self.simplify(path, checker)
        mv.append(self.motion("free", tag, path, "transit"))
        self.q = q_goal
        self.q_from = f"free move '{tag}'"
        self.q_dir = None

    def straight_free(self, a: np.ndarray, b: np.ndarray, checker) -> bool:
        """Whether the straight joint-space segment a→b is collision-free at the transit planner's
        resolution (40 mm, 0.05 rad), both ends included. Remembered per checker (a free move's
        staged candidates share most of their segments)."""
        a, b = np.asarray(a, float), np.asarray(b, float)
        if self._seg_checker is not checker:
            self._seg_checker, self._seg_cache = checker, {}
        key = (a.tobytes(), b.tobytes())
        hit = self._seg_cache.get(key)
        if hit is not None:
            return hit
        res = np.where(self.model.joint_prismatic, 1.0 / 40.0, 1.0 / 0.05)
        k = max(1, int(np.ceil(np.max(np.abs((b - a) * res)))))
        t = np.linspace(0.0, 1.0, k + 1)[:, None]
        Q = a[None] + t * (b - a)[None]
        # every 8th point first: most candidate segments of a staged free move collide, and a coarse
        # pass finds that at an eighth of the cost; a free segment has all its points checked either way
        coarse = np.zeros(len(Q), dtype=bool)
        coarse[::COARSE] = True
        coarse[-1] = True
        free = not checker.colliding(Q[coarse]).any()
        if free and not coarse.all():
            free = not checker.colliding(Q[~coarse]).any()
        self._seg_cache[key] = free
        return free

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
        for L in EXTEND:
            if a_dir is not None and (s := self.gantry_shift(a, L * a_dir)) is not None and self.straight_free(a, s, checker):
                starts.append((L, s))
            if b_dir is not None and (g := self.gantry_shift(b, -L * b_dir)) is not None and self.straight_free(g, b, checker):
                goals.append((L, g))
        return starts, goals

    def via_gantry(self, a: np.ndarray, b: np.ndarray, checker, a_dir, b_dir) -> np.ndarray | None:
        """A free move of straight joint-space segments: first, with the gantry alone, on along the
        direction the previous motion ended in (``a_dir``) and back along the one the next motion starts
        in (``b_dir``) by 0 to 3000 mm (:data:`EXTEND`), the approach and retreat lines extended; between
        those, straight or up-across-down (:meth:`via_top`). The shortest extensions that work."""
        starts, goals = self.extensions(a, b, checker, a_dir, b_dir)
        for _, s, g in sorted(((ls + lg, s, g) for ls, s in starts for lg, g in goals), key=lambda x: x[0]):
            mid = np.stack([s, g]) if self.straight_free(s, g, checker) else self.via_top(s, g, checker)
            if mid is not None:
                path = np.concatenate([a[None], mid, b[None]])
                keep = [0] + [i for i in range(1, len(path)) if np.max(np.abs(path[i] - path[i - 1])) > 1e-9]
                if keep[-1] != len(path) - 1:
                    keep[-1] = len(path) - 1  # the goal itself, exactly
                return path[keep]
        return None

    def via_top(self, a: np.ndarray, b: np.ndarray, checker) -> np.ndarray | None:
        """Up, across, down: the gantry raised above both ends (by 0, 500, 1000 mm, then to the top of
        its travel, the home height), moved across (all joints together, else the gantry before the arm,
        else the arm before the gantry) and lowered: straight joint-space segments, the lowest lift
        whose segments are all free; ``None`` if none is."""
        gz = [j for j in self.kin.gantry_joints if self.model.joint_names[j].endswith("z")]
        if not gz:
            return None
        top = {j: self.model.upper[j] - 1.0 for j in gz}
        gantry = np.zeros(self.model.dof, dtype=bool)
        gantry[list(self.kin.gantry_joints)] = True
        for lift in LIFTS:
            a1, b1 = a.copy(), b.copy()
            for j in gz:
                a1[j] = b1[j] = top[j] if lift is None else min(top[j], max(a[j], b[j]) + lift)
            # across: all joints at once, or the gantry first and the arm at the far end, or the arm first
            for across in ([], [np.where(gantry, b1, a1)], [np.where(gantry, a1, b1)]):
                path = np.stack([a, a1, *across, b1, b])
                if all(self.straight_free(p, q, checker) for p, q in zip(path[:-1], path[1:])):
                    keep = [0] + [i for i in range(1, len(path) - 1) if np.max(np.abs(path[i] - path[i - 1])) > 1e-9] + [len(path) - 1]
                    return path[keep]
        return None

    def simplify(self, path: np.ndarray, checker) -> np.ndarray:
        """Keep the fewest waypoints whose straight joint-space segments stay collision-free."""

        def free(a: np.ndarray, b: np.ndarray) -> bool:
            return self.straight_free(a, b, checker)

        keep = [0]
        i = 0
        n = len(path)
        while i < n - 1:
            j = n - 1
            while j > i + 1 and not free(path[i], path[j]):
                j = (i + 1 + j) // 2 if j - i > 8 else j - 1
            keep.append(j)
            i = j
        return path[keep]

    def home_for(self, q_first: np.ndarray, checker) -> np.ndarray:
        """Home: the first configuration with the gantry raised to the top of its travel, if that is free."""
        home = q_first.copy()
        gz = [j for j in self.kin.gantry_joints if self.model.joint_names[j].endswith("z")]
        for j in gz:
            home[j] = self.model.upper[j] - 1.0
        if gz and not checker.colliding(home[None])[0] and self.model.within_limits(home):
            return home
        return q_first.copy()

    def run(self, mv: list[Movement], kind: str, tag: str, path: np.ndarray, speed: str, *, source: str = "", **kw) -> None:
        """Append a motion along ``path``, joined to the current configuration by a free move if needed.

        ``source`` names where the path comes from (a plan trajectory, reversed or not), for the
        diagnosis of a free move that cannot start or end there.
        """
        what = f"'{tag}'" + (f" ({source})" if source else "")
        if self.q is None or np.max(np.abs(path[0] - self.q)) > 1e-6:
            self.goal_from = what
            self.free_to(mv, path[0], f"Free move before: {tag}", goal_dir=self.direction(path[0], path[1]))
        mv.append(self.motion(kind, tag, path, speed, **kw))
        self.q = path[-1]
        self.q_from = what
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
        interface's -z with the gantry still (:meth:`axis_retract`), under the same rule.

        The advance was checked with the object carried; run backwards without it, a robot link or the
        tool can sweep through the place the object now occupies (a beam slid along its axis into a
        notch leaves the gripper body around it). The free move that follows starts where this stops.
        """
        # where it let go: the gripper on the beam, or the tool changer on the clamp it unlocked
        touching = [self.tool] if self.tool is not None else ["tool_changer", "tool_interface"]
        keep, i = self.usable_prefix(path, released, touching)
        if keep is not None:
            return keep
        back, _ = self.usable_prefix(self.axis_retract(), released, touching)
        if back is not None:
            return back
        hits = self.checker().check(path[i])
        h = str(hits[0]) if hits else "collision"
        raise self.fail(f"{what}: waypoint {i + 1} of {len(path)} in collision: {h}; the retract is the reverse of "
                        f"the plan's motion, which was checked with {released} carried, not in place, and no straight "
                        f"retract along the tool axis is free either")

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
        from robarch.geometry.motions import flange_for_interface, polyline_waypoints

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

    # ---------------------------------------------------------------- tool rack
    def storage_segment(self, tool_id: str, *, with_tool: bool) -> np.ndarray:
        """The segment from the storage approach frame to the docked pose (tool attached while checked)."""
        from robarch.geometry.collision import attach_tool
        from robarch.geometry.motions import flange_for_interface
        from robarch.geometry.transforms import frame_matrix

        S = frame_matrix(self.cell.tool(tool_id).storage)
        on = flange_for_interface(self.kin, S)
        carried = [] if self.tool == tool_id else [tool_id]
        checker = self.checker(extra_on_robot=carried, attached=[attach_tool(tool_id, self.cell.tool_model(tool_id))] + self.attached(tool=False))
        return self.segment(on, S[:3, 2], STORAGE_DISTANCE, checker, f"storage of {tool_id}")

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
        from robarch.geometry.motions import clamp_attach

        if self.tool != clamp:
            found = self.tool_label(self.tool) if self.tool else "none"
            raise self.fail(f"expected clamp '{clamp}' on the robot, found {found}")
        if key[1] in self.assembled:
            raise self.fail(f"expected joint {key[0]}-{key[1]} open (its later beam not yet assembled), found '{key[1]}' assembled")
        if traj is not None:
            path = self.plan_trajectory(traj)
            side = (traj.get("details") or {}).get("side")
        else:
            r = clamp_attach(self.cell, key, self.rng, clamp_id=clamp, assembled=list(self.assembled),
                             other_clamps=dict(self.clamps), n_gantry=self.opt.n_gantry)
            path = self.linear(r, f"attach clamp {clamp} on {key[0]}-{key[1]}")
            side = r.details.get("side")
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
        back = self.clear_retract(path[::-1], released=clamp, what=f"'{tag}'")
        self.run(mv, "linear", tag, back, "approach", source=self.source(traj, backwards=True))

    def detach_clamp(self, clamp: str, key, traj: Mapping | None) -> None:
        from robarch.geometry.motions import clamp_detach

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
            r = None
            # with its way out (the geometry's escape, in this very scene), else the retreat alone
            for escape in ((True, False) if self.opt.escape else (False,)):
                r = clamp_detach(self.cell, key, self.rng, clamp_id=clamp, placement=placement, assembled=list(self.assembled),
                                 other_clamps=others, n_gantry=self.opt.n_gantry, escape=escape)
                if r.ok:
                    break
            path = self.linear(r, f"detach clamp {clamp} from {key[0]}-{key[1]}")
            details = r.details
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
                               io=(IOEvent("set", clamp_signal(clamp, "Open"), 1.0), IOEvent("wait_input", clamp_done(clamp), 1.0))))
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
        """Pickup poses of the beam (box centre), the grasped face up first."""
        from robarch.geometry.transforms import frame_matrix, pose, rot_x

        F = frame_matrix(self.design.pickup_station)
        faces = {"+z": (0, 0, 1), "-z": (0, 0, -1), "+y": (0, 1, 0), "-y": (0, -1, 0)}
        n = np.asarray(faces[grasp.face], dtype=float)
        cands = [F @ pose(rot_x(k * np.pi / 2)) for k in range(4)]
        return sorted(cands, key=lambda P: -round(float((P[:3, :3] @ n)[2]), 6))

    def assemble(self, beam_id: str, gripper: str | None, traj: Mapping | None) -> None:
        from robarch.geometry.collision import attach_beam, attach_tool
        from robarch.geometry.motions import assembly_approach, flange_for_interface
        from robarch.geometry.transforms import inverse

        if beam_id in self.assembled:
            raise self.fail(f"expected beam '{beam_id}' not yet assembled, found it assembled")
        beam = self.design.beam(beam_id)
        clamps_here = {c: p for c, p in self.clamps.items() if p.joint[1] == beam_id}
        if beam.method == "clamped" and len(self.design.joints_into(beam_id)) and not clamps_here:
            needed = [j for j in self.design.clamped_joints() if j.later == beam_id and j.earlier in self.assembled]
            if needed and any(a.name.startswith("attach_clamp") for a in self.input.plan.actions):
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
            r = assembly_approach(self.cell, beam_id, self.rng, assembled=list(self.assembled), clamps=clamps_here,
                                  gripper_id=g, n_gantry=self.opt.n_gantry)
            path = self.linear(r, f"assemble {beam_id}")
            gname = r.details.get("grasp")
        grasps = self.cell.grasps(beam_id, beam.gripper_type)
        grasp = next((x for x in grasps if x.name == gname), grasps[0])
        blabel = f"Beam ('{beam_id}')"
        glabel = f"Gripper ('{g}')"
        mass = self.beam_mass(beam_id)
        # operator loads the beam; the robot picks it up with the assembly grasp, grasped face up
        pick_path = None
        last = None
        from robarch.geometry.motions import linear_motion  # noqa: F401
        for P in self.pickup_pose(beam_id, grasp):
            I = P @ inverse(grasp.beam_in_tool)
            on = flange_for_interface(self.kin, I)
            held = [attach_tool(g, gm), attach_beam(beam, gm, grasp)]
            checker = self.checker(attached=held, allowed=[(beam_id, "pickup_table")])
            try:
                pick_path = self.segment(on, I[:3, 2], PICKUP_DISTANCE, checker, f"pick up {beam_id}")
                break
            except ExportError as exc:
                last = exc
        if pick_path is None:
            assert last is not None
            raise last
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
            touch = tuple(e for c in cl for e in (IOEvent("set", clamp_signal(c, "Touch"), 1.0), IOEvent("wait_input", clamp_done(c), 1.0)))
            mv.append(self.step_mv("clamp_jaw", f"Clamps [{names}] close slightly to touch {blabel}", io=touch))
            start = tuple(IOEvent("set", clamp_signal(c, "Sync"), 1.0) for c in cl)
            done = tuple(e for c in cl for e in (IOEvent("wait_input", clamp_done(c), 1.0), IOEvent("set", clamp_signal(c, "Sync"), 0.0)))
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
            start = tuple(IOEvent("set", f"doSd_{s}_Run", 1.0) for s in sd)
            done = tuple(e for s in sd for e in (IOEvent("wait_input", f"diSd_{s}_Done", 1.0), IOEvent("set", f"doSd_{s}_Run", 0.0)))
            self.run(mv, "screwdriver_sync_linear", f"Robot and screwdrivers [{names}] move synchronously to screw {blabel}", path[k:], "precise",
                     io=start, io_after=done)
            tighten = tuple(e for s in sd for e in (IOEvent("set", f"doSd_{s}_Tighten", 1.0), IOEvent("wait_input", f"diSd_{s}_Done", 1.0)))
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
        back = self.clear_retract(path[::-1], released=beam_id, what=f"'{tag}'")
        self.run(mv, "linear", tag, back, "approach", source=self.source(traj, backwards=True))
        # back up the way in where the whole approach was retracted and that way is clear with the beam in place
        if entry is not None and len(back) == len(path):
            up = entry[::-1]
            checker = self.checker()
            if all(self.straight_free(a, b, checker) for a, b in zip(up[:-1], up[1:])):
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
    def expand(self) -> list[RobotAction]:
        plan = self.input.plan
        trajs = list(self.input.trajectories) + [None] * (len(plan.actions) - len(self.input.trajectories))
        beam_of_step: list[tuple[int, str]] = []
        for i, a in enumerate(plan.actions):
            self.step, self.step_text = i, str(a)
            self.traj_name = a.args[-1] if trajs[i] is not None and a.args else ""
            self.pending = []
            self.dispatch(a, trajs[i])
            for name, tag, mvs in self.pending:
                beam_of_step.append((i, name))
                self.actions.append(RobotAction(len(self.actions), name, tag, "", i, str(a), tuple(mvs)))
        if self.opt.return_home and self.home is not None and self.q is not None:
            self.step, self.step_text = len(plan.actions), "(end of plan)"
            self.pending = []
            mv = self.begin("ReturnHome", "Free move back to the home configuration")
            self.free_to(mv, self.home, "Free move to home")
            for name, tag, mvs in self.pending:
                self.actions.append(RobotAction(len(self.actions), name, tag, "", len(plan.actions), "(end of plan)", tuple(mvs)))
        return self.actions

    def dispatch(self, a: Action, traj: Mapping | None) -> None:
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


def _assign_ids_and_beams(actions: list[RobotAction], order: Sequence[str]) -> tuple[RobotAction, ...]:
    """Movement ids A{action}_M{movement}; each action belongs to the next beam assembled at or after it."""
    owner: list[str] = [""] * len(actions)
    nxt = ""
    for i in range(len(actions) - 1, -1, -1):
        a = actions[i]
        if a.name in ("BeamPlacementWithClamps", "BeamPlacementWithoutClamps", "AssembleBeamWithScrewdrivers"):
            nxt = _beam_in(a)
        owner[i] = nxt
    last = next((o for o in reversed(owner) if o), "")
    # trailing actions (after the last placement): the last beam; retract/removal after a placement: that beam
    cur = ""
    out = []
    for i, a in enumerate(actions):
        if a.name in ("BeamPlacementWithClamps", "BeamPlacementWithoutClamps", "AssembleBeamWithScrewdrivers"):
            cur = _beam_in(a)
            b = cur
        elif a.name in ("RetractGripperFromBeam", "OperatorRemoveScrewdriver"):
            b = cur
        else:
            b = owner[i] or last
        mvs = tuple(_with_id(m, f"A{a.index}_M{k}") for k, m in enumerate(a.movements))
        out.append(RobotAction(a.index, a.name, a.tag, b, a.plan_index, a.plan_action, mvs))
    return tuple(out)


def _beam_in(a: RobotAction) -> str:
    tag = a.tag
    s = tag.index("Beam ('") + len("Beam ('")
    return tag[s: tag.index("')", s)]


def _with_id(m: Movement, mid: str) -> Movement:
    return Movement(mid, m.kind, m.tag, m.q, m.target, m.speed, m.zone, m.io, m.io_after, m.prompt, m.attached, m.payload_kg, m.end_fine)


def expand(cell, plan_input: PlanInput, *, options: ExpandOptions | None = None) -> Program:
    """Expand a plan on a :class:`~robarch.geometry.Workcell` into a :class:`Program`.

    Raises :class:`ExportError` naming the plan step when the plan does not fit
    the construction state or a motion cannot be found.
    """
    opt = options or ExpandOptions()
    ex = _Expander(cell, plan_input, opt)
    actions = ex.expand()
    order = tuple(ex.assembled)
    progs = _assign_ids_and_beams(actions, order)
    home = ex.home if ex.home is not None else np.clip(np.zeros(cell.model.dof), cell.model.lower, cell.model.upper)
    return Program(
        design=cell.design.name,
        robot=cell.model.name,
        model=cell.model,
        kin=cell.kin,
        home=home,
        actions=progs,
        beams=order,
        source={**dict(plan_input.source), "seed": opt.seed},
        payloads={b: round(ex.beam_mass(b), 3) for b in order},
    )


__all__ = ["ExpandOptions", "PlanInput", "SPEEDS", "expand"]
