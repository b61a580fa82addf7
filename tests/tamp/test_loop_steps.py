"""The TAMP loop step by step (robarch.tamp.TampLoop), on small designs written here."""

from __future__ import annotations

import time

import numpy as np
import pytest

from robarch.design import build_design
from robarch.search import Status, validate_plan
from robarch.search.improve import ImproveOptions, PlanIncumbent, Verdict, improve_plan
from robarch.tamp import MotionMemo, TampLoop, TampOptions, TampStatus, plan_tamp
from robarch.tamp.certify import Certificate, Collision
from robarch.tamp.proofs import clamp_placement_proofs
from robarch.tamp.streams import Binding
from tests.tamp.conftest import _beam, _tools, blocked_approach_dict, trapped_clamp_dict


def _trapped():
    d = trapped_clamp_dict()
    d["beams"][3]["start"], d["beams"][3]["end"] = [600, -172, 430], [1400, -172, 430]  # through the clamp on b0-x
    return build_design(d, "trapped.json")


def _blocked():
    return build_design(blocked_approach_dict(), "blocked.json")


def _loop(design, experiment="E04", **kw) -> TampLoop:
    loop = TampLoop(design, experiment, rng=np.random.default_rng(0), options=TampOptions(**kw))
    loop.setup()
    return loop


def _first_plan(loop: TampLoop):
    loop.state.level = 1
    loop.sample()
    task = loop.ground()
    res = loop.search(task)
    assert res.status is Status.SOLVED
    return task, res.plan


# ------------------------------------------------------------------ sample, ground, search


def test_sample_gives_every_instance_one_motion_per_level():
    loop = _loop(_blocked())
    assert len(loop.insts) == 4 and loop.missing() == loop.insts
    loop.state.level = 1
    assert loop.sample() == 4 and not loop.missing()
    loop.state.level = 2
    assert loop.sample() == 4
    assert all(len(i.outputs) == 2 for i in loop.insts)
    assert len(loop.state.certified) == 8


def test_ground_folds_collision_facts_without_grounding_again():
    loop = _loop(_blocked())
    loop.state.level = 1
    loop.sample()
    task = loop.ground()
    grounder = loop.state.grounder
    traj = next(iter(loop.state.certified))
    loop.add_collision("traj_collides_beam", (traj, "b0"), None)
    again = loop.ground()
    assert loop.state.grounder is grounder  # folded in, not grounded again
    assert len(again.facts) == len(task.facts) + 1  # the complement fact (not-beam_assembled b0)
    loop.regrounding()
    loop.ground()
    assert loop.state.grounder is not grounder


def test_search_assumes_every_motion_free_and_lazy_check_finds_the_block():
    loop = _loop(_blocked())
    task, plan = _first_plan(loop)
    # the first order builds 'top' before 'under': the relied-on pair (under's motion, top) collides
    found = loop.lazy_check(task, plan)
    assert [(key, loop.geo.motions[traj].beam) for _, traj, key, _ in found] == [(("top",), "under")]
    assert loop.state.first_blocked == found[0][0]
    # checked pairs are cached: the same plan finds nothing new
    assert loop.lazy_check(loop.ground(), plan) == []


def test_repair_keeps_the_prefix_that_still_applies():
    loop = _loop(_trapped(), "E06", improve_states=(1, 0))
    task, plan = _first_plan(loop)
    assert loop.lazy_check(task, plan)
    cut = loop.state.first_blocked
    repaired = loop.repair(loop.ground(), plan, cut)
    assert repaired is not None and repaired.actions[:cut] == plan.actions[:cut]
    assert validate_plan(loop.ground(), repaired).valid


def test_dense_check_certifies_a_checked_plan():
    loop = _loop(_blocked())
    loop.state.level = 1
    loop.sample()
    found = loop.search_level()
    assert found is not None
    task, plan, cert = found
    # the plan a level hands back is certified in full: dense check, robot process and clearances
    assert isinstance(cert, Certificate) and cert.process and cert.min_clearance_mm is not None
    dense = loop.dense_check(plan)
    assert isinstance(dense, Certificate) and dense.min_clearance_mm is None and not dense.process  # dense only
    final = loop.certify(task, plan)
    assert final.min_clearance_mm is not None and final.waypoints_checked > 0
    assert final.robot_motions() == cert.robot_motions()  # the process is deterministic


