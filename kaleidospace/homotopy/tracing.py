r"""Pseudo-arclength tracing of a one-dimensional real solution set, modulo a group: the one tracer.

The set is :math:`\{F = 0\}` with :math:`F: \mathbb R^n \to \mathbb R^m`; at a smooth point the
tangent :math:`t` spans the kernel of the Jacobian *after* the orbit directions are removed:
with ``orbit(x)`` an (n, k) basis of orbit tangents (e.g. the generators
:math:`w \times b_n` of O(3) on hinges, :func:`hinge_orbit`), :math:`t` is the right singular
vector of :math:`M = [J; O^T]` for its zero singular value. A step predicts :math:`x + h t` and
corrects orthogonally to the tangent and the orbit (Allgower & Georg, *Introduction to
Numerical Continuation Methods*, 2003, sections 2.2, 6.1 and 8.1), by one of two correctors:

* ``"least_squares"``: Gauss-Newton on :math:`[F(y); O^T (y - x_p); r^T (y - x_p)] = 0`
  (any m, with or without an orbit);
* ``"bordered"``: Newton on the square bordered system
  :math:`\begin{pmatrix} J & r \\ r^T & 0 \end{pmatrix}` (Keller's pseudo-arclength
  formulation), for square systems (m = n, no orbit) whose Jacobian has a one-dimensional
  kernel along the curve, e.g. the KKT system of a Morse-Bott critical circle
  (:mod:`kaleidospace.homotopy.kkt`). ``"auto"`` picks it for square systems.

Here :math:`r = P^T P t` and :math:`P` selects the **arc coordinates** (``arc_coordinates``,
default all): the curve is parametrised by the Euclidean arc length of those coordinates only
(e.g. the hinges of a KKT point, not its multipliers), the tangent has :math:`|P t| = 1`, and
steps, turning angles and closure distances are measured in them. The step length adapts to the
corrector's convergence and the turning angle. Alternatively the orbit is quotiented out by a
gauge (``KaleidocycleEquations(gauge=True)``) and ``orbit`` is ``None``.

For a square J symmetric to round-off (a KKT matrix) the singular values are the
|eigenvalues| (``eigvalsh``) and the kernel vector the solution of the bordered system
:math:`[[J, p], [p^T, 0]] [t; \mu] = [0; 1]` with the previous tangent p (the same vector to
O(kernel value / gap), at a fraction of the SVD's cost); the bordered corrector's system can
be solved by a structured factorisation (``bordered_solve``, e.g. the banded + bordered KKT
solver of :class:`kaleidospace.homotopy.kkt.KKTSolver`) instead of a dense LU.

Singular points (bifurcations, nodes) show as a sign change of :math:`\det [M; t^T]` between
consecutive points (when M has n - 1 rows; the tangent orientation is kept by continuity;
Allgower & Georg 2003, section 8.1) and as a dip of the smallest non-kernel singular value
:math:`\sigma_{min}(M)` (``sigma_min``; for square M the kernel value itself is
``kernel_sv``). A loop is **closed** when the trace returns to the start modulo the group:
``align(x_start, x)`` moves the start along its group orbit to the representative nearest the
current point (:func:`hinge_align` for O(3) or SO(3) on hinges; in a gauge slice, the finitely
many representatives of the start), and once the trace has left the start and comes back within
1.5 steps, the last step goes exactly to the foot of that representative on the tangent: the
corrector lands on it when the curve passes through it (the **closure modulo the group**,
``closure_error``). :func:`foot_point` refines the point of a traced curve nearest to any target
by a bounded scalar minimisation along a tangent. The arc length between two points with
tangents at angle :math:`\theta` is the chord times :math:`(\theta/2)/\sin(\theta/2)` (exact on
circles, fourth order in general).

Examples
--------
>>> import numpy as np
>>> f = lambda x: np.array([x @ x - 4.0, x[2] - 0.0])          # circle of radius 2 in R^3
>>> j = lambda x: np.array([2 * x, [0.0, 0.0, 1.0]])
>>> r = trace_curve(f, j, np.array([2.0, 0.0, 0.0]))
>>> r.closed, bool(abs(r.arc_length - 4 * np.pi) < 1e-8)
(True, True)
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

from ..errors import InvalidInputError
from ..numerics.alignment import align as align_mod_o3
from ..numerics.hinges import orbit_directions
from ..results import DETAIL, Result, Status, StatusCode
from .linalg import dense_min_norm
from .newton import NewtonOptions, newton

__all__ = ["TraceCode", "TraceOptions", "SingularPoint", "TraceResult", "FootPoint",
           "trace_curve", "correct", "curve_tangent", "foot_point", "hinge_orbit", "hinge_align",
           "CORRECTORS", "BorderedSolve"]

#: the correctors of :func:`correct` (``"auto"``: bordered for square systems without orbit)
CORRECTORS = ("auto", "least_squares", "bordered")

Residual = Callable[[np.ndarray], np.ndarray]
Align = Callable[[np.ndarray, np.ndarray], np.ndarray]
#: ``solve(y, r, rhs)``: the solution u (n + 1,) of the bordered system
#: [[J(y), r], [r^T, 0]] u = rhs, e.g. by a structured factorisation (raises
#: ``numpy.linalg.LinAlgError`` or ``ValueError`` when it cannot)
BorderedSolve = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


class TraceCode(StatusCode):
    """How a trace ended (``closed`` is the success)."""

    CLOSED = "closed"
    MAX_POINTS = "terminated_max_points"
    MAX_ARC_LENGTH = "terminated_max_arc_length"
    STEP_SIZE_TOO_SMALL = "terminated_step_size_too_small"
    INVALID_START_VALUE = "invalid_start_value"
    CLOSURE_FAILED = "closure_failed"

    @classmethod
    def success_values(cls) -> frozenset[str]:
        return frozenset({"closed"})


@dataclass(frozen=True)
class TraceOptions:
    """Tuning of :func:`trace_curve` (lengths in the arc coordinates).

    Presets: ``default`` (step 0.05, max step 0.1, max turning angle 0.15 rad),
    ``fast`` (max step 0.3, angle 0.4), ``conservative`` (max step 0.02, angle 0.05).
    ``corrector_tol`` is the Newton update size (relative to 1 + |y|) that counts as converged,
    ``residual_tol`` the max |F| that does as well (round-off level of a residual of size 1);
    ``closure_tol`` the distance (mod the group) to the start that counts as closed;
    ``singular_rtol`` the dip of sigma_min below its median that flags a singular point;
    ``corrector`` one of :data:`CORRECTORS`. After an accepted step the step length grows by
    ``step_growth`` (up to ``max_step``) when the first corrector update was below
    ``growth_tol`` times the step and the tangent turned by less than half ``max_angle``.
    ``singular_values=False`` skips the singular values of [J; O^T] where the tangent does not
    need them (a symmetric square J with a previous tangent): ``sigma_min`` and ``kernel_sv``
    are nan there and no ``sigma_min_dip`` is detected; for callers that want the curve only.
    """

    initial_step: float = 0.05
    max_step: float = 0.1
    min_step: float = 1e-9
    max_angle: float = 0.15
    max_points: int = 20_000
    max_arc_length: float = float("inf")
    corrector_tol: float = 1e-13
    residual_tol: float = 1e-13
    max_corrector_iters: int = 6
    closure_tol: float = 1e-7
    singular_rtol: float = 1e-3
    corrector: str = "auto"
    step_growth: float = 1.5
    growth_tol: float = 0.01
    singular_values: bool = True

    def __post_init__(self) -> None:
        if self.corrector not in CORRECTORS:
            raise InvalidInputError(f"corrector must be one of {CORRECTORS}, got "
                                    f"{self.corrector!r}")
        if not 0 < self.min_step <= self.initial_step <= self.max_step:
            raise InvalidInputError("steps must satisfy 0 < min_step <= initial_step <= "
                                    f"max_step, got {self.min_step}, {self.initial_step}, "
                                    f"{self.max_step}")

    @classmethod
    def preset(cls, name: str) -> TraceOptions:
        presets = {"default": cls(),
                   "fast": cls(initial_step=0.1, max_step=0.3, max_angle=0.4),
                   "conservative": cls(initial_step=0.01, max_step=0.02, max_angle=0.05)}
        if name not in presets:
            raise InvalidInputError(f"preset must be one of {sorted(presets)}, got {name!r}")
        return presets[name]


@dataclass(frozen=True)
class SingularPoint:
    """A point where the trace passed a rank drop: ``x``, its ``arc_length`` from the start,
    ``sigma_min`` of [J; O^T] there and how it was detected (``kind``: ``det_sign_change`` or
    ``sigma_min_dip``)."""

    x: np.ndarray
    arc_length: float
    sigma_min: float
    kind: str


@dataclass
class TraceResult(Result):
    """Result of :func:`trace_curve` (``status`` a :class:`TraceCode`).

    ``points`` (k, n) along the curve (the last one the closing point when closed) and their
    unit ``curve_tangents`` (|P t| = 1), ``arc_lengths`` (k,) cumulative, ``arc_length`` total,
    ``closure_error`` (distance mod the group of the last point to the start, nan when the
    start was invalid), ``singular_points``, ``max_residual`` (max |F| over all points),
    ``sigma_min`` (k,) the smallest singular value of [J; O^T] off the kernel and
    ``kernel_sv`` (k,) the kernel one (0 when [J; O^T] has fewer than n rows), step counts,
    the ``corrector`` used and the options.
    """

    points: np.ndarray = field(metadata=DETAIL)
    curve_tangents: np.ndarray = field(metadata=DETAIL)
    arc_lengths: np.ndarray = field(metadata=DETAIL)
    arc_length: float
    closure_error: float
    singular_points: list[SingularPoint]
    max_residual: float
    sigma_min: np.ndarray = field(metadata=DETAIL)
    kernel_sv: np.ndarray = field(metadata=DETAIL)
    accepted_steps: int
    rejected_steps: int
    seconds: float
    corrector: str
    options: TraceOptions = field(default_factory=TraceOptions)
    method: str = field(default="pseudo-arclength (tangent: the kernel vector of [J; O^T] "
                                "from the SVD, or for a symmetric square J from the bordered "
                                "system with the previous tangent; corrector orthogonal to "
                                "the tangent and the orbit)", kw_only=True)

    derived = ("closed", "n_points", "min_sigma_min")

    @property
    def closed(self) -> bool:
        return self.status == TraceCode.CLOSED

    @property
    def n_points(self) -> int:
        return int(len(self.points))

    @property
    def min_sigma_min(self) -> float | None:
        return float(self.sigma_min.min()) if self.sigma_min.size else None


@dataclass
class FootPoint(Result):
    """The point ``x`` of a curve nearest (by a given distance) to a target, its ``distance``,
    and its signed offset ``s`` along the tangent it was found on (``status`` failed when the
    corrector failed everywhere in the window)."""

    x: np.ndarray
    distance: float
    s: float


# ------------------------------------------------------------------------- group helpers
def hinge_orbit(n: int, extra: int = 0) -> Callable[[np.ndarray], np.ndarray]:
    """Orbit tangents of SO(3) on x = (b_0..b_{N-1}, [extra invariant entries]).

    Returns x -> (3N + extra, 3): column k is (e_k x b_n)_n
    (:func:`kaleidospace.numerics.hinges.orbit_directions`), zero on the invariant entries
    (such as c).
    """
    def orbit(x: np.ndarray) -> np.ndarray:
        dirs = orbit_directions(np.asarray(x[: 3 * n]).reshape(n, 3))
        return np.vstack([dirs, np.zeros((extra, 3), dtype=dirs.dtype)])
    return orbit


def hinge_align(n: int, extra: int = 0, proper: bool = True) -> Align:
    """(x_ref, x) -> x_ref moved by the element of SO(3) (``proper``) or O(3) that brings its
    hinges nearest to those of x (:func:`kaleidospace.numerics.alignment.align`); the
    ``extra`` trailing entries are invariant."""
    def align(x_ref: np.ndarray, x: np.ndarray) -> np.ndarray:
        a = np.asarray(x_ref[: 3 * n]).reshape(n, 3)
        q = align_mod_o3(a, np.asarray(x[: 3 * n]).reshape(n, 3), proper=proper).q
        return np.concatenate([(a @ q.T).ravel(), np.asarray(x_ref[3 * n:])])
    return align


# ------------------------------------------------------------------------- the corrector
def _dense(j) -> np.ndarray:
    return j.toarray() if hasattr(j, "toarray") else np.asarray(j)


def _metric(n: int, arc_coordinates) -> np.ndarray:
    """0/1 weights of the arc coordinates (all ones by default)."""
    w = np.zeros(n)
    if arc_coordinates is None:
        w[:] = 1.0
    else:
        w[np.asarray(arc_coordinates)] = 1.0
    if not w.any():
        raise InvalidInputError("arc_coordinates selects no coordinate")
    return w


def _corrector_kind(kind: str, m: int, n: int, orbit) -> str:
    if kind == "auto":
        return "bordered" if m == n and orbit is None else "least_squares"
    if kind == "bordered" and (m != n or orbit is not None):
        raise InvalidInputError(f"the bordered corrector needs a square system without orbit, "
                                f"got {m} equations in {n} unknowns"
                                + (" and an orbit" if orbit is not None else ""))
    return kind


def correct(residual: Residual, jacobian: Callable, x_pred: np.ndarray, tangent: np.ndarray,
            options: TraceOptions | None = None, orbit_q: np.ndarray | None = None,
            arc_coordinates=None, *,
            bordered_solve: BorderedSolve | None = None) -> tuple[np.ndarray, bool, float]:
    """Correct the predicted point ``x_pred`` onto {F = 0} orthogonally to ``tangent`` (in the
    arc coordinates) and to the orthonormal orbit basis ``orbit_q`` (module docstring);
    ``bordered_solve`` (:data:`BorderedSolve`, bordered corrector only) replaces the dense LU
    of the bordered matrix.

    Returns (y, converged, size of the first update): converged when an update is below
    ``options.corrector_tol * (1 + |y|)`` or max |F(y)| below ``options.residual_tol``,
    within ``options.max_corrector_iters`` updates.
    """
    opt = options or TraceOptions()
    x_pred = np.asarray(x_pred, dtype=float)
    w = _metric(x_pred.size, arc_coordinates)
    kind = _corrector_kind(opt.corrector, np.asarray(residual(x_pred)).size, x_pred.size,
                           orbit_q)
    return _correct(residual, jacobian, x_pred, w * tangent, kind, opt, orbit_q,
                    bordered_solve=bordered_solve)


def _correct(residual: Residual, jacobian: Callable, x_pred: np.ndarray, r: np.ndarray,
             kind: str, opt: TraceOptions, orbit_q: np.ndarray | None,
             max_first: float = float("inf"),
             bordered_solve: BorderedSolve | None = None) -> tuple[np.ndarray, bool, float]:
    """:func:`correct` with the border row r = P^T P t and the corrector kind resolved; gives
    up at once when the first update exceeds ``max_first``. ``bordered_solve`` (bordered
    corrector only): the structured solve of the bordered system, instead of a dense LU of
    the matrix built from ``jacobian``."""
    y, first = x_pred.copy(), float("inf")
    n = x_pred.size
    a = rhs = None
    for it in range(opt.max_corrector_iters):
        f = np.asarray(residual(y))
        if it and float(np.max(np.abs(f))) <= opt.residual_tol:
            return y, True, first
        offset = -(r @ (y - x_pred))
        if kind == "bordered":
            if rhs is None:
                rhs = np.empty(n + 1)
            rhs[:n], rhs[n] = -f, offset
            try:
                if bordered_solve is not None:
                    dy = np.asarray(bordered_solve(y, r, rhs))[:n]
                else:
                    if a is None:       # [[J, r], [r^T, 0]], J refilled in place
                        a = np.zeros((n + 1, n + 1))
                        a[:n, n] = a[n, :n] = r
                    a[:n, :n] = _dense(jacobian(y))
                    dy = np.linalg.solve(a, rhs)[:n]
            except (np.linalg.LinAlgError, ValueError):
                return y, False, first
        else:
            jy = _dense(jacobian(y))
            rows = [jy] + ([orbit_q.T] if orbit_q is not None else []) + [r[None]]
            rhs_ls = [-f] + ([-(orbit_q.T @ (y - x_pred))] if orbit_q is not None else []) + [
                [offset]]
            dy = dense_min_norm(np.vstack(rows), np.concatenate(rhs_ls))
        if not np.all(np.isfinite(dy)):
            return y, False, first
        y = y + dy
        size = float(np.linalg.norm(dy))
        if it == 0:
            first = size
            if size > max_first:
                return y, False, first
        if size <= opt.corrector_tol * (1 + np.linalg.norm(y)):
            return y, True, first
    return y, False, first


# ------------------------------------------------------------------------- the tracer
def curve_tangent(jacobian: Callable, x: np.ndarray, orbit=None, arc_coordinates=None,
                  previous: np.ndarray | None = None) -> np.ndarray:
    """The unit tangent (|P t| = 1 in the arc coordinates) of the curve {F = 0} mod the orbit
    at x: the right singular vector of [J; O^T] of its smallest singular value, oriented like
    ``previous`` (in the arc coordinates) when given."""
    x = np.asarray(x, dtype=float)
    return _Frame(jacobian, orbit, _metric(x.size, arc_coordinates), x, previous, False).tangent


class _Frame:
    """Tangent data at a point: orbit basis q, unit tangent, sigma_min, kernel sv, det sign."""

    def __init__(self, jacobian: Callable, orbit, w: np.ndarray, x: np.ndarray,
                 t_prev: np.ndarray | None, values: bool = True):
        n = x.size
        j = _dense(jacobian(x))
        if orbit is not None:
            self.q, _ = np.linalg.qr(orbit(x))
            m = np.vstack([j, self.q.T])
        else:
            self.q, m = None, j
        s, v = _singular_data(m, t_prev, values)
        tan = v / np.linalg.norm(w * v)
        if t_prev is not None and (w * tan) @ t_prev < 0:
            tan = -tan
        self.tangent = tan
        if s is None:
            self.sigma_min = self.kernel_sv = float("nan")
        else:
            padded = np.concatenate([s, np.zeros(max(n - s.size, 0))])
            self.sigma_min = float(padded[n - 2]) if n >= 2 else 0.0
            self.kernel_sv = float(padded[n - 1])
        # det [M; t^T] is defined when M has n - 1 rows (a curve cut out by square data)
        self.sign = float(np.sign(np.linalg.det(np.vstack([m, tan])))) \
            if m.shape[0] == n - 1 else 0.0


def _singular_data(m: np.ndarray, p: np.ndarray | None = None, values: bool = True
                   ) -> tuple[np.ndarray | None, np.ndarray]:
    """Singular values (descending) of m and the right singular vector of the smallest one.

    A square m symmetric to round-off (a KKT matrix) has the singular values |eigenvalues| of
    its symmetric part (``eigvalsh``); its kernel vector (the eigenvector of the smallest
    |eigenvalue|, up to scale) is then the solution t of the bordered system
    [[m, p], [p^T, 0]] [t; mu] = [0; 1] for the previous tangent p: its error is
    O(kernel value / gap), the accuracy of the eigenvector itself. Together about 2.5x
    cheaper than the SVD. Without p, or when that solve fails, the eigenvector of ``eigh``;
    any other m by the SVD. ``values=False``: the singular values (None) are not computed
    where the kernel vector does not need them.
    """
    n = m.shape[0]
    if n == m.shape[1]:
        asym = float(np.max(np.abs(m - m.T), initial=0.0))
        if asym <= 4 * np.finfo(float).eps * float(np.max(np.abs(m), initial=0.0)):
            sym = 0.5 * (m + m.T)
            if p is not None:
                a = np.zeros((n + 1, n + 1))
                a[:n, :n], a[:n, n], a[n, :n] = sym, p, p
                rhs = np.zeros(n + 1)
                rhs[n] = 1.0
                try:
                    v = np.linalg.solve(a, rhs)[:n]
                except np.linalg.LinAlgError:
                    v = None
                if v is not None and np.all(np.isfinite(v)):
                    if not values:
                        return None, v
                    return np.sort(np.abs(np.linalg.eigvalsh(sym)))[::-1], v
            lam, vec = np.linalg.eigh(sym)
            order = np.argsort(-np.abs(lam), kind="stable")
            return np.abs(lam)[order], vec[:, order[-1]]
    _, s, vt = np.linalg.svd(m)
    return s, vt[-1]


def _arc(w: np.ndarray, x: np.ndarray, y: np.ndarray, angle: float) -> float:
    chord = float(np.linalg.norm(w * (y - x)))
    return chord * (angle / 2 / np.sin(angle / 2) if angle > 1e-8 else 1.0)


def trace_curve(residual: Residual, jacobian: Callable, x0: np.ndarray,
                orbit: Callable[[np.ndarray], np.ndarray] | None = None,
                align: Align | None = None, direction: np.ndarray | None = None,
                options: TraceOptions | None = None, newton_kwargs: dict | None = None, *,
                arc_coordinates=None,
                bordered_solve: BorderedSolve | None = None) -> TraceResult:
    """Trace the real curve {F = 0} (mod the orbit) through ``x0`` until it closes.

    Parameters
    ----------
    residual, jacobian : callables
        F (m,) and its Jacobian (m, n), dense or sparse; the solution set must be a curve
        times the orbit near x0.
    x0 : ndarray (n,)
        A point on or near the curve (projected first by :func:`newton`).
    orbit : callable x -> (n, k), optional
        Basis of the orbit tangents at x (quotiented out). ``None``: no group (gauge form).
    align : callable (x_ref, x) -> x_ref', optional
        Moves x_ref along its group orbit nearest to x (closure mod the group). Default:
        identity.
    direction : ndarray (n,), optional
        Initial orientation of the tangent (default: its largest arc component positive).
    options : TraceOptions
    newton_kwargs : dict
        Passed to the initial :func:`newton` (e.g. ``row_sites``/``col_sites``).
    arc_coordinates : slice or index array, optional
        The coordinates whose arc length parametrises the curve (default: all).
    bordered_solve : callable, optional
        :data:`BorderedSolve`: a structured solve of the bordered corrector's system (e.g. the
        banded + bordered KKT factorisation), instead of a dense LU of ``jacobian``'s matrix.

    Returns
    -------
    TraceResult
    """
    opt = options or TraceOptions()
    tic = time.perf_counter()
    align = align or (lambda ref, x: ref)
    proj = newton(residual, jacobian, np.asarray(x0, dtype=float),
                  NewtonOptions(atol=1e-13, max_iters=50), **(newton_kwargs or {}))
    x = proj.x
    w = _metric(x.size, arc_coordinates)
    res0 = float(np.max(np.abs(residual(x))))
    kind = _corrector_kind(opt.corrector, np.asarray(residual(x)).size, x.size, orbit)
    if not proj.success and res0 > 1e-8:
        return TraceResult(x[None], np.zeros((1, x.size)), np.zeros(1), 0.0, float("nan"), [],
                           res0, np.zeros(0), np.zeros(0), 0, 0, time.perf_counter() - tic,
                           kind, opt, status=TraceCode.INVALID_START_VALUE,
                           message=f"the start does not converge onto the curve (max |F| = "
                                   f"{res0:.3g})")
    fr = _Frame(jacobian, orbit, w, x, None if direction is None else w * direction)
    if direction is None and (w * fr.tangent)[np.argmax(np.abs(w * fr.tangent))] < 0:
        fr.tangent, fr.sign = -fr.tangent, -fr.sign
    walk = _Walk(residual, jacobian, orbit, align, w, opt, kind, x, fr, res0, bordered_solve)
    walk.run()
    return walk.result(time.perf_counter() - tic)


class _Walk:
    """The state of one trace (points, tangents, step size) and its step loop."""

    def __init__(self, residual, jacobian, orbit, align, w, opt: TraceOptions, kind: str,
                 x: np.ndarray, fr: _Frame, res0: float,
                 bordered_solve: BorderedSolve | None = None):
        self.residual, self.jacobian, self.orbit, self.align = residual, jacobian, orbit, align
        self.bordered_solve = bordered_solve
        self.w, self.opt, self.kind = w, opt, kind
        self.x_start, self.x, self.fr = x.copy(), x, fr
        self.points, self.curve_tangents, self.lengths = [x.copy()], [fr.tangent], [0.0]
        self.sigmas, self.kernels = [fr.sigma_min], [fr.kernel_sv]
        self.singular: list[SingularPoint] = []
        self.max_res = res0
        self.h, self.arc, self.accepted, self.rejected = opt.initial_step, 0.0, 0, 0
        self.code = TraceCode.MAX_POINTS

    def run(self) -> None:
        opt, w = self.opt, self.w
        left = False
        while self.accepted < opt.max_points:
            gap = self.align(self.x_start, self.x) - self.x
            dist = float(np.linalg.norm(w * gap))
            left = left or dist > 3 * opt.initial_step
            ahead = float((w * self.fr.tangent) @ gap)
            closing = left and dist < 1.5 * self.h and ahead > 0
            step = ahead if closing else self.h
            new, angle, first = self._step(step, closing)
            if new is None:
                self.rejected += 1
                self.h *= 0.5
                if self.h < opt.min_step:
                    self.code = TraceCode.STEP_SIZE_TOO_SMALL
                    return
                continue
            self._accept(new, angle)
            if closing:
                self.code = TraceCode.CLOSED
                return
            if self.arc > opt.max_arc_length:
                self.code = TraceCode.MAX_ARC_LENGTH
                return
            if first < opt.growth_tol * abs(step) and angle < 0.5 * opt.max_angle:
                self.h = min(opt.step_growth * self.h, opt.max_step)

    def _step(self, step: float, closing: bool) -> tuple[tuple | None, float, float]:
        """Predict ``step`` along the tangent and correct: ((y, frame) or None, angle, first
        update). Rejected when the corrector fails, its first update exceeds a quarter of the
        step, or the tangent turns by more than ``max_angle`` (except on the closing step)."""
        opt, w, t = self.opt, self.w, self.fr.tangent
        y, ok, first = _correct(self.residual, self.jacobian, self.x + step * t, w * t,
                                self.kind, opt, self.fr.q,
                                max_first=0.25 * abs(step) + 10 * opt.corrector_tol,
                                bordered_solve=self.bordered_solve)
        if not ok:
            return None, 0.0, first
        new = _Frame(self.jacobian, self.orbit, w, y, w * t, opt.singular_values)
        angle = float(np.arccos(np.clip((w * new.tangent) @ t, -1.0, 1.0)))
        if angle > opt.max_angle and not closing:
            return None, angle, first
        return (y, new), angle, first

    def _accept(self, point: tuple[np.ndarray, _Frame], angle: float) -> None:
        y, new = point
        self.arc += _arc(self.w, self.x, y, angle)
        old = self.fr
        if new.sign != old.sign and old.sign != 0 and new.sign != 0:
            k = int(np.argmin([old.sigma_min, new.sigma_min]))
            self.singular.append(SingularPoint((self.x, y)[k].copy(),
                                               (self.lengths[-1], self.arc)[k],
                                               min(old.sigma_min, new.sigma_min),
                                               "det_sign_change"))
        self.x, self.fr = y, new
        self.accepted += 1
        self.points.append(y.copy())
        self.curve_tangents.append(new.tangent)
        self.lengths.append(self.arc)
        self.sigmas.append(new.sigma_min)
        self.kernels.append(new.kernel_sv)
        self.max_res = max(self.max_res, float(np.max(np.abs(self.residual(y)))))

    def _dips(self, sig: np.ndarray) -> None:
        """Dips of sigma_min far below its typical size without a determinant sign change."""
        if sig.size <= 2:
            return
        typical = float(np.median(sig))
        for i in range(1, sig.size - 1):
            if (sig[i] < self.opt.singular_rtol * typical and sig[i] <= sig[i - 1]
                    and sig[i] <= sig[i + 1]
                    and not any(abs(s.arc_length - self.lengths[i]) < 2 * self.opt.max_step
                                for s in self.singular)):
                self.singular.append(SingularPoint(self.points[i].copy(), self.lengths[i],
                                                   float(sig[i]), "sigma_min_dip"))

    def result(self, seconds: float) -> TraceResult:
        sig = np.array(self.sigmas)
        self._dips(sig)
        err = float(np.linalg.norm(self.w * (self.align(self.x_start, self.x) - self.x)))
        code = self.code
        message = ""
        if code == TraceCode.CLOSED and err > self.opt.closure_tol:
            code = TraceCode.CLOSURE_FAILED
            message = (f"the trace came back to the start only within {err:.3g} > closure_tol"
                       f" = {self.opt.closure_tol:g}")
        elif code != TraceCode.CLOSED:
            message = f"the trace ended without closing ({code.value})"
        return TraceResult(np.array(self.points), np.array(self.curve_tangents),
                           np.array(self.lengths), self.arc, err, self.singular, self.max_res,
                           sig, np.array(self.kernels), self.accepted, self.rejected, seconds,
                           self.kind, self.opt, status=code, message=message)


# ------------------------------------------------------------------------- foot points
def foot_point(residual: Residual, jacobian: Callable, x: np.ndarray, tangent: np.ndarray,
               distance: Callable[[np.ndarray], float], span: float,
               options: TraceOptions | None = None, arc_coordinates=None, *,
               bordered_solve: BorderedSolve | None = None) -> FootPoint:
    """The point of the curve through ``x`` (tangent ``tangent``) within ``span`` of it (in the
    arc coordinates) that minimises ``distance``, by a bounded scalar minimisation over the
    offset s of the corrected points :func:`correct` (x + s t).

    The result is exact to about the corrector tolerance, not the step size, when the minimum
    lies inside the window; a window in which the corrector fails everywhere returns ``x``
    with distance inf. ``bordered_solve``: as in :func:`trace_curve`.
    """
    opt = options or TraceOptions()
    x = np.asarray(x, dtype=float)
    w = _metric(x.size, arc_coordinates)
    kind = _corrector_kind(opt.corrector, np.asarray(residual(x)).size, x.size, None)
    cache: dict[float, np.ndarray | None] = {}
    found: dict[float, np.ndarray] = {0.0: x}      # corrected points (x is on the curve)

    def point(s: float) -> np.ndarray | None:
        if s not in cache:
            # start from the corrected point of the nearest offset moved along the tangent: it
            # lies on the same hyperplane r.(y - x - s t) = 0 as x + s t, nearer the curve
            near = min(found, key=lambda u: abs(u - s))
            y, ok, _ = _correct(residual, jacobian, found[near] + (s - near) * tangent,
                                w * tangent, kind, opt, None, bordered_solve=bordered_solve)
            cache[s] = y if ok else None
            if ok:
                found[s] = y
        return cache[s]

    def objective(s: float) -> float:
        y = point(s)
        return float("inf") if y is None else distance(y) ** 2

    r = minimize_scalar(objective, bounds=(-span, span), method="bounded",
                        options={"xatol": 1e-12 * max(span, 1.0), "maxiter": 200})
    s = float(r.x)
    y = point(s)
    if y is None:
        return FootPoint(x.copy(), float("inf"), 0.0, status=Status.FAILED,
                         message="the corrector failed in the whole window",
                         method="bounded scalar minimisation along the tangent")
    return FootPoint(y, float(distance(y)), s, status=Status.SUCCESS,
                     method="bounded scalar minimisation along the tangent")
