r"""The critical set of the torsion cosine c on M_N: critical circles, their inertia, Tt, knots.

**Critical points.** A point of :math:`\mathcal M_N^\pm` is critical for :math:`c = \pi_c`
when the Lagrange system of :mod:`kaleidospace.homotopy.kkt` holds,
:math:`J(x)^T\lambda = e_c,\ F(x) = 0` (gauge modulo O(3), c free). Each start is projected
onto M_N (:func:`kaleidospace.homotopy.projection.project_configuration`), given its
least-squares multipliers (:func:`kaleidospace.homotopy.kkt.multipliers`) and moved by
minimum-norm Newton (:func:`kaleidospace.homotopy.newton.newton`) on the square KKT system
:math:`G(x, \lambda) = 0`, whose Jacobian is the symmetric KKT matrix
:math:`[[H(\lambda), J^T], [J, 0]]` (:func:`~kaleidospace.homotopy.kkt.kkt_matrix`; here
assembled densely from the constant Hessians :func:`~kaleidospace.homotopy.kkt.
hessian_of_lagrangian` of the unit multipliers, since (eq:DH) is quadratic). At a Morse-Bott
critical circle this matrix has a one-dimensional kernel (the circle's tangent); the
minimum-norm step is the bordered step with the border along the kernel, so Newton converges
quadratically to a nearby point of the circle, whatever the index. A start is accepted when the
KKT residual is at most :data:`CRITICAL_TOL` and :math:`|c| < 1 - 10^{-6}` (the values
:math:`c = \pm 1` are the degenerate ends, all hinges parallel).

**Starts** (``families``):

* ``'extreme'`` -- the extreme configurations of :func:`kaleidospace.homotopy.extreme.
  extreme_value` (anti-oriented, and oriented for odd N) and their images under the involution
  :math:`b_n \mapsto (-1)^n b_n` (which maps critical circles of c on :math:`\mathcal M_N^s`
  to critical circles of c on :math:`\mathcal M_N^{s(-1)^N}` at :math:`-c`, the inertia
  mirrored);
* ``'ascent'`` -- local maxima and minima of c from seeded random starts
  (:func:`kaleidospace.homotopy.extreme.critical_point`, no saddle escapes: a saddle the ascent
  stops at is kept);
* ``'torus'`` -- hinges of discretised (j, m) torus curves
  :math:`((R + a\cos m t)\cos jt, (R + a\cos mt)\sin jt, a\sin mt)` (binormals of the polygon,
  signs chosen so that :math:`b_n \times b_{n-1}` is a positive multiple of the edge): the
  shapes of the elliptic (cn) families of critical circles with winding m, closing index j,
  whose centre curves are T(j, m) torus knots; a start whose sign rule gives the other
  orientation is mapped by the involution (odd N) or has one sign flipped (even N);
* ``'symmetric'`` -- seeded random configurations with a k-fold cyclic symmetry
  :math:`b_{n+p} = Q b_n` (N = kp, Q a rotation by :math:`2\pi q/k`, or a rotoreflection;
  :math:`Q^k = sI` as the periodicity :math:`b_{n+N} = s b_n` requires); by the principle of
  symmetric criticality (Palais 1979) critical points of c on the symmetric subset are
  critical on M_N, so symmetric starts reach symmetric critical circles;
* ``'random'`` -- seeded random hinges (``starts`` of them).

**One result per circle.** Two critical points are one result when they have the same critical
value (to :data:`C_MATCH_TOL`) and inertia and lie on one circle modulo O(3) and modulo the
relabellings :math:`n \to n + k`, :math:`n \to k - n` (which map M_N to itself and preserve c).
A candidate is first compared with the circle's representative (all 2N relabellings, aligned
modulo O(3) by :func:`kaleidospace.numerics.alignment.align_many`); if it is not that point,
the circle is traced once -- the curve of KKT solutions through the representative, by
pseudo-arclength continuation (:func:`kaleidospace.homotopy.tracing.trace_curve`, the KKT
matrix having the circle's tangent as its kernel) until it closes -- and the candidate
(every relabelling and its mirror image, in the gauge) is compared with the traced points; the
nearest one is refined by a foot-point Newton solve (the circle point on the hyperplane through
the candidate orthogonal to the tangent). A Morse-Bott critical circle is isolated in the
critical set, so a critical point that close to it lies on it. (The circle is also the orbit of
the isoperimetric flow through any of its points -- :mod:`kaleidospace.analysis.flows`, which
preserves c and M_N -- but the flow is singular for oriented even N and, at some critical
circles, e.g. N = 10 'anti' at c = 0, so stiff that one period costs minutes; the KKT trace
costs a few seconds for N <= 20 and works for every orientation.)

**Per circle**: the critical value c, the inertia of the projected Hessian of the Lagrangian of
c on :math:`T\mathcal M_N` modulo O(3) (:func:`kaleidospace.homotopy.kkt.projected_hessian`,
``inertia_of_c``: (negative, positive, zero) = (N-6, 0, 1) at a maximum, (0, N-6, 1) at a
minimum; an index-one saddle -- one ascending direction -- has one positive eigenvalue), the
twisting number Tt and self-linking number Tt/2 (:mod:`kaleidospace.analysis.topology`, the
paper's left-handed convention), the knot type of the centre curve
(:mod:`kaleidospace.analysis.knots`), a representative configuration (canonical gauge), and how
many starts reached it, by family.

Not done here: the number of complex critical circles (a degree count by witness sets, an
upper bound on what a real search can find).

Examples
--------
>>> r = critical_set(7, "anti", starts=0, families=("extreme",))
>>> [(round(cc.c, 10), cc.kind, cc.twisting_number) for cc in r.circles]
[(0.2953885638, 'maximum', 3)]
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from ..errors import GaugeError, InvalidInputError
from ..homotopy.extreme import critical_point, default_sense, extreme_value
from ..homotopy.kkt import hessian_of_lagrangian, multipliers, projected_hessian
from ..homotopy.newton import NewtonOptions, newton
from ..homotopy.projection import project_configuration
from ..homotopy.tracing import TraceOptions, trace_curve
from ..moduli.configuration import Configuration
from ..moduli.degeneracy import degeneracy
from ..moduli.equations import KaleidocycleEquations
from ..moduli.gauge import to_gauge
from ..moduli.validation import check_n, check_orientation, check_positive_int, check_seed
from ..numerics.alignment import align_many
from ..numerics.hinges import normalise_rows, random_hinges
from ..results import DETAIL, Result, Status
from .flows import shifted_hinges
from .knots import knot_type
from .topology import twisting_number

__all__ = ["MAX_STARTS", "CriticalCandidate", "CriticalCircle", "CriticalSetResult", "critical_set",
           "critical_circles", "torus_shapes",
           "solve_critical", "critical_point_report", "torus_start", "symmetric_start",
           "symmetry_types", "critical_interval", "involution_circle", "critical_kind",
           "with_involution_images", "FAMILIES",
           "CRITICAL_TOL", "C_MATCH_TOL", "SAME_POINT_TOL"]

#: start families of :func:`critical_set`
FAMILIES = ("extreme", "ascent", "torus", "symmetric", "random")
#: KKT residual (max-abs) of an accepted critical point
CRITICAL_TOL = 1e-10
#: critical values closer than this may belong to one circle
C_MATCH_TOL = 1e-8
#: distance modulo O(3) below which two points coincide
SAME_POINT_TOL = 1e-6
#: |c| above 1 - this: a degenerate end (all hinges parallel), not a critical circle
DEGENERATE_C_TOL = 1e-6
#: Newton options of the KKT solve from a start
KKT_OPTIONS = NewtonOptions(atol=1e-13, max_iters=40, stagnation_window=8)
#: options of the pseudo-arclength trace of a critical circle (KKT solutions, gauge); only the
#: points are used, so the tracer skips the singular values of the KKT matrix
TRACE_OPTIONS = dataclasses.replace(TraceOptions.preset("fast"), singular_values=False)


# ---------------------------------------------------------------------------- the KKT solve
class _Kkt:
    """The square KKT system of c on M_N (gauge, sense +1) with dense, fast evaluation.

    (eq:DH) is quadratic, so its Jacobian is affine in x and the Hessian of the Lagrangian
    linear in lam: J(x) = J(0) + sum_i x_i (J(e_i) - J(0)), F(x) = F(0) + (J(0) + J(x)) x / 2,
    H(lam) = sum_i lam_i H_i, all exact. J(0), the differences and the H_i are taken once from
    :meth:`KaleidocycleEquations.jacobian_dense`, :meth:`~KaleidocycleEquations.residual` and
    :func:`hessian_of_lagrangian`; the tests compare the result with
    :func:`~kaleidospace.homotopy.kkt.kkt_residual` and
    :func:`~kaleidospace.homotopy.kkt.kkt_matrix`.
    """

    def __init__(self, n: int, orientation: str):
        self.eq = eq = KaleidocycleEquations(n, orientation, gauge=True)
        self.k = k = eq.n_unknowns
        m = eq.n_equations
        zero = np.zeros(k)
        self.j0 = eq.jacobian_dense(zero)
        self.f0 = eq.residual(zero)
        eye_k = np.eye(k)
        self.jd = np.stack([eq.jacobian_dense(eye_k[i]) - self.j0 for i in range(k)])
        eye_m = np.eye(m)
        self.hessians = np.stack([hessian_of_lagrangian(eq, eye_m[i]).toarray()
                                  for i in range(m)])
        # the same coefficients as matrices for one matrix-vector product each (tensordot's
        # reshaping costs more than the product at these sizes)
        self._jd_flat = self.jd.reshape(k, m * k)
        self._h_flat = self.hessians.reshape(m, k * k)

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        return self.j0 + (x @ self._jd_flat).reshape(self.j0.shape)

    def residual(self, z: np.ndarray) -> np.ndarray:
        k = self.k
        x, lam = z[:k], z[k:]
        j = self.jacobian(x)
        g = j.T @ lam
        g[-1] -= 1.0
        return np.concatenate([g, self.f0 + 0.5 * ((self.j0 + j) @ x)])

    def matrix(self, z: np.ndarray) -> np.ndarray:
        k = self.k
        h = (z[k:] @ self._h_flat).reshape(k, k)
        j = self.jacobian(z[:k])
        m = j.shape[0]
        out = np.zeros((k + m, k + m))
        out[:k, :k] = h
        out[:k, k:] = j.T
        out[k:, :k] = j
        return out


_SYSTEMS: dict[tuple[int, str], _Kkt] = {}


def _system(n: int, orientation: str) -> _Kkt:
    key = (n, orientation)
    if key not in _SYSTEMS:
        if len(_SYSTEMS) > 16:
            _SYSTEMS.clear()
        _SYSTEMS[key] = _Kkt(n, orientation)
    return _SYSTEMS[key]


@dataclass
class CriticalCandidate:
    """The outcome of one start: ``ok`` when it reached a non-degenerate critical point.

    ``x``/``lam`` gauge unknowns and multipliers, ``c``, ``kkt_residual`` (max-abs of G),
    ``iterations``; ``reason`` why a failed start failed ('projection', 'newton:<code>',
    'degenerate', 'gauge')."""

    ok: bool
    family: str
    label: str
    c: float = float("nan")
    x: np.ndarray | None = None
    lam: np.ndarray | None = None
    kkt_residual: float = float("inf")
    iterations: int = 0
    reason: str = ""


def solve_critical(n: int, orientation: str, hinges: np.ndarray, family: str = "start",
                   label: str = "", options: NewtonOptions | None = None) -> CriticalCandidate:
    """Newton on the KKT system of c on M_N from the start ``hinges`` (N, 3).

    The start is projected onto M_N first (c free); the multipliers start at their
    least-squares values. See the module docstring.
    """
    sys_ = _system(n, orientation)
    proj = project_configuration(normalise_rows(hinges), orientation)
    if not proj.success:
        return CriticalCandidate(False, family, label, reason="projection")
    b, c = proj.hinges(), proj.c()
    if abs(c) > 1 - DEGENERATE_C_TOL:
        return CriticalCandidate(False, family, label, c=c, reason="degenerate")
    return _newton_from(sys_, b, c, family, label, options)


def _newton_from(sys_: _Kkt, b: np.ndarray, c: float, family: str, label: str,
                 options: NewtonOptions | None = None) -> CriticalCandidate:
    eq, k = sys_.eq, sys_.k
    try:
        x = eq.join(to_gauge(b)[0], c)
    except GaugeError:
        return CriticalCandidate(False, family, label, c=c, reason="gauge")
    lam, _ = multipliers(eq, x, 1)
    try:
        res = newton(sys_.residual, sys_.matrix, np.concatenate([x, lam]),
                     options or KKT_OPTIONS)
    except (np.linalg.LinAlgError, ValueError):
        return CriticalCandidate(False, family, label, c=c, reason="newton:singular")
    z = res.x
    cz = float(z[k - 1])
    if not np.all(np.isfinite(z)):
        return CriticalCandidate(False, family, label, reason="newton:not_finite")
    if abs(cz) > 1 - DEGENERATE_C_TOL:
        return CriticalCandidate(False, family, label, c=cz, reason="degenerate")
    g = float(np.max(np.abs(sys_.residual(z))))
    if g > CRITICAL_TOL:
        return CriticalCandidate(False, family, label, c=cz, kkt_residual=g,
                                 iterations=res.iterations, reason=f"newton:{res.code.value}")
    return CriticalCandidate(True, family, label, cz, z[:k], z[k:], g, res.iterations)


# ---------------------------------------------------------------------------- start families
def _torus_polygon(n: int, j: int, m: int, a: float, phase: float,
                   radius: float = 2.0, fine: int = 4096) -> np.ndarray:
    t = np.linspace(0.0, 2 * np.pi, fine, endpoint=False)
    r = radius + a * np.cos(m * t + phase)
    p = np.stack([r * np.cos(j * t), r * np.sin(j * t), a * np.sin(m * t + phase)], axis=1)
    seg = np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    u = np.linspace(0.0, arc[-1], n, endpoint=False)
    closed = np.vstack([p, p[:1]])
    return np.stack([np.interp(u, arc, closed[:, i]) for i in range(3)], axis=1)


def _polygon_hinges(p: np.ndarray) -> tuple[np.ndarray, int]:
    """Hinges of a closed polygon (b_n perpendicular to the edges at vertex n, b_n x b_{n-1}
    along edge n-1) and the orientation sign they close with."""
    t = np.roll(p, -1, axis=0) - p
    t = t / np.linalg.norm(t, axis=1)[:, None]
    tp = np.roll(t, 1, axis=0)
    bn = np.cross(tp, t)
    bn = bn / np.linalg.norm(bn, axis=1)[:, None]
    torsion = np.sign(np.einsum("ij,ij->i", np.cross(np.roll(t, 2, axis=0), tp), t))
    torsion[torsion == 0] = 1.0
    sig = np.cumprod(np.concatenate([[1.0], torsion[1:]]))
    return bn * sig[:, None], int(np.prod(torsion))


def _involution(b: np.ndarray) -> np.ndarray:
    return b * ((-1.0) ** np.arange(b.shape[0]))[:, None]


def torus_start(n: int, orientation: str, j: int, m: int, a: float = 1.0,
                phase: float = 0.0) -> np.ndarray:
    """Start hinges (N, 3) from the discretised (j, m) torus curve (see module docstring),
    adjusted to ``orientation``."""
    b, s = _polygon_hinges(_torus_polygon(n, j, m, a, phase))
    target = 1 if check_orientation(orientation) == "oriented" else -1
    if s != target:
        if n % 2 == 1:
            b = _involution(b)
        else:
            # one sign change where the curve is straightest (smallest turning angle)
            t = np.roll(b, -1, axis=0)
            k = int(np.argmax(np.abs(np.einsum("ij,ij->i", b, t))))
            b = b.copy()
            b[k + 1:] *= -1.0
    return b


def symmetry_types(n: int, orientation: str) -> list[tuple[int, int, bool]]:
    r"""Cyclic symmetries :math:`b_{n+p} = Q b_n` compatible with :math:`b_{n+N} = s b_n`:
    triples (p, q, improper) with N = k p, k >= 2, Q = R(2 pi q / k) (improper False) or
    :math:`\sigma R(\pi(2q+1)/k)` / :math:`\sigma R(2\pi q/k)` (improper True), up to the
    conjugation q -> -q."""
    s = 1 if check_orientation(orientation) == "oriented" else -1
    out = []
    for p in range(1, n // 2 + 1):
        if n % p:
            continue
        k = n // p
        for q in range(0, k // 2 + 1):
            if s == 1 and q > 0 and math.gcd(q, k) == 1:
                out.append((p, q, False))
            if s == 1 and k % 2 == 0 and math.gcd(q, k) == 1:
                out.append((p, q, True))
            if s == -1 and k % 2 == 1 and math.gcd(2 * q + 1, 2 * k) == 1:
                out.append((p, q, True))
    return out


def _symmetry_matrix(k: int, q: int, improper: bool, s: int) -> np.ndarray:
    if not improper:
        theta = 2 * np.pi * q / k
    else:
        theta = np.pi * (2 * q + 1) / k if s == -1 else 2 * np.pi * q / k
    cs, sn = np.cos(theta), np.sin(theta)
    rot = np.array([[cs, -sn, 0.0], [sn, cs, 0.0], [0.0, 0.0, 1.0]])
    return np.diag([1.0, 1.0, -1.0]) @ rot if improper else rot


def symmetric_start(n: int, orientation: str, p: int, q: int, improper: bool,
                    rng: np.random.Generator) -> np.ndarray:
    """Random hinges with the cyclic symmetry (p, q, improper) of :func:`symmetry_types`."""
    s = 1 if check_orientation(orientation) == "oriented" else -1
    k = n // p
    qm = _symmetry_matrix(k, q, improper, s)
    if not np.allclose(np.linalg.matrix_power(qm, k), s * np.eye(3), atol=1e-12):
        raise InvalidInputError(f"no cyclic symmetry (p, q, improper) = ({p}, {q}, {improper}) "
                                f"for N = {n}, {orientation}")
    cell = random_hinges(p, rng)
    blocks = [cell]
    for _ in range(k - 1):
        blocks.append(blocks[-1] @ qm.T)
    return np.vstack(blocks)


def _has_extreme(n: int, orientation: str) -> bool:
    try:
        default_sense(n, orientation)
    except InvalidInputError:
        return False
    return True


def torus_shapes(seed: int, j: int, m: int, count: int) -> list[tuple[float, float]]:
    """(a, phase) of the torus-curve starts T(j, m): (0.5, 0), (1.0, 0.7) and then seeded
    draws a ~ U(0.3, 1.6), phase ~ U(0, 2 pi / m)."""
    fixed = [(0.5, 0.0), (1.0, 0.7)]
    rng = np.random.default_rng([seed, 2, j, m])
    extra = [(round(float(rng.uniform(0.3, 1.6)), 4), round(float(rng.uniform(0, 2 * np.pi / m)),
                                                             4))
             for _ in range(max(count - len(fixed), 0))]
    return (fixed + extra)[:count]


def _starts(n: int, orientation: str, families: tuple[str, ...], starts: int, seed: int,
            torus_max_m: int, symmetric_draws: int, ascent_starts: int, shapes: int = 4):
    """(family, label, hinges or None, rng) for every start, in a fixed order."""
    if "torus" in families:
        for m in range(2, torus_max_m + 1):
            for j in range(1, m):
                if math.gcd(j, m) != 1:
                    continue
                for jj, mm in ((j, m), (m, j)):
                    for a, ph in torus_shapes(seed, jj, mm, shapes):
                        yield ("torus", f"T({jj},{mm}) a={a} phase={ph}",
                               torus_start(n, orientation, jj, mm, a, ph), None)
    if "symmetric" in families:
        for t_idx, (p, q, improper) in enumerate(symmetry_types(n, orientation)):
            for d in range(symmetric_draws):
                rng = np.random.default_rng([seed, 3, t_idx, d])
                yield ("symmetric", f"b_(n+{p}) = Q b_n, q={q}{' improper' if improper else ''}"
                       f" #{d}", symmetric_start(n, orientation, p, q, improper, rng), None)
    if "random" in families:
        for i in range(starts):
            rng = np.random.default_rng([seed, 4, i])
            yield ("random", f"random #{i}", random_hinges(n, rng), None)
    if "ascent" in families:
        senses = [1, -1]
        for i in range(ascent_starts):
            for sense in senses:
                rng = np.random.default_rng([seed, 5, i, 1 if sense == 1 else 0])
                yield ("ascent", f"{'ascent' if sense == 1 else 'descent'} #{i}", None,
                       (sense, rng))


# ---------------------------------------------------------------------------- circles
@dataclass
class CriticalCircle:
    """One critical circle of c on M_N (see module docstring).

    ``inertia`` {'negative', 'positive', 'zero'} of the projected Hessian of the Lagrangian of c
    (``inertia_clear``: every eigenvalue far from the zero threshold; ``eigenvalues``
    descending); ``kind`` 'maximum' / 'minimum' / 'saddle' / 'degenerate' (more than one zero
    eigenvalue, or an unclear split); ``twisting_number`` (None when the centre polygon meets
    itself), ``self_linking`` = Tt/2 = Tw + Wr (left-handed convention of
    :mod:`~kaleidospace.analysis.topology`), ``writhe``, ``twist``; ``knot`` the label of
    :class:`~kaleidospace.analysis.knots.KnotType` and ``knot_polynomial`` its coefficients;
    ``degenerate`` the flags of :func:`~kaleidospace.moduli.degeneracy.degeneracy` that are
    set (a fold b_{n+1} = b_{n-1} makes the centre polygon run back on itself); ``embedded``
    whether the centre polygon is simple (a self-intersecting one is a point of M_N, but the
    strip meets itself: no Tt, no knot type);
    ``starts_reached`` and ``sources`` (per family); ``circle_method`` how points were
    identified along the circle ('traced' when a second point had to be compared); ``length``
    the arc length of the traced circle in gauge coordinates (x, lambda).
    """

    c: float
    torsion_angle: float
    inertia: dict[str, int]
    kind: str
    twisting_number: int | None
    self_linking: float | None
    writhe: float | None
    twist: float
    knot: str
    knot_polynomial: tuple[int, ...]
    starts_reached: int
    sources: dict[str, int]
    kkt_residual: float
    feasibility_residual: float
    inertia_clear: bool
    eigenvalues: list[float]
    degenerate: list[str]
    min_edge_distance: float
    embedded: bool
    circle_method: str
    length: float | None
    is_extreme: bool
    configuration: Configuration
    multipliers: np.ndarray = field(metadata=DETAIL)
    examples: list[str] = field(default_factory=list, metadata=DETAIL)


@dataclass
class _Circle:
    cand: CriticalCandidate
    cfg: Configuration
    inertia: tuple[int, int, int]
    count: int = 1
    sources: Counter = field(default_factory=Counter)
    labels: list[str] = field(default_factory=list)
    samples: np.ndarray | None = None
    length: float | None = None
    method: str = ""
    trace_tried: bool = False


def _configuration(eq: KaleidocycleEquations, x: np.ndarray) -> Configuration:
    b, _ = eq.split(x)
    return Configuration(normalise_rows(b), eq.orientation)


def _inertia(sys_: _Kkt, cand: CriticalCandidate):
    ph = projected_hessian(sys_.eq, cand.x, cand.lam, 1)
    return ph.inertia_of_c


def _relabellings(b: np.ndarray, sign: int) -> np.ndarray:
    n = b.shape[0]
    return np.stack([shifted_hinges(b, sign, k, reverse=rev)
                     for rev in (False, True) for k in range(n)])


def _gauge_images(sys_: _Kkt, cfg: Configuration) -> np.ndarray:
    """Gauge unknowns (with c) of every relabelling of cfg and of their mirror images."""
    c = float(np.mean(cfg.dot_products))
    mirror = np.array([1.0, -1.0, 1.0])
    out = []
    for b in _relabellings(cfg.hinges, cfg.sign):
        try:
            canon = to_gauge(b)[0]
        except GaugeError:
            continue
        out.append(sys_.eq.join(canon, c))
        out.append(sys_.eq.join(canon * mirror, c))
    return np.array(out)


def _trace(sys_: _Kkt, circle: _Circle) -> None:
    """Trace the circle of KKT solutions through circle.cand (pseudo-arclength)."""
    circle.trace_tried = True
    z0 = np.concatenate([circle.cand.x, circle.cand.lam])
    try:
        tr = trace_curve(sys_.residual, sys_.matrix, z0, options=TRACE_OPTIONS)
    except (np.linalg.LinAlgError, ValueError):
        circle.method = "tracing failed (linear algebra)"
        return
    if not tr.closed:
        circle.method = f"tracing did not close ({tr.return_code.value})"
        return
    circle.samples = tr.points
    circle.length = float(tr.arc_length)
    circle.method = "traced"


def _foot_distance(sys_: _Kkt, z: np.ndarray, tangent: np.ndarray, x: np.ndarray) -> float:
    """Distance from the gauge point x to the point of the traced circle near z that lies on
    the hyperplane through x orthogonal to the circle's tangent (Newton from z)."""
    k = sys_.k
    t = np.zeros(z.size)
    t[:k] = tangent[:k]
    t /= np.linalg.norm(t)
    level = float(t[:k] @ x)

    def f(y):
        return np.append(sys_.residual(y), t @ y - level)

    def j(y):
        return np.vstack([sys_.matrix(y), t[None]])

    res = newton(f, j, z, NewtonOptions(atol=1e-13, max_iters=20))
    if not res.success:
        return float("inf")
    return float(np.linalg.norm(res.x[:k] - x))


