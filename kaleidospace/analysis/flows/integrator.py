r"""The isoperimetric, torsion-preserving flows of Kaleidocycles: semi-discrete mKdV and
semi-discrete sine-Gordon (paper, sec:isoperimetric and sec:motion_kaleidocycle).

**The deformation** (def:deformation_curve):
:math:`\dot\gamma_n = (\varepsilon/\rho)(\cos w_n\, T_n + \sin w_n\, \widetilde N_n)` with
:math:`w` from

* ``'mkdv'`` (condition:kappa_psi2): :math:`w_n = -w_{n-1} - \kappa_n`; then
  (eq:sine-Gordon_kappa2) :math:`\dot\kappa_n = \alpha(\sin w_{n-1} - \sin w_n)`,
  :math:`\alpha = (1 + \cos\nu)/\rho`, and (def:deformation_frame1) the frame ODE, whose third
  column is :math:`\dot b_n = (\sin\nu/\rho)(-\sin w_n T_n + \cos w_n \widetilde N_n)`;
* ``'sine-gordon'`` (condition:kappa_psi1): :math:`w_n = w_{n-1} - \kappa_n`; then
  (eq:sine-Gordon_kappa) :math:`\dot\kappa_n = -\hat\alpha(\sin w_n + \sin w_{n-1})`,
  :math:`\hat\alpha = (1 - \cos\nu)/\rho`, and (def:deformation_frame)
  :math:`\dot b_n = (\sin\nu/\rho)(\sin w_n T_n - \cos w_n \widetilde N_n)`.

**The w system.** :math:`w_{n+N} = s\, w_n`; the periodic linear system for w, its closed form,
when it is singular and the gauge of a singular system live in
:mod:`~kaleidospace.analysis.flows.wsystem` (re-exported here: :func:`deformation_w`,
:func:`is_singular`, :class:`SingularDeformationError`, ...).

**State variables.** :func:`integrate_flow` evolves the hinges :math:`b_n` by the frame ODE
(prop1 / prop2, third column) together with the vertices :math:`\gamma_n` by
(def:deformation_curve); :math:`T, \widetilde N, \kappa, w` are recomputed from :math:`b` at every
right-hand-side evaluation (:class:`FlowField`, a lean path with the values of
:func:`flow_velocity`; Darboux tangent :math:`T_n \propto b_{n+1} \times b_n`, hinge
convention of :func:`~kaleidospace.analysis.frames.frame_from_hinges`; the flow is invariant
under :math:`b \to -b`). Nothing is re-imposed during the integration, so the drifts of the
invariants (unit hinges, torsion c, closure, segment lengths of the evolved curve, agreement of
the evolved curve with the Darboux curve of the evolved hinges, total curvature) measure the
integration error and the correctness of the frame ODE. ``project=True`` additionally
re-projects the hinges onto the fibre (Newton, c fixed) at every output time.

Integrator: :func:`scipy.integrate.solve_ivp` with ``DOP853`` (explicit Runge-Kutta of order 8,
Hairer-Norsett-Wanner), ``rtol``/``atol`` explicit (defaults 1e-11 / 1e-12); this module is the
package's one integrator of the flows (:class:`FlowField`, :func:`dense_trajectory`).

Examples
--------
>>> from kaleidospace.homotopy.extreme import extreme_value
>>> cfg = extreme_value(7, "anti", starts=2).configuration
>>> res = integrate_flow(cfg, "sine-gordon", t_final=0.5, n_samples=11)
>>> res.drift["torsion"] < 1e-9 and res.drift["closure"] < 1e-9
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from ...errors import InvalidInputError
from ...homotopy.projection import project
from ...moduli.configuration import Configuration
from ...moduli.equations import KaleidocycleEquations
from ...moduli.validation import (
    check_orientation,
    check_positive_float,
    check_positive_int,
    check_tolerance,
)
from ...numerics.hinges import dot_products, normalise_rows
from ...results import DETAIL, Result, Status
from ..frames import HingeFrameKernel, frame_angles, tangents
from .wsystem import (
    EQUATIONS,
    SOLVABILITY_TOL,
    DeformationW,
    SingularDeformationError,
    WSystem,
    check_equation,
    check_rho,
    deformation_w,
    is_singular,
    kappa_rate,
    w_system_matrix,
)

__all__ = [
    "EQUATIONS", "SOLVABILITY_TOL", "SingularDeformationError", "DeformationW", "FlowVelocity",
    "FlowResult", "FlowField", "check_equation", "default_equation", "is_singular",
    "w_system_matrix", "deformation_w", "kappa_rate", "flow_velocity", "flow_configuration",
    "check_rho", "integrate_flow", "dense_trajectory", "check_flow_tolerances", "RTOL_RANGE",
    "ATOL_RANGE", "MAX_SAMPLES", "WSystem",
]

#: accepted rtol of solve_ivp: below 100 machine epsilons solve_ivp silently raises it, above
#: 1e-3 the invariants drift without bound (rtol = 10 gives drifts of 1e48)
RTOL_RANGE = (100 * float(np.finfo(float).eps), 1e-3)
#: accepted atol (the hinges are unit vectors): > 0, at most 1e-3
ATOL_RANGE = (0.0, 1e-3)
#: most output times of one integration
MAX_SAMPLES = 1_000_000


def check_flow_tolerances(rtol: object, atol: object) -> tuple[float, float]:
    """``(rtol, atol)`` checked: finite, in :data:`RTOL_RANGE` and :data:`ATOL_RANGE`
    (NaN, zero, negative or huge tolerances make solve_ivp hang, drift or silently replace
    them).

    >>> check_flow_tolerances(1e-11, 1e-12)
    (1e-11, 1e-12)
    """
    return (check_tolerance(rtol, "rtol", RTOL_RANGE[1], RTOL_RANGE[0]),
            check_tolerance(atol, "atol", ATOL_RANGE[1]))


#: inside the integrator (trial stages leave the solvable set at O(h^k)) a looser bound is used;
#: the start is checked with SOLVABILITY_TOL and the drift is reported as ``solvability``
RHS_SOLVABILITY_TOL = 1e-4


def default_equation(orientation: str) -> str:
    """The paper's flow for an orientation: mKdV (oriented), sine-Gordon (anti-oriented)."""
    return "mkdv" if check_orientation(orientation) == "oriented" else "sine-gordon"


