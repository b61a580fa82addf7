"""The incremental TAMP loop with lazy collision tests, as an object with explicit state.

:class:`TampLoop` holds the run's inputs, its :class:`TampOptions` and a
:class:`LoopState`; each step is a method:

1. :meth:`TampLoop.setup` generates the experiment's domain, problem and
   stream file, binds the streams (:func:`robarch.tamp.streams.build_registry`)
   and lists the sampler instances; :meth:`TampLoop.prove_static` looks for a
   proof that no plan exists before sampling (:mod:`robarch.tamp.proofs`).
2. :meth:`TampLoop.sample`, level ``L``: every sampler instance with fewer
   than ``L`` motions is called once more; one that ran out at a lower level
   gets a fresh generator at level ``L`` (more gantry positions and grasps:
   ``GeometryStreams.sample_*(level=L)``). Running out is never a proof.
3. :meth:`TampLoop.ground` grounds once per level from the domain without its
   collision guards (:mod:`robarch.tamp.compile`); the collision facts known
   are folded in. :meth:`TampLoop.search` searches it: collision facts are
   absent, so the planner assumes every motion free. While an instance every
   plan needs has no motion, the level is not searched.
4. :meth:`TampLoop.lazy_check` replays the plan and tests only the (motion,
   object) pairs its negated-exists preconditions rely on; each collision is
   a new fact and the search runs again — first :meth:`TampLoop.repair`, on
   from the prefix of the rejected plan that still applies, then from the start.
5. :meth:`TampLoop.dense_check` certifies a plan whose pairs are all free
   densely (:func:`robarch.tamp.certify.certify`); a dense collision is added
   like a lazy one, a motion that hits the static cell is dropped.
6. :meth:`TampLoop.improve` improves the first certified plan on the same
   motions (:func:`robarch.search.improve.improve_plan`, the pipeline that
   ``robarch.search.solve`` uses too); every cheaper candidate goes through 4
   and 5 before it replaces the plan. With free order the first plan is found
   under an order (the design's, else one derived from the geometry, see
   :mod:`robarch.tamp.order`) and improved over free orders.
7. :meth:`TampLoop.certify` certifies the result once more with clearances and
   validates it on the grounded task and the unstripped lifted domain.
8. No plan at a level: raise the level, until ``max_level`` (unsolvable at the
   sampling budget: :attr:`TampStatus.UNSOLVABLE_INCOMPLETE`) or the deadline
   (:attr:`TampStatus.TIME_LIMIT`); :attr:`TampStatus.UNSOLVABLE_PROVEN` only
   with a proof (:class:`robarch.tamp.proofs.Proof`).

Every new best certified plan goes to ``on_plan``; a KeyboardInterrupt ends
:meth:`TampLoop.run` with :attr:`TampStatus.INTERRUPTED` and the best
certified plan so far (:attr:`TampLoop.best`).
"""
from __future__ import annotations

import enum
import json
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

import numpy as np

from robarch.deadline import Deadline, TimeLimitReached
from robarch.design.model import Design
from robarch.errors import InternalError, RobarchError
from robarch.generate import STREAM_EXPERIMENTS, generate
from robarch.geometry import Workcell
from robarch.geometry.process import ProcessMemo
from robarch.pddl import Grounder, parse_domain, parse_problem, parse_stream_file
from robarch.pddl.ast import Atom, Domain, TypedName
from robarch.pddl.ground import Task
from robarch.plans import Action, Plan
from robarch.search import Status, solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.search.engine import plan_cost
from robarch.search.improve import GAP_HEURISTICS, ImproveOptions, Verdict, View, improve_plan
from robarch.search.invariants import black_variable
from robarch.search.symmetry import find_symmetries
from robarch.tamp.certify import Certificate, Collision, certify, replay
from robarch.tamp.compile import CollisionFolder, Guard, guards_of, strip_guards
from robarch.tamp.diagnose import Diagnosis, diagnose
from robarch.tamp.proofs import Proof, clamp_placement_proofs, reach_proofs
from robarch.tamp.streams import SAMPLER, Binding, GeometryStreams, Motion, build_registry, certified_facts, instances

#: plan improvement after the first certified plan: first and largest neighbourhood (states)
#: (fixed order: one size; the neighbourhoods are nested, so the smaller rounds found nothing the 16384-state one misses
#: on CantiBox, and cost 0.1–0.25 s; free order climbs from small rounds, where each accepted candidate moves the plan;
#: every candidate the three CantiBox boxes without an order accepted came from 64000 states or fewer, and the rounds of
#: 128000 and 256000 states that found nothing more took ~30 s of a 70–90 s run)
IMPROVE_STATES: Mapping[str, tuple[int, int]] = {"fixed": (16384, 16384), "free": (1000, 65536)}
#: sampling levels without a deadline (with one, the loop goes on up to :data:`TIMED_LEVELS` or the deadline)
DEFAULT_LEVELS = 4
TIMED_LEVELS = 12


class TampStatus(enum.Enum):
    SOLVED = "solved"
    UNSOLVABLE_PROVEN = "proven unsolvable"
    UNSOLVABLE_INCOMPLETE = "unsolvable at the sampling budget"
    TIME_LIMIT = "time limit reached"
    INTERRUPTED = "interrupted"
    #: transition alias of UNSOLVABLE_INCOMPLETE (cli/tamp.py still names it); to be removed
    UNSOLVABLE = "unsolvable at the sampling budget"

    @property
    def solved(self) -> bool:
        return self is TampStatus.SOLVED

    @property
    def proven(self) -> bool:
        return self is TampStatus.UNSOLVABLE_PROVEN


class TampError(RobarchError):
    """The loop was asked for something it cannot do (e.g. an experiment without streams)."""


@dataclass(frozen=True, slots=True)
class Progress:
    """One progress report: what the loop is doing and its counters so far."""

    phase: str  # sample | search | check | certify | improve | done
    level: int
    samples: int
    checks: int
    searches: int
    elapsed: float
    message: str = ""
    #: sampler instances with at least one motion, and all of them
    instances_done: int = 0
    instances_total: int = 0
    #: cost of the best certified plan so far (None until there is one), and improvements accepted
    best_cost: float | None = None
    improvements: int = 0


@dataclass(frozen=True, slots=True)
class TampStatistics:
    levels: int = 0
    searches: int = 0
    sampler_calls: int = 0
    samples: int = 0
    sampler_failures: int = 0
    collision_tests: int = 0
    collisions_found: int = 0
    dense_collisions: int = 0
    dropped_motions: int = 0
    waypoint_checks: int = 0
    facts: int = 0
    operators: int = 0
    expanded: int = 0
    times: tuple[tuple[str, float], ...] = ()
    #: improved plans accepted (checked and certified) after the first certified one
    improvements: int = 0

    def as_dict(self) -> dict:
        d = {k: getattr(self, k) for k in self.__slots__ if k != "times"}
        d["times_s"] = {k: round(v, 4) for k, v in self.times}
        return d


@dataclass(frozen=True, slots=True)
class TampResult:
    status: TampStatus
    plan: Plan | None
    #: trajectory object name -> motion, for the trajectories the plan uses
    motions: Mapping[str, Motion]
    certificate: Certificate | None
    diagnosis: Diagnosis | None
    statistics: TampStatistics
    design: str
    experiment: str
    free_order: bool
    #: every collision found: (trajectory, object key, robot part)
    blocked: tuple[tuple[str, tuple[str, ...], str | None], ...] = ()
    #: the run's streams (motions, caches) and domain, for replays and pictures
    geometry: GeometryStreams | None = field(default=None, compare=False, repr=False)
    domain: Domain | None = field(default=None, compare=False, repr=False)
    #: why no plan exists (status UNSOLVABLE_PROVEN)
    proofs: tuple[Proof, ...] = ()
    #: the beam order the first certified plan was searched under (free order), if any
    warm_order: tuple[str, ...] | None = None

    @property
    def solved(self) -> bool:
        return self.status.solved

    def steps(self):
        """The plan's actions with motions and their scenes (:func:`robarch.tamp.certify.replay`)."""
        if self.plan is None or self.geometry is None or self.domain is None:
            return iter(())
        return replay(self.geometry, self.domain, self.plan)

    def trajectory_of(self, action_index: int) -> Motion | None:
        if self.plan is None:
            return None
        for a in self.plan.actions[action_index].args:
            if a in self.motions:
                return self.motions[a]
        return None


