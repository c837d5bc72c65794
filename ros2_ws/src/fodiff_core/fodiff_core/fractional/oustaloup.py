"""Oustaloup's recursive approximation of ``s^ν`` (section 5.1), discretised by Tustin."""

from __future__ import annotations

import importlib
import math
from types import ModuleType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fodiff_core.errors import ParameterError, check_int, check_real

from .samples import as_sample, check_shape

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


def _signal() -> ModuleType:
    """scipy.signal, imported on first use.

    Importing it takes about half a second, and every node imports this package while only
    Oustaloup filters need it.
    """
    return importlib.import_module("scipy.signal")


class OustaloupFilter:
    """Streaming filter approximating ``s^ν`` (``ν < 0``: the ``s^{-β}`` of eq. (8)).

    ``G(s) = ω_h^ν Π_{i=1}^{N} (s + ω'_i) / (s + ω_i)`` with zeros and poles spread
    geometrically over the band, ``ω'_i = ω_b r^{(2i-1-ν)/(2N)}``,
    ``ω_i = ω_b r^{(2i-1+ν)/(2N)}``, ``r = ω_h/ω_b``; mapped to discrete time by the bilinear
    (Tustin) transform and run as second-order sections from rest. Same ``update``/``value``
    API as the other operators: the first sample is ``f(t_0)``.

    Accuracy (tested): with at least two pairs per decade, the response is within 1% of
    ``(jω)^ν`` on ``[100 ω_b, ω_h / 100]`` and the step response within 2% of
    ``t^{-ν}/Γ(1-ν)`` for ``t`` in ``[100/ω_h, 0.01/ω_b]``; near the band edges it is not.
    """

    def __init__(
        self,
        nu: float,
        band: tuple[float, float],
        order: int,
        dt: float,
        shape: tuple[int, ...] = (),
    ) -> None:
        """Build the filter.

        Args:
            nu: the power of ``s``, in (-1, 1).
            band: ``(ω_b, ω_h)`` in rad/s, ``0 < ω_b < ω_h < π/dt`` (below Nyquist).
            order: number N of zero/pole pairs, in [1, 60].
            dt: sampling step, > 0.
            shape: shape of every sample.

        Raises:
            ParameterError: a parameter outside its range.
        """
        self.nu = check_real("nu", nu, low=-1.0, high=1.0, low_open=True, high_open=True)
        self.order = check_int("order", order, low=1, high=60)
        self.dt = check_real("dt", dt, low=0.0, low_open=True)
        if not isinstance(band, tuple) or len(band) != 2:
            raise ParameterError(
                f"band = {band!r} is not a pair (w_low, w_high) with 0 < w_low < w_high < pi/dt"
            )
        w_low = check_real("band[0]", band[0], low=0.0, low_open=True)
        w_high = check_real(
            "band[1]", band[1], low=w_low, high=math.pi / self.dt, low_open=True, high_open=True
        )
        self.band = (w_low, w_high)
        self._shape = check_shape("OustaloupFilter.shape", shape)
        ratio = w_high / w_low
        i = np.arange(1, self.order + 1)
        zeros = -w_low * ratio ** ((2 * i - 1 - self.nu) / (2 * self.order))
        poles = -w_low * ratio ** ((2 * i - 1 + self.nu) / (2 * self.order))
        self.zpk = (zeros, poles, w_high**self.nu)
        signal = _signal()
        self._sos = signal.zpk2sos(
            *signal.bilinear_zpk(zeros, poles, w_high**self.nu, fs=1.0 / self.dt)
        )
        self._state = np.zeros((self._sos.shape[0], 2, *self._shape))
        self._value = np.zeros(self._shape)

    @property
    def value(self) -> FloatArray:
        """The last value returned by ``update`` (zeros before)."""
        return self._value.copy()

    def frequency_response(self, omega: ArrayLike) -> ComplexArray:
        """The discrete filter's response ``G(e^{jω dt})`` at the angular frequencies ``omega``."""
        w = np.atleast_1d(np.asarray(omega, dtype=np.float64)) * self.dt
        response: ComplexArray = _signal().freqz_sos(self._sos, worN=w)[1]
        return response

    def update(self, sample: ArrayLike) -> FloatArray:
        """Push ``f(t_n)`` and return the filter output at ``t_n``.

        Raises:
            ParameterError: the sample has the wrong shape or a non-finite entry.
        """
        value = as_sample("OustaloupFilter.update(sample)", sample, self._shape)
        output, self._state = _signal().sosfilt(
            self._sos, value[np.newaxis], axis=0, zi=self._state
        )
        self._value = output[0]
        return self._value.copy()
