r"""Fibre-dimension tables: for each N, orientation and c, is pi_c^{-1}(c) empty, and its dimension.

For N in a range, both orientations and a grid of c in [-1, 1] (plus the extreme values
:math:`\pm c^*_N` and points just inside and outside them, when
:mod:`kaleidospace.homotopy.extreme` is available), one sweep item per (N, orientation, c)
answers:

* **nonempty?** Evidence, not proof: from seeded random starts, each projected onto M_N
  (minimum-norm Newton with c free) and then walked in c to the target value by natural
  continuation (Newton on the fibre system at every step, adaptive step), plus one direct
  Newton solve of the fibre system from the start itself. The row states how many starts
  reached a real point of the fibre, and the best residual; "no real point found from K starts"
  is what an empty fibre looks like here.
* **dimension** at the points found, the three kinds of DESIGN.md kept apart, labelled
  ``zariski`` (tangent dimension from the Jacobian's singular values, with the gap),
  ``complex`` (numerical local dimension of the complex fibre) and ``real`` (real local
  dimension of the real fibre), all computed by :mod:`kaleidospace.homotopy.dimension` -- a kind
  that module does not provide is reported as ``not computed: <reason>``. Dimensions are modulo
  O(3) (generic value N-6, the paper's DOF count after eq:DH).
* **degenerate strata** are separated and reported, never averaged in: the curve is undefined
  (:math:`b_{n+1} = \pm b_n`, i.e. :math:`|b_{n+1}\times b_n| \approx 0`), the curve folds back
  (:math:`b_{n+1} = b_{n-1}`), or the rank decision is unclear (small singular-value gap).

The table is written as CSV, JSON, a Markdown table and a plot of the dimension over (N, c).

Examples
--------
>>> t = fibre_dimension_table([5], c_grid=[0.0], orientations=["anti"], workers=1,
...                           progress=False, include_extremes=False, starts=2, samples=1)
>>> t.rows[0]["nonempty"]
False
"""

from __future__ import annotations

import csv
import importlib
import json
import math
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..homotopy.newton import NewtonOptions, newton
from ..moduli.configuration import Configuration
from ..moduli.equations import KaleidocycleEquations
from ..moduli.validation import check_c, check_n, check_orientation
from .store import ResultStore
from .sweep import SweepItem, run_sweep

__all__ = ["FibreEvidence", "FibreTable", "fibre_evidence", "degeneracy", "fibre_dimension_table",
           "extreme_item", "c_values", "DIMENSION_KINDS", "FEASIBILITY_TOL",
           "BOUNDARY_OFFSET", "module_available", "fibre_task", "extreme_task",
           "local_dimensions"]

#: the three kinds of local dimension (DESIGN.md), in this order in every table
DIMENSION_KINDS = ("zariski", "complex", "real")
#: a start "reaches" the fibre when max |F| of (eq:DH) at fixed c is below this
FEASIBILITY_TOL = 1e-11
#: the points just inside / outside +-c*_N are c*_N -+ this
BOUNDARY_OFFSET = 1e-3

_DIMENSION_MODULE = "kaleidospace.homotopy.dimension"
_EXTREME_MODULE = "kaleidospace.homotopy.extreme"


def module_available(name: str) -> tuple[bool, str]:
    """(True, '') if ``name`` imports, else (False, 'not computed: <name> unavailable (...)')."""
    try:
        importlib.import_module(name)
    except ImportError as exc:
        return False, f"not computed: {name} unavailable ({exc})"
    return True, ""


# ---------------------------------------------------------------------------- evidence
@dataclass
class FibreEvidence:
    """Real points of pi_c^{-1}(c) found from seeded starts (evidence of nonemptiness)."""

    n: int
    orientation: str
    c: float
    starts: int
    reached: int
    best_residual: float
    points: list[np.ndarray]
    residuals: list[float]
    tol: float
    seed: int
    strata: list[str | None] = field(default_factory=list)
    method: str = ("given starts (fibre Newton); random hinges -> min-norm Gauss-Newton on the "
                   "fibre system; random hinges -> Gauss-Newton onto M_N (c free) -> "
                   "continuation in c to the target")

    @property
    def nonempty(self) -> bool:
        return self.reached > 0

    def to_dict(self, points: bool = False) -> dict:
        out = {"n": self.n, "orientation": self.orientation, "c": self.c,
               "nonempty": self.nonempty, "starts": self.starts, "reached": self.reached,
               "generic_points": sum(1 for s in self.strata if s is None),
               "best_residual": self.best_residual, "tol": self.tol, "seed": self.seed,
               "method": self.method}
        if points:
            out["points"] = [p.tolist() for p in self.points]
            out["residuals"] = list(self.residuals)
            out["strata"] = list(self.strata)
        return out


