"""The faster paths of issue 17 give the results of the reference computations they replace.

Batched polar factors against the SVD (O(3) alignment), the tracer's structured bordered solve
and its eigvalsh + bordered-system tangent against the dense SVD, the period without the
relabelled returns, and the reuse of already computed extremes and periods (identical results).
"""

import dataclasses

import numpy as np
import pytest

from kaleidospace.analysis.circle import KktCurve, circle_test, trace_extreme_fibre
from kaleidospace.analysis.critical import TRACE_OPTIONS
from kaleidospace.analysis.flows import compare_flows, flow_orbit, orbit_period
from kaleidospace.analysis.verify.run import _check_items, _longest_first
from kaleidospace.errors import InvalidInputError
from kaleidospace.homotopy.extreme import extreme_value
from kaleidospace.homotopy.tracing import curve_tangent, trace_curve
from kaleidospace.numerics.alignment import POLAR_MIN_STACK, align, align_many, polar_factors
from kaleidospace.results import to_jsonable


def _svd_factor(m):
    u, _, vt = np.linalg.svd(m)
    return u @ vt


@pytest.mark.parametrize("kind", ["random", "near_rotation", "planar", "ill_conditioned"])
def test_polar_factors_are_the_svd_factors(kind):
    rng = np.random.default_rng(3)
    m = rng.normal(size=(2 * POLAR_MIN_STACK, 3, 3))
    if kind == "near_rotation":
        m = np.linalg.qr(m)[0] + 1e-9 * rng.normal(size=m.shape)
    elif kind == "planar":
        m[:, :, 2] = 0.0           # rank 2: the factor is not unique, the SVD's is returned
    elif kind == "ill_conditioned":
        m[:, :, 2] *= 1e-8
    q, det = polar_factors(m)
    assert np.max(np.abs(q @ np.transpose(q, (0, 2, 1)) - np.eye(3))) < 1e-14
    assert np.array_equal(det, np.sign(np.linalg.det(q)))
    if kind != "planar":
        assert np.max(np.abs(q - _svd_factor(m))) < 1e-12
    # the factor maximises <Q, m> over O(3): no SVD factor does better
    best = np.einsum("kij,kij->k", _svd_factor(m), m)
    assert np.all(np.einsum("kij,kij->k", q, m) >= best - 1e-12 * np.abs(best).max())


@pytest.mark.parametrize("proper", [False, True])
def test_align_many_equals_align_pair_by_pair(proper):
    rng = np.random.default_rng(5)
    b = rng.normal(size=(9, 3))
    rot = np.linalg.qr(rng.normal(size=(150, 3, 3)))[0]
    stack = b[None] @ rot + 1e-3 * rng.normal(size=(150, 9, 3))
    q, d, det = align_many(stack, b, proper=proper)
    for k in range(0, 150, 7):
        one = align(stack[k], b, proper=proper)
        assert abs(d[k] - one.distance) < 1e-13
        assert np.max(np.abs(q[k] - one.q)) < 1e-12 and det[k] == one.det


def test_kkt_tracer_paths_agree_with_the_dense_svd_paths():
    n = 8
    start = extreme_value(n, "anti", starts=2, seed=1).configuration
    loop = trace_extreme_fibre(n, "anti", start=start)
    curve = KktCurve(n, "anti", 1)
    z0 = curve.of(start)
    dense = trace_curve(curve.residual, curve.jacobian, z0, options=loop.options,
                        arc_coordinates=curve.arc_coordinates)
    # the structured bordered solve traces the same loop: the same points to the corrector's
    # accuracy (the dense trace, without the mirror closure, goes on for a second lap)
    m = loop.points - 1
    assert dense.closed and loop.closed and dense.n_points > m
    assert np.max(np.abs(dense.points[:m, curve.k:] - loop.multipliers[:m])) < 1e-9
    hinges = np.array([curve.hinges(z) for z in dense.points[:m]])
    assert np.max(np.abs(hinges - loop.hinges[:m])) < 1e-9
    # tangent from eigvalsh + the bordered system = the SVD's right singular vector
    z = dense.points[5]
    k = curve.jacobian(z)
    vt = np.linalg.svd(k)[2][-1]
    w = np.zeros(z.size)
    w[curve.arc_coordinates] = 1.0
    t = curve_tangent(curve.jacobian, z, arc_coordinates=curve.arc_coordinates,
                      previous=dense.curve_tangents[4])
    ref = vt / np.linalg.norm(w * vt) * np.sign((w * vt) @ t)
    assert np.max(np.abs(t - ref)) < 1e-9
    assert abs(dense.sigma_min[5] - np.linalg.svd(k, compute_uv=False)[-2]) < 1e-12


