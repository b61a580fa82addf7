"""The design: beams, joints, tools, robot, optional order. Frozen values.

Units are millimetres and degrees throughout. A beam is a box: its local frame
has the origin at the start of the centerline, x along the centerline, y along
the section width and z along the section height.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

Vec3 = tuple[float, float, float]

METHODS = ("ground_connection", "clamped", "screwed")
TOOL_KINDS = ("gripper", "clamp", "screwdriver")


def sub(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(a: Vec3, b: Vec3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a: Vec3, b: Vec3) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a: Vec3) -> float:
    return math.sqrt(dot(a, a))


def unit(a: Vec3) -> Vec3:
    n = norm(a)
    return (a[0] / n, a[1] / n, a[2] / n)


@dataclass(frozen=True, slots=True)
class Frame:
    """A right-handed orthonormal frame: origin and x/y axes (z = x × y)."""

    origin: Vec3
    xaxis: Vec3
    yaxis: Vec3

    @property
    def zaxis(self) -> Vec3:
        return cross(self.xaxis, self.yaxis)

    def matrix(self) -> list[list[float]]:
        """4×4 homogeneous transform (row-major lists) from local to world."""
        x, y, z, o = self.xaxis, self.yaxis, self.zaxis, self.origin
        return [
            [x[0], y[0], z[0], o[0]],
            [x[1], y[1], z[1], o[1]],
            [x[2], y[2], z[2], o[2]],
            [0.0, 0.0, 0.0, 1.0],
        ]

    @staticmethod
    def from_axes(origin: Vec3, xaxis: Vec3, yhint: Vec3) -> "Frame":
        """Orthonormalise: x kept, y made orthogonal to x in the plane of ``yhint``."""
        x = unit(xaxis)
        d = dot(yhint, x)
        y = unit((yhint[0] - d * x[0], yhint[1] - d * x[1], yhint[2] - d * x[2]))
        return Frame(tuple(float(v) for v in origin), x, y)


@dataclass(frozen=True, slots=True)
class Beam:
    id: str
    frame: Frame
    length: float
    section: tuple[float, float]  # width (local y), height (local z)
    method: str
    gripper_type: str
    assembly_direction: Vec3 | None = None  # unit vector, world; None: derived by geometry

    @property
    def start(self) -> Vec3:
        return self.frame.origin

    @property
    def end(self) -> Vec3:
        o, x, n = self.frame.origin, self.frame.xaxis, self.length
        return (o[0] + n * x[0], o[1] + n * x[1], o[2] + n * x[2])

    @property
    def axis(self) -> Vec3:
        return self.frame.xaxis

    @property
    def center(self) -> Vec3:
        s, e = self.start, self.end
        return ((s[0] + e[0]) / 2, (s[1] + e[1]) / 2, (s[2] + e[2]) / 2)

    @property
    def box_frame(self) -> Frame:
        """Frame at the box centre (same axes as ``frame``)."""
        return Frame(self.center, self.frame.xaxis, self.frame.yaxis)

    @property
    def extents(self) -> Vec3:
        """Full box sizes along local x, y, z."""
        return (self.length, self.section[0], self.section[1])


@dataclass(frozen=True, slots=True)
class Joint:
    earlier: str
    later: str
    clamp_type: str | None  # resolved: declared or derived from the angle
    clamp_type_derived: bool = False
    angle_deg: float = 0.0  # angle between the two beams' axes (start→end), 0..180

    @property
    def key(self) -> tuple[str, str]:
        return (self.earlier, self.later)


@dataclass(frozen=True, slots=True)
class ToolType:
    id: str
    kind: str  # gripper | clamp | screwdriver
    angle_range_deg: tuple[float, float] | None = None  # clamps only


@dataclass(frozen=True, slots=True)
class Tool:
    id: str
    type: str
    storage: Frame


@dataclass(frozen=True, slots=True)
class Robot:
    builtin: str | None = "gantry-irb4600"
    urdf: str | None = None  # path, resolved against the design file's folder
    mount: str | None = None  # hang the URDF's arm under this built-in gantry (the URDF is an arm alone)
    arm: str | None = None  # multi-arm URDF: the arm planned with (its flange is <arm>_tool0); the others parked
    flange: str | None = None  # the flange link, if not tool0 / <arm>_tool0


@dataclass(frozen=True, slots=True)
class Design:
    name: str
    beams: tuple[Beam, ...]
    joints: tuple[Joint, ...]
    tool_types: tuple[ToolType, ...]
    tools: tuple[Tool, ...]
    robot: Robot
    pickup_station: Frame
    assembly_order: tuple[str, ...] | None = None
    units: str = "mm"
    source: str | None = field(default=None, compare=False)
    warnings: tuple = field(default=(), compare=False)  # Problems of severity "warning"

    # -- look-ups (small designs: linear scans are fine and keep the value frozen)
    def beam(self, beam_id: str) -> Beam:
        for b in self.beams:
            if b.id == beam_id:
                return b
        raise KeyError(beam_id)

    def tool_type(self, type_id: str) -> ToolType:
        for t in self.tool_types:
            if t.id == type_id:
                return t
        raise KeyError(type_id)

    def tools_of_kind(self, kind: str) -> tuple[Tool, ...]:
        kinds = {t.id: t.kind for t in self.tool_types}
        return tuple(t for t in self.tools if kinds.get(t.type) == kind)

    @property
    def grippers(self) -> tuple[Tool, ...]:
        return self.tools_of_kind("gripper")

    @property
    def clamps(self) -> tuple[Tool, ...]:
        return self.tools_of_kind("clamp")

    @property
    def screwdrivers(self) -> tuple[Tool, ...]:
        return self.tools_of_kind("screwdriver")

    def joints_into(self, beam_id: str) -> tuple[Joint, ...]:
        """Joints whose later beam is ``beam_id`` (the joints to earlier beams)."""
        return tuple(j for j in self.joints if j.later == beam_id)

    def clamped_joints(self) -> tuple[Joint, ...]:
        """Joints that need a clamp: later beam clamped and a clamp type resolved."""
        methods = {b.id: b.method for b in self.beams}
        return tuple(j for j in self.joints if methods[j.later] == "clamped" and j.clamp_type)


def joint_angle_deg(a: Beam, b: Beam) -> float:
    """Angle between the beams' axis vectors (start→end), in degrees, 0..180."""
    c = max(-1.0, min(1.0, dot(a.axis, b.axis)))
    return math.degrees(math.acos(c))


def derive_clamp_type(angle: float, tool_types: tuple[ToolType, ...]) -> str | None:
    """The first clamp type (in declaration order) whose range holds ``angle``."""
    for t in tool_types:
        if t.kind == "clamp" and t.angle_range_deg is not None:
            lo, hi = t.angle_range_deg
            if lo - 1e-9 <= angle <= hi + 1e-9:
                return t.id
    return None
