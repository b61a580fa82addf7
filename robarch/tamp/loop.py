"""The incremental TAMP loop with lazy collision tests.

1. Generate the experiment's domain, problem and stream file; bind the
   streams (:func:`robarch.tamp.streams.build_registry`).
2. Level ``L``: call every sampler instance that has fewer than ``L``
   outputs once more; each new motion becomes a ``trajectory`` object with
   its certified facts.
3. Ground once for the level from the domain without its collision guards
   (:mod:`robarch.tamp.compile`), search. Collision facts are absent, so the
   planner assumes every motion free.
4. Lazy check: replay the plan and test only the (motion, object) pairs its
   negated-exists preconditions rely on — the beams assembled and clamps on
   joints in the state where the motion runs. Each collision is folded into
   the grounded task (``not assembled(o)`` plus its positive complement on
   the operators of that motion, no new grounding) and the search runs
   again: another order, another motion.
5. A plan whose pairs are all free is certified densely
   (:func:`robarch.tamp.certify.certify`); a dense collision is added like a
   lazy one, a motion that hits the static cell is dropped.
6. The first certified plan is improved (action elimination, block
   relocation, plan neighbourhood graph search) on the same motions; each
   better candidate goes through 4 and 5 before it replaces the plan. With
   free order and a design order, the first plan is found under that order
   (warm start) and improved over free orders.
7. No plan at a level: raise the level. The run stops at a certified plan, at
   ``max_level`` or when every sampler is exhausted (unsolvable at the
   sampling budget, with a :class:`~robarch.tamp.diagnose.Diagnosis`), or at
   the deadline.
"""
from __future__ import annotations

import enum
import json
import random
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

import numpy as np

from robarch.design.model import Design
from robarch.errors import RobarchError
from robarch.generate import STREAM_EXPERIMENTS, generate
from robarch.geometry import Workcell
from robarch.pddl import Grounder, parse_domain, parse_problem, parse_stream_file
from robarch.pddl.ast import Atom, Domain, TypedName
from robarch.pddl.ground import Task
from robarch.plans import Action, Plan
from robarch.search import Status, solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.search.engine import Budget, Limit, eliminate_actions, neighbourhood_search, plan_cost, relocate_blocks
from robarch.search.invariants import black_variable
from robarch.search.periods import improve_periods
from robarch.search.symmetry import find_symmetries
from robarch.tamp.certify import Certificate, Collision, certify, replay
from robarch.tamp.compile import CollisionFolder, Guard, guards_of, strip_guards
from robarch.tamp.diagnose import Diagnosis, diagnose
from robarch.tamp.streams import SAMPLER, Binding, GeometryStreams, Motion, build_registry, certified_facts, instances


#: plan improvement after the first certified plan: first and largest neighbourhood (states)
#: (fixed order: one size; the neighbourhoods are nested, so the smaller rounds found nothing the 16384-state one misses
#: on CantiBox, and cost 0.1–0.25 s; free order climbs from small rounds, where each accepted candidate moves the plan)
IMPROVE_STATES: dict[str, tuple[int, int]] = {"fixed": (16384, 16384), "free": (1000, 262144)}
#: free order: the neighbourhood search identifies states up to interchangeable objects (the clamps of a type)
PNGS_SYMMETRY = True
#: a search on from the prefix of a rejected plan gives up after this many states (then: a full search)
REPAIR_STATES = 2000
#: the symbolic planner's lookahead along red-black plans: off here. On the collision-folded E06 tasks
#: it sends the first search of Mid (fixed order) through 9357 states instead of 2914 (5.5 s of search
#: instead of 0.9 s); on Left and Right it changes little
LOOKAHEAD = False
#: free order: candidate skeletons per improvement round for moving beams between the periods of one gripper
#: (:func:`robarch.search.periods.improve_periods`; a count, so the result is deterministic), and the state
#: budget of one re-planned gap between periods
PERIOD_MOVES = 500
PERIOD_GAP_STATES = 1000


class TampStatus(enum.Enum):
    SOLVED = "solved"
    UNSOLVABLE = "unsolvable at the sampling budget"
    TIME_LIMIT = "time limit reached"

    @property
    def solved(self) -> bool:
        return self is TampStatus.SOLVED


class TampError(RobarchError):
    """The loop was asked for something it cannot do (e.g. an experiment without streams)."""


@dataclass(frozen=True, slots=True)
class Progress:
    """One progress report: what the loop is doing and its counters so far."""

    phase: str  # sample | search | check | certify | done
    level: int
    samples: int
    checks: int
    searches: int
    elapsed: float
    message: str = ""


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


