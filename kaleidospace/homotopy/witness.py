r"""Witness sets of positive-dimensional solution sets: slices, monodromy, trace test.

A witness set of a pure d-dimensional component :math:`Z \subset V(F)` is
:math:`(F, L, Z \cap L)` with :math:`L = \{A x = a\}` a random complex affine slice of
codimension d; :math:`|Z \cap L| = \deg Z` (Sommese & Wampler 2005, chapter 13). Here:

1. slice F by a random complex :math:`L` and square up by randomisation when
   :math:`m > n - d` (:meth:`PolynomialSystem.randomized`);
2. witness points: by the total-degree homotopy of the square sliced system
   (``method='total_degree'``, every component's points) or by Newton from random complex
   starts followed by monodromy in the slice constants :math:`a`
   (``method='monodromy'``: the points of the irreducible component through the seed point);
3. the **linear trace test** certifies completeness: along the parallel slices
   :math:`A x = a + s v` the sum of the witness points is an affine function of s exactly when
   the set is a union of complete witness sets of components (Sommese, Verschelde, Wampler,
   *Symmetric functions applied to decomposing solution sets*, SIAM J. Numer. Anal. 40, 2002);
   the residual is :math:`|\mathrm{tr}(1) - 2\,\mathrm{tr}(0) + \mathrm{tr}(-1)|` relative to
   :math:`|\mathrm{tr}(0)|`.

:func:`kaleidocycle_fibre_system` builds the fibre :math:`\pi_c^{-1}(c)` of (eq:DH) modulo
O(3): gauge :math:`b_0 = e_3`, and :math:`b_1 = (\sqrt{1 - c^2}, 0, c)` pinned (default) — in the
complex fibre the gauge :math:`b_{1,y} = 0` leaves :math:`b_{1,x} = \pm\sqrt{1-c^2}`, two copies
of the quotient exchanged by the rotation by :math:`\pi` about :math:`e_3`, so pinning
:math:`b_1` fully keeps one copy. This is the pinning of the Bertini book example BricardSixR
(:math:`z_1 = e_1`, :math:`z_6 = e_3` at c = 0: two consecutive hinges pinned).

Examples
--------
>>> import sympy
>>> from kaleidospace.homotopy.systems import PolynomialSystem
>>> x, y, z = sympy.symbols("x y z")
>>> F = PolynomialSystem.from_sympy([x**2 + y**2 + z**2 - 1, x*y - z], [x, y, z])
>>> W = witness_set(F, 1, method="total_degree", seed=0)
>>> W.degree, W.trace_test_passed
(4, True)
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from .homotopies import ParameterHomotopy
from .monodromy import MonodromyOptions, monodromy_solve
from .newton import NewtonOptions, newton
from .systems import ParametricSystem, PolynomialSystem, random_slice
from .tracker import TrackerOptions, solve_total_degree, track, unique_points

__all__ = ["WitnessSet", "witness_set", "trace_test", "kaleidocycle_fibre_system",
           "TRACE_TOL"]

#: relative trace-test residual below which the witness set counts as complete
TRACE_TOL = 1e-8


@dataclass
class WitnessSet:
    """A witness set: ``points`` = Z cap {A x = a}; ``degree`` = their number.

    ``trace_test_residual`` and ``trace_test_passed`` (residual < ``trace_tol``) certify
    completeness; ``max_residual`` is max |F| over the points (the unrandomized system).
    """

    system: PolynomialSystem
    dimension: int
    slice_matrix: np.ndarray
    slice_constants: np.ndarray
    points: list[np.ndarray]
    trace_test_residual: float
    trace_test_passed: bool
    max_residual: float
    method: str
    seed: int | None
    seconds: float
    trace_tol: float = TRACE_TOL
    details: dict = field(default_factory=dict)

    @property
    def degree(self) -> int:
        return len(self.points)

    def to_dict(self) -> dict:
        return {"dimension": self.dimension, "degree": self.degree,
                "trace_test": {"residual": self.trace_test_residual,
                               "passed": self.trace_test_passed, "tol": self.trace_tol},
                "max_residual": self.max_residual, "method": self.method, "seed": self.seed,
                "seconds": self.seconds, "system": self.system.name,
                "n_unknowns": self.system.n_unknowns, "n_equations": self.system.n_equations,
                "details": self.details}


def _square_sliced(system: PolynomialSystem, dimension: int, rng: np.random.Generator
                   ) -> PolynomialSystem:
    """F squared up to n - d equations (identity when already of that size)."""
    k = system.n_unknowns - dimension
    if system.n_equations < k:
        raise InvalidInputError(f"{system.n_equations} equations cannot cut out a "
                                f"{dimension}-dimensional set in C^{system.n_unknowns}")
    return system if system.n_equations == k else system.randomized(k, rng)


def trace_test(system: PolynomialSystem, a_mat: np.ndarray, a_vec: np.ndarray,
               points: list[np.ndarray], rng: np.random.Generator,
               options: TrackerOptions | None = None) -> tuple[float, bool, int]:
    """Linear trace test of witness ``points`` of the square ``system`` on ``A x = a``.

    Returns (relative residual, passed, number of failed paths); a failed path fails the test.
    """
    if not points:
        return float("nan"), False, 0
    v = rng.normal(size=a_vec.size) + 1j * rng.normal(size=a_vec.size)
    v *= 0.5 * (1 + np.linalg.norm(a_vec)) / np.linalg.norm(v)
    fam = ParametricSystem.slice_family(system, a_mat)
    traces, failed = [], 0
    for s in (1.0, -1.0):
        hom = ParameterHomotopy(fam, a_vec, a_vec + s * v)
        tot = np.zeros(system.n_unknowns, dtype=complex)
        for x in points:
            r = track(hom, x, 1.0, 0.0, options)
            failed += not r.success
            tot += r.solution
        traces.append(tot)
    tr0 = np.sum(points, axis=0)
    resid = float(np.linalg.norm(traces[0] - 2 * tr0 + traces[1])
                  / max(1.0, np.linalg.norm(tr0), np.linalg.norm(traces[0] - traces[1])))
    return resid, bool(failed == 0 and resid < TRACE_TOL), failed


def _seed_points(sliced: PolynomialSystem, rng: np.random.Generator, attempts: int,
                 accept, scale: float = 1.0) -> list[np.ndarray]:
    """A point of V(F) on the slice that is a regular solution of the square sliced system
    (so it lies on a component of the expected dimension), by Newton from random starts."""
    for _ in range(attempts):
        x0 = scale * (rng.normal(size=sliced.n_unknowns) + 1j * rng.normal(size=sliced.n_unknowns))
        r = newton(sliced, sliced.jacobian, x0, NewtonOptions(atol=1e-12, max_iters=60))
        if not (r.success and accept(r.x)):
            continue
        if np.linalg.cond(sliced.jacobian(r.x)) < 1e10:
            return [r.x]
    return []


def witness_set(system: PolynomialSystem, dimension: int, seed: int | None = 0,
                method: str = "monodromy", start_points: list[np.ndarray] | None = None,
                tracker_options: TrackerOptions | None = None,
                monodromy_options: MonodromyOptions | None = None,
                residual_tol: float = 1e-8, newton_attempts: int = 50,
                max_rounds: int = 8) -> WitnessSet:
    """Witness set of the ``dimension``-dimensional part of V(system).

    Parameters
    ----------
    system : PolynomialSystem
        m equations in n unknowns.
    dimension : int
        d >= 0 (d = 0: the slice is empty and the witness points are the isolated solutions
        found; the trace test does not apply and is reported as passed when all paths succeed).
    seed : int
        Seed of the slice, the randomisation, the Newton starts and the loops.
    method : {'monodromy', 'total_degree'}
        ``monodromy``: the irreducible component through a seed point: the first of
        ``start_points`` (a point of V(F); the random slice is then taken through it) or a
        regular point found by Newton from random complex starts. ``total_degree``: all
        d-dimensional components (endpoints on higher-dimensional components are
        ill-conditioned and not counted; no further junk removal is done).
    residual_tol : float
        Witness points must satisfy max |F| <= residual_tol.
    max_rounds : int
        ``monodromy``: rounds of loops (each until ``stop_after`` loops bring nothing new)
        run until the trace test passes (default 8: for the N = 7 generic fibre, degree 14,
        one seed in six needed 8 rounds; rounds after a passed trace test are not run).

    Returns
    -------
    WitnessSet
    """
    if method not in ("monodromy", "total_degree"):
        raise InvalidInputError(f"method must be 'monodromy' or 'total_degree', got {method!r}")
    if not 0 <= dimension < system.n_unknowns:
        raise InvalidInputError(f"dimension must be in [0, {system.n_unknowns}), "
                                f"got {dimension}")
    tic = time.perf_counter()
    rng = np.random.default_rng(seed)
    topt = tracker_options or TrackerOptions()
    square = _square_sliced(system, dimension, rng)
    point = None if not start_points else np.asarray(start_points[0], complex)
    a_mat, a_vec = random_slice(system.n_unknowns, dimension, rng, point=point)
    sliced = square.sliced(a_mat, a_vec) if dimension else square
    details: dict = {}

    def on_f(x):
        return float(np.max(np.abs(system(x)))) <= residual_tol

    if method == "total_degree":
        sol = solve_total_degree(sliced, topt, seed=int(rng.integers(2 ** 31)))
        pts = [x for x in sol.solutions if on_f(x)]
        details["total_degree"] = {"paths": sol.bezout_number, "return_codes": sol.counts()}
        label = "witness set: slice + total-degree homotopy"
    else:
        seeds = [point] if point is not None else _seed_points(sliced, rng, newton_attempts, on_f)
        if not seeds:
            return WitnessSet(system, dimension, a_mat, a_vec, [], float("nan"), False,
                              float("nan"), "monodromy (no seed point found)", seed,
                              time.perf_counter() - tic, details={"newton_attempts":
                                                                  newton_attempts})
        mopt = monodromy_options or MonodromyOptions(tracker=TrackerOptions.preset("fast"))
        if dimension:
            fam = ParametricSystem.slice_family(square, a_mat)
            p0 = a_vec
        else:
            raise InvalidInputError("method 'monodromy' needs dimension >= 1 here; for "
                                    "isolated solutions use monodromy_solve over a parameter")
        # monodromy until the trace test certifies the set (at most ``max_rounds`` rounds)
        pts, rounds = seeds, []
        for _ in range(max_rounds):
            mono = monodromy_solve(fam, p0, pts, mopt, seed=int(rng.integers(2 ** 31)),
                                   accept=on_f)
            pts = unique_points(mono.solutions, 1e-7)
            rounds.append(mono.to_dict())
            resid, passed, failed = trace_test(square, a_mat, a_vec, pts, rng, topt)
            if passed:
                break
        details["monodromy"] = rounds
        label = "witness set: slice + Newton seed + monodromy in the slice constants"
    pts = unique_points(pts, 1e-7)
    if dimension and method == "total_degree":
        resid, passed, failed = trace_test(square, a_mat, a_vec, pts, rng, topt)
    if dimension:
        details["trace_test_failed_paths"] = failed
    else:
        resid, passed = 0.0, True
    max_res = max((float(np.max(np.abs(system(x)))) for x in pts), default=float("nan"))
    return WitnessSet(system, dimension, a_mat, a_vec, pts, resid, passed, max_res, label,
                      seed, time.perf_counter() - tic, details=details)


def _dense_full_jacobian(b: np.ndarray, sign: int) -> np.ndarray:
    """Dense Jacobian of the full c-free (eq:DH) at hinges ``b`` (for small N; the same
    entries as :meth:`KaleidocycleEquations.jacobian`, without building a sparse matrix)."""
    n = b.shape[0]
    nxt = np.roll(b, -1, axis=0)
    nxt[-1] = sign * b[0]
    prv = np.roll(b, 1, axis=0)
    prv[0] = sign * b[-1]
    jac = np.zeros((2 * n + 3, 3 * n + 1), dtype=b.dtype)
    h = np.arange(n)
    c3 = 3 * h[:, None] + np.arange(3)
    jac[h[:, None], c3] = 2 * b
    jac[n + h[:, None], c3] += nxt
    coef = np.where(h == n - 1, sign, 1.0)[:, None] * b
    jac[n + h[:, None], c3[(h + 1) % n]] += coef
    jac[n + h, 3 * n] = -1.0

    def cross_mats(v):
        z = np.zeros_like(v[:, 0])
        return np.stack([np.stack([z, -v[:, 2], v[:, 1]], -1),
                         np.stack([v[:, 2], z, -v[:, 0]], -1),
                         np.stack([-v[:, 1], v[:, 0], z], -1)], -2)

    blocks = cross_mats(nxt) - cross_mats(prv)  # (N, 3, 3): d closure / d b_k
    jac[2 * n: 2 * n + 3, : 3 * n] = blocks.transpose(1, 0, 2).reshape(3, 3 * n)
    return jac


def kaleidocycle_fibre_system(n: int, orientation: str, c: float, pin_b1: bool = True
                              ) -> PolynomialSystem:
    """The fibre pi_c^{-1}(c) of (eq:DH) modulo O(3) as a :class:`PolynomialSystem`.

    Gauge b_0 = e_3, b_{1,y} = 0 (:class:`KaleidocycleEquations` ``gauge=True``); with
    ``pin_b1`` also b_1 = (sqrt(1 - c^2), 0, c), the unknowns being b_2..b_{N-1} (3N - 6) and
    the identically satisfied ``norm_1`` and ``dot_0`` dropped (2N equations). For N = 6,
    c = 0 this is the BricardSixR system (z_1 = e_1, z_6 = e_3).
    """
    from ..moduli.equations import KaleidocycleEquations

    eq = KaleidocycleEquations(n, orientation, c=c, gauge=True)
    if not pin_b1:
        return PolynomialSystem.from_equations(eq, name=f"fibre N={n} {orientation} c={c} "
                                               "gauge b0=e3, b1y=0")
    b1x, b1z = np.sqrt(1.0 - eq.c ** 2), eq.c
    blocks = eq.blocks
    keep = np.ones(eq.n_equations, dtype=bool)
    keep[blocks.norm.start] = False   # norm_1 (norm_0 is already dropped by the gauge)
    keep[blocks.dot.start] = False    # dot_0 = <e_3, b_1> - c

    def full(x):
        return np.concatenate([np.array([b1x, b1z], dtype=np.result_type(x, float)), x])

    def residual(x):
        return eq.residual(full(x))[keep]

    # rows/columns of the full c-free layout: all rows but norm_0, norm_1, dot_0; the
    # columns of b_2..b_{N-1}
    rows = np.nonzero(keep)[0] + 1  # gauge row i is full row i + 1 (norm_0 dropped)
    cols = np.arange(6, 3 * n)

    def jacobian(x):
        b, _ = eq.split(full(x))
        return _dense_full_jacobian(b, eq.sign)[np.ix_(rows, cols)]

    return PolynomialSystem(residual, jacobian, eq.n_unknowns - 2, int(keep.sum()),
                            is_real=True, name=f"fibre N={n} {orientation} c={c} "
                            "b0=e3, b1=(sqrt(1-c^2),0,c) pinned")
