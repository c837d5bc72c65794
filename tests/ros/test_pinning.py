"""Writer pinning decides from the ROS graph's view of each writer, which lags behind messages:
a message of a writer the graph does not name yet is held aside and judged once it is named."""

from __future__ import annotations

from collections import deque
from types import SimpleNamespace
from typing import Any

import pytest
from fodiff_ros import pinning
from fodiff_ros.pinning import HELD, NAME_WAIT, UNKNOWN_NODE, WriterPins

TOPIC = "/actuator_8/spray"
ROBOT, IMPOSTOR = b"\x01" * 16, b"\x02" * 16


class _Timer:
    def __init__(self) -> None:
        self.canceled = False

    def cancel(self) -> None:
        self.canceled = True

    def reset(self) -> None:
        self.canceled = False

    def is_canceled(self) -> bool:
        return self.canceled


class _Graph:
    """A node whose graph lists the writers of TOPIC with the node names given."""

    def __init__(self) -> None:
        self.writers: dict[bytes, str] = {}
        self.timers: list[_Timer] = []

    def get_publishers_info_by_topic(self, topic: str) -> list[Any]:
        assert topic == TOPIC
        return [SimpleNamespace(endpoint_gid=g, node_name=n) for g, n in self.writers.items()]

    def create_timer(self, period: float, callback: Any, clock: Any) -> _Timer:
        assert period == pinning.NAME_POLL
        self.timers.append(_Timer())
        return self.timers[-1]


Decision = tuple[str, bytes, "str | None"]


def _pins(graph: _Graph, monkeypatch: pytest.MonkeyPatch) -> tuple[WriterPins, list[Decision]]:
    decided: list[Decision] = []
    pins = WriterPins(graph, lambda *decision: decided.append(decision))  # type: ignore[arg-type]
    pins._expected[TOPIC] = "actuator_8"
    pins._pending[TOPIC] = deque()
    monkeypatch.setattr(pins, "_writer", lambda topic, data: data[:16])  # the GID leads
    return pins, decided


