"""``robarch export``: robot programs from a plan.

``robarch export PLAN --format json|rapid|urscript|krl|report|gltf|html --out DIR``
expands the plan (robarch plan JSON, with or without trajectories, or
sas_plan text) on its design into robot actions and movements, validates
them and writes the chosen format into DIR, all files or none. Exit codes:
0 written, 2 bad input (or a format that cannot drive the robot), 12 the plan
does not fit its design or fails validation (the message names the step or
movement).
"""

from __future__ import annotations

import click

from robarch_cli.batch import batch_hook
from robarch_cli.terminal import FiniteFloat, Terminal, examples, guarded, verbosity_options

#: robarch.export.writers.WRITERS then robarch.export.views.VIEW_FORMATS (importing them costs ~0.5 s,
#: so the names are listed here; tests/cli/test_registries.py checks they agree)
FORMATS = ("json", "rapid", "urscript", "krl", "report", "gltf", "html")


@click.command("export", epilog=examples(
    "robarch export out/E06.json --format rapid --out out/rapid",
    "robarch export out/E06.json --format report --out out/report --render out/pictures",
    "robarch export out/E05.plan --design fixtures/designs/CantiBoxLeft.json --format json --out out/json"))
@click.argument("plan", type=click.Path())  # a batch folder: cli/batch.py
@click.option("--format", "-f", "fmt", type=click.Choice(FORMATS), required=True, help="Output format.")
@click.option("--out", "-o", "out", type=click.Path(file_okay=False), required=True, help="Output folder.")
@click.option("--design", "-d", "design", type=click.Path(dir_okay=False),
              help="Design JSON [default: the plan's design_file, or <plan folder>/<design>.json].")
@click.option("--seed", type=int, default=0, show_default=True, help="Seeds the sampling of the movements the plan does not carry (free moves); same seed, same bytes.")
@click.option("--render", "render", type=click.Path(file_okay=False),
              help="Also write a captioned PNG per beam (robot at its placement), a storyboard PNG and a .glb of the "
                   "finished structure into this folder.")
@click.option("--durations", "durations", type=click.Path(dir_okay=False), metavar="FILE",
              help="gltf/html/--render: measured durations for the timeline [default: <design folder>/../durations/<name>.json "
                   "where it exists, else the speed-class estimate].")
@click.option("--clearance", "clearance", type=FiniteFloat(min=0.0), default=0.0, metavar="MM",
              help="Every movement keeps non-allowed pairs this many mm apart, between waypoints included, as interpolated by "
                   "its instruction [default: 0: touching within the 1 mm box tolerance]. A plan certified at less is re-planned.")
@click.option("--json", "as_json", is_flag=True, help="Print the files written and the counts as JSON.")
@verbosity_options
@guarded
@batch_hook("export")
def command(term: Terminal, plan, fmt, out, design, seed, render, as_json, durations=None, clearance=0.0) -> int:
    """Write robot programs (JSON, ABB RAPID, URScript, KUKA KRL) or a report from a plan."""
    from robarch_cli.outputs import check_dir

    check_dir("--out", out)
    if render:
        check_dir("--render", render)
    from robarch_cli.progress import progress_for

    show = progress_for(term, enabled=not as_json, delay=0.0, title="export")
    with show:
        return _export(term, show, plan, fmt, out, design, seed, render, as_json, durations, clearance)


def _export(term: Terminal, show, plan, fmt, out, design, seed, render, as_json, durations, clearance: float = 0.0) -> int:
    show.note("reading the plan and the design")
    from robarch.design import load_design
    from robarch.export import ExpandOptions, expand
    from robarch.export.planfile import find_design, read_plan_input
    from robarch.export.pictures import render_pictures
    from robarch.export.views import VIEW_FORMATS, view_files
    from robarch.export.writers import WRITERS
    from robarch.geometry import Workcell
    from robarch.io import write_trees

    plan_input, doc = read_plan_input(plan)
    d = load_design(find_design(plan, doc, design))
    for w in d.warnings:
        term.warning(str(w))
    table = _durations(term, d, durations) if fmt in VIEW_FORMATS or render else None  # a bad file: exit 2 before any work
    # before any motion is planned or file written: finite trajectories (exit 2), a plan that replays (exit 12)
    from robarch.errors import InputError
    from robarch.export.validate import replay_plan, trajectory_problems

    bad = trajectory_problems(plan_input.trajectories, source=str(plan))
    if bad:
        raise InputError(bad, str(plan))
    show.note("replaying the plan on its design")
    replay_plan(plan_input.plan, d, declared=plan_input.source.get("experiment"),
                free_order=bool(plan_input.source.get("free_order")), source=str(plan))
    cell = Workcell.from_design(d)
    if fmt == "urscript":  # refused for the robot alone: say so before minutes of motion planning
        from robarch.export.urscript import check_robot

        check_robot(cell.model, cell.kin)
    show.note(f"expanding {len(plan_input.plan)} plan steps into robot actions and movements")
    # the plan's certified robot motions are formatted as they are when certified at the clearance asked for
    certified = ((doc.get("certificate") or {}).get("guarantee") or {}).get("clearance_mm", 0.0) if isinstance(doc, dict) else 0.0
    replay = isinstance(certified, (int, float)) and certified >= clearance
    program = expand(cell, plan_input, options=ExpandOptions(seed=seed, clearance=clearance, replay=replay))
    show.note(f"{len(program.actions)} robot actions; writing {fmt}")
    replay = None
    if fmt in VIEW_FORMATS or render:
        from robarch.export.views import replay_for

        replay = replay_for(program, cell, plan=plan_input.plan, durations=table, certificate=doc.get("certificate"))
    files = view_files(fmt, replay, cell) if fmt in VIEW_FORMATS else WRITERS[fmt](program)
    pictures = render_pictures(replay, cell, progress=lambda k, n, name: show.step("rendering pictures", k, n)
                               ) if render else {}
    from robarch_cli.interrupt import STOP

    STOP.check()
    STOP.commit()  # from here a signal no longer changes the outcome: every folder is written whole
    written = write_trees({out: files, **({render: pictures} if render else {})})  # both folders or neither
    n_mv = sum(len(a.movements) for a in program.actions)
    if as_json:
        term.json({"format": fmt, "design": d.name, "beams": len(program.beams), "robot_actions": len(program.actions),
                   "movements": n_mv, "files": [str(p) for p in written]})
    else:
        term.out.print(f"{d.name}: {len(program.beams)} beams, {len(program.actions)} robot actions, {n_mv} movements; "
                       f"{fmt} written to {out} ({len(files)} file{'s' if len(files) != 1 else ''})", markup=False, highlight=False)
    return 0


def _durations(term: Terminal, design, durations):
    """The timeline's measured durations: ``--durations`` or the default file beside the design, else None
    (the speed-class estimate, with a warning)."""
    from robarch.baseline import load_durations
    from robarch.export.views import default_durations_path

    path = durations or default_durations_path(design.source, design.name)
    if not path:
        term.warning("no durations file: the timeline is the speed-class estimate (--durations FILE for measured minutes)")
        return None
    return load_durations(path)
