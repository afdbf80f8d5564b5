r"""Fibre-dimension tables: for each N, orientation and c, is pi_c^{-1}(c) empty, and its dimension.

For N in a range, both orientations and a grid of c in [-1, 1] (plus the extreme values
:math:`\pm c^*_N` and points just inside and outside them), one sweep item per
(N, orientation, c) (:func:`kaleidospace.analysis.tables.tasks.fibre_task`) answers:

* **nonempty?** Evidence, not proof: the sampler's points from seeded random starts, from
  random points of M_N continued in c to the target, and from the extreme configuration for the
  rows at :math:`\pm c^*_N`. The row states how many starts reached a real point of the fibre,
  and the best residual; "no real point found from K starts" is what an empty fibre looks like
  here.
* **dimension** at the points found, the three kinds of DESIGN.md kept apart, labelled
  ``zariski`` (tangent dimension from the Jacobian's singular values, with the gap),
  ``complex`` (numerical local dimension of the complex fibre) and ``real`` (real local
  dimension of the real fibre), all computed by :mod:`kaleidospace.homotopy.dimension`.
  Dimensions are modulo O(3) (generic value N-6, the paper's DOF count after eq:DH).
* **degenerate strata** are separated and reported, never averaged in: the curve is undefined
  (:math:`b_{n+1} = \pm b_n`), the curve folds back (:math:`b_{n+1} = b_{n-1}`), planar, or
  the rank decision is unclear (small singular-value gap).

Rendering (CSV, JSON, Markdown, the plot over (N, c)) is :func:`kaleidospace.viz.report.
write_table`.

Examples
--------
>>> t = fibre_dimension_table([5], c_grid=[0.0], orientations=["anti"], workers=1,
...                           progress=False, include_extremes=False, starts=2, samples=1)
>>> t.rows[0].nonempty
False
"""

from __future__ import annotations

import dataclasses
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...errors import InvalidInputError
from ...homotopy.extreme import ExtremeResult
from ...moduli.validation import (
    check_c,
    check_n,
    check_orientation,
    check_positive_float,
    check_positive_int,
    check_seed,
)
from ...results import Result, Status, StatusCode
from ..store import ResultStore
from ..sweep import SweepItem, run_sweep, shared_pool
from .critical import (
    CriticalValue,
    CriticalValuesResult,
    critical_values_by_key,
    critical_values_item,
    mark_interval,
    read_critical_values,
)
from .tasks import FEASIBILITY_TOL, FibreRowResult, extreme_item, read_extreme, read_fibre_row

__all__ = ["DIMENSION_KINDS", "BOUNDARY_OFFSET", "CellStatus", "TableRow", "FibreTable",
           "summarise_row", "fibre_dimension_table", "c_values", "MAX_ITEMS", "MAX_C_GRID",
           "first_line", "check_table_size"]

#: the three kinds of local dimension (DESIGN.md), in this order in every table
DIMENSION_KINDS = ("zariski", "complex", "real")
#: the points just inside / outside +-c*_N are c*_N -+ this
BOUNDARY_OFFSET = 1e-3
#: default limit of the number of sweep items of one table (``max_items``, ``--max-items``)
MAX_ITEMS = 100_000
#: most points of an equally spaced c grid
MAX_C_GRID = 10_000_000
#: rows added next to each extreme (c*, its inside and outside neighbours; twice for even N)
_EXTREME_ROWS = 6


def first_line(error: str | None) -> str:
    """The first line of an item's error (its traceback stays in the table's ``errors``)."""
    return "" if not error else error.strip().splitlines()[0]


class CellStatus(StatusCode):
    """How a dimension cell of a row was decided (``computed`` is the success)."""

    COMPUTED = "computed"
    EMPTY = "empty (no point found)"
    ONLY_DEGENERATE = "only degenerate points"
    UNDETERMINED = "undetermined"
    DISAGREE = "samples disagree"
    FAILED = "failed"

    @classmethod
    def success_values(cls) -> frozenset[str]:
        return frozenset({"computed"})


