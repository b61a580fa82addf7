#!/usr/bin/env python3
"""Build the three CantiBox design fixtures from the project's own tables.

    python tools/build_cantibox.py            # write fixtures/designs/CantiBox*.json
    python tools/build_cantibox.py --check    # also load them and print the checks

The facts (topology, methods, gripper types, clamp types, lengths, tool
inventory, fixed order) are restated below in this project's own tables. The
geometry is the project's own design, built parametrically (see
docs/cantibox.md): each box is a flared frame — two ground sills on the
platform, four corner posts standing on them and leaning outwards, face
members lapped onto the outside of the posts and one interlocking key per face
lapped onto the outside of its three members. Output is deterministic: same
tables, same bytes.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT_DIR = ROOT / "fixtures" / "designs"

# --------------------------------------------------------------------------
# Facts: id, method (G ground_connection, C clamped, S screwed), gripper type,
# length (mm); joints earlier -> later with the clamp type ('-': none); fixed
# order; tools (id:type). Every section is 100 x 100 mm.
METHOD = {"G": "ground_connection", "C": "clamped", "S": "screwed"}
SECTION = (100.0, 100.0)

FACTS = {
    "CantiBoxLeft": dict(
        beams="""
            b0 G PG1500 3522   b1 G PG1500 3522   b2 C PG1500 3751   b3 C PG1500 3750
            b4 C PG1500 3700   b5 C PG1500 4581   b6 C PG1500 4178   b7 C PG1500 3884
            b8 C PG1500 4178   b9 C PG1500 4255   b10 C PG1500 4255  b11 S PG1000 3668
            b12 C PG1500 3701  b13 C PG1500 3700  b14 C PG1500 3747  b15 S PG1000 3838
            b16 C PG1500 4579  b17 S PG1500 3999  b18 C PG1500 4339  b19 S PG1500 3987
        """,
        joints="""
            b0 b2 CL3M   b0 b5 CL3M   b0 b17 -     b1 b3 CL3    b1 b7 CL3    b1 b19 -
            b2 b4 CL3M   b2 b6 CL3M   b2 b9 CL3    b2 b10 CL3M  b2 b16 CL3M  b3 b4 CL3
            b3 b8 CL3    b3 b9 CL3M   b3 b10 CL3   b3 b18 CL3   b4 b11 -     b5 b6 CL3
            b5 b12 CL3   b5 b13 CL3   b5 b14 CL3   b5 b16 CL3M  b6 b17 -     b7 b8 CL3M
            b7 b12 CL3M  b7 b13 CL3   b7 b14 CL3   b7 b18 CL3   b8 b19 -     b9 b11 -
            b10 b11 -    b12 b15 -    b13 b15 -    b14 b15 -    b16 b17 -    b18 b19 -
        """,
        order="b1 b0 b2 b3 b4 b9 b5 b6 b7 b12 b13 b8 b10 b11 b14 b15 b16 b17 b18 b19",
        tools="g1:PG500 g2:PG1000 g3:PG1500 c1:CL3 c2:CL3 c3:CL3M c4:CL3M s1:SL1 s2:SL1 s3:SL1",
    ),
    "CantiBoxMid": dict(
        beams="""
            b0 G PG1500 4489   b1 G PG1500 4489   b2 C PG1000 2181   b3 C PG1000 2181
            b4 C PG1500 4188   b5 C PG1500 2998   b6 C PG1500 2998   b7 C PG1500 3701
            b8 C PG1500 4595   b9 C PG1500 4595   b10 C PG1500 4188  b11 C PG1500 3701
            b12 C PG1500 3701  b13 S SL1_G200 2400 b14 C PG1500 5023 b15 S SL1_G200 2442
            b16 C PG1500 5023  b17 S SL1_G200 2442 b18 C PG1500 3701 b19 S SL1_G200 1901
        """,
        joints="""
            b0 b2 CL3    b0 b5 CL3M   b0 b15 -     b1 b3 CL3M   b1 b6 CL3    b1 b17 -
            b2 b4 CL3    b2 b8 CL3    b2 b10 CL3M  b2 b14 CL3M  b2 b18 CL3   b3 b4 CL3M
            b3 b9 CL3M   b3 b10 CL3   b3 b16 CL3   b3 b18 CL3   b4 b19 -     b5 b7 CL3
            b5 b8 CL3    b5 b11 CL3M  b5 b12 CL3M  b5 b14 CL3M  b6 b7 CL3M   b6 b9 CL3M
            b6 b11 CL3   b6 b12 CL3   b6 b16 CL3   b7 b13 -     b8 b15 -     b9 b17 -
            b10 b19 -    b11 b13 -    b12 b13 -    b14 b15 -    b16 b17 -    b18 b19 -
        """,
        order="b0 b1 b2 b3 b4 b5 b6 b7 b8 b9 b10 b11 b12 b13 b14 b15 b16 b17 b18 b19",
        tools="g1:PG500 g2:PG1000 g3:PG1500 s4:SL1_G200 c1:CL3 c2:CL3 c3:CL3M c4:CL3M s1:SL1 s2:SL1",
    ),
    "CantiBoxRight": dict(
        beams="""
            b0 G PG1500 3522   b1 G PG1500 3522   b2 C PG1500 3751   b3 C PG1500 3751
            b4 C PG1500 3000   b5 C PG1500 3538   b6 C PG1500 3884   b7 C PG1500 4178
            b8 C PG1500 4581   b9 C PG1500 4178   b10 C PG1500 3538  b11 S PG1000 3573
            b12 C PG1000 3000  b13 C PG1500 3000  b14 C PG1000 3036  b15 S PG1000 3785
            b16 C PG1500 4339  b17 S PG1500 3884  b18 C PG1500 4579  b19 S PG1500 3997
        """,
        joints="""
            b0 b2 CL3M   b0 b6 CL3M   b0 b17 -     b1 b3 CL3    b1 b8 CL3    b1 b19 -
            b2 b4 CL3M   b2 b5 CL3M   b2 b7 CL3M   b2 b10 CL3M  b2 b16 CL3   b3 b4 CL3
            b3 b5 CL3    b3 b9 CL3    b3 b10 CL3   b3 b18 CL3   b4 b11 -     b5 b11 -
            b6 b7 CL3    b6 b12 CL3M  b6 b13 CL3M  b6 b14 CL3M  b6 b16 CL3M  b7 b17 -
            b8 b9 CL3M   b8 b12 CL3   b8 b13 CL3   b8 b14 CL3M  b8 b18 CL3   b9 b19 -
            b10 b11 -    b12 b15 -    b13 b15 -    b14 b15 -    b16 b17 -    b18 b19 -
        """,
        order="b0 b1 b2 b3 b4 b5 b6 b8 b12 b13 b7 b9 b10 b11 b14 b15 b16 b17 b18 b19",
        tools="g1:PG500 g2:PG1000 g3:PG1500 c1:CL3 c2:CL3 c3:CL3M c4:CL3M s1:SL1 s2:SL1 s3:SL1",
    ),
}

TOOL_TYPES = {
    "PG500": {"kind": "gripper", "description": "pneumatic parallel gripper, 500 mm class"},
    "PG1000": {"kind": "gripper", "description": "pneumatic parallel gripper, 1000 mm class"},
    "PG1500": {"kind": "gripper", "description": "pneumatic parallel gripper, 1500 mm class"},
    "SL1_G200": {"kind": "gripper", "description": "screwdriver SL1 with a 200 mm gripper: holds a key and screws it"},
    "CL3": {"kind": "clamp", "angle_range_deg": [25, 90], "description": "lap-joint clamp for joint angles 25-90 deg"},
    "CL3M": {"kind": "clamp", "angle_range_deg": [90, 155], "description": "mirrored lap-joint clamp for joint angles 90-155 deg"},
    "SL1": {"kind": "screwdriver", "description": "screwdriver attached to a key by the operator"},
}

# --------------------------------------------------------------------------
# Geometry: the project's own design (docs/cantibox.md).
#
# Plan: the front sill (face B) at low y, the back sill (face D) at high y.
# Corner posts FL, FR stand on the front sill, BL, BR on the back sill. Faces:
# A = (FL, BL) at low x, C = (FR, BR) at high x, B = (FL, FR) above the front
# sill, D = (BL, BR) above the back sill. ``feet``: where the post centerlines
# meet the platform (mm, before the box is centred in the cell); ``lean``: the
# post's horizontal run (x, y) per mm of rise. A face member is given by the
# heights (mm) at which it crosses its two posts' centerlines, in the face's
# post order, and optionally the share of its overhang at the first post
# (default 0.5); its overhangs follow from its length. A key is given by the
# fractions (0 at the first post, 1 at the second) where it crosses its bottom
# and top members and its overhang below the bottom member (None: its foot
# stands on the platform).

D1 = 80.0  # face members and sills: centerline offset outside the post centerlines (20 mm lap)
D2 = 160.0  # keys: offset outside the post centerlines (20 mm lap onto the members)
CENTRE = (3000.0, 3000.0)  # the box's plan bounding box is centred here

LAYOUT = {
    "CantiBoxLeft": dict(
        posts={"FL": "b2", "FR": "b5", "BL": "b3", "BR": "b7"},
        sills={"B": "b0", "D": "b1"},
        feet={"FL": (0.0, 0.0), "FR": (3080.0, 0.0), "BL": (0.0, 3500.0), "BR": (3000.0, 2700.0)},
        lean={"FL": (-0.10, 0.0), "FR": (0.38, -0.30), "BL": (-0.10, 0.0), "BR": (0.20, 0.0)},
        faces={
            "A": dict(members=[("b4", 1000, 1400), ("b9", 1700, 3060), ("b10", 2300, 3660)],
                      key=("b11", ("b4", 0.15), ("b10", 0.85), 150)),
            "C": dict(members=[("b12", 1000, 560), ("b13", 1500, 2000), ("b14", 2400, 2900)],
                      key=("b15", ("b12", 0.15), ("b14", 0.75), 150)),
            "B": dict(members=[("b6", 600, 1700), ("b16", 2800, 2240)],
                      key=("b17", ("b0", 0.2), ("b16", 0.8), None)),
            "D": dict(members=[("b8", 600, 1640), ("b18", 3300, 3200)],
                      key=("b19", ("b1", 0.2), ("b18", 0.8), None)),
        },
    ),
    "CantiBoxMid": dict(
        posts={"FL": "b2", "FR": "b5", "BL": "b3", "BR": "b6"},
        sills={"B": "b0", "D": "b1"},
        feet={"FL": (0.0, 0.0), "FR": (4100.0, 0.0), "BL": (0.0, 3300.0), "BR": (4100.0, 3000.0)},
        lean={"FL": (-0.10, -0.12), "FR": (0.10, -0.12), "BL": (-0.10, 0.12), "BR": (0.10, 0.12)},
        faces={
            "A": dict(members=[("b18", 300, 1190, 0.1), ("b4", 1450, 1450), ("b10", 1950, 1950)],
                      key=("b19", ("b18", 0.5), ("b10", 0.7), 150)),
            "C": dict(members=[("b7", 500, 500), ("b11", 1150, 1150), ("b12", 2270, 2270)],
                      key=("b13", ("b7", 0.35), ("b12", 0.65), 150)),
            # b8/b9 cross their low posts at 450 (joint origin z 452): a clamp on b2-b8 / b3-b9
            # clears the sill; at 2100 on the high posts they cross the key 350 mm from its
            # middle, clear of the key's gripper; b14/b16 at 800 leave room for the clamp below.
            "B": dict(members=[("b8", 450, 2100), ("b14", 800, 2750)],
                      key=("b15", ("b0", 0.35), ("b14", 0.65), None)),
            "D": dict(members=[("b9", 450, 2100), ("b16", 800, 2750)],
                      key=("b17", ("b1", 0.35), ("b16", 0.65), None)),
        },
    ),
    "CantiBoxRight": dict(
        posts={"FL": "b2", "FR": "b6", "BL": "b3", "BR": "b8"},
        sills={"B": "b0", "D": "b1"},
        feet={"FL": (0.0, 0.0), "FR": (3000.0, 400.0), "BL": (0.0, 2700.0), "BR": (2800.0, 2700.0)},
        # BR (b8) leans over the +x end of its sill joint, where the CL3's robot interface
        # is: its y lean is kept small (0.05) so the wrist detaching b1-b8 stays outside it.
        lean={"FL": (-0.10, 0.0), "FR": (0.20, -0.10), "BL": (-0.10, 0.0), "BR": (0.47, 0.05)},
        faces={
            "A": dict(members=[("b4", 1300, 1000), ("b5", 2993, 1600), ("b10", 3593, 2200)],
                      key=("b11", ("b4", 0.85), ("b10", 0.15), 150)),
            "C": dict(members=[("b12", 500, 1000), ("b13", 1100, 1700), ("b14", 2700, 2620)],
                      key=("b15", ("b12", 0.15), ("b14", 0.7), 150)),
            "B": dict(members=[("b7", 500, 1700), ("b16", 1800, 3150)],
                      key=("b17", ("b0", 0.2), ("b16", 0.8), None)),
            "D": dict(members=[("b9", 400, 1270), ("b18", 3000, 2320)],
                      key=("b19", ("b1", 0.2), ("b18", 0.8), None)),
        },
    ),
}
FACE_POSTS = {"A": ("FL", "BL"), "C": ("FR", "BR"), "B": ("FL", "FR"), "D": ("BL", "BR")}

# Tool rack: two rows in front of the box (y < 0), storage frames z down at
# z = 900, RACK_PER_ROW tools a row, RACK_PITCH apart along x. A clamp reaches
# 400 mm along -x of its frame and a PG1500 350 mm either side, so 1400 mm
# leaves 650 mm between neighbours for the robot's wrist (docs/cantibox.md).
RACK_ROWS_Y = (-1500.0, -2700.0)
RACK_X0, RACK_PITCH, RACK_PER_ROW, RACK_Z = 300.0, 1400.0, 5, 900.0


def rack_slot(k):
    """Storage frame origin of the k-th tool of a box's inventory."""
    row, col = divmod(k, RACK_PER_ROW)
    return (RACK_X0 + RACK_PITCH * col, RACK_ROWS_Y[row], RACK_Z)


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def mul(a, s):
    return tuple(x * s for x in a)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def unit(a):
    n = math.sqrt(dot(a, a))
    return tuple(x / n for x in a)


