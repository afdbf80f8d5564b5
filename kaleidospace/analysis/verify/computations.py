r"""The computations behind the verdicts of :mod:`kaleidospace.analysis.verify`, one per check.

The sweep kind ``verify.item`` (:func:`verify_task`, registered at import) runs one check for
one N:

* ``anti_fibre`` (:func:`anti_fibre_evidence`): the circle test and the involution of
  conjecture 1 (:func:`kaleidospace.analysis.circle.circle_test`), the three local dimensions
  at :math:`\pm c^*_N`, the sine-Gordon orbit against the traced loop (conjecture 2), twisting
  numbers (conjecture 4) and energies along the loop;
* ``oriented_fibre`` (:func:`oriented_fibre_evidence`, odd N): the minimum :math:`-c^*_N` on
  :math:`\mathcal M_N^+`: dimensions, the mKdV orbit against the traced fibre with
  :math:`\sum\kappa` along it, mKdV versus sine-Gordon (conjecture 3), energies and twisting
  numbers along the orbit;
* ``image`` (:func:`kaleidospace.homotopy.images.image_interval`) and ``small_n``
  (:func:`kaleidospace.homotopy.images.small_n_check`);
* ``critical`` (:func:`critical_circles_evidence`): the critical circles of c on
  :math:`\mathcal M_N^{orientation}` from a short seeded search
  (:data:`VERIFY_CRITICAL_SEARCH`: the extreme starts and one (j, m) torus-curve shape per
  (j, m), m <= 5; :func:`kaleidospace.analysis.critical.critical_set`), as a
  :class:`~kaleidospace.analysis.tables.critical.CriticalValuesResult`. The complete search of
  the README's table (``benchmarks/critical_table.py``) finds more circles; this one is sized
  to keep ``verify`` fast.

Every check returns a typed result; a part that raised is recorded in the result's
``problems`` (part -> reason) and its field left None, so the verdict reads "not computed" with
the reason instead of failing the whole item.

Examples
--------
>>> t = twist_sample([], "nothing")
>>> t.status.value, t.values
('not_computed', [])
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...errors import InvalidInputError, KaleidospaceError
from ...homotopy.dimension import LocalDimensions, local_dimensions
from ...homotopy.extreme import extreme_value
from ...homotopy.images import ImageInterval, SmallNResult, image_interval, small_n_check
from ...moduli.configuration import Configuration
from ...results import Result, Status
from ..circle import (
    CircleTestResult,
    FibreLoop,
    circle_test,
    distance_to_loop,
    trace_extreme_fibre,
)
from ..collision import configuration_clearances
from ..energies import EnergyVariation, energy_variation
from ..flows import OrbitComparison, compare_flows, distances_to_orbit, flow_orbit
from ..frames import frame_from_hinges
from ..sweep import SweepItem, register_task
from ..tables.critical import CriticalValuesResult, critical_values_item, critical_values_task
from ..topology import twisting_number

__all__ = ["TwistSample", "OrbitOnLoop", "MotionClearance", "AntiFibreEvidence",
           "OrientedFibreEvidence", "CHECKS", "CHECK_TYPES", "twist_sample",
           "motion_clearance_sample", "anti_fibre_evidence", "oriented_fibre_evidence",
           "critical_circles_evidence", "VERIFY_CRITICAL_SEARCH", "verify_task"]

#: the checks of ``verify.item`` and their result types
CHECKS = ("anti_fibre", "oriented_fibre", "image", "small_n", "critical")

#: the critical-circle search of ``verify`` (parameters of
#: :func:`~kaleidospace.analysis.tables.critical.critical_values_item`)
VERIFY_CRITICAL_SEARCH = {"starts": 0, "families": ("extreme", "torus"), "torus_max_m": 5,
                          "torus_shapes_per": 1, "images": False}

#: the errors a part of a check may raise and still be reported (not a bug of the check)
_REPORTED = (KaleidospaceError, ArithmeticError, np.linalg.LinAlgError, ValueError)


@dataclass
class TwistSample(Result):
    """Twisting numbers at sampled configurations (``source`` says which):
    ``values`` and the largest distance of the linking-number route to its integer."""

    values: list[int]
    max_integer_error: float | None
    source: str


def twist_sample(configurations: Sequence[Configuration], source: str) -> TwistSample:
    """:func:`kaleidospace.analysis.topology.twisting_number` at every configuration."""
    values, errs = [], []
    for cfg in configurations:
        t = twisting_number(cfg)
        values.append(int(t.twisting_number))
        errs.append(float(abs(t.twisting_number_linking - t.twisting_number)))
    return TwistSample(values, max(errs) if errs else None, source,
                       status=Status.SUCCESS if values else Status.NOT_COMPUTED,
                       method="analysis.topology.twisting_number")


@dataclass
class OrbitOnLoop(Result):
    """A flow orbit against a traced extreme loop, both modulo O(3) (conjectures 2 and 3).

    ``orbit_to_loop``: max over orbit samples of the distance to the loop (foot-point refined);
    ``loop_to_orbit``: max over loop samples of the distance to the orbit (None: not measured);
    ``sum_kappa_max`` (and modulo 2 pi): the largest |sum kappa| along the orbit (None: not
    measured); the period, return distance and the drift of the invariants of the orbit.
    """

    equation: str
    period: float | None
    return_distance: float | None
    drift: dict[str, float]
    orbit_to_loop: float
    loop_to_orbit: float | None
    orbit_samples: int
    loop_samples: int
    loop_closed: bool
    loop_real_dimension: int | None
    sum_kappa_max: float | None = None
    sum_kappa_max_mod_2pi: float | None = None


def _orbit_on_loop(start: Configuration, equation: str, loop: FibreLoop,
                   loop_to_orbit: bool, sum_kappa: bool) -> tuple[OrbitOnLoop, list]:
    """The flow orbit of ``start`` (one period, 48 samples) against ``loop``; also returns
    the orbit's configurations. Only the period is needed (not the returns modulo
    relabellings)."""
    orbit = flow_orbit(start, equation, samples_per_period=48, relabellings=False)
    ocfgs = orbit.configurations()
    o_to_loop = max(distance_to_loop(loop, c) for c in ocfgs[::3])
    picks = loop.configurations[:: max(1, loop.points // 8)]
    # one period and one trajectory for all picks (the orbit's period is flow_orbit's)
    l_to_o = (max(d.distance for d in distances_to_orbit(start, picks, equation,
                                                          t_max=orbit.period, samples=200))
              if loop_to_orbit and picks else None)
    sums = ([float(np.sum(frame_from_hinges(c.hinges, c.orientation).curvature_angle))
             for c in ocfgs[::6]] if sum_kappa else [])
    res = OrbitOnLoop(
        equation, orbit.period, orbit.return_distance, orbit.max_drift, float(o_to_loop),
        None if l_to_o is None else float(l_to_o), len(ocfgs[::3]),
        len(picks) if loop_to_orbit else 0, loop.closed, loop.real_dimension,
        max((abs(s) for s in sums), default=None),
        max((abs((s + np.pi) % (2 * np.pi) - np.pi) for s in sums), default=None),
        status=Status.SUCCESS if orbit.period is not None else Status.PARTIAL,
        message="" if orbit.period is not None else "the orbit did not return",
        method=f"{orbit.method} (flow_orbit, one period) vs circle.distance_to_loop"
               + (" and flows.distance_to_orbit" if loop_to_orbit else ""))
    return res, ocfgs


@dataclass
class MotionClearance(Result):
    """Physical realisability along sampled configurations of a motion (default proportions of
    :mod:`kaleidospace.analysis.links`): the smallest link clearance over the samples, where
    (sample index and the pair of links), the smallest centre-polygon self-distance, and how
    many samples have colliding links. A sampled check (contacts between samples can be missed:
    :func:`kaleidospace.analysis.contact.motion_clearance` refines them)."""

    samples: int
    min_link_clearance: float
    at_sample: int
    closest_links: list[int] | None
    min_edge_distance: float
    colliding_samples: int

    derived = ("collision_free",)

    @property
    def collision_free(self) -> bool:
        return self.colliding_samples == 0 and self.min_link_clearance > 0


def motion_clearance_sample(configurations: Sequence[Configuration],
                            source: str) -> MotionClearance:
    """:func:`kaleidospace.analysis.collision.configuration_clearance` at every configuration
    (their link clearances computed together: :func:`~kaleidospace.analysis.collision.
    configuration_clearances`)."""
    cl = configuration_clearances(configurations, strip=False)
    if not cl:
        return MotionClearance(0, float("nan"), -1, None, float("nan"), 0,
                               status=Status.NOT_COMPUTED, message="no configurations")
    k = int(np.argmin([c.min_link_clearance for c in cl]))
    return MotionClearance(len(cl), float(cl[k].min_link_clearance), k, cl[k].closest_links,
                           float(min(c.min_edge_distance for c in cl)),
                           sum(not c.realisable for c in cl), status=Status.SUCCESS,
                           method=f"analysis.collision.configuration_clearance at {source}")


def _part(problems: dict[str, str], name: str, fn: Callable[[], Any]) -> Any:
    """fn(), or None with the reason recorded in ``problems[name]``."""
    try:
        return fn()
    except _REPORTED as exc:
        problems[name] = f"not computed: {type(exc).__name__}: {exc}"
        return None


@dataclass
class AntiFibreEvidence(Result):
    """Everything measured on the anti-oriented extreme fibre for one N (see the module
    docstring); ``problems`` maps a part left None to the reason."""

    n: int
    c_star: float
    circle: CircleTestResult | None
    dims_plus: LocalDimensions | None
    dims_minus: LocalDimensions | None
    sine_gordon: OrbitOnLoop | None
    twists: TwistSample | None
    energies: EnergyVariation | None
    motion_clearance: MotionClearance | None = None
    problems: dict[str, str] = field(default_factory=dict)


def anti_fibre_evidence(n: int, seed: int) -> AntiFibreEvidence:
    """Circle test, involution, dimensions at +-c*, the sine-Gordon orbit against the loop,
    twisting numbers and energies along the loop (anti-oriented extreme fibre)."""
    problems: dict[str, str] = {}
    ext = extreme_value(n, "anti", starts=2, seed=seed)
    if ext.configuration is None:
        raise InvalidInputError(f"no anti-oriented extreme for N = {n}: {ext.message}")
    cfg = ext.configuration
    ct = _part(problems, "circle", lambda: circle_test(n, "anti", starts=2, seed=seed,
                                                       extremes={seed: ext}))
    cfgs = ct.loop.configurations if ct is not None else []
    plus = _part(problems, "dims_plus", lambda: local_dimensions(cfg, seed=seed))
    minus = _part(problems, "dims_minus", lambda: local_dimensions(cfg.involution(), seed=seed))
    sg = twists = energy = clear = None
    if ct is not None:
        both = _part(problems, "sine_gordon",
                     lambda: _orbit_on_loop(cfg, "sine-gordon", ct.loop, True, False))
        sg, ocfgs = both if both is not None else (None, [])
        clear = _part(problems, "motion_clearance", lambda: motion_clearance_sample(
            ocfgs, "48 samples of one period of the sine-Gordon turning motion"))
        twists = _part(problems, "twists", lambda: twist_sample(
            cfgs[:: max(1, len(cfgs) // 12)], "points along the traced extreme loop"))
        energy = _part(problems, "energies", lambda: energy_variation(
            cfgs, source="traced extreme fibre (circle.trace_extreme_fibre)"))
    return AntiFibreEvidence(n, float(ext.c_star), ct, plus, minus, sg, twists, energy,
                             clear, problems,
                             status=Status.PARTIAL if problems else Status.SUCCESS,
                             message="; ".join(problems), seed=seed,
                             method="circle_test, local_dimensions, flow_orbit, "
                                    "twisting_number, energy_variation")


@dataclass
class OrientedFibreEvidence(Result):
    """Everything measured at the minimum -c*_N of c on M_N^+ for one odd N (see the module
    docstring); ``problems`` maps a part left None to the reason."""

    n: int
    c_star: float
    dims: LocalDimensions | None
    mkdv: OrbitOnLoop | None
    compare: OrbitComparison | None
    energies: EnergyVariation | None
    twists: TwistSample | None
    problems: dict[str, str] = field(default_factory=dict)


def oriented_fibre_evidence(n: int, seed: int) -> OrientedFibreEvidence:
    """Odd N: the minimum -c* on M+: dimensions, mKdV orbit vs the traced fibre, sum kappa,
    mKdV versus sine-Gordon, energies along the mKdV orbit, twisting numbers."""
    problems: dict[str, str] = {}
    ext = extreme_value(n, "oriented", starts=2, seed=seed)
    if ext.configuration is None:
        raise InvalidInputError(f"no oriented extreme for N = {n}: {ext.message}")
    cfg = ext.configuration
    dims = _part(problems, "dims", lambda: local_dimensions(cfg, seed=seed))
    # traced from ext's configuration: trace_extreme_fibre's own start would be this very
    # extreme_value(n, "oriented", starts=2, seed=seed)
    loop = _part(problems, "mkdv", lambda: trace_extreme_fibre(n, "oriented", seed=seed,
                                                                start=cfg))
    mk = ocfgs = None
    if loop is not None:
        both = _part(problems, "mkdv", lambda: _orbit_on_loop(cfg, "mkdv", loop, False, True))
        mk, ocfgs = both if both is not None else (None, None)
    # the mKdV period of the orbit above (the same orbit_period call) is not computed again
    cmp = _part(problems, "compare", lambda: compare_flows(
        cfg, samples=8, mkdv_period=mk.period if mk is not None else None))
    energy = twists = None
    if ocfgs:
        energy = _part(problems, "energies", lambda: energy_variation(
            ocfgs, source="mKdV orbit (flows.flow_orbit)"))
        twists = _part(problems, "twists", lambda: twist_sample(ocfgs[::8], "mKdV orbit"))
    else:
        problems.setdefault("energies", "not computed: no mKdV orbit")
        problems.setdefault("twists", "not computed: no mKdV orbit")
    return OrientedFibreEvidence(n, float(ext.c_star), dims, mk, cmp, energy, twists, problems,
                                 status=Status.PARTIAL if problems else Status.SUCCESS,
                                 message="; ".join(problems), seed=seed,
                                 method="local_dimensions, trace_extreme_fibre, flow_orbit, "
                                        "compare_flows, energy_variation, twisting_number")


def critical_circles_evidence(n: int, orientation: str, seed: int) -> CriticalValuesResult:
    """The critical circles of c on M_N^{orientation} found by the search
    :data:`VERIFY_CRITICAL_SEARCH` (the involution images are added by the verdict, at the
    level of values: :func:`~kaleidospace.analysis.tables.critical.critical_values_by_key`)."""
    item = critical_values_item(n, orientation, **VERIFY_CRITICAL_SEARCH)
    return critical_values_task(item, seed)


def verify_task(item: SweepItem, seed: int) -> Result:
    """Sweep kind ``verify.item``: one check (``params['check']``, one of :data:`CHECKS`) for
    one N (and orientation)."""
    check = item.params.get("check")
    n = int(item.n)
    if check == "anti_fibre":
        return anti_fibre_evidence(n, seed)
    if check == "oriented_fibre":
        return oriented_fibre_evidence(n, seed)
    if check == "image":
        return image_interval(n, str(item.orientation), starts=2, seed=seed, probes=3)
    if check == "critical":
        return critical_circles_evidence(n, str(item.orientation), seed)
    if check == "small_n":
        return small_n_check(n, str(item.orientation), starts=int(item.params.get("starts", 40)),
                             seed=seed)
    raise InvalidInputError(f"unknown verification check {check!r}; known: {', '.join(CHECKS)}")


#: the result type of each check (read back after the sweep with from_jsonable)
CHECK_TYPES: dict[str, type] = {"anti_fibre": AntiFibreEvidence,
                                "oriented_fibre": OrientedFibreEvidence,
                                "image": ImageInterval, "small_n": SmallNResult,
                                "critical": CriticalValuesResult}

register_task("verify.item", verify_task)