def _same_circle(sys_: _Kkt, circle: _Circle, cfg: Configuration) -> bool:
    rel = _relabellings(cfg.hinges, cfg.sign)
    _, d, _ = align_many(rel, circle.cfg.hinges)
    if float(d.min()) < SAME_POINT_TOL:
        return True
    if not circle.trace_tried:
        _trace(sys_, circle)
    if circle.samples is None:
        return False
    k = sys_.k
    pts = circle.samples
    spacing = float(np.max(np.linalg.norm(np.diff(pts[:, :k], axis=0), axis=1)))
    images = _gauge_images(sys_, cfg)
    dist = np.linalg.norm(pts[None, :, :k] - images[:, None, :], axis=2)
    r_idx, i = np.unravel_index(int(np.argmin(dist)), dist.shape)
    if dist[r_idx, i] > 2 * spacing:
        return False
    if dist[r_idx, i] < SAME_POINT_TOL:
        return True
    lo, hi = max(i - 1, 0), min(i + 1, pts.shape[0] - 1)
    tangent = pts[hi] - pts[lo]
    return _foot_distance(sys_, pts[i], tangent, images[r_idx]) < SAME_POINT_TOL


def critical_kind(ic) -> str:
    """Kind of a critical point from the inertia ``ic`` (negative, zero, positive) of the
    projected Hessian of the Lagrangian of c on T M_N modulo O(3):

    * one zero eigenvalue (a Morse-Bott critical circle): 'maximum' (no positive one),
      'minimum' (no negative one), 'saddle'; 'constant' when there is no other eigenvalue
      (N = 6: the circle is a component of M_N on which c is constant);
    * no zero eigenvalue (an isolated critical point modulo O(3)): the same names with
      ' (isolated point)';
    * more than one zero eigenvalue, or an unclear split: 'degenerate'.
    """
    if not ic.clear or ic.zero > 1:
        return "degenerate"
    if ic.negative == 0 and ic.positive == 0:
        return "constant" if ic.zero == 1 else "degenerate"
    kind = ("maximum" if ic.positive == 0 else "minimum" if ic.negative == 0 else "saddle")
    return kind if ic.zero == 1 else f"{kind} (isolated point)"


