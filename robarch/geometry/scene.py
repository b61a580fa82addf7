"""The world model: which objects are where, as boxes, built from a :class:`Design`.

A :class:`Scene` is an immutable collection of :class:`SceneObject` s — beams
(assembled at their final pose, or waiting at the pickup station), tools
(stored at their rack frame or placed on a joint) and the static environment
(ground platform, rack posts, pickup table). Objects carried by the robot are
not in the scene; they are :class:`~robarch.geometry.collision.Attached` to it.

:class:`Workcell` bundles a design with its robot model, kinematics and tool
models, and answers the geometric questions every planner asks: a beam's final
pose, a joint's frame, a clamp's placement on a joint, grasps, assembly
directions, and scenes for a given construction state.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from robarch.design.model import Beam, Design, Joint
from robarch.geometry.kinematics import Kinematics
from robarch.geometry.robot import RobotModel, robot_for_design
from robarch.geometry.tools import Box, Grasp, ToolModel, box, default_tool_models, grasp_poses, tool_model_for
from robarch.geometry.transforms import frame_matrix, inverse, pose

STATES = ("assembled", "pickup", "stored", "at_joint", "static")

#: scenes a work cell keeps (the most recently asked for), with their box arrays
SCENE_MEMO = 16

#: ground platform, rack and pickup table sizes (mm)
GROUND_EXTENT = (-3000.0, 13000.0, -4000.0, 9000.0)  # x0, x1, y0, y1
GROUND_THICKNESS = 200.0


@dataclass(frozen=True, slots=True, eq=False)
class SceneObject:
    id: str
    kind: str  # beam | tool | env
    state: str  # one of STATES
    pose: np.ndarray  # world pose of the object frame (beam: box centre; tool: attachment frame)
    boxes: tuple[Box, ...]  # in the object frame
    type: str | None = None
    joint: tuple[str, str] | None = None  # clamps at a joint
    _world: tuple | None = field(default=None, init=False, repr=False, compare=False)

    def world_arrays(self) -> tuple[tuple[str, ...], np.ndarray, np.ndarray, np.ndarray]:
        """Its boxes in the world: ``id/box`` names, centres (K, 3), rotations (K, 3, 3), half extents (K, 3);
        computed once (the object is immutable)."""
        if self._world is None:
            T = [self.pose @ b.pose for b in self.boxes]
            world = (tuple(f"{self.id}/{b.name}" for b in self.boxes),
                     np.asarray([t[:3, 3] for t in T], dtype=float).reshape(-1, 3),
                     np.asarray([t[:3, :3] for t in T], dtype=float).reshape(-1, 3, 3),
                     np.asarray([b.extents / 2 for b in self.boxes], dtype=float).reshape(-1, 3))
            object.__setattr__(self, "_world", world)
        return self._world


@dataclass(frozen=True, slots=True, eq=False)
class Scene:
    objects: tuple[SceneObject, ...]
    #: :meth:`world_arrays` and :meth:`world_aabb`, computed once (the scene is immutable)
    _arrays: tuple | None = field(default=None, init=False, repr=False, compare=False)
    _aabb: np.ndarray | None = field(default=None, init=False, repr=False, compare=False)
    _digest: bytes | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def ids(self) -> tuple[str, ...]:
        return tuple(o.id for o in self.objects)

    def get(self, object_id: str) -> SceneObject:
        for o in self.objects:
            if o.id == object_id:
                return o
        raise KeyError(object_id)

    def __contains__(self, object_id: str) -> bool:
        return any(o.id == object_id for o in self.objects)

    def with_object(self, obj: SceneObject) -> "Scene":
        """A scene with ``obj`` added, replacing any object of the same id."""
        return Scene(tuple(o for o in self.objects if o.id != obj.id) + (obj,))

    def without(self, *object_ids: str) -> "Scene":
        drop = set(object_ids)
        return Scene(tuple(o for o in self.objects if o.id not in drop))

    def world_boxes(self) -> list[tuple[str, str, np.ndarray, np.ndarray]]:
        """(object id, box name, extents, world pose) of every box."""
        return [(o.id, b.name, b.extents, o.pose @ b.pose) for o in self.objects for b in o.boxes]

    def world_arrays(self) -> tuple[tuple[str, ...], tuple[str, ...], np.ndarray, np.ndarray, np.ndarray]:
        """Every box in the world, from the objects' cached arrays: object ids, ``id/box`` names,
        centres (S, 3), rotations (S, 3, 3), half extents (S, 3); computed once per scene (read-only:
        every checker of the scene shares them)."""
        if self._arrays is None:
            wa = [o.world_arrays() for o in self.objects]
            objs = tuple(o.id for o in self.objects for _ in o.boxes)
            names = tuple(n for w in wa for n in w[0])
            if not wa:
                arrays = (objs, names, np.zeros((0, 3)), np.zeros((0, 3, 3)), np.zeros((0, 3)))
            else:
                arrays = (objs, names, np.concatenate([w[1] for w in wa]), np.concatenate([w[2] for w in wa]),
                          np.concatenate([w[3] for w in wa]))
            for a in arrays[2:]:
                a.flags.writeable = False
            object.__setattr__(self, "_arrays", arrays)
        assert self._arrays is not None
        return self._arrays

    def digest(self) -> bytes:
        """A digest of the scene's boxes (object ids, ``id/box`` names, centres, rotations, half extents, in
        order): two scenes with the same digest have the same boxes; computed once per scene."""
        if self._digest is None:
            objs, names, centre, rot, half = self.world_arrays()
            h = hashlib.blake2b(digest_size=20)
            for part in ("\x1f".join(objs), "\x1f".join(names)):
                h.update(part.encode())
                h.update(b"\x1e")
            for arr in (centre, rot, half):
                h.update(np.ascontiguousarray(arr, dtype=float).tobytes())
            object.__setattr__(self, "_digest", h.digest())
        assert self._digest is not None
        return self._digest

    def world_aabb(self) -> np.ndarray:
        """(S, 3) half extents of the world boxes' axis-aligned bounding boxes (about their centres);
        computed once per scene."""
        if self._aabb is None:
            _, _, _, rot, half = self.world_arrays()
            aabb = np.einsum("sij,sj->si", np.abs(rot), half)
            aabb.flags.writeable = False
            object.__setattr__(self, "_aabb", aabb)
        assert self._aabb is not None
        return self._aabb


@dataclass(frozen=True, slots=True, eq=False)
class ClampPlacement:
    """A clamp's place on a joint: the jaw frame (world) and the side its body sits on."""

    joint: tuple[str, str]
    side: int  # +1 / -1: body on the joint frame's +y / -y side
    jaw: np.ndarray  # (4, 4) world pose of the clamp's jaw frame


