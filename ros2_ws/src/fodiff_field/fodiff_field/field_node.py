"""The field node: owns simulated time and integrates the PDE (eq. 10) in lockstep.

Per step k (the lockstep protocol of docs/architecture.md): publish ``/clock = t_k`` and
FieldState(k); wait until every live robot's SprayCommand(k) is in (bounded by
``lockstep.timeout``; a robot that misses it is declared lost); apply the sprays and advance
to ``t_{k+1}``. Before step 0 it waits (bounded) until the coordinator and every expected
robot are discovered, so processes may start in any order. The numerics are fodiff_core's
FieldStep; this node only translates.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from enum import Enum, auto
from functools import partial
from typing import Any

from fodiff_core.scenario import ParamSpec
from fodiff_core.system import FieldStep, SprayCommandData
from fodiff_msgs.msg import FieldState, SprayCommand
from fodiff_ros.convert import clock_msg, field_state_msg, spray_command_data, step_nanoseconds
from fodiff_ros.errors import MessageError
from fodiff_ros.events import EventKind, RunEventData
from fodiff_ros.graph import (
    CLOCK_TOPIC,
    COORDINATOR_NODE,
    FIELD_IMAGE_TOPIC,
    FIELD_NODE,
    FIELD_STATE_TOPIC,
    actuator_node,
    spray_topic,
)
from fodiff_ros.lockstep_node import (
    EXIT_FAILED,
    SPRAY_WAIT,
    STARTUP_TIMEOUT_SPEC,
    TIMEOUT_SPEC,
    LockstepNode,
)
from fodiff_ros.parameters import declare, declare_scenario, reject_unknown
from fodiff_ros.qos import LATEST, LOCKSTEP
from fodiff_ros.runner import main_for
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image

from fodiff_field.image import field_image

REALTIME_SPEC = ParamSpec(
    name="realtime_factor",
    type="float",
    default=0.0,
    description="pace simulated time at this multiple of wall time (1.0 = real time); "
    "0 runs as fast as possible",
    low=0.0,
    high=1000.0,
)
LISTENERS_SPEC = ParamSpec(
    name="lockstep.listeners",
    type="int",
    default=0,
    description="subscribers of field/state besides the coordinator (recorders, monitors) to "
    "wait for before step 0",
    low=0,
    high=100,
)
IMAGE_SPEC = ParamSpec(
    name="image_every",
    type="int",
    default=50,
    description="publish field/image (sensor_msgs/Image, 32FC1, phi in density units) every "
    "this many steps; 0 never",
    low=0,
    high=1_000_000,
)


# Wall seconds between two looks at the wall clock when pacing (realtime_factor > 0).
PACING_PERIOD = 0.002

# The field's own parameters, besides the scenario's.
OPTIONS = (TIMEOUT_SPEC, STARTUP_TIMEOUT_SPEC, REALTIME_SPEC, IMAGE_SPEC, LISTENERS_SPEC)


class Phase(Enum):
    """Where the field is in the protocol."""

    DISCOVERING = auto()  # waiting for the coordinator and the robots to appear
    PACING = auto()  # realtime_factor > 0: waiting for the wall clock to catch up
    WAITING = auto()  # FieldState(k) is out; collecting SprayCommand(k)
    DONE = auto()


class FieldNode(LockstepNode):
    """Publishes /clock and field/state; advances on the robots' spray commands."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(FIELD_NODE, **kwargs)
        self.scenario = declare_scenario(self)
        options = declare(self, OPTIONS)
        self.timeout = float(options[TIMEOUT_SPEC.name])
        self.startup_timeout = float(options[STARTUP_TIMEOUT_SPEC.name])
        self.realtime_factor = float(options[REALTIME_SPEC.name])
        self.image_every = int(options[IMAGE_SPEC.name])
        self.listeners = int(options[LISTENERS_SPEC.name])
        reject_unknown(self)
        self.core = FieldStep(self.scenario)
        self.dt_ns = step_nanoseconds(self.scenario.field.dt)
        self.last_step = self.scenario.n_steps
        self.live = set(range(self.scenario.robots.count))
        self.joining: dict[int, int] = {}  # robot id -> the step it rejoins at
        self.sprays: dict[int, SprayCommandData] = {}

        self.clock_publisher = self.create_publisher(Clock, CLOCK_TOPIC, LATEST)
        self.state_publisher = self.create_publisher(FieldState, FIELD_STATE_TOPIC, LOCKSTEP)
        self.image_publisher = self.create_publisher(Image, FIELD_IMAGE_TOPIC, LATEST)
        for robot_id in sorted(self.live):
            self.listen_bundled(
                SprayCommand,
                spray_topic(robot_id),
                LOCKSTEP,
                self._on_sprays,
                spray_command_data,
                robot_id,
                writer=actuator_node(robot_id),
            )
        self.listen_events(self._on_event, self.scenario.robots.count)
        self.phase = Phase.DISCOVERING
        self._wall_start = 0.0
        self.paced_steps = 0  # steps held back to follow the wall clock
        if self.realtime_factor > 0:
            self.steady_timer(PACING_PERIOD, self._tick)
        else:
            self.watchdog(self._tick, self.timeout)

    def event_step(self) -> int:
        return self.core.step

    # --- protocol ---------------------------------------------------------------------------

    def _coordinator_discovered(self) -> bool:
        return COORDINATOR_NODE in self.subscriber_names(FIELD_STATE_TOPIC)

    def _undiscovered_robots(self) -> list[int]:
        return [i for i in sorted(self.live) if self.count_publishers(spray_topic(i)) < 1]

    def _discovered(self) -> bool:
        listeners = self.subscriber_names(FIELD_STATE_TOPIC)
        if COORDINATOR_NODE not in listeners or len(listeners) < 1 + self.listeners:
            return False
        return not self._undiscovered_robots()

    def _start(self) -> None:
        missing = self._undiscovered_robots()
        if not self._coordinator_discovered():
            self.finish(EXIT_FAILED, f"no coordinator appeared within {self.startup_timeout} s")
            return
        self._declare_lost(missing, "was not discovered before the start")
        if not self.live and self.scenario.robots.count:
            self.finish(EXIT_FAILED, "no robot appeared: nothing to step")
            return
        self.get_logger().info(
            f"stepping {self.last_step} steps with robots {sorted(self.live)}"
        )
        self._wall_start = time.monotonic()
        self.start_stepping()
        self._publish_or_pace()

    def _publish_or_pace(self) -> None:
        if self.realtime_factor > 0:
            due = self._wall_start + self.core.step * self.scenario.field.dt / self.realtime_factor
            if time.monotonic() < due:
                if self.phase is not Phase.PACING:
                    self.paced_steps += 1
                self.phase = Phase.PACING
                return
        self._publish_state()

    def _publish_state(self) -> None:
        for robot_id in [i for i, step in self.joining.items() if step == self.core.step]:
            self._admit(robot_id)
        snapshot = self.core.state()
        self.publish_watched(self.clock_publisher, partial(clock_msg, snapshot.step, self.dt_ns))
        self.send(self.state_publisher, snapshot, field_state_msg, self.dt_ns)
        if self.image_every and snapshot.step % self.image_every == 0:
            self.publish_watched(self.image_publisher, partial(field_image, snapshot, self.dt_ns))
        self.phase = Phase.WAITING
        self.progressed()
        self.core.settle()  # while the coordinator works on this state: off the critical path
        self._advance_if_complete()

    def _on_sprays(self, commands: Sequence[SprayCommandData]) -> None:
        """Take the robots' commands (on the bus, those of one step at once)."""
        step, live, sprays = self.core.step, self.live, self.sprays
        for command in commands:
            robot_id = command.robot_id
            if robot_id not in live or command.step < step:
                continue  # a lost robot, or a repeat delivered late: not part of this step
            if command.step > step or robot_id in sprays:
                self.reject(
                    spray_topic(robot_id),
                    MessageError(f"unexpected command for step {command.step}"),
                )
                continue
            sprays[robot_id] = command
        self._advance_if_complete()

    def _advance_if_complete(self) -> None:
        sprays, live = self.sprays, self.live
        # The count first: a full subset test on every robot's spray is O(m^2) a step.
        if self.phase is not Phase.WAITING or len(sprays) < len(live) or not live <= sprays.keys():
            return
        if self.core.step >= self.last_step:
            self.phase = Phase.DONE
            self.finish(reason=f"run complete at step {self.core.step}")
            return
        self.core.advance([self.sprays[i] for i in sorted(self.live)])
        self.sprays.clear()
        self._publish_or_pace()

    def _declare_lost(self, robots: list[int], why: str) -> None:
        for robot_id in robots:
            self.get_logger().error(f"robot {robot_id} {why}: declared lost, the run goes on")
            self.live.discard(robot_id)
            self.sprays.pop(robot_id, None)
            self.report_change(EventKind.LOST, robot_id, self.core.step, why)
            self.release_writer(spray_topic(robot_id))  # a restart pins its own writer

    def _on_event(self, event: RunEventData) -> None:
        """The coordinator lets a lost robot rejoin at a step: expect its sprays from then on."""
        robot_id, step = event.robot_id, event.step
        if event.kind is not EventKind.REJOINED or event.node != COORDINATOR_NODE:
            return
        if step < self.core.step:
            self.get_logger().error(
                f"robot {robot_id}'s rejoin at step {step} came at step {self.core.step}: "
                "too late, it stays lost"
            )
            return
        self.joining[robot_id] = step  # as a rule it is still live: lost before that step
        if step == self.core.step and self.phase is Phase.WAITING:
            self._admit(robot_id)  # FieldState(step) is out already

    def _admit(self, robot_id: int) -> None:
        step = self.joining.pop(robot_id)
        self.live.add(robot_id)
        self.get_logger().info(f"robot {robot_id} rejoins at step {step}")
        self.report_change(EventKind.REJOINED, robot_id, step, "announced itself again")

    def _tick(self) -> None:
        if self.phase is Phase.DISCOVERING:
            if self._discovered() or self.waited() > self.startup_timeout:
                self._start()
        elif self.phase is Phase.PACING:
            self._publish_or_pace()
        elif self.phase is Phase.WAITING and self.waited() > SPRAY_WAIT * self.timeout:
            missing = sorted(self.live - set(self.sprays))
            self._declare_lost(
                missing,
                f"sent no spray command for step {self.core.step} within "
                f"{SPRAY_WAIT * self.timeout} s",
            )
            if not self.live:
                self.finish(EXIT_FAILED, "every robot is lost")
                return
            self._advance_if_complete()


main = main_for(FieldNode, "Start the fodiff field node (one process).")

if __name__ == "__main__":
    main()
