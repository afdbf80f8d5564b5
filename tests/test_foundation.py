"""The facts of the foundation (issue 2): the system (eq:DH), its evaluators, the gauge modulo
O(3), configurations, the Darboux curve (eqn:Darboux_form) and input validation.

Points on M_N are made by projecting random hinges onto M_N with the minimum-norm Newton
corrector (c free, full form, O(N) structured solve). Tolerances are stated per test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy

from kaleidospace.errors import InvalidInputError
from kaleidospace.homotopy.newton import newton
from kaleidospace.moduli import (
    Configuration,
    KaleidocycleEquations,
    KaleidocycleSystem,
    darboux_curve,
)

ORIENTATIONS = ("oriented", "anti")
FORMS = [(False, None), (False, 0.3), (True, None), (True, -0.4)]  # (gauge, c)
FORM_IDS = ["full-cfree", "full-cfixed", "gauge-cfree", "gauge-cfixed"]


def random_orthogonal(rng: np.random.Generator, reflection: bool) -> np.ndarray:
    """A random element of O(3) with det -1 (``reflection``) or +1."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if (np.linalg.det(q) < 0) != reflection:
        q[:, 0] = -q[:, 0]
    return q


def project_onto_moduli(n: int, orientation: str, seed: int) -> Configuration:
    """A point of M_N (c free) near random hinges, with |c| < 0.95 (the gauge needs c != +-1)."""
    eq = KaleidocycleEquations(n, orientation)
    rng = np.random.default_rng(seed)
    for _ in range(20):
        b = rng.normal(size=(n, 3))
        b /= np.linalg.norm(b, axis=1)[:, None]
        r = newton(eq.residual, eq.jacobian, eq.join(b), row_sites=eq.row_sites,
                   col_sites=eq.column_sites)
        hinges, c = eq.split(r.x)
        if r.success and abs(c) < 0.95:
            cfg = Configuration(hinges, orientation)
            assert cfg.max_residual <= 1e-12
            return cfg
    raise AssertionError(f"no point of M_{n} ({orientation}) found from seed {seed}")


@pytest.fixture(scope="module")
def moduli_points() -> dict:
    """Points of M_N for N = 7 (odd), 8 (even), 11, both orientations."""
    return {(n, o): project_onto_moduli(n, o, seed=10 * n + len(o))
            for n in (7, 8, 11) for o in ORIENTATIONS}


# ----------------------------------------------------------------------------- counts
@pytest.mark.parametrize("orientation", ORIENTATIONS)
@pytest.mark.parametrize("n", [3, 4, 5, 6, 7, 10, 25])
def test_counts(n: int, orientation: str) -> None:
    """3N+1 unknowns, 2N+3 equations; dim M_N = N-5 and generic fibre N-6 modulo O(3);
    gauge form 3N-3 unknowns, 2N+2 equations (c fixed: one unknown fewer)."""
    full = KaleidocycleEquations(n, orientation)
    gauge = KaleidocycleEquations(n, orientation, gauge=True)
    fibre = KaleidocycleEquations(n, orientation, c=0.1)
    gauge_fibre = KaleidocycleEquations(n, orientation, c=0.1, gauge=True)
    assert (full.n_unknowns, full.n_equations) == (3 * n + 1, 2 * n + 3)
    assert (gauge.n_unknowns, gauge.n_equations) == (3 * n - 3, 2 * n + 2)
    assert (fibre.n_unknowns, fibre.n_equations) == (3 * n, 2 * n + 3)
    assert (gauge_fibre.n_unknowns, gauge_fibre.n_equations) == (3 * n - 4, 2 * n + 2)
    # unknowns - equations - dim O(3) in the full form; unknowns - equations in the gauge
    assert full.n_unknowns - full.n_equations - full.group_dimension == n - 5
    assert gauge.n_unknowns - gauge.n_equations == n - 5 == full.expected_dimension
    assert gauge_fibre.n_unknowns - gauge_fibre.n_equations == n - 6
    assert fibre.expected_dimension == n - 6
    if n <= 10:
        for g in (False, True):
            s = KaleidocycleSystem(n, orientation, gauge=g)
            e = KaleidocycleEquations(n, orientation, gauge=g)
            cnt = s.counts
            assert (cnt["n_unknowns"], cnt["n_equations"]) == (e.n_unknowns, e.n_equations)
            assert (cnt["expected_dim"], cnt["expected_fibre_dim"]) == (n - 5, n - 6)
            assert cnt["group_dim"] == e.group_dimension


# ----------------------------------------------------------------------------- Jacobians
def _random_point(eq: KaleidocycleEquations, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).normal(size=eq.n_unknowns)


