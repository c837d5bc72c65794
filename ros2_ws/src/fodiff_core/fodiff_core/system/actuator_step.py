"""ActuatorStep: one actuator node's state machine over its Robot (lockstep step 3).

ActuatorBatch: every robot's at once, as arrays (the headless driver's).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from fodiff_core.control import Robot, RobotBatch
from fodiff_core.errors import StepOrderError, check_int
from fodiff_core.scenario import Scenario, robot_path
from fodiff_core.system.builders import robot_params
from fodiff_core.system.snapshots import ActuatorSnapshot, CoverageSnapshot, SprayCommandData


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
        # motion.path = waypoints, circle, line: the robot is where its path is (open loop);
        # its spray law stays closed-loop (eq. 26 on its cell's mean).
        self._path = robot_path(scenario, robot_id) if self._enabled else None
        self._step = 0
        self._motion: np.ndarray | None = None
        self._state = self._made_state()

    @property
    def step(self) -> int:
        """Current step k."""
        return self._step

    def state(self) -> ActuatorSnapshot:
        """Position, velocity and neutraliser sprayed at ``t_k``."""
        return self._state

    def _made_state(self) -> ActuatorSnapshot:
        """``state()`` of the robot as it is now (made once a step)."""
        position, velocity = self._robot.position_xy, self._robot.velocity_xy
        if self._path is not None:
            t = self._step * self.scenario.field.dt
            position, velocity = self._path.position(t), self._path.velocity(t)
        return ActuatorSnapshot(
            step=self._step,
            robot_id=self.robot_id,
            position=position,
            velocity=velocity,
            sprayed=self._robot.sprayed,
        )

    def control(
        self, step: int, centroid: Sequence[float] | np.ndarray, mass: float, mean: float
    ) -> SprayCommandData:
        """Compute motion (eq. 20/23) and spray (eq. 26) at ``t_k`` from the robot's cell.

        The inputs come from a CoverageSnapshot, checked where it was made or received, and
        are not checked again.

        Args:
            step: k, from CoverageState(k).
            centroid: The cell's held centroid (eq. 13), a finite 2-vector.
            mass: The cell's mass (eq. 12), finite.
            mean: Mean concentration over cell ∩ sensing disc, in the controllers' unit,
                finite.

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
        if self._enabled:
            self._motion, rate = self._robot.command(self._robot.t, centroid, mass, mean)
            if self._path is not None:  # the path moves the robot, not the motion law
                self._motion = np.zeros(2)
        else:
            self._motion, rate = np.zeros(2), 0.0
        position = self._state.position  # where it sprays: ActuatorState(k)'s position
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
            self._robot.move(self._motion)
        self._motion = None
        self._step += 1
        self._state = self._made_state()
        return self._state


