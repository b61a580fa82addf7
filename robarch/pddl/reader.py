"""PDDL reader: domains, problems and PDDLStream stream files.

Reads the usual third-party styles as well as robarch's generated files:
any case, comments, odd whitespace, typed or untyped lists, ``either``,
constants, features used without being declared (a warning), a problem whose
``(:domain ...)`` differs from the domain's name (a warning). Every error
names ``file:line:col``, what was expected and what was found, and the stack
of constructs being read ("in action 'pick'").
"""

from __future__ import annotations

from pathlib import Path

from robarch.errors import InputError, Problem
from robarch.pddl.ast import (
    OBJECT,
    TRUE,
    ActionDef,
    AddEffect,
    And,
    AndEffect,
    Atom,
    DelEffect,
    DerivedDef,
    Domain,
    Effect,
    Exists,
    Forall,
    ForallEffect,
    Formula,
    FunctionTerm,
    Imply,
    Increase,
    Not,
    NumericFact,
    Or,
    PddlProblem,
    PredicateDef,
    StreamDef,
    StreamFile,
    TypedName,
    TypeDef,
    When,
)
from robarch.pddl.sexpr import Node, parse_sexprs

#: requirements the reader and grounder implement
SUPPORTED_REQUIREMENTS = frozenset(
    {
        ":strips",
        ":typing",
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":equality",
        ":existential-preconditions",
        ":universal-preconditions",
        ":quantified-preconditions",
        ":conditional-effects",
        ":action-costs",
        ":adl",
        ":derived-predicates",
    }
)
#: requirements accepted with a warning: only ``total-cost`` is supported of them
PARTIAL_REQUIREMENTS = frozenset({":fluents", ":numeric-fluents", ":object-fluents"})
#: requirements that name features robarch does not implement
UNSUPPORTED_REQUIREMENTS = frozenset(
    {
        ":durative-actions",
        ":duration-inequalities",
        ":continuous-effects",
        ":timed-initial-literals",
        ":preferences",
        ":constraints",
        ":time",
    }
)
_IMPLIED = {
    ":adl": (
        ":strips",
        ":typing",
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":equality",
        ":existential-preconditions",
        ":universal-preconditions",
        ":conditional-effects",
    ),
    ":quantified-preconditions": (":existential-preconditions", ":universal-preconditions"),
    ":fluents": (":action-costs",),
    ":numeric-fluents": (":action-costs",),
}
#: feature -> requirement that declares it
_FEATURE = {
    "not": ":negative-preconditions",
    "or": ":disjunctive-preconditions",
    "imply": ":disjunctive-preconditions",
    "exists": ":existential-preconditions",
    "forall": ":universal-preconditions",
    "=": ":equality",
    "when": ":conditional-effects",
    "forall-effect": ":conditional-effects",
    "increase": ":action-costs",
    "typing": ":typing",
}