# ---------------------------------------------------------------------------------------------
# beam geometry


def beam_pose(beam: Beam) -> np.ndarray:
    """World pose of the beam's box centre (axes of the beam frame)."""
    return frame_matrix(beam.box_frame)


def beam_box(beam: Beam) -> Box:
    return Box("box", np.asarray(beam.extents, dtype=float), np.eye(4))


def _closest_points(p0, u, p1, v):
    """Closest points on segments p0 + s·u, p1 + t·v (s, t in [0, 1])."""
    w = p0 - p1
    a, b, c, d, e = u @ u, u @ v, v @ v, u @ w, v @ w
    den = a * c - b * b
    s = 0.0 if den < 1e-9 else float(np.clip((b * e - c * d) / den, 0, 1))
    t = float(np.clip((b * s + e) / c, 0, 1))
    s = float(np.clip((b * t - d) / a, 0, 1))
    return p0 + s * u, p1 + t * v


def joint_frame(earlier: Beam, later: Beam) -> np.ndarray:
    """The joint frame: origin on the contact plane, x along ``earlier``, z the contact normal (earlier → later)."""
    pe, ae = np.asarray(earlier.start, float), np.asarray(earlier.end, float) - np.asarray(earlier.start, float)
    pl, al = np.asarray(later.start, float), np.asarray(later.end, float) - np.asarray(later.start, float)
    ce, cl = _closest_points(pe, ae, pl, al)
    xe = ae / np.linalg.norm(ae)
    n = np.cross(xe, al / np.linalg.norm(al))
    if np.linalg.norm(n) < 1e-6:  # parallel beams: normal from one centreline to the other
        d = cl - ce
        n = d - (d @ xe) * xe
    if np.linalg.norm(n) < 1e-9:
        n = np.asarray(earlier.frame.zaxis, float)
    n = n / np.linalg.norm(n)
    if n @ (cl - ce) < 0:
        n = -n
    ey, ez = np.asarray(earlier.frame.yaxis, float), np.asarray(earlier.frame.zaxis, float)
    support = abs(n @ ey) * earlier.section[0] / 2 + abs(n @ ez) * earlier.section[1] / 2
    origin = ce + support * n
    x = xe - (xe @ n) * n
    x = x / np.linalg.norm(x)
    return pose(np.column_stack([x, np.cross(n, x), n]), origin)


