"""Streaming fractional operators: tempered Caputo (L1), Riemann-Liouville integrals,
Oustaloup filters, with exact, sum-of-exponentials or Oustaloup-filter history."""

from .caputo import CaputoL1
from .derivative import make_caputo
from .history import ExactHistory, HistoryMode, SOEHistory
from .integral import INTEGRAL_METHODS, IntegralSpec, RLIntegral, make_integral
from .oustaloup import OustaloupFilter, OustaloupHistory, oustaloup_zpk
from .oustaloup_caputo import OustaloupCaputo, oustaloup_modes
from .oustaloup_integral import OustaloupIntegral
from .soe import ExponentialSum, grunwald_soe, power_law_soe
from .streaming import ImplicitDerivative

__all__ = [
    "INTEGRAL_METHODS",
    "CaputoL1",
    "ExactHistory",
    "ExponentialSum",
    "HistoryMode",
    "ImplicitDerivative",
    "IntegralSpec",
    "OustaloupCaputo",
    "OustaloupFilter",
    "OustaloupHistory",
    "OustaloupIntegral",
    "RLIntegral",
    "SOEHistory",
    "grunwald_soe",
    "make_caputo",
    "make_integral",
    "oustaloup_modes",
    "oustaloup_zpk",
    "power_law_soe",
]
