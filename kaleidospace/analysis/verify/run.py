r"""Conjecture verification: every numerical claim of the paper's section sec:final, item by item.

:func:`verify` checks, for each N of a range, the claims of
:data:`~kaleidospace.analysis.verify.claims.CLAIMS` and returns a :class:`VerificationReport`:
one :class:`~kaleidospace.analysis.verify.claims.Verdict` per claim and N (or per claim, for
claims about the whole sequence). All computations run as sweeps
(:mod:`kaleidospace.analysis.sweep`), locally or on a Dask cluster, resumable with a results
store. Two phases: first the extreme values, then everything that needs c*_N (the checks of
:mod:`kaleidospace.analysis.verify.computations` and fibre rows of the table at generic c).
The items' results are read back as typed values and the verdicts decided in the calling
process (:mod:`kaleidospace.analysis.verify.verdicts`). Rendering: :mod:`kaleidospace.viz.report`.

Examples
--------
>>> rep = verify([7], workers=1, progress=False)               # doctest: +SKIP
>>> rep.verdict("conj1_circle", 7).verdict                      # doctest: +SKIP
<VerdictCode.HOLDS: 'holds'>
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ... import __version__
from ...errors import InvalidInputError
from ...moduli.validation import check_n, check_positive_int, check_seed
from ...results import PRIVATE, Result, Status
from ..continuum import conjecture5
from ..store import ResultStore
from ..sweep import SweepItem, SweepResult, run_sweep, shared_pool
from ..tables import MAX_ITEMS, extreme_item, read_extreme, read_fibre_row, read_result
from .claims import CLAIMS, FAILS, NOT_COMPUTED, TOLERANCES, Verdict, VerdictCode, not_computed
from .computations import CHECK_TYPES
from .verdicts import (
    FIBRE_CLAIMS,
    computed,
    conj5_verdict,
    critical_verdict,
    fibre_verdicts,
    generic_verdict,
    image_verdict,
    n6_verdict,
    n_arccos_verdict,
    small_n_verdicts,
    twist_none_verdict,
)

__all__ = ["VerificationReport", "verify", "check_verify_size"]


@dataclass
class VerificationReport(Result):
    """All verdicts of :func:`verify` with the run's parameters (``status`` failed when a claim
    fails, partial when one is not computed, success otherwise)."""

    ns: list[int]
    verdicts: list[Verdict]
    params: dict
    backend: str
    elapsed: float
    version: str = __version__
    raw: dict = field(default_factory=dict, repr=False, metadata=PRIVATE)

    derived = ("tolerances", "claims", "summary")

    @property
    def tolerances(self) -> dict[str, float]:
        return dict(TOLERANCES)

    @property
    def claims(self) -> dict[str, dict[str, str]]:
        return {k: {"title": t, "statement": s} for k, (t, s) in CLAIMS.items()}

    def verdict(self, claim: str, n: int | None = None,
                orientation: str | None = None) -> Verdict:
        for v in self.verdicts:
            if v.claim == claim and v.n == n and (orientation is None
                                                  or v.orientation == orientation):
                return v
        raise KeyError((claim, n, orientation))

    @property
    def summary(self) -> dict[str, dict[str, int]]:
        """claim -> {verdict: count}."""
        out: dict[str, dict[str, int]] = {}
        for v in self.verdicts:
            out.setdefault(v.claim, {k.value: 0 for k in VerdictCode})[v.verdict.value] += 1
        return out


def _generic_c(ns: list[int], ext: dict) -> dict[tuple[int, str], float]:
    """The generic c of each (N, orientation): c*_N / 2 (anti), 0.5 (oriented); and c = 0 for
    N = 6 (the Bricard fibre, key (6, 'anti0'))."""
    out: dict[tuple[int, str], float] = {}
    for n in ns:
        e = ext.get((n, "anti"))
        if computed(e) and e.c_star_n > 1e-6:
            out[(n, "anti")] = round(0.5 * e.c_star_n, 12)
        out[(n, "oriented")] = 0.5
        if n == 6:
            out[(6, "anti0")] = 0.0
    return out


#: rough seconds per unit of N of each kind of phase-2 item (measured on N = 6..20, one BLAS
#: thread): the order in which ``_longest_first`` submits them
_ITEM_COST_PER_N = {"anti_fibre": 0.2, "oriented_fibre": 0.12, "critical": 0.07,
                   "image": 0.03, "small_n": 0.3, "table.fibre": 0.02}


def _longest_first(items: Sequence[SweepItem]) -> list[SweepItem]:
    """The items in decreasing order of their estimated cost (``_ITEM_COST_PER_N`` x N),
    so that the last items a pool of workers runs are short ones (the sweep's results do not
    depend on the order: every item's seed is derived from its identity)."""
    def cost(it: SweepItem) -> float:
        kind = it.params.get("check", it.kind)
        return _ITEM_COST_PER_N.get(kind, 0.05) * int(it.n or 0)
    return sorted(items, key=cost, reverse=True)


def _check_items(ns: list[int], small_n: Sequence[int], small_n_starts: int,
                 quick: bool) -> list[SweepItem]:
    items: list[SweepItem] = []
    for n in ns:
        items += [SweepItem("verify.item", n, o, None, {"check": "image"})
                  for o in ("anti", "oriented")]
        if not quick:
            items.append(SweepItem("verify.item", n, "anti", None, {"check": "anti_fibre"}))
            if n % 2 == 1:
                items.append(SweepItem("verify.item", n, "oriented", None,
                                       {"check": "oriented_fibre"}))
            items += [SweepItem("verify.item", n, o, None, {"check": "critical"})
                      for o in ("anti", "oriented")]
    for n in small_n:
        items += [SweepItem("verify.item", int(n), o, None,
                            {"check": "small_n", "starts": int(small_n_starts)})
                  for o in ("anti", "oriented")]
    return items


def _read(sw: SweepResult) -> tuple[dict, dict]:
    """Typed results of the phase-2 sweep: checks by (check, n, orientation), fibre rows by
    (n, orientation, c)."""
    checks, rows = {}, {}
    for it, r in sw.pairs():
        if it.kind == "verify.item":
            check = it.params["check"]
            checks[(check, it.n, it.orientation)] = read_result(CHECK_TYPES[check], r,
                                                                f"verify.item {check}")
        else:
            rows[(it.n, it.orientation, it.c)] = read_fibre_row(r)
    return checks, rows


def _verdicts(ns, small_n, quick, ext, checks, rows, generic_c, seed) -> list[Verdict]:
    out = [image_verdict(n, o, checks.get(("image", n, o)), seed)
           for n in ns for o in ("anti", "oriented")]
    out.append(n_arccos_verdict({n: ext.get((n, "anti")) for n in ns}, seed))
    fibres = {}
    for n in ns:
        if quick:
            claims = FIBRE_CLAIMS + (("conj3_mkdv",) if n % 2 else ()) + ("critical_circles",)
            out += [not_computed(c, n, "skipped (quick)", seed) for c in claims]
            continue
        anti = checks.get(("anti_fibre", n, "anti"))
        ori = checks.get(("oriented_fibre", n, "oriented")) if n % 2 == 1 else None
        fibres[(n, "anti")], fibres[(n, "oriented")] = anti, ori
        out += fibre_verdicts(n, anti, ori, seed)
        out.append(critical_verdict(
            n, {o: checks.get(("critical", n, o)) for o in ("anti", "oriented")},
            {o: ext.get((n, o)) for o in ("anti", "oriented") if o == "anti" or n % 2},
            seed))
    out.append(twist_none_verdict(ns, rows, fibres, seed))
    out.append(conj5_verdict(conjecture5(), seed))
    out += small_n_verdicts(small_n, lambda check, n, o: checks.get((check, n, o)), seed)
    for n in ns:
        for o in ("anti", "oriented"):
            c = generic_c.get((n, o))
            out.append(generic_verdict(n, o, c, rows.get((n, o, c)), ext.get((6, "anti"))
                                       if n == 6 else None, seed))
    if 6 in ns:
        out.append(n6_verdict(ext.get((6, "anti")), rows.get((6, "anti", 0.0)), seed))
    order = list(CLAIMS)
    out.sort(key=lambda v: (order.index(v.claim), -1 if v.n is None else v.n,
                            v.orientation or ""))
    return out


def check_verify_size(ns: Sequence[int], small_n: Sequence[int] = (3, 4, 5),
                      max_items: int = MAX_ITEMS) -> int:
    """The number of sweep items of a run (an upper bound: 10 per N, 2 per small N), refused
    with one line naming the limit and the option that raises it when above ``max_items``."""
    max_items = check_positive_int(max_items, "max_items")
    size = len(set(ns)) * 10 + len(set(small_n)) * 2
    if size > max_items:
        raise InvalidInputError(f"verify would run up to {size} sweep items for {len(set(ns))} "
                                f"N, more than the limit {max_items}; raise --max-items "
                                "(max_items) or use a smaller --n range")
    return size


def verify(ns: Iterable[int], *, seed: int = 0, workers: int | None = None,
           scheduler: Any = None, store: ResultStore | str | None = None,
           progress: bool = True, small_n: Sequence[int] = (3, 4, 5), small_n_starts: int = 40,
           quick: bool = False, max_items: int = MAX_ITEMS) -> VerificationReport:
    """Check every claim of :data:`~kaleidospace.analysis.verify.claims.CLAIMS` for the N in
    ``ns`` (see the module docstring).

    Parameters
    ----------
    ns : iterable of int
        N >= 6 (the range of the paper is 6..50).
    seed : int
        Master seed (item seeds derived per item).
    workers, scheduler, store, progress
        As in :func:`kaleidospace.analysis.sweep.run_sweep`.
    small_n : sequence of int
        The N <= 5 checked for "no Kaleidocycles for N <= 5" (always run).
    small_n_starts : int
        Random starts per (N, orientation) there (>= 1; a verdict on zero converged starts
        reads "not computed").
    quick : bool
        Skip the flows and the circle tracing (only extremes, images, dimensions, DOF, small N)
        -- those verdicts read "not computed: skipped (quick)".
    max_items : int
        Refuse, before computing, a run of more sweep items than this (default
        :data:`~kaleidospace.analysis.tables.MAX_ITEMS`).
    """
    t0 = time.perf_counter()
    if isinstance(ns, (str, bytes)) or not hasattr(ns, "__iter__"):
        raise InvalidInputError(f"ns must be a list of N >= 6, got {ns!r}")
    ns = sorted({check_n(n, 6) for n in ns})
    if not ns:
        raise InvalidInputError("verify needs at least one N >= 6")
    if isinstance(small_n, (str, bytes)) or not hasattr(small_n, "__iter__"):
        raise InvalidInputError(f"small_n must be a list of N <= 5, got {small_n!r}")
    small_n = sorted({check_n(n, 3, 5) for n in small_n})
    small_n_starts = check_positive_int(small_n_starts, "small_n_starts", 1, 1_000_000)
    seed = check_seed(seed)
    check_verify_size(ns, small_n, max_items)
    common = {"seed": seed, "workers": workers, "scheduler": scheduler, "store": store,
              "progress": progress}
    with shared_pool(workers, scheduler):      # both sweeps on one local pool
        ext_items = [extreme_item(n, "anti") for n in ns] + [extreme_item(n, "oriented")
                                                              for n in ns if n % 2 == 1]
        sw1 = run_sweep(ext_items, desc="verify: extremes", **common)
        ext = {(it.n, it.orientation): read_extreme(r) for it, r in sw1.pairs()}
        generic_c = _generic_c(ns, ext)
        fibre_items = [SweepItem("table.fibre", key[0], key[1].replace("0", ""), c,
                                 {"starts": 6, "samples": 2, "keep_points": True})
                       for key, c in generic_c.items()]
        generic_c = {(k[0], k[1]): c for k, c in generic_c.items() if k[1] != "anti0"}
        sw2 = run_sweep(_longest_first(_check_items(ns, small_n, small_n_starts, quick)
                                      + fibre_items), desc="verify: claims", **common)
    checks, rows = _read(sw2)
    verdicts = _verdicts(ns, small_n, quick, ext, checks, rows, generic_c, seed)
    params = {"ns": ns, "small_n": list(small_n), "small_n_starts": small_n_starts,
              "quick": quick, "generic_c": {f"{k[0]}:{k[1]}": v for k, v in generic_c.items()},
              "items_computed": sw1.computed + sw2.computed,
              "items_from_store": sw1.from_store + sw2.from_store,
              "item_errors": {str(k): v for k, v in {**sw1.errors, **sw2.errors}.items()}}
    fails = [v for v in verdicts if v.verdict == FAILS]
    open_ = [v for v in verdicts if v.verdict == NOT_COMPUTED]
    status = Status.FAILED if fails else Status.PARTIAL if open_ else Status.SUCCESS
    return VerificationReport(
        ns, verdicts, params, sw2.backend, time.perf_counter() - t0,
        raw={"extremes": ext, "checks": checks, "rows": rows}, status=status, seed=int(seed),
        message=f"{len(fails)} verdict(s) fail, {len(open_)} not computed",
        method="sweeps of extreme.value, verify.item and table.fibre; verdicts of "
               "analysis.verify.verdicts")