class _Reader:
    """Shared state of one file being read: problems found, features used."""

    def __init__(self, source: str):
        self.source = source
        self.errors: list[Problem] = []
        self.warnings: list[Problem] = []
        self.used: dict[str, str] = {}  # feature -> where first used
        self.context: list[str] = []

    # -- reporting
    def fail(self, node: Node | None, expected: str, found: str | None = None) -> None:
        where = node.where if node is not None else f"{self.source}:1:1"
        found = found if found is not None else (node.describe() if node is not None else "nothing")
        msg = f"expected {expected}, found {found}"
        if self.context:
            msg += " (" + ", ".join(reversed(self.context)) + ")"
        raise InputError([*self.errors, Problem(where, msg)], self.source)

    def error(self, node: Node, message: str) -> None:
        if self.context:
            message += " (" + ", ".join(reversed(self.context)) + ")"
        self.errors.append(Problem(node.where, message))

    def use(self, feature: str, node: Node) -> None:
        self.used.setdefault(feature, node.where)

    # -- small syntax helpers
    def symbol(self, node: Node, expected: str) -> str:
        if node.items is not None:
            self.fail(node, expected)
        return node.text

    def lst(self, node: Node, expected: str) -> list[Node]:
        if node.items is None:
            self.fail(node, expected)
        return node.items

    def head(self, node: Node) -> str | None:
        if node.items and node.items[0].items is None:
            return node.items[0].text
        return None

    def typed_list(self, nodes: list[Node], *, variables: bool, what: str) -> list[tuple[TypedName, Node]]:
        """``a b - t c - (either t1 t2) d`` → names with types (``object`` when untyped)."""
        out: list[tuple[TypedName, Node]] = []
        pending: list[Node] = []
        i = 0
        while i < len(nodes):
            node = nodes[i]
            if node.items is None and node.text == "-":
                if i + 1 >= len(nodes):
                    self.fail(node, f"a type after '-' in the {what}", "the end of the list")
                if not pending:
                    self.fail(node, f"a name before '-' in the {what}", "'-'")
                tnode = nodes[i + 1]
                types = self.type_spec(tnode)
                self.use("typing", node)
                out.extend((TypedName(p.text, types), p) for p in pending)
                pending = []
                i += 2
                continue
            name = self.symbol(node, f"a {'variable' if variables else 'name'} in the {what}")
            if variables and not name.startswith("?"):
                self.fail(node, f"a variable starting with '?' in the {what}")
            if not variables and name.startswith("?"):
                self.fail(node, f"a name (not a variable) in the {what}")
            pending.append(node)
            i += 1
        out.extend((TypedName(p.text, (OBJECT,)), p) for p in pending)
        return out

    def type_spec(self, node: Node) -> tuple[str, ...]:
        if node.items is None:
            return (node.text,)
        if self.head(node) != "either" or len(node.items) < 2:
            self.fail(node, "a type name or '(either type ...)'")
        return tuple(self.symbol(n, "a type name in 'either'") for n in node.items[1:])


# ======================================================================= formulas


class _Scope:
    """What a formula may refer to: predicates (name → arity), variables, constants."""

    def __init__(self, predicates: dict[str, int] | None, variables: set[str], objects: set[str] | None):
        self.predicates = predicates
        self.variables = variables
        self.objects = objects  # None: do not check object names

    def with_vars(self, names) -> "_Scope":
        return _Scope(self.predicates, self.variables | set(names), self.objects)


def _term(r: _Reader, node: Node, scope: _Scope) -> str:
    name = r.symbol(node, "a variable or object name")
    if name.startswith("?"):
        if name not in scope.variables:
            r.error(node, f"expected a declared variable, found '{name}' which is not a parameter or quantified variable")
    elif scope.objects is not None and name not in scope.objects:
        r.error(node, f"expected a declared object or constant, found '{name}'")
    return name


def _atom(r: _Reader, node: Node, scope: _Scope) -> Atom:
    items = node.items
    pred = r.symbol(items[0], "a predicate name")
    args = tuple(_term(r, n, scope) for n in items[1:])
    if pred == "=":
        r.use("=", node)
        if len(args) != 2:
            r.error(node, f"expected 2 arguments to '=', found {len(args)}")
        return Atom("=", args)
    if scope.predicates is None:  # no domain given: accept every predicate
        return Atom(pred, args)
    arity = scope.predicates.get(pred)
    if arity is None:
        r.error(items[0], f"expected a declared predicate, found '{pred}'")
    elif arity != len(args):
        r.error(node, f"expected {arity} argument(s) to '{pred}', found {len(args)}")
    return Atom(pred, args)


