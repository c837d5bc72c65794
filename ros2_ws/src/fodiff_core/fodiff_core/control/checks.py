"""Validation of the vectors and bounds the controllers receive."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from fodiff_core.errors import ParameterError


def check_bound(name: str, value: Any) -> float:
    """Return a positive bound, ``inf`` meaning no limit, or raise ParameterError."""
    if isinstance(value, (int, float, np.floating)) and not isinstance(value, bool):
        number = float(value)
        if number == math.inf:
            return number
        if number > 0.0 and math.isfinite(number):
            return number
    raise ParameterError(f"{name} = {value!r} is outside the allowed range (0, inf] (inf = none)")


def check_point(name: str, value: Any, *, in_square: bool = False) -> np.ndarray:
    """Return ``value`` as a finite float64 2-vector, or raise ParameterError.

    With ``in_square`` the point must also lie in the closed unit square [0, 1]^2.
    """
    try:
        point = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} = {value!r} is not a real 2-vector") from None
    if point.shape != (2,):
        raise ParameterError(f"{name} = {value!r} has shape {point.shape}, expected (2,)")
    # Two Python floats: every robot checks points every step, and numpy's reductions over
    # two entries cost ten times more.
    x, y = point.tolist()
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ParameterError(f"{name} = {value!r} is not finite; allowed range (-inf, inf)^2")
    if in_square and not (0.0 <= x <= 1.0 and 0.0 <= y <= 1.0):
        raise ParameterError(f"{name} = {value!r} is outside the allowed range [0.0, 1.0]^2")
    return point
