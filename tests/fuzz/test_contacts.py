"""Beam contacts never reach FCL's signed distance, which aborts the process on some overlapping,
rotated boxes (a C++ std::logic_error, "ClassifyBorderEdge", that python-fcl lets through)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from robarch.design.contacts import TOUCH_TOLERANCE, pair_contact
from robarch.design.model import Beam, Frame

# the configuration that aborted (found by tests/fuzz, 2026-12-18): two co-centred boxes
RA = np.array([[0.27850340265729001, 0.64882579082382996, 0.70813907381964381],
               [-0.88255009228158587, -0.11796427606917881, 0.45518102353375745],
               [0.37886830076172345, -0.75173766882690285, 0.53976780928897383]])
RB = np.array([[-0.65869772986203490, -0.63991605123455930, 0.39575844658954529],
               [-0.63866278158652412, 0.75360258075062869, 0.15554099685342079],
               [-0.39777776721526925, -0.15030168880741460, -0.90508687442193825]])


def _beam(bid: str, rot: np.ndarray, extents, center) -> Beam:
    x, y = rot[:, 0], rot[:, 1]
    start = np.asarray(center, dtype=float) - 0.5 * extents[0] * x
    return Beam(id=bid, frame=Frame.from_axes(tuple(start), tuple(x), tuple(y)), length=float(extents[0]),
                section=(float(extents[1]), float(extents[2])), method="ground_connection", gripper_type="PG1000")


def test_overlapping_rotated_boxes_that_aborted_fcl_are_an_overlap():
    code = ("import numpy as np\n"
            "from tests.fuzz.test_contacts import RA, RB, _beam\n"
            "from robarch.design.contacts import pair_contact\n"
            "c = pair_contact(_beam('a', RA, (1000., 1000., 100.), (0, 0, 0)), _beam('b', RB, (100., 3000., 100.), (0, 0, 0)))\n"
            "print(c.distance, c.overlap)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.split() == ["0.0", "True"]


def _rotation(q) -> np.ndarray:
    w, x, y, z = np.asarray(q) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


quat = st.tuples(*[st.floats(-1, 1) for _ in range(4)]).filter(lambda q: sum(v * v for v in q) > 0.01)
size = st.sampled_from([100.0, 1000.0, 3000.0])


@settings(max_examples=150, deadline=None)
@given(qa=quat, qb=quat, ea=st.tuples(size, size, size), eb=st.tuples(size, size, size),
       offset=st.tuples(*[st.sampled_from([-1.0, 0.0, 1.0]) for _ in range(3)]),
       scale=st.sampled_from([0.0, 0.5, 0.999999, 1.0, 1.000001]))
def test_pair_contact_is_symmetric_and_consistent(qa, qb, ea, eb, offset, scale):
    center = np.asarray(offset) * (np.asarray(ea) + np.asarray(eb)) / 2 * scale
    a, b = _beam("a", _rotation(qa), ea, (0, 0, 0)), _beam("b", _rotation(qb), eb, center)
    ab, ba = pair_contact(a, b), pair_contact(b, a)
    assert ab.distance >= 0 and np.isfinite(ab.distance)
    assert ab.overlap == ba.overlap and abs(ab.distance - ba.distance) <= 1e-6 * max(1.0, ab.distance)
    assert not ab.overlap or ab.distance == 0.0
    if np.linalg.norm(center) == 0:
        assert ab.distance == 0.0  # co-centred boxes always meet
    assert TOUCH_TOLERANCE > 0