@dataclass(frozen=True)
class TableRow:
    """One row of the table: (N, orientation, c), its ``label`` (``grid``, ``c_star``,
    ``critical ...``), the evidence of nonemptiness and the three dimensions (an int, a
    ``mixed ...`` text when the samples disagree, or None) with the status of each cell;
    ``critical_interval`` [lo, hi] the consecutive critical values of c around c ([c, c] at a
    critical value; None when the table knows no critical values, see
    :mod:`kaleidospace.analysis.tables.critical`)."""

    n: int
    orientation: str
    c: float
    label: str
    expected_generic: int
    nonempty: bool | None
    starts: int
    reached: int
    best_residual: float
    generic_samples: int
    degenerate_samples: int
    degenerate_strata: list[str]
    zariski: int | str | None
    complex: int | str | None
    real: int | str | None
    zariski_status: CellStatus
    complex_status: CellStatus
    real_status: CellStatus
    item_seed: int | None = None
    critical_interval: list[float] | None = None

    def cell(self, kind: str) -> int | str | None:
        return getattr(self, kind)


def _kind_value(dims, kind: str) -> int | None:
    return {"zariski": dims.zariski_dim, "complex": dims.complex_dim,
            "real": dims.real_dim}[kind]


def _cell(row: FibreRowResult, kind: str) -> tuple[int | str | None, CellStatus]:
    """The value and status of one dimension cell from the generic points of a row."""
    if not row.nonempty:
        return None, CellStatus.EMPTY
    generic = [s for s in row.samples if s.stratum is None]
    if not generic:
        return None, CellStatus.ONLY_DEGENERATE
    if any(s.dimensions is None for s in generic):
        return None, CellStatus.FAILED
    values = [_kind_value(s.dimensions, kind) for s in generic]
    if len(set(values)) == 1:
        return (None, CellStatus.UNDETERMINED) if values[0] is None else \
            (int(values[0]), CellStatus.COMPUTED)
    cnt = Counter(values)
    return ("mixed " + ",".join(f"{v}x{m}" for v, m in sorted(cnt.items(),
                                                               key=lambda t: str(t[0]))),
            CellStatus.DISAGREE)


def summarise_row(n: int, orientation: str, c: float, label: str, row: FibreRowResult | None,
                  error: str | None) -> TableRow:
    """The :class:`TableRow` of one fibre item (``row`` None: the item failed with ``error``)."""
    if row is None:
        return TableRow(n, orientation, c, label, n - 6, None, 0, 0, float("nan"), 0, 0,
                        [f"failed: {first_line(error)}"], None, None, None, CellStatus.FAILED,
                        CellStatus.FAILED, CellStatus.FAILED)
    generic = [s for s in row.samples if s.stratum is None]
    degenerate = [s for s in row.samples if s.stratum is not None]
    cells = {k: _cell(row, k) for k in DIMENSION_KINDS}
    return TableRow(n, orientation, c, label, n - 6, bool(row.nonempty), row.sample.starts,
                    row.sample.successes, row.best_residual, len(generic), len(degenerate),
                    sorted({s.stratum for s in degenerate}), cells["zariski"][0],
                    cells["complex"][0], cells["real"][0], cells["zariski"][1],
                    cells["complex"][1], cells["real"][1], row.seed)


@dataclass
class FibreTable(Result):
    """The fibre-dimension table: one row per (N, orientation, c); see the module docstring.

    ``extremes`` maps ``"N:orientation"`` to the extreme value used for the rows at
    :math:`\\pm c^*_N`; ``critical_values`` maps it to the critical values the rows are
    marked by (:mod:`kaleidospace.analysis.tables.critical`; empty when not searched);
    ``status`` partial when some item failed (its row says so), failed when every item failed;
    ``failed`` counts the failed items and ``errors`` holds their full error texts
    (``"N:orientation:c"`` -> text; a row keeps only the first line).
    """

    rows: list[TableRow]
    extremes: dict[str, ExtremeResult]
    params: dict
    backend: str
    elapsed: float
    notes: list[str] = field(default_factory=list)
    failed: int = 0
    errors: dict[str, str] = field(default_factory=dict)
    critical_values: dict[str, list[CriticalValue]] = field(default_factory=dict)

    derived = ("dimension_kinds", "dimension_convention")

    @property
    def dimension_kinds(self) -> list[str]:
        return list(DIMENSION_KINDS)

    @property
    def dimension_convention(self) -> str:
        return "modulo O(3); generic fibre N-6"

    def row(self, n: int, orientation: str, c: float) -> TableRow:
        for r in self.rows:
            if r.n == n and r.orientation == orientation and abs(r.c - c) < 1e-15:
                return r
        raise KeyError((n, orientation, c))


