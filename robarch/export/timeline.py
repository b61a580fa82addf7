"""The plan as it unfolds in time: robot configuration and every object's pose at any robot minute.

A :class:`Replay` is built from an exported :class:`~robarch.export.model.Program`
(every movement of every robot action, with its joint waypoints) and a time
allocation:

* **Measured durations stretched over each action.** Each plan action takes its
  measured average duration (``robarch.durations/1``, priced with the same
  timing model as ``compare``); the robot actions it expands into share that
  time in proportion to their own measured durations (``robot_actions_s``) where
  the file has all of them, else in proportion to the speed-class estimate of
  :mod:`robarch.export.timing`; inside a robot action its movements share it in
  proportion to their estimates (motion time and waits; an operator step counts
  :data:`OPERATOR_S`), and a motion's waypoints in proportion to its segment
  times. So the timeline reads as robot minutes and adds up to the plan's
  priced minutes. Without durations every movement takes its estimate.
* The final return home (after the last plan action) takes its estimate.

Objects follow the construction state the movements carry: a tool or beam in
a movement's ``attached`` is held — it moves with the robot's tool interface
at a fixed offset (a tool's attachment frame is the interface; a beam's offset
is where it is let go at its final pose) — and stays where it was let go when
released. Beams appear at the pickup station when the operator loads them;
screwdrivers ride on the held beam from the operator's mounting until their
removal. Everything is in millimetres and **minutes**.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from robarch.export.model import Program
from robarch.export.timing import segment_times

#: nominal seconds of an operator step in the estimate (the measured durations take precedence)
OPERATOR_S = 5.0
#: largest joint change between two keys after subdivision (rad, mm): keeps interpolated
#: poses of held objects on the robot's joint-space path
MAX_STEP_RAD = 0.05
MAX_STEP_MM = 50.0

_ATTACH_SD = re.compile(r"Attach screwdriver (\S+) to joint (\S+)-(\S+) of beam (\S+);")
_REMOVE_SD = re.compile(r"Remove screwdriver (\S+) from joint (\S+)-(\S+) and")


@dataclass(frozen=True, slots=True)
class StepSpan:
    """One plan action on the timeline (``index`` 0-based; ``t0``/``t1`` minutes)."""

    index: int
    action: str
    name: str
    group: str
    t0: float
    t1: float
    seconds: float  # measured (or estimated) duration
    beams: tuple[str, ...] = ()
    tools: tuple[str, ...] = ()
    clearance_mm: float | None = None  # the certificate's smallest clearance in this step (None: not certified)

    @property
    def minutes(self) -> float:
        return self.t1 - self.t0

    @property
    def beam(self) -> str | None:
        return self.beams[0] if self.beams else None


@dataclass(frozen=True, slots=True)
class Segment:
    """An object's state over ``[t0, t1]``: ``hidden``, ``world`` (``pose`` in the world) or ``held``
    (``pose`` in the robot's tool-interface frame)."""

    t0: float
    t1: float
    mode: str
    pose: np.ndarray
    where: str = ""  # world segments: "storage", "pickup", "final", "joint b1-b3"


@dataclass(frozen=True, slots=True, eq=False)
class Track:
    """One object (beam, tool) of the cell: its boxes (object frame, mm) and its segments in time order."""

    id: str
    kind: str  # beam | gripper | clamp | screwdriver
    type: str
    boxes: tuple  # robarch.geometry.tools.Box
    segments: tuple[Segment, ...]

    def segment_at(self, t: float) -> Segment:
        for s in self.segments:
            if t <= s.t1:
                return s
        return self.segments[-1]


@dataclass(frozen=True, slots=True)
class MovementSpan:
    action: int  # index into program.actions
    movement: int  # index into the action's movements
    t0: float
    t1: float


@dataclass(frozen=True, slots=True, eq=False)
class Replay:
    """The whole plan in time. ``times`` (K,) minutes strictly increasing, ``q`` (K, dof) joint keys."""

    program: Program
    times: np.ndarray
    q: np.ndarray
    steps: tuple[StepSpan, ...]
    tracks: Mapping[str, Track]
    movements: tuple[MovementSpan, ...]
    time_source: str  # "measured durations" | "speed-class estimate"
    plan_minutes: float  # the plan actions' priced (or estimated) minutes, return home excluded
    extra: Mapping[str, object] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        return float(self.times[-1]) if len(self.times) else 0.0

    def q_at(self, t: float) -> np.ndarray:
        """The joint configuration at minute ``t`` (linear between keys, as the robot moves between waypoints)."""
        T = self.times
        if t <= T[0]:
            return self.q[0].copy()
        if t >= T[-1]:
            return self.q[-1].copy()
        i = int(np.searchsorted(T, t, side="right")) - 1
        f = (t - T[i]) / (T[i + 1] - T[i])
        return (1 - f) * self.q[i] + f * self.q[i + 1]

    def interface_pose(self, q: np.ndarray) -> np.ndarray:
        m = self.program.model
        return m.fk(np.asarray(q, dtype=float))[..., m.link_index(m.tool_interface), :, :]

    def pose_at(self, object_id: str, t: float) -> np.ndarray | None:
        """World pose (mm) of an object at minute ``t``; None while hidden."""
        s = self.tracks[object_id].segment_at(t)
        if s.mode == "hidden":
            return None
        if s.mode == "held":
            return self.interface_pose(self.q_at(t)) @ s.pose
        return s.pose

    def step_at(self, t: float) -> StepSpan | None:
        for s in self.steps:
            if s.t0 <= t <= s.t1:
                return s
        return None

    def placement_time(self, beam_id: str) -> float:
        """The minute a beam is let go at its final pose (end of its last held segment)."""
        held = [s for s in self.tracks[beam_id].segments if s.mode == "held"]
        if not held:
            raise KeyError(f"beam {beam_id} is never held")
        return held[-1].t1

    def keys(self, *, max_rad: float = MAX_STEP_RAD, max_mm: float = MAX_STEP_MM) -> tuple[np.ndarray, np.ndarray]:
        """(times, q) with extra keys where consecutive keys differ by more than ``max_rad`` / ``max_mm``
        in some joint (linear in joint space: the same path)."""
        m = self.program.model
        lim = np.where(m.joint_prismatic, max_mm, max_rad)
        ts, qs = [self.times[:1]], [self.q[:1]]
        dq = np.abs(np.diff(self.q, axis=0)) / lim[None]
        n = np.maximum(1, np.ceil(dq.max(axis=1) - 1e-9)).astype(int) if len(dq) else np.zeros(0, int)
        for i in range(len(dq)):
            f = np.arange(1, n[i] + 1) / n[i]
            ts.append(self.times[i] + f * (self.times[i + 1] - self.times[i]))
            qs.append(self.q[i][None] + f[:, None] * (self.q[i + 1] - self.q[i])[None])
        return np.concatenate(ts), np.concatenate(qs)


# ---------------------------------------------------------------------------------------------
# building


def _events_seconds(events) -> float:
    from robarch.export.timing import WAIT_INPUT_S

    t = 0.0
    for e in events:
        if e.kind == "wait_time":
            t += e.value
        elif e.kind == "wait_input":
            t += WAIT_INPUT_S
    return t


def _estimate(program: Program, m) -> tuple[float, float, np.ndarray]:
    """(seconds before the motion, seconds after, segment seconds (K-1,)) of a movement's estimate."""
    if m.q is None:
        s = _events_seconds(m.io) + (OPERATOR_S if m.kind == "operator" else 0.0)
        return s, 0.0, np.zeros(0)
    return _events_seconds(m.io), _events_seconds(m.io_after), segment_times(program, m.q, m.speed)


def _measured_seconds(plan, design, durations) -> list[float] | None:
    if durations is None or plan is None or design is None:
        return None
    from robarch.baseline.pricing import price
    from robarch.plans import Plan

    return [price(Plan((a,)), design, durations).seconds() for a in plan.actions]


def _step_clearances(certificate: Mapping | None, n: int) -> list[float | None]:
    out: list[float | None] = [None] * n
    if not isinstance(certificate, Mapping):
        return out
    for p in certificate.get("pairs") or ():
        if not isinstance(p, Mapping) or p.get("contact_allowed"):
            continue
        k, c = p.get("step"), p.get("clearance_mm")
        if isinstance(k, int) and 0 <= k < n and isinstance(c, (int, float)):
            out[k] = float(c) if out[k] is None else min(out[k], float(c))
    return out


def build_replay(program: Program, cell, *, plan=None, durations=None, certificate: Mapping | None = None) -> Replay:
    """The :class:`Replay` of ``program`` on ``cell`` (a :class:`~robarch.geometry.Workcell`).

    ``plan`` (:class:`~robarch.plans.Plan`) and ``durations``
    (:class:`~robarch.baseline.durations.Durations`) give the measured time of
    each plan action; without them the speed-class estimate is used.
    ``certificate`` (the plan document's) gives each step's smallest clearance.
    """
    from robarch.plans import ACTION_GROUPS

    design = cell.design
    acts = program.actions
    est = [[_estimate(program, m) for m in a.movements] for a in acts]
    est_total = [sum(b + af + float(seg.sum()) for b, af, seg in e) for e in est]
    n_plan = len(plan.actions) if plan is not None else (max((a.plan_index for a in acts), default=-1) + 1)
    measured = _measured_seconds(plan, design, durations)
    robot_s = dict(durations.robot_actions) if durations is not None else {}
    # robot actions by plan step
    by_step: dict[int, list[int]] = {}
    for i, a in enumerate(acts):
        by_step.setdefault(a.plan_index, []).append(i)
    action_seconds = [0.0] * len(acts)
    step_seconds: dict[int, float] = {}
    for p, idx in by_step.items():
        if measured is not None and p < len(measured):
            D = measured[p]
            w = [robot_s.get(acts[i].name + "Action") for i in idx]
            if any(x is None for x in w) or sum(w) <= 0:
                w = [est_total[i] for i in idx]
            if sum(w) <= 0:
                w = [1.0] * len(idx)
            for i, x in zip(idx, w):
                action_seconds[i] = D * x / sum(w)
            step_seconds[p] = D
        else:
            for i in idx:
                action_seconds[i] = est_total[i]
            step_seconds[p] = sum(est_total[i] for i in idx)

    # times of every movement and of every waypoint
    times: list[float] = []
    qs: list[np.ndarray] = []
    spans: list[MovementSpan] = []
    step_t: dict[int, list[float]] = {}
    t = 0.0  # seconds
    q_cur = np.asarray(program.home, dtype=float)

    def key(tt: float, q: np.ndarray) -> None:
        if times and tt <= times[-1] + 1e-9:
            qs[-1] = q  # same instant: consecutive motions meet at the same configuration
            return
        times.append(tt)
        qs.append(q)

    key(0.0, q_cur)
    for i, a in enumerate(acts):
        total = est_total[i]
        scale = action_seconds[i] / total if total > 0 else 0.0
        n_mv = len(a.movements)
        even = action_seconds[i] / n_mv if (total <= 0 and n_mv) else 0.0
        a0 = t
        for k, m in enumerate(a.movements):
            before, after, seg = est[i][k]
            m0 = t
            scale_k = scale
            if total <= 0:  # nothing estimated (instants only): the action's time evenly over its movements
                scale_k = 1.0
                if m.q is None:
                    before, after = even, 0.0
                else:
                    before, after, seg = 0.0, 0.0, np.full(len(m.q) - 1, even / max(1, len(m.q) - 1))
            t += before * scale_k
            if m.q is not None:
                Q = np.asarray(m.q, dtype=float)
                key(t, Q[0])
                cum = np.concatenate([[0.0], np.cumsum(seg * scale_k)])
                if cum[-1] <= 0 and len(Q) > 1:
                    cum = np.linspace(0.0, 1e-6, len(Q))  # a motion of no length: an instant
                for j in range(1, len(Q)):
                    key(t + cum[j], Q[j])
                t += cum[-1]
                q_cur = Q[-1]
            t += after * scale_k
            key(t, q_cur)
            spans.append(MovementSpan(i, k, m0 / 60.0, t / 60.0))
        step_t.setdefault(a.plan_index, [a0, t])[1] = t

    T = np.asarray(times) / 60.0
    Q = np.asarray(qs)
    # steps
    beam_ids = {b.id for b in design.beams}
    tool_ids = {tt.id for tt in design.tools}
    clear = _step_clearances(certificate, n_plan)
    steps = []
    for p in sorted(step_t):
        if p >= n_plan:
            continue
        a0, a1 = step_t[p]
        if plan is not None:
            pa = plan.actions[p]
            name, text, args = pa.name, str(pa), pa.args
        else:
            text = acts[by_step[p][0]].plan_action
            name, args = text.strip("()").split()[0], tuple(text.strip("()").split()[1:])
        by_lower_b = {b.lower(): b for b in beam_ids}
        by_lower_t = {x.lower(): x for x in tool_ids}
        beams = tuple(by_lower_b[x.lower()] for x in args if x.lower() in by_lower_b)
        tools = tuple(by_lower_t[x.lower()] for x in args if x.lower() in by_lower_t)
        steps.append(StepSpan(p, text, name, ACTION_GROUPS.get(name, "other"), a0 / 60.0, a1 / 60.0, step_seconds.get(p, 0.0),
                              beams, tools, clear[p]))
    plan_minutes = sum(step_seconds.get(p, 0.0) for p in range(n_plan)) / 60.0
    replay = Replay(program, T, Q, tuple(steps), {}, tuple(spans),
                    "measured durations" if measured is not None else "speed-class estimate", plan_minutes)
    tracks = _tracks(replay, cell)
    return Replay(program, T, Q, replay.steps, tracks, replay.movements, replay.time_source, plan_minutes)


def _tracks(replay: Replay, cell) -> dict[str, Track]:
    """Every beam's and tool's segments, from the movements' attached objects and the operator steps."""
    from robarch.geometry.scene import beam_box, beam_pose
    from robarch.geometry.transforms import frame_matrix, inverse

    program = replay.program
    design = cell.design
    end = replay.duration
    # changes of the held set between consecutive movements (time: the boundary)
    held_now: tuple[str, ...] = ()
    grabs: dict[str, list[list]] = {}  # id -> [[t_grab, q_grab, t_release, q_release, where released]]
    q_prev = np.asarray(program.home, dtype=float)
    loads: dict[str, float] = {}
    sd_events: list[tuple[float, str, str, tuple[str, str], str]] = []  # t, kind, screwdriver, joint, beam
    for span in replay.movements:
        a = program.actions[span.action]
        m = a.movements[span.movement]
        att = tuple(m.attached)
        q0 = np.asarray(m.q[0], dtype=float) if m.q is not None else q_prev
        for x in att:
            if x not in held_now:
                grabs.setdefault(x, []).append([span.t0, q0, None, None, ""])
        for x in held_now:
            if x not in att:
                g = grabs[x][-1]
                g[2], g[3] = span.t0, q0
                mj = re.search(r"Joint \('([^']+)'\)", a.tag)
                g[4] = f"joint {mj.group(1)}" if a.name == "PlaceClampToStructure" and mj else (
                    "storage" if "Storage" in a.name else "")
        held_now = att
        if a.name == "LoadBeam":
            b = a.beam if a.beam else None
            mt = re.search(r"Beam \('([^']+)'\)", a.tag)
            if mt:
                b = mt.group(1)
            if b is not None:
                loads.setdefault(b, span.t0)
        if m.kind == "operator":
            ma = _ATTACH_SD.search(m.prompt)
            mr = _REMOVE_SD.search(m.prompt)
            if ma:
                sd_events.append((span.t1, "attach", ma.group(1), (ma.group(2), ma.group(3)), ma.group(4)))
            elif mr:
                sd_events.append((span.t1, "remove", mr.group(1), (mr.group(2), mr.group(3)), ""))
        if m.q is not None:
            q_prev = np.asarray(m.q[-1], dtype=float)
    for x in held_now:
        g = grabs[x][-1]
        g[2], g[3] = end, q_prev
    ip = replay.interface_pose

    tracks: dict[str, Track] = {}
    # beams
    beam_offset: dict[str, np.ndarray] = {}
    for b in design.beams:
        P = beam_pose(b)
        segs: list[Segment] = []
        gl = grabs.get(b.id, [])
        if gl:
            # the offset in the interface frame: where it is let go at its final pose (else at the last release)
            off = inverse(ip(gl[-1][3])) @ P
            beam_offset[b.id] = off
            t_load = min(loads.get(b.id, gl[0][0]), gl[0][0])
            pick = ip(gl[0][1]) @ off
            segs.append(Segment(0.0, t_load, "hidden", pick))
            segs.append(Segment(t_load, gl[0][0], "world", pick, "pickup"))
            for k, (t0, _, t1, q1, _w) in enumerate(gl):
                segs.append(Segment(t0, t1, "held", off))
                nxt = gl[k + 1][0] if k + 1 < len(gl) else end
                if t1 < end:
                    last = k == len(gl) - 1
                    segs.append(Segment(t1, nxt, "world", P if last else ip(q1) @ off, "final" if last else ""))
        else:
            segs.append(Segment(0.0, end, "hidden", P))
        tracks[b.id] = Track(b.id, "beam", "beam", (beam_box(b),), tuple(segs))
    # tools: stored at their rack frame until picked; where let go afterwards
    for tl in design.tools:
        kind = design.tool_type(tl.type).kind
        tm = cell.tool_model(tl.id)
        S = frame_matrix(tl.storage)
        segs = []
        t = 0.0
        pose = S
        where = "storage"
        events = sorted([(g[0], "grab", g) for g in grabs.get(tl.id, [])] +
                        [(e[0], e[1], e) for e in sd_events if e[2] == tl.id], key=lambda x: x[0])
        for te, what, e in events:
            if what == "grab":
                segs.append(Segment(t, e[0], "world", pose, where))
                segs.append(Segment(e[0], e[2], "held", np.eye(4)))
                t, pose, where = e[2], ip(e[3]), e[4]
            elif what == "attach":
                beam = e[4]
                j = design_joint_mount(cell, e[3])
                segs.append(Segment(t, te, "world", pose, where))
                rel = inverse(beam_pose(design.beam(beam))) @ j
                off = beam_offset.get(beam)
                t_rel = _release_time(grabs.get(beam, []))
                if off is not None and t_rel is not None and t_rel > te:
                    segs.append(Segment(te, t_rel, "held", off @ rel))
                    t = t_rel
                else:
                    t = te
                pose, where = j, f"joint {e[3][0]}-{e[3][1]}"
            elif what == "remove":
                segs.append(Segment(t, te, "world", pose, where))
                t, pose, where = te, S, "storage"
        segs.append(Segment(t, max(t, end), "world", pose, where))
        tracks[tl.id] = Track(tl.id, kind, tl.type, tuple(tm.boxes), tuple(segs))
    return tracks


def _release_time(gl: Sequence) -> float | None:
    return gl[-1][2] if gl else None


def design_joint_mount(cell, joint: tuple[str, str]) -> np.ndarray:
    """Where a screwdriver sits on a screwed joint: beside the joint frame (its +y), body along the contact normal."""
    from robarch.geometry.transforms import translation

    J = cell.joint_frame(tuple(joint))
    return J @ translation((0.0, 150.0, 0.0))
