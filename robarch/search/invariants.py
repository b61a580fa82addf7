"""Exactly-one invariants found on the grounded task (no lifted analysis).

A set of facts ``G`` is an *exactly-one group* when one of its facts holds
initially and every operator keeps exactly one true: an operator that adds a
fact of ``G`` requires and deletes another fact of ``G``, and an operator that
deletes a fact of ``G`` requires it and adds another. Such a group is a
finite-domain state variable (FD's SAS+ variables), e.g. what the robot holds:
``robot_empty``, ``gripper_at_robot g``, ``clamp_at_robot c``.

Groups are grown from a seed fact: every operator that adds a group fact
without requiring one must have exactly one required-and-deleted fact, which
joins the group; growth stops at a fixed point or fails.
"""

from __future__ import annotations

from dataclasses import dataclass

from robarch.search.compiled import Compiled


@dataclass(frozen=True, slots=True)
class Variable:
    """A finite-domain variable: its facts (the values) and its transitions."""

    facts: tuple[int, ...]
    #: operators that change the value: (operator, from-fact, to-fact)
    transitions: tuple[tuple[int, int, int], ...]
    #: operators that require a value without changing it
    prevails: tuple[int, ...]


def _grow(c: Compiled, seed: int, adders: list[list[int]], max_size: int) -> frozenset[int] | None:
    group = {seed}
    todo = [seed]
    while todo:
        f = todo.pop()
        for o in adders[f]:
            pre = c.pre[o]
            if any(p in group for p in pre if p in c.delete_set[o]):
                continue
            cand = [p for p in pre if p in c.delete_set[o]]
            if len(cand) != 1:
                return None
            group.add(cand[0])
            todo.append(cand[0])
            if len(group) > max_size:
                return None
    return frozenset(group)


def _valid(c: Compiled, group: frozenset[int]) -> bool:
    if sum(1 for f in group if (c.init >> f) & 1) != 1:
        return False
    for o in range(c.n_ops):
        adds = [f for f in c.add[o] if f in group]
        dels = [f for f in c.delete[o] if f in group and f not in c.add_set[o]]
        pre = [f for f in c.pre[o] if f in group]
        if len(adds) > 1 or len(pre) > 1:
            return False
        if adds and not dels:
            if not pre or pre[0] == adds[0]:
                continue  # requires and keeps its value (a prevail)
            return False
        if dels:
            if len(dels) != 1 or pre != dels or len(adds) != 1:
                return False
    return True


def exactly_one_groups(c: Compiled, *, max_size: int = 256) -> list[frozenset[int]]:
    """All distinct exactly-one groups grown from facts that operators consume."""
    adders: list[list[int]] = [[] for _ in range(c.n_facts)]
    for o in range(c.n_ops):
        for f in c.add[o]:
            adders[f].append(o)
    seeds = sorted({f for o in range(c.n_ops) for f in c.pre[o] if f in c.delete_set[o]})
    out: list[frozenset[int]] = []
    seen: set[frozenset[int]] = set()
    for f in seeds:
        g = _grow(c, f, adders, max_size)
        if g is None or g in seen or len(g) < 2:
            continue
        seen.add(g)
        if _valid(c, g):
            out.append(g)
    return out


def variable_of(c: Compiled, group: frozenset[int]) -> Variable:
    transitions = []
    prevails = []
    for o in range(c.n_ops):
        pre = [f for f in c.pre[o] if f in group]
        adds = [f for f in c.add[o] if f in group and f not in pre]
        if pre and adds:
            transitions.append((o, pre[0], adds[0]))
        elif pre:
            prevails.append(o)
    return Variable(tuple(sorted(group)), tuple(transitions), tuple(prevails))


def black_variable(c: Compiled) -> Variable | None:
    """The exactly-one group with at least three values that most operators
    mention (ties: the smallest fact ids), or ``None``; ``None`` too on a
    task with conditional effects or axioms (the groups are found from the
    unconditional effects only, and the red-black heuristic and the plan
    moves along the variable assume STRIPS operators)."""
    if c.general:
        return None
    best = None
    best_key = None
    for g in exactly_one_groups(c):
        if len(g) < 3:
            continue
        v = variable_of(c, g)
        key = (len(v.transitions) + len(v.prevails), -min(g))
        if best_key is None or key > best_key:
            best, best_key = v, key
    return best
