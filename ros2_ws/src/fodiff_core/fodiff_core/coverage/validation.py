"""Validation of the arrays the coverage functions receive (points, robots, radii, weights)."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from fodiff_core.errors import ParameterError, check_real

FloatArray = npt.NDArray[np.float64]


def _float_array(name: str, value: Any) -> FloatArray:
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} = {value!r} is not an array of real numbers") from None


def as_positions(name: str, value: Any, *, in_square: bool = False) -> FloatArray:
    """Return ``value`` as a finite ``(m, 2)`` float64 array with ``m >= 1``.

    With ``in_square`` every row must also lie in the closed unit square [0, 1]^2.
    """
    array = _float_array(name, value)
    if array.ndim != 2 or array.shape[1] != 2 or array.shape[0] < 1:
        raise ParameterError(f"{name} has shape {array.shape}; expected (m, 2) with m >= 1")
    if not np.isfinite(array).all():
        raise ParameterError(f"{name} holds non-finite values; allowed range (-inf, inf)^2")
    if in_square and not ((array >= 0.0) & (array <= 1.0)).all():
        raise ParameterError(f"{name} holds points outside the allowed range [0.0, 1.0]^2")
    return array


def as_nonnegative(name: str, value: Any, n: int) -> FloatArray:
    """Return a scalar or an ``(n,)`` array of finite values >= 0 as an ``(n,)`` float64 array."""
    array = _float_array(name, value)
    if array.ndim == 0:
        return np.full(n, check_real(name, float(array), low=0.0))
    if array.shape != (n,):
        raise ParameterError(f"{name} has shape {array.shape}; expected () or ({n},)")
    if not (np.isfinite(array) & (array >= 0.0)).all():
        raise ParameterError(f"{name} holds values outside the allowed range [0.0, inf)")
    return array


def as_values(name: str, value: Any, n: int) -> FloatArray:
    """Return ``n`` finite values (any shape of size ``n``, read row-major) as an ``(n,)`` array."""
    array = _float_array(name, value).reshape(-1)
    if array.shape != (n,):
        raise ParameterError(f"{name} has {array.size} values; expected {n}")
    if not np.isfinite(array).all():
        raise ParameterError(f"{name} holds non-finite values; allowed range (-inf, inf)")
    return array
