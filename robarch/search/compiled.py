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
        "goal_neg_mask", "pre_of", "groups", "no_pre", "unit", "add_set", "delete_set",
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
            groups.setdefault(f, []).append((o, self.pre_mask[o], self.neg_mask[o]))
        self.groups = [((1 << f) if f >= 0 else 0, tuple(g)) for f, g in sorted(groups.items())]

    def is_goal(self, s: int) -> bool:
        return s & self.goal_mask == self.goal_mask and not s & self.goal_neg_mask

    def applicable(self, s: int) -> list[int]:
        out = []
        for fm, group in self.groups:
            if s & fm == fm:
                for o, p, n in group:
                    if s & p == p and not s & n:
                        out.append(o)
        return out

    def apply(self, s: int, o: int) -> int:
        return (s & self.keep_mask[o]) | self.add_mask[o]
