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

import fodiff_actuator
import fodiff_coordinator
import fodiff_core
import fodiff_field
import fodiff_ros
import rclpy
from fodiff_actuator import actuator_node
from fodiff_coordinator import coordinator_node
from fodiff_core.scenario import Scenario, scenario_yaml
from fodiff_core.system import FieldSnapshot
from fodiff_field import field_node
from fodiff_ros.cli import ROS_ARGS
from fodiff_ros.convert import step_nanoseconds
from fodiff_ros.executors import make_executor
from fodiff_ros.graph import COORDINATOR_NODE, FIELD_NODE, graph_topics, node_names
from fodiff_ros.local_bus import LocalBus
from fodiff_ros.lockstep_node import EXIT_INTERRUPTED, LockstepNode
from fodiff_ros.runner import bound_cleanup, end_cleanup
from fodiff_ros.tuning import Tuning, batch_thread, bind, node_cpus
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.task import Future

from fodiff_bringup.foxglove_server import LiveServer
from fodiff_bringup.graph import build_nodes
from fodiff_bringup.live_view import LiveViewNode
from fodiff_bringup.monitor import MonitorNode
from fodiff_bringup.outcome import Outcome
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
# The nodes without which the run cannot go on; an actuator that ends is a lost robot.
ESSENTIAL_NODES = (FIELD_NODE, COORDINATOR_NODE)


# The packages a node process imports: it must import them from where this process does.
NODE_PACKAGES = (fodiff_core, fodiff_ros, fodiff_field, fodiff_coordinator, fodiff_actuator)


