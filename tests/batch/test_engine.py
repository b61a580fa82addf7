"""The batch engine with stand-in runners: keys, records, resume, failures, manifests."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robarch import batch as B
from robarch.errors import InputError
from robarch_cli.exitcodes import FINAL


def fake_runner(spec: B.RunSpec) -> B.RunOutcome:
    """A deterministic stand-in for a planning run; logs each call to $ROBARCH_FAKE_LOG."""
    log = os.environ.get("ROBARCH_FAKE_LOG")
    if log:
        with open(log, "a", encoding="utf-8") as fh:
            fh.write(spec.name + "\n")
    if spec.seed == 13:
        return B.RunOutcome(spec.key, spec.name, 10, "unsolvable_proven", diagnosis={"text": "seed 13 is unlucky"})
    if spec.seed == 99:
        raise RuntimeError("runner crashed")
    doc = {"format": "robarch.plan/1", "design": spec.design, "experiment": spec.experiment, "seed": spec.seed,
           "status": "solved", "actions": [{"name": "a"}] * (spec.seed + 1), "counts": {"assemble": 1}}
    return B.RunOutcome(spec.key, spec.name, 0, "solved", (json.dumps(doc) + "\n").encode())


class Inline:
    """A backend running each spec in this process, in order (the protocol: run, close)."""

    name = "inline"

    def __init__(self):
        self.closed = []

    def run(self, runner, specs):
        for s in specs:
            yield B._collect(lambda: runner(s), s)

    def close(self, *, terminate=False):
        self.closed.append(terminate)


@pytest.fixture
def designs(tmp_path):
    out = []
    for name in ("Alpha", "Beta"):
        p = tmp_path / "designs" / f"{name}.json"
        p.parent.mkdir(exist_ok=True)
        p.write_text(json.dumps({"name": name, "beams": []}))
        out.append(p)
    return out


@pytest.fixture
def log(tmp_path, monkeypatch):
    path = tmp_path / "calls.log"
    monkeypatch.setenv("ROBARCH_FAKE_LOG", str(path))
    return path


def calls(log: Path) -> list[str]:
    return log.read_text().split() if log.exists() else []


def test_names_and_keys(designs, tmp_path):
    specs = B.build_specs(designs, ["e06"], [0, 1])
    assert [s.name for s in specs] == ["Alpha-E06-s0", "Alpha-E06-s1", "Beta-E06-s0", "Beta-E06-s1"]
    assert len({s.key for s in specs}) == 4
    # the key follows the bytes, not the path
    copy = tmp_path / "elsewhere" / "Alpha.json"
    copy.parent.mkdir()
    copy.write_bytes(designs[0].read_bytes())
    assert B.build_specs([copy], ["E06"], [0])[0].key == specs[0].key
    # ... and changes with the bytes, the experiment, an option, the seed and the version
    other = B.build_specs([designs[0]], ["E06"], [0], variants=[(None, {"free_order": True})])[0]
    assert other.key != specs[0].key and other.name == specs[0].name
    assert B.build_specs([designs[0]], ["E04"], [0])[0].key != specs[0].key
    from dataclasses import replace
    assert replace(specs[0], version="0.0.0").key != specs[0].key
    designs[0].write_text(json.dumps({"name": "Alpha", "beams": [1]}))
    assert B.build_specs([designs[0]], ["E06"], [0])[0].key != specs[0].key


def test_file_option_bytes_in_key(designs, tmp_path):
    costs = tmp_path / "costs.json"
    costs.write_text('{"a": 1}')
    a = B.build_specs([designs[0]], ["E05"], [0], variants=[("c", {"costs": str(costs)})])[0]
    costs.write_text('{"a": 2}')
    b = B.build_specs([designs[0]], ["E05"], [0], variants=[("c", {"costs": str(costs)})])[0]
    assert a.name == "Alpha-E05-c-s0" and a.key != b.key
    assert [f.role for f in b.inputs] == ["design", "costs"]


def test_duplicate_design_names_refused(designs, tmp_path):
    twin = tmp_path / "twin.json"
    twin.write_text(json.dumps({"name": "Alpha"}))
    with pytest.raises(InputError, match="expected design names unique in a batch, found 'Alpha'"):
        B.build_specs([designs[0], twin], ["E05"], [0])


@pytest.mark.parametrize("text,seeds", [("0-3", (0, 1, 2, 3)), ("5,1,2-3", (1, 2, 3, 5)), (7, (7,)), ([2, 1, 2], (1, 2))])
def test_parse_seeds(text, seeds):
    assert B.parse_seeds(text) == seeds


@pytest.mark.parametrize("text", ["", "a", "3-1", "1-", True, [], ["1"]])
def test_parse_seeds_refuses(text):
    with pytest.raises(InputError, match="--seeds"):
        B.parse_seeds(text)


@given(st.lists(st.integers(0, 500), min_size=1, max_size=20))
def test_parse_seeds_round_trip(seeds):
    assert B.parse_seeds(",".join(map(str, seeds))) == tuple(sorted(set(seeds)))


def test_resume_recomputes_only_missing_or_changed(designs, tmp_path, log):
    out = tmp_path / "out"
    specs = B.build_specs(designs, ["E05"], [0, 1, 2])
    s1 = B.Batch(specs, out).run(Inline(), fake_runner)
    assert s1.solved == 6 and s1.computed == 6 and len(calls(log)) == 6
    docs = {p.name: p.read_bytes() for p in out.glob("*.json") if not p.name.startswith("summary")}
    assert sorted(docs) == sorted(f"{s.name}.json" for s in specs)
    # a rerun plans nothing and leaves every document as it was
    s2 = B.Batch(specs, out).run(Inline(), fake_runner)
    assert s2.computed == 0 and sum(r.cached for r in s2.rows) == 6 and len(calls(log)) == 6
    assert {p.name: p.read_bytes() for p in out.glob("*.json") if not p.name.startswith("summary")} == docs
    # a changed design, a deleted document, an edited document, one more seed: just those run again
    designs[1].write_text(json.dumps({"name": "Beta", "beams": [], "note": "changed"}))
    (out / "Alpha-E05-s0.json").unlink()
    (out / "Alpha-E05-s1.json").write_text("{}")
    specs = B.build_specs(designs, ["E05"], [0, 1, 2, 3])
    log.unlink()
    s3 = B.Batch(specs, out).run(Inline(), fake_runner)
    assert sorted(calls(log)) == sorted(["Alpha-E05-s0", "Alpha-E05-s1", "Alpha-E05-s3",
                                         "Beta-E05-s0", "Beta-E05-s1", "Beta-E05-s2", "Beta-E05-s3"])
    assert s3.solved == 8 and s3.computed == 7


def test_failures_recorded_batch_goes_on(designs, tmp_path, log):
    out = tmp_path / "out"
    specs = B.build_specs(designs[:1], ["E05"], [0, 13, 99, 1])
    summary = B.Batch(specs, out, final_codes=FINAL).run(Inline(), fake_runner)
    by = {r.seed: r for r in summary.rows}
    assert by[0].exit_code == 0 and by[1].exit_code == 0
    assert by[13].exit_code == 10 and by[13].status == "unsolvable_proven" and by[13].diagnosis == {"text": "seed 13 is unlucky"}
    assert by[99].exit_code == 1 and by[99].status == "worker_error" and "runner crashed" in by[99].message
    assert not (out / "Alpha-E05-s13.json").exists()
    # a proven failure is final, a crash (exit 1) is run again; --retry-failed runs both again
    log.unlink()
    B.Batch(specs, out, final_codes=FINAL).run(Inline(), fake_runner)
    assert calls(log) == ["Alpha-E05-s99"]
    log.unlink()
    B.Batch(specs, out, retry_failed=True, final_codes=FINAL).run(Inline(), fake_runner)
    assert sorted(calls(log)) == ["Alpha-E05-s13", "Alpha-E05-s99"]
    # the engine knows no exit codes: by default only success is final, so the proof runs again
    log.unlink()
    B.Batch(specs, out).run(Inline(), fake_runner)
    assert sorted(calls(log)) == ["Alpha-E05-s13", "Alpha-E05-s99"]


def test_summary_files(designs, tmp_path, log):
    out = tmp_path / "out"
    batch = B.Batch(B.build_specs(designs, ["E05"], [0, 13]), out)
    batch.run(Inline(), fake_runner)
    batch.write_summary()
    data = json.loads((out / "summary.json").read_text())
    assert data["format"] == B.BATCH_FORMAT and data["runs"] == 4 and data["solved"] == 2 and data["failed"] == 2
    lines = (out / "summary.csv").read_text().splitlines()
    assert lines[0].split(",") == list(B.CSV_COLUMNS)
    assert lines[1].startswith("Alpha-E05-s0,Alpha,E05,,0,0,solved,1,1,")
    assert lines[2].startswith("Alpha-E05-s13,Alpha,E05,,13,10,unsolvable_proven,")


def test_local_pool_same_documents_as_inline(designs, tmp_path, log):
    specs = B.build_specs(designs, ["E05"], [0, 1, 2])
    B.Batch(specs, tmp_path / "a").run(Inline(), fake_runner)
    B.Batch(specs, tmp_path / "b").run(B.LocalBackend(2), fake_runner)
    for s in specs:
        assert (tmp_path / "a" / f"{s.name}.json").read_bytes() == (tmp_path / "b" / f"{s.name}.json").read_bytes()


def test_one_batch_per_folder(designs, tmp_path):
    specs = B.build_specs(designs, ["E05"], [0])
    first = B.Batch(specs, tmp_path / "out")
    first.lock()
    try:
        with pytest.raises(InputError, match="found one in use"):
            B.Batch(specs, tmp_path / "out").run(Inline(), fake_runner)
    finally:
        first.unlock()
    assert B.Batch(specs, tmp_path / "out").run(Inline(), fake_runner).solved == 2


def test_interrupt_closes_backend(designs, tmp_path):
    def interrupted(spec):
        raise KeyboardInterrupt

    backend = Inline()
    with pytest.raises(KeyboardInterrupt):
        B.Batch(B.build_specs(designs, ["E05"], [0]), tmp_path / "out").run(backend, interrupted)
    assert backend.closed and backend.closed[0] is True


def test_manifest_toml(designs, tmp_path):
    m = tmp_path / "runs.toml"
    m.write_text('designs = ["designs/*.json"]\nexperiments = ["E05", "E06"]\nseeds = "0-1"\n'
                 '[options]\ntimeout = 30\n[[variants]]\nname = "fixed"\n[[variants]]\nname = "free"\nfree_order = true\n')
    specs, data = B.read_manifest(m, experiments=[])
    assert len(specs) == 2 * 2 * 2 * 2
    assert specs[0].name == "Alpha-E05-fixed-s0" and specs[0].options == (("timeout", 30),)
    assert dict(specs[2].options) == {"free_order": True, "timeout": 30}


def test_manifest_json_and_default_experiment(designs, tmp_path):
    m = tmp_path / "runs.json"
    m.write_text(json.dumps({"format": "robarch.batch/1", "designs": ["designs/Alpha.json"], "seeds": [3]}))
    specs, _ = B.read_manifest(m, experiments=["E04"])
    assert [s.name for s in specs] == ["Alpha-E04-s3"]


@pytest.mark.parametrize("text,match", [
    ('designs = "x.json"\n', r"runs.toml: designs: expected a non-empty list"),
    ('designs = ["nope/*.json"]\nexperiments=["E05"]\n', r"designs\[0\]: expected a design file, found nothing"),
    ('designs = ["designs/Alpha.json"]\nexperiments=["E05"]\n[options]\nfree_order = "yes"\n',
     r"options.free_order: expected true/false, found 'yes'"),
    ('designs = ["designs/Alpha.json"]\nexperiments=["E05"]\n[options]\nwarp = 9\n', r"options.warp: expected one of search"),
    ('designs = ["designs/Alpha.json"]\nexperiments=["E05"]\nseeds = "9-1"\n', r"seeds: expected a range"),
    ('designs = ["designs/Alpha.json"]\nexperiments=["E05"]\n[[variants]]\nfree_order = true\n', r"variants\[0\].name"),
    ('designs = [\n', r"expected TOML, found a syntax error"),
    ('designs = ["designs/Alpha.json"]\nexperiment = ["E05"]\n', r"runs.toml: experiment: expected one of"),
])
def test_manifest_errors_located(designs, tmp_path, text, match):
    m = tmp_path / "runs.toml"
    m.write_text(text)
    with pytest.raises(InputError, match=match):
        B.read_manifest(m, experiments=[])


def test_folder_reader_follows_last_batch(designs, tmp_path, log):
    out = tmp_path / "out"
    B.Batch(B.build_specs(designs, ["E05"], [0]), out).run(Inline(), fake_runner)
    b = B.Batch(B.build_specs(designs, ["E05"], [0]), out)
    b.run(Inline(), fake_runner)
    b.write_summary()
    assert [r["name"] for r in B.read_batch_folder(out)] == ["Alpha-E05-s0", "Beta-E05-s0"]
    # Beta changes and now fails: its old solved record is no longer the batch's
    designs[1].write_text(json.dumps({"name": "Beta", "beams": ["changed"]}))
    specs = B.build_specs(designs, ["E05"], [0])

    def failing_beta(spec):
        if spec.design == "Beta":
            return B.RunOutcome(spec.key, spec.name, 10, "unsolvable_proven")
        return fake_runner(spec)

    b = B.Batch(specs, out, final_codes=FINAL)
    b.run(Inline(), failing_beta)
    b.write_summary()
    recs = {r["name"]: r for r in B.read_batch_folder(out)}
    assert recs["Beta-E05-s0"]["exit_code"] == 10 and recs["Alpha-E05-s0"]["exit_code"] == 0
    assert not (out / "Beta-E05-s0.json").exists()  # the old version's plan went with its run
    with pytest.raises(InputError, match="expected a batch folder"):
        B.read_batch_folder(tmp_path)


def test_damaged_run_records_are_skipped_not_fatal(tmp_path):
    from robarch.batch import RECORDS, read_batch_folder

    recs = tmp_path / RECORDS
    recs.mkdir()
    (recs / "a.json").write_text("[1, 2]")  # JSON, not an object
    (recs / "b.json").write_text('{"format": "robarch.batch-run/1"}')  # no key or name
    (recs / "c.json").write_text("{" * 5000)  # deep
    (recs / "d.json").write_bytes(b"\xff\xfe")
    assert read_batch_folder(tmp_path) == []
