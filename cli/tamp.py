"""``robarch plan DESIGN --experiment E04|E06``: the TAMP loop on the command line.

:func:`run_tamp` is called by ``cli/plan.py``. Progress (sampler instances,
level, samples, collision checks, searches, improvements with the best cost)
goes to stderr (:mod:`robarch_cli.progress`); every new best certified plan goes to
``--out`` as it is found (``.json``: the ``robarch.plan/1`` document with
trajectories and the certificate; ``.plan``: sas_plan text), so an
interrupted or timed-out run keeps it (exit 3). Exit codes: cli/exitcodes.py.
"""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path

from robarch_cli import exitcodes
from robarch_cli.interrupt import STOP
from robarch_cli.terminal import Terminal


def run_tamp(term: Terminal, design_path: str, *, experiment: str, free_order: bool = False, costs: str | None = None,
             timeout: float | None = None, seed: int = 0, out: str | None = None, as_json: bool = False,
             render_dir: str | None = None, search: str = "lazy-gbfs", heuristic: str | None = None,
             clearance: float = 0.0, keep_plans: bool = False) -> int:
    """Plan ``experiment`` for the design at ``design_path`` with the TAMP loop; returns the exit code."""
    from robarch_cli.planout import PlanWriter
    from robarch_cli.progress import progress_for

    show = progress_for(term, enabled=not as_json, delay=0.0, title=f"{experiment} task and motion planning")
    with show:
        show.phase = "loading the design and the robot"
        show._line("loading the design and the robot", force=True)
        import numpy as np

        from robarch.design import load_design
        from robarch.plans import write_sas_plan
        from robarch.search.costs import load_costs
        from robarch.tamp import plan_tamp
        from robarch.tamp.document import tamp_configuration, tamp_document

        STOP.check()  # a dependency's import may have swallowed the KeyboardInterrupt (trimesh does)
        t0 = time.perf_counter()
        from robarch_cli.entry import command_deadline

        # one --timeout for the whole command, as for symbolic runs: reading the design, then the loop gets what is left
        deadline = command_deadline(timeout)
        design = load_design(design_path, deadline=deadline)  # exit 11 if reading outlasts --timeout
        for w in design.warnings:
            term.warning(str(w))
        cost_map = load_costs(costs) if costs else None
        design_file = str(Path(design_path).resolve())
        config = tamp_configuration(seed=seed, search=search, heuristic=heuristic,
                                    options={"free_order": free_order, "costs": costs, "timeout": timeout})
        writer = PlanWriter(out, keep=keep_plans)

        def on_plan(snapshot) -> None:
            doc = tamp_document(snapshot, seed=seed, design_file=design_file, status="stopped_early", configuration=config)
            writer.offer(doc)

        stopped = None
        try:
            result = plan_tamp(design, experiment, rng=np.random.default_rng(seed), free_order=free_order, costs=cost_map,
                               timeout=None if timeout is None else max(1e-3, deadline.remaining()),
                               search=search, heuristic=heuristic, search_seed=0, progress=show.tamp,
                               on_plan=on_plan, stream_options={"clearance": clearance} if clearance else None)
        except KeyboardInterrupt:
            if writer.best is None:
                raise
            result, stopped = None, STOP.name
    elapsed = time.perf_counter() - t0
    if result is not None and result.status.name == "INTERRUPTED":
        if result.plan is None and writer.best is None:
            raise KeyboardInterrupt
        stopped = STOP.name if STOP.requested else "SIGINT"
    if result is not None and result.plan is not None and stopped is None and result.status.name != "SOLVED":
        stopped = "timeout"  # a limit reached with a certified plan in hand
    if result is None or (stopped is not None and result.plan is None):
        doc = writer.best.with_status("stopped_early", stopped=stopped)
    else:
        doc = tamp_document(result, seed=seed, design_file=design_file, configuration=config, stopped=stopped,
                            status="stopped_early" if stopped else None)
    stats = dict(doc.statistics)
    stats["times_s"] = {**stats.get("times_s", {}), "total": round(elapsed, 4)}
    doc = replace(doc, statistics=stats)
    code = exitcodes.code_for_status(doc.status)
    writer.final(doc)
    if doc.actions is None:
        if as_json:
            term.json(doc.to_json())
        else:
            term.error(result.diagnosis.text if result is not None and result.diagnosis else doc.status.replace("_", " "))
        return code
    if render_dir:
        if result is not None and result.plan is not None and result.geometry is not None:
            _render(result, render_dir, show)
        else:
            term.warning(f"--render {render_dir}: no scenes written (the run was stopped before its end)")
    if as_json:
        term.json(doc.to_json())
        return code
    plan = doc.plan
    c = plan.counts()
    cert = doc.certificate or {}
    what = f"stopped early ({doc.stopped}), best certified plan so far" if doc.stopped else doc.status.replace("_", " ")
    clearance = cert.get("min_clearance_mm")
    summary = (f"{what}: {len(plan)} steps (assemble {c['assemble']}, gripper {c['gripper']}, clamp {c['clamp']}); "
               f"certified: {len(cert.get('pairs', []))} pairs, {cert.get('waypoints_checked', 0)} waypoints"
               + (f", min clearance {clearance} mm" if clearance is not None else "")
               + f"; levels {doc.statistics.get('levels')}, searches {doc.statistics.get('searches')}; {elapsed:.2f} s"
               + (f"; written to {out}" if out else ""))
    if not out:
        term.out.print(write_sas_plan(plan), end="", markup=False, highlight=False)
    if term.verbosity >= 0 or doc.stopped:
        term.err.print(summary, markup=False, highlight=False)
    return code


def _render(result, render_dir: str, show) -> None:
    """One ``.glb`` per action with a motion: the scene at that step, the robot at the motion's end."""
    from robarch.geometry import CollisionChecker
    from robarch.geometry.render import scene_glb
    from robarch.io import write_tree

    files: dict[str, bytes] = {}
    total = sum(1 for i in range(len(result.plan.actions)) if result.trajectory_of(i) is not None)
    with show:
        for k, st in enumerate(result.steps()):
            show.step("rendering scenes", k, total)
            checker = CollisionChecker(result.geometry.cell.model, st.scene, attached=st.attached, allowed=st.allowed)
            files[f"step{st.index + 1:03d}_{st.motion.name}.glb"] = scene_glb(st.scene, checker=checker,
                                                                             q=st.motion.trajectory.q[-1])
        show.step("rendering scenes", total, total)
    write_tree(render_dir, files)
