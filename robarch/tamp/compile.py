"""Collision facts folded into a grounded task without grounding again.

The robarch domains guard every motion with
``(not (exists (?o) (and (beam_assembled ?o) (traj_collides_beam ?traj ?o))))``
(and the same for clamps on joints). Before grounding, the loop strips these
guards from the domain (:func:`strip_guards`): with no collision facts they
are true anyway, and expanding them over every pair of elements is most of
the grounding time. A collision fact ``traj_collides_beam(t, o)`` then
becomes, on every ground operator that moves along ``t``, the negative
precondition ``not beam_assembled(o)`` (:class:`CollisionFolder`).

Each such precondition is also given as a positive one on a complement fact
``(not-beam_assembled o)`` (true initially iff the atom is false, deleted by
every operator that adds the atom, added by every operator that deletes it).
The two are equivalent in every reachable state, but the delete relaxation
sees only the positive one: a state where ``o`` is already built and the
blocked motion is the only one left gets h = infinity at once instead of a
long plateau, which is what made free-order search stall.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace

from robarch.pddl.ast import And, Atom, Domain, Exists, Not
from robarch.pddl.ground import Operator, Task


@dataclass(frozen=True, slots=True)
class Guard:
    """``(not (exists (vars) (and guard... (test ?traj vars...))))`` in an action's precondition."""

    action: str
    variables: tuple[str, ...]
    guards: tuple[Atom, ...]
    test: Atom


def _guard_of(action: str, f, test_predicates: set[str]) -> Guard | None:
    if not (isinstance(f, Not) and isinstance(f.part, Exists) and isinstance(f.part.part, And)):
        return None
    parts = f.part.part.parts
    tests = [p for p in parts if isinstance(p, Atom) and p.predicate in test_predicates]
    others = tuple(p for p in parts if isinstance(p, Atom) and p.predicate not in test_predicates)
    if len(tests) == 1 and len(others) + 1 == len(parts):
        return Guard(action, tuple(v.name for v in f.part.variables), others, tests[0])
    return None


def guards_of(domain: Domain, test_predicates: set[str]) -> dict[str, list[Guard]]:
    """Action name -> its collision guards (top-level conjuncts only, in order)."""
    out: dict[str, list[Guard]] = {}

    def walk(action: str, f) -> None:
        if isinstance(f, And):
            for p in f.parts:
                walk(action, p)
            return
        g = _guard_of(action, f, test_predicates)
        if g is not None:
            out.setdefault(action, []).append(g)

    for a in domain.actions:
        walk(a.name, a.precondition)
    return out


def _mentions(f, preds: set[str]) -> bool:
    if isinstance(f, Atom):
        return f.predicate in preds
    for attr in ("part", "parts", "condition", "consequence"):
        v = getattr(f, attr, None)
        if v is None:
            continue
        if isinstance(v, tuple):
            if any(_mentions(x, preds) for x in v):
                return True
        elif _mentions(v, preds):
            return True
    return False


def strip_guards(domain: Domain, test_predicates: set[str]) -> Domain | None:
    """The domain without its collision guards, or None when a test predicate occurs
    anywhere but in a guard :func:`guards_of` recognises (then nothing is stripped)."""

    def strip(action: str, f):
        if isinstance(f, And):
            parts = []
            for p in f.parts:
                q = strip(action, p)
                if q is None:
                    return None
                if q is not _DROP:
                    parts.append(q)
            return And(tuple(parts))
        if _guard_of(action, f, test_predicates) is not None:
            return _DROP
        if _mentions(f, test_predicates):
            return None
        return f

    actions = []
    for a in domain.actions:
        pre = strip(a.name, a.precondition)
        if pre is None:
            return None
        actions.append(replace(a, precondition=And(()) if pre is _DROP else pre))
    return replace(domain, actions=tuple(actions))


_DROP = object()


