r"""Polynomial systems for the continuation engine: residual + Jacobian, real or complex.

A :class:`PolynomialSystem` is a callable :math:`F:\mathbb C^n \to \mathbb C^m` with a dense
Jacobian, the sizes and (optionally) the total degree of every equation, which the total-degree
start systems of :mod:`kaleidospace.homotopy.homotopies` need. A :class:`ParametricSystem`
:math:`F(x; p)` additionally exposes :math:`\partial F / \partial p`, for parameter homotopies
and monodromy. Both are built from a
:class:`~kaleidospace.moduli.equations.KaleidocycleEquations` (the O(N) evaluator), from a
:class:`~kaleidospace.moduli.system.KaleidocycleSystem` (sympy, lambdified for complex numpy)
or from plain sympy expressions. Linear slices :math:`A x = a` (random complex affine slices of a
positive-dimensional set) and randomisations :math:`R F` ("squaring up", Sommese & Wampler,
*The Numerical Solution of Systems of Polynomials*, 2005, section 13.5) are further systems.

Model: HomotopyContinuation.jl's ``System`` / ``AbstractSystem`` (one concept per module).

Examples
--------
>>> import numpy as np
>>> import sympy
>>> x, y = sympy.symbols("x y")
>>> F = PolynomialSystem.from_sympy([x**2 - 1, y**2 - 4], [x, y])
>>> F.degrees, F.n_unknowns, F.n_equations
((2, 2), 2, 2)
>>> bool(np.allclose(F(np.array([1.0, -2.0])), 0))
True
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from .compiled import (
    BatchSystem,
    LoopedBatch,
    RandomizedBatch,
    SlicedBatch,
    compile_polynomials,
)

__all__ = ["PolynomialSystem", "ParametricSystem", "numerical_degrees", "random_slice",
           "BatchFamily", "SliceFamily", "MovingSliceFamily", "LoopedFamily"]


def numerical_degrees(residual: Callable[[np.ndarray], np.ndarray], n_unknowns: int,
                      max_degree: int = 16, seed: int = 0) -> tuple[int, ...]:
    """Total degree of every component of a polynomial map, from its restriction to a line.

    ``f(x0 + s v)`` is a univariate polynomial in ``s`` of degree ``deg f`` for a generic line;
    sampling it on ``max_degree + 1`` roots of unity and taking the discrete Fourier transform
    gives its coefficients, and the last nonzero coefficient gives the degree.
    """
    rng = np.random.default_rng(seed)
    x0 = rng.normal(size=n_unknowns) + 1j * rng.normal(size=n_unknowns)
    v = rng.normal(size=n_unknowns) + 1j * rng.normal(size=n_unknowns)
    k = max_degree + 1
    s = np.exp(2j * np.pi * np.arange(k) / k)
    vals = np.array([np.asarray(residual(x0 + si * v), dtype=complex) for si in s])
    coef = np.fft.fft(vals, axis=0) / k  # coefficient of s^j in row j (aliased beyond k)
    scale = np.abs(coef).max(axis=0)
    scale[scale == 0] = 1.0
    nonzero = np.abs(coef) > 1e-9 * scale
    deg = [int(np.nonzero(col)[0].max()) if col.any() else 0 for col in nonzero.T]
    return tuple(deg)


def random_slice(n_unknowns: int, codim: int, rng: np.random.Generator,
                 point: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Random complex affine slice ``A x = a`` of codimension ``codim`` (through ``point``)."""
    a_mat = (rng.normal(size=(codim, n_unknowns)) + 1j * rng.normal(size=(codim, n_unknowns)))
    a_mat /= np.linalg.norm(a_mat, axis=1, keepdims=True)
    if point is None:
        a_vec = rng.normal(size=codim) + 1j * rng.normal(size=codim)
    else:
        a_vec = a_mat @ point
    return a_mat, a_vec