def _has_extreme(n: int, orientation: str) -> bool:
    return n >= 6 and (orientation == "anti" or n % 2 == 1)


def c_values(grid: int | Sequence[float]) -> list[float]:
    """``grid`` points equally spaced in [-1, 1] (an int >= 2) or the given values, checked."""
    if isinstance(grid, (int, np.integer)) and not isinstance(grid, bool):
        grid = check_positive_int(grid, "c_grid", 2, MAX_C_GRID)
        return [float(round(v, 15)) for v in np.linspace(-1.0, 1.0, int(grid))]
    if isinstance(grid, (str, bytes)) or not hasattr(grid, "__iter__"):
        raise InvalidInputError(f"c_grid must be a number of points or a list of c values, got "
                                f"{grid!r}")
    values = [check_c(v, "c_grid value") for v in grid]
    if not values:
        raise InvalidInputError("c_grid must hold at least one value of c")
    return values


def _grid_size(grid: int | Sequence[float]) -> int:
    if isinstance(grid, (int, np.integer)) and not isinstance(grid, bool):
        return check_positive_int(grid, "c_grid", 2, MAX_C_GRID)
    return len(grid) if hasattr(grid, "__len__") else 0


def check_table_size(ns: Sequence[int], orientations: Sequence[str],
                     c_grid: int | Sequence[float], include_extremes: bool,
                     max_items: int = MAX_ITEMS) -> int:
    """The number of sweep items of a table (an upper bound), refused with one line naming
    the limit and the option that raises it when above ``max_items``; called before any item
    is built."""
    max_items = check_positive_int(max_items, "max_items")
    k_n, k_o, k_c = len(set(ns)), len(set(orientations)), _grid_size(c_grid)
    size = k_n * k_o * (k_c + _EXTREME_ROWS * bool(include_extremes))
    if size > max_items:
        raise InvalidInputError(
            f"the table would have up to {size} items ({k_n} N x {k_o} orientation(s) x "
            f"{k_c} c values{' + extremes' if include_extremes else ''}), more than the limit "
            f"{max_items}; raise --max-items (max_items) or use a smaller --n range or --c-grid")
    return size


def _extreme_rows(n: int, o: str, e: ExtremeResult, base: dict,
                  offset: float) -> list[tuple[SweepItem, str]]:
    """The items at the ends of the image of pi_c next to the extreme e, with their labels."""
    cs = float(e.c_star)
    hinges = e.configuration.hinges.tolist()
    # (value, label, seed hinges, direction of the image's interior)
    ends = [(cs, "c_star" if o == "anti" else "-c_star", hinges, -1.0 if o == "anti" else 1.0)]
    if abs(cs) < offset:
        # the image is (numerically) the single value c*_N ~ 0 (N = 6: Bricard)
        ends = [(cs, "c_star (image ~ {c_star})", hinges, 0.0)]
    elif o == "anti" and n % 2 == 0:
        # the involution b_n -> (-1)^n b_n maps the fibre at c*_N onto the one at -c*
        ends.append((-cs, "-c_star", e.configuration.involution().hinges.tolist(), 1.0))
    out = []
    for value, lab, h, inward in ends:
        params = {**base, "start_hinges": [h]}
        out.append((SweepItem("table.fibre", n, o, value, params), lab))
        sides = (((inward * offset, "inside"), (-inward * offset, "outside"))
                 if inward else ((-offset, "outside"), (offset, "outside")))
        for delta, where in sides:
            v = float(np.clip(value + delta, -1.0, 1.0))
            out.append((SweepItem("table.fibre", n, o, v, params), f"{lab} {where} "
                                                                   f"({delta:+.0e})"))
    return out


