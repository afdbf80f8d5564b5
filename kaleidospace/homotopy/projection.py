r"""Projection of a point onto M_N or onto a fibre :math:`\pi_c^{-1}(c)`: the one home.

A point :math:`x_0` near the solution set of (eq:DH) (c free: :math:`\mathcal M_N`; c fixed: a
fibre) is moved onto it by the minimum-norm Newton / Gauss-Newton corrector of
:mod:`kaleidospace.homotopy.newton`, which converges quadratically to a nearby point of a smooth
solution manifold (Ben-Israel 1966; Allgower & Georg 2003, section 3.3). The steps come from
:func:`min_norm_stepper`: from :data:`DENSE_BELOW` hinges on, the banded + bordered O(N)
augmented solve of :class:`kaleidospace.homotopy.linalg.AugmentedSolver` (the Jacobian's values
filled in place into a fixed pattern, one workspace per projection, no sparse matrix built per
step); below it the dense Jacobian and LAPACK least squares, which are as fast there
(``benchmarks/bench_extreme.py`` measures the crossover).

Every projection returns a :class:`ProjectionResult` (status = the Newton return code; a
linear solve that raised ``LinAlgError`` is reported as ``singular``), never ``None``.

Examples
--------
>>> import numpy as np
>>> from kaleidospace.moduli.equations import KaleidocycleEquations
>>> from kaleidospace.numerics import random_hinges
>>> eq = KaleidocycleEquations(8, "anti", c=0.2)
>>> p = project(eq, random_hinges(8, np.random.default_rng(1)).ravel())
>>> p.success, p.residual < 1e-13
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..moduli.configuration import Configuration
from ..moduli.equations import KaleidocycleEquations
from ..moduli.validation import check_finite_array, check_n
from ..results import DETAIL, PRIVATE, Result
from .linalg import DENSE_FALLBACK_MAX, augmented_solver, dense_min_norm, min_norm_steps
from .newton import NewtonCode, NewtonOptions, newton, newton_many

__all__ = ["ProjectionResult", "project", "project_many", "project_configuration",
           "MinNormStepper", "min_norm_stepper", "PROJECTION_OPTIONS", "DENSE_BELOW",
           "BATCH_MAX_N"]

#: default Newton options of a projection (a random start needs more than 30 iterations)
PROJECTION_OPTIONS = NewtonOptions(atol=1e-13, max_iters=50)
#: below this N the Newton steps use the dense Jacobian (measured crossover: the structured
#: solve is as fast at N = 8 and faster from N = 10 on)
DENSE_BELOW = 10
#: :func:`project_many` runs its starts together (stacked dense Jacobians, batched QR) up to
#: this N and one by one (:func:`project`, O(N) banded steps) beyond it (the crossover measured
#: by ``benchmarks/bench_projections.py``: 2.3-4.8x at N = 6..9, 1.3-1.5x at N = 20, 1.0x at 30)
BATCH_MAX_N = 24


@dataclass
class ProjectionResult(Result):
    """A point moved onto the solution set of ``equations`` (a KaleidocycleEquations).

    ``x`` the unknowns reached (of the equations' form), ``residual`` max |F(x)|,
    ``distance`` = ||x - x0||, ``iterations`` Newton steps, ``history`` the residuals.
    ``status`` is a :class:`~kaleidospace.homotopy.newton.NewtonCode`.
    """

    x: np.ndarray = field(metadata=DETAIL)
    residual: float
    distance: float
    iterations: int
    history: list[float] = field(default_factory=list)
    equations: KaleidocycleEquations | None = field(default=None, metadata=PRIVATE)

    def hinges(self) -> np.ndarray:
        """The hinges (N, 3) of the point reached."""
        return self.equations.split(self.x)[0]

    def c(self) -> float:
        """The torsion cosine of the point reached (the fixed c of a fibre)."""
        return float(np.real(self.equations.split(self.x)[1]))

    def configuration(self, unit_tol: float = 1e-8) -> Configuration:
        """The point reached as a :class:`Configuration` (real, unit hinges to ``unit_tol``)."""
        return Configuration(np.real(self.hinges()), self.equations.orientation, unit_tol)


class MinNormStepper:
    """The minimum-norm Newton step of one form as a callable ``step(x, rhs) -> dx`` (J(x) dx =
    rhs, minimum norm), for :func:`~kaleidospace.homotopy.newton.newton`'s ``step``.

    ``dense``: True: the dense Jacobian and LAPACK least squares; False: the O(N) banded +
    bordered augmented solve with its own reused workspaces (``refine`` steps of iterative
    refinement; 0 inside Newton, whose next step corrects the round-off of this one; when the
    banded core is exactly singular, e.g. at a degenerate configuration, that step falls back
    to dense least squares); None: dense below :data:`DENSE_BELOW` hinges. Real or complex.
    """

    def __init__(self, eq: KaleidocycleEquations, dense: bool | None = None, refine: int = 0):
        self.eq = eq
        self.dense = eq.n < DENSE_BELOW if dense is None else bool(dense)
        self.solver = None if self.dense else augmented_solver(eq, refine=refine)

    def __call__(self, x: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        if self.solver is not None:
            try:
                if self.solver.refine:
                    self.solver.factor(self.eq.jacobian_values(x))
                    return self.solver.min_norm(rhs)
                return self.solver.factor(self.eq.jacobian_values(x), rhs)
            except np.linalg.LinAlgError:
                if self.eq.n_unknowns > DENSE_FALLBACK_MAX:
                    raise
        return dense_min_norm(self.eq.jacobian_dense(x), rhs)


def min_norm_stepper(eq: KaleidocycleEquations, dense: bool | None = None,
                     refine: int = 0) -> MinNormStepper:
    """A :class:`MinNormStepper` of ``eq`` (see there)."""
    return MinNormStepper(eq, dense, refine)


def project(eq: KaleidocycleEquations, x0: np.ndarray,
            options: NewtonOptions | None = None, *,
            dense: bool | None = None,
            stepper: MinNormStepper | None = None,
            f0: np.ndarray | None = None) -> ProjectionResult:
    """Minimum-norm Newton from ``x0`` (unknowns of ``eq``'s form) onto {F = 0}.

    Parameters
    ----------
    eq : KaleidocycleEquations
        Full or gauge form, c free (M_N) or fixed (a fibre). Real or complex ``x0``.
    options : NewtonOptions
        Default :data:`PROJECTION_OPTIONS` (atol 1e-13, 50 iterations).
    dense : bool, optional
        Force the dense (True) or the structured banded + bordered (False) linear algebra;
        default: dense below :data:`DENSE_BELOW` hinges (see :func:`min_norm_stepper`).
    stepper : MinNormStepper, optional
        A stepper of ``eq`` to reuse (its workspaces), e.g. across the projections of an
        ascent; overrides ``dense``.
    f0 : ndarray, optional
        F(x0) when the caller has it already (:func:`~kaleidospace.homotopy.newton.newton`).
    """
    opt = options or PROJECTION_OPTIONS
    x0 = np.asarray(x0)
    step = stepper if stepper is not None else MinNormStepper(eq, dense)
    use_dense = step.dense
    try:
        res = newton(eq.residual, None, x0, opt, step=step, f0=f0)
    except (np.linalg.LinAlgError, FloatingPointError):
        return ProjectionResult(x=x0.copy(), residual=float("inf"), distance=float("nan"),
                                iterations=0, equations=eq, status=NewtonCode.SINGULAR,
                                message="the linear solve of a Newton step failed",
                                method=_method(use_dense))
    return ProjectionResult(x=res.x, residual=float(res.residual),
                            distance=float(np.linalg.norm(res.x - x0)),
                            iterations=int(res.iterations), history=list(res.history),
                            equations=eq, status=res.code,
                            message="" if res.success else f"Newton ended with {res.code.value}",
                            method=_method(use_dense))


def project_many(eq: KaleidocycleEquations, x0: np.ndarray,
                 options: NewtonOptions | None = None, *,
                 c: np.ndarray | None = None) -> list[ProjectionResult]:
    """:func:`project` of every row of ``x0`` (K, n_unknowns): the same minimum-norm Newton
    iteration and return codes per start (:func:`~kaleidospace.homotopy.newton.newton_many`),
    the starts run together (one stacked evaluation and one batched QR solve per iteration,
    :func:`~kaleidospace.homotopy.linalg.min_norm_steps`) up to :data:`BATCH_MAX_N` hinges, one
    by one beyond. The points reached agree with K calls of :func:`project` to round-off.

    ``c`` (K,): start k is projected onto the fibre at ``c[k]`` (a fixed-c ``eq``; its own c is
    then ignored); each result's ``equations`` is the form at its c.
    """
    opt = options or PROJECTION_OPTIONS
    x0 = np.asarray(x0)
    if x0.ndim != 2 or x0.shape[1] != eq.n_unknowns:
        raise InvalidInputError(f"starts must have shape (K, {eq.n_unknowns}), got "
                                f"{x0.shape}")
    eqs = [eq] * x0.shape[0]
    if c is not None:
        if eq.c_free:
            raise InvalidInputError("per-start c needs a fixed-c form of the equations")
        cs = np.asarray(c, dtype=float)
        if cs.shape != (x0.shape[0],):
            raise InvalidInputError(f"c must have shape ({x0.shape[0]},), got {cs.shape}")
        eqs = [KaleidocycleEquations(eq.n, eq.orientation, c=float(v), gauge=eq.gauge)
               for v in cs]
    if eq.n > BATCH_MAX_N:
        return [project(e, x, opt) for e, x in zip(eqs, x0, strict=True)]
    cs = None if c is None else np.array([e.c for e in eqs])

    def evaluate(xs: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (eq.residual(xs, c=None if cs is None else cs[idx]), eq.jacobian_dense(xs))

    method = ("minimum-norm Newton / Gauss-Newton (starts batched: dense least squares by "
              "QR, SVD near rank deficiency)")
    out = []
    for e, x, r in zip(eqs, x0, newton_many(evaluate, x0, opt, step=min_norm_steps),
                       strict=True):
        out.append(ProjectionResult(
            x=r.x, residual=float(r.residual), distance=float(np.linalg.norm(r.x - x)),
            iterations=int(r.iterations), history=list(r.history), equations=e,
            status=r.code, message="" if r.success else f"Newton ended with {r.code.value}",
            method=method))
    return out


def _method(dense: bool) -> str:
    solve = "dense least squares" if dense else "O(N) banded + bordered augmented solve"
    return f"minimum-norm Newton / Gauss-Newton ({solve})"


def project_configuration(hinges: np.ndarray, orientation: str, c: float | None = None,
                          options: NewtonOptions | None = None) -> ProjectionResult:
    """Project hinges (N, 3) onto M_N^{orientation} (``c=None``: c free, started from the mean
    of <b_n, b_{n+1}>) or onto the fibre at ``c``."""
    b = check_finite_array(hinges, "hinges")
    if b.ndim != 2 or b.shape[1] != 3:
        raise InvalidInputError(f"hinges must have shape (N, 3), got shape {b.shape}")
    eq = KaleidocycleEquations(check_n(b.shape[0]), orientation, c=c)
    return project(eq, eq.join(b), options)