@dataclass
class FlowVelocity(Result):
    """Velocities of the flow at one state: ``curve`` (N, 3) = d gamma_n / dt
    (def:deformation_curve), ``hinges`` (N, 3) = d b_n / dt (prop1 / prop2), ``w``, ``kappa``,
    ``kappa_dot`` (eq:sine-Gordon_kappa2 / eq:sine-Gordon_kappa) and the w system info
    (``status`` that of the w system)."""

    curve: np.ndarray
    hinges: np.ndarray
    w: np.ndarray
    kappa: np.ndarray
    kappa_dot: np.ndarray
    system: DeformationW


def _velocity(b: np.ndarray, s: int, eqn: str, sin_nu: float, nu: float, rho: float,
              eps: float, singular: str, tol: float = SOLVABILITY_TOL) -> FlowVelocity:
    t = tangents(b, s)
    nrm = np.cross(b, t)
    kappa, _ = frame_angles(t, nrm, b, s)
    sol = deformation_w(kappa, s, eqn, singular=singular, solvability_tol=tol)
    cw, sw = np.cos(sol.w)[:, None], np.sin(sol.w)[:, None]
    vg = (eps / rho) * (cw * t + sw * nrm)
    if eqn == "mkdv":
        vb = (sin_nu / rho) * (-sw * t + cw * nrm)
    else:
        vb = (sin_nu / rho) * (sw * t - cw * nrm)
    return FlowVelocity(vg, vb, sol.w, kappa, kappa_rate(sol.w, s, eqn, nu, rho), sol,
                        status=sol.status, message=sol.message,
                        method=f"frame ODE ({eqn}; prop1 / prop2)")


def flow_configuration(configuration: object) -> tuple[Configuration, float]:
    """The configuration and its c (mean <b_n, b_{n+1}>, checked to agree to 1e-6): the start
    of a flow. Raises InvalidInputError for anything else."""
    if not isinstance(configuration, Configuration):
        raise InvalidInputError("the flow needs a Configuration")
    return configuration, configuration.torsion_cosine(1e-6)