def _extremes(ns: list[int], orientations: list[str], common: dict
              ) -> tuple[dict[str, ExtremeResult], float, list[str]]:
    items = [extreme_item(n, o) for n in ns for o in orientations if _has_extreme(n, o)]
    sw = run_sweep(items, desc="extremes", **common)
    out, notes = {}, []
    for i, (it, r) in enumerate(sw.pairs()):
        e = read_extreme(r)
        if e is None or e.configuration is None:
            notes.append(f"no extreme for N = {it.n} ({it.orientation}): "
                         f"{first_line(sw.errors.get(i)) or (e.message if e else '')}")
            continue
        out[f"{it.n}:{it.orientation}"] = e
    return out, sw.elapsed, notes


def _critical(ns: list[int], orientations: list[str], starts: int | None,
              given: Sequence[CriticalValuesResult] | None, common: dict
              ) -> tuple[dict[str, list[CriticalValue]], float, list[str]]:
    """The critical values per ``"N:orientation"`` (searched or ``given``), the search time and
    notes on failed searches."""
    if given is None and starts is None:
        return {}, 0.0, []
    if given is not None:
        bad = [g for g in given if not isinstance(g, CriticalValuesResult)]
        if bad:
            raise InvalidInputError(f"critical must hold CriticalValuesResult values, got "
                                    f"{type(bad[0]).__name__}")
        return critical_values_by_key(list(given)), 0.0, []
    starts = check_positive_int(starts, "critical_starts", 0, 100_000)
    items = [critical_values_item(n, o, starts) for n in ns for o in orientations if n >= 6]
    sw = run_sweep(items, desc="critical values", **common)
    found, notes = [], []
    for i, (it, r) in enumerate(sw.pairs()):
        cv = read_critical_values(r)
        if cv is None:
            notes.append(f"critical search for N = {it.n} ({it.orientation}) failed: "
                         f"{first_line(sw.errors.get(i))}")
            continue
        found.append(cv)
    return critical_values_by_key(found), sw.elapsed, notes


def _critical_rows(n: int, o: str, values: list[CriticalValue], base: dict,
                   present: list[float]) -> list[tuple[SweepItem, str]]:
    """One item per critical value of (n, o) not already a row, seeded with its circle."""
    out = []
    for cv in values:
        if any(abs(cv.c - c) <= 1e-12 for c in present):
            continue
        inertia = "" if cv.inertia is None else f" {tuple(int(v) for v in cv.inertia)}"
        origin = "" if cv.origin == "search" else f", {cv.origin}"
        params = dict(base)
        if cv.hinges is not None:
            params["start_hinges"] = [np.asarray(cv.hinges).tolist()]
        out.append((SweepItem("table.fibre", n, o, float(cv.c), params),
                    f"critical {cv.kind}{inertia}{origin}"))
    return out


