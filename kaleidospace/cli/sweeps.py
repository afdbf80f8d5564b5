"""``kaleidospace table`` and ``kaleidospace verify``: the sweeps, locally or on a Dask cluster.

Both run through :func:`kaleidospace.analysis.sweep.run_sweep` with a resumable results store
(default ``OUT/results.sqlite``): rerunning the same command after an interruption computes
only the items that are missing.

Before anything is computed the output folder is created (or a one-line error says why it
cannot be), the store is opened and checked, and the size of the sweep is compared with
``--max-items``. A sweep in which items failed still writes its files, then exits with code 1
and one line saying how many items failed and which file holds the details.
"""

from __future__ import annotations

import importlib
import threading
from pathlib import Path

import click

from ..analysis.store import ResultStore
from ..analysis.tables import MAX_C_GRID, MAX_ITEMS, check_table_size, fibre_dimension_table
from ..analysis.verify import check_verify_size, verify
from ..errors import InvalidInputError
from ..fileio import prepare_output_dir
from .common import SEED, Count, SchedulerAddress, emit, fail, parse_n_range

_SCHEDULER = click.option("--scheduler", type=SchedulerAddress(), default=None, metavar="ADDRESS",
                          help="Dask distributed scheduler address (e.g. tcp://host:8786); "
                               "default: a local process pool.")
_WORKERS = click.option("--workers", type=Count(1, 1024), default=None, metavar="K",
                        help="Local processes computing items: this one and K - 1 spawned "
                             "workers (default 2; 1 runs inline).")
_STORE = click.option("--store", "store_path", default=None, metavar="FILE",
                      help="Results store (SQLite); default OUT/results.sqlite.")
_PROGRESS = click.option("--progress/--no-progress", default=True, show_default=True,
                         help="Progress bars on stderr.")
_JSON = click.option("--json", "as_json", is_flag=True, help="Print a JSON summary.")
_MAX_ITEMS = click.option("--max-items", type=Count(1), default=MAX_ITEMS, show_default=True,
                          help="Refuse a sweep of more items than this (raise it for a bigger "
                               "run).")


def _sweep_options(command):
    """The options every sweep command shares: backend, store, seed, progress, JSON, size."""
    for option in (_MAX_ITEMS, _JSON, _PROGRESS, SEED, _STORE, _WORKERS, _SCHEDULER):
        command = option(command)
    return command


def _prepare(out: str, store_path: str | None) -> tuple[Path, ResultStore]:
    """The output folder (created and checked) and the opened, checked results store, before
    anything is computed."""
    folder = prepare_output_dir(out)
    path = Path(store_path) if store_path else folder / "results.sqlite"
    if store_path:
        if str(store_path).strip() == "":
            raise InvalidInputError("--store must name a file, got ''")
        if not path.exists():
            prepare_output_dir(path.parent if str(path.parent) else ".", name="--store")
    return folder, ResultStore(path)


#: the report writers' module (matplotlib and the figures: about 1 s to import), imported in
#: a background thread while the sweep runs instead of before it: the worker already has its
#: first item then, and the import shares this process with this process's own items (before
#: the sweep it delayed the first submission; after it, the worker would wait idle)
REPORT_MODULE = "kaleidospace.viz.report"


def _import_in_background(name: str) -> threading.Thread:
    """Start importing module ``name`` in a daemon thread; join it before using the module (an
    import error is then raised by the import in the calling thread)."""
    thread = threading.Thread(target=_try_import, args=(name,), daemon=True,
                              name=f"import {name}")
    thread.start()
    return thread


def _try_import(name: str) -> None:
    try:
        importlib.import_module(name)
    except Exception:   # noqa: BLE001 -- raised again by the caller's own import
        pass


def _per_second(count: int, seconds: float) -> float:
    """count / seconds to 3 significant digits (0 when nothing was timed)."""
    return float(f"{count / seconds:.3g}") if seconds > 0 else 0.0


def _failed_items(kind: str, failed: int, total: int, details: str) -> None:
    if failed:
        fail(f"{kind}: {failed} of {total} item(s) failed; details in {details}")


@click.command("table")
@click.option("--n", "n_range", default="6:12", show_default=True,
              help="N range, e.g. 6:12 or 6:20:2.")
@click.option("--c-grid", "c_grid", type=Count(2, MAX_C_GRID), default=21, show_default=True,
              help="Number of equally spaced c values in [-1, 1].")
@click.option("--orientation", "-o", type=click.Choice(["both", "anti", "oriented"]),
              default="both", show_default=True)
@click.option("--starts", type=Count(1, 100_000), default=6, show_default=True,
              help="Random starts per (N, orientation, c).")
@click.option("--samples", type=Count(1, 100_000), default=2, show_default=True,
              help="Points per fibre at which the dimensions are computed.")
@click.option("--no-extremes", is_flag=True, help="Do not add the rows at +-c*_N.")
@click.option("--critical-starts", "critical_starts", type=Count(0, 100_000), default=None,
              help="Search the critical circles of c per (N, orientation) with K random starts "
                   "(plus the extreme and torus-curve starts); mark every row with its critical "
                   "interval and add rows at the critical values.")
@click.option("--out", required=True, type=str,
              help="Output folder (table.csv, table.json, table.md, dimension.png).")
