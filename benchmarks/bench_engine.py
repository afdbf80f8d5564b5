"""Side-by-side: kaleidospace's tracker vs bertini2 (PyPI ``bertini``) on the same
zero-dimensional systems (random slices of curves and dense quadric systems), and the O(N)
Newton step of (eq:DH) for N = 100, 1000, 10000 with a fitted exponent.

Run: ``OPENBLAS_NUM_THREADS=1 python benchmarks/bench_engine.py`` (about a minute).
Not a timed test: it prints a table for the report.
"""

from __future__ import annotations

import os
import tempfile
import time

import numpy as np
import sympy

from kaleidospace.homotopy.linalg import min_norm_step
from kaleidospace.homotopy.systems import PolynomialSystem
from kaleidospace.homotopy.tracker import solve_total_degree
from kaleidospace.moduli import KaleidocycleEquations


def blas_info() -> str:
    try:
        from threadpoolctl import threadpool_info
        return "; ".join(f"{d.get('internal_api')} threads={d.get('num_threads')}"
                         for d in threadpool_info())
    except ImportError:
        keys = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
        return ", ".join(f"{k}={os.environ.get(k, 'unset')}" for k in keys)


def test_systems(rng):
    """(name, sympy expressions, variables): real rational-ish coefficients (bertini-safe)."""
    x, y, z = sympy.symbols("x y z")
    out = []
    a = [sympy.Rational(int(v), 7) for v in rng.integers(-9, 10, size=4)]
    # curve of degree 6 (sphere cut by a cubic) sliced by a random real plane
    out.append(("curve deg 6 sliced", [x ** 2 + y ** 2 + z ** 2 - 1, x * y * z - x - 2,
                                       a[0] * x + a[1] * y + a[2] * z - a[3]], [x, y, z]))
    for n in (4, 5, 6):
        v = sympy.symbols(f"u0:{n}")
        eqs = []
        for _ in range(n):
            q = sum(sympy.Rational(int(rng.integers(-9, 10)), 5) * v[i] * v[j]
                    for i in range(n) for j in range(i, n))
            q += sum(sympy.Rational(int(rng.integers(-9, 10)), 5) * vi for vi in v) - 1
            eqs.append(q)
        out.append((f"dense {n} quadrics", eqs, list(v)))
    return out


def run_kaleidospace(eqs, vars_):
    F = PolynomialSystem.from_sympy(eqs, vars_)
    tic = time.perf_counter()
    res = solve_total_degree(F, seed=0)
    sec = time.perf_counter() - tic
    resid = max(float(np.max(np.abs(F(s)))) for s in res.solutions) if res.solutions else np.nan
    return len(res.path_results), len(res.solutions), resid, sec


def run_bertini(eqs, vars_):
    import bertini

    bv = [bertini.Variable(str(v)) for v in vars_]
    system = bertini.System()
    group = bertini.VariableGroup()
    for v in bv:
        group.append(v)
    system.add_variable_group(group)
    for e in eqs:
        # integer coefficients (clear denominators): bertini nodes accept int * node
        poly = sympy.Poly(e, *vars_)
        den = sympy.ilcm(*[sympy.fraction(c)[1] for c in poly.coeffs()])
        f = None
        for monom, coef in poly.terms():
            term = int(coef * den)
            for v, k in zip(bv, monom, strict=True):
                for _ in range(k):
                    term = term * v
            f = term if f is None else f + term
        system.add_function(f)
    tic = time.perf_counter()
    res = bertini.solve(system, seed=1, directory=tempfile.mkdtemp(), show_progress=False)
    sec = time.perf_counter() - tic
    F = PolynomialSystem.from_sympy(eqs, vars_)
    sols = [np.array([complex(v) for v in s], dtype=complex) for s in res.solutions]
    resid = max(float(np.max(np.abs(F(s)))) for s in sols) if sols else np.nan
    return int(np.prod(F.degrees)), len(sols), resid, sec


def newton_step_times(ns=(100, 1000, 10000)):
    rows = []
    for n in ns:
        eq = KaleidocycleEquations(n, "anti")
        rng = np.random.default_rng(0)
        b = rng.normal(size=(n, 3))
        x = eq.join(b / np.linalg.norm(b, axis=1)[:, None])
        reps = max(3, 2000 // n)
        tic = time.perf_counter()
        for _ in range(reps):
            min_norm_step(eq.jacobian(x), -eq.residual(x), row_sites=eq.row_sites,
                          col_sites=eq.column_sites)
        rows.append((n, (time.perf_counter() - tic) / reps))
    ln = np.log([r[0] for r in rows])
    lt = np.log([r[1] for r in rows])
    exponent = float(np.polyfit(ln, lt, 1)[0])
    return rows, exponent


def main() -> None:
    print(f"BLAS: {blas_info()}")
    rng = np.random.default_rng(7)
    print(f"{'system':24s} {'engine':12s} {'paths':>6s} {'sols':>5s} {'max|F|':>9s} "
          f"{'sec':>7s} {'paths/s':>8s}")
    for name, eqs, vars_ in test_systems(rng):
        for engine, fn in (("kaleidospace", run_kaleidospace), ("bertini2", run_bertini)):
            try:
                paths, sols, resid, sec = fn(eqs, vars_)
                print(f"{name:24s} {engine:12s} {paths:6d} {sols:5d} {resid:9.1e} {sec:7.2f} "
                      f"{paths / sec:8.1f}")
            except Exception as exc:  # report, do not hide, a failing engine
                print(f"{name:24s} {engine:12s} failed: {type(exc).__name__}: {exc}")
    rows, exponent = newton_step_times()
    print("\nNewton step (min_norm_step with sites, Jacobian + residual included)")
    for n, sec in rows:
        print(f"  N = {n:6d}: {1e3 * sec:8.3f} ms")
    print(f"  fitted exponent: time ~ N^{exponent:.2f}")


if __name__ == "__main__":
    main()