@dataclass
class PolynomialSystem:
    """A polynomial map F: C^n -> C^m with Jacobian (dense).

    Attributes
    ----------
    residual : callable x -> (m,)
    jacobian_fn : callable x -> (m, n) dense
    n_unknowns, n_equations : int
    degrees : tuple of int or None
        Total degree of every equation (computed numerically when not given).
    is_real : bool
        True when the coefficients are real (real input gives real output).
    name : str
    variables : list of names (optional)
    batch : BatchSystem or None
        The same map evaluated for K points at once (:mod:`kaleidospace.homotopy.compiled`),
        used by the batched tracker; :meth:`as_batch` falls back to a row-by-row loop.
    """

    residual: Callable[[np.ndarray], np.ndarray]
    jacobian_fn: Callable[[np.ndarray], np.ndarray]
    n_unknowns: int
    n_equations: int
    degrees: tuple[int, ...] | None = None
    is_real: bool = True
    name: str = "system"
    variables: list[str] = field(default_factory=list)
    batch: BatchSystem | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.degrees is None:
            self.degrees = numerical_degrees(self.residual, self.n_unknowns)

    def as_batch(self) -> BatchSystem:
        """The batched evaluator (a row-by-row loop when the system has none)."""
        if self.batch is not None:
            return self.batch
        return LoopedBatch(self.residual, self.jacobian_fn, self.n_unknowns, self.n_equations,
                           self.degrees)

    @classmethod
    def from_batch(cls, batch: BatchSystem, name: str = "batch system",
                   is_real: bool = False, variables: list[str] | None = None
                   ) -> PolynomialSystem:
        """A system whose per-point evaluation is the batched one at K = 1."""

        def residual(x):
            return batch.evaluate(np.asarray(x, dtype=complex)[None, :])[0]

        def jacobian(x):
            return batch.jacobian(np.asarray(x, dtype=complex)[None, :])[0]

        return cls(residual, jacobian, batch.n_unknowns, batch.n_equations,
                   degrees=tuple(batch.degrees), is_real=is_real, name=name,
                   variables=list(variables or []), batch=batch)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(self.residual(x))

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        """Dense Jacobian at ``x``."""
        j = self.jacobian_fn(x)
        return j.toarray() if hasattr(j, "toarray") else np.asarray(j)

    @property
    def is_square(self) -> bool:
        return self.n_unknowns == self.n_equations

    @property
    def bezout_number(self) -> int:
        """Product of the degrees (the number of paths of a total-degree homotopy)."""
        return int(np.prod(self.degrees)) if self.degrees else 1

    # -------------------------------------------------------------- constructors
    @classmethod
    def from_equations(cls, eq, name: str | None = None) -> PolynomialSystem:
        """From a :class:`~kaleidospace.moduli.equations.KaleidocycleEquations` (O(N) evaluator;
        complex input works). Degrees come from :func:`numerical_degrees`."""
        return cls(eq.residual, eq.jacobian_dense, eq.n_unknowns, eq.n_equations,
                   is_real=True, name=name or repr(eq))

    @classmethod
    def from_sympy(cls, expressions: list, variables: list, name: str = "sympy system"
                   ) -> PolynomialSystem:
        """From sympy expressions (= 0) in ``variables``, lambdified for complex numpy input."""
        import sympy  # (imported here: ~0.7 s, not needed by the numeric systems)

        exprs = [sympy.expand(sympy.sympify(e)) for e in expressions]
        variables = list(variables)
        if not variables:
            raise InvalidInputError("from_sympy needs at least one variable")
        jac = sympy.Matrix(exprs).jacobian(variables)
        f = sympy.lambdify([variables], exprs, "numpy")
        j = sympy.lambdify([variables], jac, "numpy")
        m, n = len(exprs), len(variables)

        real = all(all(c.is_real for c in sympy.Poly(e, *variables).coeffs()) for e in exprs)

        def _cast(values, x, shape):
            out = np.array(values, dtype=complex).reshape(shape)
            return out.real if real and not np.iscomplexobj(x) else out

        def residual(x):
            return _cast(f(list(x)), x, (m,))

        def jacobian(x):
            return _cast(j(list(x)), x, (m, n))

        degrees = tuple(int(sympy.Poly(e, *variables).total_degree()) for e in exprs)
        return cls(residual, jacobian, n, m, degrees=degrees, is_real=real, name=name,
                   variables=[str(v) for v in variables],
                   batch=compile_polynomials(exprs, variables))

    @classmethod
    def from_kaleidocycle_system(cls, system) -> PolynomialSystem:
        """From a :class:`~kaleidospace.moduli.system.KaleidocycleSystem` (sympy)."""
        return cls.from_sympy(system.equations, system.variables, name=repr(system))

    # -------------------------------------------------------------- derived systems
    def sliced(self, a_mat: np.ndarray, a_vec: np.ndarray) -> PolynomialSystem:
        """F together with the affine slice equations ``A x - a = 0`` (appended)."""
        a_mat = np.atleast_2d(np.asarray(a_mat))
        a_vec = np.atleast_1d(np.asarray(a_vec))
        if a_mat.shape != (a_vec.size, self.n_unknowns):
            raise InvalidInputError(f"slice matrix must have shape ({a_vec.size}, "
                                    f"{self.n_unknowns}), got {a_mat.shape}")

        def residual(x):
            return np.concatenate([self(x), a_mat @ x - a_vec])

        def jacobian(x):
            return np.vstack([self.jacobian(x), a_mat])

        return PolynomialSystem(residual, jacobian, self.n_unknowns,
                                self.n_equations + a_vec.size,
                                degrees=tuple(self.degrees) + (1,) * a_vec.size,
                                is_real=self.is_real and not np.iscomplexobj(a_mat),
                                name=f"{self.name} + {a_vec.size} slice(s)",
                                variables=self.variables,
                                batch=SlicedBatch(self.as_batch(), a_mat, a_vec))

    def randomized(self, k: int, rng: np.random.Generator) -> PolynomialSystem:
        """Square up to ``k`` equations: g = [I | R] f on f sorted by degree, descending.

        The degree of g_i equals that of f_i (the folded-in equations have lower or equal
        degree), so the Bezout number of g is the product of the ``k`` largest degrees;
        the solution set of g contains that of F, with the same components of dimension
        ``n - k`` (Bertini's randomisation; Sommese & Wampler 2005, Thm 13.5.1).
        """
        if not 0 < k <= self.n_equations:
            raise InvalidInputError(f"cannot randomize {self.n_equations} equations to {k}")
        order = np.argsort(-np.asarray(self.degrees), kind="stable")
        rest = self.n_equations - k
        r = rng.normal(size=(k, rest)) + 1j * rng.normal(size=(k, rest))
        mat = np.zeros((k, self.n_equations), dtype=complex)
        mat[np.arange(k), order[:k]] = 1.0
        mat[:, order[k:]] = r / np.sqrt(max(rest, 1))
        deg = tuple(int(self.degrees[i]) for i in order[:k])

        def residual(x):
            return mat @ self(x)

        def jacobian(x):
            return mat @ self.jacobian(x)

        return PolynomialSystem(residual, jacobian, self.n_unknowns, k, degrees=deg,
                                is_real=False, name=f"randomized({self.name}, {k})",
                                variables=self.variables,
                                batch=RandomizedBatch(self.as_batch(), mat, deg))

    def __repr__(self) -> str:
        return (f"PolynomialSystem({self.name!r}: {self.n_unknowns} unknowns, "
                f"{self.n_equations} equations, degrees {self.degrees})")


