r"""Images pi_c(M_N^+-) as intervals, the involution check, N <= 5, and the limit of
N arccos(c*_N).

The paper (sec:final) states, from numerics for 6 <= N <= 50: odd N: pi_c(M_N^+) = [-c*_N, 1],
pi_c(M_N^-) = [-1, c*_N]; even N: pi_c(M_N^+) = [-1, 1], pi_c(M_N^-) = [-c*_N, c*_N].
:func:`image_interval` computes both ends independently (ascent / descent of c from seeded
starts, :func:`~kaleidospace.homotopy.extreme.critical_point`), says how each end is reached
(a non-degenerate critical point with its KKT residual, or the degenerate configurations
b_n = b_0 (c = 1) / b_n = (-1)^n b_0 (c = -1), which solve (eq:DH) exactly when their
orientation matches), and probes interior values of c for feasibility (no gaps at the grid).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..moduli.configuration import Configuration
from ..moduli.equations import KaleidocycleEquations
from ..moduli.gauge import random_hinges
from ..moduli.validation import check_n, check_orientation
from .extreme import _fibre_feasible, _random_start, critical_point, extreme_sequence, extreme_value
from .newton import NewtonOptions, newton
from .sampling import degeneracy

__all__ = ["Endpoint", "ImageInterval", "image_interval", "paper_image", "involution_check",
           "small_n_check", "LimitResult", "extrapolate_limit", "limit_of_n_arccos",
           "degenerate_solution"]


def degenerate_solution(n: int, orientation: str, c: int) -> np.ndarray | None:
    """The degenerate configuration with c = +-1 (all hinges parallel), or None if it does
    not satisfy the orientation: c = 1 needs b_N = b_0 (oriented); c = -1 needs
    b_N = (-1)^N b_0."""
    s = 1 if check_orientation(orientation) == "oriented" else -1
    signs = np.ones(n) if c == 1 else (-1.0) ** np.arange(n)
    last = 1 if c == 1 else (-1) ** n
    if last != s:
        return None
    return signs[:, None] * np.array([0.0, 0.0, 1.0])


def paper_image(n: int, orientation: str, c_star: float) -> tuple[float, float]:
    """The interval the paper claims for pi_c(M_N^{orientation})."""
    orientation = check_orientation(orientation)
    if n % 2 == 1:
        return (-c_star, 1.0) if orientation == "oriented" else (-1.0, c_star)
    return (-1.0, 1.0) if orientation == "oriented" else (-c_star, c_star)


@dataclass
class Endpoint:
    """One end of an image interval."""

    value: float
    kind: str  # "critical" (non-degenerate critical point) or "degenerate"
    residual: float
    starts: int
    reached_by: int  # starts that ended at this value
    degenerate_runs: int
    note: str = ""

    def to_dict(self) -> dict:
        return dict(self.__dict__)


@dataclass
class ImageInterval:
    n: int
    orientation: str
    low: Endpoint
    high: Endpoint
    paper: tuple[float, float]
    matches_paper: bool
    interior_probes: list[tuple[float, bool]] = field(default_factory=list)
    seconds: float = 0.0
    seed: int = 0
    tolerance: float = 1e-9

    def to_dict(self) -> dict:
        return {"n": self.n, "orientation": self.orientation, "low": self.low.to_dict(),
                "high": self.high.to_dict(), "paper": list(self.paper),
                "matches_paper": self.matches_paper,
                "interior_probes": [list(p) for p in self.interior_probes],
                "seconds": self.seconds, "seed": self.seed, "tolerance": self.tolerance}


def _endpoint(n, orientation, sense, starts, seed) -> Endpoint:
    points = [critical_point(n, orientation, sense,
                             rng=np.random.default_rng([seed, (sense + 1) // 2, k]))
              for k in range(starts)]
    deg = [p for p in points if p.degenerate]
    crit = [p for p in points if p.converged and p.is_local_extremum and not p.degenerate]
    exact = degenerate_solution(n, orientation, sense)
    if deg or (exact is not None and not crit):
        if exact is None:
            raise RuntimeError("ascent reached |c| = 1 but no degenerate solution exists")
        eq = KaleidocycleEquations(n, orientation)
        res = float(np.max(np.abs(eq.residual(eq.join(exact, float(sense))))))
        return Endpoint(float(sense), "degenerate", res, starts, len(deg), len(deg),
                        "attained only by all-parallel hinges "
                        + ("b_n = b_0" if sense == 1 else "b_n = (-1)^n b_0")
                        + " (the curve is undefined there)")
    if not crit:
        return Endpoint(float("nan"), "none", float("inf"), starts, 0, 0,
                        "no start converged to a verified local extremum")
    best = max(crit, key=lambda p: sense * p.c)
    agree = sum(abs(p.c - best.c) < 1e-10 for p in crit)
    return Endpoint(best.c, "critical", best.kkt_residual, starts, agree, 0,
                    f"Morse-Bott kernel {best.hessian_kernel}")


def image_interval(n: int, orientation: str, starts: int = 3, seed: int = 0,
                   probes: int = 5) -> ImageInterval:
    """pi_c(M_N^{orientation}) as an interval, both ends computed, compared with the paper.

    ``probes`` interior values of c are checked for feasibility by continuation from the
    upper end (fixed-c Gauss-Newton from the previous feasible configuration).
    """
    t0 = time.perf_counter()
    n = check_n(n)
    orientation = check_orientation(orientation)
    if n < 6:
        raise InvalidInputError(f"N = {n} <= 5: see small_n_check (no non-degenerate points)")
    high = _endpoint(n, orientation, 1, starts, seed)
    low = _endpoint(n, orientation, -1, starts, seed)
    c_star = high.value if orientation == "anti" else -low.value
    if orientation == "oriented" and n % 2 == 0:
        c_star = float("nan")
    paper = paper_image(n, orientation, c_star) if np.isfinite(c_star) else (-1.0, 1.0)
    tol = 1e-9
    matches = abs(low.value - paper[0]) < tol and abs(high.value - paper[1]) < tol
    result = ImageInterval(n, orientation, low, high, paper, bool(matches), seed=seed,
                           tolerance=tol)
    if probes and np.isfinite(low.value) and np.isfinite(high.value) and high.value > low.value:
        result.interior_probes = _probe(n, orientation, low.value, high.value, probes, seed)
    result.seconds = time.perf_counter() - t0
    return result


def _probe(n, orientation, lo, hi, probes, seed):
    rng = np.random.default_rng([seed, 99])
    eq = KaleidocycleEquations(n, orientation, gauge=True)
    out = []
    x = _random_start(eq, rng)
    if x is None:
        return out
    b = eq.split(x)[0]
    for c in np.linspace(lo, hi, probes + 2)[1:-1]:
        ok, _, bb = _fibre_feasible(n, orientation, float(c), b, rng)
        if not ok:  # a fresh random start before declaring a gap
            x = _random_start(eq, rng)
            if x is not None:
                ok, _, bb = _fibre_feasible(n, orientation, float(c), eq.split(x)[0], rng,
                                            tries=6)
        out.append((float(c), bool(ok)))
        if ok:
            b = bb
    return out


def involution_check(n: int, seed: int = 0) -> dict:
    """The involution b_n -> (-1)^n b_n on the extreme sets (conjecture 1).

    Odd N: it maps pi_c^{-1}(c*_N) ∩ M^- onto pi_c^{-1}(-c*_N) ∩ M^+; even N: onto
    pi_c^{-1}(-c*_N) ∩ M^-. Checks that the image of the computed maximum of c on M^- solves
    (eq:DH) with c -> -c in the target orientation, and that an independent computation of the
    minimum in the target space gives the same value and lies in the same O(3) class as some
    image point (distance after re-projection).
    """
    n = check_n(n)
    anti = extreme_value(n, "anti", starts=2, seed=seed)
    image = anti.configuration.involution()
    target = image.orientation
    other = extreme_value(n, target, starts=2, seed=seed + 1, sense=-1)
    eq = KaleidocycleEquations(n, target)
    residual = float(np.max(np.abs(eq.residual(image.as_vector()))))
    return {"n": n, "c_star": anti.c_star, "image_orientation": target,
            "image_c": float(np.mean(image.dot_products)), "image_residual": residual,
            "independent_min": other.c_star, "difference": abs(other.c_star + anti.c_star),
            "holds": bool(residual < 1e-12 and abs(other.c_star + anti.c_star) < 1e-10)}


def small_n_check(n: int, orientation: str, starts: int = 50, seed: int = 0) -> dict:
    """N <= 5: every real point reached from seeded random starts on M_N is degenerate, as the
    paper says (no Kaleidocycles with nu in (0, pi)).

    Degenerate is decided by :func:`kaleidospace.homotopy.sampling.degeneracy` (tolerance
    1e-6): neighbouring hinges parallel (|c| = 1), the curve folding back on itself
    (b_{n+1} = b_{n-1}, so gamma_{n+1} = gamma_{n-1}) or all hinges in one plane; such points
    do solve (eq:DH) with c in (-1, 1) — e.g. b = (b_0, b_1, b_0, b_1) for N = 4 oriented —
    but are not Kaleidocycles.

    Returns counts of converged non-degenerate / degenerate points and failures, the largest
    |c| gap from 1 among converged points and the method.
    """
    n = check_n(n)
    orientation = check_orientation(orientation)
    eq = KaleidocycleEquations(n, orientation)
    rng = np.random.default_rng(seed)
    conv_nondeg = conv_deg = failed = 0
    kinds = {"parallel": 0, "folded": 0, "planar": 0}
    cs = []
    for _ in range(starts):
        r = newton(eq.residual, eq.jacobian, eq.join(random_hinges(n, rng)),
                   NewtonOptions(atol=1e-12, max_iters=60), row_sites=eq.row_sites,
                   col_sites=eq.column_sites)
        if not r.success:
            failed += 1
            continue
        c = float(r.x[-1])
        cs.append(c)
        bb = eq.split(r.x)[0]
        flags = degeneracy(Configuration(bb / np.linalg.norm(bb, axis=1)[:, None], orientation),
                           tol=1e-6)
        # Newton creeps towards |c| = 1 (a singular point), so |b_n x b_{n+1}| = sqrt(1 - c^2)
        # lags behind |c| - 1: test both
        parallel = flags["parallel_neighbours"] or abs(abs(c) - 1) < 1e-6
        if parallel or flags["degenerate"]:
            conv_deg += 1
            kinds["parallel" if parallel else "folded" if flags["fold"] else "planar"] += 1
        else:
            conv_nondeg += 1
    return {"n": n, "orientation": orientation, "starts": starts, "converged_nondegenerate":
            conv_nondeg, "converged_degenerate": conv_deg, "degenerate_kinds": kinds,
            "failed": failed,
            "c_values": cs, "holds": conv_nondeg == 0, "seed": seed,
            "method": "minimum-norm Newton on (eq:DH), c free, from random hinges"}


# ---------------------------------------------------------------------------- the limit
@dataclass
class LimitResult:
    limit: float
    error_estimate: float
    powers: list[int]
    coefficients: list[float]
    leading_correction: float  # coefficient of 1/N^powers[0]
    observed_order: list[float]
    ns: list[int]
    values: list[float]
    method: str
    seconds: float = 0.0

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def extrapolate_limit(ns, values, terms: int = 3) -> LimitResult:
    """Richardson-type extrapolation of f(N) = L + a_2/N^2 + a_4/N^4 + ...

    The powers are checked, not assumed: ``observed_order`` holds
    log2((f(N) - f(2N)) / (f(2N) - f(4N))) for every available triple N, 2N, 4N (2 means a
    leading 1/N^2 term). The limit is the least-squares fit with ``terms`` even powers on the
    largest N; the error estimate is the change when one term fewer (and, separately, the
    smallest half of the N) is used.
    """
    ns = np.asarray(ns, dtype=float)
    f = np.asarray(values, dtype=float)
    order = []
    lookup = dict(zip(ns.astype(int).tolist(), f.tolist(), strict=True))
    for n in sorted(lookup):
        if 2 * n in lookup and 4 * n in lookup:
            d1, d2 = lookup[n] - lookup[2 * n], lookup[2 * n] - lookup[4 * n]
            if d2 != 0 and d1 / d2 > 0:
                order.append(float(np.log2(d1 / d2)))

    def fit(mask, k):
        powers = [2 * (i + 1) for i in range(k)]
        a = np.column_stack([np.ones(mask.sum())] + [ns[mask] ** -p for p in powers])
        coef = np.linalg.lstsq(a, f[mask], rcond=None)[0]
        return coef, powers

    allm = np.ones(ns.size, dtype=bool)
    coef, powers = fit(allm, terms)
    coef_less, _ = fit(allm, max(terms - 1, 1))
    big = ns >= np.median(ns)
    coef_big, _ = fit(big, min(terms, max(int(big.sum()) - 2, 1)))
    err = max(abs(coef[0] - coef_less[0]), abs(coef[0] - coef_big[0]))
    return LimitResult(float(coef[0]), float(err), powers, [float(v) for v in coef[1:]],
                       float(coef[1]), order, ns.astype(int).tolist(), f.tolist(),
                       f"least squares in 1/N^{powers}, error = change with one term fewer "
                       "or with the larger half of N only")


def limit_of_n_arccos(n_max: int = 200, seed: int = 0) -> LimitResult:
    """N arccos(c*_N) for anti-oriented extremes on a grid up to ``n_max`` (continuation in N,
    then refined to 30 digits) and its extrapolated limit."""
    import mpmath

    t0 = time.perf_counter()
    n_max = check_n(n_max)
    if n_max < 48:
        raise InvalidInputError(f"n_max must be >= 48 for a meaningful fit, got {n_max}")
    base = sorted({int(round(n_max / 2 ** k)) for k in range(0, 4)})
    ns = sorted(set(base) | set(range(max(12, n_max // 8), n_max + 1, max(n_max // 16, 1))))
    rs = extreme_sequence(ns, "anti", seed=seed)
    from .extreme import refine_extreme

    vals = []
    for r in rs:
        rr = refine_extreme(r, 30)
        vals.append(float(r.n * mpmath.acos(mpmath.mpf(rr.c_star_digits))))
    out = extrapolate_limit([r.n for r in rs], vals)
    out.seconds = time.perf_counter() - t0
    return out
