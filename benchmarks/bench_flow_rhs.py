"""Benchmark: the flows' right-hand side, lean (``FlowField.__call__``) against the reference
path (``FlowField.velocity``: tangents / frame_angles / deformation_w and the FlowVelocity
result, concatenated), and ``orbit_period`` of the N = 12 anti-oriented extreme.

1. Seconds per right-hand-side evaluation at N = 8, 12, 20, 50 on the anti-oriented extreme
   Kaleidocycle, sine-Gordon (a regular w system), and for the singular case (the gauge of the
   oriented sine-Gordon flow) and the regular oriented mKdV flow at the odd N = 9, 13, 21, 51
   (oriented extremes exist for odd N only); the largest relative difference of the two paths
   is printed with each row.
2. ``orbit_period`` of the N = 12 anti extreme (sine-Gordon, the default shifts and
   reversals): with the lean right-hand side and with the reference one patched in
   (``FlowField.__call__`` replaced by the reference path), the periods and their difference.
3. With ``--baseline PATH`` (a second checkout, e.g. the commit before the lean path), the same
   evaluations and ``orbit_period`` timed in a subprocess with PATH first on PYTHONPATH: its
   ``FlowField.__call__`` is the right-hand side as it was ("before").

Every timing is the minimum over ``--repeat`` batches (each about 0.2 s) and is printed with
the load, since the machine is shared. One BLAS thread (``OPENBLAS_NUM_THREADS=1`` is set here
before numpy is imported).

Run:  python benchmarks/bench_flow_rhs.py [--baseline /path/to/old/checkout] [--repeat 7]
"""

from __future__ import annotations

import os

os.environ["OPENBLAS_NUM_THREADS"] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

HERE = Path(__file__).resolve().parents[1]
SIZES = (8, 12, 20, 50)
#: (label, orientation, equation, N offset): oriented extremes exist for odd N only
CASES = (("anti sine-gordon (regular)", "anti", "sine-gordon", 0),
         ("oriented sine-gordon (singular, gauge)", "oriented", "sine-gordon", 1),
         ("oriented mkdv (regular)", "oriented", "mkdv", 1))


def load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"{one:.2f} {five:.2f} {fifteen:.2f}"


def per_call(fns, repeat: int) -> list[float]:
    """Seconds per call of each fn() in ``fns``: the minimum over ``repeat`` rounds, each round
    one batch (~0.2 s) of every fn in turn (interleaved, so that a change of the machine's
    speed during the run affects all alike)."""
    numbers = []
    for fn in fns:
        t = time.perf_counter()
        fn()
        numbers.append(max(1, int(0.2 / max(time.perf_counter() - t, 1e-7))))
    best = [float("inf")] * len(fns)
    for _ in range(repeat):
        for i, (fn, number) in enumerate(zip(fns, numbers, strict=True)):
            t = time.perf_counter()
            for _ in range(number):
                fn()
            best[i] = min(best[i], (time.perf_counter() - t) / number)
    return best


def _field(n: int, orientation: str, equation: str):
    from kaleidospace.analysis.flows import FlowField, flow_configuration
    from kaleidospace.homotopy.extreme import extreme_value

    cfg = extreme_value(n, orientation).configuration
    _, c = flow_configuration(cfg)
    return cfg, FlowField(cfg, c, equation, 1.0, 1.0, "auto"), FlowField.initial_state(cfg, 1.0)


def reference_rhs(field, y):
    """The right-hand side as FlowField.__call__ computed it before the lean path."""
    import numpy as np

    field.nfev += 1
    v = field.velocity(field.hinges(y))
    return np.concatenate([v.hinges.ravel(), v.curve.ravel()])


def time_period() -> tuple[float, float]:
    """(seconds, period) of one orbit_period of the N = 12 anti extreme, sine-Gordon."""
    from kaleidospace.analysis.flows import orbit_period
    from kaleidospace.homotopy.extreme import extreme_value

    cfg = extreme_value(12, "anti").configuration
    t = time.perf_counter()
    period = orbit_period(cfg, "sine-gordon").period
    return time.perf_counter() - t, period


