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
        for o in tuple(domain.constants) + tuple(problem.objects):
            if o.name in self.objects:
                continue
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

    def of_types(self, types):
        out = []
        for t in types:
            for o in self.type_objects.get(t, []):
                if o not in out:
                    out.append(o)
        return out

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
        if isinstance(f, (Exists, Forall)):
            quant = all if isinstance(f, Forall) else any
            pools = [self.of_types(v.types) for v in f.variables]
            names = [v.name for v in f.variables]
            return quant(self.holds(f.part, {**b, **dict(zip(names, combo))}, state) for combo in itertools.product(*pools))
        raise TypeError(f)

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
    state = w.close({(a.predicate, a.args) for a in problem.init})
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
            if v not in w.of_types(p.types):
                return ValidationResult(False, i, a, f"expected an object of type {' or '.join(p.types)} for {p.name}, found '{v}'")
            b[p.name] = v
        if not w.holds(act.precondition, b, state):
            for c in _conjuncts(act.precondition):
                if not w.holds(c, b, state):
                    return ValidationResult(False, i, a, f"precondition {_ground_text(c, b)} does not hold")
        adds, dels, costs = set(), set(), []
        w.effects(act.effect, b, state, adds, dels, costs)
        state = w.close((state - dels) | adds)
        total += (sum(costs) if costs else 0.0) if metric else 1.0
    if not w.holds(problem.goal, {}, state):
        unmet = tuple(_ground_text(c, {}) for c in _conjuncts(problem.goal) if not w.holds(c, {}, state))
        return ValidationResult(False, None, None, "goal not reached: " + " ".join(unmet), unmet, total)
    return ValidationResult(True, cost=total)
