"""Plan improvement by moving work between the periods of the black variable.

The black variable (what the robot holds) takes a value, keeps it while some
operators run, and returns to its initial value. A *period* is one such visit
of a value during which other operators ("items") run: pick a gripper,
assemble one or more beams with it, put it back. Everything between periods
(clamp moves, say) only prepares the next period.

A plan is cut into its *skeleton*, the sequence of periods with their entry
operator, items and exit operator, and the skeleton is searched locally:
move an item to another period of the same value, swap two items of such
periods, or move a period elsewhere in the sequence. A candidate skeleton is
turned back into a plan gap by gap: a gap keeps the incumbent's operators
where its period is unchanged and they still prepare it, and is otherwise
planned anew by A* (h_add by default: both callers use it) from the state after one
period to the regression of the next (the facts its operators need), with
every operator that enters a period's value left out, so gaps prepare and
never do a period's work. A period that loses its last item is gone, and
with it its entry and exit: one tool change less.

Candidates are accepted when they are no worse, first by cost and then by
how concentrated the items are (the sum of squared period sizes, which grows
when items gather in fewer periods), so the search walks plateaus of equal
cost towards skeletons where a period can be emptied. Gap plans are cached by
(start state, target); everything is seeded, so the result is reproducible.
Nothing here is specific to a domain: the variable is the one found by
:func:`robarch.search.invariants.black_variable`.
"""

from __future__ import annotations

import heapq
import random
from dataclasses import dataclass

from robarch.search.compiled import Compiled, op_index, op_names
from robarch.search.engine import INF, Budget, Counters, Limit, _run, eager, plan_cost
from robarch.search.heuristics import Relaxed
from robarch.search.windows import _subtask, regress


@dataclass(frozen=True, slots=True)
class Period:
    """One visit of a value of the black variable that does some work."""

    value: int
    entry: int
    items: tuple[int, ...]
    exit: int

    @property
    def ops(self) -> list[int]:
        return [self.entry, *self.items, self.exit]


def skeleton(c: Compiled, ops: list[int], var) -> list[Period] | None:
    """The periods of ``ops`` in order; None when a visit with items does not
    start and end at the variable's initial value (not handled here)."""
    home = next((f for f in var.facts if (c.init >> f) & 1), None)
    if home is None:
        return None
    change = {o: (f, t) for o, f, t in var.transitions}
    out: list[Period] = []
    cur = home
    start = None  # index of the entry operator of the current visit
    items: list[int] = []
    for k, o in enumerate(ops):
        ft = change.get(o)
        if ft is None or ft[1] == cur:
            if cur != home:
                items.append(o)
            continue
        f, t = ft
        if cur != home and items:
            if t != home or ops[start] not in change or change[ops[start]][0] != home:
                return None
            out.append(Period(cur, ops[start], tuple(items), o))
        cur, start, items = t, k, []
    if cur != home and items:
        return None
    return out


