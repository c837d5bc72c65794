"""``run_system``: run a whole scenario, show progress, print the paper-style table.

Layouts: the ROS graph in one process (default), one process per node (``--processes``), or
the core's headless driver (``--headless``); all three give the same numbers.
"""

from __future__ import annotations

import argparse
import signal
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING, TextIO

from fodiff_core import driver
from fodiff_core.driver import RunResult, paper_table
from fodiff_core.errors import ParameterError
from fodiff_core.scenario import PRESETS, Scenario, load_scenario, with_run_options
from fodiff_core.system import FieldSnapshot, check_sources_in_square
from fodiff_ros.errors import TuningError
from fodiff_ros.events import refusals, robot_changes
from fodiff_ros.tuning import Tuning

from fodiff_bringup.outcome import Outcome
from fodiff_bringup.serve_options import add_serve_options, serve_options, served_topics

if TYPE_CHECKING:
    from fodiff_bringup.foxglove_server import LiveServer


def interrupt(signum: int, frame: FrameType | None) -> None:
    """SIGTERM acts as Ctrl-C: the nodes are stopped and the bag finished (exit code 130)."""
    raise KeyboardInterrupt


def scenario_from_options(options: argparse.Namespace) -> Scenario:
    """The scenario the command line asks for (preset or file, --no-control, --duration)."""
    return with_run_options(
        load_scenario(options.scenario), duration=options.duration, no_control=options.no_control
    )


class ProgressLine:
    """Simulated time, steps per second and amount, refreshed a few times a second."""

    def __init__(self, n_steps: int, stream: TextIO = sys.stderr) -> None:
        self.n_steps = n_steps
        self.stream = stream
        self.live = stream.isatty()
        self.started = time.monotonic()
        self.shown_at = 0.0
        self.last_second = -1

    def __call__(self, snapshot: FieldSnapshot) -> None:
        now = time.monotonic()
        whole_second = int(snapshot.t + 1e-9)
        if self.live and now - self.shown_at < 0.1 and snapshot.step != self.n_steps:
            return
        if not self.live and whole_second == self.last_second and snapshot.step != self.n_steps:
            return
        self.shown_at, self.last_second = now, whole_second
        rate = snapshot.step / max(now - self.started, 1e-9)
        text = (
            f"t = {snapshot.t:7.3f} s  step {snapshot.step:6d}/{self.n_steps}  "
            f"{rate:7.0f} steps/s  amount = {snapshot.amount:.6g}"
        )
        self.stream.write(f"\r{text}" if self.live else f"{text}\n")
        if self.live and snapshot.step == self.n_steps:
            self.stream.write("\n")
        self.stream.flush()

    def headless(self, step: int, n_steps: int) -> None:
        """The headless driver's progress hook."""
        rate = step / max(time.monotonic() - self.started, 1e-9)
        self.stream.write(f"step {step:6d}/{n_steps}  {rate:7.0f} steps/s\n")


def format_table(result: RunResult) -> str:
    """The paper's Tables 1-2 layout: amount and state L2 norm at t = 1..T s."""
    lines = [f"{'Time (s)':>8}  {'Amount':>12}  {'Norm':>12}"]
    lines += [
        f"{row.t:8.1f}  {row.amount:12.6f}  {row.l2_norm_nodal:12.6f}"
        for row in paper_table(result)
    ]
    return "\n".join(lines)


def parser() -> argparse.ArgumentParser:
    """The run_system command line."""
    result = argparse.ArgumentParser(
        prog="run_system.py",
        description="Run a fodiff scenario on the ROS 2 graph (or headless) and print the "
        "paper-style table of amount and state L2 norm.",
    )
    result.add_argument(
        "--scenario",
        default="static",
        help=f"a preset ({', '.join(sorted(PRESETS))}) or a ros__parameters YAML file "
        "(default: static)",
    )
    result.add_argument(
        "--no-control", action="store_true", help="run without the robots' control"
    )
    layout = result.add_mutually_exclusive_group()
    layout.add_argument("--processes", action="store_true", help="one process per node")
    layout.add_argument(
        "--headless", action="store_true", help="the core's headless driver, no ROS"
    )
    result.add_argument(
        "--duration", type=float, help="simulated seconds (default: the scenario's)"
    )
    result.add_argument(
        "--bag", type=Path, help="record every topic to this new MCAP bag folder"
    )
    result.add_argument(
        "--summary-json", type=Path, help="write samples every 0.2 s to this new file"
    )
    result.add_argument(
        "--realtime-factor",
        type=float,
        default=0.0,
        help="pace simulated time at this multiple of wall time (default 0: as fast as possible)",
    )
    result.add_argument(
        "--timeout",
        type=float,
        default=5.0,
        help="lockstep.timeout: wall seconds a node waits for a message before declaring its "
        "sender lost (default 5)",
    )
    add_serve_options(result, "every topic of the run live, on simulated time")
    return result


