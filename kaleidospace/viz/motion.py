r"""The turning-over motion of a Kaleidocycle as a sequence of frames (section sec:motion).

:func:`turning_motion` samples one period of the isoperimetric deformation
(def:deformation_curve) of a Kaleidocycle: the semi-discrete sine-Gordon flow
(condition:kappa_psi1, Proposition prop2) or the semi-discrete mKdV flow
(condition:kappa_psi2, Proposition prop1, oriented, odd N). The flow itself comes from
:mod:`kaleidospace.analysis.flows` when that module provides it; otherwise the private
integrator :func:`_frame_flow_rhs` below is used, which implements the same equations:

* hinges move by the third column of the frame equation (def:deformation_frame1 /
  def:deformation_frame):
  :math:`\dot b_n = \mp\frac{\sin\nu}{\rho}\,(\sin w_n\, T_n - \cos w_n\, \widetilde N_n)`
  (upper sign mKdV, lower sign sine-Gordon);
* :math:`w` solves the linear recursion :math:`w_n = \sigma w_{n-1} - \kappa_n`
  (:math:`\sigma = -1` mKdV, :math:`+1` sine-Gordon) with :math:`w_{n+N} = s\, w_n`;
* the marked point :math:`\gamma_0` moves by (def:deformation_curve), so the frames carry the
  physical motion, not only its shape modulo rigid motions.

Each frame is re-projected onto the fibre (c fixed) with :func:`~kaleidospace.homotopy.newton`
and its residual recorded.

**Period.** The period is the least return time modulo O(3) (Gram matrix of the hinges equal to
the start's). For the extreme Kaleidocycles the return is through a reflection,
:math:`b(T) = Q b(0)` with :math:`\det Q = -1` (and :math:`\kappa_n(T) = -\kappa_n(0)`): the
linkage at time T is the one at time 0 moved by the rotation :math:`-Q`, with every hinge
direction reversed, i.e. physically the same linkage. The ``'fit'`` placement of
:meth:`Motion.poses` (a proper rotation fitted to the marked points) is therefore periodic.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..homotopy.newton import NewtonOptions, newton
from ..moduli.configuration import Configuration
from ..moduli.equations import KaleidocycleEquations
from ..moduli.gauge import procrustes_distance

__all__ = ["Motion", "turning_motion", "FLOWS"]

FLOWS = ("sine-gordon", "mkdv")


@dataclass
class Motion:
    """Frames of a turning-over motion.

    Attributes
    ----------
    frames : list of Configuration
        Configurations at ``times`` (c fixed).
    origins : ndarray (K, 3)
        gamma_0 of every frame (the physical translation of the linkage).
    times : ndarray (K,)
    period : float
        Estimated period (time of first return modulo O(3)); ``nan`` if not reached.
    c : float
    flow : str
        'sine-gordon' or 'mkdv'.
    residuals : ndarray (K,)
        max |F| of the fibre system (c fixed) at every frame.
    return_distance : float
        O(3)-invariant distance between the start and the configuration after one period.
    method : str
        Where the flow came from and the integrator used.
    rho, dt : float
    """

    frames: list
    origins: np.ndarray
    times: np.ndarray
    period: float
    c: float
    flow: str
    residuals: np.ndarray
    return_distance: float
    method: str
    rho: float = 1.0
    dt: float = 0.0
    eps: float = 1.0
    extra: dict = field(default_factory=dict)

    def poses(self, mode: str = "fit") -> list[tuple[Configuration, np.ndarray]]:
        """(configuration, gamma_0) of every frame in a chosen placement.

        ``mode='fit'`` (default): each frame is translated so that its marked points have mean 0
        and rotated (proper rotation, Kabsch) to fit the marked points of the first frame best;
        the placement is then periodic in time and the rigid drift of the flow is removed.
        ``mode='physical'``: the positions produced by (def:deformation_curve), translated by
        the first frame's mean marked point.
        """
        if mode not in ("fit", "physical"):
            raise InvalidInputError(f"mode must be 'fit' or 'physical', got {mode!r}")
        first = self.frames[0].curve(self.eps)[:-1].mean(axis=0) + self.origins[0]
        ref = self.frames[0].curve(self.eps)[:-1]
        ref = ref - ref.mean(axis=0)
        out = []
        for f, o in zip(self.frames, self.origins, strict=True):
            g = f.curve(self.eps)[:-1]
            if mode == "physical":
                out.append((f, o - first))
                continue
            centroid = g.mean(axis=0)
            rot = _kabsch(g - centroid, ref)
            out.append((f.transformed(rot), -(rot @ centroid)))
        return out

    def curves(self, mode: str = "fit") -> np.ndarray:
        """gamma_0..gamma_N of every frame (placement as in :meth:`poses`), shape (K, N+1, 3)."""
        return np.stack([f.curve(self.eps) + o for f, o in self.poses(mode)])

    def linkages(self, hinge_length: float | None = None, mode: str = "fit") -> list:
        """The :class:`~kaleidospace.viz.geometry.Linkage` of every frame (see :meth:`poses`)."""
        from .geometry import linkage

        return [linkage(f, self.eps, hinge_length, origin=o) for f, o in self.poses(mode)]

    @property
    def n_frames(self) -> int:
        return len(self.frames)

    @property
    def max_residual(self) -> float:
        return float(np.max(self.residuals)) if len(self.residuals) else 0.0

    def to_dict(self) -> dict:
        return {"n_frames": self.n_frames, "period": self.period, "c": self.c, "flow": self.flow,
                "max_residual": self.max_residual, "return_distance": self.return_distance,
                "method": self.method, "rho": self.rho, "dt": self.dt, "eps": self.eps,
                "times": self.times.tolist()}


def _kabsch(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The rotation R in SO(3) minimising sum |R p_i - q_i|^2 (p, q centred, shape (M, 3))."""
    u, _, vt = np.linalg.svd(q.T @ p)
    d = np.sign(np.linalg.det(u @ vt)) or 1.0
    return u @ np.diag([1.0, 1.0, d]) @ vt


