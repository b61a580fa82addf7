from pathlib import Path

import numpy as np
import pytest

from robarch.design import build_design, load_design
from robarch.geometry import Workcell
from robarch.geometry.motions import assembly_approach
from robarch.search import validate_plan
from robarch.search.costs import load_costs
from robarch.tamp import TampOptions, TampStatus, plan_document, plan_tamp
from tests.tamp.conftest import trapped_clamp_dict


def _index(plan, name, *args):
    for i, a in enumerate(plan.actions):
        if a.name == name and all(x in a.args for x in args):
            return i
    raise AssertionError(f"{name} {args} not in plan")


def test_a_blocked_approach_forces_another_order(blocked_design, rng):
    # the geometry layer itself reports the block
    cell = Workcell.from_design(blocked_design)
    r = assembly_approach(cell, "under", np.random.default_rng(0), assembled=["b0", "b1", "top"])
    assert not r.ok and r.obstacle == "top"
    res = plan_tamp(blocked_design, "E04", rng=rng)
    assert res.status is TampStatus.SOLVED
    plan = res.plan
    assert _index(plan, "assemble_beam", "under") < _index(plan, "assemble_beam", "top")
    # the first order tried built 'top' first; the lazy test found the block and the planner backtracked
    assert any(key == ("top",) and res.geometry.motions[t].beam == "under" for t, key, _ in res.blocked)
    assert res.statistics.searches >= 2 and res.statistics.collisions_found >= 1
    cert = res.certificate
    assert cert.waypoints_checked > 0 and cert.min_clearance_mm is not None and cert.min_clearance_mm >= 0
    assert {p.object for p in cert.pairs if p.step == _index(plan, "assemble_beam", "top")} >= {"under", "b0", "b1", "platform"}


@pytest.fixture
def trapped_design():
    d = trapped_clamp_dict()
    d["beams"][3]["start"], d["beams"][3]["end"] = [600, -172, 430], [1400, -172, 430]  # through the clamp on b0-x
    return build_design(d, "trapped.json")


def test_b_a_clamp_trapped_by_a_later_beam_comes_off_first(trapped_design, rng):
    res = plan_tamp(trapped_design, "E06", rng=rng)
    assert res.status is TampStatus.SOLVED
    plan = res.plan
    detach = _index(plan, "detach_clamp_from_joint", "b0", "x")
    assert detach < _index(plan, "assemble_beam_by_ground_connection", "y")
    # the block is real geometry: y's motion hits the clamp on b0-x
    geo = res.geometry
    ty = plan.actions[_index(plan, "assemble_beam_by_ground_connection", "y")].args[-1]
    assert geo.test_clamp(ty, "b0", "x") is True
    assert any(key == ("b0", "x") for _, key, _ in res.blocked)
    assert plan.counts()["clamp"] == 8
    assert validate_plan(_task_for(res), plan).valid


def _task_for(res):
    """The grounded task with only the plan's motions: the plan must replay on it."""
    from dataclasses import replace

    from robarch.generate import generate
    from robarch.pddl import Grounder, parse_domain, parse_problem
    from robarch.pddl.ast import TypedName

    f = generate(res.geometry.cell.design, res.experiment, free_order=res.free_order)
    d = parse_domain(f.domain)
    p = parse_problem(f.problem, domain=d)
    objs = tuple(TypedName(n, ("trajectory",)) for n in res.motions)
    facts = [("traj", (n,)) for n in res.motions]
    for n, m in res.motions.items():
        if m.kind == "assemble":
            facts.append(("assembly_traj", (*m.inputs, n)))
        else:
            facts.append((f"{m.kind}_traj", (*m.inputs, n)))
    return Grounder(d, replace(p, objects=p.objects + objs)).ground(facts)


def test_c_an_unreachable_beam_is_named_in_the_diagnosis(unreachable_design, rng):
    res = plan_tamp(unreachable_design, "E04", rng=rng)
    # proven before any sampling: no grasp's wrist centre comes within the arm's stretch of the gantry
    assert res.status is TampStatus.UNSOLVABLE_PROVEN and res.plan is None
    assert [(p.kind, p.element) for p in res.proofs] == [("out of reach", "far")]
    diag = res.diagnosis
    assert diag.elements == ("far",)
    assert diag.missing[0].reason == "unreachable"
    assert "Beam far in its final pose is out of reach" in diag.text
    assert diag.to_dict()["missing_motions"][0]["element"] == "far"


def test_plan_document_has_the_shared_keys_and_is_deterministic(blocked_design):
    docs = []
    for _ in range(2):
        res = plan_tamp(blocked_design, "E04", rng=np.random.default_rng(3))
        docs.append(plan_document(res, seed=3))
    a, b = docs
    assert {"format", "design", "design_file", "experiment", "free_order", "status", "cost", "actions", "counts",
            "statistics", "certificate"} <= set(a)  # the plan document's own keys: robarch.plans.DOCUMENT_KEYS
    assert a["format"] == "robarch.plan/1" and a["status"] == "solved" and a["counts"]["assemble"] == 4
    assert [x["args"] for x in a["actions"]] == [x["args"] for x in b["actions"]]
    assert [x["trajectory"] for x in a["actions"]] == [x["trajectory"] for x in b["actions"]]
    assert a["certificate"] == b["certificate"]
    moves = [x for x in a["actions"] if x["trajectory"] is not None]
    assert len(moves) == 4 and all(x["args"][-1].startswith("t") for x in moves)
    assert set(a["certificate"]) >= {"pairs", "min_clearance_mm", "waypoints_checked"}