def critical_point_report(configuration: Configuration, x: np.ndarray, lam: np.ndarray,
                          seed: int = 0) -> dict:
    """Inertia, topology and knot type of a critical configuration (gauge x, multipliers lam);
    the per-circle numbers of :class:`CriticalCircle` as a dict."""
    sys_ = _system(configuration.n, configuration.orientation)
    ph = projected_hessian(sys_.eq, x, lam, 1)
    ic = ph.inertia_of_c
    flags = degeneracy(configuration)
    bad = [k for k in ("parallel_neighbours", "fold", "curve_undefined", "planar", "collinear")
           if getattr(flags, k)]
    kind = critical_kind(ic)
    out = {"inertia": {"negative": ic.negative, "positive": ic.positive, "zero": ic.zero},
           "inertia_clear": bool(ic.clear), "kind": kind,
           "eigenvalues": [float(v) for v in ph.eigenvalues], "degenerate": bad}
    tt = knot = None
    if not flags.curve_undefined:
        try:
            tt = twisting_number(configuration)
        except InvalidInputError:
            tt = None
        knot = knot_type(configuration, seed=seed)
    embedded = tt is not None and tt.embedded
    out.update({
        "embedded": bool(embedded),
        "twisting_number": int(tt.twisting_number) if embedded and tt.consistent else None,
        "self_linking": (float(tt.twisting_number_linking) / 2 if embedded else None),
        "writhe": float(tt.writhe) if embedded else None,
        "twist": float(tt.twist) if tt is not None else float("nan"),
        "min_edge_distance": float(tt.min_segment_distance) if tt is not None else 0.0,
        "knot": knot.label if knot is not None else "not embedded",
        "knot_polynomial": tuple(knot.coefficients) if knot is not None else (),
    })
    return out


