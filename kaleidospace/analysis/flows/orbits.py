r"""Orbits of the flows modulo O(3): periods, returns modulo relabellings, distances to an orbit.

An orbit of the flow (:mod:`kaleidospace.analysis.flows.integrator`) returns to its start
modulo O(3) at time T when :math:`b(T) = Q b(0)` for some :math:`Q \in O(3)`, and modulo a
relabelling when :math:`b(T) = Q b'(0)` with :math:`b'_n = b_{n+k}` or :math:`b_{k-n}`
(:func:`shifted_hinges`). The distance modulo O(3)
(:func:`kaleidospace.numerics.alignment.distance_mod_o3`, accurate to round-off) to each target
is sampled on a grid of the dense trajectory and every grid-local minimum is refined by a root
find (``brentq``) of its time derivative (:func:`closest_return`).

Examples
--------
>>> from kaleidospace.homotopy.extreme import extreme_value
>>> cfg = extreme_value(7, "anti", starts=2).configuration
>>> p = orbit_period(cfg, "sine-gordon", shifts=False, reversals=False)
>>> p.returns and p.return_distance < 1e-8
True
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.optimize as opt
from scipy.integrate import solve_ivp

from ...errors import InvalidInputError
from ...moduli.configuration import Configuration
from ...moduli.validation import check_positive_float, check_positive_int
from ...numerics.alignment import align, distance_mod_o3, distances_mod_o3
from ...results import Result, Status
from .integrator import (
    MAX_SAMPLES,
    FlowField,
    FlowResult,
    check_equation,
    check_flow_tolerances,
    check_rho,
    default_equation,
    dense_trajectory,
    flow_configuration,
    flow_velocity,
    integrate_flow,
)

#: most periods one call integrates
MAX_PERIODS = 1000.0

__all__ = ["PeriodResult", "OrbitDistance", "shifted_hinges", "closest_return", "orbit_period",
           "flow_orbit", "distance_to_orbit", "distances_to_orbit"]


def shifted_hinges(b: np.ndarray, sign: int, k: int, reverse: bool = False) -> np.ndarray:
    r""":math:`b'_n = b_{n+k}` (or :math:`b_{k-n}` when ``reverse``) with
    :math:`b_{n+N} = s\, b_n`: the cyclic relabelling, again a Kaleidocycle of the same c."""
    b = np.asarray(b, dtype=float)
    n = b.shape[0]
    idx = (k - np.arange(n)) if reverse else (np.arange(n) + k)
    wraps = np.floor_divide(idx, n)
    return (float(sign) ** wraps)[:, None] * b[idx % n]


@dataclass
class PeriodResult(Result):
    """Return times of the orbit to its start modulo O(3) (``status`` success when the period
    was found before ``t_max``, ``failed`` otherwise).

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
    rtol: float
    atol: float
    return_tol: float
    return_det: float | None = None

    derived = ("returns",)

    @property
    def returns(self) -> bool:
        return self.period is not None


def _return_candidates(sol, ts: np.ndarray, targets: list, n: int) -> list:
    """Grid local minima of the distance to each target."""
    bs = np.array([sol(t)[: 3 * n].reshape(n, 3) for t in ts])
    out = []
    for (k, rev, tb) in targets:
        d = distances_mod_o3(bs, tb)
        for i in range(1, len(ts) - 1):
            if d[i] <= d[i - 1] and d[i] <= d[i + 1]:
                out.append((ts[i - 1], ts[i + 1], k, rev, tb, d[i]))
    return out