def section_axes(x, up):
    """Local y (width) and z (height) of a beam with axis x and up hint (as the loader builds them)."""
    y = unit(cross(up, x))
    return y, cross(x, y)


def half_height(x, up):
    """Half the vertical extent of a 100 x 100 section with axis x and up hint."""
    y, z = section_axes(x, up)
    return 50.0 * (abs(y[2]) + abs(z[2]))


class Line:
    """A beam under construction: centerline, section up hint, assembly direction,
    and for sills and face members the points where it crosses its posts."""

    def __init__(self, start, end, up, direction):
        self.start, self.end, self.up, self.direction = start, end, up, direction
        self.crossings = None
        self.normal = None

    @property
    def axis(self):
        return unit(sub(self.end, self.start))

    def at(self, t):
        return add(self.start, mul(sub(self.end, self.start), t))

    def between(self, f):
        """The point a fraction ``f`` of the way from the first post crossing to the second."""
        p, q = self.crossings
        return add(p, mul(sub(q, p), f))

    def shift(self, v):
        self.start, self.end = add(self.start, v), add(self.end, v)


def closest_on(p1, p2, q1, q2):
    """The point of line p1-p2 closest to line q1-q2."""
    d1, d2, r = sub(p2, p1), sub(q2, q1), sub(p1, q1)
    a, b, c, d, e = dot(d1, d1), dot(d1, d2), dot(d2, d2), dot(d1, r), dot(d2, r)
    den = a * c - b * b
    t = (b * e - c * d) / den if abs(den) > 1e-12 else 0.0
    return add(p1, mul(d1, t))


