r"""The symbolic system (eq:DH) built with sympy.

:class:`KaleidocycleSystem` holds the unknowns, the equations (in the order of
:class:`~kaleidospace.moduli.equations.KaleidocycleEquations`: ``norm``, ``dot``, ``closure``),
the Jacobian and the dimension counts, for the full form (with the O(3) action) or the
gauge-fixed form modulo O(3) (b_0 = e_3, b_{1,y} = 0; see :mod:`kaleidospace.moduli.gauge`).
It renders as LaTeX in Jupyter.

Symbols are named ``b{n}x``, ``b{n}y``, ``b{n}z`` and ``c`` (names every exporter accepts);
LaTeX shows them as :math:`b_{n,x}` and so on.
"""

from __future__ import annotations

import numbers
from functools import cached_property

import numpy as np
import sympy

from .validation import check_c, check_n, check_orientation, orientation_sign

__all__ = ["KaleidocycleSystem", "SystemCounts"]

AXES = "xyz"


class SystemCounts(dict):
    """Integer counts of a system (a dict with attribute access)."""

    __getattr__ = dict.__getitem__


def _symbol(n: int, axis: str) -> sympy.Symbol:
    return sympy.Symbol(f"b{n}{axis}", real=True)


class KaleidocycleSystem:
    """The polynomial system (eq:DH) for N hinges.

    Parameters
    ----------
    n : int
        N >= 3.
    orientation : {'oriented', 'anti'}
    c : None, number or sympy expression
        ``None``: c is an unknown (the system of M_N). A number in [-1, 1] or a sympy
        expression (e.g. a parameter symbol): the fibre system, c not an unknown.
    gauge : bool
        Gauge-fixed form modulo O(3) (True) or the full form with the O(3) action (False).

    Examples
    --------
    >>> s = KaleidocycleSystem(6, "anti")
    >>> s.counts["n_unknowns"], s.counts["n_equations"], s.counts["expected_dim"]
    (19, 15, 1)
    >>> s.equations[6]
    b0x*b1x + b0y*b1y + b0z*b1z - c
    """

    def __init__(self, n: int, orientation: str, c: object = None, gauge: bool = False):
        self.n = check_n(n)
        self.orientation = check_orientation(orientation)
        self.sign = orientation_sign(self.orientation)
        self.gauge = bool(gauge)
        if c is None:
            self.c = sympy.Symbol("c", real=True)
            self.c_free = True
        elif isinstance(c, sympy.Basic) and not c.is_number:
            self.c = c
            self.c_free = False
        else:
            value = check_c(c)
            self.c = sympy.nsimplify(c) if isinstance(c, numbers.Rational) else (
                c if isinstance(c, sympy.Basic) else sympy.Float(value, 17))
            self.c_free = False

    # ------------------------------------------------------------------ structure
    @cached_property
    def hinges(self) -> sympy.Matrix:
        """N x 3 matrix of hinge coordinates (symbols, or pinned numbers in the gauge)."""
        rows = []
        for n in range(self.n):
            row = [_symbol(n, a) for a in AXES]
            if self.gauge and n == 0:
                row = [sympy.Integer(0), sympy.Integer(0), sympy.Integer(1)]
            elif self.gauge and n == 1:
                row[1] = sympy.Integer(0)
            rows.append(row)
        return sympy.Matrix(rows)

    @cached_property
    def variables(self) -> list[sympy.Symbol]:
        """The unknowns in the order of the numeric evaluator (b row by row, then c)."""
        out = [e for e in self.hinges if isinstance(e, sympy.Symbol)]
        if self.c_free:
            out.append(self.c)
        return out

    def _hinge(self, k: int) -> sympy.Matrix:
        if k == self.n:
            return self.sign * self.hinges.row(0)
        return self.hinges.row(k)

    @cached_property
    def equations(self) -> list[sympy.Expr]:
        """norm_n (n >= 1 in the gauge), dot_n, closure_{x,y,z}, as expressions = 0."""
        norms = [sympy.expand(self._hinge(k).dot(self._hinge(k)) - 1) for k in range(self.n)]
        if self.gauge:
            norms = norms[1:]
        dots = [sympy.expand(self._hinge(k).dot(self._hinge(k + 1)) - self.c)
                for k in range(self.n)]
        closure = sympy.zeros(1, 3)
        for k in range(self.n):
            closure += self._hinge(k + 1).cross(self._hinge(k))
        return norms + dots + [sympy.expand(e) for e in closure]

    @cached_property
    def jacobian(self) -> sympy.Matrix:
        """d equations / d variables."""
        return sympy.Matrix(self.equations).jacobian(self.variables)

    @property
    def counts(self) -> SystemCounts:
        """n_unknowns, n_equations, expected_dim (of M_N mod O(3)), expected_fibre_dim,
        group_dim (3 for the full form, 0 in the gauge) and the form's own expected
        dimension ``solution_dim`` (mod O(3))."""
        return SystemCounts(
            n_unknowns=len(self.variables), n_equations=len(self.equations),
            expected_dim=self.n - 5, expected_fibre_dim=self.n - 6,
            group_dim=0 if self.gauge else 3,
            solution_dim=self.n - 5 - (0 if self.c_free else 1),
        )

    # ------------------------------------------------------------------ numerics
    def lambdify(self) -> tuple:
        """(residual, jacobian) as lambdified numpy functions of the unknown vector.

        Slow reference evaluators (used by tests and the benchmark baseline only).
        """
        f = sympy.lambdify([self.variables], self.equations, "numpy")
        j = sympy.lambdify([self.variables], self.jacobian, "numpy")
        return (lambda x: np.asarray(f(list(x)), dtype=float),
                lambda x: np.asarray(j(list(x)), dtype=float))

    def substitute(self, x: np.ndarray) -> np.ndarray:
        """Evaluate the equations exactly (sympy) at a point; for checks on small N."""
        subs = dict(zip(self.variables, [sympy.Float(float(v), 30) for v in x], strict=True))
        return np.array([float(e.xreplace(subs)) for e in self.equations])

    # ------------------------------------------------------------------ display
    @staticmethod
    def _latex_names(expr_symbols) -> dict:
        names = {}
        for s in expr_symbols:
            name = s.name
            if name.startswith("b") and name[-1] in AXES and name[1:-1].isdigit():
                names[s] = f"b_{{{name[1:-1]},{name[-1]}}}"
        return names

    def latex(self) -> str:
        """The system as a LaTeX ``aligned`` block."""
        names = self._latex_names(self.variables)
        lines = [sympy.latex(e, symbol_names=names) + " &= 0" for e in self.equations]
        head = (rf"\text{{(eq:DH), }} N = {self.n},\ "
                rf"b_N = {'+' if self.sign == 1 else '-'}b_0"
                + (r",\ \text{gauge } b_0 = e_3,\ b_{1,y} = 0" if self.gauge else ""))
        return head + r"\\ \begin{aligned}" + r"\\ ".join(lines) + r"\end{aligned}"

    def _repr_latex_(self) -> str:
        return "$" + self.latex() + "$"

    def describe(self) -> str:
        """Plain-text listing of the system."""
        cnt = self.counts
        form = "gauge-fixed mod O(3) (b0 = e3, b1y = 0)" if self.gauge else "full, O(3) acts"
        lines = [f"(eq:DH) N = {self.n}, {self.orientation} (b_N = {'+' if self.sign == 1 else '-'}"
                 f"b_0), {form}, c = {'unknown' if self.c_free else self.c}",
                 f"unknowns {cnt.n_unknowns}, equations {cnt.n_equations}, "
                 f"expected dim M_N mod O(3) {cnt.expected_dim}, "
                 f"generic fibre {cnt.expected_fibre_dim}",
                 "variables: " + ", ".join(str(v) for v in self.variables)]
        lines += [f"  {e} = 0" for e in self.equations]
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.describe()

    def __repr__(self) -> str:
        return (f"KaleidocycleSystem(n={self.n}, orientation={self.orientation!r}, "
                f"c={None if self.c_free else self.c!r}, gauge={self.gauge})")
