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
(Gauss-Newton on the fibre system, no multipliers), see :func:`extreme_by_bisection`.

High precision: :func:`refine_extreme` runs the same bordered Newton iteration with the residual
evaluated in ``mpmath`` at D digits and the step solved with the double-precision KKT matrix
(mixed-precision iterative refinement; each step gains about 15 digits), and states the residual
and the smallest singular value of the bordered KKT matrix, whose ratio bounds the error.

Orientation and sense (paper, sec:final): for 'anti' the extreme is the maximum c*_N of c on
M_N^-; for 'oriented' and odd N it is the minimum -c*_N on M_N^+. The other ends of the images
are the degenerate values +-1 (all hinges parallel, no curve).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import mpmath
import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

from ..errors import InvalidInputError
from ..moduli.configuration import Configuration
from ..moduli.equations import KaleidocycleEquations
from ..moduli.gauge import random_hinges, to_gauge
from ..moduli.validation import check_n, check_orientation
from .kkt import (
    bordered_kkt,
    hessian_of_lagrangian,
    kkt_residual,
    kkt_sites,
)
from .linalg import solve_bordered
from .newton import NewtonOptions, newton

__all__ = ["extreme_sequence", "resample_hinges", "warm_start", "CriticalPoint", "ExtremeResult",
           "critical_point", "extreme_value",
           "extreme_configuration", "refine_extreme", "extreme_by_bisection", "default_sense",
           "AGREEMENT_TOL"]

#: |c| above 1 - this during the ascent: the start runs into a degenerate endpoint c = +-1
DEGENERATE_C_TOL = 1e-6
#: the dense second-order check (projected Hessian) is run up to this N
SECOND_ORDER_MAX_N = 300
#: above this N, random starts are made at CONTINUATION_BASE_N and carried up in N
CONTINUATION_MIN_N = 60
CONTINUATION_BASE_N = 40
#: two starts "agree" when their critical values differ by less than this
AGREEMENT_TOL = 1e-10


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
class CriticalPoint:
    """One critical point of sense * c on M_N found from one start."""

    c: float
    x: np.ndarray  # gauge unknowns (incl. c)
    lam: np.ndarray
    kkt_residual: float
    feasibility_residual: float
    is_local_extremum: bool
    hessian_kernel: int
    hessian_eigenvalues: np.ndarray
    ascent_steps: int
    newton_steps: int
    converged: bool
    message: str = ""
    degenerate: bool = False


@dataclass
class ExtremeResult:
    """Extreme value of c on M_N^{orientation} (see module docstring).

    ``c_star`` is the value of c at the extreme (for 'oriented' odd N this is -c*_N); ``n_arccos``
    is N arccos(|c_star|)... precisely N * arccos(c*_N) with c*_N = sense * c_star.
    """

    n: int
    orientation: str
    sense: int
    c_star: float
    c_star_digits: str
    configuration: Configuration
    multipliers: np.ndarray
    residual: float
    feasibility_residual: float
    starts: int
    agreeing_starts: int
    spread: float
    start_values: list[float]
    local_extremum: bool | None  # None: second-order check not run (N > SECOND_ORDER_MAX_N)
    hessian_kernel: int
    hessian_eigenvalues: list[float]
    method: str
    seconds: float
    seed: int
    digits: int = 16
    error_bound: float | None = None
    sigma_min: float | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def c_star_n(self) -> float:
        """c*_N >= 0 (the paper's constant)."""
        return self.sense * self.c_star

    @property
    def n_arccos(self) -> float:
        return float(self.n * np.arccos(self.c_star_n))

    def to_dict(self, configuration: bool = False) -> dict:
        out = {"n": self.n, "orientation": self.orientation,
               "sense": "max" if self.sense == 1 else "min",
               "c_star": self.c_star_digits, "c_star_float": self.c_star,
               "n_arccos": self.n_arccos, "residual": self.residual,
               "feasibility_residual": self.feasibility_residual, "starts": self.starts,
               "agreeing_starts": self.agreeing_starts, "spread": self.spread,
               "start_values": self.start_values, "local_extremum": self.local_extremum,
               "hessian_kernel": self.hessian_kernel,
               "hessian_eigenvalues": self.hessian_eigenvalues, "method": self.method,
               "seconds": self.seconds, "seed": self.seed, "digits": self.digits,
               "error_bound": self.error_bound, "sigma_min": self.sigma_min,
               "notes": self.notes}
        if configuration:
            out["configuration"] = self.configuration.to_dict()
        return out


