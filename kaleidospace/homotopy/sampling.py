r"""Real points of a fibre :math:`\pi_c^{-1}(c) \cap \mathcal M_N^\pm` and random walks on it.

**Sampling** (:func:`sample_fibre`). Start ``k`` draws N hinges independently and uniformly on
:math:`S^2` from ``numpy.random.default_rng([seed, k])`` and projects them onto the fibre
system (eq:DH) with c fixed by the minimum-norm Gauss-Newton corrector
:func:`~kaleidospace.homotopy.newton.newton` (O(N) structured steps: the equation and unknown
*sites* of :class:`~kaleidospace.moduli.equations.KaleidocycleEquations` are passed). Starts are
drawn until ``samples`` of them converge or ``max_starts`` were tried. A start that does not
converge is **recorded**, with its return code, never dropped silently: when c lies outside the
image of :math:`\pi_c` (e.g. c > c*_N for anti-oriented odd N) the fibre is empty and every start
fails; :attr:`FibreSample.nonempty` is then False and :attr:`FibreSample.best_failed_residual`
(the smallest residual any failed start reached) is the evidence. Newton's linear solve can
raise ``LinAlgError`` at a singular start; such starts are counted under the code
``"singular_step"``.

**Degenerate points** (:func:`degeneracy`) are flagged, not removed: neighbouring hinges
parallel (:math:`b_{n+1} = \pm b_n`, then :math:`b_{n+1} \times b_n = 0` and the Darboux curve
(eqn:Darboux_form) is undefined), folds (:math:`b_{n+1} = b_{n-1}`: the tangents
:math:`T_n = -T_{n-1}` and the curve runs back on itself), planar configurations (a
reflection of O(3) fixes them, so the reflection of the gauge is ambiguous; the orbit is still
3-dimensional) and collinear ones (all :math:`b_n = \pm u`: the rotations about u fix them and
the orbit has dimension 2).

**Random walks** (:func:`fibre_random_walk`). Each step draws a Gaussian vector, projects it onto
the kernel of the fibre Jacobian (minimum-norm solve, O(N)) and then orthogonally to the O(3)
orbit directions :math:`(w \times b_n)_n` (w = e_1, e_2, e_3), scales it to ``step_size`` and
projects the predicted point back onto the fibre by Newton. A failed projection halves the step
(up to ``max_halvings`` times) and is counted as a rejection.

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
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..moduli.configuration import Configuration
from ..moduli.curve import DEGENERATE_CROSS_TOL
from ..moduli.equations import KaleidocycleEquations
from ..moduli.gauge import orbit_basis, orbit_directions, random_hinges
from ..moduli.validation import check_c, check_n, check_orientation
from .linalg import min_norm_step
from .newton import NewtonOptions, NewtonResult, newton

__all__ = ["FibreSample", "FibreWalk", "sample_fibre", "fibre_random_walk", "fibre_tangent",
           "degeneracy", "random_hinges", "orbit_directions", "DEGENERACY_TOL",
           "SAMPLING_OPTIONS"]

#: tolerance of :func:`degeneracy`: |b_n x b_{n+1}|, |b_{n+1} - b_{n-1}| and the third singular
#: value of the hinge matrix below this count as zero
DEGENERACY_TOL = 1e-8

#: Newton options of the projections (a random start needs more than the default 30 iterations)
SAMPLING_OPTIONS = NewtonOptions(atol=1e-13, max_iters=50)

#: return code of a start at which the linear solve of a Newton step raised LinAlgError
SINGULAR_STEP = "singular_step"


# ---------------------------------------------------------------------------- helpers
def _rng(seed: int | np.random.Generator | None) -> np.random.Generator:
    if isinstance(seed, np.random.Generator):
        return seed
    return np.random.default_rng(seed)


def _seed_value(seed: int | np.random.Generator | None) -> int | None:
    return None if isinstance(seed, np.random.Generator) or seed is None else int(seed)


def _project(eq: KaleidocycleEquations, x0: np.ndarray,
             options: NewtonOptions) -> tuple[NewtonResult | None, str]:
    """Newton from x0 with O(N) steps; (result, code), result None on a singular solve."""
    try:
        res = newton(eq.residual, eq.jacobian, x0, options,
                     row_sites=eq.row_sites, col_sites=eq.column_sites)
    except np.linalg.LinAlgError:
        return None, SINGULAR_STEP
    return res, res.code.value


def degeneracy(configuration: Configuration, tol: float = DEGENERACY_TOL) -> dict:
    r"""Flags of the degenerate situations of a configuration, with the measured margins.

    Parameters
    ----------
    configuration : Configuration
    tol : float
        A margin below ``tol`` (default :data:`DEGENERACY_TOL` = 1e-8) raises its flag.

    Returns
    -------
    dict
        ``parallel_neighbours`` (:math:`\min_n |b_n \times b_{n+1}| <` tol, i.e.
        :math:`b_{n+1} = \pm b_n`; indices in ``parallel_at``), ``fold`` (:math:`\min_n
        |b_{n+1} - b_{n-1}| <` tol, indices n in ``fold_at``), ``curve_undefined`` (the Darboux
        curve cannot be built: some :math:`|b_n \times b_{n-1}|` below
        :data:`kaleidospace.moduli.curve.DEGENERATE_CROSS_TOL` = 1e-12), ``planar`` (third
        singular value of the hinge matrix < tol: a reflection fixes the configuration),
        ``collinear`` (second singular value < tol: all :math:`b_n = \pm u`, the orbit has
        dimension 2), ``degenerate`` (any of the above), the margins ``min_cross``,
        ``min_fold_distance``, ``planarity``, ``collinearity`` and ``tol``. Indices use the
        periodic extension :math:`b_N = s b_0`.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(6) * np.pi / 3
    >>> cfg = Configuration(np.stack([np.cos(t), np.sin(t), 0 * t], axis=1), "oriented")
    >>> f = degeneracy(cfg)
    >>> f["planar"], f["fold"], f["parallel_neighbours"]
    (True, False, False)
    """
    b = np.asarray(configuration.hinges, dtype=float)
    s = configuration.sign
    nxt = np.vstack([b[1:], s * b[:1]])          # b_{n+1}, n = 0..N-1
    prv = np.vstack([s * b[-1:], b[:-1]])        # b_{n-1}
    cross = np.linalg.norm(np.cross(b, nxt), axis=1)
    fold = np.linalg.norm(nxt - prv, axis=1)
    hinge_sv = np.linalg.svd(b, compute_uv=False)
    planarity, collinearity = float(hinge_sv[2]), float(hinge_sv[1])
    flags = {
        "parallel_neighbours": bool(cross.min() < tol),
        "parallel_at": [int(i) for i in np.flatnonzero(cross < tol)],
        "fold": bool(fold.min() < tol),
        "fold_at": [int(i) for i in np.flatnonzero(fold < tol)],
        "curve_undefined": bool(cross.min() < DEGENERATE_CROSS_TOL),
        "planar": bool(planarity < tol),
        "collinear": bool(collinearity < tol),
        "min_cross": float(cross.min()),
        "min_fold_distance": float(fold.min()),
        "planarity": planarity,
        "collinearity": collinearity,
        "tol": float(tol),
    }
    flags["degenerate"] = bool(flags["parallel_neighbours"] or flags["fold"]
                               or flags["curve_undefined"] or flags["planar"]
                               or flags["collinear"])
    return flags


# ---------------------------------------------------------------------------- sampling
@dataclass
class FibreSample:
    r"""Real points of :math:`\pi_c^{-1}(c) \cap \mathcal M_N^\pm` found by :func:`sample_fibre`.

    ``configurations`` and ``residuals`` (max-abs residual of the fibre system) are aligned;
    ``degenerate`` holds the ``degenerate`` flag of :func:`degeneracy` for each of them.
    ``starts`` were tried, ``successes`` converged, ``failures`` counts the others by return
    code (:class:`~kaleidospace.homotopy.newton.NewtonCode` values, ``"singular_step"``, or
    ``"degenerate"`` for converged points dropped by ``exclude_degenerate``).
    """

    n: int
    orientation: str
    c: float
    requested: int
    configurations: list[Configuration]
    residuals: list[float]
    degenerate: list[bool]
    starts: int
    successes: int
    failures: dict[str, int]
    best_failed_residual: float
    iterations: list[int]
    seed: int | None
    atol: float
    max_iters: int
    seconds: float
    exclude_degenerate: bool = False
    method: str = ("uniform random hinges on S^2, projected onto the fibre system (eq:DH) "
                   "by minimum-norm Gauss-Newton with O(N) structured steps")
    notes: list[str] = field(default_factory=list)

    @property
    def nonempty(self) -> bool:
        """True when at least one real point was found (False is evidence, not a proof)."""
        return self.successes > 0

    def to_dict(self, configurations: bool = False) -> dict:
        out = {"n": self.n, "orientation": self.orientation, "c": self.c,
               "requested": self.requested, "nonempty": self.nonempty,
               "starts": self.starts, "successes": self.successes,
               "failures": dict(self.failures), "residuals": list(self.residuals),
               "degenerate": list(self.degenerate),
               "best_failed_residual": self.best_failed_residual,
               "iterations": list(self.iterations), "seed": self.seed, "atol": self.atol,
               "max_iters": self.max_iters, "seconds": self.seconds,
               "exclude_degenerate": self.exclude_degenerate, "method": self.method,
               "notes": list(self.notes)}
        if configurations:
            out["configurations"] = [cfg.to_dict() for cfg in self.configurations]
        return out


def sample_fibre(n: int, orientation: str, c: float, samples: int,
                 seed: int | np.random.Generator = 0, max_starts: int | None = None,
                 options: NewtonOptions | None = None,
                 exclude_degenerate: bool = False) -> FibreSample:
    r"""Real points of the fibre :math:`\pi_c^{-1}(c) \cap \mathcal M_N^\pm` from random starts.

    Parameters
    ----------
    n : int
        Number of hinges N >= 3.
    orientation : {'anti', 'oriented'}
    c : float
        The torsion cosine c = cos(nu) in [-1, 1] of the fibre.
    samples : int
        Number of converged points wanted (>= 1).
    seed : int or numpy.random.Generator
        Start k uses ``default_rng([seed, k])`` for an int seed (so the points found do not
        depend on ``max_starts``); a Generator is drawn from in order.
    max_starts : int, optional
        Give up after this many starts (default ``3 * samples + 10``).
    options : NewtonOptions, optional
        Default :data:`SAMPLING_OPTIONS` (atol 1e-13, 50 iterations).
    exclude_degenerate : bool
        False (default): degenerate points (:func:`degeneracy`) are returned and flagged in
        :attr:`FibreSample.degenerate`. True: they are not returned but counted in
        ``failures["degenerate"]`` (random starts for small even N, oriented, often land on
        folded configurations b_{n+1} = b_{n-1}, which form components of larger dimension).

    Returns
    -------
    FibreSample

    Raises
    ------
    InvalidInputError
        For bad N, orientation, c, samples or max_starts.

    Examples
    --------
    >>> s = sample_fibre(7, "anti", 0.3, samples=1, seed=0, max_starts=3)  # c > c*_7
    >>> s.nonempty, s.failures
    (False, {'max_iters': 3})
    """
    t0 = time.perf_counter()
    n = check_n(n)
    orientation = check_orientation(orientation)
    c = check_c(c)
    samples = _positive_int(samples, "samples")
    max_starts = 3 * samples + 10 if max_starts is None else _positive_int(max_starts,
                                                                           "max_starts")
    opt = options or SAMPLING_OPTIONS
    eq = KaleidocycleEquations(n, orientation, c=c)
    gen = seed if isinstance(seed, np.random.Generator) else None
    configs: list[Configuration] = []
    residuals: list[float] = []
    degenerate: list[bool] = []
    iterations: list[int] = []
    failures: Counter[str] = Counter()
    best_failed = float("inf")
    notes: list[str] = []
    starts = 0
    while len(configs) < samples and starts < max_starts:
        rng = gen if gen is not None else np.random.default_rng([int(seed), starts])
        starts += 1
        res, code = _project(eq, random_hinges(n, rng).ravel(), opt)
        if res is None or not res.success:
            failures[code] += 1
            if res is not None and np.isfinite(res.residual):
                best_failed = min(best_failed, res.residual)
            continue
        b, _ = eq.split(res.x)
        try:
            cfg = Configuration(b, orientation)
        except InvalidInputError:  # unreachable below atol 1e-8, kept as a recorded failure
            failures["not_unit"] += 1
            continue
        is_degenerate = degeneracy(cfg)["degenerate"]
        if is_degenerate and exclude_degenerate:
            failures["degenerate"] += 1
            continue
        configs.append(cfg)
        residuals.append(float(res.residual))
        degenerate.append(is_degenerate)
        iterations.append(int(res.iterations))
    if not configs:
        notes.append(f"no real point of the fibre found in {starts} starts; the fibre may be "
                     f"empty (c outside the image of pi_c); smallest residual reached "
                     f"{best_failed:.3g}")
    elif len(configs) < samples:
        notes.append(f"only {len(configs)} of {samples} requested points in {starts} starts")
    if any(degenerate):
        notes.append(f"{sum(degenerate)} point(s) are degenerate (see degeneracy())")
    return FibreSample(n=n, orientation=orientation, c=c, requested=samples,
                       configurations=configs, residuals=residuals, degenerate=degenerate,
                       starts=starts, successes=len(configs), failures=dict(failures),
                       best_failed_residual=best_failed, iterations=iterations,
                       seed=_seed_value(seed), atol=opt.atol, max_iters=opt.max_iters,
                       seconds=time.perf_counter() - t0,
                       exclude_degenerate=bool(exclude_degenerate), notes=notes)


def _positive_int(value: object, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or int(value) < 1:
        raise InvalidInputError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


# ---------------------------------------------------------------------------- random walk
def fibre_tangent(eq: KaleidocycleEquations, x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Project v onto ker J(x) and orthogonally to the O(3) orbit directions (O(N) work)."""
    jac = eq.jacobian(x)
    w = v - min_norm_step(jac, jac @ v, row_sites=eq.row_sites, col_sites=eq.column_sites)
    q = orbit_basis(eq.split(x)[0])
    return w - q @ (q.T @ w)


