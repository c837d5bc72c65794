"""Convolution weights of the L1, product-trapezoid and Grünwald-Letnikov rules.

Each operator is a discrete convolution ``y_n = Σ_{k=1}^{n} W_{n-k} x_k`` of an input
sequence ``x`` (defined by the operator). A weights object gives the exact ``W_m`` and,
for the fast history, a sum of exponentials ``W_m ≈ Σ_l c_l z_l^{m - local}`` valid for
``local <= m <= max_lag`` (lags below ``local`` stay exact).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray
from scipy.special import binom, gamma

from fodiff_core.errors import ParameterError, check_real

from .soe import ExponentialSum, grunwald_soe, grunwald_weights, power_law_soe

FloatArray = NDArray[np.float64]
_SERIES_FROM = 4  # lag from which the trapezoid weights use their series
_SERIES_TERMS = 14


@dataclass(frozen=True, eq=False)
class ExponentialTail:
    """``W_m ≈ Σ_l coefficients[l] * ratios[l] ** (m - local)`` for ``local <= m <= max_lag``."""

    coefficients: FloatArray
    ratios: FloatArray
    max_lag: int


class ConvolutionWeights(Protocol):
    """What a history mode needs from an operator's weights."""

    @property
    def local(self) -> int:
        """Lags ``m < local`` are always summed exactly."""

    def exact(self, count: int) -> FloatArray:
        """The exact weights ``W_0 .. W_{count-1}``."""

    def tail(self, tolerance: float, t_max: float) -> ExponentialTail:
        """The exponential approximation of ``W_m``, ``m >= local``, up to time ``t_max``."""


def _phi1(x: FloatArray) -> FloatArray:
    """``(1 - e^{-x}) / x``, equal to 1 at x = 0."""
    safe = np.where(x > 0.0, x, 1.0)
    result: FloatArray = np.where(x > 0.0, -np.expm1(-safe) / safe, 1.0)
    return result


def _max_lag(t_max: float, dt: float, reach: int) -> int:
    """Largest lag m whose weight uses the kernel on ``[dt, t_max]`` only (up to (m+reach) dt)."""
    lag = int(np.floor(t_max / dt * (1.0 + 1e-12))) - reach
    if lag < 1:
        raise ParameterError(f"SOEHistory.t_max = {t_max!r} is shorter than two steps dt = {dt!r}")
    return lag


@dataclass(frozen=True)
class L1Weights:
    """L1 weights of the tempered Caputo derivative, acting on ``x_k = f_k - e^{-λ dt} f_{k-1}``.

    ``W_m = dt^{-α}/Γ(2-α) ((m+1)^{1-α} - m^{1-α}) e^{-λ m dt}`` (L1 scheme of eq. (10) applied
    to ``e^{λt} f``, multiplied by ``e^{-λ t_n}``: the factor is folded into the weights).
    """

    alpha: float
    dt: float
    lam: float = 0.0

    def __post_init__(self) -> None:
        check_real("alpha", self.alpha, low=0.0, high=1.0, low_open=True, high_open=True)
        check_real("dt", self.dt, low=0.0, low_open=True)
        check_real("lam", self.lam, low=0.0)

    @property
    def local(self) -> int:
        """Only the last interval is exact."""
        return 1

    @property
    def scale(self) -> float:
        """``dt^{-α} / Γ(2-α)``, the weight ``W_0`` (the ``c0`` of the implicit step)."""
        return float(self.dt ** (-self.alpha) / gamma(2.0 - self.alpha))

    def exact(self, count: int) -> FloatArray:
        """``W_0 .. W_{count-1}``; the power difference without cancellation."""
        q = 1.0 - self.alpha
        m = np.arange(count, dtype=np.float64)
        safe = np.where(m > 0.0, m, 1.0)
        diff = np.where(m > 0.0, safe**q * np.expm1(q * np.log1p(1.0 / safe)), 1.0)
        result: FloatArray = self.scale * diff * np.exp(-self.lam * self.dt * m)
        return result

    def tail(self, tolerance: float, t_max: float) -> ExponentialTail:
        """``W_m = 1/(Γ(1-α) dt) ∫_{m dt}^{(m+1) dt} τ^{-α} dτ e^{-λ m dt}``, kernel by SOE.

        The fast L1 of Jiang, Zhang, Zhang & Zhang (2017): the last interval exact, the
        kernel ``τ^{-α}`` on the older ones by exponentials; tempering multiplies each
        exponential by ``e^{-λ dt}`` per step.

        The exponentials fit ``τ^{-α}`` (relative error ``tolerance``) up to
        ``min(t_max, ln(8 / tolerance) / λ)`` only: beyond it the tempering factor
        ``e^{-λτ}`` is below ``tolerance / 8``, and a sum of decaying exponentials stays
        below its value there, so every later weight is off by less than ``tolerance / 8``
        of the untempered weight ``τ^{-α}`` at the horizon, whatever the fit does past it.
        """
        horizon = math.log(8.0 / tolerance) / self.lam if self.lam > 0.0 else math.inf
        fitted = max(min(t_max, horizon), 2.0 * self.dt)
        soe = power_law_soe(self.alpha, self.dt, fitted, tolerance)
        x = soe.rates * self.dt
        ratios = np.exp(-x - self.lam * self.dt)
        coefficients = soe.weights * _phi1(x) * ratios / gamma(1.0 - self.alpha)
        return ExponentialTail(coefficients, ratios, _max_lag(t_max, self.dt, 1))


