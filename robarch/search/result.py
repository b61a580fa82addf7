"""Search outcomes: a status enum, the plan, and statistics. Never ``None``."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

from robarch.plans import Plan


class Status(enum.Enum):
    SOLVED = "solved"
    SOLVED_OPTIMALLY = "solved optimally"
    UNSOLVABLE = "proven unsolvable"
    TIME_LIMIT = "time limit reached"
    MEMORY_LIMIT = "memory limit reached"

    @property
    def solved(self) -> bool:
        return self in (Status.SOLVED, Status.SOLVED_OPTIMALLY)


@dataclass(frozen=True, slots=True)
class Statistics:
    """Search statistics: state counts, seconds per phase, improvements, lower bound."""

    expanded: int = 0
    generated: int = 0
    evaluated: int = 0
    #: seconds per phase, e.g. {"parse": .., "ground": .., "search": .., "validate": ..}
    times: tuple[tuple[str, float], ...] = ()
    #: plans found in anytime mode: (seconds since start, cost, length)
    improvements: tuple[tuple[float, float, int], ...] = ()
    #: best proven lower bound on the optimal cost, if any
    lower_bound: float | None = None
    #: how it was proven: "lmcut", "hmax", "lp", "ip" (robarch.search.bounds), "astar" (the search's f-bound)
    bound_method: str | None = None
    #: the returned plan's cost (None without a plan), for the gap
    plan_cost: float | None = None

    @property
    def gap(self) -> float | None:
        """(plan cost - lower bound) / plan cost, in percent; None without both."""
        if self.plan_cost is None or self.lower_bound is None:
            return None
        if self.plan_cost <= 0:
            return 0.0
        return max(0.0, 100.0 * (self.plan_cost - self.lower_bound) / self.plan_cost)

    def as_dict(self) -> dict:
        return {
            "expanded": self.expanded,
            "generated": self.generated,
            "evaluated": self.evaluated,
            "times_s": {k: round(v, 6) for k, v in self.times},
            "improvements": [{"time_s": round(t, 4), "cost": c, "length": n} for t, c, n in self.improvements],
            "lower_bound": self.lower_bound,
            "lower_bound_method": self.bound_method,
            "gap_percent": None if self.gap is None else round(self.gap, 3),
        }


@dataclass(frozen=True, slots=True)
class SearchResult:
    """Status, plan, statistics and configuration of one ``solve`` call."""

    status: Status
    plan: Plan | None
    statistics: Statistics = field(default_factory=Statistics)
    #: human-readable configuration, e.g. "lazy-gbfs(ff, preferred)"
    configuration: str = ""

    @property
    def solved(self) -> bool:
        return self.status.solved
