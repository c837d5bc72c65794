"""ActuatorStep: one actuator node's state machine over its Robot (lockstep step 3)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from fodiff_core.control import Robot
from fodiff_core.errors import StepOrderError, check_int
from fodiff_core.openloop import WaypointPath
from fodiff_core.scenario import Scenario
from fodiff_core.system.builders import robot_params
from fodiff_core.system.snapshots import ActuatorSnapshot, SprayCommandData


class ActuatorStep:
    """One robot: control at ``t_k`` from its cell, spray command, then dynamics to ``t_{k+1}``.

    With ``control.enabled`` false the robot holds its initial position and never sprays
    (the uncontrolled runs of Tables 1-2).
    """

    def __init__(self, scenario: Scenario, robot_id: int) -> None:
        """Place robot ``robot_id`` at its initial position from the scenario.

        Raises:
            ParameterError: ``robot_id`` is not in ``[0, robots.count - 1]``.
        """
        count = scenario.robots.count
        self.robot_id = check_int("robot_id", robot_id, low=0, high=count - 1)
        self.scenario = scenario
        self._enabled = scenario.control.enabled
        self._robot = Robot(
            robot_params(scenario), scenario.field.dt, scenario.robots.positions()[robot_id]
        )
        # motion.path = waypoints: the robot is where its path is (open loop); its spray law
        # stays closed-loop (eq. 26 on its cell's mean).
        self._path = WaypointPath.of(scenario, robot_id) if self._enabled else None
        self._step = 0
        self._motion: np.ndarray | None = None

    @property
    def step(self) -> int:
        """Current step k."""
        return self._step

    def state(self) -> ActuatorSnapshot:
        """Position, velocity and neutraliser sprayed at ``t_k``."""
        position, velocity = self._robot.position_xy, self._robot.velocity_xy
        if self._path is not None:
            t = self._step * self.scenario.field.dt
            position, velocity = self._path.position(t), self._path.velocity(t)
        return ActuatorSnapshot(
            step=self._step,
            robot_id=self.robot_id,
            position=position,
            velocity=velocity,
            sprayed=float(self._robot.sprayed),
        )

    def control(
        self, step: int, centroid: npt.ArrayLike, mass: float, mean: float
    ) -> SprayCommandData:
        """Compute motion (eq. 20/23) and spray (eq. 26) at ``t_k`` from the robot's cell.

        Args:
            step: k, from CoverageState(k).
            centroid: The cell's held centroid (eq. 13).
            mass: The cell's mass (eq. 12).
            mean: Mean concentration over cell ∩ sensing disc, in the controllers' unit.

        Returns:
            The spray over ``[t_k, t_{k+1}]``, at the position at ``t_k``.

        Raises:
            StepOrderError: ``step`` is not the robot's step, or control ran twice.
        """
        if step != self._step:
            raise StepOrderError(
                f"robot {self.robot_id}: coverage for step {step}; the robot is at step "
                f"{self._step}"
            )
        if self._motion is not None:
            raise StepOrderError(f"robot {self.robot_id}: control called twice at step {step}")
        position = self._robot.position_xy if self._path is None else self.state().position
        if self._enabled:
            command = self._robot.control(self._robot.t, centroid, mass, mean)
            self._motion, rate = command.motion, float(command.spray_rate)
            if self._path is not None:  # the path moves the robot, not the motion law
                self._motion = np.zeros(2)
        else:
            self._motion, rate = np.zeros(2), 0.0
        return SprayCommandData(step=step, robot_id=self.robot_id, position=position, rate=rate)

    def advance(self) -> ActuatorSnapshot:
        """Integrate the dynamics to ``t_{k+1}`` and return ActuatorState(k+1).

        Raises:
            StepOrderError: ``control`` was not called at this step.
        """
        if self._motion is None:
            raise StepOrderError(
                f"robot {self.robot_id}: advance at step {self._step} before control"
            )
        if self._enabled:
            self._robot.advance(self._motion)
        self._motion = None
        self._step += 1
        return self.state()
