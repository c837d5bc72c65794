"""Tempered Caputo derivative of eq. (10) realised by Oustaloup's filter, as the paper's
platform realises the PDE's derivative (section 5.1); the field's ``field.history: oustaloup``."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from fodiff_core.errors import FodiffError, check_real

from .oustaloup import OustaloupHistory, oustaloup_zpk
from .samples import check_shape
from .streaming import ImplicitDerivative

FloatArray = NDArray[np.float64]
_SERIES_BELOW = 1.0  # phi_2(x) by its series below this x (the closed form cancels there)
_SERIES_TERMS = 18


def oustaloup_modes(
    alpha: float, history: OustaloupHistory
) -> tuple[float, FloatArray, FloatArray]:
    """Oustaloup's ``s^α`` in partial fractions: ``k + Σ_i c_i / (s + ω_i)``, as ``(k, c, ω)``.

    ``c_i = k (ω'_i - ω_i) Π_{j≠i} (ω'_j - ω_i) / (ω_j - ω_i)`` (``oustaloup_zpk``'s zeros
    ``-ω'`` and poles ``-ω``), a product of ratios near 1 that neither overflows nor cancels.
    The zeros and poles interlace, so every ``c_i < 0``.
    """
    zeros, poles, gain = oustaloup_zpk(alpha, history.band, history.order)
    ratios = (zeros[np.newaxis, :] - poles[:, np.newaxis]) / (
        poles[np.newaxis, :] - poles[:, np.newaxis] + np.eye(poles.size)
    )
    np.fill_diagonal(ratios, zeros - poles)
    coefficients: FloatArray = gain * np.prod(ratios, axis=1)
    return gain, coefficients, poles


def _phi1(x: FloatArray) -> FloatArray:
    """``(1 - e^{-x}) / x`` for ``x > 0``."""
    result: FloatArray = -np.expm1(-x) / x
    return result


def _phi2(x: FloatArray) -> FloatArray:
    """``(x - 1 + e^{-x}) / x^2 = Σ_k (-x)^k / (k+2)!`` for ``x > 0``."""
    small = np.minimum(x, _SERIES_BELOW)
    series = np.zeros_like(x)
    for k in range(_SERIES_TERMS, -1, -1):  # Horner: 1/2! - x/3! + x^2/4! - ...
        series = 1.0 / math.factorial(k + 2) - small * series
    closed = (x + np.expm1(-x)) / x**2
    result: FloatArray = np.where(x < _SERIES_BELOW, series, closed)
    return result


class OustaloupCaputo(ImplicitDerivative):
    """Tempered Caputo ``D^{α,λ} f = e^{-λt} D^α (e^{λt} f)`` of eq. (10) by Oustaloup's filter.

    Realisation: with ``g = e^{λt} f - f_0`` (``g(0) = 0``, where Caputo is ``s^α`` in
    Laplace), ``D^{α,λ} f = e^{-λt} G(s) g`` with Oustaloup's ``G(s) = k + Σ_i c_i/(s + ω_i)``
    (``oustaloup_modes``). Each mode is integrated exactly for ``g`` linear over every step
    (the L1 scheme's interpolation), and the factor ``e^{-λt}`` is folded into the modes'
    states ``X_i = e^{-λt} ∫_0^t e^{-ω_i (t-τ)} g(τ) dτ``, so ``e^{λt}`` is never formed::

        X_i(t_{n+1}) = e^{-(ω_i + λ) dt} X_i(t_n) + a_i e^{-λ dt} u_n + b_i u_{n+1}
        D f(t_{n+1}) = k u_{n+1} + Σ_i c_i X_i(t_{n+1}),   u_n = f_n - f_0 e^{-λ t_n}

    with ``b_i = dt φ2(ω_i dt)``, ``a_i = dt (φ1 - φ2)(ω_i dt)``, ``φ1(x) = (1 - e^{-x})/x``,
    ``φ2(x) = (x - 1 + e^{-x})/x^2``: one state per mode and sample. So
    ``D f(t_{n+1}) = c0 f_{n+1} - memory()`` with the direct term ``c0 = k + Σ_i c_i b_i``,
    the mean of the filter's step response over the first step (> 0: that response is at
    least ``G(0) = ω_b^α``); it enters the implicit operator as the L1 weight does. As the
    band widens and the order grows, the filter's kernel tends to ``t^{-α}/Γ(1-α)`` and the
    scheme to the L1 scheme (``CaputoL1``). Same protocol and interface as ``CaputoL1``; an
    array gives its elements' scalar results bit for bit.

    Attributes:
        c0: the weight of the newest sample (the direct term).
    """

    def __init__(
        self,
        alpha: float,
        dt: float,
        lam: float,
        shape: tuple[int, ...],
        history: OustaloupHistory,
    ) -> None:
        """Build the operator.

        Args:
            alpha: order, in (0, 1).
            dt: time step, > 0.
            lam: tempering parameter λ, >= 0.
            shape: shape of every sample (``()`` for scalars).
            history: the filter's band (any ``0 < ω_b < ω_h``) and order.

        Raises:
            ParameterError: a parameter outside its range.
        """
        alpha = check_real("alpha", alpha, low=0.0, high=1.0, low_open=True, high_open=True)
        self._dt = check_real("dt", dt, low=0.0, low_open=True)
        self._lam = check_real("lam", lam, low=0.0)
        self._shape = check_shape("OustaloupCaputo.shape", shape)
        gain, coefficients, poles = oustaloup_modes(alpha, history)
        x = poles * self._dt
        newest = self._dt * _phi2(x)  # b_i
        previous = self._dt * _phi1(x) - newest  # a_i
        decay = np.exp(-(poles + self._lam) * self._dt)
        self._decay = decay[:, np.newaxis]
        self._inflow = (decay * newest + math.exp(-self._lam * self._dt) * previous)[:, np.newaxis]
        self._coefficients = coefficients
        self.c0: float = gain + float(coefficients @ newest)
        # states h_i = X_i(t_{n+1}) - b_i u_{n+1}, flat with >= 2 columns (the einsum sums each
        # column in the same order whatever the width: elementwise bits, as fractional's sums)
        self._size = int(np.prod(self._shape, dtype=np.int64))
        self._states = np.zeros((poles.size, max(self._size, 2)))
        self._first: FloatArray | None = None
        self._value = np.zeros(self._shape)
        self._step = -1

    def _initial_part(self, step: int) -> FloatArray:
        """``f_0 e^{-λ t_step}``, the part of ``f_step`` that is not ``u_step``."""
        assert self._first is not None
        result: FloatArray = self._first * math.exp(-self._lam * step * self._dt)
        return result

    def memory(self) -> FloatArray:
        """The history part of the next step: ``D f(t_{n+1}) = c0 f_{n+1} - memory()``.

        Raises:
            FodiffError: before the initial value f_0 was given by ``update``.
        """
        if self._first is None:
            raise FodiffError(
                "OustaloupCaputo.memory() needs the initial value: call update(f_0) first"
            )
        modes = np.einsum("l,lj->j", self._coefficients, self._states)
        history = modes[: self._size].reshape(self._shape)
        result: FloatArray = self.c0 * self._initial_part(self._step + 1) - history
        return result

    def commit(self, value: FloatArray) -> None:
        """Commit ``f_{n+1}`` without forming ``D f(t_{n+1})``, for a checked sample.

        For the implicit field step, as ``CaputoL1.commit``: the sample is float64, finite,
        of the operator's shape. ``value`` still holds the last ``update``'s result.
        """
        self._step += 1
        if self._first is None:
            self._first = value.copy()  # u_0 = 0: the states stay at rest
            return
        # eq. (10): D^{α,λ} by the Oustaloup filter of s^α on e^{λt} f - f_0, mode by mode
        entering = (value - self._initial_part(self._step)).ravel()
        self._states *= self._decay
        self._states[:, : self._size] += self._inflow * entering
