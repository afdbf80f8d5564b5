"""Real fibre sampling, degeneracy flags and random walks on a fibre of pi_c."""

from __future__ import annotations

import numpy as np
import pytest

from kaleidospace import Configuration, InvalidInputError, KaleidocycleEquations
from kaleidospace.homotopy.projection import project
from kaleidospace.homotopy.sampling import (
    FOLD_MARGIN,
    continue_in_c,
    continue_in_c_many,
    creeps_to_fold,
    fibre_random_walk,
    fibre_tangent,
    sample_fibre,
)
from kaleidospace.moduli.degeneracy import DEGENERACY_TOL, degeneracy
from kaleidospace.numerics.hinges import normalise_rows, orbit_directions, random_hinges

RES_BOUND = 1e-12


@pytest.fixture(scope="module")
def anti9():
    return sample_fibre(9, "anti", 0.0, samples=3, seed=11)


def test_sampled_points_lie_on_the_fibre(anti9):
    s = anti9
    assert s.nonempty and s.successes == 3 == len(s.configurations) == len(s.residuals)
    assert s.starts == s.successes + sum(s.failures.values())
    eq = KaleidocycleEquations(9, "anti", c=0.0)
    for cfg, r in zip(s.configurations, s.residuals, strict=True):
        # independent re-evaluation of (eq:DH) with c = 0 fixed, b_9 = -b_0
        assert np.max(np.abs(eq.residual(cfg.hinges.ravel()))) < RES_BOUND
        assert r < RES_BOUND
        assert abs(cfg.c) < RES_BOUND and cfg.orientation == "anti"
        assert cfg.max_residual < RES_BOUND
    # distinct points (modulo O(3)): the fibre is 3-dimensional, random starts spread out
    d = [a.distance(b) for i, a in enumerate(s.configurations) for b in s.configurations[i + 1:]]
    assert min(d) > 1e-3


def test_sampling_is_reproducible_from_the_seed():
    a = sample_fibre(8, "anti", 0.3, samples=2, seed=5)
    b = sample_fibre(8, "anti", 0.3, samples=2, seed=5, max_starts=50)  # start k: rng([5, k])
    c = sample_fibre(8, "anti", 0.3, samples=2, seed=6)
    for x, y in zip(a.configurations, b.configurations, strict=True):
        assert np.array_equal(x.hinges, y.hinges)
    assert not np.allclose(a.configurations[0].hinges, c.configurations[0].hinges)
    g1 = sample_fibre(8, "anti", 0.3, samples=1, seed=np.random.default_rng(1))
    g2 = sample_fibre(8, "anti", 0.3, samples=1, seed=np.random.default_rng(1))
    assert np.array_equal(g1.configurations[0].hinges, g2.configurations[0].hinges)


def test_empty_fibre_is_recorded_not_hidden():
    # c = 0.6 > c*_7 (about 0.2954): outside pi_c(M_7^-) = [-1, c*_7] (paper, sec:final)
    s = sample_fibre(7, "anti", 0.6, samples=2, seed=0, max_starts=4)
    assert not s.nonempty and s.successes == 0 and s.configurations == []
    assert s.starts == 4 and sum(s.failures.values()) == 4
    assert s.best_failed_residual > 1e-6          # Gauss-Newton stalls far from F = 0
    assert not s.success and "empty" in s.message
    d = s.to_dict()
    assert d["nonempty"] is False and d["failures"] == s.failures and d["status"] == "failed"


def test_bad_input_is_rejected():
    with pytest.raises(InvalidInputError):
        sample_fibre(8, "anti", 1.5, samples=1)
    with pytest.raises(InvalidInputError):
        sample_fibre(8, "anti", 0.0, samples=0)
    with pytest.raises(InvalidInputError):
        sample_fibre(8, "twisted", 0.0, samples=1)


