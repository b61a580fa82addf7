"""Seeded generator of designs nobody tuned the planner for.

``synthesize(kind, size, seed)`` builds a ``robarch.design/1`` document of
about ``size`` beams (whole modules of the kind, at least one) in one of five kinds:

``wall``
    stud walls: a ground plate, studs lapped onto its face (clamped), noggings
    between studs (clamped or screwed) and a head rail across every stud
    (screwed);
``portal``
    a grid of portal frames: a ground sill, two posts lapped onto it
    (clamped), a rail lapped onto both posts (clamped, two clamps at once) and
    a lintel resting on the post tops (screwed);
``tower``
    four-post towers: two sills, four posts, rings of rails at alternating
    levels (front/back along x, sides along y; clamped), lintels on the post
    tops and joists on the lintels (screwed);
``cell``
    a row of low boxes side by side (CantiBox-like cells along a long gantry);
``frame``
    random lap-jointed planar frames: a sill, posts at random spacing and
    heights, random braces between neighbouring posts and random members
    across the braces, each clamped or screwed where a clamp fits.

**Feasible by construction.** Every beam is 100 × 100 mm. Beams of one
planar frame lie in layers 100 mm apart along the frame's normal, so two
beams of neighbouring layers whose centerlines cross touch face to face (a
lap joint whose contact normal is the cross product of their axes, as the
clamp model expects). Each beam is declared with the beams it is meant to
rest on; the generator measures the contacts with the loader's own
:func:`robarch.design.contacts.pair_contact` and keeps a beam only if its
contacts are exactly those (a random placement that touches anything else is
drawn again; a regular one raises, which would be a bug). Joints are those
contacts, the earlier beam being the one placed first; the placement order is
the ``assembly_order``. A clamped beam has only lap joints with angles a clamp
type covers, at least 450 mm in the frame's plane from every other beam
near the clamp's layers, so the clamp body and its retreat have room. Layers
grow towards the side the robot works from, and each beam's
``assembly_direction`` points into its layer (ground beams and lintels: down).

**The cell.** The tool rack is the case study's (rows at y = -1500 and -2700,
z = 900, 1400 mm apart from x = 300), with one gripper per gripper type used,
as many clamps of each type as one beam needs at once (at least two) and one
screwdriver. The pickup station is 2500 mm past the structure in x. Where the
structure or the station leaves the built-in gantry's travel (x up to 10 m,
y up to 7 m) the design names a URDF, ``<name>.urdf`` beside it: the built-in
cell with longer gantry axes (:attr:`SynthDesign.urdf`).

Deterministic: the same (kind, size, seed) gives the same bytes
(:meth:`SynthDesign.files`). Library code: nothing is printed or written here;
``tools/synth.py`` writes the files.
"""

from __future__ import annotations

import json
import math
import random
from dataclasses import dataclass
from importlib import resources

import numpy as np

from robarch.design.contacts import TOUCH_TOLERANCE, pair_contact
from robarch.design.model import Beam, Frame, ToolType, derive_clamp_type, joint_angle_deg, unit

KINDS = ("wall", "portal", "tower", "cell", "frame")
MIN_SIZE, MAX_SIZE = 5, 400

SECTION = 100.0
#: in-plane room a clamp needs around its joint (mm from the joint point to other beams' faces)
CLAMP_ROOM = 450.0
#: the built-in gantry's travel (mm) and how far past the structure the pickup station sits
BUILTIN_X, BUILTIN_Y = (-1000.0, 10000.0), (-2500.0, 7000.0)
PICKUP_OFFSET = 2500.0

Vec = tuple[float, float, float]

TOOL_TYPES = {
    "PG500": {"kind": "gripper", "description": "parallel gripper, beams up to 1.2 m"},
    "PG1000": {"kind": "gripper", "description": "parallel gripper, beams up to 2.5 m"},
    "PG1500": {"kind": "gripper", "description": "parallel gripper, longer beams"},
    "CL3": {"kind": "clamp", "angle_range_deg": [25, 90]},
    "CL3M": {"kind": "clamp", "angle_range_deg": [90, 155]},
    "SL1": {"kind": "screwdriver"},
}


class SynthError(RuntimeError):
    """A regular generator placed a beam whose contacts differ from the ones it declared (a bug)."""