def _formula(r: _Reader, node: Node, scope: _Scope) -> Formula:
    if node.items is None:
        r.fail(node, "a formula '(...)'")
    if not node.items:
        return TRUE
    head = r.head(node)
    if head is None:
        r.fail(node.items[0], "a predicate or connective name")
    items = node.items
    if head == "and":
        return And(tuple(_formula(r, n, scope) for n in items[1:]))
    if head == "or":
        r.use("or", node)
        return Or(tuple(_formula(r, n, scope) for n in items[1:]))
    if head == "not":
        if len(items) != 2:
            r.fail(node, "exactly one formula in 'not'", f"{len(items) - 1}")
        part = _formula(r, items[1], scope)
        if not (isinstance(part, Atom) and part.predicate == "="):
            r.use("not", node)
        return Not(part)
    if head == "imply":
        if len(items) != 3:
            r.fail(node, "two formulas in 'imply'", f"{len(items) - 1}")
        r.use("imply", node)
        return Imply(_formula(r, items[1], scope), _formula(r, items[2], scope))
    if head in ("exists", "forall"):
        if len(items) != 3:
            r.fail(node, f"'({head} (?vars) formula)'")
        r.use(head, node)
        variables = [t for t, _ in r.typed_list(r.lst(items[1], f"a variable list after '{head}'"), variables=True, what=f"{head} variables")]
        inner = scope.with_vars(v.name for v in variables)
        cls = Exists if head == "exists" else Forall
        return cls(tuple(variables), _formula(r, items[2], inner))
    return _atom(r, node, scope)


def _value(r: _Reader, node: Node, functions: dict[str, int], scope: _Scope) -> float | FunctionTerm:
    if node.items is None:
        try:
            return float(node.text)
        except ValueError:
            r.fail(node, "a number or a function term")
    return _function_term(r, node, functions, scope)


def _function_term(r: _Reader, node: Node, functions: dict[str, int], scope: _Scope) -> FunctionTerm:
    items = r.lst(node, "a function term '(name args)'")
    if not items:
        r.fail(node, "a function term '(name args)'")
    name = r.symbol(items[0], "a function name")
    if functions is not None and name not in functions and name != "total-cost":
        r.error(items[0], f"expected a declared function, found '{name}'")
    return FunctionTerm(name, tuple(_term(r, n, scope) for n in items[1:]))


def _effect(r: _Reader, node: Node, scope: _Scope, functions: dict[str, int]) -> Effect:
    if node.items is None:
        r.fail(node, "an effect '(...)'")
    if not node.items:
        return AndEffect(())
    head = r.head(node)
    items = node.items
    if head == "and":
        return AndEffect(tuple(_effect(r, n, scope, functions) for n in items[1:]))
    if head == "not":
        if len(items) != 2 or items[1].items is None or r.head(items[1]) in ("and", "not", "forall", "when"):
            r.fail(node, "'(not (predicate args))' in an effect")
        return DelEffect(_atom(r, items[1], scope))
    if head == "forall":
        if len(items) != 3:
            r.fail(node, "'(forall (?vars) effect)'")
        r.use("forall-effect", node)
        variables = [t for t, _ in r.typed_list(r.lst(items[1], "a variable list after 'forall'"), variables=True, what="forall variables")]
        return ForallEffect(tuple(variables), _effect(r, items[2], scope.with_vars(v.name for v in variables), functions))
    if head == "when":
        if len(items) != 3:
            r.fail(node, "'(when condition effect)'")
        r.use("when", node)
        return When(_formula(r, items[1], scope), _effect(r, items[2], scope, functions))
    if head == "increase":
        if len(items) != 3:
            r.fail(node, "'(increase (total-cost) value)'")
        r.use("increase", node)
        fn = _function_term(r, items[1], functions, scope)
        if fn.name != "total-cost":
            r.fail(items[1], "'(total-cost)' as the only numeric fluent an effect may change", f"'({fn.name} ...)'")
        return Increase(fn, _value(r, items[2], functions, scope))
    if head in ("decrease", "assign", "scale-up", "scale-down"):
        r.fail(node, "a supported effect (numeric fluents other than total-cost increase are unsupported)")
    if head is None:
        r.fail(node.items[0], "a predicate or effect keyword")
    return AddEffect(_atom(r, node, scope))


# ======================================================================= requirements


