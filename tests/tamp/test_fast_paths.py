"""The loop's fast paths give the answers of the plain ones: batched collision tests, the pruned
clearance, and the search that goes on from the part of a rejected plan that still applies."""

import numpy as np

from robarch.design import build_design
from robarch.geometry import Workcell
from robarch.tamp import TampStatus, plan_tamp
from robarch.tamp.certify import _clearance, _clearance_reference
from robarch.tamp.streams import GeometryStreams
from tests.tamp.conftest import trapped_clamp_dict


def _trapped():
    d = trapped_clamp_dict()
    d["beams"][3]["start"], d["beams"][3]["end"] = [600, -172, 430], [1400, -172, 430]  # through the clamp on b0-x
    return build_design(d, "trapped.json")


def _motions(geo: GeometryStreams, design) -> list:
    out = [next(geo.sample_assembly(b.id.lower(), b.gripper_type.lower())) for b in design.beams]
    for j in design.clamped_joints():
        for sample in (geo.sample_attach, geo.sample_detach):
            out.append(next(sample(j.clamp_type.lower(), j.earlier.lower(), j.later.lower())))
    return out


def test_batched_tests_answer_like_one_object_tests():
    design = _trapped()
    cell = Workcell.from_design(design)
    keys = [(b.id,) for b in design.beams] + [j.key for j in design.clamped_joints()]
    one, batched = (GeometryStreams(cell, np.random.default_rng(3)) for _ in range(2))
    ma, mb = _motions(one, design), _motions(batched, design)
    assert [m.name for m in ma] == [m.name for m in mb]
    hits = 0
    for a, b in zip(ma, mb):
        batched.prefetch(b.name, keys)
        for k in keys:
            want = one._collides(a.name, k)
            assert batched._collides(b.name, k) is want, (a.label, k)
            assert batched.robot_part_of(b.name, k) == one.robot_part_of(a.name, k)
            hits += want
    assert hits >= 1  # y's motion hits the clamp on b0-x, at least
    assert batched.counters.collision_tests == one.counters.collision_tests
    assert batched.counters.collisions_found == one.counters.collisions_found


def test_pruned_clearance_is_the_clearance_over_every_pair():
    res = plan_tamp(_trapped(), "E06", rng=np.random.default_rng(0), improve_states=(1, 0))
    assert res.solved
    model = res.geometry.cell.model
    n = 0
    for st in res.steps():
        q = st.motion.trajectory.q
        fast = _clearance(model, st.attached, q, st.scene, st.allowed)
        full = _clearance_reference(model, st.attached, q, st.scene, st.allowed)
        assert fast.keys() == full.keys()
        for o in full:
            assert abs(fast[o] - full[o]) < 1e-6, (st.action, o)
            n += 1
    assert n > 0


def test_a_rejected_plan_goes_on_from_the_steps_that_still_apply():
    msgs = []
    res = plan_tamp(_trapped(), "E06", rng=np.random.default_rng(0), progress=lambda p: msgs.append((p.phase, p.message)))
    assert res.status is TampStatus.SOLVED
    searches = [m for phase, m in msgs if phase == "search"]
    # the first plan's clamp on b0-x traps y; the search goes on after the steps before the block
    assert "(on from step" in searches[1] and "solved" in searches[1]
    assert res.statistics.searches == len(searches)


def test_a_free_order_run_reusing_the_fixed_order_motions_plans_the_same():
    from robarch.tamp import plan_document

    design = _trapped()
    cell = Workcell.from_design(design)
    alone = plan_tamp(design, "E06", rng=np.random.default_rng(0), free_order=True, cell=cell)
    reuse: dict = {}
    plan_tamp(design, "E06", rng=np.random.default_rng(0), cell=cell, reuse=reuse)
    again = plan_tamp(design, "E06", rng=np.random.default_rng(0), free_order=True, cell=cell, reuse=reuse)
    assert again.solved and again.statistics.sampler_calls == 0 < alone.statistics.sampler_calls
    a, b = (plan_document(r, seed=0) for r in (alone, again))
    assert a["actions"] == b["actions"] and a["certificate"] == b["certificate"]
    # another seed is another generator state: nothing is reused
    other = plan_tamp(design, "E06", rng=np.random.default_rng(1), free_order=True, cell=cell, reuse=reuse)
    assert other.statistics.sampler_calls > 0
