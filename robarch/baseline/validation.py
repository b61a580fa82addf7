"""Plans are replayed before they are priced: the one place compare asks the
PDDL reader and the plan validator (``robarch.pddl``, ``robarch.search``).

A robarch plan is replayed on the design's generated domain. The stream
experiments are replayed on their symbolic skeleton: E04 on E03 and E06 on E05
with each action's trailing trajectory argument dropped, plus, for E06, the
design's fixed assembly order. Whether those trajectories are collision-free
is the TAMP loop's certificate, not checked again here.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from robarch.design.model import Design
from robarch.errors import RobarchError
from robarch.plans import Action, Plan

#: stream experiment -> the symbolic experiment its plans replay on
SKELETON = {"E04": "E03", "E06": "E05"}
ASSEMBLE_PREFIX = "assemble_beam"


class InvalidPlanError(RobarchError):
    """A plan does not replay: ``step`` (1-based) is the first failing action, 0 for the goal."""

    def __init__(self, source: str, step: int, action: str, reason: str):
        self.source, self.step, self.action, self.reason = source, step, action, reason
        where = f"{source}: step {step} {action}" if step else f"{source}: after the last step"
        super().__init__(f"{where}: {reason}")


class ValidatorUnavailable(RobarchError):
    """The plan validator is not installed in this build."""


@dataclass(frozen=True, slots=True)
class Replayed:
    """A plan that replayed: on which domain and problem."""

    domain: str
    problem: str
    steps: int


def _api():
    try:
        from robarch.pddl import parse_domain, parse_problem
    except ImportError as exc:
        raise ValidatorUnavailable(f"cannot validate plans: the PDDL reader is missing ({exc})") from None
    try:
        from robarch.search import validate_plan
    except ImportError:
        try:
            from robarch.search.validate import validate_plan
        except ImportError as exc:
            raise ValidatorUnavailable(f"cannot validate plans: robarch.search.validate_plan is missing ({exc})") from None
    return parse_domain, parse_problem, validate_plan


def replay(plan: Plan, domain_text: str, problem_text: str, *, domain_source: str = "domain.pddl",
           problem_source: str = "problem.pddl", plan_source: str = "<plan>") -> Replayed:
    """Replay ``plan`` on the PDDL texts; raises :class:`InvalidPlanError` naming the first failing step."""
    parse_domain, parse_problem, validate_plan = _api()
    domain = parse_domain(domain_text, domain_source)
    problem = parse_problem(problem_text, problem_source, domain=domain)
    result = validate_plan((domain, problem), plan)  # lifted replay: full first-order semantics, no grounding
    if not result.valid:
        step = 0 if result.step is None else result.step + 1
        action = str(plan.actions[step - 1]) if step else ""
        raise InvalidPlanError(plan_source, step, action, result.message or "does not replay")
    return Replayed(domain_source, problem_source, len(plan.actions))


def skeleton(plan: Plan, experiment: str) -> Plan:
    """The plan with trailing trajectory arguments dropped, for the symbolic experiment."""
    from robarch.generate.domains import domain_spec

    symbolic = SKELETON.get(experiment, experiment)
    arity = {a.name: len(a.parameters) for a in domain_spec(symbolic).actions}
    return replace(plan, actions=tuple(
        Action(a.name, a.args[: arity[a.name]]) if a.name in arity and experiment in SKELETON else a
        for a in plan.actions))


def check_fixed_order(plan: Plan, design: Design, *, plan_source: str = "<plan>") -> None:
    """E06: beams are assembled in the design's ``assembly_order``."""
    order = [b.lower() for b in design.assembly_order or ()]
    k = 0
    for i, a in enumerate(plan.actions, start=1):
        if a.name.startswith(ASSEMBLE_PREFIX) and a.args:
            expected = order[k] if k < len(order) else None
            if a.args[0] != expected:
                raise InvalidPlanError(plan_source, i, str(a),
                                       f"the fixed assembly order needs '{expected}' next" if expected
                                       else "every beam of the fixed order is already assembled")
            k += 1


def replay_on_design(plan: Plan, design: Design, experiment: str, *, plan_source: str = "<plan>",
                     free_order: bool = False) -> Replayed:
    """Replay a robarch plan on the domain and problem generated for ``design``; an E06 plan
    follows the design's assembly order unless ``free_order`` (the plan document says so)."""
    from robarch.generate import generate

    experiment = experiment.upper()
    symbolic = SKELETON.get(experiment, experiment)
    files = generate(design, symbolic)
    names = _action_names(files.domain)
    for i, a in enumerate(plan.actions, start=1):
        if a.name not in names:
            raise InvalidPlanError(plan_source, i, str(a),
                                   f"'{a.name}' is not an action of the {symbolic} domain "
                                   "(for a plan from another domain pass --domain and --problem)")
    if experiment == "E06" and design.assembly_order is not None and not free_order:
        check_fixed_order(plan, design, plan_source=plan_source)
    return replay(skeleton(plan, experiment), files.domain, files.problem,
                  domain_source=f"{design.name} {symbolic} domain", problem_source=f"{design.name} {symbolic} problem",
                  plan_source=plan_source)


def _action_names(domain_text: str) -> set[str]:
    import re

    return set(re.findall(r"\(:action\s+([^\s()]+)", domain_text.lower()))