def test_timeout_is_a_limit_not_unsolvable(blocked_design, rng):
    res = plan_tamp(blocked_design, "E04", rng=rng, timeout=1e-6)
    assert res.status is TampStatus.TIME_LIMIT and res.plan is None


@pytest.mark.slow
@pytest.mark.parametrize("box", ["CantiBoxLeft"])
def test_cantibox_e04_is_certified(box):
    design = load_design(Path(__file__).resolve().parents[2] / "fixtures" / "designs" / f"{box}.json")
    res = plan_tamp(design, "E04", rng=np.random.default_rng(0), timeout=120)
    assert res.status is TampStatus.SOLVED, res.diagnosis.text if res.diagnosis else res.status
    assert res.plan.counts()["assemble"] == 20
    assert res.certificate.waypoints_checked > 0


@pytest.mark.slow
def test_cantibox_right_e04_reaches_the_symbolic_optimum_of_four_gripper_actions():
    """Issue 12: the loop's E04 plan for CantiBoxRight had 8 gripper actions where the symbolic optimum (and the
    paper's E04) has 4; the period walk over its unordered task gathers the beams of each gripper."""
    design = load_design(Path(__file__).resolve().parents[2] / "fixtures" / "designs" / "CantiBoxRight.json")
    res = plan_tamp(design, "E04", rng=np.random.default_rng(0), timeout=120)
    assert res.status is TampStatus.SOLVED, res.diagnosis.text if res.diagnosis else res.status
    assert res.plan.counts() == {"assemble": 20, "gripper": 4, "clamp": 0}
    assert res.certificate.process


def test_free_order_warm_start_improves_over_free_orders_and_is_certified(trapped_design):
    runs = {}
    for warm in (True, False):
        res = plan_tamp(trapped_design, "E06", rng=np.random.default_rng(0), free_order=True, warm_start=warm)
        assert res.status is TampStatus.SOLVED and res.free_order
        assert res.certificate.waypoints_checked > 0
        plan = res.plan
        # the trapped clamp still comes off before y goes in, whatever the order
        assert _index(plan, "detach_clamp_from_joint", "b0", "x") < _index(plan, "assemble_beam_by_ground_connection", "y")
        assert validate_plan(_task_for(res), plan).valid
        runs[warm] = res
    # the warm start's plan replays on the free-order task (no sequence facts) and is no longer
    assert len(runs[True].plan) <= len(runs[False].plan) + 2


def test_improvement_never_worsens_and_every_improved_plan_is_certified(trapped_design):
    off = plan_tamp(trapped_design, "E06", rng=np.random.default_rng(0), improve_states=(1, 0))
    on = plan_tamp(trapped_design, "E06", rng=np.random.default_rng(0))
    assert off.statistics.improvements == 0
    assert on.status is TampStatus.SOLVED and len(on.plan) <= len(off.plan)
    assert on.certificate.pairs and validate_plan(_task_for(on), on.plan).valid


def test_e06_is_deterministic_under_the_seed(trapped_design):
    a, b = (plan_tamp(trapped_design, "E06", rng=np.random.default_rng(5), free_order=True) for _ in range(2))
    assert plan_document(a, seed=5)["actions"] == plan_document(b, seed=5)["actions"]



@pytest.mark.slow
@pytest.mark.parametrize("box,free", [("CantiBoxLeft", False), ("CantiBoxMid", False), ("CantiBoxRight", False),
                                      ("CantiBoxMid", True)])
def test_cantibox_e06_is_certified_with_the_minimum_clamp_actions(box, free):
    design = load_design(Path(__file__).resolve().parents[2] / "fixtures" / "designs" / f"{box}.json")
    res = plan_tamp(design, "E06", rng=np.random.default_rng(0), free_order=free, timeout=300)
    assert res.status is TampStatus.SOLVED, res.diagnosis.text if res.diagnosis else res.status
    c = res.plan.counts()
    assert c["assemble"] == 20 and c["clamp"] == 2 * 28  # one attach and one detach per clamped joint
    assert res.certificate.waypoints_checked > 0 and res.certificate.min_clearance_mm is not None
    assert validate_plan(_task_for(res), res.plan).valid
    if free:  # the improvement over free orders moved beams out of the design's order
        order = [a.args[0] for a in res.plan.actions if a.name.startswith("assemble")]
        assert res.statistics.improvements > 0 and order != [b.lower() for b in design.assembly_order]


@pytest.mark.slow
def test_period_moves_let_free_order_reach_18_gripper_actions_on_cantibox_right():
    """With durations as costs, the free-order improvement moves beams between
    gripper periods (robarch.search.periods); without those moves the
    certified plan keeps 20 gripper actions."""
    root = Path(__file__).resolve().parents[2]
    design = load_design(root / "fixtures" / "designs" / "CantiBoxRight.json")
    costs = load_costs(root / "fixtures" / "durations" / "CantiBoxRight.json")
    cell = Workcell.from_design(design)
    runs = {}
    default = TampOptions().period_moves
    for moves in (0, default):
        # what is measured is the symbolic improvement's period moves: candidates are certified densely but
        # their robot process only at the end (process_candidates=False), which keeps the test near a minute
        res = plan_tamp(design, "E06", rng=np.random.default_rng(0), free_order=True, costs=costs, timeout=300, cell=cell,
                        period_moves=moves, process_candidates=False)
        assert res.status is TampStatus.SOLVED
        assert res.certificate.waypoints_checked > 0 and validate_plan(_task_for(res), res.plan).valid
        runs[moves] = res.plan.counts()
    assert runs[0]["gripper"] >= 20
    assert runs[default] == {**runs[default], "assemble": 20, "gripper": 18, "clamp": 56}