def build_geometry(name):
    facts, lay = parse_facts(name), LAYOUT[name]
    length = {b["id"]: b["length"] for b in facts["beams"]}
    feet = lay["feet"]
    sill_of = {"FL": "B", "FR": "B", "BL": "D", "BR": "D"}
    lines: dict[str, Line] = {}
    post_dir, sill_normal = {}, {}
    for face, (p, q) in FACE_POSTS.items():
        if face in lay["sills"]:
            fp, fq = feet[p], feet[q]
            along = unit((fq[0] - fp[0], fq[1] - fp[1], 0.0))
            n = (along[1], -along[0], 0.0)  # right of FL->FR is -y: outward for B; flipped for D below
            if face == "D":
                n = mul(n, -1.0)
            sill_normal[face] = n
    for corner, bid in lay["posts"].items():
        lx, ly = lay["lean"][corner]
        axis = unit((lx, ly, 1.0))
        up = sill_normal[sill_of[corner]]  # section faces the sill's face
        z0 = half_height(axis, up) + 0.5  # lowest corner 0.5 mm above the platform
        start = (feet[corner][0], feet[corner][1], z0)
        lines[bid] = Line(start, add(start, mul(axis, length[bid])), up, sill_normal[sill_of[corner]])
        post_dir[corner] = axis

    def on_post(corner, z):
        ln = lines[lay["posts"][corner]]
        return ln.at((z - ln.start[2]) / (ln.end[2] - ln.start[2]))

    def centre_at(z):
        pts = [on_post(c, z) for c in ("FL", "FR", "BL", "BR")]
        return mul(add(add(pts[0], pts[1]), add(pts[2], pts[3])), 0.25)

    # sills: horizontal on the platform, D1 outside the post feet
    for face, bid in lay["sills"].items():
        p, q = FACE_POSTS[face]
        n = sill_normal[face]
        P = add((feet[p][0], feet[p][1], 50.0), mul(n, D1))
        Q = add((feet[q][0], feet[q][1], 50.0), mul(n, D1))
        u = unit(sub(Q, P))
        ov = (length[bid] - math.dist(P, Q)) / 2
        ln = Line(sub(P, mul(u, ov)), add(Q, mul(u, ov)), (0.0, 0.0, 1.0), (0.0, 0.0, -1.0))
        ln.crossings, ln.normal = (P, Q), n
        lines[bid] = ln

    for face, spec in lay["faces"].items():
        p, q = FACE_POSTS[face]
        for bid, zp, zq, *split in spec["members"]:
            split = split[0] if split else 0.5
            P, Q = on_post(p, zp), on_post(q, zq)
            n = unit(cross(sub(Q, P), unit(add(post_dir[p], post_dir[q]))))
            mid = mul(add(P, Q), 0.5)
            if dot(n, sub(mid, centre_at(mid[2]))) < 0:
                n = mul(n, -1.0)
            P2, Q2 = add(P, mul(n, D1)), add(Q, mul(n, D1))
            u = unit(sub(Q2, P2))
            ov = length[bid] - math.dist(P2, Q2)
            ln = Line(sub(P2, mul(u, ov * split)), add(Q2, mul(u, ov * (1 - split))), n, mul(n, -1.0))
            ln.crossings, ln.normal = (P2, Q2), n
            lines[bid] = ln
        kid, (m1, f1), (m3, f3), foot = spec["key"]
        a, b = lines[m1], lines[m3]
        K1 = add(a.between(f1), mul(a.normal, D2 - D1))
        K3 = add(b.between(f3), mul(b.normal, D2 - D1))
        n = unit(add(a.normal, b.normal))
        crossed = [m[0] for m in spec["members"]] + ([lay["sills"][face]] if face in lay["sills"] else [])
        mid = [m for m in crossed if m not in (m1, m3)]
        if mid:  # share the middle lap's depth error between the three laps (twisted faces)
            c = lines[mid[0]]
            for _ in range(3):
                e = dot(sub(closest_on(K1, K3, c.start, c.end), closest_on(c.start, c.end, K1, K3)), c.normal) - (D2 - D1)
                K1, K3 = add(K1, mul(n, -e / 2)), add(K3, mul(n, -e / 2))
        u = unit(sub(K3, K1))
        span = math.dist(K1, K3)
        d = mul(n, -1.0)
        if foot is None:  # stands on the platform
            foot = (K1[2] - half_height(u, n) - 0.5) / u[2]
            # comes in level (not rising into place): backed off along it, the foot stays above the platform
            d = unit((d[0], d[1], min(d[2], 0.0)))
        lines[kid] = Line(sub(K1, mul(u, foot)), add(K3, mul(u, length[kid] - span - foot)), n, d)

    # centre the box's plan in the cell
    xs = [v[0] for ln in lines.values() for v in (ln.start, ln.end)]
    ys = [v[1] for ln in lines.values() for v in (ln.start, ln.end)]
    dx = CENTRE[0] - (min(xs) + max(xs)) / 2
    dy = CENTRE[1] - (min(ys) + max(ys)) / 2
    for ln in lines.values():
        ln.shift((round(dx), round(dy), 0.0))
    return facts, lines


