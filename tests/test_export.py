"""Exports of the system (eq:DH): every format reads back to the same polynomials, and Bertini
(the ``bertini2`` package) solves exported zero-dimensional slices whose solutions satisfy
kaleidospace's own evaluator.

Solving tests
-------------
* ``test_bertini_moving_slice_on_bricard_curve``: N = 6 anti-oriented, c free, gauge-fixed
  (15 unknowns, 14 equations: the curve M_6^- mod O(3)) cut by one linear slice -- a square,
  genuinely zero-dimensional system with nonsingular solutions. Start points on a *real* slice
  through a Newton-projected point are tracked by bertini2 (gamma-trick straight-line homotopy
  between two exported input files) to the points on a random *complex* slice. A handful of
  paths, well under a second.
* ``test_bertini_ab_initio_n5``: N = 5 anti-oriented, c free, gauge-fixed: 12 unknowns,
  12 equations (two linear), expected dimension N-5 = 0; a total-degree solve of the exported
  file (1024 paths, ~17 s CPU in double precision). There are no Kaleidocycles for N <= 5
  (paper); accordingly every finite endpoint is a degenerate, singular point at c = s = -1
  (b_n = c^n b_0 forces c^5 = s).
"""

from __future__ import annotations

import re

import numpy as np
import pytest
import sympy

from kaleidospace.errors import InvalidInputError
from kaleidospace.homotopy.newton import newton
from kaleidospace.moduli import KaleidocycleEquations, KaleidocycleSystem, export

T = sympy.Symbol("t")
SYSTEMS = [
    dict(n=5, orientation="anti", c=None, gauge=True),
    dict(n=6, orientation="oriented", c=None, gauge=False),
    dict(n=7, orientation="anti", c=sympy.Rational(3, 10), gauge=True),
    dict(n=6, orientation="oriented", c=-0.35, gauge=False),
    dict(n=8, orientation="anti", c=T / 3 + sympy.Rational(1, 7), gauge=True),
]
IDS = ["n5-free-gauge", "n6-free-full", "n7-rational", "n6-float", "n8-parameter"]

#: bound on max |F(x)| (kaleidospace's evaluator) at bertini's nonsingular endpoints
REGULAR_RESIDUAL = 1e-10
#: bound at singular endpoints (lower accuracy of endgames at singular points)
SINGULAR_RESIDUAL = 1e-8


def _symbols(system: KaleidocycleSystem) -> dict:
    syms = {v.name: v for v in system.variables}
    syms["c"] = system.c if system.c_free else sympy.Symbol("c")
    if not system.c_free and not system.c.is_number:
        syms.update({s.name: s for s in system.c.free_symbols})
    return syms


def _same(expr_a: sympy.Expr, expr_b: sympy.Expr) -> bool:
    """Equal as polynomials (Float precision tags ignored: the values must agree exactly)."""
    return sympy.expand(expr_a - expr_b) == 0


def _expected(system: KaleidocycleSystem, extra: list) -> list:
    return list(system.equations) + list(extra)


# ----------------------------------------------------------------------------- round trips
@pytest.mark.parametrize("spec", SYSTEMS, ids=IDS)
def test_json_round_trip(spec: dict) -> None:
    """JSON: counts as stated; the equation strings sympify back to the same polynomials."""
    s = KaleidocycleSystem(**spec)
    d = export.to_json(s)
    n = spec["n"]
    cnt = s.counts
    assert d["n"] == n and d["orientation"] == spec["orientation"] and d["gauge"] == spec["gauge"]
    assert (d["n_unknowns"], d["n_equations"]) == (cnt.n_unknowns, cnt.n_equations)
    assert (d["expected_dim"], d["expected_fibre_dim"]) == (n - 5, n - 6)
    assert d["variables"] == [v.name for v in s.variables]
    assert (d["c"] is None) == (spec["c"] is None)
    assert len(d["equations"]) == len(d["equation_names"]) == d["n_equations"]
    syms = _symbols(s)
    if d["c"] is not None:
        assert _same(sympy.sympify(d["c"], locals=syms), sympy.sympify(s.c))
    for text, expr in zip(d["equations"], s.equations, strict=True):
        assert "Symbol(" not in text and "Float(" not in text
        assert _same(sympy.sympify(text, locals=syms), expr)


