"""The three CantiBox E06 plans (fixed order, priced with the measured durations, seed 0, as in
``make demo``) export in every format; URScript refuses the gantry.

Slow: the plan and the expansion run the motion planners on the 20-beam boxes.
Each plan is made once per session with the CLI runner (``robarch plan …
--costs … --out X.json``, as a user would) and expanded once; every writer
validates the program before it returns text.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robarch_cli.main import main

ROOT = Path(__file__).resolve().parents[2]
BOXES = ("CantiBoxLeft", "CantiBoxMid", "CantiBoxRight")

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module", params=BOXES)
def box(request, tmp_path_factory):
    """(box, plan path, plan document, program) of one CantiBox E06 plan, seed 0."""
    from robarch.design import load_design
    from robarch.export import ExpandOptions, expand
    from robarch.export.planfile import read_plan_input
    from robarch.geometry import Workcell

    name = request.param
    design = ROOT / "fixtures" / "designs" / f"{name}.json"
    costs = ROOT / "fixtures" / "durations" / f"{name}.json"
    out = tmp_path_factory.mktemp(name) / f"{name}.E06.json"
    r = CliRunner().invoke(main, ["plan", str(design), "-e", "E06", "--costs", str(costs), "--seed", "0", "--out", str(out)],
                           catch_exceptions=False)
    assert r.exit_code == 0, r.output
    plan_input, doc = read_plan_input(str(out))
    cell = Workcell.from_design(load_design(design))
    return name, out, doc, expand(cell, plan_input, options=ExpandOptions(seed=0))


def test_every_beam_of_the_plan_is_exported_with_movements(box):
    _, _, doc, program = box
    placed = [a["args"][0] for a in doc["actions"] if a["name"].startswith("assemble_beam")]
    assert [b.lower() for b in program.beams] == placed
    assert len(program.beams) == 20
    for b in program.beams:
        assert sum(len(a.movements) for a in program.actions_of(b)) > 0, b


def test_every_writer_passes_validation_and_agrees_with_the_report(box):
    from robarch.export.jsonfmt import write_json
    from robarch.export.krl import write_krl
    from robarch.export.rapid import write_rapid
    from robarch.export.report import beam_rows, write_report

    name, _, _, program = box
    rows = {r.beam: r for r in beam_rows(program)}
    files = write_json(program)  # validates first: raises ExportError on any problem
    doc = json.loads(files[f"{name}.program.json"])
    per_beam = {b["beam"]: sum(len(a["movements"]) for a in b["actions"]) for b in doc["beams"]}
    assert per_beam == {b: r.movements for b, r in rows.items()}
    assert all(n > 0 for n in per_beam.values())
    for b, r in rows.items():
        assert r.free + r.linear + r.io_steps + r.operator_stops == r.movements, b
        assert r.free > 0 and r.linear > 0 and r.operator_stops >= 1, b
    rapid = write_rapid(program)
    main_mod = rapid[f"{name}_main.mod"]
    assert main_mod.startswith(f"MODULE {name}_main")
    text = "".join(rapid.values())
    n_motion = sum(1 for _, m in program.movements() if m.is_motion)
    assert text.count("MoveAbsJ") >= n_motion
    krl = write_krl(program)
    src = next(t for n, t in krl.items() if n.endswith(".src"))
    assert src.count("PTP ") + src.count("LIN ") >= n_motion
    report = write_report(program)[f"{name}.report.csv"].splitlines()
    total = report[-1].split(",")
    assert total[0] == "total" and int(total[2]) == sum(per_beam.values())


def test_urscript_refuses_the_gantry_with_exit_2(box, tmp_path):
    _, plan, _, _ = box
    r = CliRunner().invoke(main, ["export", str(plan), "--format", "urscript", "--out", str(tmp_path / "ur")])
    assert r.exit_code == 2, r.output
    assert "URScript drives a six-axis arm only" in r.output and "3 external axes" in r.output
    assert not (tmp_path / "ur").exists()


def test_every_clamp_detach_and_placement_leaves_by_the_planned_way_out(box):
    """The plans carry each detach's and approach's escape (TAMP streams); the export runs it as its own
    linear movements, down before and up after, so no free move starts or ends boxed in."""
    _, _, doc, program = box
    detaches = sum(1 for a in doc["actions"] if a["name"].startswith("detach_clamp"))
    tags = [m.tag for _, m in program.movements()]
    assert sum(t.startswith("Linear retract to safe height with") for t in tags) == detaches
    assert sum(t.startswith("Linear move down from safe height with Beam") for t in tags) == 20


def _krl_points(krl: dict[str, str]) -> tuple[list[str], dict[str, np.ndarray]]:
    """The motion instructions of the .src (in order) and the .dat's E6AXIS points (A1-A6 deg, E1-E3 mm)."""
    src = next(t for n, t in krl.items() if n.endswith(".src"))
    dat = next(t for n, t in krl.items() if n.endswith(".dat"))
    moves = [ln.split()[0] + " " + ln.split()[1] for ln in src.splitlines() if ln.split()[:1] in (["PTP"], ["LIN"])]
    points = {}
    for ln in dat.splitlines():
        m = re.match(r"DECL E6AXIS (\w+)=\{(.*)\}$", ln)
        if m:
            vals = dict(kv.split() for kv in m.group(2).split(","))
            points[m.group(1)] = np.array([float(vals[k]) for k in ("A1", "A2", "A3", "A4", "A5", "A6", "E1", "E2", "E3")])
    return moves, points


