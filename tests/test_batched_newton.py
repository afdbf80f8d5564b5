"""Batched kernels of issue 17: the stacked evaluation of (eq:DH), the batched minimum-norm step,
Newton from many starts at once, batched projections and continuation in c. Each states that
the batched form computes what the one-point form computes (to round-off), including the
return codes, and that the points reached lie on the solution sets.
"""

from __future__ import annotations

import numpy as np
import pytest

from kaleidospace.homotopy.kkt import kkt_dense, kkt_matrix
from kaleidospace.homotopy.linalg import dense_min_norm, min_norm_steps
from kaleidospace.homotopy.newton import NewtonCode, NewtonOptions, newton, newton_many
from kaleidospace.homotopy.projection import PROJECTION_OPTIONS, project, project_many
from kaleidospace.homotopy.sampling import continue_in_c, continue_in_c_many, sample_fibre
from kaleidospace.moduli.equations import KaleidocycleEquations
from kaleidospace.numerics import random_hinges


@pytest.mark.parametrize("gauge", [False, True])
@pytest.mark.parametrize("c", [None, 0.3])
def test_stacked_residual_and_jacobian_equal_the_one_point_values(c, gauge):
    rng = np.random.default_rng(0)
    for n, o in ((6, "anti"), (9, "oriented")):
        eq = KaleidocycleEquations(n, o, c=c, gauge=gauge)
        x = rng.normal(size=(5, eq.n_unknowns)) + 1j * rng.normal(size=(5, eq.n_unknowns))
        r, j = eq.residual(x), eq.jacobian_dense(x)
        assert r.shape == (5, eq.n_equations) and j.shape == (5, eq.n_equations, eq.n_unknowns)
        for k in range(5):
            scale = max(1.0, float(np.max(np.abs(r[k]))))      # round-off of the sums
            assert np.max(np.abs(r[k] - eq.residual(x[k]))) <= 1e-15 * scale
            assert np.array_equal(j[k], eq.jacobian_dense(x[k]))
        if c is not None:     # each point on its own fibre
            cs = np.array([-0.9, -0.2, 0.0, 0.4, 1.0])
            rc = eq.residual(x, c=cs)
            for k in range(5):
                one = KaleidocycleEquations(n, o, c=cs[k], gauge=gauge).residual(x[k])
                assert np.max(np.abs(rc[k] - one)) <= 1e-15 * max(1.0, np.abs(one).max())


@pytest.mark.parametrize("gauge", [False, True])
@pytest.mark.parametrize("c", [None, 0.3])
def test_one_real_point_residual_is_the_stacked_and_the_plain_formula(c, gauge):
    """The one-point real residual (one gather, the Newton loops' path) gives the stacked
    evaluator's values to 2 ulp of their scale (bitwise on the reference machine) and the plain
    formulas |b_n|^2 - 1, <b_n, b_{n+1}> - c, sum b_{n+1} x b_n (b_N = s b_0)."""
    rng = np.random.default_rng(4)
    for n in (3, 7, 8, 16, 41):
        for o in ("anti", "oriented"):
            eq = KaleidocycleEquations(n, o, c=c, gauge=gauge)
            for x in rng.normal(size=(6, eq.n_unknowns)) * np.array([[1e-3], [1], [1], [1],
                                                                       [1e3], [1]]):
                r = eq.residual(x)
                stacked = eq.residual(x[None])[0]
                assert r.shape == (eq.n_equations,)
                assert np.max(np.abs(r - stacked)) <= 4.5e-16 * max(1.0, np.abs(stacked).max())
                b, cc = eq.split(x)
                nxt = np.vstack([b[1:], eq.sign * b[:1]])
                plain = np.concatenate([(np.sum(b * b, axis=1) - 1.0)[1 if gauge else 0:],
                                        np.sum(b * nxt, axis=1) - cc,
                                        np.cross(nxt, b).sum(axis=0)])
                assert np.max(np.abs(r - plain)) <= 1e-13 * max(1.0, np.abs(plain).max())


def test_per_point_c_needs_a_fixed_c_form():
    eq = KaleidocycleEquations(7, "anti")
    with pytest.raises(ValueError, match="fixed-c"):
        eq.residual(np.zeros((2, eq.n_unknowns)), c=np.zeros(2))


