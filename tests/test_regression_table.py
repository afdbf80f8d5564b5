"""Regression values of a small fibre-dimension table (issue 17: the batched sampler).

The rows were computed at commit 3daa05d (main before the batched projections, the batched
continuation in c and the |c| = 1 shortcut of the sampler) by
``fibre_dimension_table(range(6, 9), c_grid=5, workers=1)`` with its defaults (seed 0, 6 random
and 6 continuation starts, 2 samples per row). The faster sampler must give the same table:
the same rows (grid values and the rows at +-c*_N +- 1e-3), the same verdict on every fibre
(nonempty or not) and the same three local dimensions (modulo O(3)) with the same cell status.
These are properties of the fibres (e.g. generic fibre dimension N - 6, the extreme circles of
dimension 1, empty fibres beyond +-c*_N), not of the algorithm.
"""

from __future__ import annotations

import pytest

from kaleidospace.analysis.tables import fibre_dimension_table

#: (N, orientation, c, nonempty, zariski, complex, real, cell status) from commit 3daa05d
STORED_ROWS = [
    (6, 'anti', -1.0, False, None, None, None, 'empty (no point found)'),
    (6, 'anti', -0.5, False, None, None, None, 'empty (no point found)'),
    (6, 'anti', -0.000999999999999994, False, None, None, None, 'empty (no point found)'),
    (6, 'anti', 0.0, True, 1, 1, 1, 'computed'),
    (6, 'anti', 6.158389154616007e-18, True, 1, 1, 1, 'computed'),
    (6, 'anti', 0.001000000000000006, False, None, None, None, 'empty (no point found)'),
    (6, 'anti', 0.5, False, None, None, None, 'empty (no point found)'),
    (6, 'anti', 1.0, False, None, None, None, 'empty (no point found)'),
    (6, 'oriented', -1.0, True, None, None, None, 'only degenerate points'),
    (6, 'oriented', -0.5, True, None, None, None, 'only degenerate points'),
    (6, 'oriented', 0.0, True, None, None, None, 'only degenerate points'),
    (6, 'oriented', 0.5, True, None, None, None, 'only degenerate points'),
    (6, 'oriented', 1.0, True, None, None, None, 'only degenerate points'),
    (7, 'anti', -1.0, True, None, None, None, 'only degenerate points'),
    (7, 'anti', -0.5, True, 1, 1, 1, 'computed'),
    (7, 'anti', 0.0, True, 1, 1, 1, 'computed'),
    (7, 'anti', 0.29438856376221795, True, 1, 1, 1, 'computed'),
    (7, 'anti', 0.29538856376221795, True, 2, 1, 1, 'computed'),
    (7, 'anti', 0.29638856376221795, False, None, None, None, 'empty (no point found)'),
    (7, 'anti', 0.5, False, None, None, None, 'empty (no point found)'),
    (7, 'anti', 1.0, False, None, None, None, 'empty (no point found)'),
    (7, 'oriented', -1.0, False, None, None, None, 'empty (no point found)'),
    (7, 'oriented', -0.5, False, None, None, None, 'empty (no point found)'),
    (7, 'oriented', -0.296388563762218, False, None, None, None, 'empty (no point found)'),
    (7, 'oriented', -0.295388563762218, True, 2, 1, 1, 'computed'),
    (7, 'oriented', -0.294388563762218, True, 1, 1, 1, 'computed'),
    (7, 'oriented', 0.0, True, 1, 1, 1, 'computed'),
    (7, 'oriented', 0.5, True, 1, 1, 1, 'computed'),
    (7, 'oriented', 1.0, True, None, None, None, 'only degenerate points'),
    (8, 'anti', -1.0, False, None, None, None, 'empty (no point found)'),
    (8, 'anti', -0.5, False, None, None, None, 'empty (no point found)'),
    (8, 'anti', -0.470958925940065, False, None, None, None, 'empty (no point found)'),
    (8, 'anti', -0.469958925940065, True, 3, 2, 1, 'computed'),
    (8, 'anti', -0.468958925940065, True, 2, 2, 2, 'computed'),
    (8, 'anti', 0.0, True, None, None, None, 'only degenerate points'),
    (8, 'anti', 0.468958925940065, True, 2, 2, 2, 'computed'),
    (8, 'anti', 0.469958925940065, True, 3, 2, 1, 'computed'),
    (8, 'anti', 0.470958925940065, False, None, None, None, 'empty (no point found)'),
    (8, 'anti', 0.5, False, None, None, None, 'empty (no point found)'),
    (8, 'anti', 1.0, False, None, None, None, 'empty (no point found)'),
    (8, 'oriented', -1.0, True, None, None, None, 'only degenerate points'),
    (8, 'oriented', -0.5, True, 2, 2, 2, 'computed'),
    (8, 'oriented', 0.0, True, 2, 2, 2, 'computed'),
    (8, 'oriented', 0.5, True, 2, 2, 2, 'computed'),
    (8, 'oriented', 1.0, True, None, None, None, 'only degenerate points'),
]


@pytest.fixture(scope="module")
def table():
    return fibre_dimension_table(range(6, 9), c_grid=5, workers=1, progress=False)


def test_small_table_reproduces_the_stored_rows(table):
    got = [(r.n, r.orientation, r.c, r.nonempty, r.zariski, r.complex, r.real,
            r.zariski_status.value) for r in table.rows]
    assert len(got) == len(STORED_ROWS)
    for g, s in zip(got, STORED_ROWS, strict=True):
        assert g[:2] == s[:2] and abs(g[2] - s[2]) <= 1e-12, (g, s)   # c*_N to 1e-12
        assert g[3:] == s[3:], (g, s)
    statuses = {(r.zariski_status, r.complex_status, r.real_status) for r in table.rows}
    assert all(len(set(s)) == 1 for s in statuses)       # the three cells agree per row


def test_small_table_generic_fibres_have_dimension_n_minus_6(table):
    # M_6^- is the Bricard curve, all of it in c = 0 (the one fibre is the curve, dimension 1)
    for r in table.rows:
        if (r.zariski_status.value == "computed" and abs(r.c) < 0.6 and "c_star" not in r.label
                and (r.n, r.orientation) != (6, "anti")):
            assert (r.zariski, r.complex, r.real) == (r.n - 6,) * 3, r