def closest_return(sol, rhs: FlowField, lo: float, hi: float, target: np.ndarray
                   ) -> tuple[float, float, float]:
    """Minimise the distance mod O(3) of b(t) to ``target`` on [lo, hi] via the root of its
    time derivative (``brentq``; a bounded minimisation when the derivative does not change
    sign). Returns (t, distance, det Q) with Q the optimal element of O(3) at t."""
    def deriv(t: float) -> float:
        y = sol(t)
        b = rhs.hinges(y)
        q = align(b, target).q
        vb = rhs.hinges(rhs(t, y))
        return float(np.sum((b @ q.T - target) * (vb @ q.T)))

    dlo, dhi = deriv(lo), deriv(hi)
    if dlo < 0 < dhi:
        t = opt.brentq(deriv, lo, hi, xtol=1e-14, rtol=4 * np.finfo(float).eps, maxiter=200)
    else:
        r = opt.minimize_scalar(lambda t: distance_mod_o3(rhs.hinges(sol(t)), target),
                                bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
        t = float(r.x)
    al = align(rhs.hinges(sol(t)), target)
    return float(t), al.distance, al.det


def _targets(b0: np.ndarray, s: int, shifts: bool, reversals: bool) -> list:
    n = b0.shape[0]
    targets = [(0, False, b0)]
    if shifts:
        targets += [(k, False, shifted_hinges(b0, s, k)) for k in range(1, n)]
    if reversals:
        targets += [(k, True, shifted_hinges(b0, s, k, reverse=True)) for k in range(n)]
    return targets


def orbit_period(configuration: Configuration, equation: str | None = None,
                 t_max: float | None = None, shifts: bool = True, reversals: bool = True,
                 rtol: float = 1e-11, atol: float = 1e-12, rho: float = 1.0,
                 return_tol: float = 1e-6, grid_step: float | None = None,
                 singular: str = "auto") -> PeriodResult:
    r"""Least return time of the flow's orbit to its start modulo O(3) (and modulo the
    relabellings :math:`n \to n + k`, :math:`n \to k - n`).

    The trajectory is integrated in chunks with dense output up to ``t_max`` (default
    :math:`40\pi\rho`), the distance modulo O(3) to each relabelled start is sampled on a grid,
    and every grid-local minimum is refined by :func:`closest_return`. A return is accepted
    when the refined distance is below ``return_tol``. The integration stops early once the
    period (shift 0) is found.
    """
    rtol, atol = check_flow_tolerances(rtol, atol)
    rho = check_rho(rho)
    if t_max is not None:
        t_max = check_positive_float(t_max, "t_max")
    return_tol = check_positive_float(return_tol, "return_tol")
    if grid_step is not None:
        grid_step = check_positive_float(grid_step, "grid_step")
    cfg, c = flow_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    flow_velocity(cfg, eqn, rho, 1.0, singular)  # strict solvability check at the start
    rhs = FlowField(cfg, c, eqn, rho, 1.0, singular)
    speed = float(np.linalg.norm(rhs.velocity(cfg.hinges).hinges))
    t_max = 40 * math.pi * rho if t_max is None else t_max
    step = grid_step if grid_step is not None else 0.04 / max(speed, 1e-3)
    targets = _targets(cfg.hinges, cfg.sign, shifts, reversals)
    y = FlowField.initial_state(cfg, 1.0)
    t0, chunk = 0.0, min(t_max, 20 * step * 25)
    found: list[tuple[float, int, bool, float]] = []
    period = pdist = pdet = None
    while t0 < t_max and period is None:
        t1 = min(t_max, t0 + chunk)
        sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=rtol, atol=atol,
                        dense_output=True).sol
        ts = np.arange(t0, t1 + 0.5 * step, step)
        for lo, hi, k, rev, tb, _ in _return_candidates(sol, ts[ts <= t1], targets, cfg.n):
            if k == 0 and not rev and lo < 3 * step:
                continue  # the start itself
            t, d, det = closest_return(sol, rhs, lo, hi, tb)
            if d < return_tol and t > 3 * step:
                found.append((t, k, rev, d))
                if k == 0 and not rev and (period is None or t < period):
                    period, pdist, pdet = t, d, det
        y = sol(t1)
        t0 = t1
    found.sort()
    first = found[0] if found else (None, None, None, None)
    return PeriodResult(
        cfg.n, cfg.orientation, eqn, c, period, pdist, first[0], first[1], first[2], first[3],
        found, float(t_max), rtol, atol, return_tol, pdet,
        status=Status.SUCCESS if period is not None else Status.FAILED,
        message="" if period is not None else f"no return modulo O(3) before t_max = {t_max:g}",
        method="solve_ivp DOP853 + brentq")


