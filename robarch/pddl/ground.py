"""Grounding: from a lifted domain and problem to an integer-indexed :class:`Task`.

Instantiation is driven by relaxed reachability, the way a Datalog engine
evaluates rules: every action's top-level positive atoms form a join; each
newly reachable atom triggers the joins it can take part in, so only
parameter tuples whose atoms can become true are ever built. Static
predicates (never changed by an action) are matched against the initial
state during the join, which keeps actions with many parameters small.
Quantifiers are expanded over the objects of their types with static atoms
folded away on the way; what remains is brought into disjunctive normal
form and each disjunct becomes one ground operator with positive and
negative preconditions. Conditional effects whose conditions stay fluent
are kept in the operator (:class:`CondEffect`, conditions read in the state
before the action, an add beating a delete of the same fact), as Fast
Downward's translator keeps them, so an action with many of them stays one
operator. Type names used as unary predicates are static atoms of the
objects of the type. Derived predicates (``:derived``) are grounded by the
same reachability join into :class:`Axiom` rules, stratified into layers:
a state's derived facts are the least fixpoint of each layer in turn, a
negated derived fact in a body being one of a lower layer.

:class:`Grounder` keeps the normalised schemas, so grounding the same
domain and problem again with extra initial facts (what the TAMP loop does
between iterations) skips the lifted work.
"""

from __future__ import annotations

import itertools
from collections import deque
from dataclasses import dataclass, field, replace
from typing import Iterable, Mapping

from robarch.deadline import NO_DEADLINE, Deadline
from robarch.errors import InputError, InternalError, Problem, RobarchError
from robarch.pddl.ast import (
    OBJECT,
    AddEffect,
    And,
    AndEffect,
    Atom,
    DelEffect,
    Domain,
    Exists,
    Forall,
    ForallEffect,
    FunctionTerm,
    Increase,
    Not,
    Or,
    PddlProblem,
    TypedName,
    When,
)
from robarch.pddl.normalize import lift_exists, nnf

#: names of artificial operators (goal disjunctions); never shown in plans
GOAL_OPERATOR = "__reach_goal"
MAX_DISJUNCTS = 4096


class GroundingError(RobarchError):
    """The task is too large or uses a construct the grounder cannot compile."""


class GroundingBug(InternalError):
    """An inconsistency inside the grounder: a bug, never bad input (exit 1)."""


@dataclass(frozen=True, slots=True)
class CondEffect:
    """A conditional effect of an operator: when the facts ``pre`` are true and
    ``pre_neg`` false in the state the operator is applied in, ``add`` and
    ``delete`` happen too."""

    pre: tuple[int, ...]
    pre_neg: tuple[int, ...]
    add: tuple[int, ...]
    delete: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class Axiom:
    """A ground derived-predicate rule: ``head`` holds when ``pre`` are true and
    ``pre_neg`` false; rules of ``layer`` k read facts derived in layers < k
    negatively (stratification) and their own layer only positively."""

    head: int
    pre: tuple[int, ...]
    pre_neg: tuple[int, ...]
    layer: int = 0


@dataclass(frozen=True, slots=True)
class Operator:
    """A ground action: fact ids it needs true (``pre``) and false (``pre_neg``),
    adds and deletes; ``args`` are the action's own parameters only."""

    name: str
    args: tuple[str, ...]
    pre: tuple[int, ...]
    pre_neg: tuple[int, ...]
    add: tuple[int, ...]
    delete: tuple[int, ...]
    cost: float = 1.0
    artificial: bool = False
    #: conditional effects (empty for STRIPS operators)
    conditional: tuple[CondEffect, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.name, *self.args)) + ")"