class ActuatorBatch:
    """Every robot's ``ActuatorStep`` at once, stepped as arrays (the headless driver's).

    One ``RobotBatch`` holds all robots; each robot's numbers are bit for bit those of its
    own ``ActuatorStep`` (the ROS actuator node's), as the batch is elementwise across
    robots. A robot missing from a step's ``live`` ids (lost) gets no command; its row
    keeps being stepped on its own position as centroid, mass 1 and mean 0, and is not read.
    """

    def __init__(self, scenario: Scenario) -> None:
        """Place every robot at its initial position from the scenario."""
        self.scenario = scenario
        self._enabled = scenario.control.enabled
        self._robots = RobotBatch(
            robot_params(scenario), scenario.field.dt, scenario.robots.positions()
        )
        # motion.path = waypoints, circle, line: each robot is where its path is (open loop),
        # as in ActuatorStep; the spray laws stay closed-loop.
        self._ids = list(range(self._robots.robots))
        paths = [robot_path(scenario, i) for i in self._ids] if self._enabled else []
        self._paths = {robot_id: path for robot_id, path in enumerate(paths) if path is not None}
        self._step = 0
        self._motion: np.ndarray | None = None
        self._where: list[tuple[float, float]] = []  # positions at t_k, by robot id
        self._states = self._made_states()

    @property
    def step(self) -> int:
        """Current step k."""
        return self._step

    def states(self) -> dict[int, ActuatorSnapshot]:
        """Every robot's ActuatorState(k), by robot id (a new dict, the caller's to change)."""
        return dict(self._states)

    def _made_states(self) -> dict[int, ActuatorSnapshot]:
        """``states()`` of the robots as they are now (made once a step, in one pass).

        Also keeps each robot's position at ``t_k`` (its path's, or its dynamics'), where
        ``control`` makes it spray.
        """
        robots = self._robots
        positions, velocities = robots.rows_xy()
        t = self._step * self.scenario.field.dt
        for robot_id, path in self._paths.items():
            positions[robot_id] = path.position(t)
            velocities[robot_id] = path.velocity(t)
        self._where = positions
        step = self._step
        # positional arguments: a frozen dataclass is made a third faster so (8 a step)
        return {
            robot_id: ActuatorSnapshot(step, robot_id, position, velocity, sprayed)
            for robot_id, (position, velocity, sprayed) in enumerate(
                zip(positions, velocities, robots.sprayed.tolist(), strict=True)
            )
        }

    def control(
        self, step: int, coverage: CoverageSnapshot, live: Sequence[int]
    ) -> list[SprayCommandData]:
        """Every live robot's ``ActuatorStep.control`` at ``t_k``, from its cell in ``coverage``.

        Args:
            step: k, from CoverageState(k).
            coverage: CoverageState(k), holding a cell for each robot in ``live``.
            live: The robots stepped (not lost), in the order of the commands returned.

        Raises:
            StepOrderError: ``step`` is not the robots' step, or control ran twice.
        """
        if step != self._step:
            raise StepOrderError(f"coverage for step {step}; the robots are at step {self._step}")
        if self._motion is not None:
            raise StepOrderError(f"control called twice at step {step}")
        robots = self._robots
        where = self._where
        if self._enabled:
            # The cells come from a CoverageSnapshot, checked where it was made or received:
            # not checked again (as ActuatorStep's). A lost row steps on its own position
            # as centroid, mass 1 and mean 0.
            cells = coverage.cells
            ids = self._ids
            # every robot live and in the coverage, in id order: the usual case, one array
            # (centroid, mass, mean) a row and three views of it
            if [cell.robot_id for cell in cells] == ids and live == ids:
                inputs = np.array(
                    [(*cell.centroid, cell.mass, cell.mean) for cell in cells], dtype=np.float64
                )
                centroids, masses, means = inputs[:, :2], inputs[:, 2], inputs[:, 3]
            else:
                centroids = robots.positions
                masses = np.ones(robots.robots)
                means = np.zeros(robots.robots)
                for robot_id in live:
                    cell = coverage.cell(robot_id)
                    centroids[robot_id] = cell.centroid
                    masses[robot_id] = cell.mass
                    means[robot_id] = cell.mean
            command = robots.command(robots.t, centroids, masses, means)
            self._motion, rates = command.motion, command.spray_rates.tolist()
            for robot_id in self._paths:  # the paths move those robots, not the motion law
                self._motion[robot_id] = 0.0
        else:
            self._motion, rates = np.zeros((robots.robots, 2)), [0.0] * robots.robots
        return [
            SprayCommandData(step, robot_id, where[robot_id], rates[robot_id]) for robot_id in live
        ]

    def advance(self) -> dict[int, ActuatorSnapshot]:
        """Integrate every robot to ``t_{k+1}``; return the ActuatorState(k+1) by robot id.

        Raises:
            StepOrderError: ``control`` was not called at this step.
        """
        if self._motion is None:
            raise StepOrderError(f"advance at step {self._step} before control")
        if self._enabled:
            self._robots.move(self._motion)
        self._motion = None
        self._step += 1
        self._states = self._made_states()
        return self.states()
