"""The whole plan as one animated glTF 2.0 binary (``.glb``), written with the standard library.

Nodes (names are the design's and the robot's):

* ``robarch`` — the root; it turns robarch's z-up world into glTF's y-up
  (rotation of -90° about x). Everything below it is in robarch's world
  frame, in metres.
* ``cell`` (``platform``), ``rack`` (one ``post_<tool>`` per tool),
  ``pickup`` (``pickup_table``) — the static environment.
* ``robot`` — the kinematic tree: a node per actuated joint named after it
  (``gantry_x`` … ``joint_6``) carrying that joint's motion, with the link it
  moves as its child ``robot/<link>`` (``robot/link_3``, ``robot/tool_interface``);
  fixed links hang directly under their parent link.
* ``beams`` (``b0`` …) and ``tools`` (``g1``, ``c1``, ``s1`` …) — one node per
  object, its transform in the world: held objects follow the tool interface,
  released ones stay where they were let go, hidden ones (a beam before the
  operator loads it) have scale 0.

Materials by kind (timber, robot, gantry, gripper, clamp, screwdriver,
platform, rack, pickup). One animation, ``plan``, covers the whole plan; its
time unit is the **robot minute** (the :class:`~robarch.export.timeline.Replay`'s
timeline: measured durations stretched over each action), so a viewer's
timeline reads as robot minutes. Joint channels interpolate linearly between
the program's waypoints (a single-axis rotation slerped is the joint angle
interpolated); object channels have keys every
:data:`~robarch.export.timeline.MAX_STEP_RAD` rad / ``MAX_STEP_MM`` mm of joint
motion while held. ``animations[0].extras`` and the root node's ``extras``
carry the per-step markers (``steps``: index, action, group, ``t0``/``t1`` in
minutes, beams, tools, certificate clearance).
"""

from __future__ import annotations

import json
import struct

import numpy as np

from robarch.export.timeline import Replay

#: RGBA by material kind
MATERIALS: dict[str, tuple[float, float, float, float]] = {
    "timber": (0.80, 0.62, 0.40, 1.0),
    "robot": (0.95, 0.55, 0.10, 1.0),
    "gantry": (0.45, 0.45, 0.50, 1.0),
    "gripper": (0.25, 0.65, 0.35, 1.0),
    "clamp": (0.85, 0.25, 0.20, 1.0),
    "screwdriver": (0.35, 0.45, 0.85, 1.0),
    "platform": (0.78, 0.78, 0.76, 1.0),
    "rack": (0.55, 0.55, 0.58, 1.0),
    "pickup": (0.60, 0.50, 0.40, 1.0),
}
#: rotation of the root node: robarch z-up → glTF y-up (-90° about x), xyzw
Z_UP_TO_Y_UP = (-np.sqrt(0.5), 0.0, 0.0, np.sqrt(0.5))
FORMAT = "robarch.replay/1"

_FLOAT, _USHORT, _UINT = 5126, 5123, 5125
_ARRAY, _ELEMENT = 34962, 34963


def quat(R: np.ndarray) -> np.ndarray:
    """xyzw unit quaternions of rotation matrices (..., 3, 3)."""
    R = np.asarray(R, dtype=float)
    m00, m11, m22 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    w = np.sqrt(np.maximum(0.0, 1 + m00 + m11 + m22)) / 2
    x = np.sqrt(np.maximum(0.0, 1 + m00 - m11 - m22)) / 2
    y = np.sqrt(np.maximum(0.0, 1 - m00 + m11 - m22)) / 2
    z = np.sqrt(np.maximum(0.0, 1 - m00 - m11 + m22)) / 2
    x = np.copysign(x, R[..., 2, 1] - R[..., 1, 2])
    y = np.copysign(y, R[..., 0, 2] - R[..., 2, 0])
    z = np.copysign(z, R[..., 1, 0] - R[..., 0, 1])
    q = np.stack([x, y, z, w], axis=-1)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _continuous(q: np.ndarray) -> np.ndarray:
    """Flip signs so consecutive quaternions are on the same hemisphere (slerp takes the short way)."""
    q = q.copy()
    for i in range(1, len(q)):
        if np.dot(q[i], q[i - 1]) < 0:
            q[i] = -q[i]
    return q