@dataclass(frozen=True, slots=True)
class Task:
    """A ground planning task with integer facts.

    ``facts[i]`` is the text of fact ``i`` (``"(beam_assembled b3)"``);
    ``init`` holds the ids true initially; the goal needs ``goal`` true and
    ``goal_neg`` false. ``unsolvable`` is set when grounding already shows
    the goal cannot be reached (e.g. it needs an unreachable fact).
    """

    name: str
    facts: tuple[str, ...]
    operators: tuple[Operator, ...]
    init: frozenset[int]
    goal: tuple[int, ...]
    goal_neg: tuple[int, ...] = ()
    unit_cost: bool = True
    unsolvable: bool = False
    warnings: tuple[Problem, ...] = ()
    #: ground atom (predicate, args) of each fact, parallel to ``facts``
    atoms: tuple[tuple[str, tuple[str, ...]], ...] = ()
    #: static atoms true in every state (folded away from the operators)
    static: frozenset = field(default=frozenset(), compare=False, hash=False)
    #: derived-predicate rules; their heads are the derived facts, never in ``init``
    #: as given (:func:`derived_closure` computes them for a state)
    axioms: tuple[Axiom, ...] = ()

    @property
    def derived(self) -> frozenset[int]:
        return frozenset(a.head for a in self.axioms)

    @property
    def general(self) -> bool:
        """Whether the task has conditional effects or axioms (not plain STRIPS)."""
        return bool(self.axioms) or any(op.conditional for op in self.operators)

    def fact_id(self, text: str) -> int:
        return self.facts.index(text)

    def with_costs(self, costs: Mapping[str, float], *, default: float | None = None) -> "Task":
        """The same task with every operator named in ``costs`` priced at that value
        (others keep their cost, or take ``default`` when given)."""
        ops = []
        for op in self.operators:
            if op.artificial:
                ops.append(op)
            elif op.name in costs:
                ops.append(replace(op, cost=float(costs[op.name])))
            elif default is not None:
                ops.append(replace(op, cost=float(default)))
            else:
                ops.append(op)
        return replace(self, operators=tuple(ops), unit_cost=False)


# ====================================================================== schemas

_Key = tuple  # (predicate, args)


@dataclass(slots=True)
class _EffectEntry:
    """One flattened effect of a schema: atom, add or delete, quantified variables, condition."""

    variables: tuple[TypedName, ...]
    condition: object  # NNF formula or None
    atom: Atom
    add: bool


@dataclass(slots=True)
class _Schema:
    """An action schema normalised for grounding."""

    name: str
    params: tuple[TypedName, ...]
    n_own: int  # the action's own parameters (the rest are lifted exists)
    join: list  # positive atoms (non-equality)
    filters: list  # equality literals and negated static atoms, checked per binding
    residual: list  # other conjuncts
    residual_preds: set
    effects: list
    cost: object  # float | FunctionTerm | None
    free: list  # params not occurring in any join atom
    axiom: bool = False  # a derived-predicate rule (its one effect is the head)


def _flatten_effect(e, variables=(), condition=None, out=None, costs=None):
    if isinstance(e, AddEffect):
        out.append(_EffectEntry(variables, condition, e.atom, True))
    elif isinstance(e, DelEffect):
        out.append(_EffectEntry(variables, condition, e.atom, False))
    elif isinstance(e, AndEffect):
        for p in e.parts:
            _flatten_effect(p, variables, condition, out, costs)
    elif isinstance(e, ForallEffect):
        _flatten_effect(e.part, variables + e.variables, condition, out, costs)
    elif isinstance(e, When):
        cond = nnf(e.condition)
        cond = cond if condition is None else And((condition, cond))
        _flatten_effect(e.part, variables, cond, out, costs)
    elif isinstance(e, Increase):
        if variables or condition is not None:
            raise GroundingError("cost increases inside forall/when effects are not supported")
        costs.append(e.value)
    return out


def _preds_of(f, out: set) -> set:
    if isinstance(f, Atom):
        out.add(f.predicate)
    elif isinstance(f, Not):
        _preds_of(f.part, out)
    elif isinstance(f, (And, Or)):
        for p in f.parts:
            _preds_of(p, out)
    elif isinstance(f, (Exists, Forall)):
        _preds_of(f.part, out)
    return out


# ====================================================================== grounder


