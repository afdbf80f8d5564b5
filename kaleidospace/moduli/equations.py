r"""Fast numeric evaluators of the system (eq:DH).

The unknowns of the **full** form are :math:`x = (b_0, \dots, b_{N-1}, c) \in \mathbb R^{3N+1}`
(``b`` flattened row by row, ``c`` last; with ``c`` fixed the last entry is absent).
The equations, in this order, are

* ``norm_n``   : :math:`|b_n|^2 - 1` for :math:`0 \le n < N`,
* ``dot_n``    : :math:`\langle b_n, b_{n+1}\rangle - c` for :math:`0 \le n < N`, with
  :math:`b_N = s\, b_0` (:math:`s = +1` oriented, :math:`-1` anti-oriented),
* ``closure``  : the three components of :math:`\sum_{n<N} b_{n+1} \times b_n`.

The **gauge-fixed** form works modulo O(3) (see :mod:`kaleidospace.moduli.gauge`): it pins
:math:`b_0 = e_3` and :math:`b_{1,y} = 0`, so its unknowns are
:math:`(b_{1,x}, b_{1,z}, b_2, \dots, b_{N-1}, c) \in \mathbb R^{3N-3}` and the identically
satisfied equation ``norm_0`` is dropped (``2N+2`` equations).

Evaluation costs O(N); the Jacobian is returned as a ``scipy.sparse.csr_matrix`` with
O(N) nonzeros: block-banded (each ``norm``/``dot`` row touches one or two consecutive hinges)
and bordered (three dense ``closure`` rows and the ``c`` column). Complex input is accepted,
which the complex homotopies of :mod:`kaleidospace.homotopy` rely on.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
import scipy.sparse as sp

from ..numerics.hinges import cross_matrices, predecessors, successors
from .validation import check_c, check_n, check_orientation, orientation_sign

__all__ = ["KaleidocycleEquations", "EquationBlocks"]


@dataclass(frozen=True)
class EquationBlocks:
    """Index ranges of the equation groups inside a residual vector."""

    norm: slice
    dot: slice
    closure: slice


class KaleidocycleEquations:
    """Residual and analytic Jacobian of (eq:DH), full or gauge-fixed, c free or fixed.

    Parameters
    ----------
    n : int
        Number of hinges N >= 3.
    orientation : {'oriented', 'anti'}
        ``'oriented'``: b_N = b_0 (M_N^+); ``'anti'``: b_N = -b_0 (M_N^-).
    c : float or None
        ``None`` (default): c is the last unknown (the full system, M_N). A number in [-1, 1]:
        the fibre system pi_c^{-1}(c).
    gauge : bool
        ``False`` (default): the full form in R^{3N(+1)} with the O(3) action.
        ``True``: the gauge-fixed form modulo O(3) (b_0 = e_3, b_{1,y} = 0 pinned).

    Examples
    --------
    >>> import numpy as np
    >>> eq = KaleidocycleEquations(6, "anti")
    >>> eq.n_unknowns, eq.n_equations
    (19, 15)
    >>> x = np.zeros(eq.n_unknowns); x[2::3][:6] = 1.0   # b_n = e_3, c = 0
    >>> float(eq.residual(x)[:6].max())                # the norm equations hold
    0.0
    """

    def __init__(self, n: int, orientation: str, c: float | None = None, gauge: bool = False):
        self.n = check_n(n)
        self.orientation = check_orientation(orientation)
        self.sign = orientation_sign(self.orientation)
        self.c = None if c is None else check_c(c)
        self.gauge = bool(gauge)

    # ----------------------------------------------------------------- layout
    @property
    def c_free(self) -> bool:
        return self.c is None

    @property
    def n_unknowns(self) -> int:
        """3N+1 (full), 3N (full fibre), 3N-3 (gauge), 3N-4 (gauge fibre)."""
        base = 3 * self.n - (4 if self.gauge else 0)
        return base + (1 if self.c_free else 0)

    @property
    def n_equations(self) -> int:
        """2N+3 (full), 2N+2 (gauge: norm_0 is dropped)."""
        return 2 * self.n + 3 - (1 if self.gauge else 0)

    @property
    def blocks(self) -> EquationBlocks:
        """Row ranges of the ``norm``, ``dot`` and ``closure`` groups."""
        n0 = self.n - (1 if self.gauge else 0)
        return EquationBlocks(slice(0, n0), slice(n0, n0 + self.n),
                              slice(n0 + self.n, n0 + self.n + 3))

    @property
    def group_dimension(self) -> int:
        """Dimension of the symmetry group acting on the solution set (3 full, 0 gauge)."""
        return 0 if self.gauge else 3

    @property
    def expected_dimension(self) -> int:
        """Expected dimension of the solution set modulo O(3): N-5 (c free), N-6 (fibre)."""
        return self.n - 5 - (0 if self.c_free else 1)

    @cached_property
    def _free_columns(self) -> np.ndarray:
        """Columns of the full (c-free) layout that are unknowns of this form."""
        cols = np.arange(3 * self.n + 1)
        if self.gauge:
            cols = cols[(cols >= 3) & (cols != 4)]
        if not self.c_free:
            cols = cols[cols != 3 * self.n]
        return cols

    def split(self, x: np.ndarray) -> tuple[np.ndarray, object]:
        """Return (b of shape (N, 3), c) from an unknown vector of this form (new arrays)."""
        x = np.asarray(x)
        if x.shape != (self.n_unknowns,):
            raise ValueError(f"x must have shape ({self.n_unknowns},), got {x.shape}")
        full = np.zeros(3 * self.n + 1, dtype=np.result_type(x.dtype, float))
        if self.gauge:
            full[2] = 1.0
        if not self.c_free:
            full[-1] = self.c
        full[self._free_columns] = x
        return full[:-1].reshape(self.n, 3), full[-1]

    def _split_view(self, x: np.ndarray) -> tuple[np.ndarray, object]:
        """:meth:`split` without the copy where the form allows it (full form, float or
        complex x: b is a view of x); for the evaluators, which do not write into it.

        A stack ``x`` of shape (K, n_unknowns) (float or complex) gives b (K, N, 3) and c of
        shape (K,) (c free) or the form's c."""
        x = np.asarray(x)
        if x.dtype.kind not in "fc" or x.shape[-1:] != (self.n_unknowns,):
            return self.split(x)
        if x.ndim == 1:     # one point (the Newton loops)
            if self.gauge:  # one gather from (x, 0, 1, c) instead of building the full vector
                ext = np.concatenate([x, _ZERO_ONE, [self.c if self.c is not None else 0.0]])
                b = ext[_gauge_gather(self.n, self.c_free)]
                return b.reshape(self.n, 3), (x[-1] if self.c_free else self.c)
            if self.c_free:
                return x[:-1].reshape(self.n, 3), x[-1]
            return x.reshape(self.n, 3), self.c
        if x.ndim != 2:
            return self.split(x)
        k = x.shape[0]
        if self.gauge:
            tail = np.array([0.0, 1.0, self.c if self.c is not None else 0.0])
            ext = np.concatenate([x, np.broadcast_to(tail, (k, 3))], axis=-1)
            b = ext[:, _gauge_gather(self.n, self.c_free)]
            return b.reshape(k, self.n, 3), (x[:, -1] if self.c_free else self.c)
        if self.c_free:
            return x[:, :-1].reshape(k, self.n, 3), x[:, -1]
        return x.reshape(k, self.n, 3), self.c

    def join(self, b: np.ndarray, c: object = None) -> np.ndarray:
        """Unknown vector of this form from hinges ``b`` (N, 3) and ``c``.

        For the gauge form ``b`` must already be in the gauge (see
        :func:`kaleidospace.moduli.gauge.to_gauge`); pinned entries are dropped unchecked.
        When ``c`` is ``None`` and c is free, it is taken as the mean of <b_n, b_{n+1}>.
        """
        b = np.asarray(b)
        if b.shape != (self.n, 3):
            raise ValueError(f"b must have shape ({self.n}, 3), got {b.shape}")
        if c is None:
            c = self.c if not self.c_free else np.mean(self._dots(b))
        full = np.concatenate([b.ravel(), [c]])
        return full[self._free_columns]

    def _dots(self, b: np.ndarray) -> np.ndarray:
        return np.einsum("ij,ij->i", b, successors(b, self.sign))

    # ----------------------------------------------------------------- residual
    def residual(self, x: np.ndarray, c: np.ndarray | None = None) -> np.ndarray:
        """The residual vector, O(N) work.

        ``x`` may be a stack (K, n_unknowns) of points (float or complex): the residuals
        (K, n_equations), one vectorised pass. ``c`` (K,) evaluates each point of a stack on
        its own fibre (fixed-c forms only; default the form's c)."""
        if c is None and isinstance(x, np.ndarray) and x.dtype == np.float64 \
                and x.shape == (self.n_unknowns,):
            return self._residual_point(x)
        b, cc = self._split_view(x)
        if c is not None:
            if self.c_free:
                raise ValueError("per-point c needs a fixed-c form")
            cc = np.asarray(c)
        if b.dtype == object:
            nxt = successors(b, self.sign)
            norm = np.einsum("ij,ij->i", b, b) - 1.0
            dot = np.einsum("ij,ij->i", b, nxt) - cc
            closure = np.cross(nxt, b).sum(axis=0)
        else:
            nxt = np.concatenate([b[..., 1:, :], self.sign * b[..., :1, :]], axis=-2)
            norm = np.einsum("...ij,...ij->...i", b, b) - 1.0
            dot = np.einsum("...ij,...ij->...i", b, nxt) - np.asarray(cc)[..., None]
            # the cross products first, then the sum: each term has size sin(tau), so the
            # rounding error is ~ N u sin(tau); the antisymmetric part of M = sum_n b_{n+1}
            # b_n^T (entries of size up to N) has an error ~ N u instead (2.6e-13 against
            # 1.2e-15 at N = 2000). np.cross without its axis shuffling (a third of a small
            # Newton step)
            nb0, nb1, nb2 = nxt[..., 0], nxt[..., 1], nxt[..., 2]
            b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
            parts = [(nb1 * b2 - nb2 * b1).sum(axis=-1), (nb2 * b0 - nb0 * b2).sum(axis=-1),
                     (nb0 * b1 - nb1 * b0).sum(axis=-1)]
            closure = np.stack(parts, axis=-1) if b.ndim > 2 else np.array(parts)
        if self.gauge:
            norm = norm[..., 1:]
        return np.concatenate([norm, dot, closure], axis=-1)

    def _residual_point(self, x: np.ndarray) -> np.ndarray:
        """:meth:`residual` of one real point (the Newton loops): the same arithmetic in the
        same order, bitwise, with a third fewer numpy calls. One gather from (x, 0, 1, c) and
        its negative gives b, b_{n+1} (the wrap s b_0 from the negative copy) and the permuted
        coordinates of the cross products, each (3, N); the three terms of |b_n|^2 and
        <b_n, b_{n+1}> are added in the order numpy's einsum adds them, ((0) + (2)) + (1)."""
        tail = (0.0, 1.0, 0.0 if self.c is None else self.c)
        base = np.concatenate([x, tail])
        g = np.concatenate([base, -base])[_residual_gather(self.n, self.sign, self.c_free,
                                                           self.gauge)]
        sq = g[0] * g[:2]                       # b * b and b * b_{n+1}: (2, 3, N)
        nd = (sq[:, 0] + sq[:, 2]) + sq[:, 1]
        nd[0] -= 1.0
        nd[1] -= x[-1] if self.c_free else self.c
        closure = (g[2] * g[3] - g[4] * g[5]).sum(axis=-1)
        return np.concatenate([nd[0, 1:] if self.gauge else nd[0], nd[1], closure])

    # ----------------------------------------------------------------- Jacobian
    def _full_jacobian_coo(self, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rows, cols, values) of the Jacobian of the full c-free form."""
        n, s = self.n, self.sign
        nxt = successors(b, s)
        prv = predecessors(b, s)  # b_{-1} = s b_{N-1}
        k3 = np.arange(3)
        hinge = np.arange(n)
        rows, cols, vals = [], [], []
        # norm_n: 2 b_n on the columns of b_n
        rows.append(np.repeat(hinge, 3))
        cols.append((3 * hinge[:, None] + k3).ravel())
        vals.append((2.0 * b).ravel())
        # dot_n: b_{n+1} on b_n, b_n on b_{n+1}; the wrap b_N = s b_0 gives s b_{N-1} on b_0
        succ_cols = 3 * ((hinge + 1) % n)
        coef_next = np.where(hinge == n - 1, s, 1.0)[:, None] * b
        rows += [np.repeat(n + hinge, 3), np.repeat(n + hinge, 3), n + hinge]
        cols += [(3 * hinge[:, None] + k3).ravel(), (succ_cols[:, None] + k3).ravel(),
                 np.full(n, 3 * n)]
        vals += [nxt.ravel(), coef_next.ravel(), np.full(n, -1.0, dtype=b.dtype)]
        # closure: d/db_k sum_n b_{n+1} x b_n = [b_{k+1}]_x - [b_{k-1}]_x, where for k = 0 the
        # term (s b_0) x b_{N-1} contributes -s [b_{N-1}]_x = -[b_{-1}]_x with b_{-1} = s b_{N-1},
        # and for k = N-1 the term contributes [s b_0]_x = [b_N]_x: the periodic extension.
        blocks = cross_matrices(nxt) - cross_matrices(prv)  # (N, 3, 3)
        rows.append(np.broadcast_to(2 * n + k3[None, :, None], (n, 3, 3)).ravel())
        cols.append((3 * hinge[:, None, None] + k3[None, None, :]).repeat(3, axis=1).ravel())
        vals.append(blocks.ravel())
        return np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)

    @property
    def _pattern(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Sparsity pattern of this form's Jacobian (computed once per form, shared by all
        instances of the same N, orientation and form).

        Returns (gather, rows, indices, indptr): the positions in the full layout of
        :meth:`_full_jacobian_coo` of this form's entries in CSR order, their rows, and the
        CSR index arrays.
        """
        return _jacobian_pattern(self.n, self.sign, self.c_free, self.gauge)

    @property
    def jacobian_pattern(self) -> tuple[np.ndarray, np.ndarray]:
        """(rows, cols) of the Jacobian's fixed nonzero pattern, in the order of
        :meth:`jacobian_values` (CSR order). The pattern never changes with x."""
        _, rows, cols, _ = self._pattern
        return rows, cols

    def jacobian_values(self, x: np.ndarray) -> np.ndarray:
        """The Jacobian's nonzero values at x in the order of :attr:`jacobian_pattern` (O(N),
        no sparse matrix is built); real or complex.

        Every value is an entry of 2 b_n, of the periodically extended hinges
        (s b_{N-1}, b_0, ..., b_{N-1}, s b_0), of +-(b_{n+1} - b_{n-1}), or -1 / 0; the values
        are gathered from those in one indexing operation (the map is fixed per form).
        """
        b, _ = self._split_view(x)
        s = self.sign
        smap = _jacobian_source_map(self.n, s, self.c_free, self.gauge)
        if b.ndim == 2:     # one point (the Newton loops: no leading-axis bookkeeping)
            ext = np.concatenate([s * b[-1:], b, s * b[:1]])
            d = ext[2:] - ext[:-2]
            src = np.concatenate([(2.0 * b).ravel(), ext.ravel(), d.ravel(), (-d).ravel(),
                                  _MINUS_ONE_ZERO])
            return src[smap]
        lead = b.shape[:-2]
        ext = np.concatenate([s * b[..., -1:, :], b, s * b[..., :1, :]], axis=-2)
        d = ext[..., 2:, :] - ext[..., :-2, :]
        src = np.concatenate([(2.0 * b).reshape(*lead, -1), ext.reshape(*lead, -1),
                              d.reshape(*lead, -1), (-d).reshape(*lead, -1),
                              np.broadcast_to(_MINUS_ONE_ZERO, (*lead, 2))], axis=-1)
        return src[..., smap]

    def jacobian(self, x: np.ndarray) -> sp.csr_matrix:
        """Analytic Jacobian as a sparse CSR matrix with O(N) nonzeros (fixed pattern)."""
        _, _, indices, indptr = self._pattern
        return sp.csr_matrix((self.jacobian_values(x), indices.copy(), indptr.copy()),
                             shape=(self.n_equations, self.n_unknowns))

    @cached_property
    def column_sites(self) -> np.ndarray:
        """Hinge index of each unknown (-1 for c): the banded structure of the Jacobian."""
        sites = np.append(np.repeat(np.arange(self.n), 3), -1)
        return sites[self._free_columns]

    @cached_property
    def row_sites(self) -> np.ndarray:
        """Hinge index of each equation (-1 for the dense closure rows)."""
        sites = np.concatenate([np.arange(self.n), np.arange(self.n), [-1, -1, -1]])
        return sites[1:] if self.gauge else sites

    def jacobian_dense(self, x: np.ndarray) -> np.ndarray:
        """The Jacobian as a dense array (for small N and for checks); a stack x (K,
        n_unknowns) gives the stack of Jacobians (K, n_equations, n_unknowns)."""
        vals = self.jacobian_values(x)
        out = np.zeros((*vals.shape[:-1], self.n_equations, self.n_unknowns), dtype=vals.dtype)
        rows, cols = self.jacobian_pattern
        out[..., rows, cols] = vals
        return out

    def c_column(self) -> np.ndarray:
        """d residual / d c (constant: -1 on the dot rows); useful for parameter homotopies."""
        col = np.zeros(self.n_equations)
        col[self.blocks.dot] = -1.0
        return col

    def __repr__(self) -> str:
        what = "c free" if self.c_free else f"c = {self.c!r}"
        form = "gauge-fixed" if self.gauge else "full"
        return (f"KaleidocycleEquations(N={self.n}, {self.orientation}, {what}, {form}: "
                f"{self.n_unknowns} unknowns, {self.n_equations} equations)")


