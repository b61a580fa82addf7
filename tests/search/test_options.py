"""SearchOptions: the search's tunables as one keyword dataclass."""

import dataclasses

import pytest

from robarch.search import SearchOptions, solve, validate_plan


def test_defaults_and_frozen():
    o = SearchOptions()
    assert o.lama_switch_states == 20_000 and o.period_moves == 100
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.period_moves = 3  # type: ignore[misc]
    with pytest.raises(TypeError):
        SearchOptions(5)  # type: ignore[misc]  # keyword only


@pytest.mark.parametrize("kw", [{"period_moves": -1}, {"lama_switch_states": 1.5}, {"pngs_unit": True},
                                {"anytime_weights": ()}, {"anytime_weights": (0.5,)}, {"anytime_visits": (0,)},
                                {"bound_time_limit": 0.0}, {"bound_time_limit": float("nan")}])
def test_bad_values_name_the_field(kw):
    with pytest.raises(ValueError, match=f"SearchOptions.{next(iter(kw))}"):
        SearchOptions(**kw)


def _composite():
    import random
    import sys
    from pathlib import Path

    from robarch.pddl import ground, parse_domain_file, parse_problem

    root = Path(__file__).parents[2]
    sys.path.insert(0, str(root / "bench" / "domains"))
    from generate import FAMILIES

    d = parse_domain_file(root / "bench" / "domains" / "assembly-composite" / "domain.pddl")
    p = parse_problem(FAMILIES["assembly-composite"](1, random.Random(0)), domain=d)
    return d, p, ground(d, p)


def test_lama_switch_is_an_option():
    """Without lookahead the red-black search needs thousands of states on this task:
    with a switch after one state LAMA's search takes over (checked every 128 expansions)."""
    d, p, t = _composite()
    r = solve(t, lookahead=False, options=SearchOptions(lama_switch_states=1))
    assert r.solved and validate_plan((d, p), r.plan).valid
    assert "then lama(ff, lmcount, preferred) after 1 states" in r.configuration


def test_improvement_off_by_options():
    d, p, t = _composite()
    r = solve(t, options=SearchOptions(pngs_unit=0, pngs_start=0, period_moves=0))
    assert r.solved and validate_plan((d, p), r.plan).valid
    assert "pngs" not in r.configuration and "periods" not in r.configuration
    assert len(solve(t).plan) < len(r.plan)