def _parse_macaulay2(text: str, system: KaleidocycleSystem) -> tuple[list, list, str]:
    ring = re.search(r"^R = (\S+)\[(.*)\];$", text, re.M)
    body = text.split("I = ideal(\n", 1)[1].split("\n    );", 1)[0].splitlines()
    syms = _symbols(system)
    c_line = re.search(r"^c = (.*);$", text, re.M)
    subs = {}
    if c_line:
        subs[syms["c"]] = sympy.sympify(c_line.group(1).replace("^", "**").replace("ii", "I"),
                                        locals=syms)
    exprs, names = [], []
    for line in body:
        code, name = line.rsplit(" -- ", 1)
        code = code.strip().rstrip(",").replace("^", "**").replace("ii", "I")
        exprs.append(sympy.sympify(code, locals=syms).xreplace(subs))
        names.append(name)
    return exprs, names, ring.group(1) + "|" + ring.group(2)


@pytest.mark.parametrize("spec", SYSTEMS, ids=IDS)
def test_macaulay2_round_trip(spec: dict) -> None:
    """Macaulay2: the ring has the unknowns (and parameters), every generator of I reads back
    to the system's equation, in order, with its name."""
    s = KaleidocycleSystem(**spec)
    text = export.to_macaulay2(s)
    exprs, names, ring = _parse_macaulay2(text, s)
    field, ring_vars = ring.split("|")
    params = sorted(v.name for v in s.c.free_symbols) if not s.c_free else []
    assert ring_vars.split(", ") == [v.name for v in s.variables] + params
    assert field == ("RR_53" if isinstance(spec["c"], float) else "QQ")
    assert names == export.equation_names(s)
    for got, want in zip(exprs, s.equations, strict=True):
        assert _same(got, want)


def test_macaulay2_fields() -> None:
    """Auto field: QQ for exact data, RR_53 for a float c, CC_53 for complex slices; 'QQ'
    forces the decimal of a float as an exact rational."""
    s = KaleidocycleSystem(6, "anti", c=0.3)
    assert "R = RR_53[" in export.to_macaulay2(s)
    exact = export.to_macaulay2(s, field="QQ")
    assert "R = QQ[" in exact and "c = (3/10);" in exact
    v = s.variables
    complex_slice = [(sympy.Rational(1, 2) + sympy.I) * v[0] + v[1] - 2]
    assert "R = CC_53[" in export.to_macaulay2(KaleidocycleSystem(6, "anti"),
                                               extra_equations=complex_slice)
    with pytest.raises(InvalidInputError, match="QQ"):
        export.to_macaulay2(KaleidocycleSystem(6, "anti"), extra_equations=complex_slice,
                            field="QQ")
    with pytest.raises(InvalidInputError, match="'ZZ'"):
        export.to_macaulay2(s, field="ZZ")


def _parse_julia(text: str, system: KaleidocycleSystem) -> tuple[list, list, list, list]:
    syms = _symbols(system)
    body = text.split("F = System([\n", 1)[1].split("\n], variables", 1)[0].splitlines()
    tail = re.search(r"^\], variables = \[(.*?)\](?:, parameters = \[(.*)\])?\)$", text, re.M)
    c_line = re.search(r"^c = (.*)$", text, re.M)

    def read(code: str) -> sympy.Expr:
        code = code.replace("^", "**").replace("//", "/").replace("im", "I")
        return sympy.sympify(code, locals=syms)

    subs = {syms["c"]: read(c_line.group(1))} if c_line else {}
    exprs, names = [], []
    for line in body:
        code, name = line.rsplit(", # ", 1)
        exprs.append(read(code.strip()).xreplace(subs))
        names.append(name)
    params = tail.group(2).split(", ") if tail.group(2) else []
    return exprs, names, tail.group(1).split(", "), params


