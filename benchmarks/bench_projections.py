"""Benchmark: K projections onto a fibre one by one (``project``) against all at once
(``project_many``: stacked evaluation, batched QR least squares), and the batched minimum-norm
step against K LAPACK least-squares calls.

The baseline is the one-by-one form in this checkout (the sampler and the neighbourhood clouds
used it before issue 17). Printed per N: milliseconds for K = 12 random starts (default
options of a projection), the ratio, and whether every start ended with the same return code;
the crossover of the two sets ``kaleidospace.homotopy.projection.BATCH_MAX_N``. Then the
microseconds per point of one batched step (``min_norm_steps``) and of ``numpy.linalg.lstsq``.

Run:  OPENBLAS_NUM_THREADS=1 python benchmarks/bench_projections.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kaleidospace.homotopy.linalg import min_norm_steps  # noqa: E402
from kaleidospace.homotopy.projection import BATCH_MAX_N, project, project_many  # noqa: E402
from kaleidospace.moduli.equations import KaleidocycleEquations  # noqa: E402
from kaleidospace.numerics import random_hinges  # noqa: E402


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--starts", type=int, default=12)
    args = ap.parse_args()
    print(f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}; load "
          f"{' '.join(f'{v:.2f}' for v in os.getloadavg())}; BATCH_MAX_N = {BATCH_MAX_N}")
    print("N   | one by one ms | batched ms | ratio | same codes")
    for n in (6, 7, 8, 9, 12, 16, 20, 24, 30):
        eq = KaleidocycleEquations(n, "anti", c=0.2)
        rng = np.random.default_rng(n)
        x0 = np.array([eq.join(random_hinges(n, rng)) for _ in range(args.starts)])
        seq = [project(eq, x) for x in x0]
        many = project_many(eq, x0)
        same = all(a.status == b.status for a, b in zip(seq, many, strict=True))
        t1 = best(lambda eq=eq, x0=x0: [project(eq, x) for x in x0], args.repeat)
        t2 = best(lambda eq=eq, x0=x0: project_many(eq, x0), args.repeat)
        print(f"{n:3d} | {t1 * 1e3:13.1f} | {t2 * 1e3:10.1f} | {t1 / t2:5.2f} | {same}")
    print("N   | min_norm_steps us/point | lstsq us/point | ratio")
    for n in (6, 9, 14, 20):
        eq = KaleidocycleEquations(n, "anti", c=0.2)
        rng = np.random.default_rng(0)
        x = np.array([eq.join(random_hinges(n, rng)) for _ in range(args.starts)])
        jac, f = eq.jacobian_dense(x), eq.residual(x)
        k = args.starts
        t1 = best(lambda jac=jac, f=f: min_norm_steps(jac, -f), 20 * args.repeat) / k
        t2 = best(lambda jac=jac, f=f: [np.linalg.lstsq(a, -b, rcond=None)
                                        for a, b in zip(jac, f, strict=True)],
                  5 * args.repeat) / k
        print(f"{n:3d} | {t1 * 1e6:23.0f} | {t2 * 1e6:14.0f} | {t2 / t1:5.2f}")


if __name__ == "__main__":
    main()