def test_a_writer_whose_node_the_graph_does_not_know_yet_is_held_then_taken_and_pinned(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    graph = _Graph()
    pins, decided = _pins(graph, monkeypatch)
    graph.writers[ROBOT] = UNKNOWN_NODE  # the endpoint is discovered, its node not yet
    assert pins.refusal(TOPIC, ROBOT + b"spray 0") == HELD
    assert pins.refusal(TOPIC, ROBOT + b"spray 1") == HELD  # behind its first message
    assert TOPIC not in pins.pinned
    assert [timer.canceled for timer in graph.timers] == [False]  # judging later, off the call
    pins.judge_unnamed()
    assert decided == []  # still unnamed: still held
    graph.writers[ROBOT] = "actuator_8"  # the node's announcement has arrived
    pins.judge_unnamed()
    assert decided == [(TOPIC, ROBOT + b"spray 0", None), (TOPIC, ROBOT + b"spray 1", None)]
    assert pins.pinned[TOPIC] == ROBOT
    assert pins.awaiting_names == 0
    assert graph.timers[0].canceled  # nothing waits: the timer stops
    assert pins.refusal(TOPIC, ROBOT + b"spray 2") is None  # pinned: taken at once


def test_an_impostor_that_publishes_before_its_name_is_known_is_refused_once_named(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    graph = _Graph()
    pins, decided = _pins(graph, monkeypatch)
    graph.writers[IMPOSTOR] = UNKNOWN_NODE  # the race: its spray comes before its name
    assert pins.refusal(TOPIC, IMPOSTOR + b"rate -50") == HELD
    graph.writers[ROBOT] = "actuator_8"
    assert pins.refusal(TOPIC, ROBOT + b"spray 0") is None  # the robot is not held up by it
    assert pins.pinned[TOPIC] == ROBOT
    graph.writers[IMPOSTOR] = "impostor"
    pins.judge_unnamed()
    assert decided == [
        (
            TOPIC,
            IMPOSTOR + b"rate -50",
            f"writer {IMPOSTOR.hex()} belongs to node 'impostor', not 'actuator_8'",
        )
    ]
    assert pins.refusal(TOPIC, IMPOSTOR + b"rate -50") == decided[0][2]  # named: at once
    del graph.writers[IMPOSTOR]  # its name was asked once: a writer's node never changes
    assert pins.refusal(TOPIC, IMPOSTOR + b"rate -50") == decided[0][2]


def test_an_unnamed_impostor_is_not_pinned_ahead_of_the_robot(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    graph = _Graph()
    pins, decided = _pins(graph, monkeypatch)
    graph.writers[IMPOSTOR] = UNKNOWN_NODE
    graph.writers[ROBOT] = UNKNOWN_NODE
    assert pins.refusal(TOPIC, IMPOSTOR + b"rate -50") == HELD
    assert pins.refusal(TOPIC, ROBOT + b"spray 0") == HELD
    graph.writers[ROBOT] = "actuator_8"  # the robot is named first: taken, the impostor waits
    pins.judge_unnamed()
    assert decided == [(TOPIC, ROBOT + b"spray 0", None)]
    assert pins.awaiting_names == 1
    graph.writers[IMPOSTOR] = "impostor"
    pins.judge_unnamed()
    assert decided[1][2] == f"writer {IMPOSTOR.hex()} belongs to node 'impostor', not 'actuator_8'"
    assert pins.pinned[TOPIC] == ROBOT


def test_a_writer_the_graph_never_names_is_refused_after_the_name_wait(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    graph = _Graph()
    pins, decided = _pins(graph, monkeypatch)
    now = [100.0]
    monkeypatch.setattr(pinning.time, "monotonic", lambda: now[0])
    assert pins.refusal(TOPIC, IMPOSTOR + b"rate -50") == HELD  # not in the graph at all
    now[0] += NAME_WAIT
    pins.judge_unnamed()
    assert decided == []  # waited exactly NAME_WAIT: still held
    now[0] += 0.01
    pins.judge_unnamed()
    assert decided == [
        (
            TOPIC,
            IMPOSTOR + b"rate -50",
            f"the graph did not name its writer {IMPOSTOR.hex()} within {NAME_WAIT} s",
        )
    ]
    assert TOPIC not in pins.pinned
    assert graph.timers[0].canceled


def test_a_restart_named_late_is_held_until_its_old_writer_is_released(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    graph = _Graph()
    pins, decided = _pins(graph, monkeypatch)
    graph.writers[ROBOT] = "actuator_8"
    assert pins.refusal(TOPIC, ROBOT + b"spray 0") is None
    restart = b"\x03" * 16
    graph.writers[restart] = UNKNOWN_NODE  # the restart announces before the graph names it
    assert pins.refusal(TOPIC, restart + b"state 0") == HELD
    graph.writers[restart] = "actuator_8"
    pins.judge_unnamed()
    assert decided == []  # a restart of the pinned robot: held, not refused, not counted
    assert pins.release(TOPIC) == [restart + b"state 0"]
    assert pins.pinned[TOPIC] == restart


def test_a_restart_keeps_its_first_messages_its_announcement_first_when_it_sends_many(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # a restart that stepped its old self's kept CoverageStates may send a state a step
    graph = _Graph()
    pins, _ = _pins(graph, monkeypatch)
    restart = b"\x03" * 16
    graph.writers[ROBOT] = graph.writers[restart] = "actuator_8"
    assert pins.refusal(TOPIC, ROBOT + b"state 0") is None
    sent = [restart + f"state {k}".encode() for k in range(pinning.PENDING_DEPTH + 5)]
    assert {pins.refusal(TOPIC, data) for data in sent} == {HELD}
    assert pins.release(TOPIC) == sent[: pinning.PENDING_DEPTH]
