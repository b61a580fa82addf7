"""ABB RAPID: one main module, and one module per beam when the program is large.

Every waypoint is a ``CONST jointtarget`` (arm joints in degrees, the gantry
axes as external axes ``eax_a``–``eax_c`` in mm, unused ones ``9E9``) reached
with ``MoveAbsJ``; intermediate waypoints blend with the speed class's zone
where the guarantee covers the blend (:mod:`robarch.export.blend`), else they
are ``fine``, as is the last waypoint of every movement. Outputs are ``SetDO``,
feedback ``WaitDI``, fixed waits ``WaitTime``; operator steps ``TPWrite`` the
prompt (≤ 80 characters a line) and ``Stop``; payload changes ``GripLoad``.
Each robot action is a ``PROC`` named after its id; ``main`` calls them in order.
"""

from __future__ import annotations

import textwrap

import numpy as np

from robarch.export.fmt import RAPID_IDS, code_name, deg, num
from robarch.export.model import SPEEDS, Movement, Program, UnsupportedRobot
from robarch.export.validate import validate

#: above this many waypoints the program is split into one module per beam
SPLIT_WAYPOINTS = 2000
RAPID_STRING_MAX = 80
EXTERNAL_AXES = 6


def _speed_name(speed: str) -> str:
    return f"v{int(SPEEDS[speed][0])}"


def _zone_name(mm: float) -> str:
    return f"z{int(round(mm))}" if mm >= 1 else "z1"


def _jointtarget(program: Program, q: np.ndarray) -> str:
    arm = ",".join(num(deg(q[j]), 4) for j in program.arm_joints)
    ext = [num(q[j], 3) for j in program.gantry_joints] + ["9E9"] * (EXTERNAL_AXES - len(program.gantry_joints))
    return f"[[{arm}],[{','.join(ext)}]]"


def _text(s: str) -> str:
    return s.replace("\\", "\\\\").replace('"', "''")


def _tpwrite(prompt: str) -> list[str]:
    return [f'TPWrite "{_text(line)}";' for line in textwrap.wrap(prompt, RAPID_STRING_MAX)]


def point_name(m: Movement, k: int) -> str:
    return f"j{m.id}_{k}"


#: RAPID's identifier length
RAPID_ID_MAX = 32


def proc_name(action) -> str:
    """``A{n}_{RobotAction name}``, cut to RAPID's 32 characters (the id in front keeps it unique)."""
    return f"{action.id}_{action.name}"[:RAPID_ID_MAX]


def load_name(beam: str) -> str:
    return RAPID_IDS.fit(f"ld_{beam}")


def module_name(design: str, suffix: str) -> str:
    """The module of a design (``suffix`` 'main') or of one of its beams, within RAPID's 32 characters."""
    return RAPID_IDS.fit(f"{code_name(design)}_{suffix}")


def _io(events) -> list[str]:
    out = []
    for e in events:
        if e.kind == "set":
            out.append(f"SetDO {e.signal}, {int(e.value)};")
        elif e.kind == "wait_input":
            out.append(f"WaitDI {e.signal}, {int(e.value)};")
        else:
            out.append(f"WaitTime {num(e.value, 2)};")
    return out


def _held_beam(program: Program, m: Movement) -> str | None:
    beams = [x for x in m.attached if x in program.payloads]
    return beams[0] if beams else None


def _identifiers(program: Program, split: bool) -> list[tuple[str, str]]:
    ids = [("module", module_name(program.design, "main"))]
    if split:
        ids += [(f"beam {b}", module_name(program.design, b)) for b in program.beams]
    for a, m in program.movements():
        ids.append((a.id, proc_name(a)))
        if m.q is not None:
            ids += [(m.id, point_name(m, k)) for k in range(1, len(m.q))]
        ids += [(m.id, e.signal) for e in (*m.io, *m.io_after) if e.signal]
        if m.payload_kg:
            ids.append((m.id, load_name(_held_beam(program, m) or "beam")))
    return ids


