"""``robarch plan``: the built-in symbolic planner.

``robarch plan DOMAIN PROBLEM`` plans on PDDL files; ``robarch plan DESIGN
--experiment E0N`` generates the experiment's files first. Exit codes: 0 a
plan was found, 2 bad input, 10 proven unsolvable, 11 a time or memory
limit was reached before a plan was found.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import click

from cli import exitcodes
from cli.batch import batch_hook
from cli.terminal import Terminal, guarded

SEARCH_CHOICES = ("lazy-gbfs", "gbfs", "wastar", "lazy-wastar", "astar")
HEURISTIC_CHOICES = ("rb", "ff", "add", "max", "lmcut", "blind")
SYMBOLIC_EXPERIMENTS = ("E01", "E02", "E03", "E05")
TAMP_EXPERIMENTS = ("E04", "E06")


@click.command("plan")
@click.argument("inputs", nargs=-1, required=True, metavar="DOMAIN PROBLEM | DESIGN")
@click.option("--experiment", "-e", type=click.Choice(SYMBOLIC_EXPERIMENTS + ("E04", "E06"), case_sensitive=False),
              help="With a DESIGN: the experiment to generate and plan.")
@click.option("--search", type=click.Choice(SEARCH_CHOICES), default="lazy-gbfs", show_default=True, help="Search algorithm.")
@click.option("--heuristic", type=click.Choice(HEURISTIC_CHOICES), default=None,
              help="Heuristic [default: rb (red-black relaxed plans; h_FF when the task has no multi-valued invariant); lmcut with --optimal].")
@click.option("--weight", type=click.FloatRange(min=1.0), default=None, help="Weight of weighted A* [default: 2].")
@click.option("--optimal", is_flag=True, help="A* with an admissible heuristic: a cost-optimal plan.")
@click.option("--anytime", is_flag=True, help="Keep improving the plan until --timeout.")
@click.option("--costs", "costs_file", type=click.Path(dir_okay=False),
              help="JSON mapping action names to costs (e.g. durations in seconds), flat or under 'durations_s'.")
@click.option("--timeout", type=click.FloatRange(min=0.0, min_open=True), default=None, help="Seconds before giving up (anytime: the budget).")
@click.option("--seed", type=int, default=0, show_default=True, help="0 keeps operator order; others shuffle successors reproducibly.")
@click.option("--out", "-o", "out", type=click.Path(), help="Write the plan in sas_plan form to this file (a batch: the folder).")
@click.option("--json", "as_json", is_flag=True, help="Print plan, counts by action kind and statistics as JSON.")
@click.option("--free-order", is_flag=True, help="E06: drop the design's fixed assembly order.")
@click.option("--render", "render_dir", type=click.Path(file_okay=False), help="E04/E06: write a scene per plan step here.")
@guarded
@batch_hook("plan")
def command(term: Terminal, inputs, experiment, search, heuristic, weight, optimal, anytime, costs_file, timeout, seed, out,
            as_json, free_order, render_dir) -> int:
    """Plan with the built-in heuristic search planner.

    DOMAIN PROBLEM are PDDL files; a single DESIGN (JSON) needs --experiment
    (E01, E02, E03 or E05). The plan goes to stdout (or --out) in sas_plan form.
    """
    from cli.outputs import check_dir, check_file

    if out:
        check_file("--out", out)
    if render_dir:
        check_dir("--render", render_dir)
    from robarch.errors import InputError, Problem
    from robarch.pddl import ground, parse_domain, parse_domain_file, parse_problem, parse_problem_file
    from robarch.plans import write_sas_plan
    from robarch.search import Status, solve
    from robarch.search.costs import load_costs

    t_start = time.perf_counter()
    times: dict[str, float] = {}
    if free_order and (experiment or "").upper() != "E06":
        raise InputError([Problem("--free-order", "expected --experiment E06 with --free-order")])
    if render_dir and (experiment or "").upper() not in TAMP_EXPERIMENTS:
        raise InputError([Problem("--render", "expected --experiment E04 or E06 with --render (symbolic plans have no geometry)")])
    if anytime and timeout is None:
        raise InputError([Problem("--anytime", "expected --timeout S with --anytime, found none")])
    design = None
    if len(inputs) == 2:
        if experiment:
            raise InputError([Problem("--experiment", "expected either DOMAIN PROBLEM or DESIGN --experiment E0N, found both")])
        domain = parse_domain_file(inputs[0])
        problem = parse_problem_file(inputs[1], domain=domain)
    elif len(inputs) == 1:
        if not experiment:
            raise InputError([Problem(inputs[0], "expected DOMAIN PROBLEM, or DESIGN with --experiment E0N; found one file and no --experiment")])
        experiment = experiment.upper()
        if experiment in TAMP_EXPERIMENTS:
            from cli.tamp import run_tamp

            return run_tamp(term, inputs[0], experiment=experiment, free_order=free_order, costs=costs_file,
                            timeout=timeout, seed=seed, out=out, as_json=as_json, render_dir=render_dir)
        from robarch.design import load_design
        from robarch.generate import generate

        design = load_design(inputs[0])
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
    t0 = time.perf_counter()
    task = ground(domain, problem)
    times["ground"] = time.perf_counter() - t0

    def progress(message: str) -> None:
        if time.perf_counter() - t_start > 1.0 and not as_json:
            term.err.print(f"[{time.perf_counter() - t_start:6.1f} s] {message}", markup=False, highlight=False)

    result = solve(task, search=search, heuristic=heuristic, weight=weight, optimal=optimal, anytime=anytime,
                   timeout=None if timeout is None else max(1e-3, timeout - (time.perf_counter() - t_start)),
                   seed=seed, costs=costs, progress=progress)
    times.update(dict(result.statistics.times))
    times["total"] = time.perf_counter() - t_start
    from robarch.plans import status_of

    plan = result.plan
    status = status_of(result.status, has_plan=plan is not None)
    code = exitcodes.code_for_status(status)
    extra = {
        "configuration": result.configuration,
        "domain": domain.name,
        "problem": problem.name,
        "facts": len(task.facts),
        "operators": len(task.operators),
        "length": len(plan) if plan else None,
        "out": out,
    }
    statistics = {**result.statistics.as_dict(), "times_s": {k: round(v, 6) for k, v in times.items()}}
    if plan is not None:
        from robarch.plans import plan_document

        doc = plan_document(
            plan, design=design.name if design else None,
            design_file=str(Path(inputs[0]).resolve()) if design else None, experiment=experiment,
            status=status, seed=seed, statistics=statistics, **extra)
        doc["cost"] = plan.cost if plan.cost is not None else len(plan)
        doc["plan"] = [str(a) for a in plan.actions]
    else:
        doc = {"format": "robarch.plan/1", "status": status, "actions": None, "counts": None,
               "cost": None, "plan": None, "statistics": statistics, **extra}
    if plan is not None and out:
        from robarch.io import write_file

        write_file(out, json.dumps(doc, indent=2) + "\n" if out.endswith(".json") else write_sas_plan(plan))
    if as_json:
        term.json(doc)
        return code
    if plan is None:
        what = {Status.UNSOLVABLE: "proven unsolvable: no plan exists",
                Status.TIME_LIMIT: "time limit reached before a plan was found",
                Status.MEMORY_LIMIT: "state limit reached before a plan was found"}[result.status]
        bound = result.statistics.lower_bound
        term.error(what + (f" (lower bound on the cost: {bound:g})" if bound is not None else ""))
        return code
    counts = plan.counts()
    cost = plan.cost if plan.cost is not None else len(plan)
    summary = (f"{result.status.value}: {len(plan)} steps, cost {cost:g} "
               f"(assemble {counts['assemble']}, gripper {counts['gripper']}, clamp {counts['clamp']}"
               + (f", other {counts['other']}" if counts.get("other") else "")
               + f"); {result.configuration}; {times['total']:.2f} s")
    # plain text (no markup): click.echo, not the rich consoles, whose import
    # (~20 ms) would be most of the start-up cost left on a fast run
    if out:
        click.echo(summary)
    else:
        click.echo(write_sas_plan(plan), nl=False)
        click.echo(summary, err=True)
    return code