class GapMemo:
    """Gap plans kept from one period walk to the next, across tasks that change under the walks.

    The TAMP loop's improvement repeats its walk after each collision it finds, on a task with that
    collision folded in: the walk is seeded, so it tries the same skeletons and plans the same gaps
    again. The memo keeps each gap's answer under names that outlive a task — facts by their names,
    operators by name and arguments — so a later walk takes a remembered gap plan after running it
    in its own task (where it still runs and reaches the target) and plans anew where it does not.
    A gap that found no plan within the state budget is not planned again either (tasks only gain
    constraints during one improvement; this is a search budget, never a claim of impossibility).
    Entries are kept per set of operators left out, since a walk's banned entries depend on its
    skeleton. Everything is a function of the calls made, so runs stay reproducible."""

    def __init__(self) -> None:
        self._index: dict[str, int] = {}  # fact name -> bit of the memo's own numbering
        self.entries: dict[tuple, dict[tuple[int, int, int], tuple[tuple[str, tuple[str, ...]], ...] | None]] = {}
        self._c: Compiled | None = None
        self._bits: list[int | None] = []
        self._keep = 0  # with ``_fast``: the task's bits that are the memo's own, unchanged
        self._fast = False
        self._op_of: dict[tuple[str, tuple[str, ...]], int] = {}
        self.hits = 0

    def bind(self, c: Compiled) -> None:
        """Translate between ``c``'s numbering and the memo's: the facts of the first task bound, by name.
        A fact a later task adds (the complement fact of a collision folded in) is left out of the keys:
        it follows from the others in every reachable state."""
        if self._c is c:
            return
        self._c = c
        if not self._index:
            self._index = {name: i for i, name in enumerate(c.task.facts)}
        bits = [self._index.get(name) for name in c.task.facts]
        self._bits = bits
        n = next((i for i, b in enumerate(bits) if b != i), len(bits))
        self._fast = all(b is None for b in bits[n:])
        self._keep = (1 << n) - 1
        self._op_of = op_index(c)

    def to_memo(self, x: int) -> int:
        if self._fast:
            return x & self._keep
        r, bits = 0, self._bits
        while x:
            low = x & -x
            b = bits[low.bit_length() - 1]
            if b is not None:
                r |= 1 << b
            x ^= low
        return r

    def table(self, banned_keys: frozenset) -> dict:
        return self.entries.setdefault(banned_keys, {})

    def names(self, ops: list[int]) -> tuple[tuple[str, tuple[str, ...]], ...]:
        assert self._c is not None
        return op_names(self._c, ops)

    def indices(self, names) -> list[int] | None:
        out = []
        for key in names:
            k = self._op_of.get(key)
            if k is None:
                return None
            out.append(k)
        return out


