"""The run's faults as RunEvent messages on ``/events``: robots lost and rejoined, refusals.

The field and the coordinator report each robot they declare lost or let rejoin; every
lockstep node reports the messages it refuses (malformed, or from a writer that is not the
robot's), throttled. The events are recorded in the bag, marked on report.py's figures and
summed up by the launcher. The field and a rejoining actuator also act on the
coordinator's REJOINED events (docs/architecture.md, "Loss and rejoin").
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum
from typing import TYPE_CHECKING

from fodiff_ros.errors import MessageError
from fodiff_ros.graph import FIELD_NODE

if TYPE_CHECKING:
    from fodiff_ros.wire import Message

NO_ROBOT = -1


class EventKind(IntEnum):
    """RunEvent.kind (the constants of RunEvent.msg)."""

    LOST = 0
    REJOINED = 1
    REFUSED = 2


@dataclass(frozen=True)
class RunEventData:
    """One event of the run (a RunEvent message)."""

    kind: EventKind
    node: str
    robot_id: int
    step: int
    topic: str = ""
    count: int = 0
    detail: str = ""

    def describe(self, dt: float) -> str:
        """One line for a human, with the simulated time of the step."""
        when = f"at step {self.step} (t = {self.step * dt:.3f} s)"
        if self.kind is EventKind.REFUSED:
            return f"{self.node} refused {self.count} message(s) on {self.topic} by {when}"
        verb = "lost" if self.kind is EventKind.LOST else "rejoined"
        return f"robot {self.robot_id} {verb} {when} ({self.node}: {self.detail})"


def run_event_msg(event: RunEventData, dt_ns: int) -> Message:
    """The RunEvent message of ``event``, stamped with its step's simulated time."""
    from fodiff_ros.wire import rosbags_class  # noqa: PLC0415 (rosbags: not for headless runs)

    sec, nanosec = divmod(event.step * dt_ns, 1_000_000_000)
    stamp = rosbags_class("builtin_interfaces/msg/Time")(sec=sec, nanosec=nanosec)
    return rosbags_class("fodiff_msgs/msg/RunEvent")(
        header=rosbags_class("std_msgs/msg/Header")(stamp=stamp, frame_id="map"),
        kind=int(event.kind),
        node=event.node,
        robot_id=event.robot_id,
        step=event.step,
        topic=event.topic,
        count=event.count,
        detail=event.detail,
    )


def run_event_data(message: Message, robot_count: int) -> RunEventData:
    """The event a RunEvent message holds, for a graph of ``robot_count`` robots.

    Raises:
        MessageError: an unknown kind, or a robot id that names no robot (or none for a
            loss or a rejoin).
    """
    try:
        kind = EventKind(message.kind)
    except ValueError as err:
        allowed = [int(kind) for kind in EventKind]
        raise MessageError(f"RunEvent kind = {message.kind!r} is none of {allowed}") from err
    robot_id = int(message.robot_id)
    low = NO_ROBOT if kind is EventKind.REFUSED else 0
    if not low <= robot_id < robot_count:
        raise MessageError(
            f"RunEvent robot_id = {robot_id} is outside [{low}, {robot_count - 1}]"
        )
    return RunEventData(
        kind=kind,
        node=str(message.node),
        robot_id=robot_id,
        step=int(message.step),
        topic=str(message.topic),
        count=int(message.count),
        detail=str(message.detail),
    )


def robot_changes(events: list[RunEventData]) -> list[RunEventData]:
    """The losses and rejoins among ``events`` as the field saw them, by step.

    The field owns time: its step is the first without the robot's spray (the coordinator
    may have given a robot that died after its last state a cell one step more).
    """
    changes = [
        event
        for event in events
        if event.kind is not EventKind.REFUSED and event.node == FIELD_NODE
    ]
    return sorted(changes, key=lambda event: (event.step, event.robot_id, event.kind))


def refusals(events: list[RunEventData]) -> dict[tuple[str, str], int]:
    """(node, topic) -> messages refused there, from the latest REFUSED event of each."""
    counts: dict[tuple[str, str], int] = {}
    for event in events:
        if event.kind is EventKind.REFUSED:
            key = (event.node, event.topic)
            counts[key] = max(counts.get(key, 0), event.count)
    return counts