def test_without_process_candidates_a_level_hands_back_the_dense_check_only():
    loop = _loop(_blocked(), process_candidates=False)
    loop.state.level = 1
    loop.sample()
    found = loop.search_level()
    assert found is not None
    _, _, cert = found
    assert isinstance(cert, Certificate) and cert.min_clearance_mm is None and not cert.process


def test_a_dense_collision_with_the_static_cell_drops_the_motion(monkeypatch):
    loop = _loop(_blocked())
    task, plan = _first_plan(loop)
    traj = next(a.args[-1] for a in plan.actions if a.name.startswith("assemble"))
    import robarch.tamp.loop as loopmod

    monkeypatch.setattr(loopmod, "certify", lambda *a, **k: Collision(0, traj, "platform", "link_6", None))
    assert isinstance(loop.dense_check(plan), Collision)
    assert traj not in loop.state.certified and loop.state.dropped == 1 and loop.state.stale


# ------------------------------------------------------------------ improve, publish, interrupt


def test_improve_never_worsens_and_publishes_each_better_plan():
    seen = []
    loop = TampLoop(_trapped(), "E06", rng=np.random.default_rng(0), on_plan=seen.append)
    res = loop.run()
    assert res.status is TampStatus.SOLVED
    assert len(seen) == 1 + res.statistics.improvements
    costs = [len(r.plan) for r in seen]
    assert costs == sorted(costs, reverse=True) and costs[-1] == len(res.plan)
    assert all(r.status is TampStatus.SOLVED and r.certificate is not None for r in seen)
    # every plan handed out (written by the CLI) was certified with its robot process and clearances
    assert all(r.certificate.process and r.certificate.min_clearance_mm is not None for r in seen)
    assert loop.best.plan == res.plan
    assert res.certificate.robot_motions() == seen[-1].certificate.robot_motions()


def test_a_deadline_during_the_improvement_ends_with_the_certified_plan_as_time_limit():
    seen = []
    loop = TampLoop(_trapped(), "E06", rng=np.random.default_rng(0), options=TampOptions(timeout=3600.0))

    def on_plan(r):
        seen.append(r)
        loop.deadline = time.perf_counter() - 1.0  # the deadline passes right after the first certified plan

    loop.on_plan = on_plan
    res = loop.run()
    assert res.status is TampStatus.TIME_LIMIT and loop.state.cut
    assert len(seen) == 1 and res.plan == seen[0].plan and res.certificate.process
    assert res.certificate.robot_motions() == seen[0].certificate.robot_motions()


def test_a_candidate_whose_robot_process_fails_is_never_handed_out(monkeypatch):
    """A cheaper candidate that passes the lazy and dense checks is process-certified before it is kept:
    when its robot process has no motion (and nothing can be learnt) it is passed over, on_plan never sees it;
    when the process is found, the kept plan carries it."""
    import robarch.tamp.loop as loopmod

    seen = []
    loop = TampLoop(_trapped(), "E06", rng=np.random.default_rng(0), on_plan=seen.append)
    loop.setup()
    loop.state.level = 1
    loop.sample()
    task, plan, cert = loop.search_level()
    loop.publish(plan, cert, task)
    inc = loopmod._LoopIncumbent(loop, task, plan, cert)
    real_cost = loopmod.plan_cost
    cand = list(inc.view().ops)  # the same steps, offered as if cheaper
    monkeypatch.setattr(loopmod, "plan_cost", lambda c, ops: real_cost(c, ops) - (1.0 if ops is cand else 0.0))
    real = loopmod.certify

    def failing(geo, domain, plan, **kw):
        if kw.get("clearance", True):
            return Collision(0, None, "pickup station", "link_5", None, "process", "pick up: no motion")
        return real(geo, domain, plan, **kw)

    calls = []
    monkeypatch.setattr(loopmod, "certify", lambda *a, **kw: calls.append(kw) or failing(*a, **kw))
    assert inc.offer(cand, "test") is Verdict.WORSE and len(seen) == 1 and inc.plan is plan
    # offered again (a later round finds it again): passed over without running its process once more
    made = len(calls)
    assert inc.offer(cand, "test") is Verdict.WORSE and len(calls) == made and len(seen) == 1
    monkeypatch.setattr(loopmod, "certify", real)
    inc = loopmod._LoopIncumbent(loop, task, plan, cert)
    assert inc.offer(cand, "test") is Verdict.BETTER and len(seen) == 2
    assert seen[-1].certificate.process and seen[-1].certificate.min_clearance_mm is not None