def _requirements(r: _Reader, node: Node) -> tuple[str, ...]:
    reqs = []
    unsupported = []
    for item in node.items[1:]:
        name = r.symbol(item, "a requirement such as ':strips'")
        if not name.startswith(":"):
            r.fail(item, "a requirement starting with ':'")
        reqs.append(name)
        if name in UNSUPPORTED_REQUIREMENTS:
            unsupported.append((name, item))
        elif name in PARTIAL_REQUIREMENTS:
            r.warnings.append(Problem(item.where, f"requirement {name}: only '(increase (total-cost) ...)' is supported", "warning"))
        elif name not in SUPPORTED_REQUIREMENTS:
            r.warnings.append(Problem(item.where, f"unknown requirement {name} ignored", "warning"))
    if unsupported:
        names = ", ".join(n for n, _ in unsupported)
        supported = " ".join(sorted(SUPPORTED_REQUIREMENTS))
        raise InputError(
            [Problem(n.where, f"unsupported requirement {name} (requirements not supported here: {names}; supported: {supported})") for name, n in unsupported],
            r.source,
        )
    return tuple(reqs)


def _declared_closure(reqs) -> set[str]:
    out = set()
    todo = list(reqs) or [":strips"]
    while todo:
        q = todo.pop()
        if q in out:
            continue
        out.add(q)
        todo.extend(_IMPLIED.get(q, ()))
    return out


def _warn_undeclared(r: _Reader, reqs) -> None:
    declared = _declared_closure(reqs)
    for feature, where in sorted(r.used.items(), key=lambda kv: kv[1]):
        req = _FEATURE[feature]
        if req not in declared:
            label = {"forall-effect": "forall in an effect", "typing": "typed lists"}.get(feature, f"'{feature}'")
            r.warnings.append(Problem(where, f"{label} used but {req} is not in :requirements", "warning"))


# ======================================================================= domain


def _define(r: _Reader, text: str, kind: str) -> tuple[Node, str, list[Node]]:
    top = parse_sexprs(text, r.source)
    if not top:
        r.fail(None, f"'(define ({kind} NAME) ...)'", "an empty file")
    if len(top) > 1:
        r.fail(top[1], "the end of the file after the first '(define ...)'")
    root = top[0]
    items = r.lst(root, f"'(define ({kind} NAME) ...)'")
    if r.head(root) != "define" or len(items) < 2:
        r.fail(root, f"'(define ({kind} NAME) ...)'")
    decl = items[1]
    if decl.items is None or r.head(decl) != kind or len(decl.items) != 2:
        r.fail(decl, f"'({kind} NAME)'")
    name = r.symbol(decl.items[1], f"a {kind} name")
    return root, name, items[2:]


def _section(r: _Reader, node: Node, what: str) -> str:
    if node.items is None or not node.items or node.items[0].items is not None:
        r.fail(node, f"a {what} section such as '(:requirements ...)'")
    return node.items[0].text