_MINUS_ONE_ZERO = np.array([-1.0, 0.0])
_ZERO_ONE = np.array([0.0, 1.0])


@lru_cache(maxsize=256)
def _gauge_gather(n: int, c_free: bool) -> np.ndarray:
    """Indices into (x, 0, 1, c) of the 3N hinge coordinates of the gauge form."""
    k = 3 * n - 4 + (1 if c_free else 0)
    idx = np.empty(3 * n, dtype=np.int64)
    idx[:3] = (k, k, k + 1)            # b_0 = e_3
    idx[3:6] = (0, k, 1)               # b_1 = (x_0, 0, x_1)
    idx[6:] = np.arange(2, 3 * n - 4)
    idx.setflags(write=False)
    return idx


@lru_cache(maxsize=256)
def _residual_gather(n: int, sign: int, c_free: bool, gauge: bool) -> np.ndarray:
    """Indices (6, 3, N) into (base, -base), base = (x, 0, 1, c), of b, b_{n+1} (b_N = s b_0)
    and the coordinates (b_{n+1})_{1,2,0}, b_{2,0,1}, (b_{n+1})_{2,0,1}, b_{1,2,0} of the cross
    products b_{n+1} x b_n, for :meth:`KaleidocycleEquations._residual_point`."""
    size = 3 * n - (4 if gauge else 0) + (1 if c_free else 0) + 3
    bt = (_gauge_gather(n, c_free) if gauge else np.arange(3 * n)).reshape(n, 3).T
    nt = np.empty((3, n), dtype=np.int64)
    nt[:, :-1] = bt[:, 1:]
    nt[:, -1] = bt[:, 0] + (size if sign < 0 else 0)
    p, q = [1, 2, 0], [2, 0, 1]
    idx = np.stack([bt, nt, nt[p], bt[q], nt[q], bt[p]])
    idx.setflags(write=False)
    return idx


