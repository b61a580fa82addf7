"""Every beam and clamped joint of the CantiBox fixtures gets a motion or a precise reason."""

from pathlib import Path

import numpy as np
import pytest

from robarch.design import load_design
from robarch.geometry import Workcell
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
    for j in d.clamped_joints():
        _check(clamp_attach(cell, j.key, np.random.default_rng(0)), f"attach clamp {j.earlier}-{j.later}")
        _check(clamp_detach(cell, j.key, np.random.default_rng(0)), f"detach clamp {j.earlier}-{j.later}")