def parse_domain(text: str, source: str = "domain.pddl") -> Domain:
    """Read a PDDL domain; raises InputError with located problems."""
    r = _Reader(source)
    root, name, sections = _define(r, text, "domain")
    reqs: tuple[str, ...] = ()
    types: list[TypeDef] = []
    type_names = {OBJECT}
    constants: list[TypedName] = []
    predicates: list[PredicateDef] = []
    functions: list[PredicateDef] = []
    action_nodes: list[Node] = []
    derived_nodes: list[Node] = []
    seen_sections: dict[str, Node] = {}
    for sec in sections:
        key = _section(r, sec, "domain")
        if key in (":requirements", ":types", ":constants", ":predicates", ":functions"):
            if key in seen_sections:
                r.error(sec, f"expected one {key} section, found a second (first at {seen_sections[key].where})")
            seen_sections[key] = sec
        if key == ":requirements":
            reqs = _requirements(r, sec)
        elif key == ":types":
            for t, node in r.typed_list(sec.items[1:], variables=False, what="type list"):
                if t.name == OBJECT:
                    continue
                types.append(TypeDef(t.name, t.types))
                type_names.add(t.name)
        elif key == ":constants":
            constants.extend(t for t, _ in r.typed_list(sec.items[1:], variables=False, what="constant list"))
        elif key == ":predicates":
            for p in sec.items[1:]:
                items = r.lst(p, "a predicate declaration '(name ?x ...)'")
                if not items:
                    r.fail(p, "a predicate declaration '(name ?x ...)'")
                pname = r.symbol(items[0], "a predicate name")
                params = tuple(t for t, _ in r.typed_list(items[1:], variables=True, what=f"parameters of predicate '{pname}'"))
                if any(q.name == pname for q in predicates):
                    r.error(p, f"expected each predicate declared once, found '{pname}' again")
                predicates.append(PredicateDef(pname, params))
        elif key == ":functions":
            items = sec.items[1:]
            i = 0
            while i < len(items):
                f = items[i]
                if f.items is None and f.text == "-":  # "- number" after a function
                    i += 2
                    continue
                fitems = r.lst(f, "a function declaration '(name ?x ...)'")
                fname = r.symbol(fitems[0], "a function name")
                functions.append(PredicateDef(fname, tuple(t for t, _ in r.typed_list(fitems[1:], variables=True, what=f"parameters of function '{fname}'"))))
                i += 1
        elif key == ":action":
            action_nodes.append(sec)
        elif key == ":derived":
            derived_nodes.append(sec)
        elif key == ":durative-action":
            r.fail(sec, "':action' (durative actions are not supported)", f"'{key}'")
        else:
            r.fail(sec.items[0], "a domain section (:requirements, :types, :constants, :predicates, :functions, :action)", f"'{key}'")

    # types used but not declared
    for t in types:
        for parent in t.parents:
            if parent not in type_names:
                r.warnings.append(Problem(seen_sections[":types"].where, f"type '{parent}' used as a parent but not declared; treated as a subtype of object", "warning"))
                type_names.add(parent)
                types.append(TypeDef(parent, (OBJECT,)))
    pred_arity = {p.name: p.arity for p in predicates}
    # a type name may stand for a unary predicate, as Fast Downward reads it
    scope_preds = {t: 1 for t in type_names} | pred_arity
    fn_arity = {f.name: f.arity for f in functions}
    const_names = {c.name for c in constants}
    for p in predicates:
        for param in p.params:
            for t in param.types:
                if t not in type_names:
                    r.error(seen_sections[":predicates"], f"expected a declared type, found '{t}' in predicate '{p.name}'")
    for c in constants:
        for t in c.types:
            if t not in type_names:
                r.error(seen_sections[":constants"], f"expected a declared type, found '{t}' for constant '{c.name}'")

    actions = []
    for sec in action_nodes:
        actions.append(_action(r, sec, scope_preds, fn_arity, const_names, type_names))
    derived = tuple(_derived(r, sec, scope_preds, {p.name: p for p in predicates}, const_names, type_names) for sec in derived_nodes)
    derived_names = {d.name for d in derived}
    for a in actions:
        for name in sorted(_effect_predicates(a.effect) & derived_names):
            r.errors.append(Problem(a.where, f"expected effects on basic predicates only, found derived predicate '{name}' changed by action '{a.name}'"))
    names = [a.name for a in actions]
    for a in actions:
        if names.count(a.name) > 1:
            r.errors.append(Problem(a.where, f"expected each action defined once, found '{a.name}' {names.count(a.name)} times"))
            break
    _warn_undeclared(r, reqs)
    if r.errors:
        raise InputError([*r.errors, *r.warnings], source)
    return Domain(name, reqs, tuple(types), tuple(constants), tuple(predicates), tuple(functions), tuple(actions), source,
                  tuple(r.warnings), derived)


