r"""Export the system (eq:DH) to the input formats of other tools.

Four writers, each taking a :class:`~kaleidospace.moduli.system.KaleidocycleSystem` (which
already fixes N, the orientation, the gauge flag and c: free, a number, or a sympy expression
in parameter symbols) and, where it makes sense, ``extra_equations`` (e.g. random linear slices
that cut a positive-dimensional set down to points):

* :func:`to_bertini` -- a Bertini 1.x (classic) input file, also read by the ``bertini2``
  blackbox and by ``bertini.parse.system``;
* :func:`to_macaulay2` -- a Macaulay2 script defining the ring ``R`` and the ideal ``I``;
* :func:`to_homotopycontinuation_jl` -- a Julia script defining ``F = System(...)`` for
  HomotopyContinuation.jl;
* :func:`to_json` -- a plain dict (names, equations as strings, dimension counts).

Conventions shared by all writers
---------------------------------
* Unknowns and their order are those of the system (and of the numeric evaluator
  :class:`~kaleidospace.moduli.equations.KaleidocycleEquations`): ``b{n}x, b{n}y, b{n}z``
  row by row (pinned gauge coordinates omitted), then ``c`` when c is free.
* Equations, in order: ``norm_n`` (n >= 1 in the gauge), ``dot_n``, ``closure_x/y/z``, then the
  extra equations ``extra_0, extra_1, ...``.
* **c fixed to a number** stays a named constant ``c`` in Bertini, Macaulay2 and Julia
  (``constant c; c = 3/10;`` etc.), so the value appears once. Exact numbers (sympy
  ``Rational``/``Integer``) are written exactly as ``p/q``; a float is written as the
  shortest decimal that reads back as the same binary64 number (``0.3``, not
  ``0.29999999999999998890``), so a multiprecision reader (Bertini) reads the decimal the user
  typed; sympy ``Float`` of higher precision keep all their digits.
* **c a sympy expression in parameter symbols** (e.g. ``Symbol('t')`` or ``1/2 + t``): the
  free symbols of c are the *parameters*. Bertini: ``parameter t;`` with
  ``ParameterHomotopy: 1`` (an ab-initio solve at random complex parameter values, the first
  stage of a Bertini parameter homotopy) unless the caller passes another value; c itself is a
  subfunction ``c = 1/2 + t;``. Macaulay2: the parameters become **extra ring variables**
  after the unknowns (so ``I`` is the ideal of the whole family over the parameter line;
  specialise with ``sub(I, {t => 1/3})``). Julia: ``parameters = [t]`` of the ``System``.

Examples
--------
>>> from kaleidospace.moduli import KaleidocycleSystem
>>> s = KaleidocycleSystem(5, "anti", gauge=True)
>>> text = to_bertini(s)
>>> print(text.splitlines()[0])
% kaleidospace: (eq:DH), N = 5, anti (b_N = -b_0), gauge-fixed (b0 = e3, b1y = 0), c unknown
>>> d = to_json(s)
>>> d["n_unknowns"], d["n_equations"], d["expected_dim"], d["expected_fibre_dim"]
(12, 12, 0, -1)
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Iterable, Sequence

import mpmath
import numpy as np
import sympy
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.str import StrPrinter

from ..errors import InvalidInputError
from .system import KaleidocycleSystem

__all__ = ["to_bertini", "to_macaulay2", "to_homotopycontinuation_jl", "to_json",
           "equation_names"]

#: version of the dict layout written by :func:`to_json`
JSON_FORMAT_VERSION = 1

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
#: names with a fixed meaning in the target language that a parameter must not take
_RESERVED = {
    "bertini": {"i", "I", "Pi", "pi", "e", "E"},
    "macaulay2": {"ii", "I", "R", "QQ", "RR", "CC", "ZZ", "pi", "e"},
    "julia": {"im", "pi", "e", "F", "System", "Variable"},
    "python": {"I", "E", "S", "N", "O", "Q", "pi"},
}


# ---------------------------------------------------------------------------- printing
def _float_text(f: sympy.Float) -> str:
    """Positional decimal: the shortest one that reads back as the same binary64 number for a
    binary64-valued Float, else all significant digits (no exponent: bertini2 rejects
    ``1e-3``)."""
    value = float(f)
    if math.isfinite(value) and sympy.Float(value, precision=max(f._prec, 53)) == f:
        return np.format_float_positional(value, unique=True, trim="0")
    dps = mpmath.libmp.prec_to_dps(f._prec)
    return mpmath.libmp.to_str(f._mpf_, dps, min_fixed=-math.inf, max_fixed=math.inf)


class _Printer(StrPrinter):
    """A polynomial printer for one target language (``^`` or ``**``, rationals, i)."""

    def __init__(self, dialect: str):
        super().__init__({"full_prec": True})
        self.dialect = dialect
        self.pow_op = "**" if dialect == "python" else "^"
        self.imag = {"bertini": "I", "macaulay2": "ii", "julia": "im", "python": "I"}[dialect]

    def _print_Float(self, expr):
        return _float_text(expr)

    def _print_Rational(self, expr):
        div = "//" if self.dialect == "julia" else "/"
        return f"({expr.p}{div}{expr.q})"

    def _print_Integer(self, expr):
        return str(expr.p)

    def _print_ImaginaryUnit(self, expr):
        return self.imag

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.as_base_exp()
        b = self.parenthesize(base, PRECEDENCE["Pow"], strict=True)
        if exp.is_Integer and exp > 0:
            return f"{b}{self.pow_op}{exp.p}"
        if exp.is_Integer and exp < 0:
            return f"1/({self._print(base)}{self.pow_op}{-exp.p})"
        if exp == sympy.S.Half:
            return f"sqrt({self._print(base)})"
        return f"{b}{self.pow_op}({self._print(exp)})"

    def _print_Symbol(self, expr):
        return expr.name


def _fmt(expr: sympy.Expr, dialect: str) -> str:
    return _Printer(dialect).doprint(sympy.sympify(expr))


# ---------------------------------------------------------------------------- the content
def equation_names(system: KaleidocycleSystem, n_extra: int = 0) -> list[str]:
    """Names of the equations in export order: norm_n, dot_n, closure_x/y/z, extra_k."""
    first = 1 if system.gauge else 0
    return ([f"norm_{k}" for k in range(first, system.n)]
            + [f"dot_{k}" for k in range(system.n)]
            + ["closure_x", "closure_y", "closure_z"]
            + [f"extra_{k}" for k in range(n_extra)])


class _Export:
    """Everything the writers need, computed once: names, parameters, equations with c named."""

    def __init__(self, system: KaleidocycleSystem, extra_equations: Iterable | None,
                 dialect: str):
        if not isinstance(system, KaleidocycleSystem):
            raise InvalidInputError(
                f"expected a KaleidocycleSystem, got {type(system).__name__}")
        self.system = system
        self.dialect = dialect
        # the c-free system of the same form: its equations carry c as a symbol
        self.base = system if system.c_free else KaleidocycleSystem(
            system.n, system.orientation, c=None, gauge=system.gauge)
        self.c_symbol = self.base.c
        self.unknowns = list(system.variables)
        self.unknown_names = [v.name for v in self.unknowns]
        if system.c_free:
            self.c_kind, self.parameters = "free", []
        elif system.c.is_number:
            self.c_kind, self.parameters = "number", []
        else:
            self.c_kind = "expression"
            self.parameters = sorted(system.c.free_symbols, key=lambda s: s.name)
        self.parameter_names = [p.name for p in self.parameters]
        # c given as a bare parameter symbol named 'c' needs no definition line
        self.c_is_parameter = (self.c_kind == "expression" and isinstance(system.c, sympy.Symbol)
                               and system.c.name == "c")
        if "c" in self.parameter_names and not self.c_is_parameter:
            raise InvalidInputError(
                f"c = {system.c} uses a parameter named 'c'; rename it (c is defined from it)")
        for name in self.parameter_names:
            if not _NAME.match(name) or name in _RESERVED[dialect] or name in self.unknown_names:
                raise InvalidInputError(
                    f"parameter name {name!r} cannot be used in the {dialect} export "
                    f"(reserved, clashes with an unknown, or not a plain identifier)")
            if dialect == "macaulay2" and "_" in name:
                raise InvalidInputError(
                    f"parameter name {name!r}: Macaulay2 identifiers cannot contain '_'")
        self.extra = self._check_extra(extra_equations)
        self.equations = list(self.base.equations) + self.extra
        self.names = equation_names(system, len(self.extra))

    def _check_extra(self, extra_equations: Iterable | None) -> list[sympy.Expr]:
        if extra_equations is None:
            return []
        if isinstance(extra_equations, (str, sympy.Basic)):
            extra_equations = [extra_equations]
        known = {s.name: s for s in self.base.variables + self.parameters}
        allowed = set(self.base.variables) | set(self.parameters)
        out = []
        for k, e in enumerate(extra_equations):
            try:
                expr = sympy.sympify(e, locals=known) if isinstance(e, str) else sympy.sympify(e)
            except (sympy.SympifyError, TypeError) as exc:
                raise InvalidInputError(f"extra equation {k} ({e!r}) is not an expression: "
                                        f"{exc}") from None
            if not isinstance(expr, sympy.Expr):
                raise InvalidInputError(f"extra equation {k} ({e!r}) is not an expression")
            # match foreign symbols (e.g. sympy.Symbol('b2x') without real=True) by name
            expr = expr.xreplace({s: known[s.name] for s in expr.free_symbols
                                  if s.name in known and s not in allowed})
            unknown = sorted(s.name for s in expr.free_symbols if s not in allowed)
            if self.c_kind != "free":
                unknown = [u for u in unknown if u != "c"]
            if unknown:
                raise InvalidInputError(
                    f"extra equation {k} ({expr}) uses symbols {unknown} that are neither "
                    f"unknowns nor parameters of the system")
            out.append(expr)
        return out

    def c_value_text(self) -> str:
        return _fmt(self.system.c, self.dialect)

    def header(self) -> str:
        s = self.system
        form = "gauge-fixed (b0 = e3, b1y = 0)" if s.gauge else "full (O(3) acts)"
        what = {"free": "c unknown", "number": f"c = {_fmt(s.c, 'python')}",
                "expression": f"c = {_fmt(s.c, 'python')} (parameters "
                              f"{', '.join(self.parameter_names)})"}[self.c_kind]
        sign = "+" if s.sign == 1 else "-"
        return (f"kaleidospace: (eq:DH), N = {s.n}, {s.orientation} (b_N = {sign}b_0), "
                f"{form}, {what}")

    def counts_line(self) -> str:
        cnt = self.system.counts
        extra = f" + {len(self.extra)} extra" if self.extra else ""
        return (f"{cnt.n_unknowns} unknowns, {cnt.n_equations}{extra} equations; expected dim "
                f"of M_N mod O(3) {cnt.expected_dim}, generic fibre {cnt.expected_fibre_dim}")


def _config_value(key: str, value: object) -> str:
    if not isinstance(key, str) or not _NAME.match(key):
        raise InvalidInputError(f"Bertini config key {key!r} is not a plain identifier")
    if isinstance(value, bool):
        return str(int(value))
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, str) and re.fullmatch(r"[A-Za-z0-9_.+\-]+", value):
        return value
    raise InvalidInputError(f"Bertini config value {value!r} for {key!r} is not a number or "
                            f"a plain word")


# ---------------------------------------------------------------------------- writers
def to_bertini(system: KaleidocycleSystem, extra_equations: Sequence | None = None,
               variable_groups: str = "single", **config: object) -> str:
    """A Bertini 1.x (classic) input file for the system.

    Parameters
    ----------
    system : KaleidocycleSystem
    extra_equations : list of sympy expressions, optional
        Appended as functions ``extra_0, ...`` (e.g. random linear slices); they may use the
        unknowns and the parameters of c.
    variable_groups : {'single', 'hinges'}
        ``'single'`` (default): one ``variable_group`` (a total-degree start system).
        ``'hinges'``: one group per hinge (and one for c when free), for Bertini's
        multihomogeneous start system; the equations are multilinear across hinges, so this
        can need far fewer paths (N = 6, c fixed, gauge: 1152 instead of 4096), but not always
        (N = 5, c free, gauge: 1344 instead of 1024).
    **config
        Bertini CONFIG settings written as ``Key: value;`` (e.g. ``TrackType=0``,
        ``FinalTol=1e-11``, ``RandomSeed=1``). When c depends on parameters,
        ``ParameterHomotopy: 1`` is added unless given.

    Returns
    -------
    str
        ``CONFIG ... END; INPUT ... END;`` with one ``variable_group`` of the unknowns,
        ``constant c;`` (c fixed to a number) or ``parameter ...;`` (c an expression), the
        ``function`` declaration and one line per equation. Exact numbers are written as
        ``(p/q)``, floats positionally (see the module docstring).

    Notes
    -----
    The functions are named ``f_`` + the equation name (``f_norm_1``, ``f_dot_0``,
    ``f_closure_x``, ...): the parser of the ``bertini2`` package rejects a name that begins
    with an already declared name (``closure_x`` after the variable ``c``), which Bertini 1
    accepts. That parser (bertini2 4.0) also rejects ``parameter`` declarations and numbers in
    exponent notation; files of systems whose c is a number or free, without parameters, are
    read by both.

    Examples
    --------
    >>> from kaleidospace.moduli import KaleidocycleSystem
    >>> text = to_bertini(KaleidocycleSystem(4, "oriented", c=0.5), TrackType=0)
    >>> [line for line in text.splitlines() if line.startswith(("constant", "c ="))]
    ['constant c;', 'c = 0.5;']
    >>> "f_dot_0 = b0x*b1x + b0y*b1y + b0z*b1z - c;" in text
    True
    """
    ex = _Export(system, extra_equations, "bertini")
    if ex.parameters:
        config = {"ParameterHomotopy": 1, **config}
    lines = [f"% {ex.header()}", f"% {ex.counts_line()}", "CONFIG"]
    lines += [f"{key}: {_config_value(key, value)};" for key, value in config.items()]
    lines += ["END;", "INPUT"]
    if variable_groups == "single":
        groups = [ex.unknown_names]
    elif variable_groups == "hinges":
        by_hinge: dict[str, list[str]] = {}
        for name in ex.unknown_names:
            by_hinge.setdefault(name[:-1] if name != "c" else "c", []).append(name)
        groups = list(by_hinge.values())
    else:
        raise InvalidInputError(
            f"variable_groups must be 'single' or 'hinges', got {variable_groups!r}")
    lines += [f"variable_group {', '.join(g)};" for g in groups]
    if ex.c_kind == "number":
        lines += ["constant c;", f"c = {ex.c_value_text()};"]
    elif ex.c_kind == "expression":
        lines += [f"parameter {', '.join(ex.parameter_names)};"]
    names = [f"f_{name}" for name in ex.names]
    lines.append(f"function {', '.join(names)};")
    if ex.c_kind == "expression" and not ex.c_is_parameter:
        lines.append(f"c = {_fmt(system.c, 'bertini')};")  # a subfunction of the parameters
    lines += [f"{name} = {_fmt(eq, 'bertini')};"
              for name, eq in zip(names, ex.equations, strict=True)]
    lines.append("END;")
    return "\n".join(lines) + "\n"


def _has_numbers(exprs: Iterable[sympy.Expr], kind: str) -> bool:
    for e in exprs:
        for a in sympy.preorder_traversal(e):
            if kind == "complex" and a is sympy.I:
                return True
            if kind == "float" and isinstance(a, sympy.Float):
                return True
    return False


def to_macaulay2(system: KaleidocycleSystem, extra_equations: Sequence | None = None,
                 field: str | None = None) -> str:
    """A Macaulay2 script defining the polynomial ring ``R`` and the ideal ``I``.

    Parameters
    ----------
    system : KaleidocycleSystem
    extra_equations : list of sympy expressions, optional
        Appended generators (commented ``-- extra_k``).
    field : {None, 'QQ', 'RR', 'CC'}
        Coefficient field. ``None`` chooses: ``CC_53`` if any coefficient is complex,
        else ``RR_53`` if c or an extra equation carries a float, else ``QQ`` (c free,
        exact c, or parameters). ``'QQ'`` forces exact arithmetic: floats are read as the
        rational of their shortest decimal (0.3 -> 3/10).

    Returns
    -------
    str
        Lines ``R = QQ[b0x, ..., c];`` (parameters, when c depends on them, are *extra ring
        variables* after the unknowns: ``I`` is then the ideal of the family over the
        parameter space), ``c = ...;`` when c is fixed, and ``I = ideal(...)`` with one
        generator per line in export order.

    Examples
    --------
    >>> from kaleidospace.moduli import KaleidocycleSystem
    >>> import sympy
    >>> text = to_macaulay2(KaleidocycleSystem(4, "anti", c=sympy.Rational(1, 3)))
    >>> [line for line in text.splitlines() if line.startswith(("R =", "c ="))][1]
    'c = (1/3);'
    """
    ex = _Export(system, extra_equations, "macaulay2")
    everything = ex.extra + ([] if system.c_free else [system.c])
    if field is None:
        if _has_numbers(everything, "complex"):
            field = "CC"
        elif _has_numbers(everything, "float"):
            field = "RR"
        else:
            field = "QQ"
    if field not in ("QQ", "RR", "CC"):
        raise InvalidInputError(f"field must be 'QQ', 'RR' or 'CC', got {field!r}")
    if field == "QQ" and _has_numbers(everything, "complex"):
        raise InvalidInputError("field 'QQ' cannot hold the complex coefficients given")
    ring = {"QQ": "QQ", "RR": "RR_53", "CC": "CC_53"}[field]

    def conv(e: sympy.Expr) -> sympy.Expr:
        if field != "QQ":
            return e
        return e.xreplace({f: sympy.Rational(_float_text(f))
                           for f in e.atoms(sympy.Float)})

    ring_vars = ex.unknown_names + ex.parameter_names
    lines = [f"-- {ex.header()}", f"-- {ex.counts_line()}"]
    if ex.parameters:
        lines.append(f"-- parameters {', '.join(ex.parameter_names)} are ring variables: "
                     f"specialise with sub(I, {{{ex.parameter_names[0]} => value}})")
    lines.append(f"R = {ring}[{', '.join(ring_vars)}];")
    if not system.c_free and not ex.c_is_parameter:
        lines.append(f"c = {_fmt(conv(sympy.sympify(system.c)), 'macaulay2')};")
    body = [f"    {_fmt(conv(eq), 'macaulay2')}{',' if k < len(ex.equations) - 1 else ''}"
            f" -- {name}" for k, (name, eq) in enumerate(zip(ex.names, ex.equations, strict=True))]
    lines += ["I = ideal(", *body, "    );"]
    return "\n".join(lines) + "\n"


def to_homotopycontinuation_jl(system: KaleidocycleSystem,
                               extra_equations: Sequence | None = None) -> str:
    """A Julia script defining ``F`` as a HomotopyContinuation.jl ``System``.

    Parameters
    ----------
    system : KaleidocycleSystem
    extra_equations : list of sympy expressions, optional
        Appended equations (commented ``# extra_k``).

    Returns
    -------
    str
        ``using HomotopyContinuation``, ``@var`` of the unknowns (and parameters), ``c = ...``
        when c is fixed (exact numbers as Julia rationals ``p//q``) and
        ``F = System([...], variables = [...])`` with ``parameters = [...]`` when c depends on
        parameter symbols; then e.g. ``solve(F, target_parameters = [0.3])``.

    Examples
    --------
    >>> import sympy
    >>> from kaleidospace.moduli import KaleidocycleSystem
    >>> t = sympy.Symbol("t")
    >>> text = to_homotopycontinuation_jl(KaleidocycleSystem(5, "anti", c=t, gauge=True))
    >>> text.splitlines()[-1]
    '], variables = [b1x, b1z, b2x, b2y, b2z, b3x, b3y, b3z, b4x, b4y, b4z], parameters = [t])'
    """
    ex = _Export(system, extra_equations, "julia")
    lines = [f"# {ex.header()}", f"# {ex.counts_line()}", "using HomotopyContinuation",
             f"@var {' '.join(ex.unknown_names + ex.parameter_names)}"]
    if not system.c_free and not ex.c_is_parameter:
        lines.append(f"c = {_fmt(system.c, 'julia')}")
    body = [f"    {_fmt(eq, 'julia')}, # {name}"
            for name, eq in zip(ex.names, ex.equations, strict=True)]
    tail = f"], variables = [{', '.join(ex.unknown_names)}]"
    if ex.parameters:
        tail += f", parameters = [{', '.join(ex.parameter_names)}]"
    lines += ["F = System([", *body, tail + ")"]
    return "\n".join(lines) + "\n"


def to_json(system: KaleidocycleSystem, extra_equations: Sequence | None = None) -> dict:
    """The system as a JSON-ready dict.

    Keys: ``format_version``, ``n``, ``orientation``, ``sign``, ``gauge``, ``c`` (``None``
    when c is free, else its value or expression as a string), ``c_free``, ``parameters``,
    ``variables`` (names, in evaluator order), ``equation_names``, ``equations`` (plain
    Python/sympy syntax with c substituted as in the system; ``sympy.sympify`` with the
    variables as ``locals`` reads them back), and the integer counts ``n_unknowns``,
    ``n_equations`` (including extras), ``n_extra_equations``, ``expected_dim`` (of M_N
    mod O(3), N-5), ``expected_fibre_dim`` (N-6), ``group_dim`` (3 full, 0 gauge) and
    ``solution_dim`` (expected dimension of this form's solution set mod O(3), before extras).

    Examples
    --------
    >>> from kaleidospace.moduli import KaleidocycleSystem
    >>> d = to_json(KaleidocycleSystem(8, "oriented"))
    >>> d["n_unknowns"], d["n_equations"], d["expected_dim"], d["c"]
    (25, 19, 3, None)
    >>> d["equations"][8]
    'b0x*b1x + b0y*b1y + b0z*b1z - c'
    """
    ex = _Export(system, extra_equations, "python")
    cnt = system.counts
    equations = list(system.equations) + ex.extra
    return {
        "format_version": JSON_FORMAT_VERSION,
        "n": system.n,
        "orientation": system.orientation,
        "sign": system.sign,
        "gauge": system.gauge,
        "c": None if system.c_free else _fmt(system.c, "python"),
        "c_free": system.c_free,
        "parameters": ex.parameter_names,
        "variables": ex.unknown_names,
        "equation_names": ex.names,
        "equations": [_fmt(e, "python") for e in equations],
        "n_unknowns": int(cnt.n_unknowns),
        "n_equations": int(cnt.n_equations) + len(ex.extra),
        "n_extra_equations": len(ex.extra),
        "expected_dim": int(cnt.expected_dim),
        "expected_fibre_dim": int(cnt.expected_fibre_dim),
        "group_dim": int(cnt.group_dim),
        "solution_dim": int(cnt.solution_dim),
    }
