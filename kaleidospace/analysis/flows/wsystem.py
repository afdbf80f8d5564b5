r"""The periodic linear system for w of the isoperimetric flows (paper,
sec:motion_kaleidocycle): condition:kappa_psi2 (mKdV) :math:`w_n = -w_{n-1} - \kappa_n` and
condition:kappa_psi1 (sine-Gordon) :math:`w_n = w_{n-1} - \kappa_n`, n = 1..N.

**Periodicity.** For a closed curve, :math:`w_{n+N} = s\, w_n` (sec:motion_kaleidocycle) and, as
:mod:`~kaleidospace.analysis.frames` shows, :math:`\kappa_{n+N} = s\,\kappa_n`. The N equations
n = 1..N form the linear system solved by :func:`deformation_w` in closed form (O(N),
:class:`WSystem`):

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

:class:`WSystem` holds the closed form's coefficients for one (N, s, equation); it is the one
home of these formulas, used by :func:`deformation_w` (the checked solve with its
:class:`DeformationW` result) and by the flows' right-hand side
(:class:`~kaleidospace.analysis.flows.integrator.FlowField`, :meth:`WSystem.solve`).

Examples
--------
>>> import numpy as np
>>> kappa = np.array([0.3, -0.2, 0.5, 0.1, -0.4, 0.2])
>>> sol = deformation_w(kappa, "anti", "sine-gordon")
>>> sol.singular, sol.residual < 1e-15
(False, True)
>>> bool(np.array_equal(WSystem(6, -1, "sine-gordon").solve(kappa), sol.w))
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import InvalidInputError
from ...moduli.validation import check_orientation, check_positive_float, orientation_sign
from ...numerics.hinges import predecessors
from ...results import Result, Status

__all__ = ["EQUATIONS", "SOLVABILITY_TOL", "SingularDeformationError", "DeformationW",
           "WSystem", "check_equation", "is_singular", "w_system_matrix", "deformation_w",
           "kappa_rate", "check_rho"]

EQUATIONS = ("mkdv", "sine-gordon")
_ALIASES = {"mkdv": "mkdv", "m-kdv": "mkdv", "sine-gordon": "sine-gordon", "sg": "sine-gordon",
            "sine_gordon": "sine-gordon", "sinegordon": "sine-gordon"}
#: a singular system is solvable when its solvability quantity is below this (mod 2 pi)
SOLVABILITY_TOL = 1e-8


class SingularDeformationError(InvalidInputError):
    """The periodic linear system for w is singular (or singular and unsolvable)."""


def check_equation(equation: object) -> str:
    """'mkdv' or 'sine-gordon' (aliases: 'sg', 'sine_gordon', ...); raise otherwise."""
    if isinstance(equation, str) and equation.lower() in _ALIASES:
        return _ALIASES[equation.lower()]
    raise InvalidInputError(f"equation must be 'mkdv' or 'sine-gordon', got {equation!r}")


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


@dataclass
class DeformationW(Result):
    """Solution w_0..w_{N-1} of the periodic system (see the module docstring).

    ``singular``: the system is singular; ``gauge``: how the free w_0 was fixed (None when
    regular); ``solvability``: the solvability quantity reduced mod 2 pi (0 when regular);
    ``residual``: max violation of the N equations (mod 2 pi at the wrap for singular systems).
    ``status``: success when w was determined, not_computed when a singular system was only
    flagged (``singular='flag'``, w = nan).
    """

    w: np.ndarray
    equation: str
    sign: int
    singular: bool
    gauge: str | None
    solvability: float
    residual: float


def _wrap(x: float) -> float:
    return float((x + math.pi) % (2 * math.pi) - math.pi)


def _w_residual(w: np.ndarray, kappa: np.ndarray, s: int, mkdv: bool, modulo: bool) -> float:
    w_prev = predecessors(w, s)  # w_{n-1}, n = 0..N-1 (w_{-1} = s w_{N-1})
    r = w + w_prev + kappa if mkdv else w - w_prev + kappa
    # row n = 0 is the wrap equation n = N multiplied by s (kappa_N = s kappa_0, w_N = s w_0)
    if modulo:
        r = np.angle(np.exp(1j * r))
    return float(np.abs(r).max())


class WSystem:
    r"""The periodic w system of one (N, s, equation) with its closed form precomputed.

    :math:`w_n = (-1)^n w_0 + p_n` (mKdV) or :math:`w_n = w_0 + p_n`, :math:`p_n = -K_n`
    (sine-Gordon), n = 1..N, and :math:`\mathrm{den}\; w_0 = p_N` with
    :math:`\mathrm{den} = s - (-1)^N` resp. :math:`s - 1` (0: singular; module docstring). The
    one home of these formulas: :func:`deformation_w` builds one per call, the flows'
    right-hand side (:class:`~kaleidospace.analysis.flows.integrator.FlowField`) one per flow
    and calls :meth:`solve` at every evaluation.

    Parameters
    ----------
    n : int
        Number of hinges N.
    orientation : {'oriented', 'anti'} or {1, -1}
    equation : {'mkdv', 'sine-gordon'}
    singular : {'auto', 'raise', 'flag', 'gauge'}
        Treatment of a singular system in :meth:`solve` (as in :func:`deformation_w`).
    solvability_tol : float
        The bound on the solvability quantity (mod 2 pi) of a gauged singular system.

    Attributes
    ----------
    sign, equation, singular_mode, solvability_tol : the checked parameters (``singular_mode``:
        the treatment, ``'auto'`` resolved).
    den : int
        The coefficient of :math:`w_0` in the closed form; ``singular`` is ``den == 0``.
    """

    def __init__(self, n: int, orientation: str | int, equation: str, singular: str = "auto",
                 solvability_tol: float = SOLVABILITY_TOL) -> None:
        self.n = int(n)
        self.sign = s = orientation_sign(check_orientation(orientation))
        self.equation = check_equation(equation)
        self.singular_mode = _singular_mode(_check_singular(singular), self.equation, s)
        self.solvability_tol = solvability_tol
        self.mkdv = mkdv = self.equation == "mkdv"
        idx = np.arange(1, n + 1)
        if mkdv:
            self._alt, self._alt_next = (-1.0) ** idx, (-1.0) ** (idx + 1)
            self._alt_head = self._alt[:-1]
            self._alt0 = (-1.0) ** np.arange(n)  # the gauge's (-1)^n, n = 0..N-1
            self.den = s - (-1) ** n
        else:
            self.den = s - 1
        self.singular = self.den == 0
        self._kap = np.empty(n + 1)

    def particular(self, kappa: np.ndarray) -> np.ndarray:
        r""":math:`p_1..p_N` of :math:`\kappa_0..\kappa_{N-1}` (:math:`\kappa_N = s\kappa_0`)."""
        k = self._kap
        k[:-1] = kappa
        k[-1] = self.sign * kappa[0]
        kap = k[1:]  # kappa_1 .. kappa_N (the successor rule)
        if self.mkdv:  # p_n = (-1)^n sum_{k<=n} (-1)^(k+1) kappa_k
            return self._alt * np.add.accumulate(self._alt_next * kap)
        return np.negative(np.add.accumulate(kap))  # p_n = -K_n

    def base(self, w0: float, p: np.ndarray) -> np.ndarray:
        r""":math:`w_0..w_{N-1}` for a given :math:`w_0` and :math:`p` (a new array)."""
        w = np.empty(self.n)
        w[0] = w0
        if self.mkdv:
            np.multiply(self._alt_head, w0, out=w[1:])
            w[1:] += p[:-1]
        else:
            np.add(w0, p[:-1], out=w[1:])
        return w

    def gauge_w0(self, p: np.ndarray) -> tuple[float, str]:
        r"""The gauge's :math:`w_0` of a singular system (module docstring) and its rule."""
        q = self.base(0.0, p)
        if self.mkdv:  # sum (-1)^n sin w_n = sum sin(w0 + (-1)^n q_n) = 0
            qq = self._alt0 * q
            return (math.atan2(-np.sin(qq).sum(), np.cos(qq).sum()),
                    "sum (-1)^n sin w_n = 0")
        # sum sin(w0 + q_n) = 0
        return math.atan2(-np.sin(q).sum(), np.cos(q).sum()), "sum sin w_n = 0"

    def solve(self, kappa: np.ndarray) -> np.ndarray:
        r""":math:`w_0..w_{N-1}` for :math:`\kappa_0..\kappa_{N-1}`: the ``w`` of
        :func:`deformation_w` with this system's ``singular`` and ``solvability_tol``, without
        its result object and residual (the lean path of the flows' right-hand side). A
        singular system under ``'raise'`` or ``'flag'``, or one whose solvability quantity
        exceeds the bound (or is NaN) under ``'gauge'``, goes through :func:`deformation_w`:
        it raises :class:`SingularDeformationError`, resp. returns NaN, exactly as there."""
        p = self.particular(kappa)
        if not self.singular:
            return self.base(p[-1] / self.den, p)
        if (self.singular_mode == "gauge"
                and abs(_wrap(float(p[-1]))) <= self.solvability_tol):
            return self.base(self.gauge_w0(p)[0], p)
        return deformation_w(kappa, self.sign, self.equation, self.singular_mode,
                             self.solvability_tol).w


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
    kappa = np.asarray(kappa, dtype=float)
    ws = WSystem(kappa.size, s, eqn, singular, solvability_tol)
    p = ws.particular(kappa)
    if not ws.singular:
        w = ws.base(p[-1] / ws.den, p)
        return DeformationW(w, eqn, s, False, None, 0.0,
                            _w_residual(w, kappa, s, ws.mkdv, False),
                            status=Status.SUCCESS, method="closed form (regular system)")
    return _singular_w(kappa, ws, p)


