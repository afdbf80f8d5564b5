"""Facts about the clearances of links, centre polygon and strip (analysis.collision) and the
contacts along fibres and motions (analysis.contact)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from kaleidospace.analysis.collision import (
    CONTACT_TOL,
    configuration_clearance,
    configuration_clearances,
    link_clearance,
    link_clearances,
    max_hinge_length,
    polygon_self_distance,
    strip_self_distance,
)
from kaleidospace.analysis.contact import fibre_clearance, motion_clearance, path_clearance
from kaleidospace.analysis.links import Linkage, linkage, strip_bands
from kaleidospace.analysis.polytopes import (
    penetration_depth,
    polytope_distance,
    segment_distances,
    signed_clearance,
    tetrahedra_clearances,
)
from kaleidospace.analysis.topology import min_segment_distance
from kaleidospace.homotopy.extreme import extreme_value
from kaleidospace.moduli.configuration import Configuration
from kaleidospace.results import to_jsonable

#: agreement of exact distances computed by different routes (task: 1e-12)
EXACT = 1e-12


@pytest.fixture(scope="module")
def k7() -> Configuration:
    return extreme_value(7, "anti", starts=2, seed=0).configuration


# ------------------------------------------------------------------ convex polytopes
def brute_force_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Distance of conv(a) and conv(b) by enumeration: for every face S of a and T of b, the
    least |x - y| over the affine hulls (least squares), kept when both points are in the
    faces (barycentric coordinates >= 0). Independent of GJK and of the closed forms."""
    def faces(m):
        return [s for r in range(1, m + 1) for s in itertools.combinations(range(m), r)]
    best = np.inf
    for s in faces(len(a)):
        for t in faces(len(b)):
            sa, sb = a[list(s)], b[list(t)]
            e = np.hstack([(sa[1:] - sa[0]).T, -(sb[1:] - sb[0]).T])
            r0 = sa[0] - sb[0]
            z = np.linalg.lstsq(e, -r0, rcond=None)[0] if e.shape[1] else np.zeros(0)
            mu, nu = z[: len(s) - 1], z[len(s) - 1:]
            if 1 - mu.sum() < -1e-13 or mu.min(initial=0) < -1e-13 or 1 - nu.sum() < -1e-13 \
                    or nu.min(initial=0) < -1e-13:
                continue
            best = min(best, float(np.linalg.norm(r0 + e @ z)))
    return best


