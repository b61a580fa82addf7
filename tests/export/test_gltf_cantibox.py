"""The views of a real plan: CantiBoxLeft E06 (fixed order, measured durations) as glTF and viewer page —
structure checked as for the mini design, sizes within the issue's bound (20 MB)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from tests.export import gltf_eval as ge
from tests.export.viz_support import ROOT, run

pytestmark = pytest.mark.slow
BOX = "CantiBoxLeft"


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    d = tmp_path_factory.mktemp("cantibox")
    plan = d / f"{BOX}.E06.json"
    r = run("plan", ROOT / "fixtures" / "designs" / f"{BOX}.json", "-e", "E06", "--costs",
            ROOT / "fixtures" / "durations" / f"{BOX}.json", "--out", plan)
    assert r.exit_code == 0, r.output
    out = {}
    for fmt in ("gltf", "html"):
        r = run("export", plan, "--format", fmt, "--out", d / fmt)  # durations: the default file beside the design
        assert r.exit_code == 0, r.output
        out[fmt] = next((d / fmt).iterdir())
    return plan, out


def test_gltf_of_cantibox(exported):
    plan, out = exported
    data = out["gltf"].read_bytes()
    assert len(data) < 20e6
    doc, binary = ge.read_glb(data)
    names = {n["name"] for n in doc["nodes"]}
    pdoc = json.loads(plan.read_text())
    design = json.loads((ROOT / "fixtures" / "designs" / f"{BOX}.json").read_text())
    assert {b["id"] for b in design["beams"]} | {t["id"] for t in design["tools"]} <= names
    ex = doc["animations"][0]["extras"]
    end = max(float(ge.accessor(doc, binary, s["input"]).max()) for s in doc["animations"][0]["samplers"])
    assert ex["plan_minutes"] == pytest.approx(pdoc["cost"] / 60.0, rel=1e-6)  # the plan's cost is its measured seconds
    assert end == pytest.approx(ex["plan_minutes"], rel=0.01)
    assert len(ex["steps"]) == len(pdoc["actions"])
    # at the end every beam is at its design pose (mm -> m), checked through the node tree
    W = ge.world_matrices(doc, binary, end, below="robarch")
    from robarch.design import load_design
    from robarch.geometry.scene import beam_pose

    d = load_design(ROOT / "fixtures" / "designs" / f"{BOX}.json")
    for b in d.beams:
        assert np.abs(W[b.id][:3, 3] - beam_pose(b)[:3, 3] / 1000.0).max() < 1e-6


def test_html_of_cantibox(exported):
    _, out = exported
    text = out["html"].read_text(encoding="utf-8")
    assert len(text.encode()) < 20e6
    data = json.loads(re.search(r'<script id="robarch-data" type="application/json">(.*?)</script>', text, re.S).group(1))
    assert len(data["steps"]) > 50 and data["time_source"] == "measured durations"
    assert sum(s["clearance_mm"] is not None for s in data["steps"]) >= 20
