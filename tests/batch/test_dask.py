"""A real ``dask.distributed.LocalCluster`` (two worker processes, one thread each): the
same documents as local runs, through the command line and through the engine."""

from __future__ import annotations

import json

import pytest

from tests.batch.conftest import DESIGNS, load_doc, robarch

distributed = pytest.importorskip("dask.distributed")


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  worker_dashboard_address=None) as c:
        yield c


@pytest.mark.slow
def test_cli_batch_through_dask_equals_local(cluster, tmp_path):
    designs = [DESIGNS / "frame3.json", DESIGNS / "frame8.json", DESIGNS / "CantiBoxLeft.json"]
    args = [designs[0], designs[1], "-e", "E05", "--seeds", "0-1"]  # and one E06 below
    dask_out, local_out = tmp_path / "dask", tmp_path / "local"
    proc = robarch("plan", *args, "--out", dask_out, "--backend", "dask", "--address", cluster.scheduler_address,
                   "--json", check=True)
    data = json.loads(proc.stdout)
    assert (data["runs"], data["solved"], data["computed"]) == (4, 4, 4)
    robarch("plan", *args, "--out", local_out, "--jobs", "2", check=True)
    robarch("plan", designs[2], "-e", "E06", "--out", dask_out, "--address", cluster.scheduler_address, check=True)
    single = tmp_path / "single-E06.json"
    robarch("plan", designs[2], "-e", "E06", "--out", single, check=True)
    for name in ("frame3-E05-s0", "frame3-E05-s1", "frame8-E05-s0", "frame8-E05-s1"):
        assert load_doc(dask_out / f"{name}.json") == load_doc(local_out / f"{name}.json")
    assert load_doc(dask_out / "CantiBoxLeft-E06-s0.json") == load_doc(single)
    # the runs went to the cluster's workers, not to this machine's pool
    workers = {r["worker"] for r in
               (json.loads(p.read_text()) for p in (dask_out / ".robarch-batch").glob("*.json") if p.name != "lock")}
    assert len(workers) >= 1 and all(":" in w for w in workers)
    # resumed through Dask: nothing recomputed
    again = json.loads(robarch("plan", *args, "--out", dask_out, "--address", cluster.scheduler_address, "--json",
                               check=True).stdout)
    assert (again["computed"], again["cached"]) == (0, 4)


def test_engine_dask_backend_with_client(cluster, tmp_path):
    """The engine's DaskBackend on a client given by the caller; a worker copy of a design that is
    not on the worker's disk (here: deleted after the specs were built) still plans."""
    from cli.batch import run_plan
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