# ---------------------------------------------------------------------------- helpers
def _project(eq: KaleidocycleEquations, x: np.ndarray, atol: float = 1e-13):
    return newton(eq.residual, eq.jacobian, x, NewtonOptions(atol=atol, max_iters=25),
                  row_sites=eq.row_sites, col_sites=eq.column_sites)


def _random_start(eq: KaleidocycleEquations, rng: np.random.Generator) -> np.ndarray | None:
    """A point of M_N (gauge unknowns) from random hinges, or None when Newton fails."""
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


def _augmented_multipliers(eq, x, sense):
    """Least-squares multipliers: argmin |J^T lam - sense e_c|."""
    j = eq.jacobian(x)
    m, k = j.shape
    aug = sp.bmat([[sp.identity(k), j.T], [j, -1e-24 * sp.identity(m)]], format="csr")
    rhs = np.zeros(k + m)
    rhs[k - 1] = sense
    sol = solve_bordered(aug, rhs, np.concatenate([eq.column_sites, eq.row_sites]))
    return sol[k:], sol[:k]  # lam, projected gradient


def _sqp_ascent(eq, x, sense, max_iters=200, grad_tol=1e-9, mu=1.0):
    """Levenberg-regularised SQP ascent of sense*c on M_N.

    Each step solves the symmetric system [[H(lam) + mu I, J^T], [J, 0]] [dx; lam'] =
    [sense e_c; -F] -- the maximiser of the quadratic model of the Lagrangian shifted by -mu on
    the linearised constraints -- then re-projects onto M_N. Large mu gives a projected-gradient
    step of length ~ 1/mu, small mu the Newton step; mu shrinks after an accepted step (sense*c
    increased) and grows after a rejected one. Returns (x, lam, steps, |projected gradient|).
    """
    sites = kkt_sites(eq)
    k = x.size
    c = x[-1]
    lam, g = _augmented_multipliers(eq, x, sense)
    gn = float(np.linalg.norm(g))
    steps = 0
    while steps < max_iters:
        steps += 1
        if gn < grad_tol:
            break
        j = eq.jacobian(x)
        h = hessian_of_lagrangian(eq, lam) + mu * sp.identity(k)
        kk = sp.bmat([[h, j.T], [j, None]], format="csr")
        rhs = np.concatenate([np.zeros(k), -eq.residual(x)])
        rhs[k - 1] = sense
        try:
            sol = solve_bordered(kk, rhs, sites)
        except (np.linalg.LinAlgError, ValueError):
            mu *= 4.0
            continue
        dx = sol[:k]
        trial = _project(eq, x + dx, atol=1e-12) if np.all(np.isfinite(dx)) else None
        if (trial is not None and trial.success and abs(trial.x[-1]) < 1
                and sense * (trial.x[-1] - c) > -1e-15):
            x, c = trial.x, trial.x[-1]
            lam, g = _augmented_multipliers(eq, x, sense)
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
    z = np.concatenate([x, lam])
    k = x.size
    res = np.inf
    for it in range(1, max_iters + 1):
        g = kkt_residual(eq, z[:k], z[k:], sense)
        res = float(np.max(np.abs(g)))
        if res <= tol:
            return z[:k], z[k:], res, it - 1, True
        bk, sites = bordered_kkt(eq, z[:k], z[k:], r)
        try:
            dz = solve_bordered(bk, np.append(-g, 0.0), sites)[:-1]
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


