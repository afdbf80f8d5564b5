r"""Alignment and distance modulo O(3) (or SO(3)) of point sets: the one implementation.

For two stacks of vectors :math:`a, b \in \mathbb R^{N \times 3}` (hinges, or centred curve
points), the orthogonal Procrustes problem :math:`\min_{Q} \|a Q^T - b\|_F` over
:math:`Q \in O(3)` (reflections allowed) or :math:`Q \in SO(3)` (rotations only, Kabsch) is
solved by the SVD :math:`a^T b = U \Sigma V^T`: :math:`Q = V D U^T` with :math:`D = I` for
O(3) and :math:`D = \mathrm{diag}(1, 1, \det(V U^T))` for SO(3) (Kabsch 1976; Golub & Van Loan,
*Matrix Computations*, section 6.4.1).

For O(3), :math:`Q` is the orthogonal factor of the polar decomposition of :math:`b^T a`;
:func:`align_many` computes it for a whole stack at once by the scaled Newton iteration
:math:`X \leftarrow (\zeta X + \zeta^{-1} X^{-T})/2` with 3 x 3 cofactor inverses and the
Frobenius scaling :math:`\zeta = (\|X^{-1}\|_F / \|X\|_F)^{1/2}` (Higham, *Functions of
Matrices*, 2008, section 8.6), which converges quadratically to the same factor as the SVD and
is several times cheaper than a batched 3 x 3 SVD; matrices with a condition number above
:data:`POLAR_MAX_COND` (where the factor is ill determined), or that need the SO(3) correction,
go through the SVD.

The distance is evaluated as the norm of the aligned difference :math:`\|a Q^T - b\|_F`,
accurate down to round-off. The closed form :math:`\sqrt{\|a\|^2 + \|b\|^2 - 2\sum\sigma_i}`
loses half the digits to cancellation (it cannot resolve distances below about
:math:`\sqrt{\varepsilon}\,\|a\| \approx 10^{-8}`), so it is not used.

Examples
--------
>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> a = rng.normal(size=(7, 3))
>>> q = np.linalg.qr(rng.normal(size=(3, 3)))[0]
>>> al = align(a, a @ q.T)
>>> bool(np.allclose(al.q, q)), al.distance < 1e-14
(True, True)
>>> distance_mod_o3(a, -a) < 1e-14, distance_mod_so3(a, -a) > 1    # -I is a reflection
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError

__all__ = ["Alignment", "align", "distance_mod_o3", "distance_mod_so3", "align_many",
           "distances_mod_o3", "polar_factors", "POLAR_MAX_COND", "POLAR_MIN_STACK"]

#: largest condition number ||X||_F ||X^-1||_F of a 3 x 3 matrix whose polar factor
#: :func:`polar_factors` takes from the Newton iteration (above: the SVD)
POLAR_MAX_COND = 1e6
#: smallest stack for the Newton iteration of :func:`polar_factors` (below, the batched SVD is
#: as fast)
POLAR_MIN_STACK = 64


@dataclass(frozen=True)
class Alignment:
    """``q`` (3, 3) orthogonal with ``a @ q.T`` nearest to ``b``; ``distance`` =
    ||a q^T - b||_F; ``det`` = det q (+1 rotation, -1 reflection)."""

    q: np.ndarray
    distance: float
    det: float

    @property
    def is_reflection(self) -> bool:
        return self.det < 0


def _pair(a, b) -> tuple[np.ndarray, np.ndarray]:
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.ndim != 2 or a.shape[1] != 3 or a.shape != b.shape:
        raise InvalidInputError(f"alignment needs two arrays of the same shape (N, 3), got "
                                f"{a.shape} and {b.shape}")
    return a, b


def _rotation(h: np.ndarray, proper: bool) -> np.ndarray:
    """Q maximising tr(Q^T h^T)... i.e. minimising ||a Q^T - b|| for h = a^T b (3, 3)."""
    u, _, vt = np.linalg.svd(h)
    q = vt.T @ u.T
    if proper and np.linalg.det(q) < 0:
        d = np.diag([1.0, 1.0, -1.0])
        q = vt.T @ d @ u.T
    return q


def align(a, b, *, proper: bool = False) -> Alignment:
    """The element Q of O(3) (``proper=False``) or SO(3) (``proper=True``) moving ``a``
    nearest to ``b``: ``a @ Q.T ~ b``."""
    a, b = _pair(a, b)
    q = _rotation(a.T @ b, proper)
    return Alignment(q, float(np.linalg.norm(a @ q.T - b)), float(np.sign(np.linalg.det(q))))


def distance_mod_o3(a, b) -> float:
    r""":math:`\min_{Q \in O(3)} \|a Q^T - b\|_F`, accurate to round-off."""
    return align(a, b).distance


def distance_mod_so3(a, b) -> float:
    r""":math:`\min_{Q \in SO(3)} \|a Q^T - b\|_F`, accurate to round-off."""
    return align(a, b, proper=True).distance


def _cofactors(x: np.ndarray) -> np.ndarray:
    """Cofactor matrices of a stack (3, 3, M): C_ij = x_{i+1,j+1} x_{i+2,j+2} - x_{i+1,j+2}
    x_{i+2,j+1} (indices mod 3), so X^{-T} = C / det X."""
    p, q = [1, 2, 0], [2, 0, 1]
    a = x[p]
    b = x[q]
    return a[:, p] * b[:, q] - a[:, q] * b[:, p]


def _newton_terms(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(cofactors C, det X, ||X||_F^2, ||C||_F^2) of a stack (3, 3, M): what one scaled Newton
    step of :func:`polar_factors` needs (X^{-T} = C / det X, ||X^{-1}||_F = ||C||_F / |det|)."""
    c = _cofactors(x)
    return (c, np.einsum("jk,jk->k", x[0], c[0]), np.einsum("ijk,ijk->k", x, x),
            np.einsum("ijk,ijk->k", c, c))


