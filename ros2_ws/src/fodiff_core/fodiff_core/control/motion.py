"""FOPI motion law: the force of eq. (19), or its mass-scaled form of eq. (23).

The law returns the force ``f = s (h_p e + h_i D^{-beta} e)`` with ``e = lbar - l`` the
error to the centroid and ``s`` the scale of the chosen form: ``1`` for eq. (19)/(20),
the cell mass ``M`` for eq. (23) (there ``h_p``, ``h_i`` are the paper's ``h_pro``,
``h_int``; ``-h M (l - lbar) = h M (lbar - l)`` by linearity of the integral). The viscous
term ``-h_v l'`` of eq. (18)/(20) is added by the dynamics order (see ``dynamics``).
Integer PI is ``beta = 1``; P control is ``h_i = 0``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from fodiff_core.errors import check_choice, check_real
from fodiff_core.fractional import ExactHistory, HistoryMode, IntegralSpec, make_integral
from fodiff_core.scenario.laws import check_law_params

#: The forms of the law, by name: ``(masses, forces) -> forces`` scaled, ``(robots,)`` and
#: ``(robots, 2)``.
FORMS: Mapping[str, Callable[[np.ndarray, np.ndarray], np.ndarray]] = MappingProxyType(
    {
        "mass": lambda masses, forces: masses[:, np.newaxis] * forces,  # eq. (23)
        "plain": lambda masses, forces: forces,  # eq. (19)-(20): the scale 1
    }
)


@dataclass(frozen=True)
class MotionGains:
    """Gains of the FOPI motion law (defaults: the paper's static scenario, eq. 27).

    Attributes:
        hp: proportional gain ``h_p`` (``h_pro`` in the mass form), >= 0.
        hi: integral gain ``h_i`` (``h_int`` in the mass form), >= 0; 0 gives P control.
        hv: viscous gain ``h_v`` of eq. (18), >= 0.
        beta: order of the Riemann-Liouville integral, in (0, 1]; 1 gives integer PI.
        form: ``"plain"`` (eq. 20) or ``"mass"`` (eq. 23, scaled by the cell mass).
        method: discretisation of the integral, see ``fodiff_core.fractional.IntegralSpec``.
        history: history mode of the integral.
        law: the motion law, by name (``fopi``, ``pi``, ``p``) or ``module.path:ClassName``
            (``fodiff_core.control.laws``).
        law_params: the law's own parameters, ``(name, value)`` pairs.
    """

    hp: float = 6.0
    hi: float = 1.0
    hv: float = 1.0
    beta: float = 0.9
    form: str = "plain"
    method: str = "trapezoid"
    history: HistoryMode = field(default_factory=ExactHistory)
    law: str = "fopi"
    law_params: tuple[tuple[str, float], ...] = ()

    def __post_init__(self) -> None:
        for name in ("hp", "hi", "hv"):
            object.__setattr__(self, name, check_real(name, getattr(self, name), low=0.0))
        object.__setattr__(
            self, "beta", check_real("beta", self.beta, low=0.0, high=1.0, low_open=True)
        )
        check_choice("form", self.form, tuple(sorted(FORMS)))
        object.__setattr__(self, "law_params", check_law_params(self.law, self.law_params))

    @property
    def integral_spec(self) -> IntegralSpec:
        """The integral ``D^{-beta}`` this law uses."""
        return IntegralSpec(order=self.beta, method=self.method, history=self.history)


class MotionLaw:
    """Streaming forces of eq. (19)/(23) for ``robots`` robots; one ``force`` call a step.

    Arrays carry one robot per row; the arithmetic is elementwise (the integral's too), so
    each row gets the bits of that robot's law run alone.
    """

    def __init__(self, gains: MotionGains, dt: float, robots: int = 1) -> None:
        """Create the law; its integral's first sample is the first ``force`` call."""
        self.gains = gains
        self._scale = FORMS[gains.form]
        self._integral = make_integral(gains.integral_spec, dt, shape=(robots, 2))

    @property
    def integral(self) -> np.ndarray:
        """The last values of ``D^{-beta}(lbar - l)``, ``(robots, 2)`` (zeros before)."""
        return self._integral.value

    def force(self, positions: np.ndarray, centroids: np.ndarray, masses: np.ndarray) -> np.ndarray:
        """Push the errors ``lbar - l`` at this step and return the forces ``f``.

        The inputs are finite float64 arrays, ``(robots, 2)``, ``(robots, 2)`` and
        ``(robots,)``, as ``RobotBatch.control`` checks them.
        """
        error = centroids - positions
        return self.force_of(error, self._integral.advance(error), masses)

    def force_of(self, error: np.ndarray, integral: np.ndarray, masses: np.ndarray) -> np.ndarray:
        """The forces for the errors ``lbar - l`` and their integral ``D^{-beta}`` at this step.

        For a caller that steps the integral itself (``RobotBatch``, stacked with the spray
        law's): the law's own integral is then not pushed.
        """
        gains = self.gains
        return self._scale(masses, gains.hp * error + gains.hi * integral)  # eq. (19) / (23)