def second_order(eq: KaleidocycleEquations, x: np.ndarray, lam: np.ndarray, sense: int,
                 rtol: float = 1e-7) -> tuple[bool, int, np.ndarray]:
    """Projected Hessian of L = sense*c - lam.F on ker J (gauge coordinates, dense).

    Returns (is local max of sense*c, kernel dimension, eigenvalues descending).
    A local maximum needs every eigenvalue <= 0 up to the relative tolerance ``rtol``.
    """
    j = eq.jacobian_dense(x)
    _, s, vt = la.svd(j)
    rank = int(np.sum(s > 1e-10 * s[0]))
    z = vt[rank:].T
    hl = -hessian_of_lagrangian(eq, lam).toarray()
    ev, vecs = np.linalg.eigh(z.T @ hl @ z)
    ev, vecs = ev[::-1], vecs[:, ::-1]
    second_order.last_escape = z @ vecs[:, 0] if ev.size else None
    # relative to the size of the Hessian itself (the projected one may vanish, e.g. N = 6)
    scale = max(float(np.max(np.abs(hl))), 1e-300)
    kernel = int(np.sum(np.abs(ev) <= rtol * scale))
    is_max = bool(np.all(ev <= rtol * scale))
    return is_max, kernel, ev


def critical_point(n: int, orientation: str, sense: int, x0: np.ndarray | None = None,
                   rng: np.random.Generator | None = None, max_ascent: int = 300,
                   max_escapes: int = 3, second_order_check: bool = True,
                   warm_polish: bool = False) -> CriticalPoint:
    """One critical point of sense * c on M_N^{orientation} from one start.

    ``x0`` (gauge unknowns incl. c) or a random start from ``rng``. ``warm_polish``: ``x0`` is
    already close to the extreme (a warm start); try the KKT polish before any ascent.
    """
    rng = rng or np.random.default_rng(0)
    eq = KaleidocycleEquations(n, orientation, gauge=True)
    warm = x0 is not None and warm_polish
    if x0 is None:
        x0 = _random_start(eq, rng)
        if x0 is None:
            return CriticalPoint(np.nan, np.zeros(eq.n_unknowns), np.zeros(eq.n_equations),
                                 np.inf, np.inf, False, 0, np.zeros(0), 0, 0, False,
                                 "no real point of M_N found from 20 random starts")
    r = _slice_vector(eq, rng)
    x = np.asarray(x0, dtype=float)
    steps = its_total = 0
    point = None
    for escape in range(max_escapes + 1):
        if escape == 0 and warm:
            # a warm start (e.g. from a neighbouring N) is polished directly; the second-order
            # check below still decides whether it is accepted as a local extremum
            lam, _ = _augmented_multipliers(eq, x, sense)
            gn = float("nan")
        else:
            x, lam, more, gn = _sqp_ascent(eq, x, sense, max_ascent)
            steps += more
        if abs(x[-1]) > 1 - DEGENERATE_C_TOL:
            feas = float(np.max(np.abs(eq.residual(x))))
            return CriticalPoint(float(x[-1]), x, lam, np.inf, feas, False, 0, np.zeros(0),
                                 steps, its_total, False,
                                 f"degenerate endpoint: c -> {np.sign(x[-1]):+.0f} (hinges "
                                 "become parallel, the curve degenerates)", degenerate=True)
        xk, lamk, res, its, ok = _kkt_newton(eq, x, lam, sense, r, max_iters=20)
        its_total += its
        if (not ok or abs(xk[-1]) >= 1) and escape == 0 and warm:
            continue
        if not ok or abs(xk[-1]) >= 1:
            feas = float(np.max(np.abs(eq.residual(x))))
            return CriticalPoint(float(x[-1]), x, lam, res, feas, False, 0, np.zeros(0), steps,
                                 its_total, False,
                                 f"KKT Newton did not converge (|projected gradient| {gn:.2g})")
        check = second_order_check and n <= SECOND_ORDER_MAX_N
        is_max, kern, ev = (second_order(eq, xk, lamk, sense) if check
                            else (True, -1, np.zeros(0)))
        feas = float(np.max(np.abs(eq.residual(xk))))
        point = CriticalPoint(float(xk[-1]), xk, lamk, res, feas, is_max, kern, ev, steps,
                              its_total, True,
                              "" if is_max else "critical point is not a local extremum")
        if not check:
            point.message = (f"second-order check skipped (N > {SECOND_ORDER_MAX_N}): "
                             "local extremum not verified")
            return point
        if is_max:
            if escape:
                point.message = f"reached after {escape} saddle escape(s)"
            return point
        # a saddle: leave it along the direction of positive curvature of the Lagrangian
        direction = second_order.last_escape
        x = _project(eq, xk + 1e-2 * direction * rng.choice([-1.0, 1.0]), atol=1e-12).x
    return point


