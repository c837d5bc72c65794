"""The tempered Caputo derivative of eq. (10) in the realisation its history mode names."""

from __future__ import annotations

from .caputo import CaputoL1
from .history import ExactHistory, HistoryMode
from .oustaloup import OustaloupHistory
from .oustaloup_caputo import OustaloupCaputo

_EXACT = ExactHistory()


def make_caputo(
    alpha: float,
    dt: float,
    lam: float = 0.0,
    shape: tuple[int, ...] = (),
    history: HistoryMode = _EXACT,
) -> CaputoL1 | OustaloupCaputo:
    """The L1 scheme with an exact or SOE history, or Oustaloup's filter for its history.

    Both have the implicit step's interface: ``c0``, ``memory()``, ``commit``, ``update``.

    Raises:
        ParameterError: a parameter outside its range.
    """
    if isinstance(history, OustaloupHistory):
        return OustaloupCaputo(alpha, dt, lam, shape, history)
    return CaputoL1(alpha, dt, lam, shape, history)