@dataclass(slots=True)
class _Instance:
    stream: str
    inputs: tuple[str, ...]
    binding: Binding
    gen: object = None
    outputs: list = field(default_factory=list)
    exhausted: bool = False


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


# -------------------------------------------------------------------------- the loop


def required_before(design: Design, *, fixed_order: bool) -> dict[str, frozenset[str]]:
    """Beam id -> the beams every plan assembles before it: the transitive earlier-beams of its
    joints, and with a fixed order every beam before it in the order."""
    earlier: dict[str, set[str]] = {b.id: set() for b in design.beams}
    for j in design.joints:
        earlier[j.later].add(j.earlier)
    out: dict[str, frozenset[str]] = {}

    def closure(b: str, stack: tuple[str, ...] = ()) -> frozenset[str]:
        if b in out:
            return out[b]
        acc: set[str] = set()
        for e in earlier[b]:
            if e not in stack:
                acc |= {e} | closure(e, stack + (b,))
        out[b] = frozenset(acc)
        return out[b]

    for b in earlier:
        closure(b)
    if fixed_order and design.assembly_order:
        order = list(design.assembly_order)
        for i, b in enumerate(order):
            out[b] = out[b] | frozenset(order[:i])
    return out


def plan_tamp(
    design: Design,
    experiment: str,
    *,
    rng: np.random.Generator,
    free_order: bool = False,
    costs: Mapping[str, float] | None = None,
    timeout: float | None = None,
    max_level: int = 4,
    search: str = "lazy-gbfs",
    heuristic: str | None = None,
    search_seed: int = 0,
    density: int = 5,
    cell: Workcell | None = None,
    progress: Callable[[Progress], None] | None = None,
    stream_options: Mapping[str, object] | None = None,
    necessary_streams: bool = True,
    improve_states: tuple[int, int] | None = None,
    warm_start: bool = True,
    reuse: dict | None = None,
) -> TampResult:
    """Plan ``experiment`` (E04 or E06) for ``design`` with geometry in the loop.

    ``costs`` maps action names to costs (e.g. measured durations); ``rng``
    drives every sampler. The returned plan (if any) has been validated on the
    final grounded task and certified densely. ``necessary_streams``: every
    sampler instance is needed by every plan (true of the robarch domains: each
    beam is assembled, each clamped joint gets a clamp that must come back), so
    one that has no motion at all ends the run as unsolvable at once.
    ``improve_states``: the first and the largest neighbourhood (states) of the
    plan improvement after the first certified plan (doubling when a round finds
    nothing better; a count, not a time, so runs are deterministic); ``(1, 0)``
    turns improvement off. Default: 16384 states with a fixed order, 1000 up to 262144
    with free order (:data:`IMPROVE_STATES`). ``warm_start`` (free order only, designs with an
    ``assembly_order``): find the first certified plan with the design's order as
    an extra constraint, then improve it over free orders (see docs/tamp.md).
    ``reuse``: a dict the caller keeps between runs on one ``cell``; a run whose samplers
    would see the same scenes with the same options and generator state (E06 with a fixed
    order, then free order with the warm start, same seed) takes the earlier run's sampled
    motions, test results and dense checks instead of computing them again; the motions
    are the same, so is the plan. Its statistics count only what the run itself computed.
    """
    t0 = time.perf_counter()
    deadline = None if timeout is None else t0 + timeout
    if improve_states is None:
        improve_states = IMPROVE_STATES["free" if free_order else "fixed"]
    experiment = experiment.upper()
    if experiment not in STREAM_EXPERIMENTS:
        raise TampError(f"the TAMP loop plans {', '.join(STREAM_EXPERIMENTS)}; {experiment} has no streams")
    times: dict[str, float] = {}

    def lap(name: str, since: float) -> None:
        times[name] = times.get(name, 0.0) + time.perf_counter() - since

    ts = time.perf_counter()
    files = generate(design, experiment, free_order=free_order)
    src = f"{design.name}-{experiment}"
    domain = parse_domain(files.domain, f"{src}-domain.pddl")
    problem = parse_problem(files.problem, f"{src}-problem.pddl", domain=domain)
    sfile = parse_stream_file(files.stream, f"{src}-stream.pddl", domain=domain)
    warm = free_order and warm_start and experiment == "E06" and bool(design.assembly_order)
    # the problem the first certified plan is searched on: with a warm start, the design's order
    first_problem = problem
    if warm:
        first_problem = parse_problem(generate(design, experiment, free_order=False).problem, f"{src}-problem.pddl", domain=domain)
    lap("parse", ts)
    cell = cell or Workcell.from_design(design)
    required = required_before(design, fixed_order=experiment == "E06" and (warm or not free_order))
    memo_key = None
    if reuse is not None:  # same cell, samplers' scenes, options and generator state: the same motions
        memo_key = (id(cell), design.name, tuple(sorted((b, tuple(sorted(v))) for b, v in required.items())),
                    repr(sorted((stream_options or {}).items())), json.dumps(rng.bit_generator.state, sort_keys=True, default=str))
    memo = reuse.get(memo_key) if reuse is not None else None
    geo = memo[0] if memo else GeometryStreams(cell, rng, required=required, **dict(stream_options or {}))
    registry = build_registry(sfile, geo)
    test_of_pred: dict[str, Binding] = {}
    for s in sfile.streams:
        if registry[s.name].kind != SAMPLER:
            for pred, _ in certified_facts(s, tuple(v.name for v in s.inputs), ()):
                test_of_pred[pred] = registry[s.name]
    guards = guards_of(domain, set(test_of_pred))

    facts: dict[str, set] = {}
    for a in problem.init:
        facts.setdefault(a.predicate, set()).add(a.args)
    insts: list[_Instance] = []
    for s in sfile.streams:
        if registry[s.name].kind == SAMPLER:
            for inp in instances(s, facts):
                insts.append(_Instance(s.name, inp, registry[s.name]))
    sdefs = {s.name: s for s in sfile.streams}
    certified: dict[str, list] = {}  # motion name -> its certified facts
    if memo and [(i.stream, i.inputs) for i in memo[1]] == [(i.stream, i.inputs) for i in insts]:
        insts = memo[1]  # an earlier run's instances: their motions, generators and the geometry's caches
        for inst in insts:
            for name in inst.outputs:
                certified[name] = certified_facts(sdefs[inst.stream], inst.inputs, (name,))
    elif memo:
        geo = GeometryStreams(cell, rng, required=required, **dict(stream_options or {}))
        registry = build_registry(sfile, geo)
        test_of_pred = {p: registry[b.name] for p, b in test_of_pred.items()}
        insts = [_Instance(i.stream, i.inputs, registry[i.stream]) for i in insts]
    if reuse is not None:
        reuse[memo_key] = (geo, insts)
    collision_facts: set = set()
    blocked: list = []
    counters = geo.counters
    base = replace(counters)  # this run's counts are the differences (a reused geometry has counted before)
    searches = 0
    expanded = 0
    dense = 0
    dropped = 0
    level = 0
    last_task: Task | None = None

    def count(name: str) -> int:
        return getattr(counters, name) - getattr(base, name)

    def report(phase: str, message: str = "") -> None:
        if progress is not None:
            progress(Progress(phase, level, count("samples"), count("collision_tests"), searches, time.perf_counter() - t0, message))

    def stats() -> TampStatistics:
        return TampStatistics(level, searches, count("sampler_calls"), count("samples"), count("sampler_failures"),
                              count("collision_tests"), count("collisions_found"), dense, dropped, count("waypoint_checks"),
                              len(last_task.facts) if last_task else 0, len(last_task.operators) if last_task else 0,
                              expanded, tuple(sorted(times.items())), improve_rounds)

    def finish(status: TampStatus, plan=None, cert=None) -> TampResult:
        diag = None
        if not status.solved:
            diag = diagnose(geo, insts_view(), blocked, status.value, level=level, searches=searches)
        used = {}
        if plan is not None:
            for a in plan.actions:
                for x in a.args:
                    if x in geo.motions:
                        used[x] = geo.motions[x]
        report("done", status.value)
        return TampResult(status, plan, used, cert, diag, stats(), design.name, experiment, free_order, tuple(blocked), geo, domain)

    def insts_view():
        return [(i.stream, i.inputs, len(i.outputs), i.exhausted) for i in insts]

    def out_of_time() -> bool:
        return deadline is not None and time.perf_counter() > deadline

    def add_collision(pred: str, args: tuple[str, ...], part: str | None) -> None:
        collision_facts.add((pred, args))
        blocked.append((args[0], tuple(geo.did(x) for x in args[1:]), part))

    #: the first plan step where the last checks found a collision (the plan before it still applies)
    first_blocked = [1 << 30]
    stripped = strip_guards(domain, set(test_of_pred))
    folder: CollisionFolder | None = None
    improve_rounds = 0

    def make_task(grounder: Grounder) -> Task:
        nonlocal folder
        if stripped is None:  # guards the folder does not understand: ground them
            extra = [f for fs in certified.values() for f in fs] + sorted(collision_facts)
            return grounder.ground(extra)
        if folder is None:
            folder = CollisionFolder(grounder.ground([f for fs in certified.values() for f in fs]), domain, guards)
        return folder.apply(sorted(collision_facts))

    def lazy_check(task: Task, plan: Plan) -> int:
        ts = time.perf_counter()
        new_coll = 0
        pairs = _relied_pairs(domain, guards, task, plan)
        by_traj: dict[str, list] = {}
        for _, pred, args in pairs:
            if (pred, args) not in collision_facts:
                by_traj.setdefault(args[0], []).append(tuple(geo.did(x) for x in args[1:]))
        for traj, keys in by_traj.items():  # one checker per motion for all its pairs (same answers)
            geo.prefetch(traj, keys)
        for step, pred, args in pairs:
            if (pred, args) in collision_facts:
                continue
            test = test_of_pred[pred]
            if test.fn(*args):
                key = tuple(geo.did(x) for x in args[1:])
                add_collision(pred, args, geo.robot_part_of(args[0], key))
                new_coll += 1
                first_blocked[0] = min(first_blocked[0], step)
        lap("check", ts)
        return new_coll

    def dense_check(plan: Plan, *, drop: bool = True) -> Certificate | Collision:
        """Certify ``plan`` (no clearances); a collision with a movable object becomes a fact,
        one with the static cell drops the motion (``drop``) and grounds again."""
        nonlocal dense, dropped, folder
        ts = time.perf_counter()
        outcome = certify(geo, domain, plan, density=density, clearance=False)
        lap("certify", ts)
        if isinstance(outcome, Collision):
            dense += 1
            first_blocked[0] = min(first_blocked[0], outcome.step)
            if outcome.key is not None:
                pred = "traj_collides_beam" if len(outcome.key) == 1 else "traj_collides_clamp"
                add_collision(pred, (outcome.trajectory, *(geo.pddl(x) for x in outcome.key)), outcome.robot_part)
            elif drop:
                dropped += 1
                certified.pop(outcome.trajectory, None)
                folder = None  # the motion leaves the task: ground again
            report("certify", f"dense check: {outcome.trajectory} hits {outcome.obstacle} with {outcome.robot_part}")
        return outcome

    def repair(task: Task, plan: Plan, cut: int) -> Plan | None:
        """Keep the first ``cut`` steps of a plan the checks rejected at step ``cut`` (they still
        apply: the collisions found concern later motions) and search on from the state they
        reach, within :data:`REPAIR_STATES` states; None when that finds nothing."""
        nonlocal searches, expanded
        by: dict[tuple, list] = {}
        for op in task.operators:
            if not op.artificial:
                by.setdefault((op.name, op.args), []).append(op)
        priced = task.with_costs(costs) if costs else task
        cost_of = {(op.name, op.args): op.cost for op in priced.operators}
        state = set(task.init)
        prefix_cost = 0.0
        for a in plan.actions[:cut]:
            for op in by.get((a.name, tuple(a.args)), ()):
                if all(p in state for p in op.pre) and not any(p in state for p in op.pre_neg):
                    state = (state - set(op.delete)) | set(op.add)
                    prefix_cost += cost_of[(op.name, op.args)]
                    break
            else:
                return None
        ts = time.perf_counter()
        remaining = None if deadline is None else max(1e-3, deadline - time.perf_counter())
        res = solve(replace(task, init=frozenset(state)), search=search, heuristic=heuristic, costs=costs, timeout=remaining,
                    seed=search_seed, improve=False, max_states=REPAIR_STATES, lookahead=LOOKAHEAD)
        searches += 1
        expanded += res.statistics.expanded
        lap("search", ts)
        report("search", f"search {searches} (on from step {cut}): {res.status.value}" + (f", {cut} + {len(res.plan)} steps" if res.plan else ""))
        if res.plan is None:
            return None
        unit = task.unit_cost and costs is None
        return Plan(plan.actions[:cut] + res.plan.actions, None if unit else prefix_cost + (res.plan.cost or 0.0))

    def improve(task: Task, plan: Plan, cert: Certificate) -> tuple[Task, Plan, Certificate]:
        """Improve the certified plan on the motions sampled so far and the collisions known:
        action elimination, block relocation along what the robot holds and plan
        neighbourhood graph search, the neighbourhood doubling from ``improve_states[0]``
        whenever a round finds nothing better, up to ``improve_states[1]`` states (a count,
        not a time: deterministic; the deadline cuts it short and keeps the last certified
        plan). Every better candidate is lazily checked and densely certified before it
        replaces the plan; a collision found adds its fact and the round is repeated (the
        incumbent stays valid: the pairs it relies on are free)."""
        nonlocal improve_rounds
        unit = task.unit_cost and costs is None
        cur = {"task": task, "plan": plan, "cert": cert}
        cache: dict = {}

        def views():
            """(compiled task with the costs, black variable, the plan's operators) for the current task and plan."""
            t = cur["task"]
            if cache.get("task") is not t:
                c = Compiled(t.with_costs(costs) if costs else t)
                sym = (find_symmetries(t, c) or None) if free_order and PNGS_SYMMETRY else None
                cache.update(task=t, c=c, var=black_variable(c), plan=None, sym=sym)
            if cache["plan"] is not cur["plan"]:
                cache.update(plan=cur["plan"], ops=_op_indices(cache["c"], t, cur["plan"]))
            return cache["c"], cache["var"], cache["ops"], cache["sym"]

        def offer(cand: list[int], what: str) -> str:
            """'better' (certified, now the plan), 'worse', 'collision' (a fact added), or 'stop'."""
            nonlocal improve_rounds
            c, _, ops, _ = views()
            if plan_cost(c, cand) >= plan_cost(c, ops) - 1e-9:
                return "worse"
            t = cur["task"]
            acts = tuple(Action(t.operators[o].name, t.operators[o].args) for o in cand if not t.operators[o].artificial)
            candidate = Plan(acts, None if unit else plan_cost(c, cand))
            report("improve", f"{what}: candidate of cost {plan_cost(c, cand):g}, {len(acts)} steps")
            if lazy_check(t, candidate):
                cur["task"] = make_task(grounder)
                return "collision"
            outcome = dense_check(candidate, drop=False)
            if isinstance(outcome, Collision):
                if outcome.key is None:
                    return "stop"  # the static cell (or a stored tool) in the way: keep the certified plan
                cur["task"] = make_task(grounder)
                return "collision"
            cur["plan"], cur["cert"] = candidate, outcome
            improve_rounds += 1
            return "better"

        def done():
            return cur["task"], cur["plan"], cur["cert"]

        size = improve_states[0]
        periods_task, no_periods = None, set()  # the plans on which period moves found nothing in that task
        while size <= improve_states[1] and not out_of_time():
            ts = time.perf_counter()
            c, var, ops, sym = views()
            budget = Budget(deadline, None)
            try:
                cand = eliminate_actions(c, ops)
                cand = relocate_blocks(c, cand, var, budget=budget) if var is not None else cand
                if periods_task is not cur["task"]:
                    periods_task, no_periods = cur["task"], set()
                key = tuple(cand)
                if free_order and var is not None and PERIOD_MOVES and key not in no_periods:
                    # the walk stops at the first cheaper plan; it is deterministic, so one that found
                    # nothing is not repeated on the same task and plan (walking on plan length, as the
                    # symbolic anytime search does, gave 1319.1 min over the three boxes against 1316.4)
                    new = improve_periods(c, cand, var, budget=budget, rng=random.Random(search_seed),
                                          moves=PERIOD_MOVES, gap_states=PERIOD_GAP_STATES, sym=sym,
                                          record=lambda o: True)
                    if new is cand:
                        no_periods.add(key)
                    cand = new
                cand = neighbourhood_search(c, cand, max_states=size, budget=budget, sym=sym)
                cand = eliminate_actions(c, cand)
                cand = relocate_blocks(c, cand, var, budget=budget) if var is not None else cand
            except Limit:
                lap("improve", ts)
                return done()
            lap("improve", ts)
            res = offer(cand, f"neighbourhood {size}")
            if res == "stop":
                return done()
            if res == "worse":
                size *= 2

        return done()

    while True:
        level += 1
        if level > max_level:
            level = max_level
            return finish(TampStatus.UNSOLVABLE)
        ts = time.perf_counter()
        new = 0
        for inst in insts:
            if inst.exhausted or len(inst.outputs) >= level:
                continue
            if out_of_time():
                lap("sample", ts)
                return finish(TampStatus.TIME_LIMIT)
            if inst.gen is None:
                inst.gen = inst.binding.fn(*inst.inputs)
            m = next(inst.gen, None)
            if m is None:
                inst.exhausted = True
                if necessary_streams and not inst.outputs:
                    lap("sample", ts)
                    return finish(TampStatus.UNSOLVABLE)
                continue
            inst.outputs.append(m.name)
            certified[m.name] = certified_facts(sdefs[inst.stream], inst.inputs, (m.name,))
            new += 1
        lap("sample", ts)
        report("sample", f"level {level}: {new} new motions, {len(certified)} in all")
        if new == 0 and level > 1:
            return finish(TampStatus.UNSOLVABLE)
        folder = None
        rejected: Plan | None = None  # the last plan the checks rejected (see repair)
        while True:
            if out_of_time():
                return finish(TampStatus.TIME_LIMIT)
            ts = time.perf_counter()
            if folder is None:
                objs = tuple(TypedName(n, ("trajectory",)) for n in sorted(certified, key=lambda x: int(x[1:])))
                grounder = Grounder(stripped or domain, replace(first_problem, objects=tuple(first_problem.objects) + objs))
            task = make_task(grounder)
            last_task = task
            lap("ground", ts)
            plan = None
            if rejected is not None and 0 < first_blocked[0] < len(rejected.actions):  # on from the prefix that still applies
                plan = repair(task, rejected, first_blocked[0])
                if out_of_time():
                    return finish(TampStatus.TIME_LIMIT)
            if plan is None:
                ts = time.perf_counter()
                remaining = None if deadline is None else max(1e-3, deadline - time.perf_counter())
                res = solve(task, search=search, heuristic=heuristic, costs=costs, timeout=remaining, seed=search_seed,
                            improve=False, lookahead=LOOKAHEAD)
                searches += 1
                expanded += res.statistics.expanded
                lap("search", ts)
                report("search", f"search {searches}: {res.status.value}" + (f", {len(res.plan)} steps" if res.plan else ""))
                if res.status in (Status.TIME_LIMIT, Status.MEMORY_LIMIT):
                    return finish(TampStatus.TIME_LIMIT)
                if res.plan is None:
                    break  # more samples
                plan = res.plan
            rejected, first_blocked[0] = plan, 1 << 30
            new_coll = lazy_check(task, plan)
            report("check", f"{new_coll} collision(s) found" if new_coll else "every relied-on pair is free")
            if new_coll:
                continue
            outcome = dense_check(plan)
            if isinstance(outcome, Collision):
                continue
            if first_problem is not problem:  # warm start: improve over free orders
                ts = time.perf_counter()
                objs = tuple(TypedName(n, ("trajectory",)) for n in sorted(certified, key=lambda x: int(x[1:])))
                grounder = Grounder(stripped or domain, replace(problem, objects=tuple(problem.objects) + objs))
                folder = None
                task = make_task(grounder)
                lap("ground", ts)
            task, plan, outcome = improve(task, plan, outcome)
            last_task = task
            ts = time.perf_counter()
            outcome = certify(geo, domain, plan, density=density)  # the same dense check, with clearances
            lap("certify", ts)
            if isinstance(outcome, Collision):  # it passed moments ago: a bug
                raise TampError(f"internal error: the certified plan failed its final check: {outcome}")
            ts = time.perf_counter()
            check = validate_plan(task, plan)
            full = validate_plan((domain, _full_problem(problem, certified, collision_facts)), plan)
            lap("validate", ts)
            if not (check.valid and full.valid):  # a bug, never bad input
                raise TampError(f"internal error: the TAMP plan failed validation: {check if not check.valid else full}")
            return finish(TampStatus.SOLVED, plan, outcome)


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
            raise TampError(f"internal error: plan step {a} does not apply on the grounded task")
    # artificial goal operators (disjunctive goals) are left to the search's own plans
    return out


def _full_problem(problem, certified: Mapping[str, list], collisions) -> object:
    """The PDDL problem with the trajectory objects, their certified facts and every collision
    found: the returned plan is validated on it against the unstripped lifted domain."""
    objs = tuple(TypedName(n, ("trajectory",)) for n in sorted(certified, key=lambda x: int(x[1:])))
    init = tuple(problem.init) + tuple(Atom(p, a) for fs in certified.values() for p, a in fs) + tuple(
        Atom(p, a) for p, a in sorted(collisions))
    return replace(problem, objects=tuple(problem.objects) + objs, init=init)


__all__ = ["IMPROVE_STATES", "Progress", "TampError", "TampResult", "TampStatistics", "TampStatus", "plan_tamp"]
