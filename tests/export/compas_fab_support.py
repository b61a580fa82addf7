"""Loading an exported JSON program's trajectories with compas_fab (a test extra), shared by the
CantiBox and RFL export tests."""

from __future__ import annotations

import json
from collections.abc import Sequence

import numpy as np


def load_every_trajectory(program: dict, compas, fab, *, joint_names: Sequence[str] | None = None,
                          first_joint: str | None = None, n_joints: int | None = None) -> int:
    """Load every movement's ``trajectory`` through ``compas.json_loads`` and check it: a
    ``JointTrajectory`` with the exported joint values, time 0 at its first point and strictly
    increasing after it, a positive duration, and every robot motion (a movement with a
    ``target``) carrying one. Returns how many were loaded."""
    loaded = 0
    for b in program["beams"]:
        for a in b["actions"]:
            for mv in a["movements"]:
                assert ("trajectory" in mv) == ("target" in mv), mv["id"]  # every robot motion has its trajectory
                if "trajectory" not in mv:
                    continue
                data = mv["trajectory"]
                t = compas.json_loads(json.dumps({"dtype": mv["trajectory_dtype"], "data": data}))
                assert isinstance(t, fab.JointTrajectory)
                if joint_names:
                    assert list(t.joint_names) == list(joint_names)
                if first_joint is not None:
                    assert t.joint_names[0] == first_joint
                if n_joints is not None:
                    assert len(t.joint_names) == n_joints
                q = np.array([p.joint_values for p in t.points])
                np.testing.assert_array_equal(q, np.array([p["joint_values"] for p in data["points"]]))
                times = [p.time_from_start.seconds for p in t.points]
                assert times[0] == 0.0 and all(y > x for x, y in zip(times, times[1:])), mv["id"]
                assert t.time_from_start > 0, mv["id"]
                loaded += 1
    return loaded