def _finite(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


@dataclass(frozen=True, slots=True, kw_only=True)
class TampOptions:
    """Tunables of one run (keyword arguments; nothing global)."""

    free_order: bool = False
    #: action name -> cost (e.g. measured durations); None: plan length
    costs: Mapping[str, float] | None = None
    timeout: float | None = None
    #: highest sampling level; None: :data:`DEFAULT_LEVELS` without a timeout, :data:`TIMED_LEVELS` with one
    max_level: int | None = None
    search: str = "lazy-gbfs"
    heuristic: str | None = None
    search_seed: int = 0
    #: waypoint subdivision of the dense checks
    density: int = 5
    #: keyword options of :class:`GeometryStreams`
    stream_options: Mapping[str, object] | None = None
    #: every sampler instance is needed by every plan (true of the robarch domains): while one has no
    #: motion the level is not searched (it is sampled again at the next level; never a proof)
    necessary_streams: bool = True
    #: the first and the largest neighbourhood of the improvement; None: :data:`IMPROVE_STATES`; (1, 0): off
    improve_states: tuple[int, int] | None = None
    #: free order: find the first certified plan under an order (the design's, else a derived one), then
    #: improve over free orders
    warm_start: bool = True
    #: free order: the beam order of the warm start (None: the design's order, else one derived from the geometry)
    warm_order: tuple[str, ...] | None = None
    #: free order with a warm start: sampling levels the warm order gets before the next order is tried
    warm_levels: int = 1
    #: free order from the blocking graph: orders derived again from what the samplers found in the way
    #: under the previous one (:func:`robarch.tamp.order.order_hints`) before the free-order task is searched
    order_repairs: int = 2
    #: free order under a derived order (not the design's): a full search gives up after this many states (the
    #: order is a guess; a level that finds nothing then lets the next order be tried: 20000 states took 14–26 s
    #: on CantiBox); None: no limit
    warm_search_states: int | None = 20_000
    #: set by :func:`robarch.tamp.order.plan_free_order` on the runs under a derived order
    derived_order: bool = False
    #: sampling levels a derived order gets (a robot process that fails on the first plan rejects a motion; the
    #: next level samples another: CantiBoxRight without an order)
    derived_levels: int = 2
    #: a search on from the prefix of a rejected plan gives up after this many states (then: a full search)
    repair_states: int = 2000
    #: (R) a full search on a level below the top one, once collisions are known, gives up after this many
    #: states: not a proof, the next level samples more motions (CantiBoxLeft in compas_fab's RFL cell:
    #: level 1's uncapped search proved its task unsolvable after 252,000 states, ~135 s of CPU, and level 2
    #: then solved in under a second); None: no limit. The top level's search is never capped. (Session 4) 5000,
    #: was 20000: on the three boxes without an order that level-1 search never found a plan and took 3–6 s;
    #: the plans are the same (docs/tamp.md "Session 4").
    level_search_states: int | None = 5_000
    #: the symbolic planner's lookahead along red-black plans: off here (on the collision-folded E06 tasks it
    #: sends the first search of Mid, fixed order, through 9357 states instead of 2914)
    lookahead: bool = False
    #: free order: the neighbourhood search identifies states up to interchangeable objects (the clamps of a type)
    pngs_symmetry: bool = True
    #: free order: candidate skeletons for period moves per walk from one incumbent (a walk paused at a
    #: candidate the geometry turns down goes on with the moves it has left), and one gap's state budget;
    #: (Session 4) 300, was 500: the same plans on the three boxes without an order, the walk that finds
    #: nothing more ~40 % shorter
    period_moves: int = 300
    period_gap_states: int = 1000
    #: the heuristic the period walk plans its gaps with: "add" (h_add) or "goalcount"
    period_heuristic: str = "add"
    #: a gap's start state whose reachable space has at most this many states is searched to the end once and
    #: answers its gaps exactly (most of CantiBox's gaps that A* gave up on have no plan at all; 0: A* only)
    period_space_states: int = 3000
    #: state budget of the search that proves a task unsolvable with every motion assumed free
    proof_states: int = 200_000
    #: every candidate plan of the improvement is certified with its robot process before it is kept (a plan
    #: handed to ``on_plan`` is always process-certified); False: only dense checks (the process is not run)
    process_candidates: bool = True
    #: the time kept before the deadline for ending with the best plan (the caller writes its document, with
    #: every trajectory): this many seconds per plan step, at least 0.2 s
    final_reserve_s_per_step: float = 0.004
    #: collision facts steer the samplers: after the improvement, each assembly sampler whose motion a beam
    #: was found to block samples one motion with that beam in its scene, and the improvement runs again,
    #: up to this many times; None: 2 for E04 (free order by nature), 0 otherwise
    steer_rounds: int | None = None

    #: counts (``int``, at least the bound; None where the field allows it) and their lower bounds
    _COUNTS = {"max_level": 0, "search_seed": 0, "density": 1, "warm_levels": 0, "order_repairs": 0,
               "warm_search_states": 1, "derived_levels": 1, "repair_states": 0, "level_search_states": 1,
               "period_moves": 0, "period_gap_states": 1, "period_space_states": 0, "proof_states": 0,
               "steer_rounds": 0}
    _OPTIONAL = frozenset({"max_level", "warm_search_states", "level_search_states", "steer_rounds"})
    _FLAGS = ("free_order", "necessary_streams", "warm_start", "derived_order", "lookahead", "pngs_symmetry",
              "process_candidates")

    def __post_init__(self) -> None:
        """Options made in Python (the CLI checks its own) are checked here: one ValueError naming the field."""
        def bad(name: str, expected: str) -> ValueError:
            return ValueError(f"TampOptions.{name}: expected {expected}, found {getattr(self, name)!r}")

        for name, low in self._COUNTS.items():
            v = getattr(self, name)
            if v is None and name in self._OPTIONAL:
                continue
            if isinstance(v, bool) or not isinstance(v, int) or v < low:
                raise bad(name, f"an integer ≥ {low}" + (" or None" if name in self._OPTIONAL else ""))
        for name in self._FLAGS:
            if not isinstance(getattr(self, name), bool):
                raise bad(name, "True or False")
        if self.timeout is not None and not (_finite(self.timeout) and self.timeout > 0):
            raise bad("timeout", "a finite number of seconds > 0 or None")
        if not (_finite(self.final_reserve_s_per_step) and self.final_reserve_s_per_step >= 0):
            raise bad("final_reserve_s_per_step", "a finite number ≥ 0")
        st = self.improve_states
        if st is not None and not (isinstance(st, tuple) and len(st) == 2
                                   and all(isinstance(x, int) and not isinstance(x, bool) and x >= 0 for x in st)):
            raise bad("improve_states", "None or two integers ≥ 0 (first, largest)")
        if self.period_heuristic not in GAP_HEURISTICS:
            raise bad("period_heuristic", "one of " + ", ".join(GAP_HEURISTICS))
        if self.costs is not None and not (isinstance(self.costs, Mapping) and all(
                isinstance(k, str) and _finite(v) and v >= 0 for k, v in self.costs.items())):
            raise bad("costs", "None or a mapping of action names to finite costs ≥ 0")

    def levels(self) -> int:
        if self.max_level is not None:
            return self.max_level
        return DEFAULT_LEVELS if self.timeout is None else TIMED_LEVELS


@dataclass(slots=True)
class _Instance:
    stream: str
    inputs: tuple[str, ...]
    binding: Binding
    gen: object = None
    outputs: list = field(default_factory=list)
    exhausted: bool = False  # the current generator ran out
    gen_level: int = 1  # the level the current generator samples at


class MotionMemo:
    """Sampled motions kept between runs on one cell (pass the same memo to runs on ``cell``).

    A run whose samplers would see the same scenes (the ``required`` beams), options and
    generator state as an earlier one — E06 with a fixed order, then E06 free order with the
    warm start, same seed — takes that run's :class:`GeometryStreams` (motions, test results,
    dense checks) and sampler instances instead of computing them again. The motions are the
    same, so is the plan; the statistics count only what the run computed itself.
    """

    def __init__(self, cell: Workcell | None = None) -> None:
        self.cell = cell
        self._entries: dict[tuple, tuple[GeometryStreams, list[_Instance]]] = {}

    @staticmethod
    def key(design: Design, required: Mapping[str, frozenset[str]], stream_options, rng: np.random.Generator) -> tuple:
        return (design.name, tuple(sorted((b, tuple(sorted(v))) for b, v in required.items())),
                repr(sorted((stream_options or {}).items())), json.dumps(rng.bit_generator.state, sort_keys=True, default=str))

    def get(self, cell: Workcell, key: tuple):
        if self.cell is not cell:
            return None
        return self._entries.get(key)

    def put(self, cell: Workcell, key: tuple, geo: GeometryStreams, insts: list[_Instance]) -> None:
        if self.cell is None:
            self.cell = cell
        if self.cell is cell:
            self._entries[key] = (geo, insts)


@dataclass(slots=True)
class LoopState:
    """Everything the loop changes while it runs."""

    level: int = 0
    searches: int = 0
    expanded: int = 0
    dense: int = 0
    dropped: int = 0
    improvements: int = 0
    #: motion name -> its certified facts (the motions in the task)
    certified: dict[str, list] = field(default_factory=dict)
    #: (test predicate, args) found true
    collision_facts: set = field(default_factory=set)
    #: (trajectory, object key, robot part) in the order found
    blocked: list = field(default_factory=list)
    #: the first plan step where the last checks found a collision (the plan before it still applies)
    first_blocked: int = 1 << 30
    #: the last plan the checks rejected (see repair)
    rejected: Plan | None = None
    folder: CollisionFolder | None = None
    grounder: Grounder | None = None
    #: the motions changed since the last grounding
    stale: bool = True
    #: the problem the grounder was built on (the warm start's, then the free-order one)
    grounded_problem: object = None
    last_task: Task | None = None
    times: dict[str, float] = field(default_factory=dict)
    proofs: list[Proof] = field(default_factory=list)
    #: messages of the robot processes that failed the final certificate (see TampLoop.reject_process)
    process_failures: list = field(default_factory=list)
    #: (stream, inputs, beam) already sampled with that beam in the sampler's scene (see TampLoop.steer)
    steered: set = field(default_factory=set)
    #: the best certified result so far (its certificate complete: dense check, robot process, clearances) and
    #: the grounded task it was validated on
    best: TampResult | None = None
    best_cost: float | None = None
    best_task: Task | None = None
    #: the improvement was cut by the deadline (the result is then TIME_LIMIT with the best plan)
    cut: bool = False
    #: seconds per plan step of the robot-process certificates computed so far (the estimate for the next one)
    process_rate: float | None = None


class _OutOfTime(Exception):
    pass


class _NoRepair(Exception):
    """The robot process failed where no trajectory or collision fact would help (args[0]: the Collision)."""


class TampLoop:
    """One TAMP run of ``experiment`` (E04 or E06) on ``design``; :meth:`run` returns a :class:`TampResult`.

    ``rng`` drives every sampler. ``memo`` (a :class:`MotionMemo`) shares motions between runs
    on one ``cell``. ``progress`` gets :class:`Progress` reports; ``on_plan`` every new best
    certified :class:`TampResult` (status SOLVED; its certificate is the dense check, without
    clearances; the returned result's certificate has them).
    """

    def __init__(self, design: Design, experiment: str, *, rng: np.random.Generator, options: TampOptions | None = None,
                 cell: Workcell | None = None, progress: Callable[[Progress], None] | None = None,
                 on_plan: Callable[[TampResult], None] | None = None, memo: MotionMemo | None = None) -> None:
        self.design = design
        self.experiment = experiment.upper()
        if self.experiment not in STREAM_EXPERIMENTS:
            raise TampError(f"the TAMP loop plans {', '.join(STREAM_EXPERIMENTS)}; {self.experiment} has no streams")
        self.rng = rng
        self.options = options or TampOptions()
        self.cell = cell
        self.progress = progress
        self.on_plan = on_plan
        self.memo = memo
        #: the robot-process states after each plan step of the plans certified so far (their candidates
        #: share prefixes: each process is computed from where it differs; one per loop, as its motions)
        self.process_memo = ProcessMemo()
        self.state = LoopState()
        self.t0 = time.perf_counter()
        self.deadline = None if self.options.timeout is None else self.t0 + self.options.timeout
        self._ready = False
        self.warm_order: tuple[str, ...] | None = None  # set by setup (a result before it names none)

    # ------------------------------------------------------------------ bookkeeping
    @property
    def best(self) -> TampResult | None:
        """The best certified result so far (None before the first)."""
        return self.state.best

    def lap(self, name: str, since: float) -> None:
        self.state.times[name] = self.state.times.get(name, 0.0) + time.perf_counter() - since

    def reserve(self) -> float:
        """Seconds kept before the deadline for ending with the best plan (already fully certified: what is
        left is handing it back and the caller writing it)."""
        best = self.state.best
        if best is None or best.plan is None:
            return 0.0
        return max(0.2, self.options.final_reserve_s_per_step * len(best.plan.actions))

    def work_deadline(self) -> float | None:
        """The deadline of searching, sampling and improving: ``--timeout`` less :meth:`reserve`."""
        return None if self.deadline is None else self.deadline - self.reserve()

    def time_limit(self) -> Deadline:
        """(G) The work deadline (:meth:`work_deadline`) as a :class:`~robarch.deadline.Deadline`, for the phases
        that look at one (setup, static proofs, grounding): they raise TimeLimitReached past it."""
        end = self.work_deadline()
        return Deadline() if end is None else Deadline(time.monotonic() + end - time.perf_counter(), self.options.timeout)

    def out_of_time(self) -> bool:
        end = self.work_deadline()
        return end is not None and time.perf_counter() > end

    def remaining(self) -> float | None:
        end = self.work_deadline()
        return None if end is None else max(1e-3, end - time.perf_counter())

    def process_fits(self, plan: Plan) -> bool:
        """Whether the robot-process certificate of ``plan`` is expected to finish before the work deadline
        (estimated from the seconds per plan step of the certificates computed so far in this run)."""
        end, rate = self.work_deadline(), self.state.process_rate
        if end is None or rate is None:
            return True
        return time.perf_counter() + rate * len(plan.actions) <= end

    def count(self, name: str) -> int:
        if not self._ready:  # interrupted during setup: nothing counted yet
            return 0
        return getattr(self.geo.counters, name) - getattr(self._base, name)

    def report(self, phase: str, message: str = "") -> None:
        if self.progress is None:
            return
        st = self.state
        done = sum(1 for i in self.insts if any(n in st.certified for n in i.outputs)) if self._ready else 0
        self.progress(Progress(phase, st.level, self.count("samples") if self._ready else 0,
                               self.count("collision_tests") if self._ready else 0, st.searches,
                               time.perf_counter() - self.t0, message, done, len(self.insts) if self._ready else 0,
                               st.best_cost, st.improvements))

    def statistics(self) -> TampStatistics:
        st = self.state
        t = st.last_task
        return TampStatistics(st.level, st.searches, self.count("sampler_calls"), self.count("samples"),
                              self.count("sampler_failures"), self.count("collision_tests"), self.count("collisions_found"),
                              st.dense, st.dropped, self.count("waypoint_checks"), len(t.facts) if t else 0,
                              len(t.operators) if t else 0, st.expanded, tuple(sorted(st.times.items())), st.improvements)

    def result(self, status: TampStatus, plan: Plan | None = None, cert: Certificate | None = None) -> TampResult:
        """A :class:`TampResult` of the state as it stands (with a diagnosis when ``status`` is not SOLVED)."""
        st = self.state
        diag = None
        if not status.solved and self._ready:
            diag = diagnose(self.geo, [(i.stream, i.inputs, sum(1 for n in i.outputs if n in st.certified), i.exhausted)
                                       for i in self.insts], st.blocked, status.value, level=st.level, searches=st.searches,
                            proofs=st.proofs if status.proven else ())
            if st.process_failures and not status.proven:
                from collections import Counter

                seen = Counter(st.process_failures)
                extra = "; ".join(f"{m}" + (f" ({n} plans)" if n > 1 else "") for m, n in seen.items())
                diag = replace(diag, text=f"{diag.text} The robot process (pick-ups, tool storage, free moves) of "
                                          f"{len(st.process_failures)} certified plan(s) failed: {extra}.")
        used = {}
        if plan is not None:
            for a in plan.actions:
                for x in a.args:
                    if x in self.geo.motions:
                        used[x] = self.geo.motions[x]
        return TampResult(status, plan, used, cert, diag, self.statistics(), self.design.name, self.experiment,
                          self.options.free_order, tuple(st.blocked), self.geo if self._ready else None,
                          self.domain if self._ready else None, tuple(st.proofs) if status.proven else (),
                          self.warm_order)

    def finish(self, status: TampStatus, plan: Plan | None = None, cert: Certificate | None = None) -> TampResult:
        self.report("done", status.value)
        return self.result(status, plan, cert)

    # ------------------------------------------------------------------ 1. setup and proofs
    def setup(self) -> None:
        """Generate and parse the PDDL, build the streams and list the sampler instances."""
        if self._ready:
            return
        o = self.options
        ts = time.perf_counter()
        design, experiment = self.design, self.experiment
        files = generate(design, experiment, free_order=o.free_order)
        self.time_limit().check("generating the PDDL")
        src = f"{design.name}-{experiment}"
        self.domain = parse_domain(files.domain, f"{src}-domain.pddl")
        self.problem = parse_problem(files.problem, f"{src}-problem.pddl", domain=self.domain)
        self.sfile = parse_stream_file(files.stream, f"{src}-stream.pddl", domain=self.domain)
        # the order the first certified plan is searched under (free order with a warm start)
        self.warm_order = None
        order_design = design
        if o.free_order and o.warm_start and experiment == "E06":
            order = o.warm_order if o.warm_order is not None else design.assembly_order
            if order:
                self.warm_order = tuple(order)
                order_design = replace(design, assembly_order=self.warm_order)
        self.first_problem = self.problem
        if self.warm_order is not None:
            self.first_problem = parse_problem(generate(order_design, experiment, free_order=False).problem,
                                               f"{src}-problem.pddl", domain=self.domain)
        self.lap("parse", ts)
        self.time_limit().check("reading the PDDL")
        self.cell = self.cell or Workcell.from_design(design)
        fixed = experiment == "E06" and (self.warm_order is not None or not o.free_order)
        self.required = required_before(order_design, fixed_order=fixed)
        memo_key = MotionMemo.key(design, self.required, o.stream_options, self.rng) if self.memo is not None else None
        entry = self.memo.get(self.cell, memo_key) if self.memo is not None else None
        self.geo = entry[0] if entry else GeometryStreams(self.cell, self.rng, required=self.required, **dict(o.stream_options or {}))
        registry = build_registry(self.sfile, self.geo)
        self.sdefs = {s.name: s for s in self.sfile.streams}
        self.test_of_pred: dict[str, Binding] = {}
        for s in self.sfile.streams:
            if registry[s.name].kind != SAMPLER:
                for pred, _ in certified_facts(s, tuple(v.name for v in s.inputs), ()):
                    self.test_of_pred[pred] = registry[s.name]
        self.guards: dict[str, list[Guard]] = guards_of(self.domain, set(self.test_of_pred))
        self.stripped = strip_guards(self.domain, set(self.test_of_pred))
        facts: dict[str, set] = {}
        for a in self.problem.init:
            facts.setdefault(a.predicate, set()).add(a.args)
        insts: list[_Instance] = []
        for s in self.sfile.streams:
            if registry[s.name].kind == SAMPLER:
                for inp in instances(s, facts, deadline=self.time_limit()):
                    insts.append(_Instance(s.name, inp, registry[s.name]))
        if entry and [(i.stream, i.inputs) for i in entry[1]] == [(i.stream, i.inputs) for i in insts]:
            insts = entry[1]  # an earlier run's instances: their motions, generators and the geometry's caches
            for inst in insts:
                for name in inst.outputs:
                    self.state.certified[name] = certified_facts(self.sdefs[inst.stream], inst.inputs, (name,))
        elif entry:
            self.geo = GeometryStreams(self.cell, self.rng, required=self.required, **dict(o.stream_options or {}))
            registry = build_registry(self.sfile, self.geo)
            self.test_of_pred = {p: registry[b.name] for p, b in self.test_of_pred.items()}
            insts = [_Instance(i.stream, i.inputs, registry[i.stream]) for i in insts]
        if self.memo is not None:
            self.memo.put(self.cell, memo_key, self.geo, insts)
        self.insts = insts
        self._base = replace(self.geo.counters)  # this run's counts are the differences
        self._ready = True

    def prove_static(self) -> list[Proof]:
        """Proofs found before sampling: a clamped joint with no clamp placement, a beam or clamp out of reach."""
        ts = time.perf_counter()
        streams = {i.stream for i in self.insts}
        clamps = bool(streams & {"sample_attach_motion", "sample_detach_motion"})
        proofs = reach_proofs(self.cell, grasp_offsets=self.geo.grasp_offsets, clamps=clamps, deadline=self.time_limit())
        if clamps:
            proofs += clamp_placement_proofs(self.cell, deadline=self.time_limit())
        self.lap("prove", ts)
        self.state.proofs.extend(proofs)
        return proofs

    def prove_symbolic(self) -> Proof | None:
        """The task with one motion per sampler instance, every motion free: a proof when it has no plan.
        (Motions of one instance are interchangeable symbolically while no collision is known.)"""
        ts = time.perf_counter()
        objs, extra = [], []
        for k, inst in enumerate(self.insts):
            name = f"free{k}"
            objs.append(TypedName(name, ("trajectory",)))
            extra.extend(certified_facts(self.sdefs[inst.stream], inst.inputs, (name,)))
        grounder = Grounder(self.stripped or self.domain, replace(self.problem, objects=tuple(self.problem.objects) + tuple(objs)))
        task = grounder.ground(extra, deadline=self.time_limit())
        res = solve(task, search=self.options.search, heuristic=self.options.heuristic, timeout=self.remaining(),
                    improve=False, max_states=self.options.proof_states, lookahead=False)
        self.lap("prove", ts)
        if res.status is Status.UNSOLVABLE:
            p = Proof("no symbolic plan", "", "the task has no plan even with every motion assumed collision-free")
            self.state.proofs.append(p)
            return p
        return None

    # ------------------------------------------------------------------ 2. sampling
    def sample(self) -> int:
        """One more motion for every instance with fewer than ``level`` motions; a generator that ran out
        at a lower level is replaced by one at this level. Returns the number of new motions."""
        st = self.state
        ts = time.perf_counter()
        new = 0
        try:
            for inst in self.insts:
                if len(inst.outputs) >= st.level:
                    continue
                if self.out_of_time():
                    raise _OutOfTime
                if inst.exhausted:
                    if inst.gen_level >= st.level:
                        continue
                    inst.gen, inst.exhausted, inst.gen_level = None, False, st.level
                if inst.gen is None:
                    inst.gen = inst.binding.fn(*inst.inputs) if inst.gen_level <= 1 else inst.binding.fn(*inst.inputs, level=inst.gen_level)
                m = next(inst.gen, None)
                if m is None:
                    inst.exhausted = True
                    continue
                inst.outputs.append(m.name)
                st.certified[m.name] = certified_facts(self.sdefs[inst.stream], inst.inputs, (m.name,))
                new += 1
        finally:
            self.lap("sample", ts)
        return new

    def missing(self) -> list[_Instance]:
        """Sampler instances with no motion in the task (none sampled, or all dropped)."""
        return [i for i in self.insts if not any(n in self.state.certified for n in i.outputs)]

    # ------------------------------------------------------------------ 3. grounding and search
    def ground(self, problem=None) -> Task:
        """The grounded task with the motions sampled so far and the collisions known (grounded anew
        when the motions or the problem changed, else the known collisions folded in)."""
        st = self.state
        problem = problem if problem is not None else (st.grounded_problem or self.first_problem)
        ts = time.perf_counter()
        if st.grounder is None or st.stale or st.grounded_problem is not problem:
            objs = tuple(TypedName(n, ("trajectory",)) for n in sorted(st.certified, key=lambda x: int(x[1:])))
            st.grounder = Grounder(self.stripped or self.domain, replace(problem, objects=tuple(problem.objects) + objs))
            st.grounded_problem, st.folder, st.stale = problem, None, False
        if self.stripped is None:  # guards the folder does not understand: ground them
            task = st.grounder.ground([f for fs in st.certified.values() for f in fs] + sorted(st.collision_facts),
                                      deadline=self.time_limit())
        else:
            if st.folder is None:
                st.folder = CollisionFolder(st.grounder.ground([f for fs in st.certified.values() for f in fs],
                                                               deadline=self.time_limit()), self.domain, self.guards)
            task = st.folder.apply(sorted(st.collision_facts))
        st.last_task = task
        self.lap("ground", ts)
        return task

    def _task_again(self) -> Task:
        """The current task with the collision facts found since it was grounded."""
        return self.ground(self.state.grounded_problem)

    def regrounding(self) -> None:
        """The motions changed (a new level, a dropped motion): ground anew next time."""
        self.state.stale = True

    def search(self, task: Task):
        """One symbolic search on ``task`` (a :class:`robarch.search.SearchResult`)."""
        st, o = self.state, self.options
        ts = time.perf_counter()
        capped = o.derived_order and o.warm_search_states is not None and self.first_problem is not self.problem
        caps = [o.warm_search_states] if capped else []
        if self._level_capped():  # (R)
            caps.append(o.level_search_states)
        res = solve(task, search=o.search, heuristic=o.heuristic, costs=o.costs, timeout=self.remaining(), seed=o.search_seed,
                    improve=False, lookahead=o.lookahead, **({"max_states": min(caps)} if caps else {}))
        st.searches += 1
        st.expanded += res.statistics.expanded
        self.lap("search", ts)
        self.report("search", f"search {st.searches}: {res.status.value}" + (f", {len(res.plan)} steps" if res.plan else ""))
        return res

    def _level_capped(self) -> bool:
        """(R) This level's full searches are capped by ``level_search_states``: collisions are known and a
        higher level remains to sample."""
        o = self.options
        return o.level_search_states is not None and bool(self.state.collision_facts) and self.state.level < o.levels()

    def repair(self, task: Task, plan: Plan, cut: int) -> Plan | None:
        """Keep the first ``cut`` steps of a plan the checks rejected at step ``cut`` (they still apply: the
        collisions found concern later motions) and search on from the state they reach, within
        ``repair_states`` states; None when that finds nothing."""
        st, o = self.state, self.options
        by: dict[tuple, list] = {}
        for op in task.operators:
            if not op.artificial:
                by.setdefault((op.name, op.args), []).append(op)
        priced = task.with_costs(o.costs) if o.costs else task
        cost_of = {(op.name, op.args): op.cost for op in priced.operators}
        s = set(task.init)
        prefix_cost = 0.0
        for a in plan.actions[:cut]:
            for op in by.get((a.name, tuple(a.args)), ()):
                if all(p in s for p in op.pre) and not any(p in s for p in op.pre_neg):
                    s = (s - set(op.delete)) | set(op.add)
                    prefix_cost += cost_of[(op.name, op.args)]
                    break
            else:
                return None
        ts = time.perf_counter()
        res = solve(replace(task, init=frozenset(s)), search=o.search, heuristic=o.heuristic, costs=o.costs,
                    timeout=self.remaining(), seed=o.search_seed, improve=False, max_states=o.repair_states, lookahead=o.lookahead)
        st.searches += 1
        st.expanded += res.statistics.expanded
        self.lap("search", ts)
        self.report("search", f"search {st.searches} (on from step {cut}): {res.status.value}" + (f", {cut} + {len(res.plan)} steps" if res.plan else ""))
        if res.plan is None:
            return None
        unit = task.unit_cost and o.costs is None
        return Plan(plan.actions[:cut] + res.plan.actions, None if unit else prefix_cost + (res.plan.cost or 0.0))

    # ------------------------------------------------------------------ 4./5. checks
    def add_collision(self, pred: str, args: tuple[str, ...], part: str | None) -> None:
        self.state.collision_facts.add((pred, args))
        self.state.blocked.append((args[0], tuple(self.geo.did(x) for x in args[1:]), part))

    def lazy_check(self, task: Task, plan: Plan) -> list[tuple[int, str, tuple[str, ...], str | None]]:
        """Test the (motion, object) pairs ``plan`` relies on; returns the collisions found
        (step, trajectory, object key, robot part), each added as a fact."""
        st, geo = self.state, self.geo
        ts = time.perf_counter()
        found = []
        pairs = _relied_pairs(self.domain, self.guards, task, plan)
        by_traj: dict[str, list] = {}
        for _, pred, args in pairs:
            if (pred, args) not in st.collision_facts:
                by_traj.setdefault(args[0], []).append(tuple(geo.did(x) for x in args[1:]))
        for traj, keys in by_traj.items():  # one checker per motion for all its pairs (same answers)
            geo.prefetch(traj, keys)
        for step, pred, args in pairs:
            if (pred, args) in st.collision_facts:
                continue
            if self.test_of_pred[pred].fn(*args):
                key = tuple(geo.did(x) for x in args[1:])
                part = geo.robot_part_of(args[0], key)
                self.add_collision(pred, args, part)
                found.append((step, args[0], key, part))
                st.first_blocked = min(st.first_blocked, step)
        self.lap("check", ts)
        return found

    def dense_check(self, plan: Plan, *, drop: bool = True) -> Certificate | Collision:
        """Certify ``plan`` (no clearances); a collision with a movable object becomes a fact, one with
        the static cell drops the motion (``drop``) and grounds again."""
        st = self.state
        ts = time.perf_counter()
        outcome = certify(self.geo, self.domain, plan, density=self.options.density, clearance=False)
        self.lap("certify", ts)
        if isinstance(outcome, Collision):
            st.dense += 1
            st.first_blocked = min(st.first_blocked, outcome.step)
            if outcome.key is not None:
                pred = "traj_collides_beam" if len(outcome.key) == 1 else "traj_collides_clamp"
                self.add_collision(pred, (outcome.trajectory, *(self.geo.pddl(x) for x in outcome.key)), outcome.robot_part)
            elif drop:
                st.dropped += 1
                st.certified.pop(outcome.trajectory, None)
                self.regrounding()
            self.report("certify", f"dense check: {outcome.trajectory} hits {outcome.obstacle} with {outcome.robot_part}")
        return outcome

    def _describe(self, traj: str, obstacle: str, part: str | None, step: int) -> str:
        m = self.geo.motions.get(traj)
        return f"{m.label if m else traj} hits {obstacle}" + (f" with {part}" if part else "") + f" at step {step + 1}"

    # ------------------------------------------------------------------ one level
    def search_level(self) -> tuple[Task, Plan, Certificate] | None:
        """Search, check and repair on the motions of this level until a plan passes the dense check
        (returned with its task and certificate) or the search finds none (None)."""
        st = self.state
        self.regrounding()
        st.rejected = None
        while True:
            if self.out_of_time():
                raise _OutOfTime
            task = self.ground(self.first_problem)
            plan = None
            if st.rejected is not None and 0 < st.first_blocked < len(st.rejected.actions):
                plan = self.repair(task, st.rejected, st.first_blocked)
                if self.out_of_time():
                    raise _OutOfTime
            if plan is None:
                res = self.search(task)
                if (res.status is Status.MEMORY_LIMIT and self.options.derived_order
                        and self.options.warm_search_states is not None and not self.out_of_time()):
                    return None  # a derived order's level found nothing within its state budget: not a proof
                if res.status is Status.MEMORY_LIMIT and self._level_capped() and not self.out_of_time():
                    return None  # (R) this level found nothing within its state budget: sample the next one
                if res.status in (Status.TIME_LIMIT, Status.MEMORY_LIMIT):
                    raise _OutOfTime
                if res.plan is None:
                    if (res.status is Status.UNSOLVABLE and not st.collision_facts and not self.missing()
                            and self.first_problem is self.problem):
                        # every motion assumed free and no plan: no sampling can help
                        st.proofs.append(Proof("no symbolic plan", "", "the task has no plan even with every motion "
                                               "assumed collision-free"))
                    return None
                plan = res.plan
            st.rejected, st.first_blocked = plan, 1 << 30
            found = self.lazy_check(task, plan)
            self.report("check", f"{len(found)} collision(s) found" if found else "every relied-on pair is free")
            if found:
                continue
            outcome = self.dense_check(plan)
            if isinstance(outcome, Collision):
                continue
            if self.options.process_candidates:
                final = self.certify(task, plan)
                if isinstance(final, Collision):
                    self.reject_process(final)
                    continue
                outcome = final
            return task, plan, outcome

    # ------------------------------------------------------------------ 6. improvement
    def publish(self, plan: Plan, cert: Certificate, task: Task) -> None:
        """``plan`` is the new best certified plan (with ``process_candidates``: its certificate complete,
        robot process and clearances included, and validated on ``task``): keep it and hand it to ``on_plan``."""
        st = self.state
        st.best_cost = plan.cost if plan.cost is not None else float(len(plan.actions))
        st.best = self.result(TampStatus.SOLVED, plan, cert)
        st.best_task = task
        if self.on_plan is not None:
            self.on_plan(st.best)

    def improve(self, task: Task, plan: Plan, cert: Certificate) -> tuple[Task, Plan, Certificate]:
        """Improve the certified plan on the motions sampled so far and the collisions known
        (:func:`robarch.search.improve.improve_plan`). Every cheaper candidate is lazily checked and
        densely certified before it replaces the plan; a collision found adds its fact and the round
        is repeated (the incumbent stays valid: the pairs it relies on are free); a candidate whose
        motion hits the static cell ends the improvement."""
        o = self.options
        first, largest = o.improve_states if o.improve_states is not None else IMPROVE_STATES["free" if o.free_order else "fixed"]
        inc = _LoopIncumbent(self, task, plan, cert)
        ts = time.perf_counter()
        # period moves wherever the order is free: free-order E06, and E04 (its task has no fixed order)
        unordered = o.free_order or self.experiment == "E04"
        end = self.work_deadline()
        try:
            improve_plan(inc, options=ImproveOptions(first_states=first, max_states=largest, polish_first=True,
                                                     period_moves=o.period_moves if unordered else 0,
                                                     gap_states=o.period_gap_states, gap_heuristic=o.period_heuristic,
                                                     space_states=o.period_space_states, seed=o.search_seed),
                         deadline=end)
        finally:
            self.lap("improve", ts - inc.outside)
        # the improvement returns at its deadline: cut (the reserve may have shrunk since, with a shorter plan)
        if end is not None and time.perf_counter() >= end:
            self.state.cut = True
        return inc.task, inc.plan, inc.cert

    def steer(self) -> int:
        """Collision facts steering the samplers: for every assembly motion found blocked by a beam, its
        sampler draws one motion with that beam in its scene (once per sampler and beam). Returns the
        number of new motions (the task is grounded anew when there are any)."""
        st = self.state
        ts = time.perf_counter()
        owner = {n: inst for inst in self.insts for n in inst.outputs}
        new = 0
        for traj, key, _ in list(st.blocked):
            inst = owner.get(traj)
            if len(key) != 1 or inst is None or inst.stream != "sample_assembly_motion":
                continue
            mark = (inst.stream, inst.inputs, key[0])
            if mark in st.steered:
                continue
            st.steered.add(mark)
            m = next(inst.binding.fn(*inst.inputs, avoid=key), None)
            if m is None:
                continue
            inst.outputs.append(m.name)
            st.certified[m.name] = certified_facts(self.sdefs[inst.stream], inst.inputs, (m.name,))
            new += 1
        self.lap("sample", ts)
        if new:
            self.regrounding()
            self.report("sample", f"{new} motion(s) sampled clear of the beams that blocked earlier ones")
        return new

    # ------------------------------------------------------------------ 7. the final certificate
    def certify(self, task: Task, plan: Plan) -> Certificate | Collision:
        """The dense check once more, with clearances and the robot process (pick-ups, tool storage, retracts,
        free moves: :func:`robarch.tamp.certify.certify_process`), and validation on the grounded task and on
        the unstripped lifted domain with every certified and collision fact. A process that cannot be
        completed is returned as its :class:`Collision` (phase "process"; see :meth:`reject_process`)."""
        st = self.state
        ts = time.perf_counter()
        end = self.work_deadline()
        try:
            outcome = certify(self.geo, self.domain, plan, density=self.options.density, process_memo=self.process_memo,
                              deadline=None if end is None else Deadline(time.monotonic() + end - time.perf_counter()))
        except TimeLimitReached:
            raise _OutOfTime from None
        finally:
            self.lap("certify", ts)
        if plan.actions:
            st.process_rate = (time.perf_counter() - ts) / len(plan.actions)
        if isinstance(outcome, Collision):
            if outcome.phase == "process":
                return outcome
            # the plan's own trajectories passed the same dense check moments ago: a bug
            raise InternalError(f"internal error: the certified plan failed its final check: {outcome}")
        ts = time.perf_counter()
        check = validate_plan(task, plan)
        full = validate_plan((self.domain, _full_problem(self.problem, st.certified, st.collision_facts)), plan)
        self.lap("validate", ts)
        if not (check.valid and full.valid):  # a bug, never bad input
            raise InternalError(f"internal error: the TAMP plan failed validation: {check if not check.valid else full}")
        return outcome

    def reject_process(self, outcome: Collision, *, keep: frozenset[str] | None = None) -> bool:
        """The robot process of the plan found no motion somewhere (a pick-up, a tool storage move, a free
        move): a movable object in the way becomes a collision fact, else the trajectory the process could not
        reach is dropped (its sampler gives another at the next level); the search starts again. ``keep``
        (an improvement candidate): the trajectories of the certified incumbent, never dropped — then False
        is returned where nothing was learnt (the candidate is passed over); None: nothing to keep, and a
        failure nothing can repair raises ``_NoRepair``."""
        st = self.state
        self.report("certify", f"rejected: {outcome.message or outcome.obstacle}")
        st.process_failures.append(outcome.message or f"{outcome.robot_part} hits {outcome.obstacle} at step {outcome.step + 1}")
        if not self.options.process_candidates:
            st.best, st.best_cost = None, None  # the plans published so far were not process-certified
        if keep is not None and outcome.key is None and (outcome.trajectory is None or outcome.trajectory in keep
                                                         or outcome.trajectory not in st.certified):
            return False
        if outcome.key is not None and outcome.trajectory is not None:
            pred = "traj_collides_beam" if len(outcome.key) == 1 else "traj_collides_clamp"
            self.add_collision(pred, (outcome.trajectory, *(self.geo.pddl(x) for x in outcome.key)), outcome.robot_part)
        elif outcome.trajectory is not None and outcome.trajectory in st.certified:
            st.dropped += 1
            st.certified.pop(outcome.trajectory)
            self.regrounding()
        else:
            raise _NoRepair(outcome)
        return True

    # ------------------------------------------------------------------ the run
    def run(self) -> TampResult:
        """Run to a certified plan, a proof, the sampling budget or the deadline. A KeyboardInterrupt ends
        the run with status INTERRUPTED and the best certified plan so far."""
        try:
            return self._run()
        except KeyboardInterrupt:
            best = self.state.best
            if best is None:
                return self.finish(TampStatus.INTERRUPTED)
            self.report("done", TampStatus.INTERRUPTED.value)
            return replace(best, status=TampStatus.INTERRUPTED, statistics=self.statistics())

    def _run(self) -> TampResult:
        st = self.state
        try:  # (G) setting up and the static proofs grow with the design: they look at the deadline too
            self.setup()
            if self.prove_static():
                return self.finish(TampStatus.UNSOLVABLE_PROVEN)
        except TimeLimitReached:
            return self.finish(TampStatus.TIME_LIMIT)
        top = self.options.levels()
        try:
            while True:
                st.level += 1
                if st.level > top:
                    st.level = top
                    if not st.proofs:
                        self.prove_symbolic()
                    return self.finish(TampStatus.UNSOLVABLE_PROVEN if st.proofs else TampStatus.UNSOLVABLE_INCOMPLETE)
                new = self.sample()
                missing = self.missing()
                self.report("sample", f"level {st.level}: {new} new motions, {len(st.certified)} in all"
                            + (f"; {len(missing)} sampler(s) still without a motion" if missing else ""))
                if self.options.necessary_streams and missing:
                    continue  # no plan can exist yet: sample more
                if new == 0 and st.level > 1:
                    continue  # the same task as the level before
                while True:
                    found = self.search_level()
                    if st.proofs:
                        return self.finish(TampStatus.UNSOLVABLE_PROVEN)
                    if found is None:
                        break
                    task, plan, cert = found
                    if self.first_problem is not self.problem:  # warm start: improve over free orders
                        task = self.ground(self.problem)
                    self.publish(plan, cert, task)
                    task, plan, cert = self.improve(task, plan, cert)
                    rounds = self.options.steer_rounds
                    for _ in range(rounds if rounds is not None else (2 if self.experiment == "E04" else 0)):
                        if st.cut or self.out_of_time() or not self.steer():
                            break
                        task = self.ground(st.grounded_problem)
                        task, plan, cert = self.improve(task, plan, cert)
                    if self.options.process_candidates:
                        # every plan kept was certified in full when it was found (process and clearances)
                        if st.cut or self.out_of_time():  # the improvement was cut by the deadline
                            st.cut = True
                            return self.finish(TampStatus.TIME_LIMIT, plan, cert)
                        return self.finish(TampStatus.SOLVED, plan, cert)
                    final = self.certify(task, plan)
                    if isinstance(final, Certificate):
                        return self.finish(TampStatus.TIME_LIMIT if st.cut or self.out_of_time() else TampStatus.SOLVED, plan, final)
                    self.reject_process(final)
        except (_OutOfTime, TimeLimitReached):  # (G) TimeLimitReached: grounding past the deadline
            best = st.best
            if best is not None and self.options.process_candidates:
                # cut by the deadline with a plan certified in full: end with it (not solved: stopped early)
                st.cut = True
                return self.finish(TampStatus.TIME_LIMIT, best.plan, best.certificate)
            if best is not None and st.best_task is not None:  # only dense-checked so far: certify it in the reserve
                st.cut = True
                self.deadline = None
                final = self.certify(st.best_task, best.plan)
                if isinstance(final, Certificate):
                    return self.finish(TampStatus.TIME_LIMIT, best.plan, final)
                st.best = None
            return self.finish(TampStatus.TIME_LIMIT)
        except _NoRepair as exc:
            st.best = None
            self.report("certify", f"the robot process has no motion: {exc.args[0].message}")
            return self.finish(TampStatus.UNSOLVABLE_INCOMPLETE)


class _LoopIncumbent:
    """The loop's side of :func:`robarch.search.improve.improve_plan`: the current task and certified plan,
    and the geometric checks a cheaper candidate must pass."""

    def __init__(self, loop: TampLoop, task: Task, plan: Plan, cert: Certificate) -> None:
        self.loop, self.task, self.plan, self.cert = loop, task, plan, cert
        self._cache: dict = {}
        #: candidates whose robot process failed with nothing learnt: offered again, passed over at once
        #: (the process of a plan is deterministic: its certificate fails the same way)
        self.passed: set[tuple[Action, ...]] = set()
        self.outside = 0.0  # seconds spent in checks (timed as check / certify, not improve)

    def view(self) -> View:
        o = self.loop.options
        t, cache = self.task, self._cache
        if cache.get("task") is not t:
            c = Compiled(t.with_costs(o.costs) if o.costs else t)
            sym = (find_symmetries(t, c) or None) if o.free_order and o.pngs_symmetry else None
            cache.update(task=t, c=c, var=black_variable(c), plan=None, sym=sym)
        if cache["plan"] is not self.plan:
            cache.update(plan=self.plan, ops=_op_indices(cache["c"], t, self.plan))
        return View(cache["c"], cache["ops"], cache["var"], cache["sym"])

    def offer(self, cand: list[int], what: str) -> Verdict:
        ts = time.perf_counter()
        try:
            return self._offer(cand, what)
        finally:
            self.outside += time.perf_counter() - ts

    def _offer(self, cand: list[int], what: str) -> Verdict:
        loop, o = self.loop, self.loop.options
        v = self.view()
        c, t = v.compiled, self.task
        cost = plan_cost(c, cand)
        if cost >= plan_cost(c, v.ops) - 1e-9:
            return Verdict.WORSE
        unit = t.unit_cost and o.costs is None
        acts = tuple(Action(t.operators[k].name, t.operators[k].args) for k in cand if not t.operators[k].artificial)
        candidate = Plan(acts, None if unit else cost)
        if acts in self.passed:
            return Verdict.WORSE
        loop.report("improve", f"{what}: candidate of cost {cost:g}, {len(acts)} steps")
        found = loop.lazy_check(t, candidate)
        if found:
            step, traj, key, part = found[0]
            obstacle = key[0] if len(key) == 1 else f"the clamp on {key[0]}-{key[1]}"
            loop.report("improve", f"rejected: {loop._describe(traj, obstacle, part, step)}")
            self.task = loop._task_again()
            return Verdict.RETRY
        outcome = loop.dense_check(candidate, drop=False)
        if isinstance(outcome, Collision):
            loop.report("improve", f"rejected: {loop._describe(outcome.trajectory, outcome.obstacle, outcome.robot_part, outcome.step)}")
            if outcome.key is None:
                return Verdict.STOP  # the static cell (or a stored tool) in the way: keep the certified plan
            self.task = loop._task_again()
            return Verdict.RETRY
        if o.process_candidates:
            # the robot process too, before the candidate is kept or written: when it would not finish before
            # the deadline, the improvement ends here with the incumbent (certified in full)
            if not loop.process_fits(candidate):
                raise _OutOfTime
            final = loop.certify(t, candidate)
            if isinstance(final, Collision):
                keep = frozenset(x for a in self.plan.actions for x in a.args if x in loop.state.certified)
                if not loop.reject_process(final, keep=keep):
                    self.passed.add(acts)
                    return Verdict.WORSE  # nothing learnt: this candidate is passed over
                self.task = loop._task_again()
                return Verdict.RETRY
            outcome = final
        self.plan, self.cert = candidate, outcome
        loop.state.improvements += 1
        loop.publish(candidate, outcome, self.task)
        return Verdict.BETTER


# -------------------------------------------------------------------------- lazy checks


def _replay_states(task: Task, plan: Plan) -> list[set]:
    """The set of true fluent atoms (predicate, args) before each action of ``plan``."""
    by: dict[tuple, list] = {}
    for op in task.operators:
        if not op.artificial:
            by.setdefault((op.name, op.args), []).append(op)
    state = set(task.init)
    out = []
    for a in plan.actions:
        out.append({task.atoms[i] for i in state})
        for op in by.get((a.name, tuple(a.args)), ()):
            if all(p in state for p in op.pre) and not any(p in state for p in op.pre_neg):
                state = (state - set(op.delete)) | set(op.add)
                break
    return out


def _relied_pairs(domain: Domain, guards: dict[str, list[Guard]], task: Task, plan: Plan) -> list[tuple[int, str, tuple[str, ...]]]:
    """(step, test predicate, test args) the plan assumes false, in plan order."""
    states = _replay_states(task, plan)
    out = []
    for i, a in enumerate(plan.actions):
        gs = guards.get(a.name)
        if not gs:
            continue
        b = {p.name: v for p, v in zip(domain.action(a.name).parameters, a.args)}
        by_pred: dict[str, list] = {}
        for pred, args in states[i]:
            by_pred.setdefault(pred, []).append(args)
        for g in gs:
            bindings = [dict(b)]
            for atom in g.guards:
                nxt = []
                for bb in bindings:
                    for args in by_pred.get(atom.predicate, ()):
                        nb = dict(bb)
                        if all(nb.setdefault(t, v) == v if t.startswith("?") else t == v for t, v in zip(atom.args, args)):
                            nxt.append(nb)
                bindings = nxt
            for bb in bindings:
                out.append((i, g.test.predicate, tuple(bb.get(t, t) for t in g.test.args)))
    return out


def required_before(design: Design, *, fixed_order: bool) -> dict[str, frozenset[str]]:
    """Beam id -> the beams every plan assembles before it: the transitive earlier-beams of its
    joints, and with a fixed order every beam before it in the order."""
    earlier: dict[str, set[str]] = {b.id: set() for b in design.beams}
    for j in design.joints:
        earlier[j.later].add(j.earlier)
    out: dict[str, frozenset[str]] = {}
    # iterative depth-first closure (a long chain of joints must not hit Python's recursion limit); the joint
    # order is acyclic (the design loader checks it), so every beam is finished once its earlier beams are
    for root in earlier:
        stack = [(root, False)]
        while stack:
            b, ready = stack.pop()
            if b in out:
                continue
            if ready:
                acc: set[str] = set()
                for e in earlier[b]:
                    acc |= {e} | out[e]
                out[b] = frozenset(acc)
                continue
            stack.append((b, True))
            stack.extend((e, False) for e in earlier[b] if e not in out)
    if fixed_order and design.assembly_order:
        order = list(design.assembly_order)
        for i, b in enumerate(order):
            out[b] = out[b] | frozenset(order[:i])
    return out


def _op_indices(c: Compiled, task: Task, plan: Plan) -> list[int]:
    """The operator indices ``plan`` applies on ``task`` (the first applicable one per step)."""
    by: dict[tuple, list[int]] = {}
    for k, op in enumerate(task.operators):
        if not op.artificial:
            by.setdefault((op.name, op.args), []).append(k)
    s = c.init
    out = []
    for a in plan.actions:
        for k in by.get((a.name, tuple(a.args)), ()):
            if s & c.pre_mask[k] == c.pre_mask[k] and not s & c.neg_mask[k]:
                out.append(k)
                s = (s & c.keep_mask[k]) | c.add_mask[k]
                break
        else:
            raise InternalError(f"internal error: plan step {a} does not apply on the grounded task")
    # artificial goal operators (disjunctive goals) are left to the search's own plans
    return out


def _full_problem(problem, certified: Mapping[str, list], collisions) -> object:
    """The PDDL problem with the trajectory objects, their certified facts and every collision
    found: the returned plan is validated on it against the unstripped lifted domain."""
    objs = tuple(TypedName(n, ("trajectory",)) for n in sorted(certified, key=lambda x: int(x[1:])))
    init = tuple(problem.init) + tuple(Atom(p, a) for fs in certified.values() for p, a in fs) + tuple(
        Atom(p, a) for p, a in sorted(collisions))
    return replace(problem, objects=tuple(problem.objects) + objs, init=init)


def plan_tamp(
    design: Design,
    experiment: str,
    *,
    rng: np.random.Generator,
    cell: Workcell | None = None,
    progress: Callable[[Progress], None] | None = None,
    on_plan: Callable[[TampResult], None] | None = None,
    reuse: MotionMemo | dict | None = None,
    options: TampOptions | None = None,
    **option_kwargs,
) -> TampResult:
    """Plan ``experiment`` (E04 or E06) for ``design`` with geometry in the loop (:class:`TampLoop`).

    Keyword options are the fields of :class:`TampOptions` (``free_order``, ``costs``, ``timeout``,
    ``max_level``, ``improve_states``, ``warm_start``, …), or pass ``options``. ``reuse``: a
    :class:`MotionMemo` (or a dict the caller keeps between runs on one ``cell``; the memo is kept in
    it) shares sampled motions between runs. With free order and no order to start from, the
    first plan's order is derived from the geometry (:func:`robarch.tamp.order.plan_free_order`).
    """
    opts = replace(options, **option_kwargs) if options is not None else TampOptions(**option_kwargs)
    memo = reuse
    if isinstance(reuse, dict):
        memo = reuse.setdefault("memo", MotionMemo())
    if opts.free_order and opts.warm_start and experiment.upper() == "E06":
        from robarch.tamp.order import plan_free_order

        return plan_free_order(design, experiment, rng=rng, options=opts, cell=cell, progress=progress, on_plan=on_plan, memo=memo)
    return TampLoop(design, experiment, rng=rng, options=opts, cell=cell, progress=progress, on_plan=on_plan, memo=memo).run()


__all__ = ["DEFAULT_LEVELS", "IMPROVE_STATES", "LoopState", "MotionMemo", "Progress", "TIMED_LEVELS", "TampError", "TampLoop",
           "TampOptions", "TampResult", "TampStatistics", "TampStatus", "plan_tamp", "required_before"]
