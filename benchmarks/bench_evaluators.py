"""Residual + Jacobian of (eq:DH): the O(N) evaluator vs a lambdified sympy evaluator.

For N = 10, 100, 1000, 10000 and 100000 (anti-oriented, full form, c free) it times one call of
``residual(x)`` plus ``jacobian(x)`` of
:class:`~kaleidospace.moduli.equations.KaleidocycleEquations` (vectorised numpy, sparse CSR
Jacobian) and of ``KaleidocycleSystem.lambdify()`` (sympy expressions and the dense sympy
Jacobian, lambdified to numpy), prints their ratio, the one-off sympy build time, and
least-squares scaling exponents of the evaluator's time in N (expected ~1: O(N) work, once N is
large enough for the fixed per-call overhead of a few tenths of a millisecond not to dominate;
hence the fit over N >= 1000, the local exponents and the fit t = a + b N are printed too).

Building the sympy Jacobian costs O(N^2) (every entry is differentiated), so the sympy column
stops when the projected build time exceeds the remaining budget (``--sympy-budget`` seconds,
default 120); the table says where it stopped.

Run: ``OPENBLAS_NUM_THREADS=1 python benchmarks/bench_evaluators.py`` (about a minute).
Not a timed test: it prints a table for a report.
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np

from kaleidospace.moduli import KaleidocycleEquations, KaleidocycleSystem


def blas_info() -> str:
    """The BLAS threading state: threadpoolctl if installed, else the environment variables."""
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        keys = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
        env = ", ".join(f"{k}={os.environ.get(k, 'unset')}" for k in keys)
        return f"threadpoolctl not installed; {env}"
    return "; ".join(f"{d.get('internal_api')} ({d.get('filepath', '?').rsplit('/', 1)[-1]}) "
                     f"threads={d.get('num_threads')}" for d in threadpool_info())


def time_per_call(fn: Callable[[], object], min_time: float = 0.2, repeats: int = 3) -> float:
    """Best-of-``repeats`` mean time of ``fn()`` over enough calls to last ``min_time``."""
    fn()
    calls = 1
    while True:
        tic = time.perf_counter()
        for _ in range(calls):
            fn()
        elapsed = time.perf_counter() - tic
        if elapsed >= min_time or calls >= 1 << 20:
            break
        calls *= 2
    best = elapsed / calls
    for _ in range(repeats - 1):
        tic = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - tic) / calls)
    return best


@dataclass
class Row:
    n: int
    evaluator_s: float
    sympy_s: float | None
    sympy_build_s: float | None
    ratio: float | None
    max_abs_difference: float | None
    note: str = ""


def bench(sizes: list[int], sympy_budget: float, seed: int = 0) -> list[Row]:
    rng = np.random.default_rng(seed)
    rows = []
    spent = 0.0
    last_build: tuple[int, float] | None = None
    for n in sizes:
        eq = KaleidocycleEquations(n, "anti")
        x = rng.normal(size=eq.n_unknowns)
        t_eval = time_per_call(lambda eq=eq, x=x: (eq.residual(x), eq.jacobian(x)))
        row = Row(n, t_eval, None, None, None, None)
        projected = None if last_build is None else last_build[1] * (n / last_build[0]) ** 2
        if projected is not None and projected > sympy_budget - spent:
            row.note = (f"sympy skipped: projected build {projected:.0f} s (O(N^2)) exceeds "
                        f"the remaining budget {max(sympy_budget - spent, 0):.0f} s")
        else:
            tic = time.perf_counter()
            system = KaleidocycleSystem(n, "anti")
            f, j = system.lambdify()   # builds equations and the dense Jacobian
            build = time.perf_counter() - tic
            spent += build
            last_build = (n, build)
            t_sym = time_per_call(lambda f=f, j=j, x=x: (f(x), j(x)), min_time=0.1, repeats=2)
            diff = max(float(np.max(np.abs(f(x) - eq.residual(x)))),
                       float(np.max(np.abs(j(x) - eq.jacobian_dense(x)))))
            row.sympy_s, row.sympy_build_s = t_sym, build
            row.ratio, row.max_abs_difference = t_sym / t_eval, diff
        rows.append(row)
    return rows


def scaling_exponent(rows: list[Row], min_n: int = 0) -> float:
    """Least-squares slope of log(time) against log(N)."""
    pts = [(r.n, r.evaluator_s) for r in rows if r.n >= min_n]
    logn, logt = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    return float(np.polyfit(logn, logt, 1)[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="10,100,1000,10000,100000")
    parser.add_argument("--sympy-budget", type=float, default=120.0,
                        help="seconds allowed for building the sympy evaluators")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    print(f"BLAS: {blas_info()}")
    print("one call = residual(x) + jacobian(x); N-Kaleidocycle, anti, full form, c free")
    rows = bench(sizes, args.sympy_budget, args.seed)
    print(f"{'N':>6} {'evaluator [s]':>14} {'sympy [s]':>11} {'ratio':>9} {'build [s]':>10} "
          f"{'max |diff|':>11}")
    for r in rows:
        def fmt(v: float | None, spec: str) -> str:
            return "-" if v is None else format(v, spec)
        print(f"{r.n:>6} {r.evaluator_s:>14.3e} {fmt(r.sympy_s, '.3e'):>11} "
              f"{fmt(r.ratio, '.1f'):>9} {fmt(r.sympy_build_s, '.1f'):>10} "
              f"{fmt(r.max_abs_difference, '.1e'):>11}  {r.note}")
    print(f"scaling exponent of the evaluator: all N {scaling_exponent(rows):.2f}, "
          f"N >= 1000 {scaling_exponent(rows, 1000):.2f}")
    local = [np.log(b.evaluator_s / a.evaluator_s) / np.log(b.n / a.n)
             for a, b in zip(rows, rows[1:], strict=False)]
    print("local exponents: " + ", ".join(f"{a.n}->{b.n}: {e:.2f}"
                                          for a, b, e in zip(rows, rows[1:], local,
                                                             strict=False)))
    ns = np.array([r.n for r in rows], dtype=float)
    ts = np.array([r.evaluator_s for r in rows])
    (a0, b0), *_ = np.linalg.lstsq(np.stack([np.ones_like(ns), ns], axis=1) / ts[:, None],
                                   np.ones_like(ts), rcond=None)  # relative least squares
    print(f"fit t = a + b N (relative error): a = {a0:.2e} s per call, b = {b0:.2e} s per hinge")
    print({"rows": [asdict(r) for r in rows]})


if __name__ == "__main__":
    main()
