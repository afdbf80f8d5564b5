"""Sweeps: a list of task items -> their results, on a local process pool or a Dask cluster.

One abstraction serves the fibre-dimension tables and the conjecture verification. A sweep is a
list of :class:`SweepItem` (a task *kind* and its parameters N, orientation, c, params). The
modules that define task kinds register them at import (:func:`register_task`: a plain function
``f(item, seed) -> result``); this module names none of them. The registry records each
function's import path, which is how a worker process (a local one or a Dask worker on another
machine) finds it: by importing its module. Results travel as canonical JSON of the package's
serialiser (:func:`kaleidospace.results.to_jsonable`, with detail), so the caller reads them
back as typed values with :func:`kaleidospace.results.from_jsonable`.

Backends, all giving identical results:

* ``workers=1``: inline in the calling process (debugging, tests);
* default: 2 local processes, the calling one and a
  :class:`concurrent.futures.ProcessPoolExecutor` of ``workers - 1`` spawned workers
  (``spawn`` start method; BLAS/OpenMP pools limited to one thread per process while it
  computes, so that they do not oversubscribe the cores). The calling process takes the next
  item whenever it is free instead of only waiting for the pool: one process fewer imports
  the package (about 2 s of a core each);
* ``scheduler="tcp://host:8786"``: the same items submitted to an existing Dask distributed
  cluster (``dask.distributed.Client(address)``); its workers need kaleidospace installed.

Determinism: item ``i`` runs with the seed ``item_seed(seed, item)``, derived with
:class:`numpy.random.SeedSequence` from the master seed and a SHA-256 digest of the item's
canonical key (never Python's salted ``hash()``), so a result does not depend on the backend,
the number of workers, the order of completion or on whether it came from the store.
Results pass through canonical JSON in every backend, so a fresh result and a stored one are
equal values.

With a :class:`~kaleidospace.analysis.store.ResultStore`, items already stored are not
recomputed and each finished item is committed as soon as it arrives (resume after a kill).
A read-only store serves a sweep whose items are all stored; otherwise the sweep refuses
before computing anything.

Workers die with their parent: every local worker runs a watchdog thread that exits the worker
when its parent process is gone (SIGKILL included: the worker is re-parented, and
``os.getppid()`` changes), so no worker, and hence no multiprocessing resource tracker (which
exits when the last process holding its pipe is gone), outlives a killed sweep.

Examples
--------
>>> items = [SweepItem("diagnostic.sleep_square", params={"x": x}) for x in range(3)]
>>> res = run_sweep(items, seed=1, workers=1, progress=False)
>>> [r["square"] for r in res.results]
[0, 1, 4]
"""

from __future__ import annotations

import collections
import contextlib
import contextvars
import functools
import hashlib
import importlib
import json
import os
import socket
import sys
import time
import traceback
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..moduli.validation import check_positive_int, check_seed
from ..results import Result, Status, to_jsonable
from ..workers import (
    DEFAULT_WORKERS,
    PARENT_WATCH_INTERVAL,
    THREAD_ENV,
    limit_threads,
    pool_size,
    spawn_pool,
    watch_parent,
    worker_init,
)
from .store import ItemKey, ResultStore, StoreError, canonical_json

__all__ = ["SweepItem", "SweepResult", "run_sweep", "register_task", "task_target",
           "item_seed", "registered_kinds", "DEFAULT_WORKERS", "THREAD_ENV", "watch_parent",
           "worker_init", "PARENT_WATCH_INTERVAL", "shared_pool"]

#: kind -> 'module:function' of every registered task (filled by register_task)
_REGISTRY: dict[str, str] = {}


@dataclass(frozen=True)
class SweepItem:
    """One task of a sweep: its kind and parameters (all JSON-able).

    ``n``, ``orientation`` and ``c`` are separate fields because the store indexes them;
    everything else goes into ``params``.
    """

    kind: str
    n: int | None = None
    orientation: str | None = None
    c: float | None = None
    params: Mapping[str, Any] = field(default_factory=dict)

    def identity(self) -> str:
        """Canonical JSON of (kind, n, orientation, c, params): the seed-derivation input."""
        return canonical_json({"kind": self.kind, "n": self.n, "orientation": self.orientation,
                               "c": None if self.c is None else float(self.c),
                               "params": self.params})

    def store_key(self, seed: int) -> ItemKey:
        return ItemKey(self.kind, self.n, self.orientation,
                       None if self.c is None else float(self.c), dict(self.params), int(seed))

    @classmethod
    def from_data(cls, data: Mapping[str, Any]) -> SweepItem:
        """The item of its JSON form (:func:`kaleidospace.results.to_jsonable`)."""
        return cls(data["kind"], data.get("n"), data.get("orientation"), data.get("c"),
                   dict(data.get("params", {})))


