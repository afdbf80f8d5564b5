"""Benchmark: c*_N and the extreme configuration by the theta construction vs by ``extreme``.

For N = 10, 100, 1000, 10^4, 10^5 (anti-oriented, m = 3) in one run it times

* ``theta``: :func:`kaleidospace.moduli.theta.theta_kaleidocycle` (closing conditions by Newton
  in double precision + the N hinges + the (eq:DH) residual check): the target is N = 10^5 in
  under 5 s with O(N) growth;
* ``extreme``: :func:`kaleidospace.homotopy.extreme.extreme_value` with one seeded random start
  (continuation in N above N = 24), run only while its projected time (from the fitted growth
  of the previous N) stays inside ``--extreme-budget`` seconds;
* ``polish``: the same KKT Newton polish started from the theta configuration (``x0``, no
  random start) -- the cost of the numerical method when it is given the answer;

and prints |c_theta - c_extreme|, the residuals, the ratios and the local growth exponents
log(t(10N)/t(N))/log(10).

Run:  OPENBLAS_NUM_THREADS=1 PYTHONPATH=. python benchmarks/bench_theta.py   (2-6 minutes)
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

from kaleidospace.homotopy.extreme import extreme_value
from kaleidospace.moduli import KaleidocycleEquations
from kaleidospace.moduli.gauge import to_gauge
from kaleidospace.moduli.theta import theta_kaleidocycle


def blas_info() -> str:
    """The BLAS threading state (threadpoolctl if installed, else the environment)."""
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        keys = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
        return "threadpoolctl not installed; " + ", ".join(
            f"{k}={os.environ.get(k, 'unset')}" for k in keys)
    return ", ".join(f"{d['internal_api']} ({d.get('filepath', '').split('/')[-1]}): "
                     f"{d['num_threads']} threads" for d in threadpool_info()) or "no BLAS found"


def timed(fn, repeat: int = 1):
    best, out = math.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return out, best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ns", default="10,100,1000,10000,100000")
    ap.add_argument("--extreme-budget", type=float, default=240.0,
                    help="skip extreme_value when its projected time exceeds this (s)")
    args = ap.parse_args()
    ns = [int(v) for v in args.ns.split(",")]
    print(f"BLAS: {blas_info()}")
    print(f"{'N':>7} {'theta s':>9} {'residual':>9} {'extreme s':>10} {'polish s':>9} "
          f"{'|dc|':>9} {'ext/theta':>10} {'pol/theta':>10}  c (theta)")
    rows = []
    prev_ext = None
    for n in ns:
        k, t_theta = timed(lambda n=n: theta_kaleidocycle(n), repeat=3 if n <= 10**4 else 1)
        eq = KaleidocycleEquations(n, "anti", gauge=True)
        x0 = eq.join(to_gauge(k.configuration.hinges)[0], k.c_float)
        pol, t_pol = timed(lambda n=n, x0=x0: extreme_value(n, "anti", starts=0, x0=x0))
        projected = None if prev_ext is None else prev_ext[1] * (n / prev_ext[0]) ** 1.3
        if projected is None or projected < args.extreme_budget:
            t = time.perf_counter()
            try:
                ext = extreme_value(n, "anti", starts=1, seed=0)
            except Exception as exc:  # noqa: BLE001 -- report the failure in the table
                ext = None
                failure = f"{type(exc).__name__}: {exc}"
            t_ext = time.perf_counter() - t
            prev_ext = (n, t_ext)
            if ext is not None:
                dc = abs(ext.c_star - k.c_float)
                ext_s, ratio = f"{t_ext:10.3f}", f"{t_ext / t_theta:10.1f}"
            else:
                dc = abs(pol.c_star - k.c_float)
                ext_s, ratio = f"{'failed':>10}", f"{'-':>10}"
                print(f"  extreme_value({n}) failed after {t_ext:.1f} s: {failure[:150]}")
        else:
            t_ext, dc = float("nan"), abs(pol.c_star - k.c_float)
            ext_s, ratio = f"{'>' + format(args.extreme_budget, '.0f'):>10}", f"{'skipped':>10}"
        rows.append((n, t_theta, t_ext, t_pol))
        print(f"{n:>7} {t_theta:9.4f} {k.residual:9.1e} {ext_s} {t_pol:9.3f} {dc:9.1e} "
              f"{ratio} {t_pol / t_theta:10.1f}  {k.c}", flush=True)
    print("\nlocal growth exponents log10(t(10N)/t(N)):")
    for (n0, a0, e0, p0), (n1, a1, e1, p1) in zip(rows[:-1], rows[1:], strict=True):
        f = math.log10(n1 / n0)

        def expo(a: float, b: float, f: float = f) -> str:
            return f"{math.log10(b / a) / f:5.2f}" if np.isfinite(a) and np.isfinite(b) else "  -  "
        print(f"  {n0:>6} -> {n1:<7} theta {expo(a0, a1)}  extreme {expo(e0, e1)}  "
              f"polish {expo(p0, p1)}")
    big = [r for r in rows if r[0] == 10**5]
    if big:
        print(f"\ntarget: theta at N = 10^5 in < 5 s: {big[0][1]:.3f} s "
              f"({'met' if big[0][1] < 5 else 'NOT met'})")


if __name__ == "__main__":
    main()
