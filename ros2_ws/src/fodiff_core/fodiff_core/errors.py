"""Domain errors of fodiff_core and the checks that raise them.

Every check names the parameter, the value it got and the range it allows, so a user can
fix a bad YAML file or constructor call without reading the code.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


class FodiffError(Exception):
    """Base class of every error fodiff_core raises on purpose."""


class ParameterError(FodiffError, ValueError):
    """A parameter is missing, of the wrong type, or outside its allowed range."""


class StepOrderError(FodiffError, RuntimeError):
    """A stepping object was driven out of its order.

    It got data for another step, or its calls came in the wrong order (a robot: control at
    t_k, then advance; the step objects: the lockstep protocol of docs/architecture.md).
    """


def _interval(low: float | None, high: float | None, low_open: bool, high_open: bool) -> str:
    left = "(" if low_open or low is None else "["
    right = ")" if high_open or high is None else "]"
    lo = "-inf" if low is None else repr(low)
    hi = "inf" if high is None else repr(high)
    return f"{left}{lo}, {hi}{right}"


def check_real(
    name: str,
    value: Any,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """Return ``value`` as a finite float inside the given interval, or raise ParameterError.

    ``low_open``/``high_open`` make the bound strict. The message names the parameter,
    its value and the allowed interval, e.g. ``alpha = 1.5 is outside the allowed range (0, 1)``.
    """

    def refused(reason: str) -> ParameterError:  # the interval is written only on failure
        allowed = _interval(low, high, low_open, high_open)
        return ParameterError(f"{name} = {value!r} {reason} {allowed}")

    if isinstance(value, bool) or not isinstance(value, (int, float)):
        if not (isinstance(value, np.generic) and np.issubdtype(type(value), np.number)):
            raise refused("is not a real number; allowed range")
        value = value.item()
    number = float(value)
    if not math.isfinite(number):
        raise refused("is not finite; allowed range")
    too_low = low is not None and (number <= low if low_open else number < low)
    too_high = high is not None and (number >= high if high_open else number > high)
    if too_low or too_high:
        raise refused("is outside the allowed range")
    return number


def check_int(name: str, value: Any, *, low: int | None = None, high: int | None = None) -> int:
    """Return ``value`` as an int inside ``[low, high]``, or raise ParameterError."""

    def refused(reason: str) -> ParameterError:
        return ParameterError(f"{name} = {value!r} {reason} {_interval(low, high, False, False)}")

    if isinstance(value, bool) or not isinstance(value, int):
        if not isinstance(value, np.integer):
            raise refused("is not an integer; allowed range")
        value = int(value)
    if (low is not None and value < low) or (high is not None and value > high):
        raise refused("is outside the allowed range")
    return int(value)


def check_band(name: str, band: Any, high: float = math.inf) -> tuple[float, float]:
    """Return a frequency band as the pair ``(w_low, w_high)``, ``0 < w_low < w_high < high``.

    The message names ``name``, or ``name[0]``/``name[1]`` for a bad entry, e.g.
    ``band[1] = 400.0 is outside the allowed range (1.0, 314.159...)``.
    """
    if not isinstance(band, (tuple, list)) or len(band) != 2:
        raise ParameterError(
            f"{name} = {band!r} is not a pair (w_low, w_high) with 0 < w_low < w_high < {high!r}"
        )
    w_low = check_real(f"{name}[0]", band[0], low=0.0, low_open=True)
    w_high = check_real(
        f"{name}[1]", band[1], low=w_low, high=high, low_open=True, high_open=True
    )
    return w_low, w_high


def check_finite_array(name: str, array: np.ndarray, allowed: str) -> None:
    """Raise ParameterError naming the first non-finite entry of ``array`` and its index."""
    finite = np.isfinite(array)
    if not finite.all():
        index = tuple(int(i) for i in np.argwhere(~finite)[0])
        raise ParameterError(
            f"{name} has the non-finite value {float(array[index])!r} at index {index}; "
            f"allowed: {allowed}"
        )


def check_choice(name: str, value: Any, choices: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``choices``, or raise ParameterError listing them."""
    if value not in choices:
        raise ParameterError(f"{name} = {value!r} is not one of {', '.join(map(repr, choices))}")
    return str(value)
