"""How to move on the space: correctors, trackers, curve tracing, sampling, witness sets,
local dimension and the boundary of pi_c (extreme values, images).

One concept per module (after HomotopyContinuation.jl): :mod:`.newton` (correctors),
:mod:`.linalg` (O(N) structured solves), :mod:`.projection` (onto M_N or a fibre),
:mod:`.systems`, :mod:`.homotopies`, :mod:`.predictors`, :mod:`.tracker`, :mod:`.tracing`,
:mod:`.monodromy`, :mod:`.witness`, :mod:`.sampling`, :mod:`.dimension`, :mod:`.kkt`,
:mod:`.extreme`, :mod:`.images`, :mod:`.mobility` (general linkages).
"""

from ..lazy import lazy_attributes
from .dimension import (
                        complex_local_dimension,
                        local_dimensions,
                        real_local_dimension,
                        zariski_dimension,
)
from .extreme import ExtremeResult, extreme_value, refine_extreme
from .images import image_interval, involution_check, limit_of_n_arccos
from .newton import NewtonCode, NewtonOptions, NewtonResult, newton
from .projection import ProjectionResult, project, project_configuration
from .sampling import fibre_random_walk, sample_fibre
from .tracing import TraceResult, trace_curve

# general linkages (sympy, networkx) and the complex homotopy machinery (sympy) on first use
__getattr__, __dir__ = lazy_attributes(__name__, {
    "mobility": ".mobility", "solve_state": ".mobility", "PathResult": ".tracker",
    "ReturnCode": ".tracker", "TrackerOptions": ".tracker", "solve_total_degree": ".tracker",
    "track": ".tracker", "WitnessSet": ".witness", "witness_set": ".witness"}, globals())

__all__ = [
    "NewtonCode", "NewtonOptions", "NewtonResult", "newton", "ExtremeResult",
    "extreme_value", "refine_extreme", "image_interval", "involution_check",
    "limit_of_n_arccos", "sample_fibre", "fibre_random_walk", "local_dimensions", "mobility",
    "solve_state", "project", "project_configuration", "ProjectionResult",
    "zariski_dimension", "complex_local_dimension", "real_local_dimension", "trace_curve",
    "TraceResult", "track", "solve_total_degree", "PathResult", "ReturnCode", "TrackerOptions",
    "witness_set", "WitnessSet",
]