def test_keyboard_interrupt_hands_back_the_best_certified_plan():
    seen = []

    def on_plan(r):
        seen.append(r)
        raise KeyboardInterrupt  # as if Ctrl-C came right after the first certified plan

    res = TampLoop(_trapped(), "E06", rng=np.random.default_rng(0), on_plan=on_plan).run()
    assert res.status is TampStatus.INTERRUPTED and res.plan is not None and res.plan == seen[0].plan
    early = TampLoop(_trapped(), "E06", rng=np.random.default_rng(0),
                     progress=lambda p: (_ for _ in ()).throw(KeyboardInterrupt) if p.phase == "search" else None).run()
    assert early.status is TampStatus.INTERRUPTED and early.plan is None


def test_progress_counts_instances_and_reports_the_best_cost():
    reports = []
    res = plan_tamp(_trapped(), "E06", rng=np.random.default_rng(0), progress=reports.append)
    assert res.solved
    last = reports[-1]
    assert last.phase == "done" and last.instances_total == 8 and last.instances_done == 8  # 4 beams, 2 joints x 2
    assert last.best_cost == len(res.plan) and last.improvements == res.statistics.improvements
    assert all(r.best_cost is None for r in reports[: next(i for i, r in enumerate(reports) if r.best_cost is not None)])


def test_improve_plan_is_the_search_side_pipeline_too():
    from robarch.generate import generate
    from robarch.pddl import Grounder, parse_domain, parse_problem
    from robarch.search.compiled import Compiled
    from robarch.search.engine import plan_cost

    files = generate(_trapped(), "E05")
    d = parse_domain(files.domain)
    task = Grounder(d, parse_problem(files.problem, domain=d)).ground()
    res = __import__("robarch.search", fromlist=["solve"]).solve(task, improve=False)
    c = Compiled(task)
    from robarch.tamp.loop import _op_indices

    ops = _op_indices(c, task, res.plan)
    seen = []
    inc = PlanIncumbent(c, ops, on_better=seen.append)
    improve_plan(inc, options=ImproveOptions(first_states=250, max_states=1000))
    assert plan_cost(c, inc.ops) <= plan_cost(c, ops)
    assert all(plan_cost(c, b) < plan_cost(c, a) for a, b in zip([ops] + seen, seen))

    class Refuse(PlanIncumbent):
        def offer(self, candidate, what):
            return Verdict.STOP

    refused = Refuse(c, ops)
    improve_plan(refused, options=ImproveOptions(first_states=250, max_states=1000))
    assert refused.ops == ops


# ------------------------------------------------------------------ sampling that keeps going


def _fails_at_level_one(binding: Binding) -> Binding:
    def fn(*inputs, level=1, **kw):
        if level <= 1:
            return iter(())  # this level's tries all fail
        return binding.fn(*inputs, level=level, **kw)

    return Binding(binding.name, binding.kind, fn)


def test_a_sampler_that_finds_nothing_at_level_one_gets_more_tries_and_the_run_plans():
    loop = TampLoop(_blocked(), "E04", rng=np.random.default_rng(0))
    loop.setup()
    hard = next(i for i in loop.insts if "under" in i.inputs)
    hard.binding = _fails_at_level_one(hard.binding)
    res = loop.run()
    assert res.status is TampStatus.SOLVED and res.statistics.levels == 2
    assert hard.gen_level == 2 and hard.outputs
    assert validate_plan(loop.state.last_task, res.plan).valid


def test_running_out_of_samples_is_not_a_proof():
    loop = TampLoop(_blocked(), "E04", rng=np.random.default_rng(0), options=TampOptions(max_level=2))
    loop.setup()
    for inst in loop.insts:
        if "under" in inst.inputs:
            inst.binding = Binding(inst.binding.name, inst.binding.kind, lambda *a, level=1, **kw: iter(()))
    res = loop.run()
    assert res.status is TampStatus.UNSOLVABLE_INCOMPLETE and not res.proofs
    assert res.diagnosis.status == "unsolvable at the sampling budget"


# ------------------------------------------------------------------ proofs


def _clamped_on_the_ground() -> dict:
    """A clamped joint on a beam lying on the platform: the clamp hangs below the joint, into the platform."""
    types, tools = _tools(True)
    return {
        "format": "robarch.design/1", "name": "GroundClamp", "units": "mm", "tool_types": types, "tools": tools,
        "beams": [
            _beam("b0", (0, 0, 50), (2000, 0, 50)),
            _beam("x", (1000, -800, 150), (1000, 800, 150), method="clamped", assembly_direction=[0, 0, -1]),
        ],
        "joints": [{"earlier": "b0", "later": "x", "clamp_type": "CL3"}],
        "assembly_order": ["b0", "x"],
    }