def _proc(program: Program, a) -> tuple[list[str], list[str]]:
    """(declarations, procedure lines) of one robot action."""
    decl: list[str] = []
    body = [f"PROC {proc_name(a)}()", f"    ! {a.tag}", f"    ! plan step {a.plan_index + 1}: {a.plan_action}"]
    for m in a.movements:
        body.append(f"    ! {m.id} {m.kind}: {m.tag}")
        body += ["    " + s for s in _io(m.io)]
        if m.q is not None:
            # waypoint 0 is where the previous movement ended (validated): not repeated
            for k in range(1, len(m.q)):
                decl.append(f"CONST jointtarget {point_name(m, k)} := {_jointtarget(program, m.q[k])};")
            for k in range(1, len(m.q)):
                zone = _zone_name(m.zone_at(k)) if m.zone_at(k) > 0 else "fine"
                body.append(f"    MoveAbsJ {point_name(m, k)}\\NoEOffs, {_speed_name(m.speed)}, {zone}, tTC\\WObj:=wobj0;")
        if m.payload_kg is not None:
            body.append(f"    GripLoad {load_name(_held_beam(program, m) or 'beam') if m.payload_kg > 0 else 'load0'};")
        if m.prompt:
            body += ["    " + s for s in _tpwrite(f"{m.id}: {m.prompt}")]
            body.append("    Stop;")
        body += ["    " + s for s in _io(m.io_after)]
    body.append("ENDPROC")
    return decl, body


def _tooldata(program: Program) -> str:
    """The tool-changer interface as TCP in the flange frame (tool0)."""
    from robarch.export.fmt import quaternion
    from robarch.geometry.transforms import inverse

    model = program.model
    T = model.fk(np.asarray(program.home, dtype=float))
    X = inverse(T[model.link_index(model.flange)]) @ T[model.link_index(model.tool_interface)]
    p = ",".join(num(v, 3) for v in X[:3, 3])
    q = ",".join(num(v, 6) for v in quaternion(X[:3, :3]))
    return f"[TRUE,[[{p}],[{q}]],[5,[0,0,50],[1,0,0,0],0,0,0]]"


def _header(program: Program, title: str) -> list[str]:
    return [
        f"MODULE {title}",
        f"    ! robarch export: design {program.design}, robot {program.robot}",
        "    ! joint targets: arm joints in deg; gantry " + ", ".join(
            f"{program.model.joint_names[j]}=eax_{'abc'[i]}" for i, j in enumerate(program.gantry_joints)) + " in mm",
    ]


def write_rapid(program: Program, *, name: str | None = None, split: bool | None = None) -> dict[str, str]:
    """RAPID modules as {file name: text}; ``split`` None splits above :data:`SPLIT_WAYPOINTS`."""
    if len(program.gantry_joints) > EXTERNAL_AXES:
        raise UnsupportedRobot(f"RAPID: robot {program.robot} has {len(program.gantry_joints)} external axes, at most {EXTERNAL_AXES} are supported")
    stem = name or program.design
    n_points = sum(len(m.q) for _, m in program.movements() if m.q is not None)
    split = n_points > SPLIT_WAYPOINTS if split is None else split
    validate(program, identifiers=_identifiers(program, split), rule=RAPID_IDS)
    main_title = module_name(program.design, "main")
    signals = program.signals()
    common = [
        "    ! signals used (configure in EIO): " + (", ".join(signals) if signals else "none"),
        f"    PERS tooldata tTC := {_tooldata(program)};",
    ]
    loads = [f"    PERS loaddata {load_name(b)} := [{num(kg, 3)},[0,0,0],[1,0,0,0],0,0,0];" for b, kg in program.payloads.items()]
    groups: dict[str, list[str]] = {}
    decls: dict[str, list[str]] = {}
    for a in program.actions:
        key = a.beam if split else ""
        d, body = _proc(program, a)
        decls.setdefault(key, []).extend(d)
        groups.setdefault(key, []).extend(body + [""])
    home = [f"    CONST jointtarget jHome := {_jointtarget(program, program.home)};"]
    main = ["    PROC main()", "        ConfJ \\Off;", f"        MoveAbsJ jHome\\NoEOffs, {_speed_name('transit')}, fine, tTC\\WObj:=wobj0;"]
    main += [f"        {proc_name(a)};" for a in program.actions]
    main += ["    ENDPROC"]
    files: dict[str, str] = {}
    lines = _header(program, main_title) + common + loads + home
    if not split:
        lines += ["    " + s for s in decls.get("", [])] + [""]
        lines += main + [""] + ["    " + s if s else "" for s in groups.get("", [])]
    else:
        lines += [""] + main
    lines.append("ENDMODULE")
    files[f"{stem}_main.mod"] = "\n".join(lines).rstrip() + "\n"
    if split:
        for b in program.beams:
            if b not in groups:
                continue
            title = module_name(program.design, b)
            body = _header(program, title) + [f"    ! robot actions of beam {b}"]
            body += ["    " + s for s in decls[b]] + [""] + ["    " + s if s else "" for s in groups[b]]
            body.append("ENDMODULE")
            files[f"{stem}_{b}.mod"] = "\n".join(body).rstrip() + "\n"
    return files
