"""One robot: dynamics + FOPI motion law + FOPI spray law, stepped in lockstep.

Per step ``k`` (time ``t_k = k dt``) the owner calls ``control(t_k, centroid, mass, mean)``
and then ``advance(u_l)``, which integrates to ``t_{k+1}``. Control is off before ``t_on``
(no force, no spray, integrals untouched); the integrals' first sample is the first step
with ``t_k >= t_on`` (section 5.2: control starts at 1.0 s).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from fodiff_core.control.checks import check_point
from fodiff_core.control.dynamics import Dynamics, integrate
from fodiff_core.control.motion import MotionGains, MotionLaw
from fodiff_core.control.spray import SprayGains, SprayLaw
from fodiff_core.errors import ParameterError, StepOrderError, check_real

# A time within this fraction of dt of a step time is that step (k * dt rounding).
_TIME_TOLERANCE = 1e-6


@dataclass(frozen=True)
class RobotParams:
    """Everything that defines a robot's behaviour (defaults: the paper's static scenario).

    Attributes:
        motion: gains of the motion law (eq. 20 / 23).
        spray: gains of the spray law (eq. 26).
        dynamics: dynamics order and bounds (eqs. 15, 17).
        t_on: time control starts, >= 0 (1.0 s in the paper).
    """

    motion: MotionGains = field(default_factory=MotionGains)
    spray: SprayGains = field(default_factory=SprayGains)
    dynamics: Dynamics = field(default_factory=Dynamics)
    t_on: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "t_on", check_real("t_on", self.t_on, low=0.0))


PAPER_PARAMS: Mapping[str, RobotParams] = MappingProxyType(
    {
        "moving": RobotParams(  # section 5.3, eqs. (31)-(32)
            motion=MotionGains(hp=9.0), spray=SprayGains(hir=10.0, gamma=0.5)
        ),
        "static": RobotParams(),  # section 5.2, eqs. (27)-(28)
    }
)


class Command(NamedTuple):
    """What a robot decides at ``t_k``: its motion input and spray rate, held over the step."""

    motion: np.ndarray
    spray_rate: float


class Robot:
    """The state of one robot and its two controllers."""

    def __init__(
        self,
        params: RobotParams,
        dt: float,
        position: ArrayLike,
        velocity: ArrayLike = (0.0, 0.0),
    ) -> None:
        """Place the robot at ``position`` (in [0, 1]^2) at ``t_0 = 0``.

        Raises:
            ParameterError: ``dt <= 0``, a position outside the square, a non-finite or
                too fast initial velocity.
        """
        self.params = params
        self.dt = check_real("dt", dt, low=0.0, low_open=True)
        self._position = check_point("position", position, in_square=True)
        self._velocity = check_point("velocity", velocity)
        speed = float(np.hypot(self._velocity[0], self._velocity[1]))
        if speed > params.dynamics.h_vel:
            raise ParameterError(
                f"velocity = {velocity!r} has speed {speed!r}, outside the allowed range "
                f"[0.0, h_vel = {params.dynamics.h_vel!r}]"
            )
        self._motion = MotionLaw(params.motion, self.dt)
        self._spray = SprayLaw(params.spray, self.dt)
        self._step = 0
        self._controlled = False  # control() done at this step, advance() due

    @property
    def step(self) -> int:
        """Index ``k`` of the current time ``t_k = k dt``."""
        return self._step

    @property
    def t(self) -> float:
        """Current time ``t_k``."""
        return self._step * self.dt

    @property
    def position(self) -> np.ndarray:
        """Position at ``t_k`` (a copy)."""
        return self._position.copy()

    @property
    def velocity(self) -> np.ndarray:
        """Velocity at ``t_k`` (a copy)."""
        return self._velocity.copy()

    @property
    def position_xy(self) -> tuple[float, float]:
        """Position at ``t_k`` as two Python floats (no array made)."""
        x, y = self._position.tolist()
        return (x, y)

    @property
    def velocity_xy(self) -> tuple[float, float]:
        """Velocity at ``t_k`` as two Python floats (no array made)."""
        x, y = self._velocity.tolist()
        return (x, y)

    @property
    def sprayed(self) -> float:
        """Neutraliser spent so far."""
        return self._spray.sprayed

    @property
    def remaining(self) -> float:
        """Neutraliser left (``inf`` when unlimited)."""
        return self._spray.remaining

    @property
    def motion_integral(self) -> np.ndarray:
        """Last value of the motion law's integral ``D^{-beta}(lbar - l)``."""
        return self._motion.integral

    @property
    def spray_integral(self) -> float:
        """Last value of the spray law's integral ``D^{-gamma} phibar``."""
        return self._spray.integral

    def is_on(self, t: float) -> bool:
        """Whether control acts at time ``t`` (``t >= t_on`` up to step-time rounding)."""
        return t >= self.params.t_on - _TIME_TOLERANCE * self.dt

    def control(self, t_k: float, centroid: ArrayLike, mass: float, mean: float) -> Command:
        """Compute the motion input (eq. 20 / 23) and spray rate (eq. 26) at ``t_k``.

        Args:
            t_k: the robot's current time (``step * dt``).
            centroid: desired position ``lbar`` (eq. 13), held between coverage refreshes.
            mass: cell mass ``M`` (eq. 12); used by the mass-scaled form only.
            mean: mean concentration ``phibar`` over cell ∩ sensing disc (section 4.5).

        Raises:
            ParameterError: a non-finite input.
            StepOrderError: ``t_k`` is not the robot's time, or ``control`` was already
                called at this step.
        """
        if self._controlled:
            raise StepOrderError(f"control called twice at step {self._step}; call advance first")
        if abs(t_k - self.t) > _TIME_TOLERANCE * self.dt:
            raise StepOrderError(
                f"t_k = {t_k!r} is not the robot's time {self.t!r} (step {self._step})"
            )
        target = check_point("centroid", centroid)
        mass = check_real("mass", mass)
        mean = check_real("mean", mean)
        if not self.is_on(t_k):
            command = Command(np.zeros(2), 0.0)
        else:
            force = self._motion.force(self._position, target, mass)
            law = self.params.dynamics.law
            motion = law.viscous_input(force, self._velocity, self.params.motion.hv)  # eq. (18)
            command = Command(motion, self._spray.rate(mean))
        self._controlled = True
        return command

    def advance(self, u_l: ArrayLike) -> None:
        """Integrate the dynamics from ``t_k`` to ``t_{k+1}`` under the motion input ``u_l``.

        Raises:
            ParameterError: a non-finite input.
            StepOrderError: ``control`` was not called at this step.
        """
        if not self._controlled:
            raise StepOrderError(f"advance called at step {self._step} before control")
        u = check_point("u_l", u_l)
        self._position, self._velocity = integrate(
            self.params.dynamics, self._position, self._velocity, u, self.dt
        )
        self._controlled = False
        self._step += 1
