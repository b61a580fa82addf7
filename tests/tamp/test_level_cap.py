"""TampOptions.level_search_states: a level's full search gives up at its state budget (not a proof) only
once collisions are known and a higher level remains to sample; the top level's search is never capped."""

from __future__ import annotations

import numpy as np

from robarch.design import build_design
from robarch.tamp import TampLoop, TampOptions
from tests.tamp.conftest import blocked_approach_dict


def _loop(**kw) -> TampLoop:
    loop = TampLoop(build_design(blocked_approach_dict(), "blocked.json"), "E04", rng=np.random.default_rng(0),
                    options=TampOptions(**kw))
    loop.setup()
    return loop


def test_the_level_cap_needs_known_collisions_and_a_higher_level():
    loop = _loop(max_level=3)
    loop.state.level = 1
    loop.sample()
    assert not loop._level_capped()  # every motion assumed free: a full search may prove there is no plan
    assert loop.search_level() is not None  # the blocked approach is found by the checks: a collision fact
    assert loop.state.collision_facts and loop._level_capped()
    loop.state.level = 3
    assert not loop._level_capped()  # the top level: searched to the end
    assert not _loop(max_level=3, level_search_states=None)._level_capped()

