"""Homogeneous transforms as numpy arrays (4×4, last axis pair), batched where it pays.

Conventions: a pose ``T`` maps local coordinates to world, ``p_world = T @ p_local``;
translations in millimetres.
"""

from __future__ import annotations

import numpy as np

from robarch.design.model import Frame


def frame_matrix(frame: Frame) -> np.ndarray:
    """4×4 pose of a design :class:`Frame`."""
    return np.asarray(frame.matrix(), dtype=float)


def matrix_frame(T: np.ndarray) -> Frame:
    """The design :class:`Frame` of a 4×4 pose."""
    T = np.asarray(T, dtype=float)
    return Frame(tuple(float(v) for v in T[:3, 3]), tuple(float(v) for v in T[:3, 0]), tuple(float(v) for v in T[:3, 1]))


def translation(xyz) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = xyz
    return T


def rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def pose(R: np.ndarray | None = None, t=None) -> np.ndarray:
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    if t is not None:
        T[:3, 3] = t
    return T


def inverse(T: np.ndarray) -> np.ndarray:
    """Inverse of one pose or a batch (..., 4, 4) of rigid poses."""
    T = np.asarray(T, dtype=float)
    R = T[..., :3, :3]
    t = T[..., :3, 3]
    out = np.zeros_like(T)
    Rt = np.swapaxes(R, -1, -2)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", Rt, t)
    out[..., 3, 3] = 1.0
    return out


def axis_angle_batch(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotation matrices (N, 3, 3) about one unit ``axis`` by ``angle[N]`` (Rodrigues)."""
    k = np.asarray(axis, dtype=float)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    s = np.sin(angle)[:, None, None]
    c = np.cos(angle)[:, None, None]
    return np.eye(3)[None] + s * K[None] + (1.0 - c) * (K @ K)[None]


def rotation_angle(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Angle (rad) of the relative rotation between ``Ra`` and ``Rb`` (batched)."""
    Rrel = np.einsum("...ji,...jk->...ik", Ra, Rb)
    tr = np.clip((np.trace(Rrel, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    return np.arccos(tr)


def orthonormal(x, yhint) -> np.ndarray:
    """Rotation with columns x, y, z from an x axis and a y hint (Gram–Schmidt)."""
    x = np.asarray(x, dtype=float)
    x = x / np.linalg.norm(x)
    y = np.asarray(yhint, dtype=float) - np.dot(yhint, x) * x
    n = np.linalg.norm(y)
    if n < 1e-9:
        y = np.cross(x, [0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.cross(x, [0.0, 1.0, 0.0])
        n = np.linalg.norm(y)
    y = y / n
    return np.column_stack([x, y, np.cross(x, y)])
