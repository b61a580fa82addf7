"""PDDL: reader (with locations), AST, writer, normalisation and grounding."""

from robarch.pddl.ast import (
    ActionDef,
    Atom,
    Domain,
    PddlProblem,
    PredicateDef,
    StreamDef,
    StreamFile,
    TypedName,
)
from robarch.pddl.ground import Axiom, CondEffect, Grounder, GroundingBug, GroundingError, Operator, Task, derived_closure, ground
from robarch.pddl.reader import (
    SUPPORTED_REQUIREMENTS,
    parse_domain,
    parse_domain_file,
    parse_problem,
    parse_problem_file,
    parse_stream_file,
    parse_stream_path,
)

_WRITER = ("write_domain", "write_problem", "write_stream_file")


def __getattr__(name: str):
    # the writer is imported on first use: planning never needs it
    if name in _WRITER:
        from robarch.pddl import writer

        return getattr(writer, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

__all__ = [
    "ActionDef",
    "Atom",
    "Domain",
    "PddlProblem",
    "PredicateDef",
    "StreamDef",
    "StreamFile",
    "TypedName",
    "Axiom",
    "CondEffect",
    "Grounder",
    "GroundingBug",
    "GroundingError",
    "derived_closure",
    "Operator",
    "Task",
    "ground",
    "SUPPORTED_REQUIREMENTS",
    "parse_domain",
    "parse_domain_file",
    "parse_problem",
    "parse_problem_file",
    "parse_stream_file",
    "parse_stream_path",
    "write_domain",
    "write_problem",
    "write_stream_file",
]
