"""RRT-Connect's free prefix is checked in doubling blocks: the same count as checking every configuration,
and nothing past the block that holds the first collision is checked."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from robarch.geometry.planners import _free_prefix


@given(st.lists(st.booleans(), max_size=300), st.integers(1, 40))
def test_the_free_prefix_is_the_count_before_the_first_collision(pattern, first_block):
    hit = np.array(pattern, dtype=bool)
    steps = [np.array([float(i)]) for i in range(len(pattern))]
    seen: list[int] = []

    def collision_fn(Q):
        idx = np.asarray(Q)[:, 0].astype(int)
        seen.extend(idx.tolist())
        return hit[idx]

    k = _free_prefix(steps, collision_fn, first_block)
    first = np.flatnonzero(hit)
    assert k == (int(first[0]) if first.size else len(pattern))
    assert seen == list(range(len(seen)))  # from the start, each once, in order
    if first.size:
        assert len(seen) <= 2 * k + first_block  # the blocks stop at the first collision
