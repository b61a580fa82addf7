"""A task compiled for search: states are Python ints (bit i = fact i).

Applicability is two mask tests, successor states are two bit operations;
heuristics read the same precomputed integer arrays.
"""

from __future__ import annotations

from robarch.pddl.ground import Task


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
        self.init = mask(task.init)
        self.goal = task.goal
        self.goal_mask = mask(task.goal)
        self.goal_neg_mask = mask(task.goal_neg)
        self.pre_of = [[] for _ in range(self.n_facts)]
        for o, op in enumerate(ops):
            for f in op.pre:
                self.pre_of[f].append(o)
        self.no_pre = [o for o, op in enumerate(ops) if not op.pre]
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
        return (s & self.keep_mask[o]) | self.add_mask[o]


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
