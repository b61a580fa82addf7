"""Beam-box contacts for validation: which beam pairs touch, overlap or stay apart.

Exact box–box distance and overlap come from python-fcl (already a core
dependency), so the design layer and the geometry layer agree on contacts.
"""

from __future__ import annotations

from dataclasses import dataclass

import fcl
import numpy as np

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
    oa, ob = _box(a), _box(b)
    req = fcl.DistanceRequest(enable_nearest_points=False, enable_signed_distance=True)
    res = fcl.DistanceResult()
    d = fcl.distance(oa, ob, req, res)
    creq = fcl.CollisionRequest(num_max_contacts=1, enable_contact=True)
    cres = fcl.CollisionResult()
    hit = fcl.collide(oa, ob, creq, cres) > 0
    depth = max((c.penetration_depth for c in cres.contacts), default=0.0)
    overlap = hit and depth > TOUCH_TOLERANCE
    return Contact(a.id, b.id, max(0.0, float(d)), overlap)


def all_contacts(beams: tuple[Beam, ...]) -> dict[tuple[str, str], Contact]:
    """Contacts of every pair whose boxes come within the tolerance, keyed (a, b) in beam order."""
    out: dict[tuple[str, str], Contact] = {}
    centers = np.array([b.center for b in beams])
    radii = np.array([0.5 * float(np.linalg.norm(b.extents)) for b in beams])
    for i in range(len(beams)):
        for j in range(i + 1, len(beams)):
            if np.linalg.norm(centers[i] - centers[j]) > radii[i] + radii[j] + TOUCH_TOLERANCE:
                continue
            c = pair_contact(beams[i], beams[j])
            if c.distance <= TOUCH_TOLERANCE:
                out[(beams[i].id, beams[j].id)] = c
    return out
