"""Normalisation of formulas before grounding.

* :func:`nnf` pushes negation down to atoms and removes ``imply``;
* :func:`conjuncts` flattens nested ``and``;
* :func:`lift_exists` turns top-level ``exists`` into extra parameters, so
  their variables are bound by the same join as the action's parameters.
"""

from __future__ import annotations

from robarch.pddl.ast import And, Atom, Exists, Forall, Imply, Not, Or, TypedName


def nnf(f, negate: bool = False):
    """Negation normal form: ``Not`` only directly above an ``Atom``; no ``Imply``."""
    if isinstance(f, Atom):
        return Not(f) if negate else f
    if isinstance(f, Not):
        return nnf(f.part, not negate)
    if isinstance(f, Imply):
        return nnf(Or((Not(f.condition), f.consequence)), negate)
    if isinstance(f, And):
        parts = tuple(nnf(p, negate) for p in f.parts)
        return Or(parts) if negate else And(parts)
    if isinstance(f, Or):
        parts = tuple(nnf(p, negate) for p in f.parts)
        return And(parts) if negate else Or(parts)
    if isinstance(f, Exists):
        inner = nnf(f.part, negate)
        return Forall(f.variables, inner) if negate else Exists(f.variables, inner)
    if isinstance(f, Forall):
        inner = nnf(f.part, negate)
        return Exists(f.variables, inner) if negate else Forall(f.variables, inner)
    raise TypeError(f"not a formula: {f!r}")


def conjuncts(f) -> list:
    """The conjuncts of an NNF formula, nested ``and`` flattened."""
    if isinstance(f, And):
        out = []
        for p in f.parts:
            out.extend(conjuncts(p))
        return out
    return [f]


def _rename(f, mapping: dict[str, str]):
    if isinstance(f, Atom):
        return Atom(f.predicate, tuple(mapping.get(a, a) for a in f.args))
    if isinstance(f, Not):
        return Not(_rename(f.part, mapping))
    if isinstance(f, (And, Or)):
        return type(f)(tuple(_rename(p, mapping) for p in f.parts))
    if isinstance(f, Imply):
        return Imply(_rename(f.condition, mapping), _rename(f.consequence, mapping))
    if isinstance(f, (Exists, Forall)):
        inner = {k: v for k, v in mapping.items() if k not in {x.name for x in f.variables}}
        return type(f)(f.variables, _rename(f.part, inner))
    raise TypeError(f"not a formula: {f!r}")


def substitute(f, mapping: dict[str, str]):
    """``f`` with the free variables in ``mapping`` replaced (bound ones untouched)."""
    return _rename(f, mapping)


def lift_exists(params: tuple[TypedName, ...], f) -> tuple[tuple[TypedName, ...], list]:
    """Top-level conjuncts with top-level ``exists`` variables lifted into the parameters.

    Lifted variables get fresh names (``?x#1``) so they cannot clash with the
    action's own parameters.
    """
    extra: list[TypedName] = []
    out: list = []
    todo = conjuncts(f)
    counter = 0
    while todo:
        c = todo.pop(0)
        if isinstance(c, Exists):
            mapping = {}
            for v in c.variables:
                counter += 1
                fresh = f"{v.name}#{counter}"
                mapping[v.name] = fresh
                extra.append(TypedName(fresh, v.types))
            todo = conjuncts(_rename(c.part, mapping)) + todo
        else:
            out.append(c)
    return tuple(params) + tuple(extra), out
