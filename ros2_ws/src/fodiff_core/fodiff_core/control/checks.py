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


def check_law_params(law: Any, value: Any) -> tuple[tuple[str, float], ...]:
    """Return a control law's own parameters as ``(identifier, finite float)`` pairs, each
    name once, or raise ParameterError (also when the law's name ``law`` is no string)."""
    if not isinstance(law, str):
        raise ParameterError(f"law = {law!r} is not a law's name")
    name = "law_params"
    pairs = tuple(value) if isinstance(value, (tuple, list)) else None
    if pairs is None or not all(isinstance(pair, tuple) and len(pair) == 2 for pair in pairs):
        raise ParameterError(f"{name} = {value!r} is not (name, value) pairs")
    names = [pair[0] for pair in pairs]
    for key, number in pairs:
        if not (isinstance(key, str) and key.isidentifier()):
            raise ParameterError(f"{name}: {key!r} is not a parameter name (a Python identifier)")
        if isinstance(number, bool) or not isinstance(number, (int, float)):
            raise ParameterError(f"{name}: {key} = {number!r} is not a real number")
        if not math.isfinite(number):
            raise ParameterError(f"{name}: {key} = {number!r} is not finite")
        if names.count(key) > 1:
            raise ParameterError(f"{name}: {key!r} is given {names.count(key)} times")
    return tuple((key, float(number)) for key, number in pairs)
