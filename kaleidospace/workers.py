"""The local worker processes of the sweeps: one BLAS thread each, a parent watchdog, and a
pool that can be started before the caller has finished importing.

This module imports nothing heavy (no numpy), so the command line can start the pool of a
sweep command first and import the computation while the workers import it too: a spawned
worker spends about 2 s importing the package, which used to follow the 3-4 s the main process
spends importing ``kaleidospace.cli.sweeps`` (the analysis, the store and matplotlib) instead of
overlapping it.

* :func:`spawn_pool` is the one home of the local pool (used by
  :func:`kaleidospace.analysis.sweep.run_sweep` and :func:`~kaleidospace.analysis.sweep.
  shared_pool`): ``spawn`` start method, the thread limits in the environment the workers
  inherit before they import numpy, :func:`worker_init` as the initializer. It takes over a
  pool started by :func:`prestart_pool` with the same number of workers, else starts one.
* :func:`prestart_pool` starts a pool of ``n`` workers that import ``modules`` at once;
  :func:`discard_prestarted` ends one nobody took over (the command failed before its sweep),
  without waiting for its imports. Results never depend on which pool ran them.

Examples
--------
>>> with spawn_pool(1) as pool:
...     pool.submit(abs, -3).result()
3
"""

from __future__ import annotations

import contextlib
import importlib
import os
import threading
import time
from collections.abc import Iterator, Sequence
from typing import Any

__all__ = ["THREAD_ENV", "DEFAULT_WORKERS", "PARENT_WATCH_INTERVAL", "limit_threads",
           "watch_parent", "worker_init", "spawn_pool", "prestart_pool", "prestarted",
           "discard_prestarted", "pool_size"]

#: environment variables set to "1" in every worker before numpy is imported there
THREAD_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS",
              "NUMEXPR_NUM_THREADS", "VECLIB_MAXIMUM_THREADS")
#: default size of the local pool (the reference machine has 2 cores)
DEFAULT_WORKERS = max(1, min(2, os.cpu_count() or 1))
#: seconds between two checks of a worker's watchdog that its parent is alive
PARENT_WATCH_INTERVAL = 0.5

_THREADS_LIMITED = False
#: (number of workers, pool) started by prestart_pool and not yet taken over, or None
_PRESTARTED: tuple[int, Any] | None = None
_PRESTART_LOCK = threading.Lock()


def pool_size(workers: int) -> int:
    """The spawned workers of a local sweep on ``workers`` processes: ``workers - 1``, since the
    calling process computes items too (it would otherwise only wait for the pool)."""
    return max(int(workers) - 1, 0)


def limit_threads() -> None:
    """Limit BLAS/OpenMP to one thread in this process (env vars; threadpoolctl if present)."""
    global _THREADS_LIMITED
    for var in THREAD_ENV:
        os.environ[var] = "1"
    if _THREADS_LIMITED:
        return
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        pass
    else:
        threadpool_limits(1)
    _THREADS_LIMITED = True


def watch_parent(parent_pid: int, interval: float = PARENT_WATCH_INTERVAL) -> None:
    """Start a daemon thread that ends this process (``os._exit``) once ``parent_pid`` is no
    longer its parent: the parent died (even by SIGKILL) and the process was re-parented."""
    def watch() -> None:
        while True:
            if os.getppid() != parent_pid:
                os._exit(70)
            time.sleep(interval)

    threading.Thread(target=watch, name="kaleidospace-parent-watch", daemon=True).start()


def worker_init(parent_pid: int, modules: Sequence[str] = ()) -> None:
    """Initializer of the local pool's workers: one BLAS thread, the parent watchdog, then the
    ``modules`` imported (those the tasks will need, so that they load before the first task)."""
    limit_threads()
    watch_parent(parent_pid)
    for name in modules:
        importlib.import_module(name)


@contextlib.contextmanager
def _thread_env() -> Iterator[None]:
    """THREAD_ENV set to "1" in this process's environment while workers are started (they
    inherit it before they import numpy), restored afterwards."""
    saved = {v: os.environ.get(v) for v in THREAD_ENV}
    for v in THREAD_ENV:
        os.environ[v] = "1"
    try:
        yield
    finally:
        for v, old in saved.items():
            if old is None:
                os.environ.pop(v, None)
            else:
                os.environ[v] = old


def _new_pool(n_workers: int, modules: Sequence[str]):
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    return ProcessPoolExecutor(max_workers=n_workers, mp_context=mp.get_context("spawn"),
                               initializer=worker_init,
                               initargs=(os.getpid(), tuple(modules)))


def _take(n_workers: int):
    """The prestarted pool when it has ``n_workers`` workers and none of them died (it is then
    no longer prestarted), else None (a prestarted pool that is not taken is ended)."""
    global _PRESTARTED
    with _PRESTART_LOCK:
        held, _PRESTARTED = _PRESTARTED, None
    if held is None:
        return None
    if held[0] == n_workers and not getattr(held[1], "_broken", False):
        return held[1]
    _end(held[1])          # another size, or a worker died while it started: a new pool
    return None


@contextlib.contextmanager
def spawn_pool(n_workers: int, modules: Sequence[str] = ()) -> Iterator[Any]:
    """A local process pool of ``n_workers`` spawned workers with one BLAS thread each
    (:func:`worker_init`; its workers import ``modules`` first): the prestarted pool when it
    has that size, else a new one. Shut down (waiting for its tasks) when the block ends."""
    pool = _take(n_workers)
    if pool is None:
        with _thread_env():
            pool = _new_pool(n_workers, modules)
            # the workers are started by the first submissions (in the calling thread, while
            # the environment above holds), not lazily later
            with pool:
                yield pool
        return
    with pool:
        yield pool


def prestart_pool(n_workers: int, modules: Sequence[str] = ()) -> None:
    """Start a pool of ``n_workers`` workers now (they import ``modules`` right away) for the
    next :func:`spawn_pool` of that size to take over; one already prestarted is discarded.
    Nothing is started for ``n_workers < 1``."""
    global _PRESTARTED
    discard_prestarted()
    if n_workers < 1:
        return
    with _thread_env():
        pool = _new_pool(n_workers, modules)
        # one no-op per worker: ProcessPoolExecutor starts a process per submission (while
        # none is idle), so all n start here, in this environment
        for _ in range(n_workers):
            pool.submit(int)
    with _PRESTART_LOCK:
        _PRESTARTED = (n_workers, pool)


def prestarted():
    """The prestarted pool nobody has taken over yet, or None."""
    held = _PRESTARTED
    return None if held is None else held[1]


def _end(pool) -> None:
    """Stop a pool without waiting for its workers' imports: terminate them, then shut down."""
    for proc in list(getattr(pool, "_processes", {}).values()):
        with contextlib.suppress(Exception):
            proc.terminate()
    pool.shutdown(wait=True, cancel_futures=True)


def discard_prestarted() -> None:
    """End the prestarted pool if nobody took it over (e.g. the command failed before its
    sweep); a no-op otherwise."""
    global _PRESTARTED
    with _PRESTART_LOCK:
        held, _PRESTARTED = _PRESTARTED, None
    if held is not None:
        _end(held[1])