@pytest.mark.parametrize("spec", SYSTEMS, ids=IDS)
def test_homotopycontinuation_round_trip(spec: dict) -> None:
    """HomotopyContinuation.jl: @var declares everything used; the System's expressions read
    back to the equations; variables and parameters as stated."""
    s = KaleidocycleSystem(**spec)
    text = export.to_homotopycontinuation_jl(s)
    assert text.splitlines()[2] == "using HomotopyContinuation"
    exprs, names, variables, params = _parse_julia(text, s)
    assert variables == [v.name for v in s.variables]
    assert params == (sorted(x.name for x in s.c.free_symbols) if not s.c_free else [])
    declared = re.search(r"^@var (.*)$", text, re.M).group(1).split()
    assert declared == variables + params
    assert names == export.equation_names(s)
    for got, want in zip(exprs, s.equations, strict=True):
        assert _same(got, want)


def _parse_bertini(text: str, system: KaleidocycleSystem) -> dict:
    syms = _symbols(system)
    sections = text.split("INPUT\n", 1)
    assert sections[0].splitlines()[-1] == "END;" and text.rstrip().endswith("END;")
    groups = re.findall(r"^variable_group (.*);$", text, re.M)
    names = re.search(r"^function (.*);$", text, re.M).group(1).split(", ")
    assigned = dict(re.findall(r"^(\w+) = (.*);$", sections[1], re.M))
    read = {k: sympy.sympify(v.replace("^", "**"), locals=syms) for k, v in assigned.items()}
    subs = {syms["c"]: read["c"]} if "c" in read else {}
    return {"groups": [g.split(", ") for g in groups], "names": names,
            "equations": [read[name].xreplace(subs) for name in names],
            "config": re.findall(r"^(\w+): (.*);$", sections[0], re.M),
            "constants": re.findall(r"^constant (.*);$", text, re.M),
            "parameters": re.findall(r"^parameter (.*);$", text, re.M)}


@pytest.mark.parametrize("spec", SYSTEMS, ids=IDS)
def test_bertini_round_trip(spec: dict) -> None:
    """Bertini: one variable group of the unknowns, c a constant or a subfunction of declared
    parameters, one function per equation reading back to it."""
    s = KaleidocycleSystem(**spec)
    text = export.to_bertini(s, TrackType=0, FinalTol=1e-12)
    got = _parse_bertini(text, s)
    assert got["groups"] == [[v.name for v in s.variables]]
    assert got["names"] == ["f_" + name for name in export.equation_names(s)]
    assert ("TrackType", "0") in got["config"] and ("FinalTol", "1e-12") in got["config"]
    if isinstance(spec["c"], sympy.Basic) and not spec["c"].is_number:
        assert got["parameters"] == ["t"] and ("ParameterHomotopy", "1") in got["config"]
    else:
        assert got["constants"] == ([] if spec["c"] is None else ["c"])
    for expr, want in zip(got["equations"], s.equations, strict=True):
        assert _same(expr, want)


def test_bertini_variable_groups_and_extras() -> None:
    s = KaleidocycleSystem(6, "anti", gauge=True)
    v = s.variables
    extra = [sum(v) - 1, "b2x - 2*b3y"]
    text = export.to_bertini(s, extra_equations=extra, variable_groups="hinges")
    got = _parse_bertini(text, s)
    assert got["groups"][0] == ["b1x", "b1z"] and got["groups"][-1] == ["c"]
    assert len(got["groups"]) == 6
    assert got["names"][-2:] == ["f_extra_0", "f_extra_1"]
    assert _same(got["equations"][-1], v[2] - 2 * v[6])
    d = export.to_json(s, extra_equations=extra)
    assert d["n_equations"] == 16 and d["n_extra_equations"] == 2


