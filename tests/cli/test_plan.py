import json
from pathlib import Path

import pytest

from robarch_cli.main import main
from robarch.pddl import parse_domain_file, parse_problem_file
from robarch.plans import read_sas_plan
from robarch.search import validate_plan

DATA = Path(__file__).parents[1] / "pddl" / "data"
ROOT = Path(__file__).parents[2]
BLOCKS = [str(DATA / "blocks_domain.pddl"), str(DATA / "blocks_problem.pddl")]


def test_plan_to_stdout_in_sas_plan_form(runner):
    r = runner.invoke(main, ["plan", *BLOCKS])
    assert r.exit_code == 0, r.output
    plan = read_sas_plan(r.stdout)
    assert len(plan) == 6
    assert r.stdout.splitlines()[-1] == "; cost = 6 (unit cost)"
    d = parse_domain_file(BLOCKS[0])
    assert validate_plan((d, parse_problem_file(BLOCKS[1], domain=d)), plan).valid
    assert "names domain 'blocksworld'" in r.stderr


def test_out_file_and_json(runner, tmp_path):
    out = tmp_path / "sas_plan"
    r = runner.invoke(main, ["plan", *BLOCKS, "--out", str(out), "--json"])
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    assert doc["status"] == "solved_optimally"  # meets the LM-cut bound
    assert doc["length"] == 6 and doc["cost"] == 6
    assert doc["counts"] == {"assemble": 0, "gripper": 0, "clamp": 0, "other": 6}
    assert set(doc["statistics"]["times_s"]) >= {"parse", "ground", "search", "validate", "total"}
    assert [str(a) for a in read_sas_plan(out.read_text()).actions] == [
        "(" + " ".join([a["name"], *a["args"]]) + ")" for a in doc["actions"]]


def test_optimal_with_costs_file(runner, tmp_path):
    costs = tmp_path / "costs.json"
    costs.write_text(json.dumps({"durations_s": {"move": 0, "put-in": 1, "take-out": 1}}))
    args = ["plan", str(DATA / "briefcase_domain.pddl"), str(DATA / "briefcase_problem.pddl"), "--optimal"]
    r = runner.invoke(main, [*args, "--json"])
    assert json.loads(r.stdout)["cost"] == 12 and json.loads(r.stdout)["status"] == "solved_optimally"
    r = runner.invoke(main, [*args, "--costs", str(costs), "--json"])
    assert r.exit_code == 0
    assert json.loads(r.stdout)["cost"] == 4


def test_bad_costs_file_is_bad_input(runner, tmp_path):
    costs = tmp_path / "costs.json"
    costs.write_text(json.dumps({"move": "slow"}))
    r = runner.invoke(main, ["plan", *BLOCKS, "--costs", str(costs)])
    assert r.exit_code == 2
    assert 'costs.json: move: expected a finite non-negative number, found "slow"' in r.stderr


def test_unsolvable_exit_code(runner, tmp_path):
    d = tmp_path / "d.pddl"
    p = tmp_path / "p.pddl"
    d.write_text("(define (domain d) (:predicates (a) (b)) (:action x :parameters () :precondition (a) :effect (not (a))))")
    p.write_text("(define (problem p) (:domain d) (:init (a)) (:goal (b)))")
    r = runner.invoke(main, ["plan", str(d), str(p)])
    assert r.exit_code == 10
    assert "proven unsolvable" in r.stderr


def test_limit_exit_code(runner, tmp_path):
    # 20 independent switches: blind A* must look at about 2**20 states
    d = tmp_path / "d.pddl"
    p = tmp_path / "p.pddl"
    d.write_text("(define (domain c) (:predicates (on ?x)) (:action set :parameters (?x) :precondition (and)"
                 " :effect (on ?x)) (:action unset :parameters (?x) :precondition (on ?x) :effect (not (on ?x))))")
    objects = " ".join(f"x{i}" for i in range(20))
    p.write_text(f"(define (problem p) (:domain c) (:objects {objects}) (:init)"
                 f" (:goal (and {' '.join(f'(on x{i})' for i in range(20))})))")
    r = runner.invoke(main, ["plan", str(d), str(p), "--search", "astar", "--heuristic", "blind", "--timeout", "0.3"])
    assert r.exit_code == 11
    assert "time limit reached" in r.stderr


def test_parse_error_exit_code(runner, tmp_path):
    d = tmp_path / "d.pddl"
    d.write_text("(define (domain d)\n  (:predicates (p))\n  (:action a :parameters () :precondition (q) :effect (p)))")
    r = runner.invoke(main, ["plan", str(d), BLOCKS[1]])
    assert r.exit_code == 2
    assert f"{d}:3:44: expected a declared predicate, found 'q'" in r.stderr


def test_usage_errors(runner):
    r = runner.invoke(main, ["plan", BLOCKS[0]])
    assert r.exit_code == 2 and "--experiment" in r.stderr
    r = runner.invoke(main, ["plan", *BLOCKS, "--anytime"])
    assert r.exit_code == 2 and "expected --timeout S with --anytime" in r.stderr


DESIGN = ROOT / "fixtures" / "designs" / "CantiBoxLeft.json"


@pytest.mark.slow
@pytest.mark.parametrize("experiment,gripper", [("E01", 0), ("E02", 0), ("E03", None), ("E05", None)])
def test_design_experiments(runner, experiment, gripper):
    r = runner.invoke(main, ["plan", str(DESIGN), "--experiment", experiment, "--json"])
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    assert doc["counts"]["assemble"] == 20
    if gripper is not None:
        assert doc["counts"]["gripper"] == gripper


FRAME3 = ROOT / "fixtures" / "designs" / "frame3.json"


@pytest.mark.parametrize("option", [["--optimal"], ["--anytime", "--timeout", "5"], ["--weight", "3"]])
@pytest.mark.parametrize("experiment", ["E04", "E06"])
def test_tamp_rejects_the_options_it_does_not_use(runner, option, experiment):
    r = runner.invoke(main, ["plan", str(FRAME3), "-e", experiment, *option])
    assert r.exit_code == 2, r.output
    assert f"expected no {option[0]} with --experiment {experiment}" in r.stderr


def test_help_says_what_the_seed_means_and_shows_examples(runner):
    r = runner.invoke(main, ["plan", "--help"])
    text = " ".join(r.output.split())
    assert "Symbolic runs: tie-breaking" in text and "E04/E06: seeds the motion samplers" in text
    assert "Examples:" in r.output and "[default: lazy-gbfs]" in text


def test_a_deadline_that_cut_the_improvement_is_stopped_early(runner, monkeypatch, tmp_path):
    import time as _time

    import robarch.search as search

    real = search.solve

    def slow_solve(*args, **kw):
        result = real(*args, **kw)
        _time.sleep(kw["timeout"] + 0.05)  # as if the improvement had run into the deadline
        return result

    monkeypatch.setattr(search, "solve", slow_solve)
    out = tmp_path / "p.json"
    r = runner.invoke(main, ["plan", str(DESIGN), "-e", "E05", "--timeout", "6", "--out", str(out)])
    assert r.exit_code == 3, r.output
    doc = json.loads(out.read_text())
    assert doc["status"] == "stopped_early" and doc["stopped"] == "timeout" and doc["counts"]["assemble"] == 20
