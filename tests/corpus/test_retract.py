"""The retract after placing a beam where neither the plan's approach run backwards nor an arm-only
straight retract is free: synth tower 30 seed 1 (29 beams, own URDF) placed b18 by pulling it up into
the clamp jaws, so running the approach backwards drives the open gripper through b18, and the arm's
own straight retract along the tool axis folds link_4 into the tool changer. The plan was certified
and then refused by the robot process (exit 1 "the certified plan failed its final check", later
exit 11). The gantry's linear axes carry the same straight retract with the arm still."""

from __future__ import annotations

import types

import numpy as np
import pytest

from robarch.design.synth import synthesize
from robarch.geometry import Kinematics, builtin_robot
from robarch.geometry.process import PICKUP_DISTANCE, RobotProcess
from tests.corpus.support import plan_and_export


def _stand_in():
    """The few attributes RobotProcess.gantry_retract reads, on the built-in gantry robot."""
    m = builtin_robot()
    ti = m.link_index(m.tool_interface)
    return types.SimpleNamespace(kin=Kinematics.from_model(m), model=m, q=None, target=lambda x: m.fk(x)[ti],
                                 step_length=RobotProcess.step_length)


def test_gantry_retract_moves_the_tool_straight_back_with_the_arm_still():
    proc = _stand_in()
    m = proc.model
    found = 0
    for q in np.random.default_rng(3).uniform(m.lower, m.upper, size=(200, m.dof)):
        proc.q = q
        path = RobotProcess.gantry_retract(proc)  # type: ignore[arg-type]
        if path is None:  # the retract would leave the gantry's travel
            continue
        found += 1
        arm = list(proc.kin.arm_joints)
        assert np.allclose(path[:, arm], q[arm]) and np.allclose(path[0], q)
        T = np.stack([proc.target(p) for p in path])
        assert np.allclose(T[:, :3, :3], T[0, :3, :3], atol=1e-9)  # orientation unchanged
        moved = T[:, :3, 3] - T[0, :3, 3]
        assert np.allclose(moved[-1], -T[0, :3, 2] * PICKUP_DISTANCE, atol=1e-6)  # along -z, the full distance
        assert np.all(np.linalg.norm(np.diff(moved, axis=0), axis=1) <= RobotProcess.step_length(path) + 1e-6)
        assert all(m.within_limits(p) for p in path)
    assert found > 20


@pytest.mark.slow
def test_a_beam_pulled_up_into_its_clamps_is_retracted_by_the_gantry(tmp_path):
    d = synthesize("tower", 30, 1)
    doc = plan_and_export(d, tmp_path)
    assert [a["args"][0] for a in doc["actions"] if a["name"].startswith("assemble_beam")] == d.document["assembly_order"]