def fibre_dimension_table(ns: Iterable[int], c_grid: int | Sequence[float] = 21,
                          orientations: Sequence[str] = ("anti", "oriented"), *, seed: int = 0,
                          starts: int = 6, samples: int = 2, include_extremes: bool = True,
                          offset: float = BOUNDARY_OFFSET, workers: int | None = None,
                          scheduler: Any = None, store: ResultStore | str | None = None,
                          progress: bool = True, max_items: int = MAX_ITEMS,
                          critical_starts: int | None = None,
                          critical: Sequence[CriticalValuesResult] | None = None
                          ) -> FibreTable:
    """Build the fibre-dimension table (see the module docstring).

    Parameters
    ----------
    ns : iterable of int
        The N values (>= 3).
    c_grid : int or sequence of float
        Number of equally spaced c values in [-1, 1], or the values.
    orientations : sequence of {'anti', 'oriented'}
    seed : int
        Master seed of the sweep (item seeds derived from it, see
        :func:`kaleidospace.analysis.sweep.item_seed`).
    starts, samples : int
        Random starts per row; points at which the dimensions are computed.
    include_extremes : bool
        Add +-c*_N and c*_N -+ ``offset``.
    workers, scheduler, store, progress
        As in :func:`kaleidospace.analysis.sweep.run_sweep`.
    max_items : int
        Refuse (before anything is built or computed) a table of more sweep items than this
        (default :data:`MAX_ITEMS`); raise it for a bigger table.
    critical_starts : int, optional
        Search the critical circles of c for every (N, orientation) with N >= 6 (sweep items
        ``critical.values``, :mod:`kaleidospace.analysis.tables.critical`, this many random
        starts besides the extreme, torus, symmetric and ascent families), mark every row with
        its critical interval and add a row at each critical value (label ``critical ...``,
        seeded with a point of the circle). Default: no search.
    critical : sequence of CriticalValuesResult, optional
        Searches done before (instead of ``critical_starts``).
    """
    if isinstance(ns, (str, bytes)) or not hasattr(ns, "__iter__"):
        raise InvalidInputError(f"ns must be a list of N, got {ns!r}")
    ns = [check_n(n) for n in ns]
    if not ns:
        raise InvalidInputError("the table needs at least one N")
    if isinstance(orientations, str):
        orientations = [orientations]
    orientations = [check_orientation(o) for o in orientations]
    starts = check_positive_int(starts, "starts", 1, 100_000)
    samples = check_positive_int(samples, "samples", 1, 100_000)
    seed = check_seed(seed)
    offset = check_positive_float(offset, "offset", maximum=0.5)
    check_table_size(ns, orientations, c_grid, include_extremes, max_items)
    grid = c_values(c_grid)
    common = {"seed": seed, "workers": workers, "scheduler": scheduler, "store": store,
              "progress": progress}
    with shared_pool(workers, scheduler):      # the three sweeps on one local pool
        extremes, elapsed, notes = (_extremes(ns, orientations, common) if include_extremes
                                    else ({}, 0.0, []))
        crit, crit_elapsed, crit_notes = _critical(ns, orientations, critical_starts, critical,
                                                   common)
        elapsed += crit_elapsed
        notes += crit_notes
        base = {"starts": int(starts), "samples": int(samples)}
        labelled = []
        for n in ns:
            for o in orientations:
                labelled += [(SweepItem("table.fibre", n, o, c, base), "grid") for c in grid]
                if f"{n}:{o}" in extremes:
                    labelled += _extreme_rows(n, o, extremes[f"{n}:{o}"], base, offset)
                labelled += _critical_rows(n, o, crit.get(f"{n}:{o}", []), base,
                                           [float(it.c) for it, _ in labelled
                                            if it.n == n and it.orientation == o])
        # the largest N first, so that the last rows the workers run are short ones (a row's
        # cost grows with N; its seed comes from its identity, so the order changes nothing
        # else; the rows are sorted below)
        labelled.sort(key=lambda pair: -int(pair[0].n))
        sw = run_sweep([it for it, _ in labelled], desc="fibres", unit="row", **common)
    rows = [summarise_row(it.n, it.orientation, float(it.c), lab, read_fibre_row(r),
                          sw.errors.get(i))
            for i, ((it, lab), r) in enumerate(zip(labelled, sw.results, strict=True))]
    rows = [dataclasses.replace(r, critical_interval=mark_interval(
                r.c, [cv.c for cv in crit[f"{r.n}:{r.orientation}"]]))
            if f"{r.n}:{r.orientation}" in crit else r for r in rows]
    errors = {f"{it.n}:{it.orientation}:{it.c!r}": sw.errors[i]
              for i, (it, _) in enumerate(labelled) if i in sw.errors}
    rows.sort(key=lambda r: (r.n, r.orientation, r.c))
    params = {"ns": ns, "c_grid": grid if not isinstance(c_grid, int) else int(c_grid),
              "orientations": orientations, "starts": starts, "samples": samples,
              "include_extremes": include_extremes, "offset": offset,
              "feasibility_tol": FEASIBILITY_TOL, "critical_starts": critical_starts,
              "critical_given": critical is not None}
    failed = len(sw.errors) + len(notes)
    total = len(labelled) + len(notes)
    status = (Status.SUCCESS if not failed else Status.FAILED if len(sw.errors) == len(labelled)
              else Status.PARTIAL)
    return FibreTable(rows, extremes, params, sw.backend, elapsed + sw.elapsed, notes,
                      failed, errors, crit, status=status,
                      message=f"{failed} of {total} item(s) failed" if failed else "",
                      seed=seed,
                      method="sweep of table.fibre items (sample_fibre + local_dimensions)")

