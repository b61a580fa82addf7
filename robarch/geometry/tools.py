"""Tool solids: grippers, clamps and screwdrivers as named boxes around their frames.

Every tool is described in its **attachment frame** (the tool-changer
interface): origin where the robot's ``tool_interface`` frame sits when the tool
is locked on, z pointing from the changer into the tool. A stored tool has its
attachment frame at its storage frame (z down: the changer docks from above).

* Grippers grip a beam on one long face: the face lies at ``grasp_depth`` along
  z, the beam's axis along the gripper's ±x (:func:`grasp_poses`).
* Clamps carry a **jaw frame**: placed on a joint (see
  :func:`robarch.geometry.scene.joint_frame`) it has the origin on the contact
  plane of the two beams, x along the earlier beam, z along the contact normal
  (earlier → later), the clamp body on the +y side, beside the earlier beam.
  The clamp slides onto the earlier beam along -y (its attachment z): its hook
  bears on the earlier beam's side face and its two guide plates straddle the
  later beam. The robot interface sits on an arm offset along the earlier
  beam and below the contact plane, clear of the later beam (:func:`clamp_model`).

Sizes are millimetres and approximate the case-study tools.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from robarch.geometry.transforms import inverse, pose


@dataclass(frozen=True, slots=True, eq=False)
class Box:
    """A named box: full ``extents`` (3,), centre ``pose`` (4, 4) in its owner's frame."""

    name: str
    extents: np.ndarray
    pose: np.ndarray


def box(name: str, centre, extents) -> Box:
    return Box(name, np.asarray(extents, dtype=float), pose(None, centre))


@dataclass(frozen=True, slots=True, eq=False)
class ToolModel:
    type: str
    kind: str  # gripper | clamp | screwdriver
    boxes: tuple[Box, ...]  # in the attachment frame
    grasp_depth: float = 0.0  # grippers: the gripping face's distance along z
    jaw: np.ndarray | None = None  # clamps: jaw frame in the attachment frame

    @property
    def attach_in_jaw(self) -> np.ndarray:
        """Clamps: the attachment frame in the jaw frame."""
        if self.jaw is None:
            raise ValueError(f"tool type {self.type} has no jaw frame")
        return inverse(self.jaw)


def gripper_model(type_id: str, *, length: float, width: float = 200.0, height: float = 150.0, finger_depth: float = 80.0) -> ToolModel:
    fy = 50.0 + 5.0 + 15.0  # finger centres beside a 100 mm beam
    fx = length / 2 - 60.0
    boxes = (
        box("body", (0, 0, height / 2), (length, width, height)),
        *(
            box(f"finger{i}", (sx * fx, sy * fy, height + finger_depth / 2), (120.0, 30.0, finger_depth))
            for i, (sx, sy) in enumerate(((-1, -1), (-1, 1), (1, -1), (1, 1)))
        ),
    )
    return ToolModel(type_id, "gripper", boxes, grasp_depth=height)


def clamp_model(
    type_id: str,
    *,
    plate_offset: float = 150.0,
    interface_offset: float = 250.0,
    interface_depth: float = 150.0,
    side_clearance: float = 22.0,
    under_clearance: float = 50.0,
) -> ToolModel:
    """A clamp drawn in its jaw frame, then expressed in its attachment frame.

    In the jaw frame (x along the earlier beam, z the contact normal towards the
    later beam, the earlier beam in -50 ≤ y ≤ 50, -100 ≤ z ≤ 0 for a 100 mm
    section) the clamp is built to *fit* a finished joint without penetrating
    either beam:

    * the **jaw** — the hook beside the earlier beam's +y side face
      (``side_clearance`` mm off it, room for a section turned by up to ~20°
      about its axis) and the two guide plates that straddle the later beam at ``± plate_offset`` above the contact plane
      (z ≥ 2, over the earlier beam's top face, ending 40 mm past its axis);
    * the **body** and the **arm** with the robot interface, entirely beside
      the earlier beam (y beyond the hook) and at least ``under_clearance`` mm
      below the contact plane, so the later beam — notched into the earlier
      one by 20–40 mm and passing over the body — never meets them. The body
      ends 20 mm past the earlier beam's far face (z = -120), so two clamps on
      neighbouring faces of one beam, ~200 mm apart, can sit side by side.

    The robot interface is on the arm's outer face, ``interface_offset`` mm
    along the earlier beam and ``interface_depth`` mm below the contact plane;
    the attachment z is the jaw's -y. The clamp leaves a finished joint in two
    straight moves (:meth:`robarch.geometry.scene.Workcell.clamp_retreat`).
    """
    o, zi = float(interface_offset), -float(interface_depth)
    y0 = 50.0 + float(side_clearance)  # hook's inner face
    zt = -float(under_clearance)  # top of body, hook and arm
    yb = y0 + 20.0  # body's inner face
    yo = yb + 200.0  # body's (and the interface's) outer face
    arm_x0, arm_x1 = 150.0, o + 90.0
    pz = 2.0  # guide plates' underside, just above the earlier beam's top face
    in_jaw = (
        box("body", (0, (yb + yo) / 2, (zt - 120.0) / 2), (300, yo - yb, 120.0 + zt)),  # down to z = -120: 20 mm past a 100 mm beam
        box("hook", (0, (y0 + yb) / 2, (zt + zt - 60.0) / 2), (300, 20, 60)),
        box("guide0", (-plate_offset, (-40 + y0) / 2, pz + 60), (40, y0 + 40, 120)),
        box("guide1", (plate_offset, (-40 + y0) / 2, pz + 60), (40, y0 + 40, 120)),
        *((box("arm", ((arm_x0 + arm_x1) / 2, yo - 50, min(zi, zt - 80)), (arm_x1 - arm_x0, 100, 160)),) if arm_x1 > arm_x0 else ()),
    )
    # attachment frame on the arm's outer face, z into the clamp (-y of the jaw frame)
    A = np.eye(4)
    A[:3, :3] = np.column_stack([(1, 0, 0), (0, 0, 1), (0, -1, 0)])
    A[:3, 3] = (o, yo, min(zi, zt - 80))
    Ainv = inverse(A)
    boxes = tuple(Box(b.name, b.extents, Ainv @ b.pose) for b in in_jaw)
    return ToolModel(type_id, "clamp", boxes, jaw=Ainv)