def run_on_graph(
    options: argparse.Namespace,
    scenario: Scenario,
    progress: ProgressLine,
    tuning: Tuning | None,
    live: LiveServer | None,
) -> Outcome:
    """Run on the ROS graph, one process or one per node, with ``tuning``, serving it on
    ``live``; Ctrl-C raises KeyboardInterrupt.

    rclpy and the launcher are imported here, so a headless run never loads them.
    """
    from rclpy.executors import ExternalShutdownException  # noqa: PLC0415

    from fodiff_bringup.launch import run_in_process, run_processes  # noqa: PLC0415

    node_options = {"lockstep.timeout": options.timeout, "realtime_factor": options.realtime_factor}
    try:
        if options.processes:
            return run_processes(
                scenario,
                bag=options.bag,
                progress=progress,
                ros_arguments=["-p", f"lockstep.timeout:={options.timeout!r}"],
                field_arguments=["-p", f"realtime_factor:={options.realtime_factor!r}"],
                metrics_only=True,
                tuning=tuning,
                live=live,
            )
        return run_in_process(
            scenario,
            bag=options.bag,
            node_options=node_options,
            progress=progress,
            metrics_only=True,
            live=live,
        )
    except ExternalShutdownException:  # Ctrl-C: rclpy may raise this instead
        raise KeyboardInterrupt from None


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv``; return the exit code."""
    options = parser().parse_args(argv)
    try:
        scenario = scenario_from_options(options)
        check_sources_in_square(scenario, scenario.n_steps)
        tuning = Tuning.from_environment() if options.processes else None
    except (ParameterError, TuningError, FileNotFoundError) as err:
        print(f"run_system: {err}", file=sys.stderr)
        return 2
    for target in (options.bag, options.summary_json):
        if target is not None and target.exists():
            print(f"run_system: {target} exists already; not overwriting it", file=sys.stderr)
            return 2
    if options.headless and (options.bag or options.realtime_factor or options.foxglove):
        print(
            "run_system: --headless runs without ROS: no --bag, no --realtime-factor, "
            "no --foxglove",
            file=sys.stderr,
        )
        return 2
    serve = serve_options(options)
    live = None
    if serve is not None:  # the Foxglove SDK (a native extension) only for --foxglove
        from fodiff_bringup.foxglove_server import LiveServer, ServeError  # noqa: PLC0415

        try:
            live = LiveServer(serve, served_topics(scenario.robots.count))
        except ServeError as err:
            print(f"run_system: {err}", file=sys.stderr)
            return 2
        print(f"run_system: serving every topic to Foxglove at {live.url}", file=sys.stderr)
    try:
        return _run(options, scenario, tuning, live)
    finally:
        if live is not None:
            live.stop()


def _run(
    options: argparse.Namespace,
    scenario: Scenario,
    tuning: Tuning | None,
    live: LiveServer | None,
) -> int:
    """Run ``scenario`` as ``options`` ask, with ``tuning``, serving it on ``live``."""
    if options.bag is not None:
        options.bag.parent.mkdir(parents=True, exist_ok=True)
    progress = ProgressLine(scenario.n_steps)
    layout = "headless" if options.headless else "processes" if options.processes else "one process"
    print(
        f"run_system: scenario {scenario.run.name!r}, control "
        f"{'on' if scenario.control.enabled else 'off'}, {scenario.n_steps} steps, {layout}",
        file=sys.stderr,
    )
    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        if options.headless:
            outcome = Outcome(driver.run(scenario, progress=progress.headless), True)
        else:
            outcome = run_on_graph(options, scenario, progress, tuning, live)
    except KeyboardInterrupt:
        print("\nrun_system: interrupted; every node stopped, the bag is closed", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous)
    for failure in outcome.failures:
        print(f"run_system: {failure}", file=sys.stderr)
    for line in outcome.robot_exits:
        print(f"run_system: {line}", file=sys.stderr)
    for event in robot_changes(outcome.events):
        print(f"run_system: {event.describe(scenario.field.dt)}", file=sys.stderr)
    for (node, topic), count in refusals(outcome.events).items():
        print(f"run_system: {node} refused {count} message(s) on {topic}", file=sys.stderr)
    if not outcome.complete:
        last = outcome.result.n_steps
        simulated = (
            f"steps 0..{last} of {scenario.n_steps} were simulated "
            f"(t <= {last * scenario.field.dt:.3f} s)"
            if last >= 0
            else "no step was simulated"
        )
        print(f"run_system: the run did not complete: {simulated}", file=sys.stderr)
    print(format_table(outcome.result))
    if outcome.wall_seconds:
        print(
            f"run_system: {scenario.n_steps} steps in {outcome.wall_seconds:.2f} s wall "
            f"({scenario.run.duration / outcome.wall_seconds:.2f}x real time)",
            file=sys.stderr,
        )
    if options.summary_json is not None and outcome.complete:
        options.summary_json.parent.mkdir(parents=True, exist_ok=True)
        outcome.result.to_json(options.summary_json)
    if options.bag is not None:
        print(f"run_system: bag written to {options.bag}", file=sys.stderr)
    return outcome.exit_code
