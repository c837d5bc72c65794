"""The live view builds and takes only what a client watches: over DDS, and in one process
from the nodes at the display rate, always with the run's last step."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from types import SimpleNamespace
from typing import Any, ClassVar

import pytest
from fodiff_bringup import launch
from fodiff_bringup.foxglove_server import LiveServer
from fodiff_bringup.live_view import DisplayThrottle, LiveViewNode
from fodiff_bringup.serve_options import ServeOptions
from fodiff_core.scenario import Scenario, preset
from fodiff_ros.convert import step_nanoseconds
from fodiff_ros.executors import make_executor
from fodiff_ros.graph import (
    CLOCK_TOPIC,
    FIELD_IMAGE_TOPIC,
    FIELD_STATE_TOPIC,
    actuator_state_topic,
    graph_topics,
    spray_topic,
)
from fodiff_ros.qos import LATEST
from fodiff_ros.wire import decode
from fodiff_testing.waiting import spin_until
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image
from tools_support import PROCESS_TIMEOUT

PERIOD = 0.25  # and times of 4 s: exact in binary
FINAL_NS = 1_000


def test_the_throttle_lets_one_message_a_period_through_per_topic_and_the_last_step() -> None:
    throttle = DisplayThrottle(PERIOD, FINAL_NS)
    assert throttle.due("/a", 0, now=4.0)  # the first one
    throttle.shown("/a", 4.0)
    assert not throttle.due("/a", 10, now=4.0 + PERIOD / 2)
    assert throttle.due("/b", 10, now=4.0 + PERIOD / 2)  # each topic its own
    assert throttle.due("/a", 20, now=4.0 + PERIOD)
    throttle.shown("/a", 4.0 + PERIOD)
    assert not throttle.due("/a", FINAL_NS - 1, now=4.0 + PERIOD)
    assert throttle.due("/a", FINAL_NS, now=4.0 + PERIOD)  # the last step: every message
    throttle.shown("/a", 4.0 + PERIOD)
    assert throttle.due("/a", FINAL_NS, now=4.0 + PERIOD)


def watch(server: LiveServer, topic: str) -> None:
    """What the SDK calls when a client subscribes to ``topic``'s channel."""
    server.subscriptions.on_subscribe(None, SimpleNamespace(topic=topic))  # type: ignore[arg-type]


def unwatch(server: LiveServer, topic: str) -> None:
    """What the SDK calls when a client unsubscribes from ``topic``'s channel."""
    server.subscriptions.on_unsubscribe(None, SimpleNamespace(topic=topic))  # type: ignore[arg-type]


@pytest.fixture
def server() -> Iterator[LiveServer]:
    """A Foxglove server on a free port of 127.0.0.1."""
    live = LiveServer(ServeOptions(port=0))
    try:
        yield live
    finally:
        live.stop()


def test_over_dds_the_view_subscribes_while_watched_and_again_after_unsubscribing(
    rclpy_context: Any, server: LiveServer
) -> None:
    executor = make_executor(rclpy_context)
    graph = Node("graph", context=rclpy_context)
    clock = graph.create_publisher(Clock, CLOCK_TOPIC, LATEST)
    image = graph.create_publisher(Image, FIELD_IMAGE_TOPIC, LATEST)
    view = LiveViewNode(server, graph_topics(0), context=rclpy_context)
    for node in (graph, view):
        executor.add_node(node)
    try:

        def matched(count: int) -> bool:
            return image.get_subscription_count() == count == clock.get_subscription_count()

        def taken_beyond(count: int) -> bool:
            image.publish(Image())
            return spin_until(executor, lambda: view.taken[FIELD_IMAGE_TOPIC] > count, 1.0)

        assert set(graph_topics(0)) <= set(server.channels)  # advertised all the time
        assert not spin_until(executor, lambda: not matched(0), 1.0)  # nobody watches
        assert view.subscribed == {}
        watch(server, FIELD_IMAGE_TOPIC)
        assert spin_until(executor, lambda: matched(1), PROCESS_TIMEOUT)
        assert spin_until(executor, lambda: taken_beyond(0), PROCESS_TIMEOUT)
        unwatch(server, FIELD_IMAGE_TOPIC)
        assert spin_until(executor, lambda: matched(0), PROCESS_TIMEOUT)
        seen = view.taken[FIELD_IMAGE_TOPIC]
        image.publish(Image())  # nobody watches: not taken
        assert not spin_until(executor, lambda: view.taken[FIELD_IMAGE_TOPIC] > seen, 1.0)
        watch(server, FIELD_IMAGE_TOPIC)
        assert spin_until(executor, lambda: matched(1), PROCESS_TIMEOUT)
        assert spin_until(executor, lambda: taken_beyond(seen), PROCESS_TIMEOUT)
        assert server.logged[FIELD_IMAGE_TOPIC] == view.taken[FIELD_IMAGE_TOPIC]
    finally:
        executor.shutdown()
        for node in (view, graph):
            node.destroy_node()


