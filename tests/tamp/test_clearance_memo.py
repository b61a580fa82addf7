"""certify's achieved clearance, remembered per (motion path, carried boxes, allowed pairs, scene boxes), is
the clearance computed afresh; a different path or scene is not taken for a remembered one."""

import numpy as np

from robarch.tamp import plan_tamp
from robarch.tamp.certify import _clearance, _clearance_memo
from tests.tamp.test_fast_paths import _trapped


def test_remembered_clearance_is_the_clearance():
    res = plan_tamp(_trapped(), "E06", rng=np.random.default_rng(0), improve_states=(1, 0))
    assert res.solved
    geo = res.geometry
    model = geo.cell.model
    n = 0
    for st in res.steps():
        q = st.motion.trajectory.q
        want = _clearance(model, st.attached, q, st.scene, st.allowed)
        for _ in range(2):  # computed (or remembered by the loop's certification), then remembered
            assert _clearance_memo(geo, st.motion.name, st.attached, q, st.scene, st.allowed) == want
        size = len(geo.clearance_memo)
        moved = q + 1e-3  # another path: its own entry, its own values
        assert _clearance_memo(geo, st.motion.name, st.attached, moved, st.scene, st.allowed) == \
            _clearance(model, st.attached, moved, st.scene, st.allowed)
        assert len(geo.clearance_memo) == size + 1
        if len(st.scene.objects) > 1:  # a scene without one object: its own entry
            fewer = st.scene.without(st.scene.objects[0].id)
            got = _clearance_memo(geo, st.motion.name, st.attached, q, fewer, st.allowed)
            assert got == _clearance(model, st.attached, q, fewer, st.allowed)
            assert st.scene.objects[0].id not in got
        n += 1
    assert n > 0