def _frame(b: np.ndarray, sign: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """T_n, Ñ_n = b_n x T_n and the signed curvature angles kappa_1..kappa_N (def:angle)."""
    ext = np.vstack([b, sign * b[:2]])                   # b_0 .. b_{N+1}
    t = np.cross(ext[1:], ext[:-1])                      # T_0 .. T_N (unnormalised)
    t /= np.linalg.norm(t, axis=1)[:, None]
    nt = np.cross(ext[:-1], t)
    s_nu = np.linalg.norm(np.cross(ext[1], ext[0]))
    # T_n = Phi_{n-1} R1(-nu) (cos k_n, sin k_n, 0): <T_n, T_{n-1}> = cos k_n,
    # <T_n, b_{n-1}> = -sin(nu) sin k_n   (def:discrete_frenet_eq)
    cos_k = np.einsum("ij,ij->i", t[1:], t[:-1])
    sin_k = -np.einsum("ij,ij->i", t[1:], ext[:-2]) / s_nu
    kappa = np.arctan2(sin_k, cos_k)                     # kappa_1 .. kappa_N
    return t[:-1], nt[:-1], kappa


def _solve_w(kappa: np.ndarray, sigma: int, sign: int) -> np.ndarray:
    """w_0..w_{N-1} from w_n = sigma w_{n-1} - kappa_n (n = 1..N) and w_N = s w_0."""
    n = kappa.size
    # w_N = sigma^N w_0 - sum_k sigma^(N-k) kappa_k
    powers = sigma ** (n - np.arange(1, n + 1))
    denom = sign - sigma**n
    if denom == 0:
        raise InvalidInputError("the linear system for w is singular for this flow and "
                                "orientation (sine-Gordon on oriented, mKdV needs odd N)")
    w0 = -float(powers @ kappa) / denom
    w = np.empty(n)
    w[0] = w0
    for k in range(1, n):
        w[k] = sigma * w[k - 1] - kappa[k - 1]
    return w


def _solve_w_oriented_sine_gordon(kappa: np.ndarray) -> np.ndarray:
    """w for sine-Gordon on an oriented Kaleidocycle (paper, sec:final, conjecture item 3).

    w_n = w_{n-1} - kappa_n is consistent with w_N = w_0 only when sum kappa_n = 0 (which holds
    on the extreme fibre); w_0 is fixed by sum_n sin w_n = 0 (the total curvature is conserved).
    """
    k = np.concatenate([[0.0], np.cumsum(kappa[:-1])])   # K_n = kappa_1 + ... + kappa_n
    w0 = float(np.arctan2(np.sum(np.sin(k)), np.sum(np.cos(k))))
    return w0 - k


def _frame_flow_rhs(b: np.ndarray, sign: int, flow: str, rho: float, eps: float
                    ) -> tuple[np.ndarray, np.ndarray]:
    """(d b / dt, d gamma_0 / dt) of the flow (Propositions prop1 / prop2)."""
    t, nt, kappa = _frame(b, sign)
    sigma = -1 if flow == "mkdv" else 1
    if sigma == 1 and sign == 1:
        w = _solve_w_oriented_sine_gordon(kappa)
    else:
        w = _solve_w(kappa, sigma, sign)
    s_nu = np.linalg.norm(np.cross(b[1], b[0]))
    pm = 1.0 if flow == "mkdv" else -1.0
    db = pm * (s_nu / rho) * (-np.sin(w)[:, None] * t + np.cos(w)[:, None] * nt)
    dg0 = (eps / rho) * (np.cos(w[0]) * t[0] + np.sin(w[0]) * nt[0])
    return db, dg0


def _invariants(b: np.ndarray, sign: int) -> np.ndarray:
    """The Gram matrix <b_i, b_j>: determines b modulo O(3); used to detect the period."""
    return (b @ b.T).ravel()


def _flows_module():
    """:mod:`kaleidospace.analysis.flows` if it provides ``orbit_period`` and
    ``integrate_flow``, else None (then the private integrator below is used)."""
    try:
        from ..analysis import flows
    except ImportError:
        return None
    if hasattr(flows, "orbit_period") and hasattr(flows, "integrate_flow"):
        return flows
    return None


def _motion_from_flows(flows, config: Configuration, n_frames: int, flow: str, rho: float,
                       max_time: float, eps: float, project: bool) -> Motion | None:
    """Sample one period with :func:`kaleidospace.analysis.flows.integrate_flow`."""
    pr = flows.orbit_period(config, flow, t_max=max_time, shifts=False, reversals=False,
                            rho=rho)
    period = float(pr.period) if pr.period is not None else float("nan")
    span = period if np.isfinite(period) else float(max_time)
    res = flows.integrate_flow(config, flow, t_final=span * (n_frames - 1) / n_frames,
                               n_samples=n_frames, rho=rho, eps=eps)
    frames, residuals = _project_frames(config, res.hinges, project)
    origins = res.curves[:, 0, :] - res.curves[0, 0, :]
    return Motion(frames, origins, np.asarray(res.times), period, config.c, flow,
                  residuals, float(pr.return_distance) if pr.return_distance is not None
                  else float("nan"),
                  method=f"kaleidospace.analysis.flows ({res.method}, rtol={res.rtol:g}, "
                         f"atol={res.atol:g}); period by flows.orbit_period",
                  rho=rho, dt=0.0, eps=eps, extra={"drift": dict(res.drift)})


def _project_frames(config: Configuration, hinges, project: bool
                    ) -> tuple[list[Configuration], np.ndarray]:
    """Configurations of the hinge arrays, re-projected onto the fibre (c fixed)."""
    eq = KaleidocycleEquations(config.n, config.orientation, c=config.c)
    opts = NewtonOptions(atol=1e-12, max_iters=10)
    frames, residuals = [], []
    for bk in hinges:
        bk = np.asarray(bk, dtype=float)
        bk = bk / np.linalg.norm(bk, axis=1)[:, None]
        before = float(np.max(np.abs(eq.residual(eq.join(bk)))))
        if project and before > opts.atol:
            # dense Gauss-Newton: at c = +-c*_N the fibre Jacobian is rank deficient
            r = newton(eq.residual, eq.jacobian_dense, eq.join(bk), options=opts)
            if np.isfinite(r.residual) and r.residual <= before:
                bk = eq.split(r.x)[0]
        frames.append(Configuration(bk, config.orientation))
        residuals.append(float(np.max(np.abs(eq.residual(eq.join(bk))))))
    return frames, np.asarray(residuals)


def _refine_period(state, t0, width, inv0, sign, flow, rho, eps, iters=40) -> float:
    """Golden-section minimum of |inv(t) - inv0|^2 on [t0, t0 + width] (RK4 sub-steps)."""
    def f(tau):
        b, _ = _rk4(state[0], state[1], tau, sign, flow, rho, eps)
        return float(np.sum((_invariants(b / np.linalg.norm(b, axis=1)[:, None], sign)
                             - inv0) ** 2))
    g = (np.sqrt(5.0) - 1) / 2
    lo, hi = 0.0, width
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = f(x1), f(x2)
    for _ in range(iters):
        if f1 < f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - g * (hi - lo)
            f1 = f(x1)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + g * (hi - lo)
            f2 = f(x2)
    return t0 + 0.5 * (lo + hi)


def _rk4(b, g0, h, sign, flow, rho, eps):
    k1 = _frame_flow_rhs(b, sign, flow, rho, eps)
    k2 = _frame_flow_rhs(b + 0.5 * h * k1[0], sign, flow, rho, eps)
    k3 = _frame_flow_rhs(b + 0.5 * h * k2[0], sign, flow, rho, eps)
    k4 = _frame_flow_rhs(b + h * k3[0], sign, flow, rho, eps)
    db = (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]) / 6.0
    dg = (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]) / 6.0
    return b + h * db, g0 + h * dg


