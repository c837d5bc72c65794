"""Robots: dynamics + FOPI motion law + FOPI spray law, stepped in lockstep.

``RobotBatch`` steps robots of the same parameters as arrays, one robot per row; every
operation is elementwise across robots, so each row gets the bits of that robot stepped
alone. ``Robot`` is the batch of one (an actuator node's robot).

Per step ``k`` (time ``t_k = k dt``) the owner calls ``control(t_k, centroid, mass, mean)``
and then ``advance(u_l)``, which integrates to ``t_{k+1}``. Control is off before ``t_on``
(no force, no spray, integrals untouched); the integrals' first sample is the first step
with ``t_k >= t_on`` (section 5.2: control starts at 1.0 s).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from fodiff_core.control.checks import check_point
from fodiff_core.control.dynamics import Dynamics, integrate
from fodiff_core.control.laws import ForceLaw, motion_law, spray_law
from fodiff_core.control.motion import MotionGains, MotionLaw
from fodiff_core.control.spray import FOPISpray, SprayGains, SprayLaw
from fodiff_core.errors import ParameterError, StepOrderError, check_finite_array, check_real
from fodiff_core.fractional.stacked import StackedRLIntegral, stackable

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


class BatchCommand(NamedTuple):
    """What the robots of a batch decide at ``t_k``, one robot per row."""

    motion: np.ndarray  # (robots, 2)
    spray_rates: np.ndarray  # (robots,)


def _rows(name: str, value: ArrayLike, shape: tuple[int, ...]) -> np.ndarray:
    """Return ``value`` as a finite float64 array of ``shape``, or raise ParameterError."""
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} = {value!r} is not a real array of shape {shape}") from None
    if array.shape != shape:
        raise ParameterError(f"{name} has shape {array.shape}, expected {shape}")
    check_finite_array(name, array, f"finite reals of shape {shape}")
    return array


class _Stacked(NamedTuple):
    """The FOPI motion and spray laws of a batch, whose two integrals are stepped as one."""

    motion: MotionLaw
    spray: FOPISpray
    integrals: StackedRLIntegral


def _stacked(motion: ForceLaw, spray: SprayLaw, dt: float, robots: int) -> _Stacked | None:
    """The laws with their integrals stacked, if both are the built-in FOPI laws (or their PI,
    P forms) and their integrals ``stackable``; None otherwise."""
    law = spray.law
    if not (isinstance(motion, MotionLaw) and isinstance(law, FOPISpray)):
        return None
    specs = (motion.gains.integral_spec, law.gains.integral_spec)
    if not stackable(specs, dt):
        return None
    return _Stacked(motion, law, StackedRLIntegral(specs, dt, ((robots, 2), (robots,))))


class RobotBatch:
    """The states of ``robots`` robots of the same parameters and their controllers.

    With the built-in laws and an SOE history (the scenarios' default), the motion and
    spray integrals of all robots are one ``StackedRLIntegral`` (the laws' own integrals
    are then not stepped): the same bits, half the numpy calls a step.
    """

    def __init__(
        self,
        params: RobotParams,
        dt: float,
        positions: ArrayLike,
        velocities: ArrayLike | None = None,
    ) -> None:
        """Place the robots at ``positions`` (``(robots, 2)``, in [0, 1]^2) at ``t_0 = 0``.

        Raises:
            ParameterError: ``dt <= 0``, no robot, a position outside the square, a
                non-finite or too fast initial velocity.
        """
        self.params = params
        self.dt = check_real("dt", dt, low=0.0, low_open=True)
        points = np.array(positions, dtype=np.float64)
        robots = points.shape[0] if points.ndim == 2 and points.shape[0] > 0 else 1
        self._position = _rows("positions", points, (robots, 2))
        if not ((self._position >= 0.0) & (self._position <= 1.0)).all():
            raise ParameterError(
                f"positions = {positions!r} has a point outside the allowed range [0.0, 1.0]^2"
            )
        shape = (robots, 2)
        start = np.zeros(shape) if velocities is None else velocities
        self._velocity = _rows("velocities", start, shape)
        speeds = np.hypot(self._velocity[:, 0], self._velocity[:, 1])
        if (speeds > params.dynamics.h_vel).any():
            raise ParameterError(
                f"velocities = {velocities!r} have speeds {speeds.tolist()!r}, outside the "
                f"allowed range [0.0, h_vel = {params.dynamics.h_vel!r}]"
            )
        self.robots = robots
        self._motion = motion_law(params.motion, self.dt, robots)  # motion.law
        self._spray = spray_law(params.spray, self.dt, robots)  # spray.law
        self._stacked = _stacked(self._motion, self._spray, self.dt, robots)
        # Looked up once: command() runs every step.
        self._order = params.dynamics.law
        self._hv = params.motion.hv
        self._on_from = params.t_on - _TIME_TOLERANCE * self.dt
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
    def positions(self) -> np.ndarray:
        """Positions at ``t_k``, ``(robots, 2)`` (a copy)."""
        return self._position.copy()

    @property
    def velocities(self) -> np.ndarray:
        """Velocities at ``t_k``, ``(robots, 2)`` (a copy)."""
        return self._velocity.copy()

    def position_xy(self, robot: int) -> tuple[float, float]:
        """Position of row ``robot`` at ``t_k`` as two Python floats (no array made)."""
        x, y = self._position[robot].tolist()
        return (x, y)

    def velocity_xy(self, robot: int) -> tuple[float, float]:
        """Velocity of row ``robot`` at ``t_k`` as two Python floats (no array made)."""
        x, y = self._velocity[robot].tolist()
        return (x, y)

    def rows_xy(self) -> tuple[list[tuple[float, float]], list[tuple[float, float]]]:
        """Every row's position and velocity at ``t_k`` as pairs of Python floats."""
        return (
            list(map(tuple, self._position.tolist())),
            list(map(tuple, self._velocity.tolist())),
        )

    @property
    def sprayed(self) -> np.ndarray:
        """Neutraliser spent so far, ``(robots,)``."""
        return self._spray.sprayed

    @property
    def remaining(self) -> np.ndarray:
        """Neutraliser left, ``(robots,)`` (``inf`` when unlimited)."""
        return self._spray.remaining

    @property
    def motion_integrals(self) -> np.ndarray:
        """Last values of the motion law's integral ``D^{-beta}(lbar - l)``, ``(robots, 2)``."""
        if self._stacked is not None:
            return self._stacked.integrals.values[0]
        return self._motion.integral

    @property
    def spray_integrals(self) -> np.ndarray:
        """Last values of the spray law's integral ``D^{-gamma} phibar``, ``(robots,)``."""
        if self._stacked is not None:
            return self._stacked.integrals.values[1]
        return self._spray.integral

    def is_on(self, t: float) -> bool:
        """Whether control acts at time ``t`` (``t >= t_on`` up to step-time rounding)."""
        return t >= self._on_from

    def control(
        self, t_k: float, centroids: ArrayLike, masses: ArrayLike, means: ArrayLike
    ) -> BatchCommand:
        """Compute the motion inputs (eq. 20 / 23) and spray rates (eq. 26) at ``t_k``.

        Args:
            t_k: the robots' current time (``step * dt``).
            centroids: desired positions ``lbar`` (eq. 13), ``(robots, 2)``.
            masses: cell masses ``M`` (eq. 12), ``(robots,)``; used by the mass form only.
            means: mean concentrations ``phibar`` over cell ∩ sensing disc (section 4.5),
                ``(robots,)``.

        Raises:
            ParameterError: a non-finite input or a wrong shape.
            StepOrderError: ``t_k`` is not the robots' time, or ``control`` was already
                called at this step.
        """
        robots = self.robots
        return self.command(
            t_k,
            _rows("centroids", centroids, (robots, 2)),
            _rows("masses", masses, (robots,)),
            _rows("means", means, (robots,)),
        )

    def command(
        self, t_k: float, centroids: np.ndarray, masses: np.ndarray, means: np.ndarray
    ) -> BatchCommand:
        """``control`` for inputs its caller has checked (finite float64 of the shapes)."""
        if self._controlled:
            raise StepOrderError(f"control called twice at step {self._step}; call advance first")
        if abs(t_k - self._step * self.dt) > _TIME_TOLERANCE * self.dt:
            raise StepOrderError(
                f"t_k = {t_k!r} is not the robot's time {self.t!r} (step {self._step})"
            )
        if not t_k >= self._on_from:  # control off (is_on)
            command = BatchCommand(np.zeros((self.robots, 2)), np.zeros(self.robots))
        elif self._stacked is None:
            force = self._motion.force(self._position, centroids, masses)
            motion = self._order.viscous_input(force, self._velocity, self._hv)  # eq. (18)
            command = BatchCommand(motion, self._spray.rate(means))
        else:  # both integrals in one pass, then the laws on their values
            stacked = self._stacked
            error = centroids - self._position
            motion_integral, spray_integral = stacked.integrals.advance((error, means))
            force = stacked.motion.force_of(error, motion_integral, masses)
            motion = self._order.viscous_input(force, self._velocity, self._hv)  # eq. (18)
            rates = self._spray.limit(stacked.spray.rate_of(means, spray_integral))
            command = BatchCommand(motion, rates)
        self._controlled = True
        return command

    def advance(self, motion: ArrayLike) -> None:
        """Integrate the dynamics from ``t_k`` to ``t_{k+1}`` under the inputs ``motion``.

        Raises:
            ParameterError: a non-finite input or a wrong shape.
            StepOrderError: ``control`` was not called at this step.
        """
        self.move(_rows("motion", motion, (self.robots, 2)))

    def move(self, motion: np.ndarray) -> None:
        """``advance`` for inputs its caller has checked (finite float64 ``(robots, 2)``)."""
        if not self._controlled:
            raise StepOrderError(f"advance called at step {self._step} before control")
        self._position, self._velocity = integrate(
            self.params.dynamics, self._position, self._velocity, motion, self.dt
        )
        self._controlled = False
        self._step += 1


class Robot:
    """The state of one robot and its two controllers: a ``RobotBatch`` of one."""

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
        check_real("dt", dt, low=0.0, low_open=True)
        point = check_point("position", position, in_square=True)
        start = check_point("velocity", velocity)
        speed = float(np.hypot(start[0], start[1]))
        if speed > params.dynamics.h_vel:
            raise ParameterError(
                f"velocity = {velocity!r} has speed {speed!r}, outside the allowed range "
                f"[0.0, h_vel = {params.dynamics.h_vel!r}]"
            )
        self._batch = RobotBatch(params, dt, point[np.newaxis], start[np.newaxis])
        self.params = params
        self.dt = self._batch.dt

    @property
    def step(self) -> int:
        """Index ``k`` of the current time ``t_k = k dt``."""
        return self._batch.step

    @property
    def t(self) -> float:
        """Current time ``t_k``."""
        return self._batch.t

    @property
    def position(self) -> np.ndarray:
        """Position at ``t_k`` (a copy)."""
        position: np.ndarray = self._batch.positions[0]
        return position

    @property
    def velocity(self) -> np.ndarray:
        """Velocity at ``t_k`` (a copy)."""
        velocity: np.ndarray = self._batch.velocities[0]
        return velocity

    @property
    def position_xy(self) -> tuple[float, float]:
        """Position at ``t_k`` as two Python floats (no array made)."""
        return self._batch.position_xy(0)

    @property
    def velocity_xy(self) -> tuple[float, float]:
        """Velocity at ``t_k`` as two Python floats (no array made)."""
        return self._batch.velocity_xy(0)

    @property
    def sprayed(self) -> float:
        """Neutraliser spent so far."""
        return float(self._batch.sprayed[0])

    @property
    def remaining(self) -> float:
        """Neutraliser left (``inf`` when unlimited)."""
        return float(self._batch.remaining[0])

    @property
    def motion_integral(self) -> np.ndarray:
        """Last value of the motion law's integral ``D^{-beta}(lbar - l)``."""
        integral: np.ndarray = self._batch.motion_integrals[0]
        return integral

    @property
    def spray_integral(self) -> float:
        """Last value of the spray law's integral ``D^{-gamma} phibar``."""
        return float(self._batch.spray_integrals[0])

    def is_on(self, t: float) -> bool:
        """Whether control acts at time ``t`` (``t >= t_on`` up to step-time rounding)."""
        return self._batch.is_on(t)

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
        target = check_point("centroid", centroid)
        return self.command(t_k, target, check_real("mass", mass), check_real("mean", mean))

    def command(
        self, t_k: float, centroid: Sequence[float] | np.ndarray, mass: float, mean: float
    ) -> Command:
        """``control`` for inputs its caller has checked (a finite 2-vector, finite floats)."""
        x, y = centroid
        inputs = np.array(((x, y, mass, mean),), dtype=np.float64)  # one array, three views
        motion, rates = self._batch.command(t_k, inputs[:, :2], inputs[:, 2], inputs[:, 3])
        return Command(motion[0], rates.item())

    def advance(self, u_l: ArrayLike) -> None:
        """Integrate the dynamics from ``t_k`` to ``t_{k+1}`` under the motion input ``u_l``.

        Raises:
            ParameterError: a non-finite input.
            StepOrderError: ``control`` was not called at this step.
        """
        self.move(check_point("u_l", u_l))

    def move(self, u_l: np.ndarray) -> None:
        """``advance`` for an input its caller has checked (a finite float64 2-vector)."""
        self._batch.move(u_l[np.newaxis])
