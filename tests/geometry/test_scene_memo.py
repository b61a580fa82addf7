"""The work cell's scene memo and the scene's cached box arrays give the same answers as fresh ones."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from robarch.geometry.collision import CollisionChecker
from robarch.geometry.scene import SCENE_MEMO, Scene


def _fresh(scene: Scene) -> Scene:
    return Scene(tuple(scene.objects))  # a new scene object of the same objects: nothing cached yet


def test_same_state_same_scene_and_arrays(small_cell):
    order = list(small_cell.order)
    a = small_cell.scene(assembled=order[:2])
    b = small_cell.scene(assembled=order[:2])
    assert a is b  # the same construction state: the same scene, its arrays built once
    assert a.world_arrays() is b.world_arrays()
    c = small_cell.scene(assembled=order[:3])
    assert c is not a and len(c.world_arrays()[0]) > len(a.world_arrays()[0])
    centres = a.world_arrays()[2]
    assert not centres.flags.writeable  # shared by every checker of the scene: read-only


def test_memo_is_bounded(small_cell):
    order = list(small_cell.order)
    for k in range(len(order) + 1):
        for pick in (None, order[0]):
            small_cell.scene(assembled=order[:k], at_pickup=pick)
    assert len(small_cell._objects["scenes"]) <= SCENE_MEMO


@settings(max_examples=25, deadline=None)
@given(st.data())
def test_cached_scene_same_answers(small_cell, data):
    order = list(small_cell.order)
    k = data.draw(st.integers(0, len(order)))
    scene = small_cell.scene(assembled=order[:k])
    fresh = _fresh(scene)
    for x, y in zip(scene.world_arrays(), fresh.world_arrays()):
        assert np.array_equal(np.asarray(x), np.asarray(y))
    assert np.array_equal(scene.world_aabb(), np.einsum("sij,sj->si", np.abs(fresh.world_arrays()[3]), fresh.world_arrays()[4]))
    model = small_cell.model
    rng = np.random.default_rng(data.draw(st.integers(0, 2**31)))
    Q = model.lower + (model.upper - model.lower) * rng.random((12, len(model.lower)))
    a, b = CollisionChecker(model, scene), CollisionChecker(model, fresh)
    assert np.array_equal(a.colliding(Q), b.colliding(Q))
    assert np.array_equal(a.slack(Q, clearance=5.0), b.slack(Q, clearance=5.0))
    assert a.key == b.key


def test_sweep_bound_rows_do_not_depend_on_the_model_cache(small_cell):
    from robarch.geometry.collision import attach_tool
    from robarch.geometry.sweep import SweepBound

    model = small_cell.model
    tools = [attach_tool(t.id, small_cell.tool_model(t.id)) for t in small_cell.design.tools]
    warm = [SweepBound(model, [a]).rho for a in tools] + [SweepBound(model).rho]
    model.sweep_cache.clear()
    cold = [SweepBound(model, [a]).rho for a in tools] + [SweepBound(model).rho]
    for x, y in zip(warm, cold):
        assert np.array_equal(x, y)
    n = len(model.shapes)
    for a, rho in zip(tools, warm):  # the model's own rows first, then one per carried box
        assert rho.shape == (n + len(a.boxes), model.dof)
        assert np.array_equal(rho[:n], warm[-1])
