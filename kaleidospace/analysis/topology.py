r"""Topological invariants of a Kaleidocycle strip (section sec:topology).

A configuration :math:`b` gives the strip :math:`(\gamma, b)`: the centre polygon
:math:`\gamma_0, \dots, \gamma_{N-1}` of the Darboux form (eqn:Darboux_form) and the hinge
:math:`b_n` attached to the vertex :math:`\gamma_n` (both ends of the segment
:math:`\gamma_{n-1}\gamma_n \propto b_n \times b_{n-1}` are perpendicular to it). This module
computes

* the **linking number** of two closed polygons, exactly per pair of segments (the Gauss linking
  integral over two straight segments is the signed solid angle of a spherical quadrilateral,
  Banchoff 1976; Klenin & Langowski 2000), summed and rounded only at the end;
* the **writhe** of a closed polygon (Klenin & Langowski, Biopolymers 54 (2000) 307, eq. 13);
* the **total twist** :math:`Tw = \sum_n \nu_n / 2\pi` (paper, after eq. total-twist);
* the **twisting number** :math:`Tt` by two independent routes: as a linking number of the centre
  polygon with its push-off :math:`\gamma + \epsilon b`, and by the Calugareanu-White identity
  :math:`Tt = 2(Tw + Wr)` (eq. total-twist);
* the signed area :math:`A` enclosed by the tangent indicatrix :math:`T_n` (Gauss map), and the
  Gauss-Bonnet relation :math:`Wr = A / 2\pi \bmod 1/2`.

**Sign conventions (read this).** The standard ("right-handed") linking number and writhe are
the Gauss integral :math:`\frac{1}{4\pi}\oint\oint \frac{(x - y)\cdot(dx \times dy)}{|x - y|^3}`;
a right-handed Hopf link has :math:`Lk = +1`. The paper measures the torsion angle
:math:`\nu \in [0, \pi)` "in the left-hand screw manner" (dfn:hinged-network): along the segment
:math:`T_{n-1} \propto b_n \times b_{n-1}` the hinge turns from :math:`b_{n-1}` to :math:`b_n` by
the angle :math:`-\nu_n` in the right-handed sense. With :math:`Tw = +\sum\nu/2\pi`, the identity
:math:`Tt = 2(Tw + Wr)` is therefore the Calugareanu-White identity of the **mirror image**:
it holds with :math:`Wr = -Wr_{\rm std}` and :math:`Tt = -Lk_{\rm std}`. Every result here
reports both: the main fields are in the paper's left-handed convention
(``convention = 'left-handed'``), the ``*_right_handed`` fields in the standard one, where
:math:`Tt_{\rm std} = 2(Wr_{\rm std} - \sum\nu/2\pi)`.

**O(3).** A reflection or rotation Q of the hinges moves the Darboux curve by
:math:`\det(Q)\,Q \in SO(3)` (because :math:`Qb_n \times Qb_{n-1} = \det(Q)\,Q(b_n \times
b_{n-1})`), so Lk, Wr and Tt are functions on :math:`\mathcal M_N`, reflections included.

**Gauss-Bonnet.** With A the area to the left of the tangent indicatrix
(:func:`tangent_indicatrix_area`) we find :math:`Wr_{\rm std} - A/2\pi \in \mathbb Z` on
Kaleidocycles (Fuller's relation, stronger than the paper's "mod 1/2"); :func:`gauss_bonnet`
reports both defects.

**Doubling.** The paper defines :math:`Tt` as the linking number of "twice the centre curve" with
the boundary :math:`\bar\gamma + \epsilon \bar b`, both run for :math:`0 \le n < 2N` (for an
anti-oriented :math:`b` the push-off closes only after two turns). Taken literally, the linking
number of the doubled centre with the doubled boundary is :math:`2\,Tt`; we report
``linking_number_doubled`` = Lk(2 gamma, boundary of 2N vertices) and
``twisting_number_linking`` = Lk(gamma, boundary of 2N vertices) = half of it, which is the
number of half twists and the value that equals :math:`2(Tw + Wr)`.

Examples
--------
>>> import numpy as np
>>> t = np.linspace(0, 2 * np.pi, 60, endpoint=False)
>>> a = np.stack([np.cos(t), np.sin(t), 0 * t], axis=1)
>>> b = np.stack([1 + np.cos(t), 0 * t, np.sin(t)], axis=1)
>>> round(abs(linking_number(a, b).value))
1
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import asdict, dataclass

import numpy as np

from ..errors import InvalidInputError
from ..moduli.configuration import Configuration
from .frames import tangents as frame_tangents

__all__ = [
    "LinkingResult", "TwistingNumberResult", "GaussBonnetResult",
    "linking_number", "writhe", "segment_pair_solid_angles", "total_twist", "torsion_angles",
    "tangents", "tangent_indicatrix_area", "min_segment_distance", "twisting_number",
    "gauss_bonnet",
    "LEFT_HANDED", "RIGHT_HANDED", "INTEGER_TOL", "ExtremeTwistingRow", "ExtremeTwistingResult",
    "extreme_twisting_numbers", "TwistingCensus", "twisting_number_census",
]

LEFT_HANDED = "left-handed"
RIGHT_HANDED = "right-handed"
#: an unrounded linking number within this of an integer counts as integral
INTEGER_TOL = 1e-6
#: the centre polygon meets itself when two non-adjacent segments are closer than this
SELF_INTERSECTION_TOL = 1e-9
#: default push-off distance, relative to the segment length 1 of the Darboux curve
DEFAULT_PUSH_OFF = 1e-3


# ---------------------------------------------------------------------------------- helpers
def _closed_polygon(p: object, name: str) -> np.ndarray:
    """Vertices (M, 3), M >= 3, finite; a repeated last vertex (p_M = p_0) is dropped."""
    a = np.asarray(p, dtype=float)
    if a.ndim != 2 or a.shape[1] != 3 or a.shape[0] < 3:
        raise InvalidInputError(f"{name} must be an (M, 3) array of polygon vertices, M >= 3; "
                                f"got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{name} has non-finite entries")
    if a.shape[0] > 3 and np.allclose(a[-1], a[0], atol=1e-12):
        a = a[:-1]
    return a


def _triangle_solid_angle(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Signed solid angle of the spherical triangle (a, b, c) seen from the origin
    (Van Oosterom & Strackee 1983), vectorised over the leading axes."""
    la, lb, lc = (np.linalg.norm(v, axis=-1) for v in (a, b, c))
    num = np.einsum("...i,...i->...", a, np.cross(b, c))
    den = (la * lb * lc + np.einsum("...i,...i->...", a, b) * lc
           + np.einsum("...i,...i->...", a, c) * lb + np.einsum("...i,...i->...", b, c) * la)
    return 2.0 * np.arctan2(num, den)