def _derived(r: _Reader, sec: Node, preds, declared, consts, type_names) -> DerivedDef:
    """``(:derived (name ?x - t ...) formula)``: the predicate must be declared."""
    items = sec.items
    if len(items) != 3:
        r.fail(sec, "'(:derived (predicate ?x ...) formula)'")
    head = r.lst(items[1], "'(predicate ?x ...)' after ':derived'")
    if not head:
        r.fail(items[1], "'(predicate ?x ...)' after ':derived'")
    name = r.symbol(head[0], "a predicate name")
    r.context.append(f"in derived predicate '{name}'")
    typed = r.typed_list(head[1:], variables=True, what="derived predicate parameters")
    params = tuple(t for t, _ in typed)
    pdef = declared.get(name)
    if pdef is None:
        r.error(head[0], f"expected a predicate declared in :predicates, found '{name}'")
    elif pdef.arity != len(params):
        r.error(items[1], f"expected {pdef.arity} parameter(s) of '{name}', found {len(params)}")
    for t, node in typed:
        for ty in t.types:
            if ty not in type_names:
                r.error(node, f"expected a declared type, found '{ty}' for parameter '{t.name}'")
    body = _formula(r, items[2], _Scope(preds, {p.name for p in params}, None))
    r.context.pop()
    for term in _terms_of(body):
        if not term.startswith("?") and term not in consts:
            r.errors.append(Problem(sec.where, f"expected a declared constant, found '{term}' in derived predicate '{name}'"))
    return DerivedDef(name, params, body, sec.where)


def _effect_predicates(e) -> set[str]:
    if isinstance(e, (AddEffect, DelEffect)):
        return {e.atom.predicate}
    if isinstance(e, AndEffect):
        out: set[str] = set()
        for p in e.parts:
            out |= _effect_predicates(p)
        return out
    if isinstance(e, (ForallEffect, When)):
        return _effect_predicates(e.part)
    return set()


def _action(r: _Reader, sec: Node, preds, fns, consts, type_names) -> ActionDef:
    items = sec.items
    if len(items) < 2:
        r.fail(sec, "an action name after ':action'", "nothing")
    name = r.symbol(items[1], "an action name")
    r.context.append(f"in action '{name}'")
    params: tuple[TypedName, ...] = ()
    pre: Formula = TRUE
    eff: Effect = AndEffect(())
    i = 2
    seen = set()
    while i < len(items):
        key = r.symbol(items[i], "':parameters', ':precondition' or ':effect'")
        if key not in (":parameters", ":precondition", ":effect"):
            r.fail(items[i], "':parameters', ':precondition' or ':effect'")
        if key in seen:
            r.error(items[i], f"expected {key} once, found it again")
        seen.add(key)
        if i + 1 >= len(items):
            r.fail(items[i], f"a value after '{key}'", "the end of the action")
        value = items[i + 1]
        if key == ":parameters":
            typed = r.typed_list(r.lst(value, "a parameter list '(?x - type ...)'"), variables=True, what="parameter list")
            params = tuple(t for t, _ in typed)
            for t, node in typed:
                for ty in t.types:
                    if ty not in type_names:
                        r.error(node, f"expected a declared type, found '{ty}' for parameter '{t.name}'")
        elif key == ":precondition":
            pre = _formula(r, value, _Scope(preds, {p.name for p in params}, None))
        else:
            eff = _effect(r, value, _Scope(preds, {p.name for p in params}, None), fns)
        i += 2
    # constants referenced must exist
    r.context.pop()
    for term in _terms_of(pre) | _terms_of_effect(eff):
        if not term.startswith("?") and term not in consts:
            r.errors.append(Problem(sec.where, f"expected a declared constant, found '{term}' in action '{name}'"))
    return ActionDef(name, params, pre, eff, sec.where)


def _terms_of(f) -> set[str]:
    if isinstance(f, Atom):
        return set(f.args)
    if isinstance(f, Not):
        return _terms_of(f.part)
    if isinstance(f, (And, Or)):
        out = set()
        for p in f.parts:
            out |= _terms_of(p)
        return out
    if isinstance(f, Imply):
        return _terms_of(f.condition) | _terms_of(f.consequence)
    return _terms_of(f.part) - {v.name for v in f.variables}


