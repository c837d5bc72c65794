"""Oustaloup's recursive approximation of ``s^ν`` (section 5.1): its zeros and poles, the
band and order of the approximation as a history mode, and the Tustin-discretised filter."""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass
from types import ModuleType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fodiff_core.errors import check_band, check_int, check_real

from .samples import as_sample, check_shape

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
_MAX_ORDER = 60


def oustaloup_zpk(
    nu: float, band: tuple[float, float], order: int
) -> tuple[FloatArray, FloatArray, float]:
    """Oustaloup's ``s^ν ≈ k Π_{i=1}^{N} (s + ω'_i) / (s + ω_i)`` as ``(ω', ω, k)``.

    ``ω'_i = ω_b r^{(2i-1-ν)/(2N)}``, ``ω_i = ω_b r^{(2i-1+ν)/(2N)}``, ``r = ω_h/ω_b``,
    ``k = ω_h^ν``: the zeros are ``-ω'``, the poles ``-ω`` (both increasing), for a band and
    order already checked.
    """
    w_low, w_high = band
    ratio = w_high / w_low
    i = np.arange(1, order + 1)
    zeros = w_low * ratio ** ((2 * i - 1 - nu) / (2 * order))
    poles = w_low * ratio ** ((2 * i - 1 + nu) / (2 * order))
    return zeros, poles, w_high**nu


@dataclass(frozen=True)
class OustaloupHistory:
    """Oustaloup realisation: the operator's memory is the state of Oustaloup's filter.

    The paper's platform realises both the PDE's derivative and the controllers' integrals
    with Oustaloup filters (section 5.1). An operator in this mode replaces its kernel by the
    filter of ``order`` zero/pole pairs approximating ``s^ν`` over ``band``: one state per
    pair and sample, O(order) work per step at any time, accurate inside the band only.

    Attributes:
        band: ``(ω_b, ω_h)``, rad/s, ``0 < ω_b < ω_h`` (the Tustin filter of the controllers
            also needs ``ω_h < π/dt``).
        order: number N of zero/pole pairs, in [1, 60].
    """

    band: tuple[float, float] = (1e-3, 1e3)
    order: int = 11

    def __post_init__(self) -> None:
        object.__setattr__(self, "band", check_band("OustaloupHistory.band", self.band))
        check_int("OustaloupHistory.order", self.order, low=1, high=_MAX_ORDER)


def _signal() -> ModuleType:
    """scipy.signal, imported on first use.

    Importing it takes about half a second, and every node imports this package while only
    Oustaloup filters need it.
    """
    return importlib.import_module("scipy.signal")


class OustaloupFilter:
    """Streaming filter approximating ``s^ν`` (``ν < 0``: the ``s^{-β}`` of eq. (8)).

    ``G(s) = ω_h^ν Π_{i=1}^{N} (s + ω'_i) / (s + ω_i)`` with zeros and poles spread
    geometrically over the band (``oustaloup_zpk``); mapped to discrete time by the bilinear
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
        self.order = check_int("order", order, low=1, high=_MAX_ORDER)
        self.dt = check_real("dt", dt, low=0.0, low_open=True)
        self.band = check_band("band", band, high=math.pi / self.dt)
        self._shape = check_shape("OustaloupFilter.shape", shape)
        zeros, poles, gain = oustaloup_zpk(self.nu, self.band, self.order)
        self.zpk = (-zeros, -poles, gain)
        signal = _signal()
        self._sos = signal.zpk2sos(*signal.bilinear_zpk(-zeros, -poles, gain, fs=1.0 / self.dt))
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
        return self.advance(as_sample("OustaloupFilter.update(sample)", sample, self._shape))

    def advance(self, value: FloatArray) -> FloatArray:
        """``update`` for a sample its caller has checked: float64, finite, of the shape.

        Returns a copy of the new value. sosfilt runs each element's recursion on its own,
        so an array gives its elements' scalar results bit for bit.
        """
        output, self._state = _signal().sosfilt(
            self._sos, value[np.newaxis], axis=0, zi=self._state
        )
        self._value = np.asarray(output[0])  # a 0-d array for scalar samples
        return self._value.copy()