@lru_cache(maxsize=256)
def _jacobian_source_map(n: int, sign: int, c_free: bool, gauge: bool) -> np.ndarray:
    """Positions in the source vector of :meth:`KaleidocycleEquations.jacobian_values` of the
    entries of :meth:`KaleidocycleEquations._full_jacobian_coo` kept by the form, in CSR order."""
    hinge3 = 3 * np.arange(n)[:, None] + np.arange(3)     # (n, 3) positions within b
    o_2b, o_ext = 0, 3 * n
    o_d = o_ext + 3 * (n + 2)
    o_md = o_d + 3 * n
    o_m1 = o_md + 3 * n
    full = np.empty(19 * n, dtype=np.int64)
    full[: 3 * n] = (o_2b + hinge3).ravel()
    full[3 * n: 6 * n] = (o_ext + 6 + hinge3).ravel()     # b_{n+1} = ext[n + 2]
    cn = o_ext + 3 + hinge3                                # b_n = ext[n + 1] ...
    cn[-1] = o_ext + np.arange(3)                          # ... but s b_{N-1} = ext[0] at the wrap
    full[6 * n: 9 * n] = cn.ravel()
    full[9 * n: 10 * n] = o_m1
    d = hinge3  # [d]_x = [[0, -d2, d1], [d2, 0, -d0], [-d1, d0, 0]] row by row
    z = np.full(n, o_m1 + 1)
    blk = np.stack([z, o_md + d[:, 2], o_d + d[:, 1], o_d + d[:, 2], z, o_md + d[:, 0],
                    o_md + d[:, 1], o_d + d[:, 0], z], axis=1)
    full[10 * n:] = blk.ravel()
    out = full[_jacobian_pattern(n, sign, c_free, gauge)[0]]
    out.setflags(write=False)
    return out