def test_batched_min_norm_steps_equal_lstsq_also_when_rank_deficient():
    rng = np.random.default_rng(1)
    for shape in ((8, 15, 18), (6, 14, 14), (5, 20, 12)):
        jac = rng.normal(size=shape)
        jac[0, -1] = jac[0, 0]                   # a rank-deficient Jacobian (SVD step)
        jac[1, :, -1] = 0.0 if shape[1] > shape[2] else jac[1, :, -1]
        rhs = rng.normal(size=shape[:2])
        ref = np.array([np.linalg.lstsq(a, b, rcond=None)[0]
                        for a, b in zip(jac, rhs, strict=True)])
        tol = 1e-12 * max(1.0, float(np.abs(ref).max()))
        assert np.max(np.abs(min_norm_steps(jac, rhs) - ref)) <= tol
        z = jac + 1j * rng.normal(size=shape)
        refz = np.array([np.linalg.lstsq(a, b, rcond=None)[0] for a, b in zip(z, rhs, strict=True)])
        assert np.max(np.abs(min_norm_steps(z, rhs) - refz)) <= 1e-10
    bad = np.full((1, 3, 4), np.nan)
    assert np.all(np.isnan(min_norm_steps(bad, np.ones((1, 3)))))


@pytest.mark.parametrize("complex_", [False, True])
def test_dense_min_norm_is_the_minimum_norm_least_squares_solution(complex_):
    # the rank-revealing solve (gelsy) against the SVD of numpy.linalg.lstsq on full-rank,
    # rank-deficient, wide and tall systems; the solution is orthogonal to ker A (minimum
    # norm) and solves the normal equations A^H (A x - b) = 0 (least squares)
    rng = np.random.default_rng(7)
    for m, k, rank in ((15, 18, 15), (18, 18, 16), (20, 12, 12), (20, 12, 9), (9, 30, 5)):
        left = rng.normal(size=(m, rank)) + (1j * rng.normal(size=(m, rank)) if complex_ else 0)
        a = left @ rng.normal(size=(rank, k))                             # rank ``rank``
        b = rng.normal(size=m) + (1j * rng.normal(size=m) if complex_ else 0)
        a0, b0 = a.copy(), b.copy()
        x = dense_min_norm(a, b)
        assert np.array_equal(a, a0) and np.array_equal(b, b0)          # inputs untouched
        ref = np.linalg.lstsq(a, b, rcond=None)[0]
        scale = max(1.0, float(np.abs(ref).max()))
        assert np.max(np.abs(x - ref)) <= 1e-10 * scale
        assert np.max(np.abs(a.conj().T @ (a @ x - b))) <= 1e-10 * np.abs(a).max() ** 2 * scale
        _, s, vh = np.linalg.svd(a)
        assert int(np.sum(s > 1e-10 * s[0])) == rank
        kernel = vh[rank:].conj()                                         # ker A, columns
        assert np.max(np.abs(kernel.conj() @ x), initial=0.0) <= 1e-10 * scale
        two = dense_min_norm(a, np.stack([b, 2 * b], axis=1))           # several right sides
        assert np.max(np.abs(two[:, 1] - 2 * x)) <= 1e-10 * scale
    with pytest.raises(np.linalg.LinAlgError):
        dense_min_norm(np.full((3, 4), np.nan), np.ones(3))
    with pytest.raises(ValueError):
        dense_min_norm(np.eye(2), np.ones(2), method="qr")


def test_newton_many_follows_newton_row_by_row():
    """Same codes, iterations and limits as one Newton run per start (the unit circle in R^2,
    with starts that converge, stagnate at a least-squares point, or do not move)."""
    def f(x):
        return np.array([x[0] ** 2 + x[1] ** 2 - 1.0, x[0] ** 2 + x[1] ** 2 - 1.5])

    def j(x):
        return np.array([[2 * x[0], 2 * x[1]], [2 * x[0], 2 * x[1]]])

    starts = np.array([[2.0, 0.5], [0.1, 0.2], [5.0, -3.0], [1.0, 0.0]])
    for opt in (NewtonOptions(atol=1e-13, max_iters=30),
                NewtonOptions(atol=1e-13, max_iters=30, stagnation_window=3)):
        many = newton_many(lambda xs, idx: (np.array([f(x) for x in xs]),
                                            np.array([j(x) for x in xs])), starts, opt)
        for x0, r in zip(starts, many, strict=True):
            one = newton(f, j, x0, opt)
            assert (r.code, r.iterations) == (one.code, one.iterations)
            assert np.max(np.abs(r.x - one.x)) <= 1e-12
            assert len(r.history) == len(one.history)
    # the inconsistent system: a least-squares point, never a success
    assert all(r.code is not NewtonCode.SUCCESS for r in many)


