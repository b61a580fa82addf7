"""Root click group. Subcommands live in their own modules and are imported only
when invoked, so ``robarch --help`` stays fast and heavy imports (numpy, fcl,
pybullet) happen inside the command that needs them."""

from __future__ import annotations

import importlib
import importlib.util

import click

from robarch import __version__

#: subcommand name -> module under ``cli`` defining ``command``
COMMANDS = {
    "generate": "robarch_cli.generate",
    "plan": "robarch_cli.plan",
    "compare": "robarch_cli.compare",
    "export": "robarch_cli.export",
}

HELP = {
    "generate": "Write PDDL domain/problem (+ stream) files for E01-E06 from a design.",
    "plan": "Plan with the built-in A* planner or the TAMP loop.",
    "compare": "Price plans against the flowchart baseline with measured durations.",
    "export": "Write robot programs (JSON, RAPID, URScript, KRL) from a plan.",
}


class LazyGroup(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return [name for name, module in COMMANDS.items() if importlib.util.find_spec(module)]

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        module = COMMANDS.get(name)
        if module is None or importlib.util.find_spec(module) is None:
            return None
        return importlib.import_module(module).command

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, HELP[name]) for name in self.list_commands(ctx)]
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"], "show_default": True},
             epilog="\b\nExamples:\n  robarch generate fixtures/designs/CantiBoxLeft.json --out out/pddl\n"
                    "  robarch plan fixtures/designs/CantiBoxLeft.json -e E06 --out out/E06.json\n"
                    "  robarch compare fixtures/designs/CantiBoxLeft.json --plan out/E06.json\n"
                    "  robarch export out/E06.json --format rapid --out out/rapid\n"
                    "  robarch COMMAND --help")
@click.version_option(__version__, prog_name="robarch")
def main() -> None:
    """robarch: task-and-motion planning for robotic timber assembly.

    Exit codes: 0 success, 1 internal error, 2 bad input, 3 stopped early
    with the best plan written, 10 proven unsolvable, 11 no plan at a limit,
    12 invalid plan, 13 batch with failures, 130/143 interrupted with nothing
    written (see docs/cli.md).
    """



if __name__ == "__main__":  # python -m robarch_cli.main (click is imported above: prefer python -m robarch_cli)
    from robarch_cli.entry import run

    run()