@dataclass(frozen=True, slots=True)
class SynthDesign:
    """A generated design: the document and, for a cell beyond the built-in gantry, its URDF."""

    kind: str
    size: int
    seed: int
    document: dict
    urdf: str | None = None

    @property
    def name(self) -> str:
        return self.document["name"]

    @property
    def beam_count(self) -> int:
        return len(self.document["beams"])

    def design_text(self) -> str:
        return json.dumps(self.document, indent=1) + "\n"

    def files(self) -> dict[str, str]:
        """File name → text: ``<name>.json`` and, where the design names one, ``<name>.urdf``."""
        out = {f"{self.name}.json": self.design_text()}
        if self.urdf is not None:
            out[f"{self.name}.urdf"] = self.urdf
        return out


def design_name(kind: str, size: int, seed: int) -> str:
    return f"synth_{kind}_{size}_s{seed}"


def synthesize(kind: str, size: int, seed: int = 0) -> SynthDesign:
    """A design of ``kind`` (one of :data:`KINDS`) with about ``size`` beams (whole modules, at
    least one), drawn from ``seed``."""
    if kind not in KINDS:
        raise ValueError(f"expected a kind in {', '.join(KINDS)}, found {kind!r}")
    if not MIN_SIZE <= size <= MAX_SIZE:
        raise ValueError(f"expected a size within [{MIN_SIZE}, {MAX_SIZE}], found {size}")
    rng = random.Random(f"robarch-synth:{kind}:{size}:{seed}")
    b = _Builder(rng)
    _GENERATORS[kind](b, size)
    name = design_name(kind, size, seed)
    doc, urdf = b.document(name, f"Generated by robarch.design.synth: kind {kind}, size {size}, seed {seed}.")
    return SynthDesign(kind, size, seed, doc, urdf)


# ---------------------------------------------------------------------------------------------
# the builder: beams with declared contacts, checked as they are placed


def _r(v: float) -> float:
    return round(float(v), 3) + 0.0


def _beam_value(bid: str, start: Vec, end: Vec, up: Vec) -> Beam:
    """The beam the loader builds from a start/end/up entry (same construction)."""
    axis = (end[0] - start[0], end[1] - start[1], end[2] - start[2])
    x = unit(axis)
    y = (up[1] * x[2] - up[2] * x[1], up[2] * x[0] - up[0] * x[2], up[0] * x[1] - up[1] * x[0])
    length = math.sqrt(sum(a * a for a in axis))
    return Beam(bid, Frame.from_axes(start, x, y), length, (SECTION, SECTION), "screwed", "PG1500")


@dataclass
class _Entry:
    id: str
    start: Vec
    end: Vec
    up: Vec
    method: str
    direction: Vec
    on: tuple[str, ...]
    value: Beam


