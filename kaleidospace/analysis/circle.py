r"""The circle test of conjecture 1 (sec:final): the extreme fibre is one smooth circle.

The extreme fibre :math:`\pi_c^{-1}(\sigma c^*_N) \cap \mathcal M_N^{\pm}` (:math:`\sigma = +1`
for 'anti', the maximum of c; :math:`\sigma = -1` for 'oriented' and odd N, the minimum) is the
set of critical points of :math:`\sigma c` on :math:`\mathcal M_N` at the critical value. In the
gauge modulo O(3) (:mod:`kaleidospace.moduli.gauge`) these are the solutions
:math:`z = (x, \lambda)` of the square Lagrange system :math:`G(z) = 0` of
:mod:`kaleidospace.homotopy.kkt` (5N-1 equations and unknowns). A Morse-Bott critical circle is
a smooth curve of solutions along which the KKT matrix :math:`K = \partial G/\partial z` has a
one-dimensional kernel (its tangent) and no other small singular value.

:func:`trace_extreme_fibre` follows it by pseudo-arclength continuation (Allgower & Georg 2003,
ch. 6): tangent = kernel of K (dense SVD), Euler predictor, Newton corrector on the bordered
system :math:`[[K, t], [t^T, 0]]`, adaptive step, until the curve returns to its start
**modulo O(3)** (Procrustes distance, reflections included), then refines the closing point.
Along the way it records, at every point,

* the two smallest singular values of K (the kernel ~ 0 and the gap: smoothness, no rank
  jump of the critical set);
* the singular values of the fibre Jacobian :math:`J_c` (gauge, c fixed, 2N+2 x 3N-4) around
  its rank 2N+1: at a critical point of :math:`\pi_c` it loses exactly one rank, so the
  **Zariski tangent dimension** modulo O(3) is :math:`(3N-4) - (2N+1) = N-5` there
  (DESIGN.md "Three kinds of dimension"), not the real dimension;
* the eigenvalues of the projected Hessian of the Lagrangian on :math:`\ker J_c`
  (second-order information): its kernel dimension is the dimension of the critical manifold
  through the point (Morse-Bott), 1 when the **real local dimension** of the fibre is 1.

:func:`circle_test` then checks that every extreme point found from K independent seeded starts
(:func:`kaleidospace.homotopy.extreme.extreme_configuration` with ``seed=k``) lies on the traced
loop (distance modulo O(3) after a foot-point refinement), and the involution
:math:`b_n \mapsto (-1)^n b_n` of conjecture 1 (:func:`involution_test`).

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
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as la
from scipy.optimize import minimize_scalar

from ..errors import InvalidInputError
from ..homotopy.extreme import default_sense, extreme_configuration, extreme_value
from ..homotopy.kkt import hessian_of_lagrangian, kkt_matrix, kkt_residual
from ..moduli.configuration import Configuration
from ..moduli.equations import KaleidocycleEquations
from ..moduli.gauge import to_gauge
from ..moduli.validation import check_n, check_orientation

__all__ = ["TraceOptions", "FibreLoop", "CircleTestResult", "InvolutionResult",
           "trace_extreme_fibre", "distance_to_loop", "circle_test", "involution_test",
           "TRACE_SEED_OFFSET"]

#: the loop of :func:`circle_test` is traced from a start with this master seed (+ seed)
TRACE_SEED_OFFSET = 1000


@dataclass(frozen=True)
class TraceOptions:
    """Tuning of :func:`trace_extreme_fibre`.

    step : initial step (arclength of the hinge part, R^{3N-4} gauge coordinates).
    max_step, min_step : step bounds.
    newton_tol : corrector stops when max |G| <= newton_tol.
    max_points : give up (``code='max_points'``) after this many accepted points.
    closure_tol : the loop is closed when the refined distance mod O(3) to the start is below.
    kernel_rtol : relative threshold that counts a singular/eigen value as zero.
    """

    step: float = 0.05
    max_step: float = 0.15
    min_step: float = 1e-6
    newton_tol: float = 1e-13
    max_points: int = 4000
    closure_tol: float = 1e-7
    kernel_rtol: float = 1e-7


@dataclass
class FibreLoop:
    r"""The traced extreme fibre modulo O(3).

    Attributes
    ----------
    hinges : ndarray (M, N, 3)
        Gauge representatives of the points along the loop (the last one is the refined closing
        point, equal to the first modulo O(3) up to ``closure_error``).
    multipliers : ndarray (M, 2N+2)
    c : float
        The critical value (constant along the loop to ``c_drift``).
    loop_length : float
        Length modulo O(3): the sum of O(3)-invariant chord lengths (Procrustes distances)
        between consecutive points, Richardson-extrapolated with the chord sum over every other
        point (chord sums err by O(h^2)); ``loop_length_error`` = |L_h - L_2h| / 3.
    closure_error : float
        Distance mod O(3) between the closing point and the start.
    closed : bool
    mirror_closed : bool
        True when the loop closes onto the mirror image of the start (det Q = -1): in the gauge
        modulo SO(3) the loop is then twice as long.
    kkt_residual_max, c_drift : float
        Max KKT residual and max |c - c_0| over the points.
    kkt_kernel_max, kkt_gap_min : float
        Max of the smallest and min of the second smallest singular value of the KKT matrix.
    fibre_rank : tuple of int
        (min, max) numerical rank of the fibre Jacobian (2N+2 rows) along the loop.
    fibre_sv_kept_min, fibre_sv_dropped_max : float
        Min of sigma_{2N+1} and max of sigma_{2N+2} of the fibre Jacobian.
    zariski_dimension : tuple of int
        (min, max) of (3N-4) - rank: Zariski tangent dimension of the fibre mod O(3).
    hessian_kernel : tuple of int
        (min, max) kernel dimension of the projected Hessian of the Lagrangian on ker J_c:
        the real local dimension of the critical set (Morse-Bott).
    hessian_zero_max, hessian_gap_min : float
        Max |smallest| and min |second smallest| eigenvalue of the projected Hessian (relative
        to the Hessian's scale). For N = 6 there is no second eigenvalue (gap = nan).
    """

    n: int
    orientation: str
    sense: int
    hinges: np.ndarray
    multipliers: np.ndarray
    c: float
    loop_length: float
    loop_length_error: float
    closure_error: float
    closed: bool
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
    code: str
    seconds: float
    seed: int
    options: TraceOptions = field(default_factory=TraceOptions)
    method: str = "pseudo-arclength continuation of the KKT system (gauge mod O(3))"
    _tangents: np.ndarray = field(default=None, repr=False)
    _z: np.ndarray = field(default=None, repr=False)

    @property
    def configurations(self) -> list[Configuration]:
        """The loop points as :class:`Configuration` objects."""
        return [Configuration(b, self.orientation) for b in self.hinges]

    @property
    def real_dimension(self) -> int | None:
        """1 when the loop closed and every point has Hessian kernel 1, else None."""
        return 1 if self.closed and self.hessian_kernel == (1, 1) else None

    def to_dict(self, hinges: bool = False) -> dict:
        out = {k: getattr(self, k) for k in (
            "n", "orientation", "sense", "c", "loop_length", "loop_length_error",
            "closure_error", "closed",
            "mirror_closed", "points", "rejected_steps", "kkt_residual_max", "c_drift",
            "kkt_kernel_max", "kkt_gap_min", "fibre_rank", "fibre_sv_kept_min",
            "fibre_sv_dropped_max", "zariski_dimension", "hessian_kernel", "hessian_zero_max",
            "hessian_gap_min", "code", "seconds", "seed", "method")}
        out["real_dimension"] = self.real_dimension
        out["options"] = self.options.__dict__.copy()
        if hinges:
            out["hinges"] = self.hinges.tolist()
        return out


# ---------------------------------------------------------------------------------- helpers
class _Kkt:
    """The square KKT system in z = (x, lam) for one (N, orientation, sense)."""

    def __init__(self, n: int, orientation: str, sense: int):
        self.eq = KaleidocycleEquations(n, orientation, gauge=True)
        self.k = self.eq.n_unknowns
        self.sense = sense

    def residual(self, z: np.ndarray) -> np.ndarray:
        return kkt_residual(self.eq, z[: self.k], z[self.k:], self.sense)

    def matrix(self, z: np.ndarray) -> np.ndarray:
        return kkt_matrix(self.eq, z[: self.k], z[self.k:]).toarray()

    def hinges(self, z: np.ndarray) -> np.ndarray:
        b, _ = self.eq.split(z[: self.k])
        return b

    def tangent(self, z: np.ndarray, previous: np.ndarray | None) -> tuple[np.ndarray, float,
                                                                            float]:
        """Unit-hinge-speed tangent (kernel of K) oriented like ``previous``; (t, s_min, gap)."""
        _, s, vt = la.svd(self.matrix(z))
        t = vt[-1]
        t = t / np.linalg.norm(t[: self.k - 1])
        if previous is not None and float(t @ previous) < 0:
            t = -t
        return t, float(s[-1]), float(s[-2])

    def correct(self, z: np.ndarray, t: np.ndarray, tol: float,
                max_iters: int = 8) -> tuple[np.ndarray, bool, int]:
        """Newton on G(z) = 0, t.(z - z_pred) = 0 (pseudo-arclength corrector)."""
        m = z.size
        for it in range(max_iters + 1):
            g = self.residual(z)
            if float(np.max(np.abs(g))) <= tol:
                return z, True, it
            if it == max_iters:
                break
            a = np.zeros((m + 1, m + 1))
            a[:m, :m] = self.matrix(z)
            a[:m, m] = t
            a[m, :m] = t
            try:
                dz = la.solve(a, np.append(-g, 0.0))[:m]
            except la.LinAlgError:
                return z, False, it
            if not np.all(np.isfinite(dz)):
                return z, False, it
            z = z + dz
        return z, False, max_iters

    def point_at(self, z: np.ndarray, t: np.ndarray, s: float, tol: float) -> np.ndarray | None:
        zz, ok, _ = self.correct(z + s * t, t, tol)
        return zz if ok else None

    def dimensions(self, z: np.ndarray, rtol: float) -> tuple[int, float, float, int, float,
                                                                float]:
        """Fibre-Jacobian rank data and projected-Hessian kernel at z."""
        eq, k = self.eq, self.k
        x, lam = z[:k], z[k:]
        jf = eq.jacobian_dense(x)[:, :-1]  # c fixed: drop the c column
        u, s, vt = la.svd(jf)
        m = jf.shape[0]
        rank = int(np.sum(s > rtol * s[0]))
        kept = float(s[m - 2]) if m >= 2 else float("nan")  # sigma_{2N+1}
        dropped = float(s[m - 1])  # sigma_{2N+2}
        zb = vt[m - 1:].T  # ker J_c, assuming rank 2N+1 (checked through `rank`)
        h = hessian_of_lagrangian(eq, lam).toarray()[:-1, :-1]
        scale = max(float(np.max(np.abs(h))), 1e-300)
        ev = np.sort(np.abs(np.linalg.eigvalsh(zb.T @ h @ zb))) / scale
        kern = int(np.sum(ev <= rtol * 1e2))
        zero = float(ev[0]) if ev.size else float("nan")
        gap = float(ev[1]) if ev.size > 1 else float("nan")
        return rank, kept, dropped, kern, zero, gap


def _aligned_distance(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """(min over Q in O(3) of ||a Q^T - b||_F, det Q), evaluated as the norm of the aligned
    difference: accurate down to round-off, unlike the closed form of
    :func:`~kaleidospace.moduli.gauge.procrustes_distance` (resolution ~ sqrt(eps))."""
    u, _, vt = np.linalg.svd(a.T @ b)
    q = u @ vt  # a @ q ~ b
    return float(np.linalg.norm(a @ q - b)), float(np.linalg.det(q))


def _dist(a: np.ndarray, b: np.ndarray) -> float:
    return _aligned_distance(a, b)[0]


def _start_point(n: int, orientation: str, sense: int, seed: int,
                 start: Configuration | None) -> tuple[np.ndarray, _Kkt]:
    """z = (gauge x, lam) of an extreme point: ``start`` or a fresh extreme_value run."""
    sys_ = _Kkt(n, orientation, sense)
    if start is None:
        res = extreme_value(n, orientation, starts=2, seed=seed, sense=sense)
        start = res.configuration
    canon, _ = to_gauge(start.hinges)
    x = sys_.eq.join(canon, float(np.mean(start.dot_products)))
    jt = sys_.eq.jacobian_dense(x).T
    rhs = np.zeros(sys_.k)
    rhs[-1] = sense
    lam = np.linalg.lstsq(jt, rhs, rcond=None)[0]
    return np.concatenate([x, lam]), sys_


# ---------------------------------------------------------------------------------- tracing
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
        An extreme configuration to start from (e.g. ``extreme_configuration(n).configuration``).
    options : TraceOptions
    sense : +1, -1 or None
        Maximum (+1) or minimum (-1) of c; default
        :func:`~kaleidospace.homotopy.extreme.default_sense`.

    Returns
    -------
    FibreLoop
        ``code`` is 'closed', 'max_points' or 'step_too_small'.
    """
    t0 = time.perf_counter()
    n = check_n(n, 6)
    orientation = check_orientation(orientation)
    sense = default_sense(n, orientation) if sense is None else int(sense)
    if sense not in (1, -1):
        raise InvalidInputError(f"sense must be +1 or -1, got {sense!r}")
    opt = options or TraceOptions()
    z, sys_ = _start_point(n, orientation, sense, seed, start)
    b_start = sys_.hinges(z)
    c0 = float(z[sys_.k - 1])
    t, kern, gap = sys_.tangent(z, None)
    zs, ts, kerns, gaps = [z], [t], [kern], [gap]
    h = opt.step
    rejected = 0
    code = "max_points"
    left = False
    closure_error = np.inf
    mirror = False
    dists = [0.0]
    while len(zs) < opt.max_points:
        z_new = sys_.point_at(z, t, h, opt.newton_tol)
        if z_new is None or np.linalg.norm(z_new[: sys_.k - 1] - z[: sys_.k - 1]) > 2 * h:
            rejected += 1
            h *= 0.5
            if h < opt.min_step:
                code = "step_too_small"
                break
            continue
        t_new, kern, gap = sys_.tangent(z_new, t)
        z, t = z_new, t_new
        zs.append(z)
        ts.append(t)
        kerns.append(kern)
        gaps.append(gap)
        h = min(h * 1.3, opt.max_step)
        d = _dist(sys_.hinges(z), b_start)
        dists.append(d)
        if d > 4 * opt.max_step:
            left = True
        if left and len(dists) >= 3 and dists[-1] > dists[-2] < 2 * opt.max_step:
            # the loop passed its start mod O(3): find the closest point on the last two steps
            zc, err, mirror = _refine_closure(sys_, zs[-3], ts[-3], zs[-1], b_start,
                                              opt.newton_tol)
            closure_error = err
            zs = zs[:-2] + [zc]
            ts = ts[:-2] + [sys_.tangent(zc, ts[-3])[0]]
            kerns, gaps = kerns[:-1], gaps[:-1]
            code = "closed" if err < opt.closure_tol else "closure_failed"
            break
    zarr = np.array(zs)
    hinges = np.array([sys_.hinges(zz) for zz in zs])
    length, length_error = _loop_length(hinges)
    dims = [sys_.dimensions(zz, opt.kernel_rtol) for zz in zs]
    ranks = [d[0] for d in dims]
    zar = [sys_.k - 1 - r for r in ranks]
    hk = [d[3] for d in dims]
    gaps_h = [d[5] for d in dims]
    return FibreLoop(
        n=n, orientation=orientation, sense=sense, hinges=hinges, multipliers=zarr[:, sys_.k:],
        c=c0, loop_length=length, loop_length_error=length_error,
        closure_error=float(closure_error),
        closed=code == "closed", mirror_closed=bool(mirror), points=len(zs),
        rejected_steps=rejected,
        kkt_residual_max=float(max(np.max(np.abs(sys_.residual(zz))) for zz in zs)),
        c_drift=float(np.max(np.abs(zarr[:, sys_.k - 1] - c0))),
        kkt_kernel_max=float(np.max(kerns)), kkt_gap_min=float(np.min(gaps)),
        fibre_rank=(int(min(ranks)), int(max(ranks))),
        fibre_sv_kept_min=float(min(d[1] for d in dims)),
        fibre_sv_dropped_max=float(max(d[2] for d in dims)),
        zariski_dimension=(int(min(zar)), int(max(zar))),
        hessian_kernel=(int(min(hk)), int(max(hk))),
        hessian_zero_max=float(max(d[4] for d in dims)),
        hessian_gap_min=float(np.nanmin(gaps_h)) if np.any(np.isfinite(gaps_h)) else float("nan"),
        code=code, seconds=time.perf_counter() - t0, seed=seed, options=opt,
        _tangents=np.array(ts), _z=zarr)


def _loop_length(hinges: np.ndarray) -> tuple[float, float]:
    """Richardson-extrapolated chord length of a sampled curve mod O(3) and its error."""
    m = hinges.shape[0]
    fine = sum(_dist(hinges[i], hinges[i + 1]) for i in range(m - 1))
    idx = list(range(0, m, 2))
    if idx[-1] != m - 1:
        idx.append(m - 1)
    coarse = sum(_dist(hinges[a], hinges[b]) for a, b in zip(idx[:-1], idx[1:], strict=True))
    return float(fine + (fine - coarse) / 3.0), float(abs(fine - coarse) / 3.0)


def _refine_closure(sys_: _Kkt, z: np.ndarray, t: np.ndarray, z_end: np.ndarray,
                    target: np.ndarray, tol: float) -> tuple[np.ndarray, float, bool]:
    """Point of the loop between z and z_end closest (mod O(3)) to ``target``."""
    span = 1.5 * float(np.linalg.norm(z_end[: sys_.k - 1] - z[: sys_.k - 1])) + 1e-12
    return _foot_point(sys_, z, t, target, span, tol)


def _foot_point(sys_: _Kkt, z: np.ndarray, t: np.ndarray, target: np.ndarray, span: float,
                tol: float) -> tuple[np.ndarray, float, bool]:
    """min over s in [-span, span] of dist(point_at(z, t, s), target); (z*, dist, mirror)."""
    cache: dict[float, np.ndarray] = {}

    def f(s: float) -> float:
        zz = sys_.point_at(z, t, s, tol)
        if zz is None:
            return np.inf
        cache[s] = zz
        return _dist(sys_.hinges(zz), target) ** 2

    r = minimize_scalar(f, bounds=(-span, span), method="bounded",
                        options={"xatol": 1e-12 * max(span, 1.0), "maxiter": 200})
    s_best = float(r.x)
    zb = cache.get(s_best)
    if zb is None:
        zb = sys_.point_at(z, t, s_best, tol)
        if zb is None:
            return z, float("inf"), False
    d, det = _aligned_distance(sys_.hinges(zb), target)
    return zb, d, det < 0


def distance_to_loop(loop: FibreLoop, cfg: Configuration, tol: float = 1e-13) -> float:
    """Distance modulo O(3) from ``cfg`` to the traced loop (nearest sample, then a foot-point
    refinement along the loop: exact to about the corrector tolerance, not the step size)."""
    if cfg.n != loop.n or cfg.orientation != loop.orientation:
        raise InvalidInputError(f"configuration (N = {cfg.n}, {cfg.orientation}) does not "
                                f"belong to the loop (N = {loop.n}, {loop.orientation})")
    sys_ = _Kkt(loop.n, loop.orientation, loop.sense)
    d = np.array([_dist(b, cfg.hinges) for b in loop.hinges])
    i = int(np.argmin(d))
    hmax = loop.options.max_step
    _, dist, _ = _foot_point(sys_, loop._z[i], loop._tangents[i], cfg.hinges, 1.5 * hmax, tol)
    return float(min(dist, d[i]))


# ------------------------------------------------------------------------------- the tests
@dataclass
class InvolutionResult:
    r"""Conjecture 1, second half: :math:`b_n \mapsto (-1)^n b_n` maps the extreme fibre
    :math:`\pi_c^{-1}(c^*_N) \cap \mathcal M_N^-` onto :math:`\pi_c^{-1}(-c^*_N)` of
    :math:`\mathcal M_N^+` (odd N) or :math:`\mathcal M_N^-` (even N).

    ``image_c_error`` = max |c(image) + c*| over the loop points, ``image_residual`` their max
    KKT residual for the opposite sense (the images are critical points of -c), and
    ``found_on_image`` the distance of an independently computed extreme point of the target
    space (opposite sense) to the involuted loop.
    """

    n: int
    source_orientation: str
    target_orientation: str
    c_star: float
    target_c_star: float
    image_c_error: float
    image_residual: float
    found_distance: float
    tol: float

    @property
    def passed(self) -> bool:
        return (abs(self.c_star + self.target_c_star) < self.tol and self.image_c_error < self.tol
                and self.image_residual < self.tol and self.found_distance < self.tol)

    def to_dict(self) -> dict:
        d = dict(self.__dict__)
        d["passed"] = self.passed
        return d


def involution_test(loop: FibreLoop, seed: int = 0, tol: float = 1e-7) -> InvolutionResult:
    """Check the involution isomorphism of conjecture 1 on a traced 'anti' loop."""
    if loop.orientation != "anti" or loop.sense != 1:
        raise InvalidInputError("involution_test needs the traced maximum of c on M_N^-")
    imgs = [Configuration(b, "anti").involution() for b in loop.hinges]
    target = imgs[0].orientation
    sys_t = _Kkt(loop.n, target, -1)
    c_err, res = 0.0, 0.0
    for im in imgs:
        c_err = max(c_err, abs(float(np.mean(im.dot_products)) + loop.c))
        canon, _ = to_gauge(im.hinges)
        x = sys_t.eq.join(canon, float(np.mean(im.dot_products)))
        # multipliers of the image: lam_dot changes sign with c, the rest is (-1)^n-covariant;
        # solve for them instead of deriving them
        jt = sys_t.eq.jacobian_dense(x).T
        rhs = np.zeros(sys_t.k)
        rhs[-1] = -1.0
        lam = np.linalg.lstsq(jt, rhs, rcond=None)[0]
        res = max(res, float(np.max(np.abs(sys_t.residual(np.concatenate([x, lam]))))))
    other = extreme_value(loop.n, target, starts=2, seed=seed, sense=-1)
    img_loop = np.array([im.hinges for im in imgs])
    d = min(_dist(b, other.configuration.hinges) for b in img_loop)
    # refine on the image side: map the found point back and measure on the source loop
    back = other.configuration.involution()
    if back.orientation == "anti":
        d = min(d, distance_to_loop(loop, back))
    return InvolutionResult(loop.n, "anti", target, loop.c, other.c_star, c_err, res, d, tol)


@dataclass
class CircleTestResult:
    """Conjecture 1 (circle part): the traced loop and the independent extreme points on it."""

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
    seed: int
    notes: list[str] = field(default_factory=list)

    @property
    def loop_length(self) -> float:
        return self.loop.loop_length

    @property
    def closure_error(self) -> float:
        return self.loop.closure_error

    @property
    def passed(self) -> bool:
        ok = (self.loop.closed and self.points_found > 0
              and self.points_on_loop == self.points_found and self.loop.real_dimension == 1)
        return bool(ok and (self.involution is None or self.involution.passed))

    def to_dict(self) -> dict:
        return {"n": self.n, "orientation": self.orientation, "c_star": self.c_star,
                "loop_length": self.loop_length,
                "loop_length_error": self.loop.loop_length_error,
                "closure_error": self.closure_error,
                "points_on_loop": self.points_on_loop, "points_found": self.points_found,
                "starts": self.starts, "distances": self.distances,
                "start_c_values": self.start_c_values, "tol": self.tol,
                "passed": self.passed, "loop": self.loop.to_dict(),
                "involution": None if self.involution is None else self.involution.to_dict(),
                "seconds": self.seconds, "seed": self.seed, "notes": self.notes}


def circle_test(n: int, orientation: str = "anti", starts: int = 4, seed: int = 0,
                tol: float = 1e-6, c_tol: float = 1e-9, involution: bool = True,
                options: TraceOptions | None = None) -> CircleTestResult:
    r"""Conjecture 1: trace the extreme fibre and put independent extreme points on it.

    The loop is traced from an extreme point found with the master seed
    ``TRACE_SEED_OFFSET + seed`` (so that it is not one of the test points); then
    ``extreme_configuration(n, orientation, seed=k)`` for k in ``range(starts)`` are computed
    independently (``points_found`` = those that converged to the critical value within
    ``c_tol``) and their distance modulo O(3) to the loop is measured (``points_on_loop`` =
    those within ``tol``). ``involution`` (only for 'anti') adds :func:`involution_test`.
    """
    t0 = time.perf_counter()
    n = check_n(n, 6)
    orientation = check_orientation(orientation)
    sense = default_sense(n, orientation)
    first = extreme_value(n, orientation, starts=2, seed=TRACE_SEED_OFFSET + seed, sense=sense)
    loop = trace_extreme_fibre(n, orientation, seed=TRACE_SEED_OFFSET + seed,
                               start=first.configuration, options=options, sense=sense)
    notes = []
    if not loop.closed:
        notes.append(f"the loop did not close ({loop.code})")
    dists, cs = [], []
    found = on = 0
    for k in range(int(starts)):
        r = extreme_configuration(n, orientation, seed=k)
        cs.append(float(r.c_star))
        if not (abs(r.c_star - loop.c) < c_tol and r.residual < 1e-10):
            dists.append(float("nan"))
            notes.append(f"seed {k}: c = {r.c_star!r}, not the critical value {loop.c!r}")
            continue
        found += 1
        d = distance_to_loop(loop, r.configuration)
        dists.append(d)
        on += int(d < tol)
    inv = involution_test(loop, seed=seed) if involution and orientation == "anti" else None
    if n == 6 and orientation == "anti":
        notes.append("N = 6: c = 0 on all of the real M_6^- (Bricard linkage); the extreme fibre "
                     "is the whole real M_6^-, Zariski dimension N-5 = 1 = real dimension")
    return CircleTestResult(n, orientation, loop.c, loop, found, on, int(starts), dists, cs, tol,
                            inv, time.perf_counter() - t0, seed, notes)