def _terms_of_effect(e) -> set[str]:
    if isinstance(e, (AddEffect, DelEffect)):
        return set(e.atom.args)
    if isinstance(e, AndEffect):
        out = set()
        for p in e.parts:
            out |= _terms_of_effect(p)
        return out
    if isinstance(e, ForallEffect):
        return _terms_of_effect(e.part) - {v.name for v in e.variables}
    if isinstance(e, When):
        return _terms_of(e.condition) | _terms_of_effect(e.part)
    if isinstance(e, Increase):
        out = set(e.function.args)
        if isinstance(e.value, FunctionTerm):
            out |= set(e.value.args)
        return out
    return set()


# ======================================================================= problem


def parse_problem(text: str, source: str = "problem.pddl", *, domain: Domain | None = None) -> PddlProblem:
    """Read a PDDL problem. With ``domain``, names are checked against it
    (unknown predicates and objects are located errors; a different
    ``(:domain ...)`` name is a warning)."""
    r = _Reader(source)
    root, name, sections = _define(r, text, "problem")
    domain_name = ""
    reqs: tuple[str, ...] = ()
    objects: list[TypedName] = []
    init: list[Atom] = []
    numeric: list[NumericFact] = []
    goal: Formula | None = None
    metric = None
    init_nodes: list[Node] = []
    goal_node: Node | None = None
    for sec in sections:
        key = _section(r, sec, "problem")
        if key == ":domain":
            if len(sec.items) != 2:
                r.fail(sec, "'(:domain NAME)'")
            domain_name = r.symbol(sec.items[1], "a domain name")
            if domain is not None and domain_name != domain.name:
                r.warnings.append(
                    Problem(sec.items[1].where, f"problem names domain '{domain_name}' but the domain file defines '{domain.name}'; using it anyway", "warning")
                )
        elif key == ":requirements":
            reqs = _requirements(r, sec)
        elif key == ":objects":
            objects.extend(t for t, _ in r.typed_list(sec.items[1:], variables=False, what="object list"))
        elif key == ":init":
            init_nodes = sec.items[1:]
        elif key == ":goal":
            if len(sec.items) != 2:
                r.fail(sec, "'(:goal FORMULA)'")
            goal_node = sec.items[1]
        elif key == ":metric":
            if len(sec.items) != 3:
                r.fail(sec, "'(:metric minimize (total-cost))'")
            direction = r.symbol(sec.items[1], "'minimize'")
            if direction != "minimize":
                r.fail(sec.items[1], "'minimize'")
            metric = (direction, _function_term(r, sec.items[2], {"total-cost": 0}, _Scope({}, set(), None)))
        else:
            r.fail(sec.items[0], "a problem section (:domain, :requirements, :objects, :init, :goal, :metric)", f"'{key}'")
    if goal_node is None:
        r.fail(root, "a '(:goal ...)' section", "none")

    preds: dict[str, int] | None = None
    object_names = {o.name for o in objects}
    if domain is not None:
        preds = {t: 1 for t in domain.type_predicates} | {p.name: p.arity for p in domain.predicates}
        object_names |= {c.name for c in domain.constants}
        type_names = {OBJECT} | {t.name for t in domain.types}
        for o in objects:
            for t in o.types:
                if t not in type_names:
                    r.error(sec, f"expected a declared type, found '{t}' for object '{o.name}'")
    scope = _Scope(preds, set(), object_names)
    fns = {f.name: f.arity for f in domain.functions} if domain is not None else None
    for node in init_nodes:
        items = r.lst(node, "an initial fact '(predicate args)'")
        if not items:
            r.fail(node, "an initial fact '(predicate args)'")
        head = r.head(node)
        if head == "=":
            if len(items) != 3:
                r.fail(node, "'(= (function args) number)'")
            fn = _function_term(r, items[1], fns, scope)
            val = _value(r, items[2], fns, scope)
            if not isinstance(val, float):
                r.fail(items[2], "a number")
            numeric.append(NumericFact(fn, val))
        elif head == "not":
            continue  # closed world: negative initial facts are redundant
        else:
            init.append(_atom(r, node, scope))
    goal = _formula(r, goal_node, scope)
    _warn_undeclared(r, reqs or (domain.requirements if domain is not None else ()))
    if r.errors:
        raise InputError([*r.errors, *r.warnings], source)
    return PddlProblem(name, domain_name, reqs, tuple(objects), tuple(init), tuple(numeric), goal, metric, source, tuple(r.warnings))


