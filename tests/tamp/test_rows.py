"""Issue 12's table, row by row, as users run it (the CLI in-process), on designs of the same kind
written or generated here: the frame3 kind (the docs' example), a multi-box cell on a long gantry, a
portal-frame grid. Each plan found is exported (plan exit 0 ⇒ export exit 0)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robarch.design.synth import synthesize
from robarch_cli.main import main

DESIGNS = Path(__file__).resolve().parents[2] / "fixtures" / "designs"


def _plan(args: list[str]):
    return CliRunner().invoke(main, ["plan", *args], catch_exceptions=False)


def _exports(plan: Path, tmp_path: Path) -> None:
    for fmt in ("rapid", "krl", "json"):
        r = CliRunner().invoke(main, ["export", str(plan), "--format", fmt, "--out", str(tmp_path / f"prog-{fmt}")],
                               catch_exceptions=False)
        assert r.exit_code == 0, (fmt, r.output)


def _write(tmp_path: Path, kind: str, size: int, seed: int) -> Path:
    """The generated design under a short name (KRL identifiers hold 24 characters; the generator's
    names, e.g. synth_portal_10_s0, make 26 with the exporter's prefix: export --format krl exits 12)."""
    d = synthesize(kind, size, seed)
    for name, text in d.files().items():
        if name.endswith(".urdf"):
            (tmp_path / name).write_text(text)
    short = f"{kind}{size}s{seed}"
    (tmp_path / f"{short}.json").write_text(json.dumps({**d.document, "name": short}))
    return tmp_path / f"{short}.json"


# ------------------------------------------------------------------ frame3 / frame8 (docs/design-format.md)


def test_frame3_is_proven_unsolvable_for_e06_and_names_the_joint(tmp_path):
    r = _plan([str(DESIGNS / "frame3.json"), "-e", "E06", "--json"])
    assert r.exit_code == 10, r.output
    doc = json.loads(r.stdout)
    assert doc["status"] == "unsolvable_proven"
    assert "b0-b1" in doc["diagnosis"]["text"] and "platform" in doc["diagnosis"]["text"]


def test_the_docs_example_frame3_raised_plans_e06_and_exports(tmp_path):
    out = tmp_path / "frame3_raised.json"
    r = _plan([str(DESIGNS / "frame3_raised.json"), "-e", "E06", "--out", str(out)])
    assert r.exit_code == 0, r.output
    doc = json.loads(out.read_text())
    assert doc["status"] == "solved" and doc["counts"]["assemble"] == 3 and doc["counts"]["clamp"] == 4
    assert doc["certificate"]["process"]["certified"]
    _exports(out, tmp_path)
    doc_md = (Path(__file__).resolve().parents[2] / "docs" / "design-format.md").read_text()
    assert "fixtures/designs/frame3_raised.json" in doc_md  # the worked example is a design that plans E06


# ------------------------------------------------------------------ a multi-box cell on a long gantry


@pytest.mark.slow
def test_a_two_box_cell_on_a_long_gantry_plans_e06_and_exports(tmp_path):
    """The generator's multi-box cell (two boxes side by side, 28 beams, its own gantry URDF with the
    longer X travel); the issue's 60-beam cell of this kind ended in exit 10 on one sampler's misses."""
    design = _write(tmp_path, "cell", 28, 0)
    assert list(tmp_path.glob("*.urdf"))  # the long gantry
    out = tmp_path / "cell.json"
    r = _plan([str(design), "-e", "E06", "--out", str(out), "--timeout", "300"])
    assert r.exit_code == 0, r.output
    doc = json.loads(out.read_text())
    assert doc["status"] == "solved" and doc["counts"]["assemble"] == 28 and doc["certificate"]["process"]["certified"]
    _exports(out, tmp_path)


# ------------------------------------------------------------------ portal-frame grids


@pytest.mark.slow
def test_a_portal_grid_plans_e06_and_exports(tmp_path):
    design = _write(tmp_path, "portal", 20, 0)
    out = tmp_path / "portal.json"
    r = _plan([str(design), "-e", "E06", "--out", str(out), "--timeout", "300"])
    assert r.exit_code == 0, r.output
    assert json.loads(out.read_text())["counts"]["assemble"] == 20
    _exports(out, tmp_path)


@pytest.mark.slow
def test_a_portal_grid_whose_hard_samplers_need_a_higher_level_plans(tmp_path):
    """A portal grid on a starved sampling budget (1 gantry sample per try, 1 try, 1 grasp): at level 1
    five samplers — a clamp detach among them — find nothing. That is no proof and does not end the run
    (the issue's row: exit 10 at level 1 on one clamp detach); they get fresh generators with more
    gantry samples and grasps at level 2, where the run plans; the plan exports."""
    from robarch.design import load_design
    from robarch.tamp import TampLoop, TampOptions, TampStatus
    from robarch.tamp.document import plan_document

    path = _write(tmp_path, "portal", 10, 0)
    starved = {"n_gantry": 1, "patience": 1, "extra_gantry": 1, "max_grasps": 1}
    said = []
    loop = TampLoop(load_design(path), "E06", rng=np.random.default_rng(0), options=TampOptions(stream_options=starved),
                    progress=lambda p: said.append(p.message) if p.phase == "sample" else None)
    res = loop.run()
    assert res.status is TampStatus.SOLVED and res.statistics.levels == 2
    assert any("level 1:" in m and "still without a motion" in m for m in said)
    raised = {i.stream for i in loop.insts if i.gen_level > 1}
    assert "sample_detach_motion" in raised  # a clamp detach that found nothing at level 1
    doc = tmp_path / "portal.plan.json"
    doc.write_text(json.dumps(plan_document(res, seed=0, design_file=str(path))))
    _exports(doc, tmp_path)