#: below this N the Newton steps use the dense Jacobian (LAPACK lstsq): at small N it is several
#: times faster than the O(N) structured sparse solve, whose overhead dominates there
DENSE_BELOW = 64


def _newton(eq: KaleidocycleEquations, x: np.ndarray, atol: float, iters: int):
    try:
        if eq.n < DENSE_BELOW:
            return newton(eq.residual, eq.jacobian_dense, x,
                          NewtonOptions(atol=atol, max_iters=iters))
        return newton(eq.residual, eq.jacobian, x, NewtonOptions(atol=atol, max_iters=iters),
                      row_sites=eq.row_sites, col_sites=eq.column_sites)
    except (np.linalg.LinAlgError, ValueError, FloatingPointError):
        return None


def _unit(b: np.ndarray) -> np.ndarray:
    return b / np.linalg.norm(b, axis=1)[:, None]


def _walk_to(n: int, orientation: str, b: np.ndarray, c0: float, c1: float, tol: float,
             max_solves: int = 80) -> tuple[np.ndarray | None, float]:
    """Continuation in c (secant predictor, Newton corrector on the fibre system, adaptive
    step) from a point b of the fibre at c0 to the fibre at c1; (None, inf) on failure."""
    c, h = c0, 0.05
    prev: tuple[np.ndarray, float] | None = None
    for _ in range(max_solves):
        if c == c1:
            break
        step = min(h, abs(c1 - c))
        c_next = c1 if step == abs(c1 - c) else c + math.copysign(step, c1 - c)
        guess = b
        if prev is not None and prev[1] != c:
            guess = b + (b - prev[0]) * ((c_next - c) / (c - prev[1]))
        eq = KaleidocycleEquations(n, orientation, c=float(np.clip(c_next, -1.0, 1.0)))
        r = _newton(eq, eq.join(guess), atol=1e-12, iters=8)
        if r is not None and r.success:
            prev = (b, c)
            b, c = _unit(eq.split(r.x)[0]), c_next
            h = min(1.5 * h, 0.2)
        else:
            h *= 0.5
            if h < 1e-5:
                return None, float("inf")
    if c != c1:
        return None, float("inf")
    eq = KaleidocycleEquations(n, orientation, c=c1)
    r = _newton(eq, eq.join(b), atol=min(tol, 1e-13), iters=20)
    if r is None:
        return None, float("inf")
    bb = _unit(eq.split(r.x)[0])
    return bb, float(np.max(np.abs(eq.residual(eq.join(bb)))))


