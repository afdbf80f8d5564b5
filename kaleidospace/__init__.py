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
from .moduli import Configuration, KaleidocycleEquations
from .numerics.lazy import lazy_attributes

# the symbolic system (sympy) is imported on first use
__getattr__, __dir__ = lazy_attributes(__name__, {"KaleidocycleSystem": ".moduli.system"},
                                       globals())

__version__ = "0.1.0"

__all__ = ["Configuration", "KaleidocycleEquations", "KaleidocycleSystem", "KaleidospaceError",
           "InvalidInputError", "GaugeError", "InconsistentTorsionError", "ConvergenceError",
           "__version__"]
