"""Properties of the two baselines on random small designs: both replay on the
generated E05 domain, and direct clamp transfer never needs more actions."""

from collections import Counter

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robarch.baseline import flowchart_plan, transfer_plan
from robarch.generate import generate

from .conftest import make_design

pytest.importorskip("robarch.search.validate")


@st.composite
def designs(draw):
    n = draw(st.integers(2, 7))
    beams, joints = [("b0", "ground_connection", "PG1500")], []
    for i in range(1, n):
        method = draw(st.sampled_from(["ground_connection", "clamped", "screwed"]))
        beams.append((f"b{i}", method, draw(st.sampled_from(["PG1000", "PG1500"]))))
        earlier = draw(st.lists(st.integers(0, i - 1), min_size=1 if method == "clamped" else 0, max_size=3,
                                unique=True))
        for e in earlier:
            joints.append((f"b{e}", f"b{i}", draw(st.sampled_from(["CL3", "CL3M"])) if method == "clamped" else None))
    need = Counter()
    for b, _, _ in beams:
        for t, k in Counter(c for _, later, c in joints if later == b and c).items():
            need[t] = max(need[t], k)
    tools = [("g1", "PG1000"), ("g2", "PG1500")]
    for t in ("CL3", "CL3M"):
        for k in range(need[t] + draw(st.integers(0, 1))):
            tools.append((f"{t.lower()}_{k}", t))
    order = None
    if draw(st.booleans()):
        order = [b for b, _, _ in beams]
    return make_design(beams, joints, tools, order, name="Random")


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(designs())
def test_baselines_replay_and_transfer_is_never_longer(design):
    from robarch.baseline.validation import replay_on_design

    flow, transfer = flowchart_plan(design), transfer_plan(design)
    for plan in (flow, transfer):
        replay_on_design(plan, design, "E05")
    fc, tc = flow.counts(), transfer.counts()
    assert tc["assemble"] == fc["assemble"] == len(design.beams)
    assert tc["gripper"] <= fc["gripper"] and tc["clamp"] <= fc["clamp"]
    clamped = len([j for j in design.joints if j.clamp_type])
    kinds = Counter(a.name for a in transfer.actions)
    assert kinds["attach_clamp_to_joint"] == kinds["detach_clamp_from_joint"] == clamped
    assert kinds["pick_clamp_from_storage"] == kinds["place_clamp_to_storage"] <= len(design.clamps)
    assert fc["clamp"] == 4 * clamped
    assert generate(design, "E05").problem  # the design is a valid generator input
