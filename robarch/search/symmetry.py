"""Object symmetries of a grounded task, and canonical states under them.

Two objects are *interchangeable* when swapping them everywhere maps the
ground task onto itself: every fact to a fact, the initial state and the goal
to themselves, and every operator to an operator with the same name, the
swapped arguments, the swapped preconditions and effects, and the same cost
(the static facts were folded into which operators exist, so two clamps of
different types already differ there). Nothing is domain-specific: the test
runs on the ground task any PDDL file produces.

Only objects of one colour are tested: colour refinement over the task's
relations (static, initial and goal facts, operators) separates objects
that no symmetry can swap. Transpositions that pass the test join objects
into classes; the transpositions of a class generate all its permutations,
and products over classes are symmetries too. The group is built from the
classes whose objects occur in state facts (the others, e.g. trajectories
that are only operator arguments, move no state), as many as fit
``max_group`` elements, the classes moving the most facts first. A
state's canonical form is the smallest integer among its images, which is
the same for every state of an orbit: searches that key states by it expand
each orbit once (orbit search). Plans are rebuilt in real states afterwards
(:func:`retrace`), since symmetric operators have equal costs.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from robarch.pddl.ground import Task
from robarch.search.compiled import Compiled


@dataclass(frozen=True, slots=True)
class Permutation:
    """A fact permutation: the facts it moves (mask) and where each goes."""

    moved: int
    image: dict

    def __call__(self, s: int) -> int:
        x = s & self.moved
        r = s ^ x
        image = self.image
        while x:
            low = x & -x
            x ^= low
            r |= image[low]
        return r


class Symmetries:
    """Interchangeable objects of a task and the canonical form of states."""

    def __init__(self, classes: tuple[tuple[str, ...], ...], elements: tuple[Permutation, ...],
                 group: tuple[tuple[str, ...], ...] = ()):
        #: classes of interchangeable objects (two or more each)
        self.classes = classes
        #: the classes whose permutations make up the group (those that move state facts, within the size limit)
        self.group = group
        #: the group's non-identity elements as fact permutations
        self.elements = elements

    @property
    def order(self) -> int:
        return len(self.elements) + 1

    def canon(self, s: int) -> int:
        best = s
        for p in self.elements:
            t = p(s)
            if t < best:
                best = t
        return best

    def __bool__(self) -> bool:
        return bool(self.elements)


def _swap_map(task: Task, a: str, b: str, fact_index, op_index, c: Compiled):
    """Fact and operator maps of swapping objects ``a`` and ``b``, or None."""
    sw = {a: b, b: a}

    def swap(args):
        return tuple(sw.get(x, x) for x in args)

    fmap = []
    for pred, args in task.atoms:
        j = fact_index.get((pred, swap(args)))
        if j is None:
            return None
        fmap.append(j)

    def image(ids):
        return sorted(fmap[i] for i in ids)

    if sorted(image(task.init)) != sorted(task.init) or image(task.goal) != sorted(task.goal):
        return None
    if image(task.goal_neg) != sorted(task.goal_neg):
        return None
    for o, op in enumerate(task.operators):
        o2 = op_index.get((op.name, swap(op.args)))
        if o2 is None:
            return None
        op2 = task.operators[o2]
        if (op2.cost != op.cost or image(op.pre) != sorted(op2.pre) or image(op.pre_neg) != sorted(op2.pre_neg)
                or image(op.add) != sorted(op2.add) or image(op.delete) != sorted(op2.delete)):
            return None
    return fmap


def _colours(task: Task, objects: list[str], static_atoms, *, rounds: int = 8) -> dict[str, int]:
    """Colour refinement of the objects over the task's relations (static, initial and goal facts,
    operators with their names and costs): an object's colour is refined by the colours of the
    objects it occurs with, position by position, until the partition is stable or after ``rounds``
    rounds. A swap that maps the task onto itself keeps every colour (after any number of rounds),
    so only objects of one colour need testing."""
    labels: dict[tuple, int] = {}
    consts: dict[str, int] = {}  # arguments that are never operator arguments: a fixed colour each (negative)
    index = {x: i for i, x in enumerate(objects)}
    rels: list[tuple[int, tuple[int, ...]]] = []

    def add(label: tuple, args) -> None:
        lid = labels.setdefault(label, len(labels))
        rels.append((lid, tuple(index[y] if y in index else -1 - consts.setdefault(y, len(consts)) for y in args)))

    for pred, args in static_atoms:
        add(("s", pred), args)
    for kind, facts in (("i", task.init), ("g", task.goal), ("n", task.goal_neg)):
        for f in facts:
            add((kind, task.atoms[f][0]), task.atoms[f][1])
    for op in task.operators:
        add(("o", op.name, op.cost), op.args)
    col = [0] * len(objects)
    count = 1
    for _ in range(rounds):
        sig: list[list] = [[] for _ in objects]
        for lid, args in rels:
            cs = tuple(col[y] if y >= 0 else y for y in args)
            for i, y in enumerate(args):
                if y >= 0:
                    sig[y].append((lid, i, cs))
        keys = [(col[k], tuple(sorted(v))) for k, v in enumerate(sig)]
        order = {key: n for n, key in enumerate(sorted(set(keys)))}
        col = [order[key] for key in keys]
        if len(order) == count or len(order) == len(objects):  # stable, or every object on its own
            break
        count = len(order)
    return {x: col[i] for i, x in enumerate(objects)}


def find_symmetries(task: Task, c: Compiled | None = None, *, max_group: int = 5040, max_checks: int = 2000) -> Symmetries:
    """The interchangeable objects of ``task`` and its canonicalising group.

    Returns an empty :class:`Symmetries` (falsy) when there are none, when the
    task has artificial operators or no atom table, or when the group would
    have more than ``max_group`` elements, or with conditional effects or
    axioms (their images are not checked). At most ``max_checks`` candidate
    swaps are tested in full (each costs one pass over facts and operators).
    """
    if not task.atoms or task.general or any(op.artificial for op in task.operators):
        return Symmetries((), ())
    c = c if c is not None else Compiled(task)
    objects: set[str] = set()
    for _, args in task.atoms:
        objects.update(args)
    for op in task.operators:
        objects.update(op.args)
    static_atoms = [a for a in task.static if isinstance(a, tuple) and len(a) == 2]
    colours = _colours(task, sorted(objects), static_atoms)
    groups: dict[int, list[str]] = {}
    for obj in sorted(objects):
        groups.setdefault(colours[obj], []).append(obj)
    fact_index = {atom: i for i, atom in enumerate(task.atoms)}
    op_index = {(op.name, op.args): o for o, op in enumerate(task.operators)}
    parent = {}

    def find(x):
        while parent.get(x, x) != x:
            x = parent[x]
        return x

    checks = 0
    for cands in groups.values():
        if len(cands) < 2:
            continue
        for a, b in itertools.combinations(cands, 2):
            if find(a) == find(b):
                continue
            checks += 1
            if checks > max_checks:
                break  # sound: fewer symmetries found, never a wrong one
            if _swap_map(task, a, b, fact_index, op_index, c) is not None:
                parent[find(b)] = find(a)
    members: dict[str, list[str]] = {}
    for x in parent:
        members.setdefault(find(x), []).append(x)
    for r in list(members):
        if r not in members[r]:
            members[r].append(r)
    classes = tuple(sorted(tuple(sorted(m)) for m in members.values() if len(m) >= 2))
    if not classes:
        return Symmetries((), ())
    # The group acts on states through the facts its objects occur in: a class whose objects occur in
    # no fact (e.g. interchangeable trajectories, only ever operator arguments) moves no state and is
    # left out. The others join the group while it stays within ``max_group`` — the classes moving the
    # most facts first; any product of whole classes is a subgroup, so this is sound.
    moves = {x: 0 for cl in classes for x in cl}
    for _, args in task.atoms:
        for x in set(args):
            if x in moves:
                moves[x] += 1
    acting = sorted((cl for cl in classes if moves[cl[0]]), key=lambda cl: (-moves[cl[0]] * len(cl), cl))
    used, size = [], 1
    for cl in acting:
        k = math.factorial(len(cl))
        if size * k <= max_group:
            used.append(cl)
            size *= k
    if not used:
        return Symmetries(classes, ())
    group = tuple(sorted(used))
    elements = []
    for perms in itertools.product(*(itertools.permutations(cl) for cl in group)):
        sw = {}
        for cl, p in zip(group, perms):
            sw.update({x: y for x, y in zip(cl, p) if x != y})
        if not sw:
            continue
        moved = 0
        image = {}
        for i, (pred, args) in enumerate(task.atoms):
            args2 = tuple(sw.get(x, x) for x in args)
            if args2 != args:
                moved |= 1 << i
                image[1 << i] = 1 << fact_index[(pred, args2)]
        elements.append(Permutation(moved, image))
    return Symmetries(classes, tuple(elements), group)


def retrace(c: Compiled, sym: Symmetries, canon_path: list[int]) -> list[int]:
    """Real operators along a path of canonical states ``canon_path`` (from the
    canonical initial state to a canonical goal state): at each step the
    cheapest applicable operator whose successor has the next canonical form."""
    s = c.init
    out = []
    keep, addm, cost = c.keep_mask, c.add_mask, c.cost
    for nxt in canon_path[1:]:
        best = None
        for o in c.applicable(s):
            t = (c.apply(s, o) if c.general else (s & keep[o]) | addm[o])
            if sym.canon(t) == nxt and (best is None or cost[o] < cost[best]):
                best = o
        if best is None:
            raise AssertionError("symmetric path cannot be retraced")
        out.append(best)
        s = (c.apply(s, best) if c.general else (s & keep[best]) | addm[best])
    return out