class RecordingView(LiveViewNode):
    """A live view that keeps what it served."""

    made: ClassVar[list[RecordingView]] = []

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.served: list[tuple[str, int, bytes]] = []  # topic, log time, CDR
        super().__init__(*args, **kwargs)
        RecordingView.made.append(self)

    def take(self, topic: str, time_ns: int, data: bytes) -> None:
        super().take(topic, time_ns, data)
        self.served.append((topic, time_ns, data))


def run_served(
    scenario: Scenario, server: LiveServer, monkeypatch: pytest.MonkeyPatch
) -> tuple[Any, RecordingView, list[Any]]:
    """Run ``scenario`` in one process served on ``server``; the outcome, the view, and the
    numbers of DDS subscribers every graph publisher had at the last step."""
    RecordingView.made.clear()
    monkeypatch.setattr(launch, "LiveViewNode", RecordingView)
    graph: list[Any] = []
    matches: list[int] = []

    topics = graph_topics(scenario.robots.count)

    def at_last_step(snapshot: Any) -> None:
        if snapshot.step == scenario.n_steps:
            matches.extend(
                publisher.get_subscription_count()
                for node in graph
                for publisher in node.publishers
                if publisher.topic_name in topics
            )

    outcome = launch.run_in_process(
        scenario, live=server, on_built=graph.extend, progress=at_last_step,
        wall_timeout=PROCESS_TIMEOUT,
    )
    assert outcome.complete, outcome.failures
    assert sum(sum(node.sent.values()) for node in graph) == 0  # nothing over DDS
    (view,) = RecordingView.made
    return outcome, view, matches


@pytest.fixture
def scenario() -> Scenario:
    """The static scenario cut to 1 s (250 steps)."""
    static = preset("static")
    return dataclasses.replace(static, run=dataclasses.replace(static.run, duration=1.0))


def test_in_one_process_nothing_is_built_for_a_channel_nobody_watches(
    scenario: Scenario, server: LiveServer, monkeypatch: pytest.MonkeyPatch
) -> None:
    _, view, matches = run_served(scenario, server, monkeypatch)
    assert len(matches) >= len(graph_topics(scenario.robots.count))
    assert set(matches) == {0}  # no DDS subscriber of any graph topic
    assert view.built == {}
    assert view.subscribed == {}
    assert server.logged == {}


def test_in_one_process_the_watched_channels_come_at_the_display_rate_with_the_last_step(
    scenario: Scenario, server: LiveServer, monkeypatch: pytest.MonkeyPatch
) -> None:
    watched = [FIELD_STATE_TOPIC, spray_topic(0), actuator_state_topic(0)]
    for topic in watched:
        watch(server, topic)
    outcome, view, matches = run_served(scenario, server, monkeypatch)
    assert set(matches) == {0}
    assert set(view.built) == {CLOCK_TOPIC, *watched}  # the clock: the time
    assert set(server.logged) == set(watched)  # the clock's channel is not watched
    assert view.built[CLOCK_TOPIC] == scenario.n_steps + 1
    dt_ns = step_nanoseconds(scenario.field.dt)
    result = outcome.result
    steps: dict[str, list[int]] = {topic: [] for topic in watched}
    for topic, time_ns, data in view.served:
        message = decode(data, graph_topics(1)[topic].type_name)
        step = message.step
        steps[topic].append(step)
        stamp_ns = message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec
        assert stamp_ns == step * dt_ns
        if topic == FIELD_STATE_TOPIC:
            assert time_ns == stamp_ns  # logged at the /clock of its step
            assert (message.amount, message.l2_norm_nodal) == (
                result.amount[step], result.l2_norm_nodal[step]
            )
        elif topic == spray_topic(0):
            assert time_ns == stamp_ns
            assert message.rate == result.spray_rates[step, 0]
        else:  # ActuatorState(k + 1) is published at t_k (the announcement (0) before t_0)
            assert time_ns == max(stamp_ns - dt_ns, 0)
            assert (message.position.x, message.position.y) == tuple(result.positions[step, 0])
    for topic, shown in steps.items():
        assert shown == sorted(set(shown)), topic
        assert shown[-1] == scenario.n_steps, topic  # the last step, always
        assert len(shown) < scenario.n_steps / 2, topic  # at the display rate
