"""Documented exit codes of every ``robarch`` command (see docs/cli.md)."""

OK = 0
INTERNAL = 1  # a bug in robarch: please report it
BAD_INPUT = 2  # a design, PDDL or plan file, or an option, is invalid
UNSOLVABLE = 10  # the planner proved that no plan exists
LIMIT = 11  # a time, memory or sampling limit was reached before a plan was found
INVALID_PLAN = 12  # a given plan does not replay on its problem (compare, export)