def test_degeneracy_flags():
    t = np.arange(6) * np.pi / 3
    hexagon = Configuration(np.stack([np.cos(t), np.sin(t), 0 * t], axis=1), "oriented")
    f = degeneracy(hexagon)
    assert f.planar and not f.fold and not f.parallel_neighbours and f.degenerate
    # alternating hinges u, v, u, v, ...: b_{n+1} = b_{n-1} everywhere (the curve folds back)
    u, v = np.array([0.0, 0.0, 1.0]), np.array([0.6, 0.0, 0.8])
    folded = Configuration(np.array([u, v] * 3), "oriented")
    f = degeneracy(folded)
    assert f.fold and f.fold_at == tuple(range(6)) and f.min_fold_distance < 1e-15
    assert f.stratum == "folds back (b_{n+1} = b_{n-1})"
    # b_1 = -b_0: parallel neighbours, the Darboux curve is undefined
    b = np.array([u, -u, v, [0.0, 1.0, 0.0], v, u])
    f = degeneracy(Configuration(b, "anti"))
    assert f.parallel_neighbours and 0 in f.parallel_at and f.curve_undefined
    assert not f.collinear
    # all hinges parallel: collinear (the orbit is 2-dimensional), and planar as well
    f = degeneracy(Configuration(np.outer((-1.0) ** np.arange(6), v), "oriented"))
    assert f.collinear and f.planar and f.parallel_neighbours


def test_generic_samples_are_not_degenerate(anti9):
    for cfg, flag in zip(anti9.configurations, anti9.degenerate, strict=True):
        f = degeneracy(cfg)
        assert not flag and not f.degenerate and f.stratum is None
        assert f.min_cross > 1e3 * DEGENERACY_TOL and f.planarity > 1e3 * DEGENERACY_TOL


def test_tangent_is_in_the_kernel_and_orthogonal_to_the_orbit(anti9):
    cfg = anti9.configurations[0]
    eq = KaleidocycleEquations(9, "anti", c=0.0)
    x = cfg.hinges.ravel()
    t = fibre_tangent(eq, x, np.random.default_rng(0).normal(size=x.size))
    assert np.linalg.norm(t) > 0.1
    assert np.linalg.norm(eq.jacobian_dense(x) @ t) < 1e-10 * np.linalg.norm(t)
    assert np.linalg.norm(orbit_directions(cfg.hinges).T @ t) < 1e-10 * np.linalg.norm(t)


def test_random_walk_stays_on_the_fibre_and_moves(anti9):
    start = anti9.configurations[0]
    h = 0.05
    w = fibre_random_walk(start, steps=6, step_size=h, seed=3)
    assert w.completed and w.accepted == 6 and len(w.configurations) == 7
    assert max(w.residuals) < RES_BOUND
    for cfg in w.configurations:
        assert abs(cfg.c) < RES_BOUND                  # c is kept fixed
    # each step is a tangent step of length h orthogonal to the orbit, then a Newton
    # correction of order h^2: the O(3)-invariant displacement is h up to O(h^2)
    for a, b, hk in zip(w.configurations, w.configurations[1:], w.step_lengths, strict=False):
        assert abs(a.distance(b) - hk) < 0.2 * hk
    again = fibre_random_walk(start, steps=6, step_size=h, seed=3)
    assert np.array_equal(again.configurations[-1].hinges, w.configurations[-1].hinges)


def test_degenerate_points_are_flagged_or_excluded_and_counted():
    # oriented N = 8, c = 0.3: random starts often land on folded configurations
    # (b_{n+1} = b_{n-1}); they are flagged, or dropped and counted under 'degenerate'
    kept = sample_fibre(8, "oriented", 0.3, samples=3, seed=108)
    for cfg, flag in zip(kept.configurations, kept.degenerate, strict=True):
        assert flag == degeneracy(cfg).degenerate
    dropped = sample_fibre(8, "oriented", 0.3, samples=2, seed=108, degenerate="exclude")
    assert dropped.successes == 2 and not any(dropped.degenerate)
    assert all(not degeneracy(cfg).degenerate for cfg in dropped.configurations)
    assert dropped.starts == dropped.successes + sum(dropped.failures.values())
    # start k is drawn from default_rng([seed, k]) in both runs: the degenerate points among
    # the first starts of `kept` are exactly the ones `dropped` counted (and perhaps more)
    if dropped.starts >= kept.starts and not kept.failures:
        assert dropped.failures.get("degenerate", 0) >= sum(kept.degenerate)