@dataclass
class FibreWalk:
    """A random walk on a real fibre (:func:`fibre_random_walk`).

    ``configurations[0]`` is the start; ``residuals`` the fibre residual of each point;
    ``step_lengths`` the length of every accepted tangent step; ``rejected`` the number of
    halvings after failed projections; ``codes`` the Newton return code of every projection.
    """

    c: float
    configurations: list[Configuration]
    residuals: list[float]
    step_lengths: list[float]
    accepted: int
    rejected: int
    codes: list[str]
    completed: bool
    step_size: float
    seed: int | None
    method: str = ("tangent step in ker J_fibre orthogonal to the O(3) orbit, then "
                   "minimum-norm Newton projection onto the fibre")
    notes: list[str] = field(default_factory=list)

    def to_dict(self, configurations: bool = False) -> dict:
        out = {"c": self.c, "residuals": list(self.residuals),
               "step_lengths": list(self.step_lengths), "accepted": self.accepted,
               "rejected": self.rejected, "codes": list(self.codes),
               "completed": self.completed, "step_size": self.step_size, "seed": self.seed,
               "method": self.method, "notes": list(self.notes)}
        if configurations:
            out["configurations"] = [cfg.to_dict() for cfg in self.configurations]
        return out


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
        with ``completed = False``.
    options : NewtonOptions, optional
        Default :data:`SAMPLING_OPTIONS`.

    Returns
    -------
    FibreWalk
    """
    if not isinstance(configuration, Configuration):
        raise InvalidInputError("fibre_random_walk needs a Configuration")
    steps = _positive_int(steps, "steps")
    step_size = float(step_size)
    if not np.isfinite(step_size) or step_size <= 0:
        raise InvalidInputError(f"step_size must be a positive number, got {step_size!r}")
    rng = _rng(seed)
    opt = options or SAMPLING_OPTIONS
    c = float(np.mean(configuration.dot_products))
    eq = KaleidocycleEquations(configuration.n, configuration.orientation, c=c)
    x = np.asarray(configuration.hinges, dtype=float).ravel()
    configs = [configuration]
    residuals = [float(np.max(np.abs(eq.residual(x))))]
    lengths: list[float] = []
    codes: list[str] = []
    rejected = 0
    notes: list[str] = []
    completed = True
    for _ in range(steps):
        t = fibre_tangent(eq, x, rng.normal(size=x.size))
        tn = float(np.linalg.norm(t))
        if tn < 1e-14:
            notes.append("the tangent space modulo the orbit is zero: isolated point")
            completed = False
            break
        h = step_size
        for _halving in range(max_halvings + 1):
            res, code = _project(eq, x + h * t / tn, opt)
            codes.append(code)
            if res is not None and res.success:
                break
            rejected += 1
            h *= 0.5
        else:
            notes.append(f"projection failed after {max_halvings} halvings")
            completed = False
            break
        x = res.x
        b, _ = eq.split(x)
        configs.append(Configuration(b, configuration.orientation))
        residuals.append(float(res.residual))
        lengths.append(h)
    return FibreWalk(c=c, configurations=configs, residuals=residuals, step_lengths=lengths,
                     accepted=len(lengths), rejected=rejected, codes=codes,
                     completed=completed, step_size=step_size, seed=_seed_value(seed),
                     notes=notes)