class Grounder:
    """Normalised schemas of one domain+problem; :meth:`ground` builds the Task."""

    def __init__(self, domain: Domain, problem: PddlProblem):
        self.domain = domain
        self.problem = problem
        self.warnings: list[Problem] = list(domain.warnings) + list(problem.warnings)
        if problem.domain_name and problem.domain_name != domain.name and not any("names domain" in w.message for w in problem.warnings):
            self.warnings.append(
                Problem(problem.source, f"problem names domain '{problem.domain_name}' but the domain file defines '{domain.name}'; using it anyway", "warning")
            )
        # types
        parents: dict[str, tuple[str, ...]] = {t.name: t.parents for t in domain.types}
        ancestors: dict[str, set[str]] = {}

        def anc(t: str, seen=()) -> set[str]:
            if t in ancestors:
                return ancestors[t]
            out = {t, OBJECT}
            for p in parents.get(t, ()):
                if p not in seen and p != t:
                    out |= anc(p, seen + (t,))
            ancestors[t] = out
            return out

        self.type_objects: dict[str, list[str]] = {}
        self.objects: list[str] = []
        seen_objects: set[str] = set()
        for o in tuple(domain.constants) + tuple(problem.objects):
            if o.name in seen_objects:
                continue
            seen_objects.add(o.name)
            self.objects.append(o.name)
            tys = set()
            for t in o.types:
                tys |= anc(t)
            for t in sorted(tys):
                self.type_objects.setdefault(t, []).append(o.name)
        self.type_objects.setdefault(OBJECT, list(self.objects))
        self.type_sets = {t: frozenset(v) for t, v in self.type_objects.items()}
        self._guards: dict[int, tuple] = {}  # id(Forall) -> (Forall, guard or None), see _guard

        self.predicates = {t: 1 for t in domain.type_predicates} | {p.name: p.arity for p in domain.predicates}
        #: type names standing for unary predicates: static atoms of their objects
        self.type_atoms = [(t, (o,)) for t in sorted(domain.type_predicates) for o in self.type_objects.get(t, [])]
        problems = []
        for a in problem.init:
            if a.predicate not in self.predicates:
                problems.append(Problem(problem.source, f"expected a predicate declared in the domain, found '{a.predicate}' in :init"))
            elif self.predicates[a.predicate] != len(a.args):
                problems.append(Problem(problem.source, f"expected {self.predicates[a.predicate]} argument(s) to '{a.predicate}', found {len(a.args)} in {a}"))
            for arg in a.args:
                if arg not in seen_objects:
                    problems.append(Problem(problem.source, f"expected a declared object, found '{arg}' in {a}"))
        if problems:
            raise InputError(problems, problem.source)

        self.fluent: set[str] = set()
        self.schemas: list[_Schema] = []
        for action in domain.actions:
            effects: list[_EffectEntry] = []
            costs: list = []
            _flatten_effect(action.effect, (), None, effects, costs)
            for e in effects:
                self.fluent.add(e.atom.predicate)
            params, conj = lift_exists(action.parameters, nnf(action.precondition))
            self.schemas.append(_Schema(action.name, params, len(action.parameters), [], [], [], set(), effects, costs[0] if costs else None, []))
            self.schemas[-1].residual = conj  # split below, once statics are known
        self.derived_preds = {d.name for d in domain.derived}
        for d in domain.derived:
            head = Atom(d.name, tuple(p.name for p in d.params))
            params, conj = lift_exists(d.params, nnf(d.body))
            self.fluent.add(d.name)
            self.schemas.append(_Schema(f"__derive {d.name}", params, len(d.params), [], [], [], set(), [_EffectEntry((), None, head, True)],
                                        None, [], axiom=True))
            self.schemas[-1].residual = conj
        self.layers = _stratify(domain)
        for s in self.schemas:
            conj = s.residual
            s.residual = []
            for c in conj:
                if isinstance(c, Atom) and c.predicate != "=":
                    s.join.append(c)
                elif isinstance(c, Atom) or (isinstance(c, Not) and (c.part.predicate == "=" or c.part.predicate not in self.fluent)):
                    s.filters.append(c)
                elif isinstance(c, And) and not c.parts:
                    continue
                else:
                    s.residual.append(c)
            for c in s.residual:
                _preds_of(c, s.residual_preds)
            s.residual_preds &= self.fluent
            bound = {a for j in s.join for a in j.args}
            s.free = [p for p in s.params if p.name not in bound]
        self.metric = problem.metric is not None
        self.numeric = {}
        for n in problem.numeric_init:
            k = (n.function.name, n.function.args)
            if k in self.numeric and self.numeric[k] != n.value:
                raise InputError([Problem(problem.source, f"expected one value for ({' '.join((k[0], *k[1]))}) in :init, found {self.numeric[k]:g} and {n.value:g}")],
                                 problem.source)
            self.numeric[k] = n.value
        self.goal = nnf(problem.goal)

    # ------------------------------------------------------------------ helpers
    def _objects_of(self, types: tuple[str, ...]) -> list[str]:
        if len(types) == 1:
            return self.type_objects.get(types[0], [])
        seen, out = set(), []
        for t in types:
            for o in self.type_objects.get(t, []):
                if o not in seen:
                    seen.add(o)
                    out.append(o)
        return out

    def _has_type(self, obj: str, types: tuple[str, ...]) -> bool:
        return any(obj in self.type_sets.get(t, ()) for t in types)

    # ------------------------------------------------------------------ ground
    def ground(self, extra_init: Iterable = (), *, deadline: Deadline = NO_DEADLINE) -> Task:
        """Ground with the problem's initial state plus ``extra_init`` (atoms or
        ``(predicate, args)`` pairs, e.g. facts certified by streams);
        :class:`~robarch.deadline.TimeLimitReached` once ``deadline`` passes."""
        self._deadline = deadline
        self._ticks = 0
        deadline.check("grounding")
        init_keys: list[_Key] = list(self.type_atoms)
        for a in self.problem.init:
            if a.predicate in self.derived_preds:
                continue  # derived facts follow from the rules, never from :init
            init_keys.append((a.predicate, a.args))
        for a in extra_init:
            if isinstance(a, Atom):
                init_keys.append((a.predicate, tuple(a.args)))
            else:
                pred, args = a
                init_keys.append((pred, tuple(args)))
        static = frozenset(k for k in init_keys if k[0] not in self.fluent)
        static_args: dict[str, list] = {}
        static_pos: dict[tuple, list] = {}  # (predicate, position, value): its facts, in the same order
        for pred, args in sorted(static):
            static_args.setdefault(pred, []).append(args)
            for i, v in enumerate(args):
                static_pos.setdefault((pred, i, v), []).append(args)
        self._static_pos = (static_args, static_pos)
        reach: set[_Key] = set()
        index: dict[tuple, list] = {}
        by_pred: dict[str, list] = {}
        queue: deque = deque()

        def add_atom(k: _Key) -> None:
            if k in reach:
                return
            reach.add(k)
            pred, args = k
            by_pred.setdefault(pred, []).append(args)
            for i, v in enumerate(args):
                index.setdefault((pred, i, v), []).append(args)
            queue.append(k)

        for k in init_keys:
            add_atom(k)

        triggers: dict[str, list] = {}
        residual_triggers: dict[str, list] = {}
        for si, s in enumerate(self.schemas):
            for li, lit in enumerate(s.join):
                triggers.setdefault(lit.predicate, []).append((si, li))
            for p in s.residual_preds:
                residual_triggers.setdefault(p, []).append(si)
        decided = [set() for _ in self.schemas]
        pending: list[dict] = [dict() for _ in self.schemas]
        reached: list[list[dict]] = [[] for _ in self.schemas]

        # -------- relaxed evaluation (negative fluent literals assumed true)
        def holds(f, b, optimistic: bool) -> bool:
            if isinstance(f, Atom):
                args = tuple(b.get(a, a) for a in f.args)
                if f.predicate == "=":
                    return args[0] == args[1]
                if f.predicate in self.fluent:
                    return optimistic or (f.predicate, args) in reach
                return (f.predicate, args) in static
            if isinstance(f, Not):
                a = f.part
                if a.predicate == "=":
                    return b.get(a.args[0], a.args[0]) != b.get(a.args[1], a.args[1])
                if a.predicate in self.fluent:
                    return True
                return (a.predicate, tuple(b.get(x, x) for x in a.args)) not in static
            if isinstance(f, And):
                return all(holds(p, b, optimistic) for p in f.parts)
            if isinstance(f, Or):
                return any(holds(p, b, optimistic) for p in f.parts)
            if isinstance(f, (Forall, Exists)):
                guard = self._guard(f) if isinstance(f, Forall) else None
                if guard is not None:
                    return all(holds(guard[1], nb, optimistic) for nb in self._guarded(f, guard[0], b, static_args))
                quant = all if isinstance(f, Forall) else any
                return quant(holds(f.part, nb, optimistic) for nb in self._bindings(f.variables, b))
            raise TypeError(f)

        def process(si: int, b: dict) -> None:
            s = self.schemas[si]
            key = tuple(b[p.name] for p in s.params)
            dec = decided[si]
            if key in dec or key in pending[si]:
                return
            for p in s.params:
                if not self._has_type(b[p.name], p.types):
                    dec.add(key)
                    return
            for f in s.filters:
                if not holds(f, b, False):
                    dec.add(key)
                    return
            if not all(holds(f, b, False) for f in s.residual):
                if all(holds(f, b, True) for f in s.residual):
                    pending[si][key] = b
                else:
                    dec.add(key)
                return
            dec.add(key)
            fire(si, b)

        def fire(si: int, b: dict) -> None:
            s = self.schemas[si]
            reached[si].append(b)
            for e in s.effects:
                if not e.add:
                    continue
                for nb in self._bindings(e.variables, b):
                    if e.condition is not None and not holds(e.condition, nb, True):
                        continue
                    add_atom((e.atom.predicate, tuple(nb.get(a, a) for a in e.atom.args)))

        def joins(s: _Schema, b: dict, remaining: list):
            if not remaining:
                if s.free:
                    yield from self._bindings(tuple(s.free), b)
                else:
                    yield b
                return
            # the literal with the fewest candidates next
            best, best_cands = None, None
            for lit in remaining:
                cands = self._candidates(lit, b, by_pred, index)
                if best_cands is None or len(cands) < len(best_cands):
                    best, best_cands = lit, cands
                    if not cands:
                        return
            rest = [l for l in remaining if l is not best]
            for args in best_cands:
                nb = _unify(best, args, b)
                if nb is not None:
                    yield from joins(s, nb, rest)

        for si, s in enumerate(self.schemas):
            if not s.join:
                for b in self._bindings(s.params, {}):
                    process(si, b)
        # bindings waiting on residual conditions are re-checked once the
        # queue runs dry, not after every new atom: the conditions are
        # monotone in the reached atoms, so the fixpoint is the same
        dirty: set[int] = set()
        while queue or dirty:
            if not queue:
                for si in sorted(dirty):
                    for key, b in list(pending[si].items()):
                        if all(holds(f, b, False) for f in self.schemas[si].residual):
                            del pending[si][key]
                            decided[si].add(key)
                            fire(si, b)
                dirty.clear()
                continue
            k = queue.popleft()
            self._tick()
            pred, args = k
            for si, li in triggers.get(pred, ()):
                s = self.schemas[si]
                b0 = _unify(s.join[li], args, {})
                if b0 is None:
                    continue
                rest = s.join[:li] + s.join[li + 1 :]
                for b in list(joins(s, b0, rest)):
                    process(si, b)
            for si in residual_triggers.get(pred, ()):
                if pending[si]:
                    dirty.add(si)

        return self._instantiate(reached, reach, static, init_keys, static_args)

    def _guard(self, f: Forall):
        """``(atom, rest)`` when ``f`` is ``forall v: (not atom) or rest`` with
        ``atom`` static and mentioning every quantified variable (an ``imply``
        with a static antecedent): then only the variables' values that make
        ``atom`` true need ``rest`` checked. ``None`` otherwise."""
        key = id(f)
        hit = self._guards.get(key)
        if hit is None:
            hit = (f, None)
            part = f.part
            if isinstance(part, Or):
                names = {v.name for v in f.variables}
                for k, p in enumerate(part.parts):
                    if (isinstance(p, Not) and isinstance(p.part, Atom) and p.part.predicate != "="
                            and p.part.predicate not in self.fluent and names <= set(p.part.args)):
                        others = part.parts[:k] + part.parts[k + 1 :]
                        rest = others[0] if len(others) == 1 else Or(others)
                        hit = (f, (p.part, rest))
                        break
            self._guards[key] = hit  # f is kept alive with its entry, so its id stays unique
        return hit[1]

    _deadline: Deadline = NO_DEADLINE
    _ticks: int = 0
    #: set by the grounding pass: its static facts by predicate, and by predicate, position and value
    _static_pos: tuple[dict, dict] | None = None

    def _tick(self) -> None:
        """Count a unit of grounding work; look at the deadline every 2,048."""
        self._ticks += 1
        if not self._ticks & 2047:
            self._deadline.check("grounding")

    def _guarded(self, f: Forall, atom: Atom, b: dict, static_args: dict):
        """Bindings of ``f``'s variables (of their types) under which the static
        ``atom`` holds, extending ``b``, in the order of the static facts."""
        names = {v.name: v.types for v in f.variables}
        facts = static_args.get(atom.predicate, ())
        # only the facts that agree with the atom at a position it fixes (a constant or a variable bound by
        # ``b``): the same bindings in the same order, from fewer facts
        if self._static_pos is not None and self._static_pos[0] is static_args:
            by_pos = self._static_pos[1]
            for i, a in enumerate(atom.args):
                if a not in names:
                    fixed = by_pos.get((atom.predicate, i, b.get(a, a)), ())
                    if len(fixed) < len(facts):
                        facts = fixed
        for args in facts:
            self._tick()
            nb = dict(b)
            for name in names:
                nb.pop(name, None)
            ok = True
            for a, v in zip(atom.args, args):
                if a in names:
                    cur = nb.get(a)
                    if cur is None:
                        if not self._has_type(v, names[a]):
                            ok = False
                            break
                        nb[a] = v
                    elif cur != v:
                        ok = False
                        break
                elif nb.get(a, a) != v:
                    ok = False
                    break
            if ok:
                yield nb

    def _candidates(self, lit: Atom, b: dict, by_pred, index) -> list:
        best = None
        for i, a in enumerate(lit.args):
            v = b.get(a) if a.startswith("?") else a
            if v is not None:
                c = index.get((lit.predicate, i, v), ())
                if best is None or len(c) < len(best):
                    best = c
                    if not c:
                        return ()
        return by_pred.get(lit.predicate, ()) if best is None else best

    def _bindings(self, variables: tuple[TypedName, ...], b: dict):
        if not variables:
            yield b
            return
        pools = [self._objects_of(v.types) for v in variables]
        names = [v.name for v in variables]
        for combo in itertools.product(*pools):
            nb = dict(b)
            nb.update(zip(names, combo))
            yield nb

    # ------------------------------------------------------------------ exact pass
    def _instantiate(self, reached, reach: set, static: frozenset, init_keys: list, static_args: dict) -> Task:
        fluent_atoms = sorted(k for k in reach if k[0] in self.fluent)
        fid = {k: i for i, k in enumerate(fluent_atoms)}

        def ground_f(f, b):
            """Ground formula: True, False, ('l', fid, positive), ('and'|'or', [..])."""
            if isinstance(f, Atom):
                args = tuple(b.get(a, a) for a in f.args)
                if f.predicate == "=":
                    return args[0] == args[1]
                k = (f.predicate, args)
                if f.predicate in self.fluent:
                    i = fid.get(k)
                    return False if i is None else ("l", i, True)
                return k in static
            if isinstance(f, Not):
                g = ground_f(f.part, b)
                if g is True or g is False:
                    return not g
                return ("l", g[1], False)
            if isinstance(f, (And, Forall)):
                parts = f.parts if isinstance(f, And) else None
                guard = self._guard(f) if parts is None else None
                if guard is not None:
                    # values that make the static antecedent false fold to True
                    items = (ground_f(guard[1], nb) for nb in self._guarded(f, guard[0], b, static_args))
                else:
                    items = [ground_f(p, b) for p in parts] if parts is not None else (ground_f(f.part, nb) for nb in self._bindings(f.variables, b))
                out = []
                for g in items:
                    if g is False:
                        return False
                    if g is not True:
                        out.append(g)
                return True if not out else (out[0] if len(out) == 1 else ("and", out))
            if isinstance(f, (Or, Exists)):
                parts = f.parts if isinstance(f, Or) else None
                items = [ground_f(p, b) for p in parts] if parts is not None else (ground_f(f.part, nb) for nb in self._bindings(f.variables, b))
                out = []
                for g in items:
                    if g is True:
                        return True
                    if g is not False:
                        out.append(g)
                return False if not out else (out[0] if len(out) == 1 else ("or", out))
            raise TypeError(f)

        ops: dict[tuple, Operator] = {}
        axioms: dict[tuple, Axiom] = {}
        for si, s in enumerate(self.schemas):
            for b in reached[si]:
                self._tick()
                parts = [ground_f(c, b) for c in s.join] + [ground_f(c, b) for c in s.residual]
                if any(p is False for p in parts):
                    continue
                pre_f = ("and", [p for p in parts if p is not True])
                disjuncts = _dnf(pre_f)
                if not disjuncts:
                    continue
                if s.axiom:
                    e = s.effects[0]
                    k = (e.atom.predicate, tuple(b.get(a, a) for a in e.atom.args))
                    head = fid.get(k)
                    if head is None:  # cannot happen: a fired rule's head is reached
                        raise GroundingBug(f"internal: unreachable derived fact {k}")
                    layer = self.layers[e.atom.predicate]
                    for pos, neg in disjuncts:
                        ax = Axiom(head, tuple(sorted(pos)), tuple(sorted(neg)), layer)
                        axioms.setdefault((ax.head, ax.pre, ax.pre_neg), ax)
                    continue
                adds: set[int] = set()
                dels: set[int] = set()
                conditional: list = []
                for e in s.effects:
                    for nb in self._bindings(e.variables, b):
                        cond = True if e.condition is None else ground_f(e.condition, nb)
                        if cond is False:
                            continue
                        k = (e.atom.predicate, tuple(nb.get(a, a) for a in e.atom.args))
                        i = fid.get(k)
                        if i is None:
                            if e.add:  # cannot happen: reachable adds are in reach
                                raise GroundingBug(f"internal: unreachable add effect {k} of action '{s.name}'")
                            continue
                        if cond is True:
                            (adds if e.add else dels).add(i)
                        else:
                            conditional.append((cond, i, e.add))
                cost = self._cost(s, b)
                own = tuple(b[p.name] for p in s.params[: s.n_own])
                for pos, neg in disjuncts:
                    add, dele, cond_effects = _conditional(pos, neg, adds, dels, conditional)
                    op = Operator(s.name, own, tuple(sorted(pos)), tuple(sorted(neg)), tuple(sorted(add)), tuple(sorted(dele)), cost,
                                  conditional=cond_effects)
                    ops.setdefault((op.name, op.args, op.pre, op.pre_neg, op.add, op.delete, op.conditional), op)

        goal_g = ground_f(self.goal, {})
        unsolvable = False
        goal_pos: tuple[int, ...] = ()
        goal_neg: tuple[int, ...] = ()
        facts = [f"({p}{''.join(' ' + a for a in args)})" for p, args in fluent_atoms]
        atoms = list(fluent_atoms)
        goal_disj = _dnf(goal_g) if goal_g is not True and goal_g is not False else ([(frozenset(), frozenset())] if goal_g else [])
        if not goal_disj:
            unsolvable = True
        elif len(goal_disj) == 1:
            goal_pos, goal_neg = tuple(sorted(goal_disj[0][0])), tuple(sorted(goal_disj[0][1]))
        else:
            g = len(facts)
            facts.append("(__goal_reached)")
            atoms.append(("__goal_reached", ()))
            for n, (pos, neg) in enumerate(goal_disj):
                op = Operator(GOAL_OPERATOR, (str(n),), tuple(sorted(pos)), tuple(sorted(neg)), (g,), (), 0.0, True)
                ops[(op.name, op.args, op.pre, op.pre_neg, op.add, op.delete, op.conditional)] = op
            goal_pos = (g,)
        init = frozenset(fid[k] for k in init_keys if k in fid)
        operators = tuple(sorted(ops.values(), key=lambda o: (o.name, o.args, o.pre, o.pre_neg, o.add, o.delete, o.conditional)))
        derived_ids = {a.head for a in axioms.values()}
        init = frozenset(i for i in init if i not in derived_ids)
        return Task(
            self.problem.name,
            tuple(facts),
            operators,
            init,
            goal_pos,
            goal_neg,
            unit_cost=not self.metric,
            unsolvable=unsolvable,
            warnings=tuple(self.warnings),
            atoms=tuple(atoms),
            static=static,
            axioms=tuple(sorted(axioms.values(), key=lambda a: (a.layer, a.head, a.pre, a.pre_neg))),
        )

    def _cost(self, s: _Schema, b: dict) -> float:
        if not self.metric:
            return 1.0
        if s.cost is None:
            return 0.0
        if isinstance(s.cost, FunctionTerm):
            k = (s.cost.name, tuple(b.get(a, a) for a in s.cost.args))
            if k not in self.numeric:
                raise InputError([Problem(self.problem.source, f"expected a value for ({k[0]}{''.join(' ' + a for a in k[1])}) in :init, found none (needed by action '{s.name}')")], self.problem.source)
            return float(self.numeric[k])
        return float(s.cost)


