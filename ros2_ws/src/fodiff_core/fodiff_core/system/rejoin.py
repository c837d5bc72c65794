"""A robot that rejoins a running graph: a fresh ActuatorStep whose steps start later.

A robot restarted with its id after it was lost rejoins at the next coverage step R
(``rejoin_step``), from its own start position and with its controllers' memory starting
afresh: its own clock starts at 0 at ``t_R``. The headless driver and the actuator node use
the same class, so both layouts give the same numbers through a rejoin.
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
    """The first coverage-period boundary after ``step``: where a robot announced then joins."""
    period = scenario.cvt_steps
    return (step // period + 1) * period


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