def flow_velocity(configuration: Configuration, equation: str | None = None, rho: float = 1.0,
                  eps: float = 1.0, singular: str = "auto") -> FlowVelocity:
    """The flow's velocities at a configuration (constant torsion nu = arccos c)."""
    rho, eps = check_rho(rho), check_positive_float(eps, "eps")
    cfg, c = flow_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    nu = math.acos(max(-1.0, min(1.0, c)))
    return _velocity(cfg.hinges, cfg.sign, eqn, math.sin(nu), nu, rho, eps, singular)


# ---------------------------------------------------------------------------- the field
class FlowField:
    r"""Right-hand side of the flow on the state y = (b.ravel(), gamma.ravel()) of length 6N;
    counts its evaluations (``nfev``) for the result of the integration it serves.

    ``field(t, y)`` is the integrator's lean path. What is constant along the flow is fixed at
    construction: s, the equation, :math:`\nu`, the coefficients :math:`\varepsilon/\rho` and
    :math:`\pm\sin\nu/\rho`, the closed form of the w system and which case applies (regular,
    or singular with the gauge). Each evaluation computes :math:`T, \widetilde N, \kappa` by
    :class:`~kaleidospace.analysis.frames.HingeFrameKernel`, w by the closed form (or the
    gauge) and the two velocities by plain array arithmetic, into a new array; no result
    objects. The values are those of :meth:`velocity` (the reference path through
    :func:`deformation_w`, returning a :class:`FlowVelocity`) up to round-off, and so are the
    errors: :class:`~kaleidospace.errors.InvalidInputError` for a vanishing
    :math:`b_{n+1} \times b_n`; for a singular system under ``'raise'`` (``'auto'`` outside the
    oriented sine-Gordon case), under ``'flag'`` (NaN velocities), or with its solvability
    quantity above ``RHS_SOLVABILITY_TOL`` under ``'gauge'``, the evaluation goes through
    :func:`deformation_w` and raises (:class:`SingularDeformationError`) or flags as it does.
    One field serves one integration at a time (the kernel's buffers; not thread-safe).
    """

    def __init__(self, cfg: Configuration, c: float, eqn: str, rho: float, eps: float,
                 singular: str):
        self.n, self.s, self.eqn = cfg.n, cfg.sign, check_equation(eqn)
        self.c = float(c)
        self.nu = math.acos(max(-1.0, min(1.0, self.c)))
        self.sin_nu = math.sin(self.nu)
        self.rho, self.eps = check_rho(rho), check_positive_float(eps, "eps")
        self.singular = singular
        self.nfev = 0
        self._frame = HingeFrameKernel(self.n, self.s)
        self._w = WSystem(self.n, self.s, self.eqn, singular, RHS_SOLVABILITY_TOL)
        mkdv = self.eqn == "mkdv"
        # (def:deformation_curve) and (prop1 / prop2): the mKdV hinge velocity is the negative
        # of the sine-Gordon expression sin w T - cos w N
        self._curve_coef = self.eps / self.rho
        self._hinge_coef = (-1.0 if mkdv else 1.0) * (self.sin_nu / self.rho)
        # padded (3, N + 1) work arrays of the kernel's layout: w per component row, cos w,
        # sin w, two products (the padding column stays finite)
        self._w3, self._cos, self._sin, self._prod1, self._prod2 = np.zeros((5, 3, self.n + 1))

    def split(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = self.n
        return y[: 3 * n].reshape(n, 3), y[3 * n:].reshape(n, 3)

    def hinges(self, y: np.ndarray) -> np.ndarray:
        return self.split(y)[0]

    def velocity(self, b: np.ndarray) -> FlowVelocity:
        """The velocities at hinges b as a :class:`FlowVelocity` (the reference path)."""
        return _velocity(b, self.s, self.eqn, self.sin_nu, self.nu, self.rho, self.eps,
                         self.singular, RHS_SOLVABILITY_TOL)

    def __call__(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt = (d b / dt, d gamma / dt) at y (the lean path, see the class docstring)."""
        self.nfev += 1
        n = self.n
        tan, nrm, kappa = self._frame.frame(y[: 3 * n].reshape(n, 3))  # padded (3, N + 1)
        w3, cw, sw, a, b = self._w3, self._cos, self._sin, self._prod1, self._prod2
        w3[:, :n] = self._w.solve(kappa)
        np.cos(w3, out=cw)
        np.sin(w3, out=sw)
        out = np.empty(6 * n)
        rows = out.reshape(2, n, 3).transpose(0, 2, 1)  # (hinges, curve) x component x n
        np.multiply(sw, tan, out=a)  # hinges: +-(sin nu / rho) (sin w T - cos w N)
        np.multiply(cw, nrm, out=b)
        np.subtract(a, b, out=a)
        np.multiply(self._hinge_coef, a[:, :n], out=rows[0])
        np.multiply(cw, tan, out=a)  # curve: (eps / rho) (cos w T + sin w N)
        np.multiply(sw, nrm, out=b)
        np.add(a, b, out=a)
        np.multiply(self._curve_coef, a[:, :n], out=rows[1])
        return out

    def kappa(self, b: np.ndarray) -> np.ndarray:
        """The signed curvature angles kappa_0..kappa_{N-1} of hinges b."""
        return self._frame.frame(b)[2]

    @staticmethod
    def initial_state(cfg: Configuration, eps: float) -> np.ndarray:
        """y(0): the hinges and the vertices gamma_0..gamma_{N-1} of the Darboux curve."""
        return np.concatenate([cfg.hinges.ravel(), cfg.curve(eps)[:-1].ravel()])


def dense_trajectory(configuration: Configuration, equation: str, t_final: float,
                     rtol: float = 1e-11, atol: float = 1e-12, rho: float = 1.0,
                     singular: str = "auto") -> tuple[FlowField, object]:
    """(field, dense solution y(t) on [0, t_final]) of the flow from ``configuration``
    (segment length 1; ``solve_ivp`` DOP853 with dense output)."""
    rtol, atol = check_flow_tolerances(rtol, atol)
    t_final = check_positive_float(t_final, "t_final")
    rho = check_rho(rho)
    cfg, c = flow_configuration(configuration)
    rhs = FlowField(cfg, c, check_equation(equation), rho, 1.0, singular)
    sol = solve_ivp(rhs, (0.0, t_final), FlowField.initial_state(cfg, 1.0), method="DOP853",
                    rtol=rtol, atol=atol, dense_output=True)
    return rhs, sol.sol


# ---------------------------------------------------------------------------- results
@dataclass
class FlowResult(Result):
    """A trajectory of the flow and the drift of its invariants (``status`` success when the
    integrator reached ``t_final``; ``message`` its message).

    Attributes
    ----------
    times : (K,) output times; ``hinges`` (K, N, 3); ``curves`` (K, N, 3) the evolved vertices
        gamma_0..gamma_{N-1}; ``kappa`` (K, N) signed curvature angles.
    drift : dict name -> max over the output times of the deviation from the initial value:
        ``unit`` (| |b_n| - 1 |), ``torsion`` (|<b_n, b_{n+1}> - c|), ``closure``
        (|gamma_N - gamma_0| of the Darboux curve), ``segment_length`` (| |gamma_{n+1} -
        gamma_n| - eps | of the evolved curve), ``curve_vs_hinges`` (evolved curve minus the
        Darboux curve of the evolved hinges, translation removed), ``total_curvature``
        (|sum kappa - initial|, unwrapped in time), ``kappa_ode`` (|d kappa / dt by a
        fourth-order central difference of the dense output - the right side of
        eq:sine-Gordon_kappa2 / eq:sine-Gordon_kappa|), ``residual`` (max |eq:DH| at c fixed).
    invariants : names in ``drift`` that the flow must preserve (``total_curvature`` only when
        oriented: mKdV, or the gauged singular sine-Gordon flow; for an anti-oriented frame
        kappa is anti-periodic and sum kappa is not conserved).
        ``solvability`` (gauged singular systems only): the solvability quantity.
    period, period_shift, shift_time, return_distance, return_det : set (on a new result) by
        :func:`~kaleidospace.analysis.flows.orbits.flow_orbit`, None otherwise: the period
        (return mod O(3), no relabelling), the first cyclic relabelling n -> n + k (k != 0) the
        orbit returns to and its time, the distance mod O(3) between the last and the first
        state, and det Q of the O(3) element realising the return at the period (-1: a
        reflection, the loop closes modulo SO(3) after 2 periods).
    """

    n: int
    orientation: str
    equation: str
    c: float
    times: np.ndarray = field(metadata=DETAIL)
    hinges: np.ndarray = field(metadata=DETAIL)
    curves: np.ndarray = field(metadata=DETAIL)
    kappa: np.ndarray = field(metadata=DETAIL)
    drift: dict[str, float]
    invariants: tuple[str, ...]
    rtol: float
    atol: float
    rho: float
    eps: float
    projected: bool
    nfev: int
    gauge: str | None = None
    period: float | None = None
    period_shift: int | None = None
    shift_time: float | None = None
    return_distance: float | None = None
    return_det: float | None = None
    notes: list[str] = field(default_factory=list)

    derived = ("t_final", "samples", "max_drift")

    @property
    def t_final(self) -> float:
        return float(self.times[-1])

    @property
    def samples(self) -> int:
        return int(self.times.size)

    @property
    def max_drift(self) -> dict[str, float]:
        """The drift of the invariants only."""
        return {k: self.drift[k] for k in self.invariants}

    def configurations(self) -> list[Configuration]:
        return [Configuration(normalise_rows(b), self.orientation)
                for b in self.hinges]


def _project_fibre(b: np.ndarray, cfg: Configuration, c: float) -> np.ndarray:
    """The hinges b moved back onto the fibre at c (:func:`homotopy.projection.project`)."""
    eq = KaleidocycleEquations(cfg.n, cfg.orientation, c=c)
    return project(eq, eq.join(b), dense=False).hinges()


def _integrate(rhs: FlowField, y0: np.ndarray, times: np.ndarray, rtol: float, atol: float,
               project_to: tuple[Configuration, float] | None) -> tuple:
    """(states (K, 6N), dense pieces [(t0, t1, sol)], success, message)."""
    if project_to is None:
        sol = solve_ivp(rhs, (0.0, times[-1]), y0, method="DOP853", rtol=rtol, atol=atol,
                        t_eval=times, dense_output=True)
        return sol.y.T, [(0.0, times[-1], sol.sol)], bool(sol.success), str(sol.message)
    ys, dense, success, y = [y0], [], True, y0
    cfg, c = project_to
    for t0, t1 in zip(times[:-1], times[1:], strict=True):
        sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=rtol, atol=atol,
                        dense_output=True)
        success = success and bool(sol.success)
        dense.append((t0, t1, sol.sol))
        y = sol.y[:, -1].copy()
        y[: 3 * cfg.n] = _project_fibre(rhs.hinges(y), cfg, c).ravel()
        ys.append(y)
    return np.array(ys), dense, success, "projected at every output time"


def integrate_flow(configuration: Configuration, equation: str | None = None,
                   t_final: float = 1.0, n_samples: int = 101, rtol: float = 1e-11,
                   atol: float = 1e-12, rho: float = 1.0, eps: float = 1.0,
                   project: bool = False, singular: str = "auto",
                   kappa_checks: int = 5) -> FlowResult:
    r"""Integrate the flow from a Kaleidocycle over [0, t_final] and measure the invariants.

    Parameters
    ----------
    configuration : Configuration
        Start; its c (mean <b_n, b_{n+1}>) fixes nu. Any constant-torsion closed curve moves.
    equation : {'mkdv', 'sine-gordon'} or None
        None: :func:`default_equation` (mKdV oriented, sine-Gordon anti-oriented).
    t_final, n_samples : time span and number of equally spaced output times (incl. 0).
    rtol, atol : tolerances of ``solve_ivp(method='DOP853')``.
    rho, eps : the constant rho of def:deformation_curve and the segment length.
    project : re-project the hinges onto the fibre (c fixed) at each output time.
    singular : treatment of a singular w system (:func:`deformation_w`).
    kappa_checks : number of times at which d kappa / dt is compared with its ODE.

    Returns
    -------
    FlowResult
    """
    rtol, atol = check_flow_tolerances(rtol, atol)
    t_final = check_positive_float(t_final, "t_final")
    n_samples = check_positive_int(n_samples, "n_samples", 2, MAX_SAMPLES)
    kappa_checks = check_positive_int(kappa_checks, "kappa_checks", 0)
    rho, eps = check_rho(rho), check_positive_float(eps, "eps")
    cfg, c = flow_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    rhs = FlowField(cfg, c, eqn, rho, eps, singular)
    # strict check at the start: raises on a singular (or singular unsolvable) system
    gauge = flow_velocity(cfg, eqn, rho, eps, singular).system.gauge
    times = np.linspace(0.0, t_final, n_samples)
    ys, dense, success, message = _integrate(rhs, FlowField.initial_state(cfg, eps), times,
                                             rtol, atol, (cfg, c) if project else None)
    n = cfg.n
    hinges = ys[:, : 3 * n].reshape(-1, n, 3)
    curves = ys[:, 3 * n:].reshape(-1, n, 3)
    kappa = np.array([rhs.kappa(b) for b in hinges])
    drift = _drifts(cfg, c, hinges, curves, kappa, eps)
    drift["kappa_ode"] = _kappa_ode_error(rhs, dense, t_final, kappa_checks)
    invariants = ["unit", "torsion", "closure", "segment_length", "curve_vs_hinges",
                  "kappa_ode", "residual"]
    if cfg.sign == 1:
        # sum_n d kappa_n / dt = alpha (s - 1) sin w_{N-1} (mKdV), or -alpha^ (2 sum sin w_n
        # + (s - 1) sin w_{N-1}) (sine-Gordon): zero when oriented (and gauged, for sG)
        invariants.append("total_curvature")
    if gauge is not None:
        drift["solvability"] = float(max(abs(deformation_w(k, cfg.sign, eqn, singular="flag")
                                             .solvability) for k in kappa))
        invariants.append("solvability")
    notes = []
    if np.abs(kappa).max() > math.pi - 0.05:
        notes.append("some |kappa_n| came within 0.05 of pi: the branch cut of kappa can reverse "
                     "the direction of the flow there")
    return FlowResult(n, cfg.orientation, eqn, c, times, hinges, curves, kappa, drift,
                      tuple(invariants), rtol, atol, rho, eps, project, rhs.nfev, gauge,
                      notes=notes, status=Status.SUCCESS if success else Status.FAILED,
                      message=message, method="solve_ivp DOP853")


def _drifts(cfg: Configuration, c: float, hinges: np.ndarray, curves: np.ndarray,
            kappa: np.ndarray, eps: float) -> dict[str, float]:
    s = cfg.sign
    unit = np.abs(np.linalg.norm(hinges, axis=2) - 1.0).max()
    torsion = max(float(np.abs(dot_products(b, s) - c).max()) for b in hinges)
    # unit Darboux tangents T_n ~ b_{n+1} x b_n of the evolved hinges (unnormalised hinges:
    # the drift of |b_n| is measured separately)
    tan = np.array([tangents(b, s) for b in hinges])
    closure = eps * np.linalg.norm(tan.sum(axis=1), axis=1).max()
    seg = np.linalg.norm(np.roll(curves, -1, axis=1) - curves, axis=2)
    segment = np.abs(seg - eps).max()
    darboux = np.concatenate([np.zeros_like(tan[:, :1]), eps * np.cumsum(tan, axis=1)[:, :-1]],
                             axis=1)
    vs = np.abs(curves - curves[:, :1] - darboux).max()
    total = np.unwrap(kappa, axis=0).sum(axis=1)
    eq = KaleidocycleEquations(cfg.n, cfg.orientation, c=c)
    resid = max(float(np.abs(eq.residual(b.ravel())).max()) for b in hinges)
    return {"unit": float(unit), "torsion": float(torsion), "closure": float(closure),
            "segment_length": float(segment), "curve_vs_hinges": float(vs),
            "total_curvature": float(np.abs(total - total[0]).max()), "residual": resid}


def _kappa_ode_error(rhs: FlowField, dense: list, t_final: float, checks: int) -> float:
    """max |kappa'(t) by a 4th-order central difference of the dense output - ODE right side|."""
    if checks <= 0:
        return float("nan")
    h = min(1e-3, t_final / 20)
    err = 0.0
    for t in np.linspace(2 * h, t_final - 2 * h, checks):
        # one dense-output piece must cover the whole stencil (projection breaks continuity)
        pieces = [d[2] for d in dense if d[0] <= t - 2 * h and t + 2 * h <= d[1]]
        if not pieces:
            continue
        f = pieces[0]
        ks = [rhs.kappa(rhs.hinges(f(t + j * h))) for j in (-2, -1, 1, 2)]
        ks = np.unwrap(np.array(ks), axis=0)
        fd = (ks[0] - 8 * ks[1] + 8 * ks[2] - ks[3]) / (12 * h)
        err = max(err, float(np.abs(fd - rhs.velocity(rhs.hinges(f(t))).kappa_dot).max()))
    return err
