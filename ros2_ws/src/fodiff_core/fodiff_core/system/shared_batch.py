"""Actuators of one process sharing one ActuatorBatch: each robot's node reads its row.

In the one-process graph every actuator node gets the coordinator's very CoverageSnapshot
(on the local bus). The first node to handle CoverageState(k) steps the whole batch, every
robot at once as the headless driver does; each node then takes its own robot's command and
state. A row's numbers are bit for bit those of the robot's own ``ActuatorStep`` (the batch
is elementwise across robots), so the layouts still agree exactly. A node alone in its
process, or one that rejoins a run, steps a ``RejoinedActuator`` of its own instead: both
are an ``ActuatorCore``.
"""

from __future__ import annotations

from typing import Protocol

from fodiff_core.errors import ParameterError, StepOrderError, check_int
from fodiff_core.scenario import Scenario
from fodiff_core.system.actuator_step import ActuatorBatch
from fodiff_core.system.snapshots import ActuatorSnapshot, CoverageSnapshot, SprayCommandData


class ActuatorCore(Protocol):
    """What an actuator node steps: its robot's state, command and advance, in lockstep."""

    @property
    def robot_id(self) -> int:
        """The robot's id."""
        ...

    @property
    def step(self) -> int:
        """Current step k of the graph."""
        ...

    def state(self) -> ActuatorSnapshot:
        """ActuatorState(k)."""
        ...

    def control_from(self, coverage: CoverageSnapshot) -> SprayCommandData:
        """SprayCommand(k) from the robot's cell in CoverageState(k).

        Raises:
            KeyError: the robot has no cell in ``coverage``; its core is left as it was.
        """
        ...

    def advance(self) -> ActuatorSnapshot:
        """Integrate to ``t_{k+1}``; ActuatorState(k+1)."""
        ...


class SharedBatch:
    """One ``ActuatorBatch`` of every robot of ``scenario``, stepped once per CoverageState.

    Robots without a cell in a step's coverage (lost, or without a node) are stepped as the
    headless driver steps them, and never read.
    """

    def __init__(self, scenario: Scenario) -> None:
        """Place every robot at its initial position from the scenario."""
        self.scenario = scenario
        self._batch = ActuatorBatch(scenario)
        self._coverage: CoverageSnapshot | None = None  # the last CoverageState stepped
        self._commands: dict[int, SprayCommandData] = {}  # its commands, by robot id
        self._states = self._batch.states()  # ActuatorState at the batch's step
        self._earlier: dict[int, ActuatorSnapshot] = {}  # and at the step before
        self._rows: set[int] = set()

    def row(self, robot_id: int) -> BatchRow:
        """The row of robot ``robot_id`` (one per robot), at step 0.

        Raises:
            ParameterError: ``robot_id`` is not a robot of the scenario, or has a row already.
        """
        count = self.scenario.robots.count
        check_int("robot_id", robot_id, low=0, high=count - 1)
        if robot_id in self._rows or self._batch.step > 0:
            raise ParameterError(
                f"robot_id = {robot_id}: this shared batch gave its row already or has "
                f"stepped (step {self._batch.step}); allowed: one row per robot, before step 1"
            )
        self._rows.add(robot_id)
        return BatchRow(self, robot_id)

    def command(self, coverage: CoverageSnapshot, robot_id: int) -> SprayCommandData:
        """SprayCommand(k) of ``robot_id``, stepping every robot on the first call for k.

        Raises:
            StepOrderError: ``coverage`` is not for the batch's step, or is another
                CoverageState of a step already stepped.
            KeyError: the robot has no cell in ``coverage``.
        """
        stepped = self._coverage
        if stepped is None or coverage.step != stepped.step:
            self._step(coverage)
        elif coverage is not stepped:
            raise StepOrderError(
                f"robot {robot_id}: another CoverageState for step {coverage.step}; the rows "
                "of a shared batch must all get the same one"
            )
        return self._commands[robot_id]

    def state(self, robot_id: int, step: int) -> ActuatorSnapshot:
        """ActuatorState(``step``) of ``robot_id``: the batch's step or the one before.

        Raises:
            StepOrderError: ``step`` is neither.
        """
        if step == self._batch.step:
            return self._states[robot_id]
        if step == self._batch.step - 1:
            return self._earlier[robot_id]
        raise StepOrderError(
            f"robot {robot_id}: state of step {step}; the shared batch is at step "
            f"{self._batch.step}"
        )

    def _step(self, coverage: CoverageSnapshot) -> None:
        """Control every robot at ``coverage.step`` and integrate all to the next step."""
        live = [cell.robot_id for cell in coverage.cells]
        commands = self._batch.control(coverage.step, coverage, live)
        self._earlier, self._states = self._states, self._batch.advance()
        self._coverage = coverage
        self._commands = {command.robot_id: command for command in commands}


class BatchRow:
    """One robot's ``ActuatorCore`` in a ``SharedBatch``: its own step, the batch's numbers."""

    def __init__(self, shared: SharedBatch, robot_id: int) -> None:
        """Row ``robot_id`` of ``shared`` at step 0 (see ``SharedBatch.row``)."""
        self._shared = shared
        self._robot_id = robot_id
        self._step = 0
        self._controlled = False

    @property
    def robot_id(self) -> int:
        """The robot's id."""
        return self._robot_id

    @property
    def shared(self) -> SharedBatch:
        """The batch this row belongs to."""
        return self._shared

    @property
    def step(self) -> int:
        """Current step k."""
        return self._step

    def state(self) -> ActuatorSnapshot:
        """ActuatorState(k)."""
        return self._shared.state(self._robot_id, self._step)

    def control_from(self, coverage: CoverageSnapshot) -> SprayCommandData:
        """SprayCommand(k) from CoverageState(k), as ``ActuatorStep.control`` on its cell.

        Raises:
            StepOrderError: ``coverage`` is not for the robot's step, or control ran twice.
            KeyError: the robot has no cell in ``coverage``.
        """
        if coverage.step != self._step:
            raise StepOrderError(
                f"robot {self._robot_id}: coverage for step {coverage.step}; the robot is at "
                f"step {self._step}"
            )
        if self._controlled:
            raise StepOrderError(
                f"robot {self._robot_id}: control called twice at step {self._step}"
            )
        command = self._shared.command(coverage, self._robot_id)  # KeyError if lost
        self._controlled = True
        return command

    def advance(self) -> ActuatorSnapshot:
        """ActuatorState(k+1), integrated by the batch.

        Raises:
            StepOrderError: ``control_from`` was not called at this step.
        """
        if not self._controlled:
            raise StepOrderError(
                f"robot {self._robot_id}: advance at step {self._step} before control"
            )
        self._controlled = False
        self._step += 1
        return self._shared.state(self._robot_id, self._step)