@dataclass
class ParametricSystem:
    """A family F(x; p) with Jacobians in x and in the parameters p.

    Attributes
    ----------
    residual : callable (x, p) -> (m,)
    jacobian_x : callable (x, p) -> (m, n) dense
    jacobian_p : callable (x, p) -> (m, k) dense
    n_unknowns, n_equations, n_parameters : int
    name : str
    batch : BatchFamily or None
        The family evaluated for K (point, parameter) pairs at once; :meth:`as_batch` falls
        back to a row-by-row loop.
    """

    residual: Callable
    jacobian_x: Callable
    jacobian_p: Callable
    n_unknowns: int
    n_equations: int
    n_parameters: int
    name: str = "parametric system"
    batch: BatchFamily | None = field(default=None, repr=False, compare=False)

    def as_batch(self) -> BatchFamily:
        """The batched family (a row-by-row loop when there is none)."""
        return self.batch if self.batch is not None else LoopedFamily(self)

    def at(self, p: np.ndarray) -> PolynomialSystem:
        """The member F(.; p) as a :class:`PolynomialSystem`."""
        p = np.atleast_1d(np.asarray(p))
        return PolynomialSystem(lambda x: self.residual(x, p), lambda x: self.jacobian_x(x, p),
                                self.n_unknowns, self.n_equations, is_real=not np.iscomplexobj(p),
                                name=f"{self.name} at p = {p}")

    @classmethod
    def kaleidocycle_c(cls, n: int, orientation: str, gauge: bool = False) -> ParametricSystem:
        """(eq:DH) with c as the parameter: F(x; c) of the fibre pi_c^{-1}(c).

        Evaluated through the c-free :class:`KaleidocycleEquations`, so complex c works.
        """
        from ..moduli.equations import KaleidocycleEquations

        eq = KaleidocycleEquations(n, orientation, c=None, gauge=gauge)

        def residual(x, p):
            return eq.residual(np.concatenate([x, np.atleast_1d(p)[:1]]))

        def jac_x(x, p):
            return eq.jacobian_dense(np.concatenate([x, np.atleast_1d(p)[:1]]))[:, :-1]

        col = eq.c_column()[:, None]

        def jac_p(x, p):
            return col

        return cls(residual, jac_x, jac_p, eq.n_unknowns - 1, eq.n_equations, 1,
                   name=f"(eq:DH) N={n} {orientation} c-parametric"
                   + (" gauge" if gauge else ""))

    @classmethod
    def slice_family(cls, system: PolynomialSystem, a_mat: np.ndarray) -> ParametricSystem:
        """F(x) = 0, A x = a with the slice constants ``a`` as the parameters (monodromy)."""
        a_mat = np.atleast_2d(np.asarray(a_mat))
        d = a_mat.shape[0]
        jp = np.vstack([np.zeros((system.n_equations, d)), -np.eye(d)])

        def residual(x, p):
            return np.concatenate([system(x), a_mat @ x - p])

        def jac_x(x, p):
            return np.vstack([system.jacobian(x), a_mat])

        return cls(residual, jac_x, lambda x, p: jp, system.n_unknowns,
                   system.n_equations + d, d, name=f"slices of {system.name}",
                   batch=SliceFamily(system.as_batch(), a_mat))