@dataclass
class CriticalSetResult(Result):
    """The critical circles of c on M_N^{orientation} found by :func:`critical_set`.

    ``circles`` sorted by c; ``starts`` the number of starts run, ``failures`` the failed ones
    by reason, ``families`` the start families used, ``extreme_c`` the extreme value found
    (None where there is none), ``seconds`` the wall time. ``status`` is success when at least
    one critical circle was found.
    """

    n: int
    orientation: str
    circles: list[CriticalCircle]
    starts: int
    seconds: float
    failures: dict[str, int]
    families: tuple[str, ...]
    extreme_c: float | None
    notes: list[str] = field(default_factory=list)

    derived = ("values",)

    @property
    def values(self) -> list[float]:
        """The critical values found, ascending (one per circle; repeated values appear once
        per circle)."""
        return [cc.c for cc in self.circles]


def critical_interval(c: float, values) -> tuple[float, float]:
    """The interval between consecutive critical values (with the ends -1 and 1) that contains
    ``c``; a critical value itself gives the degenerate interval (c, c).

    >>> critical_interval(0.1, [-0.2, 0.3])
    (-0.2, 0.3)
    """
    vals = sorted({float(v) for v in values} | {-1.0, 1.0})
    for v in vals:
        if abs(c - v) <= C_MATCH_TOL:
            return (v, v)
    i = int(np.searchsorted(vals, c))
    i = min(max(i, 1), len(vals) - 1)
    return (vals[i - 1], vals[i])


