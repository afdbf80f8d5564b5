"""Benchmark: the sweeps `table --n 6:9 --c-grid 9` and `verify --n 6:20`, rows per second.

Each command is run as a user runs it (``python -m kaleidospace ...`` in a fresh process, a
fresh results store, ``--no-progress --json``) from this checkout and, with ``--baseline
PATH``, from a second checkout (e.g. the commit before issue 17) put first on PYTHONPATH; the
ratio baseline / this is printed. Without ``--baseline`` the reference is the time measured on
main before issue 17 and quoted in the issue (2-core machine, idle): table 31 s (93 rows),
verify 4 min 19 s. Each timing is the minimum of ``--repeat`` runs; the load (``uptime``) is
printed with every number, since the machine is shared.

The machine is shared and its speed drifts (the same checkout measured 8.4 s and 13.8 s for
the same in-process table half an hour apart): compare against a baseline checkout run in the
same session (``--baseline``; e.g. ``git worktree add /tmp/base 4218800`` for the start of
issue 17) rather than against the quoted seconds.

Rows: the table's rows; for verify, the claims' computed items (one per claim and N, the
entries of the report's summary).

Run:  python benchmarks/bench_sweeps.py [--baseline /path/to/old/checkout] [--only table]
      OPENBLAS_NUM_THREADS=1 python benchmarks/bench_sweeps.py ...
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
#: seconds measured on main before issue 17 (issue 17, 2-core machine, one BLAS thread)
ISSUE_REFERENCE = {"table": 31.0, "verify": 259.0}
COMMANDS = {"table": ["table", "--n", "6:9", "--c-grid", "9"],
            "verify": ["verify", "--n", "6:20"]}


def load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"{one:.2f} {five:.2f} {fifteen:.2f}"


def blas_state() -> str:
    return "OPENBLAS_NUM_THREADS=" + os.environ.get("OPENBLAS_NUM_THREADS", "unset")


def run(tree: Path, name: str) -> tuple[float, int, dict]:
    """(wall seconds, rows, summary) of one run of command ``name`` from checkout ``tree``."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    with tempfile.TemporaryDirectory() as out:
        cmd = [sys.executable, "-m", "kaleidospace", *COMMANDS[name], "--out", out,
               "--no-progress", "--json"]
        t = time.perf_counter()
        proc = subprocess.run(cmd, env=env, cwd=tree, capture_output=True, text=True,
                              check=False)
        dt = time.perf_counter() - t
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed in {tree}:\n{proc.stderr[-2000:]}")
    summary = json.loads(proc.stdout)
    if name == "table":
        rows = int(summary["rows"])
    else:
        rows = sum(sum(v for v in counts.values() if isinstance(v, int))
                   for counts in summary["summary"].values())
    return dt, rows, summary


def measure(tree: Path, name: str, repeat: int) -> tuple[float, int, list[str]]:
    times, rows, loads = [], 0, []
    for _ in range(repeat):
        loads.append(load())
        dt, rows, _ = run(tree, name)
        times.append(dt)
    return min(times), rows, loads


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, default=None,
                    help="a second checkout to compare with (its root, with kaleidospace/)")
    ap.add_argument("--only", choices=sorted(COMMANDS), default=None)
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    print(f"BLAS threads: {blas_state()}; load at start {load()}")
    for name in [args.only] if args.only else list(COMMANDS):
        t_new, rows, loads = measure(HERE, name, args.repeat)
        line = (f"{' '.join(COMMANDS[name])}: this checkout {t_new:.1f} s, {rows} rows, "
                f"{rows / t_new:.2f} rows/s (load {loads[-1]})")
        if args.baseline is not None:
            t_old, rows_old, loads_old = measure(args.baseline.resolve(), name, args.repeat)
            line += (f"; baseline {args.baseline} {t_old:.1f} s, {rows_old} rows, "
                     f"{rows_old / t_old:.2f} rows/s (load {loads_old[-1]}); "
                     f"speed-up {t_old / t_new:.2f}x")
        else:
            ref = ISSUE_REFERENCE[name]
            line += f"; issue-17 reference {ref:.0f} s on main: ratio {ref / t_new:.2f}x"
        print(line, flush=True)


if __name__ == "__main__":
    main()
