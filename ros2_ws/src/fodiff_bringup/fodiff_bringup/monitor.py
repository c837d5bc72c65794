"""Watch a running graph: collect every lockstep message into the core's time series.

The monitor subscribes to the lockstep topics like any other node and turns the messages into
the same snapshots the nodes exchange, so a graph's run ends as a ``RunResult``, the very
object the headless driver returns (and can be compared with it number for number).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fodiff_core.driver import RunResult, SeriesRecorder
from fodiff_core.scenario import Scenario
from fodiff_core.sensing import SensorNetwork
from fodiff_core.system import CoverageSnapshot, FieldSnapshot, SprayCommandData
from fodiff_msgs.msg import CoverageState, FieldState, SprayCommand
from fodiff_ros.convert import (
    coverage_snapshot,
    field_snapshot,
    spray_command_data,
)
from fodiff_ros.graph import (
    COVERAGE_STATE_TOPIC,
    FIELD_STATE_TOPIC,
    MONITOR_NODE,
    spray_topic,
)
from fodiff_ros.qos import LOCKSTEP, with_depth
from fodiff_ros.transport import TransportNode

Progress = Callable[[FieldSnapshot], None]
MONITOR_DEPTH = 5000  # messages per topic the monitor may lag behind without losing any


class StepAssembler:
    """Gathers the three kinds of message of each step; records a step once all of it is in.

    FieldState(k), CoverageState(k) and the robots' SprayCommand(k) (which carry the
    positions at t_k, so ActuatorState is not needed) arrive in any order, so every part is
    held by step until the step is complete (a lost robot is simply absent). The first
    message of a kind for a step counts, as in the nodes; a repeat is ignored. With
    ``metrics_only`` a step is complete with its FieldState, and only the field's metrics
    are recorded (the robots' rows stay NaN).
    """

    def __init__(self, scenario: Scenario, *, metrics_only: bool = False) -> None:
        self.scenario = scenario
        self.metrics_only = metrics_only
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
            if field is None:
                return
            if self.metrics_only:
                self.recorder.record_field(field)
            else:
                coverage = self.coverage.get(step, {}).get(0)
                if coverage is None:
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


class MonitorNode(TransportNode):
    """Assembles a run's time series from the lockstep topics.

    It listens like any node, on the bus of its process if it has one (then it gets the very
    snapshots the nodes publish), else over DDS; not to the robots' states, since the spray
    commands carry the same positions and every subscriber costs each publish a delivery.
    With ``metrics_only`` it listens to field/state alone, which is all the paper's tables
    and the run summary need: one delivery a step instead of six between processes.
    """

    def __init__(
        self,
        scenario: Scenario,
        progress: Progress | None = None,
        *,
        metrics_only: bool = False,
        **kwargs: Any,
    ) -> None:
        super().__init__(MONITOR_NODE, **kwargs)
        self.scenario = scenario
        self.steps = StepAssembler(scenario, metrics_only=metrics_only)
        self.progress = progress
        qos = with_depth(LOCKSTEP, MONITOR_DEPTH)
        settings = scenario.field
        self.listen(
            FieldState,
            FIELD_STATE_TOPIC,
            qos,
            self._on_field,
            field_snapshot,
            *SensorNetwork.of(scenario).subdivisions,
            settings.dt,
        )
        if metrics_only:
            return
        self.listen(
            CoverageState,
            COVERAGE_STATE_TOPIC,
            qos,
            self.steps.add_coverage,
            coverage_snapshot,
            settings.dt,
        )
        for robot_id in range(scenario.robots.count):
            self.listen(
                SprayCommand,
                spray_topic(robot_id),
                qos,
                self.steps.add_command,
                spray_command_data,
                robot_id,
            )

    def _on_field(self, snapshot: FieldSnapshot) -> None:
        self.steps.add_field(snapshot)
        if self.progress is not None:
            self.progress(snapshot)
