r"""Exact distances of convex polytopes and of segments: the geometric kernels of
:mod:`kaleidospace.analysis.collision`.

* :func:`polytope_distance`: the Euclidean distance of the convex hulls of two point sets by
  the GJK algorithm (Gilbert, Johnson & Keerthi, *IEEE J. Robotics Automation* 4 (1988) 193)
  on the Minkowski difference. Its distance sub-problem (the point of least norm of a simplex
  of at most 4 points) is solved over the faces of the simplex that contain the newest point,
  in closed form (ratios of lengths, signed areas, signed volumes). It stops when the duality
  gap :math:`|v|^2 - v\cdot w` is below ``GJK_RTOL`` :math:`|v|^2`: the distance returned
  exceeds the true one by at most ``GJK_RTOL`` times itself (plus round-off), and
  ``lower_bound`` bounds it from below.
* :func:`penetration_depth`: by the separating-axis theorem, the depth (length of the
  shortest translation that separates two overlapping convex polytopes) is
  :math:`\min_n \text{overlap}(n)` over the face normals of both and the cross products of
  their edges, a set containing every facet normal of the Minkowski difference (exact, no
  iteration). :func:`signed_clearance` is the distance, or minus the depth: continuous, and
  negative exactly when the polytopes overlap.
* :func:`tetrahedra_clearances`: the same signed clearance for many pairs of tetrahedra at
  once, in closed form (separating axes for overlap and depth; the least vertex-triangle and
  edge-edge distance otherwise), vectorised; it agrees with GJK/SAT to round-off.
* :func:`segment_distances`, :func:`pair_geometry`: closed-form segment-segment distances
  (Ericson, *Real-Time Collision Detection*, 2005, sec. 5.1.9), vectorised, with the signed
  distance along the common normal.

Examples
--------
>>> import numpy as np
>>> a = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
>>> round(polytope_distance(a, a + [2.0, 0, 0]).distance, 12)          # faces 1 apart
1.0
>>> # shifted by 0.5 along x they overlap; the shortest move that separates them is
>>> # 0.5 / sqrt(3), along the normal of the slanted face: the penetration depth
>>> round(signed_clearance(a, a + [0.5, 0, 0]), 12), round(-0.5 / 3 ** 0.5, 12)
(-0.288675134595, -0.288675134595)
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError

__all__ = [
    "GJK_RTOL", "PolytopeDistance", "polytope_distance", "penetration_depth",
    "signed_clearance", "clearance_scale", "tetrahedra_clearances", "segment_distances",
    "pair_geometry",
    "closed_polygon",
]

#: GJK stops when |v|^2 - v.w <= GJK_RTOL |v|^2 (relative error bound of the distance)
GJK_RTOL = 1e-14


# ------------------------------------------------------------------------ convex polytopes
def _points(p: object, name: str) -> np.ndarray:
    a = np.asarray(p, dtype=float)
    if a.ndim != 2 or a.shape[1] != 3 or a.shape[0] < 1:
        raise InvalidInputError(f"{name} must be an (M, 3) array of points, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{name} has non-finite entries")
    return a


# Small dense vector algebra on tuples of floats: the sub-problems of GJK have at most four
# points in R^3, where numpy's per-call overhead dominates.
def _sub(a: tuple, b: tuple) -> tuple:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _dot(a: tuple, b: tuple) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a: tuple, b: tuple) -> tuple:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _det3(a: tuple, b: tuple, c: tuple) -> float:
    return _dot(a, _cross(b, c))


def _barycentric_min_norm(w: list) -> list | None:
    """Barycentric coordinates of the point of least norm on the affine hull of the k <= 4
    points w (closed forms: ratios of lengths, signed areas or signed volumes), None when they
    are affinely dependent (then a smaller face holds the answer)."""
    k = len(w)
    if k == 1:
        return [1.0]
    scale = max(max(abs(x) for x in p) for p in w) or 1.0
    if k == 2:
        e = _sub(w[1], w[0])
        ee = _dot(e, e)
        if ee <= 1e-30 * scale * scale:
            return None
        t = -_dot(w[0], e) / ee
        return [1.0 - t, t]
    if k == 3:
        nrm = _cross(_sub(w[1], w[0]), _sub(w[2], w[0]))
        nn = _dot(nrm, nrm)
        if nn <= 1e-30 * scale**4:
            return None
        # lambda_i = signed area of the triangle with the origin in place of w_i / total area
        return [_dot(_cross(w[1], w[2]), nrm) / nn, _dot(_cross(w[2], w[0]), nrm) / nn,
                _dot(_cross(w[0], w[1]), nrm) / nn]
    vol = _det3(_sub(w[1], w[0]), _sub(w[2], w[0]), _sub(w[3], w[0]))
    if abs(vol) <= 1e-30 * scale**3:
        return None
    # lambda_i = signed volume of the tetrahedron with the origin in place of w_i / total volume
    return [_vol0(w, i) / vol for i in range(4)]


def _vol0(w: list, i: int) -> float:
    """det(w'_1 - w'_0, w'_2 - w'_0, w'_3 - w'_0) with w'_i = 0."""
    q = [p if k != i else (0.0, 0.0, 0.0) for k, p in enumerate(w)]
    return _det3(_sub(q[1], q[0]), _sub(q[2], q[0]), _sub(q[3], q[0]))


