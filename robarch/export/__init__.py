"""Layer 7: export — plan actions → robot actions → movements → robot programs.

:func:`expand` turns a plan into a :class:`Program` on a workcell;
:data:`WRITERS` maps each format name to a writer ``(program) -> {path: text}``
that validates the program first (:mod:`robarch.export.validate`) and
returns every file's text before anything is written. See docs/export.md.
"""

from robarch.export.expand import ExpandOptions, PlanInput, expand
from robarch.export.model import ExportError, IOEvent, Movement, Program, RobotAction, UnsupportedRobot

__all__ = ["ExpandOptions", "ExportError", "IOEvent", "Movement", "PlanInput", "Program", "RobotAction",
           "UnsupportedRobot", "expand"]
