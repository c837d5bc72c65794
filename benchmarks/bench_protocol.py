"""The lockstep protocol's own cost between processes: the graph of docs/architecture.md,
without the numerics.

Six processes (field, coordinator, four actuators) exchange the protocol's messages for the
static scenario's 1500 steps, every message at its step, and nothing else: no numerics, no
monitor, no watchdogs. Two ways of making the messages run side by side:

* "prebuilt rosidl": one rclpy message object per topic, reused with only its step changed,
  taken by rclpy as rosidl objects. This is the transport's floor.
* "built as the nodes do": every message built from a core snapshot and encoded, every
  received one decoded and converted, with ``fodiff_ros.convert`` and ``fodiff_ros.wire``.

The gap between these rows and ``bench_system.py``'s "processes" row is what the numerics,
the node logic and the monitor cost. A protocol change (fewer messages a step) can be tried
here first. Run from the repository root, inside the environment (``source scripts/env.sh``):
    python benchmarks/bench_protocol.py [--repeat N]
"""

from __future__ import annotations

import argparse
import itertools
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import rclpy
from fodiff_core.system import (
    ActuatorSnapshot,
    CellPolygons,
    CellReport,
    CoverageSnapshot,
    FieldSnapshot,
    SprayCommandData,
)
from fodiff_core.system.snapshots import frozen_array
from fodiff_msgs.msg import ActuatorState, CoverageState, FieldState, SprayCommand
from fodiff_ros import convert, wire
from fodiff_ros.executors import make_executor
from fodiff_ros.graph import (
    ACTUATOR_NODE,
    COORDINATOR_NODE,
    COVERAGE_STATE_TOPIC,
    FIELD_NODE,
    FIELD_STATE_TOPIC,
    actuator_state_topic,
    node_names,
    spray_topic,
)
from fodiff_ros.qos import LOCKSTEP
from rclpy.executors import Executor
from rclpy.node import Node

STEPS = 1500  # the 6 s static scenario at dt = 4 ms
DT = 0.004
ROBOTS = 4
START_AFTER = 1.0  # wall seconds the field waits once everyone is discovered
MODES = {"prebuilt rosidl": "prebuilt", "built as the nodes do": "wire"}


DT_NS = convert.step_nanoseconds(DT)
SENSORS = frozen_array(np.linspace(0.0, 1.0, 841))
CELLS = tuple(
    CellReport(
        robot_id=i,
        centroid=(0.3, 0.4),
        mass=1.0,
        mean=0.1,
        polygons=CellPolygons.of([np.linspace(0.0, 1.0, 12).reshape(6, 2)]),
    )
    for i in range(ROBOTS)
)


class Endpoints:
    """Publishers and subscriptions of one process, in one of the two MODES."""

    def __init__(self, node: Node, mode: str) -> None:
        self.node = node
        self.wire = mode == "wire"
        self.done = False

    def publisher(
        self, kind: type, topic: str, build: Callable[[int], Any]
    ) -> Callable[[int], None]:
        """A function that publishes the message of a step on ``topic``."""
        handle = self.node.create_publisher(kind, topic, LOCKSTEP)
        if self.wire:
            return lambda step: handle.publish(wire.encode(build(step)))
        prebuilt = kind()

        def publish(step: int) -> None:
            prebuilt.step = step
            handle.publish(prebuilt)

        return publish

    def subscribe(
        self, kind: type, topic: str, read: Callable[[Any], Any], on: Callable[[int], None]
    ) -> None:
        """Call ``on(step)`` for every message on ``topic`` (decoded and read in wire mode)."""
        if self.wire:
            name = wire.type_name(kind)
            self.node.create_subscription(
                kind,
                topic,
                lambda data: on(read(wire.decode(data, name)).step),
                LOCKSTEP,
                raw=True,
            )
        else:
            self.node.create_subscription(kind, topic, lambda message: on(message.step), LOCKSTEP)


def field(ends: Endpoints, executor: Executor) -> None:
    """Publish FieldState(k + 1) once every SprayCommand(k) is in; print the stepping time."""
    publish = ends.publisher(
        FieldState,
        FIELD_STATE_TOPIC,
        lambda k: convert.field_state_msg(
            FieldSnapshot(
                step=k,
                t=k * DT,
                nx=30,
                ny=30,
                sensors=SENSORS,
                amount=1.0,
                l2_norm_nodal=0.1,
                l2_norm=0.2,
                peak=3.0,
                wasted=0.0,
            ),
            DT_NS,
        ),
    )
    sprays: dict[int, int] = {}
    current = [0]
    started = [0.0]

    def on_spray(step: int) -> None:
        sprays[step] = sprays.get(step, 0) + 1
        if step != current[0] or sprays[step] < ROBOTS:
            return
        if step == STEPS:
            print(f"{time.perf_counter() - started[0]:.4f}", flush=True)
            ends.done = True
            return
        current[0] = step + 1
        publish(step + 1)

    for i in range(ROBOTS):
        ends.subscribe(
            SprayCommand,
            spray_topic(i),
            lambda m, i=i: convert.spray_command_data(m, i),
            on_spray,
        )
    node = ends.node
    deadline = time.monotonic() + 60.0
    while node.count_subscribers(FIELD_STATE_TOPIC) < 1 or not all(
        node.count_publishers(spray_topic(i)) for i in range(ROBOTS)
    ):
        executor.spin_once(timeout_sec=0.05)
        if time.monotonic() > deadline:
            sys.exit("field: the other processes were not discovered within 60 s")
    time.sleep(START_AFTER)
    started[0] = time.perf_counter()
    publish(0)