class _Gaps:
    """Plans for the gaps between periods: A* with ``heuristic`` (h_add by
    default), entries into the periods' values left out, results cached
    (and kept in ``memo`` across walks when given)."""

    def __init__(self, c: Compiled, banned: set[int], *, max_states: int, budget: Budget, counters: Counters,
                 sym=None, heuristic=None, memo: GapMemo | None = None, space_states: int = 0):
        self.c = c
        self.memo = memo
        self.banned = banned
        self.memo_table: dict | None = None
        if memo is not None:
            memo.bind(c)
            self.memo_table = memo.table(frozenset(op_names(c, banned)))
        self.sym = sym
        self.heuristic = heuristic or (lambda sub: Relaxed(sub, "add"))
        self.max_states = max_states
        self.budget = budget
        self.counters = counters
        self.cache: dict[tuple[int, int, int], tuple[list[int], int] | None] = {}
        # successor generation and the heuristic's exploration both without the banned operators
        self.runs = [(fm, tuple((cm, tuple(x for x in run if x[0] not in banned)) for cm, run in runs))
                     for fm, runs in c.runs]
        self.pre_of = [[o for o in ops if o not in banned] for ops in c.pre_of]
        self.no_pre = [o for o in c.no_pre if o not in banned]
        # the relaxed operators of the banned ones too (their owner; axioms, owner -1, stay)
        owner = c.rx_owner
        self.rx_pre_of = [[k for k in ks if owner[k] not in banned] for ks in c.rx_pre_of]
        self.rx_no_pre = [k for k in c.rx_no_pre if owner[k] not in banned]
        self.targets: dict[tuple[int, ...], tuple[int, int]] = {}
        #: gaps from a start state whose whole space is small are answered exactly from it (``space``)
        self.enumerate = space_states > 0
        self.space_states = space_states
        self.spaces: dict[int, tuple | None] = {}
        self._sub = None
        self.invariant: dict[tuple[int, int], bool] = {}

    def target(self, period: Period | None) -> tuple[int, int]:
        """The facts that must (and must not) hold for ``period`` to run; the
        goal for None."""
        if period is None:
            return self.c.goal_mask, self.c.goal_neg_mask
        key = tuple(period.ops)
        t = self.targets.get(key)
        if t is None:
            t = self.targets[key] = regress(self.c, period.ops, (0, 0))
        return t

    def _sym_for(self, pos: int, neg: int):
        """``sym`` when every symmetry maps the target onto itself (then a state
        stands for its orbit without losing paths), else None: an orbit search
        towards a target that names one of interchangeable objects takes
        detours (gripper: carrying ball 3 found after moving balls 1 and 2)."""
        if self.sym is None:
            return None
        key = (pos, neg)
        ok = self.invariant.get(key)
        if ok is None:
            ok = self.invariant[key] = all(p(pos) == pos and p(neg) == neg for p in self.sym.elements)
        return self.sym if ok else None

    def plan(self, s: int, pos: int, neg: int) -> tuple[list[int], int] | None:
        """Operators from ``s`` to a state with ``pos`` true and ``neg`` false
        (the cheapest when the heuristic is admissible), and that state; None
        when not found within the budget."""
        key = (s, pos, neg)
        if key in self.cache:
            return self.cache[key]
        c = self.c
        mkey = None
        if self.memo_table is not None and not (s & pos == pos and not s & neg):
            m = self.memo
            assert m is not None
            mkey = (m.to_memo(s), m.to_memo(pos), m.to_memo(neg))
            if mkey in self.memo_table:
                out = self._remembered(self.memo_table[mkey], s, pos, neg)
                if out is not False:
                    m.hits += 1
                    self.cache[key] = out
                    return out
        space = None
        if s & pos == pos and not s & neg:
            out = ([], s)
        elif self.enumerate and (space := self.space(s)) is not None:
            out = _cheapest_in(space, s, pos, neg)
        else:
            sub = _subtask(c, s, [(pos, neg, None)])
            sub.runs = self.runs
            sub.pre_of = self.pre_of
            sub.no_pre = self.no_pre
            sub.rx_pre_of, sub.rx_no_pre = self.rx_pre_of, self.rx_no_pre
            try:
                found = eager(sub, self.heuristic(sub), budget=Budget(self.budget.deadline, self.max_states),
                              counters=self.counters, sym=self._sym_for(pos, neg))
            except Limit as exc:
                if exc.kind == "time":
                    raise
                found = None
            if found is None or found.ops is None:
                out = None
            else:
                r = s
                for o in found.ops:
                    r = c.apply(r, o)
                # with ``sym`` the path is retraced in real states and may end in a symmetric
                # image of the target: only a path that reaches the target itself counts
                out = (found.ops, r) if r & pos == pos and not r & neg else None
        self.cache[key] = out
        if mkey is not None and self.memo_table is not None and self.memo is not None:
            self.memo_table[mkey] = None if out is None else self.memo.names(out[0])
        return out

    def space(self, s: int):
        """Every state the gap operators reach from ``s`` with its cheapest cost and last step (a uniform-cost
        search run to the end), when there are at most ``space_states`` of them; None when there are more.
        Kept per start state: the walk plans gaps to many targets from the state after one period."""
        if s in self.spaces:
            return self.spaces[s]
        c = self.c
        sub = self._sub
        if sub is None:
            sub = self._sub = _subtask(c, c.init, [(0, 0, None)])
            sub.runs, sub.pre_of, sub.no_pre = self.runs, self.pre_of, self.no_pre
        cost, general, keep, addm = c.cost, c.general, c.keep_mask, c.add_mask
        dist = {s: 0.0}
        back: dict[int, tuple[int, int]] = {}
        heap = [(0.0, s)]
        settled = 0
        out: tuple | None = (dist, back)
        while heap:
            d, x = heapq.heappop(heap)
            if d > dist[x]:
                continue
            settled += 1
            if settled > self.space_states:
                out = None
                break
            if settled & 255 == 0:
                self.budget.check(0)
            for o in sub.applicable(x):
                y = c.apply(x, o) if general else (x & keep[o]) | addm[o]
                d2 = d + cost[o]
                if d2 < dist.get(y, INF):
                    dist[y] = d2
                    back[y] = (x, o)
                    heapq.heappush(heap, (d2, y))
        self.spaces[s] = out
        return out

    def _remembered(self, entry, s: int, pos: int, neg: int):
        """A memo entry on this task: the plan and the state it reaches, None (no plan within the budget
        before), or False when the remembered plan does not apply here (plan anew)."""
        if entry is None:
            return None
        ops = self.memo.indices(entry) if self.memo is not None else None
        if ops is None or any(o in self.banned for o in ops):
            return False
        r = _run(self.c, ops, s)
        if r is None or r & pos != pos or r & neg:
            return False
        return ops, r