def segment_pair_solid_angles(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    r"""Gauss integral of every pair of segments, times :math:`4\pi`, shape (M, K).

    For segments :math:`[p_i, p_{i+1}]` and :math:`[q_j, q_{j+1}]` (cyclic) the double integral
    :math:`\int\int (x - y)\cdot(dx \times dy)/|x - y|^3` is exactly the signed solid angle of the
    spherical quadrilateral spanned by :math:`q_j - p_i, q_{j+1} - p_i, q_{j+1} - p_{i+1},
    q_j - p_{i+1}` (Banchoff 1976), here split into two Van Oosterom-Strackee triangles, with
    the sign fixed so that a right-handed Hopf link sums to :math:`+4\pi`.
    """
    p1, p2 = p[:, None, :], np.roll(p, -1, axis=0)[:, None, :]
    q1, q2 = q[None, :, :], np.roll(q, -1, axis=0)[None, :, :]
    r13, r14, r23, r24 = q1 - p1, q2 - p1, q1 - p2, q2 - p2
    return -(_triangle_solid_angle(r13, r14, r24) + _triangle_solid_angle(r13, r24, r23))


@dataclass(frozen=True)
class LinkingResult:
    """A linking number (or writhe) of closed polygons.

    ``value`` is the unrounded sum of the exact per-segment-pair contributions, ``integer`` its
    nearest integer, ``defect = |value - integer|`` (rounding only at the end), ``convention``
    the handedness of the sign ('right-handed' = the standard Gauss integral).
    """

    value: float
    integer: int
    defect: float
    n_segments: tuple[int, int]
    convention: str = RIGHT_HANDED
    method: str = "exact segment-pair solid angles (Banchoff 1976)"

    def to_dict(self) -> dict:
        return asdict(self)


def linking_number(p: object, q: object) -> LinkingResult:
    r"""Linking number of two disjoint closed polygons (standard right-handed sign).

    Parameters
    ----------
    p, q : array_like (M, 3), (K, 3)
        Vertices of the closed polygons (the closing segment p_{M-1} -> p_0 is implied; a
        repeated last vertex is dropped).

    Returns
    -------
    LinkingResult
        :math:`Lk = \frac{1}{4\pi}\sum_{i,j}\Omega_{ij}` with :math:`\Omega_{ij}` the exact
        Gauss integral of a pair of segments (:func:`segment_pair_solid_angles`).

    Raises
    ------
    InvalidInputError
        If the polygons are malformed or meet (some vertex of one lies on the other).
    """
    a = _closed_polygon(p, "p")
    b = _closed_polygon(q, "q")
    om = segment_pair_solid_angles(a, b)
    if not np.all(np.isfinite(om)):
        raise InvalidInputError("the polygons intersect: the linking number is undefined")
    value = float(om.sum() / (4.0 * np.pi))
    k = int(np.rint(value))
    return LinkingResult(value, k, abs(value - k), (a.shape[0], b.shape[0]))


def _kl_omega(p: np.ndarray) -> np.ndarray:
    """Klenin-Langowski Omega_ij (eq. 13 and the preceding formulas) for all segment pairs of
    one closed polygon; zero on the diagonal and for adjacent segments."""
    m = p.shape[0]
    p1, p2 = p[:, None, :], np.roll(p, -1, axis=0)[:, None, :]
    p3, p4 = p[None, :, :], np.roll(p, -1, axis=0)[None, :, :]
    r13, r14, r23, r24 = p3 - p1, p4 - p1, p3 - p2, p4 - p2
    i, j = np.meshgrid(np.arange(m), np.arange(m), indexing="ij")
    mask = (i != j) & ((i + 1) % m != j) & ((j + 1) % m != i)

    def unit(v: np.ndarray) -> np.ndarray:
        nv = np.linalg.norm(v, axis=-1, keepdims=True)
        return np.divide(v, nv, out=np.zeros_like(v), where=nv > 0)

    n1 = unit(np.cross(r13, r14))
    n2 = unit(np.cross(r14, r24))
    n3 = unit(np.cross(r24, r23))
    n4 = unit(np.cross(r23, r13))

    def asin_dot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        # arcsin<u, v> for unit u, v, evaluated as atan2 to keep full accuracy near +-1
        return np.arctan2(np.einsum("...i,...i->...", u, v),
                          np.linalg.norm(np.cross(u, v), axis=-1))

    omega_star = asin_dot(n1, n2) + asin_dot(n2, n3) + asin_dot(n3, n4) + asin_dot(n4, n1)
    r34 = p4 - p3
    r12 = p2 - p1
    sgn = np.sign(np.einsum("...i,...i->...", np.cross(r34, r12), r13))
    return np.where(mask, omega_star * sgn, 0.0)


def writhe(p: object) -> float:
    r"""Writhe of a closed polygon, Klenin & Langowski (2000), eq. (13).

    :math:`Wr = 2 \sum_{i<j} \Omega_{ij} / 4\pi`, with :math:`\Omega_{ij}` the signed solid angle
    of segment pair (i, j) from the four arcsine terms of KL (adjacent pairs contribute 0).
    Standard right-handed sign (a right-handed trefoil has Wr > 0).
    """
    a = _closed_polygon(p, "p")
    return float(_kl_omega(a).sum() / (4.0 * np.pi))


def min_segment_distance(p: object) -> float:
    """Smallest distance between two non-adjacent segments of a closed polygon (exact
    segment-segment distance, Ericson, *Real-Time Collision Detection*, 2005, 5.1.9); 0 when the
    polygon meets itself. The push-off of :func:`twisting_number` must stay well below it."""
    a = _closed_polygon(p, "p")
    m = a.shape[0]
    i, j = np.triu_indices(m, k=2)
    keep = (j - i) % m != m - 1
    i, j = i[keep], j[keep]
    if i.size == 0:
        return float("inf")
    p1, q1 = a[i], np.roll(a, -1, axis=0)[i]
    p2, q2 = a[j], np.roll(a, -1, axis=0)[j]
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    aa = np.einsum("ij,ij->i", d1, d1)
    ee = np.einsum("ij,ij->i", d2, d2)
    ff = np.einsum("ij,ij->i", d2, r)
    cc = np.einsum("ij,ij->i", d1, r)
    bb = np.einsum("ij,ij->i", d1, d2)
    den = aa * ee - bb * bb
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(den > 1e-14 * aa * ee, np.clip((bb * ff - cc * ee) / den, 0, 1), 0.0)
        t = (bb * s + ff) / ee
        s = np.where(t < 0, np.clip(-cc / aa, 0, 1), np.where(t > 1, np.clip((bb - cc) / aa,
                                                                                0, 1), s))
    t = np.clip(t, 0, 1)
    diff = p1 + s[:, None] * d1 - p2 - t[:, None] * d2
    return float(np.min(np.linalg.norm(diff, axis=1)))


# -------------------------------------------------------------------------- the strip
def _config(cfg: object) -> Configuration:
    if not isinstance(cfg, Configuration):
        raise InvalidInputError(f"expected a Configuration, got {type(cfg).__name__}")
    return cfg


def torsion_angles(cfg: Configuration) -> np.ndarray:
    r""":math:`\nu_n = \arccos\langle b_{n-1}, b_n\rangle \in [0, \pi]` (def:angle), n = 1..N,
    with :math:`b_N = s b_0`."""
    cfg = _config(cfg)
    return np.arccos(np.clip(np.roll(cfg.dot_products, 1), -1.0, 1.0))


def total_twist(cfg: Configuration) -> float:
    r"""Total twist :math:`Tw = \frac{1}{2\pi}\sum_{n=0}^{N-1}\nu_n` (paper, after
    eq. total-twist), in the paper's left-hand screw convention (so Tw >= 0)."""
    return float(torsion_angles(cfg).sum() / (2.0 * np.pi))


def tangents(cfg: Configuration) -> np.ndarray:
    r"""Unit tangents :math:`T_n \propto b_{n+1} \times b_n` of the Darboux curve, n = 0..N-1
    (eqn:Darboux_form; :math:`T_n = \gamma_{n+1} - \gamma_n` at speed 1)."""
    cfg = _config(cfg)
    return frame_tangents(cfg.hinges, cfg.sign)


@dataclass(frozen=True)
class TwistingNumberResult:
    """Twisting number of a strip by two routes, with all the pieces.

    Main fields in ``convention`` (the paper's left-handed one); the right-handed (standard)
    values are in the ``*_right_handed`` fields. ``agreement`` = |Tt_linking - Tt_CW|.
    """

    n: int
    orientation: str
    twisting_number: int
    twisting_number_linking: float
    twisting_number_calugareanu: float
    linking_number_doubled: float
    writhe: float
    twist: float
    writhe_right_handed: float
    twisting_number_right_handed: float
    agreement: float
    integer_defect: float
    push_off: float
    min_segment_distance: float
    residual: float
    convention: str = LEFT_HANDED
    convention_note: str = (
        "paper convention: nu in [0, pi) measured as a left-hand screw (dfn:hinged-network), "
        "Tw = +sum(nu)/2pi; Lk and Wr are minus the standard right-handed Gauss integrals, so "
        "Tt = 2(Tw + Wr) holds; right-handed: Tt_rh = -Tt = 2(Wr_rh - sum(nu)/2pi). "
        "twisting_number_linking = Lk(gamma, gamma + eps b over 2N vertices) = "
        "linking_number_doubled / 2"
    )
    method: str = "exact segment-pair linking (Banchoff) and Klenin-Langowski eq. 13 writhe"

    @property
    def embedded(self) -> bool:
        """The centre polygon does not meet itself (distance > :data:`SELF_INTERSECTION_TOL`)."""
        return self.min_segment_distance > SELF_INTERSECTION_TOL

    @property
    def consistent(self) -> bool:
        """Embedded, and both routes agree and are integers to :data:`INTEGER_TOL`."""
        return (self.embedded and self.agreement < INTEGER_TOL
                and self.integer_defect < INTEGER_TOL)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["consistent"] = self.consistent
        d["embedded"] = self.embedded
        return d


def twisting_number(cfg: Configuration, push_off: float = DEFAULT_PUSH_OFF) -> TwistingNumberResult:
    r"""Twisting number :math:`Tt` of the strip :math:`(\gamma^{b,1}, b)` (sec:topology).

    Route 1 (definition): the linking number of the centre polygon with the boundary polygon
    :math:`\gamma_n + \epsilon b_n`, n = 0..2N-1, :math:`b_{n+N} = s b_n` (the centre taken twice
    around gives twice this number, ``linking_number_doubled``). Route 2 (eq. total-twist):
    :math:`Tt = 2(Tw + Wr)` with Wr of the centre polygon (Klenin-Langowski eq. 13) and
    :math:`Tw = \sum\nu/2\pi`. See the module docstring for the sign convention.

    Parameters
    ----------
    cfg : Configuration
        Any configuration with a closed Darboux curve (a Kaleidocycle).
    push_off : float
        :math:`\epsilon`; reduced to a tenth of the smallest distance between non-adjacent
        segments (:func:`min_segment_distance`) when that is smaller. When the centre polygon
        meets itself (``embedded`` False) the strip is singular and Tt is undefined; the
        numbers are still returned but ``consistent`` is False.
    """
    cfg = _config(cfg)
    if not (push_off > 0 and np.isfinite(push_off)):
        raise InvalidInputError(f"push_off must be a positive number, got {push_off!r}")
    g = cfg.curve(1.0)[:-1]
    b = cfg.hinges
    dmin = min_segment_distance(g)
    if dmin > SELF_INTERSECTION_TOL:
        # the ribbon of width eps is embedded once eps is small against dmin
        push_off = min(push_off, 0.1 * dmin)
    centre2 = np.vstack([g, g])
    boundary2 = centre2 + push_off * np.vstack([b, cfg.sign * b])
    lk_once = linking_number(g, boundary2).value
    lk_doubled = linking_number(centre2, boundary2).value
    wr_rh = writhe(g)
    tw = total_twist(cfg)
    tt_link = -lk_once
    tt_cw = 2.0 * (tw - wr_rh)
    k = int(np.rint(tt_link))
    return TwistingNumberResult(
        n=cfg.n, orientation=cfg.orientation, twisting_number=k,
        twisting_number_linking=tt_link, twisting_number_calugareanu=tt_cw,
        linking_number_doubled=-lk_doubled, writhe=-wr_rh, twist=tw,
        writhe_right_handed=wr_rh, twisting_number_right_handed=-tt_link,
        agreement=abs(tt_link - tt_cw), integer_defect=max(abs(tt_link - k), abs(tt_cw - k)),
        push_off=float(push_off), min_segment_distance=dmin, residual=cfg.max_residual)


# ------------------------------------------------------------------------- Gauss-Bonnet
def tangent_indicatrix_area(t: object) -> float:
    r"""Signed area enclosed by the closed spherical polygon :math:`T_0, \dots, T_{M-1}`
    (geodesic arcs), in :math:`(-2\pi, 2\pi]`.

    The area is the solid angle swept by the triangles (o, T_i, T_{i+1}) from a pole o off the
    polygon; it is the area to the **left** of the polygon (counter-clockwise seen from outside
    the sphere counts positive), defined modulo :math:`4\pi` (the other side has area
    :math:`A - 4\pi`) and returned in :math:`(-2\pi, 2\pi]`.
    """
    u = _closed_polygon(t, "t")
    u = u / np.linalg.norm(u, axis=1, keepdims=True)
    pole = -u.mean(axis=0)
    if np.linalg.norm(pole) < 1e-3:
        pole = np.cross(u[0], u[1])
    pole = pole / np.linalg.norm(pole)
    om = _triangle_solid_angle(np.broadcast_to(pole, u.shape), u, np.roll(u, -1, axis=0))
    a = float(om.sum())
    return float(a - 4.0 * np.pi * np.ceil((a - 2.0 * np.pi) / (4.0 * np.pi)))


@dataclass(frozen=True)
class GaussBonnetResult:
    r"""Gauss-Bonnet check :math:`Wr = A/2\pi \bmod 1/2` (sec:topology).

    ``area`` is the signed area of the tangent indicatrix (:func:`tangent_indicatrix_area`),
    ``writhe_right_handed`` the standard writhe; ``defect`` is the distance of
    :math:`Wr_{\rm rh} - A/2\pi` to the nearest multiple of 1/2 and ``defect_mod_1`` to the
    nearest integer (Fuller's stronger form :math:`Wr = A/2\pi - 1 \bmod 2` for the
    indicatrix area on the left, which implies the paper's statement).
    """

    area: float
    writhe_right_handed: float
    twist: float
    defect: float
    defect_mod_1: float
    convention: str = RIGHT_HANDED

    def to_dict(self) -> dict:
        return asdict(self)


def _dist_to_lattice(x: float, step: float) -> float:
    r = np.mod(x, step)
    return float(min(r, step - r))


def gauss_bonnet(cfg: Configuration) -> GaussBonnetResult:
    r"""Check :math:`Wr = A/2\pi \bmod 1/2` with A the area enclosed by the Gauss map
    :math:`n \mapsto T_n` (sec:topology), in the right-handed convention."""
    cfg = _config(cfg)
    a = tangent_indicatrix_area(tangents(cfg))
    wr = writhe(cfg.curve(1.0)[:-1])
    x = wr - a / (2.0 * np.pi)
    return GaussBonnetResult(a, wr, total_twist(cfg), _dist_to_lattice(x, 0.5),
                             _dist_to_lattice(x, 1.0))


# ------------------------------------------------------------------- conjecture 4 (sec:final)
@dataclass(frozen=True)
class ExtremeTwistingRow:
    """Twisting number of the extreme Kaleidocycle for one N (conjecture 4)."""

    n: int
    orientation: str
    c_star: float
    residual: float
    twisting_number: int
    twisting_number_linking: float
    twisting_number_calugareanu: float
    writhe: float
    twist: float
    agreement: float
    integer_defect: float
    seconds: float

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class ExtremeTwistingResult:
    """Conjecture 4, first half: |Tt| = 3 for the extreme anti-oriented Kaleidocycles.

    ``passed`` when every row has |Tt| = ``expected`` and both routes agree and are integral to
    :data:`INTEGER_TOL`. Paper's (left-handed) convention, see the module docstring.
    """

    orientation: str
    rows: tuple[ExtremeTwistingRow, ...]
    expected: int
    seed: int
    starts: int
    convention: str = LEFT_HANDED

    @property
    def passed(self) -> bool:
        return bool(self.rows) and all(
            abs(r.twisting_number) == self.expected and r.agreement < INTEGER_TOL
            and r.integer_defect < INTEGER_TOL for r in self.rows)

    @property
    def failures(self) -> list[int]:
        return [r.n for r in self.rows if abs(r.twisting_number) != self.expected
                or r.agreement >= INTEGER_TOL or r.integer_defect >= INTEGER_TOL]

    def to_dict(self) -> dict:
        return {"orientation": self.orientation, "expected": self.expected, "seed": self.seed,
                "starts": self.starts, "convention": self.convention, "passed": self.passed,
                "failures": self.failures, "rows": [r.to_dict() for r in self.rows]}


def extreme_twisting_numbers(n_values: Iterable[int], orientation: str = "anti",
                             seed: int = 0, starts: int = 2,
                             expected: int = 3) -> ExtremeTwistingResult:
    r"""Twisting numbers of the extreme Kaleidocycles for each N (conjecture 4, sec:final).

    The extreme configuration of each N comes from
    :func:`kaleidospace.homotopy.extreme.extreme_value` (``starts`` seeded starts, master seed
    ``seed``); :func:`twisting_number` is evaluated on it.
    """
    import time

    from ..homotopy.extreme import extreme_value

    rows = []
    for n in n_values:
        t0 = time.perf_counter()
        r = extreme_value(int(n), orientation, starts=starts, seed=seed)
        tt = twisting_number(r.configuration)
        rows.append(ExtremeTwistingRow(
            int(n), orientation, float(r.c_star), float(r.residual), tt.twisting_number,
            tt.twisting_number_linking, tt.twisting_number_calugareanu, tt.writhe, tt.twist,
            tt.agreement, tt.integer_defect, time.perf_counter() - t0))
    return ExtremeTwistingResult(orientation, tuple(rows), int(expected), int(seed), int(starts))


@dataclass(frozen=True)
class TwistingCensus:
    r"""Counts of twisting numbers of random Kaleidocycles (conjecture 4, second half).

    Samples: random Gaussian hinges projected by minimum-norm Newton onto the fibre
    :math:`\pi_c^{-1}(c)` for each c of ``c_values`` (``samples_per_c`` each). ``counts`` maps
    Tt (paper's left-handed convention) to the number of samples, ``counts_by_c`` per c;
    ``failed`` counts projections that did not converge (e.g. empty fibres), ``singular``
    samples whose centre polygon meets itself (Tt undefined; e.g. doubled-over curves on
    special components for even N, oriented) and ``inconsistent`` embedded samples whose two
    routes disagree or are not integral to ``INTEGER_TOL`` (all three excluded from the
    counts). ``max_agreement`` is over the embedded samples. ``min_abs`` is the smallest |Tt| seen.
    """

    n: int
    orientation: str
    c_values: tuple[float, ...]
    samples_per_c: int
    counts: dict
    counts_by_c: dict
    failed: int
    singular: int
    inconsistent: int
    max_agreement: float
    max_residual: float
    seed: int
    convention: str = LEFT_HANDED
    method: str = "random hinges + minimum-norm Newton onto the fibre, then twisting_number"

    @property
    def sampled(self) -> int:
        return int(sum(self.counts.values()))

    @property
    def min_abs(self) -> int | None:
        return min((abs(k) for k in self.counts), default=None)

    def count(self, tt: int) -> int:
        """Number of samples with twisting number ``tt`` (signed)."""
        return int(self.counts.get(int(tt), 0))

    def count_abs(self, tt: int) -> int:
        """Number of samples with |Tt| = ``tt``."""
        return int(sum(v for k, v in self.counts.items() if abs(k) == abs(int(tt))))

    def to_dict(self) -> dict:
        d = asdict(self)
        d["counts"] = {str(k): v for k, v in sorted(self.counts.items())}
        d["counts_by_c"] = {repr(c): {str(k): v for k, v in sorted(cnt.items())}
                            for c, cnt in self.counts_by_c.items()}
        d["sampled"] = self.sampled
        d["min_abs"] = self.min_abs
        return d


def twisting_number_census(n: int, orientation: str = "anti",
                           c_values: Iterable[float] | None = None, samples_per_c: int = 20,
                           seed: int = 0) -> TwistingCensus:
    r"""Census of twisting numbers on many fibres (search for 1- and 2-half-twisted strips).

    Parameters
    ----------
    n : int
        N >= 6.
    orientation : {'anti', 'oriented'}
        Anti-oriented strips have odd Tt, oriented ones even Tt.
    c_values : iterable of float, optional
        Fibres to sample; default 41 equally spaced values in [-0.99, 0.99] (values outside
        the image of pi_c give failed projections, counted in ``failed``).
    samples_per_c : int
    seed : int
        Seed of the numpy Generator of the random hinges.
    """
    from ..homotopy.newton import NewtonOptions, newton
    from ..moduli.equations import KaleidocycleEquations
    from ..moduli.validation import check_n, check_orientation

    n = check_n(n, 6)
    orientation = check_orientation(orientation)
    cs = tuple(float(c) for c in (np.linspace(-0.99, 0.99, 41) if c_values is None
                                  else c_values))
    if int(samples_per_c) < 1:
        raise InvalidInputError(f"samples_per_c must be >= 1, got {samples_per_c!r}")
    rng = np.random.default_rng(seed)
    opts = NewtonOptions(atol=1e-13, max_iters=25)
    counts: dict[int, int] = {}
    by_c: dict[float, dict[int, int]] = {}
    failed = inconsistent = singular = 0
    max_agree = max_res = 0.0
    for c in cs:
        eq = KaleidocycleEquations(n, orientation, c=c)
        cnt: dict[int, int] = {}
        for _ in range(int(samples_per_c)):
            b0 = rng.normal(size=(n, 3))
            b0 /= np.linalg.norm(b0, axis=1)[:, None]
            r = newton(eq.residual, eq.jacobian_dense, eq.join(b0), opts)
            if not r.success:
                failed += 1
                continue
            b, _ = eq.split(r.x)
            try:
                cfg = Configuration(b / np.linalg.norm(b, axis=1)[:, None], orientation)
                tt = twisting_number(cfg)
            except InvalidInputError:
                failed += 1
                continue
            max_res = max(max_res, float(r.residual))
            if not tt.embedded:
                singular += 1
                continue
            max_agree = max(max_agree, tt.agreement)
            if not tt.consistent:
                inconsistent += 1
                continue
            k = tt.twisting_number
            cnt[k] = cnt.get(k, 0) + 1
            counts[k] = counts.get(k, 0) + 1
        by_c[c] = cnt
    return TwistingCensus(n, orientation, cs, int(samples_per_c), counts, by_c, failed,
                          singular, inconsistent, max_agree, max_res, int(seed))