def _unify(lit: Atom, args: tuple, b: dict) -> dict | None:
    nb = None
    for a, v in zip(lit.args, args):
        if a.startswith("?"):
            cur = b.get(a) if nb is None else nb.get(a)
            if cur is None:
                if nb is None:
                    nb = dict(b)
                nb[a] = v
            elif cur != v:
                return None
        elif a != v:
            return None
    return b if nb is None else nb


def _dnf(g) -> list[tuple[frozenset, frozenset]]:
    """Disjunctive normal form of a ground formula as (positive, negative) id sets."""
    if g is True:
        return [(frozenset(), frozenset())]
    if g is False:
        return []
    kind = g[0]
    if kind == "l":
        return [(frozenset((g[1],)), frozenset())] if g[2] else [(frozenset(), frozenset((g[1],)))]
    if kind == "or":
        out = []
        for p in g[1]:
            out.extend(_dnf(p))
        return _minimise(out)
    # and
    acc = [(frozenset(), frozenset())]
    lits_pos, lits_neg, complex_parts = set(), set(), []
    for p in g[1]:
        if p[0] == "l":
            (lits_pos if p[2] else lits_neg).add(p[1])
        else:
            complex_parts.append(p)
    if lits_pos & lits_neg:
        return []
    acc = [(frozenset(lits_pos), frozenset(lits_neg))]
    for p in complex_parts:
        nxt = []
        for pos2, neg2 in _dnf(p):
            for pos, neg in acc:
                np_, nn = pos | pos2, neg | neg2
                if not (np_ & nn):
                    nxt.append((np_, nn))
        acc = _minimise(nxt)
        if len(acc) > MAX_DISJUNCTS:
            raise GroundingError(f"a precondition expands to more than {MAX_DISJUNCTS} disjuncts")
        if not acc:
            return []
    return acc


