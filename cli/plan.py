"""``robarch plan``: the built-in symbolic planner, or the TAMP loop for E04/E06.

``robarch plan DOMAIN PROBLEM`` plans on PDDL files; ``robarch plan DESIGN
--experiment E0N`` generates the experiment's files first (E04/E06 go to
:func:`robarch_cli.tamp.run_tamp`). Every new best plan is written to ``--out`` as it
is found (:class:`robarch_cli.planout.PlanWriter`), so SIGINT, SIGTERM or a time limit
with a plan in hand ends with that plan on disk (exit 3). Exit codes:
cli/exitcodes.py.
"""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path

import click

from robarch_cli import exitcodes
from robarch_cli.batch import batch_hook
from robarch_cli.interrupt import STOP
from robarch_cli.terminal import FiniteFloat, Terminal, examples, guarded, verbosity_options
from robarch.generate.domains import EXPERIMENTS, STREAM_EXPERIMENTS
from robarch.search import DEFAULT_HEURISTIC, DEFAULT_SEARCH, HEURISTICS, SEARCHES

SYMBOLIC_EXPERIMENTS = tuple(e for e in EXPERIMENTS if e not in STREAM_EXPERIMENTS)
TAMP_EXPERIMENTS = STREAM_EXPERIMENTS
#: options of the symbolic search the TAMP loop does not take (rejected with E04/E06)
SYMBOLIC_ONLY = ("weight", "optimal", "anytime")

EXAMPLES = examples(
    "robarch plan domain.pddl problem.pddl --optimal",
    "robarch plan fixtures/designs/CantiBoxLeft.json -e E05 --out out/E05.plan",
    "robarch plan fixtures/designs/CantiBoxLeft.json -e E05 --anytime --timeout 30 --out out/any.json",
    "robarch plan fixtures/designs/CantiBoxLeft.json -e E06 --costs fixtures/durations/CantiBoxLeft.json "
    "--out out/E06.json",
    "robarch plan fixtures/designs/CantiBoxLeft.json -e E06 --free-order --out out/free.json",
)

SEED_HELP = ("Symbolic runs: tie-breaking (0 keeps operator order, others shuffle successors reproducibly). "
             "E04/E06: seeds the motion samplers (the task searches inside the loop use seed 0).")


@click.command("plan", epilog=EXAMPLES)
@click.argument("inputs", nargs=-1, required=True, metavar="DOMAIN PROBLEM | DESIGN")
@click.option("--experiment", "-e", type=click.Choice(EXPERIMENTS, case_sensitive=False),
              help=f"With a DESIGN: the experiment to generate and plan ({', '.join(SYMBOLIC_EXPERIMENTS)} symbolic; "
                   f"{', '.join(TAMP_EXPERIMENTS)} task and motion planning).")
@click.option("--search", type=click.Choice(SEARCHES), default=DEFAULT_SEARCH, show_default=True,
              help="Search algorithm (E04/E06: the task search inside the loop).")
@click.option("--heuristic", type=click.Choice(tuple(HEURISTICS)), default=None,
              help=f"Heuristic [default: {DEFAULT_HEURISTIC} (red-black relaxed plans; h_FF when the task has no "
                   "multi-valued invariant); lmcut with --optimal].")
@click.option("--weight", type=FiniteFloat(min=1.0), default=None, help="Weight of weighted A* [default: 2].")
@click.option("--optimal", is_flag=True, help="A cost-optimal plan: a first plan, then A* with an admissible heuristic below its cost; cut by --timeout it ends with that plan, its lower bound and gap (exit 3) (symbolic only).")
@click.option("--anytime", is_flag=True,
              help="Keep improving the plan until --timeout, writing each better plan to --out (symbolic only; "
                   "E04/E06 always improve their plan).")
@click.option("--costs", "costs_file", type=click.Path(dir_okay=False),
              help="JSON mapping action names to costs (e.g. durations in seconds), flat or under 'durations_s'.")
@click.option("--timeout", type=FiniteFloat(min=0.0, min_open=True), default=None,
              help="Seconds before giving up (anytime: the budget). With a plan in hand the plan is kept (exit 3).")
@click.option("--seed", type=int, default=0, show_default=True, help=SEED_HELP)
@click.option("--out", "-o", "out", type=click.Path(),
              help="Write the plan here, replaced by each better plan as it is found: .json the plan document "
                   "(robarch.plan/1), anything else sas_plan text (a batch: the folder).")
@click.option("--keep-plans", "keep_plans", is_flag=True,
              help="With --out: also write each better plan to a numbered copy OUT.1, OUT.2, … as it is found "
                   "(like Fast Downward's sas_plan.N; costs never increase; copies of an earlier run are removed).")