def test_exact_and_high_precision_numbers() -> None:
    """Rationals stay exact, a float is its shortest round-trip decimal, a 30-digit Float keeps
    its digits; no exponent notation."""
    assert "c = (1/3);" in export.to_bertini(KaleidocycleSystem(6, "anti",
                                                                c=sympy.Rational(1, 3)))
    assert "c = 0.1;" in export.to_bertini(KaleidocycleSystem(6, "anti", c=0.1))
    tiny = export.to_bertini(KaleidocycleSystem(6, "anti", c=1e-20))
    assert "c = 0.00000000000000000001;" in tiny
    precise = sympy.Float("0.123456789012345678901234567891", 30)
    text = export.to_bertini(KaleidocycleSystem(6, "anti", c=precise))
    assert "c = 0.123456789012345678901234567891;" in text
    assert "c = (3//7)" in export.to_homotopycontinuation_jl(
        KaleidocycleSystem(6, "anti", c=sympy.Rational(3, 7)))


def test_export_rejects_bad_input() -> None:
    s = KaleidocycleSystem(6, "anti")
    with pytest.raises(InvalidInputError, match="'zz'"):
        export.to_bertini(s, extra_equations=[sympy.Symbol("zz") + 1])
    with pytest.raises(InvalidInputError, match="'I'"):
        export.to_bertini(KaleidocycleSystem(6, "anti", c=sympy.Symbol("I") / 2))
    with pytest.raises(InvalidInputError, match="'nu_t'"):
        export.to_macaulay2(KaleidocycleSystem(6, "anti", c=sympy.Symbol("nu_t")))
    with pytest.raises(InvalidInputError, match="'blocks'"):
        export.to_bertini(s, variable_groups="blocks")
    with pytest.raises(InvalidInputError, match="TrackType"):
        export.to_bertini(s, TrackType="0; INPUT")
    with pytest.raises(InvalidInputError, match="KaleidocycleSystem"):
        export.to_json(KaleidocycleEquations(6, "anti"))


# ----------------------------------------------------------------------------- bertini solves
def _as_complex(point) -> np.ndarray:
    return np.array([complex(v) for v in np.asarray(point, dtype=object).ravel()])


def _slice(coefficients: np.ndarray, offset: complex, variables: list) -> sympy.Expr:
    def num(z: complex) -> sympy.Expr:
        z = complex(z)
        return sympy.Float(z.real) + sympy.I * sympy.Float(z.imag)
    return sum(num(a) * x for a, x in zip(coefficients, variables, strict=True)) - num(offset)


