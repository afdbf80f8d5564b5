r"""Collisions of a Kaleidocycle built as a solid: exact clearances of its links, of its centre
polygon and of its strip (physical realisability, issue 16).

**What is measured.** For a configuration b with the links of
:mod:`kaleidospace.analysis.links` (segment length ``eps``, hinge length ``hinge_length``,
default ``HINGE_RATIO * eps``):

* the **link clearance** of two non-adjacent links i, j (:math:`j \ne i, i \pm 1 \bmod N`;
  neighbours share a hinge edge and always touch): their distance when they are disjoint, minus
  their penetration depth when they overlap, minus the clearance margin ``thickness`` (the gap
  a physical model needs: links closer than ``thickness`` collide). It is a continuous function
  of the configuration, positive when the pair is free and negative when it collides, so that
  contacts along a motion are roots (:mod:`kaleidospace.analysis.contact`);
* the **self-distance of the centre polygon** :math:`\gamma` (eqn:Darboux_form): the smallest
  distance between two non-adjacent edges :math:`[\gamma_i, \gamma_{i+1}]`,
  :math:`[\gamma_j, \gamma_{j+1}]`, with the closest pair and its closest points. The twisting
  number is defined only while it is positive (sec:topology);
* the **self-distance of the strip** :math:`(\gamma, b)` of width w (default h): the smallest
  distance between two non-adjacent bands (:func:`~kaleidospace.analysis.links.strip_bands`).

A band lies in its link (for w <= h) and the core segment in its band, so a centre-polygon
contact implies a strip contact, which implies a link contact: the links are the binding
constraint, and a configuration is called **realisable** when every non-adjacent pair of links
has clearance > ``tol``.

**Methods.** The distances of convex polytopes and segments come from
:mod:`kaleidospace.analysis.polytopes` (GJK, separating axes, closed forms). Links: the
closed-form signed clearance of tetrahedra, vectorised over the pairs, after a bounding-sphere
broad phase (a pair whose spheres are farther apart than the least centroid distance is not
computed exactly: its clearance is larger than the minimum). Centre polygon: closed-form
segment distances over all non-adjacent pairs. Strip: its bands are ruled surfaces, whose
distance is the minimum over the two ruling parameters of the distance of two rulings, bounded
below on a grid by the Lipschitz constant of that function and refined locally
(:func:`strip_self_distance`).

Examples
--------
>>> import numpy as np
>>> sq = np.array([[0., 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
>>> r = polygon_self_distance(sq)      # the two opposite sides of a unit square
>>> r.distance, r.pair
(1.0, (0, 2))
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize

from ..errors import InvalidInputError
from ..moduli.configuration import Configuration
from ..results import DETAIL, Result, Status
from .links import Linkage, default_hinge_length, linkage, strip_bands
from .polytopes import (
    clearance_scale,
    closed_polygon,
    pair_geometry,
    segment_distances,
    tetrahedra_clearances,
)

__all__ = [
    "CONTACT_TOL", "non_adjacent_pairs", "SelfDistance", "polygon_self_distance",
    "LinkClearance", "link_clearance", "link_clearances", "pair_clearance", "link_collisions",
    "StripDistance", "strip_self_distance", "ClearanceResult", "configuration_clearance",
    "configuration_clearances", "HingeLengthResult", "max_hinge_length",
]

#: a clearance at most this counts as a contact (realisable means clearance > CONTACT_TOL)
CONTACT_TOL = 1e-12
#: default number of ruling parameters per band on the strip's grid
STRIP_GRID = 12


# ------------------------------------------------------------------------ polygons
def non_adjacent_pairs(n: int) -> np.ndarray:
    """Index pairs (i, j), i < j, of a cycle of n elements with j - i not in {0, 1, n - 1}:
    the pairs of edges (or links, or bands) that share no vertex (hinge), shape (P, 2)."""
    i, j = np.triu_indices(int(n), k=2)
    keep = (j - i) != n - 1
    return np.stack([i[keep], j[keep]], axis=1)


@dataclass(frozen=True)
class SelfDistance:
    r"""Smallest distance between two non-adjacent edges of a closed polygon.

    ``pair`` = (i, j): the edges :math:`[p_i, p_{i+1}]`, :math:`[p_j, p_{j+1}]`; ``params`` =
    (s, t) and ``points``: the closest points :math:`p_i + s(p_{i+1} - p_i)`, ...; ``signed``:
    :math:`(P - Q)\cdot \widehat{d_i \times d_j}` (equal to +-distance when both closest points
    are interior: it changes sign when edge i passes through edge j); ``interior``: both closest
    points interior. ``distance`` is ``inf`` (pair None) for a polygon with fewer than 4 edges.
    """

    distance: float
    pair: tuple[int, int] | None
    params: tuple[float, float] | None
    points: np.ndarray | None
    signed: float | None
    interior: bool | None
    method: str = "closed-form segment-segment distances (Ericson 2005, 5.1.9)"


def polygon_self_distance(points: object) -> SelfDistance:
    """Smallest distance between non-adjacent edges of the closed polygon ``points`` (M, 3) (a
    repeated last vertex is dropped), with the closest pair of edges and points.

    The one home of the self-distance of the centre polygon
    (:func:`kaleidospace.analysis.topology.min_segment_distance` returns its ``distance``).

    Examples
    --------
    >>> import numpy as np
    >>> sq = np.array([[0., 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    >>> r = polygon_self_distance(sq)
    >>> r.distance, r.pair
    (1.0, (0, 2))
    """
    a = closed_polygon(points)
    m = a.shape[0]
    pairs = non_adjacent_pairs(m)
    if pairs.size == 0:
        return SelfDistance(float("inf"), None, None, None, None, None)
    nxt = np.roll(a, -1, axis=0)
    i, j = pairs[:, 0], pairs[:, 1]
    d, s, t, signed, interior = pair_geometry(a[i], nxt[i], a[j], nxt[j])
    k = int(np.argmin(d))
    pts = np.stack([a[i[k]] + s[k] * (nxt[i[k]] - a[i[k]]),
                    a[j[k]] + t[k] * (nxt[j[k]] - a[j[k]])])
    return SelfDistance(float(d[k]), (int(i[k]), int(j[k])), (float(s[k]), float(t[k])), pts,
                        float(signed[k]), bool(interior[k]))


# ------------------------------------------------------------------------ links
def _check_thickness(thickness: float) -> float:
    if not (np.isfinite(thickness) and thickness >= 0):
        raise InvalidInputError(f"thickness must be a number >= 0, got {thickness!r}")
    return float(thickness)


@dataclass(frozen=True)
class LinkClearance:
    """Clearances of the non-adjacent pairs of links of one linkage.

    ``min_clearance`` (distance - thickness, or -(penetration depth) - thickness) at
    ``closest_pair``; ``colliding`` lists the pairs with clearance <= ``tol`` (in contact or
    overlapping); ``values`` maps every pair computed exactly to its clearance (every other
    pair has clearance > ``min_clearance`` and > ``tol`` by the bounding-sphere test);
    ``evaluated`` counts them out of ``pairs``.
    """

    min_clearance: float
    closest_pair: tuple[int, int] | None
    colliding: list[tuple[int, int]]
    values: dict
    evaluated: int
    pairs: int
    thickness: float
    tol: float


def link_clearance(link: Linkage, thickness: float = 0.0, tol: float = CONTACT_TOL,
                   pairs: np.ndarray | None = None) -> LinkClearance:
    """Clearances of the non-adjacent links of ``link`` (see the module docstring).

    Broad phase: the clearance of a pair is at least :math:`|c_i - c_j| - r_i - r_j` - thickness
    and at most :math:`|c_i - c_j|` - thickness (c the centroids, r the radii of the bounding
    spheres about them); the pairs whose lower bound exceeds the least upper bound and ``tol``
    can be neither the minimum nor a contact and are not computed. The others are computed in
    closed form by :func:`tetrahedra_clearances`. The one-linkage form of
    :func:`link_clearances`.
    """
    return link_clearances([link], thickness, tol, pairs)[0]


def link_clearances(links: Sequence[Linkage], thickness: float = 0.0, tol: float = CONTACT_TOL,
                    pairs: np.ndarray | None = None) -> list[LinkClearance]:
    """:func:`link_clearance` of every linkage of ``links`` (e.g. the samples of a motion): the
    broad phase per linkage, then the selected pairs of all of them in one vectorised
    :func:`tetrahedra_clearances` call, each pair with the scale of its own linkage's call
    (the values are those of one :func:`link_clearance` per linkage)."""
    thickness = _check_thickness(thickness)
    chosen, tets = [], []
    for link in links:
        t = np.asarray(link.tetrahedra, dtype=float)
        n = t.shape[0]
        pr = (non_adjacent_pairs(n) if pairs is None
              else np.asarray(pairs, dtype=int).reshape(-1, 2))
        if pr.size == 0:
            chosen.append((pr, None))
            continue
        centre = t.mean(axis=1)
        radius = np.linalg.norm(t - centre[:, None, :], axis=2).max(axis=1)
        ub = np.linalg.norm(centre[pr[:, 0]] - centre[pr[:, 1]], axis=1) - thickness
        lb = ub - radius[pr[:, 0]] - radius[pr[:, 1]]
        sel = pr[lb <= max(float(ub.min()), tol)]
        ta, tb = t[sel[:, 0]], t[sel[:, 1]]
        chosen.append((pr, sel))
        tets.append((ta, tb, np.full(len(sel), clearance_scale(ta, tb))))
    vals_all = (tetrahedra_clearances(np.concatenate([a for a, _, _ in tets]),
                                      np.concatenate([b for _, b, _ in tets]),
                                      np.concatenate([s for _, _, s in tets])) - thickness
                if tets else np.zeros(0))
    out, start = [], 0
    for pr, sel in chosen:
        if sel is None:
            out.append(LinkClearance(float("inf"), None, [], {}, 0, 0, thickness, tol))
            continue
        vals = vals_all[start:start + len(sel)]
        start += len(sel)
        k = int(np.argmin(vals))
        values = {(int(i), int(j)): float(v) for (i, j), v in zip(sel, vals, strict=True)}
        colliding = sorted(p for p, c in values.items() if c <= tol)
        out.append(LinkClearance(float(vals[k]), (int(sel[k, 0]), int(sel[k, 1])), colliding,
                                 values, len(values), int(pr.shape[0]), thickness, tol))
    return out


def pair_clearance(link: Linkage, i: int, j: int, thickness: float = 0.0) -> float:
    """Clearance of links i and j of ``link`` (the function :func:`link_clearance` evaluates)."""
    t = np.asarray(link.tetrahedra, dtype=float)
    return float(tetrahedra_clearances(t[[i]], t[[j]])[0]) - float(thickness)


def link_collisions(link: Linkage, tol: float = 1e-9) -> list[tuple[int, int]]:
    """Pairs (i, j), i < j, of links whose interiors overlap by more than ``tol``
    (penetration depth, :func:`penetration_depth`), adjacent pairs included.

    Neighbouring links share a hinge edge and touch along it (depth 0); they count as
    overlapping only if they penetrate by more than ``tol``. Only ``link.tetrahedra`` is used.
    """
    t = np.asarray(link.tetrahedra, dtype=float)
    i, j = np.triu_indices(t.shape[0], k=1)
    if i.size == 0:
        return []
    clearance = tetrahedra_clearances(t[i], t[j])
    return [(int(a), int(b)) for a, b, c in zip(i, j, clearance, strict=True) if -c > tol]


# ------------------------------------------------------------------------ strip
@dataclass(frozen=True)
class StripDistance:
    """Smallest distance between two non-adjacent bands of the strip.

    ``distance``: the distance of two points of the strip found by local refinement from the
    best grid point (an upper bound of the true self-distance, and equal to it unless the
    global minimum lies in another grid cell); ``lower_bound``: a proven lower bound (grid
    minimum minus the Lipschitz bound of the grid spacing); ``bands`` (n, m), ``params`` (u, u')
    of the two rulings, ``width``, ``grid``.
    """

    distance: float
    lower_bound: float
    bands: tuple[int, int] | None
    params: tuple[float, float] | None
    width: float
    grid: int
    method: str = ("min over ruling pairs of segment distances: grid + Lipschitz lower bound, "
                   "Powell refinement")


def _rulings(bands: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """End points lo(u), hi(u) of the rulings of the bands at parameters u, (N, len(u), 3)."""
    uu = np.asarray(u, dtype=float)[None, :, None]
    lo = bands[:, None, 0] * (1 - uu) + bands[:, None, 3] * uu
    hi = bands[:, None, 1] * (1 - uu) + bands[:, None, 2] * uu
    return lo, hi


def strip_self_distance(link: Linkage, width: float | None = None, grid: int = STRIP_GRID,
                        refine: int = 2) -> StripDistance:
    r"""Self-distance of the strip :math:`(\gamma, b)` of width ``width`` (default: the hinge
    length) over non-adjacent bands.

    Every point of band n lies on a ruling :math:`r_n(u) = [lo_n(u), hi_n(u)]`, so the distance
    of bands n, m is :math:`\min_{u, u'} D(u, u')`, D the distance of the rulings
    :math:`r_n(u)`, :math:`r_m(u')`. D is Lipschitz with constant :math:`L_n + L_m`,
    :math:`L_n = \max(|lo_{n+1} - lo_n|, |hi_{n+1} - hi_n|)` (a ruling's points move at most
    that fast), so its minimum on a ``grid`` x ``grid`` grid of spacing :math:`\Delta` exceeds
    the true one by at most :math:`(L_n + L_m)\Delta/2` (``lower_bound``); the ``refine``
    pairs with the smallest grid minima are refined by a bounded Powell search.
    """
    if int(grid) < 2:
        raise InvalidInputError(f"grid must be >= 2, got {grid!r}")
    bands = strip_bands(link, width)
    w = link.hinge_length if width is None else float(width)
    n = bands.shape[0]
    pr = non_adjacent_pairs(n)
    if pr.size == 0:
        return StripDistance(float("inf"), float("inf"), None, None, w, int(grid))
    u = np.linspace(0.0, 1.0, int(grid))
    lo, hi = _rulings(bands, u)
    i, j = pr[:, 0], pr[:, 1]
    d, _, _ = segment_distances(lo[i][:, :, None], hi[i][:, :, None],
                                lo[j][:, None, :], hi[j][:, None, :])
    flat = d.reshape(len(pr), -1)
    gmin = flat.min(axis=1)
    lip = np.maximum(np.linalg.norm(bands[:, 3] - bands[:, 0], axis=1),
                     np.linalg.norm(bands[:, 2] - bands[:, 1], axis=1))
    spacing = 1.0 / (int(grid) - 1)
    lower = float(np.min(gmin - (lip[i] + lip[j]) * spacing / 2))
    best = (float("inf"), None, None)
    for k in np.argsort(gmin)[: max(1, int(refine))]:
        bi, bj = int(i[k]), int(j[k])
        a0, b0 = np.unravel_index(int(np.argmin(flat[k])), (len(u), len(u)))

        def dist(x: np.ndarray, bi: int = bi, bj: int = bj) -> float:
            lo1, hi1 = _rulings(bands[[bi]], [x[0]])
            lo2, hi2 = _rulings(bands[[bj]], [x[1]])
            return float(segment_distances(lo1[0, 0], hi1[0, 0], lo2[0, 0], hi2[0, 0])[0])

        x0 = np.array([u[a0], u[b0]])
        res = minimize(dist, x0, method="Powell", bounds=[(0, 1), (0, 1)],
                       options={"xtol": 1e-10, "ftol": 1e-14})
        cand = [(float(gmin[k]), x0), (float(res.fun), np.clip(res.x, 0, 1))]
        val, x = min(cand, key=lambda c: c[0])
        if val < best[0]:
            best = (val, (bi, bj), (float(x[0]), float(x[1])))
    return StripDistance(best[0], min(lower, best[0]), best[1], best[2], w, int(grid))


# ------------------------------------------------------------------------ one configuration
@dataclass(kw_only=True)
class ClearanceResult(Result):
    r"""Physical realisability of one configuration (module docstring).

    Centre polygon: ``min_edge_distance`` between non-adjacent edges, attained by the edges
    ``closest_pair`` = [i, j] (edge i is :math:`[\gamma_i, \gamma_{i+1}]`, inside link i).
    Links: ``min_link_clearance`` (distance - thickness; negative: penetration) of the pair
    ``closest_links``; ``colliding_links``: the pairs with clearance <= ``tol``. Strip (when
    computed): ``min_strip_distance``, its proven ``strip_lower_bound``, ``closest_bands``.
    ``realisable``: every non-adjacent pair of links has clearance > ``tol``; ``embedded``: the
    centre polygon does not meet itself (so the twisting number is defined).
    """

    n: int
    orientation: str
    c: float
    eps: float
    hinge_length: float
    thickness: float
    min_edge_distance: float
    closest_pair: list[int] | None
    min_link_clearance: float
    closest_links: list[int] | None
    colliding_links: list[list[int]]
    link_pairs_evaluated: int
    link_pairs: int
    min_strip_distance: float | None = None
    strip_lower_bound: float | None = None
    closest_bands: list[int] | None = None
    strip_width: float | None = None
    tol: float = CONTACT_TOL
    closest_points: np.ndarray | None = field(default=None, metadata=DETAIL)

    derived = ("embedded", "realisable")

    @property
    def embedded(self) -> bool:
        """The centre polygon does not meet itself (distance > ``tol``)."""
        return self.min_edge_distance > self.tol

    @property
    def realisable(self) -> bool:
        """No two non-adjacent links are closer than ``thickness`` (clearance > ``tol``)."""
        return self.min_link_clearance > self.tol


def _configuration(cfg: object) -> Configuration:
    if not isinstance(cfg, Configuration):
        raise InvalidInputError(f"expected a Configuration, got {type(cfg).__name__}")
    return cfg


def configuration_clearance(cfg: Configuration, *, eps: float = 1.0,
                            hinge_length: float | None = None, thickness: float = 0.0,
                            strip: bool = True, strip_width: float | None = None,
                            strip_grid: int = STRIP_GRID, tol: float = CONTACT_TOL
                            ) -> ClearanceResult:
    """Clearances of the centre polygon, the links and (``strip=True``) the strip of ``cfg``.

    Parameters
    ----------
    cfg : Configuration
    eps : float
        Segment length (> 0).
    hinge_length : float, optional
        Hinge length h (default ``HINGE_RATIO * eps``, :mod:`kaleidospace.analysis.links`).
    thickness : float
        Clearance margin >= 0: non-adjacent links closer than this collide.
    strip, strip_width, strip_grid
        Compute the strip's self-distance (width default h) on this grid.
    tol : float
        Clearances at most ``tol`` count as contacts.

    Examples
    --------
    >>> from kaleidospace.homotopy.extreme import extreme_value
    >>> cfg = extreme_value(7, "anti", starts=2).configuration
    >>> r = configuration_clearance(cfg)
    >>> r.realisable, r.embedded, r.colliding_links
    (True, True, [])
    """
    return configuration_clearances([cfg], eps=eps, hinge_length=hinge_length,
                                    thickness=thickness, strip=strip, strip_width=strip_width,
                                    strip_grid=strip_grid, tol=tol)[0]


def configuration_clearances(cfgs: Sequence[Configuration], *, eps: float = 1.0,
                             hinge_length: float | None = None, thickness: float = 0.0,
                             strip: bool = True, strip_width: float | None = None,
                             strip_grid: int = STRIP_GRID, tol: float = CONTACT_TOL
                             ) -> list[ClearanceResult]:
    """:func:`configuration_clearance` of every configuration of ``cfgs`` (e.g. the samples of
    a motion), the link clearances of all of them computed together
    (:func:`link_clearances`); the results are those of one call per configuration."""
    cfgs = [_configuration(c) for c in cfgs]
    h = default_hinge_length(eps, hinge_length)
    thickness = _check_thickness(thickness)
    links = [linkage(cfg, eps, h) for cfg in cfgs]
    clearances = link_clearances(links, thickness, tol)
    return [_clearance_result(cfg, link, lc, eps, h, thickness, strip, strip_width, strip_grid,
                              tol) for cfg, link, lc in zip(cfgs, links, clearances, strict=True)]


def _clearance_result(cfg: Configuration, link: Linkage, lc: LinkClearance, eps: float,
                      h: float, thickness: float, strip: bool, strip_width: float | None,
                      strip_grid: int, tol: float) -> ClearanceResult:
    centre = polygon_self_distance(link.gamma[:-1])
    sd = strip_self_distance(link, strip_width, strip_grid) if strip else None
    msg = (f"{len(lc.colliding)} pair(s) of links in contact or overlapping"
           if lc.colliding else "no two non-adjacent links meet")
    if not centre.distance > tol:
        msg += f"; the centre polygon meets itself (edges {list(centre.pair)})"
    return ClearanceResult(
        n=cfg.n, orientation=cfg.orientation, c=float(np.mean(cfg.dot_products)),
        eps=float(eps), hinge_length=h, thickness=thickness,
        min_edge_distance=centre.distance,
        closest_pair=list(centre.pair) if centre.pair is not None else None,
        min_link_clearance=lc.min_clearance,
        closest_links=list(lc.closest_pair) if lc.closest_pair is not None else None,
        colliding_links=[list(p) for p in lc.colliding], link_pairs_evaluated=lc.evaluated,
        link_pairs=lc.pairs,
        min_strip_distance=None if sd is None else sd.distance,
        strip_lower_bound=None if sd is None else sd.lower_bound,
        closest_bands=None if sd is None or sd.bands is None else list(sd.bands),
        strip_width=None if sd is None else sd.width, tol=tol,
        closest_points=centre.points, status=Status.SUCCESS, message=msg,
        method="links: closed-form tetrahedra clearances (separating axes, vertex-face and "
               "edge-edge distances; bounding-sphere broad phase); "
               "centre: closed-form segment distances; strip: ruling grid + Lipschitz bound")


@dataclass(kw_only=True)
class HingeLengthResult(Result):
    """The largest hinge length at which a configuration is realisable.

    ``hinge_length``: the supremum h* of the hinge lengths h (segment length ``eps``, margin
    ``thickness``) at which every non-adjacent pair of links has clearance > ``tol``, within
    ``bracket`` = [lo, hi] (realisable at lo, not at hi; ``hi`` is None when it is realisable
    up to ``h_limit``); 0 when not even thin links are free (the centre polygon meets itself,
    or ``thickness`` exceeds its self-distance).
    """

    n: int
    orientation: str
    eps: float
    thickness: float
    hinge_length: float
    bracket: list[float | None]
    h_limit: float
    iterations: int
    tol: float = CONTACT_TOL


def max_hinge_length(cfg: Configuration, *, eps: float = 1.0, thickness: float = 0.0,
                     h_limit: float | None = None, rtol: float = 1e-10,
                     tol: float = CONTACT_TOL) -> HingeLengthResult:
    """The largest hinge length at which ``cfg`` is realisable, by bisection.

    The link of hinge length h' < h lies inside the link of length h (its vertices lie on the
    hinge edges of the larger one), so the clearance is non-increasing in h and the realisable
    hinge lengths form an interval (0, h*); as h -> 0 the links shrink to the core segments and
    the clearance tends to the centre polygon's self-distance minus ``thickness``. Bisection
    on [0, ``h_limit``] (default 4 eps) to the relative width ``rtol``.

    Examples
    --------
    >>> from kaleidospace.homotopy.extreme import extreme_value
    >>> r = max_hinge_length(extreme_value(7, "anti", starts=2).configuration)
    >>> r.hinge_length > 1.0          # the default proportions (h = eps) have room to spare
    True
    """
    cfg = _configuration(cfg)
    thickness = _check_thickness(thickness)
    h_limit = 4.0 * default_hinge_length(eps) if h_limit is None else float(h_limit)
    default_hinge_length(eps, h_limit)

    def free(h: float) -> bool:
        return configuration_clearance(cfg, eps=eps, hinge_length=h, thickness=thickness,
                                       strip=False, tol=tol).realisable

    base = dict(n=cfg.n, orientation=cfg.orientation, eps=float(eps), thickness=thickness,
                h_limit=h_limit, tol=tol, method="bisection on the hinge length (the "
                "clearance is non-increasing in h); configuration_clearance at each step")
    if free(h_limit):
        return HingeLengthResult(hinge_length=h_limit, bracket=[h_limit, None], iterations=1,
                                 status=Status.PARTIAL, message=f"realisable up to the limit "
                                 f"h = {h_limit:g}: h* is larger", **base)
    centre = polygon_self_distance(cfg.curve(eps)[:-1]).distance
    if not centre - thickness > tol:
        return HingeLengthResult(hinge_length=0.0, bracket=[0.0, 0.0], iterations=1,
                                 status=Status.SUCCESS, message="not realisable for any hinge "
                                 "length: the centre polygon is closer to itself than the "
                                 "margin", **base)
    lo, hi, it = 0.0, h_limit, 1
    while hi - lo > rtol * hi and it < 200:
        mid = 0.5 * (lo + hi)
        if mid <= 0.0 or mid == lo or mid == hi:
            break
        if free(mid):
            lo = mid
        else:
            hi = mid
        it += 1
    return HingeLengthResult(hinge_length=lo, bracket=[lo, hi], iterations=it,
                             status=Status.SUCCESS, message=f"realisable for hinge lengths "
                             f"below {hi:.10g} (eps = {eps:g}, thickness {thickness:g})", **base)
