"""Validation of the samples and shapes streaming operators receive."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fodiff_core.errors import ParameterError, check_finite_array, check_int


def check_shape(name: str, shape: object) -> tuple[int, ...]:
    """Return ``shape`` as a tuple of positive ints, or raise ParameterError."""
    if isinstance(shape, (int, np.integer)) and not isinstance(shape, bool):
        shape = (shape,)
    if not isinstance(shape, tuple):
        raise ParameterError(f"{name} = {shape!r} is not a tuple of positive integers")
    return tuple(check_int(f"{name}[{i}]", size, low=1) for i, size in enumerate(shape))


def as_sample(owner: str, value: ArrayLike, shape: tuple[int, ...]) -> NDArray[np.float64]:
    """Return a float64 copy of ``value`` with exactly ``shape`` and finite entries.

    Args:
        owner: the operator input, e.g. ``"CaputoL1.update(sample)"``, named in errors.
        value: the sample.
        shape: the shape the operator was built for.

    Raises:
        ParameterError: wrong shape, not numeric, or a NaN/inf entry.
    """
    try:
        sample = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ParameterError(
            f"{owner} = {value!r} is not a real array; allowed: finite reals of shape {shape}"
        ) from err
    if sample.shape != shape:
        raise ParameterError(
            f"{owner} has shape {sample.shape}; allowed: the operator's shape {shape}"
        )
    check_finite_array(owner, sample, f"finite reals of shape {shape}")
    return sample