def _box_corners(T: np.ndarray, extents) -> np.ndarray:
    """The eight corners (8, 3) of a box with centre pose ``T`` and full ``extents``."""
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    return (signs * np.asarray(extents, float) / 2) @ T[:3, :3].T + T[:3, 3]


def _lowest_point(jaw: np.ndarray, tm: ToolModel) -> float:
    """Lowest world z of a clamp's solids with its jaw frame at ``jaw`` (the platform top is z = 0)."""
    A = jaw @ tm.attach_in_jaw
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    return min(float(((signs * b.extents / 2) @ (A @ b.pose)[:3, :3].T + (A @ b.pose)[:3, 3])[:, 2].min()) for b in tm.boxes)


# ---------------------------------------------------------------------------------------------
# the work cell


@dataclass(frozen=True, slots=True, eq=False)
class Workcell:
    """A design with its robot, kinematics and tool models. Build with :meth:`from_design`."""

    design: Design
    model: RobotModel
    kin: Kinematics
    tool_models: Mapping[str, ToolModel] = field(default_factory=default_tool_models)
    #: scene objects that depend on the design only (assembled beams, stored tools, the environment),
    #: built once per cell by :meth:`scene`
    _objects: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @staticmethod
    def from_design(
        design: Design, *, model: RobotModel | None = None, tool_models: Mapping[str, ToolModel] | None = None
    ) -> "Workcell":
        m = model if model is not None else robot_for_design(design)
        return Workcell(design, m, Kinematics.from_model(m), dict(tool_models or default_tool_models()))

    # -- look-ups
    @property
    def order(self) -> tuple[str, ...]:
        return self.design.assembly_order or tuple(b.id for b in self.design.beams)

    def earlier_in_order(self, beam_id: str) -> tuple[str, ...]:
        o = self.order
        return o[: o.index(beam_id)]

    def tool(self, tool_id: str):
        for t in self.design.tools:
            if t.id == tool_id:
                return t
        raise KeyError(tool_id)

    def tool_model(self, tool_id: str) -> ToolModel:
        t = self.tool(tool_id)
        return tool_model_for(t.type, self.design.tool_type(t.type).kind, self.tool_models)

    def tools_of_type(self, type_id: str) -> tuple[str, ...]:
        return tuple(t.id for t in self.design.tools if t.type == type_id)

    def beam_pose(self, beam_id: str) -> np.ndarray:
        return beam_pose(self.design.beam(beam_id))

    def pickup_pose(self, beam_id: str) -> np.ndarray:
        """The beam's box-centre pose at the pickup station (centre on the station frame)."""
        return frame_matrix(self.design.pickup_station)

    def joint_frame(self, joint: Joint | tuple[str, str]) -> np.ndarray:
        e, l = joint.key if isinstance(joint, Joint) else joint
        return joint_frame(self.design.beam(e), self.design.beam(l))

    def joint(self, key: tuple[str, str]) -> Joint:
        for j in self.design.joints:
            if j.key == tuple(key):
                return j
        raise KeyError(key)

    def clamp_placements(self, joint: Joint | tuple[str, str]) -> tuple[ClampPlacement, ...]:
        """Both clamp placements on a joint (body on the joint frame's +y or -y side).

        Ordered: a placement that leaves the clamp's solids clear of the ground
        platform first (at a ground beam whose contact normal is horizontal one
        side puts the body under the beam); then the side where the later beam
        overhangs less.
        """
        key = joint.key if isinstance(joint, Joint) else tuple(joint)
        J = self.joint_frame(key)
        later = self.design.beam(key[1])
        ys = [(inverse(J) @ np.array([*p, 1.0]))[1] for p in (later.start, later.end)]
        reach = {s: max(s * y for y in ys) for s in (1, -1)}
        flip = pose(np.diag([-1.0, -1.0, 1.0]))
        jaws = {1: J, -1: J @ flip}
        tm = self._clamp_model_of(self.joint(key)) if any(j.key == key for j in self.design.joints) else None
        below = {s: (_lowest_point(jaws[s], tm) < -1.0) if tm is not None else False for s in (1, -1)}
        return tuple(ClampPlacement(key, s, jaws[s]) for s in sorted((1, -1), key=lambda s: (below[s], reach[s])))

    def clamp_retreat(
        self, placement: ClampPlacement, *, tool_model: ToolModel | None = None, distance: float = 200.0, margin: float = 10.0
    ) -> tuple[tuple[np.ndarray, float], ...]:
        """How a clamp leaves its finished joint: straight moves ``(world direction, mm)`` from the on-joint pose.

        1. **Off the earlier beam, along the later beam**: the guide plates
           straddle the later beam, so the one direction that keeps them clear of
           it is its axis; of its two senses, the one towards the body's side
           (jaw +y), which pulls the hook and the plates off the earlier beam.
           At least ``distance`` mm, longer where needed for the plates to pass
           the earlier beam's side face by ``margin``.
        2. **Away from the later beam**, along minus the contact normal, until
           the clamp's highest solid is ``margin`` below the later beam's lowest
           point (the body and arm already are).

        After both moves no solid of the clamp is over the earlier beam or
        level with the later beam. Attaching is the same path reversed. The
        lengths come from the joint's actual beams (sections turned about their
        axes, notch depth), measured in the placement's jaw frame.
        """
        tm = tool_model if tool_model is not None else self._clamp_model_of(self.joint(placement.joint))
        if tm is None or tm.jaw is None:
            raise ValueError(f"joint {placement.joint[0]}-{placement.joint[1]} has no clamp model")
        J = placement.jaw
        Ji = inverse(J)
        e, l = (self.design.beam(b) for b in placement.joint)
        ce = _box_corners(Ji @ beam_pose(e), np.asarray(e.extents, float))
        cl = _box_corners(Ji @ beam_pose(l), np.asarray(l.extents, float))
        cc = np.concatenate([_box_corners(tm.attach_in_jaw @ b.pose, b.extents) for b in tm.boxes])
        ax = np.asarray(l.end, float) - np.asarray(l.start, float)
        u = Ji[:3, :3] @ ax
        u[2] = 0.0
        if np.linalg.norm(u) < 1e-6 or abs(u[1]) < 1e-3 * np.linalg.norm(u):
            u = np.array([0.0, 1.0, 0.0])  # later beam along the earlier one: straight off the joint
        u = u / np.linalg.norm(u)
        if u[1] < 0:
            u = -u
        # the plates (lowest jaw y of the solids above the contact plane) must pass the earlier beam's side
        above = cc[:, 2] > 0.0
        y_min = float(cc[above, 1].min()) if above.any() else float(cc[:, 1].min())
        need = (float(ce[:, 1].max()) + margin - y_min) / u[1]
        d1 = max(float(distance), need)
        d2 = max(0.0, float(cc[:, 2].max()) - float(cl[:, 2].min()) + margin)
        R = J[:3, :3]
        out = [(R @ u, d1)]
        if d2 > 0:
            out.append((-R[:, 2], d2))
        return tuple(out)

    def _clamp_model_of(self, joint: Joint) -> ToolModel | None:
        if not joint.clamp_type:
            return None
        ids = self.tools_of_type(joint.clamp_type)
        if ids:
            return self.tool_model(ids[0])
        return tool_model_for(joint.clamp_type, "clamp", self.tool_models)

    def assembly_direction(self, beam_id: str) -> np.ndarray:
        """The beam's assembly direction (unit, world): declared, else minus the mean contact normal
        of its joints to earlier beams, else straight down."""
        b = self.design.beam(beam_id)
        if b.assembly_direction is not None:
            return np.asarray(b.assembly_direction, dtype=float)
        ns = [self.joint_frame(j)[:3, 2] for j in self.design.joints_into(beam_id)]
        if ns:
            d = -np.sum(ns, axis=0)
            if np.linalg.norm(d) > 1e-6:
                return d / np.linalg.norm(d)
        return np.array([0.0, 0.0, -1.0])

    def grasps(self, beam_id: str, gripper_type: str | None = None, *, offsets: tuple[float, ...] = (0.0,)) -> tuple[Grasp, ...]:
        """Grasps of a beam, the gripper on the most upward-facing face first (hanging robot)."""
        b = self.design.beam(beam_id)
        gt = gripper_type or b.gripper_type
        kind = self.design.tool_type(gt).kind if any(t.id == gt for t in self.design.tool_types) else "gripper"
        gm = tool_model_for(gt, kind, self.tool_models)
        R = self.beam_pose(beam_id)[:3, :3]
        faces = {"+z": R[:, 2], "-z": -R[:, 2], "+y": R[:, 1], "-y": -R[:, 1]}
        gs = grasp_poses(b.section, gm, offsets=offsets)
        return tuple(sorted(gs, key=lambda g: (-round(float(faces[g.face][2]), 6), g.flip, abs(g.offset))))

    # -- scenes
    def scene(
        self,
        *,
        assembled: Iterable[str] = (),
        clamps: Mapping[str, ClampPlacement] | None = None,
        on_robot: Iterable[str] = (),
        at_pickup: str | None = None,
        environment: bool = True,
    ) -> Scene:
        """The scene of a construction state.

        ``assembled``: beam ids at their final pose; ``clamps``: clamp id →
        placement on a joint; ``on_robot``: tool ids carried by the robot (left
        out of the scene); every other tool is stored at its rack frame;
        ``at_pickup``: a beam waiting at the pickup station.
        """
        clamps = dict(clamps or {})
        carried = set(on_robot)
        memo = self._objects
        objs: list[SceneObject] = []
        for bid in assembled:
            o = memo.get(("assembled", bid))
            if o is None:
                b = self.design.beam(bid)
                o = memo[("assembled", bid)] = SceneObject(bid, "beam", "assembled", beam_pose(b), (beam_box(b),))
            objs.append(o)
        if at_pickup is not None:
            o = memo.get(("pickup", at_pickup))
            if o is None:
                b = self.design.beam(at_pickup)
                o = memo[("pickup", at_pickup)] = SceneObject(b.id, "beam", "pickup", self.pickup_pose(b.id), (beam_box(b),))
            objs.append(o)
        for t in self.design.tools:
            if t.id in carried:
                continue
            if t.id in clamps:
                pl = clamps[t.id]
                # per placement object (placements are immutable; the memo holds them, so they stay the same objects)
                o = memo.get(("at_joint", t.id, pl))
                if o is None:
                    tm = self.tool_model(t.id)
                    o = memo[("at_joint", t.id, pl)] = SceneObject(t.id, "tool", "at_joint", pl.jaw @ tm.attach_in_jaw,
                                                                   tm.boxes, t.type, pl.joint)
                objs.append(o)
            else:
                o = memo.get(("stored", t.id))
                if o is None:
                    o = memo[("stored", t.id)] = SceneObject(t.id, "tool", "stored", frame_matrix(t.storage), self.tool_model(t.id).boxes, t.type)
                objs.append(o)
        if environment:
            if "environment" not in memo:
                memo["environment"] = self.environment()
            objs.extend(memo["environment"])
        # the last few scenes, by their objects: a checker of the same construction state reuses the scene and its
        # box arrays (Scene.world_arrays) instead of concatenating them again
        key = tuple(objs)
        recent = memo.setdefault("scenes", {})
        sc = recent.pop(key, None)
        if sc is None:
            sc = Scene(key)
            if len(recent) >= SCENE_MEMO:
                del recent[next(iter(recent))]
        recent[key] = sc  # most recent last
        return sc

    def environment(self) -> tuple[SceneObject, ...]:
        """Ground platform (top at z = 0), one rack post per stored tool, the pickup table."""
        x0, x1, y0, y1 = GROUND_EXTENT
        ground = box("platform", ((x0 + x1) / 2, (y0 + y1) / 2, -GROUND_THICKNESS / 2), (x1 - x0, y1 - y0, GROUND_THICKNESS))
        posts = []
        for t in self.design.tools:
            o = np.asarray(t.storage.origin, dtype=float)
            h = max(o[2] - 450.0, 50.0)  # a post beside the hanging tool, clear of it
            posts.append(box(f"post_{t.id}", (o[0], o[1] - 350.0, h / 2), (120.0, 120.0, h)))
        p = frame_matrix(self.design.pickup_station)
        sec = max((max(b.section) for b in self.design.beams), default=100.0)
        top = p[2, 3] - sec / 2 - 1.0
        table = []
        if top > 10:
            Tt = p.copy()
            Tt[2, 3] = top / 2
            table.append(SceneObject("pickup_table", "env", "static", Tt, (box("table", (0, 0, 0), (1200.0, 600.0, top)),)))
        return (
            SceneObject("platform", "env", "static", np.eye(4), (ground,)),
            *(SceneObject(b.name, "env", "static", np.eye(4), (b,)) for b in posts),
            *table,
        )
