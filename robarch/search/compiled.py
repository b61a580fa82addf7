"""A task compiled for search: states are Python ints (bit i = fact i).

Applicability is two mask tests, successor states are two bit operations;
heuristics read the same precomputed integer arrays.

Tasks with conditional effects or axioms (``general``) take a slower
:meth:`Compiled.apply`: the conditions are read in the state before the
operator, and the derived facts are recomputed layer by layer afterwards.
Code that inlines the two bit operations checks ``general`` first. For the
delete-relaxation heuristics each conditional effect and each axiom is one
more *relaxed operator* (``rx_*`` arrays; ``rx_owner`` names the real
operator, -1 for an axiom, which costs nothing); a STRIPS task's relaxed
operators are its operators. With axioms, a fact read negated by an axiom,
and a derived fact read negated anywhere, gets a *complement* relaxed fact
(id ``n_facts + k``, true in a state where the fact is false): operators that
delete a basic fact add its complement, and a derived fact's complement is
derived by the negated rules (one fact of every rule's body false; a free
relaxed operator when that takes more than ``NEG_RULES`` combinations), so
the relaxation sees that a derived fact must first become false (as Fast
Downward's translator does with its negated axioms). :meth:`relaxed_state`
gives a state's relaxed facts.
"""

from __future__ import annotations

import itertools

from robarch.pddl.ground import Task

#: most combinations of false body facts compiled into negated rules per derived fact
NEG_RULES = 64


def mask(ids) -> int:
    m = 0
    for i in ids:
        m |= 1 << i
    return m


def bits(s: int) -> list[int]:
    """Ids of the set bits of ``s``, ascending."""
    out = []
    while s:
        low = s & -s
        out.append(low.bit_length() - 1)
        s ^= low
    return out


