"""The report: per beam, what the robot does and how long it takes (text and CSV).

Columns: robot actions, movements (of them free, linear incl. synchronous,
I/O steps, operator stops), tool changes (tool-changer locks), tool-interface
path length (mm), motion time from the speed classes, waits, and the
estimated cycle time (motion + waits; operator stops are counted, not timed).
"""

from __future__ import annotations

from dataclasses import dataclass

from robarch.export.fmt import num
from robarch.export.model import MOTION_KINDS, Program
from robarch.export.timing import WAIT_INPUT_S, motion_seconds, path_length, wait_seconds
from robarch.export.validate import validate


@dataclass(frozen=True, slots=True)
class BeamRow:
    beam: str
    actions: int
    movements: int
    free: int
    linear: int
    io_steps: int
    operator_stops: int
    tool_changes: int
    path_mm: float
    motion_s: float
    wait_s: float

    @property
    def cycle_s(self) -> float:
        return self.motion_s + self.wait_s


def beam_rows(program: Program) -> list[BeamRow]:
    rows = []
    for b in program.beams:
        acts = program.actions_of(b)
        mvs = [m for a in acts for m in a.movements]
        rows.append(BeamRow(
            beam=b,
            actions=len(acts),
            movements=len(mvs),
            free=sum(m.kind == "free" for m in mvs),
            linear=sum(m.kind in MOTION_KINDS and m.kind != "free" for m in mvs),
            io_steps=sum(m.kind in ("digital_output", "clamp_jaw", "screwdriver", "set_payload") for m in mvs),
            operator_stops=sum(m.kind == "operator" for m in mvs),
            tool_changes=sum(1 for m in mvs for e in m.io if e.signal == "doTCLock" and e.value == 1),
            path_mm=sum(path_length(program, m.q) for m in mvs if m.q is not None),
            motion_s=sum(motion_seconds(program, m) for m in mvs),
            wait_s=sum(wait_seconds(m) for m in mvs),
        ))
    return rows


COLUMNS = ("beam", "actions", "movements", "free", "linear", "io_steps", "operator_stops", "tool_changes",
           "path_mm", "motion_s", "wait_s", "cycle_s")


def _cells(r: BeamRow) -> list[str]:
    return [r.beam, str(r.actions), str(r.movements), str(r.free), str(r.linear), str(r.io_steps), str(r.operator_stops),
            str(r.tool_changes), num(r.path_mm, 1), num(r.motion_s, 1), num(r.wait_s, 1), num(r.cycle_s, 1)]


def _total(rows: list[BeamRow]) -> BeamRow:
    return BeamRow("total", *(sum(getattr(r, f) for r in rows) for f in (
        "actions", "movements", "free", "linear", "io_steps", "operator_stops", "tool_changes", "path_mm", "motion_s", "wait_s")))


def write_report(program: Program, *, name: str | None = None) -> dict[str, str]:
    validate(program)
    stem = name or program.design
    rows = beam_rows(program)
    total = _total(rows)
    table = [list(COLUMNS)] + [_cells(r) for r in rows] + [_cells(total)]
    widths = [max(len(row[i]) for row in table) for i in range(len(COLUMNS))]
    fmt_row = lambda row: "  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(row, widths)))  # noqa: E731
    plan = program.source.get("plan", "")
    text = [
        f"robarch export report: design {program.design}, robot {program.robot}" + (f", plan {plan}" if plan else ""),
        f"{len(program.beams)} beams, {total.actions} robot actions, {total.movements} movements, "
        f"{total.tool_changes} tool changes, {total.operator_stops} operator stops",
        f"estimated robot time {num(total.cycle_s / 60.0, 1)} min (motion {num(total.motion_s / 60.0, 1)} min, "
        f"waits {num(total.wait_s / 60.0, 1)} min; feedback inputs assumed {num(WAIT_INPUT_S, 1)} s; operator stops not timed)",
        "",
        fmt_row(table[0]),
        "  ".join("-" * w for w in widths),
    ] + [fmt_row(r) for r in table[1:-1]] + ["  ".join("-" * w for w in widths), fmt_row(table[-1])]
    csv = [",".join(COLUMNS)] + [",".join(_cells(r)) for r in rows] + [",".join(_cells(total))]
    return {f"{stem}.report.txt": "\n".join(text) + "\n", f"{stem}.report.csv": "\n".join(csv) + "\n"}