def register_task(kind: str, target: str | Callable[[SweepItem, int], Any]) -> None:
    """Register the function computing items of ``kind``.

    ``target`` is ``"package.module:function"`` or a module-level function (its import path is
    recorded). The function is called as ``f(item, seed)`` with the item's derived seed and
    must return a value :func:`kaleidospace.results.to_jsonable` knows (a result, numpy data,
    plain containers). A module defining task kinds calls this at import.
    """
    if callable(target):
        target = f"{target.__module__}:{target.__qualname__}"
    if not isinstance(target, str) or ":" not in target:
        raise InvalidInputError(f"task target must be 'module:function', got {target!r}")
    _REGISTRY[str(kind)] = target


def registered_kinds() -> dict[str, str]:
    """{kind: 'module:function'} of every registered task kind."""
    return dict(_REGISTRY)


def task_target(kind: str) -> str:
    """The import path of the function of ``kind``; raises InvalidInputError if unknown."""
    try:
        return _REGISTRY[kind]
    except KeyError:
        raise InvalidInputError(f"unknown sweep task kind {kind!r}; known: "
                                f"{', '.join(sorted(_REGISTRY))}") from None


def item_seed(seed: int, item: SweepItem) -> int:
    """The seed of one item: SeedSequence(seed, spawn_key=SHA-256 words of its identity).

    >>> a = SweepItem("diagnostic.sleep_square", params={"x": 1})
    >>> item_seed(0, a) == item_seed(0, SweepItem("diagnostic.sleep_square", params={"x": 1}))
    True
    >>> item_seed(0, a) != item_seed(1, a)
    True
    """
    digest = hashlib.sha256(item.identity().encode()).digest()
    words = tuple(int.from_bytes(digest[i:i + 4], "little") for i in range(0, 16, 4))
    state = np.random.SeedSequence(int(seed), spawn_key=words).generate_state(2, np.uint32)
    return int((int(state[0]) << 31) ^ int(state[1]))


def _resolve(target: str) -> Callable[[SweepItem, int], Any]:
    module, _, name = target.partition(":")
    obj: Any = importlib.import_module(module)
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj


def execute_item(target: str, item: Mapping[str, Any], seed: int) -> dict:
    """Run one item in the current process; never raises (errors are returned).

    Returns ``{"result": <canonical JSON text> | None, "error": str | None, "elapsed": s,
    "host": name}``.
    """
    start = time.perf_counter()
    try:
        fn = _resolve(target)
        value = fn(SweepItem.from_data(item), int(seed))
        text, error = canonical_json(value), None
    except Exception as exc:  # noqa: BLE001 -- reported to the parent, never swallowed
        tb = traceback.format_exception(type(exc), exc, exc.__traceback__)
        text, error = None, f"{type(exc).__name__}: {exc}\n{''.join(tb[-3:])}"
    return {"result": text, "error": error, "elapsed": time.perf_counter() - start,
            "host": socket.gethostname()}


def _dask_execute(target: str, item: Mapping[str, Any], seed: int) -> dict:
    limit_threads()
    return execute_item(target, item, seed)


@dataclass
class SweepResult(Result):
    """Results of :func:`run_sweep`, in the order of the items (``seed`` the master seed;
    ``status`` partial when some item failed).

    ``results[i]`` is the decoded JSON result of ``items[i]`` (None if it failed: see
    ``errors``). ``computed`` / ``from_store`` count the items computed now / read from the
    store.
    """

    items: list[SweepItem]
    results: list[Any]
    seeds: list[int]
    errors: dict[int, str]
    computed: int
    from_store: int
    elapsed: float
    backend: str

    def pairs(self) -> list[tuple[SweepItem, Any]]:
        return list(zip(self.items, self.results, strict=True))


