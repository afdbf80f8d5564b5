r"""Batched evaluation of polynomial systems: K points at once, F and its Jacobian in one call.

A :class:`BatchSystem` evaluates a polynomial map :math:`F:\mathbb C^n \to \mathbb C^m` at the
rows of an array ``X`` of shape (K, n): :meth:`~BatchSystem.evaluate` returns (K, m),
:meth:`~BatchSystem.jacobian` (K, m, n), :meth:`~BatchSystem.evaluate_and_jacobian` both from
one pass. The batched tracker of :mod:`kaleidospace.homotopy.batch` works only through this
interface, so each step costs a few numpy calls for all K paths instead of K Python calls.

* :func:`compile_polynomials` compiles sympy polynomials once into a **straight-line program**
  (:class:`CompiledPolynomials`): the monomials needed by F and by its partial derivatives are
  closed under "drop one variable" and evaluated degree by degree, each monomial as its parent
  times one variable (one vectorised multiply per degree); F and the Jacobian are then sparse
  linear combinations of the monomial values (the coefficient and derivative matrices are built
  once). This is the vectorised analogue of HomotopyContinuation.jl's compiled
  ``System`` / Bertini's straight-line programs.
* :class:`KaleidocycleBatch` evaluates (eq:DH) with a leading path axis, O(N) work per path,
  for any choice of pinned coordinates: the fibre with b_0 = e_3 and
  b_1 = (sqrt(1 - c^2), 0, c) pinned (:meth:`KaleidocycleBatch.pinned_fibre`, complex c
  allowed), or the gauge-fixed c-free system (:meth:`KaleidocycleBatch.gauge`).
* :class:`SlicedBatch` (F with affine slices ``A x - a`` appended), :class:`RandomizedBatch`
  (``M F``), :class:`StackedBatch` and :class:`LoopedBatch` (a per-point system evaluated row by
  row, the slow fallback) compose systems.

Examples
--------
>>> import numpy as np, sympy
>>> x, y = sympy.symbols("x y")
>>> P = compile_polynomials([x**2 + 3*x*y - 1, y**3 - 2], [x, y])
>>> X = np.array([[1.0, 2.0], [0.5j, -1.0]])
>>> P.evaluate(X)[0].real.tolist(), P.jacobian(X)[0].real.tolist()
([6.0, 6.0], [[8.0, 3.0], [0.0, 12.0]])
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import scipy.sparse as sp

from ..errors import InvalidInputError

__all__ = ["BatchSystem", "CompiledPolynomials", "compile_polynomials", "compile_terms",
           "KaleidocycleBatch", "LinearBatch", "HomogenizedCombination",
           "HomogeneousTotalDegreeStart", "PatchedBatch",
           "SlicedBatch", "RandomizedBatch", "StackedBatch", "RowsBatch", "LoopedBatch",
           "TotalDegreeStart"]


class BatchSystem:
    """Interface of a batched polynomial map: ``n_unknowns``, ``n_equations``, ``degrees``
    and evaluation at the rows of X (K, n) (complex128 results)."""

    n_unknowns: int
    n_equations: int
    degrees: tuple[int, ...]

    def evaluate(self, X: np.ndarray) -> np.ndarray:
        """F at every row: (K, m)."""
        return self.evaluate_and_jacobian(X)[0]

    def jacobian(self, X: np.ndarray) -> np.ndarray:
        """dF/dx at every row: (K, m, n)."""
        return self.evaluate_and_jacobian(X)[1]

    def evaluate_and_jacobian(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def homogenize(self) -> BatchSystem:
        """The homogenized system in the unknowns (z_0, x) (n + 1), equation i of degree d_i:
        z_0^{d_i} F_i(x / z_0). Raises NotImplementedError where no exact form is known."""
        raise NotImplementedError(f"{type(self).__name__} cannot be homogenized")

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """F at one point x (n,)."""
        return self.evaluate(np.asarray(x, dtype=complex)[None, :])[0]


def _rows(X: np.ndarray, n: int) -> np.ndarray:
    X = np.asarray(X, dtype=complex)
    if X.ndim != 2 or X.shape[1] != n:
        raise InvalidInputError(f"points must have shape (K, {n}), got {X.shape}")
    return X


# ------------------------------------------------------------------ straight-line programs
class CompiledPolynomials(BatchSystem):
    """A straight-line program for F and its Jacobian (see :func:`compile_polynomials`).

    Attributes
    ----------
    exponents : ndarray (M, n)
        Exponent vectors of the evaluated monomials, by degree (row 0 is the constant 1).
    parent, variable : ndarray (M,)
        Monomial i (i >= 1) is monomial ``parent[i]`` times ``x[variable[i]]``.
    """

    def __init__(self, exponents: np.ndarray, coefficients: sp.csr_matrix,
                 derivatives: sp.csr_matrix, n_unknowns: int, n_equations: int,
                 degrees: tuple[int, ...]):
        self.exponents = exponents
        self.n_unknowns, self.n_equations = int(n_unknowns), int(n_equations)
        self.degrees = tuple(int(d) for d in degrees)
        m_count = exponents.shape[0]
        deg = exponents.sum(axis=1)
        parent = np.zeros(m_count, dtype=np.intp)
        variable = np.zeros(m_count, dtype=np.intp)
        index = {tuple(e): i for i, e in enumerate(exponents.tolist())}
        for i in range(1, m_count):
            e = exponents[i].copy()
            j = int(np.flatnonzero(e)[0])
            e[j] -= 1
            parent[i], variable[i] = index[tuple(e.tolist())], j
        self.parent, self.variable = parent, variable
        self._levels = [np.flatnonzero(deg == d) for d in range(1, int(deg.max(initial=0)) + 1)]
        # F = V @ C and vec(J) = V @ D; dense when small (numpy matmul beats sparse there)
        self._coef = self._pick(coefficients)
        self._deriv = self._pick(derivatives)

    terms: list = []

    @staticmethod
    def _pick(mat: sp.csr_matrix):
        size = mat.shape[0] * mat.shape[1]
        if size <= 2_000 or mat.nnz > 0.2 * size:
            return np.asarray(mat.toarray(), dtype=complex)
        return sp.csr_matrix(mat.T, dtype=complex)  # stored transposed: (out, M)

    @staticmethod
    def _apply(mat, V: np.ndarray) -> np.ndarray:
        if isinstance(mat, np.ndarray):
            return V @ mat
        return np.asarray((mat @ V.T).T)

    def monomials(self, X: np.ndarray) -> np.ndarray:
        """Values of all monomials of the program at the rows of X: (K, M)."""
        X = _rows(X, self.n_unknowns)
        V = np.empty((X.shape[0], self.exponents.shape[0]), dtype=complex)
        V[:, 0] = 1.0
        for lev in self._levels:
            V[:, lev] = V[:, self.parent[lev]] * X[:, self.variable[lev]]
        return V

    def evaluate(self, X: np.ndarray) -> np.ndarray:
        return self._apply(self._coef, self.monomials(X))

    def evaluate_and_jacobian(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        V = self.monomials(X)
        jac = self._apply(self._deriv, V).reshape(V.shape[0], self.n_equations, self.n_unknowns)
        return self._apply(self._coef, V), jac

    def jacobian(self, X: np.ndarray) -> np.ndarray:
        return self.evaluate_and_jacobian(X)[1]

    def homogenize(self) -> CompiledPolynomials:
        """The homogenized program in (z_0, x): every term of equation i times
        z_0^(d_i - |alpha|) (z_0 is unknown 0)."""
        terms = [(i, (self.degrees[i] - sum(mon),) + mon, c) for i, mon, c in self.terms]
        return compile_terms(terms, self.n_unknowns + 1, self.n_equations, self.degrees)


def compile_polynomials(expressions: Sequence, variables: Sequence) -> CompiledPolynomials:
    """Compile polynomials (sympy expressions = 0) in ``variables`` into a straight-line program.

    Raises
    ------
    InvalidInputError
        If an expression is not a polynomial in the variables with numeric coefficients.
    """
    import sympy  # (here: importing sympy costs ~0.7 s, most users never compile)

    variables = list(variables)
    n = len(variables)
    if n == 0:
        raise InvalidInputError("compile_polynomials needs at least one variable")
    terms: list[tuple[int, tuple[int, ...], complex]] = []
    for i, e in enumerate(expressions):
        try:
            poly = sympy.Poly(sympy.expand(sympy.sympify(e)), *variables)
            coeffs = [(tuple(int(k) for k in mon), complex(c)) for mon, c in poly.terms()]
        except (sympy.PolynomialError, TypeError) as exc:
            raise InvalidInputError(f"equation {i} is not a polynomial in {variables} with "
                                    f"numeric coefficients: {e} ({exc})") from None
        terms += [(i, mon, c) for mon, c in coeffs if c != 0]
    return compile_terms(terms, n, len(expressions))


def compile_terms(terms: Sequence[tuple[int, tuple[int, ...], complex]], n_unknowns: int,
                  n_equations: int, degrees: Sequence[int] | None = None
                  ) -> CompiledPolynomials:
    """The straight-line program of the polynomials given by their terms (equation index,
    exponent tuple, coefficient). ``degrees`` default to the largest term degree of each
    equation (0 for an empty one)."""
    n = int(n_unknowns)
    m_eq = int(n_equations)
    terms = [(int(i), tuple(int(v) for v in mon), complex(c)) for i, mon, c in terms if c != 0]
    if degrees is None:
        deg = [0] * m_eq
        for i, mon, _ in terms:
            deg[i] = max(deg[i], sum(mon))
        degrees = deg
    monos: set[tuple[int, ...]] = {(0,) * n}
    for _, mon, _ in terms:
        monos.add(mon)
        for j in np.flatnonzero(mon):
            monos.add(tuple(v - (k == j) for k, v in enumerate(mon)))
    # close under "parent" (drop one power of the first variable present)
    stack = list(monos)
    while stack:
        mon = stack.pop()
        nz = [k for k, v in enumerate(mon) if v]
        if nz:
            par = tuple(v - (k == nz[0]) for k, v in enumerate(mon))
            if par not in monos:
                monos.add(par)
                stack.append(par)
    order = sorted(monos, key=lambda m: (sum(m), tuple(-v for v in m)))
    index = {m: i for i, m in enumerate(order)}
    rows, cols, vals = [], [], []
    drows, dcols, dvals = [], [], []
    for i, mon, c in terms:
        rows.append(index[mon])
        cols.append(i)
        vals.append(c)
        for j in np.flatnonzero(mon):
            low = tuple(v - (k == j) for k, v in enumerate(mon))
            drows.append(index[low])
            dcols.append(i * n + int(j))
            dvals.append(c * mon[j])
    size = len(order)
    coef = sp.csr_matrix((np.array(vals, complex), (rows, cols)), shape=(size, m_eq))
    deriv = sp.csr_matrix((np.array(dvals, complex), (drows, dcols)), shape=(size, m_eq * n))
    out = CompiledPolynomials(np.array(order, dtype=np.int64).reshape(size, n), coef, deriv,
                              n, m_eq, tuple(degrees))
    out.terms = terms
    return out


# ------------------------------------------------------------------ (eq:DH) with a path axis
#: the nonzero entries (row, column) of a cross-product matrix [w]_x, with their values
#: -w_z, w_y, w_z, -w_x, -w_y, w_x (see _cross_entries)
_CROSS_ENTRIES = ((0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1))


def _cross_entries(w: np.ndarray) -> np.ndarray:
    """Values of the entries _CROSS_ENTRIES of [w]_x for w (..., 3): shape (..., 6)."""
    wx, wy, wz = w[..., 0], w[..., 1], w[..., 2]
    return np.stack([-wz, wy, wz, -wx, -wy, wx], axis=-1)


def _neighbours(b: np.ndarray, sign: int) -> tuple[np.ndarray, np.ndarray]:
    """b_{n+1} and b_{n-1} for b (K, N, 3), with b_N = s b_0 and b_{-1} = s b_{N-1}."""
    nxt = np.empty_like(b)
    nxt[:, :-1] = b[:, 1:]
    nxt[:, -1] = sign * b[:, 0]
    prv = np.empty_like(b)
    prv[:, 1:] = b[:, :-1]
    prv[:, 0] = sign * b[:, -1]
    return nxt, prv


def _residual_full(b: np.ndarray, nxt: np.ndarray, c: np.ndarray) -> np.ndarray:
    """(norm, dot, closure) rows of (eq:DH) for b (K, N, 3): (K, 2N + 3)."""
    cl = np.stack([(nxt[..., 1] * b[..., 2] - nxt[..., 2] * b[..., 1]).sum(axis=1),
                   (nxt[..., 2] * b[..., 0] - nxt[..., 0] * b[..., 2]).sum(axis=1),
                   (nxt[..., 0] * b[..., 1] - nxt[..., 1] * b[..., 0]).sum(axis=1)], axis=1)
    return np.concatenate([(b * b).sum(axis=2) - 1.0, (b * nxt).sum(axis=2) - c[:, None], cl],
                          axis=1)


class KaleidocycleBatch(BatchSystem):
    r"""(eq:DH) evaluated for K points at once, with some coordinates pinned.

    The full layout is that of :class:`~kaleidospace.moduli.equations.KaleidocycleEquations`
    (c free): unknowns :math:`(b_0, \dots, b_{N-1}, c)` (3N + 1), equations ``norm_n``,
    ``dot_n`` (:math:`\langle b_n, b_{n+1}\rangle - c`, :math:`b_N = s b_0`) and the three
    ``closure`` rows :math:`\sum_n b_{n+1} \times b_n` (2N + 3). A batch system keeps the
    unknowns ``free`` (column indices of the full layout; the others take the (complex) values
    ``pinned``) and the equations ``rows``. The values are those of ``KaleidocycleEquations``
    (tests check the agreement); the batch form exists because the tracker needs them with a
    leading path axis.

    Parameters
    ----------
    n : int
    orientation : {'anti', 'oriented'}
    free : array of int
        Full-layout columns that are unknowns (in this order).
    pinned : array (3N + 1,) complex
        Values of the full layout (the free entries are ignored).
    rows : array of int
        Full-layout equation rows kept (in this order).
    name : str
    """

    def __init__(self, n: int, orientation: str, free, pinned, rows, name: str = "(eq:DH)"):
        from ..moduli.validation import check_n, orientation_sign

        self.n = check_n(n)
        self.orientation = orientation
        self.sign = orientation_sign(orientation)
        self.free = np.asarray(free, dtype=np.intp)
        self.pinned = np.asarray(pinned, dtype=complex)
        self.rows = np.asarray(rows, dtype=np.intp)
        self.n_unknowns, self.n_equations = self.free.size, self.rows.size
        self.name = name
        n3 = 3 * self.n
        hinge = np.arange(self.n)
        k3 = np.arange(3)
        self._norm_r = np.repeat(hinge, 3)
        self._norm_c = (3 * hinge[:, None] + k3).ravel()
        self._dot_r = np.repeat(self.n + hinge, 3)
        self._dot_c_self = self._norm_c
        self._dot_c_next = (3 * ((hinge + 1) % self.n)[:, None] + k3).ravel()
        # d closure / d b_k = [b_{k+1} - b_{k-1}]_x: its six nonzero entries (i, j) per hinge,
        # in the order of _CROSS_ENTRIES
        ci = np.array([i for i, _ in _CROSS_ENTRIES])
        cj = np.array([j for _, j in _CROSS_ENTRIES])
        self._clo_r = np.broadcast_to(2 * self.n + ci, (self.n, 6)).ravel()
        self._clo_c = (3 * hinge[:, None] + cj[None, :]).ravel()
        self._wrap = np.where(hinge == self.n - 1, self.sign, 1.0)[:, None]
        self._c_col = n3
        self.degrees = self._degrees()
        # the Jacobian entries in the order of _entry_values, mapped to the kept rows / free
        # columns (so that only those are written)
        full_r = np.concatenate([self._norm_r, self._dot_r, self._dot_r,
                                 self.n + hinge, self._clo_r])
        full_c = np.concatenate([self._norm_c, self._dot_c_self, self._dot_c_next,
                                 np.full(self.n, n3), self._clo_c])
        row_map = np.full(2 * self.n + 3, -1)
        row_map[self.rows] = np.arange(self.rows.size)
        col_map = np.full(n3 + 1, -1)
        col_map[self.free] = np.arange(self.free.size)
        rr, cc = row_map[full_r], col_map[full_c]
        self._keep = np.flatnonzero((rr >= 0) & (cc >= 0))
        self._red_r, self._red_c = rr[self._keep], cc[self._keep]

    def _degrees(self) -> tuple[int, ...]:
        """Total degree of each kept row given the pinned coordinates (1 or 2)."""
        n, free = self.n, set(self.free.tolist())
        out = []
        for r in self.rows.tolist():
            if r < n:
                deg = 2 if any(3 * r + k in free for k in range(3)) else 0
            elif r < 2 * n:
                k = r - n
                a = any(3 * k + j in free for j in range(3))
                b = any(3 * ((k + 1) % n) + j in free for j in range(3))
                deg = 2 if (a and b) else (1 if (a or b or self._c_col in free) else 0)
            else:
                deg = 2
            out.append(deg)
        return tuple(out)

    # ---------------------------------------------------------------- constructors
    @classmethod
    def pinned_fibre(cls, n: int, orientation: str, c: complex) -> KaleidocycleBatch:
        """The fibre with b_0 = e_3 and b_1 = (sqrt(1 - c^2), 0, c) pinned.

        Unknowns b_2..b_{N-1} (3N - 6); equations ``norm_2..norm_{N-1}``, ``dot_1..dot_{N-1}``,
        ``closure`` (2N): the rows of
        :func:`kaleidospace.homotopy.witness.kaleidocycle_fibre_system`. For complex c the
        principal square root is taken.
        """
        c = complex(c)
        pinned = np.zeros(3 * n + 1, dtype=complex)
        pinned[2] = 1.0
        pinned[3], pinned[5] = np.sqrt(1.0 - c * c), c
        pinned[3 * n] = c
        rows = np.r_[np.arange(2, n), n + np.arange(1, n), 2 * n + np.arange(3)]
        return cls(n, orientation, np.arange(6, 3 * n), pinned, rows,
                   name=f"pinned fibre N={n} {orientation} c={c:g}")

    @classmethod
    def gauge(cls, n: int, orientation: str, c: complex | None = None) -> KaleidocycleBatch:
        """The gauge-fixed system b_0 = e_3, b_{1,y} = 0 (``KaleidocycleEquations`` with
        ``gauge=True``): unknowns b_{1,x}, b_{1,z}, b_2..b_{N-1} (and c when ``c`` is None);
        equations ``norm_1..``, ``dot_0..``, ``closure``."""
        pinned = np.zeros(3 * n + 1, dtype=complex)
        pinned[2] = 1.0
        free = [3, 5] + list(range(6, 3 * n))
        if c is None:
            free.append(3 * n)
        else:
            pinned[3 * n] = complex(c)
        rows = np.r_[np.arange(1, n), n + np.arange(n), 2 * n + np.arange(3)]
        what = "c free" if c is None else f"c={complex(c):g}"
        return cls(n, orientation, free, pinned, rows, name=f"gauge N={n} {orientation} {what}")

    # ---------------------------------------------------------------- evaluation
    def full(self, X: np.ndarray) -> np.ndarray:
        """Full-layout vectors (K, 3N + 1) of the rows of X."""
        X = _rows(X, self.n_unknowns)
        Z = np.broadcast_to(self.pinned, (X.shape[0], self.pinned.size)).copy()
        Z[:, self.free] = X
        return Z

    def _values(self, Z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Full residual (K, 2N + 3) and the Jacobian entries in the order of the index
        arrays (K, nnz)."""
        n, k = self.n, Z.shape[0]
        b = Z[:, : 3 * n].reshape(k, n, 3)
        nxt, prv = _neighbours(b, self.sign)
        res = _residual_full(b, nxt, Z[:, 3 * n])
        vals = np.concatenate([2.0 * b.reshape(k, -1), nxt.reshape(k, -1),
                               (self._wrap * b).reshape(k, -1), np.full((k, n), -1.0 + 0j),
                               _cross_entries(nxt - prv).reshape(k, -1)], axis=1)
        return res, vals

    def evaluate_full(self, Z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Residual (K, 2N + 3) and Jacobian (K, 2N + 3, 3N + 1) of the full c-free form."""
        Z = np.asarray(Z, dtype=complex)
        res, vals = self._values(Z)
        n = self.n
        rows = np.concatenate([self._norm_r, self._dot_r, self._dot_r, n + np.arange(n),
                               self._clo_r])
        cols = np.concatenate([self._norm_c, self._dot_c_self, self._dot_c_next,
                               np.full(n, 3 * n), self._clo_c])
        jac = np.zeros((Z.shape[0], 2 * n + 3, 3 * n + 1), dtype=complex)
        jac[:, rows, cols] = vals
        return res, jac

    def evaluate(self, X: np.ndarray) -> np.ndarray:
        n, Z = self.n, self.full(X)
        b = Z[:, : 3 * n].reshape(Z.shape[0], n, 3)
        nxt, _ = _neighbours(b, self.sign)
        return _residual_full(b, nxt, Z[:, 3 * n])[:, self.rows]

    def evaluate_and_jacobian(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        res, vals = self._values(self.full(X))
        jac = np.zeros((vals.shape[0], self.n_equations, self.n_unknowns), dtype=complex)
        jac[:, self._red_r, self._red_c] = vals[:, self._keep]
        return res[:, self.rows], jac

    def terms(self) -> list[tuple[int, tuple[int, ...], complex]]:
        """The kept equations as polynomial terms in the free unknowns (for
        :func:`compile_terms`): (row, exponent tuple, coefficient)."""
        n = self.n
        col_index = {int(c): i for i, c in enumerate(self.free.tolist())}

        def entry(col):
            return (col_index[col], 1.0) if col in col_index else (None, self.pinned[col])

        def hinge(k):
            sgn = self.sign if k == n else 1
            return [(v, sgn * a) for v, a in (entry(3 * (k % n) + j) for j in range(3))]

        def product(e1, e2, coef):
            (v1, a1), (v2, a2) = e1, e2
            mon = [0] * self.n_unknowns
            value = coef
            for v, a in ((v1, a1), (v2, a2)):
                if v is None:
                    value = value * a
                else:
                    mon[v] += 1
            return tuple(mon), value

        rows: dict[int, dict] = {}
        zero = (0,) * self.n_unknowns
        for r in self.rows.tolist():
            acc: dict[tuple[int, ...], complex] = {}

            def add(mon, val, acc=acc):
                acc[mon] = acc.get(mon, 0) + complex(val)

            if r < n:
                for e in hinge(r):
                    add(*product(e, e, 1.0))
                add(zero, -1.0)
            elif r < 2 * n:
                k = r - n
                for e1, e2 in zip(hinge(k), hinge(k + 1), strict=True):
                    add(*product(e1, e2, 1.0))
                cv, ca = entry(3 * n)
                if cv is None:
                    add(zero, -ca)
                else:
                    mon = [0] * self.n_unknowns
                    mon[cv] = 1
                    add(tuple(mon), -1.0)
            else:
                i = r - 2 * n
                j1, j2 = (i + 1) % 3, (i + 2) % 3
                for k in range(n):
                    u, w = hinge(k + 1), hinge(k)  # (u x w)_i = u_j1 w_j2 - u_j2 w_j1
                    add(*product(u[j1], w[j2], 1.0))
                    add(*product(u[j2], w[j1], -1.0))
            rows[r] = acc
        out = []
        for i, r in enumerate(self.rows.tolist()):
            out += [(i, mon, c) for mon, c in rows[r].items() if abs(c) > 0]
        return out

    def homogenize(self) -> CompiledPolynomials:
        """The homogenized system (z_0, free unknowns), exact (compiled from the terms)."""
        return compile_terms(self.terms(), self.n_unknowns, self.n_equations,
                             self.degrees).homogenize()

    def __repr__(self) -> str:
        return (f"KaleidocycleBatch({self.name}: {self.n_unknowns} unknowns, "
                f"{self.n_equations} equations)")


# ------------------------------------------------------------------ derived systems
class SlicedBatch(BatchSystem):
    """F with the affine slice equations ``A x - a`` appended."""

    def __init__(self, base: BatchSystem, a_mat: np.ndarray, a_vec: np.ndarray):
        self.base = base
        self.a_mat = np.atleast_2d(np.asarray(a_mat, dtype=complex))
        self.a_vec = np.atleast_1d(np.asarray(a_vec, dtype=complex))
        self.n_unknowns = base.n_unknowns
        self.n_equations = base.n_equations + self.a_vec.size
        self.degrees = tuple(base.degrees) + (1,) * self.a_vec.size

    def evaluate(self, X):
        X = _rows(X, self.n_unknowns)
        return np.concatenate([self.base.evaluate(X), X @ self.a_mat.T - self.a_vec], axis=1)

    def evaluate_and_jacobian(self, X):
        X = _rows(X, self.n_unknowns)
        f, j = self.base.evaluate_and_jacobian(X)
        m = self.base.n_equations
        jac = np.empty((X.shape[0], self.n_equations, self.n_unknowns), dtype=complex)
        jac[:, :m] = j
        jac[:, m:] = self.a_mat
        return np.concatenate([f, X @ self.a_mat.T - self.a_vec], axis=1), jac

    def homogenize(self) -> BatchSystem:
        lin = LinearBatch(np.hstack([-self.a_vec[:, None], self.a_mat]))
        return StackedBatch([self.base.homogenize(), lin])


class RandomizedBatch(BatchSystem):
    """``M F`` for a (k, m) matrix M (randomisation, "squaring up")."""

    def __init__(self, base: BatchSystem, matrix: np.ndarray, degrees: Sequence[int]):
        self.base = base
        self.matrix = np.asarray(matrix, dtype=complex)
        self.n_unknowns, self.n_equations = base.n_unknowns, self.matrix.shape[0]
        self.degrees = tuple(int(d) for d in degrees)
        # rows that merely select one equation are copied, the others combined
        nz = self.matrix != 0
        pick = (nz.sum(axis=1) == 1) & np.isclose(np.abs(self.matrix).sum(axis=1), 1.0) \
            & (self.matrix[np.arange(len(nz)), nz.argmax(axis=1)] == 1.0)
        self._pick_rows = np.flatnonzero(pick)
        self._pick_src = nz.argmax(axis=1)[pick]
        self._mix_rows = np.flatnonzero(~pick)
        self._mix = self.matrix[~pick]

    def evaluate(self, X):
        return self.base.evaluate(X) @ self.matrix.T

    def evaluate_and_jacobian(self, X):
        f, j = self.base.evaluate_and_jacobian(X)
        jac = np.empty((j.shape[0], self.n_equations, j.shape[2]), dtype=complex)
        jac[:, self._pick_rows] = j[:, self._pick_src]
        if self._mix_rows.size:
            jac[:, self._mix_rows] = np.matmul(self._mix, j)
        return f @ self.matrix.T, jac

    def homogenize(self) -> BatchSystem:
        """Row i = sum_j M_ij z_0^(D_i - d_j) f_j^h (each combined equation raised to the
        row's degree D_i; Sommese & Wampler 2005, section 13.5)."""
        return HomogenizedCombination(self.base.homogenize(), self.matrix, self.degrees,
                                      self.base.degrees)


class StackedBatch(BatchSystem):
    """The equations of several systems in the same unknowns, one after the other."""

    def __init__(self, parts: Sequence[BatchSystem]):
        self.parts = list(parts)
        self.n_unknowns = self.parts[0].n_unknowns
        if any(p.n_unknowns != self.n_unknowns for p in self.parts):
            raise InvalidInputError("stacked systems must have the same unknowns")
        self.n_equations = sum(p.n_equations for p in self.parts)
        self.degrees = tuple(d for p in self.parts for d in p.degrees)

    def evaluate(self, X):
        return np.concatenate([p.evaluate(X) for p in self.parts], axis=1)

    def evaluate_and_jacobian(self, X):
        out = [p.evaluate_and_jacobian(X) for p in self.parts]
        return (np.concatenate([f for f, _ in out], axis=1),
                np.concatenate([j for _, j in out], axis=1))

    def homogenize(self) -> BatchSystem:
        return StackedBatch([p.homogenize() for p in self.parts])


class RowsBatch(BatchSystem):
    """The equations ``rows`` of a system (a sub-system)."""

    def __init__(self, base: BatchSystem, rows: Sequence[int]):
        self.base = base
        self.rows = np.asarray(rows, dtype=np.intp)
        self.n_unknowns, self.n_equations = base.n_unknowns, self.rows.size
        self.degrees = tuple(base.degrees[i] for i in self.rows.tolist())

    def evaluate(self, X):
        return self.base.evaluate(X)[:, self.rows]

    def evaluate_and_jacobian(self, X):
        f, j = self.base.evaluate_and_jacobian(X)
        return f[:, self.rows], j[:, self.rows]

    def homogenize(self) -> BatchSystem:
        return RowsBatch(self.base.homogenize(), self.rows)


class LoopedBatch(BatchSystem):
    """A per-point system (``residual(x)``, ``jacobian(x)``) evaluated row by row (slow; the
    fallback for systems without a batched evaluator)."""

    def __init__(self, residual: Callable, jacobian: Callable, n_unknowns: int,
                 n_equations: int, degrees: Sequence[int]):
        self.residual, self.jacobian_fn = residual, jacobian
        self.n_unknowns, self.n_equations = int(n_unknowns), int(n_equations)
        self.degrees = tuple(int(d) for d in degrees)

    def _jac(self, x):
        j = self.jacobian_fn(x)
        return j.toarray() if hasattr(j, "toarray") else np.asarray(j)

    def evaluate(self, X):
        X = _rows(X, self.n_unknowns)
        return np.array([np.asarray(self.residual(x), dtype=complex) for x in X],
                        dtype=complex).reshape(X.shape[0], self.n_equations)

    def evaluate_and_jacobian(self, X):
        X = _rows(X, self.n_unknowns)
        jac = np.array([self._jac(x) for x in X], dtype=complex)
        return self.evaluate(X), jac.reshape(X.shape[0], self.n_equations, self.n_unknowns)


class TotalDegreeStart(BatchSystem):
    """G_i(x) = x_i^{d_i} - 1 (the start system of the total-degree homotopy)."""

    def __init__(self, degrees: Sequence[int]):
        self.d = np.asarray(degrees, dtype=int)
        self.n_unknowns = self.n_equations = self.d.size
        self.degrees = tuple(int(v) for v in self.d)
        self._diag = np.arange(self.d.size)

    def evaluate(self, X):
        return np.asarray(X, dtype=complex) ** self.d - 1.0

    def evaluate_and_diagonal(self, X):
        """G and the diagonal of its (diagonal) Jacobian, both (K, n)."""
        X = np.asarray(X, dtype=complex)
        low = X ** (self.d - 1)
        return low * X - 1.0, self.d * low

    def evaluate_and_jacobian(self, X):
        g, dg = self.evaluate_and_diagonal(X)
        jac = np.zeros((g.shape[0], self.d.size, self.d.size), dtype=complex)
        jac[:, self._diag, self._diag] = dg
        return g, jac

    def homogenize(self) -> BatchSystem:
        return HomogeneousTotalDegreeStart(self.d)


# ------------------------------------------------------------------ projective pieces
class LinearBatch(BatchSystem):
    """Z -> Z M^T (homogeneous linear equations; M of shape (k, n))."""

    def __init__(self, matrix: np.ndarray):
        self.matrix = np.atleast_2d(np.asarray(matrix, dtype=complex))
        self.n_equations, self.n_unknowns = self.matrix.shape
        self.degrees = (1,) * self.n_equations

    def evaluate(self, X):
        return np.asarray(X, dtype=complex) @ self.matrix.T

    def evaluate_and_jacobian(self, X):
        X = np.asarray(X, dtype=complex)
        return X @ self.matrix.T, np.broadcast_to(self.matrix, (X.shape[0],) + self.matrix.shape)


class HomogenizedCombination(BatchSystem):
    """Row i = sum_j M_ij z_0^(D_i - d_j) g_j(Z) for homogeneous g_j of degree d_j (z_0 is
    unknown 0); M_ij must vanish where d_j > D_i."""

    def __init__(self, base: BatchSystem, matrix: np.ndarray, row_degrees, base_degrees):
        self.base = base
        self.matrix = np.asarray(matrix, dtype=complex)
        self.expo = np.subtract.outer(np.asarray(row_degrees), np.asarray(base_degrees))
        if np.any((self.expo < 0) & (self.matrix != 0)):
            raise InvalidInputError("a randomized row combines an equation of higher degree")
        self.expo = np.maximum(self.expo, 0)
        self.n_unknowns, self.n_equations = base.n_unknowns, self.matrix.shape[0]
        self.degrees = tuple(int(d) for d in row_degrees)

    def _weights(self, z0):
        w = self.matrix[None] * z0[:, None, None] ** self.expo[None]
        with np.errstate(all="ignore"):
            dw = np.where(self.expo[None] > 0, self.matrix[None] * self.expo[None]
                          * z0[:, None, None] ** np.maximum(self.expo - 1, 0)[None], 0)
        return w, dw

    def evaluate(self, X):
        X = np.asarray(X, dtype=complex)
        w, _ = self._weights(X[:, 0])
        return np.einsum("kim,km->ki", w, self.base.evaluate(X))

    def evaluate_and_jacobian(self, X):
        X = np.asarray(X, dtype=complex)
        g, jg = self.base.evaluate_and_jacobian(X)
        w, dw = self._weights(X[:, 0])
        jac = np.matmul(w, jg)
        jac[:, :, 0] += np.einsum("kim,km->ki", dw, g)
        return np.einsum("kim,km->ki", w, g), jac


class HomogeneousTotalDegreeStart(BatchSystem):
    """z_i^{d_i} - z_0^{d_i}, i = 1..n (the homogenized total-degree start system)."""

    def __init__(self, degrees: Sequence[int]):
        self.d = np.asarray(degrees, dtype=int)
        self.n_equations = self.d.size
        self.n_unknowns = self.d.size + 1
        self.degrees = tuple(int(v) for v in self.d)
        self._i = np.arange(self.d.size)

    def evaluate_and_jacobian(self, X):
        X = np.asarray(X, dtype=complex)
        z0, z = X[:, :1], X[:, 1:]
        lz, l0 = z ** (self.d - 1), z0 ** (self.d - 1)
        jac = np.zeros((X.shape[0], self.d.size, self.d.size + 1), dtype=complex)
        jac[:, self._i, self._i + 1] = self.d * lz
        jac[:, :, 0] = -self.d * l0
        return lz * z - l0 * z0, jac


class PatchedBatch(BatchSystem):
    """A homogeneous system with the affine chart h . Z = 1 appended (last equation)."""

    def __init__(self, base: BatchSystem, patch: np.ndarray):
        self.base = base
        self.patch = np.asarray(patch, dtype=complex)
        self.n_unknowns = base.n_unknowns
        self.n_equations = base.n_equations + 1
        self.degrees = tuple(base.degrees) + (1,)

    def evaluate(self, X):
        X = np.asarray(X, dtype=complex)
        return np.concatenate([self.base.evaluate(X), (X @ self.patch - 1.0)[:, None]], axis=1)

    def evaluate_and_jacobian(self, X):
        X = np.asarray(X, dtype=complex)
        f, j = self.base.evaluate_and_jacobian(X)
        jp = np.broadcast_to(self.patch, (X.shape[0], 1, self.patch.size))
        return (np.concatenate([f, (X @ self.patch - 1.0)[:, None]], axis=1),
                np.concatenate([j, jp], axis=1))
