r"""The circle test of conjecture 1 (sec:final): the extreme fibre is one smooth circle.

The extreme fibre :math:`\pi_c^{-1}(\sigma c^*_N) \cap \mathcal M_N^{\pm}` (:math:`\sigma = +1`
for 'anti', the maximum of c; :math:`\sigma = -1` for 'oriented' and odd N, the minimum) is the
set of critical points of :math:`\sigma c` on :math:`\mathcal M_N` at the critical value. In the
gauge modulo O(3) (:mod:`kaleidospace.moduli.gauge`) these are the solutions
:math:`z = (x, \lambda)` of the square Lagrange system :math:`G(z) = 0` of
:mod:`kaleidospace.homotopy.kkt` (5N-1 equations and unknowns). A Morse-Bott critical circle is
a smooth curve of solutions along which the KKT matrix :math:`K = \partial G/\partial z` has a
one-dimensional kernel (its tangent) and no other small singular value.

:func:`trace_extreme_fibre` follows it with the package's one tracer,
:func:`kaleidospace.homotopy.tracing.trace_curve`: bordered corrector on the square KKT system,
arc length of the gauge hinge coordinates (not of c or the multipliers), until the curve
returns to its start **modulo O(3)**. In the gauge slice an O(3) class has exactly two
representatives, a point and its mirror image :math:`y \mapsto -y` (the reflection that fixes
:math:`b_0 = e_3` and the xz-plane of :math:`b_1`), so the closure is tested against both
(:func:`mirror_point`). Along the way it records, at every point,

* the two smallest singular values of K (the kernel ~ 0 and the gap: smoothness, no rank
  jump of the critical set);
* the numerical rank of the fibre Jacobian :math:`J_c` (gauge, c fixed, 2N+2 x 3N-4;
  :func:`kaleidospace.numerics.rank.numerical_rank`): at a critical point of :math:`\pi_c` it
  loses exactly one rank, so the **Zariski tangent dimension** modulo O(3) is
  :math:`(3N-4) - (2N+1) = N-5` there (DESIGN.md "Three kinds of dimension"), not the real
  dimension;
* the eigenvalues of the projected Hessian of the Lagrangian on :math:`T_p \mathcal M_N`
  (:func:`kaleidospace.homotopy.kkt.projected_hessian`, second-order information): its kernel
  dimension is the dimension of the critical manifold through the point (Morse-Bott), 1 when
  the **real local dimension** of the fibre is 1.

:func:`circle_test` then checks that every extreme point found from K independent seeded starts
(:func:`kaleidospace.homotopy.extreme.extreme_value` with ``seed=k``) lies on the traced loop
(distance modulo O(3) after a foot-point refinement, :func:`distance_to_loop`), and the
involution :math:`b_n \mapsto (-1)^n b_n` of conjecture 1
(:func:`kaleidospace.homotopy.images.involution_check` on the loop points).

N = 6 ('anti') is special: :math:`c \equiv 0` on the whole real :math:`\mathcal M_6^-` (the
threefold-symmetric Bricard linkage), so every point is critical, :math:`N - 5 = 1` and all three
dimensions agree; the projected Hessian is 1 x 1 and vanishes identically.

Examples
--------
>>> loop = trace_extreme_fibre(7, "anti")
>>> loop.closed and loop.closure_error < 1e-8
True
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConvergenceError, InvalidInputError
from ..homotopy.extreme import ExtremeResult, default_sense, extreme_value
from ..homotopy.images import InvolutionResult, involution_check
from ..homotopy.kkt import (
    KKTSolver,
    kkt_dense,
    kkt_residual,
    multipliers,
    projected_hessians,
)
from ..homotopy.tracing import TraceCode, TraceOptions, curve_tangent, foot_point, trace_curve
from ..moduli.configuration import Configuration
from ..moduli.equations import KaleidocycleEquations
from ..moduli.gauge import to_gauge
from ..moduli.validation import (
    check_n,
    check_orientation,
    check_positive_int,
    check_seed,
    check_tolerance,
)
from ..numerics.alignment import align, distance_mod_o3, distances_mod_o3
from ..numerics.rank import numerical_ranks
from ..results import DETAIL, Result, Status

__all__ = ["MAX_TOL", "CIRCLE_TRACE_OPTIONS", "FibreLoop", "CircleTestResult", "KktCurve",
           "trace_extreme_fibre", "distance_to_loop", "circle_test", "mirror_point",
           "TRACE_SEED_OFFSET"]

#: the loop of :func:`circle_test` is traced from a start with this master seed (+ seed)
TRACE_SEED_OFFSET = 1000
#: largest distance tolerance of the circle test: a larger one makes "on the loop" trivial
#: (distances mod O(3) of N unit hinges are at most 2 sqrt(N))
MAX_TOL = 1e-2
#: tracer options of the extreme fibre (lengths in the gauge hinge coordinates; the Euler
#: predictor's error kappa h^2 / 2 of a loop of curvature kappa ~ 1 allows steps up to 0.15)
CIRCLE_TRACE_OPTIONS = TraceOptions(max_step=0.15, max_angle=0.3, growth_tol=0.1,
                                    max_points=4000)


class KktCurve:
    r"""The square KKT system :math:`G(z) = 0`, z = (gauge x, lambda), of :math:`\sigma c` on
    :math:`\mathcal M_N` (:mod:`kaleidospace.homotopy.kkt`) as a curve for the tracer."""

    def __init__(self, n: int, orientation: str, sense: int):
        self.eq = KaleidocycleEquations(n, orientation, gauge=True)
        self.k = self.eq.n_unknowns
        self.sense = sense
        #: arc coordinates: the gauge hinge coordinates (not c, not the multipliers)
        self.arc_coordinates = np.arange(self.k - 1)
        self._solver = KKTSolver(self.eq, border=True)

    def residual(self, z: np.ndarray) -> np.ndarray:
        return kkt_residual(self.eq, z[: self.k], z[self.k:], self.sense)

    def jacobian(self, z: np.ndarray) -> np.ndarray:
        return kkt_dense(self.eq, z[: self.k], z[self.k:])

    def bordered_solve(self, z: np.ndarray, r: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        """The tracer's bordered system [[K(z), r], [r^T, 0]] u = rhs by the O(N) banded +
        bordered factorisation of :class:`~kaleidospace.homotopy.kkt.KKTSolver` (r lives on
        the gauge unknowns x: the arc coordinates are hinge coordinates)."""
        k = self.k
        if np.any(r[k:]):
            raise ValueError("the border of the KKT solver lives on the gauge unknowns only")
        return self._solver.factor(z[:k], z[k:], 0.0, r[:k], rhs)

    def hinges(self, z: np.ndarray) -> np.ndarray:
        return self.eq.split(z[: self.k])[0]

    def point(self, hinges: np.ndarray, c: float) -> np.ndarray:
        """z of a critical configuration: its gauge form and least-squares multipliers."""
        x = self.eq.join(hinges, c)
        lam, _ = multipliers(self.eq, x, self.sense)
        return np.concatenate([x, lam])

    def of(self, configuration: Configuration) -> np.ndarray:
        return self.point(to_gauge(configuration.hinges)[0], configuration.c)


def mirror_point(curve: KktCurve, z: np.ndarray) -> np.ndarray:
    """The other gauge representative of the O(3) class of z: hinges reflected in y -> -y."""
    b = curve.hinges(z) * np.array([1.0, -1.0, 1.0])
    return curve.point(b, float(z[curve.k - 1]))


def _closure_align(curve: KktCurve):
    """align(z_ref, z) for the tracer: z_ref or its mirror, whichever is nearer to z."""
    mirrors: dict[bytes, np.ndarray] = {}
    w = np.zeros(curve.k + curve.eq.n_equations)
    w[curve.arc_coordinates] = 1.0

    def closest(z_ref: np.ndarray, z: np.ndarray) -> np.ndarray:
        key = z_ref.tobytes()
        if key not in mirrors:
            mirrors[key] = mirror_point(curve, z_ref)
        m = mirrors[key]
        return m if np.linalg.norm(w * (m - z)) < np.linalg.norm(w * (z_ref - z)) else z_ref
    return closest


# ---------------------------------------------------------------------------------- results
@dataclass
class FibreLoop(Result):
    r"""The traced extreme fibre modulo O(3) (``status`` the tracer's
    :class:`~kaleidospace.homotopy.tracing.TraceCode`).

    Attributes
    ----------
    hinges : ndarray (M, N, 3)
        Gauge representatives of the points along the loop (the last one is the closing
        point, equal to the first modulo O(3) up to ``closure_error``).
    multipliers : ndarray (M, 2N+2)
    c : float
        The critical value (constant along the loop to ``c_drift``).
    loop_length : float
        Length modulo O(3): the sum of O(3)-invariant chord lengths (distances modulo O(3))
        between consecutive points, Richardson-extrapolated with the chord sum over every other
        point (chord sums err by O(h^2)); ``loop_length_error`` = |L_h - L_2h| / 3.
    closure_error : float
        Distance mod O(3) between the closing point and the start.
    mirror_closed : bool
        True when the loop closes onto the mirror image of the start (det Q = -1): in the gauge
        modulo SO(3) the loop is then twice as long.
    points, rejected_steps : int
    kkt_residual_max, c_drift : float
        Max KKT residual and max |c - c_0| over the points.
    kkt_kernel_max, kkt_gap_min : float
        Max of the smallest and min of the second smallest singular value of the KKT matrix.
    fibre_rank : tuple of int
        (min, max) numerical rank of the fibre Jacobian (2N+2 rows) along the loop.
    fibre_sv_kept_min, fibre_sv_dropped_max : float
        Min of the smallest kept and max of the largest dropped singular value of the fibre
        Jacobian (the rank evidence).
    zariski_dimension : tuple of int
        (min, max) of (3N-4) - rank: Zariski tangent dimension of the fibre mod O(3).
    hessian_kernel : tuple of int
        (min, max) kernel dimension of the projected Hessian of the Lagrangian: the real local
        dimension of the critical set (Morse-Bott).
    hessian_zero_max, hessian_gap_min : float
        Max |smallest| and min |second smallest| eigenvalue of the projected Hessian (relative
        to the Hessian's scale). For N = 6 there is no second eigenvalue (gap = nan).
    """

    n: int
    orientation: str
    sense: int
    hinges: np.ndarray = field(metadata=DETAIL)
    multipliers: np.ndarray = field(metadata=DETAIL)
    c: float
    loop_length: float
    loop_length_error: float
    closure_error: float
    mirror_closed: bool
    points: int
    rejected_steps: int
    kkt_residual_max: float
    c_drift: float
    kkt_kernel_max: float
    kkt_gap_min: float
    fibre_rank: tuple[int, int]
    fibre_sv_kept_min: float
    fibre_sv_dropped_max: float
    zariski_dimension: tuple[int, int]
    hessian_kernel: tuple[int, int]
    hessian_zero_max: float
    hessian_gap_min: float
    seconds: float
    options: TraceOptions
    method: str = field(default="pseudo-arclength continuation of the KKT system (gauge mod "
                                "O(3), homotopy.tracing.trace_curve, bordered corrector)",
                        kw_only=True)

    derived = ("closed", "real_dimension")

    @property
    def closed(self) -> bool:
        return self.status == TraceCode.CLOSED

    @property
    def configurations(self) -> list[Configuration]:
        """The loop points as :class:`Configuration` objects."""
        return [Configuration(b, self.orientation) for b in self.hinges]

    @property
    def real_dimension(self) -> int | None:
        """1 when the loop closed and every point has Hessian kernel 1, else None."""
        return 1 if self.closed and self.hessian_kernel == (1, 1) else None


@dataclass
class CircleTestResult(Result):
    """Conjecture 1 (circle part and involution): the traced loop and the independent extreme
    points on it. ``status`` is success when the loop closed, has real dimension 1, every
    independent extreme point lies on it and the involution check (if run) succeeded."""

    n: int
    orientation: str
    c_star: float
    loop: FibreLoop
    points_found: int
    points_on_loop: int
    starts: int
    distances: list[float]
    start_c_values: list[float]
    tol: float
    involution: InvolutionResult | None
    seconds: float
    notes: list[str] = field(default_factory=list)

    derived = ("loop_length", "closure_error")

    @property
    def loop_length(self) -> float:
        return self.loop.loop_length

    @property
    def closure_error(self) -> float:
        return self.loop.closure_error


# ---------------------------------------------------------------------------------- tracing
def _start(curve: KktCurve, n: int, orientation: str, seed: int,
           start: Configuration | None) -> np.ndarray:
    """z of an extreme point: ``start`` or a fresh extreme_value run."""
    if start is None:
        r = extreme_value(n, orientation, starts=2, seed=seed, sense=curve.sense)
        if r.configuration is None:
            raise ConvergenceError(f"no extreme point of M_{n} ({orientation}) to trace from: "
                                   f"{r.message}")
        start = r.configuration
    if not isinstance(start, Configuration) or start.n != n:
        raise InvalidInputError(f"start must be a Configuration with N = {n}, got "
                                f"{type(start).__name__}")
    return curve.of(start)


def _dimensions(curve: KktCurve, zs: np.ndarray) -> dict:
    """Fibre-Jacobian rank evidence and projected-Hessian kernel at every loop point."""
    eq, k = curve.eq, curve.k
    zs = np.asarray(zs, dtype=float)
    zero, gap = [], []
    kernels = []
    # the fibre Jacobians (c fixed: no c column) and the projected Hessians of all the loop
    # points in stacked LAPACK calls (the same rank rule and numbers as one call per point)
    ranks = numerical_ranks(eq.jacobian_dense(zs[:, :k])[:, :, :-1])
    for ph in projected_hessians(eq, zs[:, :k], zs[:, k:], curve.sense):
        kernels.append(ph.kernel_dimension)
        mu = np.sort(np.abs(ph.eigenvalues)) / ph.inertia.scale
        zero.append(float(mu[0]) if mu.size else float("nan"))
        gap.append(float(mu[1]) if mu.size > 1 else float("nan"))
    r = [e.rank for e in ranks]
    zar = [k - 1 - v for v in r]
    return {"fibre_rank": (int(min(r)), int(max(r))),
            "fibre_sv_kept_min": float(min(e.sv_above for e in ranks)),
            "fibre_sv_dropped_max": float(max(e.sv_below for e in ranks)),
            "zariski_dimension": (int(min(zar)), int(max(zar))),
            "hessian_kernel": (int(min(kernels)), int(max(kernels))),
            "hessian_zero_max": float(np.nanmax(zero)),
            "hessian_gap_min": float(np.nanmin(gap)) if np.any(np.isfinite(gap))
            else float("nan")}


def loop_length(hinges: np.ndarray) -> tuple[float, float]:
    """Richardson-extrapolated chord length of a sampled curve mod O(3) and its error."""
    m = hinges.shape[0]
    fine = sum(distance_mod_o3(hinges[i], hinges[i + 1]) for i in range(m - 1))
    idx = list(range(0, m, 2))
    if idx[-1] != m - 1:
        idx.append(m - 1)
    coarse = sum(distance_mod_o3(hinges[a], hinges[b])
                 for a, b in zip(idx[:-1], idx[1:], strict=True))
    return float(fine + (fine - coarse) / 3.0), float(abs(fine - coarse) / 3.0)


def trace_extreme_fibre(n: int, orientation: str = "anti", seed: int = 0,
                        start: Configuration | None = None,
                        options: TraceOptions | None = None,
                        sense: int | None = None) -> FibreLoop:
    r"""Trace :math:`\pi_c^{-1}(\sigma c^*_N) \cap \mathcal M_N^{\pm}` as a loop modulo O(3).

    Parameters
    ----------
    n : int
        N >= 6.
    orientation : {'anti', 'oriented'}
        'oriented' needs odd N unless ``sense`` is given.
    seed : int
        Seed of the extreme-point search used when ``start`` is None.
    start : Configuration, optional
        An extreme configuration to start from (e.g. ``extreme_value(n).configuration``).
    options : TraceOptions
        Default :data:`CIRCLE_TRACE_OPTIONS`.
    sense : +1, -1 or None
        Maximum (+1) or minimum (-1) of c; default
        :func:`~kaleidospace.homotopy.extreme.default_sense`.

    Returns
    -------
    FibreLoop
        ``status`` a :class:`~kaleidospace.homotopy.tracing.TraceCode` (``closed``, or how the
        trace ended).
    """
    t0 = time.perf_counter()
    n = check_n(n, 6)
    orientation = check_orientation(orientation)
    seed = check_seed(seed)
    if options is not None and not isinstance(options, TraceOptions):
        raise InvalidInputError(f"options must be TraceOptions, got {type(options).__name__}")
    sense = default_sense(n, orientation) if sense is None else int(sense)
    if sense not in (1, -1):
        raise InvalidInputError(f"sense must be +1 or -1, got {sense!r}")
    opt = options or CIRCLE_TRACE_OPTIONS
    curve = KktCurve(n, orientation, sense)
    z0 = _start(curve, n, orientation, seed, start)
    tr = trace_curve(curve.residual, curve.jacobian, z0, align=_closure_align(curve),
                     options=opt, arc_coordinates=curve.arc_coordinates,
                     bordered_solve=curve.bordered_solve)
    zs = tr.points
    hinges = np.array([curve.hinges(z) for z in zs])
    closure = align(hinges[-1], hinges[0])
    length, length_error = loop_length(hinges)
    k = curve.k
    c = zs[:, k - 1]
    return FibreLoop(
        n, orientation, sense, hinges, zs[:, k:], float(c[0]), length, length_error,
        closure.distance, bool(tr.closed and closure.is_reflection), len(zs), tr.rejected_steps,
        tr.max_residual, float(np.max(np.abs(c - c[0]))), float(np.max(tr.kernel_sv)),
        float(np.min(tr.sigma_min)), **_dimensions(curve, zs),
        seconds=time.perf_counter() - t0, options=opt, status=tr.status,
        message=tr.message, seed=seed)


def distance_to_loop(loop: FibreLoop, cfg: Configuration) -> float:
    """Distance modulo O(3) from ``cfg`` to the traced loop (nearest sample, then a foot-point
    refinement along the loop, :func:`kaleidospace.homotopy.tracing.foot_point`: exact to
    about the corrector tolerance, not the step size)."""
    if cfg.n != loop.n or cfg.orientation != loop.orientation:
        raise InvalidInputError(f"configuration (N = {cfg.n}, {cfg.orientation}) does not "
                                f"belong to the loop (N = {loop.n}, {loop.orientation})")
    curve = KktCurve(loop.n, loop.orientation, loop.sense)
    d = distances_mod_o3(loop.hinges, cfg.hinges)
    i = int(np.argmin(d))
    z = np.concatenate([curve.eq.join(loop.hinges[i], loop.c), loop.multipliers[i]])
    t = curve_tangent(curve.jacobian, z, arc_coordinates=curve.arc_coordinates)
    fp = foot_point(curve.residual, curve.jacobian, z, t,
                    lambda zz: distance_mod_o3(curve.hinges(zz), cfg.hinges),
                    1.5 * loop.options.max_step, loop.options, curve.arc_coordinates,
                    bordered_solve=curve.bordered_solve)
    return float(min(fp.distance, d[i]))


# ------------------------------------------------------------------------------- the test
def circle_test(n: int, orientation: str = "anti", starts: int = 4, seed: int = 0,
                tol: float = 1e-6, c_tol: float = 1e-9, involution: bool = True,
                options: TraceOptions | None = None,
                extremes: Mapping[int, ExtremeResult] | None = None) -> CircleTestResult:
    r"""Conjecture 1: trace the extreme fibre and put independent extreme points on it.

    The loop is traced from an extreme point found with the master seed
    ``TRACE_SEED_OFFSET + seed`` (so that it is not one of the test points); then
    ``extreme_value(n, orientation, starts=2, seed=k)`` for k in ``range(starts)`` are computed
    independently (``points_found`` = those that converged to the critical value within
    ``c_tol``) and their distance modulo O(3) to the loop is measured (``points_on_loop`` =
    those within ``tol``). ``involution`` (only for 'anti') adds
    :func:`kaleidospace.homotopy.images.involution_check` on the loop points, with the
    independent extreme of the target space measured against the image of the loop by
    :func:`distance_to_loop`.

    ``extremes``: results of ``extreme_value(n, orientation, starts=2, seed=k)`` the caller
    already has, by seed k; those with k in ``range(starts)`` are used instead of recomputing
    them (the result is the same).
    """
    t0 = time.perf_counter()
    n = check_n(n, 6)
    orientation = check_orientation(orientation)
    starts = check_positive_int(starts, "starts", 1, 1000)
    seed = check_seed(seed)
    tol = check_tolerance(tol, "tol", MAX_TOL)
    c_tol = check_tolerance(c_tol, "c_tol", MAX_TOL)
    sense = default_sense(n, orientation)
    known = _known_extremes(extremes, n, orientation, sense)
    first = extreme_value(n, orientation, starts=2, seed=TRACE_SEED_OFFSET + seed, sense=sense)
    if first.configuration is None:
        raise ConvergenceError(f"no extreme point of M_{n} ({orientation}) to trace from: "
                               f"{first.message}")
    loop = trace_extreme_fibre(n, orientation, seed=TRACE_SEED_OFFSET + seed,
                               start=first.configuration, options=options, sense=sense)
    notes = [] if loop.closed else [f"the loop did not close ({loop.status.value})"]
    dists, cs = [], []
    found = on = 0
    for k in range(int(starts)):
        r = known[k] if k in known else extreme_value(n, orientation, starts=2, seed=k)
        cs.append(float(r.c_star))
        if not (abs(r.c_star - loop.c) < c_tol and r.residual < 1e-10):
            dists.append(float("nan"))
            notes.append(f"seed {k}: c = {r.c_star!r}, not the critical value {loop.c!r}")
            continue
        found += 1
        d = distance_to_loop(loop, r.configuration)
        dists.append(d)
        on += int(d < tol)
    inv = None
    if involution and orientation == "anti":
        inv = involution_check(n, seed=seed, points=loop.configurations,
                               distance=lambda q: distance_to_loop(loop, q.involution()))
    if n == 6 and orientation == "anti":
        notes.append("N = 6: c = 0 on all of the real M_6^- (Bricard linkage); the extreme fibre "
                     "is the whole real M_6^-, Zariski dimension N-5 = 1 = real dimension")
    failed = _failures(loop, found, on, inv)
    return CircleTestResult(
        n, orientation, loop.c, loop, found, on, int(starts), dists, cs, tol, inv,
        time.perf_counter() - t0, notes, status=Status.FAILED if failed else Status.SUCCESS,
        message="; ".join(failed), seed=seed,
        method="trace_extreme_fibre + independent extreme_value points (distance_to_loop)"
               + (" + involution_check" if inv is not None else ""))


def _known_extremes(extremes: Mapping[int, ExtremeResult] | None, n: int, orientation: str,
                    sense: int) -> dict[int, ExtremeResult]:
    """The caller's extreme_value(n, orientation, starts=2, seed=k) results, checked."""
    out = {}
    for k, r in (extremes or {}).items():
        if not (isinstance(r, ExtremeResult) and r.n == n and r.orientation == orientation
                and r.sense == sense and r.starts == 2 and r.seed == k and r.digits == 16):
            raise InvalidInputError(f"extremes[{k!r}] must be extreme_value({n}, "
                                    f"{orientation!r}, starts=2, seed={k!r}), got "
                                    f"{type(r).__name__}")
        out[int(k)] = r
    return out


def _failures(loop: FibreLoop, found: int, on: int, inv: InvolutionResult | None) -> list[str]:
    out = []
    if not loop.closed:
        out.append(f"the loop did not close ({loop.status.value})")
    if loop.real_dimension != 1:
        out.append(f"projected Hessian kernel {loop.hessian_kernel} (real dimension not 1)")
    if found == 0:
        out.append("no independent extreme point found")
    elif on < found:
        out.append(f"only {on} of {found} independent extreme points lie on the loop")
    if inv is not None and not inv.success:
        out.append(f"involution check: {inv.message or inv.status.value}")
    return out
