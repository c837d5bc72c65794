"""The local bus: posting order, no nesting, turns for timers, failures kept, DDS on demand."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
from fodiff_msgs.msg import SprayCommand
from fodiff_ros.executors import make_executor
from fodiff_ros.local_bus import BATCH, LocalBus
from fodiff_ros.lockstep_node import LockstepNode
from fodiff_ros.qos import LOCKSTEP
from fodiff_testing.waiting import spin_until

pytestmark = pytest.mark.ros


@pytest.fixture
def spun(rclpy_context: Any) -> Iterator[tuple[Any, LocalBus]]:
    """An executor with a bus in it."""
    executor = make_executor(rclpy_context)
    bus = LocalBus(rclpy_context)
    executor.add_node(bus)
    try:
        yield executor, bus
    finally:
        executor.shutdown()
        bus.destroy_node()


def test_snapshots_arrive_in_posting_order_and_a_handler_never_nests(
    spun: tuple[Any, LocalBus],
) -> None:
    executor, bus = spun
    events: list[str] = []

    def first(value: int) -> None:
        events.append(f"first {value} begins")
        if value < 3:
            bus.post("/b", value)  # queued: runs after this handler returns
        events.append(f"first {value} ends")

    bus.subscribe("/a", "one", first)
    bus.subscribe("/b", "two", lambda value: events.append(f"second {value}"))
    for value in (1, 2, 3):
        bus.post("/a", value)
    bus.post("/nobody", 0)  # no subscriber: dropped
    assert events == []  # nothing runs outside the executor
    assert spin_until(executor, lambda: len(events) == 8, timeout=5.0)
    assert events == [
        "first 1 begins", "first 1 ends",
        "first 2 begins", "first 2 ends",
        "first 3 begins", "first 3 ends",
        "second 1", "second 2",
    ]  # fmt: skip
    assert bus.subscribers("/a") == ["one"]
    assert bus.subscribers("/nobody") == []


def test_what_the_handlers_of_one_delivery_post_reaches_a_bundle_handler_in_one_call(
    spun: tuple[Any, LocalBus],
) -> None:
    executor, bus = spun
    bundles: list[list[str]] = []
    singles: list[str] = []

    def robot(name: str) -> Any:  # a robot's node: two posts per delivery of "/go"
        def handle(step: int) -> None:
            bus.post(f"/{name}/spray", f"{name} spray {step}")
            bus.post(f"/{name}/state", f"{name} state {step + 1}")

        return handle

    for name in ("r0", "r1"):
        bus.subscribe("/go", name, robot(name))
        bus.subscribe_bundle(f"/{name}/spray", "field", bundles.append)
    bus.subscribe("/r1/spray", "monitor", singles.append)
    bus.post("/go", 0)
    bus.post("/go", 1)  # posted together outside a delivery: delivered together
    assert spin_until(executor, lambda: len(bundles) == 1, timeout=5.0)
    bus.post("/go", 2)
    assert spin_until(executor, lambda: len(bundles) == 2, timeout=5.0)
    spin_until(executor, lambda: False, timeout=0.3)
    # the sprays of one delivery in one call, in posting order (the states: no subscriber)
    assert bundles == [
        ["r0 spray 0", "r1 spray 0", "r0 spray 1", "r1 spray 1"],
        ["r0 spray 2", "r1 spray 2"],
    ]
    assert singles == ["r1 spray 0", "r1 spray 1", "r1 spray 2"]  # a plain subscriber
    assert sorted(bus.subscribers("/r0/spray")) == ["field"]


def test_a_chain_of_posts_lets_timers_run_between_batches(spun: tuple[Any, LocalBus]) -> None:
    executor, bus = spun
    delivered: list[int] = []
    ticks_at: list[int] = []
    total = 20 * BATCH

    def relay(value: int) -> None:  # a lockstep-like chain: each delivery posts the next
        delivered.append(value)
        if value < total:
            bus.post("/chain", value + 1)

    bus.subscribe("/chain", "relay", relay)
    bus.create_timer(0.0, lambda: ticks_at.append(len(delivered)))
    bus.post("/chain", 1)
    assert spin_until(executor, lambda: len(delivered) == total, timeout=30.0)
    assert delivered == list(range(1, total + 1))
    # The timer got turns while the chain ran, not only before or after it.
    assert any(0 < at < total for at in ticks_at)


def test_a_failing_handler_stops_the_bus_and_is_kept(spun: tuple[Any, LocalBus]) -> None:
    executor, bus = spun
    later: list[int] = []

    def broken(value: int) -> None:
        raise ValueError(f"cannot take {value}")

    bus.subscribe("/a", "broken", broken)
    bus.subscribe("/b", "later", later.append)
    bus.post("/a", 7)
    bus.post("/b", 8)  # queued behind the failure: dropped with it
    assert spin_until(executor, lambda: bus.failure is not None, timeout=5.0)
    assert isinstance(bus.failure, ValueError)
    assert "cannot take 7" in str(bus.failure)
    bus.post("/b", 9)  # a stopped bus delivers nothing more
    spin_until(executor, lambda: False, timeout=0.3)
    assert later == []


def test_a_node_on_the_bus_publishes_on_dds_only_for_dds_subscribers(
    rclpy_context: Any, spun: tuple[Any, LocalBus]
) -> None:
    executor, bus = spun
    talker = LockstepNode("talker", bus=bus, context=rclpy_context)
    heard: list[Any] = []
    listener = LockstepNode("listener", bus=bus, context=rclpy_context)
    listener.listen(SprayCommand, "spray", LOCKSTEP, heard.append, _never_converted)
    for node in (talker, listener):
        executor.add_node(node)
    publisher = talker.create_publisher(SprayCommand, "spray", LOCKSTEP)
    built: list[SprayCommand] = []

    def build(snapshot: object, rate: float) -> SprayCommand:
        built.append(SprayCommand(robot_id=2, rate=rate))
        return built[-1]

    first, second = object(), object()
    talker.send(publisher, first, build, -1.5)  # only bus subscribers: no message is built
    assert spin_until(executor, lambda: len(heard) == 1, timeout=10.0)
    assert heard == [first]  # the very object, not a decoded copy
    assert built == []
    assert talker.sent["/spray"] == 0

    outside: list[SprayCommand] = []
    plain = LockstepNode("plain", context=rclpy_context)  # no bus: over DDS
    plain.create_subscription(SprayCommand, "spray", outside.append, LOCKSTEP)
    executor.add_node(plain)
    assert spin_until(executor, lambda: publisher.get_subscription_count() == 1, timeout=10.0)
    talker.send(publisher, second, build, -1.5)
    assert spin_until(executor, lambda: len(heard) == 2 and outside, timeout=10.0)
    assert heard == [first, second]
    assert len(built) == 1
    assert (outside[0].robot_id, outside[0].rate) == (2, -1.5)
    assert talker.sent["/spray"] == 1
    assert sorted(talker.subscriber_names("spray")) == ["listener", "plain"]
    for node in (talker, listener, plain):
        node.destroy_node()


def test_a_subscriber_that_appears_gets_the_very_next_send(
    rclpy_context: Any, spun: tuple[Any, LocalBus]
) -> None:
    executor, bus = spun
    talker = LockstepNode("talker", bus=bus, context=rclpy_context)
    executor.add_node(talker)
    publisher = talker.create_publisher(SprayCommand, "spray", LOCKSTEP)
    talker.send(publisher, 1, _spray_command)
    assert talker.sent["/spray"] == 0  # nobody over DDS: not published
    late = LockstepNode("late", context=rclpy_context)
    heard: list[SprayCommand] = []
    late.create_subscription(SprayCommand, "spray", heard.append, LOCKSTEP)
    executor.add_node(late)
    # no executor turn in between: the match event is not handled yet, the send sees it
    talker.send(publisher, 2, _spray_command)
    assert talker.sent["/spray"] == 1
    assert spin_until(executor, lambda: len(heard) == 1, timeout=10.0)
    assert heard[0].robot_id == 2
    for node in (talker, late):
        node.destroy_node()


def _chain_of_sends(
    rclpy_context: Any, spun: tuple[Any, LocalBus], total: int
) -> tuple[LockstepNode, list[int]]:
    """A talker on the bus that sends 1, 2, ..., ``total`` on /spray, one per delivery (each
    delivery posts the next: one bundle each, ``BATCH`` of them a batch); not started."""
    executor, bus = spun
    talker = LockstepNode("talker", bus=bus, context=rclpy_context)
    executor.add_node(talker)
    publisher = talker.create_publisher(SprayCommand, "spray", LOCKSTEP)
    delivered: list[int] = []

    def relay(value: int) -> None:
        delivered.append(value)
        talker.send(publisher, value, _spray_command)
        if value < total:
            bus.post("/chain", value + 1)

    bus.subscribe("/chain", "relay", relay)
    return talker, delivered


def _late_listener(rclpy_context: Any, executor: Any, heard: list[int]) -> LockstepNode:
    late = LockstepNode("late", context=rclpy_context)
    late.create_subscription(
        SprayCommand, "spray", lambda message: heard.append(message.robot_id), LOCKSTEP
    )
    executor.add_node(late)
    return late


def test_a_subscriber_that_appears_between_two_batches_gets_every_later_send(
    rclpy_context: Any, spun: tuple[Any, LocalBus]
) -> None:
    executor, bus = spun
    total, heard = 4 * BATCH, list[int]()
    talker, delivered = _chain_of_sends(rclpy_context, spun, total)
    bus.post("/chain", 1)
    assert spin_until(executor, lambda: len(delivered) > BATCH, timeout=30.0)
    before = len(delivered)  # between two executor turns: no batch runs
    assert 0 < before < total
    late = _late_listener(rclpy_context, executor, heard)
    assert spin_until(executor, lambda: len(heard) == total - before, timeout=30.0)
    spin_until(executor, lambda: False, timeout=0.3)
    assert heard == list(range(before + 1, total + 1))  # every send after it appeared
    assert talker.sent["/spray"] == total - before
    for node in (talker, late):
        node.destroy_node()


def test_a_subscriber_that_appears_while_a_batch_runs_gets_every_send_from_the_next_batch(
    rclpy_context: Any, spun: tuple[Any, LocalBus]
) -> None:
    executor, bus = spun
    total, heard, made = 4 * BATCH, list[int](), list[LockstepNode]()
    talker, delivered = _chain_of_sends(rclpy_context, spun, total)
    appears_at = BATCH + 5  # in the second batch: deliveries BATCH + 1 to 2 * BATCH

    def watch(value: int) -> None:  # a handler of the bus makes a subscriber mid-batch
        if value == appears_at:
            made.append(_late_listener(rclpy_context, executor, heard))

    bus.subscribe("/chain", "watcher", watch)
    bus.post("/chain", 1)
    next_batch = 2 * BATCH + 1
    assert spin_until(executor, lambda: len(heard) >= total - next_batch + 1, timeout=30.0)
    spin_until(executor, lambda: False, timeout=0.3)
    assert delivered == list(range(1, total + 1))
    # from the next batch on, every send, in order; all that was published arrived
    assert heard[-(total - next_batch + 1) :] == list(range(next_batch, total + 1))
    assert heard == sorted(heard)
    assert heard[0] > appears_at
    assert talker.sent["/spray"] == len(heard)
    for node in (talker, *made):
        node.destroy_node()


def _spray_command(robot_id: int) -> SprayCommand:
    return SprayCommand(robot_id=robot_id)


def _never_converted(message: Any) -> Any:
    raise AssertionError("a bus subscriber converted a DDS message")
