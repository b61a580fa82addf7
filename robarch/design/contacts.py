"""Beam-box contacts for validation: which beam pairs touch, overlap or stay apart.

Exact box–box distance and overlap come from python-fcl (already a core
dependency), so the design layer and the geometry layer agree on contacts.
"""

from __future__ import annotations

from dataclasses import dataclass

import fcl
import numpy as np

from robarch.deadline import NO_DEADLINE, Deadline
from robarch.design.model import Beam

#: distance at or below which two boxes are taken to touch (mm)
TOUCH_TOLERANCE = 1.0


def _box(beam: Beam) -> fcl.CollisionObject:
    f = beam.box_frame
    rot = np.column_stack([f.xaxis, f.yaxis, f.zaxis])
    return fcl.CollisionObject(fcl.Box(*beam.extents), fcl.Transform(rot, np.asarray(f.origin)))


@dataclass(frozen=True, slots=True)
class Contact:
    a: str
    b: str
    distance: float  # 0 when the boxes overlap or touch
    overlap: bool  # the boxes' interiors intersect (penetration)


def pair_contact(a: Beam, b: Beam) -> Contact:
    """Collision first (FCL's dedicated box-box test, with the penetration depth), and the distance
    only for boxes apart. FCL's *signed* distance (libccd EPA) is never asked: on overlapping,
    rotated boxes it throws a C++ ``std::logic_error`` ("ClassifyBorderEdge") that python-fcl does not
    catch, which aborts the process, or loops for minutes (tests/fuzz/test_contacts.py)."""
    oa, ob = _box(a), _box(b)
    creq = fcl.CollisionRequest(num_max_contacts=1, enable_contact=True)
    cres = fcl.CollisionResult()
    if fcl.collide(oa, ob, creq, cres) > 0:
        depth = max((c.penetration_depth for c in cres.contacts), default=0.0)
        return Contact(a.id, b.id, 0.0, depth > TOUCH_TOLERANCE)
    req = fcl.DistanceRequest(enable_nearest_points=False, enable_signed_distance=False)
    d = fcl.distance(oa, ob, req, fcl.DistanceResult())
    return Contact(a.id, b.id, max(0.0, float(d)), False)


def all_contacts(beams: tuple[Beam, ...], *, deadline: Deadline = NO_DEADLINE) -> dict[tuple[str, str], Contact]:
    """Contacts of every pair whose boxes come within the tolerance, keyed (a, b) in beam order.

    Bounding spheres prune the pairs (one vectorised row per beam); FCL measures the rest.
    The design's numbers are finite and within the schema's range before they get here.
    """
    out: dict[tuple[str, str], Contact] = {}
    if not beams:
        return out
    centers = np.array([b.center for b in beams], dtype=float)
    radii = np.array([0.5 * float(np.linalg.norm(b.extents)) for b in beams])
    for i in range(len(beams)):
        if i % 64 == 0:
            deadline.check("measuring beam contacts")
        d = np.linalg.norm(centers[i + 1:] - centers[i], axis=1)
        near = np.nonzero(d <= radii[i] + radii[i + 1:] + TOUCH_TOLERANCE)[0]
        for j in (i + 1 + near).tolist():
            c = pair_contact(beams[i], beams[j])
            if c.distance <= TOUCH_TOLERANCE:
                out[(beams[i].id, beams[j].id)] = c
    return out
