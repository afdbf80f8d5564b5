r"""Kind 3 of the local dimension: the real local dimension of the real fibre (see
:mod:`kaleidospace.homotopy.dimension` for the three kinds and the method): the implicit
function theorem at smooth points, the projected Hessian of the Lagrangian at critical points of
pi_c, and neighbourhood sampling (displacement clouds at two radii) as independent evidence.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as la

from ..errors import GaugeError, InvalidInputError
from ..moduli.configuration import Configuration
from ..moduli.equations import KaleidocycleEquations
from ..moduli.gauge import to_gauge
from ..moduli.validation import check_positive_int, check_radii, check_seed
from ..numerics.rank import GAP_MARGIN, INERTIA_RTOL, RANK_RTOL, rank_evidence
from ..results import Result, Status
from .kkt import multipliers, projected_hessian
from .newton import NewtonOptions
from .projection import project_many
from .zariski import ZariskiDimension, fibre_point, padded_orbit_basis, zariski_dimension

__all__ = ["SecondOrderEvidence", "CloudEvidence", "cloud_dimension", "CLOUD_RTOL",
           "RealLocalDimension", "real_local_dimension", "NEIGHBOURHOOD_OPTIONS"]

#: Newton options of the real neighbourhood sampling
NEIGHBOURHOOD_OPTIONS = NewtonOptions(atol=1e-13, max_iters=80)


@dataclass(frozen=True)
class SecondOrderEvidence:
    """The projected Hessian of L = c - lam.F on T_p M_N at a critical point of pi_c
    (gauge slice b_0 = e_3, b_1y = 0: the orbit is removed), from
    :func:`kaleidospace.homotopy.kkt.projected_hessian`; eigenvalues descending."""

    lagrange_stationarity: float
    multiplier_norm: float
    tangent_dimension: int
    hessian_eigenvalues: tuple[float, ...]
    kernel_dimension: int
    normal_positive: int
    normal_negative: int
    definite: bool
    smallest_normal_eigenvalue: float
    largest_kernel_eigenvalue: float
    inertia_clear: bool
    inertia_rtol: float
    jacobian_clear_gap: bool


@dataclass(frozen=True)
class CloudEvidence:
    """Displacement clouds of a solution set near a point at two radii r1 > r2 and the
    dimension read from them (:func:`cloud_dimension`).

    ``normalised_singular_values[k]``: singular values of the cloud at radius k divided by
    r_k sqrt(#points); ``ratios``: their quotients between the radii; ``linear_band``: the band
    a direction of the set must fall in; ``successes`` / ``failures`` per radius (failures by
    Newton return code, when the clouds come from projections).
    """

    radii: tuple[float, float]
    samples: int
    successes: tuple[int, int]
    failures: tuple[dict, dict]
    normalised_singular_values: tuple[tuple[float, ...], tuple[float, ...]]
    ratios: tuple[float, ...]
    linear_band: tuple[float, float]
    dimension: int | None


#: relative cut of the displacement-cloud rank: directions at least this fraction of the
#: largest one count (curvature is O(r) and Newton noise O(eps / r) relative to it)
CLOUD_RTOL = 0.05


def cloud_dimension(cloud1: np.ndarray, cloud2: np.ndarray, radii: tuple[float, float],
                    samples: int | None = None,
                    failures: tuple[dict, dict] = ({}, {})) -> tuple[int | None, CloudEvidence]:
    r"""Dimension of a solution set near p from displacement clouds at two radii r1 > r2.

    The rows of ``cloud_k`` are displacements :math:`y - p` (modulo the orbit) of points y of
    the set obtained by projecting :math:`p + r_k d` back onto it. Directions of the set scale
    like r, curvature like :math:`r^2`, Newton noise like 1/r. At each radius the singular
    values are divided by :math:`r_k \sqrt{\#\text{points}}` and the cloud's rank is taken
    by the package's rank rule (:func:`kaleidospace.numerics.rank.rank_evidence`) with the
    relative cut :data:`CLOUD_RTOL` = 0.05; the dimension is that rank when the two radii
    agree, None (undecided) when they do not or a cloud is empty. ``ratios`` (the quotients of
    the normalised values between the radii, ~1 for directions that scale linearly) are kept
    as evidence: at a singular point the displacements need not scale linearly in r.
    """
    r1, r2 = (float(r) for r in radii)
    normalised, ranks = [], []
    for cloud, r in ((cloud1, r1), (cloud2, r2)):
        cloud = np.asarray(cloud)
        sv = la.svdvals(cloud) if cloud.shape[0] else np.zeros(0)
        normalised.append(sv / (r * np.sqrt(max(cloud.shape[0], 1))))
        ranks.append(rank_evidence(sv, CLOUD_RTOL, 1.0).rank if sv.size else None)
    s1, s2 = normalised
    m = min(s1.size, s2.size)
    q_ratio = r1 / r2
    ratios = s1[:m] / np.where(s2[:m] > 0, s2[:m], np.inf)
    result = ranks[0] if ranks[0] is not None and ranks[0] == ranks[1] else None
    ev = CloudEvidence((r1, r2), int(samples if samples is not None else len(cloud1)),
                       (int(np.asarray(cloud1).shape[0]), int(np.asarray(cloud2).shape[0])),
                       (dict(failures[0]), dict(failures[1])),
                       (tuple(float(v) for v in s1), tuple(float(v) for v in s2)),
                       tuple(float(v) for v in ratios),
                       (float(q_ratio ** -0.5), float(q_ratio ** 0.5)), result)
    return result, ev


@dataclass
class RealLocalDimension(Result):
    """Real local dimension modulo O(3) of the real fibre at a point (kind ``"real_local"``).

    ``case``: ``"smooth"`` (fibre Jacobian of full row rank: dimension = Zariski),
    ``"critical_definite"`` (critical point of pi_c on M_N with definite normal Hessian: the
    level set is the critical manifold, dimension = Hessian kernel), ``"critical_cone"``
    (indefinite normal Hessian: a cone of dimension dim M_N - 1), ``"unresolved"`` (M_N
    itself singular at p, or the gaps are not clear: ``dimension`` is the empirical one).
    ``status`` is partial when :attr:`unclear`.
    """

    dimension: int | None
    case: str
    empirical_dimension: int | None
    second_order: SecondOrderEvidence | None
    empirical: CloudEvidence | None
    kind: str = "real_local"
    notes: list[str] = field(default_factory=list)

    derived = ("unclear",)

    @property
    def unclear(self) -> bool:
        """True when unresolved, undetermined, or the two methods disagree."""
        return bool(self.dimension is None or self.case == "unresolved"
                    or (self.empirical_dimension is not None
                        and self.empirical_dimension != self.dimension))


def _second_order(b: np.ndarray, c: float, orientation: str,
                  inertia_rtol: float) -> SecondOrderEvidence:
    """Projected Hessian of L = c - lam.F on T_p M_N in the gauge (see module docstring)."""
    n = b.shape[0]
    canon, _ = to_gauge(b)
    eqg = KaleidocycleEquations(n, orientation, gauge=True)
    xg = eqg.join(canon, c)
    lam, stationarity = multipliers(eqg, xg, 1)
    ph = projected_hessian(eqg, xg, lam, 1, inertia_rtol)
    i = ph.inertia
    return SecondOrderEvidence(
        lagrange_stationarity=stationarity, multiplier_norm=float(np.linalg.norm(lam)),
        tangent_dimension=int(ph.basis.shape[1]),
        hessian_eigenvalues=tuple(float(v) for v in ph.eigenvalues),
        kernel_dimension=i.zero, normal_positive=i.positive, normal_negative=i.negative,
        definite=i.definite,
        smallest_normal_eigenvalue=0.0 if i.smallest_nonzero == float("inf")
        else i.smallest_nonzero,
        largest_kernel_eigenvalue=i.largest_zero, inertia_clear=i.clear,
        inertia_rtol=float(inertia_rtol), jacobian_clear_gap=ph.jacobian.clear_gap)


def _empirical(b: np.ndarray, c: float, orientation: str, radii: tuple[float, float],
               samples: int, rng: np.random.Generator) -> CloudEvidence:
    """Displacement-cloud dimension of the real fibre near p at two radii."""
    n = b.shape[0]
    eq = KaleidocycleEquations(n, orientation, c=float(c))
    xp = b.ravel()
    q = padded_orbit_basis(b, 3 * n)
    dirs = rng.normal(size=(samples, 3 * n))
    dirs -= (dirs @ q) @ q.T
    dirs /= np.linalg.norm(dirs, axis=1)[:, None]
    clouds, failures = [], []
    # every perturbation at both radii projected together (project_many)
    starts = np.concatenate([xp + r * dirs for r in radii])
    reached = project_many(eq, starts, NEIGHBOURHOOD_OPTIONS)
    for k in range(len(radii)):
        disp, codes = [], {}
        for res in reached[k * samples:(k + 1) * samples]:
            if not res.success:
                codes[res.status.value] = codes.get(res.status.value, 0) + 1
                continue
            v = res.x - xp
            disp.append(v - q @ (q.T @ v))
        clouds.append(np.array(disp) if disp else np.zeros((0, 3 * n)))
        failures.append(codes)
    return cloud_dimension(clouds[0], clouds[1], radii, samples, tuple(failures))[1]


def real_local_dimension(configuration: Configuration, *, radii: tuple[float, float] = (1e-3,
                                                                                        1e-4),
                         samples: int | None = None, seed: int | np.random.Generator = 0,
                         rtol: float = RANK_RTOL, margin: float = GAP_MARGIN,
                         inertia_rtol: float = INERTIA_RTOL, empirical: bool = True,
                         zariski: ZariskiDimension | None = None) -> RealLocalDimension:
    r"""Real local dimension modulo O(3) of the real fibre through ``configuration``.

    Parameters
    ----------
    configuration : Configuration
        A real point of the fibre (its c is the mean of the inner products).
    radii : (float, float)
        The two radii :math:`r_1 > r_2` of the neighbourhood sampling (default 1e-3, 1e-4).
    samples : int, optional
        Perturbations per radius (default ``max(2 * zariski + 6, 10)``); the same directions
        are used at both radii.
    seed : int or numpy.random.Generator
    rtol, margin : float
        Rank cut and gap margin.
    inertia_rtol : float
        Relative threshold of a zero Hessian eigenvalue (default 1e-7 of the largest entry of
        the Hessian; :func:`kaleidospace.numerics.rank.inertia`).
    empirical : bool
        Run the neighbourhood sampling (default True).
    zariski : ZariskiDimension, optional
        Precomputed Zariski dimension of the fibre at the point.

    Returns
    -------
    RealLocalDimension
    """
    if not isinstance(configuration, Configuration):
        raise InvalidInputError("real_local_dimension needs a real Configuration")
    r1, r2 = check_radii(radii)
    radii = (r1, r2)
    if samples is not None:
        samples = check_positive_int(samples, "samples", 1, 100_000)
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(
        check_seed(seed))
    b, c, orientation = fibre_point(configuration, None)
    zf = zariski or zariski_dimension(configuration, True, rtol=rtol, margin=margin)
    zm = zariski_dimension(configuration, False, rtol=rtol, margin=margin)
    notes: list[str] = []
    second = None
    if zf.jacobian_rank == zf.n_equations and zf.clear_gap:
        case, dim = "smooth", zf.dimension
        method = ("fibre Jacobian of full row rank: the real fibre is a manifold at p "
                  "(implicit function theorem), real dimension = Zariski dimension")
    elif (zm.jacobian_rank == zm.n_equations and zm.clear_gap
          and zf.jacobian_rank == zf.n_equations - 1):
        try:
            second = _second_order(b, float(c), orientation, inertia_rtol)
        except GaugeError as exc:
            second = None
            notes.append(f"second-order analysis impossible: {exc}")
        if second is None:
            case, dim = "unresolved", None
        elif second.definite:
            case, dim = "critical_definite", second.kernel_dimension
            method = ("critical point of pi_c on M_N; the Hessian of L = c - lam.F on T_p M_N "
                      "(gauge) has kernel k and a definite normal part: the real fibre is the "
                      "critical manifold, dimension k (Morse-Bott assumed, checked "
                      "empirically)")
            if second.kernel_dimension == second.tangent_dimension:
                notes.append("the projected Hessian vanishes on T_p M_N: read as c constant on "
                             "M_N near p (the fibre is open in M_N), which needs Morse-Bott")
        else:
            case, dim = "critical_cone", second.tangent_dimension - 1
            method = ("critical point of pi_c on M_N with an indefinite normal Hessian: the "
                      "real fibre is a quadratic cone of dimension dim M_N - 1")
            notes.append("the real fibre is a cone at p, not a manifold")
    else:
        case, dim = "unresolved", None
        notes.append("neither the fibre nor M_N has a Jacobian of full row rank with a clear "
                     "gap at p; only the empirical dimension is available")
    if case == "unresolved":
        method = "neighbourhood sampling only (displacement cloud at two radii)"
    emp = None
    if empirical:
        m = samples if samples is not None else max(2 * max(zf.dimension, 0) + 6, 10)
        emp = _empirical(b, float(c), orientation, (r1, r2), int(m), rng)
    emp_dim = emp.dimension if emp else None
    if dim is None:
        dim = emp_dim
    elif emp_dim is not None and emp_dim != dim:
        notes.append(f"the empirical dimension ({emp_dim}) disagrees with the {case} analysis "
                     f"({dim})")
    result = RealLocalDimension(dimension=dim, case=case, empirical_dimension=emp_dim,
                                second_order=second, empirical=emp, notes=notes,
                                status=Status.SUCCESS, method=method,
                                seed=None if isinstance(seed, np.random.Generator) else seed)
    if result.unclear:
        result.status = Status.PARTIAL
        result.message = notes[-1] if notes else "the real dimension is not determined"
    return result
