"""Run a scenario on the ROS graph: all nodes in one process, or one process per node.

Both layouts end with the monitor's ``RunResult`` (the headless driver's type, so the three
ways of running compare number for number) and, if asked, an MCAP bag of every topic. Only
processes this module started are ever signalled, by their PID.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import rclpy
from fodiff_core.scenario import Scenario, scenario_yaml
from fodiff_core.system import FieldSnapshot
from fodiff_ros.executors import make_executor
from fodiff_ros.graph import graph_topics
from fodiff_ros.local_bus import LocalBus
from fodiff_ros.lockstep_node import EXIT_INTERRUPTED, LockstepNode
from fodiff_ros.runner import bound_cleanup, end_cleanup
from fodiff_ros.scheduling import batch_thread
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.task import Future

from fodiff_bringup.graph import build_nodes
from fodiff_bringup.monitor import MonitorNode
from fodiff_bringup.outcome import Outcome
from fodiff_bringup.placement import bind, node_cpus
from fodiff_bringup.recorder import RecorderNode

Progress = Callable[[FieldSnapshot], None]

# Wall seconds between two checks whether a run is over. Checking after every callback
# instead costs about as much as the callbacks of a step, and each timer tick costs rclpy
# about as much as a step's messages.
OVER_CHECK_PERIOD = 0.05
# Wall seconds the processes get to end by themselves after the run, or after a SIGINT.
STOP_GRACE = 10.0
# Wall seconds the monitor may still receive messages once every node process has ended.
MONITOR_GRACE = 5.0


def repo_root() -> Path:
    """The checkout holding ``scripts/`` (env.sh exports it as FODIFF_ROOT)."""
    return Path(os.environ.get("FODIFF_ROOT") or Path(__file__).resolve().parents[4])


class _Session:
    """One rclpy context with the monitor, optionally the recorder and a local bus, in it."""

    def __init__(
        self,
        scenario: Scenario,
        bag: Path | None,
        progress: Progress | None,
        *,
        intra_process: bool,
        metrics_only: bool,
    ) -> None:
        """Create the context, the bus (if ``intra_process``), the monitor and the recorder."""
        self.context = Context()
        rclpy.init(context=self.context)
        self.executor = make_executor(self.context)
        self.nodes: list[Node] = []
        self.bus = self.add(LocalBus(self.context)) if intra_process else None
        self.monitor = self.add(
            MonitorNode(
                scenario, progress, metrics_only=metrics_only, bus=self.bus, context=self.context
            )
        )
        self.recorder = (
            self.add(
                RecorderNode(
                    bag,
                    graph_topics(scenario.robots.count),
                    scenario_yaml=scenario_yaml(scenario),
                    context=self.context,
                )
            )
            if bag
            else None
        )

    @property
    def listeners(self) -> int:
        """Subscribers of field/state this session adds (the field waits for them)."""
        return 1 + int(self.recorder is not None)

    def add(self, node: Any) -> Any:
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    def spin_until(self, done: Callable[[], bool], deadline: float) -> None:
        """Spin until ``done()`` (checked every OVER_CHECK_PERIOD) or the wall ``deadline``.

        Raises:
            ExternalShutdownException: the context was shut down meanwhile (rclpy does that on
                SIGINT, sometimes without raising), so the run was interrupted.
            Exception: what a subscriber of the local bus raised.
        """
        over: Future[bool] = Future()

        def check() -> None:
            if not over.done() and (done() or self._bus_failure() is not None):
                over.set_result(True)

        timer = self.monitor.steady_timer(OVER_CHECK_PERIOD, check)
        try:
            if not done():
                self.executor.spin_until_future_complete(
                    over, timeout_sec=max(0.0, deadline - time.monotonic())
                )
        finally:
            self.monitor.destroy_timer(timer)
        failure = self._bus_failure()
        if failure is not None:
            raise failure
        if not self.context.ok():
            raise ExternalShutdownException()

    def _bus_failure(self) -> Exception | None:
        return None if self.bus is None else self.bus.failure

    def drain_recorder(self, graph: Sequence[LockstepNode]) -> None:
        """Spin until the recorder holds every lockstep message ``graph`` sent (bounded).

        On the bus the nodes run ahead of the recorder's DDS deliveries. Those are taken in
        publishing order, so once the last lockstep messages are in, every earlier message
        of any topic is too.
        """
        if self.recorder is None:
            return
        sent: Counter[str] = sum((node.sent for node in graph), Counter())
        recorder = self.recorder
        self.spin_until(
            lambda: all(recorder.recorded(topic) >= count for topic, count in sent.items()),
            time.monotonic() + MONITOR_GRACE,
        )

    def close(self) -> None:
        if self.recorder is not None:
            self.recorder.close()
        bound_cleanup()  # Fast DDS's teardown can hang; then this process ends with code 1
        try:
            self.executor.shutdown()
            for node in self.nodes:
                node.destroy_node()
            self.context.try_shutdown()
        finally:
            end_cleanup()


def run_in_process(
    scenario: Scenario,
    *,
    bag: Path | None = None,
    node_options: Mapping[str, Any] | None = None,
    progress: Progress | None = None,
    wall_timeout: float = 3600.0,
    robots: Sequence[int] | None = None,
    extra_nodes: Callable[[Context], Sequence[Node]] | None = None,
    on_built: Callable[[list[LockstepNode]], None] | None = None,
    intra_process: bool = True,
    metrics_only: bool = False,
) -> Outcome:
    """All nodes, the monitor and the recorder in one process and one executor.

    Every lockstep message with a DDS subscriber is published there (the recorder and other
    processes see them all); with ``intra_process`` the nodes and the monitor get each
    other's snapshots from a :class:`LocalBus` instead of decoding DDS messages, which is
    several times faster.

    Args:
        scenario: What to run.
        bag: Where to record (None: no bag).
        node_options: Extra node parameters, e.g. ``{"lockstep.timeout": 2.0}``.
        progress: Called with every FieldState.
        wall_timeout: Longest wall time of the whole run.
        robots: Robot ids to start actuators for (default all; the others never appear).
        extra_nodes: Builds more nodes to spin in the same executor (e.g. a test's peers).
        on_built: Called with the graph's nodes (field, coordinator, actuators) once built.
        intra_process: Deliver between the nodes of this process on a local bus (else
            over DDS, as between processes; messages from other nodes then reach them too).
        metrics_only: See ``run_processes``.
    """
    started = time.monotonic()
    session = _Session(
        scenario, bag, progress, intra_process=intra_process, metrics_only=metrics_only
    )
    try:
        options = {**(node_options or {}), "lockstep.listeners": session.listeners}
        graph = [
            session.add(node)
            for node in build_nodes(
                scenario,
                session.context,
                node_options=options,
                robots=robots,
                bus=session.bus,
            )
        ]
        for node in extra_nodes(session.context) if extra_nodes else ():
            session.add(node)
        if on_built is not None:
            on_built(graph)

        def over() -> bool:
            failed = any(node.finished and node.exit_code for node in graph)
            done = all(node.finished for node in graph) and session.monitor.steps.complete
            return failed or done

        session.spin_until(over, started + wall_timeout)
        session.drain_recorder(graph)
        failures = [
            f"{node.get_name()} exited with code {node.exit_code}"
            for node in graph
            if node.finished and node.exit_code
        ]
        return Outcome(
            session.monitor.steps.result(),
            session.monitor.steps.complete,
            failures,
            time.monotonic() - started,
            {node.get_name(): sum(node.rejected.values()) for node in graph},
        )
    finally:
        session.close()


def node_names(robots: Sequence[int]) -> list[str]:
    """The node names of a graph with ``robots``, in lockstep order."""
    return ["field", "coordinator", *(f"actuator_{robot_id}" for robot_id in robots)]


def node_commands(
    parameter_file: Path,
    robots: Sequence[int],
    ros_arguments: Sequence[str] = (),
    field_arguments: Sequence[str] = (),
) -> dict[str, list[str]]:
    """The entry-script command line of every node, by node name.

    ``ros_arguments`` go to every node, ``field_arguments`` to the field only (each node
    refuses parameters it does not declare).
    """
    scripts = repo_root() / "scripts"
    base = [sys.executable, "--params", str(parameter_file)]

    def command(script: str, *arguments: str, extra: Sequence[str] = ()) -> list[str]:
        ros = [*ros_arguments, *extra]
        return [
            base[0], str(scripts / script), *arguments, *base[1:],
            *(["--ros-args", *ros] if ros else []),
        ]

    command_lines = [
        command("run_field.py", extra=field_arguments),
        command("run_coordinator.py"),
        *(command("run_actuator.py", "--id", str(robot_id)) for robot_id in robots),
    ]
    return dict(zip(node_names(robots), command_lines, strict=True))


def run_processes(
    scenario: Scenario,
    *,
    bag: Path | None = None,
    ros_arguments: Sequence[str] = (),
    field_arguments: Sequence[str] = (),
    progress: Progress | None = None,
    wall_timeout: float = 3600.0,
    order: Sequence[str] | None = None,
    start_delay: float = 0.0,
    metrics_only: bool = False,
) -> Outcome:
    """Every node in its own process (through the entry scripts), monitored from here.

    Each node process is bound to one CPU (``fodiff_bringup.placement``; ``FODIFF_PINNING=none``
    leaves the placement to the system). While the graph runs, this thread and the Fast DDS
    threads of the monitor run under SCHED_BATCH as the nodes do (``fodiff_ros.scheduling``;
    ``FODIFF_SCHEDULING=default`` keeps the system's policy).

    Args:
        scenario: What to run; it reaches the processes as a parameter file.
        bag: Where to record (None: no bag).
        ros_arguments: Extra ``--ros-args`` for every node, e.g. ``-p lockstep.timeout:=3.0``.
        field_arguments: Extra ``--ros-args`` for the field only, e.g. ``-p realtime_factor:=1.0``.
        progress: Called with every FieldState.
        wall_timeout: Longest wall time of the whole run.
        order: Node names in start order (default: field, coordinator, actuators).
        start_delay: Wall seconds between two process starts.
        metrics_only: The monitor listens to field/state only. The result then holds the
            field's metrics (all the tables and the summary need), and NaN in the robots'
            positions, centroids and spray rates; the bag, if any, still holds every topic.
            Each topic the monitor listens to costs its publisher a delivery a step.

    Raises:
        KeyboardInterrupt: Ctrl-C, here or in a node (which then exits with code 130); every
            node is stopped and the bag closed first.
        ParameterError: ``FODIFF_PINNING`` or ``FODIFF_SCHEDULING`` names no known choice
            (before anything starts).
    """
    started = time.monotonic()
    cpus = node_cpus(node_names(range(scenario.robots.count)))
    with tempfile.TemporaryDirectory(prefix="fodiff-") as scratch, batch_thread():
        parameter_file = Path(scratch) / "scenario.yaml"
        parameter_file.write_text(scenario_yaml(scenario), encoding="utf-8")
        session = _Session(
            scenario, bag, progress, intra_process=False, metrics_only=metrics_only
        )
        commands = node_commands(
            parameter_file,
            range(scenario.robots.count),
            ros_arguments,
            [*field_arguments, "-p", f"lockstep.listeners:={session.listeners}"],
        )
        processes: dict[str, subprocess.Popen[bytes]] = {}
        try:
            for name in order or list(commands):
                processes[name] = subprocess.Popen(commands[name])
                if name in cpus:
                    bind(processes[name].pid, cpus[name])
                time.sleep(start_delay)

            ended_at: list[float] = []

            def over() -> bool:
                codes = [process.poll() for process in processes.values()]
                if any(code not in (None, 0) for code in codes):
                    return True
                if not all(code == 0 for code in codes):
                    return False
                ended_at[:] = ended_at or [time.monotonic()]
                # Every node is done: the monitor gets a moment for messages still in flight.
                return (
                    session.monitor.steps.complete
                    or time.monotonic() - ended_at[0] > MONITOR_GRACE
                )

            session.spin_until(over, started + wall_timeout)
            # A terminal's Ctrl-C reaches every process of the group, and a node may exit
            # before this process's executor has handled its own SIGINT: it is the same Ctrl-C.
            if any(process.returncode == EXIT_INTERRUPTED for process in processes.values()):
                raise KeyboardInterrupt
            ended = session.monitor.steps.complete  # else a node failed or time ran out
        except BaseException:
            ended = False  # interrupted: stop the nodes at once
            raise
        finally:
            _stop(processes, let_finish=ended)
            session.close()
        failures = [
            f"{name} exited with code {process.returncode}"
            for name, process in processes.items()
            if process.returncode != 0
        ]
        return Outcome(
            session.monitor.steps.result(),
            session.monitor.steps.complete,
            failures,
            time.monotonic() - started,
        )


def _stop(processes: Mapping[str, subprocess.Popen[bytes]], *, let_finish: bool) -> None:
    """End the processes we started, by PID: SIGINT, then SIGKILL if one lingers.

    Args:
        processes: The processes, by node name.
        let_finish: The run is over: first give the nodes time to exit by themselves.
    """
    steps = (None, signal.SIGINT, signal.SIGKILL) if let_finish else (signal.SIGINT, signal.SIGKILL)
    for signal_to_send in steps:
        for process in processes.values():
            if process.poll() is None and signal_to_send is not None:
                process.send_signal(signal_to_send)
        deadline = time.monotonic() + STOP_GRACE
        for process in processes.values():
            with contextlib.suppress(subprocess.TimeoutExpired):
                process.wait(timeout=max(0.1, deadline - time.monotonic()))
        if all(process.poll() is not None for process in processes.values()):
            return
