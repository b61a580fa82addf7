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
    #: best proven lower bound on the optimal cost (optimal search), if any
    lower_bound: float | None = None

    def as_dict(self) -> dict:
        return {
            "expanded": self.expanded,
            "generated": self.generated,
            "evaluated": self.evaluated,
            "times_s": {k: round(v, 6) for k, v in self.times},
            "improvements": [{"time_s": round(t, 4), "cost": c, "length": n} for t, c, n in self.improvements],
            "lower_bound": self.lower_bound,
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
