"""Riemann-Liouville fractional integral (eq. 3) of a sampled signal.

The integral terms of the FOPI controllers (eqs. 9, 20, 26) are built with ``make_integral``:
by a quadrature (``RLIntegral``) or by Oustaloup's filter (``OustaloupIntegral``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import gamma

from fodiff_core.errors import ParameterError, check_choice, check_real

from .convolution import make_convolution
from .history import ExactHistory, HistoryMode, SOEHistory
from .oustaloup import OustaloupHistory
from .oustaloup_integral import OustaloupIntegral
from .samples import as_sample, check_shape
from .streaming import StreamingOperator
from .weights import ConvolutionWeights, GrunwaldWeights, TrapezoidWeights

FloatArray = NDArray[np.float64]

#: The quadrature rules of the RL integral, by name: ``(order, dt) -> weights``.
INTEGRAL_METHODS: Mapping[str, Callable[[float, float], ConvolutionWeights]] = MappingProxyType(
    {"grunwald": GrunwaldWeights, "trapezoid": TrapezoidWeights}
)
OUSTALOUP = "oustaloup"  # the method realising I^β by Oustaloup's filter (section 5.1)


@dataclass(frozen=True)
class IntegralSpec:
    """A Riemann-Liouville integral ``I^β f(t) = 1/Γ(β) ∫_0^t (t-s)^{β-1} f(s) ds`` (eq. 3).

    Attributes:
        order: β in (0, 1]; 1 is the ordinary integral.
        method: ``"trapezoid"`` (product trapezoid, order 2; β = 1: the trapezoid rule),
            ``"grunwald"`` (Grünwald-Letnikov, order 1; β = 1: the backward rectangle sum)
            or ``"oustaloup"`` (Oustaloup's filter of ``s^{-β}``, β < 1).
        history: ``ExactHistory()`` or ``SOEHistory(...)``; for ``"oustaloup"`` the
            filter's ``OustaloupHistory(band, order)``.
    """

    order: float
    method: str = "trapezoid"
    history: HistoryMode = field(default_factory=ExactHistory)

    def __post_init__(self) -> None:
        check_choice("IntegralSpec.method", self.method, (*sorted(INTEGRAL_METHODS), OUSTALOUP))
        oustaloup = self.method == OUSTALOUP  # its filter realises s^{-β} for β < 1 only
        check_real(
            "IntegralSpec.order", self.order, low=0.0, high=1.0, low_open=True, high_open=oustaloup
        )
        histories, names = (
            ((OustaloupHistory,), "OustaloupHistory(...)")
            if oustaloup
            else ((ExactHistory, SOEHistory), "ExactHistory(), SOEHistory(...)")
        )
        if not isinstance(self.history, histories):
            raise ParameterError(
                f"IntegralSpec.history = {self.history!r} is not one of {names} "
                f"(method {self.method!r})"
            )


class RLIntegral(StreamingOperator):
    """Streaming RL integral: ``update(f(t_n))`` returns ``I^β f(t_n)``, the first at t_0 = 0.

    The constant ``f_0`` is integrated exactly (``f_0 t^β / Γ(β+1)``) and the rest,
    ``x_k = f_k - f_0`` (zero at t_0), by the method's convolution weights.
    """

    def __init__(self, spec: IntegralSpec, dt: float, shape: tuple[int, ...] = ()) -> None:
        """Build the operator; see ``make_integral``."""
        if not isinstance(spec, IntegralSpec):
            raise ParameterError(f"spec = {spec!r} is not one of IntegralSpec")
        weights = INTEGRAL_METHODS[spec.method](spec.order, dt)  # validates dt
        self.spec = spec
        self._dt = float(dt)
        self._shape = check_shape("RLIntegral.shape", shape)
        self._convolution = make_convolution(spec.history, weights, self._shape)
        self._w0 = float(weights.exact(1)[0])
        self._constant = 1.0 / float(gamma(spec.order + 1.0))
        self._first: FloatArray | None = None
        self._value = np.zeros(self._shape)
        self._step = -1

    def update(self, sample: ArrayLike) -> FloatArray:
        """Push ``f(t_n)`` and return ``I^β f(t_n)`` (zeros for the first sample, t_0 = 0).

        Raises:
            ParameterError: the sample has the wrong shape or a non-finite entry.
        """
        return self.advance(as_sample("RLIntegral.update(sample)", sample, self._shape)).copy()

    def advance(self, value: FloatArray) -> FloatArray:
        """``update`` for a sample its caller has checked: float64, finite, of the shape.

        For callers that validate at their own boundary (the FOPI laws, whose inputs the
        robot checks), so the hot loop checks nothing twice. Returns the new value, a
        read-only array.
        """
        self._step += 1
        if self._first is None:
            self._first = value.copy()
            result = np.zeros(self._shape)
        else:
            t = self._step * self._dt
            rest = value - self._first
            # eq. (3): I^β f_0 = f_0 t^β/Γ(β+1) exactly, plus the rule applied to f - f_0
            result = (
                self._first * (self._constant * t**self.spec.order)
                + self._w0 * rest
                + self._convolution.history()
            )
            self._convolution.push(rest)
        result = np.asarray(result)
        result.flags.writeable = False
        self._value = result
        return result


def make_integral(
    spec: IntegralSpec, dt: float, shape: tuple[int, ...] = ()
) -> RLIntegral | OustaloupIntegral:
    """Return a streaming RL integral of ``spec.order`` for samples of ``shape`` every ``dt``.

    Raises:
        ParameterError: ``dt <= 0``, a bad shape, or an Oustaloup band reaching ``π/dt``.
    """
    if spec.method == OUSTALOUP:
        return OustaloupIntegral(spec, dt, shape)
    return RLIntegral(spec, dt, shape)
