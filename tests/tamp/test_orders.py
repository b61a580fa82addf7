"""Free order when the design has no order or a bad one (robarch.tamp.order), on designs written here."""

from __future__ import annotations

import numpy as np
import pytest

from robarch.design import build_design
from robarch.geometry import Workcell
from robarch.search import validate_plan
from robarch.tamp import TampStatus, plan_tamp
from robarch.tamp.order import blocking_graph, geometric_order
from tests.tamp.conftest import _beam, blocked_approach_dict, trapped_clamp_dict
from tests.tamp.test_loop import _task_for


def _six(order: bool = True) -> dict:
    """Two sills, a lintel ('top') on them, a beam ('under') below the lintel and two more beams on the
    platform; the given order builds 'top' before 'under', whose straight-down approach then hits it."""
    d = blocked_approach_dict()
    d["name"] = "BlockedOrder"
    d["beams"] += [_beam("b4", (3000, 0, 50), (3000, 1500, 50)), _beam("b5", (-1000, 0, 50), (-1000, 1500, 50))]
    if order:
        d["assembly_order"] = ["b0", "b1", "top", "under", "b4", "b5"]
    return d


def _assembled(plan) -> list[str]:
    return [a.args[0] for a in plan.actions if a.name.startswith("assemble")]


def test_the_blocking_graph_puts_a_beam_before_the_beam_in_its_way():
    design = build_design(_six(order=False), "six.json")
    cell = Workcell.from_design(design)
    graph = blocking_graph(design, cell, np.random.default_rng(0))
    assert all(not hits for hits in graph["top"]) and all("top" in hits for hits in graph["under"])
    order = geometric_order(design, cell, np.random.default_rng(0))
    assert order.index("under") < order.index("top")
    assert order.index("b0") < order.index("top") and order.index("b1") < order.index("top")


def test_a_given_order_that_blocks_an_approach_fails_fixed_and_plans_free_in_another_order():
    design = build_design(_six(), "six.json")
    fixed = plan_tamp(design, "E06", rng=np.random.default_rng(0), max_level=2)
    # not a proof: the sampler for 'under' ran out among the beams that order builds before it
    assert fixed.status is TampStatus.UNSOLVABLE_INCOMPLETE and not fixed.proofs
    assert fixed.diagnosis.elements == ("under",) and fixed.diagnosis.missing[0].obstacle == "top"
    free = plan_tamp(design, "E06", rng=np.random.default_rng(0), free_order=True)
    assert free.status is TampStatus.SOLVED and free.free_order
    order = _assembled(free.plan)
    assert order.index("under") < order.index("top") and order != list(design.assembly_order)
    assert free.warm_order is not None and free.warm_order != design.assembly_order  # the blocking graph's order
    assert free.certificate.waypoints_checked > 0 and validate_plan(_task_for(free), free.plan).valid


def test_free_order_without_an_order_plans_from_the_blocking_graph_order():
    design = build_design(_six(order=False), "six.json")
    res = plan_tamp(design, "E06", rng=np.random.default_rng(0), free_order=True)
    assert res.status is TampStatus.SOLVED and res.warm_order is not None
    order = _assembled(res.plan)
    assert order.index("under") < order.index("top")
    assert res.certificate.min_clearance_mm is not None and validate_plan(_task_for(res), res.plan).valid


def test_free_order_without_an_order_with_clamps():
    d = trapped_clamp_dict()
    d["beams"][3]["start"], d["beams"][3]["end"] = [600, -172, 430], [1400, -172, 430]  # through the clamp on b0-x
    del d["assembly_order"]
    design = build_design(d, "trapped.json")
    res = plan_tamp(design, "E06", rng=np.random.default_rng(0), free_order=True)
    assert res.status is TampStatus.SOLVED
    plan = res.plan
    detach = next(i for i, a in enumerate(plan.actions) if a.name.startswith("detach") and "b0" in a.args)
    assert detach < next(i for i, a in enumerate(plan.actions) if a.name.startswith("assemble") and "y" in a.args)
    assert validate_plan(_task_for(res), plan).valid


