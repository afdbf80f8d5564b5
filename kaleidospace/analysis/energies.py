r"""Energy functionals of a Kaleidocycle (paper, section "Kinematic energy").

For the strip :math:`(\gamma, b)` of a configuration (Darboux curve of speed
:math:`\varepsilon`, eqn:Darboux_form, vertices :math:`\gamma_0..\gamma_{N-1}`, hinge
:math:`b_n` at :math:`\gamma_n`):

* elastic energy :math:`\mathcal E_e = \sum_{n=0}^{N-1} \kappa_n^2` (signed curvature angles of
  def:discrete_frenet_eq, from :func:`kaleidospace.analysis.frames.frame_from_hinges`; only
  :math:`\kappa^2` enters, so the global sign convention of :math:`\kappa` does not matter);
* twisting energy :math:`\mathcal E_t = \sum_{n=0}^{N-1} \nu_n^2` (constant on a fibre);
* dipole energy :math:`\mathcal E_d = 2 \sum_{i<j} \Big(\frac{\langle b_i, b_j\rangle}
  {|\gamma_i - \gamma_j|^3} - 3 \frac{\langle b_i, \gamma_i - \gamma_j\rangle
  \langle b_j, \gamma_i - \gamma_j\rangle}{|\gamma_i - \gamma_j|^5}\Big)`;
* Coulomb energy :math:`\mathcal E_c = 2 \sum_{i<j} |\gamma_i - \gamma_j|^{-\alpha}`;
* averaged hinge magnitude :math:`\mathcal E_a = \frac1N |\sum_{n=0}^{N-1} b_n|`.

The factors 2 and the sums over :math:`i < j` are the paper's (they equal the sums over all
ordered pairs :math:`i \ne j`). For an anti-oriented configuration :math:`b_n` is defined only up
to the sign change at the wrap (:math:`b_N = -b_0`), so :math:`\mathcal E_d` and
:math:`\mathcal E_a` depend on which index is called 0 (the paper states their near-constancy
for the oriented fibre :math:`\pi_c^{-1}(-c^*_N) \cap \mathcal M_N^+`); the other three do not.

Examples
--------
>>> import numpy as np
>>> from kaleidospace.moduli import Configuration
>>> t = 2 * np.pi * np.arange(8) / 8
>>> b = np.stack([0.6 * np.cos(t), 0.6 * np.sin(t), np.full(8, 0.8)], axis=1)
>>> e = energies(Configuration(b, "oriented"))
>>> bool(abs(e.average_hinge - 0.8) < 1e-12)
True
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..homotopy.extreme import extreme_value
from ..moduli.configuration import Configuration
from ..results import Result, Status
from .circle import trace_extreme_fibre
from .flows import flow_orbit
from .frames import frame_from_hinges

__all__ = ["EnergyResult", "EnergyVariation", "elastic_energy", "twisting_energy",
           "dipole_energy", "coulomb_energy", "average_hinge_magnitude", "energies",
           "energy_variation", "extreme_orbit_energies", "ENERGY_NAMES"]

ENERGY_NAMES = ("elastic", "twisting", "elastic_plus_twisting", "dipole", "coulomb",
                "average_hinge")


def _config(cfg: object) -> Configuration:
    if not isinstance(cfg, Configuration):
        raise InvalidInputError(f"expected a Configuration, got {type(cfg).__name__}")
    return cfg


def _vertices(cfg: Configuration, eps: float) -> np.ndarray:
    if not (eps > 0 and np.isfinite(eps)):
        raise InvalidInputError(f"eps must be a positive number, got {eps!r}")
    return cfg.curve(eps)[:-1]


def _pairs(g: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Index arrays (i, j), i < j, and the differences gamma_i - gamma_j."""
    i, j = np.triu_indices(g.shape[0], k=1)
    return i, j, g[i] - g[j]


def elastic_energy(cfg: Configuration) -> float:
    r""":math:`\mathcal E_e = \sum_n \kappa_n^2` (Kinematic energy; kappa from
    def:discrete_frenet_eq / def:angle)."""
    cfg = _config(cfg)
    kappa = frame_from_hinges(cfg.hinges, cfg.orientation).curvature_angle
    return float(np.sum(kappa ** 2))


