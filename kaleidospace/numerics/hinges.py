r"""Hinge sequences on a ring: the successor rule, the O(3) orbit, random hinges.

A configuration of an N-Kaleidocycle is :math:`b_0, \dots, b_{N-1} \in S^2` with the periodic
extension :math:`b_{n+N} = s\, b_n`, :math:`s = +1` (oriented) or :math:`-1` (anti-oriented).
Every formula of the package that needs :math:`b_{n+1}` or :math:`b_{n-1}` takes them from
:func:`successors` / :func:`predecessors`; arrays may be real, complex or numpy object arrays
(mpmath / python-flint numbers).

The O(3) orbit of a configuration, :math:`\{(Q b_n)_n\}`, has tangent vectors
:math:`(e_a \times b_n)_n`, a = 1, 2, 3 (:func:`orbit_directions`); their span has dimension 3
unless all hinges are parallel, :math:`b_n = \pm u` (then 2: the rotations about u fix b). A
planar configuration still has a 3-dimensional orbit (only a reflection fixes it).

Examples
--------
>>> import numpy as np
>>> b = np.eye(3)
>>> successors(b, -1)[-1].tolist(), predecessors(b, -1)[0].tolist()
([-1.0, -0.0, -0.0], [-0.0, -0.0, -1.0])
>>> orbit_basis(np.tile([0.0, 0.0, 1.0], (4, 1)))[0].shape    # all parallel: 2-dim orbit
(12, 2)
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidInputError
from .rank import RANK_RTOL, RankEvidence, column_space

__all__ = ["check_sign", "successors", "predecessors", "dot_products", "orbit_directions",
           "orbit_basis", "random_hinges", "normalise_rows", "cross_matrices", "resample_hinges"]


def check_sign(sign: int) -> int:
    """The orientation sign s of b_N = s b_0: +1 or -1 (anything else raises)."""
    if sign not in (1, -1):
        raise InvalidInputError(f"the orientation sign must be +1 or -1, got {sign!r}")
    return int(sign)


def successors(b: np.ndarray, sign: int) -> np.ndarray:
    """:math:`b_{n+1}` for n = 0..N-1 with :math:`b_N = s b_0` (shape of ``b``, a new array)."""
    b = np.asarray(b)
    nxt = np.roll(b, -1, axis=0)
    nxt[-1] = check_sign(sign) * b[0]
    return nxt


def predecessors(b: np.ndarray, sign: int) -> np.ndarray:
    """:math:`b_{n-1}` for n = 0..N-1 with :math:`b_{-1} = s b_{N-1}`."""
    b = np.asarray(b)
    prv = np.roll(b, 1, axis=0)
    prv[0] = check_sign(sign) * b[-1]
    return prv


def dot_products(b: np.ndarray, sign: int) -> np.ndarray:
    r""":math:`\langle b_n, b_{n+1}\rangle` for n = 0..N-1 (no complex conjugation)."""
    b = np.asarray(b)
    return (b * successors(b, sign)).sum(axis=-1)


def orbit_directions(b: np.ndarray) -> np.ndarray:
    r"""Tangent vectors of the O(3) orbit at b: columns :math:`(e_a \times b_n)_n`, (3N, 3).

    Real or complex ``b`` of shape (N, 3).
    """
    b = np.asarray(b)
    eye = np.eye(3)
    return np.stack([np.cross(eye[a], b).ravel() for a in range(3)], axis=1)


def orbit_basis(b: np.ndarray, rtol: float = RANK_RTOL) -> tuple[np.ndarray, RankEvidence]:
    """Orthonormal basis (3N, r) of the orbit tangent space at b, r its numerical rank
    (3, or 2 when all hinges are parallel), with the rank evidence."""
    return column_space(orbit_directions(b), rtol)


def normalise_rows(b: np.ndarray) -> np.ndarray:
    """Rows of ``b`` scaled to unit length (a new array)."""
    b = np.asarray(b, dtype=float)
    return b / np.linalg.norm(b, axis=1)[:, None]


def random_hinges(n: int, rng: np.random.Generator) -> np.ndarray:
    """N hinges independent and uniform on S^2 (normalised Gaussians), shape (N, 3)."""
    return normalise_rows(rng.normal(size=(n, 3)))


def cross_matrices(v: np.ndarray) -> np.ndarray:
    r"""Stack of cross-product matrices :math:`[v]_\times` with :math:`[v]_\times w = v \times w`,
    shape (..., 3, 3), for v of shape (..., 3) (real, complex or object)."""
    v = np.asarray(v)
    z = np.zeros_like(v[..., 0])
    return np.stack([np.stack([z, -v[..., 2], v[..., 1]], axis=-1),
                     np.stack([v[..., 2], z, -v[..., 0]], axis=-1),
                     np.stack([-v[..., 1], v[..., 0], z], axis=-1)], axis=-2)


def resample_hinges(b: np.ndarray, sign: int, n_new: int) -> np.ndarray:
    """Trigonometric resampling of a hinge sequence to ``n_new`` hinges.

    The sequence is extended to its natural period (N for oriented, 2N with b_{n+N} = -b_n for
    anti-oriented), interpolated by the FFT and normalised. Used as a warm start from a
    neighbouring N (extreme Kaleidocycles converge to a smooth limit curve, conjecture 1.5).
    """
    b = np.asarray(b, dtype=float)
    seq = b if sign == 1 else np.vstack([b, -b])
    period, period_new = seq.shape[0], (n_new if sign == 1 else 2 * n_new)
    spec = np.fft.rfft(seq, axis=0)
    m = min(spec.shape[0], period_new // 2 + 1)
    new_spec = np.zeros((period_new // 2 + 1, 3), dtype=complex)
    new_spec[:m] = spec[:m]
    if period % 2 == 0 and m == spec.shape[0] and period_new > period:
        new_spec[m - 1] *= 0.5  # split the Nyquist term of the old grid
    out = np.fft.irfft(new_spec, n=period_new, axis=0) * (period_new / period)
    out = out[:n_new]
    return out / np.linalg.norm(out, axis=1)[:, None]