def _check_order(order: float) -> float:
    return check_real("order", order, low=0.0, high=1.0, low_open=True)


@dataclass(frozen=True)
class TrapezoidWeights:
    """Product-trapezoid weights of the RL integral (eq. 3) on ``x_k = f_k - f_0``.

    ``W_0 = dt^β/Γ(β+2)``, ``W_m = dt^β/Γ(β+2) ((m+1)^{β+1} - 2 m^{β+1} + (m-1)^{β+1})``:
    the exact integral of the piecewise-linear interpolant against ``(t_n - s)^{β-1}/Γ(β)``.
    """

    order: float
    dt: float

    def __post_init__(self) -> None:
        _check_order(self.order)
        check_real("dt", self.dt, low=0.0, low_open=True)

    @property
    def local(self) -> int:
        """A hat function spans two intervals: lags 0 and 1 are exact."""
        return 2

    def exact(self, count: int) -> FloatArray:
        """``W_0 .. W_{count-1}``; the second difference by its binomial series for m >= 4."""
        p = self.order + 1.0
        m = np.arange(count, dtype=np.float64)
        direct = (m + 1.0) ** p - 2.0 * m**p + np.abs(m - 1.0) ** p
        u2 = 1.0 / np.maximum(m, 1.0) ** 2
        series = np.zeros_like(m)
        for k in range(_SERIES_TERMS, 0, -1):  # Horner in 1/m^2 of Σ_k C(p, 2k) m^{-2k}
            series = (series + binom(p, 2 * k)) * u2
        series *= 2.0 * m**p
        diff = np.where(m >= _SERIES_FROM, series, direct)
        diff[0] = 1.0
        result: FloatArray = self.dt**self.order / gamma(self.order + 2.0) * diff
        return result

    def tail(self, tolerance: float, t_max: float) -> ExponentialTail:
        """``W_m = 1/Γ(β) ∫ τ^{β-1} hat(τ - m dt) dτ`` with ``τ^{β-1}`` by SOE (m >= 2)."""
        soe = power_law_soe(1.0 - self.order, self.dt, t_max, tolerance)
        x = soe.rates * self.dt
        ratios = np.exp(-x)
        coefficients = soe.weights * self.dt * _phi1(x) ** 2 * ratios / gamma(self.order)
        return ExponentialTail(coefficients, ratios, _max_lag(t_max, self.dt, 1))


@dataclass(frozen=True)
class GrunwaldWeights:
    """Grünwald-Letnikov weights of the RL integral on ``x_k = f_k - f_0``: ``W_m = dt^β ω_m``.

    ``ω_m`` are the coefficients of ``(1 - z)^{-β}``; for β = 1 this is the backward
    (right-endpoint rectangle) sum ``dt Σ_{k=1}^n f_k``.
    """

    order: float
    dt: float

    def __post_init__(self) -> None:
        _check_order(self.order)
        check_real("dt", self.dt, low=0.0, low_open=True)

    @property
    def local(self) -> int:
        """Only the current sample is exact."""
        return 1

    def exact(self, count: int) -> FloatArray:
        """``W_0 .. W_{count-1}``."""
        result: FloatArray = self.dt**self.order * grunwald_weights(self.order, count)
        return result

    def tail(self, tolerance: float, t_max: float) -> ExponentialTail:
        """``ω_m`` by the SOE of its Beta-integral representation in the lag m."""
        max_lag = _max_lag(t_max, self.dt, 0)
        soe: ExponentialSum = grunwald_soe(self.order, 1.0, float(max_lag + 1), tolerance)
        ratios = np.exp(-soe.rates)
        coefficients = self.dt**self.order * soe.weights * ratios
        return ExponentialTail(coefficients, ratios, max_lag)
