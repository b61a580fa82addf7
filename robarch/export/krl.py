"""KUKA KRL: ``<name>.src`` (motions and I/O) and ``<name>.dat`` (the points).

Every motion is ``PTP`` to ``E6AXIS`` points (A1–A6 in degrees, the gantry
axes as external axes E1–E3 in mm): free moves, and linear and synchronous
moves too, through their joint waypoints (25 mm of tool travel apart). A
``PTP`` interpolates in joint space, which is the path ``plan`` certified
between waypoints (docs/geometry.md); a ``LIN`` would follow the Cartesian
line between them instead, which nothing certifies. Linear moves are slower
(the speed class's fraction of each axis' speed) and each is marked in a
comment. Every point is an exact stop (no ``C_PTP``): how far a ``C_PTP``
blend reaches is a percentage (``$APO.CPTP``) of the machine data's
``$APO_DIS_PTP``, which the export does not know, so no corner's blend can be
shown inside the guarantee (:mod:`robarch.export.blend` decides RAPID's zones
and URScript's radii, which are TCP distances). Outputs are
``$OUT[n]`` (signal names bound with ``SIGNAL`` declarations), feedback
``WAIT FOR $IN[n]``, fixed waits ``WAIT SEC``, operator steps a message
comment and ``HALT``. KRL names are at most 24 characters.
"""

from __future__ import annotations

import numpy as np

from robarch.export.fmt import KRL_IDS, code_name, deg, num
from robarch.export.model import MOTION_KINDS, SPEEDS, Movement, Program, UnsupportedRobot
from robarch.export.validate import validate

MAX_EXTERNAL = 6


def point_name(m: Movement, k: int) -> str:
    return f"X{m.id}_{k}"


def _e(program: Program, q: np.ndarray) -> str:
    return ",".join(f"E{i + 1} {num(q[j], 3)}" for i, j in enumerate(program.gantry_joints))


def _axis(program: Program, q: np.ndarray) -> str:
    arm = ",".join(f"A{i + 1} {num(deg(q[j]), 4)}" for i, j in enumerate(program.arm_joints))
    e = _e(program, q)
    return "{" + arm + ("," + e if e else "") + "}"


def _signal_table(program: Program) -> dict[str, tuple[str, int]]:
    """signal -> ('$OUT' | '$IN', number), numbered in order of first use."""
    out: dict[str, tuple[str, int]] = {}
    n_out = n_in = 0
    for s in program.signals():
        if s.startswith("di"):
            n_in += 1
            out[s] = ("$IN", n_in)
        else:
            n_out += 1
            out[s] = ("$OUT", n_out)
    return out


def _io(events) -> list[str]:
    out = []
    for e in events:
        if e.kind == "set":
            out.append(f"{e.signal} = {'TRUE' if e.value else 'FALSE'}")
        elif e.kind == "wait_input":
            out.append(f"WAIT FOR {'' if e.value else 'NOT '}{e.signal}")
        else:
            out.append(f"WAIT SEC {num(e.value, 2)}")
    return out


def write_krl(program: Program, *, name: str | None = None) -> dict[str, str]:
    if len(program.gantry_joints) > MAX_EXTERNAL:
        raise UnsupportedRobot(f"KRL: robot {program.robot} has {len(program.gantry_joints)} external axes, E1-E{MAX_EXTERNAL} are available")
    stem = name or KRL_IDS.fit(f"robarch_{code_name(program.design)}")
    ids = [("program", stem)]
    for a, m in program.movements():
        if m.q is not None:
            ids += [(m.id, point_name(m, k)) for k in range(1, len(m.q))]
        ids += [(m.id, e.signal) for e in (*m.io, *m.io_after) if e.signal]
    validate(program, identifiers=ids, rule=KRL_IDS)
    table = _signal_table(program)
    src = ["&ACCESS RVP", "&REL 1", f"DEF {stem}()", f"; robarch export: design {program.design}, robot {program.robot}",
           "; E1-E3: gantry " + ", ".join(program.model.joint_names[j] for j in program.gantry_joints) + " (mm)"]
    src += [f"SIGNAL {s} {kind}[{n}]" for s, (kind, n) in table.items()]
    src += ["INI_ROBARCH()", "PTP XHOME"]
    dat = ["&ACCESS RVP", "&REL 1", f"DEFDAT {stem}", f"DECL E6AXIS XHOME={_axis(program, program.home)}"]
    for a in program.actions:
        src += ["", f";FOLD {a.id} {a.name}: {a.tag}", f"; plan step {a.plan_index + 1}: {a.plan_action}"]
        for m in a.movements:
            src.append(f"; {m.id} {m.kind}: {m.tag}")
            src += _io(m.io)
            if m.q is not None:
                _, frac = SPEEDS[m.speed]
                if m.kind in MOTION_KINDS and m.kind != "free":
                    src.append("; a linear move as joint moves through its certified waypoints (not LIN)")
                src.append(f"BAS(#VEL_PTP, {int(round(frac * 100))})")
                for k in range(1, len(m.q)):
                    pn = point_name(m, k)
                    dat.append(f"DECL E6AXIS {pn}={_axis(program, m.q[k])}")
                    src.append(f"PTP {pn}")  # an exact stop: no C_PTP (module docstring)
            if m.payload_kg is not None:
                src.append(f"; payload {num(m.payload_kg, 3)} kg")
                src.append(f"$LOAD_A3.M = {num(m.payload_kg, 3)}")
            if m.prompt:
                src.append(f"; OPERATOR {m.id}: {m.prompt}")
                src.append("HALT")
            src += _io(m.io_after)
        src.append(";ENDFOLD")
    src += ["", "PTP XHOME", "END", "", "DEF INI_ROBARCH()", "BAS(#INITMOV, 0)", "$BASE = $WORLD",
            "$TOOL = TOOL_DATA[1]", "END"]
    dat.append("ENDDAT")
    return {f"{stem}.src": "\n".join(src) + "\n", f"{stem}.dat": "\n".join(dat) + "\n"}