def test_tracing_without_singular_values_gives_the_same_points():
    n = 7
    start = extreme_value(n, "anti", starts=2, seed=1).configuration
    curve = KktCurve(n, "anti", 1)
    assert not TRACE_OPTIONS.singular_values
    without = trace_curve(curve.residual, curve.jacobian, curve.of(start), options=TRACE_OPTIONS)
    with_sv = trace_curve(curve.residual, curve.jacobian, curve.of(start),
                          options=dataclasses.replace(TRACE_OPTIONS, singular_values=True))
    assert without.closed and with_sv.closed
    assert np.array_equal(with_sv.points, without.points)
    assert np.all(np.isnan(without.sigma_min[1:])) and np.all(np.isfinite(with_sv.sigma_min))


def test_the_period_does_not_depend_on_the_relabelled_returns():
    cfg = extreme_value(7, "anti", starts=2).configuration
    full = flow_orbit(cfg, "sine-gordon", samples_per_period=12)
    lean = flow_orbit(cfg, "sine-gordon", samples_per_period=12, relabellings=False)
    assert full.period == lean.period and full.period_shift is not None
    assert lean.period_shift is None
    assert np.array_equal(full.hinges, lean.hinges)


def test_compare_flows_with_the_known_mkdv_period_is_the_same_comparison():
    cfg = extreme_value(7, "oriented", starts=2).configuration
    period = orbit_period(cfg, "mkdv", shifts=False, reversals=False).period
    a = to_jsonable(compare_flows(cfg, samples=4))
    b = to_jsonable(compare_flows(cfg, samples=4, mkdv_period=period))
    assert a == b


def test_circle_test_with_known_extremes_is_the_same_test():
    ext = extreme_value(7, "anti", starts=2, seed=0)
    a = to_jsonable(circle_test(7, starts=2, involution=False))
    b = to_jsonable(circle_test(7, starts=2, involution=False, extremes={0: ext}))
    for r in (a, b):
        r.pop("seconds")
        r["loop"].pop("seconds")
    assert a == b
    with pytest.raises(InvalidInputError, match="extremes"):
        circle_test(7, starts=2, involution=False, extremes={1: ext})   # seed 0's result


def test_verify_items_longest_first_is_a_permutation():
    items = _check_items(list(range(6, 12)), [3, 4, 5], 5, False)
    order = _longest_first(items)
    assert sorted(map(repr, order)) == sorted(map(repr, items))
    assert order[0].params["check"] == "anti_fibre" and order[0].n == 11


def test_stacked_projected_hessians_are_the_svd_kernel_hessians():
    """The stacked kernel bases (QR of J^T) and eigenproblems at the points of a traced loop
    give the spectrum of the Hessian of the Lagrangian on ker J computed independently (the SVD
    kernel of J, dense H): a Morse-Bott maximum circle, inertia (N-6, 1, 0), at every point."""
    from kaleidospace.homotopy.kkt import hessian_dense, projected_hessians
    from kaleidospace.numerics.rank import null_space, numerical_rank, numerical_ranks

    n = 9
    loop = trace_extreme_fibre(n, "anti", seed=2)
    curve = KktCurve(n, "anti", loop.sense)
    xs = np.array([curve.eq.join(h, loop.c) for h in loop.hinges[::4]])
    lams = np.asarray(loop.multipliers[::4])
    phs = projected_hessians(curve.eq, xs, lams, loop.sense)
    assert len(phs) == len(xs) > 5
    for x, lam, ph in zip(xs, lams, phs, strict=True):
        basis, ev = null_space(curve.eq.jacobian_dense(x))
        h = -hessian_dense(curve.eq, lam)
        ref = np.sort(np.linalg.eigvalsh(basis.T @ h @ basis))[::-1]
        assert ph.basis.shape == basis.shape and ph.jacobian.rank == ev.rank
        assert np.max(np.abs(ph.eigenvalues - ref)) < 1e-12 * max(1.0, np.max(np.abs(ref)))
        assert ph.inertia.counts == (n - 6, 1, 0)
    # the stacked ranks are the one-matrix ranks, singular value for singular value
    jacs = curve.eq.jacobian_dense(xs)[:, :, :-1]
    assert [r.singular_values for r in numerical_ranks(jacs)] == \
        [numerical_rank(j).singular_values for j in jacs]
    with pytest.raises(InvalidInputError):
        projected_hessians(curve.eq, xs, lams[:-1])
