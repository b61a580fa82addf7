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
from robarch.pddl.ground import Grounder, GroundingError, Operator, Task, ground
from robarch.pddl.reader import (
    SUPPORTED_REQUIREMENTS,
    parse_domain,
    parse_domain_file,
    parse_problem,
    parse_problem_file,
    parse_stream_file,
    parse_stream_path,
)
from robarch.pddl.writer import write_domain, write_problem, write_stream_file

__all__ = [
    "ActionDef",
    "Atom",
    "Domain",
    "PddlProblem",
    "PredicateDef",
    "StreamDef",
    "StreamFile",
    "TypedName",
    "Grounder",
    "GroundingError",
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
