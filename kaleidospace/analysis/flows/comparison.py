r"""The flows compared with each other and with the fibre they move on (conjecture items 2-3).

* :func:`compare_flows`: mKdV versus sine-Gordon on an oriented Kaleidocycle, velocities modulo
  the orbit directions and the orbits as sets modulo O(3);
* :func:`fibre_tangent_comparison`: the flow velocity versus the tangent of the fibre at one
  point -- the kernel of the fibre Jacobian modulo the orbit
  (:func:`kaleidospace.numerics.rank.null_space`, :func:`~kaleidospace.numerics.hinges.orbit_basis`)
  and, where it is bigger than a line at a critical point of :math:`\pi_c`, the kernel of the
  projected Hessian of the Lagrangian (:func:`kaleidospace.homotopy.kkt.projected_hessian`);
* :func:`orbit_vs_trace`: the orbit versus the fibre traced by pseudo-arclength continuation
  (:func:`kaleidospace.homotopy.tracing.trace_curve`).

Examples
--------
>>> from kaleidospace.homotopy.extreme import extreme_value
>>> cmp = fibre_tangent_comparison(extreme_value(7, "anti", starts=2).configuration)
>>> cmp.kernel_dimension, cmp.angle < 1e-7
(2, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import InvalidInputError
from ...homotopy.kkt import multipliers, projected_hessian
from ...homotopy.tracing import TraceOptions, hinge_align, hinge_orbit, trace_curve
from ...moduli.configuration import Configuration
from ...moduli.equations import KaleidocycleEquations
from ...moduli.gauge import to_gauge
from ...moduli.validation import check_positive_float, check_positive_int
from ...numerics.alignment import distances_mod_o3
from ...numerics.hinges import orbit_basis
from ...numerics.rank import column_space, null_space
from ...results import Result, Status
from .integrator import (
    check_equation,
    check_flow_tolerances,
    default_equation,
    dense_trajectory,
    flow_configuration,
    flow_velocity,
    integrate_flow,
)
from .orbits import closest_return, orbit_period

__all__ = ["OrbitComparison", "FibreTangentComparison", "TraceComparison", "compare_flows",
           "fibre_tangent_comparison", "orbit_vs_trace"]


def _angle(u: np.ndarray, v: np.ndarray) -> float:
    """Angle in [0, pi/2] between the lines spanned by u and v."""
    nu, nv = np.linalg.norm(u), np.linalg.norm(v)
    if nu == 0 or nv == 0:
        return float("nan")
    along = float(u @ v) / nv
    # atan2 of the orthogonal and parallel parts: accurate for small angles (arccos is not)
    return float(np.arctan2(np.linalg.norm(u - along * v / nv), abs(along)))


def _horizontal(v: np.ndarray, b: np.ndarray) -> np.ndarray:
    """v (3N,) minus its component along the O(3) orbit at the hinges b."""
    q, _ = orbit_basis(b)
    return v - q @ (q.T @ v)


# ---------------------------------------------------------------------------- two flows
@dataclass
class OrbitComparison(Result):
    """mKdV versus sine-Gordon on one configuration (odd N, oriented).

    ``velocity_angles``: at sample points of the mKdV orbit, the angle between the two hinge
    velocities modulo the orbit directions (0 when the motions agree up to rigid motion and
    time reparametrisation); ``speed_ratios``: |v_sG| / |v_mKdV| there (mod orbit);
    ``hausdorff``: symmetric Hausdorff distance mod O(3) between the sampled orbits (None when
    a period was not found: then ``status`` is partial); ``periods``: the two periods.
    """

    n: int
    c: float
    total_curvature: float
    velocity_angles: list[float]
    speed_ratios: list[float]
    hausdorff: float | None
    periods: tuple[float | None, float | None]
    samples: int


def compare_flows(configuration: Configuration, samples: int = 24, rtol: float = 1e-11,
                  atol: float = 1e-12, t_max: float | None = None,
                  mkdv_period: float | None = None) -> OrbitComparison:
    """Compare the mKdV and the sine-Gordon motions of an oriented Kaleidocycle (paper,
    sec:motion_kaleidocycle and conjecture item 3): velocities mod the orbit directions, and the
    orbits as sets mod O(3). The sine-Gordon w uses the gauge sum sin w_n = 0.

    ``mkdv_period``: the period of the mKdV orbit when the caller already has it from
    :func:`~kaleidospace.analysis.flows.orbits.orbit_period` with the same ``t_max``, ``rtol``
    and ``atol`` (e.g. :func:`~kaleidospace.analysis.flows.orbits.flow_orbit`'s); it is then not
    computed again."""
    rtol, atol = check_flow_tolerances(rtol, atol)
    samples = check_positive_int(samples, "samples", 1, 100_000)
    if mkdv_period is not None:
        mkdv_period = check_positive_float(mkdv_period, "mkdv_period")
    cfg, c = flow_configuration(configuration)
    if cfg.orientation != "oriented":
        raise InvalidInputError("compare_flows needs an oriented configuration")
    total = float(np.sum(flow_velocity(cfg, "mkdv").kappa))
    if mkdv_period is None:
        pm = orbit_period(cfg, "mkdv", t_max=t_max, rtol=rtol, atol=atol, shifts=False,
                          reversals=False)
        mkdv_period, mkdv_span = pm.period, pm.t_max
    else:
        mkdv_span = mkdv_period
    ps = orbit_period(cfg, "sine-gordon", t_max=t_max, rtol=rtol, atol=atol, shifts=False,
                      reversals=False, singular="gauge")
    res_m = integrate_flow(cfg, "mkdv", t_final=mkdv_period or mkdv_span, n_samples=samples + 1,
                           rtol=rtol, atol=atol)
    res_s = integrate_flow(cfg, "sine-gordon", t_final=ps.period or ps.t_max,
                           n_samples=4 * samples + 1, rtol=rtol, atol=atol, singular="gauge")
    angles, ratios = [], []
    for point in res_m.configurations()[:-1]:
        vm = _horizontal(flow_velocity(point, "mkdv").hinges.ravel(), point.hinges)
        vs = _horizontal(flow_velocity(point, "sine-gordon", singular="gauge").hinges.ravel(),
                         point.hinges)
        angles.append(_angle(vm, vs))
        ratios.append(float(np.linalg.norm(vs) / np.linalg.norm(vm)))
    hausdorff = None
    if mkdv_period is not None and ps.period is not None:
        dense_m = integrate_flow(cfg, "mkdv", t_final=mkdv_period, n_samples=4 * samples + 1,
                                 rtol=rtol, atol=atol).hinges
        d1 = max(float(distances_mod_o3(res_s.hinges, a).min()) for a in res_m.hinges)
        d2 = max(float(distances_mod_o3(dense_m, a).min()) for a in res_s.hinges[::4])
        hausdorff = float(max(d1, d2))
    return OrbitComparison(
        cfg.n, c, total, angles, ratios, hausdorff, (mkdv_period, ps.period), samples,
        status=Status.SUCCESS if hausdorff is not None else Status.PARTIAL,
        message="" if hausdorff is not None else "a period was not found: no Hausdorff distance",
        method="velocities mod orbit directions; sampled Hausdorff mod O(3) (grid: 4x denser on "
               "the other orbit, so it is an upper bound including the sampling error)")


# ---------------------------------------------------------------------------- the fibre
@dataclass
class FibreTangentComparison(Result):
    """Flow velocity versus the tangent of the fibre at one point.

    ``singular_values``: of the fibre Jacobian (c fixed, 2N+3 x 3N), ascending;
    ``rank``: its numerical rank (:func:`kaleidospace.numerics.rank.null_space`);
    ``kernel_dimension``: dim ker J minus the orbit -- the Zariski tangent dimension mod O(3),
    N-6 generically and N-5 at an extreme fibre; ``jacobian_residual``: |J v| / |v| for the
    flow velocity v (0: the flow is tangent to the fibre to first order); ``angle_to_kernel``:
    angle between v (mod orbit) and ker J (mod orbit); ``tangent``: the fibre tangent used --
    the kernel itself when it is a line, else (at a critical point of pi_c, J rank deficient)
    the kernel direction of the projected Hessian of the Lagrangian of c on T_p M_N
    (:func:`kaleidospace.homotopy.kkt.projected_hessian`; at a Morse-Bott critical fibre the
    real fibre's tangent), lifted from the gauge to the configuration's frame;
    ``q_eigenvalues``: the projected Hessian's eigenvalues, ascending by |.|; ``angle``: angle
    between v (mod orbit) and that tangent line (nan, with status partial, at a non-critical
    point whose fibre is more than a curve: no tangent line there).
    """

    n: int
    orientation: str
    equation: str
    c: float
    singular_values: list[float]
    rank: int
    kernel_dimension: int
    jacobian_residual: float
    angle_to_kernel: float
    q_eigenvalues: list[float]
    angle: float
    rank_tol: float


def _second_order_tangent(cfg: Configuration, c: float) -> tuple[np.ndarray, list[float]]:
    """Kernel direction (full coordinates, mod orbit not yet removed) of the projected Hessian
    of the Lagrangian of c at a critical point, and its eigenvalues ascending by |.|."""
    eq = KaleidocycleEquations(cfg.n, cfg.orientation, gauge=True)
    canon, q = to_gauge(cfg.hinges)
    x = eq.join(canon, c)
    lam, _ = multipliers(eq, x, 1)
    ph = projected_hessian(eq, x, lam, 1)
    order = np.argsort(np.abs(ph.eigenvalues))
    u = ph.vectors[:, order[0]]
    # the gauge velocity u moves the canonical hinges by split(x + u) - split(x); b = canon @ q
    du = eq.split(x + u)[0] - eq.split(x)[0]
    return (du @ q).ravel(), [float(e) for e in ph.eigenvalues[order]]


def fibre_tangent_comparison(configuration: Configuration, equation: str | None = None,
                             rank_tol: float = 1e-8, singular: str = "auto"
                             ) -> FibreTangentComparison:
    """Angle between the flow's hinge velocity (mod orbit directions) and the fibre's tangent
    (see :class:`FibreTangentComparison`)."""
    cfg, c = flow_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    eq = KaleidocycleEquations(cfg.n, cfg.orientation, c=c)
    jac = eq.jacobian_dense(eq.join(cfg.hinges))
    kernel, ev = null_space(jac, rank_tol)
    q, _ = orbit_basis(cfg.hinges)
    kbasis, _ = column_space(kernel - q @ (q.T @ kernel))
    v = flow_velocity(cfg, eqn, singular=singular).hinges.ravel()
    vp = v - q @ (q.T @ v)
    proj = kbasis @ (kbasis.T @ vp)
    eig: list[float] = []
    message, status = "", Status.SUCCESS
    if kbasis.shape[1] == 1:
        angle = _angle(vp, kbasis[:, 0])
    elif ev.rank < jac.shape[0]:
        tangent, eig = _second_order_tangent(cfg, c)
        angle = _angle(vp, _horizontal(tangent, cfg.hinges))
    else:
        angle, status = float("nan"), Status.PARTIAL
        message = (f"not a critical point of pi_c: the fibre is {kbasis.shape[1]}-dimensional "
                   "here and has no tangent line")
    return FibreTangentComparison(
        cfg.n, cfg.orientation, eqn, c, [float(s) for s in ev.singular_values[::-1]], ev.rank,
        kbasis.shape[1], float(np.linalg.norm(jac @ v) / np.linalg.norm(v)),
        float(np.arctan2(np.linalg.norm(vp - proj), np.linalg.norm(proj))), eig, angle,
        rank_tol, status=status, message=message,
        method="null space of the fibre Jacobian mod the orbit; projected Hessian of the "
               "Lagrangian (homotopy.kkt) at critical points")


# ---------------------------------------------------------------------------- the trace
@dataclass
class TraceComparison(Result):
    """The flow's orbit versus the fibre traced by pseudo-arclength continuation
    (:func:`kaleidospace.homotopy.tracing.trace_curve`), both modulo O(3).

    ``trace_to_orbit``: max over traced points of the distance to the orbit (refined);
    ``orbit_to_trace``: max over orbit samples of the distance to the nearest traced vertex
    (bounded by the trace's step, a coverage check); ``orbit_arc_length`` (the integral of
    |db/dt mod orbit directions| over one loop modulo SO(3): the period, or twice the period
    when the return at the period is a reflection) and ``trace_arc_length`` (the tracer closes
    modulo SO(3)); ``trace_closed``, ``trace_status``; ``period`` (modulo O(3)).
    """

    n: int
    orientation: str
    equation: str
    c: float
    trace_closed: bool
    trace_status: str
    trace_points: int
    trace_to_orbit: float
    orbit_to_trace: float
    orbit_arc_length: float
    trace_arc_length: float
    period: float | None


def orbit_vs_trace(configuration: Configuration, equation: str | None = None,
                   samples: int = 2000, trace_options: TraceOptions | None = None,
                   rtol: float = 1e-11, atol: float = 1e-12) -> TraceComparison:
    """Compare the orbit of the flow with the traced fibre through the same point.

    The fibre is traced with :func:`kaleidospace.homotopy.tracing.trace_curve` (c fixed,
    SO(3) orbit quotiented by ``hinge_orbit`` / ``hinge_align``). The tracer needs the fibre to
    be a smooth curve in the Zariski sense (kernel of [J; O^T] one-dimensional): true at the
    extreme for N = 6 but not for N >= 7, where the Zariski tangent mod O(3) is
    (N-5)-dimensional and the tracer stops (``trace_status`` says so; the set distances are then
    those of the few traced points, and ``status`` is failed).
    """
    cfg, c = flow_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    n = cfg.n
    eq = KaleidocycleEquations(n, cfg.orientation, c=c)
    tr = trace_curve(eq.residual, eq.jacobian, eq.join(cfg.hinges), orbit=hinge_orbit(n),
                     align=hinge_align(n), options=trace_options,
                     newton_kwargs={"row_sites": eq.row_sites, "col_sites": eq.column_sites})
    pr = orbit_period(cfg, eqn, shifts=False, reversals=False, rtol=rtol, atol=atol)
    t_max = pr.period if pr.period is not None else pr.t_max
    if pr.return_det is not None and pr.return_det < 0:
        t_max *= 2  # the tracer closes modulo SO(3): compare with the loop of length 2 P
    rhs, sol = dense_trajectory(cfg, eqn, t_max, rtol, atol)
    ts = np.linspace(0.0, t_max, samples)
    orbit = np.array([rhs.hinges(sol(t)) for t in ts])
    pts = np.asarray(tr.points)[:, : 3 * n].reshape(-1, n, 3)
    t_to_o = 0.0
    for p in pts:
        d = distances_mod_o3(orbit, p)
        i = int(np.argmin(d))
        best = float(d[i])
        if 0 < i < samples - 1:
            best = min(best, closest_return(sol, rhs, ts[i - 1], ts[i + 1], p)[1])
        t_to_o = max(t_to_o, best)
    o_to_t = max(float(distances_mod_o3(pts, o).min()) for o in orbit[:: max(1, samples // 200)])
    speeds = np.array([np.linalg.norm(_horizontal(rhs.hinges(rhs(t, sol(t))).ravel(), b))
                       for t, b in zip(ts, orbit, strict=True)])
    arc = float(np.sum(0.5 * (speeds[1:] + speeds[:-1]) * np.diff(ts)))  # trapezoidal rule
    return TraceComparison(
        n, cfg.orientation, eqn, c, bool(tr.closed), str(tr.status.value), int(len(pts)),
        float(t_to_o), float(o_to_t), arc, float(tr.arc_length), pr.period,
        status=Status.SUCCESS if tr.closed and pr.period is not None else Status.FAILED,
        message="" if tr.closed else f"the trace did not close ({tr.status.value})",
        method="trace_curve (pseudo-arclength) vs DOP853 orbit, distances mod O(3)")

