"""The JSON program (``robarch.program/1``).

Top level: format, design, robot (joint names and types, which joints are the
gantry's), units, speed classes, home, the plan's metadata, and ``beams``: per
beam its robot actions, each with its movements. A motion's ``trajectory``
is compas_fab 2.x ``JointTrajectory`` data (``points`` with
``joint_values``/``joint_types``/``joint_names``/``velocities``/``accelerations``/
``effort``/``time_from_start`` {secs, nsecs}; ``joint_names``,
``start_configuration``, ``start_state``, ``fraction``, ``planning_time``,
``attributes``) in compas_fab's SI units (metres for prismatic joints,
radians), with its dtype beside it in ``trajectory_dtype``, so
``JointTrajectory.__from_data__`` and ``compas.json_loads`` read it; every
other length in the file is millimetres.
"""

from __future__ import annotations

import json

import numpy as np

from robarch.export.fmt import rounded
from robarch.export.model import SPEEDS, ZONES, Movement, Program
from robarch.export.timing import motion_seconds, path_length, segment_times, wait_seconds
from robarch.export.validate import validate

FORMAT = "robarch.program/1"
#: compas's dtype of a movement's ``trajectory`` data (``compas.json_loads`` needs it beside the data)
TRAJECTORY_DTYPE = "compas_fab.robots/JointTrajectory"
#: shortest time between two waypoints (s): keeps time_from_start strictly increasing where two waypoints coincide
MIN_SEGMENT_S = 0.001
# compas Joint type codes
REVOLUTE, PRISMATIC = 0, 2


def _frame(T: np.ndarray) -> dict:
    return {"point": [rounded(v, 3) for v in T[:3, 3]], "xaxis": [rounded(v, 6) for v in T[:3, 0]],
            "yaxis": [rounded(v, 6) for v in T[:3, 1]]}


def _si(program: Program, q: np.ndarray) -> list[float]:
    pris = program.model.joint_prismatic
    return [rounded(v / 1000.0 if p else v, 6) for v, p in zip(q, pris)]


def _configuration(program: Program, q: np.ndarray) -> dict:
    types = [PRISMATIC if p else REVOLUTE for p in program.model.joint_prismatic]
    return {"joint_values": _si(program, q), "joint_types": types, "joint_names": list(program.joint_names)}


def _rates(x: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Per-waypoint rates of ``x`` (K, dof) over times ``t`` (K,): central differences inside, zero at both ends
    (a motion starts and ends at rest), zero across a segment of zero duration."""
    out = np.zeros_like(x)
    if len(x) > 2:
        dt = t[2:] - t[:-2]
        safe = np.where(dt > 0, dt, 1.0)
        out[1:-1] = np.where((dt > 0)[:, None], (x[2:] - x[:-2]) / safe[:, None], 0.0)
    return out


def joint_trajectory(program: Program, m: Movement) -> dict:
    """compas_fab 2.x ``JointTrajectory`` data of a motion (SI units).

    ``JointTrajectory.__from_data__(d)`` reads it as it is, and
    ``compas.json_loads`` reads ``{"dtype": TRAJECTORY_DTYPE, "data": d}``. Times
    come from the speed classes of the timing model (:func:`robarch.export.timing.segment_times`):
    the first point at 0 s (the ROS/compas_fab convention), the others strictly
    later; velocities and accelerations are central differences of the joint values
    (zero at the motion's ends, where the robot is at rest).
    """
    types = [PRISMATIC if p else REVOLUTE for p in program.model.joint_prismatic]
    names = list(program.joint_names)
    q_si = np.array([_si(program, q) for q in m.q], dtype=float)
    seg = segment_times(program, m.q, m.speed)
    t = np.concatenate([[0.0], np.cumsum(np.maximum(seg, MIN_SEGMENT_S))])
    vel = _rates(q_si, t)
    acc = _rates(vel, t)
    points = []
    for k, ts in enumerate(t):
        ns = int(round(float(ts) * 1e9))
        points.append({
            "joint_values": [float(v) for v in q_si[k]],
            "joint_types": types,
            "joint_names": names,
            "velocities": [rounded(v, 6) for v in vel[k]],
            "accelerations": [rounded(v, 6) for v in acc[k]],
            "effort": [0.0] * len(types),
            "time_from_start": {"secs": ns // 1_000_000_000, "nsecs": ns % 1_000_000_000},
        })
    return {
        "points": points,
        "joint_names": names,
        "start_configuration": _configuration(program, m.q[0]),
        "start_state": None,
        "fraction": 1.0,
        "planning_time": -1,
        "attributes": {"robarch_movement": m.id, "speed": m.speed},
    }


def _movement(program: Program, m: Movement) -> dict:
    d: dict = {"id": m.id, "kind": m.kind, "tag": m.tag}
    if m.q is not None:
        d["speed"] = m.speed
        d["zone_mm"] = rounded(m.zone, 1)
        if m.fine:
            d["fine_waypoints"] = list(m.fine)
        d["target"] = _frame(m.target)
        d["path_length_mm"] = rounded(path_length(program, m.q), 1)
        d["trajectory_dtype"] = TRAJECTORY_DTYPE
        d["trajectory"] = joint_trajectory(program, m)
    if m.io:
        d["io"] = [{"kind": e.kind, "signal": e.signal, "value": rounded(e.value, 3)} for e in m.io]
    if m.io_after:
        d["io_after"] = [{"kind": e.kind, "signal": e.signal, "value": rounded(e.value, 3)} for e in m.io_after]
    if m.prompt:
        d["prompt"] = m.prompt
    if m.payload_kg is not None:
        d["payload_kg"] = rounded(m.payload_kg, 3)
    d["attached"] = list(m.attached)
    d["seconds"] = rounded(motion_seconds(program, m) + wait_seconds(m), 3)
    return d


def program_document(program: Program) -> dict:
    model = program.model
    beams = []
    for b in program.beams:
        beams.append({
            "beam": b,
            "payload_kg": program.payloads.get(b),
            "actions": [{
                "id": a.id, "name": a.name, "tag": a.tag, "plan_step": a.plan_index + 1, "plan_action": a.plan_action,
                "movements": [_movement(program, m) for m in a.movements],
            } for a in program.actions_of(b)],
        })
    return {
        "format": FORMAT,
        "design": program.design,
        "plan": {k: program.source[k] for k in sorted(program.source)},
        "robot": {
            "name": program.robot,
            "joint_names": list(model.joint_names),
            "joint_types": ["prismatic" if p else "revolute" for p in model.joint_prismatic],
            "gantry_joints": [model.joint_names[j] for j in program.gantry_joints],
            "arm_joints": [model.joint_names[j] for j in program.arm_joints],
            "lower": [rounded(v, 6) for v in model.lower],
            "upper": [rounded(v, 6) for v in model.upper],
            "tool_interface": model.tool_interface,
        },
        "units": {"length": "mm", "angle": "rad", "trajectory": "compas_fab JointTrajectory data, SI (m, rad)", "time": "s"},
        "speeds": {k: {"tcp_mm_s": v[0], "joint_fraction": v[1], "zone_mm": ZONES[k]} for k, v in SPEEDS.items()},
        "home": [rounded(v, 6) for v in program.home],
        "counts": {"beams": len(program.beams), "actions": len(program.actions),
                   "movements": sum(len(a.movements) for a in program.actions)},
        "beams": beams,
    }


def write_json(program: Program, *, name: str | None = None) -> dict[str, str]:
    validate(program)
    stem = name or program.design
    return {f"{stem}.program.json": json.dumps(program_document(program), indent=1, ensure_ascii=False) + "\n"}
