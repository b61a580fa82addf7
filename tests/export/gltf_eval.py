"""A small glTF reader for the tests: accessors, the animation sampled at a time, node world matrices.

Independent of robarch's writer (only numpy and the GLB layout), so the tests check the file, not
the code that wrote it.
"""

from __future__ import annotations

import json
import struct

import numpy as np

COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
DTYPES = {5126: np.float32, 5125: np.uint32, 5123: np.uint16, 5121: np.uint8}


def read_glb(data: bytes) -> tuple[dict, bytes]:
    magic, version, total = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF" and version == 2 and total == len(data)
    n, kind = struct.unpack_from("<I4s", data, 12)
    assert kind == b"JSON" and n % 4 == 0
    doc = json.loads(data[20:20 + n])
    off = 20 + n
    m, kind2 = struct.unpack_from("<I4s", data, off)
    assert kind2 == b"BIN\x00" and m % 4 == 0
    return doc, data[off + 8: off + 8 + m]


def accessor(doc: dict, binary: bytes, i: int) -> np.ndarray:
    a = doc["accessors"][i]
    v = doc["bufferViews"][a["bufferView"]]
    dt = DTYPES[a["componentType"]]
    comps = COMPONENTS[a["type"]]
    start = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    arr = np.frombuffer(binary, dtype=dt, count=a["count"] * comps, offset=start)
    return arr.reshape(a["count"], comps) if comps > 1 else arr


def quat_matrix(q: np.ndarray) -> np.ndarray:
    x, y, z, w = (float(c) for c in q / np.linalg.norm(q))
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def slerp(a: np.ndarray, b: np.ndarray, f: float) -> np.ndarray:
    a, b = a.astype(float), b.astype(float)
    d = float(np.dot(a, b))
    if d < 0:
        b, d = -b, -d
    if d > 0.9995:
        q = a + f * (b - a)
        return q / np.linalg.norm(q)
    th = np.arccos(d)
    return (np.sin((1 - f) * th) * a + np.sin(f * th) * b) / np.sin(th)


def sample(doc: dict, binary: bytes, t: float, animation: int = 0) -> dict[int, dict[str, np.ndarray]]:
    """Node index -> {path: value} of the animation at time ``t`` (glTF interpolation rules)."""
    out: dict[int, dict[str, np.ndarray]] = {}
    an = doc["animations"][animation]
    for ch in an["channels"]:
        s = an["samplers"][ch["sampler"]]
        T = accessor(doc, binary, s["input"]).astype(float)
        V = accessor(doc, binary, s["output"]).astype(float)
        if t <= T[0]:
            v = V[0]
        elif t >= T[-1]:
            v = V[-1]
        else:
            i = int(np.searchsorted(T, t, side="right")) - 1
            f = (t - T[i]) / (T[i + 1] - T[i])
            if s.get("interpolation", "LINEAR") == "STEP" or f == 0.0:
                v = V[i]
            elif ch["target"]["path"] == "rotation":
                v = slerp(V[i], V[i + 1], f)
            else:
                v = (1 - f) * V[i] + f * V[i + 1]
        out.setdefault(ch["target"]["node"], {})[ch["target"]["path"]] = np.asarray(v, dtype=float)
    return out


def local_matrix(n: dict, anim: dict[str, np.ndarray] | None = None) -> np.ndarray:
    anim = anim or {}
    if "matrix" in n:
        return np.asarray(n["matrix"], dtype=float).reshape(4, 4).T
    t = anim.get("translation", np.asarray(n.get("translation", [0, 0, 0]), dtype=float))
    r = anim.get("rotation", np.asarray(n.get("rotation", [0, 0, 0, 1]), dtype=float))
    s = anim.get("scale", np.asarray(n.get("scale", [1, 1, 1]), dtype=float))
    M = np.eye(4)
    M[:3, :3] = quat_matrix(r) * s[None]
    M[:3, 3] = t
    return M


def world_matrices(doc: dict, binary: bytes, t: float, *, below: str | None = None) -> dict[str, np.ndarray]:
    """Node name -> world matrix at time ``t``; ``below``: relative to that node (e.g. the z-up root)."""
    anim = sample(doc, binary, t)
    out: dict[str, np.ndarray] = {}

    def walk(i: int, parent: np.ndarray) -> None:
        n = doc["nodes"][i]
        M = parent @ local_matrix(n, anim.get(i))
        if below is not None and n.get("name") == below:
            M = np.eye(4)
        out[n.get("name", str(i))] = M
        for c in n.get("children", []):
            walk(c, M)

    for r in doc["scenes"][doc.get("scene", 0)]["nodes"]:
        walk(r, np.eye(4))
    return out