class Compiled:
    """Integer arrays of one task with (possibly overridden) operator costs."""

    __slots__ = (
        "task", "n_facts", "n_ops", "pre", "pre_neg", "add", "delete", "cost",
        "pre_mask", "neg_mask", "add_mask", "keep_mask", "init", "goal", "goal_mask",
        "goal_neg_mask", "pre_of", "runs", "no_pre", "unit", "add_set", "delete_set",
        "general", "cond", "layers", "derived_mask",
        "rx_pre", "rx_add", "rx_owner", "rx_pre_of", "rx_no_pre", "rx_n", "has_cond", "rx_nf", "comp",
    )

    def __init__(self, task: Task, costs: list[float] | None = None):
        self.task = task
        ops = task.operators
        self.n_facts = len(task.facts)
        self.n_ops = len(ops)
        self.pre = [op.pre for op in ops]
        self.pre_neg = [op.pre_neg for op in ops]
        self.add = [op.add for op in ops]
        self.delete = [op.delete for op in ops]
        self.add_set = [frozenset(op.add) for op in ops]
        self.delete_set = [frozenset(op.delete) for op in ops]
        self.cost = list(costs) if costs is not None else [op.cost for op in ops]
        self.unit = all(c == 1 for c in self.cost)
        self.pre_mask = [mask(op.pre) for op in ops]
        self.neg_mask = [mask(op.pre_neg) for op in ops]
        self.add_mask = [mask(op.add) for op in ops]
        full = (1 << self.n_facts) - 1
        self.keep_mask = [full & ~mask(op.delete) for op in ops]
        # conditional effects: [(pre mask, neg mask, add mask, delete mask), ...] per operator
        self.cond = [[(mask(e.pre), mask(e.pre_neg), mask(e.add), mask(e.delete)) for e in op.conditional] for op in ops]
        self.has_cond = any(op.conditional for op in ops)
        layers: dict[int, list] = {}
        for a in task.axioms:
            layers.setdefault(a.layer, []).append((1 << a.head, mask(a.pre), mask(a.pre_neg)))
        self.layers = [layers[k] for k in sorted(layers)]
        self.derived_mask = mask(a.head for a in task.axioms)
        self.general = self.has_cond or bool(self.layers)
        self.init = self.close(mask(task.init))
        self.goal = task.goal
        self.goal_mask = mask(task.goal)
        self.goal_neg_mask = mask(task.goal_neg)
        self.pre_of = [[] for _ in range(self.n_facts)]
        for o, op in enumerate(ops):
            for f in op.pre:
                self.pre_of[f].append(o)
        self.no_pre = [o for o, op in enumerate(ops) if not op.pre]
        #: complement relaxed fact of a fact read negated (axioms only): fact -> relaxed id
        self.comp: dict[int, int] = {}
        self.rx_nf = self.n_facts
        if not self.general:
            self.rx_pre, self.rx_add, self.rx_owner = self.pre, self.add, list(range(self.n_ops))
            self.rx_pre_of, self.rx_no_pre = self.pre_of, self.no_pre
        else:
            comp = self.comp
            if task.axioms:
                self._complements(task)
            cp = lambda neg: [comp[f] for f in neg if f in comp]  # noqa: E731
            cd = lambda dele: [comp[f] for f in dele if f in comp]  # noqa: E731
            self.rx_pre = [tuple(op.pre) + tuple(cp(op.pre_neg)) for op in ops]
            self.rx_add = [tuple(op.add) + tuple(cd(op.delete)) for op in ops]
            self.rx_owner = list(range(self.n_ops))
            for o, op in enumerate(ops):
                for e in op.conditional:
                    add = tuple(e.add) + tuple(cd(e.delete))
                    if add:
                        self.rx_pre.append(tuple(sorted(set(op.pre) | set(e.pre) | set(cp(op.pre_neg)) | set(cp(e.pre_neg)))))
                        self.rx_add.append(add)
                        self.rx_owner.append(o)
            for a in task.axioms:
                self.rx_pre.append(tuple(a.pre) + tuple(cp(a.pre_neg)))
                self.rx_add.append((a.head,))
                self.rx_owner.append(-1)
            for pre, head in self._negated_rules(task):
                self.rx_pre.append(pre)
                self.rx_add.append((head,))
                self.rx_owner.append(-1)
            self.rx_pre_of = [[] for _ in range(self.rx_nf)]
            for k, p in enumerate(self.rx_pre):
                for f in p:
                    self.rx_pre_of[f].append(k)
            self.rx_no_pre = [k for k, p in enumerate(self.rx_pre) if not p]
        self.rx_n = len(self.rx_pre)
        # successor generation: each operator is filed under its most widely
        # shared precondition fact (robot_empty, a tool at the robot, ...), so a
        # state skips whole groups with one mask test
        count = [len(x) for x in self.pre_of]
        groups: dict[int, list] = {}
        for o, op in enumerate(ops):
            f = max(op.pre, key=lambda x: (count[x], -x)) if op.pre else -1
            p, n = self.pre_mask[o], self.neg_mask[o]
            if p & n:
                continue  # requires a fact both true and false: never applicable
            # one test per operator: its precondition facts set, its negated ones clear
            groups.setdefault(f, []).append((o, p | n, p))
        # the operators of a group in order, cut into runs that share a
        # precondition fact besides the group's, so one test skips a run
        self.runs = []
        for f, g in sorted(groups.items()):
            fm = (1 << f) if f >= 0 else 0
            self.runs.append((fm, tuple(_runs(g, fm))))

    def _complements(self, task: Task) -> None:
        """Facts needing a complement: read negated by an axiom, or derived and
        read negated anywhere, closed under the negated rules' needs."""
        derived = {a.head for a in task.axioms}
        need = {f for a in task.axioms for f in a.pre_neg}
        for op in task.operators:
            need |= {f for f in op.pre_neg if f in derived}
            for e in op.conditional:
                need |= {f for f in e.pre_neg if f in derived}
        rules: dict[int, list] = {}
        for a in task.axioms:
            rules.setdefault(a.head, []).append(a)
        todo = sorted(need)
        while todo:
            f = todo.pop()
            for a in rules.get(f, ()):
                for p in a.pre:
                    if p not in need:
                        need.add(p)
                        todo.append(p)
        for f in sorted(need):
            self.comp[f] = self.n_facts + len(self.comp)
        self.rx_nf = self.n_facts + len(self.comp)

    def _negated_rules(self, task: Task):
        """(relaxed precondition, complement) of the negated rules of each derived fact with a complement."""
        rules: dict[int, list] = {}
        for a in task.axioms:
            rules.setdefault(a.head, []).append(a)
        comp = self.comp
        for f in sorted(comp):
            rs = rules.get(f)
            if not rs:
                continue  # never derived: its complement holds in every state
            if any(not a.pre and not a.pre_neg for a in rs):
                continue  # always derived: its complement never holds
            options = [[comp[p] for p in a.pre] + list(a.pre_neg) for a in rs]
            n = 1
            for o in options:
                n *= len(o)
            if n > NEG_RULES:
                yield (), comp[f]  # too many: optimistic, as the relaxation of a negated condition was
                continue
            seen = set()
            for combo in itertools.product(*options):
                key = tuple(sorted(set(combo)))
                if key not in seen:
                    seen.add(key)
                    yield key, comp[f]

    def relaxed_state(self, s: int) -> int:
        """The relaxed facts true in ``s``: its facts and the complements of those it lacks."""
        if not self.comp:
            return s
        for f, k in self.comp.items():
            if not (s >> f) & 1:
                s |= 1 << k
        return s

    def is_goal(self, s: int) -> bool:
        return s & self.goal_mask == self.goal_mask and not s & self.goal_neg_mask

    def applicable(self, s: int) -> list[int]:
        out = []
        add = out.append
        for fm, runs in self.runs:
            if s & fm == fm:
                for cm, group in runs:
                    if s & cm == cm:
                        for o, m, p in group:
                            if s & m == p:
                                add(o)
        return out

    def apply(self, s: int, o: int) -> int:
        if not self.general:
            return (s & self.keep_mask[o]) | self.add_mask[o]
        a = self.add_mask[o]
        d = 0
        for pm, nm, am, dm in self.cond[o]:
            if s & pm == pm and not s & nm:
                a |= am
                d |= dm
        t = (s & self.keep_mask[o] & ~d) | a
        return self.close(t) if self.layers else t

    def close(self, s: int) -> int:
        """``s`` with its derived facts recomputed (stratified fixpoint, layer by layer)."""
        if not self.layers:
            return s
        s &= ~self.derived_mask
        for rules in self.layers:
            changed = True
            while changed:
                changed = False
                for hm, pm, nm in rules:
                    if not s & hm and s & pm == pm and not s & nm:
                        s |= hm
                        changed = True
        return s


def op_names(c: Compiled, ops) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """``ops`` of ``c`` by operator name and arguments: names that outlive one grounding of a task."""
    of = c.task.operators
    return tuple((of[o].name, of[o].args) for o in ops)


def op_index(c: Compiled) -> dict[tuple[str, tuple[str, ...]], int]:
    """Operator (name, arguments) -> its index in ``c`` (:func:`op_names` the other way)."""
    return {(op.name, op.args): k for k, op in enumerate(c.task.operators)}


def _runs(group, fm: int):
    """Consecutive stretches of ``group`` ((op, mask, pre) triples) whose
    preconditions share a fact besides ``fm``: (shared mask, stretch)."""
    out: list = []
    cur: list = []
    common = 0
    for item in group:
        pre = item[2] & ~fm
        if cur and common & pre:
            common &= pre
            cur.append(item)
        else:
            if cur:
                out.append((common, tuple(cur)))
            cur, common = [item], pre
    if cur:
        out.append((common, tuple(cur)))
    return out
