r"""The Lagrange (KKT) system of the torsion cosine c on M_N, in the gauge modulo O(3).

Critical points of :math:`\sigma c` (:math:`\sigma = +1` for a maximum, :math:`-1` for a
minimum) on M_N are the solutions of

.. math::  G(x, \lambda) = \begin{pmatrix} J(x)^T \lambda - \sigma e_c \\ F(x) \end{pmatrix} = 0,

with :math:`F` the gauge-fixed equations of (eq:DH) (c free, 3N-3 unknowns, 2N+2 equations;
:class:`~kaleidospace.moduli.equations.KaleidocycleEquations` with ``gauge=True``) and
:math:`\lambda` the multipliers. Its Jacobian is the symmetric KKT matrix

.. math::  K = \begin{pmatrix} H(\lambda) & J^T \\ J & 0 \end{pmatrix},
           \qquad H(\lambda) = \sum_i \lambda_i \nabla^2 F_i,

constant-coefficient in :math:`\lambda` because (eq:DH) is quadratic: ``norm_n`` gives
:math:`2 I` on the block (n, n), ``dot_n`` gives :math:`I` on (n, n+1) and (n+1, n) (times s
at the wrap), and the closure rows give :math:`\pm[\lambda_{cl}]_\times` on (n+1, n) / (n, n+1).
Everything is banded + bordered, so a Newton step costs O(N): :class:`KKTSolver` keeps the
fixed pattern of K (optionally shifted by mu I on the x block, optionally bordered) in the
banded + bordered workspaces of :class:`~kaleidospace.homotopy.linalg.BorderedLU` and fills
the values of H(lambda) and J(x) in place.

The solutions are not isolated: the gauge removes the O(3) orbit, but each extreme fibre is
(conjecturally) a circle, so K has a one-dimensional kernel along it. Newton therefore runs on
the bordered system :math:`[[K, r], [r^T, 0]]` with a fixed slice vector r (any r with
:math:`r^T t \ne 0` for the fibre tangent t), which is nonsingular at a Morse-Bott critical
circle and converges quadratically to the point of the circle on the slice.

The residual functions work for float arrays and for numpy object arrays of ``mpmath.mpf``,
which is how :func:`~kaleidospace.homotopy.extreme.refine_extreme` reaches D digits.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.sparse as sp

from ..errors import InvalidInputError
from ..moduli.equations import KaleidocycleEquations
from ..numerics.hinges import predecessors, successors
from ..numerics.rank import (
    INERTIA_RTOL,
    Inertia,
    RankEvidence,
    inertia,
    null_space,
    numerical_ranks,
)
from .linalg import (
    AugmentedSolver,
    BorderedLU,
    augmented_solver,
    bordered_plan,
    single_blas_thread,
)

__all__ = ["kkt_residual", "kkt_matrix", "kkt_dense", "gradient_of_constraints_t",
           "hessian_of_lagrangian",
           "hessian_pattern", "hessian_values", "hessian_dense", "KKTSolver",
           "kkt_sites", "bordered_kkt", "multipliers", "projected_gradient", "ProjectedHessian",
           "projected_hessian", "projected_hessians"]


def _full_b(eq: KaleidocycleEquations, x: np.ndarray) -> tuple[np.ndarray, object]:
    """Hinges (N, 3) (object or float) and c from gauge unknowns, without float casting."""
    n = eq.n
    zero, one = x[0] * 0, x[0] * 0 + 1
    b = np.empty((n, 3), dtype=x.dtype)
    b[0] = (zero, zero, one)
    b[1] = (x[0], zero, x[1])
    b[2:] = x[2:3 * n - 4].reshape(n - 2, 3)
    return b, x[-1]


def _full_lambda(eq: KaleidocycleEquations, lam: np.ndarray):
    n = eq.n
    lam_norm = np.concatenate([[lam[0] * 0], lam[: n - 1]])
    lam_dot = lam[n - 1: 2 * n - 1]
    lam_cl = lam[2 * n - 1:]
    return lam_norm, lam_dot, lam_cl


def gradient_of_constraints_t(eq: KaleidocycleEquations, x: np.ndarray,
                              lam: np.ndarray, jac_values: np.ndarray | None = None) -> np.ndarray:
    """J(x)^T lam in gauge coordinates (float or mpmath object arrays). For float input the
    product is taken on the Jacobian's fixed pattern (``jac_values``: its values at x, if
    already computed)."""
    if x.dtype != object and np.asarray(lam).dtype != object:
        if jac_values is None:
            jac_values = eq.jacobian_values(x)
        rows, cols = eq.jacobian_pattern
        return np.bincount(cols, jac_values * np.asarray(lam, dtype=float)[rows],
                           minlength=eq.n_unknowns)
    b, _ = _full_b(eq, x)
    lam_norm, lam_dot, lam_cl = _full_lambda(eq, lam)
    nxt, prv = successors(b, eq.sign), predecessors(b, eq.sign)
    lam_dot_prev = np.roll(lam_dot, 1)
    # dot_{N-1} = <b_{N-1}, s b_0>: its derivative on b_0 is s b_{N-1} = prv[0]; so the
    # periodic extension prv already carries the sign and lam_dot_prev[0] = lam_dot[N-1]
    g = (2 * lam_norm[:, None] * b + lam_dot[:, None] * nxt + lam_dot_prev[:, None] * prv
         + np.cross(np.broadcast_to(lam_cl, b.shape), nxt - prv))
    gc = -np.sum(lam_dot)
    full = np.concatenate([g.reshape(-1), [gc]])
    return full[eq._free_columns]


def kkt_residual(eq: KaleidocycleEquations, x: np.ndarray, lam: np.ndarray,
                 sense: int, jac_values: np.ndarray | None = None) -> np.ndarray:
    """G(x, lam) = (J^T lam - sense * e_c, F(x)); float or mpmath object arrays
    (``jac_values``: the Jacobian's values at float x, if already computed)."""
    g = gradient_of_constraints_t(eq, x, lam, jac_values)
    g[-1] = g[-1] - sense
    if x.dtype == object:
        b, c = _full_b(eq, x)
        nxt = successors(b, eq.sign)
        norm = (b * b).sum(axis=1) - 1
        dot = (b * nxt).sum(axis=1) - c
        closure = np.cross(nxt, b).sum(axis=0)
        f = np.concatenate([norm[1:], dot, closure])
    else:
        f = eq.residual(x)
    return np.concatenate([g, f])


@lru_cache(maxsize=128)
def _hessian_layout(n: int, sign: int, c_free: bool,
                    gauge: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(keep, rows, cols, diag) of H in this form: the positions kept from the full layout of
    :func:`_full_hessian_values`, their rows / columns, and the entries on the diagonal."""
    eq = KaleidocycleEquations(n, "oriented" if sign == 1 else "anti",
                               c=None if c_free else 0.0, gauge=gauge)
    k3 = np.arange(3)
    hinge = np.arange(n)
    nxt = (hinge + 1) % n
    diag = (3 * hinge[:, None] + k3).ravel()
    ur = np.broadcast_to((3 * hinge[:, None, None] + k3[None, :, None]), (n, 3, 3)).ravel()
    uc = np.broadcast_to((3 * nxt[:, None, None] + k3[None, None, :]), (n, 3, 3)).ravel()
    rows = np.concatenate([diag, ur, uc, [3 * n]])
    cols = np.concatenate([diag, uc, ur, [3 * n]])
    free = eq._free_columns
    col_map = np.full(3 * n + 1, -1)
    col_map[free] = np.arange(free.size)
    keep = np.flatnonzero((col_map[rows] >= 0) & (col_map[cols] >= 0))
    r, c = col_map[rows[keep]], col_map[cols[keep]]
    out = (keep, r, c, np.flatnonzero(r == c))
    for a in out:
        a.setflags(write=False)
    return out


def _full_hessian_values(eq: KaleidocycleEquations, lam: np.ndarray) -> np.ndarray:
    """H(lam) in the full layout: 3N diagonal entries 2 lam_norm_n, the N blocks
    (n, n+1) = w_n (lam_dot_n I + [lam_cl]_x) and their transposes (w_n = s at the wrap
    n = N-1, else 1), and the (c, c) entry 0."""
    n = eq.n
    lam = np.asarray(lam, dtype=float)
    if eq.gauge:
        lam_norm, lam_dot, lam_cl = _full_lambda(eq, lam)
    else:
        blk = eq.blocks
        lam_norm, lam_dot, lam_cl = lam[blk.norm], lam[blk.dot], lam[blk.closure]
    out = np.empty(3 * n + 18 * n + 1)
    out[: 3 * n] = np.repeat(2.0 * lam_norm, 3)
    wd = lam_dot.copy()
    wd[-1] *= eq.sign
    upper = out[3 * n: 12 * n].reshape(n, 9)
    upper[:] = np.array([0.0, -lam_cl[2], lam_cl[1], lam_cl[2], 0.0, -lam_cl[0],
                         -lam_cl[1], lam_cl[0], 0.0])
    upper[-1] *= eq.sign
    upper[:, [0, 4, 8]] += wd[:, None]
    out[12 * n: 21 * n] = out[3 * n: 12 * n]
    out[-1] = 0.0
    return out


def hessian_pattern(eq: KaleidocycleEquations) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) of the fixed pattern of H(lam) in ``eq``'s coordinates, in the order of
    :func:`hessian_values`; it contains the whole diagonal (so that H + mu I keeps it)."""
    _, rows, cols, _ = _hessian_layout(eq.n, eq.sign, eq.c_free, eq.gauge)
    return rows, cols


def hessian_values(eq: KaleidocycleEquations, lam: np.ndarray) -> np.ndarray:
    """Values of H(lam) = sum_i lam_i Hess F_i on :func:`hessian_pattern` (O(N))."""
    keep = _hessian_layout(eq.n, eq.sign, eq.c_free, eq.gauge)[0]
    return _full_hessian_values(eq, lam)[keep]


def hessian_dense(eq: KaleidocycleEquations, lam: np.ndarray) -> np.ndarray:
    """H(lam) as a dense (k, k) array."""
    rows, cols = hessian_pattern(eq)
    out = np.zeros((eq.n_unknowns, eq.n_unknowns))
    out[rows, cols] = hessian_values(eq, lam)
    return out


def hessian_of_lagrangian(eq: KaleidocycleEquations, lam: np.ndarray) -> sp.csr_matrix:
    """H(lam) = sum_i lam_i Hess F_i in gauge coordinates (sparse, constant in x)."""
    rows, cols = hessian_pattern(eq)
    k = eq.n_unknowns
    return sp.csr_matrix((hessian_values(eq, lam), (rows, cols)), shape=(k, k))


def kkt_matrix(eq: KaleidocycleEquations, x: np.ndarray, lam: np.ndarray) -> sp.csr_matrix:
    """The symmetric KKT matrix [[H, J^T], [J, 0]] (sparse)."""
    j = eq.jacobian(np.asarray(x, dtype=float))
    h = hessian_of_lagrangian(eq, lam)
    return sp.bmat([[h, j.T], [j, None]], format="csr")


def kkt_dense(eq: KaleidocycleEquations, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """The KKT matrix [[H, J^T], [J, 0]] of :func:`kkt_matrix` as a dense array, filled from
    the fixed pattern of :func:`_kkt_layout` (no sparse matrix is built: the tracer's
    corrector calls it at every iteration)."""
    rows, cols, _, _ = _kkt_layout(eq.n, eq.sign, eq.c_free, eq.gauge, False)
    jv = eq.jacobian_values(np.asarray(x, dtype=float))
    size = eq.n_unknowns + eq.n_equations
    out = np.zeros((size, size), dtype=np.result_type(jv.dtype, np.asarray(lam).dtype))
    out[rows, cols] = np.concatenate([hessian_values(eq, lam), jv, jv])
    return out


@lru_cache(maxsize=128)
def _kkt_layout(n: int, sign: int, c_free: bool, gauge: bool, border: bool):
    """(rows, cols, sites, plan) of the KKT pattern [[H + mu I, J^T], [J, 0]] (+ border)."""
    eq = KaleidocycleEquations(n, "oriented" if sign == 1 else "anti",
                               c=None if c_free else 0.0, gauge=gauge)
    k = eq.n_unknowns
    hr, hc = hessian_pattern(eq)
    jr, jc = eq.jacobian_pattern
    rows = [hr, jc, k + jr]
    cols = [hc, k + jr, jc]
    sites = [eq.column_sites, eq.row_sites]
    size = k + eq.n_equations
    if border:
        ik = np.arange(k)
        rows += [ik, np.full(k, size)]
        cols += [np.full(k, size), ik]
        sites.append([-1])
    rows, cols, sites = np.concatenate(rows), np.concatenate(cols), np.concatenate(sites)
    for a in (rows, cols, sites):
        a.setflags(write=False)
    return rows, cols, sites, bordered_plan(rows, cols, sites)


class KKTSolver:
    """Factorisations of the KKT matrix of one form, in place (O(N) per factorisation).

    The matrix is ``[[H(lam) + mu I, J(x)^T], [J(x), 0]]``, with ``border=True`` bordered by a
    slice vector r: ``[[K, r], [r^T, 0]]`` (the Newton matrix of the KKT system at a
    Morse-Bott critical circle, see the module docstring). :meth:`factor` fills the values of
    H and J into the fixed pattern and factors; :meth:`solve` solves with the current factors.

    Examples
    --------
    >>> import numpy as np
    >>> eq = KaleidocycleEquations(7, "anti", gauge=True)
    >>> rng = np.random.default_rng(0)
    >>> x, lam = rng.normal(size=eq.n_unknowns), rng.normal(size=eq.n_equations)
    >>> s = KKTSolver(eq)
    >>> s.factor(x, lam)
    >>> rhs = rng.normal(size=s.size)
    >>> bool(np.allclose(kkt_matrix(eq, x, lam) @ s.solve(rhs), rhs))
    True
    """

    def __init__(self, eq: KaleidocycleEquations, border: bool = False):
        self.eq = eq
        self.border = bool(border)
        rows, cols, sites, plan = _kkt_layout(eq.n, eq.sign, eq.c_free, eq.gauge, self.border)
        self.rows, self.cols, self.sites = rows, cols, sites
        self.size = sites.size
        self._lu = BorderedLU(plan)
        self._diag = _hessian_layout(eq.n, eq.sign, eq.c_free, eq.gauge)[3]
        self._nh = hessian_pattern(eq)[0].size

    def values(self, x: np.ndarray, lam: np.ndarray, mu: float = 0.0,
               r: np.ndarray | None = None, jac_values: np.ndarray | None = None) -> np.ndarray:
        """The matrix's values on its pattern (rows, cols); ``jac_values``: J's values at x
        if already computed."""
        hv = hessian_values(self.eq, lam)
        if mu:
            hv[self._diag] += mu
        jv = (self.eq.jacobian_values(np.asarray(x, dtype=float)) if jac_values is None
              else jac_values)
        parts = [hv, jv, jv]
        if self.border:
            if r is None:
                raise ValueError("a bordered KKT solver needs the slice vector r")
            parts += [r, r]
        return np.concatenate(parts)

    def factor(self, x: np.ndarray, lam: np.ndarray, mu: float = 0.0,
               r: np.ndarray | None = None, rhs: np.ndarray | None = None,
               jac_values: np.ndarray | None = None) -> np.ndarray | None:
        """Factor at (x, lam), shift ``mu`` on the x block, border ``r`` (if bordered); with
        ``rhs``, also return the solution. Raises ``numpy.linalg.LinAlgError`` when
        singular."""
        return self._lu.factor(self.values(x, lam, mu, r, jac_values), rhs)

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """Solve with the current factors."""
        return self._lu.solve(rhs)


def kkt_sites(eq: KaleidocycleEquations) -> np.ndarray:
    """Site labels of the KKT unknowns (x then lambda) for the O(N) bordered solver."""
    return np.concatenate([eq.column_sites, eq.row_sites])


def bordered_kkt(eq: KaleidocycleEquations, x: np.ndarray, lam: np.ndarray,
                 r: np.ndarray) -> tuple[sp.csr_matrix, np.ndarray]:
    """[[K, r], [r^T, 0]] and its site labels (the border r is a dense row and column)."""
    k = kkt_matrix(eq, x, lam)
    rr = np.concatenate([r, np.zeros(k.shape[0] - r.size)])
    col = sp.csr_matrix(rr[:, None])
    bk = sp.bmat([[k, col], [col.T, None]], format="csr")
    return bk, np.append(kkt_sites(eq), -1)


def projected_gradient(eq: KaleidocycleEquations, x: np.ndarray, sense: int = 1,
                       solver: AugmentedSolver | None = None,
                       jac_values: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares multipliers lam = argmin |J^T lam - sense e_c| and the projected gradient
    g = sense e_c - J^T lam (the component of sense grad c tangent to M_N; 0 at a critical
    point), from the augmented system [[I, J^T], [J, -d I]] [g; lam] = [sense e_c; 0] by the
    O(N) banded + bordered solve. ``solver``: an
    :func:`~kaleidospace.homotopy.linalg.augmented_solver` of ``eq`` to reuse (its workspaces
    are refilled at x); ``jac_values``: the Jacobian's values at x, if already computed."""
    x = np.asarray(x, dtype=float)
    solver = solver or augmented_solver(eq)
    k, m = eq.n_unknowns, eq.n_equations
    a = np.zeros(k)
    a[k - 1] = sense
    try:
        solver.factor(eq.jacobian_values(x) if jac_values is None else jac_values)
        g, lam = solver.solve(a, np.zeros(m))
    except np.linalg.LinAlgError:
        # the border's Schur complement is singular where J drops rank (e.g. M_6^+ near
        # c = +-1): the same least-squares problem, dense
        jt = eq.jacobian(x).toarray().T
        lam = np.linalg.lstsq(jt, a, rcond=None)[0]
        g = a - jt @ lam
    return lam, g


def multipliers(eq: KaleidocycleEquations, x: np.ndarray, sense: int = 1,
                solver: AugmentedSolver | None = None) -> tuple[np.ndarray, float]:
    """Least-squares Lagrange multipliers lam = argmin |J^T lam - sense e_c| and the
    stationarity residual max |J^T lam - sense e_c| (0 at a critical point of sense * c)."""
    lam, g = projected_gradient(eq, x, sense, solver)
    return lam, float(np.max(np.abs(g)))


@dataclass(frozen=True)
class ProjectedHessian:
    r"""Hessian of the Lagrangian :math:`L = \sigma c - \lambda \cdot F` on
    :math:`T_p\mathcal M_N = \ker J` (gauge coordinates, so the O(3) orbit is removed).

    ``basis`` (k, d): orthonormal basis of ker J (d = dim T_p M_N, N - 5 at a smooth point);
    ``eigenvalues`` (d,) descending and ``vectors`` (k, d) the corresponding directions in
    gauge coordinates; ``inertia`` splits them by :func:`kaleidospace.numerics.rank.inertia`
    with the scale of the full Hessian (max |entry|); ``jacobian`` the rank evidence of J.
    ``sense`` is the sigma the multipliers belong to.

    At a Morse-Bott critical circle of :math:`\sigma c` that is a local maximum, the inertia is
    (negative, zero, positive) = (N-6, 1, 0). :attr:`inertia_of_c` is the inertia for the
    Lagrangian of c itself (:math:`\sigma = +1`): a maximum of c has (N-6, 1, 0), a minimum
    (0, 1, N-6).
    """

    eigenvalues: np.ndarray
    vectors: np.ndarray
    basis: np.ndarray
    inertia: Inertia
    jacobian: RankEvidence
    sense: int

    @property
    def inertia_of_c(self) -> Inertia:
        if self.sense == 1:
            return self.inertia
        i = self.inertia
        return Inertia(i.positive, i.zero, i.negative, tuple(-v for v in i.eigenvalues[::-1]),
                       i.threshold, i.smallest_nonzero, i.largest_zero, i.clear, i.rtol,
                       i.scale)

    @property
    def is_local_max(self) -> bool:
        """Negative semidefinite: a local maximum of sense * c modulo the kernel."""
        return self.inertia.positive == 0

    @property
    def kernel_dimension(self) -> int:
        return self.inertia.zero

    @property
    def escape_direction(self) -> np.ndarray | None:
        """Direction (gauge coordinates) of the largest eigenvalue: up the Lagrangian."""
        return self.vectors[:, 0] if self.vectors.shape[1] else None


def _tangent_bases(jacs: np.ndarray) -> list[tuple[np.ndarray, RankEvidence]]:
    """Orthonormal bases of ker J and the rank evidence of J (its singular values) for a stack
    of Jacobians (K, m, k).

    J^T = Q R (complete QR, stacked): when J has full row rank m (the generic case at a point
    of M_N), ker J is spanned by the last columns of Q and the singular values of J are those
    of R, which is several times cheaper than the full SVD; otherwise the SVD of
    :func:`kaleidospace.numerics.rank.null_space` decides (that point alone).
    """
    _, m, k = jacs.shape
    if not 0 < m < k:
        return [null_space(j) for j in jacs]
    q, r = np.linalg.qr(np.swapaxes(jacs, 1, 2), mode="complete")
    return [(q[i, :, m:], ev) if ev.rank == m else null_space(jacs[i])
            for i, ev in enumerate(numerical_ranks(r[:, :m]))]


#: the projected Hessian multiplies a dense H up to this many unknowns (a sparse H beyond)
DENSE_HESSIAN_MAX = 300


def projected_hessian(eq: KaleidocycleEquations, x: np.ndarray, lam: np.ndarray,
                      sense: int = 1, rtol: float = INERTIA_RTOL) -> ProjectedHessian:
    """The projected Hessian of L = sense * c - lam . F at the gauge point x (dense kernel
    basis, Hessian and eigenproblem on one BLAS thread; see :class:`ProjectedHessian`); the
    one-point case of :func:`projected_hessians`."""
    x = np.asarray(x, dtype=float)
    return projected_hessians(eq, x[None], np.asarray(lam, dtype=float)[None], sense, rtol)[0]


#: points per stacked LAPACK call of :func:`projected_hessians` (bounds the (K, k, k) arrays)
HESSIAN_CHUNK = 64


def projected_hessians(eq: KaleidocycleEquations, xs: np.ndarray, lams: np.ndarray,
                       sense: int = 1, rtol: float = INERTIA_RTOL) -> list[ProjectedHessian]:
    """:func:`projected_hessian` at the rows of ``xs`` (K, k) with the multipliers ``lams``
    (K, m): the kernel bases, the products and the eigenproblems of up to
    :data:`HESSIAN_CHUNK` points in one stacked LAPACK call each (e.g. the points of a traced
    loop); the same numbers as one call per point."""
    xs = np.asarray(xs, dtype=float)
    lams = np.asarray(lams, dtype=float)
    if xs.ndim != 2 or lams.ndim != 2 or xs.shape[0] != lams.shape[0]:
        raise InvalidInputError(f"xs (K, k) and lams (K, m) must be stacks of the same length, "
                                f"got {xs.shape} and {lams.shape}")
    with single_blas_thread():
        out: list[ProjectedHessian] = []
        for i in range(0, xs.shape[0], HESSIAN_CHUNK):
            out += _projected_hessians(eq, xs[i:i + HESSIAN_CHUNK], lams[i:i + HESSIAN_CHUNK],
                                       int(sense), rtol)
        return out


def _projected_hessians(eq: KaleidocycleEquations, xs: np.ndarray, lams: np.ndarray,
                        sense: int, rtol: float) -> list[ProjectedHessian]:
    bases = _tangent_bases(eq.jacobian_dense(xs))
    rows, cols = hessian_pattern(eq)
    hvs = np.array([-hessian_values(eq, lam) for lam in lams])
    k = eq.n_unknowns
    spectra: list[tuple[np.ndarray, np.ndarray]] = [(np.zeros(0), np.zeros((k, 0)))] * len(bases)
    for d in {b.shape[1] for b, _ in bases} - {0}:
        idx = [i for i, (b, _) in enumerate(bases) if b.shape[1] == d]
        basis = np.stack([bases[i][0] for i in idx])
        if k <= DENSE_HESSIAN_MAX:
            # H dense (the basis is dense anyway; a sparse H built per call was 0.7 ms of a
            # 3 ms check at N = 50): one scatter, stacked products, for the points of one
            # kernel dimension (all of them, at the points of M_N)
            h = np.zeros((len(idx), k, k))
            h[:, rows, cols] = hvs[idx]
            hz = h @ basis
        else:
            hz = np.stack([sp.csr_matrix((hvs[i], (rows, cols)), shape=(k, k)) @ bases[i][0]
                           for i in idx])
        proj = np.swapaxes(basis, 1, 2) @ hz
        mu, vecs = np.linalg.eigh(0.5 * (proj + np.swapaxes(proj, 1, 2)))
        vecs = basis @ vecs
        for j, i in enumerate(idx):
            spectra[i] = (mu[j, ::-1], vecs[j, :, ::-1])
    out = []
    for (basis, ev_j), hv, (mu, vecs) in zip(bases, hvs, spectra, strict=True):
        scale = max(float(np.max(np.abs(hv))) if hv.size else 0.0, 1e-300)
        out.append(ProjectedHessian(mu, vecs, basis, inertia(mu, scale, rtol), ev_j, sense))
    return out
