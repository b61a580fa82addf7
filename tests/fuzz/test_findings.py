"""Issue 14's findings, each pinned to its exit code and the place its message names.

Findings 1-3 are design fixtures in fixtures/invalid/ (tests/design/test_invalid.py pins their
messages in the library); here every fixture also goes through ``robarch generate`` and ``plan``
in a process of its own, so a segmentation fault or an abort in native code fails the test.
Finding 4 (export) is in test_fuzz_export.py, finding 2's PDDL nesting in test_fuzz_pddl.py,
finding 5 (--timeout) in test_timeout.py.
"""

from __future__ import annotations

import json
import sys
import textwrap

from tests.fuzz.harness import ROOT, run_cli, run_subprocess

INVALID = ROOT / "fixtures" / "invalid"
EXPECTED = json.loads((INVALID / "expected.json").read_text(encoding="utf-8"))

_CHILD = textwrap.dedent("""
    import json, sys
    from pathlib import Path
    from click.testing import CliRunner
    from robarch_cli.main import main
    out = {}
    for name in sorted(json.loads(sys.argv[2])):
        f = Path(sys.argv[1]) / name
        r = CliRunner().invoke(main, [sys.argv[3], str(f), *json.loads(sys.argv[4])], env={"NO_COLOR": "1", "COLUMNS": "200"})
        out[name] = [r.exit_code, r.output]
        print(name, r.exit_code, file=sys.stderr, flush=True)  # the last name printed is the one that crashed
    print(json.dumps(out))
""")


