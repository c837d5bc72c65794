"""FOPI spray law (eq. 26) with the neutraliser's sign and capacity limits.

``u_s = -h_pr phibar - h_ir D^{-gamma} phibar`` (eq. 26), with ``phibar`` the mean
concentration over the robot's cell within its sensing disc (section 4.5). Spraying only
neutralises, so positive values are clipped to 0. A robot carries ``capacity`` of
neutraliser: each step spends ``|u_s| dt``; the step that would overspend is cut to spend
exactly what remains, and the robot sprays 0 afterwards. Integer PI is ``gamma = 1``;
P control is ``h_ir = 0``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fodiff_core.errors import check_real
from fodiff_core.fractional import ExactHistory, HistoryMode, IntegralSpec, make_integral


@dataclass(frozen=True)
class SprayGains:
    """Gains of the FOPI spray law (defaults: the paper's static scenario, eq. 28).

    Attributes:
        hpr: proportional gain ``h_pr``, >= 0.
        hir: integral gain ``h_ir``, >= 0; 0 gives P control.
        gamma: order of the Riemann-Liouville integral, in (0, 1]; 1 gives integer PI.
        capacity: neutraliser a robot carries (amount), >= 0; ``inf`` means unlimited.
        method: discretisation of the integral, see ``fodiff_core.fractional.IntegralSpec``.
        history: history mode of the integral.
    """

    hpr: float = 10.0
    hir: float = 15.0
    gamma: float = 0.7
    capacity: float = float("inf")
    method: str = "trapezoid"
    history: HistoryMode = field(default_factory=ExactHistory)

    def __post_init__(self) -> None:
        for name in ("hpr", "hir"):
            object.__setattr__(self, name, check_real(name, getattr(self, name), low=0.0))
        object.__setattr__(
            self, "gamma", check_real("gamma", self.gamma, low=0.0, high=1.0, low_open=True)
        )
        if self.capacity != float("inf"):
            object.__setattr__(self, "capacity", check_real("capacity", self.capacity, low=0.0))

    @property
    def integral_spec(self) -> IntegralSpec:
        """The integral ``D^{-gamma}`` this law uses."""
        return IntegralSpec(order=self.gamma, method=self.method, history=self.history)


class SprayLaw:
    """Streaming spray rate of eq. (26) for one robot; one ``rate`` call per control step."""

    def __init__(self, gains: SprayGains, dt: float) -> None:
        """Create the law; its integral's first sample is the first ``rate`` call."""
        self.gains = gains
        self._dt = dt
        self._integral = make_integral(gains.integral_spec, dt)
        self._sprayed = 0.0

    @property
    def integral(self) -> float:
        """The last value of ``D^{-gamma} phibar`` (0 before the first sample)."""
        return float(self._integral.value)

    @property
    def sprayed(self) -> float:
        """Neutraliser spent so far (sum of ``|u_s| dt``)."""
        return self._sprayed

    @property
    def remaining(self) -> float:
        """Neutraliser left (``inf`` for an unlimited robot)."""
        return self.gains.capacity - self._sprayed

    def rate(self, mean: float) -> float:
        """Push ``phibar`` at this step and return the spray rate ``u_s <= 0`` held over it.

        ``mean`` is a finite float, as ``Robot.control`` checks it.
        """
        gains = self.gains
        integral = float(self._integral.advance(np.array(mean)))
        rate = min(-gains.hpr * mean - gains.hir * integral, 0.0)  # eq. (26), neutralise only
        remaining = self.remaining
        if -rate * self._dt < remaining:
            self._sprayed += -rate * self._dt
            return rate
        self._sprayed = gains.capacity
        return -remaining / self._dt if remaining > 0.0 else 0.0
