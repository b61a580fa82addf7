"""Every beam and clamped joint of the CantiBox fixtures gets a motion or a precise reason."""

from pathlib import Path

import numpy as np
import pytest

from robarch.design import load_design
from robarch.geometry import CollisionChecker, Workcell, attach_tool
from robarch.geometry.motions import FailureReason, MotionFailure, Trajectory, assembly_approach, clamp_attach, clamp_detach

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "designs"


def _check(r, label):
    assert isinstance(r, (Trajectory, MotionFailure))
    assert r.label == label
    if r.ok:
        assert len(r) >= 2
    else:
        assert r.reason in FailureReason and r.message
        if r.reason is FailureReason.COLLISION:
            assert r.robot_part and r.obstacle and r.robot_part in r.message and r.obstacle in r.message


@pytest.mark.slow
@pytest.mark.parametrize("box", ["Left", "Mid", "Right"])
def test_cantibox_motions_found_or_explained(box):
    path = FIXTURES / f"CantiBox{box}.json"
    if not path.exists():
        pytest.skip(f"{path.name} not built yet")
    d = load_design(path)
    cell = Workcell.from_design(d)
    found = 0
    for b in cell.order:
        r = assembly_approach(cell, b, np.random.default_rng(0))
        _check(r, f"assemble {b}")
        found += r.ok
    assert found >= len(d.beams) - 3  # nearly every approach exists in the designed order
    clamp_found = 0
    for j in d.clamped_joints():
        at = clamp_attach(cell, j.key, np.random.default_rng(0))
        _check(at, f"attach clamp {j.earlier}-{j.later}")
        de = clamp_detach(cell, j.key, np.random.default_rng(0))
        _check(de, f"detach clamp {j.earlier}-{j.later}")
        clamp_found += at.ok + de.ok
        if de.ok:
            # the detach starts on the finished joint and ends clear of everything, with no contact allowed
            cid = de.details["clamp"]
            scene = cell.scene(assembled=cell.earlier_in_order(j.later) + (j.later,), on_robot=[cid])
            strict = CollisionChecker(cell.model, scene, attached=[attach_tool(cid, cell.tool_model(cid))])
            assert strict.check(de.q[-1]) == (), j.key
            assert not strict.colliding(de.q).any(), j.key
        if at.ok and d.beam(j.earlier).method == "ground_connection":
            # a clamp on a ground beam sits above the platform, never under the beam
            pl = next(p for p in cell.clamp_placements(j) if p.side == at.details["side"])
            clamp = cell.scene(clamps={at.details["clamp"]: pl}).get(at.details["clamp"])
            for b in clamp.boxes:
                T = clamp.pose @ b.pose
                corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * b.extents / 2 @ T[:3, :3].T + T[:3, 3]
                assert corners[:, 2].min() >= -1.0, (j.key, b.name)
    # the clamp fits the joint and retreats off both beams: on seed 0 every clamp motion is found
    # (slack of 2 for design edits that leave a joint without room for the clamp)
    assert clamp_found >= 2 * len(d.clamped_joints()) - 2