class BatchFamily:
    """Interface of a batched family F(x; p): rows of X (K, n) with parameters P (K, k)."""

    n_unknowns: int
    n_equations: int
    n_parameters: int

    def evaluate(self, X: np.ndarray, P: np.ndarray) -> np.ndarray:
        """F(x_k; p_k): (K, m)."""
        raise NotImplementedError

    def evaluate_and_jacobian(self, X: np.ndarray, P: np.ndarray
                              ) -> tuple[np.ndarray, np.ndarray]:
        """F and dF/dx: (K, m), (K, m, n)."""
        raise NotImplementedError

    def parameter_derivative(self, X: np.ndarray, P: np.ndarray, dP: np.ndarray
                             ) -> np.ndarray:
        """(dF/dp) dp at every row: (K, m)."""
        raise NotImplementedError


class SliceFamily(BatchFamily):
    """F(x) = 0, A x = p: the slice constants p are the parameters (moving slices)."""

    def __init__(self, base: BatchSystem, a_mat: np.ndarray):
        self.base = base
        self.a_mat = np.atleast_2d(np.asarray(a_mat, dtype=complex))
        self.n_unknowns = base.n_unknowns
        self.n_parameters = self.a_mat.shape[0]
        self.n_equations = base.n_equations + self.n_parameters

    def evaluate(self, X, P):
        X = np.asarray(X, dtype=complex)
        return np.concatenate([self.base.evaluate(X), X @ self.a_mat.T - P], axis=1)

    def evaluate_and_jacobian(self, X, P):
        X = np.asarray(X, dtype=complex)
        f, j = self.base.evaluate_and_jacobian(X)
        jl = np.broadcast_to(self.a_mat, (X.shape[0],) + self.a_mat.shape)
        return (np.concatenate([f, X @ self.a_mat.T - P], axis=1),
                np.concatenate([j, jl], axis=1))

    def parameter_derivative(self, X, P, dP):
        return np.concatenate([np.zeros((X.shape[0], self.base.n_equations), dtype=complex),
                               -np.asarray(dP, dtype=complex)], axis=1)