def parse_facts(name):
    f = FACTS[name]
    toks = f["beams"].split()
    beams = [dict(id=toks[i], method=METHOD[toks[i + 1]], gripper=toks[i + 2], length=float(toks[i + 3]))
             for i in range(0, len(toks), 4)]
    toks = f["joints"].split()
    joints = [(toks[i], toks[i + 1], None if toks[i + 2] == "-" else toks[i + 2]) for i in range(0, len(toks), 3)]
    tools = [tuple(t.split(":")) for t in f["tools"].split()]
    return dict(beams=beams, joints=joints, order=f["order"].split(), tools=tools)


def orient(facts, lines):
    """Choose each beam's start->end sense so that the most clamped joints agree with
    their clamp type (CL3: acute axes, CL3M: obtuse axes).

    Exact and small: the beams that are the earlier beam of some clamped joint (the
    sills and posts) are tried in every sense; each remaining beam then picks its
    own best sense, since those beams share no clamped joint with each other. Ties
    keep the construction's sense; of the two mirror-image optima (every beam
    reversed) the one with upright beams running upwards wins. Returns the number
    of disagreeing joints."""
    want = {"CL3": 1, "CL3M": -1}
    clamped = [(a, b, want[ct]) for a, b, ct in facts["joints"] if ct]
    core = sorted({a for a, _, _ in clamped}, key=lambda i: int(i[1:]))
    rest = sorted({b for _, b, _ in clamped} - set(core), key=lambda i: int(i[1:]))
    c = {(a, b): dot(lines[a].axis, lines[b].axis) for a, b, _ in clamped}

    def local(b, s):
        bad = {sb: sum(1 for x, y, w in clamped if y == b and w * s[x] * sb * c[x, y] <= 0) for sb in (1, -1)}
        return (1, bad[1]) if bad[1] <= bad[-1] else (-1, bad[-1])

    best = None
    for signs in itertools.product((1, -1), repeat=len(core) - 1):
        s = dict(zip(core, (1,) + signs))
        bad = sum(1 for x, y, w in clamped if x in s and y in s and w * s[x] * s[y] * c[x, y] <= 0)
        for b in rest:
            sb, nb = local(b, s)
            s[b] = sb
            bad += nb
        key = (bad, sum(1 for v in s.values() if v < 0))
        if best is None or key < best[0]:
            best = (key, s)
    s = best[1]
    # reversing every beam changes no angle: take the sense in which most upright beams run upwards
    upright = [bid for bid in s if abs(lines[bid].axis[2]) > 0.7]
    if sum(s[bid] * lines[bid].axis[2] for bid in upright) < 0:
        s = {bid: -v for bid, v in s.items()}
    for bid, sign in s.items():
        if sign < 0:
            ln = lines[bid]
            ln.start, ln.end = ln.end, ln.start
    return best[0][0]


