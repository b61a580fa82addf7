"""Landmarks and the landmark-count heuristic (as in LAMA, Richter & Westphal 2010).

A *landmark* is a set of facts one of which must be true at some point of
every plan (a fact landmark when the set has one fact). They are found by
back-chaining from the goal over the delete relaxation (Porteous, Sebastia
& Hoffmann's LM^RPG, with RHW's disjunctive landmarks): the *first
achievers* of a landmark are the operators that add one of its facts and
can be applied, in the relaxation, before any of its facts is true; a fact
every first achiever needs is a landmark ordered greedy-necessarily before
it, and facts of one predicate one of which every first achiever needs form
a disjunctive landmark (at most ``max_disjunction`` facts). The exploration
runs over the task's relaxed operators, so conditional effects and axioms
take part (:mod:`robarch.search.compiled`).

The landmark-count heuristic is path-dependent: a state's *accepted*
landmarks are its parent's plus those true in it whose greedy-necessary
predecessors were accepted in the parent. The value counts the landmarks
not accepted yet, and the accepted ones that must become true again (a goal
that is false, or a false predecessor of a landmark not accepted). Its
preferred operators are the applicable ones that achieve a landmark not
accepted whose predecessors are all accepted. The search keeps the
accepted set per state (:func:`robarch.search.lama.lama`).
"""

from __future__ import annotations

from dataclasses import dataclass

from robarch.search.compiled import Compiled, bits


@dataclass(frozen=True, slots=True)
class Landmark:
    """Facts one of which is true at some point of every plan."""

    facts: tuple[int, ...]
    mask: int
    goal: bool


class LandmarkGraph:
    """The landmarks of a task from its initial state, with greedy-necessary orderings."""

    def __init__(self, c: Compiled, *, max_landmarks: int = 2000, max_disjunction: int = 4):
        self.c = c
        self.landmarks: list[Landmark] = []
        #: parents[i]: landmarks ordered greedy-necessarily before landmark i
        self.parents: list[set[int]] = []
        index: dict[tuple[int, ...], int] = {}
        atoms = c.task.atoms
        pred_of = ([a[0] for a in atoms] if atoms else ["" for _ in range(c.n_facts)]) + ["~"] * (c.rx_nf - c.n_facts)
        achievers: dict[int, list[int]] = {}
        for k, add in enumerate(c.rx_add):
            for f in add:
                achievers.setdefault(f, []).append(k)
        goal = set(c.goal)
        init = c.relaxed_state(c.init)

        def add(facts: tuple[int, ...], child: int | None) -> int | None:
            key = tuple(sorted(facts))
            i = index.get(key)
            if i is None:
                # a fact already in a fact landmark makes a disjunction redundant
                if len(key) > 1 and any((f,) in index for f in key):
                    return None
                if len(self.landmarks) >= max_landmarks:
                    return None
                i = index[key] = len(self.landmarks)
                m = 0
                for f in key:
                    m |= 1 << f
                self.landmarks.append(Landmark(key, m, len(key) == 1 and key[0] in goal))
                self.parents.append(set())
                todo.append(i)
            if child is not None and child != i:
                self.parents[child].add(i)
            return i

        todo: list[int] = []
        for g in sorted(goal):
            add((g,), None)
        while todo:
            i = todo.pop(0)
            lm = self.landmarks[i]
            if init & lm.mask:
                continue  # true initially: nothing has to come before it
            reach = self._reach(lm.mask)
            first = [k for f in lm.facts for k in achievers.get(f, ()) if all((reach >> p) & 1 for p in c.rx_pre[k])]
            if not first:
                continue
            shared = set(c.rx_pre[first[0]])
            for k in first[1:]:
                shared &= set(c.rx_pre[k])
            for f in sorted(shared):
                add((f,), i)
            # disjunctive landmarks: one fact of a predicate needed by every first achiever
            by_pred: dict[str, set[int]] | None = None
            for k in first:
                mine: dict[str, set[int]] = {}
                for p in c.rx_pre[k]:
                    if p not in shared:
                        mine.setdefault(pred_of[p], set()).add(p)
                if by_pred is None:
                    by_pred = mine
                else:
                    by_pred = {q: by_pred[q] | mine[q] for q in by_pred if q in mine}
                if not by_pred:
                    break
            for q, facts in sorted((by_pred or {}).items()):
                if 1 < len(facts) <= max_disjunction:
                    add(tuple(facts), i)
        self.n = len(self.landmarks)
        self.goal_mask = 0  # landmarks (bit i) that are goals
        for i, lm in enumerate(self.landmarks):
            if lm.goal:
                self.goal_mask |= 1 << i
        #: landmarks with a predecessor, and each landmark's predecessors as a mask
        self.parent_mask = [sum(1 << p for p in ps) for ps in self.parents]
        self.children: list[list[int]] = [[] for _ in range(self.n)]
        for i, ps in enumerate(self.parents):
            for p in ps:
                self.children[p].append(i)
        #: operators (real ones) that add a fact of landmark i
        self.achievers: list[list[int]] = []
        for lm in self.landmarks:
            ops = sorted({c.rx_owner[k] for f in lm.facts for k in achievers.get(f, ()) if c.rx_owner[k] >= 0})
            self.achievers.append(ops)

    def _reach(self, excluded: int) -> int:
        """Facts reachable in the relaxation from the initial state without
        making a fact of ``excluded`` true (a bit mask)."""
        c = self.c
        reach = c.relaxed_state(c.init) & ~excluded
        unsat = [len(p) for p in c.rx_pre]
        todo = bits(reach)
        fired = [False] * c.rx_n
        for k in c.rx_no_pre:
            fired[k] = True
            for e in c.rx_add[k]:
                if not (reach >> e) & 1 and not (excluded >> e) & 1:
                    reach |= 1 << e
                    todo.append(e)
        pre_of = c.rx_pre_of
        while todo:
            f = todo.pop()
            for k in pre_of[f]:
                unsat[k] -= 1
                if unsat[k] == 0 and not fired[k]:
                    fired[k] = True
                    for e in c.rx_add[k]:
                        if not (reach >> e) & 1 and not (excluded >> e) & 1:
                            reach |= 1 << e
                            todo.append(e)
        return reach


