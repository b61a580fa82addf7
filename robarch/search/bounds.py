"""Admissible lower bounds on the cost of a plan from the initial state.

:func:`operator_counting_bound` solves an operator-counting program
(Pommerening, Röger, Helmert & Bonet 2014): one count ``Y_o >= 0`` per
operator, the cost ``sum cost(o) Y_o`` minimised subject to

* every disjunctive action landmark of LM-cut at the initial state
  (``sum_{o in L} Y_o >= 1``), and
* the state equation of every fact ``f`` (STRIPS tasks): the operators that
  may make it true, counted, minus those that surely make it false, at
  least its change from the initial state to the goal; and those that
  surely make it true minus those that may make it false at most the change
  it can still have.

Every plan's operator counts satisfy these, so the optimum is a lower bound;
with ``integer=True`` the counts are integers (a mixed-integer program,
stronger). The solver is HiGHS (``highspy``, an optional dependency:
``pip install robarch[bounds]``); without it, or on tasks with conditional
effects or axioms, the bound is LM-cut's value. The program is solved with
a node limit, so the same task gives the same bound unless the run's
deadline (``time_limit``, what ``--timeout`` leaves) stops the solver first;
a solver that stops at either limit reports its proven dual bound.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from robarch.search.compiled import Compiled
from robarch.search.heuristics import LMCut


@dataclass(frozen=True, slots=True)
class Bound:
    """A lower bound and how it was obtained (``"lmcut"``, ``"lp"``, ``"ip"``)."""

    value: float
    method: str
    #: LM-cut's own value, for comparison
    lmcut: float


def highs_available() -> bool:
    try:
        import highspy  # noqa: F401
    except ImportError:
        return False
    return True


def lmcut_landmarks(c: Compiled) -> tuple[float, list[list[int]]]:
    """LM-cut's value at the initial state and its cuts (real operator ids)."""
    h = LMCut(c)
    if h.fallback is not None:
        v, _ = h(c.init)
        return v, []
    cuts: list[list[int]] = []
    v, _ = h(c.init, cuts=cuts)
    owner = c.rx_owner
    out = []
    for cut in cuts:
        ops = sorted({owner[k] for k in cut if k < len(owner) and owner[k] >= 0})
        if ops:
            out.append(ops)
    return v, out


def operator_counting_bound(c: Compiled, *, integer: bool = True, max_nodes: int = 2000,
                            time_limit: float = 30.0) -> Bound:
    """The operator-counting bound of ``c`` (see the module docstring)."""
    lm, cuts = lmcut_landmarks(c)
    if lm == math.inf:
        return Bound(math.inf, "lmcut", lm)
    if not highs_available() or c.general:
        return Bound(lm, "lmcut", lm)
    import highspy
    import numpy as np

    n = c.n_ops
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("threads", 1)
    h.setOptionValue("random_seed", 0)
    h.setOptionValue("mip_max_nodes", max_nodes)
    h.setOptionValue("time_limit", float(time_limit))
    inf = highspy.kHighsInf
    cost = np.array([float(x) for x in c.cost])
    h.addVars(n, np.zeros(n), np.full(n, inf))
    h.changeColsCost(n, np.arange(n, dtype=np.int32), cost)
    if integer:
        h.changeColsIntegrality(n, np.arange(n, dtype=np.int32), np.full(n, highspy.HighsVarType.kInteger))
    for cut in cuts:
        idx = np.array(cut, dtype=np.int32)
        h.addRow(1.0, inf, len(idx), idx, np.ones(len(idx)))
    # state equation: per fact, coefficients of the operators touching it
    init = set(c.task.init)
    goal = set(c.goal)
    goal_neg = set(c.task.goal_neg)
    lower: dict[int, dict[int, float]] = {}
    upper: dict[int, dict[int, float]] = {}
    for o in range(n):
        pre, neg = set(c.pre[o]), set(c.pre_neg[o])
        for f in c.add[o]:
            lower.setdefault(f, {})[o] = lower.get(f, {}).get(o, 0.0) + 1.0  # may produce (always or sometimes)
            if f in neg:
                upper.setdefault(f, {})[o] = upper.get(f, {}).get(o, 0.0) + 1.0  # always produces
        for f in c.delete[o]:
            if f in pre:
                lower.setdefault(f, {})[o] = lower.get(f, {}).get(o, 0.0) - 1.0  # always consumes
            upper.setdefault(f, {})[o] = upper.get(f, {}).get(o, 0.0) - 1.0  # may consume
    for f in range(c.n_facts):
        i0 = 1.0 if f in init else 0.0
        lo = (1.0 if f in goal else 0.0) - i0
        hi = (0.0 if f in goal_neg else 1.0) - i0
        for coeffs, bounds in ((lower.get(f), (lo, inf)), (upper.get(f), (-inf, hi))):
            if not coeffs:
                continue
            idx = np.array(sorted(coeffs), dtype=np.int32)
            h.addRow(bounds[0], bounds[1], len(idx), idx, np.array([coeffs[i] for i in idx]))
    h.run()
    status = h.getModelStatus()
    info = h.getInfo()
    if status == highspy.HighsModelStatus.kInfeasible:
        return Bound(math.inf, "ip" if integer else "lp", lm)
    if integer:
        value = info.mip_dual_bound
    elif status == highspy.HighsModelStatus.kOptimal:
        value = info.objective_function_value
    else:
        return Bound(lm, "lmcut", lm)
    if not math.isfinite(value):
        return Bound(lm, "lmcut", lm)
    if all(float(x).is_integer() for x in c.cost):
        value = math.ceil(value - 1e-6)
    value = max(value, lm)
    return Bound(value, ("ip" if integer else "lp") if value > lm else "lmcut", lm)