def r(v, nd=3):
    return [round(float(x) + 0.0, nd) + 0.0 for x in v]


def design_dict(name):
    facts, lines = build_geometry(name)
    orient(facts, lines)
    beams = []
    for b in facts["beams"]:
        ln = lines[b["id"]]
        beams.append({
            "id": b["id"],
            "start": r(ln.start),
            "end": r(ln.end),
            "up": r(unit(ln.up), 6),
            "section": list(SECTION),
            "method": b["method"],
            "gripper_type": b["gripper"],
            "assembly_direction": r(unit(ln.direction), 6),
        })
    joints = [{"earlier": a, "later": b, "clamp_type": ct} for a, b, ct in facts["joints"]]
    types_used = {t for _, t in facts["tools"]}
    tools = []
    for k, (tid, ttype) in enumerate(facts["tools"]):
        tools.append({"id": tid, "type": ttype, "storage": {
            "origin": list(rack_slot(k)), "xaxis": [1.0, 0.0, 0.0], "yaxis": [0.0, -1.0, 0.0]}})
    return {
        "format": "robarch.design/1",
        "name": name,
        "units": "mm",
        "description": (f"{name}: one box of the CantiBox pavilion. Topology, methods, gripper and clamp "
                        "types, lengths, tools and fixed order from the case study; geometry designed by "
                        "robarch (tools/build_cantibox.py, docs/cantibox.md)."),
        "robot": {"builtin": "gantry-irb4600"},
        "pickup_station": {"origin": [8500.0, 3000.0, 900.0], "xaxis": [0.0, 1.0, 0.0], "yaxis": [1.0, 0.0, 0.0]},
        "tool_types": {k: v for k, v in TOOL_TYPES.items() if k in types_used},
        "tools": tools,
        "beams": beams,
        "joints": joints,
        "assembly_order": facts["order"],
    }


