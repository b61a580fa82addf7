"""Interop: the generated E01, E02, E03, E05 problems are solved by Fast
Downward and its plans pass unified-planning's validator; E04/E06 parse with
the stream predicates treated as given (no trajectory objects yet)."""

from __future__ import annotations

from pathlib import Path

import pytest

from robarch.design import build_design, load_design
from robarch.generate import generate
from robarch.plans import read_sas_plan

from ..generate.conftest import tiny_design_dict
from .fd import run_fast_downward, translate_only, up_parse, up_validate

ROOT = Path(__file__).parents[2]
CANTIBOX = [ROOT / "fixtures" / "designs" / f"CantiBox{n}.json" for n in ("Left", "Mid", "Right")]
DESIGNS = [("tiny", None)] + [(p.stem, p) for p in CANTIBOX if p.exists()]


def _design(path):
    return build_design(tiny_design_dict(), "tiny.json") if path is None else load_design(path)


def _write(tmp_path: Path, files: dict[str, str]) -> dict[str, Path]:
    out = {}
    for name, text in files.items():
        (tmp_path / name).write_text(text)
        out[name] = tmp_path / name
    return out


@pytest.mark.slow
@pytest.mark.parametrize("experiment", ["E01", "E02", "E03", "E05"])
@pytest.mark.parametrize("name,path", DESIGNS, ids=[d[0] for d in DESIGNS])
def test_fast_downward_solves_and_up_validates(tmp_path, name, path, experiment, record_property):
    design = _design(path)
    files = _write(tmp_path, generate(design, experiment).files())
    plan_file = run_fast_downward(files["domain.pddl"], files["problem.pddl"], tmp_path)
    assert plan_file is not None, f"Fast Downward found no plan for {name} {experiment}"
    assert up_validate(files["domain.pddl"], files["problem.pddl"], plan_file)
    plan = read_sas_plan(plan_file.read_text(), str(plan_file))
    counts = plan.counts()
    record_property("counts", counts)
    print(f"\n{name} {experiment}: FD lazy_greedy(ff) {len(plan)} steps, counts {counts}")
    assert counts["assemble"] == len(design.beams)
    if experiment == "E05":
        # every clamped joint is attached and detached once at least
        attaches = sum(a.name == "attach_clamp_to_joint" for a in plan.actions)
        assert attaches >= len(design.clamped_joints())


@pytest.mark.slow
@pytest.mark.parametrize("experiment", ["E04", "E06"])
@pytest.mark.parametrize("name,path", DESIGNS, ids=[d[0] for d in DESIGNS])
def test_stream_experiments_parse(tmp_path, name, path, experiment):
    design = _design(path)
    files = _write(tmp_path, generate(design, experiment).files())
    problem = up_parse(files["domain.pddl"], files["problem.pddl"])
    assert len(problem.actions) == generate(design, experiment).counts["actions"]
    proc = translate_only(files["domain.pddl"], files["problem.pddl"], tmp_path)
    # no trajectory objects exist before the streams run: the translator parses
    # the files and finds the goal unreachable, which it reports as success
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]


@pytest.mark.slow
@pytest.mark.parametrize("experiment", ["E01", "E02", "E03", "E05"])
@pytest.mark.parametrize("name,path", DESIGNS, ids=[d[0] for d in DESIGNS])
def test_robarch_plans_pass_unified_planning_validator(tmp_path, name, path, experiment):
    """robarch's own plans, checked by an independent validator."""
    from robarch.pddl import ground, parse_domain, parse_problem
    from robarch.plans import write_sas_plan
    from robarch.search import solve

    design = _design(path)
    gen = generate(design, experiment)
    files = _write(tmp_path, gen.files())
    domain = parse_domain(gen.domain, "domain.pddl")
    task = ground(domain, parse_problem(gen.problem, "problem.pddl", domain=domain))
    result = solve(task)
    assert result.plan is not None, result.status
    (tmp_path / "robarch.plan").write_text(write_sas_plan(result.plan))
    assert up_validate(files["domain.pddl"], files["problem.pddl"], tmp_path / "robarch.plan")
    counts = result.plan.counts()
    print(f"\n{name} {experiment}: robarch {len(result.plan)} steps, counts {counts}")
    if experiment == "E05":
        # every clamped joint gets one attach and one detach; each clamp leaves and returns once at least
        used = {a.args[0] for a in result.plan.actions if a.name == "pick_clamp_from_storage"}
        assert counts["clamp"] >= 2 * len(design.clamped_joints()) + 2 * len(used)