@_sweep_options
def table_command(n_range: str, c_grid: int, orientation: str, starts: int, samples: int,
                  no_extremes: bool, critical_starts: int | None, out: str,
                  scheduler: str | None, workers: int | None, store_path: str | None, seed: int,
                  progress: bool, as_json: bool, max_items: int) -> None:
    """Fibre-dimension table: nonempty? and the three local dimensions, per (N, orientation, c)."""
    ns = parse_n_range(n_range)
    orients = ["anti", "oriented"] if orientation == "both" else [orientation]
    size = check_table_size(ns, orients, c_grid, not no_extremes, max_items)
    folder, store = _prepare(out, store_path)
    if progress and not as_json:
        click.echo(f"kaleidospace: table: up to {size} items, store {store.path} "
                   f"({len(store)} stored results)", err=True)
    report = _import_in_background(REPORT_MODULE)
    with store:
        table = fibre_dimension_table(ns, c_grid=c_grid, orientations=orients, seed=seed,
                                      starts=starts, samples=samples,
                                      include_extremes=not no_extremes,
                                      critical_starts=critical_starts, workers=workers,
                                      scheduler=scheduler, store=store, progress=progress,
                                      max_items=max_items)
    report.join()
    from ..viz.report import write_table

    paths = write_table(table, folder)
    nonempty = sum(bool(r.nonempty) for r in table.rows)
    rate = _per_second(len(table.rows), table.elapsed)
    summary = {"rows": len(table.rows), "nonempty": nonempty, "backend": table.backend,
               "elapsed": round(table.elapsed, 2), "rows_per_second": rate, "seed": seed,
               "status": table.status, "notes": table.notes, "files": paths,
               "store": str(store.path), "failed": table.failed}
    lines = [f"{len(table.rows)} rows ({nonempty} with real points) in {summary['elapsed']} s "
             f"({rate} rows/s) on {table.backend}; seed {seed}"]
    lines += [f"note: {note}" for note in table.notes]
    lines += [f"{kind}: {path}" for kind, path in paths.items()]
    emit(summary, as_json, None if as_json else "\n".join(lines))
    _failed_items("table", table.failed, len(table.rows) + len(table.notes),
                  f"{paths['json']} (errors) and {paths['csv']}")


@click.command("verify")
@click.option("--n", "n_range", default="6:20", show_default=True,
              help="N range (>= 6), e.g. 6:50.")
@click.option("--out", required=True, type=str,
              help="Output folder (report.md, report.json, figures).")
@click.option("--quick", is_flag=True,
              help="Skip circle tracing and flows (those claims read 'not computed').")
@click.option("--small-n-starts", type=Count(1, 1_000_000), default=40, show_default=True,
              help="Random starts per (N, orientation) for the N <= 5 check.")
@click.option("--certify", "certify", is_flag=True,
              help="Add a 'certified' column: which verdicts are proved by ball arithmetic.")
@click.option("--certify-digits", type=Count(1, 1000), default=30, show_default=True,
              help="Digits of the certified enclosures of c*_N (with --certify).")
@_sweep_options
def verify_command(n_range: str, out: str, quick: bool, small_n_starts: int, certify: bool,
                   certify_digits: int, scheduler: str | None, workers: int | None,
                   store_path: str | None, seed: int, progress: bool, as_json: bool,
                   max_items: int) -> None:
    """Check every numerical claim of sec:final (and its Conjecture) for a range of N."""
    ns = parse_n_range(n_range, minimum=6)
    check_verify_size(ns, max_items=max_items)
    folder, store = _prepare(out, store_path)
    if progress and not as_json:
        click.echo(f"kaleidospace: verify: N = {ns[0]}..{ns[-1]}, store {store.path} "
                   f"({len(store)} stored results)", err=True)
    report = _import_in_background(REPORT_MODULE)
    with store:
        rep = verify(ns, seed=seed, workers=workers, scheduler=scheduler, store=store,
                     progress=progress, quick=quick, small_n_starts=small_n_starts,
                     max_items=max_items)
    cert = None
    if certify:
        from ..certify.report import certify_report  # python-flint: only with --certify
        cert = certify_report(rep, digits=certify_digits, seed=seed)
    report.join()
    from ..viz.report import write_verification_report

    paths = write_verification_report(rep, folder, cert)
    computed = int(rep.params.get("items_computed", 0))
    summary = {"summary": rep.summary, "status": rep.status, "files": paths,
               "elapsed": rep.elapsed, "backend": rep.backend, "seed": seed,
               "verdicts": len(rep.verdicts),
               "verdicts_per_second": _per_second(len(rep.verdicts), rep.elapsed),
               "items_computed": computed,
               "items_per_second": _per_second(computed, rep.elapsed)}
    if cert is not None:
        summary["certified"] = {level: sum(c.level == level for c in cert.cells)
                                for level in ("proved", "proved locally", "evidenced")}
    lines = [f"verified N = {ns[0]}..{ns[-1]} in {rep.elapsed:.1f} s on {rep.backend} "
             f"({len(rep.verdicts)} verdicts, {summary['verdicts_per_second']}/s; {computed} "
             f"items computed, {summary['items_per_second']}/s); seed {seed}"]
    for claim, cnt in rep.summary.items():
        lines.append(f"  {claim}: " + ", ".join(f"{k}: {v}" for k, v in cnt.items() if v))
    lines += [f"{kind}: {path}" for kind, path in paths.items()]
    emit(summary, as_json, None if as_json else "\n".join(lines))
    errors = rep.params.get("item_errors", {})
    _failed_items("verify", len(errors), rep.params.get("items_computed", 0)
                  + rep.params.get("items_from_store", 0),
                  f"{paths['json']} (params.item_errors)")


COMMANDS = (table_command, verify_command)