def _progress(total: int, desc: str, enabled: bool, unit: str = "item"):
    """A progress bar on stderr counting ``unit``s (tqdm shows the rate, e.g. rows/s)."""
    from tqdm.auto import tqdm
    return tqdm(total=total, desc=desc, file=sys.stderr, disable=not enabled or total == 0,
                leave=False, dynamic_ncols=True, unit=unit)


def run_sweep(items: Iterable[SweepItem], *, seed: int = 0, workers: int | None = None,
              scheduler: str | Any | None = None, store: ResultStore | str | None = None,
              progress: bool = True, desc: str = "sweep", recompute: bool = False,
              unit: str = "item") -> SweepResult:
    """Compute every item (or read it from the store) and return the results in order.

    Parameters
    ----------
    items : iterable of SweepItem
        Duplicates (same identity) are computed once.
    seed : int
        Master seed; item seeds are derived from it and the item (see :func:`item_seed`).
    workers : int or None
        Local processes computing items (default :data:`DEFAULT_WORKERS`, at most 2): this one
        and ``workers - 1`` spawned workers; 1 runs inline. Ignored when ``scheduler`` is
        given.
    scheduler : str, dask.distributed.Client or None
        Address of a Dask distributed scheduler (or a Client): run the items there.
    store : ResultStore, path or None
        Resumable store: stored items are reused, new ones committed one by one.
    progress : bool
        tqdm progress bar on stderr (labelled ``desc``, counting ``unit``s: it shows the rate,
        e.g. rows/s).
    recompute : bool
        Ignore stored results (they are overwritten).

    Returns
    -------
    SweepResult
    """
    items = list(items)
    for it in items:
        if not isinstance(it, SweepItem):
            raise InvalidInputError(f"sweep items must be SweepItem, got {type(it).__name__}")
    if workers is not None:
        workers = check_positive_int(workers, "workers", 1, 1024)
    targets = {it.kind: task_target(it.kind) for it in items}
    seed = check_seed(seed)
    own_store = isinstance(store, (str, os.PathLike))
    st: ResultStore | None = ResultStore(store) if own_store else store  # type: ignore[arg-type]
    start = time.perf_counter()
    try:
        col = _Collector(items, seed, st, recompute)
        jobs = col.jobs()
        if jobs and st is not None and st.readonly:
            raise StoreError(f"results store {str(st.path)!r} is read-only and {len(jobs)} of "
                             f"{len(items)} item(s) are not in it; pass a writable --store")
        bar = functools.partial(_progress, desc=desc, enabled=progress, unit=unit)
        if scheduler is not None:
            backend = _run_dask(scheduler, jobs, items, col.seeds, targets, col.accept, bar)
        else:
            backend = _run_local(DEFAULT_WORKERS if workers is None else int(workers), jobs,
                                 items, col.seeds, targets, col.accept, bar)
        return SweepResult(items, col.results, col.seeds, col.errors, computed=len(jobs),
                           from_store=col.from_store, elapsed=time.perf_counter() - start,
                           backend=backend, seed=seed,
                           status=Status.PARTIAL if col.errors else Status.SUCCESS,
                           message=f"{len(col.errors)} item(s) failed" if col.errors else "",
                           method="run_sweep")
    finally:
        if own_store and st is not None:
            st.close()


class _Collector:
    """The results of a sweep by position: stored ones read up front, each finished item
    committed to the store the moment it arrives; duplicates (same identity) computed once."""

    def __init__(self, items: list[SweepItem], seed: int, store: ResultStore | None,
                 recompute: bool):
        self.seeds = [item_seed(seed, it) for it in items]
        self.keys = [it.store_key(seed) for it in items]
        self.store = store
        self.results: list[Any] = [None] * len(items)
        self.errors: dict[int, str] = {}
        found = store.get_many(self.keys) if store is not None and not recompute else {}
        # unique pending identities -> positions in items
        self.pending: dict[str, list[int]] = {}
        for i, k in enumerate(self.keys):
            if k.text in found:
                self.results[i] = found[k.text]
            else:
                self.pending.setdefault(k.text, []).append(i)
        self.from_store = len(items) - sum(len(v) for v in self.pending.values())

    def jobs(self) -> list[tuple[int, list[int]]]:
        """(first position, all positions) of every identity to compute."""
        return [(positions[0], positions) for positions in self.pending.values()]

    def accept(self, first: int, out: dict) -> None:
        positions = self.pending[self.keys[first].text]
        if out["error"] is not None:
            for p in positions:
                self.errors[p] = out["error"]
            return
        value = json.loads(out["result"])
        if self.store is not None:   # the worker's canonical text, not serialised again
            self.store.put(self.keys[first], value, item_seed=self.seeds[first],
                           elapsed=out["elapsed"], text=out["result"])
        for p in positions:
            self.results[p] = value