def twisting_energy(cfg: Configuration) -> float:
    r""":math:`\mathcal E_t = \sum_n \nu_n^2`, :math:`\nu_n = \arccos\langle b_{n-1},
    b_n\rangle` (def:angle)."""
    cfg = _config(cfg)
    nu = np.arccos(np.clip(cfg.dot_products, -1.0, 1.0))
    return float(np.sum(nu ** 2))


def dipole_energy(cfg: Configuration, eps: float = 1.0) -> float:
    r"""Dipole energy :math:`\mathcal E_d` (Kinematic energy), hinge :math:`b_i` at
    :math:`\gamma_i`, speed ``eps``; vectorised over the N(N-1)/2 pairs."""
    cfg = _config(cfg)
    return _dipole(cfg.hinges, _pairs(_vertices(cfg, eps)))


def _dipole(b: np.ndarray, pairs: tuple[np.ndarray, np.ndarray, np.ndarray]) -> float:
    i, j, d = pairs
    r2 = np.einsum("ij,ij->i", d, d)
    if np.any(r2 == 0):
        raise InvalidInputError("two vertices of the curve coincide: the dipole energy is "
                                "undefined")
    r = np.sqrt(r2)
    bb = np.einsum("ij,ij->i", b[i], b[j])
    bid = np.einsum("ij,ij->i", b[i], d)
    bjd = np.einsum("ij,ij->i", b[j], d)
    return float(2.0 * np.sum(bb / r ** 3 - 3.0 * bid * bjd / r ** 5))


def coulomb_energy(cfg: Configuration, alpha: float = 1.0, eps: float = 1.0) -> float:
    r"""Coulomb energy :math:`\mathcal E_c = 2\sum_{i<j} |\gamma_i - \gamma_j|^{-\alpha}`,
    :math:`\alpha > 0` (Kinematic energy)."""
    cfg = _config(cfg)
    _check_alpha(alpha)
    return _coulomb(_pairs(_vertices(cfg, eps)), alpha)


def _check_alpha(alpha: float) -> None:
    if not (alpha > 0 and np.isfinite(alpha)):
        raise InvalidInputError(f"alpha must be a positive number, got {alpha!r}")


def _coulomb(pairs: tuple[np.ndarray, np.ndarray, np.ndarray], alpha: float) -> float:
    r = np.linalg.norm(pairs[2], axis=1)
    if np.any(r == 0):
        raise InvalidInputError("two vertices of the curve coincide: the Coulomb energy is "
                                "undefined")
    return float(2.0 * np.sum(r ** (-float(alpha))))


def average_hinge_magnitude(cfg: Configuration) -> float:
    r""":math:`\mathcal E_a = |\sum_{n=0}^{N-1} b_n| / N` (Kinematic energy)."""
    cfg = _config(cfg)
    return float(np.linalg.norm(cfg.hinges.sum(axis=0)) / cfg.n)


@dataclass
class EnergyResult(Result):
    """All energies of one configuration (speed ``eps``, Coulomb exponent ``alpha``);
    ``residual`` is the configuration's max residual of (eq:DH)."""

    n: int
    orientation: str
    elastic: float
    twisting: float
    elastic_plus_twisting: float
    dipole: float
    coulomb: float
    average_hinge: float
    alpha: float
    eps: float
    residual: float
    method: str = field(default="paper formulas (Kinematic energy); kappa from "
                                "frames.frame_from_hinges (signed, hinge convention)",
                        kw_only=True)


def energies(cfg: Configuration, alpha: float = 1.0, eps: float = 1.0) -> EnergyResult:
    """The five energies of the Kinematic energy section (and E_e + E_t) of ``cfg``."""
    cfg = _config(cfg)
    _check_alpha(alpha)
    ee, et = elastic_energy(cfg), twisting_energy(cfg)
    pairs = _pairs(_vertices(cfg, eps))     # the curve and its pairs once, for both energies
    return EnergyResult(cfg.n, cfg.orientation, ee, et, ee + et, _dipole(cfg.hinges, pairs),
                        _coulomb(pairs, alpha), average_hinge_magnitude(cfg),
                        float(alpha), float(eps), cfg.max_residual, status=Status.SUCCESS)


