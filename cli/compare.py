"""``robarch compare``: plans against the flowchart baseline, in action counts
and robot minutes from measured durations (the paper's Tables 3 and 4)."""

from __future__ import annotations

from pathlib import Path

import click

from robarch_cli import exitcodes
from robarch_cli.batch import batch_hook
from robarch_cli.terminal import Terminal, examples, guarded, verbosity_options

from robarch.generate.domains import EXPERIMENTS  # the registry of experiments
from robarch.plans import GROUPS  # the registry of action groups

GROUP_TITLES = tuple((g, g.capitalize()) for g in GROUPS)


def _durations_for(designs, files, term: Terminal):
    """One durations table per design: named match, else the single file given, else
    ``<design folder>/../durations/<name>.json``."""
    from robarch.baseline import load_durations
    from robarch.errors import InputError, Problem

    tables = [load_durations(f) for f in files]
    out = []
    for d in designs:
        named = [t for t in tables if t.design == d.name]
        if named:
            out.append(named[0])
        elif len(tables) == 1:
            if tables[0].design is not None:
                term.warning(f"{tables[0].source}: durations of '{tables[0].design}' used for design '{d.name}'")
            out.append(tables[0])
        else:
            beside = Path(d.source or ".").parent.parent / "durations" / f"{d.name}.json"
            if not tables and beside.is_file():
                out.append(load_durations(beside))
                continue
            found = ", ".join(f"'{t.design}'" for t in tables if t.design) or "none"
            raise InputError([Problem("--durations", f"expected a durations file for design '{d.name}' "
                                                     f"(or {beside}), found {found}")])
    return out


