"""Streams: the stream file's declarations bound to geometry callables.

A stream file (PDDLStream syntax, written by :mod:`robarch.generate`) declares
each stream's inputs, the facts they must satisfy (``:domain``), its outputs
and the facts it certifies. :func:`instances` enumerates the input tuples a
stream can be called on from the facts known so far; :func:`build_registry`
binds every declared stream name to a callable of a :class:`GeometryStreams`
object, in an explicit dict built per run.

Two kinds of callables:

* **samplers** (streams with outputs) return a generator; each ``next()``
  yields a new :class:`Motion` — another grasp, gantry position or IK branch —
  or stops when the sampler has no more solutions. Samplers check the robot
  against itself, the tool it carries, the static cell (platform, rack,
  pickup table) and the tools in storage only; movable objects are the
  business of the tests, as in the paper (section 4.3). A clamp try is the
  geometry's own :func:`~robarch.geometry.motions.clamp_attach` /
  :func:`~robarch.geometry.motions.clamp_detach` on the joint's one placement
  (two-leg retreat, no contact allowed, strict free end); a detach goes on
  with its way out (``escape``: the gantry alone, sideways if needed, then up
  to safe height above the structure, preferably clear of the finished structure; part
  of the trajectory, so the tests and the certificate check it in the scene of
  the plan step); an approach try
  checks its start with no contact allowed, as ``assembly_approach`` does, and
  starts with its way in (the escape from that start, reversed).
* **tests** (streams without outputs) answer whether a motion collides with
  one movable object: an assembled beam or a clamp sitting on a joint.

Every random choice draws from a generator spawned from the run's
``numpy.random.Generator`` in a fixed order, so a seed gives the same motions.
"""

from __future__ import annotations

import itertools
import zlib
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass

import numpy as np

from robarch.design.model import Design
from robarch.errors import InputError, Problem
from robarch.deadline import NO_DEADLINE, Deadline
from robarch.geometry import Attached, CollisionChecker, Scene, SceneObject, Workcell, attach_beam, attach_tool
from robarch.geometry.contacts import certify_motion, clamp_contacts, gripper_contacts
from robarch.geometry.motions import (
    FailureReason, MotionFailure, MotionResult, Trajectory, approach_way_in, clamp_attach, clamp_detach, flange_for_interface,
    linear_motion,
)
from robarch.geometry.process import pickup_segment, storage_segment
from robarch.geometry.scene import ClampPlacement, beam_box, beam_pose
from robarch.geometry.sweep import SweepBound
from robarch.geometry.transforms import inverse, translation
from robarch.pddl.ast import And, Atom, StreamDef, StreamFile

SAMPLER, TEST = "sampler", "test"


# ---------------------------------------------------------------------------------------------
# values


@dataclass(frozen=True, slots=True, eq=False)
class Motion:
    """One sampled motion: a trajectory object of the PDDL task and what it needs to be re-checked.

    ``attached`` and ``allowed`` rebuild the collision checker the sampler
    used (tool on the robot, held beam, contacts it may make); ``beam`` is
    the beam it assembles, ``joint`` the joint whose clamp it moves.
    ``free_end`` is the index of the waypoint where a free move joins the
    motion (0: the approach's start; -1: a detach's last waypoint); it is
    checked with no contact allowed, whatever ``allowed`` says.
    """

    name: str  # the PDDL object, e.g. "t12"
    stream: str
    inputs: tuple[str, ...]  # PDDL names
    kind: str  # assemble | attach | detach
    trajectory: Trajectory
    attached: tuple[Attached, ...]
    allowed: tuple[tuple[str, str], ...]
    beam: str | None = None  # design id
    joint: tuple[str, str] | None = None  # design ids
    free_end: int = 0

    @property
    def label(self) -> str:
        return self.trajectory.label

    @property
    def free_end_q(self) -> np.ndarray:
        return self.trajectory.q[self.free_end]


@dataclass(frozen=True, slots=True)
class Failure:
    """Why one sampler call found nothing (kept for the diagnosis)."""

    stream: str
    inputs: tuple[str, ...]
    label: str
    reason: str
    message: str
    robot_part: str | None = None
    obstacle: str | None = None


@dataclass(frozen=True, slots=True)
class Binding:
    """A stream name bound to a callable of its kind."""

    name: str
    kind: str  # sampler | test
    fn: Callable