def test_a_joint_whose_clamp_reaches_into_the_platform_is_proven_unsolvable():
    design = build_design(_clamped_on_the_ground(), "ground.json")
    res = plan_tamp(design, "E06", rng=np.random.default_rng(0))
    assert res.status is TampStatus.UNSOLVABLE_PROVEN and res.statistics.samples == 0
    assert [(p.kind, p.element) for p in res.proofs] == [("no clamp placement", "b0-x")]
    assert "into the platform" in res.diagnosis.text
    # raised on sills, the same joint has a placement
    d = _clamped_on_the_ground()
    for b in d["beams"]:
        b["start"][2] += 400
        b["end"][2] += 400
    from robarch.geometry import Workcell

    assert clamp_placement_proofs(Workcell.from_design(build_design(d, "raised.json"))) == []


def test_a_task_unsolvable_with_every_motion_free_is_proven():
    from dataclasses import replace

    from robarch.pddl.ast import And, Atom

    loop = _loop(_blocked())
    assert loop.prove_symbolic() is None  # solvable with every motion free
    # a goal no action reaches (the design loader rejects designs like that, so the problem is edited here)
    loop.problem = replace(loop.problem, goal=And((loop.problem.goal, Atom("beam_assembled", ("nosuchbeam",)))))
    proof = loop.prove_symbolic()
    assert proof is not None and proof.kind == "no symbolic plan" and loop.state.proofs == [proof]


# ------------------------------------------------------------------ options and memo


def test_options_are_keyword_arguments_not_globals():
    with pytest.raises(TypeError):
        TampOptions(True)  # keyword-only
    a = plan_tamp(_trapped(), "E06", rng=np.random.default_rng(0), improve_states=(1, 0))
    b = plan_tamp(_trapped(), "E06", rng=np.random.default_rng(0), options=TampOptions(improve_states=(1, 0)))
    assert a.plan == b.plan and a.statistics.improvements == 0


@pytest.mark.parametrize("kw, field", [
    ({"period_moves": -1}, "period_moves"), ({"density": 0}, "density"), ({"level_search_states": 0}, "level_search_states"),
    ({"repair_states": 2.5}, "repair_states"), ({"max_level": True}, "max_level"), ({"max_level": -1}, "max_level"), ({"timeout": float("nan")}, "timeout"),
    ({"timeout": 0}, "timeout"), ({"final_reserve_s_per_step": -1.0}, "final_reserve_s_per_step"),
    ({"improve_states": (1000,)}, "improve_states"), ({"improve_states": (1, -2)}, "improve_states"),
    ({"period_heuristic": "ff"}, "period_heuristic"), ({"free_order": "yes"}, "free_order"),
    ({"costs": {"assemble": float("inf")}}, "costs"), ({"costs": {"assemble": -1}}, "costs"),
])
def test_options_made_in_python_are_checked_when_made(kw, field):
    """Options the CLI never sees (Python callers, bench scripts): one ValueError naming the field, never a run
    that misbehaves later."""
    with pytest.raises(ValueError, match=rf"^TampOptions\.{field}: expected"):
        TampOptions(**kw)


def test_improve_options_are_checked_when_made():
    from robarch.search.improve import ImproveOptions

    for kw in ({"first_states": -1}, {"max_states": 1.5}, {"period_moves": None}, {"space_states": True}):
        with pytest.raises(ValueError, match=next(iter(kw))):
            ImproveOptions(**kw)
    assert TampOptions(level_search_states=None, steer_rounds=0, improve_states=(1, 0)).levels() > 0


def test_a_motion_memo_belongs_to_one_cell():
    from robarch.geometry import Workcell

    design = _trapped()
    cell = Workcell.from_design(design)
    memo = MotionMemo()
    plan_tamp(design, "E06", rng=np.random.default_rng(0), cell=cell, reuse=memo)
    assert memo.cell is cell
    again = plan_tamp(design, "E06", rng=np.random.default_rng(0), cell=cell, reuse=memo)
    assert again.statistics.sampler_calls == 0
    other = plan_tamp(design, "E06", rng=np.random.default_rng(0), cell=Workcell.from_design(design), reuse=memo)
    assert other.statistics.sampler_calls > 0  # another cell: nothing reused