def _minimise(ds):
    ds = sorted(set(ds), key=lambda d: (len(d[0]) + len(d[1]), sorted(d[0]), sorted(d[1])))
    out = []
    for d in ds:
        if not any(o[0] <= d[0] and o[1] <= d[1] for o in out):
            out.append(d)
    return out


def _conditional(pos, neg, adds: set, dels: set, conditional: list):
    """Unconditional adds and deletes, and the conditional effects of one
    operator with precondition ``pos``/``neg``: effects sharing a condition
    grouped, each condition as one :class:`CondEffect` per disjunct of its DNF,
    condition literals the precondition already fixes dropped, disjuncts the
    precondition contradicts dropped, and an effect whose condition the
    precondition implies made unconditional."""
    add, dele = set(adds), set(dels)
    groups: dict = {}
    for cond, i, is_add in conditional:
        g = groups.setdefault(repr(cond), [cond, set(), set()])
        g[1 if is_add else 2].add(i)
    found: dict = {}
    for cond, gadd, gdel in groups.values():
        for cp, cn in _dnf(cond):
            if cp & neg or cn & pos:
                continue  # never true when the operator applies
            cp, cn = cp - pos, cn - neg
            if not cp and not cn:
                add |= gadd
                dele |= gdel
                continue
            key = (tuple(sorted(cp)), tuple(sorted(cn)))
            cur = found.setdefault(key, [set(), set()])
            cur[0] |= gadd
            cur[1] |= gdel
    dele -= add
    out = []
    for (cp, cn), (a, d) in sorted(found.items()):
        a, d = a - add, d - dele - a  # already unconditional; an add beats a delete
        if a or d:
            out.append(CondEffect(cp, cn, tuple(sorted(a)), tuple(sorted(d))))
    return add, dele, tuple(out)