#: the non-empty subsets of a simplex of k points that contain its last point, largest first
_SUBSETS = {k: [s + (k - 1,) for r in range(k - 1, -1, -1)
                for s in itertools.combinations(range(k - 1), r)] for k in range(1, 5)}


def _closest_on_simplex(w: list) -> tuple[tuple, tuple[int, ...], list]:
    """(v, support, lam): the point v of least norm of conv(w) (w: k <= 4 points, the last one
    new), the indices of the smallest face containing it and its barycentric coordinates.

    Only faces containing the new point are searched: GJK adds a point only when it lowers
    the distance, so the closest point of the enlarged simplex needs it."""
    k = len(w)
    best = None
    for sub in _SUBSETS[k]:
        pts = [w[i] for i in sub]
        lam = _barycentric_min_norm(pts)
        if lam is None or min(lam) < 0.0:
            continue
        v = (sum(x * p[0] for x, p in zip(lam, pts, strict=True)),
             sum(x * p[1] for x, p in zip(lam, pts, strict=True)),
             sum(x * p[2] for x, p in zip(lam, pts, strict=True)))
        vv = _dot(v, v)
        if best is None or vv < best[0]:
            best = (vv, sub, lam, v)
    if best is None:  # unreachable: the new vertex alone is a feasible face
        raise RuntimeError("no feasible face of the simplex")
    _, sub, lam, v = best
    keep = [(i, x) for i, x in zip(sub, lam, strict=True) if x > 0.0] or [(sub[-1], 1.0)]
    total = sum(x for _, x in keep)
    return v, tuple(i for i, _ in keep), [x / total for _, x in keep]


@dataclass(frozen=True)
class PolytopeDistance:
    """Distance of two convex polytopes (GJK).

    ``distance`` (0 when they touch or overlap, ``intersecting``), the closest points
    ``point_a``, ``point_b`` (equal, a common point, when they meet), ``lower_bound`` (the
    support-plane bound v.w / |v| at termination: the true distance lies in [lower_bound,
    distance]), ``iterations``.
    """

    distance: float
    point_a: np.ndarray
    point_b: np.ndarray
    intersecting: bool
    lower_bound: float
    iterations: int
    method: str = "GJK (Gilbert-Johnson-Keerthi 1988), exhaustive simplex faces"


def polytope_distance(a: object, b: object, max_iter: int = 100) -> PolytopeDistance:
    r"""Euclidean distance between the convex hulls of the points ``a`` (M, 3) and ``b`` (K, 3).

    GJK on the Minkowski difference :math:`A - B`: the point v of least norm of a simplex of
    support points is moved towards the origin until the support point w in the direction
    :math:`-v` adds less than ``GJK_RTOL`` :math:`|v|^2` (or repeats); then
    :math:`v\cdot w/|v| \le d \le |v|`. The hulls meet (distance 0) when the simplex contains
    the origin.

    Examples
    --------
    >>> import numpy as np
    >>> tri = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> r = polytope_distance(tri, [[0.2, 0.2, 3.0]])
    >>> round(r.distance, 12), r.point_a.round(12).tolist()
    (3.0, [0.2, 0.2, 0.0])
    """
    pa, pb = _points(a, "a"), _points(b, "b")
    la, lb = [tuple(p) for p in pa.tolist()], [tuple(p) for p in pb.tolist()]
    scale = max(1.0, float(np.abs(pa).max()), float(np.abs(pb).max()))
    tiny = (1e-15 * scale) ** 2
    support = [(0, 0)]
    w = [_sub(la[0], lb[0])]
    v, lam = w[0], [1.0]
    lower = 0.0
    it = 0
    intersecting = False
    for it in range(1, max_iter + 1):  # noqa: B007
        vv = _dot(v, v)
        if vv <= tiny:
            intersecting = True
            break
        i = min(range(len(la)), key=lambda k: _dot(la[k], v))
        j = max(range(len(lb)), key=lambda k: _dot(lb[k], v))
        wn = _sub(la[i], lb[j])
        vw = _dot(v, wn)
        lower = max(lower, vw / vv**0.5)
        if (i, j) in support or vv - vw <= GJK_RTOL * vv:
            break
        support.append((i, j))
        w.append(wn)
        v, keep, lam = _closest_on_simplex(w)
        support = [support[k] for k in keep]
        w = [w[k] for k in keep]
        if len(support) == 4:
            intersecting = True
            break
    lam_a = np.asarray(lam)
    point_a = lam_a @ pa[[s[0] for s in support]]
    point_b = lam_a @ pb[[s[1] for s in support]]
    if intersecting:
        return PolytopeDistance(0.0, point_a, point_b, True, 0.0, it)
    dist = float(_dot(v, v) ** 0.5)
    return PolytopeDistance(dist, point_a, point_b, False, float(min(max(lower, 0.0), dist)),
                            it)