def involution_circle(circle: CriticalCircle, seed: int = 0) -> CriticalCircle | None:
    """The image of a critical circle under :math:`b_n \\mapsto (-1)^n b_n` (on
    :math:`\\mathcal M_N^{s(-1)^N}`, at -c, inertia mirrored), recomputed; None if the KKT
    polish of the image fails."""
    cfg = circle.configuration.involution()
    cand = solve_critical(cfg.n, cfg.orientation, cfg.hinges, "extreme", "involution image")
    if not cand.ok:
        return None
    return _make_circle(_Circle(cand, _configuration(_system(cfg.n, cfg.orientation).eq,
                                                     cand.x), (0, 0, 0)), None, seed)


def with_involution_images(result: CriticalSetResult,
                           partner: CriticalSetResult | None = None,
                           seed: int = 0) -> CriticalSetResult:
    r"""``result`` with the images under :math:`b_n \mapsto (-1)^n b_n` of the circles of
    ``partner`` (the search of the other orientation, for odd N) or of its own circles (even N)
    added where they are new (compared as in :func:`critical_set`); added circles have
    ``starts_reached`` 0 and ``sources`` {'involution': 1}. Returns a new result."""
    n, ori = result.n, result.orientation
    if partner is not None:
        if partner.n != n:
            raise InvalidInputError("the partner search must have the same N")
        expected = ori if n % 2 == 0 else ("oriented" if ori == "anti" else "anti")
        if partner.orientation != expected:
            raise InvalidInputError(f"the involution maps M_{n}^{partner.orientation} to "
                                    f"M_{n}^{'+' if expected == 'oriented' else '-'}, not to "
                                    f"'{ori}'")
    source = partner if partner is not None else result
    sys_ = _system(n, ori)
    known: list[_Circle] = []
    for cc in result.circles:
        cand = solve_critical(n, ori, cc.configuration.hinges, "known", "known")
        if cand.ok:
            ic = _inertia(sys_, cand)
            known.append(_Circle(cand, _configuration(sys_.eq, cand.x),
                                 (ic.negative, ic.positive, ic.zero)))
    added: list[CriticalCircle] = []
    for cc in source.circles:
        img = cc.configuration.involution()
        cand = solve_critical(n, ori, img.hinges, "involution", f"image of c = {cc.c:.12g}")
        if not cand.ok:
            continue
        cfg = _configuration(sys_.eq, cand.x)
        ic = _inertia(sys_, cand)
        key = (ic.negative, ic.positive, ic.zero)
        if any(abs(k.cand.c - cand.c) <= C_MATCH_TOL and k.inertia == key
               and _same_circle(sys_, k, cfg) for k in known):
            continue
        circ = _Circle(cand, cfg, key, count=0, sources=Counter({"involution": 1}),
                       labels=[cand.label])
        known.append(circ)
        added.append(_make_circle(circ, result.extreme_c, seed))
    circles = sorted(list(result.circles) + added, key=lambda cc: cc.c)
    notes = list(result.notes) + [f"{len(added)} circle(s) added as involution images of the "
                                  f"{'partner' if partner is not None else 'own'} search"]
    good = sum(1 for cc in circles if not cc.degenerate)
    message = (f"{good} non-degenerate critical circle(s) from {result.starts} starts and "
               "the involution" + (f" (+{len(circles) - good} degenerate)"
                                   if len(circles) > good else ""))
    status = Status.SUCCESS if good else (Status.PARTIAL if circles else Status.FAILED)
    return dataclasses.replace(result, circles=circles, notes=notes, message=message,
                               status=status)


