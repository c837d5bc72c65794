"""Tempered Caputo derivative by the L1 scheme, as a streaming operator."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from fodiff_core.errors import FodiffError

from .convolution import make_convolution
from .history import ExactHistory, HistoryMode
from .samples import check_shape
from .streaming import ImplicitDerivative
from .weights import L1Weights

FloatArray = NDArray[np.float64]
_EXACT = ExactHistory()


class CaputoL1(ImplicitDerivative):
    """Tempered Caputo derivative ``D^{α,λ} f = e^{-λt} D^α (e^{λt} f)`` of eq. (10), by L1.

    With ``d = e^{-λ dt}`` and ``x_k = f_k - d f_{k-1}``,
    ``D f(t_n) = Σ_{k=1}^{n} W_{n-k} x_k``, ``W_m = c0 ((m+1)^{1-α} - m^{1-α}) d^m``,
    ``c0 = dt^{-α}/Γ(2-α)``: the L1 scheme applied to ``e^{λt} f`` and multiplied by
    ``e^{-λ t_n}``, so ``e^{λt}`` is never formed.

    Protocol: the first ``update(f_0)`` sets the value at ``t_0 = 0`` (and returns zeros);
    then, for step ``n+1``, ``D f(t_{n+1}) = c0 * f_{n+1} - memory()`` where ``memory()``
    depends only on ``f_0 .. f_n`` (the implicit PDE step solves for ``f_{n+1}``), and
    ``update(f_{n+1})`` commits the sample and returns that value.

    Attributes:
        c0: the weight of the newest sample, ``dt^{-α}/Γ(2-α)``.
    """

    def __init__(
        self,
        alpha: float,
        dt: float,
        lam: float = 0.0,
        shape: tuple[int, ...] = (),
        history: HistoryMode = _EXACT,
    ) -> None:
        """Build the operator.

        Args:
            alpha: order, in (0, 1).
            dt: time step, > 0.
            lam: tempering parameter λ, >= 0.
            shape: shape of every sample (``()`` for scalars).
            history: ``ExactHistory()`` (default) or ``SOEHistory(...)``.

        Raises:
            ParameterError: a parameter outside its range.
        """
        weights = L1Weights(alpha, dt, lam)
        self._shape = check_shape("CaputoL1.shape", shape)
        self._convolution = make_convolution(history, weights, self._shape)
        self._decay = math.exp(-weights.lam * weights.dt)
        self.c0: float = weights.scale
        self._last: FloatArray | None = None
        self._value = np.zeros(self._shape)
        self._step = -1

    def memory(self) -> FloatArray:
        """The history part of the next step: ``D f(t_{n+1}) = c0 f_{n+1} - memory()``.

        Raises:
            FodiffError: before the initial value f_0 was given by ``update``.
        """
        if self._last is None:
            raise FodiffError("CaputoL1.memory() needs the initial value: call update(f_0) first")
        result: FloatArray = self.c0 * self._decay * self._last - self._convolution.history()
        return result

    def commit(self, value: FloatArray) -> None:
        """Commit ``f_{n+1}`` without forming ``D f(t_{n+1})``, for a checked sample.

        For the implicit field step, which needs only ``memory()`` and whose inputs are
        checked where they enter: the sample is float64, finite, of the operator's shape,
        and kept (the caller must not change it afterwards). ``value`` still holds the last
        ``update``'s result.
        """
        if self._last is not None:
            self._convolution.push(value - self._decay * self._last)
        self._last = value
        self._step += 1
