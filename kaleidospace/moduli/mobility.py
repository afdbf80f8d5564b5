r"""Mobility of a linkage at a state: Zariski tangent dimension, real local dimension, counts.

Works for any *quadratic* polynomial system object with ``residual(x)``, ``jacobian(x)`` (dense),
``n_unknowns``, ``orbit_tangent(x)`` (rows: infinitesimal generators of the group action at x)
and ``count()`` (a :class:`~kaleidospace.moduli.linkage.DofCount`) -- the
:class:`~kaleidospace.moduli.linkage.HingedNetwork` and
:class:`~kaleidospace.moduli.linkage.PinJointLinkage` of :mod:`kaleidospace.moduli.linkage`.

Three numbers are kept apart (DESIGN.md, "Three kinds of dimension"):

1. ``zariski_dimension`` = (unknowns) - rank J(x) - dim(orbit at x), rank by a relative
   singular-value cut (:data:`RANK_RTOL`), with the singular values around the cut and a gap
   flag: ``gap`` = (last kept) / (first dropped) singular value, ``inf`` when no singular value
   is dropped (J of full row rank), ``gap_clear`` when ``gap >= GAP_MIN``;
2. (the complex local dimension is not computed here);
3. ``real_dimension``, the real local dimension of the configuration space at x, *where it can be
   decided*, with the method that decided it:

   * ``"zariski-zero"``: Zariski dimension 0, so x is isolated;
   * ``"constant-rank"``: rank J at random ambient points within 1e-6 of x equals rank J(x), so
     the rank is locally constant and (constant rank theorem) the solution set is a manifold of
     the Zariski dimension there: real = Zariski (a generic smooth point);
   * ``"second-order"``: otherwise, the second-order obstruction. For a quadratic system
     :math:`F(x+v) = F(x) + Jv + Q(v)` exactly; a real curve through x with tangent v needs
     :math:`C^T Q(v) = 0` (C: the left null space of J). If no unit v in the Zariski tangent
     space (modulo the orbit) satisfies it (multi-start minimisation on the sphere), x is an
     isolated real point: real dimension 0;
   * ``"sampling"``: else, evidence only: points x + t v (v random in the tangent space, and the
     second-order zeros found) are projected back by minimum-norm Newton at two scales t; the
     numerical rank of their displacements modulo the orbit estimates the real dimension. It is
     labelled as such and is not a proof.

The count is compared with the best available DOF (real dimension if decided, else Zariski):
``"agrees"``, ``"overconstrained"`` (the linkage moves more than the count predicts: its
constraints are dependent at x, e.g. the Bricard 6R, planar linkages viewed spatially), or
``"below_count"`` (fewer DOF than the count: e.g. an isolated singular real point).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as la
import scipy.optimize as opt

from ..homotopy.linalg import numerical_rank
from ..homotopy.newton import NewtonOptions, newton

__all__ = ["Mobility", "mobility", "RANK_RTOL", "GAP_MIN"]

#: relative singular-value cut of the numerical rank
RANK_RTOL = 1e-8
#: a cut is "clear" when (last kept sv) / (first dropped sv) exceeds this
GAP_MIN = 1e4


@dataclass
class Mobility:
    """Degrees of freedom at a state; see the module docstring for the methods."""

    n_unknowns: int
    n_equations: int
    rank: int
    orbit_dimension: int
    group_dimension: int
    zariski_dimension: int
    singular_values_near_cut: list
    sv_above: float
    sv_below: float
    gap: float
    gap_clear: bool
    real_dimension: int | None
    real_method: str
    count: int
    count_formula: str
    count_alternatives: dict
    verdict: str
    residual: float
    rank_rtol: float
    seed: int
    evidence: dict = field(default_factory=dict)

    @property
    def dof(self) -> int:
        """The best available DOF: the real dimension if decided, else the Zariski one."""
        return self.zariski_dimension if self.real_dimension is None else self.real_dimension

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__} | {"dof": self.dof}


def _orth(a: np.ndarray, rtol: float = 1e-8) -> np.ndarray:
    """Orthonormal basis (columns) of the span of the columns of ``a``."""
    if a.size == 0:
        return np.zeros((a.shape[0], 0))
    u, s, _ = la.svd(a, full_matrices=False)
    if s.size == 0 or s[0] == 0:
        return np.zeros((a.shape[0], 0))
    return u[:, s > rtol * s[0]]


def _rank(system, x, rtol):
    sv = la.svdvals(system.jacobian(x))
    return numerical_rank(sv, rtol)[0]


def mobility(system, x: np.ndarray, rank_rtol: float = RANK_RTOL, seed: int = 0,
             residual_tol: float = 1e-9, second_order_tol: float = 1e-8,
             sample_scales: tuple[float, float] = (1e-3, 1e-4)) -> Mobility:
    """Degrees of freedom of ``system`` at the state ``x``.

    Parameters
    ----------
    system : HingedNetwork or PinJointLinkage (or any quadratic system with the same methods)
    x : ndarray
        A state; its residual is reported (a state with residual above ``residual_tol`` gets
        ``real_dimension=None`` and method ``"not-a-state"``).
    rank_rtol : float
        Relative singular-value cut of the numerical rank.
    seed : int
        Seed of the random directions of the real-dimension tests.

    Returns
    -------
    Mobility

    Examples
    --------
    The pin-joint example of fig:wall at l = h, its single real point (the midpoint of ab):

    >>> from kaleidospace.moduli.linkage import wall_linkage
    >>> m = mobility(wall_linkage(1.0, 1.0), np.zeros(3))
    >>> m.rank, m.zariski_dimension, m.real_dimension, m.real_method, m.count
    (1, 2, 0, 'second-order', 1)
    """
    x = np.asarray(x, dtype=float)
    rng = np.random.default_rng(seed)
    f = system.residual(x)
    res = float(np.max(np.abs(f))) if f.size else 0.0
    jac = system.jacobian(x)
    m, n = jac.shape
    u_full, sv, vt = la.svd(jac, full_matrices=True) if m else (np.eye(0), np.zeros(0), np.eye(n))
    rank, above, below = numerical_rank(sv, rank_rtol) if sv.size else (0, np.inf, 0.0)
    gap = float(above / below) if below > 0 else float("inf")
    near = sv[max(0, rank - 3): rank + 3].tolist()
    kernel = vt[rank:].T  # (n, n - rank)
    gens = system.orbit_tangent(x)
    orbit = _orth(kernel @ (kernel.T @ gens.T)) if gens.size else np.zeros((n, 0))
    k_basis = _orth(kernel - orbit @ (orbit.T @ kernel)) if kernel.size else np.zeros((n, 0))
    odim = orbit.shape[1]
    zariski = n - rank - odim
    k_basis = k_basis[:, :zariski]
    evidence: dict = {}
    if res > residual_tol:
        real, method = None, "not-a-state"
    elif zariski == 0:
        real, method = 0, "zariski-zero"
    else:
        real, method = _real_dimension(system, x, jac, u_full[:, rank:], rank, k_basis, orbit,
                                       rank_rtol, rng, second_order_tol, sample_scales, evidence)
    cnt = system.count()
    best = zariski if real is None else real
    verdict = ("agrees" if best == cnt.value else
               "overconstrained" if best > cnt.value else "below_count")
    return Mobility(n, m, int(rank), int(odim), int(system.group_dimension), int(zariski), near,
                    float(above), float(below), gap, bool(gap >= GAP_MIN), real, method,
                    cnt.value, cnt.formula, dict(cnt.alternatives), verdict, res, rank_rtol,
                    seed, evidence)


def _real_dimension(system, x, jac, coker, rank, k_basis, orbit, rtol, rng, so_tol, scales,
                    evidence):
    n, k = x.size, k_basis.shape[1]
    scale = 1.0 + np.linalg.norm(x)
    ambient = [_rank(system, x + 1e-6 * scale * rng.normal(size=n) / np.sqrt(n), rtol)
               for _ in range(3)]
    evidence["ambient_ranks"] = ambient
    if max(ambient) == rank:
        return k, "constant-rank"
    f0 = system.residual(x)

    def q(v):  # exact quadratic part for quadratic systems
        return system.residual(x + v) - f0 - jac @ v

    def phi(y):
        return coker.T @ q(k_basis @ y)

    # second-order obstruction on the unit sphere of the tangent space modulo the orbit
    y0 = rng.normal(size=(max(12, 4 * k), k))
    y0 /= np.linalg.norm(y0, axis=1, keepdims=True)
    norm_scale = max(1.0, float(np.max(np.abs(jac))))
    zeros, best = [], np.inf
    for y in y0:
        sol = opt.least_squares(lambda z: np.concatenate([phi(z), [z @ z - 1.0]]), y,
                                xtol=1e-15, ftol=1e-15, gtol=1e-15)
        val = float(np.max(np.abs(phi(sol.x / np.linalg.norm(sol.x)))))
        best = min(best, val)
        if val < so_tol * norm_scale:
            zeros.append(sol.x / np.linalg.norm(sol.x))
    evidence["second_order_min"] = best
    evidence["second_order_zeros"] = len(zeros)
    if not zeros:
        return 0, "second-order"
    # sampling: project x + t v back onto the solution set; rank of displacements mod orbit
    dirs = list(zeros) + [z for z in rng.normal(size=(2 * k + 2, k))]
    dims = []
    opts = NewtonOptions(atol=1e-13, max_iters=40)
    for t in scales:
        disp = []
        for y in dirs:
            v = k_basis @ (y / np.linalg.norm(y))
            for sgn in (1.0, -1.0):
                r = newton(system.residual, system.jacobian, x + sgn * t * v, opts)
                if not r.success:
                    continue
                dx = r.x - x
                dx = dx - orbit @ (orbit.T @ dx)
                if np.linalg.norm(dx) > 0.3 * t:  # did not fall back onto x
                    disp.append(dx / t)
        if disp:
            s = la.svdvals(np.array(disp))
            dims.append(int(np.sum(s > 0.05 * s[0])))
        else:
            dims.append(0)
    evidence["sampling_dims"] = dims
    evidence["sampling_scales"] = list(scales)
    if len(set(dims)) == 1:
        return dims[0], "sampling"
    return None, "undecided"
