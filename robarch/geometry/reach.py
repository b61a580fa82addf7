"""Analytic reach: poses no gantry position and no arm configuration can reach.

A flange pose is reachable only if its wrist centre ``w`` lies within the arm's
reach of the shoulder (J2): ``|w - J2| <= |J2 J3| + |J3 w|`` (:attr:`Kinematics.reach`).
J2 turns with J1 on a circle of radius ``|shoulder x|`` about the J1 axis, at the
shoulder height above J1's origin, and the gantry moves J1's origin over the
box of its travel. So a necessary condition is

    min over gantry q in [lower, upper] of |w - c(q)| <= |shoulder x| + reach,

with ``c(q)`` the point on the J1 axis at the shoulder's height. For a Cartesian
gantry (orthogonal axes, the built-in cell) that minimum is exact by clipping
each axis; the joint limits of the arm are ignored, so the test never calls a
reachable pose unreachable. A positive :func:`reach_gap` is a proof that no
configuration reaches the pose — what ``plan`` reports as "proven unsolvable"
for a pickup station or a tool storage out of the robot's reach.
"""

from __future__ import annotations

import numpy as np

from robarch.deadline import NO_DEADLINE, Deadline
from robarch.geometry.kinematics import Kinematics


def reach_gap(kin: Kinematics, flange_targets: np.ndarray) -> np.ndarray:
    """Per flange pose (N, 4, 4), the distance (mm) by which its wrist centre lies beyond the reach
    of every arm base position the gantry can take; ``<= 0`` where the test proves nothing
    (possibly reachable), ``-inf`` where it does not apply (a gantry with non-orthogonal axes)."""
    T = np.asarray(flange_targets, dtype=float).reshape(-1, 4, 4)
    w = np.stack([kin.wrist_centre(t) for t in T])  # (N, 3)
    sx, sz = kin.shoulder
    # the J1-axis point at the shoulder's height, for gantry q = 0, and its motion with q
    c0 = kin.base_offset + kin.base_rotation @ (kin.T_base_j1[:3, 3] + kin.T_base_j1[:3, :3] @ np.array([0.0, 0.0, sz]))
    v = w - c0  # (N, 3)
    limit = abs(sx) + kin.reach
    if not kin.gantry_joints:
        return np.linalg.norm(v, axis=1) - limit
    J = np.asarray(kin.base_jacobian, dtype=float)  # (3, G)
    G = J.shape[1]
    s = np.linalg.norm(J, axis=0)
    if np.any(s < 1e-12) or np.max(np.abs((J.T @ J) - np.diag(s ** 2))) > 1e-6 * max(1.0, float(np.max(s)) ** 2):
        return np.full(len(T), -np.inf)
    m = kin.model
    gj = list(kin.gantry_joints)
    lo, hi = m.lower[gj], m.upper[gj]
    U = J / s  # orthonormal columns
    g = np.clip((v @ U) / s, lo, hi)  # (N, G): the nearest gantry position, axis by axis
    d = np.linalg.norm(v - g @ J.T, axis=1)
    return d - limit if G else np.linalg.norm(v, axis=1) - limit


def station_proofs(cell, *, grasp_offsets=(0.0, 250.0, -250.0, 500.0, -500.0), margin: float = 1.0,
                   deadline: Deadline = NO_DEADLINE) -> list[tuple[str, str]]:
    """``(element, message)`` for every station the robot provably cannot reach: a beam none of whose
    pick-up poses (every grasp robarch models × the four turns at the pickup station) is within reach,
    and a tool whose storage frame is not (``margin`` mm beyond the stretch at least). Raises
    :class:`~robarch.deadline.TimeLimitReached` once ``deadline`` passes (looked at per beam)."""
    from robarch.geometry.motions import flange_for_interface
    from robarch.geometry.process import pickup_interfaces, storage_frame

    kin = cell.kin
    stretch = abs(kin.shoulder[0]) + kin.reach
    out: list[tuple[str, str]] = []
    for b in cell.design.beams:
        deadline.check("proving the stations' reach")
        try:
            grasps = cell.grasps(b.id, b.gripper_type, offsets=grasp_offsets)
        except (KeyError, ValueError):
            continue
        poses = [flange_for_interface(kin, I) for g in grasps for I in pickup_interfaces(cell.design, b.id, g)]
        if not poses:
            continue
        gap = reach_gap(kin, np.stack(poses))
        if np.all(gap > margin):
            out.append((b.id, f"beam {b.id} cannot be picked up at the pickup station: in all {len(poses)} pick-up poses "
                              f"the wrist centre stays {gap.min():.0f} mm beyond the arm's stretch ({stretch:.0f} mm) from every gantry position"))
    for t in cell.design.tools:
        gap = reach_gap(kin, flange_for_interface(kin, storage_frame(cell, t.id))[None])
        if gap[0] > margin:
            out.append((t.id, f"the storage of tool {t.id} is out of reach: its wrist centre is {gap[0]:.0f} mm beyond the arm's "
                              f"stretch ({stretch:.0f} mm) from every gantry position"))
    return out


__all__ = ["reach_gap", "station_proofs"]
