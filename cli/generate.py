"""``robarch generate``: design JSON → PDDL files for E01–E06."""

from __future__ import annotations

import json

import click

from robarch_cli.terminal import Terminal, examples, guarded, verbosity_options

from robarch.generate.domains import EXPERIMENTS  # the registry of experiments

EXPERIMENT_CHOICES = (*EXPERIMENTS, "all")


@click.command("generate", epilog=examples(
    "robarch generate fixtures/designs/CantiBoxLeft.json --out out/pddl",
    "robarch generate fixtures/designs/CantiBoxLeft.json -e E06 --free-order --out out/e06-free",
    "robarch generate fixtures/designs/frame3.json -e E05 --out -"))
@click.argument("design", type=click.Path(dir_okay=False))
@click.option("--experiment", "-e", type=click.Choice(EXPERIMENT_CHOICES, case_sensitive=False), default="all",
              show_default=True, help="Experiment to generate, or all six (one sub-folder each).")
@click.option("--out", "-o", help="Output folder, or '-' to print the files on stdout (required unless --design-out).")
@click.option("--free-order", is_flag=True, help="E06 only: drop the design's fixed assembly order.")
@click.option("--json", "as_json", is_flag=True, help="Print a JSON summary of what was written.")
@click.option("--design-out", type=click.Path(dir_okay=False),
              help="Also write the design as robarch.design/1 JSON (for a compas_timber model: the converted design).")
@click.option("--mapping", type=click.Path(dir_okay=False),
              help="compas_timber models: JSON overriding the conversion defaults (docs/design-format.md).")
@verbosity_options
@guarded
def command(term: Terminal, design: str, experiment: str, out: str | None, free_order: bool, as_json: bool,
            design_out: str | None, mapping: str | None) -> int:
    """Write domain.pddl, problem.pddl (and stream.pddl for E04/E06) for DESIGN.

    DESIGN is a robarch.design/1 file or a compas_timber model saved with
    compas.json_dump; --design-out writes the design robarch read from it.
    """
    from robarch_cli.outputs import check_dir, check_file
    from robarch.errors import InputError, Problem

    if out is None and design_out is None:
        raise InputError([Problem("--out", "expected --out DIR (or '-'), --design-out FILE or both; found neither")])
    if out not in (None, "-"):
        check_dir("--out", out)
    if design_out:
        check_file("--design-out", design_out)
    from robarch.design import load_design
    from robarch.design.compas import design_document
    from robarch.generate import EXPERIMENTS, generate
    from robarch.io import read_json, write_file, write_tree

    maps = read_json(mapping, what="mapping file", path_prefix="") if mapping else None
    if maps is not None and not isinstance(maps, dict):
        raise InputError([Problem("$", f"expected a JSON object, found {type(maps).__name__}")], mapping)
    d = load_design(design, mapping=maps)
    for w in d.warnings:
        term.warning(str(w))
    if design_out:
        write_file(design_out, json.dumps(design_document(design, mapping=maps), indent=2) + "\n")
        if out is None:
            if not as_json:
                term.err.print(f"wrote {design_out} ({len(d.beams)} beams, {len(d.joints)} joints)", markup=False, highlight=False)
            else:
                term.json({"design": d.name, "design_out": design_out, "beams": len(d.beams), "joints": len(d.joints)})
            return 0
    wanted = EXPERIMENTS if experiment.lower() == "all" else (experiment.upper(),)
    if experiment.lower() == "all" and d.assembly_order is None:
        wanted = tuple(e for e in wanted if e != "E06")
        term.warning(f"{design}: E06 skipped: the design has no assembly_order (use -e E06 --free-order)")
    if free_order and wanted != ("E06",):
        raise InputError([Problem("--free-order", "expected --experiment E06 with --free-order")])
    results = [generate(d, e, free_order=free_order) for e in wanted]
    files: dict[str, str] = {}
    for g in results:
        prefix = f"{g.experiment}/" if len(results) > 1 else ""
        for name, text in g.files().items():
            files[prefix + name] = text
    if out == "-":
        for name, text in files.items():
            click.echo(f";; ==> {name} <==")
            click.echo(text, nl=False)
        return 0
    from robarch_cli.interrupt import STOP

    STOP.check()
    STOP.commit()  # from here a signal no longer changes the outcome: the folder is written whole
    written = write_tree(out, files)
    summary = {
        "design": d.name,
        "beams": len(d.beams),
        "joints": len(d.joints),
        "clamped_joints": len(d.clamped_joints()),
        "experiments": [
            {"experiment": g.experiment, "free_order": g.free_order,
             "files": [str(p) for p in written if (len(results) == 1 or p.parent.name == g.experiment)]}
            for g in results
        ],
    }
    if as_json:
        term.json(summary)
    else:
        _print_table(term, d.name, results, out)
    return 0


def _print_table(term: Terminal, name: str, results, out: str) -> None:
    from rich.table import Table

    from robarch.generate import TITLES

    table = Table(title=f"robarch generate: {name} → {out}")
    table.add_column("exp")
    table.add_column("title")
    for col in ("actions", "objects", "init facts", "goal facts", "streams"):
        table.add_column(col, justify="right")
    for g in results:
        c = g.counts
        streams = str(g.stream.count("(:stream ")) if g.stream else "-"
        table.add_row(g.experiment, TITLES[g.experiment], str(c["actions"]), str(c["objects"]), str(c["init"]),
                      str(c["goal"]), streams)
    term.out.print(table)