def test_kept_degenerate_points_do_not_count_and_come_last():
    kept = sample_fibre(8, "oriented", 0.3, samples=2, seed=108, degenerate="keep")
    assert kept.generic_points == 2 == sum(not d for d in kept.degenerate)
    flags = kept.degenerate
    assert flags == sorted(flags)                       # generic points first
    for cfg, stratum in zip(kept.configurations, kept.strata, strict=True):
        assert stratum == degeneracy(cfg).stratum


def test_continuation_in_c_reaches_a_fibre_near_the_end_of_the_image():
    # c*_7 = 0.2953885637...: the fibre at c = 0.29 is a thin band next to the extreme circle;
    # random points of M_7 continued in c reach it, each a point of (eq:DH) at c = 0.29
    s = sample_fibre(7, "anti", 0.29, samples=1, seed=0, max_starts=0, continuation_starts=6)
    assert s.success and s.sources == ["continuation"]
    eq = KaleidocycleEquations(7, "anti", c=0.29)
    assert np.max(np.abs(eq.residual(s.configurations[0].hinges.ravel()))) < 1e-11
    # continue_in_c is exact on its own: from a point at c = 0 to c = 0.2 and back
    p = sample_fibre(8, "anti", 0.0, samples=1, seed=1).configurations[0]
    b, res = continue_in_c(p.hinges, "anti", 0.0, 0.2)
    assert res < 1e-11 and abs(Configuration(b, "anti").c - 0.2) < 1e-11
    with pytest.raises(InvalidInputError):
        sample_fibre(8, "anti", 0.0, samples=1, degenerate="drop")


def test_fold_test_of_the_continuation_in_c():
    # successful c's creeping geometrically (ratio 1/4) towards a fold at 0.5
    creep = [0.5 - 0.1 * 0.25 ** k for k in range(5)]
    assert creeps_to_fold(creep, 0.75)                  # c1 far beyond the limit 0.5
    assert not creeps_to_fold(creep[:3], 0.75)          # too few steps to tell
    tail = 0.5 - creep[-1]                              # what the extrapolation still predicts
    assert not creeps_to_fold(creep, 0.5 + 0.5 * FOLD_MARGIN * tail)   # c1 near the limit
    assert creeps_to_fold([-c for c in creep], -0.75)   # the same downwards
    steady = [0.1 * k for k in range(5)]                # steps that do not shrink
    assert not creeps_to_fold(steady, 0.75)
    assert not creeps_to_fold([0.0, 0.1, 0.15, 0.175, 0.1875], 0.75)   # ratio 1/2: not below


def test_continuation_into_an_empty_fibre_fails_for_every_start():
    # c = 0.5 > c*_7 = 0.29538856...: the fibre of M_7^- is empty; every start creeps towards
    # the fold at c*_7 and ends failed (the fold test stops it before its step falls to 1e-5)
    free = KaleidocycleEquations(7, "anti")
    rng = np.random.default_rng(2)
    starts = []
    for _ in range(4):
        r = free.split(project(free, free.join(random_hinges(7, rng))).x)
        starts.append((normalise_rows(r[0]), float(r[1])))
    out = continue_in_c_many(np.array([b for b, _ in starts]), "anti",
                             np.array([c for _, c in starts]), 0.5)
    assert [b is None for b, _ in out] == [True] * 4
    assert all(res == float("inf") for _, res in out)
