"""FOPI spray law (eq. 26), and the neutraliser's sign and capacity limits around any law.

``FOPISpray``: ``u_s = -h_pr phibar - h_ir D^{-gamma} phibar`` (eq. 26), with ``phibar`` the
mean concentration over the robot's cell within its sensing disc (section 4.5). Integer PI
is ``gamma = 1``; P control is ``h_ir = 0``.

``SprayLaw``: what a robot sprays under a law (FOPI unless another is given, see
``fodiff_core.control.laws``). Spraying only neutralises, so positive values are clipped
to 0. A robot carries ``capacity`` of neutraliser: each step spends ``|u_s| dt``; the step
that would overspend is cut to spend exactly what remains, and the robot sprays 0 afterwards.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from fodiff_core.errors import check_real
from fodiff_core.fractional import ExactHistory, HistoryMode, IntegralSpec, make_integral
from fodiff_core.scenario.laws import check_law_params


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
        law: the spray law, by name (``fopi``, ``pi``, ``p``) or ``module.path:ClassName``
            (``fodiff_core.control.laws``).
        law_params: the law's own parameters, ``(name, value)`` pairs.
    """

    hpr: float = 10.0
    hir: float = 15.0
    gamma: float = 0.7
    capacity: float = float("inf")
    method: str = "trapezoid"
    history: HistoryMode = field(default_factory=ExactHistory)
    law: str = "fopi"
    law_params: tuple[tuple[str, float], ...] = ()

    def __post_init__(self) -> None:
        for name in ("hpr", "hir"):
            object.__setattr__(self, name, check_real(name, getattr(self, name), low=0.0))
        object.__setattr__(
            self, "gamma", check_real("gamma", self.gamma, low=0.0, high=1.0, low_open=True)
        )
        if self.capacity != float("inf"):
            object.__setattr__(self, "capacity", check_real("capacity", self.capacity, low=0.0))
        object.__setattr__(self, "law_params", check_law_params(self.law, self.law_params))

    @property
    def integral_spec(self) -> IntegralSpec:
        """The integral ``D^{-gamma}`` this law uses."""
        return IntegralSpec(order=self.gamma, method=self.method, history=self.history)


class RateLaw(Protocol):
    """A spray law (``fodiff_core.control.laws``): the rates ``u_s`` of one step, unlimited."""

    @property
    def integral(self) -> np.ndarray:
        """The law's integral term, ``(robots,)`` (NaN for a law that has none)."""

    def rate(self, means: np.ndarray) -> np.ndarray:
        """The rates for the means ``phibar`` at this step, ``(robots,)`` each."""


class FOPISpray:
    """Streaming rates of eq. (26) for ``robots`` robots, before the limits; one call a step.

    Arrays carry one robot per element; the arithmetic is elementwise (the integral's too),
    so each element gets the bits of that robot's law run alone.
    """

    def __init__(self, gains: SprayGains, dt: float, robots: int = 1) -> None:
        """Create the law; its integral's first sample is the first ``rate`` call."""
        self.gains = gains
        self._integral = make_integral(gains.integral_spec, dt, shape=(robots,))

    @property
    def integral(self) -> np.ndarray:
        """The last values of ``D^{-gamma} phibar``, ``(robots,)`` (0 before the first)."""
        return self._integral.value

    def rate(self, means: np.ndarray) -> np.ndarray:
        """Push ``phibar`` at this step and return eq. (26)'s ``u_s`` (of either sign)."""
        return self.rate_of(means, self._integral.advance(means))

    def rate_of(self, means: np.ndarray, integral: np.ndarray) -> np.ndarray:
        """Eq. (26)'s ``u_s`` for ``phibar`` and its integral ``D^{-gamma}`` at this step.

        For a caller that steps the integral itself (``RobotBatch``, stacked with the motion
        law's): the law's own integral is then not pushed.
        """
        gains = self.gains
        raw: np.ndarray = -gains.hpr * means - gains.hir * integral  # eq. (26)
        return raw


class SprayLaw:
    """Spray rates of ``robots`` robots under a law, within the sign and capacity limits.

    One ``rate`` call a step. The law is ``FOPISpray(gains, dt, robots)`` unless ``law`` is
    given; the limits are elementwise, so each robot gets the bits of its law run alone.
    """

    def __init__(
        self, gains: SprayGains, dt: float, robots: int = 1, law: RateLaw | None = None
    ) -> None:
        """Create the limits around ``law``; its first call is the first ``rate`` call."""
        self.gains = gains
        self._dt = dt
        self._law = FOPISpray(gains, dt, robots) if law is None else law
        self._sprayed = np.zeros(robots)

    @property
    def law(self) -> RateLaw:
        """The law within the limits."""
        return self._law

    @property
    def integral(self) -> np.ndarray:
        """The law's integral term (FOPI: ``D^{-gamma} phibar``), ``(robots,)``."""
        return self._law.integral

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
        return self.limit(self._law.rate(means))

    def limit(self, raw: np.ndarray) -> np.ndarray:
        """The law's rates ``raw`` of this step within the sign and capacity limits (spent)."""
        gains = self.gains
        rates = np.where(raw > 0.0, 0.0, raw)  # neutralise only (min(raw, 0), -0.0 kept)
        if gains.capacity == math.inf:  # unlimited: nothing to cut
            self._sprayed -= rates * self._dt  # += -rates dt, bit for bit, one array op less
            return rates
        spent = -rates * self._dt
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
