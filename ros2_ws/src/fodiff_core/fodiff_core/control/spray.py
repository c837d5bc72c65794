"""FOPI spray law (eq. 26) with the neutraliser's sign and capacity limits.

``u_s = -h_pr phibar - h_ir D^{-gamma} phibar`` (eq. 26), with ``phibar`` the mean
concentration over the robot's cell within its sensing disc (section 4.5). Spraying only
neutralises, so positive values are clipped to 0. A robot carries ``capacity`` of
neutraliser: each step spends ``|u_s| dt``; the step that would overspend is cut to spend
exactly what remains, and the robot sprays 0 afterwards. Integer PI is ``gamma = 1``;
P control is ``h_ir = 0``.
"""

from __future__ import annotations

import math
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
    """Streaming spray rates of eq. (26) for ``robots`` robots; one ``rate`` call a step.

    Arrays carry one robot per element; the arithmetic is elementwise (the integral's too),
    so each element gets the bits of that robot's law run alone.
    """

    def __init__(self, gains: SprayGains, dt: float, robots: int = 1) -> None:
        """Create the law; its integral's first sample is the first ``rate`` call."""
        self.gains = gains
        self._dt = dt
        self._integral = make_integral(gains.integral_spec, dt, shape=(robots,))
        self._sprayed = np.zeros(robots)

    @property
    def integral(self) -> np.ndarray:
        """The last values of ``D^{-gamma} phibar``, ``(robots,)`` (0 before the first)."""
        return self._integral.value

    @property
    def sprayed(self) -> np.ndarray:
        """Neutraliser spent so far by each robot (sum of ``|u_s| dt``), a copy."""
        return self._sprayed.copy()

    @property
    def remaining(self) -> np.ndarray:
        """Neutraliser left to each robot (``inf`` for an unlimited robot)."""
        remaining: np.ndarray = self.gains.capacity - self._sprayed
        return remaining

    def rate(self, means: np.ndarray) -> np.ndarray:
        """Push ``phibar`` at this step and return the spray rates ``u_s <= 0`` held over it.

        ``means`` is a finite float64 ``(robots,)`` array, as ``RobotBatch.control`` checks.
        """
        gains = self.gains
        integral = self._integral.advance(means)
        raw = -gains.hpr * means - gains.hir * integral  # eq. (26)
        rates = np.where(raw > 0.0, 0.0, raw)  # neutralise only (min(raw, 0), -0.0 kept)
        spent = -rates * self._dt
        if gains.capacity == math.inf:  # unlimited: nothing to cut
            self._sprayed += spent
            return rates
        remaining = self.remaining
        within = spent < remaining
        if within.all():
            self._sprayed += spent
            return rates
        # The robots that would overspend spend exactly what remains, then spray 0.
        cut = np.where(remaining > 0.0, -remaining / self._dt, 0.0)
        self._sprayed = np.where(within, self._sprayed + spent, gains.capacity)
        limited: np.ndarray = np.where(within, rates, cut)
        return limited
