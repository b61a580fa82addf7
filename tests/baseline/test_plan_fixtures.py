"""fixtures/plans: up to date with the baseline planners, and every plan replays."""

import importlib.util

import pytest

from robarch.baseline import read_plan_file
from robarch.generate import generate

from .conftest import BOXES, FIXTURES, up_replay

PLANS = FIXTURES / "plans"


def _builder():
    spec = importlib.util.spec_from_file_location("build_plans", PLANS / "build.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_committed_plans_are_what_build_py_writes(cantibox):
    texts = _builder().plan_texts([cantibox[n] for n in BOXES])
    assert sorted(texts) == sorted(f"{n}.{k}.plan" for n in BOXES for k in ("flowchart", "E06"))
    for name, text in texts.items():
        assert (PLANS / name).read_text() == text, f"{name} is stale: run python fixtures/plans/build.py"


@pytest.mark.parametrize("name", BOXES)
@pytest.mark.parametrize("kind", ["flowchart", "E06"])
def test_plan_fixture_replays(cantibox, name, kind):
    from robarch.baseline.validation import replay_on_design

    pytest.importorskip("robarch.search.validate")
    design = cantibox[name]
    plan = read_plan_file(PLANS / f"{name}.{kind}.plan")
    assert replay_on_design(plan, design, "E06").steps == len(plan)  # E05 skeleton + fixed order
    files = generate(design, "E05")
    ok, log = up_replay(files.domain, files.problem, plan)  # an independent validator agrees
    assert ok, log


def test_e06_fixture_counts_are_the_papers(cantibox):
    gripper = {"CantiBoxLeft": 34, "CantiBoxMid": 38, "CantiBoxRight": 32}
    for name in BOXES:
        plan = read_plan_file(PLANS / f"{name}.E06.plan")
        assert plan.counts() == {"assemble": 20, "gripper": gripper[name], "clamp": 56}
