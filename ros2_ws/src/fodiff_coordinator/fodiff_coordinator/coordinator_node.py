"""The coordinator node: partitions the sensors among the robots (sections 3.2, 4.1, 4.5).

Once it holds ActuatorState(k) of every live robot, it computes the cells of the robots'
positions at t_k (as a rule while the field still computes phi at t_k); once it also holds
FieldState(k), their masses and mean concentrations. It refreshes the Lloyd centroids on
coverage steps, and publishes CoverageState(k), plus a MarkerArray every ``cvt_period``.
A robot whose ActuatorState(k) does not come within ``lockstep.timeout`` is declared lost.
The numerics are fodiff_core's CoordinatorStep; this node only translates.
"""

from __future__ import annotations

from collections.abc import Sequence
from enum import Enum, auto
from functools import partial
from typing import Any

from fodiff_core.sensing import FieldReadings
from fodiff_core.system import (
    ActuatorSnapshot,
    CoordinatorStep,
    FieldSnapshot,
    Partition,
    rejoin_step,
)
from fodiff_core.system.snapshots import Point
from fodiff_msgs.msg import ActuatorState, CoverageState, FieldState
from fodiff_ros.convert import (
    actuator_snapshot,
    coverage_state_msg,
    field_snapshot,
    step_nanoseconds,
)
from fodiff_ros.events import EventKind
from fodiff_ros.graph import (
    COORDINATOR_NODE,
    COVERAGE_MARKERS_TOPIC,
    COVERAGE_STATE_TOPIC,
    FIELD_STATE_TOPIC,
    actuator_node,
    actuator_state_topic,
)
from fodiff_ros.lockstep_node import (
    EXIT_FAILED,
    EXIT_OK,
    FIELD_WAIT,
    STARTUP_TIMEOUT_SPEC,
    STATE_WAIT,
    TIMEOUT_SPEC,
    LockstepNode,
)
from fodiff_ros.parameters import declare, declare_scenario, reject_unknown
from fodiff_ros.qos import LATEST, LOCKSTEP
from fodiff_ros.runner import main_for
from visualization_msgs.msg import MarkerArray

from fodiff_coordinator.markers import Trails, coverage_markers

# The coordinator's own parameters, besides the scenario's.
OPTIONS = (TIMEOUT_SPEC, STARTUP_TIMEOUT_SPEC)


class Phase(Enum):
    """Where the coordinator is in the protocol."""

    AWAITING_FIELD = auto()  # waiting for FieldState(k); the robots' states may come first
    AWAITING_STATES = auto()  # FieldState(k) is in; waiting for the robots' ActuatorState(k)
    DONE = auto()


