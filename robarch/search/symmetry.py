"""Object symmetries of a grounded task, and canonical states under them.

Two objects are *interchangeable* when swapping them everywhere maps the
ground task onto itself: every fact to a fact, the initial state and the goal
to themselves, and every operator to an operator with the same name, the
swapped arguments, the swapped preconditions and effects, and the same cost
(the static facts were folded into which operators exist, so two clamps of
different types already differ there). Nothing is domain-specific: the test
runs on the ground task any PDDL file produces.

Transpositions that pass the test join objects into classes; the
transpositions of a class generate all its permutations, and products over
classes are symmetries too. When that group is small (``max_group``), a
state's canonical form is the smallest integer among its images, which is
the same for every state of an orbit: searches that key states by it expand
each orbit once (orbit search). Plans are rebuilt in real states afterwards
(:func:`retrace`), since symmetric operators have equal costs.
"""

from __future__ import annotations

import itertools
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

    def __init__(self, classes: tuple[tuple[str, ...], ...], elements: tuple[Permutation, ...]):
        #: classes of interchangeable objects (two or more each)
        self.classes = classes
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


def _signature(task: Task, obj: str, static_atoms) -> tuple:
    """What a swap could preserve cheaply: the predicates and positions an
    object appears at (static, initial, goal) and operator names/positions."""
    sig = []
    for pred, args in static_atoms:
        sig.extend(("s", pred, i) for i, x in enumerate(args) if x == obj)
    for f in task.init:
        pred, args = task.atoms[f]
        sig.extend(("i", pred, i) for i, x in enumerate(args) if x == obj)
    for f in task.goal:
        pred, args = task.atoms[f]
        sig.extend(("g", pred, i) for i, x in enumerate(args) if x == obj)
    return tuple(sorted(sig))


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
    groups: dict[tuple, list[str]] = {}
    for obj in sorted(objects):
        groups.setdefault(_signature(task, obj, static_atoms), []).append(obj)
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
    size = 1
    for cl in classes:
        for k in range(2, len(cl) + 1):
            size *= k
    if size > max_group:
        return Symmetries(classes, ())
    elements = []
    for perms in itertools.product(*(itertools.permutations(cl) for cl in classes)):
        sw = {}
        for cl, p in zip(classes, perms):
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
    return Symmetries(classes, tuple(elements))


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