# ======================================================================= streams


def parse_stream_file(text: str, source: str = "stream.pddl", *, domain: Domain | None = None) -> StreamFile:
    """Read a PDDLStream stream file: ``(define (stream NAME) (:stream ...) ...)``.

    Each stream has ``:inputs``, ``:domain`` (facts the inputs satisfy),
    ``:outputs`` and ``:certified``. With ``domain`` the predicates used are
    checked against it; otherwise any predicate is accepted.
    """
    r = _Reader(source)
    root, name, sections = _define(r, text, "stream")
    preds = {p.name: p.arity for p in domain.predicates} if domain is not None else None
    streams = []
    for sec in sections:
        key = _section(r, sec, "stream")
        if key not in (":stream", ":function", ":predicate", ":rule"):
            r.fail(sec.items[0], "':stream'", f"'{key}'")
        if key != ":stream":
            r.warnings.append(Problem(sec.where, f"{key} declarations are ignored", "warning"))
            continue
        items = sec.items
        if len(items) < 2:
            r.fail(sec, "a stream name after ':stream'", "nothing")
        sname = r.symbol(items[1], "a stream name")
        r.context.append(f"in stream '{sname}'")
        fields: dict[str, Node] = {}
        i = 2
        while i < len(items):
            k = r.symbol(items[i], "':inputs', ':domain', ':outputs' or ':certified'")
            if k not in (":inputs", ":domain", ":outputs", ":certified", ":fluents"):
                r.fail(items[i], "':inputs', ':domain', ':outputs' or ':certified'")
            if i + 1 >= len(items):
                r.fail(items[i], f"a value after '{k}'", "the end of the stream")
            fields[k] = items[i + 1]
            i += 2
        inputs = tuple(t for t, _ in r.typed_list(r.lst(fields[":inputs"], "a variable list"), variables=True, what="stream inputs")) if ":inputs" in fields else ()
        outputs = tuple(t for t, _ in r.typed_list(r.lst(fields[":outputs"], "a variable list"), variables=True, what="stream outputs")) if ":outputs" in fields else ()
        in_scope = _Scope(preds, {v.name for v in inputs}, None)
        all_scope = in_scope.with_vars(v.name for v in outputs)
        dom = _formula(r, fields[":domain"], in_scope) if ":domain" in fields else TRUE
        cert = _formula(r, fields[":certified"], all_scope) if ":certified" in fields else TRUE
        r.context.pop()
        streams.append(StreamDef(sname, inputs, dom, outputs, cert, sec.where))
    if r.errors:
        raise InputError([*r.errors, *r.warnings], source)
    return StreamFile(name, tuple(streams), source, tuple(r.warnings))


# ======================================================================= files


def _read(path) -> tuple[str, str]:
    p = Path(path)
    try:
        return p.read_text(encoding="utf-8"), str(path)
    except OSError as exc:
        raise InputError([Problem(str(path), f"expected a readable PDDL file, found {exc.strerror or exc}")], str(path)) from None
    except UnicodeDecodeError as exc:
        raise InputError([Problem(str(path), f"expected UTF-8 text, found undecodable bytes at offset {exc.start}")], str(path)) from None


def parse_domain_file(path) -> Domain:
    text, source = _read(path)
    return parse_domain(text, source)


def parse_problem_file(path, *, domain: Domain | None = None) -> PddlProblem:
    text, source = _read(path)
    return parse_problem(text, source, domain=domain)


def parse_stream_path(path, *, domain: Domain | None = None) -> StreamFile:
    text, source = _read(path)
    return parse_stream_file(text, source, domain=domain)
