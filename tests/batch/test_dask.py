"""A real ``dask.distributed.LocalCluster`` (two worker processes, one thread each): the
same documents as local runs, through the command line and through the engine."""

from __future__ import annotations

import json

import pytest

from tests.batch.conftest import DESIGNS, load_doc, robarch

distributed = pytest.importorskip("dask.distributed")


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as c:
        yield c


def test_cli_batch_through_dask_equals_local(cluster, tmp_path):
    designs = [DESIGNS / "frame3.json", DESIGNS / "frame8.json"]
    args = [*designs, "-e", "E05", "--seeds", "0-1"]
    dask_out, local_out = tmp_path / "dask", tmp_path / "local"
    proc = robarch("plan", *args, "--out", dask_out, "--backend", "dask", "--address", cluster.scheduler_address,
                   "--json", check=True)
    data = json.loads(proc.stdout)
    assert (data["runs"], data["solved"], data["computed"]) == (4, 4, 4)
    robarch("plan", *args, "--out", local_out, "--jobs", "2", check=True)
    for name in ("frame3-E05-s0", "frame3-E05-s1", "frame8-E05-s0", "frame8-E05-s1"):
        assert load_doc(dask_out / f"{name}.json") == load_doc(local_out / f"{name}.json")
    # the runs went to the cluster's worker processes, not to this machine's pool
    records = [json.loads(p.read_text()) for p in (dask_out / ".robarch-batch").glob("*.json")]
    assert len(records) == 4 and all(r["worker"].rsplit(":", 1)[1].isdigit() for r in records)
    # resumed through Dask: nothing recomputed
    again = json.loads(robarch("plan", *args, "--out", dask_out, "--address", cluster.scheduler_address, "--json",
                               check=True).stdout)
    assert (again["computed"], again["cached"]) == (0, 4)


@pytest.mark.slow
def test_e06_through_dask_equals_single_run(cluster, tmp_path):
    box = DESIGNS / "CantiBoxLeft.json"
    robarch("plan", box, "-e", "E06", "--out", tmp_path / "dask", "--address", cluster.scheduler_address, check=True)
    robarch("plan", box, "-e", "E06", "--out", tmp_path / "single.json", check=True)
    assert load_doc(tmp_path / "dask" / "CantiBoxLeft-E06-s0.json") == load_doc(tmp_path / "single.json")


def test_engine_dask_backend_with_client(cluster, tmp_path):
    """The engine's DaskBackend on a client given by the caller; a worker copy of a design that is
    not on the worker's disk (here: deleted after the specs were built) still plans."""
    from robarch_cli.batch import run_plan
    from robarch.batch import Batch, DaskBackend, build_specs

    design = tmp_path / "frame3.json"
    design.write_bytes((DESIGNS / "frame3.json").read_bytes())
    specs = build_specs([design], ["E05"], [0, 1])
    design.unlink()
    with distributed.Client(cluster) as client:
        summary = Batch(specs, tmp_path / "out").run(DaskBackend(client=client), run_plan)
    assert summary.solved == 2 and not summary.failed
    single = tmp_path / "single.json"
    robarch("plan", DESIGNS / "frame3.json", "-e", "E05", "--seed", "1", "--out", single, check=True)
    got, want = load_doc(tmp_path / "out" / "frame3-E05-s1.json"), load_doc(single)
    got.pop("design_file"), want.pop("design_file")  # the worker planned from its temporary copy
    assert got == want
