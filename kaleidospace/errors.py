"""Exception types of kaleidospace.

Every error raised for bad input derives from :class:`KaleidospaceError`, which is also a
:class:`ValueError`, so ``except ValueError`` keeps working for callers who do not know the
library's own types.
"""

from __future__ import annotations


class KaleidospaceError(ValueError):
    """Base class of all kaleidospace errors."""


class InvalidInputError(KaleidospaceError):
    """An argument (N, orientation, c, an array) is not acceptable; the message names it."""


class GaugeError(KaleidospaceError):
    """A configuration cannot be put into the gauge (b_1 = +-b_0, i.e. c = +-1)."""


class InconsistentTorsionError(KaleidospaceError):
    """The inner products <b_n, b_{n+1}> of a configuration do not agree."""


class ConvergenceError(KaleidospaceError):
    """A numerical method did not reach its tolerance (only raised where a result object
    cannot carry the failure)."""