@pytest.mark.parametrize("orientation", ORIENTATIONS)
@pytest.mark.parametrize(("gauge", "c"), FORMS, ids=FORM_IDS)
@pytest.mark.parametrize("n", [3, 4, 7, 10])
def test_jacobian_matches_finite_differences(n: int, gauge: bool, c: float | None,
                                             orientation: str) -> None:
    """Sparse analytic Jacobian = central differences (h = 1e-6) to 1e-7, real and complex."""
    eq = KaleidocycleEquations(n, orientation, c=c, gauge=gauge)
    x = _random_point(eq, seed=n)
    h = 1e-6
    eye = np.eye(eq.n_unknowns)
    fd = np.stack([(eq.residual(x + h * e) - eq.residual(x - h * e)) / (2 * h) for e in eye],
                  axis=1)
    jac = eq.jacobian(x)
    assert jac.shape == (eq.n_equations, eq.n_unknowns)
    assert np.max(np.abs(jac.toarray() - fd)) <= 1e-7
    # holomorphic: the same identity along a complex direction at a complex point
    rng = np.random.default_rng(n + 1)
    z = x + 1j * rng.normal(size=x.size)
    v = rng.normal(size=x.size) + 1j * rng.normal(size=x.size)
    directional = (eq.residual(z + h * v) - eq.residual(z - h * v)) / (2 * h)
    assert np.max(np.abs(eq.jacobian(z) @ v - directional)) <= 1e-7


@pytest.mark.parametrize("orientation", ORIENTATIONS)
@pytest.mark.parametrize(("gauge", "c"), FORMS, ids=FORM_IDS)
@pytest.mark.parametrize("n", [3, 4, 7, 10])
def test_jacobian_and_residual_match_sympy(n: int, gauge: bool, c: float | None,
                                           orientation: str) -> None:
    """Analytic Jacobian = lambdified sympy Jacobian to 1e-13 (both are exact polynomial
    evaluations); the numeric residual = the residual evaluated by sympy to 1e-13."""
    eq = KaleidocycleEquations(n, orientation, c=c, gauge=gauge)
    s = KaleidocycleSystem(n, orientation, c=c, gauge=gauge)
    assert [v.name for v in s.variables] == _variable_names(n, gauge, c is None)
    f, j = s.lambdify()
    x = _random_point(eq, seed=100 + n)
    assert np.max(np.abs(eq.jacobian_dense(x) - j(x))) <= 1e-13
    assert np.max(np.abs(eq.residual(x) - f(x))) <= 1e-13
    if n <= 7:
        assert np.max(np.abs(eq.residual(x) - s.substitute(x))) <= 1e-13


def _variable_names(n: int, gauge: bool, c_free: bool) -> list[str]:
    names = [f"b{k}{a}" for k in range(n) for a in "xyz"]
    if gauge:
        names = [m for m in names if m not in ("b0x", "b0y", "b0z", "b1y")]
    return names + (["c"] if c_free else [])


def test_sparse_jacobian_has_linear_nonzeros() -> None:
    """O(N) nonzeros: at most 3 + 6 + 1 per norm/dot row and 3N per closure row."""
    for n in (10, 100, 1000):
        eq = KaleidocycleEquations(n, "anti")
        nnz = eq.jacobian(_random_point(eq, seed=n)).nnz
        assert nnz <= 3 * n + 7 * n + 3 * 3 * n


# ----------------------------------------------------------------------------- O(3)
@pytest.mark.parametrize("reflection", [False, True])
def test_residual_equivariance_at_random_points(reflection: bool) -> None:
    """norm_n and dot_n are O(3)-invariant; closure(Q b) = det(Q) Q closure(b), to 1e-13."""
    rng = np.random.default_rng(3)
    for n, orientation in [(5, "anti"), (8, "oriented"), (13, "anti")]:
        eq = KaleidocycleEquations(n, orientation)
        b = rng.normal(size=(n, 3))
        q = random_orthogonal(rng, reflection)
        r = eq.residual(eq.join(b, 0.2))
        rq = eq.residual(eq.join(b @ q.T, 0.2))
        bl = eq.blocks
        assert np.max(np.abs(rq[: bl.dot.stop] - r[: bl.dot.stop])) <= 1e-13
        expected = np.linalg.det(q) * q @ r[bl.closure]
        assert np.max(np.abs(rq[bl.closure] - expected)) <= 1e-13


