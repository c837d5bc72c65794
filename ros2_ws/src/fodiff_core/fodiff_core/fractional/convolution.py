"""Streaming discrete convolutions ``y_{n+1} = W_0 x_{n+1} + Σ_{k<=n} W_{n+1-k} x_k``.

``history()`` is the second sum, known before ``x_{n+1}``; ``push(x_{n+1})`` commits the
sample. The history mode (exact or sum-of-exponentials) is chosen by dispatch on its type.
Samples are stored flat, ``(count, width)`` with ``width = max(size, 2)``, and summed by
``np.einsum("l,lj->j")``: with at least two columns its loop adds the samples one after the
other for every column, whatever the width (BLAS, and einsum on one column, reorder the
sum), so an array gives bit for bit the results of its elements run as scalars.
"""

from __future__ import annotations

from functools import singledispatch
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from fodiff_core.errors import ParameterError

from .history import ExactHistory, SOEHistory
from .weights import ConvolutionWeights

FloatArray = NDArray[np.float64]
_INITIAL_CAPACITY = 64
_FLUSH_EVERY = 64  # pushes between two flushes of the SOE states' subnormal-bound values


def _flat_width(shape: tuple[int, ...]) -> tuple[int, int]:
    """``(size, width)``: the sample size and its storage width (a zero column for size 1)."""
    size = int(np.prod(shape, dtype=np.int64))
    return size, max(size, 2)


class Convolution(Protocol):
    """A streaming convolution of samples of a fixed shape."""

    def history(self) -> FloatArray:
        """``Σ_{k=1}^{n} W_{n+1-k} x_k`` for the next output (zeros before any push)."""

    def push(self, sample: FloatArray) -> None:
        """Commit ``x_{n+1}``."""


class ExactConvolution:
    """Keeps every sample; ``history()`` costs O(n)."""

    def __init__(self, weights: ConvolutionWeights, shape: tuple[int, ...]) -> None:
        """Start an empty convolution with the given weights and sample shape."""
        self._weights = weights
        self._shape = shape
        self._size, width = _flat_width(shape)
        self._samples = np.zeros((_INITIAL_CAPACITY, width))
        self._kernel = weights.exact(_INITIAL_CAPACITY + 1)
        self._count = 0
        self._cached: FloatArray | None = None

    def history(self) -> FloatArray:
        """Sum of the stored samples against the weights of lags ``n .. 1``."""
        if self._cached is None:
            n = self._count
            history = np.einsum("i,ij->j", self._kernel[n:0:-1], self._samples[:n])
            self._cached = history[: self._size].reshape(self._shape)
        return self._cached

    def push(self, sample: FloatArray) -> None:
        """Store the sample, growing the buffer (and the weights) by doubling."""
        if self._count == self._samples.shape[0]:
            grown = np.zeros((2 * self._count, self._samples.shape[1]))
            grown[: self._count] = self._samples
            self._samples = grown
            self._kernel = self._weights.exact(2 * self._count + 1)
        self._samples[self._count, : self._size] = sample.ravel()
        self._count += 1
        self._cached = None


class SOEConvolution:
    """Exact for lags below ``weights.local``, one recursive state per exponential above.

    One buffer holds the exponential states ``U_l`` (first rows) and the exact window
    ``x_{n-local+2} .. x_n`` (last rows), so ``history()`` is one weighted sum over its rows.

    A state that decays (a field that dies out, a node clipped to zero) passes through the
    subnormal range, where the CPU's arithmetic is 3-12 times slower: every
    ``_FLUSH_EVERY`` pushes, values so small that their product with a ratio or weight
    would be subnormal (below ``tiny / min factor``, about 1e-295) are set to 0.
    """

    def __init__(
        self, weights: ConvolutionWeights, shape: tuple[int, ...], mode: SOEHistory
    ) -> None:
        """Build the exponential tail of the weights for ``mode.tolerance`` and ``mode.t_max``."""
        tail = weights.tail(mode.tolerance, mode.t_max)
        local = weights.local
        self._shape = shape
        self._size, width = _flat_width(shape)
        terms = tail.ratios.size
        self._terms = terms
        # Σ_l c_l U_l then W_{local-1} .. W_1 against the window
        self._weights = np.concatenate([tail.coefficients, weights.exact(local)[1:][::-1]])
        self._rows = np.zeros((terms + local - 1, width))
        self._states = self._rows[:terms]
        # the ratios repeated along the row: numpy multiplies two contiguous arrays about
        # twice as fast as an array by a broadcast column (the same products, bit for bit)
        self._ratios = np.repeat(tail.ratios[:, np.newaxis], width, axis=1)
        self._incoming = np.zeros(width)
        self._max_lag = tail.max_lag
        self._t_max = mode.t_max
        self._count = 0
        self._cached: FloatArray | None = None
        factors = np.abs(np.concatenate([self._weights, tail.ratios]))
        smallest = float(np.min(factors[factors > 0.0], initial=1.0))
        self._flush_below = np.finfo(np.float64).tiny / min(smallest, 1.0)

    def history(self) -> FloatArray:
        """Exact near lags plus ``Σ_l c_l U_l``."""
        if self._cached is None:
            if self._count > self._max_lag:
                raise ParameterError(
                    f"SOEHistory.t_max = {self._t_max!r} is too short: the run needs lag "
                    f"{self._count} > {self._max_lag}; raise t_max"
                )
            total = np.einsum("l,lj->j", self._weights, self._rows)
            self._cached = total[: self._size].reshape(self._shape)
        return self._cached

    def push(self, sample: FloatArray) -> None:
        """Shift the exact window; the sample leaving it enters every exponential state."""
        rows, terms, size = self._rows, self._terms, self._size
        self._states *= self._ratios
        if rows.shape[0] > terms:  # the oldest window row enters the states, then shifts out
            self._states += rows[terms]
            if rows.shape[0] > terms + 1:
                rows[terms:-1] = rows[terms + 1 :]
            rows[-1, :size] = sample.ravel()
        elif size == rows.shape[1]:
            self._states += sample.reshape(size)
        else:  # a scalar sample, stored with a zero column
            leaving = self._incoming
            leaving[:size] = sample.ravel()
            self._states += leaving
        self._count += 1
        self._cached = None
        if self._count % _FLUSH_EVERY == 0:
            np.copyto(rows, 0.0, where=np.abs(rows) < self._flush_below)


@singledispatch
def make_convolution(
    history: object, weights: ConvolutionWeights, shape: tuple[int, ...]
) -> Convolution:
    """Build the convolution of ``weights`` for the history mode ``history``."""
    raise ParameterError(
        f"history = {history!r} is not a history mode; allowed: ExactHistory(), SOEHistory(...)"
    )


@make_convolution.register
def _(history: ExactHistory, weights: ConvolutionWeights, shape: tuple[int, ...]) -> Convolution:
    return ExactConvolution(weights, shape)


@make_convolution.register
def _(history: SOEHistory, weights: ConvolutionWeights, shape: tuple[int, ...]) -> Convolution:
    return SOEConvolution(weights, shape, history)
