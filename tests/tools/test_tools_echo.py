"""echo: messages as ros2-topic-echo YAML, from a sample, a bag and a live topic."""

from __future__ import annotations

import signal
import subprocess
import sys

import pytest
import yaml
from fodiff_bringup.bag import messages
from fodiff_bringup.message_yaml import echo_text, message_to_yaml
from fodiff_core import driver
from fodiff_core.scenario import preset
from fodiff_msgs.msg import CoverageState, FieldState, RobotCell
from fodiff_ros.graph import COVERAGE_STATE_TOPIC, FIELD_STATE_TOPIC
from fodiff_testing.processes import SCRIPTS, run_script
from geometry_msgs.msg import Point
from tools_support import PROCESS_TIMEOUT, Recorded


def field_state() -> FieldState:
    message = FieldState()
    message.header.stamp.sec, message.header.stamp.nanosec = 1, 4_000_000
    message.header.frame_id = "map"
    message.step, message.nx, message.ny = 251, 30, 30
    message.x_min, message.x_max, message.y_min, message.y_max = 0.0, 1.0, 0.0, 1.0
    message.concentration = [0.25 * i - 3.0 for i in range(29 * 29)]
    message.amount, message.l2_norm_nodal, message.l2_norm = 8.25, 0.84, 3.5
    message.peak, message.wasted = 120.5, 1e-300
    return message


def coverage_state(cells: int = 4) -> CoverageState:
    message = CoverageState()
    message.header.stamp.sec, message.header.stamp.nanosec = 1, 200_000_000
    message.header.frame_id = "map"
    message.step, message.centroids_refreshed, message.unit = 300, True, "nodal"
    message.cells = [
        RobotCell(
            robot_id=robot,
            centroid=Point(x=0.25 + 0.5 * (robot % 2), y=0.25, z=0.0),
            mass=1.5 * robot,
            mean_concentration=0.001 * robot,
            polygon=[0.0, 0.0, 0.5, 0.0, 0.5, 0.5],
        )
        for robot in range(cells)
    ]
    return message


def parse_echo(text: str) -> list[dict]:
    """The documents of echo output: YAML bodies each ended by a line '---'."""
    assert text.endswith("---\n")
    bodies = text.split("---\n")[:-1]
    return [yaml.safe_load(body) for body in bodies]


def test_field_state_yaml_has_fields_in_declaration_order_and_truncates() -> None:
    message = field_state()
    text = echo_text(message)
    assert text.endswith("\n---\n")
    (document,) = parse_echo(text)
    assert list(document) == list(FieldState.get_fields_and_field_types())
    assert list(document["header"]) == ["stamp", "frame_id"]
    assert document["header"]["stamp"] == {"sec": 1, "nanosec": 4_000_000}
    values = document["concentration"]
    assert len(values) == 129  # 128 values, then the truncation marker
    assert values[-1] == "..."
    assert values[:-1] == [0.25 * i - 3.0 for i in range(128)]
    assert document["wasted"] == 1e-300
    assert "\n- '...'\n" in text  # a quoted block-list item, as ros2 topic echo prints
    assert "concentration:\n- -3.0\n- -2.75\n" in text  # block list, not flow style


def test_field_state_yaml_without_truncation_and_without_arrays() -> None:
    message = field_state()
    whole = yaml.safe_load(message_to_yaml(message, truncate_length=None))
    assert whole["concentration"] == [0.25 * i - 3.0 for i in range(841)]
    summary = yaml.safe_load(message_to_yaml(message, no_arr=True))
    assert summary["concentration"] == "<sequence type: double, length: 841>"
    assert summary["amount"] == 8.25


def test_coverage_state_yaml_nests_cells_and_cuts_long_lists() -> None:
    (document,) = parse_echo(echo_text(coverage_state(), truncate_length=2))
    assert list(document) == ["header", "step", "centroids_refreshed", "unit", "cells"]
    cells = document["cells"]
    assert len(cells) == 3
    assert cells[-1] == "..."
    assert list(cells[1]) == list(RobotCell.get_fields_and_field_types())
    assert cells[1]["centroid"] == {"x": 0.75, "y": 0.25, "z": 0.0}
    assert cells[1]["polygon"] == [0.0, 0.0, "..."]
    assert document["header"]["frame_id"] == "ma..."  # strings are cut too
    summary = yaml.safe_load(message_to_yaml(coverage_state(), no_arr=True))
    assert summary["cells"] == "<sequence type: fodiff_msgs/msg/RobotCell, length: 4>"


def test_echo_of_a_bag_prints_its_messages_in_order(recorded: Recorded) -> None:
    completed = run_script(
        "echo.py", COVERAGE_STATE_TOPIC, "--bag", str(recorded.bag), "--no-arr",
        timeout=PROCESS_TIMEOUT,
    )
    assert completed.returncode == 0, completed.stderr
    documents = parse_echo(completed.stdout)
    expected = [m for topic, _, m in messages(recorded.bag) if topic == COVERAGE_STATE_TOPIC]
    assert [d["step"] for d in documents] == [m.step for m in expected]
    assert [d["centroids_refreshed"] for d in documents] == [
        m.centroids_refreshed for m in expected
    ]


def test_echo_reports_a_topic_that_never_appears() -> None:
    completed = run_script(
        "echo.py", "/no/such/topic", "--once", "--timeout", "0.5", timeout=PROCESS_TIMEOUT
    )
    assert completed.returncode == 1
    assert "no publisher of /no/such/topic" in completed.stderr
    assert completed.stdout == ""


@pytest.mark.slow
def test_echo_once_prints_a_live_field_state_with_the_runs_numbers() -> None:
    duration = 30.0  # paced at real time, interrupted once the echo is done: outlives its start
    graph = subprocess.Popen(
        [
            sys.executable, str(SCRIPTS / "run_system.py"),
            "--duration", str(duration), "--realtime-factor", "1.0",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        completed = run_script(
            "echo.py", FIELD_STATE_TOPIC, "--once", "--timeout", "20", timeout=PROCESS_TIMEOUT
        )
    finally:
        if graph.poll() is None:
            graph.send_signal(signal.SIGINT)
        try:
            graph.wait(timeout=PROCESS_TIMEOUT)
        except subprocess.TimeoutExpired:
            graph.kill()
            graph.wait(timeout=PROCESS_TIMEOUT)
    assert completed.returncode == 0, completed.stderr
    (document,) = parse_echo(completed.stdout)
    step = document["step"]
    assert isinstance(step, int)
    assert len(document["concentration"]) == 129
    scenario = preset("static")
    dt = scenario.field.dt
    assert document["header"]["stamp"]["sec"] + document["header"]["stamp"]["nanosec"] * 1e-9 == (
        pytest.approx(step * dt, abs=1e-9)
    )
    # The number printed is the run's number at that step, to the last bit.
    if step == 0:
        assert document["amount"] == 0.0
    else:
        reference = driver.run(scenario, duration=step * dt)
        assert document["amount"] == reference.amount[step]
        assert document["l2_norm_nodal"] == reference.l2_norm_nodal[step]
