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
Everything is banded + bordered, so a Newton step costs O(N)
(:func:`~kaleidospace.homotopy.linalg.solve_bordered`).

The solutions are not isolated: the gauge removes the O(3) orbit, but each extreme fibre is
(conjecturally) a circle, so K has a one-dimensional kernel along it. Newton therefore runs on
the bordered system :math:`[[K, r], [r^T, 0]]` with a fixed slice vector r (any r with
:math:`r^T t \ne 0` for the fibre tangent t), which is nonsingular at a Morse-Bott critical
circle and converges quadratically to the point of the circle on the slice.

The residual functions work for float arrays and for numpy object arrays of ``mpmath.mpf``,
which is how :func:`~kaleidospace.homotopy.extreme.refine_extreme` reaches D digits.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..moduli.equations import KaleidocycleEquations

__all__ = ["kkt_residual", "kkt_matrix", "gradient_of_constraints_t", "hessian_of_lagrangian",
           "kkt_sites", "bordered_kkt"]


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


def _neighbours(b: np.ndarray, s: int) -> tuple[np.ndarray, np.ndarray]:
    nxt = np.roll(b, -1, axis=0)
    nxt[-1] = s * b[0]
    prv = np.roll(b, 1, axis=0)
    prv[0] = s * b[-1]
    return nxt, prv


def gradient_of_constraints_t(eq: KaleidocycleEquations, x: np.ndarray,
                              lam: np.ndarray) -> np.ndarray:
    """J(x)^T lam in gauge coordinates (float or mpmath object arrays)."""
    b, _ = _full_b(eq, x)
    lam_norm, lam_dot, lam_cl = _full_lambda(eq, lam)
    nxt, prv = _neighbours(b, eq.sign)
    lam_dot_prev = np.roll(lam_dot, 1)
    # dot_{N-1} = <b_{N-1}, s b_0>: its derivative on b_0 is s b_{N-1} = prv[0]; so the
    # periodic extension prv already carries the sign and lam_dot_prev[0] = lam_dot[N-1]
    g = (2 * lam_norm[:, None] * b + lam_dot[:, None] * nxt + lam_dot_prev[:, None] * prv
         + np.cross(np.broadcast_to(lam_cl, b.shape), nxt - prv))
    gc = -np.sum(lam_dot)
    full = np.concatenate([g.reshape(-1), [gc]])
    return full[eq._free_columns]


def kkt_residual(eq: KaleidocycleEquations, x: np.ndarray, lam: np.ndarray,
                 sense: int) -> np.ndarray:
    """G(x, lam) = (J^T lam - sense * e_c, F(x)); float or mpmath object arrays."""
    g = gradient_of_constraints_t(eq, x, lam)
    g[-1] = g[-1] - sense
    if x.dtype == object:
        b, c = _full_b(eq, x)
        nxt, _ = _neighbours(b, eq.sign)
        norm = (b * b).sum(axis=1) - 1
        dot = (b * nxt).sum(axis=1) - c
        closure = np.cross(nxt, b).sum(axis=0)
        f = np.concatenate([norm[1:], dot, closure])
    else:
        f = eq.residual(x)
    return np.concatenate([g, f])


def hessian_of_lagrangian(eq: KaleidocycleEquations, lam: np.ndarray) -> sp.csr_matrix:
    """H(lam) = sum_i lam_i Hess F_i in gauge coordinates (sparse, constant in x)."""
    n, s = eq.n, eq.sign
    lam_norm, lam_dot, lam_cl = (np.asarray(v, dtype=float) for v in _full_lambda(eq, lam))
    k3 = np.arange(3)
    rows, cols, vals = [], [], []

    def block(i: int | np.ndarray, j: int | np.ndarray, mats: np.ndarray) -> None:
        i = np.atleast_1d(i)
        j = np.atleast_1d(j)
        rr = (3 * i[:, None, None] + k3[None, :, None]).repeat(3, axis=2)
        cc = (3 * j[:, None, None] + k3[None, None, :]).repeat(3, axis=1)
        rows.append(rr.ravel())
        cols.append(cc.ravel())
        vals.append(np.broadcast_to(mats, (i.size, 3, 3)).ravel())

    hinge = np.arange(n)
    eye = np.eye(3)
    block(hinge, hinge, 2 * lam_norm[:, None, None] * eye)
    nxt = (hinge + 1) % n
    wrap = np.where(hinge == n - 1, s, 1.0)
    block(hinge, nxt, (wrap * lam_dot)[:, None, None] * eye)
    block(nxt, hinge, (wrap * lam_dot)[:, None, None] * eye)
    lx = np.array([[0, -lam_cl[2], lam_cl[1]], [lam_cl[2], 0, -lam_cl[0]],
                   [-lam_cl[1], lam_cl[0], 0]])
    # lam . (u x v) = u^T (-[lam]_x) v with u = b_{n+1} (s b_0 at the wrap), v = b_n
    block(nxt, hinge, wrap[:, None, None] * (-lx))
    block(hinge, nxt, wrap[:, None, None] * lx)
    size = 3 * n + 1
    full = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(size, size))
    free = eq._free_columns
    return full[free][:, free].tocsr()


def kkt_matrix(eq: KaleidocycleEquations, x: np.ndarray, lam: np.ndarray) -> sp.csr_matrix:
    """The symmetric KKT matrix [[H, J^T], [J, 0]] (sparse)."""
    j = eq.jacobian(np.asarray(x, dtype=float))
    h = hessian_of_lagrangian(eq, lam)
    return sp.bmat([[h, j.T], [j, None]], format="csr")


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
