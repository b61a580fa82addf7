"""Fast Downward (from the ``up-fast-downward`` wheel) and unified-planning's
validator, used as independent oracles on the files robarch generates."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import up_fast_downward


def fast_downward_script() -> Path:
    return Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"


def run_fast_downward(domain: Path, problem: Path, workdir: Path, *, search: str = "lazy_greedy([ff()], preferred=[ff()])",
                      timeout: float = 120) -> Path | None:
    """Solve with Fast Downward; the plan file, or None if it found none."""
    plan = workdir / "sas_plan"
    proc = subprocess.run(
        [sys.executable, str(fast_downward_script()), "--plan-file", str(plan), str(domain), str(problem),
         "--search", search],
        cwd=workdir, capture_output=True, text=True, timeout=timeout,
    )
    if proc.returncode != 0:
        return None
    return plan


def translate_only(domain: Path, problem: Path, workdir: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(fast_downward_script()), "--translate", str(domain), str(problem)],
        cwd=workdir, capture_output=True, text=True, timeout=timeout,
    )


def up_validate(domain: Path, problem: Path, plan: Path) -> bool:
    """unified-planning's sequential plan validator on the PDDL files."""
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import PlanValidator, get_environment

    get_environment().credits_stream = None
    reader = PDDLReader()
    task = reader.parse_problem(str(domain), str(problem))
    parsed = reader.parse_plan(task, str(plan))
    with PlanValidator(problem_kind=task.kind, plan_kind=parsed.kind) as validator:
        return validator.validate(task, parsed).status.name == "VALID"


def up_parse(domain: Path, problem: Path):
    from unified_planning.io import PDDLReader

    return PDDLReader().parse_problem(str(domain), str(problem))