@pytest.mark.parametrize("reflection", [False, True])
def test_residual_invariance_on_moduli(moduli_points: dict, reflection: bool) -> None:
    """At points of M_N, Q b is again a point of M_N with the same c (residual <= 1e-12)."""
    rng = np.random.default_rng(4)
    for cfg in moduli_points.values():
        q = random_orthogonal(rng, reflection)
        moved = cfg.transformed(q)
        assert moved.max_residual <= 1e-12
        assert abs(moved.c - cfg.c) <= 1e-13
        np.testing.assert_allclose(moved.dot_products, cfg.dot_products, atol=1e-13)


@pytest.mark.parametrize("reflection", [False, True])
def test_canonical_form_is_invariant(moduli_points: dict, reflection: bool) -> None:
    """canonical(Q b) == canonical(b) to 1e-12 for random Q in O(3), and it is in the gauge."""
    rng = np.random.default_rng(5)
    for cfg in moduli_points.values():
        canon = cfg.canonical().hinges
        np.testing.assert_allclose(canon[0], [0.0, 0.0, 1.0], atol=1e-15)
        assert canon[1, 1] == 0.0 and canon[1, 0] > 0
        for _ in range(3):
            q = random_orthogonal(rng, reflection)
            other = cfg.transformed(q).canonical().hinges
            assert np.max(np.abs(other - canon)) <= 1e-12


def test_gauge_round_trip(moduli_points: dict) -> None:
    """configuration -> to_gauge -> from_gauge gives back the hinges (1e-12); the gauge
    unknowns solve the gauge-fixed equations (residual <= 1e-12)."""
    for (n, orientation), cfg in moduli_points.items():
        x, q = cfg.to_gauge()
        eq = KaleidocycleEquations(n, orientation, gauge=True)
        assert x.shape == (3 * n - 3,)
        assert np.max(np.abs(eq.residual(x))) <= 1e-12
        back = Configuration.from_gauge(x, n, orientation, q)
        assert np.max(np.abs(back.hinges - cfg.hinges)) <= 1e-12
        assert np.allclose(q @ q.T, np.eye(3), atol=1e-14)


def test_distance_is_o3_invariant_metric(moduli_points: dict) -> None:
    """d(Q b, b) ~ 0 (<= 1e-6: a square root of a rounding error), symmetry to 1e-12,
    invariance under O(3) on either argument, the triangle inequality on samples, and
    d > 0 between distinct points."""
    rng = np.random.default_rng(6)
    for n in (7, 8, 11):
        cfgs = [moduli_points[(n, "anti")]]
        cfgs += [project_onto_moduli(n, "anti", seed=1000 + n + k) for k in range(2)]
        a, b, c = cfgs
        for cfg in cfgs:
            for reflection in (False, True):
                q = random_orthogonal(rng, reflection)
                assert cfg.distance(cfg.transformed(q)) <= 1e-6
        assert abs(a.distance(b) - b.distance(a)) <= 1e-12
        q = random_orthogonal(rng, True)
        assert abs(a.transformed(q).distance(b) - a.distance(b)) <= 1e-9
        assert a.distance(b) > 1e-3 and b.distance(c) > 1e-3
        for x, y, z in [(a, b, c), (b, c, a), (c, a, b)]:
            assert x.distance(z) <= x.distance(y) + y.distance(z) + 1e-9


# ----------------------------------------------------------------------------- involution
@pytest.mark.parametrize(("n", "orientation"), [(7, "oriented"), (7, "anti"), (8, "oriented"),
                                                (8, "anti"), (11, "anti")])
def test_involution(moduli_points: dict, n: int, orientation: str) -> None:
    """b_n -> (-1)^n b_n maps M_N to M_N with c -> -c; odd N swaps the orientation, even N
    keeps it; it is an involution."""
    cfg = moduli_points[(n, orientation)]
    inv = cfg.involution()
    swapped = {"oriented": "anti", "anti": "oriented"}[orientation]
    assert inv.orientation == (swapped if n % 2 else orientation)
    assert inv.max_residual <= 1e-12
    assert abs(inv.c + cfg.c) <= 1e-13
    twice = inv.involution()
    assert twice.orientation == cfg.orientation
    assert np.array_equal(twice.hinges, cfg.hinges)