def test_free_order_runs_are_deterministic():
    design = build_design(_six(order=False), "six.json")
    a, b = (plan_tamp(design, "E06", rng=np.random.default_rng(4), free_order=True) for _ in range(2))
    assert a.plan == b.plan and a.warm_order == b.warm_order


@pytest.mark.slow
def test_cantibox_right_e04_needs_only_one_period_per_gripper():
    """Collision facts steer the samplers (TampLoop.steer): b12's first motion is blocked by b13 and b13's
    by b14, which forces a third gripper period; a motion of b12 sampled clear of b13 lets the
    improvement reach the symbolic optimum of 4 gripper actions."""
    from pathlib import Path

    from robarch.design import load_design

    design = load_design(Path(__file__).resolve().parents[2] / "fixtures" / "designs" / "CantiBoxRight.json")
    res = plan_tamp(design, "E04", rng=np.random.default_rng(0))
    assert res.solved and res.plan.counts() == {"assemble": 20, "gripper": 4, "clamp": 0}
    off = plan_tamp(design, "E04", rng=np.random.default_rng(0), steer_rounds=0)
    assert off.plan.counts()["gripper"] == 8
    assert validate_plan(_task_for(res), res.plan).valid


def test_required_before_a_5000_beam_chain_needs_no_recursion():
    from types import SimpleNamespace

    from robarch.tamp.loop import required_before

    n = 5000
    beams = [SimpleNamespace(id=f"b{k}") for k in range(n)]
    joints = [SimpleNamespace(earlier=f"b{k}", later=f"b{k + 1}") for k in range(n - 1)]
    out = required_before(SimpleNamespace(beams=beams, joints=joints, assembly_order=None), fixed_order=False)
    assert len(out[f"b{n - 1}"]) == n - 1 and out["b0"] == frozenset()


def _trapped_y_first():
    d = trapped_clamp_dict()
    d["beams"][3]["start"], d["beams"][3]["end"] = [600, -172, 430], [1400, -172, 430]  # through the clamp on b0-x
    del d["assembly_order"]
    d["beams"] = [d["beams"][0], d["beams"][1], d["beams"][3], d["beams"][2]]  # y listed before x
    return build_design(d, "trapped.json")


def test_the_blocking_graph_includes_the_clamps_motions():
    """y lies where the clamp on b0-x sits: the approaches alone leave y before x (the design's beam order
    breaks the tie), the clamps' motions put x — whose clamp runs into y — first."""
    from robarch.geometry import Workcell
    from robarch.tamp.order import clamp_blockers, geometric_order

    design = _trapped_y_first()
    cell = Workcell.from_design(design)
    assert "y" in clamp_blockers(design, cell, np.random.default_rng(0))["x"]
    plain = geometric_order(design, cell, np.random.default_rng(0), clamp_motions=False)
    assert plain.index("y") < plain.index("x")
    order = geometric_order(design, cell, np.random.default_rng(0))
    assert order.index("x") < order.index("y")


def test_a_sampler_blocked_by_an_earlier_beam_hints_the_order_that_follows():
    """A run under b0 b1 y x whose clamp detach on b0-x found no motion because it runs into y (built
    before x there) hints x before y; a blocker the joints put first (b0) or one built later hints nothing."""
    from robarch.tamp.diagnose import Diagnosis, MissingMotion
    from robarch.tamp.loop import TampResult, TampStatistics
    from robarch.tamp.order import order_hints

    design = _trapped_y_first()

    def result(*missing):
        diag = Diagnosis("unsolvable at the sampling budget", tuple(missing), (), 1, 0, "")
        return TampResult(TampStatus.UNSOLVABLE_INCOMPLETE, None, {}, None, diag, TampStatistics(), design.name, "E06", True)

    stuck = MissingMotion("b0-x", "detach clamp b0-x", "collision", "…", "c1", "y", 3)
    assert order_hints(design, result(stuck), ("b0", "b1", "y", "x")) == {"x": frozenset({"y"})}
    assert order_hints(design, result(stuck), ("b0", "b1", "x", "y")) == {}  # y comes later already
    forced = MissingMotion("x", "assemble x", "collision", "…", "link_6", "b0", 3)
    assert order_hints(design, result(forced), ("b0", "b1", "y", "x")) == {}  # the joint puts b0 first
