"""A robot that rejoins a running graph: a fresh ActuatorStep whose steps start later.

A robot restarted with its id after it was lost rejoins at the next coverage step R
(``rejoin_step``), from its own start position and with its controllers' memory starting
afresh: its own clock starts at 0 at ``t_R``. The headless driver and the actuator node use
the same class, so both layouts give the same numbers through a rejoin. ``RejoinWatch`` is
the restarted robot's side of the protocol: when to start that fresh robot.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from fodiff_core.errors import check_int
from fodiff_core.scenario import Scenario
from fodiff_core.system.actuator_step import ActuatorStep
from fodiff_core.system.snapshots import ActuatorSnapshot, CoverageSnapshot, SprayCommandData


def rejoin_step(scenario: Scenario, step: int) -> int:
    """The first coverage-period boundary after ``step``: where a robot announced then joins.

    The coordinator takes a restart's announcement at its current step, or, when the restart
    announced itself before its old self was declared lost, at the loss step.
    """
    period = scenario.cvt_steps
    return (step // period + 1) * period


class RejoinWatch:
    """What a restarted robot knows of its rejoin: the CoverageStates it has met and the
    rejoin steps the coordinator granted it (its REJOINED events).

    A restart may meet CoverageStates kept from before it started, its old self's cells
    among them, and then one without its cell (its old self's loss), and get its rejoin step
    before or after that one, depending on whether it announced itself before the loss or
    after. It rejoins at the latest granted step still ahead of every CoverageState it has
    met: a step granted to an earlier restart (a kept event) is behind them.
    """

    def __init__(self) -> None:
        self.met = -1  # the latest CoverageState step met
        self.granted = -1  # the latest rejoin step granted

    def meet(self, step: int) -> None:
        """Note CoverageState(``step``)."""
        self.met = max(self.met, step)

    def grant(self, step: int) -> None:
        """Note the coordinator's rejoin step ``step`` for this robot."""
        self.granted = max(self.granted, step)

    @property
    def under_way(self) -> bool:
        """Whether a CoverageState was met: the run started before this robot announced."""
        return self.met >= 0

    def start(self) -> int | None:
        """The step to rejoin at; None while no granted step is ahead."""
        return self.granted if self.granted > self.met else None


class RejoinedActuator:
    """``ActuatorStep`` of robot ``robot_id`` started at step ``start`` instead of 0.

    Its snapshots and commands carry the graph's step numbers; the robot inside runs its
    own steps from 0 (fresh dynamics and controller memory, at its start position).
    """

    def __init__(self, scenario: Scenario, robot_id: int, start: int) -> None:
        """Place the robot at its start position at step ``start`` (>= 0).

        Raises:
            ParameterError: ``robot_id`` is not a robot of the scenario, or ``start`` < 0.
        """
        self.start = check_int("start", start, low=0)
        self._core = ActuatorStep(scenario, robot_id)

    @property
    def robot_id(self) -> int:
        """The robot's id."""
        return self._core.robot_id

    @property
    def step(self) -> int:
        """Current step k of the graph."""
        return self._core.step + self.start

    def state(self) -> ActuatorSnapshot:
        """ActuatorState(k)."""
        return self._shifted(self._core.state())

    def control(
        self, step: int, centroid: Sequence[float] | np.ndarray, mass: float, mean: float
    ) -> SprayCommandData:
        """``ActuatorStep.control`` at graph step ``step`` (SprayCommand(k))."""
        command = self._core.control(step - self.start, centroid, mass, mean)
        return command if self.start == 0 else dataclasses.replace(command, step=step)

    def control_from(self, coverage: CoverageSnapshot) -> SprayCommandData:
        """``control`` on the robot's cell in CoverageState(k).

        Raises:
            KeyError: the robot has no cell in ``coverage``.
        """
        cell = coverage.cell(self.robot_id)
        return self.control(coverage.step, cell.centroid, cell.mass, cell.mean)

    def advance(self) -> ActuatorSnapshot:
        """``ActuatorStep.advance``: ActuatorState(k+1)."""
        return self._shifted(self._core.advance())

    def _shifted(self, snapshot: ActuatorSnapshot) -> ActuatorSnapshot:
        if self.start == 0:
            return snapshot
        return dataclasses.replace(snapshot, step=snapshot.step + self.start)