@click.option("--json", "as_json", is_flag=True, help="Print the plan document as JSON on stdout.")
@click.option("--free-order", is_flag=True, help="E06: drop the design's fixed assembly order.")
@click.option("--clearance", "clearance", type=FiniteFloat(min=0.0), default=0.0, metavar="MM",
              help="E04/E06: every pair that may not touch (robot links, tools, held beam, clamps, placed beams, cell) keeps this many mm apart along every motion, between waypoints included [default: 0: touching allowed, within the box models' 1 mm tolerance, nothing deeper]. See docs/geometry.md.")
@click.option("--render", "render_dir", type=click.Path(file_okay=False), help="E04/E06: write a scene per plan step here.")
@click.option("--chart", "chart", type=click.Path(dir_okay=False), metavar="FILE.png|svg",
              help="With --out: also draw the plan's timeline (Gantt chart, minutes from --costs durations).")
@verbosity_options
@guarded
@batch_hook("plan")
def command(term: Terminal, inputs, experiment, search, heuristic, weight, optimal, anytime, costs_file, timeout, seed, out,
            as_json, free_order, render_dir, chart=None, clearance=0.0, keep_plans=False) -> int:
    """Plan with the built-in heuristic search planner or the TAMP loop.

    DOMAIN PROBLEM are PDDL files; a single DESIGN (JSON) needs --experiment:
    E01, E02, E03 or E05 plan symbolically, E04 and E06 with geometry in the
    loop. The plan goes to stdout (or --out) in sas_plan form; with --out
    X.json the plan document. Exit codes: 0 solved, 2 bad input, 3 stopped
    early with the best plan written, 10 proven unsolvable, 11 no plan at a
    limit, 130/143 interrupted before any plan (docs/cli.md).
    """
    from robarch_cli.outputs import check_dir, check_file
    from robarch.errors import InputError, Problem

    if keep_plans and not out:
        raise InputError([Problem("--keep-plans", "expected --out FILE with --keep-plans (the copies are FILE.1, "
                                                  "FILE.2, …), found none")])
    if out:
        check_file("--out", out)
    if keep_plans:
        from robarch_cli.planout import numbered

        check_file("--keep-plans", numbered(out, 1))
    if render_dir:
        check_dir("--render", render_dir)
    exp = (experiment or "").upper()
    if free_order and exp != "E06":
        raise InputError([Problem("--free-order", "expected --experiment E06 with --free-order")])
    if render_dir and exp not in TAMP_EXPERIMENTS:
        raise InputError([Problem("--render", "expected --experiment E04 or E06 with --render (symbolic plans have no geometry)")])
    if exp in TAMP_EXPERIMENTS:
        ctx = click.get_current_context()
        given = [f"--{name}" for name in SYMBOLIC_ONLY
                 if ctx.get_parameter_source(name) is click.core.ParameterSource.COMMANDLINE]
        if given:
            raise InputError([Problem(", ".join(given), f"expected no {' / '.join(given)} with --experiment {exp}: the TAMP "
                                                         "loop runs its own improvement (only --search and --heuristic "
                                                         "are passed to its task searches)")])
        if len(inputs) != 1:
            raise InputError([Problem("INPUTS", f"expected one DESIGN with --experiment {exp}, found {len(inputs)} arguments")])
        from robarch_cli.tamp import run_tamp

        if chart:
            _check_chart(chart, out)
        code = run_tamp(term, inputs[0], experiment=exp, free_order=free_order, costs=costs_file, timeout=timeout,
                        seed=seed, out=out, as_json=as_json, render_dir=render_dir, search=search, heuristic=heuristic,
                        clearance=clearance, keep_plans=keep_plans)
        return _chart(term, code, chart, out, costs_file, inputs) if chart else code
    if anytime and timeout is None:
        raise InputError([Problem("--anytime", "expected --timeout S with --anytime, found none")])
    if chart:
        _check_chart(chart, out)
    code = _run_symbolic(term, inputs, exp or None, search=search, heuristic=heuristic, weight=weight, optimal=optimal,
                         anytime=anytime, costs_file=costs_file, timeout=timeout, seed=seed, out=out, as_json=as_json,
                         keep_plans=keep_plans)
    return _chart(term, code, chart, out, costs_file, inputs) if chart else code