def _rows(designs, plan_files: tuple[str, ...], docs: dict):
    """Plan rows for :func:`robarch.baseline.compare`; ``docs`` gets each file's plan document."""
    from robarch.baseline import plan_label
    from robarch.errors import InputError, Problem
    from robarch.plans import read_plan

    n = len(designs)
    if len(plan_files) % n:
        raise InputError([Problem("--plan", f"expected one plan per design ({n} designs: "
                                            f"{', '.join(d.name for d in designs)}) for each plan row, "
                                            f"found {len(plan_files)} plans")])
    names = [d.name for d in designs]
    rows = []
    labels: set[str] = set()
    for r in range(len(plan_files) // n):
        chunk = plan_files[r * n:(r + 1) * n]
        for f, d in zip(chunk, designs):
            base = Path(f).name.lower()
            others = [m for m in names if m != d.name and m.lower() in base and d.name.lower() not in base]
            if others:
                raise InputError([Problem(f, f"expected the plan for design '{d.name}' (list plans in design order), "
                                             f"found a file named for '{others[0]}'")])
        label = plan_label(chunk[0], designs[0].name, f"plan {r + 1}")
        while label in labels or label == "Flowchart":
            label += "'"
        labels.add(label)
        parts = []
        for f in chunk:
            doc = read_plan(f)
            if doc.plan is None:
                raise InputError([Problem(f, f"expected a plan, found a plan document without one (status {doc.status})")])
            docs[f] = doc
            parts.append((doc.plan, f))
        rows.append((label, parts))
    return rows


def _validate(rows, designs, experiment: str, domains: tuple[str, ...], problems: tuple[str, ...], docs: dict) -> None:
    from robarch.baseline.validation import replay, replay_on_design
    from robarch.errors import InputError, Problem

    n = len(designs)
    if domains or problems:
        if len(domains) not in (1, n) or len(problems) != n:
            raise InputError([Problem("--domain/--problem", f"expected one --domain (or one per design) and one "
                                                            f"--problem per design ({n}), found {len(domains)} "
                                                            f"and {len(problems)}")])
        texts = {}
        for p in (*domains, *problems):
            if Path(p).is_file():
                try:
                    texts[p] = Path(p).read_text(encoding="utf-8")
                except (OSError, UnicodeDecodeError) as exc:
                    raise InputError([Problem(p, f"expected a readable UTF-8 PDDL file, found: {exc}")]) from None
        for p in (*domains, *problems):
            if p not in texts:
                raise InputError([Problem(p, "expected a PDDL file, found no such file")])
    for _, plans in rows:
        for k, ((plan, source), d) in enumerate(zip(plans, designs)):
            if domains:
                dom = domains[k] if len(domains) == n else domains[0]
                replay(plan, texts[dom], texts[problems[k]], domain_source=dom, problem_source=problems[k],
                       plan_source=source)
            else:
                # a robarch plan document says which experiment it solves and whether the
                # assembly order was free; other plans use --experiment
                doc = docs[source]
                replay_on_design(plan, d, doc.experiment or experiment, plan_source=source, free_order=doc.free_order)


def _replay_experiments(rows, experiment: str, docs: dict) -> list[str]:
    return sorted({docs[source].experiment or experiment for _, plans in rows for _, source in plans})


def _cell(values: list[str], sep: str = " + ") -> str:
    return sep.join(values)


#: output formats of ``compare`` (``--json`` is ``--format json``)
TABLE_FORMATS = ("table", "markdown", "csv", "json")


def comparison_tables(comparison) -> list[tuple[str, list[str], list[list[str]]]]:
    """The two tables (counts, minutes) of a comparison as (title, header, rows) of text cells."""
    title = " + ".join(comparison.designs)
    groups = [f"{t} actions" for _, t in GROUP_TITLES]
    counts: list[list[str]] = []
    times: list[list[str]] = []
    for row in comparison.all_rows:
        counts.append([row.label, *(_cell([str(p.count(g)) for p in row.parts]) for g, _ in GROUP_TITLES)])
        total = f"{row.minutes():.1f}"
        if len(row.parts) > 1:
            total = _cell([f"{p.minutes():.1f}" for p in row.parts], "+") + " = " + total
        diff = "-" if row is comparison.baseline else f"{row.difference_percent(comparison.baseline):+.2f} %"
        times.append([row.label, *(_cell([f"{p.minutes(g):.1f}" for p in row.parts], "+") for g, _ in GROUP_TITLES),
                      total, diff])
    return [(f"Planned actions (count): {title}", ["Plan", *groups], counts),
            (f"Execution time for actions (min): {title}", ["Plan", *groups, "Total", "vs flowchart"], times)]


def print_tables(term: Terminal, comparison, fmt: str = "table") -> None:
    """The two tables of a comparison: a rich table (never cut: a pipe gets the full width),
    GitHub markdown, or CSV (one blank line between the tables)."""
    tables = comparison_tables(comparison)
    if fmt == "csv":
        import csv
        import io

        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        for k, (title, header, rows) in enumerate(tables):
            if k:
                buf.write("\n")
            w.writerow([title])
            w.writerow(header)
            w.writerows(rows)
        click.echo(buf.getvalue(), nl=False)
        return
    if fmt == "markdown":
        lines: list[str] = []
        for title, header, rows in tables:
            lines += [f"**{title}**", "", "| " + " | ".join(header) + " |",
                      "|" + "|".join(["---"] + ["---:"] * (len(header) - 1)) + "|"]
            lines += ["| " + " | ".join(r) + " |" for r in rows]
            lines.append("")
        click.echo("\n".join(lines), nl=False)
        return
    from rich.console import Console
    from rich.table import Table

    console = term.out
    if not console.is_terminal:  # a pipe: as wide as the tables need, never '…'
        console = Console(soft_wrap=True, highlight=False, width=10_000, no_color=True)
    for title, header, rows in tables:
        t = Table(title=title)
        for i, h in enumerate(header):
            t.add_column(h, justify="left" if i == 0 else "right", no_wrap=True)
        for r in rows:
            t.add_row(*r)
        console.print(t)


@click.command("compare", epilog=examples(
    "robarch compare fixtures/designs/CantiBoxLeft.json --plan out/E05.plan --plan out/E06.json",
    "robarch compare fixtures/designs/CantiBox{Left,Mid,Right}.json --plan l.json --plan m.json --plan r.json",
    "robarch compare fixtures/designs/CantiBoxLeft.json --plan out/E06.json --format markdown",
    "robarch compare fixtures/designs/CantiBoxLeft.json --plan out/E06.json --chart out/bars.svg"))
@click.argument("designs", nargs=-1, required=True, type=click.Path())  # a batch folder: cli/batch.py
@click.option("--plan", "plans", multiple=True, metavar="FILE",
              help="Plan to price (sas_plan text or robarch JSON); one per design, in design order; "
                   "repeat for more plan rows.")
@click.option("--durations", "durations", multiple=True, metavar="FILE",
              help="Measured durations (robarch.durations/1), matched to designs by name; "
                   "default: <design folder>/../durations/<name>.json.")
@click.option("--experiment", "-e", type=click.Choice(EXPERIMENTS, case_sensitive=False), default="E05",
              show_default=True, help="Domain the plans are replayed on (E04/E06: their symbolic skeleton); a robarch plan "
                   "document's own experiment takes precedence.")
@click.option("--action-map", "action_map", type=click.Path(dir_okay=False), metavar="FILE",
              help="JSON: action name -> list of primitive kinds, for other tools' plans.")
@click.option("--domain", "domains", multiple=True, metavar="D", help="Replay the plans on this domain instead.")
@click.option("--problem", "problems", multiple=True, metavar="P", help="Problem for --domain, one per design.")
@click.option("--no-validate", is_flag=True, help="Price the plans without replaying them (reported as not validated).")
@click.option("--format", "-f", "out_format", type=click.Choice(TABLE_FORMATS), default="table", show_default=True,
              help="Output: rich tables (full width in a pipe), GitHub markdown, CSV or JSON.")
@click.option("--json", "as_json", is_flag=True, help="Print the comparison as JSON (same as --format json).")
@click.option("--chart", type=click.Path(dir_okay=False), metavar="FILE.png|svg",
              help="Write a stacked bar chart per plan and action group.")
@click.option("--timeline", is_flag=True, help="With --chart: each plan's timeline (Gantt, minutes) instead of the bars.")
@verbosity_options
@guarded
@batch_hook("compare")
def command(term: Terminal, designs: tuple[str, ...], plans: tuple[str, ...], durations: tuple[str, ...],
            experiment: str, action_map: str | None, domains: tuple[str, ...], problems: tuple[str, ...],
            no_validate: bool, out_format: str, as_json: bool, chart: str | None, timeline: bool = False) -> int:
    """Compare plans for DESIGN... with the flowchart baseline (Fig. 5a).

    Several designs are added up like the paper's "20 + 20 + 20" columns.
    Each plan is replayed before it is priced (see docs/compare.md).

    Exit codes: 0 ok, 2 bad input, 12 a plan does not replay (the failing
    step is named).
    """
    from robarch.baseline import compare, load_action_map
    from robarch.baseline.chart import render_chart
    from robarch.baseline.validation import InvalidPlanError
    from robarch.design import load_design
    from robarch.errors import InputError, Problem
    from robarch.io import write_file

    experiment = experiment.upper()
    fmt = None
    if chart is not None:
        fmt = Path(chart).suffix.lower().lstrip(".")
        if fmt not in ("png", "svg"):
            raise InputError([Problem("--chart", f"expected a .png or .svg file name, found '{chart}'")])
        from robarch_cli.outputs import check_file

        check_file("--chart", chart)
    loaded = [load_design(p) for p in designs]
    for d in loaded:
        for w in d.warnings:
            term.warning(str(w))
    tables = _durations_for(loaded, durations, term)
    amap = load_action_map(action_map) if action_map else None
    docs: dict = {}
    rows = _rows(loaded, plans, docs)
    if rows and not no_validate:
        try:
            _validate(rows, loaded, experiment, domains, problems, docs)
        except InvalidPlanError as exc:
            term.error(f"invalid plan: {exc}")
            return exitcodes.INVALID_PLAN
    elif rows:
        term.warning("plans priced without replaying them (--no-validate)")
    result = compare(loaded, tables, rows, action_map=amap, experiment=experiment)
    if chart is not None:
        from robarch_cli.interrupt import STOP

        if timeline:
            from robarch.baseline.gantt import comparison_timeline

            data = comparison_timeline(loaded, tables, rows, fmt, action_map=amap)
        else:
            data = render_chart(result, fmt)
        STOP.check()
        STOP.commit()
        write_file(chart, data)
    if as_json or out_format == "json":
        term.json({**result.to_json(), "validated": bool(rows) and not no_validate})
    elif out_format != "table":
        print_tables(term, result, out_format)
    else:
        print_tables(term, result)
        if rows:
            how = "not replayed" if no_validate else (
                f"replayed on {', '.join(domains)}" if domains else
                f"replayed on the designs' {'/'.join(_replay_experiments(rows, experiment, docs))} domains")
            term.out.print(f"plans {how}; minutes from measured average durations per action")
        if chart is not None:
            term.out.print(f"chart written to {chart}")
    return 0