def child_environment(environ: Mapping[str, str] = os.environ) -> dict[str, str]:
    """``environ`` with the directories this process imports fodiff from first on PYTHONPATH.

    A node process then runs the very code of the process that starts it (a test importing the
    sources, a checkout whose colcon install holds copies of older ones), whatever the
    workspace overlay on PYTHONPATH holds.
    """
    roots = [str(Path(str(package.__file__)).parents[1]) for package in NODE_PACKAGES]
    inherited = [path for path in environ.get("PYTHONPATH", "").split(os.pathsep) if path]
    paths = list(dict.fromkeys([*roots, *inherited]))
    return {**environ, "PYTHONPATH": os.pathsep.join(paths)}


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
        live: LiveServer | None = None,
    ) -> None:
        """Create the context, the bus (if ``intra_process``), the monitor, the recorder and
        the live view (if ``live``)."""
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
        self.live = (
            self.add(
                LiveViewNode(
                    live,
                    graph_topics(scenario.robots.count),
                    bus=self.bus,
                    final_ns=(scenario.n_steps - 1) * step_nanoseconds(scenario.field.dt),
                    context=self.context,
                )
            )
            if live
            else None
        )

    @property
    def listeners(self) -> int:
        """Subscribers of field/state this session adds (the field waits for them; not the
        live view, which subscribes only while a client watches)."""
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
        """Spin until the recorder and the live view hold every lockstep message ``graph``
        sent on the topics they subscribe to (bounded).

        On the bus the nodes run ahead of their DDS deliveries. Those are taken in
        publishing order, so once the last lockstep messages are in, every earlier message
        of any topic is too.
        """
        taps = [tap for tap in (self.recorder, self.live) if tap is not None]
        if not taps:
            return
        sent: Counter[str] = sum((node.sent for node in graph), Counter())
        self.spin_until(
            lambda: all(
                tap.taken[topic] >= count
                for tap in taps
                for topic, count in sent.items()
                if topic in tap.subscribed
            ),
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
    live: LiveServer | None = None,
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
        live: See ``run_processes``.
    """
    started = time.monotonic()
    session = _Session(
        scenario, bag, progress, intra_process=intra_process, metrics_only=metrics_only, live=live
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

        essential = [node for node in graph if node.get_name() in ESSENTIAL_NODES]

        def over() -> bool:
            failed = any(node.finished and node.exit_code for node in essential)
            done = all(node.finished for node in essential) and session.monitor.steps.complete
            return failed or done

        session.spin_until(over, started + wall_timeout)
        session.drain_recorder(graph)
        ends = {node.get_name(): node.exit_code for node in graph if node.finished}
        return Outcome(
            session.monitor.steps.result(),
            session.monitor.steps.complete,
            _failures(ends, essential=True),
            time.monotonic() - started,
            {node.get_name(): sum(node.rejected.values()) for node in graph},
            list(session.monitor.events),
            _failures(ends, essential=False),
        )
    finally:
        session.close()


def node_commands(
    parameter_file: Path,
    robots: Sequence[int],
    ros_arguments: Sequence[str] = (),
    field_arguments: Sequence[str] = (),
) -> dict[str, list[str]]:
    """The command line of every node process (``python -m`` its module), by node name.

    ``ros_arguments`` go to every node, ``field_arguments`` to the field only (each node
    refuses parameters it does not declare). The command line is ``fodiff_ros.cli``'s.
    """

    def command(module: str, *arguments: str, extra: Sequence[str] = ()) -> list[str]:
        ros = [*ros_arguments, *extra]
        return [
            sys.executable, "-m", module, *arguments, "--params", str(parameter_file),
            *([ROS_ARGS, *ros] if ros else []),
        ]

    command_lines = [
        command(field_node.__name__, extra=field_arguments),
        command(coordinator_node.__name__),
        *(command(actuator_node.__name__, "--id", str(robot_id)) for robot_id in robots),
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
    tuning: Tuning | None = None,
    live: LiveServer | None = None,
) -> Outcome:
    """Every node in its own process (``python -m`` its module), monitored from here.

    Each node process is bound to one CPU (``FODIFF_PINNING=none`` leaves the placement to the
    system). While the graph runs, this thread and the Fast DDS threads of the monitor run
    under SCHED_BATCH as the nodes do (``FODIFF_SCHEDULING=default`` keeps the system's
    policy). Both are ``fodiff_ros.tuning``.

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
        tuning: The process tuning (default: read from the environment).
        live: Serve every topic on this Foxglove server while the graph runs.

    Raises:
        KeyboardInterrupt: Ctrl-C, here or in a node (which then exits with code 130); every
            node is stopped and the bag closed first.
        TuningError: ``FODIFF_PINNING`` or ``FODIFF_SCHEDULING`` names no known choice
            (before anything starts).
    """
    started = time.monotonic()
    tuning = Tuning.from_environment() if tuning is None else tuning
    cpus = node_cpus(node_names(range(scenario.robots.count)), tuning)
    with tempfile.TemporaryDirectory(prefix="fodiff-") as scratch, batch_thread(tuning):
        parameter_file = Path(scratch) / "scenario.yaml"
        parameter_file.write_text(scenario_yaml(scenario), encoding="utf-8")
        session = _Session(
            scenario, bag, progress, intra_process=False, metrics_only=metrics_only, live=live
        )
        commands = node_commands(
            parameter_file,
            range(scenario.robots.count),
            ros_arguments,
            [*field_arguments, "-p", f"lockstep.listeners:={session.listeners}"],
        )
        processes: dict[str, subprocess.Popen[bytes]] = {}
        environment = child_environment()
        try:
            for name in order or list(commands):
                processes[name] = subprocess.Popen(commands[name], env=environment)
                if name in cpus:
                    bind(processes[name].pid, cpus[name])
                time.sleep(start_delay)

            ended_at: list[float] = []

            def over() -> bool:
                codes = {name: process.poll() for name, process in processes.items()}
                # An actuator that ends is a lost robot: the field and the coordinator go on.
                if any(codes.get(name) not in (None, 0) for name in ESSENTIAL_NODES):
                    return True
                if any(code is None for code in codes.values()):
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
            if any(
                process.returncode == EXIT_INTERRUPTED
                for name, process in processes.items()
                if name in ESSENTIAL_NODES
            ):
                raise KeyboardInterrupt
            ended = session.monitor.steps.complete  # else a node failed or time ran out
        except BaseException:
            ended = False  # interrupted: stop the nodes at once
            raise
        finally:
            _stop(processes, let_finish=ended)
            session.close()
        ends = {name: process.returncode for name, process in processes.items()}
        return Outcome(
            session.monitor.steps.result(),
            session.monitor.steps.complete,
            _failures(ends, essential=True),
            time.monotonic() - started,
            events=list(session.monitor.events),
            robot_exits=_failures(ends, essential=False),
        )


def _failures(exit_codes: Mapping[str, int], *, essential: bool) -> list[str]:
    """One line per node of ``exit_codes`` (name -> code) that did not end with 0.

    Args:
        exit_codes: The nodes that ended, with their exit codes (negative: killed by signal).
        essential: Only the field and the coordinator (else only the actuators).
    """
    lines = []
    for name, code in exit_codes.items():
        if code == 0 or (name in ESSENTIAL_NODES) != essential:
            continue
        how = f"killed by {signal.Signals(-code).name}" if code < 0 else f"exit code {code}"
        lines.append(f"{name} ended early ({how})")
    return lines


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
