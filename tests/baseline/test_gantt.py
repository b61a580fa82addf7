"""Plan timelines (Gantt charts): the bars are the priced actions end to end; the charts are deterministic."""

import pytest

from robarch.baseline import transfer_plan
from robarch.baseline.actionmap import PRIMITIVES
from robarch.baseline.durations import Durations
from robarch.baseline.flowchart import flowchart_plan
from robarch.baseline.gantt import action_seconds, bars, comparison_timeline, plan_chart
from robarch.baseline.pricing import price
from robarch.errors import InputError

pytest.importorskip("matplotlib")


@pytest.fixture
def table():
    return Durations(tuple((k, 30.0 + 10 * i) for i, k in enumerate(PRIMITIVES)))


def test_bars_are_the_priced_actions_end_to_end(chain, table):
    plan = flowchart_plan(chain)
    secs = action_seconds(plan, chain, table)
    assert sum(secs) == pytest.approx(price(plan, chain, table).seconds())
    bs = bars(plan, secs)
    assert len(bs) == len(plan.actions)
    for a, b in zip(bs, bs[1:]):
        assert b.start == pytest.approx(a.start + a.minutes)
    assert {b.group for b in bs} == {"assemble", "gripper", "clamp"}
    assert [b.label for b in bs if b.group == "assemble"] == [a.args[0] for a in plan.actions if a.name.startswith("assemble")]


def test_charts_are_deterministic_and_labelled(chain, table):
    plan = transfer_plan(chain)
    a = plan_chart(plan, "svg", design=chain, durations=table)
    assert a == plan_chart(plan, "svg", design=chain, durations=table)
    text = a.decode()
    assert "assemble" in text and "gripper" in text and "clamp" in text and "min" in text
    png = comparison_timeline([chain], [table], [("transfer", [(plan, "t.plan")])], "png")
    assert png.startswith(b"\x89PNG")
    svg = comparison_timeline([chain], [table], [("transfer", [(plan, "t.plan")])], "svg").decode()
    assert "Flowchart" in svg and "vs flowchart" in svg and "transfer" in svg
    with pytest.raises(InputError, match="expected a .png or .svg"):
        plan_chart(plan, "pdf")
