"""The exported program as values: plan actions → robot actions → movements.

A :class:`Program` is what every writer reads. It keeps the robot model and
kinematics (for validation) next to plain data: joint waypoints (mm for the
gantry's prismatic axes, rad for the arm), target frames of the robot's tool
interface (4×4, mm, world), I/O events, operator prompts and payloads.

Movement kinds (the reference process log's movement types, snake case):

=================================  ====================================================
``free``                           joint-space transit (RRT-Connect), a trajectory
``linear``                         straight Cartesian segment of the tool interface
``clamp_sync_linear``              linear segment while the clamps close their jaws
``screwdriver_sync_linear``        linear segment while the screwdrivers drive in
``digital_output``                 tool-changer / gripper outputs (set, wait for input)
``clamp_jaw``                      clamp jaw motion commanded over the clamps' outputs
``screwdriver``                    screwdrivers tighten (outputs only)
``set_payload``                    the held workpiece's mass changes
``operator``                       an operator step: prompt, then stop until confirmed
=================================  ====================================================
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from robarch.errors import Problem, RobarchError

MOTION_KINDS = ("free", "linear", "clamp_sync_linear", "screwdriver_sync_linear")
STEP_KINDS = ("digital_output", "clamp_jaw", "screwdriver", "set_payload", "operator")
KINDS = MOTION_KINDS + STEP_KINDS

#: speed classes: tool-interface speed (mm/s) and fraction of each joint's maximum velocity
SPEEDS: Mapping[str, tuple[float, float]] = {
    "transit": (1000.0, 0.5),
    "approach": (200.0, 0.2),
    "precise": (50.0, 0.05),
}

#: blend zone (mm) of intermediate waypoints per speed class; the last waypoint of a movement is always fine
ZONES: Mapping[str, float] = {"transit": 50.0, "approach": 5.0, "precise": 1.0}


class ExportError(RobarchError):
    """A plan cannot be turned into a robot program: located problems (movement ids, plan steps)."""

    def __init__(self, problems: list[Problem] | tuple[Problem, ...]):
        self.problems = tuple(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


class UnsupportedRobot(RobarchError):
    """A writer cannot drive this robot (e.g. URScript and external axes)."""


@dataclass(frozen=True, slots=True)
class IOEvent:
    """One I/O step: ``set`` an output, ``wait_input`` for an input value, or ``wait_time`` seconds."""

    kind: str  # set | wait_input | wait_time
    signal: str = ""
    value: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in ("set", "wait_input", "wait_time"):
            raise ValueError(f"unknown I/O event kind {self.kind!r}")


@dataclass(frozen=True, slots=True, eq=False)
class Movement:
    """One movement: a motion (``q`` waypoints) or a step (I/O, payload, operator).

    ``io`` runs before the motion (after it for steps without motion: they have
    none), ``io_after`` after the motion; ``zone`` is the blend of intermediate
    waypoints (mm), the last waypoint is a fine point and so is every waypoint
    index in ``fine`` (a corner whose blend the guarantee does not cover,
    :mod:`robarch.export.blend`).
    """

    id: str
    kind: str
    tag: str
    q: np.ndarray | None = None  # (K, dof) mm / rad
    target: np.ndarray | None = None  # (4, 4) tool-interface pose at the end, mm, world
    speed: str = ""
    zone: float = 0.0
    io: tuple[IOEvent, ...] = ()
    io_after: tuple[IOEvent, ...] = ()
    prompt: str = ""
    attached: tuple[str, ...] = ()
    payload_kg: float | None = None  # the new workpiece mass (set_payload)
    end_fine: bool = True
    fine: tuple[int, ...] = ()

    @property
    def is_motion(self) -> bool:
        return self.q is not None

    def zone_at(self, k: int) -> float:
        """The blend zone (mm) of waypoint ``k``: 0 (a fine point) for the last waypoint and the ``fine`` corners."""
        if self.q is None or k >= len(self.q) - 1 or k in self.fine:
            return 0.0
        return self.zone


@dataclass(frozen=True, slots=True, eq=False)
class RobotAction:
    """A robot action (the log's ``Action N``): the movements of one step of the process."""

    index: int
    name: str  # e.g. PickGripperFromStorage
    tag: str
    beam: str  # the beam whose assembly this action belongs to
    plan_index: int  # 0-based index of the plan action it expands
    plan_action: str  # "(name args ...)"
    movements: tuple[Movement, ...]

    @property
    def id(self) -> str:
        return f"A{self.index}"


@dataclass(frozen=True, slots=True, eq=False)
class Program:
    """An exported program. ``model``/``kin`` are the robot the joint values belong to."""

    design: str
    robot: str
    model: object  # robarch.geometry.RobotModel
    kin: object  # robarch.geometry.Kinematics
    home: np.ndarray
    actions: tuple[RobotAction, ...]
    beams: tuple[str, ...]  # assembly order as exported
    source: Mapping[str, object] = field(default_factory=dict)
    payloads: Mapping[str, float] = field(default_factory=dict)  # beam id -> mass kg

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(self.model.joint_names)

    @property
    def gantry_joints(self) -> tuple[int, ...]:
        return tuple(self.kin.gantry_joints)

    @property
    def arm_joints(self) -> tuple[int, ...]:
        return tuple(self.kin.arm_joints)

    def movements(self):
        """(action, movement) pairs in execution order."""
        for a in self.actions:
            for m in a.movements:
                yield a, m

    def actions_of(self, beam: str) -> tuple[RobotAction, ...]:
        return tuple(a for a in self.actions if a.beam == beam)

    def signals(self) -> tuple[str, ...]:
        """Every I/O signal, in order of first use."""
        seen: dict[str, None] = {}
        for _, m in self.movements():
            for e in (*m.io, *m.io_after):
                if e.signal:
                    seen.setdefault(e.signal, None)
        return tuple(seen)
