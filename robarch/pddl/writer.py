"""PDDL writer: the inverse of the reader (``parse(write(x)) == x``)."""

from __future__ import annotations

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
    StreamFile,
    TypedName,
    When,
)


def _types(types: tuple[str, ...]) -> str:
    return types[0] if len(types) == 1 else "(either " + " ".join(types) + ")"


def write_typed(names) -> str:
    """Typed list, grouping consecutive names of the same type; untyped names stay bare."""
    out: list[str] = []
    group: list[str] = []
    group_type = None
    for n in names:
        if n.types != group_type and group:
            out.append(" ".join(group) + ("" if group_type == (OBJECT,) else f" - {_types(group_type)}"))
            group = []
        group_type = n.types
        group.append(n.name)
    if group:
        out.append(" ".join(group) + ("" if group_type == (OBJECT,) else f" - {_types(group_type)}"))
    return " ".join(out)


def write_formula(f) -> str:
    if isinstance(f, Atom):
        return str(f)
    if isinstance(f, Not):
        return f"(not {write_formula(f.part)})"
    if isinstance(f, And):
        return "(and" + "".join(" " + write_formula(p) for p in f.parts) + ")"
    if isinstance(f, Or):
        return "(or" + "".join(" " + write_formula(p) for p in f.parts) + ")"
    if isinstance(f, Imply):
        return f"(imply {write_formula(f.condition)} {write_formula(f.consequence)})"
    if isinstance(f, Exists):
        return f"(exists ({write_typed(f.variables)}) {write_formula(f.part)})"
    if isinstance(f, Forall):
        return f"(forall ({write_typed(f.variables)}) {write_formula(f.part)})"
    raise TypeError(f"not a formula: {f!r}")


def _fterm(t: FunctionTerm) -> str:
    return "(" + " ".join((t.name, *t.args)) + ")"


def _num(v: float) -> str:
    return str(int(v)) if float(v).is_integer() else repr(v)


def write_effect(e) -> str:
    if isinstance(e, AddEffect):
        return str(e.atom)
    if isinstance(e, DelEffect):
        return f"(not {e.atom})"
    if isinstance(e, AndEffect):
        return "(and" + "".join(" " + write_effect(p) for p in e.parts) + ")"
    if isinstance(e, ForallEffect):
        return f"(forall ({write_typed(e.variables)}) {write_effect(e.part)})"
    if isinstance(e, When):
        return f"(when {write_formula(e.condition)} {write_effect(e.part)})"
    if isinstance(e, Increase):
        value = _fterm(e.value) if isinstance(e.value, FunctionTerm) else _num(e.value)
        return f"(increase {_fterm(e.function)} {value})"
    raise TypeError(f"not an effect: {e!r}")


def write_domain(d: Domain) -> str:
    lines = [f"(define (domain {d.name})"]
    if d.requirements:
        lines.append("  (:requirements " + " ".join(d.requirements) + ")")
    if d.types:
        lines.append("  (:types " + " ".join(f"{t.name} - {_types(t.parents)}" for t in d.types) + ")")
    if d.constants:
        lines.append(f"  (:constants {write_typed(d.constants)})")
    lines.append("  (:predicates")
    for p in d.predicates:
        params = write_typed(p.params)
        lines.append(f"    ({p.name}{' ' + params if params else ''})")
    lines.append("  )")
    if d.functions:
        fs = " ".join("(" + f.name + (" " + write_typed(f.params) if f.params else "") + ")" for f in d.functions)
        lines.append(f"  (:functions {fs})")
    for x in d.derived:
        params = write_typed(x.params)
        lines.append(f"  (:derived ({x.name}{' ' + params if params else ''}) {write_formula(x.body)})")
    for a in d.actions:
        lines.append(f"  (:action {a.name}")
        lines.append(f"    :parameters ({write_typed(a.parameters)})")
        lines.append(f"    :precondition {write_formula(a.precondition)}")
        lines.append(f"    :effect {write_effect(a.effect)})")
    lines.append(")")
    return "\n".join(lines) + "\n"


def write_problem(p: PddlProblem) -> str:
    lines = [f"(define (problem {p.name})", f"  (:domain {p.domain_name})"]
    if p.requirements:
        lines.append("  (:requirements " + " ".join(p.requirements) + ")")
    if p.objects:
        lines.append(f"  (:objects {write_typed(p.objects)})")
    lines.append("  (:init")
    for a in p.init:
        lines.append(f"    {a}")
    for n in p.numeric_init:
        lines.append(f"    (= {_fterm(n.function)} {_num(n.value)})")
    lines.append("  )")
    lines.append(f"  (:goal {write_formula(p.goal)})")
    if p.metric is not None:
        lines.append(f"  (:metric {p.metric[0]} {_fterm(p.metric[1])})")
    lines.append(")")
    return "\n".join(lines) + "\n"


def write_stream_file(s: StreamFile) -> str:
    lines = [f"(define (stream {s.name})"]
    for st in s.streams:
        lines.append(f"  (:stream {st.name}")
        lines.append(f"    :inputs ({write_typed(st.inputs)})")
        lines.append(f"    :domain {write_formula(st.domain)}")
        lines.append(f"    :outputs ({write_typed(st.outputs)})")
        lines.append(f"    :certified {write_formula(st.certified)})")
    lines.append(")")
    return "\n".join(lines) + "\n"


__all__ = ["write_domain", "write_problem", "write_stream_file", "write_formula", "write_effect", "write_typed", "TypedName"]
