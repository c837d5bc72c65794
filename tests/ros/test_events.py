"""RunEvent messages: a round trip, malformed ones rejected, losses as the field saw them."""

from __future__ import annotations

import pytest
from fodiff_ros.errors import MessageError
from fodiff_ros.events import (
    NO_ROBOT,
    EventKind,
    RunEventData,
    refusals,
    robot_changes,
    run_event_data,
    run_event_msg,
)
from fodiff_ros.graph import COORDINATOR_NODE, EVENTS_TOPIC, FIELD_NODE, graph_topics, spray_topic
from fodiff_ros.wire import decode, encode

pytestmark = pytest.mark.ros

DT_NS = 4_000_000


def test_an_event_round_trips_through_the_wire_stamped_with_its_step() -> None:
    event = RunEventData(EventKind.LOST, FIELD_NODE, 2, 1234, detail="no spray within 10 s")
    data = encode(run_event_msg(event, DT_NS))
    message = decode(data, graph_topics(4)[EVENTS_TOPIC].type_name)
    assert (message.header.stamp.sec, message.header.stamp.nanosec) == (4, 936_000_000)
    assert run_event_data(message, 4) == event


@pytest.mark.parametrize(
    ("kind", "robot_id", "match"),
    [
        (7, 1, "kind = 7 is none of"),
        (int(EventKind.LOST), 4, r"robot_id = 4 is outside \[0, 3\]"),
        (int(EventKind.REJOINED), NO_ROBOT, r"robot_id = -1 is outside \[0, 3\]"),
        (int(EventKind.REFUSED), -2, r"robot_id = -2 is outside \[-1, 3\]"),
    ],
)
def test_malformed_events_are_rejected(kind: int, robot_id: int, match: str) -> None:
    event = RunEventData(EventKind.LOST, FIELD_NODE, 0, 1)
    message = decode(encode(run_event_msg(event, DT_NS)), graph_topics(4)[EVENTS_TOPIC].type_name)
    message.kind, message.robot_id = kind, robot_id
    with pytest.raises(MessageError, match=match):
        run_event_data(message, 4)


def test_changes_are_the_fields_and_refusals_the_latest_counts() -> None:
    events = [
        RunEventData(EventKind.LOST, COORDINATOR_NODE, 1, 11),
        RunEventData(EventKind.REFUSED, FIELD_NODE, NO_ROBOT, 3, spray_topic(0), 1),
        RunEventData(EventKind.LOST, FIELD_NODE, 1, 10),
        RunEventData(EventKind.REFUSED, FIELD_NODE, NO_ROBOT, 9, spray_topic(0), 40),
        RunEventData(EventKind.REJOINED, FIELD_NODE, 1, 50),
    ]
    assert robot_changes(events) == [events[2], events[4]]
    assert refusals(events) == {(FIELD_NODE, spray_topic(0)): 40}
