"""Input checks shared by the whole library.

Each check either returns the normalised value or raises
:class:`~kaleidospace.errors.InvalidInputError` with a message that names the offending value.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from ..errors import InvalidInputError

ORIENTATIONS = ("oriented", "anti")
#: default tolerance on | |b_n| - 1 | accepted when a hinge array is validated
UNIT_TOL = 1e-8


def check_n(n: object, minimum: int = 3) -> int:
    """Return ``n`` as an int if it is an integer >= ``minimum``; raise otherwise."""
    if isinstance(n, bool) or not isinstance(n, numbers.Integral):
        if isinstance(n, float) and n.is_integer():
            raise InvalidInputError(f"N must be an integer, got the float {n!r}")
        raise InvalidInputError(f"N must be an integer >= {minimum}, got {n!r}")
    n = int(n)
    if n < minimum:
        raise InvalidInputError(f"N must be an integer >= {minimum}, got {n}")
    return n


def check_orientation(orientation: object) -> str:
    """Return the orientation name ('oriented' or 'anti'); accepts '+', '-', +1, -1."""
    aliases = {"oriented": "oriented", "+": "oriented", "+1": "oriented", "plus": "oriented",
               "anti": "anti", "anti-oriented": "anti", "-": "anti", "-1": "anti",
               "minus": "anti"}
    if isinstance(orientation, numbers.Integral) and not isinstance(orientation, bool):
        if orientation in (1, -1):
            return "oriented" if orientation == 1 else "anti"
    if isinstance(orientation, str) and orientation.lower() in aliases:
        return aliases[orientation.lower()]
    raise InvalidInputError(
        f"orientation must be 'oriented' (b_N = b_0) or 'anti' (b_N = -b_0), got {orientation!r}"
    )


def orientation_sign(orientation: str) -> int:
    """+1 for 'oriented', -1 for 'anti'."""
    return 1 if check_orientation(orientation) == "oriented" else -1


def check_c(c: object, name: str = "c") -> float:
    """Return ``c`` as a float in [-1, 1]; NaN, infinities and values outside raise."""
    try:
        value = float(c)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a real number in [-1, 1], got {c!r}") from None
    if math.isnan(value) or not -1.0 <= value <= 1.0:
        raise InvalidInputError(f"{name} must be a real number in [-1, 1], got {c!r}")
    return value


def check_hinges(b: object, n: int | None = None, unit_tol: float = UNIT_TOL) -> np.ndarray:
    """Validate a hinge array: shape (N, 3), finite, real, every row of unit length.

    Returns a float64 copy. ``unit_tol`` bounds | |b_n| - 1 |.
    """
    try:
        arr = np.array(b, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError("hinges must be a real array of shape (N, 3)") from None
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise InvalidInputError(f"hinges must have shape (N, 3), got shape {arr.shape}")
    if n is not None and arr.shape[0] != n:
        raise InvalidInputError(f"hinges must have shape ({n}, 3), got shape {arr.shape}")
    check_n(arr.shape[0])
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0, 0])
        raise InvalidInputError(f"hinge b_{bad} = {arr[bad].tolist()} is not finite")
    norms = np.linalg.norm(arr, axis=1)
    dev = np.abs(norms - 1.0)
    if np.any(dev > unit_tol):
        bad = int(np.argmax(dev))
        raise InvalidInputError(
            f"hinge b_{bad} has length {norms[bad]:.12g}, not 1 (tolerance {unit_tol:g})"
        )
    return arr


def check_vector(x: object, size: int, name: str = "x") -> np.ndarray:
    """Validate a flat real vector of the given size (finite entries)."""
    arr = np.asarray(x, dtype=float)
    if arr.shape != (size,):
        raise InvalidInputError(f"{name} must have shape ({size},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{name} has non-finite entries")
    return arr
