"""Pictures of a scene or a plan step: PNG (pybullet's TinyRenderer, headless) and glTF (.glb, trimesh).

Both take the same inputs — a :class:`~robarch.geometry.scene.Scene` and,
optionally, a :class:`~robarch.geometry.collision.CollisionChecker` with a
configuration to draw the robot (links and attached objects) — and return
bytes; :func:`write_atomic` stores them without leaving a half-written file.
Lengths are converted from millimetres to metres for both formats.
"""

from __future__ import annotations

import os
import struct
import tempfile
import zlib
from pathlib import Path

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


def _boxes(scene: Scene, checker: CollisionChecker | None, q) -> list[tuple[np.ndarray, np.ndarray, tuple]]:
    """(extents m, pose with metres, rgba) of everything to draw."""
    out = []
    for o in scene.objects:
        col = COLOURS.get(o.state, COLOURS["static"])
        for b in o.boxes:
            T = o.pose @ b.pose
            out.append((b.extents, T, col))
    if checker is not None and q is not None:
        kinds = {a.id: a.kind for a in checker.attached}
        for part, _, ext, T in checker.robot_world_boxes(q):
            if part in kinds:
                col = COLOURS["attached_beam" if kinds[part] == "beam" else "attached_tool"]
            elif part.startswith("gantry"):
                col = COLOURS["gantry"]
            else:
                col = COLOURS["robot"]
            out.append((ext, T, col))
    res = []
    for ext, T, col in out:
        Tm = T.copy()
        Tm[:3, 3] = Tm[:3, 3] / 1000.0
        res.append((np.asarray(ext) / 1000.0, Tm, col))
    return res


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
    import pybullet as pb

    cid = pb.connect(pb.DIRECT)
    try:
        for ext, T, col in _boxes(scene, checker, q):
            vs = pb.createVisualShape(pb.GEOM_BOX, halfExtents=(ext / 2).tolist(), rgbaColor=list(col), physicsClientId=cid)
            pb.createMultiBody(baseMass=0, baseVisualShapeIndex=vs, basePosition=T[:3, 3].tolist(), baseOrientation=_quat(T[:3, :3]), physicsClientId=cid)
        view = pb.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=[v / 1000.0 for v in target], distance=distance / 1000.0, yaw=yaw, pitch=pitch, roll=0, upAxisIndex=2
        )
        proj = pb.computeProjectionMatrixFOV(fov=50, aspect=width / height, nearVal=0.1, farVal=100.0)
        _, _, rgba, _, _ = pb.getCameraImage(width, height, view, proj, renderer=pb.ER_TINY_RENDERER, physicsClientId=cid)
    finally:
        pb.disconnect(cid)
    img = np.reshape(np.asarray(rgba, dtype=np.uint8), (height, width, 4))[:, :, :3]
    return encode_png(img)


def encode_png(rgb: np.ndarray) -> bytes:
    """Encode an (H, W, 3) uint8 image as PNG (zlib, no filter)."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")


def scene_glb(scene: Scene, *, checker: CollisionChecker | None = None, q: np.ndarray | None = None) -> bytes:
    """A binary glTF of the scene (and the robot at ``q``), metres, z up."""
    import trimesh

    ts = trimesh.Scene()
    for i, (ext, T, col) in enumerate(_boxes(scene, checker, q)):
        mesh = trimesh.creation.box(extents=ext, transform=T)
        mesh.visual.face_colors = (np.asarray(col) * 255).astype(np.uint8)
        ts.add_geometry(mesh, node_name=f"box{i}", geom_name=f"box{i}")
    return ts.export(file_type="glb")


def write_atomic(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=str(path.parent), prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
