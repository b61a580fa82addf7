"""Pictures of a scene or a plan step: PNG (pybullet's TinyRenderer, headless) and glTF (.glb, trimesh).

Both take the same inputs — a :class:`~robarch.geometry.scene.Scene` and,
optionally, a :class:`~robarch.geometry.collision.CollisionChecker` with a
configuration to draw the robot (links and attached objects) — and return
bytes (callers write them with :func:`robarch.io.write_tree`).
Lengths are converted from millimetres to metres for both formats.
"""

from __future__ import annotations

import struct
import zlib

import numpy as np

from robarch.geometry.collision import CollisionChecker
from robarch.geometry.scene import Scene

#: RGBA colours by object kind / state
COLOURS = {
    "assembled": (0.80, 0.62, 0.40, 1.0),
    "pickup": (0.90, 0.75, 0.50, 1.0),
    "stored": (0.35, 0.55, 0.80, 1.0),
    "at_joint": (0.90, 0.30, 0.25, 1.0),
    "static": (0.70, 0.70, 0.70, 1.0),
    "robot": (0.95, 0.55, 0.10, 1.0),
    "gantry": (0.45, 0.45, 0.50, 1.0),
    "attached_tool": (0.25, 0.65, 0.35, 1.0),
    "attached_beam": (0.95, 0.85, 0.45, 1.0),
}


def _boxes_mm(scene: Scene, checker: CollisionChecker | None, q) -> list[tuple[np.ndarray, np.ndarray, tuple]]:
    return [(ext, T, col) for ext, T, col, _ in _named_boxes(scene, checker, q)]


def _named_boxes(scene: Scene, checker: CollisionChecker | None, q) -> list[tuple[np.ndarray, np.ndarray, tuple, str]]:
    """(extents mm, pose mm, rgba, owner name) of everything to draw: scene objects by id, robot links as
    ``robot/<link>``, carried objects by id."""
    out = []
    for o in scene.objects:
        col = COLOURS.get(o.state, COLOURS["static"])
        for b in o.boxes:
            T = o.pose @ b.pose
            out.append((b.extents, T, col, o.id))
    if checker is not None and q is not None:
        kinds = {a.id: a.kind for a in checker.attached}
        for part, _, ext, T in checker.robot_world_boxes(q):
            if part in kinds:
                col = COLOURS["attached_beam" if kinds[part] == "beam" else "attached_tool"]
            elif part.startswith("gantry"):
                col = COLOURS["gantry"]
            else:
                col = COLOURS["robot"]
            out.append((ext, T, col, part if part in kinds else f"robot/{part}"))
    return out


def _quat(R: np.ndarray) -> list[float]:
    """xyzw quaternion of a rotation matrix."""
    m = R
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = np.sqrt(tr + 1.0) * 2
        w, x, y, z = 0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        w, x, y, z = (m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s
    elif m[1, 1] > m[2, 2]:
        s = np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        w, x, y, z = (m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s
    else:
        s = np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        w, x, y, z = (m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s
    return [float(x), float(y), float(z), float(w)]


def render_png(
    scene: Scene,
    *,
    checker: CollisionChecker | None = None,
    q: np.ndarray | None = None,
    width: int = 800,
    height: int = 600,
    target: tuple[float, float, float] = (3000.0, 2500.0, 1500.0),
    distance: float = 14000.0,
    yaw: float = 35.0,
    pitch: float = -30.0,
) -> bytes:
    """A PNG image of the scene (and the robot at ``q``) from pybullet's TinyRenderer in DIRECT mode.

    ``target`` and ``distance`` are millimetres; ``yaw``/``pitch`` degrees.
    """
    img = render_boxes(_boxes_mm(scene, checker, q), width=width, height=height, target=target, distance=distance, yaw=yaw, pitch=pitch)
    return encode_png(img)


def render_boxes(
    boxes,
    *,
    width: int = 800,
    height: int = 600,
    target: tuple[float, float, float] = (3000.0, 2500.0, 1500.0),
    distance: float = 14000.0,
    yaw: float = 35.0,
    pitch: float = -30.0,
    fov: float = 50.0,
) -> np.ndarray:
    """An (H, W, 3) uint8 image of boxes ``(extents mm, pose mm, rgba)`` (pybullet's TinyRenderer)."""
    import pybullet as pb

    cid = pb.connect(pb.DIRECT)
    try:
        for ext, T, col in boxes:
            ext = np.asarray(ext, dtype=float) / 1000.0
            vs = pb.createVisualShape(pb.GEOM_BOX, halfExtents=(ext / 2).tolist(), rgbaColor=list(col), physicsClientId=cid)
            pb.createMultiBody(baseMass=0, baseVisualShapeIndex=vs, basePosition=(np.asarray(T[:3, 3]) / 1000.0).tolist(),
                               baseOrientation=_quat(T[:3, :3]), physicsClientId=cid)
        view = pb.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=[v / 1000.0 for v in target], distance=distance / 1000.0, yaw=yaw, pitch=pitch, roll=0, upAxisIndex=2
        )
        proj = pb.computeProjectionMatrixFOV(fov=fov, aspect=width / height, nearVal=0.1, farVal=100.0)
        _, _, rgba, _, _ = pb.getCameraImage(width, height, view, proj, renderer=pb.ER_TINY_RENDERER, physicsClientId=cid)
    finally:
        pb.disconnect(cid)
    return np.reshape(np.asarray(rgba, dtype=np.uint8), (height, width, 4))[:, :, :3].copy()


def encode_png(rgb: np.ndarray) -> bytes:
    """Encode an (H, W, 3) uint8 image as PNG (zlib, no filter)."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")


def scene_glb(scene: Scene, *, checker: CollisionChecker | None = None, q: np.ndarray | None = None) -> bytes:
    """A binary glTF of the scene (and the robot at ``q``), metres, z up; a node per object (``b3``,
    ``c1``, ``platform``) and per robot link (``robot/link_3``), carried objects by their id."""
    import trimesh

    ts = trimesh.Scene()
    groups: dict[str, list] = {}
    for ext, T, col, name in _named_boxes(scene, checker, q):
        Tm = T.copy()
        Tm[:3, 3] = Tm[:3, 3] / 1000.0
        mesh = trimesh.creation.box(extents=np.asarray(ext) / 1000.0, transform=Tm)
        mesh.visual.face_colors = (np.asarray(col) * 255).astype(np.uint8)
        groups.setdefault(name, []).append(mesh)
    for name, meshes in groups.items():  # one node per object (b3, c1, robot/link_3), named after it
        mesh = meshes[0] if len(meshes) == 1 else trimesh.util.concatenate(meshes)
        ts.add_geometry(mesh, node_name=name, geom_name=name)
    return ts.export(file_type="glb")
