"""Linear algebra for correctors: minimum-norm solves, dense and structured (banded + bordered).

The Kaleidocycle Jacobian is banded + bordered: every ``norm``/``dot`` row touches one or two
consecutive hinges, while the three ``closure`` rows and the ``c`` column are dense. The
minimum-norm Newton step is taken from the augmented system

    [ I    J^H ] [dx]   [ 0 ]
    [ J   -d I ] [ y] = [-F ],      dx = -J^H (J J^H + d I)^{-1} F,

(``d`` a tiny regularisation that keeps it nonsingular at rank drops). Its unknowns are given
*sites* (the hinge each belongs to, -1 for the dense border). The structured solver works in
two phases:

* a **plan** (:class:`BorderedPlan`, computed once per nonzero pattern and cached): the
  unknowns are ordered by site with the border last; the few entries that couple the last
  site with the first (the cyclic wrap b_N = s b_0 of the full form) are carried by one or two
  auxiliary border unknowns (a low-rank bordering), so that the core is a narrow band
  (4 sub- and 4 super-diagonals for the augmented system, 7 for the KKT matrix). The plan
  stores, for every nonzero of the pattern, where its value goes in LAPACK band storage or in
  the dense border blocks;
* a **factorisation** (:class:`BorderedLU`, workspaces allocated once and reused): the values
  are scattered in place, the banded core is factored with LAPACK ``gbtrf`` (partial pivoting
  inside the band), the border unknowns are eliminated through the small dense Schur
  complement (``getrf``), and any number of right-hand sides is solved with ``gbtrs`` /
  ``getrs`` (a first right-hand side can ride along with the factorisation, in the same
  ``gbtrs`` call as the border columns). No sparse matrix object is built: O(N) time and
  memory per factorisation.

:class:`AugmentedSolver` is the minimum-norm step (and the least-squares multipliers / the
projected gradient, from the same factorisation) for a fixed Jacobian pattern; it serves the
projections, the samplers and the KKT machinery of :mod:`kaleidospace.homotopy.kkt`.
General sparse matrices without sites go to SuperLU, dense ones to LAPACK least squares.
"""

from __future__ import annotations

import contextlib
import contextvars
from collections import OrderedDict
from collections.abc import Iterator
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg.lapack as lapack
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..moduli.equations import KaleidocycleEquations

__all__ = ["min_norm_step", "min_norm_steps", "dense_min_norm", "QR_RANK_RATIO", "solve_bordered",
           "zigzag_ordering", "DEFAULT_REGULARISATION",
           "DENSE_FALLBACK_MAX", "BorderedPlan", "bordered_plan", "BorderedLU",
           "AugmentedSolver", "augmented_solver", "single_blas_thread"]

#: regularisation d of the augmented system, relative to max |J|^2
DEFAULT_REGULARISATION = 1e-24
#: dense least-squares fallback for singular systems up to this size
DENSE_FALLBACK_MAX = 6000


@lru_cache(maxsize=1)
def _threadpool_controller():
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


@contextlib.contextmanager
def single_blas_thread() -> Iterator[None]:
    """Run the enclosed small dense linear algebra on one BLAS thread, then restore the limits.

    The matrices of the extreme-value computations are small (a few hundred rows): a
    multi-threaded BLAS spends more on waking and synchronising its threads than on the
    arithmetic, badly so on a loaded machine (measured: the projected Hessian at N = 50 takes
    12 ms on one thread and 220 ms on two threads of a busy 2-core machine). The limit is
    process-wide while it holds (threadpoolctl); a block nested in another (in the same
    thread) changes nothing (entering the limit costs about 0.1 ms, a tenth of a small KKT
    polish).
    """
    if _ONE_BLAS_THREAD.get():
        yield
        return
    token = _ONE_BLAS_THREAD.set(True)
    try:
        with _threadpool_controller().limit(limits=1, user_api="blas"):
            yield
    finally:
        _ONE_BLAS_THREAD.reset(token)


#: inside a :func:`single_blas_thread` block (of this thread)
_ONE_BLAS_THREAD: contextvars.ContextVar = contextvars.ContextVar("kaleidospace_one_blas_thread",
                                                                 default=False)