def default_flow(config: Configuration) -> str:
    """'sine-gordon' for anti-oriented, 'mkdv' for oriented (odd N) Kaleidocycles."""
    return "sine-gordon" if config.orientation == "anti" else "mkdv"


def turning_motion(config: Configuration, n_frames: int = 60, flow: str | None = None,
                   rho: float = 1.0, dt: float = 0.01, max_time: float = 200.0,
                   eps: float = 1.0, project: bool = True, use_flows: bool = True) -> Motion:
    """Sample one period of the turning-over motion of ``config`` at ``n_frames`` times.

    Parameters
    ----------
    config : Configuration
        A Kaleidocycle (residual of (eq:DH) small; c = cos(nu) with sin(nu) > 0).
    n_frames : int
        Number of frames K >= 2, equally spaced in [0, period).
    flow : {'sine-gordon', 'mkdv'}, optional
        Default: sine-Gordon for anti-oriented, mKdV for oriented.
    rho : float
        The constant rho of (def:deformation_curve).
    dt : float
        Step of the private RK4 integrator (not used with :mod:`kaleidospace.analysis.flows`,
        which integrates with DOP853 at rtol 1e-11).
    max_time : float
        Give up looking for the period after this time (then the frames cover
        [0, max_time) and ``period`` is nan; for N >= 8 off the extreme fibre the motion is
        in general not periodic).
    eps : float
        Segment length (only the translation gamma_0 depends on it).
    project : bool
        Re-project each frame onto the fibre with Newton (c fixed).
    use_flows : bool
        Use :mod:`kaleidospace.analysis.flows` (default) when it is importable; ``False``
        forces the private RK4 integrator (step ``dt``).

    Returns
    -------
    Motion
    """
    if not isinstance(config, Configuration):
        raise InvalidInputError("turning_motion needs a Configuration")
    if int(n_frames) < 2:
        raise InvalidInputError(f"n_frames must be >= 2, got {n_frames!r}")
    flow = default_flow(config) if flow is None else str(flow).lower()
    if flow not in FLOWS:
        raise InvalidInputError(f"flow must be one of {FLOWS}, got {flow!r}")
    if use_flows:
        flows = _flows_module()
        if flows is not None:
            return _motion_from_flows(flows, config, int(n_frames), flow, rho, max_time, eps,
                                      project)
    return _fallback_motion(config, int(n_frames), flow, rho, dt, max_time, eps, project)