def test_exported_programs_are_clear_along_each_instruction_s_interpolation(box):
    """Issue 14: every exported movement, interpolated as its controller instruction interpolates, is covered by
    the plan's guarantee. The KRL program has no LIN (a Cartesian line nothing certifies): every motion is a PTP
    (joint interpolation) through the certified waypoints, read back from the .dat. Each movement, joint-interpolated
    between those points, is re-checked at points at most 10 mm of swept displacement apart (not the certificate's
    adaptive scheme) in the scene of its plan step, with only the contacts the motion makes by definition allowed
    (the held beam with the beams it joins, the clamps on its joints, the platform and the pickup table; the tool
    with what it just let go of or docks onto)."""
    from robarch.design import load_design
    from robarch.export.krl import point_name, write_krl
    from robarch.export.planfile import read_plan_input
    from robarch.geometry import Workcell
    from robarch.geometry.process import RobotProcess
    from robarch.geometry.sweep import SweepBound

    name, plan, _, program = box
    moves, points = _krl_points(write_krl(program))
    assert moves and all(m.startswith("PTP ") for m in moves)
    for _, m in program.movements():
        if m.q is None:
            continue
        for k in range(1, len(m.q)):
            p = points[point_name(m, k)]
            want = np.concatenate([np.degrees(m.q[k][list(program.arm_joints)]), m.q[k][list(program.gantry_joints)]])
            assert np.allclose(p, want, atol=2e-3), (m.id, k)

    design = load_design(ROOT / "fixtures" / "designs" / f"{name}.json")
    cell = Workcell.from_design(design)
    plan_input, _ = read_plan_input(str(plan))
    captured = []

    class Recheck(RobotProcess):
        def motion(self, kind, tag, q, speed, **kw):
            allowed = []
            if self.held is not None:
                b = self.held
                near = {j.earlier for j in design.joints_into(b)} | {j.later for j in design.joints if j.earlier == b}
                allowed += [(b, n) for n in near] + [(b, c) for c, p in self.clamps.items() if b in p.joint]
                allowed += [(b, "platform"), (b, "pickup_table")]
            hands = [self.tool] if self.tool is not None else ["tool_changer", "tool_interface"]
            released = [*self.assembled[-1:], *self.clamps]
            allowed += [(h, r) for h in hands for r in released]
            captured.append((tag, np.asarray(q, float), self.checker(allowed=allowed)))
            return super().motion(kind, tag, q, speed, **kw)

    Recheck(cell, plan_input.plan.actions, plan_input.trajectories, recorded=plan_input.robot_motions).run_plan()
    n_motion = sum(1 for _, m in program.movements() if m.q is not None)
    assert len(captured) == n_motion
    points_checked = 0
    for tag, q, checker in captured:
        sweep = SweepBound(cell.model, checker.attached)
        for a, b in zip(q[:-1], q[1:]):
            n = max(1, int(np.ceil(float(sweep.delta(b - a)) / 10.0)))
            P = a[None] + np.linspace(0.0, 1.0, n + 1)[:, None] * (b - a)[None]
            points_checked += len(P)
            bad = checker.colliding(P)
            assert not bad.any(), f"{tag}: {checker.check(P[int(np.flatnonzero(bad)[0])])}"
    assert points_checked > 2 * n_motion

    # the blended corners (RAPID zones, URScript radii; robarch/export/blend.py): each kept corner's blend, as a
    # parabolic blend in joint space (the quadratic Bezier with the corner as control point) from as far along
    # each segment as the controller may start it, and from half as far, re-checked at <= 10 mm of displacement
    from robarch.export.blend import BlendOptions, segment_reach

    opt = BlendOptions()
    motions = [m for _, m in program.movements() if m.q is not None]
    kept = fine = 0
    for (tag, q, checker), m in zip(captured, motions):
        assert np.allclose(q, m.q), tag
        sweep = SweepBound(cell.model, checker.attached)
        for k in range(1, len(q) - 1):
            if k in m.fine:
                fine += 1
                continue
            kept += 1
            r_in = segment_reach(cell.model, sweep, q[k], q[k - 1], m.zone, opt)
            r_out = segment_reach(cell.model, sweep, q[k], q[k + 1], m.zone, opt)
            for f in (1.0, 0.5):
                a, b = q[k] + f * r_in * (q[k - 1] - q[k]), q[k] + f * r_out * (q[k + 1] - q[k])
                n = max(2, int(np.ceil(float(sweep.delta(a - q[k]) + sweep.delta(b - q[k])) / 10.0)))
                t = np.linspace(0.0, 1.0, n + 1)[:, None]
                P = (1 - t) ** 2 * a[None] + 2 * t * (1 - t) * q[k][None] + t ** 2 * b[None]
                bad = checker.colliding(P)
                assert not bad.any(), f"{tag}, blend at waypoint {k}: {checker.check(P[int(np.flatnonzero(bad)[0])])}"
    assert kept > 0 and fine > 0