# ---------------------------------------------------------------------------------------------
# instantiating stream declarations from facts


def _conj(f) -> list[Atom]:
    if isinstance(f, Atom):
        return [f]
    if isinstance(f, And):
        out: list[Atom] = []
        for p in f.parts:
            out.extend(_conj(p))
        return out
    raise InputError([Problem("stream", f"expected a conjunction of atoms in a stream's :domain, found {type(f).__name__}")])


def instances(stream: StreamDef, facts: Mapping[str, set[tuple[str, ...]]], *,
              deadline: Deadline = NO_DEADLINE) -> list[tuple[str, ...]]:
    """Input tuples (in the order of ``stream.inputs``) whose ``:domain`` atoms all hold in ``facts``.

    ``facts`` maps a predicate to its true argument tuples. Sorted, so the
    enumeration is deterministic. Raises :class:`~robarch.deadline.TimeLimitReached` once
    ``deadline`` passes (looked at every 256 partial bindings).
    """
    atoms = _conj(stream.domain)
    names = [v.name for v in stream.inputs]
    out: set[tuple[str, ...]] = set()
    seen = [0]
    deadline.check("listing the sampler instances")

    def join(i: int, b: dict[str, str]) -> None:
        seen[0] += 1
        if not seen[0] & 255:
            deadline.check("listing the sampler instances")
        if i == len(atoms):
            if all(n in b for n in names):
                out.add(tuple(b[n] for n in names))
            return
        a = atoms[i]
        for args in facts.get(a.predicate, ()):
            if len(args) != len(a.args):
                continue
            nb = dict(b)
            ok = True
            for t, v in zip(a.args, args):
                if t.startswith("?"):
                    if nb.setdefault(t, v) != v:
                        ok = False
                        break
                elif t != v:
                    ok = False
                    break
            if ok:
                join(i + 1, nb)

    join(0, {})
    return sorted(out)


def certified_facts(stream: StreamDef, inputs: tuple[str, ...], outputs: tuple[str, ...]) -> list[tuple[str, tuple[str, ...]]]:
    """The ``:certified`` atoms of one stream call with its inputs and outputs substituted."""
    b = {v.name: x for v, x in zip(stream.inputs, inputs)}
    b.update({v.name: x for v, x in zip(stream.outputs, outputs)})
    return [(a.predicate, tuple(b.get(t, t) for t in a.args)) for a in _conj(stream.certified)]


def stream_kind(stream: StreamDef) -> str:
    return SAMPLER if stream.outputs else TEST


# ---------------------------------------------------------------------------------------------
# geometry


@dataclass(slots=True)
class Counters:
    sampler_calls: int = 0
    samples: int = 0
    sampler_failures: int = 0
    collision_tests: int = 0
    collisions_found: int = 0
    waypoint_checks: int = 0


@dataclass(slots=True)
class _SamplerPrep:
    """What one sampler instance needs for a try: per variant (grasp, or the clamp's one placement)
    the carried objects, and ``attempt(variant, rng, n_gantry)`` that samples gantry positions and
    returns the geometry's result (a free motion whose free end is clear, or why not)."""

    label: str
    kind: str
    allowed: tuple[tuple[str, str], ...]
    attached: list  # tuple[Attached, ...] per variant
    attempt: Callable[[int, np.random.Generator, int], MotionResult]
    beam: str | None
    joint: tuple[str, str] | None
    extra: list  # details per variant
    required: tuple = ()  # obstacle keys assembled whenever the motion runs
    free_end: int = 0