def _configuration(eq: KaleidocycleEquations, x: np.ndarray) -> Configuration:
    b, _ = eq.split(x)
    return Configuration(b / np.linalg.norm(b, axis=1)[:, None], eq.orientation)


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

    Examples
    --------
    >>> r = extreme_value(7, "anti", starts=2)
    >>> r.agreeing_starts == r.starts and r.residual < 1e-13
    True
    """
    t0 = time.perf_counter()
    n = check_n(n)
    orientation = check_orientation(orientation)
    if n < 6:
        raise InvalidInputError(f"N = {n}: there are no non-degenerate Kaleidocycles for N <= 5")
    if sense is None:
        sense = default_sense(n, orientation)
    if sense not in (1, -1):
        raise InvalidInputError(f"sense must be +1 or -1, got {sense!r}")
    if int(starts) < 0 or (int(starts) == 0 and x0 is None):
        raise InvalidInputError(f"starts must be >= 1, got {starts!r}")
    eq = KaleidocycleEquations(n, orientation, gauge=True)
    points: list[CriticalPoint] = []
    if x0 is not None:
        points.append(critical_point(n, orientation, sense, x0=np.asarray(x0, dtype=float),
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
    if not good:
        good = [p for p in points if p.converged] or points
        notes.append("no start reached a verified local extremum")
    best = max(good, key=lambda p: sense * p.c)
    values = [p.c for p in points]
    agreeing = sum(1 for p in good if abs(p.c - best.c) < AGREEMENT_TOL)
    finite = [v for v in values if np.isfinite(v)]
    spread = float(max(finite) - min(finite)) if finite else float("nan")
    if degenerate:
        notes.append(f"{degenerate} start(s) ran into a degenerate endpoint c = +-1")
    if best.hessian_kernel < 0:
        notes.append(f"second-order check skipped (N > {SECOND_ORDER_MAX_N}): the critical "
                     "point is not verified to be a local extremum")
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
        method="regularised SQP ascent on M_N + bordered KKT Newton (gauge mod O(3))",
        seconds=0.0, seed=seed, notes=notes)
    result._x = best.x  # gauge unknowns, for refinement
    if digits is not None and digits > 16:
        result = refine_extreme(result, digits)
    result.seconds = time.perf_counter() - t0
    return result


def _carry_base(n: int, orientation: str) -> int:
    """Starting N of the continuation in N: 40 (41 when an oriented odd N must stay odd)."""
    base = CONTINUATION_BASE_N
    return base + 1 if (orientation == "oriented" and n % 2 == 1 and base % 2 == 0) else base


def _carried_start(n: int, orientation: str, sense: int,
                   rng: np.random.Generator) -> CriticalPoint:
    """A random start made at a small N and carried to N by continuation in N."""
    m = _carry_base(n, orientation)
    point = critical_point(m, orientation, sense, rng=rng)
    while m < n and point.converged:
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
            point.converged = False
            point.message = f"continuation in N failed at N = {m_next} (projection)"
            break
        bb, c = full.split(proj.x)
        eq_next = KaleidocycleEquations(m_next, orientation, gauge=True)
        point = critical_point(m_next, orientation, sense, x0=eq_next.join(to_gauge(bb)[0], c),
                               rng=rng, warm_polish=True)
        m = m_next
    return point


def extreme_configuration(n: int, orientation: str = "anti", seed: int = 0,
                          starts: int = 2) -> ExtremeResult:
    """Shortcut: :func:`extreme_value` with the default sense (anti: max, oriented odd: min)."""
    return extreme_value(n, orientation, starts=starts, seed=seed)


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
    x = getattr(result, "_x", None)
    if x is None:
        canon, _ = to_gauge(np.asarray(result.configuration.hinges))
        x = eq.join(canon, result.c_star)
    lam = np.asarray(result.multipliers, dtype=float)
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
    result.c_star = float(c_mp)
    result.c_star_digits = c_str
    result.digits = digits
    result.residual = res_f
    result.sigma_min = sigma
    result.error_bound = (res_f / sigma) if sigma else None
    result.method += f"; mpmath mixed-precision refinement to {digits} digits"
    result._x = np.array([float(v) for v in z[:k]])
    return result


# ---------------------------------------------------------------------------- bisection
def _fibre_feasible(n, orientation, c, start_b, rng, tol=1e-12, tries=2, max_iters=20):
    eq = KaleidocycleEquations(n, orientation, c=c)
    best = np.inf
    best_b = None
    for t in range(tries):
        b = start_b + (0 if t == 0 else 1e-3 * t) * rng.normal(size=start_b.shape)
        b = b / np.linalg.norm(b, axis=1)[:, None]
        opts = NewtonOptions(atol=tol, max_iters=max_iters, stagnation_window=4)
        res = newton(eq.residual, eq.jacobian, eq.join(b), opts,
                     row_sites=eq.row_sites, col_sites=eq.column_sites)
        if res.residual < best:
            best = res.residual
            best_b = eq.split(res.x)[0]
        if res.success:
            return True, best, best_b
    return False, best, best_b


def extreme_by_bisection(n: int, orientation: str, bracket: tuple[float, float],
                         start: Configuration, tol: float = 1e-12, seed: int = 0,
                         max_iter: int = 60) -> dict:
    """Second, independent method: bisection on c with fixed-c feasibility solves.

    ``bracket = (feasible c, infeasible c)`` (in either order of size); ``start`` a configuration
    near the extreme fibre used to seed Gauss-Newton on the fibre system (no multipliers, no
    KKT). The feasible side keeps the last feasible configuration as the next seed, perturbed
    by 1e-3 when Newton fails from it. Returns a dict with the estimate, final bracket width,
    the number of feasibility solves and the method.
    """
    rng = np.random.default_rng(seed)
    lo, hi = float(bracket[0]), float(bracket[1])
    b = np.asarray(start.hinges, dtype=float)
    ok, res, bb = _fibre_feasible(n, orientation, lo, b, rng)
    if not ok:
        raise InvalidInputError(f"bracket end c = {lo} is not feasible (residual {res:.3g})")
    b = bb
    solves = 1
    for _ in range(max_iter):
        if abs(hi - lo) < tol:
            break
        mid = 0.5 * (lo + hi)
        # seed: the feasible point moved towards the critical circle
        ok, res, bb = _fibre_feasible(n, orientation, mid, b, rng)
        solves += 1
        if ok:
            lo, b = mid, bb
        else:
            hi = mid
    return {"c": 0.5 * (lo + hi), "feasible": lo, "infeasible": hi, "width": abs(hi - lo),
            "solves": solves, "method": "bisection on c, Gauss-Newton feasibility of the fibre"}


# ---------------------------------------------------------------------------- continuation in N
def resample_hinges(b: np.ndarray, sign: int, n_new: int) -> np.ndarray:
    """Trigonometric resampling of a hinge sequence to ``n_new`` hinges.

    The sequence is extended to its natural period (N for oriented, 2N with b_{n+N} = -b_n for
    anti-oriented), interpolated by the FFT and normalised. Used as a warm start from a
    neighbouring N (extreme Kaleidocycles converge to a smooth limit curve, conjecture 1.5).
    """
    b = np.asarray(b, dtype=float)
    seq = b if sign == 1 else np.vstack([b, -b])
    period, period_new = seq.shape[0], (n_new if sign == 1 else 2 * n_new)
    spec = np.fft.rfft(seq, axis=0)
    m = min(spec.shape[0], period_new // 2 + 1)
    new_spec = np.zeros((period_new // 2 + 1, 3), dtype=complex)
    new_spec[:m] = spec[:m]
    if period % 2 == 0 and m == spec.shape[0] and period_new > period:
        new_spec[m - 1] *= 0.5  # split the Nyquist term of the old grid
    out = np.fft.irfft(new_spec, n=period_new, axis=0) * (period_new / period)
    out = out[:n_new]
    return out / np.linalg.norm(out, axis=1)[:, None]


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
    ns = sorted(check_n(v) for v in ns)
    out: list[ExtremeResult] = []
    prev: ExtremeResult | None = None
    iterator = ns
    if progress:
        from tqdm import tqdm

        iterator = tqdm(ns, desc=f"extreme {orientation}", file=None)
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
            r.method = f"continuation in N (warm start from N = {prev.n}) + bordered KKT Newton"
        out.append(r)
        if r.local_extremum is not False and r.residual < 1e-10:
            prev = r
    return out
