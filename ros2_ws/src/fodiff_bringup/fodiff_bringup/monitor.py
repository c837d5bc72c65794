"""Watch a running graph: collect every lockstep message into the core's time series.

The monitor subscribes to the lockstep topics like any other node and turns the messages into
the same snapshots the nodes exchange, so a graph's run ends as a ``RunResult``, the very
object the headless driver returns (and can be compared with it number for number).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial
from typing import Any

from fodiff_core.driver import RunResult, SeriesRecorder
from fodiff_core.scenario import Scenario
from fodiff_core.system import CoverageSnapshot, FieldSnapshot, SprayCommandData
from fodiff_msgs.msg import CoverageState, FieldState, SprayCommand
from fodiff_ros.convert import (
    coverage_snapshot,
    field_snapshot,
    spray_command_data,
)
from fodiff_ros.lockstep_node import LockstepNode
from fodiff_ros.qos import LOCKSTEP, with_depth

Progress = Callable[[FieldSnapshot], None]
MONITOR_DEPTH = 5000  # messages per topic the monitor may lag behind without losing any


class StepAssembler:
    """Gathers the three kinds of message of each step; records a step once all of it is in.

    FieldState(k), CoverageState(k) and the robots' SprayCommand(k) (which carry the
    positions at t_k, so ActuatorState is not needed) arrive in any order, so every part is
    held by step until the step is complete (a lost robot is simply absent). The first
    message of a kind for a step counts, as in the nodes; a repeat is ignored.
    """

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        self.recorder = SeriesRecorder(scenario.n_steps, scenario.robots.count)
        # step -> key -> the first message of that step (key: robot id, or 0 for the field
        # and the coverage, which have one message per step)
        self.fields: dict[int, dict[int, FieldSnapshot]] = {}
        self.coverage: dict[int, dict[int, CoverageSnapshot]] = {}
        self.commands: dict[int, dict[int, SprayCommandData]] = {}
        self.recorded = -1

    def add_field(self, snapshot: FieldSnapshot) -> None:
        self._hold(self.fields, snapshot.step, 0, snapshot)

    def add_coverage(self, snapshot: CoverageSnapshot) -> None:
        self._hold(self.coverage, snapshot.step, 0, snapshot)

    def add_command(self, data: SprayCommandData) -> None:
        self._hold(self.commands, data.step, data.robot_id, data)

    def _hold(self, parts: dict[int, dict[int, Any]], step: int, key: int, item: Any) -> None:
        if step > self.recorded:  # else a repeat of a recorded step
            parts.setdefault(step, {}).setdefault(key, item)
            self._record_ready()

    def _record_ready(self) -> None:
        while True:
            step = self.recorded + 1
            field = self.fields.get(step, {}).get(0)
            coverage = self.coverage.get(step, {}).get(0)
            if field is None or coverage is None:
                return
            ids = [cell.robot_id for cell in coverage.cells]
            commands = self.commands.get(step, {})
            if not set(ids) <= set(commands):
                return
            self.recorder.record(field, coverage, [commands[i] for i in ids])
            for parts in (self.fields, self.coverage, self.commands):
                parts.pop(step, None)
            self.recorded = step

    @property
    def complete(self) -> bool:
        """True once the last step of the run is recorded."""
        return self.recorded >= self.scenario.n_steps

    def result(self) -> RunResult:
        """The time series recorded so far (rows past ``recorded`` stay zero)."""
        return self.recorder.result(self.scenario)


class MonitorNode(LockstepNode):
    """Assembles a run's time series from the lockstep topics, or from taps on its nodes.

    With ``subscribe`` it listens like any node (other processes); not to the robots'
    states, since the spray commands carry the same positions and every subscriber costs each
    publish a delivery. Without, :meth:`watch` taps nodes in this process: they hand over the
    very snapshots they publish, and no message is decoded twice.
    """

    def __init__(
        self,
        scenario: Scenario,
        progress: Progress | None = None,
        *,
        subscribe: bool = True,
        **kwargs: Any,
    ) -> None:
        super().__init__("fodiff_monitor", **kwargs)
        self.scenario = scenario
        self.steps = StepAssembler(scenario)
        self.progress = progress
        if subscribe:
            self._subscribe()

    def watch(self, nodes: Sequence[LockstepNode]) -> None:
        """Take the snapshots ``nodes`` publish straight from them (same process)."""
        for node in nodes:
            node.observers.append(self._observe)

    def _observe(self, snapshot: Any) -> None:
        if isinstance(snapshot, FieldSnapshot):
            self._add_field(snapshot)
        elif isinstance(snapshot, CoverageSnapshot):
            self.steps.add_coverage(snapshot)
        elif isinstance(snapshot, SprayCommandData):
            self.steps.add_command(snapshot)

    def _add_field(self, snapshot: FieldSnapshot) -> None:
        self.steps.add_field(snapshot)
        if self.progress is not None:
            self.progress(snapshot)

    def _subscribe(self) -> None:
        qos = with_depth(LOCKSTEP, MONITOR_DEPTH)
        self.create_subscription(FieldState, "field/state", self._on_field, qos)
        self.create_subscription(CoverageState, "coverage/state", self._on_coverage, qos)
        for robot_id in range(self.scenario.robots.count):
            self.create_subscription(
                SprayCommand,
                f"actuator_{robot_id}/spray",
                partial(self._on_command, robot_id),
                qos,
            )

    def _on_field(self, message: FieldState) -> None:
        settings = self.scenario.field
        snapshot = self.accept(
            "field/state", field_snapshot, message, settings.nx, settings.ny, settings.dt
        )
        if snapshot is not None:
            self._add_field(snapshot)

    def _on_coverage(self, message: CoverageState) -> None:
        snapshot = self.accept("coverage/state", coverage_snapshot, message, self.scenario.field.dt)
        if snapshot is not None:
            self.steps.add_coverage(snapshot)

    def _on_command(self, robot_id: int, message: SprayCommand) -> None:
        data = self.accept(f"actuator_{robot_id}/spray", spray_command_data, message, robot_id)
        if data is not None:
            self.steps.add_command(data)
