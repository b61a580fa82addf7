"""Typed errors shared by every layer.

Every error raised for bad input says *where* (a file:line:col or a JSON path),
*what was expected* and *what was found*, so the command line can print one
clear line per problem without a traceback.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Problem:
    """One located problem in an input.

    ``where`` is a JSON path (``beams[7].gripper_type``) or a text location
    (``domain.pddl:12:5``); ``severity`` is ``"error"`` or ``"warning"``.
    """

    where: str
    message: str
    severity: str = "error"

    def __str__(self) -> str:
        prefix = "warning: " if self.severity == "warning" else ""
        return f"{self.where}: {prefix}{self.message}"


class RobarchError(Exception):
    """Base class of every error robarch raises on purpose."""


class InternalError(RobarchError):
    """A bug in robarch (a failed internal check), never bad input.

    Library modules subclass it for their own consistency checks; the command
    line always exits 1 for it (cli/exitcodes.py)."""


class InputError(RobarchError):
    """Bad input: one or more located problems."""

    def __init__(self, problems: list[Problem] | tuple[Problem, ...], source: str | None = None):
        self.problems = tuple(problems)
        self.source = source
        super().__init__("\n".join(str(p) for p in self.problems))


def located(where: str, expected: str, found: str) -> Problem:
    """A problem phrased as 'expected X, found Y' at ``where``."""
    return Problem(where, f"expected {expected}, found {found}")


class UnwritableOutput(RobarchError):
    """An output path (``option`` names the option, e.g. ``--out``) cannot be written."""

    def __init__(self, option: str, path: str, reason: str):
        self.option, self.path, self.reason = option, path, reason
        super().__init__(f"cannot write {option} {path}: {reason}")
