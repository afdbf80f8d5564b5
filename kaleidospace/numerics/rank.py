r"""Numerical rank, kernels and inertia: the one decision rule of the package.

**Rank.** The singular values :math:`\sigma_1 \ge \sigma_2 \ge \dots` of a matrix are cut at
:math:`\text{cut} = \text{rtol} \cdot \sigma_1` (default ``rtol`` = :data:`RANK_RTOL` = 1e-8):
the rank is the number of singular values above the cut. The decision is **clear** when the
singular values on either side of the cut are at least ``margin`` (default :data:`GAP_MARGIN`
= 100) times away from it -- the last kept one :math:`\ge \text{margin} \cdot \text{cut}`, the
first dropped one :math:`\le \text{cut} / \text{margin}` -- so that the gap between them is at
least :math:`\text{margin}^2 = 10^4`. Every rank decision returns its evidence
(:class:`RankEvidence`: the values around the cut, their ratio, whether the decision is clear),
and a caller that needs a trustworthy rank checks ``clear_gap``.

**Inertia.** The eigenvalues :math:`\mu_i` of a symmetric matrix (e.g. a Hessian projected to
a tangent space) are split into negative, zero and positive ones: :math:`\mu_i` counts as zero
when :math:`|\mu_i| \le \text{rtol} \cdot \text{scale}`, with ``scale`` the size of the matrix
the projection was taken from (default ``rtol`` = :data:`INERTIA_RTOL` = 1e-7). The scale
must be that of the unprojected matrix: relative to the projected eigenvalues alone, the only
eigenvalue of a 1 x 1 projection could never count as zero. The decision is clear when no
eigenvalue lies within a factor ``margin`` of the threshold.

Examples
--------
>>> import numpy as np
>>> ev = rank_evidence([3.0, 1.0, 1e-14])
>>> ev.rank, ev.clear_gap
(2, True)
>>> numerical_rank(np.diag([1.0, 1e-9])).clear_gap    # 1e-9 sits within the margin of the cut
False
>>> inertia([-2.0, 1e-12, 0.5], scale=2.0).counts
(1, 1, 1)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

from ..errors import InvalidInputError

__all__ = ["RANK_RTOL", "GAP_MARGIN", "INERTIA_RTOL", "RankEvidence", "rank_evidence",
           "singular_values", "numerical_rank", "numerical_ranks", "null_space", "column_space",
           "Inertia", "inertia"]

#: relative singular-value cut: sigma > RANK_RTOL * sigma_max counts towards the rank
RANK_RTOL = 1e-8
#: a rank (or inertia) decision is clear when the values next to the threshold are at least
#: GAP_MARGIN times away from it
GAP_MARGIN = 100.0
#: eigenvalues with |mu| <= INERTIA_RTOL * scale count as zero
INERTIA_RTOL = 1e-7


@dataclass(frozen=True)
class RankEvidence:
    """A numerical rank with the evidence for it.

    ``singular_values`` descending; ``cut`` = rtol * sigma_max; ``sv_above`` the smallest kept
    value (inf when none is kept), ``sv_below`` the largest dropped one (0 when none is
    dropped); ``gap_ratio`` = sv_above / sv_below (inf when nothing is dropped); ``clear_gap``
    when both are at least ``margin`` away from the cut.
    """

    rank: int
    singular_values: tuple[float, ...]
    cut: float
    sv_above: float
    sv_below: float
    gap_ratio: float
    clear_gap: bool
    rtol: float
    margin: float

    @property
    def nullity(self) -> int:
        """Number of singular values at or below the cut (of the square part)."""
        return len(self.singular_values) - self.rank

    def around_cut(self, k: int = 2) -> tuple[float, ...]:
        """The ``k`` singular values on each side of the cut."""
        lo = max(self.rank - k, 0)
        return self.singular_values[lo: self.rank + k]


def rank_evidence(sv, rtol: float = RANK_RTOL, margin: float = GAP_MARGIN) -> RankEvidence:
    """Rank from singular values ``sv`` (any order) by the rule of this module."""
    rtol, margin = float(rtol), float(margin)
    if not (np.isfinite(rtol) and 0 < rtol < 1):
        raise InvalidInputError(f"rtol must lie in (0, 1), got {rtol!r}")
    if not (np.isfinite(margin) and margin >= 1):
        raise InvalidInputError(f"margin must be a finite number >= 1, got {margin!r}")
    s = np.sort(np.abs(np.asarray(sv, dtype=float)).ravel())[::-1]
    if s.size and not np.all(np.isfinite(s)):
        raise InvalidInputError("singular values must be finite")
    top = float(s[0]) if s.size else 0.0
    if top == 0.0:
        return RankEvidence(0, tuple(float(v) for v in s), 0.0, float("inf"), 0.0, float("inf"),
                            False, rtol, margin)
    cut = rtol * top
    rank = int(np.sum(s > cut))
    above = float(s[rank - 1]) if rank > 0 else float("inf")
    below = float(s[rank]) if rank < s.size else 0.0
    ratio = above / below if below > 0 else float("inf")
    clear = bool(above >= margin * cut and below <= cut / margin)
    return RankEvidence(rank, tuple(float(v) for v in s), float(cut), above, below,
                        float(ratio), clear, rtol, margin)


def _dense(a) -> np.ndarray:
    return a.toarray() if sp.issparse(a) else np.asarray(a)


def singular_values(a) -> np.ndarray:
    """All singular values of ``a`` (dense SVD; sparse input is densified), descending."""
    a = _dense(a)
    if a.size == 0:
        return np.zeros(0)
    return la.svdvals(a)


def numerical_rank(a, rtol: float = RANK_RTOL, margin: float = GAP_MARGIN) -> RankEvidence:
    """Numerical rank of the matrix ``a`` (dense or sparse) with its evidence."""
    return rank_evidence(singular_values(a), rtol, margin)


def numerical_ranks(a, rtol: float = RANK_RTOL,
                    margin: float = GAP_MARGIN) -> list[RankEvidence]:
    """:func:`numerical_rank` of every matrix of a dense stack ``a`` (K, m, n), the singular
    values from one stacked SVD (LAPACK gesdd per matrix, as :func:`singular_values`)."""
    a = np.asarray(a)
    if a.ndim != 3:
        raise InvalidInputError(f"a must be a stack of matrices (K, m, n), got shape {a.shape}")
    if a.shape[0] == 0:
        return []
    if 0 in a.shape[1:]:
        return [rank_evidence(np.zeros(0), rtol, margin) for _ in range(a.shape[0])]
    return [rank_evidence(sv, rtol, margin) for sv in np.linalg.svd(a, compute_uv=False)]


def null_space(a, rtol: float = RANK_RTOL,
               margin: float = GAP_MARGIN) -> tuple[np.ndarray, RankEvidence]:
    """Orthonormal basis (columns) of the numerical right kernel of ``a`` and the evidence.

    Real or complex; the basis has ``a.shape[1] - rank`` columns.
    """
    a = _dense(a)
    k = a.shape[1]
    if a.shape[0] == 0:
        return np.eye(k, dtype=a.dtype if a.dtype.kind == "c" else float), rank_evidence(
            np.zeros(0), rtol, margin)
    _, s, vh = la.svd(a, full_matrices=True)
    ev = rank_evidence(s, rtol, margin)
    return vh[ev.rank:].conj().T, ev


def column_space(a, rtol: float = RANK_RTOL,
                 margin: float = GAP_MARGIN) -> tuple[np.ndarray, RankEvidence]:
    """Orthonormal basis (columns) of the numerical column span of ``a`` and the evidence."""
    a = _dense(a)
    if a.size == 0:
        return np.zeros((a.shape[0], 0), dtype=a.dtype), rank_evidence(np.zeros(0), rtol,
                                                                       margin)
    u, s, _ = la.svd(a, full_matrices=False)
    ev = rank_evidence(s, rtol, margin)
    return u[:, : ev.rank], ev


@dataclass(frozen=True)
class Inertia:
    """Inertia (negative, zero, positive counts) of a symmetric matrix, with its evidence.

    ``eigenvalues`` ascending; ``threshold`` = rtol * scale; ``smallest_nonzero`` the smallest
    |mu| above it (inf if none), ``largest_zero`` the largest |mu| at or below it (0 if none);
    ``clear`` when both are at least ``margin`` away from the threshold.
    """

    negative: int
    zero: int
    positive: int
    eigenvalues: tuple[float, ...]
    threshold: float
    smallest_nonzero: float
    largest_zero: float
    clear: bool
    rtol: float
    scale: float

    @property
    def counts(self) -> tuple[int, int, int]:
        """(negative, zero, positive)."""
        return self.negative, self.zero, self.positive

    @property
    def definite(self) -> bool:
        """True when the non-zero eigenvalues all have one sign (semidefinite with kernel)."""
        return self.negative == 0 or self.positive == 0


def inertia(eigenvalues, scale: float | None = None, rtol: float = INERTIA_RTOL,
            margin: float = GAP_MARGIN) -> Inertia:
    """Split ``eigenvalues`` into negative / zero / positive by the rule of this module.

    ``scale`` is the size of the matrix the eigenvalues were projected from (e.g. the largest
    entry of the full Hessian); default: the largest |eigenvalue|.
    """
    mu = np.sort(np.asarray(eigenvalues, dtype=float).ravel())
    if mu.size and not np.all(np.isfinite(mu)):
        raise InvalidInputError("eigenvalues must be finite")
    if scale is None:
        scale = float(np.max(np.abs(mu))) if mu.size else 0.0
    scale = float(scale)
    thr = float(rtol) * scale
    zero = np.abs(mu) <= thr
    nonzero = np.abs(mu[~zero])
    smallest = float(nonzero.min()) if nonzero.size else float("inf")
    largest_zero = float(np.abs(mu[zero]).max()) if zero.any() else 0.0
    clear = bool(scale > 0 and smallest >= margin * thr and largest_zero <= thr / margin)
    return Inertia(int(np.sum(mu[~zero] < 0)), int(zero.sum()), int(np.sum(mu[~zero] > 0)),
                   tuple(float(v) for v in mu), thr, smallest, largest_zero, clear,
                   float(rtol), scale)
