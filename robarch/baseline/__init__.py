"""Layer 6: the flowchart baseline and the timing model over measured durations.

``flowchart_plan`` (Fig. 5a) and ``transfer_plan`` (Fig. 5c) build plans from a
design's order; ``price`` counts and times a plan's primitive actions with a
:class:`Durations` table and an :class:`ActionMap`; ``compare`` prices plans
against the flowchart over one or several designs.
"""

from robarch.baseline.actionmap import BUILTIN, PRIMITIVES, ActionMap, load_action_map, parse_action_map
from robarch.baseline.compare import BASELINE_LABEL, compare, plan_label
from robarch.baseline.durations import Durations, load_durations, parse_durations
from robarch.baseline.flowchart import flowchart_plan, transfer_plan
from robarch.baseline.order import build_order
from robarch.baseline.planio import read_plan_file, read_plan_text
from robarch.baseline.pricing import Comparison, Priced, Row, minutes, price

__all__ = [
    "BASELINE_LABEL", "BUILTIN", "PRIMITIVES", "ActionMap", "Comparison", "Durations", "Priced", "Row",
    "build_order", "compare", "flowchart_plan", "load_action_map", "load_durations", "minutes",
    "parse_action_map", "parse_durations", "plan_label", "price", "read_plan_file", "read_plan_text",
    "transfer_plan",
]