@pytest.mark.parametrize("n, orientation, c", [(7, "anti", 0.1), (8, "oriented", -0.3),
                                               (9, "anti", None), (12, "oriented", 0.5)])
def test_project_many_reaches_the_fibre_like_project(n, orientation, c):
    rng = np.random.default_rng(n)
    eq = KaleidocycleEquations(n, orientation, c=c)
    x0 = np.array([eq.join(random_hinges(n, rng)) for _ in range(6)])
    many = project_many(eq, x0)
    for x, r in zip(x0, many, strict=True):
        one = project(eq, x, PROJECTION_OPTIONS)
        assert r.status == one.status
        if r.success:
            assert r.residual <= 1e-13 and np.max(np.abs(eq.residual(r.x))) <= 1e-13
            assert one.residual <= 1e-13   # (the points may differ: Gauss-Newton from far away)


def test_project_many_with_one_fibre_per_start():
    rng = np.random.default_rng(3)
    eq = KaleidocycleEquations(8, "oriented", c=0.0)
    cs = np.array([-0.4, 0.0, 0.3, 0.6])
    x0 = np.array([eq.join(random_hinges(8, rng)) for _ in cs])
    for ck, r in zip(cs, project_many(eq, x0, c=cs), strict=True):
        assert r.equations.c == ck
        if r.success:
            assert abs(r.c() - ck) == 0.0
            assert np.max(np.abs(r.equations.residual(r.x))) <= 1e-13


def test_continue_in_c_many_equals_one_continuation_per_start():
    rng = np.random.default_rng(5)
    free = KaleidocycleEquations(8, "oriented")
    pts = []
    for _ in range(4):
        r = project(free, free.join(random_hinges(8, rng)))
        b, c = free.split(r.x)
        pts.append((b / np.linalg.norm(b, axis=1)[:, None], float(c)))
    target = 0.2
    many = continue_in_c_many(np.array([b for b, _ in pts]), "oriented",
                              np.array([c for _, c in pts]), target)
    fibre = KaleidocycleEquations(8, "oriented", c=target)
    for (b, c0), (bm, res) in zip(pts, many, strict=True):
        bo, reso = continue_in_c(b, "oriented", c0, target)
        assert (bm is None) == (bo is None)
        if bm is not None:
            assert res <= 1e-11 and np.max(np.abs(fibre.residual(fibre.join(bm)))) <= 1e-11
            assert np.max(np.abs(bm - bo)) <= 1e-8          # the same path, round-off apart


def test_sampler_at_unit_c_runs_no_random_start():
    """|c| = 1 forces b_{n+1} = c b_n: the fibre is one degenerate point (c^N = s) or empty."""
    s = sample_fibre(7, "oriented", 1.0, samples=2, degenerate="keep", max_starts=6,
                     continuation_starts=6, start_hinges=[np.outer(np.ones(7), [0, 0, 1.0])])
    assert s.starts == 1 and s.successes == 1 and s.degenerate == [True]
    assert any("|c| = 1" in note for note in s.notes) and "|c| = 1" in s.message
    e = sample_fibre(7, "anti", 1.0, samples=2, degenerate="keep", max_starts=6)
    assert not e.nonempty and e.starts == 0


def test_dense_kkt_matrix_equals_the_sparse_one():
    rng = np.random.default_rng(2)
    for n, o in ((7, "anti"), (10, "oriented")):
        eq = KaleidocycleEquations(n, o, gauge=True)
        x, lam = rng.normal(size=eq.n_unknowns), rng.normal(size=eq.n_equations)
        assert np.array_equal(kkt_dense(eq, x, lam), kkt_matrix(eq, x, lam).toarray())
