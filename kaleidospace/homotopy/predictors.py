r"""Predictors: one step of the Davidenko ODE  dx/dt = -H_x(x, t)^{-1} H_t(x, t).

Differentiating H(x(t), t) = 0 gives the Davidenko equation; a predictor integrates it over one
step and the Newton corrector brings the result back to the path (Allgower & Georg,
*Introduction to Numerical Continuation Methods*, 2003, chapter 2; Sommese & Wampler 2005,
section 2.3). ``euler`` is first order, ``heun`` second, ``rk4`` (classical Runge-Kutta) fourth.
The linear solves use least squares, so overdetermined but consistent homotopies also work.

Examples
--------
>>> import numpy as np
>>> from kaleidospace.homotopy.systems import ParametricSystem
>>> from kaleidospace.homotopy.homotopies import ParameterHomotopy
>>> fam = ParametricSystem(lambda x, p: x ** 2 - p, lambda x, p: np.diag(2 * x),
...                        lambda x, p: -np.ones((1, 1)), 1, 1, 1)
>>> H = ParameterHomotopy(fam, [1.0], [4.0])          # sqrt(p) from p = 1 to p = 4
>>> x = predict(H, np.array([1.0]), 1.0, -0.5, "rk4")
>>> bool(abs(x[0] - np.sqrt(2.5)) < 1e-3)
True
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidInputError

__all__ = ["PREDICTORS", "tangent", "predict"]

PREDICTORS = ("euler", "heun", "rk4")


def tangent(homotopy, x: np.ndarray, t: complex) -> np.ndarray:
    """dx/dt on the path through (x, t): the solution of H_x dx = -H_t."""
    jx = homotopy.jacobian_x(x, t)
    ht = homotopy.derivative_t(x, t)
    if jx.shape[0] == jx.shape[1]:
        return np.linalg.solve(jx, -ht)
    return np.linalg.lstsq(jx, -ht, rcond=None)[0]


def predict(homotopy, x: np.ndarray, t: complex, dt: complex, method: str = "rk4"
            ) -> np.ndarray:
    """Predicted point at ``t + dt`` from (x, t); ``method`` in :data:`PREDICTORS`.

    Raises numpy.linalg.LinAlgError when H_x is exactly singular (the tracker catches it).
    """
    if method == "euler":
        return x + dt * tangent(homotopy, x, t)
    if method == "heun":
        k1 = tangent(homotopy, x, t)
        k2 = tangent(homotopy, x + dt * k1, t + dt)
        return x + 0.5 * dt * (k1 + k2)
    if method == "rk4":
        k1 = tangent(homotopy, x, t)
        k2 = tangent(homotopy, x + 0.5 * dt * k1, t + 0.5 * dt)
        k3 = tangent(homotopy, x + 0.5 * dt * k2, t + 0.5 * dt)
        k4 = tangent(homotopy, x + dt * k3, t + dt)
        return x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    raise InvalidInputError(f"predictor must be one of {PREDICTORS}, got {method!r}")
