"""``make demo``: the main job on one design, end to end.

Generates the six experiments and prints a summary table; then plans,
compares with the flowchart and exports, as far as those stages exist.
Run as ``python -m cli.demo DESIGN --out DIR``.
"""

from __future__ import annotations

import click

from cli.terminal import Terminal, guarded


def _generate_table(term: Terminal, design, out: str) -> None:
    from rich.table import Table

    from robarch.generate import EXPERIMENTS, TITLES, generate
    from robarch.io import write_tree

    table = Table(title=f"robarch generate: {design.name}")
    table.add_column("exp")
    table.add_column("title")
    for col in ("actions", "objects", "init facts", "goal facts", "streams"):
        table.add_column(col, justify="right")
    files: dict[str, str] = {}
    for e in EXPERIMENTS:
        g = generate(design, e)
        for name, text in g.files().items():
            files[f"{e}/{name}"] = text
        c = g.counts
        streams = str(g.stream.count("(:stream ")) if g.stream else "-"
        table.add_row(e, TITLES[e], str(c["actions"]), str(c["objects"]), str(c["init"]), str(c["goal"]), streams)
    write_tree(f"{out}/pddl", files)
    term.out.print(table)
    term.out.print(f"PDDL written to {out}/pddl/E01..E06")


@click.command()
@click.argument("design", type=click.Path(dir_okay=False))
@click.option("--out", default="out/demo", show_default=True)
@guarded
def main(term: Terminal, design: str, out: str) -> int:
    from robarch.design import load_design

    d = load_design(design)
    for w in d.warnings:
        term.warning(str(w))
    _generate_table(term, d, out)
    return 0


if __name__ == "__main__":
    main()
