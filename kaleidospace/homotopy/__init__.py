"""How to move on the space: correctors, trackers, curve tracing, sampling, witness sets,
local dimension and the boundary of pi_c."""

from .newton import NewtonCode, NewtonOptions, NewtonResult, newton

__all__ = ["NewtonCode", "NewtonOptions", "NewtonResult", "newton"]