def polar_factors(m) -> tuple[np.ndarray, np.ndarray]:
    """Orthogonal polar factors of a stack of 3 x 3 matrices (M, 3, 3): Q[k] in O(3) nearest to
    m[k] (Q = U V^T for m = U S V^T); returns (Q, det Q). Scaled Newton iteration for the
    matrices with condition number at most :data:`POLAR_MAX_COND` in stacks of at least
    :data:`POLAR_MIN_STACK`, the SVD for the others (module docstring).

    >>> import numpy as np
    >>> m = np.random.default_rng(1).normal(size=(100, 3, 3))
    >>> q, det = polar_factors(m)
    >>> u, _, vt = np.linalg.svd(m)
    >>> bool(np.allclose(q, u @ vt, atol=1e-13)), bool(np.all(det == np.sign(np.linalg.det(m))))
    (True, True)
    """
    m = np.asarray(m, dtype=float)
    q = np.empty_like(m)
    good = np.zeros(m.shape[0], dtype=bool)
    if m.shape[0] >= POLAR_MIN_STACK:
        x = np.moveaxis(m, 0, -1)                           # (3, 3, M)
        c, det, nx, nc = _newton_terms(x)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            cond = np.sqrt(nx * nc) / np.abs(det)          # ||X||_F ||X^-1||_F
        good = np.isfinite(cond) & (cond <= POLAR_MAX_COND)
        x, c, det, nx, nc = x[..., good], c[..., good], det[good], nx[good], nc[good]
        for _ in range(40):
            zeta = (nc / (det * det * nx)) ** 0.25
            new = 0.5 * (zeta * x + c / (zeta * det))
            change = float(np.max(np.abs(new - x), initial=0.0))
            x = new
            if change < 1e-9:   # quadratic convergence: the last iterate is at round-off
                break
            c, det, nx, nc = _newton_terms(x)
        else:
            good[:] = False
        if good.any():
            q[good] = np.moveaxis(x, -1, 0)
    if not good.all():
        bad = ~good
        # the SVD of m^T as in align: the same factor where m is singular (not unique there)
        u, _, vt = np.linalg.svd(np.transpose(m[bad], (0, 2, 1)))
        q[bad] = np.transpose(vt, (0, 2, 1)) @ np.transpose(u, (0, 2, 1))
    det = np.einsum("kj,kj->k", q[:, 0], np.cross(q[:, 1], q[:, 2]))
    return q, np.sign(det)


def align_many(stack, b, *, proper: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Align every ``stack[k]`` (M, N, 3) to ``b`` (N, 3) at once (batched polar factors,
    :func:`polar_factors`).

    Returns (q (M, 3, 3), distances (M,), dets (M,)) with ``stack[k] @ q[k].T ~ b``.
    """
    s = np.asarray(stack, dtype=float)
    b = np.asarray(b, dtype=float)
    if s.ndim != 3 or s.shape[1:] != b.shape or b.ndim != 2 or b.shape[1] != 3:
        raise InvalidInputError(f"align_many needs a stack (M, N, 3) and b (N, 3), got "
                                f"{s.shape} and {b.shape}")
    h = np.tensordot(s, b, axes=([1], [0]))                 # h[k] = stack[k]^T b
    q, dets = polar_factors(np.transpose(h, (0, 2, 1)))
    if proper:
        flip = dets < 0
        if flip.any():
            u, _, vt = np.linalg.svd(h[flip])
            d = np.diag([1.0, 1.0, -1.0])
            q[flip] = np.transpose(vt, (0, 2, 1)) @ d @ np.transpose(u, (0, 2, 1))
            dets = np.sign(np.linalg.det(q))
    diff = s @ np.transpose(q, (0, 2, 1)) - b[None]
    return q, np.sqrt(np.einsum("knj,knj->k", diff, diff)), dets


def distances_mod_o3(stack, b) -> np.ndarray:
    """Distances modulo O(3) of every ``stack[k]`` (M, N, 3) to ``b`` (N, 3)."""
    return align_many(stack, b)[1]
