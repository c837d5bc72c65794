"""What the streaming operators share: the step index, the last value, and the implicit
derivative's ``update`` built on its ``c0``, ``memory()`` and ``commit``."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .samples import as_sample

FloatArray = NDArray[np.float64]


class StreamingOperator:
    """One sample per step from t_0 = 0; subclasses set ``_shape``, ``_step``, ``_value``."""

    _shape: tuple[int, ...]
    _step: int
    _value: FloatArray

    @property
    def step(self) -> int:
        """Index k of the last sample f_k (-1 before the first update)."""
        return self._step

    @property
    def value(self) -> FloatArray:
        """The last value returned by ``update`` (zeros before)."""
        return self._value.copy()


class ImplicitDerivative(StreamingOperator, ABC):
    """A derivative the implicit field step uses: ``D f(t_{n+1}) = c0 f_{n+1} - memory()``.

    Protocol: the first ``update(f_0)`` sets the value at t_0 (and returns zeros); then
    ``memory()`` depends only on ``f_0 .. f_n`` and ``update(f_{n+1})`` (or ``commit``, which
    forms no value) commits the next sample.
    """

    c0: float

    @abstractmethod
    def memory(self) -> FloatArray:
        """The history part of the next step."""

    @abstractmethod
    def commit(self, value: FloatArray) -> None:
        """Commit a checked sample (float64, finite, of the shape) without forming D f."""

    def update(self, sample: ArrayLike) -> FloatArray:
        """Commit ``f_{n+1}`` (the first call: ``f_0``) and return ``D f(t_{n+1})``.

        Raises:
            ParameterError: the sample has the wrong shape or a non-finite entry.
        """
        value = as_sample(f"{type(self).__name__}.update(sample)", sample, self._shape)
        if self._step < 0:
            self._value = np.zeros(self._shape)
        else:
            self._value = np.asarray(self.c0 * value - self.memory())  # eq. (10)'s derivative
        self.commit(value)
        return self._value.copy()
