"""The actuator node of one robot: FOPI motion (eq. 20) and spray (eq. 26) loops in lockstep.

It announces ActuatorState(0) (its initial position), then for each CoverageState(k): computes
the control at t_k from its cell, publishes SprayCommand(k), integrates its dynamics to
t_{k+1} and publishes ActuatorState(k+1). The numerics are fodiff_core's ActuatorStep; this
node only translates. The actuator nodes of one process may share one ``SharedBatch``, which
steps every robot at once on the first node's CoverageState(k); each node still publishes
its own robot's messages.
"""

from __future__ import annotations

import dataclasses
import time
from enum import Enum, auto
from typing import Any

from fodiff_core.errors import ParameterError
from fodiff_core.scenario import ParamSpec, Scenario
from fodiff_core.system import (
    ActuatorCore,
    ActuatorSnapshot,
    CoverageSnapshot,
    RejoinedActuator,
    RejoinWatch,
    SharedBatch,
)
from fodiff_msgs.msg import ActuatorState, CoverageState, SprayCommand
from fodiff_ros.convert import (
    actuator_state_msg,
    coverage_snapshot,
    spray_command_msg,
    step_nanoseconds,
)
from fodiff_ros.errors import MessageError
from fodiff_ros.events import EventKind, RunEventData
from fodiff_ros.graph import (
    ACTUATOR_NODE,
    COORDINATOR_NODE,
    COVERAGE_STATE_TOPIC,
    actuator_node,
    actuator_state_topic,
    spray_topic,
)
from fodiff_ros.lockstep_node import (
    COVERAGE_WAIT,
    EXIT_BAD_PARAMETER,
    EXIT_FAILED,
    EXIT_OK,
    STARTUP_TIMEOUT_SPEC,
    STATE_WAIT,
    TIMEOUT_SPEC,
    LockstepNode,
)
from fodiff_ros.parameters import declare, declare_scenario, reject_unknown
from fodiff_ros.qos import LOCKSTEP
from fodiff_ros.runner import main_for
from rclpy.publisher import Publisher

ROBOT_ID_SPEC = ParamSpec(
    name="robot_id",
    type="int",
    default=0,
    description="this robot's index i, 0-based; must be below robots.count",
    low=0,
    high=63,
)
INITIAL_POSITION_SPEC = ParamSpec(
    name="initial_position",
    type="float_list",
    default=(),
    description="[x, y] start position in the unit square; empty takes robots.initial_positions",
    low=0.0,
    high=1.0,
)
DUPLICATE_CHECK_SPEC = ParamSpec(
    name="duplicate_check",
    type="float",
    default=1.0,
    description="wall seconds spent at start looking for another actuator with the same "
    "robot_id before announcing this one; 0 skips the check",
    low=0.0,
    high=60.0,
)


# The actuator's own parameters, besides the scenario's.
OPTIONS = (
    ROBOT_ID_SPEC,
    INITIAL_POSITION_SPEC,
    DUPLICATE_CHECK_SPEC,
    TIMEOUT_SPEC,
    STARTUP_TIMEOUT_SPEC,
)


# Wall seconds an actuator waits, once the coordinator's CoverageState publisher is matched,
# for the CoverageStates it keeps (transient local) before announcing itself.
HISTORY_SETTLE = 0.5


class Phase(Enum):
    """Where the actuator is in the protocol."""

    CHECKING_ID = auto()  # looking for another actuator with the same robot id
    AWAITING_RUN = auto()  # id checked; waiting for the coordinator and the states it kept
    JOINING = auto()  # announced to a run under way; waiting for the coordinator's rejoin step
    STEPPING = auto()  # announced; waiting for CoverageState(k)
    UNCOVERED = auto()  # met CoverageState(k) without its cell; waiting for a rejoin step
    DONE = auto()


def _placed(scenario: Scenario, robot_id: int, position: tuple[float, ...]) -> Scenario:
    """The scenario with robot ``robot_id`` starting at ``position`` (if one is given)."""
    if not position:
        return scenario
    if len(position) != 2:
        raise ParameterError(
            f"initial_position = {list(position)!r} must hold two numbers [x, y] in [0.0, 1.0]"
        )
    values = list(scenario.robots.initial_positions)
    values[2 * robot_id : 2 * robot_id + 2] = position
    robots = dataclasses.replace(scenario.robots, initial_positions=tuple(values))
    return dataclasses.replace(scenario, robots=robots)


