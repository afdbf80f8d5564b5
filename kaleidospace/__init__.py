"""kaleidospace: configuration spaces of Kaleidocycles by numerical algebraic geometry.

Layers (data flows one way): :mod:`kaleidospace.moduli` (what the space is),
:mod:`kaleidospace.homotopy` (how to move on it), :mod:`kaleidospace.analysis` (what we learn).
"""

from .errors import (
                     ConvergenceError,
                     GaugeError,
                     InconsistentTorsionError,
                     InvalidInputError,
                     KaleidospaceError,
)
from .lazy import lazy_attributes

# imported on first use: the command line's start (and its worker pool) does not wait for numpy
# and scipy, and the symbolic system (sympy) is imported only when asked for
__getattr__, __dir__ = lazy_attributes(__name__, {
    "Configuration": ".moduli", "KaleidocycleEquations": ".moduli",
    "KaleidocycleSystem": ".moduli.system",
    **{sub: f".{sub}" for sub in ("moduli", "numerics", "homotopy", "analysis", "certify",
                                  "viz", "cli", "results", "fileio", "workers")}}, globals())

__version__ = "0.1.0"

__all__ = ["Configuration", "KaleidocycleEquations", "KaleidocycleSystem", "KaleidospaceError",
           "InvalidInputError", "GaugeError", "InconsistentTorsionError", "ConvergenceError",
           "__version__"]
