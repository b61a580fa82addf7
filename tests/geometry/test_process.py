"""The robot process: what `plan` certifies is what `export` formats (plan exit 0 => export exit 0),
stations out of reach are caught by `plan`, replays reproduce the computed motions."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

from robarch.design import build_design
from robarch.geometry import Kinematics, Workcell, builtin_robot
from robarch.geometry.process import ProcessError, ProcessMemo, run_process
from robarch.geometry.reach import reach_gap, station_proofs
from robarch.plans import read_sas_plan

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "designs"


def _frame3() -> dict:
    return json.loads((FIXTURES / "frame3.json").read_text())


def test_reach_gap_never_proves_a_reachable_pose():
    m = builtin_robot()
    kin = Kinematics.from_model(m)
    Q = np.random.default_rng(0).uniform(m.lower, m.upper, size=(3000, m.dof))
    assert (reach_gap(kin, m.fk(Q)[:, kin.flange_link]) <= 0).all()
    far = m.fk(Q[:1])[0, kin.flange_link].copy()
    far[0, 3] = 30000.0
    assert reach_gap(kin, far[None])[0] > 10000


def test_station_proofs_name_the_unreachable_station_and_storage():
    d = _frame3()
    assert station_proofs(Workcell.from_design(build_design(d))) == []
    far = copy.deepcopy(d)
    far["pickup_station"]["origin"] = [30000.0, 3000.0, 900.0]
    proofs = station_proofs(Workcell.from_design(build_design(far)))
    assert {e for e, _ in proofs} == {b["id"] for b in d["beams"]}
    assert all("pickup station" in m for _, m in proofs)
    rack = copy.deepcopy(d)
    rack["tools"][0]["storage"]["origin"] = [3000.0, -9000.0, 900.0]
    proofs = station_proofs(Workcell.from_design(build_design(rack)))
    assert [e for e, _ in proofs] == [d["tools"][0]["id"]] and "storage" in proofs[0][1]


def _plan(design, experiment="E06", timeout=30.0):
    from robarch.tamp import plan_tamp

    return plan_tamp(design, experiment, rng=np.random.default_rng(0), timeout=timeout)


@pytest.mark.slow
@pytest.mark.parametrize("where", ["pickup", "storage"])
def test_a_station_out_of_reach_never_plans(where):
    """The issue's row: the pickup station or a gripper's storage out of the gantry's reach made `plan`
    exit 0 and `export` 12. Now the samplers that need the station fail (or a proof ends the run)."""
    from tests.tamp.conftest import blocked_approach_dict

    d = blocked_approach_dict()  # plans as it is (tests/tamp)
    d["assembly_order"] = ["b0", "b1", "under", "top"]
    if where == "pickup":
        d["pickup_station"] = {"origin": [30000.0, 3000.0, 900.0], "xaxis": [0, 1, 0], "yaxis": [1, 0, 0]}
    else:
        for t in d["tools"]:
            if d["tool_types"][t["type"]]["kind"] == "gripper":
                t["storage"]["origin"] = [3000.0, -9000.0, 900.0]
    r = _plan(build_design(d, f"{where}.json"), timeout=20.0)
    assert not r.status.solved and r.plan is None
    assert r.status.proven  # analytically: the wrist centre is beyond the arm's stretch from every gantry position
    text = json.dumps(r.diagnosis.to_dict()) if r.diagnosis else ""
    assert ("pick up" in text or "pickup station" in text) if where == "pickup" else "storage" in text


def _small_plan_text(d: dict) -> str:
    return "\n".join(["(pick_gripper_from_storage g3)", "(assemble_beam_by_ground_connection a g3)",
                      "(assemble_beam_by_ground_connection b g3)", "(place_gripper_to_storage g3)"]) + "\n"


def _spaced_small_design():
    from tests.geometry.conftest import frame_doc

    d = frame_doc()
    for i, t in enumerate(d["tools"]):  # 1500 mm apart: a docked PG1500 overlaps a clamp 700 mm away
        t["storage"]["origin"][0] = 300.0 + 1500.0 * i
    return build_design(d, "small.json")


def test_replay_gives_the_computed_motions_and_refuses_a_foreign_record():
    cell = Workcell.from_design(_spaced_small_design())
    plan = read_sas_plan(_small_plan_text({}), "small.plan")
    first = run_process(cell, plan.actions)
    again = run_process(cell, plan.actions, recorded=first.record)
    a = [m for x in first.actions for m in x.movements]
    b = [m for x in again.actions for m in x.movements]
    assert [m.tag for m in a] == [m.tag for m in b]
    for m, n in zip(a, b):
        assert (m.q is None) == (n.q is None)
        if m.q is not None:
            assert np.allclose(m.q, n.q, atol=1e-9)
    kinds = [item["kind"] for step in first.record for item in step]
    assert {"storage", "pickup", "free", "retract", "task"} <= set(kinds)
    bad = [list(step) for step in first.record]
    bad[1] = [{"kind": "free", "q": None}] + bad[1]
    with pytest.raises(ProcessError, match="robot_motions"):
        run_process(cell, plan.actions, recorded=bad)


def _export_all(doc_path: Path, design_path: Path) -> None:
    from robarch.design import load_design
    from robarch.export import ExpandOptions, expand
    from robarch.export.planfile import read_plan_input
    from robarch.export.writers import WRITERS

    plan_input, _ = read_plan_input(doc_path)
    assert plan_input.robot_motions, "a certified plan carries its robot motions"
    cell = Workcell.from_design(load_design(design_path))
    program = expand(cell, plan_input, options=ExpandOptions(seed=0))
    for fmt in ("rapid", "krl", "json"):
        assert WRITERS[fmt](program)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(p.stem for p in FIXTURES.glob("*.json")))
def test_plan_exit_0_means_export_exit_0(name, tmp_path):
    """Every fixture design: a plan `plan` returns exports in every format, from its own motions."""
    from robarch.design import load_design
    from robarch.tamp.document import plan_document

    design_path = FIXTURES / f"{name}.json"
    r = _plan(load_design(design_path), timeout=50.0)
    if not r.status.solved:
        pytest.skip(f"{name}: no plan ({r.status.value}); the invariant holds vacuously")
    doc = tmp_path / f"{name}.plan.json"
    doc.write_text(json.dumps(plan_document(r, seed=0, design_file=str(design_path))))
    _export_all(doc, design_path)


@pytest.mark.slow
def test_exported_free_moves_are_clear_when_checked_densely(tmp_path):
    """The issue's A151_M0: an exported free move (MoveAbsJ / PTP: joint interpolation) that passed its
    checks at 0.05 rad steps cut through a beam between them. Every free move of the exported CantiBoxLeft
    program, checked at points at most 10 mm of swept displacement apart (independently of the certificate's
    adaptive densification), in the scene of its plan step, is clear."""
    from robarch.design import load_design
    from robarch.export.planfile import read_plan_input
    from robarch.geometry.process import RobotProcess
    from robarch.geometry.sweep import SweepBound
    from robarch.tamp.document import plan_document

    design_path = FIXTURES / "CantiBoxLeft.json"
    design = load_design(design_path)
    r = _plan(design, timeout=120.0)
    assert r.status.solved
    doc = tmp_path / "left.plan.json"
    doc.write_text(json.dumps(plan_document(r, seed=0, design_file=str(design_path))))
    plan_input, _ = read_plan_input(doc)
    free = []

    class Recheck(RobotProcess):  # the movements export formats, with the scene each runs in
        def motion(self, kind, tag, q, speed, **kw):
            if kind == "free":
                free.append((tag, np.asarray(q, float), self.checker()))
            return super().motion(kind, tag, q, speed, **kw)

    cell = Workcell.from_design(design)
    Recheck(cell, plan_input.plan.actions, plan_input.trajectories, recorded=plan_input.robot_motions).run_plan()
    assert len(free) > 50
    points = 0
    for tag, q, checker in free:
        sweep = SweepBound(cell.model, checker.attached)
        for a, b in zip(q[:-1], q[1:]):
            n = max(1, int(np.ceil(float(sweep.delta(b - a)) / 10.0)))
            P = a[None] + np.linspace(0.0, 1.0, n + 1)[:, None] * (b - a)[None]
            points += len(P)
            bad = checker.colliding(P)
            assert not bad.any(), f"{tag}: {checker.check(P[int(np.flatnonzero(bad)[0])])}"
    assert points > 10 * len(free)


def _moves(p):
    return [(a.name, a.tag, a.plan_index, [(m.tag, None if m.q is None else np.asarray(m.q).tobytes()) for m in a.movements])
            for a in p.actions]


def test_a_process_resumed_from_the_memo_is_the_process_computed_from_the_start():
    """The step memo: a plan whose first steps ran before starts after them, with the same motions, record and
    generator state as a run from the start; a plan that diverges computes from where it diverges."""
    cell = Workcell.from_design(_spaced_small_design())
    plan = read_sas_plan(_small_plan_text({}), "small.plan")
    acts = list(plan.actions)
    memo = ProcessMemo()
    first = run_process(cell, acts, memo=memo)
    assert memo.resumed == 0 and memo.computed == len(acts)
    again = run_process(cell, acts, memo=memo)
    assert memo.resumed == len(acts) and _moves(again) == _moves(first)
    # a plan cut after step k: its steps all come from the memo, its return home is computed
    k = len(acts) // 2
    fresh = run_process(cell, acts[:k])
    cut = run_process(cell, acts[:k], memo=memo)
    assert _moves(cut) == _moves(fresh)
    assert [[e["kind"] for e in st] for st in cut.record] == [[e["kind"] for e in st] for st in fresh.record]


def test_the_memo_keeps_nothing_of_a_step_that_failed():
    cell = Workcell.from_design(_spaced_small_design())
    acts = list(read_sas_plan(_small_plan_text({}), "small.plan").actions)
    memo = ProcessMemo()
    bad = [acts[0], acts[1], acts[1], acts[3]]  # beam a placed twice: step 3 does not fit the construction state
    with pytest.raises(ProcessError):
        run_process(cell, bad, memo=memo)
    failed_at = memo.computed
    with pytest.raises(ProcessError):
        run_process(cell, bad, memo=memo)
    assert memo.resumed == failed_at  # the steps before the failure, not the failed one
    good = run_process(cell, acts, memo=memo)
    assert _moves(good) == _moves(run_process(cell, acts))
