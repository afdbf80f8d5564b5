"""Benchmark: the items of `verify --n A:B` one by one, in process, per check, against a baseline.

Runs verify's phase-2 check items (``anti_fibre``, ``oriented_fibre``, ``critical``, ``image``)
with the seeds the sweep gives them (master seed 0) in one process on one BLAS thread, first
from this checkout, then (``--baseline PATH``) from a second checkout put first on PYTHONPATH
(e.g. ``git worktree add /tmp/base ccc80ff`` for the commit before the verify speed-ups). It
prints the CPU seconds (``time.process_time``: less sensitive than wall time to the other
work on a shared machine) and the wall seconds per check, the ratio baseline / this, and the
largest differences of the results' numbers (``kaleidospace.results.to_jsonable``, timings
left out; a field only one side has is listed as 'only in one'): the speed-ups must not change
any result beyond round-off. The load (``uptime``) is printed with the numbers.

Run:  OPENBLAS_NUM_THREADS=1 python benchmarks/bench_verify_items.py --n 13:20 \\
          [--baseline /tmp/base] [--checks anti_fibre,critical]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]

#: the child process: run the items, write {key: {"seconds", "result"}} as JSON
_CHILD = r"""
import json, sys, time
from kaleidospace.analysis.sweep import item_seed
from kaleidospace.analysis.verify.computations import verify_task
from kaleidospace.analysis.verify.run import _check_items
from kaleidospace.results import to_jsonable
lo, hi, checks, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3].split(","), sys.argv[4]
res = {}
for it in _check_items(list(range(lo, hi + 1)), [], 1, False):
    if it.params["check"] not in checks:
        continue
    t, c = time.perf_counter(), time.process_time()
    r = verify_task(it, item_seed(0, it))
    key = f"{it.params['check']}:{it.n}:{it.orientation}"
    res[key] = {"seconds": time.perf_counter() - t, "cpu_seconds": time.process_time() - c,
                "result": to_jsonable(r)}
json.dump(res, open(out, "w"), default=str)
"""


def _uptime() -> str:
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return "uptime unavailable"


def _run(root: Path, lo: int, hi: int, checks: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(root), OPENBLAS_NUM_THREADS="1",
               OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "items.json"
        subprocess.run([sys.executable, "-c", _CHILD, str(lo), str(hi), checks, str(out)],
                       check=True, cwd=tmp, env=env)
        return json.loads(out.read_text())


def _differences(a, b, path: str = "") -> list[tuple[str, float]]:
    """(path, |a - b|) of the numeric leaves that differ ('inf' where the structure differs)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in set(a) | set(b):
            if "seconds" in k:
                continue
            if k not in a or k not in b:
                out.append((f"{path}/{k}", math.inf))
            else:
                out += _differences(a[k], b[k], f"{path}/{k}")
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [(path, math.inf)]
        return [d for i, (u, v) in enumerate(zip(a, b, strict=True))
                for d in _differences(u, v, f"{path}[{i}]")]
    if isinstance(a, bool) or isinstance(b, bool) or not (
            isinstance(a, (int, float)) and isinstance(b, (int, float))):
        # strings: a timing quoted in a method text is not a difference
        same = a == b or (isinstance(a, str) and isinstance(b, str) and " s)" in a)
        return [] if same else [(path, math.inf)]
    if a == b or (math.isnan(a) and math.isnan(b)):
        return []
    return [(path, abs(a - b))]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", default="13:20", help="N range A:B (default 13:20)")
    ap.add_argument("--checks", default="anti_fibre,oriented_fibre,critical,image")
    ap.add_argument("--baseline", type=Path, help="a second checkout to compare with")
    args = ap.parse_args()
    lo, hi = (int(v) for v in args.n.split(":"))
    runs = {"this": HERE}
    if args.baseline:
        runs["baseline"] = args.baseline.resolve()
    results = {}
    for name, root in runs.items():
        print(f"{name}: {root}  [{_uptime()}]", flush=True)
        results[name] = _run(root, lo, hi, args.checks)
    this = results["this"]
    base = results.get("baseline")
    print(f"\nCPU (wall) seconds per check, N = {lo}..{hi} (in process, one BLAS thread)  "
          f"[{_uptime()}]")
    for check in args.checks.split(","):
        keys = [k for k in this if k.startswith(check + ":")]
        t, tw = (sum(this[k][f] for k in keys) for f in ("cpu_seconds", "seconds"))
        line = f"  {check:15s} {len(keys):3d} items  this {t:7.2f} ({tw:7.2f}) s"
        if base is not None and t:
            tb, tbw = (sum(base[k][f] for k in keys if k in base)
                       for f in ("cpu_seconds", "seconds"))
            line += f"  baseline {tb:7.2f} ({tbw:7.2f}) s  ratio {tb / t:5.2f}"
        print(line)
    if base is None:
        return
    worst = []
    for k in this:
        if k in base:
            worst += [(d, k + p) for p, d in _differences(base[k]["result"], this[k]["result"])]
    other = sorted({where.split(":", 1)[1].split("/", 1)[-1] for d, where in worst
                    if d == math.inf})
    worst = sorted((w for w in worst if w[0] != math.inf), reverse=True)
    print(f"\nlargest result differences (of {len(worst)} differing numbers):")
    for d, where in worst[:8]:
        print(f"  {d:.3g}  {where}")
    if other:
        print("fields that differ otherwise (only in one, or not numbers):", ", ".join(other))


if __name__ == "__main__":
    main()