def _make_circle(circle: _Circle, extreme_c: float | None, seed: int) -> CriticalCircle:
    cand = circle.cand
    sys_ = _system(circle.cfg.n, circle.cfg.orientation)
    rep = critical_point_report(circle.cfg, cand.x, cand.lam, seed=seed)
    feas = float(np.max(np.abs(sys_.eq.residual(cand.x))))
    # the extreme c*_N and, for even N (anti), its involution image -c*_N, the other end of
    # pi_c(M_N^-) = [-c*_N, c*_N]
    ends = [] if extreme_c is None else [extreme_c] + (
        [-extreme_c] if circle.cfg.n % 2 == 0 else [])
    is_ext = bool(any(abs(cand.c - e) < C_MATCH_TOL for e in ends)
                  and rep["kind"] in ("maximum", "minimum", "constant"))
    return CriticalCircle(
        c=float(cand.c), torsion_angle=float(np.arccos(np.clip(cand.c, -1, 1))),
        inertia=rep["inertia"], kind=rep["kind"], twisting_number=rep["twisting_number"],
        self_linking=rep["self_linking"], writhe=rep["writhe"], twist=rep["twist"],
        knot=rep["knot"], knot_polynomial=rep["knot_polynomial"],
        starts_reached=int(circle.count), sources=dict(circle.sources),
        kkt_residual=float(cand.kkt_residual), feasibility_residual=feas,
        inertia_clear=rep["inertia_clear"], eigenvalues=rep["eigenvalues"],
        degenerate=rep["degenerate"], min_edge_distance=rep["min_edge_distance"],
        embedded=rep["embedded"],
        circle_method=circle.method or "not needed (no second point)",
        length=circle.length, is_extreme=is_ext, configuration=circle.cfg.canonical(),
        multipliers=np.asarray(cand.lam), examples=list(circle.labels[:5]))


