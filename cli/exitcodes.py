"""The one table of ``robarch`` exit codes (documented in docs/cli.md).

Library errors carry no numbers: :data:`ERRORS` maps each error class (by its
import path, so this module imports nothing heavy) to a code, and
:data:`STATUSES` maps each plan-document status (:data:`robarch.plans.STATUSES`)
to a code. ``code_for_error`` and ``code_for_status`` are the only places a
command decides its exit code from an outcome.
"""

from __future__ import annotations

OK = 0
INTERNAL = 1
BAD_INPUT = 2
STOPPED_EARLY = 3
UNSOLVABLE = 10
LIMIT = 11
INVALID_PLAN = 12
SOME_FAILED = 13
INTERRUPTED = 130
TERMINATED = 143

#: code -> (name, meaning); docs/cli.md lists exactly these (tests/cli/test_exitcodes.py)
CODES: dict[int, tuple[str, str]] = {
    OK: ("ok", "success: plan found, files written, comparison printed"),
    INTERNAL: ("internal", "internal error: a bug in robarch (InternalError and every unexpected exception)"),
    BAD_INPUT: ("bad-input", "bad input or usage, including an output path that cannot be written"),
    STOPPED_EARLY: ("stopped-early", "stopped early (SIGINT, SIGTERM or --timeout) with the best plan so far written"),
    UNSOLVABLE: ("unsolvable", "proven unsolvable: no plan exists"),
    LIMIT: ("limit", "no plan: a limit was reached (time, memory, sampling budget); not a proof"),
    INVALID_PLAN: ("invalid-plan", "a given plan does not replay on its problem (compare, export)"),
    SOME_FAILED: ("some-failed", "batch: every run recorded, at least one did not solve (see the summary)"),
    INTERRUPTED: ("interrupted", "interrupted by SIGINT (Ctrl-C) before anything was written"),
    TERMINATED: ("terminated", "terminated by SIGTERM before anything was written"),
}

#: codes that are the outcome of a run's inputs (a rerun gives the same): a batch keeps their
#: record and does not run them again (robarch.batch.Batch's ``final_codes``); a bug (1), an
#: interrupt (130/143) or a run killed by a signal is run again
FINAL: frozenset[int] = frozenset({OK, BAD_INPUT, STOPPED_EARLY, UNSOLVABLE, LIMIT, INVALID_PLAN})

#: error class (module.qualname) -> code; the most specific class in an error's MRO wins
ERRORS: dict[str, int] = {
    "robarch.errors.InternalError": INTERNAL,
    "robarch.errors.InputError": BAD_INPUT,
    "robarch.errors.UnwritableOutput": BAD_INPUT,
    "robarch.pddl.ground.GroundingError": BAD_INPUT,
    "robarch.pddl.ground.GroundingBug": INTERNAL,
    "robarch.export.model.UnsupportedRobot": BAD_INPUT,
    "robarch.export.model.ExportError": INVALID_PLAN,
    # the plan does not fit the construction state, or a motion of its robot process was not found
    "robarch.geometry.process.ProcessError": INVALID_PLAN,
    "robarch.baseline.validation.InvalidPlanError": INVALID_PLAN,
    "robarch.baseline.validation.ValidatorUnavailable": INTERNAL,
    # the planner produced a plan its own validator rejects: a bug
    "robarch.search.InvalidPlanError": INTERNAL,
    # raised for requests the CLI never makes (an experiment without streams) and
    # for failed internal checks: a bug either way
    "robarch.tamp.loop.TampError": INTERNAL,
    # a deadline passed outside the planners' own limit handling: no result, not a proof
    "robarch.deadline.TimeLimitReached": LIMIT,
    "robarch.errors.RobarchError": INTERNAL,
}

#: plan-document status -> code
STATUSES: dict[str, int] = {
    "solved": OK,
    "solved_optimally": OK,
    "stopped_early": STOPPED_EARLY,
    "unsolvable_proven": UNSOLVABLE,
    "unsolvable_incomplete": LIMIT,
    "time_limit": LIMIT,
    "memory_limit": LIMIT,
}


def _name(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"


def code_for_error(exc: BaseException) -> int:
    """The exit code of an error: its most specific listed class, else 1 (a bug)."""
    for cls in type(exc).__mro__:
        code = ERRORS.get(_name(cls))
        if code is not None:
            return code
    return INTERNAL


def code_for_status(status: str) -> int:
    """The exit code of a plan-document status (``robarch.plans.STATUSES``)."""
    return STATUSES[status]
