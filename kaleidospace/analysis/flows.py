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

**Periodicity.** For a closed curve, :math:`w_{n+N} = s\, w_n` (sec:motion_kaleidocycle) and, as
:mod:`~kaleidospace.analysis.frames` shows, :math:`\kappa_{n+N} = s\,\kappa_n`. The N equations
n = 1..N form the linear system solved by :func:`deformation_w` in closed form (O(N)):

* mKdV: :math:`w_n = (-1)^n w_0 + p_n` and :math:`(s - (-1)^N) w_0 = p_N`: **regular iff**
  :math:`s \ne (-1)^N` (oriented with odd N — the paper's case — or anti-oriented with even N);
  **singular** for oriented even N and anti-oriented odd N;
* sine-Gordon: :math:`w_n = w_0 - K_n`, :math:`K_n = \sum_{k=1}^n \kappa_k`, and
  :math:`(1 - s) w_0 = K_N`: **regular iff anti-oriented** (any N), singular when oriented.

A singular system has a solution only if the solvability quantity (:math:`p_N`, resp.
:math:`K_N = \sum\kappa`) vanishes modulo :math:`2\pi` (only :math:`\cos w, \sin w` enter the
velocity), and then :math:`w_0` is free. With ``singular='gauge'`` the free :math:`w_0` is fixed
so that the flow keeps the system solvable: :math:`\sum_n \sin w_n = 0` for sine-Gordon (the
prescription of the paper's conjecture, item 3, for the oriented extreme Kaleidocycle, where
:math:`\sum\kappa = 0`) and :math:`\sum_n (-1)^n \sin w_n = 0` for mKdV; of the two roots
:math:`w_0` and :math:`w_0 + \pi` (opposite directions of time) the one given by ``atan2`` is
used. Otherwise a singular system raises :class:`SingularDeformationError` (``'raise'``), or is
returned flagged with ``w = nan`` (``'flag'``). ``'auto'`` (default) is ``'gauge'`` for the
oriented sine-Gordon case and ``'raise'`` otherwise.

**State variables.** :func:`integrate_flow` evolves the hinges :math:`b_n` by the frame ODE
(prop1 / prop2, third column) together with the vertices :math:`\gamma_n` by
(def:deformation_curve); :math:`T, \widetilde N, \kappa, w` are recomputed from :math:`b` at every
right-hand-side evaluation (Darboux tangent :math:`T_n \propto b_{n+1} \times b_n`, hinge
convention of :func:`~kaleidospace.analysis.frames.frame_from_hinges`; the flow is invariant
under :math:`b \to -b`). Nothing is re-imposed during the integration, so the drifts of the
invariants (unit hinges, torsion c, closure, segment lengths of the evolved curve, agreement of
the evolved curve with the Darboux curve of the evolved hinges, total curvature) measure the
integration error and the correctness of the frame ODE. ``project=True`` additionally
re-projects the hinges onto the fibre (Newton, c fixed) at every output time.

Integrator: :func:`scipy.integrate.solve_ivp` with ``DOP853`` (explicit Runge-Kutta of order 8,
Hairer-Norsett-Wanner), ``rtol``/``atol`` explicit (defaults 1e-11 / 1e-12).

Examples
--------
>>> from kaleidospace.homotopy.extreme import extreme_configuration
>>> cfg = extreme_configuration(7, "anti").configuration
>>> res = integrate_flow(cfg, "sine-gordon", t_final=0.5, n_samples=11)
>>> res.drift["torsion"] < 1e-9 and res.drift["closure"] < 1e-9
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.optimize as opt
from scipy.integrate import solve_ivp

from ..errors import InvalidInputError
from ..homotopy.newton import newton
from ..moduli.configuration import Configuration
from ..moduli.equations import KaleidocycleEquations
from ..moduli.gauge import orbit_directions
from ..moduli.validation import check_orientation, orientation_sign
from .frames import frame_angles, tangents

__all__ = [
    "EQUATIONS", "SingularDeformationError", "DeformationW", "FlowVelocity", "FlowResult",
    "PeriodResult", "OrbitComparison", "FibreTangentComparison", "check_equation",
    "default_equation", "is_singular", "w_system_matrix", "deformation_w", "kappa_rate",
    "flow_velocity", "integrate_flow", "orbit_period", "flow_orbit", "compare_flows",
    "fibre_tangent_comparison", "shifted_hinges", "aligned_distance", "OrbitDistance",
    "distance_to_orbit", "TraceComparison", "orbit_vs_trace",
]

EQUATIONS = ("mkdv", "sine-gordon")
_ALIASES = {"mkdv": "mkdv", "m-kdv": "mkdv", "sine-gordon": "sine-gordon", "sg": "sine-gordon",
            "sine_gordon": "sine-gordon", "sinegordon": "sine-gordon"}
#: a singular system is solvable when its solvability quantity is below this (mod 2 pi)
SOLVABILITY_TOL = 1e-8
#: inside the integrator (trial stages leave the solvable set at O(h^k)) a looser bound is used;
#: the start is checked with SOLVABILITY_TOL and the drift is reported as ``solvability``
RHS_SOLVABILITY_TOL = 1e-4


class SingularDeformationError(InvalidInputError):
    """The periodic linear system for w is singular (or singular and unsolvable)."""


def check_equation(equation: object) -> str:
    """'mkdv' or 'sine-gordon' (aliases: 'sg', 'sine_gordon', ...); raise otherwise."""
    if isinstance(equation, str) and equation.lower() in _ALIASES:
        return _ALIASES[equation.lower()]
    raise InvalidInputError(f"equation must be 'mkdv' or 'sine-gordon', got {equation!r}")


def default_equation(orientation: str) -> str:
    """The paper's flow for an orientation: mKdV (oriented), sine-Gordon (anti-oriented)."""
    return "mkdv" if check_orientation(orientation) == "oriented" else "sine-gordon"


def is_singular(n: int, orientation: str | int, equation: str) -> bool:
    """True when the periodic system for w is singular (see the module docstring)."""
    s = orientation_sign(check_orientation(orientation))
    if check_equation(equation) == "mkdv":
        return s == (-1) ** n
    return s == 1


def w_system_matrix(n: int, orientation: str | int, equation: str) -> np.ndarray:
    r"""The N x N matrix A of the periodic system A w = -(kappa_1, ..., kappa_N) for
    :math:`w_0..w_{N-1}`: row n-1 is condition:kappa_psi2 (:math:`w_n + w_{n-1}`) or
    condition:kappa_psi1 (:math:`w_n - w_{n-1}`), n = 1..N, with :math:`w_N = s\, w_0`.
    :math:`\det A = \pm(s - (-1)^N)` (mKdV) or :math:`\pm(s - 1)` (sine-Gordon)."""
    s = orientation_sign(check_orientation(orientation))
    sgn = 1.0 if check_equation(equation) == "mkdv" else -1.0
    a = np.zeros((n, n))
    for k in range(1, n + 1):
        a[k - 1, k % n] += s if k == n else 1.0
        a[k - 1, k - 1] += sgn
    return a


@dataclass(frozen=True)
class DeformationW:
    """Solution w_0..w_{N-1} of the periodic system (see the module docstring).

    ``singular``: the system is singular; ``gauge``: how the free w_0 was fixed (None when
    regular); ``solvability``: the solvability quantity reduced mod 2 pi (0 when regular);
    ``residual``: max violation of the N equations (mod 2 pi at the wrap for singular systems).
    """

    w: np.ndarray
    equation: str
    sign: int
    singular: bool
    gauge: str | None
    solvability: float
    residual: float

    def to_dict(self) -> dict:
        return {"w": self.w.tolist(), "equation": self.equation, "sign": self.sign,
                "singular": self.singular, "gauge": self.gauge,
                "solvability": self.solvability, "residual": self.residual}


def _wrap(x: float) -> float:
    return float((x + math.pi) % (2 * math.pi) - math.pi)


def _w_residual(w: np.ndarray, kappa: np.ndarray, s: int, mkdv: bool, modulo: bool) -> float:
    w_prev = np.concatenate([[s * w[-1]], w[:-1]])  # w_{n-1}, n = 0..N-1 (w_{-1} = s w_{N-1})
    r = w + w_prev + kappa if mkdv else w - w_prev + kappa
    # row n = 0 is the wrap equation n = N multiplied by s (kappa_N = s kappa_0, w_N = s w_0)
    if modulo:
        r = np.angle(np.exp(1j * r))
    return float(np.abs(r).max())


def deformation_w(kappa: np.ndarray, orientation: str | int, equation: str,
                  singular: str = "auto", solvability_tol: float = SOLVABILITY_TOL
                  ) -> DeformationW:
    r"""Solve condition:kappa_psi2 / condition:kappa_psi1 with :math:`w_{n+N} = s\, w_n`.

    Parameters
    ----------
    kappa : (N,) signed curvature angles :math:`\kappa_0..\kappa_{N-1}` (``Frame``), with
        :math:`\kappa_N = s\kappa_0`.
    orientation : {'oriented', 'anti'}
    equation : {'mkdv', 'sine-gordon'}
    singular : {'auto', 'raise', 'flag', 'gauge'}
        Treatment of a singular system (module docstring).
    solvability_tol : float
        A singular system is solvable when its solvability quantity is below this mod 2 pi.

    Raises
    ------
    SingularDeformationError
        Singular with ``singular='raise'`` (or ``'auto'`` outside the oriented sine-Gordon
        case), or singular and unsolvable with ``'gauge'``.
    """
    s = orientation_sign(check_orientation(orientation))
    eqn = check_equation(equation)
    if singular not in ("auto", "raise", "flag", "gauge"):
        raise InvalidInputError(f"singular must be auto, raise, flag or gauge, got {singular!r}")
    kappa = np.asarray(kappa, dtype=float)
    n = kappa.size
    mkdv = eqn == "mkdv"
    kap = np.concatenate([kappa[1:], [s * kappa[0]]])  # kappa_1 .. kappa_N
    idx = np.arange(1, n + 1)
    if mkdv:  # p_n = (-1)^n sum_{k<=n} (-1)^(k+1) kappa_k
        p = (-1.0) ** idx * np.cumsum((-1.0) ** (idx + 1) * kap)
        den = s - (-1) ** n
        base = lambda w0: np.concatenate([[w0], (-1.0) ** idx[:-1] * w0 + p[:-1]])  # noqa: E731
    else:  # K_n = sum_{k<=n} kappa_k
        p = -np.cumsum(kap)
        den = s - 1
        base = lambda w0: np.concatenate([[w0], w0 + p[:-1]])  # noqa: E731
    if den != 0:
        w = base(p[-1] / den)
        return DeformationW(w, eqn, s, False, None, 0.0, _w_residual(w, kappa, s, mkdv, False))
    mode = singular
    if mode == "auto":
        mode = "gauge" if (not mkdv and s == 1) else "raise"
    solv = abs(_wrap(p[-1]))
    what = ("mKdV with " + ("oriented even" if s == 1 else "anti-oriented odd") + f" N = {n}"
            if mkdv else f"sine-Gordon with oriented N = {n}")
    if mode == "raise":
        raise SingularDeformationError(
            f"the periodic system for w is singular ({what}); solvability quantity "
            f"{solv:.3g} (mod 2 pi); pass singular='gauge' or 'flag'")
    if mode == "flag":
        return DeformationW(np.full(n, np.nan), eqn, s, True, None, solv, float("nan"))
    if solv > solvability_tol:
        raise SingularDeformationError(
            f"the periodic system for w is singular ({what}) and has no solution: the "
            f"solvability quantity is {solv:.3g} (mod 2 pi), not 0")
    q = base(0.0)
    if mkdv:  # sum (-1)^n sin w_n = sum sin(w0 + (-1)^n q_n) = 0
        qq = (-1.0) ** np.arange(n) * q
        w0 = math.atan2(-np.sin(qq).sum(), np.cos(qq).sum())
        gauge = "sum (-1)^n sin w_n = 0"
    else:  # sum sin(w0 + q_n) = 0
        w0 = math.atan2(-np.sin(q).sum(), np.cos(q).sum())
        gauge = "sum sin w_n = 0"
    w = base(w0)
    return DeformationW(w, eqn, s, True, gauge, solv, _w_residual(w, kappa, s, mkdv, True))


def kappa_rate(w: np.ndarray, orientation: str | int, equation: str, nu: float,
               rho: float = 1.0) -> np.ndarray:
    r""":math:`\dot\kappa_n`, n = 0..N-1, from (eq:sine-Gordon_kappa2) (mKdV) or
    (eq:sine-Gordon_kappa) (sine-Gordon), with :math:`w_{-1} = s\, w_{N-1}`."""
    s = orientation_sign(check_orientation(orientation))
    w = np.asarray(w, dtype=float)
    w_prev = np.concatenate([[s * w[-1]], w[:-1]])
    if check_equation(equation) == "mkdv":
        return (1.0 + math.cos(nu)) / rho * (np.sin(w_prev) - np.sin(w))
    return -(1.0 - math.cos(nu)) / rho * (np.sin(w) + np.sin(w_prev))


@dataclass(frozen=True)
class FlowVelocity:
    """Velocities of the flow at one state: ``curve`` (N, 3) = d gamma_n / dt
    (def:deformation_curve), ``hinges`` (N, 3) = d b_n / dt (prop1 / prop2), ``w``, ``kappa``,
    ``kappa_dot`` (eq:sine-Gordon_kappa2 / eq:sine-Gordon_kappa) and the w system info."""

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
    return FlowVelocity(vg, vb, sol.w, kappa, kappa_rate(sol.w, s, eqn, nu, rho), sol)


def flow_velocity(configuration: Configuration, equation: str | None = None, rho: float = 1.0,
                  eps: float = 1.0, singular: str = "auto") -> FlowVelocity:
    """The flow's velocities at a configuration (constant torsion nu = arccos c)."""
    cfg = _check_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    nu = cfg.torsion_angle
    return _velocity(cfg.hinges, cfg.sign, eqn, math.sin(nu), nu, rho, eps, singular)


def _check_configuration(configuration: object) -> Configuration:
    if not isinstance(configuration, Configuration):
        raise InvalidInputError("the flow needs a Configuration")
    configuration.torsion_cosine(1e-6)
    return configuration


# ---------------------------------------------------------------------------- alignment
def shifted_hinges(b: np.ndarray, sign: int, k: int, reverse: bool = False) -> np.ndarray:
    r""":math:`b'_n = b_{n+k}` (or :math:`b_{k-n}` when ``reverse``) with
    :math:`b_{n+N} = s\, b_n`: the cyclic relabelling, again a Kaleidocycle of the same c."""
    b = np.asarray(b, dtype=float)
    n = b.shape[0]
    idx = (k - np.arange(n)) if reverse else (np.arange(n) + k)
    wraps = np.floor_divide(idx, n)
    return (float(sign) ** wraps)[:, None] * b[idx % n]


def _procrustes(a: np.ndarray, b: np.ndarray) -> tuple[float, np.ndarray]:
    """(||a Q^T - b||_F, Q) minimised over Q in O(3), computed from the residual itself."""
    u, _, vt = np.linalg.svd(b.T @ a)
    q = u @ vt
    return float(np.linalg.norm(a @ q.T - b)), q


def aligned_distance(a: np.ndarray, b: np.ndarray) -> float:
    """min over Q in O(3) of ||a Q^T - b||_F, accurate to round-off (explicit residual)."""
    return _procrustes(np.asarray(a, float), np.asarray(b, float))[0]


# ---------------------------------------------------------------------------- results
@dataclass
class FlowResult:
    """A trajectory of the flow and the drift of its invariants.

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
    period, period_shift, shift_time, return_distance : filled by :func:`flow_orbit`: the
        period (return mod O(3), no relabelling), the first cyclic relabelling n -> n + k
        (k != 0) the orbit returns to and its time, and the distance mod O(3) between the last
        and the first state; ``return_det`` is det Q of the O(3) element realising the return
        at the period (-1: a reflection, the loop closes modulo SO(3) after 2 periods).
    """

    n: int
    orientation: str
    equation: str
    c: float
    times: np.ndarray
    hinges: np.ndarray
    curves: np.ndarray
    kappa: np.ndarray
    drift: dict[str, float]
    invariants: tuple[str, ...]
    method: str
    rtol: float
    atol: float
    rho: float
    eps: float
    projected: bool
    nfev: int
    success: bool
    message: str
    gauge: str | None = None
    period: float | None = None
    period_shift: int | None = None
    shift_time: float | None = None
    return_distance: float | None = None
    return_det: float | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def max_drift(self) -> dict[str, float]:
        """The drift of the invariants only."""
        return {k: self.drift[k] for k in self.invariants}

    def configurations(self) -> list[Configuration]:
        return [Configuration(b / np.linalg.norm(b, axis=1)[:, None], self.orientation)
                for b in self.hinges]

    def to_dict(self, arrays: bool = False) -> dict:
        out = {"n": self.n, "orientation": self.orientation, "equation": self.equation,
               "c": self.c, "t_final": float(self.times[-1]), "samples": int(self.times.size),
               "drift": dict(self.drift), "max_drift": self.max_drift,
               "invariants": list(self.invariants), "method": self.method, "rtol": self.rtol,
               "atol": self.atol, "rho": self.rho, "eps": self.eps, "projected": self.projected,
               "nfev": self.nfev, "success": self.success, "message": self.message,
               "gauge": self.gauge, "period": self.period, "period_shift": self.period_shift,
               "shift_time": self.shift_time, "return_distance": self.return_distance,
               "return_det": self.return_det, "notes": list(self.notes)}
        if arrays:
            out.update(times=self.times.tolist(), hinges=self.hinges.tolist(),
                       curves=self.curves.tolist(), kappa=self.kappa.tolist())
        return out


class _Flow:
    """Right-hand side on the state y = (b.ravel(), gamma.ravel()) of length 6N."""

    def __init__(self, cfg: Configuration, eqn: str, rho: float, eps: float, singular: str):
        self.n, self.s, self.eqn = cfg.n, cfg.sign, eqn
        self.c = float(np.mean(cfg.dot_products))
        self.nu = math.acos(max(-1.0, min(1.0, self.c)))
        self.sin_nu = math.sin(self.nu)
        self.rho, self.eps, self.singular = rho, eps, singular
        self.nfev = 0
        self.max_solvability = 0.0

    def split(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = self.n
        return y[: 3 * n].reshape(n, 3), y[3 * n:].reshape(n, 3)

    def velocity(self, b: np.ndarray) -> FlowVelocity:
        v = _velocity(b, self.s, self.eqn, self.sin_nu, self.nu, self.rho, self.eps,
                      self.singular, RHS_SOLVABILITY_TOL)
        self.max_solvability = max(self.max_solvability, v.system.solvability)
        return v

    def __call__(self, t: float, y: np.ndarray) -> np.ndarray:
        self.nfev += 1
        v = self.velocity(self.split(y)[0])
        return np.concatenate([v.hinges.ravel(), v.curve.ravel()])

    def kappa(self, b: np.ndarray) -> np.ndarray:
        t = tangents(b, self.s)
        return frame_angles(t, np.cross(b, t), b, self.s)[0]


def _initial_state(cfg: Configuration, eps: float) -> np.ndarray:
    gamma = cfg.curve(eps)[:-1]
    return np.concatenate([cfg.hinges.ravel(), gamma.ravel()])


def _project_fibre(b: np.ndarray, cfg: Configuration, c: float) -> np.ndarray:
    eq = KaleidocycleEquations(cfg.n, cfg.orientation, c=c)
    r = newton(eq.residual, eq.jacobian, eq.join(b), row_sites=eq.row_sites,
               col_sites=eq.column_sites)
    return eq.split(r.x)[0]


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
    cfg = _check_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    if not (t_final > 0 and math.isfinite(t_final)):
        raise InvalidInputError(f"t_final must be a positive number, got {t_final!r}")
    if n_samples < 2:
        raise InvalidInputError(f"n_samples must be >= 2, got {n_samples}")
    rhs = _Flow(cfg, eqn, rho, eps, singular)
    # strict check at the start: raises on a singular (or singular unsolvable) system
    gauge = flow_velocity(cfg, eqn, rho, eps, singular).system.gauge
    times = np.linspace(0.0, t_final, n_samples)
    y0 = _initial_state(cfg, eps)
    notes: list[str] = []
    if not project:
        sol = solve_ivp(rhs, (0.0, t_final), y0, method="DOP853", rtol=rtol, atol=atol,
                        t_eval=times, dense_output=True)
        ys, success, message = sol.y.T, bool(sol.success), str(sol.message)
        dense = [(0.0, t_final, sol.sol)]
    else:
        ys, dense, success, message = [y0], [], True, "projected at every output time"
        y = y0
        for t0, t1 in zip(times[:-1], times[1:], strict=True):
            sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=rtol, atol=atol,
                            dense_output=True)
            success = success and bool(sol.success)
            dense.append((t0, t1, sol.sol))
            y = sol.y[:, -1].copy()
            b, g = rhs.split(y)
            y[: 3 * cfg.n] = _project_fibre(b, cfg, rhs.c).ravel()
            ys.append(y)
        ys = np.array(ys)
    n = cfg.n
    hinges = ys[:, : 3 * n].reshape(-1, n, 3)
    curves = ys[:, 3 * n:].reshape(-1, n, 3)
    kappa = np.array([rhs.kappa(b) for b in hinges])
    drift = _drifts(rhs, cfg, hinges, curves, kappa, eps)
    drift["kappa_ode"] = _kappa_ode_error(rhs, dense, t_final, kappa_checks)
    if gauge is not None:
        drift["solvability"] = float(max(abs(deformation_w(k, cfg.sign, eqn, singular="flag")
                                             .solvability) for k in kappa))
    invariants = ["unit", "torsion", "closure", "segment_length", "curve_vs_hinges",
                  "kappa_ode", "residual"]
    if cfg.sign == 1:
        # sum_n d kappa_n / dt = alpha (s - 1) sin w_{N-1} (mKdV), or -alpha^ (2 sum sin w_n
        # + (s - 1) sin w_{N-1}) (sine-Gordon): zero when oriented (and gauged, for sG)
        invariants.append("total_curvature")
    if gauge is not None:
        invariants.append("solvability")
    if np.abs(kappa).max() > math.pi - 0.05:
        notes.append("some |kappa_n| came within 0.05 of pi: the branch cut of kappa can reverse "
                     "the direction of the flow there")
    return FlowResult(n, cfg.orientation, eqn, rhs.c, times, hinges, curves, kappa, drift,
                      tuple(invariants), "solve_ivp DOP853", rtol, atol, rho, eps, project,
                      rhs.nfev, success, message, gauge, notes=notes)


def _drifts(rhs: _Flow, cfg: Configuration, hinges: np.ndarray, curves: np.ndarray,
            kappa: np.ndarray, eps: float) -> dict[str, float]:
    s, c = cfg.sign, rhs.c
    nxt = np.roll(hinges, -1, axis=1)
    nxt[:, -1] = s * hinges[:, 0]
    unit = np.abs(np.linalg.norm(hinges, axis=2) - 1.0).max()
    torsion = np.abs(np.einsum("kij,kij->ki", hinges, nxt) - c).max()
    cr = np.cross(nxt, hinges)
    tan = cr / np.linalg.norm(cr, axis=2)[..., None]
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


def _kappa_ode_error(rhs: _Flow, dense: list, t_final: float, checks: int) -> float:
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
        ks = [rhs.kappa(rhs.split(f(t + j * h))[0]) for j in (-2, -1, 1, 2)]
        ks = np.unwrap(np.array(ks), axis=0)
        fd = (ks[0] - 8 * ks[1] + 8 * ks[2] - ks[3]) / (12 * h)
        b = rhs.split(f(t))[0]
        err = max(err, float(np.abs(fd - rhs.velocity(b).kappa_dot).max()))
    return err


# ---------------------------------------------------------------------------- period
@dataclass
class PeriodResult:
    """Return times of the orbit to its start modulo O(3).

    ``period``: the least t > 0 with b(t) = Q b(0) (Q in O(3)), or None if not found before
    ``t_max``; ``return_distance``: min_Q ||b(period) Q^T - b(0)||_F there. ``first_return``,
    ``first_shift``, ``first_reversed``, ``first_distance``: the least t > 0 at which b(t)
    equals Q b'(0) for a relabelling b'_n = b_{n+k} (or b_{k-n} when reversed) of the start;
    ``shift_returns``: all returns found, as (t, k, reversed, distance); ``return_det``:
    det Q of the O(3) element at the period (+1: a rotation, -1: a reflection, so that the
    orbit closes modulo SO(3) only after twice the period).
    """

    n: int
    orientation: str
    equation: str
    c: float
    period: float | None
    return_distance: float | None
    first_return: float | None
    first_shift: int | None
    first_reversed: bool | None
    first_distance: float | None
    shift_returns: list[tuple[float, int, bool, float]]
    t_max: float
    method: str
    rtol: float
    atol: float
    return_tol: float
    return_det: float | None = None

    @property
    def returns(self) -> bool:
        return self.period is not None

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def _return_candidates(sol, ts: np.ndarray, targets: list, n: int) -> list:
    """Grid local minima of the distance to each target."""
    bs = [sol(t)[: 3 * n].reshape(n, 3) for t in ts]
    out = []
    for (k, rev, tb) in targets:
        d = np.array([aligned_distance(b, tb) for b in bs])
        for i in range(1, len(ts) - 1):
            if d[i] <= d[i - 1] and d[i] <= d[i + 1]:
                out.append((ts[i - 1], ts[i + 1], k, rev, tb, d[i]))
    return out


def _refine_return(sol, rhs: _Flow, lo: float, hi: float, target: np.ndarray
                   ) -> tuple[float, float, float]:
    """Minimise the aligned distance on [lo, hi] via the root of its time derivative.

    Returns (t, distance, det Q) with Q the optimal element of O(3) at t."""
    n = rhs.n

    def deriv(t: float) -> float:
        y = sol(t)
        b = y[: 3 * n].reshape(n, 3)
        _, q = _procrustes(b, target)
        vb = rhs(t, y)[: 3 * n].reshape(n, 3)
        return float(np.sum((b @ q.T - target) * (vb @ q.T)))

    dlo, dhi = deriv(lo), deriv(hi)
    if dlo < 0 < dhi:
        t = opt.brentq(deriv, lo, hi, xtol=1e-14, rtol=4 * np.finfo(float).eps, maxiter=200)
    else:
        r = opt.minimize_scalar(lambda t: aligned_distance(sol(t)[: 3 * n].reshape(n, 3),
                                                           target),
                                bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
        t = float(r.x)
    d, q = _procrustes(sol(t)[: 3 * n].reshape(n, 3), target)
    return float(t), d, float(np.sign(np.linalg.det(q)))


def orbit_period(configuration: Configuration, equation: str | None = None,
                 t_max: float | None = None, shifts: bool = True, reversals: bool = True,
                 rtol: float = 1e-11, atol: float = 1e-12, rho: float = 1.0,
                 return_tol: float = 1e-6, grid_step: float | None = None,
                 singular: str = "auto") -> PeriodResult:
    r"""Least return time of the flow's orbit to its start modulo O(3) (and modulo the
    relabellings :math:`n \to n + k`, :math:`n \to k - n`).

    The trajectory is integrated once with dense output up to ``t_max`` (default
    :math:`40\pi\rho`), the O(3)-invariant distance (:meth:`Configuration.distance`, here computed
    from the explicit Procrustes residual to keep round-off at 1e-15) to each relabelled start is
    sampled on a grid, and every grid-local minimum is refined by a root find (``brentq``) of the
    distance's time derivative. A return is accepted when the refined distance is below
    ``return_tol``. The integration stops early once the period (shift 0) is found.
    """
    cfg = _check_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    flow_velocity(cfg, eqn, rho, 1.0, singular)  # strict solvability check at the start
    rhs = _Flow(cfg, eqn, rho, 1.0, singular)
    n, s = cfg.n, cfg.sign
    b0 = cfg.hinges
    speed = float(np.linalg.norm(rhs.velocity(b0).hinges))
    if t_max is None:
        t_max = 40 * math.pi * rho
    step = grid_step if grid_step is not None else 0.04 / max(speed, 1e-3)
    targets = [(0, False, b0)]
    if shifts:
        targets += [(k, False, shifted_hinges(b0, s, k)) for k in range(1, n)]
    if reversals:
        targets += [(k, True, shifted_hinges(b0, s, k, reverse=True)) for k in range(n)]
    y = _initial_state(cfg, 1.0)
    t0, chunk = 0.0, min(t_max, 20 * step * 25)
    found: list[tuple[float, int, bool, float]] = []
    period = pdist = pdet = None
    while t0 < t_max and period is None:
        t1 = min(t_max, t0 + chunk)
        sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=rtol, atol=atol,
                        dense_output=True).sol
        ts = np.arange(t0, t1 + 0.5 * step, step)
        ts = ts[ts <= t1]
        for lo, hi, k, rev, tb, _ in _return_candidates(sol, ts, targets, n):
            if k == 0 and not rev and lo < 3 * step:
                continue  # the start itself
            t, d, det = _refine_return(sol, rhs, lo, hi, tb)
            if d < return_tol and t > 3 * step:
                found.append((t, k, rev, d))
                if k == 0 and not rev and (period is None or t < period):
                    period, pdist, pdet = t, d, det
        y = sol(t1)
        t0 = t1
    found.sort()
    first = found[0] if found else (None, None, None, None)
    return PeriodResult(n, cfg.orientation, eqn, rhs.c, period, pdist, first[0], first[1],
                        first[2], first[3], found, float(t_max), "solve_ivp DOP853 + brentq",
                        rtol, atol, return_tol, pdet)


def flow_orbit(configuration: Configuration, equation: str | None = None, periods: float = 1.0,
               rtol: float = 1e-11, atol: float = 1e-12, rho: float = 1.0,
               samples_per_period: int = 200, t_max: float | None = None,
               project: bool = False, singular: str = "auto") -> FlowResult:
    """Find the period (:func:`orbit_period`), integrate ``periods`` periods and report the
    drifts and the distance mod O(3) between the final and the initial state."""
    cfg = _check_configuration(configuration)
    pr = orbit_period(cfg, equation, t_max=t_max, rtol=rtol, atol=atol, rho=rho,
                      singular=singular)
    notes = []
    if pr.period is None:
        span = pr.t_max
        notes.append(f"no return modulo O(3) found before t_max = {pr.t_max:g}; integrated "
                     "that span instead")
    else:
        span = periods * pr.period
    res = integrate_flow(cfg, equation, t_final=span,
                         n_samples=max(2, int(samples_per_period * max(periods, 1)) + 1),
                         rtol=rtol, atol=atol, rho=rho, project=project, singular=singular)
    res.period = pr.period
    res.return_det = pr.return_det
    cyclic = [r for r in pr.shift_returns if not r[2] and r[1] != 0]
    if cyclic:
        res.period_shift, res.shift_time = cyclic[0][1], cyclic[0][0]
    res.return_distance = aligned_distance(res.hinges[-1], res.hinges[0])
    if pr.first_return is not None:
        notes.append(f"first return modulo O(3) and relabelling at t = {pr.first_return:.12g}: "
                     f"n -> {'k - n' if pr.first_reversed else 'n + k'}, k = {pr.first_shift}, "
                     f"distance {pr.first_distance:.3g}")
    res.notes.extend(notes)
    return res


@dataclass
class OrbitDistance:
    """Distance mod O(3) from ``target`` to the orbit through a start, over [0, t_max]:
    ``distance`` at the best time ``time`` (grid of ``samples`` points, refined)."""

    distance: float
    time: float
    t_max: float
    samples: int
    method: str

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def distance_to_orbit(configuration: Configuration, target: Configuration,
                      equation: str | None = None, t_max: float | None = None,
                      samples: int = 400, rtol: float = 1e-11, atol: float = 1e-12,
                      singular: str = "auto") -> OrbitDistance:
    """min over t in [0, t_max] of the distance mod O(3) between b(t) and ``target``
    (default t_max: the period of the orbit). 0 means the target lies on the orbit."""
    cfg = _check_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    if t_max is None:
        pr = orbit_period(cfg, eqn, shifts=False, reversals=False, rtol=rtol, atol=atol,
                          singular=singular)
        if pr.period is None:
            raise InvalidInputError("the orbit does not return; pass t_max")
        t_max = pr.period
    rhs = _Flow(cfg, eqn, 1.0, 1.0, singular)
    sol = solve_ivp(rhs, (0.0, t_max), _initial_state(cfg, 1.0), method="DOP853", rtol=rtol,
                    atol=atol, dense_output=True).sol
    ts = np.linspace(0.0, t_max, samples)
    tb = target.hinges
    n = cfg.n
    d = np.array([aligned_distance(sol(t)[: 3 * n].reshape(n, 3), tb) for t in ts])
    i = int(np.argmin(d))
    best_t, best_d = float(ts[i]), float(d[i])
    if 0 < i < samples - 1:
        t, dd, _ = _refine_return(sol, rhs, ts[i - 1], ts[i + 1], tb)
        if dd < best_d:
            best_t, best_d = t, dd
    return OrbitDistance(best_d, best_t, float(t_max), samples, "grid + brentq refinement")


def _batch_aligned_distance(bs: np.ndarray, target: np.ndarray) -> np.ndarray:
    """aligned_distance(b, target) for a stack bs (M, N, 3), vectorised."""
    u, _, vt = np.linalg.svd(np.einsum("ni,mnj->mij", target, bs))
    q = u @ vt
    return np.linalg.norm(np.einsum("mnj,mij->mni", bs, q) - target, axis=(1, 2))


@dataclass
class TraceComparison:
    """The flow's orbit versus the fibre traced by pseudo-arclength continuation
    (:func:`kaleidospace.homotopy.tracing.trace_curve`), both modulo O(3).

    ``trace_to_orbit``: max over traced points of the distance to the orbit (refined);
    ``orbit_to_trace``: max over orbit samples of the distance to the nearest traced vertex
    (bounded by the trace's step, a coverage check); ``orbit_arc_length`` (the integral of
    |db/dt mod orbit directions| over one loop modulo SO(3): the period, or twice the period
    when the return at the period is a reflection) and ``trace_arc_length`` (the tracer closes
    modulo SO(3)); ``trace_closed``, ``trace_code``; ``period`` (modulo O(3)).
    """

    n: int
    orientation: str
    equation: str
    c: float
    trace_closed: bool
    trace_code: str
    trace_points: int
    trace_to_orbit: float
    orbit_to_trace: float
    orbit_arc_length: float
    trace_arc_length: float
    period: float | None
    method: str

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def orbit_vs_trace(configuration: Configuration, equation: str | None = None,
                   samples: int = 2000, trace_options: object | None = None,
                   rtol: float = 1e-11, atol: float = 1e-12) -> TraceComparison:
    """Compare the orbit of the flow with the traced fibre through the same point.

    The fibre is traced with :func:`kaleidospace.homotopy.tracing.trace_curve` (c fixed,
    SO(3) orbit quotiented by ``hinge_orbit`` / ``hinge_align``). The tracer needs the fibre to
    be a smooth curve in the Zariski sense (kernel of [J; O^T] one-dimensional): true at the
    extreme for N = 6 but not for N >= 7, where the Zariski tangent mod O(3) is
    (N-5)-dimensional and the tracer stops (``trace_code`` says so; the set distances are then
    those of the few traced points).
    """
    from ..homotopy.tracing import TraceOptions, hinge_align, hinge_orbit, trace_curve
    cfg = _check_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    n = cfg.n
    c = float(np.mean(cfg.dot_products))
    eq = KaleidocycleEquations(n, cfg.orientation, c=c)
    tr = trace_curve(eq.residual, eq.jacobian, eq.join(cfg.hinges), orbit=hinge_orbit(n),
                     align=hinge_align(n), options=trace_options or TraceOptions(),
                     newton_kwargs={"row_sites": eq.row_sites, "col_sites": eq.column_sites})
    pr = orbit_period(cfg, eqn, shifts=False, reversals=False, rtol=rtol, atol=atol)
    t_max = pr.period if pr.period is not None else pr.t_max
    if pr.return_det is not None and pr.return_det < 0:
        t_max *= 2  # the tracer closes modulo SO(3): compare with the loop of length 2 P
    rhs = _Flow(cfg, eqn, 1.0, 1.0, "auto")
    sol = solve_ivp(rhs, (0.0, t_max), _initial_state(cfg, 1.0), method="DOP853", rtol=rtol,
                    atol=atol, dense_output=True).sol
    ts = np.linspace(0.0, t_max, samples)
    orbit = np.array([sol(t)[: 3 * n].reshape(n, 3) for t in ts])
    pts = np.asarray(tr.points)[:, : 3 * n].reshape(-1, n, 3)
    t_to_o = 0.0
    for p in pts:
        d = _batch_aligned_distance(orbit, p)
        i = int(np.argmin(d))
        best = float(d[i])
        if 0 < i < samples - 1:
            best = min(best, _refine_return(sol, rhs, ts[i - 1], ts[i + 1], p)[1])
        t_to_o = max(t_to_o, best)
    o_to_t = max(float(_batch_aligned_distance(pts, o).min()) for o in orbit[:: max(1, samples
                                                                                   // 200)])
    speeds = []
    for t, b in zip(ts, orbit, strict=True):
        v = rhs(t, sol(t))[: 3 * n]
        q = _orbit_basis(b)
        speeds.append(float(np.linalg.norm(v - q @ (q.T @ v))))
    sp = np.asarray(speeds)
    arc = float(np.sum(0.5 * (sp[1:] + sp[:-1]) * np.diff(ts)))  # trapezoidal rule
    return TraceComparison(n, cfg.orientation, eqn, c, bool(tr.closed),
                           str(tr.return_code.value), int(len(pts)), float(t_to_o), float(o_to_t),
                           arc,
                           float(tr.arc_length), pr.period,
                           "trace_curve (pseudo-arclength) vs DOP853 orbit, distances mod O(3)")


# ---------------------------------------------------------------------------- comparisons
def _orbit_basis(b: np.ndarray) -> np.ndarray:
    """Orthonormal basis (3N, 3) of the O(3)-orbit directions (w x b_n)."""
    q, _ = np.linalg.qr(orbit_directions(b))
    return q


def _angle(u: np.ndarray, v: np.ndarray) -> float:
    """Angle in [0, pi/2] between the lines spanned by u and v."""
    nu, nv = np.linalg.norm(u), np.linalg.norm(v)
    if nu == 0 or nv == 0:
        return float("nan")
    along = float(u @ v) / nv
    # atan2 of the orthogonal and parallel parts: accurate for small angles (arccos is not)
    return float(np.arctan2(np.linalg.norm(u - along * v / nv), abs(along)))


@dataclass
class OrbitComparison:
    """mKdV versus sine-Gordon on one configuration (odd N, oriented).

    ``velocity_angles``: at sample points of the mKdV orbit, the angle between the two hinge
    velocities modulo the orbit directions (0 when the motions agree up to rigid motion and
    time reparametrisation); ``speed_ratios``: |v_sG| / |v_mKdV| there (mod orbit);
    ``hausdorff``: symmetric Hausdorff distance mod O(3) between the sampled orbits;
    ``periods``: the two periods.
    """

    n: int
    c: float
    total_curvature: float
    velocity_angles: list[float]
    speed_ratios: list[float]
    hausdorff: float | None
    periods: tuple[float | None, float | None]
    samples: int
    method: str

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def compare_flows(configuration: Configuration, samples: int = 24, rtol: float = 1e-11,
                  atol: float = 1e-12, t_max: float | None = None) -> OrbitComparison:
    """Compare the mKdV and the sine-Gordon motions of an oriented Kaleidocycle (paper,
    sec:motion_kaleidocycle and conjecture item 3): velocities mod the orbit directions, and the
    orbits as sets mod O(3). The sine-Gordon w uses the gauge sum sin w_n = 0."""
    cfg = _check_configuration(configuration)
    if cfg.orientation != "oriented":
        raise InvalidInputError("compare_flows needs an oriented configuration")
    fv = flow_velocity(cfg, "mkdv")
    total = float(np.sum(fv.kappa))
    pm = orbit_period(cfg, "mkdv", t_max=t_max, rtol=rtol, atol=atol, shifts=False,
                      reversals=False)
    ps = orbit_period(cfg, "sine-gordon", t_max=t_max, rtol=rtol, atol=atol, shifts=False,
                      reversals=False, singular="gauge")
    res_m = integrate_flow(cfg, "mkdv", t_final=pm.period or pm.t_max, n_samples=samples + 1,
                           rtol=rtol, atol=atol)
    res_s = integrate_flow(cfg, "sine-gordon", t_final=ps.period or ps.t_max,
                           n_samples=4 * samples + 1, rtol=rtol, atol=atol, singular="gauge")
    angles, ratios = [], []
    for b in res_m.hinges[:-1]:
        c = Configuration(b / np.linalg.norm(b, axis=1)[:, None], "oriented")
        vm = flow_velocity(c, "mkdv").hinges.ravel()
        vs = flow_velocity(c, "sine-gordon", singular="gauge").hinges.ravel()
        q = _orbit_basis(c.hinges)
        vm, vs = vm - q @ (q.T @ vm), vs - q @ (q.T @ vs)
        angles.append(_angle(vm, vs))
        ratios.append(float(np.linalg.norm(vs) / np.linalg.norm(vm)))
    dense_s = res_s.hinges
    dense_m = integrate_flow(cfg, "mkdv", t_final=pm.period or pm.t_max,
                             n_samples=4 * samples + 1, rtol=rtol, atol=atol).hinges
    hausdorff = None
    if pm.period is not None and ps.period is not None:
        d1 = max(min(aligned_distance(a, b) for b in dense_s) for a in res_m.hinges)
        d2 = max(min(aligned_distance(a, b) for b in dense_m) for a in res_s.hinges[::4])
        hausdorff = float(max(d1, d2))
    return OrbitComparison(cfg.n, float(np.mean(cfg.dot_products)), total, angles, ratios,
                           hausdorff, (pm.period, ps.period), samples,
                           "velocities mod orbit directions; sampled Hausdorff mod O(3) "
                           "(grid: 4x denser on the other orbit, so it is an upper bound "
                           "including the sampling error)")


def _quadratic_hessian(b: np.ndarray, s: int, lam: np.ndarray) -> np.ndarray:
    r"""Dense 3N x 3N Hessian of :math:`\lambda^T F` for the full fibre system (c fixed):
    norm_n -> 2 I on (n, n); dot_n -> I on (n, n+1), (n+1, n) (times s at the wrap);
    closure :math:`\lambda_{cl}\cdot(u_{n+1}\times u_n) = -u_{n+1}^T[\lambda]_\times u_n`."""
    n = b.shape[0]
    ln, ld, lc = lam[:n], lam[n:2 * n], lam[2 * n:]
    lx = np.array([[0, -lc[2], lc[1]], [lc[2], 0, -lc[0]], [-lc[1], lc[0], 0]])
    h = np.zeros((3 * n, 3 * n))
    eye = np.eye(3)
    for k in range(n):
        j = (k + 1) % n
        w = s if k == n - 1 else 1.0
        sk, sj = slice(3 * k, 3 * k + 3), slice(3 * j, 3 * j + 3)
        h[sk, sk] += 2 * ln[k] * eye
        h[sk, sj] += w * ld[k] * eye + w * lx
        h[sj, sk] += w * ld[k] * eye - w * lx
    return h


@dataclass
class FibreTangentComparison:
    """Flow velocity versus the tangent of the fibre at one point.

    ``singular_values``: of the fibre Jacobian (c fixed, 2N+3 x 3N), ascending;
    ``rank``: numerical rank; ``kernel_dimension``: dim ker J minus the orbit (3) — the Zariski
    tangent dimension mod O(3), N-6 generically and N-5 at an extreme fibre;
    ``jacobian_residual``: |J v| / |v| for the flow velocity v (0: the flow is tangent to the
    fibre to first order); ``angle_to_kernel``: angle between v (mod orbit) and ker J (mod
    orbit); ``tangent``: the fibre tangent used — the kernel itself when it is a line, else the
    null direction of the second-order form Q(u) = lambda^T F''(u, u) on the kernel (lambda the
    left null vector of J: at a Morse-Bott critical fibre the real fibre's tangent is ker Q);
    ``q_eigenvalues``: eigenvalues of Q on the kernel (mod orbit), ascending by |.|;
    ``angle``: angle between v (mod orbit) and that tangent line.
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
    method: str
    rank_tol: float

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def fibre_tangent_comparison(configuration: Configuration, equation: str | None = None,
                             rank_tol: float = 1e-8, singular: str = "auto"
                             ) -> FibreTangentComparison:
    """Angle between the flow's hinge velocity (mod orbit directions) and the fibre's tangent
    (see :class:`FibreTangentComparison`)."""
    cfg = _check_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    c = float(np.mean(cfg.dot_products))
    eq = KaleidocycleEquations(cfg.n, cfg.orientation, c=c)
    x = eq.join(cfg.hinges)
    jac = eq.jacobian_dense(x)
    u, sv, vt = np.linalg.svd(jac)
    rank = int(np.sum(sv > rank_tol * sv[0]))
    kernel = vt[rank:].T
    q = _orbit_basis(cfg.hinges)
    kp = kernel - q @ (q.T @ kernel)
    uu, ss, _ = np.linalg.svd(kp, full_matrices=False)
    kbasis = uu[:, ss > 1e-6]
    v = flow_velocity(cfg, eqn, singular=singular).hinges.ravel()
    jres = float(np.linalg.norm(jac @ v) / np.linalg.norm(v))
    vp = v - q @ (q.T @ v)
    proj = kbasis @ (kbasis.T @ vp)
    angle_k = float(np.arctan2(np.linalg.norm(vp - proj), np.linalg.norm(proj)))
    eig: list[float] = []
    if kbasis.shape[1] == 1:
        tangent = kbasis[:, 0]
    else:
        lam = u[:, -1] if rank < jac.shape[0] else u[:, rank - 1]
        hq = kbasis.T @ _quadratic_hessian(cfg.hinges, cfg.sign, lam) @ kbasis
        ev, evec = np.linalg.eigh(0.5 * (hq + hq.T))
        order = np.argsort(np.abs(ev))
        eig = [float(e) for e in ev[order]]
        tangent = kbasis @ evec[:, order[0]]
    return FibreTangentComparison(cfg.n, cfg.orientation, eqn, c,
                                  [float(s) for s in sv[::-1]], rank, kbasis.shape[1], jres,
                                  angle_k, eig, _angle(vp, tangent),
                                  "SVD of the fibre Jacobian; second-order form on the kernel",
                                  rank_tol)