def _all_fixtures_in_a_child(command: str, args: list[str]) -> dict:
    import subprocess

    r = subprocess.run([sys.executable, "-c", _CHILD, str(INVALID), json.dumps(sorted(EXPECTED)), command, json.dumps(args)],
                       capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert r.returncode == 0, f"child died ({r.returncode}) after: {r.stderr.strip().splitlines()[-3:]}"
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_every_invalid_design_exits_2_with_its_located_message_and_no_crash(tmp_path):
    results = _all_fixtures_in_a_child("generate", ["--experiment", "E05", "--out", str(tmp_path / "out")])
    for name, (code, output) in results.items():
        want = EXPECTED[name]
        assert code == 2, f"{name}: exit {code}\n{output}"
        assert want["error"] in output and want["path"].split(":")[0] in output, f"{name}:\n{output}"
    assert not (tmp_path / "out").exists()


def test_every_invalid_design_exits_2_from_plan_e04(tmp_path):
    """E04 used to 'certify' a plan with a gripper stored at NaN (finding 3)."""
    results = _all_fixtures_in_a_child("plan", ["--experiment", "E04", "--timeout", "20", "--out", str(tmp_path / "p.json")])
    assert {n: c for n, (c, _) in results.items() if c != 2} == {}
    assert not (tmp_path / "p.json").exists()


def test_a_nan_design_through_the_console_script_exits_2(tmp_path):
    """Finding 1 as users met it: a segmentation fault, no message."""
    r = run_subprocess(["generate", INVALID / "nan_beam_end.json", "--out", tmp_path / "out"])
    assert r.returncode == 2
    assert "beams[1].end[0]: expected a finite number, found NaN" in r.stderr
    assert not (tmp_path / "out").exists()


def test_huge_json_values_in_a_plan_file_are_located(tmp_path):
    """Finding 2 in plan files: nesting, long integers, 10**400, 1e308 (exit 1 before)."""
    design = ROOT / "fixtures" / "designs" / "CantiBoxLeft.json"
    durations = ROOT / "fixtures" / "durations" / "CantiBoxLeft.json"
    cases = {
        "deep": ('{"actions": [], "description": ' + "[" * 1500 + "]" * 1500 + "}", "deep.json:1:", "nested at most 64 deep"),
        "digits": ('{"actions": [], "cost": ' + "9" * 5000 + "}", "cost: expected a number within", "literal of 5000 characters"),
        "overflow": ('{"actions": [], "cost": 1' + "0" * 400 + "}", "cost: expected a number within", "literal of 401 characters"),
        "huge": ('{"actions": [], "cost": 1e308}', "cost: expected a number within", "found 1e308"),
    }
    for name, (text, where, what) in cases.items():
        plan = tmp_path / f"{name}.json"
        plan.write_text(text)
        r = run_cli(["compare", design, "--durations", durations, "--plan", plan])
        assert r.code == 2, (name, r)
        assert where in r.output and what in r.output, (name, r.output)


def test_generate_all_without_assembly_order(tmp_path):
    """Finding 6: the order is optional, so `generate` (default: all) must not fail without it."""
    doc = json.loads((ROOT / "fixtures" / "designs" / "frame3.json").read_text())
    del doc["assembly_order"]
    f = tmp_path / "free.json"
    f.write_text(json.dumps(doc))
    r = run_cli(["generate", f, "--out", tmp_path / "out"])
    assert r.code == 0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["E01", "E02", "E03", "E04", "E05"]
    assert "E06 skipped: the design has no assembly_order" in r.output
    r = run_cli(["generate", f, "-e", "E06", "--out", tmp_path / "e06"], outputs=(tmp_path / "e06",))
    assert r.code == 2 and "assembly_order" in r.output


def test_the_joint_cycle_search_has_no_recursion_limit():
    """A chain of joints 5,000 long (the search recursed once per beam: RecursionError at ~1,000)."""
    from types import SimpleNamespace as NS

    from robarch.design.validate import _cycle_problems

    n = 5000
    beams = [NS(id=f"b{i}") for i in range(n)]
    chain = [NS(earlier=f"b{i}", later=f"b{i + 1}") for i in range(n - 1)]
    assert _cycle_problems(NS(beams=beams, joints=chain)) == []
    (p,) = _cycle_problems(NS(beams=beams, joints=[*chain, NS(earlier=f"b{n - 1}", later="b2")]))
    assert p.where == "joints" and p.message.startswith("joint order has a cycle: b2 -> b3 -> ")
    assert p.message.endswith(f"b{n - 1} -> b2")


def test_batch_manifests_nested_deep_are_located(tmp_path):
    """Found in this session: a batch manifest (JSON or TOML) nested thousands deep was a RecursionError."""
    from robarch.batch import read_manifest
    from robarch.errors import InputError

    toml = tmp_path / "deep.toml"
    toml.write_text('format = "robarch.batch/1"\ndesigns = ' + "[" * 5000 + "1" + "]" * 5000 + "\n")
    js = tmp_path / "deep.json"
    js.write_text('{"designs": ' + "[" * 3000 + "]" * 3000 + "}")
    for f, where, what in ((toml, str(toml), "nested at most"), (js, f"{js}:1:", "expected JSON nested at most 64 deep")):
        try:
            read_manifest(f, experiments=["E05"])
        except InputError as exc:
            assert any(p.where.startswith(where) and what in p.message for p in exc.problems), exc
        else:
            raise AssertionError("a manifest nested thousands deep was accepted")


def test_non_finite_numbers_in_durations_costs_and_action_maps_are_located(tmp_path):
    design = ROOT / "fixtures" / "designs" / "CantiBoxLeft.json"
    durations = ROOT / "fixtures" / "durations" / "CantiBoxLeft.json"
    plan = ROOT / "fixtures" / "plans" / "CantiBoxLeft.E06.plan"
    text = durations.read_text().replace("465.811229", "NaN", 1)
    bad_d = tmp_path / "durations.json"
    bad_d.write_text(text)
    r = run_cli(["compare", design, "--durations", bad_d, "--plan", plan])
    assert r.code == 2 and f"{bad_d}: durations_s.assemble_beam_by_clamping_method: expected a finite number, found NaN" in r.output
    costs = tmp_path / "costs.json"
    costs.write_text('{"pick_gripper_from_storage": Infinity}')
    out = tmp_path / "out.plan"
    r = run_cli(["plan", ROOT / "fixtures" / "designs" / "frame3.json", "-e", "E05", "--costs", costs, "--out", out], outputs=(out,))
    assert r.code == 2 and f"{costs}: pick_gripper_from_storage: expected a finite number, found Infinity" in r.output
    amap = tmp_path / "map.json"
    amap.write_text('{"format": "robarch.action-map/1", "actions": {"x": [-Infinity]}}')
    r = run_cli(["compare", design, "--durations", durations, "--plan", plan, "--action-map", amap])
    assert r.code == 2 and f"{amap}: actions.x[0]: expected a finite number, found -Infinity" in r.output


def _binary_cases():
    d = ROOT / "fixtures" / "designs" / "CantiBoxLeft.json"
    du = ROOT / "fixtures" / "durations" / "CantiBoxLeft.json"
    p = ROOT / "fixtures" / "plans" / "CantiBoxLeft.E06.plan"
    f3 = ROOT / "fixtures" / "designs" / "frame3.json"
    return {
        "plan pddl": ["plan", "BIN", "BIN"],
        "generate": ["generate", "BIN", "--out", "OUT"],
        "plan design": ["plan", "BIN", "-e", "E05"],
        "plan costs": ["plan", f3, "-e", "E05", "--costs", "BIN"],
        "compare durations": ["compare", d, "--durations", "BIN", "--plan", p],
        "compare plan": ["compare", d, "--durations", du, "--plan", "BIN"],
        "compare domain": ["compare", d, "--durations", du, "--plan", p, "--domain", "BIN", "--problem", "BIN"],
        "compare action map": ["compare", d, "--durations", du, "--plan", p, "--action-map", "BIN"],
        "export plan": ["export", "BIN", "--design", d, "--format", "json", "--out", "OUT"],
        "export design": ["export", p, "--design", "BIN", "--format", "json", "--out", "OUT"],
    }


import pytest  # noqa: E402


@pytest.mark.parametrize("kind", ["binary", "folder", "missing", "empty"])
@pytest.mark.parametrize("case", sorted(_binary_cases()))
def test_a_file_that_is_not_utf8_is_bad_input_in_every_slot(tmp_path, case, kind):
    """Found in this session: --costs and compare --domain/--problem read non-UTF-8 files with a
    UnicodeDecodeError (exit 1). Also a folder, a missing file and an empty file in each slot."""
    binary = tmp_path / "bin.json"
    if kind == "binary":
        binary.write_bytes(b"\xff\xfe\x00bad")
    elif kind == "folder":
        binary.mkdir()
    elif kind == "empty":
        binary.write_bytes(b"")
    out = tmp_path / "out"
    args = [str(binary) if a == "BIN" else str(out) if a == "OUT" else a for a in _binary_cases()[case]]
    r = run_cli(args, outputs=(out,))
    if kind == "empty" and case in ("compare plan", "export plan"):
        assert r.code == 12, r  # an empty plan is a plan of no steps: it does not reach the goal
        return
    assert r.code == 2, r
    if kind in ("binary", "missing"):
        assert str(binary) in r.output or "bin.json" in r.output, r.output
