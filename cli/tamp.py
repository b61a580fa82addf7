"""``robarch plan DESIGN --experiment E04|E06``: the TAMP loop on the command line.

:func:`run_tamp` is called by ``cli/plan.py``. Progress (level, samples,
collision checks, searches) goes to stderr; the plan goes to ``--out``
(``.json``: the ``robarch.plan/1`` document with trajectories and the
certificate; ``.plan``: sas_plan text) or, with ``--json``, to stdout.
Exit codes: 0 certified plan, 10 no plan at the sampling budget (with a
diagnosis), 11 time limit, 2 bad input.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from cli import exitcodes
from cli.terminal import Terminal


def run_tamp(term: Terminal, design_path: str, *, experiment: str, free_order: bool = False, costs: str | None = None,
             timeout: float | None = None, seed: int = 0, out: str | None = None, as_json: bool = False,
             render_dir: str | None = None) -> int:
    """Plan ``experiment`` for the design at ``design_path`` with the TAMP loop; returns the exit code."""
    import numpy as np

    from robarch.design import load_design
    from robarch.io import write_file
    from robarch.plans import status_of, write_sas_plan
    from robarch.search.costs import load_costs
    from robarch.tamp import plan_document, plan_tamp

    t0 = time.perf_counter()
    design = load_design(design_path)
    for w in design.warnings:
        term.warning(str(w))
    cost_map = load_costs(costs) if costs else None
    last = [0.0]

    def progress(p) -> None:
        if as_json:
            return
        now = time.perf_counter()
        if p.phase in ("sample", "done") or now - last[0] > 0.5:
            last[0] = now
            term.err.print(f"[{p.elapsed:6.1f} s] level {p.level} · samples {p.samples} · checks {p.checks} · "
                           f"searches {p.searches} · {p.phase}: {p.message}", markup=False, highlight=False)

    result = plan_tamp(design, experiment, rng=np.random.default_rng(seed), free_order=free_order, costs=cost_map,
                       timeout=timeout, search_seed=0, progress=progress)
    elapsed = time.perf_counter() - t0
    status = status_of(result.status, has_plan=result.plan is not None)
    code = exitcodes.code_for_status(status)
    if not result.solved:
        doc = {"format": "robarch.plan/1", "design": result.design, "experiment": result.experiment,
               "free_order": result.free_order, "seed": seed, "status": status,
               "diagnosis": result.diagnosis.to_dict() if result.diagnosis else None,
               "statistics": result.statistics.as_dict()}
        if as_json:
            term.json(doc)
        else:
            term.error(result.diagnosis.text if result.diagnosis else result.status.value)
        return code
    doc = plan_document(result, seed=seed, design_file=str(Path(design_path).resolve()))
    doc["statistics"]["times_s"]["total"] = round(elapsed, 4)
    if out:
        if Path(out).suffix == ".plan":
            write_file(out, write_sas_plan(result.plan))
        else:
            write_file(out, json.dumps(doc, indent=1) + "\n")
    if render_dir:
        _render(result, render_dir)
    if as_json:
        term.json(doc)
    c = doc["counts"]
    cert = doc["certificate"]
    summary = (f"{result.status.value}: {len(result.plan)} steps (assemble {c['assemble']}, gripper {c['gripper']}, "
               f"clamp {c['clamp']}); certified: {len(cert['pairs'])} pairs, {cert['waypoints_checked']} waypoints, "
               f"min clearance {cert['min_clearance_mm']} mm; levels {result.statistics.levels}, "
               f"searches {result.statistics.searches}; {elapsed:.2f} s")
    if not as_json:
        if not out:
            term.out.print(write_sas_plan(result.plan), end="", markup=False, highlight=False)
        term.err.print(summary, markup=False, highlight=False)
    return code


def _render(result, render_dir: str) -> None:
    """One ``.glb`` per action with a motion: the scene at that step, the robot at the motion's end."""
    from robarch.geometry import CollisionChecker
    from robarch.geometry.render import scene_glb
    from robarch.io import write_file

    geo = result.geometry
    for st in result.steps():
        checker = CollisionChecker(geo.cell.model, st.scene, attached=st.attached, allowed=st.allowed)
        name = f"step{st.index + 1:03d}_{st.motion.name}.glb"
        write_file(Path(render_dir) / name, scene_glb(st.scene, checker=checker, q=st.motion.trajectory.q[-1]))