class _Build:
    """A skeleton turned into a plan: its periods, the operators of each gap
    (one more than periods: the last leads to the goal) and the state where
    each gap starts, so a candidate that changes period k rebuilds from gap k."""

    __slots__ = ("periods", "gap_ops", "starts", "ops", "cost")

    def __init__(self, c: Compiled, periods, gap_ops, starts):
        self.periods = periods
        self.gap_ops = gap_ops
        self.starts = starts
        self.ops = [o for k, p in enumerate(periods) for o in gap_ops[k] + p.ops] + gap_ops[-1]
        self.cost = plan_cost(c, self.ops)


def _from_plan(c: Compiled, ops: list[int], periods: list[Period]) -> _Build:
    """The build of ``ops`` itself: its own gaps between its periods."""
    gap_ops, starts = [], []
    s, k, pos = c.init, 0, 0
    for p in periods:
        n = len(p.ops)
        while ops[k:k + n] != p.ops:
            k += 1
        gap = ops[pos:k]
        starts.append(s)
        gap_ops.append(gap)
        s = _run(c, gap + p.ops, s)
        pos = k = k + n
    starts.append(s)
    gap_ops.append(ops[pos:])
    return _Build(c, list(periods), gap_ops, starts)


def _cheapest_in(space, s: int, pos: int, neg: int) -> tuple[list[int], int] | None:
    """The cheapest path in an enumerated gap space from ``s`` to a state with ``pos`` and without ``neg``
    (ties: the smaller state), or None when no state of the space has them: then no gap exists."""
    dist, back = space
    best = None
    for x, d in dist.items():
        if x & pos == pos and not x & neg and (best is None or (d, x) < best):
            best = (d, x)
    if best is None:
        return None
    ops: list[int] = []
    x = best[1]
    while x != s:
        x, o = back[x]
        ops.append(o)
    ops.reverse()
    return ops, best[1]


def _build(c: Compiled, gaps: _Gaps, periods: list[Period], base: _Build, start: int) -> _Build | None:
    """Plan for ``periods``, which equal ``base.periods`` before index
    ``start``; None when a gap has no plan within the budget.

    Gap k is planned anew and lazily, for period k alone, unless period k
    is ``base``'s period k and ``base``'s gap still runs and prepares it (it
    may also prepare later periods, e.g. a clamp put on before a beam blocks
    its way); ``base``'s gap is also the fallback when no lazy plan is found."""
    gap_ops, starts = base.gap_ops[:start], base.starts[: start + 1]
    s = starts[start]
    for k in range(start, len(periods) + 1):
        p = periods[k] if k < len(periods) else None
        pos, neg = gaps.target(p)
        same = k < len(base.periods) and k < len(periods) and base.periods[k] == periods[k]
        g = _reuse(c, base, k, s, pos, neg) if same else None
        if g is None:
            g = gaps.plan(s, pos, neg) or (None if same else _reuse(c, base, k, s, pos, neg))
            if g is None:
                return None
        gap_ops.append(g[0])
        if p is None:
            return _Build(c, list(periods), gap_ops, starts)
        s = _run(c, p.ops, g[1])
        if s is None:
            return None
        starts.append(s)
    raise AssertionError("unreachable")