def random_pairs(count: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(seed)
    return [(rng.normal(size=(4, 3)), rng.normal(size=(4, 3)) + rng.normal(size=3)
             * rng.uniform(0, 3)) for _ in range(count)]


def test_gjk_and_closed_form_distances_equal_the_brute_force_distance():
    pairs = random_pairs(80, seed=11)
    closed = tetrahedra_clearances(np.array([p[0] for p in pairs]),
                                   np.array([p[1] for p in pairs]))
    disjoint = overlapping = 0
    for (a, b), cf in zip(pairs, closed, strict=True):
        ref = brute_force_distance(a, b)
        gjk = polytope_distance(a, b)
        assert abs(gjk.distance - ref) < EXACT
        if ref > EXACT:
            disjoint += 1
            assert abs(cf - ref) < EXACT
            assert gjk.lower_bound <= gjk.distance
            # the closest points are points of the two hulls at that distance
            assert abs(np.linalg.norm(gjk.point_a - gjk.point_b) - ref) < EXACT
        else:
            overlapping += 1
            assert gjk.intersecting
            # overlapping: minus the penetration depth, by both routes
            assert abs(cf + penetration_depth(a, b)[0]) < EXACT
            assert abs(signed_clearance(a, b) - cf) < EXACT
    assert disjoint > 30 and overlapping > 10      # both cases were exercised


def test_penetration_depth_is_the_shortest_separating_translation():
    rng = np.random.default_rng(3)
    checked = 0
    for a, b in random_pairs(60, seed=5):
        if polytope_distance(a, b).distance > 0:
            continue
        depth, axis = penetration_depth(a, b)
        # moving b by depth along the axis makes them touch, a little more separates them
        assert polytope_distance(a, b + depth * axis).distance < EXACT
        assert abs(polytope_distance(a, b + (depth + 1e-3) * axis).distance - 1e-3) < 1e-9
        # no move shorter than the depth separates them, in any direction
        for u in rng.normal(size=(20, 3)):
            u /= np.linalg.norm(u)
            assert polytope_distance(a, b + 0.999 * depth * u).distance == 0.0
        checked += 1
    assert checked > 10


def test_links_built_to_touch_have_clearance_zero(k7):
    lk = linkage(k7)
    a = lk.tetrahedra[0]
    tip = a[0]                                         # a vertex: P_0^+
    mid = 0.5 * (a[0] + a[1])                          # the midpoint of hinge 0
    face = a[[0, 1, 2]]
    nrm = np.cross(face[1] - face[0], face[2] - face[0])
    nrm /= np.linalg.norm(nrm)
    mirrored = a - 2 * np.outer((a - face[0]) @ nrm, nrm)
    touching = {"vertex": 2 * tip - a,                 # point reflection through a vertex
                "hinge edge": 2 * mid - a,             # ... through the midpoint of an edge
                "face": mirrored}                      # reflection in a face plane
    for name, b in touching.items():
        # b is again a link: two segments of length h (its hinges), spanned as a disphenoid
        assert abs(np.linalg.norm(b[0] - b[1]) - lk.hinge_length) < EXACT, name
        pair = Linkage(None, None, np.stack([a, b]), 1.0, lk.hinge_length, "anti")
        for value in (signed_clearance(a, b), tetrahedra_clearances(a, b)[0],
                      link_clearance(pair, pairs=np.array([[0, 1]])).min_clearance):
            assert abs(value) < EXACT, (name, value)
        # pushed apart by 0.01 along a separating direction: clearance 0.01; with a margin
        # (thickness) of 0.004 the clearance is 0.006, and 0.01 would make them collide
        away = b + 0.01 * penetration_depth(a, b)[1] if name == "face" else b + 0.01 * (
            b.mean(axis=0) - a.mean(axis=0)) / np.linalg.norm(b.mean(axis=0) - a.mean(axis=0))
        free = Linkage(None, None, np.stack([a, away]), 1.0, lk.hinge_length, "anti")
        d = polytope_distance(a, away).distance
        assert abs(d - 0.01) < EXACT
        lc = link_clearance(free, thickness=0.004, pairs=np.array([[0, 1]]))
        assert abs(lc.min_clearance - (d - 0.004)) < EXACT and lc.colliding == []
        assert link_clearance(free, thickness=d + 1e-6, pairs=np.array([[0, 1]])).colliding \
            == [(0, 1)]
    # the face-mirrored link touches along the whole face: distance 0 and depth 0
    assert abs(penetration_depth(a, mirrored)[0]) < EXACT


# ------------------------------------------------------------------ segments and polygons
def test_segment_distance_and_centre_polygon_self_distance():
    rng = np.random.default_rng(8)
    p1, q1, p2, q2 = (rng.normal(size=(400, 3)) for _ in range(4))
    d, s, t = segment_distances(p1, q1, p2, q2)
    # the closest points realise the distance, and no sampled pair of points is closer
    pts1 = p1 + s[:, None] * (q1 - p1)
    pts2 = p2 + t[:, None] * (q2 - p2)
    assert np.abs(np.linalg.norm(pts1 - pts2, axis=1) - d).max() < EXACT
    u = np.linspace(0, 1, 41)
    grid = np.linalg.norm((p1[:, None, None] + u[None, :, None, None] * (q1 - p1)[:, None, None])
                          - (p2[:, None, None] + u[None, None, :, None]
                             * (q2 - p2)[:, None, None]), axis=-1)
    assert np.all(grid.reshape(400, -1).min(axis=1) >= d - EXACT)
    for _ in range(5):
        poly = rng.normal(size=(9, 3))
        r = polygon_self_distance(poly)
        # the same number as topology.min_segment_distance, with where it is attained
        assert abs(r.distance - min_segment_distance(poly)) < EXACT
        i, j = r.pair
        assert (j - i) % 9 not in (0, 1, 8)
        assert abs(np.linalg.norm(r.points[0] - r.points[1]) - r.distance) < EXACT


# ------------------------------------------------------------------ one configuration
def test_clearances_of_extreme_configurations(k7):
    r = configuration_clearance(k7)
    assert r.realisable and r.embedded and r.colliding_links == []
    assert r.link_pairs == 7 * 4 // 2
    # a core segment lies in its band, which lies in its link: link <= strip <= centre
    assert r.min_link_clearance <= r.min_strip_distance + EXACT
    assert r.strip_lower_bound <= r.min_strip_distance <= r.min_edge_distance + EXACT
    # links n and n + 2 hold hinges n + 1 and n + 2, whose common perpendicular is the core
    # segment n + 1 of length eps: their clearance is at most eps
    lc = link_clearance(linkage(k7))
    for (i, j), v in lc.values.items():
        if (j - i) % 7 in (2, 5):
            assert v <= 1.0 + EXACT
    # homogeneity: all lengths scale with (eps, h); a margin is subtracted
    r2 = configuration_clearance(k7, eps=2.0, hinge_length=2.0, strip=False)
    assert abs(r2.min_link_clearance - 2 * r.min_link_clearance) < EXACT
    assert abs(r2.min_edge_distance - 2 * r.min_edge_distance) < EXACT
    r3 = configuration_clearance(k7, thickness=0.3, strip=False)
    assert abs(r3.min_link_clearance - (r.min_link_clearance - 0.3)) < EXACT
    assert not configuration_clearance(k7, thickness=0.6, strip=False).realisable
    # for N = 12 the bound eps is attained (measured fact at the default proportions)
    r12 = configuration_clearance(extreme_value(12, "anti", starts=1).configuration,
                                  strip=False)
    assert abs(r12.min_link_clearance - 1.0) < EXACT
    # the result serialises with the fields the CLI shows
    d = to_jsonable(r)
    assert {"min_edge_distance", "closest_pair", "min_link_clearance", "colliding_links",
            "realisable", "embedded"} <= set(d)


def test_max_hinge_length_is_where_the_clearance_vanishes(k7):
    r = max_hinge_length(k7, rtol=1e-12)
    lo, hi = r.bracket
    assert lo < hi and hi - lo <= 1e-12 * hi + 1e-15 and r.hinge_length > 1.0
    at = [configuration_clearance(k7, hinge_length=h, strip=False).min_link_clearance
          for h in (0.5 * lo, lo, hi, 1.5 * hi)]
    # non-increasing in h; realisable (clearance > CONTACT_TOL) below the bracket, not above
    assert at[0] > at[1] > CONTACT_TOL >= at[2] > at[3]
    assert abs(at[1]) < 1e-10 and abs(at[2]) < 1e-10
    # a margin makes the largest hinge shorter
    assert max_hinge_length(k7, thickness=0.1).hinge_length < lo


def test_strip_distance_is_bracketed_by_its_bounds(k7):
    lk = linkage(k7)
    sd = strip_self_distance(lk, grid=10)
    # a dense grid of ruling pairs of the closest bands: its minimum lies in the bracket
    bands = strip_bands(lk)
    n, m = sd.bands
    u = np.linspace(0, 1, 301)
    lo = [bands[k, 0] * (1 - u[:, None]) + bands[k, 3] * u[:, None] for k in (n, m)]
    hi = [bands[k, 1] * (1 - u[:, None]) + bands[k, 2] * u[:, None] for k in (n, m)]
    d, _, _ = segment_distances(lo[0][:, None], hi[0][:, None], lo[1][None], hi[1][None])
    assert sd.lower_bound <= d.min() + EXACT
    assert sd.distance <= d.min() + 1e-9          # the refined value is at least as good


def test_fibre_clearance_counts(k7):
    r = fibre_clearance(8, "anti", 0.0, samples=4, seed=2)
    assert r.points == 4 and r.realisable <= r.embedded <= r.points
    # edge i lies in link i: the links are never farther apart than the centre polygon
    assert all(lc <= ed + EXACT for lc, ed in zip(r.link_clearances, r.edge_distances,
                                                  strict=True))
    assert r.realisable == sum(v > r.tol for v in r.link_clearances)


# ------------------------------------------------------------------ motions
def test_extreme_motion_n7_is_collision_free(k7):
    """N = 7, anti, sine-Gordon over one period, default proportions: measured fact."""
    r = motion_clearance(k7, samples_per_period=40)
    assert r.period == pytest.approx(4.748795469724941, abs=1e-8)
    assert max(v for k, v in r.drift.items() if k != "total_curvature") < 1e-8
    assert r.events == [] and r.collision_free
    # the minimum over the period, refined between samples: positive, below the start's
    assert 0.5 < r.min_link_clearance <= configuration_clearance(k7).min_link_clearance
    assert abs(r.min_link_clearance - 0.51550983104) < 1e-9
    assert r.min_edge_distance > 0.97


# a closed equilateral hexagon in which edges 0 and 3 cross at their midpoints at t = T_STAR;
# crankshaft rotations (about the line through two vertices) keep it closed and equilateral
T_STAR, OMEGA = 0.3712345678, 1.3


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    k = axis / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def _crank(v: np.ndarray, i: int, j: int, k: int, angle: float) -> np.ndarray:
    out = v.copy()
    out[k] = v[i] + _rotation(v[j] - v[i], angle) @ (v[k] - v[i])
    return out


def _hexagon() -> np.ndarray:
    a = 1 / (2 * np.sqrt(2))
    x = np.sqrt(1 - a * a)
    v = np.array([(-a, -a, 0), (a, a, 0), (a + x, 0, 0), (a, -a, 0), (-a, a, 0),
                  (-a - x, 0, 0)])
    return _crank(_crank(v, 1, 3, 2, 0.7), 4, 0, 5, -0.5)   # out of the plane, still crossing


def _hinges(v: np.ndarray) -> Configuration:
    """Hinges whose Darboux curve is the polygon v: b_n is normal to the edges at vertex n,
    with signs making (b_{n+1} x b_n) point along edge n (eqn:Darboux_form)."""
    t = np.roll(v, -1, axis=0) - v
    b = [np.cross(t[-1], t[0])]
    for k in range(len(v) - 1):
        c = np.cross(t[k], t[k + 1])
        b.append(c if np.cross(c, b[k]) @ t[k] > 0 else -c)
    b = np.array(b) / np.linalg.norm(b, axis=1)[:, None]
    return Configuration(b, "oriented" if np.cross(b[0], b[-1]) @ t[-1] > 0 else "anti")


def _path(t: float) -> Configuration:
    return _hinges(_crank(_hexagon(), 5, 1, 0, OMEGA * (t - T_STAR)))


def test_synthetic_self_crossing_is_detected_at_its_time():
    v = _crank(_hexagon(), 5, 1, 0, 0.2)
    cfg = _hinges(v)
    assert np.abs(cfg.curve(1.0)[:-1] - (v - v[0])).max() < EXACT   # the hinges rebuild it
    r = path_clearance(_path, np.linspace(0.0, 0.8, 17), kinds=("centre",))
    assert len(r.events) == 1
    e = r.first_contact
    assert e.kind == "centre" and e.pair == [0, 3] and e.crossing
    assert abs(e.time - T_STAR) < 1e-8
    # the normal speed: edge 0's midpoint moves with half the velocity of vertex 0, which
    # turns about the axis through vertices 5 and 1
    h = _hexagon()
    axis = (h[1] - h[5]) / np.linalg.norm(h[1] - h[5])
    nrm = np.cross(h[1] - h[0], h[4] - h[3])
    expected = OMEGA * np.cross(axis, h[0] - h[5]) / 2 @ (nrm / np.linalg.norm(nrm))
    assert abs(e.normal_speed - expected) < 1e-8 and e.transverse
    # the writhe jumps by +-2 across a crossing, so the twisting number by +-4
    assert e.twisting_consistent == [True, True]
    assert abs(e.twisting_after - e.twisting_before) == 4
    assert r.min_edge_distance < 1e-9 and abs(r.min_edge_time - T_STAR) < 1e-6


def test_synthetic_motion_collides_links_before_its_centre_crosses():
    """Edge i lies in link i, so the links of the two crossing edges meet first (thin links,
    h = 0.05, so that they are free at t = 0)."""
    r = path_clearance(_path, np.linspace(0.0, 0.8, 17), hinge_length=0.05, twisting=False)
    assert [e.kind for e in r.events] == ["links", "centre"]
    first = r.first_contact
    assert first.kind == "links" and first.pair == [0, 3] and first.time < T_STAR
    # at the contact time the pair's clearance vanishes, and it is positive just before
    lk = linkage(_path(first.time), hinge_length=0.05)
    assert abs(tetrahedra_clearances(lk.tetrahedra[0], lk.tetrahedra[3])[0]) < 1e-10
    before = linkage(_path(first.time - 1e-6), hinge_length=0.05)
    assert tetrahedra_clearances(before.tetrahedra[0], before.tetrahedra[3])[0] > 0
    assert first.crossing and first.transverse and first.normal_speed < 0


def test_flow_command_reports_the_clearance_along_the_motion():
    """``flow 7 --clearance K``: the sine-Gordon turning motion of the extreme 7-Kaleidocycle is
    collision-free, its minimum link clearance (sampled, then refined by Brent) 0.5155098310
    (eps = h = 1) as in the table of the collision issue."""
    import json

    from click.testing import CliRunner

    from kaleidospace.cli import cli

    r = CliRunner().invoke(cli, ["flow", "7", "--clearance", "24", "--json"])
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)["clearance"]
    assert d["collision_free"] and d["events"] == []
    assert abs(d["min_link_clearance"] - 0.5155098310) < 1e-8


def test_clearances_of_many_configurations_are_those_of_one_call_each():
    # the link clearances of several configurations computed together (one vectorised
    # closed-form call, each pair with the scale of its own configuration) equal the
    # one-configuration results exactly, field by field
    cfgs = [extreme_value(n, "anti", starts=1, seed=s).configuration
            for n, s in ((7, 0), (9, 1), (12, 2))]
    many = configuration_clearances(cfgs, thickness=0.01, strip=False)
    for cfg, r in zip(cfgs, many, strict=True):
        assert to_jsonable(r) == to_jsonable(configuration_clearance(cfg, thickness=0.01,
                                                                     strip=False))
    links = [linkage(c) for c in cfgs]
    for lk, lc in zip(links, link_clearances(links, 0.01), strict=True):
        one = link_clearance(lk, 0.01)
        assert lc.values == one.values and lc.closest_pair == one.closest_pair
        assert lc.min_clearance == one.min_clearance > 0         # realisable extremes
    assert configuration_clearances([]) == [] and link_clearances([]) == []
