r"""Real points of a fibre :math:`\pi_c^{-1}(c) \cap \mathcal M_N^\pm` and random walks on it.

**Sampling** (:func:`sample_fibre`, the one sampler of the package). Points come from three
sources, in this order, until ``samples`` of them are found:

1. ``start_hinges`` given by the caller (e.g. an extreme configuration), projected onto the
   fibre;
2. random starts: start ``k`` draws N hinges independently and uniformly on :math:`S^2` from
   ``numpy.random.default_rng([seed, k])`` and projects them onto the fibre system (eq:DH) with
   c fixed (:func:`kaleidospace.homotopy.projection.project`, minimum-norm Gauss-Newton), up to
   ``max_starts`` of them;
3. ``continuation_starts`` random points of :math:`\mathcal M_N` (start k from
   ``default_rng([seed, 1, k])``, projected with c free) continued in c to the target
   (:func:`continue_in_c`: secant predictor, Newton corrector, adaptive step; a start that
   creeps towards a fold of :math:`\pi_c` short of the target ends failed) -- this reaches
   fibres near the ends of the image of :math:`\pi_c`, where direct projection rarely converges.

The starts of each source run in batches (:func:`kaleidospace.homotopy.projection.project_many`,
:func:`continue_in_c_many`: one stacked evaluation and one batched solve per Newton iteration):
as many starts as points are still wanted, then all the remaining ones after a batch that found
none. The points are considered in start order, so the result is that of running the starts one
by one (up to round-off); a ``numpy.random.Generator`` seed runs them one at a time (its draws
are sequential). At :math:`|c| = 1` every point of the fibre is degenerate
(:math:`b_{n+1} = c\, b_n`, Cauchy-Schwarz), so with ``degenerate="keep"`` or ``"exclude"``
no random or continuation start is run (only the given starts) and the result says why.

A point is accepted when its fibre residual max |F| is at most ``tol`` (default 1e-11); the
same point reached twice (to 1e-9) is kept once. A start that fails is **recorded**, with its
return code, never dropped silently: when c lies outside the image of :math:`\pi_c` (e.g.
c > c*_N for anti-oriented odd N) the fibre is empty and every start fails; the result's
``nonempty`` is then False and ``best_failed_residual`` (the smallest residual any failed start
reached) is the evidence.

**Degenerate points** (:func:`kaleidospace.moduli.degeneracy.degeneracy`: parallel neighbours,
folds, planar or collinear hinges) are handled by ``degenerate``: ``"count"`` (default) returns
and flags them and counts them towards ``samples``; ``"keep"`` returns and flags them but does
not count them (the search goes on for generic points; generic points come first); ``"exclude"``
drops them, counting them under ``failures["degenerate"]`` (random starts for small even N,
oriented, often land on folded configurations b_{n+1} = b_{n-1}, which form components of
larger dimension).

**Random walks** (:func:`fibre_random_walk`). Each step draws a Gaussian vector, projects it onto
the kernel of the fibre Jacobian (minimum-norm solve, O(N)) and then orthogonally to the O(3)
orbit (:func:`fibre_tangent`), scales it to ``step_size`` and projects the predicted point back
onto the fibre. A failed projection halves the step (up to ``max_halvings`` times) and is
counted as a rejection.

Examples
--------
>>> s = sample_fibre(8, "anti", 0.0, samples=2, seed=1)
>>> s.successes, s.nonempty, max(s.residuals) < 1e-12
(2, True, True)
>>> w = fibre_random_walk(s.configurations[0], steps=3, step_size=0.05, seed=2)
>>> len(w.configurations), max(w.residuals) < 1e-12
(4, True)
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..moduli.configuration import Configuration
from ..moduli.degeneracy import degeneracy
from ..moduli.equations import KaleidocycleEquations
from ..moduli.validation import (
    check_c,
    check_finite_array,
    check_n,
    check_orientation,
    check_positive_float,
    check_positive_int,
    check_seed,
)
from ..numerics.hinges import normalise_rows, orbit_basis, random_hinges
from ..results import DETAIL, Result, Status
from .linalg import min_norm_step
from .newton import NewtonOptions
from .projection import project, project_many

__all__ = ["FibreSample", "FibreWalk", "sample_fibre", "continue_in_c", "continue_in_c_many",
           "creeps_to_fold", "fibre_random_walk", "fibre_tangent", "SAMPLING_OPTIONS",
           "ACCEPT_TOL", "DEGENERATE_POLICIES", "FOLD_STEPS", "FOLD_RATIO", "FOLD_MARGIN"]

#: Newton options of the projections (a random start needs more than the default 30 iterations)
SAMPLING_OPTIONS = NewtonOptions(atol=1e-13, max_iters=50)
#: a projected point is accepted when its fibre residual max |F| is at most this
ACCEPT_TOL = 1e-11
#: the fold test of a continuation in c (:func:`creeps_to_fold`): FOLD_STEPS ratios of
#: successive successful increments, each below FOLD_RATIO, and c1 beyond the extrapolated
#: limit by more than FOLD_MARGIN times the distance to it
FOLD_STEPS = 2
FOLD_RATIO = 0.5
FOLD_MARGIN = 10.0
#: the values of ``degenerate`` in :func:`sample_fibre`
DEGENERATE_POLICIES = ("count", "keep", "exclude")


def _seed_arg(seed: object) -> int | np.random.Generator:
    """A numpy Generator, or a seed checked by :func:`check_seed` (any integer >= 0)."""
    return seed if isinstance(seed, np.random.Generator) else check_seed(seed)


def _rng(seed: int | np.random.Generator | None) -> np.random.Generator:
    if isinstance(seed, np.random.Generator):
        return seed
    return np.random.default_rng(None if seed is None else check_seed(seed))


def _seed_value(seed: int | np.random.Generator | None) -> int | None:
    return None if isinstance(seed, np.random.Generator) or seed is None else int(seed)


def _positive_int(value: object, name: str, minimum: int = 1) -> int:
    return check_positive_int(value, name, minimum)


def _start_array(b0: object, n: int, k: int) -> np.ndarray:
    """A given start: a finite (N, 3) array without zero rows (it is normalised)."""
    arr = check_finite_array(b0, f"start_hinges[{k}]")
    if arr.shape != (n, 3):
        raise InvalidInputError(f"start_hinges[{k}] must have shape ({n}, 3), got {arr.shape}")
    if np.any(np.linalg.norm(arr, axis=1) == 0):
        raise InvalidInputError(f"start_hinges[{k}] has a zero row (not a direction)")
    return arr


# ---------------------------------------------------------------------------- continuation
def continue_in_c(hinges: np.ndarray, orientation: str, c0: float, c1: float,
                  tol: float = ACCEPT_TOL, max_solves: int = 80) -> tuple[np.ndarray | None,
                                                                          float]:
    """Continue a point of the fibre at ``c0`` to the fibre at ``c1``.

    Secant predictor in c, Newton corrector on the fibre system, step 0.05 adapted (x1.5 after
    a success up to 0.2, halved after a failure down to 1e-5), a final Newton polish at c1. A
    start also ends failed when, after a failed step, it creeps towards a fold of pi_c short
    of c1 (:func:`creeps_to_fold`).
    Returns (hinges at c1, their fibre residual), or (None, inf) when the continuation fails.
    The one-start form of :func:`continue_in_c_many`.
    """
    b = np.asarray(hinges, dtype=float)
    return continue_in_c_many(b[None], orientation, np.array([float(c0)]), c1, tol,
                              max_solves)[0]


def continue_in_c_many(hinges: np.ndarray, orientation: str, c0: np.ndarray, c1: float,
                       tol: float = ACCEPT_TOL, max_solves: int = 80
                       ) -> list[tuple[np.ndarray | None, float]]:
    """:func:`continue_in_c` of K points at once: ``hinges`` (K, N, 3) on the fibres at
    ``c0`` (K,), all continued to ``c1``. Every start keeps its own c, step size and secant
    (the same rules as one continuation); the corrector solves of the starts still running
    are done together (:func:`~kaleidospace.homotopy.projection.project_many`, each start
    on its own fibre). Returns one (hinges at c1, fibre residual) or (None, inf) per start."""
    bs = np.array(hinges, dtype=float)
    kk, n = bs.shape[0], bs.shape[1]
    c = np.array(c0, dtype=float).reshape(kk)
    c1 = float(c1)
    h = np.full(kk, 0.05)
    prev_b, prev_c = bs.copy(), np.full(kk, np.nan)
    failed = np.zeros(kk, dtype=bool)
    fibre = KaleidocycleEquations(n, orientation, c=c1)
    corrector = NewtonOptions(atol=1e-12, max_iters=8, stagnation_window=2)
    reached: list[list[float]] = [[float(v)] for v in c]   # c after each successful step
    for _ in range(max_solves):
        idx = np.flatnonzero(~failed & (c != c1))
        if idx.size == 0:
            break
        ci, dist = c[idx], np.abs(c1 - c[idx])
        step = np.minimum(h[idx], dist)
        c_next = np.where(step == dist, c1, ci + np.copysign(step, c1 - ci))
        guess = bs[idx].copy()
        sec = np.isfinite(prev_c[idx]) & (prev_c[idx] != ci)
        if sec.any():
            w = (c_next[sec] - ci[sec]) / (ci[sec] - prev_c[idx][sec])
            guess[sec] += (bs[idx][sec] - prev_b[idx][sec]) * w[:, None, None]
        rs = project_many(fibre, guess.reshape(idx.size, -1), corrector,
                          c=np.clip(c_next, -1.0, 1.0))
        for j, i in enumerate(idx.tolist()):
            if rs[j].success:
                prev_b[i], prev_c[i] = bs[i], c[i]
                bs[i], c[i] = normalise_rows(rs[j].x.reshape(n, 3)), c_next[j]
                h[i] = min(1.5 * h[i], 0.2)
                reached[i].append(float(c[i]))
            else:
                h[i] *= 0.5
                failed[i] = h[i] < 1e-5 or creeps_to_fold(reached[i], c1)
    out: list[tuple[np.ndarray | None, float]] = [(None, float("inf"))] * kk
    done = np.flatnonzero(~failed & (c == c1))
    if done.size:
        polish = NewtonOptions(atol=min(tol, 1e-13), max_iters=20)
        for i, r in zip(done.tolist(), project_many(fibre, bs[done].reshape(done.size, -1),
                                                    polish), strict=True):
            if np.all(np.isfinite(r.x)):
                bb = normalise_rows(r.x.reshape(n, 3))
                out[i] = (bb, float(np.max(np.abs(fibre.residual(fibre.join(bb))))))
    return out


def creeps_to_fold(reached: Sequence[float], c1: float) -> bool:
    """True when a continuation towards ``c1`` creeps towards a fold of pi_c short of it: the
    increments of its last :data:`FOLD_STEPS` + 1 successful steps (``reached``: c after each,
    the start first) shrink, each by a factor below :data:`FOLD_RATIO`, and their geometric
    extrapolation ends short of ``c1`` by more than :data:`FOLD_MARGIN` times the distance it
    still predicts. Such a path creeps towards a fold it cannot pass, and halving its step down
    to 1e-5 would only bring it closer (in ``table --n 6:9``, the continuations into empty
    fibres spent half of their solves within 1e-3 of the fold). A heuristic of cost only: on
    the tables checked (501 rows, N = 6..18) no start that reaches c1 meets it, so the results
    are those without it."""
    if len(reached) < FOLD_STEPS + 2:
        return False
    sign = 1.0 if c1 >= reached[-1] else -1.0
    steps = [sign * (b - a) for a, b in zip(reached[-FOLD_STEPS - 2:-1],
                                            reached[-FOLD_STEPS - 1:], strict=True)]
    if min(steps) <= 0:
        return False
    ratios = [b / a for a, b in zip(steps[:-1], steps[1:], strict=True)]
    if max(ratios) >= FOLD_RATIO:
        return False
    ahead = steps[-1] * ratios[-1] / (1.0 - ratios[-1])    # sum of the geometric tail
    return sign * (c1 - reached[-1]) > FOLD_MARGIN * ahead


# ---------------------------------------------------------------------------- sampling
@dataclass
class FibreSample(Result):
    r"""Real points of :math:`\pi_c^{-1}(c) \cap \mathcal M_N^\pm` found by :func:`sample_fibre`.

    ``configurations`` and ``residuals`` (max-abs residual of the fibre system) are aligned;
    ``degenerate`` and ``strata`` hold each point's degeneracy flag and stratum label
    (:attr:`kaleidospace.moduli.degeneracy.Degeneracy.stratum`); ``sources`` says where each
    point came from (``"given"``, ``"random"``, ``"continuation"``). ``starts`` were tried,
    ``successes`` points returned, ``failures`` counts the failed starts by return code
    (:class:`~kaleidospace.homotopy.newton.NewtonCode` values, ``"continuation_failed"``,
    ``"duplicate"``, ``"degenerate"`` for points dropped by ``degenerate="exclude"``).
    ``status``: success when ``requested`` points were found, partial when some, failed when
    none (evidence of an empty fibre, not a proof).
    """

    n: int
    orientation: str
    c: float
    requested: int
    configurations: list[Configuration] = field(metadata=DETAIL)
    residuals: list[float]
    degenerate: list[bool]
    strata: list[str | None]
    sources: list[str]
    starts: int
    successes: int
    failures: dict[str, int]
    best_failed_residual: float
    iterations: list[int]
    atol: float
    tol: float
    max_iters: int
    seconds: float
    degenerate_policy: str = "count"
    notes: list[str] = field(default_factory=list)
    method: str = field(default="uniform random hinges on S^2 (and given starts, and random "
                                "points of M_N continued in c) projected onto the fibre system "
                                "(eq:DH) by minimum-norm Gauss-Newton", kw_only=True)

    derived = ("nonempty", "generic_points")

    @property
    def nonempty(self) -> bool:
        """True when at least one real point was found (False is evidence, not a proof)."""
        return self.successes > 0

    @property
    def generic_points(self) -> int:
        """Number of non-degenerate points found."""
        return sum(1 for d in self.degenerate if not d)


def sample_fibre(n: int, orientation: str, c: float, samples: int,
                 seed: int | np.random.Generator = 0, max_starts: int | None = None,
                 options: NewtonOptions | None = None, *, degenerate: str = "count",
                 start_hinges=(), continuation_starts: int = 0,
                 tol: float = ACCEPT_TOL) -> FibreSample:
    r"""Real points of the fibre :math:`\pi_c^{-1}(c) \cap \mathcal M_N^\pm` (module docstring).

    Parameters
    ----------
    n : int
        Number of hinges N >= 3.
    orientation : {'anti', 'oriented'}
    c : float
        The torsion cosine c = cos(nu) in [-1, 1] of the fibre.
    samples : int
        Number of points wanted (>= 1; generic ones when ``degenerate="keep"``).
    seed : int or numpy.random.Generator
        Random start k uses ``default_rng([seed, k])`` for an int seed (so the points found do
        not depend on ``max_starts``); a Generator is drawn from in order.
    max_starts : int, optional
        Random starts tried at most (default ``3 * samples + 10``; 0 allowed when other sources
        are given).
    options : NewtonOptions, optional
        Default :data:`SAMPLING_OPTIONS` (atol 1e-13, 50 iterations).
    degenerate : {'count', 'keep', 'exclude'}
        How degenerate points are handled (module docstring).
    start_hinges : sequence of (N, 3) arrays
        Starts tried first.
    continuation_starts : int
        Random points of M_N continued in c to the target, tried last (default 0).
    tol : float
        Acceptance bound on the fibre residual (default 1e-11).

    Returns
    -------
    FibreSample

    Raises
    ------
    InvalidInputError
        For bad N, orientation, c, samples, max_starts, degenerate or tol.

    Examples
    --------
    >>> s = sample_fibre(7, "anti", 0.3, samples=1, seed=0, max_starts=3)  # c > c*_7
    >>> s.nonempty, s.failures, s.status.value
    (False, {'max_iters': 3}, 'failed')
    """
    t0 = time.perf_counter()
    n, orientation, c = check_n(n), check_orientation(orientation), check_c(c)
    samples = _positive_int(samples, "samples")
    max_starts = (3 * samples + 10 if max_starts is None
                  else _positive_int(max_starts, "max_starts", 0))
    continuation_starts = _positive_int(continuation_starts, "continuation_starts", 0)
    if degenerate not in DEGENERATE_POLICIES:
        raise InvalidInputError(f"degenerate must be one of {DEGENERATE_POLICIES}, got "
                                f"{degenerate!r}")
    tol = check_positive_float(tol, "tol")
    seed = _seed_arg(seed)
    if isinstance(start_hinges, (str, bytes)):
        raise InvalidInputError("start_hinges must be a sequence of (N, 3) hinge arrays")
    starts_given = [_start_array(b0, n, k) for k, b0 in enumerate(start_hinges)]
    opt = options or SAMPLING_OPTIONS
    gen = seed if isinstance(seed, np.random.Generator) else None
    acc = _Collector(KaleidocycleEquations(n, orientation, c=c), degenerate, tol, opt)
    # the starts of each source run in batches (project_many); a Generator seed is drawn from
    # in order, so its starts run one at a time (the draws then match the sequential order)
    one = gen is not None
    for k0, k1 in _chunks(acc, samples, len(starts_given), one):
        acc.projected([acc.eq.join(normalise_rows(b0)) for b0 in starts_given[k0:k1]],
                      "given", samples)
    if abs(c) == 1.0 and degenerate != "count":
        # |<b_n, b_{n+1}>| = 1 forces b_{n+1} = c b_n (Cauchy-Schwarz): the fibre is the one
        # degenerate point b_n = c^n b_0 (when c^N = s) or empty, so no start can give a
        # generic point; random and continuation starts would only approach that point
        max_starts = continuation_starts = 0
        acc.notes.append("at |c| = 1 every point of the fibre is degenerate (b_{n+1} = c b_n): "
                         "no generic point exists; random and continuation starts not run")
    for k0, k1 in _chunks(acc, samples, max_starts, one):
        acc.projected([random_hinges(n, gen if one else np.random.default_rng([int(seed), k]))
                       .ravel() for k in range(k0, k1)], "random", samples)
    for k0, k1 in _chunks(acc, samples, continuation_starts, one):
        acc.continued([gen if one else np.random.default_rng([int(seed), 1, j])
                       for j in range(k0, k1)], samples)
    return acc.result(samples, _seed_value(seed), time.perf_counter() - t0)


def _chunks(acc: _Collector, samples: int, total: int, one_by_one: bool):
    """The ranges [k0, k1) of a source's ``total`` starts to run together: as many starts as
    points are still wanted, all the remaining ones after a batch that found none (an empty
    fibre costs two batches), or one at a time; stops when ``samples`` points are wanted."""
    k, barren = 0, False
    while k < total and acc.wanted() < samples:
        size = 1 if one_by_one else (total - k if barren else samples - acc.wanted())
        before = acc.wanted()
        k1 = min(total, k + size)
        yield k, k1
        barren = acc.wanted() == before
        k = k1


class _Collector:
    """The points found by :func:`sample_fibre` so far, with the failed starts."""

    def __init__(self, eq: KaleidocycleEquations, degenerate: str, tol: float,
                 options: NewtonOptions):
        self.eq, self.degenerate, self.tol, self.options = eq, degenerate, tol, options
        self.found: list[tuple[Configuration, float, bool, str | None, str, int]] = []
        self.failures: Counter[str] = Counter()
        self.best_failed = float("inf")
        self.starts = 0
        self.notes: list[str] = []

    def wanted(self) -> int:
        """Points that count towards ``samples``."""
        return sum(1 for f in self.found if self.degenerate == "count" or not f[2])

    def consider(self, b: np.ndarray | None, residual: float, code: str, source: str,
                 iterations: int) -> None:
        if b is None or not residual <= self.tol:
            self.failures[code] += 1
            if np.isfinite(residual):
                self.best_failed = min(self.best_failed, residual)
            return
        if any(np.max(np.abs(b - f[0].hinges)) < 1e-9 for f in self.found):
            self.failures["duplicate"] += 1
            return
        cfg = Configuration(b, self.eq.orientation, unit_tol=1e-6)
        flags = degeneracy(cfg)
        if flags.degenerate and self.degenerate == "exclude":
            self.failures["degenerate"] += 1
            return
        self.found.append((cfg, residual, flags.degenerate, flags.stratum, source, iterations))

    def projected(self, x0s: list[np.ndarray], source: str, samples: int) -> None:
        """Project starts onto the fibre together and consider the points reached in order,
        up to the point where ``samples`` are wanted (the later starts count as not run)."""
        eq = self.eq
        cands = []
        for r in project_many(eq, np.array(x0s), self.options):
            if not np.all(np.isfinite(r.x)):
                cands.append((None, float("inf"), r.status.value, source, r.iterations))
                continue
            b = normalise_rows(eq.split(r.x)[0])
            cands.append((b, float(np.max(np.abs(eq.residual(eq.join(b))))), r.status.value,
                          source, r.iterations))
        self._consider_in_order(cands, samples)

    def continued(self, rngs: list[np.random.Generator], samples: int) -> None:
        """Random points of M_N (one per generator) continued in c to the fibre together."""
        n, orientation = self.eq.n, self.eq.orientation
        free = KaleidocycleEquations(n, orientation)
        starts = np.array([free.join(random_hinges(n, rng)) for rng in rngs])
        cands: list = [None] * len(rngs)
        todo, bms, cms = [], [], []
        for j, r in enumerate(project_many(free, starts, NewtonOptions(atol=1e-12,
                                                                       max_iters=40))):
            bm, cm = free.split(r.x)
            if not r.success or not -1.0 <= float(cm) <= 1.0:
                cands[j] = (None, float("inf"), f"m_n_{r.status.value}", "continuation", 0)
            else:
                todo.append(j)
                bms.append(normalise_rows(bm))
                cms.append(float(cm))
        if todo:
            reached = continue_in_c_many(np.array(bms), orientation, np.array(cms),
                                         self.eq.c, self.tol)
            for j, (b, res) in zip(todo, reached, strict=True):
                cands[j] = (b, res, "continuation_failed", "continuation", 0)
        self._consider_in_order(cands, samples)

    def _consider_in_order(self, cands: list, samples: int) -> None:
        for cand in cands:
            if self.wanted() >= samples:
                break
            self.starts += 1
            self.consider(*cand)

    def result(self, samples: int, seed: int | None, seconds: float) -> FibreSample:
        keep = self.degenerate == "keep"
        found = sorted(self.found, key=lambda f: f[2] and keep)   # generic first when kept
        got = self.wanted()
        if not found:
            status = Status.FAILED
            message = (f"no real point of the fibre found in {self.starts} starts; the fibre "
                       f"may be empty (c outside the image of pi_c); smallest residual reached "
                       f"{self.best_failed:.3g}")
        elif got < samples:
            status = Status.PARTIAL
            message = f"only {got} of {samples} requested points in {self.starts} starts"
        else:
            status, message = Status.SUCCESS, ""
        if status is not Status.SUCCESS and self.notes:
            message += "".join(f"; {note}" for note in self.notes)
        ndeg = sum(f[2] for f in found)
        notes = ([f"{ndeg} point(s) are degenerate (see kaleidospace.moduli.degeneracy)"]
                 if ndeg else []) + self.notes
        eq = self.eq
        return FibreSample(n=eq.n, orientation=eq.orientation, c=eq.c, requested=samples,
                           configurations=[f[0] for f in found],
                           residuals=[f[1] for f in found], degenerate=[f[2] for f in found],
                           strata=[f[3] for f in found], sources=[f[4] for f in found],
                           starts=self.starts, successes=len(found),
                           failures=dict(self.failures), best_failed_residual=self.best_failed,
                           iterations=[f[5] for f in found], atol=self.options.atol,
                           tol=self.tol, max_iters=self.options.max_iters, seconds=seconds,
                           degenerate_policy=self.degenerate, notes=notes, status=status,
                           message=message, seed=seed)


# ---------------------------------------------------------------------------- random walk
def fibre_tangent(eq: KaleidocycleEquations, x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Project v onto ker J(x) and orthogonally to the O(3) orbit directions (O(N) work)."""
    jac = eq.jacobian(x)
    w = v - min_norm_step(jac, jac @ v, row_sites=eq.row_sites, col_sites=eq.column_sites)
    q = orbit_basis(eq.split(x)[0])[0]
    return w - q @ (q.T @ w)


