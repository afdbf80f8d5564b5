r"""Monodromy: complete a partial solution set of a parametric system by loops in parameter space.

Given some solutions of :math:`F(x; p_0) = 0`, track them along a random loop
:math:`p_0 \to p_1 \to p_2 \to p_0` (segments, complex random :math:`p_1, p_2`); the monodromy
action permutes the solutions of an irreducible family transitively, so new solutions appear
until all are found (Duff, Hill, Jensen, Lee, Leykin, Sommars, *Solving polynomial systems via
homotopy continuation and monodromy*, IMA J. Numer. Anal. 39, 2019). Stopping criterion: a
target count, or ``stop_after`` consecutive loops without a new solution (a heuristic that the
trace test of :mod:`kaleidospace.homotopy.witness` then certifies for witness sets).

Examples
--------
>>> import numpy as np
>>> from kaleidospace.homotopy.systems import ParametricSystem
>>> fam = ParametricSystem(lambda x, p: x ** 3 - p, lambda x, p: np.diag(3 * x ** 2),
...                        lambda x, p: -np.ones((1, 1)), 1, 1, 1)
>>> opt = MonodromyOptions(stop_after=20)
>>> r = monodromy_solve(fam, np.array([1.0 + 0j]), [np.array([1.0 + 0j])], opt, seed=2)
>>> len(r.solutions)
3
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .homotopies import ParameterHomotopy
from .systems import ParametricSystem
from .tracker import TrackerOptions, track

__all__ = ["MonodromyOptions", "MonodromyResult", "monodromy_solve"]


@dataclass(frozen=True)
class MonodromyOptions:
    """Tuning of :func:`monodromy_solve`.

    ``max_loops`` loops at most; stop after ``stop_after`` loops without a new solution or
    when ``target_count`` solutions are known; new points count when they differ by more than
    ``dedup_tol`` (relative max norm) from known ones and satisfy ``filter`` (if given).
    ``loop_radius`` scales the random loop points around p0 (relative to 1 + |p0|).
    """

    max_loops: int = 40
    stop_after: int = 5
    target_count: int | None = None
    dedup_tol: float = 1e-7
    loop_radius: float = 3.0
    tracker: TrackerOptions = field(default_factory=TrackerOptions)

    def to_dict(self) -> dict:
        return {"max_loops": self.max_loops, "stop_after": self.stop_after,
                "target_count": self.target_count, "dedup_tol": self.dedup_tol,
                "loop_radius": self.loop_radius, "tracker": self.tracker.to_dict()}


@dataclass
class MonodromyResult:
    """Result of :func:`monodromy_solve`: the ``solutions`` at p0, loop and path statistics."""

    solutions: list[np.ndarray]
    parameters: np.ndarray
    loops: int
    loops_without_new: int
    paths_tracked: int
    paths_failed: int
    seed: int | None
    seconds: float
    history: list[int] = field(default_factory=list)

    def to_dict(self) -> dict:
        return {"n_solutions": len(self.solutions), "loops": self.loops,
                "loops_without_new": self.loops_without_new,
                "paths_tracked": self.paths_tracked, "paths_failed": self.paths_failed,
                "history": self.history, "seed": self.seed, "seconds": self.seconds}


def _is_new(x: np.ndarray, known: list[np.ndarray], tol: float) -> bool:
    return all(np.max(np.abs(x - q)) > tol * (1 + np.max(np.abs(q))) for q in known)


def monodromy_solve(family: ParametricSystem, p0: np.ndarray, start: list[np.ndarray],
                    options: MonodromyOptions | None = None, seed: int | None = 0,
                    accept: Callable[[np.ndarray], bool] | None = None) -> MonodromyResult:
    """Solutions of F(x; p0) = 0 reachable from ``start`` by monodromy loops.

    Parameters
    ----------
    family : ParametricSystem
        Square (or consistent) in x for generic p.
    p0 : ndarray (k,)
        Base parameters (generic complex).
    start : list of ndarray
        Known solutions at p0.
    options : MonodromyOptions
    seed : int
        Seed of the random loops.
    accept : callable x -> bool, optional
        Extra filter of new solutions (e.g. the residual of an unrandomized system).

    Returns
    -------
    MonodromyResult
    """
    opt = options or MonodromyOptions()
    rng = np.random.default_rng(seed)
    tic = time.perf_counter()
    p0 = np.atleast_1d(np.asarray(p0, dtype=complex))
    known: list[np.ndarray] = []
    for x in start:
        if _is_new(np.asarray(x, complex), known, opt.dedup_tol):
            known.append(np.asarray(x, complex))
    loops = quiet = tracked = failed = 0
    history = [len(known)]
    radius = opt.loop_radius * (1 + float(np.max(np.abs(p0))))
    while loops < opt.max_loops and quiet < opt.stop_after:
        if opt.target_count is not None and len(known) >= opt.target_count:
            break
        loops += 1
        k = p0.size
        p1 = p0 + radius * (rng.normal(size=k) + 1j * rng.normal(size=k)) / np.sqrt(2)
        p2 = p0 + radius * (rng.normal(size=k) + 1j * rng.normal(size=k)) / np.sqrt(2)
        legs = [ParameterHomotopy(family, p0, p1), ParameterHomotopy(family, p1, p2),
                ParameterHomotopy(family, p2, p0)]
        found = False
        for x in list(known):
            y = x
            for leg in legs:
                tracked += 1
                r = track(leg, y, 1.0, 0.0, opt.tracker)
                if not r.success:
                    failed += 1
                    y = None
                    break
                y = r.solution
            if y is not None and _is_new(y, known, opt.dedup_tol) and (accept is None
                                                                        or accept(y)):
                known.append(y)
                found = True
        quiet = 0 if found else quiet + 1
        history.append(len(known))
    return MonodromyResult(known, p0, loops, quiet, tracked, failed, seed,
                           time.perf_counter() - tic, history)