def _check_singular(singular: object) -> str:
    """The treatment of a singular w system, checked: 'auto', 'raise', 'flag' or 'gauge'."""
    if singular not in ("auto", "raise", "flag", "gauge"):
        raise InvalidInputError(f"singular must be auto, raise, flag or gauge, got {singular!r}")
    return str(singular)


def _singular_mode(singular: str, equation: str, sign: int) -> str:
    """'auto' resolved: 'gauge' for the oriented sine-Gordon case, 'raise' otherwise."""
    if singular == "auto":
        return "gauge" if (equation == "sine-gordon" and sign == 1) else "raise"
    return singular


def _singular_w(kappa: np.ndarray, ws: WSystem, p: np.ndarray) -> DeformationW:
    """A singular periodic system: raise, flag, or fix the free w_0 by the gauge."""
    n, mkdv, s, eqn, mode = kappa.size, ws.mkdv, ws.sign, ws.equation, ws.singular_mode
    solv = abs(_wrap(float(p[-1])))
    what = ("mKdV with " + ("oriented even" if s == 1 else "anti-oriented odd") + f" N = {n}"
            if mkdv else f"sine-Gordon with oriented N = {n}")
    if mode == "raise":
        raise SingularDeformationError(
            f"the periodic system for w is singular ({what}); solvability quantity "
            f"{solv:.3g} (mod 2 pi); pass singular='gauge' or 'flag'")
    if mode == "flag":
        return DeformationW(np.full(n, np.nan), eqn, s, True, None, solv, float("nan"),
                            status=Status.NOT_COMPUTED,
                            message=f"singular system ({what}), flagged", method="flag")
    if solv > ws.solvability_tol:
        raise SingularDeformationError(
            f"the periodic system for w is singular ({what}) and has no solution: the "
            f"solvability quantity is {solv:.3g} (mod 2 pi), not 0")
    w0, gauge = ws.gauge_w0(p)
    w = ws.base(w0, p)
    return DeformationW(w, eqn, s, True, gauge, solv, _w_residual(w, kappa, s, mkdv, True),
                        status=Status.SUCCESS, method=f"singular system, gauge {gauge}")


def check_rho(rho: object) -> float:
    r"""The flows' constant :math:`\rho`: a finite real number > 0 (the paper's
    :math:`\rho > 0`; it divides both velocities and scales the default times)."""
    return check_positive_float(rho, "rho")


def kappa_rate(w: np.ndarray, orientation: str | int, equation: str, nu: float,
               rho: float = 1.0) -> np.ndarray:
    r""":math:`\dot\kappa_n`, n = 0..N-1, from (eq:sine-Gordon_kappa2) (mKdV) or
    (eq:sine-Gordon_kappa) (sine-Gordon), with :math:`w_{-1} = s\, w_{N-1}`."""
    s = orientation_sign(check_orientation(orientation))
    rho = check_rho(rho)
    w = np.asarray(w, dtype=float)
    w_prev = predecessors(w, s)
    if check_equation(equation) == "mkdv":
        return (1.0 + math.cos(nu)) / rho * (np.sin(w_prev) - np.sin(w))
    return -(1.0 - math.cos(nu)) / rho * (np.sin(w) + np.sin(w_prev))