def box_mesh(extents, T: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(positions (24, 3), normals (24, 3), triangle indices (36,)) of a box with flat faces."""
    h = np.asarray(extents, dtype=float) / 2
    pos, nor, idx = [], [], []
    for axis in range(3):
        for sgn in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sgn
            u, v = [a for a in range(3) if a != axis]
            corners = []
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = np.zeros(3)
                p[axis], p[u], p[v] = sgn * h[axis], a * h[u], b * h[v]
                corners.append(p)
            base = len(pos)
            # counter-clockwise seen from outside
            order = (0, 1, 2, 0, 2, 3) if np.dot(np.cross(corners[1] - corners[0], corners[2] - corners[0]), n) > 0 else (0, 2, 1, 0, 3, 2)
            pos.extend(corners)
            nor.extend([n] * 4)
            idx.extend(base + k for k in order)
    P = np.asarray(pos) @ T[:3, :3].T + T[:3, 3]
    N = np.asarray(nor) @ T[:3, :3].T
    return P, N, np.asarray(idx, dtype=np.uint32)


class _Builder:
    """Buffer, buffer views and accessors of one GLB."""

    def __init__(self) -> None:
        self.bin = bytearray()
        self.views: list[dict] = []
        self.accessors: list[dict] = []

    def view(self, data: bytes, target: int | None = None) -> int:
        while len(self.bin) % 4:
            self.bin.append(0)
        v = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if target is not None:
            v["target"] = target
        self.bin.extend(data)
        self.views.append(v)
        return len(self.views) - 1

    def accessor(self, arr: np.ndarray, kind: str, *, target: int | None = None, minmax: bool = False) -> int:
        if arr.dtype.kind == "u":
            ctype = _UINT
            a = np.ascontiguousarray(arr, dtype=np.uint32)
        else:
            ctype = _FLOAT
            a = np.ascontiguousarray(arr, dtype=np.float32)
        comps = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[kind]
        acc = {"bufferView": self.view(a.tobytes(), target), "componentType": ctype, "count": int(a.size // comps), "type": kind}
        if minmax:
            flat = a.reshape(-1, comps)
            acc["min"] = [float(x) for x in flat.min(axis=0)]
            acc["max"] = [float(x) for x in flat.max(axis=0)]
        self.accessors.append(acc)
        return len(self.accessors) - 1


def f32_times(t: np.ndarray) -> np.ndarray:
    """Times as float32 values (returned as float64), strictly increasing: a key whose float32 time
    equals the previous one's replaces it (the later key wins)."""
    return np.asarray(t, dtype=np.float32).astype(np.float64)


def _dedupe(t: np.ndarray, *values: np.ndarray) -> tuple[np.ndarray, ...]:
    t32 = f32_times(t)
    keep = np.ones(len(t32), dtype=bool)
    keep[:-1] = t32[1:] > t32[:-1]
    return (t32[keep], *(v[keep] for v in values))


def _object_keys(replay: Replay, track, key_t: np.ndarray, key_q: np.ndarray):
    """(times, world poses (K, 4, 4) mm, visible times, visible flags) of one object."""
    ts: list[float] = []
    Ts: list[np.ndarray] = []
    vis_t: list[float] = []
    vis: list[float] = []
    ti = replay.program.model.link_index(replay.program.model.tool_interface)
    for s in track.segments:
        if s.mode == "held":
            inside = (key_t > s.t0) & (key_t < s.t1)
            tt = np.concatenate([[s.t0], key_t[inside], [s.t1]])
            qq = np.concatenate([replay.q_at(s.t0)[None], key_q[inside], replay.q_at(s.t1)[None]])
            F = replay.program.model.fk(qq)[:, ti]
            ts.extend(tt.tolist())
            Ts.extend(F @ s.pose)
        else:
            ts.extend([s.t0, s.t1])
            Ts.extend([s.pose, s.pose])
        v = 0.0 if s.mode == "hidden" else 1.0
        if not vis or vis[-1] != v:
            vis_t.append(s.t0)
            vis.append(v)
    t = np.asarray(ts)
    T = np.asarray(Ts)
    # a jump at a segment boundary (equal times, different poses): the later key a moment later
    eps = 1e-4
    for i in range(1, len(t)):
        if t[i] <= t[i - 1]:
            t[i] = t[i - 1] + (0.0 if np.allclose(T[i], T[i - 1], atol=1e-6) else eps)
    keep = np.ones(len(t), dtype=bool)
    keep[1:] = t[1:] > t[:-1]
    t, T = t[keep], T[keep]
    vt, vv = np.asarray(vis_t), np.asarray(vis)
    return t, T, vt, vv


def gltf_document(replay: Replay, cell) -> tuple[dict, bytes]:
    """The glTF JSON and the binary buffer of a replay."""
    from robarch.geometry.scene import beam_box  # noqa: F401  (geometry is heavy)

    prog = replay.program
    model = prog.model
    b = _Builder()
    mat_index = {k: i for i, k in enumerate(MATERIALS)}
    materials = [{"name": k, "pbrMetallicRoughness": {"baseColorFactor": list(c), "metallicFactor": 0.1, "roughnessFactor": 0.8}}
                 for k, c in MATERIALS.items()]
    meshes: list[dict] = []
    nodes: list[dict] = []

    def mesh(name: str, parts: list[tuple[object, np.ndarray, str]]) -> int:
        """A mesh of boxes ``(extents, pose in the node frame (mm), material)``, one primitive per material."""
        prims = []
        for mat in dict.fromkeys(p[2] for p in parts):
            P, N, I = [], [], []
            for ext, T, m in parts:
                if m != mat:
                    continue
                Tm = np.array(T, dtype=float)
                Tm[:3, 3] /= 1000.0
                p, n, i = box_mesh(np.asarray(ext, dtype=float) / 1000.0, Tm)
                I.append(i + sum(len(x) for x in P))
                P.append(p)
                N.append(n)
            prims.append({
                "attributes": {"POSITION": b.accessor(np.concatenate(P), "VEC3", target=_ARRAY, minmax=True),
                               "NORMAL": b.accessor(np.concatenate(N), "VEC3", target=_ARRAY)},
                "indices": b.accessor(np.concatenate(I).astype(np.uint32), "SCALAR", target=_ELEMENT),
                "material": mat_index[mat],
            })
        meshes.append({"name": name, "primitives": prims})
        return len(meshes) - 1

    def node(name: str, **kw) -> int:
        nodes.append({"name": name, **{k: v for k, v in kw.items() if v is not None}})
        return len(nodes) - 1

    def trs(T: np.ndarray) -> dict:
        return {"translation": [float(x) / 1000.0 for x in T[:3, 3]], "rotation": [float(x) for x in quat(T[:3, :3])]}

    # environment
    env_children: dict[str, list[int]] = {"cell": [], "rack": [], "pickup": []}
    for o in cell.environment():
        group = "rack" if o.id.startswith("post_") else "pickup" if o.id == "pickup_table" else "cell"
        mat = {"cell": "platform", "rack": "rack", "pickup": "pickup"}[group]
        m = mesh(o.id, [(bx.extents, o.pose @ bx.pose, mat) for bx in o.boxes])
        env_children[group].append(node(o.id, mesh=m))
    env_nodes = [node(g, children=c) for g, c in env_children.items() if c]

    # robot: joint nodes (animated) and link nodes (meshes)
    shapes_of: dict[int, list] = {}
    for s in model.shapes:
        shapes_of.setdefault(s.link_index, []).append(s)
    n_links = len(model.link_names)
    link_node = [-1] * n_links
    top_of_link = [-1] * n_links  # the node that hangs under the parent link (joint node or link node)
    prism = np.asarray(model.link_prismatic, dtype=bool)
    for i in range(n_links):
        name = model.link_names[i]
        parts = [(s.extents, s.local, "gantry" if prism[i] or _moved_by_prismatic_only(model, i) else "robot")
                 for s in shapes_of.get(i, [])]
        m = mesh(f"robot/{name}", parts) if parts else None
        j = int(model.link_joint[i])
        if j >= 0:
            ln = node(f"robot/{name}", mesh=m)
            O = model.link_origin[i]
            jn = node(model.joint_names[j], children=[ln], **trs(O), extras={"joint": model.joint_names[j], "link": name})
            link_node[i], top_of_link[i] = ln, jn
        else:
            ln = node(f"robot/{name}", mesh=m, **trs(model.link_origin[i]))
            link_node[i] = top_of_link[i] = ln
    for i in range(n_links):
        p = int(model.link_parent[i])
        if p >= 0:
            nodes[link_node[p]].setdefault("children", []).append(top_of_link[i])
    roots = [top_of_link[i] for i in range(n_links) if model.link_parent[i] < 0]
    robot_node = node("robot", children=roots)

    # objects
    kinds = {"beam": "timber", "gripper": "gripper", "clamp": "clamp", "screwdriver": "screwdriver"}
    obj_nodes: dict[str, int] = {}
    for oid, tr in replay.tracks.items():
        m = mesh(oid, [(bx.extents, bx.pose, kinds.get(tr.kind, "rack")) for bx in tr.boxes])
        first = tr.segments[0]
        P0 = first.pose if first.mode != "held" else replay.interface_pose(replay.q_at(first.t0)) @ first.pose
        obj_nodes[oid] = node(oid, mesh=m, **trs(P0), extras={"kind": tr.kind, "type": tr.type})
    beams_node = node("beams", children=[obj_nodes[k] for k, t in replay.tracks.items() if t.kind == "beam"])
    tools_node = node("tools", children=[obj_nodes[k] for k, t in replay.tracks.items() if t.kind != "beam"])

    # animation
    samplers: list[dict] = []
    channels: list[dict] = []

    def channel(node_index: int, path: str, t_acc: int, values: np.ndarray, kind: str, interp: str = "LINEAR") -> None:
        samplers.append({"input": t_acc, "output": b.accessor(values, kind), "interpolation": interp})
        channels.append({"sampler": len(samplers) - 1, "target": {"node": node_index, "path": path}})

    # joints: the program's keys, subdivided only where a revolute step is near half a turn (slerp's short way)
    kt, kq = replay.keys(max_rad=1.0, max_mm=1e12)
    kt, kq = _dedupe(kt, kq)
    t_acc = b.accessor(kt, "SCALAR", minmax=True)
    for i in range(n_links):
        j = int(model.link_joint[i])
        if j < 0:
            continue
        O = model.link_origin[i]
        axis = np.asarray(model.link_axis[i], dtype=float)
        if prism[i]:
            tvals = O[:3, 3][None] + (kq[:, j:j + 1] * axis[None]) @ O[:3, :3].T
            channel(top_of_link[i], "translation", t_acc, tvals / 1000.0, "VEC3")
        else:
            from robarch.geometry.transforms import axis_angle_batch

            R = O[:3, :3][None] @ axis_angle_batch(axis, kq[:, j])
            channel(top_of_link[i], "rotation", t_acc, _continuous(quat(R)), "VEC4")
    # objects: world poses, keys dense while held
    ot, oq = replay.keys()
    for oid, tr in replay.tracks.items():
        t, T, vt, vv = _object_keys(replay, tr, ot, oq)
        t, T = _dedupe(t, T)
        acc = b.accessor(t, "SCALAR", minmax=True)
        channel(obj_nodes[oid], "translation", acc, T[:, :3, 3] / 1000.0, "VEC3")
        channel(obj_nodes[oid], "rotation", acc, _continuous(quat(T[:, :3, :3])), "VEC4")
        vt, vv = _dedupe(vt, vv)
        channel(obj_nodes[oid], "scale", b.accessor(vt, "SCALAR", minmax=True), np.repeat(vv[:, None], 3, axis=1), "VEC3", "STEP")

    markers = replay_markers(replay)
    root = node("robarch", children=[*env_nodes, robot_node, beams_node, tools_node], rotation=list(Z_UP_TO_Y_UP), extras=markers)
    doc = {
        "asset": {"version": "2.0", "generator": "robarch export --format gltf"},
        "scene": 0,
        "scenes": [{"name": prog.design, "nodes": [root]}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "animations": [{"name": "plan", "channels": channels, "samplers": samplers, "extras": markers}],
        "buffers": [{"byteLength": 0}],
        "bufferViews": b.views,
        "accessors": b.accessors,
    }
    while len(b.bin) % 4:
        b.bin.append(0)
    doc["buffers"][0]["byteLength"] = len(b.bin)
    return doc, bytes(b.bin)


def _moved_by_prismatic_only(model, i: int) -> bool:
    while i >= 0:
        if int(model.link_joint[i]) >= 0 and not model.link_prismatic[i]:
            return False
        i = int(model.link_parent[i])
    return True


def replay_markers(replay: Replay) -> dict:
    """The timeline's metadata: time unit, totals and per-step markers (times as float32 values)."""
    f = lambda x: float(np.float32(x))  # noqa: E731  (the times a glTF accessor holds)
    return {
        "format": FORMAT,
        "design": replay.program.design,
        "time_unit": "min",
        "time_source": replay.time_source,
        "plan_minutes": round(replay.plan_minutes, 6),
        "duration_minutes": f(replay.duration),
        "up_axis": "z (the root node turns it to glTF's y-up)",
        "length_unit": "m",
        "steps": [
            {"step": s.index, "action": s.action, "group": s.group, "t0": f(s.t0), "t1": f(s.t1),
             "minutes": round(s.minutes, 4), "beams": list(s.beams), "tools": list(s.tools),
             "clearance_mm": s.clearance_mm}
            for s in replay.steps
        ],
    }


def glb_bytes(doc: dict, binary: bytes) -> bytes:
    """A GLB container: header, JSON chunk (space-padded), BIN chunk (zero-padded)."""
    js = json.dumps(doc, separators=(",", ":"), allow_nan=False).encode("utf-8")
    js += b" " * (-len(js) % 4)
    binary = binary + b"\x00" * (-len(binary) % 4)
    total = 12 + 8 + len(js) + 8 + len(binary)
    return (struct.pack("<4sII", b"glTF", 2, total) + struct.pack("<I4s", len(js), b"JSON") + js
            + struct.pack("<I4s", len(binary), b"BIN\x00") + binary)


def write_gltf(replay: Replay, cell) -> dict[str, bytes]:
    """``{<design>.glb: bytes}`` of the whole plan."""
    doc, binary = gltf_document(replay, cell)
    return {f"{replay.program.design}.glb": glb_bytes(doc, binary)}
