import pytest

from robarch.baseline import compare, transfer_plan
from robarch.baseline.chart import render_chart
from robarch.baseline.durations import Durations
from robarch.baseline.actionmap import PRIMITIVES
from robarch.errors import InputError

pytest.importorskip("matplotlib")


@pytest.fixture
def comparison(chain):
    t = Durations(tuple((k, 60.0) for k in PRIMITIVES))
    return compare([chain], [t], [("transfer", [(transfer_plan(chain), "t.plan")])])


def test_svg_is_deterministic_and_labelled(comparison):
    a, b = render_chart(comparison, "svg"), render_chart(comparison, "svg")
    assert a == b
    text = a.decode()
    assert "<svg" in text and "transfer" in text and "Flowchart" in text and "clamp" in text
    assert "-26.67 %" in text  # 22 min vs 30 min


def test_png(comparison):
    data = render_chart(comparison, "png")
    assert data.startswith(b"\x89PNG") and data == render_chart(comparison, "png")


def test_unknown_format(comparison):
    with pytest.raises(InputError, match="expected a .png or .svg"):
        render_chart(comparison, "pdf")