def _polarities(f, positive: bool, out: list) -> None:
    """(predicate, positive) of every atom of an NNF formula."""
    if isinstance(f, Atom):
        out.append((f.predicate, positive))
    elif isinstance(f, Not):
        _polarities(f.part, not positive, out)
    elif isinstance(f, (And, Or)):
        for p in f.parts:
            _polarities(p, positive, out)
    elif isinstance(f, (Exists, Forall)):
        _polarities(f.part, positive, out)


def _stratify(domain: Domain) -> dict[str, int]:
    """Layer of each derived predicate: at least that of every derived predicate
    its rules read, above that of every one they read negated. A located
    InputError when the rules read a predicate negated through itself."""
    derived = {d.name for d in domain.derived}
    deps: dict[str, list] = {p: [] for p in derived}
    where: dict[str, str] = {}
    for d in domain.derived:
        where.setdefault(d.name, d.where)
        lits: list = []
        _polarities(nnf(d.body), True, lits)
        deps[d.name].extend((q, pos) for q, pos in lits if q in derived)
    layer = {p: 0 for p in derived}
    for _ in range(len(derived) + 1):
        changed = False
        for p in sorted(derived):
            for q, pos in deps[p]:
                need = layer[q] + (0 if pos else 1)
                if layer[p] < need:
                    layer[p] = need
                    changed = True
        if not changed:
            return layer
        if max(layer.values()) > len(derived):
            break
    bad = sorted(p for p in derived if layer[p] >= len(derived))
    name = bad[0] if bad else sorted(derived)[0]
    raise InputError([Problem(where.get(name, domain.source), f"expected stratified derived predicates, found '{name}' depending on its own negation")],
                     domain.source)


def derived_closure(axioms, facts: set[int]) -> set[int]:
    """``facts`` (basic facts of a state) with the derived facts the axioms give, layer by layer."""
    out = set(facts) - {a.head for a in axioms}
    by_layer: dict[int, list] = {}
    for a in axioms:
        by_layer.setdefault(a.layer, []).append(a)
    for k in sorted(by_layer):
        rules = by_layer[k]
        changed = True
        while changed:
            changed = False
            for a in rules:
                if a.head not in out and all(p in out for p in a.pre) and not any(p in out for p in a.pre_neg):
                    out.add(a.head)
                    changed = True
    return out


def ground(domain: Domain, problem: PddlProblem, *, extra_init: Iterable = (), deadline: Deadline = NO_DEADLINE) -> Task:
    """Ground ``problem`` of ``domain`` (plus ``extra_init`` facts) to a :class:`Task`;
    :class:`~robarch.deadline.TimeLimitReached` once ``deadline`` passes."""
    return Grounder(domain, problem).ground(extra_init, deadline=deadline)