def _check_chart(chart: str, out: str | None) -> None:
    from robarch_cli.outputs import check_file
    from robarch.errors import InputError, Problem

    if not out:
        raise InputError([Problem("--chart", "expected --out FILE with --chart (the chart draws the plan written there)")])
    if Path(chart).suffix.lower() not in (".png", ".svg"):
        raise InputError([Problem("--chart", f"expected a .png or .svg file name, found '{chart}'")])
    check_file("--chart", chart)


def _chart(term: Terminal, code: int, chart: str, out: str, costs_file: str | None, inputs) -> int:
    """``--chart``: the timeline of the plan written to ``--out``."""
    if code not in (exitcodes.OK, exitcodes.STOPPED_EARLY) or not Path(out).is_file():
        return code
    from robarch.baseline.gantt import plan_chart
    from robarch.io import write_file
    from robarch.plans import read_plan

    design = durations = costs = None
    if len(inputs) == 1:
        from robarch.design import load_design

        design = load_design(inputs[0])
    if costs_file:
        from robarch.baseline import parse_durations
        from robarch.io import read_json

        data = read_json(costs_file)
        if isinstance(data, dict) and data.get("format") == "robarch.durations/1":
            durations = parse_durations(data, costs_file)
        else:
            from robarch.search.costs import load_costs

            costs = load_costs(costs_file)
    write_file(chart, plan_chart(read_plan(out).plan, Path(chart).suffix.lower().lstrip("."), design=design,
                                 durations=durations, costs=costs))
    term.err.print(f"timeline chart written to {chart}", markup=False, highlight=False)
    return code


def _run_symbolic(term: Terminal, inputs, experiment: str | None, *, search, heuristic, weight, optimal, anytime,
                  costs_file, timeout, seed, out, as_json, keep_plans=False) -> int:
    from robarch_cli.entry import command_deadline

    deadline = command_deadline(timeout)
    from robarch_cli.planout import PlanWriter
    from robarch_cli.progress import progress_for
    from robarch.errors import InputError, Problem
    from robarch.pddl import ground, parse_domain, parse_domain_file, parse_problem, parse_problem_file
    from robarch.plans import SEED_MEANINGS, Configuration, PlanDocument, status_of, write_sas_plan
    from robarch.search import Status, solve, validate_plan
    from robarch.search.costs import load_costs

    t_start = time.perf_counter()
    times: dict[str, float] = {}
    design = None
    if len(inputs) == 2:
        if experiment:
            raise InputError([Problem("--experiment", "expected either DOMAIN PROBLEM or DESIGN --experiment E0N, found both")])
        domain = parse_domain_file(inputs[0])
        problem = parse_problem_file(inputs[1], domain=domain)
    elif len(inputs) == 1:
        if not experiment:
            raise InputError([Problem(inputs[0], "expected DOMAIN PROBLEM, or DESIGN with --experiment E0N; found one file and no --experiment")])
        from robarch.design import load_design
        from robarch.generate import generate

        # a time limit covers reading the design too (TimeLimitReached: exit 11)
        design = load_design(inputs[0], deadline=deadline)
        for w in design.warnings:
            term.warning(str(w))
        files = generate(design, experiment)
        times["generate"] = time.perf_counter() - t_start
        domain = parse_domain(files.domain, f"{design.name}-{experiment}-domain.pddl")
        problem = parse_problem(files.problem, f"{design.name}-{experiment}-problem.pddl", domain=domain)
    else:
        raise InputError([Problem("INPUTS", f"expected DOMAIN PROBLEM or DESIGN, found {len(inputs)} arguments")])
    times["parse"] = time.perf_counter() - t_start - times.get("generate", 0.0)
    for w in (*domain.warnings, *problem.warnings):
        term.warning(f"{w.where}: {w.message}")
    costs = load_costs(costs_file) if costs_file else None
    STOP.check()
    t0 = time.perf_counter()
    task = ground(domain, problem, deadline=deadline)
    times["ground"] = time.perf_counter() - t0

    options = {"costs": costs_file, "timeout": timeout}
    config = Configuration(planner="search", search="astar" if optimal else search,
                           heuristic=heuristic, weight=weight, optimal=optimal, anytime=anytime, seed=seed,
                           seed_meaning=SEED_MEANINGS["search"], options=options)
    fixed = dict(design=design.name if design else None,
                 design_file=str(Path(inputs[0]).resolve()) if design else None, experiment=experiment,
                 domain=domain.name, problem=problem.name)
    writer = PlanWriter(out, keep=keep_plans)
    show = progress_for(term, enabled=not as_json, delay=1.0)

    def on_plan(plan) -> None:
        if not validate_plan(task, plan).valid:  # the final check raises InvalidPlanError; never write it
            return
        cost = plan.cost if plan.cost is not None else len(plan)
        show.best(cost, len(plan))
        writer.offer(PlanDocument.of_plan(plan, status="stopped_early", configuration=config, **fixed))

    stopped = None
    with show:
        try:
            result = solve(task, search=search, heuristic=heuristic, weight=weight, optimal=optimal, anytime=anytime,
                           timeout=None if timeout is None else max(1e-3, deadline.remaining()),
                           seed=seed, costs=costs, progress=show.message, on_plan=on_plan)
        except KeyboardInterrupt:
            if writer.best is None:
                raise
            stopped = STOP.name
    if stopped is not None:
        doc = writer.best.with_status("stopped_early", stopped=stopped)
        doc = _with_times(doc, times, t_start)
        writer.final(doc)
        return _report_symbolic(term, doc, writer, as_json, out, write_sas_plan)
    times.update(dict(result.statistics.times))
    plan = result.plan
    status = status_of(result.status, has_plan=plan is not None)
    timed_out = None
    if status == "solved" and not anytime and timeout is not None and deadline.expired():
        # the deadline cut the plan's improvement short: the plan is not the run's full answer
        status, timed_out = "stopped_early", "timeout"
    config = replace(config, description=result.configuration, heuristic=_used_heuristic(result.configuration, heuristic))
    statistics = {**result.statistics.as_dict(), "facts": len(task.facts), "operators": len(task.operators)}
    if plan is not None:
        doc = PlanDocument.of_plan(plan, status=status, configuration=config, statistics=statistics, stopped=timed_out,
                                   **fixed)
    else:
        doc = PlanDocument(status=status, configuration=config, statistics=statistics, **fixed)
    doc = _with_times(doc, times, t_start)
    writer.final(doc)
    if plan is None:
        if as_json:
            term.json(doc.to_json())
            return exitcodes.code_for_status(status)
        what = {Status.UNSOLVABLE: "proven unsolvable: no plan exists",
                Status.TIME_LIMIT: "time limit reached before a plan was found",
                Status.MEMORY_LIMIT: "state limit reached before a plan was found"}[result.status]
        bound = result.statistics.lower_bound
        term.error(what + (f" (lower bound on the cost: {bound:g})" if bound is not None else ""))
        return exitcodes.code_for_status(status)
    return _report_symbolic(term, doc, writer, as_json, out, write_sas_plan)