#: the largest number of starts of one family a search accepts
MAX_STARTS = 10_000


def critical_set(n: int, orientation: str = "anti", starts: int = 8, seed: int = 0,
                 families: tuple[str, ...] | list[str] | None = None, torus_max_m: int = 7,
                 torus_shapes_per: int = 4,
                 symmetric_draws: int = 2, ascent_starts: int = 1,
                 include_degenerate: bool = True) -> CriticalSetResult:
    """Search the critical circles of c on M_N^{orientation}.

    Parameters
    ----------
    n : int
        N >= 6.
    orientation : {'anti', 'oriented'}
    starts : int
        Random starts of the family 'random'.
    seed : int
        Master seed; every start has its own ``default_rng([seed, family, index])``.
    families : tuple of str
        Start families (default all of :data:`FAMILIES`).
    torus_max_m : int
        Largest m of the (j, m) torus-curve starts (capped at N // 2).
    torus_shapes_per : int
        Shapes (a, phase) per (j, m) (:func:`torus_shapes`); the basins of the critical
        circles are narrow, so more shapes find more circles.
    symmetric_draws : int
        Random draws per cyclic symmetry type.
    ascent_starts : int
        Random starts of the family 'ascent', each run up (local maximum) and down (local
        minimum) by the SQP ascent of :func:`~kaleidospace.homotopy.extreme.critical_point`.
    include_degenerate : bool
        Keep critical circles with degenerate configurations (folds: the centre polygon runs
        back on itself; these are critical points of c inherited from smaller N) in
        ``circles``; they are flagged in ``degenerate`` either way.

    Returns
    -------
    CriticalSetResult
    """
    t0 = time.perf_counter()
    n = check_n(n)
    orientation = check_orientation(orientation)
    if n < 6:
        raise InvalidInputError(f"N = {n}: there are no non-degenerate Kaleidocycles for N <= 5")
    fams = tuple(FAMILIES if families is None else families)
    bad = [f for f in fams if f not in FAMILIES]
    if bad:
        raise InvalidInputError(f"unknown start families {bad}; choose from {FAMILIES}")
    starts = check_positive_int(starts, "starts", 0, MAX_STARTS)
    seed = check_seed(seed)
    torus_max_m = check_positive_int(torus_max_m, "torus_max_m", 2, 1000)
    torus_shapes_per = check_positive_int(torus_shapes_per, "torus_shapes_per", 1, 1000)
    symmetric_draws = check_positive_int(symmetric_draws, "symmetric_draws", 0, MAX_STARTS)
    ascent_starts = check_positive_int(ascent_starts, "ascent_starts", 0, MAX_STARTS)
    sys_ = _system(n, orientation)
    notes: list[str] = []
    candidates: list[CriticalCandidate] = []
    extreme_c = None
    if "extreme" in fams and _has_extreme(n, orientation):
        ext = extreme_value(n, orientation, starts=1, seed=seed)
        b = ext.configuration.hinges
        if ext.local_extremum:
            extreme_c = float(ext.c_star)
        candidates.append(solve_critical(n, orientation, b, "extreme", "extreme"))
        if n % 2 == 0:
            # the involution keeps the orientation for even N: the extreme at -c
            candidates.append(solve_critical(n, orientation, _involution(b), "extreme",
                                             "involution image of the extreme"))
    for family, label, hinges, ascent in _starts(n, orientation, fams, int(starts), seed,
                                                 min(torus_max_m, n // 2), symmetric_draws,
                                                 int(ascent_starts), int(torus_shapes_per)):
        if ascent is not None:
            sense, rng = ascent
            try:
                pt = critical_point(n, orientation, sense, rng=rng, max_escapes=0)
            except (InvalidInputError, np.linalg.LinAlgError, ValueError):
                candidates.append(CriticalCandidate(False, family, label, reason="ascent"))
                continue
            if not pt.converged or pt.degenerate:
                candidates.append(CriticalCandidate(False, family, label, c=pt.c,
                                                    reason="degenerate" if pt.degenerate
                                                    else "ascent"))
                continue
            b, c = sys_.eq.split(pt.x)
            candidates.append(_newton_from(sys_, b, float(c), family, label))
            continue
        candidates.append(solve_critical(n, orientation, hinges, family, label))
    return _collect(n, orientation, sys_, candidates, fams, extreme_c, notes, seed, t0,
                    include_degenerate)


def _collect(n, orientation, sys_, candidates, fams, extreme_c, notes, seed, t0,
             include_degenerate) -> CriticalSetResult:
    """Group accepted candidates into circles and build the result."""
    failures = Counter(cand.reason for cand in candidates if not cand.ok)
    circles: list[_Circle] = []
    for cand in candidates:
        if not cand.ok:
            continue
        cfg = _configuration(sys_.eq, cand.x)
        ic = _inertia(sys_, cand)
        key = (ic.negative, ic.positive, ic.zero)
        for circ in circles:
            if abs(circ.cand.c - cand.c) <= C_MATCH_TOL and circ.inertia == key \
                    and _same_circle(sys_, circ, cfg):
                circ.count += 1
                circ.sources[cand.family] += 1
                circ.labels.append(cand.label)
                if cand.kkt_residual < circ.cand.kkt_residual:
                    circ.cand, circ.cfg = cand, cfg
                    circ.samples, circ.trace_tried = None, False
                break
        else:
            circles.append(_Circle(cand, cfg, key, sources=Counter({cand.family: 1}),
                                   labels=[cand.label]))
    out = [_make_circle(circ, extreme_c, seed) for circ in circles]
    if not include_degenerate:
        dropped = sum(1 for cc in out if cc.degenerate)
        out = [cc for cc in out if not cc.degenerate]
        if dropped:
            notes.append(f"{dropped} degenerate critical circle(s) dropped")
    out.sort(key=lambda cc: cc.c)
    untested = sum(1 for circ in circles if circ.method.startswith("tracing"))
    if untested:
        notes.append(f"{untested} circle(s) could not be traced: points on them are identified "
                     "only when they coincide modulo O(3) and relabelling")
    notes.append("number of complex critical circles (witness-set degree count): not computed")
    ok = [cc for cc in out if not cc.degenerate]
    status = Status.SUCCESS if ok else (Status.PARTIAL if out else Status.FAILED)
    n_starts = len(candidates)
    return CriticalSetResult(
        n=n, orientation=orientation, circles=out, starts=n_starts,
        seconds=time.perf_counter() - t0, failures=dict(failures), families=fams,
        extreme_c=extreme_c, notes=notes, status=status, seed=seed,
        message=f"{len(ok)} non-degenerate critical circle(s) from {n_starts} starts"
                + (f" (+{len(out) - len(ok)} degenerate)" if len(out) > len(ok) else ""),
        method="minimum-norm Newton on the KKT system of c on M_N (gauge mod O(3)) from "
               f"the start families {', '.join(fams)}; one result per circle modulo O(3), "
               "relabelling and the traced circle")


def critical_circles(configurations, *, seed: int = 0, family: str = "given",
                     include_degenerate: bool = True) -> CriticalSetResult:
    """Group configurations (of one N and orientation) into critical circles.

    Each configuration is polished by Newton on the KKT system (:func:`solve_critical`); those
    that reach a critical point are grouped modulo O(3), relabelling and the circle as in
    :func:`critical_set`. Useful to identify configurations from files or other programs
    (``starts_reached`` counts the configurations on each circle).
    """
    t0 = time.perf_counter()
    cfgs = list(configurations)
    if not cfgs or not all(isinstance(c, Configuration) for c in cfgs):
        raise InvalidInputError("critical_circles needs a non-empty list of Configurations")
    n, orientation = cfgs[0].n, cfgs[0].orientation
    if any(c.n != n or c.orientation != orientation for c in cfgs):
        raise InvalidInputError("critical_circles: all configurations need one N and "
                                "orientation")
    sys_ = _system(n, orientation)
    candidates = [solve_critical(n, orientation, c.hinges, family, f"{family} #{i}")
                  for i, c in enumerate(cfgs)]
    return _collect(n, orientation, sys_, candidates, (family,), None, [], seed, t0,
                    include_degenerate)