class MovingSliceFamily(BatchFamily):
    """F(x) = 0, A x = a with the whole slice (A, a) as parameters: p = (vec(A), a), A of shape
    (d, n) row-major. Monodromy loops through random complex slices (A_i, a_i)."""

    def __init__(self, base: BatchSystem, d: int):
        self.base = base
        self.d = int(d)
        self.n_unknowns = base.n_unknowns
        self.n_parameters = self.d * (self.n_unknowns + 1)
        self.n_equations = base.n_equations + self.d

    @staticmethod
    def pack(a_mat: np.ndarray, a_vec: np.ndarray) -> np.ndarray:
        """The parameter vector of the slice A x = a."""
        return np.concatenate([np.asarray(a_mat, complex).ravel(), np.asarray(a_vec, complex)])

    def _split(self, P):
        P = np.asarray(P, dtype=complex)
        dn = self.d * self.n_unknowns
        return P[:, :dn].reshape(-1, self.d, self.n_unknowns), P[:, dn:]

    def _slices(self, X, P):
        a_mat, a_vec = self._split(P)
        return np.einsum("kdn,kn->kd", a_mat, X) - a_vec, a_mat

    def evaluate(self, X, P):
        X = np.asarray(X, dtype=complex)
        return np.concatenate([self.base.evaluate(X), self._slices(X, P)[0]], axis=1)

    def evaluate_and_jacobian(self, X, P):
        X = np.asarray(X, dtype=complex)
        f, j = self.base.evaluate_and_jacobian(X)
        sl, a_mat = self._slices(X, P)
        return np.concatenate([f, sl], axis=1), np.concatenate([j, a_mat], axis=1)

    def parameter_derivative(self, X, P, dP):
        da_mat, da_vec = self._split(dP)
        d_sl = np.einsum("kdn,kn->kd", da_mat, np.asarray(X, dtype=complex)) - da_vec
        return np.concatenate([np.zeros((len(X), self.base.n_equations), dtype=complex), d_sl],
                              axis=1)


class LoopedFamily(BatchFamily):
    """A per-point :class:`ParametricSystem` evaluated row by row (the slow fallback)."""

    def __init__(self, family: ParametricSystem):
        self.family = family
        self.n_unknowns, self.n_equations = family.n_unknowns, family.n_equations
        self.n_parameters = family.n_parameters

    def evaluate(self, X, P):
        return np.array([np.asarray(self.family.residual(x, p), dtype=complex)
                         for x, p in zip(X, P, strict=True)]).reshape(len(X), -1)

    def evaluate_and_jacobian(self, X, P):
        jac = np.array([np.asarray(self.family.jacobian_x(x, p), dtype=complex)
                        for x, p in zip(X, P, strict=True)])
        return self.evaluate(X, P), jac.reshape(len(X), self.n_equations, self.n_unknowns)

    def parameter_derivative(self, X, P, dP):
        return np.array([np.asarray(self.family.jacobian_p(x, p), dtype=complex)
                         @ np.atleast_1d(d) for x, p, d in zip(X, P, dP, strict=True)]
                        ).reshape(len(X), self.n_equations)
