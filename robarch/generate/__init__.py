"""Design → PDDL domain/problem (+ stream file) for the experiments E01–E06."""

from __future__ import annotations

from dataclasses import dataclass

from robarch import __version__
from robarch.design.model import Design
from robarch.errors import InputError, Problem
from robarch.generate.domains import EXPERIMENTS, STREAM_EXPERIMENTS, TITLES, domain_spec, render_domain
from robarch.generate.problems import check_names, problem_counts, render_problem, render_stream

__all__ = ["EXPERIMENTS", "STREAM_EXPERIMENTS", "TITLES", "GeneratedFiles", "generate"]


@dataclass(frozen=True, slots=True)
class GeneratedFiles:
    experiment: str
    domain: str
    problem: str
    stream: str | None  # E04 and E06 only
    free_order: bool = False
    counts: dict[str, int] | None = None  # actions, objects, init facts, goal facts

    def files(self) -> dict[str, str]:
        """File name → text, in writing order."""
        out = {"domain.pddl": self.domain, "problem.pddl": self.problem}
        if self.stream is not None:
            out["stream.pddl"] = self.stream
        return out


def _header(design: Design, experiment: str, what: str, free_order: bool) -> str:
    order = " (free order)" if free_order else ""
    return (f"; robarch {__version__}: {experiment} {TITLES[experiment]}{order}, {what}\n"
            f"; design {design.name}: {len(design.beams)} beams, {len(design.joints)} joints")


def generate(design: Design, experiment: str, *, free_order: bool = False) -> GeneratedFiles:
    """The PDDL texts of ``experiment`` for ``design``; deterministic byte for byte."""
    experiment = experiment.upper()
    if experiment not in EXPERIMENTS:
        raise InputError([Problem("--experiment", f"expected one of {', '.join(EXPERIMENTS)}, found '{experiment}'")])
    check_names(design)
    if free_order and experiment != "E06":
        raise InputError([Problem("--free-order", f"only E06 has a fixed order to drop, found {experiment}")])
    if experiment == "E06" and not free_order and design.assembly_order is None:
        raise InputError([Problem("assembly_order", "E06 needs the design's assembly_order (or --free-order), found none")],
                         design.source)
    spec = domain_spec(experiment)
    domain = render_domain(spec, _header(design, experiment, "domain", free_order))
    problem = render_problem(design, experiment, _header(design, experiment, "problem", free_order),
                             free_order=free_order)
    stream = (render_stream(experiment, _header(design, experiment, "streams", free_order))
              if experiment in STREAM_EXPERIMENTS else None)
    counts = {"actions": len(spec.actions), **problem_counts(design, experiment, free_order=free_order)}
    return GeneratedFiles(experiment, domain, problem, stream, free_order, counts)
