"""The PDDL abstract syntax: frozen values produced by the reader.

Terms are strings: variables start with ``?``, everything else names an
object or constant. All names are lower case. Formulas and effects are small
trees of the classes below; ``=`` is an ordinary :class:`Atom` whose
predicate is ``"="``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from robarch.errors import Problem

OBJECT = "object"


@dataclass(frozen=True, slots=True)
class TypedName:
    """A parameter, object or constant with its type(s) (``either`` gives several)."""

    name: str
    types: tuple[str, ...] = (OBJECT,)


@dataclass(frozen=True, slots=True)
class TypeDef:
    """A declared type and its parent type(s)."""

    name: str
    parents: tuple[str, ...] = (OBJECT,)


@dataclass(frozen=True, slots=True)
class PredicateDef:
    """A declared predicate with its typed parameters."""

    name: str
    params: tuple[TypedName, ...] = ()

    @property
    def arity(self) -> int:
        return len(self.params)


# ---------------------------------------------------------------- formulas


@dataclass(frozen=True, slots=True)
class Atom:
    """An atom ``(predicate arg ...)``; ``=`` is an atom too."""

    predicate: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate, *self.args)) + ")"


@dataclass(frozen=True, slots=True)
class Not:
    """Negation of a formula."""

    part: "Formula"


@dataclass(frozen=True, slots=True)
class And:
    """Conjunction (``TRUE`` when empty)."""

    parts: tuple["Formula", ...] = ()


@dataclass(frozen=True, slots=True)
class Or:
    """Disjunction (``FALSE`` when empty)."""

    parts: tuple["Formula", ...] = ()


@dataclass(frozen=True, slots=True)
class Imply:
    """``(imply condition consequence)``."""

    condition: "Formula"
    consequence: "Formula"


@dataclass(frozen=True, slots=True)
class Exists:
    """Existential quantification over typed variables."""

    variables: tuple[TypedName, ...]
    part: "Formula"


@dataclass(frozen=True, slots=True)
class Forall:
    """Universal quantification over typed variables."""

    variables: tuple[TypedName, ...]
    part: "Formula"


Formula = Atom | Not | And | Or | Imply | Exists | Forall
TRUE = And(())
FALSE = Or(())

# ---------------------------------------------------------------- effects


@dataclass(frozen=True, slots=True)
class FunctionTerm:
    """A numeric function term ``(name arg ...)`` (``total-cost``, action costs)."""

    name: str
    args: tuple[str, ...] = ()


@dataclass(frozen=True, slots=True)
class Increase:
    """``(increase (total-cost) VALUE)``: value is a number or a function term."""

    function: FunctionTerm
    value: float | FunctionTerm


@dataclass(frozen=True, slots=True)
class AddEffect:
    """An atom made true."""

    atom: Atom


@dataclass(frozen=True, slots=True)
class DelEffect:
    """An atom made false."""

    atom: Atom


@dataclass(frozen=True, slots=True)
class AndEffect:
    """Several effects at once."""

    parts: tuple["Effect", ...] = ()


@dataclass(frozen=True, slots=True)
class ForallEffect:
    """An effect for every binding of typed variables."""

    variables: tuple[TypedName, ...]
    part: "Effect"


@dataclass(frozen=True, slots=True)
class When:
    """A conditional effect ``(when condition effect)``."""

    condition: Formula
    part: "Effect"


Effect = AddEffect | DelEffect | AndEffect | ForallEffect | When | Increase

# ---------------------------------------------------------------- files


@dataclass(frozen=True, slots=True)
class ActionDef:
    """An action schema: parameters, precondition, effect; ``where`` is its location."""

    name: str
    parameters: tuple[TypedName, ...]
    precondition: Formula
    effect: Effect
    where: str = field(default="", compare=False)


@dataclass(frozen=True, slots=True)
class DerivedDef:
    """A derived predicate rule ``(:derived (name ?x ...) formula)`` (an axiom):
    the atom holds in a state exactly when some rule for it has a true body."""

    name: str
    params: tuple[TypedName, ...]
    body: Formula
    where: str = field(default="", compare=False)


@dataclass(frozen=True, slots=True)
class Domain:
    """A PDDL domain as read, with its source and located warnings."""

    name: str
    requirements: tuple[str, ...]
    types: tuple[TypeDef, ...]
    constants: tuple[TypedName, ...]
    predicates: tuple[PredicateDef, ...]
    functions: tuple[PredicateDef, ...]
    actions: tuple[ActionDef, ...]
    source: str = field(default="domain.pddl", compare=False)
    #: located warnings found while reading (undeclared features, ...)
    warnings: tuple[Problem, ...] = field(default=(), compare=False)
    #: derived predicate rules (their predicates are among ``predicates``)
    derived: tuple[DerivedDef, ...] = ()

    @property
    def type_predicates(self) -> frozenset[str]:
        """Type names usable as unary predicates (those not declared as predicates):
        ``(aircraft ?x)`` holds when ``?x`` is of type aircraft, as in Fast Downward."""
        declared = {p.name for p in self.predicates}
        return frozenset(t.name for t in self.types if t.name not in declared) | (frozenset() if OBJECT in declared else frozenset({OBJECT}))

    def action(self, name: str) -> ActionDef:
        for a in self.actions:
            if a.name == name:
                return a
        raise KeyError(name)


@dataclass(frozen=True, slots=True)
class NumericFact:
    """An initial numeric value ``(= (f args) n)``."""

    function: FunctionTerm
    value: float


@dataclass(frozen=True, slots=True)
class PddlProblem:
    """A PDDL problem as read, with its source and located warnings."""

    name: str
    domain_name: str
    requirements: tuple[str, ...]
    objects: tuple[TypedName, ...]
    init: tuple[Atom, ...]
    numeric_init: tuple[NumericFact, ...]
    goal: Formula
    metric: tuple[str, FunctionTerm] | None = None
    source: str = field(default="problem.pddl", compare=False)
    warnings: tuple[Problem, ...] = field(default=(), compare=False)


@dataclass(frozen=True, slots=True)
class StreamDef:
    """A PDDLStream declaration: inputs, the facts they must satisfy, outputs,
    and the facts the stream certifies about inputs and outputs."""

    name: str
    inputs: tuple[TypedName, ...]
    domain: Formula
    outputs: tuple[TypedName, ...]
    certified: Formula
    where: str = field(default="", compare=False)


@dataclass(frozen=True, slots=True)
class StreamFile:
    """A PDDLStream stream file: its stream declarations."""

    name: str
    streams: tuple[StreamDef, ...]
    source: str = field(default="stream.pddl", compare=False)
    warnings: tuple[Problem, ...] = field(default=(), compare=False)