class ActuatorNode(LockstepNode):
    """One robot: consumes coverage/state, publishes its state and spray command.

    With ``shared`` (the actuators of one process on its local bus, which all get the same
    CoverageSnapshot) the robot is its row of that batch, if the batch's scenario is this
    node's; else, and once it rejoins a run, it steps its own ``RejoinedActuator``.
    """

    def __init__(self, *, shared: SharedBatch | None = None, **kwargs: Any) -> None:
        # The node name carries the robot id; read it before the node exists.
        robot_id = _robot_id_override(kwargs)
        name = actuator_node(robot_id) if robot_id is not None else ACTUATOR_NODE
        super().__init__(name, **kwargs)
        scenario = declare_scenario(self)
        options = declare(self, OPTIONS)
        self.robot_id = int(options[ROBOT_ID_SPEC.name])
        self.scenario = _placed(
            scenario, self.robot_id, tuple(options[INITIAL_POSITION_SPEC.name])
        )
        self.timeout = float(options[TIMEOUT_SPEC.name])
        self.startup_timeout = float(options[STARTUP_TIMEOUT_SPEC.name])
        self.duplicate_check = float(options[DUPLICATE_CHECK_SPEC.name])
        reject_unknown(self)
        self.core: ActuatorCore = (
            shared.row(self.robot_id)
            if shared is not None and shared.scenario == self.scenario
            else RejoinedActuator(self.scenario, self.robot_id, 0)
        )
        self.rejoin = RejoinWatch()  # the CoverageStates met, the rejoin steps granted
        self._coverage_matched_at: float | None = None  # when the coordinator was matched
        self.dt_ns = step_nanoseconds(self.scenario.field.dt)
        self.last_step = self.scenario.n_steps
        self.state_topic = actuator_state_topic(self.robot_id)
        self.state_publisher = self.create_publisher(ActuatorState, self.state_topic, LOCKSTEP)
        # Created when the robot announces itself, after the duplicate check (see _announce).
        self.spray_publisher: Publisher[SprayCommand] | None = None
        self.listen(
            CoverageState,
            COVERAGE_STATE_TOPIC,
            LOCKSTEP,
            self._on_coverage,
            coverage_snapshot,
            self.scenario.field.dt,
            self.robot_id,
        )
        self.listen_events(self._on_event, self.scenario.robots.count)
        self.phase = Phase.CHECKING_ID
        self.watchdog(self._tick, self.timeout)
        if self.duplicate_check == 0:
            self._announce()

    def event_step(self) -> int:
        return self.core.step

    @property
    def announced(self) -> bool:
        """Whether the robot has announced itself (ActuatorState(0)) and may spray."""
        return self.phase not in (Phase.CHECKING_ID, Phase.AWAITING_RUN)

    def _announce(self) -> None:
        # The field starts stepping once it has discovered every robot's spray publisher. A
        # robot that had it while still checking for a duplicate id (a second) stalled step 0
        # until it announced ActuatorState(0), which the coordinator needs.
        self.spray_publisher = self.create_publisher(
            SprayCommand, spray_topic(self.robot_id), LOCKSTEP
        )
        # A run under way (its CoverageStates are kept for late joiners): rejoin it.
        self.phase = Phase.JOINING if self.rejoin.under_way else Phase.STEPPING
        self.progressed()
        self._send_state(self.core.state())

    def _on_event(self, event: RunEventData) -> None:
        """The coordinator's rejoin step for this robot: start afresh there (noted in any
        phase: a restart may meet its old self's loss after its rejoin step came)."""
        if (
            event.kind is EventKind.REJOINED
            and event.node == COORDINATOR_NODE
            and event.robot_id == self.robot_id
        ):
            self.rejoin.grant(event.step)
            self._rejoin_if_granted()

    def _rejoin_if_granted(self) -> None:
        start = self.rejoin.start()
        if self.phase not in (Phase.JOINING, Phase.UNCOVERED) or start is None:
            return
        self.core = RejoinedActuator(self.scenario, self.robot_id, start)
        self.phase = Phase.STEPPING
        self.progressed()
        self.get_logger().info(f"rejoining the run at step {start}")

    def _send_state(self, snapshot: ActuatorSnapshot) -> None:
        self.send(self.state_publisher, snapshot, actuator_state_msg, self.dt_ns)

    def _on_coverage(self, coverage: CoverageSnapshot) -> None:
        self.rejoin.meet(coverage.step)
        spray_publisher = self.spray_publisher
        if self.phase is not Phase.STEPPING or spray_publisher is None:
            return  # not announced yet, or done
        core = self.core
        step = core.step
        if coverage.step != step:
            if step == 0 and not self.started:  # a run under way: wait for the rejoin step
                self.phase = Phase.JOINING
                self._rejoin_if_granted()
            elif coverage.step > step:
                error = MessageError(f"step {coverage.step} while at {step}")
                self.reject(COVERAGE_STATE_TOPIC, error)
            return
        if not self.started:
            self.start_stepping()
        try:
            command = core.control_from(coverage)
        except KeyError:  # the core is left as it was (``ActuatorCore.control_from``)
            # Declared lost: this robot is too slow, or a restart that took its old self's
            # kept CoverageStates for a new run (they came after it announced) and now meets
            # that self's loss. A restart has a rejoin step, or gets one within STATE_WAIT T.
            self.phase = Phase.UNCOVERED
            self.progressed()
            self._rejoin_if_granted()
            return
        self.send(spray_publisher, command, spray_command_msg, self.dt_ns)
        self.progressed()
        if step >= self.last_step:
            self._end(EXIT_OK, f"run complete at step {step}")
            return
        self.send(self.state_publisher, core.advance(), actuator_state_msg, self.dt_ns)

    def _history_settled(self) -> bool:
        """Whether the coordinator is matched and the CoverageStates it keeps had time to come.

        Holding some means the run is under way: the robot then rejoins it instead of
        starting at step 0. A coordinator not seen within the start-up timeout is not
        waited for longer.
        """
        if self.count_publishers(COVERAGE_STATE_TOPIC) < 1:
            return self.waited() > self.startup_timeout
        now = time.monotonic()
        if self._coverage_matched_at is None:
            self._coverage_matched_at = now
        return now - self._coverage_matched_at >= HISTORY_SETTLE

    def _end(self, exit_code: int, reason: str) -> None:
        self.phase = Phase.DONE
        self.finish(exit_code, reason)

    def _tick(self) -> None:
        if self.phase is Phase.DONE:
            return
        if self.phase is Phase.CHECKING_ID:
            if self.count_publishers(self.state_topic) > 1:
                self._end(
                    EXIT_BAD_PARAMETER,
                    f"robot_id = {self.robot_id} is already used by another actuator node "
                    f"(two publishers on {self.state_topic}); allowed: one node per robot id",
                )
            elif self.waited() > self.duplicate_check:
                self.phase = Phase.AWAITING_RUN
            return
        if self.phase is Phase.AWAITING_RUN:
            if self._history_settled():
                self._announce()
            return
        if self.phase is Phase.UNCOVERED:
            if self.waited() > STATE_WAIT * self.timeout:
                self._end(
                    EXIT_FAILED,
                    f"the coordinator declared robot {self.robot_id} lost at step "
                    f"{self.core.step}, and gave it no rejoin step",
                )
            return
        # Before step 0 the field itself may wait startup_timeout for the other nodes.
        limit = COVERAGE_WAIT * self.timeout + (0.0 if self.started else self.startup_timeout)
        if self.waited() > limit:
            self._end(EXIT_FAILED, f"no CoverageState for step {self.core.step} within {limit} s")


def _robot_id_override(kwargs: dict[str, Any]) -> int | None:
    """The robot id given in the constructor's parameter overrides, if any."""
    for parameter in kwargs.get("parameter_overrides", ()):
        if parameter.name == ROBOT_ID_SPEC.name and isinstance(parameter.value, int):
            return int(parameter.value)
    return None


main = main_for(
    ActuatorNode, "Start the fodiff actuator node of one robot (one process).", robot_id=True
)

if __name__ == "__main__":
    main()
