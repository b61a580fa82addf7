"""``robarch export --format html``: one self-contained viewer page (structure, without a browser)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from tests.export.viz_support import export, mini_replay

pytest.importorskip("plotly", reason="plotly (extra 'viewer') is not installed")


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    out = export("html", tmp_path_factory.mktemp("html") / "out")
    return (out / "Mini.html").read_text(encoding="utf-8")


def _data(page: str) -> dict:
    m = re.search(r'<script id="robarch-data" type="application/json">(.*?)</script>', page, re.S)
    assert m
    return json.loads(m.group(1))


def test_the_page_is_self_contained(page):
    assert page.startswith("<!DOCTYPE html>")
    # no network at view time: no script or stylesheet from elsewhere
    assert not re.search(r'<script[^>]+src=', page)
    assert not re.search(r'<link[^>]+href=["\']https?:', page)
    assert "plotly.js v" in page or "plotly.js" in page  # the library is inside the page
    for needle in ('id="play"', 'id="scrub"', 'id="steptable"', 'data-cam="top"', 'id="state"'):
        assert needle in page


def test_the_data_is_the_replay(page):
    d = _data(page)
    replay, cell, pi, _ = mini_replay()
    assert d["design"] == "Mini" and d["time_unit"] == "min"
    assert [s["action"] for s in d["steps"]] == [str(a) for a in pi.plan.actions]
    assert d["duration"] == pytest.approx(replay.duration, abs=1e-5)
    assert {o["id"] for o in d["objects"]} == {"a", "b", "c", "g3", "c1", "c2"}
    # the page's kinematic tree is the model's: its forward kinematics, redone here, is the model's
    model = cell.model
    q = replay.q[len(replay.q) // 2]
    L = d["links"]
    T = []
    for i in range(len(L["parent"])):
        O = np.vstack([np.asarray(L["origin"][i]).reshape(3, 4), [0, 0, 0, 1]])
        base = O if L["parent"][i] < 0 else T[L["parent"][i]] @ O
        j = L["joint"][i]
        if j >= 0:
            M = np.eye(4)
            ax = np.asarray(L["axis"][i])
            v = q[j] / 1000.0 if L["prismatic"][i] else q[j]
            if L["prismatic"][i]:
                M[:3, 3] = ax * v
            else:
                K = np.array([[0, -ax[2], ax[1]], [ax[2], 0, -ax[0]], [-ax[1], ax[0], 0]])
                M[:3, :3] = np.eye(3) + np.sin(v) * K + (1 - np.cos(v)) * K @ K
            base = base @ M
        T.append(base)
    F = model.fk(q)
    ti = L["tool_interface"]
    assert np.abs(T[ti][:3, 3] - F[ti][:3, 3] / 1000.0).max() < 1e-5
    # every step's clearance is the certificate's smallest for that step
    cert = {}
    for p in mini_replay()[3]["certificate"]["pairs"]:
        if not p["contact_allowed"]:
            cert[p["step"]] = min(cert.get(p["step"], 1e9), p["clearance_mm"])
    assert {s["step"]: s["clearance_mm"] for s in d["steps"] if s["clearance_mm"] is not None} == cert
    for s in d["steps"]:
        assert s["t0"] - 1e-9 <= s["focus"] <= s["t1"] + 1e-9


def test_same_plan_same_page(page, tmp_path):
    assert (export("html", tmp_path / "again") / "Mini.html").read_text(encoding="utf-8") == page