def fibre_evidence(n: int, orientation: str, c: float, starts: int = 6, seed: int = 0,
                   start_hinges: Sequence[np.ndarray] = (), tol: float = FEASIBILITY_TOL,
                   samples: int = 2) -> FibreEvidence:
    """Look for real points of the fibre pi_c^{-1}(c) of (eq:DH) from seeded starts.

    Three sources, in this order, until ``samples`` non-degenerate points are found: the
    ``start_hinges`` (direct fibre Newton); ``starts`` random hinges (uniform on S^2, start k
    from ``default_rng([seed, 0, k])``) projected onto the fibre by minimum-norm Gauss-Newton
    (the method of :func:`kaleidospace.homotopy.sampling.sample_fibre`, here with the dense
    Jacobian for N < :data:`DENSE_BELOW`); and ``starts`` random hinges from
    ``default_rng([seed, 1])`` projected onto M_N with c free and continued in c to the target
    (secant predictor, Newton corrector) -- this one reaches fibres near the ends of the image,
    where direct projection rarely converges. At c = +-1 the degenerate point
    b_n = c^n e_3 is tried as well.

    Parameters
    ----------
    n, orientation, c : the fibre.
    starts : int
        Random starts per method.
    start_hinges : sequence of (N, 3) arrays
        Extra starts tried first (e.g. an extreme configuration).
    tol : float
        Residual bound (max |F|) for a point to count.
    samples : int
        Stop once this many points are found.

    Returns
    -------
    FibreEvidence
    """
    from ..homotopy.sampling import random_hinges

    n, orientation, c = check_n(n), check_orientation(orientation), check_c(c)
    eq_c = KaleidocycleEquations(n, orientation, c=c)
    eq_free = KaleidocycleEquations(n, orientation)
    points: list[np.ndarray] = []
    residuals: list[float] = []
    strata: list[str | None] = []
    best = float("inf")
    tried = 0

    def generic() -> int:
        return sum(1 for s in strata if s is None)

    def consider(b: np.ndarray | None, res: float) -> None:
        nonlocal best
        best = min(best, res)
        if b is None or res > tol or len(points) >= 4 * samples:
            return
        if any(np.max(np.abs(b - q)) < 1e-9 for q in points):
            return                                  # the same point again
        points.append(b)
        residuals.append(res)
        strata.append(degeneracy(Configuration(b, orientation, unit_tol=1e-6))[0])

    def fibre_residual(b: np.ndarray) -> float:
        return float(np.max(np.abs(eq_c.residual(eq_c.join(b)))))

    starts_given = [np.asarray(h, dtype=float) for h in start_hinges]
    if abs(c) == 1.0 and c ** n == eq_c.sign:
        # the degenerate point b_n = c^n e_3 (all hinges parallel) lies on this fibre
        starts_given.append(np.outer(c ** np.arange(n), [0.0, 0.0, 1.0]))
    for b0 in starts_given:
        tried += 1
        r = _newton(eq_c, eq_c.join(_unit(b0)), atol=1e-13, iters=30)
        if r is not None:
            b = _unit(eq_c.split(r.x)[0])
            consider(b, fibre_residual(b))
    for k in range(int(starts)):
        if generic() >= samples:
            break
        # start k as in sampling.sample_fibre: uniform hinges from default_rng([seed, k])
        tried += 1
        r = _newton(eq_c, random_hinges(n, np.random.default_rng([int(seed), 0, k])).ravel(),
                    atol=1e-13, iters=30)
        if r is not None and np.isfinite(r.residual):
            b = _unit(eq_c.split(r.x)[0])
            consider(b, fibre_residual(b))
    rng = np.random.default_rng([int(seed), 1])
    for _ in range(int(starts)):
        if generic() >= samples:
            break
        tried += 1
        b = _unit(rng.normal(size=(n, 3)))
        nxt = np.vstack([b[1:], eq_c.sign * b[:1]])
        c_mean = float(np.mean(np.sum(b * nxt, axis=1)))
        r = _newton(eq_free, eq_free.join(b, c_mean), atol=1e-12, iters=40)
        if r is not None and r.success:
            bm, cm = eq_free.split(r.x)
            if -1.0 <= float(cm) <= 1.0:
                consider(*_walk_to(n, orientation, _unit(bm), float(cm), c, tol))
    order = sorted(range(len(points)), key=lambda i: strata[i] is not None)  # generic first
    return FibreEvidence(n, orientation, c, tried, len(points), best,
                         [points[i] for i in order], [residuals[i] for i in order], tol, seed,
                         strata=[strata[i] for i in order])


_STRATA = (("curve_undefined", "curve undefined (b_{n+1} = +-b_n)"),
           ("parallel_neighbours", "curve undefined (b_{n+1} = +-b_n)"),
           ("fold", "folds back (b_{n+1} = b_{n-1})"),
           ("planar", "planar (O(3) orbit of dimension 2)"))


def degeneracy(cfg: Configuration) -> tuple[str | None, dict]:
    """The degenerate stratum of a point (or None) and the margins behind the decision.

    Uses :func:`kaleidospace.homotopy.sampling.degeneracy` (tolerance
    ``sampling.DEGENERACY_TOL``): curve undefined (b_{n+1} = +-b_n), folds back
    (b_{n+1} = b_{n-1}), planar.
    """
    from ..homotopy.sampling import degeneracy as flags_of

    flags = flags_of(cfg)
    info = {k: flags[k] for k in ("min_cross", "min_fold_distance", "planarity", "tol")}
    for key, label in _STRATA:
        if flags.get(key):
            return label, info
    return None, info


# ---------------------------------------------------------------------------- dimensions
def _dimension_api() -> Any | None:
    try:
        return importlib.import_module(_DIMENSION_MODULE)
    except ImportError:
        return None