def screwdriver_model(type_id: str) -> ToolModel:
    return ToolModel(type_id, "screwdriver", (box("body", (0, 0, 150), (150, 150, 300)),))


def default_tool_models() -> dict[str, ToolModel]:
    """The case-study tool types (a fresh dict: callers may extend it)."""
    return {
        "PG500": gripper_model("PG500", length=300.0),
        "PG1000": gripper_model("PG1000", length=500.0, height=160.0),
        "PG1500": gripper_model("PG1500", length=700.0, width=220.0, height=170.0),
        "SL1_G200": gripper_model("SL1_G200", length=260.0, width=240.0, height=200.0),
        "CL3": clamp_model("CL3", plate_offset=150.0),
        "CL3M": clamp_model("CL3M", plate_offset=170.0),
        "SL1": screwdriver_model("SL1"),
    }


def tool_model_for(type_id: str, kind: str, library: Mapping[str, ToolModel]) -> ToolModel:
    """The library's model of ``type_id``, else a default solid of its ``kind``."""
    if type_id in library:
        return library[type_id]
    if kind == "gripper":
        return gripper_model(type_id, length=500.0)
    if kind == "clamp":
        return clamp_model(type_id)
    return screwdriver_model(type_id)


@dataclass(frozen=True, slots=True, eq=False)
class Grasp:
    """How a gripper holds a beam: the beam's box-centre frame in the gripper's attachment frame."""

    face: str  # +y, -y, +z, -z: the beam face (local axes) the gripper sits on
    flip: bool  # gripper turned half a turn about its z
    offset: float  # along the beam axis from its centre (mm)
    beam_in_tool: np.ndarray  # (4, 4)

    @property
    def name(self) -> str:
        return f"{self.face}{'f' if self.flip else ''}{'' if self.offset == 0 else f'@{self.offset:+.0f}'}"


_FACES = {"+z": (0, 0, 1), "-z": (0, 0, -1), "+y": (0, 1, 0), "-y": (0, -1, 0)}


def grasp_poses(section: tuple[float, float], gripper: ToolModel, *, offsets: tuple[float, ...] = (0.0,)) -> tuple[Grasp, ...]:
    """Every grasp of a beam with ``section`` (width along local y, height along z)."""
    out = []
    xl = np.array([1.0, 0, 0])
    for face, n in _FACES.items():
        n = np.asarray(n, dtype=float)
        half = section[1] / 2 if face[1] == "z" else section[0] / 2
        MB = np.column_stack([xl, n, np.cross(xl, n)])
        for flip in (False, True):
            fx = np.array([-1.0 if flip else 1.0, 0, 0])
            mz = np.array([0, 0, -1.0])
            MA = np.column_stack([fx, mz, np.cross(fx, mz)])
            R = MA @ MB.T
            for off in offsets:
                # beam centre sits half a section behind the face; offset moves the grip along the beam
                t = np.array([0, 0, gripper.grasp_depth + half]) - R @ np.array([off, 0, 0])
                out.append(Grasp(face, flip, float(off), pose(R, t)))
    return tuple(out)