def test_bertini_moving_slice_on_bricard_curve() -> None:
    """N = 6 anti, c free, gauge + one linear slice (square, 15 x 15). Every endpoint of
    bertini's tracking satisfies kaleidospace's residual and the slice to 1e-10, is
    nonsingular (smallest singular value of the square Jacobian > 1e-3), has c = 0 to 1e-9
    (c is constant on the irreducible component of the Bricard curve, where it is 0), and
    distinct start points end at distinct points."""
    bertini = pytest.importorskip("bertini", reason="the bertini2 package (import bertini) is "
                                                    "not importable")
    from bertini import nag_algorithm
    from bertini.random import set_random_seed

    bertini.recording(False)
    set_random_seed(2)
    s = KaleidocycleSystem(6, "anti", gauge=True)
    eq = KaleidocycleEquations(6, "anti", gauge=True)
    rng = np.random.default_rng(11)
    base = newton(eq.residual, eq.jacobian_dense, rng.normal(size=eq.n_unknowns))
    assert base.success and abs(base.x[-1]) < 1e-12   # the real M_6^- sits at c = 0
    a0 = rng.normal(size=eq.n_unknowns)
    d0 = float(a0 @ base.x)

    def sliced(a, d):
        return (lambda x: np.append(eq.residual(x), a @ x - d),
                lambda x: np.vstack([eq.jacobian_dense(x), a]))

    f0, j0 = sliced(a0, d0)
    starts: list[np.ndarray] = []
    for _ in range(40):
        r = newton(f0, j0, base.x + rng.normal(size=eq.n_unknowns))
        if r.success and all(np.linalg.norm(r.x - p) > 1e-6 for p in starts):
            starts.append(r.x)
    assert len(starts) >= 2
    a1 = rng.normal(size=eq.n_unknowns) + 1j * rng.normal(size=eq.n_unknowns)
    d1 = complex(rng.normal(), rng.normal())
    start_sys = bertini.parse.system(export.to_bertini(s, [_slice(a0, d0, s.variables)]))
    target_sys = bertini.parse.system(export.to_bertini(s, [_slice(a1, d1, s.variables)]))
    assert target_sys.num_functions() == 15
    problem = nag_algorithm.straight_line_homotopy(target_sys, start_sys)
    solver = nag_algorithm.HomotopySolver(problem.homotopy, [p.astype(complex) for p in starts],
                                          problem.target, mptype="double")
    result = solver.solve(show_progress=False)
    ends = [_as_complex(p) for p in result.answer.finite]
    assert len(ends) == len(starts), result.answer
    f1, j1 = sliced(a1, d1)
    for x in ends:
        assert np.max(np.abs(f1(x))) <= REGULAR_RESIDUAL
        assert np.linalg.svd(j1(x), compute_uv=False)[-1] > 1e-3
        assert abs(x[-1]) <= 1e-9
    gaps = [np.linalg.norm(x - y) for k, x in enumerate(ends) for y in ends[k + 1:]]
    assert min(gaps) > 1e-6


def test_bertini_ab_initio_n5() -> None:
    """N = 5 anti, c free, gauge: square (12 x 12), expected dim N-5 = 0. Total-degree solve of
    the exported file; every finite endpoint satisfies kaleidospace's residual to 1e-8 and is a
    degenerate point with c = -1 (to 1e-6): no complex Kaleidocycle with c != +-1 for N = 5."""
    bertini = pytest.importorskip("bertini", reason="the bertini2 package (import bertini) is "
                                                    "not importable")
    from bertini.random import set_random_seed

    bertini.recording(False)
    set_random_seed(7)
    s = KaleidocycleSystem(5, "anti", gauge=True)
    counts = export.to_json(s)
    assert counts["n_unknowns"] == counts["n_equations"] == 12 and counts["expected_dim"] == 0
    system = bertini.parse.system(export.to_bertini(s))
    assert system.num_functions() == 12
    solver = bertini.ZeroDimSolver(system, mptype="double", num_threads=1)
    result = solver.solve(show_progress=False)
    answer = result.answer
    assert len(answer.finite) + len(answer.at_infinity) + len(answer.nonsolutions) <= 1024
    assert len(answer.finite) >= 1
    eq = KaleidocycleEquations(5, "anti", gauge=True)
    for point in answer.finite:
        x = _as_complex(point)
        assert np.max(np.abs(eq.residual(x))) <= SINGULAR_RESIDUAL
        assert abs(x[-1] - (-1.0)) <= 1e-6
    assert len(answer.nonsingular) == 0


@pytest.mark.parametrize("spec", SYSTEMS[:4], ids=IDS[:4])
def test_bertini2_parser_reads_export(spec: dict) -> None:
    """bertini2's own parser reads the exported file: as many functions as equations and
    variables as unknowns (systems without parameters; see export.to_bertini Notes)."""
    bertini = pytest.importorskip("bertini", reason="the bertini2 package (import bertini) is "
                                                    "not importable")
    s = KaleidocycleSystem(**spec)
    system = bertini.parse.system(export.to_bertini(s))
    assert system.num_functions() == len(s.equations)
    assert system.num_variables() == len(s.variables)