def _run_local(n_workers: int, jobs: Sequence[tuple[int, list[int]]], items: list[SweepItem],
               seeds: list[int], targets: dict[str, str], accept: Callable,
               progress_bar: Callable) -> str:
    """Run the jobs inline (one worker) or on this process and a local pool of
    ``n_workers - 1`` workers; returns the backend.
    ``progress_bar(total)``: the progress bar (:func:`_progress` with the sweep's labels)."""
    n_workers = min(n_workers, max(len(jobs), 1))
    if n_workers > 1:
        _run_pool(n_workers, jobs, items, seeds, targets, accept, progress_bar)
        return f"processes:{n_workers}"
    with progress_bar(len(jobs)) as bar:
        for first, _ in jobs:
            accept(first, execute_item(targets[items[first].kind], to_jsonable(items[first]),
                                       seeds[first]))
            bar.update(1)
    return "inline"


#: the pool of the innermost :func:`shared_pool` block (None outside one)
_SHARED_POOL: contextvars.ContextVar = contextvars.ContextVar("kaleidospace_shared_pool",
                                                              default=None)


@contextlib.contextmanager
def shared_pool(workers: int | None = None, scheduler: str | Any | None = None):
    """Run the local sweeps of the enclosed block on one process pool (e.g. the extremes and
    then the fibres of a table): the workers are spawned, and import the package, once instead
    of once per sweep. ``workers`` and ``scheduler`` as in :func:`run_sweep` (default
    :data:`DEFAULT_WORKERS`); with one worker or a Dask scheduler nothing is started (the
    sweeps run inline or on the scheduler). Results do not depend on it."""
    n = DEFAULT_WORKERS if workers is None else check_positive_int(workers, "workers", 1, 1024)
    if n <= 1 or scheduler is not None:
        yield None
        return
    with spawn_pool(pool_size(n)) as pool:
        token = _SHARED_POOL.set((n, pool))
        try:
            yield pool
        finally:
            _SHARED_POOL.reset(token)


def _run_pool(n_workers: int, jobs: Sequence[tuple[int, list[int]]], items: list[SweepItem],
              seeds: list[int], targets: dict[str, str], accept: Callable,
              progress_bar: Callable) -> None:
    shared = _SHARED_POOL.get()
    with contextlib.ExitStack() as stack:
        if shared is not None and shared[0] >= n_workers:
            size, pool = pool_size(shared[0]), shared[1]
        else:
            size = pool_size(n_workers)
            pool = stack.enter_context(spawn_pool(size))
        _run_on(pool, size, jobs, items, seeds, targets, accept, progress_bar)


