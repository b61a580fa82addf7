"""Plan validation: replay a plan and report the first failing step precisely.

Two replays share one result type. On a grounded :class:`Task` the plan's
actions are matched to ground operators by name and arguments. On a
``(domain, problem)`` pair the lifted definitions are evaluated directly,
with full first-order semantics (quantifiers over the objects of their
types, conditional effects, type names as unary predicates, derived
predicates by a stratified fixpoint of their rules after every step),
independently of the grounder: that is the check every returned plan goes
through in the tests. On a Task, conditional effects are read in the state
before the step and the axioms give the derived facts after it.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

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
    Imply,
    Increase,
    Not,
    Or,
    PddlProblem,
    When,
)
from robarch.pddl.ground import Task, derived_closure
from robarch.pddl.normalize import substitute
from robarch.plans import Action, Plan


@dataclass(frozen=True, slots=True)
class ValidationResult:
    """Outcome of replaying a plan: valid, or the first failing step and why."""

    valid: bool
    #: 0-based index of the first failing step, or None (plan valid, or only the goal unmet)
    step: int | None = None
    action: Action | None = None
    #: one line: which precondition failed, or which goal facts are unmet
    message: str = ""
    unmet_goals: tuple[str, ...] = ()
    cost: float = 0.0

    def __str__(self) -> str:
        if self.valid:
            return f"plan valid (cost {self.cost:g})"
        if self.step is not None:
            return f"step {self.step + 1} {self.action}: {self.message}"
        return self.message


def validate_plan(task_or_domain_problem, plan: Plan) -> ValidationResult:
    """Replay ``plan`` on a Task or a (Domain, PddlProblem) pair."""
    if isinstance(task_or_domain_problem, Task):
        return _validate_task(task_or_domain_problem, plan)
    domain, problem = task_or_domain_problem
    return _validate_lifted(domain, problem, plan)


# ------------------------------------------------------------------ ground


def _validate_task(task: Task, plan: Plan) -> ValidationResult:
    by_name: dict[tuple, list] = {}
    for op in task.operators:
        if not op.artificial:
            by_name.setdefault((op.name, op.args), []).append(op)
    axioms = task.axioms
    state = derived_closure(axioms, set(task.init)) if axioms else set(task.init)
    cost = 0.0
    for i, a in enumerate(plan.actions):
        cands = by_name.get((a.name, tuple(a.args)))
        if not cands:
            return ValidationResult(False, i, a, "no such ground action: unknown name or arguments, or its preconditions can never hold")
        chosen = None
        first_fail = None
        for op in cands:
            miss = [p for p in op.pre if p not in state]
            bad = [p for p in op.pre_neg if p in state]
            if not miss and not bad:
                chosen = op
                break
            if first_fail is None:
                first_fail = (miss, bad)
        if chosen is None:
            miss, bad = first_fail
            if miss:
                msg = f"precondition {task.facts[miss[0]]} does not hold"
            else:
                msg = f"precondition (not {task.facts[bad[0]]}) does not hold"
            return ValidationResult(False, i, a, msg)
        if chosen.conditional:
            fired = [e for e in chosen.conditional if all(p in state for p in e.pre) and not any(p in state for p in e.pre_neg)]
            for e in fired:
                state.difference_update(e.delete)
            state.difference_update(chosen.delete)
            for e in fired:
                state.update(e.add)
        else:
            state.difference_update(chosen.delete)
        state.update(chosen.add)
        if axioms:
            state = derived_closure(axioms, state)
        cost += chosen.cost
    goal_ok = [g for g in task.goal if g not in state]
    goal_bad = [g for g in task.goal_neg if g in state]
    if task.unsolvable:
        return ValidationResult(False, None, None, "the goal can never be reached", (), cost)
    if goal_ok or goal_bad:
        unmet = tuple(task.facts[g] for g in goal_ok) + tuple(f"(not {task.facts[g]})" for g in goal_bad)
        if any(f == "(__goal_reached)" for f in unmet):
            # a disjunctive goal: check its disjuncts directly
            for op in task.operators:
                if op.artificial and all(p in state for p in op.pre) and not any(p in state for p in op.pre_neg):
                    return ValidationResult(True, cost=cost)
            return ValidationResult(False, None, None, "goal not reached: none of the goal's disjuncts holds", unmet, cost)
        return ValidationResult(False, None, None, "goal not reached: " + " ".join(unmet), unmet, cost)
    return ValidationResult(True, cost=cost)


# ------------------------------------------------------------------ lifted


class _World:
    def __init__(self, domain: Domain, problem: PddlProblem):
        parents = {t.name: t.parents for t in domain.types}

        def anc(t, depth=0):
            out = {t, OBJECT}
            if depth < 64:
                for p in parents.get(t, ()):
                    out |= anc(p, depth + 1)
            return out

        self.type_objects: dict[str, list[str]] = {}
        self.objects = []
        seen: set[str] = set()
        for o in tuple(domain.constants) + tuple(problem.objects):
            if o.name in seen:
                continue
            seen.add(o.name)
            self.objects.append(o.name)
            tys = set()
            for t in o.types:
                tys |= anc(t)
            for t in tys:
                self.type_objects.setdefault(t, []).append(o.name)
        self.type_objects[OBJECT] = list(self.objects)
        self.type_predicates = domain.type_predicates
        self.type_sets = {t: frozenset(v) for t, v in self.type_objects.items()}
        self.derived = domain.derived
        self.derived_names = {d.name for d in domain.derived}
        self.layers = _layers(domain) if domain.derived else {}
        self.numeric = {(n.function.name, n.function.args): n.value for n in problem.numeric_init}
        self._pools: dict[tuple[str, ...], tuple[tuple[str, ...], frozenset[str]]] = {}

    def _pool(self, types) -> tuple[tuple[str, ...], frozenset[str]]:
        key = tuple(types)
        got = self._pools.get(key)
        if got is None:
            out: dict[str, None] = {}
            for t in key:
                out.update(dict.fromkeys(self.type_objects.get(t, ())))
            got = self._pools[key] = (tuple(out), frozenset(out))
        return got

    def of_types(self, types) -> tuple[str, ...]:
        """The objects of any of ``types``, in declaration order (cached)."""
        return self._pool(types)[0]

    def is_of_types(self, obj: str, types) -> bool:
        return obj in self._pool(types)[1]

    def holds(self, f, b, state) -> bool:
        if isinstance(f, Atom):
            args = tuple(b.get(a, a) for a in f.args)
            if f.predicate == "=":
                return args[0] == args[1]
            if (f.predicate, args) in state:
                return True
            return f.predicate in self.type_predicates and len(args) == 1 and args[0] in self.type_sets.get(f.predicate, ())
        if isinstance(f, Not):
            return not self.holds(f.part, b, state)
        if isinstance(f, And):
            return all(self.holds(p, b, state) for p in f.parts)
        if isinstance(f, Or):
            return any(self.holds(p, b, state) for p in f.parts)
        if isinstance(f, Imply):
            return not self.holds(f.condition, b, state) or self.holds(f.consequence, b, state)
        if isinstance(f, Exists):
            return self._exists(f.variables, _conjuncts(f.part), b, state)
        if isinstance(f, Forall):
            return not self._exists(f.variables, _negated_conjuncts(f.part), b, state)
        raise TypeError(f)

    def _exists(self, variables, conjuncts, b, state) -> bool:
        """Some binding of ``variables`` (over their types) makes every conjunct hold.

        Where the state is a :class:`_State` and a conjunct is a positive atom over a
        quantified variable, the bindings come from the state's atoms of that predicate
        (each must also match the bound arguments and the variables' types), not from
        the product of the variables' object pools: a quantifier over pairs of
        elements costs the atoms that can satisfy it, not elements squared."""
        names = [v.name for v in variables]
        qset = set(names)
        index = getattr(state, "by_predicate", None)
        gen = None
        if index is not None:
            for k, c in enumerate(conjuncts):
                if (isinstance(c, Atom) and c.predicate != "=" and c.predicate not in self.type_predicates
                        and any(a in qset for a in c.args)):
                    gen = k
                    break
        if gen is None:
            pools = [self.of_types(v.types) for v in variables]
            return any(all(self.holds(c, nb, state) for c in conjuncts)
                       for nb in ({**b, **dict(zip(names, combo))} for combo in itertools.product(*pools)))
        atom = conjuncts[gen]
        rest = conjuncts[:gen] + conjuncts[gen + 1:]
        types = {v.name: v.types for v in variables}
        fixed = [(i, b.get(a, a)) for i, a in enumerate(atom.args) if a not in qset]
        free = [(i, a) for i, a in enumerate(atom.args) if a in qset]
        others = [v for v in variables if v.name not in {a for _, a in free}]
        other_pools = [self.of_types(v.types) for v in others]
        other_names = [v.name for v in others]
        n = len(atom.args)
        for args in index.get(atom.predicate, ()):
            if len(args) != n or any(args[i] != v for i, v in fixed):
                continue
            nb = dict(b)
            for name in qset:
                nb.pop(name, None)
            ok = True
            for i, a in free:
                v = args[i]
                if a in nb:
                    if nb[a] != v:
                        ok = False
                        break
                elif self.is_of_types(v, types[a]):
                    nb[a] = v
                else:
                    ok = False
                    break
            if not ok:
                continue
            for combo in itertools.product(*other_pools):
                full = {**nb, **dict(zip(other_names, combo))} if other_names else nb
                if all(self.holds(c, full, state) for c in rest):
                    return True
        return False

    def close(self, state: set) -> set:
        """``state`` with its derived atoms recomputed: each layer of rules to a fixpoint."""
        if not self.derived:
            return state
        out = {a for a in state if a[0] not in self.derived_names}
        for layer in sorted(set(self.layers.values())):
            rules = [d for d in self.derived if self.layers[d.name] == layer]
            changed = True
            while changed:
                changed = False
                for d in rules:
                    names = [p.name for p in d.params]
                    for combo in itertools.product(*(self.of_types(p.types) for p in d.params)):
                        atom = (d.name, combo)
                        if atom not in out and self.holds(d.body, dict(zip(names, combo)), out):
                            out.add(atom)
                            changed = True
        return out

    def effects(self, e, b, state, adds, dels, costs):
        if isinstance(e, AddEffect):
            adds.add((e.atom.predicate, tuple(b.get(a, a) for a in e.atom.args)))
        elif isinstance(e, DelEffect):
            dels.add((e.atom.predicate, tuple(b.get(a, a) for a in e.atom.args)))
        elif isinstance(e, AndEffect):
            for p in e.parts:
                self.effects(p, b, state, adds, dels, costs)
        elif isinstance(e, ForallEffect):
            pools = [self.of_types(v.types) for v in e.variables]
            names = [v.name for v in e.variables]
            for combo in itertools.product(*pools):
                self.effects(e.part, {**b, **dict(zip(names, combo))}, state, adds, dels, costs)
        elif isinstance(e, When):
            if self.holds(e.condition, b, state):
                self.effects(e.part, b, state, adds, dels, costs)
        elif isinstance(e, Increase):
            v = e.value
            if isinstance(v, FunctionTerm):
                v = self.numeric.get((v.name, tuple(b.get(a, a) for a in v.args)), 0.0)
            costs.append(float(v))


class _State:
    """A lifted replay's state: the set of true atoms and the same atoms by predicate."""

    __slots__ = ("facts", "by_predicate")

    def __init__(self, facts: set):
        self.facts = facts
        self.by_predicate: dict[str, set[tuple]] = {}
        for pred, args in facts:
            self.by_predicate.setdefault(pred, set()).add(args)

    def __contains__(self, atom) -> bool:
        return atom in self.facts

    def __iter__(self):
        return iter(self.facts)

    def __len__(self) -> int:
        return len(self.facts)

    def apply(self, adds: set, dels: set) -> None:
        """``(state - dels) | adds`` in place."""
        for atom in dels:
            if atom in self.facts:
                self.facts.discard(atom)
                self.by_predicate[atom[0]].discard(atom[1])
        for atom in adds:
            if atom not in self.facts:
                self.facts.add(atom)
                self.by_predicate.setdefault(atom[0], set()).add(atom[1])


def _negated_conjuncts(f):
    """Conjuncts whose conjunction is ``(not f)`` (pushed through imply, or, not)."""
    if isinstance(f, Imply):
        return _conjuncts(f.condition) + [Not(f.consequence)]
    if isinstance(f, Or):
        out = []
        for p in f.parts:
            out.extend(_negated_conjuncts(p))
        return out
    if isinstance(f, Not):
        return _conjuncts(f.part)
    return [Not(f)]


def _ground_text(f, b) -> str:
    from robarch.pddl.writer import write_formula  # only for messages about failures

    return write_formula(substitute(f, b))


def _conjuncts(f):
    if isinstance(f, And):
        out = []
        for p in f.parts:
            out.extend(_conjuncts(p))
        return out
    return [f]


def _layers(domain: Domain) -> dict[str, int]:
    from robarch.pddl.ground import _stratify

    return _stratify(domain)


def _validate_lifted(domain: Domain, problem: PddlProblem, plan: Plan) -> ValidationResult:
    w = _World(domain, problem)
    state = _State(w.close({(a.predicate, a.args) for a in problem.init}))
    actions = {a.name: a for a in domain.actions}
    metric = problem.metric is not None
    total = 0.0
    for i, a in enumerate(plan.actions):
        act = actions.get(a.name)
        if act is None:
            return ValidationResult(False, i, a, f"expected an action of domain '{domain.name}', found '{a.name}'")
        if len(a.args) != len(act.parameters):
            return ValidationResult(False, i, a, f"expected {len(act.parameters)} argument(s), found {len(a.args)}")
        b = {}
        for p, v in zip(act.parameters, a.args):
            if not w.is_of_types(v, p.types):
                return ValidationResult(False, i, a, f"expected an object of type {' or '.join(p.types)} for {p.name}, found '{v}'")
            b[p.name] = v
        if not w.holds(act.precondition, b, state):
            for c in _conjuncts(act.precondition):
                if not w.holds(c, b, state):
                    return ValidationResult(False, i, a, f"precondition {_ground_text(c, b)} does not hold")
        adds, dels, costs = set(), set(), []
        w.effects(act.effect, b, state, adds, dels, costs)
        if w.derived:
            state = _State(w.close((state.facts - dels) | adds))
        else:
            state.apply(adds, dels)
        total += (sum(costs) if costs else 0.0) if metric else 1.0
    if not w.holds(problem.goal, {}, state):
        unmet = tuple(_ground_text(c, {}) for c in _conjuncts(problem.goal) if not w.holds(c, {}, state))
        return ValidationResult(False, None, None, "goal not reached: " + " ".join(unmet), unmet, total)
    return ValidationResult(True, cost=total)
