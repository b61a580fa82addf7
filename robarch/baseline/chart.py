"""A stacked bar chart of a comparison: one bar per plan, one segment per action group (minutes)."""

from __future__ import annotations

import io

from robarch.baseline.pricing import Comparison
from robarch.errors import InputError, Problem
from robarch.plans import GROUPS

FORMATS = ("png", "svg")
_COLORS = {"assemble": "#4c72b0", "gripper": "#dd8452", "clamp": "#55a868"}


def render_chart(comparison: Comparison, fmt: str) -> bytes:
    """The chart as PNG or SVG bytes; deterministic (no dates or random ids in the file)."""
    if fmt not in FORMATS:
        raise InputError([Problem("--chart", f"expected a .png or .svg file name, found '.{fmt}'")])
    try:
        import matplotlib

        matplotlib.use("Agg", force=True)
        from matplotlib.figure import Figure
    except ImportError:
        raise InputError([Problem("--chart", "expected matplotlib installed (pip install 'robarch[chart]'), found none")]) from None

    rows = comparison.all_rows
    fig = Figure(figsize=(2.8 + 1.4 * len(rows), 4.2), dpi=100)
    ax = fig.add_subplot(1, 1, 1)
    labels = [r.label for r in rows]
    bottom = [0.0] * len(rows)
    for g in GROUPS:
        values = [r.minutes(g) for r in rows]
        ax.bar(labels, values, bottom=bottom, label=g, color=_COLORS[g], width=0.6)
        bottom = [b + v for b, v in zip(bottom, values)]
    for x, r in enumerate(rows):
        text = f"{r.minutes():.1f}"
        if r is not comparison.baseline:
            text += f"\n({r.difference_percent(comparison.baseline):+.2f} % vs flowchart)"
        ax.text(x, bottom[x], text, ha="center", va="bottom", fontsize=8)
    ax.set_ylabel("robot time (min)")
    ax.set_ylim(0, max(bottom) * 1.2 if max(bottom) > 0 else 1)
    exp = f" {comparison.experiment}" if comparison.experiment else ""
    ax.set_title(f"{' + '.join(comparison.designs)}: robot time per action group,{exp} plans vs the flowchart baseline",
                 fontsize=9, wrap=True)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False)
    fig.tight_layout()
    buf = io.BytesIO()
    with matplotlib.rc_context({"svg.hashsalt": "robarch", "svg.fonttype": "none"}):
        metadata = {"Date": None, "Creator": None} if fmt == "svg" else {"Software": None}
        fig.savefig(buf, format=fmt, metadata=metadata)
    return buf.getvalue()