def _used_heuristic(description: str, given: str | None) -> str:
    """The heuristic solve() used (its configuration string names it first inside the parentheses)."""
    inner = description.split("(", 2)
    for part in inner[1:]:
        name = part.split(",")[0].split(")")[0].strip()
        if name:
            return name
    return given or ""


def _with_times(doc, times: dict[str, float], t_start: float):
    stats = dict(doc.statistics)
    stats["times_s"] = {**{k: round(v, 6) for k, v in times.items()}, "total": round(time.perf_counter() - t_start, 6)}
    return replace(doc, statistics=stats)


def _report_symbolic(term: Terminal, doc, writer, as_json: bool, out: str | None, write_sas_plan) -> int:
    plan = doc.plan
    code = exitcodes.code_for_status(doc.status)
    if as_json:
        term.json(doc.to_json())
        return code
    counts = plan.counts()
    cost = plan.cost if plan.cost is not None else len(plan)
    total = doc.statistics.get("times_s", {}).get("total", 0.0)
    what = (f"stopped early ({doc.stopped}), best plan so far" if doc.status == "stopped_early"
            else doc.status.replace("_", " "))
    bound = doc.statistics.get("lower_bound")
    gap = doc.statistics.get("gap_percent")
    # the admissible lower bound solve() proved and the plan's gap to it
    proof = f", lower bound {bound:g}, gap {gap:.1f} %" if bound is not None and gap is not None else ""
    summary = (f"{what}: {len(plan)} steps, cost {cost:g}{proof} "
               f"(assemble {counts['assemble']}, gripper {counts['gripper']}, clamp {counts['clamp']}"
               + (f", other {counts['other']}" if counts.get("other") else "")
               + f"); {doc.configuration.description or doc.configuration.search}; {total:.2f} s")
    # plain text (no markup): click.echo, not the rich consoles, whose import
    # (~20 ms) would be most of the start-up cost left on a fast run
    if out:
        click.echo(summary + (f"; written to {out}" if doc.status == "stopped_early" else ""))
    else:
        click.echo(write_sas_plan(plan), nl=False)
        if term.verbosity >= 0 or doc.status == "stopped_early":
            click.echo(summary, err=True)
    return code