def _run_on(pool, size: int, jobs: Sequence[tuple[int, list[int]]], items: list[SweepItem],
            seeds: list[int], targets: dict[str, str], accept: Callable,
            progress_bar: Callable) -> None:
    """Run the jobs, in their order, on ``pool`` (``size`` workers) and in this process, and
    accept the results as they come, in this thread (the store's connection belongs to it).

    Each worker has one job at a time: a finished job submits the next one from its
    done-callback (in the pool's management thread), so the workers do not wait while this
    process computes a job of its own (on one BLAS thread, as the workers do). A failure to
    submit (a broken pool) is raised here.
    """
    import queue
    import threading

    from ..homotopy.linalg import single_blas_thread

    todo = collections.deque(first for first, _ in jobs)
    finished: queue.SimpleQueue = queue.SimpleQueue()   # futures, or an exception to raise
    lock = threading.Lock()
    futures: dict[Any, int] = {}
    stopped = threading.Event()

    def work(first: int) -> tuple:
        return targets[items[first].kind], to_jsonable(items[first]), seeds[first]

    def next_job() -> int | None:
        with lock:
            return todo.popleft() if todo and not stopped.is_set() else None

    def submit_next() -> None:
        first = next_job()
        if first is None:
            return
        try:
            fut = pool.submit(execute_item, *work(first))
        except BaseException as exc:  # noqa: BLE001 -- raised in the accepting thread
            finished.put(exc)
            return
        with lock:
            futures[fut] = first
        fut.add_done_callback(on_done)

    def on_done(fut: Any) -> None:
        finished.put(fut)
        submit_next()

    accepted = 0

    def take(fut: Any) -> None:
        nonlocal accepted
        if isinstance(fut, BaseException):
            raise fut
        accept(futures[fut], fut.result())
        bar.update(1)
        accepted += 1

    with progress_bar(len(jobs)) as bar:
        try:
            for _ in range(size):
                submit_next()
            while (first := next_job()) is not None:
                with single_blas_thread():
                    out = execute_item(*work(first))
                accept(first, out)
                bar.update(1)
                accepted += 1
                while not finished.empty():
                    take(finished.get())
            while accepted < len(jobs):
                take(finished.get())
        except BaseException:
            stopped.set()
            with lock:
                submitted = list(futures)
            for fut in submitted:
                fut.cancel()
            raise


#: seconds to wait for a Dask scheduler to answer before giving up with one line
SCHEDULER_TIMEOUT = 15


def _run_dask(scheduler: Any, jobs: Sequence[tuple[int, list[int]]], items: list[SweepItem],
              seeds: list[int], targets: dict[str, str], accept: Callable,
              progress_bar: Callable) -> str:
    try:
        from dask.distributed import Client, as_completed
    except ImportError:  # pragma: no cover - dask[distributed] is a dependency
        raise InvalidInputError("--scheduler needs dask[distributed] installed") from None
    own = not isinstance(scheduler, Client)
    if not jobs and own:
        return f"dask:{scheduler} (nothing to compute)"
    if own:
        try:
            client = Client(scheduler, set_as_default=False, timeout=SCHEDULER_TIMEOUT)
        except (OSError, ValueError, TypeError, TimeoutError) as exc:
            raise InvalidInputError(f"--scheduler {scheduler!r}: cannot connect to a Dask "
                                    f"scheduler there: {str(exc).splitlines()[0][:200]}"
                                    ) from None
    else:
        client = scheduler
    try:
        futures: dict[str, int] = {}
        submitted = []
        for first, _ in jobs:
            digest = hashlib.sha256(
                f"{items[first].identity()}|{seeds[first]}".encode()).hexdigest()[:24]
            fut = client.submit(_dask_execute, targets[items[first].kind],
                                to_jsonable(items[first]), seeds[first],
                                key=f"kaleidospace-{items[first].kind}-{digest}", pure=False)
            futures[fut.key] = first
            submitted.append(fut)
        with progress_bar(len(jobs)) as bar, client.as_current():
            for fut in as_completed(submitted):
                accept(futures[fut.key], fut.result())
                bar.update(1)
        return f"dask:{client.scheduler.address}"
    finally:
        if own:
            client.close()


# ---------------------------------------------------------------------------- diagnostic
#: environment variable naming a file to which :func:`diagnostic_sleep_square` appends its key
DIAGNOSTIC_LOG_ENV = "KALEIDOSPACE_DIAGNOSTIC_LOG"


def diagnostic_sleep_square(item: SweepItem, seed: int) -> dict:
    """Task kind ``diagnostic.sleep_square``: sleep ``params['sleep']`` s, return x^2.

    A check of the sweep machinery (resume, backends, seeding): it also returns one uniform
    draw from the item's generator, and appends ``x`` to the file named by
    ``$KALEIDOSPACE_DIAGNOSTIC_LOG`` (if set) so that tests can count the calls.
    """
    x = int(item.params.get("x", 0))
    time.sleep(float(item.params.get("sleep", 0.0)))
    draw = float(np.random.default_rng(seed).random())
    log = os.environ.get(DIAGNOSTIC_LOG_ENV)
    if log:
        with open(log, "a") as fh:
            fh.write(f"{x}\n")
            fh.flush()
            os.fsync(fh.fileno())
    return {"x": x, "square": x * x, "draw": draw, "seed": seed}


register_task("diagnostic.sleep_square", diagnostic_sleep_square)
