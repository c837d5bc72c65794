"""Riemann-Liouville integral (eq. 3) realised by Oustaloup's filter, as the paper's platform
realises the FOPI controllers' integrals (section 5.1)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fodiff_core.errors import ParameterError

from .oustaloup import OustaloupFilter, OustaloupHistory
from .samples import as_sample, check_shape
from .streaming import StreamingOperator

if TYPE_CHECKING:
    from .integral import IntegralSpec

FloatArray = NDArray[np.float64]


class OustaloupIntegral(StreamingOperator):
    """Streaming ``I^β f`` by ``OustaloupFilter(-β, band, order, dt)``: ``update(f(t_n))``.

    The filter (Tustin, from rest) takes every sample from ``f(t_0)`` on, so unlike
    ``RLIntegral`` its first output is not 0 but the filter's direct term times ``f(t_0)``
    (``G(2/dt) f(t_0)``, with ``G`` the continuous filter). Its accuracy is the
    filter's: inside the band only (on ``t`` from about ``10/ω_h`` to ``0.1/ω_b``), with
    ``ω_h`` below Nyquist ``π/dt``. Same interface as ``RLIntegral``; an array gives, bit for
    bit, the results of its elements run alone (one robot per row).
    """

    def __init__(self, spec: IntegralSpec, dt: float, shape: tuple[int, ...] = ()) -> None:
        """Build the filter of ``spec.order`` for ``spec.history``'s band and order.

        Raises:
            ParameterError: ``spec.history`` is not an ``OustaloupHistory``, ``dt <= 0``,
                the band reaches Nyquist ``π/dt``, or a bad shape.
        """
        if not isinstance(spec.history, OustaloupHistory):
            raise ParameterError(
                f"spec.history = {spec.history!r} is not one of OustaloupHistory(...)"
            )
        self.spec = spec
        self._shape = check_shape("OustaloupIntegral.shape", shape)
        self._filter = OustaloupFilter(
            -spec.order, spec.history.band, spec.history.order, dt, self._shape
        )
        self._value = np.zeros(self._shape)
        self._step = -1

    def update(self, sample: ArrayLike) -> FloatArray:
        """Push ``f(t_n)`` and return the filter's ``I^β f(t_n)``.

        Raises:
            ParameterError: the sample has the wrong shape or a non-finite entry.
        """
        checked = as_sample("OustaloupIntegral.update(sample)", sample, self._shape)
        return self.advance(checked).copy()

    def advance(self, value: FloatArray) -> FloatArray:
        """``update`` for a checked sample (float64, finite, of the shape); read-only result."""
        self._step += 1
        result = self._filter.advance(value)  # eq. (8): s^{-β} by Oustaloup's filter
        result.flags.writeable = False
        self._value = result
        return result
