"""History modes: how a streaming operator remembers its past samples."""

from __future__ import annotations

from dataclasses import dataclass

from fodiff_core.errors import check_real

from .oustaloup import OustaloupHistory


@dataclass(frozen=True)
class ExactHistory:
    """Keep every past sample and sum the full convolution: O(n) work and memory at step n."""


@dataclass(frozen=True)
class SOEHistory:
    """Sum-of-exponentials history: O(1) work and memory per step.

    The operator's kernel is replaced, for lags of at least one step, by a sum of
    exponentials whose relative error on ``[dt, t_max]`` is at most ``tolerance`` (for a
    tempered kernel, ``e^{-λt} t^{-α}``, up to where ``e^{-λt}`` falls below
    ``tolerance / 8``, and past it below that fraction of the untempered kernel there); each
    exponential is updated recursively. Runs longer than ``t_max`` are refused.

    Attributes:
        tolerance: relative kernel error allowed on ``[dt, t_max]``, in ``[1e-12, 0.1]``.
        t_max: longest time the approximation must cover, > 0 (and at least two steps).
    """

    tolerance: float = 1e-9
    t_max: float = 1e4

    def __post_init__(self) -> None:
        check_real("SOEHistory.tolerance", self.tolerance, low=1e-12, high=0.1)
        check_real("SOEHistory.t_max", self.t_max, low=0.0, low_open=True)


HistoryMode = ExactHistory | SOEHistory | OustaloupHistory