def worker(repeat: int) -> None:
    """Timings of this process's kaleidospace (``FlowField.__call__`` as it is) as JSON."""
    out = {"rhs": {}}
    for label, orientation, equation, offset in CASES:
        for n in SIZES:
            _, field, y = _field(n + offset, orientation, equation)
            out["rhs"][f"{label}|{n + offset}"] = per_call(
                [lambda f=field, y=y: f(0.0, y)], repeat)[0]
    runs = [time_period() for _ in range(max(1, repeat // 3))]
    out["period_seconds"], out["period"] = min(r[0] for r in runs), runs[0][1]
    print(json.dumps(out))


def baseline_timings(tree: Path, repeat: int) -> dict:
    """The worker's timings in a subprocess with ``tree`` first on PYTHONPATH."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    proc = subprocess.run([sys.executable, __file__, "--worker", "--repeat", str(repeat)],
                          env=env, cwd=tree, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise RuntimeError(f"the baseline run in {tree} failed:\n{proc.stderr[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, default=None,
                    help="a second checkout to time as 'before' (its root, with kaleidospace/)")
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args.repeat)
        return
    sys.path.insert(0, str(HERE))
    import numpy as np

    import kaleidospace
    from kaleidospace.analysis.flows import FlowField

    print(f"kaleidospace from {Path(kaleidospace.__file__).parent}; OPENBLAS_NUM_THREADS="
          f"{os.environ['OPENBLAS_NUM_THREADS']}; load at start {load()}", flush=True)
    # the baseline is timed before and after this checkout; the minimum of the two is used
    befores = [baseline_timings(args.baseline.resolve(), args.repeat)] if args.baseline else []
    rows = []
    for label, orientation, equation, offset in CASES:
        for n0 in SIZES:
            n = n0 + offset
            _, field, y = _field(n, orientation, equation)
            ref = reference_rhs(field, y)
            diff = float(np.abs(field(0.0, y) - ref).max() / np.abs(ref).max())
            lean_t, ref_t = per_call([lambda f=field, y=y: f(0.0, y),
                                      lambda f=field, y=y: reference_rhs(f, y)], args.repeat)
            rows.append((label, n, lean_t, ref_t, diff, load()))
    lean_call = FlowField.__call__
    periods = {"lean": [], "reference": []}
    for _ in range(max(1, args.repeat // 3)):  # interleaved
        periods["lean"].append(time_period())
        FlowField.__call__ = lambda self, t, y: reference_rhs(self, y)
        try:
            periods["reference"].append(time_period())
        finally:
            FlowField.__call__ = lean_call
    if args.baseline:
        befores.append(baseline_timings(args.baseline.resolve(), args.repeat))

    head = (f"{'case':40s} {'N':>3s} {'lean us':>9s} {'ref us':>9s} {'ref/lean':>8s} "
            f"{'rel diff':>9s}")
    if befores:
        head += f" {'before us':>10s} {'before/lean':>11s}"
    print(head)
    for label, n, lean_t, ref_t, diff, ld in rows:
        row = (f"{label:40s} {n:3d} {lean_t * 1e6:9.1f} {ref_t * 1e6:9.1f} "
               f"{ref_t / lean_t:8.2f} {diff:9.1e}")
        if befores:
            old = min(b["rhs"][f"{label}|{n}"] for b in befores)
            row += f" {old * 1e6:10.1f} {old / lean_t:11.2f}"
        print(row + f"   (load {ld})")
    t_lean = min(r[0] for r in periods["lean"])
    t_ref = min(r[0] for r in periods["reference"])
    p_lean, p_ref = periods["lean"][0][1], periods["reference"][0][1]
    print(f"orbit_period(N = 12 anti extreme, sine-gordon): lean {t_lean:.3f} s, reference rhs "
          f"{t_ref:.3f} s, ref/lean {t_ref / t_lean:.2f}; periods {p_lean!r} / {p_ref!r}, "
          f"difference {abs(p_lean - p_ref):.2e}   (load {load()})")
    if befores:
        t_old = min(b["period_seconds"] for b in befores)
        p_old = befores[0]["period"]
        print(f"orbit_period before ({args.baseline}): {t_old:.3f} s, period {p_old!r}; "
              f"before/lean {t_old / t_lean:.2f}, period difference {abs(p_old - p_lean):.2e}")


if __name__ == "__main__":
    main()