def local_dimensions(cfg: Configuration, c: float, seed: int) -> dict[str, dict]:
    """The three local dimensions of pi_c^{-1}(c) at ``cfg`` (modulo O(3)), from dimension.py.

    Returns {kind: {"value": int | None, "status": "computed" | "not computed: ...",
    "unclear": bool, ...numbers}} for kind in :data:`DIMENSION_KINDS`.
    """
    mod = _dimension_api()
    if mod is None:
        msg = f"not computed: {_DIMENSION_MODULE} unavailable"
        return {k: {"value": None, "status": msg, "unclear": False} for k in DIMENSION_KINDS}
    return _call_dimension(mod, cfg, c, seed)


def _call_dimension(mod: Any, cfg: Configuration, c: float, seed: int) -> dict[str, dict]:
    try:
        ld = mod.local_dimensions(cfg, seed=int(seed))
    except Exception as exc:  # noqa: BLE001 -- a failure is a reported table entry
        msg = f"failed: {type(exc).__name__}: {exc}"
        return {k: {"value": None, "status": msg, "unclear": True} for k in DIMENSION_KINDS}
    real = ld.real.to_dict()
    return {
        "zariski": {"value": int(ld.zariski_dim), "status": "computed",
                    "unclear": not ld.clear_gap, "sv_above": ld.sv_above,
                    "sv_below": ld.sv_below, "gap_ratio": ld.gap_ratio,
                    "method": ld.methods["zariski"]},
        "complex": {"value": int(ld.complex_dim), "status": "computed",
                    "unclear": bool(ld.complex.to_dict().get("unclear", False)),
                    "method": ld.methods["complex"]},
        "real": {"value": None if ld.real_dim is None else int(ld.real_dim),
                 "status": "computed", "unclear": bool(real["unclear"]),
                 "case": real["case"], "empirical": ld.real_dim_empirical,
                 "method": ld.methods["real"]},
        "critical": bool(ld.critical), "notes": list(ld.notes),
    }


# ---------------------------------------------------------------------------- sweep tasks
def fibre_task(item: SweepItem, seed: int) -> dict:
    """Sweep kind ``table.fibre``: evidence, per-sample dimensions, degeneracy of one row."""
    p = item.params
    n, orientation, c = int(item.n), str(item.orientation), float(item.c)
    starts = int(p.get("starts", 6))
    n_samples = int(p.get("samples", 2))
    extra = [np.asarray(h, dtype=float) for h in p.get("start_hinges", [])]
    ev = fibre_evidence(n, orientation, c, starts=starts, seed=seed, start_hinges=extra,
                        tol=float(p.get("tol", FEASIBILITY_TOL)), samples=n_samples)
    samples = []
    for k, b in enumerate(ev.points):
        cfg = Configuration(b, orientation, unit_tol=1e-6)
        reason, info = degeneracy(cfg)
        entry: dict[str, Any] = {"residual": ev.residuals[k], "degenerate": reason, **info}
        if reason is None and k >= n_samples:
            continue                             # enough generic points (sorted first)
        if reason is None:
            dims = local_dimensions(cfg, c, seed + k)
            entry["dimensions"] = dims
            if dims["zariski"]["status"] == "computed" and dims["zariski"]["unclear"]:
                entry["degenerate"] = "rank decision unclear"
        if p.get("keep_points", False):
            entry["hinges"] = b.tolist()
        samples.append(entry)
    return {"evidence": ev.to_dict(), "samples": samples, "seed": seed}




def extreme_task(item: SweepItem, seed: int) -> dict:
    """Sweep kind ``extreme.value``: c at the extreme of M_N^{orientation} (extreme.py)."""
    ok, msg = module_available(_EXTREME_MODULE)
    if not ok:
        return {"available": False, "status": msg}
    ext = importlib.import_module(_EXTREME_MODULE)
    starts = int(item.params.get("starts", 2))
    try:
        r = ext.extreme_value(int(item.n), str(item.orientation), starts=starts, seed=seed)
    except Exception as exc:  # noqa: BLE001 -- reported
        return {"available": True, "status": f"failed: {type(exc).__name__}: {exc}"}
    d = r.to_dict()
    d.update({"available": True, "status": "computed", "c_star_value": float(r.c_star),
              "c_star_n": float(r.c_star_n), "hinges": r.configuration.hinges.tolist()})
    return d




