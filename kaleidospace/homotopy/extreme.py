r"""Extreme values of the torsion cosine on M_N: :math:`\pm c^*_N` and the images of pi_c.

Method: from seeded random starts projected onto M_N (minimum-norm Newton, c free), move along
M_N increasing :math:`\sigma c` (:math:`\sigma = \pm 1`) by Levenberg-regularised SQP steps
(projected-gradient steps far away, Newton steps near the critical set), re-projecting after
every step, until the projected gradient vanishes; then polish by Newton on the bordered
Lagrange (KKT) system of :mod:`kaleidospace.homotopy.kkt`
in the gauge modulo O(3) (O(N) per step). A critical point is accepted as a local maximum of
:math:`\sigma c` only when the projected Hessian of the Lagrangian on the tangent space of M_N
is negative semidefinite; its kernel dimension is reported (1 for a Morse-Bott critical circle).
Several starts are run and the agreeing ones counted; the best value is reported together with
``agreeing_starts`` and the spread, never a single local value without that count.

Second, independent method (``"bisection"``): bisection on c with fixed-c feasibility solves
(Gauss-Newton on the fibre system, no multipliers), see
:func:`kaleidospace.homotopy.bisection.extreme_by_bisection`.

High precision: :func:`refine_extreme` runs the same bordered Newton iteration with the residual
evaluated in ``mpmath`` at D digits and the step solved with the double-precision KKT matrix
(mixed-precision iterative refinement; each step gains about 15 digits), and states the residual
and the smallest singular value of the bordered KKT matrix, whose ratio bounds the error.

Orientation and sense (paper, sec:final): for 'anti' the extreme is the maximum c*_N of c on
M_N^-; for 'oriented' and odd N it is the minimum -c*_N on M_N^+. The other ends of the images
are the degenerate values +-1 (all hinges parallel, no curve).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import mpmath
import numpy as np
import scipy.linalg as la
from tqdm import tqdm

from ..errors import InvalidInputError
from ..moduli.configuration import Configuration
from ..moduli.equations import KaleidocycleEquations
from ..moduli.gauge import to_gauge
from ..moduli.validation import (
    check_digits,
    check_n,
    check_orientation,
    check_positive_int,
    check_seed,
    check_vector,
)
from ..numerics.hinges import normalise_rows, random_hinges, resample_hinges
from ..results import DETAIL, Result, Status
from .kkt import (
    KKTSolver,
    bordered_kkt,
    kkt_residual,
    multipliers,
    projected_gradient,
    projected_hessian,
)
from .linalg import single_blas_thread, solve_bordered
from .newton import NewtonOptions
from .projection import MinNormStepper, project

__all__ = ["extreme_sequence", "warm_start", "CriticalPoint", "ExtremeResult", "critical_point",
           "extreme_value", "refine_extreme", "default_sense", "random_start", "AGREEMENT_TOL"]

#: |c| above 1 - this during the ascent: the start runs into a degenerate endpoint c = +-1
DEGENERATE_C_TOL = 1e-6
#: the dense second-order check (projected Hessian) is run up to this N
SECOND_ORDER_MAX_N = 300
#: above this N, random starts are made at CONTINUATION_BASE_N and carried up in N (an
#: ascent at N = 12 takes about half the steps and time of one at N = 50; on N = 25..60, both
#: orientations, 4 seeded starts, the carried starts reach the same c*_N to 1.1e-16 with the same
#: agreeing starts as direct ascents, 1.8x faster; before: 60 and 40)
CONTINUATION_MIN_N = 24
CONTINUATION_BASE_N = 12
#: two starts "agree" when their critical values differ by less than this
AGREEMENT_TOL = 1e-10
#: an ascent trial step leaving M_N by more than this (max |F|) is rejected unprojected
TRIAL_RESIDUAL_MAX = 1.0
#: far from a critical point (|projected gradient| > ASCENT_LOOSE_GRADIENT) the ascent projects
#: its trials onto M_N only to max |F| <= ASCENT_LOOSE_ATOL (the next SQP step, whose
#: right-hand side carries -F, corrects the rest); near one to 1e-12
ASCENT_LOOSE_ATOL = 1e-6
ASCENT_LOOSE_GRADIENT = 1e-4


def default_sense(n: int, orientation: str) -> int:
    """+1 (maximise c) for 'anti', -1 (minimise c) for 'oriented' with odd N."""
    orientation = check_orientation(orientation)
    if orientation == "anti":
        return 1
    if n % 2 == 1:
        return -1
    raise InvalidInputError(
        f"oriented N = {n} is even: pi_c(M_N^+) = [-1, 1] is reached only at degenerate "
        "configurations, there is no non-degenerate extreme; use orientation='anti'"
    )


@dataclass
class CriticalPoint(Result):
    """One critical point of sense * c on M_N found from one start.

    ``x`` gauge unknowns (with c), ``lam`` multipliers. ``status``: success for a converged
    critical point verified to be a local extremum, partial for a converged one that is not
    (or whose second-order check was skipped), failed when the start did not converge (or ran
    into the degenerate endpoint c = +-1).
    """

    c: float
    x: np.ndarray = field(metadata=DETAIL)
    lam: np.ndarray = field(metadata=DETAIL)
    kkt_residual: float
    feasibility_residual: float
    is_local_extremum: bool
    hessian_kernel: int
    hessian_eigenvalues: np.ndarray
    ascent_steps: int
    newton_steps: int
    converged: bool
    degenerate: bool = False
    method: str = field(default="regularised SQP ascent on M_N + bordered KKT Newton (gauge)",
                        kw_only=True)


@dataclass
class ExtremeResult(Result):
    """Extreme value of c on M_N^{orientation} (see module docstring).

    ``c_star`` is the value of c at the extreme (for 'oriented' odd N this is -c*_N);
    ``n_arccos`` is N arccos(c*_N) with c*_N = sense * c_star. ``gauge_point`` holds the gauge
    unknowns (with c) of the representative configuration. ``status``: success when the best
    start is a verified local extremum, partial when it is a critical point whose second-order
    check was skipped (N > SECOND_ORDER_MAX_N) or none was verified, failed when no start
    converged.
    """

    n: int
    orientation: str
    sense: int
    c_star: float
    c_star_digits: str
    residual: float
    feasibility_residual: float
    starts: int
    agreeing_starts: int
    spread: float
    start_values: list[float]
    local_extremum: bool | None  # None: second-order check not run (N > SECOND_ORDER_MAX_N)
    hessian_kernel: int
    hessian_eigenvalues: list[float]
    seconds: float
    configuration: Configuration | None = field(default=None, kw_only=True, metadata=DETAIL)
    multipliers: np.ndarray | None = field(default=None, kw_only=True, metadata=DETAIL)
    gauge_point: np.ndarray | None = field(default=None, kw_only=True, metadata=DETAIL)
    digits: int = 16
    error_bound: float | None = None
    sigma_min: float | None = None
    notes: list[str] = field(default_factory=list)

    derived = ("c_star_n", "n_arccos")

    @property
    def c_star_n(self) -> float:
        """c*_N >= 0 (the paper's constant)."""
        return self.sense * self.c_star

    @property
    def n_arccos(self) -> float:
        return float(self.n * np.arccos(self.c_star_n))


# ---------------------------------------------------------------------------- helpers
def _project(eq: KaleidocycleEquations, x: np.ndarray, atol: float = 1e-13,
             stepper: MinNormStepper | None = None, f0: np.ndarray | None = None):
    """Minimum-norm Newton onto {F = 0} (25 iterations); ``stepper`` reuses workspaces,
    ``f0`` is F(x) when known."""
    return project(eq, x, NewtonOptions(atol=atol, max_iters=25), stepper=stepper, f0=f0)


def random_start(eq: KaleidocycleEquations, rng: np.random.Generator) -> np.ndarray | None:
    """A point of M_N (gauge unknowns of ``eq``) from random hinges away from the degenerate
    ends |c| = 1, or None when 20 random starts fail to project."""
    full = KaleidocycleEquations(eq.n, eq.orientation)
    for _ in range(20):
        res = _project(full, full.join(random_hinges(eq.n, rng)))
        if not res.success:
            continue
        bb, c = full.split(res.x)
        if abs(c) > 1 - 1e-6:
            continue
        canon, _ = to_gauge(bb)
        return eq.join(canon, c)
    return None


def _sqp_ascent(eq, x, sense, max_iters=200, grad_tol=1e-9, mu=1.0):
    """Levenberg-regularised SQP ascent of sense*c on M_N.

    Each step solves the symmetric system [[H(lam) + mu I, J^T], [J, 0]] [dx; lam'] =
    [sense e_c; -F] -- the maximiser of the quadratic model of the Lagrangian shifted by -mu on
    the linearised constraints -- then re-projects onto M_N. Large mu gives a projected-gradient
    step of length ~ 1/mu, small mu the Newton step; mu shrinks after an accepted step (sense*c
    increased) and grows after a rejected one; a trial with max |F| > TRIAL_RESIDUAL_MAX is
    rejected without projecting it. While the projected gradient is larger than
    ASCENT_LOOSE_GRADIENT the trials are projected only to ASCENT_LOOSE_ATOL (a Newton step or
    two less per trial; the increase of c is then tested with that slack), near a critical
    point to 1e-12. The KKT matrix, the projections and the
    projected gradients are factored in place in the structured workspaces of one
    :class:`~kaleidospace.homotopy.kkt.KKTSolver` and one
    :class:`~kaleidospace.homotopy.projection.MinNormStepper` for the whole ascent.
    Returns (x, lam, steps, |projected gradient|).
    """
    kkt = KKTSolver(eq)
    stepper = MinNormStepper(eq, dense=False)
    k = x.size
    c = x[-1]
    # F(x) and J(x)'s values at the current point, each evaluated once per accepted point
    # (the KKT factorisations after rejected trials and the projected gradient reuse them)
    fx, jv = eq.residual(x), eq.jacobian_values(x)
    lam, g = projected_gradient(eq, x, sense, stepper.solver, jac_values=jv)
    gn = float(np.linalg.norm(g))
    rhs = np.zeros(k + eq.n_equations)
    steps = 0
    while steps < max_iters:
        steps += 1
        if gn < grad_tol:
            break
        rhs[:k] = 0.0
        rhs[k - 1] = sense
        rhs[k:] = -fx
        try:
            sol = kkt.factor(x, lam, mu, rhs=rhs, jac_values=jv)
        except (np.linalg.LinAlgError, ValueError):
            mu *= 4.0
            continue
        xt = x + sol[:k]
        loose = gn > ASCENT_LOOSE_GRADIENT
        atol, slack = (ASCENT_LOOSE_ATOL, 10 * ASCENT_LOOSE_ATOL) if loose else (1e-12, 0.0)
        # a trial that the linearisation leaves far off M_N is rejected before its projection
        # (which would cost 7-11 Newton steps and rarely gains): as a failed projection; the
        # projection starts from the residual computed for that test
        ft = eq.residual(xt) if np.all(np.isfinite(xt)) else None
        trial = (_project(eq, xt, atol=atol, stepper=stepper, f0=ft)
                 if ft is not None and float(np.max(np.abs(ft))) <= TRIAL_RESIDUAL_MAX
                 else None)
        if (trial is not None and trial.success and abs(trial.x[-1]) < 1
                and sense * (trial.x[-1] - c) > -1e-15 - slack):
            x, c = trial.x, trial.x[-1]
            fx, jv = eq.residual(x), eq.jacobian_values(x)
            lam, g = projected_gradient(eq, x, sense, stepper.solver, jac_values=jv)
            gn = float(np.linalg.norm(g))
            mu = max(mu / 3.0, 1e-8)
        else:
            mu *= 4.0
            if mu > 1e12:
                break
    return x, lam, steps, gn


def _slice_vector(eq, rng):
    r = rng.normal(size=eq.n_unknowns)
    r[-1] = 0.0  # never slice along c
    return r / np.linalg.norm(r)


def _kkt_newton(eq, x, lam, sense, r, max_iters=30, tol=1e-14):
    """Newton on the bordered KKT system (slice r), factored in place by a bordered
    :class:`~kaleidospace.homotopy.kkt.KKTSolver`; J(x) is evaluated once per iteration for
    both the residual and the matrix. Returns (x, lam, residual, iterations, converged)."""
    z = np.concatenate([x, lam])
    k = x.size
    res = np.inf
    solver = KKTSolver(eq, border=True)
    rhs = np.zeros(z.size + 1)
    for it in range(1, max_iters + 1):
        jv = eq.jacobian_values(z[:k])
        g = kkt_residual(eq, z[:k], z[k:], sense, jv)
        res = float(np.max(np.abs(g)))
        if res <= tol:
            return z[:k], z[k:], res, it - 1, True
        rhs[:-1] = -g
        try:
            dz = solver.factor(z[:k], z[k:], 0.0, r, rhs, jv)[:-1]
        except (np.linalg.LinAlgError, ValueError):
            return z[:k], z[k:], res, it, False
        if not np.all(np.isfinite(dz)):
            return z[:k], z[k:], res, it, False
        z = z + dz
        if np.linalg.norm(dz) < 1e-15 * (1 + np.linalg.norm(z)):
            g = kkt_residual(eq, z[:k], z[k:], sense)
            res = float(np.max(np.abs(g)))
            return z[:k], z[k:], res, it, res < 1e-12
    g = kkt_residual(eq, z[:k], z[k:], sense)
    res = float(np.max(np.abs(g)))
    return z[:k], z[k:], res, max_iters, res <= 1e-12


def _failed_point(c: float, x: np.ndarray, lam: np.ndarray, res: float, eq, steps: int,
                  its: int, message: str, degenerate: bool = False) -> CriticalPoint:
    feas = float(np.max(np.abs(eq.residual(x)))) if np.all(np.isfinite(x)) else float("inf")
    return CriticalPoint(float(c), x, lam, res, feas, False, 0, np.zeros(0), steps, its, False,
                         degenerate=degenerate, status=Status.FAILED, message=message)


def critical_point(n: int, orientation: str, sense: int, x0: np.ndarray | None = None,
                   rng: np.random.Generator | None = None, max_ascent: int = 300,
                   max_escapes: int = 3, second_order_check: bool = True,
                   warm_polish: bool = False) -> CriticalPoint:
    """One critical point of sense * c on M_N^{orientation} from one start.

    ``x0`` (gauge unknowns incl. c) or a random start from ``rng``. ``warm_polish``: ``x0`` is
    already close to the extreme (a warm start); try the KKT polish before any ascent. A saddle
    is left along the direction of positive curvature of the Lagrangian (at most
    ``max_escapes`` times).
    """
    rng = rng or np.random.default_rng(0)
    eq = KaleidocycleEquations(n, orientation, gauge=True)
    warm = x0 is not None and warm_polish
    if x0 is None:
        x0 = random_start(eq, rng)
        if x0 is None:
            return _failed_point(np.nan, np.full(eq.n_unknowns, np.nan),
                                 np.zeros(eq.n_equations), np.inf, eq, 0, 0,
                                 "no real point of M_N found from 20 random starts")
    r = _slice_vector(eq, rng)
    x = np.asarray(x0, dtype=float)
    steps = its_total = 0
    point = None
    for escape in range(max_escapes + 1):
        if escape == 0 and warm:
            # a warm start (e.g. from a neighbouring N) is polished directly; the second-order
            # check below still decides whether it is accepted as a local extremum
            lam, _ = projected_gradient(eq, x, sense)
            gn = float("nan")
        else:
            x, lam, more, gn = _sqp_ascent(eq, x, sense, max_ascent)
            steps += more
        if abs(x[-1]) > 1 - DEGENERATE_C_TOL:
            return _failed_point(x[-1], x, lam, np.inf, eq, steps, its_total,
                                 f"degenerate endpoint: c -> {np.sign(x[-1]):+.0f} (hinges "
                                 "become parallel, the curve degenerates)", degenerate=True)
        xk, lamk, res, its, ok = _kkt_newton(eq, x, lam, sense, r, max_iters=20)
        its_total += its
        if (not ok or abs(xk[-1]) >= 1) and escape == 0 and warm:
            continue
        if not ok or abs(xk[-1]) >= 1:
            return _failed_point(x[-1], x, lam, res, eq, steps, its_total,
                                 f"KKT Newton did not converge (|projected gradient| {gn:.2g})")
        feas = float(np.max(np.abs(eq.residual(xk))))
        if not (second_order_check and n <= SECOND_ORDER_MAX_N):
            return CriticalPoint(float(xk[-1]), xk, lamk, res, feas, True, -1, np.zeros(0),
                                 steps, its_total, True, status=Status.PARTIAL,
                                 message=f"second-order check skipped (N > {SECOND_ORDER_MAX_N}):"
                                         " local extremum not verified")
        ph = projected_hessian(eq, xk, lamk, sense)
        is_max = ph.is_local_max
        point = CriticalPoint(float(xk[-1]), xk, lamk, res, feas, is_max, ph.kernel_dimension,
                              ph.eigenvalues, steps, its_total, True,
                              status=Status.SUCCESS if is_max else Status.PARTIAL,
                              message=(f"reached after {escape} saddle escape(s)"
                                       if is_max and escape else
                                       "" if is_max else
                                       "critical point is not a local extremum"))
        if is_max:
            return point
        # a saddle: leave it along the direction of positive curvature of the Lagrangian
        x = _project(eq, xk + 1e-2 * ph.escape_direction * rng.choice([-1.0, 1.0]),
                     atol=1e-12).x
    return point


def _configuration(eq: KaleidocycleEquations, x: np.ndarray) -> Configuration:
    return Configuration(normalise_rows(eq.split(x)[0]), eq.orientation)


def extreme_value(n: int, orientation: str = "anti", starts: int = 4, seed: int = 0,
                  sense: int | None = None, digits: int | None = None,
                  x0: np.ndarray | None = None) -> ExtremeResult:
    """The extreme value of c on M_N^{orientation} with a representative configuration.

    Parameters
    ----------
    n : int
        N >= 6 (for N <= 5 there are no non-degenerate Kaleidocycles; see
        :func:`kaleidospace.homotopy.images.small_n_check`).
    orientation : {'anti', 'oriented'}
    starts : int
        Number of seeded random starts (default 4).
    seed : int
        Master seed; start k uses ``numpy.random.default_rng([seed, k])``.
    sense : +1, -1 or None
        Maximise (+1) or minimise (-1) c; default :func:`default_sense`.
    digits : int or None
        Refine to this many significant digits with mpmath (:func:`refine_extreme`).
    x0 : gauge unknowns, optional
        An extra warm start (e.g. from a neighbouring N), tried first.

    The small dense linear algebra runs on one BLAS thread
    (:func:`~kaleidospace.homotopy.linalg.single_blas_thread`).

    Examples
    --------
    >>> r = extreme_value(7, "anti", starts=2)
    >>> r.agreeing_starts == r.starts and r.residual < 1e-13
    True
    """
    t0 = time.perf_counter()
    with single_blas_thread():
        return _extreme_value(n, orientation, starts, seed, sense, digits, x0, t0)


def _extreme_value(n: int, orientation: str, starts: int, seed: int, sense: int | None,
                   digits: int | None, x0: np.ndarray | None, t0: float) -> ExtremeResult:
    n = check_n(n)
    orientation = check_orientation(orientation)
    if n < 6:
        raise InvalidInputError(f"N = {n}: there are no non-degenerate Kaleidocycles for N <= 5")
    if sense is None:
        sense = default_sense(n, orientation)
    if sense not in (1, -1):
        raise InvalidInputError(f"sense must be +1 or -1, got {sense!r}")
    starts = check_positive_int(starts, "starts", 0 if x0 is not None else 1)
    seed = check_seed(seed)
    if digits is not None:
        digits = check_digits(digits)
    eq = KaleidocycleEquations(n, orientation, gauge=True)
    if x0 is not None:
        x0 = check_vector(x0, eq.n_unknowns, "x0")
    points: list[CriticalPoint] = []
    if x0 is not None:
        points.append(critical_point(n, orientation, sense, x0=x0,
                                     rng=np.random.default_rng([seed, 10**6]), warm_polish=True))
    carried = n > CONTINUATION_MIN_N
    for k in range(int(starts)):
        rng = np.random.default_rng([seed, k])
        if carried:
            points.append(_carried_start(n, orientation, sense, rng))
        else:
            points.append(critical_point(n, orientation, sense, rng=rng))
    good = [p for p in points if p.converged and p.is_local_extremum and p.kkt_residual < 1e-10]
    degenerate = sum(p.degenerate for p in points)
    notes = []
    status, message = Status.SUCCESS, ""
    if not good:
        good = [p for p in points if p.converged]
        status, message = Status.PARTIAL, "no start reached a verified local extremum"
        notes.append(message)
    if not good:
        reasons = sorted({p.message for p in points})
        return _failed_extreme(n, orientation, sense, points, seed, t0,
                               "no start converged to a critical point: " + "; ".join(reasons))
    best = max(good, key=lambda p: sense * p.c)
    values = [p.c for p in points]
    agreeing = sum(1 for p in good if abs(p.c - best.c) < AGREEMENT_TOL)
    finite = [v for v in values if np.isfinite(v)]
    spread = float(max(finite) - min(finite)) if finite else float("nan")
    if degenerate:
        notes.append(f"{degenerate} start(s) ran into a degenerate endpoint c = +-1")
    if best.hessian_kernel < 0:
        status = Status.PARTIAL
        message = (f"second-order check skipped (N > {SECOND_ORDER_MAX_N}): the critical "
                   "point is not verified to be a local extremum")
        notes.append(message)
    if agreeing < len(points):
        notes.append(f"{len(points) - agreeing} of {len(points)} starts ended elsewhere: "
                     + ", ".join(f"{v:.15g}" for v in values))
    if carried and starts:
        notes.append(f"each random start was made at N = {_carry_base(n, orientation)} and carried "
                     f"to N = {n} by continuation in N (doubling N, resampled warm starts, "
                     "KKT polish, second-order check up to N = "
                     f"{SECOND_ORDER_MAX_N})")
    result = ExtremeResult(
        n=n, orientation=orientation, sense=sense, c_star=best.c, c_star_digits=repr(best.c),
        configuration=_configuration(eq, best.x), multipliers=best.lam,
        residual=best.kkt_residual, feasibility_residual=best.feasibility_residual,
        starts=len(points), agreeing_starts=agreeing, spread=spread, start_values=values,
        local_extremum=best.is_local_extremum if best.hessian_kernel >= 0 else None,
        hessian_kernel=best.hessian_kernel,
        hessian_eigenvalues=[float(v) for v in best.hessian_eigenvalues[:6]],
        seconds=0.0, gauge_point=best.x, notes=notes, status=status, message=message,
        method="regularised SQP ascent on M_N + bordered KKT Newton (gauge mod O(3))",
        seed=seed)
    if digits is not None and digits > 16:
        result = refine_extreme(result, digits)
    return dataclasses.replace(result, seconds=time.perf_counter() - t0)


def _failed_extreme(n: int, orientation: str, sense: int, points: list[CriticalPoint],
                    seed: int, t0: float, message: str) -> ExtremeResult:
    values = [p.c for p in points]
    return ExtremeResult(
        n=n, orientation=orientation, sense=sense, c_star=float("nan"), c_star_digits="nan",
        configuration=None, multipliers=np.zeros(0), residual=float("inf"),
        feasibility_residual=float("inf"), starts=len(points), agreeing_starts=0,
        spread=float("nan"), start_values=values, local_extremum=None, hessian_kernel=0,
        hessian_eigenvalues=[], seconds=time.perf_counter() - t0, gauge_point=np.zeros(0),
        notes=[message], status=Status.FAILED, message=message, seed=seed,
        method="regularised SQP ascent on M_N + bordered KKT Newton (gauge mod O(3))")


def _carry_base(n: int, orientation: str) -> int:
    """Starting N of the continuation in N: CONTINUATION_BASE_N (one more when an oriented odd
    N must stay odd)."""
    base = CONTINUATION_BASE_N
    return base + 1 if (orientation == "oriented" and n % 2 == 1 and base % 2 == 0) else base


def _carried_start(n: int, orientation: str, sense: int,
                   rng: np.random.Generator) -> CriticalPoint:
    """A random start made at a small N and carried to N by continuation in N."""
    m = _carry_base(n, orientation)
    point = critical_point(m, orientation, sense, rng=rng)
    eq_n = KaleidocycleEquations(n, orientation, gauge=True)
    while m < n:
        if not point.converged:
            return _failed_point(np.nan, np.full(eq_n.n_unknowns, np.nan),
                                 np.zeros(eq_n.n_equations), np.inf, eq_n, point.ascent_steps,
                                 point.newton_steps, f"continuation in N stopped at N = {m}: "
                                 f"{point.message}")
        eq_m = KaleidocycleEquations(m, orientation, gauge=True)
        cfg = _configuration(eq_m, point.x)
        m_next = min(2 * m, n)
        if orientation == "oriented" and n % 2 == 1 and m_next % 2 == 0:
            m_next += 1
        m_next = min(m_next, n)
        base = cfg.involution() if (orientation == "oriented" and m % 2 == 1) else cfg
        b = resample_hinges(base.hinges, base.sign, m_next)
        if base is not cfg:
            b = b * ((-1.0) ** np.arange(m_next))[:, None]
        full = KaleidocycleEquations(m_next, orientation)
        proj = _project(full, full.join(b))
        if not proj.success:
            return _failed_point(np.nan, np.full(eq_n.n_unknowns, np.nan),
                                 np.zeros(eq_n.n_equations), np.inf, eq_n, point.ascent_steps,
                                 point.newton_steps,
                                 f"continuation in N failed at N = {m_next} (projection)")
        bb, c = full.split(proj.x)
        eq_next = KaleidocycleEquations(m_next, orientation, gauge=True)
        point = critical_point(m_next, orientation, sense, x0=eq_next.join(to_gauge(bb)[0], c),
                               rng=rng, warm_polish=True)
        m = m_next
    return point


# ---------------------------------------------------------------------------- precision
def refine_extreme(result: ExtremeResult, digits: int, max_iters: int = 12) -> ExtremeResult:
    """Refine an :class:`ExtremeResult` to ``digits`` significant digits with mpmath.

    Mixed-precision Newton on the bordered KKT system: residual in mpmath at ``digits + 10``
    working digits, step from the double-precision bordered KKT matrix. Stops when the
    max-abs residual is below 10^-(digits+2). ``error_bound`` = residual / sigma_min of the
    bordered KKT matrix (first-order bound on the distance to the solution on the slice, hence
    on |c - c*|).
    """
    digits = int(digits)
    if digits < 1:
        raise InvalidInputError(f"digits must be >= 1, got {digits}")
    n, orientation, sense = result.n, result.orientation, result.sense
    eq = KaleidocycleEquations(n, orientation, gauge=True)
    if result.configuration is None:
        raise InvalidInputError("refine_extreme needs a result with its configuration")
    x = result.gauge_point
    if x is None:
        canon, _ = to_gauge(np.asarray(result.configuration.hinges))
        x = eq.join(canon, result.c_star)
    lam = result.multipliers
    if lam is None:
        lam = multipliers(eq, x, sense)[0]
    lam = np.asarray(lam, dtype=float)
    k = x.size
    rng = np.random.default_rng([result.seed, 7])
    r = _slice_vector(eq, rng)
    with mpmath.workdps(digits + 10):
        z = np.array([mpmath.mpf(float(v)) for v in np.concatenate([x, lam])], dtype=object)
        r_mp = np.array([mpmath.mpf(float(v)) for v in r], dtype=object)
        zf = np.concatenate([x, lam])
        bk, sites = bordered_kkt(eq, zf[:k], zf[k:], r)
        z0_slice = (r_mp * z[:k]).sum()
        res = None
        for _ in range(max_iters):
            g = kkt_residual(eq, z[:k], z[k:], sense)
            slice_res = (r_mp * z[:k]).sum() - z0_slice
            res = max(abs(v) for v in g)
            if res < mpmath.mpf(10) ** (-(digits + 2)):
                break
            rhs = -np.array([float(v) for v in g] + [float(slice_res)])
            dz = solve_bordered(bk, rhs, sites)[:-1]
            z = z + np.array([mpmath.mpf(float(v)) for v in dz], dtype=object)
        dense = bk.toarray() if bk.shape[0] <= 1500 else None
        sigma = float(la.svdvals(dense)[-1]) if dense is not None else None
        c_mp = z[k - 1]
        c_str = mpmath.nstr(c_mp, digits, strip_zeros=False)
        res_f = float(res)
    return dataclasses.replace(
        result, c_star=float(c_mp), c_star_digits=c_str, digits=digits, residual=res_f,
        sigma_min=sigma, error_bound=(res_f / sigma) if sigma else None,
        method=result.method + f"; mpmath mixed-precision refinement to {digits} digits",
        gauge_point=np.array([float(v) for v in z[:k]]))


# ---------------------------------------------------------------------------- continuation in N
def warm_start(result: ExtremeResult, n_new: int) -> np.ndarray | None:
    """Gauge unknowns of M_{n_new} near the extreme of ``result`` (resampled + projected).

    For oriented odd N the resampling goes through the involution (b_n -> (-1)^n b_n), which
    maps the oriented extreme to the anti-oriented one, and back; n_new must then be odd.
    """
    cfg = result.configuration
    flip = cfg.orientation == "oriented" and cfg.n % 2 == 1
    if flip and n_new % 2 == 0:
        raise InvalidInputError("an oriented odd-N extreme can only warm-start odd N")
    base = cfg.involution() if flip else cfg
    b = resample_hinges(base.hinges, base.sign, n_new)
    if flip:
        b = b * ((-1.0) ** np.arange(n_new))[:, None]
    full = KaleidocycleEquations(n_new, cfg.orientation)
    res = _project(full, full.join(b))
    if not res.success:
        return None
    bb, c = full.split(res.x)
    eq = KaleidocycleEquations(n_new, cfg.orientation, gauge=True)
    return eq.join(to_gauge(bb)[0], c)


def extreme_sequence(ns, orientation: str = "anti", starts: int = 0, seed: int = 0,
                     progress: bool = False) -> list[ExtremeResult]:
    """Extremes for a range of N by continuation in N (each warm-started from the previous).

    With ``starts = 0`` each N uses only the warm start (method "continuation in N"); with
    ``starts = K`` K random starts are added and agreement is counted as in
    :func:`extreme_value`. The first N always uses max(starts, 2) random starts.
    """
    with single_blas_thread():
        return _extreme_sequence(ns, orientation, starts, seed, progress)


def _extreme_sequence(ns, orientation: str, starts: int, seed: int,
                      progress: bool) -> list[ExtremeResult]:
    ns = sorted(check_n(v) for v in ns)
    out: list[ExtremeResult] = []
    prev: ExtremeResult | None = None
    iterator = tqdm(ns, desc=f"extreme {orientation}", file=None) if progress else ns
    for n in iterator:
        x0 = None
        if prev is not None:
            try:
                x0 = warm_start(prev, n)
            except InvalidInputError:
                x0 = None
        k = starts if x0 is not None else max(starts, 2)
        r = extreme_value(n, orientation, starts=k, seed=seed, x0=x0)
        if x0 is not None and starts == 0:
            r = dataclasses.replace(r, method=f"continuation in N (warm start from N = {prev.n})"
                                              " + bordered KKT Newton")
        out.append(r)
        if r.configuration is not None and r.local_extremum is not False and r.residual < 1e-10:
            prev = r
    return out
