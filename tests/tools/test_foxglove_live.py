"""The live Foxglove view: a run's topics over WebSocket, the same messages as its bag."""

from __future__ import annotations

import signal
import socket
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from fodiff_bringup.bag import records
from fodiff_bringup.live_view import DISPLAY_PERIOD
from fodiff_coordinator.markers import TRAIL_EVERY
from fodiff_ros.graph import (
    CLOCK_TOPIC,
    COVERAGE_MARKERS_TOPIC,
    FIELD_IMAGE_TOPIC,
    FIELD_STATE_TOPIC,
    graph_topics,
)
from fodiff_ros.wire import decode
from fodiff_testing.processes import NODE_PROCESSES, SCRIPTS, run_script, stop
from foxglove_support import SUBPROTOCOLS, ServingScript, Session, watch
from mcap.reader import make_reader
from tools_support import PROCESS_TIMEOUT, Recorded

ROBOTS = 4  # the static scenario's
FIELD_TYPE = "fodiff_msgs/msg/FieldState"
SERVED_DURATION = 2.0  # simulated seconds of the live runs: 500 steps


def bag_schemas(bag: Path) -> tuple[str, dict[str, tuple[str, str, str, bytes]]]:
    """The MCAP profile of the bag, and per topic: message encoding, schema name, encoding, data."""
    (path,) = bag.glob("*.mcap")
    with path.open("rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        assert summary is not None
        channels = {
            channel.topic: (
                channel.message_encoding,
                summary.schemas[channel.schema_id].name,
                summary.schemas[channel.schema_id].encoding,
                summary.schemas[channel.schema_id].data,
            )
            for channel in summary.channels.values()
        }
        return reader.get_header().profile, channels


def bag_fields(bag: Path) -> dict[int, object]:
    """The bag's FieldState messages by step."""
    fields = (decode(data, FIELD_TYPE) for _, _, data in records(bag, {FIELD_STATE_TOPIC}))
    return {message.step: message for message in fields}


def assert_same_field_states(
    session: Session, bag: Path, last_step: int, *, on_clock: bool = True, at_least: int = 100
) -> None:
    """The served FieldStates come in step order up to ``last_step``, at least ``at_least`` of
    them, each equal to the bag's message of its step (a client that falls behind may miss
    some: the server drops them).

    With ``on_clock`` each was logged at the latest /clock, at most one step older than it
    (a tap that joins a running graph gets the transient-local history as a burst, logged
    at the /clock of its arrival).
    """
    expected = bag_fields(bag)
    assert FIELD_STATE_TOPIC in session.messages, (session.subscribed, session.ended)
    served = [
        (time_ns, decode(data, FIELD_TYPE))
        for time_ns, data in session.messages[FIELD_STATE_TOPIC]
    ]
    steps = [message.step for _, message in served]
    assert len(steps) >= at_least, steps
    assert steps == sorted(set(steps))
    assert steps[-1] == last_step
    for time_ns, message in served:
        original = expected[message.step]
        assert message.header.stamp.sec == original.header.stamp.sec
        assert message.header.stamp.nanosec == original.header.stamp.nanosec
        assert message.amount == original.amount
        assert message.l2_norm_nodal == original.l2_norm_nodal
        np.testing.assert_array_equal(message.concentration, original.concentration)
        if on_clock:
            stamp_ns = message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec
            assert stamp_ns - 4_000_000 <= time_ns <= stamp_ns


def assert_advertises_the_bags_channels(session: Session, bag: Path) -> None:
    """Every graph topic is a channel with the bag's ros2msg schema, CDR messages (and so
    are the ROS topics every node has, /rosout and /parameter_events)."""
    _, schemas = bag_schemas(bag)
    topics = graph_topics(ROBOTS)
    assert session.subprotocol in SUBPROTOCOLS
    assert set(topics) <= set(session.channels)
    for topic, channel in session.channels.items():
        encoding, name, schema_encoding, data = schemas[topic]
        assert (channel["encoding"], channel["schemaName"]) == (encoding, name)
        assert channel["schemaEncoding"] == schema_encoding == "ros2msg"
        assert channel["schema"].encode("utf-8") == data
    for topic in topics.values():
        assert session.channels[topic.name]["schemaName"] == topic.type_name


@pytest.fixture
def listening_port() -> Iterator[int]:
    """A port of 127.0.0.1 that a socket of this test listens on (so it is in use)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as held:
        held.bind(("127.0.0.1", 0))
        held.listen()
        yield held.getsockname()[1]


# One process: at most one FieldState every DISPLAY_PERIOD of the 2 s of wall time the run
# is paced to (half of that on a busy machine), and the last; processes: every one.
DISPLAYED = int(SERVED_DURATION / DISPLAY_PERIOD / 2)


@NODE_PROCESSES  # with --processes: a graph of node processes
@pytest.mark.parametrize(
    ("layout", "at_least"),
    [([], DISPLAYED), (["--processes"], 100)],
    ids=["one process", "processes"],
)
def test_run_system_serves_every_topic_live_with_the_values_of_its_bag(
    tmp_path: Path, layout: list[str], at_least: int
) -> None:
    bag = tmp_path / "bag"
    script = ServingScript(
        "run_system.py", *layout, "--duration", str(SERVED_DURATION), "--realtime-factor", "1",
        "--bag", str(bag),
    )
    try:
        session = watch(script.url(PROCESS_TIMEOUT), [FIELD_STATE_TOPIC], PROCESS_TIMEOUT)
        script.process.wait(timeout=PROCESS_TIMEOUT)
    finally:
        stop(script.process, timeout=PROCESS_TIMEOUT)
    assert script.process.returncode == 0, "".join(script.stderr)
    assert "time" in session.server_info["capabilities"]
    assert_advertises_the_bags_channels(session, bag)
    assert_same_field_states(session, bag, last_step=500, at_least=at_least)
    if not layout:
        assert len(session.messages[FIELD_STATE_TOPIC]) < 501 / 2  # at the display rate
    # the app's clock: the simulated time, step by step up to the end of the run
    assert session.times == sorted(set(session.times))
    assert all(time_ns % 4_000_000 == 0 for time_ns in session.times)  # dt = 4 ms
    assert session.times[-1] == int(SERVED_DURATION * 1e9)


def test_replay_serves_the_bags_messages_with_its_time_range(recorded: Recorded) -> None:
    script = ServingScript("replay.py", str(recorded.bag), "--rate", "2")
    fields = len(bag_fields(recorded.bag))
    try:
        session = watch(
            script.url(PROCESS_TIMEOUT),
            [FIELD_STATE_TOPIC, CLOCK_TOPIC],
            PROCESS_TIMEOUT,
            until=lambda seen: len(seen.messages.get(FIELD_STATE_TOPIC, [])) >= fields,
        )
        script.process.send_signal(signal.SIGINT)
        script.process.wait(timeout=PROCESS_TIMEOUT)
    finally:
        stop(script.process, timeout=PROCESS_TIMEOUT)
    assert script.process.returncode == 130, "".join(script.stderr)
    stamps = [timestamp for _, timestamp, _ in records(recorded.bag)]
    info = session.server_info
    assert "playbackControl" in info["capabilities"]
    start, end = info["dataStartTime"], info["dataEndTime"]
    assert start["sec"] * 1_000_000_000 + start["nsec"] == min(stamps)
    assert end["sec"] * 1_000_000_000 + end["nsec"] == max(stamps)
    assert_advertises_the_bags_channels(session, recorded.bag)
    assert_same_field_states(session, recorded.bag, last_step=500)
    assert len(session.messages[FIELD_STATE_TOPIC]) == 501  # every one, from step 0


@NODE_PROCESSES  # two processes that must discover each other while the run steps
def test_foxglove_bridge_serves_a_graph_started_apart(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    bridge = ServingScript("foxglove_bridge.py", serve=["--port", "0"])
    run: subprocess.Popen[str] | None = None
    try:
        url = bridge.url(PROCESS_TIMEOUT)
        # The field builds FieldState for DDS only once a subscriber has matched, so the
        # bridge must discover the run while it steps: half real time gives it 4 s to.
        run = subprocess.Popen(
            [sys.executable, str(SCRIPTS / "run_system.py"), "--duration", str(SERVED_DURATION),
             "--realtime-factor", "0.5", "--bag", str(bag)],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        session = watch(
            url,
            [FIELD_STATE_TOPIC],
            PROCESS_TIMEOUT,
            until=lambda seen: any(
                decode(data, FIELD_TYPE).step == 500
                for _, data in seen.messages.get(FIELD_STATE_TOPIC, [])[-1:]
            ),
        )
        _, stderr = run.communicate(timeout=PROCESS_TIMEOUT)
        assert run.returncode == 0, stderr
        bridge.process.send_signal(signal.SIGINT)
        bridge.process.wait(timeout=PROCESS_TIMEOUT)
    finally:
        stop(bridge.process, timeout=PROCESS_TIMEOUT)
        if run is not None:
            stop(run, timeout=PROCESS_TIMEOUT)
    assert bridge.process.returncode == 130, "".join(bridge.stderr)
    assert_advertises_the_bags_channels(session, bag)
    assert_same_field_states(session, bag, last_step=500, on_clock=False)


def test_bags_open_in_foxglove_as_they_are(recorded: Recorded) -> None:
    profile, schemas = bag_schemas(recorded.bag)
    assert profile == "ros2"
    topics = graph_topics(ROBOTS)
    assert set(topics) <= set(schemas)
    for encoding, _, schema_encoding, data in schemas.values():
        assert (encoding, schema_encoding) == ("cdr", "ros2msg")
        assert data
    for topic in topics.values():
        assert schemas[topic.name][1] == topic.type_name
    # the definition carries the nested types Foxglove needs to decode the message
    assert b"MSG: std_msgs/Header" in schemas[FIELD_STATE_TOPIC][3]


def test_markers_and_image_carry_what_foxglove_panels_need(recorded: Recorded) -> None:
    """Frame ``map`` everywhere; a trajectory per robot: its positions every TRAIL_EVERY steps
    up to the markers' step, as the robot announced them (ActuatorState)."""
    positions = {
        (message.robot_id, message.step): (message.position.x, message.position.y)
        for topic, _, data in records(recorded.bag)
        if topic.endswith("/state") and topic.startswith("/actuator_")
        for message in [decode(data, "fodiff_msgs/msg/ActuatorState")]
    }
    arrays = [
        decode(data, "visualization_msgs/msg/MarkerArray")
        for _, _, data in records(recorded.bag, {COVERAGE_MARKERS_TOPIC})
    ]
    images = [
        decode(data, "sensor_msgs/msg/Image")
        for _, _, data in records(recorded.bag, {FIELD_IMAGE_TOPIC})
    ]
    assert len(arrays) == 11  # every 0.2 s of the 2 s run
    assert {image.header.frame_id for image in images} == {"map"}
    assert (images[0].encoding, images[0].width, images[0].height) == ("32FC1", 29, 29)
    last = arrays[-1]
    assert {marker.header.frame_id for marker in last.markers} == {"map"}
    step = 500
    trajectories = {m.id: m for m in last.markers if m.ns == "trajectories"}
    assert sorted(trajectories) == list(range(ROBOTS))
    for robot_id, trajectory in trajectories.items():
        assert trajectory.type == 4  # LINE_STRIP
        points = [(point.x, point.y) for point in trajectory.points]
        assert points == [positions[robot_id, k] for k in range(0, step + 1, TRAIL_EVERY)]


def serving_command(script: str, bag: Path, recorded: Recorded) -> list[str]:
    """A command line of ``script`` that would serve to Foxglove (its address left to add)."""
    if script == "run_system.py":
        return [script, "--duration", "0.1", "--bag", str(bag), "--foxglove"]
    if script == "replay.py":
        return [script, str(recorded.bag), "--foxglove"]
    return [script]


def address_option(script: str, name: str) -> str:
    """The option that sets the server's ``name`` (port, host) in ``script``."""
    return f"--{name}" if script == "foxglove_bridge.py" else f"--foxglove-{name}"


SERVING_SCRIPTS = ["run_system.py", "replay.py", "foxglove_bridge.py"]


def refusal(script: str, option: str, value: str, recorded: Recorded, tmp_path: Path) -> str:
    """The one line ``script`` prints when it cannot serve with ``option value``; checks
    that it exits with code 2 and makes nothing (no bag)."""
    bag = tmp_path / "bag"
    result = run_script(
        *serving_command(script, bag, recorded),
        address_option(script, option),
        value,
        timeout=PROCESS_TIMEOUT,
    )
    assert result.returncode == 2
    assert not bag.exists()
    (line,) = result.stderr.strip().splitlines()
    return line


@pytest.mark.parametrize("script", SERVING_SCRIPTS)
def test_a_port_in_use_is_a_one_line_error_before_anything_runs(
    script: str, listening_port: int, recorded: Recorded, tmp_path: Path
) -> None:
    line = refusal(script, "port", str(listening_port), recorded, tmp_path)
    assert line == (
        f"{script.removesuffix('.py')}: cannot serve on 127.0.0.1:{listening_port}: "
        "Failed to bind port: Address already in use (os error 98)"
    )


@pytest.mark.parametrize("script", SERVING_SCRIPTS)
@pytest.mark.parametrize("host", ["no.such.host.invalid", "192.0.2.1"])
def test_a_bad_host_is_a_one_line_error_before_anything_runs(
    script: str, host: str, recorded: Recorded, tmp_path: Path
) -> None:
    line = refusal(script, "host", host, recorded, tmp_path)
    assert line.startswith(f"{script.removesuffix('.py')}: cannot serve on {host}:8765: ")
    assert "Failed to bind port" in line
