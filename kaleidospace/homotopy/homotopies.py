r"""Homotopies H(x, t) with their derivatives dH/dx and dH/dt.

Convention (HomotopyContinuation.jl's): paths are tracked from ``t = 1`` (the start system)
to ``t = 0`` (the target system).

* :class:`StraightLineHomotopy` ``(G, F, gamma)``:
  :math:`H(x, t) = (1 - t)\, F(x) + t\, \gamma\, G(x)`, with a random complex
  :math:`\gamma` (the gamma trick: for all but finitely many :math:`\gamma` on the unit circle
  no path meets a singular point for :math:`t \in (0, 1]`; Sommese & Wampler 2005, Lemma 7.1.3).
* :class:`ParameterHomotopy` ``(F, p_start, p_target)``: :math:`H(x, t) = F(x; p(t))`
  with :math:`p(t) = t\, p_{start} + (1 - t)\, p_{target}` (a segment, real or complex), or any
  path ``p(t)`` given as a callable returning ``(p, dp/dt)``.

:func:`total_degree_start_system` gives :math:`G_i(x) = x_i^{d_i} - 1` and all
:math:`\prod d_i` start roots (tuples of roots of unity), for square dense systems.

Examples
--------
>>> import numpy as np, sympy
>>> from kaleidospace.homotopy.systems import PolynomialSystem
>>> x = sympy.Symbol("x")
>>> F = PolynomialSystem.from_sympy([x**2 - 4], [x])
>>> G, starts = total_degree_start_system(F.degrees)
>>> H = StraightLineHomotopy(G, F, gamma=np.exp(0.7j))
>>> bool(np.allclose(H.evaluate(starts[0], 1.0), 0))
True
"""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np

from ..errors import InvalidInputError
from .systems import ParametricSystem, PolynomialSystem

__all__ = ["Homotopy", "StraightLineHomotopy", "ParameterHomotopy",
           "total_degree_start_system", "random_gamma"]


def random_gamma(rng: np.random.Generator) -> complex:
    """A random point of the unit circle (the gamma of the gamma trick)."""
    return complex(np.exp(2j * np.pi * rng.uniform()))


class Homotopy:
    """Interface: ``evaluate(x, t)``, ``jacobian_x(x, t)``, ``derivative_t(x, t)``,
    ``n_unknowns``, ``n_equations``."""

    n_unknowns: int
    n_equations: int

    def evaluate(self, x: np.ndarray, t: complex) -> np.ndarray:
        raise NotImplementedError

    def jacobian_x(self, x: np.ndarray, t: complex) -> np.ndarray:
        raise NotImplementedError

    def derivative_t(self, x: np.ndarray, t: complex) -> np.ndarray:
        raise NotImplementedError


class StraightLineHomotopy(Homotopy):
    """H(x, t) = (1 - t) F(x) + t gamma G(x); G at t = 1, F at t = 0 (HC.jl convention)."""

    def __init__(self, start: PolynomialSystem, target: PolynomialSystem,
                 gamma: complex = 1.0):
        if (start.n_unknowns, start.n_equations) != (target.n_unknowns, target.n_equations):
            raise InvalidInputError("start and target systems must have the same shape, got "
                                    f"{(start.n_unknowns, start.n_equations)} and "
                                    f"{(target.n_unknowns, target.n_equations)}")
        self.start, self.target, self.gamma = start, target, complex(gamma)
        self.n_unknowns, self.n_equations = target.n_unknowns, target.n_equations

    def evaluate(self, x, t):
        return (1 - t) * self.target(x) + t * self.gamma * self.start(x)

    def jacobian_x(self, x, t):
        return (1 - t) * self.target.jacobian(x) + t * self.gamma * self.start.jacobian(x)

    def derivative_t(self, x, t):
        return self.gamma * self.start(x) - self.target(x)


class ParameterHomotopy(Homotopy):
    """H(x, t) = F(x; p(t)), p(1) = p_start, p(0) = p_target.

    Parameters
    ----------
    family : ParametricSystem
    p_start, p_target : array_like (k,)
        Used for the segment p(t) = t p_start + (1 - t) p_target.
    path : callable t -> (p, dp/dt), optional
        Any other path (e.g. a complex detour that avoids a real discriminant point).
    """

    def __init__(self, family: ParametricSystem, p_start=None, p_target=None,
                 path: Callable | None = None):
        self.family = family
        self.n_unknowns, self.n_equations = family.n_unknowns, family.n_equations
        if path is None:
            if p_start is None or p_target is None:
                raise InvalidInputError("ParameterHomotopy needs p_start and p_target or a path")
            p1 = np.atleast_1d(np.asarray(p_start))
            p0 = np.atleast_1d(np.asarray(p_target))
            if p1.shape != (family.n_parameters,) or p0.shape != p1.shape:
                raise InvalidInputError(f"parameters must have shape ({family.n_parameters},), "
                                        f"got {p1.shape} and {p0.shape}")

            def path(t, p0=p0, p1=p1):
                return t * p1 + (1 - t) * p0, p1 - p0
        self.path = path

    def evaluate(self, x, t):
        return self.family.residual(x, self.path(t)[0])

    def jacobian_x(self, x, t):
        return self.family.jacobian_x(x, self.path(t)[0])

    def derivative_t(self, x, t):
        p, dp = self.path(t)
        return self.family.jacobian_p(x, p) @ np.atleast_1d(dp)


def total_degree_start_system(degrees, max_paths: int = 100_000
                              ) -> tuple[PolynomialSystem, np.ndarray]:
    """G_i(x) = x_i^{d_i} - 1 and its prod(d_i) roots (rows of the returned array).

    Raises
    ------
    InvalidInputError
        If some degree is < 1 or there are more than ``max_paths`` start roots.
    """
    d = np.asarray(degrees, dtype=int)
    if d.ndim != 1 or d.size == 0 or np.any(d < 1):
        raise InvalidInputError(f"degrees must be positive integers, got {list(degrees)}")
    total = int(np.prod(d))
    if total > max_paths:
        raise InvalidInputError(f"total degree {total} exceeds max_paths = {max_paths}")

    def residual(x):
        return x ** d - 1.0

    def jacobian(x):
        return np.diag(d * x ** (d - 1))

    g = PolynomialSystem(residual, jacobian, d.size, d.size, degrees=tuple(int(v) for v in d),
                         is_real=True, name="x_i^d_i - 1")
    roots = [np.exp(2j * np.pi * np.arange(k) / k) for k in d]
    starts = np.array(list(itertools.product(*roots)), dtype=complex)
    return g, starts
