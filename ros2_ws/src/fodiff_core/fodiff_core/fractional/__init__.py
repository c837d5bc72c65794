"""Streaming fractional operators: tempered Caputo (L1), Riemann-Liouville integrals,
Oustaloup filters, with exact or sum-of-exponentials history."""

from .caputo import CaputoL1, ImplicitDerivative, implicit_derivative
from .history import ExactHistory, HistoryMode, SOEHistory
from .integral import INTEGRAL_METHODS, IntegralSpec, RLIntegral, make_integral
from .oustaloup import OustaloupFilter
from .soe import ExponentialSum, grunwald_soe, power_law_soe

__all__ = [
    "INTEGRAL_METHODS",
    "CaputoL1",
    "ExactHistory",
    "ExponentialSum",
    "HistoryMode",
    "ImplicitDerivative",
    "IntegralSpec",
    "OustaloupFilter",
    "RLIntegral",
    "SOEHistory",
    "grunwald_soe",
    "implicit_derivative",
    "make_integral",
    "power_law_soe",
]