def flow_orbit(configuration: Configuration, equation: str | None = None, periods: float = 1.0,
               rtol: float = 1e-11, atol: float = 1e-12, rho: float = 1.0,
               samples_per_period: int = 200, t_max: float | None = None,
               project: bool = False, singular: str = "auto",
               relabellings: bool = True) -> FlowResult:
    """Find the period (:func:`orbit_period`), integrate ``periods`` periods and report the
    drifts and the distance mod O(3) between the final and the initial state (a new
    :class:`~kaleidospace.analysis.flows.integrator.FlowResult` with the orbit fields set).

    ``relabellings``: also find the returns modulo the relabellings n -> n + k, k - n
    (``period_shift``, ``shift_time`` and the first-return note; 2N targets on the grid
    instead of one). ``False`` leaves those unset; the period, the orbit and every other field
    are the same (the period is the least return to the start itself either way)."""
    rtol, atol = check_flow_tolerances(rtol, atol)
    periods = check_positive_float(periods, "periods", maximum=MAX_PERIODS)
    samples_per_period = check_positive_int(samples_per_period, "samples_per_period", 1,
                                            MAX_SAMPLES // int(max(periods, 1)))
    cfg, _ = flow_configuration(configuration)
    pr = orbit_period(cfg, equation, t_max=t_max, rtol=rtol, atol=atol, rho=rho,
                      singular=singular, shifts=relabellings, reversals=relabellings)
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
    cyclic = [r for r in pr.shift_returns if not r[2] and r[1] != 0]
    if pr.first_return is not None:
        notes.append(f"first return modulo O(3) and relabelling at t = {pr.first_return:.12g}: "
                     f"n -> {'k - n' if pr.first_reversed else 'n + k'}, k = {pr.first_shift}, "
                     f"distance {pr.first_distance:.3g}")
    return dataclasses.replace(
        res, period=pr.period, return_det=pr.return_det,
        period_shift=cyclic[0][1] if cyclic else None,
        shift_time=cyclic[0][0] if cyclic else None,
        return_distance=distance_mod_o3(res.hinges[-1], res.hinges[0]),
        notes=res.notes + notes)


@dataclass
class OrbitDistance(Result):
    """Distance mod O(3) from a target to the orbit through a start, over [0, t_max]:
    ``distance`` at the best time ``time`` (grid of ``samples`` points, refined)."""

    distance: float
    time: float
    t_max: float
    samples: int


def distance_to_orbit(configuration: Configuration, target: Configuration,
                      equation: str | None = None, t_max: float | None = None,
                      samples: int = 400, rtol: float = 1e-11, atol: float = 1e-12,
                      singular: str = "auto") -> OrbitDistance:
    """min over t in [0, t_max] of the distance mod O(3) between b(t) and ``target``
    (default t_max: the period of the orbit). 0 means the target lies on the orbit.
    The one-target form of :func:`distances_to_orbit`."""
    return distances_to_orbit(configuration, [target], equation, t_max, samples, rtol, atol,
                              singular)[0]


def distances_to_orbit(configuration: Configuration, targets: Sequence[Configuration],
                       equation: str | None = None, t_max: float | None = None,
                       samples: int = 400, rtol: float = 1e-11, atol: float = 1e-12,
                       singular: str = "auto") -> list[OrbitDistance]:
    """:func:`distance_to_orbit` of every target to the orbit through ``configuration``: the
    period (when ``t_max`` is None) and the dense trajectory are computed once for all targets
    (the values are those of one :func:`distance_to_orbit` per target)."""
    cfg, _ = flow_configuration(configuration)
    eqn = default_equation(cfg.orientation) if equation is None else check_equation(equation)
    samples = check_positive_int(samples, "samples", 1, MAX_SAMPLES)
    if t_max is None:
        pr = orbit_period(cfg, eqn, shifts=False, reversals=False, rtol=rtol, atol=atol,
                          singular=singular)
        if pr.period is None:
            raise InvalidInputError("the orbit does not return; pass t_max")
        t_max = pr.period
    rhs, sol = dense_trajectory(cfg, eqn, t_max, rtol, atol, singular=singular)
    ts = np.linspace(0.0, t_max, samples)
    grid = np.array([rhs.hinges(sol(t)) for t in ts])
    out = []
    for target in targets:
        tb = target.hinges
        d = distances_mod_o3(grid, tb)
        i = int(np.argmin(d))
        best_t, best_d = float(ts[i]), float(d[i])
        # refine around the best grid point; at an end of the grid around both ends (one-sided
        # brackets): over one period b(t_max) = b(0), so a target just before t_max ties with
        # the grid point t = 0
        ends = (0, samples - 1) if i in (0, samples - 1) else (i,)
        for j in ends if samples > 1 else ():
            t, dd, _ = closest_return(sol, rhs, ts[max(j - 1, 0)], ts[min(j + 1, samples - 1)],
                                      tb)
            if dd < best_d:
                best_t, best_d = t, dd
        out.append(OrbitDistance(best_d, best_t, float(t_max), samples, status=Status.SUCCESS,
                                 method="grid + brentq refinement"))
    return out