def _fallback_motion(config: Configuration, n_frames: int, flow: str, rho: float, dt: float,
                     max_time: float, eps: float, project: bool) -> Motion:
    """The private RK4 integrator of the frame flow (used when analysis.flows is missing)."""
    sign = config.sign
    c = config.c
    if abs(c) >= 1 - 1e-12:
        raise InvalidInputError("the motion needs sin(nu) > 0")
    b0 = np.array(config.hinges, dtype=float)
    if flow == "sine-gordon" and sign == 1:
        total = float(np.sum(_frame(b0, sign)[2]))
        if abs(total) > 1e-8:
            raise InvalidInputError("sine-Gordon on an oriented Kaleidocycle needs "
                                    f"sum kappa_n = 0 (got {total:.3g})")
    b, g0 = b0.copy(), np.zeros(3)
    # integrate until the first return modulo O(3): the Gram-matrix distance to the start
    # first grows past 0.2, then has a local minimum below a fifth of its maximum
    inv0 = _invariants(b0, sign)
    times, states, dists = [0.0], [(b.copy(), g0.copy())], [0.0]
    away, far = 0.0, False
    t = 0.0
    period = float("nan")
    n_steps = int(np.ceil(max_time / dt))
    for _ in range(n_steps):
        b, g0 = _rk4(b, g0, dt, sign, flow, rho, eps)
        b /= np.linalg.norm(b, axis=1)[:, None]
        t += dt
        d = float(np.linalg.norm(_invariants(b, sign) - inv0))
        times.append(t)
        states.append((b.copy(), g0.copy()))
        dists.append(d)
        away = max(away, d)
        if away > 0.2:
            far = True
        if far and len(dists) >= 3 and dists[-2] < dists[-3] and dists[-2] <= dists[-1] \
                and dists[-2] < 0.2 * away:
            period = _refine_period(states[-3], times[-3], 2 * dt, inv0, sign, flow, rho, eps)
            break
    span = period if np.isfinite(period) else t
    sample_t = np.linspace(0.0, span, int(n_frames), endpoint=False)
    # re-integrate from the nearest stored state to every sample time (sub-step RK4)
    times_arr = np.asarray(times)
    raw, origins = [], []
    for ts in sample_t:
        k = int(np.searchsorted(times_arr, ts, side="right") - 1)
        bk, gk = states[k]
        if ts > times_arr[k]:
            bk, gk = _rk4(bk, gk, ts - times_arr[k], sign, flow, rho, eps)
        raw.append(bk)
        origins.append(gk)
    frames, residuals = _project_frames(config, raw, project)
    ret = float("nan")
    if np.isfinite(period):
        k = int(np.searchsorted(times_arr, period, side="right") - 1)
        bp, _ = _rk4(*states[k], period - times_arr[k], sign, flow, rho, eps)
        ret = procrustes_distance(bp / np.linalg.norm(bp, axis=1)[:, None], b0)
    return Motion(frames, np.asarray(origins), sample_t, period, c, flow, np.asarray(residuals),
                  ret, method=f"fallback frame flow (Propositions prop1/prop2), RK4 dt={dt}",
                  rho=rho, dt=dt, eps=eps)