class _Builder:
    def __init__(self, rng: random.Random):
        self.rng = rng
        self.beams: list[_Entry] = []
        self.by_id: dict[str, _Entry] = {}
        self._centers = np.zeros((0, 3))
        self._radii = np.zeros(0)

    def fresh_id(self) -> str:
        return f"b{len(self.beams)}"

    def contacts_of(self, value: Beam) -> tuple[set[str], bool]:
        """Ids of placed beams the box touches, and whether any pair overlaps."""
        if not self.beams:
            return set(), False
        c = np.asarray(value.center)
        r = 0.5 * float(np.linalg.norm(value.extents))
        near = np.nonzero(np.linalg.norm(self._centers - c, axis=1) <= self._radii + r + TOUCH_TOLERANCE + 1.0)[0]
        touched, overlap = set(), False
        for k in near:
            other = self.beams[int(k)].value
            con = pair_contact(other, value)
            if con.distance <= TOUCH_TOLERANCE + 1.0:  # 1 mm of margin beyond the loader's tolerance
                touched.add(other.id)
                overlap |= con.overlap
        return touched, overlap

    def try_add(self, start: Vec, end: Vec, *, on: tuple[str, ...], method: str, direction: Vec,
                up: Vec = (0.0, 0.0, 1.0)) -> str | None:
        """Place a beam if its contacts are exactly ``on`` (no overlap); its id, or None."""
        start = tuple(_r(v) for v in start)
        end = tuple(_r(v) for v in end)
        bid = self.fresh_id()
        value = _beam_value(bid, start, end, up)
        touched, overlap = self.contacts_of(value)
        if overlap or touched != set(on):
            return None
        e = _Entry(bid, start, end, up, method, direction, tuple(on), value)
        self.beams.append(e)
        self.by_id[bid] = e
        self._centers = np.vstack([self._centers, np.asarray(value.center)[None]])
        self._radii = np.append(self._radii, 0.5 * float(np.linalg.norm(value.extents)))
        return bid

    def add(self, start: Vec, end: Vec, **kw) -> str:
        bid = self.try_add(start, end, **kw)
        if bid is None:
            value = _beam_value("new", tuple(_r(v) for v in start), tuple(_r(v) for v in end), kw.get("up", (0, 0, 1)))
            touched, overlap = self.contacts_of(value)
            raise SynthError(f"beam from {start} to {end}: expected contacts {sorted(kw['on'])}, "
                             f"found {sorted(touched)}{' (overlapping)' if overlap else ''}")
        return bid

    # -- the document
    def document(self, name: str, description: str) -> tuple[dict, str | None]:
        beams, joints = [], []
        clamp_need: dict[str, int] = {}
        grippers: list[str] = []
        for e in self.beams:
            grip = _gripper_for(e.value.length)
            if grip not in grippers:
                grippers.append(grip)
            beams.append({"id": e.id, "start": list(e.start), "end": list(e.end), "up": list(e.up),
                          "section": [SECTION, SECTION], "method": e.method, "gripper_type": grip,
                          "assembly_direction": list(e.direction)})
            need: dict[str, int] = {}
            for other in e.on:
                joints.append({"earlier": other, "later": e.id})
                if e.method == "clamped":
                    ct = _clamp_type(self.by_id[other].value, e.value)
                    need[ct] = need.get(ct, 0) + 1
            for ct, n in need.items():
                clamp_need[ct] = max(clamp_need.get(ct, 0), n)
        tools: list[tuple[str, str]] = []
        for k, g in enumerate(sorted(grippers, key=list(TOOL_TYPES).index)):
            tools.append((f"g{k + 1}", g))
        n = 0
        for ct in ("CL3", "CL3M"):
            for _ in range(max(2, clamp_need[ct]) if ct in clamp_need else 0):
                n += 1
                tools.append((f"c{n}", ct))
        if any(e.method == "screwed" for e in self.beams):
            tools.append(("s1", "SL1"))
        used = {t for _, t in tools}
        tool_types = {k: dict(v) for k, v in TOOL_TYPES.items() if k in used}
        rack = [{"id": tid, "type": tt, "storage": {"origin": [300.0 + 1400.0 * (k // 2), -1500.0 - 1200.0 * (k % 2), 900.0],
                                                     "xaxis": [1.0, 0.0, 0.0], "yaxis": [0.0, -1.0, 0.0]}}
                for k, (tid, tt) in enumerate(tools)]
        pts = np.array([p for e in self.beams for p in (e.start, e.end)])
        lo, hi = pts.min(axis=0) - SECTION, pts.max(axis=0) + SECTION
        rack_x = max(r["storage"]["origin"][0] for r in rack)
        x_pick = _r(max(8500.0, float(hi[0]) + PICKUP_OFFSET))
        y_mid = (float(lo[1]) + float(hi[1])) / 2
        fits = x_pick + 1500.0 <= BUILTIN_X[1] and hi[1] <= BUILTIN_Y[1] - 500.0 and rack_x + 1500.0 <= BUILTIN_X[1]
        y_pick = 3000.0 if fits else _r(min(max(y_mid, 2500.0), float(hi[1]) - 2500.0))
        doc: dict = {
            "format": "robarch.design/1",
            "name": name,
            "units": "mm",
            "description": description,
            "robot": {"builtin": "gantry-irb4600"} if fits else {"urdf": f"{name}.urdf"},
            "pickup_station": {"origin": [x_pick, y_pick, 900.0], "xaxis": [0.0, 1.0, 0.0], "yaxis": [1.0, 0.0, 0.0]},
            "tool_types": tool_types,
            "tools": rack,
            "beams": beams,
            "joints": joints,
            "assembly_order": [e.id for e in self.beams],
        }
        urdf = None
        if not fits:
            x_hi = max(x_pick, rack_x) + 1500.0
            y_hi = max(BUILTIN_Y[1], float(hi[1]) + 1500.0, y_pick + 3000.0)
            urdf = gantry_urdf(x_hi, y_hi)
        return doc, urdf


def _gripper_for(length: float) -> str:
    return "PG500" if length <= 1200.0 else ("PG1000" if length <= 2500.0 else "PG1500")


#: the clamp types above as the design model reads them (derived clamp types come from their ranges)
_CLAMPS = tuple(ToolType(id=k, kind="clamp", angle_range_deg=tuple(float(a) for a in v["angle_range_deg"]))
                for k, v in TOOL_TYPES.items() if v["kind"] == "clamp")


def _clamp_type(a: Beam, b: Beam) -> str:
    """The clamp type the loader derives for the joint of ``a`` (earlier) and ``b`` (a clamped beam is only made
    where one covers the angle)."""
    ct = derive_clamp_type(joint_angle_deg(a, b), _CLAMPS)
    if ct is None:
        raise ValueError(f"no clamp type covers the joint {a.id}-{b.id}")
    return ct


def gantry_urdf(x_upper_mm: float, y_upper_mm: float) -> str:
    """The built-in cell's URDF with the gantry's x and y travel raised to the given upper limits (mm)."""
    text = resources.files("robarch.data").joinpath("robots/gantry_irb4600.urdf").read_text()
    lo_y = BUILTIN_Y[0] / 1000.0
    span_y = y_upper_mm / 1000.0 - lo_y
    subs = (
        ('<limit lower="-1.0" upper="10.0"', f'<limit lower="-1.0" upper="{x_upper_mm / 1000.0:.3f}"'),
        ('<limit lower="-2.5" upper="7.0"', f'<limit lower="-2.5" upper="{y_upper_mm / 1000.0:.3f}"'),
        ('<origin xyz="0 2.25 9.0" rpy="0 0 0"/>\n      <geometry><box size="0.5 12.0 0.6"/>',
         f'<origin xyz="0 {lo_y + span_y / 2:.3f} 9.0" rpy="0 0 0"/>\n      <geometry><box size="0.5 {span_y + 2.5:.3f} 0.6"/>'),
        ("<robot name=\"gantry_irb4600\">", "<robot name=\"gantry_irb4600_long\">"),
    )
    for old, new in subs:
        if text.count(old) != 1:
            raise SynthError(f"the built-in URDF changed: expected one {old!r}")
        text = text.replace(old, new)
    return text


# ---------------------------------------------------------------------------------------------
# planar frames in layers


@dataclass(frozen=True)
class _Plane:
    """A vertical plane: in-plane horizontal axis ``h``, the side the robot works from ``o``
    (layers grow along it), origin ``base`` (layer 0, u = 0, z = 0)."""

    base: Vec
    h: Vec
    o: Vec

    def at(self, u: float, z: float, layer: int) -> Vec:
        d = SECTION * layer
        return (self.base[0] + u * self.h[0] + d * self.o[0],
                self.base[1] + u * self.h[1] + d * self.o[1],
                z)

    @property
    def into(self) -> Vec:
        return (-self.o[0], -self.o[1], -self.o[2])


DOWN: Vec = (0.0, 0.0, -1.0)


def _layered(b: _Builder, p: _Plane, u0, z0, u1, z1, layer, *, on, method) -> str | None:
    return b.try_add(p.at(u0, z0, layer), p.at(u1, z1, layer), on=on, method=method, direction=p.into, up=p.o)


def _must(bid: str | None, what: str) -> str:
    if bid is None:
        raise SynthError(f"{what}: contacts differ from the declared ones")
    return bid


def _sill(b: _Builder, p: _Plane, u0: float, u1: float) -> str:
    return b.add(p.at(u0, 50.0, 0), p.at(u1, 50.0, 0), on=(), method="ground_connection", direction=DOWN, up=p.o)


def _post(b: _Builder, p: _Plane, u: float, height: float, on: tuple[str, ...], layer: int = 1) -> str:
    return _must(_layered(b, p, u, 10.0, u, height, layer, on=on, method="clamped"), "post")


def _lintel(b: _Builder, p: _Plane, u0: float, u1: float, top: float, on: tuple[str, ...], layer: int = 1) -> str:
    return b.add(p.at(u0, top + 50.0, layer), p.at(u1, top + 50.0, layer), on=on, method="screwed", direction=DOWN, up=p.o)


def _grid(n: int, pitch_x: float, pitch_y: float, *, x0: float = 500.0, y0: float = 800.0, width: float = 6000.0,
          depth: float = 6000.0) -> list[tuple[float, float]]:
    """``n`` slot origins, rows along x, within the built-in cell when they fit, square-ish beyond."""
    per_row = max(1, int(width // pitch_x))
    if math.ceil(n / per_row) * pitch_y > depth + 1e-9:
        per_row = max(per_row, math.ceil(math.sqrt(n * pitch_y / pitch_x)))
    return [(x0 + (k % per_row) * pitch_x, y0 + (k // per_row) * pitch_y) for k in range(n)]


# ---------------------------------------------------------------------------------------------
# kinds


def _portal(b: _Builder, size: int) -> None:
    rng = b.rng
    length = rng.uniform(1800.0, 2800.0)
    gap = rng.uniform(1100.0, 1600.0)
    n = max(1, size // 5)
    for x, y in _grid(n, length + gap, 2800.0):
        p = _Plane((x, y, 0.0), (1.0, 0.0, 0.0), (0.0, -1.0, 0.0))
        inset = rng.uniform(250.0, 400.0)
        height = rng.uniform(1600.0, 2400.0)
        rail = rng.uniform(0.45, 0.65) * height
        sill = _sill(b, p, 0.0, length)
        p1 = _post(b, p, inset, height, (sill,))
        p2 = _post(b, p, length - inset, height, (sill,))
        _must(_layered(b, p, 0.0, rail, length, rail, 2, on=(p1, p2), method="clamped"), "rail")
        _lintel(b, p, 0.0, length, height, (p1, p2))


def _wall(b: _Builder, size: int) -> None:
    rng = b.rng
    spacing = rng.uniform(850.0, 1100.0)
    gap = rng.uniform(1200.0, 1800.0)
    max_studs = rng.randint(3, 6)
    plans: list[int] = []  # studs per wall; a wall of s studs has 2 s + 1 beams
    left = size
    while left >= 5:
        s = min(max_studs, (left - 1) // 2)
        plans.append(s)
        left -= 2 * s + 1
    pitch = (max_studs - 1) * spacing + 2 * 350.0 + gap
    for (x, y), studs in zip(_grid(len(plans), pitch, 3000.0), plans):
        p = _Plane((x, y, 0.0), (1.0, 0.0, 0.0), (0.0, -1.0, 0.0))
        length = (studs - 1) * spacing + 2 * 350.0
        height = rng.uniform(1800.0, 2600.0)
        plate = _sill(b, p, 0.0, length)
        us = [350.0 + k * spacing for k in range(studs)]
        ids = [_post(b, p, u, height, (plate,)) for u in us]
        for k in range(studs - 1):
            z = height * (0.42 if k % 2 == 0 else 0.62)
            method = "clamped" if rng.random() < 0.6 else "screwed"
            _must(_layered(b, p, us[k] - 90.0, z, us[k + 1] + 90.0, z, 2, on=(ids[k], ids[k + 1]), method=method),
                  "nogging")
        _must(_layered(b, p, 0.0, height - 100.0, length, height - 100.0, 2, on=tuple(ids), method="screwed"), "head rail")


def _box(b: _Builder, x: float, y: float, width: float, depth: float, height: float, levels: list[float],
         joists: int) -> None:
    """Four posts on two sills, rings at ``levels`` (alternately front/back rails and side members),
    lintels on the post tops and ``joists`` joists across the lintels."""
    inset = 250.0
    front = _Plane((x, y, 0.0), (1.0, 0.0, 0.0), (0.0, -1.0, 0.0))
    back = _Plane((x, y + depth, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    s0 = _sill(b, front, 0.0, width)
    s1 = _sill(b, back, 0.0, width)
    us = (inset, width - inset)
    fp = [_post(b, front, u, height, (s0,)) for u in us]
    bp = [_post(b, back, u, height, (s1,)) for u in us]
    left = _Plane((x + inset, y, 0.0), (0.0, 1.0, 0.0), (-1.0, 0.0, 0.0))
    right = _Plane((x + width - inset, y, 0.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0))
    for k, z in enumerate(levels):
        if k % 2 == 0:
            _must(_layered(b, front, 0.0, z, width, z, 2, on=tuple(fp), method="clamped"), "front rail")
            _must(_layered(b, back, 0.0, z, width, z, 2, on=tuple(bp), method="clamped"), "back rail")
        else:
            span = (-SECTION - 60.0, depth + SECTION + 60.0)
            _must(_layered(b, left, span[0], z, span[1], z, 1, on=(fp[0], bp[0]), method="clamped"), "left member")
            _must(_layered(b, right, span[0], z, span[1], z, 1, on=(fp[1], bp[1]), method="clamped"), "right member")
    l0 = _lintel(b, front, 0.0, width, height, tuple(fp))
    l1 = _lintel(b, back, 0.0, width, height, tuple(bp))
    for k in range(joists):
        xj = x + inset + 150.0 + (width - 2 * inset - 300.0) * (k + 1) / (joists + 1)
        b.add((xj, y - SECTION - 60.0, height + 150.0), (xj, y + depth + SECTION + 60.0, height + 150.0),
              on=(l0, l1), method="screwed", direction=DOWN, up=(1.0, 0.0, 0.0))


def _levels(rng: random.Random, height: float, count: int) -> list[float]:
    lo, hi = 650.0, height - 450.0
    step = (hi - lo) / max(1, count - 1) if count > 1 else 0.0
    return [lo + k * step + (rng.uniform(-40.0, 40.0) if 0 < k < count - 1 else 0.0) for k in range(count)]


def _tower(b: _Builder, size: int) -> None:
    rng = b.rng
    width, depth = rng.uniform(1800.0, 2400.0), rng.uniform(1500.0, 2200.0)
    specs: list[tuple[int, int]] = []
    left = size
    while left >= 12 or not specs:  # a tower of l levels and j joists has 8 + 2 l + j beams
        levels = max(1, min(rng.randint(2, 4), (left - 8) // 2))
        joists = max(0, min(rng.randint(0, 2), left - 8 - 2 * levels))
        specs.append((levels, joists))
        left -= 8 + 2 * levels + joists
    for (x, y), (levels, joists) in zip(_grid(len(specs), width + 1800.0, depth + 3000.0), specs):
        height = rng.uniform(2600.0, 3400.0) if levels > 2 else rng.uniform(2000.0, 2800.0)
        _box(b, x, y, width, depth, height, _levels(rng, height, levels), joists)


def _cell(b: _Builder, size: int) -> None:
    rng = b.rng
    width, depth = rng.uniform(2200.0, 3000.0), rng.uniform(2000.0, 2800.0)
    height = rng.uniform(1800.0, 2400.0)
    joists = rng.randint(1, 2)
    per_box = 12 + joists
    n = max(1, round(size / per_box))
    gap = rng.uniform(1600.0, 2200.0)
    for k in range(n):
        levels = [height * rng.uniform(0.35, 0.45), height * rng.uniform(0.65, 0.75)]
        _box(b, 500.0 + k * (width + gap), 800.0, width, depth, height, levels, joists)


def _seg_point_distance(p: np.ndarray, a: np.ndarray, c: np.ndarray) -> float:
    d = c - a
    t = float(np.clip(np.dot(p - a, d) / max(np.dot(d, d), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * d)))


def _crossing(a0, a1, b0, b1) -> tuple[float, float] | None:
    """Parameters (s, t) where segments a and b (2-D) cross, or None."""
    a0, a1, b0, b1 = map(np.asarray, (a0, a1, b0, b1))
    da, db = a1 - a0, b1 - b0
    den = da[0] * db[1] - da[1] * db[0]
    if abs(den) < 1e-9:
        return None
    w = b0 - a0
    s = (w[0] * db[1] - w[1] * db[0]) / den
    t = (w[0] * da[1] - w[1] * da[0]) / den
    return (s, t) if 0.0 <= s <= 1.0 and 0.0 <= t <= 1.0 else None


class _PlanarFrame:
    """In-plane bookkeeping of one random frame: each beam's 2-D centerline and layer."""

    def __init__(self, b: _Builder, plane: _Plane):
        self.b, self.p = b, plane
        self.lines: dict[str, tuple[np.ndarray, np.ndarray, int]] = {}

    def add(self, u0, z0, u1, z1, layer, on, method) -> str | None:
        if method == "clamped" and not self._clamp_fits(u0, z0, u1, z1, layer, on):
            method = "screwed"
        bid = _layered(self.b, self.p, u0, z0, u1, z1, layer, on=on, method=method)
        if bid is not None:
            self.lines[bid] = (np.array([u0, z0]), np.array([u1, z1]), layer)
        return bid

    def _clamp_fits(self, u0, z0, u1, z1, layer, on) -> bool:
        a0, a1 = np.array([u0, z0]), np.array([u1, z1])
        d = unit((u1 - u0, 0.0, z1 - z0))
        for e in on:
            b0, b1, le = self.lines[e]
            x = _crossing(a0, a1, b0, b1)
            if x is None or le != layer - 1:
                return False
            db = unit((b1[0] - b0[0], 0.0, b1[1] - b0[1]))
            ang = math.degrees(math.acos(max(-1.0, min(1.0, d[0] * db[0] + d[2] * db[2]))))
            if not 30.0 <= ang <= 150.0:
                return False
            pt = a0 + x[0] * (a1 - a0)
            if pt[1] < 450.0:  # the clamp's body and arm reach below the joint
                return False
            for other, (c0, c1, lo) in self.lines.items():
                if other in on or lo < le - 1 or lo > layer:
                    continue
                if _seg_point_distance(pt, c0, c1) - SECTION / 2 < CLAMP_ROOM:
                    return False
        return True


def _frame(b: _Builder, size: int) -> None:
    rng = b.rng
    left = size
    slots = _grid(max(1, size // 8), 5400.0, 3000.0)
    for x, y in slots:
        if left < 5:
            break
        budget = min(left, rng.randint(6, 14))
        f = _PlanarFrame(b, _Plane((x, y, 0.0), (1.0, 0.0, 0.0), (0.0, -1.0, 0.0)))
        npost = rng.randint(2, 4)
        us = [300.0]
        for _ in range(npost - 1):
            us.append(us[-1] + rng.uniform(950.0, 1500.0))
        length = us[-1] + 300.0
        sill = _sill(b, f.p, 0.0, length)
        f.lines[sill] = (np.array([0.0, 50.0]), np.array([length, 50.0]), 0)
        heights = [rng.uniform(1700.0, 2600.0) for _ in us]
        posts = []
        for u, h in zip(us, heights):
            pid = _post(b, f.p, u, h, (sill,))
            f.lines[pid] = (np.array([u, 10.0]), np.array([u, h]), 1)
            posts.append((pid, u, h))
        count = 1 + npost
        braces: list[str] = []
        for _ in range(60):  # braces between neighbouring posts (layer 2)
            if count >= budget:
                break
            k = rng.randrange(npost - 1)
            (pa, ua, ha), (pb, ub, hb) = posts[k], posts[k + 1]
            za, zb = rng.uniform(500.0, ha - 200.0), rng.uniform(500.0, hb - 200.0)
            over = 90.0
            dx = ub - ua
            u0, u1 = ua - over, ub + over
            z0, z1 = za - (zb - za) * over / dx, zb + (zb - za) * over / dx
            if min(z0, z1) < 150.0:
                continue
            bid = f.add(u0, z0, u1, z1, 2, (pa, pb), "clamped" if rng.random() < 0.6 else "screwed")
            if bid is not None:
                braces.append(bid)
                count += 1
        for _ in range(80):  # members across two braces (layer 3)
            if count >= budget or len(braces) < 2:
                break
            ba, bb = rng.sample(braces, 2)
            pa, pb = _midpoint(f.lines[ba], rng), _midpoint(f.lines[bb], rng)
            d = pb - pa
            n = float(np.linalg.norm(d))
            if n < 400.0:
                continue
            ext = 120.0 / n
            q0, q1 = pa - ext * d, pb + ext * d
            if min(q0[1], q1[1]) < 150.0:
                continue
            bid = f.add(q0[0], q0[1], q1[0], q1[1], 3, (ba, bb), "clamped" if rng.random() < 0.5 else "screwed")
            if bid is not None:
                count += 1
        left -= count


def _midpoint(line, rng: random.Random) -> np.ndarray:
    a, c, _ = line
    return a + rng.uniform(0.3, 0.7) * (c - a)


_GENERATORS = {"wall": _wall, "portal": _portal, "tower": _tower, "cell": _cell, "frame": _frame}