def zigzag_ordering(sites: np.ndarray) -> tuple[np.ndarray, int]:
    """Permutation putting site-labelled unknowns in zig-zag ring order, border (-1) last.

    Returns (perm, n_core): ``perm[:n_core]`` are the banded core, the rest the border.
    (An alternative ordering of a cyclic ring, with a bandwidth of two sites; the plans of
    :func:`bordered_plan` use the natural order and border the wrap instead.)
    """
    sites = np.asarray(sites)
    core = sites >= 0
    n_sites = int(sites.max()) + 1 if core.any() else 0
    # rank of site h in the sequence 0, N-1, 1, N-2, ...
    rank = np.empty(max(n_sites, 1), dtype=int)
    seq = np.empty(n_sites, dtype=int)
    seq[0::2] = np.arange((n_sites + 1) // 2)
    seq[1::2] = n_sites - 1 - np.arange(n_sites // 2)
    rank[seq] = np.arange(n_sites)
    key = np.where(core, rank[np.where(core, sites, 0)], n_sites + 1)
    perm = np.argsort(key, kind="stable")
    return perm, int(core.sum())


# ---------------------------------------------------------------------------- the plan
@dataclass(frozen=True, eq=False)
class BorderedPlan:
    """Where every nonzero of a fixed square pattern goes in banded + bordered storage.

    ``perm[p]`` is the original index of the unknown (and equation) at position p; positions
    ``< n_core`` form the banded core with ``kl`` sub- and ``ku`` super-diagonals, the next
    ``n_border - n_aux`` the dense border, the last ``n_aux`` auxiliary unknowns that carry the
    cyclic wrap (entries coupling the last site with the first) as a low-rank bordering:
    an auxiliary w_i = sum_j a_ij x_j (or w_j = x_j) replaces the entries of one row (or one
    column) of the wrap, so that the core stays a narrow band. ``core_src``/``core_dst`` map
    value indices to flat (Fortran) positions of the LAPACK band array of ``ldab`` rows;
    ``b12``, ``b21``, ``b22`` do the same for the border blocks A12 (n_core, n_border)
    (Fortran), A21 (n_border, n_core), A22 (n_border, n_border); ``c12``, ``c21``, ``c22``
    hold the constant entries (flat position, value) of the auxiliary rows and columns.
    """

    size: int
    perm: np.ndarray
    n_core: int
    n_border: int
    n_aux: int
    kl: int
    ku: int
    core_src: np.ndarray
    core_dst: np.ndarray
    b12_src: np.ndarray
    b12_dst: np.ndarray
    b21_src: np.ndarray
    b21_dst: np.ndarray
    b22_src: np.ndarray
    b22_dst: np.ndarray
    c12: tuple[np.ndarray, np.ndarray]
    c21: tuple[np.ndarray, np.ndarray]
    c22: tuple[np.ndarray, np.ndarray]

    @property
    def ldab(self) -> int:
        return 2 * self.kl + self.ku + 1


def _wrap_aux(pr, pc, idx, start):
    """Auxiliary bordering of one block of wrap entries (positions pr, pc, value indices idx):
    one auxiliary unknown per distinct row, or per distinct column if there are fewer.
    Returns (value entries (r, c, src), constant entries (r, c, value), count)."""
    rows, cols = np.unique(pr), np.unique(pc)
    ve, ce = [], []
    if rows.size <= cols.size:
        for t, i in enumerate(rows):
            w = start + t
            sel = pr == i
            ve += [(w, int(j), int(e)) for j, e in zip(pc[sel], idx[sel], strict=True)]
            ce += [(int(i), w, 1.0), (w, w, -1.0)]   # row i += w;  sum_j a_ij x_j - w = 0
        return ve, ce, rows.size
    for t, j in enumerate(cols):
        w = start + t
        sel = pc == j
        ve += [(int(i), w, int(e)) for i, e in zip(pr[sel], idx[sel], strict=True)]
        ce += [(w, int(j), 1.0), (w, w, -1.0)]       # rows i += a_ij w;  x_j - w = 0
    return ve, ce, cols.size


def bordered_plan(rows: np.ndarray, cols: np.ndarray, sites: np.ndarray) -> BorderedPlan:
    """The :class:`BorderedPlan` of a square pattern (``rows``, ``cols``) whose unknowns and
    equations carry the same ``sites`` (-1: border). Unknowns are ordered by site, stable;
    entries coupling the first and the last site (a cyclic ring) are carried by auxiliary
    border unknowns (see :class:`BorderedPlan`). Entries must be distinct (not checked: the
    patterns of this package are; :func:`solve_bordered` sums duplicates first)."""
    rows = np.asarray(rows, dtype=np.int64)
    cols = np.asarray(cols, dtype=np.int64)
    sites = np.asarray(sites)
    size = sites.size
    core = sites >= 0
    key = np.where(core, sites, np.iinfo(np.int64).max)
    perm = np.argsort(key, kind="stable")
    inv = np.empty(size, dtype=np.int64)
    inv[perm] = np.arange(size)
    nc = int(core.sum())
    nb0 = size - nc
    pr, pc = inv[rows], inv[cols]
    idx = np.arange(rows.size)
    last = int(sites.max()) if core.any() else -1
    sr, sc = sites[rows], sites[cols]
    wrap_a = (sr == last) & (sc == 0) if last >= 2 else np.zeros(rows.size, bool)
    wrap_b = (sr == 0) & (sc == last) if last >= 2 else np.zeros(rows.size, bool)
    ve, ce, naux = [], [], 0
    for sel in (wrap_a, wrap_b):
        if sel.any():
            v, c, k = _wrap_aux(pr[sel], pc[sel], idx[sel], nc + nb0 + naux)
            ve, ce, naux = ve + v, ce + c, naux + k
    keep = ~(wrap_a | wrap_b)
    er = np.concatenate([pr[keep], np.array([e[0] for e in ve], dtype=np.int64)])
    ec = np.concatenate([pc[keep], np.array([e[1] for e in ve], dtype=np.int64)])
    es = np.concatenate([idx[keep], np.array([e[2] for e in ve], dtype=np.int64)])
    nb = nb0 + naux
    in_core = (er < nc) & (ec < nc)
    diff = (er - ec)[in_core]
    kl = int(max(diff.max(), 0)) if diff.size else 0
    ku = int(max(-diff.min(), 0)) if diff.size else 0
    ldab = 2 * kl + ku + 1
    m12 = (er < nc) & (ec >= nc)
    m21 = (er >= nc) & (ec < nc)
    m22 = (er >= nc) & (ec >= nc)
    cr = np.array([e[0] for e in ce], dtype=np.int64)
    cc = np.array([e[1] for e in ce], dtype=np.int64)
    cv = np.array([e[2] for e in ce], dtype=float)
    k12, k21, k22 = (cr < nc) & (cc >= nc), (cr >= nc) & (cc < nc), (cr >= nc) & (cc >= nc)
    arrays = dict(
        core_src=es[in_core], core_dst=(kl + ku + er - ec)[in_core] + ec[in_core] * ldab,
        b12_src=es[m12], b12_dst=er[m12] + (ec[m12] - nc) * nc,
        b21_src=es[m21], b21_dst=(er[m21] - nc) * nc + ec[m21],
        b22_src=es[m22], b22_dst=(er[m22] - nc) * nb + (ec[m22] - nc))
    consts = dict(c12=(cr[k12] + (cc[k12] - nc) * nc, cv[k12]),
                  c21=((cr[k21] - nc) * nc + cc[k21], cv[k21]),
                  c22=((cr[k22] - nc) * nb + (cc[k22] - nc), cv[k22]))
    for a in [perm, *arrays.values(), *(x for pair in consts.values() for x in pair)]:
        a.setflags(write=False)
    return BorderedPlan(size=size, perm=perm, n_core=nc, n_border=nb, n_aux=naux, kl=kl,
                        ku=ku, **arrays, **consts)


_PLAN_CACHE: OrderedDict = OrderedDict()
_PLAN_CACHE_SIZE = 64


def _cached_plan(rows: np.ndarray, cols: np.ndarray, sites: np.ndarray) -> BorderedPlan:
    """:func:`bordered_plan`, memoised on the pattern (a pure function of its arguments)."""
    key = (sites.size, rows.tobytes(), cols.tobytes(), np.asarray(sites).tobytes())
    plan = _PLAN_CACHE.get(key)
    if plan is None:
        plan = bordered_plan(rows, cols, sites)
        _PLAN_CACHE[key] = plan
        if len(_PLAN_CACHE) > _PLAN_CACHE_SIZE:
            _PLAN_CACHE.popitem(last=False)
    else:
        _PLAN_CACHE.move_to_end(key)
    return plan


# ---------------------------------------------------------------------------- factorisation
class BorderedLU:
    """LU factorisation of matrices with one fixed banded + bordered pattern.

    The workspaces (band array, border blocks, pivots) are allocated once; every
    :meth:`factor` scatters new values in place and refactors. ``dtype`` float64 or
    complex128. Raises ``numpy.linalg.LinAlgError`` when the banded core or the Schur
    complement is exactly singular (non-finite values propagate to the solution, which the
    Newton iterations check).

    Examples
    --------
    >>> import numpy as np
    >>> rows, cols = np.array([0, 0, 1, 1, 2, 2]), np.array([0, 2, 1, 2, 0, 1])
    >>> lu = BorderedLU(bordered_plan(rows, cols, np.array([0, 1, -1])))
    >>> lu.factor(np.array([2.0, 1.0, 3.0, 1.0, 1.0, 1.0]))
    >>> a = np.array([[2.0, 0, 1], [0, 3, 1], [1, 1, 0]])
    >>> bool(np.allclose(a @ lu.solve(np.array([1.0, 2.0, 3.0])), [1, 2, 3]))
    True
    """

    def __init__(self, plan: BorderedPlan, dtype=np.float64,
                 value_map: np.ndarray | None = None):
        self.plan = plan
        self.dtype = np.dtype(dtype)
        nc, nb, ldab = plan.n_core, plan.n_border, plan.ldab
        # one flat buffer: band array | [A12 | rhs] | A21 | A22, refilled from a template (the
        # zeros and the constants of the auxiliary border) and one scatter per factorisation
        o_work = ldab * nc
        o_21 = o_work + nc * (nb + 1)
        o_22 = o_21 + nb * nc
        size = o_22 + nb * nb
        self._buf = np.zeros(size, dtype=self.dtype)
        self._ab = self._buf[:o_work].reshape((ldab, nc), order="F")
        self._work = self._buf[o_work:o_21].reshape((nc, nb + 1), order="F")
        self._a21 = self._buf[o_21:o_22].reshape(nb, nc)
        self._a22 = self._buf[o_22:].reshape(nb, nb)
        # A21 and A22 are never overwritten: their constants are set once, their other
        # entries outside the pattern stay zero; the band array and [A12 | rhs] are
        # overwritten by LAPACK and refilled from the template of that part
        self._buf[o_21 + plan.c21[0]] = plan.c21[1]
        self._buf[o_22 + plan.c22[0]] = plan.c22[1]
        self._o_21 = o_21
        src = np.concatenate([plan.core_src, plan.b12_src, plan.b21_src, plan.b22_src])
        # value_map: the values come as an extended vector and pattern entry i is value_map[i]
        src = src if value_map is None else np.asarray(value_map)[src]
        dst = np.concatenate([plan.core_dst, o_work + plan.b12_dst, o_21 + plan.b21_dst,
                              o_22 + plan.b22_dst])
        # the band array and [A12 | rhs] (overwritten by LAPACK) are refilled by one gather
        # from (values, constants of A12, 0): every position of that part has a source (0
        # off the pattern), which is faster than copying a template and scattering; A21 and
        # A22 by a scatter of their pattern entries
        head = dst < o_21
        self._tail = np.append(np.asarray(plan.c12[1], dtype=self.dtype), 0.0)
        self._fill_src = np.full(o_21, self._tail.size - 1, dtype=np.intp)
        self._fill_src[o_work + plan.c12[0]] = np.arange(plan.c12[0].size)
        self._fill_pattern = (dst[head], src[head])
        self._fill: np.ndarray | None = None     # built for values of size self._fill_nv
        self._fill_nv = -1
        self._src, self._dst = src[~head], dst[~head]
        self._unperm = np.argsort(plan.perm)
        self._perm_core, self._perm_border = plan.perm[:nc], plan.perm[nc:]
        self._rp = np.zeros(nb, dtype=self.dtype)     # border right-hand side (aux: 0)
        self._gbtrf, self._gbtrs, self._getrf, self._getrs = lapack.get_lapack_funcs(
            ("gbtrf", "gbtrs", "getrf", "getrs"), dtype=self.dtype)
        self._lu = self._ipiv = self._z = self._slu = self._spiv = None

    def factor(self, values: np.ndarray, rhs: np.ndarray | None = None) -> np.ndarray | None:
        """Factor the matrix whose pattern entries have ``values`` (in pattern order, or
        through the ``value_map`` given at construction); with a right-hand side ``rhs``
        (size,), also return the solution (one banded solve less)."""
        p = self.plan
        self._lu = None
        buf = self._buf
        nv = values.shape[0]
        if nv != self._fill_nv:
            self._fill, self._fill_nv = self._fill_map(nv), nv
        ext = np.concatenate([values, self._tail]).astype(self.dtype, copy=False)
        np.take(ext, self._fill, out=buf[: self._o_21], mode="clip")
        buf[self._dst] = values[self._src]
        lu, ipiv, info = self._gbtrf(self._ab, p.kl, p.ku, overwrite_ab=1)
        if info != 0:
            raise np.linalg.LinAlgError(f"singular banded core (gbtrf info {info})")
        nb = p.n_border
        work = self._work
        rp = None
        if rhs is not None:
            if rhs.dtype.kind == "c" and self.dtype.kind != "c":
                self._lu, self._ipiv = lu, ipiv
                self._schur(lu, ipiv)
                return self.solve(rhs)
            # the right-hand side in the plan's order: core part straight into the last
            # column of [A12 | rhs], border part (zeros for the auxiliary unknowns) aside
            np.take(rhs, self._perm_core, out=work[:, nb], mode="clip")
            rp = self._rp.copy()
            rp[: nb - p.n_aux] = rhs[self._perm_border]
        sol = self._schur(lu, ipiv, with_rhs=rp is not None)
        self._lu, self._ipiv = lu, ipiv
        if rp is None:
            return None
        return self._finish(sol[:, nb:], rp[:, None])[:, 0]

    def _fill_map(self, nv: int) -> np.ndarray:
        """Sources in (values (nv,), constants of A12, 0) of the band array and [A12 | rhs]."""
        fill = self._fill_src + nv
        dst, src = self._fill_pattern
        fill[dst] = src
        return fill

    def _schur(self, lu, ipiv, with_rhs: bool = False):
        """Z = A11^{-1} [A12 | rhs] in one gbtrs call and the LU of S = A22 - A21 Z."""
        p = self.plan
        nb = p.n_border
        ncol = nb + with_rhs
        sol = None
        if ncol:
            sol, _ = self._gbtrs(lu, p.kl, p.ku, self._work[:, :ncol], ipiv, overwrite_b=1)
        if nb:
            z = sol[:, :nb]
            slu, spiv, info2 = self._getrf(self._a22 - self._a21 @ z, overwrite_a=1)
            if info2 != 0:
                raise np.linalg.LinAlgError("singular Schur complement of the border")
            self._z, self._slu, self._spiv = z, slu, spiv
        return sol

    def _finish(self, z: np.ndarray, r2: np.ndarray) -> np.ndarray:
        """x from z = A11^{-1} r1 and the border right-hand side r2, back in original order."""
        p = self.plan
        xp = np.empty((p.size + p.n_aux, z.shape[1]), dtype=self.dtype)
        if p.n_border:
            x2, _ = self._getrs(self._slu, self._spiv, r2 - self._a21 @ z)
            xp[: p.n_core] = z - self._z @ x2
            xp[p.n_core:] = x2
        else:
            xp[:] = z
        return xp[self._unperm]

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """Solve with the current factorisation; ``rhs`` (size,) or (size, k)."""
        if self._lu is None:
            raise np.linalg.LinAlgError("no valid factorisation")
        rhs = np.asarray(rhs)
        if rhs.dtype.kind == "c" and self.dtype.kind != "c":
            return self.solve(rhs.real) + 1j * self.solve(rhs.imag)
        p = self.plan
        one = rhs.ndim == 1
        rp = np.asarray(rhs[p.perm], dtype=self.dtype)
        if one:
            rp = rp[:, None]
        if p.n_aux:
            rp = np.vstack([rp, np.zeros((p.n_aux, rp.shape[1]), dtype=self.dtype)])
        nc = p.n_core
        z, _ = self._gbtrs(self._lu, p.kl, p.ku, np.asfortranarray(rp[:nc]), self._ipiv,
                           overwrite_b=1)
        x = self._finish(z, rp[nc:])
        return x[:, 0] if one else x


# ---------------------------------------------------------------------------- general solves
def solve_bordered(a: sp.spmatrix, rhs: np.ndarray, sites: np.ndarray) -> np.ndarray:
    """Solve the square sparse system ``a x = rhs`` whose unknowns carry ``sites``.

    Equations are assumed to carry the same sites as the unknowns (true for the symmetric
    augmented and KKT matrices of this package). O(N) for banded + bordered structure.
    ``rhs`` may be (n,) or (n, k). When the banded core or the Schur complement is singular
    (degenerate configurations), falls back to SuperLU and then to dense least squares
    (up to DENSE_FALLBACK_MAX unknowns); beyond that the LinAlgError propagates.
    """
    a = sp.csr_matrix(a)
    a.sum_duplicates()
    try:
        coo = a.tocoo()
        lu = BorderedLU(_cached_plan(coo.row.astype(np.int64), coo.col.astype(np.int64),
                                     np.asarray(sites)),
                        np.result_type(a.dtype, float))
        lu.factor(coo.data)
        return lu.solve(rhs)
    except (np.linalg.LinAlgError, ValueError):
        pass
    return _fallback_solve(a, rhs)


def _fallback_solve(a: sp.spmatrix, rhs: np.ndarray) -> np.ndarray:
    try:
        return spla.splu(sp.csc_matrix(a), permc_spec="MMD_AT_PLUS_A").solve(np.asarray(rhs))
    except RuntimeError:
        if a.shape[0] > DENSE_FALLBACK_MAX:
            raise np.linalg.LinAlgError("singular bordered system") from None
        return dense_min_norm(a.toarray(), rhs)


def _matvec(rows: np.ndarray, cols: np.ndarray, vals: np.ndarray, v: np.ndarray,
            size: int) -> np.ndarray:
    """(sparse matrix given by its entries) @ v, O(nnz), real or complex."""
    prod = vals * v[cols]
    if prod.dtype.kind == "c":
        return (np.bincount(rows, prod.real, minlength=size)
                + 1j * np.bincount(rows, prod.imag, minlength=size))
    return np.bincount(rows, prod, minlength=size)


# ---------------------------------------------------------------------------- minimum norm
class AugmentedSolver:
    """Minimum-norm steps for a Jacobian of fixed pattern, from the augmented system.

    ``rows``, ``cols`` the Jacobian's nonzero pattern (m x k), ``row_sites``/``col_sites`` the
    hinge of each equation / unknown (-1: dense border). :meth:`factor` takes the Jacobian's
    values (in pattern order), scatters the augmented matrix ``[[I, J^H], [J, -d I]]`` into the
    workspaces of a :class:`BorderedLU` and factors it; :meth:`min_norm` and :meth:`solve` then
    cost one banded solve each. One solver object serves a whole Newton run (or a whole ascent):
    nothing is allocated per step but the vectors of the step itself.

    Examples
    --------
    >>> import numpy as np
    >>> from kaleidospace.moduli.equations import KaleidocycleEquations
    >>> eq = KaleidocycleEquations(8, "anti")
    >>> x = np.random.default_rng(0).normal(size=eq.n_unknowns)
    >>> s = augmented_solver(eq)
    >>> s.factor(eq.jacobian_values(x))
    >>> dx = s.min_norm(-eq.residual(x))
    >>> ref = np.linalg.lstsq(eq.jacobian_dense(x), -eq.residual(x), rcond=None)[0]
    >>> bool(np.max(np.abs(dx - ref)) < 1e-12)
    True
    """

    def __init__(self, rows: np.ndarray, cols: np.ndarray, shape: tuple[int, int],
                 row_sites: np.ndarray, col_sites: np.ndarray,
                 regularisation: float = DEFAULT_REGULARISATION, refine: int = 1,
                 plan: BorderedPlan | None = None):
        m, k = int(shape[0]), int(shape[1])
        self.shape = (m, k)
        self.rows = np.asarray(rows, dtype=np.int64)
        self.cols = np.asarray(cols, dtype=np.int64)
        self.regularisation = float(regularisation)
        self.refine = int(refine)
        self.plan = plan if plan is not None else _cached_plan(
            *_augmented_pattern(self.rows, self.cols, m, k), np.concatenate(
                [np.asarray(col_sites), np.asarray(row_sites)]))
        self._lus: dict = {}
        self._lu: BorderedLU | None = None
        self._vals: np.ndarray | None = None
        self._d = 0.0
        self._consts = np.zeros(2)

    def factor(self, values: np.ndarray, rhs: np.ndarray | None = None) -> np.ndarray | None:
        """Factor the augmented matrix of the Jacobian with nonzero ``values``. With ``rhs``
        (m,), also return the minimum-norm dx with J dx = rhs from the same banded solve
        (without refinement): the Newton step in one call."""
        values = np.asarray(values)
        dtype = np.result_type(values.dtype, float)
        lu = self._lus.get(dtype)
        if lu is None:
            lu = self._lus[dtype] = BorderedLU(self.plan, dtype, self._value_map(dtype))
        m, k = self.shape
        if not values.size:
            scale = 1.0
        elif values.dtype.kind == "c":
            scale = float(np.max(np.abs(values)))
        else:   # max |v| without the temporary |values|
            scale = max(float(values.max()), -float(values.min()))
        self._d = self.regularisation * max(scale, 1.0) ** 2
        self._vals = values
        self._lu = None
        consts = self._consts
        consts[0], consts[1] = 1.0, -self._d
        # the augmented matrix's values (I, J^H, J, -d I) through the value map of this dtype
        aug = (np.concatenate([values, values.conj(), consts]) if dtype.kind == "c"
               else np.concatenate([values, consts]))
        if rhs is None:
            lu.factor(aug)
            self._lu = lu
            return None
        full = np.zeros(k + m, dtype=np.result_type(dtype, rhs.dtype))
        full[k:] = rhs
        sol = lu.factor(aug, full)
        self._lu = lu
        return sol[:k]

    def _value_map(self, dtype: np.dtype) -> np.ndarray:
        """Pattern entries of [[I, J^H], [J, -d I]] (in the order of the plan's pattern) as
        indices into (values, [conj(values)], 1, -d)."""
        m, k = self.shape
        nnz = self.rows.size
        complex_ = np.dtype(dtype).kind == "c"
        one = 2 * nnz if complex_ else nnz
        vals = np.arange(nnz)
        return np.concatenate([np.full(k, one), vals + (nnz if complex_ else 0), vals,
                               np.full(m, one + 1)])

    def apply(self, u: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The augmented matrix times [u; w]: (u + J^H w, J u - d w)."""
        m, k = self.shape
        top = u + _matvec(self.cols, self.rows, self._vals.conj(), w, k)
        bottom = _matvec(self.rows, self.cols, self._vals, u, m) - self._d * w
        return top, bottom

    def solve(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Solve [[I, J^H], [J, -d I]] [u; w] = [a; b] (with ``refine`` refinement steps).

        With ``a = 0``: u is the minimum-norm solution of J u = b. With ``b = 0``: w are the
        least-squares multipliers, w = argmin |J^H w - a|, and u = a - J^H w is the component
        of a in ker J (the projected gradient when a is a gradient).
        """
        if self._lu is None:
            raise np.linalg.LinAlgError("no valid factorisation")
        k = self.shape[1]
        rhs = np.concatenate([a, b])
        sol = self._lu.solve(rhs)
        for _ in range(self.refine):
            top, bottom = self.apply(sol[:k], sol[k:])
            sol = sol + self._lu.solve(rhs - np.concatenate([top, bottom]))
        return sol[:k], sol[k:]

    def min_norm(self, rhs: np.ndarray) -> np.ndarray:
        """Minimum-norm dx with J dx = rhs (least squares when inconsistent)."""
        rhs = np.asarray(rhs)
        zero = np.zeros(self.shape[1], dtype=np.result_type(rhs.dtype, self._vals.dtype))
        return self.solve(zero, rhs)[0]


def _augmented_pattern(rows: np.ndarray, cols: np.ndarray, m: int,
                       k: int) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) of [[I, J^H], [J, -d I]] in the value order of :class:`AugmentedSolver`."""
    ik, im = np.arange(k), np.arange(m)
    return (np.concatenate([ik, cols, k + rows, k + im]),
            np.concatenate([ik, k + rows, cols, k + im]))


@lru_cache(maxsize=256)
def _equations_plan(n: int, sign: int, c_free: bool, gauge: bool) -> BorderedPlan:
    eq = KaleidocycleEquations(n, "oriented" if sign == 1 else "anti",
                               c=None if c_free else 0.0, gauge=gauge)
    rows, cols = eq.jacobian_pattern
    ar, ac = _augmented_pattern(rows, cols, eq.n_equations, eq.n_unknowns)
    return bordered_plan(ar, ac, np.concatenate([eq.column_sites, eq.row_sites]))


def augmented_solver(eq, regularisation: float = DEFAULT_REGULARISATION,
                     refine: int = 1) -> AugmentedSolver:
    """An :class:`AugmentedSolver` for the Jacobian of a
    :class:`~kaleidospace.moduli.equations.KaleidocycleEquations` form (its plan is cached per
    form; the workspaces are the new solver's own)."""
    rows, cols = eq.jacobian_pattern
    return AugmentedSolver(rows, cols, (eq.n_equations, eq.n_unknowns), eq.row_sites,
                           eq.column_sites, regularisation, refine,
                           plan=_equations_plan(eq.n, eq.sign, eq.c_free, eq.gauge))


@lru_cache(maxsize=512)
def _lwork(routine: str, kind: str, m: int, n: int, nrhs: int) -> int:
    """Workspace size of the LAPACK least-squares ``routine`` ('gels' or 'gelsy') for an
    (m, n) problem with nrhs right-hand sides, real (``kind`` 'f') or complex ('c'), from the
    routine's workspace query (cached per size)."""
    query = getattr(lapack, ("z" if kind == "c" else "d") + routine + "_lwork")
    work, info = query(m, n, nrhs, *((0.0,) if routine == "gelsy" else ()))
    return max(int(np.real(work)), 1) if info == 0 else max(m, n, 1) * (n + 64 + nrhs)


def dense_min_norm(a: np.ndarray, b: np.ndarray, rcond: float | None = None,
                   method: str = "gelsy") -> np.ndarray:
    """Minimum-norm least-squares solution x of the dense system a x = b (``b`` (m,) or
    (m, r)), real or complex, of any rank.

    ``method="gelsy"`` (default): LAPACK ``gelsy``, a complete orthogonal factorisation (QR
    with column pivoting, then the trailing rows of R annihilated), 2-5x faster than the SVD
    at the sizes of this package (20-200 unknowns) and the same minimum-norm solution; the
    numerical rank is the largest r whose leading triangular block has condition number below
    1/rcond. ``method="svd"``: ``numpy.linalg.lstsq`` (the rank from the singular values, cut
    at rcond * the largest). Default ``rcond`` eps * max(m, n) for both. The two agree to
    round-off times the condition number; where that is large (Newton runs ending on a
    singular stratum) their iterates part, so the batched steps of :func:`min_norm_steps`
    keep the SVD for their rank-deficient points, as before. Raises
    ``numpy.linalg.LinAlgError`` on non-finite input. The inputs are not modified.

    Examples
    --------
    >>> import numpy as np
    >>> a = np.array([[1.0, 1.0], [2.0, 2.0]])        # rank 1
    >>> dense_min_norm(a, np.array([1.0, 2.0]))
    array([0.5, 0.5])
    """
    if method == "svd":
        return np.linalg.lstsq(a, b, rcond=rcond)[0]
    if method != "gelsy":
        raise ValueError(f"method must be 'gelsy' or 'svd', got {method!r}")
    a = np.asarray(a)
    b = np.asarray(b)
    m, n = a.shape
    one = b.ndim == 1
    dtype = np.result_type(a.dtype, b.dtype, float)
    nrhs = 1 if one else b.shape[1]
    if m == 0 or n == 0:
        return np.zeros(n if one else (n, nrhs), dtype=dtype)
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise np.linalg.LinAlgError("non-finite entries in a least-squares problem")
    cond = np.finfo(float).eps * max(m, n) if rcond is None else float(rcond)
    bb = np.zeros((max(m, n), nrhs), dtype=dtype, order="F")
    bb[:m] = b[:, None] if one else b
    solve = lapack.zgelsy if dtype.kind == "c" else lapack.dgelsy
    _, x, _, _, info = solve(np.array(a, dtype=dtype, order="F"), bb, np.zeros(n, np.int32),
                             cond, _lwork("gelsy", dtype.kind, m, n, nrhs), overwrite_a=1,
                             overwrite_b=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"gelsy failed (info {info})")
    return x[:n, 0] if one else x[:n]


def min_norm_step(jac, rhs: np.ndarray, regularisation: float = DEFAULT_REGULARISATION,
                  row_sites: np.ndarray | None = None,
                  col_sites: np.ndarray | None = None, rcond: float | None = None,
                  refine: int = 1) -> np.ndarray:
    """Minimum-norm solution dx of J dx = rhs (least squares when inconsistent).

    ``jac`` dense: :func:`dense_min_norm` (complete orthogonal factorisation, any rank).
    ``jac`` sparse: the augmented
    system above, solved by the banded + bordered :class:`AugmentedSolver` when
    ``row_sites``/``col_sites`` are given (O(N); its plan is cached per pattern), else by
    SuperLU. ``refine`` steps of iterative refinement on the augmented system recover the
    accuracy lost to ill-conditioning. Real or complex.
    """
    if not sp.issparse(jac):
        return dense_min_norm(jac, rhs, rcond)
    m, k = jac.shape
    if row_sites is not None and col_sites is not None:
        coo = sp.coo_matrix(jac)
        coo.sum_duplicates()
        try:
            solver = AugmentedSolver(coo.row, coo.col, (m, k), row_sites, col_sites,
                                     regularisation, refine)
            solver.factor(coo.data)
            return solver.min_norm(rhs)
        except (np.linalg.LinAlgError, ValueError):
            pass
    jac = jac.tocsr()
    scale = float(abs(jac).max()) if jac.nnz else 1.0
    d = regularisation * max(scale, 1.0) ** 2
    aug = sp.bmat([[sp.identity(k, dtype=jac.dtype), jac.conj().T],
                   [jac, -d * sp.identity(m)]], format="csc")
    b = np.concatenate([np.zeros(k, dtype=np.result_type(rhs, jac.dtype)), rhs])
    try:
        solve = spla.splu(aug, permc_spec="MMD_AT_PLUS_A").solve
    except RuntimeError:  # exactly singular even with the regularisation
        return dense_min_norm(jac.toarray(), rhs, rcond)
    sol = solve(b)
    for _ in range(refine):
        sol = sol + solve(b - aug @ sol)
    return sol[:k]


#: the LQ (QR) step of min_norm_steps is used when min |L_ii| / max |L_ii| of its triangular
#: factor is above this; below it (near rank deficiency) the step of that point is the SVD one
QR_RANK_RATIO = 1e-8


def min_norm_steps(jac: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Minimum-norm solutions dx[k] of J[k] dx = rhs[k] for a stack of dense Jacobians
    ``jac`` (K, m, k) and right-hand sides (K, m): the batched form of :func:`min_norm_step`
    (real or complex).

    Each point is solved by one LAPACK ``gels`` call (the LQ factorisation of J when m <= k,
    minimum norm; its QR when m > k, least squares), which at these sizes is 1.5-3x faster
    than numpy's stacked QR of the whole stack plus the triangular solves. A point whose
    triangular factor is nearly singular (min |L_ii| <= :data:`QR_RANK_RATIO` max |L_ii|, or
    exactly singular, or not finite) gets the SVD step of :func:`dense_min_norm` (default
    ``rcond``) instead, so that rank-deficient Jacobians keep the cut-off of the one-point
    step; the steps agree with :func:`min_norm_step` to round-off. A row whose solve fails
    (non-finite input) is NaN.
    """
    jac = np.asarray(jac)
    rhs = np.asarray(rhs)
    kk, m, k = jac.shape
    dtype = np.result_type(jac.dtype, rhs.dtype, float)
    out = np.empty((kk, k), dtype=dtype)
    if kk == 0:
        return out
    if m == 0 or k == 0:
        out[:] = 0.0
        return out
    finite = np.all(np.isfinite(jac.reshape(kk, -1)), axis=1) & np.all(np.isfinite(rhs), axis=1)
    gels = lapack.zgels if dtype.kind == "c" else lapack.dgels
    lwork = _lwork("gels", dtype.kind, m, k, 1)
    mn = min(m, k)
    # one copy of the stack for all points: at[i].T is J[i] in Fortran order and rows of bb
    # are the right-hand sides padded to max(m, k); gels factors and solves in place (the
    # LQ / QR factor into at[i], the solution into bb[i]), so the loop is one call per point
    at = np.array(np.swapaxes(jac, 1, 2), dtype=dtype, order="C")
    bb = np.zeros((kk, max(m, k)), dtype=dtype)
    bb[:, :m] = rhs
    ok = np.zeros(kk, dtype=bool)
    for i in np.flatnonzero(finite).tolist():
        ok[i] = gels(at[i].T, bb[i][:, None], lwork=lwork, overwrite_a=1,
                     overwrite_b=1)[2] == 0
    diag = np.abs(np.diagonal(at, axis1=1, axis2=2)[:, :mn])
    full_rank = ok & (diag.min(axis=1) > QR_RANK_RATIO * diag.max(axis=1))
    out[full_rank] = bb[full_rank, :k]
    for i in np.flatnonzero(~full_rank).tolist():
        try:
            out[i] = dense_min_norm(jac[i], rhs[i], method="svd")
        except np.linalg.LinAlgError:   # (non-finite input)
            out[i] = np.nan
    return out