# ----------------------------------------------------------------------------- Darboux curve
def test_darboux_curve_closes_with_unit_steps(moduli_points: dict) -> None:
    """On M_N the curve of (eqn:Darboux_form) closes, |gamma_N - gamma_0| < 1e-12, and its steps
    have length eps (1e-12)."""
    for (n, orientation), cfg in moduli_points.items():
        for eps in (1.0, 2.5):
            gamma = cfg.curve(eps)
            assert gamma.shape == (n + 1, 3)
            assert np.all(gamma[0] == 0.0)
            assert np.linalg.norm(gamma[-1] - gamma[0]) < 1e-12
            steps = np.linalg.norm(np.diff(gamma, axis=0), axis=1)
            assert np.max(np.abs(steps - eps)) <= 1e-12
        assert cfg.closure_error() < 1e-12
        direct = darboux_curve(cfg.hinges, 1 if orientation == "oriented" else -1)
        assert np.array_equal(direct, cfg.curve())


def test_darboux_curve_of_non_kaleidocycle_does_not_close() -> None:
    """The closure is a real condition: random unit hinges give an open curve."""
    rng = np.random.default_rng(8)
    b = rng.normal(size=(9, 3))
    b /= np.linalg.norm(b, axis=1)[:, None]
    assert Configuration(b, "anti").closure_error() > 1e-3


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(("bad", "shown"), [(2, "2"), (0, "0"), (-4, "-4"), (3.5, "3.5"),
                                            (6.0, "6.0"), ("6", "'6'"), (None, "None"),
                                            (True, "True")])
def test_bad_n_is_rejected(bad: object, shown: str) -> None:
    """N < 3 and non-integer N raise InvalidInputError naming the value."""
    for build in (KaleidocycleEquations, KaleidocycleSystem):
        with pytest.raises(InvalidInputError) as info:
            build(bad, "anti")
        assert shown in str(info.value)


@pytest.mark.parametrize("bad", ["sideways", "", 0, 2, None])
def test_bad_orientation_is_rejected(bad: object) -> None:
    for build in (KaleidocycleEquations, KaleidocycleSystem):
        with pytest.raises(InvalidInputError) as info:
            build(6, bad)
        assert repr(bad) in str(info.value)
    with pytest.raises(InvalidInputError):
        Configuration(np.tile([0.0, 0.0, 1.0], (4, 1)), bad)


@pytest.mark.parametrize(("bad", "shown"), [(1.5, "1.5"), (-1.01, "-1.01"), (math.nan, "nan"),
                                            (math.inf, "inf"), ("x", "'x'")])
def test_bad_c_is_rejected(bad: object, shown: str) -> None:
    """c outside [-1, 1], NaN, infinite or not a number raises naming the value."""
    for build in (KaleidocycleEquations, KaleidocycleSystem):
        with pytest.raises(InvalidInputError) as info:
            build(6, "anti", c=bad)
        assert shown in str(info.value)
    with pytest.raises(InvalidInputError):
        KaleidocycleSystem(6, "anti", c=sympy.Float(1.5))


def test_boundary_c_is_accepted() -> None:
    for c in (-1, 1, 0, sympy.Rational(1, 3)):
        assert KaleidocycleEquations(6, "anti", c=float(c)).c == float(c)
        assert KaleidocycleSystem(6, "anti", c=c).c == c


@pytest.mark.parametrize(("hinges", "shown"), [
    (np.ones((4, 2)), "(4, 2)"),
    (np.ones(3), "(3,)"),
    (np.ones((2, 2, 3)), "(2, 2, 3)"),
])
def test_bad_hinge_shape_is_rejected(hinges: np.ndarray, shown: str) -> None:
    with pytest.raises(InvalidInputError) as info:
        Configuration(hinges, "anti")
    assert shown in str(info.value)


def test_too_few_hinges_are_rejected() -> None:
    with pytest.raises(InvalidInputError) as info:
        Configuration(np.tile([0.0, 0.0, 1.0], (2, 1)), "anti")
    assert "2" in str(info.value)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_hinges_are_rejected(value: float) -> None:
    b = np.tile([0.0, 0.0, 1.0], (5, 1))
    b[3, 1] = value
    with pytest.raises(InvalidInputError) as info:
        Configuration(b, "oriented")
    assert "b_3" in str(info.value) and str(value) in str(info.value)


def test_non_unit_hinges_are_rejected() -> None:
    b = np.tile([0.0, 0.0, 1.0], (5, 1))
    b[2] = [0.0, 0.0, 2.0]
    with pytest.raises(InvalidInputError) as info:
        Configuration(b, "anti")
    assert "b_2" in str(info.value) and "2" in str(info.value)
    # within the stated tolerance (1e-8 on | |b_n| - 1 |) a hinge is accepted
    b[2] = [0.0, 0.0, 1.0 + 1e-10]
    assert Configuration(b, "anti").n == 5


def test_non_real_hinges_are_rejected() -> None:
    with pytest.raises(InvalidInputError):
        Configuration([["a", "b", "c"]] * 4, "anti")