class LandmarkCount:
    """LAMA's landmark-count heuristic; ``accepted`` is the state's accepted-set mask."""

    name = "lmcount"
    path_dependent = True

    def __init__(self, c: Compiled, graph: LandmarkGraph | None = None):
        self.c = c
        self.g = graph if graph is not None else LandmarkGraph(c)
        self.masks = [lm.mask for lm in self.g.landmarks]
        self.full = (1 << self.g.n) - 1

    def true_in(self, s: int) -> int:
        if self.c.comp:
            s = self.c.relaxed_state(s)
        out = 0
        for i, m in enumerate(self.masks):
            if s & m:
                out |= 1 << i
        return out

    def initial(self, s: int) -> int:
        """Accepted landmarks of the initial state: those true in it."""
        return self.true_in(s)

    def progress(self, accepted: int, s: int) -> int:
        """Accepted landmarks of a successor ``s`` of a state with ``accepted``."""
        new = self.true_in(s) & ~accepted
        pm = self.g.parent_mask
        out = accepted
        while new:
            low = new & -new
            new ^= low
            i = low.bit_length() - 1
            if pm[i] & accepted == pm[i]:
                out |= low
        return out

    def __call__(self, s: int, accepted: int):
        g = self.g
        true = self.true_in(s)
        missing = self.full & ~accepted
        h = missing.bit_count()
        # accepted but needed again: goals that are false, false predecessors of a missing landmark
        again = accepted & ~true & g.goal_mask
        rest = accepted & ~true & ~again
        while rest:
            low = rest & -rest
            rest ^= low
            i = low.bit_length() - 1
            if any((missing >> ch) & 1 for ch in g.children[i]):
                again |= low
        h += again.bit_count()
        # preferred: applicable achievers of missing landmarks whose predecessors are accepted
        c = self.c
        pm, nm = c.pre_mask, c.neg_mask
        pref: set[int] = set()
        m = missing
        while m:
            low = m & -m
            m ^= low
            i = low.bit_length() - 1
            if g.parent_mask[i] & accepted == g.parent_mask[i]:
                for o in g.achievers[i]:
                    if s & pm[o] == pm[o] and not s & nm[o]:
                        pref.add(o)
        return h, sorted(pref)