@dataclass
class FibreWalk(Result):
    """A random walk on a real fibre (:func:`fibre_random_walk`).

    ``configurations[0]`` is the start; ``residuals`` the fibre residual of each point;
    ``step_lengths`` the length of every accepted tangent step; ``rejected`` the number of
    halvings after failed projections; ``codes`` the Newton return code of every projection.
    ``status``: success when every step was taken, partial when the walk stopped early.
    """

    c: float
    configurations: list[Configuration] = field(metadata=DETAIL)
    residuals: list[float]
    step_lengths: list[float]
    accepted: int
    rejected: int
    codes: list[str]
    step_size: float
    notes: list[str] = field(default_factory=list)
    method: str = field(default="tangent step in ker J_fibre orthogonal to the O(3) orbit, "
                                "then minimum-norm Newton projection onto the fibre",
                        kw_only=True)

    derived = ("completed",)

    @property
    def completed(self) -> bool:
        return self.status.is_success


def fibre_random_walk(configuration: Configuration, steps: int, step_size: float,
                      seed: int | np.random.Generator = 0, max_halvings: int = 6,
                      options: NewtonOptions | None = None) -> FibreWalk:
    r"""Random walk along the real fibre through ``configuration`` (c fixed at its c).

    Parameters
    ----------
    configuration : Configuration
        A point of the fibre (its c is the mean of :math:`\langle b_n, b_{n+1}\rangle`).
    steps : int
        Number of steps (>= 1).
    step_size : float
        Length of each tangent step (in R^{3N}), > 0.
    seed : int or numpy.random.Generator
        Source of the Gaussian directions.
    max_halvings : int
        A step whose projection fails is halved at most this many times; then the walk stops
        with a partial status.
    options : NewtonOptions, optional
        Default :data:`SAMPLING_OPTIONS`.

    Returns
    -------
    FibreWalk
    """
    if not isinstance(configuration, Configuration):
        raise InvalidInputError("fibre_random_walk needs a Configuration")
    if not isinstance(configuration, Configuration):
        raise InvalidInputError(f"configuration must be a Configuration, got "
                                f"{type(configuration).__name__}")
    steps = _positive_int(steps, "steps")
    step_size = check_positive_float(step_size, "step_size")
    max_halvings = check_positive_int(max_halvings, "max_halvings", 0, 60)
    rng = _rng(seed)
    opt = options or SAMPLING_OPTIONS
    c = configuration.mean_dot_product
    eq = KaleidocycleEquations(configuration.n, configuration.orientation, c=c)
    x = np.asarray(configuration.hinges, dtype=float).ravel()
    configs = [configuration]
    residuals = [float(np.max(np.abs(eq.residual(x))))]
    lengths: list[float] = []
    codes: list[str] = []
    rejected = 0
    message = ""
    for _ in range(steps):
        t = fibre_tangent(eq, x, rng.normal(size=x.size))
        tn = float(np.linalg.norm(t))
        if tn < 1e-14:
            message = "the tangent space modulo the orbit is zero: isolated point"
            break
        h = step_size
        for _halving in range(max_halvings + 1):
            res = project(eq, x + h * t / tn, opt, dense=False)
            codes.append(res.status.value)
            if res.success:
                break
            rejected += 1
            h *= 0.5
        else:
            message = f"projection failed after {max_halvings} halvings"
            break
        x = res.x
        configs.append(Configuration(eq.split(x)[0], configuration.orientation))
        residuals.append(float(res.residual))
        lengths.append(h)
    return FibreWalk(c=c, configurations=configs, residuals=residuals, step_lengths=lengths,
                     accepted=len(lengths), rejected=rejected, codes=codes,
                     step_size=step_size, status=Status.PARTIAL if message else Status.SUCCESS,
                     message=message, seed=_seed_value(seed))
