r"""The isoperimetric, torsion-preserving flows of Kaleidocycles: semi-discrete mKdV and
semi-discrete sine-Gordon (paper, sec:isoperimetric and sec:motion_kaleidocycle).

The package's one flow integrator, in four modules:

* :mod:`.wsystem` -- the periodic w system (condition:kappa_psi1 / kappa_psi2), its closed form
  and the gauge of its singular cases;
* :mod:`.integrator` -- the velocities (prop1 / prop2), the right-hand side (:class:`FlowField`)
  and the DOP853 integration with the drift of every invariant (:func:`integrate_flow`);
* :mod:`.orbits` -- periods and returns modulo O(3) and relabellings, distances to an orbit;
* :mod:`.comparison` -- mKdV versus sine-Gordon, the flow versus the fibre's tangent and
  versus the traced fibre.

Everything public is importable from here.
"""

from .comparison import (
    FibreTangentComparison,
    OrbitComparison,
    TraceComparison,
    compare_flows,
    fibre_tangent_comparison,
    orbit_vs_trace,
)
from .integrator import (
    ATOL_RANGE,
    EQUATIONS,
    RTOL_RANGE,
    SOLVABILITY_TOL,
    DeformationW,
    FlowField,
    FlowResult,
    FlowVelocity,
    SingularDeformationError,
    WSystem,
    check_equation,
    check_flow_tolerances,
    check_rho,
    default_equation,
    deformation_w,
    dense_trajectory,
    flow_configuration,
    flow_velocity,
    integrate_flow,
    is_singular,
    kappa_rate,
    w_system_matrix,
)
from .orbits import (
    OrbitDistance,
    PeriodResult,
    closest_return,
    distance_to_orbit,
    distances_to_orbit,
    flow_orbit,
    orbit_period,
    shifted_hinges,
)

__all__ = [
    "EQUATIONS", "SOLVABILITY_TOL", "SingularDeformationError", "DeformationW", "FlowVelocity",
    "FlowResult", "FlowField", "check_equation", "default_equation", "is_singular",
    "w_system_matrix", "deformation_w", "kappa_rate", "flow_velocity", "flow_configuration",
    "integrate_flow", "dense_trajectory", "PeriodResult", "OrbitDistance", "shifted_hinges",
    "closest_return", "orbit_period", "flow_orbit", "distance_to_orbit", "distances_to_orbit",
    "OrbitComparison",
    "FibreTangentComparison", "TraceComparison", "compare_flows", "fibre_tangent_comparison",
    "orbit_vs_trace", "check_flow_tolerances", "check_rho", "RTOL_RANGE", "ATOL_RANGE", "WSystem",
]