def _faces_and_edges(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Candidate face normals and edge directions of conv(p): all triples and pairs for up to 8
    points (a superset of the faces and edges, which is all the separating-axis test needs),
    else those of the qhull triangulation of the hull."""
    m = p.shape[0]
    if m <= 8:
        tri = np.array(list(itertools.combinations(range(m), 3)), dtype=int).reshape(-1, 3)
        pairs = np.array(list(itertools.combinations(range(m), 2)), dtype=int).reshape(-1, 2)
    else:
        from scipy.spatial import ConvexHull

        tri = ConvexHull(p).simplices
        pairs = np.unique(np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]],
                                                  tri[:, [0, 2]]]), axis=1), axis=0)
    normals = (np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])
               if len(tri) else np.zeros((0, 3)))
    edges = p[pairs[:, 1]] - p[pairs[:, 0]] if len(pairs) else np.zeros((0, 3))
    return normals, edges


def penetration_depth(a: object, b: object) -> tuple[float, np.ndarray]:
    r"""Penetration depth of two convex polytopes and the direction of the separating move.

    The depth is :math:`\min_n \min(\max_A n - \min_B n,\ \max_B n - \min_A n)` over the unit
    face normals of both polytopes and the unit cross products of their edge directions (the
    separating-axis theorem; the set contains every facet normal of :math:`A - B`, which makes
    the minimum the exact distance of the origin to the boundary of :math:`A - B` when they
    overlap). Translating ``b`` by ``depth * axis`` makes the two touch. A value <= 0 means the
    polytopes do not overlap (then it is minus a lower bound of their distance; use
    :func:`polytope_distance` for distances).
    """
    pa, pb = _points(a, "a"), _points(b, "b")
    na, ea = _faces_and_edges(pa)
    nb, eb = _faces_and_edges(pb)
    cross = np.cross(ea[:, None, :], eb[None, :, :]).reshape(-1, 3)
    axes = np.vstack([na, nb, cross])
    norms = np.linalg.norm(axes, axis=1)
    scale = max(1.0, float(np.abs(pa).max()), float(np.abs(pb).max())) ** 2
    axes = axes[norms > 1e-12 * scale] / norms[norms > 1e-12 * scale][:, None]
    if axes.shape[0] == 0:
        raise InvalidInputError("penetration_depth: the polytopes span no direction")
    qa, qb = pa @ axes.T, pb @ axes.T
    push = qa.max(axis=0) - qb.min(axis=0)   # move b by +push along the axis
    pull = qb.max(axis=0) - qa.min(axis=0)   # move b by -pull along the axis
    k1, k2 = int(np.argmin(push)), int(np.argmin(pull))
    if push[k1] <= pull[k2]:
        return float(push[k1]), axes[k1]
    return float(pull[k2]), -axes[k2]


def signed_clearance(a: object, b: object) -> float:
    """Distance of two convex polytopes when disjoint, minus their penetration depth when they
    overlap (0 when they touch): continuous in the vertices, negative exactly on collisions."""
    d = polytope_distance(a, b)
    if not d.intersecting and d.distance > 0.0:
        return d.distance
    return -max(penetration_depth(a, b)[0], 0.0)


# ------------------------------------------------------------------------ segments

def _vcross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """np.cross for (..., 3) arrays, broadcast, without its axis bookkeeping."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _vdot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (a * b).sum(axis=-1)


def segment_distances(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distances between segments [p1, q1] and [p2, q2] (arrays (..., 3)), and the parameters
    s, t in [0, 1] of the closest points p1 + s (q1 - p1), p2 + t (q2 - p2) (Ericson 2005,
    sec. 5.1.9; degenerate and parallel segments included).

    Examples
    --------
    >>> import numpy as np
    >>> d, s, t = segment_distances(np.array([0., 0, 0]), np.array([2., 0, 0]),
    ...                             np.array([1., -1, 1]), np.array([1., 1, 1]))
    >>> float(d), float(s), float(t)
    (1.0, 0.5, 0.5)
    """
    p1, q1, p2, q2 = (np.asarray(x, dtype=float) for x in (p1, q1, p2, q2))
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a = _vdot(d1, d1)
    e = _vdot(d2, d2)
    f = _vdot(d2, r)
    c = _vdot(d1, r)
    b = _vdot(d1, d2)
    den = a * e - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(den > 1e-14 * a * e, np.clip((b * f - c * e) / den, 0.0, 1.0), 0.0)
        t = np.where(e > 0, (b * s + f) / e, 0.0)
        s_lo = np.where(a > 0, np.clip(-c / a, 0.0, 1.0), 0.0)
        s_hi = np.where(a > 0, np.clip((b - c) / a, 0.0, 1.0), 0.0)
    s = np.where(t < 0, s_lo, np.where(t > 1, s_hi, s))
    t = np.clip(t, 0.0, 1.0)
    diff = p1 + s[..., None] * d1 - p2 - t[..., None] * d2
    return np.linalg.norm(diff, axis=-1), s, t


def _point_segment_distances(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    e = b - a
    ee = _vdot(e, e)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(ee > 0, _vdot(p - a, e) / ee, 0.0)
    t = np.clip(t, 0.0, 1.0)
    return np.linalg.norm(p - a - t[..., None] * e, axis=-1)


def _point_triangle_distances(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray
                              ) -> np.ndarray:
    """Distances of points p to triangles (a, b, c) (arrays (..., 3)): the distance to the plane
    when the projection falls inside the triangle, else to the nearest edge."""
    nrm = _vcross(b - a, c - a)
    nn = _vdot(nrm, nrm)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = _vdot(_vcross(b - p, c - p), nrm) / nn
        v = _vdot(_vcross(c - p, a - p), nrm) / nn
        plane = np.abs(_vdot(p - a, nrm)) / np.sqrt(nn)
    inside = (nn > 0) & (u >= 0) & (v >= 0) & (u + v <= 1)
    edge = np.minimum(np.minimum(_point_segment_distances(p, a, b),
                                 _point_segment_distances(p, b, c)),
                      _point_segment_distances(p, c, a))
    return np.where(inside, plane, edge)


_TRIPLES = np.array(list(itertools.combinations(range(4), 3)))
_PAIRS = np.array(list(itertools.combinations(range(4), 2)))


def clearance_scale(a: np.ndarray, b: np.ndarray) -> float:
    """max(1, max |vertex coordinate| of ``a`` and ``b``)^2: the scale of the axis-length test
    of :func:`tetrahedra_clearances` for the pairs of tetrahedra (a, b)."""
    return max(1.0, float(np.abs(a).max()), float(np.abs(b).max())) ** 2


def tetrahedra_clearances(a: object, b: object, scale: np.ndarray | None = None) -> np.ndarray:
    """Signed clearances of pairs of tetrahedra, vectorised: ``a``, ``b`` of shape (P, 4, 3).

    The same quantity as :func:`signed_clearance` (distance when disjoint, minus the
    penetration depth when overlapping), computed in closed form for all pairs at once: the
    separating-axis test on the 4 + 4 face normals and 36 edge cross products decides overlap
    and gives the depth; the distance of disjoint tetrahedra is the least of the
    vertex-triangle (2 x 16) and edge-edge (36) distances, among which a closest pair always
    is (one closest point can be taken at a vertex, or both on edges). A separating axis
    counts when its length exceeds 1e-12 ``scale``; default ``scale``
    :func:`clearance_scale` of the call, or one value per pair (P,) (e.g. the scale of the call each
    pair would have had on its own, when the pairs of several linkages are computed together).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> tetrahedra_clearances(t[None], t[None] + [[[2.0, 0, 0]]]).round(12).tolist()
    [1.0]
    """
    ta, tb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if ta.ndim == 2:
        ta, tb = ta[None], tb[None]
    if ta.shape != tb.shape or ta.shape[1:] != (4, 3):
        raise InvalidInputError(f"tetrahedra must be two (P, 4, 3) arrays, got {ta.shape} and "
                                f"{tb.shape}")
    # separating axes: face normals of both and cross products of edges (P, 44, 3)
    fa = _vcross(ta[:, _TRIPLES[:, 1]] - ta[:, _TRIPLES[:, 0]],
                  ta[:, _TRIPLES[:, 2]] - ta[:, _TRIPLES[:, 0]])
    fb = _vcross(tb[:, _TRIPLES[:, 1]] - tb[:, _TRIPLES[:, 0]],
                  tb[:, _TRIPLES[:, 2]] - tb[:, _TRIPLES[:, 0]])
    ea = ta[:, _PAIRS[:, 1]] - ta[:, _PAIRS[:, 0]]
    eb = tb[:, _PAIRS[:, 1]] - tb[:, _PAIRS[:, 0]]
    cr = _vcross(ea[:, :, None, :], eb[:, None, :, :]).reshape(len(ta), -1, 3)
    axes = np.concatenate([fa, fb, cr], axis=1)
    norms = np.linalg.norm(axes, axis=2)
    if scale is None:
        scale = clearance_scale(ta, tb)
    else:
        scale = np.asarray(scale, dtype=float).reshape(len(ta), 1)
    good = norms > 1e-12 * scale
    axes = axes / np.where(good, norms, 1.0)[..., None]
    qa = np.einsum("pvi,pki->pvk", ta, axes)
    qb = np.einsum("pvi,pki->pvk", tb, axes)
    overlap = np.minimum(qa.max(axis=1) - qb.min(axis=1), qb.max(axis=1) - qa.min(axis=1))
    depth = np.where(good, overlap, np.inf).min(axis=1)
    # distances of the features
    tri_a = ta[:, _TRIPLES]                                    # (P, 4, 3, 3)
    tri_b = tb[:, _TRIPLES]
    vb_fa = _point_triangle_distances(tb[:, :, None, :], tri_a[:, None, :, 0],
                                      tri_a[:, None, :, 1], tri_a[:, None, :, 2])
    va_fb = _point_triangle_distances(ta[:, :, None, :], tri_b[:, None, :, 0],
                                      tri_b[:, None, :, 1], tri_b[:, None, :, 2])
    ee, _, _ = segment_distances(ta[:, _PAIRS[:, 0]][:, :, None], ta[:, _PAIRS[:, 1]][:, :, None],
                                 tb[:, _PAIRS[:, 0]][:, None, :], tb[:, _PAIRS[:, 1]][:, None, :])
    dist = np.minimum(np.minimum(vb_fa.reshape(len(ta), -1).min(axis=1),
                                 va_fb.reshape(len(ta), -1).min(axis=1)),
                      ee.reshape(len(ta), -1).min(axis=1))
    return np.where(depth > 0, -depth, dist)


def pair_geometry(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    r"""(distance, s, t, signed, interior) of segment pairs (arrays (..., 3)); ``signed`` is
    :math:`(P - Q)\cdot \widehat{d_1 \times d_2}` (nan for parallel segments)."""
    d, s, t = segment_distances(p1, q1, p2, q2)
    d1, d2 = q1 - p1, q2 - p2
    nrm = _vcross(d1, d2)
    ln = np.linalg.norm(nrm, axis=-1)
    diff = p1 + s[..., None] * d1 - p2 - t[..., None] * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        signed = np.where(ln > 1e-14, np.einsum("...i,...i->...", diff, nrm) / ln, np.nan)
    interior = (s > 0) & (s < 1) & (t > 0) & (t < 1)
    return d, s, t, signed, interior


def closed_polygon(p: object, name: str = "points") -> np.ndarray:
    """Vertices (M, 3), M >= 3, finite, of a closed polygon; a repeated last vertex
    (p_M = p_0) is dropped. The one check of polygon input of the analysis layer."""
    a = np.asarray(p, dtype=float)
    if a.ndim != 2 or a.shape[1] != 3 or a.shape[0] < 3:
        raise InvalidInputError(f"{name} must be an (M, 3) array of polygon vertices, M >= 3; "
                                f"got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{name} has non-finite entries")
    if a.shape[0] > 3 and np.allclose(a[-1], a[0], atol=1e-12):
        a = a[:-1]
    return a