def coordinator(ends: Endpoints) -> None:
    """Publish CoverageState(k) once FieldState(k) and every ActuatorState(k) are in."""
    publish = ends.publisher(
        CoverageState,
        COVERAGE_STATE_TOPIC,
        lambda k: convert.coverage_state_msg(
            CoverageSnapshot(step=k, t=k * DT, refreshed=False, unit="nodal", cells=CELLS), DT_NS
        ),
    )
    fields: set[int] = set()
    states: dict[int, int] = {}

    def ready(step: int) -> None:
        if step in fields and states.get(step, 0) == ROBOTS:
            publish(step)
            ends.done = step == STEPS

    def on_field(step: int) -> None:
        fields.add(step)
        ready(step)

    def on_state(step: int) -> None:
        states[step] = states.get(step, 0) + 1
        ready(step)

    ends.subscribe(
        FieldState, FIELD_STATE_TOPIC, lambda m: convert.field_snapshot(m, 30, 30, DT), on_field
    )
    for i in range(ROBOTS):
        ends.subscribe(
            ActuatorState,
            actuator_state_topic(i),
            lambda m, i=i: convert.actuator_snapshot(m, i),
            on_state,
        )


def actuator(ends: Endpoints, robot: int) -> None:
    """On CoverageState(k): SprayCommand(k), then ActuatorState(k + 1)."""
    spray = ends.publisher(
        SprayCommand,
        spray_topic(robot),
        lambda k: convert.spray_command_msg(
            SprayCommandData(step=k, robot_id=robot, position=(0.5, 0.5), rate=-0.1), DT_NS
        ),
    )
    send_state = ends.publisher(
        ActuatorState,
        actuator_state_topic(robot),
        lambda k: convert.actuator_state_msg(
            ActuatorSnapshot(
                step=k, robot_id=robot, position=(0.5, 0.5), velocity=(0.0, 0.0), sprayed=0.0
            ),
            DT_NS,
        ),
    )

    def on_coverage(step: int) -> None:
        spray(step)
        if step == STEPS:
            ends.done = True
            return
        send_state(step + 1)

    ends.subscribe(
        CoverageState,
        COVERAGE_STATE_TOPIC,
        lambda m: convert.coverage_snapshot(m, DT, robot),
        on_coverage,
    )
    send_state(0)


def role(name: str, mode: str) -> None:
    """Run the process ``name`` of the graph until the last step."""
    rclpy.init()
    node = rclpy.create_node(name)
    executor = make_executor()
    executor.add_node(node)
    ends = Endpoints(node, mode)
    if name == FIELD_NODE:
        field(ends, executor)
    elif name == COORDINATOR_NODE:
        coordinator(ends)
    else:
        actuator(ends, int(name.removeprefix(f"{ACTUATOR_NODE}_")))
    while not ends.done:
        executor.spin_once(timeout_sec=0.5)
    time.sleep(0.5)  # the last messages still reach their subscribers


def run_graph(mode: str, domain: int) -> float:
    """Start the six processes in ``mode``; return the field's stepping time in seconds."""
    env = {**os.environ, "ROS_DOMAIN_ID": str(domain), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    names = node_names(range(ROBOTS))
    processes = [
        subprocess.Popen(
            [sys.executable, __file__, "--role", name, "--mode", mode],
            env=env,
            stdout=subprocess.PIPE if name == FIELD_NODE else subprocess.DEVNULL,
            text=True,
        )
        for name in names
    ]
    try:
        output, _ = processes[0].communicate(timeout=300.0)
        for process in processes[1:]:
            process.wait(timeout=30.0)
    finally:
        for process in processes:
            if process.poll() is None:
                process.kill()
                process.wait(timeout=10.0)
    if processes[0].returncode != 0:
        raise RuntimeError(f"{mode}: the field process failed (code {processes[0].returncode})")
    return float(output.strip())


def main() -> None:
    """Run each mode ``--repeat`` times, interleaved; print the medians and their ratio."""
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--repeat", type=int, default=3, help="runs of each mode (default 3)")
    options.add_argument("--role", help=argparse.SUPPRESS)
    options.add_argument("--mode", help=argparse.SUPPRESS)
    arguments = options.parse_args()
    if arguments.role:
        role(arguments.role, arguments.mode)
        return
    # Domains 1 to 9, a new one every run, as bench_system.py (the tests take 10 to 232).
    domains = itertools.count(os.getpid())
    runs: dict[str, list[float]] = {label: [] for label in MODES}
    for _ in range(arguments.repeat):
        for label, mode in MODES.items():
            runs[label].append(run_graph(mode, 1 + next(domains) % 9))
    print(
        f"lockstep protocol, {STEPS} steps ({STEPS * DT:g} s simulated), 6 processes, "
        f"median of {arguments.repeat} interleaved runs"
    )
    medians = {label: statistics.median(seconds) for label, seconds in runs.items()}
    for label, seconds in medians.items():
        print(
            f"{label:>22}  {seconds:7.3f} s  {STEPS / seconds:6.0f} steps/s  "
            f"{STEPS * DT / seconds:5.2f}x real time"
        )
    floor, built = medians.values()
    print(f"built as the nodes do / prebuilt rosidl = {built / floor:.2f}")


if __name__ == "__main__":
    main()