def dumps(d, indent=0):
    """JSON, two-space indents; a list or object holding no lists or objects stays on one
    line when it fits in 100 characters (points, frames' axes, joints, the order)."""
    if isinstance(d, (dict, list)):
        items = list(d.items()) if isinstance(d, dict) else list(d)
        leaf = all(not isinstance(v[1] if isinstance(d, dict) else v, (dict, list)) for v in items)
        if leaf:
            one = json.dumps(d, separators=(", ", ": "))
            if len(one) + indent <= 100:
                return one + ("\n" if indent == 0 else "")
        pad = " " * (indent + 2)
        if isinstance(d, dict):
            body = [f"{pad}{json.dumps(k)}: {dumps(v, indent + 2)}" for k, v in items]
            text = "{\n" + ",\n".join(body) + "\n" + " " * indent + "}"
        else:
            text = "[\n" + ",\n".join(pad + dumps(v, indent + 2) for v in items) + "\n" + " " * indent + "]"
        return text + ("\n" if indent == 0 else "")
    return json.dumps(d)


def report(name, path):
    """Load a written design and print the checks docs/cantibox.md reports."""
    sys.path.insert(0, str(ROOT))
    from robarch.design import load_design
    from robarch.design.contacts import pair_contact
    from robarch.errors import InputError

    try:
        design = load_design(path)
    except InputError as exc:
        print(f"{name}: {len(exc.problems)} problems")
        for p in exc.problems:
            print("   ", p)
        return
    ref = {b["id"]: b["length"] for b in parse_facts(name)["beams"]}
    worst = max(abs(b.length - ref[b.id]) / ref[b.id] for b in design.beams)
    joined = {frozenset(j.key) for j in design.joints}
    apart = [pair_contact(design.beam(j.earlier), design.beam(j.later)).distance for j in design.joints]
    clear = min((pair_contact(a, b).distance, a.id, b.id) for k, a in enumerate(design.beams)
                for b in design.beams[k + 1:] if frozenset((a.id, b.id)) not in joined)
    ranges = {t.id: t.angle_range_deg for t in design.tool_types if t.kind == "clamp"}
    margins = sorted((min(j.angle_deg - ranges[j.clamp_type][0], ranges[j.clamp_type][1] - j.angle_deg), j.earlier, j.later)
                     for j in design.clamped_joints())
    print(f"{name}: {len(design.warnings)} warnings; joints in contact {sum(d <= 1.0 for d in apart)}/{len(apart)}; "
          f"closest pair without a joint {clear[0]:.1f} mm ({clear[1]}-{clear[2]}); "
          f"worst length deviation {100 * worst:.3f} %")
    print(f"    clamped joints disagreeing {sum(m < 0 for m, _, _ in margins)}/{len(margins)}; "
          f"smallest margin {margins[0][0]:.1f} deg ({margins[0][1]}-{margins[0][2]})")
    for w in design.warnings:
        print("   ", w)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="load the written designs and print the checks")
    ap.add_argument("--only", help="one box name")
    args = ap.parse_args(argv)
    for name in LAYOUT:
        if args.only and name != args.only:
            continue
        path = OUT_DIR / f"{name}.json"
        path.write_text(dumps(design_dict(name)), encoding="utf-8")
        if args.check:
            report(name, path)


if __name__ == "__main__":
    main()