class GeometryStreams:
    """The robarch streams for one design: samplers and collision tests with their caches.

    ``rng`` is the run's generator; each sampler instance draws from its own
    child generator, spawned in the order instances are first called.
    Tunables are keyword-only: approach ``distance`` of a beam, ``clamp_distance``
    of a clamp, Cartesian ``step``, gantry positions per try, and how many
    consecutive failed tries exhaust a sampler.
    """

    def __init__(
        self,
        cell: Workcell,
        rng: np.random.Generator,
        *,
        names: Mapping[str, str] | None = None,
        distance: float = 300.0,
        clamp_distance: float = 200.0,
        step: float = 25.0,
        n_gantry: int = 8,
        max_grasps: int = 16,
        patience: int = 3,
        extra_gantry: int = 36,
        grasp_offsets: tuple[float, ...] = (0.0, 250.0, -250.0, 500.0, -500.0),
        required: Mapping[str, frozenset[str]] | None = None,
        escape: bool = True,
        clearance: float = 0.0,
    ) -> None:
        #: mm every non-allowed pair keeps along every certified motion (the certificate's; tamp/certify.py)
        self.clearance = float(clearance)
        self.grasp_offsets = grasp_offsets
        #: a clamp detach carries its way out, an approach its way in: the geometry's escape (the gantry
        #: alone, sideways if needed, up to safe height above the structure) after the retreat / before the approach,
        #: tested and certified with the motion
        self.escape = escape
        #: beam id -> beams assembled in every plan before it (joint partial order, fixed order);
        #: samplers reject motions that hit them, since such a motion can never be used
        self.required = dict(required or {})
        self.cell = cell
        self.rng = rng
        self.distance = distance
        self.clamp_distance = clamp_distance
        self.step = step
        self.n_gantry = n_gantry
        self.max_grasps = max_grasps
        self.patience = patience
        #: gantry samples of the placement probe's last try on a clamp side
        self.extra_gantry = extra_gantry
        design: Design = cell.design
        ids = [b.id for b in design.beams] + [t.id for t in design.tools] + [t.id for t in design.tool_types]
        #: PDDL name -> design id (PDDL names are lower case)
        self.ids = dict(names) if names is not None else {i.lower(): i for i in ids}
        self.motions: dict[str, Motion] = {}
        self.failures: list[Failure] = []
        self.counters = Counters()
        self._placements: dict[tuple[str, str], ClampPlacement] = {}
        self._tests: dict[tuple[str, tuple[str, ...]], bool] = {}
        self._hits: dict[tuple[str, tuple[str, ...]], str | None] = {}
        self._obstacles: dict[tuple[str, ...], SceneObject] = {}
        self._next = itertools.count(1)
        #: (joint, detach) -> the prepared sampler and the motion the placement probe found with it
        self._probed: dict[tuple[tuple[str, str], bool], tuple[_SamplerPrep, Trajectory]] = {}
        #: (motion, clearance, carried ids, scene object ids) certified by a dense check (certify) ->
        #: (points checked, largest bound between them)
        self.dense_free: dict[tuple, tuple[int, float]] = {}
        #: (motion, its joint path, carried objects, allowed pairs, scene boxes) -> the clearance to each
        #: object over the motion (certify's achieved clearance: a pure function of those)
        self.clearance_memo: dict[tuple, dict[str, float]] = {}
        #: the robot process's station segments (plan and export take these): pick-up by (beam, grasp),
        #: storage by tool; found once each in the static cell (the certificate re-checks them in each step's scene)
        self.pickups: dict[tuple[str, str], np.ndarray] = {}
        self.storage: dict[str, np.ndarray] = {}
        self._stations: dict[tuple, MotionResult] = {}

    # -- names
    def did(self, name: str) -> str:
        return self.ids.get(name, name)

    def pddl(self, design_id: str) -> str:
        return design_id.lower()

    # -- movable obstacles
    def clamp_obstacle_id(self, joint: tuple[str, str]) -> str:
        return f"clamp@{joint[0]}-{joint[1]}"

    def placement(self, joint: tuple[str, str]) -> ClampPlacement:
        """The one placement a clamp takes on ``joint`` (attach, detach and tests agree on it).

        The first of the geometry's placements where both an attach and a detach
        motion exist among the beams always built at those times; else the first
        with an attach motion; else the geometry's first.
        """
        if joint in self._placements:
            return self._placements[joint]
        cell = self.cell
        j = cell.joint(joint)
        pls = cell.clamp_placements(j)
        cids = cell.tools_of_type(j.clamp_type)
        chosen = None
        found: dict[tuple[int, bool], tuple[_SamplerPrep, Trajectory]] = {}
        if cids and len(pls) > 1:
            probe = np.random.default_rng(0)
            attach_ok = []

            def works(i: int, pl: ClampPlacement, detach: bool, second: bool) -> bool:
                if (i, detach) in found:
                    return True
                prep = self._clamp_prep(j, cids[0], pl, detach=detach)
                tries = [(self.patience, self.extra_gantry)] if second else [(k, None) for k in range(self.patience)]
                for k, n in tries:
                    r = self._try(prep, k, probe, n)
                    if r.ok:  # kept: the sampler's first motion on this placement
                        found[(i, detach)] = (prep, r)
                        return True
                return False

            # patience tries per side; only when no side has both motions, one second round with more
            # gantry samples per side (as the geometry's clamp_attach does)
            for second in (False, True):
                for i, pl in enumerate(pls):
                    if works(i, pl, False, second):
                        if (i, pl) not in attach_ok:
                            attach_ok.append((i, pl))
                        if works(i, pl, True, second):
                            chosen = (i, pl)
                            break
                if chosen:
                    break
            chosen = chosen or (attach_ok[0] if attach_ok else None)
        i, pl = chosen or (0, pls[0])
        self._placements[joint] = pl
        for detach in (False, True):
            if (i, detach) in found:
                self._probed[(joint, detach)] = found[(i, detach)]
        return pl

    def obstacle(self, key: tuple[str, ...]) -> SceneObject:
        """A movable object as a scene object: ``(beam,)`` assembled, or ``(earlier, later)`` a clamp on that joint."""
        if key in self._obstacles:
            return self._obstacles[key]
        cell = self.cell
        if len(key) == 1:
            b = cell.design.beam(key[0])
            o = SceneObject(b.id, "beam", "assembled", beam_pose(b), (beam_box(b),))
        else:
            j = cell.joint(tuple(key))
            pl = self.placement(j.key)
            cid = cell.tools_of_type(j.clamp_type)[0]
            tm = cell.tool_model(cid)
            o = SceneObject(self.clamp_obstacle_id(j.key), "tool", "at_joint", pl.jaw @ tm.attach_in_jaw, tm.boxes, j.clamp_type, j.key)
        self._obstacles[key] = o
        return o

    # -- sampler preparation
    def _static_scene(self, on_robot: list[str], assembled: tuple = ()) -> Scene:
        """The static cell, the stored tools, and the beams built whenever the motion runs."""
        return self.cell.scene(assembled=[k[0] for k in assembled], clamps={}, on_robot=on_robot)

    def _rests_on_platform(self, beam_id: str, tolerance: float = 10.0) -> bool:
        """The beam's final box reaches down to the platform top (z = 0): it may touch it."""
        b = self.cell.design.beam(beam_id)
        T = beam_pose(b)
        half = np.asarray(b.extents, float) / 2
        lowest = T[2, 3] - float(np.abs(T[2, :3]) @ half)
        return lowest <= tolerance

    def _assembly_prep(self, beam_id: str, gtype: str, max_grasps: int | None = None, avoid: tuple[str, ...] = ()) -> _SamplerPrep | Failure:
        cell, design = self.cell, self.cell.design
        beam = design.beam(beam_id)
        label = f"assemble {beam_id}"
        gids = cell.tools_of_type(gtype)
        if not gids:
            return Failure("", (), label, FailureReason.INVALID.value, f"no tool of gripper type {gtype} in the design")
        gid = gids[0]
        gm = cell.tool_model(gid)
        neighbours = sorted({j.earlier for j in design.joints_into(beam_id)} | {j.later for j in design.joints if j.earlier == beam_id})
        allowed = [(beam_id, n) for n in neighbours]
        allowed += [(beam_id, self.clamp_obstacle_id(j.key)) for j in design.clamped_joints() if j.later == beam_id]
        if beam.method == "ground_connection" or self._rests_on_platform(beam_id):
            allowed.append((beam_id, "platform"))
        req = tuple((x,) for x in sorted(set(self.required.get(beam_id, ())) | set(avoid)))
        scene = self._static_scene([gid], req)
        d = cell.assembly_direction(beam_id)
        TB = cell.beam_pose(beam_id)
        variants, attached, extra = [], [], []
        grasps = cell.grasps(beam_id, gtype, offsets=self.grasp_offsets)
        # every face at the centre first, then the offsets (the geometry's order within each)
        grasps = sorted(grasps, key=lambda g: self.grasp_offsets.index(g.offset) if g.offset in self.grasp_offsets else 99)
        for g in grasps[: max_grasps or self.max_grasps]:
            att = (attach_tool(gid, gm), attach_beam(beam, gm, g))
            end = flange_for_interface(cell.kin, TB @ inverse(g.beam_in_tool))
            # the held beam may touch its neighbours (final pose); the approach's start, where the
            # free move ends, must be clear with no contact allowed (as in geometry's assembly_approach)
            variants.append([att, end, None, g])  # its two checkers are built on the variant's first try
            attached.append(att)
            extra.append({"grasp": g.name, "gripper": gid, "beam": beam_id})
        if not variants:
            return Failure("", (), label, FailureReason.INVALID.value, f"no grasp of {beam_id} for gripper type {gtype}")
        distance, kin, step = self.distance, cell.kin, self.step

        def attempt(v: int, rng: np.random.Generator, n: int) -> MotionResult:
            var = variants[v]
            att, end, checkers, grasp = var
            # the robot must be able to fetch the gripper and pick the beam up with this grasp
            station = self.storage_motion(gtype) or self.pickup_motion(beam_id, grasp, gid)
            if station is not None:
                return station
            if checkers is None:
                checkers = var[2] = (CollisionChecker(cell.model, scene, attached=att, allowed=allowed),
                                     CollisionChecker(cell.model, scene, attached=att))
            checker, strict = checkers
            G = kin.sample_gantry(end, rng, n)
            # with escape: the strict start and a way in to it (the geometry's escape, reversed, in front)
            way_in = approach_way_in(cell, strict, d, label, distance) if self.escape else None
            r = linear_motion(kin, checker, translation(-distance * d) @ end, d, distance, gantry=G, step=step, label=label, accept=way_in)
            if r.ok and way_in is None:
                hits = strict.check(r.q[0])
                if hits:
                    h = hits[0]
                    return MotionFailure(FailureReason.COLLISION, f"start of the {distance:g} mm approach still in collision: {h}", label, h.robot, h.obstacle)
            return self._between(r, checker, att, label, gripper_contacts(gid, beam_id, design))

        return _SamplerPrep(label, "assemble", tuple(allowed), attached, attempt, beam_id, None, extra, req, 0)

    def _clamp_prep(self, joint, cid: str, pl: ClampPlacement, *, detach: bool) -> _SamplerPrep:
        """A clamp motion on one placement: the geometry's :func:`clamp_attach` / :func:`clamp_detach`
        (the two-leg :meth:`Workcell.clamp_retreat`, no contact allowed, free end checked on its own)
        among the static cell, the stored tools and the beams built whenever the motion runs."""
        cell = self.cell
        verb = "detach" if detach else "attach"
        label = f"{verb} clamp {joint.earlier}-{joint.later}"
        att = (attach_tool(cid, cell.tool_model(cid)),)
        built = set(self.required.get(joint.earlier, ())) | {joint.earlier}
        if detach:
            built |= set(self.required.get(joint.later, ())) | {joint.later}
        req = tuple((x,) for x in sorted(built))
        assembled = [k[0] for k in req]
        fn = clamp_detach if detach else clamp_attach
        key, distance, step = joint.key, self.clamp_distance, self.step
        # a detach's way out, preferably one clear of the finished structure (a clamp may come off late)
        escape = self.escape and detach
        prefer = [b.id for b in cell.design.beams] if escape else None

        between = None  # the sampler's scene, for the check between waypoints (built on the first try)

        def attempt(v: int, rng: np.random.Generator, n: int) -> MotionResult:
            nonlocal between
            station = self.storage_motion(joint.clamp_type)
            if station is not None:
                return station
            if between is None:
                between = CollisionChecker(cell.model, cell.scene(assembled=assembled, clamps={}, on_robot=[cid]), attached=att)
            return self._between(fn(cell, key, rng, clamp_id=cid, placement=pl, assembled=assembled, other_clamps={},
                      distance=distance, step=step, n_gantry=n, extra_gantry=0, escape=escape, escape_prefer=prefer),
                                 between, att, label, clamp_contacts(cid, key, cell.design))

        return _SamplerPrep(label, verb, (), [att], attempt, None, joint.key,
                            [{"clamp": cid, "side": pl.side, "joint": list(joint.key)}], req, -1 if detach else 0)

    def _between(self, r: MotionResult, checker: CollisionChecker, attached, label: str, contacts=()) -> MotionResult:
        """``r`` if it keeps the clearance between its waypoints too (geometry/sweep.py, in the sampler's scene;
        designed ``contacts`` at the contact tolerance, geometry/contacts.py), else why not: the certificate
        checks every point of a motion, so a sampler yields no motion it would reject."""
        if not r.ok:
            return r
        pc = certify_motion(checker, SweepBound(self.cell.model, attached), np.asarray(r.q, float),
                            clearance=self.clearance, contacts=contacts)
        self.counters.waypoint_checks += pc.waypoints
        if pc.ok:
            return r
        h = pc.hit
        what = f"{h}, {pc.distance:.1f} mm" if h is not None and pc.distance is not None else "too many points"
        return MotionFailure(FailureReason.COLLISION, f"between waypoints {pc.index + 1} and {pc.index + 2}: {what}", label,
                             h.robot if h else None, h.obstacle if h else None)

    # -- the stations (tool storage, beam pick-up), as the robot process runs them
    #: tries (gantry samples each) for a station segment before it counts as not found
    STATION_TRIES = 4

    def _station(self, key: tuple, checker: CollisionChecker, fn) -> MotionResult:
        """``fn(rng, checker)`` (a station segment) tried :attr:`STATION_TRIES` times with a generator
        of its own (seeded by ``key``: the same segment whatever the samplers drew before); cached."""
        if key in self._stations:
            return self._stations[key]
        rng = np.random.default_rng(zlib.crc32(repr(key).encode()))
        r: MotionResult | None = None
        for _ in range(self.STATION_TRIES):
            r = fn(rng, checker)
            self.counters.waypoint_checks += getattr(r, "checks", 0) or 0
            if r.ok:
                break
        assert r is not None
        self._stations[key] = r
        return r

    def storage_motion(self, tool_type: str) -> MotionFailure | None:
        """None when every tool of ``tool_type`` can be docked at and taken from its storage frame
        (:func:`~robarch.geometry.process.storage_segment`, kept in :attr:`storage`); else why not."""
        cell = self.cell
        for tid in cell.tools_of_type(tool_type):
            if tid not in self.storage:
                tm = cell.tool_model(tid)
                checker = CollisionChecker(cell.model, self._static_scene([tid]), attached=[attach_tool(tid, tm)])
                r = self._station(("storage", tid), checker,
                                  lambda rng, ch, t=tid: storage_segment(cell, t, rng, ch, n_gantry=self.n_gantry))
                if not r.ok:
                    return MotionFailure(r.reason, f"storage of {tid}: {r.message}", f"storage of {tid}", r.robot_part, r.obstacle)
                self.storage[tid] = np.asarray(r.q, float)
        return None

    def pickup_motion(self, beam_id: str, grasp, gid: str) -> MotionFailure | None:
        """None when ``beam_id`` can be picked up at the pickup station with ``grasp``
        (:func:`~robarch.geometry.process.pickup_segment`, kept in :attr:`pickups`); else why not."""
        key = (beam_id, grasp.name)
        if key in self.pickups:
            return None
        cell = self.cell
        gm = cell.tool_model(gid)
        beam = cell.design.beam(beam_id)
        checker = CollisionChecker(cell.model, self._static_scene([gid]), attached=[attach_tool(gid, gm), attach_beam(beam, gm, grasp)],
                                   allowed=[(beam_id, "pickup_table")])
        r = self._station(("pickup", beam_id, grasp.name), checker,
                          lambda rng, ch: pickup_segment(cell, beam_id, grasp, rng, ch, n_gantry=self.n_gantry))
        if not r.ok:
            return MotionFailure(r.reason, f"pick up {beam_id} (grasp {grasp.name}): {r.message}", f"pick up {beam_id}", r.robot_part, r.obstacle)
        self.pickups[key] = np.asarray(r.q, float)
        return None

    def _try(self, prep: _SamplerPrep, k: int, rng: np.random.Generator, n_gantry: int | None = None) -> MotionResult:
        self.counters.sampler_calls += 1
        r = prep.attempt(k % len(prep.attached), rng, n_gantry or self.n_gantry)
        self.counters.waypoint_checks += getattr(r, "checks", 0) or 0
        return r

    def _generate(self, stream: str, inputs: tuple[str, ...], prep: _SamplerPrep | Failure, rng: np.random.Generator,
                  first: Trajectory | None = None, level: int = 1) -> Iterator[Motion]:
        if isinstance(prep, Failure):
            self.failures.append(Failure(stream, inputs, prep.label, prep.reason, prep.message))
            self.counters.sampler_failures += 1
            return
        k = 0
        misses = 0
        limit = self.patience * len(prep.attached)
        n_gantry = self.n_gantry << min(max(1, level) - 1, 4)  # level L: 2^(L-1) x the gantry samples per try (at most 16 x)
        while misses < limit:
            if first is not None:  # found already (the placement probe): yield it before sampling more
                r, first, v = first, None, 0
            else:
                r = self._try(prep, k, rng, n_gantry)
                v = k % len(prep.attached)
                k += 1
            if not r.ok:
                misses += 1
                self.counters.sampler_failures += 1
                self.failures.append(Failure(stream, inputs, prep.label, r.reason.value, r.message, r.robot_part, r.obstacle))
                continue
            name = f"t{next(self._next)}"
            traj = Trajectory(r.kind, prep.label, r.joint_names, r.q, r.branch, r.attached, {**r.details, **prep.extra[v]}, r.checks)
            m = Motion(name, stream, inputs, prep.kind, traj, prep.attached[v], prep.allowed, prep.beam, prep.joint, prep.free_end)
            self.motions[name] = m
            for key in prep.required:  # in the sampler's scene already: free
                self._tests[(name, key)] = False
            misses = 0
            self.counters.samples += 1
            yield m

    # -- the samplers (stream callables)
    # ``level`` (the TAMP loop's sampling level, 1 first): a sampler asked again after it ran out at a
    # lower level gets 2^(level-1) (at most 16) x the gantry samples per try and level x ``max_grasps`` grasps
    def sample_assembly(self, beam: str, grippertype: str, *, level: int = 1, avoid: tuple[str, ...] = ()) -> Iterator[Motion]:
        """``avoid``: design ids of more beams in the sampler's scene (the TAMP loop asks for motions clear
        of a beam a collision test found in the way)."""
        rng = np.random.default_rng(self.rng.integers(0, 2**63))
        prep = self._assembly_prep(self.did(beam), self.did(grippertype), self.max_grasps * max(1, level), tuple(avoid))
        return self._generate("sample_assembly_motion", (beam, grippertype), prep, rng, level=level)

    def _sample_clamp(self, stream: str, clamptype: str, beam1: str, beam2: str, detach: bool, level: int = 1) -> Iterator[Motion]:
        rng = np.random.default_rng(self.rng.integers(0, 2**63))
        joint = self.cell.joint((self.did(beam1), self.did(beam2)))
        ctype = self.did(clamptype)
        cids = self.cell.tools_of_type(ctype)
        if not cids:
            prep: _SamplerPrep | Failure = Failure("", (), f"clamp {joint.earlier}-{joint.later}", FailureReason.INVALID.value, f"no clamp of type {ctype} in the design")
        else:
            pl = self.placement(joint.key)
            probed = self._probed.get((joint.key, detach)) if level <= 1 else None
            if probed is not None:
                prep, first = probed
                return self._generate(stream, (clamptype, beam1, beam2), prep, rng, first)
            prep = self._clamp_prep(joint, cids[0], pl, detach=detach)
        return self._generate(stream, (clamptype, beam1, beam2), prep, rng, level=level)

    def sample_attach(self, clamptype: str, beam1: str, beam2: str, *, level: int = 1) -> Iterator[Motion]:
        return self._sample_clamp("sample_attach_motion", clamptype, beam1, beam2, False, level)

    def sample_detach(self, clamptype: str, beam1: str, beam2: str, *, level: int = 1) -> Iterator[Motion]:
        return self._sample_clamp("sample_detach_motion", clamptype, beam1, beam2, True, level)

    # -- the tests
    def _collides(self, traj_name: str, key: tuple[str, ...]) -> bool:
        cache_key = (traj_name, key)
        if cache_key in self._tests:
            return self._tests[cache_key]
        m = self.motions[traj_name]
        if (len(key) == 1 and key[0] == m.beam) or (len(key) == 2 and tuple(key) == m.joint):
            hit = False  # its own beam / the clamp it carries: not an obstacle
        else:
            obj = self.obstacle(key)
            scene = Scene((obj,))
            checker = CollisionChecker(self.cell.model, scene, attached=m.attached, allowed=m.allowed, self_collision=False)
            self.counters.collision_tests += 1
            self.counters.waypoint_checks += len(m.trajectory)
            c = checker.colliding(m.trajectory.q)
            hit = bool(c.any())
            if hit:
                hits = checker.check(m.trajectory.q[int(np.flatnonzero(c)[0])])
            elif m.allowed:  # where the free move joins, no contact is allowed
                hits = CollisionChecker(self.cell.model, scene, attached=m.attached, self_collision=False).check(m.free_end_q)
                hit = bool(hits)
            if hit:
                self.counters.collisions_found += 1
                self._hits[cache_key] = hits[0].robot if hits else None
        self._tests[cache_key] = hit
        return hit

    def prefetch(self, traj_name: str, keys) -> None:
        """Decide the tests of one motion against several objects (design-id keys as in
        :meth:`_collides`) with one checker over all of them instead of one per object, and
        cache each answer and robot part exactly as :meth:`_collides` would: an object is
        named at the first waypoint where any remaining object collides (its own first
        colliding waypoint too), then left out and the rest checked again."""
        m = self.motions[traj_name]
        todo = [k for k in dict.fromkeys(tuple(k) for k in keys) if (traj_name, k) not in self._tests
                and not ((len(k) == 1 and k[0] == m.beam) or (len(k) == 2 and k == m.joint))]
        if len(todo) < 2:
            return  # nothing to share: _collides does it
        objs = {self.obstacle(k).id: k for k in todo}
        model, q = self.cell.model, m.trajectory.q
        hit: dict[tuple[str, ...], str | None] = {}
        live = list(todo)
        undecided = False
        while live:
            scene = Scene(tuple(self.obstacle(k) for k in live))
            checker = CollisionChecker(model, scene, attached=m.attached, allowed=m.allowed, self_collision=False)
            self.counters.waypoint_checks += len(q)
            c = checker.colliding(q)
            if not c.any():
                break
            named: dict[tuple[str, ...], str] = {}
            for h in checker.check(q[int(np.flatnonzero(c)[0])]):
                named.setdefault(objs[h.obstacle], h.robot)
            if not named:  # the fast path and the named check disagree: the one-object tests decide
                undecided = True
                break
            hit.update(named)
            live = [k for k in live if k not in named]
        if undecided:
            for k in live:
                self._collides(traj_name, k)
        elif live and m.allowed:  # where the free move joins, no contact is allowed
            scene = Scene(tuple(self.obstacle(k) for k in live))
            for h in CollisionChecker(model, scene, attached=m.attached, self_collision=False).check(m.free_end_q):
                hit.setdefault(objs[h.obstacle], h.robot)
        for k in todo:
            if (traj_name, k) in self._tests:
                continue
            self.counters.collision_tests += 1
            if k in hit:
                self.counters.collisions_found += 1
                self._hits[(traj_name, k)] = hit[k]
            self._tests[(traj_name, k)] = k in hit

    def test_beam(self, traj: str, other: str) -> bool:
        return self._collides(traj, (self.did(other),))

    def test_clamp(self, traj: str, beam1: str, beam2: str) -> bool:
        return self._collides(traj, (self.did(beam1), self.did(beam2)))

    def robot_part_of(self, traj: str, key: tuple[str, ...]) -> str | None:
        """The robot link or carried object that hit ``key`` in a failed test."""
        return self._hits.get((traj, tuple(key)))

    @property
    def tests_done(self) -> Mapping[tuple[str, tuple[str, ...]], bool]:
        return self._tests


#: the robarch stream names and which GeometryStreams method implements each
STREAM_METHODS: dict[str, str] = {
    "sample_assembly_motion": "sample_assembly",
    "sample_attach_motion": "sample_attach",
    "sample_detach_motion": "sample_detach",
    "test_traj_collides_beam": "test_beam",
    "test_traj_collides_clamp": "test_clamp",
}


def build_registry(streams: StreamFile, geo: GeometryStreams) -> dict[str, Binding]:
    """Bind every stream of the file to its callable; an unknown stream is an input error."""
    out: dict[str, Binding] = {}
    problems = []
    for s in streams.streams:
        method = STREAM_METHODS.get(s.name)
        if method is None:
            problems.append(Problem(s.where or streams.source, f"expected a stream robarch implements ({', '.join(STREAM_METHODS)}), found '{s.name}'"))
            continue
        out[s.name] = Binding(s.name, stream_kind(s), getattr(geo, method))
    if problems:
        raise InputError(problems, streams.source)
    return out


__all__ = [
    "Binding", "Counters", "Failure", "GeometryStreams", "Motion", "SAMPLER", "STREAM_METHODS", "TEST",
    "build_registry", "certified_facts", "instances", "stream_kind",
]