def extreme_item(n: int, orientation: str, starts: int = 2) -> SweepItem:
    """The sweep item computing the extreme of c on M_N^{orientation}."""
    return SweepItem("extreme.value", n, orientation, None, {"starts": int(starts)})


def _has_extreme(n: int, orientation: str) -> bool:
    return n >= 6 and (orientation == "anti" or n % 2 == 1)


def c_values(grid: int | Sequence[float]) -> list[float]:
    """``grid`` points equally spaced in [-1, 1] (an int >= 2) or the given values, checked."""
    if isinstance(grid, (int, np.integer)) and not isinstance(grid, bool):
        if grid < 2:
            raise InvalidInputError(f"the c grid needs at least 2 points, got {grid}")
        return [float(round(v, 15)) for v in np.linspace(-1.0, 1.0, int(grid))]
    return [check_c(v) for v in grid]


# ---------------------------------------------------------------------------- the table
@dataclass
class FibreTable:
    """The fibre-dimension table: one row per (N, orientation, c); see the module docstring."""

    rows: list[dict]
    extremes: dict[str, dict]
    seed: int
    params: dict
    backend: str
    elapsed: float
    notes: list[str] = field(default_factory=list)

    def to_dict(self) -> dict:
        return {"rows": self.rows, "extremes": self.extremes, "seed": self.seed,
                "params": self.params, "backend": self.backend, "elapsed": self.elapsed,
                "notes": self.notes, "dimension_kinds": list(DIMENSION_KINDS),
                "dimension_convention": "modulo O(3); generic fibre N-6"}

    def row(self, n: int, orientation: str, c: float) -> dict:
        for r in self.rows:
            if r["n"] == n and r["orientation"] == orientation and abs(r["c"] - c) < 1e-15:
                return r
        raise KeyError((n, orientation, c))

    # ------------------------------------------------------------- output
    CSV_FIELDS = ("n", "orientation", "c", "label", "expected_generic", "nonempty", "starts",
                  "reached", "best_residual", "generic_samples", "degenerate_samples",
                  "degenerate_strata", "zariski", "complex", "real", "zariski_status",
                  "complex_status", "real_status")

    def write(self, out_dir: str | Path, plot: bool = True) -> dict[str, str]:
        """Write table.csv, table.json, table.md (and dimension.png); return their paths."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        paths = {"csv": out / "table.csv", "json": out / "table.json", "md": out / "table.md"}
        with open(paths["csv"], "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=self.CSV_FIELDS, extrasaction="ignore")
            w.writeheader()
            for r in self.rows:
                w.writerow({k: _cell(r.get(k)) for k in self.CSV_FIELDS})
        from ..cli.common import to_jsonable
        paths["json"].write_text(json.dumps(to_jsonable(self.to_dict()), indent=1))
        paths["md"].write_text(self.markdown())
        if plot:
            paths["png"] = out / "dimension.png"
            self.plot(paths["png"])
        return {k: str(v) for k, v in paths.items()}

    def markdown(self) -> str:
        lines = ["# Fibre-dimension table", "",
                 f"Seed {self.seed}; backend {self.backend}; parameters "
                 f"`{json.dumps(self.params, sort_keys=True)}`.", "",
                 "Dimensions are modulo O(3) (generic N-6). *zariski*: tangent dimension "
                 "(unknowns - rank J - dim orbit); *complex*: local dimension of the complex "
                 "fibre; *real*: local dimension of the real fibre. 'nonempty' is evidence "
                 "from seeded starts (reached/starts, best residual max |F|), not a proof; "
                 "degenerate points are listed separately and not counted in the dimensions.",
                 ""]
        lines += [f"- {n}" for n in self.notes]
        if self.notes:
            lines.append("")
        lines += ["| N | orient. | c | label | nonempty | reached/starts | best residual | "
                  "zariski | complex | real | degenerate |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in self.rows:
            lines.append(
                f"| {r['n']} | {r['orientation']} | {r['c']:.6g} | {r['label']} | "
                f"{'yes' if r['nonempty'] else 'no point found'} | {r['reached']}/{r['starts']}"
                f" | {r['best_residual']:.1e} | {_cell(r['zariski'])} | {_cell(r['complex'])} | "
                f"{_cell(r['real'])} | {_cell(r['degenerate_strata']) or '-'} |")
        return "\n".join(lines) + "\n"

    def plot(self, path: str | Path) -> None:
        """Dimension over (N, c): one panel per (orientation, kind); empty fibres grey."""
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        orients = sorted({r["orientation"] for r in self.rows})
        fig, axes = plt.subplots(len(orients), len(DIMENSION_KINDS), squeeze=False,
                                 figsize=(4.2 * len(DIMENSION_KINDS), 3.2 * len(orients)))
        vmax = max([r["n"] - 5 for r in self.rows] + [1])
        for i, o in enumerate(orients):
            rows = [r for r in self.rows if r["orientation"] == o]
            for j, kind in enumerate(DIMENSION_KINDS):
                ax = axes[i][j]
                empty = [r for r in rows if not r["nonempty"]]
                ax.scatter([r["c"] for r in empty], [r["n"] for r in empty], c="0.85", s=12,
                           marker="s", label="no point found")
                known = [r for r in rows if isinstance(r[kind], int)]
                sc = ax.scatter([r["c"] for r in known], [r["n"] for r in known],
                                c=[r[kind] for r in known], cmap="viridis", vmin=0, vmax=vmax,
                                s=22, marker="s")
                odd = [r for r in rows if r["nonempty"] and not isinstance(r[kind], int)]
                ax.scatter([r["c"] for r in odd], [r["n"] for r in odd], c="red", s=18,
                           marker="x", label="degenerate / mixed / not computed")
                ax.set_title(f"{o}: {kind} dimension", fontsize=9)
                ax.set_xlabel("c = cos(nu)")
                ax.set_ylabel("N")
                ax.set_xlim(-1.05, 1.05)
                fig.colorbar(sc, ax=ax)
        axes[0][0].legend(fontsize=6, loc="lower left")
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, (list, tuple)):
        return "; ".join(str(x) for x in v)
    return str(v)


def _summarise(n: int, orientation: str, c: float, label: str, res: dict | None,
               error: str | None) -> dict:
    row: dict[str, Any] = {"n": n, "orientation": orientation, "c": c, "label": label,
                           "expected_generic": n - 6}
    if res is None:
        row.update({"nonempty": None, "starts": 0, "reached": 0, "best_residual": float("nan"),
                    "generic_samples": 0, "degenerate_samples": 0,
                    "degenerate_strata": [f"failed: {error}"], "samples": []})
        for k in DIMENSION_KINDS:
            row[k], row[f"{k}_status"] = None, "failed"
        return row
    ev = res["evidence"]
    samples = res["samples"]
    generic = [s for s in samples if s["degenerate"] is None]
    degenerate = [s for s in samples if s["degenerate"] is not None]
    row.update({"nonempty": bool(ev["nonempty"]), "starts": ev["starts"],
                "reached": ev["reached"], "best_residual": _num(ev["best_residual"]),
                "generic_samples": len(generic), "degenerate_samples": len(degenerate),
                "degenerate_strata": sorted({s["degenerate"] for s in degenerate}),
                "samples": samples, "item_seed": res["seed"]})
    for kind in DIMENSION_KINDS:
        values = [s["dimensions"][kind]["value"] for s in generic
                  if s["dimensions"][kind]["status"] == "computed"]
        statuses = {s["dimensions"][kind]["status"] for s in generic}
        if not ev["nonempty"]:
            row[kind], row[f"{kind}_status"] = None, "empty (no point found)"
        elif not generic:
            row[kind], row[f"{kind}_status"] = None, "only degenerate points"
        elif (values and len(values) == len(generic) and len(set(values)) == 1
              and values[0] is not None):
            row[kind], row[f"{kind}_status"] = int(values[0]), "computed"
        elif values and set(values) == {None}:
            row[kind], row[f"{kind}_status"] = None, "undetermined"
        elif values:
            cnt = Counter(values)
            row[kind] = "mixed " + ",".join(f"{v}x{m}" for v, m in
                                            sorted(cnt.items(), key=lambda t: str(t[0])))
            row[f"{kind}_status"] = "samples disagree"
        else:
            row[kind], row[f"{kind}_status"] = None, "; ".join(sorted(statuses))
    return row


def _num(v: Any) -> float:
    if isinstance(v, str):
        return float(v)
    return float(v)


def fibre_dimension_table(ns: Iterable[int], c_grid: int | Sequence[float] = 21,
                          orientations: Sequence[str] = ("anti", "oriented"), *, seed: int = 0,
                          starts: int = 6, samples: int = 2, include_extremes: bool = True,
                          offset: float = BOUNDARY_OFFSET, workers: int | None = None,
                          scheduler: Any = None, store: ResultStore | str | None = None,
                          progress: bool = True) -> FibreTable:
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
        Add +-c*_N and c*_N -+ ``offset`` (needs :mod:`kaleidospace.homotopy.extreme`).
    workers, scheduler, store, progress
        As in :func:`kaleidospace.analysis.sweep.run_sweep`.

    Returns
    -------
    FibreTable
    """
    ns = [check_n(n) for n in ns]
    orientations = [check_orientation(o) for o in orientations]
    grid = c_values(c_grid)
    if starts < 1 or samples < 1:
        raise InvalidInputError(f"starts and samples must be >= 1, got {starts}, {samples}")
    notes: list[str] = []
    common = {"seed": seed, "workers": workers, "scheduler": scheduler, "store": store,
              "progress": progress}
    extremes: dict[str, dict] = {}
    elapsed = 0.0
    if include_extremes:
        ok, msg = module_available(_EXTREME_MODULE)
        if not ok:
            notes.append(f"+-c*_N rows {msg}")
        else:
            ext_items = [extreme_item(n, o) for n in ns for o in orientations
                         if _has_extreme(n, o)]
            sw = run_sweep(ext_items, desc="extremes", **common)
            elapsed += sw.elapsed
            for it, r in sw.pairs():
                extremes[f"{it.n}:{it.orientation}"] = r if r is not None else {
                    "status": f"failed: {sw.errors.get(sw.items.index(it))}"}
    items: list[SweepItem] = []
    labels: list[str] = []
    base = {"starts": int(starts), "samples": int(samples)}
    for n in ns:
        for o in orientations:
            for c in grid:
                items.append(SweepItem("table.fibre", n, o, c, base))
                labels.append("grid")
            e = extremes.get(f"{n}:{o}")
            if e and e.get("status") == "computed":
                cs = float(e["c_star_value"])
                hinges = e["hinges"]
                # (value, label, seed hinges, direction of the image's interior)
                ends = [(cs, "c_star" if o == "anti" else "-c_star", hinges,
                         -1.0 if o == "anti" else 1.0)]
                if abs(cs) < offset:
                    # the image is (numerically) the single value c*_N ~ 0 (N = 6: Bricard)
                    ends = [(cs, "c_star (image ~ {c_star})", hinges, 0.0)]
                elif o == "anti" and n % 2 == 0:
                    # the involution b_n -> (-1)^n b_n maps the fibre at c*_N onto the one at -c*
                    signs = ((-1.0) ** np.arange(n))[:, None]
                    ends.append((-cs, "-c_star", (np.asarray(hinges) * signs).tolist(), 1.0))
                for value, lab, h, inward in ends:
                    items.append(SweepItem("table.fibre", n, o, value,
                                           {**base, "start_hinges": [h]}))
                    labels.append(lab)
                    sides = (((inward * offset, "inside"), (-inward * offset, "outside"))
                             if inward else ((-offset, "outside"), (offset, "outside")))
                    for delta, where in sides:
                        v = float(np.clip(value + delta, -1.0, 1.0))
                        items.append(SweepItem("table.fibre", n, o, v,
                                               {**base, "start_hinges": [h]}))
                        labels.append(f"{lab} {where} ({delta:+.0e})")
    sw = run_sweep(items, desc="fibres", **common)
    elapsed += sw.elapsed
    rows = [_summarise(it.n, it.orientation, float(it.c), lab, r, sw.errors.get(i))
            for i, (it, r, lab) in enumerate(zip(sw.items, sw.results, labels, strict=True))]
    rows.sort(key=lambda r: (r["n"], r["orientation"], r["c"]))
    if _dimension_api() is None:
        notes.append(f"dimensions not computed: {_DIMENSION_MODULE} unavailable")
    params = {"ns": ns, "c_grid": grid if not isinstance(c_grid, int) else int(c_grid),
              "orientations": orientations, "starts": starts, "samples": samples,
              "include_extremes": include_extremes, "offset": offset,
              "feasibility_tol": FEASIBILITY_TOL}
    return FibreTable(rows, extremes, seed, params, sw.backend, elapsed, notes)