@dataclass
class EnergyVariation(Result):
    r"""Range of each energy along a sequence of configurations (an orbit).

    ``stats[name] = {'min', 'max', 'mean', 'relative_variation'}`` with
    relative variation :math:`(\max - \min) / |\text{mean}|` (inf when the mean vanishes);
    ``source`` says where the configurations came from (and ``status`` whether that
    computation succeeded, e.g. whether the traced loop closed).
    """

    n: int
    orientation: str
    points: int
    stats: dict
    alpha: float
    eps: float
    max_residual: float
    source: str = ""

    def relative_variation(self, name: str) -> float:
        return float(self.stats[name]["relative_variation"])


def energy_variation(configurations: Iterable[Configuration], alpha: float = 1.0,
                     eps: float = 1.0, source: str = "",
                     status: Status = Status.SUCCESS) -> EnergyVariation:
    """min / max / mean / relative variation of every energy over ``configurations``.

    Examples
    --------
    >>> loop = trace_extreme_fibre(7, "anti")
    >>> v = energy_variation(loop.configurations)
    >>> v.relative_variation("twisting") < 1e-12
    True
    """
    cfgs = [_config(c) for c in configurations]
    if not cfgs:
        raise InvalidInputError("energy_variation needs at least one configuration")
    if len({(c.n, c.orientation) for c in cfgs}) != 1:
        raise InvalidInputError("all configurations must have the same N and orientation")
    rows = [energies(c, alpha, eps) for c in cfgs]
    stats = {}
    for name in ENERGY_NAMES:
        v = np.array([getattr(r, name) for r in rows])
        mean = float(v.mean())
        spread = float(v.max() - v.min())
        stats[name] = {"min": float(v.min()), "max": float(v.max()), "mean": mean,
                       "relative_variation": spread / abs(mean) if mean != 0 else
                       (0.0 if spread == 0 else float("inf"))}
    return EnergyVariation(cfgs[0].n, cfgs[0].orientation, len(cfgs), stats, float(alpha),
                           float(eps), float(max(r.residual for r in rows)), source,
                           status=status, method="min / max / mean of energies() over the "
                                                 "configurations")


def extreme_orbit_energies(n: int, orientation: str = "anti", method: str = "trace",
                           alpha: float = 1.0, eps: float = 1.0, seed: int = 0,
                           samples: int = 200) -> EnergyVariation:
    r"""Energy variation along the orbit of an extreme Kaleidocycle (Kinematic energy).

    ``method='trace'``: the points of the traced extreme fibre
    (:func:`kaleidospace.analysis.circle.trace_extreme_fibre`, a loop modulo O(3));
    ``method='flow'``: one period of the semi-discrete sine-Gordon / mKdV flow from the extreme
    configuration (:func:`kaleidospace.analysis.flows.flow_orbit`, ``samples`` points). By
    conjecture 1.2/1.3 both are the same circle.
    """
    if method == "trace":
        loop = trace_extreme_fibre(n, orientation, seed=seed)
        cfgs, status = loop.configurations, loop.status
        src = f"trace_extreme_fibre ({loop.status.value}, {loop.points} points)"
    elif method == "flow":
        ext = extreme_value(n, orientation, starts=2, seed=seed)
        orbit = flow_orbit(ext.configuration, samples_per_period=samples)
        cfgs = orbit.configurations()
        status = Status.SUCCESS if orbit.period is not None else Status.PARTIAL
        src = f"flow_orbit ({orbit.equation}, period {orbit.period})"
    else:
        raise InvalidInputError(f"method must be 'trace' or 'flow', got {method!r}")
    return energy_variation(cfgs, alpha=alpha, eps=eps, source=src,
                            status=Status.SUCCESS if status.is_success else Status.PARTIAL)
