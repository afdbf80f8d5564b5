"""Path tracking: total-degree homotopies with known roots, parameter homotopies, return codes."""

import numpy as np
import pytest
import sympy

from kaleidospace.homotopy.homotopies import ParameterHomotopy, StraightLineHomotopy
from kaleidospace.homotopy.systems import ParametricSystem, PolynomialSystem
from kaleidospace.homotopy.tracker import ReturnCode, TrackerOptions, solve_total_degree, track
from kaleidospace.moduli import KaleidocycleEquations

x, y = sympy.symbols("x y")


def _match(found, expected, tol):
    """Every expected root has a found root within tol (and the counts agree)."""
    assert len(found) == len(expected)
    for e in expected:
        assert min(np.max(np.abs(f - e)) for f in found) < tol


@pytest.mark.parametrize("eqs, roots", [
    ([x ** 2 - 1, y ** 2 - 4], [(a, b) for a in (1, -1) for b in (2, -2)]),
    ([x ** 2 + y ** 2 - 5, x * y - 2], [(1, 2), (2, 1), (-1, -2), (-2, -1)]),
    ([x ** 3 - 1, y ** 2 - x],
     [(w, s * np.sqrt(w)) for w in np.exp(2j * np.pi * np.arange(3) / 3) for s in (1, -1)]),
    ([(x - 1) * (x - 2) * (x + 3) * (x - 0.5j), y - 2 * x + 1],
     [(r, 2 * r - 1) for r in (1, 2, -3, 0.5j)]),
])
def test_total_degree_recovers_all_known_roots(eqs, roots):
    F = PolynomialSystem.from_sympy(eqs, [x, y])
    res = solve_total_degree(F, seed=3)
    # Bezout number of paths, all successful, all roots to 1e-12
    assert len(res.path_results) == F.bezout_number == len(roots)
    assert res.n_success == F.bezout_number
    _match(res.solutions, [np.array(r, dtype=complex) for r in roots], 1e-12)
    assert res.max_residual < 1e-12


@pytest.mark.parametrize("preset", ["default", "fast", "conservative"])
def test_presets_roots_of_unity(preset):
    z = sympy.symbols("z0:3")
    F = PolynomialSystem.from_sympy([z[0] ** 5 - 1, z[1] ** 3 - 2 * z[0], z[2] ** 2 - z[1]], z)
    res = solve_total_degree(F, options=TrackerOptions.preset(preset), seed=1)
    assert res.n_success == 30 and len(res.solutions) == 30
    for s in res.solutions:
        assert abs(s[0] ** 5 - 1) < 1e-12 and abs(s[2] ** 6 - 2 * s[0]) < 1e-11


def test_path_to_infinity_is_flagged():
    # Bezout 2, one finite root (2, 1/2): the other path diverges
    F = PolynomialSystem.from_sympy([x * y - 1, x - 2], [x, y])
    res = solve_total_degree(F, seed=1)
    assert sorted(res.counts()) == ["at_infinity", "success"]
    _match(res.solutions, [np.array([2, 0.5])], 1e-13)


def test_invalid_start_value():
    F = PolynomialSystem.from_sympy([x ** 2 - 1, y ** 2 - 4], [x, y])
    G = PolynomialSystem.from_sympy([x ** 2 - 1, y ** 2 - 1], [x, y])
    hom = StraightLineHomotopy(G, F, gamma=np.exp(1j))
    r = track(hom, np.array([0.3, 2.0]))
    assert r.return_code == ReturnCode.INVALID_START_VALUE and not r.success
    assert track(hom, np.array([1.0, -1.0])).return_code == ReturnCode.SUCCESS


def test_circle_radius_parameter_homotopy():
    # x^2 + y^2 = p, y = x/2; from p = 1 to p = 9 along the real segment: x = 3 * 2/sqrt(5)
    fam = ParametricSystem(lambda v, p: np.array([v @ v - p[0], v[1] - v[0] / 2]),
                           lambda v, p: np.array([2 * v, [-0.5, 1.0]]),
                           lambda v, p: np.array([[-1.0], [0.0]]), 2, 2, 1)
    start = np.array([2, 1]) / np.sqrt(5)
    r = track(ParameterHomotopy(fam, [1.0], [9.0]), start)
    assert r.success and r.accepted_steps > 0
    assert np.allclose(r.solution, 3 * start, atol=1e-13, rtol=0)
    assert r.condition < 10


def test_kaleidocycle_fibre_parameter_homotopy():
    """Move c on a real fibre of (eq:DH) (N = 8, gauge): the endpoint solves the new fibre."""
    n, c0 = 8, None
    eq_free = KaleidocycleEquations(n, "anti", gauge=True)
    rng = np.random.default_rng(0)
    from kaleidospace.homotopy.newton import newton
    x0 = newton(eq_free.residual, eq_free.jacobian, rng.normal(size=eq_free.n_unknowns)).x
    c0 = float(x0[-1])
    # a regular point of the fibre: close the fibre system (square) with random linear slices
    fam_c = ParametricSystem.kaleidocycle_c(n, "anti", gauge=True)
    k = fam_c.n_unknowns - fam_c.n_equations
    a_mat = rng.normal(size=(k, fam_c.n_unknowns))
    a_vec = a_mat @ x0[:-1]
    fam = ParametricSystem(
        lambda v, p: np.concatenate([fam_c.residual(v, p), a_mat @ v - a_vec]),
        lambda v, p: np.vstack([fam_c.jacobian_x(v, p), a_mat]),
        lambda v, p: np.vstack([fam_c.jacobian_p(v, p), np.zeros((k, 1))]),
        fam_c.n_unknowns, fam_c.n_unknowns, 1)
    c1 = c0 + 0.01 * np.sign(-c0)
    r = track(ParameterHomotopy(fam, [c0], [c1]), x0[:-1])
    assert r.success
    eq1 = KaleidocycleEquations(n, "anti", c=float(np.real(c1)), gauge=True)
    assert np.max(np.abs(np.imag(r.solution))) < 1e-12
    assert np.max(np.abs(eq1.residual(np.real(r.solution)))) < 1e-12


def test_system_constructors_agree_on_complex_points():
    """KaleidocycleEquations (O(N) evaluator) and KaleidocycleSystem (sympy) give the same
    residual and Jacobian at a complex point, and the degrees of (eq:DH) are all 2."""
    from kaleidospace.moduli import KaleidocycleSystem
    eq = KaleidocycleEquations(6, "anti", gauge=True)
    a = PolynomialSystem.from_equations(eq)
    b = PolynomialSystem.from_kaleidocycle_system(KaleidocycleSystem(6, "anti", gauge=True))
    rng = np.random.default_rng(0)
    v = rng.normal(size=a.n_unknowns) + 1j * rng.normal(size=a.n_unknowns)
    assert np.max(np.abs(a(v) - b(v))) < 1e-12
    assert np.max(np.abs(a.jacobian(v) - b.jacobian(v))) < 1e-12
    assert a.degrees == b.degrees
    assert set(b.degrees) <= {1, 2}
    # slices append A x - a
    s = a.sliced(np.eye(1, a.n_unknowns), np.array([2.0]))
    assert s.n_equations == a.n_equations + 1 and abs(s(v)[-1] - (v[0] - 2.0)) < 1e-15
