"""The sweep abstraction: deterministic per-item seeds, backends agree (inline, processes, Dask)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from kaleidospace.analysis.store import ResultStore
from kaleidospace.analysis.sweep import SweepItem, item_seed, run_sweep
from kaleidospace.errors import InvalidInputError


def _items(k=6):
    return [SweepItem("diagnostic.sleep_square", params={"x": x}) for x in range(k)]


def test_results_independent_of_backend_and_order():
    inline = run_sweep(_items(), seed=11, workers=1, progress=False)
    pool = run_sweep(_items(), seed=11, workers=2, progress=False)
    rev = run_sweep(_items()[::-1], seed=11, workers=1, progress=False)
    assert pool.backend == "processes:2" and inline.backend == "inline"
    assert inline.results == pool.results == rev.results[::-1]
    assert [r["square"] for r in inline.results] == [x * x for x in range(6)]
    # distinct items get distinct seeds; another master seed changes every draw
    assert len({r["seed"] for r in inline.results}) == 6
    other = run_sweep(_items(), seed=12, workers=1, progress=False)
    assert all(a["draw"] != b["draw"] for a, b in zip(inline.results, other.results,
                                                        strict=True))


def test_item_seed_does_not_depend_on_python_hash_salt():
    code = ("from kaleidospace.analysis.sweep import SweepItem, item_seed;"
            "print(item_seed(3, SweepItem('table.fibre', 7, 'anti', 0.25, {'starts': 4})))")
    outs = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           env={"PYTHONHASHSEED": h, "PATH": ""}, check=True).stdout.strip()
            for h in ("1", "2")}
    assert outs == {str(item_seed(3, SweepItem("table.fibre", 7, "anti", 0.25,
                                               {"starts": 4})))}


def test_duplicates_errors_and_unknown_kinds(tmp_path):
    items = _items(2) + _items(1) + [SweepItem("diagnostic.sleep_square",
                                               params={"x": "not a number"})]
    res = run_sweep(items, seed=0, workers=1, progress=False, store=tmp_path / "s.sqlite")
    assert res.computed == 3 and res.results[0] == res.results[2]
    assert set(res.errors) == {3} and "ValueError" in res.errors[3] and res.results[3] is None
    with ResultStore(tmp_path / "s.sqlite") as st:
        assert len(st) == 2                         # a failed item is not stored ...
    again = run_sweep(items, seed=0, workers=1, progress=False, store=tmp_path / "s.sqlite")
    assert again.from_store == 3 and again.computed == 1   # ... so a rerun retries it
    with pytest.raises(InvalidInputError, match="unknown sweep task kind"):
        run_sweep([SweepItem("no.such.kind")], workers=1, progress=False)


def test_dask_cluster_equals_local_run_on_fibre_samples():
    distributed = pytest.importorskip("dask.distributed")
    items = [SweepItem("table.fibre", 7, o, c, {"starts": 3, "samples": 1})
             for o, c in (("anti", -0.5), ("anti", 0.0), ("oriented", 0.5))]
    local = run_sweep(items, seed=4, workers=1, progress=False)
    with distributed.LocalCluster(n_workers=1, processes=True, threads_per_worker=1,
                                  dashboard_address=None) as cluster:
        remote = run_sweep(items, seed=4, scheduler=cluster.scheduler_address,
                           progress=False)
    assert remote.backend.startswith("dask:")
    assert remote.results == local.results
    # and the task is real: N = 7 fibres carry points of residual <= 1e-11, dimension N-6 = 1
    for r in local.results:
        assert r["nonempty"] and r["best_residual"] <= 1e-11
        dims = r["samples"][0]["dimensions"]
        assert dims["zariski_dim"] == dims["complex_dim"] == dims["real_dim"] == 1


def test_prestarted_pool_is_taken_over_and_gives_the_same_results():
    from kaleidospace import workers

    inline = run_sweep(_items(4), seed=5, workers=1, progress=False)
    workers.prestart_pool(2, ("kaleidospace.analysis",))
    try:
        pool = workers.prestarted()
        with workers.spawn_pool(2) as taken:          # the sweep's pool is the prestarted one
            assert taken is pool and workers.prestarted() is None
        # a sweep on 2 processes is this one and a pool of 1 worker: it takes over that pool,
        # and gives the inline results
        workers.prestart_pool(workers.pool_size(2))
        assert workers.pool_size(2) == 1
        pool = workers.prestarted()
        assert run_sweep(_items(4), seed=5, workers=2, progress=False).results == inline.results
        assert workers.prestarted() is None
        with pytest.raises(RuntimeError):             # taken over by the sweep, and shut down
            pool.submit(abs, -1)
        workers.prestart_pool(3)                      # a pool of another size is not used
        other = workers.prestarted()
        with workers.spawn_pool(2) as fresh:
            assert fresh is not other and fresh.submit(abs, -2).result() == 2
        assert workers.prestarted() is None
        workers.prestart_pool(0)                      # no worker: nothing is started
        assert workers.prestarted() is None
    finally:
        workers.discard_prestarted()


def test_prestart_reads_the_pool_size_off_the_arguments():
    from kaleidospace.cli import prestart_workers
    from kaleidospace.workers import DEFAULT_WORKERS

    assert prestart_workers(["--n", "6:9"]) == (DEFAULT_WORKERS if DEFAULT_WORKERS > 1
                                                 else None)
    assert prestart_workers(["--workers", "2", "--out", "x"]) == 2
    assert prestart_workers(["--workers=2"]) == 2
    # more workers than cores are left to the sweep (it starts no more than it has items for)
    cores = max(DEFAULT_WORKERS, os.cpu_count() or 1)
    assert prestart_workers([f"--workers={cores}"]) == cores
    for args in (["--workers", "1"], ["--help"], ["-h"], ["--scheduler", "tcp://h:1"],
                 ["--scheduler=tcp://h:1"], ["--workers", "many"], ["--workers"],
                 ["--workers", str(cores + 1)], ["--workers", "1000000"]):
        assert prestart_workers(args) is None, args


def test_stored_text_is_the_workers_canonical_json(tmp_path):
    # the sweep stores the canonical JSON text a worker returns without serialising the
    # decoded value again: that text is a fixed point of canonical_json(json.loads(.)), so the
    # store holds exactly what re-serialising would have written (fibre rows: nested results,
    # floats, None for infinities)
    import json
    import sqlite3

    from kaleidospace.analysis.store import canonical_json

    items = [SweepItem("table.fibre", 7, "anti", c, {"starts": 2, "samples": 1})
             for c in (0.0, 0.9)]
    res = run_sweep(items, seed=3, workers=2, progress=False, store=tmp_path / "s.sqlite")
    assert res.computed == 2 and not res.errors
    with sqlite3.connect(tmp_path / "s.sqlite") as con:
        texts = [r[0] for r in con.execute("SELECT result FROM results")]
    assert len(texts) == 2
    for text in texts:
        assert canonical_json(json.loads(text)) == text
        assert json.loads(text) in res.results
