"""Tunables of :func:`robarch.search.solve`, one frozen dataclass.

Every number here is a count or a fraction, never a time (except
``bound_time_limit``, a cap on what the HiGHS bound may take), so a run is
deterministic for a given ``seed``. ``solve(task, options=SearchOptions(...))``
overrides them; the defaults are what the CLI runs.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True, kw_only=True)
class SearchOptions:
    """Knobs of the search, the improvement phases and the bound (see docs/planner.md)."""

    #: the default lazy-gbfs(rb) hands over to LAMA's search (h_FF and landmarks,
    #: :mod:`robarch.search.lama`) after this many states: robarch's E01-E05 tasks
    #: need under 300, fixed-order E06 searches under 10 000 (docs/tamp.md); a task
    #: without a black variable (or with conditional effects or axioms) starts with LAMA
    lama_switch_states: int = 20_000
    #: plan neighbourhood graph search: first neighbourhood size, and the largest one
    #: tried without anytime (deterministic); anytime doubles up to ``pngs_anytime_max``
    pngs_start: int = 1000
    pngs_default_max: int = 1000
    #: the same for unit-cost tasks, where action elimination and block relocation have
    #: already shortened the plan (1000 states never shortened a plan of the E01-E05
    #: problems or of the unit-cost test tasks; 250 cost 5-8 ms on E05)
    pngs_unit: int = 250
    pngs_anytime_max: int = 1_048_576
    #: the default run's period walk (:func:`robarch.search.periods.improve_periods`)
    #: after the first plan: candidate skeletons, the state budget of one gap (planned by
    #: A* on the number of target facts not yet right, :class:`~robarch.search.heuristics.GoalCount`),
    #: and how many candidates in a row may fail to become a plan before the walk stops
    #: (0 turns the walk off)
    period_moves: int = 100
    period_gap_states: int = 50
    period_patience: int = 10
    #: anytime restarts: lazy weighted A* weights, one per round (the last repeats), and
    #: the state budget of the first round (doubled every round)
    anytime_weights: tuple[float, ...] = (5.0, 3.0, 2.0, 1.5)
    anytime_states: int = 10_000
    #: anytime window re-plans per round, and the first rounds' state budget per window
    anytime_windows: int = 60
    anytime_window_states: int = 5_000
    #: anytime windows over the black variable's visits
    #: (:func:`robarch.search.windows.improve_visit_windows`): the first round's state
    #: budget per window for A* with h_max and for wA* with rb (doubled every round), and
    #: how many consecutive visits of one value a window spans
    anytime_visit_states: int = 12_000
    anytime_visit_rb_states: int = 1_000
    anytime_visits: tuple[int, ...] = (2, 3)
    #: anytime period moves: candidate skeletons in the first round (doubled every
    #: round), and the state budget of one gap between periods (A* with h_add)
    anytime_period_moves: int = 1_000
    anytime_gap_states: int = 300
    #: with ``optimal`` and a timeout: the share of the time left after the first plan that
    #: the anytime rounds spend improving it before A* searches below its cost
    optimal_improve_share: float = 0.25
    #: the most seconds the operator-counting bound may take (less when the run's
    #: timeout leaves less)
    bound_time_limit: float = 30.0

    def __post_init__(self) -> None:
        for name in ("lama_switch_states", "pngs_start", "pngs_default_max", "pngs_unit", "pngs_anytime_max",
                     "period_moves", "period_gap_states", "period_patience", "anytime_states", "anytime_windows",
                     "anytime_window_states", "anytime_visit_states", "anytime_visit_rb_states",
                     "anytime_period_moves", "anytime_gap_states"):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < 0:
                raise ValueError(f"SearchOptions.{name}: expected a non-negative integer, found {v!r}")
        if not self.anytime_weights or any(not (w >= 1.0) for w in self.anytime_weights):
            raise ValueError(f"SearchOptions.anytime_weights: expected weights >= 1, found {self.anytime_weights!r}")
        if not self.anytime_visits or any(v < 1 for v in self.anytime_visits):
            raise ValueError(f"SearchOptions.anytime_visits: expected counts >= 1, found {self.anytime_visits!r}")
        if not (0.0 <= self.optimal_improve_share <= 1.0):
            raise ValueError(f"SearchOptions.optimal_improve_share: expected a share in [0, 1], found {self.optimal_improve_share!r}")
        if not (self.bound_time_limit > 0):
            raise ValueError(f"SearchOptions.bound_time_limit: expected a positive number, found {self.bound_time_limit!r}")


__all__ = ["SearchOptions"]
