import os
from pathlib import Path

import pytest

from robarch.design import build_design, load_design
from robarch.errors import InputError
from robarch.generate import EXPERIMENTS, generate

from .conftest import tiny_design_dict

GOLDEN = Path(__file__).parent / "golden" / "tiny"
UPDATE = os.environ.get("ROBARCH_UPDATE_GOLDEN") == "1"


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_golden_files(tiny_design, experiment):
    files = generate(tiny_design, experiment).files()
    for name, text in files.items():
        path = GOLDEN / experiment / name
        if UPDATE:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        assert path.read_text() == text, f"{path} differs (ROBARCH_UPDATE_GOLDEN=1 rewrites it)"
    assert sorted(p.name for p in (GOLDEN / experiment).iterdir()) == sorted(files)


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_deterministic(experiment):
    a = generate(build_design(tiny_design_dict(), "a.json"), experiment)
    b = generate(build_design(tiny_design_dict(), "b.json"), experiment)
    assert a.files() == b.files()


def test_stream_files_only_for_tamp_experiments(tiny_design):
    for e in EXPERIMENTS:
        assert (generate(tiny_design, e).stream is not None) == (e in ("E04", "E06"))


def test_e06_fixed_order_facts_and_free_order(tiny_design):
    fixed = generate(tiny_design, "E06").problem
    free = generate(tiny_design, "E06", free_order=True).problem
    assert "(sequence b0 b1)" in fixed and "(sequence b3 b4)" in fixed
    assert "(sequence" not in free
    def body(text):
        return [line for line in text.splitlines() if not line.startswith(";")]

    assert body(generate(tiny_design, "E06").domain) == body(generate(tiny_design, "E06", free_order=True).domain)


def test_e06_without_order_needs_free_order():
    data = tiny_design_dict()
    del data["assembly_order"]
    design = build_design(data, "x.json")
    with pytest.raises(InputError, match="assembly_order"):
        generate(design, "E06")
    assert "(sequence" not in generate(design, "E06", free_order=True).problem


def test_free_order_only_for_e06(tiny_design):
    with pytest.raises(InputError, match="--free-order"):
        generate(tiny_design, "E05", free_order=True)


def test_unknown_experiment(tiny_design):
    with pytest.raises(InputError, match="expected one of E01"):
        generate(tiny_design, "E07")


def test_names_clashing_after_lower_case():
    data = tiny_design_dict()
    data["tools"][0]["id"] = "B0"
    with pytest.raises(InputError, match="same PDDL name"):
        generate(build_design(data, "x.json"), "E03")


def test_clamp_facts_follow_resolved_clamp_types(tiny_design):
    problem = generate(tiny_design, "E05").problem
    # b0-b2 and b1-b2 derive CL3 from their 90 degree angle; b2-b3 declares CL3M
    assert "(joint_needs_clamp b0 b2 cl3)" in problem
    assert "(joint_needs_clamp b2 b3 cl3m)" in problem
    # the screwed key's joints need no clamp
    assert "(clamped_joint b2 b4)" not in problem and "(joint b2 b4)" in problem


def test_counts_match_texts(tiny_design):
    for e in EXPERIMENTS:
        g = generate(tiny_design, e)
        assert g.counts["actions"] == g.domain.count("(:action")
        assert g.counts["goal"] == g.problem.split("(:goal", 1)[1].count("\n    (")


FIXTURES = sorted((Path(__file__).parents[2] / "fixtures" / "designs").glob("*.json"))


@pytest.mark.parametrize("path", FIXTURES, ids=[p.stem for p in FIXTURES])
def test_every_fixture_generates(path):
    design = load_design(path)
    for e in EXPERIMENTS:
        if e == "E06" and design.assembly_order is None:
            continue
        g = generate(design, e)
        assert g.problem.count("(beam_at_storage ") == len(design.beams)
