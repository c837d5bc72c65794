"""Watch a running graph: collect every lockstep message into the core's time series.

The monitor subscribes to the lockstep topics like any other node and turns the messages into
the same snapshots the nodes exchange, so a graph's run ends as a ``RunResult``, the very
object the headless driver returns (and can be compared with it number for number).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

from fodiff_core.driver import RunResult, SeriesRecorder
from fodiff_core.scenario import Scenario
from fodiff_core.sensing import FieldReadings
from fodiff_core.system import CoverageSnapshot, FieldSnapshot, SprayCommandData
from fodiff_msgs.msg import CoverageState, FieldState, RunEvent, SprayCommand
from fodiff_ros.convert import (
    coverage_snapshot,
    field_snapshot,
    spray_command_data,
)
from fodiff_ros.events import EventKind, RunEventData, run_event_data
from fodiff_ros.graph import (
    COVERAGE_STATE_TOPIC,
    EVENTS_TOPIC,
    FIELD_NODE,
    FIELD_STATE_TOPIC,
    MONITOR_NODE,
    actuator_node,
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
        # robot id -> [first, end) steps the field went without its sprays (its events)
        self.spray_gaps: dict[int, list[list[float]]] = {}
        self.recorded = -1

    def add_field(self, snapshot: FieldSnapshot) -> None:
        self._hold(self.fields, snapshot.step, 0, snapshot)

    def add_coverage(self, snapshot: CoverageSnapshot) -> None:
        self._hold(self.coverage, snapshot.step, 0, snapshot)

    def add_command(self, data: SprayCommandData) -> None:
        self._hold(self.commands, data.step, data.robot_id, data)

    def add_event(self, event: RunEventData) -> None:
        """The field's losses and rejoins: the steps whose sprays not to wait for.

        A robot that died after its ActuatorState(k) still has a cell in CoverageState(k),
        but no SprayCommand(k) ever comes; the field's LOST event says so.
        """
        if event.node != FIELD_NODE:
            return
        gaps = self.spray_gaps.setdefault(event.robot_id, [])
        if event.kind is EventKind.LOST:
            gaps.append([event.step, math.inf])
            # A robot killed while publishing may have reached this monitor with a spray
            # the field never got: the steps recorded since are the field's, without it.
            self.recorder.positions[event.step :, event.robot_id] = math.nan
            self.recorder.spray_rates[event.step :, event.robot_id] = math.nan
        elif event.kind is EventKind.REJOINED and gaps:
            gaps[-1][1] = event.step
        self._record_ready()

    def _died_after(self, robot_id: int, step: int) -> bool:
        """Whether the field lost the robot right after ``step``: its last spray, of ``step``,
        reached the field but may never reach this monitor (the robot died publishing it;
        it was sent 2 lockstep timeouts before the loss, so it is not merely late)."""
        return any(first == step + 1 for first, _ in self.spray_gaps.get(robot_id, ()))

    def _sprays(self, robot_id: int, step: int) -> bool:
        """Whether the field applied (so the monitor awaits) the robot's spray of ``step``."""
        return not any(first <= step < end for first, end in self.spray_gaps.get(robot_id, ()))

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
                ids = [
                    cell.robot_id for cell in coverage.cells if self._sprays(cell.robot_id, step)
                ]
                commands = self.commands.get(step, {})
                missing = set(ids) - set(commands)
                if missing and not all(self._died_after(i, step) for i in missing):
                    return
                self.recorder.record(field, coverage, [commands[i] for i in ids if i in commands])
            for parts in (self.fields, self.coverage, self.commands):
                parts.pop(step, None)
            self.recorded = step

    @property
    def complete(self) -> bool:
        """True once the last step of the run is recorded."""
        return self.recorded >= self.scenario.n_steps

    def result(self) -> RunResult:
        """The time series of the steps recorded so far (steps 0..``recorded``).

        A run cut short (a node killed, Ctrl-C) gives fewer rows than the scenario's
        steps: tables, summaries and figures then never show times that were not simulated.
        """
        full = self.recorder.result(self.scenario)
        rows = self.recorded + 1
        if rows == full.t.shape[0]:
            return full
        series = [item.name for item in dataclasses.fields(full) if item.name != "scenario"]
        return dataclasses.replace(full, **{name: getattr(full, name)[:rows] for name in series})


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
        self.events: list[RunEventData] = []  # robots lost and rejoined, refusals
        qos = with_depth(LOCKSTEP, MONITOR_DEPTH)
        settings = scenario.field
        self.listen(
            RunEvent, EVENTS_TOPIC, qos, self._on_event, run_event_data, scenario.robots.count
        )
        self.listen(
            FieldState,
            FIELD_STATE_TOPIC,
            qos,
            self._on_field,
            field_snapshot,
            *FieldReadings.of(scenario).subdivisions,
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
                writer=actuator_node(robot_id),
            )

    def _on_event(self, event: RunEventData) -> None:
        self.events.append(event)
        self.steps.add_event(event)
        if event.kind is EventKind.LOST and event.node == FIELD_NODE:
            self.release_writer(spray_topic(event.robot_id))  # a restart pins its own writer

    def _on_field(self, snapshot: FieldSnapshot) -> None:
        self.steps.add_field(snapshot)
        if self.progress is not None:
            self.progress(snapshot)