class CollisionFolder:
    """Adds collision facts to a task grounded from the stripped domain.

    ``apply(collisions)`` returns a new Task (the base task is never changed);
    ``collisions`` are ``(test predicate, args)`` static facts.
    """

    def __init__(self, task: Task, domain: Domain, guards: dict[str, list[Guard]]):
        self.base = task
        self.ids = {atom: i for i, atom in enumerate(task.atoms)}
        # per operator: (guard, test args with the action's parameters substituted)
        self.sites: list[list[tuple[Guard, tuple[str, ...]]]] = []
        self.by_traj: dict[str, list[int]] = {}
        for k, op in enumerate(task.operators):
            sites = []
            if not op.artificial and op.name in guards:
                params = domain.action(op.name).parameters
                b = {p.name: v for p, v in zip(params, op.args)}
                for g in guards[op.name]:
                    pattern = tuple(b.get(t, t) for t in g.test.args)
                    sites.append((g, pattern))
                    if pattern and not pattern[0].startswith("?"):
                        self.by_traj.setdefault(pattern[0], []).append(k)
            self.sites.append(sites)

    def _blocked_atoms(self, k: int, collisions_by_traj: dict[str, list]) -> tuple[list, bool]:
        """Ground guard atoms operator ``k`` needs false; True when a static atom makes it impossible."""
        out = []
        for g, pattern in self.sites[k]:
            for pred, args in collisions_by_traj.get(pattern[0], ()):
                if pred != g.test.predicate or len(args) != len(pattern):
                    continue
                b: dict[str, str] = {}
                if not all((b.setdefault(t, v) == v) if t.startswith("?") else t == v for t, v in zip(pattern, args)):
                    continue
                for atom in g.guards:
                    ground = (atom.predicate, tuple(b.get(t, t) for t in atom.args))
                    if any(t.startswith("?") for t in ground[1]):
                        raise ValueError(f"guard atom {atom} of {g.action} is not bound by the test {g.test}")
                    if ground in self.base.static:
                        return out, True
                    if ground in self.ids:
                        out.append(self.ids[ground])
        return out, False

    def apply(self, collisions: Iterable[tuple[str, tuple[str, ...]]]) -> Task:
        by_traj: dict[str, list] = {}
        for pred, args in collisions:
            if args:
                by_traj.setdefault(args[0], []).append((pred, args))
        task = self.base
        extra: dict[int, list[int]] = {}
        dropped: set[int] = set()
        for traj in by_traj:
            for k in self.by_traj.get(traj, ()):
                if k in extra or k in dropped:
                    continue
                atoms, impossible = self._blocked_atoms(k, by_traj)
                if impossible:
                    dropped.add(k)
                elif atoms:
                    extra[k] = sorted(set(atoms))
        if not extra and not dropped:
            return task
        # complement facts for every atom some operator now needs false
        needed = sorted({f for fs in extra.values() for f in fs})
        n = len(task.facts)
        comp = {f: n + i for i, f in enumerate(needed)}
        facts = task.facts + tuple(f"(not-{task.atoms[f][0]} {' '.join(task.atoms[f][1])})".replace(" )", ")") for f in needed)
        atoms = task.atoms + tuple((f"not-{task.atoms[f][0]}", task.atoms[f][1]) for f in needed)
        init = set(task.init) | {comp[f] for f in needed if f not in task.init}
        ops: list[Operator] = []
        for k, op in enumerate(task.operators):
            if k in dropped:
                continue
            add = list(op.add)
            delete = list(op.delete)
            for f in needed:
                if f in op.add:
                    delete.append(comp[f])
                elif f in op.delete:
                    add.append(comp[f])
            pre, pre_neg = op.pre, op.pre_neg
            if k in extra:
                pre = tuple(sorted(set(pre) | {comp[f] for f in extra[k]}))
                pre_neg = tuple(sorted(set(pre_neg) | set(extra[k])))
            if k in extra or len(add) != len(op.add) or len(delete) != len(op.delete):
                op = replace(op, pre=pre, pre_neg=pre_neg, add=tuple(add), delete=tuple(delete))
            ops.append(op)
        return replace(task, facts=facts, atoms=atoms, operators=tuple(ops), init=frozenset(init))


__all__ = ["CollisionFolder", "Guard", "guards_of", "strip_guards"]
