"""Witness sets: degrees of known curves, the trace test, and the Bricard 6R curve (degree 8)."""

import numpy as np
import sympy

from kaleidospace.homotopy.witness import kaleidocycle_fibre_system, trace_test, witness_set

x, y, z = sympy.symbols("x y z")


def test_twisted_cubic_degree_3_both_methods():
    from kaleidospace.homotopy.systems import PolynomialSystem
    F = PolynomialSystem.from_sympy([x * z - y ** 2, y - z ** 2, x - y * z], [x, y, z])
    for method in ("total_degree", "monodromy"):
        W = witness_set(F, 1, method=method, seed=1)
        assert W.degree == 3 and W.trace_test_passed, method
        assert W.trace_test_residual < 1e-9 and W.max_residual < 1e-10


def test_complete_intersection_curve_degree_is_bezout():
    from kaleidospace.homotopy.systems import PolynomialSystem
    F = PolynomialSystem.from_sympy([x ** 2 + y ** 2 + z ** 2 - 1, x * y * z - x - 2], [x, y, z])
    W = witness_set(F, 1, method="monodromy", seed=0)
    assert W.degree == 6 and W.trace_test_passed


def test_trace_test_rejects_an_incomplete_witness_set():
    from kaleidospace.homotopy.systems import PolynomialSystem
    F = PolynomialSystem.from_sympy([x ** 2 + y ** 2 + z ** 2 - 1, x * y - z], [x, y, z])
    W = witness_set(F, 1, method="total_degree", seed=0)
    assert W.degree == 4 and W.trace_test_passed
    resid, passed, _ = trace_test(F, W.slice_matrix, W.slice_constants, W.points[:3],
                                  np.random.default_rng(5))
    assert not passed and resid > 1e-3


def test_bricard_six_r_is_one_curve_of_degree_8():
    """N = 6, c = 0, anti (b_6 = -b_0), b_0 = e_3 and b_1 = e_1 pinned (Bertini's BricardSixR:
    z_1 = e_1, z_6 = e_3): a curve of degree 8, certified by the trace test."""
    F = kaleidocycle_fibre_system(6, "anti", 0.0)
    assert (F.n_unknowns, F.n_equations) == (12, 12)
    W = witness_set(F, 1, seed=0)
    assert W.dimension == 1 and W.degree == 8
    assert W.trace_test_passed and W.trace_test_residual < 1e-9
    assert W.max_residual < 1e-10
    # the points are regular points of a curve: corank of the Jacobian is exactly 1
    for p in W.points:
        sv = np.linalg.svd(F.jacobian(p), compute_uv=False)
        assert sv[-1] < 1e-10 * sv[0] and sv[-2] > 1e-6 * sv[0]


def test_cli_rejects_bad_input():
    import pytest

    from kaleidospace.cli import main
    for argv in (["witness", "6", "--c", "1.5"], ["witness", "6", "--c", "1"],
                 ["witness", "6", "--c", "0.2", "--dim", "-1"]):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 2
