"""Riemann-Liouville integrals (eq. 3) of several signals, each of its own order, in one pass.

A robot's motion law integrates its error (two columns a robot) and its spray law its mean
(one): two ``RLIntegral`` cost about ten numpy calls each a step, which on a few robots cost
far more than their arithmetic. ``StackedRLIntegral`` holds the signals as the columns of
one array with one sum-of-exponentials history whose weights and ratios are per column, so
a step is one set of array operations for all of them.

Each column gets the bits of its own ``RLIntegral`` with an ``SOEConvolution``: every
operation is per column, the constants are the same Python floats, and
``np.einsum("lj,lj->j")`` adds the rows one after the other in each column as
``"l,lj->j"`` does. A tail with fewer exponentials than the longest gets rows of weight 0
and ratio 0 before its own: they add ``+0`` to the ``+0`` every column's sum starts from.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from scipy.special import gamma

from fodiff_core.errors import ParameterError

from .convolution import _FLUSH_EVERY as FLUSH_EVERY  # the same cadence as SOEConvolution
from .history import SOEHistory
from .integral import INTEGRAL_METHODS, IntegralSpec

FloatArray = NDArray[np.float64]


def stackable(specs: Sequence[IntegralSpec], dt: float) -> bool:
    """Whether ``StackedRLIntegral`` steps integrals of ``specs``: quadratures (not Oustaloup)
    with an SOE history, all with the same exact window (``local``)."""
    if not all(
        spec.method in INTEGRAL_METHODS and isinstance(spec.history, SOEHistory) for spec in specs
    ):
        return False
    return len({INTEGRAL_METHODS[spec.method](spec.order, dt).local for spec in specs}) == 1


class StackedRLIntegral:
    """``RLIntegral``s of ``specs``, one a signal of ``shapes``, advanced together.

    ``advance(samples)`` takes one sample a signal and returns ``I^β f(t_n)`` of each, the
    first at ``t_0 = 0`` (zeros), as ``RLIntegral.advance`` would, bit for bit.
    """

    def __init__(
        self, specs: Sequence[IntegralSpec], dt: float, shapes: Sequence[tuple[int, ...]]
    ) -> None:
        """Build the integrals.

        Raises:
            ParameterError: ``specs`` are not ``stackable``, or not one a shape.
        """
        if len(specs) != len(shapes) or not specs or not stackable(specs, dt):
            raise ParameterError(
                f"specs = {specs!r}: allowed: one a shape ({len(shapes)}), each a quadrature "
                "with an SOEHistory, all with the same exact window"
            )
        rules = [INTEGRAL_METHODS[spec.method](spec.order, dt) for spec in specs]
        histories = [spec.history for spec in specs if isinstance(spec.history, SOEHistory)]
        tails = [
            rule.tail(mode.tolerance, mode.t_max)
            for rule, mode in zip(rules, histories, strict=True)
        ]
        sizes = [int(np.prod(shape, dtype=np.int64)) for shape in shapes]
        ends = np.cumsum(sizes).tolist()
        self._columns = [slice(end - size, end) for end, size in zip(ends, sizes, strict=True)]
        self._shapes = [tuple(shape) for shape in shapes]
        width = ends[-1]
        local = rules[0].local
        terms = max(tail.ratios.size for tail in tails)
        self._terms = terms
        # per column: the tail's c_l (after the rows of weight 0 it lacks), then the exact
        # window's W_{local-1} .. W_1; the ratios of the states; the subnormal bound
        self._weights = np.zeros((terms + local - 1, width))
        self._ratios = np.zeros((terms, width))
        self._flush_below = np.zeros(width)
        for columns, rule, tail in zip(self._columns, rules, tails, strict=True):
            first = terms - tail.ratios.size
            window = rule.exact(local)[1:][::-1]
            self._weights[first:terms, columns] = tail.coefficients[:, np.newaxis]
            self._weights[terms:, columns] = window[:, np.newaxis]
            self._ratios[first:, columns] = tail.ratios[:, np.newaxis]
            factors = np.abs(np.concatenate([tail.coefficients, window, tail.ratios]))
            smallest = float(np.min(factors[factors > 0.0], initial=1.0))
            self._flush_below[columns] = np.finfo(np.float64).tiny / min(smallest, 1.0)
        self._rows = np.zeros((terms + local - 1, width))
        self._states = self._rows[:terms]
        # the constant f_0's exact integral f_0 t^β / Γ(β+1), per signal; W_0, per column
        self._powers = [(1.0 / float(gamma(spec.order + 1.0)), spec.order) for spec in specs]
        self._w0 = np.zeros(width)
        for columns, rule in zip(self._columns, rules, strict=True):
            self._w0[columns] = float(rule.exact(1)[0])
        self._factors = np.zeros(width)  # the powers' values at the step, per column
        self._sample = np.zeros(width)
        shortest = min(range(len(tails)), key=lambda i: tails[i].max_lag)
        self._max_lag, self._t_max = tails[shortest].max_lag, histories[shortest].t_max
        self._dt = float(dt)
        self._first: FloatArray | None = None
        self._values = [np.zeros(shape) for shape in self._shapes]
        self._step = -1

    @property
    def values(self) -> list[FloatArray]:
        """The last values of the integrals, one a signal (zeros before the first sample)."""
        return list(self._values)

    def advance(self, samples: Sequence[FloatArray]) -> list[FloatArray]:
        """Push one sample a signal (float64, finite, of its shape: checked by the caller)
        and return the integrals' new values, read-only arrays.

        Raises:
            ParameterError: the run outlasts the shortest ``SOEHistory.t_max``.
        """
        self._step += 1
        value = self._sample
        for columns, sample in zip(self._columns, samples, strict=True):
            value[columns] = sample.ravel()
        if self._first is None:
            self._first = value.copy()
            result = np.zeros(value.size)
        else:
            t = self._step * self._dt
            factors = self._factors
            for columns, (constant, order) in zip(self._columns, self._powers, strict=True):
                factors[columns] = constant * t**order
            rest = value - self._first
            # eq. (3): I^β f_0 = f_0 t^β/Γ(β+1) exactly, plus the rule applied to f - f_0
            result = self._first * factors + self._w0 * rest + self._history()
            self._push(rest)
        result.flags.writeable = False
        self._values = [
            result[columns].reshape(shape)
            for columns, shape in zip(self._columns, self._shapes, strict=True)
        ]
        return self._values

    def _history(self) -> FloatArray:
        """``Σ_{k<=n} W_{n+1-k} x_k`` of every column: exact window plus ``Σ_l c_l U_l``."""
        if self._step - 1 > self._max_lag:
            raise ParameterError(
                f"SOEHistory.t_max = {self._t_max!r} is too short: the run needs lag "
                f"{self._step - 1} > {self._max_lag}; raise t_max"
            )
        history: FloatArray = np.einsum("lj,lj->j", self._weights, self._rows)
        return history

    def _push(self, rest: FloatArray) -> None:
        """Commit ``x_{n+1}``: the sample leaving the window enters every state."""
        rows, terms = self._rows, self._terms
        self._states *= self._ratios
        if rows.shape[0] > terms:
            self._states += rows[terms]
            if rows.shape[0] > terms + 1:
                rows[terms:-1] = rows[terms + 1 :]
            rows[-1] = rest
        else:
            self._states += rest
        if self._step % FLUSH_EVERY == 0:  # the pushes so far: steps 1 .. step
            np.copyto(rows, 0.0, where=np.abs(rows) < self._flush_below)
