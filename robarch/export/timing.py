"""Time and path estimates of movements: from the speed classes, joint speed limits and waits.

A motion's segment between two waypoints takes the longer of the tool
interface's travel at the class speed and the largest joint change at the
class's fraction of the joint's maximum speed. Outputs take no time; a
``wait_time`` its seconds; a ``wait_input`` an assumed :data:`WAIT_INPUT_S`.
Operator steps are counted, not timed.
"""

from __future__ import annotations

import numpy as np

from robarch.export.model import SPEEDS, Movement, Program

PRISMATIC_MAX = 800.0  # mm/s, gantry axes
REVOLUTE_MAX = 2.5  # rad/s, arm joints
WAIT_INPUT_S = 1.0  # s, assumed answer time of a feedback input (tool changer, clamps)


def tcp_positions(program: Program, q: np.ndarray) -> np.ndarray:
    ti = program.model.link_index(program.model.tool_interface)
    return program.model.fk(np.asarray(q, dtype=float))[:, ti, :3, 3]


def segment_times(program: Program, q: np.ndarray, speed: str) -> np.ndarray:
    """Seconds of each segment between consecutive waypoints (K-1,)."""
    q = np.asarray(q, dtype=float)
    if len(q) < 2:
        return np.zeros(0)
    v_tcp, frac = SPEEDS[speed]
    p = tcp_positions(program, q)
    d_tcp = np.linalg.norm(np.diff(p, axis=0), axis=1)
    vmax = np.where(program.model.joint_prismatic, PRISMATIC_MAX, REVOLUTE_MAX) * frac
    d_q = np.max(np.abs(np.diff(q, axis=0)) / vmax[None], axis=1)
    return np.maximum(d_tcp / v_tcp, d_q)


def path_length(program: Program, q: np.ndarray) -> float:
    p = tcp_positions(program, q)
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) if len(p) > 1 else 0.0


def wait_seconds(m: Movement) -> float:
    t = 0.0
    for e in (*m.io, *m.io_after):
        if e.kind == "wait_time":
            t += e.value
        elif e.kind == "wait_input":
            t += WAIT_INPUT_S
    return t


def motion_seconds(program: Program, m: Movement) -> float:
    return float(segment_times(program, m.q, m.speed).sum()) if m.q is not None else 0.0