def _full_pattern(n: int) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) of :meth:`KaleidocycleEquations._full_jacobian_coo` (index arithmetic)."""
    h = np.arange(n)
    h3 = (3 * h[:, None] + np.arange(3)).ravel()              # columns of b_h, hinge-major
    succ3 = (3 * ((h + 1) % n)[:, None] + np.arange(3)).ravel()
    rep = np.repeat(h, 3)
    rows = np.concatenate([rep, n + rep, n + rep, n + h, 2 * n + np.tile(np.repeat(np.arange(3),
                                                                                  3), n)])
    cols = np.concatenate([h3, h3, succ3, np.full(n, 3 * n), np.repeat(h3.reshape(n, 3), 3,
                                                                        axis=0).ravel()])
    return rows, cols


@lru_cache(maxsize=256)
def _jacobian_pattern(n: int, sign: int, c_free: bool,
                      gauge: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    eq = KaleidocycleEquations(n, "oriented" if sign == 1 else "anti",
                               c=None if c_free else 0.0, gauge=gauge)
    rows, cols = _full_pattern(n)
    free = eq._free_columns
    col_map = np.full(3 * n + 1, -1)
    col_map[free] = np.arange(free.size)
    row_shift = 1 if gauge else 0
    keep = np.flatnonzero((col_map[cols] >= 0) & (rows >= row_shift))
    r, c = rows[keep] - row_shift, col_map[cols[keep]]
    order = np.lexsort((c, r))
    r, c = r[order], c[order]
    indptr = np.searchsorted(r, np.arange(eq.n_equations + 1))
    for a in (keep, r, c, indptr):
        a.setflags(write=False)
    gather = keep[order]
    gather.setflags(write=False)
    return gather, r, c, indptr
