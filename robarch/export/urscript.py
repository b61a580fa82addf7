"""URScript: one ``def … end`` program for a six-axis arm without external axes.

Every motion is ``movej`` through its joint waypoints, linear moves too
(``movel`` would follow the Cartesian line between waypoints, which ``plan``
does not certify; joint interpolation is what it certifies, docs/geometry.md);
blend radii (m) on intermediate waypoints where the guarantee covers the
blend (:mod:`robarch.export.blend`), none on the others and on the last. Outputs are
``set_standard_digital_out``, feedback waits a loop on
``get_standard_digital_in``, fixed waits ``sleep``, payloads
``set_payload``, operator steps a blocking ``popup``. Robots with external
axes (a gantry) are refused: URScript cannot drive them.
"""

from __future__ import annotations

from robarch.export.fmt import URSCRIPT_IDS, code_name, num
from robarch.export.model import SPEEDS, Program, UnsupportedRobot
from robarch.export.validate import validate

JOINT_ACC = 1.2  # rad/s²


def _q(program: Program, q) -> str:
    return "[" + ", ".join(num(q[j], 6) for j in program.arm_joints) + "]"


def _text(s: str) -> str:
    return s.replace("\\", "\\\\").replace('"', "'")


def check_robot(model, kin) -> None:
    """Raise :class:`UnsupportedRobot` unless the robot is a six-axis arm without external axes
    (callable before the expansion: the answer depends on the robot only)."""
    if kin.gantry_joints:
        axes = ", ".join(model.joint_names[j] for j in kin.gantry_joints)
        raise UnsupportedRobot(
            f"URScript drives a six-axis arm only; robot {model.name} has {len(kin.gantry_joints)} external axes ({axes}): "
            "export --format rapid or krl instead")
    if len(kin.arm_joints) != 6 or model.dof != 6:
        raise UnsupportedRobot(f"URScript drives a six-axis arm only; robot {model.name} has {model.dof} joints")


def write_urscript(program: Program, *, name: str | None = None) -> dict[str, str]:
    check_robot(program.model, program.kin)
    stem = name or URSCRIPT_IDS.fit(f"robarch_{code_name(program.design)}")
    signals = program.signals()
    outs = [s for s in signals if not s.startswith("di")]
    ins = [s for s in signals if s.startswith("di")]
    if len(outs) > 8 or len(ins) > 8:
        raise UnsupportedRobot(f"URScript: {len(outs)} outputs and {len(ins)} inputs needed, the controller has 8 standard ones of each")
    ids = [("program", stem)] + [("signal", s) for s in signals]
    validate(program, identifiers=ids, rule=URSCRIPT_IDS)
    lines = [f"def {stem}():", f"  # robarch export: design {program.design}, robot {program.robot}; joints in rad"]
    lines += [f"  {s} = {i}" for i, s in enumerate(outs)] + [f"  {s} = {i}" for i, s in enumerate(ins)]
    lines.append(f"  movej({_q(program, program.home)}, a={num(JOINT_ACC, 2)}, v={num(SPEEDS['transit'][1] * 2.0, 3)})")
    for a in program.actions:
        lines.append(f"  # {a.id} {a.name}: {a.tag} (plan step {a.plan_index + 1}: {a.plan_action})")
        for m in a.movements:
            lines.append(f"  # {m.id} {m.kind}: {m.tag}")
            lines += ["  " + s for s in _io(m.io)]
            if m.q is not None:
                _, frac = SPEEDS[m.speed]
                for k in range(1, len(m.q)):
                    r = m.zone_at(k) / 1000.0
                    # every motion joint-interpolated (linear ones too): the path plan certified (docs/export.md)
                    lines.append(f"  movej({_q(program, m.q[k])}, a={num(JOINT_ACC, 2)}, v={num(frac * 2.0, 3)}, r={num(r, 3)})")
            if m.payload_kg is not None:
                lines.append(f"  set_payload({num(m.payload_kg, 3)})")
            if m.prompt:
                lines.append(f'  popup("{_text(m.id + ": " + m.prompt)}", title="robarch", blocking=True)')
            lines += ["  " + s for s in _io(m.io_after)]
    lines.append("end")
    lines.append(f"{stem}()")
    return {f"{stem}.script": "\n".join(lines) + "\n"}


def _io(events) -> list[str]:
    out = []
    for e in events:
        if e.kind == "set":
            out.append(f"set_standard_digital_out({e.signal}, {'True' if e.value else 'False'})")
        elif e.kind == "wait_input":
            neg = "not " if e.value else ""
            out += [f"while {neg}get_standard_digital_in({e.signal}):", "  sync()", "end"]
        else:
            out.append(f"sleep({num(e.value, 2)})")
    return out