def _reuse(c: Compiled, base: _Build, k: int, s: int, pos: int, neg: int):
    """``base``'s gap k and the state it reaches from ``s``, if it runs and reaches ``(pos, neg)``."""
    if k >= len(base.gap_ops):
        return None
    r = _run(c, base.gap_ops[k], s)
    return (base.gap_ops[k], r) if r is not None and r & pos == pos and not r & neg else None


def _spread(periods: list[Period]) -> int:
    return sum(len(p.items) ** 2 for p in periods)


class WalkPause:
    """Where a period walk stopped at a cheaper plan, so the next walk from the same incumbent goes on
    from there (``improve_periods(resume=...)``) instead of trying the same skeletons again.

    The TAMP loop turns down a candidate when the geometry finds a collision and walks again on a task with
    that collision folded in: every skeleton tried before the candidate gave nothing cheaper on the task
    before, which had every plan this one has. The pause keeps, under names that outlive a task (operators by
    name and arguments, as :class:`GapMemo`), the walk's skeleton and score just before the candidate, the
    generator's state and the moves left; a walk resumed on a task where that skeleton's plan no longer runs
    goes on from the incumbent. Across its pauses, a walk from one incumbent makes at most its ``moves``."""

    __slots__ = ("plan", "periods", "score", "rng", "moves")

    def __init__(self, plan, periods, score, rng, moves):
        self.plan, self.periods, self.score, self.rng, self.moves = plan, periods, score, rng, moves

    @staticmethod
    def of(c: Compiled, cur: _Build, score, rng: random.Random, moves: int) -> WalkPause:
        periods = tuple((c.task.facts[p.value], op_names(c, [p.entry]), op_names(c, p.items), op_names(c, [p.exit]))
                        for p in cur.periods)
        return WalkPause(op_names(c, cur.ops), periods, score, rng.getstate(), moves)

    def restore(self, c: Compiled) -> _Build | None:
        """The paused skeleton's build on ``c``, or None when its plan does not run there."""
        index = op_index(c)
        fact = {name: k for k, name in enumerate(c.task.facts)}
        try:
            ops = [index[x] for x in self.plan]
            periods = [Period(fact[v], index[e[0]], tuple(index[x] for x in items), index[x[0]])
                       for v, e, items, x in self.periods]
        except KeyError:
            return None
        s = _run(c, ops, c.init)
        if s is None or s & c.goal_mask != c.goal_mask or s & c.goal_neg_mask:
            return None
        return _from_plan(c, ops, periods)