class CoordinatorNode(LockstepNode):
    """Turns FieldState(k) and the robots' ActuatorState(k) into CoverageState(k)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(COORDINATOR_NODE, **kwargs)
        self.scenario = declare_scenario(self)
        options = declare(self, OPTIONS)
        self.timeout = float(options[TIMEOUT_SPEC.name])
        self.startup_timeout = float(options[STARTUP_TIMEOUT_SPEC.name])
        reject_unknown(self)
        self.core = CoordinatorStep(self.scenario)
        self.dt_ns = step_nanoseconds(self.scenario.field.dt)
        self.last_step = self.scenario.n_steps
        self.live = set(range(self.scenario.robots.count))
        self.fields: dict[int, FieldSnapshot] = {}
        self.positions: dict[int, dict[int, ActuatorSnapshot]] = {}
        self.partition: Partition | None = None  # of the current step, once its states are in
        # robot id -> (the step it rejoins at, its announcement: ActuatorState(0) of a restart)
        self.joining: dict[int, tuple[int, ActuatorSnapshot]] = {}
        self.announced: dict[int, ActuatorSnapshot] = {}  # of live robots: a restart
        self.phase = Phase.AWAITING_FIELD
        self.trails = Trails()  # the robots' trajectories, for the markers

        self.coverage_publisher = self.create_publisher(
            CoverageState, COVERAGE_STATE_TOPIC, LOCKSTEP
        )
        self.marker_publisher = self.create_publisher(
            MarkerArray, COVERAGE_MARKERS_TOPIC, LATEST
        )
        settings = self.scenario.field
        self.listen(
            FieldState,
            FIELD_STATE_TOPIC,
            LOCKSTEP,
            self._on_field,
            field_snapshot,
            *FieldReadings.of(self.scenario).subdivisions,
            settings.dt,
        )
        for robot_id in sorted(self.live):
            self.listen_bundled(
                ActuatorState,
                actuator_state_topic(robot_id),
                LOCKSTEP,
                self._on_actuators,
                actuator_snapshot,
                robot_id,
                writer=actuator_node(robot_id),
            )
        self.watchdog(self._tick, self.timeout)

    def event_step(self) -> int:
        return self.core.step

    def _on_field(self, snapshot: FieldSnapshot) -> None:
        if snapshot.step < self.core.step or snapshot.step in self.fields:
            return  # already handled (a repeat delivered late)
        self.fields[snapshot.step] = snapshot
        if snapshot.step == self.core.step:
            self.phase = Phase.AWAITING_STATES
        self.start_stepping()
        self.progressed()
        self._compute_ready()

    def _on_actuators(self, snapshots: Sequence[ActuatorSnapshot]) -> None:
        """Take the robots' states (on the bus, those of one step at once)."""
        for snapshot in snapshots:
            self._take_actuator(snapshot)
        self._compute_ready()

    def _take_actuator(self, snapshot: ActuatorSnapshot) -> None:
        if snapshot.robot_id not in self.live:
            self._on_announcement(snapshot)
            return
        if snapshot.step < self.core.step:
            if snapshot.step == 0:  # restarted before it was declared lost: rejoins after
                self.announced[snapshot.robot_id] = snapshot
            return
        self.positions.setdefault(snapshot.step, {}).setdefault(snapshot.robot_id, snapshot)

    def _on_announcement(self, snapshot: ActuatorSnapshot) -> None:
        """A lost robot restarted (ActuatorState(0)): it rejoins at the next coverage step."""
        robot_id = snapshot.robot_id
        if snapshot.step != 0 or robot_id in self.joining or self.phase is Phase.DONE:
            return  # a lost robot's late state, or a repeat
        step = rejoin_step(self.scenario, self.core.step)
        if step > self.last_step:
            self.get_logger().warning(f"robot {robot_id} announced itself after the last rejoin")
            return
        self.joining[robot_id] = (step, snapshot)
        self.get_logger().info(f"robot {robot_id} announced itself again: rejoins at step {step}")
        self.report_change(EventKind.REJOINED, robot_id, step, "announced itself again")

    def _admit_joining(self, step: int) -> None:
        """Robots rejoining at ``step`` are live, at their announced (start) position."""
        for robot_id, (start, announcement) in list(self.joining.items()):
            if start == step:
                del self.joining[robot_id]
                self.live.add(robot_id)
                self.positions.setdefault(step, {})[robot_id] = announcement

    def _compute_ready(self) -> None:
        while self.phase is not Phase.DONE:
            step = self.core.step
            self._admit_joining(step)
            positions = self.positions.get(step, {})
            # The count first: a full subset test on every robot's state is O(m^2) a step.
            if len(positions) < len(self.live) or not self.live.issubset(positions):
                return
            live_positions = {i: positions[i].position for i in sorted(self.live)}
            partition = self.partition
            ids = tuple(live_positions)
            if partition is None or (partition.step, partition.ids) != (step, ids):
                # As a rule before FieldState(k) arrives: the field is still computing it.
                partition = self.partition = self.core.partition(step, live_positions)
            field = self.fields.get(step)
            if field is None:
                return
            self._compute(partition, field, live_positions)

    def _compute(
        self, partition: Partition, field: FieldSnapshot, live_positions: dict[int, Point]
    ) -> None:
        step = partition.step
        snapshot = self.core.cover(partition, field.sensors)
        self.trails.add(step, live_positions)
        self.send(self.coverage_publisher, snapshot, coverage_state_msg, self.dt_ns)
        if snapshot.refreshed or step % self.scenario.cvt_steps == 0:
            self.publish_watched(
                self.marker_publisher,
                partial(coverage_markers, snapshot, live_positions, self.dt_ns, self.trails),
            )
        del self.fields[step]
        self.positions.pop(step, None)
        self.partition = None
        self.progressed()
        if step >= self.last_step:
            self._end(EXIT_OK, f"run complete at step {step}")
        else:
            waiting = self.core.step in self.fields
            self.phase = Phase.AWAITING_STATES if waiting else Phase.AWAITING_FIELD

    def _end(self, exit_code: int, reason: str) -> None:
        self.phase = Phase.DONE
        self.finish(exit_code, reason)

    def _tick(self) -> None:
        if self.phase is Phase.DONE:
            return
        step = self.core.step
        if self.phase is Phase.AWAITING_FIELD:
            limit = FIELD_WAIT * self.timeout + (0.0 if self.started else self.startup_timeout)
            if self.waited() > limit:
                self._end(EXIT_FAILED, f"no FieldState for step {step} within {limit} s")
            return
        limit = STATE_WAIT * self.timeout  # counted from FieldState(k)'s arrival
        if self.waited() <= limit:
            return
        held = self.positions.get(step, {})
        for robot_id in sorted(self.live - set(held)):
            why = f"sent no ActuatorState for step {step} within {limit} s"
            self.get_logger().error(f"robot {robot_id} {why}: declared lost, the run goes on")
            self.live.discard(robot_id)
            self.report_change(EventKind.LOST, robot_id, step, why)
            # a restart pins its own writer; its announcement, held till now, comes in
            self.release_writer(actuator_state_topic(robot_id))
            if robot_id in self.announced:
                self._on_announcement(self.announced.pop(robot_id))
        if not self.live:
            self._end(EXIT_FAILED, "every robot is lost")
            return
        self._compute_ready()


main = main_for(CoordinatorNode, "Start the fodiff coordinator node (one process).")

if __name__ == "__main__":
    main()