def improve_periods(
    c: Compiled,
    ops: list[int],
    var,
    *,
    budget: Budget,
    rng: random.Random,
    moves: int,
    gap_states: int = 5_000,
    counters: Counters | None = None,
    record=None,
    sym=None,
    heuristic=None,
    patience: int | None = None,
    probe: bool = False,
    memo: GapMemo | None = None,
    space_states: int = 0,
    resume: WalkPause | None = None,
    pause: list | None = None,
) -> list[int]:
    """Up to ``moves`` candidate skeletons around the skeleton of ``ops``;
    returns the cheapest plan found (``ops`` itself when none is cheaper).
    With ``patience`` the walk also stops after that many candidates in a
    row that could not be turned into a plan (a task whose gaps the
    heuristic cannot plan within ``gap_states`` stops early). With ``probe``
    the walk first plans the incumbent's own longest gap again and does not
    start when the heuristic cannot (the gaps of this task are beyond it).
    Every plan cheaper than all before goes to ``record`` when given; the
    walk stops when ``record`` returns a true value. Gaps are planned by A* with
    ``heuristic(sub)`` (default h_add) within ``gap_states`` states, on
    canonical states under ``sym`` where the gap's target is symmetric; ``memo`` (a :class:`GapMemo`)
    keeps gap plans for later walks. With ``space_states`` a gap's start state whose whole space (the gap
    operators' reachable states) has at most that many states is searched to the end once, and its gaps are
    the cheapest paths in it, or none when no state of it has the target (a proof, where A* within
    ``gap_states`` only gives up); larger spaces are planned by A*. ``resume`` (a :class:`WalkPause` of a
    walk from the same ``ops``): go on from where that walk stopped, with the moves it had left;
    ``pause``: a list that gets this walk's :class:`WalkPause` when ``record`` stops it. Raises
    :class:`Limit` only for the deadline of ``budget``."""
    counters = counters if counters is not None else Counters()
    if var is None:
        return ops
    periods = skeleton(c, ops, var)
    if not periods or len(periods) < 2:
        return ops
    banned = {o for o, f, t in var.transitions if t in {p.value for p in periods}}
    gaps = _Gaps(c, banned, max_states=gap_states, budget=budget, counters=counters, sym=sym, heuristic=heuristic,
                 memo=memo, space_states=space_states)
    cur = _from_plan(c, ops, periods)
    restored = resume.restore(c) if resume is not None else None
    if probe and restored is None:
        k = max(range(len(periods)), key=lambda i: (len(cur.gap_ops[i]), -i))
        if cur.gap_ops[k] and gaps.plan(cur.starts[k], *gaps.target(periods[k])) is None:
            return ops
    best_ops, best_cost = ops, cur.cost
    score = (cur.cost, -_spread(cur.periods))
    if resume is not None:  # the moves left, from the paused skeleton (or the incumbent, where it no longer runs)
        moves = resume.moves
        rng.setstate(resume.rng)
        if restored is not None:
            cur, score = restored, resume.score
    failed = 0
    for move in range(moves):
        budget.check(0)
        cand = _neighbour(cur.periods, rng)
        if cand is None:
            continue
        new, at = cand
        built = _build(c, gaps, new, cur, at)
        if built is None:
            failed += 1
            if patience is not None and failed >= patience:
                break
            continue
        failed = 0
        sc = (built.cost, -_spread(built.periods))
        if sc <= score:
            before = (cur, score)
            cur, score = built, sc
            if built.cost < best_cost - 1e-9:
                best_ops, best_cost = built.ops, built.cost
                if record is not None and record(best_ops):
                    if pause is not None:
                        pause.append(WalkPause.of(c, before[0], before[1], rng, moves - move - 1))
                    break
    return best_ops


def _neighbour(periods: list[Period], rng: random.Random) -> tuple[list[Period], int] | None:
    """A random neighbouring skeleton and the first index where it differs."""
    n = len(periods)
    if n < 2:
        return None
    kind = rng.randrange(3)
    if kind == 2:  # move a period elsewhere in the sequence
        a = rng.randrange(n)
        b = rng.randrange(n - 1)
        if b >= a:
            b += 1
        new = list(periods)
        p = new.pop(a)
        new.insert(b, p)
        return new, min(a, b)
    a = rng.randrange(n)
    pa = periods[a]
    others = [k for k in range(n) if k != a and periods[k].value == pa.value]
    if not others:
        return None
    b = rng.choice(others)
    pb = periods[b]
    x = rng.randrange(len(pa.items))
    new = list(periods)
    if kind == 0:  # move one item of a into b
        items_a = pa.items[:x] + pa.items[x + 1:]
        at = rng.randrange(len(pb.items) + 1)
        items_b = pb.items[:at] + (pa.items[x],) + pb.items[at:]
        new[b] = Period(pb.value, pb.entry, items_b, pb.exit)
        if items_a:
            new[a] = Period(pa.value, pa.entry, items_a, pa.exit)
        else:
            del new[a]
        return new, min(a, b)
    y = rng.randrange(len(pb.items))  # swap an item of a with one of b
    items_a = pa.items[:x] + (pb.items[y],) + pa.items[x + 1:]
    items_b = pb.items[:y] + (pa.items[x],) + pb.items[y + 1:]
    new[a] = Period(pa.value, pa.entry, items_a, pa.exit)
    new[b] = Period(pb.value, pb.entry, items_b, pb.exit)
    return new, min(a, b)
